//! The sensing stage and the computation delay in the loop on the double integrator: without
//! them the run is the plain one bit for bit; the blocks see the sample at the measured state
//! and the plant the delayed input, exactly; noisy runs repeat bit for bit and differ with the
//! seed.

use cascade_core::Plant;
use cascade_core::{NoObserver, Unshared, Vec3};
use cascade_devices::sensor::{Channel, Sensor};
use cascade_sim::testing::{
    CascadeSensors, CascadeState, CommandFn, DoubleIntegrator, Pd, Trace, ZERO_COMMAND,
};
use cascade_sim::{ClosedLoop, Devices, Simulation, StopReason, Timing, TimingError};

type Records = Vec<cascade_sim::Record<CascadeState, Vec3>>;

type Parts = ClosedLoop<Unshared<DoubleIntegrator>, NoObserver, Pd, CommandFn>;

fn parts(plant: DoubleIntegrator) -> Parts {
    ClosedLoop {
        plant: Unshared(plant),
        observer: NoObserver,
        controller: Pd,
        commands: ZERO_COMMAND,
    }
}

fn timing(duration: f64) -> Timing {
    Timing {
        sample_time: 1e-3,
        substeps: 2,
        duration,
    }
}

fn x0() -> CascadeState {
    CascadeState {
        omega: Vec3::new(0.3, -0.2, 0.1),
        w: Vec3::new(0.0, 0.05, 0.0),
    }
}

fn run(sensors: CascadeSensors, devices: Devices) -> Records {
    run_on(DoubleIntegrator::SMOOTH, sensors, devices, 2.0)
}

/// The loop on `plant` for `duration` s.
fn run_on(
    plant: DoubleIntegrator,
    sensors: CascadeSensors,
    devices: Devices,
    duration: f64,
) -> Records {
    let mut trace = Trace::default();
    let mut sim = Simulation::builder(parts(plant), timing(duration), x0())
        .sensing(sensors)
        .devices(devices)
        .build()
        .expect("starts");
    sim.run_to_end(&mut trace);
    assert!(sim.stop().is_none());
    trace.records
}

/// The same loop through `Simulation::run`, without sensors or delay.
fn plain() -> Records {
    let mut trace = Trace::default();
    Simulation::builder(parts(DoubleIntegrator::SMOOTH), timing(2.0), x0()).run(&mut trace);
    trace.records
}

fn bits(r: &Records) -> Vec<u64> {
    r.iter()
        .flat_map(|r| {
            r.x.omega
                .iter()
                .chain(r.x.w.iter())
                .chain(r.applied.iter())
                .copied()
        })
        .map(f64::to_bits)
        .collect()
}

fn noisy() -> Sensor {
    let c = |n| Channel {
        noise_density: n,
        bias: 0.001,
        quantum: 0.0,
    };
    Sensor::new("attitude", [c(1e-3), c(2e-3), c(5e-4)], 0).expect("valid")
}

#[test]
fn no_devices_is_the_plain_run() {
    let (a, b) = (run(CascadeSensors::default(), Devices::default()), plain());
    assert_eq!(bits(&a), bits(&b));
    for r in &a {
        assert_eq!(r.measured, r.x);
        assert_eq!(r.seen, r.sample);
        assert_eq!(r.applied, r.control.u);
    }
}

/// What the blocks see is the plant's sample at the measured state and nothing of the truth:
/// it equals `sample` evaluated at the recorded measured state, bit for bit, and differs from
/// the true sample.
#[test]
fn the_blocks_see_the_sample_at_the_measured_state() {
    let recs = run(
        CascadeSensors {
            attitude: noisy(),
            rate: noisy(),
            seed: 4,
        },
        Devices::default(),
    );
    let plant = DoubleIntegrator::SMOOTH;
    for r in &recs {
        let at_measured = plant.sample(r.t, &r.measured).expect("finite");
        assert_eq!(r.seen, at_measured, "k = {}", r.k);
        assert_ne!(r.seen.omega, r.sample.omega, "k = {}", r.k);
        assert_eq!(r.sample, plant.sample(r.t, &r.x).expect("finite"));
    }
}

/// The blocks see the measurement: the controller's copy of what it saw equals `measured`,
/// which is the truth of d samples earlier plus the bias.
#[test]
fn the_blocks_see_the_delayed_biased_measurement() {
    let bias = Vec3::new(0.01, -0.02, 0.005);
    let ch = |b| Channel {
        bias: b,
        ..Channel::EXACT
    };
    let d = 3;
    let attitude =
        Sensor::new("attitude", [ch(bias[0]), ch(bias[1]), ch(bias[2])], d).expect("valid");
    let rate = Sensor::new("rate", [Channel::EXACT; 3], 1).expect("valid");
    let quiet = DoubleIntegrator {
        disturbance: |_| (Vec3::zeros(), Vec3::zeros()),
    };
    let sensors = CascadeSensors {
        attitude,
        rate,
        seed: 0,
    };
    let recs = run_on(quiet, sensors, Devices::default(), 12.0);
    for (k, r) in recs.iter().enumerate() {
        let truth = &recs[k.saturating_sub(d as usize)].sample.omega;
        assert_eq!(r.seen.omega, truth + bias, "k = {k}");
        assert_eq!(r.seen.w, recs[k.saturating_sub(1)].sample.w, "k = {k}");
        assert_eq!(r.control.rate_command, r.seen.omega);
        assert_eq!(r.control.rate_reference, r.seen.w);
    }
    // The bias moves the equilibrium: the controller drives the measured Ω to 0, so without
    // disturbances the true Ω settles at −bias (the loop's poles are at −2 s⁻¹).
    let last = recs.last().expect("records").sample.omega;
    assert!((last + bias).norm() < 1e-6, "{last}");
}

/// With a computation delay of d samples, the input applied at sample k is the output
/// computed at k − d (the first output before that).
#[test]
fn the_computation_delay_is_exact() {
    for d in [1u32, 2, 5] {
        let recs = run(
            CascadeSensors::default(),
            Devices {
                computation_delay: d,
            },
        );
        for (k, r) in recs.iter().enumerate() {
            assert_eq!(
                r.applied,
                recs[k.saturating_sub(d as usize)].control.u,
                "d = {d}, k = {k}"
            );
        }
        assert_ne!(bits(&recs), bits(&plain()), "the delay changes the run");
    }
}

#[test]
fn noisy_runs_repeat_and_move_with_the_seed() {
    let sensors = |seed| CascadeSensors {
        attitude: noisy(),
        seed,
        ..CascadeSensors::default()
    };
    let run = |seed| run(sensors(seed), Devices::default());
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    // The noise is on the measurement, not on the truth: the first sample's truth is x0.
    assert_eq!(a[0].sample.omega, Vec3::new(0.3, -0.2, 0.1));
    assert_ne!(a[0].seen.omega, a[0].sample.omega);
}

#[test]
fn a_computation_delay_beyond_the_limit_is_refused() {
    let devices = Devices {
        computation_delay: 10_001,
    };
    let Err(stop) = Simulation::builder(parts(DoubleIntegrator::SMOOTH), timing(1.0), x0())
        .devices(devices)
        .build()
    else {
        panic!("a delay of 10001 samples must be refused");
    };
    assert!(matches!(
        stop.reason,
        StopReason::Timing(TimingError::ComputationDelay(10_001))
    ));
    assert!(stop.to_string().contains("computation delay"), "{stop}");
}
