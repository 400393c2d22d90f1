//! The closed-loop engine for any plant in the cascade form of Yang et al. (IJCAS 2022),
//! Eqs. (21)–(22).
//!
//! One job: run a [`Plant`](cascade_core::Plant) under a sampled
//! [`Observer`](cascade_core::Observer) and [`Controller`](cascade_core::Controller), the way a
//! flight computer runs them: at every sample the blocks see the plant's
//! [`CascadeSample`](cascade_core::CascadeSample), the controller's input is actuated and held
//! (zero-order hold), and the plant is integrated with classical RK4 at a fixed sub-step.
//!
//! - [`Simulation`]: the lock-step API — describe it with [`Simulation::builder`] (the parts,
//!   the timing, the initial state, and optionally a [`Sensing`](cascade_core::Sensing) stage
//!   and [`Devices`]), [`build`](SimulationBuilder::build)
//!   it, [`step`](Simulation::step) one sample, [`run_until`](Simulation::run_until) a time,
//!   read the state, the time and the [`last sample`](Simulation::last), or supply the input
//!   from outside ([`step_with_input`](Simulation::step_with_input)). A whole run,
//!   [`SimulationBuilder::run`], is a loop over the same step.
//! - [`Probe`]: the one way to observe a run, with static dispatch: started before the first
//!   sample, called at every sample, finished when the run ends; [`Every`] decimates a probe to
//!   every n-th sample, a pair `(A, B)` runs two.
//! - [`Stop`]: why a run ended early, typed by the stage and the plant's own error.
//! - `testing` (the feature `testing`): a double-integrator plant and conformance suites for
//!   every trait, for the tests of any crate.
//!
//! What it does not do: no vehicle, no file format, no IO, no clock. Key design decision: the
//! engine is generic over the plant, the blocks, the commands and the probe, so the step
//! inlines and allocates nothing; only what a caller chooses to put behind a probe (a file
//! writer) does work off the numerical path.
//!
//! # Example: a controller of one's own on the double integrator
//!
//! A proportional-derivative law on `testing::DoubleIntegrator`, without an observer,
//! run to half its duration with [`Simulation::run_until`] and then one sample at a time.
//!
//! ```rust
//! use cascade_core::{
//!     BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, NoObserver,
//!     Reference, Unshared, Vec3,
//! };
//! use cascade_sim::testing::{CascadeState, DoubleIntegrator, ZERO_COMMAND};
//! use cascade_sim::{ClosedLoop, Simulation, Status, Timing};
//!
//! /// u = −k_p (Ω − Ω_d) − k_d w − d̂_w.
//! struct Pd {
//!     kp: f64,
//!     kd: f64,
//! }
//!
//! impl Controller for Pd {
//!     type State = ();
//!     fn init(
//!         &self,
//!         _: &CascadeSample,
//!         _: &Reference,
//!         _: &DisturbanceEstimate,
//!     ) -> Result<(), BlockError> {
//!         Ok(())
//!     }
//!     fn step(
//!         &self,
//!         _: &mut (),
//!         y: &CascadeSample,
//!         r: &Reference,
//!         d_hat: &DisturbanceEstimate,
//!         _dt: f64,
//!     ) -> Result<ControlOutput, BlockError> {
//!         let u = -(y.omega - r.omega_d) * self.kp - y.w * self.kd - d_hat.d_w;
//!         Ok(ControlOutput {
//!             u,
//!             rate_command: Vec3::zeros(),
//!             rate_reference: Vec3::zeros(),
//!             rate_reference_dot: Vec3::zeros(),
//!             direct: None,
//!         })
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let parts = ClosedLoop {
//!         plant: Unshared(DoubleIntegrator { disturbance: |_| (Vec3::zeros(), Vec3::zeros()) }),
//!         observer: NoObserver,
//!         controller: Pd { kp: 4.0, kd: 4.0 },
//!         commands: ZERO_COMMAND,
//!     };
//!     let timing = Timing { sample_time: 1e-3, substeps: 1, duration: 10.0 };
//!     let x0 = CascadeState { omega: Vec3::new(0.3, -0.2, 0.1), w: Vec3::zeros() };
//!     let mut sim = Simulation::builder(parts, timing, x0).build()?;
//!     assert_eq!(sim.run_until(5.0, &mut ()), Status::Running); // lock-step: stop half-way
//!     let halfway = sim.state().omega.norm();
//!     while sim.step() == Status::Running {}
//!     assert!(sim.stop().is_none());
//!     assert!(sim.state().omega.norm() < halfway && halfway < 0.01);
//!     Ok(())
//! }
//! ```

mod engine;
mod probe;
mod stop;
#[cfg(feature = "testing")]
pub mod testing;
mod timing;

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

pub use engine::{BuildResult, ClosedLoop, Commands, Sampled, Simulation, SimulationBuilder};
pub use probe::{Every, Flow, Probe, ProbeError, Record};
pub use stop::{Outcome, Stage, Status, Stop, StopReason};
pub use timing::{Devices, Timing, TimingError};
