//! `cargo run -p own-controller --bin campaign [CAMPAIGN] [OUT]`: a Monte Carlo campaign in
//! which this crate's cascaded PD/PI flies the design `pd-pi` next to the paper's proposed
//! design, on the same dispersed cases (`campaign/campaign.ron` by default, into
//! `out/own-controller-campaign/`): the results folder `rlv-sim campaign` writes, its manifest
//! naming the supplied controller, and `rlv-sim campaign report OUT` reads it.
//!
//! Prints each design's pass count and the controller supplied for `pd-pi`.

use std::path::PathBuf;

use own_controller::{supplied, workspace_file, Gains, CAMPAIGN_DESIGN};
use rlv_campaign::{run_campaign, Halt, Options, Prepared};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1);
    let file = args.next().map_or_else(
        || workspace_file("examples/own-controller/campaign/campaign.ron"),
        PathBuf::from,
    );
    let out = args.next().map_or_else(
        || workspace_file("out/own-controller-campaign"),
        PathBuf::from,
    );
    // Checked before anything runs, the dispersions' effects judged on the PD/PI's runs.
    let p = Prepared::load_with(&file, supplied(CAMPAIGN_DESIGN, Gains::PAPER_CASE))
        .map_err(|e| rlv_campaign::chain(&e))?;
    let options = Options {
        started: Some(std::time::Instant::now()),
        ..Options::default()
    };
    let mut progress = |m: rlv_campaign::Progress| {
        eprintln!("{} of {} runs written; {}", m.done, m.total, m.failures());
    };
    let name = file.display().to_string();
    let o = run_campaign(&p, &name, &out, options, &mut progress, &|| Halt::No)
        .map_err(|e| rlv_campaign::chain(&e))?;
    for t in &o.manifest.tallies {
        println!(
            "{}: {} of {} runs met every requirement",
            t.design, t.passed, t.runs
        );
    }
    for s in &o.manifest.controllers {
        println!("{} flown by {}", s.design, s.controller);
    }
    println!("results in {}", o.dir.display());
    Ok(())
}
