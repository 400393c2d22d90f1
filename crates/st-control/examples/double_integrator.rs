//! The paper's design on a plant that is not an RLV: a double-integrator cascade
//! Ω̇ = w + d_Ω, ẇ = u + d_w (G_Ω = I, F_Ω = 0, G_w = 0, F_w = I), with the FTSMDO of
//! `sm-observers`, the integral sliding-mode filter of `sm-filters` and the cascade
//! super-twisting controller of this crate, sampled at 1 ms.
//!
//! Run: `cargo run -p st-control --example double_integrator`

use cascade_core::{CascadeSample, CascadeTerms, Controller, Mat3, Observer, Reference, Vec3};
use sm_filters::{FilterScheme, IntegralSlidingFilter, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{
    AlgebraicLoop, FilterStart, ReachingGains, StLoop, SuperTwistingCascade, SurfaceDerivative,
    SurfaceGains,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let terms = CascadeTerms {
        g_omega: Mat3::identity(),
        f_omega: Vec3::zeros(),
        g_w: Mat3::zeros(),
        f_w: Mat3::identity(),
    };
    let observer = Ftsmdo {
        attitude: FtsmdoLoop::new(
            FtsmdoGains {
                alpha: 0.05,
                ..FtsmdoGains::PAPER
            },
            Discretization::Implicit,
            None,
        )?,
        rate: FtsmdoLoop::new(
            FtsmdoGains {
                alpha: 1.0,
                ..FtsmdoGains::PAPER
            },
            Discretization::Implicit,
            None,
        )?,
    };
    let lp = |s, r| {
        StLoop::new(
            "example",
            s,
            r,
            SurfaceDerivative::Corrected,
            AlgebraicLoop::Exact,
        )
    };
    let controller = SuperTwistingCascade {
        outer: lp(SurfaceGains::PAPER_OUTER, ReachingGains::PAPER_OUTER)?,
        inner: lp(SurfaceGains::PAPER_INNER, ReachingGains::PAPER_INNER)?,
        filter: IntegralSlidingFilter::new(
            StageGains::PAPER,
            StageGains::PAPER,
            FilterScheme::Implicit,
        )?,
        filter_start: FilterStart::FirstCommand,
    };
    let reference = |t: f64| Reference {
        omega_d: Vec3::new((0.5 * t).sin(), 0.2, -0.1),
        omega_d_dot: Vec3::new(0.5 * (0.5 * t).cos(), 0.0, 0.0),
    };
    let (d_omega, d_w) = (Vec3::new(0.02, -0.01, 0.0), Vec3::new(0.5, -0.3, 0.2));
    let h = 1e-3;
    let (mut omega, mut w) = (Vec3::new(0.3, -0.2, 0.1), Vec3::zeros());
    let y0 = CascadeSample {
        t: 0.0,
        omega,
        w,
        terms,
    };
    let mut obs = observer.init(&y0);
    let mut ctl = controller.init(
        &y0,
        &reference(0.0),
        &cascade_core::DisturbanceEstimate::ZERO,
    )?;
    for k in 0..10_000 {
        let t = k as f64 * h;
        let y = CascadeSample { t, omega, w, terms };
        let d_hat = observer.correct(&mut obs, &y, h);
        let out = controller.step(&mut ctl, &y, &reference(t), &d_hat, h)?;
        observer.predict(&mut obs, &y, &out.u, h);
        if k % 2000 == 0 {
            let e = omega - reference(t).omega_d;
            println!(
                "t = {t:4.1} s  |E| = {:.2e}  d̂_w = [{:+.3}, {:+.3}, {:+.3}]",
                e.norm(),
                d_hat.d_w[0],
                d_hat.d_w[1],
                d_hat.d_w[2]
            );
        }
        // Euler with ten sub-steps is exact enough for this linear plant and a held input.
        for _ in 0..10 {
            omega += (w + d_omega) * (h / 10.0);
            w += (out.u + d_w) * (h / 10.0);
        }
    }
    println!(
        "true d_w = [{:+.3}, {:+.3}, {:+.3}]",
        d_w[0], d_w[1], d_w[2]
    );
    Ok(())
}
