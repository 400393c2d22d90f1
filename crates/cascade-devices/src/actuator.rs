//! Actuators: a position x that follows a command c through linear dynamics and hard limits,
//! advanced one integration step dt at a time with the command held over the step.
//!
//! # Models
//!
//! The command is first clamped to the position limit, c ← clamp(c, −L, L). Then, with the
//! limits set aside:
//!
//! - [`Dynamics::Ideal`]: x = c.
//! - [`Dynamics::FirstOrder`]: ẋ = ω (c − x), time constant 1/ω.
//! - [`Dynamics::SecondOrder`]: ẍ = ω² (c − x) − 2 ζ ω ẋ.
//!
//! The limits are symmetric: |x| ≤ L (the position limit) and |ẋ| ≤ R (the rate limit);
//! either may be +∞.
//!
//! # What is exact and what is not
//!
//! [`Actuator::discretize`] computes, once, every exponential a step needs; [`Discrete::step`]
//! then costs a few multiplications and comparisons. The one exception is the step of a
//! rate-limited first-order actuator in which the ramp ends: the decay that follows starts at
//! a time that depends on the state, so that step evaluates one exponential.
//!
//! - First order, without limits: the exact solution with the command held,
//!   x₁ = c + (x₀ − c) e^{−ω dt}, whose mean over the step is
//!   c + (x₀ − c)(1 − e^{−ω dt})/(ω dt).
//! - First order, with a rate limit R: also exact. While |c − x| ω > R the position moves at
//!   ±R; once |c − x| = R/ω it decays as above (the rate ω |c − x| is then at most R and
//!   falling). Both phases are solved in closed form, including a switch inside a step:
//!   the ramp lasts t_s = (|c − x₀| − R/ω)/R, then x₁ = c ∓ (R/ω) e^{−ω (dt − t_s)}.
//!   The position limit never acts on a first-order actuator that starts inside it (x moves
//!   monotonically towards the clamped command); x is clamped to ±L all the same. It reaches
//!   a command at the limit when its exponential approach settles (below).
//! - Second order: the linear part is discretized exactly, (x₁ − c, ẋ₁) = Φ (x₀ − c, ẋ₀) with
//!   Φ = e^{A dt}, A = [[0, 1], [−ω², −2ζω]], in closed form for ζ < 1 (cos, sin), ζ > 1 (the
//!   two real exponentials) and ζ = 1 (C = 1, S = dt); near ζ = 1 the closed form is replaced by
//!   the series of cosh and sinh(√q t)/√q in q t², q = ω²(ζ² − 1), which has no
//!   0/0 and agrees with both sides. For ω dt (1 + 2ζ) ≤ 1 (the usual case, dt of 0.1–1 ms)
//!   Φ and its mean are summed as a Taylor series instead, which keeps the digits that the
//!   closed form loses in 1 − Φ₁₁ ≈ ω² dt²/2. The limits are then *approximate*: after the
//!   exact step, the position change is clamped to ±R dt and the rate to ±R (flagging
//!   [`Step::rate_limited`]), and the position to ±L with the rate zeroed if it points
//!   outward (the actuator stops at its hard stop). A limit that acts inside a step without
//!   being violated at its end goes unnoticed.
//! - Settling: an exponential approach stalls in floating point up to about 1/(2λ dt) ulps
//!   short of c, where a step's change rounds away (for the second order, with a residual rate that
//!   never decays). When a first- or second-order step leaves x unchanged while x is within
//!   2ε/(λ dt) of c relative to |c| (λ the slowest decay rate, ε the machine epsilon; at most
//!   2⁻²⁰), x is set to c and the rate to zero: a step's resolution, not an approximation of the
//!   dynamics. This is what lets an actuator commanded beyond its limit end at the limit.
//! - Ideal: x = c exactly; with a finite rate limit, a pure rate limiter that moves x towards
//!   c by at most R dt per step.
//!
//! # The held value
//!
//! A plant integrator that holds the actuator's position over a step should not hold the
//! position at the start of the step: a zero-order hold of a continuous signal lags it by
//! dt/2 on average, which for a fast actuator in a loop is a phase error of ω dt/2 rad at
//! ω. [`Step::held`] is the mean of x over the step instead: exact where no limit acted
//! during the step (for the second-order model, Ψ (x₀ − c, ẋ₀) + c with
//! Ψ = (1/dt) ∫₀^dt e^{A s} ds = A⁻¹(Φ − I)/dt), else the trapezoid mean (x₀ + x₁)/2, which
//! is exact for a ramp.
//!
//! # Non-finite commands
//!
//! [`Discrete::step`] never panics. A NaN command gives a NaN position (and rate); a first- or
//! second-order state then stays NaN until it is reset with [`Discrete::at_rest`] (an ideal
//! actuator follows the next command). The simulator reports non-finite values itself. An
//! infinite command is clamped to a finite position limit; with no position limit, it gives a
//! non-finite position unless a finite rate limit bounds the step.

