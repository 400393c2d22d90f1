//! Settings: any field set by its path to a value written in RON, enums and groups included,
//! read by the field's own type; every refusal names the setting, the field and the fix.

use crate::common::*;

use proptest::prelude::*;
use rlv_scenario::st_reexports::SurfaceDerivative;
use rlv_scenario::{ControllerSpec, FieldPath, ObserverSpec, OverrideError, Scenario, Setting};

fn load(name: &str) -> Scenario {
    Scenario::load(&scenarios().join(name)).unwrap()
}

fn settings(texts: &[&str]) -> Vec<Setting> {
    texts.iter().map(|t| t.parse().unwrap()).collect()
}

/// Every field in which `paper-smc.ron` differs from `paper.ron`, set on `paper.ron`, gives
/// `paper-smc.ron`: whole enum fields switched to another variant with their own fields.
#[test]
fn the_comparison_is_the_paper_case_with_its_differences_set() {
    let smc = load("paper-smc.ron");
    let set = settings(&[
        "name=\"paper-smc\"",
        "observer=None",
        "filter=FirstOrder(tau_s: 0.02)",
        "controller=ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01), inner: (k: 30.0, rho: 8.0, phi: 0.02))",
    ]);
    let mut got = load("paper.ron").with_settings(&set).unwrap();
    got.description.clone_from(&smc.description);
    got.deviations.clone_from(&smc.deviations);
    assert_eq!(got, smc);
}

/// A number set as text is the number override; a unit variant is set inside its enum; with
/// no settings the scenario is unchanged.
#[test]
fn a_setting_changes_its_field_only() {
    let paper = load("paper.ron");
    assert_eq!(paper.with_settings(&[]).unwrap(), paper);
    let beta: FieldPath = "initial.beta_deg".parse().unwrap();
    assert_eq!(
        paper
            .with_settings(&settings(&["initial.beta_deg = 1.25"]))
            .unwrap(),
        paper.with_overrides(&[(beta, 1.25)]).unwrap()
    );
    for path in [
        "controller.derivative",
        "controller.SuperTwisting.derivative",
    ] {
        let t = paper
            .with_settings(&settings(&[&format!("{path}=AsPrinted")]))
            .unwrap();
        let ControllerSpec::SuperTwisting { derivative, .. } = &t.controller else {
            panic!("the controller changed variant: {:?}", t.controller);
        };
        assert_eq!(*derivative, SurfaceDerivative::AsPrinted);
        let mut back = t.clone();
        back.controller = paper.controller;
        assert_eq!(back, paper, "{path} changed another field");
    }
    // A later setting of the same field wins.
    let twice = settings(&["observer=None", "observer=None", "initial.beta_deg=2"]);
    let t = paper.with_settings(&twice).unwrap();
    assert_eq!(t.observer, ObserverSpec::None);
    assert_eq!(t.initial.beta_deg.get(), 2.0);
}

/// Each mistake is refused naming the setting, the field the schema refused, and its reason.
#[test]
fn each_refused_setting_names_the_field_and_the_reason() {
    let paper = load("paper.ron");
    // (setting, kind, words the message must contain)
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "controller.derivative=Printed",
            "refused",
            &[
                "controller.derivative",
                "controller.SuperTwisting.derivative",
                "Printed",
                "AsPrinted",
            ],
        ),
        (
            "sample_time_s=-0.001",
            "refused",
            &["sample_time_s", "-0.001"],
        ),
        (
            "filter=FirstOrder(tau_s: )",
            "refused",
            &["filter", "FirstOrder(tau_s: )", "1:"],
        ),
        (
            "filter=FirstOrder(tau: 0.02)",
            "refused",
            &["filter", "tau"],
        ),
        (
            "initial.beta_deg=Implicit",
            "refused",
            &["initial.beta_deg", "Implicit"],
        ),
        (
            "controller.outer_surface=(l0: 0.95, l1: 2.0, l2: 1.0, m: 0.5, n: 0.6)",
            "refused",
            &["controller.SuperTwisting.outer_surface"],
        ),
        (
            "initial.gamma_deg=1.0",
            "unknown_field",
            &["initial", "gamma_deg", "beta_deg"],
        ),
        (
            "controller.outer.k=2.0",
            "wrong_variant",
            &["SuperTwisting", "outer"],
        ),
    ];
    for (text, kind, words) in cases {
        let e = paper.with_settings(&settings(&[text])).unwrap_err();
        let shown = e.to_string();
        assert_eq!(e.kind(), *kind, "{text}: {shown}");
        for w in *words {
            assert!(shown.contains(w), "{text}: `{w}` missing from: {shown}");
        }
    }
}

/// Text that is not `PATH=VALUE` is refused before any scenario, saying what to write.
#[test]
fn a_setting_needs_a_path_and_a_value() {
    for text in [
        "initial.beta_deg",
        "initial.beta_deg=",
        "initial.beta_deg=  ",
    ] {
        let e = text.parse::<Setting>().unwrap_err();
        assert_eq!(e.kind(), "no_value", "{text}");
        assert!(e.to_string().contains("PATH=VALUE"), "{e}");
    }
    let e = "initial..beta_deg=1".parse::<Setting>().unwrap_err();
    assert_eq!(e.kind(), "bad_path");
    let s: Setting = " controller.derivative =  AsPrinted ".parse().unwrap();
    assert_eq!(s.to_string(), "controller.derivative=AsPrinted");
    assert!(matches!(
        "x=1".parse::<Setting>(),
        Ok(Setting { value, .. }) if value == "1"
    ));
    let _: OverrideError = "=1".parse::<Setting>().unwrap_err();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// No value text panics: it is read or refused.
    #[test]
    fn no_value_text_panics(value in ".{1,40}", field in 0usize..4) {
        let paper = load("paper.ron");
        let path = ["controller", "initial.beta_deg", "filter", "devices"][field];
        if let Ok(s) = format!("{path}={value}").parse::<Setting>() {
            let _ = paper.with_settings(&[s]);
        }
    }
}
