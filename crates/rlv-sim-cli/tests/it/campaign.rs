//! Campaigns through the `rlv-sim` command: the same bytes for any thread count, a prefix is
//! the same runs, a rerun reproduces its row bit for bit, the tables agree, bad campaigns are
//! refused before anything runs with the field and the fix.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

use arrow_array::{Array, Float32Array, Float64Array, StringArray, UInt64Array};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// A fresh folder with two short designs (the realistic proposed design and the designed SMC,
/// 1 s each) and a campaign over them.
fn setup(name: &str, campaign: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (file, out) in [
        ("scenarios/realistic/proposed.ron", "proposed.ron"),
        ("scenarios/realistic/smc-designed.ron", "smc.ron"),
    ] {
        let text = std::fs::read_to_string(root().join(file))
            .unwrap()
            .replace("duration_s: 40.0", "duration_s: 1.0");
        std::fs::write(d.join(out), text).unwrap();
    }
    std::fs::write(d.join("campaign.ron"), campaign).unwrap();
    d
}

const CAMPAIGN: &str = r#"Campaign(
    name: "test",
    scenarios: ["proposed.ron", "smc.ron"],
    runs: 6,
    seed: 11,
    dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
        (name: "dw", path: "disturbances.d_w_amplitude_ftlbf", distribution: TruncatedNormal(mean: 1.0e6, std: 3.0e5, low: 0.2e6, high: 2.0e6)),
        (name: "noise", path: "devices.seed", distribution: Seed),
        (name: "mode1", path: "disturbances.mode_frequency_scale[0]", distribution: LogUniform(low: 0.8, high: 1.25)),
        (name: "l0", path: "controller.outer_surface.l0", distribution: Uniform(low: 0.9, high: 1.0), only: ["realistic-proposed"]),
    ],
    requirements: [
        Completes(name: "completes"),
        AtMost(name: "tight", metric: "channels.*.max_error_deg", limit: 0.5),
    ],
    retention: (series_every_s: 0.1, worst: 1, worst_by: "channels.*.rms_error_deg", failures: 2),
)"#;

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_campaign_is_the_same_bytes_on_one_or_two_threads_and_a_prefix_is_the_same_runs() {
    let d = setup("jobs", CAMPAIGN);
    // A trajectory kept by an earlier campaign in the same folder is removed.
    let (c0, o0, e0) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "one", "--runs", "2"],
    );
    assert_eq!(c0, 0, "{o0}{e0}");
    std::fs::write(d.join("one/trajectories/old-run000099.parquet"), b"stale").unwrap();
    let (c1, o1, e1) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "one", "--jobs", "1"],
    );
    assert_eq!(c1, 0, "{o1}{e1}");
    assert!(o1.contains("6 of 6 runs"), "{o1}");
    let (c2, o2, e2) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "two", "--jobs", "2"],
    );
    assert_eq!(c2, 0, "{o2}{e2}");
    for f in ["runs.csv", "runs.parquet", "series.parquet"] {
        assert!(
            read(&d.join("one").join(f)) == read(&d.join("two").join(f)),
            "{f} differs between 1 and 2 threads"
        );
    }
    // The manifests differ only in their wall time.
    let m = |dir: &str| {
        let mut v: serde_json::Value =
            serde_json::from_slice(&read(&d.join(dir).join("manifest.json"))).unwrap();
        assert!(v["wall_time_s"].as_f64().is_some());
        v["wall_time_s"] = serde_json::Value::Null;
        v
    };
    assert_eq!(m("one"), m("two"));
    assert_eq!(m("one")["runs_done"], 6);

    // --runs 3: the first three runs, the same rows.
    let (c3, o3, e3) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "three", "--runs", "3"],
    );
    assert_eq!(c3, 0, "{o3}{e3}");
    let full = String::from_utf8(read(&d.join("one/runs.csv"))).unwrap();
    let part = String::from_utf8(read(&d.join("three/runs.csv"))).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    assert_eq!(part.lines().count(), 1 + 3 * 2);
    assert_eq!(part.lines().collect::<Vec<_>>(), lines[..7].to_vec());

    // Rows in run order, each design once per run; the design-only dispersion drawn for both.
    let mut reader = csv::Reader::from_reader(full.as_bytes());
    let header = reader.headers().unwrap().clone();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no column {n}: {header:?}"))
    };
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 12);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[col("run")], (i / 2).to_string());
        let beta: f64 = r[col("d.beta0")].parse().unwrap();
        assert!((20.0..=35.0).contains(&beta));
        let seed: f64 = r[col("d.noise")].parse().unwrap();
        assert_eq!(seed.fract(), 0.0);
        let pass = &r[col("pass")] == "true";
        assert_eq!(
            pass,
            &r[col("req.completes")] == "true" && &r[col("req.tight")] == "true"
        );
    }
    assert_eq!(&rows[0][col("design")], "realistic-proposed");
    assert_eq!(&rows[1][col("design")], "realistic-smc-designed");
    assert_eq!(
        rows[0][col("d.beta0")],
        rows[1][col("d.beta0")],
        "the designs of a run share its values"
    );
    for c in [
        "m.channels.alpha.rms_error_deg",
        "m.moments.roll.total_variation_nm",
        "m.elastic.eta1.peak",
    ] {
        col(c);
    }

    // The Parquet table holds the CSV's values, bit for bit.
    let file = std::fs::File::open(d.join("one/runs.parquet")).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut n = 0;
    for batch in reader {
        let batch = batch.unwrap();
        let runs = batch
            .column_by_name("run")
            .unwrap()
            .as_any()
            .downcast_ref::<UInt64Array>()
            .unwrap();
        let designs = batch
            .column_by_name("design")
            .unwrap()
            .as_any()
            .downcast_ref::<StringArray>()
            .unwrap();
        let rms = batch
            .column_by_name("m.channels.beta.rms_error_deg")
            .unwrap()
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap();
        for i in 0..batch.num_rows() {
            let r = &rows[n];
            assert_eq!(runs.value(i).to_string(), &r[col("run")]);
            assert_eq!(designs.value(i), &r[col("design")]);
            let text = &r[col("m.channels.beta.rms_error_deg")];
            if text.is_empty() {
                assert!(rms.is_null(i));
            } else {
                assert_eq!(
                    rms.value(i).to_bits(),
                    text.parse::<f64>().unwrap().to_bits()
                );
            }
            n += 1;
        }
    }
    assert_eq!(n, rows.len());

    // The worst run of each design (largest RMS error over the channels) is kept at full
    // rate, as a failure or as the worst.
    let manifest = m("one");
    let kept = manifest["retained"].as_array().unwrap();
    for design in ["realistic-proposed", "realistic-smc-designed"] {
        let score = |r: &csv::StringRecord| {
            ["alpha", "beta", "mu"]
                .iter()
                .map(|c| {
                    r[col(&format!("m.channels.{c}.rms_error_deg"))]
                        .parse::<f64>()
                        .unwrap_or(f64::INFINITY)
                })
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let worst = rows
            .iter()
            .filter(|r| &r[col("design")] == design)
            .max_by(|a, b| score(a).total_cmp(&score(b)).then(b[0].cmp(&a[0])))
            .unwrap();
        assert!(
            kept.iter()
                .any(|k| k["design"] == design && k["run"].as_u64() == worst[0].parse().ok()),
            "{design}: run {} is the worst and is not kept: {kept:?}",
            &worst[0]
        );
    }
    for k in kept {
        assert!(
            d.join("one").join(k["file"].as_str().unwrap()).is_file(),
            "{k}"
        );
    }
    assert!(!d.join("one/trajectories/old-run000099.parquet").exists());
    let files = std::fs::read_dir(d.join("one/trajectories"))
        .unwrap()
        .count();
    assert_eq!(
        files,
        kept.len(),
        "only the kept trajectories are in the folder"
    );

    // The coarse series of a kept run are its full-rate trajectory every 0.1 s, the nine
    // channels rounded to the nearest Float32 (the time axis in full).
    let series = read_batches(&d.join("one/series.parquet"));
    let k = &kept[0];
    let (run, design) = (k["run"].as_u64().unwrap(), k["design"].as_str().unwrap());
    let trajectory = read_batches(&d.join("one").join(k["file"].as_str().unwrap()));
    let full = |name: &str| -> Vec<f64> {
        trajectory
            .iter()
            .flat_map(|b| {
                let c = b.column_by_name(name).unwrap();
                let c: &Float64Array = c.as_any().downcast_ref().unwrap();
                c.values().to_vec()
            })
            .collect()
    };
    let t_full = full("t_s");
    let deg = |a: &str, c: &str| -> Vec<f64> {
        full(a)
            .iter()
            .zip(full(c))
            .map(|(x, r)| (x - r).to_degrees())
            .collect()
    };
    let expected: [(&str, Vec<f64>); 9] = [
        ("error_alpha_deg", deg("alpha_rad", "alpha_cmd_rad")),
        ("error_beta_deg", deg("beta_rad", "beta_cmd_rad")),
        ("error_mu_deg", deg("mu_rad", "mu_cmd_rad")),
        ("moment_roll_nm", full("roll_moment_cmd_nm")),
        ("moment_pitch_nm", full("pitch_moment_cmd_nm")),
        ("moment_yaw_nm", full("yaw_moment_cmd_nm")),
        ("eta1", full("eta1")),
        ("eta2", full("eta2")),
        ("eta3", full("eta3")),
    ];
    let mut compared = 0;
    for b in &series {
        assert_eq!(
            b.schema().field_with_name("t_s").unwrap().data_type(),
            &DataType::Float64
        );
        let runs: &UInt64Array = b.column(0).as_any().downcast_ref().unwrap();
        let designs: &StringArray = b.column(1).as_any().downcast_ref().unwrap();
        let t: &Float64Array = b.column(2).as_any().downcast_ref().unwrap();
        for i in 0..b.num_rows() {
            if runs.value(i) != run || designs.value(i) != design {
                continue;
            }
            let j = t_full.iter().position(|x| *x == t.value(i)).unwrap();
            assert_eq!(j, compared * 100, "every 100th sample");
            for (name, values) in &expected {
                let c = b.column_by_name(name).unwrap();
                let c: &Float32Array = c
                    .as_any()
                    .downcast_ref()
                    .unwrap_or_else(|| panic!("{name} is {}, not Float32", c.data_type()));
                assert_eq!(
                    c.value(i).to_bits(),
                    (values[j] as f32).to_bits(),
                    "{name} at t = {}",
                    t.value(i)
                );
            }
            compared += 1;
        }
    }
    assert_eq!(
        compared,
        (t_full.len() - 1) / 100 + 1,
        "series rows of run {run}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Every record batch of a Parquet file.
fn read_batches(path: &Path) -> Vec<arrow_array::RecordBatch> {
    ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap())
        .unwrap()
        .build()
        .unwrap()
        .collect::<Result<Vec<_>, _>>()
        .unwrap()
}

#[test]
fn a_rerun_reproduces_its_row_bit_for_bit_and_a_changed_input_is_named() {
    let d = setup("rerun", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(
        &d,
        &["campaign", "campaign.ron", "--out", "res", "--runs", "4"],
    );
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "3"]);
    assert_eq!(c, 0, "{o}{e}");
    assert_eq!(o.matches("bit for bit").count(), 2, "{o}");
    assert!(d
        .join("res/rerun/realistic-proposed-run000003.parquet")
        .is_file());
    // Out of range, an unknown design, a changed scenario file.
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "4"]);
    assert_eq!(c, 2);
    assert!(e.contains("runs 0 to 3"), "{e}");
    let (c, _, e) = rlv_sim_in(
        &d,
        &["campaign", "rerun", "res", "--run", "1", "--design", "pid"],
    );
    assert_eq!(c, 2);
    assert!(
        e.contains("realistic-proposed, realistic-smc-designed"),
        "{e}"
    );
    let text = std::fs::read_to_string(d.join("smc.ron")).unwrap();
    std::fs::write(
        d.join("smc.ron"),
        text.replace("duration_s: 1.0", "duration_s: 1.5"),
    )
    .unwrap();
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "rerun", "res", "--run", "1"]);
    assert_eq!(c, 2);
    assert!(
        e.contains("smc.ron") && e.contains("has changed since the campaign ran"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn check_validates_a_campaign_and_prints_its_cost() {
    let d = setup("check", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(&d, &["check", "campaign.ron"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("valid campaign `test`: 6 runs"), "{o}");
    assert!(
        o.contains("dispersion `dw`: disturbances.d_w_amplitude_ftlbf ~ TruncatedNormal"),
        "{o}"
    );
    assert!(o.contains("12 simulations"), "{o}");
    let _ = std::fs::remove_dir_all(&d);
}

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
    ];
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
    };
    let e = rlv_campaign::run_campaign(
        &p,
        "campaign.ron",
        &d.join("y"),
        options,
        &mut |_| {},
        &|| false,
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
    };
    let e = rlv_campaign::run_campaign(
        &p,
        "campaign.ron",
        Path::new(""),
        options,
        &mut |_| {},
        &|| false,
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

/// `rlv-sim campaign campaign.ron --out OUT --shard SPEC` in `d`.
fn shard(d: &Path, out: &str, spec: &str) -> (i32, String, String) {
    rlv_sim_in(
        d,
        &["campaign", "campaign.ron", "--out", out, "--shard", spec],
    )
}

/// The manifest of a results folder without its wall time (the one field that is not a result).
fn manifest_without_time(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("manifest.json"))).unwrap();
    v["wall_time_s"] = serde_json::Value::Null;
    v
}

/// Asserts that the merged results in `merged` are the single-process results in `single`:
/// the tables and kept trajectories byte for byte, the manifest but for its wall time.
fn assert_same_results(single: &Path, merged: &Path) {
    for f in ["runs.parquet", "runs.csv", "series.parquet"] {
        assert!(
            read(&single.join(f)) == read(&merged.join(f)),
            "{f}: the merged shards differ from the single-process campaign"
        );
    }
    let kept = |dir: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(dir.join("trajectories"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(kept(single), kept(merged));
    assert!(!kept(single).is_empty());
    for f in kept(single) {
        let t = Path::new("trajectories").join(&f);
        assert!(
            read(&single.join(&t)) == read(&merged.join(&t)),
            "{f} differs"
        );
    }
    assert_eq!(manifest_without_time(single), manifest_without_time(merged));
}

#[test]
fn shards_run_as_separate_processes_merge_into_the_single_process_bytes() {
    let d = setup("shards", &CAMPAIGN.replace("runs: 6", "runs: 7"));
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    // Shards 0 and 1 of 3 by number, shard 2 as the last task of a Slurm array 5-7.
    for i in 0..2 {
        let (c, o, e) = shard(&d, "sharded", &format!("{i}/3"));
        assert_eq!(c, 0, "{o}{e}");
        assert!(o.contains(&format!("results in sharded/shard-{i}")), "{o}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
        .args([
            "campaign",
            "campaign.ron",
            "--out",
            "sharded",
            "--shard",
            "slurm",
            "--jobs",
            "1",
        ])
        .envs([
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    // The fixed assignment: runs ⌊i·7/3⌋..⌊(i+1)·7/3⌋, i.e. 0–1, 2–3, 4–6.
    for (i, runs) in [(0, "[[0,2]]"), (1, "[[2,4]]"), (2, "[[4,7]]")] {
        let m = manifest_without_time(&d.join(format!("sharded/shard-{i}")));
        assert_eq!(m["shard"]["runs"].to_string(), runs, "shard {i}");
        assert_eq!(m["shard"]["label"], format!("{i}/3"));
        assert_eq!(m["complete"], true);
    }
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "sharded"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(
        o.contains("7 runs merged from 3 (shard-0, shard-1, shard-2)"),
        "{o}"
    );
    assert_same_results(&d.join("single"), &d.join("sharded"));
    // The merged results are a campaign's: a run reruns bit for bit from them.
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "rerun", "sharded", "--run", "5"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("bit for bit"), "{o}");
}

#[test]
fn merge_names_missing_and_duplicated_runs_and_resume_runs_only_the_missing_ones() {
    let d = setup("resume", CAMPAIGN);
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    for i in [0, 2] {
        let (c, o, e) = shard(&d, "res", &format!("{i}/3"));
        assert_eq!(c, 0, "{o}{e}");
    }
    // Shard 1 of 3 (runs 2 and 3) never ran.
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("2 of the campaign's 6 runs are missing: runs 2–3")
            && e.contains("shard-0, shard-2")
            && e.contains("rlv-sim campaign resume res"),
        "{e}"
    );
    assert!(!d.join("res/runs.parquet").exists());
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res", "--jobs", "1"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(
        o.contains("2 of 2 runs") && o.contains("res/resume-0"),
        "{o}"
    );
    let m = manifest_without_time(&d.join("res/resume-0"));
    assert_eq!(m["shard"]["runs"].to_string(), "[[2,4]]");
    assert_eq!(m["runs_done"], 2);
    // Nothing is left to resume.
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("no run is missing"), "{o}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    assert!(o.contains("(shard-0, resume-0, shard-2)"), "{o}");
    assert_same_results(&d.join("single"), &d.join("res"));

    // A shard run twice under another name: the runs in two shards are named.
    let (c, o, e) = shard(&d, "dup", "0/2");
    assert_eq!(c, 0, "{o}{e}");
    copy_dir(&d.join("dup/shard-0"), &d.join("dup/resume-3"));
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("3 runs are in more than one shard") && e.contains("run 0 in "),
        "{e}"
    );

    // A shard of another version, and one whose campaign file has changed since.
    let edit = |file: &Path, from: &str, to: &str| {
        let text = std::fs::read_to_string(file).unwrap();
        assert!(text.contains(from), "{}: no {from}", file.display());
        std::fs::write(file, text.replacen(from, to, 1)).unwrap();
    };
    std::fs::remove_dir_all(d.join("dup/resume-3")).unwrap();
    let (c, o, e) = shard(&d, "dup", "1/2");
    assert_eq!(c, 0, "{o}{e}");
    let version = format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    edit(
        &d.join("dup/shard-1/manifest.json"),
        &version,
        "\"version\": \"0.0.0\"",
    );
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("shard-1") && e.contains("rlv-sim 0.0.0"), "{e}");
    edit(
        &d.join("dup/shard-1/manifest.json"),
        "\"version\": \"0.0.0\"",
        &version,
    );
    edit(&d.join("campaign.ron"), "seed: 11", "seed: 12");
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "dup"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("campaign.ron") && e.contains("has changed since the campaign ran"),
        "{e}"
    );
}

/// A copy of a folder tree.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn a_killed_shard_leaves_no_folder_that_looks_complete_and_its_runs_are_resumed() {
    let d = setup("killed", &CAMPAIGN.replace("runs: 6", "runs: 60"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
        .args([
            "campaign",
            "campaign.ron",
            "--out",
            "res",
            "--shard",
            "1/2",
            "--jobs",
            "1",
        ])
        .current_dir(&d)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed (SIGKILL: no chance to tidy up) once its runs table has been started.
    let partial = d.join("res/.shard-1.partial");
    let t0 = std::time::Instant::now();
    while !partial.join("trajectories").exists() {
        assert!(t0.elapsed().as_secs() < 60, "the shard never started");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the shard ended before it was killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!d.join("res/shard-1").exists());
    assert!(!partial.join("manifest.json").exists());
    let (c, o, e) = shard(&d, "res", "0/2");
    assert_eq!(c, 0, "{o}{e}");
    let (c, _, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 2, "{e}");
    assert!(
        e.contains("30 of the campaign's 60 runs are missing: runs 30–59")
            && e.contains("unfinished attempts (killed before they ended): .shard-1.partial"),
        "{e}"
    );
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "resume", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "merge", "res"]);
    assert_eq!(c, 0, "{o}{e}");
    let (c, o, e) = rlv_sim_in(&d, &["campaign", "campaign.ron", "--out", "single"]);
    assert_eq!(c, 0, "{o}{e}");
    assert_same_results(&d.join("single"), &d.join("res"));
}

