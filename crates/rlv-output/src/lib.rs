//! Writers of a run's results: the trajectory as CSV, as Parquet (the default feature
//! `parquet`) or in memory, and `summary.json`.
//!
//! One job: turn the rows of [`rlv_sim::trajectory`] and the run's [`rlv_sim::Summary`] into
//! files. Every recorder is a [`cascade_sim::Probe`], shown every sample (or every n-th, through
//! [`cascade_sim::Every`]); it computes nothing a summary depends on.
//!
//! What it does not do: no run, no metrics, no file naming (the caller chooses the paths and,
//! with `rlv-files`, how a file appears under its final name).
//!
//! Key design decision: Parquet, its Arrow arrays and its codec are a feature, on by default,
//! so that a user who writes CSV or keeps the rows in memory does not compile them.

use std::io::Write;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, RlvPlant, State};
pub use rlv_sim::trajectory::{TrajectoryRow, COLUMNS, UNITS};

#[cfg(feature = "parquet")]
mod parquet;

#[cfg(feature = "parquet")]
pub use parquet::{
    trajectory_schema, writer_properties, ParquetRecorder, ROW_GROUP_ROWS, SCENARIO_KEY, UNIT_KEY,
    VERSION_KEY,
};

/// Bytes the CSV recorder gathers before it hands them to its writer.
const CSV_BUFFER: usize = 1 << 16;

/// Writes the trajectory as CSV: the header, then one row per sample it is shown (decimate it
/// with [`cascade_sim::Every`]). Numbers are written in the shortest form that reads back to
/// the same bits (`ryu`; `NaN`, `inf` and `-inf` as such), separated by commas, each row ended by
/// a line feed: the bytes the `csv` crate writes for these rows, without its per-field quoting
/// checks (no number needs quotes).
pub struct CsvRecorder<'a, W: Write> {
    plant: &'a RlvPlant,
    out: W,
    buf: Vec<u8>,
    rows: u64,
}

fn csv_io(error: std::io::Error) -> ProbeError {
    ProbeError::Io {
        what: "the trajectory",
        error,
    }
}

impl<'a, W: Write> CsvRecorder<'a, W> {
    /// A recorder writing to `out`.
    pub fn new(plant: &'a RlvPlant, out: W) -> Self {
        Self {
            plant,
            out,
            buf: Vec::with_capacity(CSV_BUFFER + 4096),
            rows: 0,
        }
    }

    /// Writes the header if no row was written, flushes, and returns the writer.
    pub fn finish(mut self) -> Result<W, ProbeError> {
        if self.rows == 0 {
            self.header();
        }
        self.out.write_all(&self.buf).map_err(csv_io)?;
        self.buf.clear();
        self.out.flush().map_err(csv_io)?;
        Ok(self.out)
    }

    fn header(&mut self) {
        for (i, c) in COLUMNS.iter().enumerate() {
            if i > 0 {
                self.buf.push(b',');
            }
            self.buf.extend_from_slice(c.as_bytes());
        }
        self.buf.push(b'\n');
    }
}

impl<W: Write> CsvRecorder<'_, W> {
    /// Writes one row (what [`Probe::observe`] does with the row of a sample).
    pub fn write_row(&mut self, row: &TrajectoryRow) -> Result<(), ProbeError> {
        if self.rows == 0 {
            self.header();
        }
        let mut number = ryu::Buffer::new();
        for (i, v) in row.values().iter().enumerate() {
            if i > 0 {
                self.buf.push(b',');
            }
            self.buf.extend_from_slice(number.format(*v).as_bytes());
        }
        self.buf.push(b'\n');
        self.rows += 1;
        if self.buf.len() >= CSV_BUFFER {
            self.out.write_all(&self.buf).map_err(csv_io)?;
            self.buf.clear();
        }
        Ok(())
    }
}

impl<W: Write> Probe<State, RlvInput> for CsvRecorder<'_, W> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.write_row(&TrajectoryRow::of(self.plant, r))?;
        Ok(Flow::Continue)
    }
}

/// Which trajectory files a run writes (`rlv-sim run --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// `trajectory.csv` only.
    #[default]
    Csv,
    /// `trajectory.parquet` only.
    Parquet,
    /// Both files, with the same rows.
    Both,
    /// No trajectory file: `summary.json` only (the summary is measured at the full rate
    /// whatever the format).
    None,
}

impl Format {
    /// Whether the CSV file is written.
    pub fn csv(self) -> bool {
        matches!(self, Format::Csv | Format::Both)
    }

    /// Whether the Parquet file is written.
    pub fn parquet(self) -> bool {
        matches!(self, Format::Parquet | Format::Both)
    }
}

/// The trajectory recorders of one run, fed the same rows (each computed once per sample shown):
/// CSV, Parquet, both or neither.
#[cfg(feature = "parquet")]
pub struct TrajectoryRecorders<'a, C: Write, P: Write + Send> {
    plant: &'a RlvPlant,
    /// The CSV recorder, if the CSV is written.
    pub csv: Option<CsvRecorder<'a, C>>,
    /// The Parquet recorder, if the Parquet file is written.
    pub parquet: Option<ParquetRecorder<'a, P>>,
}

#[cfg(feature = "parquet")]
impl<'a, C: Write, P: Write + Send> TrajectoryRecorders<'a, C, P> {
    /// Recorders for the rows of `plant`'s samples.
    pub fn new(
        plant: &'a RlvPlant,
        csv: Option<CsvRecorder<'a, C>>,
        parquet: Option<ParquetRecorder<'a, P>>,
    ) -> Self {
        Self {
            plant,
            csv,
            parquet,
        }
    }

    /// Finishes every recorder (CSV first) and returns their writers; the first error stops.
    pub fn finish(self) -> Result<(Option<C>, Option<P>), ProbeError> {
        let csv = self.csv.map(CsvRecorder::finish).transpose()?;
        let parquet = self.parquet.map(ParquetRecorder::finish).transpose()?;
        Ok((csv, parquet))
    }
}

#[cfg(feature = "parquet")]
impl<C: Write, P: Write + Send> Probe<State, RlvInput> for TrajectoryRecorders<'_, C, P> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if self.csv.is_none() && self.parquet.is_none() {
            return Ok(Flow::Continue);
        }
        let row = TrajectoryRow::of(self.plant, r);
        if let Some(csv) = &mut self.csv {
            csv.write_row(&row)?;
        }
        if let Some(parquet) = &mut self.parquet {
            parquet.write_row(&row)?;
        }
        Ok(Flow::Continue)
    }
}

/// Keeps the rows in memory (for figures and tests).
pub struct MemoryRecorder<'a> {
    plant: &'a RlvPlant,
    /// The rows recorded.
    pub rows: Vec<TrajectoryRow>,
}

impl<'a> MemoryRecorder<'a> {
    /// An empty recorder.
    pub fn new(plant: &'a RlvPlant) -> Self {
        Self {
            plant,
            rows: Vec::new(),
        }
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = COLUMNS.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|r| r.values()[j]).collect())
    }
}

impl Probe<State, RlvInput> for MemoryRecorder<'_> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.rows.push(TrajectoryRow::of(self.plant, r));
        Ok(Flow::Continue)
    }
}
