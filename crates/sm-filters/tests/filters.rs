//! Theorem 3 and the discretization of the filter; the alternative derivative sources.

use cascade_core::{CommandFilter, OutputAhead, Vec3};
use cascade_sim::testing::conformance;
use proptest::prelude::*;
use sm_filters::propose_stage_gains;
use sm_filters::{
    audit_theorem3, ball_radius, FilterScheme, FirstOrder, IntegralSlidingFilter, Levant,
    StageGains,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    /// Under (52) the error of Eq. (53) enters its ball in finite time. Outside the ball of
    /// radius R = 4(σ + ω̄/κ)², √‖e‖ − σ − ω̄/κ ≥ √‖e‖/2, so (57) gives d√‖e‖/dt ≤ −κ/4 and the
    /// entry time is at most 4√‖e(0)‖/κ. The error dynamics are integrated at 10 µs.
    #[test]
    fn filter_error_enters_its_ball_in_finite_time(
        kappa in 1.0..20.0f64, sigma in 1e-3..0.05f64, mu in 0.005..1.0f64, bound in 0.1..5.0f64,
        e0 in prop::array::uniform3(-1.5..1.5f64), dir in prop::array::uniform3(-1.0..1.0f64), freq in 0.5..5.0f64,
    ) {
        let g = StageGains { kappa, sigma, mu };
        let dir = cascade_core::unit(&Vec3::from(dir));
        // ‖v̇‖ ≤ bound: v(t) = (bound/freq) sin(freq t) dir.
        let v_dot = |t: f64| dir * bound * (freq * t).cos();
        let radius = 4.0 * ball_radius(&g, bound);
        let mut e = Vec3::from(e0);
        prop_assume!(e.norm() > radius);
        let t_max = 4.0 * e.norm().sqrt() / kappa;
        let h = 1e-5;
        let mut t = 0.0;
        while e.norm() > radius && t <= t_max {
            e += h * (g.rate(&e) - v_dot(t));
            t += h;
        }
        prop_assert!(e.norm() <= radius, "‖e‖ = {} > {radius} at t = {t} (bound {t_max})", e.norm());
    }
}

/// Runs the paper's filter on a slowly varying command (‖v̇‖ ≤ 5·10⁻³ rad/s², so the steady
/// error sits inside the explicit scheme's unstable region) at 1 ms for 2 s; returns the RMS
/// tracking error ‖ψ − v‖ and the RMS sample-to-sample change of ψ̇ over the last second.
fn chatter(scheme: FilterScheme) -> (f64, f64) {
    let f = IntegralSlidingFilter::new(StageGains::PAPER, StageGains::PAPER, scheme).unwrap();
    let v = |t: f64| Vec3::new(0.01 * (0.5 * t).sin(), 0.001 * t, -0.05);
    let h = 1e-3;
    let mut st = f.init(&v(0.0));
    let (mut e2, mut j2, mut prev, mut n) = (0.0, 0.0, Vec3::zeros(), 0);
    for k in 0..2000 {
        let t = k as f64 * h;
        let (psi, psi_dot) = f.step(&mut st, &v(t), h);
        if t >= 1.0 {
            e2 += (psi - v(t)).norm_squared();
            j2 += (psi_dot - prev).norm_squared();
            n += 1;
        }
        prev = psi_dot;
    }
    ((e2 / n as f64).sqrt(), (j2 / n as f64).sqrt())
}

#[test]
fn explicit_filter_chatters_near_zero_and_the_alternatives_do_not() {
    let (e_exp, j_exp) = chatter(FilterScheme::Explicit);
    let (e_sub, j_sub) = chatter(FilterScheme::Substeps(20));
    let (e_imp, j_imp) = chatter(FilterScheme::Implicit);
    // The explicit scheme is locally unstable near e = 0 (gain κ/σ = 10⁴ s⁻¹ at h = 1 ms) and
    // sits in a bounded limit cycle in which ψ̇ jumps from sample to sample.
    assert!(j_exp > 1e-2, "explicit ψ̇ jumps {j_exp}");
    // The cycle sits where h·κ/(‖e‖^{1/2} + σ) ≈ 2, i.e. ‖e‖ ≈ 2·10⁻⁵ (paper notes, item 19).
    assert!(
        (5e-6..1e-4).contains(&e_exp),
        "explicit limit-cycle error {e_exp}"
    );
    // Sub-stepping and the implicit step follow the command with a smooth derivative.
    for (name, e, j) in [("substeps", e_sub, j_sub), ("implicit", e_imp, j_imp)] {
        assert!(j < 1e-2 * j_exp, "{name}: ψ̇ jumps {j} vs explicit {j_exp}");
        assert!(e < 1e-5, "{name}: error {e}");
    }
}

