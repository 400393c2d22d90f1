//! Why a table could not be built or queried.

use core::fmt;

use super::MAX_AXES;

/// A problem with a table or a query, naming the table and the axis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The table has no axis or more than [`MAX_AXES`].
    #[error("table `{table}` has {count} axes; a table needs 1 to {MAX_AXES}")]
    AxisCount {
        /// Table name.
        table: String,
        /// Number of axes given.
        count: usize,
    },
    /// An axis is shorter than two points, not finite, or not strictly increasing.
    #[error("table `{table}`, axis `{axis}`: {problem}; give at least two finite, strictly increasing breakpoints")]
    BadAxis {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
        /// What is wrong with the breakpoints.
        problem: AxisProblem,
    },
    /// The number of values does not match the product of the axis lengths.
    #[error("table `{table}` has {got} values but its axes need {expected} (row-major, last axis fastest)")]
    ValueCount {
        /// Table name.
        table: String,
        /// Product of the axis lengths.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// The axes' lengths multiply to more nodes than an index can count.
    #[error("table `{table}`'s axes have {lengths:?} breakpoints, more nodes than this machine can index; use fewer breakpoints")]
    TooLarge {
        /// Table name.
        table: String,
        /// Number of breakpoints of each axis.
        lengths: Vec<usize>,
    },
    /// A value is NaN or infinite.
    #[error("table `{table}` value #{index} is not finite")]
    NonFiniteValue {
        /// Table name.
        table: String,
        /// Index in the value list.
        index: usize,
    },
    /// A query was outside the grid of a table whose policy is `Error`.
    #[error(
        "table `{table}`: {axis} = {} is outside [{}, {}] and the table's policy is Error",
        cascade_core::fmt::Num(*.value),
        cascade_core::fmt::Num(*.lo),
        cascade_core::fmt::Num(*.hi)
    )]
    OutOfRange {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
        /// The query value (in the table's internal units).
        value: f64,
        /// Lowest breakpoint.
        lo: f64,
        /// Highest breakpoint.
        hi: f64,
    },
    /// A query was NaN or infinite.
    #[error("table `{table}`: the query for axis `{axis}` is not finite")]
    NonFiniteQuery {
        /// Table name.
        table: String,
        /// Axis name.
        axis: String,
    },
    /// The query has the wrong number of coordinates.
    #[error("table `{table}` has {expected} axes but was queried with {got} coordinates")]
    Arity {
        /// Table name.
        table: String,
        /// Number of axes.
        expected: usize,
        /// Number of coordinates.
        got: usize,
    },
}

/// What is wrong with the breakpoints of an axis (see [`TableError::BadAxis`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AxisProblem {
    /// The axis has fewer than two breakpoints.
    TooFewPoints {
        /// How many it has.
        count: usize,
    },
    /// A breakpoint is NaN or infinite.
    NonFinite {
        /// Its index (from 0).
        index: usize,
    },
    /// A breakpoint is not below the next one.
    NotIncreasing {
        /// Its index (from 0).
        index: usize,
        /// Its value.
        value: f64,
        /// The value of the next breakpoint (at `index + 1`).
        next: f64,
    },
}

impl fmt::Display for AxisProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            AxisProblem::TooFewPoints { count } => write!(f, "it has {count} point(s)"),
            AxisProblem::NonFinite { index } => write!(f, "breakpoint #{index} is not finite"),
            AxisProblem::NotIncreasing { index, value, next } => write!(
                f,
                "breakpoints #{index} and #{} ({value} and {next}) are not strictly increasing",
                index + 1
            ),
        }
    }
}
