//! How a run ends: where a simulation is after a call, and why a run stopped early.

use cascade_core::BlockError;

use crate::probe::ProbeError;
use crate::timing::TimingError;

/// Where in the sample a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Sampling the plant (the state left the model's domain).
    Sample,
    /// Evaluating the plant's model at the measured state, the state the flight computer knows
    /// (a reading outside the model's domain).
    Measurement,
    /// Computing the control law.
    Control,
    /// Actuating the input.
    Actuation,
    /// Integrating the plant.
    Integration,
    /// Observing the sample (a probe failed, or asked to stop).
    Recording,
}

/// Why a run stopped before its end.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StopReason<E: std::error::Error + 'static> {
    /// The plant could not be evaluated: its error names the quantity (a variable outside its
    /// domain with the limit, a non-finite value, …).
    #[error(transparent)]
    Plant(E),
    /// The control law could not be evaluated (a singular matrix, a non-finite value).
    #[error(transparent)]
    Control(BlockError),
    /// A probe failed (for instance, writing the log).
    #[error(transparent)]
    Probe(ProbeError),
    /// The timing describes no run (the simulation could not start).
    #[error(transparent)]
    Timing(TimingError),
    /// A probe asked the run to end here.
    #[error("a probe asked the run to stop")]
    Requested,
    /// The run was interrupted (a probe reported an interrupt signal).
    #[error("interrupted")]
    Interrupted,
}

/// A run's early end: when, where and why. Everything observed before it is kept.
#[derive(Debug, thiserror::Error)]
#[error("run stopped at t = {:.4} s (sample {k}, during {stage:?}): {reason}", cascade_core::fmt::Num(*.t))]
pub struct Stop<E: std::error::Error + 'static> {
    /// Time of the sample, s.
    pub t: f64,
    /// Its index.
    pub k: u64,
    /// Where.
    pub stage: Stage,
    /// Why.
    pub reason: StopReason<E>,
}

/// Where a simulation is after a call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// More samples remain.
    Running,
    /// Every sample of the run's duration is done.
    Finished,
    /// The run stopped early; [`Simulation::stop`](crate::Simulation::stop) says why.
    Stopped,
}

/// What a whole run produced.
#[derive(Debug)]
pub struct Outcome<S, E: std::error::Error + 'static> {
    /// Samples completed.
    pub samples: u64,
    /// The final plant state (at the end, or at the last sample when the run stopped).
    pub final_state: S,
    /// Why the run stopped early, if it did.
    pub stop: Option<Stop<E>>,
}
