//! `manifest.json`: what produced the results and how to reproduce them, written and read.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::OwnFile;
use crate::error::{CampaignError, ResultsProblem, TableError};
use crate::spec::Prepared;
use crate::supplied::{Controllers, SuppliedEntry};
use rlv_files::AtomicFile;

/// A design's results over the campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// The design.
    pub design: String,
    /// Runs.
    pub runs: u64,
    /// Runs that met every requirement.
    pub passed: u64,
    /// Per requirement, the runs that met it.
    pub requirement_passed: Vec<u64>,
    /// Runs that stopped before their end.
    pub stopped: u64,
}

/// A trajectory kept, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Retained {
    /// The design.
    pub design: String,
    /// The run.
    pub run: u64,
    /// `failure` or `worst`.
    pub reason: String,
    /// The file, relative to the results folder.
    pub file: String,
    /// Whether it holds every sample (the campaign's `retention.full_rate`); `false`: every
    /// `log_every`-th, the rows `rlv-sim run` writes. A manifest written before the choice
    /// existed lacks it, and its trajectories hold every sample.
    #[serde(default = "every_sample")]
    pub full_rate: bool,
}

/// The `full_rate` of a kept trajectory in a manifest that does not say: every sample, as
/// every trajectory was kept before the choice existed.
fn every_sample() -> bool {
    true
}

/// `manifest.json`: what produced the results and how to reproduce them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The campaign's name.
    pub campaign: String,
    /// Its description.
    pub description: String,
    /// The version of `rlv-sim` that ran it.
    pub version: String,
    /// The campaign file, as given on the command line.
    pub campaign_file: String,
    /// SHA-256 of the campaign file, then of each scenario file.
    pub hashes: Vec<FileHash>,
    /// The master seed.
    pub master_seed: u64,
    /// The planned runs.
    pub runs: u64,
    /// The runs done: runs 0..runs_done of a whole campaign; of a shard, the first runs_done
    /// of its assigned runs.
    pub runs_done: u64,
    /// The runs asked for: the campaign's `runs`, or `--runs N` (for a shard, of the campaign
    /// that was split).
    pub requested_runs: u64,
    /// Whether every requested run was done (false after an interruption).
    pub complete: bool,
    /// `Plain` or `LatinHypercube`.
    pub sampling: String,
    /// The designs' scenario names, in the tables' order.
    pub designs: Vec<String>,
    /// Each design's timing and integrator.
    pub design_timing: Vec<DesignTiming>,
    /// The dispersions.
    pub dispersions: Vec<DispersionEntry>,
    /// The requirements.
    pub requirements: Vec<RequirementEntry>,
    /// The coarse series period, s.
    pub series_every_s: f64,
    /// The trajectories kept.
    pub retained: Vec<Retained>,
    /// Pass counts per design.
    pub tallies: Vec<Tally>,
    /// Every file the campaign wrote into this folder but the manifest (its tables and kept
    /// trajectories), with its size and SHA-256: what [`verify`](super::verify) checks before
    /// anything reads them.
    pub files: Vec<OwnFile>,
    /// The files a report or a rerun added to the folder since, likewise recorded: the
    /// folder's own, retired with it when a new campaign replaces it.
    pub added: Vec<OwnFile>,
    /// Wall time of the campaign, s (filled by the command; not part of the results).
    #[serde(default)]
    pub wall_time_s: Option<f64>,
    /// The designs that ran with a controller supplied by the caller, and what the caller said
    /// of it ([`crate::supplied`]); absent when every design ran its scenario's own.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub controllers: Vec<SuppliedEntry>,
    /// The part of the campaign these results hold, when they are a shard or a resume (absent
    /// for a whole campaign, and for merged results).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardEntry>,
}

/// The part of a campaign a shard's results hold.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardEntry {
    /// `i/N` for shard *i* of *N*, `resume` for the runs a resume did.
    pub label: String,
    /// The runs assigned, as half-open ranges `[first, end)` in increasing order.
    pub runs: Vec<[u64; 2]>,
    /// The runs of the whole campaign that was split (its `runs`, or `--runs N`).
    pub of_runs: u64,
}

/// A file and its SHA-256.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileHash {
    /// The file, as the campaign names it.
    pub file: String,
    /// Its SHA-256, hex.
    pub sha256: String,
}

