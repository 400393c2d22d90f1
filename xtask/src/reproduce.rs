//! `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures, the
//! data and the report; with `--check`, rerun and compare with what is committed.
//!
//! - [`runs`] loads the scenarios and runs each one once.
//! - [`ablation`] runs every combination of the literal readings of the printed laws.
//! - [`report`] writes `docs/reproduction.md`, the template filled with computed values
//!   (by [`template`]).
//! - [`figures`] draws `docs/figures/`.
//! - [`comparison`] writes `docs/data/` and makes the `--check` diff.

use std::path::Path;

use anyhow::{Context, Result};

mod ablation;
mod comparison;
mod figures;
mod report;
mod runs;
mod template;

/// Runs the reproduction; writes `docs/` and `out/reproduction/`, or with `check` compares
/// with the committed `docs/data/` and `docs/reproduction.md`.
pub fn run(root: &Path, check: bool) -> Result<()> {
    let out_dir = root.join("out/reproduction");
    let runs = runs::run_all(root, (!check).then_some(out_dir.as_path()))?;
    let ablation = ablation::run(&runs)?;
    let report = report::render(&runs, &ablation)?;
    if check {
        return comparison::check(root, &runs, &report);
    }
    comparison::write_data(root, &runs)?;
    let report_path = root.join("docs/reproduction.md");
    std::fs::write(&report_path, report)
        .with_context(|| format!("writing {}", report_path.display()))?;
    figures::write(root, &runs)?;
    println!(
        "wrote docs/reproduction.md, docs/figures/*.svg, docs/data/*.json and out/reproduction/*/"
    );
    Ok(())
}
