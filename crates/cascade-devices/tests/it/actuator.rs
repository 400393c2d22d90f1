//! Actuator models against their analytic solutions, their limits and their parameter checks.

use cascade_devices::actuator::{Actuator, ActuatorState, Discrete, Dynamics, Limits, Step};
use cascade_devices::DeviceError;
use proptest::prelude::*;

fn discrete(dynamics: Dynamics, limits: Limits, dt: f64) -> Discrete {
    Actuator::new(dynamics, limits)
        .expect("valid actuator")
        .discretize(dt)
        .expect("valid dt")
}

fn first_order(w: f64) -> Dynamics {
    Dynamics::FirstOrder { bandwidth_radps: w }
}

fn second_order(w: f64, z: f64) -> Dynamics {
    Dynamics::SecondOrder {
        natural_radps: w,
        damping: z,
    }
}

/// |a − b| ≤ tol · max(|b|, floor).
fn close(a: f64, b: f64, tol: f64, floor: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(floor)
}

/// The mean of f over [a, b] by 5-point Gauss–Legendre on 16 sub-intervals.
fn gauss_mean(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let h = (b - a) / 16.0;
    let parts = (0..16).map(|i| gauss_mean_5(&f, a + i as f64 * h, a + (i + 1) as f64 * h));
    parts.sum::<f64>() / 16.0
}

