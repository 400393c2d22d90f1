//! A run's results as the comparison sees them, and their snapshot text.

use std::collections::BTreeMap;

use crate::error::RegressionError;
use crate::rules::{rule, series_rule, text_rule, Behaviour, Quantity, Sensitivity};
use crate::text::reformat_numbers;

/// The quantity of a count of logged rows: the run's extent, counted in whole rows.
const ROWS: Quantity = Quantity::new(Behaviour::Extent, 1.0);

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Item {
    /// A number, and what it is (which sets its rule).
    Number(f64, Quantity),
    /// Numbers compared value by value (a smooth run's logged column), and what each is.
    Series(Vec<f64>, Quantity),
    /// Text (numbers in it are compared by the class's rule).
    Text(String),
    /// A flag.
    Flag(bool),
    /// `null`.
    Null,
}

/// A run's results as the comparison sees them: a class and quantities by path.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// The class the results were taken with.
    pub(crate) sensitivity: Sensitivity,
    /// Read back from text: every number is known to half a unit of its last printed digit.
    pub(crate) printed: bool,
    /// The quantities by path.
    pub(crate) items: BTreeMap<String, Item>,
}

impl Results {
    /// Empty results of a run of class `sensitivity`.
    pub fn new(sensitivity: Sensitivity) -> Self {
        Self {
            sensitivity,
            printed: false,
            items: BTreeMap::new(),
        }
    }

    /// Adds `item` at `path`, in place of an item already at that path.
    pub fn insert(&mut self, path: impl Into<String>, item: Item) {
        self.items.insert(path.into(), item);
    }

    /// Adds the logged signals `columns` (name, values, quantity of each value) under `prefix`
    /// (`trajectory`). For a smooth run each column is a [`Item::Series`] at
    /// `{prefix}.{name}`, compared value by value. For the other classes, whose signals differ
    /// sample by sample, the number of rows (that of the first column) is a number at
    /// `{prefix}.rows` ([`Behaviour::Extent`], floor 1), and each column's RMS and peak
    /// magnitude are numbers of the column's quantity at `{prefix}.{name}.rms` and
    /// `{prefix}.{name}.peak`.
    pub fn signals(&mut self, prefix: &str, columns: &[(&str, &[f64], Quantity)]) {
        if self.sensitivity == Sensitivity::Smooth {
            for (name, col, q) in columns {
                self.insert(format!("{prefix}.{name}"), Item::Series(col.to_vec(), *q));
            }
            return;
        }
        let rows = columns.first().map_or(0, |(_, col, _)| col.len());
        self.insert(format!("{prefix}.rows"), Item::Number(rows as f64, ROWS));
        for (name, col, q) in columns {
            let (rms, peak) = rms_and_peak(col);
            self.insert(format!("{prefix}.{name}.rms"), Item::Number(rms, *q));
            self.insert(format!("{prefix}.{name}.peak"), Item::Number(peak, *q));
        }
    }

    /// The class the results were taken with.
    pub fn sensitivity(&self) -> Sensitivity {
        self.sensitivity
    }

    /// The quantities by path.
    pub fn items(&self) -> &BTreeMap<String, Item> {
        &self.items
    }

    /// The results as a snapshot text: the class, then one `path = value` line per quantity,
    /// every number with no more digits than its rule resolves, a series in brackets
    /// (`[0.5 -0.25 0]`) and a text as a JSON string.
    pub fn to_text(&self) -> String {
        let mut out = format!("sensitivity = {}\n", self.sensitivity.name());
        for (path, item) in &self.items {
            out.push_str(path);
            out.push_str(" = ");
            out.push_str(&self.value_text(item));
            out.push('\n');
        }
        out
    }

    /// The text of one item's value in a snapshot line.
    fn value_text(&self, item: &Item) -> String {
        let s = self.sensitivity;
        match item {
            Item::Number(x, q) => rule(s, *q).format(*x),
            Item::Series(v, q) => {
                let r = series_rule(s, *q, v, &[]);
                let values: Vec<String> = v.iter().map(|x| r.format(*x)).collect();
                format!("[{}]", values.join(" "))
            }
            Item::Text(t) => {
                serde_json::to_string(&reformat_numbers(t, text_rule(s))).unwrap_or_default()
            }
            Item::Flag(b) => b.to_string(),
            Item::Null => "null".to_owned(),
        }
    }

