//! The enum dispatch of `blocks` meets the same conformance suites as the blocks it wraps:
//! every observer, filter and controller a scenario can choose, through `AnyObserver`,
//! `AnyFilter` and `AnyController`.

use cascade_core::{NoObserver, Vec3};
use cascade_sim::testing::conformance;
use rlv_scenario::blocks::{AnyController, AnyFilter, AnyObserver};
use sm_filters::{FilterScheme, FirstOrder, IntegralSlidingFilter, Levant, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop, LinearDob};
use st_control::{
    AlgebraicLoop, ConventionalSmc, FilterStart, ReachingGains, SmcLoopGains, StLoop,
    SuperTwistingCascade, SurfaceDerivative, SurfaceGains,
};

fn ftsmdo(alpha: [f64; 2]) -> Ftsmdo {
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
        attitude: l(alpha[0]),
        rate: l(alpha[1]),
    }
}

fn filters() -> Vec<AnyFilter> {
    let g = StageGains::PAPER;
    vec![
        AnyFilter::IntegralSliding(
            IntegralSlidingFilter::new(g, g, FilterScheme::Implicit).unwrap(),
        ),
        AnyFilter::Levant(Levant::new(50.0, 4).unwrap()),
        AnyFilter::FirstOrder(FirstOrder::new(0.02).unwrap()),
    ]
}

#[test]
fn every_observer_variant_meets_the_observer_contract() {
    let cases = [
        (AnyObserver::Ftsmdo(ftsmdo([0.72, 3.1])), 0.01),
        (
            AnyObserver::Linear(LinearDob::new(50.0, 50.0).unwrap()),
            0.05,
        ),
    ];
    for (obs, tolerance) in cases {
        assert_eq!(conformance::observer(&obs, tolerance), Ok(()), "{obs:?}");
    }
}

#[test]
fn every_filter_variant_announces_what_it_steps() {
    let commands: Vec<Vec3> = (0..400)
        .map(|k| {
            let t = k as f64 * 1e-3;
            Vec3::new(
                (7.0 * t).sin(),
                0.3 * (3.0 * t).cos(),
                if k > 200 { 0.5 } else { 0.0 },
            )
        })
        .collect();
    for f in filters() {
        assert_eq!(
            conformance::filter(&f, &commands, 1e-3, true),
            Ok(()),
            "{f:?}"
        );
    }
}

#[test]
fn every_controller_variant_tracks_on_the_double_integrator() {
    let lp = |s, r| {
        StLoop::new(
            "test",
            s,
            r,
            SurfaceDerivative::Corrected,
            AlgebraicLoop::Exact,
        )
        .unwrap()
    };
    for filter in filters() {
        let st = AnyController::SuperTwisting(SuperTwistingCascade {
            outer: lp(SurfaceGains::PAPER_OUTER, ReachingGains::PAPER_OUTER),
            inner: lp(SurfaceGains::PAPER_INNER, ReachingGains::PAPER_INNER),
            filter,
            filter_start: FilterStart::FirstCommand,
        });
        let obs = AnyObserver::Ftsmdo(ftsmdo([0.05, 1.0]));
        let e = conformance::controller(&st, &obs, 5e-3);
        assert!(e.is_ok(), "{filter:?}: {e:?}");
    }
    let smc = AnyController::Smc(
        ConventionalSmc::new(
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
            AnyFilter::FirstOrder(FirstOrder::new(0.02).unwrap()),
        )
        .unwrap(),
    );
    let e = conformance::controller(&smc, &AnyObserver::None(NoObserver), 0.05);
    assert!(e.is_ok(), "SMC: {e:?}");
}
