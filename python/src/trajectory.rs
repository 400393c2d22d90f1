//! Trajectories handed to Python: one NumPy array per column, built from a Rust vector without
//! a Python object per element, and the room for them taken before the run, so that a
//! trajectory too large for memory raises `MemoryError` instead of aborting the interpreter.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rlv_output::{TrajectoryRow, COLUMNS};
use rlv_sim::Built;

/// An empty vector with room for `n` values, or `err()`: taken before the values are computed,
/// so that nothing computed is lost to a trajectory too large for memory.
pub(crate) fn room<T>(n: u64, err: &dyn Fn() -> PyErr) -> PyResult<Vec<T>> {
    let n = usize::try_from(n).map_err(|_| err())?;
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| err())?;
    Ok(v)
}

/// One vector per column with room for `rows` values each ([`room`]), for [`columns`].
pub(crate) fn column_room(rows: u64, err: &dyn Fn() -> PyErr) -> PyResult<Vec<Vec<f64>>> {
    COLUMNS.iter().map(|_| room(rows, err)).collect()
}

/// The rows a run of `built` keeps: every `log_every`-th of its samples.
pub(crate) fn logged_rows(built: &Built) -> u64 {
    built
        .timing
        .samples()
        .div_ceil(u64::from(built.log_every.max(1)))
}

/// The rows as one NumPy array per column, by name, written into `cols` (one vector per
/// column, with room for the rows: [`column_room`]).
pub(crate) fn columns<'py>(
    py: Python<'py>,
    rows: &[TrajectoryRow],
    mut cols: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    for row in rows {
        for (col, v) in cols.iter_mut().zip(row.values()) {
            col.push(v);
        }
    }
    let out = PyDict::new(py);
    for (name, col) in COLUMNS.iter().zip(cols) {
        out.set_item(*name, PyArray1::from_vec(py, col))?;
    }
    Ok(out)
}

/// One row as a dict of floats, by column name.
pub(crate) fn row_dict<'py>(py: Python<'py>, row: &TrajectoryRow) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, v) in COLUMNS.iter().zip(row.values()) {
        out.set_item(*name, v)?;
    }
    Ok(out)
}
