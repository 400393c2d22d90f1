//! A controller that commands the surfaces directly (`ControlOutput::direct`): in surface
//! actuation its deflections are held (within the limits, saturated there) in place of the
//! allocation, the applied moment is what they make, the computation delay delays them; in
//! paper actuation the run stops saying why.

use cascade_core::{
    BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Reference, Vec3,
};
use cascade_sim::{Status, StopReason};
use rlv_scenario::Scenario;

use crate::common::scenarios;

/// Commands the deflections `d` (rad) from sample `from` on, zero before.
#[derive(Debug, Clone, Copy)]
struct Surfaces {
    d: [f64; 3],
    from: u64,
}

impl Controller for Surfaces {
    type State = u64;

    fn init(
        &self,
        _y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
    ) -> Result<u64, BlockError> {
        Ok(0)
    }

    fn step(
        &self,
        k: &mut u64,
        _y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
        _dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        let d = if *k >= self.from { self.d } else { [0.0; 3] };
        *k += 1;
        Ok(ControlOutput {
            u: Vec3::zeros(),
            rate_command: Vec3::zeros(),
            rate_reference: Vec3::zeros(),
            rate_reference_dot: Vec3::zeros(),
            direct: Some(Vec3::from(d)),
        })
    }
}

/// `file` of `scenarios/`, 50 ms long, with the numeric `overrides` (field path, value), built.
fn built(file: &str, overrides: &[(&str, f64)]) -> rlv_scenario::Built {
    let path = scenarios().join(file);
    let mut s = Scenario::load(&path).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(0.05).unwrap();
    let o: Vec<_> = overrides
        .iter()
        .map(|(p, v)| (p.parse().unwrap(), *v))
        .collect();
    s.with_overrides(&o)
        .unwrap()
        .build(file, &scenarios())
        .unwrap()
}

#[test]
fn deflections_commanded_directly_are_held_and_make_the_applied_moment() {
    let b = built("paper-surfaces.ron", &[]);
    let limit = b.plant.allocator().limits;
    // The aileron beyond its limit: held there and marked saturated.
    let wanted = [limit[0] + 0.1, -0.02, 0.01];
    let c = Surfaces { d: wanted, from: 0 };
    let mut sim = b.simulation_with(c).unwrap();
    assert_eq!(sim.step(), Status::Running);
    let r = *sim.last().unwrap();
    let held = r.input.deflections.to_array();
    assert_eq!(held, [limit[0], -0.02, 0.01]);
    assert_eq!(r.input.saturated, [true, false, false]);
    // The moment applied (and predicted with by the observer) is the data's at them with the
    // elastic increment: not the zero moment the controller left in u.
    assert_eq!(r.applied, r.input.moment);
    assert!(r.applied.norm() > 1.0e4, "{:?}", r.applied);
    // The record's moment command is what the command amounts to, computed apart.
    assert_eq!(r.control.u, r.applied);
    // Clamped before the moment is taken: commanding the limit itself gives the same moment.
    let at_limit = Surfaces {
        d: [limit[0], -0.02, 0.01],
        from: 0,
    };
    let mut again = b.simulation_with(at_limit).unwrap();
    assert_eq!(again.step(), Status::Running);
    assert_eq!(again.last().unwrap().applied, r.applied);
    // And another deflection, another moment.
    let other = Surfaces {
        d: [limit[0], 0.02, 0.01],
        from: 0,
    };
    let mut other = b.simulation_with(other).unwrap();
    assert_eq!(other.step(), Status::Running);
    assert_ne!(other.last().unwrap().applied[1], r.applied[1]);
    assert_eq!(r.input.allocation_error, Vec3::zeros());
    assert!(sim.state().iter().all(|v| v.is_finite()));
    // The scenario's own controller, allocated, puts the surfaces elsewhere at that sample.
    let mut own = b.simulation().unwrap();
    assert_eq!(own.step(), Status::Running);
    assert_ne!(own.last().unwrap().input.deflections.to_array(), held);
}

#[test]
fn the_computation_delay_delays_a_direct_command() {
    let b = built(
        "paper-surfaces.ron",
        &[("devices.computation_delay_samples", 3.0)],
    );
    let c = Surfaces {
        d: [0.01, 0.02, -0.01],
        from: 2,
    };
    let mut sim = b.simulation_with(c).unwrap();
    let mut held = Vec::new();
    for _ in 0..8 {
        assert_eq!(sim.step(), Status::Running);
        held.push(sim.last().unwrap().input.deflections.to_array());
    }
    // Commanded from sample 2 on, applied 3 samples later (the delay line starts full of the
    // first command: zero deflections).
    let zero = [0.0; 3];
    assert_eq!(held[..5], [zero; 5]);
    assert_eq!(held[5..], [[0.01, 0.02, -0.01]; 3]);
}

#[test]
fn paper_actuation_takes_no_deflections() {
    let b = built("paper.ron", &[]);
    let c = Surfaces {
        d: [0.01, 0.0, 0.0],
        from: 0,
    };
    let mut sim = b.simulation_with(c).unwrap();
    assert_eq!(sim.step(), Status::Stopped);
    let stop = sim.stop().unwrap();
    assert!(matches!(
        stop.reason,
        StopReason::Control(BlockError::DirectInput { .. })
    ));
    let text = stop.to_string();
    assert!(
        text.contains("does not take") && text.contains("surface actuation"),
        "{text}"
    );
}

#[test]
fn a_deflection_that_is_not_a_number_stops_the_run_naming_it() {
    let b = built("paper-surfaces.ron", &[]);
    let c = Surfaces {
        d: [0.01, f64::NAN, 0.0],
        from: 0,
    };
    let mut sim = b.simulation_with(c).unwrap();
    assert_eq!(sim.step(), Status::Stopped);
    let text = sim.stop().unwrap().to_string();
    assert!(
        text.contains("the controller's commanded deflection = NaN"),
        "{text}"
    );
}
