//! `rlvsim._native`: the extension module of the `rlvsim` Python package.
//!
//! One job: hand `rlv-sim`'s scenario check, run, lock-step simulation and campaign to Python,
//! with the checks and messages of the command-line tool. The Python layer (`python/rlvsim/`)
//! wraps these functions in documented classes and turns a stopped run into its exception.
//!
//! - Bad input (a malformed file, an unknown override path, a value out of its range) raises
//!   `ValueError` with the CLI's message (`file:line:column: field …`); a missing file raises
//!   `FileNotFoundError`, another file error the `OSError` of its kind. A trajectory that does
//!   not fit in memory raises `MemoryError` before the run starts. Nothing here panics on what
//!   a user passes.
//! - Long calls (a run, a number of steps, a campaign) release the GIL: simulations in several
//!   Python threads run in parallel. They stay interruptible: Python's signal handlers run
//!   every 50 ms (a run or a campaign) or every 1,000 samples (stepping), and a Ctrl-C stops
//!   the call at a whole sample (or run), keeping what was computed.
//! - Trajectories are handed over as one NumPy array per column, built from a Rust vector
//!   without a Python object per element.
//! - A stop is not an error here: its description is returned (or read with `stop()`) and the
//!   Python layer raises it with what was computed up to it.

use std::error::Error;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use cascade_core::Vec3;
use cascade_sim::{Commands, Flow, Probe, ProbeError, Record, Status};
use numpy::PyArray1;
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyMemoryError, PyOSError, PyPermissionError,
    PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rlv_campaign::{self as campaign, chain, Prepared};
use rlv_dynamics::state::NAMES;
use rlv_dynamics::{RlvInput, State};
use rlv_files::FileError;
use rlv_output::{MemoryRecorder, TrajectoryRow, COLUMNS, UNITS};
use rlv_scenario::audit;
use rlv_scenario::domain::{DomainPolicy, GridCount};
use rlv_scenario::FieldPath;
use rlv_sim::metrics::RlvMetrics;
use rlv_sim::summary::StopSummary;
use rlv_sim::{budget, metrics_for, run_scenario_watched, Built, OwnedSimulation, Scenario};
use serde::Serialize;

/// The Python exception for an input error, with the whole message: for a file that cannot be
/// read or written, `FileNotFoundError`, `PermissionError` or else `OSError`; `ValueError` for
/// the rest.
fn input_error(e: &(dyn Error + 'static)) -> PyErr {
    error_of_kind(io_kind(e), chain(e))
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

/// The `MemoryError` for a trajectory of `rows` rows that does not fit in memory, naming the
/// fix (`what`: the call's own way out).
fn too_large(file: &str, rows: u64, what: &str) -> PyErr {
    let bytes = rows as f64 * (std::mem::size_of::<TrajectoryRow>() + 8 * COLUMNS.len()) as f64;
    PyMemoryError::new_err(format!(
        "{file}: the trajectory of {rows} rows ({:.1} GB with its copy as arrays) does not fit \
         in memory: raise log_every or shorten duration_s in the scenario, or {what}",
        bytes / 1e9
    ))
}

/// An empty vector with room for `n` values, or `err()`: taken before the values are computed,
/// so that a trajectory too large for memory raises `MemoryError` instead of aborting the
/// interpreter, and nothing computed is lost to it.
fn room<T>(n: u64, err: &dyn Fn() -> PyErr) -> PyResult<Vec<T>> {
    let n = usize::try_from(n).map_err(|_| err())?;
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| err())?;
    Ok(v)
}

/// One vector per column with room for `rows` values each ([`room`]), for [`columns`].
fn column_room(rows: u64, err: &dyn Fn() -> PyErr) -> PyResult<Vec<Vec<f64>>> {
    COLUMNS.iter().map(|_| room(rows, err)).collect()
}

/// The rows a run of `built` keeps: every `log_every`-th of its samples.
fn logged_rows(built: &Built) -> u64 {
    built
        .timing
        .samples()
        .div_ceil(u64::from(built.log_every.max(1)))
}

/// How often a run or a campaign lets Python's signal handlers run (a Ctrl-C is seen within it).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The samples stepped between two looks for a Ctrl-C (a few milliseconds of computing).
const STEP_CHUNK: u64 = 1000;

/// Runs `work` on a thread of its own while the calling thread waits for it without the GIL
/// and, every [`SIGNAL_POLL`], lets Python's signal handlers run: a Ctrl-C (or another handler
/// that raises) sets `interrupt`, which `work` watches to stop at its next whole sample or run.
/// Returns what `work` returned and the exception a signal handler raised, if one did.
fn interruptible<T: Send>(
    py: Python<'_>,
    interrupt: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    let waiting = std::thread::current();
    std::thread::scope(|s| {
        let worker = s.spawn(move || {
            let out = work();
            waiting.unpark();
            out
        });
        let mut signal = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(SIGNAL_POLL));
            if signal.is_none() && !worker.is_finished() {
                if let Err(e) = py.check_signals() {
                    interrupt.store(true, Ordering::Relaxed);
                    signal = Some(e);
                }
            }
        }
        let out = worker.join().map_err(|_| {
            PyRuntimeError::new_err(
                "rlvsim: internal error: the run's thread panicked; please report it with the \
                 scenario file",
            )
        })?;
        Ok((out, signal))
    })
}

