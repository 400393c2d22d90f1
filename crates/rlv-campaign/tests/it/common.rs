//! What the tests of this binary share: the workspace's root, fresh folders, and a campaign
//! over scenario files of `scenarios/` loaded from its text.

use std::path::{Path, PathBuf};

use rlv_campaign::{CampaignError, Prepared};

/// The workspace's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh folder under the system's temporary directory, named after the test module and
/// `tag`.
pub fn folder(module: &str, tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "rlv-campaign-{module}-{tag}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A campaign named `module` of the `scenarios` (files of `scenarios/`) with `dispersions` as
/// written, loaded (and its folder removed).
pub fn load(
    module: &str,
    tag: &str,
    scenarios: &[&str],
    dispersions: &str,
) -> Result<Prepared, CampaignError> {
    let dir = folder(module, tag);
    let files: Vec<String> = scenarios
        .iter()
        .map(|s| format!("\"{}\"", root().join("scenarios").join(s).display()))
        .collect();
    let text = format!(
        "Campaign(name: \"{module}\", scenarios: [{}], runs: 4, seed: 1, dispersions: [{dispersions}], requirements: [])",
        files.join(", ")
    );
    let path = dir.join("campaign.ron");
    std::fs::write(&path, text).unwrap();
    let out = Prepared::load(&path);
    let _ = std::fs::remove_dir_all(&dir);
    out
}
