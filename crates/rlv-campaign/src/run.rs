//! Running a prepared campaign: the runs in parallel and in order, the tables, the retained
//! trajectories, the manifest; and the rerun of one run.

use std::path::{Path, PathBuf};

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rayon::prelude::*;
use rlv_dynamics::{idx, RlvInput, State};
use serde::{Deserialize, Serialize};

use crate::shard::{self, Shard};
use crate::spec::{Prepared, Requirement};
use crate::table::{self, RunRow, RunsWriter, SeriesRow, SeriesWriter};
use crate::{chain, CampaignError};
use rlv_files::AtomicFile;
use rlv_output::ParquetRecorder;
use rlv_sim::run_scenario_watched;

/// Runs handed to the threads at a time: results are written in run order after each chunk,
/// so memory holds one chunk whatever the run count, and the chunk does not depend on the
/// thread count (the files are the same bytes for any `--jobs`).
pub const CHUNK_RUNS: u64 = 32;

/// The most threads a campaign starts. Each holds a simulation and its buffers, and no machine
/// a campaign runs on has more cores than this; a larger count is a mistake, refused before
/// anything is written. A campaign never starts more threads than it has runs.
pub const MAX_JOBS: usize = 1024;

/// How to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// Run only the first N runs (a prefix of the campaign); `None`: every planned run.
    pub runs: Option<u64>,
    /// Threads (0: rayon's default, one per core).
    pub jobs: usize,
    /// Run only this shard of the runs, into `out/shard-i/` ([`Shard`]); `None`: every run
    /// into `out`.
    pub shard: Option<Shard>,
}

/// Where the campaign is, shown after each chunk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Runs done (every design).
    pub done: u64,
    /// Runs to do.
    pub total: u64,
    /// (run, design) pairs that failed a requirement so far.
    pub failed: u64,
}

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

/// A full-rate trajectory kept, and why.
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
    /// The full-rate trajectories kept.
    pub retained: Vec<Retained>,
    /// Pass counts per design.
    pub tallies: Vec<Tally>,
    /// Wall time of the campaign, s (filled by the command; not part of the results).
    #[serde(default)]
    pub wall_time_s: Option<f64>,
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
}

/// A requirement, as evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RequirementEntry {
    /// Its name.
    pub name: String,
    /// What it asks.
    pub description: String,
}

/// The coarse series of one run: every `every`-th sample.
struct SeriesProbe {
    every: u64,
    rows: Vec<SeriesRow>,
}

impl Probe<State, RlvInput> for SeriesProbe {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if r.k.is_multiple_of(self.every) {
            let x = &r.x;
            let e = |i: usize, j: usize| (x[i] - r.reference.omega_d[j]).to_degrees();
            let u = r.control.u;
            self.rows.push((
                r.t,
                [
                    e(idx::ALPHA, 0),
                    e(idx::BETA, 1),
                    e(idx::MU, 2),
                    u[0],
                    u[1],
                    u[2],
                    x[idx::ETA],
                    x[idx::ETA + 1],
                    x[idx::ETA + 2],
                ],
            ));
        }
        Ok(Flow::Continue)
    }
}

/// A row for a run whose scenario could not be made or built.
fn invalid_row(p: &Prepared, run: u64, design: usize, values: &[f64], message: String) -> RunRow {
    RunRow {
        run,
        design,
        values: values.to_vec(),
        completed: false,
        stop_kind: Some("invalid".into()),
        stop_time_s: Some(0.0),
        stop_message: Some(message),
        metrics: vec![None; p.metrics.len()],
        requirements: vec![false; p.campaign.requirements.len()],
    }
}

