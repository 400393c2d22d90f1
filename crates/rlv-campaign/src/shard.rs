//! Campaigns in shards (one machine each, a Slurm array task each): which runs a shard does,
//! its folder written atomically, the merge of the shards into the results of one campaign,
//! and the resume of the runs no shard finished.
//!
//! **Assignment.** Shard *i* of *N* of a campaign of *R* runs does the runs
//! ⌊i·R/N⌋ ≤ run < ⌊(i+1)·R/N⌋: contiguous blocks whose sizes differ by at most one. A run's
//! values depend on its index alone ([`crate::sample`]), so a shard's rows are the rows the
//! whole campaign has for those runs, bit for bit.
//!
//! **Folders.** A shard writes `DIR/shard-i/` (a resume `DIR/resume-k/`), built as
//! `DIR/.shard-i.partial/` and renamed into place once its manifest is written: a task killed
//! before that leaves only the hidden partial folder, which merge and resume ignore. A shard
//! stopped by a signal between chunks is renamed into place with the runs it did and
//! `complete: false`; resume does the rest.
//!
//! **Merge.** [`merge`] checks that every run is in exactly one shard, that every shard comes
//! from the same campaign (the same file hashes), version and run count, and writes the merged
//! tables with the same writers, in the same chunks of [`CHUNK_RUNS`], as one process does:
//! `runs.parquet`, `runs.csv` and `series.parquet` are the single-process campaign's bytes. The
//! tallies and the kept trajectories are chosen from the merged rows exactly as one process
//! chooses them (each shard keeps its own worst runs and first failures, a superset of the
//! campaign's; a kept trajectory is copied from its shard, or run again where a shard lacks it).
//! The manifest is the single-process one but for the wall time (the shards' sum).

use std::fmt;
use std::fs::File;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use arrow_array::{Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};

use crate::error::CampaignError;
use crate::run::{
    chunks, fresh_results_folder, keep_trajectories, manifest, read_manifest, run_ranges,
    write_chunk, write_manifest, writers, Books, Manifest, Outcome, Progress, ShardEntry,
};
use crate::spec::Prepared;
use crate::table::{self, RunRow, SeriesRow};
#[cfg(doc)]
use crate::CHUNK_RUNS;

/// Shard *index* of *count* (0 ≤ index < count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

fn selection(problem: String) -> CampaignError {
    CampaignError::Selection { problem }
}

impl FromStr for Shard {
    type Err = CampaignError;

    /// `i/N`, e.g. `0/4` … `3/4`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            selection(format!(
                "--shard {s}: give it as i/N with 0 ≤ i < N (e.g. --shard 0/4 … --shard 3/4), or `slurm` in a Slurm array task"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// The runs of this shard of a campaign of `total` runs: ⌊i·R/N⌋..⌊(i+1)·R/N⌋. More shards
    /// than runs is refused (a shard would be empty).
    pub fn runs(&self, total: u64) -> Result<Range<u64>, CampaignError> {
        if self.count > total {
            return Err(selection(format!(
                "--shard {self}: {} shards for {total} runs would leave some empty: use at most {total} shards",
                self.count
            )));
        }
        let at = |i: u64| (u128::from(i) * u128::from(total) / u128::from(self.count)) as u64;
        Ok(at(self.index)..at(self.index + 1))
    }

    /// The shard's folder in the results folder: `shard-i`.
    pub fn folder(&self) -> String {
        format!("shard-{}", self.index)
    }

