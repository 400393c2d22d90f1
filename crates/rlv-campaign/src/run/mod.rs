//! Running a prepared campaign: the runs in parallel and in order, the tables, the retained
//! trajectories, the manifest; and the rerun of one run.
//!
//! - [`manifest`](Manifest): `manifest.json`, written and read;
//! - `one`: one design of one run, and the bookkeeping of the runs whose trajectories are kept;
//! - [`progress`](Watch): what a running campaign tells its caller;
//! - `folder`: the results folder held ([`hold`]), its files verified ([`verify`]), and replaced
//!   only when the new campaign is complete;
//! - [`rerun`]: one run again, compared with its row.

mod folder;
mod manifest;
mod one;
mod progress;
mod rerun;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

pub use folder::{add_files, hold, own_file, verify, OwnFile};
pub(crate) use folder::{preflight, result_files, Stage};
pub(crate) use manifest::{check_controllers, check_hashes, manifest, same_contents};
pub use manifest::{
    read_manifest, write_manifest, DesignTiming, DispersionEntry, FileHash, Manifest,
    RequirementBound, RequirementEntry, Retained, ShardEntry, Tally,
};
pub use one::trajectory_name;
pub(crate) use one::{keep_trajectories, run_one, Books};
pub use progress::{Failures, Progress, Watch, Writing};
pub use rerun::{rerun, rerun_with, Rerun};

use crate::error::{CampaignError, SelectionError};
use crate::shard::{self, Shard};
use crate::spec::Prepared;
use crate::table::{RunRow, RunsWriter, SeriesRow, SeriesWriter};
use one::RunOutput;

/// Runs handed to the threads at a time: results are written in run order after each chunk,
/// so memory holds one chunk whatever the run count, and the chunk does not depend on the
/// thread count (the files are the same bytes for any `--jobs`).
pub const CHUNK_RUNS: u64 = 32;

/// The most threads a campaign starts. Each holds a simulation and its buffers, and no machine
/// a campaign runs on has more cores than this; a larger count is a mistake, refused before
/// anything is written. A campaign never starts more threads than it has runs.
pub const MAX_JOBS: usize = 1024;

/// Where a campaign stopped before its end keeps its runs when the results folder holds a
/// complete campaign (which it does not replace): `out/interrupted/`, a results folder of its
/// own that `campaign resume` finishes.
pub const INTERRUPTED: &str = "interrupted";

/// Samples between two questions to [`Halt`] within a run: a run of the paper's 1 ms sample
/// time asks every 0.256 s of simulated time, some milliseconds of computing.
pub const HALT_EVERY: u64 = 256;

/// Whether to stop, asked between runs and every [`HALT_EVERY`] samples within one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub enum Halt {
    /// Go on.
    #[default]
    No,
    /// Stop: the runs under way are abandoned at their next question (their chunk is not
    /// written), and the runs done before are written with their kept trajectories and
    /// `complete: false`.
    Soon,
    /// Stop at once: as `Soon`, and the kept trajectories not yet written are not made (the
    /// manifest lists those that are). The tables are those `Soon` writes.
    Now,
}

/// What a campaign asks whether to stop (it is asked from the runner's threads).
pub type Stop<'a> = &'a (dyn Fn() -> Halt + Sync);

/// How to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Run only the first N runs (a prefix of the campaign); `None`: every planned run.
    pub runs: Option<u64>,
    /// Threads (0: rayon's default, one per core).
    pub jobs: usize,
    /// Run only this shard of the runs, into `out/shard-i/` ([`Shard`]); `None`: every run
    /// into `out`.
    pub shard: Option<Shard>,
    /// When the command started, for the manifest's wall time (`None`: none recorded; the
    /// library reads no clock otherwise).
    pub started: Option<std::time::Instant>,
}

/// The results of a campaign run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The manifest as written (without wall time).
    pub manifest: Manifest,
    /// The folder the results are in (`out`, or `out/shard-i` for a shard).
    pub dir: PathBuf,
}

