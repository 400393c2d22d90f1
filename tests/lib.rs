//! Helpers for the workspace-level tests: load and run a scenario by name, and round numbers
//! for snapshots (insta compares text exactly, so floats are rounded first).

use std::path::{Path, PathBuf};

use rlv_sim::metrics::Summary;
use rlv_sim::output::MemoryRecorder;
use rlv_sim::{run_scenario, Scenario};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// Loads `scenarios/<name>.ron`.
pub fn scenario(name: &str) -> Scenario {
    let path = root().join("scenarios").join(format!("{name}.ron"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A run's summary and its decimated rows.
pub struct Traced {
    /// Summary at the full sample rate.
    pub summary: Summary,
    /// Decimated rows, each in `rlv_sim::output::COLUMNS` order.
    pub rows: Vec<[f64; rlv_sim::output::COLUMNS.len()]>,
}

/// Runs a scenario (optionally shortened) and keeps its decimated rows.
pub fn run(s: &Scenario) -> Traced {
    let b = s
        .build(&s.name, &root().join("scenarios"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut rec = MemoryRecorder::new(&b.plant);
    let r = run_scenario(s, &b, &mut rec);
    Traced {
        summary: r.summary,
        rows: rec.rows.iter().map(|row| row.values()).collect(),
    }
}

/// `x` rounded to `digits` significant figures, as text.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    format!("{:.*e}", digits - 1, x)
}

/// A compact, rounded text of a summary (4 significant figures; wall time left out).
pub fn summary_text(s: &Summary) -> String {
    let mut v = serde_json::to_value(s).expect("summary serializes");
    v.as_object_mut().map(|o| o.remove("performance"));
    round_json(&v, 4)
}

fn round_json(v: &serde_json::Value, digits: usize) -> String {
    use serde_json::Value;
    match v {
        Value::Number(n) => sig(n.as_f64().unwrap_or(f64::NAN), digits),
        Value::Array(a) => format!(
            "[{}]",
            a.iter()
                .map(|x| round_json(x, digits))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Value::Object(o) => o
            .iter()
            .map(|(k, x)| match x {
                Value::Object(_) => format!("{k}:\n{}", indent(&round_json(x, digits))),
                Value::Array(a) if a.iter().any(|e| e.is_object()) => format!(
                    "{k}:\n{}",
                    a.iter()
                        .map(|e| indent(&round_json(e, digits)))
                        .collect::<Vec<_>>()
                        .join("\n  --\n")
                ),
                _ => format!("{k}: {}", round_json(x, digits)),
            })
            .collect::<Vec<_>>()
            .join("\n"),
        other => other.to_string(),
    }
}

fn indent(s: &str) -> String {
    s.lines()
        .map(|l| format!("  {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Selected columns every `every_s` seconds, rounded to 4 significant figures.
pub fn trajectory_text(t: &Traced, columns: &[&str], every_s: f64) -> String {
    let cols = rlv_sim::output::COLUMNS;
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            cols.iter()
                .position(|x| x == c)
                .unwrap_or_else(|| panic!("no column {c}"))
        })
        .collect();
    let mut out = columns.join(" ") + "\n";
    for r in &t.rows {
        let q = r[0] / every_s;
        if (q - q.round()).abs() < 1e-9 {
            out += &idx
                .iter()
                .map(|&i| sig(r[i], 4))
                .collect::<Vec<_>>()
                .join(" ");
            out.push('\n');
        }
    }
    out
}
