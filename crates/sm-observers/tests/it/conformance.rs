//! One conformance suite, run against every observer implementation: zero estimate at start,
//! convergence to the true disturbances of a cascade plant, finite outputs, determinism.

use cascade_core::Observer;
use cascade_sim::testing::conformance;
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop, LinearDob};

/// Each observer, as it is meant to be configured on the engine's double integrator
/// (‖d_Ω‖ ≤ 0.6, ‖d_w‖ ≤ 2.6), with the relative RMS error it must reach after 1 s: the observer
/// conformance suite of `cascade-sim`.
fn check<O: Observer>(name: &str, obs: &O, tolerance: f64) {
    if let Err(v) = conformance::observer(obs, tolerance) {
        panic!("{name}: {v}");
    }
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
    check(
        "implicit FTSMDO, α = 1.2 d̄",
        &ftsmdo([0.72, 3.1], Discretization::Implicit, None),
        0.01,
    );
}

#[test]
fn explicit_ftsmdo_below_the_disturbance_as_published() {
    // The regime of the paper's rate loop: α below ‖d‖, the power term carries the rest.
    check(
        "explicit FTSMDO, α < ‖d‖",
        &ftsmdo([0.05, 0.5], Discretization::Explicit, None),
        0.02,
    );
}

#[test]
fn explicit_ftsmdo_with_smoothing() {
    check(
        "explicit FTSMDO + 20 ms smoothing",
        &ftsmdo([0.72, 3.1], Discretization::Explicit, Some(0.02)),
        0.1,
    );
}

#[test]
fn linear_observer() {
    check(
        "linear DOB, ω₀ = 50 rad/s",
        &LinearDob::new(50.0, 50.0).unwrap(),
        0.05,
    );
}
