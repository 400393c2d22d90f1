//! The conventional SMC designed by the reaching condition of Shtessel, Hall & Jackson (2000):
//! the design's inequalities for every valid specification, its errors, and the boundary-layer
//! bound on the double integrator.

use cascade_core::{NoObserver, Reference, Unshared, Vec3};
use cascade_sim::testing::{CascadeState, CommandFn, DoubleIntegrator, Trace};
use cascade_sim::{ClosedLoop, Simulation, Timing};
use proptest::prelude::*;
use sm_filters::FirstOrder;
use st_control::{ControlError, ConventionalSmc, SmcDesignSpec, SmcLoopGains};

const H: f64 = 1e-3;
const D_OMEGA: Vec3 = Vec3::new(0.02, -0.012, 0.005);
const D_W: Vec3 = Vec3::new(0.5, -0.3, 0.2);
/// Component bounds of the disturbances above (|d_i| ≤ d̄, with room).
const BOUND_OMEGA: f64 = 0.025;
const BOUND_W: f64 = 0.6;

fn spec(bound: f64, eta: f64, bandwidth: f64, layer_margin: f64) -> SmcDesignSpec {
    SmcDesignSpec {
        bound,
        eta,
        bandwidth,
        sample_time: H,
        layer_margin,
    }
}

proptest! {
    /// For every valid specification: ρ ≥ d̄ + η, K = the bandwidth, h(K + ρ/φ) ≤ c (and equal
    /// to it), the audit holds, and the layer bound lies inside the layer.
    #[test]
    fn designed_gains_meet_the_reaching_and_layer_conditions(
        bound in 0.0..100.0f64,
        eta in 1e-4..10.0f64,
        h in 1e-5..0.1f64,
        margin in 1e-3..=1.0f64,
        kh_fraction in 1e-4..0.999f64,
    ) {
        let bandwidth = kh_fraction * margin / h;
        let s = SmcDesignSpec { bound, eta, bandwidth, sample_time: h, layer_margin: margin };
        let g = SmcLoopGains::designed(&s).unwrap();
        prop_assert!(g.rho >= bound + eta, "ρ = {} < d̄ + η = {}", g.rho, bound + eta);
        prop_assert_eq!(g.k, bandwidth);
        let layer = h * (g.k + g.rho / g.phi);
        prop_assert!(layer <= margin, "h(K + ρ/φ) = {} > {}", layer, margin);
        prop_assert!(layer >= margin * (1.0 - 1e-9), "h(K + ρ/φ) = {} < {}", layer, margin);
        let audit = g.audit(bound, h);
        prop_assert!(audit.holds(), "{}", audit);
        prop_assert!(g.layer_bound(bound) < g.phi);
        // The gains run: ConventionalSmc accepts them.
        prop_assert!(ConventionalSmc::new(g, g, FirstOrder::new(0.01).unwrap()).is_ok());
    }

    /// A disturbance bound above the design's ρ fails the reaching condition of the audit.
    #[test]
    fn audit_fails_for_a_bound_above_rho(
        bound in 0.0..10.0f64,
        eta in 1e-3..1.0f64,
        excess in 1e-6..1.0f64,
    ) {
        // c = 1 exactly: the layer condition holds with equality up to rounding.
        let g = SmcLoopGains::designed(&spec(bound, eta, 2.0, 1.0)).unwrap();
        let audit = g.audit(g.rho + excess, H);
        prop_assert!(!audit.holds());
        let failing: Vec<_> = audit.failures().map(|c| c.lhs_name.clone()).collect();
        prop_assert_eq!(failing, vec!["ρ".to_owned()]);
    }
}

/// Kh close to c: ρ/φ is a small part of K + ρ/φ, and rounding φ up by single ulps did not
/// bring h(K + ρ/φ) down to c (a case the property test above found).
#[test]
fn the_layer_condition_holds_in_floating_point_when_kh_is_close_to_c() {
    let (h, margin, kh_fraction) = (0.06387122167001365, 0.7606081562118507, 0.9988642985691952);
    let bandwidth = kh_fraction * margin / h;
    let s = SmcDesignSpec {
        bound: 0.0,
        eta: 1e-4,
        bandwidth,
        sample_time: h,
        layer_margin: margin,
    };
    let g = SmcLoopGains::designed(&s).unwrap();
    let layer = h * (g.k + g.rho / g.phi);
    assert!(layer <= margin, "h(K + ρ/φ) = {layer} > {margin}");
    assert!(
        layer >= margin * (1.0 - 1e-9),
        "h(K + ρ/φ) = {layer} < {margin}"
    );
    assert!(g.audit(0.0, h).holds());
}

