//! `cargo xtask`: the project's only automation.
//!
//! - `cargo xtask gen-aero [--check]`: regenerate the Winged-Cone aerodynamic database from the
//!   published polynomials (or check that the committed file is current).
//! - `cargo xtask reproduce [--check]`: run the reproduction scenarios, write the figures and the
//!   report under `docs/` (or compare a fresh run with what is committed).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

mod reproduce;
mod svg;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let check = args.iter().any(|a| a == "--check");
    match args.first().map(String::as_str) {
        Some("gen-aero") => gen_aero(check),
        Some("reproduce") => reproduce::run(&root(), check),
        _ => bail!("usage: cargo xtask <gen-aero|reproduce> [--check]"),
    }
}

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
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
