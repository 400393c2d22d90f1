//! Theorem 1: gain condition (29), the finite-time bound, and what 1 ms sampling does to them
//! (paper notes, items 9 and 10).

use cascade_core::{sig_vec, unit, Vec3};
use proptest::prelude::*;
use sm_observers::{
    audit_theorem1, propose_gains, settling_time_bound, Discretization, FtsmdoGains, FtsmdoLoop,
};

/// The error dynamics (32): Ȧ = −α A/‖A‖ − k₁ sig^{p/q}(A) − k₂ sig^{q/p}(A) − d(t), by
/// explicit Euler at a step fine enough (10 µs) that the discretization is not under test.
/// Returns the first time ‖A‖ ≤ radius, or None if it does not happen before `t_max`.
fn reach_time(
    g: &FtsmdoGains,
    a0: Vec3,
    d: impl Fn(f64) -> Vec3,
    radius: f64,
    t_max: f64,
) -> Option<f64> {
    let h = 1e-5;
    let mut a = a0;
    let mut t = 0.0;
    while t <= t_max {
        if a.norm() <= radius {
            return Some(t);
        }
        let rate = -g.alpha * unit(&a)
            - g.k1 * sig_vec(&a, g.p / g.q)
            - g.k2 * sig_vec(&a, g.q / g.p)
            - d(t);
        a += h * rate;
        t += h;
    }
    None
}

