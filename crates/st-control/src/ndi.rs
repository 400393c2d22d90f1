//! Cascade nonlinear dynamic inversion with proportional-integral loops, a second published
//! baseline: da Costa, Chu & Mulder, "Reentry flight controller design using nonlinear dynamic
//! inversion", J. Spacecraft and Rockets 40(1), 2003 (time-scale separated NDI for reentry
//! attitude), written for the cascade form (21)–(22), Ω̇ = G_Ω w + F_Ω + d_Ω,
//! ẇ = G_w w + F_w u + d_w.
//!
//! - Outer (slow) loop: e_Ω = Ω_d − Ω, and the rate command
//!   w̄_d = G_Ω⁻¹(Ω̇_d − F_Ω − d̂_Ω + K_PΩ e_Ω + K_IΩ ∫e_Ω).
//! - A command filter (any [`CommandFilter`]) gives (ψ, ψ̇) from w̄_d.
//! - Inner (fast) loop: e_w = ψ − w, and the input u = F_w⁻¹(ψ̇ − G_w w − d̂_w + K_Pw e_w + K_Iw ∫e_w).
//!
//! The estimates d̂ are used only with [`NdiCascade::use_estimate`]; without it (the published
//! design) they are ignored and the integral action alone removes constant disturbances.
//!
//! After inversion each loop's error obeys ė = −K_P e − K_I ∫e − (d − d̂) (the inner loop
//! exactly when ψ is followed; the outer loop when w = w̄_d), so with z = ∫e,
//! z̈ + K_P ż + K_I z = −(d − d̂): a constant disturbance leaves no steady error when K_I > 0
//! (z settles at −(d − d̂)/K_I), and the steady error −(d − d̂)/K_P when K_I = 0. Gains from a
//! bandwidth ω and damping ζ: K_P = 2ζω, K_I = ω² ([`NdiLoopGains::from_bandwidth`]).
//!
//! The integral states are integrated by forward Euler with the sample time,
//! z_{k+1} = clamp(z_k + h e_k, −L, L), component by component, with L =
//! [`NdiLoopGains::integral_limit`] (anti-windup by clamping; L = ∞ turns it off). Since z
//! settles at −(d − d̂)/K_I, L must exceed d̄/K_I for the integral to cancel the largest
//! disturbance d̄; with a smaller L the steady error is (|d − d̂| − K_I L)/K_P.

use cascade_core::{
    BlockError, CascadeSample, CommandFilter, ControlOutput, Controller, DisturbanceEstimate,
    Reference, Vec3,
};

use crate::{invert, ControlError};

/// Gains of one NDI-PI loop: the desired error dynamics ë + K_P ė + K_I e = 0 (with the
/// integral state), and the integral's anti-windup limit.
///
/// Read from a configuration file (feature `serde`), K_P and K_I are checked as they are read
/// (finite and > 0, finite and ≥ 0); a file that designs the loop from a bandwidth writes a
/// [`NdiLoopDesign`](crate::NdiLoopDesign) instead.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct NdiLoopGains {
    /// K_P > 0, the proportional gain (1/s).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub kp: f64,
    /// K_I ≥ 0, the integral gain (1/s²); 0 removes the integral action.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::non_negative")
    )]
    pub ki: f64,
    /// L > 0, the clamp on each component of the integral state ∫e (units of the loop's
    /// state times s); ∞ (the default in configuration files) means no clamp.
    #[cfg_attr(feature = "serde", serde(default = "no_limit"))]
    pub integral_limit: f64,
}

#[cfg(feature = "serde")]
fn no_limit() -> f64 {
    f64::INFINITY
}

impl NdiLoopGains {
    /// The gains that place both roots of s² + K_P s + K_I at bandwidth ω (rad/s) with damping
    /// ζ: K_P = 2ζω, K_I = ω², without an integral clamp (L = ∞).
    ///
    /// Errors when ω or ζ is not finite and > 0.
    pub fn from_bandwidth(omega: f64, zeta: f64) -> Result<NdiLoopGains, ControlError> {
        for (name, value) in [("ω (omega)", omega), ("ζ (zeta)", zeta)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::Gain {
                    name: name.to_owned(),
                    value,
                    requirement: "must be finite and > 0",
                });
            }
        }
        let gains = NdiLoopGains {
            kp: 2.0 * zeta * omega,
            ki: omega * omega,
            integral_limit: f64::INFINITY,
        };
        gains.validate("from_bandwidth")?;
        Ok(gains)
    }

    /// The same gains with the integral clamp L (finite > 0, or ∞).
    pub fn with_integral_limit(self, integral_limit: f64) -> NdiLoopGains {
        NdiLoopGains {
            integral_limit,
            ..self
        }
    }

    /// Checks K_P finite and > 0, K_I finite and ≥ 0, and L > 0 (finite or +∞).
    pub fn validate(&self, which: &str) -> Result<(), ControlError> {
        let checks: [(&str, f64, bool, &'static str); 3] = [
            (
                "K_P",
                self.kp,
                self.kp.is_finite() && self.kp > 0.0,
                "must be finite and > 0",
            ),
            (
                "K_I",
                self.ki,
                self.ki.is_finite() && self.ki >= 0.0,
                "must be finite and ≥ 0",
            ),
            (
                "integral_limit",
                self.integral_limit,
                self.integral_limit > 0.0,
                "must be > 0 (finite, or infinite for no clamp)",
            ),
        ];
        for (name, value, ok, requirement) in checks {
            if !ok {
                return Err(ControlError::Gain {
                    name: format!("{name} ({which})"),
                    value,
                    requirement,
                });
            }
        }
        Ok(())
    }

    /// K_P e + K_I z.
    #[inline]
    fn law(&self, e: &Vec3, z: &Vec3) -> Vec3 {
        self.kp * e + self.ki * z
    }

    /// z + h e, clamped to ±L component by component (forward Euler with anti-windup; max and
    /// min rather than `clamp`, which would panic on an unchecked L).
    #[inline]
    fn integrate(&self, z: &mut Vec3, e: &Vec3, dt: f64) {
        let l = self.integral_limit;
        *z = (*z + dt * e).map(|v| v.max(-l).min(l));
    }
}

