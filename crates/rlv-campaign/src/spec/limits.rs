//! The limits of one run, held over a dispersion's whole support: a value a dispersion can give
//! meets the limits the same value written in a scenario file meets, checked by the scenario's
//! own code before any run of the campaign starts.
//!
//! The limits are the hard bounds of [`rlv_scenario::limits`], checked by
//! [`Scenario::build`](rlv_scenario::Scenario::build) (sub-steps, sample time, samples, RK4's
//! stability at the integration step, body rates, turns of a wrapped angle), and the soft
//! [`rlv_sim::budget::LIMITS`] on a run's size, checked by
//! [`Budget::check`](rlv_sim::budget::Budget::check) as a campaign checks each design's own run
//! (a campaign has no way to allow large runs). Each bound is monotone in each field or bounds
//! its magnitude, so the values it admits are an interval and the ends of a distribution's
//! support are the values to try: `low` and `high`, a choice's least and greatest values (as
//! written: a whole-number field takes whole numbers only), a seed's 0 and 2⁵³ − 1.
//! [`Prepared::load`] builds each design at the ends of each dispersion that applies to it
//! ([`crate::effect`] runs those builds to judge the dispersion's effect) and refuses an end
//! beyond a limit with [`SpecProblem::BeyondLimit`] before any of them runs.
//!
//! A dispersion *sets the size* of a design's runs when the design's [`Budget`] (samples,
//! sub-steps per sample, trajectory rows) differs between its values: `duration_s`,
//! `sample_time_s`, the sub-step counts of the plant and the filter, `log_every`. A normal has
//! no ends: on such a field it is refused ([`SpecProblem::UnboundedSize`]); on another it is
//! tried at mean ± 4σ, as its effect is ([`Distribution::extremes`]). The ends of the
//! size-setting dispersions of one design that make its run largest are tried together too
//! ([`SpecProblem::BeyondLimitTogether`]), and that run is the design's [`LargestRun`]: the
//! upper bound of a run's samples and sub-steps over the campaign, for its cost estimate.

use std::fmt;

use cascade_core::fmt::Num;
use rlv_scenario::{Built, FieldPath, InvalidScenario, ScenarioError};
use rlv_sim::budget::{estimate, Budget, BudgetError, Limit};

use super::{Design, Dispersion, Prepared};
use crate::error::{DispersionProblem, SpecProblem};
use crate::sample::Distribution;
use crate::CampaignError;

/// Which end of a distribution's support a value is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportEnd {
    /// The least value it can give (`low`, the smallest choice, 0 for a seed).
    Lower,
    /// The greatest (`high`, the largest choice, 2⁵³ − 1 for a seed).
    Upper,
}

impl fmt::Display for SupportEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SupportEnd::Lower => "lower",
            SupportEnd::Upper => "upper",
        })
    }
}

/// A limit of one run that a value is beyond.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LimitExceeded {
    /// A hard bound of [`rlv_scenario::limits`]: the scenario's refusal, which names the bound
    /// (`5000 sub-steps per sample is more than the limit of 1000`).
    Bound(InvalidScenario),
    /// A soft limit of [`rlv_sim::budget::LIMITS`].
    Budget {
        /// The limit.
        limit: Limit,
        /// What the run needs, in the limit's unit.
        needed: u64,
        /// What the limit allows.
        allowed: u64,
    },
}

impl fmt::Display for LimitExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitExceeded::Bound(problem) => {
                write!(f, "field `{}`: {problem}", problem.field())
            }
            LimitExceeded::Budget {
                limit,
                needed,
                allowed,
            } => {
                let unit = match limit {
                    Limit::Samples => "samples",
                    Limit::Rk4Steps => "RK4 steps",
                    Limit::FilterSteps => "filter sub-steps",
                    Limit::OutputBytes => "bytes of trajectory",
                    _ => "units",
                };
                write!(
                    f,
                    "the run needs {needed} {unit}, more than the limit of {allowed} of one run"
                )
            }
        }
    }
}

