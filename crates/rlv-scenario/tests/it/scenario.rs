//! Scenario files: converted to SI and radians once, at load; the checks between fields, each
//! its own problem; the byte-order mark; causes printed once; a built scenario stepped and run.

use crate::common::*;
use std::path::Path;

use cascade_sim::Commands;
use rlv_dynamics::idx;
use rlv_scenario::{ActuationSpec, SurfaceLimit, SurfaceLimitDeg};
use rlv_scenario::{InvalidScenario, Scenario, ScenarioError, WrappedAngle};

fn text(name: &str) -> String {
    std::fs::read_to_string(scenarios().join(name)).unwrap()
}

#[test]
fn paper_scenario_converts_degrees_and_feet_once() {
    let b = Scenario::load_and_build(&scenarios().join("paper.ron")).unwrap();
    assert!((b.x0[idx::BETA] - 28.65f64.to_radians()).abs() < 1e-15);
    assert!((b.x0[idx::ALPHA] - 0.098_087).abs() < 1e-6);
    assert_eq!(b.x0[idx::H], 30_000.0);
    // 10⁶ ft·lbf in N·m, and the paper's d_w at t = 0: 10⁶/Ixx (slug·ft²) rad/s².
    assert!((b.plant.perturbations().d_w_amplitude - 1.355_817_9e6).abs() < 1.0);
    assert!((b.plant.paper_d_w(0.0)[0] - 1e6 / 434_270.0).abs() < 1e-4);
    // Commands: α_d = 5° + 1° sin(πt/10) at t = 5 s is 6°; its derivative at 0 is (π/10)·1°/s.
    let r = b.commands.reference(5.0);
    assert!((r.omega_d[0] - 6f64.to_radians()).abs() < 1e-12);
    let r0 = b.commands.reference(0.0);
    assert!((r0.omega_d_dot[0] - (core::f64::consts::PI / 10.0) * 1f64.to_radians()).abs() < 1e-12);
    assert_eq!(b.timing.samples(), 40_000);
}

/// `surface_limit_deg: Vehicle` takes the vehicle file's limit; `Override(x)` replaces it, and
/// the override is what the allocator gets.
#[test]
fn the_surface_limit_is_the_vehicles_unless_overridden() {
    let b = Scenario::load_and_build(&scenarios().join("paper.ron")).unwrap();
    let mut s = b.scenario().clone();
    let vehicle_limit = b.plant.vehicle().surface_limit;
    assert_eq!(vehicle_limit, 20f64.to_radians());
    assert_eq!(b.plant.allocator().limits, [vehicle_limit; 3]);
    s.actuation = ActuationSpec::Paper {
        surface_limit_deg: SurfaceLimit::Override(SurfaceLimitDeg::new(12.5).unwrap()),
        jacobian_every: rlv_scenario::Count::ONE,
        allocation_model: Default::default(),
    };
    let b = s.build("paper.ron", &scenarios()).unwrap();
    assert_eq!(b.plant.allocator().limits, [12.5f64.to_radians(); 3]);
    assert_eq!(b.plant.vehicle().surface_limit, vehicle_limit);
    assert_eq!(b.plant.allocator().jacobian_every, 1);
}

