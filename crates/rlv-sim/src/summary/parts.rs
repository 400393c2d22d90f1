//! The parts of a run's summary, as `summary.json` holds them.

use cascade_sim::{Stage, Stop, StopReason};
use serde::{Deserialize, Serialize};

use super::Metric;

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
    /// (see [`TrackingError`](crate::metrics::TrackingError)).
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
/// (j = 0, 1, …; d̄ the scenario's bound on ‖d‖) at or above
/// [`BALL_FRACTION`](crate::metrics::BALL_FRACTION) of the RMS of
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
    /// Evaluating the model at the measured state (a reading outside the model's domain).
    Measurement,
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
            Stage::Measurement => StopStage::Measurement,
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
    /// How long a channel had to be in the band at the end of the run to count as settled, s
    /// (absent from summaries written before it existed, read as 0).
    #[serde(default)]
    pub settle_dwell_s: f64,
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
    /// Performance: the machine's, not the run's (absent from the committed results, which
    /// keep only what the run computed).
    #[serde(default)]
    pub performance: Performance,
    /// The domain policy and the samples off each aerodynamic table's grid (absent from
    /// summaries written before it was reported).
    #[serde(default)]
    pub domain: rlv_scenario::domain::DomainReport,
}
