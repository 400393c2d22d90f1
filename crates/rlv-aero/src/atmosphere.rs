//! Atmosphere models: US Standard Atmosphere 1976 to 86 km with a documented extension to
//! 120 km, and the exponential model of the RLV literature.
//!
//! Below 86 km geometric altitude the 1976 standard is exact in form: seven geopotential
//! layers with linear temperature, hydrostatic pressure, ideal gas density, a = √(γRT).
//!
//! Between 86 and 120 km the standard changes form (molecular weight varies, diffusion). This
//! crate interpolates the standard's *tabulated* values there: log-linear in pressure and
//! density, linear in kinetic temperature, between the breakpoints 86, 90, 95, 100, 105, 110,
//! 115 and 120 km (U.S. Standard Atmosphere 1976, Table I). The speed of sound there is
//! computed as √(γRT) with sea-level R, which overstates it by under 3 % at 120 km; reentry
//! Mach numbers at those heights are dominated by speed, so this is acceptable and stated.
//! Above 120 km, or below 0 m, the models return an error.

/// Thermodynamic state of the air at one altitude, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Density ρ, kg/m³.
    pub density: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// Temperature, K.
    pub temperature: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound: f64,
}

/// Why the air could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AtmosphereError {
    /// The altitude is outside the model's range (or not finite).
    #[error("altitude h = {} m is outside the atmosphere model's range [{}, {}] m; keep the vehicle within it or choose another model", cascade_core::fmt::Num(*.altitude_m), cascade_core::fmt::Num(*.min_m), cascade_core::fmt::Num(*.max_m))]
    OutOfRange {
        /// Altitude asked for, m.
        altitude_m: f64,
        /// Lowest altitude, m.
        min_m: f64,
        /// Highest altitude, m.
        max_m: f64,
    },
    /// A parameter of the model is outside the range it is physically sane in.
    #[error("{name} = {} {unit} is outside [{min}, {max}] {unit}; {fix}", short(*.value))]
    Parameter {
        /// Which parameter (`rho0`, `scale_height`, `speed_of_sound`).
        name: &'static str,
        /// Its value.
        value: f64,
        /// Its unit.
        unit: &'static str,
        /// The lowest sane value.
        min: f64,
        /// The highest sane value.
        max: f64,
        /// What the range stands for and what to do.
        fix: &'static str,
    },
}

/// The sane range of a constant speed of sound, m/s: the air of the 1976 standard atmosphere
/// spans about 269–340 m/s below 120 km, and the hottest layers of any Earth model stay below
/// 500 m/s. A value outside makes the Mach number, and so every coefficient look-up, meaningless
/// (`1e-300` m/s gives Mach 10³⁰³).
pub const SPEED_OF_SOUND_RANGE_MPS: (f64, f64) = (150.0, 500.0);

/// The sane range of the exponential model's sea-level density ρ₀, kg/m³ (0 is a vacuum; the
/// standard's sea-level value is 1.225).
pub const RHO0_RANGE_KGPM3: (f64, f64) = (0.0, 10.0);

/// The sane range of the exponential model's scale height H, m (Earth's is about 7 km; the
/// implied isothermal temperature H g₀/R spans 34–3400 K over this range).
pub const SCALE_HEIGHT_RANGE_M: (f64, f64) = (1_000.0, 100_000.0);

/// A number as a person reads it: plain between 10⁻³ and 10⁶, in scientific notation beyond
/// (`1e-300`, not three hundred digits).
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `value` if it lies in `range` (and is finite), or the error that names `name` and the fix.
fn in_range(
    name: &'static str,
    value: f64,
    unit: &'static str,
    range: (f64, f64),
    fix: &'static str,
) -> Result<f64, AtmosphereError> {
    if value.is_finite() && (range.0..=range.1).contains(&value) {
        Ok(value)
    } else {
        Err(AtmosphereError::Parameter {
            name,
            value,
            unit,
            min: range.0,
            max: range.1,
            fix,
        })
    }
}

/// A constant speed of sound checked against [`SPEED_OF_SOUND_RANGE_MPS`], m/s (the paper's
/// Ma = v/v_c).
pub fn checked_speed_of_sound(c: f64) -> Result<f64, AtmosphereError> {
    in_range(
        "speed_of_sound",
        c,
        "m/s",
        SPEED_OF_SOUND_RANGE_MPS,
        "a constant speed of sound is that of air (about 300 m/s at reentry altitudes)",
    )
}

