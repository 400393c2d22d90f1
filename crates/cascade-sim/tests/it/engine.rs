//! The engine's contract on the double integrator: `run` is a loop over `step`, `run_until`
//! equals stepping, an external input that repeats the controller's reproduces the run, typed
//! stops keep what was observed, probes decimate and can end a run.

use cascade_core::{
    BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, NoObserver,
    Reference, Unshared, Vec3,
};
use cascade_sim::testing::{
    conformance, CascadeState, CommandFn, DoubleIntegrator, DoubleIntegratorError, Pd, Trace,
    ZERO_COMMAND,
};
use cascade_sim::{
    ClosedLoop, Every, Flow, Probe, ProbeError, Record, Simulation, Stage, Status, StopReason,
    Timing,
};

type Sim = Simulation<Unshared<DoubleIntegrator>, NoObserver, Pd, CommandFn>;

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

/// The double integrator under `controller`, without observer, holding Ω_d = 0.
fn parts<C: Controller>(
    plant: DoubleIntegrator,
    controller: C,
) -> ClosedLoop<Unshared<DoubleIntegrator>, NoObserver, C, CommandFn> {
    ClosedLoop {
        plant: Unshared(plant),
        observer: NoObserver,
        controller,
        commands: ZERO_COMMAND,
    }
}

fn sim(duration: f64) -> Sim {
    Simulation::builder(parts(DoubleIntegrator::SMOOTH, Pd), timing(duration), x0())
        .build()
        .expect("starts")
}

fn bits(x: &CascadeState) -> Vec<u64> {
    x.omega
        .iter()
        .chain(x.w.iter())
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn run_is_a_loop_over_step() {
    let mut trace = Trace::default();
    let outcome =
        Simulation::builder(parts(DoubleIntegrator::SMOOTH, Pd), timing(2.0), x0()).run(&mut trace);
    let mut s = sim(2.0);
    let mut n = 0;
    while s.step() == Status::Running {
        n += 1;
    }
    assert_eq!(n + 1, 2000);
    assert_eq!(outcome.samples, 2000);
    assert!(outcome.stop.is_none());
    assert_eq!(bits(&outcome.final_state), bits(s.state()));
    assert_eq!(s.status(), Status::Finished);
    assert_eq!(s.step(), Status::Finished, "a finished run stays finished");
    assert_eq!(trace.records.len(), 2000);
    assert_eq!(trace.records[1999].k, 1999);
}

#[test]
fn stepping_a_thousand_times_equals_run_until_one_second() {
    let mut a = sim(3.0);
    for _ in 0..1000 {
        a.step();
    }
    let mut b = sim(3.0);
    assert_eq!(b.run_until(1.0, &mut ()), Status::Running);
    assert_eq!(a.sample_index(), 1000);
    assert_eq!(b.sample_index(), 1000);
    assert_eq!(a.time(), 1.0);
    assert_eq!(bits(a.state()), bits(b.state()));
    // Past the end: stops at the end.
    assert_eq!(b.run_until(100.0, &mut ()), Status::Finished);
    assert_eq!(b.sample_index(), 3000);
}

#[test]
fn an_external_input_that_repeats_the_controller_reproduces_the_run() {
    let mut inner = sim(1.0);
    let mut outer = sim(1.0);
    while inner.step() == Status::Running {
        let u = inner.last().expect("a sample").control.u;
        assert_eq!(outer.step_with_input(&u, &mut ()), Status::Running);
        assert_eq!(bits(inner.state()), bits(outer.state()));
    }
    let u = inner.last().expect("a sample").control.u;
    assert_eq!(outer.step_with_input(&u, &mut ()), Status::Finished);
    assert_eq!(bits(inner.state()), bits(outer.state()));
}

/// A probe that keeps the sample indices it sees.
#[derive(Default)]
struct Seen(Vec<u64>);

impl<S, I> Probe<S, I> for Seen {
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        self.0.push(rec.k);
        Ok(Flow::Continue)
    }
}

#[test]
fn every_decimates_and_a_pair_sees_every_sample() {
    let mut s = sim(0.05);
    let mut probe = (Seen::default(), Every::new(10, Seen::default()));
    assert_eq!(s.run_to_end(&mut probe), Status::Finished);
    assert_eq!(probe.0 .0, (0..50).collect::<Vec<_>>());
    assert_eq!(probe.1.inner().0, vec![0, 10, 20, 30, 40]);
}

/// A probe that fails, or asks to end, at sample 7.
struct EndAt7(Option<Flow>);

impl<S, I> Probe<S, I> for EndAt7 {
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        match (rec.k, self.0) {
            (7, Some(flow)) => Ok(flow),
            (7, None) => Err(ProbeError::Io {
                what: "the log",
                error: std::io::Error::other("disk full"),
            }),
            _ => Ok(Flow::Continue),
        }
    }
}

