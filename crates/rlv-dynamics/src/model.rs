//! The aeroservoelastic RLV model: translational Eqs. (3)–(8), rotational Eqs. (12)–(17),
//! elastic Eq. (1), and the control-oriented terms (21)–(25).

use cascade_core::{CascadeSample, CascadeTerms, Mat3, Plant, SharedPoint, Vec3};
use rlv_aero::allocation::{Allocator, Effectiveness};
use rlv_aero::atmosphere::Atmosphere;
use rlv_aero::elastic::ElasticIncrements;
use rlv_aero::{AeroData, AeroPoint, Coefficients, Deflections, FlightCondition, Geometry, Want};

use crate::state::{self, idx, State};
use crate::{DynamicsError, Vehicle};

mod builder;
mod trig;
use builder::perturbed_inertia;
pub use builder::{RlvPlantBuilder, PERTURBATION_SCALE_RANGE};
use trig::sin_cos;

/// Earth model. Defaults: WGS-84 radius and μ, no rotation (the paper's Ω_e = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Earth {
    /// Gravitational parameter μ_e, m³/s².
    pub mu: f64,
    /// Reference radius R_e, m (r_e = R_e + h).
    pub radius: f64,
    /// Rotation rate Ω_e, rad/s (0 in the paper; 7.292 115e-5 for the real Earth).
    pub rotation: f64,
}

impl Default for Earth {
    fn default() -> Self {
        Self {
            mu: 3.986_004_418e14,
            radius: 6_378_137.0,
            rotation: 0.0,
        }
    }
}

/// How the Mach number is formed (paper notes, item 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedOfSound {
    /// The atmosphere's local value √(γRT).
    Local,
    /// A constant nominal v_c, m/s (the paper's Ma = v/v_c).
    Constant(f64),
}

/// How the commanded moment reaches the vehicle (paper notes, item 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actuation {
    /// The commanded moment is applied as such (plus the elastic moment increments);
    /// deflections are allocated only to drive the elastic modes and the force increments.
    Paper,
    /// Deflections are allocated within limits and the moment applied is the one the aero
    /// model produces at those deflections.
    Surfaces,
}

/// The disturbances and uncertainties the *true* plant carries and the model terms do not.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbations {
    /// d_Ω = fraction · F_Ω added to the attitude kinematics (the paper's ±10 %).
    pub f_omega_fraction: f64,
    /// Amplitude of the paper's d_w of Section 4.1, N·m (10⁶ ft·lbf = 1.355 818e6 N·m); the
    /// rate disturbance is amplitude · [(1 + sin(πt/100) + sin(πt/125))/Ixx, …] in rad/s².
    pub d_w_amplitude: f64,
    /// Multiplicative error of the true inertia (ΔI = (scale − 1) I, element-wise).
    pub inertia_scale: [f64; 3],
    /// Multiplicative error of the true coefficients [C_L, C_D, C_Y, C_l, C_m, C_n].
    pub aero_scale: [f64; 6],
    /// Multiplicative error of the true mass, in Eqs. (6)–(8) and the true F_Ω of Eq. (25)
    /// (the model terms keep the vehicle's mass).
    pub mass_scale: f64,
    /// Time shift t₀ of d_w, s: the plant carries d_w(t + t₀). d_w is periodic in 1000 s (the
    /// least common multiple of the 200 s and 250 s periods of its sines), so t₀ in
    /// [0, 1000] reaches every phase; 0 is the paper's.
    pub d_w_time_shift: f64,
}

impl Perturbations {
    /// No disturbance and no uncertainty: the true plant equals the model.
    pub const NONE: Perturbations = Perturbations {
        f_omega_fraction: 0.0,
        d_w_amplitude: 0.0,
        inertia_scale: [1.0; 3],
        aero_scale: [1.0; 6],
        mass_scale: 1.0,
        d_w_time_shift: 0.0,
    };

    /// d_w of the paper's Section 4.1 is periodic in this time, s (the range of
    /// [`Perturbations::d_w_time_shift`] is [0, this]).
    pub const D_W_PERIOD: f64 = 1000.0;

    /// 10⁶ ft·lbf in N·m.
    pub const PAPER_D_W_AMPLITUDE: f64 = 1.0e6 * 1.355_817_9;
}

