//! `cargo xtask reproduce [--check]`: the reproduction of `rlv-reproduce`, run on this
//! checkout, its progress printed, and the PNG copies of the figures the README shows.

use std::path::Path;

use anyhow::{bail, Result};
use rlv_reproduce::{Options, Progress};

/// At most this many differences are shown when `--check` fails.
const SHOWN_DIFFERENCES: usize = 40;

/// Runs the reproduction (writing `docs/` and `out/reproduction/`), or with `check` compares
/// it with what is committed; then renders the README's figures as PNG.
pub fn run(root: &Path, check: bool) -> Result<()> {
    let mut print = |p: Progress<'_>| println!("{p}");
    if check {
        return compare(root, &mut print);
    }
    let options = Options {
        trajectories: Some(root.join("out/reproduction")),
        ..Options::default()
    };
    rlv_reproduce::run(root, &options, &mut print)?.write(root)?;
    println!(
        "wrote docs/reproduction.md, docs/figures/*.svg, docs/data/*.json and out/reproduction/*/"
    );
    let dir = root.join("docs/figures");
    for stem in rlv_reproduce::README_PNG {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))?;
        crate::png::to_png(&svg, &dir.join(format!("{stem}.png")))?;
    }
    Ok(())
}

/// `--check`: fails listing the differences from what is committed.
fn compare(root: &Path, print: &mut dyn FnMut(Progress<'_>)) -> Result<()> {
    let found = rlv_reproduce::check(root, print)?;
    if !found.is_empty() {
        let shown: Vec<String> = found
            .iter()
            .take(SHOWN_DIFFERENCES)
            .map(ToString::to_string)
            .collect();
        bail!(
            "the reproduction differs from what is committed; {} difference(s):\n{}\nrun `cargo xtask reproduce` and review the change",
            found.len(),
            shown.join("\n")
        );
    }
    println!("the reproduction matches docs/data and docs/reproduction.md");
    Ok(())
}
