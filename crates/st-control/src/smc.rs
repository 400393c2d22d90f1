//! A conventional cascade sliding-mode controller, the paper's comparison ("traditional SMC
//! mainly based on [28]": Shtessel, Hall & Jackson, JGCD 23(6), 2000).
//!
//! Outer loop: σ_Ω = Ω − Ω_d, w̄_d = G_Ω⁻¹(Ω̇_d − F_Ω − K_Ω σ_Ω − ρ_Ω sat(σ_Ω/φ_Ω)).
//! A command filter gives (ψ, ψ̇) from w̄_d (first order in [28]).
//! Inner loop: σ_w = w − ψ, u = F_w⁻¹(ψ̇ − G_w w − K_w σ_w − ρ_w sat(σ_w/φ_w)).
//! Linear surfaces, equivalent control plus a boundary-layer switching term, no observer.
//!
//! # Design by the reaching condition (\[28\])
//!
//! With the equivalent control cancelling the known terms, each loop's sliding variable obeys,
//! component by component,
//!
//! σ̇ = −K σ − ρ sat(σ/φ) + d,  |d| ≤ d̄,
//!
//! where d is what the loop does not know (for the inner loop the disturbance d_w; for the outer
//! loop d_Ω plus what the inner loop and the command filter leave, w − w̄_d).
//!
//! - Reaching condition. Outside the layer (|σ| ≥ φ), σσ̇ = −Kσ² − ρ|σ| + dσ ≤ −(ρ − d̄)|σ|, so
//!   σσ̇ ≤ −η|σ| holds when ρ ≥ d̄ + η (\[28\]'s condition for each loop): the layer is reached in
//!   at most (|σ(0)| − φ)/η seconds.
//! - Inside the layer the loop is linear, σ̇ = −(K + ρ/φ)σ + d, so |σ| settles to within
//!   d̄/(K + ρ/φ) = φ d̄/(ρ + Kφ) ([`SmcLoopGains::layer_bound`]), which is below φ because ρ > d̄:
//!   the layer is invariant.
//! - Sampling. Sampled at h with the input held, the loop inside the layer is
//!   σ_{k+1} = a σ_k + h d_k with a = 1 − h(K + ρ/φ), which lies in [0, 1) (stable, without
//!   the sign alternation of chattering) when h(K + ρ/φ) ≤ 1. The bound is then the same,
//!   limsup |σ_k| ≤ h d̄ / (h(K + ρ/φ)) = φ d̄/(ρ + Kφ), the layer stays invariant
//!   (aφ + h d̄ ≤ φ since ρ > d̄), and a step from outside cannot jump across it
//!   (φ(2 − hK) ≥ 2ρh ≥ h(ρ + d̄)). The thinnest layer that keeps h(K + ρ/φ) ≤ c for a margin
//!   c ∈ (0, 1] is φ = ρh/(c − Kh), which needs Kh < c ([`SmcLoopGains::designed`]).
//!
//! In a cascade the outer loop's bound must cover the inner loop's residual: on the double
//! integrator with constant disturbances, σ_w settles at d_w/(K_w + ρ_w/φ_w) and σ_Ω at
//! (d_Ω + σ_w)/(K_Ω + ρ_Ω/φ_Ω), so d̄_Ω ≥ |d_Ω| + φ_w d̄_w/(ρ_w + K_wφ_w) (plus the filter lag
//! when the command moves). The sampled analysis above treats each loop alone; in the cascade,
//! give the outer loop the smaller margin, so that its in-layer bandwidth c_Ω/h stays well
//! below the command filter's and the inner loop's c_w/h (the time-scale separation of \[28\]).

use cascade_core::audit::{Audit, Condition, Relation};
use cascade_core::{
    BlockError, CascadeSample, CommandFilter, ControlOutput, Controller, DisturbanceEstimate,
    Reference, Vec3,
};

use crate::{invert, ControlError};

/// Gains of one SMC loop.
///
/// Read from a configuration file (feature `serde`), each gain is checked as it is read (finite
/// and > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SmcLoopGains {
    /// Linear gain K (1/s), the loop's bandwidth.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub k: f64,
    /// Switching gain ρ (units of the loop's rate).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub rho: f64,
    /// Boundary-layer width φ (units of the loop's state).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub phi: f64,
}

