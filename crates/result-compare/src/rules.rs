//! The classes of sensitivity, what a quantity is, and the rule that compares it.

use std::fmt;

use serde::{Deserialize, Serialize};

/// How sensitive a scenario's results are to the last bit of its inputs, stated in the
/// scenario (`sensitivity:`), which decides how they are compared with a reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Sensitivity {
    /// The results move by about as much as the inputs: compared number by number.
    #[default]
    Smooth,
    /// The run completes, but it chatters so that a last-bit change of an input moves its
    /// metrics by percents or more: compared as orders of magnitude.
    Chaotic,
    /// The run leaves the model's domain and stops, at a time a last-bit change of an input
    /// moves: compared by how it stops, when (within a window) and orders of magnitude.
    Diverging,
}

impl Sensitivity {
    /// The name as a scenario writes it.
    pub fn name(self) -> &'static str {
        match self {
            Sensitivity::Smooth => "Smooth",
            Sensitivity::Chaotic => "Chaotic",
            Sensitivity::Diverging => "Diverging",
        }
    }

    /// The class a scenario (or a snapshot's first line) names, if it names one.
    pub(crate) fn from_name(name: &str) -> Option<Self> {
        [Self::Smooth, Self::Chaotic, Self::Diverging]
            .into_iter()
            .find(|s| s.name() == name)
    }
}

/// How a quantity behaves under a last-bit change of the inputs, which sets its rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Behaviour {
    /// The run's extent: a sample count, the simulated time, the stop's time and sample, the
    /// number of logged rows. A chaotic run keeps it number by number (within [`SMOOTH_RTOL`]); a
    /// diverging run keeps it within a factor of [`STOP_FACTOR`].
    Extent,
    /// A time accumulated sample by sample while a condition holds (the time spent
    /// saturated): a smooth run keeps it within [`SAMPLE_SLACK_S`], a diverging run within a
    /// factor of [`STOP_FACTOR`].
    Accumulated,
    /// The time of a crossing (a settling time), which moves by a few samples where a signal
    /// grazes a band: a smooth run keeps it within [`SAMPLE_SLACK_S`].
    Crossing,
    /// A frequency counted from crossings (a residual limit cycle's frequency): a smooth run
    /// keeps it within [`FREQUENCY_SLACK_HZ`].
    Frequency,
    /// A fraction of the run's samples (the saturated fraction): a smooth run keeps it within
    /// [`FRACTION_SLACK`].
    Fraction,
    /// Any other number: a smooth run keeps it within [`SMOOTH_RTOL`] relative.
    Plain,
}

/// What a compared number is: its behaviour, and the magnitude below which it counts as 0 in
/// an order-of-magnitude comparison (from its unit, chosen by the caller: 1 N·m for a moment,
/// 1 ms for a time, one sample for a count, …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// How the quantity behaves under a last-bit change of the inputs.
    pub behaviour: Behaviour,
    /// The magnitude below which it counts as 0 in a [`Rule::Factor`] comparison, in the
    /// quantity's own unit.
    pub floor: f64,
}

impl Quantity {
    /// A quantity of behaviour `behaviour` that counts as 0 below `floor` (in its own unit).
    pub const fn new(behaviour: Behaviour, floor: f64) -> Self {
        Self { behaviour, floor }
    }
}

/// Relative tolerance of a smooth run's numbers.
pub const SMOOTH_RTOL: f64 = 1e-6;

/// Absolute floor of a smooth run's numbers (below it a number is taken as 0).
pub const SMOOTH_ATOL: f64 = 1e-12;

/// Slack of quantities that count samples and are given in seconds (settle times, the time
/// spent saturated), s: a crossing may move by a few samples where a signal grazes a band.
pub const SAMPLE_SLACK_S: f64 = 0.005;

/// Slack of the residual limit-cycle frequency, Hz (a few zero crossings in its window).
pub const FREQUENCY_SLACK_HZ: f64 = 0.5;

/// Slack of fractions of the run (the saturated fraction).
pub const FRACTION_SLACK: f64 = 1e-3;

/// The factor within which a chaotic or diverging run's numbers agree (the order of magnitude).
pub const ORDER_FACTOR: f64 = 10.0;

/// The factor within which a diverging run's stop time and sample count agree.
pub const STOP_FACTOR: f64 = 2.0;

/// How one quantity is compared.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Rule {
    /// `|a − b| ≤ max(atol, rtol·max(|a|, |b|))` (`approx::relative_eq`).
    Close {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance: the floor near zero.
        atol: f64,
    },
    /// The magnitudes, each raised to at least `floor`, agree within `factor`, and the signs
    /// agree where both are above the floor.
    Factor {
        /// The largest accepted ratio (> 1).
        factor: f64,
        /// Magnitudes below it count as equal.
        floor: f64,
    },
}

impl Rule {
    /// The floor below which a value prints as `0`.
    fn floor(self) -> f64 {
        match self {
            Rule::Close { atol, .. } => atol,
            Rule::Factor { floor, .. } => floor,
        }
    }

