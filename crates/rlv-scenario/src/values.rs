//! Checked scenario values: each type refuses, as it is read, a number outside its range, so
//! that the parser reports the error at the value's own line and column.
//!
//! A type says what a number is (a gain, a time, a count, an angle away from a singularity);
//! the field it sits in says what it is for. The requirements of gains and times are those of
//! [`cascade_core::de`], which the block crates' configuration types check their numbers with,
//! so that a file says the same of a bad value wherever it is. Where the same type serves two
//! loops or two stages (the block crates' loop types among them), the field that holds it is
//! read through [`in_loop`], which adds the [`Loop`] to the error, and runs the checks between
//! the loop's own values ([`LoopCheck`], the block crates' `validate` methods).

use std::fmt;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

/// Why a value was refused: the value and what it must be.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{} {requirement}", cascade_core::fmt::Num(*.value))]
pub struct ValueError {
    /// The value read.
    pub value: f64,
    /// What it must be (completes "VALUE …").
    pub requirement: &'static str,
}

/// A floating-point newtype whose every value passes `$ok`; read and written as a plain number.
macro_rules! checked_f64 {
    ($(#[$doc:meta])* $name:ident, $requirement:expr, |$v:ident| $ok:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, Deserialize)]
        #[serde(try_from = "f64", into = "f64")]
        pub struct $name(f64);

        impl $name {
            /// What every value satisfies (completes "VALUE …").
            pub const REQUIREMENT: &'static str = $requirement;

            /// The value, or the error that says what it must be.
            pub fn new(value: f64) -> Result<Self, ValueError> {
                let $v = value;
                if $ok {
                    Ok(Self(value))
                } else {
                    Err(ValueError {
                        value,
                        requirement: Self::REQUIREMENT,
                    })
                }
            }

            /// A value known to be in range (for the schema's defaults; tested).
            #[allow(dead_code)]
            pub(super) const fn known(value: f64) -> Self {
                Self(value)
            }

            /// The number.
            pub fn get(self) -> f64 {
                self.0
            }
        }

        impl TryFrom<f64> for $name {
            type Error = ValueError;
            fn try_from(value: f64) -> Result<Self, ValueError> {
                Self::new(value)
            }
        }

        impl From<$name> for f64 {
            fn from(v: $name) -> f64 {
                v.0
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Display::fmt(&cascade_core::fmt::Num(self.0), f)
            }
        }
    };
}

checked_f64!(
    /// Any finite number (an angle, a fraction, a rate, a modal coordinate).
    Finite,
    "must be finite",
    |v| v.is_finite()
);

checked_f64!(
    /// A finite number > 0: a gain, an exponent, a bandwidth, a scale factor.
    Positive,
    cascade_core::de::POSITIVE,
    |v| v.is_finite() && v > 0.0
);

checked_f64!(
    /// A finite number ≥ 0: a switching gain, a bound, a density.
    NonNegative,
    cascade_core::de::NON_NEGATIVE,
    |v| v.is_finite() && v >= 0.0
);

checked_f64!(
    /// A time span in seconds, finite and > 0 (a duration, a sample time, a period, a time
    /// constant).
    Seconds,
    cascade_core::de::TIME,
    |v| v.is_finite() && v > 0.0
);

checked_f64!(
    /// A surface deflection limit in degrees, in (0, 45] (beyond 45° the aerodynamic data do
    /// not apply).
    SurfaceLimitDeg,
    "must be in (0, 45] deg",
    |v| v > 0.0 && v <= 45.0
);

checked_f64!(
    /// An altitude in metres, in [0, 120 000] (the atmosphere model's range).
    AltitudeM,
    "must be in [0, 120000] m (the atmosphere model's range)",
    |v| (0.0..=120_000.0).contains(&v)
);

checked_f64!(
    /// A speed in m/s, finite and above 1 m/s (the angle rates of Eqs. (7), (8), (12)–(14)
    /// divide by v).
    SpeedMps,
    "must be finite and > 1 m/s (the angle rates divide by v)",
    |v| v.is_finite() && v > 1.0
);

checked_f64!(
    /// An angle in degrees whose cosine the equations divide by (β in Eqs. (12), (14) and (23),
    /// γ in Eq. (7), latitude in Eq. (4)): strictly inside ±(90° − 1°), the model's
    /// singularity margin.
    NonSingularDeg,
    "must be finite and strictly inside ±89° (the equations divide by its cosine)",
    |v| v.to_radians().abs() < core::f64::consts::FRAC_PI_2 - rlv_dynamics::state::SINGULARITY_MARGIN
);

checked_f64!(
    /// An angle of attack in degrees, strictly inside ±90° (beyond it the vehicle tumbles and no
    /// aerodynamic data apply).
    AttackDeg,
    "must be finite and strictly inside ±90° (beyond it the vehicle tumbles)",
    |v| v.to_radians().abs() < core::f64::consts::FRAC_PI_2
);

impl Finite {
    /// Zero.
    pub const ZERO: Finite = Finite(0.0);
}

impl Default for Finite {
    fn default() -> Self {
        Self::ZERO
    }
}

impl NonNegative {
    /// Zero.
    pub const ZERO: NonNegative = NonNegative(0.0);
}

impl Default for NonNegative {
    fn default() -> Self {
        Self::ZERO
    }
}

impl Positive {
    /// One (a scale factor that changes nothing).
    pub const ONE: Positive = Positive(1.0);
}

/// A count of at least 1 (sub-steps, samples between log rows or effectiveness refreshes).
///
/// Read from any number, so that a negative, fractional or huge one is refused with the
/// count's own range rather than the parser's "integer out of bounds".
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(into = "u32")]
pub struct Count(u32);