/// Which atmosphere to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// US Standard Atmosphere 1976 (0–120 km).
    Us1976,
    /// ρ = ρ₀ exp(−h/H), isothermal at T = H g₀/R (so that it is hydrostatically consistent).
    Exponential {
        /// Sea-level density, kg/m³.
        rho0: f64,
        /// Scale height, m.
        scale_height: f64,
    },
}

/// Standard gravity, m/s².
pub const G0: f64 = 9.80665;
/// Specific gas constant of air, J/(kg·K).
pub const R_AIR: f64 = 287.053;
/// Ratio of specific heats.
pub const GAMMA: f64 = 1.4;
/// Effective Earth radius of the geopotential conversion, m.
pub const R0: f64 = 6_356_766.0;

/// Layer bases: geopotential height (m), lapse rate (K/m), base temperature (K), base pressure (Pa).
const LAYERS: [(f64, f64, f64, f64); 8] = [
    (0.0, -0.0065, 288.150, 101325.0),
    (11000.0, 0.0, 216.650, 22632.06),
    (20000.0, 0.0010, 216.650, 5474.889),
    (32000.0, 0.0028, 228.650, 868.0187),
    (47000.0, 0.0, 270.650, 110.9063),
    (51000.0, -0.0028, 270.650, 66.93887),
    (71000.0, -0.0020, 214.650, 3.956420),
    (84852.0, 0.0, 186.946, 0.3733836),
];

/// Tabulated 1976 values above 86 km: geometric altitude (m), T (K), p (Pa), ρ (kg/m³).
const UPPER: [(f64, f64, f64, f64); 8] = [
    (86000.0, 186.87, 3.7338e-1, 6.958e-6),
    (90000.0, 186.87, 1.8359e-1, 3.416e-6),
    (95000.0, 188.42, 7.5966e-2, 1.393e-6),
    (100000.0, 195.08, 3.2011e-2, 5.604e-7),
    (105000.0, 208.84, 1.4477e-2, 2.325e-7),
    (110000.0, 240.00, 7.1042e-3, 9.708e-8),
    (115000.0, 300.00, 4.0096e-3, 4.289e-8),
    (120000.0, 360.00, 2.5382e-3, 2.222e-8),
];

impl Atmosphere {
    /// The exponential model of the RLV literature: ρ = 0.00238 slug/ft³ · exp(−h/24 000 ft).
    pub const LITERATURE_EXPONENTIAL: Atmosphere = Atmosphere::Exponential {
        rho0: 0.00238 * 515.378_818,
        scale_height: 24_000.0 * 0.3048,
    };

    /// The exponential model ρ = ρ₀ exp(−h/H), with ρ₀ (kg/m³) and H (m) checked against
    /// [`RHO0_RANGE_KGPM3`] and [`SCALE_HEIGHT_RANGE_M`].
    pub fn exponential(rho0: f64, scale_height: f64) -> Result<Self, AtmosphereError> {
        let model = Atmosphere::Exponential { rho0, scale_height };
        model.check()?;
        Ok(model)
    }

    /// Checks the model's parameters against their sane ranges (the variants are public, so a
    /// value built without [`Atmosphere::exponential`] is checked here, e.g. by a plant builder).
    pub fn check(&self) -> Result<(), AtmosphereError> {
        match *self {
            Atmosphere::Us1976 => Ok(()),
            Atmosphere::Exponential { rho0, scale_height } => {
                in_range(
                    "rho0",
                    rho0,
                    "kg/m³",
                    RHO0_RANGE_KGPM3,
                    "the sea-level density of air is about 1.225 kg/m³ (0 for a vacuum)",
                )?;
                in_range(
                    "scale_height",
                    scale_height,
                    "m",
                    SCALE_HEIGHT_RANGE_M,
                    "the density scale height of Earth's atmosphere is about 7 km",
                )?;
                Ok(())
            }
        }
    }

    /// The highest altitude the model covers, m.
    pub fn max_altitude(&self) -> f64 {
        match self {
            Atmosphere::Us1976 => 120_000.0,
            Atmosphere::Exponential { .. } => 200_000.0,
        }
    }

    /// The air at geometric altitude `h` (m).
    ///
    /// Fails for an altitude outside [0, [`Atmosphere::max_altitude`]] and for an exponential
    /// atmosphere whose parameters [`Atmosphere::check`] refuses.
    pub fn air(&self, h: f64) -> Result<AirState, AtmosphereError> {
        let max = self.max_altitude();
        if !(h.is_finite() && (0.0..=max).contains(&h)) {
            return Err(AtmosphereError::OutOfRange {
                altitude_m: h,
                min_m: 0.0,
                max_m: max,
            });
        }
        Ok(match *self {
            Atmosphere::Us1976 if h <= 86_000.0 => us1976_lower(h),
            Atmosphere::Us1976 => us1976_upper(h),
            Atmosphere::Exponential { rho0, scale_height } => {
                // A variant built by hand has not been through `check`.
                self.check()?;
                let temperature = scale_height * G0 / R_AIR;
                let density = rho0 * (-h / scale_height).exp();
                AirState {
                    density,
                    pressure: density * R_AIR * temperature,
                    temperature,
                    speed_of_sound: (GAMMA * R_AIR * temperature).sqrt(),
                }
            }
        })
    }
}

