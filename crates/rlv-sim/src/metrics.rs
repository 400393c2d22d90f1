//! Metrics computed inside the run at the full sample rate (decimated logs alias chattering;
//! paper notes, item 25).
//!
//! Every metric is streaming: the monitor holds a fixed set of running sums, peaks and counts,
//! sized at construction, and observing a sample neither allocates nor grows anything, so a run
//! of any length needs the same memory.
//!
//! A metric is a [`Metric`]: a finite number, or the reason it has none. A window with no
//! sample (a run that stopped at its first sample, a run that ended before the window opened)
//! gives [`Metric::Unavailable`] with the reason, never 0; a value that overflowed or became NaN
//! gives [`Metric::NonFinite`], and [`Summary::non_finite`] lists where.

use std::fmt;

use cascade_sim::{Flow, Probe, ProbeError, Record, Stage, Stop, StopReason};
use rlv_dynamics::{idx, RlvInput, State};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One number of the summary: a finite value, or why there is none.
///
/// In `summary.json` a value is a plain number; an unavailable metric is
/// `{"unavailable": "reason"}` and a non-finite one `{"non_finite": "NaN" | "inf" | "-inf"}`.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// A finite value.
    Value(f64),
    /// No value: its window holds no sample (the reason says which window and why).
    Unavailable(String),
    /// The computation gave a non-finite number (an overflow or a NaN in the run's signals).
    NonFinite(f64),
}

impl Metric {
    /// `v` as a metric: [`Metric::Value`] when finite, [`Metric::NonFinite`] otherwise.
    pub fn of(v: f64) -> Self {
        if v.is_finite() {
            Metric::Value(v)
        } else {
            Metric::NonFinite(v)
        }
    }

    /// [`Metric::of`] the value when its window holds a sample, else unavailable with `reason`.
    fn when(available: bool, value: impl FnOnce() -> f64, reason: impl FnOnce() -> String) -> Self {
        if available {
            Metric::of(value())
        } else {
            Metric::Unavailable(reason())
        }
    }

    /// The value, if finite and available.
    pub fn value(&self) -> Option<f64> {
        match self {
            Metric::Value(v) if v.is_finite() => Some(*v),
            _ => None,
        }
    }

    /// `f` of the value ([`Metric::of`]), or the same reason.
    pub fn map(&self, f: impl FnOnce(f64) -> f64) -> Metric {
        match self.value() {
            Some(v) => Metric::of(f(v)),
            None => self.clone(),
        }
    }

    /// Why there is no value, if there is none.
    pub fn reason(&self) -> Option<String> {
        match self {
            Metric::Value(v) if v.is_finite() => None,
            Metric::Unavailable(r) => Some(r.clone()),
            Metric::Value(v) | Metric::NonFinite(v) => Some(format!("non-finite value {v}")),
        }
    }

    /// Whether the metric is a non-finite number (flagged in [`Summary::non_finite`]).
    pub fn is_non_finite(&self) -> bool {
        matches!(self, Metric::Value(v) | Metric::NonFinite(v) if !v.is_finite())
    }
}

/// Unavailable: the field is absent from a `summary.json` written before it was recorded.
impl Default for Metric {
    fn default() -> Self {
        Metric::Unavailable("absent from a summary written before this metric was recorded".into())
    }
}

/// "—" within the formatter's width. The precision, which is the value's, is not applied: a
/// string's precision truncates, and `{:.0}` would print nothing.
fn pad_dash(f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match f.width() {
        Some(w) => write!(f, "{:>w$}", "—"),
        None => f.write_str("—"),
    }
}

/// The value with the formatter's precision; "—" when unavailable.
impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::Value(v) | Metric::NonFinite(v) => fmt::Display::fmt(v, f),
            Metric::Unavailable(_) => pad_dash(f),
        }
    }
}

/// The value in scientific notation with the formatter's precision; "—" when unavailable.
impl fmt::LowerExp for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::Value(v) | Metric::NonFinite(v) => fmt::LowerExp::fmt(v, f),
            Metric::Unavailable(_) => pad_dash(f),
        }
    }
}

/// Ordered when both are values (so `a < b` is false when either is missing).
impl PartialOrd for Metric {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.value()?.partial_cmp(&other.value()?)
    }
}

impl Serialize for Metric {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Metric::Value(v) if v.is_finite() => s.serialize_f64(*v),
            Metric::Unavailable(reason) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("unavailable", reason)?;
                m.end()
            }
            Metric::Value(v) | Metric::NonFinite(v) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("non_finite", &v.to_string())?;
                m.end()
            }
        }
    }
}

/// The three shapes of a metric in `summary.json`.
#[derive(Deserialize)]
#[serde(untagged)]
enum MetricRepr {
    Number(f64),
    Unavailable { unavailable: String },
    NonFinite { non_finite: String },
}

impl<'de> Deserialize<'de> for Metric {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(match MetricRepr::deserialize(d)? {
            MetricRepr::Number(v) => Metric::of(v),
            MetricRepr::Unavailable { unavailable } => Metric::Unavailable(unavailable),
            MetricRepr::NonFinite { non_finite } => {
                Metric::NonFinite(non_finite.parse().unwrap_or(f64::NAN))
            }
        })
    }
}

