//! The campaign report on a synthetic results folder whose statistics are known by
//! construction: 10 runs of two designs, design `b` always worse than `a`, the dispersion
//! `beta0` increasing with the run index and with every error.

use std::path::{Path, PathBuf};

use rlv_campaign::effect::DispersionEffect;
use rlv_campaign::error::{Location, ResultsProblem, RunsProblem};
use rlv_campaign::run::{DispersionEntry, RequirementBound, RequirementEntry};
use rlv_campaign::table::{RunRow, RunsWriter, SeriesRow, SeriesWriter};
use rlv_campaign::{CampaignError, Effect, Manifest};
use rlv_campaign_report::{
    nearest_rank, spearman, wilson, write_report, ReportError, ReportFiles, SeriesProblem, Z95,
};

pub(crate) const RUNS: u64 = 10;

/// A folder under the system's temporary directory, removed on drop.
pub(crate) struct TempDir(pub(crate) PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "rlv-sim-campaign-report-{tag}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The manifest of the synthetic campaign, as the campaign writes it, with `runs_done` runs.
fn manifest(runs_done: u64) -> Manifest {
    // beta0 acts on both designs; wobble on `a` only, and is marked as meant to act on
    // nothing in `b`.
    let effect = |design: &str, effect: Effect| DispersionEffect {
        design: design.into(),
        effect,
        evidence: effect.evidence(),
    };
    let acts = Effect::Trajectory { from_s: 0.0 };
    let dispersion = |name: &str, path: &str, distribution: &str| DispersionEntry {
        name: name.into(),
        path: path.into(),
        distribution: distribution.into(),
        only: Vec::new(),
        intentionally_inert: name == "wobble",
        effects: vec![
            effect("a", acts),
            effect("b", if name == "wobble" { Effect::None } else { acts }),
        ],
    };
    let requirement = |name: &str, metric: &str, limit: f64| RequirementEntry {
        name: name.into(),
        description: format!("{metric} ≤ {limit}"),
        bound: Some(RequirementBound {
            metric: metric.into(),
            limit,
            at_most: true,
        }),
    };
    Manifest {
        campaign: "synthetic".into(),
        description: "Ten runs, design b always worse.".into(),
        version: "0.1.0".into(),
        campaign_file: "synthetic.ron".into(),
        hashes: Vec::new(),
        master_seed: 42,
        runs: RUNS,
        runs_done,
        complete: true,
        sampling: "Plain".into(),
        designs: DESIGNS.map(str::to_owned).to_vec(),
        design_timing: Vec::new(),
        dispersions: vec![
            dispersion("beta0", "initial.beta_deg", "Uniform(20, 35)"),
            dispersion("wobble", "plant.mass_scale", "Normal(1, 0.05)"),
        ],
        requirements: vec![
            // The table has no settling times: no failures by channel for this one.
            requirement("settles", "channels.*.settle_time_s", 5.0),
            requirement("bounded", "elastic.eta1.peak", 1.0),
        ],
        series_every_s: 0.1,
        retained: Vec::new(),
        tallies: Vec::new(),
        files: Vec::new(),
        added: Vec::new(),
        requested_runs: RUNS,
        wall_time_s: None,
        controllers: Vec::new(),
        shard: None,
    }
}

/// Writes `manifest` into `dir` as the campaign does, with a key of a later version that the
/// reader ignores.
fn write_manifest(dir: &Path, manifest: &Manifest) {
    let mut value = serde_json::to_value(manifest).unwrap();
    value["extra_key"] = serde_json::json!({"ignored": true});
    let text = serde_json::to_string_pretty(&value).unwrap();
    std::fs::write(dir.join("manifest.json"), text).unwrap();
}

const DESIGNS: [&str; 2] = ["a", "b"];

/// The metric columns of the synthetic runs table.
const METRICS: [&str; 5] = [
    "channels.alpha.rms_error_deg",
    "channels.beta.rms_error_deg",
    "channels.mu.rms_error_deg",
    "moments.roll.total_variation_nm",
    "elastic.eta1.peak",
];

/// The max RMS error (on β) of run r: a = 0.2 + 0.02 r, b = 2a + 0.1.
fn rms(r: u64, design: usize) -> [f64; 3] {
    let a = [0.1 + 0.01 * r as f64, 0.2 + 0.02 * r as f64, 0.05];
    if design == 0 {
        a
    } else {
        a.map(|v| 2.0 * v + 0.1)
    }
}

/// Design a fails `settles` on run 3; design b fails `bounded` from run 5 on and stops early
/// on run 9.
fn requirements(r: u64, design: usize) -> [bool; 2] {
    match design {
        0 => [r != 3, true],
        _ => [true, r < 5],
    }
}

/// The rows of the synthetic campaign, in run and design order.
fn rows() -> Vec<RunRow> {
    let mut rows = Vec::new();
    for r in 0..RUNS {
        for d in 0..DESIGNS.len() {
            let beta0 = 20.0 + 1.5 * r as f64;
            let wobble = [1.0, 0.97, 1.04, 0.99, 1.02][(r % 5) as usize];
            let stopped = d == 1 && r == 9;
            let m = rms(r, d);
            let tv = 1.0e5 * (1.0 + r as f64) * (1.0 + d as f64);
            // Design b's peak misses the bound of `bounded` where that requirement fails.
            let eta = (!stopped).then_some(if d == 1 && r >= 5 { 1.5 } else { 0.5 });
            rows.push(RunRow {
                run: r,
                design: d,
                values: vec![beta0, wobble],
                completed: !stopped,
                stop_kind: stopped.then(|| "divergence".to_owned()),
                stop_time_s: stopped.then_some(12.3),
                stop_message: None,
                metrics: vec![Some(m[0]), Some(m[1]), Some(m[2]), Some(tv), eta],
                requirements: requirements(r, d).to_vec(),
            });
        }
    }
    rows
}

/// Writes `runs.csv` and `runs.parquet` with the campaign's own writer; the CSV's text.
fn write_runs(dir: &Path) -> String {
    let designs = DESIGNS.map(str::to_owned);
    let dispersions = [
        ("beta0".to_owned(), "initial.beta_deg".to_owned()),
        ("wobble".to_owned(), "plant.mass_scale".to_owned()),
    ];
    let metrics = METRICS.map(str::to_owned);
    let requirements = ["settles".to_owned(), "bounded".to_owned()];
    let mut w = RunsWriter::create(
        dir,
        "synthetic",
        &designs,
        &dispersions,
        &metrics,
        &requirements,
    )
    .unwrap();
    w.write(&rows()).unwrap();
    w.finish().unwrap();
    std::fs::read_to_string(dir.join("runs.csv")).unwrap()
}

/// 11 samples over 1 s per run (6 for the stopped run): |error| = (r + 1) · t · scale, written
/// by the campaign's own series writer.
fn write_series(dir: &Path) {
    let designs = DESIGNS.map(str::to_owned);
    let mut w = SeriesWriter::create(dir, "synthetic", &designs).unwrap();
    for r in 0..RUNS {
        for d in 0..designs.len() {
            let samples = if d == 1 && r == 9 { 6 } else { 11 };
            let rows: Vec<SeriesRow> = (0..samples)
                .map(|k| {
                    let time = k as f64 * 0.1;
                    let v = (r + 1) as f64 * time * (1.0 + d as f64);
                    let mut values = [v; 9];
                    values[1] = -v;
                    (time, values)
                })
                .collect();
            w.write(&[(r, d, &rows)]).unwrap();
        }
    }
    w.finish().unwrap();
}

/// A synthetic results folder, and the text of its `runs.csv`.
pub(crate) fn synthetic(tag: &str) -> (TempDir, String) {
    let dir = TempDir::new(tag);
    let csv = write_runs(&dir.0);
    write_series(&dir.0);
    let mut m = manifest(RUNS);
    m.files = ["runs.csv", "series.parquet"]
        .map(|f| rlv_campaign::run::own_file(&dir.0, f).unwrap())
        .to_vec();
    write_manifest(&dir.0, &m);
    (dir, csv)
}

/// The report reads only files that are what the manifest records (a changed byte, a table
/// cut short: refused, naming the file), and records its own files in the manifest.
#[test]
fn the_report_verifies_what_it_reads_and_records_what_it_writes() {
    let (dir, csv) = synthetic("integrity");
    let files = write_report(&dir.0).unwrap();
    let m = rlv_campaign::read_manifest(&dir.0).unwrap();
    let added: Vec<&str> = m.added.iter().map(|f| f.file.as_str()).collect();
    assert!(added.contains(&"report/report.md"), "{added:?}");
    assert_eq!(added.len(), files.figures.len() + 1, "{added:?}");
    rlv_campaign::verify(&dir.0, &m).unwrap();
    // One digit changed in a metric: same size, another hash.
    let changed = csv.replacen("0.0", "0.1", 1);
    assert_eq!(changed.len(), csv.len());
    assert_ne!(changed, csv);
    std::fs::write(dir.0.join("runs.csv"), &changed).unwrap();
    let e = write_report(&dir.0).unwrap_err().to_string();
    assert!(
        e.contains("runs.csv") && e.contains("does not hold what manifest.json records"),
        "{e}"
    );
    // Cut short.
    std::fs::write(dir.0.join("runs.csv"), &csv[..csv.len() / 2]).unwrap();
    let e = write_report(&dir.0).unwrap_err().to_string();
    assert!(e.contains(&format!("{} bytes", csv.len() / 2)), "{e}");
    // The report's own files are no input: edited, they are written again.
    std::fs::write(dir.0.join("runs.csv"), &csv).unwrap();
    let text = std::fs::read_to_string(&files.markdown).unwrap();
    std::fs::write(&files.markdown, "edited\n").unwrap();
    write_report(&dir.0).unwrap();
    assert_eq!(std::fs::read_to_string(&files.markdown).unwrap(), text);
}

/// The first line (a table row, a bullet) that starts with `prefix`.
pub(crate) fn row<'a>(md: &'a str, prefix: &str) -> &'a str {
    md.lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no row {prefix:?} in\n{md}"))
}

