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

#[test]
fn every_shipped_campaign_has_its_committed_report() {
    // `cargo xtask campaigns` publishes one folder per campaign of scenarios/campaigns/ and
    // links it from the README; `--check` (in CI) reruns the rows of each folder.
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let xtask = std::fs::read_to_string(root().join("xtask/src/campaigns.rs")).unwrap();
    let mut count = 0;
    for e in std::fs::read_dir(root().join("scenarios/campaigns")).unwrap() {
        let p = e.unwrap().path();
        let n = p.file_stem().unwrap().to_string_lossy().into_owned();
        for f in ["report.md", "rows.csv", "manifest.json", "cost.md"] {
            assert!(
                root().join(format!("docs/campaigns/{n}/{f}")).exists(),
                "docs/campaigns/{n}/{f} is missing: add `{n}` to CAMPAIGNS in xtask/src/campaigns.rs and run `cargo xtask campaigns`"
            );
        }
        assert!(
            readme.contains(&format!("(docs/campaigns/{n}/report.md)")),
            "the README's campaign summary does not link docs/campaigns/{n}/report.md: run `cargo xtask campaigns`"
        );
        assert!(
            xtask.contains(&format!("\"{n}\"")),
            "`{n}` is not in CAMPAIGNS of xtask/src/campaigns.rs"
        );
        count += 1;
    }
    assert!(count >= 2, "scenarios/campaigns/ holds {count} campaigns");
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

/// The crates that know nothing of the vehicle: the contract, the devices, the engine, the
/// blocks and the plotter.
const GENERIC: [&str; 7] = [
    "cascade-core",
    "cascade-devices",
    "cascade-sim",
    "sm-observers",
    "sm-filters",
    "st-control",
    "svg-figures",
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
            "crates/{name}: name it rlv-* or add it to GENERIC in tests/workspace.rs"
        );
    }
}

/// `cargo metadata` with every dependency of the lock file, for every platform (cargo fetches
/// the packages a build for this platform did not need).
fn full_metadata() -> serde_json::Value {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata --locked failed (is Cargo.lock current?): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("metadata is JSON")
}

/// A `rust-version` such as "1.89" or "1.85.0" as comparable numbers ("1.89" == "1.89.0").
fn rust_version(v: &str) -> [u64; 3] {
    let mut parts = [0; 3];
    for (slot, p) in parts.iter_mut().zip(v.split('.')) {
        *slot = p
            .parse()
            .unwrap_or_else(|_| panic!("rust-version {v:?} is not a version"));
    }
    parts
}

/// The ids of the workspace packages that are published (`publish` not set to false).
fn published(meta: &serde_json::Value) -> Vec<&str> {
    let members = meta["workspace_members"]
        .as_array()
        .expect("workspace_members");
    meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .filter(|p| members.contains(&p["id"]) && p["publish"] != serde_json::json!([]))
        .filter_map(|p| p["id"].as_str())
        .collect()
}

/// Every package that building or testing the published crates compiles: their direct
/// dependencies of every kind (normal, build, dev), and the normal and build dependencies of
/// those, transitively, from the lock file's resolve graph.
fn used_by_published(meta: &serde_json::Value) -> std::collections::BTreeSet<String> {
    let nodes = meta["resolve"]["nodes"].as_array().expect("resolve nodes");
    let node = |id: &str| {
        nodes
            .iter()
            .find(|n| n["id"] == id)
            .expect("node of a package")
    };
    let builds = |d: &serde_json::Value| {
        d["dep_kinds"]
            .as_array()
            .into_iter()
            .flatten()
            .any(|k| k["kind"].is_null() || k["kind"] == "build")
    };
    let mut stack: Vec<String> = Vec::new();
    for id in published(meta) {
        let deps = node(id)["deps"].as_array().into_iter().flatten();
        stack.extend(deps.filter_map(|d| d["pkg"].as_str()).map(String::from));
    }
    let mut seen = std::collections::BTreeSet::new();
    while let Some(id) = stack.pop() {
        if !seen.insert(id.clone()) {
            continue;
        }
        let deps = node(&id)["deps"].as_array().into_iter().flatten();
        stack.extend(
            deps.filter(|d| builds(d))
                .filter_map(|d| d["pkg"].as_str())
                .map(String::from),
        );
    }
    seen
}

