//! The three traits that meet at the cascade model (21)–(22).
//!
//! # Calling sequence
//!
//! A simulator (or a flight computer) runs, at every sample k with period `dt`:
//!
//! 1. `y_k = plant.sample(t_k, x_k)`: measurement and model terms at the sample (a simulator
//!    calls `plant.point` once and the `*_at` forms, which share it; see [`Plant`]);
//! 2. `d̂_k = observer.correct(&mut obs, &y_k, dt)`: the estimate available now;
//! 3. `out_k = controller.step(&mut ctl, &y_k, &r_k, &d̂_k, dt)`: the input u_k;
//! 4. `observer.predict(&mut obs, &y_k, &out_k.u, dt)`: advance the observer to t_{k+1};
//! 5. `input = plant.actuate(t_k, &x_k, &out_k.u, previous)`, held constant (zero-order hold) while
//!    `plant.derivative` is integrated from t_k to t_{k+1} with a fixed step.
//!
//! The blocks never see the plant's state type; they see only [`CascadeSample`].

use core::ops::{Add, Mul};

use crate::{BlockError, CascadeSample, ControlOutput, DisturbanceEstimate, Reference, Vec3};

/// A continuous-time plant with a cascade structure (21)–(22).
///
/// At a sample the simulator calls [`Plant::point`] once and passes the result to
/// [`Plant::sample_at`], [`Plant::actuate_at`] and [`Plant::derivative_at`] (the first
/// integration stage, at the same state), so that what they have in common is evaluated once.
/// [`Plant::sample`] and [`Plant::actuate`] do both steps for callers that need one of them.
pub trait Plant {
    /// The continuous state, integrated with a fixed step. Derivatives have the same type.
    type State: Copy + Add<Output = Self::State> + Mul<f64, Output = Self::State>;
    /// What is held constant over one sample (for the RLV: the commanded moment and the
    /// surface deflections chosen for it).
    type Input: Copy;
    /// What the plant evaluates once at a sampled state and reuses there (for the RLV:
    /// the state's sines and cosines, the air data and the deflection-independent aerodynamic
    /// terms). A plant with nothing to share uses `()`.
    type Point: Copy;
    /// Why an evaluation failed: the state left the model's valid domain, or a value was not
    /// finite. Errors name the quantity and what to change.
    type Error: std::error::Error + Send + Sync + 'static;

    /// The state derivative ẋ = f(t, x, input), in the plant's units per second.
    fn derivative(
        &self,
        t: f64,
        x: &Self::State,
        input: &Self::Input,
    ) -> Result<Self::State, Self::Error>;

    /// The state-only quantities at (t, x) that the sample, the actuation and the first
    /// integration stage share. Fails when x is outside the model's domain.
    fn point(&self, t: f64, x: &Self::State) -> Result<Self::Point, Self::Error>;

    /// What the sampled blocks see at a sample: Ω, w and the known terms of Eqs. (21)–(25);
    /// `at` is [`Plant::point`] at the same (t, x).
    fn sample_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
    ) -> Result<CascadeSample, Self::Error>;

    /// Turns the controller's input u into what the plant holds over the next sample
    /// (for the RLV, control allocation from moments to surface deflections). `previous` is
    /// the input held over the last sample, if any (a warm start for iterative allocation);
    /// `at` is [`Plant::point`] at the same (t, x).
    fn actuate_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
        u: &Vec3,
        previous: Option<&Self::Input>,
    ) -> Result<Self::Input, Self::Error>;

    /// The derivative at the sampled state itself, reusing `at` ([`Plant::point`] at the same
    /// (t, x)). It must equal [`Plant::derivative`] there, which is the default.
    fn derivative_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
        input: &Self::Input,
    ) -> Result<Self::State, Self::Error> {
        let _ = at;
        self.derivative(t, x, input)
    }

    /// [`Plant::sample_at`] with the point evaluated here.
    fn sample(&self, t: f64, x: &Self::State) -> Result<CascadeSample, Self::Error> {
        self.sample_at(t, x, &self.point(t, x)?)
    }

    /// [`Plant::actuate_at`] with the point evaluated here.
    fn actuate(
        &self,
        t: f64,
        x: &Self::State,
        u: &Vec3,
        previous: Option<&Self::Input>,
    ) -> Result<Self::Input, Self::Error> {
        self.actuate_at(t, x, &self.point(t, x)?, u, previous)
    }

    /// The (Ω, w) components of a state, or of a state derivative (Ω̇, ẇ).
    fn cascade_part(&self, x: &Self::State) -> (Vec3, Vec3);
}

