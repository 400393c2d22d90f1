//! Control effectiveness and allocation from commanded moments to surface deflections.
//!
//! The paper's input is the moment vector u = [L̄, M̄, N̄] (Eqs. (18)–(20)); the aircraft has
//! surfaces. [`effectiveness`] is the Jacobian ∂[L̄, M̄, N̄]/∂[δ_a, δ_f, δ_t] at a flight
//! condition, and [`Allocator`] finds deflections within limits whose moment matches a command,
//! by Newton steps on the nonlinear moment model with an active set for saturated surfaces.

use nalgebra::{Matrix3, Vector3};

use crate::{AeroData, AeroError, Deflections, FlightCondition, Geometry, Want};

/// The aerodynamic moments [L̄, M̄, N̄] in N·m at dynamic pressure `qbar` (Pa), Eqs. (18)–(20),
/// without elastic increments.
pub fn moments(
    aero: &AeroData,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    qbar: f64,
) -> Result<Vector3<f64>, AeroError> {
    let c = aero.evaluate(geometry, fc, d, Want::Moments)?;
    let qs = qbar * geometry.area_m2;
    Ok(Vector3::new(
        qs * geometry.span_m * c.roll,
        qs * geometry.chord_m * c.pitch,
        qs * geometry.span_m * c.yaw,
    ))
}

/// Finite-difference step for the effectiveness Jacobian, rad (0.05°).
const FD_STEP: f64 = 0.05 * core::f64::consts::PI / 180.0;

/// The control effectiveness ∂[L̄, M̄, N̄]/∂[δ_a, δ_f, δ_t] at deflections `d`, N·m/rad
/// (central differences of step 0.05°). Column k is the moment per radian of surface k.
pub fn effectiveness(
    aero: &AeroData,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    qbar: f64,
) -> Result<Matrix3<f64>, AeroError> {
    let mut b = Matrix3::zeros();
    let base = d.to_array();
    for k in 0..3 {
        let (mut plus, mut minus) = (base, base);
        plus[k] += FD_STEP;
        minus[k] -= FD_STEP;
        let mp = moments(aero, geometry, fc, &Deflections::from_array(plus), qbar)?;
        let mm = moments(aero, geometry, fc, &Deflections::from_array(minus), qbar)?;
        b.set_column(k, &((mp - mm) / (2.0 * FD_STEP)));
    }
    Ok(b)
}

/// The result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// The deflections chosen, rad, within the limits.
    pub deflections: Deflections,
    /// The moment they produce, N·m.
    pub achieved: Vector3<f64>,
    /// Commanded minus achieved moment, N·m.
    pub error: Vector3<f64>,
    /// Which surfaces [δ_a, δ_f, δ_t] sit at a limit.
    pub saturated: [bool; 3],
    /// The effectiveness matrix used by the last Newton step, N·m/rad.
    pub effectiveness: Matrix3<f64>,
}

/// Moment-to-deflection allocation within position limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocator {
    /// Position limits |δ_k| ≤ limit_k, rad.
    pub limits: [f64; 3],
    /// Newton iterations (each one Jacobian and one moment evaluation).
    pub iterations: usize,
    /// Evaluate the moment actually achieved at the final deflections (`true`), or predict it
    /// from the last Newton step's linear model (`false`, one moment evaluation fewer; exact
    /// within a table cell, first-order otherwise).
    pub exact_achieved: bool,
    /// Recompute the effectiveness every n-th allocation and reuse it in between (1: always).
    /// The effectiveness varies with the flight condition on the time scale of seconds, so a
    /// sampled allocator can refresh it at a fraction of the sample rate.
    pub jacobian_every: u32,
}

impl Default for Allocator {
    /// ±20° on every surface, two Newton iterations.
    fn default() -> Self {
        let l = 20f64.to_radians();
        Self {
            limits: [l, l, l],
            iterations: 2,
            exact_achieved: true,
            jacobian_every: 1,
        }
    }
}

