//! The results tables: a run's summary flattened into named metrics, the requirement
//! patterns over them, and the `runs` and `series` writers (CSV and Parquet).

use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{
    ArrayRef, BooleanArray, Float32Array, Float64Array, RecordBatch, StringArray, UInt64Array,
};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

use crate::error::CampaignError;
use rlv_files::AtomicFile;
use rlv_scenario::FieldPath;
use rlv_scenario::{Scenario, ScenarioError};
use rlv_sim::summary::{quantity_of, Entry, EntryValue, Summary};

/// The summary's metrics by name (`channels.alpha.rms_error_deg`,
/// `moments.roll.total_variation_nm`, `saturation.fraction.delta_a`), in the order of a JSON
/// object with sorted keys (the tables' column order), from the summary's schema
/// ([`rlv_sim::summary::schema`]). A metric without a value (unavailable, non-finite) is `None`.
pub fn flatten(summary: &Summary) -> Vec<(String, Option<f64>)> {
    let mut entries: Vec<Entry> = summary
        .entries()
        .into_iter()
        .filter(Entry::is_metric)
        .collect();
    entries.sort_by(|a, b| a.json_order().cmp(&b.json_order()));
    entries
        .into_iter()
        .map(|e| match e.value {
            EntryValue::Number(x) => (e.name, Some(x)),
            _ => (e.name, None),
        })
        .collect()
}

/// The metric keys of a scenario's summary, from a run of its first few samples.
pub(crate) fn probe_metrics(
    scenario: &Scenario,
    file: &Path,
) -> Result<Vec<String>, ScenarioError> {
    let probe = scenario.shortened(4).map_err(|e| invalid_probe(file, &e))?;
    let built = probe.build(
        &file.display().to_string(),
        file.parent().unwrap_or(Path::new(".")),
    )?;
    let report = rlv_sim::run_scenario(&probe, &built, &mut ());
    Ok(flatten(&report.summary)
        .into_iter()
        .map(|(k, _)| k)
        .collect())
}

fn invalid_probe(file: &Path, e: &dyn std::fmt::Display) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.display().to_string(),
        field: "duration_s",
        problem: format!("cannot shorten the scenario for its metric names: {e}"),
    }
}

/// A metric pattern: dot-separated parts, `*` matching any one part, resolved against the
/// campaign's metric columns.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricPattern {
    /// The pattern as written.
    pub text: String,
    /// The columns it matches, by index into the metric list.
    pub columns: Vec<usize>,
}

impl MetricPattern {
    /// Resolves `text` against `metrics`; an error (naming close keys) when nothing matches.
    pub fn new(text: &str, metrics: &[String]) -> Result<Self, String> {
        let parts: Vec<&str> = text.split('.').collect();
        let columns: Vec<usize> = metrics
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                let mp: Vec<&str> = m.split('.').collect();
                mp.len() == parts.len() && mp.iter().zip(&parts).all(|(a, b)| *b == "*" || a == b)
            })
            .map(|(i, _)| i)
            .collect();
        if columns.is_empty() {
            let first = parts.first().copied().unwrap_or("");
            let near: Vec<&str> = metrics
                .iter()
                .filter(|m| m.split('.').next() == Some(first))
                .map(String::as_str)
                .take(12)
                .collect();
            let hint = if near.is_empty() {
                let mut tops: Vec<&str> =
                    metrics.iter().filter_map(|m| m.split('.').next()).collect();
                tops.dedup();
                format!("the summary's groups are {}", tops.join(", "))
            } else {
                format!("metrics under `{first}`: {}", near.join(", "))
            };
            return Err(format!(
                "`{text}` matches no summary metric ({hint}); `*` matches one part"
            ));
        }
        Ok(Self {
            text: text.to_owned(),
            columns,
        })
    }

    /// The largest matched value; `None` when any match has no value.
    pub fn max(&self, values: &[Option<f64>]) -> Option<f64> {
        let mut m = f64::NEG_INFINITY;
        for &c in &self.columns {
            m = m.max(values.get(c).copied().flatten()?);
        }
        Some(m)
    }

    /// The smallest matched value; `None` when any match has no value.
    pub fn min(&self, values: &[Option<f64>]) -> Option<f64> {
        let mut m = f64::INFINITY;
        for &c in &self.columns {
            m = m.min(values.get(c).copied().flatten()?);
        }
        Some(m)
    }
}

