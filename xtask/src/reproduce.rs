//! `cargo xtask reproduce [--check]`: the reproduction of `rlv-reproduce`, run on this
//! checkout, and the PNG copies of the figures the README shows.

use std::path::Path;

use anyhow::Result;

/// Runs the reproduction (writing `docs/` and `out/reproduction/`), or with `check` compares
/// it with what is committed; then renders the README's figures as PNG.
pub fn run(root: &Path, check: bool) -> Result<()> {
    rlv_reproduce::run(root, check)?;
    if !check {
        let dir = root.join("docs/figures");
        for stem in rlv_reproduce::README_PNG {
            let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))?;
            crate::png::to_png(&svg, &dir.join(format!("{stem}.png")))?;
        }
    }
    Ok(())
}
