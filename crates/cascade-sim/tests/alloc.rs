//! A step allocates nothing: once a simulation is built, stepping it (with noisy, delayed
//! sensors, a computation delay and sub-stepped RK4), showing every sample to a probe that
//! keeps nothing, and reading its state and last record do not touch the heap (a counting
//! global allocator, in its own test binary so that no other test allocates meanwhile).

use std::alloc::System;

use cascade_core::{NoObserver, Unshared, Vec3};
use cascade_devices::sensor::{Channel, Sensor};
use cascade_sim::testing::{CascadeSensors, CascadeState, DoubleIntegrator, Pd, ZERO_COMMAND};
use cascade_sim::{ClosedLoop, Devices, Flow, Probe, ProbeError, Record, Simulation, Status};
use cascade_sim::{Every, Timing};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

/// The system allocator, counting allocations.
#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// A probe that sums what it sees, so the samples are really observed.
#[derive(Default)]
struct Sum(f64);

impl Probe<CascadeState, Vec3> for Sum {
    fn observe(&mut self, r: &Record<CascadeState, Vec3>) -> Result<Flow, ProbeError> {
        self.0 += r.x.omega.norm() + r.applied.norm();
        Ok(Flow::Continue)
    }
}

#[test]
fn stepping_a_built_simulation_allocates_nothing() {
    const SAMPLES: u64 = 20_000;
    let parts = ClosedLoop {
        plant: Unshared(DoubleIntegrator::SMOOTH),
        observer: NoObserver,
        controller: Pd,
        commands: ZERO_COMMAND,
    };
    let timing = Timing {
        sample_time: 1e-3,
        substeps: 3,
        duration: SAMPLES as f64 * 1e-3,
    };
    let channel = Channel {
        noise_density: 1e-3,
        bias: 1e-4,
        quantum: 1e-6,
    };
    let noisy = Sensor::new("test", [channel; 3], 2).expect("a valid sensor");
    let sensors = CascadeSensors {
        attitude: noisy,
        rate: noisy,
        seed: 7,
    };
    let devices = Devices {
        computation_delay: 3,
    };
    let x0 = CascadeState {
        omega: Vec3::new(0.3, -0.2, 0.1),
        w: Vec3::zeros(),
    };
    let mut sim = Simulation::builder(parts, timing, x0)
        .sensing(sensors)
        .devices(devices)
        .build()
        .expect("starts");
    let (mut sum, mut every) = (Sum::default(), Every::new(10, Sum::default()));
    let region = Region::new(GLOBAL);
    let mut status = Status::Running;
    for k in 0..SAMPLES {
        status = match k % 3 {
            0 => sim.step_observed(&mut sum),
            1 => sim.step_observed(&mut (&mut sum, &mut every)),
            _ => sim.step_with_input(&Vec3::new(0.0, 1e-3, 0.0), &mut sum),
        };
        assert!(sim.last().is_some() && sim.state().omega.norm().is_finite());
    }
    let stats = region.change();
    assert_eq!(status, Status::Finished);
    assert_eq!(sim.sample_index(), SAMPLES);
    assert!(sum.0 > 0.0 && every.into_inner().0 > 0.0);
    assert_eq!(
        (
            stats.allocations,
            stats.reallocations,
            stats.bytes_allocated
        ),
        (0, 0, 0),
        "{stats:?}"
    );
}
