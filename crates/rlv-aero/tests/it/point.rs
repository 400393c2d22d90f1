//! Evaluation at a precomputed point: the same coefficients as a direct evaluation, to the last
//! bit, and effectiveness slopes that agree with finite differences of the moments.

use crate::common::{sources, DEG};

use proptest::prelude::*;
use rlv_aero::allocation::{effectiveness, moments, Effectiveness};
use rlv_aero::{AeroData, Deflections, FlightCondition, Geometry, Want};

fn condition(mach: f64, alpha_deg: f64, beta_deg: f64, p: f64, q: f64, r: f64) -> FlightCondition {
    FlightCondition {
        mach,
        speed: 300.0 * mach,
        alpha: alpha_deg * DEG,
        beta: beta_deg * DEG,
        rates: [p, q, r],
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Everywhere on and off the grid (Mach 2–28 crosses both ends of the tables' Mach axis),
    /// for every selection of coefficients.
    #[test]
    fn evaluate_at_a_point_equals_direct_evaluation_bitwise(
        mach in 2.0..28.0f64, alpha in -4.0..24.0f64, beta in -5.0..5.0f64,
        p in -0.2..0.2f64, q in -0.2..0.2f64, r in -0.2..0.2f64,
        da in -25.0..25.0f64, df in -25.0..25.0f64, dt in -25.0..25.0f64,
    ) {
        let fc = condition(mach, alpha, beta, p, q, r);
        let d = Deflections { aileron: da * DEG, flap: df * DEG, tail: dt * DEG };
        let g = Geometry::WINGED_CONE;
        for (_, aero) in sources() {
            let at = aero.point(&fc).unwrap();
            prop_assert_eq!(at.condition(), &fc);
            for want in [Want::Forces, Want::LiftAndSide, Want::Moments, Want::All] {
                let direct = aero.evaluate(&g, &fc, &d, want).unwrap();
                let shared = aero.evaluate_at(&g, &at, &d, want).unwrap();
                prop_assert_eq!(direct, shared, "{:?}", want);
            }
        }
    }
}

fn bits(c: &rlv_aero::Coefficients) -> ([u64; 6], bool) {
    let v = [c.lift, c.drag, c.side, c.roll, c.pitch, c.yaw];
    (v.map(f64::to_bits), c.out_of_range)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// With every surface at rest (as the model terms of Eqs. (23)–(25) are evaluated) the
    /// zero-deflection slices give the same bits as the increment tables at δ = 0, on and off
    /// the grid and for either sign of zero.
    #[test]
    fn surfaces_at_rest_equal_direct_evaluation_bitwise(
        mach in 2.0..28.0f64, alpha in -6.0..24.0f64, beta in -5.0..5.0f64,
        p in -0.2..0.2f64, q in -0.2..0.2f64, r in -0.2..0.2f64,
        signs in 0u8..8,
    ) {
        let fc = condition(mach, alpha, beta, p, q, r);
        let zero = |k: u8| if signs >> k & 1 == 1 { -0.0 } else { 0.0 };
        let d = Deflections { aileron: zero(0), flap: zero(1), tail: zero(2) };
        let g = Geometry::WINGED_CONE;
        let aero = AeroData::winged_cone().unwrap();
        let at = aero.point(&fc).unwrap();
        for want in [Want::Forces, Want::LiftAndSide, Want::Moments, Want::All] {
            let direct = aero.evaluate(&g, &fc, &d, want).unwrap();
            let shared = aero.evaluate_at(&g, &at, &d, want).unwrap();
            prop_assert_eq!(bits(&direct), bits(&shared), "{:?}", want);
        }
    }
}

/// The WINGED-CONE tables have zero-deflection slices, and a slice interpolates like its table
/// at δ = 0.
#[test]
fn zero_slices_exist_and_interpolate_like_their_tables() {
    let AeroData::Tables(set) = AeroData::winged_cone().unwrap() else {
        panic!("the default data are tables");
    };
    let slices = set.zero_slices().expect("δ = 0 is on the deflection axis");
    for term in rlv_aero::Term::ALL {
        let Some(slice) = slices.table(term) else {
            assert!(!term.has_delta(), "{term:?} has no slice");
            continue;
        };
        let full = set.table(term);
        for (mach, alpha) in [(3.1, -0.05), (7.9, 0.09), (19.4, 0.2)] {
            let a = full.lookup(&[mach, alpha, 0.0]).unwrap();
            let b = slice.lookup(&[mach, alpha]).unwrap();
            assert_eq!(
                a.value.to_bits(),
                b.value.to_bits(),
                "{term:?} at {mach}, {alpha}"
            );
        }
    }
}

/// Central differences of the moment model with a step small enough to stay inside one table
/// cell (deflections chosen off the 1° breakpoints) agree with the analytic slopes.
#[test]
fn table_slopes_match_finite_differences_inside_a_cell() {
    let aero = AeroData::winged_cone().unwrap();
    let g = Geometry::WINGED_CONE;
    let qbar = 53_000.0;
    let h = 1e-4 * DEG;
    for (fc, d) in [
        (
            condition(7.9, 5.3, 0.4, 0.01, -0.02, 0.005),
            Deflections {
                aileron: 2.37 * DEG,
                flap: -4.61 * DEG,
                tail: 1.29 * DEG,
            },
        ),
        (
            condition(12.3, 9.7, -1.1, 0.0, 0.0, 0.0),
            Deflections {
                aileron: -7.43 * DEG,
                flap: 3.27 * DEG,
                tail: -11.52 * DEG,
            },
        ),
    ] {
        let b = effectiveness(&aero, &g, &fc, &d, qbar).unwrap();
        for k in 0..3 {
            let shifted = |s: f64| {
                let mut a = d.to_array();
                a[k] += s;
                moments(&aero, &g, &fc, &Deflections::from_array(a), qbar).unwrap()
            };
            let fd = (shifted(h) - shifted(-h)) / (2.0 * h);
            let err = (fd - b.column(k)).norm();
            assert!(
                err <= 1e-6 * b.column(k).norm(),
                "surface {k}: analytic {} vs finite difference {fd}",
                b.column(k)
            );
        }
    }
}

/// The polynomial form has no cells: its slopes are central differences, which agree with a
/// much finer difference to the truncation error of the 0.05° step.
#[test]
fn polynomial_slopes_are_accurate() {
    let aero = AeroData::Polynomials;
    let g = Geometry::WINGED_CONE;
    let fc = condition(7.9, 5.3, 0.4, 0.01, -0.02, 0.005);
    let d = Deflections {
        aileron: 2.0 * DEG,
        flap: -4.0 * DEG,
        tail: 1.0 * DEG,
    };
    let b = effectiveness(&aero, &g, &fc, &d, 53_000.0).unwrap();
    let h = 1e-5 * DEG;
    for k in 0..3 {
        let shifted = |s: f64| {
            let mut a = d.to_array();
            a[k] += s;
            moments(&aero, &g, &fc, &Deflections::from_array(a), 53_000.0).unwrap()
        };
        let fine = (shifted(h) - shifted(-h)) / (2.0 * h);
        assert!(
            (fine - b.column(k)).norm() <= 1e-5 * b.column(k).norm(),
            "surface {k}"
        );
    }
}

#[test]
fn effectiveness_inverse_is_kept_only_when_well_conditioned() {
    let aero = AeroData::winged_cone().unwrap();
    let fc = condition(7.9, 5.0, 0.5, 0.0, 0.0, 0.0);
    let b = effectiveness(
        &aero,
        &Geometry::WINGED_CONE,
        &fc,
        &Deflections::default(),
        5e4,
    )
    .unwrap();
    let e = Effectiveness::new(b);
    let inv = e.inverse.expect("the reference effectiveness is regular");
    assert!((inv * b - nalgebra::Matrix3::identity()).norm() < 1e-9);
    // Two equal columns: singular, and nearly equal ones: too ill-conditioned to invert.
    let mut singular = b;
    singular.set_column(2, &b.column(0));
    assert_eq!(Effectiveness::new(singular).inverse, None);
    let mut nearly = singular;
    nearly[(0, 2)] *= 1.0 + 1e-12;
    assert_eq!(Effectiveness::new(nearly).inverse, None);
    assert_eq!(Effectiveness::new(nalgebra::Matrix3::zeros()).inverse, None);
}
