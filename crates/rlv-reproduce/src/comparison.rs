//! The committed results (`docs/data/<name>.json`, `docs/reproduction.md`) and the `--check`
//! comparison of a fresh reproduction with them, by the rules of `result-compare`: each
//! quantity with a tolerance that fits it and its scenario's `sensitivity`.

use std::fmt;
use std::path::{Path, PathBuf};

use result_compare::{compare, compare_document, Difference, Results, Sensitivity};
use rlv_sim::Summary;
use serde_json::{json, Value};

use crate::cases::Runs;
use crate::error::{DataProblem, ReproduceError};
use crate::files;
use crate::runs::{Column, Run};

/// Seconds between the trajectory samples kept in `docs/data/`.
const DATA_EVERY_S: f64 = 1.0;

/// The trajectory columns kept in `docs/data/`.
const DATA_COLUMNS: [Column; 16] = [
    column!("t_s"),
    column!("alpha_rad"),
    column!("beta_rad"),
    column!("mu_rad"),
    column!("p_radps"),
    column!("q_radps"),
    column!("r_radps"),
    column!("eta1"),
    column!("eta2"),
    column!("eta3"),
    column!("roll_moment_cmd_nm"),
    column!("pitch_moment_cmd_nm"),
    column!("yaw_moment_cmd_nm"),
    column!("d_w_hat1"),
    column!("d_w_hat2"),
    column!("d_w_hat3"),
];

/// A difference of a fresh reproduction from what is committed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Finding {
    /// A quantity of a run's data differs from its `docs/data/<scenario>.json` beyond its rule.
    Data {
        /// The scenario.
        scenario: String,
        /// The quantity (`summary.…`, `trajectory.…`), both values and the rule.
        difference: Difference,
    },
    /// A committed data file whose scenario is no longer run.
    StaleData {
        /// The file's stem.
        name: String,
    },
    /// A line of `docs/reproduction.md` that would read differently.
    Report(Difference),
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Finding::Data {
                scenario,
                difference,
            } => write!(f, "{scenario}: {difference}"),
            Finding::StaleData { name } => {
                write!(
                    f,
                    "docs/data/{name}.json: no scenario `{name}` is run any more"
                )
            }
            Finding::Report(d) => d.fmt(f),
        }
    }
}

/// The deterministic data of a run kept in `docs/data/<name>.json`: the summary without the
/// wall-clock performance, and the logged trajectory every [`DATA_EVERY_S`].
pub fn data_of(r: &Run) -> Result<Value, ReproduceError> {
    let mut summary = serde_json::to_value(&r.summary).map_err(|source| ReproduceError::Json {
        what: format!("the summary of {}", r.scenario.name),
        source,
    })?;
    if let Some(o) = summary.as_object_mut() {
        o.remove("performance");
    }
    let t = r.logged.col(column!("t_s"));
    let pick: Vec<usize> = (0..t.len())
        .filter(|&i| (t[i] / DATA_EVERY_S - (t[i] / DATA_EVERY_S).round()).abs() < 1e-9)
        .collect();
    let mut traj = serde_json::Map::new();
    for c in DATA_COLUMNS {
        let col = r.logged.col(c);
        traj.insert(
            c.name().into(),
            json!(pick.iter().map(|&i| col[i]).collect::<Vec<_>>()),
        );
    }
    Ok(json!({
        "scenario_file": r.file,
        "sensitivity": r.scenario.sensitivity,
        "summary": summary,
        "trajectory_every_1s": traj,
    }))
}

/// The comparable results of a data file (as [`data_of`] writes it).
fn results_of(data: &Value) -> Result<Results, DataProblem> {
    let sensitivity: Sensitivity =
        serde_json::from_value(data["sensitivity"].clone()).map_err(DataProblem::NoSensitivity)?;
    let traj = data["trajectory_every_1s"]
        .as_object()
        .ok_or(DataProblem::NoTrajectory)?;
    let columns: Vec<(&str, Vec<f64>)> = traj
        .iter()
        .map(|(k, v)| {
            let values = v
                .as_array()
                .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
                .unwrap_or_default();
            (k.as_str(), values)
        })
        .collect();
    let borrowed: Vec<(&str, &[f64])> = columns.iter().map(|(k, v)| (*k, v.as_slice())).collect();
    let summary: Summary =
        serde_json::from_value(data["summary"].clone()).map_err(DataProblem::NotASummary)?;
    // The summary is read through its schema: a file with values the schema does not hold (or
    // without some it holds) is one of another version, and is regenerated rather than read
    // in part.
    let mut again = serde_json::to_value(&summary).map_err(DataProblem::NotASummary)?;
    if let Some(o) = again.as_object_mut() {
        o.remove("performance");
    }
    if again != data["summary"] {
        return Err(DataProblem::OtherVersion);
    }
    Ok(rlv_sim::summary::results(sensitivity, &summary, &borrowed))
}

/// The path of the data file of scenario `name`.
fn data_path(root: &Path, name: &str) -> PathBuf {
    root.join("docs/data").join(format!("{name}.json"))
}

