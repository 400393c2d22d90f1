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
//!   no disturbance observer. [`SmcLoopGains::designed`] gives its gains by that paper's
//!   reaching condition from a [`SmcDesignSpec`] (disturbance bound, reaching margin,
//!   bandwidth, sample time), [`SmcLoopGains::audit`] checks them and
//!   [`SmcLoopGains::layer_bound`] states the residual they leave.
//! - [`NdiCascade`]: a second published baseline, cascade nonlinear dynamic inversion with
//!   proportional-integral loops (da Costa, Chu & Mulder, J. Spacecraft and Rockets 40(1),
//!   2003), gains [`NdiLoopGains`] from a bandwidth and damping per loop, integral clamp
//!   against windup; the observer's estimates are ignored unless
//!   [`NdiCascade::use_estimate`] is set.
//! - [`audit_theorem2`] (conditions (40) and (63)), [`xi_matrices`] (Eq. (46)) and
//!   [`propose_reaching_gains`].
//!
//! What it does not do: it knows no vehicle, and it does not estimate disturbances (pass the
//! estimates of any [`cascade_core::Observer`]).
//!
//! Cargo feature `serde` (default): `Serialize` and `Deserialize` for the gain, design and
//! option types ([`SurfaceGains`], [`ReachingGains`], [`SmcLoopGains`], [`SmcDesignSpec`],
//! [`NdiLoopGains`], the design inputs [`SmcLoopDesign`] and [`NdiLoopDesign`],
//! [`SurfaceDerivative`], [`AlgebraicLoop`], [`FilterStart`]), so that configuration files can
//! hold them; each number is checked as it is read ([`cascade_core::de`]), so that a bad value is
//! refused at its own place in the file. Without it (`default-features = false`) the crate does
//! not depend on serde.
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
//!
//! # Example: the whole design on a double integrator
//!
//! Ω̇ = w + d_Ω, ẇ = u + d_w with constant disturbances
//! (`cascade_sim::testing::DoubleIntegrator`), the observer of `sm-observers`, the filter of
//! `sm-filters`, sampled at 1 ms on the engine of `cascade-sim` (all three are needed to run
//! the example, not to use this crate).
//!
//! ```rust
//! use cascade_core::{Reference, Unshared, Vec3};
//! use cascade_sim::testing::{CascadeState, CommandFn, DoubleIntegrator};
//! use cascade_sim::{ClosedLoop, Simulation, Timing};
//! use sm_filters::{FilterScheme, IntegralSlidingFilter, StageGains};
//! use sm_observers::{Discretization::Implicit, Ftsmdo, FtsmdoGains, FtsmdoLoop};
//! use st_control::{AlgebraicLoop, FilterStart, ReachingGains, StLoop, SuperTwistingCascade};
//! use st_control::{SurfaceDerivative, SurfaceGains};
//!
//! const D_OMEGA: Vec3 = Vec3::new(0.02, -0.01, 0.0);
//! const D_W: Vec3 = Vec3::new(0.5, -0.3, 0.2);
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let ftsmdo =
//!         |alpha| FtsmdoLoop::new(FtsmdoGains { alpha, ..FtsmdoGains::PAPER }, Implicit, None);
//!     let observer = Ftsmdo { attitude: ftsmdo(0.05)?, rate: ftsmdo(1.0)? };
//!     let lp = |s, r| StLoop::new("w", s, r, SurfaceDerivative::Corrected, AlgebraicLoop::Exact);
//!     let controller = SuperTwistingCascade {
//!         outer: lp(SurfaceGains::PAPER_OUTER, ReachingGains::PAPER_OUTER)?,
//!         inner: lp(SurfaceGains::PAPER_INNER, ReachingGains::PAPER_INNER)?,
//!         filter: IntegralSlidingFilter::new(
//!             StageGains::PAPER,
//!             StageGains::PAPER,
//!             FilterScheme::Implicit,
//!         )?,
//!         filter_start: FilterStart::FirstCommand,
//!     };
//!     let parts = ClosedLoop {
//!         plant: Unshared(DoubleIntegrator { disturbance: |_| (D_OMEGA, D_W) }),
//!         observer,
//!         controller,
//!         commands: CommandFn(|t| Reference {
//!             omega_d: Vec3::new((0.5 * t).sin(), 0.2, -0.1),
//!             omega_d_dot: Vec3::new(0.5 * (0.5 * t).cos(), 0.0, 0.0),
//!         }),
//!     };
//!     let timing = Timing { sample_time: 1e-3, substeps: 1, duration: 3.0 };
//!     let x0 = CascadeState { omega: Vec3::new(0.3, -0.2, 0.1), w: Vec3::zeros() };
//!     let mut sim = Simulation::builder(parts, timing, x0).build()?;
//!     sim.run_to_end(&mut ());
//!     let last = sim.last().ok_or("no sample")?;
//!     assert!((last.sample.omega - last.reference.omega_d).norm() < 1e-4); // tracking error E
//!     assert!((last.estimate.d_w - D_W).norm() < 1e-3); // the observer's d̂_w
//!     Ok(())
//! }
//! ```

