//! A double-integrator cascade Ω̇ = w + d_Ω(t), ẇ = u + d_w(t) (G_Ω = I, F_Ω = 0, G_w = 0,
//! F_w = I): the simplest plant in the form (21)–(22), for testing observers without a vehicle.

use cascade_core::{CascadeSample, CascadeTerms, Mat3, Observer, Vec3};

pub fn terms() -> CascadeTerms {
    CascadeTerms {
        g_omega: Mat3::identity(),
        f_omega: Vec3::zeros(),
        g_w: Mat3::zeros(),
        f_w: Mat3::identity(),
    }
}

pub fn d_omega(t: f64) -> Vec3 {
    Vec3::new(
        0.3 + 0.2 * (0.5 * t).sin(),
        -0.2 + 0.1 * (0.3 * t).cos(),
        0.1 * (0.7 * t).sin(),
    )
}

pub fn d_w(t: f64) -> Vec3 {
    Vec3::new(
        1.5 + 0.5 * (0.4 * t).sin(),
        1.0 + 0.5 * (0.25 * t).cos(),
        -1.2 + 0.3 * (0.6 * t).sin(),
    )
}

/// A known input (not feedback): the observer must not depend on how u is chosen.
pub fn input(t: f64) -> Vec3 {
    Vec3::new((2.0 * t).sin(), 0.5 * (1.3 * t).cos(), -0.3)
}

/// Runs `obs` on the cascade for `duration` at sample time `h` (plant integrated exactly
/// between samples: the input and disturbances are smooth, 20 RK4 sub-steps), and returns
/// (time, true d_Ω, d̂_Ω, true d_w, d̂_w) at every sample.
pub fn run<O: Observer>(obs: &O, duration: f64, h: f64) -> Vec<(f64, Vec3, Vec3, Vec3, Vec3)> {
    let (mut omega, mut w) = (Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.0, 0.1, -0.1));
    let sample = |t: f64, omega: Vec3, w: Vec3| CascadeSample {
        t,
        omega,
        w,
        terms: terms(),
    };
    let mut st = obs.init(&sample(0.0, omega, w));
    let n = (duration / h).round() as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * h;
        let y = sample(t, omega, w);
        let est = obs.correct(&mut st, &y, h);
        let u = input(t);
        obs.predict(&mut st, &y, &u, h);
        out.push((t, d_omega(t), est.d_omega, d_w(t), est.d_w));
        let m = 20;
        let hs = h / m as f64;
        for j in 0..m {
            let ts = t + j as f64 * hs;
            let f = |tt: f64, _o: Vec3, ww: Vec3| (ww + d_omega(tt), u + d_w(tt));
            let (a1, b1) = f(ts, omega, w);
            let (a2, b2) = f(ts + hs / 2.0, omega + a1 * hs / 2.0, w + b1 * hs / 2.0);
            let (a3, b3) = f(ts + hs / 2.0, omega + a2 * hs / 2.0, w + b2 * hs / 2.0);
            let (a4, b4) = f(ts + hs, omega + a3 * hs, w + b3 * hs);
            omega += (a1 + 2.0 * a2 + 2.0 * a3 + a4) * hs / 6.0;
            w += (b1 + 2.0 * b2 + 2.0 * b3 + b4) * hs / 6.0;
        }
    }
    out
}

/// RMS of (estimate − truth) over samples with t ≥ t0, relative to the RMS of the truth.
pub fn relative_rms(trace: &[(f64, Vec3, Vec3, Vec3, Vec3)], t0: f64, rate_loop: bool) -> f64 {
    let (mut e2, mut d2) = (0.0, 0.0);
    for (t, dw_om, dh_om, dw, dh) in trace {
        if *t >= t0 {
            let (d, dh) = if rate_loop { (dw, dh) } else { (dw_om, dh_om) };
            e2 += (dh - d).norm_squared();
            d2 += d.norm_squared();
        }
    }
    (e2 / d2).sqrt()
}
