//! The contract that joins the plant, the observers, the filters and the controllers.
//!
//! One job: name the terms of the control-oriented cascade model of Yang et al. (IJCAS 2022),
//! Eqs. (21)–(22),
//!
//! ```text
//! Ω̇ = G_Ω w + F_Ω + d_Ω        (21)   outer (attitude) loop
//! ẇ = G_w w + F_w u + d_w      (22)   inner (rate) loop
//! ```
//!
//! and define the traits that meet at that model: [`Plant`], [`Observer`], [`Controller`] and
//! [`CommandFilter`], with two optional capabilities, [`SharedPoint`] and [`OutputAhead`]. It
//! also holds the fractional-power helpers every finite-time law uses ([`sig`], [`sig_vec`],
//! [`unit()`], [`over_norm_pow`]).
//!
//! What it deliberately does not do: it knows nothing of aerodynamics, atmospheres or
//! vehicles, and nothing of how the blocks are discretized. The observer, filter and
//! controller crates depend only on this crate, so they can be lifted onto any plant written in
//! the cascade form (a quadrotor, a spacecraft, a double integrator).
//!
//! Cargo feature `serde` (off by default; the block crates' `serde` features turn it on):
//! [`de`], the `deserialize_with` helpers that refuse a gain out of its range as it is read, so
//! that the gain types of every block crate say the same of a bad value, at the value.
//!
//! Key design decision: observers and controllers are *sampled blocks*. Each one holds its
//! parameters; its evolving state is a separate value the caller owns and passes in
//! (`&mut Self::State`). The simulator calls them once per sample, holds their outputs
//! constant (zero-order hold) while the plant is integrated with a fixed step, and never
//! reads or writes their internals. Everything is fixed-size (`nalgebra` 3-vectors), so a
//! sample allocates nothing.
//!
//! # Example: a plant of one's own
//!
//! A damped rotor Ω̇ = w, J ẇ = −c w + u, so G_Ω = I, F_Ω = 0, G_w = −(c/J) I, F_w = I/J,
//! stepped with [`integrate::rk4_step`] under a law written with [`sig`]. With `cascade-sim`
//! the same plant runs under any [`Observer`] and [`Controller`] (wrap it in [`Unshared`]).
//!
//! ```rust
//! use cascade_core::integrate::rk4_step;
//! use cascade_core::{sig, CascadeSample, CascadeTerms, Mat3, Plant, Vec3};
//! use nalgebra::Vector6;
//!
//! struct Rotor {
//!     inertia: f64,
//!     damping: f64,
//! }
//!
//! #[derive(Debug, thiserror::Error)]
//! #[error("the rotor's state is not finite")]
//! struct Diverged;
//!
//! impl Plant for Rotor {
//!     type State = Vector6<f64>; // (Ω, w)
//!     type Input = Vec3;
//!     type Actuator = ();
//!     type Error = Diverged;
//!
//!     fn derivative(&self, t: f64, x: &Self::State, u: &Vec3) -> Result<Self::State, Diverged> {
//!         let y = self.sample(t, x)?;
//!         let (omega_dot, w_dot) = (y.terms.attitude_drift(&y.w), y.terms.rate_drift(&y.w, u));
//!         Ok(Vector6::new(omega_dot[0], omega_dot[1], omega_dot[2], w_dot[0], w_dot[1], w_dot[2]))
//!     }
//!     fn sample(&self, t: f64, x: &Self::State) -> Result<CascadeSample, Diverged> {
//!         if !x.iter().all(|v| v.is_finite()) {
//!             return Err(Diverged);
//!         }
//!         let terms = CascadeTerms {
//!             g_omega: Mat3::identity(),
//!             f_omega: Vec3::zeros(),
//!             g_w: Mat3::identity() * (-self.damping / self.inertia),
//!             f_w: Mat3::identity() / self.inertia,
//!         };
//!         let (omega, w) = self.cascade_part(x);
//!         Ok(CascadeSample { t, omega, w, terms })
//!     }
//!     fn actuate(&self, _: f64, _: &Self::State, u: &Vec3, _: &mut ()) -> Result<Vec3, Diverged> {
//!         Ok(*u)
//!     }
//!     fn cascade_part(&self, x: &Self::State) -> (Vec3, Vec3) {
//!         (x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into())
//!     }
//! }
//!
//! fn main() -> Result<(), Diverged> {
//!     let rotor = Rotor { inertia: 2.0, damping: 0.5 };
//!     let (h, mut x) = (1e-3, Vector6::new(0.3, -0.2, 0.1, 0.0, 0.0, 0.0));
//!     for k in 0..5000 {
//!         // A finite-time-flavoured law: u = −J (sig^{1/2}(Ω) + 2 w), held over the sample.
//!         let (omega, w) = rotor.cascade_part(&x);
//!         let u = -(omega.map(|e| sig(e, 0.5)) + w * 2.0) * rotor.inertia;
//!         x = rk4_step(&mut |t, x| rotor.derivative(t, x, &u), k as f64 * h, &x, h)?.0;
//!     }
//!     assert!(rotor.cascade_part(&x).0.norm() < 1e-3);
//!     Ok(())
//! }
//! ```

use nalgebra::{Matrix3, Vector3};

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

pub mod audit;
#[cfg(feature = "serde")]
pub mod de;
pub mod fmt;
mod fractional;
pub mod integrate;
mod traits;