/// One row of the runs table: one design in one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// The run index.
    pub run: u64,
    /// The design (index into the campaign's designs).
    pub design: usize,
    /// Every dispersion's value (the same for every design of a run; the value drawn even
    /// where the dispersion does not apply to this design).
    pub values: Vec<f64>,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Why it stopped (the summary's stop kind, or `invalid` for a scenario the values made
    /// invalid).
    pub stop_kind: Option<String>,
    /// When it stopped, s.
    pub stop_time_s: Option<f64>,
    /// The stop's message.
    pub stop_message: Option<String>,
    /// The metrics, in the campaign's metric order.
    pub metrics: Vec<Option<f64>>,
    /// Each requirement met.
    pub requirements: Vec<bool>,
}

impl RunRow {
    /// Whether every requirement is met.
    pub fn pass(&self) -> bool {
        self.requirements.iter().all(|r| *r)
    }
}

/// The column names of the runs table for these dispersions, metrics and requirements.
pub fn run_columns(
    dispersions: &[String],
    metrics: &[String],
    requirements: &[String],
) -> Vec<String> {
    let mut c = vec!["run".to_owned(), "design".to_owned()];
    c.extend(dispersions.iter().map(|d| format!("d.{d}")));
    c.extend(
        ["completed", "stop_kind", "stop_time_s", "stop_message"]
            .iter()
            .map(|s| (*s).to_owned()),
    );
    c.extend(metrics.iter().map(|m| format!("m.{m}")));
    c.extend(requirements.iter().map(|r| format!("req.{r}")));
    c.push("pass".to_owned());
    c
}

/// A number as CSV text: the shortest form that reads back to the same bits; empty for none.
fn number(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:?}"),
        _ => String::new(),
    }
}

/// The CSV text of a row, field by field (the design by name).
pub fn csv_fields(row: &RunRow, design_names: &[String]) -> Vec<String> {
    let mut f = vec![row.run.to_string(), design_names[row.design].clone()];
    f.extend(row.values.iter().map(|v| number(Some(*v))));
    f.push(row.completed.to_string());
    f.push(row.stop_kind.clone().unwrap_or_default());
    f.push(number(row.stop_time_s));
    f.push(row.stop_message.clone().unwrap_or_default());
    f.extend(row.metrics.iter().map(|v| number(*v)));
    f.extend(row.requirements.iter().map(bool::to_string));
    f.push(row.pass().to_string());
    f
}

fn io<'a>(path: &'a Path, what: &'static str) -> impl FnOnce(std::io::Error) -> CampaignError + 'a {
    move |source| CampaignError::Io {
        path: path.display().to_string(),
        what,
        source,
    }
}

