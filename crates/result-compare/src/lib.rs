//! A run's results compared with a reference, with a tolerance that fits each quantity.
//!
//! A bitwise comparison (or one at a tolerance far below what the run can hold) fails on
//! another compiler, CPU or libm, and on a change of the last bit of any input, wherever the
//! run chatters or diverges: a discrete sliding-mode loop amplifies a 1e-12 change of the
//! disturbance amplitude into a different limit cycle, and a run that leaves the model's domain
//! does so a few samples earlier or later. A comparison that accepts everything misses a real
//! regression. So each scenario states its [`Sensitivity`], and each quantity gets a [`Rule`]
//! from that class and what the quantity is ([`rule`]):
//!
//! | class | what is compared |
//! |---|---|
//! | [`Sensitivity::Smooth`] | every number within a relative tolerance of [`SMOOTH_RTOL`] (with absolute floors near zero, and slack of a few samples for quantities counted in samples: the time of a crossing such as a settle time, a time accumulated while saturated, a frequency counted from crossings, a fraction of the samples); each logged signal value by value, within [`SMOOTH_RTOL`] of its largest magnitude |
//! | [`Sensitivity::Chaotic`] | the run's extent number by number (the run completes with the same number of samples); every other number, and each logged signal's RMS and peak, within a factor of [`ORDER_FACTOR`] (the order of magnitude) |
//! | [`Sensitivity::Diverging`] | the run stops the same way (its stop's kind and stage, as text); the run's extent (the stop time, the sample count, the logged rows) and accumulated times within a factor of [`STOP_FACTOR`]; everything else within a factor of [`ORDER_FACTOR`] |
//!
//! Text (a stop message, the reason a metric is unavailable) must read the same once every
//! number in it is set aside; the numbers are compared by the class's rule. Flags and
//! `null` are compared exactly.
//!
//! The comparator knows no paths and no vehicle: the caller, which has a typed schema of its
//! summary, states what each number is when it adds it to the [`Results`] — a [`Quantity`],
//! its [`Behaviour`] (the run's extent, an accumulated time, a crossing, a frequency, a
//! fraction, or a plain number) and the floor below which it counts as 0 (from its unit) —
//! and says it again, by path, when it reads a snapshot text back ([`Results::parse`]). It
//! does not flatten a summary, and does not choose what to leave out (a wall time, which
//! tables a diverging run crossed): that is the caller's schema too.
//!
//! The same comparison serves a committed data file (full precision) and a snapshot text
//! ([`Results::to_text`], which never prints more digits than the quantity's tolerance, and
//! prints a value below its absolute floor as `0`): a value read back from text is known to
//! half a unit of its last printed digit, and that is added to the tolerance. Generated
//! documents (a report) are compared line by line ([`compare_document`]).
//!
//! ```rust
//! use result_compare::{compare, Behaviour, Item, Quantity, Results, Sensitivity};
//!
//! let samples = Quantity::new(Behaviour::Extent, 1.0);
//! let degrees = Quantity::new(Behaviour::Plain, 1e-9);
//! let run = |rms_error_deg: f64| {
//!     let mut r = Results::new(Sensitivity::Smooth);
//!     r.insert("summary.samples", Item::Number(40000.0, samples));
//!     r.insert("summary.rms_error_deg", Item::Number(rms_error_deg, degrees));
//!     r
//! };
//! let committed = run(0.0038186768);
//! assert!(compare(&committed, &run(0.0038186769)).is_empty());
//! assert_eq!(compare(&committed, &run(0.0038570)).len(), 1);
//! // A snapshot text reads back to the same results, the caller's schema naming each quantity.
//! let schema = |path: &str| match path {
//!     "summary.samples" => Some(samples),
//!     p if p.ends_with("_deg") => Some(degrees),
//!     _ => None,
//! };
//! let back = Results::parse(&committed.to_text(), schema)?;
//! assert!(compare(&back, &run(0.0038186769)).is_empty());
//! # Ok::<(), result_compare::RegressionError>(())
//! ```

mod compare;
mod document;
mod error;
mod results;
mod rules;
mod text;

pub use compare::{compare, Difference};
pub use document::compare_document;
pub use error::RegressionError;
pub use results::{Item, Results};
pub use rules::{
    rule, Behaviour, Quantity, Rule, Sensitivity, FRACTION_SLACK, FREQUENCY_SLACK_HZ, ORDER_FACTOR,
    SAMPLE_SLACK_S, SMOOTH_ATOL, SMOOTH_RTOL, STOP_FACTOR,
};
