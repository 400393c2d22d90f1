//! The comparison's sensitivity: a last-bit change of every input of every reproduction
//! scenario at once leaves the whole check (data, studies, report) passing, and a 1 % change
//! of `paper.ron`'s disturbances fails its data.

use rlv_reproduce::{data_differences, Finding, Options, Perturbation};

use crate::common;

/// The data differences of `files` run with the perturbation `p`.
fn perturbed(files: &[std::path::PathBuf], p: Perturbation) -> Vec<Finding> {
    data_differences(&common::root(), files, Some(p)).unwrap_or_else(|e| panic!("{e}"))
}

fn lines(found: &[Finding]) -> String {
    found
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("\n")
}

/// The whole check (every scenario's data, the studies and every line of the report) holds
/// when every real input of every scenario moves by 1e-12 at once.
#[test]
fn the_whole_check_holds_when_every_input_moves_by_1e_12() {
    let root = common::root();
    let options = Options {
        perturbation: Some(Perturbation::every_input(1.0 + 1e-12)),
        trajectories: None,
    };
    let found = rlv_reproduce::run(&root, &options, &mut |_| {})
        .and_then(|r| r.differences(&root))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        found.is_empty(),
        "a 1e-12 change of every input differs from docs/:\n{}",
        lines(&found)
    );
}

#[test]
fn paper_ron_moved_by_1_percent_differs_in_its_summary_and_trajectory() {
    let paper = [common::root().join("scenarios/paper.ron")];
    let found = perturbed(&paper, Perturbation::disturbances(1.01));
    for what in ["summary.", "trajectory."] {
        let hit = found.iter().any(|f| {
            matches!(f, Finding::Data { scenario, difference }
                if scenario == "paper" && difference.path.starts_with(what))
        });
        assert!(
            hit,
            "a 1 % change of the disturbances passed paper.ron's {what}*:\n{}",
            lines(&found)
        );
    }
}