    /// The shard of this Slurm array task, from `SLURM_ARRAY_TASK_ID` and the array's
    /// `SLURM_ARRAY_TASK_COUNT` (or `SLURM_ARRAY_TASK_MIN`/`MAX`), read through `var` (the
    /// environment, in the command). The array must be contiguous (`--array=0-{N-1}`, with any
    /// `%` throttle); its first index is shard 0.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Self, CampaignError> {
        let number = |name: &str| -> Result<Option<u64>, CampaignError> {
            match var(name) {
                None => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| {
                    selection(format!(
                        "--shard slurm: {name}={v} is not a whole number: is this a Slurm array task?"
                    ))
                }),
            }
        };
        let id = number("SLURM_ARRAY_TASK_ID")?.ok_or_else(|| {
            selection(
                "--shard slurm: SLURM_ARRAY_TASK_ID is not set: run it as a task of a Slurm array job (sbatch --array=0-N-1, see deploy/slurm/), or give --shard i/N"
                    .into(),
            )
        })?;
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let max = number("SLURM_ARRAY_TASK_MAX")?;
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
        let count = match (number("SLURM_ARRAY_TASK_COUNT")?, max) {
            (Some(c), _) => c,
            (None, Some(max)) if max >= min => max - min + 1,
            _ => {
                return Err(selection(
                    "--shard slurm: neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX is set: cannot tell how many shards the array has; give --shard i/N"
                        .into(),
                ))
            }
        };
        let contiguous = step == 1 && max.is_none_or(|max| max >= min && max - min + 1 == count);
        if !contiguous || id < min || id - min >= count {
            return Err(selection(format!(
                "--shard slurm: the array's indices (task {id}, min {min}, max {}, count {count}, step {step}) are not one contiguous range: submit it with --array=0-{} (a `%` throttle is fine)",
                max.map_or_else(|| "unset".to_owned(), |m| m.to_string()),
                count.saturating_sub(1)
            )));
        }
        Ok(Self {
            index: id - min,
            count,
        })
    }
}

fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> CampaignError {
    let path = path.display().to_string();
    move |source| CampaignError::Io { path, what, source }
}

/// Runs `work` into `out/.NAME.partial/` and renames it to `out/NAME/` when it returns: the
/// folder appears complete or not at all (an earlier `out/NAME/` is replaced).
pub(crate) fn run_into_folder(
    out: &Path,
    name: &str,
    work: impl FnOnce(&Path) -> Result<Outcome, CampaignError>,
) -> Result<Outcome, CampaignError> {
    let partial = out.join(format!(".{name}.partial"));
    if partial.exists() {
        std::fs::remove_dir_all(&partial).map_err(io(&partial, "removing an unfinished shard"))?;
    }
    std::fs::create_dir_all(&partial).map_err(io(&partial, "creating the shard's folder"))?;
    let mut outcome = work(&partial)?;
    let target = out.join(name);
    if target.exists() {
        let old = out.join(format!(".{name}.old"));
        if old.exists() {
            std::fs::remove_dir_all(&old).map_err(io(&old, "removing an earlier shard"))?;
        }
        std::fs::rename(&target, &old).map_err(io(&target, "moving an earlier shard aside"))?;
        std::fs::rename(&partial, &target).map_err(io(&target, "renaming the shard into place"))?;
        std::fs::remove_dir_all(&old).map_err(io(&old, "removing an earlier shard"))?;
    } else {
        std::fs::rename(&partial, &target).map_err(io(&target, "renaming the shard into place"))?;
    }
    outcome.dir = target;
    Ok(outcome)
}

/// A shard's results found in a results folder.
#[derive(Debug, Clone)]
struct Found {
    name: String,
    dir: PathBuf,
    manifest: Manifest,
    entry: ShardEntry,
}

/// The shards of a results folder, checked to be of one campaign, and who holds which run.
struct Survey {
    shards: Vec<Found>,
    /// Partial folders of killed tasks (names).
    unfinished: Vec<String>,
    /// The runs of the campaign that was split.
    total: u64,
    /// Per run, the shard holding it (index into `shards`); `u32::MAX`: none.
    owner: Vec<u32>,
    /// Runs found in two shards: (run, first shard, second shard).
    duplicated: Vec<(u64, String, String)>,
    /// Every shard's rows.
    rows: Vec<Vec<RunRow>>,
    prepared: Prepared,
}

/// Runs as text: `3, 7–9, 12` (at most 20 ranges, then how many more).
fn ranges_text(ranges: &[[u64; 2]]) -> String {
    let mut parts: Vec<String> = ranges
        .iter()
        .take(20)
        .map(|[a, b]| match b - a {
            1 => a.to_string(),
            _ => format!("{a}–{}", b - 1),
        })
        .collect();
    if ranges.len() > 20 {
        parts.push(format!("and {} more ranges", ranges.len() - 20));
    }
    parts.join(", ")
}

