//! The results tables: a run's summary flattened into named metrics, the requirement
//! patterns over them, the `runs` and `series` writers (CSV and Parquet, [`RunsWriter`],
//! [`SeriesWriter`]) and the one reader of the runs table ([`RunsTable`]), by column name, of
//! either format.

mod read;
mod write;

use std::path::Path;

pub use crate::error::{PatternError, PatternHint};
pub use read::{RunsLayout, RunsTable};
pub use write::{RunsWriter, SeriesRow, SeriesWriter, SERIES_COLUMNS};

use rlv_scenario::{Scenario, ScenarioError};
use rlv_sim::summary::{Entry, EntryValue, Summary};

/// The summary's metrics by name (`channels.alpha.rms_error_deg`,
/// `moments.roll.total_variation_nm`, `saturation.fraction.delta_a`), in the order of a JSON
/// object with sorted keys (the tables' column order), from the summary's schema
/// ([`rlv_sim::summary::schema`]). A metric without a value (unavailable, non-finite) is `None`.
pub fn flatten(summary: &Summary) -> Vec<(String, Option<f64>)> {
    let mut entries: Vec<Entry> = summary
        .entries()
        .into_iter()
        .filter(Entry::is_metric)
        .collect();
    entries.sort_by(|a, b| a.json_order().cmp(&b.json_order()));
    entries
        .into_iter()
        .map(|e| match e.value {
            EntryValue::Number(x) => (e.name, Some(x)),
            _ => (e.name, None),
        })
        .collect()
}

/// The metric keys of a scenario's summary, from a run of its first few samples.
pub(crate) fn probe_metrics(
    scenario: &Scenario,
    file: &Path,
) -> Result<Vec<String>, ScenarioError> {
    let probe = scenario.shortened(4).map_err(|e| invalid_probe(file, &e))?;
    let built = probe.build(
        &file.display().to_string(),
        file.parent().unwrap_or(Path::new(".")),
    )?;
    let report = rlv_sim::run_scenario(&built, &mut ());
    Ok(flatten(&report.summary)
        .into_iter()
        .map(|(k, _)| k)
        .collect())
}

fn invalid_probe(file: &Path, e: &dyn std::fmt::Display) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.display().to_string(),
        problem: rlv_scenario::InvalidScenario::CannotShorten {
            purpose: "its metric names",
            reason: e.to_string(),
        },
    }
}

/// A metric pattern: dot-separated parts, `*` matching any one part, resolved against the
/// campaign's metric columns.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricPattern {
    /// The pattern as written.
    pub text: String,
    /// The columns it matches, by index into the metric list.
    pub columns: Vec<usize>,
}

impl MetricPattern {
    /// Resolves `text` against `metrics`; an error (naming close keys) when nothing matches.
    pub fn new(text: &str, metrics: &[String]) -> Result<Self, PatternError> {
        let parts: Vec<&str> = text.split('.').collect();
        let columns: Vec<usize> = metrics
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                let mp: Vec<&str> = m.split('.').collect();
                mp.len() == parts.len() && mp.iter().zip(&parts).all(|(a, b)| *b == "*" || a == b)
            })
            .map(|(i, _)| i)
            .collect();
        if columns.is_empty() {
            let first = parts.first().copied().unwrap_or("");
            let near: Vec<String> = metrics
                .iter()
                .filter(|m| m.split('.').next() == Some(first))
                .take(12)
                .cloned()
                .collect();
            let hint = if near.is_empty() {
                let mut tops: Vec<String> = metrics
                    .iter()
                    .filter_map(|m| m.split('.').next())
                    .map(str::to_owned)
                    .collect();
                tops.dedup();
                PatternHint::Groups(tops)
            } else {
                PatternHint::Near {
                    first: first.to_owned(),
                    metrics: near,
                }
            };
            return Err(PatternError {
                text: rlv_aero::ron_text::shorten(text),
                hint,
            });
        }
        Ok(Self {
            text: text.to_owned(),
            columns,
        })
    }

    /// The largest matched value; `None` when any match has no value.
    pub fn max(&self, values: &[Option<f64>]) -> Option<f64> {
        let mut m = f64::NEG_INFINITY;
        for &c in &self.columns {
            m = m.max(values.get(c).copied().flatten()?);
        }
        Some(m)
    }

    /// The smallest matched value; `None` when any match has no value.
    pub fn min(&self, values: &[Option<f64>]) -> Option<f64> {
        let mut m = f64::INFINITY;
        for &c in &self.columns {
            m = m.min(values.get(c).copied().flatten()?);
        }
        Some(m)
    }
}

/// One row of the runs table: one design in one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// The run index.
    pub run: u64,
    /// The design (index into the campaign's designs).
    pub design: usize,
    /// Every dispersion's value (the same for every design of a run; the value drawn even
    /// where the dispersion does not apply to this design).
    pub values: Vec<f64>,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Why it stopped (the summary's stop kind, or `invalid` for a scenario the values made
    /// invalid).
    pub stop_kind: Option<String>,
    /// When it stopped, s.
    pub stop_time_s: Option<f64>,
    /// The stop's message.
    pub stop_message: Option<String>,
    /// The metrics, in the campaign's metric order.
    pub metrics: Vec<Option<f64>>,
    /// Each requirement met.
    pub requirements: Vec<bool>,
}

impl RunRow {
    /// Whether every requirement is met.
    pub fn pass(&self) -> bool {
        self.requirements.iter().all(|r| *r)
    }
}

/// The column names of the runs table for these dispersions, metrics and requirements.
pub fn run_columns(
    dispersions: &[String],
    metrics: &[String],
    requirements: &[String],
) -> Vec<String> {
    let mut c = vec!["run".to_owned(), "design".to_owned()];
    c.extend(dispersions.iter().map(|d| format!("d.{d}")));
    c.extend(
        ["completed", "stop_kind", "stop_time_s", "stop_message"]
            .iter()
            .map(|s| (*s).to_owned()),
    );
    c.extend(metrics.iter().map(|m| format!("m.{m}")));
    c.extend(requirements.iter().map(|r| format!("req.{r}")));
    c.push("pass".to_owned());
    c
}

/// A number as CSV text: the shortest form that reads back to the same bits; empty for none.
fn number(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:?}"),
        _ => String::new(),
    }
}

/// The CSV text of a row, field by field (the design by name).
pub fn csv_fields(row: &RunRow, design_names: &[String]) -> Vec<String> {
    let mut f = vec![row.run.to_string(), design_names[row.design].clone()];
    f.extend(row.values.iter().map(|v| number(Some(*v))));
    f.push(row.completed.to_string());
    f.push(row.stop_kind.clone().unwrap_or_default());
    f.push(number(row.stop_time_s));
    f.push(row.stop_message.clone().unwrap_or_default());
    f.extend(row.metrics.iter().map(|v| number(*v)));
    f.extend(row.requirements.iter().map(bool::to_string));
    f.push(row.pass().to_string());
    f
}
