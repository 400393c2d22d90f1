//! The traits that meet at the cascade model (21)–(22): [`Plant`], [`Observer`],
//! [`Controller`] and [`CommandFilter`], and the two optional capabilities [`SharedPoint`]
//! (a plant's fast path) and [`OutputAhead`] (a filter's output known before its command); and
//! the sensing stage [`Sensing`] between the plant and the blocks.
//!
//! # Calling sequence
//!
//! A simulator (or a flight computer) runs, at every sample k with period `dt`:
//!
//! 0. `x̂_k = sensing.measure(&plant, &mut mem, t_k, &x_k)`: the state the flight computer
//!    knows ([`Sensing`]; the true state x_k itself with [`ExactSensing`]);
//! 1. `y_k = plant.sample(t_k, &x̂_k)`: measurement and model terms at the sample;
//! 2. `d̂_k = observer.correct(&mut obs, &y_k, dt)`: the estimate available now;
//! 3. `out_k = controller.step(&mut ctl, &y_k, &r_k, &d̂_k, dt)`: the input u_k;
//! 4. `input = plant.actuate(t_k, &x̂_k, &u_k, &mut act)`, with u_k the input actually applied
//!    (out_k.u, or an earlier one after a computation delay; for a direct command,
//!    `plant.actuate_direct`, which also says the u it amounts to), held constant (zero-order
//!    hold) while `plant.derivative` is integrated from the true x_k to x_{k+1} with a fixed
//!    step; before each step, `plant.step_input(&input, &mut act, dt)` gives what that step
//!    holds (the same input, unless the plant models actuator dynamics);
//! 5. `observer.predict(&mut obs, &y_k, &u_k, dt)`: advance the observer to t_{k+1}, with the
//!    applied u_k.
//!
//! A plant that implements [`SharedPoint`] evaluates once, at step 1, what steps 1 and 5 and the
//! first integration stage have in common (where x̂_k differs from x_k, once at each: steps 1 and
//! 5 share the point of x̂_k, the first stage has that of x_k). The blocks never see the plant's state type; they
//! see only [`CascadeSample`].

use core::ops::{Add, Mul};

use crate::{BlockError, CascadeSample, ControlOutput, DisturbanceEstimate, Reference, Vec3};

/// A continuous-time plant with a cascade structure (21)–(22): what a person bringing their own
/// plant implements.
///
/// The four methods are the plant's whole contract. A simulator that wants to share work
/// between them at a sample uses the optional extension [`SharedPoint`]; a plant without one
/// is wrapped in [`Unshared`], which bridges to it.
pub trait Plant {
    /// The continuous state, integrated with a fixed step. Derivatives have the same type.
    type State: Copy + Add<Output = Self::State> + Mul<f64, Output = Self::State>;
    /// What is held constant over one sample (for the RLV: the commanded moment and the
    /// surface deflections chosen for it).
    type Input: Copy;
    /// What the actuation remembers from one sample to the next, owned by the caller (for the
    /// RLV: the last deflections, the warm start of the allocation, and the control
    /// effectiveness kept between re-linearizations). A plant with no memory uses `()`.
    type Actuator: Clone + Default;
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

    /// What the sampled blocks see at a sample: Ω, w and the known terms of Eqs. (21)–(25).
    /// Fails when x is outside the model's domain.
    fn sample(&self, t: f64, x: &Self::State) -> Result<CascadeSample, Self::Error>;

    /// Turns the controller's input u into what the plant holds over the next sample
    /// (for the RLV, control allocation from moments to surface deflections), updating the
    /// actuation's memory `actuator` (start it with `Default::default()`).
    fn actuate(
        &self,
        t: f64,
        x: &Self::State,
        u: &Vec3,
        actuator: &mut Self::Actuator,
    ) -> Result<Self::Input, Self::Error>;