impl Survey {
    fn of(dir: &Path, campaign_file: Option<&Path>) -> Result<Self, CampaignError> {
        let mut shards = Vec::new();
        let mut unfinished = Vec::new();
        let entries = std::fs::read_dir(dir).map_err(io(dir, "listing the results folder"))?;
        for entry in entries {
            let path = entry.map_err(io(dir, "listing the results folder"))?.path();
            let Some(name) = path.file_name().and_then(|n| n.to_str()).map(str::to_owned) else {
                continue;
            };
            if !path.is_dir() {
                continue;
            }
            if name.starts_with('.') && name.ends_with(".partial") {
                unfinished.push(name);
                continue;
            }
            if !(name.starts_with("shard-") || name.starts_with("resume-")) {
                continue;
            }
            let manifest = read_manifest(&path)?;
            let Some(entry) = manifest.shard.clone() else {
                return Err(CampaignError::Results {
                    path: path.display().to_string(),
                    problem: "its manifest is not a shard's (no `shard` entry): move it out of the results folder".into(),
                });
            };
            shards.push(Found {
                name,
                dir: path,
                manifest,
                entry,
            });
        }
        unfinished.sort();
        // In the order of their first run, resumes after shards at equal starts.
        shards.sort_by_key(|s| {
            (
                s.entry.runs.first().map_or(u64::MAX, |r| r[0]),
                s.name.clone(),
            )
        });
        let Some(first) = shards.first().cloned() else {
            return Err(CampaignError::Results {
                path: dir.display().to_string(),
                problem: "holds no shard (shard-i/ or resume-k/ with a manifest): run `rlv-sim campaign FILE --out DIR --shard i/N` for each shard first".into(),
            });
        };
        for s in &shards[1..] {
            let m = &s.manifest;
            let problem = if m.version != first.manifest.version {
                Some(format!(
                    "was written by rlv-sim {}, {} by {}: run every shard with one version",
                    m.version, first.name, first.manifest.version
                ))
            } else if m.hashes != first.manifest.hashes {
                Some(format!(
                    "comes from other campaign or scenario files than {} (their SHA-256 differ): run every shard from the same files",
                    first.name
                ))
            } else if s.entry.of_runs != first.entry.of_runs {
                Some(format!(
                    "splits a campaign of {} runs, {} one of {}: run every shard with the same --runs",
                    s.entry.of_runs, first.name, first.entry.of_runs
                ))
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(CampaignError::Results {
                    path: s.dir.display().to_string(),
                    problem,
                });
            }
        }
        let file = campaign_file.map_or_else(
            || PathBuf::from(&first.manifest.campaign_file),
            Path::to_path_buf,
        );
        let prepared = Prepared::load(&file)?;
        crate::run::check_hashes(&prepared, &first.manifest)?;
        let total = first.entry.of_runs;
        let size = usize::try_from(total).map_err(|_| {
            selection(format!(
                "a campaign of {total} runs is too large to merge here"
            ))
        })?;
        let mut owner = vec![u32::MAX; size];
        let mut duplicated = Vec::new();
        let mut rows = Vec::with_capacity(shards.len());
        let designs = prepared.designs.len();
        for (k, s) in shards.iter().enumerate() {
            let r = table::read_runs(&s.dir.join("runs.parquet"), &prepared)?;
            let mut runs: Vec<u64> = r.iter().map(|row| row.run).collect();
            runs.dedup();
            if runs.len() * designs != r.len() {
                return Err(CampaignError::Results {
                    path: s.dir.join("runs.parquet").display().to_string(),
                    problem: format!(
                        "does not hold every design of each of its runs ({} rows for {} runs of {designs} designs): run the shard again",
                        r.len(),
                        runs.len()
                    ),
                });
            }
            for run in runs {
                let slot = usize::try_from(run)
                    .ok()
                    .and_then(|i| owner.get_mut(i))
                    .ok_or_else(|| CampaignError::Results {
                        path: s.dir.display().to_string(),
                        problem: format!(
                            "holds run {run}, beyond the campaign's {total} runs: run the shards with the same --runs"
                        ),
                    })?;
                if *slot == u32::MAX {
                    *slot = k as u32;
                } else {
                    duplicated.push((run, shards[*slot as usize].name.clone(), s.name.clone()));
                }
            }
            rows.push(r);
        }
        Ok(Self {
            shards,
            unfinished,
            total,
            owner,
            duplicated,
            rows,
            prepared,
        })
    }