/// Runs one design in one run: its row, and its coarse series; `trajectory` also records every
/// sample as Parquet.
pub(crate) fn run_one(
    p: &Prepared,
    run: u64,
    design: usize,
    values: &[f64],
    trajectory: Option<&Path>,
) -> Result<(RunRow, Vec<SeriesRow>), CampaignError> {
    let d = &p.designs[design];
    let s = match p.scenario(design, values) {
        Ok(s) => s,
        Err(m) => return Ok((invalid_row(p, run, design, values, m), Vec::new())),
    };
    let file = d.file.display().to_string();
    let built = match s.build(&file, d.file.parent().unwrap_or(Path::new("."))) {
        Ok(b) => b,
        Err(e) => return Ok((invalid_row(p, run, design, values, chain(&e)), Vec::new())),
    };
    let mut series = SeriesProbe {
        every: d.series_every,
        rows: Vec::new(),
    };
    let report = match trajectory {
        None => run_scenario_watched(&s, &built, &mut (), &mut series),
        Some(path) => {
            let io = |source| CampaignError::Io {
                path: path.display().to_string(),
                what: "writing the trajectory",
                source,
            };
            let f = AtomicFile::create(path).map_err(io)?;
            let mut rec = ParquetRecorder::new(&built.plant, f, &s.name).map_err(|e| {
                CampaignError::Table {
                    path: path.display().to_string(),
                    message: chain(&e),
                }
            })?;
            let report = run_scenario_watched(&s, &built, &mut (), &mut (&mut series, &mut rec));
            let f = rec.finish().map_err(|e| CampaignError::Table {
                path: path.display().to_string(),
                message: chain(&e),
            })?;
            f.commit().map_err(io)?;
            report
        }
    };
    let summary = &report.summary;
    let mut metrics = vec![None; p.metrics.len()];
    for (k, v) in table::flatten(summary) {
        if let Some(&i) = p.metric_columns.get(&k) {
            metrics[i] = v.filter(|x| x.is_finite());
        }
    }
    let requirements = p
        .campaign
        .requirements
        .iter()
        .zip(&p.patterns)
        .map(|(r, pat)| match (r, pat) {
            (Requirement::Completes { .. }, _) => summary.completed,
            (Requirement::AtMost { limit, .. }, Some(pat)) => {
                pat.max(&metrics).is_some_and(|v| v <= *limit)
            }
            (Requirement::AtLeast { limit, .. }, Some(pat)) => {
                pat.min(&metrics).is_some_and(|v| v >= *limit)
            }
            _ => false,
        })
        .collect();
    let stop = summary.stop.as_ref();
    let row = RunRow {
        run,
        design,
        values: values.to_vec(),
        completed: summary.completed,
        stop_kind: stop.map(|s| {
            serde_json::to_value(s.kind)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_else(|| "other".into())
        }),
        stop_time_s: stop.map(|s| s.t_s),
        stop_message: stop.map(|s| s.message.clone()),
        metrics,
        requirements,
    };
    Ok((row, series.rows))
}

/// What one design in one run gives: its row and its coarse series.
type RunOutput = (RunRow, Vec<SeriesRow>);

/// The score ranking the worst runs: the largest `worst_by` value, +∞ without one.
fn score(p: &Prepared, row: &RunRow) -> f64 {
    p.worst_by.max(&row.metrics).unwrap_or(f64::INFINITY)
}

/// The trajectory file of a kept run, relative to the results folder.
pub fn trajectory_name(design: &str, run: u64) -> String {
    format!("trajectories/{design}-run{run:06}.parquet")
}

/// The results of a campaign run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The manifest as written (without wall time).
    pub manifest: Manifest,
    /// The folder the results are in (`out`, or `out/shard-i` for a shard).
    pub dir: PathBuf,
}

/// The tallies and the runs to keep at full rate, kept as rows arrive in run order: the same
/// bookkeeping for a campaign, a shard and a merge, so merged results keep the same runs.
pub(crate) struct Books {
    pub(crate) tallies: Vec<Tally>,
    worst: Vec<Vec<(f64, u64)>>,
    failures: Vec<Vec<u64>>,
    /// (run, design) pairs that failed a requirement.
    pub(crate) failed: u64,
}

impl Books {
    pub(crate) fn new(p: &Prepared) -> Self {
        let n = p.designs.len();
        Self {
            tallies: p
                .designs
                .iter()
                .map(|d| Tally {
                    design: d.name.clone(),
                    runs: 0,
                    passed: 0,
                    requirement_passed: vec![0; p.campaign.requirements.len()],
                    stopped: 0,
                })
                .collect(),
            worst: vec![Vec::new(); n],
            failures: vec![Vec::new(); n],
            failed: 0,
        }
    }

    /// Counts a row (rows in run order).
    pub(crate) fn add(&mut self, p: &Prepared, row: &RunRow) {
        let retention = &p.campaign.retention;
        let t = &mut self.tallies[row.design];
        t.runs += 1;
        t.passed += u64::from(row.pass());
        t.stopped += u64::from(!row.completed);
        for (c, ok) in t.requirement_passed.iter_mut().zip(&row.requirements) {
            *c += u64::from(*ok);
        }
        if !row.pass() {
            self.failed += 1;
            if self.failures[row.design].len() < retention.failures as usize {
                self.failures[row.design].push(row.run);
            }
        }
        let w = &mut self.worst[row.design];
        w.push((score(p, row), row.run));
        // Largest score first; the earlier run first among equal scores.
        w.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        w.truncate(retention.worst as usize);
    }

