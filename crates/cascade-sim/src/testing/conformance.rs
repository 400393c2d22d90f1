//! Conformance suites, one per trait, generic over the implementation.
//!
//! Each suite returns `Ok` or the first [`Violation`] it found, so a test asserts the result
//! and a caller can run a suite on many configurations. The suites state the contracts of
//! `cascade-core` as checks: what a plant's fast path must equal, what an observer must reach
//! on the [`DoubleIntegrator`], what a controller must track, what a filter announces.

use std::fmt::Debug;

use cascade_core::{
    CommandFilter, Controller, Observer, OutputAhead, Reference, SharedPoint, Vec3,
};

use super::{CascadeState, CommandFn, DoubleIntegrator, OpenLoop, Trace};
use crate::{ClosedLoop, Simulation, Timing};

/// A contract that an implementation broke.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{check}: {detail}")]
pub struct Violation {
    /// Which check.
    pub check: &'static str,
    /// What was seen.
    pub detail: String,
}

fn violation(check: &'static str, detail: String) -> Violation {
    Violation { check, detail }
}

fn ensure(ok: bool, check: &'static str, detail: impl FnOnce() -> String) -> Result<(), Violation> {
    if ok {
        Ok(())
    } else {
        Err(violation(check, detail()))
    }
}

/// The [`Plant`](cascade_core::Plant) and [`SharedPoint`] contracts at each (t, x, u) of `points`:
///
/// - the sample and the derivative are deterministic, and the sample's (Ω, w) are the state's
///   cascade part;
/// - the fast path (`point` with `sample_at`, `actuate_at`, `derivative_at`) returns exactly what
///   the plain methods return, also for a second actuation from the memory the first left;
/// - with `disturbance_bound = Some((b_Ω, b_w))`, the lumped disturbances that the derivative
///   shows beyond the model terms, Ω̇ − (G_Ω w + F_Ω) and ẇ − (G_w w + F_w u), stay within
///   those norms (a plant without uncertainty: bounds near zero).
pub fn plant<P>(
    plant: &P,
    points: &[(f64, P::State, Vec3)],
    disturbance_bound: Option<(f64, f64)>,
) -> Result<(), Violation>
where
    P: SharedPoint,
    P::State: PartialEq + Debug,
    P::Input: PartialEq + Debug,
{
    let err = |check| move |e: P::Error| violation(check, e.to_string());
    for (t, x, u) in points {
        let at = |detail: &str| format!("at t = {t}, x = {x:?}: {detail}");
        let y = plant.sample(*t, x).map_err(err("sample"))?;
        ensure(plant.sample(*t, x).ok() == Some(y), "determinism", || {
            at("two samples differ")
        })?;
        ensure(
            plant.cascade_part(x) == (y.omega, y.w),
            "cascade part",
            || at("the sample's (Ω, w) are not the state's cascade part"),
        )?;
        let p = plant.point(*t, x).map_err(err("point"))?;
        ensure(
            plant.sample_at(*t, x, &p).ok() == Some(y),
            "shared point",
            || at("sample_at differs from sample"),
        )?;
        let (mut m1, mut m2) = (P::Actuator::default(), P::Actuator::default());
        for u in [*u, *u * 0.5] {
            let input = plant.actuate(*t, x, &u, &mut m1).map_err(err("actuate"))?;
            let fast = plant
                .actuate_at(*t, x, &p, &u, &mut m2)
                .map_err(err("actuate_at"))?;
            ensure(fast == input, "shared point", || {
                at(&format!("actuate_at gave {fast:?}, actuate {input:?}"))
            })?;
            let dx = plant.derivative(*t, x, &input).map_err(err("derivative"))?;
            ensure(
                plant.derivative(*t, x, &input).ok() == Some(dx),
                "determinism",
                || at("two derivatives differ"),
            )?;
            let fast = plant.derivative_at(*t, x, &p, &input).ok();
            ensure(fast == Some(dx), "shared point", || {
                at("derivative_at differs from derivative")
            })?;
            if let Some((b_omega, b_w)) = disturbance_bound {
                let (omega_dot, w_dot) = plant.cascade_part(&dx);
                let d_omega = (omega_dot - y.terms.attitude_drift(&y.w)).norm();
                let d_w = (w_dot - y.terms.rate_drift(&y.w, &u)).norm();
                ensure(d_omega <= b_omega && d_w <= b_w, "model terms", || {
                    at(&format!(
                        "‖d_Ω‖ = {d_omega:e}, ‖d_w‖ = {d_w:e} exceed the bounds ({b_omega:e}, {b_w:e})"
                    ))
                })?;
            }
        }
    }
    Ok(())
}

/// The known input of the observer suite (it does not depend on the estimates).
pub fn observer_test_input(t: f64) -> Vec3 {
    Vec3::new((2.0 * t).sin(), 0.5 * (1.3 * t).cos(), -0.3)
}