impl Allocator {
    /// Deflections whose moment matches `command` (N·m) as closely as the limits allow,
    /// starting from `start` (e.g. the previous sample's deflections).
    pub fn allocate(
        &self,
        aero: &AeroData,
        geometry: &Geometry,
        fc: &FlightCondition,
        qbar: f64,
        command: &Vector3<f64>,
        start: &Deflections,
    ) -> Result<Allocation, AeroError> {
        self.allocate_reusing(aero, geometry, fc, qbar, command, start, None)
    }

    /// [`Allocator::allocate`] with an effectiveness matrix to use for the first Newton step
    /// instead of recomputing it (`None`: compute it).
    #[allow(clippy::too_many_arguments)]
    pub fn allocate_reusing(
        &self,
        aero: &AeroData,
        geometry: &Geometry,
        fc: &FlightCondition,
        qbar: f64,
        command: &Vector3<f64>,
        start: &Deflections,
        effectiveness_hint: Option<&Matrix3<f64>>,
    ) -> Result<Allocation, AeroError> {
        let mut delta = Vector3::from(start.to_array());
        for k in 0..3 {
            delta[k] = delta[k].clamp(-self.limits[k], self.limits[k]);
        }
        let mut b = Matrix3::zeros();
        let mut predicted = *command;
        for it in 0..self.iterations {
            let d = Deflections::from_array(delta.into());
            let at_start = moments(aero, geometry, fc, &d, qbar)?;
            b = match (it, effectiveness_hint) {
                (0, Some(h)) => *h,
                _ => effectiveness(aero, geometry, fc, &d, qbar)?,
            };
            let next = self.constrained_step(&b, command - at_start, delta);
            predicted = at_start + b * (next - delta);
            delta = next;
        }
        let deflections = Deflections::from_array(delta.into());
        let achieved = if self.exact_achieved || self.iterations == 0 {
            moments(aero, geometry, fc, &deflections, qbar)?
        } else {
            predicted
        };
        let saturated = [0, 1, 2].map(|k| delta[k].abs() >= self.limits[k] * (1.0 - 1e-9));
        Ok(Allocation {
            deflections,
            achieved,
            error: command - achieved,
            saturated,
            effectiveness: b,
        })
    }

    /// One Newton step with an active set: surfaces that would pass a limit are fixed there
    /// and the remaining ones solve the reduced least-squares problem.
    fn constrained_step(
        &self,
        b: &Matrix3<f64>,
        mut residual: Vector3<f64>,
        mut delta: Vector3<f64>,
    ) -> Vector3<f64> {
        let mut fixed = [false; 3];
        for _ in 0..3 {
            let step = masked_least_squares(b, &residual, &fixed);
            let trial = delta + step;
            let mut changed = false;
            for k in 0..3 {
                if !fixed[k] && trial[k].abs() > self.limits[k] {
                    let target = self.limits[k].copysign(trial[k]);
                    residual -= b.column(k) * (target - delta[k]);
                    delta[k] = target;
                    fixed[k] = true;
                    changed = true;
                }
            }
            if !changed {
                return trial;
            }
        }
        delta
    }
}

/// Least-squares step for the free columns of `b` (fixed columns get a zero step).
fn masked_least_squares(b: &Matrix3<f64>, r: &Vector3<f64>, fixed: &[bool; 3]) -> Vector3<f64> {
    let mut bf = *b;
    for (k, f) in fixed.iter().enumerate() {
        if *f {
            bf.column_mut(k).fill(0.0);
        }
    }
    let mut n = bf.transpose() * bf;
    let scale = n.diagonal().amax().max(1e-300);
    for (k, f) in fixed.iter().enumerate() {
        // A fixed column has a zero row and column; a unit diagonal keeps the system regular.
        // A tiny relative ridge keeps a rank-deficient free set solvable.
        n[(k, k)] += if *f { scale } else { 1e-12 * scale };
    }
    n.lu()
        .solve(&(bf.transpose() * r))
        .unwrap_or_else(Vector3::zeros)
}
