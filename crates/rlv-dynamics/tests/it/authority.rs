//! The roll authority of the ailerons (Eq. (18)) and the roll moment of the paper's d_w
//! (Section 4.1): physical scalings, the reference condition, and errors instead of NaN.

use crate::common::{builder, plant};

use rlv_dynamics::state::paper_initial_state;
use rlv_dynamics::{idx, DynamicsError, Perturbations, RlvPlant, SpeedOfSound, State, Vehicle};

fn with_paper_d_w() -> RlvPlant {
    let mut p = plant();
    p.set_perturbations(Perturbations {
        d_w_amplitude: Perturbations::PAPER_D_W_AMPLITUDE,
        ..Perturbations::NONE
    })
    .unwrap();
    p
}

fn state(h: f64, v: f64, alpha_deg: f64) -> State {
    let mut x = State::zeros();
    x[idx::H] = h;
    x[idx::V] = v;
    x[idx::ALPHA] = alpha_deg.to_radians();
    x
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

/// Over the reentry envelope the authority is finite and positive, and uses the allocator's
/// aileron limit (the vehicle's, for a plant built with the defaults).
#[test]
fn authority_is_finite_and_positive_over_the_envelope() {
    let p = plant();
    let limit = Vehicle::winged_cone().unwrap().surface_limit;
    for (h, v, alpha_deg) in [
        (30_000.0, 2400.0, 5.0),
        (25_000.0, 1800.0, 10.0),
        (40_000.0, 3000.0, 2.0),
        (50_000.0, 3500.0, 15.0),
    ] {
        let a = p.roll_authority(&state(h, v, alpha_deg)).unwrap();
        assert!(
            a.authority.is_finite() && a.authority > 0.0,
            "h = {h}, v = {v}, α = {alpha_deg}°: {a:?}"
        );
        assert_eq!(a.aileron_limit, limit);
    }
}

/// The reference condition has no sideslip and no rotation: the state's β, rates and every
/// other component but h, V and α do not change the authority.
#[test]
fn only_altitude_speed_and_alpha_matter() {
    let p = plant();
    let x = paper_initial_state();
    let mut reference = State::zeros();
    for i in [idx::H, idx::V, idx::ALPHA] {
        reference[i] = x[i];
    }
    let mut rotating = x;
    rotating[idx::P] = 0.3;
    rotating[idx::R] = -0.2;
    let a = p.roll_authority(&reference).unwrap();
    assert_eq!(p.roll_authority(&x).unwrap(), a);
    assert_eq!(p.roll_authority(&rotating).unwrap(), a);
}

/// Eq. (18): L̄ = ½ρV² S b̄ C_l. At the same Mach number, speed and α (a constant speed of
/// sound), the authority is proportional to the density, so to q̄.
#[test]
fn authority_is_proportional_to_dynamic_pressure() {
    let p = builder()
        .speed_of_sound(SpeedOfSound::Constant(300.0))
        .build()
        .unwrap();
    let (low, high) = (state(25_000.0, 2400.0, 5.0), state(35_000.0, 2400.0, 5.0));
    let ratio =
        p.roll_authority(&low).unwrap().authority / p.roll_authority(&high).unwrap().authority;
    let rho = |x: &State| p.air_data(x[idx::H], x[idx::V]).unwrap().density;
    let expected = rho(&low) / rho(&high);
    assert!(rel(ratio, expected) < 1e-12, "{ratio} vs {expected}");
}

/// A wider aileron limit gives more authority.
#[test]
fn authority_grows_with_the_limit() {
    let x = paper_initial_state();
    let mut last = 0.0;
    for limit_deg in [5.0_f64, 10.0, 20.0] {
        let allocator = rlv_aero::allocation::Allocator {
            limits: [limit_deg.to_radians(); 3],
            ..*plant().allocator()
        };
        let p = builder().allocator(allocator).build().unwrap();
        let a = p.roll_authority(&x).unwrap();
        assert!(a.authority > last, "{limit_deg}°: {a:?} after {last}");
        last = a.authority;
    }
}

/// Section 4.1: I_xx d_w,1 = 10⁶ ft·lbf · (1 + sin(πt/100) + sin(πt/125)). It rises over the
/// first 50 s (both sines rise), so over 40 s its peak is at the last grid point.
#[test]
fn disturbance_peak_matches_the_formula() {
    let p = with_paper_d_w();
    let a = Perturbations::PAPER_D_W_AMPLITUDE;
    let formula = |t: f64| {
        a * (1.0
            + (std::f64::consts::PI * t / 100.0).sin()
            + (std::f64::consts::PI * t / 125.0).sin())
    };
    assert!(rel(p.paper_roll_disturbance(0.0).unwrap(), a) < 1e-15);
    for t in [3.0, 17.5, 40.0, 120.0] {
        let m = p.paper_roll_disturbance(t).unwrap();
        assert!(rel(m, formula(t)) < 1e-12, "t = {t}: {m} vs {}", formula(t));
    }
    let (duration, step) = (40.0, 0.01);
    let last = (duration / step) as usize as f64 * step;
    let peak = p.paper_roll_disturbance_peak(duration, step).unwrap();
    assert!(
        rel(peak, formula(last)) < 1e-12,
        "{peak} vs {}",
        formula(last)
    );
    assert!(peak > 2.0 * a, "{peak}");
}

/// Without d_w the disturbance is zero, and the authority does not depend on it.
#[test]
fn no_disturbance_gives_zero() {
    let (quiet, disturbed) = (plant(), with_paper_d_w());
    assert_eq!(quiet.paper_roll_disturbance_peak(40.0, 0.01).unwrap(), 0.0);
    let x = paper_initial_state();
    assert_eq!(
        quiet.roll_authority(&x).unwrap(),
        disturbed.roll_authority(&x).unwrap()
    );
}

/// Bad arguments and states are errors naming the quantity, never a NaN.
#[test]
fn bad_input_is_an_error() {
    let p = with_paper_d_w();
    for (duration, step, name) in [
        (f64::NAN, 0.01, "duration"),
        (-1.0, 0.01, "duration"),
        (f64::INFINITY, 0.01, "duration"),
        (40.0, 0.0, "step"),
        (40.0, -0.01, "step"),
        (40.0, f64::NAN, "step"),
        (1e9, 1.0, "duration / step"),
    ] {
        match p.paper_roll_disturbance_peak(duration, step) {
            Err(DynamicsError::Argument { name: n, .. }) => assert_eq!(n, name),
            other => panic!("duration {duration}, step {step}: {other:?}"),
        }
    }
    assert!(matches!(
        p.paper_roll_disturbance(f64::NAN),
        Err(DynamicsError::Argument { name: "t", .. })
    ));
    for (x, quantity) in [
        (state(f64::NAN, 2400.0, 5.0), "h"),
        (state(30_000.0, f64::INFINITY, 5.0), "V"),
        (state(30_000.0, 2400.0, f64::NAN), "alpha"),
    ] {
        match p.roll_authority(&x) {
            Err(DynamicsError::NonFinite { quantity: q, .. }) => assert_eq!(q, quantity),
            other => panic!("{quantity}: {other:?}"),
        }
    }
    assert!(matches!(
        p.roll_authority(&state(150_000.0, 2400.0, 5.0)),
        Err(DynamicsError::Atmosphere(_))
    ));
}
