//! A dispersion must act: the campaign builds each design at the ends of each distribution,
//! runs them and refuses a dispersion whose runs are bit-identical, unless it is marked
//! `intentionally_inert`; two spellings of one field are one dispersion.

use rlv_campaign::error::SpecProblem;
use rlv_campaign::{CampaignError, Effect, Prepared};

/// A campaign of the `scenarios` (files of `scenarios/`) with `dispersions` as written.
fn load(tag: &str, scenarios: &[&str], dispersions: &str) -> Result<Prepared, CampaignError> {
    crate::common::load("effects", tag, scenarios, dispersions)
}

fn scale(name: &str, path: &str, extra: &str) -> String {
    format!(
        "(name: \"{name}\", path: \"{path}\", distribution: Uniform(low: 0.9, high: 1.1){extra})"
    )
}

fn invalid(e: CampaignError) -> (String, SpecProblem) {
    match e {
        CampaignError::Invalid { field, problem, .. } => (field, *problem),
        other => panic!("not an invalid field: {other}"),
    }
}

/// The effects of the campaign's only dispersion, per design.
fn effects(p: &Prepared) -> Vec<Effect> {
    p.effects_of(0).into_iter().map(|e| e.effect).collect()
}

/// C_l's scale is read by the true plant in surface actuation and by nothing in paper
/// actuation, where the refusal says why and names the field that acts instead.
#[test]
fn a_moment_coefficient_acts_in_surface_actuation_only() {
    let roll = scale("cl_roll", "disturbances.aero_scale[3]", "");
    let p = load("surfaces", &["paper-surfaces.ron"], &roll).unwrap();
    assert!(
        matches!(effects(&p)[..], [Effect::Trajectory { .. }]),
        "{:?}",
        effects(&p)
    );
    let e = load("paper", &["paper.ron"], &roll).unwrap_err();
    let message = e.to_string();
    let (field, problem) = invalid(e);
    assert_eq!(field, "dispersions[0].path");
    match problem {
        SpecProblem::Inert {
            design,
            why,
            instead,
            ..
        } => {
            assert_eq!(design, "paper");
            assert!(why.is_some_and(|w| w.contains("paper actuation")));
            assert_eq!(
                instead.as_deref(),
                Some("disturbances.moment_effectiveness[0]")
            );
        }
        other => panic!("{other}"),
    }
    assert!(
        message.contains("bit-identical") && message.contains("instead"),
        "{message}"
    );
}

/// The moment effectiveness is the other way round: it acts in paper actuation and on nothing
/// in surface actuation; in a campaign of both, `only` keeps it where it acts.
#[test]
fn the_moment_effectiveness_acts_in_paper_actuation_only() {
    let m = scale("m_eff", "disturbances.moment_effectiveness[1]", "");
    let both = ["paper.ron", "paper-surfaces.ron"];
    let (field, problem) = invalid(load("both", &both, &m).unwrap_err());
    assert_eq!(field, "dispersions[0].path");
    assert!(
        matches!(&problem, SpecProblem::Inert { design, instead: Some(i), .. }
            if design == "paper-surfaces" && i == "disturbances.aero_scale[4]"),
        "{problem}"
    );
    let only = scale(
        "m_eff",
        "disturbances.moment_effectiveness[1]",
        ", only: [\"paper\"]",
    );
    let p = load("only", &both, &only).unwrap();
    assert!(
        matches!(effects(&p)[..], [Effect::Trajectory { .. }]),
        "{:?}",
        effects(&p)
    );
}

/// A dispersion marked as meant to act on nothing is kept (and its effect recorded as none);
/// the mark on one that acts is refused.
#[test]
fn the_inert_mark_is_checked_both_ways() {
    let marked = scale(
        "cl_roll",
        "disturbances.aero_scale[3]",
        ", intentionally_inert: true",
    );
    let p = load("marked", &["paper.ron"], &marked).unwrap();
    assert_eq!(effects(&p), [Effect::None]);
    assert!(p.campaign.dispersions[0].intentionally_inert);
    let wrong = scale(
        "mass",
        "disturbances.mass_scale",
        ", intentionally_inert: true",
    );
    let (field, problem) = invalid(load("wrong", &["paper.ron"], &wrong).unwrap_err());
    assert_eq!(field, "dispersions[0].intentionally_inert");
    assert!(
        matches!(problem, SpecProblem::MarkedInertButActs { .. }),
        "{problem}"
    );
}

/// A gain reached with and without its enum's variant is one field: two dispersions of it are
/// refused, as two of the same spelling are.
#[test]
fn two_spellings_of_one_field_are_one_dispersion() {
    let a = scale("l1_short", "controller.outer_reaching.lambda1", "");
    let b = scale(
        "l1_long",
        "controller.SuperTwisting.outer_reaching.lambda1",
        "",
    );
    let (field, problem) =
        invalid(load("spellings", &["paper.ron"], &format!("{a}, {b}")).unwrap_err());
    assert_eq!(field, "dispersions[1].path");
    assert!(
        matches!(&problem, SpecProblem::DispersedTwice { other, .. } if other == "l1_short"),
        "{problem}"
    );
    // Each alone acts.
    for d in [a, b] {
        let p = load("alone", &["paper.ron"], &d).unwrap();
        assert!(effects(&p)[0].acts());
    }
}

/// A metric's setting leaves the trajectory alone and moves the summary: it acts, on the
/// metrics only (found by running to the end, past the first look).
#[test]
fn a_metric_setting_acts_on_the_metrics_only() {
    let band = "(name: \"band\", path: \"metrics.settle_band_deg\", distribution: Uniform(low: 0.05, high: 0.2))";
    let p = load("band", &["paper.ron"], band).unwrap();
    assert_eq!(effects(&p), [Effect::MetricsOnly]);
}

/// A dispersed duration whose short end is within the first look: the runs of different
/// lengths act (they differ where the shorter one ends), not two cut runs that agree.
#[test]
fn a_dispersed_short_duration_acts() {
    let duration =
        "(name: \"duration\", path: \"duration_s\", distribution: Uniform(low: 0.5, high: 2.0))";
    let p = load("duration", &["paper.ron"], duration).unwrap();
    match effects(&p)[..] {
        [Effect::Trajectory { from_s }] => assert!((from_s - 0.5).abs() < 2e-3, "{from_s}"),
        ref other => panic!("{other:?}"),
    }
}
