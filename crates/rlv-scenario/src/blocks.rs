//! Enum dispatch over the observers, filters and controllers a scenario can choose: a `match`
//! per call, no trait objects, so the closed-loop step stays monomorphic and inlinable.

use cascade_core::{
    BlockError, CascadeSample, CommandFilter, ControlOutput, Controller, DisturbanceEstimate,
    NoObserver, Observer, OutputAhead, Reference, Vec3,
};
use sm_filters::{FirstOrder, IntegralSlidingFilter, IsfState, Levant, LevantState};
use sm_observers::{Ftsmdo, FtsmdoState, LinearDob, LinearDobState};
use st_control::{ConventionalSmc, NdiCascade, NdiState, SmcState, StState, SuperTwistingCascade};

/// Any observer a scenario can choose.
#[derive(Debug, Clone, Copy)]
pub enum AnyObserver {
    /// No observer (estimates zero).
    None(NoObserver),
    /// The FTSMDO of Theorem 1.
    Ftsmdo(Ftsmdo),
    /// The linear baseline.
    Linear(LinearDob),
}

/// State of [`AnyObserver`].
#[derive(Debug, Clone)]
pub enum AnyObserverState {
    /// No observer: no state.
    None,
    /// The FTSMDO's state.
    Ftsmdo(FtsmdoState),
    /// The linear observer's state.
    Linear(LinearDobState),
}

impl Observer for AnyObserver {
    type State = AnyObserverState;

    fn init(&self, y: &CascadeSample) -> AnyObserverState {
        match self {
            AnyObserver::None(_) => AnyObserverState::None,
            AnyObserver::Ftsmdo(o) => AnyObserverState::Ftsmdo(o.init(y)),
            AnyObserver::Linear(o) => AnyObserverState::Linear(o.init(y)),
        }
    }

    #[inline]
    fn correct(&self, s: &mut AnyObserverState, y: &CascadeSample, dt: f64) -> DisturbanceEstimate {
        match (self, s) {
            (AnyObserver::Ftsmdo(o), AnyObserverState::Ftsmdo(s)) => o.correct(s, y, dt),
            (AnyObserver::Linear(o), AnyObserverState::Linear(s)) => o.correct(s, y, dt),
            _ => DisturbanceEstimate::ZERO,
        }
    }

    #[inline]
    fn predict(&self, s: &mut AnyObserverState, y: &CascadeSample, u: &Vec3, dt: f64) {
        match (self, s) {
            (AnyObserver::Ftsmdo(o), AnyObserverState::Ftsmdo(s)) => o.predict(s, y, u, dt),
            (AnyObserver::Linear(o), AnyObserverState::Linear(s)) => o.predict(s, y, u, dt),
            _ => {}
        }
    }
}

/// Any command filter a scenario can choose.
#[derive(Debug, Clone, Copy)]
pub enum AnyFilter {
    /// Theorem 3's filter, Eq. (51).
    IntegralSliding(IntegralSlidingFilter),
    /// Levant's differentiator.
    Levant(Levant),
    /// First-order low-pass.
    FirstOrder(FirstOrder),
}

/// State of [`AnyFilter`].
#[derive(Debug, Clone)]
pub enum AnyFilterState {
    /// The integral sliding-mode filter's two stages.
    IntegralSliding(IsfState),
    /// Levant's differentiator.
    Levant(LevantState),
    /// The first-order filter's output ψ.
    FirstOrder(Vec3),
}

impl CommandFilter for AnyFilter {
    type State = AnyFilterState;

    fn init(&self, psi0: &Vec3) -> AnyFilterState {
        match self {
            AnyFilter::IntegralSliding(f) => AnyFilterState::IntegralSliding(f.init(psi0)),
            AnyFilter::Levant(f) => AnyFilterState::Levant(f.init(psi0)),
            AnyFilter::FirstOrder(f) => AnyFilterState::FirstOrder(f.init(psi0)),
        }
    }

    #[inline]
    fn step(&self, s: &mut AnyFilterState, v: &Vec3, dt: f64) -> (Vec3, Vec3) {
        match (self, s) {
            (AnyFilter::IntegralSliding(f), AnyFilterState::IntegralSliding(s)) => f.step(s, v, dt),
            (AnyFilter::Levant(f), AnyFilterState::Levant(s)) => f.step(s, v, dt),
            (AnyFilter::FirstOrder(f), AnyFilterState::FirstOrder(s)) => f.step(s, v, dt),
            // The state always matches its filter: it is created by `init` of the same filter.
            _ => (*v, Vec3::zeros()),
        }
    }
}

impl OutputAhead for AnyFilter {
    #[inline]
    fn output(&self, s: &AnyFilterState) -> Option<Vec3> {
        match (self, s) {
            (AnyFilter::IntegralSliding(f), AnyFilterState::IntegralSliding(s)) => f.output(s),
            (AnyFilter::Levant(f), AnyFilterState::Levant(s)) => f.output(s),
            (AnyFilter::FirstOrder(f), AnyFilterState::FirstOrder(s)) => f.output(s),
            _ => None,
        }
    }
}

/// Any controller a scenario can choose.
#[derive(Debug, Clone, Copy)]
pub enum AnyController {
    /// The paper's cascade super-twisting design.
    SuperTwisting(SuperTwistingCascade<AnyFilter>),
    /// The conventional SMC comparison.
    Smc(ConventionalSmc<AnyFilter>),
    /// Nonlinear dynamic inversion with PI loops.
    Ndi(NdiCascade<AnyFilter>),
}

/// State of [`AnyController`]. One exists per run, held in place by the engine; the variants'
/// sizes differ (the super-twisting state keeps F_w⁻¹) and boxing would only add a pointer to
/// the per-sample path.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyControllerState {
    /// The super-twisting controller's integrators, filter and kept F_w⁻¹.
    SuperTwisting(StState<AnyFilterState>),
    /// The conventional SMC's filter.
    Smc(SmcState<AnyFilterState>),
    /// The NDI's filter and integrators.
    Ndi(NdiState<AnyFilterState>),
}

impl Controller for AnyController {
    type State = AnyControllerState;

    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
    ) -> Result<AnyControllerState, BlockError> {
        Ok(match self {
            AnyController::SuperTwisting(c) => AnyControllerState::SuperTwisting(c.init(y, r, d)?),
            AnyController::Smc(c) => AnyControllerState::Smc(c.init(y, r, d)?),
            AnyController::Ndi(c) => AnyControllerState::Ndi(c.init(y, r, d)?),
        })
    }

    #[inline]
    fn step(
        &self,
        s: &mut AnyControllerState,
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        match (self, s) {
            (AnyController::SuperTwisting(c), AnyControllerState::SuperTwisting(s)) => {
                c.step(s, y, r, d, dt)
            }
            (AnyController::Smc(c), AnyControllerState::Smc(s)) => c.step(s, y, r, d, dt),
            (AnyController::Ndi(c), AnyControllerState::Ndi(s)) => c.step(s, y, r, d, dt),
            _ => Err(BlockError::NonFinite {
                quantity: "controller state",
                t: y.t,
                hint: "the state does not belong to this controller; create it with `init`",
            }),
        }
    }
}
