//! The controllers on a double-integrator cascade Ω̇ = w + d_Ω, ẇ = u + d_w with the FTSMDO,
//! the filters of `sm-filters`, and each resolution of the algebraic loop.

use cascade_core::{
    CascadeSample, CascadeTerms, CommandFilter, Controller, Mat3, Observer, Reference, Vec3,
};
use sm_filters::{FilterScheme, FirstOrder, IntegralSlidingFilter, Levant, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{
    AlgebraicLoop, ConventionalSmc, FilterStart, ReachingGains, SmcLoopGains, StLoop,
    SuperTwistingCascade, SurfaceDerivative, SurfaceGains,
};

fn terms() -> CascadeTerms {
    CascadeTerms {
        g_omega: Mat3::identity(),
        f_omega: Vec3::zeros(),
        g_w: Mat3::zeros(),
        f_w: Mat3::identity(),
    }
}

fn reference(t: f64) -> Reference {
    let w = 0.5;
    Reference {
        omega_d: Vec3::new(0.2 * (w * t).sin(), 0.1, -0.1 * (w * t).cos()),
        omega_d_dot: Vec3::new(0.2 * w * (w * t).cos(), 0.0, 0.1 * w * (w * t).sin()),
    }
}

fn d(t: f64) -> (Vec3, Vec3) {
    (
        Vec3::new(0.01, -0.02 * (0.3 * t).sin(), 0.005),
        Vec3::new(0.5 + 0.2 * (0.5 * t).sin(), -0.3, 0.2),
    )
}

/// Runs 8 s at 1 ms; returns the RMS tracking error over the last 3 s.
fn run<C: Controller, O: Observer>(ctl: &C, obs: &O) -> f64 {
    try_run(ctl, obs).unwrap()
}

fn try_run<C: Controller, O: Observer>(ctl: &C, obs: &O) -> Result<f64, cascade_core::BlockError> {
    let h = 1e-3;
    let (mut omega, mut w) = (Vec3::new(0.3, -0.1, 0.2), Vec3::zeros());
    let y0 = CascadeSample {
        t: 0.0,
        omega,
        w,
        terms: terms(),
    };
    let mut os = obs.init(&y0);
    let d0 = obs.correct(&mut os.clone(), &y0, h);
    let mut cs = ctl.init(&y0, &reference(0.0), &d0).unwrap();
    let (mut e2, mut n) = (0.0, 0);
    for k in 0..8000 {
        let t = k as f64 * h;
        let y = CascadeSample {
            t,
            omega,
            w,
            terms: terms(),
        };
        let est = obs.correct(&mut os, &y, h);
        let out = ctl.step(&mut cs, &y, &reference(t), &est, h)?;
        obs.predict(&mut os, &y, &out.u, h);
        if t >= 5.0 {
            e2 += (omega - reference(t).omega_d).norm_squared();
            n += 1;
        }
        // Exact-enough integration between samples (the input is held).
        for j in 0..10 {
            let ts = t + j as f64 * h / 10.0;
            let (d_om, d_w) = d(ts);
            omega += (w + d_om) * (h / 10.0);
            w += (out.u + d_w) * (h / 10.0);
        }
    }
    Ok((e2 / n as f64).sqrt())
}

fn st_loop(
    surface: SurfaceGains,
    reaching: ReachingGains,
    derivative: SurfaceDerivative,
    al: AlgebraicLoop,
) -> StLoop {
    StLoop::new("test", surface, reaching, derivative, al).unwrap()
}

fn proposed<F: CommandFilter>(
    filter: F,
    derivative: SurfaceDerivative,
    al: AlgebraicLoop,
) -> SuperTwistingCascade<F> {
    SuperTwistingCascade {
        outer: st_loop(
            SurfaceGains::PAPER_OUTER,
            ReachingGains::PAPER_OUTER,
            derivative,
            al,
        ),
        inner: st_loop(
            SurfaceGains::PAPER_INNER,
            ReachingGains::PAPER_INNER,
            derivative,
            al,
        ),
        filter,
        filter_start: FilterStart::FirstCommand,
    }
}

fn observer() -> Ftsmdo {
    let l = |alpha| {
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
    Ftsmdo {
        attitude: l(0.05),
        rate: l(1.0),
    }
}

fn isf(scheme: FilterScheme) -> IntegralSlidingFilter {
    IntegralSlidingFilter::new(StageGains::PAPER, StageGains::PAPER, scheme).unwrap()
}

#[test]
fn proposed_design_tracks_with_every_filter() {
    for (name, e) in [
        (
            "ISF explicit",
            run(
                &proposed(
                    isf(FilterScheme::Explicit),
                    SurfaceDerivative::Corrected,
                    AlgebraicLoop::Exact,
                ),
                &observer(),
            ),
        ),
        (
            "ISF implicit",
            run(
                &proposed(
                    isf(FilterScheme::Implicit),
                    SurfaceDerivative::Corrected,
                    AlgebraicLoop::Exact,
                ),
                &observer(),
            ),
        ),
        (
            "Levant",
            run(
                &proposed(
                    Levant::new(50.0, 10).unwrap(),
                    SurfaceDerivative::Corrected,
                    AlgebraicLoop::Exact,
                ),
                &observer(),
            ),
        ),
    ] {
        assert!(e < 2e-3, "{name}: RMS tracking error {e} rad");
    }
}

#[test]
fn printed_surface_derivative_runs_and_is_compared() {
    let exact = run(
        &proposed(
            isf(FilterScheme::Implicit),
            SurfaceDerivative::Corrected,
            AlgebraicLoop::Exact,
        ),
        &observer(),
    );
    let printed = run(
        &proposed(
            isf(FilterScheme::Implicit),
            SurfaceDerivative::AsPrinted,
            AlgebraicLoop::Exact,
        ),
        &observer(),
    );
    assert!(
        printed.is_finite() && printed < 5e-3,
        "printed coefficients: {printed}"
    );
    assert!(exact < 5e-3, "corrected: {exact}");
}

#[test]
fn literal_algebraic_loop_diverges_where_d_exceeds_l0() {
    // Evaluating Ė_w in (62) with the previous input makes u_k = −(D/l₀) u_{k−1} + …: a
    // discrete feedback that is unstable wherever D(E) > l₀, as at the start of this run. The
    // controller stops with a named error instead of returning NaN.
    let literal = proposed(
        isf(FilterScheme::Implicit),
        SurfaceDerivative::AsPrinted,
        AlgebraicLoop::MeasuredRate,
    );
    let e = try_run(&literal, &observer()).unwrap_err();
    assert!(e.to_string().contains("moment command u"), "{e}");
}

#[test]
fn conventional_smc_tracks_without_an_observer_but_less_accurately() {
    let smc = ConventionalSmc::new(
        SmcLoopGains {
            k: 2.0,
            rho: 0.05,
            phi: 0.02,
        },
        SmcLoopGains {
            k: 20.0,
            rho: 0.5,
            phi: 0.05,
        },
        FirstOrder::new(0.02).unwrap(),
    )
    .unwrap();
    let e_smc = run(&smc, &cascade_core::NoObserver);
    let e_st = run(
        &proposed(
            isf(FilterScheme::Implicit),
            SurfaceDerivative::Corrected,
            AlgebraicLoop::Exact,
        ),
        &observer(),
    );
    assert!(e_smc < 0.05, "SMC error {e_smc}");
    assert!(e_st < e_smc, "proposed {e_st} vs SMC {e_smc}");
}

#[test]
fn exact_resolution_makes_the_surface_follow_the_reaching_law() {
    // With d̂ = d and an exact plant step, the surface moves by h·ρ to first order in h.
    let ctl = proposed(
        FirstOrder::new(1.0).unwrap(),
        SurfaceDerivative::Corrected,
        AlgebraicLoop::Exact,
    );
    let (omega, w) = (Vec3::new(0.3, -0.2, 0.1), Vec3::new(0.05, 0.0, -0.02));
    let y = CascadeSample {
        t: 0.0,
        omega,
        w,
        terms: terms(),
    };
    let r = Reference {
        omega_d: Vec3::zeros(),
        omega_d_dot: Vec3::zeros(),
    };
    let z = Vec3::new(0.01, 0.02, -0.01);
    let est = cascade_core::DisturbanceEstimate::ZERO;
    let (w_d, s0) = ctl.virtual_rate_command(&z, &y, &r, &est).unwrap();
    let h = 1e-7;
    let s1 = ctl.outer.surface(&(omega + h * w_d));
    let rho = -3.6 * s0 - 2.0 * cascade_core::over_norm_pow(&s0, 0.5) + z;
    assert!(
        ((s1 - s0) / h - rho).norm() < 1e-5 * rho.norm(),
        "{} vs {rho}",
        (s1 - s0) / h
    );
}

/// A filter that does not announce its output, so the controller takes the serial path.
struct Unannounced<F>(F);

impl<F: CommandFilter> CommandFilter for Unannounced<F> {
    type State = F::State;
    fn init(&self, psi0: &Vec3) -> F::State {
        self.0.init(psi0)
    }
    fn step(&self, st: &mut F::State, v: &Vec3, dt: f64) -> (Vec3, Vec3) {
        self.0.step(st, v, dt)
    }
}

/// Starting the inner loop before the outer command (from the filter's announced output) is a
/// reordering only: 8 s of closed loop give the same bits as the serial path, for both
/// resolutions of the algebraic loop and both surface derivatives.
#[test]
fn inner_loop_started_early_gives_the_same_bits() {
    for al in [AlgebraicLoop::Exact, AlgebraicLoop::MeasuredRate] {
        for derivative in [SurfaceDerivative::Corrected, SurfaceDerivative::AsPrinted] {
            let filter = isf(FilterScheme::Implicit);
            let early = try_run(&proposed(filter, derivative, al), &observer());
            let serial = try_run(&proposed(Unannounced(filter), derivative, al), &observer());
            match (early, serial) {
                (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{al:?} {derivative:?}"),
                (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "{al:?} {derivative:?}: {a:?} {b:?}"),
            }
        }
    }
}