/// The size of a run: what its cost grows with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSize {
    /// Samples.
    pub samples: u64,
    /// RK4 steps of the plant per sample (`plant_substeps`).
    pub plant_substeps: u32,
    /// Sub-steps of the command filter per sample (1 for a one-step scheme).
    pub filter_substeps: u32,
}

impl From<&Budget> for RunSize {
    fn from(b: &Budget) -> Self {
        Self {
            samples: b.samples,
            plant_substeps: b.plant_substeps,
            filter_substeps: b.filter_substeps,
        }
    }
}

/// The largest run of a design over its dispersions' supports, and the design's own run (its
/// scenario file's values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LargestRun {
    /// The largest run: every dispersion that sets the size of the design's runs at the end of
    /// its support that makes the run largest, together.
    pub largest: RunSize,
    /// The design's own run.
    pub own: RunSize,
}

impl LargestRun {
    /// The samples of the largest run: at least those of any run of the design in the
    /// campaign.
    pub fn samples(&self) -> u64 {
        self.largest.samples
    }

    /// An upper bound on the cost of one sample of any run of the design, relative to a sample
    /// of its own run: the larger of the ratios of the plant's RK4 steps and of the filter's
    /// sub-steps per sample, and at least 1 (a sample costs a fixed part plus a part per
    /// sub-step of each).
    pub fn sample_cost_factor(&self) -> f64 {
        let ratio = |a: u32, b: u32| f64::from(a) / f64::from(b.max(1));
        ratio(self.largest.plant_substeps, self.own.plant_substeps)
            .max(ratio(
                self.largest.filter_substeps,
                self.own.filter_substeps,
            ))
            .max(1.0)
    }
}

impl Prepared {
    /// The largest run of design `design` (an index into [`Prepared::designs`]) over the
    /// dispersions' supports, against its own run: what a cost estimate multiplies by the run
    /// count (`samples()` × the cost of a sample of its own run × `sample_cost_factor()`
    /// bounds the cost of each of its runs).
    pub fn largest_run(&self, design: usize) -> LargestRun {
        self.designs[design].largest_run
    }
}

/// The design's own run, as the largest while no dispersion is applied.
pub(crate) fn own_run(budget: &Budget) -> LargestRun {
    let own = RunSize::from(budget);
    LargestRun { largest: own, own }
}

/// `design` with `overrides` applied, built: the field's refusal or the scenario's.
pub(crate) fn build_with(
    design: &Design,
    overrides: &[(FieldPath, f64)],
) -> Result<Built, DispersionProblem> {
    let file = design.file.display().to_string();
    let base = design.file.parent().unwrap_or(std::path::Path::new("."));
    match design.scenario.with_overrides(overrides) {
        Ok(s) => s
            .build(&file, base)
            .map_err(|e| DispersionProblem::Build { error: Box::new(e) }),
        Err(e) => Err(DispersionProblem::Override { error: Box::new(e) }),
    }
}

/// The budget's order of size: samples, then RK4 steps, filter sub-steps, trajectory bytes.
fn size(b: &Budget) -> (u64, u64, u64, u64) {
    (b.samples, b.rk4_steps, b.filter_steps, b.output_bytes)
}

/// The hard bound of [`rlv_scenario::limits`] a build's refusal is, if it is one.
fn bound(problem: &DispersionProblem) -> Option<&InvalidScenario> {
    let DispersionProblem::Build { error } = problem else {
        return None;
    };
    let ScenarioError::Invalid { problem, .. } = &**error else {
        return None;
    };
    matches!(
        problem,
        InvalidScenario::SampleTimeTooShort { .. }
            | InvalidScenario::TooManySubsteps { .. }
            | InvalidScenario::TooManySamples { .. }
            | InvalidScenario::UnstableMode { .. }
            | InvalidScenario::BodyRate { .. }
            | InvalidScenario::TooManyTurns { .. }
    )
    .then_some(problem)
}

