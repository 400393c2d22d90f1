//! What a user reads when a file is refused or a run stops: the file, the line and column, the
//! field being read, what was expected in plain words and what to do; each cause once; echoed
//! input and numbers in bounded length.

use crate::common::*;

use rlv_dynamics::{DynamicsError, Vehicle};
use rlv_scenario::Scenario;

/// One edit of a valid file: `from` (its first occurrence) becomes `to`; the error must point
/// at the first `at` from where `to` starts, name `field`, and say each of `says`.
struct Case {
    from: &'static str,
    to: &'static str,
    at: &'static str,
    field: &'static str,
    says: &'static [&'static str],
}

/// Applies `case` to `good`, parses it with `parse`, and checks the message.
fn check(good: &str, case: &Case, parse: impl Fn(&str) -> String) {
    assert!(good.contains(case.from), "`{}` not in the file", case.from);
    let bad = good.replacen(case.from, case.to, 1);
    let start = bad.find(case.to).unwrap();
    let at = start + bad[start..].find(case.at).unwrap();
    let (line, column) = line_column(&bad, at);
    let shown = parse(&bad);
    let head = format!("bad.ron:{line}:{column}: field `{}`: ", case.field);
    assert!(
        shown.starts_with(&head),
        "{}: expected `{head}…`, got {shown}",
        case.to
    );
    for s in case.says {
        assert!(shown.contains(s), "{}: no `{s}` in {shown}", case.to);
    }
}

const NUMBER: &str = "expected a number (such as 5.0 or -1.5e-3)";
const COMMA: &str = "expected `,` between two fields or elements, or a closing bracket";
const COUNT: &str = "must be a whole number from 1 to 4294967295";

/// Scenario mistakes, one per kind of message.
const SCENARIO_CASES: &[Case] = &[
    // A bare parser error names the field being parsed and says what was expected.
    Case {
        from: "alpha_deg: 5.62",
        to: "alpha_deg: five",
        at: "five",
        field: "initial.alpha_deg",
        says: &[NUMBER],
    },
    // A missing comma is reported where the next field starts, naming the field before it.
    Case {
        from: "duration_s: 40.0,",
        to: "duration_s: 40.0",
        at: "sample_time_s",
        field: "duration_s",
        says: &[COMMA],
    },
    // The same inside a loop also names the loop.
    Case {
        from: "k1: 80.0",
        to: "k1: x80",
        at: "x80",
        field: "observer.Ftsmdo.attitude.k1",
        says: &["in the attitude observer (Eq. (30))", NUMBER],
    },
    // A count is refused at its own field (not at the field before it).
    Case {
        from: "log_every: 10",
        to: "log_every: 0",
        at: "0",
        field: "log_every",
        says: &["0 ", COUNT],
    },
    // An integer beyond 64 bits names the field and the range.
    Case {
        from: "plant_substeps: 1",
        to: "plant_substeps: 99999999999999999999999",
        at: "999",
        field: "plant_substeps",
        says: &["1e23 ", COUNT],
    },
    Case {
        from: "plant_substeps: 1",
        to: "plant_substeps: -1",
        at: "-1",
        field: "plant_substeps",
        says: &["-1 ", COUNT],
    },
    Case {
        from: "jacobian_every: 10",
        to: "jacobian_every: 2.5",
        at: "2.5",
        field: "actuation.Paper.jacobian_every",
        says: &[COUNT, "without a decimal point"],
    },
    // A negative gain says which loop or stage it is in.
    Case {
        from: "rate: (alpha: 3.5, k1: 80.0",
        to: "rate: (alpha: 3.5, k1: -80.0",
        at: "-80.0",
        field: "observer.Ftsmdo.rate.k1",
        says: &[
            "in the rate observer (Eq. (31))",
            "-80 must be finite and > 0",
        ],
    },
    Case {
        from: "stage2: (kappa: 10.0",
        to: "stage2: (kappa: -10.0",
        at: "-10.0",
        field: "filter.IntegralSliding.stage2.kappa",
        says: &["in the filter stage 2 (Eq. (51))", "must be finite and > 0"],
    },
    Case {
        from: "inner_reaching: (lambda1: 4.5",
        to: "inner_reaching: (lambda1: -4.5",
        at: "-4.5",
        field: "controller.SuperTwisting.inner_reaching.lambda1",
        says: &[
            "in the inner controller loop (Eqs. (60)–(62))",
            "must be finite and > 0",
        ],
    },
    // A huge number is echoed in bounded length.
    Case {
        from: "duration_s: 40.0",
        to: "duration_s: -1e300",
        at: "-1e300",
        field: "duration_s",
        says: &["-1e300 must be a finite time > 0 s"],
    },
    // An unknown field names the fields that are known.
    Case {
        from: "duration_s: 40.0,",
        to: "duration_s: 40.0, colour: 3,",
        at: "colour",
        field: "colour",
        says: &["unknown field `colour`; expected one of `name`, `description`"],
    },
];

