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

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use arrow_array::{Array, Float32Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::Deserialize;
use svg_figures::{render, Figure, Panel, Series, Trace};

/// The two-sided 95 % normal quantile z₀.₉₇₅ used for the pass-rate intervals.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The RMS tracking-error columns, one per channel (deg), whose maximum ranks the runs.
const RMS: [(&str, &str); 3] = [
    ("α", "m.channels.alpha.rms_error_deg"),
    ("β", "m.channels.beta.rms_error_deg"),
    ("μ", "m.channels.mu.rms_error_deg"),
];

/// The roll moment's total variation (N·m), the fourth main metric (optional in the folder).
const ROLL_TV: &str = "m.moments.roll.total_variation_nm";

/// The |error| columns of `series.parquet` and their channel symbols.
const ERRORS: [(&str, &str); 3] = [
    ("α", "error_alpha_deg"),
    ("β", "error_beta_deg"),
    ("μ", "error_mu_deg"),
];

/// Colours of the designs, in manifest order (cycled).
const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f",
];

/// Runs listed among the failures of a design, at most.
const FAILED_LISTED: usize = 20;

/// Worst runs listed per design.
const WORST_LISTED: usize = 5;

/// What is wrong with a campaign folder, or with writing its report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}; the campaign writes it into its results folder")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `manifest.json` is not JSON or lacks a key.
    #[error("{path}: {message}; see the campaign folder format (campaign, master_seed, runs, designs, dispersions, requirements)")]
    Manifest {
        /// The file.
        path: PathBuf,
        /// What serde found wrong, with its line and column.
        message: String,
    },
    /// A row or a value of `runs.csv` is malformed.
    #[error("{path}, line {line}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line, 1-based (the header is line 1).
        line: u64,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A column the report needs is absent.
    #[error("{path} has no column `{column}`: the campaign writes one for every dispersion, requirement and summary metric")]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column's name.
        column: String,
    },
    /// `runs.csv` holds no row.
    #[error("{path} holds no run: run the campaign before its report")]
    NoRuns {
        /// The file.
        path: PathBuf,
    },
    /// `series.parquet` cannot be decoded, or a column has the wrong type.
    #[error("{path}: {message}")]
    Series {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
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

/// The files [`write_report`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// `report/report.md`.
    pub markdown: PathBuf,
    /// The SVG figures in `report/`, in the order the markdown links them.
    pub figures: Vec<PathBuf>,
}

/// One dispersed parameter of the manifest.
#[derive(Debug, Clone, Deserialize)]
struct Dispersion {
    name: String,
    path: String,
    distribution: String,
}

/// One requirement of the manifest.
#[derive(Debug, Clone, Deserialize)]
struct Requirement {
    name: String,
    description: String,
}

/// The keys of `manifest.json` the report reads (others are ignored).
#[derive(Debug, Clone, Deserialize)]
struct Manifest {
    campaign: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    version: String,
    master_seed: u64,
    runs: u64,
    /// The runs written (absent from hand-made manifests: the rows are then not counted).
    #[serde(default)]
    runs_done: Option<u64>,
    designs: Vec<String>,
    dispersions: Vec<Dispersion>,
    requirements: Vec<Requirement>,
    #[serde(default)]
    series_every_s: Option<f64>,
}

/// One row of `runs.csv`: one run of one design.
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
    /// Whether `runs.csv` has the roll-moment column.
    has_roll_tv: bool,
    /// Per design: the time axis of its longest run and, per time index, the |error| per
    /// channel of every run present there.
    series: Vec<DesignSeries>,
}

/// Reads the campaign folder `dir` and writes `dir/report/report.md` and its SVG figures.
///
/// Same folder, same bytes. Errors name the file and what is wrong: a missing or unreadable
/// file, a manifest without a required key, a missing column, a malformed value, no runs.
pub fn write_report(dir: &Path) -> Result<ReportFiles, ReportError> {
    let campaign = read_campaign(dir)?;
    let out = dir.join("report");
    std::fs::create_dir_all(&out).map_err(|source| ReportError::Write {
        path: out.clone(),
        source,
    })?;
    let (markdown, figures) = compose(&campaign);
    let mut written = Vec::with_capacity(figures.len());
    for (name, svg) in figures {
        let path = out.join(name);
        write_file(&path, &svg)?;
        written.push(path);
    }
    let md = out.join("report.md");
    write_file(&md, &markdown)?;
    Ok(ReportFiles {
        markdown: md,
        figures: written,
    })
}

fn write_file(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Write {
        path: path.to_owned(),
        source,
    })
}

fn read_text(path: &Path) -> Result<String, ReportError> {
    std::fs::read_to_string(path).map_err(|source| ReportError::Read {
        path: path.to_owned(),
        source,
    })
}