mod design;
mod gains;
mod ndi;
mod smc;
mod supertwisting;

pub use design::{NdiLoopDesign, SmcLoopDesign};
pub use gains::{
    audit_theorem2, propose_reaching_gains, xi_matrices, LoopKind, ReachingGains, SurfaceGains,
};
pub use ndi::{NdiCascade, NdiLoopGains, NdiState};
pub use smc::{ConventionalSmc, SmcDesignSpec, SmcLoopGains, SmcState};
pub use supertwisting::{
    AlgebraicLoop, FilterStart, StLoop, StState, SuperTwistingCascade, SurfaceDerivative,
};

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

use cascade_core::fmt::Num;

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
    /// The exponents of a fast surface, Eqs. (37) and (60), are not m > n.
    #[error(
        "surface exponent m = {} must exceed n = {} (the fast surface needs m > n > 0)",
        Num(*.m),
        Num(*.n)
    )]
    SurfaceExponents {
        /// m.
        m: f64,
        /// n.
        n: f64,
    },
    /// The layer margin c of a designed SMC loop ([`SmcLoopDesign`]) is above 1.
    #[error(
        "layer_margin = {} must be at most 1 (h (K + ρ/φ) ≤ 1 keeps the sampled layer from overshooting)",
        Num(*.layer_margin)
    )]
    LayerMargin {
        /// c.
        layer_margin: f64,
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

/// The inverse of a model matrix that is often the same from one sample to the next (F_w = I⁻¹
/// is constant for a vehicle of fixed inertia), kept with the matrix it inverts and recomputed
/// only when the matrix changes. The matrices are compared bit for bit, so a kept inverse is
/// exactly what inverting again would give.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KeptInverse(Option<(cascade_core::Mat3, cascade_core::Mat3)>);

impl KeptInverse {
    /// The inverse of `m`, from the one kept if `m` is the matrix it inverts, else computed
    /// (and kept); the error names `name` when `m` is singular.
    #[inline]
    pub fn of(
        &mut self,
        m: &cascade_core::Mat3,
        name: &'static str,
        t: f64,
    ) -> Result<cascade_core::Mat3, cascade_core::BlockError> {
        if let Some((of, inverse)) = &self.0 {
            if same_bits(of.as_slice(), m.as_slice()) {
                return Ok(*inverse);
            }
        }
        let inverse = invert(m, name, t)?;
        self.0 = Some((*m, inverse));
        Ok(inverse)
    }
}

/// Whether two arrays hold the same bits (so that a value kept for one stands exactly for the
/// other: no NaN or signed-zero ambiguity).
#[inline]
pub(crate) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use cascade_core::{BlockError, Mat3};

    /// A kept inverse equals a fresh inversion bit for bit, follows a matrix that changes
    /// (including a change of the sign of a zero entry), and names a singular matrix.
    #[test]
    fn kept_inverse_is_the_inverse_of_the_current_matrix() {
        let a = Mat3::new(2.0, 0.3, 0.0, -0.1, 1.5, 0.2, 0.0, 0.4, 3.0);
        let mut b = a;
        b[(1, 1)] = 1.25;
        let mut c = a;
        c[(0, 2)] = -0.0;
        let bits = |m: &Mat3| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let mut kept = KeptInverse::default();
        for m in [a, a, b, b, a, c, a] {
            let fresh = m.try_inverse().unwrap();
            assert_eq!(bits(&kept.of(&m, "M", 0.0).unwrap()), bits(&fresh));
            assert_eq!(kept.0.map(|(of, _)| bits(&of)), Some(bits(&m)));
        }
        let err = kept.of(&Mat3::zeros(), "F_w", 1.5).unwrap_err();
        assert!(
            matches!(err, BlockError::Singular { matrix: "F_w", .. }),
            "{err}"
        );
        // A failed inversion does not replace the kept pair.
        assert_eq!(kept.0.map(|(of, _)| bits(&of)), Some(bits(&a)));
    }
}