/// What the plant holds over one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RlvInput {
    /// The commanded moment u = [L̄, M̄, N̄], N·m.
    pub moment: Vec3,
    /// Deflections allocated for it, rad.
    pub deflections: Deflections,
    /// Which surfaces are at a limit.
    pub saturated: [bool; 3],
    /// Commanded minus rigid aerodynamic moment at the allocated deflections, N·m.
    pub allocation_error: Vec3,
    /// Which surfaces' actuators were at their rate limit over the integration step this input
    /// is held for ([`crate::actuators`]; always false without actuator dynamics). A record
    /// holds the sample's first step.
    pub rate_limited: [bool; 3],
}

impl RlvInput {
    /// Zero moment, zero deflections.
    pub const ZERO: RlvInput = RlvInput {
        moment: Vec3::new(0.0, 0.0, 0.0),
        deflections: Deflections {
            aileron: 0.0,
            flap: 0.0,
            tail: 0.0,
        },
        saturated: [false; 3],
        allocation_error: Vec3::new(0.0, 0.0, 0.0),
        rate_limited: [false; 3],
    };
}

/// What the allocation remembers from one sample to the next ([`Plant::Actuator`]): the last
/// deflections (the warm start) and the control effectiveness it used, with its inverse and how
/// many allocations ago it was computed (for [`Allocator::jacobian_every`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RlvActuator {
    last: Option<(Deflections, Effectiveness, u32)>,
    devices: Option<crate::actuators::DeviceStates>,
}

impl RlvActuator {
    /// The deflections of the last allocation, if there was one.
    pub fn last_deflections(&self) -> Option<Deflections> {
        self.last.map(|(d, _, _)| d)
    }
}

/// Air data at a state: what the aero model needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// Density, kg/m³.
    pub density: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure q̄ = ½ρv², Pa.
    pub qbar: f64,
}

/// Everything the model computes on the way to a derivative, for logs and examples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Air data.
    pub air: AirData,
    /// Lift, drag, side force L, D, Y (Eqs. (9)–(11)), N, including elastic increments.
    pub forces: Vec3,
    /// The moment applied to the rigid body, N·m.
    pub moment: Vec3,
    /// The elastic generalized forces N_i of Eq. (2).
    pub generalized_forces: [f64; 3],
    /// F_Ω of Eq. (25) with the true forces.
    pub f_omega: Vec3,
    /// True if an aero table was queried outside its grid.
    pub aero_out_of_range: bool,
}

/// Sines and cosines of the state's angles, computed once per evaluation (inline for the
/// angles within ±π/4 of a normal flight, see `trig.rs`).
#[derive(Debug, Clone, Copy)]
struct Angles {
    gamma: (f64, f64),
    chi: (f64, f64),
    lat: (f64, f64),
    mu: (f64, f64),
    alpha: (f64, f64),
    beta: (f64, f64),
}

impl Angles {
    #[inline]
    fn of(x: &State) -> Self {
        Self {
            gamma: sin_cos(x[idx::GAMMA]),
            chi: sin_cos(x[idx::CHI]),
            lat: sin_cos(x[idx::LAT]),
            mu: sin_cos(x[idx::MU]),
            alpha: sin_cos(x[idx::ALPHA]),
            beta: sin_cos(x[idx::BETA]),
        }
    }
}

/// What the RLV plant evaluates once at a sampled state ([`SharedPoint::point`]): the state's sines
/// and cosines, the air data and the deflection-independent aerodynamic terms, shared by the
/// model terms of the sample, the allocation and the first RK4 stage.
#[derive(Debug, Clone, Copy)]
pub struct RlvPoint {
    angles: Angles,
    air: AirData,
    aero: AeroPoint,
}

/// The aeroservoelastic RLV as a [`Plant`].
///
/// Built by [`RlvPlant::builder`] (or [`RlvPlant::new`] for the paper's defaults) and read
/// through getters: the fields are private so that the inverses kept with the inertia can never
/// disagree with the vehicle and the perturbations they come from.
#[derive(Debug, Clone)]
pub struct RlvPlant {
    /// The nominal vehicle (what the model terms use).
    vehicle: Vehicle,
    /// Aerodynamic data.
    aero: AeroData,
    /// Atmosphere.
    atmosphere: Atmosphere,
    /// Speed of sound for the Mach number.
    speed_of_sound: SpeedOfSound,
    /// Earth.
    earth: Earth,
    /// Actuation mode.
    actuation: Actuation,
    /// Allocator from moments to deflections.
    allocator: Allocator,
    /// True-plant perturbations.
    perturbations: Perturbations,
    /// The true inertia (nominal with `perturbations.inertia_scale` applied) and its inverse.
    inertia_true: Mat3,
    inertia_true_inv: Mat3,
    /// The inverse of the nominal inertia, F_w of Eq. (25).
    inertia_inv: Mat3,
    /// Actuator dynamics (none by default).
    actuators: crate::actuators::Actuators,
}

