//! Theorems 2 and 4: the gain conditions (40)/(63), the Ξ matrices of (46), and convergence of
//! the reaching-law system (42) for gains that satisfy the conditions.

use cascade_core::{over_norm_pow, unit, Vec3};
use proptest::prelude::*;
use st_control::{audit_theorem2, propose_reaching_gains, xi_matrices, LoopKind, ReachingGains};

#[test]
fn paper_outer_gains_violate_condition_40_at_every_bound() {
    // λ_Ω3 = 0.4 but (40) needs λ_Ω3 > 648 even at B = 0 (paper notes, item 14).
    let a = audit_theorem2(LoopKind::Outer, &ReachingGains::PAPER_OUTER, 0.0);
    let failed: Vec<_> = a.failures().collect();
    assert_eq!(failed.len(), 1, "{a}");
    assert_eq!(failed[0].lhs_name, "λ3_Ω");
    assert!((failed[0].rhs - 648.0).abs() < 1e-9, "{}", failed[0].rhs);
    for b in [0.01, 0.1, 0.5, 1.0, 10.0] {
        assert!(
            !audit_theorem2(LoopKind::Outer, &ReachingGains::PAPER_OUTER, b).holds(),
            "B = {b}"
        );
    }
}

#[test]
fn paper_inner_gains_violate_condition_63_at_every_bound() {
    let a = audit_theorem2(LoopKind::Inner, &ReachingGains::PAPER_INNER, 0.0);
    let l3 = a.conditions.iter().find(|c| c.lhs_name == "λ3_w").unwrap();
    assert!(!l3.holds());
    assert!((l3.rhs - 10_975.5).abs() < 1e-6, "{}", l3.rhs);
    assert!(a.theorem.contains("(63)"));
    for b in [0.01, 1.0, 100.0] {
        assert!(
            !audit_theorem2(LoopKind::Inner, &ReachingGains::PAPER_INNER, b).holds(),
            "B = {b}"
        );
    }
}

#[test]
fn proposal_meets_the_condition_and_says_what_changed() {
    let p = propose_reaching_gains(&ReachingGains::PAPER_OUTER, 0.5, 0.1).unwrap();
    assert!(audit_theorem2(LoopKind::Outer, &p.gains, 0.5).holds());
    let names: Vec<_> = p.changed.iter().map(|c| c.0.as_str()).collect();
    assert!(names.contains(&"λ3") && names.contains(&"λ4"), "{names:?}");
    assert_eq!(p.gains.lambda1, 3.6, "λ1 is kept");
}

