//! The RLV as a [`Plant`] of `cascade-core`, and its shared-point fast path.

use cascade_core::{CascadeSample, Plant, SharedPoint, Vec3};
use rlv_aero::allocation::Effectiveness;
use rlv_aero::Deflections;

use super::{Actuation, Angles, RlvActuator, RlvInput, RlvPlant, RlvPoint};
use crate::state::{idx, State};
use crate::DynamicsError;

impl Plant for RlvPlant {
    type State = State;
    type Input = RlvInput;
    type Actuator = RlvActuator;
    type Error = DynamicsError;

    fn derivative(&self, t: f64, x: &State, input: &RlvInput) -> Result<State, DynamicsError> {
        let angles = Angles::of(x);
        let ev = self.evaluate_with(t, x, input, false, &angles)?;
        self.derivative_from(t, x, &angles, &ev)
    }

    fn sample(&self, t: f64, x: &State) -> Result<CascadeSample, DynamicsError> {
        self.sample_at(t, x, &self.point_at(x)?)
    }

    fn actuate(
        &self,
        t: f64,
        x: &State,
        u: &Vec3,
        actuator: &mut RlvActuator,
    ) -> Result<RlvInput, DynamicsError> {
        self.actuate_at(t, x, &self.point_at(x)?, u, actuator)
    }

    fn actuate_direct(
        &self,
        t: f64,
        x: &State,
        direct: &Vec3,
        actuator: &mut RlvActuator,
    ) -> Option<Result<(RlvInput, Vec3), DynamicsError>> {
        match self.point_at(x) {
            Ok(at) => self.actuate_direct_at(t, x, &at, direct, actuator),
            Err(e) => Some(Err(e)),
        }
    }

    fn cascade_part(&self, x: &State) -> (Vec3, Vec3) {
        (
            Vec3::new(x[idx::ALPHA], x[idx::BETA], x[idx::MU]),
            Vec3::new(x[idx::P], x[idx::Q], x[idx::R]),
        )
    }

    /// The surfaces' positions and the applied moment over one integration step, through the
    /// actuator dynamics ([`crate::actuators`]); the allocation itself without them.
    #[inline]
    fn step_input(&self, held: &RlvInput, actuator: &mut RlvActuator, dt: f64) -> RlvInput {
        if self.actuators.is_none() {
            return *held;
        }
        let m = held.moment;
        let s = self.actuators.step(
            &mut actuator.devices,
            held.deflections.to_array(),
            [m[0], m[1], m[2]],
            dt,
        );
        RlvInput {
            moment: Vec3::from(s.moment),
            deflections: Deflections::from_array(s.deflections),
            rate_limited: s.rate_limited,
            ..*held
        }
    }
}

/// The RLV's fast path: a sample, the allocation and the first RK4 stage share the state's
/// trigonometry, the air data and the deflection-independent aerodynamic terms ([`RlvPoint`]).
impl SharedPoint for RlvPlant {
    type Point = RlvPoint;

    fn point(&self, _t: f64, x: &State) -> Result<RlvPoint, DynamicsError> {
        self.point_at(x)
    }

    fn sample_at(&self, t: f64, x: &State, at: &RlvPoint) -> Result<CascadeSample, DynamicsError> {
        let terms = self.terms_at(x, at, &Deflections::default())?;
        Ok(CascadeSample {
            t,
            omega: Vec3::new(x[idx::ALPHA], x[idx::BETA], x[idx::MU]),
            w: Vec3::new(x[idx::P], x[idx::Q], x[idx::R]),
            terms,
        })
    }

    fn actuate_at(
        &self,
        _t: f64,
        x: &State,
        at: &RlvPoint,
        u: &Vec3,
        actuator: &mut RlvActuator,
    ) -> Result<RlvInput, DynamicsError> {
        if !cascade_core::all_finite(u) {
            return Err(DynamicsError::NonFinite {
                quantity: "commanded moment",
                value: u.amax(),
            });
        }
        let g = &self.vehicle.geometry;
        let eta = [x[idx::ETA], x[idx::ETA + 1], x[idx::ETA + 2]];
        let inc = self.vehicle.elastic.increments(&eta);
        let qbar = at.air.qbar;
        let qs = qbar * g.area_m2;
        // The rigid aerodynamic moment must supply the command less the elastic increment.
        let rigid = u - Self::elastic_moment(g, qs, &inc);
        let start = actuator.last_deflections().unwrap_or_default();
        let reuse = actuator
            .last
            .as_ref()
            .filter(|(_, _, age)| age.saturating_add(1) < self.allocator.jacobian_every);
        let hint = reuse.map(|r| &r.1);
        let a = self
            .allocator
            .allocate_at(&self.aero, g, &at.aero, qbar, &rigid, &start, hint)?;
        let age = reuse.map_or(0, |(_, _, age)| age + 1);
        actuator.last = Some((a.deflections, a.effectiveness, age));
        Ok(RlvInput {
            moment: *u,
            deflections: a.deflections,
            saturated: a.saturated,
            allocation_error: a.error,
            rate_limited: [false; 3],
        })
    }

    /// In surface actuation, the deflections [δ_a, δ_f, δ_t] (rad) commanded directly, each
    /// held to the allocator's position limit (and marked saturated there, as the allocator
    /// marks it), in place of the allocation of a moment; the u they amount to is the
    /// aerodynamic data's moment at them plus the elastic increment, as the allocation's
    /// achieved moment is. In paper actuation
    /// the plant applies a moment: no direct command (`None`).
    fn actuate_direct_at(
        &self,
        _t: f64,
        x: &State,
        at: &RlvPoint,
        direct: &Vec3,
        actuator: &mut RlvActuator,
    ) -> Option<Result<(RlvInput, Vec3), DynamicsError>> {
        if self.actuation != Actuation::Surfaces {
            return None;
        }
        if let Some(&value) = direct.iter().find(|v| !v.is_finite()) {
            return Some(Err(DynamicsError::NonFinite {
                quantity: "the controller's commanded deflection",
                value,
            }));
        }
        let limits = self.allocator.limits;
        let held: [f64; 3] = std::array::from_fn(|k| direct[k].clamp(-limits[k], limits[k]));
        // At a limit as the allocator counts it.
        let saturated = std::array::from_fn(|k| held[k].abs() >= limits[k] * (1.0 - 1e-9));
        let deflections = Deflections::from_array(held);
        let g = &self.vehicle.geometry;
        let eta = [x[idx::ETA], x[idx::ETA + 1], x[idx::ETA + 2]];
        let inc = self.vehicle.elastic.increments(&eta);
        let qbar = at.air.qbar;
        let rigid = rlv_aero::allocation::moments_at(&self.aero, g, &at.aero, &deflections, qbar);
        let rigid = match rigid {
            Ok(m) => m,
            Err(e) => return Some(Err(e.into())),
        };
        let moment = rigid + Self::elastic_moment(g, qbar * g.area_m2, &inc);
        // A later allocation starts from these deflections, with an effectiveness of its own
        // (an age past any reuse).
        actuator.last = Some((deflections, Effectiveness::ZERO, u32::MAX));
        let input = RlvInput {
            moment,
            deflections,
            saturated,
            allocation_error: Vec3::zeros(),
            rate_limited: [false; 3],
        };
        Some(Ok((input, moment)))
    }

    fn derivative_at(
        &self,
        t: f64,
        x: &State,
        at: &RlvPoint,
        input: &RlvInput,
    ) -> Result<State, DynamicsError> {
        let ev = self.evaluate_at(t, x, at, input, false)?;
        self.derivative_from(t, x, &at.angles, &ev)
    }
}
