//! Snapshot tests of the reproduction scenarios: the summary and the trajectory every 2 s,
//! compared with the committed snapshot by the rules of `rlv_sim::regression` for the
//! scenario's `sensitivity` (insta keeps the files; review a change with
//! `INSTA_UPDATE=always cargo test -p workspace-tests --test reproduction` and `git diff`).
//! The comparison holds under a 1e-12 change of the disturbance inputs and fails under a 1 %
//! one. And the paper's claims, checked against the runs.

use rlv_reproduce::claims::{evaluate, more_accurate_than, Verdict};

use rlv_sim::Scenario;
use workspace_tests::{results, run, scenario, snapshot_differences, snapshot_text};

const TRAJECTORY: [&str; 11] = [
    "t_s",
    "alpha_rad",
    "beta_rad",
    "mu_rad",
    "p_radps",
    "q_radps",
    "r_radps",
    "eta1",
    "roll_moment_cmd_nm",
    "pitch_moment_cmd_nm",
    "yaw_moment_cmd_nm",
];

/// Seconds between the trajectory rows in a snapshot.
const EVERY_S: f64 = 2.0;

/// The scenarios with a snapshot: file under `scenarios/` (without `.ron`) and snapshot name.
const SNAPSHOTS: [(&str, &str); 6] = [
    ("paper", "paper"),
    ("paper-smc", "paper-smc"),
    ("paper-surfaces", "paper-surfaces"),
    ("paper-literal", "paper-literal"),
    ("realistic/proposed", "realistic-proposed"),
    ("realistic/surfaces-ndi", "realistic-surfaces-ndi"),
];

fn results_of(s: &Scenario) -> result_compare::Results {
    results(s, &run(s), &TRAJECTORY, EVERY_S)
}

fn check(name: &str) {
    let (file, name) = SNAPSHOTS
        .into_iter()
        .find(|(_, n)| *n == name)
        .expect("a scenario with a snapshot");
    let now = results_of(&scenario(file));
    insta::assert_snapshot!(name, snapshot_text("workspace__reproduction", name, &now));
}

#[test]
fn paper() {
    check("paper");
}

#[test]
fn paper_smc() {
    check("paper-smc");
}

#[test]
fn paper_surfaces() {
    check("paper-surfaces");
}

#[test]
fn paper_literal() {
    check("paper-literal");
}

/// The proposed design with noisy sensors, actuators and delays: the noise streams are part of
/// the snapshot, so a change of the generator or of the seeding moves it.
#[test]
fn realistic_proposed() {
    check("realistic-proposed");
}

/// The surface-mode case the rate-limited surfaces hold: NDI-PI at a quarter of
/// `realistic-ndi`'s bandwidths, with the same devices.
#[test]
fn realistic_surfaces_ndi() {
    check("realistic-surfaces-ndi");
}

#[test]
fn paper_literal_stops_cleanly_and_keeps_its_log() {
    let t = run(&scenario("paper-literal"));
    assert!(!t.summary.completed);
    let stop = t.summary.stop.clone().unwrap().message;
    assert!(stop.contains("t = ") && stop.contains("beta"), "{stop}");
    assert_eq!(
        t.rows.len() as u64,
        t.summary.samples,
        "every sample before the stop is logged"
    );
    assert!(
        t.rows.iter().all(|r| r.iter().all(|v| v.is_finite())),
        "nothing non-finite was logged"
    );
}

#[test]
fn snapshots_hold_when_the_disturbances_move_by_1e_12() {
    for (file, name) in SNAPSHOTS {
        let mut s = scenario(file);
        s.scale_disturbances(1.0 + 1e-12).unwrap();
        let d = snapshot_differences("workspace__reproduction", name, &results_of(&s));
        assert!(d.is_empty(), "{name} moved beyond its rules: {d:#?}");
    }
}

#[test]
fn snapshots_fail_when_the_paper_disturbances_move_by_1_percent() {
    let mut s = scenario("paper");
    s.scale_disturbances(1.01).unwrap();
    let d = snapshot_differences("workspace__reproduction", "paper", &results_of(&s));
    assert!(
        d.iter().any(|d| d.path.starts_with("summary.")),
        "a 1 % change of the disturbances passed the summary snapshot: {d:#?}"
    );
    assert!(
        d.iter().any(|d| d.path.starts_with("trajectory.")),
        "a 1 % change of the disturbances passed the trajectory snapshot: {d:#?}"
    );
}

#[test]
fn claims_of_the_paper_on_the_reproduction() {
    let paper = run(&scenario("paper")).summary;
    let smc = run(&scenario("paper-smc")).summary;
    let verdicts: Vec<(&str, Verdict)> = evaluate(&paper, &smc)
        .iter()
        .map(|c| (c.figures, c.verdict))
        .collect();
    // Fig. 1 (finite-time tracking), Fig. 2 (better than SMC), Fig. 8 (η̇ decreases) and the
    // deflection activity that explains Figs. 7–8 hold on the reproduction; the others hold
    // only in part (see docs/reproduction.md for what was measured).
    assert_eq!(
        verdicts,
        vec![
            ("Fig. 1", Verdict::Holds),
            ("Fig. 2", Verdict::Holds),
            ("Figs. 3, 6", Verdict::Partly),
            ("Figs. 4, 5", Verdict::Partly),
            ("Theorem 1", Verdict::Partly),
            ("Fig. 7", Verdict::Partly),
            ("Fig. 8", Verdict::Holds),
            ("Figs. 7, 8 (cause)", Verdict::Holds),
        ]
    );
}

/// Fig. 2 against the SMC designed by its reaching condition ([28]) in the paper's loop
/// (`realistic/smc-designed.ron` without its devices): still more accurate on every channel;
/// with the devices, the designed SMC tracks better on every channel.
#[test]
fn fig2_against_the_designed_smc_holds_in_the_papers_loop_only() {
    let paper = run(&scenario("paper")).summary;
    let realistic = scenario("realistic/smc-designed");
    let mut ideal = realistic.clone();
    ideal.devices = rlv_scenario::DevicesSpec::default();
    let claim = |baseline: &Scenario| {
        more_accurate_than(&paper, &run(baseline).summary, "designed SMC", "its").verdict
    };
    assert_eq!(claim(&ideal), Verdict::Holds);
    let proposed = run(&scenario("realistic/proposed")).summary;
    let designed = run(&realistic).summary;
    assert_eq!(
        more_accurate_than(&proposed, &designed, "designed SMC", "its").verdict,
        Verdict::DoesNotHold
    );
}
