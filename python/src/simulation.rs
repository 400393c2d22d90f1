//! A scenario's closed loop stepped from Python (the engine's lock-step API), with the
//! built-in controller or the caller's moment command, measured, counted and recorded as a run
//! is: its summary and rows are those of `run` for the same samples.

use std::path::PathBuf;

use cascade_core::Vec3;
use cascade_sim::{Commands, Status};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rlv_output::TrajectoryRow;
use rlv_scenario::domain::{DomainPolicy, GridCount};
use rlv_sim::metrics::RlvMetrics;
use rlv_sim::summary::StopSummary;
use rlv_sim::{metrics_for, OwnedSimulation};

use crate::errors::{argument_error, too_large};
use crate::failure::Failure;
use crate::run::{json, load};
use crate::trajectory::{column_room, columns, logged_rows, room, row_dict};

/// The samples stepped between two looks for a Ctrl-C (a few milliseconds of computing).
const STEP_CHUNK: u64 = 1000;

/// The status's name.
fn status_name(s: Status) -> &'static str {
    match s {
        Status::Running => "running",
        Status::Finished => "finished",
        Status::Stopped => "stopped",
    }
}

/// A scenario's closed loop, advanced sample by sample from Python (the engine's lock-step
/// API): with the built-in controller or with the caller's input. Its summary and recorded
/// rows are those of `run` for the same samples.
#[pyclass(module = "rlvsim._native")]
pub(crate) struct NativeSimulation {
    sim: OwnedSimulation,
    metrics: RlvMetrics,
    grid: GridCount,
    name: String,
    domain: DomainPolicy,
    log_every: u64,
    record: bool,
    rows: Vec<TrajectoryRow>,
}

impl NativeSimulation {
    /// One sample, with the built-in controller or the input `u`; measured, counted and
    /// recorded as `run` does.
    fn advance(&mut self, u: Option<&Vec3>) -> Status {
        let before = self.sim.sample_index();
        let status = match u {
            None => self.sim.step_observed(&mut self.metrics),
            Some(u) => self.sim.step_with_input(u, &mut self.metrics),
        };
        // The probes saw the sample exactly when it completed (the sample index moved on).
        if self.sim.sample_index() > before {
            if let Some(r) = self.sim.last() {
                self.grid.count(self.sim.plant(), r);
                if self.record && r.k.is_multiple_of(self.log_every) {
                    self.rows.push(TrajectoryRow::of(self.sim.plant(), r));
                }
            }
        }
        status
    }

    /// Up to `n` samples, fewer at the run's end or a stop; the status after them.
    fn advance_n(&mut self, n: u64, u: Option<&Vec3>) -> Status {
        let mut status = self.sim.status();
        for _ in 0..n {
            if status != Status::Running {
                break;
            }
            status = self.advance(u);
        }
        status
    }

    /// [`Self::advance_n`] without the GIL, in chunks of [`STEP_CHUNK`] samples with Python's
    /// signal handlers run between them: a Ctrl-C raises `KeyboardInterrupt` with the
    /// simulation at the whole sample it reached, from which it can go on.
    fn advance_interruptible(
        &mut self,
        py: Python<'_>,
        n: u64,
        u: Option<&Vec3>,
    ) -> PyResult<Status> {
        let (mut left, mut status) = (n, self.sim.status());
        while left > 0 && status == Status::Running {
            let chunk = left.min(STEP_CHUNK);
            status = py.detach(|| self.advance_n(chunk, u));
            left -= chunk;
            if left > 0 && status == Status::Running {
                py.check_signals()?;
            }
        }
        Ok(status)
    }
}