/// Tracking quality of one attitude channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelMetrics {
    /// α, β or μ.
    pub name: String,
    /// Time of the last entry into the band, after which |Ω − Ω_d| stays within it to the end
    /// of a completed run, s (unavailable: outside the band at the end, or the run stopped).
    pub settle_time_s: Metric,
    /// RMS tracking error after settling (or over the last quarter of the planned run if not
    /// settled), deg.
    pub rms_error_deg: Metric,
    /// Maximum |error| over the same window, deg.
    pub max_error_deg: Metric,
    /// Half the peak-to-peak of the error over the last quarter of the planned run, deg.
    pub residual_amplitude_deg: Metric,
    /// Dominant frequency of that residual: crossings of the running mean / 2 / window, Hz
    /// (see [`TrackingError`]).
    pub residual_frequency_hz: Metric,
}

/// Estimation quality of one loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimateMetrics {
    /// RMS ‖d̂ − d‖ over the window from `estimate_from_s` on: √(Σ ‖d̂ − d‖² / N), N the
    /// samples in the window, in the loop's units.
    pub rms_error: Metric,
    /// The same of ‖d‖.
    pub rms_truth: Metric,
    /// rms_error / rms_truth (unavailable when the true disturbance is zero over the window).
    pub relative: Metric,
    /// The same ratio with the estimate paired with the truth one sample earlier,
    /// √(Σ ‖d̂_k − d_{k−1}‖² / Σ ‖d_k‖²): below `relative` when the estimate lags by a sample.
    #[serde(default)]
    pub relative_previous_sample: Metric,
    /// RMS ‖d_k − d_{k−1}‖ over the window, in the loop's units: how much the truth changes
    /// from one sample to the next (a causal estimate cannot follow more than this).
    #[serde(default)]
    pub rms_truth_step: Metric,
    /// RMS ½‖k_k − k_{k−1}‖ over the window, k the known rate of the loop (G_Ω w + F_Ω, or
    /// G_w w + F_w u with the input held over the interval): the error, per unit time, of the
    /// forward-Euler prediction h·k_{k−1} of the known part's increment over one interval
    /// (trapezoidal estimate). A one-step estimate of d carries this error.
    #[serde(default)]
    pub rms_euler_defect: Metric,
}

/// Finite-time convergence of one loop of the observer (Theorem 1), measured on d̂ − d.
///
/// The ball: ‖d̂ − d‖ ≤ `ball_radius`, the smallest radius of the ladder d̄·2^(−j/2)
/// (j = 0, 1, …; d̄ the scenario's bound on ‖d‖) at or above [`BALL_FRACTION`] of the RMS of
/// the truth from `estimate_from_s` on. The ladder lets the run keep, in fixed memory, the last
/// exit from every radius, so that the radius can be chosen at the end from the RMS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceMetrics {
    /// The ball's radius, in the loop's units.
    pub ball_radius: Metric,
    /// Time from which ‖d̂ − d‖ stays in the ball to the end of a completed run, s.
    pub entry_time_s: Metric,
    /// The bound of the proof of Theorem 1 (after Eq. (36)) at the observer's error after its
    /// first sample, A = h·d(0) (with Z(0) = x(0), A(0) = 0 and the bound would be 0 s), s.
    pub bound_s: Metric,
    /// The switching gain α of condition (29).
    pub alpha: Metric,
    /// Peak ‖d‖ over the run, in the loop's units: condition (29) asks α ≥ it.
    pub peak_truth: Metric,
}

/// The ball of [`ConvergenceMetrics`] is the smallest ladder radius at or above this fraction of
/// the RMS truth.
pub const BALL_FRACTION: f64 = 0.1;

/// Radii in the ladder of [`ConvergenceMetrics`]: d̄ down to d̄·2^(−(BALL_RADII−1)/2).
const BALL_RADII: usize = 80;

/// Activity of one control surface: its deflection rate (δ_k − δ_{k−1})/h.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeflectionMetrics {
    /// δ_a, δ_f or δ_t.
    pub name: String,
    /// RMS deflection rate over the first 5 s, rad/s.
    pub rms_rate_first_5s_radps: Metric,
    /// RMS deflection rate over the last 5 s of the planned run, rad/s.
    pub rms_rate_last_5s_radps: Metric,
    /// Peak |deflection rate| over the first 5 s, rad/s.
    pub peak_rate_first_5s_radps: Metric,
    /// Peak |deflection rate| over the last 5 s of the planned run, rad/s.
    pub peak_rate_last_5s_radps: Metric,
}

/// One commanded moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MomentMetrics {
    /// Peak |u_i|, N·m.
    pub peak_nm: Metric,
    /// Total variation Σ|u_i(k+1) − u_i(k)| over the run, N·m (a chattering index).
    pub total_variation_nm: Metric,
    /// The variation from t = 1 s on, per second of the run after 1 s, N·m/s.
    pub variation_rate_after_1s_nmps: Metric,
    /// Peak |u_i| over the first 2 s, N·m.
    pub peak_first_2s_nm: Metric,
    /// Peak |u_i| from 5 s on, N·m.
    pub peak_after_5s_nm: Metric,
}

/// One elastic mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ElasticMetrics {
    /// Peak |η_i| over the run.
    pub peak: Metric,
    /// Peak |η_i| over the first 5 s.
    pub peak_first_5s: Metric,
    /// Peak |η_i| over the last 5 s of the planned run.
    pub peak_last_5s: Metric,
    /// Peak |η̇_i| over the run, 1/s.
    pub peak_rate_per_s: Metric,
    /// Peak |η̇_i| over the first 5 s, 1/s.
    #[serde(default)]
    pub rate_peak_first_5s: Metric,
    /// Peak |η̇_i| over the last 5 s of the planned run, 1/s.
    #[serde(default)]
    pub rate_peak_last_5s: Metric,
}

