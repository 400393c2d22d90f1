//! The cost estimate and the soft limits of a run.

use rlv_sim::budget::{self, Budget, BudgetError, Limit};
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
        let b = Scenario::load_and_build(&p).unwrap();
        let cost = budget::estimate(&b);
        cost.check("x.ron", false)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace("duration_s: 40.0", "duration_s: 400.0")
        .replace("log_every: 10", "log_every: 1");
    let s = Scenario::from_ron("long.ron", &text).unwrap();
    let b = s.build("long.ron", &scenarios()).unwrap();
    assert!(budget::estimate(&b).check("long.ron", false).is_ok());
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
    let cost = budget::estimate(&b);
    let e = cost.check("long.ron", false).unwrap_err();
    assert!(
        matches!(
            e,
            BudgetError::TooLarge {
                field: "log_every",
                limit: Limit::OutputBytes,
                allow: "`--allow-large`",
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("long.ron: field `log_every`: the trajectory would take up to"),
        "{e}"
    );
    let e = cost
        .check_as("long.ron", false, "allow_large=True")
        .unwrap_err();
    assert!(
        matches!(
            e,
            BudgetError::TooLarge {
                allow: "allow_large=True",
                ..
            }
        ),
        "{e}"
    );
    let shown = e.to_string();
    assert!(
        shown.ends_with(", or allow large runs (allow_large=True)")
            && !shown.contains("--allow-large"),
        "{shown}"
    );
    let quiet = cost.without_trajectory();
    assert_eq!((quiet.output_rows, quiet.output_bytes), (0, 0));
    assert_eq!(quiet.samples, cost.samples);
    assert!(quiet.check("long.ron", false).is_ok());
    // The other limits still hold without a trajectory.
    let longer = text.replace("duration_s: 3000.0", "duration_s: 20000.0");
    let s = Scenario::from_ron("longer.ron", &longer).unwrap();
    let b = s.build("longer.ron", &scenarios()).unwrap();
    let e = budget::estimate(&b)
        .without_trajectory()
        .check("longer.ron", false)
        .unwrap_err();
    assert_eq!(
        e,
        BudgetError::TooLarge {
            file: "longer.ron".to_owned(),
            field: "duration_s",
            limit: Limit::Samples,
            needed: 20_000_000,
            allowed: budget::LIMITS.samples,
            rows: 0,
            allow: "`--allow-large`",
        }
    );
    assert_eq!(
        e.to_string(),
        "longer.ron: field `duration_s`: the run needs 20000000 samples, more than the limit of \
         10000000; shorten duration_s or lengthen sample_time_s, or allow large runs \
         (`--allow-large`)"
    );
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
    let cost: Budget = budget::estimate(&b);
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
    assert!(cost.check("x.ron", false).is_ok());
}