    /// The runs no shard holds, as half-open ranges.
    fn missing(&self) -> Vec<[u64; 2]> {
        let mut out: Vec<[u64; 2]> = Vec::new();
        for (run, o) in self.owner.iter().enumerate() {
            if *o == u32::MAX {
                let run = run as u64;
                match out.last_mut() {
                    Some(last) if last[1] == run => last[1] += 1,
                    _ => out.push([run, run + 1]),
                }
            }
        }
        out
    }

    fn refuse_duplicates(&self, dir: &Path) -> Result<(), CampaignError> {
        if self.duplicated.is_empty() {
            return Ok(());
        }
        let list: Vec<String> = self
            .duplicated
            .iter()
            .take(20)
            .map(|(run, a, b)| format!("run {run} in {a} and {b}"))
            .collect();
        Err(CampaignError::Results {
            path: dir.display().to_string(),
            problem: format!(
                "{} runs are in more than one shard ({}{}): remove the folder that should not be there (a shard run twice with another split?) and merge again",
                self.duplicated.len(),
                list.join(", "),
                if self.duplicated.len() > 20 { ", …" } else { "" }
            ),
        })
    }
}

/// What a merge did.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The merged results.
    pub outcome: Outcome,
    /// The shard folders merged, in run order.
    pub shards: Vec<String>,
}

/// Merges the shards in `dir` (`shard-i/`, `resume-k/`) into the results of one campaign in
/// `dir` itself: `runs.csv`, `runs.parquet`, `series.parquet`, `trajectories/`,
/// `manifest.json`. Refuses, naming them, missing runs (and the unfinished attempts found),
/// runs in two shards, and shards of another campaign, version or run count.
/// `campaign_file` replaces the path the shards' manifests record; its files must hash as
/// they did.
pub fn merge(dir: &Path, campaign_file: Option<&Path>) -> Result<Merged, CampaignError> {
    let survey = Survey::of(dir, campaign_file)?;
    survey.refuse_duplicates(dir)?;
    let missing = survey.missing();
    if !missing.is_empty() {
        let count: u64 = missing.iter().map(|[a, b]| b - a).sum();
        let found: Vec<&str> = survey.shards.iter().map(|s| s.name.as_str()).collect();
        let unfinished = match survey.unfinished.is_empty() {
            true => String::new(),
            false => format!(
                "; unfinished attempts (killed before they ended): {}",
                survey.unfinished.join(", ")
            ),
        };
        return Err(CampaignError::Results {
            path: dir.display().to_string(),
            problem: format!(
                "{count} of the campaign's {} runs are missing: runs {} (shards found: {}{unfinished}); run `rlv-sim campaign resume {}` to run only those, then merge again",
                survey.total,
                ranges_text(&missing),
                found.join(", "),
                dir.display()
            ),
        });
    }
    let p = &survey.prepared;
    fresh_results_folder(dir)?;
    let (mut runs, mut series) = writers(p, dir)?;
    let mut readers: Vec<Option<SeriesReader>> = survey.shards.iter().map(|_| None).collect();
    let mut books = Books::new(p);
    // Every shard's rows are in run order; walk them as the single process wrote its chunks.
    let mut next: Vec<usize> = vec![0; survey.shards.len()];
    for chunk in chunks(&[[0, survey.total]]) {
        let mut rows: Vec<RunRow> = Vec::new();
        let mut chunk_series = Vec::new();
        for &run in &chunk {
            let k = survey.owner[run as usize] as usize;
            let shard_rows = &survey.rows[k];
            while let Some(row) = shard_rows.get(next[k]).filter(|r| r.run == run) {
                next[k] += 1;
                books.add(p, row);
                let reader = match &mut readers[k] {
                    Some(r) => r,
                    slot => slot.insert(SeriesReader::open(
                        &survey.shards[k].dir.join("series.parquet"),
                        p,
                    )?),
                };
                chunk_series.push((row.run, row.design, reader.take(row.run, row.design)?));
                rows.push(row.clone());
            }
        }
        write_chunk(&mut runs, &mut series, &rows, &chunk_series)?;
    }
    runs.finish()?;
    series.finish()?;
    let shard_dirs: Vec<&Path> = survey.shards.iter().map(|s| s.dir.as_path()).collect();
    let retained = keep_trajectories(p, dir, &books, &|file| {
        shard_dirs
            .iter()
            .map(|d| d.join(file))
            .find(|f| f.is_file())
    })?;
    let first = &survey.shards[0].manifest;
    let mut merged = manifest(
        p,
        &first.campaign_file,
        survey.total,
        true,
        retained,
        books.tallies,
    );
    merged.wall_time_s = survey
        .shards
        .iter()
        .map(|s| s.manifest.wall_time_s)
        .sum::<Option<f64>>();
    write_manifest(dir, &merged)?;
    Ok(Merged {
        outcome: Outcome {
            manifest: merged,
            dir: dir.to_path_buf(),
        },
        shards: survey.shards.iter().map(|s| s.name.clone()).collect(),
    })
}

