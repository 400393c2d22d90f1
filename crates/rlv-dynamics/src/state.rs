//! The 18-element state vector and its valid domain.

use nalgebra::SVector;

use crate::DynamicsError;

/// The plant state: `[h, lat, lon, v, χ, γ, α, β, μ, p, q, r, η₁, η₂, η₃, η̇₁, η̇₂, η̇₃]`.
///
/// SI and radians: h in m above the reference sphere, latitude and longitude in rad, v in m/s,
/// heading χ (from north, clockwise), flight-path angle γ, angle of attack α, sideslip β and
/// bank μ in rad, body rates p, q, r in rad/s, modal coordinates η in their own units and η̇ per s.
pub type State = SVector<f64, 18>;

/// Index of each state component.
pub mod idx {
    /// Altitude h, m.
    pub const H: usize = 0;
    /// Latitude, rad.
    pub const LAT: usize = 1;
    /// Longitude, rad.
    pub const LON: usize = 2;
    /// Speed v, m/s.
    pub const V: usize = 3;
    /// Heading χ, rad.
    pub const CHI: usize = 4;
    /// Flight-path angle γ, rad.
    pub const GAMMA: usize = 5;
    /// Angle of attack α, rad.
    pub const ALPHA: usize = 6;
    /// Sideslip β, rad.
    pub const BETA: usize = 7;
    /// Bank μ, rad.
    pub const MU: usize = 8;
    /// Roll rate p, rad/s.
    pub const P: usize = 9;
    /// Pitch rate q, rad/s.
    pub const Q: usize = 10;
    /// Yaw rate r, rad/s.
    pub const R: usize = 11;
    /// First of the three modal coordinates η₁, η₂, η₃.
    pub const ETA: usize = 12;
    /// First of the three modal rates η̇₁, η̇₂, η̇₃.
    pub const ETA_DOT: usize = 15;
}

/// State component names, in order, for errors and logs.
pub const NAMES: [&str; 18] = [
    "h",
    "latitude",
    "longitude",
    "v",
    "chi",
    "gamma",
    "alpha",
    "beta",
    "mu",
    "p",
    "q",
    "r",
    "eta1",
    "eta2",
    "eta3",
    "eta1_dot",
    "eta2_dot",
    "eta3_dot",
];

/// How close to a singular angle the model still evaluates (|β|, |γ|, |latitude| < 90° − margin).
pub const SINGULARITY_MARGIN: f64 = 1.0 * core::f64::consts::PI / 180.0;

/// Checks that every component is finite and the state is inside the model's domain
/// (including |α| < 90°: beyond it the vehicle tumbles and no aerodynamic data applies).
///
/// The model's equations divide by cos β (Eqs. (12), (14), (23)), cos γ (Eq. (7)), cos(lat)
/// (Eq. (4)) and v (Eqs. (7), (8), (12)–(14)); each has to stay away from zero.
pub fn check(x: &State) -> Result<(), DynamicsError> {
    // The common case in one pass of plain arithmetic: v·0 is ±0 for every finite v and NaN
    // otherwise, so the sum is zero exactly when every value is finite. Anything else goes to
    // the checks below, which name what is wrong.
    let lim = core::f64::consts::FRAC_PI_2 - SINGULARITY_MARGIN;
    let zero: f64 = x.iter().fold(0.0, |s, v| s + v * 0.0);
    if zero == 0.0
        && x[idx::BETA].abs() < lim
        && x[idx::GAMMA].abs() < lim
        && x[idx::LAT].abs() < lim
        && x[idx::ALPHA].abs() < core::f64::consts::FRAC_PI_2
        && x[idx::V] > 1.0
    {
        return Ok(());
    }
    named(x)
}

/// [`check`]'s slow path: the first thing wrong with `x`, by name.
#[cold]
fn named(x: &State) -> Result<(), DynamicsError> {
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(DynamicsError::NonFinite {
            quantity: NAMES[i],
            value: x[i],
        });
    }
    let lim = core::f64::consts::FRAC_PI_2 - SINGULARITY_MARGIN;
    for (i, why) in [
        (idx::BETA, "Eqs. (12), (14) and G_Ω (23) divide by cos β"),
        (idx::GAMMA, "Eq. (7) divides by cos γ"),
        (idx::LAT, "Eq. (4) divides by cos(latitude)"),
    ] {
        if x[i].abs() >= lim {
            return Err(DynamicsError::Singular {
                quantity: NAMES[i],
                value_deg: x[i].to_degrees(),
                limit_deg: lim.to_degrees(),
                why,
            });
        }
    }
    if x[idx::ALPHA].abs() >= core::f64::consts::FRAC_PI_2 {
        return Err(DynamicsError::Domain {
            quantity: "alpha",
            value: x[idx::ALPHA],
            hint: "|α| must stay below 90°: the vehicle is tumbling and the aerodynamic model has no meaning there",
        });
    }
    if x[idx::V] <= 1.0 {
        return Err(DynamicsError::Domain {
            quantity: "v",
            value: x[idx::V],
            hint: "speed must stay above 1 m/s: the angle rates divide by v",
        });
    }
    Ok(())
}

/// The reference initial state (`vehicle-data.md` §5 with the paper's α₀, β₀, μ₀):
/// h = 30 km, v = 2400 m/s, γ = −1°, χ = 0, latitude = longitude = 0, α = 5.62°,
/// β = 28.65°, μ = −5.46°, p = q = r = 0, η = η̇ = 0.
pub fn paper_initial_state() -> State {
    let mut x = State::zeros();
    x[idx::H] = 30_000.0;
    x[idx::V] = 2400.0;
    x[idx::GAMMA] = (-1.0f64).to_radians();
    x[idx::ALPHA] = 5.62f64.to_radians();
    x[idx::BETA] = 28.65f64.to_radians();
    x[idx::MU] = (-5.46f64).to_radians();
    x
}
