//! Messages: numbers bounded in length whatever the value ([`Num`]), and an error with its
//! causes on one line ([`chain`]).
//!
//! `f64`'s own `Display` writes every digit of the integer part, so a diverged β of 1e300 rad
//! prints as a 301-digit number, and `{:.3}` keeps all of them. [`Num`] writes at most 17
//! significant digits (the shortest form that reads back to the same `f64`), switching to
//! scientific notation for magnitudes outside [1e-5, 1e16).

use core::fmt;

/// Largest magnitude written in positional notation (below it, the shortest round-trip form
/// has at most 17 significant digits and no exponent is needed).
const POSITIONAL_MAX: f64 = 1e16;
/// Smallest non-zero magnitude written in positional notation.
const POSITIONAL_MIN: f64 = 1e-5;
/// Largest magnitude written with a fixed number of decimals (`{:.3}`).
const FIXED_MAX: f64 = 1e9;

/// A number for an error or a report, written in bounded length.
///
/// Without a precision it is the shortest round-trip form (`0.1`, `28.65`, `1e300`,
/// `5e-324`); with one (`{:.3}`) it keeps that many decimals up to 10⁹ and is written as
/// `{:.6e}` beyond. NaN and the infinities are written as `NaN`, `inf` and `-inf`.
///
/// ```
/// use cascade_core::fmt::Num;
/// assert_eq!(Num(1e300).to_string(), "1e300");
/// assert_eq!(format!("{:.3}", Num(1e300)), "1.000000e300");
/// assert_eq!(format!("{:.3}", Num(28.65)), "28.650");
/// assert_eq!(Num(0.001).to_string(), "0.001");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = v.abs();
        match f.precision() {
            Some(p) if !v.is_finite() || a < FIXED_MAX => write!(f, "{v:.p$}"),
            Some(_) => write!(f, "{v:.6e}"),
            None if !v.is_finite() || a == 0.0 || (POSITIONAL_MIN..POSITIONAL_MAX).contains(&a) => {
                write!(f, "{v}")
            }
            None => write!(f, "{v:e}"),
        }
    }
}

/// An error and its causes on one line, joined by `": "` (what `anyhow` prints for `{:#}`):
/// `paper.ron: field `vehicle`: cannot load the vehicle: v.ron:3:5: …`. The one formatter of
/// error chains in the workspace, for libraries and tests that print or compare a whole error.
///
/// ```
/// use std::io;
/// #[derive(Debug)]
/// struct Outer(io::Error);
/// impl std::fmt::Display for Outer {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
///         f.write_str("cannot load the vehicle")
///     }
/// }
/// impl std::error::Error for Outer {
///     fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
///         Some(&self.0)
///     }
/// }
/// let e = Outer(io::Error::other("disk full"));
/// assert_eq!(cascade_core::fmt::chain(&e), "cannot load the vehicle: disk full");
/// ```
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::Num;

    /// Each regime, at and beside its edges; no output is longer than 24 characters.
    #[test]
    fn numbers_are_short_and_read_back() {
        let cases: &[(f64, &str, &str)] = &[
            (0.0, "0", "0.000"),
            (-0.0, "-0", "-0.000"),
            (1.0, "1", "1.000"),
            (28.65, "28.65", "28.650"),
            (1e-5, "0.00001", "0.000"),
            (9.99e-6, "9.99e-6", "0.000"),
            (1e16, "1e16", "1.000000e16"),
            (9_007_199_254_740_992.0, "9007199254740992", "9.007199e15"),
            (1e300, "1e300", "1.000000e300"),
            (
                -1.7976931348623157e308,
                "-1.7976931348623157e308",
                "-1.797693e308",
            ),
            (5e-324, "5e-324", "0.000"),
            (999_999_999.0, "999999999", "999999999.000"),
            (f64::NAN, "NaN", "NaN"),
            (f64::INFINITY, "inf", "inf"),
            (f64::NEG_INFINITY, "-inf", "-inf"),
        ];
        for &(v, plain, fixed) in cases {
            let shown = Num(v).to_string();
            assert_eq!(shown, plain, "{v:e}");
            assert_eq!(format!("{:.3}", Num(v)), fixed, "{v:e}");
            assert!(shown.len() <= 24, "{shown}");
            if v.is_finite() {
                assert_eq!(
                    shown.parse::<f64>().unwrap().to_bits(),
                    v.to_bits(),
                    "{shown}"
                );
            }
        }
    }
}
