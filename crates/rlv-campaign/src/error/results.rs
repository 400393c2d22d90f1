//! The problems of a results folder: its manifest, its shards, its runs and series tables,
//! and the encoders that write them.

use std::fmt;

/// What is wrong with a results folder, a manifest or a shard (the path is the error's).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ResultsProblem {
    /// `--out ""`.
    #[error("the results folder is an empty path: give a new or empty folder")]
    EmptyPath,
    /// The folder holds files a campaign would replace, but no manifest of this version.
    #[error("holds {} but no campaign manifest.json of this version, so it is not a campaign's results folder and a campaign here would replace them: give a new or empty folder, or remove them (an unfinished campaign's files included)", .found.join(", "))]
    NotAResultsFolder {
        /// The files found (`runs.csv`, `trajectories/ (3 .parquet files)`, …).
        found: Vec<String>,
    },
    /// `manifest.json` does not parse as this version's manifest.
    #[error("not a campaign manifest of this version ({error})")]
    ManifestVersion {
        /// What serde found wrong, with its line and column.
        error: serde_json::Error,
    },
    /// The campaign reads other input files than the results were made from (a scenario now
    /// names a data file, a base was added or dropped, or the results were made by a version
    /// that did not hash data files); the path is the campaign file.
    #[error("the campaign now reads {now} input files, the results were made from {then} ({}): rerun the campaign to make results from these inputs", differing.join(", "))]
    InputsDiffer {
        /// Input files the campaign hashed then.
        then: usize,
        /// Input files it hashes now.
        now: usize,
        /// The files of the longer list beyond the shorter one.
        differing: Vec<String>,
    },
    /// The results ran some designs with controllers supplied by their caller, and this call
    /// supplies others (the command line supplies none); the path is the campaign file.
    #[error("{}", supplied_in_words(then, now))]
    ControllersDiffer {
        /// The supplied designs the manifest records, as `design (controller)`.
        then: Vec<String>,
        /// The supplied designs of this call, likewise.
        now: Vec<String>,
    },
    /// An input file does not hash as it did when the results were made (the path is the
    /// input file's).
    #[error("has changed since the campaign ran (SHA-256 {then} then, {now} now): restore it to rerun, resume or merge these results")]
    InputChanged {
        /// Its SHA-256 in the manifest, hex.
        then: String,
        /// Its SHA-256 now, hex.
        now: String,
    },
    /// A file the manifest lists does not hold what it records (the path is the file's).
    #[error("does not hold what manifest.json records for it ({found_bytes} bytes with SHA-256 {found}; recorded {bytes} bytes with SHA-256 {sha256}): it was changed, cut short or replaced after the campaign wrote it; restore it, or rerun the campaign (or the shard) that made it")]
    Damaged {
        /// The bytes recorded.
        bytes: u64,
        /// The SHA-256 recorded, hex.
        sha256: String,
        /// The bytes found.
        found_bytes: u64,
        /// The SHA-256 found, hex.
        found: String,
    },
    /// A file the manifest lists is missing, or is not a regular file (the path is the
    /// file's).
    #[error("is listed in manifest.json but {what}: restore it, or rerun the campaign (or the shard) that made it")]
    Absent {
        /// What it is instead: `missing`, `a symbolic link`, `a directory`, ….
        what: String,
    },
    /// A manifest names a file outside its results folder (the path is the manifest's).
    #[error("names `{file}` among its files, which is not a path inside the results folder (relative, without `..`): the manifest was edited; restore it, or rerun the campaign")]
    Outside {
        /// The path as the manifest writes it.
        file: String,
    },
    /// A folder of the results (the results folder itself, `trajectories/`, `report/`,
    /// `rerun/`) is a symbolic link: the campaign writes and cleans only its own files, and
    /// never through a link.
    #[error("is a symbolic link: a results folder and its subfolders are the campaign's own, and a campaign never writes or cleans through a link; replace it with a real folder, or give --out the link's target")]
    Link,
    /// A `shard-i/` or `resume-k/` folder whose manifest is a whole campaign's.
    #[error("its manifest is not a shard's (no `shard` entry): move it out of the results folder")]
    NotAShard,
    /// A folder to merge or resume that holds no shard.
    #[error("holds no shard (shard-i/ or resume-k/ with a manifest): run `rlv-sim campaign FILE --out DIR --shard i/N` for each shard first")]
    NoShards,
    /// Two shards written by different versions.
    #[error("was written by rlv-sim {version}, {first} by {first_version}: run every shard with one version")]
    ShardVersion {
        /// This shard's version.
        version: String,
        /// The first shard (its folder name).
        first: String,
        /// The first shard's version.
        first_version: String,
    },
    /// Two shards of different campaign or scenario files.
    #[error("comes from other campaign or scenario files than {first} (their SHA-256 differ): run every shard from the same files")]
    ShardFiles {
        /// The first shard (its folder name).
        first: String,
    },
    /// Two shards of splits of different run counts.
    #[error("splits a campaign of {of_runs} runs, {first} one of {first_of_runs}: run every shard with the same --runs")]
    ShardRuns {
        /// The runs this shard's split was of.
        of_runs: u64,
        /// The first shard (its folder name).
        first: String,
        /// The runs the first shard's split was of.
        first_of_runs: u64,
    },
    /// A shard holds a run beyond the split campaign's runs.
    #[error(
        "holds run {run}, beyond the campaign's {total} runs: run the shards with the same --runs"
    )]
    RunBeyondTotal {
        /// The run.
        run: u64,
        /// The split campaign's runs.
        total: u64,
    },
    /// Runs found in two shards.
    #[error("{} runs are in more than one shard ({}{}): remove the folder that should not be there (a shard run twice with another split?) and merge again", .duplicated.len(), duplicates_text(.duplicated), if .duplicated.len() > 20 { ", …" } else { "" })]
    DuplicatedRuns {
        /// Each run found twice: (run, the first shard holding it, the second).
        duplicated: Vec<(u64, String, String)>,
    },
    /// `series.parquet` is not Parquet.
    #[error("cannot read the series table: {error}")]
    SeriesParquet {
        /// The decoder's error.
        error: parquet::errors::ParquetError,
    },
    /// A record batch of `series.parquet` cannot be decoded.
    #[error("cannot read the series table: {error}")]
    SeriesBatch {
        /// The decoder's error.
        error: arrow_schema::ArrowError,
    },
    /// `series.parquet` lacks a column or has one of another type.
    #[error("not a series table of this version")]
    NotASeriesTable,
}

