//! The published packages: their metadata, the MSRV they state, and the outside example that
//! uses them as a stranger would.

use workspace_tests::root;

use super::full_metadata;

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
const CATEGORIES: [&str; 12] = [
    "aerospace",
    "aerospace::simulation",
    "command-line-utilities",
    "config",
    "development-tools::testing",
    "encoding",
    "filesystem",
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
    let crates = std::fs::read_dir(root().join("crates")).unwrap().count();
    assert_eq!(ids.len(), crates, "every crate under crates/ is published");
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
        // (A crate's dev-dependency on itself, which turns on a feature for its own tests, is
        // the exception: it is meant to be dropped from the published manifest.)
        for d in p["dependencies"].as_array().into_iter().flatten() {
            if d["path"].is_string() && d["req"] == "*" && d["name"] != name {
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
