//! Running a built scenario.

use cascade_core::Controller;
use cascade_sim::{Every, Flow, Probe, ProbeError, Record, Stop, Timing};
use rlv_dynamics::{DynamicsError, RlvInput, State};

use crate::metrics::{ObserverLoop, RlvMetrics};
use crate::Summary;
use rlv_scenario::blocks::AnyObserver;
use rlv_scenario::domain::GridProbe;
use rlv_scenario::Built;

/// What a run produced: the summary (complete or up to the stop), the final state, and why the
/// run stopped early, typed (the summary keeps its message).
pub struct RunReport {
    /// The summary computed at the full sample rate.
    pub summary: Summary,
    /// The last plant state.
    pub final_state: State,
    /// Why the run stopped early, if it did: the sample, the stage and the reason.
    pub stop: Option<Stop<DynamicsError>>,
}

/// The full-rate metrics of a scenario, with the observer's loops for Theorem 1's convergence
/// (the scenario's bounds d̄_Ω, d̄_w and, for an FTSMDO, its gains).
pub fn metrics_for(built: &Built) -> RlvMetrics {
    let scenario = built.scenario();
    let gains = match &built.observer {
        AnyObserver::Ftsmdo(o) => [Some(*o.attitude.gains()), Some(*o.rate.gains())],
        _ => [None, None],
    };
    let bounds = [
        scenario.bounds.d_omega_radps.get(),
        scenario.bounds.d_w_radps2.get(),
    ];
    let metrics = RlvMetrics::new(
        built.timing.samples(),
        built.timing.sample_time,
        scenario.metrics.settle_band_deg.get().to_radians(),
        scenario.metrics.estimate_from_s(),
    );
    // The dwell the scenario gives, or the monitor's own: a quarter of the planned samples.
    match scenario.metrics.settle_dwell_s {
        Some(dwell) => metrics.with_settle_dwell(dwell.get()),
        None => metrics,
    }
    .with_observer([0, 1].map(|i| ObserverLoop {
        bound: bounds[i],
        gains: gains[i],
    }))
}

/// Runs a built scenario, showing every `log_every`-th sample to `recorder`. The summary's
/// `domain` counts the samples off each aerodynamic table's grid ([`GridProbe`]).
pub fn run_scenario(built: &Built, recorder: &mut impl Probe<State, RlvInput>) -> RunReport {
    run_scenario_watched(built, recorder, &mut ())
}

/// [`run_scenario`] with a `watch` shown every sample, after the metrics and the recorder: a
/// probe that ends the run ([`cascade_sim::Flow::Interrupt`] on a signal, for instance) does so
/// with the sample complete, measured and recorded.
///
/// It is [`run_scenario_with`] with the scenario's own controller (`built.controller`): the
/// built-in path and the path of a controller of one's own are the same code.
pub fn run_scenario_watched(
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    run_scenario_with(built, built.controller, recorder, watch)
}

