//! A controller written in Python, run in place of a scenario's controller through
//! [`rlv_sim::run_scenario_with`]: at every sample it is called with the blocks' view of the
//! vehicle (the measured state, the model terms there, the nominal inertia, the command, the
//! observer's estimates, the time) and returns the moment command (L, M, N), N·m, or in surface
//! actuation `{"deflections_rad": (δ_a, δ_f, δ_t)}`; and a design
//! of a campaign flown by one ([`PySupply`]: a factory called for each run's controller).

use std::sync::{Arc, Mutex};

use cascade_core::{
    BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Mat3, Reference,
    Vec3,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The Python controller of a run: a callable, or (in a campaign) a factory called once per
/// run for that run's callable; and the first exception raised (the run stops there and the
/// exception is raised by the call that ran it), shared by every run of a campaign.
pub(crate) struct PyController {
    source: Source,
    inertia: Mat3,
    error: Errors,
}

/// Where a run's callable comes from.
enum Source {
    /// The callable itself.
    Callable(Arc<Py<PyAny>>),
    /// A factory, called with no arguments at the start of the run.
    Factory(Arc<Py<PyAny>>),
}

/// The first exception a Python controller raised, or the refusal of what it returned.
pub(crate) type Errors = Arc<Mutex<Option<PyErr>>>;

impl PyController {
    /// The controller `callable`, given the nominal inertia `inertia` (kg·m²) with each sample.
    pub(crate) fn new(callable: Py<PyAny>, inertia: Mat3) -> Self {
        Self {
            source: Source::Callable(Arc::new(callable)),
            inertia,
            error: Errors::default(),
        }
    }

    /// The exception the callable raised or the refusal of what it returned, if any.
    pub(crate) fn take_error(&self) -> Option<PyErr> {
        take(&self.error)
    }

    /// Keeps `e` unless an exception is kept already.
    fn keep(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
    }

    /// Calls the controller with the view of this sample; its moment command, or in surface
    /// actuation the deflections it commands directly (the moment then zero: the plant says
    /// what they amount to).
    fn call(
        &self,
        py: Python<'_>,
        callable: &Py<PyAny>,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> PyResult<(Vec3, Option<Vec3>)> {
        let view = PyDict::new(py);
        let rows =
            |m: &Mat3| -> [[f64; 3]; 3] { [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]) };
        let v = |x: &Vec3| [x[0], x[1], x[2]];
        view.set_item("t_s", y.t)?;
        for (i, name) in ["alpha_rad", "beta_rad", "mu_rad"].iter().enumerate() {
            view.set_item(*name, y.omega[i])?;
        }
        for (i, name) in ["p_radps", "q_radps", "r_radps"].iter().enumerate() {
            view.set_item(*name, y.w[i])?;
        }
        for (i, x) in ["alpha", "beta", "mu"].iter().enumerate() {
            view.set_item(format!("{x}_cmd_rad"), r.omega_d[i])?;
            view.set_item(format!("{x}_cmd_dot_radps"), r.omega_d_dot[i])?;
        }
        view.set_item("g_omega", rows(&y.terms.g_omega))?;
        view.set_item("f_omega", v(&y.terms.f_omega))?;
        view.set_item("g_w", rows(&y.terms.g_w))?;
        view.set_item("f_w", rows(&y.terms.f_w))?;
        view.set_item("inertia_kgm2", rows(&self.inertia))?;
        view.set_item("d_omega_hat", v(&d_hat.d_omega))?;
        view.set_item("d_w_hat", v(&d_hat.d_w))?;
        let out = callable.bind(py).call1((view,))?;
        // Deflections, in surface actuation: {"deflections_rad": (δ_a, δ_f, δ_t)}.
        if let Ok(dict) = out.cast::<PyDict>() {
            let Some(d) = dict.get_item("deflections_rad")? else {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "the controller returned a dict without \"deflections_rad\" ({}); return the moment (L, M, N) in N·m, or {{\"deflections_rad\": (aileron, flap, tail)}} in surface actuation",
                    out.repr().map_or_else(|_| "a dict".to_owned(), |r| r.to_string())
                )));
            };
            let d = three(&d, y.t, "the deflections (aileron, flap, tail) in rad")?;
            return Ok((Vec3::zeros(), Some(d)));
        }
        Ok((
            three(&out, y.t, "the moment command (L, M, N) in N·m")?,
            None,
        ))
    }
}

