//! What a scenario asks of the machine, decided before the run: samples, RK4 steps, filter
//! sub-steps, trajectory rows and bytes, memory; and the limits a run is held to.
//!
//! Two kinds of limit:
//!
//! - **Hard bounds**, checked by [`Scenario::build`](rlv_scenario::Scenario::build) ([`rlv_scenario::limits`]): every sub-step
//!   count is at most [`MAX_SUBSTEPS`](rlv_scenario::limits::MAX_SUBSTEPS) and the sample time
//!   at least [`MIN_SAMPLE_TIME_S`](rlv_scenario::limits::MIN_SAMPLE_TIME_S). No flag lifts
//!   them: a value beyond them is a typing slip, not a study.
//! - **Soft limits** ([`LIMITS`]), checked by [`Budget::check`]: a run larger than a few minutes
//!   of computing or a gigabyte of output is refused unless the caller allows large runs (the
//!   `rlv-sim` command's `--allow-large`). They are far above every shipped scenario (the 40 s
//!   paper runs need 40 000 samples and at most 40 MB of CSV).
//!
//! The estimate is an upper bound computed from the scenario alone, without running it. A run
//! above a soft limit is refused with a [`BudgetError`]: the limit, what the run needs, the
//! field to change and the caller's way to allow large runs.

use std::fmt;

use rlv_scenario::limits::{filter_substeps, filter_substeps_field};
use rlv_scenario::Built;

use crate::trajectory::COLUMNS;

/// The bytes of one CSV value, at most: the shortest form that reads back to the same bits
/// has at most 24 characters (`-2.2250738585072014e-308`), and a separator follows it.
pub const CSV_BYTES_PER_VALUE: u64 = 25;

/// The memory of a run, an upper bound, bytes: the plant's tables, the blocks, the buffers of
/// the writers. It does not grow with the run's length (the metrics are running sums, peaks and
/// counts; the trajectory is streamed to its file).
pub const MEMORY_BYTES_FIXED: u64 = 32 << 20;

/// The soft limits on a run's size (see [`LIMITS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Samples (of the observer, filter and controller).
    pub samples: u64,
    /// RK4 steps of the plant (samples × `plant_substeps`).
    pub rk4_steps: u64,
    /// Filter sub-steps over the run (samples × sub-steps per sample).
    pub filter_steps: u64,
    /// Bytes of trajectory written.
    pub output_bytes: u64,
}

/// The soft limits: 10⁷ samples (about 3 h simulated at 1 ms), 2·10⁷ RK4 steps, 10⁸ filter
/// sub-steps, 1 GiB of trajectory. Each is a few minutes of computing at most.
pub const LIMITS: Limits = Limits {
    samples: 10_000_000,
    rk4_steps: 20_000_000,
    filter_steps: 100_000_000,
    output_bytes: 1 << 30,
};

/// What a scenario asks for, estimated before the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct Budget {
    /// Samples.
    pub samples: u64,
    /// RK4 steps of the plant per sample (`plant_substeps`).
    pub plant_substeps: u32,
    /// RK4 steps over the run.
    pub rk4_steps: u64,
    /// Forward-Euler sub-steps of the command filter per sample (1 for a one-step scheme).
    pub filter_substeps: u32,
    /// Filter sub-steps over the run.
    pub filter_steps: u64,
    /// Trajectory rows (every `log_every`-th sample).
    pub output_rows: u64,
    /// Bytes of CSV trajectory, at most (header and rows).
    pub output_bytes: u64,
    /// Bytes of memory, at most.
    pub memory_bytes: u64,
    /// The scenario field that sets the filter's sub-steps, if it has them (the field a
    /// refusal names when the filter's sub-steps make the run large).
    filter_field: Option<&'static str>,
}

/// The cost of a built scenario.
pub fn estimate(built: &Built) -> Budget {
    let scenario = built.scenario();
    let samples = built.timing.samples();
    let plant_substeps = built.timing.substeps.max(1);
    let filter_substeps = filter_substeps(scenario);
    let log_every = u64::from(built.log_every.max(1));
    let output_rows = samples.div_ceil(log_every);
    let row_bytes = COLUMNS.len() as u64 * CSV_BYTES_PER_VALUE;
    let header_bytes: u64 = COLUMNS.iter().map(|c| c.len() as u64 + 1).sum();
    Budget {
        samples,
        plant_substeps,
        rk4_steps: samples.saturating_mul(plant_substeps.into()),
        filter_substeps,
        filter_steps: samples.saturating_mul(filter_substeps.into()),
        output_rows,
        output_bytes: output_rows
            .saturating_mul(row_bytes)
            .saturating_add(header_bytes),
        memory_bytes: MEMORY_BYTES_FIXED,
        filter_field: filter_substeps_field(scenario),
    }
}

/// One of the soft [`LIMITS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Limit {
    /// [`Limits::samples`].
    Samples,
    /// [`Limits::rk4_steps`].
    Rk4Steps,
    /// [`Limits::filter_steps`].
    FilterSteps,
    /// [`Limits::output_bytes`].
    OutputBytes,
}

impl Limit {
    /// The limit's value in [`LIMITS`].
    pub fn value(self) -> u64 {
        match self {
            Limit::Samples => LIMITS.samples,
            Limit::Rk4Steps => LIMITS.rk4_steps,
            Limit::FilterSteps => LIMITS.filter_steps,
            Limit::OutputBytes => LIMITS.output_bytes,
        }
    }
}

