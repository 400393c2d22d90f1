//! `cargo xtask features [--check]`: each dependency is compiled once for `cargo xtask ci`.
//!
//! `ci` builds `xtask`, then `cargo test --workspace` (which adds the dev-dependencies), then
//! the Python package's extension. A dependency that one of these builds compiles with other
//! features than the one before is compiled again, with everything that depends on it. The
//! crate `workspace-hack` turns on, in one place, every feature any of the builds turns on in a
//! shared dependency (the pattern of `cargo hakari`); `xtask` and the Python package depend on
//! it. This task compares the builds' features with `cargo tree` and names what
//! `workspace-hack/Cargo.toml` misses.

use std::collections::BTreeMap;

use anyhow::{bail, Context, Result};

/// Every package of a `cargo tree` outside the workspace: name and version, and its features.
fn dependency_features(args: &[&str]) -> Result<BTreeMap<String, String>> {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["tree", "--locked", "--prefix", "none", "--no-dedupe"])
        .args(["--format", "{p}|{f}"])
        .args(args)
        .current_dir(crate::root())
        .output()
        .context("starting cargo tree")?;
    if !out.status.success() {
        bail!(
            "cargo tree failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        // Workspace packages carry their path: they are built again anyway (another profile).
        .filter(|l| !l.contains('(') && !l.trim().is_empty())
        .filter_map(|l| l.split_once('|'))
        .map(|(p, f)| (p.trim().to_owned(), f.trim().to_owned()))
        .collect())
}

/// The packages of build `a` that build `b` compiles with other features, one line each.
fn differences(
    (a, a_name): (&BTreeMap<String, String>, &str),
    (b, b_name): (&BTreeMap<String, String>, &str),
) -> Vec<String> {
    a.iter()
        .filter(|(p, f)| b.get(*p).is_some_and(|g| g != *f))
        .map(|(p, f)| format!("{p}: [{f}] for {a_name}, [{}] for {b_name}", b[p]))
        .collect()
}

/// Compares the three builds of `ci`; fails naming every dependency whose features differ.
pub fn check() -> Result<()> {
    println!("== features: xtask, the tests and the Python package compile each dependency once");
    let xtask = dependency_features(&["-p", "xtask", "-e", "normal,build"])?;
    let tests = dependency_features(&["--workspace", "-e", "normal,build,dev"])?;
    let wheel = dependency_features(&["-p", "rlvsim-python", "-e", "normal,build"])?;
    if xtask.len() < 50 || !wheel.keys().any(|p| p.starts_with("pyo3 ")) {
        bail!(
            "cargo tree listed too few dependencies to compare (xtask {}, the wheel {})",
            xtask.len(),
            wheel.len()
        );
    }
    let mut differ = differences((&xtask, "xtask"), (&tests, "the tests"));
    differ.extend(differences((&wheel, "the wheel"), (&xtask, "xtask")));
    if !differ.is_empty() {
        bail!(
            "add these features to workspace-hack/Cargo.toml, so that each build of `cargo xtask ci` reuses the one before:\n{}",
            differ.join("\n")
        );
    }
    println!("the builds agree on the features of every shared dependency");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::differences;
    use std::collections::BTreeMap;

    #[test]
    fn a_dependency_with_other_features_is_named_once() {
        let a = BTreeMap::from([
            ("x v1".to_owned(), "std".to_owned()),
            ("y v1".into(), "".into()),
        ]);
        let b = BTreeMap::from([
            ("x v1".to_owned(), "default,std".to_owned()),
            ("y v1".into(), "".into()),
        ]);
        let d = differences((&a, "a"), (&b, "b"));
        assert_eq!(d, ["x v1: [std] for a, [default,std] for b"]);
        assert!(differences((&a, "a"), (&a, "a")).is_empty());
    }
}
