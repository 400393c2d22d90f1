//! One number of the summary: a finite value, or why there is none.

use std::fmt;

use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One number of the summary: a finite value, or why there is none.
///
/// In `summary.json` a value is a plain number; an unavailable metric is
/// `{"unavailable": "reason"}` and a non-finite one `{"non_finite": "NaN" | "inf" | "-inf"}`.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// A finite value.
    Value(f64),
    /// No value: its window holds no sample (the reason says which window and why).
    Unavailable(String),
    /// The computation gave a non-finite number (an overflow or a NaN in the run's signals).
    NonFinite(f64),
}

impl Metric {
    /// `v` as a metric: [`Metric::Value`] when finite, [`Metric::NonFinite`] otherwise.
    pub fn of(v: f64) -> Self {
        if v.is_finite() {
            Metric::Value(v)
        } else {
            Metric::NonFinite(v)
        }
    }

    /// [`Metric::of`] the value when its window holds a sample, else unavailable with `reason`.
    pub(crate) fn when(
        available: bool,
        value: impl FnOnce() -> f64,
        reason: impl FnOnce() -> String,
    ) -> Self {
        if available {
            Metric::of(value())
        } else {
            Metric::Unavailable(reason())
        }
    }

    /// The value, if finite and available.
    pub fn value(&self) -> Option<f64> {
        match self {
            Metric::Value(v) if v.is_finite() => Some(*v),
            _ => None,
        }
    }

    /// `f` of the value ([`Metric::of`]), or the same reason.
    pub fn map(&self, f: impl FnOnce(f64) -> f64) -> Metric {
        match self.value() {
            Some(v) => Metric::of(f(v)),
            None => self.clone(),
        }
    }

    /// Why there is no value, if there is none.
    pub fn reason(&self) -> Option<String> {
        match self {
            Metric::Value(v) if v.is_finite() => None,
            Metric::Unavailable(r) => Some(r.clone()),
            Metric::Value(v) | Metric::NonFinite(v) => Some(format!("non-finite value {v}")),
        }
    }

    /// Whether the metric is a non-finite number (flagged in [`Summary::non_finite`](crate::Summary::non_finite)).
    pub fn is_non_finite(&self) -> bool {
        matches!(self, Metric::Value(v) | Metric::NonFinite(v) if !v.is_finite())
    }
}

/// Unavailable: the field is absent from a `summary.json` written before it was recorded.
impl Default for Metric {
    fn default() -> Self {
        Metric::Unavailable("absent from a summary written before this metric was recorded".into())
    }
}

/// "—" within the formatter's width. The precision, which is the value's, is not applied: a
/// string's precision truncates, and `{:.0}` would print nothing.
fn pad_dash(f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match f.width() {
        Some(w) => write!(f, "{:>w$}", "—"),
        None => f.write_str("—"),
    }
}

/// The value with the formatter's precision; "—" when unavailable.
impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::Value(v) | Metric::NonFinite(v) => fmt::Display::fmt(v, f),
            Metric::Unavailable(_) => pad_dash(f),
        }
    }
}

/// The value in scientific notation with the formatter's precision; "—" when unavailable.
impl fmt::LowerExp for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::Value(v) | Metric::NonFinite(v) => fmt::LowerExp::fmt(v, f),
            Metric::Unavailable(_) => pad_dash(f),
        }
    }
}

/// Ordered when both are values (so `a < b` is false when either is missing).
impl PartialOrd for Metric {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.value()?.partial_cmp(&other.value()?)
    }
}

impl Serialize for Metric {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Metric::Value(v) if v.is_finite() => s.serialize_f64(*v),
            Metric::Unavailable(reason) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("unavailable", reason)?;
                m.end()
            }
            Metric::Value(v) | Metric::NonFinite(v) => {
                let mut m = s.serialize_map(Some(1))?;
                m.serialize_entry("non_finite", &v.to_string())?;
                m.end()
            }
        }
    }
}

/// The three shapes of a metric in `summary.json`.
#[derive(Deserialize)]
#[serde(untagged)]
enum MetricRepr {
    Number(f64),
    Unavailable { unavailable: String },
    NonFinite { non_finite: String },
}

impl<'de> Deserialize<'de> for Metric {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(match MetricRepr::deserialize(d)? {
            MetricRepr::Number(v) => Metric::of(v),
            MetricRepr::Unavailable { unavailable } => Metric::Unavailable(unavailable),
            MetricRepr::NonFinite { non_finite } => {
                Metric::NonFinite(non_finite.parse().unwrap_or(f64::NAN))
            }
        })
    }
}
