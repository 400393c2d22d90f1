//! The paper's design on a plant that is not an RLV: a double-integrator cascade
//! Ω̇ = w + d_Ω, ẇ = u + d_w (G_Ω = I, F_Ω = 0, G_w = 0, F_w = I), with the FTSMDO of
//! `sm-observers`, the integral sliding-mode filter of `sm-filters` and the cascade
//! super-twisting controller of this crate, sampled at 1 ms on the engine of `cascade-sim`,
//! stepped one sample at a time (the lock-step API a software-in-the-loop user drives).
//!
//! Run: `cargo run -p st-control --example double_integrator`

use cascade_core::{Reference, Unshared, Vec3};
use cascade_sim::testing::{CascadeState, CommandFn, DoubleIntegrator};
use cascade_sim::{ClosedLoop, Simulation, Status, Timing};
use sm_filters::{FilterScheme, IntegralSlidingFilter, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{
    AlgebraicLoop, FilterStart, ReachingGains, StLoop, SuperTwistingCascade, SurfaceDerivative,
    SurfaceGains,
};

/// Constant disturbances, so the estimates can be read against them.
const D_OMEGA: Vec3 = Vec3::new(0.02, -0.01, 0.0);
const D_W: Vec3 = Vec3::new(0.5, -0.3, 0.2);

fn reference(t: f64) -> Reference {
    Reference {
        omega_d: Vec3::new((0.5 * t).sin(), 0.2, -0.1),
        omega_d_dot: Vec3::new(0.5 * (0.5 * t).cos(), 0.0, 0.0),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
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
    let plant = Unshared(DoubleIntegrator {
        disturbance: |_| (D_OMEGA, D_W),
    });
    let timing = Timing {
        sample_time: 1e-3,
        substeps: 1,
        duration: 10.0,
    };
    let x0 = CascadeState {
        omega: Vec3::new(0.3, -0.2, 0.1),
        w: Vec3::zeros(),
    };
    let parts = ClosedLoop {
        plant,
        observer,
        controller,
        commands: CommandFn(reference),
    };
    let mut sim = Simulation::builder(parts, timing, x0).build()?;
    // Lock-step: one sample per call; read the record of the sample just done.
    while sim.step() == Status::Running {
        let Some(last) = sim.last() else { continue };
        if last.k % 2000 == 0 {
            let e = last.sample.omega - last.reference.omega_d;
            let d_hat = last.estimate.d_w;
            println!(
                "t = {:4.1} s  |E| = {:.2e}  d̂_w = [{:+.3}, {:+.3}, {:+.3}]",
                last.t,
                e.norm(),
                d_hat[0],
                d_hat[1],
                d_hat[2]
            );
        }
    }
    if let Some(stop) = sim.stop() {
        return Err(stop.to_string().into());
    }
    println!(
        "true d_w = [{:+.3}, {:+.3}, {:+.3}]; the run ended at t = {:.1} s",
        D_W[0],
        D_W[1],
        D_W[2],
        sim.time()
    );
    Ok(())
}