/// A disturbance observer for both loops of the cascade, run as a sampled block.
///
/// The contract: `init` is called once, with the first sample; then at every sample
/// `correct` (which may use the new measurement) followed, once the input is known, by
/// `predict`. Estimates are in the units of Ω̇ and ẇ. Observers do not fail: a non-finite
/// measurement produces a non-finite estimate, which the controller reports.
pub trait Observer {
    /// The observer's evolving state, owned by the caller.
    type State: Clone;

    /// The state after the first measurement (the paper's Z(0) = measured state, A(0) = 0).
    fn init(&self, y: &CascadeSample) -> Self::State;

    /// Uses the measurement at this sample and returns the estimate to hold until the next.
    fn correct(&self, state: &mut Self::State, y: &CascadeSample, dt: f64) -> DisturbanceEstimate;

    /// Advances the observer over one sample with the input `u` held.
    fn predict(&self, state: &mut Self::State, y: &CascadeSample, u: &Vec3, dt: f64);
}

/// A cascade attitude controller, run as a sampled block.
///
/// `init` is called once with the first sample (it may, for instance, start a command filter
/// at the first virtual command); `step` is called at every sample, including the first, and
/// returns the input to hold until the next sample. An error means the law cannot be
/// evaluated at this sample (a singular matrix, a non-finite value); the caller stops there.
pub trait Controller {
    /// The controller's evolving state (integrators, filters), owned by the caller.
    type State: Clone;

    /// The state at the first sample.
    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Self::State, BlockError>;

    /// Computes the input at this sample and advances the internal states by `dt`.
    fn step(
        &self,
        state: &mut Self::State,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError>;
}

/// The observer that estimates nothing: d̂ = 0 for both loops (for controllers, such as the
/// conventional SMC, that run without a disturbance observer).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    type State = ();
    fn init(&self, _y: &CascadeSample) {}
    fn correct(&self, _s: &mut (), _y: &CascadeSample, _dt: f64) -> DisturbanceEstimate {
        DisturbanceEstimate::ZERO
    }
    fn predict(&self, _s: &mut (), _y: &CascadeSample, _u: &Vec3, _dt: f64) {}
}

/// A filter that turns a sampled command into a smooth reference and its derivative
/// (the inner loop's ψ_w1 and ψ̇_w1 of Eq. (51), or any substitute).
///
/// Contract: `init` once with the first command; then `step` at every sample with the current
/// command v_k. It returns (ψ_k, ψ̇_k) and advances the state to the next sample, holding v_k.
/// ψ̇_k is the rate at which ψ moves over the coming sample, so ψ_{k+1} = ψ_k + h ψ̇_k exactly:
/// the derivative is the filter's own, never a numerical difference of the command.
pub trait CommandFilter {
    /// The filter's evolving state.
    type State: Clone;

    /// The state at the first sample, starting the output at `psi0`.
    fn init(&self, psi0: &Vec3) -> Self::State;

    /// Output and derivative at this sample; advances by `dt` with the command held.
    fn step(&self, state: &mut Self::State, command: &Vec3, dt: f64) -> (Vec3, Vec3);

    /// The output ψ_k that `step` will return from `state`, when it depends on the state only
    /// (not on the current command): then a controller can start on the inner loop before the
    /// outer loop has produced the command. `None` (the default) when it is not known in
    /// advance; a filter that answers `Some` must return exactly that ψ from `step`.
    fn output(&self, state: &Self::State) -> Option<Vec3> {
        let _ = state;
        None
    }
}
