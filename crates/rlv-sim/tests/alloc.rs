//! Memory independent of the run's length: building a monitor for 10⁸ planned samples
//! allocates nothing, observing 10⁵ samples allocates nothing either, and a step of the
//! realistic loop (the RLV plant with its allocation, sensors, actuators and delays, the
//! observer, the filter, the controller, measured by the metrics) allocates nothing. A counting
//! global allocator counts every thread's allocations, so this binary has no test harness (its
//! threads allocate while a test runs, now and then): `main` runs the checks on the one thread
//! there is, and a failed check panics, which fails `cargo test`.

use std::alloc::System;

use cascade_sim::{Flow, Probe, Status};
use rlv_sim::metrics::RlvMetrics;
use rlv_sim::{metrics_for, Scenario};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[path = "it/common.rs"]
mod common;

/// The system allocator, counting allocations.
#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    observing_samples_allocates_nothing();
    a_step_of_the_realistic_loop_allocates_nothing();
    println!("metrics_and_steps_allocate_nothing: ok");
}

fn observing_samples_allocates_nothing() {
    const SAMPLES: u64 = 100_000;
    let (r0, h) = (common::first_record().0, 1e-3);
    let mut records = [r0; 64];
    for (i, r) in records.iter_mut().enumerate() {
        let e = 1e-3 * (i as f64 * 0.7).sin();
        r.reference.omega_d = r.sample.omega.map(|w| w - e);
        r.control.u[0] += i as f64;
    }
    let region = Region::new(GLOBAL);
    let largest = RlvMetrics::new(100_000_000, h, 0.1f64.to_radians(), 1.0);
    let built = region.change();
    assert_eq!(
        (built.allocations, built.bytes_allocated),
        (0, 0),
        "a monitor for 10⁸ samples allocated: {built:?}"
    );
    std::hint::black_box(&largest);
    let mut metrics = RlvMetrics::new(SAMPLES, h, 0.1f64.to_radians(), 1.0);
    let region = Region::new(GLOBAL);
    for k in 0..SAMPLES {
        let mut r = records[(k % 64) as usize];
        r.k = k;
        r.t = k as f64 * h;
        assert!(matches!(metrics.observe(&r), Ok(Flow::Continue)));
    }
    let during = region.change();
    assert_eq!(
        (during.allocations, during.reallocations),
        (0, 0),
        "allocations while observing {SAMPLES} samples: {during:?}"
    );
    metrics.finish::<std::io::Error>(SAMPLES, None);
    let summary = metrics.summary("allocations");
    assert_eq!(summary.samples, SAMPLES);
    assert!(summary
        .channels
        .iter()
        .all(|c| c.rms_error_deg.value().is_some()));
}

fn a_step_of_the_realistic_loop_allocates_nothing() {
    const SAMPLES: u64 = 3_000;
    let file = common::scenarios().join("realistic/proposed.ron");
    let built = Scenario::load_and_build(&file).unwrap();
    let scenario = built.scenario().clone();
    assert!(!scenario.devices.is_ideal());
    let mut metrics = metrics_for(&built);
    let mut sim = built.simulation().expect("starts");
    let region = Region::new(GLOBAL);
    for _ in 0..SAMPLES {
        assert_eq!(sim.step_observed(&mut metrics), Status::Running);
    }
    let during = region.change();
    assert_eq!(
        (
            during.allocations,
            during.reallocations,
            during.bytes_allocated
        ),
        (0, 0, 0),
        "allocations in {SAMPLES} samples: {during:?}"
    );
    assert_eq!(sim.sample_index(), SAMPLES);
    let summary = metrics.summary(&scenario.name);
    assert_eq!(summary.samples, SAMPLES);
}