fn read_campaign(dir: &Path) -> Result<Campaign, ReportError> {
    let path = dir.join("manifest.json");
    let manifest: Manifest =
        serde_json::from_str(&read_text(&path)?).map_err(|e| ReportError::Manifest {
            path: path.clone(),
            message: e.to_string(),
        })?;
    if manifest.designs.is_empty() {
        return Err(ReportError::Manifest {
            path,
            message: "`designs` is empty".into(),
        });
    }
    let (rows, has_roll_tv) = read_runs(&dir.join("runs.csv"), &manifest)?;
    let series = read_series(&dir.join("series.parquet"), &manifest.designs)?;
    Ok(Campaign {
        manifest,
        rows,
        has_roll_tv,
        series,
    })
}

/// The column indices of `runs.csv` the report reads.
struct RunColumns {
    run: usize,
    design: usize,
    completed: usize,
    stop_kind: Option<usize>,
    pass: usize,
    dispersions: Vec<usize>,
    requirements: Vec<usize>,
    rms: [usize; 3],
    roll_tv: Option<usize>,
}

impl RunColumns {
    fn of(path: &Path, headers: &csv::StringRecord, m: &Manifest) -> Result<Self, ReportError> {
        let find = |name: &str| headers.iter().position(|h| h == name);
        let need = |name: &str| {
            find(name).ok_or_else(|| ReportError::MissingColumn {
                path: path.to_owned(),
                column: name.to_owned(),
            })
        };
        let many = |prefix: &str, names: Vec<&str>| {
            names
                .into_iter()
                .map(|n| need(&format!("{prefix}{n}")))
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(Self {
            run: need("run")?,
            design: need("design")?,
            completed: need("completed")?,
            stop_kind: find("stop_kind"),
            pass: need("pass")?,
            dispersions: many(
                "d.",
                m.dispersions.iter().map(|d| d.name.as_str()).collect(),
            )?,
            requirements: many(
                "req.",
                m.requirements.iter().map(|r| r.name.as_str()).collect(),
            )?,
            rms: [need(RMS[0].1)?, need(RMS[1].1)?, need(RMS[2].1)?],
            roll_tv: find(ROLL_TV),
        })
    }
}

/// Reads `runs.csv` against the manifest; also whether it has the roll-moment column.
fn read_runs(path: &Path, m: &Manifest) -> Result<(Vec<Row>, bool), ReportError> {
    let text = read_text(path)?;
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let csv_error = |e: csv::Error| ReportError::Csv {
        path: path.to_owned(),
        line: e.position().map_or(1, csv::Position::line),
        message: e.to_string(),
    };
    let headers = reader.headers().map_err(csv_error)?.clone();
    let cols = RunColumns::of(path, &headers, m)?;
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        rows.push(parse_row(path, &record, &headers, &cols, m)?);
    }
    if rows.is_empty() {
        return Err(ReportError::NoRuns {
            path: path.to_owned(),
        });
    }
    check_layout(path, &rows, m)?;
    Ok((rows, cols.roll_tv.is_some()))
}

/// The rows as the campaign writes them: for each run in increasing order, one row per design
/// in the manifest's order, and as many runs as the manifest says were done. A row repeated,
/// dropped or moved by hand would otherwise be counted in the report as it stands.
fn check_layout(path: &Path, rows: &[Row], m: &Manifest) -> Result<(), ReportError> {
    let designs = m.designs.len().max(1);
    let bad = |i: usize, message: String| ReportError::Csv {
        path: path.to_owned(),
        // The header is line 1.
        line: i as u64 + 2,
        message,
    };
    for (i, r) in rows.iter().enumerate() {
        let design = i % designs;
        let previous = (i >= designs).then(|| rows[i - designs].run);
        let in_order = if design == 0 {
            previous.is_none_or(|p| r.run > p)
        } else {
            r.run == rows[i - design].run
        };
        if r.design != design || !in_order {
            return Err(bad(
                i,
                format!(
                    "run {} of design `{}` is out of place: the campaign writes each run once, in increasing order, with a row per design in the order {:?}; rerun the campaign (or `campaign merge` its shards) instead of editing the table",
                    r.run,
                    m.designs.get(r.design).map_or("?", String::as_str),
                    m.designs
                ),
            ));
        }
    }
    let runs = (rows.len() / designs) as u64;
    let expected = match m.runs_done {
        Some(done) if runs != done => format!("manifest.json says {done} runs were done"),
        _ if !rows.len().is_multiple_of(designs) => format!(
            "the last run lacks a row of design `{}`",
            m.designs[rows.len() % designs]
        ),
        _ => return Ok(()),
    };
    Err(bad(
        rows.len() - 1,
        format!(
            "{} rows for {} designs, but {expected}: the table is cut short or has rows added; rerun the campaign",
            rows.len(),
            designs,
        ),
    ))
}

/// Reads the fields of one record by column index.
struct Fields<'a> {
    path: &'a Path,
    record: &'a csv::StringRecord,
    headers: &'a csv::StringRecord,
    line: u64,
}