/// A design's timing, as run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignTiming {
    /// The design.
    pub design: String,
    /// Its scenario file.
    pub file: String,
    /// The integrator.
    pub integrator: String,
    /// Sample time, s.
    pub sample_time_s: f64,
    /// RK4 steps per sample.
    pub plant_substeps: u32,
    /// Duration, s.
    pub duration_s: f64,
}

/// A dispersion, as run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionEntry {
    /// Its name.
    pub name: String,
    /// Its field path.
    pub path: String,
    /// Its distribution, in words.
    pub distribution: String,
    /// The designs it applies to (empty: all).
    pub only: Vec<String>,
    /// Marked as acting on nothing in the designs it applies to.
    #[serde(default)]
    pub intentionally_inert: bool,
    /// What it does to each design it applies to, as checked before the runs (empty in a
    /// manifest written before the check existed).
    #[serde(default)]
    pub effects: Vec<crate::effect::DispersionEffect>,
}

/// A requirement, as evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementEntry {
    /// Its name.
    pub name: String,
    /// What it asks.
    pub description: String,
    /// The bound it sets on a metric (`None` for [`Completes`](crate::Requirement::Completes),
    /// and in a manifest written before bounds were recorded): what the report draws as the
    /// requirement's threshold and counts failures by.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound: Option<RequirementBound>,
}

/// The bound of an [`AtMost`](crate::Requirement::AtMost) or
/// [`AtLeast`](crate::Requirement::AtLeast) requirement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementBound {
    /// The metric pattern (`channels.*.rms_error_deg`).
    pub metric: String,
    /// The limit, in the metric's unit.
    pub limit: f64,
    /// Whether the metric must be at most the limit (`false`: at least).
    pub at_most: bool,
}

/// The manifest of the campaign `p` run from `campaign_file` (without wall time or shard), of
/// `requested` runs of which `done` were done, with its `files`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn manifest(
    p: &Prepared,
    campaign_file: &str,
    requested: u64,
    done: u64,
    complete: bool,
    retained: Vec<Retained>,
    tallies: Vec<Tally>,
    files: Vec<OwnFile>,
) -> Manifest {
    Manifest {
        campaign: p.campaign.name.clone(),
        description: p.campaign.description.clone(),
        version: env!("CARGO_PKG_VERSION").into(),
        campaign_file: campaign_file.into(),
        hashes: p
            .hashes
            .iter()
            .map(|(file, sha256)| FileHash {
                file: file.clone(),
                sha256: sha256.clone(),
            })
            .collect(),
        master_seed: p.campaign.seed,
        runs: u64::from(p.campaign.runs.get()),
        runs_done: done,
        requested_runs: requested,
        complete,
        sampling: p.campaign.sampling.to_string(),
        designs: p.designs.iter().map(|d| d.name.clone()).collect(),
        design_timing: p
            .designs
            .iter()
            .map(|d| DesignTiming {
                design: d.name.clone(),
                file: d.file.display().to_string(),
                integrator: "classical Runge-Kutta (RK4), fixed step".into(),
                sample_time_s: d.scenario.sample_time_s.get(),
                plant_substeps: d.scenario.plant_substeps.get(),
                duration_s: d.scenario.duration_s.get(),
            })
            .collect(),
        dispersions: p
            .campaign
            .dispersions
            .iter()
            .enumerate()
            .map(|(k, d)| DispersionEntry {
                name: d.name.clone(),
                path: d.path.clone(),
                distribution: d.distribution.to_string(),
                only: d.only.clone(),
                intentionally_inert: d.intentionally_inert,
                effects: p.effects_of(k),
            })
            .collect(),
        requirements: p
            .campaign
            .requirements
            .iter()
            .map(|r| RequirementEntry {
                name: r.name().to_owned(),
                description: r.describe(),
                bound: match r {
                    crate::Requirement::Completes { .. } => None,
                    crate::Requirement::AtMost { metric, limit, .. } => Some(RequirementBound {
                        metric: metric.clone(),
                        limit: *limit,
                        at_most: true,
                    }),
                    crate::Requirement::AtLeast { metric, limit, .. } => Some(RequirementBound {
                        metric: metric.clone(),
                        limit: *limit,
                        at_most: false,
                    }),
                },
            })
            .collect(),
        series_every_s: p.campaign.retention.series_every_s.get(),
        retained,
        tallies,
        files,
        added: Vec::new(),
        wall_time_s: None,
        controllers: p.controllers.entries(),
        shard: None,
    }
}