impl Count {
    /// What every count satisfies (completes "VALUE …").
    pub const REQUIREMENT: &'static str = "must be a whole number from 1 to 4294967295";

    /// One.
    pub const ONE: Count = Count(1);

    /// The count, or the error that says what it must be.
    pub fn new(n: u32) -> Result<Self, ValueError> {
        if n >= 1 {
            Ok(Self(n))
        } else {
            Err(ValueError {
                value: n.into(),
                requirement: Self::REQUIREMENT,
            })
        }
    }

    /// A count known to be ≥ 1 (for the schema's defaults; tested).
    pub(super) const fn known(n: u32) -> Self {
        Self(n)
    }

    /// The number.
    pub fn get(self) -> u32 {
        self.0
    }
}

impl TryFrom<u32> for Count {
    type Error = ValueError;
    fn try_from(n: u32) -> Result<Self, ValueError> {
        Self::new(n)
    }
}

impl From<Count> for u32 {
    fn from(c: Count) -> u32 {
        c.0
    }
}

impl<'de> Deserialize<'de> for Count {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(WholeVisitor {
            range: (1, u32::MAX),
            requirement: Count::REQUIREMENT,
        })
        .map(Count)
    }
}

/// A delay in whole samples, from 0 to [`cascade_devices::sensor::MAX_DELAY_SAMPLES`].
///
/// Read from any number, like [`Count`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default, Serialize)]
#[serde(into = "u32")]
pub struct DelaySamples(u32);

impl DelaySamples {
    /// What every delay satisfies (completes "VALUE …").
    pub const REQUIREMENT: &'static str = "must be a whole number of samples from 0 to 10000";

    /// The number of samples.
    pub fn get(self) -> u32 {
        self.0
    }
}

impl From<DelaySamples> for u32 {
    fn from(c: DelaySamples) -> u32 {
        c.0
    }
}

impl<'de> Deserialize<'de> for DelaySamples {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(WholeVisitor {
            range: (0, cascade_devices::sensor::MAX_DELAY_SAMPLES),
            requirement: DelaySamples::REQUIREMENT,
        })
        .map(DelaySamples)
    }
}

/// Reads a whole number in `range` from whatever number is written, refusing any other with
/// `requirement`.
struct WholeVisitor {
    range: (u32, u32),
    requirement: &'static str,
}