impl Fields<'_> {
    fn error(&self, col: usize, what: &str) -> ReportError {
        ReportError::Csv {
            path: self.path.to_owned(),
            line: self.line,
            message: format!(
                "column `{}` holds {:?}, expected {what}",
                self.headers.get(col).unwrap_or("?"),
                self.text(col)
            ),
        }
    }

    fn text(&self, col: usize) -> &str {
        self.record.get(col).unwrap_or("").trim()
    }

    fn bool(&self, col: usize) -> Result<bool, ReportError> {
        match self.text(col) {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(self.error(col, "`true` or `false`")),
        }
    }

    /// A float; an empty field is NaN (no value).
    fn float(&self, col: usize) -> Result<f64, ReportError> {
        match self.text(col) {
            "" => Ok(f64::NAN),
            t => t
                .parse()
                .map_err(|_| self.error(col, "a number or an empty field")),
        }
    }
}

fn parse_row(
    path: &Path,
    record: &csv::StringRecord,
    headers: &csv::StringRecord,
    cols: &RunColumns,
    m: &Manifest,
) -> Result<Row, ReportError> {
    let line = record.position().map_or(0, csv::Position::line);
    let f = Fields {
        path,
        record,
        headers,
        line,
    };
    let run = f
        .text(cols.run)
        .parse()
        .map_err(|_| f.error(cols.run, "a run index (an unsigned integer)"))?;
    let design_name = f.text(cols.design);
    let design = m
        .designs
        .iter()
        .position(|d| d == design_name)
        .ok_or_else(|| {
            f.error(
                cols.design,
                &format!("a design of the manifest {:?}", m.designs),
            )
        })?;
    let floats = |idx: &[usize]| {
        idx.iter()
            .map(|c| f.float(*c))
            .collect::<Result<Vec<_>, _>>()
    };
    Ok(Row {
        run,
        design,
        dispersions: floats(&cols.dispersions)?,
        completed: f.bool(cols.completed)?,
        stop_kind: cols
            .stop_kind
            .map(|c| f.text(c).to_owned())
            .unwrap_or_default(),
        requirements: cols
            .requirements
            .iter()
            .map(|c| f.bool(*c))
            .collect::<Result<_, _>>()?,
        pass: f.bool(cols.pass)?,
        rms: [
            f.float(cols.rms[0])?,
            f.float(cols.rms[1])?,
            f.float(cols.rms[2])?,
        ],
        roll_tv: cols.roll_tv.map_or(Ok(f64::NAN), |c| f.float(c))?,
    })
}

// ----- series.parquet -----

/// The columns of one record batch of `series.parquet`.
struct SeriesBatch<'a> {
    run: &'a UInt64Array,
    design: &'a StringArray,
    t: &'a Float64Array,
    errors: [&'a Float32Array; 3],
}

fn column<'a, T: 'static>(
    path: &Path,
    batch: &'a RecordBatch,
    name: &str,
    kind: &str,
) -> Result<&'a T, ReportError> {
    let col = batch
        .column_by_name(name)
        .ok_or_else(|| ReportError::MissingColumn {
            path: path.to_owned(),
            column: name.to_owned(),
        })?;
    col.as_any()
        .downcast_ref::<T>()
        .ok_or_else(|| ReportError::Series {
            path: path.to_owned(),
            message: format!("column `{name}` is {}, expected {kind}", col.data_type()),
        })
}

impl<'a> SeriesBatch<'a> {
    fn of(path: &Path, b: &'a RecordBatch) -> Result<Self, ReportError> {
        let f = |name| column::<Float32Array>(path, b, name, "Float32");
        Ok(Self {
            run: column(path, b, "run", "UInt64")?,
            design: column(path, b, "design", "Utf8")?,
            t: column(path, b, "t_s", "Float64")?,
            errors: [f(ERRORS[0].1)?, f(ERRORS[1].1)?, f(ERRORS[2].1)?],
        })
    }
}

/// Per design: the time axis of its longest run and the |error| of every run per time index.
type DesignSeries = (Vec<f64>, Vec<Vec<[f64; 3]>>);

