//! Overrides by path: a scenario's numbers read and replaced by their path in the schema,
//! through enum variants and `Some`, checked by the field's own type; every refusal names the
//! path and the fix; no path text or value panics.

use crate::common::*;
use std::sync::OnceLock;

use proptest::prelude::*;
use rlv_dynamics::idx;
use rlv_scenario::Scenario;
use rlv_scenario::{FieldPath, OverrideError};

fn load(name: &str) -> Scenario {
    Scenario::load(&scenarios().join(name)).unwrap()
}

fn path(text: &str) -> FieldPath {
    text.parse().unwrap()
}

/// With no override, every shipped scenario comes back equal to itself.
#[test]
fn every_shipped_scenario_round_trips() {
    let files = ron_files(&scenarios());
    assert!(files.len() >= 20, "found only {files:?}");
    for f in files {
        let s = Scenario::load(&f).unwrap();
        let back = s.with_overrides(&[]).unwrap();
        assert_eq!(back, s, "{}", f.display());
    }
}

/// The schema skips three fields when it serializes (`devices` when ideal,
/// `metrics.estimate_from_s` and `metrics.settle_dwell_s` when `None`); the overrides restore
/// exactly those. A new skip must be handled in `overrides/fill.rs` (its `tree`) before this
/// count is raised.
#[test]
fn the_skipped_fields_are_the_ones_restored() {
    let schema = include_str!("../../src/schema.rs");
    assert_eq!(schema.matches("skip_serializing_if").count(), 3);
    // A dwell the scenario gives is overridden by its path; one it does not give is not set.
    let mut paper = load("paper.ron");
    let at = path("metrics.settle_dwell_s");
    assert!(matches!(
        paper.with_overrides(&[(at.clone(), 5.0)]),
        Err(OverrideError::NotSet { .. })
    ));
    paper.metrics.settle_dwell_s = Some(rlv_scenario::NonNegative::new(2.0).unwrap());
    let dwell = paper.with_overrides(&[(at, 5.0)]).unwrap();
    assert_eq!(dwell.metrics.settle_dwell_s.map(|d| d.get()), Some(5.0));
    assert_eq!(paper.with_overrides(&[]).unwrap(), paper);
}

/// A shortened scenario has the samples asked for, at least one and at most the whole run, and
/// differs from the original in its duration only.
#[test]
fn a_shortened_scenario_keeps_everything_but_its_duration() {
    let s = load("paper.ron");
    assert_eq!(s.samples(), 40_000);
    for (asked, got) in [
        (4, 4),
        (0, 1),
        (1, 1),
        (500, 500),
        (40_000, 40_000),
        (10_000_000, 40_000),
    ] {
        let t = s.shortened(asked).unwrap();
        assert_eq!(t.samples(), got, "{asked} samples asked");
        let mut back = t.clone();
        back.duration_s = s.duration_s;
        assert_eq!(back, s);
    }
}

