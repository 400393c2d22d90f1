//! `cargo xtask ci`: every check the project keeps, in one command (what CI runs).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};

use crate::packaging::package;
use crate::{
    campaigns, features, fuzz, gen_aero, python, reproduce, root, run_cargo, target_dir, FuzzArgs,
};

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
pub(crate) const CI_PROPTEST_SEED: &str = "20261224";

/// The crates that build without their default features (`serde` off).
const MINIMAL: [&str; 3] = ["sm-observers", "sm-filters", "st-control"];

/// Runs every check in order, stopping at the first that fails.
pub(crate) fn ci() -> Result<()> {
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
    features::check()?;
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
    // Checks the packages with the stated Rust version, so `cargo xtask msrv` (the same check on
    // `crates/`) need not run too.
    package(false)
}

/// The `rlv-sim` the test step built (`target/debug/rlv-sim`), built now where it is missing.
pub(crate) fn tested_rlv_sim() -> Result<PathBuf> {
    let bin = target_dir()?.join("debug/rlv-sim");
    if !bin.is_file() {
        run_cargo(
            "build of rlv-sim",
            &["build", "--locked", "-p", "rlv-sim-cli", "--bin", "rlv-sim"],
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
pub(crate) fn fuzz_task(a: &FuzzArgs) -> Result<()> {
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