#[test]
fn filter_derivative_is_the_rate_of_its_output() {
    for scheme in [
        FilterScheme::Explicit,
        FilterScheme::Substeps(5),
        FilterScheme::Implicit,
    ] {
        let f = IntegralSlidingFilter::new(StageGains::PAPER, StageGains::PAPER, scheme).unwrap();
        let mut st = f.init(&Vec3::zeros());
        let h = 1e-3;
        let (p0, d0) = f.step(&mut st, &Vec3::new(1.0, -0.5, 0.2), h);
        let (p1, _) = f.step(&mut st, &Vec3::new(1.0, -0.5, 0.2), h);
        assert!((p0 + h * d0 - p1).norm() < 1e-12, "{scheme:?}");
        assert!(
            (p1 - p0).norm() > 0.0,
            "{scheme:?} moves toward the command"
        );
    }
}

#[test]
fn levant_differentiates_a_sine() {
    let lev = Levant::new(4.0, 10).unwrap();
    let h = 1e-3;
    let mut st = lev.init(&Vec3::zeros());
    let mut worst: f64 = 0.0;
    for k in 0..5000 {
        let t = k as f64 * h;
        let f = Vec3::new((2.0 * t).sin(), 0.0, t);
        let (_, d) = lev.step(&mut st, &f, h);
        if t > 2.0 {
            let exact = Vec3::new(2.0 * (2.0 * t).cos(), 0.0, 1.0);
            worst = worst.max((d - exact).norm());
        }
    }
    assert!(worst < 0.1, "Levant derivative error {worst}");
}

#[test]
fn first_order_filter_step_response() {
    let f = FirstOrder::new(0.1).unwrap();
    let mut st = f.init(&Vec3::zeros());
    let h = 1e-3;
    let mut psi = Vec3::zeros();
    // The output at sample k is the state before the k-th update: 101 samples, 100 updates.
    for _ in 0..101 {
        psi = f.step(&mut st, &Vec3::new(1.0, 0.0, 0.0), h).0;
    }
    // One time constant: 1 − e⁻¹ within the backward-Euler error.
    assert!(
        (psi[0] - (1.0 - (-1.0f64).exp())).abs() < 5e-3,
        "{}",
        psi[0]
    );
}

#[test]
fn audit_reports_the_ball_of_condition_52() {
    let a = audit_theorem3("1", &StageGains::PAPER, 1.0, 0.5);
    assert!(a.holds(), "{a}");
    let inside = audit_theorem3("1", &StageGains::PAPER, 1.0, 1e-3);
    assert!(
        !inside.holds(),
        "inside the ball (σ + 1/β)² = {} the condition fails",
        ball_radius(&StageGains::PAPER, 1.0)
    );
    assert!((ball_radius(&StageGains::PAPER, 1.0) - 0.101f64.powi(2)).abs() < 1e-12);
}

#[test]
fn invalid_parameters_are_refused_by_name() {
    let bad = StageGains {
        sigma: 0.0,
        ..StageGains::PAPER
    };
    let e = IntegralSlidingFilter::new(bad, StageGains::PAPER, FilterScheme::Explicit).unwrap_err();
    assert!(e.to_string().contains("σ = 0"), "{e}");
    assert!(IntegralSlidingFilter::new(
        StageGains::PAPER,
        StageGains::PAPER,
        FilterScheme::Substeps(0)
    )
    .is_err());
    assert!(Levant::new(-1.0, 1)
        .unwrap_err()
        .to_string()
        .contains("L = -1"));
    assert!(FirstOrder::new(f64::NAN).is_err());
}

