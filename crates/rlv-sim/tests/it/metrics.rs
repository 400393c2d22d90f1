//! The full-rate metrics: streaming computations equal to a two-pass reference, metric windows
//! with no data reported as unavailable with a reason (never 0), non-finite values flagged, the
//! typed stop, and the metric settings checked at load.

use cascade_sim::{Probe, ProbeError, Record, Stage, Stop, StopReason};
use rlv_dynamics::{RlvInput, State};
use rlv_sim::metrics::{RlvMetrics, TrackingError};
use rlv_sim::summary::{Entry, EntryValue, Metric, StopKind, StopStage, Summary};
use rlv_sim::{run_scenario, Scenario, ScenarioError};

use crate::common::{first_record, scenarios};

const H: f64 = 0.001;

// ----- Streaming against a two-pass reference -----

/// The tracking metrics of a stored error signal, computed the straightforward way (two passes
/// over the whole signal, the residual about the window's exact mean).
struct Reference {
    settle_time_s: Option<f64>,
    rms: f64,
    max: f64,
    amplitude: f64,
    frequency_hz: f64,
}

fn reference(e: &[f64], band: f64) -> Reference {
    let last_out = e.iter().rposition(|x| !(x.abs() <= band));
    let settled_from = match last_out {
        None => Some(0),
        Some(k) if k + 1 < e.len() => Some(k + 1),
        Some(_) => None,
    }
    // Settled only when in the band for the dwell (a quarter of the run) at the end.
    .filter(|&k| e.len() - k >= e.len() / 4);
    let quarter = e.len() - e.len() / 4;
    let window = &e[settled_from.unwrap_or(quarter)..];
    let tail = &e[quarter..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), x| {
            (l.min(*x), u.max(*x))
        });
    let crossings = tail
        .windows(2)
        .filter(|p| (p[0] - mean).signum() != (p[1] - mean).signum())
        .count();
    Reference {
        settle_time_s: settled_from.map(|k| k as f64 * H),
        rms: (window.iter().map(|x| x * x).sum::<f64>() / window.len() as f64).sqrt(),
        max: window.iter().fold(0.0f64, |m, x| m.max(x.abs())),
        amplitude: 0.5 * (hi - lo),
        frequency_hz: crossings as f64 / 2.0 / ((tail.len() - 1) as f64 * H),
    }
}

