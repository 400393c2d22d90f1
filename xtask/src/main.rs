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
//!   generators in `--check` mode, the campaign rows, the one-node Slurm test and `package`
//!   (which checks the packages with the stated minimum Rust version).
//! - `cargo xtask python`: build the Python package with maturin into a fresh virtual
//!   environment (`pip install ./python`), run its pytest suite and its examples (see
//!   `python.rs`).
//! - `cargo xtask features`: check that `xtask`, the tests and the Python package compile each
//!   shared dependency with the same features (see `features.rs` and `workspace-hack/`).
//! - `cargo xtask proptest [--cases N] [--seed S]`: the tests with fresh random property cases,
//!   the seed printed (CI fixes the seed; see `ci::CI_PROPTEST_SEED`).
//! - `cargo xtask fuzz [--inputs N] [--seed S] [--failures DIR]`: mutate scenario, vehicle,
//!   aero and campaign files and check that every parse either accepts or refuses with a
//!   located message, never panics (see `fuzz.rs`); failing inputs are written to DIR.
//! - `cargo xtask package [--update-lock]`: package every published crate, check each alone
//!   from its unpacked tarball with the stated minimum Rust version, then build and run
//!   `examples/outside-plant`, a crate outside the workspace, against the unpacked packages
//!   (see docs/packaging.md). `--update-lock`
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

use ci::{ci, fuzz_task, tested_rlv_sim};
use packaging::{msrv, package};

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};

mod bench;
mod campaigns;
mod ci;
mod features;
mod fuzz;
mod packaging;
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
    /// Run every check CI runs, in this order, stopping at the first that fails: formatting,
    /// clippy and rustdoc with warnings denied, the block crates without their default features,
    /// the tests (property tests with a fixed seed), `features`, `fuzz` with 10⁵ inputs, a
    /// Parquet trajectory read by pyarrow, `python`, `gen-aero --check`, `reproduce --check`,
    /// `campaigns --check`, the one-node Slurm campaign (as root) and `package` (with the
    /// stated minimum Rust version).
    Ci,
    /// Package the published crates, check each alone from its tarball with the stated minimum
    /// Rust version, then build and run examples/outside-plant against them.
    Package(PackageMode),
    /// Mutate scenario, vehicle, aero and campaign files and check that every parse accepts or
    /// refuses with a located message, never panics.
    Fuzz(FuzzArgs),
    /// Check the workspace's crates (`crates/`) with the stated minimum Rust version (installed
    /// with rustup when it can be; skipped, with a message, when it cannot): a quick local
    /// check; CI checks the packages with it in `package`.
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
    /// Check that xtask, the tests and the Python package compile each dependency with the same
    /// features (workspace-hack/Cargo.toml turns them on), so CI compiles each once.
    Features,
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
        Task::Features => features::check(),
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
        &["build", "--locked", "--release", "-p", "rlv-sim-cli"],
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