    /// The input that holds a controller's direct command `direct` ([`ControlOutput::direct`]:
    /// for the RLV in surface actuation, deflections) over the next sample, in place of the
    /// actuation of a u, with the u it amounts to (what the observer predicts with and the record
    /// calls applied). `None`, the default: the plant takes no direct command.
    ///
    /// [`ControlOutput::direct`]: crate::ControlOutput::direct
    #[allow(clippy::type_complexity)]
    fn actuate_direct(
        &self,
        t: f64,
        x: &Self::State,
        direct: &Vec3,
        actuator: &mut Self::Actuator,
    ) -> Option<Result<(Self::Input, Vec3), Self::Error>> {
        let _ = (t, x, direct, actuator);
        None
    }

    /// The (Ω, w) components of a state, or of a state derivative (Ω̇, ẇ).
    fn cascade_part(&self, x: &Self::State) -> (Vec3, Vec3);

    /// What the plant holds over one integration step of length `dt`, given the input `held`
    /// for the whole sample: where the plant has actuator dynamics (surfaces that lag their
    /// command, a rate limit), they advance here, step by step, in the actuation's memory.
    ///
    /// Called once per integration step, in order, after [`Plant::actuate`]. The default has no
    /// actuator dynamics: every step holds the sample's input.
    #[inline]
    fn step_input(
        &self,
        held: &Self::Input,
        actuator: &mut Self::Actuator,
        dt: f64,
    ) -> Self::Input {
        let _ = (actuator, dt);
        *held
    }
}

/// The optional fast path of a [`Plant`]: evaluate once, at a sampled state, what the sample,
/// the actuation and the first integration stage share.
///
/// Contract: for every (t, x), `sample_at`, `actuate_at` and `derivative_at` with
/// `at = point(t, x)` return exactly (bit for bit) what [`Plant::sample`], [`Plant::actuate`]
/// and [`Plant::derivative`] return there; the conformance suite of `cascade-sim` checks it.
pub trait SharedPoint: Plant {
    /// What the plant evaluates once at a sampled state and reuses there (for the RLV: the
    /// state's sines and cosines, the air data and the deflection-independent aerodynamic terms).
    type Point;

    /// The state-only quantities at (t, x). Fails when x is outside the model's domain.
    fn point(&self, t: f64, x: &Self::State) -> Result<Self::Point, Self::Error>;

    /// [`Plant::sample`] from the point.
    fn sample_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
    ) -> Result<CascadeSample, Self::Error>;

    /// [`Plant::actuate`] from the point.
    fn actuate_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
        u: &Vec3,
        actuator: &mut Self::Actuator,
    ) -> Result<Self::Input, Self::Error>;

    /// [`Plant::actuate_direct`] from the point (the default does without it).
    #[allow(clippy::type_complexity)]
    fn actuate_direct_at(
        &self,
        t: f64,
        x: &Self::State,
        at: &Self::Point,
        direct: &Vec3,
        actuator: &mut Self::Actuator,
    ) -> Option<Result<(Self::Input, Vec3), Self::Error>> {
        let _ = at;
        self.actuate_direct(t, x, direct, actuator)
    }

    /// [`Plant::derivative`] at the sampled state itself, from the point (the default
    /// evaluates it directly).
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
}

/// The bridge from a plain [`Plant`] to [`SharedPoint`]: shares nothing (`Point = ()`).
///
/// A `ClosedLoop { plant: Unshared(my_plant), … }` runs any plant on the engine of `cascade-sim`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Unshared<P>(pub P);

impl<P: Plant> Plant for Unshared<P> {
    type State = P::State;
    type Input = P::Input;
    type Actuator = P::Actuator;
    type Error = P::Error;

