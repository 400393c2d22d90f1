//! The coefficient sources: interpolated tables or the published polynomials ([`AeroData`]),
//! with the entry points that evaluate coefficients and slopes from either, and the term sources
//! the build-up reads (the generic per-term look-up, the shared-grid source that locates each
//! query once, and the zero-deflection source).

use crate::buildup::{build, slopes, AeroPoint, AtPoint, TermSource, BASIC_TERMS};
use crate::database::lane;
use crate::{
    table, winged_cone, AeroError, Coefficients, DatabaseError, Deflections, FlightCondition,
    Geometry, TableSet, Term, Want, ZeroSlices, WINGED_CONE_COMPACT,
};

/// Where the term values come from.
// One per plant and never in a collection: the tables' size does not matter, and a box would
// add an indirection to every look-up.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum AeroData {
    /// Interpolated tables (the default, loaded from a database file).
    Tables(TableSet),
    /// The published Winged-Cone polynomials, evaluated directly (no range policy).
    Polynomials,
}

impl AeroData {
    /// The default Winged-Cone tables, decoded from their compact form (the same tables, bit
    /// for bit, as parsing [`WINGED_CONE_DATABASE`](crate::WINGED_CONE_DATABASE), in a small
    /// fraction of the time).
    pub fn winged_cone() -> Result<Self, DatabaseError> {
        TableSet::from_compact("winged-cone.aero.bin", WINGED_CONE_COMPACT).map(AeroData::Tables)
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
        fc.check()?;
        d.check()?;
        if let AeroData::Tables(t) = self {
            if let Some(mut grid) = GridTerms::new(t, fc, d, Groups::of(want)) {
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
        fc.check()?;
        let mut basic = [0.0; BASIC_TERMS];
        let terms = Term::ALL.iter().zip(basic.iter_mut());
        let out_of_range = match self {
            AeroData::Polynomials => {
                for (term, v) in terms {
                    *v = winged_cone::polynomial(*term, fc.mach, fc.alpha, 0.0);
                }
                false
            }
            AeroData::Tables(t) => match t.stacks().zip(basic_cells(t, fc)) {
                Some((stacks, (cells, outside))) => {
                    let forces = stacks.basic_forces.interpolate2(&cells);
                    let moments = stacks.basic_moments.interpolate2(&cells);
                    for (term, v) in terms {
                        *v = match lane(*term) {
                            (false, k) => forces[k],
                            (true, k) => moments[k],
                        };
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
        d.check()?;
        let fc = &at.fc;
        if let AeroData::Tables(t) = self {
            if let Some(mut zero) = ZeroTerms::at_rest(t, at, d) {
                return build(&mut zero, geometry, fc, d, want);
            }
            if let Some(grid) = GridTerms::at_point(t, at, d, Groups::of(want)) {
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
        d.check()?;
        let fc = &at.fc;
        if let AeroData::Tables(t) = self {
            if let Some(mut grid) = GridTerms::at_point(t, at, d, Groups::NONE) {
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

/// Finite-difference step for slopes of terms that are not tables on the shared grid, rad
/// (0.05°).
pub const SLOPE_FD_STEP: f64 = 0.05 * core::f64::consts::PI / 180.0;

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

/// Which groups of terms a shared-grid source interpolates when it is made: those of the
/// forces, of the moments, both, or none (for the slopes, which read the tables themselves).
#[derive(Debug, Clone, Copy)]
struct Groups {
    forces: bool,
    moments: bool,
}

impl Groups {
    const NONE: Groups = Groups {
        forces: false,
        moments: false,
    };

    /// What the build-up reads for `want`.
    #[inline(always)]
    fn of(want: Want) -> Self {
        Groups {
            forces: want != Want::Moments,
            moments: matches!(want, Want::Moments | Want::All),
        }
    }
}

/// Shared-grid evaluation: Mach and α located once on each grid, each deflection once, and
/// every term of a group interpolated at once from its stack ([`crate::table::Stack`]; the same
/// bits as table by table). Terms of a group not asked for read 0.
struct GridTerms<'a> {
    set: &'a TableSet,
    inc: [[table::Located; 3]; 3],
    basic_forces: [f64; 3],
    basic_moments: [f64; 8],
    /// Right and left elevon.
    elevon_forces: [[f64; 3]; 2],
    elevon_moments: [[f64; 3]; 2],
    rudder_forces: [f64; 2],
    rudder_moments: [f64; 2],
    oor: bool,
}

impl<'a> GridTerms<'a> {
    /// None when the grids are not shared, or a query is off-grid under an `Error` policy
    /// (the generic path then reports it).
    #[inline(always)]
    fn new(set: &'a TableSet, fc: &FlightCondition, d: &Deflections, g: Groups) -> Option<Self> {
        let stacks = set.stacks()?;
        let (basic, oor_b) = basic_cells(set, fc)?;
        let mut s = Self::with_cells(set, increment_cells(set, fc), d, g)?;
        if g.forces {
            s.basic_forces = stacks.basic_forces.interpolate2(&basic);
        }
        if g.moments {
            s.basic_moments = stacks.basic_moments.interpolate2(&basic);
        }
        s.oor |= oor_b;
        Some(s)
    }

    /// A source at a point whose basic terms are known: the basic cells are not located, and
    /// `basic` must not be called ([`AtPoint`] answers it).
    #[inline(always)]
    fn at_point(set: &'a TableSet, at: &AeroPoint, d: &Deflections, g: Groups) -> Option<Self> {
        Self::with_cells(set, increment_cells(set, &at.fc), d, g)
    }

    #[inline(always)]
    fn with_cells(
        set: &'a TableSet,
        [m, a]: [table::Located; 2],
        d: &Deflections,
        g: Groups,
    ) -> Option<Self> {
        let stacks = set.stacks()?;
        let pi = set.table(Term::ClElevon).policy();
        let d_axis = &set.table(Term::ClElevon).axes()[2];
        let (re, le) = (d.flap + d.aileron, d.flap - d.aileron);
        let inc = [
            [m, a, d_axis.locate_point(re, pi)],
            [m, a, d_axis.locate_point(le, pi)],
            [m, a, d_axis.locate_point(d.tail, pi)],
        ];
        let oor_i = inc.iter().any(|l| l.iter().any(|l| l.outside));
        if oor_i && pi == table::OutOfRange::Error {
            return None;
        }
        let mut s = Self {
            set,
            inc,
            basic_forces: [0.0; 3],
            basic_moments: [0.0; 8],
            elevon_forces: [[0.0; 3]; 2],
            elevon_moments: [[0.0; 3]; 2],
            rudder_forces: [0.0; 2],
            rudder_moments: [0.0; 2],
            oor: oor_i,
        };
        if g.forces {
            s.elevon_forces = elevons(&stacks.elevon_forces, &inc, re == le);
            s.rudder_forces = stacks.rudder_forces.interpolate3(&inc[2]);
        }
        if g.moments {
            s.elevon_moments = elevons(&stacks.elevon_moments, &inc, re == le);
            s.rudder_moments = stacks.rudder_moments.interpolate3(&inc[2]);
        }
        Some(s)
    }
}

/// An elevon stack at the right and left elevons' cells. With no aileron both elevons sit at
/// one deflection (`same`): one look-up serves both (the same cell, so the same bits).
#[inline(always)]
fn elevons(stack: &table::Stack<3>, inc: &[[table::Located; 3]; 3], same: bool) -> [[f64; 3]; 2] {
    let r = stack.interpolate3(&inc[0]);
    [r, if same { r } else { stack.interpolate3(&inc[1]) }]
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
    #[inline(always)]
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error> {
        Ok(match lane(term) {
            (false, k) => self.basic_forces[k],
            (true, k) => self.basic_moments[k],
        })
    }
    #[inline(always)]
    fn increment(&mut self, term: Term, surface: usize, _delta: f64) -> Result<f64, Self::Error> {
        Ok(match (surface, lane(term)) {
            (0 | 1, (false, k)) => self.elevon_forces[surface][k],
            (0 | 1, (true, k)) => self.elevon_moments[surface][k],
            (_, (false, k)) => self.rudder_forces[k],
            (_, (true, k)) => self.rudder_moments[k],
        })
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
    #[inline(always)]
    fn basic(&mut self, term: Term) -> Result<f64, Self::Error> {
        Ok(self.at.basic[term as usize])
    }
    #[inline(always)]
    fn increment(&mut self, term: Term, _surface: usize, _delta: f64) -> Result<f64, Self::Error> {
        Ok(self
            .slices
            .table(term)
            .map_or(0.0, |t| t.interpolate2(&self.cells)))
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
