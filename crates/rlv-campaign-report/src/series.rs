//! `series.parquet` as the report reads it: per design, the |error| of every run at each
//! sample time.

use std::path::Path;

use arrow_array::{Array, Float32Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use crate::{ReportError, SeriesProblem, ERRORS};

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
    kind: &'static str,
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
            problem: SeriesProblem::ColumnType {
                column: name.to_owned(),
                found: col.data_type().to_string(),
                expected: kind,
            },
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
pub(crate) type DesignSeries = (Vec<f64>, Vec<Vec<[f64; 3]>>);

/// Reads `series.parquet`: rows ordered by run, design and time, so the k-th row of a
/// (run, design) is its k-th sample.
pub(crate) fn read_series(
    path: &Path,
    designs: &[String],
) -> Result<Vec<DesignSeries>, ReportError> {
    let series_error = |problem| ReportError::Series {
        path: path.to_owned(),
        problem,
    };
    let file = std::fs::File::open(path).map_err(|source| ReportError::Read {
        path: path.to_owned(),
        source,
    })?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .and_then(|b| b.build())
        .map_err(|error| series_error(SeriesProblem::Parquet { error }))?;
    let mut out: Vec<DesignSeries> = vec![(Vec::new(), Vec::new()); designs.len()];
    let mut current: Option<(u64, usize)> = None;
    let mut k = 0usize;
    for batch in reader {
        let batch = batch.map_err(|error| series_error(SeriesProblem::Batch { error }))?;
        let cols = SeriesBatch::of(path, &batch)?;
        for i in 0..batch.num_rows() {
            let name = cols.design.value(i);
            let Some(d) = designs.iter().position(|n| n == name) else {
                return Err(series_error(SeriesProblem::UnknownDesign {
                    name: name.to_owned(),
                    designs: designs.to_vec(),
                }));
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
