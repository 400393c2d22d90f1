//! The one reader of the runs table: `runs.csv` or `runs.parquet`, its columns found by name,
//! its rows typed ([`RunRow`]) and checked to be where the campaign writes them.
//!
//! Merge reads the shards' `runs.parquet`, rerun and the report read `runs.csv`; all three
//! go through [`RunsTable::read`], so a table the campaign would not have written is refused
//! in the same words whoever reads it: a missing column, a field that does not hold its
//! column's type, a `pass` that disagrees with its requirements, a row out of run and design
//! order, a row count that is not the manifest's.

use std::fs::File;
use std::path::Path;

use arrow_array::{Array, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::{run_columns, write::io, RunRow};
use crate::error::{CampaignError, Location, RunsProblem, ValueKind};
use crate::run::Manifest;
use crate::spec::Prepared;

/// What a reader expects of a runs table: the names of its designs, dispersions and
/// requirements, the metric columns it needs, and how many runs it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunsLayout {
    /// The designs, in the order of each run's rows.
    pub designs: Vec<String>,
    /// The dispersions (columns `d.<name>`).
    pub dispersions: Vec<String>,
    /// The requirements (columns `req.<name>`).
    pub requirements: Vec<String>,
    /// The metrics (columns `m.<name>`) that must be present; the table's other metric
    /// columns are read too.
    pub metrics: Vec<String>,
    /// The runs the table holds (the manifest's `runs_done`); `None`: the rows are not
    /// counted (a rerun looks up one run, in a table that may hold only some of them).
    pub runs_done: Option<u64>,
    /// Whether the columns must be exactly [`run_columns`] of these names, in that order: a
    /// table the campaign itself wrote (merge, rerun). Otherwise columns are found by name and
    /// columns the reader does not know are left unread (the report).
    pub exact: bool,
}

impl RunsLayout {
    /// The table a results folder's manifest describes: its designs, dispersions,
    /// requirements and runs done; metric columns by name, none required.
    pub fn of_manifest(m: &Manifest) -> Self {
        Self {
            designs: m.designs.clone(),
            dispersions: m.dispersions.iter().map(|d| d.name.clone()).collect(),
            requirements: m.requirements.iter().map(|r| r.name.clone()).collect(),
            metrics: Vec::new(),
            runs_done: Some(m.runs_done),
            exact: false,
        }
    }

    /// The table the campaign `p` writes with `runs_done` runs (`None`: not counted): exactly
    /// its columns, so that the rows' metrics are in `p.metrics`' order.
    pub fn of_campaign(p: &Prepared, runs_done: Option<u64>) -> Self {
        Self {
            designs: p.designs.iter().map(|d| d.name.clone()).collect(),
            dispersions: p.campaign.dispersion_names(),
            requirements: p
                .campaign
                .requirements
                .iter()
                .map(|r| r.name().to_owned())
                .collect(),
            metrics: p.metrics.clone(),
            runs_done,
            exact: true,
        }
    }
}

/// A runs table, read.
#[derive(Debug, Clone, PartialEq)]
pub struct RunsTable {
    /// The file's columns, in its order.
    pub columns: Vec<String>,
    /// The metrics of its `m.<name>` columns, in the file's order: the order of each row's
    /// `metrics`.
    pub metrics: Vec<String>,
    /// The rows, in the file's order (run, then design).
    pub rows: Vec<RunRow>,
}

/// The column indices of the fields of a row.
struct Columns {
    run: usize,
    design: usize,
    dispersions: Vec<usize>,
    completed: usize,
    stop_kind: usize,
    stop_time_s: usize,
    stop_message: usize,
    metrics: Vec<usize>,
    requirements: Vec<usize>,
    pass: usize,
}

fn runs_error(path: &Path, at: Option<Location>, problem: RunsProblem) -> CampaignError {
    CampaignError::Runs {
        path: path.display().to_string(),
        at,
        problem,
    }
}

