//! The aeroservoelastic RLV plant of `rlv-dynamics` linearized at a flight condition, and its
//! open-loop modes: the numerical Jacobian A = ∂f/∂x ([`jacobian`]), a square block of it
//! ([`block`]) and its eigenvalues as frequencies and damping ratios ([`modes`], with `faer`).
//!
//! A crate of its own so that the eigenvalue solver and its dependencies are built only where
//! the linearization is used.
//!
//! # Example: the bending modes found again in the Jacobian
//!
//! ```rust
//! use rlv_aero::AeroData;
//! use rlv_dynamics::state::paper_initial_state;
//! use rlv_dynamics::{idx, RlvInput, RlvPlant, Vehicle};
//! use rlv_linearize::{block, jacobian, modes};
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let plant = RlvPlant::builder(Vehicle::winged_cone()?, AeroData::winged_cone()?).build()?;
//!     let x = paper_initial_state(); // h = 30 km, v = 2400 m/s, α = 5.62°, β = 28.65°, μ = −5.46°
//!     let a = jacobian(&plant, 0.0, &x, &RlvInput::ZERO)?;
//!     // The elastic block (η and η̇ of the three modes) has the vehicle's bending modes.
//!     let elastic = modes(&block(&a, &(idx::ETA..idx::ETA + 6).collect::<Vec<_>>()))?;
//!     let first = plant.vehicle().modes[0].frequency;
//!     assert!(elastic.iter().any(|m| (m.frequency - first).abs() < 1e-4));
//!     Ok(())
//! }
//! ```

use cascade_core::Plant;
use faer::Mat;

use rlv_dynamics::{DynamicsError, RlvInput, RlvPlant, State};

/// The numerical Jacobian A = ∂f/∂x at (t, x, input), by central differences: column j is
/// (f(x + h_j e_j) − f(x − h_j e_j)) / (2 h_j) with the step h_j = 10⁻⁷ · max(|x_j|, 10⁻²)
/// scaled to the component, in its unit (see [`State`]).
pub fn jacobian(
    plant: &RlvPlant,
    t: f64,
    x: &State,
    input: &RlvInput,
) -> Result<Mat<f64>, DynamicsError> {
    let n = x.len();
    let mut a = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        let h = 1e-7 * x[j].abs().max(1e-2);
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        let fp = plant.derivative(t, &xp, input)?;
        let fm = plant.derivative(t, &xm, input)?;
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Ok(a)
}

/// One open-loop mode: eigenvalue λ = σ + iω_d, with natural frequency |λ| and damping −σ/|λ|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeInfo {
    /// Real part σ, 1/s.
    pub re: f64,
    /// Imaginary part ω_d, rad/s.
    pub im: f64,
    /// Natural frequency |λ|, rad/s.
    pub frequency: f64,
    /// Damping ratio −σ/|λ| (1 for a stable real pole, −1 for an unstable one, NaN at λ = 0).
    pub damping: f64,
}

/// Why the modes of a matrix could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModesError {
    /// The matrix is not square.
    #[error("the matrix is {rows}×{cols}; modes need a square matrix (a Jacobian from `jacobian` or a square `block` of it)")]
    NotSquare {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// An entry is NaN or infinite.
    #[error("entry ({row}, {col}) = {value} is not finite; linearize at a state where the plant's derivative is finite")]
    NonFinite {
        /// Row of the first such entry.
        row: usize,
        /// Its column.
        col: usize,
        /// Its value.
        value: f64,
    },
    /// The eigenvalue iteration reached its iteration limit.
    #[error("the eigenvalue iteration did not converge on the {dimension}×{dimension} matrix; check that its entries are of reasonable scale")]
    NoConvergence {
        /// Size of the matrix.
        dimension: usize,
    },
}