#[pymethods]
impl NativeSimulation {
    /// Steps `n` samples with the built-in controller (fewer at the run's end or a stop);
    /// returns the status (`running`, `finished` or `stopped`). Releases the GIL.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<&'static str> {
        Ok(status_name(self.advance_interruptible(py, n, None)?))
    }

    /// Steps `n` samples with the moment command `u` = (L, M, N), N·m, held, instead of the
    /// controller's; returns the status. Releases the GIL.
    #[pyo3(signature = (u, n = 1))]
    fn step_with_input(&mut self, py: Python<'_>, u: [f64; 3], n: u64) -> PyResult<&'static str> {
        if let Some(bad) = u.iter().find(|v| !v.is_finite()) {
            return Err(argument_error(
                py,
                Failure::new("argument.value").at_field("u"),
                format!(
                    "u: the moment command must be three finite numbers (L, M, N in N·m); got {bad}"
                ),
            ));
        }
        let u = Vec3::from(u);
        Ok(status_name(self.advance_interruptible(py, n, Some(&u))?))
    }

    /// Steps with the built-in controller until the time reaches `t` (the first sample k with
    /// k h ≥ t, within half a sample), the run's end or a stop; returns the status.
    fn run_until(&mut self, py: Python<'_>, t: f64) -> PyResult<&'static str> {
        if !t.is_finite() {
            return Err(argument_error(
                py,
                Failure::new("argument.value").at_field("t"),
                format!("t: the time to run until must be a finite number of seconds; got {t}"),
            ));
        }
        let h = self.sim.timing().sample_time;
        let k = ((t / h).round().max(0.0) as u64).min(self.sim.timing().samples());
        let todo = k.saturating_sub(self.sim.sample_index());
        Ok(status_name(self.advance_interruptible(py, todo, None)?))
    }

    /// The status: `running`, `finished` or `stopped`.
    #[getter]
    fn status(&self) -> &'static str {
        status_name(self.sim.status())
    }

    /// The time of the current state, s (k h).
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The number of samples done.
    #[getter]
    fn sample_index(&self) -> u64 {
        self.sim.sample_index()
    }

    /// The sample time h, s.
    #[getter]
    fn sample_time(&self) -> f64 {
        self.sim.timing().sample_time
    }

    /// The number of samples of the whole run.
    #[getter]
    fn samples(&self) -> u64 {
        self.sim.timing().samples()
    }

    /// The plant state at the current time, by the trajectory's column names
    /// ([`rlv_sim::trajectory::STATE_COLUMNS`]).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (name, v) in rlv_sim::trajectory::STATE_COLUMNS
            .iter()
            .zip(self.sim.state().iter())
        {
            out.set_item(*name, *v)?;
        }
        Ok(out)
    }

    /// The last sample computed, as a trajectory row (state at the sample, commands, estimates,
    /// moment command, deflections, air data); `None` before the first step.
    fn last<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        match self.sim.last() {
            Some(r) => Ok(Some(row_dict(py, &TrajectoryRow::of(self.sim.plant(), r))?)),
            None => Ok(None),
        }
    }

    /// What the flight computer knew at the last sample (the measured state, through the
    /// scenario's sensors: Ω, w, h, v and γ), by name; `None` before the first step.
    fn measured<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        use rlv_dynamics::idx;
        let Some(r) = self.sim.last() else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        let fields = [
            ("alpha_rad", idx::ALPHA),
            ("beta_rad", idx::BETA),
            ("mu_rad", idx::MU),
            ("p_radps", idx::P),
            ("q_radps", idx::Q),
            ("r_radps", idx::R),
            ("h_m", idx::H),
            ("v_mps", idx::V),
            ("gamma_rad", idx::GAMMA),
        ];
        for (name, i) in fields {
            out.set_item(name, r.measured[i])?;
        }
        Ok(Some(out))
    }

    /// The command Ω_d and its derivative Ω̇_d at the current time (the sample the next step
    /// computes), by name.
    fn reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.sim.commands().reference(self.sim.time());
        let out = PyDict::new(py);
        for (i, x) in ["alpha", "beta", "mu"].iter().enumerate() {
            out.set_item(format!("{x}_cmd_rad"), r.omega_d[i])?;
            out.set_item(format!("{x}_cmd_dot_radps"), r.omega_d_dot[i])?;
        }
        Ok(out)
    }

    /// Why the simulation stopped, as the summary's `stop` (JSON text), or `None`.
    fn stop(&self) -> PyResult<Option<String>> {
        self.sim
            .stop()
            .map(|s| json(&StopSummary::of(s)))
            .transpose()
    }

    /// The summary of the samples done so far (JSON text): `completed` once the last sample is
    /// done, when it is the one `run` gives for the built-in controller.
    fn summary(&self) -> PyResult<String> {
        let mut summary = self.metrics.summary(&self.name);
        summary.domain = self.grid.report(self.domain);
        json(&summary)
    }

    /// The rows recorded so far (every `log_every`-th sample, when made with `record=True`),
    /// one array per column.
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = self.rows.len() as u64;
        let what = "read the rows with last() while stepping";
        let err = || too_large(py, &self.name, rows, what);
        columns(py, &self.rows, column_room(rows, &err)?)
    }
}

/// The simulation of a scenario file (with overrides) at t = 0: `(simulation, None)`, or
/// `(None, stop)` with the stop (JSON text, the summary's `stop`) when the closed loop cannot
/// start at its first sample (the Python layer raises it as the stopped-run exception).
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), record = false, allow_large = false, dict = None))]
pub(crate) fn start_simulation(
    py: Python<'_>,
    path: PathBuf,
    overrides: Vec<(String, crate::run::OverrideValue)>,
    record: bool,
    allow_large: bool,
    dict: Option<String>,
) -> PyResult<(Option<NativeSimulation>, Option<String>)> {
    let built = load(py, &path, dict.as_deref(), &overrides, allow_large, record)?;
    let metrics = metrics_for(&built);
    let grid = GridCount::new(&built.plant);
    let log_every = u64::from(built.log_every.max(1));
    // Read before the simulation takes the built scenario.
    let (name, domain) = (built.scenario().name.clone(), built.scenario().domain);
    // The whole run's rows, reserved now: recording then never grows the vector.
    let rows = match record {
        true => {
            let (file, n) = (path.display().to_string(), logged_rows(&built));
            let what = "make the simulation with record=False";
            room(n, &|| too_large(py, &file, n, what))?
        }
        false => Vec::new(),
    };
    match built.into_simulation() {
        Ok(sim) => Ok((
            Some(NativeSimulation {
                sim,
                metrics,
                grid,
                name,
                domain,
                log_every,
                record,
                rows,
            }),
            None,
        )),
        Err(stop) => Ok((None, Some(json(&StopSummary::of(&stop))?))),
    }
}