/// Reads `series.parquet`: rows ordered by run, design and time, so the k-th row of a
/// (run, design) is its k-th sample.
fn read_series(path: &Path, designs: &[String]) -> Result<Vec<DesignSeries>, ReportError> {
    let series_error = |e: &dyn std::fmt::Display| ReportError::Series {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|source| ReportError::Read {
        path: path.to_owned(),
        source,
    })?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.build())
        .map_err(|e| series_error(&e))?;
    let mut out: Vec<DesignSeries> = vec![(Vec::new(), Vec::new()); designs.len()];
    let mut current: Option<(u64, usize)> = None;
    let mut k = 0usize;
    for batch in reader {
        let batch = batch.map_err(|e| series_error(&e))?;
        let cols = SeriesBatch::of(path, &batch)?;
        for i in 0..batch.num_rows() {
            let name = cols.design.value(i);
            let Some(d) = designs.iter().position(|n| n == name) else {
                return Err(series_error(&format!(
                    "row of design {name:?}, which is not in the manifest's designs {designs:?}"
                )));
            };
            let key = (cols.run.value(i), d);
            if current != Some(key) {
                (current, k) = (Some(key), 0);
            }
            let (times, values) = &mut out[d];
            if times.len() == k {
                times.push(cols.t.value(i));
                values.push(Vec::new());
            }
            let e = cols.errors.map(|c| f64::from(c.value(i)).abs());
            values[k].push(e);
            k += 1;
        }
    }
    Ok(out)
}

// ----- Statistics -----

/// The Wilson score interval for a binomial proportion: `passes` successes in `n` trials at
/// the normal quantile `z` (1.96 for 95 %), as (lower, upper) in [0, 1].
///
/// With p̂ = k/n: (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n) (Wilson 1927,
/// Eq. (11); Newcombe 1998, method 3). Unlike the Wald interval it stays inside [0, 1] and
/// keeps its coverage near p = 0 and p = 1. `passes` above `n` is taken as `n`; `n = 0` (no
/// information) gives (0, 1).
pub fn wilson(passes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (passes.min(n) as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (
        (centre - half).clamp(0.0, 1.0),
        (centre + half).clamp(0.0, 1.0),
    )
}

/// Ranks 1…n of the values, ties given the average of the ranks they span.
fn average_ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|a, b| v[*a].total_cmp(&v[*b]));
    let mut ranks = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for o in &order[i..=j] {
            ranks[*o] = rank;
        }
        i = j + 1;
    }
    ranks
}

/// Spearman's rank correlation ρ of paired samples: the Pearson correlation of their ranks,
/// ties given average ranks (Spearman 1904; the tie rule of Kendall, "Rank Correlation
/// Methods", ch. 3).
///
/// `None` when the slices differ in length, hold fewer than two pairs or a non-finite value,
/// or when either sample is constant (ρ is undefined).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 || x.iter().chain(y).any(|v| !v.is_finite()) {
        return None;
    }
    let (rx, ry) = (average_ranks(x), average_ranks(y));
    let mean = (x.len() as f64 + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        let (a, b) = (a - mean, b - mean);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// The p-th percentile (0 < p ≤ 100) of values sorted ascending by the nearest-rank rule: the
/// value of rank ⌈p·n/100⌉ (1-based; rank 1 for p = 0). `None` for no values or p outside
/// [0, 100]. It is always one of the values, never an interpolation.
pub fn nearest_rank(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let rank = (p / 100.0 * sorted.len() as f64).ceil() as usize;
    sorted.get(rank.clamp(1, sorted.len()) - 1).copied()
}

/// The finite values, sorted ascending.
fn sorted_finite(v: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut s: Vec<f64> = v.into_iter().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s
}

/// `v` with `digits` significant digits ("0.2553", "12.30", "1.235e7"); "—" when not finite.
fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let p = digits.max(1) - 1;
    let rounded: f64 = format!("{v:.p$e}").parse().unwrap_or(v);
    let e = rounded.abs().log10().floor() as i32;
    if !(-3..6).contains(&e) {
        return format!("{v:.p$e}");
    }
    let decimals = (p as i32 - e).max(0) as usize;
    format!("{rounded:.decimals$}")
}

// ----- Composition -----

/// The markdown and the figures (file name, SVG) of the report.
fn compose(c: &Campaign) -> (String, Vec<(String, String)>) {
    let mut md = String::new();
    let mut figs = Vec::new();
    header(&mut md, c);
    pass_rates(&mut md, c);
    worst_cases(&mut md, c);
    histograms(&mut md, &mut figs, c);
    envelopes(&mut md, &mut figs, c);
    sensitivity(&mut md, &mut figs, c);
    paired(&mut md, &mut figs, c);
    (md, figs)
}

/// Escapes a table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn header(md: &mut String, c: &Campaign) {
    let m = &c.manifest;
    let _ = writeln!(md, "# Campaign report: {}\n", cell(&m.campaign));
    if !m.description.is_empty() {
        let _ = writeln!(md, "{}\n", m.description.trim());
    }
    let designs: Vec<String> = m.designs.iter().map(|d| format!("`{d}`")).collect();
    let _ = writeln!(md, "- Designs: {}", designs.join(", "));
    let _ = writeln!(
        md,
        "- Runs: {} planned, {} rows read (one per run and design)",
        m.runs,
        c.rows.len()
    );
    let _ = writeln!(md, "- Master seed: {}", m.master_seed);
    if !m.version.is_empty() {
        let _ = writeln!(md, "- Version: {}", m.version);
    }
    if let Some(every) = m.series_every_s {
        let _ = writeln!(md, "- Time series sampled every {} s", sig(every, 3));
    }
    let _ = writeln!(md, "\n## Dispersions\n");
    let _ = writeln!(md, "| name | path | distribution |\n|---|---|---|");
    for d in &m.dispersions {
        let _ = writeln!(
            md,
            "| {} | `{}` | {} |",
            cell(&d.name),
            cell(&d.path),
            cell(&d.distribution)
        );
    }
    let _ = writeln!(md, "\n## Requirements\n");
    let _ = writeln!(md, "| name | description |\n|---|---|");
    for r in &m.requirements {
        let _ = writeln!(md, "| {} | {} |", cell(&r.name), cell(&r.description));
    }
}

