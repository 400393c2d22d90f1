//! The report of a Monte Carlo campaign: markdown and SVG figures read from a results folder.
//!
//! [`write_report`] reads the folder a campaign writes (`manifest.json`, `runs.csv`,
//! `series.parquet`) and writes `report/report.md` and the figures it links in `report/`:
//!
//! 1. the campaign, its designs and its dispersions;
//! 2. pass rates per design and per requirement with 95 % Wilson score intervals ([`wilson`]);
//! 3. the worst runs per design by the largest RMS tracking error over the three channels, and
//!    the failed runs;
//! 4. histograms of the main metrics, the designs overlaid;
//! 5. 5/50/95 % envelopes of |error| over time, by the nearest-rank rule ([`nearest_rank`]);
//! 6. Spearman rank correlations between each dispersion and each main metric ([`spearman`]),
//!    with scatter plots;
//! 7. paired comparisons of the designs on the same runs.
//!
//! The report is a pure function of the folder: no clock, no environment, no hash-map order,
//! numbers written with a fixed number of significant digits, so the same folder gives the same
//! bytes. A malformed folder is an error ([`ReportError`]) that names the file, never a panic.
//!
//! The folder is read with the campaign's own readers: the manifest is
//! [`rlv_campaign::Manifest`] ([`rlv_campaign::read_manifest`]) and the runs table is read by
//! [`rlv_campaign::table::RunsTable`], which finds its columns by name and refuses rows the
//! campaign would not have written (out of run and design order, fewer or more runs than the
//! manifest says). What the report accepts is what the campaign writes; there is no second
//! schema of either file to keep in step.

use std::path::{Path, PathBuf};

use rlv_campaign::table::{RunRow, RunsLayout, RunsTable};
use rlv_campaign::{CampaignError, Manifest};

mod compose;
mod figures;
mod series;
mod stats;

pub use stats::{nearest_rank, spearman, wilson, Z95};

use series::DesignSeries;

/// The RMS tracking-error columns, one per channel (deg), whose maximum ranks the runs.
const RMS: [(&str, &str); 3] = [
    ("α", "channels.alpha.rms_error_deg"),
    ("β", "channels.beta.rms_error_deg"),
    ("μ", "channels.mu.rms_error_deg"),
];

/// The roll moment's total variation (N·m), the fourth main metric (optional in the folder).
const ROLL_TV: &str = "moments.roll.total_variation_nm";

/// The |error| columns of `series.parquet` and their channel symbols.
const ERRORS: [(&str, &str); 3] = [
    ("α", "error_alpha_deg"),
    ("β", "error_beta_deg"),
    ("μ", "error_mu_deg"),
];

/// Runs listed among the failures of a design, at most.
const FAILED_LISTED: usize = 20;

/// Worst runs listed per design.
const WORST_LISTED: usize = 5;

/// What is wrong with a campaign folder, or with writing its report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The manifest or the runs table cannot be read, or is not what the campaign writes:
    /// what the campaign's own readers found (the file, the line, what to do).
    #[error(transparent)]
    Results(#[from] CampaignError),
    /// The manifest names no design.
    #[error("{path}: `designs` is empty; see the campaign folder format (campaign, master_seed, runs, designs, dispersions, requirements)")]
    NoDesigns {
        /// The manifest.
        path: PathBuf,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}; the campaign writes it into its results folder")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A column the report needs is absent.
    #[error("{path} has no column `{column}`: the campaign writes one for every dispersion, requirement and summary metric")]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column's name.
        column: String,
    },
    /// The runs table holds no row.
    #[error("{path} holds no run: run the campaign before its report")]
    NoRuns {
        /// The file.
        path: PathBuf,
    },
    /// `series.parquet` cannot be decoded, or a column has the wrong type.
    #[error("{path}: {problem}")]
    Series {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: SeriesProblem,
    },
    /// A report file could not be written.
    #[error("cannot write {path}: {source}; check that the folder is writable")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// What is wrong with `series.parquet` (the path is the error's).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SeriesProblem {
    /// The file is not Parquet.
    #[error("{error}")]
    Parquet {
        /// The decoder's error.
        error: parquet::errors::ParquetError,
    },
    /// A record batch cannot be decoded.
    #[error("{error}")]
    Batch {
        /// The decoder's error.
        error: arrow_schema::ArrowError,
    },
    /// A column of another type than the campaign writes.
    #[error("column `{column}` is {found}, expected {expected}")]
    ColumnType {
        /// The column.
        column: String,
        /// Its type in the file.
        found: String,
        /// The type the campaign writes.
        expected: &'static str,
    },
    /// A row of a design the manifest does not have.
    #[error("row of design {name:?}, which is not in the manifest's designs {designs:?}")]
    UnknownDesign {
        /// The design's name in the row.
        name: String,
        /// The manifest's designs.
        designs: Vec<String>,
    },
}

/// The files [`write_report`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// `report/report.md`.
    pub markdown: PathBuf,
    /// The SVG figures in `report/`, in the order the markdown links them.
    pub figures: Vec<PathBuf>,
}

