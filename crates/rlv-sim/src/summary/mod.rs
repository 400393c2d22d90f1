//! What a run produced, as `summary.json` holds it: the [`Summary`] and its parts, the
//! [`Metric`] a value of it is (a number, or why there is none), and the summary's schema
//! ([`schema`]): every value's name, unit and behaviour, and the one flattening of a summary
//! into named values.
//!
//! A window with no sample (a run that stopped at its first sample, a run that ended before the
//! window opened) gives [`Metric::Unavailable`] with the reason, never 0; a value that overflowed
//! or became NaN gives [`Metric::NonFinite`], and [`Summary::non_finite`] lists where.

mod compare;
mod metric;
mod parts;
pub mod schema;

pub use compare::{quantity, results};
pub use metric::Metric;
pub use parts::{
    ChannelMetrics, ConvergenceMetrics, DeflectionMetrics, ElasticMetrics, EstimateMetrics,
    MomentMetrics, Performance, SaturationMetrics, StopKind, StopStage, StopSummary, Summary,
};
pub use schema::{quantity_of, Entry, EntryValue, Unit};
