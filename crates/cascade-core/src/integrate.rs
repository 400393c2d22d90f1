//! Fixed-step integration.
//!
//! Sliding-mode laws are discontinuous; adaptive integrators stall on them. The plant is
//! integrated with classical fourth-order Runge–Kutta at a fixed step while the sampled blocks
//! hold their outputs.

use core::ops::{Add, Mul};

/// One classical RK4 step of ẋ = f(t, x) from (t, x) over `h`.
///
/// Returns the new state and the first stage k₁ = f(t, x) (the derivative at the start of the
/// step, which callers can log without a fifth evaluation). Errors from `f` stop the step.
#[inline]
pub fn rk4_step<X, E>(
    f: &mut impl FnMut(f64, &X) -> Result<X, E>,
    t: f64,
    x: &X,
    h: f64,
) -> Result<(X, X), E>
where
    X: Copy + Add<Output = X> + Mul<f64, Output = X>,
{
    let k1 = f(t, x)?;
    rk4_step_from(f, t, x, k1, h)
}

/// [`rk4_step`] with the first stage k₁ = f(t, x) already evaluated by the caller (for
/// instance with quantities shared with a sample at the same state).
#[inline]
pub fn rk4_step_from<X, E>(
    f: &mut impl FnMut(f64, &X) -> Result<X, E>,
    t: f64,
    x: &X,
    k1: X,
    h: f64,
) -> Result<(X, X), E>
where
    X: Copy + Add<Output = X> + Mul<f64, Output = X>,
{
    let k2 = f(t + 0.5 * h, &(*x + k1 * (0.5 * h)))?;
    let k3 = f(t + 0.5 * h, &(*x + k2 * (0.5 * h)))?;
    let k4 = f(t + h, &(*x + k3 * h))?;
    let next = *x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    Ok((next, k1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fourth_order_on_exponential_decay() {
        let mut f = |_t: f64, x: &f64| -> Result<f64, ()> { Ok(-*x) };
        let mut err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = 1.0;
            for k in 0..n {
                x = rk4_step(&mut f, k as f64 * h, &x, h).unwrap().0;
            }
            (x - (-1.0f64).exp()).abs()
        };
        let ratio = err(10) / err(20);
        assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
    }
}