impl RlvPlant {
    /// A builder with the paper's defaults (see [`RlvPlantBuilder`]).
    pub fn builder(vehicle: Vehicle, aero: AeroData) -> RlvPlantBuilder {
        RlvPlantBuilder::new(vehicle, aero)
    }

    /// A plant with the paper's defaults: US 1976 atmosphere with local speed of sound,
    /// non-rotating Earth, paper actuation, ±(vehicle limit) allocation, no perturbations.
    ///
    /// Fails with [`DynamicsError::SingularInertia`] if the vehicle's inertia cannot be
    /// inverted (a [`Vehicle`] read from a file never has one).
    pub fn new(vehicle: Vehicle, aero: AeroData) -> Result<Self, DynamicsError> {
        Self::builder(vehicle, aero).build()
    }

    /// Sets the perturbations and recomputes the true inertia from them. On error the plant is
    /// left unchanged.
    pub fn set_perturbations(&mut self, p: Perturbations) -> Result<(), DynamicsError> {
        let (inertia_true, inertia_true_inv) = perturbed_inertia(&self.vehicle.inertia, &p)?;
        self.perturbations = p;
        self.inertia_true = inertia_true;
        self.inertia_true_inv = inertia_true_inv;
        Ok(())
    }

    /// The actuator dynamics.
    pub fn actuators(&self) -> &crate::actuators::Actuators {
        &self.actuators
    }

    /// The nominal vehicle (what the model terms use).
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The aerodynamic data.
    pub fn aero(&self) -> &AeroData {
        &self.aero
    }

    /// The atmosphere.
    pub fn atmosphere(&self) -> &Atmosphere {
        &self.atmosphere
    }

    /// How the Mach number is formed.
    pub fn speed_of_sound(&self) -> SpeedOfSound {
        self.speed_of_sound
    }

    /// The Earth model.
    pub fn earth(&self) -> &Earth {
        &self.earth
    }

    /// How the commanded moment reaches the vehicle.
    pub fn actuation(&self) -> Actuation {
        self.actuation
    }

    /// The allocator from moments to deflections.
    pub fn allocator(&self) -> &Allocator {
        &self.allocator
    }

    /// The true-plant perturbations.
    pub fn perturbations(&self) -> &Perturbations {
        &self.perturbations
    }

    /// The true inertia (nominal with the perturbation applied), kg·m².
    pub fn true_inertia(&self) -> &Mat3 {
        &self.inertia_true
    }

    /// Air data at altitude `h` and speed `v`.
    pub fn air_data(&self, h: f64, v: f64) -> Result<AirData, DynamicsError> {
        let air = self.atmosphere.air(h)?;
        let a = match self.speed_of_sound {
            SpeedOfSound::Local => air.speed_of_sound,
            SpeedOfSound::Constant(c) => c,
        };
        Ok(AirData {
            density: air.density,
            mach: v / a,
            qbar: 0.5 * air.density * v * v,
        })
    }

    fn flight_condition(x: &State, mach: f64) -> FlightCondition {
        FlightCondition {
            mach,
            speed: x[idx::V],
            alpha: x[idx::ALPHA],
            beta: x[idx::BETA],
            rates: [x[idx::P], x[idx::Q], x[idx::R]],
        }
    }

    /// Evaluates forces, moments and generalized forces at a state and input.
    ///
    /// With `nominal` the perturbation scales are not applied (the model the controller knows).
    pub fn evaluate(
        &self,
        t: f64,
        x: &State,
        input: &RlvInput,
        nominal: bool,
    ) -> Result<Evaluation, DynamicsError> {
        let _ = t;
        self.evaluate_with(x, input, nominal, &Angles::of(x))
    }

    /// [`RlvPlant::evaluate`] with the state's sines and cosines already computed.
    #[inline]
    fn evaluate_with(
        &self,
        x: &State,
        input: &RlvInput,
        nominal: bool,
        angles: &Angles,
    ) -> Result<Evaluation, DynamicsError> {
        state::check(x)?;
        let air = self.air_data(x[idx::H], x[idx::V])?;
        let fc = Self::flight_condition(x, air.mach);
        let c = self
            .aero
            .evaluate(&self.vehicle.geometry, &fc, &input.deflections, self.want())?;
        Ok(self.evaluation_from(x, input, nominal, angles, air, &c))
    }