/// The cascade NDI-PI controller (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NdiCascade<F> {
    /// Outer (attitude) loop.
    pub outer: NdiLoopGains,
    /// Inner (rate) loop.
    pub inner: NdiLoopGains,
    /// Command filter between the loops.
    pub filter: F,
    /// Whether to subtract the observer's estimates d̂_Ω and d̂_w in the inversions (false:
    /// the published design, which ignores them).
    pub use_estimate: bool,
}

/// The NDI controller's state: the filter's and the two integral states.
#[derive(Debug, Clone)]
pub struct NdiState<S> {
    /// Filter state.
    pub filter: S,
    /// ∫e_Ω, rad·s.
    pub integral_omega: Vec3,
    /// ∫e_w, rad.
    pub integral_w: Vec3,
}

impl<F: CommandFilter> NdiCascade<F> {
    /// A checked controller.
    pub fn new(
        outer: NdiLoopGains,
        inner: NdiLoopGains,
        filter: F,
        use_estimate: bool,
    ) -> Result<Self, ControlError> {
        outer.validate("outer")?;
        inner.validate("inner")?;
        Ok(Self {
            outer,
            inner,
            filter,
            use_estimate,
        })
    }

    /// The estimate a loop subtracts: d̂ with [`Self::use_estimate`], else zero.
    #[inline]
    fn estimate(&self, d: &Vec3) -> Vec3 {
        if self.use_estimate {
            *d
        } else {
            Vec3::zeros()
        }
    }

    /// The outer inversion: w̄_d = G_Ω⁻¹(Ω̇_d − F_Ω − d̂_Ω + K_PΩ e_Ω + K_IΩ z_Ω), and e_Ω.
    fn rate_command(
        &self,
        z: &Vec3,
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
    ) -> Result<(Vec3, Vec3), BlockError> {
        let e = r.omega_d - y.omega;
        let g_inv = invert(&y.terms.g_omega, "G_Ω", y.t)?;
        let nu =
            r.omega_d_dot - y.terms.f_omega - self.estimate(&d.d_omega) + self.outer.law(&e, z);
        Ok((g_inv * nu, e))
    }
}

impl<F: CommandFilter> Controller for NdiCascade<F> {
    type State = NdiState<F::State>;

    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
    ) -> Result<Self::State, BlockError> {
        let (w_d, _) = self.rate_command(&Vec3::zeros(), y, r, d)?;
        Ok(NdiState {
            filter: self.filter.init(&w_d),
            integral_omega: Vec3::zeros(),
            integral_w: Vec3::zeros(),
        })
    }

    fn step(
        &self,
        st: &mut Self::State,
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        let (w_d, e_omega) = self.rate_command(&st.integral_omega, y, r, d)?;
        let (psi, psi_dot) = self.filter.step(&mut st.filter, &w_d, dt);
        let e_w = psi - y.w;
        let f_inv = invert(&y.terms.f_w, "F_w", y.t)?;
        let nu = psi_dot - y.terms.g_w * y.w - self.estimate(&d.d_w)
            + self.inner.law(&e_w, &st.integral_w);
        let u = f_inv * nu;
        if !cascade_core::all_finite(&u) {
            return Err(BlockError::NonFinite {
                quantity: "moment command u",
                t: y.t,
                hint: "check the measurements, the estimates and the model terms for NaN",
            });
        }
        self.outer.integrate(&mut st.integral_omega, &e_omega, dt);
        self.inner.integrate(&mut st.integral_w, &e_w, dt);
        Ok(ControlOutput {
            u,
            rate_command: w_d,
            rate_reference: psi,
            rate_reference_dot: psi_dot,
            direct: None,
        })
    }
}