#[test]
fn the_report_states_the_known_statistics() {
    let (dir, _) = synthetic("stats");
    let files = write_report(&dir.0).unwrap();
    let md = std::fs::read_to_string(&files.markdown).unwrap();
    assert!(md.starts_with("# Campaign report: synthetic"), "{md}");
    assert!(md.contains("| beta0 | `initial.beta_deg` | Uniform(20, 35) |"));
    assert!(md.contains("Wilson"));
    // The tables below the opening (whose failure-mode table has rows of the same prefix).
    let (_, md) = md.split_once("## Dispersions").unwrap();
    // Pass rates: a passes 9 of 10, b 5 of 10 (published-style values of the Wilson interval).
    assert_eq!(
        row(md, "| a | all |"),
        "| a | all | 9 | 10 | 0.9000 | 0.5958–0.9821 |"
    );
    assert_eq!(
        row(md, "| b | all |"),
        "| b | all | 5 | 10 | 0.5000 | 0.2366–0.7634 |"
    );
    assert_eq!(
        row(md, "| a | settles |"),
        "| a | settles | 9 | 10 | 0.9000 | 0.5958–0.9821 |"
    );
    assert_eq!(
        row(md, "| b | settles |"),
        "| b | settles | 10 | 10 | 1.000 | 0.7225–1.000 |"
    );
    assert_eq!(row(md, "| b | 9 |"), "| b | 9 | 1 divergence |");
    // Worst cases: the last five runs, largest first; the failed runs.
    let worst_a = md.split("### Design `a`").nth(1).unwrap();
    let worst_b = md.split("### Design `b`").nth(1).unwrap();
    assert!(
        worst_a.contains("| 1 | 9 | 0.3800 | β | true |"),
        "{worst_a}"
    );
    assert!(
        worst_a.contains("| 5 | 5 | 0.3000 | β | true |"),
        "{worst_a}"
    );
    let ranked = worst_a.split("Failed").next().unwrap().lines();
    let ranks: Vec<&str> = ranked
        .filter(|l| l.starts_with("| ") && !l.starts_with("| rank"))
        .collect();
    assert_eq!(ranks.len(), 5, "five worst runs listed: {ranks:?}");
    assert!(worst_a.contains("Failed runs (1): 3\n"), "{worst_a}");
    assert!(
        worst_b.contains("| 1 | 9 | 0.8600 | β | false |"),
        "{worst_b}"
    );
    assert!(
        worst_b.contains("Failed runs (5): 5, 6, 7, 8, 9\n"),
        "{worst_b}"
    );
    // Paired: a below b on every run; median of a − b (nearest rank 5 of 10) = −0.3 − 0.02·5.
    assert_eq!(row(md, "| a | b |"), "| a | b | 10 | 1.000 | -0.4000 |");
    // Sensitivity: beta0 increases with every error, so ρ = 1 for the max RMS error.
    assert!(
        row(md, "| a | beta0 |").starts_with(
            "| a | beta0 | acts from t = 0 s | **1.00** | **1.00** | **1.00** | — | **1.00** |"
        ),
        "{md}"
    );
    // A parameter with no effect on a design gets no correlation there.
    assert!(
        row(md, "| b | wobble |")
            .starts_with("| b | wobble | no effect (marked inert) | no effect | no effect |"),
        "{md}"
    );
    // The wobble on `a` is noise (five values repeating over ten runs): no bold ρ.
    let a_wobble = row(md, "| a | wobble |");
    assert!(!a_wobble.contains("**"), "{a_wobble}");
}