/// The exception a signal handler raised while the work ran, if it is not the
/// `KeyboardInterrupt` of Ctrl-C (which the callers turn into their own interrupted result):
/// a handler's `SystemExit` or `TimeoutError` goes to the caller as the handler meant it.
fn handler_error(py: Python<'_>, signal: Option<PyErr>) -> PyResult<bool> {
    match signal {
        Some(e) if !e.is_instance_of::<PyKeyboardInterrupt>(py) => Err(e),
        Some(_) => Ok(true),
        None => Ok(false),
    }
}

/// Ends a run at the sample where `interrupt` is first seen set ([`Flow::Interrupt`]), after
/// the sample is measured and recorded.
struct Watch<'a>(&'a AtomicBool);

impl Probe<State, RlvInput> for Watch<'_> {
    #[inline]
    fn observe(&mut self, _: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        Ok(match self.0.load(Ordering::Relaxed) {
            true => Flow::Interrupt,
            false => Flow::Continue,
        })
    }
}

/// Reads, overrides, checks and builds a scenario file, as `rlv-sim run` and campaigns do;
/// the output limit counts the trajectory only when one is kept (`trajectory`).
fn load(
    path: &Path,
    overrides: &[(String, f64)],
    allow_large: bool,
    trajectory: bool,
) -> PyResult<(Scenario, Built)> {
    let file = path.display().to_string();
    let mut scenario = Scenario::load(path).map_err(|e| input_error(&e))?;
    if !overrides.is_empty() {
        let mut parsed = Vec::with_capacity(overrides.len());
        for (text, value) in overrides {
            let field: FieldPath = text
                .parse()
                .map_err(|e| PyValueError::new_err(format!("{file}: override: {e}")))?;
            parsed.push((field, *value));
        }
        scenario = scenario
            .with_overrides(&parsed)
            .map_err(|e| PyValueError::new_err(format!("{file}: override: {}", chain(&e))))?;
    }
    let built = scenario
        .build(&file, path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| input_error(&e))?;
    let cost = budget::estimate(&scenario, &built);
    let cost = match trajectory {
        true => cost,
        false => cost.without_trajectory(),
    };
    cost.check_as(&scenario, &file, allow_large, "allow_large=True")
        .map_err(|e| input_error(&e))?;
    Ok((scenario, built))
}

/// The rows as one NumPy array per column, by name, written into `cols` (one vector per
/// column, with room for the rows: [`column_room`]).
fn columns<'py>(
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
fn row_dict<'py>(py: Python<'py>, row: &TrajectoryRow) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, v) in COLUMNS.iter().zip(row.values()) {
        out.set_item(*name, v)?;
    }
    Ok(out)
}

/// JSON text of a serializable value (the summary, a manifest): the bytes `rlv-sim` writes.
fn json(value: &impl Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Runs a scenario file: `{"summary": JSON text, "trajectory": {column: array} or None}`.
///
/// The summary is the one `rlv-sim run` writes, the wall time of the run measured the same way;
/// the trajectory holds every `log_every`-th sample, as the CLI's trajectory file does.
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), trajectory = true, allow_large = false))]
fn run<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    overrides: Vec<(String, f64)>,
    trajectory: bool,
    allow_large: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (scenario, built) = load(&path, &overrides, allow_large, trajectory)?;
    let (kept, cols) = match trajectory {
        true => {
            let rows = logged_rows(&built);
            let file = path.display().to_string();
            let err = || too_large(&file, rows, "run it with trajectory=False");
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
        let report = if trajectory {
            run_scenario_watched(&scenario, &built, &mut recorder, &mut watch)
        } else {
            run_scenario_watched(&scenario, &built, &mut (), &mut watch)
        };
        (report, recorder.rows, t0.elapsed().as_secs_f64())
    })?;
    handler_error(py, signal)?;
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