#[test]
fn xi_1_as_printed_cannot_be_positive_definite() {
    // Its (3,3) entry is −1 for every choice of gains: e₃ᵀ Ξ_Ω1 e₃ = −1 < 0 (item 15).
    let (xi1, xi2) = xi_matrices(&ReachingGains::PAPER_OUTER, 0.0);
    assert_eq!(xi1[(2, 2)], -1.0);
    assert!(xi1.symmetric_eigenvalues().min() < 0.0);
    // Ξ_Ω2 at the paper's gains is indefinite, eigenvalues ≈ −0.66, 3.03, 33.7.
    let mut ev: Vec<f64> = xi2.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    for (got, want) in ev.iter().zip([-0.66, 3.03, 33.7]) {
        assert!((got - want).abs() < 0.05, "{ev:?}");
    }
    // ... and positive definite for λ_Ω3 ≈ 700.
    let big = ReachingGains {
        lambda3: 700.0,
        ..ReachingGains::PAPER_OUTER
    };
    assert!(xi_matrices(&big, 0.0).1.symmetric_eigenvalues().min() > 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn xi_1_is_indefinite_for_any_gains(l in prop::array::uniform4(0.01..100.0f64), b in 0.0..10.0f64) {
        let g = ReachingGains { lambda1: l[0], lambda2: l[1], lambda3: l[2], lambda4: l[3] };
        prop_assert!(xi_matrices(&g, b).0.symmetric_eigenvalues().min() < 0.0);
    }

    /// Gains meeting (40) and any perturbation ‖v‖ ≤ B: system (42) brings S and Ṡ into a small
    /// ball in finite time and keeps them there. Integrated at 10 µs, so that the sampling is
    /// not what is tested.
    #[test]
    fn reaching_law_system_converges_in_finite_time(
        l in prop::array::uniform3(0.5..3.0f64), b in 0.0..0.5f64,
        s0 in prop::array::uniform3(-1.0..1.0f64), w0 in prop::array::uniform3(-1.0..1.0f64),
        freq in 0.2..3.0f64,
    ) {
        let g = propose_reaching_gains(&ReachingGains { lambda1: l[0], lambda2: l[1], lambda3: 1.0, lambda4: l[2] }, b, 0.1).unwrap().gains;
        prop_assert!(audit_theorem2(LoopKind::Outer, &g, b).holds());
        let v = |t: f64| unit(&Vec3::new((freq * t).sin(), (1.3 * freq * t).cos(), 0.5)) * b;
        let (mut s, mut w) = (Vec3::from(s0), Vec3::from(w0));
        let h = 1e-5;
        let (ball_s, ball_sdot) = (1e-4, 2e-2);
        let mut reached: Option<f64> = None;
        let mut worst_after: f64 = 0.0;
        let t_end = 10.0;
        let mut t = 0.0;
        while t < t_end {
            let s_dot = -g.lambda1 * s - g.lambda2 * over_norm_pow(&s, 0.5) + w;
            let w_dot = -g.lambda3 * s - g.lambda4 * unit(&s) + v(t);
            if reached.is_none() && s.norm() < ball_s && s_dot.norm() < ball_sdot {
                reached = Some(t);
            }
            if reached.is_some() {
                worst_after = worst_after.max(s.norm() / ball_s);
            }
            s += h * s_dot;
            w += h * w_dot;
            t += h;
        }
        prop_assert!(reached.is_some(), "S = {s}, gains {g:?}");
        prop_assert!(worst_after < 10.0, "left the ball after reaching it: {worst_after}");
    }
}

proptest! {
    /// S(E) of Eq. (37) built from the shared powers equals its definition with sig.
    #[test]
    fn surface_matches_equation_37(e in prop::array::uniform3(-2.0..2.0f64)) {
        use cascade_core::sig_vec;
        use st_control::{AlgebraicLoop, StLoop, SurfaceDerivative, SurfaceGains};
        let g = SurfaceGains::PAPER_OUTER;
        let l = StLoop::new("t", g, ReachingGains::PAPER_OUTER, SurfaceDerivative::Corrected, AlgebraicLoop::Exact).unwrap();
        let e = Vec3::from(e);
        let def = g.l0 * e + g.l1 * sig_vec(&e, (g.m + g.n) / g.n) + g.l2 * sig_vec(&e, (g.n + g.m) / g.m);
        prop_assert!((l.surface(&e) - def).norm() <= 1e-12 * (1.0 + def.norm()));
    }
}

#[test]
fn proposals_refuse_inputs_that_are_not_finite_or_in_range() {
    let g = ReachingGains::PAPER_OUTER;
    let with = |f: fn(&mut ReachingGains)| {
        let mut g = ReachingGains::PAPER_OUTER;
        f(&mut g);
        g
    };
    let cases = [
        (g, -0.1, 0.1, "B"),
        (g, f64::NAN, 0.1, "B"),
        (g, f64::INFINITY, 0.1, "B"),
        // On its threshold λ₄ leaves λ₃'s threshold infinite: a margin of 0 proposes nothing.
        (g, 0.5, 0.0, "margin"),
        (g, 0.5, -0.2, "margin"),
        (g, 0.5, f64::NAN, "margin"),
        (with(|g| g.lambda1 = 0.0), 0.5, 0.1, "λ1"),
        (with(|g| g.lambda1 = f64::NAN), 0.5, 0.1, "λ1"),
        (with(|g| g.lambda3 = f64::INFINITY), 0.5, 0.1, "λ3"),
        (with(|g| g.lambda4 = f64::NAN), 0.5, 0.1, "λ4"),
        // So large a bound that the thresholds overflow.
        (g, 1e200, 0.1, "proposed λ"),
    ];
    for (gains, b, margin, named) in cases {
        let e = propose_reaching_gains(&gains, b, margin)
            .expect_err(&format!("{gains:?} B = {b} margin = {margin}"));
        assert!(
            e.input.starts_with(named) && e.to_string().contains("cannot be used"),
            "{named}: {e}"
        );
    }
}

#[test]
fn an_audit_with_an_invalid_bound_or_an_infinite_gain_does_not_hold() {
    let g = ReachingGains::PAPER_OUTER;
    let good = propose_reaching_gains(&g, 0.5, 0.1).unwrap().gains;
    assert!(audit_theorem2(LoopKind::Outer, &good, 0.5).holds());
    for b in [-1.0, f64::NAN, f64::NEG_INFINITY, f64::INFINITY] {
        let a = audit_theorem2(LoopKind::Outer, &good, b);
        assert!(!a.holds(), "B = {b}");
        assert_eq!(a.invalid_bounds().count(), 1, "B = {b}");
        assert!(a.to_string().contains("[INVALID] bound B_Ω"), "{a}");
    }
    let infinite = ReachingGains {
        lambda3: f64::INFINITY,
        ..good
    };
    let a = audit_theorem2(LoopKind::Outer, &infinite, 0.5);
    let failed: Vec<_> = a.failures().map(|c| c.lhs_name.as_str()).collect();
    assert_eq!(failed, ["λ3_Ω"], "{a}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// For every finite bound, margin and starting gains, the proposal either meets (40) or
    /// says which input or gain it could not use; it never returns gains its own audit refuses.
    #[test]
    fn a_proposal_meets_its_condition_or_is_an_error(
        l in prop::array::uniform3(-10.0..100.0f64), l1 in 1e-3..100.0f64,
        b in prop_oneof![Just(0.0), 0.0..1e3f64], margin in prop_oneof![Just(1e-9), 1e-9..2.0f64],
    ) {
        let g = ReachingGains { lambda1: l1, lambda2: l[0], lambda3: l[1], lambda4: l[2] };
        match propose_reaching_gains(&g, b, margin) {
            Ok(p) => {
                let a = audit_theorem2(LoopKind::Inner, &p.gains, b);
                prop_assert!(a.holds(), "{a}");
                prop_assert_eq!(p.gains.lambda1, l1);
            }
            Err(e) => prop_assert!(e.input.starts_with("proposed"), "{e}"),
        }
    }
}
