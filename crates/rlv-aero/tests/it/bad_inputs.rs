//! Caller-supplied values the crate's public functions refuse with an error that names them:
//! a NaN deflection, an allocator limit that is not an angle, a table too large to index, an
//! infinite query, a hand-built exponential atmosphere with bad parameters. None of them may
//! panic or give `Ok` with a NaN.

use crate::common::{sources, DEG};

use nalgebra::Vector3;
use rlv_aero::allocation::{effectiveness, moments, Allocator};
use rlv_aero::atmosphere::{Atmosphere, AtmosphereError};
use rlv_aero::table::{Axis, OutOfRange, Table, TableError};
use rlv_aero::{AeroData, AeroError, Deflections, FlightCondition, Geometry, Want};

fn condition() -> FlightCondition {
    FlightCondition {
        mach: 7.9,
        speed: 2400.0,
        alpha: 5.0 * DEG,
        beta: 0.5 * DEG,
        rates: [0.0; 3],
    }
}

/// Each surface's deflection set to `v`, the others small and finite.
fn deflections_with(k: usize, v: f64) -> Deflections {
    let mut d = [1.0 * DEG, -2.0 * DEG, 0.5 * DEG];
    d[k] = v;
    Deflections::from_array(d)
}

const SURFACES: [&str; 3] = ["δ_a", "δ_f", "δ_t"];

#[test]
fn a_deflection_that_is_not_finite_is_an_error_naming_it_in_every_evaluation() {
    let g = Geometry::WINGED_CONE;
    let fc = condition();
    for (source, aero) in sources() {
        let at = aero.point(&fc).unwrap();
        for (k, surface) in SURFACES.iter().enumerate() {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let d = deflections_with(k, v);
                let messages = [
                    ("coefficients", aero.coefficients(&g, &fc, &d).map(|_| ())),
                    (
                        "evaluate",
                        aero.evaluate(&g, &fc, &d, Want::Moments).map(|_| ()),
                    ),
                    (
                        "evaluate_at",
                        aero.evaluate_at(&g, &at, &d, Want::All).map(|_| ()),
                    ),
                    ("moment_slopes", aero.moment_slopes(&at, &d).map(|_| ())),
                    ("moments", moments(&aero, &g, &fc, &d, 5e4).map(|_| ())),
                    (
                        "effectiveness",
                        effectiveness(&aero, &g, &fc, &d, 5e4).map(|_| ()),
                    ),
                ];
                for (call, result) in messages {
                    let e = result.expect_err(&format!("{source} {call} {surface} = {v}"));
                    assert!(
                        matches!(e, AeroError::Invalid { quantity, .. } if quantity.ends_with(surface)),
                        "{source} {call} {surface} = {v}: {e:?}"
                    );
                    let text = e.to_string();
                    assert!(
                        text.contains(surface) && text.contains("finite"),
                        "{source} {call} {surface} = {v}: {text}"
                    );
                }
            }
        }
    }
}