/// Validates a scenario (with overrides) or a campaign file, as `rlv-sim check` does: a dict
/// with `kind` (`"scenario"` or `"campaign"`) and what the check found (for a scenario, the
/// gain audit of Theorems 1–4: every condition with both sides and its verdict).
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), allow_large = false))]
fn check<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    overrides: Vec<(String, f64)>,
    allow_large: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let text = rlv_files::read_text(&path)
        .map_err(|e| error_of_kind(io_kind(&e), format!("{}: {}", path.display(), chain(&e))))?;
    if campaign::is_campaign_text(&text) {
        if !overrides.is_empty() {
            return Err(PyValueError::new_err(format!(
                "{}: overrides apply to a scenario; a campaign's values are its dispersions",
                path.display()
            )));
        }
        return check_campaign(py, &path);
    }
    let (s, b) = load(&path, &overrides, allow_large, true)?;
    let out = PyDict::new(py);
    out.set_item("kind", "scenario")?;
    out.set_item("file", path.display().to_string())?;
    out.set_item("name", &s.name)?;
    out.set_item("duration_s", s.duration_s.get())?;
    out.set_item("sample_time_s", s.sample_time_s.get())?;
    out.set_item("samples", b.timing.samples())?;
    out.set_item("cost", budget::estimate(&s, &b).to_string())?;
    out.set_item("notes", PyList::new(py, &b.notes)?)?;
    out.set_item("audits", audits(py, &s)?)?;
    Ok(out)
}

/// The gain audit of a scenario (Theorems 1–4): every condition with both sides and its verdict.
fn audits<'py>(py: Python<'py>, s: &Scenario) -> PyResult<Bound<'py, PyList>> {
    let audits = PyList::empty(py);
    for a in audit::audit(s) {
        let d = PyDict::new(py);
        d.set_item("theorem", &a.theorem)?;
        let bounds = PyDict::new(py);
        for (name, v) in &a.bounds {
            bounds.set_item(name, v)?;
        }
        d.set_item("bounds", bounds)?;
        d.set_item("holds", a.holds())?;
        let conditions = PyList::empty(py);
        for c in &a.conditions {
            let cd = PyDict::new(py);
            cd.set_item("lhs_name", &c.lhs_name)?;
            cd.set_item("lhs", c.lhs)?;
            cd.set_item("relation", c.relation.to_string())?;
            cd.set_item("rhs_name", &c.rhs_name)?;
            cd.set_item("rhs", c.rhs)?;
            cd.set_item("holds", c.holds())?;
            conditions.append(cd)?;
        }
        d.set_item("conditions", conditions)?;
        audits.append(d)?;
    }
    Ok(audits)
}

/// The campaign half of [`check`]: every design, dispersion path and metric pattern checked by
/// loading it ([`Prepared::load`]).
fn check_campaign<'py>(py: Python<'py>, path: &Path) -> PyResult<Bound<'py, PyDict>> {
    let p = Prepared::load(path).map_err(|e| input_error(&e))?;
    let c = &p.campaign;
    let out = PyDict::new(py);
    out.set_item("kind", "campaign")?;
    out.set_item("file", path.display().to_string())?;
    out.set_item("name", &c.name)?;
    out.set_item("runs", c.runs.get())?;
    out.set_item("seed", c.seed)?;
    out.set_item("sampling", format!("{:?}", c.sampling))?;
    let designs = PyList::empty(py);
    for d in &p.designs {
        let dd = PyDict::new(py);
        dd.set_item("name", &d.name)?;
        dd.set_item("file", d.file.display().to_string())?;
        dd.set_item("duration_s", d.scenario.duration_s.get())?;
        dd.set_item("sample_time_s", d.scenario.sample_time_s.get())?;
        dd.set_item("audits", audits(py, &d.scenario)?)?;
        designs.append(dd)?;
    }
    out.set_item("designs", designs)?;
    let dispersions = PyList::empty(py);
    for d in &c.dispersions {
        let dd = PyDict::new(py);
        dd.set_item("name", &d.name)?;
        dd.set_item("path", d.path.to_string())?;
        dd.set_item("distribution", d.distribution.to_string())?;
        dd.set_item("only", PyList::new(py, &d.only)?)?;
        dispersions.append(dd)?;
    }
    out.set_item("dispersions", dispersions)?;
    let requirements = PyList::empty(py);
    for r in &c.requirements {
        let rd = PyDict::new(py);
        rd.set_item("name", r.name())?;
        rd.set_item("description", r.describe())?;
        requirements.append(rd)?;
    }
    out.set_item("requirements", requirements)?;
    out.set_item("metrics", PyList::new(py, &p.metrics)?)?;
    Ok(out)
}

