//! The closed-loop engine for any plant in the cascade form of Yang et al. (IJCAS 2022),
//! Eqs. (21)–(22).
//!
//! One job: run a [`Plant`](cascade_core::Plant) under a sampled
//! [`Observer`](cascade_core::Observer) and [`Controller`](cascade_core::Controller), the way a
//! flight computer runs them: at every sample the blocks see the plant's
//! [`CascadeSample`](cascade_core::CascadeSample), the controller's input is actuated and held
//! (zero-order hold), and the plant is integrated with classical RK4 at a fixed sub-step.
//!
//! - [`Simulation`]: the lock-step API — create it, [`step`](Simulation::step) one sample,
//!   [`run_until`](Simulation::run_until) a time, read the state, the time and the
//!   [`last sample`](Simulation::last), or supply the input from outside
//!   ([`step_with_input`](Simulation::step_with_input)). [`Simulation::run`] is a loop over
//!   the same step.
//! - [`Probe`]: the one way to observe a run, called at every sample with static dispatch;
//!   [`Every`] decimates a probe to every n-th sample, a pair `(A, B)` runs two.
//! - [`Stop`]: why a run ended early, typed by the stage and the plant's own error.
//! - [`testing`]: a double-integrator plant and conformance suites for every trait, for the
//!   tests of any crate.
//!
//! What it does not do: no vehicle, no file format, no IO, no clock. Key design decision: the
//! engine is generic over the plant, the blocks, the commands and the probe, so the step
//! inlines and allocates nothing; only what a caller chooses to put behind a probe (a file
//! writer) does work off the numerical path.

mod engine;
mod probe;
pub mod testing;

pub use engine::{
    ClosedLoop, Commands, Outcome, Sampled, Simulation, Stage, Status, Stop, StopReason, Timing,
    TimingError,
};
pub use probe::{Every, Flow, Probe, ProbeError, Record};
