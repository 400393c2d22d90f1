//! The value types of the aerodynamic model: the terms of the coefficient build-up, the
//! reference geometry, the flight condition and surface deflections a query is made at, and the
//! coefficients it answers with. Plain data: no look-up, no build-up.

use serde::{Deserialize, Serialize};

use crate::AeroError;

/// One term of the coefficient build-up (`vehicle-data.md` §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Term {
    /// Lift CL_α(Mach, α).
    ClAlpha,
    /// Drag CD_α(Mach, α).
    CdAlpha,
    /// Pitching moment Cm_α(Mach, α).
    CmAlpha,
    /// Rolling moment per sideslip, Cl_β(Mach, α).
    CRollBeta,
    /// Roll damping in p b/2V, Cl_p(Mach, α).
    CRollP,
    /// Rolling moment in r b/2V, Cl_r(Mach, α).
    CRollR,
    /// Pitch damping in q c̄/2V, Cm_q(Mach, α).
    CmQ,
    /// Yaw damping in r b/2V, Cn_r(Mach, α).
    CnR,
    /// Yawing moment in p b/2V, Cn_p(Mach, α).
    CnP,
    /// Yawing moment per sideslip, Cn_β(Mach, α).
    CnBeta,
    /// Side force per sideslip, CY_β(Mach, α).
    CyBeta,
    /// Lift of one elevon, CL_δ(Mach, α, δ).
    ClElevon,
    /// Drag of one elevon, CD_δ(Mach, α, δ).
    CdElevon,
    /// Drag of the rudder, CD_δr(Mach, α, δ_r).
    CdRudder,
    /// Side force of one elevon, CY_δ(Mach, α, δ).
    CyElevon,
    /// Side force of the rudder, CY_δr(Mach, α, δ_r).
    CyRudder,
    /// Rolling moment of one elevon, Cl_δ(Mach, α, δ).
    CRollElevon,
    /// Rolling moment of the rudder, Cl_δr(Mach, α, δ_r).
    CRollRudder,
    /// Pitching moment of one elevon, Cm_δ(Mach, α, δ).
    CmElevon,
    /// Yawing moment of one elevon, Cn_δ(Mach, α, δ).
    CnElevon,
    /// Yawing moment of the rudder, Cn_δr(Mach, α, δ_r).
    CnRudder,
}

impl Term {
    /// Every term, in storage order.
    pub const ALL: [Term; 21] = [
        Term::ClAlpha,
        Term::CdAlpha,
        Term::CmAlpha,
        Term::CRollBeta,
        Term::CRollP,
        Term::CRollR,
        Term::CmQ,
        Term::CnR,
        Term::CnP,
        Term::CnBeta,
        Term::CyBeta,
        Term::ClElevon,
        Term::CdElevon,
        Term::CdRudder,
        Term::CyElevon,
        Term::CyRudder,
        Term::CRollElevon,
        Term::CRollRudder,
        Term::CmElevon,
        Term::CnElevon,
        Term::CnRudder,
    ];

    /// The name used in database files (C_L is lift, C_l roll).
    pub fn name(self) -> &'static str {
        match self {
            Term::ClAlpha => "CL_alpha",
            Term::CdAlpha => "CD_alpha",
            Term::CmAlpha => "Cm_alpha",
            Term::CRollBeta => "Cl_beta",
            Term::CRollP => "Cl_p",
            Term::CRollR => "Cl_r",
            Term::CmQ => "Cm_q",
            Term::CnR => "Cn_r",
            Term::CnP => "Cn_p",
            Term::CnBeta => "Cn_beta",
            Term::CyBeta => "CY_beta",
            Term::ClElevon => "CL_de",
            Term::CdElevon => "CD_de",
            Term::CdRudder => "CD_dr",
            Term::CyElevon => "CY_de",
            Term::CyRudder => "CY_dr",
            Term::CRollElevon => "Cl_de",
            Term::CRollRudder => "Cl_dr",
            Term::CmElevon => "Cm_de",
            Term::CnElevon => "Cn_de",
            Term::CnRudder => "Cn_dr",
        }
    }

    /// The term with a file name, if any.
    pub fn from_name(name: &str) -> Option<Term> {
        Term::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Whether the term depends on a surface deflection (a third table axis).
    pub fn has_delta(self) -> bool {
        (self as usize) >= Term::ClElevon as usize
    }
}

/// Reference geometry (`vehicle-data.md` §2), SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Reference area S_ref, m².
    pub area_m2: f64,
    /// Span b̄, m (roll and yaw moments).
    pub span_m: f64,
    /// Mean chord c̄, m (pitch moment).
    pub chord_m: f64,
}

