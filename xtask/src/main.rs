//! `cargo xtask`: the project's only automation.
//!
//! - `cargo xtask gen-aero [--check]`: regenerate the Winged-Cone aerodynamic database from the
//!   published polynomials (or check that the committed file is current).
//! - `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures and the
//!   report under `docs/` (or compare a fresh run with what is committed).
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
    }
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
