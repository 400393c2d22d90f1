//! The committed results (`docs/data/<name>.json`, `docs/reproduction.md`) and the `--check`
//! comparison of a fresh reproduction with them.

use std::path::Path;

use anyhow::{bail, Context, Result};
use serde_json::{json, Value};

use super::runs::{Run, Runs};

/// Relative tolerance of `--check` (plus [`CHECK_ATOL`] absolute).
pub const CHECK_RTOL: f64 = 1e-6;

/// Absolute tolerance of `--check`.
const CHECK_ATOL: f64 = 1e-12;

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
    Ok(json!({ "scenario_file": r.file, "summary": summary, "trajectory_every_1s": traj }))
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
    let dir = root.join("docs/data");
    let mut diffs = Vec::new();
    for (name, r) in &runs.0 {
        let path = dir.join(format!("{name}.json"));
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let old: Value =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        compare(name, &old, &data_of(r)?, &mut diffs);
    }
    stale_data_files(&dir, runs, &mut diffs)?;
    let old = std::fs::read_to_string(root.join("docs/reproduction.md")).unwrap_or_default();
    compare_lines("docs/reproduction.md", &old, report, &mut diffs);
    if !diffs.is_empty() {
        bail!(
            "the reproduction differs from what is committed (relative tolerance {CHECK_RTOL:e}); {} difference(s):\n{}\nrun `cargo xtask reproduce` and review the change",
            diffs.len(),
            diffs[..diffs.len().min(SHOWN_DIFFERENCES)].join("\n")
        );
    }
    println!("the reproduction matches docs/data and docs/reproduction.md");
    Ok(())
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

/// Numbers within the tolerance; everything else exactly.
fn compare(path: &str, old: &Value, new: &Value, diffs: &mut Vec<String>) {
    match (old, new) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if !((a - b).abs() <= CHECK_RTOL * a.abs().max(b.abs()) + CHECK_ATOL) {
                diffs.push(format!("{path}: committed {a:e}, now {b:e}"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                match b.get(k) {
                    Some(vb) => compare(&format!("{path}.{k}"), va, vb, diffs),
                    None => diffs.push(format!("{path}.{k}: missing now")),
                }
            }
            for k in b.keys().filter(|k| !a.contains_key(*k)) {
                diffs.push(format!("{path}.{k}: new"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), va, vb, diffs);
            }
        }
        (a, b) if a == b => {}
        (a, b) => diffs.push(format!("{path}: committed {a}, now {b}")),
    }
}

/// Line by line, exactly.
fn compare_lines(name: &str, old: &str, new: &str, diffs: &mut Vec<String>) {
    for (i, (a, b)) in old.lines().zip(new.lines()).enumerate() {
        if a != b {
            diffs.push(format!(
                "{name} line {}:\n    committed: {a}\n    now:       {b}",
                i + 1
            ));
        }
    }
    if old.lines().count() != new.lines().count() {
        diffs.push(format!("{name}: the number of lines changed"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diffs(old: Value, new: Value) -> Vec<String> {
        let mut d = Vec::new();
        compare("x", &old, &new, &mut d);
        d
    }

    #[test]
    fn numbers_within_the_tolerance_match() {
        assert!(diffs(json!(1.0), json!(1.0 + 0.5e-6)).is_empty());
        assert!(diffs(json!(0.0), json!(1e-13)).is_empty());
        assert!(diffs(json!({"a": [1.0, 2.0]}), json!({"a": [1.0, 2.0]})).is_empty());
    }

    #[test]
    fn differences_are_named_by_their_path() {
        assert_eq!(
            diffs(json!({"a": [1.0, 2.0]}), json!({"a": [1.0, 2.1]})),
            ["x.a[1]: committed 2e0, now 2.1e0"]
        );
        assert_eq!(diffs(json!({"a": 1}), json!({})), ["x.a: missing now"]);
        assert_eq!(diffs(json!({}), json!({"b": 1})), ["x.b: new"]);
        assert_eq!(
            diffs(json!("run stopped"), json!(null)),
            ["x: committed \"run stopped\", now null"]
        );
        assert_eq!(diffs(json!([1.0]), json!([1.0, 2.0])).len(), 1);
    }

    #[test]
    fn report_lines_are_compared_exactly() {
        let mut d = Vec::new();
        compare_lines("r.md", "a\nb\n", "a\nc\n", &mut d);
        assert_eq!(d, ["r.md line 2:\n    committed: b\n    now:       c"]);
        d.clear();
        compare_lines("r.md", "a\n", "a\nb\n", &mut d);
        assert_eq!(d, ["r.md: the number of lines changed"]);
    }
}
