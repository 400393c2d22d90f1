//! Scenario files: converted to SI and radians once, at load; every value checked as it is
//! read, with the error at the value's own line and column, naming the field, the loop or
//! stage it belongs to and what it must be.

use crate::common::*;
use std::path::Path;

use cascade_sim::Commands;
use rlv_dynamics::idx;
use rlv_scenario::{ActuationSpec, SurfaceLimit, SurfaceLimitDeg};
use rlv_scenario::{Scenario, ScenarioError};

fn text(name: &str) -> String {
    std::fs::read_to_string(scenarios().join(name)).unwrap()
}

#[test]
fn paper_scenario_converts_degrees_and_feet_once() {
    let (_, b) = Scenario::load_and_build(&scenarios().join("paper.ron")).unwrap();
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
    let (mut s, b) = Scenario::load_and_build(&scenarios().join("paper.ron")).unwrap();
    let vehicle_limit = b.plant.vehicle().surface_limit;
    assert_eq!(vehicle_limit, 20f64.to_radians());
    assert_eq!(b.plant.allocator().limits, [vehicle_limit; 3]);
    s.actuation = ActuationSpec::Paper {
        surface_limit_deg: SurfaceLimit::Override(SurfaceLimitDeg::new(12.5).unwrap()),
        jacobian_every: rlv_scenario::Count::ONE,
    };
    let b = s.build("paper.ron", &scenarios()).unwrap();
    assert_eq!(b.plant.allocator().limits, [12.5f64.to_radians(); 3]);
    assert_eq!(b.plant.vehicle().surface_limit, vehicle_limit);
    assert_eq!(b.plant.allocator().jacobian_every, 1);
}

/// One bad value in a scenario file: `from` (first occurrence in `base`) becomes `to`, whose
/// last occurrence of `at` is where the error must point.
struct Bad {
    base: &'static str,
    from: &'static str,
    to: &'static str,
    at: &'static str,
    field: &'static str,
    part: &'static str,
    bound: &'static str,
}

const fn bad(
    from: &'static str,
    to: &'static str,
    at: &'static str,
    field: &'static str,
    part: &'static str,
    bound: &'static str,
) -> Bad {
    Bad {
        base: "paper.ron",
        from,
        to,
        at,
        field,
        part,
        bound,
    }
}

const SECONDS: &str = "must be a finite time > 0 s";
const POSITIVE: &str = "must be finite and > 0";

