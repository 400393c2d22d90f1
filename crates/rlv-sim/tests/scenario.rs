//! Scenario files are converted to SI and radians once, at load.

use std::path::Path;

use cascade_sim::Commands;
use rlv_dynamics::idx;
use rlv_sim::Scenario;

#[test]
fn paper_scenario_converts_degrees_and_feet_once() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.ron");
    let (_, b) = Scenario::load_and_build(&path).unwrap();
    assert!((b.x0[idx::BETA] - 28.65f64.to_radians()).abs() < 1e-15);
    assert!((b.x0[idx::ALPHA] - 0.098_087).abs() < 1e-6);
    assert_eq!(b.x0[idx::H], 30_000.0);
    // 10⁶ ft·lbf in N·m, and the paper's d_w at t = 0: 10⁶/Ixx (slug·ft²) rad/s².
    assert!((b.plant.perturbations.d_w_amplitude - 1.355_817_9e6).abs() < 1.0);
    assert!((b.plant.paper_d_w(0.0)[0] - 1e6 / 434_270.0).abs() < 1e-4);
    // Commands: α_d = 5° + 1° sin(πt/10) at t = 5 s is 6°; its derivative at 0 is (π/10)·1°/s.
    let r = b.commands.reference(5.0);
    assert!((r.omega_d[0] - 6f64.to_radians()).abs() < 1e-12);
    let r0 = b.commands.reference(0.0);
    assert!((r0.omega_d_dot[0] - (core::f64::consts::PI / 10.0) * 1f64.to_radians()).abs() < 1e-12);
    assert_eq!(b.timing.samples(), 40_000);
}