impl serde::de::Visitor<'_> for WholeVisitor {
    type Value = u32;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a whole number from {} to {}",
            self.range.0, self.range.1
        )
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<u32, E> {
        u32::try_from(v)
            .ok()
            .filter(|n| (self.range.0..=self.range.1).contains(n))
            .ok_or_else(|| E::custom(format_args!("{v} {}", self.requirement)))
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<u32, E> {
        match u64::try_from(v) {
            Ok(v) => self.visit_u64(v),
            Err(_) => Err(E::custom(format_args!("{v} {}", self.requirement))),
        }
    }

    fn visit_u128<E: serde::de::Error>(self, v: u128) -> Result<u32, E> {
        Err(E::custom(format_args!("{v} {}", self.requirement)))
    }

    fn visit_i128<E: serde::de::Error>(self, v: i128) -> Result<u32, E> {
        Err(E::custom(format_args!("{v} {}", self.requirement)))
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<u32, E> {
        // A whole number beyond 64 bits reaches here as a float: it needs no advice on how
        // to write it, only the range.
        let how = if v.fract() == 0.0 {
            ""
        } else {
            " (written without a decimal point or exponent)"
        };
        Err(E::custom(format_args!(
            "{} {}{how}",
            cascade_core::fmt::Num(v),
            self.requirement
        )))
    }
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

/// A loop of the observer or the controller, or a stage of the command filter: where a value
/// shared by two of them belongs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Loop {
    /// The attitude loop of the observer, Eq. (30).
    AttitudeObserver,
    /// The rate loop of the observer, Eq. (31).
    RateObserver,
    /// Stage 1 of the command filter, Eq. (51).
    FilterStage1,
    /// Stage 2 of the command filter, Eq. (51).
    FilterStage2,
    /// The outer (attitude) loop of the controller, Eqs. (37)–(39).
    OuterController,
    /// The inner (rate) loop of the controller, Eqs. (60)–(62).
    InnerController,
}

impl fmt::Display for Loop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Loop::AttitudeObserver => "attitude observer (Eq. (30))",
            Loop::RateObserver => "rate observer (Eq. (31))",
            Loop::FilterStage1 => "filter stage 1 (Eq. (51))",
            Loop::FilterStage2 => "filter stage 2 (Eq. (51))",
            Loop::OuterController => "outer controller loop (Eqs. (37)–(39))",
            Loop::InnerController => "inner controller loop (Eqs. (60)–(62))",
        })
    }
}

/// The checks between the values of one loop or stage that no single value can make
/// (e.g. p > q), run once the loop is read. They are the block crates' own ([`sm_observers`],
/// [`st_control`]), with their typed errors; a loop without such a check has none to fail.
pub(super) trait LoopCheck {
    /// Why the combination is refused (what is wrong and what to do).
    type Problem: fmt::Display;

    /// Checks the combination.
    fn check(&self) -> Result<(), Self::Problem>;
}

/// Loops whose values are each checked as they are read and need no check between them.
macro_rules! no_loop_check {
    ($($t:ty),* $(,)?) => {$(
        impl LoopCheck for $t {
            type Problem = core::convert::Infallible;
            fn check(&self) -> Result<(), Self::Problem> {
                Ok(())
            }
        }
    )*};
}

no_loop_check!(
    Positive,
    sm_filters::StageGains,
    st_control::ReachingGains,
    st_control::SmcLoopGains,
    st_control::NdiLoopDesign,
);

impl LoopCheck for sm_observers::FtsmdoLoopConfig {
    type Problem = sm_observers::ObserverError;

    /// The structural part of condition (29) (p > q), as `sm-observers` states it.
    fn check(&self) -> Result<(), Self::Problem> {
        self.validate()
    }
}

impl LoopCheck for st_control::SurfaceGains {
    type Problem = st_control::ControlError;

    /// m > n, as `st-control` states it.
    fn check(&self) -> Result<(), Self::Problem> {
        self.validate_exponents()
    }
}