/// What the report reads of one row of the runs table: one run of one design.
#[derive(Debug, Clone)]
struct Row {
    run: u64,
    design: usize,
    dispersions: Vec<f64>,
    completed: bool,
    stop_kind: String,
    requirements: Vec<bool>,
    pass: bool,
    /// RMS error per channel (deg), NaN when absent.
    rms: [f64; 3],
    /// Roll-moment total variation (N·m), NaN when absent.
    roll_tv: f64,
}

impl Row {
    /// The report's view of a row, its metrics at `rms` and `roll_tv` in the row's metrics.
    fn of(r: &RunRow, rms: [usize; 3], roll_tv: Option<usize>) -> Self {
        let metric = |k: usize| r.metrics.get(k).copied().flatten().unwrap_or(f64::NAN);
        Self {
            run: r.run,
            design: r.design,
            dispersions: r.values.clone(),
            completed: r.completed,
            stop_kind: r.stop_kind.clone().unwrap_or_default(),
            requirements: r.requirements.clone(),
            pass: r.pass(),
            rms: rms.map(metric),
            roll_tv: roll_tv.map_or(f64::NAN, metric),
        }
    }

    /// The largest RMS error over the channels with a value and its channel, or `None`.
    fn max_rms(&self) -> Option<(f64, &'static str)> {
        RMS.iter()
            .zip(self.rms)
            .filter(|(_, v)| v.is_finite())
            .map(|((c, _), v)| (v, *c))
            .reduce(|a, b| if b.0 > a.0 { b } else { a })
    }
}

/// The campaign folder, read.
struct Campaign {
    manifest: Manifest,
    rows: Vec<Row>,
    /// Whether the runs table has the roll-moment column.
    has_roll_tv: bool,
    /// Per design: the time axis of its longest run and, per time index, the |error| per
    /// channel of every run present there.
    series: Vec<DesignSeries>,
}

/// Reads the campaign folder `dir` and writes `dir/report/report.md` and its SVG figures.
///
/// Same folder, same bytes. Errors name the file and what is wrong: a missing or unreadable
/// file, a manifest that is not a campaign's, a missing column, a malformed value, a row out
/// of place, no runs.
///
/// The folder is held for the whole report ([`rlv_campaign::run::hold`]); its files are
/// verified against the manifest before they are read ([`rlv_campaign::verify`]); the report's
/// files are each written whole under their name and recorded in the manifest's `added`.
pub fn write_report(dir: &Path) -> Result<ReportFiles, ReportError> {
    let _held = rlv_campaign::run::hold(
        dir,
        rlv_files::LockMode::Exclusive,
        "rlv-sim campaign report",
    )?;
    let campaign = read_campaign(dir)?;
    let out = dir.join("report");
    std::fs::create_dir_all(&out).map_err(|source| ReportError::Write {
        path: out.clone(),
        source,
    })?;
    let (markdown, figures) = compose::compose(&campaign);
    let mut written = Vec::with_capacity(figures.len());
    for (name, svg) in figures {
        let path = out.join(name);
        write_file(&path, &svg)?;
        written.push(path);
    }
    let md = out.join("report.md");
    write_file(&md, &markdown)?;
    let rels: Vec<String> = written
        .iter()
        .chain([&md])
        .filter_map(|p| p.strip_prefix(dir).ok())
        .map(|p| p.to_string_lossy().replace('\\', "/"))
        .collect();
    rlv_campaign::add_files(dir, &rels)?;
    Ok(ReportFiles {
        markdown: md,
        figures: written,
    })
}

/// Writes `text` whole under `path` (a temporary file renamed into place, never through a
/// link).
fn write_file(path: &Path, text: &str) -> Result<(), ReportError> {
    let write = || -> std::io::Result<()> {
        let mut f = rlv_files::AtomicFile::create(path)?;
        std::io::Write::write_all(&mut f, text.as_bytes())?;
        f.commit().map(drop)
    };
    write().map_err(|source| ReportError::Write {
        path: path.to_owned(),
        source,
    })
}

fn read_campaign(dir: &Path) -> Result<Campaign, ReportError> {
    let manifest = rlv_campaign::read_manifest(dir)?;
    rlv_campaign::verify(dir, &manifest)?;
    if manifest.designs.is_empty() {
        return Err(ReportError::NoDesigns {
            path: dir.join("manifest.json"),
        });
    }
    let path = dir.join("runs.csv");
    let mut layout = RunsLayout::of_manifest(&manifest);
    layout.metrics = RMS.iter().map(|(_, m)| (*m).to_owned()).collect();
    let table = RunsTable::read_csv(&path, &layout)?;
    if table.rows.is_empty() {
        return Err(ReportError::NoRuns { path });
    }
    let index = |m: &str| table.metric(m).unwrap_or(usize::MAX);
    let rms = RMS.map(|(_, m)| index(m));
    let roll_tv = table.metric(ROLL_TV);
    let rows = table
        .rows
        .iter()
        .map(|r| Row::of(r, rms, roll_tv))
        .collect();
    let series = series::read_series(&dir.join("series.parquet"), &manifest.designs)?;
    Ok(Campaign {
        manifest,
        rows,
        has_roll_tv: roll_tv.is_some(),
        series,
    })
}
