//! `cargo xtask package` and `cargo xtask msrv`: the published crates as a stranger gets them,
//! checked with the Rust version they state.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::{metadata, root, run_cargo, target_dir};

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

/// Builds of the published packages carry no debug information (compile time).
const NO_DEBUG_INFO: (&str, &str) = ("CARGO_PROFILE_DEV_DEBUG", "false");

/// Checks the published crates of the working tree (`crates/`) with the toolchain named by the
/// workspace's `rust-version`, without packaging them: the quick local form of what
/// `cargo xtask package` checks on the packages. Skipped, and says so, where rustup or the
/// toolchain cannot be had (the lock-file test in `tests/workspace/` still checks that the
/// stated version is the oldest the dependencies accept).
pub(crate) fn msrv() -> Result<()> {
    let Some(toolchain) = Toolchain::stated() else {
        return Ok(());
    };
    let packages = Packages::of_workspace()?;
    let mut args = vec!["check", "--locked", "--workspace"];
    for p in &packages.unpublished {
        args.extend(["--exclude", p.as_str()]);
    }
    let target = target_dir()?.join("msrv");
    let status = toolchain
        .cargo("msrv", &args, &target)
        .current_dir(root())
        .status()
        .context("starting rustup")?;
    if !status.success() {
        bail!(
            "the published crates do not build with {}, the stated rust-version",
            toolchain.name()
        );
    }
    Ok(())
}

/// Packages every published crate, unpacks the packages into one workspace of their own and
/// checks each there with the Rust version the crates state (each package alone, with the
/// features it asks for), then runs the outside example with its crates.io
/// dependencies patched to the unpacked packages. Every build sees only what a download would
/// contain. See docs/packaging.md.
pub(crate) fn package(update_lock: bool) -> Result<()> {
    let dir = target_dir()?.join("packaging");
    let packages = Packages::of_workspace()?;
    make_packages(&dir, &packages.unpublished)?;
    let unpacked = unpack(&dir, &packages.published)?;
    write_workspace(&unpacked, &packages.published)?;
    let toolchain = Toolchain::stated().unwrap_or_else(|| {
        println!("the packages are checked with the current toolchain instead");
        Toolchain::Current
    });
    pin_lock(&toolchain, &unpacked, &dir)?;
    check_packages(&toolchain, &unpacked, &dir, &packages.published)?;
    outside_example(
        &toolchain,
        &unpacked,
        &dir,
        &packages.published,
        update_lock,
    )
}

/// A published workspace package.
struct Published {
    /// Its name.
    name: String,
    /// Its version.
    version: String,
    /// The published packages it depends on (normal and build dependencies).
    depends_on: Vec<String>,
    /// The published packages it names in its manifest (every kind of dependency).
    uses: Vec<String>,
}

impl Published {
    /// Reads a package of `cargo metadata`; `names` are those of every published package.
    fn of(package: &serde_json::Value, names: &BTreeSet<&str>) -> Published {
        let name = text(package, "name");
        let mut depends_on = Vec::new();
        let mut uses = Vec::new();
        for d in package["dependencies"].as_array().into_iter().flatten() {
            let dep = text(d, "name");
            if names.contains(dep) && dep != name {
                uses.push(dep.to_owned());
                if d["kind"].as_str() != Some("dev") {
                    depends_on.push(dep.to_owned());
                }
            }
        }
        Published {
            name: name.to_owned(),
            version: text(package, "version").to_owned(),
            depends_on,
            uses,
        }
    }

    /// `NAME-VERSION`: the folder its package unpacks into, and its `.crate` file's stem.
    fn folder(&self) -> String {
        format!("{}-{}", self.name, self.version)
    }
}

/// The workspace's packages, from `cargo metadata`.
struct Packages {
    /// The published ones, each after the published packages it depends on.
    published: Vec<Published>,
    /// The names of the others (`publish = false`).
    unpublished: Vec<String>,
}

impl Packages {
    /// Reads the workspace's packages.
    fn of_workspace() -> Result<Packages> {
        let meta = metadata()?;
        let all = meta["packages"]
            .as_array()
            .context("cargo metadata gives no packages")?;
        let (unpublished, published): (Vec<_>, Vec<_>) = all
            .iter()
            .partition(|p| p["publish"].as_array().is_some_and(Vec::is_empty));
        let names: BTreeSet<&str> = published.iter().map(|p| text(p, "name")).collect();
        let published = published.iter().map(|p| Published::of(p, &names));
        Ok(Packages {
            published: in_dependency_order(published.collect())?,
            unpublished: unpublished
                .iter()
                .map(|p| text(p, "name").to_owned())
                .collect(),
        })
    }
}

