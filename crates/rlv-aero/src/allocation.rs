//! Control effectiveness and allocation from commanded moments to surface deflections.
//!
//! The paper's input is the moment vector u = [L̄, M̄, N̄] (Eqs. (18)–(20)); the aircraft has
//! surfaces. [`effectiveness`] is the Jacobian ∂[L̄, M̄, N̄]/∂[δ_a, δ_f, δ_t] at a flight
//! condition, and [`Allocator`] finds deflections within limits whose moment matches a command,
//! by Newton steps on the nonlinear moment model with an active set for saturated surfaces.
//!
//! The moment model the allocator fits is a choice ([`AllocationModel`]): the aerodynamic
//! data's moments as the plant has them, or those with the roll and yaw increments reduced to
//! their part odd in the deflections. For the Winged-Cone fits the second drops the elevons'
//! δ² and (αMaδ)² terms of C_l and C_n (of their tables, approximately): through them the flap acts on roll and yaw
//! whenever the aileron deflects, and with the aileron at its limit the allocator uses the flap
//! to fit roll and yaw, which moves lift and so α (`docs/design-notes.md`).

use nalgebra::{Matrix3, Vector3};

use crate::{AeroData, AeroError, AeroPoint, Deflections, FlightCondition, Geometry, Want};

/// The aerodynamic moments [L̄, M̄, N̄] in N·m at dynamic pressure `qbar` (Pa), Eqs. (18)–(20),
/// without elastic increments.
pub fn moments(
    aero: &AeroData,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    qbar: f64,
) -> Result<Vector3<f64>, AeroError> {
    moments_at(aero, geometry, &aero.point(fc)?, d, qbar)
}

/// [`moments`] at a flight condition whose deflection-independent terms are in `at`.
pub fn moments_at(
    aero: &AeroData,
    geometry: &Geometry,
    at: &AeroPoint,
    d: &Deflections,
    qbar: f64,
) -> Result<Vector3<f64>, AeroError> {
    let c = aero.evaluate_at(geometry, at, d, Want::Moments)?;
    let qs = qbar * geometry.area_m2;
    Ok(Vector3::new(
        qs * geometry.span_m * c.roll,
        qs * geometry.chord_m * c.pitch,
        qs * geometry.span_m * c.yaw,
    ))
}

/// The control effectiveness ∂[L̄, M̄, N̄]/∂[δ_a, δ_f, δ_t] at deflections `d`, N·m/rad.
/// Column k is the moment per radian of surface k. From [`AeroData::moment_slopes`]: the exact
/// derivative of the table interpolant, or central differences for the polynomials.
pub fn effectiveness(
    aero: &AeroData,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    qbar: f64,
) -> Result<Matrix3<f64>, AeroError> {
    effectiveness_at(aero, geometry, &aero.point(fc)?, d, qbar)
}

/// [`effectiveness`] at a flight condition whose deflection-independent terms are in `at`.
pub fn effectiveness_at(
    aero: &AeroData,
    geometry: &Geometry,
    at: &AeroPoint,
    d: &Deflections,
    qbar: f64,
) -> Result<Matrix3<f64>, AeroError> {
    let c = aero.moment_slopes(at, d)?;
    let qs = qbar * geometry.area_m2;
    let arm = [geometry.span_m, geometry.chord_m, geometry.span_m];
    Ok(Matrix3::from_fn(|i, k| qs * arm[i] * c[i][k]))
}

/// A control effectiveness matrix with its inverse, kept together so that an effectiveness
/// reused over several allocations is inverted once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effectiveness {
    /// ∂[L̄, M̄, N̄]/∂[δ_a, δ_f, δ_t], N·m/rad.
    pub matrix: Matrix3<f64>,
    /// Its inverse; `None` when the matrix is singular or nearly so (|det B| below 10⁻⁹ of
    /// the product of its column norms), and the allocation then solves a regularized least
    /// squares problem instead.
    pub inverse: Option<Matrix3<f64>>,
}

impl Effectiveness {
    /// No effectiveness (zero matrix, no inverse).
    pub const ZERO: Effectiveness = Effectiveness {
        matrix: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        inverse: None,
    };

    /// The matrix and, when it is well conditioned, its inverse.
    pub fn new(matrix: Matrix3<f64>) -> Self {
        let scale: f64 = matrix.column_iter().map(|c| c.norm()).product();
        let regular = scale > 0.0 && matrix.determinant().abs() > 1e-9 * scale;
        Self {
            matrix,
            inverse: if regular { matrix.try_inverse() } else { None },
        }
    }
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
    /// The effectiveness used by the last Newton step.
    pub effectiveness: Effectiveness,
}