/// The soft limit a run is beyond, checked as a campaign checks a design's own run.
fn over_budget(budget: &Budget, file: &str) -> Option<LimitExceeded> {
    match budget.check(file, false) {
        Err(BudgetError::TooLarge {
            limit,
            needed,
            allowed,
            ..
        }) => Some(LimitExceeded::Budget {
            limit,
            needed,
            allowed,
        }),
        _ => None,
    }
}

/// The indices of the least and the greatest of `values` (one index when they are one value).
fn ends(values: &[f64]) -> Vec<(SupportEnd, usize)> {
    let by = |better: fn(f64, f64) -> bool| {
        (0..values.len()).reduce(|a, b| if better(values[b], values[a]) { b } else { a })
    };
    let lower = by(|x, y| x < y);
    let upper = by(|x, y| x > y);
    let mut out: Vec<(SupportEnd, usize)> =
        lower.map(|i| (SupportEnd::Lower, i)).into_iter().collect();
    if let Some(u) = upper.filter(|&u| Some(u) != lower) {
        out.push((SupportEnd::Upper, u));
    }
    out
}

/// Checks the builds of `design` at `values`, the extremes of `d`'s distribution
/// ([`Distribution::extremes`]; the campaign's dispersion `k` of `file`), against the limits of
/// one run: the ends of a bounded distribution's support within them, a normal on a field that
/// sets the run's size refused. Returns, when `d` sets the size of the design's runs, the end
/// that makes the run largest and that run's budget. A build that failed other than by a limit
/// is left to the caller, which reports it.
pub(crate) fn check_ends(
    file: &str,
    k: usize,
    d: &Dispersion,
    design: &Design,
    values: &[f64],
    builds: &[Result<Built, DispersionProblem>],
) -> Result<Option<(f64, Budget)>, CampaignError> {
    let invalid = |problem: SpecProblem| CampaignError::Invalid {
        file: file.to_owned(),
        field: format!("dispersions[{k}].distribution"),
        problem: Box::new(problem),
    };
    let budgets: Vec<Option<Budget>> = builds
        .iter()
        .map(|b| b.as_ref().ok().map(estimate))
        .collect();
    let built: Vec<(usize, &Budget)> = budgets
        .iter()
        .enumerate()
        .filter_map(|(i, b)| Some((i, b.as_ref()?)))
        .collect();
    let sets_size = built.windows(2).any(|w| w[0].1 != w[1].1);
    if matches!(d.distribution, Distribution::Normal { .. }) {
        if sets_size {
            return Err(invalid(SpecProblem::UnboundedSize {
                path: d.path.clone(),
                design: design.name.clone(),
                distribution: d.distribution.to_string(),
            }));
        }
        return Ok(None);
    }
    let sfile = design.file.display().to_string();
    for (end, i) in ends(values) {
        let exceeded = match (&builds[i], &budgets[i]) {
            (Err(problem), _) => bound(problem).cloned().map(LimitExceeded::Bound),
            (Ok(_), Some(budget)) => over_budget(budget, &sfile),
            (Ok(_), None) => None,
        };
        if let Some(exceeded) = exceeded {
            return Err(invalid(SpecProblem::BeyondLimit {
                path: d.path.clone(),
                design: design.name.clone(),
                value: values[i],
                end,
                exceeded,
            }));
        }
    }
    let largest = built
        .into_iter()
        .reduce(|a, b| if size(b.1) > size(a.1) { b } else { a });
    Ok(largest
        .filter(|_| sets_size)
        .map(|(i, budget)| (values[i], *budget)))
}

