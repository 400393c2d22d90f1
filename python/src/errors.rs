//! Errors as Python exceptions: the class of the failure, the message `rlv-sim` prints, and
//! what failed as attributes (`kind`, `file`, `field`, `line`, `column`: [`Failure`]).
//!
//! The classes: for a file that cannot be read or written, `FileNotFoundError`,
//! `PermissionError` or else `OSError` (the kind of the operating system's error in the chain);
//! `ValueError` for the rest of bad input; `MemoryError` for a trajectory that does not fit.

use std::error::Error;

use pyo3::exceptions::{
    PyFileNotFoundError, PyMemoryError, PyOSError, PyPermissionError, PyValueError,
};
use pyo3::prelude::*;
use rlv_campaign::chain;
use rlv_files::FileError;
use rlv_scenario::OverrideError;

use crate::failure::{failure, Failure};

/// The Python exception for an input error, with the whole message ([`chain`]) and the
/// attributes of what failed.
pub(crate) fn input_error(py: Python<'_>, e: &(dyn Error + 'static)) -> PyErr {
    input_error_saying(py, e, chain(e))
}

/// [`input_error`] with the message `message` (the error's own words in a sentence of the
/// caller's).
pub(crate) fn input_error_saying(
    py: Python<'_>,
    e: &(dyn Error + 'static),
    message: String,
) -> PyErr {
    described(py, error_of_kind(io_kind(e), message), &failure(e))
}

/// The `ValueError` of an override of `file` that cannot be read or applied:
/// `file: override: …`, its kind `override.…`, its file `file` and its field the override's.
pub(crate) fn override_error(py: Python<'_>, file: &str, e: &OverrideError) -> PyErr {
    let mut f = failure(e);
    f.file.get_or_insert_with(|| file.to_owned());
    let message = format!("{file}: override: {}", chain(e));
    described(py, PyValueError::new_err(message), &f)
}

/// A `ValueError` for an argument of a call (`kind` `argument.…`, its field the argument's
/// name) with `message`.
pub(crate) fn argument_error(py: Python<'_>, failure: Failure, message: String) -> PyErr {
    described(py, PyValueError::new_err(message), &failure)
}

/// The kind of the first operating-system error in `e`'s chain, if any (a [`FileError::Io`]
/// holds its own as a field, not as a source).
fn io_kind(e: &(dyn Error + 'static)) -> Option<std::io::ErrorKind> {
    let mut cause: Option<&(dyn Error + 'static)> = Some(e);
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            return Some(io.kind());
        }
        if let Some(FileError::Io { error, .. }) = c.downcast_ref::<FileError>() {
            return Some(error.kind());
        }
        cause = c.source();
    }
    None
}

/// `FileNotFoundError`, `PermissionError` or `OSError` for an operating-system error of
/// `kind`, `ValueError` for none.
fn error_of_kind(kind: Option<std::io::ErrorKind>, message: String) -> PyErr {
    match kind {
        Some(std::io::ErrorKind::NotFound) => PyFileNotFoundError::new_err(message),
        Some(std::io::ErrorKind::PermissionDenied) => PyPermissionError::new_err(message),
        Some(_) => PyOSError::new_err(message),
        None => PyValueError::new_err(message),
    }
}

/// `err` with the attributes of `f`: `kind`, `file`, `field`, `line`, `column` (`None` for
/// what `f` does not know).
pub(crate) fn described(py: Python<'_>, err: PyErr, f: &Failure) -> PyErr {
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("kind", &f.kind)?;
        value.setattr("file", f.file.as_deref())?;
        value.setattr("field", f.field.as_deref())?;
        value.setattr("line", f.line)?;
        value.setattr("column", f.column)
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The `MemoryError` for a trajectory of `rows` rows of `file` that does not fit in memory,
/// naming the fix (`what`: the call's own way out); its kind is `memory.trajectory`.
pub(crate) fn too_large(py: Python<'_>, file: &str, rows: u64, what: &str) -> PyErr {
    let row_bytes =
        std::mem::size_of::<rlv_output::TrajectoryRow>() + 8 * rlv_output::COLUMNS.len();
    let bytes = rows as f64 * row_bytes as f64;
    let message = format!(
        "{file}: the trajectory of {rows} rows ({:.1} GB with its copy as arrays) does not fit \
         in memory: raise log_every or shorten duration_s in the scenario, or {what}",
        bytes / 1e9
    );
    let f = Failure::new("memory.trajectory").in_file(file);
    described(py, PyMemoryError::new_err(message), &f)
}