#[test]
fn the_same_folder_gives_the_same_bytes() {
    let (dir, _) = synthetic("bytes");
    let first = write_report(&dir.0).unwrap();
    let read = |f: &ReportFiles| -> Vec<String> {
        std::iter::once(&f.markdown)
            .chain(&f.figures)
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    };
    let a = read(&first);
    let second = write_report(&dir.0).unwrap();
    assert_eq!(first, second);
    assert_eq!(a, read(&second));
}

/// A design flown by a supplied controller is named so in the report's header, with what
/// the manifest records of the controller.
#[test]
fn the_report_names_a_supplied_controller() {
    let (dir, _) = synthetic("supplied");
    let mut m = rlv_campaign::read_manifest(&dir.0).unwrap();
    m.controllers = vec![rlv_campaign::SuppliedEntry {
        design: "b".into(),
        controller: "my PD | v2".into(),
    }];
    write_manifest(&dir.0, &m);
    let files = write_report(&dir.0).unwrap();
    let text = std::fs::read_to_string(&files.markdown).unwrap();
    assert!(
        text.contains("- `b` flown by a controller supplied by the caller: my PD \\| v2\n"),
        "{text}"
    );
    assert!(!text.contains("`a` flown"), "{text}");
}

/// The campaign's error under a report error.
fn results(e: Result<ReportFiles, ReportError>) -> CampaignError {
    match e {
        Err(ReportError::Results(e)) => e,
        other => panic!("not a campaign error: {other:?}"),
    }
}