/// The rows of design `d`, in file order.
fn of_design(c: &Campaign, d: usize) -> impl Iterator<Item = &Row> {
    c.rows.iter().filter(move |r| r.design == d)
}

fn rate_row(md: &mut String, design: &str, what: &str, passes: u64, n: u64) {
    let (lo, hi) = wilson(passes, n, Z95);
    let rate = if n == 0 {
        f64::NAN
    } else {
        passes as f64 / n as f64
    };
    let _ = writeln!(
        md,
        "| {} | {} | {passes} | {n} | {} | {}–{} |",
        cell(design),
        cell(what),
        sig(rate, 4),
        sig(lo, 4),
        sig(hi, 4)
    );
}

fn pass_rates(md: &mut String, c: &Campaign) {
    let _ = writeln!(md, "\n## Pass rates\n");
    let _ = writeln!(
        md,
        "Intervals are 95 % Wilson score intervals (Wilson 1927; z = {}). \"all\" is the \
         `pass` column: every requirement met.\n",
        sig(Z95, 4)
    );
    let _ = writeln!(
        md,
        "| design | requirement | passed | runs | rate | 95 % interval |\n|---|---|---|---|---|---|"
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let n = of_design(c, d).count() as u64;
        let passes = of_design(c, d).filter(|r| r.pass).count() as u64;
        rate_row(md, name, "all", passes, n);
        for (k, req) in c.manifest.requirements.iter().enumerate() {
            let passes = of_design(c, d)
                .filter(|r| r.requirements.get(k) == Some(&true))
                .count() as u64;
            rate_row(md, name, &req.name, passes, n);
        }
    }
    let _ = writeln!(
        md,
        "\n| design | completed | stopped early |\n|---|---|---|"
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let done = of_design(c, d).filter(|r| r.completed).count();
        let mut kinds: Vec<(&str, usize)> = Vec::new();
        for r in of_design(c, d).filter(|r| !r.completed) {
            let kind = if r.stop_kind.is_empty() {
                "unstated"
            } else {
                r.stop_kind.as_str()
            };
            match kinds.iter_mut().find(|(k, _)| *k == kind) {
                Some((_, n)) => *n += 1,
                None => kinds.push((kind, 1)),
            }
        }
        kinds.sort();
        let stopped: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let stopped = if stopped.is_empty() {
            "0".to_owned()
        } else {
            stopped.join(", ")
        };
        let _ = writeln!(md, "| {} | {done} | {} |", cell(name), cell(&stopped));
    }
}

fn worst_cases(md: &mut String, c: &Campaign) {
    let _ = writeln!(md, "\n## Worst cases\n");
    let _ = writeln!(
        md,
        "Per design, the {WORST_LISTED} runs with the largest RMS tracking error over the three \
         channels (deg), and the runs that failed a requirement (at most {FAILED_LISTED} listed)."
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let mut ranked: Vec<(&Row, f64, &str)> = of_design(c, d)
            .filter_map(|r| r.max_rms().map(|(v, ch)| (r, v, ch)))
            .collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.run.cmp(&b.0.run)));
        let _ = writeln!(md, "\n### Design `{name}`\n");
        let _ = writeln!(
            md,
            "| rank | run | max RMS error (deg) | channel | pass |\n|---|---|---|---|---|"
        );
        for (i, (r, v, ch)) in ranked.iter().take(WORST_LISTED).enumerate() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {ch} | {} |",
                i + 1,
                r.run,
                sig(*v, 4),
                r.pass
            );
        }
        let mut failed: Vec<u64> = of_design(c, d).filter(|r| !r.pass).map(|r| r.run).collect();
        failed.sort_unstable();
        let listed: Vec<String> = failed
            .iter()
            .take(FAILED_LISTED)
            .map(u64::to_string)
            .collect();
        let more = failed.len().saturating_sub(FAILED_LISTED);
        let tail = if more > 0 {
            format!(" (and {more} more)")
        } else {
            String::new()
        };
        let list = if listed.is_empty() {
            "none".to_owned()
        } else {
            listed.join(", ")
        };
        let _ = writeln!(md, "\nFailed runs ({}): {list}{tail}", failed.len());
    }
}

