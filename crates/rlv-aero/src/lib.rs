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

pub use database::{DatabaseError, TableSet, ZeroSlices};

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

    /// The deflection-independent terms at a flight condition, for [`AeroData::evaluate_at`].
    pub fn point(&self, fc: &FlightCondition) -> Result<AeroPoint, AeroError> {
        check_condition(fc)?;
        let mut basic = [0.0; BASIC_TERMS];
        let terms = Term::ALL.iter().zip(basic.iter_mut());
        let out_of_range = match self {
            AeroData::Polynomials => {
                for (term, v) in terms {
                    *v = winged_cone::polynomial(*term, fc.mach, fc.alpha, 0.0);
                }
                false
            }
            AeroData::Tables(t) => match basic_cells(t, fc).filter(|_| t.shared_grids()) {
                Some((cells, outside)) => {
                    for (term, v) in terms {
                        *v = t.table(*term).interpolate_located(&cells);
                    }
                    outside
                }
                None => {
                    let mut src = Generic {
                        data: self,
                        mach: fc.mach,
                        alpha: fc.alpha,
                        oor: false,
                    };
                    for (term, v) in terms {
                        *v = src.basic(*term)?;
                    }
                    src.oor
                }
            },
        };
        Ok(AeroPoint {
            fc: *fc,
            basic,
            out_of_range,
        })
    }

    /// [`AeroData::evaluate`] at a flight condition whose deflection-independent terms are
    /// already in `at`: only the deflection increments are looked up. The result is the same,
    /// to the last bit, as [`AeroData::evaluate`] at `at.condition()`.
    pub fn evaluate_at(
        &self,
        geometry: &Geometry,
        at: &AeroPoint,
        d: &Deflections,
        want: Want,
    ) -> Result<Coefficients, AeroError> {
        let fc = &at.fc;
        if let AeroData::Tables(t) = self {
            if let Some(mut zero) = ZeroTerms::at_rest(t, at, d) {
                return build(&mut zero, geometry, fc, d, want);
            }
            if let Some(grid) = GridTerms::at_point(t, at, d) {
                return build(&mut AtPoint { at, inner: grid }, geometry, fc, d, want);
            }
        }
        let inner = Generic {
            data: self,
            mach: fc.mach,
            alpha: fc.alpha,
            oor: false,
        };
        build(&mut AtPoint { at, inner }, geometry, fc, d, want)
    }
}

impl AeroData {
    /// ∂[C_l, C_m, C_n]/∂[δ_a, δ_f, δ_t] at a point and deflections, per rad (rows: moments,
    /// columns: surfaces). Tables on the shared grid give the exact derivative of their
    /// interpolant (one-sided at a breakpoint, 0 beyond a clamped grid); the polynomials and
    /// other tables give central differences of step [`SLOPE_FD_STEP`]. Only the deflection
    /// increments depend on δ, so the basic terms of `at` are not needed.
    pub fn moment_slopes(
        &self,
        at: &AeroPoint,
        d: &Deflections,
    ) -> Result<[[f64; 3]; 3], AeroError> {
        let fc = &at.fc;
        if let AeroData::Tables(t) = self {
            if let Some(mut grid) = GridTerms::at_point(t, at, d) {
                return slopes(&mut grid, d).map_err(Into::into);
            }
        }
        let mut generic = Generic {
            data: self,
            mach: fc.mach,
            alpha: fc.alpha,
            oor: false,
        };
        slopes(&mut generic, d)
    }
}

/// The moment slopes of the build-up: C = E(δ_RE) ± E(δ_LE) [+ R(δ_r)] with δ_RE = δ_f + δ_a
/// and δ_LE = δ_f − δ_a.
#[inline]
fn slopes<S: TermSource>(s: &mut S, d: &Deflections) -> Result<[[f64; 3]; 3], S::Error> {
    let (re, le, rud) = (d.flap + d.aileron, d.flap - d.aileron, d.tail);
    let rows = [
        (Term::CRollElevon, -1.0, Some(Term::CRollRudder)),
        (Term::CmElevon, 1.0, None),
        (Term::CnElevon, -1.0, Some(Term::CnRudder)),
    ];
    let mut out = [[0.0; 3]; 3];
    for (row, (elevon, sign, rudder)) in out.iter_mut().zip(rows) {
        let r = s.increment_slope(elevon, 0, re)?;
        let l = s.increment_slope(elevon, 1, le)?;
        row[0] = r - sign * l;
        row[1] = r + sign * l;
        if let Some(term) = rudder {
            row[2] = s.increment_slope(term, 2, rud)?;
        }
    }
    Ok(out)
}

