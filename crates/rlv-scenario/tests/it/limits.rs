//! The hard bounds on a scenario's size.

use rlv_scenario::{InvalidScenario, Scenario, ScenarioError, SubstepCount};

use crate::common::scenarios;

/// A hard bound is the library's too: `build` refuses, naming the field.
#[test]
fn build_refuses_beyond_the_hard_bounds() {
    let good = std::fs::read_to_string(scenarios().join("paper.ron")).unwrap();
    let plant = InvalidScenario::TooManySubsteps {
        of: SubstepCount::Plant,
        substeps: 1001,
    };
    let filter = InvalidScenario::TooManySubsteps {
        of: SubstepCount::IntegralSlidingFilter,
        substeps: 1001,
    };
    for (text, problem, field) in [
        (
            good.replace("sample_time_s: 0.001", "sample_time_s: 5e-324"),
            InvalidScenario::SampleTimeTooShort {
                sample_time_s: 5e-324,
            },
            "sample_time_s",
        ),
        (
            good.replace("sample_time_s: 0.001", "sample_time_s: 9.99e-7"),
            InvalidScenario::SampleTimeTooShort {
                sample_time_s: 9.99e-7,
            },
            "sample_time_s",
        ),
        (
            good.replace("plant_substeps: 1,", "plant_substeps: 1001,"),
            plant,
            "plant_substeps",
        ),
        (
            good.replace("scheme: Explicit", "scheme: Substeps(1001)"),
            filter,
            "filter.IntegralSliding.scheme",
        ),
    ] {
        let s = Scenario::from_ron("x.ron", &text).unwrap();
        let e = s.build("x.ron", &scenarios()).err().unwrap();
        assert!(
            matches!(&e, ScenarioError::Invalid { problem: p, .. } if *p == problem),
            "{e}"
        );
        assert_eq!(problem.field(), field);
    }
    let at_bounds = good
        .replace("sample_time_s: 0.001", "sample_time_s: 1e-6")
        .replace("duration_s: 40.0", "duration_s: 0.001")
        .replace("plant_substeps: 1,", "plant_substeps: 1000,");
    let s = Scenario::from_ron("x.ron", &at_bounds).unwrap();
    assert!(s.build("x.ron", &scenarios()).is_ok());
}