/// The text at `key` of a JSON object (empty where there is none).
fn text<'a>(value: &'a serde_json::Value, key: &str) -> &'a str {
    value[key].as_str().unwrap_or_default()
}

/// The packages reordered so that each comes after the packages it depends on (among those
/// with equal standing, in the order given).
fn in_dependency_order(mut left: Vec<Published>) -> Result<Vec<Published>> {
    let mut done: Vec<Published> = Vec::new();
    while !left.is_empty() {
        let ready = left.iter().position(|p| {
            p.depends_on
                .iter()
                .all(|d| done.iter().any(|q| &q.name == d))
        });
        let Some(i) = ready else {
            bail!("the published packages depend on each other in a cycle");
        };
        done.push(left.remove(i));
    }
    Ok(done)
}

/// `cargo package --no-verify` of every published crate, into `<dir>/package/NAME-VERSION.crate`
/// (earlier packages removed first). The packages are checked by [`check_packages`] instead of
/// Cargo's verification, which builds each package alone. A working tree with uncommitted
/// changes is packaged as it is (`--allow-dirty`): CI checks the contents. Cargo writes each
/// package's `Cargo.lock` from the workspace's with the index it has cached (`--offline`: the
/// earlier steps of CI fetched it, and asking the index server once for each package only costs
/// time); where the cache lacks a dependency, it packages again with the network.
fn make_packages(dir: &Path, unpublished: &[String]) -> Result<()> {
    remove_dir(&dir.join("package"))?;
    let mut args = vec![
        "package",
        "--workspace",
        "--no-verify",
        "--locked",
        "--allow-dirty",
    ];
    for p in unpublished {
        args.extend(["--exclude", p.as_str()]);
    }
    let offline = [&args[..], &["--offline"]].concat();
    if Toolchain::Current.run("packaging", &offline, dir)? {
        return Ok(());
    }
    println!("packaging again, with the index from the network");
    run_cargo("packaging", &args, &[("CARGO_TARGET_DIR", utf8(dir)?)])
}

/// Unpacks every `.crate` file into `<dir>/unpacked/NAME-VERSION/` (emptied first) with `tar`,
/// and returns `<dir>/unpacked`. Files take the time of unpacking (`-m`), so Cargo checks every
/// package again instead of taking an earlier check of the same path as current.
fn unpack(dir: &Path, packages: &[Published]) -> Result<PathBuf> {
    let unpacked = dir.join("unpacked");
    remove_dir(&unpacked)?;
    std::fs::create_dir_all(&unpacked)
        .with_context(|| format!("creating {}", unpacked.display()))?;
    println!("== unpacking the packages into {}", unpacked.display());
    for p in packages {
        let file = dir.join("package").join(format!("{}.crate", p.folder()));
        let status = Command::new("tar")
            .arg("-xzmf")
            .arg(&file)
            .arg("-C")
            .arg(&unpacked)
            .status()
            .context("starting tar")?;
        if !status.success() || !unpacked.join(p.folder()).join("Cargo.toml").is_file() {
            bail!("{} did not unpack into {}", file.display(), p.folder());
        }
    }
    Ok(unpacked)
}

/// Writes `<unpacked>/Cargo.toml`, a workspace whose members are the unpacked packages, with
/// every workspace crate that another depends on patched to its unpacked package (the packaged
/// manifests name them as crates.io requirements), so that they resolve to each other and never
/// to `crates/`. The workspace's `Cargo.lock` comes with it (see [`pin_lock`]).
fn write_workspace(unpacked: &Path, packages: &[Published]) -> Result<()> {
    let mut manifest = String::from(
        "# Written by `cargo xtask package`: the unpacked packages as one workspace.\n\
         [workspace]\nresolver = \"2\"\nmembers = [\n",
    );
    for p in packages {
        writeln!(manifest, "    {},", serde_json::to_string(&p.folder())?)?;
    }
    manifest.push_str("]\n\n[patch.crates-io]\n");
    let used: BTreeSet<&String> = packages.iter().flat_map(|p| &p.uses).collect();
    for p in packages.iter().filter(|p| used.contains(&p.name)) {
        let path = serde_json::to_string(&p.folder())?;
        writeln!(manifest, "{} = {{ path = {path} }}", p.name)?;
    }
    let file = unpacked.join("Cargo.toml");
    std::fs::write(&file, manifest).with_context(|| format!("writing {}", file.display()))
}