/// Each invalid field gives an error that names it.
#[test]
fn invalid_specifications_are_errors_that_name_the_field() {
    let ok = spec(1.0, 0.1, 10.0, 0.5);
    let cases: [(&str, SmcDesignSpec); 12] = [
        ("bound", SmcDesignSpec { bound: -0.1, ..ok }),
        (
            "bound",
            SmcDesignSpec {
                bound: f64::NAN,
                ..ok
            },
        ),
        (
            "bound",
            SmcDesignSpec {
                bound: f64::INFINITY,
                ..ok
            },
        ),
        ("eta", SmcDesignSpec { eta: 0.0, ..ok }),
        (
            "eta",
            SmcDesignSpec {
                eta: f64::NAN,
                ..ok
            },
        ),
        (
            "bandwidth",
            SmcDesignSpec {
                bandwidth: 0.0,
                ..ok
            },
        ),
        (
            "sample_time",
            SmcDesignSpec {
                sample_time: -1e-3,
                ..ok
            },
        ),
        (
            "sample_time",
            SmcDesignSpec {
                sample_time: f64::INFINITY,
                ..ok
            },
        ),
        (
            "layer_margin",
            SmcDesignSpec {
                layer_margin: 0.0,
                ..ok
            },
        ),
        (
            "layer_margin",
            SmcDesignSpec {
                layer_margin: 1.5,
                ..ok
            },
        ),
        // K h = 0.5 is not below c = 0.5, and K h = 2 is not below 1.
        (
            "bandwidth × sample_time",
            SmcDesignSpec {
                bandwidth: 500.0,
                ..ok
            },
        ),
        (
            "bandwidth × sample_time",
            SmcDesignSpec {
                bandwidth: 2000.0,
                layer_margin: 1.0,
                ..ok
            },
        ),
    ];
    for (field, s) in cases {
        match SmcLoopGains::designed(&s) {
            Err(e @ ControlError::Gain { .. }) => {
                assert!(e.to_string().contains(field), "{field}: {e}")
            }
            other => panic!("{field}: {s:?} gave {other:?}"),
        }
    }
    // Finite inputs whose ρ overflows are reported too.
    let huge = SmcDesignSpec {
        bound: f64::MAX,
        eta: f64::MAX,
        ..ok
    };
    assert!(SmcLoopGains::designed(&huge).is_err());
}

/// The design's values on one specification, by hand: ρ = 0.6 + 0.2, φ = 0.8 h/(0.5 − 20 h),
/// layer bound φ d̄/(ρ + Kφ).
#[test]
fn designed_values_by_hand() {
    let g = SmcLoopGains::designed(&spec(0.6, 0.2, 20.0, 0.5)).unwrap();
    assert!((g.rho - 0.8).abs() < 1e-15);
    let phi = 0.8e-3 / 0.48;
    assert!((g.phi - phi).abs() < 1e-15 * phi);
    let bound = phi * 0.6 / (0.8 + 20.0 * phi);
    assert!((g.layer_bound(0.6) - bound).abs() < 1e-15);
    // Equivalently d̄/(K + ρ/φ) = d̄ h / c.
    assert!((g.layer_bound(0.6) - 0.6 * H / 0.5).abs() < 1e-15);
}

/// The project's hand-set SMC gains of the closed-loop tests fail the reaching condition for
/// the inner disturbance of the conformance suite (|d_w1| ≤ 0.7 > ρ_w = 0.5).
#[test]
fn hand_set_inner_gains_fail_the_reaching_condition() {
    let hand = SmcLoopGains {
        k: 20.0,
        rho: 0.5,
        phi: 0.05,
    };
    let audit = hand.audit(0.7, H);
    let failing: Vec<_> = audit.failures().map(|c| c.lhs_name.as_str()).collect();
    assert_eq!(failing, ["ρ"], "{audit}");
}