impl Columns {
    /// Finds the columns of `layout` among `names`; the metric names too.
    fn find(
        path: &Path,
        names: &[String],
        layout: &RunsLayout,
    ) -> Result<(Self, Vec<String>), CampaignError> {
        if layout.exact {
            let expected = run_columns(&layout.dispersions, &layout.metrics, &layout.requirements);
            if names != expected {
                let problem = RunsProblem::NotThisCampaign {
                    expected,
                    found: names.to_vec(),
                };
                return Err(runs_error(path, None, problem));
            }
        }
        let need = |name: String| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| runs_error(path, None, RunsProblem::MissingColumn { column: name }))
        };
        let many = |prefix: &str, of: &[String]| -> Result<Vec<usize>, CampaignError> {
            of.iter().map(|n| need(format!("{prefix}{n}"))).collect()
        };
        let (run, design) = (need("run".into())?, need("design".into())?);
        let dispersions = many("d.", &layout.dispersions)?;
        let completed = need("completed".into())?;
        let stop_kind = need("stop_kind".into())?;
        let stop_time_s = need("stop_time_s".into())?;
        let stop_message = need("stop_message".into())?;
        many("m.", &layout.metrics)?;
        let (metrics, metric_names): (Vec<usize>, Vec<String>) = names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| n.strip_prefix("m.").map(|m| (i, m.to_owned())))
            .unzip();
        let requirements = many("req.", &layout.requirements)?;
        let pass = need("pass".into())?;
        let columns = Self {
            run,
            design,
            dispersions,
            completed,
            stop_kind,
            stop_time_s,
            stop_message,
            metrics,
            requirements,
            pass,
        };
        Ok((columns, metric_names))
    }
}

impl RunsTable {
    /// Reads `runs.csv` or `runs.parquet` (by the file's extension) against `layout`.
    pub fn read(path: &Path, layout: &RunsLayout) -> Result<Self, CampaignError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("csv") => Self::read_csv(path, layout),
            Some("parquet") => Self::read_parquet(path, layout),
            _ => Err(runs_error(path, None, RunsProblem::Format)),
        }
    }

    /// Reads a `runs.csv` against `layout`.
    pub fn read_csv(path: &Path, layout: &RunsLayout) -> Result<Self, CampaignError> {
        let file = File::open(path).map_err(io(path, "opening the runs table"))?;
        let mut reader = csv::Reader::from_reader(file);
        let csv_error = |error: csv::Error| {
            let at = error.position().map(|p| Location::Line(p.line()));
            runs_error(path, at, RunsProblem::Csv { error })
        };
        let names: Vec<String> = reader
            .headers()
            .map_err(csv_error)?
            .iter()
            .map(str::to_owned)
            .collect();
        let (cols, metrics) = Columns::find(path, &names, layout)?;
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for record in reader.records() {
            let record = record.map_err(csv_error)?;
            let line = record.position().map_or(0, csv::Position::line);
            let fields = CsvFields {
                record: &record,
                names: &names,
                at: Location::Line(line),
                path,
            };
            rows.push(fields.row(&cols, layout)?);
            lines.push(line);
        }
        check_layout(path, &rows, |i| Location::Line(lines[i]), layout)?;
        Ok(Self {
            columns: names,
            metrics,
            rows,
        })
    }

    /// Reads a `runs.parquet` against `layout`.
    pub fn read_parquet(path: &Path, layout: &RunsLayout) -> Result<Self, CampaignError> {
        let file = File::open(path).map_err(io(path, "opening the runs table"))?;
        let parquet = |error| runs_error(path, None, RunsProblem::Parquet { error });
        let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(parquet)?;
        let schema = builder.schema().clone();
        let names: Vec<String> = schema.fields().iter().map(|f| f.name().clone()).collect();
        let (cols, metrics) = Columns::find(path, &names, layout)?;
        check_types(path, &schema, &cols)?;
        let reader = builder.build().map_err(parquet)?;
        let mut rows = Vec::new();
        for batch in reader {
            let batch =
                batch.map_err(|error| runs_error(path, None, RunsProblem::Batch { error }))?;
            let arrays = Arrays::of(path, &batch, &cols)?;
            for i in 0..batch.num_rows() {
                let at = Location::Row(rows.len() as u64 + 1);
                rows.push(arrays.row(path, i, at, layout)?);
            }
        }
        check_layout(path, &rows, |i| Location::Row(i as u64 + 1), layout)?;
        Ok(Self {
            columns: names,
            metrics,
            rows,
        })
    }

    /// The index of metric `name` in each row's `metrics`, if the table has its column.
    pub fn metric(&self, name: &str) -> Option<usize> {
        self.metrics.iter().position(|m| m == name)
    }
}

/// The fields of one CSV record.
struct CsvFields<'a> {
    record: &'a csv::StringRecord,
    names: &'a [String],
    at: Location,
    path: &'a Path,
}