/// The run indices of `ranges` in chunks of at most [`CHUNK_RUNS`], in order.
pub(crate) fn chunks(ranges: &[[u64; 2]]) -> impl Iterator<Item = Vec<u64>> + '_ {
    let mut runs = ranges.iter().flat_map(|[a, b]| *a..*b).peekable();
    std::iter::from_fn(move || {
        runs.peek()?;
        Some(runs.by_ref().take(CHUNK_RUNS as usize).collect())
    })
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
/// `runs.parquet`, `series.parquet`, `trajectories/` and `manifest.json` (which lists the
/// others with their hashes, [`verify`]), written beside the results already there and put in
/// their place when complete, with `out` held against other commands from start to end
/// ([`hold`]). With `options.shard` = shard *i* of
/// *N*, only that shard's runs ([`Shard::runs`]) into `out/shard-i/`, which is written as
/// `out/.shard-i.partial/` and renamed into place when its manifest is written, so a killed
/// task leaves no folder that looks like a shard; the shards of a campaign share `out`.
/// `progress` is told of each run, each chunk written and the files written after the runs
/// ([`Watch`]; a closure sees each chunk written); `stop` is asked between runs and within them
/// ([`Halt`]) and ends the campaign early with the runs done so far written
/// (`complete: false`; `campaign resume` does the rest).
pub fn run_campaign(
    p: &Prepared,
    campaign_file: &str,
    out: &Path,
    options: Options,
    progress: &mut dyn Watch,
    stop: Stop,
) -> Result<Outcome, CampaignError> {
    let planned = u64::from(p.campaign.runs.get());
    let total = options.runs.unwrap_or(planned);
    if total == 0 {
        return Err(SelectionError::NoRuns.into());
    }
    if total > planned && p.campaign.sampling == crate::Sampling::LatinHypercube {
        return Err(SelectionError::BeyondStrata {
            runs: total,
            planned,
        }
        .into());
    }
    if options.jobs > MAX_JOBS {
        return Err(SelectionError::TooManyJobs { jobs: options.jobs }.into());
    }
    // Shards are merged and resumed by the command line, which has no supplied controller.
    if options.shard.is_some() && !p.controllers.is_empty() {
        let designs = p
            .controllers
            .entries()
            .into_iter()
            .map(|e| e.design)
            .collect();
        return Err(SelectionError::ShardWithSupplied { designs }.into());
    }
    let what = format!("rlv-sim campaign {campaign_file}");
    if !out.as_os_str().is_empty() {
        std::fs::create_dir_all(out).map_err(|source| CampaignError::Io {
            path: out.display().to_string(),
            what: "creating the results folder",
            source,
        })?;
    }
    match options.shard {
        None => {
            let _held = hold(out, rlv_files::LockMode::Exclusive, &what)?;
            let earlier = preflight(out)?;
            let stage = Stage::begin(out)?;
            let mut outcome = run_ranges(
                p,
                campaign_file,
                stage.dir(),
                &[[0, total]],
                None,
                total,
                options,
                progress,
                stop,
            )?;
            // Stopped before its end, it does not replace complete results: it is kept beside
            // them, in `out/interrupted/`, for `campaign resume` to finish.
            if !outcome.manifest.complete && earlier.as_ref().is_some_and(|m| m.complete) {
                outcome.dir = stage.keep_as(INTERRUPTED)?;
                return Ok(outcome);
            }
            stage.commit(&outcome.manifest, earlier.as_ref())?;
            outcome.dir = out.to_path_buf();
            Ok(outcome)
        }
        Some(s) => {
            let range = s.runs(total)?;
            let _shared = hold(out, rlv_files::LockMode::Shared, &what)?;
            let name = s.folder();
            let _mine = rlv_files::FolderLock::acquire_named(
                out,
                &format!(".{name}.lock"),
                rlv_files::LockMode::Exclusive,
                &format!("{what} --shard {s}"),
            )?;
            let entry = ShardEntry {
                label: s.to_string(),
                runs: vec![[range.start, range.end]],
                of_runs: total,
            };
            shard::run_into_folder(out, &name, |dir| {
                run_ranges(
                    p,
                    campaign_file,
                    dir,
                    &entry.runs.clone(),
                    Some(entry),
                    total,
                    options,
                    progress,
                    stop,
                )
            })
        }
    }
}

