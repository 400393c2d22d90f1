//! Cascade sliding-mode attitude controllers for plants in the form (21)–(22).
//!
//! One job: turn a sample (Ω, w and the model terms), a reference (Ω_d, Ω̇_d) and disturbance
//! estimates into an input u, as a [`cascade_core::Controller`]:
//!
//! - [`SuperTwistingCascade`]: the paper's design. Outer loop, Theorem 2: fast surface (37),
//!   super-twisting reaching law (38), virtual rate command (39). A command filter (any
//!   [`cascade_core::CommandFilter`], the paper's being the integral sliding-mode filter of
//!   Eq. (51)) gives ψ_w1 and ψ̇_w1. Inner loop, Theorem 4: surface (60), reaching law (61),
//!   moment command (62).
//! - [`ConventionalSmc`]: the comparison, a cascade first-order SMC in the spirit of Shtessel,
//!   Hall & Jackson (2000): linear surfaces, equivalent control and a boundary-layer switch,
//!   no disturbance observer.
//! - [`audit_theorem2`] (conditions (40) and (63)), [`xi_matrices`] (Eq. (46)) and
//!   [`propose_reaching_gains`].
//!
//! What it does not do: it knows no vehicle, and it does not estimate disturbances (pass the
//! estimates of any [`cascade_core::Observer`]).
//!
//! Key design decisions (paper notes, items 11–13):
//! - The derivative of the surface uses d/dE sig^{(m+n)/n}(E) = ((m+n)/n)|E|^{m/n}; the paper
//!   prints the coefficient as m/n (and n/m). [`SurfaceDerivative::AsPrinted`] keeps the printed
//!   one for comparison.
//! - Laws (39) and (62) contain Ė, which depends on the input being computed. The exact
//!   resolution chooses the input so that Ṡ = (l₀I + D(E))Ė equals the reaching law with d̂ in
//!   place of d; (l₀I + D) is diagonal and positive, so always invertible.
//!   [`AlgebraicLoop::MeasuredRate`] instead evaluates Ė with the measured rate, as a literal
//!   reading of the printed laws.
//! - S/‖S‖^{1/2} and S/‖S‖ are zero at S = 0.

mod gains;
mod smc;
mod supertwisting;

pub use gains::{audit_theorem2, propose_reaching_gains, xi_matrices, ReachingGains, SurfaceGains};
pub use smc::{ConventionalSmc, SmcLoopGains, SmcState};
pub use supertwisting::{
    AlgebraicLoop, FilterStart, StLoop, StState, SuperTwistingCascade, SurfaceDerivative,
};

/// Why controller parameters are not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A gain is out of its admissible range.
    #[error("controller gain {name} = {value} is invalid: {requirement}")]
    Gain {
        /// Name in the paper's symbols.
        name: String,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
}

/// The inverse of a model matrix (G_Ω or F_w), or the error that names it.
pub(crate) fn invert(
    m: &cascade_core::Mat3,
    name: &'static str,
    t: f64,
) -> Result<cascade_core::Mat3, cascade_core::BlockError> {
    m.try_inverse().ok_or(cascade_core::BlockError::Singular {
        matrix: name,
        t,
        hint: "the model matrix must be invertible along the trajectory (for the RLV, |β| < 90°)",
    })
}
