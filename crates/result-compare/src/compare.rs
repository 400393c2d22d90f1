//! Two runs' results compared item by item, each by the rule of its quantity.

use std::collections::BTreeSet;
use std::fmt;

use crate::results::{Item, Results};
use crate::rules::{rule, series_rule, text_rule, Quantity, Rule, Sensitivity};
use crate::text::texts_agree;

/// One quantity that differs beyond its rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// Where: `summary.channels[0].rms_error_deg`, `trajectory.alpha_rad[12]`, a report line.
    pub path: String,
    /// The reference's value, as text.
    pub committed: String,
    /// This run's value, as text.
    pub now: String,
    /// The rule it broke.
    pub rule: String,
}

impl fmt::Display for Difference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: committed {}, now {} ({})",
            self.path, self.committed, self.now, self.rule
        )
    }
}

/// Every quantity of `now` that differs from `committed` beyond its rule, and every quantity
/// in one and not the other. The rule of a pair of numbers or series is that of the quantity
/// `now` gives it, in the class of `now` (results of different classes differ in their class
/// alone).
pub fn compare(committed: &Results, now: &Results) -> Vec<Difference> {
    let s = now.sensitivity;
    if committed.sensitivity != s {
        let (a, b) = (committed.sensitivity.name(), s.name());
        return vec![differ("sensitivity", a.into(), b.into(), "the same class")];
    }
    let pair = Pair {
        s,
        printed: committed.printed,
    };
    let paths: BTreeSet<&String> = committed.items.keys().chain(now.items.keys()).collect();
    paths
        .into_iter()
        .filter_map(
            |path| match (committed.items.get(path), now.items.get(path)) {
                (Some(a), Some(b)) => pair.item(path, a, b),
                (a, b) => Some(differ(path, absent_or(a), absent_or(b), "present in both")),
            },
        )
        .collect()
}

/// A difference at `path`.
fn differ(path: &str, committed: String, now: String, rule: impl ToString) -> Difference {
    Difference {
        path: path.to_owned(),
        committed,
        now,
        rule: rule.to_string(),
    }
}

/// How the items of two results are compared: in their class, with the committed numbers
/// known to their printed digits when they were read back from text.
#[derive(Debug, Clone, Copy)]
struct Pair {
    /// The class of both results.
    s: Sensitivity,
    /// The committed results were read back from text.
    printed: bool,
}

impl Pair {
    /// How well a committed `x` compared by `r` is known: half its last printed digit.
    fn slack(self, r: Rule, x: f64) -> f64 {
        if self.printed {
            r.resolution(x)
        } else {
            0.0
        }
    }

    /// The difference of the committed item `a` and the item `b` now at `path`, if any.
    fn item(self, path: &str, a: &Item, b: &Item) -> Option<Difference> {
        match (a, b) {
            (Item::Number(x, _), Item::Number(y, q)) => self.numbers(path, *x, *y, *q),
            (Item::Series(x, _), Item::Series(y, q)) => self.series(path, x, y, *q),
            (Item::Text(x), Item::Text(y)) => self.texts(path, x, y),
            (x, y) if x == y => None,
            (x, y) => Some(differ(path, show(x), show(y), "equal")),
        }
    }

    /// The difference of two numbers of quantity `q`, if any.
    fn numbers(self, path: &str, x: f64, y: f64, q: Quantity) -> Option<Difference> {
        let r = rule(self.s, q);
        let agree = r.accepts(x, self.slack(r, x), y);
        (!agree).then(|| differ(path, r.format(x), r.format(y), r))
    }

    /// The first value at which two series of quantity `q` differ, or their lengths.
    fn series(self, path: &str, x: &[f64], y: &[f64], q: Quantity) -> Option<Difference> {
        if x.len() != y.len() {
            let (a, b) = (format!("{} values", x.len()), format!("{} values", y.len()));
            return Some(differ(path, a, b, "the same number of logged rows"));
        }
        let r = series_rule(self.s, q, x, y);
        let i = (0..x.len()).find(|&i| !r.accepts(x[i], self.slack(r, x[i]), y[i]))?;
        let (a, b) = (r.format(x[i]), r.format(y[i]));
        Some(differ(&format!("{path}[{i}]"), a, b, r))
    }

