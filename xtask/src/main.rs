//! `cargo xtask`: the project's only automation.
//!
//! - `cargo xtask gen-aero [--check]`: regenerate the Winged-Cone aerodynamic database from the
//!   published polynomials (or check that the committed file is current).
//! - `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures and the
//!   report under `docs/` (or compare a fresh run with what is committed).
//! - `cargo xtask ci`: every check the project keeps, in one command (what CI runs): formatting,
//!   clippy with warnings denied, the documentation with warnings denied, the block crates
//!   without their default features, the test suite, and both generators in `--check` mode.
//!
//! Arguments are parsed by `clap`: `--help` and `--version` work for every task, and an
//! unknown flag or an extra argument is an error (a mistyped `--check` must not regenerate).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};

mod reproduce;
mod svg;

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
    /// Regenerate crates/rlv-aero/data/winged-cone.aero.ron from the published polynomials.
    GenAero(Mode),
    /// Run the reproduction scenarios and write docs/reproduction.md, docs/data/ and
    /// docs/figures/ (and out/reproduction/).
    Reproduce(Mode),
    /// Run every check: fmt, clippy, doc, the block crates without serde, the tests, and
    /// `gen-aero --check` and `reproduce --check`.
    Ci,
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
        Task::Ci => ci(),
    }
}

/// One step of `ci`: what it checks, the cargo arguments, and extra environment variables.
type CiStep = (
    &'static str,
    Vec<&'static str>,
    &'static [(&'static str, &'static str)],
);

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
        ("tests", vec!["test", "--workspace", "--locked"], &[]),
    ];
    for (what, args, env) in steps {
        println!("== {what}: cargo {}", args.join(" "));
        let status = std::process::Command::new(env!("CARGO"))
            .args(&args)
            .envs(env.iter().copied())
            .current_dir(root())
            .status()
            .with_context(|| format!("starting cargo for {what}"))?;
        if !status.success() {
            bail!("{what} failed: cargo {}", args.join(" "));
        }
    }
    println!("== generated aerodynamic database");
    gen_aero(true)?;
    println!("== reproduction");
    reproduce::run(&root(), true)
}

/// The workspace root.
fn root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

/// Writes `text` to `path`, or with `check` fails if the file differs.
pub(crate) fn write_or_check(path: &Path, text: &str, check: bool) -> Result<()> {
    let root = root();
    let shown = path.strip_prefix(&root).unwrap_or(path).display();
    if check {
        let old = std::fs::read_to_string(path).with_context(|| format!("reading {shown}"))?;
        if old != text {
            bail!("{shown} is out of date; run the command without --check and commit the result");
        }
        println!("{shown} is up to date");
    } else {
        std::fs::write(path, text).with_context(|| format!("writing {shown}"))?;
        println!("wrote {shown}");
    }
    Ok(())
}

fn gen_aero(check: bool) -> Result<()> {
    let text = rlv_aero::winged_cone::database_ron();
    let path = root().join("crates/rlv-aero/data/winged-cone.aero.ron");
    write_or_check(&path, &text, check)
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
        for task in [&[][..], &["reproduce"], &["gen-aero"]] {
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
