//! The trajectory as Parquet: typed `Float64` columns, the unit of each in its field metadata,
//! written in row groups as the run goes.

use std::collections::HashMap;
use std::io::Write;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use cascade_sim::{Flow, Probe, ProbeError, Record};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;
use rlv_dynamics::{RlvInput, RlvPlant, State};

use rlv_sim::trajectory::{TrajectoryRow, COLUMNS, UNITS};

/// The most rows in one row group: the encoder holds one row group (about 26 MB of encoded
/// numbers at this size) before it writes it out.
pub const ROW_GROUP_ROWS: usize = 65_536;

/// Rows gathered before they are handed to the encoder.
const BATCH_ROWS: usize = 8_192;

/// The key of a field's unit in the schema's field metadata.
pub const UNIT_KEY: &str = "unit";

/// The key of the scenario name in the file's key-value metadata.
pub const SCENARIO_KEY: &str = "scenario";

/// The key of the version of `rlv-sim` that wrote the file, in its key-value metadata.
pub const VERSION_KEY: &str = "rlv_sim_version";

/// The Arrow schema of the trajectory: one non-nullable `Float64` field per [`COLUMNS`] entry,
/// with its unit from [`UNITS`] under [`UNIT_KEY`] in the field metadata.
pub fn trajectory_schema() -> Schema {
    let fields: Vec<Field> = COLUMNS
        .iter()
        .zip(UNITS)
        .map(|(name, unit)| {
            Field::new(*name, DataType::Float64, false)
                .with_metadata(HashMap::from([(UNIT_KEY.to_owned(), unit.to_owned())]))
        })
        .collect();
    Schema::new(fields)
}

/// The writer properties of every Parquet file the project writes (trajectories, campaign
/// tables and series): LZ4 (raw block) pages, floating-point columns byte-stream split (the
/// bytes of equal significance of consecutive values side by side, so that the slowly varying
/// sign and exponent bytes compress; about a quarter smaller than plain pages here), the
/// columns named in `dictionary` dictionary-encoded (run indices, design names, the time axis
/// of the coarse series: a few distinct values repeated), the others plain. Values are stored
/// as they are: the encodings are lossless. Row groups of at most [`ROW_GROUP_ROWS`] rows;
/// `metadata` is the file's key-value metadata.
pub fn writer_properties(
    schema: &Schema,
    dictionary: &[&str],
    metadata: Vec<KeyValue>,
) -> WriterProperties {
    let mut props = WriterProperties::builder()
        .set_compression(Compression::LZ4_RAW)
        .set_dictionary_enabled(false)
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_key_value_metadata(Some(metadata));
    for f in schema.fields() {
        let column = ColumnPath::from(f.name().as_str());
        if dictionary.contains(&f.name().as_str()) {
            props = props.set_column_dictionary_enabled(column, true);
        } else if matches!(f.data_type(), DataType::Float32 | DataType::Float64) {
            props = props.set_column_encoding(column, Encoding::BYTE_STREAM_SPLIT);
        }
    }
    props.build()
}

/// A Parquet error as a probe error: the writer's IO error where there is one.
fn parquet_error(e: ParquetError) -> ProbeError {
    match e {
        ParquetError::External(inner) => match inner.downcast::<std::io::Error>() {
            Ok(error) => ProbeError::Io {
                what: "the Parquet trajectory",
                error: *error,
            },
            Err(other) => ProbeError::Other {
                what: "writing the Parquet trajectory",
                error: other,
            },
        },
        other => ProbeError::Other {
            what: "writing the Parquet trajectory",
            error: Box::new(other),
        },
    }
}

/// Writes the trajectory as a Parquet file with the columns of the CSV: one row per sample it
/// is shown (decimate it with [`cascade_sim::Every`]).
///
/// Memory is bounded whatever the length of the run: rows are gathered in batches of 8192 and
/// encoded into row groups of at most [`ROW_GROUP_ROWS`] rows, each written out when full.
/// Columns are byte-stream split and LZ4 compressed ([`writer_properties`]), which pandas,
/// polars and pyarrow all read. The file's key-value metadata names the scenario
/// ([`SCENARIO_KEY`]) and the writer's version ([`VERSION_KEY`]).
pub struct ParquetRecorder<'a, W: Write + Send> {
    plant: &'a RlvPlant,
    writer: ArrowWriter<W>,
    schema: SchemaRef,
    columns: Vec<Vec<f64>>,
}

impl<'a, W: Write + Send> ParquetRecorder<'a, W> {
    /// A recorder writing to `out` the trajectory of the scenario named `scenario`.
    pub fn new(plant: &'a RlvPlant, out: W, scenario: &str) -> Result<Self, ProbeError> {
        let schema = Arc::new(trajectory_schema());
        let metadata = vec![
            KeyValue::new(SCENARIO_KEY.to_owned(), scenario.to_owned()),
            KeyValue::new(VERSION_KEY.to_owned(), env!("CARGO_PKG_VERSION").to_owned()),
        ];
        let props = writer_properties(&schema, &[], metadata);
        let writer =
            ArrowWriter::try_new(out, schema.clone(), Some(props)).map_err(parquet_error)?;
        Ok(Self {
            plant,
            writer,
            schema,
            columns: fresh_columns(),
        })
    }

    /// Hands the gathered rows to the encoder.
    fn write_batch(&mut self) -> Result<(), ProbeError> {
        let arrays: Vec<ArrayRef> = self
            .columns
            .iter_mut()
            .map(|c| {
                let full = std::mem::replace(c, Vec::with_capacity(BATCH_ROWS));
                Arc::new(Float64Array::from(full)) as ArrayRef
            })
            .collect();
        let batch =
            RecordBatch::try_new(self.schema.clone(), arrays).map_err(|e| ProbeError::Other {
                what: "writing the Parquet trajectory",
                error: Box::new(e),
            })?;
        self.writer.write(&batch).map_err(parquet_error)
    }

    /// How many full row groups have been written out so far.
    pub fn row_groups_written(&self) -> usize {
        self.writer.flushed_row_groups().len()
    }

    /// Writes the rows still gathered and the file's footer, flushes, and returns the writer.
    /// Until this returns `Ok`, the file is not a valid Parquet file.
    pub fn finish(mut self) -> Result<W, ProbeError> {
        if !self.columns[0].is_empty() {
            self.write_batch()?;
        }
        let mut out = self.writer.into_inner().map_err(parquet_error)?;
        out.flush().map_err(|error| ProbeError::Io {
            what: "the Parquet trajectory",
            error,
        })?;
        Ok(out)
    }
}

/// One empty column buffer per column.
fn fresh_columns() -> Vec<Vec<f64>> {
    COLUMNS
        .iter()
        .map(|_| Vec::with_capacity(BATCH_ROWS))
        .collect()
}

impl<W: Write + Send> ParquetRecorder<'_, W> {
    /// Gathers one row (what [`Probe::observe`] does with the row of a sample), encoding the
    /// batch when it is full.
    pub fn write_row(&mut self, row: &TrajectoryRow) -> Result<(), ProbeError> {
        for (column, value) in self.columns.iter_mut().zip(row.values()) {
            column.push(value);
        }
        if self.columns[0].len() == BATCH_ROWS {
            self.write_batch()?;
        }
        Ok(())
    }
}

impl<W: Write + Send> Probe<State, RlvInput> for ParquetRecorder<'_, W> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.write_row(&TrajectoryRow::of(self.plant, r))?;
        Ok(Flow::Continue)
    }
}
