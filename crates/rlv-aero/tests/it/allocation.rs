//! Control effectiveness and allocation at the reference flight condition.

use crate::common::DEG;

use nalgebra::Vector3;
use rlv_aero::allocation::{effectiveness, moments, AllocationModel, Allocator};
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

/// The odd roll/yaw model of the allocator: on the published polynomials (whose elevon terms
/// are E = c₀ + … + c₅δ + c₆αMaδ + c₇δ² + c₈(αMaδ)²) the roll and yaw moments no longer depend on
/// the flap, which they do through c₇ and c₈ in the data whenever the aileron deflects; the
/// pitch moment is the data's.
#[test]
fn the_odd_model_takes_the_flap_out_of_roll_and_yaw() {
    let (_, g, fc, qbar) = reference();
    let aero = AeroData::Polynomials;
    let at = aero.point(&fc).unwrap();
    let with_flap = |model: AllocationModel, flap: f64| {
        let d = Deflections {
            aileron: 8.0 * DEG,
            flap,
            tail: 3.0 * DEG,
        };
        model.moments_at(&aero, &g, &at, &d, qbar).unwrap()
    };
    let (full, odd) = (AllocationModel::Full, AllocationModel::OddRollYaw);
    let flaps = [-10.0 * DEG, 0.0, 7.0 * DEG];
    for i in [0, 2] {
        let odd_values: Vec<f64> = flaps.iter().map(|f| with_flap(odd, *f)[i]).collect();
        let full_values: Vec<f64> = flaps.iter().map(|f| with_flap(full, *f)[i]).collect();
        let spread = |v: &[f64]| {
            v.iter().fold(f64::MIN, |a, b| a.max(*b)) - v.iter().fold(f64::MAX, |a, b| a.min(*b))
        };
        let size = full_values[1].abs();
        assert!(spread(&odd_values) < 1e-9 * size, "row {i}: {odd_values:?}");
        assert!(
            spread(&full_values) > 1e-3 * size,
            "row {i}: {full_values:?}"
        );
    }
    for f in flaps {
        assert_eq!(
            with_flap(odd, f)[1],
            with_flap(full, f)[1],
            "the pitch moment is the data's"
        );
    }
    // At no aileron the elevons' δ² terms cancel in roll and yaw: both models agree there.
    let d = Deflections {
        aileron: 0.0,
        flap: -6.0 * DEG,
        tail: 2.0 * DEG,
    };
    let (a, b) = (
        full.moments_at(&aero, &g, &at, &d, qbar).unwrap(),
        odd.moments_at(&aero, &g, &at, &d, qbar).unwrap(),
    );
    for i in [0, 2] {
        assert!(
            (a[i] - b[i]).abs() < 1e-9 * a[i].abs(),
            "row {i}: {a} vs {b}"
        );
    }
    // The slopes: no flap column in roll and yaw.
    let d = Deflections {
        flap: 5.0 * DEG,
        ..Deflections {
            aileron: 8.0 * DEG,
            flap: 0.0,
            tail: 0.0,
        }
    };
    let bf = full.effectiveness_at(&aero, &g, &at, &d, qbar).unwrap();
    let bo = odd.effectiveness_at(&aero, &g, &at, &d, qbar).unwrap();
    for i in [0, 2] {
        assert!(bo[(i, 1)].abs() < 1e-6 * bo.row(i).amax(), "{bo}");
        assert!(bf[(i, 1)].abs() > 1e-3 * bf.row(i).amax(), "{bf}");
    }
    assert_eq!(bo.row(1), bf.row(1));
}

/// With the aileron and the rudder at their limits, the full model spends the flap on roll and
/// yaw (here up to its own limit) and misses the pitch command; the odd model leaves the flap to
/// pitch alone and meets it.
#[test]
fn with_roll_and_yaw_saturated_the_odd_model_meets_the_pitch_command() {
    let (_, g, fc, qbar) = reference();
    let aero = AeroData::Polynomials;
    let command = Vector3::new(5.0e8, -1.5e6, -4.0e8);
    let allocate = |model| {
        Allocator {
            iterations: 6,
            model,
            ..Allocator::default()
        }
        .allocate(&aero, &g, &fc, qbar, &command, &Deflections::default())
        .unwrap()
    };
    let (full, odd) = (
        allocate(AllocationModel::Full),
        allocate(AllocationModel::OddRollYaw),
    );
    for a in [&full, &odd] {
        assert!(a.saturated[0] && a.saturated[2], "{:?}", a.deflections);
    }
    assert!(full.saturated[1], "full model: {:?}", full.deflections);
    assert!(!odd.saturated[1], "odd model: {:?}", odd.deflections);
    let scale = command[1].abs();
    assert!(
        odd.error[1].abs() < 1e-6 * scale,
        "odd model: {}",
        odd.error
    );
    assert!(
        full.error[1].abs() > 1e-3 * scale,
        "full model: {}",
        full.error
    );
}

/// On the tables (the polynomials interpolated on a grid) the odd model removes the even part
/// of the interpolant: the flap's reach into roll and yaw, large in the data, nearly vanishes.
#[test]
fn on_the_tables_the_odd_model_nearly_takes_the_flap_out_of_roll_and_yaw() {
    let (aero, g, fc, qbar) = reference();
    let at = aero.point(&fc).unwrap();
    let reach = |model: AllocationModel, i: usize| {
        let at_flap = |flap: f64| {
            let d = Deflections {
                aileron: 8.0 * DEG,
                flap,
                tail: 3.0 * DEG,
            };
            model.moments_at(&aero, &g, &at, &d, qbar).unwrap()[i]
        };
        (at_flap(7.0 * DEG) - at_flap(-10.0 * DEG)).abs()
    };
    for i in [0, 2] {
        let (full, odd) = (
            reach(AllocationModel::Full, i),
            reach(AllocationModel::OddRollYaw, i),
        );
        assert!(
            full > 0.0 && odd < 0.05 * full,
            "row {i}: full {full:e}, odd {odd:e}"
        );
    }
}
