//! Workspace-level checks: the architecture document describes every crate, and the README's
//! test command is what CI runs.

use workspace_tests::root;

#[test]
fn every_crate_is_described_in_the_architecture_document() {
    let doc = std::fs::read_to_string(root().join("docs/ARCHITECTURE.md"))
        .expect("docs/ARCHITECTURE.md exists");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(root().join("crates")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if !doc.contains(&format!("### `{name}`")) {
            missing.push(name);
        }
    }
    assert!(
        missing.is_empty(),
        "crates without a `### `name`` section in docs/ARCHITECTURE.md: {missing:?}"
    );
}

#[test]
fn ci_runs_the_readme_test_command() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    let marker = "<!-- test-command -->";
    let after = readme
        .split(marker)
        .nth(1)
        .expect("README marks its test command");
    let command = after
        .lines()
        .find(|l| l.trim_start().starts_with("cargo"))
        .expect("a cargo command follows the marker")
        .trim();
    assert!(
        ci.lines().any(|l| l.trim() == command),
        "`.ci/run` must run `{command}` exactly"
    );
}

#[test]
fn generated_docs_are_current_with_the_scenarios() {
    // docs/data holds one file per reproduction scenario; a scenario without one was added
    // without rerunning `cargo xtask reproduce`.
    let mut names = vec!["paper", "paper-literal", "paper-smc", "paper-surfaces"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for e in std::fs::read_dir(root().join("scenarios/gain-study")).unwrap() {
        let p = e.unwrap().path();
        names.push(p.file_stem().unwrap().to_string_lossy().into_owned());
    }
    for n in names {
        assert!(
            root().join(format!("docs/data/{n}.json")).exists(),
            "docs/data/{n}.json is missing: run `cargo xtask reproduce`"
        );
    }
}
