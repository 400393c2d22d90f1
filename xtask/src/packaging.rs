//! `cargo xtask package` and `cargo xtask msrv`: the published crates as a stranger gets them,
//! and built with the Rust version they state.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};

use crate::{metadata, root, run_cargo, target_dir};

/// Builds the published crates' libraries with the toolchain named by the workspace's
/// `rust-version`. The toolchain comes from rustup; where rustup or the toolchain cannot be had,
/// the build is skipped and says so (the lock-file test in `tests/workspace.rs` still checks that
/// the stated version is the oldest the dependencies accept).
pub(crate) fn msrv() -> Result<()> {
    let version = env!("CARGO_PKG_RUST_VERSION");
    println!("== minimum supported Rust version {version}");
    // Bounded: where the toolchain server cannot be reached, the install gives up in 5 minutes
    // instead of holding CI.
    let install_args = ["toolchain", "install", version, "--profile", "minimal"];
    let install = std::process::Command::new("timeout")
        .arg("300")
        .arg("rustup")
        .args(install_args)
        .status()
        .or_else(|_| {
            std::process::Command::new("rustup")
                .args(install_args)
                .status()
        });
    match install {
        Ok(s) if s.success() => {}
        Ok(_) | Err(_) => {
            println!("skipped: the {version} toolchain cannot be installed with rustup here");
            return Ok(());
        }
    }
    let mut args = vec!["run", version, "cargo", "check", "--locked", "--workspace"];
    for p in UNPUBLISHED {
        args.extend(["--exclude", p]);
    }
    let target = target_dir()?.join("msrv");
    println!("== rustup {}", args.join(" "));
    let status = std::process::Command::new("rustup")
        .args(&args)
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO")
        .env_remove("RUSTC")
        .env("CARGO_TARGET_DIR", target)
        .current_dir(root())
        .status()
        .context("starting rustup")?;
    if !status.success() {
        bail!("the published crates do not build with Rust {version}, the stated rust-version");
    }
    Ok(())
}

/// The workspace packages that are not published.
const UNPUBLISHED: [&str; 4] = [
    "xtask",
    "workspace-tests",
    "rlvsim-python",
    "workspace-hack",
];

/// The crates the outside example depends on, as a user from crates.io would.
const OUTSIDE_DEPENDENCIES: [&str; 6] = [
    "cascade-core",
    "cascade-devices",
    "cascade-sim",
    "sm-observers",
    "sm-filters",
    "st-control",
];

/// The manifest of the crate outside the workspace.
const OUTSIDE_EXAMPLE: &str = "examples/outside-plant/Cargo.toml";

/// Packages every published crate (`cargo package` verifies each by building it from its
/// tarball), then runs the outside example with its crates.io dependencies patched to the
/// unpacked packages in `<target-dir>/packaging/package/`, so it sees only what a download
/// would contain.
pub(crate) fn package(update_lock: bool) -> Result<()> {
    // A working tree with uncommitted changes is packaged as it is: CI checks the contents.
    let mut args = vec!["package", "--workspace", "--locked", "--allow-dirty"];
    for p in UNPUBLISHED {
        args.extend(["--exclude", p]);
    }
    remove_stale_unpacks()?;
    // The packages are verified and the outside example built in the dev profile of a
    // published manifest (no workspace profile applies): without debug information, which
    // only costs compile time here. They build in a target directory of their own, emptied
    // first: without one named, Cargo builds each unpacked package in
    // `package/NAME-VERSION/target`, all its dependencies again for every package; with one,
    // the verifications share one build of each dependency (for each set of features a
    // package asks for, so each package is still built as a download would be). Emptied,
    // because Cargo takes a registry crate's build as current whatever its source: a build of
    // an earlier packaging of the same version would stand in for this one.
    let target = target_dir()?.join("packaging");
    if target.exists() {
        std::fs::remove_dir_all(&target)
            .with_context(|| format!("emptying {}", target.display()))?;
    }
    let target_text = target
        .to_str()
        .context("the target directory is not valid UTF-8")?;
    run_cargo(
        "packaging",
        &args,
        &[NO_DEBUG_INFO, ("CARGO_TARGET_DIR", target_text)],
    )?;
    let unpacked = target.join("package");
    let mut owned = Vec::new();
    for c in OUTSIDE_DEPENDENCIES {
        let dir = unpacked.join(format!("{c}-{}", env!("CARGO_PKG_VERSION")));
        let dir = dir
            .to_str()
            .context("the target directory is not valid UTF-8")?;
        let quoted = serde_json::to_string(dir)?;
        owned.push(format!("patch.crates-io.{c}.path={quoted}"));
    }
    let mut args = vec!["run", "--manifest-path", OUTSIDE_EXAMPLE];
    if !update_lock {
        args.push("--locked");
    }
    for p in &owned {
        args.extend(["--config", p.as_str()]);
    }
    run_cargo(
        "outside example",
        &args,
        &[("CARGO_TARGET_DIR", target_text), NO_DEBUG_INFO],
    )
}

/// Builds of the published packages carry no debug information (compile time).
const NO_DEBUG_INFO: (&str, &str) = ("CARGO_PROFILE_DEV_DEBUG", "false");

/// Removes earlier unpacked copies of this workspace's own packages from Cargo's source cache.
///
/// `cargo package --workspace` verifies each crate against the packages before it through a
/// temporary local registry in `<target-dir>/package/tmp-registry`, which Cargo unpacks into
/// `$CARGO_HOME/registry/src/-<hash of that path>/`. The hash depends only on the path, and Cargo
/// reuses an unpacked copy it finds there, so a second packaging from the same checkout path
/// (a CI machine that keeps its Cargo home) would verify against the previous run's sources.
/// Only directories of local registries (their names start with `-`) are touched, and in them
/// only this workspace's packages at this version.
fn remove_stale_unpacks() -> Result<()> {
    let home = match std::env::var_os("CARGO_HOME") {
        Some(h) => PathBuf::from(h),
        None => match std::env::var_os("HOME") {
            Some(h) => PathBuf::from(h).join(".cargo"),
            None => return Ok(()),
        },
    };
    let Ok(entries) = std::fs::read_dir(home.join("registry/src")) else {
        return Ok(());
    };
    let version = env!("CARGO_PKG_VERSION");
    for entry in entries {
        let registry = entry.context("listing Cargo's registry sources")?.path();
        let local = registry
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('-'));
        if !local {
            continue;
        }
        for name in published_packages()? {
            let stale = registry.join(format!("{name}-{version}"));
            if stale.is_dir() {
                std::fs::remove_dir_all(&stale)
                    .with_context(|| format!("removing {}", stale.display()))?;
            }
        }
    }
    Ok(())
}

/// The names of the workspace packages that are published (all but [`UNPUBLISHED`]).
fn published_packages() -> Result<Vec<String>> {
    let meta = metadata()?;
    let packages = meta["packages"]
        .as_array()
        .context("cargo metadata gives no packages")?;
    Ok(packages
        .iter()
        .filter_map(|p| p["name"].as_str())
        .filter(|n| !UNPUBLISHED.contains(n))
        .map(str::to_owned)
        .collect())
}
