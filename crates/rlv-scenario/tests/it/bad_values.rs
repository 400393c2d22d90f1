//! Every value of a scenario file checked as it is read: a bad one is reported at its own line
//! and column, naming the field, the loop or stage it belongs to and what it must be; unknown
//! fields are refused in structs and enum variants.

use crate::common::*;

use rlv_scenario::{Scenario, ScenarioError};

fn text(name: &str) -> String {
    std::fs::read_to_string(scenarios().join(name)).unwrap()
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
        let ScenarioError::Parse(parse) = e else {
            panic!("{}: not a parse error: {shown}", case.to)
        };
        let message = parse.message();
        assert_eq!(parse.file(), "bad.ron", "{}: {shown}", case.to);
        assert_eq!(
            (parse.line(), parse.column()),
            expected,
            "{}: {shown}",
            case.to
        );
        assert_eq!(parse.field(), Some(case.field), "{}: {shown}", case.to);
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
            matches!(&e, ScenarioError::Parse(p) if p.field() == Some(field)),
            "{field}: {shown}"
        );
    }
}
