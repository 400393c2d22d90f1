//! Benchmarks: the plant right-hand side, one closed-loop sample, and the whole 40 s paper
//! scenario. Run with `cargo bench -p rlv-sim`; results are summarized in docs/performance.md.

use std::hint::black_box;
use std::path::Path;

use cascade_core::{Plant, SharedPoint};
use criterion::{criterion_group, criterion_main, Criterion};
use rlv_sim::{run_scenario, Scenario};

fn paper() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.ron");
    Scenario::load(&root).expect("scenarios/paper.ron loads")
}

fn benches(c: &mut Criterion) {
    let s = paper();
    let b = s.build("paper.ron", Path::new(".")).expect("builds");
    let x = b.x0;
    let mut actuator = rlv_dynamics::RlvActuator::default();
    let input = b
        .plant
        .actuate(
            0.0,
            &x,
            &cascade_core::Vec3::new(1e5, -2e5, 3e5),
            &mut actuator,
        )
        .expect("allocates");
    c.bench_function("plant right-hand side", |bench| {
        bench.iter(|| {
            black_box(
                b.plant
                    .derivative(black_box(0.1), black_box(&x), black_box(&input))
                    .unwrap(),
            )
        })
    });
    {
        let fc = rlv_aero::FlightCondition {
            mach: 7.9,
            speed: 2400.0,
            alpha: 0.09,
            beta: 0.1,
            rates: [0.01, 0.02, 0.0],
        };
        let d = input.deflections;
        c.bench_function("aero forces", |bench| {
            bench.iter(|| {
                black_box(
                    b.plant
                        .aero()
                        .evaluate(
                            &b.plant.vehicle().geometry,
                            black_box(&fc),
                            black_box(&d),
                            rlv_aero::Want::Forces,
                        )
                        .unwrap(),
                )
            })
        });
        c.bench_function("atmosphere", |bench| {
            bench.iter(|| {
                black_box(
                    rlv_aero::atmosphere::Atmosphere::Us1976
                        .air(black_box(30000.0))
                        .unwrap(),
                )
            })
        });
    }
    let at = b.plant.point(0.1, &x).expect("point");
    c.bench_function(
        "plant point (shared by sample, allocation, first stage)",
        |bench| bench.iter(|| black_box(b.plant.point(black_box(0.1), black_box(&x)).unwrap())),
    );
    c.bench_function("plant sample at the point (model terms)", |bench| {
        bench.iter(|| {
            black_box(
                b.plant
                    .sample_at(black_box(0.1), black_box(&x), black_box(&at))
                    .unwrap(),
            )
        })
    });
    c.bench_function("allocation at the point", |bench| {
        bench.iter(|| {
            // Warm-started from the allocation above, as at every sample after the first.
            let mut memory = actuator;
            black_box(
                b.plant
                    .actuate_at(
                        0.1,
                        black_box(&x),
                        black_box(&at),
                        &cascade_core::Vec3::new(1e5, -2e5, 3e5),
                        &mut memory,
                    )
                    .unwrap(),
            )
        })
    });
    c.bench_function("first RK4 stage at the point", |bench| {
        bench.iter(|| {
            black_box(
                b.plant
                    .derivative_at(black_box(0.1), black_box(&x), black_box(&at), &input)
                    .unwrap(),
            )
        })
    });
    {
        use cascade_core::{Controller, Observer};
        use cascade_sim::Commands;
        let y = b.plant.sample_at(0.1, &x, &at).expect("sample");
        let r = b.commands.reference(0.1);
        let obs0 = b.observer.init(&y);
        let d = b.observer.correct(&mut obs0.clone(), &y, 1e-3);
        let ctl0 = b.controller.init(&y, &r, &d).expect("controller starts");
        let u = cascade_core::Vec3::new(1e5, -2e5, 3e5);
        c.bench_function("observer correct + predict", |bench| {
            let mut o = obs0.clone();
            bench.iter(|| {
                let e = b.observer.correct(&mut o, black_box(&y), 1e-3);
                b.observer.predict(&mut o, black_box(&y), &u, 1e-3);
                black_box(e)
            })
        });
        c.bench_function("controller step (with the command filter)", |bench| {
            let mut st = ctl0.clone();
            bench.iter(|| {
                black_box(
                    b.controller
                        .step(&mut st, black_box(&y), black_box(&r), black_box(&d), 1e-3)
                        .unwrap(),
                )
            })
        });
    }
    let mut short = s.clone();
    short.duration_s = rlv_scenario::Seconds::new(1.0).unwrap();
    let bs = short.build("paper.ron", Path::new(".")).expect("builds");
    let mut g = c.benchmark_group("closed loop");
    g.sample_size(20);
    g.bench_function("1000 samples (1 s of paper.ron)", |bench| {
        bench.iter(|| black_box(run_scenario(&bs, &mut ()).summary.samples))
    });
    g.sample_size(10);
    g.bench_function("paper.ron, 40 s", |bench| {
        bench.iter(|| black_box(run_scenario(&b, &mut ()).summary.samples))
    });
    g.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