    /// The runs to keep at full rate: per design, the first failures then the worst runs not
    /// already kept, as (design, run, reason).
    pub(crate) fn kept(&self) -> Vec<(usize, u64, &'static str)> {
        let mut out = Vec::new();
        for d in 0..self.tallies.len() {
            let mut keep: Vec<(u64, &str)> =
                self.failures[d].iter().map(|r| (*r, "failure")).collect();
            for (_, r) in &self.worst[d] {
                if !keep.iter().any(|(k, _)| k == r) {
                    keep.push((*r, "worst"));
                }
            }
            out.extend(keep.into_iter().map(|(r, why)| (d, r, why)));
        }
        out
    }
}

/// The run indices of `ranges` in chunks of at most [`CHUNK_RUNS`], in order.
pub(crate) fn chunks(ranges: &[[u64; 2]]) -> impl Iterator<Item = Vec<u64>> + '_ {
    let mut runs = ranges.iter().flat_map(|[a, b]| *a..*b).peekable();
    std::iter::from_fn(move || {
        runs.peek()?;
        Some(runs.by_ref().take(CHUNK_RUNS as usize).collect())
    })
}

/// Creates `out` (and its `trajectories/`) and removes the results of an earlier campaign in
/// it: the tables, the manifest and the kept trajectories (shard folders in it are left).
pub(crate) fn fresh_results_folder(out: &Path) -> Result<(), CampaignError> {
    let io = |path: &Path, what: &'static str| {
        let path = path.display().to_string();
        move |source| CampaignError::Io { path, what, source }
    };
    not_someone_elses(out)?;
    std::fs::create_dir_all(out.join("trajectories"))
        .map_err(io(out, "creating the results folder"))?;
    for stale in RESULT_FILES {
        rlv_files::remove_stale(&out.join(stale)).map_err(io(out, "removing an earlier result"))?;
    }
    // The trajectories kept by an earlier campaign in this folder.
    let kept = out.join("trajectories");
    let entries = std::fs::read_dir(&kept).map_err(io(&kept, "listing the kept trajectories"))?;
    for entry in entries {
        let path = entry
            .map_err(io(&kept, "listing the kept trajectories"))?
            .path();
        if path.extension().is_some_and(|e| e == "parquet") {
            rlv_files::remove_stale(&path).map_err(io(&path, "removing an earlier result"))?;
        }
    }
    Ok(())
}

/// The files a campaign writes at the top of its results folder (and replaces there).
const RESULT_FILES: [&str; 4] = [
    "runs.csv",
    "runs.parquet",
    "series.parquet",
    "manifest.json",
];

/// Refuses a results folder that is not one: an empty path, or a folder that holds files a
/// campaign would replace (`runs.csv`, `trajectories/*.parquet`, …) but no campaign
/// `manifest.json` of this version, so that `--out .` in a folder of the user's own
/// `runs.csv` does not delete it. A new or empty folder, a campaign's own results and a
/// folder of shards (whose files are in subfolders) are accepted.
fn not_someone_elses(out: &Path) -> Result<(), CampaignError> {
    let refuse = |problem: String| CampaignError::Results {
        path: out.display().to_string(),
        problem,
    };
    if out.as_os_str().is_empty() {
        return Err(refuse(
            "the results folder is an empty path: give a new or empty folder".into(),
        ));
    }
    if !out.join("manifest.json").exists() || read_manifest(out).is_err() {
        let mut found: Vec<String> = RESULT_FILES
            .iter()
            .filter(|f| out.join(f).exists())
            .map(|f| f.to_string())
            .collect();
        if let Ok(entries) = std::fs::read_dir(out.join("trajectories")) {
            let parquet = entries
                .flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
                .count();
            if parquet > 0 {
                found.push(format!("trajectories/ ({parquet} .parquet files)"));
            }
        }
        if !found.is_empty() {
            return Err(refuse(format!(
                "holds {} but no campaign manifest.json of this version, so it is not a campaign's results folder and a campaign here would replace them: give a new or empty folder, or remove them (an unfinished campaign's files included)",
                found.join(", ")
            )));
        }
    }
    Ok(())
}

