//! The writers of the results tables: `runs.csv`, `runs.parquet` and `series.parquet`, each
//! renamed into place when complete.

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

use super::{csv_fields, run_columns, RunRow};
use crate::error::{CampaignError, TableError};
use rlv_files::AtomicFile;
use rlv_scenario::FieldPath;
use rlv_sim::summary::quantity_of;

/// An IO error on `path` while doing `what`.
pub(crate) fn io<'a>(
    path: &'a Path,
    what: &'static str,
) -> impl FnOnce(std::io::Error) -> CampaignError + 'a {
    move |source| CampaignError::Io {
        path: path.display().to_string(),
        what,
        source,
    }
}

/// An encoder's error writing the table at `path`.
pub(crate) fn table_error(path: &Path, e: impl Into<TableError>) -> CampaignError {
    CampaignError::Table {
        path: path.display().to_string(),
        source: e.into(),
    }
}

impl From<csv::Error> for TableError {
    fn from(e: csv::Error) -> Self {
        TableError::Csv(e)
    }
}

impl From<parquet::errors::ParquetError> for TableError {
    fn from(e: parquet::errors::ParquetError) -> Self {
        TableError::Parquet(e)
    }
}

impl From<arrow_schema::ArrowError> for TableError {
    fn from(e: arrow_schema::ArrowError) -> Self {
        TableError::Arrow(e)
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
            .map_err(|e| io(&csv_path, "writing the table")(e.into_error()))?;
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