/// A deterministic pseudo-random sequence in [−1, 1) (a 64-bit LCG).
fn noise(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Synthetic error signals of `n` samples: name, signal, band, and whether the window's mean is
/// steady (the running mean is then close to the final one from early in the window on, and
/// the residual's frequency close to the reference's; rare large excursions, or one outlier at
/// the end, set the final mean instead, and the two definitions part).
fn signals(n: usize) -> Vec<(&'static str, Vec<f64>, f64, bool)> {
    let t = |k: usize| k as f64 * H;
    let mut r = noise(7);
    let chatter = |k: usize| 1e-4 * (2.0 * std::f64::consts::PI * 65.0 * t(k)).sin();
    vec![
        (
            "decays, then chatters about an offset",
            (0..n)
                .map(|k| 0.5 * (-t(k) / 0.3).exp() * (40.0 * t(k)).cos() + chatter(k) + 2e-5)
                .collect(),
            1e-3,
            true,
        ),
        (
            "never settles (a slow sine wider than the band)",
            (0..n)
                .map(|k| 1e-2 * (2.0 * std::f64::consts::PI * 3.0 * t(k) + 1.0).sin())
                .collect(),
            1e-3,
            true,
        ),
        (
            "inside the band from the first sample",
            (0..n).map(|k| chatter(k) + 1e-5 * r()).collect(),
            1e-3,
            true,
        ),
        (
            "leaves and re-enters the band several times",
            (0..n)
                .map(|k| {
                    if k % 700 < 30 {
                        2e-3
                    } else {
                        1e-4 * (k as f64).sin()
                    }
                })
                .collect(),
            1e-3,
            false,
        ),
        (
            "noise on a slow drift",
            (0..n).map(|k| 5e-4 * r() + 1e-4 * t(k)).collect(),
            1e-2,
            true,
        ),
        (
            "outside the band at the last sample only",
            (0..n)
                .map(|k| if k + 1 == n { 1.0 } else { 1e-4 * r() })
                .collect(),
            1e-3,
            false,
        ),
    ]
}

fn streamed(e: &[f64], band: f64) -> rlv_sim::summary::ChannelMetrics {
    let mut m = TrackingError::new(e.len() as u64, H, band);
    for x in e {
        m.observe(*x);
    }
    m.finish("x", true, |x| x)
}

/// Settle time, RMS, max and the residual's amplitude are bit for bit the two-pass values; the
/// residual's frequency (crossings of the running mean rather than of the final mean) stays
/// within 4 crossings plus 3 % of the reference's count when the window's mean is steady.
#[test]
fn streaming_tracking_metrics_equal_the_two_pass_reference() {
    for n in [4, 9, 101, 4000] {
        for (name, e, band, steady_mean) in signals(n) {
            let (s, r) = (streamed(&e, band), reference(&e, band));
            let case = format!("{name} ({n} samples)");
            assert_eq!(
                s.settle_time_s.value().map(f64::to_bits),
                r.settle_time_s.map(f64::to_bits),
                "{case}"
            );
            assert_eq!(
                s.rms_error_deg.value().map(f64::to_bits),
                Some(r.rms.to_bits()),
                "{case}"
            );
            assert_eq!(
                s.max_error_deg.value().map(f64::to_bits),
                Some(r.max.to_bits()),
                "{case}"
            );
            if n / 4 < 2 {
                assert!(
                    s.residual_amplitude_deg.reason().is_some(),
                    "{case}: one sample has no residual"
                );
                assert!(s.residual_frequency_hz.reason().is_some(), "{case}");
                continue;
            }
            assert_eq!(
                s.residual_amplitude_deg.value().map(f64::to_bits),
                Some(r.amplitude.to_bits()),
                "{case}"
            );
            if !steady_mean {
                assert!(s.residual_frequency_hz.value().is_some(), "{case}");
                continue;
            }
            let span = (n / 4 - 1) as f64 * H;
            let f = s.residual_frequency_hz.value().unwrap();
            let crossings_apart = ((f - r.frequency_hz) * 2.0 * span).abs();
            assert!(
                crossings_apart <= 4.0 + 0.03 * r.frequency_hz * 2.0 * span,
                "{case}: {f} Hz vs {} Hz",
                r.frequency_hz
            );
        }
    }
}

/// A channel outside the band at the end has no settle time, says why, and is measured over
/// the last quarter; a non-finite error counts as outside the band.
#[test]
fn a_channel_that_never_settles_says_so() {
    let cases: [(&str, Vec<f64>); 3] = [
        ("always outside", vec![1.0; 400]),
        (
            "outside at the end",
            (0..400).map(|k| if k > 390 { 1.0 } else { 0.0 }).collect(),
        ),
        (
            "NaN at the end",
            (0..400)
                .map(|k| if k == 399 { f64::NAN } else { 0.0 })
                .collect(),
        ),
    ];
    for (name, e) in cases {
        let m = streamed(&e, 0.5);
        let reason = m.settle_time_s.reason().unwrap_or_default();
        assert!(reason.contains("not settled"), "{name}: {reason}");
        assert!(
            m.rms_error_deg.value().is_some() || m.rms_error_deg.is_non_finite(),
            "{name}"
        );
    }
}

// ----- Windows with no data -----

/// `samples` records at t = k h with tracking error `e(k)` on every channel.
fn observe(m: &mut RlvMetrics, r0: &Record<State, RlvInput>, samples: u64, e: impl Fn(u64) -> f64) {
    for k in 0..samples {
        let mut r = *r0;
        r.k = k;
        r.t = k as f64 * H;
        r.reference.omega_d = r.sample.omega.map(|w| w - e(k));
        m.observe(&r).unwrap();
    }
}

fn requested(k: u64) -> Stop<std::io::Error> {
    Stop {
        t: k as f64 * H,
        k,
        stage: Stage::Recording,
        reason: StopReason::Requested,
    }
}

/// The summary of `m` for a run that ended at `stop` after `samples` samples.
fn ended<E: std::error::Error + 'static>(
    mut m: RlvMetrics,
    samples: u64,
    stop: &Stop<E>,
    name: &str,
) -> Summary {
    m.finish(samples, Some(stop));
    m.summary(name)
}