#[test]
fn proposal_shrinks_the_ball_to_the_requested_radius() {
    // The published κ = 10 with ‖ẇ_d‖ ≤ 1 rad/s² guarantees only a ball of 0.0102 rad/s.
    let p = propose_stage_gains(&StageGains::PAPER, 1.0, 1e-4, 0.1).unwrap();
    assert!(ball_radius(&p.gains, 1.0) <= 1e-4, "{:?}", p.gains);
    assert_eq!(p.changed.len(), 1);
    assert_eq!(p.changed[0].0, "κ");
    assert!(audit_theorem3("1", &p.gains, 1.0, 2e-4).holds());
    // Already small enough: nothing changes.
    assert!(propose_stage_gains(&StageGains::PAPER, 1.0, 0.02, 0.1)
        .unwrap()
        .changed
        .is_empty());
}

/// The filter conformance suite of `cascade-sim` at 1 ms, with the output announced: at every
/// sample `output` announced exactly the ψ that `step` then returned (the contract a controller
/// relies on to start the inner loop before the command is known), ψ moves by h ψ̇, and runs
/// repeat to the bit.
fn output_announces_step<F: OutputAhead>(filter: &F, commands: &[Vec3]) -> Result<(), String> {
    conformance::filter(filter, commands, 1e-3, true).map_err(|v| v.to_string())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn every_filter_announces_the_output_it_steps(
        a in prop::array::uniform3(-2.0..2.0f64), w in 0.5..20.0f64, jump in -1.0..1.0f64,
    ) {
        // A sine with a step in it, so the filters move in every regime.
        let commands: Vec<Vec3> = (0..300)
            .map(|k| {
                let t = k as f64 * 1e-3;
                Vec3::from(a) * (w * t).sin() + Vec3::repeat(if k > 150 { jump } else { 0.0 })
            })
            .collect();
        let g = StageGains::PAPER;
        for scheme in [FilterScheme::Explicit, FilterScheme::Substeps(4), FilterScheme::Implicit] {
            let f = IntegralSlidingFilter::new(g, g, scheme).unwrap();
            prop_assert_eq!(output_announces_step(&f, &commands), Ok(()), "{:?}", scheme);
        }
        prop_assert_eq!(output_announces_step(&Levant::new(50.0, 4).unwrap(), &commands), Ok(()));
        prop_assert_eq!(output_announces_step(&FirstOrder::new(0.02).unwrap(), &commands), Ok(()));
    }
}

#[test]
fn proposals_refuse_inputs_that_are_not_finite_or_in_range() {
    let g = StageGains::PAPER;
    let cases = [
        // An infinite σ used to halve forever, pushing a change each time.
        (
            StageGains {
                sigma: f64::INFINITY,
                ..g
            },
            1.0,
            1e-4,
            0.1,
            "σ",
        ),
        (
            StageGains {
                kappa: f64::NAN,
                ..g
            },
            1.0,
            1e-4,
            0.1,
            "κ",
        ),
        (
            StageGains {
                mu: f64::NEG_INFINITY,
                ..g
            },
            1.0,
            1e-4,
            0.1,
            "μ_f",
        ),
        (g, -1.0, 1e-4, 0.1, "rate bound"),
        (g, f64::NAN, 1e-4, 0.1, "rate bound"),
        (g, 1.0, f64::NAN, 0.1, "radius"),
        (g, 1.0, 0.0, 0.1, "radius"),
        (g, 1.0, 1e-30, 0.1, "radius"),
        (g, 1.0, f64::INFINITY, 0.1, "radius"),
        (g, 1.0, 1e-4, -0.5, "margin"),
        (g, 1e308, 1e-20, 0.1, "proposed κ"),
    ];
    for (gains, bound, radius, margin, named) in cases {
        let e = propose_stage_gains(&gains, bound, radius, margin)
            .expect_err(&format!("{gains:?} {bound} {radius} {margin}"));
        assert_eq!(e.input, named, "{e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Whatever the finite starting gains, a proposal's ball is within the requested radius.
    #[test]
    fn a_proposal_brings_the_ball_within_the_radius(
        sigma in 0.0..10.0f64, kappa in -10.0..100.0f64, bound in 0.0..100.0f64,
        radius in prop_oneof![Just(1.1e-24), 1e-12..1.0f64], margin in 0.0..1.0f64,
    ) {
        let g = StageGains { sigma, kappa, ..StageGains::PAPER };
        let p = propose_stage_gains(&g, bound, radius, margin).unwrap();
        prop_assert!(ball_radius(&p.gains, bound) <= radius * (1.0 + 1e-9), "{:?}", p.gains);
    }
}
