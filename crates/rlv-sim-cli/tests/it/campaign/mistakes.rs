//! Mistakes refused before anything runs, with the place, the field and the fix: bad
//! campaigns, thread counts out of range, folders of someone else's files, more runs than a
//! Latin hypercube plans.

use super::*;

/// Mistakes, each refused before a run with the place, the field and the fix.
const MISTAKES: &[(&str, &str, &str)] = &[
    (
        "unknown field",
        r#"path: "initial.beta_deg""#,
        r#"path: "initial.beta""#,
    ),
    (
        "range at an end",
        "low: 20.0, high: 35.0",
        "low: 20.0, high: 95.0",
    ),
    (
        "metric pattern",
        "channels.*.max_error_deg",
        "channels.*.max_err",
    ),
    (
        "design name",
        r#"only: ["realistic-proposed"]"#,
        r#"only: ["proposed"]"#,
    ),
    ("schema", "runs: 6,", "runs: 0,"),
    ("duplicate name", r#"(name: "dw""#, r#"(name: "beta0""#),
    ("missing scenario", r#""smc.ron"]"#, r#""smc2.ron"]"#),
    ("not a number", r#"path: "devices.seed""#, r#"path: "name""#),
    ("negative std", "std: 3.0e5", "std: -3.0e5"),
    (
        "bounds inverted",
        "low: 20.0, high: 35.0",
        "low: 35.0, high: 20.0",
    ),
    (
        "one field twice",
        r#"path: "disturbances.d_w_amplitude_ftlbf", distribution: TruncatedNormal(mean: 1.0e6, std: 3.0e5, low: 0.2e6, high: 2.0e6)"#,
        r#"path: "initial.beta_deg", distribution: Uniform(low: 21.0, high: 30.0)"#,
    ),
    (
        "continuous on a whole number",
        r#"path: "devices.seed", distribution: Seed"#,
        r#"path: "devices.seed", distribution: Uniform(low: 1.0, high: 5.0)"#,
    ),
    ("negative seed", "seed: 11,", "seed: -1,"),
    (
        "no dispersion",
        r#"dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
        (name: "dw", path: "disturbances.d_w_amplitude_ftlbf", distribution: TruncatedNormal(mean: 1.0e6, std: 3.0e5, low: 0.2e6, high: 2.0e6)),
        (name: "noise", path: "devices.seed", distribution: Seed),
        (name: "mode1", path: "disturbances.mode_frequency_scale[0]", distribution: LogUniform(low: 0.8, high: 1.25)),
        (name: "l0", path: "controller.outer_surface.l0", distribution: Uniform(low: 0.9, high: 1.0), only: ["realistic-proposed"]),
    ],"#,
        "dispersions: [],",
    ),
    ("empty only", r#"only: ["realistic-proposed"]"#, "only: []"),
    (
        "inert field",
        r#"path: "disturbances.mode_frequency_scale[0]""#,
        r#"path: "disturbances.aero_scale[4]""#,
    ),
    (
        "size past a limit",
        r#"path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)"#,
        r#"path: "plant_substeps", distribution: Choice([1.0, 5000.0])"#,
    ),
    (
        "normal on a size field",
        r#"path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)"#,
        r#"path: "sample_time_s", distribution: Normal(mean: 0.001, std: 0.0001)"#,
    ),
];

#[test]
fn bad_campaigns_name_the_field_and_the_fix() {
    let expected: &[&[&str]] = &[
        &["dispersion `beta0`", "initial.beta"],
        &["dispersion `beta0`", "the value 95"],
        &[
            "requirements[1].metric",
            "channels.*.max_err",
            "matches no summary metric",
        ],
        &[
            "dispersions[4].only",
            "`proposed` is not a design",
            "realistic-proposed",
        ],
        &["campaign.ron:4:", "runs", "1 to 10000000"],
        &["dispersions[1].name", "`beta0` is used twice"],
        &["scenarios[1]", "smc2.ron"],
        &["dispersion `noise`", "`name`", "not a number"],
        &[
            "campaign.ron:8:",
            "distribution",
            "`std` is -300000: it must be above 0",
        ],
        &[
            "campaign.ron:7:",
            "distribution",
            "`low` (35) must be below `high` (20)",
        ],
        &[
            "dispersions[1].path",
            "`initial.beta_deg` is dispersed by `beta0` too in design",
            "give each field one dispersion",
        ],
        &[
            "dispersion `noise`",
            "is a whole number",
            "disperse a whole-number field with Choice of whole numbers, or Seed",
        ],
        &["campaign.ron:5:", "field `seed`", "does not fit this field"],
        &[
            "field `dispersions`",
            "is empty",
            "disperse at least one field",
        ],
        &[
            "campaign.ron:11:",
            "`only: []` selects no design",
            "leave `only` out",
        ],
        &[
            "dispersions[3].path",
            "has no effect in design",
            "disperse `disturbances.moment_effectiveness[1]` instead",
        ],
        &[
            "dispersions[0].distribution",
            "`plant_substeps` = 5000 at the upper end",
            "more than the limit of 1000",
            "Narrow the distribution",
        ],
        &[
            "dispersions[0].distribution",
            "has no ends",
            "use a bounded distribution",
        ],
    ];
    assert_eq!(
        MISTAKES.len(),
        expected.len(),
        "one list of fragments per mistake"
    );
    for ((what, from, to), fragments) in MISTAKES.iter().zip(expected) {
        assert!(
            CAMPAIGN.contains(from),
            "{what}: the test's campaign lacks {from}"
        );
        let d = setup(
            &format!("bad-{}", what.replace(' ', "-")),
            &CAMPAIGN.replacen(from, to, 1),
        );
        let (c, o, e) = rlv_sim_in(&d, &["check", "campaign.ron"]);
        assert_eq!(c, 2, "{what}: {o}{e}");
        for f in *fragments {
            assert!(e.contains(f), "{what}: `{f}` not in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        let (c, _, e2) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "x"]);
        assert_eq!(c, 2, "{what}: {e2}");
        assert!(
            !d.join("x/runs.csv").exists(),
            "{what}: a refused campaign wrote results"
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn thread_counts_out_of_range_are_refused_before_anything_is_written() {
    let d = setup("jobs", CAMPAIGN);
    for jobs in ["0", "1025", "100000", "-1", "two"] {
        let (c, _, e) = rlv_sim_in(
            &d,
            &[
                "campaign",
                "campaign.ron",
                "--out",
                "x",
                &format!("--jobs={jobs}"),
            ],
        );
        assert_eq!(c, 2, "--jobs {jobs}: {e}");
        assert!(e.contains("from 1 to 1024"), "--jobs {jobs}: {e}");
        assert!(!d.join("x").exists(), "--jobs {jobs} wrote results");
    }
    // The library refuses them too (for callers such as the Python package), before writing.
    let p = rlv_campaign::Prepared::load(&d.join("campaign.ron")).unwrap();
    let options = rlv_campaign::Options {
        runs: Some(2),
        jobs: rlv_campaign::MAX_JOBS + 1,
        shard: None,
        started: None,
    };
    let e = rlv_campaign::run_campaign(
        &p,
        "campaign.ron",
        &d.join("y"),
        options,
        &mut |_| {},
        &|| rlv_campaign::Halt::No,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("give at most 1024"), "{e}");
    assert!(!d.join("y").exists(), "a refused campaign wrote results");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_folder_that_holds_files_of_no_campaign_is_not_overwritten() {
    let d = setup("foreign", CAMPAIGN);
    let run = |out: &str| {
        rlv_sim_in(
            &d,
            &["campaign", "campaign.ron", "--out", out, "--runs", "2"],
        )
    };
    // A user's own runs.csv, and a kept trajectory of no campaign: refused, left as they were.
    for (file, text) in [
        ("mine/runs.csv", "my,own\n1,2\n"),
        ("theirs/trajectories/run.parquet", "not ours"),
    ] {
        let path = d.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
        let folder = file.split('/').next().unwrap();
        let (c, _, e) = run(folder);
        assert_eq!(c, 2, "{file}: {e}");
        assert!(e.contains("no campaign manifest.json"), "{file}: {e}");
        assert!(e.contains("give a new or empty folder"), "{file}: {e}");
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            text,
            "{file} was changed"
        );
        assert!(!d.join(folder).join("manifest.json").exists());
    }
    // An empty path (the command line refuses it before; the library is called with it from
    // Python).
    let p = rlv_campaign::Prepared::load(&d.join("campaign.ron")).unwrap();
    let options = rlv_campaign::Options {
        runs: Some(1),
        jobs: 1,
        shard: None,
        started: None,
    };
    let e = rlv_campaign::run_campaign(
        &p,
        "campaign.ron",
        Path::new(""),
        options,
        &mut |_| {},
        &|| rlv_campaign::Halt::No,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("empty path"), "{e}");
    // A new folder, a campaign's own results again, and a folder of other files are accepted;
    // the other files stay.
    let (c, _, e) = run("ok");
    assert_eq!(c, 0, "{e}");
    std::fs::write(d.join("ok/notes.txt"), "keep").unwrap();
    let (c, _, e) = run("ok");
    assert_eq!(c, 0, "a campaign's own folder: {e}");
    assert_eq!(
        std::fs::read_to_string(d.join("ok/notes.txt")).unwrap(),
        "keep"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_latin_hypercube_campaign_refuses_more_runs_than_planned() {
    let c = CAMPAIGN.replace("seed: 11,", "seed: 11, sampling: LatinHypercube,");
    let d = setup("lhs", &c);
    let (code, _, e) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "x", "--runs", "7"],
    );
    assert_eq!(code, 2);
    assert!(e.contains("more than the 6 planned runs"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