#[test]
fn scenario_mistakes_name_the_place_the_field_and_the_fix() {
    let good = paper();
    for case in SCENARIO_CASES {
        check(&good, case, |bad| {
            Scenario::from_ron("bad.ron", bad).unwrap_err().to_string()
        });
    }
}

/// Mistakes in the devices of a realistic scenario.
const DEVICE_CASES: &[Case] = &[
    Case {
        from: "delay_samples: 1,",
        to: "delay_samples: 10001,",
        at: "10001",
        field: "devices.attitude_sensor.delay_samples",
        says: &["10001 must be a whole number of samples from 0 to 10000"],
    },
    Case {
        from: "computation_delay_samples: 1,",
        to: "computation_delay_samples: 1.5,",
        at: "1.5",
        field: "devices.computation_delay_samples",
        says: &["1.5 must be a whole number of samples from 0 to 10000 (written without a decimal point or exponent)"],
    },
    Case {
        from: "noise_degps_per_rthz: (0.005,",
        to: "noise_degps_per_rthz: (-0.005,",
        at: "-0.005",
        field: "devices.rate_sensor.noise_degps_per_rthz[0]",
        says: &["-0.005 must be finite and ≥ 0"],
    },
    Case {
        from: "rate_limit_degps: 60.0",
        to: "rate_limit_degps: 0.0",
        at: "0.0",
        field: "devices.surface_actuators.rate_limit_degps",
        says: &["0 must be finite and > 0"],
    },
    Case {
        from: "seed: 1,",
        to: "seed: 1, sead: 2,",
        at: "sead",
        field: "devices.sead",
        says: &["unknown field `sead`; expected one of `seed`, `attitude_sensor`"],
    },
];

#[test]
fn device_mistakes_name_the_place_the_field_and_the_fix() {
    let good = std::fs::read_to_string(scenarios().join("realistic/proposed.ron")).unwrap();
    for case in DEVICE_CASES {
        check(&good, case, |bad| {
            Scenario::from_ron("bad.ron", bad).unwrap_err().to_string()
        });
    }
}

/// A moment lag with surface actuation is refused when the scenario is built, naming the field
/// and the alternative.
#[test]
fn a_moment_lag_needs_paper_actuation() {
    let good = std::fs::read_to_string(scenarios().join("realistic/proposed.ron")).unwrap();
    let bad = good.replacen("actuation: Paper(", "actuation: Surfaces(", 1);
    let s = Scenario::from_ron("bad.ron", &bad).unwrap();
    let Err(err) = s.build("bad.ron", &scenarios().join("realistic")) else {
        panic!("a moment lag with surface actuation must be refused");
    };
    let err = err.to_string();
    assert!(err.contains("devices.moment_lag_s"), "{err}");
    assert!(err.contains("devices.surface_actuators"), "{err}");
}

#[test]
fn vehicle_mistakes_name_the_place_the_field_and_the_fix() {
    let cases = [
        Case {
            from: "mass: 9375.0",
            to: "mass: heavy",
            at: "heavy",
            field: "mass",
            says: &[NUMBER],
        },
        Case {
            from: "damping: 0.02),\n        (frequency_radps: 53.92",
            to: "damping: 0.02)\n        (frequency_radps: 53.92",
            at: "(frequency_radps: 53.92",
            field: "modes",
            says: &[COMMA],
        },
        Case {
            from: "unit: SlugFt2",
            to: "unit: SlugFeet2",
            at: "SlugFeet2",
            field: "inertia.unit",
            says: &["unknown variant `SlugFeet2`; expected one of `KgM2`, `SlugFt2`"],
        },
    ];
    let good = rlv_dynamics::vehicle::WINGED_CONE_VEHICLE;
    for case in &cases {
        check(good, case, |bad| {
            Vehicle::from_ron("bad.ron", bad).unwrap_err().to_string()
        });
    }
    // A physical check names the field, and prints the value in bounded length.
    let bad = good.replacen("surface_limit_deg: 20.0", "surface_limit_deg: 1e300", 1);
    let shown = Vehicle::from_ron("bad.ron", &bad).unwrap_err().to_string();
    assert_eq!(
        shown,
        "bad.ron: field `surface_limit_deg`: 1e300 must be in (0, 45] deg (beyond 45° the aerodynamic data do not apply)"
    );
}

