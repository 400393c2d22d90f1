//! How the report writes numbers, lists and verdicts.

use rlv_sim::summary::Metric;

use crate::claims::Verdict;
use crate::runs::Run;

/// `v` with at most `decimals` decimals, trailing zeros removed ("10", "0.25", "28.65").
pub fn plain(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Seconds as milliseconds, plain.
pub fn ms(seconds: f64) -> String {
    plain(seconds * 1e3, 3)
}

/// Seconds, plain, with the unit ("2 s").
pub(super) fn secs(v: f64) -> String {
    format!("{} s", plain(v, 3))
}

/// Scientific notation with three decimals ("1.234e5").
pub(super) fn sci(v: impl std::fmt::LowerExp) -> String {
    format!("{v:.3e}")
}

/// A number with a typographic minus.
pub(super) fn signed(v: f64, decimals: usize) -> String {
    plain(v, decimals).replace('-', "−")
}

/// "a", "a and b", "a, b and c".
pub(super) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// A value shared by the runs: the most common one alone, the others with the runs they
/// belong to ("every 10 ms; every 1 ms for `paper-literal`").
pub(super) fn by_value<'a>(
    runs: impl IntoIterator<Item = &'a Run>,
    f: impl Fn(&Run) -> String,
) -> String {
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for r in runs {
        let v = f(r);
        match groups.iter_mut().find(|(g, _)| *g == v) {
            Some((_, names)) => names.push(format!("`{}`", r.scenario.name)),
            None => groups.push((v, vec![format!("`{}`", r.scenario.name)])),
        }
    }
    groups.sort_by_key(|g| std::cmp::Reverse(g.1.len()));
    let mut parts = Vec::new();
    for (i, (v, names)) in groups.iter().enumerate() {
        parts.push(if i == 0 {
            v.clone()
        } else {
            format!("{v} for {}", names.join(", "))
        });
    }
    parts.join("; ")
}

/// A verdict in bold words.
pub(super) fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "**holds**",
        Verdict::Partly => "**partly**",
        Verdict::DoesNotHold => "**does not hold**",
    }
}

/// `100 a / b`, or the reason one of them is missing.
pub(super) fn percent_of(a: &Metric, b: &Metric) -> Metric {
    match b.value() {
        Some(b) => a.map(|a| 100.0 * a / b),
        None => b.clone(),
    }
}

/// The largest of `values` (−∞ for none).
pub(super) fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(f64::NEG_INFINITY, f64::max)
}

/// Items joined by " / ".
pub(super) fn joined<T>(items: &[T], f: impl Fn(&T) -> String) -> String {
    items.iter().map(f).collect::<Vec<_>>().join(" / ")
}

/// Whether a run completed, for a table cell: "yes", or when it stopped.
pub(super) fn completion(m: &rlv_sim::summary::Summary) -> String {
    if m.completed {
        "yes".to_owned()
    } else {
        format!("stopped at {:.3} s", m.simulated_time_s)
    }
}

/// A fraction in percent with `decimals` decimals, or "—".
pub(super) fn pct(m: &Metric, decimals: usize) -> String {
    match m.value() {
        Some(v) => format!("{:.decimals$}", 100.0 * v),
        None => "—".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_numbers() {
        for (v, d, s) in [
            (10.000000000000002, 3, "10"),
            (28.650000000000002, 2, "28.65"),
            (0.25, 3, "0.25"),
            (-0.0001, 2, "0"),
            (2400.0, 1, "2400"),
        ] {
            assert_eq!(plain(v, d), s);
        }
        assert_eq!(ms(0.001), "1");
    }

    #[test]
    fn lists_in_words() {
        let s = |v: &[&str]| v.iter().map(|x| (*x).to_owned()).collect::<Vec<_>>();
        assert_eq!(and_list(&s(&[])), "");
        assert_eq!(and_list(&s(&["a"])), "a");
        assert_eq!(and_list(&s(&["a", "b"])), "a and b");
        assert_eq!(and_list(&s(&["a", "b", "c"])), "a, b and c");
    }
}