/// The summary of `m` for a run that reached its last sample.
fn completed(mut m: RlvMetrics, name: &str) -> Summary {
    let samples = 0;
    m.finish::<std::io::Error>(samples, None);
    m.summary(name)
}

/// A run that stopped at its first sample has no metric at all: each is unavailable with the
/// reason, none is 0.
#[test]
fn a_run_stopped_at_sample_0_reports_no_metric() {
    let m = RlvMetrics::new(40_000, H, 0.1f64.to_radians(), 1.0);
    let s = ended(m, 0, &requested(0), "empty");
    assert!(!s.completed);
    let entries: Vec<Entry> = s.entries().into_iter().filter(Entry::is_metric).collect();
    let (unavailable, numbers): (Vec<&Entry>, Vec<&Entry>) = entries
        .iter()
        .partition(|e| matches!(e.value, EntryValue::Unavailable(_)));
    // Channels, estimates, observer convergence, moments, modes, deflections, rates,
    // saturation (at a limit, at a rate limit, any, allocation error).
    assert_eq!(
        unavailable.len(),
        3 * 5 + 2 * 6 + 2 * 5 + 3 * 5 + 3 * 6 + 3 * 4 + 3 + 3 + 3 + 3 + 2
    );
    for e in unavailable {
        let EntryValue::Unavailable(reason) = &e.value else {
            unreachable!()
        };
        assert!(reason.contains("no samples"), "{}: {reason}", e.name);
    }
    // The numbers that are not metrics of the samples: the run's extent and settings.
    let names: Vec<&str> = numbers.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "simulated_time_s",
            "settle_band_deg",
            "settle_dwell_s",
            "saturation.time_s"
        ]
    );
    assert!(s.non_finite.is_empty());
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(
        json["channels"][0]["rms_error_deg"]["unavailable"],
        "no samples: the run stopped at its first sample"
    );
}

/// Windows a stopped run never reached (the estimate window, t ≥ 5 s, the last quarter and the
/// last 5 s of the planned run) are unavailable, each with its window; the rest are values.
#[test]
fn windows_beyond_a_stop_are_unavailable_with_their_reason() {
    let (r0, _) = first_record();
    let mut m = RlvMetrics::new(40_000, H, 0.1f64.to_radians(), 0.5);
    observe(&mut m, &r0, 300, |_| 1e-5);
    let s = ended(m, 300, &requested(300), "stopped");
    let unavailable = |metric: &Metric, words: &str| {
        let reason = metric.reason().unwrap_or_default();
        assert!(
            reason.contains(words),
            "{metric:?} should mention {words:?}"
        );
    };
    for e in [&s.d_omega_estimate, &s.d_w_estimate] {
        for metric in [
            &e.rms_error,
            &e.rms_truth,
            &e.relative,
            &e.relative_previous_sample,
            &e.rms_truth_step,
            &e.rms_euler_defect,
        ] {
            unavailable(metric, "estimate_from_s = 0.5 s");
        }
    }
    for c in &s.observer_convergence {
        unavailable(&c.ball_radius, "estimate_from_s = 0.5 s");
        unavailable(&c.entry_time_s, "estimate_from_s = 0.5 s");
    }
    for d in &s.deflections {
        unavailable(&d.rms_rate_last_5s_radps, "last 5 s of the planned run");
        unavailable(&d.peak_rate_last_5s_radps, "last 5 s of the planned run");
        assert!(d.rms_rate_first_5s_radps.value().is_some());
    }
    for c in &s.channels {
        unavailable(&c.settle_time_s, "not established");
        unavailable(&c.rms_error_deg, "last quarter of the planned run");
        unavailable(&c.residual_frequency_hz, "last quarter of the planned run");
    }
    for x in &s.moments {
        unavailable(&x.peak_after_5s_nm, "t ≥ 5 s");
        unavailable(&x.variation_rate_after_1s_nmps, "t = 1 s");
        assert!(x.peak_first_2s_nm.value().is_some());
    }
    for e in &s.elastic {
        unavailable(&e.peak_last_5s, "last 5 s of the planned run");
        unavailable(&e.rate_peak_last_5s, "last 5 s of the planned run");
        assert!(e.peak_first_5s.value().is_some());
        assert!(e.rate_peak_first_5s.value().is_some());
    }
    assert!(s.saturation.fraction_any.value().is_some());
}

