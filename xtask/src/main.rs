//! `cargo xtask`: the project's only automation.
//!
//! - `cargo xtask gen-aero [--check]`: regenerate the Winged-Cone aerodynamic database from the
//!   published polynomials, and its compact binary form that the crate loads (or check that the
//!   committed files are current).
//! - `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures and the
//!   report under `docs/` (or compare a fresh run with what is committed).
//! - `cargo xtask campaigns [--check | --reuse]`: run the Monte Carlo campaigns of `scenarios/campaigns/`
//!   with the release `rlv-sim` and write their robustness reports under `docs/campaigns/` and
//!   their summary in the README (or rerun the committed rows and compare them).
//! - `cargo xtask ci`: every check the project keeps, in one command (what CI runs): formatting,
//!   clippy with warnings denied, the documentation with warnings denied, the block crates
//!   without their default features, the test suite, `fuzz` with 10⁵ inputs, a Parquet
//!   trajectory read by pyarrow (where it is installed), the Python package (`python`), the three
//!   generators in `--check` mode, the campaign rows, the one-node Slurm test, `package` and the
//!   MSRV build.
//! - `cargo xtask python`: build the Python package with maturin into a fresh virtual
//!   environment (`pip install ./python`), run its pytest suite and its examples (see
//!   `python.rs`).
//! - `cargo xtask proptest [--cases N] [--seed S]`: the tests with fresh random property cases,
//!   the seed printed (CI fixes the seed; see [`CI_PROPTEST_SEED`]).
//! - `cargo xtask fuzz [--inputs N] [--seed S] [--failures DIR]`: mutate scenario, vehicle and
//!   aero files and check that every parse either accepts or refuses with a located message,
//!   never panics (see `fuzz.rs`); failing inputs are written to DIR.
//! - `cargo xtask package [--update-lock]`: package every published crate (each verified by a
//!   build from its own tarball), then build and run `examples/outside-plant`, a crate outside
//!   the workspace, against the unpacked packages (see docs/packaging.md). `--update-lock`
//!   lets cargo rewrite the example's `Cargo.lock` instead of requiring it to be current.
//! - `cargo xtask bench [--write] [--binary PATH]`: instruction counts (callgrind), CPU time, peak RSS and
//!   throughput of the release `rlv-sim` on `scenarios/paper.ron` (see docs/performance.md);
//!   `--write` puts the report in docs/performance.md.
//! - `cargo xtask bench-campaign [--write] [--runs N]`: wall and CPU time, peak RSS and output
//!   size of a 1,000- and a 10,000-run campaign of `scenarios/paper.ron`, and the instructions
//!   per run (see docs/performance.md).
//!
//! Arguments are parsed by `clap`: `--help` and `--version` work for every task, and an
//! unknown flag or an extra argument is an error (a mistyped `--check` must not regenerate).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};

mod bench;
mod campaigns;
mod fuzz;
mod png;
mod python;
mod reproduce;

/// The project's automation.
#[derive(Debug, Parser)]
#[command(
    name = "xtask",
    bin_name = "cargo xtask",
    version,
    propagate_version = true
)]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