#[test]
fn shard_arguments_and_slurm_environments_that_do_not_fit_are_named() {
    let d = setup("shard-args", CAMPAIGN);
    let slurm = |env: &[(&str, &str)]| {
        let out = Command::new(env!("CARGO_BIN_EXE_rlv-sim"))
            .args(["campaign", "campaign.ron", "--out", "x", "--shard", "slurm"])
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("SLURM_ARRAY_TASK_MAX")
            .env_remove("SLURM_ARRAY_TASK_STEP")
            .envs(env.iter().copied())
            .current_dir(&d)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let cases: [(&[(&str, &str)], &str); 4] = [
        (&[], "SLURM_ARRAY_TASK_ID is not set"),
        (
            &[("SLURM_ARRAY_TASK_ID", "x1")],
            "SLURM_ARRAY_TASK_ID=x1 is not a whole number",
        ),
        (
            &[("SLURM_ARRAY_TASK_ID", "1")],
            "neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX",
        ),
        (
            &[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ],
            "not one contiguous range: submit it with --array=0-2",
        ),
    ];
    for (env, message) in cases {
        let (code, e) = slurm(env);
        assert_eq!(code, Some(2), "{env:?}: {e}");
        assert!(e.contains(message), "{env:?}: {e}");
    }
    for (spec, message) in [
        ("3/3", "--shard 3/3: give it as i/N with 0 ≤ i < N"),
        ("1", "--shard 1: give it as i/N"),
        ("0/0", "--shard 0/0: give it as i/N"),
        (
            "0/7",
            "--shard 0/7: 7 shards for 6 runs would leave some empty",
        ),
    ] {
        let (c, _, e) = rlv_sim_in(
            &d,
            &["campaign", "campaign.ron", "--out", "x", "--shard", spec],
        );
        assert_eq!(c, 2, "{spec}: {e}");
        assert!(e.contains(message), "{spec}: {e}");
    }
    assert!(
        !d.join("x").exists(),
        "nothing is written for a refused shard"
    );
}