/// Allocation and saturation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SaturationMetrics {
    /// Fraction of samples with [δ_a, δ_f, δ_t] at a limit.
    pub fraction: [Metric; 3],
    /// Fraction of samples with any surface at a limit.
    pub fraction_any: Metric,
    /// Time with any surface at a limit, s.
    pub time_s: f64,
    /// RMS ‖commanded − rigid aerodynamic moment‖ at the allocated deflections, N·m.
    pub rms_allocation_error_nm: Metric,
    /// Fraction of samples with the actuator of [δ_a, δ_f, δ_t] at its rate limit over the
    /// sample's first integration step (0 without actuator dynamics).
    #[serde(default = "zero3")]
    pub fraction_rate_limited: [Metric; 3],
}

/// Read from a summary written before the field existed: no actuator was rate limited.
fn zero3() -> [Metric; 3] {
    [0, 1, 2].map(|_| Metric::Value(0.0))
}

/// Wall-clock performance (filled by the caller; the library reads no clock).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Performance {
    /// Samples run.
    pub steps: u64,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Simulated time / wall time.
    pub real_time_factor: f64,
}

/// What stopped a run early ([`StopReason`], typed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StopKind {
    /// The plant could not be evaluated (the state left the model's domain, a non-finite value).
    Plant,
    /// The control law could not be evaluated.
    Control,
    /// A probe failed (for instance, writing the trajectory).
    Probe,
    /// The timing describes no run.
    Timing,
    /// A probe asked the run to end.
    Requested,
    /// The run was interrupted (a signal).
    Interrupted,
    /// A reason this version does not know.
    Other,
}

/// Where in the sample a run stopped ([`Stage`], serializable).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StopStage {
    /// Sampling the plant.
    Sample,
    /// Computing the control law.
    Control,
    /// Actuating the input.
    Actuation,
    /// Integrating the plant.
    Integration,
    /// Observing the sample.
    Recording,
}

/// A run's early end, as the summary records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopSummary {
    /// What stopped it.
    pub kind: StopKind,
    /// Time of the sample, s.
    pub t_s: f64,
    /// Index of the sample.
    pub sample: u64,
    /// Where in the sample.
    pub stage: StopStage,
    /// The whole message (when, where and why).
    pub message: String,
}

impl StopSummary {
    /// The summary of `stop`.
    pub fn of<E: std::error::Error + 'static>(stop: &Stop<E>) -> Self {
        let kind = match stop.reason {
            StopReason::Plant(_) => StopKind::Plant,
            StopReason::Control(_) => StopKind::Control,
            StopReason::Probe(_) => StopKind::Probe,
            StopReason::Timing(_) => StopKind::Timing,
            StopReason::Requested => StopKind::Requested,
            StopReason::Interrupted => StopKind::Interrupted,
            _ => StopKind::Other,
        };
        let stage = match stop.stage {
            Stage::Sample => StopStage::Sample,
            Stage::Control => StopStage::Control,
            Stage::Actuation => StopStage::Actuation,
            Stage::Integration => StopStage::Integration,
            Stage::Recording => StopStage::Recording,
        };
        Self {
            kind,
            t_s: stop.t,
            sample: stop.k,
            stage,
            message: stop.to_string(),
        }
    }
}

/// The whole summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Why it stopped early (what, when, where, and the message), if it did.
    pub stop: Option<StopSummary>,
    /// Samples completed.
    pub samples: u64,
    /// Simulated time, s.
    pub simulated_time_s: f64,
    /// Tracking band used for the settling times, deg.
    pub settle_band_deg: f64,
    /// α, β, μ.
    pub channels: Vec<ChannelMetrics>,
    /// d_Ω estimate.
    pub d_omega_estimate: EstimateMetrics,
    /// d_w estimate.
    pub d_w_estimate: EstimateMetrics,
    /// Roll, pitch, yaw moment commands.
    pub moments: Vec<MomentMetrics>,
    /// η₁, η₂, η₃.
    pub elastic: Vec<ElasticMetrics>,
    /// δ_a, δ_f, δ_t (in paper mode, the allocation's deflections).
    #[serde(default)]
    pub deflections: Vec<DeflectionMetrics>,
    /// The observer's convergence, attitude loop (d_Ω) then rate loop (d_w); empty in summaries
    /// written before it was recorded.
    #[serde(default)]
    pub observer_convergence: Vec<ConvergenceMetrics>,
    /// Peak |p|, |q|, |r| over the first 2 s, rad/s.
    pub rate_peak_first_2s_radps: [Metric; 3],
    /// Peak |p|, |q|, |r| from 5 s on, rad/s.
    pub rate_peak_after_5s_radps: [Metric; 3],
    /// Saturation.
    pub saturation: SaturationMetrics,
    /// Paths of the metrics whose value is not finite (`channels[1].rms_error_deg`); empty when
    /// every number is finite.
    pub non_finite: Vec<String>,
    /// Performance.
    pub performance: Performance,
    /// The domain policy and the samples off each aerodynamic table's grid (absent from
    /// summaries written before it was reported).
    #[serde(default)]
    pub domain: rlv_scenario::domain::DomainReport,
}

