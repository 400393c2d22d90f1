//! A campaign's requirement on each run, over the summary's metrics.

use serde::{Deserialize, Serialize};

/// A requirement on each run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Requirement {
    /// The run reaches its end (no departure from the model's domain, no stop).
    Completes {
        /// Its name (`req.<name>` in the results).
        name: String,
    },
    /// Every summary metric matching `metric` has a value and it is at most `limit`. A pattern
    /// names the flattened summary (`channels.alpha.rms_error_deg`); `*` matches one part
    /// (`channels.*.settle_time_s`: the three channels).
    AtMost {
        /// Its name.
        name: String,
        /// The metric pattern.
        metric: String,
        /// The limit, in the metric's unit.
        limit: f64,
    },
    /// Every matching metric has a value and it is at least `limit`.
    AtLeast {
        /// Its name.
        name: String,
        /// The metric pattern.
        metric: String,
        /// The limit.
        limit: f64,
    },
}

impl Requirement {
    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            Requirement::Completes { name }
            | Requirement::AtMost { name, .. }
            | Requirement::AtLeast { name, .. } => name,
        }
    }

    /// What it asks, in words (`channels.*.settle_time_s ≤ 5`).
    pub fn describe(&self) -> String {
        match self {
            Requirement::Completes { .. } => "the run completes".into(),
            Requirement::AtMost { metric, limit, .. } => format!("{metric} ≤ {limit}"),
            Requirement::AtLeast { metric, limit, .. } => format!("{metric} ≥ {limit}"),
        }
    }
}
