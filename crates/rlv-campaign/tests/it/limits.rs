//! A dispersion is held, at the ends of its distribution's support, to the limits of one run
//! that the same value written in a scenario file meets (the hard bounds of
//! `rlv_scenario::limits`, `rlv-sim`'s budget), before any run; a normal on a field that sets
//! the size of the runs is refused; and each design's largest run over the dispersions'
//! supports bounds the cost of its runs.

use rlv_campaign::error::SpecProblem;
use rlv_campaign::spec::limits::{LimitExceeded, RunSize, SupportEnd};
use rlv_campaign::{CampaignError, Prepared};
use rlv_scenario::{InvalidScenario, SubstepCount, WrappedAngle};
use rlv_sim::budget::{Limit, LIMITS};

/// A campaign of the `scenarios` (files of `scenarios/`) with `dispersions` as written.
fn load(tag: &str, scenarios: &[&str], dispersions: &str) -> Result<Prepared, CampaignError> {
    crate::common::load("limits", tag, scenarios, dispersions)
}

/// One dispersion named `d` of `path` by `distribution`.
fn dispersion(path: &str, distribution: &str) -> String {
    format!("(name: \"d\", path: \"{path}\", distribution: {distribution})")
}

fn invalid(e: CampaignError) -> (String, SpecProblem) {
    match e {
        CampaignError::Invalid { field, problem, .. } => (field, *problem),
        other => panic!("not an invalid field: {other}"),
    }
}

/// The refusal of the paper's design with `path` at `value`, the `end` of its distribution.
fn beyond(path: &str, value: f64, end: SupportEnd, exceeded: LimitExceeded) -> SpecProblem {
    SpecProblem::BeyondLimit {
        path: path.to_owned(),
        design: "paper".to_owned(),
        value,
        end,
        exceeded,
    }
}

/// A soft limit of the budget exceeded by `needed`.
fn budget(limit: Limit, needed: u64, allowed: u64) -> LimitExceeded {
    LimitExceeded::Budget {
        limit,
        needed,
        allowed,
    }
}

/// An end beyond a hard bound of the scenario or a soft limit of the budget is refused, naming
/// the dispersion's distribution, the design, the value at the end and the limit; the paper's
/// design runs 40 s at 1 ms with one RK4 step per sample.
#[test]
fn an_end_of_a_dispersion_beyond_a_limit_of_one_run_is_refused() {
    use SupportEnd::{Lower, Upper};
    let cases: &[(&str, &str, SpecProblem)] = &[
        (
            "plant_substeps",
            "Choice([1.0, 5000.0])",
            beyond(
                "plant_substeps",
                5000.0,
                Upper,
                LimitExceeded::Bound(InvalidScenario::TooManySubsteps {
                    of: SubstepCount::Plant,
                    substeps: 5000,
                }),
            ),
        ),
        (
            "plant_substeps",
            "Choice([1000.0, 2.0])",
            beyond(
                "plant_substeps",
                1000.0,
                Upper,
                budget(Limit::Rk4Steps, 40_000_000, LIMITS.rk4_steps),
            ),
        ),
        (
            "sample_time_s",
            "Uniform(low: 1e-9, high: 1e-3)",
            beyond(
                "sample_time_s",
                1e-9,
                Lower,
                LimitExceeded::Bound(InvalidScenario::SampleTimeTooShort {
                    sample_time_s: 1e-9,
                }),
            ),
        ),
        (
            "sample_time_s",
            "LogUniform(low: 1e-6, high: 1e-3)",
            beyond(
                "sample_time_s",
                1e-6,
                Lower,
                budget(Limit::Samples, 40_000_000, LIMITS.samples),
            ),
        ),
        (
            "duration_s",
            "Uniform(low: 20.0, high: 2.0e4)",
            beyond(
                "duration_s",
                2.0e4,
                Upper,
                budget(Limit::Samples, 20_000_000, LIMITS.samples),
            ),
        ),
        (
            "duration_s",
            "TruncatedNormal(mean: 40.0, std: 10.0, low: 20.0, high: 2.0e5)",
            beyond(
                "duration_s",
                2.0e5,
                Upper,
                LimitExceeded::Bound(InvalidScenario::TooManySamples {
                    samples: 2.0e5 / 1e-3,
                }),
            ),
        ),
        (
            "initial.bank_deg",
            "Uniform(low: -4000.0, high: 0.0)",
            beyond(
                "initial.bank_deg",
                -4000.0,
                Lower,
                LimitExceeded::Bound(InvalidScenario::TooManyTurns {
                    angle: WrappedAngle::Bank,
                    angle_deg: -4000.0,
                }),
            ),
        ),
    ];
    for (k, (path, distribution, expected)) in cases.iter().enumerate() {
        let e = load(
            &format!("beyond-{k}"),
            &["paper.ron"],
            &dispersion(path, distribution),
        )
        .unwrap_err();
        let message = e.to_string();
        let (field, problem) = invalid(e);
        assert_eq!(
            (field.as_str(), &problem),
            ("dispersions[0].distribution", expected),
            "{path} ~ {distribution}"
        );
        for fragment in ["dispersions[0].distribution", "design `paper`", "Narrow"] {
            assert!(message.contains(fragment), "{fragment}: {message}");
        }
    }
}

