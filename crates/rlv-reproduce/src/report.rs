//! `docs/reproduction.md`: the template `templates/reproduction.md` filled with values
//! computed from the runs.
//!
//! Every number and every comparison in the report is a value computed here; the template
//! holds only prose, labels (equation, figure, section numbers) and names. The values are the
//! fields of [`ReportValues`], one per placeholder, grouped by the report's sections, one
//! module each.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::ablation::Ablation;
use crate::allocation::AllocationStudy;
use crate::cases::Runs;
use crate::error::ReproduceError;
use crate::realistic;
use crate::template;

mod ablation;
mod allocation;
mod figures;
mod format;
mod gains;
mod header;
mod metrics;
mod observer;
mod verdicts;

#[cfg(test)]
mod tests;

pub use format::{ms, plain};

/// The report's template.
pub const TEMPLATE: &str = include_str!("../templates/reproduction.md");

/// Every value of the template, by placeholder name.
#[derive(Debug, Default, Serialize)]
pub struct ReportValues {
    #[serde(flatten)]
    header: header::Header,
    #[serde(flatten)]
    verdicts: verdicts::Verdicts,
    #[serde(flatten)]
    notes: verdicts::Notes,
    #[serde(flatten)]
    metrics: metrics::Metrics,
    #[serde(flatten)]
    ablation: ablation::AblationValues,
    #[serde(flatten)]
    chatter: ablation::Chatter,
    #[serde(flatten)]
    allocation: allocation::AllocationValues,
    #[serde(flatten)]
    gains: gains::Gains,
    #[serde(flatten)]
    observer: observer::ObserverStudy,
    #[serde(flatten)]
    figures: figures::Figures,
    #[serde(flatten)]
    realistic: realistic::Values,
    deviations: String,
}

/// The report for these runs, this ablation and these studies.
pub fn render(
    runs: &Runs,
    ablation: &Ablation,
    allocation: &AllocationStudy,
    realistic: &realistic::Section,
) -> Result<String, ReproduceError> {
    let values = ReportValues {
        header: header::header(runs),
        verdicts: verdicts::verdicts(runs, realistic)?,
        notes: verdicts::notes(runs)?,
        metrics: metrics::metrics(runs),
        ablation: ablation::ablation_values(runs, ablation),
        chatter: ablation::chatter(runs)?,
        allocation: allocation::allocation_values(runs, allocation)?,
        gains: gains::gains(runs)?,
        observer: observer::observer_study(runs)?,
        figures: figures::figures(runs)?,
        realistic: realistic::values(runs, realistic)?,
        deviations: figures::deviations(runs),
    };
    Ok(template::fill(TEMPLATE, &values.to_map()?)?)
}

impl ReportValues {
    /// The values by placeholder name.
    pub fn to_map(&self) -> Result<BTreeMap<String, String>, ReproduceError> {
        let value = serde_json::to_value(self).map_err(|source| ReproduceError::Json {
            what: "the report values".into(),
            source,
        })?;
        let serde_json::Value::Object(object) = value else {
            return Err(ReproduceError::NotText {
                name: "(every value)".into(),
                value: value.to_string(),
            });
        };
        object
            .into_iter()
            .map(|(k, v)| match v {
                serde_json::Value::String(s) => Ok((k, s)),
                other => Err(ReproduceError::NotText {
                    name: k,
                    value: other.to_string(),
                }),
            })
            .collect()
    }
}
