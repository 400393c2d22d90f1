//! Numbers read from configuration files and checked as they are read: `deserialize_with`
//! helpers for the gain types of the block crates.
//!
//! A helper refuses a number outside its range while the parser is at the number, so that a
//! parser that locates its errors (RON's) reports the value at its own line and column. The
//! message is the value ([`Num`]) followed by the requirement: `-1 must be finite and > 0`.
//! The requirements are the constants [`POSITIVE`], [`NON_NEGATIVE`] and [`TIME`], which other
//! checked types of the same files use too, so that every file says the same of a bad value.
//!
//! ```
//! use serde::de::{value::Error, IntoDeserializer};
//!
//! // In a gain type: `#[serde(deserialize_with = "cascade_core::de::positive")] k: f64`.
//! let read = |v: f64| cascade_core::de::positive(v.into_deserializer());
//! assert_eq!(read(2.0), Ok::<f64, Error>(2.0));
//! assert_eq!(read(-1.0).unwrap_err().to_string(), "-1 must be finite and > 0");
//! ```

use core::fmt;
use core::marker::PhantomData;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer};

use crate::fmt::Num;

/// What a gain, an exponent, a bandwidth or a scale satisfies (completes "VALUE …").
pub const POSITIVE: &str = "must be finite and > 0";

/// What a switching gain or a bound satisfies (completes "VALUE …").
pub const NON_NEGATIVE: &str = "must be finite and ≥ 0";

/// What a time span (a time constant, s) satisfies (completes "VALUE …").
pub const TIME: &str = "must be a finite time > 0 s";

/// A range of numbers: which ones it holds and what a number outside it must be.
trait Range {
    /// What every number in the range satisfies (completes "VALUE …").
    const REQUIREMENT: &'static str;

    /// Whether `v` is in the range (false for NaN).
    fn holds(v: f64) -> bool;
}

/// Finite and > 0.
enum Positive {}

impl Range for Positive {
    const REQUIREMENT: &'static str = POSITIVE;
    fn holds(v: f64) -> bool {
        v.is_finite() && v > 0.0
    }
}

/// Finite and ≥ 0.
enum NonNegative {}

impl Range for NonNegative {
    const REQUIREMENT: &'static str = NON_NEGATIVE;
    fn holds(v: f64) -> bool {
        v.is_finite() && v >= 0.0
    }
}

/// A time span: finite and > 0 s.
enum Time {}

impl Range for Time {
    const REQUIREMENT: &'static str = TIME;
    fn holds(v: f64) -> bool {
        v.is_finite() && v > 0.0
    }
}

/// A number read and checked against `R` (the value inside an `Option` is read through it, so
/// that `Some(-1.0)` is refused at the number too).
struct Checked<R>(f64, PhantomData<R>);

impl<'de, R: Range> Deserialize<'de> for Checked<R> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if R::holds(v) {
            Ok(Checked(v, PhantomData))
        } else {
            Err(D::Error::custom(Refused {
                value: v,
                requirement: R::REQUIREMENT,
            }))
        }
    }
}

/// The message of a refused number: the value, then what it must be.
struct Refused {
    value: f64,
    requirement: &'static str,
}

impl fmt::Display for Refused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", Num(self.value), self.requirement)
    }
}

/// Reads a number that must be finite and > 0 ([`POSITIVE`]).
pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Checked::<Positive>::deserialize(d).map(|c| c.0)
}

/// Reads a number that must be finite and ≥ 0 ([`NON_NEGATIVE`]).
pub fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Checked::<NonNegative>::deserialize(d).map(|c| c.0)
}

/// Reads a time span in seconds, finite and > 0 ([`TIME`]).
pub fn time_s<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Checked::<Time>::deserialize(d).map(|c| c.0)
}

/// Reads an optional number that, when present, must be finite and > 0 ([`POSITIVE`]); use
/// with `#[serde(default)]` so that a missing field is `None`.
pub fn option_positive<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<Checked<Positive>>::deserialize(d).map(|o| o.map(|c| c.0))
}

/// Reads an optional time span in seconds that, when present, must be finite and > 0
/// ([`TIME`]); use with `#[serde(default)]` so that a missing field is `None`.
pub fn option_time_s<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<Checked<Time>>::deserialize(d).map(|o| o.map(|c| c.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::value::{Error, F64Deserializer};
    use serde::de::IntoDeserializer;

    fn read(f: fn(F64Deserializer<Error>) -> Result<f64, Error>, v: f64) -> Result<f64, String> {
        f(v.into_deserializer()).map_err(|e| e.to_string())
    }

    /// Each helper keeps the numbers of its range and refuses the rest with the value and the
    /// requirement (NaN and the infinities always refused).
    #[test]
    fn each_range_keeps_its_numbers_and_names_the_rest() {
        type Reader = fn(F64Deserializer<Error>) -> Result<f64, Error>;
        let cases: [(Reader, &str, &[f64], &[f64]); 3] = [
            (positive, POSITIVE, &[1e-300, 3.0], &[0.0, -1.0]),
            (non_negative, NON_NEGATIVE, &[0.0, 2.0], &[-1e-300]),
            (time_s, TIME, &[1e-6, 40.0], &[0.0, -0.001]),
        ];
        for (f, requirement, good, bad) in cases {
            for v in good {
                assert_eq!(read(f, *v), Ok(*v));
            }
            let non_finite = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
            for v in bad.iter().chain(&non_finite) {
                assert_eq!(read(f, *v), Err(format!("{} {requirement}", Num(*v))));
            }
        }
        assert_eq!(
            read(positive, -2.5),
            Err("-2.5 must be finite and > 0".into())
        );
    }

    /// A missing optional number is `None` (one that is present is read as above).
    #[test]
    fn an_absent_optional_number_is_none() {
        use serde::de::value::UnitDeserializer;
        let none = || -> UnitDeserializer<Error> { ().into_deserializer() };
        assert_eq!(option_time_s(none()), Ok(None));
        assert_eq!(option_positive(none()), Ok(None));
    }
}
