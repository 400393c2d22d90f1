//! Cascade NDI-PI (da Costa, Chu & Mulder 2003) on the double integrator Ω̇ = w + d_Ω,
//! ẇ = u + d_w: integral action removes constant disturbances, the proportional-only loops
//! leave the analytic d/K_P, the observer's estimate replaces the integral, the clamp bounds
//! the integral, and the workspace's controller conformance suite.

use cascade_core::{
    BlockError, CascadeSample, Controller, DisturbanceEstimate, Mat3, NoObserver, Observer,
    Reference, Unshared, Vec3,
};
use cascade_sim::testing::{conformance, CascadeState, CommandFn, DoubleIntegrator, Trace};
use cascade_sim::{ClosedLoop, Record, Simulation, Timing};
use proptest::prelude::*;
use sm_filters::FirstOrder;
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{ControlError, NdiCascade, NdiLoopGains};

const H: f64 = 1e-3;
const D_OMEGA: Vec3 = Vec3::new(0.02, -0.012, 0.005);
const D_W: Vec3 = Vec3::new(0.5, -0.3, 0.2);
const STEP: Reference = Reference {
    omega_d: Vec3::new(0.1, -0.05, 0.2),
    omega_d_dot: Vec3::new(0.0, 0.0, 0.0),
};

fn sine_command(t: f64) -> Reference {
    Reference {
        omega_d: Vec3::new(0.2 * (0.5 * t).sin(), 0.1, -0.1 * (0.5 * t).cos()),
        omega_d_dot: Vec3::new(0.1 * (0.5 * t).cos(), 0.0, 0.05 * (0.5 * t).sin()),
    }
}

/// Outer loop at 2 rad/s, inner at 20 rad/s, both with ζ = 0.8: K_P = 3.2, 32; K_I = 4, 400.
fn outer() -> NdiLoopGains {
    NdiLoopGains::from_bandwidth(2.0, 0.8).unwrap()
}
fn inner() -> NdiLoopGains {
    NdiLoopGains::from_bandwidth(20.0, 0.8).unwrap()
}

fn ndi(outer: NdiLoopGains, inner: NdiLoopGains, use_estimate: bool) -> NdiCascade<FirstOrder> {
    NdiCascade::new(outer, inner, FirstOrder::new(0.01).unwrap(), use_estimate).unwrap()
}

/// The observer that knows the disturbances exactly.
struct Oracle;

impl Observer for Oracle {
    type State = ();
    fn init(&self, _y: &CascadeSample) {}
    fn correct(&self, _s: &mut (), _y: &CascadeSample, _dt: f64) -> DisturbanceEstimate {
        DisturbanceEstimate {
            d_omega: D_OMEGA,
            d_w: D_W,
        }
    }
    fn predict(&self, _s: &mut (), _y: &CascadeSample, _u: &Vec3, _dt: f64) {}
}

type Rec = Record<CascadeState, Vec3>;

/// 10 s at 1 ms from Ω = (0.3, −0.1, −0.1), w = 0, under the constant disturbances.
fn run<C: Controller, O: Observer>(ctl: &C, obs: O, commands: fn(f64) -> Reference) -> Vec<Rec> {
    let parts = ClosedLoop {
        plant: Unshared(DoubleIntegrator {
            disturbance: |_| (D_OMEGA, D_W),
        }),
        observer: obs,
        controller: ctl,
        commands: CommandFn(commands),
    };
    let timing = Timing {
        sample_time: H,
        substeps: 1,
        duration: 10.0,
    };
    let x0 = CascadeState {
        omega: Vec3::new(0.3, -0.1, -0.1),
        w: Vec3::zeros(),
    };
    let mut trace = Trace::default();
    let outcome = Simulation::builder(parts, timing, x0).run(&mut trace);
    assert!(outcome.stop.is_none(), "{:?}", outcome.stop);
    trace.records
}

/// The largest ‖Ω − Ω_d‖ over t ≥ 8 s.
fn settled_error(records: &[Rec]) -> f64 {
    records
        .iter()
        .filter(|r| r.t >= 8.0)
        .map(|r| (r.sample.omega - r.reference.omega_d).norm())
        .fold(0.0, f64::max)
}

/// Ω − Ω_d at the last sample.
fn final_error(records: &[Rec]) -> Vec3 {
    let r = records.last().unwrap();
    r.sample.omega - r.reference.omega_d
}

#[test]
fn from_bandwidth_places_the_error_poles() {
    let g = NdiLoopGains::from_bandwidth(3.0, 0.7).unwrap();
    assert!((g.kp - 4.2).abs() < 1e-15 && (g.ki - 9.0).abs() < 1e-15);
    assert_eq!(g.integral_limit, f64::INFINITY);
}