impl Geometry {
    /// The Winged-Cone geometry: S = 3603 ft², b = 60 ft, c̄ = 80 ft.
    pub const WINGED_CONE: Geometry = Geometry {
        area_m2: 334.729,
        span_m: 18.288,
        chord_m: 24.384,
    };
}

/// The aerodynamic state the coefficients depend on. Angles in rad, rates in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// Mach number.
    pub mach: f64,
    /// Airspeed, m/s (for the nondimensional rates).
    pub speed: f64,
    /// Angle of attack α, rad.
    pub alpha: f64,
    /// Sideslip β, rad.
    pub beta: f64,
    /// Body rates [p, q, r], rad/s.
    pub rates: [f64; 3],
}

impl FlightCondition {
    /// Checks that Mach and airspeed are finite and positive and that the angles and rates are
    /// finite, naming the first offending quantity.
    pub(crate) fn check(&self) -> Result<(), AeroError> {
        let positive = |quantity, value: f64, hint| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(AeroError::Invalid {
                    quantity,
                    value,
                    hint,
                })
            }
        };
        positive("mach", self.mach, "Mach must be finite and positive")?;
        positive("speed", self.speed, "airspeed must be finite and positive")?;
        let finite = [
            self.alpha,
            self.beta,
            self.rates[0],
            self.rates[1],
            self.rates[2],
        ];
        if finite.iter().all(|v| v.is_finite()) {
            return Ok(());
        }
        let names = ["alpha", "beta", "p", "q", "r"];
        let k = finite.iter().position(|v| !v.is_finite()).unwrap_or(0);
        Err(AeroError::Invalid {
            quantity: names[k],
            value: finite[k],
            hint: "angles and rates must be finite",
        })
    }
}

/// Surface deflections of the paper's input set, rad.
///
/// Mapping to the Winged-Cone surfaces (assumed, `vehicle-data.md` §2.4): right elevon
/// δ_RE = δ_f + δ_a, left elevon δ_LE = δ_f − δ_a, rudder δ_r = δ_t. Positive δ_a therefore
/// deflects the right elevon down (trailing edge) more than the left.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deflections {
    /// Aileron (differential elevon) δ_a, rad.
    pub aileron: f64,
    /// Flap (symmetric elevon) δ_f, rad.
    pub flap: f64,
    /// Tail (rudder) δ_t, rad.
    pub tail: f64,
}

impl Deflections {
    /// As an array [δ_a, δ_f, δ_t].
    pub fn to_array(self) -> [f64; 3] {
        [self.aileron, self.flap, self.tail]
    }

    /// From an array [δ_a, δ_f, δ_t].
    pub fn from_array(a: [f64; 3]) -> Self {
        Self {
            aileron: a[0],
            flap: a[1],
            tail: a[2],
        }
    }

    /// Checks that every deflection is finite, naming the first that is not. The coefficient
    /// evaluations ([`AeroData::evaluate`](crate::AeroData::evaluate) and the others) make this
    /// check, so that a NaN deflection is an error whatever the database's grids and policy.
    #[inline]
    pub fn check(&self) -> Result<(), AeroError> {
        // One comparison for the common case: the sum is NaN if any deflection is not finite.
        if (self.aileron * 0.0 + self.flap * 0.0 + self.tail * 0.0) == 0.0 {
            return Ok(());
        }
        let names = [
            "aileron deflection δ_a",
            "flap deflection δ_f",
            "tail deflection δ_t",
        ];
        let values = self.to_array();
        let k = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
        Err(AeroError::Invalid {
            quantity: names[k],
            value: values[k],
            hint: "deflections must be finite (rad)",
        })
    }
}

/// The six rigid-body coefficients (lift, drag, side force; roll, pitch, yaw).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    /// Lift C_L.
    pub lift: f64,
    /// Drag C_D.
    pub drag: f64,
    /// Side force C_Y.
    pub side: f64,
    /// Rolling moment C_l.
    pub roll: f64,
    /// Pitching moment C_m.
    pub pitch: f64,
    /// Yawing moment C_n.
    pub yaw: f64,
    /// True if some table was queried outside its grid (its policy was applied).
    pub out_of_range: bool,
}

/// Which coefficients to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Want {
    /// Lift, drag and side force.
    Forces,
    /// Lift and side force only (what F_Ω of Eq. (25) needs).
    LiftAndSide,
    /// Roll, pitch and yaw moments.
    Moments,
    /// All six.
    All,
}