/// Gives the unpacked workspace the workspace's `Cargo.lock`, less the packages it does not use
/// (those of `xtask`, the tests and the Python package), and fails unless every package left
/// is one the workspace's lock pins, at the same version and source: the checks then run with
/// `--locked` on exactly the dependencies that the workspace's own builds use.
fn pin_lock(toolchain: &Toolchain, unpacked: &Path, dir: &Path) -> Result<()> {
    let pinned = std::fs::read_to_string(root().join("Cargo.lock"))
        .context("reading the workspace's Cargo.lock")?;
    let lock = unpacked.join("Cargo.lock");
    std::fs::write(&lock, &pinned).with_context(|| format!("writing {}", lock.display()))?;
    let manifest = utf8(&unpacked.join("Cargo.toml"))?.to_owned();
    let args = [
        "metadata",
        "--format-version",
        "1",
        "--manifest-path",
        &manifest,
    ];
    let status = toolchain
        .cargo("lock file of the packages", &args, dir)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .status()
        .context("starting cargo metadata")?;
    if !status.success() {
        bail!(
            "the unpacked packages do not resolve (cargo {})",
            args.join(" ")
        );
    }
    let pruned =
        std::fs::read_to_string(&lock).with_context(|| format!("reading {}", lock.display()))?;
    let pinned = locked_packages(&pinned);
    let unpinned: Vec<String> = locked_packages(&pruned)
        .difference(&pinned)
        .cloned()
        .collect();
    if !unpinned.is_empty() {
        bail!(
            "the unpacked packages resolve to dependencies that the workspace's Cargo.lock does \
             not pin: {}; a packaged manifest asks for something the workspace's does not",
            unpinned.join("; ")
        );
    }
    Ok(())
}

/// The packages of a `Cargo.lock`, each as its `name`, `version`, `source` and `checksum`
/// lines.
fn locked_packages(lock: &str) -> BTreeSet<String> {
    let keys = ["name = ", "version = ", "source = ", "checksum = "];
    lock.split("[[package]]")
        .skip(1)
        .map(|entry| {
            let lines = entry
                .lines()
                .filter(|l| keys.iter().any(|k| l.starts_with(k)));
            lines.collect::<Vec<_>>().join(", ")
        })
        .collect()
}

/// `cargo check --locked -p NAME` of each unpacked package in dependency order (each package
/// with the features it asks for of its dependencies, as a user's build of it alone; the
/// features of all together are those of the workspace's own builds, of the same sources). A
/// file the package lacks fails the check of the first package that needs it, by name.
fn check_packages(
    toolchain: &Toolchain,
    unpacked: &Path,
    dir: &Path,
    packages: &[Published],
) -> Result<()> {
    let manifest = utf8(&unpacked.join("Cargo.toml"))?.to_owned();
    let base = ["check", "--locked", "--manifest-path", &manifest];
    for p in packages {
        let args = [&base[..], &["-p", &p.name]].concat();
        if !toolchain.run("package", &args, dir)? {
            bail!(
                "the package of {} does not build with {} from {}: a file it needs may be \
                 missing from its `include` list (see `cargo package --list -p {}`), or its \
                 code may need a newer Rust than its rust-version",
                p.name,
                toolchain.name(),
                unpacked.join(p.folder()).display(),
                p.name
            );
        }
    }
    Ok(())
}

/// Builds and runs the outside example with its dependencies patched to the unpacked packages
/// (`--config patch.crates-io.NAME.path=…`), with the toolchain of the checks.
fn outside_example(
    toolchain: &Toolchain,
    unpacked: &Path,
    dir: &Path,
    packages: &[Published],
    update_lock: bool,
) -> Result<()> {
    let mut patches = Vec::new();
    for c in OUTSIDE_DEPENDENCIES {
        let Some(p) = packages.iter().find(|p| p.name == c) else {
            bail!("the outside example depends on {c}, which is not a published package");
        };
        let path = serde_json::to_string(utf8(&unpacked.join(p.folder()))?)?;
        patches.push(format!("patch.crates-io.{c}.path={path}"));
    }
    let mut args = vec!["run", "--manifest-path", OUTSIDE_EXAMPLE];
    if !update_lock {
        args.push("--locked");
    }
    for p in &patches {
        args.extend(["--config", p.as_str()]);
    }
    if !toolchain.run("outside example", &args, dir)? {
        bail!("the outside example failed: cargo {}", args.join(" "));
    }
    Ok(())
}