/// The runs and series writers of a campaign's tables in `out`.
pub(crate) fn writers(
    p: &Prepared,
    out: &Path,
) -> Result<(RunsWriter, SeriesWriter), CampaignError> {
    let designs: Vec<String> = p.designs.iter().map(|d| d.name.clone()).collect();
    let dispersions: Vec<(String, String)> = p
        .campaign
        .dispersions
        .iter()
        .map(|d| (d.name.clone(), d.path.clone()))
        .collect();
    let requirement_names: Vec<String> = p
        .campaign
        .requirements
        .iter()
        .map(|r| r.name().to_owned())
        .collect();
    let runs = RunsWriter::create(
        out,
        &p.campaign.name,
        &designs,
        &dispersions,
        &p.metrics,
        &requirement_names,
    )?;
    let series = SeriesWriter::create(out, &p.campaign.name, &designs)?;
    Ok((runs, series))
}

/// Writes the full-rate trajectories of the runs `books` keeps into `out/trajectories/`: copied
/// from `found` where a shard already has one (the same bits), run again otherwise (a run is a
/// function of its index). The manifest's list of them.
pub(crate) fn keep_trajectories(
    p: &Prepared,
    out: &Path,
    books: &Books,
    found: &dyn Fn(&str) -> Option<PathBuf>,
) -> Result<Vec<Retained>, CampaignError> {
    let mut retained = Vec::new();
    for (d, run, reason) in books.kept() {
        let name = &p.designs[d].name;
        let file = trajectory_name(name, run);
        let target = out.join(&file);
        match found(&file) {
            Some(source) => {
                let io = |source| CampaignError::Io {
                    path: target.display().to_string(),
                    what: "copying a kept trajectory",
                    source,
                };
                let mut to = AtomicFile::create(&target).map_err(io)?;
                let mut from = std::fs::File::open(&source).map_err(io)?;
                std::io::copy(&mut from, &mut to).map_err(io)?;
                to.commit().map_err(io)?;
            }
            None => {
                run_one(p, run, d, &p.values(run), Some(&target))?;
            }
        }
        retained.push(Retained {
            design: name.clone(),
            run,
            reason: reason.into(),
            file,
        });
    }
    Ok(retained)
}

/// Writes a chunk's rows and their coarse series (each `(run, design, rows)`), in order.
pub(crate) fn write_chunk(
    runs: &mut RunsWriter,
    series: &mut SeriesWriter,
    rows: &[RunRow],
    chunk_series: &[(u64, usize, Vec<SeriesRow>)],
) -> Result<(), CampaignError> {
    runs.write(rows)?;
    let refs: Vec<(u64, usize, &[SeriesRow])> = chunk_series
        .iter()
        .map(|(r, d, s)| (*r, *d, s.as_slice()))
        .collect();
    series.write(&refs)
}

/// Runs the first `options.runs` runs (or all) of the campaign into `out`: `runs.csv`,
/// `runs.parquet`, `series.parquet`, `trajectories/` and `manifest.json`, each renamed into
/// place when complete. With `options.shard` = shard *i* of *N*, only that shard's runs
/// ([`Shard::runs`]) into `out/shard-i/`, which is written as `out/.shard-i.partial/` and
/// renamed into place when its manifest is written, so a killed task leaves no folder that
/// looks like a shard. `progress` is shown after each chunk; `stop` is asked between chunks
/// and ends the campaign early with the runs done so far written (`complete: false`).
pub fn run_campaign(
    p: &Prepared,
    campaign_file: &str,
    out: &Path,
    options: Options,
    progress: &mut dyn FnMut(Progress),
    stop: &dyn Fn() -> bool,
) -> Result<Outcome, CampaignError> {
    let planned = u64::from(p.campaign.runs.get());
    let total = options.runs.unwrap_or(planned);
    if total == 0 {
        return Err(CampaignError::Selection {
            problem: "--runs 0: run at least one".into(),
        });
    }
    if total > planned && p.campaign.sampling == crate::Sampling::LatinHypercube {
        return Err(CampaignError::Selection {
            problem: format!(
                "--runs {total} is more than the {planned} planned runs of this Latin-hypercube campaign: its strata are cut for {planned} runs; raise `runs` in the file"
            ),
        });
    }
    match options.shard {
        None => run_ranges(
            p,
            campaign_file,
            out,
            &[[0, total]],
            None,
            options.jobs,
            progress,
            stop,
        ),
        Some(s) => {
            let range = s.runs(total)?;
            let entry = ShardEntry {
                label: s.to_string(),
                runs: vec![[range.start, range.end]],
                of_runs: total,
            };
            shard::run_into_folder(out, &s.folder(), |dir| {
                run_ranges(
                    p,
                    campaign_file,
                    dir,
                    &entry.runs.clone(),
                    Some(entry),
                    options.jobs,
                    progress,
                    stop,
                )
            })
        }
    }
}