#[test]
fn an_allocator_limit_that_is_not_an_angle_in_range_is_an_error_not_a_panic() {
    let g = Geometry::WINGED_CONE;
    let fc = condition();
    let aero = AeroData::winged_cone().unwrap();
    let command = Vector3::new(1e4, -2e4, 5e3);
    let start = Deflections::default();
    for (k, surface) in SURFACES.iter().enumerate() {
        for bad in [f64::NAN, -0.1, 0.0, -0.0, 2.0, f64::INFINITY] {
            let mut a = Allocator::default();
            a.limits[k] = bad;
            for e in [
                a.check().unwrap_err(),
                a.allocate(&aero, &g, &fc, 5e4, &command, &start)
                    .unwrap_err(),
            ] {
                assert!(
                    matches!(e, AeroError::Invalid { quantity, .. } if quantity.starts_with(&format!("allocator limit on {surface} "))),
                    "limit {bad} on {surface}: {e:?}"
                );
                let text = e.to_string();
                assert!(
                    text.contains(&format!("limit on {surface}")) && text.contains("π/2"),
                    "limit {bad} on {surface}: {text}"
                );
            }
        }
    }
    // A start that is not finite is named too.
    let e = Allocator::default()
        .allocate(
            &aero,
            &g,
            &fc,
            5e4,
            &command,
            &deflections_with(1, f64::NAN),
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            AeroError::Invalid {
                quantity: "flap deflection δ_f",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("δ_f"), "{e}");
    // And the limits in range still allocate.
    let a = Allocator {
        limits: [1e-3, core::f64::consts::FRAC_PI_2, 10.0 * DEG],
        ..Allocator::default()
    };
    a.check().unwrap();
    a.allocate(&aero, &g, &fc, 5e4, &command, &start).unwrap();
}

#[test]
fn a_table_with_more_nodes_than_an_index_can_count_is_an_error() {
    // Four axes of 2¹⁶ points: 2⁶⁴ nodes, one more than usize holds on a 64-bit machine (and far
    // more than on a 32-bit one). The product used to wrap to 0 and accept no values.
    let points: Vec<f64> = (0..65_536).map(f64::from).collect();
    let axes: Vec<Axis> = ["a", "b", "c", "d"]
        .iter()
        .map(|n| Axis::new("huge", n, points.clone()).unwrap())
        .collect();
    let e = Table::new("huge", axes, vec![], OutOfRange::Clamp).unwrap_err();
    assert!(
        matches!(&e, TableError::TooLarge { lengths, .. } if lengths == &vec![65_536; 4]),
        "{e:?}"
    );
    assert!(e.to_string().contains("fewer breakpoints"), "{e}");
}

#[test]
fn an_axis_of_small_steps_is_uniform_only_when_its_steps_are_equal() {
    // Spacings 1e-10 and 9e-10: not uniform, whatever the scale of the numbers.
    for scale in [1e-9, 1.0, 1e9] {
        let axis = Axis::new("t", "x", vec![0.0, 1e-10 * scale, 1e-9 * scale]).unwrap();
        let t = Table::new("t", vec![axis], vec![0.0, 1.0, 2.0], OutOfRange::Error).unwrap();
        let at_middle = t.lookup(&[1e-10 * scale]).unwrap().value;
        assert_eq!(at_middle, 1.0, "scale {scale}");
        let halfway = t.lookup(&[5.5e-10 * scale]).unwrap().value;
        assert!((halfway - 1.5).abs() < 1e-12, "scale {scale}: {halfway}");
    }
    // An axis of equal small steps still interpolates linearly.
    let axis = Axis::new("t", "x", vec![0.0, 1e-10, 2e-10, 3e-10]).unwrap();
    let t = Table::new("t", vec![axis], vec![0.0, 1.0, 2.0, 3.0], OutOfRange::Error).unwrap();
    assert!((t.lookup(&[2.5e-10]).unwrap().value - 2.5).abs() < 1e-12);
}

#[test]
fn an_infinite_query_is_an_error_under_every_policy() {
    for policy in [
        OutOfRange::Clamp,
        OutOfRange::Extrapolate,
        OutOfRange::Error,
    ] {
        let axes = vec![
            Axis::new("t", "mach", vec![1.0, 2.0, 4.0]).unwrap(),
            Axis::new("t", "alpha", vec![0.0, 0.1]).unwrap(),
        ];
        let t = Table::new("t", axes, vec![1.0, 1.0, 2.0, 2.0, 3.0, 3.0], policy).unwrap();
        for q in [
            [f64::INFINITY, 0.05],
            [f64::NEG_INFINITY, 0.05],
            [1.5, f64::INFINITY],
            [f64::NAN, 0.05],
        ] {
            let e = t.lookup(&q).unwrap_err();
            assert!(
                matches!(e, TableError::NonFiniteQuery { .. }),
                "{policy:?} {q:?}: {e:?}"
            );
        }
    }
}

#[test]
fn a_hand_built_exponential_atmosphere_with_bad_parameters_is_an_error() {
    let cases = [
        (f64::NAN, 7000.0, "rho0"),
        (-1.0, 7000.0, "rho0"),
        (1.2, 0.0, "scale_height"),
        (1.2, f64::INFINITY, "scale_height"),
    ];
    for (rho0, scale_height, field) in cases {
        let atm = Atmosphere::Exponential { rho0, scale_height };
        let e = atm.air(30_000.0).unwrap_err();
        assert!(
            matches!(e, AtmosphereError::Parameter { name, .. } if name == field),
            "{rho0} {scale_height}: {e:?}"
        );
        assert!(e.to_string().contains(field), "{rho0} {scale_height}: {e}");
    }
    let ok = Atmosphere::Exponential {
        rho0: 1.2,
        scale_height: 7000.0,
    };
    assert!(ok.air(30_000.0).unwrap().density > 0.0);
}