/// For each kind of checked value, a bad one (in each loop or stage where the kind is shared).
const BAD_VALUES: &[Bad] = &[
    bad(
        "duration_s: 40.0",
        "duration_s: -40.0",
        "-40.0",
        "duration_s",
        "",
        SECONDS,
    ),
    bad(
        "sample_time_s: 0.001",
        "sample_time_s: 0.0",
        "0.0",
        "sample_time_s",
        "",
        SECONDS,
    ),
    bad(
        "plant_substeps: 1",
        "plant_substeps: 0",
        "0",
        "plant_substeps",
        "",
        "must be a whole number from 1 to 4294967295",
    ),
    bad(
        "jacobian_every: 10",
        "jacobian_every: 0",
        "0",
        "actuation.Paper.jacobian_every",
        "",
        "must be a whole number from 1 to 4294967295",
    ),
    bad(
        "surface_limit_deg: Vehicle",
        "surface_limit_deg: Override(50.0)",
        "50.0",
        "actuation.Paper.surface_limit_deg.Override",
        "",
        "must be in (0, 45] deg",
    ),
    bad(
        "altitude_m: 30000.0",
        "altitude_m: 130000.0",
        "130000.0",
        "initial.altitude_m",
        "",
        "must be in [0, 120000] m",
    ),
    bad(
        "altitude_m: 30000.0",
        "altitude_m: NaN",
        "NaN",
        "initial.altitude_m",
        "",
        "must be in [0, 120000] m",
    ),
    bad(
        "velocity_mps: 2400.0",
        "velocity_mps: 0.5",
        "0.5",
        "initial.velocity_mps",
        "",
        "> 1 m/s",
    ),
    bad(
        "beta_deg: 28.65",
        "beta_deg: 90.0",
        "90.0",
        "initial.beta_deg",
        "",
        "inside ±89°",
    ),
    bad(
        "flight_path_deg: -1.0",
        "flight_path_deg: -89.5",
        "-89.5",
        "initial.flight_path_deg",
        "",
        "inside ±89°",
    ),
    bad(
        "alpha_deg: 5.62",
        "alpha_deg: 95.0",
        "95.0",
        "initial.alpha_deg",
        "",
        "inside ±90°",
    ),
    bad(
        "bank_deg: -5.46",
        "bank_deg: inf",
        "inf",
        "initial.bank_deg",
        "",
        "must be finite",
    ),
    bad(
        "rates_degps: (0.0, 0.0, 0.0)",
        "rates_degps: (0.0, NaN, 0.0)",
        "NaN",
        "initial.rates_degps[1]",
        "",
        "must be finite",
    ),
    bad(
        "period_s: 20.0",
        "period_s: 0.0",
        "0.0",
        "commands.Sine.period_s",
        "",
        SECONDS,
    ),
    bad(
        "d_w_amplitude_ftlbf: 1.0e6)",
        "d_w_amplitude_ftlbf: 1.0e6, inertia_scale: (1.0, -1.0, 1.0))",
        "-1.0",
        "disturbances.inertia_scale[1]",
        "",
        POSITIVE,
    ),
    bad(
        "attitude: (alpha: 3.5, k1: 80.0",
        "attitude: (alpha: 3.5, k1: -1.0",
        "-1.0",
        "observer.Ftsmdo.attitude.k1",
        "attitude observer (Eq. (30))",
        POSITIVE,
    ),
    bad(
        "attitude: (alpha: 3.5",
        "attitude: (alpha: -3.5",
        "-3.5",
        "observer.Ftsmdo.attitude.alpha",
        "attitude observer (Eq. (30))",
        "must be finite and ≥ 0",
    ),
    bad(
        "rate: (alpha: 3.5, k1: 80.0, k2: 0.2",
        "rate: (alpha: 3.5, k1: 80.0, k2: 0.0",
        "0.0",
        "observer.Ftsmdo.rate.k2",
        "rate observer (Eq. (31))",
        POSITIVE,
    ),
    bad(
        "p: 3.0, q: 2.0, discretization: Implicit)",
        "p: 1.0, q: 2.0, discretization: Implicit)",
        ")",
        "observer.Ftsmdo.attitude",
        "attitude observer (Eq. (30))",
        "p = 1 is invalid: must be finite and > q",
    ),
    bad(
        "stage1: (kappa: 10.0, sigma: 0.001, mu_s: 0.01)",
        "stage1: (kappa: 10.0, sigma: 0.001, mu_s: -0.01)",
        "-0.01",
        "filter.IntegralSliding.stage1.mu_s",
        "filter stage 1 (Eq. (51))",
        SECONDS,
    ),
    bad(
        "stage2: (kappa: 10.0",
        "stage2: (kappa: 0.0",
        "0.0",
        "filter.IntegralSliding.stage2.kappa",
        "filter stage 2 (Eq. (51))",
        POSITIVE,
    ),
    bad(
        "scheme: Explicit",
        "scheme: Substeps(0)",
        "0",
        "filter.IntegralSliding.scheme.Substeps",
        "",
        "must be a whole number from 1 to 4294967295",
    ),
    bad(
        "lambda1: 3.6, lambda2: 2.0",
        "lambda1: 3.6, lambda2: -2.0",
        "-2.0",
        "controller.SuperTwisting.outer_reaching.lambda2",
        "outer controller loop",
        POSITIVE,
    ),
    bad(
        "inner_surface: (l0: 1.0",
        "inner_surface: (l0: 0.0",
        "0.0",
        "controller.SuperTwisting.inner_surface.l0",
        "inner controller loop",
        POSITIVE,
    ),
    bad(
        "m: 1.5, n: 0.75)",
        "m: 0.5, n: 0.75)",
        ")",
        "controller.SuperTwisting.inner_surface",
        "inner controller loop",
        "m = 0.5 must exceed n = 0.75",
    ),
    bad(
        "b_w: 0.5",
        "b_w: -0.5",
        "-0.5",
        "bounds.b_w",
        "",
        "must be finite and ≥ 0",
    ),
    Bad {
        base: "paper-smc.ron",
        ..bad(
            "inner: (k: 30.0",
            "inner: (k: 0.0",
            "0.0",
            "controller.ConventionalSmc.inner.k",
            "inner controller loop",
            POSITIVE,
        )
    },
    Bad {
        base: "paper-smc.ron",
        ..bad(
            "outer: (k: 2.0, rho: 0.02",
            "outer: (k: 2.0, rho: NaN",
            "NaN",
            "controller.ConventionalSmc.outer.rho",
            "outer controller loop",
            POSITIVE,
        )
    },
    Bad {
        base: "paper-smc.ron",
        ..bad(
            "tau_s: 0.02",
            "tau_s: -1.0",
            "-1.0",
            "filter.FirstOrder.tau_s",
            "",
            SECONDS,
        )
    },
];