impl CsvFields<'_> {
    fn text(&self, col: usize) -> &str {
        self.record.get(col).unwrap_or("").trim()
    }

    fn error(&self, col: usize, expected: ValueKind) -> CampaignError {
        let problem = RunsProblem::Value {
            column: self.names.get(col).cloned().unwrap_or_default(),
            text: self.text(col).to_owned(),
            expected,
        };
        runs_error(self.path, Some(self.at), problem)
    }

    fn bool(&self, col: usize) -> Result<bool, CampaignError> {
        match self.text(col) {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(self.error(col, ValueKind::Bool)),
        }
    }

    /// A number; `None` for an empty field.
    fn number(&self, col: usize) -> Result<Option<f64>, CampaignError> {
        match self.text(col) {
            "" => Ok(None),
            t => t
                .parse()
                .map(Some)
                .map_err(|_| self.error(col, ValueKind::Number)),
        }
    }

    /// A text; `None` for an empty field.
    fn string(&self, col: usize, trim: bool) -> Option<String> {
        let raw = self.record.get(col).unwrap_or("");
        let t = if trim { raw.trim() } else { raw };
        (!t.is_empty()).then(|| t.to_owned())
    }

    fn row(&self, c: &Columns, layout: &RunsLayout) -> Result<RunRow, CampaignError> {
        let run = self
            .text(c.run)
            .parse()
            .map_err(|_| self.error(c.run, ValueKind::Run))?;
        let name = self.text(c.design);
        let design = layout
            .designs
            .iter()
            .position(|d| d == name)
            .ok_or_else(|| self.error(c.design, ValueKind::Design(layout.designs.clone())))?;
        let numbers = |cols: &[usize]| -> Result<Vec<Option<f64>>, CampaignError> {
            cols.iter().map(|&k| self.number(k)).collect()
        };
        let row = RunRow {
            run,
            design,
            values: numbers(&c.dispersions)?
                .into_iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect(),
            completed: self.bool(c.completed)?,
            stop_kind: self.string(c.stop_kind, true),
            stop_time_s: self.number(c.stop_time_s)?,
            stop_message: self.string(c.stop_message, false),
            metrics: numbers(&c.metrics)?,
            requirements: c
                .requirements
                .iter()
                .map(|&k| self.bool(k))
                .collect::<Result<_, _>>()?,
        };
        check_pass(self.path, self.at, &row, self.bool(c.pass)?, layout)?;
        Ok(row)
    }
}

/// Refuses a row whose `pass` is not the conjunction of its requirements.
fn check_pass(
    path: &Path,
    at: Location,
    row: &RunRow,
    pass: bool,
    layout: &RunsLayout,
) -> Result<(), CampaignError> {
    if pass == row.pass() {
        return Ok(());
    }
    let problem = RunsProblem::PassDisagrees {
        run: row.run,
        design: layout.designs[row.design].clone(),
        pass,
    };
    Err(runs_error(path, Some(at), problem))
}

/// The Arrow type each column of a runs table has, as the campaign writes it.
fn expected_types(c: &Columns) -> Vec<(usize, DataType, &'static str)> {
    let mut t = vec![
        (c.run, DataType::UInt64, "UInt64"),
        (c.design, DataType::Utf8, "Utf8"),
        (c.completed, DataType::Boolean, "Boolean"),
        (c.stop_kind, DataType::Utf8, "Utf8"),
        (c.stop_time_s, DataType::Float64, "Float64"),
        (c.stop_message, DataType::Utf8, "Utf8"),
        (c.pass, DataType::Boolean, "Boolean"),
    ];
    for &k in c.dispersions.iter().chain(&c.metrics) {
        t.push((k, DataType::Float64, "Float64"));
    }
    for &k in &c.requirements {
        t.push((k, DataType::Boolean, "Boolean"));
    }
    t
}

/// Refuses a Parquet column of another type than the campaign writes.
fn check_types(path: &Path, schema: &Schema, c: &Columns) -> Result<(), CampaignError> {
    for (k, data, name) in expected_types(c) {
        let field = schema.field(k);
        if *field.data_type() != data {
            let problem = RunsProblem::ColumnType {
                column: field.name().clone(),
                found: field.data_type().to_string(),
                expected: name,
            };
            return Err(runs_error(path, None, problem));
        }
    }
    Ok(())
}

/// The columns of one record batch of `runs.parquet`.
struct Arrays<'a> {
    run: &'a UInt64Array,
    design: &'a StringArray,
    values: Vec<&'a Float64Array>,
    completed: &'a BooleanArray,
    stop_kind: &'a StringArray,
    stop_time_s: &'a Float64Array,
    stop_message: &'a StringArray,
    metrics: Vec<&'a Float64Array>,
    requirements: Vec<&'a BooleanArray>,
    pass: &'a BooleanArray,
}