    /// Significant digits printed for `x`: as many as the tolerance resolves, at least one.
    fn digits(self, x: f64) -> usize {
        let by_tolerance = match self {
            Rule::Close { rtol, .. } => (-rtol.log10()).ceil() as usize + 1,
            Rule::Factor { .. } => 2,
        };
        let floor = self.floor();
        let by_floor = if floor > 0.0 {
            ((x.abs() / floor).log10().floor() as i64 + 1).clamp(1, 17) as usize
        } else {
            17
        };
        by_tolerance.min(by_floor).max(1)
    }

    /// Half a unit of the last digit [`Rule::digits`] prints of `x` (0 for an exact 0 printed
    /// from a value below the floor: the floor covers it).
    pub(crate) fn resolution(self, x: f64) -> f64 {
        if x == 0.0 {
            return 0.0;
        }
        let d = self.digits(x) as i32;
        0.5 * 10f64.powi(x.abs().log10().floor() as i32 - d + 1)
    }

    /// `x` as text, with no more digits than the rule resolves.
    pub fn format(self, x: f64) -> String {
        if !x.is_finite() {
            return format!("{x}");
        }
        if x == 0.0 || x.abs() < self.floor() {
            return "0".to_owned();
        }
        let d = self.digits(x);
        let rounded: f64 = format!("{:.*e}", d - 1, x).parse().unwrap_or(x);
        if (1e-3..1e6).contains(&rounded.abs()) {
            format!("{rounded}")
        } else {
            format!("{rounded:e}")
        }
    }

    /// True if `new` agrees with `old`, where `old` is known to within `slack`.
    pub fn accepts(self, old: f64, slack: f64, new: f64) -> bool {
        match self {
            Rule::Close { rtol, atol } => {
                approx::relative_eq!(old, new, epsilon = atol + slack, max_relative = rtol)
            }
            Rule::Factor { factor, floor } => {
                let (a, b) = (old.abs().max(floor), new.abs().max(floor));
                let signs =
                    old.abs() <= floor || new.abs() <= floor || old.signum() == new.signum();
                let (lo, hi) = ((a - slack).max(floor), a + slack);
                signs && b <= hi * factor && b * factor >= lo
            }
        }
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Rule::Close { rtol, atol } => write!(f, "within {rtol:e} relative, {atol:e} absolute"),
            Rule::Factor { factor, floor } => {
                write!(f, "within a factor {factor} (floor {floor:e})")
            }
        }
    }
}

/// The rule of a quantity `q` in a run of class `s`: for a smooth run [`SMOOTH_RTOL`]
/// relative, with the slack of its behaviour as the absolute floor; for a chaotic run the
/// extent number by number and everything else within a factor of [`ORDER_FACTOR`]; for a
/// diverging run the extent and accumulated times within a factor of [`STOP_FACTOR`] and
/// everything else within a factor of [`ORDER_FACTOR`] (the table of the crate's
/// documentation). A factor's floor is the quantity's.
pub fn rule(s: Sensitivity, q: Quantity) -> Rule {
    use Behaviour::{Accumulated, Extent};
    let factor = |factor| Rule::Factor {
        factor,
        floor: q.floor,
    };
    match (s, q.behaviour) {
        (Sensitivity::Smooth, b) => Rule::Close {
            rtol: SMOOTH_RTOL,
            atol: smooth_slack(b),
        },
        (Sensitivity::Chaotic, Extent) => Rule::Close {
            rtol: SMOOTH_RTOL,
            atol: SMOOTH_ATOL,
        },
        (Sensitivity::Diverging, Extent | Accumulated) => factor(STOP_FACTOR),
        (Sensitivity::Chaotic | Sensitivity::Diverging, _) => factor(ORDER_FACTOR),
    }
}

/// The absolute tolerance of a smooth run's quantity of behaviour `b`.
fn smooth_slack(b: Behaviour) -> f64 {
    match b {
        Behaviour::Crossing | Behaviour::Accumulated => SAMPLE_SLACK_S,
        Behaviour::Frequency => FREQUENCY_SLACK_HZ,
        Behaviour::Fraction => FRACTION_SLACK,
        Behaviour::Extent | Behaviour::Plain => SMOOTH_ATOL,
    }
}

/// The rule of the numbers inside a text of a run of class `s`.
pub(crate) fn text_rule(s: Sensitivity) -> Rule {
    match s {
        Sensitivity::Smooth => Rule::Close {
            rtol: SMOOTH_RTOL,
            atol: SMOOTH_ATOL,
        },
        Sensitivity::Chaotic | Sensitivity::Diverging => Rule::Factor {
            factor: ORDER_FACTOR,
            floor: 1e-9,
        },
    }
}

