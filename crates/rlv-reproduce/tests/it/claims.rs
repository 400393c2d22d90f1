//! The claims added for Theorem 1, Fig. 8 and the deflections: the observer-convergence metric
//! against a two-pass reference, the new metrics' windows, and the verdicts on summaries with
//! and without data.

use std::path::Path;

use cascade_core::Vec3;
use cascade_sim::Probe;
use rlv_reproduce::claims::{evaluate, Verdict};
use rlv_sim::metrics::{ObserverLoop, RlvMetrics, BALL_FRACTION};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};
use sm_observers::FtsmdoGains;

use crate::common;

const H: f64 = 0.001;

/// The summary of `m` for a run that reached its last sample.
fn completed(mut m: RlvMetrics, name: &str) -> Summary {
    m.finish::<std::io::Error>(0, None);
    m.summary(name)
}

/// A monitor with d̄ = 1 in both loops and the published gains.
fn monitor(samples: u64) -> RlvMetrics {
    let l = ObserverLoop {
        bound: 1.0,
        gains: Some(FtsmdoGains::PAPER),
    };
    RlvMetrics::new(samples, H, 0.1f64.to_radians(), 0.0).with_observer([l, l])
}

/// The summary of `samples` records whose attitude-loop truth is `truth` and whose estimate
/// misses it by `error(k)` (in the first component).
fn run(samples: u64, truth: f64, error: impl Fn(u64) -> f64) -> Summary {
    let r0 = common::first_record();
    let mut m = monitor(samples);
    for k in 0..samples {
        let mut r = r0;
        r.k = k;
        r.t = k as f64 * H;
        r.true_disturbance.d_omega = Vec3::new(truth, 0.0, 0.0);
        r.estimate.d_omega = Vec3::new(truth + error(k), 0.0, 0.0);
        m.observe(&r).unwrap();
    }
    completed(m, "synthetic")
}

/// The two-pass reference: the first sample after the last one outside `radius`, s.
fn reference_entry(errors: &[f64], radius: f64) -> Option<f64> {
    match errors.iter().rposition(|e| e.abs() > radius) {
        None => Some(0.0),
        Some(k) if k + 1 < errors.len() => Some((k + 1) as f64 * H),
        Some(_) => None,
    }
}

#[test]
fn observer_convergence_equals_the_two_pass_reference() {
    const N: u64 = 2_000;
    let truth = 1e-3;
    type Signal = fn(u64) -> f64;
    let cases: [(&str, Signal); 5] = [
        ("decaying", |k| 1e-2 * (-(k as f64) / 100.0).exp()),
        ("late spike", |k| if k == 1_500 { 1e-3 } else { 1e-7 }),
        ("never inside", |_| 1e-2),
        ("exact from the start", |_| 0.0),
        ("alternating", |k| if k % 2 == 0 { 3e-5 } else { -3e-5 }),
    ];
    for (name, error) in cases {
        let s = run(N, truth, error);
        let c = &s.observer_convergence[0];
        let radius = c.ball_radius.value().unwrap();
        assert!(
            radius >= BALL_FRACTION * truth && radius / 2f64.sqrt() < BALL_FRACTION * truth,
            "{name}: the ball {radius} is the smallest ladder radius at or above {}",
            BALL_FRACTION * truth
        );
        let errors: Vec<f64> = (0..N).map(error).collect();
        let expected = reference_entry(&errors, radius);
        let got = c.entry_time_s.value();
        match (got, expected) {
            (Some(g), Some(e)) => assert!((g - e).abs() < 1e-12, "{name}: {g} vs {e}"),
            (None, None) => assert!(c.entry_time_s.reason().is_some(), "{name}"),
            other => panic!("{name}: streamed vs reference {other:?}"),
        }
    }
}

/// Theorem 1's bound is evaluated at the error after the first sample, h·d(0).
#[test]
fn the_bound_is_theorem_1s_at_the_first_samples_error() {
    let s = run(100, 1e-3, |_| 0.0);
    let expected =
        sm_observers::settling_time_bound(&FtsmdoGains::PAPER, &Vec3::new(H * 1e-3, 0.0, 0.0));
    let got = s.observer_convergence[0].bound_s.value().unwrap();
    assert!(
        (got - expected).abs() <= 1e-12 * expected,
        "{got} vs {expected}"
    );
    assert_eq!(
        s.observer_convergence[0].alpha.value(),
        Some(FtsmdoGains::PAPER.alpha)
    );
}

