//! The exact discretization of the actuators' linear dynamics over one step: the first-order
//! mean decay and the second-order step matrices, with the series that keep them accurate at
//! small steps.

/// Largest ω dt (1 + 2ζ) at which the second-order matrices are summed as a Taylor series.
pub(super) const TAYLOR_MAX: f64 = 1.0;
/// Terms of that Taylor series: the first omitted is below 1/25! ≈ 6e-26 of the identity.
pub(super) const TAYLOR_TERMS: u32 = 24;
/// Largest |q dt²| at which cosh(√q dt) and sinh(√q dt)/√q are summed as series (near ζ = 1).
pub(super) const NEAR_CRITICAL_MAX: f64 = 1.0;
/// Terms of those series: the first omitted is below 1/26! ≈ 2.5e-27.
pub(super) const NEAR_CRITICAL_TERMS: u32 = 12;

/// (1 − e^{−a})/a, the mean of e^{−ω t} over a step with a = ω dt, accurate for small a.
pub(super) fn mean_decay(a: f64) -> f64 {
    if a < 1e-8 {
        1.0 - 0.5 * a
    } else {
        -(-a).exp_m1() / a
    }
}

/// The exact discretization of a second-order actuator over a step (error coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SecondOrder {
    /// Φ = e^{A dt}, row-major: [Φ₁₁, Φ₁₂, Φ₂₁, Φ₂₂].
    pub(super) phi: [f64; 4],
    /// The first row of Ψ = A⁻¹(Φ − I)/dt: [Ψ₁₁, Ψ₁₂].
    pub(super) psi: [f64; 2],
}

/// Φ and the first row of Ψ for ω, ζ and dt.
pub(super) fn second_order(w: f64, z: f64, dt: f64) -> SecondOrder {
    if w * dt * (1.0 + 2.0 * z) <= TAYLOR_MAX {
        second_order_taylor(w, z, dt)
    } else {
        second_order_closed(w, z, dt)
    }
}

/// Φ and Ψ as Taylor series of M = A dt in the scaled state (x − c, ẋ/ω), where ‖M‖∞ =
/// ω dt (1 + 2ζ) ≤ 1: Φ = Σ Mᵏ/k!, Ψ = Σ Mᵏ/(k + 1)!.
pub(super) fn second_order_taylor(w: f64, z: f64, dt: f64) -> SecondOrder {
    let a = w * dt;
    let m = [0.0, a, -a, -2.0 * z * a];
    let mut term = [1.0, 0.0, 0.0, 1.0];
    // Φ − I and Ψ, accumulated separately so that the small terms keep their digits.
    let mut phi_m1 = [0.0; 4];
    let mut psi = [1.0, 0.0, 0.0, 1.0];
    for k in 1..=TAYLOR_TERMS {
        let kf = f64::from(k);
        term = [
            (term[0] * m[0] + term[1] * m[2]) / kf,
            (term[0] * m[1] + term[1] * m[3]) / kf,
            (term[2] * m[0] + term[3] * m[2]) / kf,
            (term[2] * m[1] + term[3] * m[3]) / kf,
        ];
        for i in 0..4 {
            phi_m1[i] += term[i];
            psi[i] += term[i] / (kf + 1.0);
        }
    }
    SecondOrder {
        phi: [
            1.0 + phi_m1[0],
            phi_m1[1] / w,
            phi_m1[2] * w,
            1.0 + phi_m1[3],
        ],
        psi: [psi[0], psi[1] / w],
    }
}

/// Φ = e^{σ dt}(C I + S N) with σ = −ζω, N = A − σI, N² = q I, q = ω²(ζ² − 1),
/// C = cosh(√q dt) and S = sinh(√q dt)/√q (cos and sin for q < 0, series near q = 0);
/// then ∫₀^dt x = (1 − Φ₁₁)/ω² per unit initial error rate and Ψ₁₁ = (Φ₁₂ + 2ζω dt Ψ₁₂)/dt.
pub(super) fn second_order_closed(w: f64, z: f64, dt: f64) -> SecondOrder {
    let sigma = -z * w;
    // (ζ − 1)(ζ + 1) rather than ζ² − 1: exact near ζ = 1, no overflow for a large ζ.
    let q_unit = (z - 1.0) * (z + 1.0);
    let q = w * w * q_unit;
    let qh2 = (w * dt) * (w * dt) * q_unit;
    let (ec, es) = if qh2.abs() <= NEAR_CRITICAL_MAX {
        let (c, s) = cosh_sinhc(qh2);
        let e = (sigma * dt).exp();
        (e * c, e * s * dt)
    } else if q < 0.0 {
        let rho = (-q).sqrt();
        let e = (sigma * dt).exp();
        (e * (rho * dt).cos(), e * (rho * dt).sin() / rho)
    } else {
        let r = w * (z - 1.0).sqrt() * (z + 1.0).sqrt();
        // λ₊ = σ + r = −ω²/(ζω + r), written without the cancellation of σ + r.
        let fast = ((sigma - r) * dt).exp();
        let slow = (-w / (z + r / w) * dt).exp();
        (0.5 * (slow + fast), 0.5 * (slow - fast) / r)
    };
    let phi11 = ec + z * w * es;
    let integral = (1.0 - phi11) / (w * w);
    SecondOrder {
        phi: [phi11, es, -w * w * es, ec - z * w * es],
        psi: [(es + 2.0 * z * w * integral) / dt, integral / dt],
    }
}

/// cosh(√u) and sinh(√u)/√u as series in u (for any sign of u; |u| ≤ 1 here).
pub(super) fn cosh_sinhc(u: f64) -> (f64, f64) {
    let (mut c, mut s) = (1.0, 1.0);
    let (mut tc, mut ts) = (1.0, 1.0);
    for k in 1..=NEAR_CRITICAL_TERMS {
        let kf = f64::from(k);
        tc *= u / ((2.0 * kf - 1.0) * (2.0 * kf));
        ts *= u / ((2.0 * kf) * (2.0 * kf + 1.0));
        c += tc;
        s += ts;
    }
    (c, s)
}
