//! The packaged crates on a plant of the user's own: a rigid spacecraft with small-angle
//! attitude kinematics,
//!
//! Ω̇ = w + d_Ω(t),  ẇ = J⁻¹(u − w × J w) + d_w(t),
//!
//! in the cascade form of Eqs. (21)–(22) with G_Ω = I, F_Ω = 0, G_w = −J⁻¹ [w×] J and
//! F_w = J⁻¹. Ω are the attitude angles (rad), w the body rates (rad/s), u the control torque
//! (N·m). The fast terminal sliding-mode disturbance observer of `sm-observers`, the integral
//! sliding-mode command filter of `sm-filters` and the cascade super-twisting controller of
//! `st-control` run on it, sampled at 1 ms, on the lock-step engine of `cascade-sim`.
//!
//! The program prints the tracking error and exits with an error if the error does not
//! converge, or the disturbance estimate does not reach the true disturbance.

use std::ops::{Add, Mul};

use cascade_core::{CascadeSample, CascadeTerms, Mat3, Plant, Reference, Unshared, Vec3};
use cascade_sim::{ClosedLoop, Commands, Simulation, Status, Timing};
use sm_filters::{FilterScheme, IntegralSlidingFilter, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop};
use st_control::{
    AlgebraicLoop, FilterStart, ReachingGains, StLoop, SuperTwistingCascade, SurfaceDerivative,
    SurfaceGains,
};

/// The tracking error ‖Ω − Ω_d‖ (rad) the run must stay below over its last second.
const TOLERANCE: f64 = 1e-3;
/// The estimation error ‖d̂_w − d_w‖ (rad/s²) the run must end below.
const ESTIMATE_TOLERANCE: f64 = 1e-2;

/// The spacecraft's state: attitude angles and body rates.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spacecraft {
    omega: Vec3,
    w: Vec3,
}

impl Add for Spacecraft {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            omega: self.omega + o.omega,
            w: self.w + o.w,
        }
    }
}

impl Mul<f64> for Spacecraft {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self {
            omega: self.omega * s,
            w: self.w * s,
        }
    }
}

/// Why the spacecraft model cannot be evaluated.
#[derive(Debug)]
enum SpacecraftError {
    /// A state or input component is NaN or infinite.
    NonFinite { quantity: &'static str, t: f64 },
}

impl std::fmt::Display for SpacecraftError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFinite { quantity, t } => {
                write!(
                    f,
                    "{quantity} is not finite at t = {t} s; reduce the gains or the step"
                )
            }
        }
    }
}

impl std::error::Error for SpacecraftError {}

/// A rigid spacecraft with inertia J and a known inverse J⁻¹.
struct RigidSpacecraft {
    inertia: Mat3,
    inverse: Mat3,
}

impl RigidSpacecraft {
    /// A spacecraft with inertia `inertia` (kg·m²); `None` if it is not invertible.
    fn new(inertia: Mat3) -> Option<Self> {
        let inverse = inertia.try_inverse()?;
        Some(Self { inertia, inverse })
    }

    /// The disturbances (d_Ω, d_w): a slow drift of the attitude and a gravity-gradient-like
    /// torque, both unknown to the controller.
    fn disturbance(t: f64) -> (Vec3, Vec3) {
        (
            Vec3::new(0.002 * (0.2 * t).sin(), -0.001, 0.0),
            Vec3::new(0.05 + 0.02 * (0.5 * t).sin(), -0.03, 0.02 * (0.3 * t).cos()),
        )
    }

    fn terms(&self, w: &Vec3) -> CascadeTerms {
        CascadeTerms {
            g_omega: Mat3::identity(),
            f_omega: Vec3::zeros(),
            g_w: -(self.inverse * w.cross_matrix() * self.inertia),
            f_w: self.inverse,
        }
    }
}

fn finite(quantity: &'static str, t: f64, v: &Vec3) -> Result<(), SpacecraftError> {
    if cascade_core::all_finite(v) {
        Ok(())
    } else {
        Err(SpacecraftError::NonFinite { quantity, t })
    }
}

impl Plant for RigidSpacecraft {
    type State = Spacecraft;
    type Input = Vec3;
    type Actuator = ();
    type Error = SpacecraftError;

    fn derivative(&self, t: f64, x: &Spacecraft, u: &Vec3) -> Result<Spacecraft, Self::Error> {
        let (d_omega, d_w) = Self::disturbance(t);
        let gyroscopic = x.w.cross(&(self.inertia * x.w));
        Ok(Spacecraft {
            omega: x.w + d_omega,
            w: self.inverse * (u - gyroscopic) + d_w,
        })
    }

