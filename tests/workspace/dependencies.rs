//! The dependency rules between the crates.

use workspace_tests::root;

/// The workspace's packages and their dependencies on each other (every kind: normal, dev and
/// build; a package's dev-dependency on itself, which turns on a feature for its own tests, is
/// left out), from `cargo metadata`.
fn internal_dependencies() -> Vec<(String, Vec<String>)> {
    let meta = super::workspace_metadata();
    let packages = meta["packages"].as_array().expect("packages");
    let names: Vec<&str> = packages.iter().filter_map(|p| p["name"].as_str()).collect();
    packages
        .iter()
        .map(|p| {
            let me = p["name"].as_str().unwrap_or_default();
            let deps = p["dependencies"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|d| d["name"].as_str())
                .filter(|d| names.contains(d) && *d != me)
                .map(String::from)
                .collect();
            (me.to_owned(), deps)
        })
        .collect()
}

/// The crates that know nothing of the vehicle: the contract, the devices, the engine, the
/// blocks, the plotter and the comparison of results with a reference.
const GENERIC: [&str; 8] = [
    "cascade-core",
    "cascade-devices",
    "cascade-sim",
    "sm-observers",
    "sm-filters",
    "st-control",
    "svg-figures",
    "result-compare",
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
    // The contract depends on no other crate of the workspace, the devices only on the contract,
    // the engine only on the contract and the devices.
    let of = |n: &str| {
        deps.iter()
            .find(|(m, _)| m == n)
            .map(|(_, d)| d.clone())
            .unwrap_or_default()
    };
    assert_eq!(of("cascade-core"), Vec::<String>::new());
    assert_eq!(of("cascade-devices"), vec!["cascade-core".to_owned()]);
    let mut engine = of("cascade-sim");
    engine.sort();
    assert_eq!(engine, ["cascade-core", "cascade-devices"]);
}

#[test]
fn every_generic_crate_is_classified() {
    // A new crate under crates/ is either a vehicle crate (rlv-*) or listed in GENERIC, so the
    // dependency rule above covers it.
    for entry in std::fs::read_dir(root().join("crates")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            name.starts_with("rlv-") || GENERIC.contains(&name.as_str()),
            "crates/{name}: name it rlv-* or add it to GENERIC in tests/workspace/dependencies.rs"
        );
    }
}

/// The crates of the command line: argument parsing, error reports for a person, progress bars
/// and signal handling.
const COMMAND_LINE: [&str; 4] = ["clap", "anyhow", "indicatif", "signal-hook"];

/// The packages that may depend on them: the command, and the project's automation (a binary
/// too; conventions: `anyhow` only in binaries and xtask).
const COMMANDS: [&str; 2] = ["rlv-sim-cli", "xtask"];

#[test]
fn only_the_command_depends_on_command_line_crates() {
    let meta = super::workspace_metadata();
    let mut wrong = Vec::new();
    for p in meta["packages"].as_array().expect("packages") {
        let name = p["name"].as_str().unwrap_or_default();
        if COMMANDS.contains(&name) {
            continue;
        }
        for kind in [None, Some("build")] {
            wrong.extend(
                super::dependencies_of(p, kind)
                    .into_iter()
                    .filter(|d| COMMAND_LINE.contains(d))
                    .map(|d| format!("{name} -> {d}")),
            );
        }
    }
    assert!(
        wrong.is_empty(),
        "libraries never see the command line; move these to rlv-sim-cli: {wrong:?}"
    );
}

/// The packages of `cargo tree -p package` (every kind of dependency), one name per line.
fn tree(package: &str) -> Vec<String> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "tree",
            "--offline",
            "--locked",
            "--prefix",
            "none",
            "--format",
            "{p}",
        ])
        .args(["-p", package, "-e", "normal,build,dev"])
        .current_dir(root())
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

#[test]
fn the_scenario_language_needs_no_tables_and_no_threads() {
    let packages = tree("rlv-scenario");
    assert!(
        packages.iter().any(|p| p == "rlv-dynamics"),
        "cargo tree -p rlv-scenario lists its dependencies: {packages:?}"
    );
    let heavy: Vec<&String> = packages
        .iter()
        .filter(|p| p.starts_with("parquet") || p.starts_with("arrow") || p.starts_with("rayon"))
        .collect();
    assert!(
        heavy.is_empty(),
        "rlv-scenario (with its dev-dependencies) compiles {heavy:?}: a user who reads scenarios \
         should not build the campaign's tables or thread pool"
    );
}