    /// [`RlvPlant::evaluate`] at the state of a [`RlvPoint`] (already checked).
    #[inline]
    fn evaluate_at(
        &self,
        x: &State,
        at: &RlvPoint,
        input: &RlvInput,
        nominal: bool,
    ) -> Result<Evaluation, DynamicsError> {
        let c = self.aero.evaluate_at(
            &self.vehicle.geometry,
            &at.aero,
            &input.deflections,
            self.want(),
        )?;
        Ok(self.evaluation_from(x, input, nominal, &at.angles, at.air, &c))
    }

    /// The moment of the Remark 1 elastic increments at q̄S = `qs`, N·m.
    #[inline]
    fn elastic_moment(g: &Geometry, qs: f64, inc: &ElasticIncrements) -> Vec3 {
        Vec3::new(qs * g.span_m * inc.roll, qs * g.chord_m * inc.pitch, 0.0)
    }

    /// The coefficients the derivative needs: paper actuation applies the commanded moment,
    /// so the moment coefficients are not evaluated.
    fn want(&self) -> Want {
        match self.actuation {
            Actuation::Paper => Want::Forces,
            Actuation::Surfaces => Want::All,
        }
    }

    /// Forces, moments and generalized forces from the coefficients at a state.
    #[inline]
    fn evaluation_from(
        &self,
        x: &State,
        input: &RlvInput,
        nominal: bool,
        angles: &Angles,
        air: AirData,
        c: &Coefficients,
    ) -> Evaluation {
        let g = &self.vehicle.geometry;
        let eta = [x[idx::ETA], x[idx::ETA + 1], x[idx::ETA + 2]];
        let inc = self.vehicle.elastic.increments(&eta);
        let s = if nominal {
            [1.0; 6]
        } else {
            self.perturbations.aero_scale
        };
        let qs = air.qbar * g.area_m2;
        let forces = Vec3::new(
            qs * s[0] * (c.lift + inc.lift),
            qs * s[1] * (c.drag + inc.drag),
            qs * s[2] * c.side,
        );
        let elastic_moment = Self::elastic_moment(g, qs, &inc);
        let moment = match self.actuation {
            Actuation::Paper => input.moment + elastic_moment,
            Actuation::Surfaces => {
                Vec3::new(
                    qs * g.span_m * s[3] * c.roll,
                    qs * g.chord_m * s[4] * c.pitch,
                    qs * g.span_m * s[5] * c.yaw,
                ) + elastic_moment
            }
        };
        let generalized_forces = self.vehicle.elastic.generalized_forces(
            g,
            air.qbar,
            x[idx::ALPHA],
            &input.deflections,
            &eta,
        );
        Evaluation {
            air,
            forces,
            moment,
            generalized_forces,
            f_omega: self.f_omega_with(x, &forces, angles, self.mass(nominal)),
            aero_out_of_range: c.out_of_range,
        }
    }

    /// Nominal lift and side force (with elastic increments) at a point, N; drag is not needed
    /// by the model terms and is left at 0.
    #[inline]
    fn nominal_forces(
        &self,
        x: &State,
        at: &RlvPoint,
        deflections: &Deflections,
    ) -> Result<Vec3, DynamicsError> {
        let g = &self.vehicle.geometry;
        let c = self
            .aero
            .evaluate_at(g, &at.aero, deflections, Want::LiftAndSide)?;
        let inc = self
            .vehicle
            .elastic
            .increments(&[x[idx::ETA], x[idx::ETA + 1], x[idx::ETA + 2]]);
        let qs = at.air.qbar * g.area_m2;
        Ok(Vec3::new(qs * (c.lift + inc.lift), 0.0, qs * c.side))
    }

    /// The state-only quantities at `x` shared by the sample, the allocation and the first
    /// integration stage ([`SharedPoint::point`]).
    fn point_at(&self, x: &State) -> Result<RlvPoint, DynamicsError> {
        state::check(x)?;
        let air = self.air_data(x[idx::H], x[idx::V])?;
        let aero = self.aero.point(&Self::flight_condition(x, air.mach))?;
        Ok(RlvPoint {
            angles: Angles::of(x),
            air,
            aero,
        })
    }

    fn gravity(&self, h: f64) -> (f64, f64) {
        let r = self.earth.radius + h;
        (self.earth.mu / (r * r), r)
    }