/// Number of deflection-independent terms (the first entries of [`Term::ALL`]).
const BASIC_TERMS: usize = Term::ClElevon as usize;

/// The deflection-independent terms of the coefficient build-up (CL_α, CD_α, Cm_α, the β and
/// rate derivatives) at one flight condition, evaluated once so that evaluations at several
/// deflection sets at that condition (a model sample, an allocation and its effectiveness, the
/// first integration stage) look up only the deflection increments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroPoint {
    fc: FlightCondition,
    basic: [f64; BASIC_TERMS],
    out_of_range: bool,
}

impl AeroPoint {
    /// The flight condition the terms were evaluated at.
    pub fn condition(&self) -> &FlightCondition {
        &self.fc
    }
}

/// A term source with the basic terms taken from an [`AeroPoint`].
struct AtPoint<'a, S> {
    at: &'a AeroPoint,
    inner: S,
}

impl<S: TermSource> TermSource for AtPoint<'_, S> {
    type Error = S::Error;
    #[inline]
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error> {
        Ok(self.at.basic[term as usize])
    }
    #[inline]
    fn increment(&mut self, term: Term, surface: usize, delta: f64) -> Result<f64, Self::Error> {
        self.inner.increment(term, surface, delta)
    }
    #[inline]
    fn increment_slope(
        &mut self,
        term: Term,
        surface: usize,
        delta: f64,
    ) -> Result<f64, Self::Error> {
        self.inner.increment_slope(term, surface, delta)
    }
    fn out_of_range(&self) -> bool {
        self.at.out_of_range || self.inner.out_of_range()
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
    /// ∂/∂δ of [`TermSource::increment`], per rad.
    fn increment_slope(
        &mut self,
        term: Term,
        surface: usize,
        delta: f64,
    ) -> Result<f64, Self::Error>;
    fn out_of_range(&self) -> bool;
}