/// The moment model the allocator inverts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum AllocationModel {
    /// The aerodynamic data's moments L̄, M̄, N̄ at δ, Eqs. (18)–(20), as the plant has them.
    #[default]
    Full,
    /// The pitch moment as in `Full`; the roll and yaw moments at zero deflection plus the part
    /// of their deflection increment that is odd in δ:
    /// L̄ₘ(δ) = L̄(0) + ½ (L̄(δ) − L̄(−δ)), and N̄ₘ likewise. For the Winged-Cone build-up
    /// (C_l, C_n = E(δ_f + δ_a) − E(δ_f − δ_a) + R(δ_t)) from the published polynomials this
    /// removes exactly the elevons' δ² and (αMaδ)² terms, the ones through which the flap acts
    /// on roll and yaw; from the tables (the polynomials interpolated on a grid) it removes the
    /// even part of the interpolant, which approximates them. Costs one moment evaluation more
    /// per allocation (at rest) and per Newton step, one slope evaluation more per refresh of
    /// the effectiveness, and the evaluation of the achieved moment.
    OddRollYaw,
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
    /// within a table cell, first-order otherwise). With [`AllocationModel::OddRollYaw`] the
    /// achieved moment is always evaluated (the model's slopes are not the data's).
    pub exact_achieved: bool,
    /// Recompute the effectiveness every n-th allocation and reuse it in between (1: always).
    /// The effectiveness varies with the flight condition on the time scale of seconds, so a
    /// sampled allocator can refresh it at a fraction of the sample rate.
    pub jacobian_every: u32,
    /// The moment model the Newton steps invert (the achieved moment is always the data's).
    pub model: AllocationModel,
}

impl Default for Allocator {
    /// ±20° on every surface, two Newton iterations, the full moment model.
    fn default() -> Self {
        let l = 20f64.to_radians();
        Self {
            limits: [l, l, l],
            iterations: 2,
            exact_achieved: true,
            jacobian_every: 1,
            model: AllocationModel::Full,
        }
    }
}

/// The roll and yaw rows (0 and 2) of a moment vector or an effectiveness matrix.
const ROLL_YAW: [usize; 2] = [0, 2];

impl AllocationModel {
    /// The moment this model gives at deflections `d`, N·m: [`moments_at`] in `Full`; in
    /// `OddRollYaw` its pitch moment, and L̄(0) + ½ (L̄(δ) − L̄(−δ)) and the same of N̄.
    pub fn moments_at(
        self,
        aero: &AeroData,
        geometry: &Geometry,
        at: &AeroPoint,
        d: &Deflections,
        qbar: f64,
    ) -> Result<Vector3<f64>, AeroError> {
        let full = moments_at(aero, geometry, at, d, qbar)?;
        Ok(match self {
            AllocationModel::Full => full,
            AllocationModel::OddRollYaw => odd_moments(
                &moments_at(aero, geometry, at, &Deflections::default(), qbar)?,
                &full,
                &moments_at(aero, geometry, at, &mirrored(d), qbar)?,
            ),
        })
    }

    /// The slopes of [`AllocationModel::moments_at`], N·m/rad: [`effectiveness_at`] in `Full`;
    /// in `OddRollYaw` its pitch row, and ½ (J(δ) + J(−δ)) in the roll and yaw rows.
    pub fn effectiveness_at(
        self,
        aero: &AeroData,
        geometry: &Geometry,
        at: &AeroPoint,
        d: &Deflections,
        qbar: f64,
    ) -> Result<Matrix3<f64>, AeroError> {
        let full = effectiveness_at(aero, geometry, at, d, qbar)?;
        Ok(match self {
            AllocationModel::Full => full,
            AllocationModel::OddRollYaw => odd_slopes(
                full,
                &effectiveness_at(aero, geometry, at, &mirrored(d), qbar)?,
            ),
        })
    }
}

/// −δ on every surface.
fn mirrored(d: &Deflections) -> Deflections {
    Deflections::from_array(d.to_array().map(|x| -x))
}

/// The odd model's moment from the data's at rest, at δ and at −δ.
fn odd_moments(rest: &Vector3<f64>, at: &Vector3<f64>, at_mirror: &Vector3<f64>) -> Vector3<f64> {
    let mut m = *at;
    for i in ROLL_YAW {
        m[i] = rest[i] + 0.5 * (at[i] - at_mirror[i]);
    }
    m
}