/// One task.
#[derive(Debug, PartialEq, Eq, Subcommand)]
enum Task {
    /// Regenerate crates/rlv-aero/data/winged-cone.aero.ron from the published polynomials, and
    /// its compact form winged-cone.aero.bin.
    GenAero(Mode),
    /// Run the reproduction scenarios and write docs/reproduction.md, docs/data/ and
    /// docs/figures/ (and out/reproduction/).
    Reproduce(Mode),
    /// Run the campaigns of scenarios/campaigns/ and write docs/campaigns/ and the README's
    /// summary (or, with --check, run the committed rows again and compare).
    Campaigns(CampaignsMode),
    /// Run every check: fmt, clippy, doc, the block crates without serde, the tests, `fuzz`,
    /// the Parquet trajectory read by pyarrow, `gen-aero --check`, `reproduce --check` and
    /// `campaigns --check`,
    /// `package`, and `msrv`.
    Ci,
    /// Package the published crates, then build and run examples/outside-plant against them.
    Package(PackageMode),
    /// Mutate scenario, vehicle and aero files and check that every parse accepts or refuses
    /// with a located message, never panics.
    Fuzz(FuzzArgs),
    /// Build the published crates with the stated minimum Rust version (installed with rustup
    /// when it can be; skipped, with a message, when it cannot).
    Msrv,
    /// Measure the release rlv-sim on scenarios/paper.ron: instructions per sample and per
    /// process (callgrind), CPU time, peak RSS, throughput on both cores.
    Bench(BenchMode),
    /// Measure a campaign of the paper scenario at 1,000 and 10,000 runs with the release
    /// rlv-sim on both cores: wall and CPU time, peak RSS, output size.
    BenchCampaign(BenchCampaignMode),
    /// Build the Python package into a fresh virtual environment (pip install ./python, dev
    /// profile), run its pytest suite against the tested rlv-sim, and run its examples.
    Python,
    /// Run the property tests with fresh random cases (CI runs them with a fixed seed): every
    /// test of the workspace, each property with `--cases` cases.
    Proptest(ProptestArgs),
}

/// How many cases each property draws, and from which seed.
#[derive(Debug, PartialEq, Eq, Args)]
struct ProptestArgs {
    /// Cases per property (default: each test's own count).
    #[arg(long)]
    cases: Option<u32>,
    /// The seed (default: a fresh one each run, as proptest draws it).
    #[arg(long)]
    seed: Option<u64>,
}

/// Print the campaign measurements, or also write them.
#[derive(Debug, PartialEq, Eq, Args)]
struct BenchCampaignMode {
    /// Also put the report in docs/performance.md (between its campaign-bench markers).
    #[arg(long)]
    write: bool,
    /// Runs of the largest campaign (a tenth of them also runs); fewer than the target's
    /// 10,000 check the command quickly.
    #[arg(long, default_value_t = campaigns::BENCH_RUNS)]
    runs: u32,
}

/// Print the measurements, or also write them.
#[derive(Debug, PartialEq, Eq, Args)]
struct BenchMode {
    /// Also put the report in docs/performance.md (between its bench markers).
    #[arg(long)]
    write: bool,
    /// Measure this rlv-sim binary instead of building the release one (to compare builds).
    #[arg(long, value_name = "PATH")]
    binary: Option<PathBuf>,
}

/// How `package` treats the outside example's lock file.
#[derive(Debug, PartialEq, Eq, Args)]
struct PackageMode {
    /// Let cargo rewrite examples/outside-plant/Cargo.lock (after a dependency change) instead
    /// of failing when it is not current.
    #[arg(long)]
    update_lock: bool,
}

/// How many inputs `fuzz` tries, from which seed, and where it writes the failing ones.
#[derive(Debug, PartialEq, Eq, Args)]
struct FuzzArgs {
    /// Number of inputs.
    #[arg(long, default_value_t = fuzz::CI_INPUTS)]
    inputs: u64,
    /// Seed of the input generator (the same seed gives the same inputs).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Folder for the failing inputs (default: fuzz-failures/ in the target directory).
    #[arg(long, value_name = "DIR")]
    failures: Option<PathBuf>,
}

/// Run and write, publish the last results again, or check.
#[derive(Debug, PartialEq, Eq, Args)]
struct CampaignsMode {
    /// Do not write: run the committed rows again and fail if they differ.
    #[arg(long, conflicts_with = "reuse")]
    check: bool,
    /// Do not run the campaigns: write the reports from the results of the last run in the
    /// target directory.
    #[arg(long)]
    reuse: bool,
}

/// Write, or check.
#[derive(Debug, PartialEq, Eq, Args)]
struct Mode {
    /// Do not write: compare a fresh result with the committed files and fail if they differ.
    #[arg(long)]
    check: bool,
}