#[test]
fn malformed_folders_are_named_errors() {
    let (dir, runs_csv) = synthetic("bad");
    let p = &dir.0;
    // No manifest.
    std::fs::remove_file(p.join("manifest.json")).unwrap();
    match results(write_report(p)) {
        CampaignError::Input { file, .. } => assert!(file.ends_with("manifest.json")),
        other => panic!("{other:?}"),
    }
    // A manifest without `designs` (and the other keys): not a manifest of this version.
    std::fs::write(p.join("manifest.json"), r#"{"campaign": "x"}"#).unwrap();
    let err = results(write_report(p));
    assert!(
        matches!(
            err,
            CampaignError::Results {
                problem: ResultsProblem::ManifestVersion { .. },
                ..
            }
        ),
        "{err}"
    );
    // A manifest of no design.
    let mut none = manifest(RUNS);
    none.designs.clear();
    write_manifest(p, &none);
    let err = write_report(p).unwrap_err();
    assert!(matches!(err, ReportError::NoDesigns { .. }), "{err}");
    write_manifest(p, &manifest(RUNS));
    // A missing column.
    let csv: String = runs_csv
        .lines()
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            fields[..fields.len() - 1].join(",") + "\n"
        })
        .collect();
    std::fs::write(p.join("runs.csv"), csv).unwrap();
    match results(write_report(p)) {
        CampaignError::Runs {
            path,
            problem: RunsProblem::MissingColumn { column },
            ..
        } => {
            assert!(path.ends_with("runs.csv"));
            assert_eq!(column, "pass");
        }
        other => panic!("{other:?}"),
    }
    // A malformed value names its line and column.
    std::fs::write(
        p.join("runs.csv"),
        runs_csv.replacen(",true,", ",maybe,", 1),
    )
    .unwrap();
    let err = results(write_report(p));
    match &err {
        CampaignError::Runs {
            at: Some(Location::Line(2)),
            problem: RunsProblem::Value { column, text, .. },
            ..
        } => assert_eq!((column.as_str(), text.as_str()), ("completed", "maybe")),
        other => panic!("{other:?}"),
    }
    assert!(
        err.to_string().ends_with(
            "runs.csv, line 2: column `completed` holds `maybe`, expected `true` or `false`"
        ),
        "{err}"
    );
    // No runs: a campaign stopped before its first chunk.
    let header = runs_csv.lines().next().unwrap().to_owned() + "\n";
    std::fs::write(p.join("runs.csv"), header).unwrap();
    write_manifest(p, &manifest(0));
    match write_report(p) {
        Err(ReportError::NoRuns { path }) => assert!(path.ends_with("runs.csv")),
        other => panic!("{other:?}"),
    }
    write_manifest(p, &manifest(RUNS));
    // Rows repeated, dropped or moved by hand.
    let lines: Vec<&str> = runs_csv.lines().collect();
    let rejoin = |l: &[&str]| l.join("\n") + "\n";
    let mut repeated = lines.clone();
    repeated.push(lines[3]);
    let mut swapped = lines.clone();
    swapped.swap(1, 2);
    let mut run_twice = lines.clone();
    run_twice.splice(3..5, [lines[1], lines[2]]);
    for (what, text, line) in [
        ("a row repeated at the end", rejoin(&repeated), 22),
        (
            "the last row dropped",
            rejoin(&lines[..lines.len() - 1]),
            20,
        ),
        ("two designs swapped", rejoin(&swapped), 2),
        ("run 0 twice instead of run 1", rejoin(&run_twice), 4),
    ] {
        std::fs::write(p.join("runs.csv"), text).unwrap();
        let err = results(write_report(p));
        match &err {
            CampaignError::Runs {
                at: Some(Location::Line(l)),
                problem: RunsProblem::OutOfPlace { .. } | RunsProblem::RunsDone { .. },
                ..
            } => assert_eq!(*l, line, "{what}: {err}"),
            other => panic!("{what}: {other:?}"),
        }
        assert!(
            err.to_string().contains("rerun the campaign"),
            "{what}: {err}"
        );
    }
    // The manifest's count of runs done: 10 holds, 9 does not.
    std::fs::write(p.join("runs.csv"), &runs_csv).unwrap();
    write_report(p).unwrap();
    write_manifest(p, &manifest(9));
    let err = results(write_report(p));
    assert!(
        matches!(
            err,
            CampaignError::Runs {
                problem: RunsProblem::RunsDone {
                    rows: 20,
                    designs: 2,
                    runs_done: 9
                },
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string().contains("20 rows for 2 designs") && err.to_string().contains("9 runs"),
        "{err}"
    );
    write_manifest(p, &manifest(RUNS));
    // A series file that is not Parquet.
    std::fs::write(p.join("series.parquet"), "not parquet").unwrap();
    let err = write_report(p).unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::Series {
                problem: SeriesProblem::Parquet { .. },
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn wilson_matches_published_intervals() {
    // Newcombe (1998), Table I, method 3 (Wilson score, 95 %).
    let cases = [
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
        (0, 10, 0.0, 0.2775),
        (10, 10, 0.7225, 1.0),
    ];
    for (k, n, lo, hi) in cases {
        let (l, h) = wilson(k, n, Z95);
        assert!(
            (l - lo).abs() < 5e-5 && (h - hi).abs() < 5e-5,
            "{k}/{n}: {l} {h}"
        );
    }
    assert_eq!(wilson(3, 0, Z95), (0.0, 1.0));
    assert_eq!(wilson(12, 10, Z95), wilson(10, 10, Z95));
}

#[test]
fn spearman_on_known_cases() {
    let x = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert_eq!(spearman(&x, &[2.0, 4.0, 8.0, 16.0, 32.0]), Some(1.0));
    assert_eq!(spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]), Some(-1.0));
    // Ties: ranks x = (1, 2.5, 2.5, 4), y = (1, 3, 2, 4): ρ = 4.5 / √(4.5 · 5) = √0.9.
    let rho = spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 4.0]).unwrap();
    assert!((rho - 0.9f64.sqrt()).abs() < 1e-12, "{rho}");
    // Undefined: a constant sample, one pair, unequal lengths, a NaN.
    assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    assert_eq!(spearman(&[1.0], &[1.0]), None);
    assert_eq!(spearman(&[1.0, 2.0], &[1.0]), None);
    assert_eq!(spearman(&[1.0, f64::NAN], &[1.0, 2.0]), None);
}

#[test]
fn nearest_rank_percentiles() {
    // The nearest-rank examples of the usual definition: 15, 20, 35, 40, 50.
    let v = [15.0, 20.0, 35.0, 40.0, 50.0];
    for (p, want) in [
        (0.0, 15.0),
        (5.0, 15.0),
        (30.0, 20.0),
        (40.0, 20.0),
        (50.0, 35.0),
        (100.0, 50.0),
    ] {
        assert_eq!(nearest_rank(&v, p), Some(want), "{p} %");
    }
    assert_eq!(nearest_rank(&[], 50.0), None);
    assert_eq!(nearest_rank(&v, 101.0), None);
    assert_eq!(nearest_rank(&v, f64::NAN), None);
}
