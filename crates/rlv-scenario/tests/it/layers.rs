//! Layered scenario files: a `base` and the fields that differ, loaded as the full scenario
//! they stand for; every mistake located in the file that makes it.

use std::path::{Path, PathBuf};

use crate::common::*;
use rlv_scenario::{Scenario, ScenarioError, Setting};

/// A fresh folder under the target directory for one test, with `paper.ron` copied in.
fn folder(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("layers-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("paper.ron"), paper()).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    p
}

const SMC_LAYER: &str = r#"// The comparison, as the differences from the paper's case.
(
    base: "paper.ron",
    name: "paper-smc",
    observer: None,
    filter: FirstOrder(tau_s: 0.02),
    controller: ConventionalSmc(
        outer: (k: 2.0, rho: 0.02, phi: 0.01),
        inner: (k: 30.0, rho: 8.0, phi: 0.02),
    ),
)
"#;

/// A layer loads as its base with its fields set, and a layer may stand on another layer.
#[test]
fn a_layer_is_its_base_with_its_fields_replaced() {
    let dir = folder("replaced");
    let layer = write(&dir, "smc.ron", SMC_LAYER);
    let got = Scenario::load(&layer).unwrap();
    let paper = Scenario::load(&dir.join("paper.ron")).unwrap();
    let set: Vec<Setting> = [
        "name=\"paper-smc\"",
        "observer=None",
        "filter=FirstOrder(tau_s: 0.02)",
        "controller=ConventionalSmc(outer: (k: 2.0, rho: 0.02, phi: 0.01), inner: (k: 30.0, rho: 8.0, phi: 0.02))",
    ]
    .iter()
    .map(|t| t.parse().unwrap())
    .collect();
    assert_eq!(got, paper.with_settings(&set).unwrap());
    // The shipped comparison, whose other fields are the paper's.
    let mut shipped = Scenario::load(&scenarios().join("paper-smc.ron")).unwrap();
    shipped.description.clone_from(&got.description);
    shipped.deviations.clone_from(&got.deviations);
    assert_eq!(got, shipped);
    // A layer on the layer, in a subfolder: its base path is relative to its own folder.
    let top = write(
        &dir,
        "more/slow-filter.ron",
        "(base: \"../smc.ron\", name: \"slow\", filter: FirstOrder(tau_s: 0.05))",
    );
    let t = Scenario::load(&top).unwrap();
    assert_eq!(t.name, "slow");
    assert_eq!(t.controller, got.controller);
    assert_ne!(t.filter, got.filter);
    let built = Scenario::load_and_build(&top).unwrap();
    assert_eq!(built.scenario().name, "slow");
}

/// Each mistake in a layer is reported at its line and column in the layer, with the field.
#[test]
fn a_mistake_in_a_layer_is_located_in_the_layer() {
    let dir = folder("mistakes");
    // (layer text, line, words)
    let cases: &[(&str, usize, &[&str])] = &[
        (
            "(\n    base: \"paper.ron\",\n    filter: FirstOrder(tau_s: -1.0),\n)",
            3,
            &["filter.FirstOrder.tau_s", "-1"],
        ),
        (
            "(\n    base: \"paper.ron\",\n\n    controler: None,\n)",
            4,
            &["controler", "controller"],
        ),
        (
            "(\n    base: 3.0,\n    name: \"x\",\n)",
            2,
            &["base", "in quotes"],
        ),
        (
            "(base: \"paper.ron\", base: \"paper.ron\")",
            1,
            &["one base"],
        ),
        (
            "(\n  base: \"paper.ron\",\n  observer: Ftsmdo(attitude: (alpha: 3.5)),\n)",
            3,
            &["observer", "missing"],
        ),
    ];
    for (i, (text, line, words)) in cases.iter().enumerate() {
        let p = write(&dir, &format!("bad{i}.ron"), text);
        let e = Scenario::load(&p).unwrap_err();
        let shown = e.to_string();
        let ScenarioError::Parse(pe) = &e else {
            panic!("case {i}: not a located error: {shown}");
        };
        assert_eq!(pe.line(), *line, "case {i}: {shown}");
        assert!(pe.file().ends_with(&format!("bad{i}.ron")), "{shown}");
        for w in *words {
            assert!(shown.contains(w), "case {i}: `{w}` missing from: {shown}");
        }
    }
}

/// A missing base names the base's file; a mistake in the base is reported in the base; a
/// chain of bases that loops ends with the limit's message.
#[test]
fn the_base_is_read_as_a_file_of_its_own() {
    let dir = folder("base");
    let p = write(&dir, "orphan.ron", "(base: \"nowhere.ron\", name: \"x\")");
    let e = Scenario::load(&p).unwrap_err();
    assert_eq!(e.kind(), "io", "{e}");
    assert!(e.to_string().contains("nowhere.ron"), "{e}");

    write(&dir, "broken.ron", &paper().replace("p: 3.0", "p: x3.0"));
    let p = write(&dir, "on-broken.ron", "(base: \"broken.ron\", name: \"x\")");
    let e = Scenario::load(&p).unwrap_err();
    let ScenarioError::Parse(pe) = &e else {
        panic!("{e}");
    };
    assert!(pe.file().ends_with("broken.ron"), "{e}");

    let p = write(&dir, "loop.ron", "(base: \"loop.ron\", name: \"x\")");
    let e = Scenario::load(&p).unwrap_err();
    assert!(
        e.to_string()
            .contains(&rlv_scenario::layers::MAX_LAYERS.to_string()),
        "{e}"
    );
}

/// A base in another folder that names a vehicle file by a relative path is refused: the
/// path would be read from the wrong folder.
#[test]
fn a_relative_vehicle_file_of_a_base_elsewhere_is_refused() {
    let dir = folder("relative");
    let text = paper().replace(
        "    name: \"paper\",",
        "    name: \"paper\",\n    vehicle: File(\"my.vehicle.ron\"),",
    );
    assert_ne!(text, paper(), "the vehicle line was not added");
    write(&dir, "with-file.ron", &text);
    let p = write(
        &dir,
        "sub/layer.ron",
        "(base: \"../with-file.ron\", name: \"x\")",
    );
    let e = Scenario::load(&p).unwrap_err();
    assert!(e.to_string().contains("my.vehicle.ron"), "{e}");
    // Beside its base, the same layer loads (the file is found when the scenario is built).
    let p = write(&dir, "layer.ron", "(base: \"with-file.ron\", name: \"x\")");
    assert_eq!(Scenario::load(&p).unwrap().name, "x");
}

/// The layer of docs/getting-started.md loads beside `paper.ron` and builds.
#[test]
fn the_getting_started_layer_loads() {
    let doc = std::fs::read_to_string(scenarios().join("../docs/getting-started.md")).unwrap();
    let start = doc.find("```ron\n").expect("a RON example") + "```ron\n".len();
    let text = &doc[start..start + doc[start..].find("```").unwrap()];
    let dir = folder("getting-started");
    let p = write(&dir, "my-case.ron", text);
    let built = Scenario::load_and_build(&p).unwrap();
    assert_eq!(built.scenario().name, "my-case");
    assert_eq!(built.scenario().disturbances.f_omega_fraction.get(), 0.2);
}

/// The column of a mistake inside a value is its column in the layer, also on a later line of a
/// value written over several lines, after a comment and after text that is not ASCII; a field
/// given twice is refused at its second place; a leading byte-order mark is skipped.
#[test]
fn a_mistake_is_at_its_column_and_a_field_is_given_once() {
    let dir = folder("columns");
    // (layer text, line, column, words)
    let cases: &[(&str, usize, usize, &[&str])] = &[
        (
            "(\n    base: \"paper.ron\",\n    filter: FirstOrder(tau_s: -1.0),\n)",
            3,
            31,
            &["tau_s"],
        ),
        (
            "(\n    base: \"paper.ron\",\n    description: \"α, β, μ\", filter: FirstOrder(tau_s: -1.0),\n)",
            3,
            55,
            &["tau_s"],
        ),
        (
            "(\n    base: \"paper.ron\",\n    // the filter\n    filter: FirstOrder(\n        tau_s: -1.0,\n    ),\n)",
            5,
            16,
            &["tau_s"],
        ),
        (
            "(\n    base: \"paper.ron\",\n    name: \"a\",\n    name: \"b\",\n)",
            4,
            11,
            &["twice"],
        ),
        (
            "\u{feff}(\n    base: \"paper.ron\",\n    filter: FirstOrder(tau_s: -1.0),\n)",
            3,
            31,
            &["tau_s"],
        ),
    ];
    for (i, (text, line, column, words)) in cases.iter().enumerate() {
        let p = write(&dir, &format!("c{i}.ron"), text);
        let e = Scenario::load(&p).unwrap_err();
        let ScenarioError::Parse(pe) = &e else {
            panic!("case {i}: {e}");
        };
        assert_eq!((pe.line(), pe.column()), (*line, *column), "case {i}: {e}");
        for w in *words {
            assert!(e.to_string().contains(w), "case {i}: `{w}` missing: {e}");
        }
    }
}

/// A layer in another folder that gives its own vehicle file is not refused: the file is its
/// own, read from its folder.
#[test]
fn a_layer_elsewhere_may_give_its_own_vehicle_file() {
    let dir = folder("own-vehicle");
    let text = paper().replace(
        "    name: \"paper\",",
        "    name: \"paper\",\n    vehicle: File(\"my.vehicle.ron\"),",
    );
    write(&dir, "with-file.ron", &text);
    let p = write(
        &dir,
        "sub/layer.ron",
        "(base: \"../with-file.ron\", name: \"x\", vehicle: File(\"mine.vehicle.ron\"))",
    );
    let s = Scenario::load(&p).unwrap();
    assert_eq!(
        s.vehicle,
        rlv_scenario::VehicleSource::File("mine.vehicle.ron".into())
    );
    // The chain of files, nearest first.
    let top = write(&dir, "sub/top.ron", "(base: \"layer.ron\", name: \"y\")");
    let text = std::fs::read_to_string(&top).unwrap();
    let chain = rlv_scenario::layers::bases(&top, &text);
    assert_eq!(chain.len(), 2, "{chain:?}");
    assert!(chain[0].ends_with("layer.ron") && chain[1].ends_with("with-file.ron"));
}
