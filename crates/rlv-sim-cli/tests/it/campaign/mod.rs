//! Campaigns through the `rlv-sim` command: the same bytes for any thread count, a prefix is
//! the same runs, a rerun reproduces its row bit for bit, the tables agree, bad campaigns are
//! refused before anything runs with the field and the fix, shards merge into the
//! single-process bytes.
//!
//! - `tables`: the bytes of a campaign for any thread count and prefix, and what its tables hold;
//! - `rerun`: a rerun bit for bit, and `check` of a campaign;
//! - `mistakes`: campaigns, thread counts and folders refused before anything runs;
//! - `shards`: shards, merge, resume, and the shard arguments;
//! - `interrupt`: a campaign stopped by a signal.

mod interrupt;
mod mistakes;
mod rerun;
mod shards;
mod tables;

use crate::common::*;
use std::path::{Path, PathBuf};

/// A fresh folder with two short designs (the realistic proposed design and the designed SMC,
/// 1 s each) and a campaign over them.
pub(super) fn setup(name: &str, campaign: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (file, out) in [
        ("scenarios/realistic/proposed.ron", "proposed.ron"),
        ("scenarios/realistic/smc-designed.ron", "smc.ron"),
    ] {
        let text = std::fs::read_to_string(root().join(file))
            .unwrap()
            .replace("duration_s: 40.0", "duration_s: 1.0");
        std::fs::write(d.join(out), text).unwrap();
    }
    std::fs::write(d.join("campaign.ron"), campaign).unwrap();
    d
}

pub(super) const CAMPAIGN: &str = r#"Campaign(
    name: "test",
    scenarios: ["proposed.ron", "smc.ron"],
    runs: 6,
    seed: 11,
    dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
        (name: "dw", path: "disturbances.d_w_amplitude_ftlbf", distribution: TruncatedNormal(mean: 1.0e6, std: 3.0e5, low: 0.2e6, high: 2.0e6)),
        (name: "noise", path: "devices.seed", distribution: Seed),
        (name: "mode1", path: "disturbances.mode_frequency_scale[0]", distribution: LogUniform(low: 0.8, high: 1.25)),
        (name: "l0", path: "controller.outer_surface.l0", distribution: Uniform(low: 0.9, high: 1.0), only: ["realistic-proposed"]),
    ],
    requirements: [
        Completes(name: "completes"),
        AtMost(name: "tight", metric: "channels.*.max_error_deg", limit: 0.5),
    ],
    retention: (series_every_s: 0.1, worst: 1, worst_by: "channels.*.rms_error_deg", failures: 2),
)"#;

pub(super) fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
