//! Roll-control authority of the ailerons, and the roll moment of the paper's disturbance.
//!
//! In surface mode ([`crate::Actuation::Surfaces`]) the controller's roll moment must come from
//! the ailerons. Whether it can is a property of the model: the largest rigid roll moment the
//! aileron produces within the allocator's limit (Eq. (18)), against the roll moment that the
//! paper's rate disturbance d_w of Section 4.1 asks the controller to cancel.

use rlv_aero::{allocation, Deflections, FlightCondition};

use crate::state::{idx, State};
use crate::{DynamicsError, RlvPlant};

/// Most points [`RlvPlant::paper_roll_disturbance_peak`] evaluates.
pub const MAX_DISTURBANCE_POINTS: f64 = 1e8;

/// The roll authority of the ailerons at one flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RollAuthority {
    /// The aileron limit used, rad: the allocator's limit for δ_a.
    pub aileron_limit: f64,
    /// Half the difference of the rigid roll moments L̄ at +limit and −limit aileron, N·m.
    pub authority: f64,
}

impl RlvPlant {
    /// The roll authority of the ailerons: half the difference of the rigid aerodynamic roll
    /// moments L̄ = q̄ S b̄ C_l (Eq. (18) without the elastic increments) at δ_a = +limit and
    /// δ_a = −limit, with flap and tail at zero, N·m.
    ///
    /// The flight condition is the *reference condition* of the state `x`: its altitude h,
    /// speed V and angle of attack α, with zero sideslip and no rotation (β = 0, p = q = r = 0);
    /// the other components of `x` are not used. The limit is the allocator's δ_a limit.
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] if h, V or α is not finite, or the result is not finite;
    /// [`DynamicsError::Atmosphere`] or [`DynamicsError::Aero`] if the air data or the
    /// aerodynamic model cannot be evaluated there.
    pub fn roll_authority(&self, x: &State) -> Result<RollAuthority, DynamicsError> {
        let (h, v, alpha) = (x[idx::H], x[idx::V], x[idx::ALPHA]);
        for (quantity, value) in [("h", h), ("V", v), ("alpha", alpha)] {
            if !value.is_finite() {
                return Err(DynamicsError::NonFinite { quantity, value });
            }
        }
        let air = self.air_data(h, v)?;
        let fc = FlightCondition {
            mach: air.mach,
            speed: v,
            alpha,
            beta: 0.0,
            rates: [0.0; 3],
        };
        let limit = self.allocator().limits[0];
        let roll = |aileron: f64| -> Result<f64, DynamicsError> {
            let d = Deflections {
                aileron,
                ..Deflections::default()
            };
            let m = allocation::moments(self.aero(), &self.vehicle().geometry, &fc, &d, air.qbar)?;
            Ok(m[0])
        };
        let authority = (roll(limit)? - roll(-limit)?).abs() / 2.0;
        finite("roll authority", authority)?;
        Ok(RollAuthority {
            aileron_limit: limit,
            authority,
        })
    }

    /// The roll moment of the paper's d_w at time `t` (Section 4.1): I_xx · d_w,1(t) with the
    /// nominal I_xx that [`RlvPlant::paper_d_w`] divides by, N·m. Zero when the plant carries
    /// no d_w.
    ///
    /// # Errors
    /// [`DynamicsError::Argument`] if `t` is not finite; [`DynamicsError::NonFinite`] if the
    /// moment is not (a zero I_xx).
    pub fn paper_roll_disturbance(&self, t: f64) -> Result<f64, DynamicsError> {
        if !t.is_finite() {
            return Err(DynamicsError::Argument {
                name: "t",
                value: t,
                requirement: "finite, s",
            });
        }
        let moment = self.paper_d_w(t)[0] * self.vehicle().inertia[(0, 0)];
        finite("I_xx d_w,1", moment)
    }

    /// The largest roll moment of the paper's d_w ([`RlvPlant::paper_roll_disturbance`]) on the
    /// grid t = 0, step, 2·step, … ≤ `duration`, N·m (zero if the moment is never positive).
    ///
    /// # Errors
    /// [`DynamicsError::Argument`] if `duration` is negative or not finite, if `step` is not
    /// finite and > 0, or if the grid has more than [`MAX_DISTURBANCE_POINTS`] points.
    pub fn paper_roll_disturbance_peak(
        &self,
        duration: f64,
        step: f64,
    ) -> Result<f64, DynamicsError> {
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(DynamicsError::Argument {
                name: "duration",
                value: duration,
                requirement: "finite and ≥ 0, s",
            });
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(DynamicsError::Argument {
                name: "step",
                value: step,
                requirement: "finite and > 0, s",
            });
        }
        let points = duration / step;
        if points > MAX_DISTURBANCE_POINTS {
            return Err(DynamicsError::Argument {
                name: "duration / step",
                value: points,
                requirement: "at most MAX_DISTURBANCE_POINTS (1e8); lengthen the step",
            });
        }
        let mut peak = 0.0_f64;
        for k in 0..=points as usize {
            peak = peak.max(self.paper_roll_disturbance(k as f64 * step)?);
        }
        Ok(peak)
    }
}

/// `value`, or the error naming `quantity` if it is not finite.
fn finite(quantity: &'static str, value: f64) -> Result<f64, DynamicsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DynamicsError::NonFinite { quantity, value })
    }
}
