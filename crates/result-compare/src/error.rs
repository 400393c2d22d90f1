//! The crate's one error: a snapshot text that does not read back.

use thiserror::Error;

/// A snapshot text that is not one [`Results::to_text`](crate::Results::to_text) writes, or
/// that names a quantity the caller's schema does not know.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum RegressionError {
    /// A line that is not `path = value`.
    #[error("line {line}: `{text}` is not `path = value`; regenerate the snapshot")]
    Line {
        /// Line (1-based).
        line: usize,
        /// The line.
        text: String,
    },
    /// The first line does not name the class.
    #[error("the first line must be `sensitivity = Smooth`, `Chaotic` or `Diverging`, not `{0}`; regenerate the snapshot")]
    Sensitivity(String),
    /// A number or series at a path whose quantity the caller's schema does not give.
    #[error("line {line}: `{path}` is no quantity of the results' schema; regenerate the snapshot, or add the quantity to the schema")]
    UnknownQuantity {
        /// Line (1-based).
        line: usize,
        /// The path the schema does not know.
        path: String,
    },
}
