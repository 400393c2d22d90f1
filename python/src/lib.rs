//! `rlvsim._native`: the extension module of the `rlvsim` Python package.
//!
//! One job: hand `rlv-sim`'s scenario check, run, lock-step simulation and campaign, and the
//! reproduction's check, to Python, with the checks and messages of the command-line tool. The
//! Python layer (`python/rlvsim/`) wraps these functions in documented classes and turns a
//! stopped run into its exception.
//!
//! - Bad input (a malformed file, an unknown override path, a value out of its range) raises
//!   `ValueError` with the CLI's message (`file:line:column: field …`); a missing file raises
//!   `FileNotFoundError`, another file error the `OSError` of its kind. A trajectory that does
//!   not fit in memory raises `MemoryError` before the run starts. Each of these carries what
//!   failed as attributes: `kind` (the error type and its variant, `"scenario.parse"`), and
//!   `file`, `field`, `line`, `column` where the error knows them (`errors`, `failure`).
//!   Nothing here panics on what a user passes.
//! - Long calls (a run, a number of steps, a campaign, the reproduction's check) release the
//!   GIL: simulations in several Python threads run in parallel. They stay interruptible:
//!   Python's signal handlers run every 50 ms (a run, a campaign, a check) or every 1,000
//!   samples (stepping), and a Ctrl-C stops the call at a whole sample, run or scenario,
//!   keeping what was computed (`signals`).
//! - Trajectories are handed over as one NumPy array per column, built from a Rust vector
//!   without a Python object per element (`trajectory`).
//! - A stop is not an error here: its description is returned (or read with `stop()`) and the
//!   Python layer raises it with what was computed up to it.
//!
//! The modules: `run` (load and run a scenario), `dict` (a scenario as a dict), `simulation` (the lock-step simulation),
//! `campaign`, `check`, `reproduction`.

use pyo3::prelude::*;
use rlv_output::{COLUMNS, UNITS};

mod campaign;
mod check;
mod controller;
mod dict;
mod errors;
mod failure;
mod reproduction;
mod run;
mod signals;
mod simulation;
mod trajectory;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COLUMNS", COLUMNS.to_vec())?;
    m.add("UNITS", UNITS.to_vec())?;
    m.add("STATE", rlv_sim::trajectory::STATE_COLUMNS.to_vec())?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(dict::scenario_json, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::run_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::start_simulation, m)?)?;
    m.add_function(wrap_pyfunction!(reproduction::reproduction_check, m)?)?;
    m.add_class::<simulation::NativeSimulation>()?;
    Ok(())
}