#[test]
fn a_bad_value_is_reported_at_its_line_and_column_with_field_loop_and_bound() {
    for case in BAD_VALUES {
        let good = text(case.base);
        assert!(
            good.contains(case.from),
            "{}: `{}` not in the file",
            case.base,
            case.from
        );
        let bad = good.replacen(case.from, case.to, 1);
        let start = bad.find(case.to).unwrap();
        let expected = line_column(&bad, start + case.to.rfind(case.at).unwrap());
        let e = Scenario::from_ron("bad.ron", &bad).unwrap_err();
        let shown = e.to_string();
        let ScenarioError::Parse {
            line,
            column,
            field,
            message,
            ..
        } = e
        else {
            panic!("{}: not a parse error: {shown}", case.to)
        };
        assert_eq!((line, column), expected, "{}: {shown}", case.to);
        assert_eq!(field.as_deref(), Some(case.field), "{}: {shown}", case.to);
        assert!(
            message.contains(case.bound),
            "{}: no `{}` in {shown}",
            case.to,
            case.bound
        );
        assert!(
            message.contains(case.part),
            "{}: no `{}` in {shown}",
            case.to,
            case.part
        );
        let at = format!(
            "bad.ron:{}:{}: field `{}`: ",
            expected.0, expected.1, case.field
        );
        assert!(shown.starts_with(&at), "{shown}");
    }
}

/// The loop a value belongs to is named once, and only for values inside a loop or stage.
#[test]
fn only_values_inside_a_loop_name_one() {
    for case in BAD_VALUES {
        let bad = text(case.base).replacen(case.from, case.to, 1);
        let shown = Scenario::from_ron("bad.ron", &bad).unwrap_err().to_string();
        assert_eq!(
            shown.matches(" in the ").count(),
            usize::from(!case.part.is_empty()),
            "{shown}"
        );
    }
}

#[test]
fn unknown_fields_are_refused_in_structs_and_enum_variants() {
    for (from, to, field) in [
        (
            "duration_s: 40.0,",
            "duration_s: 40.0, colour: 3,",
            "colour",
        ),
        (
            "jacobian_every: 10)",
            "jacobian_every: 10, limit: 3)",
            "actuation.Paper.limit",
        ),
        (
            "scheme: Explicit,",
            "scheme: Explicit, order: 2,",
            "filter.IntegralSliding.order",
        ),
    ] {
        let bad = text("paper.ron").replacen(from, to, 1);
        let e = Scenario::from_ron("bad.ron", &bad).unwrap_err();
        let shown = e.to_string();
        assert!(shown.contains("unknown field `"), "{shown}");
        assert!(
            matches!(&e, ScenarioError::Parse { field: Some(f), .. } if f == field),
            "{field}: {shown}"
        );
    }
}