/// The mean of f over [a, b] by 5-point Gauss–Legendre (exact to degree 9).
fn gauss_mean_5(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const NODES: [(f64, f64); 5] = [
        (0.0, 0.568_888_888_888_888_9),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    NODES.iter().map(|&(x, w)| w * f(m + h * x)).sum::<f64>() / 2.0
}

/// Without limits, a unit step gives 1 − e^{−ωt} at every step to 1e-12 relative, and each
/// held value is the analytic mean 1 − e^{−ωt₀}(1 − e^{−ω dt})/(ω dt) over its step.
#[test]
fn first_order_step_response_is_exact() {
    for &(w, dt, steps) in &[(30.0, 1e-3, 2000), (250.0, 1e-4, 5000), (5.0, 0.05, 200)] {
        let d = discrete(first_order(w), Limits::NONE, dt);
        let mut s = d.at_rest(0.0);
        for n in 0..steps {
            let t0 = n as f64 * dt;
            let step = d.step(&mut s, 1.0);
            let t1 = (n + 1) as f64 * dt;
            let x = -(-w * t1).exp_m1();
            assert!(
                close(s.position, x, 1e-12, 0.0),
                "ω {w} t {t1}: {} vs {x}",
                s.position
            );
            let mean = 1.0 + (-w * t0).exp() * (-w * dt).exp_m1() / (w * dt);
            assert!(
                close(step.held, mean, 1e-12, 0.0),
                "ω {w} t {t0}: held {}",
                step.held
            );
            assert!(!step.rate_limited && !step.at_position_limit);
            assert!(close(s.rate, w * (-w * t1).exp(), 1e-11, w * 1e-3));
        }
    }
}

/// x(t) and ẋ(t) of ẍ = ω²(1 − x) − 2ζωẋ from rest, for the three damping regimes.
fn second_order_unit_step(w: f64, z: f64, t: f64) -> (f64, f64) {
    if z < 1.0 {
        let e = (-z * w * t).exp();
        let wd = w * (1.0 - z * z).sqrt();
        let x = 1.0 - e * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
        (x, w / (1.0 - z * z).sqrt() * e * (wd * t).sin())
    } else if z == 1.0 {
        let e = (-w * t).exp();
        (1.0 - e * (1.0 + w * t), w * w * t * e)
    } else {
        // e^{−ζωt} cosh(rt) and e^{−ζωt} sinh(rt) from the two real exponentials (no overflow).
        let r = w * (z * z - 1.0).sqrt();
        let (slow, fast) = (((r - z * w) * t).exp(), ((-r - z * w) * t).exp());
        let (ec, es) = (0.5 * (slow + fast), 0.5 * (slow - fast));
        (1.0 - (ec + z * w / r * es), w * w / r * es)
    }
}

/// A unit step for ζ = 0.3, 0.7, 1, 2 matches the analytic response to 1e-10 in position,
/// rate (relative to ω) and held mean, both where the step matrices are Taylor series
/// (ω dt small) and where they are the closed forms.
#[test]
fn second_order_step_response_matches_the_analytic_formula() {
    let w = 40.0;
    for &z in &[0.3, 0.7, 1.0, 2.0] {
        for &(dt, steps) in &[(5e-4, 4000), (0.02, 100)] {
            let d = discrete(second_order(w, z), Limits::NONE, dt);
            let mut s = d.at_rest(0.0);
            for n in 0..steps {
                let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
                let step = d.step(&mut s, 1.0);
                let (x, v) = second_order_unit_step(w, z, t1);
                let mean = gauss_mean(|t| second_order_unit_step(w, z, t).0, t0, t1);
                let at = format!("ζ {z} dt {dt} t {t1}");
                assert!(
                    (s.position - x).abs() < 1e-10,
                    "{at}: x {} vs {x}",
                    s.position
                );
                assert!((s.rate - v).abs() < 1e-10 * w, "{at}: ẋ {} vs {v}", s.rate);
                assert!((step.held - mean).abs() < 1e-10, "{at}: held {}", step.held);
                assert!(!step.rate_limited && !step.at_position_limit);
            }
        }
    }
}

/// A large step with rate limit R ramps at exactly R until |c − x| = R/ω (t_s = 0.45025 s
/// here), then decays as c − (R/ω) e^{−ω(t − t_s)}; `rate_limited` is set on exactly the
/// steps that begin before t_s, and the held value is the exact mean on the others.
#[test]
fn first_order_rate_limit_ramps_then_decays() {
    let (w, r, c, dt) = (20.0, 2.0, 1.0005, 1e-3);
    let d = discrete(
        first_order(w),
        Limits {
            position: 5.0,
            rate: r,
        },
        dt,
    );
    let t_switch = (c - r / w) / r;
    let mut s = d.at_rest(0.0);
    let mut limited_steps = 0;
    for n in 0..1000 {
        let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
        let step = d.step(&mut s, c);
        let x = if t1 <= t_switch {
            r * t1
        } else {
            c - r / w * (-w * (t1 - t_switch)).exp()
        };
        assert!(
            (s.position - x).abs() < 1e-12,
            "t {t1}: {} vs {x}",
            s.position
        );
        assert_eq!(step.rate_limited, t0 < t_switch, "step at t {t0}");
        limited_steps += usize::from(step.rate_limited);
        if t0 > t_switch {
            let mean = c - r / w * (-w * (t0 - t_switch)).exp() * -(-w * dt).exp_m1() / (w * dt);
            assert!(
                (step.held - mean).abs() < 1e-12,
                "t {t0}: held {}",
                step.held
            );
        }
        assert!(s.rate <= r * (1.0 + 1e-15));
    }
    assert_eq!(limited_steps, 451);
}

/// With a rate limit, a second-order actuator's rate never exceeds R, nor its position
/// change R dt, the limit does act, and the actuator still settles on the command.
#[test]
fn second_order_rate_limit_bounds_the_rate() {
    for &z in &[0.2, 0.7, 1.0, 3.0] {
        let (r, dt) = (1.0, 1e-3);
        let d = discrete(
            second_order(60.0, z),
            Limits {
                position: 2.0,
                rate: r,
            },
            dt,
        );
        let mut s = d.at_rest(-0.3);
        let mut limited = 0;
        for _ in 0..5000 {
            let x0 = s.position;
            let step = d.step(&mut s, 0.8);
            assert!(s.rate.abs() <= r, "ζ {z}: ẋ = {}", s.rate);
            assert!((s.position - x0).abs() <= r * dt * (1.0 + 1e-12));
            limited += usize::from(step.rate_limited);
        }
        assert!(limited > 100, "ζ {z}: the limit acted on {limited} steps");
        assert!(
            (s.position - 0.8).abs() < 1e-9,
            "ζ {z}: settled at {}",
            s.position
        );
    }
}

/// A command beyond ±L ends at ±L exactly, never beyond, with `at_position_limit` set; a
/// second-order actuator that overshoots is stopped there with its rate zeroed.
#[test]
fn position_limit_holds() {
    let limits = Limits {
        position: 0.5,
        rate: f64::INFINITY,
    };
    let cases = [
        Dynamics::Ideal,
        first_order(50.0),
        second_order(50.0, 0.3),
        second_order(50.0, 1.0),
        second_order(50.0, 2.0),
    ];
    for dynamics in cases {
        for &command in &[2.0, -2.0, f64::INFINITY, f64::NEG_INFINITY] {
            let d = discrete(dynamics, limits, 1e-3);
            let mut s = d.at_rest(0.0);
            let mut last = None;
            for _ in 0..3000 {
                let step = d.step(&mut s, command);
                assert!(s.position.abs() <= 0.5, "{dynamics:?}: x = {}", s.position);
                assert!(step.held.abs() <= 0.5, "{dynamics:?}: held = {}", step.held);
                assert_eq!(step.at_position_limit, s.position.abs() == 0.5);
                last = Some(step);
            }
            assert_eq!(s.position, 0.5_f64.copysign(command), "{dynamics:?}");
            assert!(last.is_some_and(|step: Step| step.at_position_limit));
            assert_eq!(s.rate, 0.0, "{dynamics:?}");
        }
    }
    // The underdamped actuator reaches the stop while the linear response would still rise.
    let d = discrete(second_order(50.0, 0.3), limits, 1e-3);
    let mut s = d.at_rest(0.0);
    let first = (1..).find(|_| d.step(&mut s, 2.0).at_position_limit);
    assert!(
        first.is_some_and(|n| n < 60),
        "reached the stop at step {first:?}"
    );
}

/// Without limits, first-order and non-oscillating second-order actuators end exactly on the
/// command with zero rate (the stalled exponential approach settles), and no earlier than
/// the analytic response comes within 1e-12 of it.
#[test]
fn exponential_approach_settles_on_the_command() {
    for dynamics in [
        first_order(50.0),
        second_order(50.0, 1.0),
        second_order(50.0, 4.0),
    ] {
        for &(c, dt) in &[(0.37, 1e-3), (-2.5, 1e-4), (1e3, 1e-3)] {
            let d = discrete(dynamics, Limits::NONE, dt);
            let mut s = d.at_rest(0.0);
            let settled = (1..200_000).find(|_| {
                d.step(&mut s, c);
                s.position == c
            });
            let n = settled.unwrap_or_else(|| panic!("{dynamics:?} c {c}: x = {}", s.position));
            assert_eq!(s.rate, 0.0, "{dynamics:?} c {c}");
            let t = n as f64 * dt;
            let (x, _) = match dynamics {
                Dynamics::SecondOrder { damping, .. } => second_order_unit_step(50.0, damping, t),
                _ => (-(-50.0 * t).exp_m1(), 0.0),
            };
            assert!(
                (1.0 - x) < 1e-12,
                "{dynamics:?} c {c}: settled at t {t}, 1 − x = {}",
                1.0 - x
            );
            // It stays there.
            for _ in 0..100 {
                d.step(&mut s, c);
                assert_eq!((s.position, s.rate), (c, 0.0));
            }
        }
    }
}

/// The pure rate limiter moves by R dt per step until it reaches the command, with the
/// trapezoid held value; without a rate limit it follows the command at once.
#[test]
fn ideal_actuator_is_a_clamp_and_a_rate_limiter() {
    let d = discrete(
        Dynamics::Ideal,
        Limits {
            position: 1.0,
            rate: 10.0,
        },
        0.01,
    );
    let mut s = d.at_rest(0.0);
    for n in 1..=10 {
        let step = d.step(&mut s, 0.95);
        let x = (0.1 * n as f64).min(0.95);
        assert!((s.position - x).abs() < 1e-14, "step {n}: {}", s.position);
        assert_eq!(step.rate_limited, n < 10);
        let x0 = (0.1 * (n - 1) as f64).min(0.95);
        assert!((step.held - 0.5 * (x0 + x)).abs() < 1e-14);
    }
    let d = discrete(Dynamics::Ideal, Limits::NONE, 0.01);
    let mut s = d.at_rest(0.0);
    let step = d.step(&mut s, 7.0);
    assert_eq!(
        (s.position, step.held, step.rate_limited),
        (7.0, 7.0, false)
    );
}

/// A NaN command does not panic and gives a NaN position, which a first- or second-order state
/// keeps; `at_rest` starts afresh.
#[test]
fn nan_command_gives_nan_position() {
    let limits = Limits {
        position: 1.0,
        rate: 3.0,
    };
    for dynamics in [Dynamics::Ideal, first_order(20.0), second_order(20.0, 0.5)] {
        for limits in [limits, Limits::NONE] {
            let d = discrete(dynamics, limits, 1e-3);
            let mut s = d.at_rest(0.2);
            let step = d.step(&mut s, f64::NAN);
            assert!(
                s.position.is_nan() && step.held.is_nan(),
                "{dynamics:?} {limits:?}"
            );
            assert!(!step.at_position_limit);
            d.step(&mut s, 0.5);
            if dynamics != Dynamics::Ideal {
                assert!(s.position.is_nan(), "NaN state persists");
            }
            s = d.at_rest(0.2);
            d.step(&mut s, 0.5);
            assert!(s.position.is_finite());
        }
    }
}

/// `at_rest` clamps to the limit and has zero rate.
#[test]
fn at_rest_clamps() {
    let d = discrete(
        first_order(5.0),
        Limits {
            position: 0.4,
            rate: 1.0,
        },
        1e-3,
    );
    assert_eq!(
        d.at_rest(3.0),
        ActuatorState {
            position: 0.4,
            rate: 0.0
        }
    );
    assert_eq!(d.at_rest(-3.0).position, -0.4);
    assert_eq!(d.dt(), 1e-3);
}

/// Each invalid parameter is an error that names it.
#[test]
fn invalid_parameters_are_named() {
    let ok = Limits {
        position: 1.0,
        rate: 1.0,
    };
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let cases: Vec<(Dynamics, Limits, &str)> = vec![
        (first_order(nan), ok, "bandwidth"),
        (first_order(-1.0), ok, "bandwidth"),
        (first_order(0.0), ok, "bandwidth"),
        (first_order(inf), ok, "bandwidth"),
        (second_order(0.0, 0.5), ok, "natural frequency"),
        (second_order(nan, 0.5), ok, "natural frequency"),
        (second_order(-3.0, 0.5), ok, "natural frequency"),
        (second_order(inf, 0.5), ok, "natural frequency"),
        (second_order(10.0, 0.0), ok, "damping"),
        (second_order(10.0, -0.5), ok, "damping"),
        (second_order(10.0, nan), ok, "damping"),
        (second_order(10.0, inf), ok, "damping"),
        (
            Dynamics::Ideal,
            Limits {
                position: -1.0,
                rate: 1.0,
            },
            "position limit",
        ),
        (
            Dynamics::Ideal,
            Limits {
                position: nan,
                rate: 1.0,
            },
            "position limit",
        ),
        (
            Dynamics::Ideal,
            Limits {
                position: -inf,
                rate: 1.0,
            },
            "position limit",
        ),
        (
            Dynamics::Ideal,
            Limits {
                position: 1.0,
                rate: 0.0,
            },
            "rate limit",
        ),
        (
            Dynamics::Ideal,
            Limits {
                position: 1.0,
                rate: -2.0,
            },
            "rate limit",
        ),
        (
            Dynamics::Ideal,
            Limits {
                position: 1.0,
                rate: nan,
            },
            "rate limit",
        ),
    ];
    for (dynamics, limits, name) in cases {
        let err = Actuator::new(dynamics, limits).expect_err(name);
        assert_named(&err, name);
    }
    let a = Actuator::new(first_order(10.0), ok).unwrap();
    for dt in [0.0, -1e-3, nan, inf, -inf] {
        assert_named(&a.discretize(dt).expect_err("dt"), "dt");
    }
    // A natural frequency whose square overflows cannot be discretized.
    let a = Actuator::new(second_order(1e200, 0.5), ok).unwrap();
    assert_named(&a.discretize(1e-3).expect_err("ω²"), "natural frequency");
    // Zero position limit and infinite limits are valid.
    Actuator::new(
        Dynamics::Ideal,
        Limits {
            position: 0.0,
            rate: inf,
        },
    )
    .unwrap();
}

fn assert_named(err: &DeviceError, expected: &str) {
    let DeviceError::Parameter { name, .. } = err else {
        panic!("unexpected error {err:?}");
    };
    assert_eq!(name, expected);
    assert!(err.to_string().starts_with(expected), "{err}");
}

fn dynamics_strategy() -> impl Strategy<Value = Dynamics> {
    prop_oneof![
        Just(Dynamics::Ideal),
        (1.0..500.0_f64).prop_map(first_order),
        (1.0..500.0_f64, 0.05..5.0_f64).prop_map(|(w, z)| second_order(w, z)),
    ]
}

fn limit_strategy(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![3 => range, 1 => Just(f64::INFINITY)]
}

fn run(d: &Discrete, commands: &[f64]) -> Vec<(ActuatorState, Step)> {
    let mut s = d.at_rest(0.0);
    commands
        .iter()
        .map(|&c| (d.step(&mut s, c), s))
        .map(|(step, s)| (s, step))
        .collect()
}

proptest! {
    /// Position within ±L, |Δx| ≤ R dt per step, second-order rate within ±R, everything
    /// finite, and the same bits from the same inputs.
    #[test]
    fn limits_hold_and_runs_repeat(
        dynamics in dynamics_strategy(),
        position in limit_strategy(0.01..2.0),
        rate in limit_strategy(0.1..100.0),
        dt in 1e-4..1e-2_f64,
        commands in prop::collection::vec(-3.0..3.0_f64, 1..200),
    ) {
        let d = discrete(dynamics, Limits { position, rate }, dt);
        let first = run(&d, &commands);
        let mut x0 = 0.0;
        for (s, step) in &first {
            prop_assert!(s.position.abs() <= position, "x = {}", s.position);
            let dx = (s.position - x0).abs();
            prop_assert!(dx <= rate * dt * (1.0 + 1e-9) + 1e-13, "Δx = {dx} > R dt");
            prop_assert!(s.position.is_finite() && s.rate.is_finite() && step.held.is_finite());
            if let Dynamics::SecondOrder { .. } = dynamics {
                prop_assert!(s.rate.abs() <= rate, "ẋ = {}", s.rate);
            }
            x0 = s.position;
        }
        let second = run(&d, &commands);
        let bits = |v: &[(ActuatorState, Step)]| -> Vec<[u64; 3]> {
            v.iter()
                .map(|(s, st)| [s.position.to_bits(), s.rate.to_bits(), st.held.to_bits()])
                .collect()
        };
        prop_assert_eq!(bits(&first), bits(&second));
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

proptest! {
    /// Over wide, log-spread parameters (ω dt from 1e-6 to 1e6, ζ from 1e-3 to 1e3), finite
    /// commands give finite states and held values within the limits.
    #[test]
    fn wide_parameters_stay_finite(
        w in log_uniform(1e-2, 1e4),
        z in log_uniform(1e-3, 1e3),
        order in 0..3_u8,
        position in log_uniform(1e-3, 1e3),
        rate in log_uniform(1e-3, 1e6),
        dt in log_uniform(1e-4, 1e2),
        commands in prop::collection::vec(-1e4..1e4_f64, 1..50),
    ) {
        let dynamics = match order {
            0 => Dynamics::Ideal,
            1 => first_order(w),
            _ => second_order(w, z),
        };
        let d = discrete(dynamics, Limits { position, rate }, dt);
        let mut x0 = 0.0;
        for (s, step) in run(&d, &commands) {
            prop_assert!(s.position.is_finite() && s.rate.is_finite() && step.held.is_finite());
            prop_assert!(s.position.abs() <= position);
            prop_assert!((s.position - x0).abs() <= rate * dt * (1.0 + 1e-9) + 1e-12 * position);
            x0 = s.position;
        }
    }
}
