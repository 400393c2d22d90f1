//! A shard's `series.parquet`, read forward one (run, design) group at a time.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::{Array, Float32Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};

use super::io;
use crate::error::{CampaignError, ResultsProblem};
use crate::spec::Prepared;
use crate::table::SeriesRow;

/// Reads a shard's `series.parquet` forward, one (run, design) group at a time.
pub(crate) struct SeriesReader {
    path: PathBuf,
    batches: ParquetRecordBatchReader,
    batch: Option<RecordBatch>,
    at: usize,
    designs: Vec<String>,
}

impl SeriesReader {
    /// Opens a shard's `series.parquet` of the campaign `p`.
    pub(crate) fn open(path: &Path, p: &Prepared) -> Result<Self, CampaignError> {
        let file = File::open(path).map_err(io(path, "opening the series table"))?;
        let batches = ParquetRecordBatchReaderBuilder::try_new(file)
            .and_then(|b| b.build())
            .map_err(|error| CampaignError::Results {
                path: path.display().to_string(),
                problem: ResultsProblem::SeriesParquet { error },
            })?;
        Ok(Self {
            path: path.to_path_buf(),
            batches,
            batch: None,
            at: 0,
            designs: p.designs.iter().map(|d| d.name.clone()).collect(),
        })
    }

    fn bad(&self, problem: ResultsProblem) -> CampaignError {
        CampaignError::Results {
            path: self.path.display().to_string(),
            problem,
        }
    }

    /// The rows of (run, design): those at the reader's position that carry that key (none for
    /// a run without a series, e.g. an invalid one).
    pub(crate) fn take(
        &mut self,
        run: u64,
        design: usize,
    ) -> Result<Vec<SeriesRow>, CampaignError> {
        let mut out = Vec::new();
        loop {
            let exhausted = self.batch.as_ref().is_none_or(|b| self.at >= b.num_rows());
            if exhausted {
                match self.batches.next() {
                    None => return Ok(out),
                    Some(b) => {
                        self.batch =
                            Some(b.map_err(|error| {
                                self.bad(ResultsProblem::SeriesBatch { error })
                            })?);
                        self.at = 0;
                        continue;
                    }
                }
            }
            let Some(b) = self.batch.as_ref() else {
                return Ok(out);
            };
            let col = |i: usize| b.columns().get(i).map(|c| c.as_any());
            let (Some(runs), Some(names), Some(times)) = (
                col(0).and_then(|c| c.downcast_ref::<UInt64Array>()),
                col(1).and_then(|c| c.downcast_ref::<StringArray>()),
                col(2).and_then(|c| c.downcast_ref::<Float64Array>()),
            ) else {
                return Err(self.bad(ResultsProblem::NotASeriesTable));
            };
            // The stored Float32 values come back as f64 exactly, and are rounded to the same
            // Float32 when the merge writes them again.
            let mut values = Vec::with_capacity(9);
            for i in 3..12 {
                match col(i).and_then(|c| c.downcast_ref::<Float32Array>()) {
                    Some(c) => values.push(c),
                    None => return Err(self.bad(ResultsProblem::NotASeriesTable)),
                }
            }
            while self.at < b.num_rows()
                && runs.value(self.at) == run
                && names.value(self.at) == self.designs[design]
            {
                let mut v = [0.0; 9];
                for (x, c) in v.iter_mut().zip(&values) {
                    *x = f64::from(c.value(self.at));
                }
                out.push((times.value(self.at), v));
                self.at += 1;
            }
            if self.at < b.num_rows() {
                return Ok(out);
            }
        }
    }
}