/// The largest run of `design`: the ends that make its run largest of the size-setting
/// dispersions that apply to it (`largest`: the campaign's dispersion index, the end and that
/// run's budget, from [`check_ends`]), tried together against the limits of one run.
pub(crate) fn check_together(
    file: &str,
    dispersions: &[Dispersion],
    paths: &[FieldPath],
    design: &Design,
    largest: &[(usize, f64, Budget)],
) -> Result<LargestRun, CampaignError> {
    let own = design.largest_run.own;
    if largest.len() < 2 {
        let largest = largest.first().map_or(own, |(_, _, b)| RunSize::from(b));
        return Ok(LargestRun { largest, own });
    }
    let overrides: Vec<(FieldPath, f64)> = largest
        .iter()
        .map(|&(k, v, _)| (paths[k].clone(), v))
        .collect();
    let sfile = design.file.display().to_string();
    let built = build_with(design, &overrides);
    let exceeded = match &built {
        Ok(b) => over_budget(&estimate(b), &sfile),
        Err(problem) => bound(problem).cloned().map(LimitExceeded::Bound),
    };
    if let Some(exceeded) = exceeded {
        return Err(CampaignError::Invalid {
            file: file.to_owned(),
            field: "dispersions".to_owned(),
            problem: Box::new(SpecProblem::BeyondLimitTogether {
                design: design.name.clone(),
                ends: largest
                    .iter()
                    .map(|&(k, v, _)| (dispersions[k].name.clone(), v))
                    .collect(),
                exceeded,
            }),
        });
    }
    // Values that do not fit together other than by a limit are each run's to refuse; the
    // size of the runs of each dispersion alone bounds that of the others then.
    let alone: Vec<RunSize> = largest.iter().map(|(_, _, b)| RunSize::from(b)).collect();
    Ok(LargestRun {
        largest: built.map_or_else(|_| product(own, &alone), |b| RunSize::from(&estimate(&b))),
        own,
    })
}

/// An upper bound of the run with every one of `alone` applied (each the run of one
/// dispersion, the others at `own`): the samples are a product of the fields' factors
/// (`duration_s` / `sample_time_s`), a sub-step count is set by one field.
fn product(own: RunSize, alone: &[RunSize]) -> RunSize {
    let base = own.samples.max(1) as f64;
    let factor: f64 = alone.iter().map(|a| a.samples as f64 / base).product();
    RunSize {
        samples: (base * factor).ceil() as u64,
        plant_substeps: alone
            .iter()
            .map(|a| a.plant_substeps)
            .fold(own.plant_substeps, u32::max),
        filter_substeps: alone
            .iter()
            .map(|a| a.filter_substeps)
            .fold(own.filter_substeps, u32::max),
    }
}

/// `a` = 1, `b` = 2 (the ends tried together, in words).
pub(crate) fn ends_in_words(ends: &[(String, f64)]) -> String {
    let words: Vec<String> = ends
        .iter()
        .map(|(name, v)| format!("`{name}` = {}", Num(*v)))
        .collect();
    words.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ends of a support are its least and greatest values, wherever they are listed.
    #[test]
    fn the_ends_are_the_least_and_the_greatest_value() {
        use SupportEnd::{Lower, Upper};
        assert_eq!(ends(&[1.0, 5.0]), [(Lower, 0), (Upper, 1)]);
        assert_eq!(ends(&[3.0, 1.0, 5.0, 2.0]), [(Lower, 1), (Upper, 2)]);
        assert_eq!(ends(&[7.0]), [(Lower, 0)]);
        assert!(ends(&[]).is_empty());
    }

    /// Without the run of the ends together, the samples multiply by each field's factor and
    /// each sub-step count is the largest one field sets: 40 000 samples made 3× longer and 2×
    /// denser, with 4 RK4 steps a sample.
    #[test]
    fn the_runs_of_each_dispersion_alone_bound_their_run_together() {
        let size = |samples, plant_substeps, filter_substeps| RunSize {
            samples,
            plant_substeps,
            filter_substeps,
        };
        let own = size(40_000, 1, 2);
        let alone = [size(120_000, 1, 2), size(80_000, 1, 2), size(40_000, 4, 2)];
        assert_eq!(product(own, &alone), size(240_000, 4, 2));
        assert_eq!(product(own, &[]), own);
    }
}