/// Estimates average from `estimate_from_s`; with no true disturbance the relative error is
/// undefined, not 0.
#[test]
fn a_zero_true_disturbance_leaves_the_relative_error_undefined() {
    let (mut r0, _) = first_record();
    r0.true_disturbance.d_omega *= 0.0;
    let mut m = RlvMetrics::new(2_000, H, 0.1f64.to_radians(), 1.0);
    observe(&mut m, &r0, 2_000, |_| 0.0);
    let s = completed(m, "calm");
    assert!(s.d_omega_estimate.rms_truth.value() == Some(0.0));
    let reason = s.d_omega_estimate.relative.reason().unwrap_or_default();
    assert!(reason.contains("true disturbance is zero"), "{reason}");
    assert!(s.d_w_estimate.relative.value().is_some());
}

/// A non-finite value is flagged in place and listed in `non_finite`, never a silent `null`.
#[test]
fn non_finite_metrics_are_flagged() {
    let (mut r0, _) = first_record();
    r0.control.u[0] = f64::INFINITY;
    let mut m = RlvMetrics::new(100, H, 0.1f64.to_radians(), 0.0);
    observe(&mut m, &r0, 100, |_| 0.0);
    let s = completed(m, "overflow");
    assert!(
        s.non_finite.contains(&"moments[0].peak_nm".to_owned()),
        "{:?}",
        s.non_finite
    );
    assert!(s
        .non_finite
        .contains(&"moments[0].total_variation_nm".to_owned()));
    assert!(!s.non_finite.iter().any(|p| p.starts_with("moments[1]")));
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["moments"][0]["peak_nm"]["non_finite"], "inf");
    assert_eq!(
        json["moments"][0]["total_variation_nm"]["non_finite"],
        "NaN"
    );
    assert!(json["moments"][1]["peak_nm"].is_number());
}

/// Values are plain numbers in `summary.json`, and the summary reads back as it was written.
#[test]
fn the_summary_round_trips_through_json() {
    let (r0, _) = first_record();
    let mut m = RlvMetrics::new(1_000, H, 0.1f64.to_radians(), 0.2);
    observe(&mut m, &r0, 600, |k| 1e-3 / (1.0 + k as f64));
    let s = ended(m, 600, &requested(600), "round trip");
    let text = serde_json::to_string(&s).unwrap();
    let back: Summary = serde_json::from_str(&text).unwrap();
    assert_eq!(back, s);
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(json["moments"][0]["peak_nm"].is_number());
    assert!(json["channels"][0]["residual_amplitude_deg"]["unavailable"].is_string());
}

// ----- The typed stop -----

/// Every reason maps to its kind, with the sample, the stage and the message.
#[test]
fn the_stop_is_typed() {
    let cases: [(StopReason<std::io::Error>, StopKind, &str); 4] = [
        (StopReason::Requested, StopKind::Requested, "requested"),
        (
            StopReason::Interrupted,
            StopKind::Interrupted,
            "interrupted",
        ),
        (
            StopReason::Plant(std::io::Error::other("beta left")),
            StopKind::Plant,
            "plant",
        ),
        (
            StopReason::Probe(ProbeError::Io {
                what: "the trajectory",
                error: std::io::Error::other("disk full"),
            }),
            StopKind::Probe,
            "probe",
        ),
    ];
    for (reason, kind, name) in cases {
        let stop = Stop {
            t: 0.25,
            k: 250,
            stage: Stage::Integration,
            reason,
        };
        let message = stop.to_string();
        let s = ended(RlvMetrics::new(1_000, H, 0.01, 0.0), 250, &stop, "s");
        let typed = s.stop.clone().unwrap();
        assert_eq!(
            (typed.kind, typed.sample, typed.stage),
            (kind, 250, StopStage::Integration)
        );
        assert_eq!((typed.t_s, typed.message), (0.25, message));
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(json["stop"]["kind"], name);
        assert_eq!(json["stop"]["stage"], "integration");
        assert_eq!(json["completed"], false);
    }
}