fn table_error(path: &Path, e: impl std::fmt::Display) -> CampaignError {
    CampaignError::Table {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writer properties shared by the tables ([`rlv_output::writer_properties`]: LZ4 pages,
/// floats byte-stream split, the `dictionary` columns dictionary-encoded), the campaign and
/// version in the file metadata (no time, no host: the same rows give the same bytes).
fn properties(campaign: &str, schema: &Schema, dictionary: &[&str]) -> WriterProperties {
    rlv_output::writer_properties(
        schema,
        dictionary,
        vec![
            KeyValue::new("campaign".to_owned(), campaign.to_owned()),
            KeyValue::new(
                rlv_output::VERSION_KEY.to_owned(),
                env!("CARGO_PKG_VERSION").to_owned(),
            ),
        ],
    )
}

/// A column: its name, type, whether it may be empty, the scenario field or summary value it
/// holds, and its unit (in the field metadata).
fn field(
    name: &str,
    data: DataType,
    nullable: bool,
    path: Option<&str>,
    unit: Option<&str>,
) -> Field {
    let mut meta = std::collections::HashMap::new();
    if let Some(u) = unit {
        meta.insert(rlv_output::UNIT_KEY.to_owned(), u.to_owned());
    }
    if let Some(p) = path {
        meta.insert("path".to_owned(), p.to_owned());
    }
    Field::new(name, data, nullable).with_metadata(meta)
}

/// Writes the runs table as CSV and Parquet, both renamed into place by [`RunsWriter::finish`].
pub struct RunsWriter {
    csv: csv::Writer<AtomicFile>,
    parquet: ArrowWriter<AtomicFile>,
    schema: SchemaRef,
    designs: Vec<String>,
    paths: (std::path::PathBuf, std::path::PathBuf),
}

impl RunsWriter {
    /// Starts `runs.csv` and `runs.parquet` in `dir`.
    pub fn create(
        dir: &Path,
        campaign: &str,
        designs: &[String],
        dispersions: &[(String, String)],
        metrics: &[String],
        requirements: &[String],
    ) -> Result<Self, CampaignError> {
        let csv_path = dir.join("runs.csv");
        let pq_path = dir.join("runs.parquet");
        let names: Vec<String> = dispersions.iter().map(|(n, _)| n.clone()).collect();
        let mut csv = csv::Writer::from_writer(
            AtomicFile::create(&csv_path).map_err(io(&csv_path, "creating the runs table"))?,
        );
        csv.write_record(run_columns(&names, metrics, requirements))
            .map_err(|e| table_error(&csv_path, e))?;
        let mut fields = vec![
            field("run", DataType::UInt64, false, None, None),
            field("design", DataType::Utf8, false, None, None),
        ];
        for (n, p) in dispersions {
            let unit = p.parse::<FieldPath>().ok().and_then(|p| p.unit());
            let f = field(&format!("d.{n}"), DataType::Float64, false, Some(p), unit);
            fields.push(f);
        }
        fields.push(field("completed", DataType::Boolean, false, None, None));
        fields.push(field("stop_kind", DataType::Utf8, true, None, None));
        fields.push(field(
            "stop_time_s",
            DataType::Float64,
            true,
            None,
            Some("s"),
        ));
        fields.push(field("stop_message", DataType::Utf8, true, None, None));
        for m in metrics {
            let unit = quantity_of(m).map(|(u, _)| u.text());
            fields.push(field(
                &format!("m.{m}"),
                DataType::Float64,
                true,
                Some(m),
                unit,
            ));
        }
        for r in requirements {
            fields.push(field(
                &format!("req.{r}"),
                DataType::Boolean,
                false,
                None,
                None,
            ));
        }
        fields.push(field("pass", DataType::Boolean, false, None, None));
        let schema = Arc::new(Schema::new(fields));
        let file = AtomicFile::create(&pq_path).map_err(io(&pq_path, "creating the runs table"))?;
        let props = properties(campaign, &schema, &["design", "stop_kind"]);
        let parquet = ArrowWriter::try_new(file, schema.clone(), Some(props))
            .map_err(|e| table_error(&pq_path, e))?;
        Ok(Self {
            csv,
            parquet,
            schema,
            designs: designs.to_vec(),
            paths: (csv_path, pq_path),
        })
    }

    /// Appends rows (in run, design order).
    pub fn write(&mut self, rows: &[RunRow]) -> Result<(), CampaignError> {
        if rows.is_empty() {
            return Ok(());
        }
        for r in rows {
            self.csv
                .write_record(csv_fields(r, &self.designs))
                .map_err(|e| table_error(&self.paths.0, e))?;
        }
        let mut cols: Vec<ArrayRef> = vec![
            Arc::new(UInt64Array::from_iter_values(rows.iter().map(|r| r.run))),
            Arc::new(StringArray::from_iter_values(
                rows.iter().map(|r| self.designs[r.design].as_str()),
            )),
        ];
        for k in 0..rows[0].values.len() {
            cols.push(Arc::new(Float64Array::from_iter_values(
                rows.iter().map(|r| r.values[k]),
            )));
        }
        cols.push(Arc::new(BooleanArray::from(
            rows.iter().map(|r| r.completed).collect::<Vec<_>>(),
        )));
        cols.push(Arc::new(StringArray::from(
            rows.iter().map(|r| r.stop_kind.clone()).collect::<Vec<_>>(),
        )));
        cols.push(Arc::new(Float64Array::from(
            rows.iter().map(|r| r.stop_time_s).collect::<Vec<_>>(),
        )));
        cols.push(Arc::new(StringArray::from(
            rows.iter()
                .map(|r| r.stop_message.clone())
                .collect::<Vec<_>>(),
        )));
        for k in 0..rows[0].metrics.len() {
            cols.push(Arc::new(Float64Array::from(
                rows.iter()
                    .map(|r| r.metrics[k].filter(|v| v.is_finite()))
                    .collect::<Vec<_>>(),
            )));
        }
        for k in 0..rows[0].requirements.len() {
            cols.push(Arc::new(BooleanArray::from(
                rows.iter().map(|r| r.requirements[k]).collect::<Vec<_>>(),
            )));
        }
        cols.push(Arc::new(BooleanArray::from(
            rows.iter().map(RunRow::pass).collect::<Vec<_>>(),
        )));
        let batch = RecordBatch::try_new(self.schema.clone(), cols)
            .map_err(|e| table_error(&self.paths.1, e))?;
        self.parquet
            .write(&batch)
            .map_err(|e| table_error(&self.paths.1, e))
    }

    /// Writes the footers and renames both files into place.
    pub fn finish(self) -> Result<(), CampaignError> {
        let (csv_path, pq_path) = self.paths;
        let csv = self
            .csv
            .into_inner()
            .map_err(|e| table_error(&csv_path, e.error()))?;
        csv.commit()
            .map_err(io(&csv_path, "renaming the runs table into place"))?;
        let mut pq = self
            .parquet
            .into_inner()
            .map_err(|e| table_error(&pq_path, e))?;
        pq.flush().map_err(io(&pq_path, "writing the runs table"))?;
        pq.commit()
            .map_err(io(&pq_path, "renaming the runs table into place"))?;
        Ok(())
    }
}

/// The columns of the coarse series, after `run`, `design` and `t_s`.
pub const SERIES_COLUMNS: [(&str, &str); 9] = [
    ("error_alpha_deg", "deg"),
    ("error_beta_deg", "deg"),
    ("error_mu_deg", "deg"),
    ("moment_roll_nm", "N m"),
    ("moment_pitch_nm", "N m"),
    ("moment_yaw_nm", "N m"),
    ("eta1", "1"),
    ("eta2", "1"),
    ("eta3", "1"),
];

/// One row of the coarse series: t and the [`SERIES_COLUMNS`].
///
/// The file stores the [`SERIES_COLUMNS`] as `Float32` (rounded to nearest, about seven
/// significant digits: what envelopes and histograms need, at half the size); the time axis
/// stays `Float64`. The run's own metrics are computed from the full-precision samples.
pub type SeriesRow = (f64, [f64; 9]);

/// Writes `series.parquet`: every run's coarse series.
pub struct SeriesWriter {
    writer: ArrowWriter<AtomicFile>,
    schema: SchemaRef,
    designs: Vec<String>,
    path: std::path::PathBuf,
}

impl SeriesWriter {
    /// Starts `dir/series.parquet`.
    pub fn create(dir: &Path, campaign: &str, designs: &[String]) -> Result<Self, CampaignError> {
        let path = dir.join("series.parquet");
        let mut fields = vec![
            Field::new("run", DataType::UInt64, false),
            Field::new("design", DataType::Utf8, false),
            field("t_s", DataType::Float64, false, None, Some("s")),
        ];
        for (n, u) in SERIES_COLUMNS {
            fields.push(Field::new(n, DataType::Float32, false).with_metadata(
                std::collections::HashMap::from([(rlv_output::UNIT_KEY.to_owned(), u.to_owned())]),
            ));
        }
        let schema = Arc::new(Schema::new(fields));
        let file = AtomicFile::create(&path).map_err(io(&path, "creating the series table"))?;
        let props = properties(campaign, &schema, &["run", "design", "t_s"]);
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(props))
            .map_err(|e| table_error(&path, e))?;
        Ok(Self {
            writer,
            schema,
            designs: designs.to_vec(),
            path,
        })
    }

    /// Appends the series of runs, each `(run, design, rows)`, in order.
    pub fn write(&mut self, series: &[(u64, usize, &[SeriesRow])]) -> Result<(), CampaignError> {
        let n: usize = series.iter().map(|(_, _, r)| r.len()).sum();
        if n == 0 {
            return Ok(());
        }
        let mut run = Vec::with_capacity(n);
        let mut design = Vec::with_capacity(n);
        let mut time = Vec::with_capacity(n);
        let mut cols: Vec<Vec<f32>> = (0..SERIES_COLUMNS.len())
            .map(|_| Vec::with_capacity(n))
            .collect();
        for (r, d, rows) in series {
            for (t, v) in rows.iter() {
                run.push(*r);
                design.push(self.designs[*d].as_str());
                time.push(*t);
                for (c, x) in cols.iter_mut().zip(v) {
                    c.push(*x as f32);
                }
            }
        }
        let mut arrays: Vec<ArrayRef> = vec![
            Arc::new(UInt64Array::from(run)),
            Arc::new(StringArray::from(design)),
            Arc::new(Float64Array::from(time)),
        ];
        arrays.extend(
            cols.into_iter()
                .map(|c| Arc::new(Float32Array::from(c)) as ArrayRef),
        );
        let batch = RecordBatch::try_new(self.schema.clone(), arrays)
            .map_err(|e| table_error(&self.path, e))?;
        self.writer
            .write(&batch)
            .map_err(|e| table_error(&self.path, e))
    }

    /// Writes the footer and renames the file into place.
    pub fn finish(self) -> Result<(), CampaignError> {
        let mut f = self
            .writer
            .into_inner()
            .map_err(|e| table_error(&self.path, e))?;
        f.flush()
            .map_err(io(&self.path, "writing the series table"))?;
        f.commit()
            .map_err(io(&self.path, "renaming the series table into place"))?;
        Ok(())
    }
}

/// Reads a `runs.parquet` written for the campaign `p` back into rows (in the file's order):
/// what a merge of shards reads. Refuses a table whose columns are not this campaign's.
pub fn read_runs(path: &Path, p: &crate::Prepared) -> Result<Vec<RunRow>, CampaignError> {
    use arrow_array::Array;
    let bad = |problem: String| CampaignError::Results {
        path: path.display().to_string(),
        problem,
    };
    let file = std::fs::File::open(path).map_err(io(path, "opening the runs table"))?;
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.build())
        .map_err(|e| bad(format!("cannot read the runs table: {e}")))?;
    let requirements: Vec<String> = p
        .campaign
        .requirements
        .iter()
        .map(|r| r.name().to_owned())
        .collect();
    let columns = run_columns(&p.campaign.dispersion_names(), &p.metrics, &requirements);
    let designs: Vec<&str> = p.designs.iter().map(|d| d.name.as_str()).collect();
    let (nv, nm, nr) = (
        p.campaign.dispersions.len(),
        p.metrics.len(),
        requirements.len(),
    );
    let not_this = || {
        bad("is not the runs table of this campaign (its columns differ): was it written by another campaign file or version?".into())
    };
    let mut rows = Vec::new();
    for batch in reader {
        let b = batch.map_err(|e| bad(format!("cannot read the runs table: {e}")))?;
        let names: Vec<&String> = b.schema_ref().fields().iter().map(|f| f.name()).collect();
        if names.len() != columns.len() || names.iter().zip(&columns).any(|(a, b)| *a != b) {
            return Err(not_this());
        }
        let c = |i: usize| b.column(i).as_any();
        let f64s = |i: usize| c(i).downcast_ref::<Float64Array>().ok_or_else(not_this);
        let bools = |i: usize| c(i).downcast_ref::<BooleanArray>().ok_or_else(not_this);
        let strs = |i: usize| c(i).downcast_ref::<StringArray>().ok_or_else(not_this);
        let run = c(0).downcast_ref::<UInt64Array>().ok_or_else(not_this)?;
        let design = strs(1)?;
        let values: Vec<&Float64Array> = (0..nv).map(|k| f64s(2 + k)).collect::<Result<_, _>>()?;
        let at = 2 + nv;
        let (completed, kind, time, message) =
            (bools(at)?, strs(at + 1)?, f64s(at + 2)?, strs(at + 3)?);
        let metrics: Vec<&Float64Array> = (0..nm)
            .map(|k| f64s(at + 4 + k))
            .collect::<Result<_, _>>()?;
        let reqs: Vec<&BooleanArray> = (0..nr)
            .map(|k| bools(at + 4 + nm + k))
            .collect::<Result<_, _>>()?;
        let opt_f = |a: &Float64Array, i: usize| (!a.is_null(i)).then(|| a.value(i));
        let opt_s = |a: &StringArray, i: usize| (!a.is_null(i)).then(|| a.value(i).to_owned());
        for i in 0..b.num_rows() {
            let name = design.value(i);
            let d = designs.iter().position(|n| *n == name).ok_or_else(|| {
                bad(format!(
                    "names the design `{name}`, which the campaign does not have"
                ))
            })?;
            rows.push(RunRow {
                run: run.value(i),
                design: d,
                values: values.iter().map(|a| a.value(i)).collect(),
                completed: completed.value(i),
                stop_kind: opt_s(kind, i),
                stop_time_s: opt_f(time, i),
                stop_message: opt_s(message, i),
                metrics: metrics.iter().map(|a| opt_f(a, i)).collect(),
                requirements: reqs.iter().map(|a| a.value(i)).collect(),
            });
        }
    }
    Ok(rows)
}