/// Writes `dir/manifest.json` (renamed into place when complete).
pub fn write_manifest(dir: &Path, manifest: &Manifest) -> Result<(), CampaignError> {
    let path = dir.join("manifest.json");
    let io = |source| CampaignError::Io {
        path: path.display().to_string(),
        what: "writing the manifest",
        source,
    };
    let mut f = AtomicFile::create(&path).map_err(io)?;
    let text = serde_json::to_string_pretty(manifest).map_err(|e| CampaignError::Table {
        path: path.display().to_string(),
        source: TableError::Json(e),
    })?;
    std::io::Write::write_all(&mut f, text.as_bytes()).map_err(io)?;
    std::io::Write::write_all(&mut f, b"\n").map_err(io)?;
    f.commit().map_err(io)?;
    Ok(())
}

/// Reads `dir/manifest.json`: the one reader of the manifest, for the campaign's own commands
/// and for the report alike. Every field this version writes must be there (a manifest of an
/// older version, or one made by hand without them, is refused as not of this version); keys
/// it does not know are ignored.
pub fn read_manifest(dir: &Path) -> Result<Manifest, CampaignError> {
    let path = dir.join("manifest.json");
    let text = rlv_files::read_text(&path).map_err(|source| CampaignError::Input {
        file: path.display().to_string(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|error| CampaignError::Results {
        path: path.display().to_string(),
        problem: ResultsProblem::ManifestVersion { error },
    })
}

/// Whether two lists of file hashes are of the same files: the same contents in the same
/// order, however their paths were written (`./c.ron`, `/abs/c.ron`).
pub(crate) fn same_contents(a: &[FileHash], b: &[FileHash]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.sha256 == y.sha256)
}

/// Refuses a campaign whose files do not hash as they did when `manifest`'s results were made
/// (compared by content: the paths may be written differently).
pub(crate) fn check_hashes(p: &Prepared, manifest: &Manifest) -> Result<(), CampaignError> {
    let (now, then) = (p.hashes.len(), manifest.hashes.len());
    if now != then {
        let shorter = now.min(then);
        let differing = if now > then {
            p.hashes[shorter..].iter().map(|h| h.0.clone()).collect()
        } else {
            manifest.hashes[shorter..]
                .iter()
                .map(|h| h.file.clone())
                .collect()
        };
        return Err(CampaignError::Results {
            path: p.hashes.first().map_or_else(String::new, |h| h.0.clone()),
            problem: ResultsProblem::InputsDiffer {
                then,
                now,
                differing,
            },
        });
    }
    check_controllers(&p.file.display().to_string(), &p.controllers, manifest)?;
    for (now, then) in p.hashes.iter().zip(&manifest.hashes) {
        if now.1 != then.sha256 {
            return Err(CampaignError::Results {
                path: now.0.clone(),
                problem: ResultsProblem::InputChanged {
                    then: then.sha256.clone(),
                    now: now.1.clone(),
                },
            });
        }
    }
    Ok(())
}

/// Refuses results made with other supplied controllers than `controllers` (by design and
/// description, in any order); `file` is the campaign file, named in the error.
pub(crate) fn check_controllers(
    file: &str,
    controllers: &Controllers,
    manifest: &Manifest,
) -> Result<(), CampaignError> {
    let mut now = controllers.entries();
    let mut then = manifest.controllers.clone();
    now.sort_by(|a, b| a.design.cmp(&b.design));
    then.sort_by(|a, b| a.design.cmp(&b.design));
    if now == then {
        return Ok(());
    }
    let words = |v: &[SuppliedEntry]| {
        v.iter()
            .map(|e| format!("{} ({})", e.design, e.controller))
            .collect()
    };
    Err(CampaignError::Results {
        path: file.to_owned(),
        problem: ResultsProblem::ControllersDiffer {
            then: words(&then),
            now: words(&now),
        },
    })
}
