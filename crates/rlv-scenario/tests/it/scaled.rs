//! Every input scaled at once (`Scenario::scaled`), and the settling dwell's check.

use rlv_scenario::{InvalidScenario, Scenario, ScenarioError};

use crate::common::scenarios;

fn paper() -> Scenario {
    Scenario::load(&scenarios().join("paper.ron")).unwrap()
}

/// Every real number moves by the factor; whole numbers and choices do not; 1 is the identity.
#[test]
fn scaled_moves_every_real_number_and_nothing_else() {
    let s = paper();
    assert_eq!(s.scaled(1.0).unwrap(), s);
    let t = s.scaled(1.5).unwrap();
    assert_eq!(t.duration_s.get(), 1.5 * s.duration_s.get());
    assert_eq!(t.initial.beta_deg.get(), 1.5 * s.initial.beta_deg.get());
    assert_eq!(
        t.disturbances.d_w_amplitude_ftlbf.get(),
        1.5 * s.disturbances.d_w_amplitude_ftlbf.get()
    );
    assert_eq!(t.plant_substeps, s.plant_substeps);
    assert_eq!(t.log_every, s.log_every);
    assert_eq!(t.sensitivity, s.sensitivity);
    assert_eq!(t.devices.seed, s.devices.seed);
    // A factor that breaks a range is refused with the schema's own message, at the field.
    let err = s.scaled(-1.0).unwrap_err().to_string();
    assert!(
        err.contains("every number × -1") && err.contains("must be"),
        "{err}"
    );
}

/// A settling dwell longer than the run is refused at the field, with the fix.
#[test]
fn a_dwell_longer_than_the_run_is_refused() {
    let mut s = paper();
    s.metrics.settle_dwell_s = Some(rlv_scenario::NonNegative::new(41.0).unwrap());
    let Err(ScenarioError::Invalid { problem, .. }) = s.build("paper.ron", &scenarios()) else {
        panic!("a 41 s dwell in a 40 s run must be refused");
    };
    assert!(matches!(
        problem,
        InvalidScenario::DwellLongerThanRun { .. }
    ));
    assert_eq!(problem.field(), "metrics.settle_dwell_s");
    assert!(problem.to_string().contains("at most 40 s"), "{problem}");
    s.metrics.settle_dwell_s = Some(rlv_scenario::NonNegative::new(40.0).unwrap());
    assert!(s.build("paper.ron", &scenarios()).is_ok());
}

/// The plant-model choices of a scenario reach the built plant: the force deflection terms
/// (`force_deflections`, the paper's Eqs. (9)–(11) with `Omitted`) and the moment
/// effectiveness of paper actuation.
#[test]
fn the_plant_model_choices_reach_the_plant() {
    use rlv_dynamics::ForceDeflections;
    let s = paper();
    let built = s.build("paper.ron", &scenarios()).unwrap();
    assert_eq!(built.plant.force_deflections(), ForceDeflections::Included);
    assert_eq!(built.plant.perturbations().moment_effectiveness, [1.0; 3]);
    let text = std::fs::read_to_string(scenarios().join("paper.ron"))
        .unwrap()
        .replace(
            "disturbances: (",
            "force_deflections: Omitted,\n    disturbances: (moment_effectiveness: (0.9, 1.0, 1.1), ",
        );
    let t = Scenario::from_ron("paper.ron", &text).unwrap();
    let built = t.build("paper.ron", &scenarios()).unwrap();
    assert_eq!(built.plant.force_deflections(), ForceDeflections::Omitted);
    assert_eq!(
        built.plant.perturbations().moment_effectiveness,
        [0.9, 1.0, 1.1]
    );
}

/// The allocator's moment model is a choice of either actuation mode: `Full` unless the
/// scenario says otherwise, and written back as read.
#[test]
fn the_allocation_model_reaches_the_allocator_in_both_modes() {
    use rlv_aero::allocation::AllocationModel;
    let text = std::fs::read_to_string(scenarios().join("paper.ron")).unwrap();
    let paper = Scenario::from_ron("paper.ron", &text).unwrap();
    let built = paper.build("paper.ron", &scenarios()).unwrap();
    assert_eq!(built.plant.allocator().model, AllocationModel::Full);
    for to in ["Paper(", "Surfaces("] {
        let changed = text.replace(
            "actuation: Paper(surface_limit_deg",
            &format!("actuation: {to}allocation_model: OddRollYaw, surface_limit_deg"),
        );
        assert_ne!(changed, text);
        let s = Scenario::from_ron("paper.ron", &changed).unwrap();
        let built = s.build("paper.ron", &scenarios()).unwrap();
        assert_eq!(
            built.plant.allocator().model,
            AllocationModel::OddRollYaw,
            "{to}"
        );
        let again: Scenario = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(again, s, "{to}");
    }
}
