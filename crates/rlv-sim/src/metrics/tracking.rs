//! Streaming tracking metrics of one channel, and the running sums every windowed metric keeps.

use super::NO_SAMPLES;
use crate::summary::{ChannelMetrics, Metric};

/// Running sums of |x|: count, sum of squares (in sample order) and peak.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Window {
    pub(crate) n: u64,
    pub(crate) sum_sq: f64,
    pub(crate) peak: f64,
}

impl Window {
    #[inline]
    pub(crate) fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum_sq += x * x;
        self.peak = self.peak.max(x.abs());
    }

    #[inline]
    pub(crate) fn add_peak(&mut self, x: f64) {
        self.n += 1;
        self.peak = self.peak.max(x.abs());
    }

    pub(crate) fn rms(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }
}

/// Streaming tracking metrics of one channel's error e_k = Ω_k − Ω_d,k, in O(1) memory.
///
/// - Settling: the index of the last entry into the band |e| ≤ band, with the running sum of
///   squares and the peak of |e| since that entry, reset at each exit. A non-finite error is
///   outside the band. The channel is settled when the run completed inside the band and had
///   been inside it for at least the dwell (by default a quarter of the planned run,
///   [`TrackingError::with_dwell`]): an entry in the last moments of a run says nothing of
///   settling, and would make the verdict hang on the last samples.
/// - Not settled: the same sums over the last quarter of the planned run (samples from
///   N − ⌊N/4⌋ of N planned).
/// - Residual, over that last quarter: half the peak-to-peak of e; and its dominant frequency,
///   the number of crossings / 2 / the window's span, where a crossing is counted between
///   samples k − 1 and k that lie on opposite sides of the running mean of the window's
///   samples up to and including k (a streaming stand-in for the window's mean, which is known
///   only at its end: the count differs only while the running mean is still converging).
#[derive(Debug, Clone)]
pub struct TrackingError {
    h: f64,
    band: f64,
    dwell: u64,
    tail_from: u64,
    n: u64,
    entry: Option<u64>,
    settled: Window,
    tail: Window,
    tail_sum: f64,
    lo: f64,
    hi: f64,
    previous: f64,
    crossings: u64,
}

impl TrackingError {
    /// A monitor for a run of `planned_samples` samples of period `h` s, band in the error's
    /// units, and a dwell of a quarter of the planned run (⌊N/4⌋ samples of N: a channel is
    /// settled when it is in the band over the whole window of the unsettled metrics).
    pub fn new(planned_samples: u64, h: f64, band: f64) -> Self {
        Self {
            h,
            band,
            dwell: planned_samples / 4,
            tail_from: planned_samples - planned_samples / 4,
            n: 0,
            entry: None,
            settled: Window::default(),
            tail: Window::default(),
            tail_sum: 0.0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            previous: 0.0,
            crossings: 0,
        }
    }

    /// The same monitor with a dwell of `samples` samples: a channel counts as settled only
    /// when it entered the band for the last time at least that many samples before the end.
    pub fn with_dwell(mut self, samples: u64) -> Self {
        self.dwell = samples;
        self
    }

    /// The dwell, samples.
    pub fn dwell(&self) -> u64 {
        self.dwell
    }

    /// The last entry into the band, if the run completed and the channel stayed in it for
    /// the dwell.
    fn settled_at(&self, completed: bool) -> Option<u64> {
        self.entry
            .filter(|&k| completed && self.n - k >= self.dwell)
    }

    /// Takes the next sample's error.
    #[inline]
    pub fn observe(&mut self, e: f64) {
        let k = self.n;
        self.n += 1;
        if e.abs() <= self.band {
            if self.entry.is_none() {
                self.entry = Some(k);
                self.settled = Window::default();
            }
            self.settled.add(e);
        } else {
            self.entry = None;
        }
        if k >= self.tail_from {
            self.observe_tail(e);
        }
    }

    #[inline]
    pub(crate) fn observe_tail(&mut self, e: f64) {
        self.tail.add(e);
        self.tail_sum += e;
        self.lo = self.lo.min(e);
        self.hi = self.hi.max(e);
        let mean = self.tail_sum / self.tail.n as f64;
        if self.tail.n > 1 && (self.previous - mean).signum() != (e - mean).signum() {
            self.crossings += 1;
        }
        self.previous = e;
    }

    /// The channel's metrics, in degrees when the errors were in radians (`to_deg`), the
    /// settling counted only if the run `completed`.
    pub fn finish(
        &self,
        name: &str,
        completed: bool,
        to_deg: impl Fn(f64) -> f64,
    ) -> ChannelMetrics {
        if self.n == 0 {
            let none = || Metric::Unavailable(NO_SAMPLES.into());
            return ChannelMetrics {
                name: name.to_owned(),
                settle_time_s: none(),
                rms_error_deg: none(),
                max_error_deg: none(),
                residual_amplitude_deg: none(),
                residual_frequency_hz: none(),
            };
        }
        let settled = self.settled_at(completed);
        let window = if settled.is_some() {
            self.settled
        } else {
            self.tail
        };
        let no_window = || self.no_tail("an unsettled channel is measured over it");
        let no_residual = || self.no_tail("the residual needs 2 samples in it");
        let span = (self.tail.n.max(1) - 1) as f64 * self.h;
        ChannelMetrics {
            name: name.to_owned(),
            settle_time_s: self.settle_time(completed),
            rms_error_deg: Metric::when(window.n > 0, || to_deg(window.rms()), no_window),
            max_error_deg: Metric::when(window.n > 0, || to_deg(window.peak), no_window),
            residual_amplitude_deg: Metric::when(
                self.tail.n > 1,
                || to_deg(0.5 * (self.hi - self.lo)),
                no_residual,
            ),
            residual_frequency_hz: Metric::when(
                self.tail.n > 1,
                || self.crossings as f64 / 2.0 / span,
                no_residual,
            ),
        }
    }

    pub(crate) fn settle_time(&self, completed: bool) -> Metric {
        let end = self.n as f64 * self.h;
        if let Some(k) = self.settled_at(completed) {
            return Metric::of(k as f64 * self.h);
        }
        match (self.entry, completed) {
            (Some(k), true) => Metric::Unavailable(format!(
                "not settled: inside the band only for the last {} s of the run, less than the dwell of {} s",
                (self.n - k) as f64 * self.h,
                self.dwell as f64 * self.h
            )),
            (None, true) => Metric::Unavailable("not settled: outside the band at the end of the run".into()),
            (None, false) => Metric::Unavailable(format!(
                "not settled: the run stopped at t = {end} s outside the band"
            )),
            (Some(k), false) => Metric::Unavailable(format!(
                "not established: the run stopped at t = {end} s, inside the band only since t = {} s",
                k as f64 * self.h
            )),
        }
    }

    /// Why the last quarter of the planned run has too few samples.
    pub(crate) fn no_tail(&self, why: &str) -> String {
        format!(
            "the run stopped at t = {} s, before the last quarter of the planned run (from t = {} s); {why}",
            self.n as f64 * self.h,
            self.tail_from as f64 * self.h
        )
    }
}
