//! What the flight computer knows: with sensors between the vehicle and the blocks, everything
//! the observer, the controller and the allocation use is a function of the measured state,
//! bit for bit, and differs from what the true state would give.

use cascade_core::{Controller, Observer, Plant, Sensing};
use cascade_sim::testing::Trace;
use rlv_dynamics::{idx, ModalKnowledge, RlvActuator, RlvInput, State};
use rlv_scenario::{Built, FieldPath, ModalStatesSpec, Scenario};

use crate::common::scenarios;

type Records = Vec<cascade_sim::Record<State, RlvInput>>;

/// `paper.ron`, 0.3 s long, with the overrides.
fn paper_with(overrides: &[(&str, f64)]) -> Scenario {
    let s = Scenario::load(&scenarios().join("paper.ron")).unwrap();
    let mut o: Vec<(FieldPath, f64)> = vec![("duration_s".parse().unwrap(), 0.3)];
    o.extend(overrides.iter().map(|(p, v)| (p.parse().unwrap(), *v)));
    s.with_overrides(&o).unwrap()
}

fn run(s: &Scenario) -> (Built, Records) {
    let built = s.build("paper.ron", &scenarios()).unwrap();
    let mut trace = Trace::default();
    let mut sim = built.simulation().unwrap();
    sim.run_to_end(&mut trace);
    assert!(sim.stop().is_none());
    (built, trace.records)
}

/// The blocks' sample and the allocation replayed from the recorded measured states alone equal
/// what the run used, bit for bit, and so do the observer's estimates and the controller's
/// outputs replayed from those samples; from the true states the sample and the allocation
/// differ.
fn assert_blocks_see_only(built: &Built, recs: &Records) {
    let plant = &built.plant;
    let (observer, controller, h) = (&built.observer, &built.controller, built.timing.sample_time);
    let first = &recs[0].seen;
    let mut obs = observer.init(first);
    let d0 = observer.correct(&mut obs.clone(), first, h);
    let mut ctl = controller.init(first, &recs[0].reference, &d0).unwrap();
    for r in recs {
        let estimate = observer.correct(&mut obs, &r.seen, h);
        assert_eq!(estimate, r.estimate, "k = {}", r.k);
        let control = controller
            .step(&mut ctl, &r.seen, &r.reference, &estimate, h)
            .unwrap();
        assert_eq!(control, r.control, "k = {}", r.k);
        observer.predict(&mut obs, &r.seen, &r.applied, h);
    }
    let (mut known, mut truth) = (RlvActuator::default(), RlvActuator::default());
    let mut differs = (0, 0);
    for r in recs {
        let seen = plant.sample(r.t, &r.measured).unwrap();
        assert_eq!(r.seen, seen, "k = {}", r.k);
        let true_sample = plant.sample(r.t, &r.x).unwrap();
        assert_eq!(r.sample, true_sample);
        differs.0 += usize::from(r.seen.terms != true_sample.terms);
        let input = plant
            .actuate(r.t, &r.measured, &r.applied, &mut known)
            .unwrap();
        assert_eq!(input.deflections, r.input.deflections, "k = {}", r.k);
        let from_truth = plant.actuate(r.t, &r.x, &r.applied, &mut truth).unwrap();
        differs.1 += usize::from(from_truth.deflections != input.deflections);
    }
    assert!(
        differs.0 > recs.len() / 2,
        "the model terms differ from the truth's: {differs:?}"
    );
    assert!(
        differs.1 > recs.len() / 2,
        "the allocation differs from the truth's: {differs:?}"
    );
}

#[test]
fn a_biased_alpha_reaches_the_blocks_and_the_truth_does_not() {
    let (built, recs) = run(&paper_with(&[("devices.attitude_sensor.bias_deg[0]", 0.5)]));
    assert_blocks_see_only(&built, &recs);
    for r in &recs {
        assert_eq!(
            r.measured[idx::ALPHA],
            r.x[idx::ALPHA] + 0.5f64.to_radians()
        );
        assert_eq!(r.seen.omega[0], r.measured[idx::ALPHA]);
        assert_eq!(r.measured[idx::H], r.x[idx::H]);
    }
}

#[test]
fn the_navigation_readings_reach_the_model_terms() {
    let (built, recs) = run(&paper_with(&[
        ("devices.navigation_sensor.altitude.bias_m", 200.0),
        ("devices.navigation_sensor.speed.bias_mps", -5.0),
        ("devices.navigation_sensor.flight_path.bias_deg", 0.2),
    ]));
    assert_blocks_see_only(&built, &recs);
    for r in &recs {
        assert_eq!(r.measured[idx::H], r.x[idx::H] + 200.0);
        assert_eq!(r.measured[idx::V], r.x[idx::V] - 5.0);
        assert_eq!(
            r.measured[idx::GAMMA],
            r.x[idx::GAMMA] + 0.2f64.to_radians()
        );
        // Ω and w are read exactly.
        assert_eq!(r.seen.omega, r.sample.omega);
        assert_eq!(r.seen.w, r.sample.w);
        // What no sensor reads and no term uses is not carried over from the truth.
        for i in [idx::CHI, idx::LAT, idx::LON] {
            assert_eq!(r.measured[i], 0.0);
        }
    }
    // …and setting those components to the truth changes nothing the blocks see.
    let plant = &built.plant;
    for r in recs.iter().step_by(37) {
        let mut xm = r.measured;
        for i in [idx::CHI, idx::LAT, idx::LON] {
            xm[i] = r.x[i] + 0.3;
        }
        assert_eq!(plant.sample(r.t, &xm).unwrap(), r.seen);
        let a = plant.actuate(r.t, &xm, &r.applied, &mut RlvActuator::default());
        let b = plant.actuate(r.t, &r.measured, &r.applied, &mut RlvActuator::default());
        assert_eq!(a.unwrap().deflections, b.unwrap().deflections);
    }
}

#[test]
fn unknown_modes_are_zero_for_the_blocks() {
    let mut s = paper_with(&[]);
    s.devices.modal_states = ModalStatesSpec::Unknown;
    let (built, recs) = run(&s);
    assert_eq!(built.sensors.modes, ModalKnowledge::Unknown);
    assert!(!Sensing::<rlv_dynamics::RlvPlant>::is_exact(&built.sensors));
    assert_blocks_see_only(&built, &recs);
    assert!(recs.iter().any(|r| r.x[idx::ETA] != 0.0));
    for r in &recs {
        for i in 0..3 {
            assert_eq!(
                (r.measured[idx::ETA + i], r.measured[idx::ETA_DOT + i]),
                (0.0, 0.0)
            );
        }
        assert_eq!(r.seen.omega, r.sample.omega);
    }
}

/// With exact sensors the measured state is the true state: the paper's loop.
#[test]
fn exact_sensors_are_the_truth() {
    let (built, recs) = run(&paper_with(&[]));
    assert!(Sensing::<rlv_dynamics::RlvPlant>::is_exact(&built.sensors));
    for r in &recs {
        assert_eq!(r.measured, r.x);
        assert_eq!(r.seen, r.sample);
    }
}