pub use fractional::{over_norm_pow, pow_abs, sig, sig_vec, unit, Power};
pub use traits::{
    CommandFilter, Controller, ExactSensing, NoObserver, Observer, OutputAhead, Plant, Sensing,
    Serial, SharedPoint, Unshared,
};

/// A 3-vector of `f64` (attitude angles, rates, moments, disturbances).
pub type Vec3 = Vector3<f64>;
/// A 3×3 matrix of `f64`.
pub type Mat3 = Matrix3<f64>;

/// The known terms of the control-oriented model (21)–(22) at one instant.
///
/// Units are those of the plant: for the RLV, Ω in rad, w in rad/s, u in N·m, so
/// `g_omega` is dimensionless, `f_omega` is rad/s, `g_w` is 1/s and `f_w` is 1/(kg·m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeTerms {
    /// G_Ω of Eq. (23): maps body rates to attitude-angle rates.
    pub g_omega: Mat3,
    /// F_Ω of Eq. (25): the drift of the attitude angles.
    pub f_omega: Vec3,
    /// G_w = −I⁻¹ M I of Eq. (24), evaluated at the current rate; G_w w = −I⁻¹(w × I w).
    pub g_w: Mat3,
    /// F_w = I⁻¹: maps the input to rate derivatives.
    pub f_w: Mat3,
}

impl CascadeTerms {
    /// The known part of Ω̇ in Eq. (21): G_Ω w + F_Ω.
    pub fn attitude_drift(&self, w: &Vec3) -> Vec3 {
        self.g_omega * w + self.f_omega
    }

    /// The known part of ẇ in Eq. (22): G_w w + F_w u.
    pub fn rate_drift(&self, w: &Vec3, u: &Vec3) -> Vec3 {
        self.g_w * w + self.f_w * u
    }
}

/// What a sampled block sees of the plant at one sample: the measured outputs and the known
/// model terms evaluated there.
///
/// Both Ω and w are treated as measured (the paper's observer (31) and control law (62) use
/// w; see the project's paper notes, item 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeSample {
    /// Sample time, s.
    pub t: f64,
    /// Outer-loop state Ω (for the RLV [α, β, μ] in rad).
    pub omega: Vec3,
    /// Inner-loop state w (for the RLV [p, q, r] in rad/s).
    pub w: Vec3,
    /// The known terms of Eqs. (21)–(25) at this sample.
    pub terms: CascadeTerms,
}

/// The outer-loop command and its time derivative at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Commanded outer state Ω_d.
    pub omega_d: Vec3,
    /// Its derivative Ω̇_d.
    pub omega_d_dot: Vec3,
}

/// Disturbance estimates for both loops, in the units of Ω̇ and ẇ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DisturbanceEstimate {
    /// Estimate of d_Ω in Eq. (21).
    pub d_omega: Vec3,
    /// Estimate of d_w in Eq. (22).
    pub d_w: Vec3,
}

impl DisturbanceEstimate {
    /// No estimate: both loops zero (the controller runs without an observer).
    pub const ZERO: Self = Self {
        d_omega: Vec3::new(0.0, 0.0, 0.0),
        d_w: Vec3::new(0.0, 0.0, 0.0),
    };
}

/// What a controller returns at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// The input u to hold over the next sample (for the RLV, the moment [L̄, M̄, N̄] in N·m).
    pub u: Vec3,
    /// The outer loop's virtual command w̄_d (Eq. (39) for the proposed design).
    pub rate_command: Vec3,
    /// The inner loop's reference after filtering, ψ_w1 (Eq. (51)).
    pub rate_reference: Vec3,
    /// The derivative of the inner loop's reference, ψ̇_w1.
    pub rate_reference_dot: Vec3,
    /// A command the plant applies as it is, in place of the actuation of `u` (for the RLV in
    /// surface actuation: the deflections [δ_a, δ_f, δ_t], rad, instead of a moment for the
    /// allocation to turn into them); `None` (every built-in controller) for `u` alone. The
    /// plant says what u it amounts to ([`Plant::actuate_direct`]), which the observer and
    /// the record take as the applied input; a plant that takes no direct command stops the
    /// run ([`BlockError::DirectInput`]).
    pub direct: Option<Vec3>,
}

/// Why a sampled block could not produce an output.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BlockError {
    /// A matrix the law must invert is singular at this sample.
    #[error("{matrix} is singular at t = {} s; {hint}", fmt::Num(*.t))]
    Singular {
        /// Which matrix (e.g. "G_Ω").
        matrix: &'static str,
        /// Sample time, s.
        t: f64,
        /// What the user can do about it.
        hint: &'static str,
    },
    /// A value the block computed is NaN or infinite.
    #[error("{quantity} is not finite at t = {} s; {hint}", fmt::Num(*.t))]
    NonFinite {
        /// Which quantity.
        quantity: &'static str,
        /// Sample time, s.
        t: f64,
        /// What the user can do about it.
        hint: &'static str,
    },
    /// The controller gave a direct command ([`ControlOutput::direct`]) that the plant does
    /// not take.
    #[error("the controller commanded the plant's input directly at t = {} s, which this plant does not take; {hint}", fmt::Num(*.t))]
    DirectInput {
        /// Sample time, s.
        t: f64,
        /// What the user can do about it.
        hint: &'static str,
    },
}

/// Checks that every entry of a vector is finite.
pub fn all_finite(v: &Vec3) -> bool {
    v.iter().all(|x| x.is_finite())
}