/// Checks between fields are made when the scenario is built, and name the field and the fix.
#[test]
fn fields_that_do_not_fit_together_name_the_field_and_the_fix() {
    let cases = [
        (
            "sample_time_s: 0.001",
            "sample_time_s: 41.0",
            "sample_time_s",
            "must not exceed duration_s",
        ),
        (
            "duration_s: 40.0",
            "duration_s: 1.0e6",
            "duration_s",
            "shorten the run or lengthen sample_time_s",
        ),
        (
            "sample_time_s: 0.001",
            "sample_time_s: 1e-7",
            "sample_time_s",
            "shorter than the shortest sample time, 1e-6 s; lengthen it",
        ),
        // A mode RK4 cannot integrate at this step.
        (
            "sample_time_s: 0.001",
            "sample_time_s: 0.03",
            "plant_substeps",
            "beyond RK4's stability limit 2.8: raise plant_substeps to at least 2",
        ),
        // Values each in their type's range that overflowed the first command.
        (
            "period_s: 20.0",
            "period_s: 1e-300",
            "commands",
            "period_s = 1e-300 s is shorter than two samples (0.002 s)",
        ),
        (
            "amplitude_deg: (1.0, 1.0, 2.0)",
            "amplitude_deg: (1.0, 1.0, 1e308)",
            "commands",
            "keep it within ±180°",
        ),
        (
            "rates_degps: (0.0, 0.0, 0.0)",
            "rates_degps: (0.0, 1e308, 0.0)",
            "initial.rates_degps",
            "rate q = 1e308 deg/s: give body rates within ±3600 deg/s",
        ),
        // Angles taken modulo 360° that are no angle once wrapped.
        (
            "bank_deg: -5.46",
            "bank_deg: 1e19",
            "initial.bank_deg",
            "1e19° is more than ten turns: give the angle within ±3600°",
        ),
        (
            "heading_deg: 0.0",
            "heading_deg: -3600.5",
            "initial.heading_deg",
            "give the angle within ±3600°",
        ),
        (
            "mean_deg: (5.0, 0.0, -5.0)",
            "mean_deg: (5.0, 0.0, 1e308)",
            "commands.mean_deg[2]",
            "more than ten turns",
        ),
    ];
    for (from, to, expected, fix) in cases {
        let s = Scenario::from_ron("x.ron", &text("paper.ron").replacen(from, to, 1)).unwrap();
        let e = s.build("x.ron", &scenarios()).err().unwrap();
        let shown = e.to_string();
        assert!(
            matches!(&e, ScenarioError::Invalid { field, problem, .. } if *field == expected && problem.contains(fix)),
            "{shown}"
        );
        assert!(
            shown.starts_with(&format!("x.ron: field `{expected}`: ")),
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

/// A built scenario steps one sample at a time on the engine, and stepping gives the same bits
/// as the whole run.
#[test]
fn a_built_scenario_steps_like_it_runs() {
    let path = scenarios().join("paper.ron");
    let mut s = Scenario::load(&path).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(0.2).unwrap();
    let b = s.build("paper.ron", &scenarios()).unwrap();
    let whole = rlv_sim::run_scenario(&s, &b, &mut ());
    assert!(whole.stop.is_none());
    let mut sim = b.simulation().unwrap();
    assert_eq!(sim.run_until(0.1, &mut ()), cascade_sim::Status::Running);
    while sim.step() == cascade_sim::Status::Running {}
    assert_eq!(sim.sample_index(), 200);
    let bits = |x: &rlv_dynamics::State| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(sim.state()), bits(&whole.final_state));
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