/// The estimate paired with the truth one sample earlier: an estimate that is the truth
/// delayed by a sample has no error in that pairing.
#[test]
fn a_one_sample_lag_is_measured_as_such() {
    let r0 = common::first_record();
    let mut m = monitor(1_000);
    let d = |k: u64| 1e-3 * (0.05 * k as f64).sin() + 2e-3;
    for k in 0..1_000 {
        let mut r = r0;
        r.k = k;
        r.t = k as f64 * H;
        r.true_disturbance.d_omega = Vec3::new(d(k), 0.0, 0.0);
        r.estimate.d_omega = Vec3::new(d(k.saturating_sub(1)), 0.0, 0.0);
        m.observe(&r).unwrap();
    }
    let s = completed(m, "lag");
    let e = &s.d_omega_estimate;
    assert!(e.relative_previous_sample.value().unwrap() < 1e-12);
    assert!(e.relative.value().unwrap() > 1e-3);
    let step = e.rms_truth_step.value().unwrap();
    assert!((step - e.rms_error.value().unwrap()).abs() < 1e-3 * step);
}

/// A run that observed no sample: every new claim does not hold and says why; no new metric
/// prints as 0.
#[test]
fn claims_without_data_do_not_hold() {
    let s = completed(monitor(40_000), "empty");
    let claims = evaluate(&s, &s);
    for figures in ["Theorem 1", "Fig. 8", "Figs. 7, 8 (cause)"] {
        let c = claims.iter().find(|c| c.figures == figures).unwrap();
        assert_eq!(c.verdict, Verdict::DoesNotHold, "{figures}");
        assert!(
            c.measured.contains("never") || c.measured.contains('—'),
            "{figures}: {}",
            c.measured
        );
        assert!(!c.measured.contains("0.000"), "{figures}: {}", c.measured);
    }
}

/// The η̇ and deflection claims on chosen peaks: holds when every mode (surface) falls below
/// half, partly when some do, not when none does.
#[test]
fn elastic_rate_and_deflection_verdicts() {
    let base = run(20_000, 1e-3, |_| 0.0);
    let cases = [
        ([1.0, 1.0, 1.0], [0.4, 0.1, 0.0], Verdict::Holds),
        ([1.0, 1.0, 1.0], [0.4, 0.6, 0.0], Verdict::Partly),
        ([1.0, 1.0, 1.0], [0.5, 0.9, 2.0], Verdict::DoesNotHold),
    ];
    for (first, last, expected) in cases {
        let mut s = base.clone();
        for i in 0..3 {
            s.elastic[i].rate_peak_first_5s = rlv_sim::summary::Metric::of(first[i]);
            s.elastic[i].rate_peak_last_5s = rlv_sim::summary::Metric::of(last[i]);
            s.deflections[i].rms_rate_first_5s_radps = rlv_sim::summary::Metric::of(first[i]);
            s.deflections[i].rms_rate_last_5s_radps = rlv_sim::summary::Metric::of(last[i]);
        }
        let claims = evaluate(&s, &s);
        for figures in ["Fig. 8", "Figs. 7, 8 (cause)"] {
            let c = claims.iter().find(|c| c.figures == figures).unwrap();
            assert_eq!(c.verdict, expected, "{figures}: {last:?}");
        }
    }
}

/// The new metrics of a real run: windows that hold samples are available.
#[test]
fn paper_run_has_the_new_metrics() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(dir.join("paper.ron")).unwrap();
    let text = text.replace("duration_s: 40.0", "duration_s: 12.0");
    let scenario = Scenario::from_ron("paper.ron", &text).unwrap();
    let built = scenario.build("paper.ron", &dir).unwrap();
    let s = run_scenario(&built, &mut ()).summary;
    assert_eq!(s.observer_convergence.len(), 2);
    assert_eq!(s.deflections.len(), 3);
    for e in &s.elastic {
        assert!(e.rate_peak_first_5s.value().is_some() && e.rate_peak_last_5s.value().is_some());
    }
    for c in &s.observer_convergence {
        assert!(c.bound_s.value().is_some_and(|b| b > 0.0));
        assert!(c.ball_radius.value().is_some());
    }
}

/// An unavailable metric prints "—" whatever the precision (a string's precision would
/// truncate it to nothing at `{:.0}`), within the width when one is given.
#[test]
fn an_unavailable_metric_prints_a_dash_at_any_precision() {
    let m = rlv_sim::summary::Metric::Unavailable("no samples".into());
    for (text, expected) in [
        (format!("{m:.0}"), "—"),
        (format!("{m:.3}"), "—"),
        (format!("{m:.3e}"), "—"),
        (format!("{m:>3}"), "  —"),
        (format!("{m}"), "—"),
    ] {
        assert_eq!(text, expected);
    }
}