prop_compose! {
    fn gains_meeting_29(d_bar: f64)(extra in 0.0..1.0f64, k1 in 0.1..20.0f64, k2 in 0.1..5.0f64,
        q in 1.0..3.0f64, ratio in 1.1..3.0f64) -> FtsmdoGains {
        FtsmdoGains { alpha: d_bar * (1.0 + extra), k1, k2, p: q * ratio, q }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Gains satisfying (29) and any ‖d‖ ≤ d̄: the error reaches a small ball no later than
    /// the bound of the proof.
    #[test]
    fn error_reaches_the_ball_within_the_theorem_bound(
        d_bar in 0.1..3.0f64,
        g in (0.1..3.0f64).prop_flat_map(gains_meeting_29),
        a0 in prop::array::uniform3(-1.0..1.0f64),
        dir in prop::array::uniform3(-1.0..1.0f64),
        freq in 0.1..5.0f64,
    ) {
        // d̄ of the strategy above is independent of the gains' d̄: use the smaller for α ≥ d̄.
        let d_bar = d_bar.min(g.alpha);
        let dir = unit(&Vec3::from(dir));
        let d = move |t: f64| dir * d_bar * (0.5 + 0.5 * (freq * t).sin());
        let a0 = Vec3::from(a0);
        prop_assume!(a0.norm() > 1e-2);
        let bound = settling_time_bound(&g, &a0);
        let radius = 1e-5 * 20.0 * (g.alpha + d_bar) + 1e-6;
        let t = reach_time(&g, a0, d, radius, bound);
        prop_assert!(t.is_some(), "not in the ball of {radius:e} by t_f = {bound} s (gains {g:?})");
    }
}

#[test]
fn paper_bound_constant() {
    // t_f ≤ 16.8 V(0)^{1/6} for k₂ = 0.2, p/q = 3/2 (paper notes, item 10).
    let a0 = Vec3::new(1.0, 0.0, 0.0); // V(0) = 0.5
    let t = settling_time_bound(&FtsmdoGains::PAPER, &a0);
    assert!((t / 0.5f64.powf(1.0 / 6.0) - 16.8).abs() < 0.05, "{t}");
}

#[test]
fn audit_reports_the_papers_rate_loop_violation() {
    // ‖d_w‖ reaches 7.19 rad/s² within 40 s while α_w = 3.5 (paper notes, item 9).
    let a = audit_theorem1("w", &FtsmdoGains::PAPER, 7.19);
    assert!(!a.holds());
    let failed: Vec<_> = a.failures().map(|c| c.lhs_name.clone()).collect();
    assert_eq!(failed, vec!["α_w".to_string()]);
    // The attitude loop, with d̄_Ω of order 10⁻², meets (29).
    assert!(audit_theorem1("Ω", &FtsmdoGains::PAPER, 0.02).holds());
    let p = propose_gains(&FtsmdoGains::PAPER, 7.19, 0.2).unwrap();
    assert!(audit_theorem1("w", &p.gains, 7.19).holds());
    assert_eq!(p.changed.len(), 1);
    assert_eq!(p.changed[0].0, "α");
    assert!((p.gains.alpha - 8.628).abs() < 1e-9);
}

/// The paper's d_w of Section 4.1 (rad/s²) with the X-33 inertia in slug·ft².
fn paper_d_w(t: f64) -> Vec3 {
    let pi = core::f64::consts::PI;
    Vec3::new(
        1e6 * (1.0 + (pi * t / 100.0).sin() + (pi * t / 125.0).sin()) / 434_270.0,
        1e6 * (1.0 + (pi * t / 100.0).sin() + (pi * t / 125.0).cos()) / 961_220.0,
        1e6 * (1.0 + (pi * t / 100.0).cos() + (pi * t / 125.0).sin()) / 1_131_541.0,
    )
}

/// Runs the rate-loop observer at 1 ms on ẇ = d_w(t) (known part zero) for 40 s; returns the
/// relative RMS estimate error and the RMS sample-to-sample change of the estimate.
fn rate_loop_at_1ms(alpha: f64, discretization: Discretization) -> (f64, f64) {
    let obs = FtsmdoLoop::new(
        FtsmdoGains {
            alpha,
            ..FtsmdoGains::PAPER
        },
        discretization,
        None,
    )
    .unwrap();
    let h = 1e-3;
    let mut w = Vec3::zeros();
    let mut st = obs.init(&w);
    let (mut e2, mut d2, mut jump2, mut prev) = (0.0, 0.0, 0.0, Vec3::zeros());
    let n = 40_000;
    for k in 0..n {
        let t = k as f64 * h;
        let est = obs.correct(&mut st, &w, h);
        obs.predict(&mut st, &Vec3::zeros(), h);
        if t >= 1.0 {
            e2 += (est - paper_d_w(t)).norm_squared();
            d2 += paper_d_w(t).norm_squared();
            jump2 += (est - prev).norm_squared();
        }
        prev = est;
        // Exact integral of d_w over the step (Simpson is exact enough for these slow sines).
        w += (paper_d_w(t) + 4.0 * paper_d_w(t + h / 2.0) + paper_d_w(t + h)) * h / 6.0;
    }
    ((e2 / d2).sqrt(), (jump2 / (n - 1000) as f64).sqrt())
}

#[test]
fn paper_gains_track_d_w_and_gains_meeting_29_chatter_when_explicit() {
    // Published α_w = 3.5 < ‖d_w‖: the estimate tracks d_w to about 0.1 % RMS.
    let (e_paper, jump_paper) = rate_loop_at_1ms(3.5, Discretization::Explicit);
    assert!(e_paper < 0.005, "paper gains: relative RMS error {e_paper}");
    // α_w = 10 ≥ ‖d_w‖ satisfies (29), yet explicit 1 ms sampling chatters with errors of the
    // order of α itself.
    let (e_29, jump_29) = rate_loop_at_1ms(10.0, Discretization::Explicit);
    assert!(e_29 > 0.3, "α = 10, explicit: relative RMS error {e_29}");
    assert!(
        jump_29 > 100.0 * jump_paper,
        "chatter: {jump_29} vs {jump_paper}"
    );
    // The implicit discretization removes that chattering at the same gains.
    let (e_imp, jump_imp) = rate_loop_at_1ms(10.0, Discretization::Implicit);
    assert!(
        e_imp < 0.005,
        "α = 10, implicit: relative RMS error {e_imp}"
    );
    assert!(
        jump_imp < 2.0 * jump_paper + 1e-3,
        "implicit jumps {jump_imp}"
    );
}

#[test]
fn invalid_gains_are_refused_with_the_gain_named() {
    let bad = FtsmdoGains {
        p: 1.0,
        q: 2.0,
        ..FtsmdoGains::PAPER
    };
    let e = FtsmdoLoop::new(bad, Discretization::Explicit, None).unwrap_err();
    assert!(e.to_string().contains("p = 1"), "{e}");
    let e = FtsmdoLoop::new(FtsmdoGains::PAPER, Discretization::Explicit, Some(-1.0)).unwrap_err();
    assert!(e.to_string().contains("smoothing"), "{e}");
}

#[test]
fn proposals_refuse_inputs_that_are_not_finite_or_in_range() {
    let g = FtsmdoGains::PAPER;
    let cases = [
        (g, -1.0, 0.2, "d̄"),
        (g, f64::NAN, 0.2, "d̄"),
        (g, f64::INFINITY, 0.2, "d̄"),
        (g, 7.19, -0.1, "margin"),
        (g, 7.19, f64::NAN, "margin"),
        (
            FtsmdoGains {
                alpha: f64::INFINITY,
                ..g
            },
            7.19,
            0.2,
            "α",
        ),
        (FtsmdoGains { k1: f64::NAN, ..g }, 7.19, 0.2, "k1"),
        (
            FtsmdoGains {
                q: f64::NEG_INFINITY,
                ..g
            },
            7.19,
            0.2,
            "q",
        ),
        (g, 1e308, 1.0, "proposed α"),
    ];
    for (gains, d_bar, margin, named) in cases {
        let e = propose_gains(&gains, d_bar, margin)
            .expect_err(&format!("{gains:?} d̄ = {d_bar} margin = {margin}"));
        assert_eq!(e.input, named, "{e}");
    }
    // A margin of 0 meets the non-strict α ≥ d̄ exactly.
    let p = propose_gains(&g, 7.19, 0.0).unwrap();
    assert!(audit_theorem1("w", &p.gains, 7.19).holds());
}

#[test]
fn an_audit_with_an_invalid_bound_or_an_infinite_gain_does_not_hold() {
    for d_bar in [-1.0, f64::NAN, f64::NEG_INFINITY] {
        let a = audit_theorem1("Ω", &FtsmdoGains::PAPER, d_bar);
        assert!(!a.holds(), "d̄ = {d_bar}: {a}");
        assert!(a.to_string().contains("[INVALID] bound d̄_Ω"), "{a}");
    }
    let infinite = FtsmdoGains {
        alpha: f64::INFINITY,
        ..FtsmdoGains::PAPER
    };
    let a = audit_theorem1("Ω", &infinite, 0.02);
    let failed: Vec<_> = a.failures().map(|c| c.lhs_name.as_str()).collect();
    assert_eq!(failed, ["α_Ω"], "{a}");
}