    fn sample(&self, t: f64, x: &Spacecraft) -> Result<CascadeSample, Self::Error> {
        finite("Ω", t, &x.omega)?;
        finite("w", t, &x.w)?;
        Ok(CascadeSample {
            t,
            omega: x.omega,
            w: x.w,
            terms: self.terms(&x.w),
        })
    }

    fn actuate(&self, t: f64, _x: &Spacecraft, u: &Vec3, _a: &mut ()) -> Result<Vec3, Self::Error> {
        finite("u", t, u)?;
        Ok(*u)
    }

    fn cascade_part(&self, x: &Spacecraft) -> (Vec3, Vec3) {
        (x.omega, x.w)
    }
}

/// A slew in roll and a hold in pitch and yaw.
struct Slew;

impl Commands for Slew {
    fn reference(&self, t: f64) -> Reference {
        Reference {
            omega_d: Vec3::new(0.2 * (0.3 * t).sin(), 0.05, -0.05),
            omega_d_dot: Vec3::new(0.06 * (0.3 * t).cos(), 0.0, 0.0),
        }
    }
}

fn observer() -> Result<Ftsmdo, sm_observers::ObserverError> {
    let lp = |alpha| {
        FtsmdoLoop::new(
            FtsmdoGains {
                alpha,
                ..FtsmdoGains::PAPER
            },
            Discretization::Implicit,
            None,
        )
    };
    Ok(Ftsmdo {
        attitude: lp(0.05)?,
        rate: lp(1.0)?,
    })
}

fn controller() -> Result<SuperTwistingCascade<IntegralSlidingFilter>, Box<dyn std::error::Error>> {
    let lp = |s, r| {
        StLoop::new(
            "spacecraft",
            s,
            r,
            SurfaceDerivative::Corrected,
            AlgebraicLoop::Exact,
        )
    };
    Ok(SuperTwistingCascade {
        outer: lp(SurfaceGains::PAPER_OUTER, ReachingGains::PAPER_OUTER)?,
        inner: lp(SurfaceGains::PAPER_INNER, ReachingGains::PAPER_INNER)?,
        filter: IntegralSlidingFilter::new(
            StageGains::PAPER,
            StageGains::PAPER,
            FilterScheme::Implicit,
        )?,
        filter_start: FilterStart::FirstCommand,
    })
}

/// Prints the error (not its debug form) and fails the process when the run fails.
fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let inertia = Mat3::new(12.0, 0.3, -0.2, 0.3, 15.0, 0.1, -0.2, 0.1, 9.0);
    let plant = RigidSpacecraft::new(inertia).ok_or("the inertia matrix is singular")?;
    let parts = ClosedLoop {
        plant: Unshared(plant),
        observer: observer()?,
        controller: controller()?,
        commands: Slew,
    };
    let timing = Timing {
        sample_time: 1e-3,
        substeps: 1,
        duration: 20.0,
    };
    let x0 = Spacecraft {
        omega: Vec3::new(0.1, -0.1, 0.05),
        w: Vec3::zeros(),
    };
    let mut sim = Simulation::builder(parts, timing, x0).build().map_err(|s| s.to_string())?;
    let (mut worst_late, mut estimate_error) = (0.0_f64, f64::INFINITY);
    while sim.step() == Status::Running {
        let Some(last) = sim.last() else { continue };
        let e = (last.sample.omega - last.reference.omega_d).norm();
        if last.t >= timing.duration - 1.0 {
            worst_late = worst_late.max(e);
        }
        estimate_error = (last.estimate.d_w - RigidSpacecraft::disturbance(last.t).1).norm();
        if last.k % 2000 == 0 {
            println!(
                "t = {:4.1} s  |E| = {e:.2e} rad  |d̂_w − d_w| = {estimate_error:.2e}",
                last.t
            );
        }
    }
    if let Some(stop) = sim.stop() {
        return Err(stop.to_string().into());
    }
    println!("largest |E| over the last second: {worst_late:.2e} rad (tolerance {TOLERANCE:.0e})");
    // Written so that a NaN error counts as not converged.
    let converged = worst_late < TOLERANCE && estimate_error < ESTIMATE_TOLERANCE;
    if !converged {
        return Err(format!(
            "did not converge: |E| = {worst_late:.2e} rad, |d̂_w − d_w| = {estimate_error:.2e}"
        )
        .into());
    }
    println!("converged");
    Ok(())
}