use crate::{check, DeviceError};

/// Largest relative distance from the command at which a stalled step settles on it.
const SETTLE_MAX: f64 = 1.0 / 1_048_576.0;

/// The relative distance 2ε/(λ dt) below which a step that leaves x unchanged has stalled in
/// rounding, for the slowest decay rate λ.
fn settle_tolerance(slowest_radps: f64, dt: f64) -> f64 {
    (2.0 * f64::EPSILON / (slowest_radps * dt)).min(SETTLE_MAX)
}

/// Linear dynamics of the actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub enum Dynamics {
    /// x = c (clamped to the position limit); with a finite rate limit, a pure rate limiter.
    Ideal,
    /// ẋ = ω (c − x), ω = bandwidth in rad/s (time constant 1/ω).
    FirstOrder {
        /// The bandwidth ω, rad/s: finite and > 0.
        bandwidth_radps: f64,
    },
    /// ẍ = ω² (c − x) − 2 ζ ω ẋ.
    SecondOrder {
        /// The natural frequency ω, rad/s: finite and > 0.
        natural_radps: f64,
        /// The damping ratio ζ: finite and > 0 (1 is critical damping).
        damping: f64,
    },
}

/// Position and rate limits (symmetric, in the actuator's units; +∞ for none).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Limits {
    /// The position limit L: |x| ≤ L. At least 0 (not NaN); +∞ for none.
    pub position: f64,
    /// The rate limit R: |ẋ| ≤ R, per second. Greater than 0 (not NaN); +∞ for none.
    pub rate: f64,
}

impl Limits {
    /// No limits: both infinite.
    pub const NONE: Limits = Limits {
        position: f64::INFINITY,
        rate: f64::INFINITY,
    };
}

/// An actuator: its dynamics and its limits, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    dynamics: Dynamics,
    limits: Limits,
}

impl Actuator {
    /// An actuator, or the parameter that describes none: `"bandwidth"`, `"natural frequency"`
    /// (finite and > 0, rad/s), `"damping"` (finite and > 0), `"position limit"` (≥ 0) or
    /// `"rate limit"` (> 0; both limits may be +∞).
    pub fn new(dynamics: Dynamics, limits: Limits) -> Result<Self, DeviceError> {
        const POSITIVE: &str = "must be finite and > 0";
        match dynamics {
            Dynamics::Ideal => {}
            Dynamics::FirstOrder { bandwidth_radps: w } => {
                check("bandwidth", w, "rad/s", w > 0.0 && w.is_finite(), POSITIVE)?;
            }
            Dynamics::SecondOrder {
                natural_radps: w,
                damping: z,
            } => {
                check(
                    "natural frequency",
                    w,
                    "rad/s",
                    w > 0.0 && w.is_finite(),
                    POSITIVE,
                )?;
                check("damping", z, "(ratio)", z > 0.0 && z.is_finite(), POSITIVE)?;
            }
        }
        let (l, r) = (limits.position, limits.rate);
        check(
            "position limit",
            l,
            "units",
            l >= 0.0,
            "must be ≥ 0 (+inf for none)",
        )?;
        check(
            "rate limit",
            r,
            "units/s",
            r > 0.0,
            "must be > 0 (+inf for none)",
        )?;
        Ok(Self { dynamics, limits })
    }

    /// The dynamics.
    pub fn dynamics(&self) -> Dynamics {
        self.dynamics
    }

    /// The limits.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// The actuator advanced by steps of `dt` seconds (finite and > 0), with every exponential
    /// of the step computed here (see the module docs for the formulas).
    ///
    /// A second-order actuator whose ω² or ζω dt overflows gives an error naming the natural
    /// frequency.
    pub fn discretize(&self, dt: f64) -> Result<Discrete, DeviceError> {
        check(
            "dt",
            dt,
            "s",
            dt > 0.0 && dt.is_finite(),
            "must be finite and > 0",
        )?;
        let rate = self.limits.rate;
        let model = match self.dynamics {
            Dynamics::Ideal => Model::Ideal,
            Dynamics::FirstOrder { bandwidth_radps: w } => {
                let a = w * dt;
                Model::FirstOrder(FirstOrder {
                    omega: w,
                    decay: (-a).exp(),
                    mean: mean_decay(a),
                    ramp_end: rate / w,
                    settle: settle_tolerance(w, dt),
                })
            }
            Dynamics::SecondOrder {
                natural_radps: w,
                damping: z,
            } => {
                let m = second_order(w, z, dt);
                let finite = m.phi.iter().chain(&m.psi).all(|v| v.is_finite());
                check(
                    "natural frequency",
                    w,
                    "rad/s",
                    finite,
                    "gives a non-finite discretization at this dt (lower it or the damping)",
                )?;
                let slowest = if z <= 1.0 {
                    z * w
                } else {
                    w / (z + (z - 1.0).sqrt() * (z + 1.0).sqrt())
                };
                Model::SecondOrder(m, settle_tolerance(slowest, dt))
            }
        };
        Ok(Discrete {
            dt,
            limits: self.limits,
            max_step: rate * dt,
            model,
        })
    }
}