/// Overrides that each type accepts: `get` reads the new value back, only that field changed
/// (setting it back gives the original), and the integer fields read as whole numbers.
#[test]
fn good_overrides_change_only_their_field() {
    let cases: &[(&str, &str, f64)] = &[
        ("paper.ron", "initial.beta_deg", 10.0),
        ("paper.ron", "initial.rates_degps[2]", -1.5),
        ("paper.ron", "initial.eta[0]", 0.25),
        ("paper.ron", "disturbances.d_w_amplitude_ftlbf", 2.0e6),
        ("paper.ron", "disturbances.aero_scale[2]", 1.1),
        ("paper.ron", "disturbances.inertia_scale[0]", 0.9),
        ("paper.ron", "disturbances.d_w_time_shift_s", 250.0),
        ("paper.ron", "devices.seed", 7.0),
        ("paper.ron", "devices.seed", 9_007_199_254_740_992.0),
        (
            "paper.ron",
            "devices.rate_sensor.noise_degps_per_rthz[1]",
            0.01,
        ),
        ("paper.ron", "devices.computation_delay_samples", 3.0),
        ("paper.ron", "plant_substeps", 2.0),
        ("paper.ron", "log_every", 5.0),
        ("paper.ron", "controller.outer_surface.l0", 1.2),
        (
            "paper.ron",
            "controller.SuperTwisting.outer_surface.l0",
            1.3,
        ),
        ("paper.ron", "observer.attitude.alpha", 2.0),
        ("paper.ron", "observer.Ftsmdo.rate.k1", 50.0),
        ("paper.ron", "commands.period_s", 10.0),
        ("paper.ron", "actuation.jacobian_every", 5.0),
        ("paper.ron", "metrics.settle_band_deg", 0.2),
        ("paper.ron", "bounds.d_w_radps2", 8.0),
        ("paper.ron", "filter.stage1.kappa", 12.0),
        ("paper-smc.ron", "controller.outer.k", 2.5),
        (
            "realistic/surfaces.ron",
            "devices.surface_actuators.rate_limit_degps",
            30.0,
        ),
        (
            "realistic/surfaces.ron",
            "devices.surface_actuators.dynamics.natural_radps",
            40.0,
        ),
        (
            "realistic/surfaces.ron",
            "devices.attitude_sensor.delay_samples",
            0.0,
        ),
        ("realistic/proposed.ron", "devices.moment_lag_s", 0.05),
        (
            "gain-study/attitude-smoothed.ron",
            "observer.attitude.smoothing_tau_s",
            0.02,
        ),
    ];
    for &(file, text, value) in cases {
        let s = load(file);
        let p = path(text);
        let before = s.get(&p).unwrap();
        assert_ne!(before, value, "{file} {text}: pick a value that changes it");
        let changed = s.with_overrides(&[(p.clone(), value)]).unwrap();
        assert_eq!(changed.get(&p).unwrap(), value, "{file} {text}");
        assert_ne!(changed, s, "{file} {text}");
        let restored = changed.with_overrides(&[(p.clone(), before)]).unwrap();
        assert_eq!(restored, s, "{file} {text}: setting it back");
    }
}

/// Through the variant and explicitly naming it reach the same field.
#[test]
fn a_variant_may_be_named_or_passed_through() {
    let s = load("paper.ron");
    let implicit = s
        .with_overrides(&[(path("controller.outer_surface.l0"), 1.25)])
        .unwrap();
    let explicit = s
        .with_overrides(&[(path("controller.SuperTwisting.outer_surface.l0"), 1.25)])
        .unwrap();
    assert_eq!(implicit, explicit);
    assert_eq!(
        implicit
            .get(&path("controller.SuperTwisting.outer_surface.l0"))
            .unwrap(),
        1.25
    );
}

/// A float keeps its sign bit (−0 stays −0); a whole-number field takes −0 as 0.
#[test]
fn negative_zero_is_kept_where_it_can_be() {
    let s = load("paper.ron");
    let eta = path("initial.eta[0]");
    let t = s.with_overrides(&[(eta.clone(), -0.0)]).unwrap();
    assert!(t.get(&eta).unwrap().is_sign_negative());
    let seed = path("devices.seed");
    let t = s.with_overrides(&[(seed.clone(), -0.0)]).unwrap();
    assert!(t.get(&seed).unwrap().is_sign_positive());
    assert_eq!(t, s);
}

/// The loop's checks run once on the result: p and q may be raised together past the old p,
/// though q alone there is refused.
#[test]
fn values_that_must_fit_together_are_checked_together() {
    let s = load("paper.ron");
    let both = [
        (path("observer.attitude.q"), 4.0),
        (path("observer.attitude.p"), 5.0),
    ];
    let t = s.with_overrides(&both).unwrap();
    assert_eq!(t.get(&path("observer.attitude.p")).unwrap(), 5.0);
    assert_eq!(t.get(&path("observer.attitude.q")).unwrap(), 4.0);
    let alone = s.with_overrides(&both[..1]).unwrap_err();
    assert!(
        matches!(alone, OverrideError::Refused { ref path, .. } if path == "observer.attitude.q"),
        "{alone}"
    );
    // A path given twice takes the last value.
    let twice = [
        (path("initial.beta_deg"), 1.0),
        (path("initial.beta_deg"), 2.0),
    ];
    assert_eq!(
        s.with_overrides(&twice)
            .unwrap()
            .get(&path("initial.beta_deg"))
            .unwrap(),
        2.0
    );
}

