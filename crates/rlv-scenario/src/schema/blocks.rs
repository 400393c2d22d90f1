//! The observer, the command filter and the controller a scenario chooses. Each loop or stage
//! is the block crate's own configuration type ([`sm_observers::FtsmdoLoopConfig`],
//! [`sm_filters::StageGains`], [`st_control::SurfaceGains`], …), whose numbers are checked as
//! they are read; the scenario reads it through the loop it belongs to ([`loops`]), which names
//! the loop in any error and runs the block crate's checks between the loop's values.

use serde::{Deserialize, Serialize};
use sm_filters::StageGains;
use sm_observers::FtsmdoLoopConfig;
use st_control::{
    AlgebraicLoop, FilterStart, NdiLoopDesign, ReachingGains, SmcLoopDesign, SmcLoopGains,
    SurfaceDerivative, SurfaceGains,
};

use crate::values::{loops, Count, Positive, Seconds};

/// One loop of the FTSMDO, Eqs. (27)–(31), as a scenario writes it: α ≥ 0, k₁, k₂ > 0,
/// p > q > 0, the discretization and the optional smoothing (`sm-observers`' type).
pub type FtsmdoLoopSpec = FtsmdoLoopConfig;

/// Which observer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ObserverSpec {
    /// None: d̂ = 0.
    None,
    /// The FTSMDO of Theorem 1.
    Ftsmdo {
        /// Attitude loop, Eq. (30).
        #[serde(deserialize_with = "loops::attitude_observer")]
        attitude: FtsmdoLoopConfig,
        /// Rate loop, Eq. (31).
        #[serde(deserialize_with = "loops::rate_observer")]
        rate: FtsmdoLoopConfig,
    },
    /// The linear baseline.
    Linear {
        /// Attitude-loop bandwidth, rad/s.
        #[serde(deserialize_with = "loops::attitude_observer")]
        attitude_bandwidth_radps: Positive,
        /// Rate-loop bandwidth, rad/s.
        #[serde(deserialize_with = "loops::rate_observer")]
        rate_bandwidth_radps: Positive,
    },
}

/// How the integral sliding-mode filter is discretized (see [`sm_filters::FilterScheme`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FilterSchemeSpec {
    /// One forward-Euler step per sample (the paper's).
    Explicit,
    /// `n` forward-Euler sub-steps per sample with the command held.
    Substeps(Count),
    /// One backward-Euler step per sample.
    Implicit,
}

impl FilterSchemeSpec {
    /// The scheme for `sm-filters`.
    pub fn scheme(self) -> sm_filters::FilterScheme {
        match self {
            FilterSchemeSpec::Explicit => sm_filters::FilterScheme::Explicit,
            FilterSchemeSpec::Substeps(n) => sm_filters::FilterScheme::Substeps(n.get()),
            FilterSchemeSpec::Implicit => sm_filters::FilterScheme::Implicit,
        }
    }
}

/// Which command filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FilterSpec {
    /// Theorem 3, Eq. (51).
    IntegralSliding {
        /// Stage 1: κ (rad/s²), σ (rad/s) > 0 and μ_f > 0 s (`mu_s`).
        #[serde(deserialize_with = "loops::filter_stage1")]
        stage1: StageGains,
        /// Stage 2.
        #[serde(deserialize_with = "loops::filter_stage2")]
        stage2: StageGains,
        /// Discretization.
        scheme: FilterSchemeSpec,
    },
    /// Levant's differentiator.
    Levant {
        /// Bound on the command's second derivative, rad/s³.
        lipschitz: Positive,
        /// Sub-steps per sample.
        substeps: Count,
    },
    /// First-order low-pass.
    FirstOrder {
        /// Time constant, s.
        tau_s: Seconds,
    },
}

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ControllerSpec {
    /// The paper's design, Theorems 2 and 4.
    SuperTwisting {
        /// Surface (37): l₀, l₁, l₂ > 0 and m > n > 0.
        #[serde(deserialize_with = "loops::outer_controller")]
        outer_surface: SurfaceGains,
        /// Reaching law (38): λ₁…λ₄ > 0 (condition (40) is for the gain audit).
        #[serde(deserialize_with = "loops::outer_controller")]
        outer_reaching: ReachingGains,
        /// Surface (60).
        #[serde(deserialize_with = "loops::inner_controller")]
        inner_surface: SurfaceGains,
        /// Reaching law (61) (condition (63) is for the gain audit).
        #[serde(deserialize_with = "loops::inner_controller")]
        inner_reaching: ReachingGains,
        /// Surface derivative (paper notes, item 11).
        derivative: SurfaceDerivative,
        /// Algebraic loop (item 12).
        algebraic_loop: AlgebraicLoop,
        /// Filter start (item 26).
        filter_start: FilterStart,
    },
    /// The conventional cascade SMC.
    ConventionalSmc {
        /// Outer loop: K (1/s), ρ (rad/s), φ (rad), all > 0.
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: SmcLoopGains,
        /// Inner loop: K (1/s), ρ (rad/s²), φ (rad/s), all > 0.
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: SmcLoopGains,
    },
    /// The conventional cascade SMC with gains designed by its reaching condition for the
    /// scenario's bounds (Shtessel, Hall & Jackson 2000): the bound d̄ is the scenario's
    /// (`bounds`; for the outer loop d̄_Ω plus what the inner loop leaves in its layer), the
    /// sample time the scenario's.
    DesignedSmc {
        /// Outer loop: η, the bandwidth and the layer margin c ∈ (0, 1].
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: SmcLoopDesign,
        /// Inner loop.
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: SmcLoopDesign,
    },
    /// Cascade nonlinear dynamic inversion with PI loops (da Costa, Chu & Mulder 2003).
    Ndi {
        /// Outer loop: PI gains from a bandwidth and a damping (K_P = 2ζω, K_I = ω²).
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: NdiLoopDesign,
        /// Inner loop.
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: NdiLoopDesign,
        /// Subtract the observer's estimates in both loops (default false: a plain NDI).
        #[serde(default)]
        use_estimate: bool,
    },
}
