//! The linearization of the paper's plant: the elastic block of the Jacobian has the vehicle's
//! damped oscillators, and they appear unchanged among the whole plant's modes.

use rlv_aero::AeroData;
use rlv_dynamics::state::paper_initial_state;
use rlv_dynamics::{idx, RlvInput, RlvPlant, Vehicle};
use rlv_linearize::{block, jacobian, modes};

fn plant() -> RlvPlant {
    RlvPlant::builder(
        Vehicle::winged_cone().unwrap(),
        AeroData::winged_cone().unwrap(),
    )
    .build()
    .unwrap()
}

#[test]
fn elastic_block_eigenvalues_are_those_of_the_damped_oscillators() {
    let p = plant();
    let x = paper_initial_state();
    let a = jacobian(&p, 0.0, &x, &RlvInput::ZERO).unwrap();
    let ix: Vec<usize> = (idx::ETA..idx::ETA + 6).collect();
    let found = modes(&block(&a, &ix)).unwrap();
    for (k, m) in p.vehicle().modes.iter().enumerate() {
        let (re, im) = (
            -m.damping * m.frequency,
            m.frequency * (1.0 - m.damping.powi(2)).sqrt(),
        );
        for sign in [-1.0, 1.0] {
            let hit = found.iter().any(|e| {
                (e.re - re).abs() < 1e-5 * m.frequency
                    && (e.im - sign * im).abs() < 1e-5 * m.frequency
            });
            assert!(hit, "mode {k}: λ = {re} {sign}·{im}i not in {found:?}");
        }
        assert!(found
            .iter()
            .any(|e| (e.damping - m.damping).abs() < 1e-6
                && (e.frequency - m.frequency).abs() < 1e-4));
    }
    // The whole plant has 18 modes; the elastic ones appear among them unchanged (no η coupling).
    let all = modes(&a).unwrap();
    assert_eq!(all.len(), 18);
    assert!(all
        .iter()
        .any(|e| (e.frequency - 109.1).abs() < 1e-3 && (e.damping - 0.02).abs() < 1e-4));
}