fn main() -> Result<()> {
    match Cli::parse().task {
        Task::GenAero(m) => gen_aero(m.check),
        Task::Reproduce(m) => reproduce::run(&root(), m.check),
        Task::Campaigns(m) => campaigns::run(&root(), &target_dir()?, m.check, m.reuse),
        Task::Ci => ci(),
        Task::Fuzz(a) => fuzz_task(&a),
        Task::Msrv => msrv(),
        Task::Package(m) => package(m.update_lock),
        Task::Bench(m) => bench::run(&root(), &target_dir()?, m.write, m.binary.as_deref()),
        Task::BenchCampaign(m) => campaigns::bench(&root(), &target_dir()?, m.write, m.runs),
        Task::Python => python::run(&root(), &target_dir()?, &tested_rlv_sim()?),
        Task::Proptest(a) => proptest(&a),
    }
}

/// `cargo test --workspace` with proptest's seed and case count from `a`: a fresh seed (from
/// the clock, printed so that a failure can be run again with `--seed`) unless one is given.
fn proptest(a: &ProptestArgs) -> Result<()> {
    let cases = a.cases.map(|c| c.to_string());
    let fresh = || {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64)
    };
    let seed = a.seed.unwrap_or_else(fresh).to_string();
    let mut env = vec![("PROPTEST_RNG_SEED", seed.as_str())];
    if let Some(c) = &cases {
        env.push(("PROPTEST_CASES", c.as_str()));
    }
    println!(
        "property tests: seed {seed}, cases {}",
        cases.as_deref().unwrap_or("as set")
    );
    run_cargo("property tests", &["test", "--workspace", "--locked"], &env)
}

/// One step of `ci`: what it checks, the cargo arguments, and extra environment variables.
type CiStep = (
    &'static str,
    Vec<&'static str>,
    &'static [(&'static str, &'static str)],
);

/// The seed of every property test in `ci`: CI draws the same cases on every run, so that two
/// runs of one commit give the same verdict. `cargo test` alone draws fresh cases (proptest's
/// default), and `cargo xtask proptest` explores with fresh seeds and more cases; a failing case
/// found either way is kept in the test's `proptest-regressions` file, which is committed and
/// tried first by every later run, CI's included.
const CI_PROPTEST_SEED: &str = "20261224";

/// The crates that build without their default features (`serde` off).
const MINIMAL: [&str; 3] = ["sm-observers", "sm-filters", "st-control"];

/// Runs every check in order, stopping at the first that fails.
fn ci() -> Result<()> {
    let mut minimal = vec!["check", "--locked", "--no-default-features"];
    for c in MINIMAL {
        minimal.extend(["-p", c]);
    }
    let steps: [CiStep; 5] = [
        ("formatting", vec!["fmt", "--all", "--", "--check"], &[]),
        (
            "clippy",
            vec![
                "clippy",
                "--workspace",
                "--all-targets",
                "--locked",
                "--",
                "-D",
                "warnings",
            ],
            &[],
        ),
        (
            "documentation",
            vec!["doc", "--workspace", "--no-deps", "--locked"],
            &[("RUSTDOCFLAGS", "-D warnings")],
        ),
        ("block crates without default features", minimal, &[]),
        (
            "tests",
            vec!["test", "--workspace", "--locked"],
            &[("PROPTEST_RNG_SEED", CI_PROPTEST_SEED)],
        ),
    ];
    for (what, args, env) in steps {
        run_cargo(what, &args, env)?;
    }
    fuzz_task(&FuzzArgs {
        inputs: fuzz::CI_INPUTS,
        seed: 0,
        failures: None,
    })?;
    parquet_with_pyarrow()?;
    python::run(&root(), &target_dir()?, &tested_rlv_sim()?)?;
    println!("== generated aerodynamic database");
    gen_aero(true)?;
    println!("== reproduction");
    reproduce::run(&root(), true)?;
    println!("== campaign reports");
    campaigns::run(&root(), &target_dir()?, true, false)?;
    slurm_local()?;
    package(false)?;
    msrv()
}

