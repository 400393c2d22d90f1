//! A controller of one's own on the RLV scenarios: a template to copy.
//!
//! One job: show, in one small file, what a controller written in Rust receives from the
//! simulator, what it returns, and how it runs on a scenario of the workspace with the
//! scenario's plant, observer, sensors, actuators, delays and metrics
//! ([`rlv_sim::run_scenario_with`]). The law is a plain cascaded PD/PI on the control-oriented
//! model of Eqs. (21)–(22) of Yang et al. (IJCAS 2022),
//!
//! ```text
//! Ω̇ = G_Ω w + F_Ω + d_Ω     (attitude loop: Ω = [α, β, μ], rad)
//! ẇ = G_w w + F_w u + d_w   (rate loop: w = [p, q, r], rad/s; u = [L̄, M̄, N̄], N·m)
//! ```
//!
//! - outer loop: the rate command w_d = G_Ω⁻¹ (Ω̇_d + k_Ω e_Ω − F_Ω − d̂_Ω), e_Ω = Ω_d − Ω;
//! - a first-order command filter ψ̇ = (w_d − ψ)/τ, which gives the inner loop a reference ψ
//!   and its derivative ψ̇ (the ẇ_d of the law) without differentiating measured signals;
//! - inner loop: u = J (ψ̇ + k_w e_w + k_i ∫e_w dt − G_w w − d̂_w), e_w = ψ − w, with J the
//!   vehicle's nominal inertia, J = F_w⁻¹.
//!
//! With the inversion exact, the errors obey ė_Ω = −k_Ω e_Ω − (d_Ω − d̂_Ω) and
//! ė_w = −k_w e_w − k_i ∫e_w − (d_w − d̂_w): together a PD law on the attitude (the rate
//! feedback is its derivative term) with integral action on the rate, which removes what the
//! observer leaves of a slowly varying d_w.
//!
//! What it deliberately does not do: no gain audit, no anti-windup, no saturation handling (the
//! scenario's allocation and actuators limit what is applied); it is a starting point, not a
//! design. The scenario file still names a controller (its `controller:` section): the run
//! replaces it with this one and keeps everything else.

use std::path::{Path, PathBuf};

use rlv_campaign::Controllers;
use rlv_sim::Built;

use cascade_core::{
    all_finite, BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Mat3,
    Reference, Vec3,
};

/// The gains of [`CascadedPdPi`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// k_Ω > 0, the attitude loop's bandwidth, 1/s.
    pub k_omega: f64,
    /// k_w > 0, the rate loop's proportional gain (its bandwidth), 1/s.
    pub k_w: f64,
    /// k_i ≥ 0, the rate loop's integral gain, 1/s² (0: no integral action).
    pub k_i: f64,
    /// τ > 0, the time constant of the command filter between the loops, s.
    pub filter_time_s: f64,
    /// Whether to subtract the observer's estimates d̂_Ω and d̂_w (they are zero when the
    /// scenario has `observer: None`).
    pub use_estimate: bool,
}

impl Gains {
    /// Gains for the paper's flight condition, in paper actuation: the attitude loop at
    /// 2 rad/s; the rate loop with k_w = 20 1/s and k_i = 100 1/s², whose error z = ∫e_w obeys
    /// z̈ + k_w ż + k_i z = 0, roots (s + 10)² (critically damped, five times faster than the
    /// attitude loop); a 20 ms command filter (50 rad/s, faster still); the observer's
    /// estimates subtracted. Not tuned beyond
    /// that: on `scenarios/paper.ron` k_w from 10 to 30 rad/s and τ from 10 to 50 ms change
    /// the RMS errors by less than 10 %.
    pub const PAPER_CASE: Gains = Gains {
        k_omega: 2.0,
        k_w: 20.0,
        k_i: 100.0,
        filter_time_s: 0.02,
        use_estimate: true,
    };
}

/// A gain that cannot be used, with what to write instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GainError {
    /// A gain is NaN, infinite, or outside its range.
    #[error("{name} = {value} must be finite and {requirement}")]
    OutOfRange {
        /// The gain's name (`k_omega`, …).
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its range ("> 0", "≥ 0").
        requirement: &'static str,
    },
    /// An entry of the nominal inertia is NaN or infinite.
    #[error("the nominal inertia J has a non-finite entry; take it from the plant (`built.plant.vehicle().inertia`, kg·m²)")]
    Inertia,
}

/// The cascaded PD/PI controller (crate docs): gains and the nominal inertia, nothing that
/// changes during a run (that is [`PdPiState`], owned by the simulator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadedPdPi {
    gains: Gains,
    /// J, the vehicle's nominal inertia (kg·m²) in body axes: F_w⁻¹ of the model terms.
    inertia: Mat3,
}

/// What the controller carries from one sample to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdPiState {
    /// ψ, the filtered rate command, rad/s.
    pub rate_reference: Vec3,
    /// ∫e_w dt, the integral of the rate error, rad.
    pub integral: Vec3,
}