/// Why a run was refused before it started.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum BudgetError {
    /// The run is above a soft limit and the caller does not allow large runs.
    #[error("{file}: field `{field}`: {}, or allow large runs ({allow})", excess(*.limit, *.needed, *.rows))]
    TooLarge {
        /// The scenario file.
        file: String,
        /// The field to change (`duration_s`, `plant_substeps`, the filter's sub-steps,
        /// `log_every`).
        field: &'static str,
        /// The limit exceeded.
        limit: Limit,
        /// What the run needs, in the limit's unit (samples, steps, bytes).
        needed: u64,
        /// What the limit allows ([`Limit::value`]).
        allowed: u64,
        /// The trajectory rows of the run (which the output limit's message names).
        rows: u64,
        /// The caller's way to allow large runs (`` `--allow-large` ``, `allow_large=True`).
        allow: &'static str,
    },
}

impl BudgetError {
    /// The variant's stable name in snake case (`"too_large"`): what a caller that cannot
    /// match on the enum tells failures apart by (the Python package's exceptions carry it as
    /// `kind`, `"budget.too_large"`). A name keeps its meaning; a new variant gets a new one.
    pub fn kind(&self) -> &'static str {
        match self {
            BudgetError::TooLarge { .. } => "too_large",
        }
    }
}

/// What is over the limit and what to change, without the way to allow it.
fn excess(limit: Limit, needed: u64, rows: u64) -> String {
    let allowed = limit.value();
    let over = |what: &str, fix: &str| {
        format!("the run needs {needed} {what}, more than the limit of {allowed}; {fix}")
    };
    match limit {
        Limit::Samples => over("samples", "shorten duration_s or lengthen sample_time_s"),
        Limit::Rk4Steps => over(
            "RK4 steps",
            "lower plant_substeps, shorten duration_s or lengthen sample_time_s",
        ),
        Limit::FilterSteps => over(
            "filter sub-steps",
            "lower the filter's sub-steps or shorten duration_s",
        ),
        Limit::OutputBytes => format!(
            "the trajectory would take up to {} ({rows} rows), more than the limit of {}; \
             raise log_every or shorten duration_s",
            bytes(needed),
            bytes(allowed)
        ),
    }
}

impl Budget {
    /// Refuses a run above the soft [`LIMITS`] unless `allow_large`; the error names the field
    /// that makes the run large and what to change. `file` names the scenario.
    pub fn check(&self, file: &str, allow_large: bool) -> Result<(), BudgetError> {
        self.check_as(file, allow_large, "`--allow-large`")
    }

    /// [`Self::check`] for a caller whose way to allow large runs is `allow` (the Python
    /// package's `allow_large=True`), which the error names instead of the command's flag.
    pub fn check_as(
        &self,
        file: &str,
        allow_large: bool,
        allow: &'static str,
    ) -> Result<(), BudgetError> {
        if allow_large {
            return Ok(());
        }
        match self.excess() {
            None => Ok(()),
            Some((field, limit, needed)) => Err(BudgetError::TooLarge {
                file: file.to_owned(),
                field,
                limit,
                needed,
                allowed: limit.value(),
                rows: self.output_rows,
                allow,
            }),
        }
    }

    /// The budget of the same run that writes no trajectory (`rlv-sim run --format none`, the
    /// Python package's `trajectory=False`): no rows, no bytes of output, so the output limit
    /// does not refuse it.
    pub fn without_trajectory(self) -> Self {
        Self {
            output_rows: 0,
            output_bytes: 0,
            ..self
        }
    }

    /// The first soft limit exceeded: the field to change, the limit and what the run needs.
    fn excess(&self) -> Option<(&'static str, Limit, u64)> {
        if self.samples > LIMITS.samples {
            return Some(("duration_s", Limit::Samples, self.samples));
        }
        if self.rk4_steps > LIMITS.rk4_steps {
            let field = if self.plant_substeps > 1 {
                "plant_substeps"
            } else {
                "duration_s"
            };
            return Some((field, Limit::Rk4Steps, self.rk4_steps));
        }
        if self.filter_steps > LIMITS.filter_steps {
            let field = self.filter_field.unwrap_or("duration_s");
            return Some((field, Limit::FilterSteps, self.filter_steps));
        }
        if self.output_bytes > LIMITS.output_bytes {
            return Some(("log_every", Limit::OutputBytes, self.output_bytes));
        }
        None
    }
}

/// A byte count with a binary unit (`3.8 MiB`).
fn bytes(n: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if n < 1024 {
        return format!("{n} B");
    }
    let mut v = n as f64 / 1024.0;
    let mut unit = UNITS[0];
    for u in &UNITS[1..] {
        if v < 1024.0 {
            break;
        }
        v /= 1024.0;
        unit = u;
    }
    format!("{v:.1} {unit}")
}

impl fmt::Display for Budget {
    /// One line: `cost: 40000 samples, 40000 RK4 steps (1 per sample), …`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cost: {} samples, {} RK4 steps ({} per sample), {} filter sub-steps ({} per sample), \
             {} trajectory rows (at most {} of CSV), at most {} of memory",
            self.samples,
            self.rk4_steps,
            self.plant_substeps,
            self.filter_steps,
            self.filter_substeps,
            self.output_rows,
            bytes(self.output_bytes),
            bytes(self.memory_bytes)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variant has its own name, the documented one.
    #[test]
    fn every_variant_has_a_distinct_kind() {
        let all = [BudgetError::TooLarge {
            file: "s.ron".to_owned(),
            field: "duration_s",
            limit: Limit::Samples,
            needed: LIMITS.samples + 1,
            allowed: LIMITS.samples,
            rows: 0,
            allow: "`--allow-large`",
        }];
        let kinds: Vec<&str> = all.iter().map(BudgetError::kind).collect();
        let distinct: std::collections::BTreeSet<&str> = kinds.iter().copied().collect();
        assert_eq!(distinct.len(), kinds.len(), "{kinds:?}");
        assert_eq!(kinds, ["too_large"]);
    }
}
