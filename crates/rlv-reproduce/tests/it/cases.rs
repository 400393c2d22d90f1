//! The scenarios the reproduction reads by name are resolved before anything runs: a checkout
//! without one fails with the error that names it, and no scenario has run.

use std::path::{Path, PathBuf};

use rlv_reproduce::{Options, ReproduceError};

use crate::common;

/// A copy of the checkout's `scenarios/` (the reproduction's files) in a fresh folder,
/// without `left_out`.
fn scenarios_without(left_out: &str) -> PathBuf {
    let root = std::env::temp_dir().join(format!(
        "rlv-reproduce-without-{}-{}",
        left_out.replace('/', "-"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&root);
    for folder in ["", "gain-study", "realistic"] {
        let from = common::root().join("scenarios").join(folder);
        let to = root.join("scenarios").join(folder);
        std::fs::create_dir_all(&to).unwrap();
        for entry in std::fs::read_dir(&from).unwrap() {
            let path = entry.unwrap().path();
            let name = Path::new(folder).join(path.file_name().unwrap());
            if path.extension().is_some_and(|e| e == "ron") && name != Path::new(left_out) {
                std::fs::copy(&path, to.join(path.file_name().unwrap())).unwrap();
            }
        }
    }
    root
}

#[test]
fn a_missing_scenario_is_one_error_before_any_run() {
    let root = scenarios_without("gain-study/attitude-explicit.ron");
    let mut ran = Vec::new();
    let result = rlv_reproduce::run(&root, &Options::default(), &mut |p| {
        ran.push(p.to_string());
    });
    std::fs::remove_dir_all(&root).unwrap();
    match result {
        Err(e @ ReproduceError::MissingScenario { name, .. }) => {
            assert_eq!(name, "attitude-explicit");
            let message = e.to_string();
            assert!(
                message.contains(
                    "needs scenarios/gain-study/attitude-explicit.ron (scenario `attitude-explicit`)"
                ),
                "{message}"
            );
        }
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("the reproduction ran without attitude-explicit.ron"),
    }
    assert!(ran.is_empty(), "scenarios ran first: {ran:?}");
}