impl<'a> Arrays<'a> {
    fn of(path: &Path, b: &'a RecordBatch, c: &Columns) -> Result<Self, CampaignError> {
        fn get<'b, T: 'static>(
            path: &Path,
            b: &'b RecordBatch,
            k: usize,
            expected: &'static str,
        ) -> Result<&'b T, CampaignError> {
            let col = b.column(k);
            col.as_any().downcast_ref::<T>().ok_or_else(|| {
                let problem = RunsProblem::ColumnType {
                    column: b.schema_ref().field(k).name().clone(),
                    found: col.data_type().to_string(),
                    expected,
                };
                runs_error(path, None, problem)
            })
        }
        let f64s = |k: &[usize]| -> Result<Vec<&'a Float64Array>, CampaignError> {
            k.iter().map(|&k| get(path, b, k, "Float64")).collect()
        };
        Ok(Self {
            run: get(path, b, c.run, "UInt64")?,
            design: get(path, b, c.design, "Utf8")?,
            values: f64s(&c.dispersions)?,
            completed: get(path, b, c.completed, "Boolean")?,
            stop_kind: get(path, b, c.stop_kind, "Utf8")?,
            stop_time_s: get(path, b, c.stop_time_s, "Float64")?,
            stop_message: get(path, b, c.stop_message, "Utf8")?,
            metrics: f64s(&c.metrics)?,
            requirements: c
                .requirements
                .iter()
                .map(|&k| get(path, b, k, "Boolean"))
                .collect::<Result<_, _>>()?,
            pass: get(path, b, c.pass, "Boolean")?,
        })
    }

    fn row(
        &self,
        path: &Path,
        i: usize,
        at: Location,
        layout: &RunsLayout,
    ) -> Result<RunRow, CampaignError> {
        let number = |a: &Float64Array| (!a.is_null(i)).then(|| a.value(i));
        let string = |a: &StringArray| (!a.is_null(i)).then(|| a.value(i).to_owned());
        let name = self.design.value(i);
        let design = layout
            .designs
            .iter()
            .position(|d| d == name)
            .ok_or_else(|| {
                let problem = RunsProblem::Value {
                    column: "design".into(),
                    text: name.to_owned(),
                    expected: ValueKind::Design(layout.designs.clone()),
                };
                runs_error(path, Some(at), problem)
            })?;
        let row = RunRow {
            run: self.run.value(i),
            design,
            values: self
                .values
                .iter()
                .map(|a| number(a).unwrap_or(f64::NAN))
                .collect(),
            completed: self.completed.value(i),
            stop_kind: string(self.stop_kind),
            stop_time_s: number(self.stop_time_s),
            stop_message: string(self.stop_message),
            metrics: self.metrics.iter().map(|a| number(a)).collect(),
            requirements: self.requirements.iter().map(|a| a.value(i)).collect(),
        };
        check_pass(path, at, &row, self.pass.value(i), layout)?;
        Ok(row)
    }
}

/// Refuses rows that are not where the campaign writes them: for each run in increasing
/// order, one row per design in the layout's order, and as many runs as the layout says were
/// done (where it says). A row repeated, dropped or moved by hand would otherwise be counted
/// as it stands.
fn check_layout(
    path: &Path,
    rows: &[RunRow],
    at: impl Fn(usize) -> Location,
    layout: &RunsLayout,
) -> Result<(), CampaignError> {
    let names = &layout.designs;
    let designs = names.len().max(1);
    let name = |d: usize| names.get(d).cloned().unwrap_or_else(|| "?".into());
    for (i, r) in rows.iter().enumerate() {
        let design = i % designs;
        let previous = (i >= designs).then(|| rows[i - designs].run);
        let in_order = if design == 0 {
            previous.is_none_or(|p| r.run > p)
        } else {
            r.run == rows[i - design].run
        };
        if r.design != design || !in_order {
            let problem = RunsProblem::OutOfPlace {
                run: r.run,
                design: name(r.design),
                designs: names.clone(),
            };
            return Err(runs_error(path, Some(at(i)), problem));
        }
    }
    let runs = (rows.len() / designs) as u64;
    let problem = if let Some(runs_done) = layout.runs_done.filter(|&done| done != runs) {
        RunsProblem::RunsDone {
            rows: rows.len(),
            designs,
            runs_done,
        }
    } else if !rows.len().is_multiple_of(designs) {
        RunsProblem::LastRunIncomplete {
            rows: rows.len(),
            designs,
            missing: name(rows.len() % designs),
        }
    } else {
        return Ok(());
    };
    Err(runs_error(path, rows.len().checked_sub(1).map(at), problem))
}
