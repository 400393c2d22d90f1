//! Control effectiveness and allocation at the reference flight condition.

use crate::common::DEG;

use nalgebra::Vector3;
use rlv_aero::allocation::{effectiveness, moments, Allocator};
use rlv_aero::{AeroData, Deflections, FlightCondition, Geometry};

fn reference() -> (AeroData, Geometry, FlightCondition, f64) {
    let fc = FlightCondition {
        mach: 7.9,
        speed: 2400.0,
        alpha: 5.0 * DEG,
        beta: 0.5 * DEG,
        rates: [0.0; 3],
    };
    (
        AeroData::winged_cone().unwrap(),
        Geometry::WINGED_CONE,
        fc,
        53_000.0,
    )
}

#[test]
fn effectiveness_has_the_expected_signs_and_is_invertible() {
    let (aero, g, fc, qbar) = reference();
    let b = effectiveness(&aero, &g, &fc, &Deflections::default(), qbar).unwrap();
    // Aileron rolls, flap pitches, rudder yaws: the diagonal dominates its column.
    for k in 0..3 {
        let col = b.column(k);
        assert!(col[k].abs() > 0.5 * col.amax(), "column {k}: {col}");
    }
    assert!(b.determinant().abs() > 0.0);
}

#[test]
fn feasible_commands_are_met() {
    let (aero, g, fc, qbar) = reference();
    let target = Deflections {
        aileron: 4.0 * DEG,
        flap: -6.0 * DEG,
        tail: 3.0 * DEG,
    };
    let command = moments(&aero, &g, &fc, &target, qbar).unwrap();
    let alloc = Allocator {
        iterations: 4,
        ..Allocator::default()
    };
    let a = alloc
        .allocate(&aero, &g, &fc, qbar, &command, &Deflections::default())
        .unwrap();
    assert_eq!(a.saturated, [false; 3]);
    assert!(a.error.norm() < 1e-6 * command.norm(), "error {}", a.error);
    assert!((a.deflections.flap - target.flap).abs() < 1e-6);
}

#[test]
fn infeasible_commands_saturate_and_report_the_moment_error() {
    let (aero, g, fc, qbar) = reference();
    let command = Vector3::new(5.0e8, 0.0, 0.0);
    let a = Allocator::default()
        .allocate(&aero, &g, &fc, qbar, &command, &Deflections::default())
        .unwrap();
    assert!(a.saturated[0], "the aileron saturates");
    assert!((a.deflections.aileron.abs() - 20.0 * DEG).abs() < 1e-12);
    assert!(a.error.norm() > 1e7);
    assert!((a.error - (command - a.achieved)).norm() < 1e-6);
    for d in a.deflections.to_array() {
        assert!(d.abs() <= 20.0 * DEG + 1e-12);
    }
}

#[test]
fn predicted_achieved_moment_is_close_to_the_evaluated_one() {
    // As in a sampled loop: warm-started from the previous sample's deflections, with a small
    // change of command, one Newton step with the linear prediction of the achieved moment.
    let (aero, g, fc, qbar) = reference();
    let c1 = Vector3::new(8e5, -1.5e6, 4e5);
    let settle = Allocator {
        iterations: 4,
        ..Allocator::default()
    };
    let previous = settle
        .allocate(&aero, &g, &fc, qbar, &c1, &Deflections::default())
        .unwrap();
    let c2 = c1 + Vector3::new(2e4, -3e4, 1e4);
    let exact = Allocator {
        iterations: 1,
        ..Allocator::default()
    };
    let predicted = Allocator {
        exact_achieved: false,
        ..exact
    };
    let a = exact
        .allocate(&aero, &g, &fc, qbar, &c2, &previous.deflections)
        .unwrap();
    let b = predicted
        .allocate(&aero, &g, &fc, qbar, &c2, &previous.deflections)
        .unwrap();
    assert_eq!(
        a.deflections, b.deflections,
        "the same deflections either way"
    );
    let gap = (a.achieved - b.achieved).norm();
    assert!(
        gap < 1e-3 * c2.norm(),
        "{} vs {} (gap {gap:e})",
        a.achieved,
        b.achieved
    );
}