/// The `rlv-sim` the test step built (`target/debug/rlv-sim`), built now where it is missing.
fn tested_rlv_sim() -> Result<PathBuf> {
    let bin = target_dir()?.join("debug/rlv-sim");
    if !bin.is_file() {
        run_cargo(
            "build of rlv-sim",
            &["build", "--locked", "-p", "rlv-sim", "--bin", "rlv-sim"],
            &[],
        )?;
    }
    Ok(bin)
}

/// A campaign sharded on a real one-node Slurm (`scripts/slurm-local-test`: a 4-task array
/// and its dependent merge equal to the single-process campaign byte for byte; a cancelled
/// task named by merge and repaired by resume). It needs root (it installs `slurm-wlm` and
/// `munge` from the distribution where they are missing, and starts and stops its own
/// daemons); elsewhere, or with `RLV_SIM_SKIP_SLURM=1`, it is skipped and says so.
fn slurm_local() -> Result<()> {
    println!("== campaign on a one-node Slurm (scripts/slurm-local-test)");
    let root_user = std::process::Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.trim_ascii() == b"0");
    let can_have_slurm = ["slurmctld", "apt-get"].iter().any(|c| {
        std::process::Command::new("sh")
            .args(["-c", &format!("command -v {c}")])
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if std::env::var_os("RLV_SIM_SKIP_SLURM").is_some() || !root_user || !can_have_slurm {
        println!(
            "skipped: the Slurm test runs as root where Slurm is installed or apt-get can install it (and RLV_SIM_SKIP_SLURM is unset); run scripts/slurm-local-test there"
        );
        return Ok(());
    }
    let bin = tested_rlv_sim()?;
    let status = std::process::Command::new("bash")
        .arg("scripts/slurm-local-test")
        .arg(&bin)
        .arg("scenarios/campaigns/paper.ron")
        .env("RUNS", "8")
        .env("SLURM_TEST_TIMEOUT", "600")
        .current_dir(root())
        .status()
        .context("starting scripts/slurm-local-test")?;
    if !status.success() {
        bail!("the Slurm test failed ({status}): its output above says where");
    }
    Ok(())
}

/// `cargo xtask fuzz`.
fn fuzz_task(a: &FuzzArgs) -> Result<()> {
    let failures = match &a.failures {
        Some(dir) => dir.clone(),
        None => target_dir()?.join("fuzz-failures"),
    };
    fuzz::run(&root(), a.inputs, a.seed, &failures)
}

/// Runs `scenarios/paper.ron` with `rlv-sim run --format both` and checks the Parquet file
/// with pyarrow against the CSV (`tests/python/check_parquet.py`): columns, types, units, file
/// metadata and every value. Skipped, with a message, where python3 or pyarrow is missing
/// (`.ci/run` installs pyarrow when it can).
fn parquet_with_pyarrow() -> Result<()> {
    let out = target_dir()?.join("pyarrow-check");
    let out = out
        .to_str()
        .context("the target directory is not valid UTF-8")?;
    // The binary the test step built: `cargo run` would build it again with other features.
    let bin = tested_rlv_sim()?;
    let args = [
        "run",
        "scenarios/paper.ron",
        "--out",
        out,
        "--format",
        "both",
    ];
    println!(
        "== trajectory as CSV and Parquet: rlv-sim {}",
        args.join(" ")
    );
    let status = std::process::Command::new(&bin)
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .status()
        .with_context(|| format!("starting {}", bin.display()))?;
    if !status.success() {
        bail!("rlv-sim run scenarios/paper.ron --format both failed ({status})");
    }
    println!("== Parquet trajectory read by pyarrow");
    let status = std::process::Command::new("python3")
        .args(["tests/python/check_parquet.py", out, "paper"])
        .current_dir(root())
        .status();
    match status.map(|s| s.code()) {
        Ok(Some(0)) => Ok(()),
        // The script's code for "pyarrow is not installed" (it says so itself).
        Ok(Some(3)) => Ok(()),
        Ok(code) => bail!("the Parquet trajectory failed the pyarrow check (exit {code:?})"),
        Err(_) => {
            println!("skipped: python3 is not installed, so pyarrow cannot read the trajectory");
            Ok(())
        }
    }
}

/// Builds the published crates' libraries with the toolchain named by the workspace's
/// `rust-version`. The toolchain comes from rustup; where rustup or the toolchain cannot be had,
/// the build is skipped and says so (the lock-file test in `tests/workspace.rs` still checks that
/// the stated version is the oldest the dependencies accept).
fn msrv() -> Result<()> {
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
const UNPUBLISHED: [&str; 3] = ["xtask", "workspace-tests", "rlvsim-python"];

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
/// unpacked packages in `<target-dir>/package/`, so it sees only what a download would contain.
fn package(update_lock: bool) -> Result<()> {
    // A working tree with uncommitted changes is packaged as it is: CI checks the contents.
    let mut args = vec!["package", "--workspace", "--locked", "--allow-dirty"];
    for p in UNPUBLISHED {
        args.extend(["--exclude", p]);
    }
    remove_stale_unpacks()?;
    // The packages are verified and the outside example built in the dev profile of a
    // published manifest (no workspace profile applies): without debug information, which
    // only costs compile time here.
    run_cargo("packaging", &args, &[NO_DEBUG_INFO])?;
    let target = target_dir()?;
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
    let target = target
        .to_str()
        .context("the target directory is not valid UTF-8")?;
    run_cargo(
        "outside example",
        &args,
        &[("CARGO_TARGET_DIR", target), NO_DEBUG_INFO],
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

/// Runs cargo with `args` at the workspace root, failing with `what` if it fails.
fn run_cargo(what: &str, args: &[&str], env: &[(&str, &str)]) -> Result<()> {
    println!("== {what}: cargo {}", args.join(" "));
    let status = std::process::Command::new(env!("CARGO"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(root())
        .status()
        .with_context(|| format!("starting cargo for {what}"))?;
    if !status.success() {
        bail!("{what} failed: cargo {}", args.join(" "));
    }
    Ok(())
}

/// The workspace's target directory (`CARGO_TARGET_DIR` or `target/`), where `cargo package`
/// leaves the packages.
fn target_dir() -> Result<PathBuf> {
    metadata()?["target_directory"]
        .as_str()
        .map(PathBuf::from)
        .context("cargo metadata gives no target_directory")
}

/// `cargo metadata --no-deps` of the workspace.
fn metadata() -> Result<serde_json::Value> {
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
        .context("starting cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(serde_json::from_slice(&out.stdout)?)
}

/// The workspace root.
fn root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// Builds the release `rlv-sim` (fat LTO, as a user installs it) and returns its path.
pub(crate) fn release_rlv_sim(target: &Path) -> Result<PathBuf> {
    run_cargo(
        "release build of rlv-sim",
        &["build", "--locked", "--release", "-p", "rlv-sim"],
        &[],
    )?;
    Ok(target.join("release/rlv-sim"))
}

/// Replaces what lies between the markers `begin` and `end` of the file at `path` with `text`.
pub(crate) fn write_block(path: &Path, begin: &str, end: &str, text: &str) -> Result<()> {
    let old =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let (Some(b), Some(e)) = (old.find(begin), old.find(end)) else {
        bail!(
            "{} has no `{begin}` … `{end}` block to fill",
            path.display()
        );
    };
    if e < b {
        bail!(
            "{}: the markers `{begin}` and `{end}` are out of order",
            path.display()
        );
    }
    let new = format!("{}{begin}\n{text}{end}{}", &old[..b], &old[e + end.len()..]);
    std::fs::write(path, new).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote the generated block into {}", path.display());
    Ok(())
}

/// Writes `text` to `path`, or with `check` fails if the file differs.
pub(crate) fn write_or_check(path: &Path, text: &str, check: bool) -> Result<()> {
    write_or_check_bytes(path, text.as_bytes(), check)
}

/// Writes `bytes` to `path`, or with `check` fails if the file differs.
fn write_or_check_bytes(path: &Path, bytes: &[u8], check: bool) -> Result<()> {
    let root = root();
    let shown = path.strip_prefix(&root).unwrap_or(path).display();
    if check {
        let old = std::fs::read(path).with_context(|| format!("reading {shown}"))?;
        if old != bytes {
            bail!("{shown} is out of date; run the command without --check and commit the result");
        }
        println!("{shown} is up to date");
    } else {
        std::fs::write(path, bytes).with_context(|| format!("writing {shown}"))?;
        println!("wrote {shown}");
    }
    Ok(())
}

/// Writes (or checks) the default database: the RON file from the published polynomials, and
/// beside it the compact form the crate loads, encoded from that RON text as parsed.
fn gen_aero(check: bool) -> Result<()> {
    let text = rlv_aero::winged_cone::database_ron();
    let data = root().join("crates/rlv-aero/data");
    write_or_check(&data.join("winged-cone.aero.ron"), &text, check)?;
    let parsed: rlv_aero::database::AeroDatabaseFile =
        ron::from_str(&text).context("parsing the generated database")?;
    let bytes = rlv_aero::compact::encode(&parsed, rlv_aero::compact::ron_hash(&text));
    write_or_check_bytes(&data.join("winged-cone.aero.bin"), &bytes, check)
}

#[cfg(test)]
mod tests {
    use clap::error::ErrorKind;

    use super::*;

    fn parse(args: &[&str]) -> Result<Task, ErrorKind> {
        Cli::try_parse_from(std::iter::once("xtask").chain(args.iter().copied()))
            .map(|c| c.task)
            .map_err(|e| e.kind())
    }

    #[test]
    fn tasks_and_the_check_flag() {
        assert_eq!(
            parse(&["reproduce"]),
            Ok(Task::Reproduce(Mode { check: false }))
        );
        assert_eq!(
            parse(&["reproduce", "--check"]),
            Ok(Task::Reproduce(Mode { check: true }))
        );
        assert_eq!(
            parse(&["gen-aero", "--check"]),
            Ok(Task::GenAero(Mode { check: true }))
        );
        assert_eq!(
            parse(&["campaigns", "--check"]),
            Ok(Task::Campaigns(CampaignsMode {
                check: true,
                reuse: false
            }))
        );
        assert_eq!(
            parse(&["package"]),
            Ok(Task::Package(PackageMode { update_lock: false }))
        );
        assert_eq!(
            parse(&["package", "--update-lock"]),
            Ok(Task::Package(PackageMode { update_lock: true }))
        );
        assert_eq!(
            parse(&["bench", "--write"]),
            Ok(Task::Bench(BenchMode {
                write: true,
                binary: None
            }))
        );
        assert_eq!(
            parse(&["package", "--check"]),
            Err(ErrorKind::UnknownArgument)
        );
    }

    /// A mistyped flag must not fall back to writing the docs.
    #[test]
    fn unknown_flags_and_extra_arguments_are_rejected() {
        for args in [
            &["reproduce", "--chek"][..],
            &["reproduce", "--check", "extra"],
            &["gen-aero", "--force"],
            &["reproduce", "-c"],
        ] {
            let kind = parse(args).unwrap_err();
            assert!(
                matches!(
                    kind,
                    ErrorKind::UnknownArgument | ErrorKind::InvalidSubcommand
                ),
                "{args:?}: {kind:?}"
            );
        }
        assert_eq!(parse(&["reproduc"]), Err(ErrorKind::InvalidSubcommand));
        assert_eq!(
            parse(&[]),
            Err(ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand)
        );
    }

    #[test]
    fn help_and_version_for_every_task() {
        for task in [&[][..], &["reproduce"], &["gen-aero"], &["package"]] {
            for (flag, kind) in [
                ("--help", ErrorKind::DisplayHelp),
                ("--version", ErrorKind::DisplayVersion),
            ] {
                let args: Vec<&str> = task.iter().copied().chain([flag]).collect();
                assert_eq!(parse(&args).unwrap_err(), kind, "{args:?}");
            }
        }
    }

    #[test]
    fn the_command_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
