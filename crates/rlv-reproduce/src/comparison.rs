//! The committed results (`docs/data/<name>.json`, `docs/reproduction.md`) and the `--check`
//! comparison of a fresh reproduction with them, by the rules of `result-compare`: each
//! quantity with a tolerance that fits it and its scenario's `sensitivity`.

use std::path::Path;

use anyhow::{bail, Context, Result};
use result_compare::{compare, compare_document, Difference, Results, Sensitivity};
use rlv_sim::Summary;
use serde_json::{json, Value};

use super::runs::{Run, Runs};

/// Seconds between the trajectory samples kept in `docs/data/`.
const DATA_EVERY_S: f64 = 1.0;

/// The trajectory columns kept in `docs/data/`.
const DATA_COLUMNS: [&str; 16] = [
    "t_s",
    "alpha_rad",
    "beta_rad",
    "mu_rad",
    "p_radps",
    "q_radps",
    "r_radps",
    "eta1",
    "eta2",
    "eta3",
    "roll_moment_cmd_nm",
    "pitch_moment_cmd_nm",
    "yaw_moment_cmd_nm",
    "d_w_hat1",
    "d_w_hat2",
    "d_w_hat3",
];

/// At most this many differences are shown.
const SHOWN_DIFFERENCES: usize = 40;

/// The deterministic data of a run kept in `docs/data/<name>.json`: the summary without the
/// wall-clock performance, and the logged trajectory every [`DATA_EVERY_S`].
pub fn data_of(r: &Run) -> Result<Value> {
    let mut summary = serde_json::to_value(&r.summary)?;
    if let Some(o) = summary.as_object_mut() {
        o.remove("performance");
    }
    let t = r.logged.col("t_s");
    let pick: Vec<usize> = (0..t.len())
        .filter(|&i| (t[i] / DATA_EVERY_S - (t[i] / DATA_EVERY_S).round()).abs() < 1e-9)
        .collect();
    let mut traj = serde_json::Map::new();
    for c in DATA_COLUMNS {
        let col = r.logged.col(c);
        traj.insert(
            c.into(),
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
fn results_of(data: &Value) -> Result<Results> {
    let sensitivity: Sensitivity = serde_json::from_value(data["sensitivity"].clone())
        .context("the data file names no `sensitivity`")?;
    let traj = data["trajectory_every_1s"]
        .as_object()
        .context("the data file has no `trajectory_every_1s`")?;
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
    let summary: Summary = serde_json::from_value(data["summary"].clone())
        .context("the data file's `summary` is not a run's summary")?;
    // The summary is read through its schema: a file with values the schema does not hold (or
    // without some it holds) is one of another version, and is regenerated rather than read
    // in part.
    let mut again = serde_json::to_value(&summary)?;
    if let Some(o) = again.as_object_mut() {
        o.remove("performance");
    }
    if again != data["summary"] {
        bail!("the data file's `summary` is not one of this version's summaries: run `cargo xtask reproduce`");
    }
    Ok(rlv_sim::summary::results(sensitivity, &summary, &borrowed))
}

/// Writes `docs/data/<name>.json` for every run.
pub fn write_data(root: &Path, runs: &Runs) -> Result<()> {
    let dir = root.join("docs/data");
    std::fs::create_dir_all(&dir)?;
    for (name, r) in &runs.0 {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_string_pretty(&data_of(r)?)? + "\n")
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// Compares the runs and the report with what is committed; fails listing the differences.
pub fn check(root: &Path, runs: &Runs, report: &str) -> Result<()> {
    let shown = differences(root, runs, report)?;
    if !shown.is_empty() {
        bail!(
            "the reproduction differs from what is committed; {} difference(s):\n{}\nrun `cargo xtask reproduce` and review the change",
            shown.len(),
            shown[..shown.len().min(SHOWN_DIFFERENCES)].join("\n")
        );
    }
    println!("the reproduction matches docs/data and docs/reproduction.md");
    Ok(())
}

/// Every difference of the runs and the report from what is committed, one line each
/// (`<scenario>: <path>: committed …, now … (<rule>)`).
pub fn differences(root: &Path, runs: &Runs, report: &str) -> Result<Vec<String>> {
    let dir = root.join("docs/data");
    let mut diffs = Vec::new();
    for (name, r) in &runs.0 {
        let path = dir.join(format!("{name}.json"));
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let old: Value =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        let old = results_of(&old).with_context(|| format!("reading {}", path.display()))?;
        let now = results_of(&data_of(r)?)?;
        diffs.extend(compare(&old, &now).into_iter().map(|d| Difference {
            path: format!("{name}: {}", d.path),
            ..d
        }));
    }
    let mut shown: Vec<String> = diffs.iter().map(ToString::to_string).collect();
    stale_data_files(&dir, runs, &mut shown)?;
    let old = std::fs::read_to_string(root.join("docs/reproduction.md")).unwrap_or_default();
    shown.extend(
        compare_document("docs/reproduction.md", &old, report)
            .iter()
            .map(ToString::to_string),
    );
    Ok(shown)
}

/// A committed data file whose scenario is no longer run is a difference.
fn stale_data_files(dir: &Path, runs: &Runs, diffs: &mut Vec<String>) -> Result<()> {
    let entries = std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))?;
    let mut stale: Vec<String> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .filter(|name| !runs.0.contains_key(name))
        .collect();
    stale.sort();
    diffs.extend(
        stale
            .into_iter()
            .map(|n| format!("docs/data/{n}.json: no scenario `{n}` is run any more")),
    );
    Ok(())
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