/// Runs `obs` for `duration` at sample time `h` on [`DoubleIntegrator::SMOOTH`] under
/// [`observer_test_input`] (20 RK4 sub-steps per sample) and returns every record.
pub fn observer_trace<O: Observer>(
    obs: &O,
    duration: f64,
    h: f64,
) -> Result<Trace<CascadeState, Vec3>, Violation> {
    let mut trace = Trace::default();
    let parts = ClosedLoop {
        plant: cascade_core::Unshared(DoubleIntegrator::SMOOTH),
        observer: obs,
        controller: OpenLoop {
            input: observer_test_input,
        },
        commands: super::ZERO_COMMAND,
    };
    let outcome = Simulation::builder(
        parts,
        Timing {
            sample_time: h,
            substeps: 20,
            duration,
        },
        CascadeState {
            omega: Vec3::new(0.1, -0.2, 0.3),
            w: Vec3::new(0.0, 0.1, -0.1),
        },
    )
    .run(&mut trace);
    match outcome.stop {
        Some(stop) => Err(violation("run", stop.to_string())),
        None => Ok(trace),
    }
}

/// RMS of (estimate − truth) over the records with t ≥ t0, relative to the RMS of the truth,
/// for the attitude loop (`rate_loop = false`) or the rate loop.
pub fn relative_rms<S, I>(records: &[crate::Record<S, I>], t0: f64, rate_loop: bool) -> f64 {
    let (mut e2, mut d2) = (0.0, 0.0);
    for r in records.iter().filter(|r| r.t >= t0) {
        let (d, d_hat) = if rate_loop {
            (r.true_disturbance.d_w, r.estimate.d_w)
        } else {
            (r.true_disturbance.d_omega, r.estimate.d_omega)
        };
        e2 += (d_hat - d).norm_squared();
        d2 += d.norm_squared();
    }
    (e2 / d2).sqrt()
}

/// The [`Observer`] contract on [`DoubleIntegrator::SMOOTH`] (‖d_Ω‖ ≤ 0.6, ‖d_w‖ ≤ 2.6),
/// 6 s at 1 ms: the first estimate is zero (A(0) = 0), every estimate is finite, both loops'
/// relative RMS errors after 1 s are below `tolerance`, and two runs give the same bits.
pub fn observer<O: Observer>(obs: &O, tolerance: f64) -> Result<(), Violation> {
    let trace = observer_trace(obs, 6.0, 1e-3)?;
    let recs = &trace.records;
    let first = recs
        .first()
        .ok_or_else(|| violation("run", "no sample".into()))?;
    ensure(
        first.estimate.d_omega.norm() + first.estimate.d_w.norm() == 0.0,
        "initial estimate",
        || format!("the first estimate is {:?}, not zero", first.estimate),
    )?;
    ensure(
        recs.iter().all(|r| {
            cascade_core::all_finite(&r.estimate.d_omega)
                && cascade_core::all_finite(&r.estimate.d_w)
        }),
        "finite estimates",
        || "an estimate is not finite".into(),
    )?;
    for (rate, label) in [(false, "d_Ω"), (true, "d_w")] {
        let e = relative_rms(recs, 1.0, rate);
        ensure(e < tolerance, "convergence", || {
            format!("relative RMS error of {label} after 1 s = {e:.4} ≥ {tolerance}")
        })?;
    }
    let again = observer_trace(obs, 6.0, 1e-3)?;
    let bits = |t: &Trace<CascadeState, Vec3>| -> Vec<u64> {
        t.records
            .iter()
            .flat_map(|r| r.estimate.d_omega.iter().chain(r.estimate.d_w.iter()))
            .map(|v| v.to_bits())
            .collect()
    };
    ensure(bits(&trace) == bits(&again), "determinism", || {
        "two runs give different estimates".into()
    })
}

/// The disturbances of the controller suite: small, slowly varying.
pub fn controller_test_disturbance(t: f64) -> (Vec3, Vec3) {
    (
        Vec3::new(0.01, -0.02 * (0.3 * t).sin(), 0.005),
        Vec3::new(0.5 + 0.2 * (0.5 * t).sin(), -0.3, 0.2),
    )
}

/// The command of the controller suite: sines in two axes and a constant.
pub fn controller_test_reference(t: f64) -> Reference {
    let w = 0.5;
    Reference {
        omega_d: Vec3::new(0.2 * (w * t).sin(), 0.1, -0.1 * (w * t).cos()),
        omega_d_dot: Vec3::new(0.2 * w * (w * t).cos(), 0.0, 0.1 * w * (w * t).sin()),
    }
}