/// Eigenvalues of a square matrix with `faer`, sorted by frequency then imaginary part.
///
/// The matrix must be square with finite entries ([`ModesError`] otherwise).
pub fn modes(a: &Mat<f64>) -> Result<Vec<ModeInfo>, ModesError> {
    check_square_finite(a)?;
    let ev = a.eigenvalues().map_err(|_| ModesError::NoConvergence {
        dimension: a.nrows(),
    })?;
    let mut out: Vec<ModeInfo> = ev
        .iter()
        .map(|l| {
            let f = (l.re * l.re + l.im * l.im).sqrt();
            ModeInfo {
                re: l.re,
                im: l.im,
                frequency: f,
                damping: -l.re / f,
            }
        })
        .collect();
    out.sort_by(|a, b| {
        a.frequency
            .total_cmp(&b.frequency)
            .then(a.im.total_cmp(&b.im))
    });
    Ok(out)
}

/// The preconditions of [`modes`]: a square matrix (faer panics otherwise) with finite entries
/// (column-major search, so the first bad entry of the first bad column is named).
fn check_square_finite(a: &Mat<f64>) -> Result<(), ModesError> {
    let (rows, cols) = (a.nrows(), a.ncols());
    if rows != cols {
        return Err(ModesError::NotSquare { rows, cols });
    }
    for col in 0..cols {
        for row in 0..rows {
            let value = a[(row, col)];
            if !value.is_finite() {
                return Err(ModesError::NonFinite { row, col, value });
            }
        }
    }
    Ok(())
}

/// The sub-matrix of rows and columns `ix` (e.g. the elastic block).
///
/// # Panics
///
/// If an index in `ix` is not a row and column of `a` (as slice indexing does).
pub fn block(a: &Mat<f64>, ix: &[usize]) -> Mat<f64> {
    Mat::from_fn(ix.len(), ix.len(), |i, j| a[(ix[i], ix[j])])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equality of errors with NaN values compared by their bits.
    fn same(a: &ModesError, b: &ModesError) -> bool {
        match (a, b) {
            (
                ModesError::NonFinite { row, col, value },
                ModesError::NonFinite {
                    row: r,
                    col: c,
                    value: v,
                },
            ) => (row, col) == (r, c) && value.to_bits() == v.to_bits(),
            _ => a == b,
        }
    }

    /// A 3×3 matrix of ones with one entry replaced.
    fn ones_with(at: (usize, usize), value: f64) -> Mat<f64> {
        Mat::from_fn(3, 3, |i, j| if (i, j) == at { value } else { 1.0 })
    }

    #[test]
    fn invalid_matrices_are_typed_errors() {
        let cases: [(Mat<f64>, ModesError, &str); 4] = [
            (
                Mat::zeros(2, 3),
                ModesError::NotSquare { rows: 2, cols: 3 },
                "2×3",
            ),
            (
                ones_with((2, 1), f64::INFINITY),
                ModesError::NonFinite {
                    row: 2,
                    col: 1,
                    value: f64::INFINITY,
                },
                "entry (2, 1) = inf",
            ),
            (
                ones_with((0, 2), f64::NAN),
                ModesError::NonFinite {
                    row: 0,
                    col: 2,
                    value: f64::NAN,
                },
                "entry (0, 2) = NaN",
            ),
            (
                Mat::zeros(0, 1),
                ModesError::NotSquare { rows: 0, cols: 1 },
                "0×1",
            ),
        ];
        for (a, expected, needle) in cases {
            let got = modes(&a).unwrap_err();
            assert!(same(&got, &expected), "{got:?} instead of {expected:?}");
            assert!(got.to_string().contains(needle), "`{needle}` not in: {got}");
        }
    }

    #[test]
    fn a_damped_oscillator_has_its_frequency_and_damping() {
        // ẍ + 2ζω ẋ + ω² x = 0 with ω = 3 rad/s, ζ = 0.1.
        let (w, z) = (3.0, 0.1);
        let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -w * w,
            (1, 1) => -2.0 * z * w,
            _ => 0.0,
        });
        let m = modes(&a).unwrap();
        assert_eq!(m.len(), 2);
        for mode in &m {
            assert!((mode.frequency - w).abs() < 1e-12, "{mode:?}");
            assert!((mode.damping - z).abs() < 1e-12, "{mode:?}");
        }
        assert!(
            m[0].im < 0.0 && m[1].im > 0.0,
            "sorted by imaginary part: {m:?}"
        );
    }
}