impl Summary {
    /// Every metric with its path in `summary.json` (`moments[2].peak_nm`).
    pub fn metrics(&self) -> Vec<(String, &Metric)> {
        let mut out = Vec::new();
        for (i, c) in self.channels.iter().enumerate() {
            let fields = [
                ("settle_time_s", &c.settle_time_s),
                ("rms_error_deg", &c.rms_error_deg),
                ("max_error_deg", &c.max_error_deg),
                ("residual_amplitude_deg", &c.residual_amplitude_deg),
                ("residual_frequency_hz", &c.residual_frequency_hz),
            ];
            push_fields(&mut out, &format!("channels[{i}]"), fields);
        }
        for (name, e) in [
            ("d_omega_estimate", &self.d_omega_estimate),
            ("d_w_estimate", &self.d_w_estimate),
        ] {
            let fields = [
                ("rms_error", &e.rms_error),
                ("rms_truth", &e.rms_truth),
                ("relative", &e.relative),
                ("relative_previous_sample", &e.relative_previous_sample),
                ("rms_truth_step", &e.rms_truth_step),
                ("rms_euler_defect", &e.rms_euler_defect),
            ];
            push_fields(&mut out, name, fields);
        }
        for (i, c) in self.observer_convergence.iter().enumerate() {
            let fields = [
                ("ball_radius", &c.ball_radius),
                ("entry_time_s", &c.entry_time_s),
                ("bound_s", &c.bound_s),
                ("alpha", &c.alpha),
                ("peak_truth", &c.peak_truth),
            ];
            push_fields(&mut out, &format!("observer_convergence[{i}]"), fields);
        }
        for (i, d) in self.deflections.iter().enumerate() {
            let fields = [
                ("rms_rate_first_5s_radps", &d.rms_rate_first_5s_radps),
                ("rms_rate_last_5s_radps", &d.rms_rate_last_5s_radps),
                ("peak_rate_first_5s_radps", &d.peak_rate_first_5s_radps),
                ("peak_rate_last_5s_radps", &d.peak_rate_last_5s_radps),
            ];
            push_fields(&mut out, &format!("deflections[{i}]"), fields);
        }
        for (i, m) in self.moments.iter().enumerate() {
            let fields = [
                ("peak_nm", &m.peak_nm),
                ("total_variation_nm", &m.total_variation_nm),
                (
                    "variation_rate_after_1s_nmps",
                    &m.variation_rate_after_1s_nmps,
                ),
                ("peak_first_2s_nm", &m.peak_first_2s_nm),
                ("peak_after_5s_nm", &m.peak_after_5s_nm),
            ];
            push_fields(&mut out, &format!("moments[{i}]"), fields);
        }
        for (i, e) in self.elastic.iter().enumerate() {
            let fields = [
                ("peak", &e.peak),
                ("peak_first_5s", &e.peak_first_5s),
                ("peak_last_5s", &e.peak_last_5s),
                ("peak_rate_per_s", &e.peak_rate_per_s),
                ("rate_peak_first_5s", &e.rate_peak_first_5s),
                ("rate_peak_last_5s", &e.rate_peak_last_5s),
            ];
            push_fields(&mut out, &format!("elastic[{i}]"), fields);
        }
        push_array(
            &mut out,
            "rate_peak_first_2s_radps",
            &self.rate_peak_first_2s_radps,
        );
        push_array(
            &mut out,
            "rate_peak_after_5s_radps",
            &self.rate_peak_after_5s_radps,
        );
        push_array(&mut out, "saturation.fraction", &self.saturation.fraction);
        push_array(
            &mut out,
            "saturation.fraction_rate_limited",
            &self.saturation.fraction_rate_limited,
        );
        let s = &self.saturation;
        let fields = [
            ("fraction_any", &s.fraction_any),
            ("rms_allocation_error_nm", &s.rms_allocation_error_nm),
        ];
        push_fields(&mut out, "saturation", fields);
        out
    }
}

fn push_fields<'a, const N: usize>(
    out: &mut Vec<(String, &'a Metric)>,
    prefix: &str,
    fields: [(&str, &'a Metric); N],
) {
    out.extend(fields.map(|(name, m)| (format!("{prefix}.{name}"), m)));
}

fn push_array<'a>(out: &mut Vec<(String, &'a Metric)>, name: &str, values: &'a [Metric; 3]) {
    out.extend(
        values
            .iter()
            .enumerate()
            .map(|(i, m)| (format!("{name}[{i}]"), m)),
    );
}

/// Running sums of |x|: count, sum of squares (in sample order) and peak.
#[derive(Debug, Clone, Copy, Default)]
struct Window {
    n: u64,
    sum_sq: f64,
    peak: f64,
}

impl Window {
    #[inline]
    fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum_sq += x * x;
        self.peak = self.peak.max(x.abs());
    }

    #[inline]
    fn add_peak(&mut self, x: f64) {
        self.n += 1;
        self.peak = self.peak.max(x.abs());
    }

    fn rms(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }
}

