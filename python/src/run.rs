//! A scenario file read, overridden, checked and built as `rlv-sim run` does, and run to its
//! end (or a stop, or a Ctrl-C) with its summary and trajectory.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rlv_output::MemoryRecorder;
use rlv_scenario::{FieldPath, Setting};
use rlv_sim::{budget, run_scenario_watched, run_scenario_with, Built, Scenario};
use serde::Serialize;

use crate::controller::PyController;
use crate::errors::{input_error, override_error, too_large};
use crate::signals::{handler_error, interruptible, Watch};
use crate::trajectory::{column_room, columns, logged_rows, room};

/// How a call allows a run above the soft limits: the Python argument, named in the refusal.
const ALLOW: &str = "allow_large=True";

/// The value of one override: a number ([`Scenario::with_overrides`]), or the field's value
/// as RON text ([`Scenario::with_settings`], any field, as `rlv-sim run --set`).
#[derive(Debug, Clone, FromPyObject)]
pub(crate) enum OverrideValue {
    /// A number.
    Number(f64),
    /// A value written as in a scenario file.
    Text(String),
}

/// Reads, overrides, checks and builds a scenario file, as `rlv-sim run` and campaigns do;
/// the output limit counts the trajectory only when one is kept (`trajectory`). The numbers
/// are set first, then the values given as text, each group in order.
///
/// With `dict` (the JSON text of a scenario dict, [`crate::dict`]), the scenario is the dict's
/// and `path` names it: its folder is where its `base` and files are read from.
pub(crate) fn load(
    py: Python<'_>,
    path: &Path,
    dict: Option<&str>,
    overrides: &[(String, OverrideValue)],
    allow_large: bool,
    trajectory: bool,
) -> PyResult<Built> {
    let file = path.display().to_string();
    let mut scenario = match dict {
        None => Scenario::load(path).map_err(|e| input_error(py, &e))?,
        Some(json) => crate::dict::scenario_of_dict(py, path, json)?,
    };
    if !overrides.is_empty() {
        let (mut numbers, mut texts) = (Vec::new(), Vec::new());
        for (text, value) in overrides {
            let field: FieldPath = text.parse().map_err(|e| override_error(py, &file, &e))?;
            match value {
                OverrideValue::Number(x) => numbers.push((field, *x)),
                OverrideValue::Text(v) => texts.push(Setting {
                    path: field,
                    value: v.clone(),
                }),
            }
        }
        scenario = scenario
            .with_overrides(&numbers)
            .and_then(|s| s.with_settings(&texts))
            .map_err(|e| override_error(py, &file, &e))?;
    }
    let built = scenario
        .build(&file, path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| input_error(py, &e))?;
    let cost = budget::estimate(&built);
    let cost = match trajectory {
        true => cost,
        false => cost.without_trajectory(),
    };
    cost.check_as(&file, allow_large, ALLOW)
        .map_err(|e| input_error(py, &e))?;
    Ok(built)
}

/// JSON text of a serializable value (the summary, a check): the bytes `rlv-sim` writes.
pub(crate) fn json(value: &impl Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Runs a scenario file: `{"summary": JSON text, "trajectory": {column: array} or None}`.
///
/// The summary is the one `rlv-sim run` writes, the wall time of the run measured the same way;
/// the trajectory holds every `log_every`-th sample, as the CLI's trajectory file does. With
/// `controller`, a Python callable replaces the scenario's controller ([`PyController`]); the
/// first exception it raises stops the run and is raised here.
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), trajectory = true, allow_large = false, controller = None, dict = None))]
pub(crate) fn run<'py>(
    py: Python<'py>,
    path: PathBuf,
    overrides: Vec<(String, OverrideValue)>,
    trajectory: bool,
    allow_large: bool,
    controller: Option<Py<PyAny>>,
    dict: Option<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let built = load(
        py,
        &path,
        dict.as_deref(),
        &overrides,
        allow_large,
        trajectory,
    )?;
    let own = controller.map(|c| PyController::new(c, built.plant.vehicle().inertia));
    let (kept, cols) = match trajectory {
        true => {
            let rows = logged_rows(&built);
            let file = path.display().to_string();
            let err = || too_large(py, &file, rows, "run it with trajectory=False");
            (room(rows, &err)?, column_room(rows, &err)?)
        }
        false => (Vec::new(), Vec::new()),
    };
    let interrupt = AtomicBool::new(false);
    let ((mut report, rows, wall), signal) = interruptible(py, &interrupt, || {
        let t0 = Instant::now();
        let mut recorder = MemoryRecorder::new(&built.plant);
        recorder.rows = kept;
        let mut watch = Watch(&interrupt);
        let report = match (&own, trajectory) {
            (None, true) => run_scenario_watched(&built, &mut recorder, &mut watch),
            (None, false) => run_scenario_watched(&built, &mut (), &mut watch),
            (Some(c), true) => run_scenario_with(&built, c, &mut recorder, &mut watch),
            (Some(c), false) => run_scenario_with(&built, c, &mut (), &mut watch),
        };
        (report, recorder.rows, t0.elapsed().as_secs_f64())
    })?;
    handler_error(py, signal)?;
    if let Some(e) = own.as_ref().and_then(PyController::take_error) {
        return Err(e);
    }
    let performance = &mut report.summary.performance;
    performance.wall_time_s = wall;
    performance.real_time_factor = report.summary.simulated_time_s / wall.max(1e-9);
    let out = PyDict::new(py);
    out.set_item("summary", json(&report.summary)?)?;
    match trajectory {
        true => out.set_item("trajectory", columns(py, &rows, cols)?)?,
        false => out.set_item("trajectory", py.None())?,
    }
    Ok(out)
}
