//! Bounded input files, atomic outputs and the cost estimate, at the library level.

use std::io::Write;
use std::path::{Path, PathBuf};

use rlv_sim::budget::{self, Budget};
use rlv_sim::files::{self, AtomicFile, FileError};
use rlv_sim::{Scenario, ScenarioError};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// An uncommitted output leaves nothing behind; a committed one appears whole under its name,
/// replacing the old file only then.
#[test]
fn an_output_appears_only_when_committed() {
    let dir = temp("atomic");
    let target = dir.join("out.csv");
    std::fs::write(&target, "old\n").unwrap();
    {
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"half a ro").unwrap();
        assert!(f.temp().exists());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    }
    assert_eq!(names(&dir), ["out.csv"], "the temporary file is removed");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    let mut f = AtomicFile::create(&target).unwrap();
    f.write_all(b"a,b\n1,2\n").unwrap();
    assert_eq!(f.commit().unwrap(), target);
    assert_eq!(names(&dir), ["out.csv"]);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "a,b\n1,2\n");
    files::remove_stale(&target).unwrap();
    files::remove_stale(&target).unwrap();
    assert!(names(&dir).is_empty());
}

/// The size cap is exact, whatever the file says of itself; invalid UTF-8 is located.
#[test]
fn reading_is_bounded_and_locates_invalid_text() {
    let dir = temp("read");
    let p = dir.join("f.ron");
    for (bytes, limit, expected) in [
        (&b"12345"[..], 5, Ok("12345")),
        (b"123456", 5, Err("it has more than 5 bytes")),
        (
            b"ab\ncd\xff",
            100,
            Err("byte 5 (line 2, column 3) is not UTF-8 text"),
        ),
        (b"\xc3", 100, Err("byte 0 (line 1, column 1)")),
        ("é\nàb\u{80}".as_bytes(), 100, Ok("é\nàb\u{80}")),
    ] {
        std::fs::write(&p, bytes).unwrap();
        match (files::read_text_capped(&p, limit), expected) {
            (Ok(t), Ok(e)) => assert_eq!(t, e),
            (Err(e), Err(words)) => {
                assert!(e.to_string().starts_with(words), "{e}");
                assert_eq!(e.path(), p);
            }
            (got, want) => panic!("{bytes:?}: {got:?}, expected {want:?}"),
        }
    }
    let e = files::read_text(&dir).unwrap_err();
    assert!(
        matches!(
            e,
            FileError::NotRegular {
                kind: "directory",
                ..
            }
        ),
        "{e}"
    );
    let e = files::read_text(&dir.join("missing")).unwrap_err();
    assert!(matches!(e, FileError::Io { .. }), "{e}");
}

fn shipped() -> Vec<PathBuf> {
    let mut v = vec![];
    for dir in ["scenarios", "scenarios/gain-study"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "ron") {
                v.push(p);
            }
        }
    }
    v
}