/// Runs as text: `3, 7–9, 12` (at most 20 ranges, then how many more).
pub(crate) fn ranges_text(ranges: &[[u64; 2]]) -> String {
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

/// The runs in half-open ranges.
pub(super) fn runs_count(ranges: &[[u64; 2]]) -> u64 {
    ranges.iter().map(|[a, b]| b - a).sum()
}

/// Names as text: `` `paper`, `paper-smc` ``.
pub(crate) fn names(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    quoted.join(", ")
}

/// A table field's text as a message shows it: in backticks with its control characters
/// escaped (`\n`), or `an empty field`.
fn field_text(text: &str) -> String {
    if text.is_empty() {
        return "an empty field".to_owned();
    }
    let shown: String = text
        .chars()
        .map(|c| match c.is_control() {
            true => c.escape_default().to_string(),
            false => c.to_string(),
        })
        .collect();
    format!("`{shown}`")
}

/// The first 20 duplicated runs, as text.
fn duplicates_text(duplicated: &[(u64, String, String)]) -> String {
    let list: Vec<String> = duplicated
        .iter()
        .take(20)
        .map(|(run, a, b)| format!("run {run} in {a} and {b}"))
        .collect();
    list.join(", ")
}

/// The unfinished attempts of a merge, as the tail of its message.
pub(super) fn unfinished_text(unfinished: &[String]) -> String {
    match unfinished.is_empty() {
        true => String::new(),
        false => format!(
            "; unfinished attempts (killed before they ended): {}",
            unfinished.join(", ")
        ),
    }
}

/// Where in a runs table: a line of `runs.csv` (the header is line 1) or a row of
/// `runs.parquet` (the first row is row 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A line of a CSV file, from 1 (the header).
    Line(u64),
    /// A row of a Parquet file, from 1.
    Row(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Row(n) => write!(f, "row {n}"),
        }
    }
}

/// What a field of a runs table must hold.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum ValueKind {
    /// A run index.
    Run,
    /// `true` or `false`.
    Bool,
    /// A number, or nothing.
    Number,
    /// One of the designs.
    Design(Vec<String>),
}

impl fmt::Display for ValueKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ValueKind::Run => write!(f, "a run index (an unsigned integer)"),
            ValueKind::Bool => write!(f, "`true` or `false`"),
            ValueKind::Number => write!(f, "a number or an empty field"),
            ValueKind::Design(designs) => {
                write!(f, "one of the manifest's designs ({})", names(designs))
            }
        }
    }
}

