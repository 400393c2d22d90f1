//! Linearization of the plant at a flight condition, and its open-loop modes.

use cascade_core::Plant;
use faer::Mat;

use crate::{DynamicsError, RlvInput, RlvPlant, State};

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

/// Eigenvalues of a square matrix with `faer`, sorted by frequency then imaginary part.
pub fn modes(a: &Mat<f64>) -> Result<Vec<ModeInfo>, String> {
    let ev = a
        .eigenvalues()
        .map_err(|e| format!("eigen-decomposition failed: {e:?}"))?;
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

/// The sub-matrix of rows and columns `ix` (e.g. the elastic block).
pub fn block(a: &Mat<f64>, ix: &[usize]) -> Mat<f64> {
    Mat::from_fn(ix.len(), ix.len(), |i, j| a[(ix[i], ix[j])])
}