mod discretize;

use discretize::{mean_decay, second_order, SecondOrder};
#[cfg(test)]
use discretize::{second_order_closed, second_order_taylor, TAYLOR_MAX};

/// The precomputed step of each model.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Model {
    Ideal,
    FirstOrder(FirstOrder),
    /// The step matrices and the settling tolerance.
    SecondOrder(SecondOrder, f64),
}

/// The precomputed first-order step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FirstOrder {
    /// ω, rad/s.
    omega: f64,
    /// e^{−ω dt}.
    decay: f64,
    /// (1 − e^{−ω dt})/(ω dt).
    mean: f64,
    /// R/ω: the error below which the rate limit no longer acts.
    ramp_end: f64,
    /// The relative error at which a stalled step settles (see the module docs).
    settle: f64,
}

/// An actuator discretized for one step length: what [`Discrete::step`] needs, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete {
    dt: f64,
    limits: Limits,
    /// R dt, the largest position change in a step.
    max_step: f64,
    model: Model,
}

/// The evolving state of an actuator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorState {
    /// The position x, in the actuator's units.
    pub position: f64,
    /// The rate ẋ, units/s. It is a state of the second-order model only; the others set it to
    /// ẋ at the end of the step (first order) or to the mean rate over the step (ideal).
    pub rate: f64,
}

/// What happened over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The value to hold over the step: the exact mean of x over the step where no limit acted
    /// during it, else the trapezoid mean of the start and end positions.
    pub held: f64,
    /// Whether x is at the position limit at the end of the step.
    pub at_position_limit: bool,
    /// Whether the rate limit acted during the step.
    pub rate_limited: bool,
}

impl Discrete {
    /// The step length, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The limits.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// State at rest at `position` (clamped to the limit).
    pub fn at_rest(&self, position: f64) -> ActuatorState {
        ActuatorState {
            position: self.clamp(position),
            rate: 0.0,
        }
    }

    /// Advances over one step with the command held (the command is first clamped to the
    /// position limit). A NaN command gives a NaN position; see the module docs.
    #[inline]
    pub fn step(&self, state: &mut ActuatorState, command: f64) -> Step {
        let c = self.clamp(command);
        let x0 = state.position;
        let (x1, held, rate_limited) = match self.model {
            Model::Ideal => self.step_ideal(state, c),
            Model::FirstOrder(m) => self.step_first_order(state, c, &m),
            Model::SecondOrder(m, settle) => self.step_second_order(state, c, &m, settle),
        };
        let limit = self.limits.position;
        let (x, held) = if x1.abs() > limit {
            // Only a state set outside the limit, or a second-order overshoot, gets here.
            let x = limit.copysign(x1);
            (x, 0.5 * (x0 + x))
        } else {
            (x1, held)
        };
        if x.abs() >= limit && state.rate * x > 0.0 {
            state.rate = 0.0;
        }
        state.position = x;
        Step {
            held,
            at_position_limit: x.abs() >= limit,
            rate_limited,
        }
    }

    /// Clamps to ±L; NaN stays NaN.
    fn clamp(&self, v: f64) -> f64 {
        let l = self.limits.position;
        v.clamp(-l, l)
    }

    /// x = c, or a move of at most R dt towards it: (x₁, held, rate limited).
    fn step_ideal(&self, state: &mut ActuatorState, c: f64) -> (f64, f64, bool) {
        let x0 = state.position;
        let e = c - x0;
        let (x1, limited) = if e.abs() > self.max_step {
            (x0 + self.max_step.copysign(e), true)
        } else {
            (c, false)
        };
        state.rate = (x1 - x0) / self.dt;
        // A pure rate limiter moves x linearly over the step; without one, x is c throughout.
        let held = if self.max_step.is_finite() {
            0.5 * (x0 + x1)
        } else {
            x1
        };
        (x1, held, limited)
    }

