//! The devices in the loop ([`Devices`]) on the double integrator: without devices the run is
//! the plain one bit for bit; the blocks see the sensors' readings and the plant the delayed
//! input, exactly; noisy runs repeat bit for bit and differ with the seed.

use cascade_core::{NoObserver, Unshared, Vec3};
use cascade_devices::sensor::{Channel, Sensor};
use cascade_sim::testing::{CascadeState, CommandFn, DoubleIntegrator, Pd, Trace, ZERO_COMMAND};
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

fn run(devices: Devices) -> Records {
    run_on(DoubleIntegrator::SMOOTH, devices, 2.0)
}

/// The loop on `plant` for `duration` s.
fn run_on(plant: DoubleIntegrator, devices: Devices, duration: f64) -> Records {
    let mut trace = Trace::default();
    let mut sim = Simulation::builder(parts(plant), timing(duration), x0())
        .devices(devices)
        .build()
        .expect("starts");
    sim.run_to_end(&mut trace);
    assert!(sim.stop().is_none());
    trace.records
}

/// The same loop through `Simulation::run`, which has no devices.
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
    let (a, b) = (run(Devices::default()), plain());
    assert_eq!(bits(&a), bits(&b));
    for r in &a {
        assert_eq!(
            (r.measured.omega, r.measured.w),
            (r.sample.omega, r.sample.w)
        );
        assert_eq!(r.applied, r.control.u);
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
    let recs = run_on(
        quiet,
        Devices {
            attitude,
            rate,
            ..Devices::default()
        },
        12.0,
    );
    for (k, r) in recs.iter().enumerate() {
        let truth = &recs[k.saturating_sub(d as usize)].sample.omega;
        assert_eq!(r.measured.omega, truth + bias, "k = {k}");
        assert_eq!(r.measured.w, recs[k.saturating_sub(1)].sample.w, "k = {k}");
        assert_eq!(r.control.rate_command, r.measured.omega);
        assert_eq!(r.control.rate_reference, r.measured.w);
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
        let recs = run(Devices {
            computation_delay: d,
            ..Devices::default()
        });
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
    let devices = |seed| Devices {
        attitude: noisy(),
        seed,
        ..Devices::default()
    };
    let (a, b, c) = (run(devices(1)), run(devices(1)), run(devices(2)));
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    // The noise is on the measurement, not on the truth: the first sample's truth is x0.
    assert_eq!(a[0].sample.omega, Vec3::new(0.3, -0.2, 0.1));
    assert_ne!(a[0].measured.omega, a[0].sample.omega);
}

#[test]
fn a_computation_delay_beyond_the_limit_is_refused() {
    let devices = Devices {
        computation_delay: 10_001,
        ..Devices::default()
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