/// Finite-difference step for slopes of terms that are not tables on the shared grid, rad
/// (0.05°).
pub const SLOPE_FD_STEP: f64 = 0.05 * core::f64::consts::PI / 180.0;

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
    fn increment_slope(
        &mut self,
        term: Term,
        _surface: usize,
        delta: f64,
    ) -> Result<f64, AeroError> {
        let h = SLOPE_FD_STEP;
        let (plus, _) = self.data.term(term, self.mach, self.alpha, delta + h)?;
        let (minus, _) = self.data.term(term, self.mach, self.alpha, delta - h)?;
        Ok((plus - minus) / (2.0 * h))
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
    #[inline(always)]
    fn new(set: &'a TableSet, fc: &FlightCondition, d: &Deflections) -> Option<Self> {
        if !set.shared_grids() {
            return None;
        }
        Self::with_cells(set, basic_cells(set, fc)?, increment_cells(set, fc), d)
    }

    /// A source at a point whose basic terms are known: the basic cells are not located, and
    /// `basic` must not be called ([`AtPoint`] answers it).
    #[inline(always)]
    fn at_point(set: &'a TableSet, at: &AeroPoint, d: &Deflections) -> Option<Self> {
        if !set.shared_grids() {
            return None;
        }
        Self::with_cells(set, (UNLOCATED, false), increment_cells(set, &at.fc), d)
    }

    #[inline(always)]
    fn with_cells(
        set: &'a TableSet,
        (basic, oor_b): ([table::Located; 2], bool),
        [m, a]: [table::Located; 2],
        d: &Deflections,
    ) -> Option<Self> {
        let pi = set.table(Term::ClElevon).policy();
        let d_axis = &set.table(Term::ClElevon).axes()[2];
        let inc = [
            [m, a, d_axis.locate_point(d.flap + d.aileron, pi)],
            [m, a, d_axis.locate_point(d.flap - d.aileron, pi)],
            [m, a, d_axis.locate_point(d.tail, pi)],
        ];
        let oor_i = inc.iter().any(|l| l.iter().any(|l| l.outside));
        if oor_i && pi == table::OutOfRange::Error {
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

/// Mach and α located on the increment tables' shared grid (off-grid flags inside).
#[inline(always)]
fn increment_cells(set: &TableSet, fc: &FlightCondition) -> [table::Located; 2] {
    let i = set.table(Term::ClElevon);
    let pi = i.policy();
    [
        i.axes()[0].locate_point(fc.mach, pi),
        i.axes()[1].locate_point(fc.alpha, pi),
    ]
}

/// Placeholder cells for a [`GridTerms`] whose basic terms come from elsewhere.
const UNLOCATED: [table::Located; 2] = [table::Located {
    index: 0,
    frac: 0.0,
    outside: false,
}; 2];

/// Mach and α located on the basic tables' shared grid, and whether either is off-grid; None
/// when off-grid under an `Error` policy (the generic path then reports it).
#[inline(always)]
fn basic_cells(set: &TableSet, fc: &FlightCondition) -> Option<([table::Located; 2], bool)> {
    let b = set.table(Term::ClAlpha);
    let pb = b.policy();
    let cells = [
        b.axes()[0].locate_point(fc.mach, pb),
        b.axes()[1].locate_point(fc.alpha, pb),
    ];
    let outside = cells.iter().any(|l| l.outside);
    if outside && pb == table::OutOfRange::Error {
        return None;
    }
    Some((cells, outside))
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
    #[inline]
    fn increment_slope(
        &mut self,
        term: Term,
        surface: usize,
        _delta: f64,
    ) -> Result<f64, Self::Error> {
        // Shared grids have three-axis increment tables (checked at load).
        Ok(self
            .set
            .table(term)
            .slope_last_axis(&self.inc[surface])
            .unwrap_or(0.0))
    }
    fn out_of_range(&self) -> bool {
        self.oor
    }
}

/// Shared-grid evaluation at a point with every surface at rest: the basic terms from the
/// point, the increments from the zero-deflection slices of [`TableSet::zero_slices`] at Mach
/// and α located once (no deflection is located). The same bits as [`GridTerms`] at δ = 0.
struct ZeroTerms<'a> {
    set: &'a TableSet,
    at: &'a AeroPoint,
    slices: &'a ZeroSlices,
    cells: [table::Located; 2],
    oor: bool,
}

impl<'a> ZeroTerms<'a> {
    /// None unless every deflection is zero and the set has zero slices, or when Mach or α is
    /// off-grid under an `Error` policy (the generic path then reports it).
    #[inline(always)]
    fn at_rest(set: &'a TableSet, at: &'a AeroPoint, d: &Deflections) -> Option<Self> {
        if d.aileron != 0.0 || d.flap != 0.0 || d.tail != 0.0 {
            return None;
        }
        let slices = set.zero_slices()?;
        let cells = increment_cells(set, &at.fc);
        let outside = cells.iter().any(|l| l.outside);
        if outside && set.table(Term::ClElevon).policy() == table::OutOfRange::Error {
            return None;
        }
        Some(Self {
            set,
            at,
            slices,
            cells,
            oor: at.out_of_range || outside,
        })
    }
}

impl TermSource for ZeroTerms<'_> {
    type Error = core::convert::Infallible;
    #[inline]
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error> {
        Ok(self.at.basic[term as usize])
    }
    #[inline]
    fn increment(&mut self, term: Term, _surface: usize, _delta: f64) -> Result<f64, Self::Error> {
        Ok(self
            .slices
            .table(term)
            .map_or(0.0, |t| t.interpolate_located(&self.cells)))
    }
    fn increment_slope(
        &mut self,
        term: Term,
        _surface: usize,
        _delta: f64,
    ) -> Result<f64, Self::Error> {
        let t = self.set.table(term);
        let zero = t.axes()[2].locate_point(0.0, t.policy());
        Ok(t.slope_last_axis(&[self.cells[0], self.cells[1], zero])
            .unwrap_or(0.0))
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

#[inline(always)]
fn build_with<S: TermSource>(
    s: &mut S,
    geometry: &Geometry,
    fc: &FlightCondition,
    d: &Deflections,
    want: Want,
) -> Result<Coefficients, S::Error> {
    let (re, le, rud) = (d.flap + d.aileron, d.flap - d.aileron, d.tail);
    let mut c = Coefficients::default();
    // With no aileron the two elevons sit at the same deflection: each elevon table is looked
    // up once and its value used for both (the same value, so the same bits).
    let symmetric = re == le;
    let pair = |s: &mut S, term: Term| -> Result<(f64, f64), S::Error> {
        let r = s.increment(term, 0, re)?;
        Ok(if symmetric {
            (r, r)
        } else {
            (r, s.increment(term, 1, le)?)
        })
    };
    if want != Want::Moments {
        let (l_re, l_le) = pair(s, Term::ClElevon)?;
        c.lift = s.basic(Term::ClAlpha)? + l_re + l_le;
        if want != Want::LiftAndSide {
            let (d_re, d_le) = pair(s, Term::CdElevon)?;
            c.drag = s.basic(Term::CdAlpha)? + d_re + d_le + s.increment(Term::CdRudder, 2, rud)?;
        }
        let (y_re, y_le) = pair(s, Term::CyElevon)?;
        c.side =
            s.basic(Term::CyBeta)? * fc.beta + y_re - y_le + s.increment(Term::CyRudder, 2, rud)?;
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