/// The stated MSRV is the oldest Rust the dependencies accept: it equals the highest
/// `rust-version` that any dependency used by the published crates declares. A dependency
/// update that raises it fails here, and the workspace's `rust-version` (and the README and
/// CHANGELOG) must follow.
#[test]
fn the_stated_msrv_is_the_highest_rust_version_of_the_dependencies() {
    let meta = full_metadata();
    let packages = meta["packages"].as_array().expect("packages");
    let members = meta["workspace_members"].as_array().expect("members");
    let version_of = |p: &serde_json::Value| p["rust_version"].as_str().map(rust_version);
    let stated: Vec<_> = packages
        .iter()
        .filter(|p| members.contains(&p["id"]))
        .map(|p| (p["name"].as_str().unwrap_or_default(), version_of(p)))
        .collect();
    let msrv = stated[0].1.expect("the workspace states a rust-version");
    assert!(
        stated.iter().all(|(_, v)| *v == Some(msrv)),
        "every package inherits the workspace's rust-version: {stated:?}"
    );
    let used = used_by_published(&meta);
    let (highest, by) = packages
        .iter()
        .filter(|p| used.contains(p["id"].as_str().unwrap_or_default()))
        .filter(|p| !members.contains(&p["id"]))
        .filter_map(|p| Some((version_of(p)?, p["name"].as_str()?)))
        .max()
        .expect("dependencies state a rust-version");
    let dotted = |v: [u64; 3]| format!("{}.{}.{}", v[0], v[1], v[2]);
    assert_eq!(
        dotted(msrv),
        dotted(highest),
        "the workspace states rust-version {}, but the highest rust-version among the \
         dependencies is {} (from `{by}`): set [workspace.package] rust-version to it and \
         update README.md and CHANGELOG.md",
        dotted(msrv),
        dotted(highest)
    );
}

#[test]
fn the_msrv_computation_sees_the_dependencies() {
    // The graph walk must reach deep dependencies (nalgebra's simba, through nalgebra) and the
    // dev-dependencies of the published crates (proptest), and leave out what only xtask uses.
    let meta = full_metadata();
    let used = used_by_published(&meta);
    let name_of = |id: &String| {
        meta["packages"]
            .as_array()
            .and_then(|ps| ps.iter().find(|p| p["id"] == id.as_str()))
            .and_then(|p| p["name"].as_str())
            .unwrap_or_default()
            .to_owned()
    };
    let names: Vec<String> = used.iter().map(name_of).collect();
    for expected in ["nalgebra", "simba", "proptest", "thiserror"] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} in {names:?}"
        );
    }
    for unexpected in ["resvg", "dejavu"] {
        assert!(
            !names.iter().any(|n| n == unexpected),
            "{unexpected} is only xtask's"
        );
    }
    assert!(rust_version("1.89") == rust_version("1.89.0"));
    assert!(rust_version("1.9") < rust_version("1.89"));
}

/// Category slugs of crates.io that the packages may use (a subset of crates.io's list).
const CATEGORIES: [&str; 8] = [
    "aerospace",
    "aerospace::simulation",
    "command-line-utilities",
    "mathematics",
    "science",
    "science::robotics",
    "simulation",
    "visualization",
];