/// The odd model's slopes from the data's at δ and at −δ: d/dδ of ½ (M(δ) − M(−δ)) is
/// ½ (J(δ) + J(−δ)).
fn odd_slopes(mut jac: Matrix3<f64>, jac_mirror: &Matrix3<f64>) -> Matrix3<f64> {
    for i in ROLL_YAW {
        for k in 0..3 {
            jac[(i, k)] = 0.5 * (jac[(i, k)] + jac_mirror[(i, k)]);
        }
    }
    jac
}

/// The surfaces' names in [`Allocator::limits`] order, for errors.
const LIMIT_NAMES: [&str; 3] = [
    "allocator limit on δ_a (aileron)",
    "allocator limit on δ_f (flap)",
    "allocator limit on δ_t (tail)",
];

impl Allocator {
    /// Checks that every limit is an angle in (0, π/2] rad, naming the first that is not.
    /// [`Allocator::allocate_at`] makes this check too (a few comparisons), so that an allocator
    /// built by hand with a NaN or negative limit gives an error instead of a panic.
    pub fn check(&self) -> Result<(), AeroError> {
        for (k, &limit) in self.limits.iter().enumerate() {
            if !(limit > 0.0 && limit <= core::f64::consts::FRAC_PI_2) {
                return Err(AeroError::Invalid {
                    quantity: LIMIT_NAMES[k],
                    value: limit,
                    hint: "a surface's position limit is an angle in (0, π/2] rad",
                });
            }
        }
        Ok(())
    }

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
        self.allocate_at(aero, geometry, &aero.point(fc)?, qbar, command, start, None)
    }

    /// [`Allocator::allocate`] at a flight condition whose deflection-independent terms are in
    /// `at`, with an effectiveness to use for the first Newton step instead of recomputing it
    /// (`None`: compute it).
    #[allow(clippy::too_many_arguments)]
    pub fn allocate_at(
        &self,
        aero: &AeroData,
        geometry: &Geometry,
        at: &AeroPoint,
        qbar: f64,
        command: &Vector3<f64>,
        start: &Deflections,
        effectiveness_hint: Option<&Effectiveness>,
    ) -> Result<Allocation, AeroError> {
        self.check()?;
        start.check()?;
        let mut delta = Vector3::from(start.to_array());
        for k in 0..3 {
            delta[k] = delta[k].clamp(-self.limits[k], self.limits[k]);
        }
        // The effectiveness of the last step: the hint (not copied) or one computed here.
        let mut computed = None;
        let mut last: Option<&Effectiveness> = None;
        let mut predicted = *command;
        // The roll and yaw moments at zero deflection, for the odd model.
        let rest = match self.model {
            AllocationModel::Full => Vector3::zeros(),
            AllocationModel::OddRollYaw => {
                moments_at(aero, geometry, at, &Deflections::default(), qbar)?
            }
        };
        for it in 0..self.iterations {
            let d = Deflections::from_array(delta.into());
            let at_start = moments_at(aero, geometry, at, &d, qbar)?;
            let mirror = match self.model {
                AllocationModel::Full => None,
                AllocationModel::OddRollYaw => Some(mirrored(&d)),
            };
            // The model's moment at the start of the step (the data's in `Full`).
            let modelled = match &mirror {
                None => at_start,
                Some(m) => odd_moments(&rest, &at_start, &moments_at(aero, geometry, at, m, qbar)?),
            };
            let b = match (it, effectiveness_hint) {
                (0, Some(h)) => h,
                _ => &*computed.insert(Effectiveness::new(
                    self.model.effectiveness_at(aero, geometry, at, &d, qbar)?,
                )),
            };
            let next = self.constrained_step(b, command - modelled, delta);
            // The data's moment predicted to first order (used with `Full` only).
            predicted = at_start + b.matrix * (next - delta);
            delta = next;
            last = Some(b);
        }
        let deflections = Deflections::from_array(delta.into());
        // The odd model's slopes are not the data's: its prediction would not be the data's
        // moment, so the achieved moment is evaluated.
        let exact = self.exact_achieved || self.model != AllocationModel::Full;
        let achieved = if exact || self.iterations == 0 {
            moments_at(aero, geometry, at, &deflections, qbar)?
        } else {
            predicted
        };
        let saturated = [0, 1, 2].map(|k| delta[k].abs() >= self.limits[k] * (1.0 - 1e-9));
        Ok(Allocation {
            deflections,
            achieved,
            error: command - achieved,
            saturated,
            effectiveness: last.copied().unwrap_or(Effectiveness::ZERO),
        })
    }

    /// One Newton step on the linear model B Δ = residual within the limits: the unconstrained
    /// step (B⁻¹ residual, or least squares when B has no usable inverse), then an active set
    /// that fixes each surface the step would push past its limit and re-solves for the rest.
    fn constrained_step(
        &self,
        b: &Effectiveness,
        mut residual: Vector3<f64>,
        mut delta: Vector3<f64>,
    ) -> Vector3<f64> {
        let mut fixed = [false; 3];
        for pass in 0..3 {
            let step = match (pass, &b.inverse) {
                (0, Some(inv)) => inv * residual,
                _ => masked_least_squares(&b.matrix, &residual, &fixed),
            };
            let trial = delta + step;
            let mut changed = false;
            for k in 0..3 {
                if !fixed[k] && trial[k].abs() > self.limits[k] {
                    let target = self.limits[k].copysign(trial[k]);
                    residual -= b.matrix.column(k) * (target - delta[k]);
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

/// Least-squares step for the free columns of `b` (fixed columns get a zero step): the normal
/// equations of the free columns with a ridge of 10⁻¹² of their largest diagonal (which keeps a
/// rank-deficient free set solvable), solved in closed form for one, two or three free columns.
fn masked_least_squares(b: &Matrix3<f64>, r: &Vector3<f64>, fixed: &[bool; 3]) -> Vector3<f64> {
    let mut free = [0usize; 3];
    let mut m = 0;
    for (k, _) in fixed.iter().enumerate().filter(|(_, f)| !**f) {
        free[m] = k;
        m += 1;
    }
    let col = |k: usize| b.column(k);
    let mut step = Vector3::zeros();
    match m {
        0 => {}
        1 => {
            let k = free[0];
            let n = col(k).norm_squared();
            if n > 0.0 {
                step[k] = col(k).dot(r) / (n * (1.0 + 1e-12));
            }
        }
        2 => {
            let (i, k) = (free[0], free[1]);
            let (a, c) = (col(i).norm_squared(), col(k).norm_squared());
            let ridge = 1e-12 * a.max(c);
            let (a, c, off) = (a + ridge, c + ridge, col(i).dot(&col(k)));
            let det = a * c - off * off;
            if det > 0.0 {
                let (ri, rk) = (col(i).dot(r), col(k).dot(r));
                step[i] = (c * ri - off * rk) / det;
                step[k] = (a * rk - off * ri) / det;
            }
        }
        _ => {
            let mut n = b.transpose() * b;
            let ridge = 1e-12 * n.diagonal().amax();
            for k in 0..3 {
                n[(k, k)] += ridge;
            }
            if let Some(inv) = n.try_inverse() {
                step = inv * (b.transpose() * r);
            }
        }
    }
    step
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The closed-form solves of the free set equal the least-squares solution over the
        /// free columns (computed here by SVD of the reduced matrix), for every free set.
        #[test]
        fn masked_least_squares_solves_the_free_columns(
            m in prop::array::uniform9(-1e6..1e6f64), r in prop::array::uniform3(-1e6..1e6f64),
            mask in 0u8..7,
        ) {
            let b = Matrix3::from_row_slice(&m);
            let r = Vector3::from(r);
            let fixed = [mask & 1 != 0, mask & 2 != 0, mask & 4 != 0];
            let free: Vec<usize> = (0..3).filter(|k| !fixed[*k]).collect();
            prop_assume!(!free.is_empty());
            let reduced = nalgebra::DMatrix::from_fn(3, free.len(), |i, j| b[(i, free[j])]);
            // Free sets with condition number up to 10³, as effectiveness matrices are: the
            // ridge then moves the solution by at most 10⁻¹² · cond² = 10⁻⁶ of its size, and the
            // normal equations lose cond² · ε ≈ 10⁻¹⁰.
            let sv = reduced.singular_values();
            prop_assume!(sv.min() > 1e-3 * sv.max());
            let rhs = nalgebra::DVector::from_column_slice(r.as_slice());
            let expected = reduced.svd(true, true).solve(&rhs, 0.0).unwrap();
            let got = masked_least_squares(&b, &r, &fixed);
            for (j, k) in free.iter().enumerate() {
                let scale = expected.amax().max(1e-300);
                prop_assert!((got[*k] - expected[j]).abs() <= 1e-5 * scale,
                    "column {k}: {} vs {}", got[*k], expected[j]);
            }
            for k in 0..3 {
                if fixed[k] {
                    prop_assert_eq!(got[k], 0.0);
                }
            }
        }
    }
}