fn color(d: usize) -> &'static str {
    COLORS[d % COLORS.len()]
}

/// A figure of one column of panels over `x_range`.
fn figure(title: String, xlabel: String, x_range: (f64, f64), panels: Vec<Panel>) -> Figure {
    Figure {
        title,
        subtitle: None,
        xlabel,
        x_range,
        columns: 1,
        panels,
    }
}

/// The range of the finite values, widened when it is a single value; (0, 1) for none.
fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let s = sorted_finite(values);
    match (s.first(), s.last()) {
        (Some(lo), Some(hi)) if hi > lo => (*lo, *hi),
        (Some(v), Some(_)) => {
            let half = if *v == 0.0 { 0.5 } else { 0.1 * v.abs() };
            (v - half, v + half)
        }
        _ => (0.0, 1.0),
    }
}

/// `range` widened by 5 % on each side, so that markers at its ends are drawn whole.
fn padded((lo, hi): (f64, f64)) -> (f64, f64) {
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Counts per bin of `edges` (equal bins; the last bin includes its upper edge).
fn histogram(values: &[f64], edges: &[f64]) -> Vec<f64> {
    let bins = edges.len().saturating_sub(1);
    let mut counts = vec![0.0; bins];
    let (Some(lo), Some(hi)) = (edges.first(), edges.last()) else {
        return counts;
    };
    for v in values.iter().filter(|v| v.is_finite()) {
        let i = ((v - lo) / (hi - lo) * bins as f64).floor();
        if i >= 0.0 && v <= hi {
            let i = (i as usize).min(bins.saturating_sub(1));
            if let Some(c) = counts.get_mut(i) {
                *c += 1.0;
            }
        }
    }
    counts
}

/// A histogram panel of one metric over `range`, the designs overlaid on the same bins.
fn histogram_panel(
    c: &Campaign,
    ylabel: String,
    range: (f64, f64),
    metric: impl Fn(&Row) -> f64,
) -> Panel {
    let per_design: Vec<Vec<f64>> = (0..c.manifest.designs.len())
        .map(|d| of_design(c, d).map(&metric).collect())
        .collect();
    let n = per_design.iter().map(Vec::len).max().unwrap_or(1).max(1);
    // Sturges' rule: ⌈log₂ n⌉ + 1 bins.
    let bins = (n as f64).log2().ceil() as usize + 1;
    let (lo, hi) = range;
    let edges: Vec<f64> = (0..=bins)
        .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
        .collect();
    let series = per_design
        .iter()
        .enumerate()
        .map(|(d, v)| Series {
            label: c.manifest.designs[d].clone(),
            color: color(d),
            dashed: d % 2 == 1,
            trace: Trace::Steps {
                edges: edges.clone(),
                counts: histogram(v, &edges),
                filled: false,
            },
        })
        .collect();
    Panel::new(ylabel, series)
}

fn histograms(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Histograms\n");
    let _ = writeln!(
        md,
        "Runs per bin, the designs overlaid on the same bins (Sturges' rule: ⌈log₂ n⌉ + 1 equal \
         bins for n runs per design). The three RMS errors share one axis in degrees; the roll \
         moment's total variation has its own figure.\n"
    );
    let x_range = span(c.rows.iter().flat_map(|r| r.rms));
    let panels = RMS
        .iter()
        .enumerate()
        .map(|(k, (ch, _))| {
            let mut p = histogram_panel(c, "runs".into(), x_range, |r| r.rms[k]);
            p.title = Some(format!("RMS tracking error {ch}"));
            p
        })
        .collect();
    let fig = figure(
        format!("{}: RMS tracking error per run", c.manifest.campaign),
        "RMS tracking error (deg)".into(),
        x_range,
        panels,
    );
    push_figure(md, figs, "histogram-rms.svg", "RMS error histograms", &fig);
    if c.has_roll_tv {
        let x_range = span(c.rows.iter().map(|r| r.roll_tv));
        let p = histogram_panel(c, "runs".into(), x_range, |r| r.roll_tv);
        let fig = figure(
            format!(
                "{}: total variation of the roll moment",
                c.manifest.campaign
            ),
            "total variation of the roll moment (N·m)".into(),
            x_range,
            vec![p],
        );
        push_figure(
            md,
            figs,
            "histogram-roll-tv.svg",
            "roll-moment total variation histogram",
            &fig,
        );
    }
}

fn push_figure(
    md: &mut String,
    figs: &mut Vec<(String, String)>,
    name: &str,
    alt: &str,
    fig: &Figure,
) {
    let _ = writeln!(md, "![{alt}]({name})\n");
    figs.push((name.to_owned(), render(fig)));
}

fn envelopes(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Percentile envelopes\n");
    let _ = writeln!(
        md,
        "At each sample time, the 5 %, 50 % and 95 % percentiles of |error| over the runs of a \
         design present at that time (a run that stopped early drops out), by the nearest-rank \
         rule: the p-th percentile of n sorted values is the value of rank ⌈p·n/100⌉. Band: \
         5–95 %; line: median.\n"
    );
    let mut panels = Vec::new();
    for (ch, (symbol, _)) in ERRORS.iter().enumerate() {
        let mut series = Vec::new();
        for (d, (times, values)) in c.series.iter().enumerate() {
            let name = &c.manifest.designs[d];
            let pct = |p: f64| -> Vec<f64> {
                values
                    .iter()
                    .map(|at| {
                        let s = sorted_finite(at.iter().map(|e| e[ch]));
                        nearest_rank(&s, p).unwrap_or(f64::NAN)
                    })
                    .collect()
            };
            series.push(Series {
                label: format!("{name}: median"),
                color: color(d),
                dashed: false,
                trace: Trace::Line {
                    x: times.clone(),
                    y: pct(50.0),
                },
            });
            series.push(Series {
                label: format!("{name}: 5–95 %"),
                color: color(d),
                dashed: false,
                trace: Trace::Band {
                    x: times.clone(),
                    lo: pct(5.0),
                    hi: pct(95.0),
                },
            });
        }
        panels.push(Panel::new(format!("|error {symbol}| (deg)"), series));
    }
    let x_range = span(c.series.iter().flat_map(|(t, _)| t.iter().copied()));
    let fig = figure(
        format!("{}: |tracking error| percentiles", c.manifest.campaign),
        "t (s)".into(),
        x_range,
        panels,
    );
    push_figure(
        md,
        figs,
        "envelopes.svg",
        "percentile envelopes of |error|",
        &fig,
    );
}

/// A main metric: its label and its value in a row (NaN when absent).
type Metric = (String, Box<dyn Fn(&Row) -> f64>);

/// The main metrics of the sensitivity table.
fn main_metrics(c: &Campaign) -> Vec<Metric> {
    let mut m: Vec<Metric> = vec![(
        "max RMS error".into(),
        Box::new(|r: &Row| r.max_rms().map_or(f64::NAN, |v| v.0)),
    )];
    for (k, (ch, _)) in RMS.iter().enumerate() {
        m.push((format!("RMS error {ch}"), Box::new(move |r: &Row| r.rms[k])));
    }
    if c.has_roll_tv {
        m.push(("roll-moment TV".into(), Box::new(|r: &Row| r.roll_tv)));
    }
    m
}

/// A file-name-safe form of a name: ASCII letters, digits, '-' and '_', others as '_'.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn sensitivity(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let _ = writeln!(md, "\n## Sensitivity\n");
    let _ = writeln!(
        md,
        "Spearman rank correlation ρ between each dispersed parameter and each main metric, per \
         design, over the runs where both have a value (ties get average ranks; \"—\" where ρ \
         is undefined). Scatter plots: the max RMS error over the channels against each \
         dispersion.\n"
    );
    let metrics = main_metrics(c);
    let names: Vec<&str> = metrics.iter().map(|(n, _)| n.as_str()).collect();
    let _ = writeln!(
        md,
        "| design | dispersion | {} |\n|---|---|{}",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    for (d, design) in c.manifest.designs.iter().enumerate() {
        for (k, disp) in c.manifest.dispersions.iter().enumerate() {
            let cells: Vec<String> = metrics
                .iter()
                .map(|(_, f)| {
                    let (x, y): (Vec<f64>, Vec<f64>) = of_design(c, d)
                        .map(|r| (r.dispersions.get(k).copied().unwrap_or(f64::NAN), f(r)))
                        .filter(|(x, y)| x.is_finite() && y.is_finite())
                        .unzip();
                    spearman(&x, &y).map_or("—".into(), |rho| sig(rho, 3))
                })
                .collect();
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                cell(design),
                cell(&disp.name),
                cells.join(" | ")
            );
        }
    }
    let _ = writeln!(md);
    for (k, disp) in c.manifest.dispersions.iter().enumerate() {
        let x_of = |r: &Row| r.dispersions.get(k).copied().unwrap_or(f64::NAN);
        let series = (0..c.manifest.designs.len())
            .map(|d| {
                let (x, y) = of_design(c, d)
                    .map(|r| (x_of(r), r.max_rms().map_or(f64::NAN, |v| v.0)))
                    .unzip();
                Series {
                    label: c.manifest.designs[d].clone(),
                    color: color(d),
                    dashed: false,
                    trace: Trace::Points { x, y },
                }
            })
            .collect();
        let fig = figure(
            format!(
                "{}: max RMS error against {}",
                c.manifest.campaign, disp.name
            ),
            format!("{} ({})", disp.name, disp.path),
            padded(span(c.rows.iter().map(x_of))),
            vec![Panel::new("max RMS error (deg)", series)],
        );
        let name = format!("scatter-{}.svg", file_stem(&disp.name));
        push_figure(
            md,
            figs,
            &name,
            &format!("max RMS error against {}", disp.name),
            &fig,
        );
    }
}