/// Runs `ctl` with `obs` on the double integrator under [`controller_test_disturbance`],
/// tracking [`controller_test_reference`] from Ω = (0.3, −0.1, 0.2), w = 0 for 8 s at 1 ms,
/// and returns the RMS tracking error ‖Ω − Ω_d‖ over the last 3 s, rad, or the run's stop.
pub fn tracking_rms<C: Controller, O: Observer>(
    ctl: &C,
    obs: &O,
) -> Result<f64, crate::Stop<super::DoubleIntegratorError>> {
    let mut trace = Trace::<CascadeState, Vec3>::default();
    let plant = cascade_core::Unshared(DoubleIntegrator {
        disturbance: controller_test_disturbance,
    });
    let parts = ClosedLoop {
        plant,
        observer: obs,
        controller: ctl,
        commands: CommandFn(controller_test_reference),
    };
    let outcome = Simulation::builder(
        parts,
        Timing {
            sample_time: 1e-3,
            substeps: 1,
            duration: 8.0,
        },
        CascadeState {
            omega: Vec3::new(0.3, -0.1, 0.2),
            w: Vec3::zeros(),
        },
    )
    .run(&mut trace);
    if let Some(stop) = outcome.stop {
        return Err(stop);
    }
    let tail: Vec<f64> = trace
        .records
        .iter()
        .filter(|r| r.t >= 5.0)
        .map(|r| (r.sample.omega - r.reference.omega_d).norm_squared())
        .collect();
    Ok((tail.iter().sum::<f64>() / tail.len() as f64).sqrt())
}

/// The [`Controller`] contract with `obs` on the double integrator: the run completes, the RMS
/// tracking error of [`tracking_rms`] is below `tolerance` (rad), and a second run gives the
/// same bits. Returns the RMS error.
pub fn controller<C: Controller, O: Observer>(
    ctl: &C,
    obs: &O,
    tolerance: f64,
) -> Result<f64, Violation> {
    let e = tracking_rms(ctl, obs).map_err(|s| violation("run", s.to_string()))?;
    ensure(e < tolerance, "tracking", || {
        format!("RMS tracking error {e:e} rad ≥ {tolerance:e}")
    })?;
    let again = tracking_rms(ctl, obs).map_err(|s| violation("run", s.to_string()))?;
    ensure(e.to_bits() == again.to_bits(), "determinism", || {
        format!("two runs give {e:e} and {again:e}")
    })?;
    Ok(e)
}

/// The [`CommandFilter`] contract on a sequence of commands sampled at `h`: the output and its
/// derivative stay finite; ψ_{k+1} = ψ_k + h ψ̇_k (to 1e-9 relative: the derivative is the
/// filter's own); two runs give the same bits; and, for an [`OutputAhead`] filter, whatever
/// `output` announces is exactly what `step` returns (with `must_announce`, it must announce).
pub fn filter<F: OutputAhead>(
    filter: &F,
    commands: &[Vec3],
    h: f64,
    must_announce: bool,
) -> Result<(), Violation> {
    let run = || -> Result<Vec<(Vec3, Vec3)>, Violation> {
        let first = commands
            .first()
            .ok_or_else(|| violation("input", "no command".into()))?;
        let mut st = filter.init(first);
        let mut out = Vec::with_capacity(commands.len());
        for (k, v) in commands.iter().enumerate() {
            let announced = filter.output(&st);
            let (psi, psi_dot) = filter.step(&mut st, v, h);
            match announced {
                None if must_announce => {
                    return Err(violation(
                        "announce",
                        format!("sample {k}: no output announced"),
                    ))
                }
                Some(a)
                    if a.iter()
                        .zip(psi.iter())
                        .any(|(a, b)| a.to_bits() != b.to_bits()) =>
                {
                    return Err(violation(
                        "announce",
                        format!("sample {k}: announced {a:?}, stepped {psi:?}"),
                    ))
                }
                _ => {}
            }
            ensure(
                cascade_core::all_finite(&psi) && cascade_core::all_finite(&psi_dot),
                "finite output",
                || format!("sample {k}: ψ = {psi:?}, ψ̇ = {psi_dot:?}"),
            )?;
            out.push((psi, psi_dot));
        }
        Ok(out)
    };
    let out = run()?;
    for (k, pair) in out.windows(2).enumerate() {
        let ((psi, psi_dot), (next, _)) = (pair[0], pair[1]);
        let gap = (next - (psi + psi_dot * h)).norm();
        ensure(gap <= 1e-9 * (1.0 + next.norm()), "own derivative", || {
            format!("sample {k}: ψ_(k+1) − (ψ_k + h ψ̇_k) = {gap:e}")
        })?;
    }
    ensure(run()? == out, "determinism", || "two runs differ".into())
}

/// [`filter`] for a plain [`CommandFilter`], through the [`Serial`](cascade_core::Serial)
/// bridge.
pub fn plain_filter<F: CommandFilter>(f: F, commands: &[Vec3], h: f64) -> Result<(), Violation> {
    filter(&cascade_core::Serial(f), commands, h, false)
}
