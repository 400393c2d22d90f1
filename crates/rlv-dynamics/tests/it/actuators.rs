//! The RLV's actuator dynamics through the plant's `step_input`: none holds the allocation;
//! surface actuators follow it with their rate limit and report it; the moment lag is the
//! first-order response; and the derivative sees the actual deflections.

use cascade_core::{Plant, Vec3};
use cascade_devices::actuator::{Actuator, Dynamics, Limits};
use rlv_aero::{AeroData, Deflections};
use rlv_dynamics::actuators::Actuators;
use rlv_dynamics::state::paper_initial_state;
use rlv_dynamics::{Actuation, RlvActuator, RlvInput, RlvPlant, Vehicle};

const DT: f64 = 1e-3;

fn plant(actuators: Actuators, actuation: Actuation) -> RlvPlant {
    RlvPlant::builder(Vehicle::winged_cone().unwrap(), AeroData::Polynomials)
        .actuation(actuation)
        .actuators(actuators)
        .build()
        .unwrap()
}

fn input(defl: [f64; 3], moment: [f64; 3]) -> RlvInput {
    RlvInput {
        moment: Vec3::from(moment),
        deflections: Deflections::from_array(defl),
        ..RlvInput::ZERO
    }
}

#[test]
fn without_actuators_every_step_holds_the_allocation() {
    let p = plant(Actuators::NONE, Actuation::Surfaces);
    let held = input([0.1, -0.05, 0.02], [1e5, -2e5, 3e4]);
    let mut act = RlvActuator::default();
    for _ in 0..10 {
        assert_eq!(p.step_input(&held, &mut act, DT), held);
    }
}

/// A rate-limited first-order surface: from rest at 0, a step of the command to 0.2 rad ramps
/// at the rate limit R (held value the mean over each step) and is flagged; once |c − x| ≤ R/ω
/// it decays exponentially and is not.
#[test]
fn surfaces_follow_their_command_at_the_rate_limit() {
    let (omega, rate) = (50.0, 1.0);
    let lim = Limits {
        position: 0.35,
        rate,
    };
    let a = Actuator::new(
        Dynamics::FirstOrder {
            bandwidth_radps: omega,
        },
        lim,
    )
    .unwrap();
    let p = plant(
        Actuators::new(Some([a; 3]), None, DT).unwrap(),
        Actuation::Surfaces,
    );
    let mut act = RlvActuator::default();
    let rest = input([0.0; 3], [0.0; 3]);
    assert_eq!(
        p.step_input(&rest, &mut act, DT).deflections,
        Deflections::default()
    );
    let step = input([0.2, 0.0, -0.2], [0.0; 3]);
    let mut x_prev = 0.0;
    for k in 1..=100 {
        let out = p.step_input(&step, &mut act, DT);
        let x = out.deflections.aileron;
        assert_eq!(out.deflections.flap, 0.0);
        assert!(
            (out.deflections.tail + x).abs() < 1e-15,
            "the tail mirrors the aileron"
        );
        // The ramp lasts until 0.2 − x = R/ω = 0.02, i.e. t = 0.18 s.
        if k <= 150 {
            assert!(out.rate_limited[0] && out.rate_limited[2], "k = {k}");
            assert!(!out.rate_limited[1]);
            // Held: the mean over the step of R t, i.e. R (k − ½) dt.
            assert!(
                (x - rate * (k as f64 - 0.5) * DT).abs() < 1e-12,
                "k = {k}: {x}"
            );
        }
        assert!(x > x_prev);
        x_prev = x;
    }
    for _ in 100..400 {
        p.step_input(&step, &mut act, DT);
    }
    let out = p.step_input(&step, &mut act, DT);
    assert!(!out.rate_limited[0]);
    assert!((out.deflections.aileron - 0.2).abs() < 1e-6);
}

/// Paper actuation with a moment lag τ: after the first command (the rest point), a new command
/// u₁ is approached as u₁ + (u₀ − u₁) e^{−t/τ}; the held value is the mean over each step.
#[test]
fn the_moment_lag_is_first_order() {
    let tau = 0.02;
    let lag = Actuator::new(
        Dynamics::FirstOrder {
            bandwidth_radps: 1.0 / tau,
        },
        Limits::NONE,
    )
    .unwrap();
    let p = plant(
        Actuators::new(None, Some(lag), DT).unwrap(),
        Actuation::Paper,
    );
    let mut act = RlvActuator::default();
    let (u0, u1) = ([1e5, 0.0, -1e5], [3e5, 2e5, 0.0]);
    assert_eq!(
        p.step_input(&input([0.0; 3], u0), &mut act, DT).moment,
        Vec3::from(u0)
    );
    for k in 1..=50 {
        let m = p.step_input(&input([0.0; 3], u1), &mut act, DT).moment;
        let (t0, t1) = ((k - 1) as f64 * DT, k as f64 * DT);
        for i in 0..3 {
            // Mean of u₁ + (u₀ − u₁) e^{−t/τ} over [t0, t1].
            let mean = u1[i] + (u0[i] - u1[i]) * tau * ((-t0 / tau).exp() - (-t1 / tau).exp()) / DT;
            assert!(
                (m[i] - mean).abs() < 1e-9 * 3e5,
                "k = {k}, axis {i}: {} vs {mean}",
                m[i]
            );
        }
    }
}

/// The derivative sees what `step_input` returns: a lagging surface gives the derivative of
/// its actual position, not of its command.
#[test]
fn the_derivative_uses_the_actual_deflections() {
    let a = Actuator::new(
        Dynamics::FirstOrder {
            bandwidth_radps: 20.0,
        },
        Limits {
            position: 0.35,
            rate: 10.0,
        },
    )
    .unwrap();
    let with = plant(
        Actuators::new(Some([a; 3]), None, DT).unwrap(),
        Actuation::Surfaces,
    );
    let ideal = plant(Actuators::NONE, Actuation::Surfaces);
    let x = paper_initial_state();
    let mut act = RlvActuator::default();
    with.step_input(&input([0.0; 3], [0.0; 3]), &mut act, DT);
    let commanded = input([0.1, 0.05, 0.0], [0.0; 3]);
    let actual = with.step_input(&commanded, &mut act, DT);
    assert!(
        actual.deflections.aileron < 0.01,
        "the surface has barely moved"
    );
    let d_actual = with.derivative(0.0, &x, &actual).unwrap();
    assert_eq!(d_actual, ideal.derivative(0.0, &x, &actual).unwrap());
    assert_ne!(d_actual, ideal.derivative(0.0, &x, &commanded).unwrap());
}
