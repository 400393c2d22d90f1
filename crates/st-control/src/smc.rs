//! A conventional cascade sliding-mode controller, the paper's comparison ("traditional SMC
//! mainly based on [28]": Shtessel, Hall & Jackson, JGCD 23(6), 2000).
//!
//! Outer loop: σ_Ω = Ω − Ω_d, w̄_d = G_Ω⁻¹(Ω̇_d − F_Ω − K_Ω σ_Ω − ρ_Ω sat(σ_Ω/φ_Ω)).
//! A command filter gives (ψ, ψ̇) from w̄_d (first order in [28]).
//! Inner loop: σ_w = w − ψ, u = F_w⁻¹(ψ̇ − G_w w − K_w σ_w − ρ_w sat(σ_w/φ_w)).
//! Linear surfaces, equivalent control plus a boundary-layer switching term, no observer.

use cascade_core::{
    BlockError, CascadeSample, CommandFilter, ControlOutput, Controller, DisturbanceEstimate,
    Reference, Vec3,
};

use crate::{invert, ControlError};

/// Gains of one SMC loop.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SmcLoopGains {
    /// Linear gain K (1/s), the loop's bandwidth.
    pub k: f64,
    /// Switching gain ρ (units of the loop's rate).
    pub rho: f64,
    /// Boundary-layer width φ (units of the loop's state).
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

    fn law(&self, sigma: &Vec3) -> Vec3 {
        -self.k * sigma - sigma.map(|s| self.rho * (s / self.phi).clamp(-1.0, 1.0))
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
        })
    }
}