/// Runs a campaign file (its first `runs` runs, or all) into `out` on `jobs` threads (0: one
/// per core; at most 1024), as `rlv-sim campaign` does; returns the results folder and whether a Ctrl-C
/// stopped it (the runs done are written, the manifest says `complete: false`; a Ctrl-C after
/// the last chunk began stops nothing). Another exception from a signal handler stops it the
/// same way and is raised. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (path, out, jobs = 0, runs = None))]
fn run_campaign(
    py: Python<'_>,
    path: std::path::PathBuf,
    out: std::path::PathBuf,
    jobs: usize,
    runs: Option<u64>,
) -> PyResult<(String, bool)> {
    let p = Prepared::load(&path).map_err(|e| input_error(&e))?;
    let file = path.display().to_string();
    let interrupt = AtomicBool::new(false);
    let (outcome, signal) = interruptible(py, &interrupt, || {
        campaign::run_campaign(
            &p,
            &file,
            &out,
            campaign::Options {
                runs,
                jobs,
                shard: None,
            },
            &mut |_| {},
            &|| interrupt.load(Ordering::Relaxed),
        )
    })?;
    let outcome = outcome.map_err(|e| input_error(&e))?;
    // A Ctrl-C that came after the last chunk began stopped nothing: the campaign is complete.
    let interrupted = handler_error(py, signal)? && !outcome.manifest.complete;
    Ok((outcome.dir.display().to_string(), interrupted))
}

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
struct NativeSimulation {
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
            return Err(PyValueError::new_err(format!(
                "u: the moment command must be three finite numbers (L, M, N in N·m); got {bad}"
            )));
        }
        let u = Vec3::from(u);
        Ok(status_name(self.advance_interruptible(py, n, Some(&u))?))
    }

    /// Steps with the built-in controller until the time reaches `t` (the first sample k with
    /// k h ≥ t, within half a sample), the run's end or a stop; returns the status.
    fn run_until(&mut self, py: Python<'_>, t: f64) -> PyResult<&'static str> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t: the time to run until must be a finite number of seconds; got {t}"
            )));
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

    /// The plant state at the current time, by name (SI, radians).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (name, v) in NAMES.iter().zip(self.sim.state().iter()) {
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

    /// What the observer and the controller read of the last sample (Ω and w through the
    /// scenario's sensors), by name; `None` before the first step.
    fn measured<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(r) = self.sim.last() else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        let names = ["alpha_rad", "beta_rad", "mu_rad"].into_iter();
        for (name, v) in names.zip(r.measured.omega.iter()) {
            out.set_item(name, *v)?;
        }
        for (name, v) in ["p_radps", "q_radps", "r_radps"]
            .into_iter()
            .zip(r.measured.w.iter())
        {
            out.set_item(name, *v)?;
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
        let err = || too_large(&self.name, rows, "read the rows with last() while stepping");
        columns(py, &self.rows, column_room(rows, &err)?)
    }
}

/// The simulation of a scenario file (with overrides) at t = 0: `(simulation, None)`, or
/// `(None, stop)` with the stop (JSON text, the summary's `stop`) when the closed loop cannot
/// start at its first sample (the Python layer raises it as the stopped-run exception).
#[pyfunction]
#[pyo3(signature = (path, overrides = Vec::new(), record = false, allow_large = false))]
fn start_simulation(
    path: std::path::PathBuf,
    overrides: Vec<(String, f64)>,
    record: bool,
    allow_large: bool,
) -> PyResult<(Option<NativeSimulation>, Option<String>)> {
    let (scenario, built) = load(&path, &overrides, allow_large, record)?;
    let metrics = metrics_for(&scenario, &built);
    let grid = GridCount::new(&built.plant);
    let log_every = u64::from(built.log_every.max(1));
    // The whole run's rows, reserved now: recording then never grows the vector.
    let rows = match record {
        true => {
            let (file, n) = (path.display().to_string(), logged_rows(&built));
            room(n, &|| {
                too_large(&file, n, "make the simulation with record=False")
            })?
        }
        false => Vec::new(),
    };
    match built.into_simulation() {
        Ok(sim) => Ok((
            Some(NativeSimulation {
                sim,
                metrics,
                grid,
                name: scenario.name.clone(),
                domain: scenario.domain,
                log_every,
                record,
                rows,
            }),
            None,
        )),
        Err(stop) => Ok((None, Some(json(&StopSummary::of(&stop))?))),
    }
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COLUMNS", COLUMNS.to_vec())?;
    m.add("UNITS", UNITS.to_vec())?;
    m.add("STATE", NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(run_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(start_simulation, m)?)?;
    m.add_class::<NativeSimulation>()?;
    Ok(())
}