    #[inline]
    fn derivative(&self, t: f64, x: &P::State, input: &P::Input) -> Result<P::State, P::Error> {
        self.0.derivative(t, x, input)
    }
    #[inline]
    fn sample(&self, t: f64, x: &P::State) -> Result<CascadeSample, P::Error> {
        self.0.sample(t, x)
    }
    #[inline]
    fn actuate(
        &self,
        t: f64,
        x: &P::State,
        u: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Result<P::Input, P::Error> {
        self.0.actuate(t, x, u, actuator)
    }
    #[inline]
    fn actuate_direct(
        &self,
        t: f64,
        x: &P::State,
        direct: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Option<Result<(P::Input, Vec3), P::Error>> {
        self.0.actuate_direct(t, x, direct, actuator)
    }
    #[inline]
    fn cascade_part(&self, x: &P::State) -> (Vec3, Vec3) {
        self.0.cascade_part(x)
    }
    #[inline]
    fn step_input(&self, held: &P::Input, actuator: &mut P::Actuator, dt: f64) -> P::Input {
        self.0.step_input(held, actuator, dt)
    }
}

impl<P: Plant> SharedPoint for Unshared<P> {
    type Point = ();
    #[inline]
    fn point(&self, _t: f64, _x: &P::State) -> Result<(), P::Error> {
        Ok(())
    }
    #[inline]
    fn sample_at(&self, t: f64, x: &P::State, _at: &()) -> Result<CascadeSample, P::Error> {
        self.0.sample(t, x)
    }
    #[inline]
    fn actuate_at(
        &self,
        t: f64,
        x: &P::State,
        _at: &(),
        u: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Result<P::Input, P::Error> {
        self.0.actuate(t, x, u, actuator)
    }
}

impl<P: Plant> Plant for &P {
    type State = P::State;
    type Input = P::Input;
    type Actuator = P::Actuator;
    type Error = P::Error;

    #[inline]
    fn derivative(&self, t: f64, x: &P::State, input: &P::Input) -> Result<P::State, P::Error> {
        (**self).derivative(t, x, input)
    }
    #[inline]
    fn sample(&self, t: f64, x: &P::State) -> Result<CascadeSample, P::Error> {
        (**self).sample(t, x)
    }
    #[inline]
    fn actuate(
        &self,
        t: f64,
        x: &P::State,
        u: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Result<P::Input, P::Error> {
        (**self).actuate(t, x, u, actuator)
    }
    #[inline]
    fn actuate_direct(
        &self,
        t: f64,
        x: &P::State,
        direct: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Option<Result<(P::Input, Vec3), P::Error>> {
        (**self).actuate_direct(t, x, direct, actuator)
    }
    #[inline]
    fn cascade_part(&self, x: &P::State) -> (Vec3, Vec3) {
        (**self).cascade_part(x)
    }
    #[inline]
    fn step_input(&self, held: &P::Input, actuator: &mut P::Actuator, dt: f64) -> P::Input {
        (**self).step_input(held, actuator, dt)
    }
}

impl<P: SharedPoint> SharedPoint for &P {
    type Point = P::Point;
    #[inline]
    fn point(&self, t: f64, x: &P::State) -> Result<P::Point, P::Error> {
        (**self).point(t, x)
    }
    #[inline]
    fn sample_at(&self, t: f64, x: &P::State, at: &P::Point) -> Result<CascadeSample, P::Error> {
        (**self).sample_at(t, x, at)
    }
    #[inline]
    fn actuate_at(
        &self,
        t: f64,
        x: &P::State,
        at: &P::Point,
        u: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Result<P::Input, P::Error> {
        (**self).actuate_at(t, x, at, u, actuator)
    }
    #[inline]
    fn actuate_direct_at(
        &self,
        t: f64,
        x: &P::State,
        at: &P::Point,
        direct: &Vec3,
        actuator: &mut P::Actuator,
    ) -> Option<Result<(P::Input, Vec3), P::Error>> {
        (**self).actuate_direct_at(t, x, at, direct, actuator)
    }
    #[inline]
    fn derivative_at(
        &self,
        t: f64,
        x: &P::State,
        at: &P::Point,
        input: &P::Input,
    ) -> Result<P::State, P::Error> {
        (**self).derivative_at(t, x, at, input)
    }
}

/// The sensing stage between a plant and the sampled blocks: what the flight computer knows of
/// the state at a sample.
///
/// Contract: the blocks, and every model term they use, are functions of the measured state
/// only. At every sample a simulator takes `x_m = measure(plant, memory, t, x)` and evaluates
/// the plant's sample ([`Plant::sample`]: Ω, w and the model terms G_Ω, F_Ω, G_w, F_w) and its
/// actuation ([`Plant::actuate`]: for the RLV, the allocation) at `x_m`, not at the truth; the
/// derivative stays that of the true state. A sensing stage whose readings are all the truth
/// says so with [`Sensing::is_exact`], and the simulator then uses the true state itself (the
/// loop without sensors, bit for bit). [`ExactSensing`] is that stage.
pub trait Sensing<P: Plant + ?Sized> {
    /// What the sensors carry from one sample to the next (delay lines, noise streams),
    /// created once per run.
    type Memory: Clone;

    /// Whether every reading is the truth and the flight computer knows the whole state: then
    /// the measured state is the true state and need not be computed.
    fn is_exact(&self) -> bool;

    /// The sensors' memory at the start of a run sampled every `sample_time` s (it may
    /// allocate: delay lines).
    fn start(&self, sample_time: f64) -> Self::Memory;

    /// The state the flight computer knows at sample (t, x): the measured components read by
    /// the sensors (with their noise, bias, quantization and delay) and every other component
    /// at the value the nominal model assumes. Called once per sample, in order; allocates
    /// nothing.
    fn measure(&self, plant: &P, memory: &mut Self::Memory, t: f64, x: &P::State) -> P::State;
}

/// The sensing of the paper's loop: the flight computer knows the true state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExactSensing;

impl<P: Plant + ?Sized> Sensing<P> for ExactSensing {
    type Memory = ();
    #[inline]
    fn is_exact(&self) -> bool {
        true
    }
    #[inline]
    fn start(&self, _sample_time: f64) {}
    #[inline]
    fn measure(&self, _plant: &P, _memory: &mut (), _t: f64, x: &P::State) -> P::State {
        *x
    }
}

impl<P: Plant + ?Sized, S: Sensing<P>> Sensing<P> for &S {
    type Memory = S::Memory;
    #[inline]
    fn is_exact(&self) -> bool {
        (**self).is_exact()
    }
    #[inline]
    fn start(&self, sample_time: f64) -> S::Memory {
        (**self).start(sample_time)
    }
    #[inline]
    fn measure(&self, plant: &P, memory: &mut S::Memory, t: f64, x: &P::State) -> P::State {
        (**self).measure(plant, memory, t, x)
    }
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
}

/// The optional capability of a [`CommandFilter`] whose output at a sample depends on its
/// state only, not on the current command: a controller can then start on the inner loop
/// before the outer loop has produced the command.
///
/// Contract: when `output(state)` is `Some(ψ)`, the next `step` from `state` returns exactly
/// that ψ (bit for bit); `None` means not known in advance. A filter without the capability is
/// wrapped in [`Serial`], which always answers `None`.
pub trait OutputAhead: CommandFilter {
    /// The output ψ_k that `step` will return from `state`, if known in advance.
    fn output(&self, state: &Self::State) -> Option<Vec3>;
}

/// The bridge from a plain [`CommandFilter`] to [`OutputAhead`]: never announces, so a
/// controller computes its loops in series.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Serial<F>(pub F);

impl<F: CommandFilter> CommandFilter for Serial<F> {
    type State = F::State;
    #[inline]
    fn init(&self, psi0: &Vec3) -> F::State {
        self.0.init(psi0)
    }
    #[inline]
    fn step(&self, state: &mut F::State, command: &Vec3, dt: f64) -> (Vec3, Vec3) {
        self.0.step(state, command, dt)
    }
}

impl<F: CommandFilter> OutputAhead for Serial<F> {
    #[inline]
    fn output(&self, _state: &F::State) -> Option<Vec3> {
        None
    }
}

impl<O: Observer> Observer for &O {
    type State = O::State;
    #[inline]
    fn init(&self, y: &CascadeSample) -> O::State {
        (**self).init(y)
    }
    #[inline]
    fn correct(&self, state: &mut O::State, y: &CascadeSample, dt: f64) -> DisturbanceEstimate {
        (**self).correct(state, y, dt)
    }
    #[inline]
    fn predict(&self, state: &mut O::State, y: &CascadeSample, u: &Vec3, dt: f64) {
        (**self).predict(state, y, u, dt)
    }
}

impl<C: Controller> Controller for &C {
    type State = C::State;
    #[inline]
    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<C::State, BlockError> {
        (**self).init(y, r, d_hat)
    }
    #[inline]
    fn step(
        &self,
        state: &mut C::State,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        (**self).step(state, y, r, d_hat, dt)
    }
}
