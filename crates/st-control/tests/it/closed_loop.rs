//! The controllers on a double-integrator cascade Ω̇ = w + d_Ω, ẇ = u + d_w with the FTSMDO,
//! the filters of `sm-filters`, and each resolution of the algebraic loop.

use cascade_core::{CascadeSample, Controller, Observer, OutputAhead, Reference, Serial, Vec3};
use cascade_sim::testing::{conformance, DoubleIntegrator};
use sm_filters::{FilterScheme, FirstOrder, IntegralSlidingFilter, Levant, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{
    AlgebraicLoop, ConventionalSmc, FilterStart, ReachingGains, SmcLoopGains, StLoop,
    SuperTwistingCascade, SurfaceDerivative, SurfaceGains,
};

/// Runs 8 s at 1 ms on the engine's double integrator; returns the RMS tracking error over the
/// last 3 s.
fn run<C: Controller, O: Observer>(ctl: &C, obs: &O) -> f64 {
    conformance::controller(ctl, obs, 0.05).unwrap_or_else(|v| panic!("{v}"))
}

fn try_run<C: Controller, O: Observer>(ctl: &C, obs: &O) -> Result<f64, String> {
    conformance::tracking_rms(ctl, obs).map_err(|s| s.to_string())
}

fn st_loop(
    surface: SurfaceGains,
    reaching: ReachingGains,
    derivative: SurfaceDerivative,
    al: AlgebraicLoop,
) -> StLoop {
    StLoop::new("test", surface, reaching, derivative, al).unwrap()
}

fn proposed<F: OutputAhead>(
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
        terms: DoubleIntegrator::terms(),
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

/// Starting the inner loop before the outer command (from the filter's announced output) is a
/// reordering only: 8 s of closed loop give the same bits as the serial path, for both
/// resolutions of the algebraic loop and both surface derivatives.
#[test]
fn inner_loop_started_early_gives_the_same_bits() {
    for al in [AlgebraicLoop::Exact, AlgebraicLoop::MeasuredRate] {
        for derivative in [SurfaceDerivative::Corrected, SurfaceDerivative::AsPrinted] {
            let filter = isf(FilterScheme::Implicit);
            let early = try_run(&proposed(filter, derivative, al), &observer());
            let serial = try_run(&proposed(Serial(filter), derivative, al), &observer());
            match (early, serial) {
                (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{al:?} {derivative:?}"),
                (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "{al:?} {derivative:?}: {a:?} {b:?}"),
            }
        }
    }
}
