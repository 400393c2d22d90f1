//! Aerodynamics of the default vehicle: coefficient tables, elastic generalized forces, the
//! atmosphere, and control effectiveness with allocation.
//!
//! One job: given a flight condition (Mach, α, β, body rates, surface deflections, elastic
//! coordinates, altitude), say what the air does: the six force and moment coefficients of
//! Eqs. (9)–(11) and (18)–(20), the elastic generalized forces of Eq. (2) and the elastic
//! increments of Remark 1, the density and speed of sound, and which deflections produce a
//! commanded moment.
//!
//! What it does not do: it integrates nothing and knows no equations of motion (that is
//! `rlv-dynamics`); it knows nothing of controllers.
//!
//! Key design decision: the vehicle database is *data*, a RON file of n-dimensional tables
//! ([`table::Table`]) with an explicit out-of-range policy per table, so that a user can swap
//! vehicles without touching code. The default Winged-Cone database is generated from the
//! published polynomials ([`winged_cone::polynomial`]) by `cargo xtask gen-aero`, and the
//! polynomial form stays available as [`AeroData::Polynomials`] for comparison.
//!
//! Units: SI and radians everywhere in the API; angle axes in files are converted at load.

pub mod allocation;
pub mod atmosphere;
pub mod database;
pub mod elastic;
pub mod table;
pub mod winged_cone;

pub use database::{DatabaseError, TableSet};

use serde::{Deserialize, Serialize};

/// The default Winged-Cone database, generated from the published fits (see `data/`).
pub const WINGED_CONE_DATABASE: &str = include_str!("../data/winged-cone.aero.ron");

/// One term of the coefficient build-up (`vehicle-data.md` §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Term {
    ClAlpha,
    CdAlpha,
    CmAlpha,
    CRollBeta,
    CRollP,
    CRollR,
    CmQ,
    CnR,
    CnP,
    CnBeta,
    CyBeta,
    ClElevon,
    CdElevon,
    CdRudder,
    CyElevon,
    CyRudder,
    CRollElevon,
    CRollRudder,
    CmElevon,
    CnElevon,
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

/// Why coefficients could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AeroError {
    /// A table refused the query (policy `Error`) or was queried with NaN.
    #[error(transparent)]
    Table(#[from] table::TableError),
    /// An input is not finite or not physical.
    #[error("{quantity} = {value} is not valid; {hint}")]
    Invalid {
        /// Which input.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// What to do.
        hint: &'static str,
    },
}

/// Where the term values come from.
#[derive(Debug, Clone, PartialEq)]
pub enum AeroData {
    /// Interpolated tables (the default, loaded from a database file).
    Tables(TableSet),
    /// The published Winged-Cone polynomials, evaluated directly (no range policy).
    Polynomials,
}

impl AeroData {
    /// The default Winged-Cone tables.
    pub fn winged_cone() -> Result<Self, DatabaseError> {
        TableSet::from_ron("winged-cone.aero.ron", WINGED_CONE_DATABASE).map(AeroData::Tables)
    }

    /// One term at (Mach, α, δ), α and δ in rad; the flag says whether it was off-grid.
    #[inline]
    pub fn term(
        &self,
        term: Term,
        mach: f64,
        alpha: f64,
        delta: f64,
    ) -> Result<(f64, bool), AeroError> {
        match self {
            AeroData::Polynomials => Ok((winged_cone::polynomial(term, mach, alpha, delta), false)),
            AeroData::Tables(t) => {
                let l = if term.has_delta() {
                    t.table(term).lookup(&[mach, alpha, delta])?
                } else {
                    t.table(term).lookup(&[mach, alpha])?
                };
                Ok((l.value, l.out_of_range))
            }
        }
    }