/// An overridden scenario builds, and the build sees the new value (β of x₀, in radians).
#[test]
fn an_overridden_scenario_builds_with_the_new_value() {
    let s = load("paper.ron");
    let t = s
        .with_overrides(&[(path("initial.beta_deg"), 10.0)])
        .unwrap();
    let b = t.build("paper.ron", &scenarios()).unwrap();
    assert!((b.x0[idx::BETA] - 10f64.to_radians()).abs() < 1e-15);
    let b0 = s.build("paper.ron", &scenarios()).unwrap();
    assert!((b0.x0[idx::BETA] - 28.65f64.to_radians()).abs() < 1e-15);
    // A device set in an ideal scenario reaches the built loop: the scenario is no longer
    // ideal, and setting it back makes it ideal again.
    let d = s
        .with_overrides(&[(path("devices.computation_delay_samples"), 2.0)])
        .unwrap();
    assert!(!d.devices.is_ideal());
    assert_eq!(d.devices.computation_delay_samples.get(), 2);
    assert!(d.build("paper.ron", &scenarios()).is_ok());
}

/// Each refusal, with the fragment of its message that names the path and says the fix.
#[test]
fn each_refusal_names_the_path_and_the_fix() {
    let fields_of_initial = "its fields are: alpha_deg, altitude_m, bank_deg, beta_deg, eta, \
                             eta_dot_per_s, flight_path_deg, heading_deg, latitude_deg, \
                             longitude_deg, rates_degps, velocity_mps";
    let st_fields = "(its fields: algebraic_loop, derivative, filter_start, inner_reaching, \
                     inner_surface, outer_reaching, outer_surface)";
    let cases: &[(&str, &str, f64, &str)] = &[
        ("paper.ron", "initial.beta_dgs", 1.0, "`initial.beta_dgs`: `initial` has no field `beta_dgs`"),
        ("paper.ron", "initial.beta_dgs", 1.0, fields_of_initial),
        ("paper.ron", "nitial.beta_deg", 1.0, "the scenario has no field `nitial`; its fields are: actuation, aero, atmosphere, bounds"),
        ("paper.ron", "disturbances.aero_scale[6]", 1.0, "`disturbances.aero_scale[6]`: index 6 is out of range: `disturbances.aero_scale` has 6 values (indices 0 to 5)"),
        ("paper.ron", "disturbances.aero_scale[18446744073709551615]", 1.0, "has 6 values"),
        ("paper.ron", "deviations[99]", 1.0, "index 99 is out of range: `deviations` has"),
        ("paper.ron", "name", 1.0, "`name` is the name or text `paper`, not a number: only numbers can be overridden; change it in the file"),
        ("paper.ron", "deviations[0]", 1.0, "`deviations[0]` is the name or text"),
        ("paper.ron", "speed_of_sound", 1.0, "`speed_of_sound` is the name or text `Local`, not a number"),
        ("paper.ron", "actuation.surface_limit_deg", 1.0, "`actuation.surface_limit_deg` is the name or text `Vehicle`, not a number"),
        ("paper.ron", "observer.attitude.discretization", 1.0, "is the name or text `Implicit`, not a number"),
        ("paper.ron", "initial", 1.0, "`initial` is a group of fields (alpha_deg, altitude_m,"),
        ("paper.ron", "initial.rates_degps", 1.0, "`initial.rates_degps` is a list of 3 values (index it, e.g. `[0]`), not a number"),
        ("paper.ron", "controller", 1.0, "`controller` is a group of fields (algebraic_loop,"),
        ("paper.ron", "initial.beta_deg.x", 1.0, "`initial.beta_deg.x`: `initial.beta_deg` is the number 28.65, which has no field `x`; shorten the path"),
        ("paper.ron", "initial.beta_deg[0]", 1.0, "is the number 28.65, which has no index [0]"),
        ("paper.ron", "initial[0]", 1.0, "`initial` is a group of fields (alpha_deg"),
        ("paper.ron", "initial.rates_degps.p", 1.0, "`initial.rates_degps` is a list of 3 values (index it, e.g. `[0]`), which has no field `p`"),
        ("paper.ron", "speed_of_sound.x", 1.0, "`speed_of_sound` is the name or text `Local`, which has no field `x`"),
        ("paper.ron", "devices.surface_actuators.rate_limit_degps", 30.0, "`devices.surface_actuators.rate_limit_degps`: `devices.surface_actuators` is not set in this scenario: set it in the file first"),
        ("paper.ron", "devices.moment_lag_s", 0.1, "`devices.moment_lag_s` is not set in this scenario: set it in the file first"),
        ("paper.ron", "metrics.estimate_from_s", 2.0, "`metrics.estimate_from_s` is not set in this scenario: set it in the file first"),
        ("paper.ron", "observer.attitude.smoothing_tau_s", 0.1, "`observer.attitude.smoothing_tau_s` is not set in this scenario"),
        ("paper.ron", "controller.outer.k", 1.0, "`controller.outer.k`: `controller` is `SuperTwisting` in this scenario, which has no field `outer`"),
        ("paper.ron", "controller.outer.k", 1.0, st_fields),
        ("paper.ron", "controller.outer.k", 1.0, "choose the variant that has it in the file first"),
        ("paper.ron", "controller.ConventionalSmc.outer.k", 1.0, "`controller` is `SuperTwisting` in this scenario, which has no field `ConventionalSmc`"),
        ("paper.ron", "controller.SuperTwisting.outer", 1.0, "`controller` is `SuperTwisting` in this scenario, which has no field `outer`"),
        ("paper-smc.ron", "controller.outer_surface.l0", 1.0, "`controller` is `ConventionalSmc` in this scenario, which has no field `outer_surface` (its fields: inner, outer)"),
        ("paper.ron", "devices.seed", 1.5, "`devices.seed` is a whole number, and 1.5 is not one: give a whole number from 0 to 18446744073709551615"),
        ("paper.ron", "devices.seed", -1.0, "and -1 is not one"),
        ("paper.ron", "devices.seed", f64::NAN, "and NaN is not one"),
        ("paper.ron", "devices.seed", 1e308, "`devices.seed` is a whole number, and 1e308 is not one"),
        ("paper.ron", "devices.seed", 18_446_744_073_709_551_616.0, "is not one"),
        ("paper.ron", "plant_substeps", f64::INFINITY, "`plant_substeps` is a whole number, and inf is not one"),
        ("paper.ron", "plant_substeps", 0.0, "cannot set `plant_substeps`: field `plant_substeps`: 0 must be a whole number from 1 to 4294967295"),
        ("paper.ron", "log_every", 5e9, "cannot set `log_every`: field `log_every`: 5000000000 must be a whole number from 1 to 4294967295"),
        ("paper.ron", "devices.computation_delay_samples", 20_000.0, "field `devices.computation_delay_samples`: 20000 must be a whole number of samples from 0 to 10000"),
        ("paper.ron", "disturbances.inertia_scale[0]", -1.0, "cannot set `disturbances.inertia_scale[0]`: field `disturbances.inertia_scale[0]`: -1 must be finite and > 0"),
        ("paper.ron", "disturbances.aero_scale[5]", 0.0, "field `disturbances.aero_scale[5]`: 0 must be finite and > 0"),
        ("paper.ron", "disturbances.d_w_time_shift_s", -1.0, "field `disturbances.d_w_time_shift_s`: -1 must be finite and ≥ 0"),
        ("paper.ron", "initial.beta_deg", f64::NAN, "cannot set `initial.beta_deg`: field `initial.beta_deg`: NaN must be finite and strictly inside ±89°"),
        ("paper.ron", "initial.beta_deg", 89.0, "89 must be finite and strictly inside ±89°"),
        ("paper.ron", "initial.heading_deg", f64::NEG_INFINITY, "field `initial.heading_deg`: -inf must be finite"),
        ("paper.ron", "initial.altitude_m", 1e308, "1e308 must be in [0, 120000] m"),
        ("paper.ron", "duration_s", -0.0, "field `duration_s`: -0 must be a finite time > 0 s"),
        ("paper.ron", "controller.outer_surface.l0", 0.0, "cannot set `controller.outer_surface.l0`: field `controller.SuperTwisting.outer_surface.l0`: in the outer controller loop (Eqs. (37)–(39)): 0 must be finite and > 0"),
        ("paper.ron", "controller.outer_surface.n", 2.0, "field `controller.SuperTwisting.outer_surface`: in the outer controller loop (Eqs. (37)–(39)): surface exponent m = 1.5 must exceed n = 2"),
        ("paper.ron", "observer.attitude.q", 4.0, "cannot set `observer.attitude.q`: field `observer.Ftsmdo.attitude`"),
        ("realistic/surfaces.ron", "devices.surface_actuators.rate_limit_degps", -5.0, "field `devices.surface_actuators.rate_limit_degps`: -5 must be finite and > 0"),
    ];
    for &(file, text, value, fragment) in cases {
        let s = load(file);
        let p = path(text);
        let refusal = s.with_overrides(&[(p.clone(), value)]).unwrap_err();
        let e = refusal.to_string();
        assert!(
            e.contains(fragment),
            "{file} {text} = {value}:\n  got  {e}\n  want {fragment}"
        );
        // `get` refuses the same paths, except where only the value is wrong.
        let value_only = matches!(
            refusal,
            OverrideError::Refused { .. } | OverrideError::NotAnInteger { .. }
        );
        assert_eq!(
            s.get(&p).is_ok(),
            value_only,
            "{file} {text}: get gave {:?}",
            s.get(&p)
        );
    }
}