/// Checks between fields are made when the scenario is built: each is its own problem, with
/// the values that do not fit; its message names the field and the fix.
#[test]
fn fields_that_do_not_fit_together_name_the_field_and_the_fix() {
    use InvalidScenario::*;
    type Is = fn(&InvalidScenario) -> bool;
    let cases: [(&str, &str, Is, &str, &str); 10] = [
        (
            "sample_time_s: 0.001",
            "sample_time_s: 41.0",
            |p| {
                *p == SampleTimeExceedsDuration {
                    sample_time_s: 41.0,
                    duration_s: 40.0,
                }
            },
            "sample_time_s",
            "must not exceed duration_s",
        ),
        (
            "duration_s: 40.0",
            "duration_s: 1.0e6",
            |p| matches!(p, TooManySamples { samples } if *samples > 1e8),
            "duration_s",
            "shorten the run or lengthen sample_time_s",
        ),
        (
            "sample_time_s: 0.001",
            "sample_time_s: 1e-7",
            |p| {
                *p == SampleTimeTooShort {
                    sample_time_s: 1e-7,
                }
            },
            "sample_time_s",
            "shorter than the shortest sample time, 1e-6 s; lengthen it",
        ),
        // A mode RK4 cannot integrate at this step.
        (
            "sample_time_s: 0.001",
            "sample_time_s: 0.03",
            |p| matches!(p, UnstableMode { step_s, substeps_needed, .. } if *step_s == 0.03 && *substeps_needed == 2.0),
            "plant_substeps",
            "beyond RK4's stability limit 2.8: raise plant_substeps to at least 2",
        ),
        // Values each in their type's range that overflowed the first command.
        (
            "period_s: 20.0",
            "period_s: 1e-300",
            |p| {
                *p == CommandPeriod {
                    period_s: 1e-300,
                    sample_time_s: 0.001,
                }
            },
            "commands",
            "period_s = 1e-300 s is shorter than two samples (0.002 s)",
        ),
        (
            "amplitude_deg: (1.0, 1.0, 2.0)",
            "amplitude_deg: (1.0, 1.0, 1e308)",
            |p| {
                *p == BankAmplitude {
                    amplitude_deg: 1e308,
                }
            },
            "commands",
            "keep it within ±180°",
        ),
        (
            "rates_degps: (0.0, 0.0, 0.0)",
            "rates_degps: (0.0, 1e308, 0.0)",
            |p| {
                *p == BodyRate {
                    axis: 1,
                    rate_degps: 1e308,
                }
            },
            "initial.rates_degps",
            "rate q = 1e308 deg/s: give body rates within ±3600 deg/s",
        ),
        // Angles taken modulo 360° that are no angle once wrapped.
        (
            "bank_deg: -5.46",
            "bank_deg: 1e19",
            |p| {
                *p == TooManyTurns {
                    angle: WrappedAngle::Bank,
                    angle_deg: 1e19,
                }
            },
            "initial.bank_deg",
            "1e19° is more than ten turns: give the angle within ±3600°",
        ),
        (
            "heading_deg: 0.0",
            "heading_deg: -3600.5",
            |p| {
                *p == TooManyTurns {
                    angle: WrappedAngle::Heading,
                    angle_deg: -3600.5,
                }
            },
            "initial.heading_deg",
            "give the angle within ±3600°",
        ),
        (
            "mean_deg: (5.0, 0.0, -5.0)",
            "mean_deg: (5.0, 0.0, 1e308)",
            |p| {
                *p == TooManyTurns {
                    angle: WrappedAngle::CommandedBank,
                    angle_deg: 1e308,
                }
            },
            "commands.mean_deg[2]",
            "more than ten turns",
        ),
    ];
    for (from, to, is, field, fix) in cases {
        let s = Scenario::from_ron("x.ron", &text("paper.ron").replacen(from, to, 1)).unwrap();
        let e = s.build("x.ron", &scenarios()).err().unwrap();
        let shown = e.to_string();
        let ScenarioError::Invalid { problem, .. } = &e else {
            panic!("{to}: not an invalid combination: {shown}")
        };
        assert!(is(problem), "{to}: {problem:?}");
        assert_eq!(problem.field(), field, "{to}");
        assert!(
            shown.starts_with(&format!("x.ron: field `{field}`: ")) && shown.contains(fix),
            "{shown}"
        );
    }
}

/// A byte-order mark at the start of a file (as some editors write) is not part of the text.
#[test]
fn a_leading_byte_order_mark_is_skipped() {
    let plain = text("paper.ron");
    let marked = format!("\u{feff}{plain}");
    assert_eq!(
        Scenario::from_ron("x.ron", &marked).unwrap(),
        Scenario::from_ron("x.ron", &plain).unwrap()
    );
    // Only at the start: elsewhere it is a character the parser names.
    let inside = plain.replacen("    initial:", "\u{feff}    initial:", 1);
    assert!(Scenario::from_ron("x.ron", &inside).is_err());
}

