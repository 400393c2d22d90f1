//! A run's results compared with a reference, with a tolerance that fits each quantity.
//!
//! A bitwise comparison (or one at a tolerance far below what the run can hold) fails on
//! another compiler, CPU or libm, and on a change of the last bit of any input, wherever the
//! run chatters or diverges: a discrete sliding-mode loop amplifies a 1e-12 change of the
//! disturbance amplitude into a different limit cycle, and a run that leaves the model's domain
//! does so a few samples earlier or later. A comparison that accepts everything misses a real
//! regression. So each scenario states its [`Sensitivity`], and each quantity gets a [`Rule`]
//! from that class and what the quantity is ([`rule`]):
//!
//! | class | what is compared |
//! |---|---|
//! | [`Sensitivity::Smooth`] | every summary number within a relative tolerance of [`SMOOTH_RTOL`] (with absolute floors near zero, and slack of a few samples for quantities counted in samples: settle times, saturated time, the residual frequency); the logged trajectory value by value, within [`SMOOTH_RTOL`] of each column's largest magnitude |
//! | [`Sensitivity::Chaotic`] | the run completes with the same number of samples; every other number, and each trajectory column's RMS and peak, within a factor of [`ORDER_FACTOR`] (the order of magnitude) |
//! | [`Sensitivity::Diverging`] | the run stops the same way (kind and stage); the stop time, the sample count and the logged rows within a factor of [`STOP_FACTOR`]; everything else within a factor of [`ORDER_FACTOR`] |
//!
//! Text (a stop message, the reason a metric is unavailable) must read the same once every
//! number in it is set aside; the numbers are compared by the class's rule. Flags and
//! `null` are compared exactly.
//!
//! The same comparison serves a committed data file (full precision) and a snapshot text
//! ([`Results::to_text`], which never prints more digits than the quantity's tolerance, and
//! prints a value below its absolute floor as `0`): a value read back from text is known to
//! half a unit of its last printed digit, and that is added to the tolerance.
//!
//! ```rust
//! use result_compare::{compare, Results, Sensitivity};
//! use serde_json::json;
//!
//! let committed = json!({"samples": 40000, "channels": [{"rms_error_deg": 0.0038186768}]});
//! let nearly = json!({"samples": 40000, "channels": [{"rms_error_deg": 0.0038186769}]});
//! let moved = json!({"samples": 40000, "channels": [{"rms_error_deg": 0.0038570}]});
//! let view = |v: &serde_json::Value| Results::new(Sensitivity::Smooth, v, &[]);
//! assert!(compare(&view(&committed), &view(&nearly)).is_empty());
//! assert_eq!(compare(&view(&committed), &view(&moved)).len(), 1);
//! // A snapshot text reads back to the same results.
//! let text = view(&committed).to_text();
//! assert!(compare(&Results::parse(&text)?, &view(&nearly)).is_empty());
//! # Ok::<(), result_compare::RegressionError>(())
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use thiserror::Error;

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

    fn from_name(name: &str) -> Option<Self> {
        [Self::Smooth, Self::Chaotic, Self::Diverging]
            .into_iter()
            .find(|s| s.name() == name)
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
    fn resolution(self, x: f64) -> f64 {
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

/// The rule of the quantity at `path` (`summary.channels[0].settle_time_s`,
/// `trajectory.alpha_rad`, `trajectory.alpha_rad.rms`, …) in a run of class `s`.
pub fn rule(s: Sensitivity, path: &str) -> Rule {
    let key = unit_key(path);
    let counted = matches!(key, "samples" | "simulated_time_s" | "rows")
        || path.starts_with("summary.stop.") && matches!(key, "t_s" | "sample");
    match s {
        Sensitivity::Smooth => {
            let atol = if key == "settle_time_s" || path == "summary.saturation.time_s" {
                SAMPLE_SLACK_S
            } else if key == "residual_frequency_hz" {
                FREQUENCY_SLACK_HZ
            } else if key.starts_with("fraction") {
                FRACTION_SLACK
            } else {
                SMOOTH_ATOL
            };
            Rule::Close {
                rtol: SMOOTH_RTOL,
                atol,
            }
        }
        Sensitivity::Chaotic if counted => Rule::Close {
            rtol: SMOOTH_RTOL,
            atol: SMOOTH_ATOL,
        },
        Sensitivity::Diverging if counted || path == "summary.saturation.time_s" => Rule::Factor {
            factor: STOP_FACTOR,
            floor: unit_floor(key),
        },
        Sensitivity::Chaotic | Sensitivity::Diverging => Rule::Factor {
            factor: ORDER_FACTOR,
            floor: unit_floor(key),
        },
    }
}

/// The rule of the numbers inside a text of a run of class `s`.
fn text_rule(s: Sensitivity) -> Rule {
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

/// The last segment of `path` that names a quantity (not a statistic, not a metric's state),
/// without its index: `settle_time_s` of `summary.channels[0].settle_time_s`.
fn unit_key(path: &str) -> &str {
    path.rsplit('.')
        .map(|seg| seg.split('[').next().unwrap_or(seg))
        .find(|seg| !matches!(*seg, "rms" | "peak" | "unavailable" | "non_finite"))
        .unwrap_or(path)
}

/// The magnitude below which a quantity of this unit counts as 0 in an order-of-magnitude
/// comparison.
fn unit_floor(key: &str) -> f64 {
    if key.ends_with("_nm") || key.ends_with("_nmps") {
        1.0
    } else if key.ends_with("_hz") {
        0.1
    } else if key.ends_with("_s") || key.starts_with("fraction") {
        1e-3
    } else if matches!(key, "samples" | "sample" | "rows") {
        1.0
    } else {
        1e-9
    }
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Item {
    /// A number.
    Number(f64),
    /// A logged trajectory column.
    Series(Vec<f64>),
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
    sensitivity: Sensitivity,
    /// Read back from text: every number is known to half a unit of its last printed digit.
    printed: bool,
    items: BTreeMap<String, Item>,
}

/// A snapshot text that is not one [`Results::to_text`] writes.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum RegressionError {
    /// A line that is not `path = value`.
    #[error("line {line}: `{text}` is not `path = value`; regenerate the snapshot")]
    Line {
        /// Line (1-based).
        line: usize,
        /// The line.
        text: String,
    },
    /// The first line does not name the class.
    #[error("the first line must be `sensitivity = Smooth`, `Chaotic` or `Diverging`, not `{0}`; regenerate the snapshot")]
    Sensitivity(String),
}

impl Results {
    /// The results of a run of class `sensitivity`: every value of `summary` (the summary as
    /// JSON; a top-level `performance`, wall time, is left out) by its path, and the logged
    /// `trajectory` columns — value by value for a smooth run, as RMS and peak for the others.
    pub fn new(sensitivity: Sensitivity, summary: &Value, trajectory: &[(&str, &[f64])]) -> Self {
        let mut items = BTreeMap::new();
        let mut summary = summary.clone();
        if let Value::Object(o) = &mut summary {
            o.remove("performance");
            if sensitivity != Sensitivity::Smooth {
                // Which tables a diverging run crossed on its way out, and when, is more
                // fragile than the stop time: a run stopped a few samples earlier crossed none.
                if let Some(Value::Object(d)) = o.get_mut("domain") {
                    d.remove("out_of_grid");
                }
            }
        }
        flatten("summary", &summary, &mut items);
        let rows = trajectory.first().map_or(0, |(_, c)| c.len());
        match sensitivity {
            Sensitivity::Smooth => {
                for (name, col) in trajectory {
                    items.insert(format!("trajectory.{name}"), Item::Series(col.to_vec()));
                }
            }
            Sensitivity::Chaotic | Sensitivity::Diverging => {
                items.insert("trajectory.rows".into(), Item::Number(rows as f64));
                for (name, col) in trajectory {
                    let n = col.len().max(1) as f64;
                    let rms = (col.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
                    let peak = col.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    items.insert(format!("trajectory.{name}.rms"), Item::Number(rms));
                    items.insert(format!("trajectory.{name}.peak"), Item::Number(peak));
                }
            }
        }
        Self {
            sensitivity,
            printed: false,
            items,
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
    /// every number with no more digits than its rule resolves.
    pub fn to_text(&self) -> String {
        let s = self.sensitivity;
        let mut out = format!("sensitivity = {}\n", s.name());
        for (path, item) in &self.items {
            let value = match item {
                Item::Number(x) => rule(s, path).format(*x),
                Item::Series(v) => {
                    let r = series_rule(s, path, v, &[]);
                    v.iter().map(|x| r.format(*x)).collect::<Vec<_>>().join(" ")
                }
                Item::Text(t) => {
                    serde_json::to_string(&reformat_numbers(t, text_rule(s))).unwrap_or_default()
                }
                Item::Flag(b) => b.to_string(),
                Item::Null => "null".to_owned(),
            };
            out.push_str(path);
            out.push_str(" = ");
            out.push_str(&value);
            out.push('\n');
        }
        out
    }

    /// Reads a text [`Results::to_text`] wrote.
    pub fn parse(text: &str) -> Result<Self, RegressionError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let first = lines.next().map_or("", |(_, l)| l.trim());
        let sensitivity = first
            .strip_prefix("sensitivity = ")
            .and_then(Sensitivity::from_name)
            .ok_or_else(|| RegressionError::Sensitivity(first.to_owned()))?;
        let mut items = BTreeMap::new();
        for (i, line) in lines {
            let bad = || RegressionError::Line {
                line: i + 1,
                text: line.chars().take(80).collect(),
            };
            let (path, value) = line.split_once(" = ").ok_or_else(bad)?;
            let item = parse_item(path, value).ok_or_else(bad)?;
            items.insert(path.to_owned(), item);
        }
        Ok(Self {
            sensitivity,
            printed: true,
            items,
        })
    }
}

/// Reads one value of a snapshot line.
fn parse_item(path: &str, value: &str) -> Option<Item> {
    Some(match value {
        "true" => Item::Flag(true),
        "false" => Item::Flag(false),
        "null" => Item::Null,
        v if v.starts_with('"') => Item::Text(serde_json::from_str(v).ok()?),
        v if path.starts_with("trajectory.")
            && !path.ends_with(".rms")
            && !path.ends_with(".peak")
            && path != "trajectory.rows" =>
        {
            Item::Series(
                v.split(' ')
                    .filter(|x| !x.is_empty())
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .ok()?,
            )
        }
        v => Item::Number(v.parse().ok()?),
    })
}

/// Flattens a JSON value into `items` by path (`a.b[0].c`).
fn flatten(path: &str, v: &Value, items: &mut BTreeMap<String, Item>) {
    match v {
        Value::Object(o) => {
            for (k, x) in o {
                flatten(&format!("{path}.{k}"), x, items);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{path}[{i}]"), x, items);
            }
        }
        Value::Number(n) => {
            items.insert(
                path.to_owned(),
                Item::Number(n.as_f64().unwrap_or(f64::NAN)),
            );
        }
        Value::String(s) => {
            items.insert(path.to_owned(), Item::Text(s.clone()));
        }
        Value::Bool(b) => {
            items.insert(path.to_owned(), Item::Flag(*b));
        }
        Value::Null => {
            items.insert(path.to_owned(), Item::Null);
        }
    }
}

/// The rule of a smooth run's trajectory column: [`SMOOTH_RTOL`] relative, with the floor
/// [`SMOOTH_RTOL`] times the column's largest magnitude (in either run).
fn series_rule(s: Sensitivity, path: &str, a: &[f64], b: &[f64]) -> Rule {
    let peak = a.iter().chain(b).fold(0.0_f64, |m, v| m.max(v.abs()));
    match rule(s, path) {
        Rule::Close { rtol, atol } => Rule::Close {
            rtol,
            atol: atol.max(rtol * peak),
        },
        other => other,
    }
}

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
/// in one and not the other.
pub fn compare(committed: &Results, now: &Results) -> Vec<Difference> {
    let s = now.sensitivity;
    let mut out = Vec::new();
    if committed.sensitivity != s {
        out.push(Difference {
            path: "sensitivity".into(),
            committed: committed.sensitivity.name().into(),
            now: s.name().into(),
            rule: "the same class".into(),
        });
        return out;
    }
    let paths: BTreeSet<&String> = committed.items.keys().chain(now.items.keys()).collect();
    for path in paths {
        match (committed.items.get(path), now.items.get(path)) {
            (Some(a), Some(b)) => compare_item(s, committed.printed, path, a, b, &mut out),
            (a, b) => out.push(Difference {
                path: path.clone(),
                committed: a.map_or("absent".into(), show),
                now: b.map_or("absent".into(), show),
                rule: "present in both".into(),
            }),
        }
    }
    out
}

fn compare_item(
    s: Sensitivity,
    printed: bool,
    path: &str,
    a: &Item,
    b: &Item,
    out: &mut Vec<Difference>,
) {
    let slack = |r: Rule, x: f64| if printed { r.resolution(x) } else { 0.0 };
    let mut differ = |path: String, committed: String, now: String, rule: String| {
        out.push(Difference {
            path,
            committed,
            now,
            rule,
        });
    };
    match (a, b) {
        (Item::Number(x), Item::Number(y)) => {
            let r = rule(s, path);
            if !r.accepts(*x, slack(r, *x), *y) {
                differ(path.into(), r.format(*x), r.format(*y), r.to_string());
            }
        }
        (Item::Series(x), Item::Series(y)) if x.len() == y.len() => {
            let r = series_rule(s, path, x, y);
            if let Some(i) = (0..x.len()).find(|&i| !r.accepts(x[i], slack(r, x[i]), y[i])) {
                differ(
                    format!("{path}[{i}]"),
                    r.format(x[i]),
                    r.format(y[i]),
                    r.to_string(),
                );
            }
        }
        (Item::Series(x), Item::Series(y)) => differ(
            path.into(),
            format!("{} values", x.len()),
            format!("{} values", y.len()),
            "the same number of logged rows".into(),
        ),
        (Item::Text(x), Item::Text(y)) => {
            if !texts_agree(x, y, text_rule(s), printed) {
                differ(
                    path.into(),
                    format!("{x:?}"),
                    format!("{y:?}"),
                    format!("the same text, numbers {}", text_rule(s)),
                );
            }
        }
        (x, y) if x == y => {}
        (x, y) => differ(path.into(), show(x), show(y), "equal".into()),
    }
}

/// A short text of an item, for a difference.
fn show(item: &Item) -> String {
    match item {
        Item::Number(x) => format!("{x:e}"),
        Item::Series(v) => format!("{} values", v.len()),
        Item::Text(t) => format!("{t:?}"),
        Item::Flag(b) => b.to_string(),
        Item::Null => "null".into(),
    }
}

/// A piece of text: words, or one number.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece<'a> {
    Text(&'a str),
    Number(&'a str, f64),
}

/// `text` split into numbers and the text between them. A number starts with a digit (or a
/// minus sign before one) that does not continue a word (`eta1`, `X-33` are words), and may
/// have a fraction and an exponent.
fn pieces(text: &str) -> Vec<Piece<'_>> {
    let b = text.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let digits = |mut j: usize| {
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j
    };
    let (mut out, mut start, mut i) = (Vec::new(), 0, 0);
    while i < b.len() {
        let after_word = i > 0 && (word(b[i - 1]) || b[i - 1] == b'-');
        let signed = b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit();
        if after_word || !(b[i].is_ascii_digit() || signed) {
            i += 1;
            continue;
        }
        let mut j = digits(i + usize::from(signed));
        if j + 1 < b.len() && b[j] == b'.' && b[j + 1].is_ascii_digit() {
            j = digits(j + 1);
        }
        if j + 1 < b.len() && (b[j] == b'e' || b[j] == b'E') {
            let k = j + 1 + usize::from(b[j + 1] == b'-' || b[j + 1] == b'+');
            if k < b.len() && b[k].is_ascii_digit() {
                j = digits(k);
            }
        }
        if let Ok(v) = text[i..j].parse::<f64>() {
            if start < i {
                out.push(Piece::Text(&text[start..i]));
            }
            out.push(Piece::Number(&text[i..j], v));
            start = j;
        }
        i = j.max(i + 1);
    }
    if start < b.len() {
        out.push(Piece::Text(&text[start..]));
    }
    out
}

/// `text` with every number printed by `r`.
fn reformat_numbers(text: &str, r: Rule) -> String {
    pieces(text)
        .into_iter()
        .map(|p| match p {
            Piece::Text(t) => t.to_owned(),
            Piece::Number(_, v) => r.format(v),
        })
        .collect()
}

/// True if `a` and `b` read the same once their numbers are set aside, and the numbers agree
/// by `r` (those of `a` known to their printed digits when `printed`).
fn texts_agree(a: &str, b: &str, r: Rule, printed: bool) -> bool {
    let (pa, pb) = (pieces(a), pieces(b));
    pa.len() == pb.len()
        && pa.iter().zip(&pb).all(|(x, y)| match (x, y) {
            (Piece::Text(x), Piece::Text(y)) => x == y,
            (Piece::Number(_, x), Piece::Number(_, y)) => {
                r.accepts(*x, if printed { r.resolution(*x) } else { 0.0 }, *y)
            }
            _ => false,
        })
}

/// Line-by-line comparison of two generated documents (a report): each line must read the
/// same once its numbers are set aside, and each number agree within a factor of
/// [`ORDER_FACTOR`]. The numbers themselves are checked, with their own rules, in the data the
/// document is generated from; this catches a stale document, not a moved number.
pub fn compare_document(name: &str, committed: &str, now: &str) -> Vec<Difference> {
    let r = Rule::Factor {
        factor: ORDER_FACTOR,
        floor: 1e-9,
    };
    let mut out: Vec<Difference> = committed
        .lines()
        .zip(now.lines())
        .enumerate()
        .filter(|(_, (a, b))| !texts_agree(a, b, r, true))
        .map(|(i, (a, b))| Difference {
            path: format!("{name} line {}", i + 1),
            committed: format!("\n    {a}\n"),
            now: format!("\n    {b}\n"),
            rule: format!("the same text, numbers {r}"),
        })
        .collect();
    let (na, nb) = (committed.lines().count(), now.lines().count());
    if na != nb {
        out.push(Difference {
            path: name.to_owned(),
            committed: format!("{na} lines"),
            now: format!("{nb} lines"),
            rule: "the same number of lines".into(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn smooth(v: Value) -> Results {
        Results::new(Sensitivity::Smooth, &v, &[])
    }

    #[test]
    fn rules_follow_the_class_and_the_quantity() {
        use Sensitivity::*;
        let close = |atol| Rule::Close {
            rtol: SMOOTH_RTOL,
            atol,
        };
        let factor = |factor, floor| Rule::Factor { factor, floor };
        let cases = [
            (
                Smooth,
                "summary.channels[0].rms_error_deg",
                close(SMOOTH_ATOL),
            ),
            (
                Smooth,
                "summary.channels[2].settle_time_s",
                close(SAMPLE_SLACK_S),
            ),
            (Smooth, "summary.saturation.time_s", close(SAMPLE_SLACK_S)),
            (
                Smooth,
                "summary.saturation.fraction[1]",
                close(FRACTION_SLACK),
            ),
            (
                Smooth,
                "summary.channels[1].residual_frequency_hz",
                close(FREQUENCY_SLACK_HZ),
            ),
            (Chaotic, "summary.samples", close(SMOOTH_ATOL)),
            (
                Chaotic,
                "summary.moments[0].peak_nm",
                factor(ORDER_FACTOR, 1.0),
            ),
            (
                Chaotic,
                "trajectory.alpha_rad.rms",
                factor(ORDER_FACTOR, 1e-9),
            ),
            (Diverging, "summary.stop.t_s", factor(STOP_FACTOR, 1e-3)),
            (Diverging, "summary.samples", factor(STOP_FACTOR, 1.0)),
            (Diverging, "trajectory.rows", factor(STOP_FACTOR, 1.0)),
            (
                Diverging,
                "trajectory.yaw_moment_cmd_nm.peak",
                factor(ORDER_FACTOR, 1.0),
            ),
            (
                Diverging,
                "summary.elastic[0].peak",
                factor(ORDER_FACTOR, 1e-9),
            ),
        ];
        for (s, path, want) in cases {
            assert_eq!(rule(s, path), want, "{s:?} {path}");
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

    #[test]
    fn a_snapshot_reads_back_and_compares_at_its_printed_precision() {
        let traj = [0.0, 0.5, -0.25, 1e-9];
        let v = json!({"samples": 40000, "completed": true, "stop": null,
            "channels": [{"rms_error_deg": 0.0038186768389163682, "settle_time_s": 0.562,
                          "max_error_deg": {"unavailable": "the run stopped at t = 0.25 s"}}],
            "performance": {"wall_time_s": 0.3}});
        let now = Results::new(Sensitivity::Smooth, &v, &[("alpha_rad", &traj)]);
        let text = now.to_text();
        assert!(!text.contains("wall_time"), "{text}");
        assert!(
            text.contains("trajectory.alpha_rad = 0 0.5 -0.25 0\n"),
            "{text}"
        );
        let back = Results::parse(&text).unwrap();
        assert!(
            compare(&back, &now).is_empty(),
            "{:?}",
            compare(&back, &now)
        );
        let mut moved = traj;
        moved[1] = 0.5 * (1.0 + 1e-5);
        let now = Results::new(Sensitivity::Smooth, &v, &[("alpha_rad", &moved)]);
        let d = compare(&back, &now);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].path, "trajectory.alpha_rad[1]");
    }

    #[test]
    fn texts_compare_their_words_exactly_and_their_numbers_by_rule() {
        let stop = |a: &str| json!({"stop": {"message": format!("run stopped at t = 0.25 s: alpha = {a} is outside"), "kind": "domain"}});
        let v = |a: &str, s| Results::new(s, &stop(a), &[]);
        let s = Sensitivity::Smooth;
        assert!(compare(&v("4.174909515814124", s), &v("4.1749095158", s)).is_empty());
        assert_eq!(compare(&v("4.174909515814124", s), &v("4.2", s)).len(), 1);
        let d = Sensitivity::Diverging;
        assert!(compare(&v("4.174909515814124", d), &v("1.6", d)).is_empty());
        let other = Results::new(
            s,
            &json!({"stop": {"message": "run stopped at t = 0.25 s: beta = 4.17 is outside", "kind": "domain"}}),
            &[],
        );
        assert_eq!(compare(&v("4.17", s), &other).len(), 1);
        let parsed = Results::parse(&v("4.174909515814124", s).to_text()).unwrap();
        assert!(compare(&parsed, &v("4.1749095158", s)).is_empty());
    }

    #[test]
    fn numbers_in_text_are_found_where_they_stand_alone() {
        let nums = |t: &str| -> Vec<f64> {
            pieces(t)
                .into_iter()
                .filter_map(|p| match p {
                    Piece::Number(_, v) => Some(v),
                    Piece::Text(_) => None,
                })
                .collect()
        };
        let cases: [(&str, &[f64]); 5] = [
            ("t = 0.0060 s (sample 6, during Integration)", &[0.006, 6.0]),
            ("beta = -1126396.346° reached ±89.0°", &[-1126396.346, 89.0]),
            ("eta1 and X-33 and d_w2 are words", &[]),
            (
                "Eqs. (12), (14): 1e-3 rad/s, 2.5E+4",
                &[12.0, 14.0, 1e-3, 2.5e4],
            ),
            ("x-1 y - 2 (-3)", &[2.0, -3.0]),
        ];
        for (t, want) in cases {
            assert_eq!(nums(t), want, "{t}");
        }
        assert_eq!(
            reformat_numbers(
                "alpha = 1.571209035807609 rad",
                text_rule(Sensitivity::Smooth)
            ),
            "alpha = 1.571209 rad"
        );
    }

    #[test]
    fn missing_new_and_mistyped_quantities_are_differences() {
        let d = compare(
            &smooth(json!({"a": 1.0, "b": true})),
            &smooth(json!({"b": 1.0, "c": null})),
        );
        let paths: Vec<&str> = d.iter().map(|d| d.path.as_str()).collect();
        assert_eq!(paths, ["summary.a", "summary.b", "summary.c"]);
        let chaotic = Results::new(Sensitivity::Chaotic, &json!({"a": 1.0}), &[]);
        assert_eq!(
            compare(&smooth(json!({"a": 1.0})), &chaotic)[0].path,
            "sensitivity"
        );
    }

    #[test]
    fn chaotic_trajectories_compare_their_rms_and_peak() {
        let a = [1.0, -1.0, 1.0, -1.0];
        let b = [-1.2, 0.9, 1.1, -0.8];
        let view = |c: &[f64]| Results::new(Sensitivity::Chaotic, &json!({}), &[("r_radps", c)]);
        assert!(compare(&view(&a), &view(&b)).is_empty());
        assert_eq!(compare(&view(&a), &view(&[40.0, 0.0, 0.0, 0.0])).len(), 2);
    }

    #[test]
    fn documents_compare_line_by_line() {
        let d = compare_document("r.md", "a 1.0 b\nc\n", "a 1.5 b\nc\n");
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(compare_document("r.md", "a 1.0 b\n", "a 100 b\n").len(), 1);
        assert_eq!(compare_document("r.md", "holds\n", "fails\n").len(), 1);
        assert_eq!(
            compare_document("r.md", "a\n", "a\nb\n")[0].rule,
            "the same number of lines"
        );
    }

    #[test]
    fn malformed_snapshots_are_refused_by_line() {
        assert_eq!(
            Results::parse("sensitivity = Wobbly\n"),
            Err(RegressionError::Sensitivity("sensitivity = Wobbly".into()))
        );
        assert!(matches!(
            Results::parse("sensitivity = Smooth\nsummary.a = x\n"),
            Err(RegressionError::Line { line: 2, .. })
        ));
    }
}