impl LoopCheck for st_control::SmcLoopDesign {
    type Problem = st_control::ControlError;

    /// The layer margin at most 1, as `st-control` states it.
    fn check(&self) -> Result<(), Self::Problem> {
        self.validate()
    }
}

/// Reads a `T` that belongs to `part`: any error (a value out of range, an unknown field, a
/// failed [`LoopCheck`]) says which loop or stage it is in.
pub(super) fn in_loop<'de, D, T>(part: Loop, d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + LoopCheck,
{
    let value = T::deserialize(d).map_err(|e| D::Error::custom(format!("in the {part}: {e}")))?;
    value
        .check()
        .map_err(|e| D::Error::custom(format!("in the {part}: {e}")))?;
    Ok(value)
}

/// The `deserialize_with` functions of the fields that hold a loop or a stage.
pub(super) mod loops {
    use super::{in_loop, Loop, LoopCheck};
    use serde::{Deserialize, Deserializer};

    macro_rules! loop_fields {
        ($($name:ident => $part:expr),* $(,)?) => {$(
            pub(crate) fn $name<'de, D, T>(d: D) -> Result<T, D::Error>
            where
                D: Deserializer<'de>,
                T: Deserialize<'de> + LoopCheck,
            {
                in_loop($part, d)
            }
        )*};
    }

    loop_fields!(
        attitude_observer => Loop::AttitudeObserver,
        rate_observer => Loop::RateObserver,
        filter_stage1 => Loop::FilterStage1,
        filter_stage2 => Loop::FilterStage2,
        outer_controller => Loop::OuterController,
        inner_controller => Loop::InnerController,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each type's bounds, at and beside the edges (NaN and infinities always refused).
    #[test]
    fn each_type_accepts_its_range_and_refuses_the_rest() {
        type Check = fn(f64) -> bool;
        let cases: [(&str, Check, &[f64], &[f64]); 9] = [
            (
                "Finite",
                |v| Finite::new(v).is_ok(),
                &[0.0, -1e300, 1e300],
                &[],
            ),
            (
                "Positive",
                |v| Positive::new(v).is_ok(),
                &[1e-300, 3.0],
                &[0.0, -1.0],
            ),
            (
                "NonNegative",
                |v| NonNegative::new(v).is_ok(),
                &[0.0, 2.0],
                &[-1e-300],
            ),
            (
                "Seconds",
                |v| Seconds::new(v).is_ok(),
                &[1e-6, 40.0],
                &[0.0, -0.001],
            ),
            (
                "SurfaceLimitDeg",
                |v| SurfaceLimitDeg::new(v).is_ok(),
                &[1e-9, 20.0, 45.0],
                &[0.0, 45.000001],
            ),
            (
                "AltitudeM",
                |v| AltitudeM::new(v).is_ok(),
                &[0.0, 120_000.0],
                &[-1e-9, 120_000.001],
            ),
            (
                "SpeedMps",
                |v| SpeedMps::new(v).is_ok(),
                &[1.000001, 2400.0],
                &[1.0, 0.0],
            ),
            (
                "NonSingularDeg",
                |v| NonSingularDeg::new(v).is_ok(),
                &[88.999, -88.999, 28.65],
                &[89.0, -89.0, 90.0],
            ),
            (
                "AttackDeg",
                |v| AttackDeg::new(v).is_ok(),
                &[89.999, -89.999],
                &[90.0, -90.0],
            ),
        ];
        for (name, ok, good, bad) in cases {
            for v in good {
                assert!(ok(*v), "{name} refuses {v}");
            }
            for v in bad
                .iter()
                .chain(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY])
            {
                assert!(!ok(*v), "{name} accepts {v}");
            }
        }
        assert_eq!(
            Count::new(0).unwrap_err().to_string(),
            "0 must be a whole number from 1 to 4294967295"
        );
        assert_eq!(Count::new(1), Ok(Count::ONE));
        let e = Positive::new(-2.5).unwrap_err();
        assert_eq!(e.to_string(), "-2.5 must be finite and > 0");
    }
}
