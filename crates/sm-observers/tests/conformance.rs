//! One conformance suite, run against every observer implementation: zero estimate at start,
//! convergence to the true disturbances of a cascade plant, finite outputs, determinism.

mod common;

use cascade_core::Observer;
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop, LinearDob};

const H: f64 = 1e-3;

/// Each observer, as it is meant to be configured on this plant (‖d_Ω‖ ≤ 0.6, ‖d_w‖ ≤ 2.6),
/// with the relative RMS error it must reach after 1 s.
fn conformance<O: Observer>(name: &str, obs: &O, tolerance: f64) {
    let trace = common::run(obs, 6.0, H);
    let (_, _, d0_om, _, d0_w) = trace[0];
    assert_eq!(
        d0_om.norm() + d0_w.norm(),
        0.0,
        "{name}: the first estimate is zero (A(0) = 0)"
    );
    assert!(
        trace
            .iter()
            .all(|r| cascade_core::all_finite(&r.2) && cascade_core::all_finite(&r.4)),
        "{name}: estimates stay finite"
    );
    for (rate, label) in [(false, "d_Ω"), (true, "d_w")] {
        let e = common::relative_rms(&trace, 1.0, rate);
        assert!(
            e < tolerance,
            "{name}: relative RMS error of {label} = {e:.4} ≥ {tolerance}"
        );
    }
    let again = common::run(obs, 6.0, H);
    assert!(trace == again, "{name}: two runs give the same bits");
}

fn ftsmdo(alpha: [f64; 2], discretization: Discretization, smoothing: Option<f64>) -> Ftsmdo {
    let l = |a: f64| {
        FtsmdoLoop::new(
            FtsmdoGains {
                alpha: a,
                ..FtsmdoGains::PAPER
            },
            discretization,
            smoothing,
        )
        .unwrap()
    };
    Ftsmdo {
        attitude: l(alpha[0]),
        rate: l(alpha[1]),
    }
}

#[test]
fn implicit_ftsmdo_with_gains_meeting_condition_29() {
    conformance(
        "implicit FTSMDO, α = 1.2 d̄",
        &ftsmdo([0.72, 3.1], Discretization::Implicit, None),
        0.01,
    );
}

#[test]
fn explicit_ftsmdo_below_the_disturbance_as_published() {
    // The regime of the paper's rate loop: α below ‖d‖, the power term carries the rest.
    conformance(
        "explicit FTSMDO, α < ‖d‖",
        &ftsmdo([0.05, 0.5], Discretization::Explicit, None),
        0.02,
    );
}

#[test]
fn explicit_ftsmdo_with_smoothing() {
    conformance(
        "explicit FTSMDO + 20 ms smoothing",
        &ftsmdo([0.72, 3.1], Discretization::Explicit, Some(0.02)),
        0.1,
    );
}

#[test]
fn linear_observer() {
    conformance(
        "linear DOB, ω₀ = 50 rad/s",
        &LinearDob::new(50.0, 50.0).unwrap(),
        0.05,
    );
}