/// Every shipped scenario is inside the soft limits, and so is a 400 s run at full logging.
#[test]
fn shipped_scenarios_are_inside_the_limits() {
    for p in shipped() {
        let (s, b) = Scenario::load_and_build(&p).unwrap();
        let cost = budget::estimate(&s, &b);
        cost.check(&s, "x.ron", false)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 400.0")
        .replace("log_every: 10", "log_every: 1");
    let s = Scenario::from_ron("long.ron", &text).unwrap();
    let b = s.build("long.ron", &root().join("scenarios")).unwrap();
    assert!(budget::estimate(&s, &b)
        .check(&s, "long.ron", false)
        .is_ok());
}

/// A run over the output limit only by its trajectory is refused when it writes one and
/// accepted when it does not (`--format none`, Python's `trajectory=False`); the error names
/// the caller's own way to allow it.
#[test]
fn the_output_limit_counts_a_trajectory_only_when_one_is_written() {
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 3000.0")
        .replace("log_every: 10", "log_every: 1");
    let s = Scenario::from_ron("long.ron", &text).unwrap();
    let b = s.build("long.ron", &root().join("scenarios")).unwrap();
    let cost = budget::estimate(&s, &b);
    let e = cost.check(&s, "long.ron", false).unwrap_err().to_string();
    assert!(
        e.contains("log_every") && e.contains("(`--allow-large`)"),
        "{e}"
    );
    let e = cost
        .check_as(&s, "long.ron", false, "allow_large=True")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("(allow_large=True)") && !e.contains("--allow-large"),
        "{e}"
    );
    let quiet = cost.without_trajectory();
    assert_eq!((quiet.output_rows, quiet.output_bytes), (0, 0));
    assert_eq!(quiet.samples, cost.samples);
    assert!(quiet.check(&s, "long.ron", false).is_ok());
    // The other limits still hold without a trajectory.
    let longer = text.replace("duration_s: 3000.0", "duration_s: 20000.0");
    let s = Scenario::from_ron("longer.ron", &longer).unwrap();
    let b = s.build("longer.ron", &root().join("scenarios")).unwrap();
    let e = budget::estimate(&s, &b)
        .without_trajectory()
        .check(&s, "longer.ron", false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("duration_s") && e.contains("samples"), "{e}");
}

/// The estimate of the paper's run, field by field.
#[test]
fn the_estimate_counts_samples_steps_rows_and_bytes() {
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron"))
        .unwrap()
        .replace("plant_substeps: 1,", "plant_substeps: 3,")
        .replace("log_every: 10", "log_every: 7")
        .replace("scheme: Explicit", "scheme: Substeps(4)");
    let s = Scenario::from_ron("x.ron", &text).unwrap();
    let b = s.build("x.ron", &root().join("scenarios")).unwrap();
    let cost: Budget = budget::estimate(&s, &b);
    let header: u64 = rlv_sim::output::COLUMNS
        .iter()
        .map(|c| c.len() as u64 + 1)
        .sum();
    let rows = 40_000u64.div_ceil(7);
    let expected = (
        40_000,
        3,
        120_000,
        4,
        160_000,
        rows,
        rows * 50 * 25 + header,
        32 << 20,
    );
    let got = (
        cost.samples,
        cost.plant_substeps,
        cost.rk4_steps,
        cost.filter_substeps,
        cost.filter_steps,
        cost.output_rows,
        cost.output_bytes,
        cost.memory_bytes,
    );
    assert_eq!(got, expected);
    assert_eq!(rlv_sim::output::COLUMNS.len(), 50);
    assert!(cost.check(&s, "x.ron", false).is_ok());
}

/// A hard bound is the library's too: `build` refuses, naming the field.
#[test]
fn build_refuses_beyond_the_hard_bounds() {
    let good = std::fs::read_to_string(root().join("scenarios/paper.ron")).unwrap();
    for (text, field) in [
        (
            good.replace("sample_time_s: 0.001", "sample_time_s: 5e-324"),
            "sample_time_s",
        ),
        (
            good.replace("sample_time_s: 0.001", "sample_time_s: 9.99e-7"),
            "sample_time_s",
        ),
        (
            good.replace("plant_substeps: 1,", "plant_substeps: 1001,"),
            "plant_substeps",
        ),
        (
            good.replace("scheme: Explicit", "scheme: Substeps(1001)"),
            "filter.IntegralSliding.scheme",
        ),
    ] {
        let s = Scenario::from_ron("x.ron", &text).unwrap();
        let e = s.build("x.ron", &root().join("scenarios")).err().unwrap();
        assert!(
            matches!(&e, ScenarioError::Invalid { field: f, .. } if *f == field),
            "{e}"
        );
    }
    let at_bounds = good
        .replace("sample_time_s: 0.001", "sample_time_s: 1e-6")
        .replace("duration_s: 40.0", "duration_s: 0.001")
        .replace("plant_substeps: 1,", "plant_substeps: 1000,");
    let s = Scenario::from_ron("x.ron", &at_bounds).unwrap();
    assert!(s.build("x.ron", &root().join("scenarios")).is_ok());
}
