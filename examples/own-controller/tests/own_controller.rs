//! The template's controller on the paper's case and on the realistic loop, and the built-in
//! controller through the same entry point.
//!
//! The bounds below were measured with `Gains::PAPER_CASE` (`cargo run -p own-controller`
//! prints the same numbers) and are set at about twice the measured values: far enough that a
//! change of rounding or of a dependency does not trip them, close enough that a broken law
//! does (without the observer's estimates the ideal loop's μ error is 0.032 deg, and without
//! them and the integral the errors are 1.5 to 9 deg).

use cascade_sim::Status;
use own_controller::{workspace_file, CascadedPdPi, GainError, Gains};
use rlv_sim::summary::{Metric, Summary};
use rlv_sim::{run_scenario, run_scenario_with, Built, Scenario};

/// A scenario of the workspace, built.
fn built(file: &str) -> Built {
    Scenario::load_and_build(&workspace_file(file)).expect("the scenario builds")
}

/// The template's controller for a built scenario, with the paper case's gains.
fn controller(built: &Built) -> CascadedPdPi {
    CascadedPdPi::new(Gains::PAPER_CASE, built.plant.vehicle().inertia).expect("valid gains")
}

/// A metric's value, failing with its reason when it has none.
fn value(m: &Metric, what: &str) -> f64 {
    m.value()
        .unwrap_or_else(|| panic!("{what} has no value: {:?}", m.reason()))
}

/// Checks that the run completed and every channel settled within `settle_s` with an RMS error
/// below `rms_deg` (per channel α, β, μ).
fn check(s: &Summary, settle_s: [f64; 3], rms_deg: [f64; 3]) {
    assert!(s.completed, "the run stopped: {:?}", s.stop);
    assert_eq!(s.samples, 40_000);
    for (i, c) in s.channels.iter().enumerate() {
        let settle = value(&c.settle_time_s, &format!("{}.settle_time_s", c.name));
        let rms = value(&c.rms_error_deg, &format!("{}.rms_error_deg", c.name));
        assert!(settle < settle_s[i], "{} settles at {settle} s", c.name);
        assert!(rms < rms_deg[i], "{}.rms_error_deg = {rms}", c.name);
    }
}

#[test]
fn the_pd_pi_cascade_tracks_the_paper_case() {
    let b = built("scenarios/paper.ron");
    let report = run_scenario_with(&b, controller(&b), &mut (), &mut ());
    // Measured: settle 0.874, 2.684, 0.724 s; rms_error_deg 0.0081, 0.0081, 0.0079 deg
    // (the scenario's super-twisting design: 0.0038, 0.0021, 0.0075 deg).
    check(&report.summary, [2.0, 5.0, 2.0], [0.016; 3]);
}

#[test]
fn the_pd_pi_cascade_tracks_through_sensors_actuators_and_delays() {
    let b = built("scenarios/realistic/proposed.ron");
    let report = run_scenario_with(&b, controller(&b), &mut (), &mut ());
    // Measured: settle 0.804, 2.775, 0.764 s; rms_error_deg 0.0129, 0.0134, 0.0138 deg (the
    // noise of the readings; the scenario's own design does not settle in this loop: 0.13,
    // 0.08, 0.19 deg over the last quarter).
    check(&report.summary, [2.0, 5.0, 2.0], [0.026; 3]);
}

/// The built-in controller through `run_scenario_with` is `run_scenario`, bit for bit: every
/// number of the summary (`Debug` prints each float exactly) and the final state. The realistic
/// loop has noise, quantization and delays, where any reordering would show.
#[test]
fn the_built_in_controller_through_run_scenario_with_is_run_scenario() {
    for file in ["scenarios/paper.ron", "scenarios/realistic/proposed.ron"] {
        let b = built(file);
        let with = run_scenario_with(&b, b.controller, &mut (), &mut ());
        let plain = run_scenario(&b, &mut ());
        assert_eq!(
            format!("{:?}", with.summary),
            format!("{:?}", plain.summary)
        );
        let bits = |r: &rlv_sim::RunReport| r.final_state.map(f64::to_bits);
        assert_eq!(bits(&with), bits(&plain), "{file}");
    }
}

