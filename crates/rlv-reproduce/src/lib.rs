//! The reproduction of Yang et al. (IJCAS 2022), Section 4, as a library: run the reproduction
//! scenarios of a checkout's `scenarios/`, evaluate the paper's claims, write the figures, the
//! data and the report, or compare a new run with what is committed (`cargo xtask reproduce
//! [--check]` and the Python package's `rlvsim.reproduction_check` are thin wrappers).
//!
//! - [`claims`] evaluates each of the paper's claims on the runs, with a verdict.
//! - [`runs`] loads the scenarios and runs each one once.
//! - [`ablation`] runs every combination of the literal readings of the printed laws.
//! - [`realistic`] runs the sample-time study and compares the realistic runs with their
//!   ideal counterparts.
//! - [`report`] writes `docs/reproduction.md`, the template filled with computed values
//!   (by [`template`]).
//! - [`figures`] draws `docs/figures/`.
//! - [`comparison`] writes `docs/data/` and makes the `--check` diff.

use std::path::Path;

use anyhow::{Context, Result};

mod ablation;
pub mod claims;
mod comparison;
mod figures;
mod realistic;
mod report;
mod runs;
mod template;

pub use figures::README_PNG;

/// Runs the reproduction; writes `docs/` and `out/reproduction/`, or with `check` compares
/// with the committed `docs/data/` and `docs/reproduction.md`.
pub fn run(root: &Path, check: bool) -> Result<()> {
    let out_dir = root.join("out/reproduction");
    let runs = runs::run_all(root, (!check).then_some(out_dir.as_path()), None)?;
    let ablation = ablation::run(&runs)?;
    let realistic = realistic::run(&runs)?;
    let report = report::render(&runs, &ablation, &realistic)?;
    if check {
        return comparison::check(root, &runs, &report);
    }
    comparison::write_data(root, &runs)?;
    let report_path = root.join("docs/reproduction.md");
    std::fs::write(&report_path, report)
        .with_context(|| format!("writing {}", report_path.display()))?;
    figures::write(root, &runs)?;
    realistic::write_figures(root, &runs, &realistic)?;
    println!(
        "wrote docs/reproduction.md, docs/figures/*.svg, docs/data/*.json and out/reproduction/*/"
    );
    Ok(())
}

/// The root of the checkout this crate is in (its tests run the checkout's scenarios).
#[cfg(test)]
fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The differences `--check` finds with the disturbance inputs of the scenarios
/// `perturbation` names scaled: the test that the comparison holds under a last-bit change and
/// fails under a real one.
#[cfg(test)]
fn check_perturbed(root: &Path, perturbation: &runs::Perturbation) -> Result<Vec<String>> {
    let runs = runs::run_all(root, None, Some(perturbation))?;
    let ablation = ablation::run(&runs)?;
    let realistic = realistic::run(&runs)?;
    let report = report::render(&runs, &ablation, &realistic)?;
    comparison::differences(root, &runs, &report)
}

#[cfg(test)]
mod tests {
    use super::runs::Perturbation;
    use super::*;

    fn perturbed(factor: f64) -> Vec<String> {
        let p = Perturbation { factor, only: None };
        check_perturbed(&crate::root(), &p).unwrap_or_else(|e| panic!("{e:#}"))
    }

    #[test]
    fn check_holds_when_every_scenario_moves_by_1e_12() {
        let d = perturbed(1.0 + 1e-12);
        assert!(
            d.is_empty(),
            "a 1e-12 change of the disturbance inputs failed --check:\n{}",
            d.join("\n")
        );
    }

    #[test]
    fn check_fails_when_the_disturbances_move_by_1_percent() {
        let d = perturbed(1.01);
        for what in ["summary.", "trajectory."] {
            let prefix = format!("paper: {what}");
            assert!(
                d.iter().any(|l| l.starts_with(&prefix)),
                "a 1 % change of the disturbances passed paper.ron's {what}*:\n{}",
                d.join("\n")
            );
        }
    }
}