/// Paths that do not parse are refused with the character, whatever the scenario.
#[test]
fn bad_path_texts_are_refused_before_any_scenario() {
    for (text, fragment) in [
        (
            "initial..beta_deg",
            "field path `initial..beta_deg`, character 9: empty field name",
        ),
        ("initial.beta deg", "character 13: ` ` cannot follow a name"),
        (
            "aero_scale[x]",
            "character 12: an index is a whole number ≥ 0 in brackets",
        ),
        ("", "the path is empty"),
    ] {
        let e = text.parse::<FieldPath>().unwrap_err().to_string();
        assert!(e.contains(fragment), "{text:?}: {e}");
    }
}

/// A path reads and writes as its canonical text in serde formats (campaign files).
#[test]
fn a_path_serializes_as_its_text() {
    let p = path("disturbances.aero_scale[02]");
    assert_eq!(
        serde_json::to_string(&p).unwrap(),
        "\"disturbances.aero_scale[2]\""
    );
    let back: FieldPath = serde_json::from_str("\"disturbances.aero_scale[2]\"").unwrap();
    assert_eq!(back, p);
    assert!(serde_json::from_str::<FieldPath>("\"a..b\"").is_err());
}

fn realistic() -> &'static Scenario {
    static S: OnceLock<Scenario> = OnceLock::new();
    S.get_or_init(|| load("realistic/surfaces.ron"))
}