/// A cause is printed once: by the error that owns it, not again by the one that wraps it.
#[test]
fn causes_are_not_repeated() {
    let e = Scenario::load(Path::new("no/such/scenario.ron")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }), "{e}");
    let os = std::error::Error::source(&e).unwrap().to_string();
    let full = chain(&e);
    assert!(
        full.starts_with("no/such/scenario.ron: cannot read"),
        "{full}"
    );
    assert_eq!(full.matches(&os).count(), 1, "{full}");
    // A vehicle file that is missing: the scenario's error names the field, the vehicle's
    // error names its file, each once.
    let dir = std::env::temp_dir().join(format!("rlv-sim-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("s.ron");
    let t = text("paper.ron").replacen(
        "    initial:",
        "    vehicle: File(\"gone.vehicle.ron\"),\n    initial:",
        1,
    );
    std::fs::write(&p, t).unwrap();
    let e = Scenario::load_and_build(&p).err().unwrap();
    // An input error with the operating system's own error as its cause, as for the aero file.
    assert!(
        matches!(
            &e,
            ScenarioError::Input {
                field: Some("vehicle"),
                source: rlv_files::FileError::Io { error, .. },
                ..
            } if error.kind() == std::io::ErrorKind::NotFound
        ),
        "{e:?}"
    );
    let full = chain(&e);
    assert!(
        full.contains("field `vehicle`") && full.contains("gone.vehicle.ron"),
        "{full}"
    );
    assert_eq!(full.matches("gone.vehicle.ron").count(), 1, "{full}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every realistic scenario flies the same devices (the comparison is between designs, not
/// between sensors): their `devices` equal `realistic/proposed.ron`'s, except that surface
/// actuation has no moment lag. Each builds, and only with the devices it states.
#[test]
fn the_realistic_scenarios_share_their_devices() {
    let dir = scenarios().join("realistic");
    let reference = Scenario::load(&dir.join("proposed.ron")).unwrap().devices;
    assert!(!reference.is_ideal());
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let s = Scenario::load(&path).unwrap();
        let mut want = reference;
        if matches!(s.actuation, ActuationSpec::Surfaces { .. }) {
            want.moment_lag_s = None;
        }
        assert_eq!(s.devices, want, "{}", path.display());
        let built = s.build(&path.display().to_string(), &dir).unwrap();
        assert_eq!(built.devices.computation_delay, 1);
        assert!(!built.plant.actuators().is_none());
        n += 1;
    }
    assert!(n >= 5, "{n} realistic scenarios");
}

/// A scenario's name names its result files: one that could leave the results folder, hide a
/// file or not fit a file name is refused where it is read, with its line and the rule.
#[test]
fn a_name_that_cannot_be_a_file_name_is_refused_at_its_line() {
    let text = std::fs::read_to_string(scenarios().join("paper.ron")).unwrap();
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with("name: \"paper\""))
        .expect("paper.ron names itself")
        + 1;
    let long = "a".repeat(rlv_scenario::MAX_NAME_LEN + 1);
    for bad in [
        "../escape",
        "a/b",
        ".hidden",
        "-option",
        "",
        "with space",
        long.as_str(),
    ] {
        let changed = text.replacen("name: \"paper\"", &format!("name: \"{bad}\""), 1);
        let err = Scenario::from_ron("paper.ron", &changed).unwrap_err();
        let message = err.to_string();
        assert!(
            message.contains("cannot be a file name"),
            "{bad}: {message}"
        );
        assert!(
            message.contains(&format!(":{line}:")),
            "{bad}: line {line} in {message}"
        );
        assert!(!rlv_scenario::is_portable_name(bad), "{bad}");
    }
    let longest = "b".repeat(rlv_scenario::MAX_NAME_LEN);
    for good in ["paper", "paper-smc_2.v1", longest.as_str()] {
        let changed = text.replacen("name: \"paper\"", &format!("name: \"{good}\""), 1);
        assert_eq!(
            Scenario::from_ron("paper.ron", &changed).unwrap().name,
            good
        );
    }
}
