//! Running a built scenario.

use cascade_sim::{ClosedLoop, Every, Flow, Probe, ProbeError, Record, Simulation, Stop, Timing};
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
pub fn run_scenario_watched(
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    let mut probes = RunProbes {
        metrics: metrics_for(built),
        grid: GridProbe::new(&built.plant),
        recorder: Every::new(built.log_every.into(), recorder),
        watch,
    };
    let parts = ClosedLoop {
        plant: &built.plant,
        observer: built.observer,
        controller: built.controller,
        commands: built.commands,
    };
    let outcome = Simulation::builder(parts, built.timing, built.x0)
        .sensing(built.sensors)
        .devices(built.devices)
        .run(&mut probes);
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