/// Stepping the lock-step simulation with the controller gives the whole run's bits, and the
/// model's F_w at a sample is the inverse of the nominal inertia the controller was given.
#[test]
fn stepping_gives_the_run_and_the_inertia_is_the_model_s() {
    let mut b = built("scenarios/paper.ron");
    b.timing.duration = 0.5;
    let whole = run_scenario_with(&b, controller(&b), &mut (), &mut ());
    let mine = controller(&b);
    let mut sim = b.simulation_with(&mine).expect("the controller starts");
    assert_eq!(sim.step(), Status::Running);
    let f_w = sim.last().expect("a sample").seen.terms.f_w;
    let identity = b.plant.vehicle().inertia * f_w;
    assert!(
        (identity - cascade_core::Mat3::identity()).amax() < 1e-12,
        "{identity}"
    );
    assert_eq!(sim.run_to_end(&mut ()), Status::Finished);
    assert_eq!(
        sim.state().map(f64::to_bits),
        whole.final_state.map(f64::to_bits)
    );
}

#[test]
fn a_gain_out_of_range_is_refused_with_its_name() {
    let inertia = built("scenarios/paper.ron").plant.vehicle().inertia;
    let gains = Gains {
        k_w: f64::NAN,
        ..Gains::PAPER_CASE
    };
    let err = CascadedPdPi::new(gains, inertia).unwrap_err();
    assert!(matches!(err, GainError::OutOfRange { name: "k_w", .. }));
    assert_eq!(err.to_string(), "k_w = NaN must be finite and > 0");
}

/// The template's campaign: the PD/PI flies `pd-pi` beside the paper's design on the same
/// dispersed cases, meets the campaign's requirements in its first runs, is named in the
/// manifest, and its rows rerun bit for bit with the same controller.
#[test]
fn the_pd_pi_cascade_flies_a_campaign_design() {
    use own_controller::{supplied, CAMPAIGN_DESIGN};
    use rlv_campaign::{rerun_with, run_campaign, Halt, Options, Prepared};
    let file = workspace_file("examples/own-controller/campaign/campaign.ron");
    let controllers = || supplied(CAMPAIGN_DESIGN, Gains::PAPER_CASE);
    let p = Prepared::load_with(&file, controllers()).expect("the campaign is checked");
    let out = std::env::temp_dir().join(format!("own-controller-campaign-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let options = Options {
        runs: Some(4),
        ..Options::default()
    };
    let o = run_campaign(&p, "campaign.ron", &out, options, &mut |_| {}, &|| Halt::No)
        .expect("the campaign runs");
    let (paper, pd_pi) = (&o.manifest.tallies[0], &o.manifest.tallies[1]);
    assert_eq!(
        (pd_pi.design.as_str(), pd_pi.runs, pd_pi.passed),
        ("pd-pi", 4, 4)
    );
    assert_eq!((paper.design.as_str(), paper.passed), ("paper", 4));
    let named = &o.manifest.controllers;
    assert_eq!(named.len(), 1);
    assert_eq!(named[0].design, "pd-pi");
    assert!(
        named[0]
            .controller
            .contains("cascaded PD/PI, k_omega 2 1/s"),
        "{named:?}"
    );
    let again = rerun_with(&out, 1, Some("pd-pi"), Some(&file), controllers()).expect("reruns");
    assert!(
        again[0].differences.is_empty(),
        "{:?}",
        again[0].differences
    );
    // Results that hold a supplied design are not rerun without it, not even their other
    // designs: the manifest's controllers must be the call's.
    let refused = rlv_campaign::rerun(&out, 1, Some("paper"), Some(&file)).unwrap_err();
    assert!(
        refused.to_string().contains("supplied by the caller"),
        "{refused}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
