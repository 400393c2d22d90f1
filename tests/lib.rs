//! Helpers for the workspace-level tests: load and run a scenario by name, and the snapshots of
//! its results, compared by the rules of `result-compare` (the same as
//! `cargo xtask reproduce --check`) rather than as text.

use std::path::{Path, PathBuf};

use result_compare::{compare, Difference, Results};
use rlv_output::{MemoryRecorder, COLUMNS};
use rlv_sim::summary::Summary;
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
    /// Decimated rows, each in `rlv_output::COLUMNS` order.
    pub rows: Vec<[f64; rlv_output::COLUMNS.len()]>,
}

/// Runs a scenario (optionally shortened) and keeps its decimated rows.
pub fn run(s: &Scenario) -> Traced {
    let b = s
        .build(&s.name, &root().join("scenarios"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut rec = MemoryRecorder::new(&b.plant);
    let r = run_scenario(&b, &mut rec);
    Traced {
        summary: r.summary,
        rows: rec.rows.iter().map(|row| row.values()).collect(),
    }
}

/// The results of a run as the snapshots keep them: the summary and `columns` of the logged
/// rows every `every_s` seconds, taken with the scenario's sensitivity class.
pub fn results(s: &Scenario, t: &Traced, columns: &[&str], every_s: f64) -> Results {
    let picked: Vec<&[f64; COLUMNS.len()]> = t
        .rows
        .iter()
        .filter(|r| {
            let q = r[0] / every_s;
            (q - q.round()).abs() < 1e-9
        })
        .collect();
    let data: Vec<(&str, Vec<f64>)> = columns
        .iter()
        .map(|c| {
            let i = COLUMNS
                .iter()
                .position(|x| x == c)
                .unwrap_or_else(|| panic!("no trajectory column {c}"));
            (*c, picked.iter().map(|r| r[i]).collect())
        })
        .collect();
    let borrowed: Vec<(&str, &[f64])> = data.iter().map(|(c, v)| (*c, v.as_slice())).collect();
    rlv_sim::summary::results(s.sensitivity, &t.summary, &borrowed)
}

/// The text of the committed insta snapshot `tests/snapshots/<test file>__<name>.snap` (the
/// part after its header), if there is one.
pub fn committed_snapshot(test_file: &str, name: &str) -> Option<String> {
    let path = root()
        .join("tests/snapshots")
        .join(format!("{test_file}__{name}.snap"));
    let text = std::fs::read_to_string(path).ok()?;
    let body = text.strip_prefix("---\n")?.split_once("\n---\n")?.1;
    Some(body.to_owned())
}

/// What `now` differs in from the committed snapshot (a snapshot that is missing or cannot be
/// read differs in everything).
pub fn snapshot_differences(test_file: &str, name: &str, now: &Results) -> Vec<Difference> {
    let committed = committed_snapshot(test_file, name)
        .and_then(|t| Results::parse(&t, rlv_sim::summary::quantity).ok());
    match committed {
        Some(c) => compare(&c, now),
        None => vec![Difference {
            path: name.to_owned(),
            committed: "no readable snapshot".into(),
            now: format!("{} quantities", now.items().len()),
            rule: "a committed snapshot".into(),
        }],
    }
}

/// The text to hand to `insta::assert_snapshot!`: the committed snapshot where `now` agrees
/// with it by the comparison's rules (so insta passes), and otherwise `now`'s own text (so insta
/// fails, shows the change, and `INSTA_UPDATE=always` writes it), after printing each
/// difference.
pub fn snapshot_text(test_file: &str, name: &str, now: &Results) -> String {
    let differences = snapshot_differences(test_file, name, now);
    match committed_snapshot(test_file, name) {
        Some(committed) if differences.is_empty() => committed,
        _ => {
            for d in &differences {
                eprintln!("{name}: {d}");
            }
            now.to_text()
        }
    }
}