/// The Rust toolchain that builds the packages.
enum Toolchain {
    /// The one named by the workspace's `rust-version`, run through rustup.
    Stated(&'static str),
    /// The one running xtask (where rustup cannot give the stated one).
    Current,
}

impl Toolchain {
    /// The toolchain of the workspace's `rust-version`, installed with rustup where it is
    /// missing; `None`, with a message, where rustup or the toolchain cannot be had.
    fn stated() -> Option<Toolchain> {
        let version = env!("CARGO_PKG_RUST_VERSION");
        println!("== minimum supported Rust version {version}");
        // Bounded: where the toolchain server cannot be reached, the install gives up in 5
        // minutes instead of holding CI.
        let install_args = ["toolchain", "install", version, "--profile", "minimal"];
        let install = Command::new("timeout")
            .arg("300")
            .arg("rustup")
            .args(install_args)
            .status()
            .or_else(|_| Command::new("rustup").args(install_args).status());
        if install.is_ok_and(|s| s.success()) {
            Some(Toolchain::Stated(version))
        } else {
            println!("skipped: the {version} toolchain cannot be installed with rustup here");
            None
        }
    }

    /// How messages name it.
    fn name(&self) -> String {
        match self {
            Toolchain::Stated(v) => format!("Rust {v}"),
            Toolchain::Current => "the current Rust".to_owned(),
        }
    }

    /// Its `cargo ARGS` with `target` as the target directory and no debug information, the
    /// command printed first under the heading `what`.
    fn cargo(&self, what: &str, args: &[&str], target: &Path) -> Command {
        let mut command = match self {
            Toolchain::Stated(v) => {
                println!("== {what}: rustup run {v} cargo {}", args.join(" "));
                let mut c = Command::new("rustup");
                c.args(["run", v, "cargo"])
                    .env_remove("RUSTUP_TOOLCHAIN")
                    .env_remove("CARGO")
                    .env_remove("RUSTC");
                c
            }
            Toolchain::Current => {
                println!("== {what}: cargo {}", args.join(" "));
                Command::new(env!("CARGO"))
            }
        };
        command
            .args(args)
            .env("CARGO_TARGET_DIR", target)
            .env(NO_DEBUG_INFO.0, NO_DEBUG_INFO.1);
        command
    }

    /// Runs its `cargo ARGS` from the workspace root; whether it succeeded.
    fn run(&self, what: &str, args: &[&str], target: &Path) -> Result<bool> {
        let status = self
            .cargo(what, args, target)
            .current_dir(root())
            .status()
            .with_context(|| format!("starting cargo for {what}"))?;
        Ok(status.success())
    }
}

/// Removes a directory and everything in it, if it exists.
fn remove_dir(dir: &Path) -> Result<()> {
    if dir.exists() {
        std::fs::remove_dir_all(dir).with_context(|| format!("emptying {}", dir.display()))?;
    }
    Ok(())
}

/// A path as UTF-8 text (for Cargo's arguments).
fn utf8(path: &Path) -> Result<&str> {
    path.to_str()
        .with_context(|| format!("{} is not valid UTF-8", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn package(name: &str, depends_on: &[&str]) -> Published {
        Published {
            name: name.to_owned(),
            version: "0.1.0".to_owned(),
            depends_on: depends_on.iter().map(|d| (*d).to_owned()).collect(),
            uses: Vec::new(),
        }
    }

    #[test]
    fn packages_come_after_their_dependencies() {
        let order = in_dependency_order(vec![
            package("top", &["middle", "core"]),
            package("middle", &["core"]),
            package("core", &[]),
        ])
        .unwrap();
        let names: Vec<&str> = order.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["core", "middle", "top"]);
    }

    #[test]
    fn a_dependency_cycle_is_an_error() {
        let order = in_dependency_order(vec![package("a", &["b"]), package("b", &["a"])]);
        assert!(order.is_err());
    }

    #[test]
    fn a_lock_file_entry_is_its_name_version_source_and_checksum() {
        let lock = "version = 4\n\n[[package]]\nname = \"a\"\nversion = \"1.0.0\"\n\
                    source = \"registry+https://github.com/rust-lang/crates.io-index\"\n\
                    checksum = \"00\"\ndependencies = [\n \"b\",\n]\n\n\
                    [[package]]\nname = \"b\"\nversion = \"0.1.0\"\n";
        let entries: Vec<String> = locked_packages(lock).into_iter().collect();
        assert_eq!(
            entries,
            [
                "name = \"a\", version = \"1.0.0\", \
                 source = \"registry+https://github.com/rust-lang/crates.io-index\", \
                 checksum = \"00\"",
                "name = \"b\", version = \"0.1.0\""
            ]
        );
    }
}
