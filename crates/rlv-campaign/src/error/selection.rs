//! The runs, designs, shards and thread counts a command asks for that the campaign does not
//! have.

use crate::run::MAX_JOBS;
use crate::shard::Shard;

/// A run, design, shard or thread count that the campaign does not have, named as the
/// command line gives it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SelectionError {
    /// `--runs 0`.
    #[error("--runs 0: run at least one")]
    NoRuns,
    /// More runs than a Latin-hypercube campaign plans.
    #[error("--runs {runs} is more than the {planned} planned runs of this Latin-hypercube campaign: its strata are cut for {planned} runs; raise `runs` in the file")]
    BeyondStrata {
        /// The runs asked for.
        runs: u64,
        /// The campaign's planned runs.
        planned: u64,
    },
    /// More threads than [`MAX_JOBS`].
    #[error("{jobs} threads: give at most {MAX_JOBS} (one per core is the default)")]
    TooManyJobs {
        /// The threads asked for.
        jobs: usize,
    },
    /// `--run` beyond the runs done.
    #[error("--run {run}: the campaign in {folder} has runs 0 to {}", .runs_done.saturating_sub(1))]
    RunOutOfRange {
        /// The run asked for.
        run: u64,
        /// The results folder.
        folder: String,
        /// The runs it holds.
        runs_done: u64,
    },
    /// A shard of a campaign with designs flown by supplied controllers.
    #[error("a campaign with designs flown by controllers supplied by the caller ({}) runs whole, not as a shard: its shards could not be merged or resumed by `rlv-sim campaign`, which has no such controller", .designs.join(", "))]
    ShardWithSupplied {
        /// The supplied designs.
        designs: Vec<String>,
    },
    /// `--design` not among the campaign's designs.
    #[error("--design {name}: the campaign's designs are {}", .designs.join(", "))]
    UnknownDesign {
        /// The name asked for.
        name: String,
        /// The campaign's designs.
        designs: Vec<String>,
    },
    /// A run the results folder has no row for (a shard's folder holds only its own runs).
    #[error("--run {run}: the results in {folder} have no row for it (a shard holds only its own runs; rerun it from the shard that ran it, or from the merged results)")]
    NoRow {
        /// The run asked for.
        run: u64,
        /// The results folder.
        folder: String,
    },
    /// `--shard` not of the form `i/N` with 0 ≤ i < N.
    #[error("--shard {text}: give it as i/N with 0 ≤ i < N (e.g. --shard 0/4 … --shard 3/4), or `slurm` in a Slurm array task")]
    ShardSyntax {
        /// The text given.
        text: String,
    },
    /// More shards than runs.
    #[error("--shard {shard}: {} shards for {total} runs would leave some empty: use at most {total} shards", .shard.count)]
    TooManyShards {
        /// The shard asked for.
        shard: Shard,
        /// The runs to split.
        total: u64,
    },
    /// A Slurm variable that is not a whole number.
    #[error("--shard slurm: {name}={value} is not a whole number: is this a Slurm array task?")]
    SlurmNumber {
        /// The variable.
        name: &'static str,
        /// Its value.
        value: String,
    },
    /// `SLURM_ARRAY_TASK_ID` is not set.
    #[error("--shard slurm: SLURM_ARRAY_TASK_ID is not set: run it as a task of a Slurm array job (sbatch --array=0-N-1, see deploy/slurm/), or give --shard i/N")]
    SlurmNoTask,
    /// Neither the array's count nor its last index is set.
    #[error("--shard slurm: neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX is set: cannot tell how many shards the array has; give --shard i/N")]
    SlurmNoCount,
    /// An array whose indices are not one contiguous range.
    #[error("--shard slurm: the array's indices (task {id}, min {min}, max {}, count {count}, step {step}) are not one contiguous range: submit it with --array=0-{} (a `%` throttle is fine)", .max.map_or_else(|| "unset".to_owned(), |m| m.to_string()), .count.saturating_sub(1))]
    SlurmNotContiguous {
        /// `SLURM_ARRAY_TASK_ID`.
        id: u64,
        /// `SLURM_ARRAY_TASK_MIN` (0 when unset).
        min: u64,
        /// `SLURM_ARRAY_TASK_MAX`.
        max: Option<u64>,
        /// The array's task count.
        count: u64,
        /// `SLURM_ARRAY_TASK_STEP` (1 when unset).
        step: u64,
    },
    /// A split campaign whose run count does not fit this machine's memory indices.
    #[error("a campaign of {total} runs is too large to merge here")]
    TooLargeToMerge {
        /// The split campaign's runs.
        total: u64,
    },
}
