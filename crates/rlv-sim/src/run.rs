//! Running a built scenario.

use cascade_sim::{ClosedLoop, Every, Probe, Simulation, Stop};
use rlv_dynamics::{DynamicsError, RlvInput, State};

use crate::metrics::{ObserverLoop, RlvMetrics, Summary};
use rlv_scenario::blocks::AnyObserver;
use rlv_scenario::domain::GridProbe;
use rlv_scenario::{Built, Scenario};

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
pub fn metrics_for(scenario: &Scenario, built: &Built) -> RlvMetrics {
    let gains = match &built.observer {
        AnyObserver::Ftsmdo(o) => [Some(*o.attitude.gains()), Some(*o.rate.gains())],
        _ => [None, None],
    };
    let bounds = [
        scenario.bounds.d_omega_radps.get(),
        scenario.bounds.d_w_radps2.get(),
    ];
    RlvMetrics::new(
        built.timing.samples(),
        built.timing.sample_time,
        scenario.metrics.settle_band_deg.get().to_radians(),
        scenario.metrics.estimate_from_s(),
    )
    .with_observer([0, 1].map(|i| ObserverLoop {
        bound: bounds[i],
        gains: gains[i],
    }))
}

/// Runs a built scenario, showing every `log_every`-th sample to `recorder`. The summary's
/// `domain` counts the samples off each aerodynamic table's grid ([`GridProbe`]).
pub fn run_scenario(
    scenario: &Scenario,
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    run_scenario_watched(scenario, built, recorder, &mut ())
}

/// [`run_scenario`] with a `watch` shown every sample, after the metrics and the recorder: a
/// probe that ends the run ([`cascade_sim::Flow::Interrupt`] on a signal, for instance) does so
/// with the sample complete, measured and recorded.
pub fn run_scenario_watched(
    scenario: &Scenario,
    built: &Built,
    recorder: &mut impl Probe<State, RlvInput>,
    watch: &mut impl Probe<State, RlvInput>,
) -> RunReport {
    let mut probe = (
        metrics_for(scenario, built),
        (
            GridProbe::new(&built.plant),
            (Every::new(built.log_every.into(), recorder), watch),
        ),
    );
    let outcome = Simulation::run_with_devices(
        ClosedLoop {
            plant: &built.plant,
            observer: built.observer,
            controller: built.controller,
            commands: built.commands,
        },
        built.timing,
        built.x0,
        built.devices,
        &mut probe,
    );
    let mut summary = probe.0.finish(&scenario.name, outcome.stop.as_ref());
    summary.domain = probe.1 .0.report(scenario.domain);
    RunReport {
        summary,
        final_state: outcome.final_state,
        stop: outcome.stop,
    }
}