/// Three finite numbers of `out`, what the controller returned as `what` at `t`.
fn three(out: &Bound<'_, PyAny>, t: f64, what: &str) -> PyResult<Vec3> {
    let u: [f64; 3] = out.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "the controller must return {what} as three numbers; it returned {}",
            out.repr()
                .map_or_else(|_| "something else".to_owned(), |r| r.to_string())
        ))
    })?;
    if let Some(bad) = u.iter().find(|x| !x.is_finite()) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "the controller returned {what} that is not finite ({bad}) at t = {t} s; return three finite numbers"
        )));
    }
    Ok(Vec3::from(u))
}

/// The controller `factory()` makes, refused (`TypeError`) when it is not callable.
fn made_by(py: Python<'_>, factory: &Py<PyAny>) -> PyResult<Py<PyAny>> {
    let made = factory.bind(py).call0()?;
    if !made.is_callable() {
        let what = made
            .repr()
            .map_or_else(|_| "something".to_owned(), |r| r.to_string());
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "a campaign's controller factory must return the run's controller, a callable taking the blocks' view; it returned {what} (give `lambda: controller` or a class, not the controller itself)"
        )));
    }
    Ok(made.unbind())
}

/// The exception kept in `errors`, taken out.
pub(crate) fn take(errors: &Errors) -> Option<PyErr> {
    errors.lock().ok().and_then(|mut e| e.take())
}

/// Whether `errors` holds an exception.
pub(crate) fn raised(errors: &Errors) -> bool {
    errors.lock().is_ok_and(|e| e.is_some())
}

/// The stop of a run whose Python controller raised: the exception is raised by the call.
fn raised_stop(t: f64) -> BlockError {
    BlockError::NonFinite {
        quantity: "the Python controller's moment command",
        t,
        hint: "the controller raised an exception, which the call raises",
    }
}

impl Controller for PyController {
    /// The run's callable.
    type State = Arc<Py<PyAny>>;

    fn init(
        &self,
        y: &CascadeSample,
        _r: &Reference,
        _d_hat: &DisturbanceEstimate,
    ) -> Result<Arc<Py<PyAny>>, BlockError> {
        match &self.source {
            Source::Callable(c) => Ok(Arc::clone(c)),
            Source::Factory(f) => match Python::attach(|py| made_by(py, f)) {
                Ok(c) => Ok(Arc::new(c)),
                Err(e) => {
                    self.keep(e);
                    Err(raised_stop(y.t))
                }
            },
        }
    }

    fn step(
        &self,
        callable: &mut Arc<Py<PyAny>>,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        _dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        match Python::attach(|py| self.call(py, callable, y, r, d_hat)) {
            Ok((u, direct)) => Ok(ControlOutput {
                u,
                rate_command: Vec3::zeros(),
                rate_reference: Vec3::zeros(),
                rate_reference_dot: Vec3::zeros(),
                direct,
            }),
            Err(e) => {
                self.keep(e);
                Err(raised_stop(y.t))
            }
        }
    }
}

/// A design of a campaign flown by a Python controller: each run's controller made by calling
/// `factory()` at its start, every exception kept in `errors` (the campaign stops at the first).
pub(crate) struct PySupply {
    pub(crate) factory: Arc<Py<PyAny>>,
    pub(crate) errors: Errors,
}

impl rlv_campaign::Supply for PySupply {
    type Controller = PyController;

    /// Never refused here: what the factory raises stops the run at its first sample.
    fn controller(
        &self,
        built: &rlv_sim::Built,
    ) -> Result<PyController, rlv_campaign::supplied::SupplyError> {
        Ok(PyController {
            source: Source::Factory(Arc::clone(&self.factory)),
            inertia: built.plant.vehicle().inertia,
            error: Arc::clone(&self.errors),
        })
    }
}