/// The rule of a series of quantity `q` (a smooth run's logged column): [`rule`], with the
/// absolute floor raised to its relative tolerance times the series' largest magnitude (in
/// either run, `a` or `b`).
pub(crate) fn series_rule(s: Sensitivity, q: Quantity, a: &[f64], b: &[f64]) -> Rule {
    let peak = a.iter().chain(b).fold(0.0_f64, |m, v| m.max(v.abs()));
    match rule(s, q) {
        Rule::Close { rtol, atol } => Rule::Close {
            rtol,
            atol: atol.max(rtol * peak),
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_follow_the_class_and_the_quantity() {
        use Behaviour::*;
        use Sensitivity::*;
        let close = |atol| Rule::Close {
            rtol: SMOOTH_RTOL,
            atol,
        };
        let factor = |factor, floor| Rule::Factor { factor, floor };
        let q = Quantity::new;
        let cases = [
            (Smooth, q(Plain, 1e-9), close(SMOOTH_ATOL)),
            (Smooth, q(Crossing, 1e-3), close(SAMPLE_SLACK_S)),
            (Smooth, q(Accumulated, 1e-3), close(SAMPLE_SLACK_S)),
            (Smooth, q(Fraction, 1e-3), close(FRACTION_SLACK)),
            (Smooth, q(Frequency, 0.1), close(FREQUENCY_SLACK_HZ)),
            (Smooth, q(Extent, 1.0), close(SMOOTH_ATOL)),
            (Chaotic, q(Extent, 1.0), close(SMOOTH_ATOL)),
            (Chaotic, q(Plain, 1.0), factor(ORDER_FACTOR, 1.0)),
            (Chaotic, q(Plain, 1e-9), factor(ORDER_FACTOR, 1e-9)),
            (Chaotic, q(Accumulated, 1e-3), factor(ORDER_FACTOR, 1e-3)),
            (Chaotic, q(Crossing, 1e-3), factor(ORDER_FACTOR, 1e-3)),
            (Chaotic, q(Frequency, 0.1), factor(ORDER_FACTOR, 0.1)),
            (Diverging, q(Extent, 1e-3), factor(STOP_FACTOR, 1e-3)),
            (Diverging, q(Extent, 1.0), factor(STOP_FACTOR, 1.0)),
            (Diverging, q(Accumulated, 1e-3), factor(STOP_FACTOR, 1e-3)),
            (Diverging, q(Plain, 1.0), factor(ORDER_FACTOR, 1.0)),
            (Diverging, q(Plain, 1e-9), factor(ORDER_FACTOR, 1e-9)),
            (Diverging, q(Fraction, 1e-3), factor(ORDER_FACTOR, 1e-3)),
            (Diverging, q(Crossing, 1e-3), factor(ORDER_FACTOR, 1e-3)),
        ];
        for (s, q, want) in cases {
            assert_eq!(rule(s, q), want, "{s:?} {q:?}");
        }
    }

    #[test]
    fn numbers_print_no_more_digits_than_their_rule() {
        let close = Rule::Close {
            rtol: 1e-6,
            atol: 1e-12,
        };
        let floor = Rule::Close {
            rtol: 1e-6,
            atol: 1e-4,
        };
        let order = Rule::Factor {
            factor: 10.0,
            floor: 1e-9,
        };
        let cases = [
            (close, 0.0038186768389163682, "0.003818677"),
            (close, 40000.0, "40000"),
            (close, 1.571209035807609, "1.571209"),
            (close, 6347178735.428293, "6.347179e9"),
            (close, -5.4e-20, "0"),
            (floor, 0.012345678, "0.0123"),
            (floor, 5e-5, "0"),
            (order, 8.539243520722728e9, "8.5e9"),
            (order, 0.25, "0.25"),
        ];
        for (r, x, want) in cases {
            assert_eq!(r.format(x), want, "{r} {x}");
        }
    }

    #[test]
    fn rules_accept_what_they_should() {
        let close = Rule::Close {
            rtol: 1e-6,
            atol: 1e-12,
        };
        let order = Rule::Factor {
            factor: 10.0,
            floor: 1e-9,
        };
        let cases = [
            (close, 1.0, 0.0, 1.0 + 5e-7, true),
            (close, 1.0, 0.0, 1.0 + 2e-6, false),
            (close, 0.0, 0.0, 5e-13, true),
            (close, 0.0, 0.0, 5e-12, false),
            (close, 1.5, 0.05, 1.54, true),
            (order, 3.0e9, 0.0, 2.0e10, true),
            (order, 3.0e9, 0.0, 4.0e10, false),
            (order, 3.0, 0.0, -3.0, false),
            (order, 1e-12, 0.0, -1e-11, true),
            (order, 0.0, 0.0, 5e-9, true),
            (order, 0.0, 0.0, 5e-8, false),
        ];
        for (r, old, slack, new, want) in cases {
            assert_eq!(
                r.accepts(old, slack, new),
                want,
                "{r}: {old} ± {slack} vs {new}"
            );
        }
    }
}
