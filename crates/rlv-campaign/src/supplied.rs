//! Controllers a caller supplies for some designs of a campaign, in place of their scenarios'
//! controller sections: a Rust type implementing [`cascade_core::Controller`], or (through the
//! Python package) a Python function.
//!
//! A supplied design runs exactly as [`rlv_sim::run_scenario_with`] runs a scenario with a
//! controller of one's own: the design's plant, observer, commands, timing, sensors, devices
//! and metrics, its dispersions applied, the controller made afresh for each run from the run's
//! built scenario ([`Supply::controller`]). Everything else about the campaign is the same: the
//! checks before anything runs (a dispersion must act on the supplied controller's runs, and
//! one of the scenario's `controller` section is refused, since nothing reads it), the tables,
//! the requirements, the kept trajectories. The manifest records each supplied design and what
//! the caller says of its controller ([`SuppliedEntry`]); rerunning such results needs the same
//! controllers again ([`crate::rerun_with`]), and the command line, which has none, refuses to
//! rerun, resume or merge them, naming the design. Such a campaign runs whole, not as shards
//! (which only the command line merges).
//!
//! The hot loop stays free of dynamic dispatch for the scenario's own controllers; a supplied
//! one is called through one virtual call per sample, as it is code the campaign does not
//! know.

use std::fmt;
use std::sync::Arc;

use cascade_core::{
    BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Reference,
};
use rlv_sim::Built;
use serde::{Deserialize, Serialize};

/// Why a [`Supply`] could not make a run's controller (a gain or an inertia it refuses).
pub type SupplyError = Box<dyn std::error::Error + Send + Sync>;

/// What makes the controller of each run of a supplied design. Implemented by every
/// `Fn(&Built) -> Result<C, E>` closure that can be shared between threads, `C` a
/// [`Controller`] and `E` an error (`|b| MyLaw::new(gains, b.plant.vehicle().inertia)`).
pub trait Supply: Send + Sync {
    /// The controller.
    type Controller: Controller + 'static;
    /// The controller of one run, given the run's built scenario (its nominal vehicle, say:
    /// `built.plant.vehicle().inertia`, the inertia the blocks know, dispersions applied). An
    /// error makes the run's row `invalid` with its message (and, for a dispersion's end
    /// before the campaign runs, refuses the campaign).
    fn controller(&self, built: &Built) -> Result<Self::Controller, SupplyError>;
}

impl<F, C, E> Supply for F
where
    F: Fn(&Built) -> Result<C, E> + Send + Sync,
    C: Controller + 'static,
    E: Into<SupplyError>,
{
    type Controller = C;
    fn controller(&self, built: &Built) -> Result<C, SupplyError> {
        self(built).map_err(Into::into)
    }
}

/// A supplied design, as the manifest records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SuppliedEntry {
    /// The design (its scenario's name).
    pub design: String,
    /// What the caller says of the controller: a name and, where it has them, a version or a
    /// hash of its code (the Python package records the function's qualified name and the
    /// SHA-256 of its source).
    pub controller: String,
}

/// The controllers supplied for a campaign's designs, by design name: empty for a campaign run
/// with its scenarios' own controllers.
#[derive(Clone, Default)]
pub struct Controllers {
    supplied: Vec<(SuppliedEntry, Arc<dyn Erase>)>,
}

impl fmt::Debug for Controllers {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries(self.supplied.iter().map(|(e, _)| e))
            .finish()
    }
}

impl Controllers {
    /// No supplied controller: every design runs its scenario's own.
    pub fn new() -> Self {
        Self::default()
    }

    /// These controllers and `supply` for the design named `design`, described as `controller`
    /// in the manifest (a later supply for the same design replaces the earlier).
    pub fn with(mut self, design: &str, controller: &str, supply: impl Supply + 'static) -> Self {
        self.supplied.retain(|(e, _)| e.design != design);
        self.supplied.push((
            SuppliedEntry {
                design: design.to_owned(),
                controller: controller.to_owned(),
            },
            Arc::new(supply),
        ));
        self
    }

    /// Whether no design is supplied.
    pub fn is_empty(&self) -> bool {
        self.supplied.is_empty()
    }

    /// The supplied designs, in the order they were given.
    pub fn entries(&self) -> Vec<SuppliedEntry> {
        self.supplied.iter().map(|(e, _)| e.clone()).collect()
    }

    /// Whether `design` is supplied.
    pub fn supplies(&self, design: &str) -> bool {
        self.supplied.iter().any(|(e, _)| e.design == design)
    }

    /// The controller of one run of `design` built as `built`, when `design` is supplied, or
    /// why it could not be made (the error with its causes).
    pub(crate) fn controller(
        &self,
        design: &str,
        built: &Built,
    ) -> Option<Result<Supplied, String>> {
        self.supplied
            .iter()
            .find(|(e, _)| e.design == design)
            .map(|(_, s)| s.erased(built))
    }
}

/// A supplied controller of one run, of a type the campaign knows: the [`Controller`] the
/// simulation runs in place of the scenario's.
#[derive(Clone)]
pub(crate) struct Supplied(Arc<dyn Start>);

/// The state of a [`Supplied`] controller in a run: the controller with its own state.
pub(crate) struct Running(Box<dyn Step>);

impl Clone for Running {
    fn clone(&self) -> Self {
        self.0.boxed()
    }
}

/// [`Supply`] without its controller type.
trait Erase: Send + Sync {
    fn erased(&self, built: &Built) -> Result<Supplied, String>;
}

impl<S: Supply> Erase for S {
    fn erased(&self, built: &Built) -> Result<Supplied, String> {
        match self.controller(built) {
            Ok(c) => Ok(Supplied(Arc::new(c))),
            Err(e) => Err(crate::chain(&*e)),
        }
    }
}

/// A controller without its state type: it starts a run, which holds the state.
trait Start {
    fn start(
        self: Arc<Self>,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Running, BlockError>;
}

/// A controller in a run, with its state.
trait Step {
    fn step(
        &mut self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError>;
    fn boxed(&self) -> Running;
}

/// A controller and its state in a run.
struct WithState<C: Controller> {
    controller: Arc<C>,
    state: C::State,
}

impl<C: Controller + 'static> Start for C {
    fn start(
        self: Arc<Self>,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Running, BlockError> {
        let state = self.init(y, r, d_hat)?;
        Ok(Running(Box::new(WithState {
            controller: self,
            state,
        })))
    }
}

impl<C: Controller + 'static> Step for WithState<C> {
    fn step(
        &mut self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        self.controller.step(&mut self.state, y, r, d_hat, dt)
    }

    fn boxed(&self) -> Running {
        Running(Box::new(WithState {
            controller: Arc::clone(&self.controller),
            state: self.state.clone(),
        }))
    }
}

impl Controller for Supplied {
    type State = Running;

    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Running, BlockError> {
        Arc::clone(&self.0).start(y, r, d_hat)
    }

    fn step(
        &self,
        state: &mut Running,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        state.0.step(y, r, d_hat, dt)
    }
}