#[test]
fn probes_end_runs_with_a_typed_reason() {
    for (probe, samples, stage) in [
        (EndAt7(None), 7, "Probe"),
        (EndAt7(Some(Flow::Stop)), 8, "Requested"),
        (EndAt7(Some(Flow::Interrupt)), 8, "Interrupted"),
    ] {
        let mut s = sim(1.0);
        let mut probe = probe;
        assert_eq!(s.run_to_end(&mut probe), Status::Stopped);
        let stop = s.stop().expect("stopped");
        assert_eq!(stop.stage, Stage::Recording);
        if stage == "Probe" {
            let text = stop.to_string();
            assert!(
                text.ends_with("writing the log failed: disk full"),
                "{text}"
            );
        }
        assert_eq!((stop.k, stop.t), (7, 7e-3));
        let kind = match &stop.reason {
            StopReason::Probe(ProbeError::Io { what, .. }) => {
                assert_eq!(*what, "the log");
                "Probe"
            }
            StopReason::Requested => "Requested",
            StopReason::Interrupted => "Interrupted",
            other => panic!("unexpected reason {other}"),
        };
        assert_eq!(kind, stage);
        assert_eq!(s.sample_index(), samples);
        assert_eq!(s.step(), Status::Stopped, "a stopped run stays stopped");
        assert_eq!(s.sample_index(), samples);
    }
}

fn blows_up(t: f64) -> (Vec3, Vec3) {
    // A disturbance that becomes infinite at t = 0.5 s: the plant's own error stops the run.
    let d = if t >= 0.5 { f64::INFINITY } else { 0.0 };
    (Vec3::new(d, 0.0, 0.0), Vec3::zeros())
}

#[test]
fn a_plant_error_stops_the_run_where_it_happened_and_keeps_the_log() {
    let mut trace = Trace::default();
    let plant = DoubleIntegrator {
        disturbance: blows_up,
    };
    let outcome = Simulation::builder(parts(plant, Pd), timing(1.0), x0()).run(&mut trace);
    let stop = outcome.stop.expect("stops");
    assert_eq!(stop.stage, Stage::Sample);
    assert!(matches!(
        stop.reason,
        StopReason::Plant(DoubleIntegratorError::NonFinite { quantity: "Ω", .. })
    ));
    assert_eq!(outcome.samples, trace.records.len() as u64);
    assert_eq!(stop.k, outcome.samples);
    let text = stop.to_string();
    assert!(text.starts_with("run stopped at t = 0.50"), "{text}");
    assert!(text.contains("during Sample"), "{text}");
}

#[test]
fn a_controller_that_cannot_start_fails_at_sample_zero() {
    struct Refuses;
    impl Controller for Refuses {
        type State = ();
        fn init(
            &self,
            y: &CascadeSample,
            _: &Reference,
            _: &DisturbanceEstimate,
        ) -> Result<(), BlockError> {
            Err(BlockError::Singular {
                matrix: "G_Ω",
                t: y.t,
                hint: "test",
            })
        }
        fn step(
            &self,
            _: &mut (),
            _: &CascadeSample,
            _: &Reference,
            _: &DisturbanceEstimate,
            _: f64,
        ) -> Result<ControlOutput, BlockError> {
            unreachable!("never started")
        }
    }
    let stop = Simulation::builder(parts(DoubleIntegrator::SMOOTH, Refuses), timing(1.0), x0())
        .build()
        .err()
        .expect("refused");
    assert_eq!((stop.k, stop.stage), (0, Stage::Control));
    assert!(matches!(
        stop.reason,
        StopReason::Control(BlockError::Singular { .. })
    ));
}

#[test]
fn the_double_integrator_meets_the_plant_contract() {
    let points: Vec<_> = (0..20)
        .map(|k| {
            let t = 0.37 * k as f64;
            let x = CascadeState {
                omega: Vec3::new(t.sin(), 0.1 * t, -0.2),
                w: Vec3::new(0.0, t.cos(), 0.3),
            };
            (t, x, Vec3::new(1.0, -2.0, 0.5 * t))
        })
        .collect();
    let plant = Unshared(DoubleIntegrator::SMOOTH);
    assert_eq!(
        conformance::plant(&plant, &points, Some((0.6, 2.6))),
        Ok(())
    );
    // The bound is checked: the disturbance is larger than 0.1 somewhere.
    let tight = conformance::plant(&plant, &points, Some((0.1, 0.1)));
    assert_eq!(tight.map_err(|v| v.check), Err("model terms"));
}

#[test]
fn a_timing_that_describes_no_run_is_refused_before_it_starts() {
    for (h, duration, needle) in [
        (0.0, 1.0, "sample time"),
        (f64::NAN, 1.0, "sample time"),
        (-1e-3, 1.0, "sample time"),
        (1e-3, f64::INFINITY, "duration"),
        (1e-3, -1.0, "duration"),
        (5e-324, 1e300, "more than a run can count"),
    ] {
        let timing = Timing {
            sample_time: h,
            substeps: 1,
            duration,
        };
        let stop = Simulation::builder(parts(DoubleIntegrator::SMOOTH, Pd), timing, x0())
            .build()
            .err()
            .expect("refused");
        assert!(matches!(stop.reason, StopReason::Timing(_)), "{stop}");
        assert!(stop.to_string().contains(needle), "{h}, {duration}: {stop}");
    }
}