/// [`run_scenario_watched`] with a controller of one's own in place of the scenario's: the
/// scenario's plant, observer, commands, timing, sensors and devices, the same probes (the
/// metrics, the count of samples off the aerodynamic grid, the recorder decimated to every
/// `log_every`-th sample, then `watch` at every sample) and the same [`Summary`].
///
/// What the controller is given, at every sample k (`cascade_core::Controller`): `init` once
/// with the first sample, then `step(state, y, r, d_hat, dt)`, where
///
/// - `y` is the [`CascadeSample`](cascade_core::CascadeSample) at the state the flight computer
///   knows (the scenario's sensors; the true state when they are exact): the time t (s),
///   Ω = [α, β, μ] (rad), w = [p, q, r] (rad/s), and the nominal model's terms of Eqs.
///   (21)–(25) evaluated there, G_Ω, F_Ω, G_w and F_w = I⁻¹ (I the vehicle's nominal
///   inertia, `built.plant.vehicle().inertia`);
/// - `r` holds Ω_d and Ω̇_d (rad, rad/s) of the scenario's commands at t;
/// - `d_hat` is the scenario's observer's estimate of d_Ω and d_w (rad/s, rad/s²), zero for
///   both loops when the scenario has `observer: None`;
/// - `dt` is the sample time, s.
///
/// It returns the moment u = [L̄, M̄, N̄] (N·m), which the scenario's actuation applies (paper
/// actuation: as commanded; surface actuation: allocated to the surfaces), after the
/// scenario's computation delay and actuator dynamics, held over the sample. In surface
/// actuation it may command the surfaces instead: `direct: Some([δ_a, δ_f, δ_t])` (rad), held to
/// the allocator's limits in place of the allocation, the applied (and recorded) moment then
/// the aerodynamic data's at them with the elastic increment (`RlvPlant`'s `actuate_direct_at`); paper actuation refuses it and the run
/// stops at that sample. The other fields
/// of [`ControlOutput`](cascade_core::ControlOutput) (the rate command and reference) are only
/// recorded. An error from `init` or `step` ends the run there, and the summary says so.
///
/// The engine asks nothing of `C` but [`Controller`] (whose `State` is `Clone`): no `Copy`,
/// `Clone`, `Send` or `'static`. The controller is moved into the run; pass `&controller`
/// (a reference to a controller is a controller) to keep it. The call is generic, so the
/// controller's `step` inlines into the engine's step like the built-in ones.
///
/// # Example: the scenario's own controller, and a wrapper around it
///
/// `scenarios/paper.ron` of a clone of the workspace, run for 0.1 s with its own controller
/// through this function, then with a controller of one's own that wraps it.
///
/// ```rust
/// use cascade_core::{
///     BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Reference,
/// };
/// use rlv_sim::run::{run_scenario, run_scenario_with};
/// use rlv_sim::Scenario;
///
/// /// The controller it wraps, its moment scaled by `gain`.
/// struct Scaled<C> {
///     inner: C,
///     gain: f64,
/// }
///
/// impl<C: Controller> Controller for Scaled<C> {
///     type State = C::State;
///     fn init(
///         &self,
///         y: &CascadeSample,
///         r: &Reference,
///         d_hat: &DisturbanceEstimate,
///     ) -> Result<C::State, BlockError> {
///         self.inner.init(y, r, d_hat)
///     }
///     fn step(
///         &self,
///         state: &mut C::State,
///         y: &CascadeSample,
///         r: &Reference,
///         d_hat: &DisturbanceEstimate,
///         dt: f64,
///     ) -> Result<ControlOutput, BlockError> {
///         let out = self.inner.step(state, y, r, d_hat, dt)?;
///         Ok(ControlOutput { u: out.u * self.gain, ..out })
///     }
/// }
///
/// fn main() -> Result<(), Box<dyn std::error::Error>> {
///     # let scenarios = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
///     let mut scenario = Scenario::load(&scenarios.join("paper.ron"))?;
///     scenario.duration_s = rlv_scenario::Seconds::new(0.1)?; // 100 samples
///     let built = scenario.build("paper.ron", &scenarios)?;
///     // The scenario's controller through the new entry point: the same bits as run_scenario.
///     let same = run_scenario_with(&built, built.controller, &mut (), &mut ());
///     assert_eq!(same.summary, run_scenario(&built, &mut ()).summary);
///     // A controller of one's own (here, the built-in one at full gain: the same run again).
///     let scaled = Scaled { inner: built.controller, gain: 1.0 };
///     let report = run_scenario_with(&built, &scaled, &mut (), &mut ());
///     assert!(report.summary.completed && report.summary.samples == 100);
///     Ok(())
/// }
/// ```
pub fn run_scenario_with<C: Controller>(
    built: &Built,
    controller: C,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    let mut probes = RunProbes {
        metrics: metrics_for(built),
        grid: GridProbe::new(&built.plant),
        recorder: Every::new(built.log_every.into(), recorder),
        watch,
    };
    let outcome = built.simulation_builder(controller).run(&mut probes);
    let scenario = built.scenario();
    let mut summary = probes.metrics.summary(&scenario.name);
    summary.domain = probes.grid.report(scenario.domain);
    RunReport {
        summary,
        final_state: outcome.final_state,
        stop: outcome.stop,
    }
}

/// The probes of a run, in the order they see each sample: the metrics, the count of samples
/// off the aerodynamic grid, the (decimated) recorder, and the caller's watch.
struct RunProbes<'a, T, W> {
    metrics: RlvMetrics,
    grid: GridProbe<'a>,
    recorder: Every<T>,
    watch: W,
}

impl<T: Probe<State, RlvInput>, W: Probe<State, RlvInput>> Probe<State, RlvInput>
    for RunProbes<'_, T, W>
{
    fn start(&mut self, timing: &Timing) {
        self.metrics.start(timing);
        self.grid.start(timing);
        self.recorder.start(timing);
        self.watch.start(timing);
    }

    #[inline]
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        let flows = [
            self.metrics.observe(r)?,
            self.grid.observe(r)?,
            self.recorder.observe(r)?,
            self.watch.observe(r)?,
        ];
        Ok(if flows.contains(&Flow::Interrupt) {
            Flow::Interrupt
        } else if flows.contains(&Flow::Stop) {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }

    fn finish<E: std::error::Error + 'static>(&mut self, samples: u64, stop: Option<&Stop<E>>) {
        self.metrics.finish(samples, stop);
        self.grid.finish(samples, stop);
        self.recorder.finish(samples, stop);
        self.watch.finish(samples, stop);
    }
}