/// Paths near real ones: a known path, perhaps with a segment added.
fn near_paths() -> impl Strategy<Value = String> {
    let known = prop::sample::select(vec![
        "initial.beta_deg",
        "initial.rates_degps",
        "disturbances.aero_scale",
        "devices.seed",
        "devices.surface_actuators",
        "devices.surface_actuators.dynamics",
        "controller",
        "controller.SuperTwisting",
        "observer.attitude",
        "metrics.estimate_from_s",
        "plant_substeps",
        "name",
        "deviations",
        "actuation.surface_limit_deg",
    ]);
    let suffix = prop_oneof![
        Just(String::new()),
        "\\[[0-9]{1,20}\\]",
        "\\.[a-zA-Z_0-9]{0,12}",
        "[\\[\\]._a-z0-9]{0,6}",
    ];
    (known, suffix).prop_map(|(k, s)| format!("{k}{s}"))
}

fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::num::f64::ANY,
        -1e3..1e3f64,
        (0u64..20_000).prop_map(|n| n as f64),
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e308,
            -1e308,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            18_446_744_073_709_551_616.0,
        ]),
    ]
}

proptest! {
    /// Any text and any value give `Ok` or `Err`, never a panic; when an override is
    /// accepted, reading it back gives the value.
    #[test]
    fn no_path_or_value_panics(
        text in prop_oneof!["\\PC{0,24}", "[a-zA-Z0-9_.\\[\\]]{0,40}", near_paths()],
        value in any_value(),
    ) {
        let s = realistic();
        if let Ok(p) = text.parse::<FieldPath>() {
            prop_assert_eq!(p.to_string().parse::<FieldPath>().ok(), Some(p.clone()));
            let _ = s.get(&p);
            if let Ok(t) = s.with_overrides(&[(p.clone(), value)]) {
                prop_assert_eq!(t.get(&p).ok(), Some(value));
            }
        }
    }
}
