//! Observing a run: one [`Probe`] trait, started before the first sample, called at every
//! sample and finished when the run ends; decimated with [`Every`], combined as pairs.

use cascade_core::{CascadeSample, ControlOutput, DisturbanceEstimate, Reference, Vec3};

use crate::stop::Stop;
use crate::timing::Timing;

/// Everything known at one sample, after the control and actuation have been computed, for a
/// plant with state `S` and held input `I`.
///
/// Probes receive it at every sample; [`Simulation::last`](crate::Simulation::last) keeps the
/// latest one.
pub struct Record<S, I> {
    /// Sample index k.
    pub k: u64,
    /// Sample time t_k = k h, s.
    pub t: f64,
    /// Plant state at the sample.
    pub x: S,
    /// The plant's sample at the true state.
    pub sample: CascadeSample,
    /// The state the flight computer knows at the sample, from the sensing stage
    /// ([`Sensing`](cascade_core::Sensing); the true state `x` when the sensing is exact).
    pub measured: S,
    /// What the observer, the controller and the actuation saw: the plant's sample at the
    /// measured state (Ω and w as read, and the model terms there).
    pub seen: CascadeSample,
    /// The reference.
    pub reference: Reference,
    /// The estimates the controller used.
    pub estimate: DisturbanceEstimate,
    /// The controller's output (with an external input: that input, and the rate command and
    /// reference left at zero). For a direct command ([`ControlOutput::direct`]) its `u` is the
    /// u the plant says that command amounts to at this sample.
    pub control: ControlOutput,
    /// The input applied at this sample: the controller's `u` of `computation_delay` samples
    /// earlier ([`Devices`](crate::Devices); `control.u` itself without a delay); for a direct
    /// command, the u the command of that sample amounts to at this one.
    pub applied: Vec3,
    /// What the plant holds over the sample's first integration step (the actuation of
    /// `applied`, or of the direct command, through the plant's actuator dynamics if it has
    /// any).
    pub input: I,
    /// The lumped disturbances the plant actually experienced at the sample:
    /// Ω̇ − (G_Ω w + F_Ω) and ẇ − (G_w w + F_w u), u the applied input (paper notes, item 7).
    pub true_disturbance: DisturbanceEstimate,
}

impl<S: Copy, I: Copy> Clone for Record<S, I> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Copy, I: Copy> Copy for Record<S, I> {}

/// What a probe asks of the run after a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// End the run here, as planned (for instance, a condition a caller was waiting for).
    Stop,
    /// End the run here because the user asked (an interrupt signal).
    Interrupt,
}

/// Why a probe failed: the run stops at that sample, keeping everything observed before it.
///
/// The message includes the cause (a stop is reported as one line), so the cause is not also
/// returned by `source()`: it is printed once.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ProbeError {
    /// Writing `what` failed.
    #[error("writing {what} failed: {error}")]
    Io {
        /// What was being written (e.g. "the trajectory").
        what: &'static str,
        /// The IO error.
        error: std::io::Error,
    },
    /// Any other failure of the probe.
    #[error("{what} failed: {error}")]
    Other {
        /// What failed.
        what: &'static str,
        /// Why.
        error: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Observes a run, with static dispatch (the engine is generic over it).
///
/// The life of a probe in a run: [`start`](Probe::start) before the first sample, then
/// [`observe`](Probe::observe) at every sample, then [`finish`](Probe::finish) once when the run
/// ends, at its last sample or at an early stop. The engine calls them in the calls a probe is
/// given to: a whole run ([`SimulationBuilder::run`](crate::SimulationBuilder::run)) calls all
/// three; stepping calls `start` with the first sample and `finish` with the step that ends the
/// run. `start` and `finish` do nothing unless a probe needs them (metrics that record how the
/// run ended, a writer that completes its file).
///
/// `observe` returns [`Flow::Continue`] to go on, [`Flow::Stop`] or [`Flow::Interrupt`] to end
/// the run after this sample, and `Err` when the probe itself failed (the run stops and reports
/// it). Metrics at the full rate are a probe; a decimated file writer is [`Every`] over one.
pub trait Probe<S, I> {
    /// Before the first sample: the run's timing.
    #[inline]
    fn start(&mut self, timing: &Timing) {
        let _ = timing;
    }

    /// Observes one sample.
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError>;

    /// The run has ended: `samples` were completed, and `stop` says why it ended early, if it
    /// did (`None`: every sample of its duration was done).
    #[inline]
    fn finish<E: std::error::Error + 'static>(&mut self, samples: u64, stop: Option<&Stop<E>>) {
        let _ = (samples, stop);
    }
}

/// The probe that observes nothing.
impl<S, I> Probe<S, I> for () {
    #[inline]
    fn observe(&mut self, _rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        Ok(Flow::Continue)
    }
}

impl<S, I, T: Probe<S, I> + ?Sized> Probe<S, I> for &mut T {
    #[inline]
    fn start(&mut self, timing: &Timing) {
        (**self).start(timing);
    }

    #[inline]
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        (**self).observe(rec)
    }

    #[inline]
    fn finish<E: std::error::Error + 'static>(&mut self, samples: u64, stop: Option<&Stop<E>>) {
        (**self).finish(samples, stop);
    }
}

/// Two probes, both called at every sample (the first first); the run goes on only if both
/// say so.
impl<S, I, A: Probe<S, I>, B: Probe<S, I>> Probe<S, I> for (A, B) {
    #[inline]
    fn start(&mut self, timing: &Timing) {
        self.0.start(timing);
        self.1.start(timing);
    }

    #[inline]
    fn finish<E: std::error::Error + 'static>(&mut self, samples: u64, stop: Option<&Stop<E>>) {
        self.0.finish(samples, stop);
        self.1.finish(samples, stop);
    }

    #[inline]
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        let a = self.0.observe(rec)?;
        let b = self.1.observe(rec)?;
        Ok(match (a, b) {
            (Flow::Interrupt, _) | (_, Flow::Interrupt) => Flow::Interrupt,
            (Flow::Stop, _) | (_, Flow::Stop) => Flow::Stop,
            _ => Flow::Continue,
        })
    }
}

/// A probe called at every n-th sample only (k = 0, n, 2n, …): a decimated log.
#[derive(Debug, Clone)]
pub struct Every<T> {
    n: u64,
    inner: T,
}

impl<T> Every<T> {
    /// `inner` at every `n`-th sample; `n = 0` is taken as 1.
    pub fn new(n: u64, inner: T) -> Self {
        Self { n: n.max(1), inner }
    }

    /// The probe inside.
    pub fn inner(&self) -> &T {
        &self.inner
    }

    /// The probe inside, to finish it.
    pub fn into_inner(self) -> T {
        self.inner
    }
}

/// The inner probe is started and finished with the run, and observes every n-th sample.
impl<S, I, T: Probe<S, I>> Probe<S, I> for Every<T> {
    #[inline]
    fn start(&mut self, timing: &Timing) {
        self.inner.start(timing);
    }

    #[inline]
    fn finish<E: std::error::Error + 'static>(&mut self, samples: u64, stop: Option<&Stop<E>>) {
        self.inner.finish(samples, stop);
    }

    #[inline]
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        if rec.k.is_multiple_of(self.n) {
            self.inner.observe(rec)
        } else {
            Ok(Flow::Continue)
        }
    }
}