impl SmcLoopGains {
    fn validate(&self, which: &str) -> Result<(), ControlError> {
        for (name, v) in [("K", self.k), ("ρ", self.rho), ("φ", self.phi)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::Gain {
                    name: format!("{name} ({which})"),
                    value: v,
                    requirement: "must be finite and > 0",
                });
            }
        }
        Ok(())
    }

    /// Gains by the reaching condition of \[28\] and the thinnest boundary layer the sampled loop
    /// tolerates (module docs): ρ = d̄ + η, K = the bandwidth, φ = ρh/(c − Kh) with c the
    /// layer margin, so that h(K + ρ/φ) = c ≤ 1 (φ rounded up so that the inequality also holds
    /// in floating point).
    ///
    /// Errors name the field of `spec` that is out of range: d̄ must be finite and ≥ 0; η, K
    /// and h finite and > 0; c in (0, 1]; and Kh < c (lower the bandwidth or the sample time).
    pub fn designed(spec: &SmcDesignSpec) -> Result<SmcLoopGains, ControlError> {
        spec.validate()?;
        let rho = spec.bound + spec.eta;
        let kh = spec.bandwidth * spec.sample_time;
        let mut gains = SmcLoopGains {
            k: spec.bandwidth,
            rho,
            phi: rho * spec.sample_time / (spec.layer_margin - kh),
        };
        // φ rounded up until h(K + ρ/φ) ≤ c holds in floating point, by steps that double from
        // two ulps: when Kh is close to c, ρ/φ is a small part of the sum and one ulp of φ moves
        // it by far less than one ulp of c/h.
        let mut step = 2.0 * f64::EPSILON;
        for _ in 0..64 {
            if spec.sample_time * (gains.k + gains.rho / gains.phi) <= spec.layer_margin {
                break;
            }
            gains.phi *= 1.0 + step;
            step *= 2.0;
        }
        gains.validate("designed")?;
        Ok(gains)
    }

    /// The design conditions for a disturbance bounded by `bound` (d̄, units of the loop's rate)
    /// at the sample time `sample_time` (h, s): the reaching condition ρ > d̄ of \[28\] (it holds
    /// with the margin η = ρ − d̄) and the layer condition h(K + ρ/φ) ≤ 1 (module docs).
    pub fn audit(&self, bound: f64, sample_time: f64) -> Audit {
        Audit {
            theorem:
                "Shtessel, Hall & Jackson (2000): reaching condition and sampled boundary layer"
                    .to_owned(),
            bounds: vec![("d̄".to_owned(), bound), ("h".to_owned(), sample_time)],
            conditions: vec![
                Condition::new("K", self.k, Relation::Greater, "0", 0.0),
                Condition::new("ρ", self.rho, Relation::Greater, "d̄", bound),
                Condition::new(
                    "1",
                    1.0,
                    Relation::GreaterEq,
                    "h(K + ρ/φ)",
                    sample_time * (self.k + self.rho / self.phi),
                ),
            ],
        }
    }

    /// The steady bound on |σ| inside the boundary layer for a disturbance bounded by `bound`
    /// (d̄): φ d̄/(ρ + Kφ), in units of the loop's state (module docs; the same for the
    /// continuous loop and for the sampled loop with h(K + ρ/φ) ≤ 1).
    pub fn layer_bound(&self, bound: f64) -> f64 {
        self.phi * bound / (self.rho + self.k * self.phi)
    }

    fn law(&self, sigma: &Vec3) -> Vec3 {
        -self.k * sigma - sigma.map(|s| self.rho * (s / self.phi).clamp(-1.0, 1.0))
    }
}

