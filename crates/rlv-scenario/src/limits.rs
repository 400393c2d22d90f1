//! The hard bounds on a scenario's size, checked by [`Scenario::build`]: every sub-step count
//! is at most [`MAX_SUBSTEPS`] and the sample time at least [`MIN_SAMPLE_TIME_S`]. No flag
//! lifts them: a value beyond them is a typing slip, not a study. (The soft limits on a run's
//! size, which a caller may lift, are `rlv-sim`'s budget.)

use crate::{FilterSchemeSpec, FilterSpec, Scenario, ScenarioError};

/// The most sub-steps per sample of the plant (`plant_substeps`) or of the command filter
/// (`Substeps(n)`, `Levant(substeps: n)`).
pub const MAX_SUBSTEPS: u32 = 1000;

/// The shortest sample time, s (1 µs; the paper's is 1 ms).
pub const MIN_SAMPLE_TIME_S: f64 = 1e-6;

/// The command filter's sub-steps per sample.
pub fn filter_substeps(scenario: &Scenario) -> u32 {
    match scenario.filter {
        FilterSpec::IntegralSliding {
            scheme: FilterSchemeSpec::Substeps(n),
            ..
        } => n.get(),
        FilterSpec::Levant { substeps, .. } => substeps.get(),
        _ => 1,
    }
}

/// The field that sets a filter's sub-steps, if it has them.
pub fn filter_substeps_field(scenario: &Scenario) -> Option<&'static str> {
    match scenario.filter {
        FilterSpec::IntegralSliding {
            scheme: FilterSchemeSpec::Substeps(_),
            ..
        } => Some("filter.IntegralSliding.scheme"),
        FilterSpec::Levant { .. } => Some("filter.Levant.substeps"),
        _ => None,
    }
}

/// The hard bounds, independent of any flag: the sample time and every sub-step count.
/// Called by [`Scenario::build`].
pub(crate) fn check_bounds(scenario: &Scenario, file: &str) -> Result<(), ScenarioError> {
    let invalid = |field, problem| ScenarioError::Invalid {
        file: file.to_owned(),
        field,
        problem,
    };
    let h = scenario.sample_time_s.get();
    if !(h >= MIN_SAMPLE_TIME_S) {
        return Err(invalid(
            "sample_time_s",
            format!("{h:e} s is shorter than the shortest sample time, {MIN_SAMPLE_TIME_S:e} s; lengthen it (the paper's is 0.001 s)"),
        ));
    }
    let substeps = [
        Some(("plant_substeps", scenario.plant_substeps.get())),
        filter_substeps_field(scenario).map(|f| (f, filter_substeps(scenario))),
    ];
    for (field, n) in substeps.into_iter().flatten() {
        if n > MAX_SUBSTEPS {
            return Err(invalid(
                field,
                format!(
                    "{n} sub-steps per sample is more than the limit of {MAX_SUBSTEPS}; lower it"
                ),
            ));
        }
    }
    Ok(())
}
