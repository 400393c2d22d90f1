//! The results folder: made fresh for a campaign, and refused when it holds files that are
//! not a campaign's.

use std::path::Path;

use super::read_manifest;
use crate::error::{CampaignError, ResultsProblem};

/// Creates `out` (and its `trajectories/`) and removes the results of an earlier campaign in
/// it: the tables, the manifest and the kept trajectories (shard folders in it are left).
pub(crate) fn fresh_results_folder(out: &Path) -> Result<(), CampaignError> {
    let io = |path: &Path, what: &'static str| {
        let path = path.display().to_string();
        move |source| CampaignError::Io { path, what, source }
    };
    not_someone_elses(out)?;
    std::fs::create_dir_all(out.join("trajectories"))
        .map_err(io(out, "creating the results folder"))?;
    for stale in RESULT_FILES {
        rlv_files::remove_stale(&out.join(stale)).map_err(io(out, "removing an earlier result"))?;
    }
    // The trajectories kept by an earlier campaign in this folder.
    let kept = out.join("trajectories");
    let entries = std::fs::read_dir(&kept).map_err(io(&kept, "listing the kept trajectories"))?;
    for entry in entries {
        let path = entry
            .map_err(io(&kept, "listing the kept trajectories"))?
            .path();
        if path.extension().is_some_and(|e| e == "parquet") {
            rlv_files::remove_stale(&path).map_err(io(&path, "removing an earlier result"))?;
        }
    }
    Ok(())
}

/// The files a campaign writes at the top of its results folder (and replaces there).
const RESULT_FILES: [&str; 4] = [
    "runs.csv",
    "runs.parquet",
    "series.parquet",
    "manifest.json",
];

/// Refuses a results folder that is not one: an empty path, or a folder that holds files a
/// campaign would replace (`runs.csv`, `trajectories/*.parquet`, …) but no campaign
/// `manifest.json` of this version, so that `--out .` in a folder of the user's own
/// `runs.csv` does not delete it. A new or empty folder, a campaign's own results and a
/// folder of shards (whose files are in subfolders) are accepted.
fn not_someone_elses(out: &Path) -> Result<(), CampaignError> {
    let refuse = |problem: ResultsProblem| CampaignError::Results {
        path: out.display().to_string(),
        problem,
    };
    if out.as_os_str().is_empty() {
        return Err(refuse(ResultsProblem::EmptyPath));
    }
    if !out.join("manifest.json").exists() || read_manifest(out).is_err() {
        let mut found: Vec<String> = RESULT_FILES
            .iter()
            .filter(|f| out.join(f).exists())
            .map(|f| f.to_string())
            .collect();
        if let Ok(entries) = std::fs::read_dir(out.join("trajectories")) {
            let parquet = entries
                .flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
                .count();
            if parquet > 0 {
                found.push(format!("trajectories/ ({parquet} .parquet files)"));
            }
        }
        if !found.is_empty() {
            return Err(refuse(ResultsProblem::NotAResultsFolder { found }));
        }
    }
    Ok(())
}
