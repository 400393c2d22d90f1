//! The timing of a run and the devices between the plant and the sampled blocks.

use cascade_devices::sensor::MAX_DELAY_SAMPLES;

/// Timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Sample period h of the observer, filter, controller and actuation, s.
    pub sample_time: f64,
    /// RK4 steps of the plant per sample (0 is taken as 1).
    pub substeps: u32,
    /// Duration, s.
    pub duration: f64,
}

impl Timing {
    /// Number of samples in the run: duration / h, rounded.
    pub fn samples(&self) -> u64 {
        (self.duration / self.sample_time).round() as u64
    }

    /// Checks that the timing describes a run: h finite and > 0, the duration finite and ≥ 0,
    /// and the sample count representable.
    pub fn check(&self) -> Result<(), TimingError> {
        let (h, d) = (self.sample_time, self.duration);
        if !(h.is_finite() && h > 0.0) {
            return Err(TimingError::SampleTime(h));
        }
        if !(d.is_finite() && d >= 0.0) {
            return Err(TimingError::Duration(d));
        }
        let n = (d / h).round();
        if !(n < u64::MAX as f64) {
            return Err(TimingError::TooManySamples { samples: n });
        }
        Ok(())
    }
}

/// The delay of the computation between the sampled blocks and the plant. The default is
/// none: the input acts at its own sample. (The sensors are the simulation's
/// [`Sensing`](cascade_core::Sensing) stage: [`SimulationBuilder::sensing`](crate::SimulationBuilder::sensing).)
///
/// The input computed at sample k is applied at sample k + `computation_delay` (until then, the
/// first sample's input: the loop is taken as running before t = 0), and the observer's
/// prediction uses the input actually applied, which the flight computer knows.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Devices {
    /// Whole samples between a control output and its application (0: at its own sample).
    pub computation_delay: u32,
}

/// Why a [`Timing`] describes no run.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TimingError {
    /// The sample time is not finite and positive.
    #[error("sample time h = {0} s must be finite and > 0")]
    SampleTime(f64),
    /// The duration is not finite and non-negative.
    #[error("duration = {0} s must be finite and ≥ 0")]
    Duration(f64),
    /// The computation delay is longer than a run may hold.
    #[error("computation delay = {0} samples is more than the {MAX_DELAY_SAMPLES} a run holds; shorten it")]
    ComputationDelay(u32),
    /// duration / h does not fit a sample counter.
    #[error("duration / h = {samples:e} samples is more than a run can count; lengthen h or shorten the run")]
    TooManySamples {
        /// duration / h.
        samples: f64,
    },
}