/// Runs the runs that no shard in `dir` holds (those of a failed, killed or preempted task)
/// into `dir/resume-k/` (k the first free number), so that [`merge`] then finds every run;
/// `None` when no run is missing. The campaign file as for [`merge`].
pub fn resume(
    dir: &Path,
    campaign_file: Option<&Path>,
    jobs: usize,
    progress: &mut dyn FnMut(Progress),
    stop: &dyn Fn() -> bool,
) -> Result<Option<Outcome>, CampaignError> {
    let survey = Survey::of(dir, campaign_file)?;
    survey.refuse_duplicates(dir)?;
    let missing = survey.missing();
    if missing.is_empty() {
        return Ok(None);
    }
    let name = (0..)
        .map(|k| format!("resume-{k}"))
        .find(|n| !dir.join(n).exists())
        .unwrap_or_else(|| "resume".into());
    let first = &survey.shards[0].manifest;
    let entry = ShardEntry {
        label: "resume".into(),
        runs: missing.clone(),
        of_runs: survey.total,
    };
    run_into_folder(dir, &name, |work| {
        run_ranges(
            &survey.prepared,
            &first.campaign_file,
            work,
            &missing,
            Some(entry),
            jobs,
            progress,
            stop,
        )
    })
    .map(Some)
}

/// Reads a shard's `series.parquet` forward, one (run, design) group at a time.
struct SeriesReader {
    path: PathBuf,
    batches: ParquetRecordBatchReader,
    batch: Option<RecordBatch>,
    at: usize,
    designs: Vec<String>,
}

impl SeriesReader {
    fn open(path: &Path, p: &Prepared) -> Result<Self, CampaignError> {
        let bad = |e: &dyn fmt::Display| CampaignError::Results {
            path: path.display().to_string(),
            problem: format!("cannot read the series table: {e}"),
        };
        let file = File::open(path).map_err(io(path, "opening the series table"))?;
        let batches = ParquetRecordBatchReaderBuilder::try_new(file)
            .and_then(|b| b.build())
            .map_err(|e| bad(&e))?;
        Ok(Self {
            path: path.to_path_buf(),
            batches,
            batch: None,
            at: 0,
            designs: p.designs.iter().map(|d| d.name.clone()).collect(),
        })
    }

    fn bad(&self, problem: String) -> CampaignError {
        CampaignError::Results {
            path: self.path.display().to_string(),
            problem,
        }
    }