/// Streaming tracking metrics of one channel's error e_k = Ω_k − Ω_d,k, in O(1) memory.
///
/// - Settling: the index of the last entry into the band |e| ≤ band, with the running sum of
///   squares and the peak of |e| since that entry, reset at each exit. A non-finite error is
///   outside the band. The channel is settled when the run completed inside the band.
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
    /// units.
    pub fn new(planned_samples: u64, h: f64, band: f64) -> Self {
        Self {
            h,
            band,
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
    fn observe_tail(&mut self, e: f64) {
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
        let settled = self.entry.filter(|_| completed);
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

    fn settle_time(&self, completed: bool) -> Metric {
        let end = self.n as f64 * self.h;
        match (self.entry, completed) {
            (Some(k), true) => Metric::of(k as f64 * self.h),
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
    fn no_tail(&self, why: &str) -> String {
        format!(
            "the run stopped at t = {} s, before the last quarter of the planned run (from t = {} s); {why}",
            self.n as f64 * self.h,
            self.tail_from as f64 * self.h
        )
    }
}

/// The last exit of ‖d̂ − d‖ from every radius of the ladder d̄·2^(−j/2), j < [`BALL_RADII`],
/// in O(1) per sample: a sample outside radius j is outside every larger j too, so the run
/// records the sample only at the largest radius it exceeds (`exits[j]`), and the last exit
/// from radius j is the latest of `exits[0..=j]`.
#[derive(Debug, Clone)]
struct BallLadder {
    /// d̄·2^(−j/2), j < [`BALL_RADII`], decreasing (computed once: a sample only compares).
    radii: [f64; BALL_RADII],
    exits: [Option<u64>; BALL_RADII],
}

impl BallLadder {
    fn new(top: f64) -> Self {
        Self {
            radii: std::array::from_fn(|j| top * (-(j as f64) / 2.0).exp2()),
            exits: [None; BALL_RADII],
        }
    }

    /// Radius j of the ladder.
    fn radius(&self, j: usize) -> f64 {
        self.radii[j]
    }

    /// Takes the error norm `e` of sample `k`: it leaves every radius below `e`.
    #[inline]
    fn observe(&mut self, k: u64, e: f64) {
        if e <= 0.0 {
            return;
        }
        // The first radius below e (the radii decrease), by bisection; a NaN is outside them all.
        let j = self.radii.partition_point(|&r| r >= e);
        if j < BALL_RADII {
            self.exits[j] = Some(k);
        }
    }

    /// The smallest radius at or above `target`, with the last sample outside it; the ladder's
    /// top when `target` exceeds it, and its smallest radius when `target` is below them all.
    fn ball(&self, target: f64) -> (f64, Option<u64>) {
        let j = (0..BALL_RADII)
            .take_while(|&j| self.radius(j) >= target)
            .last()
            .unwrap_or(0);
        (
            self.radius(j),
            self.exits[..=j].iter().flatten().max().copied(),
        )
    }
}

/// What the convergence metric of one observer loop needs from the scenario: the bound d̄ on
/// ‖d‖ (the ladder's top) and the FTSMDO gains (none for another observer).
#[derive(Debug, Clone, Copy)]
pub struct ObserverLoop {
    /// d̄, in the loop's units.
    pub bound: f64,
    /// The loop's gains, if the observer is an FTSMDO.
    pub gains: Option<sm_observers::FtsmdoGains>,
}

/// The streaming state of one loop's convergence metric.
#[derive(Debug, Clone)]
struct Convergence {
    spec: ObserverLoop,
    ladder: BallLadder,
    first_truth: Option<f64>,
    peak_truth: f64,
}

impl Convergence {
    fn new(spec: ObserverLoop) -> Self {
        Self {
            spec,
            ladder: BallLadder::new(spec.bound),
            first_truth: None,
            peak_truth: 0.0,
        }
    }

    #[inline]
    fn observe(&mut self, k: u64, error: f64, truth: f64) {
        self.ladder.observe(k, error);
        self.first_truth.get_or_insert(truth);
        self.peak_truth = self.peak_truth.max(truth);
    }
}

/// The reason of every metric of a run that observed no sample.
const NO_SAMPLES: &str = "no samples: the run stopped at its first sample";

/// The full-rate monitor: fixed running sums, peaks and counts; observing a sample does not
/// allocate, and the memory does not depend on the run's length.
pub struct RlvMetrics {
    h: f64,
    band: f64,
    estimate_from: f64,
    tracking: [TrackingError; 3],
    est: [[f64; 2]; 2],
    est_n: u64,
    moment_peak: [Window; 3],
    moment_tv: [f64; 3],
    moment_tv_after: [f64; 3],
    after_1s: u64,
    moment_early: [Window; 3],
    moment_late: [Window; 3],
    rate_early: [Window; 3],
    rate_late: [Window; 3],
    prev_u: Option<[f64; 3]>,
    eta_peak: [Window; 3],
    eta_first: [Window; 3],
    eta_last: [Window; 3],
    eta_rate_peak: [Window; 3],
    eta_rate_first: [Window; 3],
    eta_rate_last: [Window; 3],
    deflection_first: [Window; 3],
    deflection_last: [Window; 3],
    prev_deflection: Option<[f64; 3]>,
    prev_truth: Option<[cascade_core::Vec3; 2]>,
    prev_known: [cascade_core::Vec3; 2],
    /// Per loop, over the window's samples with a previous sample: Σ‖d̂_k − d_{k−1}‖²,
    /// Σ‖d_k − d_{k−1}‖², Σ‖d_k‖², Σ¼‖k_k − k_{k−1}‖².
    est_prev: [[f64; 4]; 2],
    est_prev_n: u64,
    convergence: [Convergence; 2],
    last5_from: f64,
    sat: [u64; 3],
    sat_any: u64,
    rate_limited: [u64; 3],
    alloc2: f64,
    n: u64,
}

impl RlvMetrics {
    /// A monitor for `samples` planned samples of period `h` s, band in rad, estimates averaged
    /// from `estimate_from` s on.
    pub fn new(samples: u64, h: f64, band: f64, estimate_from: f64) -> Self {
        let w = [Window::default(); 3];
        Self {
            h,
            band,
            estimate_from,
            tracking: std::array::from_fn(|_| TrackingError::new(samples, h, band)),
            est: [[0.0; 2]; 2],
            est_n: 0,
            moment_peak: w,
            moment_tv: [0.0; 3],
            moment_tv_after: [0.0; 3],
            after_1s: 0,
            moment_early: w,
            moment_late: w,
            rate_early: w,
            rate_late: w,
            prev_u: None,
            eta_peak: w,
            eta_first: w,
            eta_last: w,
            eta_rate_peak: w,
            eta_rate_first: w,
            eta_rate_last: w,
            deflection_first: w,
            deflection_last: w,
            prev_deflection: None,
            prev_truth: None,
            prev_known: [cascade_core::Vec3::zeros(); 2],
            est_prev: [[0.0; 4]; 2],
            est_prev_n: 0,
            convergence: [ObserverLoop {
                bound: 1.0,
                gains: None,
            }; 2]
                .map(Convergence::new),
            last5_from: samples as f64 * h - 5.0,
            sat: [0; 3],
            sat_any: 0,
            rate_limited: [0; 3],
            alloc2: 0.0,
            n: 0,
        }
    }
}

impl RlvMetrics {
    /// The observer's loops (attitude, rate) for the convergence metrics of Theorem 1; without
    /// them the ladder's top is 1 in each loop's units and no bound is computed.
    pub fn with_observer(mut self, loops: [ObserverLoop; 2]) -> Self {
        self.convergence = loops.map(Convergence::new);
        self
    }
}

impl Probe<State, RlvInput> for RlvMetrics {
    #[inline]
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        let t = r.t;
        let e = r.sample.omega - r.reference.omega_d;
        for (channel, e) in self.tracking.iter_mut().zip(e.iter()) {
            channel.observe(*e);
        }
        if t >= self.estimate_from {
            self.observe_estimates(r);
        }
        self.observe_convergence(r);
        self.observe_deflections(t, &r.input.deflections);
        let u = r.control.u;
        if t >= 1.0 {
            self.after_1s += 1;
        }
        for i in 0..3 {
            self.moment_peak[i].add_peak(u[i]);
            let w = r.sample.w[i];
            if t < 2.0 {
                self.moment_early[i].add_peak(u[i]);
                self.rate_early[i].add_peak(w);
            }
            if t >= 5.0 {
                self.moment_late[i].add_peak(u[i]);
                self.rate_late[i].add_peak(w);
            }
            if let Some(p) = self.prev_u {
                let dv = (u[i] - p[i]).abs();
                self.moment_tv[i] += dv;
                if t >= 1.0 {
                    self.moment_tv_after[i] += dv;
                }
            }
            self.observe_elastic(i, t, r.x[idx::ETA + i], r.x[idx::ETA_DOT + i]);
            self.sat[i] += r.input.saturated[i] as u64;
            self.rate_limited[i] += r.input.rate_limited[i] as u64;
        }
        self.sat_any += r.input.saturated.iter().any(|s| *s) as u64;
        self.alloc2 += r.input.allocation_error.norm_squared();
        self.prev_u = Some([u[0], u[1], u[2]]);
        self.n += 1;
        Ok(Flow::Continue)
    }
}

impl RlvMetrics {
    #[inline]
    fn observe_estimates(&mut self, r: &Record<State, RlvInput>) {
        let pairs = [
            (r.estimate.d_omega, r.true_disturbance.d_omega),
            (r.estimate.d_w, r.true_disturbance.d_w),
        ];
        for (acc, (est, truth)) in self.est.iter_mut().zip(pairs) {
            acc[0] += (est - truth).norm_squared();
            acc[1] += truth.norm_squared();
        }
        self.est_n += 1;
    }

    /// The convergence ladders, every sample; then, in the window, the estimate paired with
    /// the truth one sample earlier.
    #[inline]
    fn observe_convergence(&mut self, r: &Record<State, RlvInput>) {
        let truth = [r.true_disturbance.d_omega, r.true_disturbance.d_w];
        let est = [r.estimate.d_omega, r.estimate.d_w];
        for i in 0..2 {
            let e = (est[i] - truth[i]).norm();
            self.convergence[i].observe(r.k, e, truth[i].norm());
        }
        let w = &r.sample.w;
        let held = self
            .prev_u
            .map_or(r.control.u, |u| cascade_core::Vec3::new(u[0], u[1], u[2]));
        let attitude = r.sample.terms.attitude_drift(w);
        let known = [attitude, r.sample.terms.rate_drift(w, &held)];
        if let (Some(prev), true) = (self.prev_truth, r.t >= self.estimate_from) {
            for (i, acc) in self.est_prev.iter_mut().enumerate() {
                acc[0] += (est[i] - prev[i]).norm_squared();
                acc[1] += (truth[i] - prev[i]).norm_squared();
                acc[2] += truth[i].norm_squared();
                acc[3] += 0.25 * (known[i] - self.prev_known[i]).norm_squared();
            }
            self.est_prev_n += 1;
        }
        self.prev_truth = Some(truth);
        self.prev_known = [attitude, r.sample.terms.rate_drift(w, &r.control.u)];
    }

    #[inline]
    fn observe_deflections(&mut self, t: f64, d: &rlv_aero::Deflections) {
        let now = [d.aileron, d.flap, d.tail];
        if let Some(prev) = self.prev_deflection {
            for i in 0..3 {
                let rate = (now[i] - prev[i]) / self.h;
                if t < 5.0 {
                    self.deflection_first[i].add(rate);
                }
                if t >= self.last5_from {
                    self.deflection_last[i].add(rate);
                }
            }
        }
        self.prev_deflection = Some(now);
    }

    #[inline]
    fn observe_elastic(&mut self, i: usize, t: f64, eta: f64, eta_dot: f64) {
        self.eta_peak[i].add_peak(eta);
        self.eta_rate_peak[i].add_peak(eta_dot);
        if t < 5.0 {
            self.eta_first[i].add_peak(eta);
            self.eta_rate_first[i].add_peak(eta_dot);
        }
        if t >= self.last5_from {
            self.eta_last[i].add_peak(eta);
            self.eta_rate_last[i].add_peak(eta_dot);
        }
    }
}

impl RlvMetrics {
    /// The summary; `stop` is why the run ended early, if it did.
    pub fn finish<E: std::error::Error + 'static>(
        &self,
        scenario: &str,
        stop: Option<&Stop<E>>,
    ) -> Summary {
        self.finish_so_far(scenario, stop, stop.is_none())
    }

    /// The summary of the samples measured so far, for a run that may still be going:
    /// `completed` says whether it reached its last sample. A run not completed (still going,
    /// or stopped by `stop`) is summarised as a stopped one is: no settle times, the residuals
    /// over the part of the planned run's last quarter it has reached, and the messages of the
    /// unavailable metrics speak of it as stopped at the time it has reached.
    pub fn finish_so_far<E: std::error::Error + 'static>(
        &self,
        scenario: &str,
        stop: Option<&Stop<E>>,
        completed: bool,
    ) -> Summary {
        let n = self.n.max(1) as f64;
        let mut summary = Summary {
            scenario: scenario.to_owned(),
            completed,
            stop: stop.map(StopSummary::of),
            samples: self.n,
            simulated_time_s: self.n as f64 * self.h,
            settle_band_deg: self.band.to_degrees(),
            channels: ["alpha", "beta", "mu"]
                .iter()
                .zip(&self.tracking)
                .map(|(name, c)| c.finish(name, completed, f64::to_degrees))
                .collect(),
            d_omega_estimate: self.estimate(0),
            d_w_estimate: self.estimate(1),
            moments: (0..3).map(|i| self.moment(i)).collect(),
            elastic: (0..3).map(|i| self.elastic(i)).collect(),
            deflections: (0..3).map(|i| self.deflection(i)).collect(),
            observer_convergence: Vec::new(),
            rate_peak_first_2s_radps: self.rate_early.map(|w| self.peak(w, "the first 2 s")),
            rate_peak_after_5s_radps: self.rate_late.map(|w| self.peak(w, "t ≥ 5 s")),
            saturation: SaturationMetrics {
                fraction: self.sat.map(|s| self.over_run(|| s as f64 / n)),
                fraction_any: self.over_run(|| self.sat_any as f64 / n),
                time_s: self.sat_any as f64 * self.h,
                fraction_rate_limited: self.rate_limited.map(|s| self.over_run(|| s as f64 / n)),
                rms_allocation_error_nm: self.over_run(|| (self.alloc2 / n).sqrt()),
            },
            non_finite: Vec::new(),
            performance: Performance {
                steps: self.n,
                ..Performance::default()
            },
            domain: rlv_scenario::domain::DomainReport::default(),
        };
        summary.observer_convergence = (0..2)
            .map(|i| {
                let e = [&summary.d_omega_estimate, &summary.d_w_estimate][i];
                self.convergence(i, &e.rms_truth, completed)
            })
            .collect();
        summary.non_finite = summary
            .metrics()
            .into_iter()
            .filter(|(_, m)| m.is_non_finite())
            .map(|(path, _)| path)
            .collect();
        summary
    }

    /// Where the run ended, for the reasons.
    fn ended(&self) -> String {
        format!("the run ended at t = {} s", self.n as f64 * self.h)
    }

    /// A metric over every sample of the run.
    fn over_run(&self, value: impl FnOnce() -> f64) -> Metric {
        Metric::when(self.n > 0, value, || NO_SAMPLES.into())
    }

    /// The peak of a window, unavailable with the window's name when it holds no sample.
    fn peak(&self, w: Window, window: &str) -> Metric {
        Metric::when(
            w.n > 0,
            || w.peak,
            || match self.n {
                0 => NO_SAMPLES.into(),
                _ => format!("no samples in {window}: {}", self.ended()),
            },
        )
    }

    fn estimate(&self, k: usize) -> EstimateMetrics {
        let [err_prev, step, truth_prev, defect] = self.est_prev[k];
        let n_prev = self.est_prev_n.max(1) as f64;
        let no_pair = || {
            if self.n == 0 {
                return NO_SAMPLES.to_owned();
            }
            format!(
                "no pair of consecutive samples from estimate_from_s = {} s on: {}",
                self.estimate_from,
                self.ended()
            )
        };
        let paired = self.est_prev_n > 0;
        EstimateMetrics {
            relative_previous_sample: match (paired, truth_prev > 0.0) {
                (false, _) => Metric::Unavailable(no_pair()),
                (true, false) => Metric::Unavailable(
                    "undefined: the true disturbance is zero over the window".into(),
                ),
                (true, true) => Metric::of((err_prev / truth_prev).sqrt()),
            },
            rms_truth_step: Metric::when(paired, || (step / n_prev).sqrt(), no_pair),
            rms_euler_defect: Metric::when(paired, || (defect / n_prev).sqrt(), no_pair),
            ..self.estimate_same_sample(k)
        }
    }

    /// The estimate against the truth of the same sample.
    fn estimate_same_sample(&self, k: usize) -> EstimateMetrics {
        let [err, truth] = self.est[k];
        let n = self.est_n.max(1) as f64;
        let none = || {
            format!(
                "no samples from estimate_from_s = {} s on: {}",
                self.estimate_from,
                self.ended()
            )
        };
        let available = self.est_n > 0;
        EstimateMetrics {
            rms_error: Metric::when(available, || (err / n).sqrt(), none),
            rms_truth: Metric::when(available, || (truth / n).sqrt(), none),
            relative: match (available, truth > 0.0) {
                (false, _) => Metric::Unavailable(none()),
                (true, false) => Metric::Unavailable(
                    "undefined: the true disturbance is zero over the window".into(),
                ),
                (true, true) => Metric::of((err / truth).sqrt()),
            },
            relative_previous_sample: Metric::default(),
            rms_truth_step: Metric::default(),
            rms_euler_defect: Metric::default(),
        }
    }

    /// Loop `i`'s convergence into the ball set by the RMS truth, counted only if the run
    /// `completed` (as the settling times).
    fn convergence(&self, i: usize, rms_truth: &Metric, completed: bool) -> ConvergenceMetrics {
        let c = &self.convergence[i];
        if self.n == 0 {
            let none = || Metric::Unavailable(NO_SAMPLES.into());
            return ConvergenceMetrics {
                ball_radius: none(),
                entry_time_s: none(),
                bound_s: none(),
                alpha: none(),
                peak_truth: none(),
            };
        }
        let no_gains = || "the observer is not an FTSMDO".to_owned();
        let gains = c.spec.gains;
        let bound = match (gains, c.first_truth) {
            (Some(g), Some(d0)) => Metric::of(sm_observers::settling_time_bound(
                &g,
                &cascade_core::Vec3::new(self.h * d0, 0.0, 0.0),
            )),
            (Some(_), None) => Metric::Unavailable(NO_SAMPLES.into()),
            (None, _) => Metric::Unavailable(no_gains()),
        };
        let alpha = gains.map_or_else(|| Metric::Unavailable(no_gains()), |g| Metric::of(g.alpha));
        let Some(rms) = rms_truth.value().filter(|r| *r > 0.0) else {
            let why = rms_truth
                .reason()
                .unwrap_or_else(|| "the true disturbance is zero over the window".into());
            return ConvergenceMetrics {
                ball_radius: Metric::Unavailable(format!("no ball: {why}")),
                entry_time_s: Metric::Unavailable(format!("no ball: {why}")),
                bound_s: bound,
                alpha,
                peak_truth: self.over_run(|| c.peak_truth),
            };
        };
        let (radius, last_exit) = c.ladder.ball(BALL_FRACTION * rms);
        let end = self.n as f64 * self.h;
        let entry_time_s = match (last_exit, completed) {
            (_, false) => {
                Metric::Unavailable(format!("not established: the run stopped at t = {end} s"))
            }
            (Some(k), true) if k + 1 >= self.n => {
                Metric::Unavailable("outside the ball at the end of the run".into())
            }
            (Some(k), true) => Metric::of((k + 1) as f64 * self.h),
            (None, true) => Metric::of(0.0),
        };
        ConvergenceMetrics {
            ball_radius: Metric::of(radius),
            entry_time_s,
            bound_s: bound,
            alpha,
            peak_truth: self.over_run(|| c.peak_truth),
        }
    }

    fn deflection(&self, i: usize) -> DeflectionMetrics {
        let last5 = format!(
            "the last 5 s of the planned run (from t = {} s)",
            self.last5_from
        );
        let (first, last) = (self.deflection_first[i], self.deflection_last[i]);
        let rms = |w: Window, window: &str| {
            Metric::when(
                w.n > 0,
                || w.rms(),
                || match self.n {
                    0 => NO_SAMPLES.into(),
                    _ => format!("no deflection rate in {window}: {}", self.ended()),
                },
            )
        };
        DeflectionMetrics {
            name: ["delta_a", "delta_f", "delta_t"][i].into(),
            rms_rate_first_5s_radps: rms(first, "the first 5 s"),
            rms_rate_last_5s_radps: rms(last, &last5),
            peak_rate_first_5s_radps: self.peak(first, "the first 5 s"),
            peak_rate_last_5s_radps: self.peak(last, &last5),
        }
    }

    fn moment(&self, i: usize) -> MomentMetrics {
        let n = self.n.max(1) as f64;
        let after_1s = (n * self.h - 1.0).max(self.h);
        MomentMetrics {
            peak_nm: self.peak(self.moment_peak[i], "the run"),
            total_variation_nm: self.over_run(|| self.moment_tv[i]),
            variation_rate_after_1s_nmps: Metric::when(
                self.after_1s > 0,
                || self.moment_tv_after[i] / after_1s,
                || match self.n {
                    0 => NO_SAMPLES.into(),
                    _ => format!("no samples from t = 1 s on: {}", self.ended()),
                },
            ),
            peak_first_2s_nm: self.peak(self.moment_early[i], "the first 2 s"),
            peak_after_5s_nm: self.peak(self.moment_late[i], "t ≥ 5 s"),
        }
    }

    fn elastic(&self, i: usize) -> ElasticMetrics {
        let last5 = format!(
            "the last 5 s of the planned run (from t = {} s)",
            self.last5_from
        );
        ElasticMetrics {
            peak: self.peak(self.eta_peak[i], "the run"),
            peak_first_5s: self.peak(self.eta_first[i], "the first 5 s"),
            peak_last_5s: self.peak(self.eta_last[i], &last5),
            peak_rate_per_s: self.peak(self.eta_rate_peak[i], "the run"),
            rate_peak_first_5s: self.peak(self.eta_rate_first[i], "the first 5 s"),
            rate_peak_last_5s: self.peak(self.eta_rate_last[i], &last5),
        }
    }
}