/// With integral action the step and the sine are tracked without steady error despite the
/// constant disturbances; the step to 1e-6 rad, the sine to 2e-4 rad (what is left is the
/// command filter's lag, τ ẇ̄_d ≈ 5e-4 rad/s through the outer loop's s/(s² + K_P s + K_I),
/// about 6e-5 rad), both far below the 1e-2 rad the proportional loops leave.
#[test]
fn integral_action_tracks_a_step_and_a_sine_without_steady_error() {
    let ctl = ndi(outer(), inner(), false);
    let step = settled_error(&run(&ctl, NoObserver, |_| STEP));
    assert!(step < 1e-6, "step: {step:e} rad");
    let sine = settled_error(&run(&ctl, NoObserver, sine_command));
    assert!(sine < 2e-4, "sine: {sine:e} rad");
    let p = ndi(
        NdiLoopGains { ki: 0.0, ..outer() },
        NdiLoopGains { ki: 0.0, ..inner() },
        false,
    );
    let p_sine = settled_error(&run(&p, NoObserver, sine_command));
    assert!(p_sine > 50.0 * sine, "P only {p_sine:e} vs PI {sine:e}");
}

/// Without integral action the steady error is the analytic one: the inner loop leaves
/// e_w = −d_w/K_Pw, which adds to d_Ω, so Ω − Ω_d = (d_Ω + d_w/K_Pw)/K_PΩ; with the inner
/// integral kept, Ω − Ω_d = d_Ω/K_PΩ; with the outer one kept, no error.
#[test]
fn proportional_loops_leave_the_analytic_steady_error() {
    let (o, i) = (outer(), inner());
    let (o_p, i_p) = (NdiLoopGains { ki: 0.0, ..o }, NdiLoopGains { ki: 0.0, ..i });
    let cases = [
        ("both P", o_p, i_p, (D_OMEGA + D_W / i.kp) / o.kp),
        ("outer P", o_p, i, D_OMEGA / o.kp),
        ("inner P", o, i_p, Vec3::zeros()),
    ];
    for (name, og, ig, expected) in cases {
        let records = run(&ndi(og, ig, false), NoObserver, |_| STEP);
        let e = final_error(&records);
        assert!(
            (e - expected).norm() <= 1e-2 * expected.norm().max(1e-4),
            "{name}: Ω − Ω_d = {e} vs {expected}"
        );
        // The inner loop's own error, ψ − w = −d_w/K_Pw without its integral.
        let r = records.last().unwrap();
        let e_w = r.control.rate_reference - r.sample.w;
        let expected_w = if ig.ki == 0.0 {
            -D_W / i.kp
        } else {
            Vec3::zeros()
        };
        assert!(
            (e_w - expected_w).norm() <= 1e-2 * expected_w.norm().max(1e-4),
            "{name}: ψ − w = {e_w} vs {expected_w}"
        );
    }
}

/// With an exact estimate subtracted in both loops, the proportional loops alone track without
/// error; with `use_estimate` off the estimate is ignored (the same bits as without observer).
#[test]
fn an_exact_estimate_replaces_the_integral() {
    let (o, i) = (
        NdiLoopGains { ki: 0.0, ..outer() },
        NdiLoopGains { ki: 0.0, ..inner() },
    );
    let with = run(&ndi(o, i, true), Oracle, |_| STEP);
    let e = settled_error(&with);
    assert!(e < 1e-9, "with the estimate: {e:e} rad");
    let sine = settled_error(&run(&ndi(o, i, true), Oracle, sine_command));
    assert!(sine < 5e-4, "sine with the estimate: {sine:e} rad");
    let ignored = run(&ndi(o, i, false), Oracle, |_| STEP);
    let blind = run(&ndi(o, i, false), NoObserver, |_| STEP);
    assert_eq!(
        final_error(&ignored).map(f64::to_bits),
        final_error(&blind).map(f64::to_bits)
    );
}

/// A clamp L below |d_Ω|/K_I stops the outer integral short of cancelling d_Ω: the steady
/// error is sign(d)(|d| − K_I L)/K_P where |d| > K_I L, and zero elsewhere.
#[test]
fn integral_clamp_leaves_the_analytic_residual() {
    let o = outer().with_integral_limit(0.002);
    let e = final_error(&run(&ndi(o, inner(), false), NoObserver, |_| STEP));
    let expected = D_OMEGA.map(|d| d.signum() * (d.abs() - o.ki * 0.002).max(0.0) / o.kp);
    assert!(expected[0] != 0.0 && expected[2] == 0.0);
    assert!(
        (e - expected).norm() < 1e-2 * expected.norm(),
        "Ω − Ω_d = {e} vs {expected}"
    );
}

/// The workspace's controller conformance suite: time-varying disturbances, sine commands; the
/// published design without observer (RMS error below 1e-3 rad), and the observer-based
/// variant with the FTSMDO (below 3e-4 rad, and below the published design's).
#[test]
fn conformance_suite() {
    let e = conformance::controller(&ndi(outer(), inner(), false), &NoObserver, 1e-3)
        .unwrap_or_else(|v| panic!("{v}"));
    let ftsmdo = |alpha| {
        FtsmdoLoop::new(
            FtsmdoGains {
                alpha,
                ..FtsmdoGains::PAPER
            },
            Discretization::Implicit,
            None,
        )
        .unwrap()
    };
    let observer = Ftsmdo {
        attitude: ftsmdo(0.05),
        rate: ftsmdo(1.0),
    };
    let e_obs = conformance::controller(&ndi(outer(), inner(), true), &observer, 3e-4)
        .unwrap_or_else(|v| panic!("{v}"));
    // The estimate removes the time-varying part of the disturbance, which the integral lags.
    assert!(e_obs < e, "with the FTSMDO {e_obs:e} vs without {e:e}");
}