fn from_tp(temperature: f64, pressure: f64) -> AirState {
    AirState {
        density: pressure / (R_AIR * temperature),
        pressure,
        temperature,
        speed_of_sound: (GAMMA * R_AIR * temperature).sqrt(),
    }
}

fn us1976_lower(z: f64) -> AirState {
    let hgp = z * R0 / (z + R0);
    let k = LAYERS.partition_point(|l| l.0 <= hgp).max(1) - 1;
    let (hb, lapse, tb, pb) = LAYERS[k];
    let dh = hgp - hb;
    let gmr = G0 / R_AIR;
    let (t, p) = if lapse == 0.0 {
        (tb, pb * (-gmr * dh / tb).exp())
    } else {
        let t = tb + lapse * dh;
        // (tb/t)^(g/(R·lapse)) = exp((g/(R·lapse))·ln(tb/t)), written as ln_1p for accuracy near the base.
        (t, pb * (-(gmr / lapse) * (lapse * dh / tb).ln_1p()).exp())
    };
    from_tp(t, p)
}

fn us1976_upper(z: f64) -> AirState {
    let k = (UPPER.partition_point(|u| u.0 <= z).max(1) - 1).min(UPPER.len() - 2);
    let (z0, t0, p0, r0) = UPPER[k];
    let (z1, t1, p1, r1) = UPPER[k + 1];
    let f = (z - z0) / (z1 - z0);
    let temperature = t0 + f * (t1 - t0);
    let lerp_log = |a: f64, b: f64| (a.ln() + f * (b.ln() - a.ln())).exp();
    AirState {
        density: lerp_log(r0, r1),
        pressure: lerp_log(p0, p1),
        temperature,
        speed_of_sound: (GAMMA * R_AIR * temperature).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values of the 1976 standard at geometric altitude (`vehicle-data.md` §4),
    /// two or more per layer below 86 km.
    const REFERENCE: [(f64, f64, f64, f64, f64); 10] = [
        (0.0, 288.150, 101325.0, 1.225, 340.294),
        (5000.0, 255.676, 54048.0, 0.73643, 320.545),
        (11000.0, 216.774, 22700.0, 0.3648, 295.154),
        (20000.0, 216.650, 5529.3, 0.08891, 295.069),
        (30000.0, 226.509, 1197.0, 0.01841, 301.709),
        (40000.0, 250.350, 287.14, 0.0039957, 317.189),
        (51000.0, 270.650, 70.458, 0.0009069, 329.799),
        (60000.0, 247.021, 21.958, 0.00030968, 315.073),
        (71000.0, 216.846, 4.4795, 7.1965e-05, 295.203),
        (80000.0, 198.639, 1.0525, 1.8458e-05, 282.538),
    ];

    #[test]
    fn matches_the_1976_tables() {
        for (z, t, p, rho, a) in REFERENCE {
            let s = Atmosphere::Us1976.air(z).unwrap();
            let rel = |x: f64, y: f64| ((x - y) / y).abs();
            assert!(rel(s.temperature, t) < 1e-4, "T at {z}: {}", s.temperature);
            assert!(rel(s.pressure, p) < 5e-4, "p at {z}: {}", s.pressure);
            assert!(rel(s.density, rho) < 5e-4, "ρ at {z}: {}", s.density);
            assert!(
                rel(s.speed_of_sound, a) < 1e-4,
                "a at {z}: {}",
                s.speed_of_sound
            );
        }
    }

    /// More standard values (U.S. Standard Atmosphere 1976 tables), so that every layer below
    /// 86 km is checked at two or more altitudes together with `REFERENCE`.
    const MORE: [(f64, f64, f64, f64); 9] = [
        (1000.0, 281.651, 89874.6, 1.11164),
        (3000.0, 268.659, 70108.5, 0.909122),
        (10000.0, 223.252, 26499.9, 0.413510),
        (15000.0, 216.650, 12111.8, 0.194755),
        (25000.0, 221.552, 2549.22, 0.0400837),
        (45000.0, 264.164, 149.101, 0.00196631),
        (50000.0, 270.650, 79.7787, 0.00102687),
        (70000.0, 219.585, 5.22088, 8.28283e-5),
        (85000.0, 188.893, 0.445632, 8.21890e-6),
    ];

    #[test]
    fn matches_more_tabulated_values_per_layer() {
        for (z, t, p, rho) in MORE {
            let s = Atmosphere::Us1976.air(z).unwrap();
            let rel = |x: f64, y: f64| ((x - y) / y).abs();
            assert!(rel(s.temperature, t) < 1e-4, "T at {z}: {}", s.temperature);
            assert!(rel(s.pressure, p) < 1e-3, "p at {z}: {}", s.pressure);
            assert!(rel(s.density, rho) < 1e-3, "ρ at {z}: {}", s.density);
        }
    }

    #[test]
    fn continuous_at_86_km_and_monotone_above() {
        let below = Atmosphere::Us1976.air(86_000.0 - 1e-6).unwrap();
        let above = Atmosphere::Us1976.air(86_000.0 + 1e-6).unwrap();
        assert!(((below.density - above.density) / above.density).abs() < 0.01);
        assert!(((below.pressure - above.pressure) / above.pressure).abs() < 0.01);
        let mut prev = above.density;
        for k in 1..=340 {
            let rho = Atmosphere::Us1976
                .air(86_000.0 + 100.0 * k as f64)
                .unwrap()
                .density;
            assert!(rho < prev);
            prev = rho;
        }
        let top = Atmosphere::Us1976.air(120_000.0).unwrap();
        assert!((top.density - 2.222e-8).abs() < 1e-12);
    }

    #[test]
    fn out_of_range_is_an_error_that_names_the_altitude() {
        for h in [-1.0, 120_001.0, f64::NAN] {
            let e = Atmosphere::Us1976.air(h).unwrap_err();
            assert!(e.to_string().contains("outside"), "{e}");
        }
    }

    #[test]
    fn exponential_model_converts_units_once() {
        let s = Atmosphere::LITERATURE_EXPONENTIAL.air(0.0).unwrap();
        assert!((s.density - 1.2266).abs() < 1e-3);
        let s = Atmosphere::LITERATURE_EXPONENTIAL.air(7315.2).unwrap();
        assert!((s.density - 1.2266 / core::f64::consts::E).abs() < 1e-3);
        // Hydrostatic consistency: dp/dh = −ρ g₀.
        let (a, b) = (
            Atmosphere::LITERATURE_EXPONENTIAL.air(1000.0).unwrap(),
            Atmosphere::LITERATURE_EXPONENTIAL.air(1001.0).unwrap(),
        );
        assert!(((b.pressure - a.pressure) + a.density * G0).abs() < 1e-2);
    }

    /// The exponential model's parameters and a constant speed of sound: accepted inside their
    /// sane ranges (edges included), refused outside with a message naming the parameter.
    #[test]
    fn parameters_outside_their_sane_ranges_are_refused() {
        type Case = (f64, f64, Option<&'static str>);
        let cases: [Case; 8] = [
            (1.225, 7000.0, None),
            (0.0, 1000.0, None),
            (10.0, 100_000.0, None),
            (-1e-9, 7000.0, Some("rho0 = ")),
            (11.0, 7000.0, Some("rho0 = 11 kg/m³ is outside [0, 10]")),
            (f64::NAN, 7000.0, Some("rho0 = NaN")),
            (
                1.225,
                999.0,
                Some("scale_height = 999 m is outside [1000, 100000] m"),
            ),
            (1.225, f64::INFINITY, Some("scale_height = inf")),
        ];
        for (rho0, h, want) in cases {
            match (Atmosphere::exponential(rho0, h), want) {
                (Ok(a), None) => assert_eq!(a.check(), Ok(())),
                (Err(e), Some(w)) => assert!(e.to_string().contains(w), "{e}"),
                (got, _) => panic!("ρ₀ = {rho0}, H = {h}: {got:?}, wanted {want:?}"),
            }
        }
        assert_eq!(Atmosphere::LITERATURE_EXPONENTIAL.check(), Ok(()));
        for c in [150.0, 300.0, 500.0] {
            assert_eq!(checked_speed_of_sound(c), Ok(c));
        }
        for c in [1e-300, 149.9, 500.1, f64::NAN, f64::INFINITY] {
            let e = checked_speed_of_sound(c).unwrap_err().to_string();
            assert!(
                e.contains("speed_of_sound = ") && e.contains("[150, 500] m/s"),
                "{e}"
            );
        }
    }
}