/// The cascade designed loop by loop: the inner loop for d̄_w; the outer for d̄_Ω plus the
/// inner loop's residual. The outer layer is given a ten times smaller margin than the inner
/// one, so that its in-layer bandwidth c/h (50 rad/s) stays below the filter's 1/τ (200 rad/s)
/// and the inner loop's (500 rad/s): the time-scale separation of [28].
fn designed_cascade() -> (SmcLoopGains, SmcLoopGains, f64) {
    let inner = SmcLoopGains::designed(&spec(BOUND_W, 0.2, 20.0, 0.5)).unwrap();
    let outer_bound = BOUND_OMEGA + inner.layer_bound(BOUND_W);
    let outer = SmcLoopGains::designed(&spec(outer_bound, 0.05, 2.0, 0.05)).unwrap();
    (outer, inner, outer_bound)
}

/// On the double integrator with constant disturbances within the bounds, sampled at 1 ms,
/// the designed SMC keeps |σ_w| and |σ_Ω| within their layer bounds after the transient, at
/// the analytic steady values σ_w = d_w/(K_w + ρ_w/φ_w) and σ_Ω = (d_Ω + σ_w)/(K_Ω + ρ_Ω/φ_Ω).
#[test]
fn designed_smc_keeps_sigma_within_the_layer_bound() {
    let (outer, inner, outer_bound) = designed_cascade();
    assert!(outer.audit(outer_bound, H).holds());
    assert!(inner.audit(BOUND_W, H).holds());
    let smc = ConventionalSmc::new(outer, inner, FirstOrder::new(0.005).unwrap()).unwrap();
    let parts = ClosedLoop {
        plant: Unshared(DoubleIntegrator {
            disturbance: |_| (D_OMEGA, D_W),
        }),
        observer: NoObserver,
        controller: &smc,
        commands: CommandFn(|_| Reference {
            omega_d: Vec3::new(0.1, -0.05, 0.2),
            omega_d_dot: Vec3::zeros(),
        }),
    };
    let timing = Timing {
        sample_time: H,
        substeps: 1,
        duration: 6.0,
    };
    let x0 = CascadeState {
        omega: Vec3::new(0.3, -0.1, -0.1),
        w: Vec3::zeros(),
    };
    let mut trace = Trace::default();
    let outcome = Simulation::builder(parts, timing, x0).run(&mut trace);
    assert!(outcome.stop.is_none(), "{:?}", outcome.stop);
    let (bound_w, bound_omega) = (inner.layer_bound(BOUND_W), outer.layer_bound(outer_bound));
    let gain = |g: &SmcLoopGains| g.k + g.rho / g.phi;
    let sigma_w_ss = D_W / gain(&inner);
    let sigma_omega_ss = (D_OMEGA + sigma_w_ss) / gain(&outer);
    let mut settled = 0;
    for r in trace.records.iter().filter(|r| r.t >= 4.0) {
        let sigma_w = r.sample.w - r.control.rate_reference;
        let sigma_omega = r.sample.omega - r.reference.omega_d;
        for i in 0..3 {
            assert!(
                sigma_w[i].abs() <= bound_w,
                "t = {}: |σ_w{i}| = {:e} > {bound_w:e}",
                r.t,
                sigma_w[i].abs()
            );
            assert!(
                sigma_omega[i].abs() <= bound_omega,
                "t = {}: |σ_Ω{i}| = {:e} > {bound_omega:e}",
                r.t,
                sigma_omega[i].abs()
            );
        }
        settled += 1;
        if r.t >= 5.9 {
            assert!(
                (sigma_w - sigma_w_ss).norm() < 1e-2 * sigma_w_ss.norm(),
                "σ_w = {sigma_w} vs {sigma_w_ss}"
            );
            assert!(
                (sigma_omega - sigma_omega_ss).norm() < 2e-2 * sigma_omega_ss.norm(),
                "σ_Ω = {sigma_omega} vs {sigma_omega_ss}"
            );
        }
    }
    assert!(settled > 1900, "{settled} samples checked");
}