/// The max RMS error of design `d` by run index (runs without a value left out).
fn max_rms_by_run(c: &Campaign, d: usize) -> Vec<(u64, f64)> {
    let mut v: Vec<(u64, f64)> = of_design(c, d)
        .filter_map(|r| r.max_rms().map(|m| (r.run, m.0)))
        .collect();
    v.sort_by_key(|p| p.0);
    v
}

fn paired(md: &mut String, figs: &mut Vec<(String, String)>, c: &Campaign) {
    let designs = &c.manifest.designs;
    if designs.len() < 2 {
        return;
    }
    let _ = writeln!(md, "\n## Paired comparison\n");
    let _ = writeln!(
        md,
        "Per pair of designs A, B, on the runs both have (the same dispersed parameters): the \
         fraction of runs where A's max RMS error is below B's, and the median (nearest rank) \
         of A − B, in degrees.\n"
    );
    let _ = writeln!(
        md,
        "| A | B | runs | fraction A < B | median A − B (deg) |\n|---|---|---|---|---|"
    );
    let mut pending = Vec::new();
    for a in 0..designs.len() {
        for b in a + 1..designs.len() {
            let vb = max_rms_by_run(c, b);
            let pairs: Vec<(f64, f64)> = max_rms_by_run(c, a)
                .into_iter()
                .filter_map(|(run, x)| {
                    let i = vb.binary_search_by_key(&run, |p| p.0).ok()?;
                    vb.get(i).map(|p| (x, p.1))
                })
                .collect();
            let n = pairs.len();
            let below = pairs.iter().filter(|(x, y)| x < y).count();
            let fraction = if n == 0 {
                f64::NAN
            } else {
                below as f64 / n as f64
            };
            let diff = sorted_finite(pairs.iter().map(|(x, y)| x - y));
            let median = nearest_rank(&diff, 50.0).unwrap_or(f64::NAN);
            let _ = writeln!(
                md,
                "| {} | {} | {n} | {} | {} |",
                cell(&designs[a]),
                cell(&designs[b]),
                sig(fraction, 4),
                sig(median, 4)
            );
            pending.push((a, b, pairs));
        }
    }
    let _ = writeln!(md);
    for (a, b, pairs) in pending {
        let (lo, hi) = span(pairs.iter().flat_map(|(x, y)| [*x, *y]));
        let (x, y) = pairs.into_iter().unzip();
        let series = vec![
            Series {
                label: "runs".into(),
                color: color(0),
                dashed: false,
                trace: Trace::Points { x, y },
            },
            Series {
                label: "A = B".into(),
                color: "#7f7f7f",
                dashed: true,
                trace: Trace::Line {
                    x: vec![lo, hi],
                    y: vec![lo, hi],
                },
            },
        ];
        let fig = figure(
            format!(
                "max RMS error per run: {} against {}",
                designs[b], designs[a]
            ),
            format!("{} (A): max RMS error (deg)", designs[a]),
            padded((lo, hi)),
            vec![Panel::new(format!("{} (B) (deg)", designs[b]), series)],
        );
        let name = format!(
            "paired-{}-{}.svg",
            file_stem(&designs[a]),
            file_stem(&designs[b])
        );
        push_figure(
            md,
            figs,
            &name,
            &format!("{} against {}", designs[b], designs[a]),
            &fig,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        let cases: &[(f64, usize, &str)] = &[
            (0.255_288_5, 4, "0.2553"),
            (1.0, 4, "1.000"),
            (0.0, 4, "0"),
            (-0.4, 4, "-0.4000"),
            (9.999_96, 4, "10.00"),
            (123_456.0, 3, "123000"),
            (1.234_5e7, 4, "1.234e7"),
            (2.5e-5, 2, "2.5e-5"),
            (f64::NAN, 4, "—"),
        ];
        for (v, d, want) in cases {
            assert_eq!(sig(*v, *d), *want, "{v} to {d} digits");
        }
    }

    #[test]
    fn average_ranks_share_ties() {
        assert_eq!(average_ranks(&[3.0, 1.0, 2.0, 2.0]), [4.0, 1.0, 2.5, 2.5]);
        assert_eq!(average_ranks(&[5.0, 5.0, 5.0]), [2.0, 2.0, 2.0]);
    }

    #[test]
    fn histogram_counts_every_value_in_range_once() {
        let edges = [0.0, 1.0, 2.0, 3.0];
        let counts = histogram(&[0.0, 0.5, 1.0, 2.9, 3.0, -0.1, 3.1, f64::NAN], &edges);
        assert_eq!(counts, [2.0, 1.0, 2.0]);
    }
}