#[test]
fn invalid_gains_are_errors_that_name_the_gain() {
    for (omega, zeta, name) in [
        (0.0, 0.7, "ω"),
        (f64::NAN, 0.7, "ω"),
        (f64::INFINITY, 0.7, "ω"),
        (2.0, -0.1, "ζ"),
        (2.0, f64::NAN, "ζ"),
    ] {
        let e = NdiLoopGains::from_bandwidth(omega, zeta).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    // ω = 1e200 is finite, but ω² is not.
    assert!(NdiLoopGains::from_bandwidth(1e200, 0.7).is_err());
    let ok = outer();
    for (g, name) in [
        (NdiLoopGains { kp: 0.0, ..ok }, "K_P"),
        (
            NdiLoopGains {
                kp: f64::INFINITY,
                ..ok
            },
            "K_P",
        ),
        (NdiLoopGains { ki: -1.0, ..ok }, "K_I"),
        (NdiLoopGains { ki: f64::NAN, ..ok }, "K_I"),
        (ok.with_integral_limit(0.0), "integral_limit"),
        (ok.with_integral_limit(f64::NAN), "integral_limit"),
        (ok.with_integral_limit(-1.0), "integral_limit"),
    ] {
        let e = NdiCascade::new(g, inner(), FirstOrder::new(0.01).unwrap(), false).unwrap_err();
        assert!(
            matches!(&e, ControlError::Gain { name: n, .. } if n.contains(name) && n.contains("outer")),
            "{e}"
        );
    }
}

fn sample(omega: Vec3, g_omega: Mat3, f_w: Mat3) -> CascadeSample {
    let mut terms = DoubleIntegrator::terms();
    terms.g_omega = g_omega;
    terms.f_w = f_w;
    CascadeSample {
        t: 0.5,
        omega,
        w: Vec3::zeros(),
        terms,
    }
}

/// A singular G_Ω or F_w and a non-finite measurement are errors, not panics or NaN inputs.
#[test]
fn singular_model_and_non_finite_values_are_errors() {
    let ctl = ndi(outer(), inner(), false);
    let d = DisturbanceEstimate::ZERO;
    let good = sample(Vec3::zeros(), Mat3::identity(), Mat3::identity());
    let mut st = ctl.init(&good, &STEP, &d).unwrap();
    let cases = [
        (
            sample(Vec3::zeros(), Mat3::zeros(), Mat3::identity()),
            "G_Ω",
        ),
        (
            sample(Vec3::zeros(), Mat3::identity(), Mat3::zeros()),
            "F_w",
        ),
    ];
    for (y, matrix) in cases {
        let e = ctl.step(&mut st, &y, &STEP, &d, H).unwrap_err();
        assert!(
            matches!(e, BlockError::Singular { matrix: m, .. } if m == matrix),
            "{e}"
        );
    }
    let nan = sample(
        Vec3::new(f64::NAN, 0.0, 0.0),
        Mat3::identity(),
        Mat3::identity(),
    );
    let e = ctl.step(&mut st, &nan, &STEP, &d, H).unwrap_err();
    assert!(matches!(e, BlockError::NonFinite { .. }), "{e}");
}

proptest! {
    /// Whatever the measurements, each integral state stays within ±L, and inside the clamp it
    /// is the forward-Euler sum of the errors.
    #[test]
    fn integral_states_stay_within_the_clamp(
        omegas in proptest::collection::vec(proptest::array::uniform3(-5.0..5.0f64), 1..60),
        limit in 1e-4..1.0f64,
        dt in 1e-4..0.1f64,
    ) {
        let (o, i) = (outer().with_integral_limit(limit), inner().with_integral_limit(limit));
        let ctl = ndi(o, i, false);
        let d = DisturbanceEstimate::ZERO;
        let y0 = sample(Vec3::zeros(), Mat3::identity(), Mat3::identity());
        let mut st = ctl.init(&y0, &STEP, &d).unwrap();
        for om in omegas {
            let y = sample(Vec3::from(om), Mat3::identity(), Mat3::identity());
            let before = st.integral_omega;
            ctl.step(&mut st, &y, &STEP, &d, dt).unwrap();
            let unclamped = before + dt * (STEP.omega_d - y.omega);
            for k in 0..3 {
                prop_assert!(st.integral_omega[k].abs() <= limit);
                prop_assert!(st.integral_w[k].abs() <= limit);
                prop_assert_eq!(st.integral_omega[k], unclamped[k].clamp(-limit, limit));
            }
        }
    }
}
