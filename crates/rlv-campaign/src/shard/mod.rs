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
//!
//! The shards' runs are read by the one reader of the runs table
//! ([`RunsTable`](crate::table::RunsTable)), which checks each shard's rows against its
//! manifest; their series by `series`' forward reader.

mod merge;
mod series;

use std::fmt;
use std::ops::Range;
use std::path::Path;
use std::str::FromStr;

pub use merge::{merge, resume, Merged};

use crate::error::{CampaignError, SelectionError};
use crate::run::Outcome;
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

impl FromStr for Shard {
    type Err = CampaignError;

    /// `i/N`, e.g. `0/4` … `3/4`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || SelectionError::ShardSyntax { text: s.to_owned() };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad().into());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// The runs of this shard of a campaign of `total` runs: ⌊i·R/N⌋..⌊(i+1)·R/N⌋. More shards
    /// than runs is refused (a shard would be empty).
    pub fn runs(&self, total: u64) -> Result<Range<u64>, CampaignError> {
        if self.count > total {
            return Err(SelectionError::TooManyShards {
                shard: *self,
                total,
            }
            .into());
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
        let number = |name: &'static str| -> Result<Option<u64>, SelectionError> {
            match var(name) {
                None => Ok(None),
                Some(value) => value
                    .trim()
                    .parse()
                    .map(Some)
                    .map_err(|_| SelectionError::SlurmNumber { name, value }),
            }
        };
        let id = number("SLURM_ARRAY_TASK_ID")?.ok_or(SelectionError::SlurmNoTask)?;
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let max = number("SLURM_ARRAY_TASK_MAX")?;
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
        let count = match (number("SLURM_ARRAY_TASK_COUNT")?, max) {
            (Some(c), _) => c,
            (None, Some(max)) if max >= min => max - min + 1,
            _ => return Err(SelectionError::SlurmNoCount.into()),
        };
        let contiguous = step == 1 && max.is_none_or(|max| max >= min && max - min + 1 == count);
        if !contiguous || id < min || id - min >= count {
            let problem = SelectionError::SlurmNotContiguous {
                id,
                min,
                max,
                count,
                step,
            };
            return Err(problem.into());
        }
        Ok(Self {
            index: id - min,
            count,
        })
    }
}

/// An IO error on `path` while doing `what`.
pub(crate) fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> CampaignError {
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
        use crate::error::ranges_text;
        assert_eq!(ranges_text(&[[3, 4], [7, 10]]), "3, 7–9");
        let many: Vec<[u64; 2]> = (0..25).map(|i| [2 * i, 2 * i + 1]).collect();
        assert!(ranges_text(&many).ends_with("38, and 5 more ranges"));
    }
}