    /// The six coefficients at a flight condition and deflection set (`vehicle-data.md` §2).
    ///
    /// C_L = CL_α + CL_δ(δ_RE) + CL_δ(δ_LE); C_D adds CD_δr; C_Y = CY_β β + CY_δ(δ_RE) −
    /// CY_δ(δ_LE) + CY_δr; C_l and C_n add the damping terms in p b/2V and r b/2V; C_m adds
    /// Cm_q q c̄/2V. Cm_δr is left out (assumed, `vehicle-data.md` §2.2).
    pub fn coefficients(
        &self,
        geometry: &Geometry,
        fc: &FlightCondition,
        d: &Deflections,
    ) -> Result<Coefficients, AeroError> {
        self.evaluate(geometry, fc, d, Want::All)
    }

    /// Like [`AeroData::coefficients`], evaluating only the coefficients asked for (the others
    /// are 0). Tables on shared grids locate Mach, α and each deflection once per call.
    pub fn evaluate(
        &self,
        geometry: &Geometry,
        fc: &FlightCondition,
        d: &Deflections,
        want: Want,
    ) -> Result<Coefficients, AeroError> {
        check_condition(fc)?;
        if let AeroData::Tables(t) = self {
            if let Some(mut grid) = GridTerms::new(t, fc, d) {
                return build(&mut grid, geometry, fc, d, want);
            }
        }
        build(
            &mut Generic {
                data: self,
                mach: fc.mach,
                alpha: fc.alpha,
                oor: false,
            },
            geometry,
            fc,
            d,
            want,
        )
    }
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

/// A source of term values at one (Mach, α) and the three surface deflections.
///
/// The error type is the source's own: the shared-grid source cannot fail
/// (`Infallible`), so its `Result<f64, _>` is a bare `f64` and the build-up moves no error values.
trait TermSource {
    type Error: Into<AeroError>;
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error>;
    /// `surface`: 0 right elevon, 1 left elevon, 2 rudder.
    fn increment(&mut self, term: Term, surface: usize, delta: f64) -> Result<f64, Self::Error>;
    fn out_of_range(&self) -> bool;
}

impl From<core::convert::Infallible> for AeroError {
    fn from(never: core::convert::Infallible) -> Self {
        match never {}
    }
}

struct Generic<'a> {
    data: &'a AeroData,
    mach: f64,
    alpha: f64,
    oor: bool,
}

impl TermSource for Generic<'_> {
    type Error = AeroError;
    fn basic(&mut self, term: Term) -> Result<f64, AeroError> {
        let (v, o) = self.data.term(term, self.mach, self.alpha, 0.0)?;
        self.oor |= o;
        Ok(v)
    }
    fn increment(&mut self, term: Term, _surface: usize, delta: f64) -> Result<f64, AeroError> {
        let (v, o) = self.data.term(term, self.mach, self.alpha, delta)?;
        self.oor |= o;
        Ok(v)
    }
    fn out_of_range(&self) -> bool {
        self.oor
    }
}

/// Shared-grid evaluation: Mach and α located once on each grid, each deflection once.
struct GridTerms<'a> {
    set: &'a TableSet,
    basic: [table::Located; 2],
    inc: [[table::Located; 3]; 3],
    oor: bool,
}

impl<'a> GridTerms<'a> {
    /// None when the grids are not shared, or a query is off-grid under an `Error` policy
    /// (the generic path then reports it).
    fn new(set: &'a TableSet, fc: &FlightCondition, d: &Deflections) -> Option<Self> {
        if !set.shared_grids() {
            return None;
        }
        let (b, i) = (set.table(Term::ClAlpha), set.table(Term::ClElevon));
        let (pb, pi) = (b.policy(), i.policy());
        let basic = [
            b.axes()[0].locate_point(fc.mach, pb),
            b.axes()[1].locate_point(fc.alpha, pb),
        ];
        let (m, a) = (
            i.axes()[0].locate_point(fc.mach, pi),
            i.axes()[1].locate_point(fc.alpha, pi),
        );
        let deltas = [d.flap + d.aileron, d.flap - d.aileron, d.tail];
        let inc = deltas.map(|x| [m, a, i.axes()[2].locate_point(x, pi)]);
        let outside = |l: &[table::Located]| l.iter().any(|l| l.outside);
        let oor_b = outside(&basic);
        let oor_i = inc.iter().any(|l| outside(l));
        if (oor_b && pb == table::OutOfRange::Error) || (oor_i && pi == table::OutOfRange::Error) {
            return None;
        }
        Some(Self {
            set,
            basic,
            inc,
            oor: oor_b || oor_i,
        })
    }
}

