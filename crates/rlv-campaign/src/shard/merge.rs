//! The survey of a folder of shards, their merge into one campaign's results, and the resume
//! of the runs no shard holds.

use std::path::{Path, PathBuf};

use super::series::SeriesReader;
use super::{io, run_into_folder};
use crate::error::{CampaignError, ResultsProblem, SelectionError};
use crate::run::{
    check_controllers, check_hashes, chunks, hold, keep_trajectories, manifest, preflight,
    read_manifest, result_files, run_ranges, same_contents, verify, write_chunk, write_manifest,
    writers, Books, Halt, Manifest, Options, Outcome, ShardEntry, Stage, Stop, Watch, Writing,
};
use rlv_files::LockMode;

/// The name the results of an interrupted single-process campaign go by among the shards.
const TOP_LEVEL: &str = "the interrupted campaign (top level)";
use crate::spec::Prepared;
use crate::table::{RunRow, RunsLayout, RunsTable};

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

impl Survey {
    fn of(dir: &Path, campaign_file: Option<&Path>) -> Result<Self, CampaignError> {
        let mut shards = Vec::new();
        let mut unfinished = Vec::new();
        // An interrupted single-process campaign holds runs 0..runs_done of its requested runs.
        if let Some(m) = preflight(dir)?.filter(|m| m.shard.is_none() && !m.complete) {
            verify(dir, &m)?;
            shards.push(Found {
                name: TOP_LEVEL.into(),
                dir: dir.to_path_buf(),
                entry: ShardEntry {
                    label: "whole".into(),
                    runs: vec![[0, m.runs_done]],
                    of_runs: m.requested_runs,
                },
                manifest: m,
            });
        }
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
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
                return Err(CampaignError::Results {
                    path: path.display().to_string(),
                    problem: ResultsProblem::Link,
                });
            }
            let manifest = read_manifest(&path)?;
            verify(&path, &manifest)?;
            let Some(entry) = manifest.shard.clone() else {
                return Err(CampaignError::Results {
                    path: path.display().to_string(),
                    problem: ResultsProblem::NotAShard,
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
                problem: ResultsProblem::NoShards,
            });
        };
        for s in &shards[1..] {
            let m = &s.manifest;
            let problem = if m.version != first.manifest.version {
                Some(ResultsProblem::ShardVersion {
                    version: m.version.clone(),
                    first: first.name.clone(),
                    first_version: first.manifest.version.clone(),
                })
            } else if !same_contents(&m.hashes, &first.manifest.hashes) {
                Some(ResultsProblem::ShardFiles {
                    first: first.name.clone(),
                })
            } else if s.entry.of_runs != first.entry.of_runs {
                Some(ResultsProblem::ShardRuns {
                    of_runs: s.entry.of_runs,
                    first: first.name.clone(),
                    first_of_runs: first.entry.of_runs,
                })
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
        // Results with supplied controllers are refused before the campaign is checked (which
        // runs its designs): a merge and a resume supply none.
        let none = crate::supplied::Controllers::new();
        check_controllers(&file.display().to_string(), &none, &first.manifest)?;
        let prepared = Prepared::load(&file)?;
        check_hashes(&prepared, &first.manifest)?;
        let total = first.entry.of_runs;
        let size = usize::try_from(total).map_err(|_| SelectionError::TooLargeToMerge { total })?;
        let mut owner = vec![u32::MAX; size];
        let mut duplicated = Vec::new();
        let mut rows = Vec::with_capacity(shards.len());
        for (k, s) in shards.iter().enumerate() {
            // The reader checks the rows against the shard's manifest: every design of each
            // run, in order, as many runs as it says it did.
            let layout = RunsLayout::of_campaign(&prepared, Some(s.manifest.runs_done));
            let r = RunsTable::read_parquet(&s.dir.join("runs.parquet"), &layout)?.rows;
            let mut runs: Vec<u64> = r.iter().map(|row| row.run).collect();
            runs.dedup();
            for run in runs {
                let slot = usize::try_from(run)
                    .ok()
                    .and_then(|i| owner.get_mut(i))
                    .ok_or_else(|| CampaignError::Results {
                        path: s.dir.display().to_string(),
                        problem: ResultsProblem::RunBeyondTotal { run, total },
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
        Err(CampaignError::Results {
            path: dir.display().to_string(),
            problem: ResultsProblem::DuplicatedRuns {
                duplicated: self.duplicated.clone(),
            },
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

/// Merges the shards in `dir` (`shard-i/`, `resume-k/`, and the runs of an interrupted
/// single-process campaign at its top level) into the results of one campaign in `dir`
/// itself: `runs.csv`, `runs.parquet`, `series.parquet`, `trajectories/`, `manifest.json`,
/// written beside the results there and put in their place when complete. Refuses, naming
/// them, missing runs (and the unfinished attempts found), runs in two shards, shards of
/// another campaign, version or run count, and a shard's file that is not what its manifest
/// records. `campaign_file` replaces the path the shards' manifests record; its files must
/// hash as they did. `dir` is held for the whole merge, and refused while a shard is being
/// written into it.
pub fn merge(dir: &Path, campaign_file: Option<&Path>) -> Result<Merged, CampaignError> {
    let _held = hold(dir, LockMode::Exclusive, "rlv-sim campaign merge")?;
    merge_held(dir, campaign_file, None, &mut |_| {})
}

/// [`merge`] of a folder the caller holds; `started` for the wall time of a resume; the
/// trajectories it keeps told to `watch`.
fn merge_held(
    dir: &Path,
    campaign_file: Option<&Path>,
    started: Option<std::time::Instant>,
    watch: &mut dyn Watch,
) -> Result<Merged, CampaignError> {
    let survey = Survey::of(dir, campaign_file)?;
    survey.refuse_duplicates(dir)?;
    let missing = survey.missing();
    if !missing.is_empty() {
        return Err(CampaignError::MissingRuns {
            folder: dir.display().to_string(),
            missing,
            total: survey.total,
            shards: survey.shards.iter().map(|s| s.name.clone()).collect(),
            unfinished: survey.unfinished.clone(),
        });
    }
    let p = &survey.prepared;
    let earlier = preflight(dir)?;
    let stage = Stage::begin(dir)?;
    let out = stage.dir();
    let (mut runs, mut series) = writers(p, out)?;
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
    let retained = keep_trajectories(
        p,
        out,
        &books,
        &|file| {
            shard_dirs
                .iter()
                .map(|d| d.join(file))
                .find(|f| f.is_file())
        },
        &|| Halt::No,
        watch,
    )?;
    let files = result_files(out, &retained)?;
    let first = &survey.shards[0].manifest;
    let mut merged = manifest(
        p,
        &first.campaign_file,
        survey.total,
        survey.total,
        true,
        retained,
        books.tallies,
        files,
    );
    merged.wall_time_s = survey
        .shards
        .iter()
        .map(|s| s.manifest.wall_time_s)
        .sum::<Option<f64>>()
        .map(|w| w + started.map_or(0.0, |t| t.elapsed().as_secs_f64()));
    write_manifest(out, &merged)?;
    stage.commit(&merged, earlier.as_ref())?;
    Ok(Merged {
        outcome: Outcome {
            manifest: merged,
            dir: dir.to_path_buf(),
        },
        shards: survey.shards.iter().map(|s| s.name.clone()).collect(),
    })
}

/// Runs the runs that no shard in `dir` holds (those of a failed, killed or preempted task, or
/// those an interrupted single-process campaign did not reach) into `dir/resume-k/` (k the
/// first free number), so that [`merge`] then finds every run; `None` when no run is missing.
/// An interrupted single-process campaign is then merged at once: its results become the
/// complete campaign's, bit for bit those of an uninterrupted run, and the resume folders
/// merged into it are removed. Stopped again, a resume keeps what it did, and the next resume
/// goes on from there. The campaign file as for [`merge`]; `dir` is held throughout.
pub fn resume(
    dir: &Path,
    campaign_file: Option<&Path>,
    options: Options,
    progress: &mut dyn Watch,
    stop: Stop,
) -> Result<Option<Outcome>, CampaignError> {
    let _held = hold(dir, LockMode::Exclusive, "rlv-sim campaign resume")?;
    let whole = preflight(dir)?.is_some_and(|m| m.shard.is_none() && m.complete);
    let survey = match Survey::of(dir, campaign_file) {
        // A complete campaign and no shard: nothing to resume.
        Err(CampaignError::Results {
            problem: ResultsProblem::NoShards,
            ..
        }) if whole => return Ok(None),
        survey => survey?,
    };
    survey.refuse_duplicates(dir)?;
    let single = survey.shards.iter().any(|s| s.name == TOP_LEVEL);
    // A resume killed after its merge, before it removed its folders: they are merged.
    if whole && survey.shards.iter().all(|s| s.name.starts_with("resume-")) {
        remove_resumes(dir, survey.shards.iter().map(|s| &s.name))?;
        return Ok(None);
    }
    let missing = survey.missing();
    if missing.is_empty() {
        // Every run is there, some kept trajectories are not (a second stop after the last
        // run): the merge keeps them.
        if single {
            progress.writing(&Writing::Merge);
            return Ok(Some(
                merge_held(dir, campaign_file, None, progress)?.outcome,
            ));
        }
        return Ok(None);
    }
    let name = (0..)
        .map(|k| format!("resume-{k}"))
        .find(|n| std::fs::symlink_metadata(dir.join(n)).is_err())
        .unwrap_or_else(|| "resume".into());
    let first = &survey.shards[0].manifest;
    let entry = ShardEntry {
        label: "resume".into(),
        runs: missing.clone(),
        of_runs: survey.total,
    };
    let resumed = run_into_folder(dir, &name, |work| {
        run_ranges(
            &survey.prepared,
            &first.campaign_file,
            work,
            &missing,
            Some(entry),
            survey.total,
            Options {
                shard: None,
                runs: None,
                ..options
            },
            progress,
            stop,
        )
    })?;
    if !single || !resumed.manifest.complete {
        return Ok(Some(resumed));
    }
    progress.writing(&Writing::Merge);
    let merged = merge_held(dir, campaign_file, None, progress)?;
    // The resume folders are the interrupted campaign's, now merged into it.
    remove_resumes(dir, survey.shards.iter().map(|s| &s.name).chain([&name]))?;
    Ok(Some(merged.outcome))
}

/// Removes the resume folders among `names` in `dir` (merged into its results).
fn remove_resumes<'a>(
    dir: &Path,
    names: impl Iterator<Item = &'a String>,
) -> Result<(), CampaignError> {
    for s in names.filter(|s| s.starts_with("resume")) {
        let path = dir.join(s);
        std::fs::remove_dir_all(&path).map_err(io(&path, "removing a merged resume"))?;
    }
    Ok(())
}