/// Writes `docs/data/<name>.json` for every run; returns the files written.
pub fn write_data(root: &Path, runs: &Runs) -> Result<Vec<PathBuf>, ReproduceError> {
    files::create_dir(&root.join("docs/data"))?;
    runs.iter()
        .map(|r| {
            let path = data_path(root, &r.scenario.name);
            let text = serde_json::to_string_pretty(&data_of(r)?).map_err(|source| {
                ReproduceError::Json {
                    what: format!("the data of {}", r.scenario.name),
                    source,
                }
            })?;
            files::write(&path, text + "\n")?;
            Ok(path)
        })
        .collect()
}

/// Every difference of the runs and the report from what is committed: the data of each run
/// ([`data_differences`]), the committed data files no run writes any more, and the lines of
/// `docs/reproduction.md`.
pub fn differences(root: &Path, runs: &Runs, report: &str) -> Result<Vec<Finding>, ReproduceError> {
    let mut found = data_differences(root, runs)?;
    found.extend(stale_data_files(root, runs)?);
    let old = std::fs::read_to_string(root.join("docs/reproduction.md")).unwrap_or_default();
    found.extend(
        compare_document("docs/reproduction.md", &old, report)
            .into_iter()
            .map(Finding::Report),
    );
    Ok(found)
}

/// Every difference of the data of `runs` from their committed `docs/data/<name>.json`, by the
/// rules of `result-compare`, in run order.
pub fn data_differences<'a>(
    root: &Path,
    runs: impl IntoIterator<Item = &'a Run>,
) -> Result<Vec<Finding>, ReproduceError> {
    let mut found = Vec::new();
    for r in runs {
        let path = data_path(root, &r.scenario.name);
        let old = read_results(&path)?;
        let now = results_of(&data_of(r)?).map_err(|problem| ReproduceError::Data {
            path: path.clone(),
            problem,
        })?;
        found.extend(
            compare(&old, &now)
                .into_iter()
                .map(|difference| Finding::Data {
                    scenario: r.scenario.name.clone(),
                    difference,
                }),
        );
    }
    Ok(found)
}

/// The results of the committed data file `path`.
fn read_results(path: &Path) -> Result<Results, ReproduceError> {
    results_of(&read_data(path)?).map_err(|problem| ReproduceError::Data {
        path: path.to_path_buf(),
        problem,
    })
}

/// The JSON of the data file `path` (as [`data_of`] writes it).
pub(crate) fn read_data(path: &Path) -> Result<Value, ReproduceError> {
    let text = files::read(path)?;
    serde_json::from_str(&text).map_err(|e| ReproduceError::Data {
        path: path.to_path_buf(),
        problem: DataProblem::NotJson(e),
    })
}

/// The committed data files whose scenario is no longer run, by name.
fn stale_data_files(root: &Path, runs: &Runs) -> Result<Vec<Finding>, ReproduceError> {
    let mut stale: Vec<String> = files::list(&root.join("docs/data"), "json")?
        .into_iter()
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .filter(|name| !runs.contains(name))
        .collect();
    stale.sort();
    Ok(stale
        .into_iter()
        .map(|name| Finding::StaleData { name })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A summary as `docs/data` keeps it: the summary of a monitor that saw no sample, without
    /// its performance.
    fn summary_json() -> Value {
        let metrics = rlv_sim::metrics::RlvMetrics::new(40_000, 1e-3, 1e-3, 1.0);
        let mut v = serde_json::to_value(metrics.summary("x")).unwrap();
        v.as_object_mut().unwrap().remove("performance");
        v
    }

    #[test]
    fn a_data_file_reads_back_as_the_results_it_was_written_from() {
        let data = json!({
            "scenario_file": "scenarios/x.ron",
            "sensitivity": "Smooth",
            "summary": summary_json(),
            "trajectory_every_1s": {"t_s": [0.0, 1.0], "alpha_rad": [0.1, 0.2]},
        });
        let r = results_of(&data).unwrap();
        assert_eq!(r.sensitivity(), Sensitivity::Smooth);
        let paths: Vec<&str> = r.items().keys().map(String::as_str).collect();
        for path in [
            "summary.completed",
            "summary.samples",
            "summary.channels.alpha.rms_error_deg.unavailable",
            "trajectory.alpha_rad",
            "trajectory.t_s",
        ] {
            assert!(paths.contains(&path), "{path} in {paths:?}");
        }
        // A summary of another version (a value the schema does not hold) is refused.
        let mut other = data.clone();
        other["summary"]["retired_metric"] = json!(1.0);
        assert!(results_of(&other).is_err());
        let mut moved = data.clone();
        moved["trajectory_every_1s"]["alpha_rad"] = json!([0.1, 0.21]);
        let d = compare(&r, &results_of(&moved).unwrap());
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].path, "trajectory.alpha_rad[1]");
    }

    #[test]
    fn a_data_file_without_a_class_is_refused() {
        let e = results_of(&json!({"summary": {}})).unwrap_err();
        assert!(e.to_string().contains("sensitivity"), "{e}");
    }
}