/// A real run that leaves the model's domain records a plant stop during integration.
#[test]
fn a_diverging_run_records_a_plant_stop() {
    let built = Scenario::load_and_build(&scenarios().join("paper-literal.ron")).unwrap();
    let report = run_scenario(&built, &mut ());
    let stop = report.summary.stop.unwrap();
    assert_eq!(
        (stop.kind, stop.stage),
        (StopKind::Plant, StopStage::Integration)
    );
    assert_eq!(stop.sample, report.stop.as_ref().unwrap().k);
    assert!(stop.message.contains("singularity"), "{}", stop.message);
    let (_, requested) = first_record();
    assert_eq!(requested.stop.map(|s| s.kind), Some(StopKind::Requested));
}

// ----- Settings checked at load -----

fn with_metrics(settings: &str) -> Result<rlv_sim::Built, ScenarioError> {
    let text = std::fs::read_to_string(scenarios().join("paper.ron")).unwrap();
    let end = text.rfind(')').unwrap();
    let text = format!(
        "{}    metrics: ({settings}),\n{}",
        &text[..end],
        &text[end..]
    );
    Scenario::from_ron("paper.ron", &text)?.build("paper.ron", &scenarios())
}

/// Out-of-range settings are refused, naming the field, the value and what it must be.
#[test]
fn metric_settings_are_checked_at_load() {
    let cases = [
        (
            "settle_band_deg: NaN",
            &["settle_band_deg", "NaN", "must be finite and > 0"][..],
        ),
        (
            "settle_band_deg: -0.1",
            &["settle_band_deg", "-0.1", "must be finite and > 0"],
        ),
        (
            "settle_band_deg: 0.0",
            &["settle_band_deg", "must be finite and > 0"],
        ),
        (
            "settle_band_deg: inf",
            &["settle_band_deg", "must be finite and > 0"],
        ),
        (
            "estimate_from_s: NaN",
            &["estimate_from_s", "must be finite and ≥ 0"],
        ),
        (
            "estimate_from_s: -1.0",
            &["estimate_from_s", "-1", "must be finite and ≥ 0"],
        ),
        (
            "estimate_from_s: 40.0",
            &[
                "metrics.estimate_from_s",
                "40 s is after the last sample",
                "lengthen the run",
            ],
        ),
        (
            "estimate_from_s: 1e9",
            &[
                "metrics.estimate_from_s",
                "1000000000 s",
                "at most 39.999 s",
            ],
        ),
    ];
    for (settings, words) in cases {
        let message = match with_metrics(settings) {
            Ok(_) => panic!("`{settings}` was accepted"),
            Err(e) => e.to_string(),
        };
        for w in words {
            assert!(message.contains(w), "`{settings}`: {message:?} lacks {w:?}");
        }
    }
    for ok in [
        "settle_band_deg: 1e-6",
        "estimate_from_s: 0.0",
        "estimate_from_s: 39.999",
    ] {
        assert!(with_metrics(ok).is_ok(), "`{ok}` was refused");
    }
}

/// The default estimate window (from 1 s) does not refuse a shorter run: its estimates are
/// unavailable, with the reason.
#[test]
fn a_run_shorter_than_the_default_estimate_window_reports_no_estimate() {
    let mut s = Scenario::load(&scenarios().join("paper.ron")).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(0.3).unwrap();
    let built = s.build("paper.ron", &scenarios()).unwrap();
    let summary = run_scenario(&built, &mut ()).summary;
    assert!(summary.completed);
    let reason = summary.d_w_estimate.rms_error.reason().unwrap_or_default();
    assert!(reason.contains("estimate_from_s = 1 s"), "{reason}");
    assert!(summary
        .channels
        .iter()
        .all(|c| c.max_error_deg.value().is_some()));
}