/// Runs the runs of `ranges` into `out` (see [`run_campaign`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_ranges(
    p: &Prepared,
    campaign_file: &str,
    out: &Path,
    ranges: &[[u64; 2]],
    shard: Option<ShardEntry>,
    jobs: usize,
    progress: &mut dyn FnMut(Progress),
    stop: &dyn Fn() -> bool,
) -> Result<Outcome, CampaignError> {
    let total: u64 = ranges.iter().map(|[a, b]| b - a).sum();
    if jobs > MAX_JOBS {
        return Err(CampaignError::Selection {
            problem: format!(
                "{jobs} threads: give at most {MAX_JOBS} (one per core is the default)"
            ),
        });
    }
    fresh_results_folder(out)?;
    let (mut runs, mut series) = writers(p, out)?;
    let threads = usize::try_from(total).map_or(jobs, |t| jobs.min(t.max(1)));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CampaignError::Selection {
            problem: format!("cannot start {jobs} threads: {e}"),
        })?;
    let mut books = Books::new(p);
    let mut done = 0;
    let mut complete = true;
    for chunk in chunks(ranges) {
        if stop() {
            complete = false;
            break;
        }
        let results: Vec<Result<Vec<RunOutput>, CampaignError>> = pool.install(|| {
            chunk
                .par_iter()
                .map(|&run| {
                    let values = p.values(run);
                    (0..p.designs.len())
                        .map(|d| run_one(p, run, d, &values, None))
                        .collect()
                })
                .collect()
        });
        let mut rows = Vec::new();
        let mut chunk_series = Vec::new();
        for r in results {
            for (row, s) in r? {
                books.add(p, &row);
                chunk_series.push((row.run, row.design, s));
                rows.push(row);
            }
        }
        write_chunk(&mut runs, &mut series, &rows, &chunk_series)?;
        done += chunk.len() as u64;
        progress(Progress {
            done,
            total,
            failed: books.failed,
        });
    }
    runs.finish()?;
    series.finish()?;
    let retained = keep_trajectories(p, out, &books, &|_| None)?;
    let mut manifest = manifest(p, campaign_file, done, complete, retained, books.tallies);
    manifest.shard = shard;
    write_manifest(out, &manifest)?;
    Ok(Outcome {
        manifest,
        dir: out.to_path_buf(),
    })
}

pub(crate) fn manifest(
    p: &Prepared,
    campaign_file: &str,
    done: u64,
    complete: bool,
    retained: Vec<Retained>,
    tallies: Vec<Tally>,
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
        complete,
        sampling: format!("{:?}", p.campaign.sampling),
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
            .map(|d| DispersionEntry {
                name: d.name.clone(),
                path: d.path.clone(),
                distribution: d.distribution.to_string(),
                only: d.only.clone(),
            })
            .collect(),
        requirements: p
            .campaign
            .requirements
            .iter()
            .map(|r| RequirementEntry {
                name: r.name().to_owned(),
                description: r.describe(),
            })
            .collect(),
        series_every_s: p.campaign.retention.series_every_s.get(),
        retained,
        tallies,
        wall_time_s: None,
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
        message: e.to_string(),
    })?;
    std::io::Write::write_all(&mut f, text.as_bytes()).map_err(io)?;
    std::io::Write::write_all(&mut f, b"\n").map_err(io)?;
    f.commit().map_err(io)?;
    Ok(())
}