    /// Reads a text [`Results::to_text`] wrote. A snapshot does not record what its numbers
    /// are, so `quantity` (the caller's schema) gives the quantity of each number or series
    /// by its path; a number or series at a path it does not know
    /// ([`RegressionError::UnknownQuantity`]) is an error, as is a line that is not
    /// `path = value` ([`RegressionError::Line`]) and a first line that names no class.
    pub fn parse(
        text: &str,
        quantity: impl Fn(&str) -> Option<Quantity>,
    ) -> Result<Self, RegressionError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let first = lines.next().map_or("", |(_, l)| l.trim());
        let sensitivity = first
            .strip_prefix("sensitivity = ")
            .and_then(Sensitivity::from_name)
            .ok_or_else(|| RegressionError::Sensitivity(first.to_owned()))?;
        let mut results = Self::new(sensitivity);
        results.printed = true;
        for (i, line) in lines {
            let (path, item) = parse_line(i + 1, line, &quantity)?;
            results.insert(path, item);
        }
        Ok(results)
    }
}

/// The RMS and the peak magnitude of `col` (both 0 for an empty column).
fn rms_and_peak(col: &[f64]) -> (f64, f64) {
    let n = col.len().max(1) as f64;
    let rms = (col.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let peak = col.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    (rms, peak)
}

/// Reads line `number` (1-based) of a snapshot, `path = value`, with the quantity of a number
/// or series from `quantity`.
fn parse_line(
    number: usize,
    line: &str,
    quantity: &impl Fn(&str) -> Option<Quantity>,
) -> Result<(String, Item), RegressionError> {
    let bad = || RegressionError::Line {
        line: number,
        text: line.chars().take(80).collect(),
    };
    let (path, value) = line.split_once(" = ").ok_or_else(bad)?;
    let known = || {
        quantity(path).ok_or_else(|| RegressionError::UnknownQuantity {
            line: number,
            path: path.to_owned(),
        })
    };
    let item = match Printed::read(value).ok_or_else(bad)? {
        Printed::Number(x) => Item::Number(x, known()?),
        Printed::Series(v) => Item::Series(v, known()?),
        Printed::Other(item) => item,
    };
    Ok((path.to_owned(), item))
}

/// A value as a snapshot line prints it, before the caller's schema says what its numbers are.
enum Printed {
    /// A number.
    Number(f64),
    /// Numbers in brackets.
    Series(Vec<f64>),
    /// An item with no quantity: text, a flag or `null`.
    Other(Item),
}

impl Printed {
    /// Reads the value of a snapshot line, if it is one [`Results::to_text`] writes.
    fn read(value: &str) -> Option<Self> {
        Some(match value {
            "true" => Self::Other(Item::Flag(true)),
            "false" => Self::Other(Item::Flag(false)),
            "null" => Self::Other(Item::Null),
            v if v.starts_with('"') => Self::Other(Item::Text(serde_json::from_str(v).ok()?)),
            v if v.starts_with('[') => {
                let inner = v.strip_prefix('[')?.strip_suffix(']')?;
                let values = inner.split_whitespace().map(str::parse);
                Self::Series(values.collect::<Result<_, _>>().ok()?)
            }
            v => Self::Number(v.parse().ok()?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::compare;

    const PLAIN: Quantity = Quantity::new(Behaviour::Plain, 1e-9);
    const SETTLE: Quantity = Quantity::new(Behaviour::Crossing, 1e-3);

    /// A smooth run's results with the logged column `alpha` (a summary as a vehicle writes it).
    fn snapshot(alpha: &[f64]) -> Results {
        let mut r = Results::new(Sensitivity::Smooth);
        r.insert("summary.samples", Item::Number(40000.0, ROWS));
        r.insert("summary.completed", Item::Flag(true));
        r.insert("summary.stop", Item::Null);
        let channel = "summary.channels[0]";
        let rms = Item::Number(0.0038186768389163682, PLAIN);
        r.insert(format!("{channel}.rms_error_deg"), rms);
        r.insert(
            format!("{channel}.settle_time_s"),
            Item::Number(0.562, SETTLE),
        );
        let unavailable = Item::Text("the run stopped at t = 0.25 s".into());
        r.insert(format!("{channel}.max_error_deg.unavailable"), unavailable);
        r.signals("trajectory", &[("alpha_rad", alpha, PLAIN)]);
        r
    }

    /// The schema of [`snapshot`]'s numbers.
    fn schema(path: &str) -> Option<Quantity> {
        match path {
            "summary.samples" | "trajectory.rows" => Some(ROWS),
            p if p.ends_with(".settle_time_s") => Some(SETTLE),
            p if p.starts_with("summary.channels[") || p.starts_with("trajectory.") => Some(PLAIN),
            _ => None,
        }
    }

    #[test]
    fn a_snapshot_reads_back_and_compares_at_its_printed_precision() {
        let traj = [0.0, 0.5, -0.25, 1e-9];
        let now = snapshot(&traj);
        let text = now.to_text();
        assert!(
            text.contains("trajectory.alpha_rad = [0 0.5 -0.25 0]\n"),
            "{text}"
        );
        let back = Results::parse(&text, schema).unwrap();
        assert!(
            compare(&back, &now).is_empty(),
            "{:?}",
            compare(&back, &now)
        );
        let mut moved = traj;
        moved[1] = 0.5 * (1.0 + 1e-5);
        let d = compare(&back, &snapshot(&moved));
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].path, "trajectory.alpha_rad[1]");
    }

    #[test]
    fn series_are_written_in_brackets_and_read_back() {
        let mut now = Results::new(Sensitivity::Smooth);
        now.insert("x", Item::Series(vec![1.5, -0.25, 0.0], PLAIN));
        now.insert("empty", Item::Series(Vec::new(), PLAIN));
        now.insert("y", Item::Number(2.0, PLAIN));
        let text = now.to_text();
        assert_eq!(
            text,
            "sensitivity = Smooth\nempty = []\nx = [1.5 -0.25 0]\ny = 2\n"
        );
        let back = Results::parse(&text, |_| Some(PLAIN)).unwrap();
        assert_eq!(back.items(), now.items());
        assert!(compare(&back, &now).is_empty());
    }

    #[test]
    fn signals_are_series_for_a_smooth_run_and_rms_and_peak_otherwise() {
        let (a, b) = ([1.0, -1.0, 1.0, -1.0], [3.0, -4.0, 0.0, 0.0]);
        let q = Quantity::new(Behaviour::Plain, 1.0);
        let columns: [(&str, &[f64], Quantity); 2] = [("a_nm", &a, q), ("b_nm", &b, q)];
        let mut smooth = Results::new(Sensitivity::Smooth);
        smooth.signals("trajectory", &columns);
        let want = BTreeMap::from([
            ("trajectory.a_nm".to_owned(), Item::Series(a.to_vec(), q)),
            ("trajectory.b_nm".to_owned(), Item::Series(b.to_vec(), q)),
        ]);
        assert_eq!(smooth.items(), &want);
        let mut chaotic = Results::new(Sensitivity::Chaotic);
        chaotic.signals("trajectory", &columns);
        let want = BTreeMap::from([
            ("trajectory.rows".to_owned(), Item::Number(4.0, ROWS)),
            ("trajectory.a_nm.rms".to_owned(), Item::Number(1.0, q)),
            ("trajectory.a_nm.peak".to_owned(), Item::Number(1.0, q)),
            ("trajectory.b_nm.rms".to_owned(), Item::Number(2.5, q)),
            ("trajectory.b_nm.peak".to_owned(), Item::Number(4.0, q)),
        ]);
        assert_eq!(chaotic.items(), &want);
    }

    #[test]
    fn an_item_replaces_the_one_at_its_path() {
        let mut r = Results::new(Sensitivity::Smooth);
        r.insert("summary.a", Item::Number(1.0, PLAIN));
        r.insert("summary.a", Item::Flag(true));
        assert_eq!(r.items().len(), 1);
        assert_eq!(r.items()["summary.a"], Item::Flag(true));
    }

    #[test]
    fn a_number_the_schema_does_not_know_is_refused_by_path() {
        let text = "sensitivity = Smooth\nsummary.a = true\nsummary.b = 1.5\n";
        let unknown = Results::parse(text, |_| None).unwrap_err();
        let want = RegressionError::UnknownQuantity {
            line: 3,
            path: "summary.b".into(),
        };
        assert_eq!(unknown, want);
        assert!(unknown.to_string().contains("`summary.b`"), "{unknown}");
        let series = Results::parse("sensitivity = Smooth\nt.x = [1 2]\n", |_| None);
        assert!(matches!(
            series,
            Err(RegressionError::UnknownQuantity { line: 2, ref path }) if path == "t.x"
        ));
    }

    #[test]
    fn malformed_snapshots_are_refused_by_line() {
        assert_eq!(
            Results::parse("sensitivity = Wobbly\n", schema),
            Err(RegressionError::Sensitivity("sensitivity = Wobbly".into()))
        );
        assert!(matches!(
            Results::parse("sensitivity = Smooth\nsummary.a = x\n", |_| Some(PLAIN)),
            Err(RegressionError::Line { line: 2, .. })
        ));
        assert!(matches!(
            Results::parse("sensitivity = Smooth\nsummary.a = [1 2\n", |_| Some(PLAIN)),
            Err(RegressionError::Line { line: 2, .. })
        ));
    }
}
