//! A campaign file run as `rlv-sim campaign` runs it, telling a Python callback of each run as
//! it is done, stopping on a Ctrl-C, and flying some designs with Python controllers.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use pyo3::prelude::*;
use rlv_campaign::{self as campaign, Controllers, Prepared, Progress, Watch};

use crate::controller::{raised, take, Errors, PySupply};
use crate::errors::input_error;
use crate::signals::{handler_error, interruptible_with, Mailbox};

/// Posts each run done to the caller's thread (nothing when no callback was given).
struct Post<'a> {
    mailbox: &'a Mailbox<Progress>,
    told: bool,
}

impl Watch for Post<'_> {
    // Every run is told as it is done; the chunk written after its last run adds nothing.
    fn written(&mut self, _progress: &Progress) {}

    fn ran(&mut self, progress: &Progress) {
        if self.told {
            self.mailbox.post(progress.clone());
        }
    }
}

/// Runs a campaign file (its first `runs` runs, or all) into `out` on `jobs` threads (0: one
/// per core; at most 1024), as `rlv-sim campaign` does; returns the results folder and whether
/// a Ctrl-C stopped it (the runs done are written, the manifest says `complete: false`; a
/// Ctrl-C after the last chunk began stops nothing).
///
/// `progress(done, total, failed_runs, failed_by_design)` is called on the caller's thread after
/// each run (the runs in which a design failed a requirement, and per design the runs it
/// failed, a dict), and the campaign's runner waits for it to return: an exception it raises (or a signal handler's)
/// stops the campaign there, the chunks done written, and is raised (a `KeyboardInterrupt` as
/// the interrupted result). The GIL is released while it runs.
///
/// `controllers` lists (design, description, factory): the design named is flown by the
/// controller `factory()` returns at the start of each of its runs ([`PySupply`]), recorded in
/// the manifest with `description`. The first exception a controller or factory raises stops
/// the campaign at once (the chunks done are written) and is raised.
#[pyfunction]
#[pyo3(signature = (path, out, jobs = 0, runs = None, progress = None, controllers = Vec::new()))]
pub(crate) fn run_campaign(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    jobs: usize,
    runs: Option<u64>,
    progress: Option<Bound<'_, PyAny>>,
    controllers: Vec<(String, String, Py<PyAny>)>,
) -> PyResult<(String, bool)> {
    let errors = Errors::default();
    let mut supplied = Controllers::new();
    for (design, description, factory) in controllers {
        let supply = PySupply {
            factory: Arc::new(factory),
            errors: Arc::clone(&errors),
        };
        supplied = supplied.with(&design, &description, supply);
    }
    let file = path.display().to_string();
    let interrupt = AtomicBool::new(false);
    let told = progress.is_some();
    let mut deliver = |m: Progress| match &progress {
        Some(callback) => {
            let by_design = pyo3::types::PyDict::new(py);
            for (design, n) in &m.failed_by_design {
                by_design.set_item(design, n)?;
            }
            callback
                .call1((m.done, m.total, m.failed_runs, by_design))
                .map(drop)
        }
        None => Ok(()),
    };
    let (outcome, signal) = interruptible_with(py, &interrupt, &mut deliver, |mailbox| {
        // Loaded here, off the caller's thread: the dispersions' effects on a Python-flown
        // design are judged on runs of its controller.
        let p = Prepared::load_with(&path, supplied)?;
        if raised(&errors) {
            return Ok(None);
        }
        campaign::run_campaign(
            &p,
            &file,
            &out,
            campaign::Options {
                runs,
                jobs,
                shard: None,
                started: Some(std::time::Instant::now()),
            },
            &mut Post { mailbox, told },
            // A controller's exception stops at once; a Ctrl-C keeps the trajectories.
            &|| match (raised(&errors), interrupt.load(Ordering::Relaxed)) {
                (true, _) => campaign::Halt::Now,
                (false, true) => campaign::Halt::Soon,
                (false, false) => campaign::Halt::No,
            },
        )
        .map(Some)
    })?;
    // What a controller raised comes first: it is the reason for whatever else went wrong.
    if let Some(e) = take(&errors) {
        return Err(e);
    }
    let outcome = outcome.map_err(|e| input_error(py, &e))?;
    let Some(outcome) = outcome else {
        return Err(pyo3::exceptions::PyRuntimeError::new_err(
            "a controller stopped the campaign without an exception",
        ));
    };
    // A Ctrl-C that came after the last chunk began stopped nothing: the campaign is complete.
    let interrupted = handler_error(py, signal)? && !outcome.manifest.complete;
    Ok((outcome.dir.display().to_string(), interrupted))
}