/// Values within the limits at both ends are accepted, and so is a normal on a field that does
/// not set the size of the runs.
#[test]
fn dispersions_within_the_limits_of_one_run_are_accepted() {
    let cases = [
        ("plant_substeps", "Choice([1.0, 2.0])"),
        ("plant_substeps", "Choice([1.0, 500.0])"),
        ("sample_time_s", "Uniform(low: 5e-4, high: 1e-3)"),
        ("initial.bank_deg", "Uniform(low: -3600.0, high: 0.0)"),
        ("initial.beta_deg", "Normal(mean: 27.0, std: 1.0)"),
    ];
    for (k, (path, distribution)) in cases.iter().enumerate() {
        let loaded = load(
            &format!("within-{k}"),
            &["paper.ron"],
            &dispersion(path, distribution),
        );
        assert!(
            loaded.is_ok(),
            "{path} ~ {distribution}: {}",
            loaded.unwrap_err()
        );
    }
}

/// A normal has no ends: on a field that sets the size of the runs it is refused, with the
/// bounded distributions to use instead.
#[test]
fn an_unbounded_distribution_on_a_size_field_is_refused() {
    let cases = [
        (
            "sample_time_s",
            "Normal(mean: 1e-3, std: 1e-4)",
            "Normal(mean 0.001, std 0.0001)",
        ),
        (
            "duration_s",
            "Normal(mean: 40.0, std: 1.0)",
            "Normal(mean 40, std 1)",
        ),
    ];
    for (k, (path, distribution, written)) in cases.iter().enumerate() {
        let e = load(
            &format!("normal-{k}"),
            &["paper.ron"],
            &dispersion(path, distribution),
        )
        .unwrap_err();
        let message = e.to_string();
        let (field, problem) = invalid(e);
        let expected = SpecProblem::UnboundedSize {
            path: (*path).to_owned(),
            design: "paper".to_owned(),
            distribution: (*written).to_owned(),
        };
        assert_eq!(
            (field.as_str(), problem),
            ("dispersions[0].distribution", expected)
        );
        assert!(message.contains("use a bounded distribution"), "{message}");
    }
}

/// Two dispersions each within the limits alone are refused when their ends that make the run
/// largest are beyond one together: 80 000 samples of 300 RK4 steps.
#[test]
fn the_ends_that_make_a_run_largest_are_held_to_the_limits_together() {
    let dispersions =
        "(name: \"h\", path: \"sample_time_s\", distribution: Uniform(low: 5e-4, high: 1e-3)), \
         (name: \"n\", path: \"plant_substeps\", distribution: Choice([1.0, 300.0]))";
    let e = load("together", &["paper.ron"], dispersions).unwrap_err();
    let (field, problem) = invalid(e);
    let expected = SpecProblem::BeyondLimitTogether {
        design: "paper".to_owned(),
        ends: vec![("h".to_owned(), 5e-4), ("n".to_owned(), 300.0)],
        exceeded: budget(Limit::Rk4Steps, 24_000_000, LIMITS.rk4_steps),
    };
    assert_eq!((field.as_str(), problem), ("dispersions", expected));
}

/// Each design's largest run takes every size-setting dispersion that applies to it at the end
/// that makes the run largest: 60 s at 0.5 ms with 4 RK4 steps a sample for the paper's design,
/// 40 s at 0.5 ms for the SMC's (the duration and sub-steps are the paper's only); a campaign
/// that disperses no size has its designs' own runs as the largest.
#[test]
fn the_largest_run_of_a_design_spans_the_supports_of_its_dispersions() {
    let dispersions = "(name: \"t\", path: \"duration_s\", distribution: Uniform(low: 20.0, high: 60.0), only: [\"paper\"]), \
         (name: \"h\", path: \"sample_time_s\", distribution: Uniform(low: 5e-4, high: 1e-3)), \
         (name: \"n\", path: \"plant_substeps\", distribution: Choice([1.0, 4.0]), only: [\"paper\"])";
    let p = load("largest", &["paper.ron", "paper-smc.ron"], dispersions).unwrap();
    let size = |samples, plant_substeps| RunSize {
        samples,
        plant_substeps,
        filter_substeps: 1,
    };
    let (paper, smc) = (p.largest_run(0), p.largest_run(1));
    assert_eq!(
        (paper.largest, paper.own),
        (size(120_000, 4), size(40_000, 1))
    );
    assert_eq!(
        (paper.samples(), paper.sample_cost_factor()),
        (120_000, 4.0)
    );
    assert_eq!((smc.largest, smc.own), (size(80_000, 1), size(40_000, 1)));
    assert_eq!(smc.sample_cost_factor(), 1.0);
    let beta = dispersion("initial.beta_deg", "Uniform(low: 20.0, high: 35.0)");
    let p = load("own", &["paper.ron"], &beta).unwrap();
    let run = p.largest_run(0);
    assert_eq!((run.largest, run.own), (size(40_000, 1), size(40_000, 1)));
}
