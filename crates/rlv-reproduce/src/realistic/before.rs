//! The realistic rows before the sensing stage became part of the engine: the summaries of the
//! realistic scenarios as the loop with the model terms at the true state gave them, kept in
//! `docs/data/before-sensing/<name>.json`, beside today's runs.

use std::path::Path;

use rlv_sim::summary::Summary;

use super::{activity_text, largest_rate_limited, rms_text, REALISTIC};
use crate::cases::{Case, Runs};
use crate::comparison::read_data;
use crate::error::{DataProblem, ReproduceError};

/// Where the earlier summaries are kept, under the checkout's root.
pub const BEFORE_DIR: &str = "docs/data/before-sensing";

/// The earlier summary of each realistic scenario, in the order of [`REALISTIC`].
pub fn load(root: &Path) -> Result<Vec<(Case, Summary)>, ReproduceError> {
    REALISTIC
        .iter()
        .map(|&(case, _)| {
            let path = root.join(BEFORE_DIR).join(format!("{}.json", case.name()));
            Ok((case, read(&path)?))
        })
        .collect()
}

/// The summary of the data file `path` (as `docs/data/` keeps it: `summary` beside other
/// fields).
fn read(path: &Path) -> Result<Summary, ReproduceError> {
    let value = read_data(path)?;
    serde_json::from_value(value["summary"].clone()).map_err(|e| ReproduceError::Data {
        path: path.to_path_buf(),
        problem: DataProblem::NotASummary(e),
    })
}

/// One row per realistic scenario: its RMS errors, control activity and largest rate-limited
/// share, before → now.
pub fn rows(runs: &Runs, before: &[(Case, Summary)]) -> String {
    before
        .iter()
        .map(|(case, old)| {
            let now = &runs[*case].summary;
            format!(
                "| `{}` | {} → {} | {} → {} | {:.1} % → {:.1} % |",
                case.name(),
                rms_text(old),
                rms_text(now),
                activity_text(old),
                activity_text(now),
                largest_rate_limited(old) * 100.0,
                largest_rate_limited(now) * 100.0,
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}