    /// F_Ω of Eq. (25) at state `x` with forces [L, D, Y], rad/s.
    pub fn f_omega(&self, x: &State, forces: &Vec3) -> Vec3 {
        self.f_omega_with(x, forces, &Angles::of(x), self.vehicle.mass)
    }

    /// The mass of the model (`nominal`) or of the true plant (with `mass_scale`), kg.
    #[inline]
    fn mass(&self, nominal: bool) -> f64 {
        if nominal {
            self.vehicle.mass
        } else {
            self.vehicle.mass * self.perturbations.mass_scale
        }
    }

    fn f_omega_with(&self, x: &State, forces: &Vec3, a: &Angles, m: f64) -> Vec3 {
        let (g, _) = self.gravity(x[idx::H]);
        let v = x[idx::V];
        let (l, y) = (forces[0], forces[2]);
        let (cg, tg) = (a.gamma.1, a.gamma.0 / a.gamma.1);
        let (sm, cm) = a.mu;
        let (cb, tb) = (a.beta.1, a.beta.0 / a.beta.1);
        let mg = m * g;
        Vec3::new(
            (mg * cg * cm - l) / (m * v * cb),
            (mg * cg * sm + y) / (m * v),
            (-mg * cg * cm * tb + l * (tb + tg * sm) + y * tg * cm * cb) / (m * v),
        )
    }

    /// The rate disturbance d_w(t + t₀) of the paper's Section 4.1, rad/s², with the given
    /// amplitude (N·m) over the nominal diagonal inertia and the time shift t₀ of
    /// [`Perturbations::d_w_time_shift`] (0 in the paper).
    pub fn paper_d_w(&self, t: f64) -> Vec3 {
        let a = self.perturbations.d_w_amplitude;
        if a == 0.0 {
            return Vec3::zeros();
        }
        let t = t + self.perturbations.d_w_time_shift;
        // sin and cos of πt/100 = 5θ and πt/125 = 4θ with θ = πt/500, from one sincos:
        // (cos θ + i sin θ)^4 and ^5.
        let (s1, c1) = sin_cos(core::f64::consts::PI * t / 500.0);
        let (c2, s2) = (c1 * c1 - s1 * s1, 2.0 * s1 * c1);
        let (c125, s125) = (c2 * c2 - s2 * s2, 2.0 * s2 * c2);
        let (c100, s100) = (c125 * c1 - s125 * s1, s125 * c1 + c125 * s1);
        let i = &self.vehicle.inertia;
        Vec3::new(
            a * (1.0 + s100 + s125) / i[(0, 0)],
            a * (1.0 + s100 + c125) / i[(1, 1)],
            a * (1.0 + c100 + s125) / i[(2, 2)],
        )
    }

    /// The derivative with its intermediate evaluation.
    #[inline]
    pub fn derivative_with(
        &self,
        t: f64,
        x: &State,
        input: &RlvInput,
    ) -> Result<(State, Evaluation), DynamicsError> {
        let angles = Angles::of(x);
        let ev = self.evaluate_with(x, input, false, &angles)?;
        Ok((self.derivative_from(t, x, &angles, &ev)?, ev))
    }