/// Reads `dir/manifest.json`.
pub fn read_manifest(dir: &Path) -> Result<Manifest, CampaignError> {
    let path = dir.join("manifest.json");
    let text = rlv_files::read_text(&path).map_err(|source| CampaignError::Input {
        file: path.display().to_string(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| CampaignError::Results {
        path: path.display().to_string(),
        problem: format!("not a campaign manifest of this version ({e})"),
    })
}

/// Refuses a campaign whose files do not hash as they did when `manifest`'s results were made.
pub(crate) fn check_hashes(p: &Prepared, manifest: &Manifest) -> Result<(), CampaignError> {
    let changed = p.hashes.len() != manifest.hashes.len();
    for (now, then) in p.hashes.iter().zip(&manifest.hashes) {
        if changed || now.1 != then.sha256 {
            return Err(CampaignError::Results {
                path: now.0.clone(),
                problem: format!(
                    "has changed since the campaign ran (SHA-256 {} then, {} now): restore it to rerun, resume or merge these results",
                    then.sha256, now.1
                ),
            });
        }
    }
    Ok(())
}

/// One design of a rerun run, compared with its row.
#[derive(Debug, Clone, PartialEq)]
pub struct Rerun {
    /// The design.
    pub design: String,
    /// The trajectory written, relative to the results folder.
    pub trajectory: String,
    /// The columns whose text differs from the campaign's row (empty: bit for bit the same).
    pub differences: Vec<(String, String, String)>,
}

/// Runs run `run` of the campaign in `dir` again, for every design or the one named, writing
/// its full-rate trajectory to `dir/rerun/`, and compares each row with the campaign's.
/// `campaign_file` replaces the manifest's path to the campaign file (run from another
/// folder); the files must hash as they did.
pub fn rerun(
    dir: &Path,
    run: u64,
    design: Option<&str>,
    campaign_file: Option<&Path>,
) -> Result<Vec<Rerun>, CampaignError> {
    let manifest = read_manifest(dir)?;
    let file =
        campaign_file.map_or_else(|| PathBuf::from(&manifest.campaign_file), Path::to_path_buf);
    let p = Prepared::load(&file)?;
    check_hashes(&p, &manifest)?;
    if manifest.shard.is_none() && run >= manifest.runs_done {
        return Err(CampaignError::Selection {
            problem: format!(
                "--run {run}: the campaign in {} has runs 0 to {}",
                dir.display(),
                manifest.runs_done.saturating_sub(1)
            ),
        });
    }
    let designs: Vec<usize> = match design {
        None => (0..p.designs.len()).collect(),
        Some(name) => match p.designs.iter().position(|d| d.name == name) {
            Some(i) => vec![i],
            None => {
                return Err(CampaignError::Selection {
                    problem: format!(
                        "--design {name}: the campaign's designs are {}",
                        manifest.designs.join(", ")
                    ),
                })
            }
        },
    };
    let rows = read_rows(&dir.join("runs.csv"), run)?;
    if rows.is_empty() {
        return Err(CampaignError::Selection {
            problem: format!(
                "--run {run}: the results in {} have no row for it (a shard holds only its own runs; rerun it from the shard that ran it, or from the merged results)",
                dir.display()
            ),
        });
    }
    let names: Vec<String> = p.designs.iter().map(|d| d.name.clone()).collect();
    let columns = table::run_columns(
        &p.campaign.dispersion_names(),
        &p.metrics,
        &p.campaign
            .requirements
            .iter()
            .map(|r| r.name().to_owned())
            .collect::<Vec<_>>(),
    );
    std::fs::create_dir_all(dir.join("rerun")).map_err(|source| CampaignError::Io {
        path: dir.join("rerun").display().to_string(),
        what: "creating the rerun folder",
        source,
    })?;
    let mut out = Vec::new();
    for d in designs {
        let values = p.values(run);
        let trajectory = format!("rerun/{}-run{run:06}.parquet", names[d]);
        let (row, _) = run_one(&p, run, d, &values, Some(&dir.join(&trajectory)))?;
        let now = table::csv_fields(&row, &names);
        let then = rows.iter().find(|r| r.get(1) == Some(names[d].as_str()));
        let differences = match then {
            None => vec![("design".into(), "(no row)".into(), names[d].clone())],
            Some(then) => columns
                .iter()
                .zip(now.iter().zip(then.iter()))
                .filter(|(_, (a, b))| a != b)
                .map(|(c, (a, b))| (c.clone(), b.to_owned(), a.clone()))
                .collect(),
        };
        out.push(Rerun {
            design: names[d].clone(),
            trajectory,
            differences,
        });
    }
    Ok(out)
}

/// The rows of run `run` in a runs table.
fn read_rows(path: &Path, run: u64) -> Result<Vec<csv::StringRecord>, CampaignError> {
    let bad = |e: csv::Error| CampaignError::Results {
        path: path.display().to_string(),
        problem: format!("cannot read the runs table: {e}"),
    };
    let mut reader = csv::Reader::from_path(path).map_err(bad)?;
    let key = run.to_string();
    let mut rows = Vec::new();
    for r in reader.records() {
        let r = r.map_err(bad)?;
        if r.get(0) == Some(key.as_str()) {
            rows.push(r);
        }
    }
    Ok(rows)
}
