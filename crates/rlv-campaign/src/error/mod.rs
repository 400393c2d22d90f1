//! Why a campaign could not be read, checked, run, merged or rerun.
//!
//! [`CampaignError`] is the crate's one error. Its variants that gather many failures of one
//! kind hold a typed *problem* ([`SpecProblem`], [`DispersionProblem`], [`ResultsProblem`],
//! [`RunsProblem`], [`SelectionError`], [`TableError`]) carrying the data of the failure: the
//! paths, runs, counts, names, versions, hashes and the typed error of the library that failed.
//!
//! A library error held in a problem (a `csv::Error`, a `ParquetError`, a `serde_json::Error`,
//! an `OverrideError`, …) is printed as part of the problem's message, where the sentence puts
//! it, and is not also returned by `source()`: a chain of messages (`chain`, `{:#}`) names it
//! once. A variant's `source` is the next link of such a chain.

mod results;
mod selection;
mod spec;

pub(crate) use results::ranges_text;
pub use results::{Location, ResultsProblem, RunsProblem, TableError, ValueKind};
pub use selection::SelectionError;
pub use spec::{DispersionProblem, PatternError, PatternHint, RunCountError, SpecProblem};

/// Why a campaign could not be read, checked, run or rerun. Every variant names the file and,
/// where there is one, the field and what to do.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CampaignError {
    /// The campaign file (or a scenario it names, or a manifest) cannot be read: missing, not a
    /// regular file, too large, not UTF-8.
    #[error("{file}: cannot read it")]
    Input {
        /// The file.
        file: String,
        /// Cause.
        source: rlv_files::FileError,
    },
    /// Not valid for the schema (RON syntax, an unknown or missing field, a value out of range):
    /// where, the field's path in the campaign schema, and what it must be.
    #[error("{file}:{error}")]
    Parse {
        /// File.
        file: String,
        /// The line, column, field and message.
        error: rlv_aero::ron_text::RonError,
    },
    /// A field that is valid alone but not in this campaign.
    #[error("{file}: field `{field}`: {problem}")]
    Invalid {
        /// File.
        file: String,
        /// The field's path in the campaign schema (`dispersions[2].path`).
        field: String,
        /// What is wrong and what to do (boxed: it is the largest problem, and an error
        /// travels through every `Result` of the crate).
        problem: Box<SpecProblem>,
    },
    /// A scenario file named by `scenarios[index]` cannot be read.
    #[error("{file}: field `scenarios[{index}]`")]
    Scenario {
        /// The campaign file.
        file: String,
        /// Which scenario.
        index: usize,
        /// Cause.
        source: Box<CampaignError>,
    },
    /// A scenario file named by `scenarios[index]` is not a valid scenario.
    #[error("{file}: field `scenarios[{index}]`")]
    ScenarioFile {
        /// The campaign file.
        file: String,
        /// Which scenario.
        index: usize,
        /// Cause.
        source: Box<rlv_scenario::ScenarioError>,
    },
    /// A scenario file named by `scenarios[index]` is above the size limits of one run.
    #[error("{file}: field `scenarios[{index}]`")]
    Budget {
        /// The campaign file.
        file: String,
        /// Which scenario.
        index: usize,
        /// The limit exceeded and what to change.
        source: Box<rlv_sim::budget::BudgetError>,
    },
    /// A dispersion's field refuses a value its distribution can give.
    #[error(
        "{file}: dispersion `{dispersion}` on design `{design}`: the value {value}: {problem}"
    )]
    Dispersion {
        /// The campaign file.
        file: String,
        /// The dispersion's name.
        dispersion: String,
        /// The design's scenario name.
        design: String,
        /// The value tried (an end of the distribution, or 0.5 for a whole-number field).
        value: f64,
        /// What the scenario said, and so what to change.
        problem: DispersionProblem,
    },
    /// Reading or writing the results folder failed.
    #[error("{path}: {what}")]
    Io {
        /// The file or folder.
        path: String,
        /// What was being done.
        what: &'static str,
        /// Cause.
        source: std::io::Error,
    },
    /// Writing a results table (or a kept trajectory, or the manifest) failed: an encoder
    /// error, not IO.
    #[error("{path}: writing the table")]
    Table {
        /// The file.
        path: String,
        /// The encoder's error.
        source: TableError,
    },
    /// A results folder is not what this version writes, or does not match its inputs.
    #[error("{path}: {problem}")]
    Results {
        /// The file or folder.
        path: String,
        /// What is wrong and what to do.
        problem: ResultsProblem,
    },
    /// A runs table (`runs.csv`, `runs.parquet`) cannot be read, or its rows are not what
    /// the campaign writes.
    #[error("{path}{}: {problem}", .at.as_ref().map_or_else(String::new, |a| format!(", {a}")))]
    Runs {
        /// The file.
        path: String,
        /// The line (CSV) or row (Parquet) at fault, where there is one.
        at: Option<Location>,
        /// What is wrong and what to do.
        problem: RunsProblem,
    },
    /// Runs that no shard in the folder holds, so the shards cannot be merged yet.
    #[error("{folder}: {} of the campaign's {total} runs are missing: runs {} (shards found: {}{}); run `rlv-sim campaign resume {folder}` to run only those, then merge again", results::runs_count(.missing), ranges_text(.missing), .shards.join(", "), results::unfinished_text(.unfinished))]
    MissingRuns {
        /// The results folder.
        folder: String,
        /// The runs missing, as half-open ranges `[first, end)`.
        missing: Vec<[u64; 2]>,
        /// The split campaign's runs.
        total: u64,
        /// The shard folders found.
        shards: Vec<String>,
        /// The partial folders of killed tasks.
        unfinished: Vec<String>,
    },
    /// A run, design, shard or thread count that the campaign does not have.
    #[error(transparent)]
    Selection(#[from] SelectionError),
    /// The runner's threads could not be started.
    #[error("cannot start {jobs} threads: {error}")]
    Threads {
        /// The threads asked for.
        jobs: usize,
        /// What the thread pool said.
        error: rayon::ThreadPoolBuildError,
    },
}
