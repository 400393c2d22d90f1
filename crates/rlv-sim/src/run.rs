//! Running a built scenario.

use cascade_sim::{ClosedLoop, Every, Probe, Simulation, Stop};
use rlv_dynamics::{DynamicsError, RlvInput, State};

use crate::blocks::AnyObserver;
use crate::domain::GridProbe;
use crate::metrics::{ObserverLoop, RlvMetrics, Summary};
use crate::scenario::{Built, Scenario};

/// What a run produced: the summary (complete or up to the stop), the final state, and why the
/// run stopped early, typed (the summary keeps its message).
pub struct RunReport {
    /// The summary computed at the full sample rate.
    pub summary: Summary,
    /// The last plant state.
    pub final_state: State,
    /// Why the run stopped early, if it did: the sample, the stage and the reason.
    pub stop: Option<Stop<DynamicsError>>,
}

/// The simulation of a built scenario, ready to step (borrowing the plant; the blocks are
/// small values and copied in).
pub type ScenarioSimulation<'a> = Simulation<
    &'a rlv_dynamics::RlvPlant,
    crate::blocks::AnyObserver,
    crate::blocks::AnyController,
    crate::scenario::SineCommands,
>;

/// The simulation of a built scenario that owns its plant, for a caller that keeps it beyond
/// the [`Built`] (the Python package's `Simulation`, for one).
pub type OwnedSimulation = Simulation<
    rlv_dynamics::RlvPlant,
    crate::blocks::AnyObserver,
    crate::blocks::AnyController,
    crate::scenario::SineCommands,
>;

impl Built {
    /// The simulation of this scenario at t = 0, ready to step (`step`, `run_until`,
    /// `step_with_input`); fails where the run would stop at its first sample.
    pub fn simulation(&self) -> Result<ScenarioSimulation<'_>, Stop<DynamicsError>> {
        let parts = ClosedLoop {
            plant: &self.plant,
            observer: self.observer,
            controller: self.controller,
            commands: self.commands,
        };
        Simulation::with_devices(parts, self.timing, self.x0, self.devices)
    }

    /// [`Built::simulation`], the plant moved into the simulation: the same run, bit for bit.
    pub fn into_simulation(self) -> Result<OwnedSimulation, Stop<DynamicsError>> {
        let parts = ClosedLoop {
            plant: self.plant,
            observer: self.observer,
            controller: self.controller,
            commands: self.commands,
        };
        Simulation::with_devices(parts, self.timing, self.x0, self.devices)
    }
}

/// The full-rate metrics of a scenario, with the observer's loops for Theorem 1's convergence
/// (the scenario's bounds d̄_Ω, d̄_w and, for an FTSMDO, its gains).
pub fn metrics_for(scenario: &Scenario, built: &Built) -> RlvMetrics {
    let gains = match &built.observer {
        AnyObserver::Ftsmdo(o) => [Some(*o.attitude.gains()), Some(*o.rate.gains())],
        _ => [None, None],
    };
    let bounds = [
        scenario.bounds.d_omega_radps.get(),
        scenario.bounds.d_w_radps2.get(),
    ];
    RlvMetrics::new(
        built.timing.samples(),
        built.timing.sample_time,
        scenario.metrics.settle_band_deg.get().to_radians(),
        scenario.metrics.estimate_from_s(),
    )
    .with_observer([0, 1].map(|i| ObserverLoop {
        bound: bounds[i],
        gains: gains[i],
    }))
}

/// Runs a built scenario, showing every `log_every`-th sample to `recorder`. The summary's
/// `domain` counts the samples off each aerodynamic table's grid ([`GridProbe`]).
pub fn run_scenario(
    scenario: &Scenario,
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    run_scenario_watched(scenario, built, recorder, &mut ())
}

/// [`run_scenario`] with a `watch` shown every sample, after the metrics and the recorder: a
/// probe that ends the run ([`cascade_sim::Flow::Interrupt`] on a signal, for instance) does so
/// with the sample complete, measured and recorded.
pub fn run_scenario_watched(
    scenario: &Scenario,
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    let mut probe = (
        metrics_for(scenario, built),
        (
            GridProbe::new(&built.plant),
            (Every::new(built.log_every.into(), recorder), watch),
        ),
    );
    let outcome = Simulation::run_with_devices(
        ClosedLoop {
            plant: &built.plant,
            observer: built.observer,
            controller: built.controller,
            commands: built.commands,
        },
        built.timing,
        built.x0,
        built.devices,
        &mut probe,
    );
    let mut summary = probe.0.finish(&scenario.name, outcome.stop.as_ref());
    summary.domain = probe.1 .0.report(scenario.domain);
    RunReport {
        summary,
        final_state: outcome.final_state,
        stop: outcome.stop,
    }
}