    /// The derivative from the evaluation at a state.
    #[inline]
    fn derivative_from(
        &self,
        t: f64,
        x: &State,
        angles: &Angles,
        ev: &Evaluation,
    ) -> Result<State, DynamicsError> {
        let mut dx = State::zeros();
        self.translational(x, &ev.forces, angles, &mut dx);
        let w = Vec3::new(x[idx::P], x[idx::Q], x[idx::R]);
        let omega_dot = g_omega_from(angles.alpha, angles.beta) * w
            + ev.f_omega * (1.0 + self.perturbations.f_omega_fraction);
        let w_dot = self.inertia_true_inv * (ev.moment - w.cross(&(self.inertia_true * w)))
            + self.paper_d_w(t);
        for k in 0..3 {
            dx[idx::ALPHA + k] = omega_dot[k];
            dx[idx::P + k] = w_dot[k];
            let (mode, eta, eta_dot) =
                (self.vehicle.modes[k], x[idx::ETA + k], x[idx::ETA_DOT + k]);
            // Eq. (1): η̈ + 2ξωη̇ + ω²η = N.
            dx[idx::ETA + k] = eta_dot;
            dx[idx::ETA_DOT + k] = ev.generalized_forces[k]
                - 2.0 * mode.damping * mode.frequency * eta_dot
                - mode.frequency * mode.frequency * eta;
        }
        // One sum finds a NaN or an infinity anywhere (a sum of finite values that overflows
        // is searched and passes).
        if !dx.sum().is_finite() {
            if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
                return Err(DynamicsError::NonFinite {
                    quantity: state::NAMES[i],
                    value: dx[i],
                });
            }
        }
        Ok(dx)
    }

    /// Eqs. (3)–(8), with latitude used consistently (paper notes, item 1) and the Earth-rotation
    /// terms kept (zero by default).
    fn translational(&self, x: &State, forces: &Vec3, a: &Angles, dx: &mut State) {
        let (h, v) = (x[idx::H], x[idx::V]);
        let (g, r) = self.gravity(h);
        let (m, we) = (self.mass(false), self.earth.rotation);
        let (l, d, y) = (forces[0], forces[1], forces[2]);
        let ((sg, cg), (sc, cc), (sl, cl), (sm, cm)) = (a.gamma, a.chi, a.lat, a.mu);
        dx[idx::H] = v * sg; // (3)
        dx[idx::LON] = v * cg * sc / (r * cl); // (4)
        dx[idx::LAT] = v * cg * cc / r; // (5)
        dx[idx::V] = -d / m - g * sg + we * we * r * cl * (sg * cl - cg * sl * cc); // (6)
        dx[idx::CHI] = (l * sm + y * cm) / (m * v * cg) + v / r * cg * sc * sl / cl // (7)
            - 2.0 * we * (sg / cg * cl * cc - sl)
            + we * we * r / (v * cg) * sl * cl * sc;
        dx[idx::GAMMA] = (l * cm - y * sm) / (m * v) - (g / v - v / r) * cg // (8)
            + 2.0 * we * cl * sc
            + we * we * r / v * cl * (cg * cl + sg * sl * cc);
    }

    /// The control-oriented terms (21)–(25) at a state, from the nominal model, with the
    /// given deflections in the lift and side force (the sampled plant uses zero deflections:
    /// the deflection-dependent forces are part of d_Ω).
    pub fn terms_with(
        &self,
        x: &State,
        deflections: &Deflections,
    ) -> Result<CascadeTerms, DynamicsError> {
        self.terms_at(x, &self.point_at(x)?, deflections)
    }

    #[inline]
    fn terms_at(
        &self,
        x: &State,
        at: &RlvPoint,
        deflections: &Deflections,
    ) -> Result<CascadeTerms, DynamicsError> {
        let forces = self.nominal_forces(x, at, deflections)?;
        let w = Vec3::new(x[idx::P], x[idx::Q], x[idx::R]);
        Ok(CascadeTerms {
            g_omega: g_omega_from(at.angles.alpha, at.angles.beta),
            f_omega: self.f_omega_with(x, &forces, &at.angles, self.vehicle.mass),
            g_w: -self.inertia_inv * cross_matrix(&w) * self.vehicle.inertia,
            f_w: self.inertia_inv,
        })
    }
}

/// G_Ω of Eq. (23). Its determinant is −sec β, so it is invertible for |β| < 90°.
pub fn g_omega(alpha: f64, beta: f64) -> Mat3 {
    g_omega_from(sin_cos(alpha), sin_cos(beta))
}

/// G_Ω from (sin α, cos α) and (sin β, cos β).
fn g_omega_from((sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> Mat3 {
    let (tb, sec) = (sb / cb, 1.0 / cb);
    Mat3::new(
        -ca * tb,
        1.0,
        -sa * tb, //
        sa,
        0.0,
        -ca, //
        ca * sec,
        0.0,
        sa * sec,
    )
}

/// M of Eq. (24): the cross-product matrix, M v = w × v.
pub fn cross_matrix(w: &Vec3) -> Mat3 {
    Mat3::new(0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0)
}

impl Plant for RlvPlant {
    type State = State;
    type Input = RlvInput;
    type Actuator = RlvActuator;
    type Error = DynamicsError;

    fn derivative(&self, t: f64, x: &State, input: &RlvInput) -> Result<State, DynamicsError> {
        let angles = Angles::of(x);
        let ev = self.evaluate_with(x, input, false, &angles)?;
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

    fn derivative_at(
        &self,
        t: f64,
        x: &State,
        at: &RlvPoint,
        input: &RlvInput,
    ) -> Result<State, DynamicsError> {
        let ev = self.evaluate_at(x, at, input, false)?;
        self.derivative_from(t, x, &at.angles, &ev)
    }
}
