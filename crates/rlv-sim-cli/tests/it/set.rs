//! `--set PATH=VALUE`: a field changed on the command line gives the run of a file with that
//! change, bit for bit; a bad setting is refused naming it, before anything runs.

use crate::common::*;

/// The summary without the fields that measure the machine (wall time).
fn summary(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("performance");
    v
}

#[test]
fn a_run_with_settings_is_the_run_of_the_file_with_those_fields() {
    let dir = temp("set-equal");
    let sets = [
        "duration_s=0.5",
        "initial.beta_deg=2.0",
        "controller.derivative=AsPrinted",
        "filter=FirstOrder(tau_s: 0.05)",
    ];
    let mut args = vec!["run", "scenarios/paper.ron", "--format", "none", "--out"];
    let a = dir.join("a");
    args.push(a.to_str().unwrap());
    for s in &sets {
        args.extend(["--set", s]);
    }
    let (code, out, err) = rlv_sim(&args);
    assert_eq!(code, 0, "{out}{err}");
    // The same change written as a layer over paper.ron.
    let layer = dir.join("changed.ron");
    std::fs::write(dir.join("paper.ron"), paper()).unwrap();
    std::fs::write(
        &layer,
        r#"(
    base: "paper.ron",
    duration_s: 0.5,
    initial: (
        altitude_m: 30000.0, velocity_mps: 2400.0, flight_path_deg: -1.0, heading_deg: 0.0,
        latitude_deg: 0.0, longitude_deg: 0.0,
        alpha_deg: 5.62, beta_deg: 2.0, bank_deg: -5.46, rates_degps: (0.0, 0.0, 0.0),
    ),
    filter: FirstOrder(tau_s: 0.05),
)"#,
    )
    .unwrap();
    let b = dir.join("b");
    let (code, out, err) = rlv_sim(&[
        "run",
        layer.to_str().unwrap(),
        "--format",
        "none",
        "--set",
        "controller.SuperTwisting.derivative=AsPrinted",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert_eq!(summary(&a), summary(&b));
    // And the settings did change the run.
    let c = dir.join("c");
    let (code, _, err) = rlv_sim(&[
        "run",
        "scenarios/paper.ron",
        "--format",
        "none",
        "--set",
        "duration_s=0.5",
        "--out",
        c.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(summary(&a), summary(&c));
}

#[test]
fn a_bad_setting_is_refused_by_name_before_anything_runs() {
    let dir = temp("set-bad");
    let out = dir.join("never");
    // (setting, words of the message)
    let cases: &[(&str, &[&str])] = &[
        ("initial.beta_deg", &["PATH=VALUE"]),
        (
            "controller.derivative=Printed",
            &["--set", "controller.SuperTwisting.derivative", "AsPrinted"],
        ),
        ("sample_time_s=-1", &["sample_time_s", "> 0"]),
        ("initial.gamma_deg=1", &["gamma_deg", "beta_deg"]),
    ];
    for (set, words) in cases {
        let (code, stdout, err) = rlv_sim(&[
            "run",
            "scenarios/paper.ron",
            "--out",
            out.to_str().unwrap(),
            "--set",
            set,
        ]);
        assert_eq!(code, 2, "{set}: {stdout}{err}");
        for w in *words {
            assert!(err.contains(w), "{set}: `{w}` missing from: {err}");
        }
        assert!(!out.exists(), "{set}: the run wrote {}", out.display());
    }
    // `check` takes the same settings, and refuses them on a campaign file.
    let (code, stdout, err) = rlv_sim(&[
        "check",
        "scenarios/paper.ron",
        "--set",
        "observer=None",
        "--set",
        "filter=FirstOrder(tau_s: 0.02)",
        "--set",
        "controller=ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01), inner: (k: 30.0, rho: 8.0, phi: 0.02))",
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    let (code, _, err) = rlv_sim(&[
        "check",
        "scenarios/campaigns/paper.ron",
        "--set",
        "initial.beta_deg=1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--set applies to a scenario"), "{err}");
}