    /// The rows of (run, design): those at the reader's position that carry that key (none for
    /// a run without a series, e.g. an invalid one).
    fn take(&mut self, run: u64, design: usize) -> Result<Vec<SeriesRow>, CampaignError> {
        let mut out = Vec::new();
        loop {
            let exhausted = self.batch.as_ref().is_none_or(|b| self.at >= b.num_rows());
            if exhausted {
                match self.batches.next() {
                    None => return Ok(out),
                    Some(b) => {
                        self.batch =
                            Some(b.map_err(|e| {
                                self.bad(format!("cannot read the series table: {e}"))
                            })?);
                        self.at = 0;
                        continue;
                    }
                }
            }
            let Some(b) = self.batch.as_ref() else {
                return Ok(out);
            };
            let col = |i: usize| b.columns().get(i).map(|c| c.as_any());
            let (Some(runs), Some(names), Some(times)) = (
                col(0).and_then(|c| c.downcast_ref::<UInt64Array>()),
                col(1).and_then(|c| c.downcast_ref::<StringArray>()),
                col(2).and_then(|c| c.downcast_ref::<arrow_array::Float64Array>()),
            ) else {
                return Err(self.bad("not a series table of this version".into()));
            };
            // The stored Float32 values come back as f64 exactly, and are rounded to the same
            // Float32 when the merge writes them again.
            let mut values = Vec::with_capacity(9);
            for i in 3..12 {
                match col(i).and_then(|c| c.downcast_ref::<arrow_array::Float32Array>()) {
                    Some(c) => values.push(c),
                    None => return Err(self.bad("not a series table of this version".into())),
                }
            }
            while self.at < b.num_rows()
                && runs.value(self.at) == run
                && names.value(self.at) == self.designs[design]
            {
                let mut v = [0.0; 9];
                for (x, c) in v.iter_mut().zip(&values) {
                    *x = f64::from(c.value(self.at));
                }
                out.push((times.value(self.at), v));
                self.at += 1;
            }
            if self.at < b.num_rows() {
                return Ok(out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shards_of_any_split_cover_every_run_once_in_blocks_within_one_of_each_other() {
        for total in 1..=60u64 {
            for count in 1..=total.min(17) {
                let mut next = 0;
                let mut sizes = Vec::new();
                for index in 0..count {
                    let r = Shard { index, count }.runs(total).unwrap();
                    assert_eq!(r.start, next, "{index}/{count} of {total}");
                    next = r.end;
                    sizes.push(r.end - r.start);
                }
                assert_eq!(next, total);
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1 && *lo >= 1, "{count} of {total}: {sizes:?}");
            }
        }
        // No overflow at the largest sizes.
        let last = Shard {
            index: 9,
            count: 10,
        }
        .runs(u64::MAX)
        .unwrap();
        assert_eq!(last.end, u64::MAX);
    }

    #[test]
    fn slurm_arrays_give_the_task_its_shard() {
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| (*v).to_owned())
            }
        };
        let cases: [(&'static [(&str, &str)], Shard); 3] = [
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "3"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ],
                Shard { index: 3, count: 4 },
            ),
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "11"),
                    ("SLURM_ARRAY_TASK_MIN", "10"),
                    ("SLURM_ARRAY_TASK_MAX", "19"),
                ],
                Shard {
                    index: 1,
                    count: 10,
                },
            ),
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "0"),
                    ("SLURM_ARRAY_TASK_MIN", "0"),
                    ("SLURM_ARRAY_TASK_MAX", "0"),
                    ("SLURM_ARRAY_TASK_COUNT", "1"),
                    ("SLURM_ARRAY_TASK_STEP", "1"),
                ],
                Shard { index: 0, count: 1 },
            ),
        ];
        for (vars, want) in cases {
            assert_eq!(Shard::from_slurm(env(vars)).unwrap(), want, "{vars:?}");
        }
        // A task beyond the count, and a list array (count below the span).
        for vars in [
            &[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ][..],
            &[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "9"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ][..],
        ] {
            let v: &'static [(&str, &str)] = vars;
            assert!(Shard::from_slurm(env(v)).is_err(), "{vars:?}");
        }
    }

    #[test]
    fn runs_are_written_as_ranges() {
        assert_eq!(ranges_text(&[[3, 4], [7, 10]]), "3, 7–9");
        let many: Vec<[u64; 2]> = (0..25).map(|i| [2 * i, 2 * i + 1]).collect();
        assert!(ranges_text(&many).ends_with("38, and 5 more ranges"));
    }
}
