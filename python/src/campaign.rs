//! A campaign file run as `rlv-sim campaign` runs it, telling a Python callback of its
//! progress and stopping between two chunks of runs on a Ctrl-C.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::prelude::*;
use rlv_campaign::{self as campaign, Prepared, Progress};

use crate::errors::input_error;
use crate::signals::{handler_error, interruptible_with};

/// Runs a campaign file (its first `runs` runs, or all) into `out` on `jobs` threads (0: one
/// per core; at most 1024), as `rlv-sim campaign` does; returns the results folder and whether
/// a Ctrl-C stopped it (the runs done are written, the manifest says `complete: false`; a
/// Ctrl-C after the last chunk began stops nothing).
///
/// `progress(done, total, failed)` is called on the caller's thread after each chunk of runs,
/// and the campaign waits for it to return before it begins the next: an exception it raises
/// (or a signal handler's) stops the campaign there, the runs done written, and is raised
/// (a `KeyboardInterrupt` as the interrupted result). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (path, out, jobs = 0, runs = None, progress = None))]
pub(crate) fn run_campaign(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    jobs: usize,
    runs: Option<u64>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, bool)> {
    let p = Prepared::load(&path).map_err(|e| input_error(py, &e))?;
    let file = path.display().to_string();
    let interrupt = AtomicBool::new(false);
    let told = progress.is_some();
    let mut deliver = |m: Progress| match &progress {
        Some(callback) => callback.call1((m.done, m.total, m.failed)).map(drop),
        None => Ok(()),
    };
    let (outcome, signal) = interruptible_with(py, &interrupt, &mut deliver, |mailbox| {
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
            &mut |m| {
                if told {
                    mailbox.post(m);
                }
            },
            &|| match interrupt.load(Ordering::Relaxed) {
                true => campaign::Halt::Soon,
                false => campaign::Halt::No,
            },
        )
    })?;
    let outcome = outcome.map_err(|e| input_error(py, &e))?;
    // A Ctrl-C that came after the last chunk began stopped nothing: the campaign is complete.
    let interrupted = handler_error(py, signal)? && !outcome.manifest.complete;
    Ok((outcome.dir.display().to_string(), interrupted))
}
