//! The settling dwell: a channel is settled only when it stays in the band for the dwell at the
//! end of the run.

use rlv_sim::metrics::TrackingError;

const H: f64 = 0.001;

/// A channel counts as settled only when it stays in the band for the dwell at the end of the
/// run: by default a quarter of the planned samples, or the dwell given.
#[test]
fn settling_needs_the_dwell_in_the_band() {
    let n = 4000u64;
    let entering_at =
        |k0: u64| -> Vec<f64> { (0..n).map(|k| if k < k0 { 1.0 } else { 0.0 }).collect() };
    let run = |e: &[f64], dwell: Option<u64>| {
        let m = TrackingError::new(n, H, 0.1);
        let mut m = match dwell {
            Some(d) => m.with_dwell(d),
            None => m,
        };
        e.iter().for_each(|x| m.observe(*x));
        m.finish("x", true, |x| x)
    };
    // The default dwell is n/4 = 1000 samples: an entry at sample 3000 has it, at 3001 not.
    let at = run(&entering_at(3000), None);
    assert_eq!(at.settle_time_s.value(), Some(3000.0 * H));
    assert_eq!(at.rms_error_deg.value(), Some(0.0));
    let late = run(&entering_at(3001), None);
    let why = late.settle_time_s.reason().expect("not settled");
    assert!(why.contains("less than the dwell of 1 s"), "{why}");
    // Unsettled, the RMS is over the last quarter, which holds one sample outside the band.
    assert!(late.rms_error_deg.value().unwrap() > 0.0);
    // A dwell of its own.
    let short = run(&entering_at(3900), Some(100));
    assert_eq!(short.settle_time_s.value(), Some(3900.0 * H));
    assert!(run(&entering_at(3901), Some(100))
        .settle_time_s
        .value()
        .is_none());
}

/// How a summary is compared by class: in a chaotic run an unsettled channel's settling time is
/// the time the run reached; in a smooth run it is the reason; a diverging run keeps no metric
/// and no stop message, only how and when it stopped.
#[test]
fn an_unsettled_channel_and_a_diverging_run_as_the_comparison_sees_them() {
    use result_compare::{Item, Sensitivity};
    use rlv_sim::summary::{results, Summary};
    let data = |name: &str| -> Summary {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../docs/data")
            .join(format!("{name}.json"));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        serde_json::from_value(v["summary"].clone()).unwrap()
    };
    let s = data("realistic-proposed");
    let i = s
        .channels
        .iter()
        .position(|c| c.settle_time_s.value().is_none())
        .expect("an unsettled channel");
    let path = format!("summary.channels.{}.settle_time_s", s.channels[i].name);
    let chaotic = results(Sensitivity::Chaotic, &s, &[]);
    assert!(
        matches!(chaotic.items().get(&path), Some(Item::Number(t, _)) if *t == s.simulated_time_s)
    );
    let smooth = results(Sensitivity::Smooth, &s, &[]);
    assert!(smooth.items().get(&path).is_none());
    assert!(matches!(
        smooth.items().get(&format!("{path}.unavailable")),
        Some(Item::Text(_))
    ));
    let d = data("theorem-gains-explicit");
    assert!(!d.completed);
    let diverging = results(Sensitivity::Diverging, &d, &[]);
    let keys: Vec<&String> = diverging.items().keys().collect();
    let metric = |k: &&&String| k.starts_with("summary.channels.") && !k.ends_with(".name");
    assert!(!keys.iter().any(|k| metric(&k)), "{keys:?}");
    assert!(
        keys.iter().all(|k| !k.starts_with("summary.moments.")),
        "{keys:?}"
    );
    assert!(
        !keys.iter().any(|k| k.as_str() == "summary.stop.message"),
        "{keys:?}"
    );
    for kept in ["summary.samples", "summary.stop.t_s", "summary.stop.stage"] {
        assert!(keys.iter().any(|k| k.as_str() == kept), "{kept}: {keys:?}");
    }
}
