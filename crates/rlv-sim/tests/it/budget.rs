//! The cost estimate and the soft limits of a run.

use rlv_sim::budget::{self, Budget};
use rlv_sim::Scenario;

use crate::common::scenarios;

fn shipped() -> Vec<std::path::PathBuf> {
    let mut v = vec![];
    for dir in [scenarios(), scenarios().join("gain-study")] {
        for e in std::fs::read_dir(dir).unwrap() {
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
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 400.0")
        .replace("log_every: 10", "log_every: 1");
    let s = Scenario::from_ron("long.ron", &text).unwrap();
    let b = s.build("long.ron", &scenarios()).unwrap();
    assert!(budget::estimate(&s, &b)
        .check(&s, "long.ron", false)
        .is_ok());
}

/// A run over the output limit only by its trajectory is refused when it writes one and
/// accepted when it does not (`--format none`, Python's `trajectory=False`); the error names
/// the caller's own way to allow it.
#[test]
fn the_output_limit_counts_a_trajectory_only_when_one_is_written() {
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 3000.0")
        .replace("log_every: 10", "log_every: 1");
    let s = Scenario::from_ron("long.ron", &text).unwrap();
    let b = s.build("long.ron", &scenarios()).unwrap();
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
    let b = s.build("longer.ron", &scenarios()).unwrap();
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
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace("plant_substeps: 1,", "plant_substeps: 3,")
        .replace("log_every: 10", "log_every: 7")
        .replace("scheme: Explicit", "scheme: Substeps(4)");
    let s = Scenario::from_ron("x.ron", &text).unwrap();
    let b = s.build("x.ron", &scenarios()).unwrap();
    let cost: Budget = budget::estimate(&s, &b);
    let header: u64 = rlv_sim::trajectory::COLUMNS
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
    assert_eq!(rlv_sim::trajectory::COLUMNS.len(), 50);
    assert!(cost.check(&s, "x.ron", false).is_ok());
}