    /// The difference of two texts, if their words or numbers differ.
    fn texts(self, path: &str, x: &str, y: &str) -> Option<Difference> {
        let r = text_rule(self.s);
        let agree = texts_agree(x, y, r, self.printed);
        let rule = format!("the same text, numbers {r}");
        (!agree).then(|| differ(path, format!("{x:?}"), format!("{y:?}"), rule))
    }
}

/// A short text of an item, or `absent`, for a difference.
fn absent_or(item: Option<&Item>) -> String {
    item.map_or("absent".into(), show)
}

/// A short text of an item, for a difference.
fn show(item: &Item) -> String {
    match item {
        Item::Number(x, _) => format!("{x:e}"),
        Item::Series(v, _) => format!("{} values", v.len()),
        Item::Text(t) => format!("{t:?}"),
        Item::Flag(b) => b.to_string(),
        Item::Null => "null".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::Behaviour;

    const PLAIN: Quantity = Quantity::new(Behaviour::Plain, 1e-9);

    /// Results of class `s` with `items`.
    fn results(s: Sensitivity, items: Vec<(&str, Item)>) -> Results {
        let mut r = Results::new(s);
        for (path, item) in items {
            r.insert(path, item);
        }
        r
    }

    #[test]
    fn texts_compare_their_words_exactly_and_their_numbers_by_rule() {
        let stop = |what: &str, a: &str, s| {
            let message = format!("run stopped at t = 0.25 s: {what} = {a} is outside");
            results(
                s,
                vec![
                    ("summary.stop.message", Item::Text(message)),
                    ("summary.stop.kind", Item::Text("domain".into())),
                ],
            )
        };
        let v = |a: &str, s| stop("alpha", a, s);
        let s = Sensitivity::Smooth;
        assert!(compare(&v("4.174909515814124", s), &v("4.1749095158", s)).is_empty());
        assert_eq!(compare(&v("4.174909515814124", s), &v("4.2", s)).len(), 1);
        let d = Sensitivity::Diverging;
        assert!(compare(&v("4.174909515814124", d), &v("1.6", d)).is_empty());
        let other = stop("beta", "4.17", s);
        assert_eq!(compare(&v("4.17", s), &other).len(), 1);
        let parsed = Results::parse(&v("4.174909515814124", s).to_text(), |_| None).unwrap();
        assert!(compare(&parsed, &v("4.1749095158", s)).is_empty());
    }

    #[test]
    fn missing_new_and_mistyped_quantities_are_differences() {
        let s = Sensitivity::Smooth;
        let committed = results(
            s,
            vec![
                ("summary.a", Item::Number(1.0, PLAIN)),
                ("summary.b", Item::Flag(true)),
            ],
        );
        let now = results(
            s,
            vec![
                ("summary.b", Item::Number(1.0, PLAIN)),
                ("summary.c", Item::Null),
            ],
        );
        let d = compare(&committed, &now);
        let paths: Vec<&str> = d.iter().map(|d| d.path.as_str()).collect();
        assert_eq!(paths, ["summary.a", "summary.b", "summary.c"]);
        let a = || vec![("summary.a", Item::Number(1.0, PLAIN))];
        let chaotic = results(Sensitivity::Chaotic, a());
        assert_eq!(compare(&results(s, a()), &chaotic)[0].path, "sensitivity");
    }

    #[test]
    fn chaotic_trajectories_compare_their_rms_and_peak() {
        let a = [1.0, -1.0, 1.0, -1.0];
        let b = [-1.2, 0.9, 1.1, -0.8];
        let view = |c: &[f64]| {
            let mut r = Results::new(Sensitivity::Chaotic);
            r.signals("trajectory", &[("r_radps", c, PLAIN)]);
            r
        };
        assert!(compare(&view(&a), &view(&b)).is_empty());
        assert_eq!(compare(&view(&a), &view(&[40.0, 0.0, 0.0, 0.0])).len(), 2);
    }

    #[test]
    fn the_rule_of_a_number_is_that_of_its_quantity_now() {
        let s = Sensitivity::Smooth;
        let settle = Quantity::new(Behaviour::Crossing, 1e-3);
        let at = |x, q| results(s, vec![("summary.settle_time_s", Item::Number(x, q))]);
        assert!(compare(&at(0.562, PLAIN), &at(0.565, settle)).is_empty());
        assert_eq!(compare(&at(0.562, settle), &at(0.565, PLAIN)).len(), 1);
    }
}
