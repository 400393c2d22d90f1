//! Workspace-level checks: the dependency rules between crates hold, the architecture document
//! describes every crate, and the README's test command is what CI runs.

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

/// The workspace's packages and their dependencies on each other (every kind: normal, dev and
/// build), from `cargo metadata`.
fn internal_dependencies() -> Vec<(String, Vec<String>)> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata is JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let names: Vec<&str> = packages.iter().filter_map(|p| p["name"].as_str()).collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|d| d["name"].as_str())
                .filter(|d| names.contains(d))
                .map(String::from)
                .collect();
            (p["name"].as_str().unwrap_or_default().to_owned(), deps)
        })
        .collect()
}

/// The crates that know nothing of the vehicle: the contract, the engine and the blocks.
const GENERIC: [&str; 5] = [
    "cascade-core",
    "cascade-sim",
    "sm-observers",
    "sm-filters",
    "st-control",
];

#[test]
fn generic_crates_do_not_depend_on_vehicle_crates() {
    let deps = internal_dependencies();
    for g in GENERIC {
        assert!(
            deps.iter().any(|(n, _)| n == g),
            "{g} is a workspace package"
        );
    }
    let mut wrong = Vec::new();
    for (name, on) in &deps {
        if GENERIC.contains(&name.as_str()) {
            wrong.extend(
                on.iter()
                    .filter(|d| d.starts_with("rlv-"))
                    .map(|d| format!("{name} -> {d}")),
            );
        }
    }
    assert!(
        wrong.is_empty(),
        "generic crates depending on vehicle crates: {wrong:?}"
    );
    // The contract depends on no other crate of the workspace, the engine only on the contract.
    let of = |n: &str| {
        deps.iter()
            .find(|(m, _)| m == n)
            .map(|(_, d)| d.clone())
            .unwrap_or_default()
    };
    assert_eq!(of("cascade-core"), Vec::<String>::new());
    assert_eq!(of("cascade-sim"), vec!["cascade-core".to_owned()]);
}

#[test]
fn every_generic_crate_is_classified() {
    // A new crate under crates/ is either a vehicle crate (rlv-*) or listed in GENERIC, so the
    // dependency rule above covers it.
    for entry in std::fs::read_dir(root().join("crates")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            name.starts_with("rlv-") || GENERIC.contains(&name.as_str()),
            "crates/{name}: name it rlv-* or add it to GENERIC in tests/workspace.rs"
        );
    }
}