/// What is wrong with a runs table (the path and the line or row are the error's).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunsProblem {
    /// `runs.csv` is not CSV (or a record has another field count than the header).
    #[error("cannot read the runs table: {error}")]
    Csv {
        /// The decoder's error.
        error: csv::Error,
    },
    /// `runs.parquet` is not Parquet.
    #[error("cannot read the runs table: {error}")]
    Parquet {
        /// The decoder's error.
        error: parquet::errors::ParquetError,
    },
    /// A record batch of `runs.parquet` cannot be decoded.
    #[error("cannot read the runs table: {error}")]
    Batch {
        /// The decoder's error.
        error: arrow_schema::ArrowError,
    },
    /// The file is neither `.csv` nor `.parquet`.
    #[error("is neither a .csv nor a .parquet file: name the campaign's runs.csv or runs.parquet")]
    Format,
    /// A column the reader needs is absent.
    #[error("has no column `{column}`: the campaign writes one for every dispersion, requirement and summary metric")]
    MissingColumn {
        /// The column's name.
        column: String,
    },
    /// A Parquet column of another type than the campaign writes.
    #[error("column `{column}` is {found}, expected {expected}")]
    ColumnType {
        /// The column's name.
        column: String,
        /// Its type in the file.
        found: String,
        /// The type the campaign writes.
        expected: &'static str,
    },
    /// The columns are not exactly those of this campaign's table (merge and rerun).
    #[error("is not the runs table of this campaign (its columns differ): was it written by another campaign file or version?")]
    NotThisCampaign {
        /// The columns the campaign writes.
        expected: Vec<String>,
        /// The file's.
        found: Vec<String>,
    },
    /// A field that does not hold what its column does.
    #[error("column `{column}` holds {}, expected {expected}", field_text(.text))]
    Value {
        /// The column's name.
        column: String,
        /// The field's text.
        text: String,
        /// What it must hold.
        expected: ValueKind,
    },
    /// The `pass` column disagrees with the requirement columns of its row.
    #[error("run {run} of design `{design}` has `pass` {pass}, but its requirement columns say {}: rerun the campaign instead of editing the table", !.pass)]
    PassDisagrees {
        /// The run.
        run: u64,
        /// The design.
        design: String,
        /// The `pass` column's value.
        pass: bool,
    },
    /// A row not where the campaign writes it: each run once, in increasing order, with a
    /// row per design in the designs' order.
    #[error("run {run} of design `{design}` is out of place: the campaign writes each run once, in increasing order, with a row per design in the order {}; rerun the campaign (or `campaign merge` its shards) instead of editing the table", names(.designs))]
    OutOfPlace {
        /// The row's run.
        run: u64,
        /// The row's design.
        design: String,
        /// The designs, in their order.
        designs: Vec<String>,
    },
    /// Fewer or more runs than the manifest says were done.
    #[error("{rows} rows for {designs} designs, but manifest.json says {runs_done} runs were done: the table is cut short or has rows added; rerun the campaign")]
    RunsDone {
        /// The table's rows.
        rows: usize,
        /// The designs.
        designs: usize,
        /// The manifest's `runs_done`.
        runs_done: u64,
    },
    /// The last run lacks the rows of some designs.
    #[error("{rows} rows for {designs} designs, but the last run lacks a row of design `{missing}`: the table is cut short or has rows added; rerun the campaign")]
    LastRunIncomplete {
        /// The table's rows.
        rows: usize,
        /// The designs.
        designs: usize,
        /// The first design without a row in the last run.
        missing: String,
    },
}

/// Why an encoder could not write a table, a trajectory or the manifest.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The CSV writer.
    #[error("{0}")]
    Csv(csv::Error),
    /// The Parquet writer.
    #[error("{0}")]
    Parquet(parquet::errors::ParquetError),
    /// A record batch could not be assembled.
    #[error("{0}")]
    Arrow(arrow_schema::ArrowError),
    /// The manifest could not be encoded.
    #[error("{0}")]
    Json(serde_json::Error),
    /// The recorder of a kept trajectory.
    #[error("{0}")]
    Trajectory(cascade_sim::ProbeError),
}

/// [`ResultsProblem::ControllersDiffer`] in words.
fn supplied_in_words(then: &[String], now: &[String]) -> String {
    match (then.is_empty(), now.is_empty()) {
        (false, true) => format!(
            "these results ran designs with controllers supplied by the caller ({}), and this call supplies none (the `rlv-sim` command has none): rerun them from the library with the same controllers (`rlv_campaign::rerun_with`), or run the campaign again where they are (`rlvsim.campaign(..., controllers=...)` for Python ones)",
            then.join(", ")
        ),
        (true, _) => format!(
            "these results ran every design with its scenario's own controller, and this call supplies controllers ({}): rerun them without, or run the campaign with them into a new folder",
            now.join(", ")
        ),
        (false, false) => format!(
            "these results ran with the supplied controllers {}, and this call supplies {}: supply those the results were made with, or run the campaign again into a new folder",
            then.join(", "),
            now.join(", ")
        ),
    }
}
