//! Disturbance observers for plants in the cascade form (21)–(22).
//!
//! One job: estimate the lumped disturbances d_Ω and d_w from measurements of Ω and w and the
//! known model terms, as sampled blocks implementing [`cascade_core::Observer`].
//!
//! - [`Ftsmdo`]: the fast-terminal sliding-mode disturbance observer of Theorem 1,
//!   Eqs. (27)–(31), one [`FtsmdoLoop`] per loop, with the switching term discretized
//!   explicitly (the paper's) or implicitly (event-capturing), and optional smoothing.
//! - [`LinearDob`]: a linear (high-gain) disturbance observer, the classical baseline.
//! - [`audit_theorem1`], [`propose_gains`], [`settling_time_bound`]: the gain condition (29)
//!   and the finite-time bound of the proof.
//!
//! What it does not do: it knows nothing about vehicles; give it any plant whose sample
//! carries G_Ω, F_Ω, G_w, F_w.
//!
//! Cargo feature `serde` (default): `Serialize` and `Deserialize` for the gain and option types
//! ([`FtsmdoGains`], [`FtsmdoLoopConfig`], [`Discretization`]), so that configuration files can
//! hold them; each gain is checked as it is read ([`cascade_core::de`]), so that a bad value is
//! refused at its own place in the file. Without it (`default-features = false`) the crate does
//! not depend on serde.
//!
//! Key design decision: the paper defines the estimate as the injection term itself
//! (d̂ = −α A/‖A‖ − k₁ sig^{p/q}(A) − k₂ sig^{q/p}(A)), which contains the discontinuous unit
//! vector. Sampled explicitly, that term can alternate between ±α every sample whenever α is
//! larger than the disturbance (discretization chattering). The implicit discretization
//! ([`Discretization::Implicit`]) solves the switching part at the end of the step, as an
//! implicit Euler step of the set-valued sign (Acary & Brogliato 2010; Huber, Acary &
//! Brogliato 2016): inside the ball ‖Ā‖ ≤ hα it lands exactly on A = 0 and returns the
//! equivalent injection, so the estimate stops chattering without changing the gains.
//!
//! # Example: one loop on a plant that is not an RLV
//!
//! A rate loop ẋ = u + d with an unknown constant d, sampled at 1 ms; the observer knows u.
//!
//! ```rust
//! use cascade_core::Vec3;
//! use sm_observers::{audit_theorem1, Discretization, FtsmdoGains, FtsmdoLoop, ObserverError};
//!
//! fn main() -> Result<(), ObserverError> {
//!     let gains = FtsmdoGains { alpha: 1.0, ..FtsmdoGains::PAPER };
//!     let d = Vec3::new(0.4, -0.2, 0.1);
//!     assert!(audit_theorem1("w", &gains, d.norm()).holds()); // condition (29): α ≥ ‖d‖
//!     let obs = FtsmdoLoop::new(gains, Discretization::Implicit, None)?;
//!     let (h, mut x) = (1e-3, Vec3::zeros());
//!     let mut st = obs.init(&x);
//!     let mut estimate = Vec3::zeros();
//!     for k in 0..2000 {
//!         let u = Vec3::new((k as f64 * h).sin(), 0.0, 0.5);
//!         estimate = obs.correct(&mut st, &x, h);
//!         obs.predict(&mut st, &u, h);
//!         x += (u + d) * h; // the true plant over one sample
//!     }
//!     assert!((estimate - d).norm() < 1e-9);
//!     Ok(())
//! }
//! ```

mod ftsmdo;
mod linear;

pub use ftsmdo::{
    audit_theorem1, propose_gains, settling_time_bound, Discretization, Ftsmdo, FtsmdoGains,
    FtsmdoLoop, FtsmdoLoopConfig, FtsmdoState, LoopState,
};
pub use linear::{LinearDob, LinearDobState};

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// Why observer parameters are not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ObserverError {
    /// A gain is out of its admissible range.
    #[error("observer gain {name} = {value} is invalid: {requirement}")]
    Gain {
        /// Gain name in the paper's symbols.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
}
