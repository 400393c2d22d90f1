//! The `rlv-sim` command: run writes its files, check prints the audit, bad input gives a
//! clear message and a non-zero exit code, never a panic.

use crate::common::*;

#[test]
fn run_writes_the_trajectory_and_the_summary() {
    let dir = temp("run");
    // A 2 s version of paper.ron keeps the test short.
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 2.0");
    let scen = dir.join("short.ron");
    std::fs::write(&scen, text).unwrap();
    let out = dir.join("out");
    let (code, stdout, stderr) = rlv_sim(&[
        "run",
        scen.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in [
        "t_s",
        "h_m",
        "v_mps",
        "gamma_rad",
        "chi_rad",
        "alpha_rad",
        "beta_rad",
        "mu_rad",
        "p_radps",
        "q_radps",
        "r_radps",
        "alpha_cmd_rad",
        "beta_cmd_rad",
        "mu_cmd_rad",
        "eta1",
        "eta2",
        "eta3",
        "eta1_dot",
        "eta2_dot",
        "eta3_dot",
        "roll_moment_cmd_nm",
        "pitch_moment_cmd_nm",
        "yaw_moment_cmd_nm",
        "delta_a_rad",
        "delta_f_rad",
        "delta_t_rad",
        "d_omega1",
        "d_omega2",
        "d_omega3",
        "d_omega_hat1",
        "d_omega_hat2",
        "d_omega_hat3",
        "d_w1",
        "d_w2",
        "d_w3",
        "d_w_hat1",
        "d_w_hat2",
        "d_w_hat3",
        "rho_kgpm3",
        "mach",
        "qbar_pa",
    ] {
        assert!(header.contains(&col), "column {col} missing");
    }
    assert_eq!(
        csv.lines().count(),
        1 + 200,
        "header plus one row every 10 ms for 2 s"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], true);
    assert!(summary["performance"]["real_time_factor"].as_f64().unwrap() > 1.0);
    assert_eq!(summary["channels"].as_array().unwrap().len(), 3);
}

#[test]
fn a_stopped_run_exits_1_and_still_writes_its_files() {
    let out = temp("literal");
    let (code, _, stderr) = rlv_sim(&[
        "run",
        "scenarios/paper-literal.ron",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("stopped early") && stderr.contains("beta"),
        "{stderr}"
    );
    assert!(
        std::fs::read_to_string(out.join("trajectory.csv"))
            .unwrap()
            .lines()
            .count()
            > 1
    );
    assert!(std::fs::read_to_string(out.join("summary.json"))
        .unwrap()
        .contains("\"completed\": false"));
}

#[test]
fn check_prints_every_condition_of_theorems_1_to_4() {
    let (code, stdout, _) = rlv_sim(&["check", "scenarios/paper.ron"]);
    assert_eq!(code, 0);
    for t in ["Theorem 1", "Theorem 2", "Theorem 3", "Theorem 4"] {
        assert!(stdout.contains(t), "{t} missing:\n{stdout}");
    }
    assert!(
        stdout.contains("[FAILS] α_w = 3.500000 >= d̄_w = 7.190000"),
        "{stdout}"
    );
}

#[test]
fn bad_scenarios_give_file_line_column_and_field() {
    let dir = temp("bad");
    let good = std::fs::read_to_string(root().join("scenarios/paper.ron")).unwrap();
    let cases = [
        (
            "unknown-field.ron",
            good.replacen("duration_s: 40.0,", "duration_s: 40.0, colour: 3,", 1),
            "colour",
        ),
        (
            "negative-time.ron",
            good.replacen("sample_time_s: 0.001", "sample_time_s: -0.001", 1),
            "field `sample_time_s`: -0.001 must be a finite time > 0 s",
        ),
        (
            "singular-beta.ron",
            good.replacen("beta_deg: 28.65", "beta_deg: 90.0", 1),
            "initial.beta_deg",
        ),
        (
            "bad-gain.ron",
            good.replacen("p: 3.0, q: 2.0", "p: 1.0, q: 2.0", 1),
            "in the attitude observer",
        ),
        (
            "nan.ron",
            good.replacen("altitude_m: 30000.0", "altitude_m: NaN", 1),
            "field `initial.altitude_m`: NaN must be in [0, 120000] m",
        ),
        (
            "truncated.ron",
            good[..good.len() / 2].to_owned(),
            "truncated.ron:",
        ),
    ];
    for (file, text, needle) in cases {
        let p = dir.join(file);
        std::fs::write(&p, text).unwrap();
        let o = dir.join("o");
        for args in [
            vec!["check", p.to_str().unwrap()],
            vec!["run", p.to_str().unwrap(), "--out", o.to_str().unwrap()],
        ] {
            let cmd = args[0];
            let (code, _, stderr) = rlv_sim(&args);
            assert_eq!(code, 2, "{cmd} {file}: {stderr}");
            assert!(
                stderr.contains(needle) && stderr.contains(file),
                "{cmd} {file}: expected `{needle}` in {stderr}"
            );
            assert!(
                has_line_column(&stderr, file),
                "{cmd} {file}: no {file}:LINE:COLUMN in {stderr}"
            );
            assert!(!stderr.contains("panicked"), "{stderr}");
        }
    }
    let (code, _, stderr) = rlv_sim(&["check", "no/such/file.ron"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no/such/file.ron"), "{stderr}");
    // The OS's words once: the scenario's error does not repeat the cause it carries.
    let os = std::io::Error::from_raw_os_error(2).to_string();
    assert_eq!(stderr.matches(&os).count(), 1, "{stderr}");
}

/// Whether `stderr` contains `FILE:LINE:COLUMN: `.
fn has_line_column(stderr: &str, file: &str) -> bool {
    stderr.match_indices(&format!("{file}:")).any(|(i, m)| {
        let mut parts = stderr[i + m.len()..].splitn(3, ':');
        let mut number = || {
            parts
                .next()
                .is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
        };
        number() && number()
    })
}

#[test]
fn every_shipped_scenario_is_valid() {
    let mut files = vec![];
    // `check` takes scenarios and campaigns alike.
    for dir in [
        "scenarios",
        "scenarios/gain-study",
        "scenarios/realistic",
        "scenarios/campaigns",
    ] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "ron") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 14);
    for f in files {
        let (code, stdout, stderr) = rlv_sim(&["check", f.to_str().unwrap()]);
        assert_eq!(code, 0, "{}: {stdout}{stderr}", f.display());
    }
}

#[test]
fn help_and_version_work_and_stray_arguments_are_refused() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["run", "--help"],
        &["check", "--help"],
        &["run", "--version"],
        &["check", "--version"],
    ] {
        let (code, stdout, stderr) = rlv_sim(args);
        assert_eq!(code, 0, "{args:?}: {stderr}");
        assert!(stdout.contains("rlv-sim"), "{args:?}: {stdout}");
    }
    for args in [
        &["check", "scenarios/paper.ron", "extra"][..],
        &["check", "scenarios/paper.ron", "--chek"],
        &["run", "scenarios/paper.ron"],
        &["frobnicate"],
        &[],
    ] {
        let (code, stdout, stderr) = rlv_sim(args);
        assert_eq!(code, 2, "{args:?} is refused: {stdout} {stderr}");
        assert!(stderr.contains("Usage"), "{args:?}: {stderr}");
    }
}