#[test]
fn every_published_crate_has_complete_package_metadata() {
    let meta = full_metadata();
    let ids = published(&meta);
    assert_eq!(ids.len(), 10, "the ten crates under crates/ are published");
    let mut problems = Vec::new();
    for p in meta["packages"].as_array().expect("packages") {
        if !ids.contains(&p["id"].as_str().unwrap_or_default()) {
            continue;
        }
        let name = p["name"].as_str().unwrap_or_default();
        let mut problem = |what: &str| problems.push(format!("{name}: {what}"));
        for field in [
            "description",
            "license",
            "repository",
            "readme",
            "rust_version",
        ] {
            if !p[field].is_string() {
                problem(&format!("no {field}"));
            }
        }
        let keywords = p["keywords"].as_array().map_or(0, Vec::len);
        if !(1..=5).contains(&keywords) {
            problem("1 to 5 keywords");
        }
        let categories = p["categories"].as_array().cloned().unwrap_or_default();
        if categories.is_empty()
            || categories
                .iter()
                .any(|c| !CATEGORIES.iter().any(|k| c == k))
        {
            problem(&format!(
                "categories {categories:?} must be among {CATEGORIES:?}"
            ));
        }
        let manifest = std::path::Path::new(p["manifest_path"].as_str().unwrap_or_default());
        if !manifest.with_file_name("README.md").exists() {
            problem("no README.md next to Cargo.toml");
        }
        // A path dependency without a version cannot be published (dev-dependencies would be
        // dropped silently).
        for d in p["dependencies"].as_array().into_iter().flatten() {
            if d["path"].is_string() && d["req"] == "*" {
                problem(&format!(
                    "dependency {} has a path but no version",
                    d["name"]
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn the_outside_example_depends_on_packages_not_on_the_workspace() {
    let root_manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    assert!(
        root_manifest.contains("exclude = [\"examples\"]"),
        "the root Cargo.toml excludes examples/ from the workspace"
    );
    let dir = root().join("examples/outside-plant");
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    let code: Vec<&str> = manifest
        .lines()
        .map(|l| l.split('#').next().unwrap_or_default())
        .collect();
    assert!(
        !code
            .iter()
            .any(|l| l.contains("path") || l.contains("workspace")),
        "examples/outside-plant/Cargo.toml names its dependencies as crates.io requirements"
    );
    let lock = std::fs::read_to_string(dir.join("Cargo.lock"))
        .expect("examples/outside-plant has its own Cargo.lock");
    for c in [
        "cascade-core",
        "cascade-sim",
        "sm-observers",
        "sm-filters",
        "st-control",
    ] {
        assert!(
            code.iter().any(|l| l.starts_with(&format!("{c} = \"0.1"))),
            "the outside example depends on {c}"
        );
        assert!(lock.contains(&format!("name = \"{c}\"")), "{c} is locked");
    }
    for vehicle in ["rlv-aero", "rlv-dynamics", "rlv-sim"] {
        assert!(
            !lock.contains(vehicle),
            "the outside example needs no {vehicle}"
        );
    }
}

/// Every package of a `cargo tree` (name, version and features, one line each) outside the
/// workspace.
fn dependency_features(args: &[&str]) -> std::collections::BTreeMap<String, String> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "tree",
            "--offline",
            "--locked",
            "--prefix",
            "none",
            "--no-dedupe",
        ])
        .args(["--format", "{p}|{f}"])
        .args(args)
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
        // Workspace packages carry their path: they are built again anyway (another profile).
        .filter(|l| !l.contains('(') && !l.trim().is_empty())
        .filter_map(|l| l.split_once('|'))
        .map(|(p, f)| (p.trim().to_owned(), f.trim().to_owned()))
        .collect()
}

/// The packages of build `a` that build `b` compiles with other features, one line each.
fn feature_differences(
    (a, a_name): (&std::collections::BTreeMap<String, String>, &str),
    (b, b_name): (&std::collections::BTreeMap<String, String>, &str),
) -> Vec<String> {
    a.iter()
        .filter(|(p, f)| b.get(*p).is_some_and(|g| g != *f))
        .map(|(p, f)| format!("{p}: [{f}] for {a_name}, [{}] for {b_name}", b[p]))
        .collect()
}

#[test]
fn building_xtask_and_then_the_tests_compiles_each_dependency_once() {
    // `cargo xtask ci` builds xtask, then `cargo test --workspace`: a dependency whose features
    // differ between the two builds (turned on by a dev-dependency) is compiled twice, with
    // everything that depends on it. xtask/Cargo.toml turns those features on too.
    let xtask = dependency_features(&["-p", "xtask", "-e", "normal,build"]);
    let tests = dependency_features(&["--workspace", "-e", "normal,build,dev"]);
    let differ = feature_differences((&xtask, "xtask"), (&tests, "the tests"));
    assert!(
        differ.is_empty(),
        "add these features to the list in xtask/Cargo.toml:\n{}",
        differ.join("\n")
    );
    assert!(xtask.len() > 50, "{xtask:?}");
}

#[test]
fn the_wheel_build_reuses_what_the_xtask_build_compiled() {
    // `cargo xtask python` builds the Python package's extension (dev profile) after xtask: a
    // shared dependency with other features would be compiled again, with rlv-sim and all that
    // depends on it. python/Cargo.toml turns those features on too.
    let xtask = dependency_features(&["-p", "xtask", "-e", "normal,build"]);
    let wheel = dependency_features(&["-p", "rlvsim-python", "-e", "normal,build"]);
    let differ = feature_differences((&wheel, "the wheel"), (&xtask, "xtask"));
    assert!(
        differ.is_empty(),
        "add these features to the list in python/Cargo.toml:\n{}",
        differ.join("\n")
    );
    assert!(wheel.keys().any(|p| p.starts_with("pyo3 ")), "{wheel:?}");
}