/// What the design of one SMC loop starts from ([`SmcLoopGains::designed`]).
///
/// Read from a configuration file (feature `serde`), each number is checked as it is read (d̄
/// finite and ≥ 0, the others finite and > 0); the conditions between them are the design's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SmcDesignSpec {
    /// d̄ ≥ 0, the bound on each component of the loop's unknown term (units of the loop's
    /// rate: rad/s for the outer loop, rad/s² for the inner one).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::non_negative")
    )]
    pub bound: f64,
    /// η > 0, the reaching margin of σσ̇ ≤ −η|σ| (units of the loop's rate).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub eta: f64,
    /// K > 0, the loop's linear gain, its bandwidth (1/s).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub bandwidth: f64,
    /// h > 0, the sample time (s).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::time_s")
    )]
    pub sample_time: f64,
    /// c ∈ (0, 1], the value the design gives h(K + ρ/φ); 1 is the thinnest layer without
    /// oscillation, smaller values thicken it.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub layer_margin: f64,
}

impl SmcDesignSpec {
    fn validate(&self) -> Result<(), ControlError> {
        let kh = self.bandwidth * self.sample_time;
        let checks: [(&str, f64, bool, &'static str); 6] = [
            (
                "d̄ (bound)",
                self.bound,
                self.bound >= 0.0,
                "must be finite and ≥ 0",
            ),
            (
                "η (eta)",
                self.eta,
                self.eta > 0.0,
                "must be finite and > 0",
            ),
            (
                "K (bandwidth)",
                self.bandwidth,
                self.bandwidth > 0.0,
                "must be finite and > 0",
            ),
            (
                "h (sample_time)",
                self.sample_time,
                self.sample_time > 0.0,
                "must be finite and > 0",
            ),
            (
                "c (layer_margin)",
                self.layer_margin,
                self.layer_margin > 0.0 && self.layer_margin <= 1.0,
                "must be in (0, 1]",
            ),
            (
                "K·h (bandwidth × sample_time)",
                kh,
                kh < self.layer_margin,
                "must be below layer_margin: lower the bandwidth or the sample time",
            ),
        ];
        for (name, value, ok, requirement) in checks {
            if !(ok && value.is_finite()) {
                return Err(ControlError::Gain {
                    name: name.to_owned(),
                    value,
                    requirement,
                });
            }
        }
        Ok(())
    }
}

/// The conventional cascade SMC.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConventionalSmc<F> {
    /// Outer (attitude) loop.
    pub outer: SmcLoopGains,
    /// Inner (rate) loop.
    pub inner: SmcLoopGains,
    /// Command filter between the loops.
    pub filter: F,
}

/// The SMC's state: the command filter's.
#[derive(Debug, Clone)]
pub struct SmcState<S> {
    /// Filter state.
    pub filter: S,
}

impl<F: CommandFilter> ConventionalSmc<F> {
    /// A checked controller.
    pub fn new(outer: SmcLoopGains, inner: SmcLoopGains, filter: F) -> Result<Self, ControlError> {
        outer.validate("outer")?;
        inner.validate("inner")?;
        Ok(Self {
            outer,
            inner,
            filter,
        })
    }

    fn rate_command(&self, y: &CascadeSample, r: &Reference) -> Result<Vec3, BlockError> {
        let sigma = y.omega - r.omega_d;
        let g_inv = invert(&y.terms.g_omega, "G_Ω", y.t)?;
        Ok(g_inv * (r.omega_d_dot - y.terms.f_omega + self.outer.law(&sigma)))
    }
}

impl<F: CommandFilter> Controller for ConventionalSmc<F> {
    type State = SmcState<F::State>;

    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        _d: &DisturbanceEstimate,
    ) -> Result<Self::State, BlockError> {
        Ok(SmcState {
            filter: self.filter.init(&self.rate_command(y, r)?),
        })
    }

    fn step(
        &self,
        st: &mut Self::State,
        y: &CascadeSample,
        r: &Reference,
        _d: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        let w_d = self.rate_command(y, r)?;
        let (psi, psi_dot) = self.filter.step(&mut st.filter, &w_d, dt);
        let f_inv = invert(&y.terms.f_w, "F_w", y.t)?;
        let u = f_inv * (psi_dot - y.terms.g_w * y.w + self.inner.law(&(y.w - psi)));
        Ok(ControlOutput {
            u,
            rate_command: w_d,
            rate_reference: psi,
            rate_reference_dot: psi_dot,
            direct: None,
        })
    }
}