/// The outputs of the runs of `chunk` (each run's designs in order, `None` for a run abandoned
/// at a stop), computed on `pool` and returned in run order; `ran` is called on this thread with
/// whether each design failed a requirement, as each run is done (in the order they finish).
fn run_chunk(
    p: &Prepared,
    pool: &rayon::ThreadPool,
    chunk: &[u64],
    stop: Stop,
    ran: &mut dyn FnMut(&[bool]),
) -> Vec<Result<Option<Vec<RunOutput>>, CampaignError>> {
    let (tx, rx) = std::sync::mpsc::channel::<Vec<bool>>();
    let mut results = Vec::new();
    pool.in_place_scope(|s| {
        let slot = &mut results;
        s.spawn(move |_| {
            *slot = chunk
                .par_iter()
                .map(|&run| {
                    let values = p.values(run);
                    let r: Result<Option<Vec<RunOutput>>, CampaignError> = (0..p.designs.len())
                        .map(|d| run_one(p, run, d, &values, None, Some(stop)))
                        .collect();
                    if let Ok(Some(outputs)) = &r {
                        // The receiver outlives the senders: a send cannot fail.
                        let _ = tx.send(outputs.iter().map(|(row, _)| !row.pass()).collect());
                    }
                    r
                })
                .collect();
        });
        // Ends when the spawned work is done (or has panicked) and drops its sender.
        for failed in rx {
            ran(&failed);
        }
    });
    results
}

/// Runs the runs of `ranges` of a campaign of `requested` runs into the empty folder `out`
/// (see [`run_campaign`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_ranges(
    p: &Prepared,
    campaign_file: &str,
    out: &Path,
    ranges: &[[u64; 2]],
    shard: Option<ShardEntry>,
    requested: u64,
    options: Options,
    progress: &mut dyn Watch,
    stop: Stop,
) -> Result<Outcome, CampaignError> {
    let total: u64 = ranges.iter().map(|[a, b]| b - a).sum();
    let jobs = options.jobs;
    if jobs > MAX_JOBS {
        return Err(SelectionError::TooManyJobs { jobs }.into());
    }
    std::fs::create_dir_all(out.join("trajectories")).map_err(|source| CampaignError::Io {
        path: out.display().to_string(),
        what: "creating the results folder",
        source,
    })?;
    let (mut runs, mut series) = writers(p, out)?;
    let threads = usize::try_from(total).map_or(jobs, |t| jobs.min(t.max(1)));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|error| CampaignError::Threads { jobs, error })?;
    let mut books = Books::new(p);
    let mut done = 0;
    let mut counts = Progress::start(total, p.designs.iter().map(|d| d.name.clone()));
    let mut complete = true;
    for chunk in chunks(ranges) {
        if stop() != Halt::No {
            complete = false;
            break;
        }
        let results = run_chunk(p, &pool, &chunk, stop, &mut |failed| {
            counts.count(failed);
            progress.ran(&counts);
        });
        let mut outputs = Vec::new();
        for r in results {
            outputs.push(r?);
        }
        // A run abandoned half-way: the chunk is not written, the campaign ends before it.
        let Some(outputs) = outputs.into_iter().collect::<Option<Vec<_>>>() else {
            complete = false;
            break;
        };
        let mut rows = Vec::new();
        let mut chunk_series = Vec::new();
        for (row, s) in outputs.into_iter().flatten() {
            books.add(p, &row);
            chunk_series.push((row.run, row.design, s));
            rows.push(row);
        }
        write_chunk(&mut runs, &mut series, &rows, &chunk_series)?;
        done += chunk.len() as u64;
        progress.written(&counts);
    }
    progress.writing(&Writing::Tables);
    runs.finish()?;
    series.finish()?;
    let retained = keep_trajectories(p, out, &books, &|_| None, stop, progress)?;
    // A second stop after the last run leaves trajectories unkept: not complete, and a resume
    // keeps them.
    complete &= retained.len() == books.kept().len();
    progress.writing(&Writing::Manifest);
    let files = result_files(out, &retained)?;
    let mut manifest = manifest(
        p,
        campaign_file,
        requested,
        done,
        complete,
        retained,
        books.tallies,
        files,
    );
    manifest.shard = shard;
    manifest.wall_time_s = options.started.map(|t| t.elapsed().as_secs_f64());
    write_manifest(out, &manifest)?;
    Ok(Outcome {
        manifest,
        dir: out.to_path_buf(),
    })
}