#[test]
fn database_mistakes_name_the_place_the_table_field_and_the_fix() {
    let cases = [
        Case {
            from: "points: [2.5, 3.0",
            to: "points: [2.5, three",
            at: "three",
            field: "tables[0].axes[0].points[1]",
            says: &[NUMBER],
        },
        Case {
            from: "out_of_range: Clamp",
            to: "out_of_range: Clap",
            at: "Clap",
            field: "tables[0].out_of_range",
            says: &["unknown variant `Clap`; expected one of `Clamp`, `Extrapolate`, `Error`"],
        },
    ];
    for case in &cases {
        check(rlv_aero::WINGED_CONE_DATABASE, case, |bad| {
            rlv_aero::TableSet::from_ron("bad.ron", bad)
                .unwrap_err()
                .to_string()
        });
    }
}

/// A byte that is not UTF-8 is located at its line and column, with the field it is in, and
/// the cause is said once; the same for the vehicle and database loaders.
#[test]
fn bytes_that_are_not_utf8_are_located_once() {
    let dir = temp("utf8");
    let text = paper();
    let at = text.find("5.62").unwrap();
    let mut bytes = text.into_bytes();
    bytes.insert(at, 0xFF);
    let (line, column) = line_column(std::str::from_utf8(&bytes[..at]).unwrap(), at);
    let path = dir.join("bad.ron");
    std::fs::write(&path, &bytes).unwrap();
    let shown = chain(&Scenario::load(&path).unwrap_err());
    let head = format!(
        "{}:{line}:{column}: field `initial.alpha_deg`: byte 0xFF",
        path.display()
    );
    assert!(shown.starts_with(&head), "{shown}");
    assert_eq!(shown.matches("not UTF-8").count(), 1, "{shown}");
    // The vehicle and the database say the same, at their own places.
    let vehicle = dir.join("bad.vehicle.ron");
    std::fs::write(&vehicle, b"Vehicle(\n  name: \"\xC0\x80\",").unwrap();
    let shown = chain(&Vehicle::load(&vehicle).unwrap_err());
    assert!(
        shown.ends_with(
            ":2:10: field `name`: byte 0xC0 (offset 18) is not UTF-8; save the file as UTF-8 text"
        ),
        "{shown}"
    );
    let aero = dir.join("bad.aero.ron");
    std::fs::write(&aero, b"AeroDatabase(name: \"\xFF\"").unwrap();
    let shown = chain(&rlv_aero::TableSet::load(&aero).unwrap_err());
    assert!(shown.contains(":1:21: field `name`: byte 0xFF"), "{shown}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file that cannot be read says why once, through every layer that wraps it.
#[test]
fn file_errors_state_their_cause_once() {
    let dir = temp("files");
    let base = paper();
    for (name, edit, names) in [
        ("scenario", None, "missing.ron"),
        (
            "vehicle",
            Some("    vehicle: File(\"gone.vehicle.ron\"),\n"),
            "gone.vehicle.ron",
        ),
        (
            "aero",
            Some("    aero: File(\"gone.aero.ron\"),\n"),
            "gone.aero.ron",
        ),
    ] {
        let path = match edit {
            None => dir.join("missing.ron"),
            Some(line) => {
                let p = dir.join(format!("{name}.ron"));
                std::fs::write(
                    &p,
                    base.replacen("    initial:", &format!("{line}    initial:"), 1),
                )
                .unwrap();
                p
            }
        };
        let shown = chain(&Scenario::load_and_build(&path).err().unwrap());
        assert_eq!(shown.matches("os error 2").count(), 1, "{name}: {shown}");
        assert_eq!(shown.matches("No such file").count(), 1, "{name}: {shown}");
        assert_eq!(shown.matches(names).count(), 1, "{name}: {shown}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A megabyte-long unknown field name is echoed cut to 64 characters, in the field's path
/// and in the message.
#[test]
fn long_input_is_echoed_cut_short() {
    let name = "z".repeat(1 << 20);
    let bad = paper().replacen(
        "duration_s: 40.0,",
        &format!("duration_s: 40.0, {name}: 1,"),
        1,
    );
    let shown = Scenario::from_ron("bad.ron", &bad).unwrap_err().to_string();
    assert!(shown.len() < 1000, "{} bytes", shown.len());
    let cut = format!("{}…", "z".repeat(64));
    assert_eq!(shown.matches(&cut).count(), 2, "{shown}");
    // Outside a loop the message is the reader's own; inside one, the loop's, cut as well.
    let bad = paper().replacen("derivative: Corrected", &format!("derivative: {name}"), 1);
    let shown = Scenario::from_ron("bad.ron", &bad).unwrap_err().to_string();
    assert!(shown.len() < 1000, "{} bytes", shown.len());
    assert!(
        shown.contains(&format!(
            "unknown variant `{cut}`; expected one of `Corrected`, `AsPrinted`"
        )),
        "{shown}"
    );
    let bad = paper().replacen(
        "discretization: Implicit",
        &format!("discretization: {name}"),
        1,
    );
    let shown = Scenario::from_ron("bad.ron", &bad).unwrap_err().to_string();
    assert!(shown.len() < 1000, "{} bytes", shown.len());
    assert!(
        shown.contains("in the attitude observer (Eq. (30))"),
        "{shown}"
    );
    assert!(shown.contains(&format!("{}…", "z".repeat(60))), "{shown}");
    assert!(!shown.contains(&"z".repeat(65)), "{shown}");
}

/// Brackets nested a hundred thousand deep are refused at once, where they start, naming the
/// field (the reader's depth limit itself is tested with a type that nests, in `rlv-aero`).
#[test]
fn deep_nesting_is_refused_at_its_place() {
    for (from, field) in [
        ("plant_substeps: 1", "plant_substeps"),
        ("alpha_deg: 5.62", "initial.alpha_deg"),
        ("deviations: [", "deviations[0]"),
    ] {
        let to = format!("{from}{}", "[".repeat(100_000));
        let bad = paper().replacen(from, &to, 1);
        let shown = Scenario::from_ron("bad.ron", &bad).unwrap_err().to_string();
        let at = bad.find(&to).unwrap() + from.len();
        let (line, _) = line_column(&bad, at);
        assert!(shown.starts_with(&format!("bad.ron:{line}:")), "{shown}");
        assert!(shown.contains(&format!("field `{field}`")), "{shown}");
        assert!(shown.len() < 300, "{shown}");
    }
}

/// Numbers in the plant's domain errors and in a stop are printed with at most 17 significant
/// digits, never as hundreds of digits.
#[test]
fn numbers_in_stop_and_domain_messages_are_bounded() {
    let mut x = rlv_dynamics::state::paper_initial_state();
    x[rlv_dynamics::idx::BETA] = 1e300;
    let e = rlv_dynamics::state::check(&x).unwrap_err();
    assert_eq!(
        e.to_string(),
        "beta = 5.729578e301° reached the singularity limit ±89.0° (Eqs. (12), (14) and G_Ω (23) divide by cos β)"
    );
    x = rlv_dynamics::state::paper_initial_state();
    x[rlv_dynamics::idx::V] = -1e300;
    let domain = rlv_dynamics::state::check(&x).unwrap_err();
    assert!(
        domain.to_string().starts_with("v = -1e300 is outside"),
        "{domain}"
    );
    let stop = cascade_sim::Stop {
        t: 1e300,
        k: 7,
        stage: cascade_sim::Stage::Sample,
        reason: cascade_sim::StopReason::Plant(e),
    };
    let shown = stop.to_string();
    assert!(
        shown.starts_with("run stopped at t = 1.000000e300 s (sample 7"),
        "{shown}"
    );
    let atmosphere = rlv_aero::atmosphere::AtmosphereError::OutOfRange {
        altitude_m: 1e300,
        min_m: 0.0,
        max_m: 120_000.0,
    };
    assert!(
        atmosphere.to_string().starts_with(
            "altitude h = 1e300 m is outside the atmosphere model's range [0, 120000] m"
        ),
        "{atmosphere}"
    );
    let argument = DynamicsError::Argument {
        name: "dt",
        value: -1.7976931348623157e308,
        requirement: "> 0",
    };
    assert_eq!(
        argument.to_string(),
        "dt = -1.7976931348623157e308 is not valid: it must be > 0"
    );
    for shown in [
        stop.to_string(),
        argument.to_string(),
        atmosphere.to_string(),
    ] {
        assert!(shown.len() < 200, "{shown}");
    }
}
