//! The comparison's sensitivity, on the scenarios alone (no ablation, no studies, no report):
//! a last-bit change of the disturbance inputs of every reproduction scenario leaves its data
//! within the rules of `docs/data/`, and a 1 % change of `paper.ron`'s does not.

use rlv_reproduce::{data_differences, scenario_files, Finding, Perturbation};

use crate::common;

/// The data differences of `files` with their disturbance inputs scaled by `factor`.
fn perturbed(files: &[std::path::PathBuf], factor: f64) -> Vec<Finding> {
    let p = Perturbation { factor };
    data_differences(&common::root(), files, Some(p)).unwrap_or_else(|e| panic!("{e}"))
}

fn lines(found: &[Finding]) -> String {
    found
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_scenario_moved_by_1e_12_matches_its_data() {
    let files = scenario_files(&common::root()).unwrap();
    let found = perturbed(&files, 1.0 + 1e-12);
    assert!(
        found.is_empty(),
        "a 1e-12 change of the disturbance inputs differs from docs/data:\n{}",
        lines(&found)
    );
}

#[test]
fn paper_ron_moved_by_1_percent_differs_in_its_summary_and_trajectory() {
    let found = perturbed(&[common::root().join("scenarios/paper.ron")], 1.01);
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
