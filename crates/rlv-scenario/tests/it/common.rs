//! Helpers shared by this crate's integration tests.

use std::path::{Path, PathBuf};

pub use cascade_core::fmt::chain;

/// The workspace's `scenarios/` folder.
pub fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// The text of `scenarios/paper.ron`.
pub fn paper() -> String {
    std::fs::read_to_string(scenarios().join("paper.ron")).unwrap()
}

/// Every scenario file under `dir` (campaign files, under `campaigns/`, left out), sorted.
pub fn ron_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "campaigns") {
                out.extend(ron_files(&p));
            }
        } else if p.extension().is_some_and(|e| e == "ron") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// Line and column (1-based, in characters) of byte `offset`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, column)
}

/// A temporary folder of this test process for files that must be read from disk.
pub fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rlv-scenario-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The commands of paper.ron, which the profiles of the command tests replace.
const PAPER_COMMANDS: &str =
    "commands: Sine(mean_deg: (5.0, 0.0, -5.0), amplitude_deg: (1.0, 1.0, 2.0), period_s: 20.0),";

/// The text of paper.ron with `commands: COMMANDS,` instead of its sine.
pub fn with_commands(commands: &str) -> String {
    let paper = paper();
    assert!(
        paper.contains(PAPER_COMMANDS),
        "paper.ron has no `{PAPER_COMMANDS}`"
    );
    paper.replacen(PAPER_COMMANDS, &format!("commands: {commands},"), 1)
}

/// A fresh folder for one call, under the target directory: named after `test` and numbered,
/// so that tests running in parallel with the same name never share one (one test's scenario
/// file would replace another's).
pub fn commands_folder(test: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("commands-{test}-{n}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// paper.ron with `commands`, written as `x.ron` in `dir` (beside any table file there),
/// loaded and built.
pub fn build_with_commands(
    dir: &Path,
    commands: &str,
) -> Result<rlv_scenario::Built, rlv_scenario::ScenarioError> {
    let p = dir.join("x.ron");
    std::fs::write(&p, with_commands(commands)).unwrap();
    rlv_scenario::Scenario::load_and_build(&p)
}
