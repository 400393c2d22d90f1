//! Physical reference problems with known answers.

use crate::common::builder;

use cascade_core::integrate::rk4_step;
use cascade_core::{Plant, Vec3};
use rlv_aero::atmosphere::Atmosphere;
use rlv_dynamics::state::paper_initial_state;
use rlv_dynamics::{idx, RlvInput, RlvPlant, State};

/// The default vehicle in vacuum (ρ = 0): no aerodynamic force, moment or generalized force.
fn vacuum_plant() -> RlvPlant {
    builder()
        .atmosphere(Atmosphere::Exponential {
            rho0: 0.0,
            scale_height: 7000.0,
        })
        .build()
        .unwrap()
}

fn integrate(p: &RlvPlant, x0: State, h: f64, steps: usize) -> State {
    let mut f = |t: f64, x: &State| p.derivative(t, x, &RlvInput::ZERO);
    let mut x = x0;
    for k in 0..steps {
        x = rk4_step(&mut f, k as f64 * h, &x, h).unwrap().0;
    }
    x
}

#[test]
fn torque_free_rates_conserve_energy_and_angular_momentum() {
    let p = vacuum_plant();
    let mut x0 = paper_initial_state();
    x0[idx::BETA] = 0.0;
    x0[idx::P] = 0.05;
    x0[idx::Q] = -0.03;
    x0[idx::R] = 0.02;
    let i = p.vehicle().inertia;
    let w = |x: &State| Vec3::new(x[idx::P], x[idx::Q], x[idx::R]);
    let energy = |x: &State| 0.5 * w(x).dot(&(i * w(x)));
    let momentum = |x: &State| (i * w(x)).norm();
    let x1 = integrate(&p, x0, 1e-3, 10_000);
    // The rates do change (the products of inertia couple them) ...
    assert!((w(&x1) - w(&x0)).norm() > 1e-3, "rates {:?}", w(&x1));
    // ... while the invariants of Euler's equations hold.
    assert!(((energy(&x1) - energy(&x0)) / energy(&x0)).abs() < 1e-9);
    assert!(((momentum(&x1) - momentum(&x0)) / momentum(&x0)).abs() < 1e-9);
}

#[test]
fn ballistic_point_mass_conserves_energy_and_angular_momentum() {
    let p = vacuum_plant();
    let mut x0 = paper_initial_state();
    x0[idx::CHI] = 0.4;
    x0[idx::LAT] = 0.3;
    x0[idx::GAMMA] = 0.05;
    let mu = p.earth().mu;
    let r = |x: &State| p.earth().radius + x[idx::H];
    let energy = |x: &State| 0.5 * x[idx::V].powi(2) - mu / r(x);
    let momentum = |x: &State| r(x) * x[idx::V] * x[idx::GAMMA].cos();
    let x1 = integrate(&p, x0, 5e-3, 10_000);
    assert!((x1[idx::H] - x0[idx::H]).abs() > 1000.0, "the orbit moved");
    assert!(((energy(&x1) - energy(&x0)) / energy(&x0)).abs() < 1e-10);
    assert!(((momentum(&x1) - momentum(&x0)) / momentum(&x0)).abs() < 1e-10);
}

#[test]
fn unforced_elastic_modes_decay_as_damped_oscillators() {
    let p = vacuum_plant();
    let mut x0 = paper_initial_state();
    x0[idx::BETA] = 0.0;
    for k in 0..3 {
        x0[idx::ETA + k] = 0.01;
    }
    let t = 1.5;
    let x1 = integrate(&p, x0, 1e-4, 15_000);
    for k in 0..3 {
        let (w, z) = (p.vehicle().modes[k].frequency, p.vehicle().modes[k].damping);
        let wd = w * (1.0 - z * z).sqrt();
        let exact = 0.01 * (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
        assert!(
            (x1[idx::ETA + k] - exact).abs() < 1e-8,
            "mode {k}: {} vs {exact}",
            x1[idx::ETA + k]
        );
    }
}