impl TermSource for GridTerms<'_> {
    type Error = core::convert::Infallible;
    #[inline]
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error> {
        Ok(self.set.table(term).interpolate_located(&self.basic))
    }
    #[inline]
    fn increment(&mut self, term: Term, surface: usize, _delta: f64) -> Result<f64, Self::Error> {
        Ok(self.set.table(term).interpolate_located(&self.inc[surface]))
    }
    fn out_of_range(&self) -> bool {
        self.oor
    }
}

fn build<S: TermSource>(
    s: &mut S,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    want: Want,
) -> Result<Coefficients, AeroError> {
    build_with(s, geometry, fc, d, want).map_err(Into::into)
}

#[inline]
fn build_with<S: TermSource>(
    s: &mut S,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    want: Want,
) -> Result<Coefficients, S::Error> {
    let (re, le, rud) = (d.flap + d.aileron, d.flap - d.aileron, d.tail);
    let mut c = Coefficients::default();
    if want != Want::Moments {
        c.lift = s.basic(Term::ClAlpha)?
            + s.increment(Term::ClElevon, 0, re)?
            + s.increment(Term::ClElevon, 1, le)?;
        if want != Want::LiftAndSide {
            c.drag = s.basic(Term::CdAlpha)?
                + s.increment(Term::CdElevon, 0, re)?
                + s.increment(Term::CdElevon, 1, le)?
                + s.increment(Term::CdRudder, 2, rud)?;
        }
        c.side = s.basic(Term::CyBeta)? * fc.beta + s.increment(Term::CyElevon, 0, re)?
            - s.increment(Term::CyElevon, 1, le)?
            + s.increment(Term::CyRudder, 2, rud)?;
    }
    if matches!(want, Want::Moments | Want::All) {
        let half_v = 2.0 * fc.speed;
        let (p_hat, q_hat, r_hat) = (
            fc.rates[0] * geometry.span_m / half_v,
            fc.rates[1] * geometry.chord_m / half_v,
            fc.rates[2] * geometry.span_m / half_v,
        );
        c.roll = s.basic(Term::CRollBeta)? * fc.beta + s.increment(Term::CRollElevon, 0, re)?
            - s.increment(Term::CRollElevon, 1, le)?
            + s.increment(Term::CRollRudder, 2, rud)?
            + s.basic(Term::CRollP)? * p_hat
            + s.basic(Term::CRollR)? * r_hat;
        c.pitch = s.basic(Term::CmAlpha)?
            + s.increment(Term::CmElevon, 0, re)?
            + s.increment(Term::CmElevon, 1, le)?
            + s.basic(Term::CmQ)? * q_hat;
        c.yaw = s.basic(Term::CnBeta)? * fc.beta + s.increment(Term::CnElevon, 0, re)?
            - s.increment(Term::CnElevon, 1, le)?
            + s.increment(Term::CnRudder, 2, rud)?
            + s.basic(Term::CnP)? * p_hat
            + s.basic(Term::CnR)? * r_hat;
    }
    c.out_of_range = s.out_of_range();
    Ok(c)
}

fn check_condition(fc: &FlightCondition) -> Result<(), AeroError> {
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
    positive("mach", fc.mach, "Mach must be finite and positive")?;
    positive("speed", fc.speed, "airspeed must be finite and positive")?;
    let finite = [fc.alpha, fc.beta, fc.rates[0], fc.rates[1], fc.rates[2]];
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
