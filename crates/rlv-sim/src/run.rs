//! Running a built scenario.

use rlv_dynamics::RlvPlant;

use crate::engine::{ClosedLoop, Recorder};
use crate::metrics::{RlvMetrics, Summary};
use crate::scenario::{Built, Scenario};

/// What a run produced: the summary (complete or up to the stop) and the final state.
pub struct RunReport {
    /// The summary computed at the full sample rate.
    pub summary: Summary,
    /// The last plant state.
    pub final_state: rlv_dynamics::State,
}

/// Runs a built scenario, recording decimated rows into `recorder`.
pub fn run_scenario(
    scenario: &Scenario,
    built: &Built,
    recorder: &mut dyn Recorder<RlvPlant>,
) -> RunReport {
    let timing = built.timing;
    let mut metrics = RlvMetrics::new(
        timing.samples(),
        timing.sample_time,
        scenario.metrics.settle_band_deg.get().to_radians(),
        scenario.metrics.estimate_from_s.get(),
    );
    let cl = ClosedLoop {
        plant: &built.plant,
        observer: &built.observer,
        controller: &built.controller,
        commands: &built.commands,
        timing,
    };
    let outcome = cl.run(built.x0, &mut metrics, recorder);
    RunReport {
        summary: metrics.finish(&scenario.name, outcome.stop.map(|s| s.to_string())),
        final_state: outcome.final_state,
    }
}