/// The design name of the template's campaign (`campaign/pd-pi.ron`) that this crate's
/// controller flies.
pub const CAMPAIGN_DESIGN: &str = "pd-pi";

/// The controllers a campaign flies with [`CascadedPdPi`]: the design named `design` (its
/// scenario's `name`), each run's controller made with `gains` and the run's nominal inertia,
/// recorded in the manifest with the gains ([`rlv_campaign::supplied`]).
pub fn supplied(design: &str, gains: Gains) -> Controllers {
    let g = gains;
    let description = format!(
        "own-controller {}: cascaded PD/PI, k_omega {} 1/s, k_w {} 1/s, k_i {} 1/s^2, filter {} s, estimates {}",
        env!("CARGO_PKG_VERSION"),
        g.k_omega,
        g.k_w,
        g.k_i,
        g.filter_time_s,
        if g.use_estimate { "subtracted" } else { "ignored" }
    );
    Controllers::new().with(design, &description, move |b: &Built| {
        CascadedPdPi::new(gains, b.plant.vehicle().inertia)
    })
}

impl CascadedPdPi {
    /// A checked controller with the nominal inertia `inertia` (kg·m²). For a built scenario,
    /// pass `built.plant.vehicle().inertia`: the inertia the model terms use (the true plant's
    /// may differ by the scenario's perturbations, which the controller must not know).
    pub fn new(gains: Gains, inertia: Mat3) -> Result<Self, GainError> {
        let checks = [
            ("k_omega", gains.k_omega, gains.k_omega > 0.0, "> 0"),
            ("k_w", gains.k_w, gains.k_w > 0.0, "> 0"),
            ("k_i", gains.k_i, gains.k_i >= 0.0, "≥ 0"),
            (
                "filter_time_s",
                gains.filter_time_s,
                gains.filter_time_s > 0.0,
                "> 0",
            ),
        ];
        for (name, value, in_range, requirement) in checks {
            if !(value.is_finite() && in_range) {
                return Err(GainError::OutOfRange {
                    name,
                    value,
                    requirement,
                });
            }
        }
        if !inertia.iter().all(|v| v.is_finite()) {
            return Err(GainError::Inertia);
        }
        Ok(Self { gains, inertia })
    }

    /// The gains.
    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// The estimate a loop subtracts: d̂ when the gains say so, else zero.
    fn estimate(&self, d: Vec3) -> Vec3 {
        if self.gains.use_estimate {
            d
        } else {
            Vec3::zeros()
        }
    }

    /// The outer loop: w_d = G_Ω⁻¹ (Ω̇_d + k_Ω (Ω_d − Ω) − F_Ω − d̂_Ω), rad/s. G_Ω (Eq. (23))
    /// is singular only at β = ±90°.
    fn rate_command(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Vec3, BlockError> {
        let e_omega = r.omega_d - y.omega;
        let wanted = r.omega_d_dot + self.gains.k_omega * e_omega
            - y.terms.f_omega
            - self.estimate(d_hat.d_omega);
        let g_inv = y.terms.g_omega.try_inverse().ok_or(BlockError::Singular {
            matrix: "G_Ω",
            t: y.t,
            hint: "|β| must stay below 90°",
        })?;
        Ok(g_inv * wanted)
    }
}

impl Controller for CascadedPdPi {
    type State = PdPiState;

    /// Starts the filter at the first rate command (no start-up jump of ψ) and the integral
    /// at zero.
    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<PdPiState, BlockError> {
        Ok(PdPiState {
            rate_reference: self.rate_command(y, r, d_hat)?,
            integral: Vec3::zeros(),
        })
    }

    /// The moment at this sample (held until the next), then the filter and the integral
    /// advanced by `dt` (forward Euler: the flight computer's update).
    fn step(
        &self,
        state: &mut PdPiState,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        let g = &self.gains;
        let w_d = self.rate_command(y, r, d_hat)?;
        let psi = state.rate_reference;
        let psi_dot = (w_d - psi) / g.filter_time_s;
        let e_w = psi - y.w;
        // The wanted ẇ, less what the model says the vehicle does by itself (G_w w) and what
        // the observer says the disturbance adds (d̂_w); J = F_w⁻¹ turns it into a moment.
        let wanted = psi_dot + g.k_w * e_w + g.k_i * state.integral
            - y.terms.g_w * y.w
            - self.estimate(d_hat.d_w);
        let u = self.inertia * wanted;
        if !all_finite(&u) {
            return Err(BlockError::NonFinite {
                quantity: "the moment u",
                t: y.t,
                hint: "check the measured state and the observer's estimates",
            });
        }
        state.rate_reference = psi + dt * psi_dot;
        state.integral += dt * e_w;
        Ok(ControlOutput {
            u,
            rate_command: w_d,
            rate_reference: psi,
            rate_reference_dot: psi_dot,
            direct: None,
        })
    }
}

/// A file of the workspace, from its path relative to the workspace's root (`scenarios/…`).
/// Outside the workspace, give the scenario's own path instead.
pub fn workspace_file(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(relative)
}