    /// The exact first-order step with its rate limit: (x₁, held, rate limited).
    fn step_first_order(
        &self,
        state: &mut ActuatorState,
        c: f64,
        m: &FirstOrder,
    ) -> (f64, f64, bool) {
        let FirstOrder {
            omega,
            decay,
            mean,
            ramp_end,
            settle,
        } = *m;
        let x0 = state.position;
        let e = c - x0;
        // `!(a > b)` also sends a NaN error down the linear branch, which keeps it NaN.
        if !(e.abs() > ramp_end) {
            let x1 = c - e * decay;
            if x1 == x0 && e.abs() <= settle * c.abs() {
                state.rate = 0.0;
                return (c, c - e * mean, false);
            }
            state.rate = omega * e * decay;
            return (x1, c - e * mean, false);
        }
        let rate = self.limits.rate.copysign(e);
        let ramp = (e.abs() - ramp_end) / self.limits.rate;
        let x1 = if ramp >= self.dt {
            state.rate = rate;
            x0 + rate * self.dt
        } else {
            // The ramp ends inside the step at error R/ω, then decays for dt − t_s.
            let k = (-omega * (self.dt - ramp)).exp();
            state.rate = rate * k;
            c - ramp_end.copysign(e) * k
        };
        (x1, 0.5 * (x0 + x1), true)
    }

    /// The exact second-order step, then the rate clamps: (x₁, held, rate limited).
    fn step_second_order(
        &self,
        state: &mut ActuatorState,
        c: f64,
        m: &SecondOrder,
        settle: f64,
    ) -> (f64, f64, bool) {
        let (x0, v0) = (state.position, state.rate);
        let y0 = x0 - c;
        let [p11, p12, p21, p22] = m.phi;
        let mut x1 = c + (p11 * y0 + p12 * v0);
        let mut v1 = p21 * y0 + p22 * v0;
        if x1 == x0 && y0.abs() <= settle * c.abs() {
            (x1, v1) = (c, 0.0);
        }
        let mut held = c + (m.psi[0] * y0 + m.psi[1] * v0);
        let mut limited = false;
        if (x1 - x0).abs() > self.max_step {
            x1 = x0 + self.max_step.copysign(x1 - x0);
            limited = true;
        }
        if v1.abs() > self.limits.rate {
            v1 = self.limits.rate.copysign(v1);
            limited = true;
        }
        if limited {
            held = 0.5 * (x0 + x1);
        }
        state.rate = v1;
        (x1, held, limited)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Taylor series and the closed form agree where they meet, on both sides of ζ = 1.
    #[test]
    fn taylor_and_closed_form_agree_at_the_switch() {
        for &z in &[0.05, 0.3, 0.7, 0.999_999, 1.0, 1.000_001, 1.5, 2.0, 8.0] {
            let w = 40.0;
            let dt = TAYLOR_MAX / (w * (1.0 + 2.0 * z));
            let (a, b) = (second_order_taylor(w, z, dt), second_order_closed(w, z, dt));
            // Each entry in the scaled state (x − c, ẋ/ω), where all are of order one.
            let scale = [1.0, 1.0 / w, w, 1.0];
            for (i, s) in scale.iter().enumerate() {
                let d = (a.phi[i] - b.phi[i]).abs() / s;
                assert!(d < 1e-14, "ζ = {z}: Φ[{i}] {} vs {}", a.phi[i], b.phi[i]);
            }
            for (i, s) in scale.iter().take(2).enumerate() {
                let d = (a.psi[i] - b.psi[i]).abs() / s;
                assert!(d < 1e-13, "ζ = {z}: Ψ[{i}] {} vs {}", a.psi[i], b.psi[i]);
            }
        }
    }

    /// The series branch near ζ = 1 meets the cos/sin and the real-exponential branches.
    #[test]
    fn near_critical_series_meets_both_sides() {
        let (w, dt) = (10.0_f64, 0.2);
        // |q dt²| = 1 at ζ² = 1 ± 1/(ω dt)²: just inside and just outside the series.
        for &sign in &[-1.0_f64, 1.0] {
            let z_edge = (1.0 + sign / (w * dt * w * dt)).sqrt();
            let inside = second_order_closed(w, z_edge * (1.0 - sign * 1e-12), dt);
            let outside = second_order_closed(w, z_edge * (1.0 + sign * 1e-12), dt);
            let pairs = inside.phi.iter().chain(&inside.psi);
            for (a, b) in pairs.zip(outside.phi.iter().chain(&outside.psi)) {
                assert!((a - b).abs() <= 1e-10 * a.abs(), "ζ ≈ {z_edge}: {a} vs {b}");
            }
        }
    }
}
