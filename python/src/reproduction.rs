//! The reproduction's check from Python: the whole of it (`rlv_reproduce::check`: every
//! scenario run, the studies and the report, compared with `docs/data/` and
//! `docs/reproduction.md`), or the data of a few scenarios (`rlv_reproduce::data_differences`).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rlv_reproduce::{Finding, Options, Perturbation, ReproduceError};

use crate::errors::{described, input_error};
use crate::failure::Failure;
use crate::signals::{abandoned_on_signal, interruptible};

/// The file that marks a checkout of the reproduction, relative to its root.
const MARKER: &str = "scenarios/paper.ron";

/// The findings of the reproduction's check of the checkout at `root` (`None`: the nearest
/// folder from the current one up that holds `scenarios/paper.ron`), as dicts: `kind`
/// (`"data"`, `"stale_data"`, `"report"`, `"other"`), `text` (the line `cargo xtask reproduce
/// --check` prints), and `scenario`, `path`, `committed`, `now`, `rule` where the finding has
/// them. Empty: the reproduction matches what is committed.
///
/// `perturbation` scales the disturbance inputs of every scenario run. With `scenarios` (files
/// relative to `root`), only their data are compared with `docs/data/`; a Ctrl-C stops it
/// between two scenarios. Without, the whole check, which cannot stop between its steps: a Ctrl-C raises
/// at once, and the check (which writes nothing) finishes on a thread of its own.
#[pyfunction]
#[pyo3(signature = (root = None, scenarios = None, perturbation = None))]
pub(crate) fn reproduction_check<'py>(
    py: Python<'py>,
    root: Option<PathBuf>,
    scenarios: Option<Vec<PathBuf>>,
    perturbation: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let root = checkout(py, root)?;
    let perturbation = perturbation.map(Perturbation::disturbances);
    let found = match scenarios {
        Some(files) => data_differences(py, &root, &files, perturbation)?,
        None => abandoned_on_signal(py, move || whole_check(&root, perturbation))?
            .map_err(|e| input_error(py, &e))?,
    };
    found.iter().map(|f| finding(py, f)).collect()
}

/// The whole check of the checkout at `root` (`rlv_reproduce::check`), every scenario's
/// disturbance inputs scaled by `perturbation` when there is one.
fn whole_check(
    root: &Path,
    perturbation: Option<Perturbation>,
) -> Result<Vec<Finding>, ReproduceError> {
    match perturbation {
        None => rlv_reproduce::check(root, &mut |_| {}),
        Some(p) => {
            let options = Options {
                perturbation: Some(p),
                trajectories: None,
            };
            rlv_reproduce::run(root, &options, &mut |_| {})?.differences(root)
        }
    }
}

/// The data differences of each of `files` (relative to `root`) in turn, stopping between two
/// on a Ctrl-C or another exception of a signal handler, which is raised.
fn data_differences(
    py: Python<'_>,
    root: &Path,
    files: &[PathBuf],
    perturbation: Option<Perturbation>,
) -> PyResult<Vec<Finding>> {
    let interrupt = AtomicBool::new(false);
    let (found, signal) = interruptible(py, &interrupt, || {
        let mut found = Vec::new();
        for file in files {
            if interrupt.load(Ordering::Relaxed) {
                break;
            }
            let one = [root.join(file)];
            found.extend(rlv_reproduce::data_differences(root, &one, perturbation)?);
        }
        Ok::<_, ReproduceError>(found)
    })?;
    if let Some(e) = signal {
        return Err(e);
    }
    found.map_err(|e| input_error(py, &e))
}

/// `root`, or the nearest folder from the current one up that holds [`MARKER`]; an error that
/// names what it looked for when there is none, or `root` holds none.
fn checkout(py: Python<'_>, root: Option<PathBuf>) -> PyResult<PathBuf> {
    let not_a_checkout = |file: Option<&Path>, message: String| {
        let mut f = Failure::new("reproduce.not_a_checkout");
        f.file = file.map(|p| p.display().to_string());
        described(py, PyFileNotFoundError::new_err(message), &f)
    };
    match root {
        Some(root) => {
            let marker = root.join(MARKER);
            match marker.is_file() {
                true => Ok(root),
                false => Err(not_a_checkout(
                    Some(&marker),
                    format!(
                        "{}: not a checkout of the reproduction: it holds no {MARKER}; give \
                         root= the repository's root folder",
                        root.display()
                    ),
                )),
            }
        }
        None => {
            let here = std::env::current_dir().map_err(|e| input_error(py, &e))?;
            match here.ancestors().find(|d| d.join(MARKER).is_file()) {
                Some(root) => Ok(root.to_path_buf()),
                None => Err(not_a_checkout(
                    None,
                    format!(
                        "{}: no checkout of the reproduction here: neither this folder nor any \
                         above it holds {MARKER}; run from the repository, or give root=",
                        here.display()
                    ),
                )),
            }
        }
    }
}

/// A finding as a dict (see [`reproduction_check`]).
fn finding<'py>(py: Python<'py>, f: &Finding) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("text", f.to_string())?;
    let (kind, scenario, difference) = match f {
        Finding::Data {
            scenario,
            difference,
        } => ("data", Some(scenario.as_str()), Some(difference)),
        Finding::StaleData { name } => ("stale_data", Some(name.as_str()), None),
        Finding::Report(d) => ("report", None, Some(d)),
        _ => ("other", None, None),
    };
    out.set_item("kind", kind)?;
    out.set_item("scenario", scenario)?;
    out.set_item("path", difference.map(|d| d.path.as_str()))?;
    out.set_item("committed", difference.map(|d| d.committed.as_str()))?;
    out.set_item("now", difference.map(|d| d.now.as_str()))?;
    out.set_item("rule", difference.map(|d| d.rule.as_str()))?;
    Ok(out)
}
