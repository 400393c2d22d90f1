//! The model's domain: where the aerodynamic tables hold, what a scenario may do outside them,
//! and how often a run left them.
//!
//! - [`DomainPolicy`]: the scenario's `domain` option. With [`DomainPolicy::Refuse`] (the
//!   default) a scenario whose initial state, commands or deflection limits leave the grid of
//!   an aerodynamic table is refused when it is built; with [`DomainPolicy::Clamp`] it is
//!   accepted and each table applies its own out-of-range policy (the default tables clamp).
//! - [`AeroGrid`]: the extent of every table on its Mach, α and deflection axes, read once from
//!   the aerodynamic data ([`rlv_aero::table::Axis::range`]). No table has a β axis: sideslip
//!   enters the build-up linearly (C_Y = CY_β β + …), so β is limited only by the singularity
//!   of Eqs. (12), (14) and (23).
//! - [`GridProbe`]: a probe that counts, at every sample, the samples whose Mach, α or
//!   deflections are off each table's grid, and the first time it happened; the counts are the
//!   summary's `domain` ([`DomainReport`]). It checks the state and input of each sample, not
//!   each RK4 stage.
//! - [`wrap_deg`]: bank, heading and longitude are wrapped to (−180°, 180°] at load.

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_aero::{AeroData, Deflections, Term};
use rlv_dynamics::{idx, RlvInput, RlvPlant, State};
use serde::{Deserialize, Serialize};

/// What a scenario does when its initial state, commands or deflection limits leave the grid of
/// an aerodynamic table (the scenario's `domain` field).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DomainPolicy {
    /// Refuse the scenario when it is built, naming the field, the table and its grid.
    #[default]
    Refuse,
    /// Accept it: each table applies its own out-of-range policy (the default Winged-Cone
    /// tables clamp to their edges). The run counts the samples off the grid either way.
    Clamp,
}

/// An axis of the aerodynamic tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GridAxis {
    /// Mach number (axis 0 of every table).
    Mach,
    /// Angle of attack α (axis 1).
    Alpha,
    /// Surface deflection δ (axis 2 of the increment tables).
    Delta,
}

impl GridAxis {
    const ALL: [GridAxis; 3] = [GridAxis::Mach, GridAxis::Alpha, GridAxis::Delta];

    /// A value on this axis as a person reads it: Mach as is, angles in degrees.
    fn show(self, v: f64) -> String {
        let fixed = |x: f64| {
            if x.abs() < 1e6 {
                format!("{x:.4}")
            } else {
                format!("{x:.4e}")
            }
        };
        match self {
            GridAxis::Mach => fixed(v),
            GridAxis::Alpha | GridAxis::Delta => format!("{}°", fixed(v.to_degrees())),
        }
    }
}

/// Which deflection an increment table is looked up at (`buildup.rs`: δ_RE = δ_f + δ_a and
/// δ_LE = δ_f − δ_a for the elevon tables, δ_r = δ_t for the rudder's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Surface {
    /// A basic term: no deflection axis.
    None,
    /// An elevon term, looked up at both elevons.
    Elevons,
    /// A rudder term.
    Rudder,
}

impl Surface {
    fn of(term: Term) -> Self {
        match term {
            Term::CdRudder | Term::CyRudder | Term::CRollRudder | Term::CnRudder => Surface::Rudder,
            t if t.has_delta() => Surface::Elevons,
            _ => Surface::None,
        }
    }

    /// The deflections this table is looked up at, rad (a rudder table's twice; 0 for a basic
    /// term, which has no deflection axis).
    fn deflections(self, d: &Deflections) -> [f64; 2] {
        match self {
            Surface::None => [0.0; 2],
            Surface::Elevons => [d.flap + d.aileron, d.flap - d.aileron],
            Surface::Rudder => [d.tail; 2],
        }
    }

    /// The largest |deflection| this table is looked up at when each surface is held within
    /// `limit` (rad): an elevon carries flap and aileron together.
    fn extent(self, limit: f64) -> f64 {
        match self {
            Surface::None => 0.0,
            Surface::Elevons => 2.0 * limit,
            Surface::Rudder => limit,
        }
    }
}

/// One table's grid: its range on each axis it has.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TableGrid {
    name: &'static str,
    ranges: [Option<(f64, f64)>; 3],
    surface: Surface,
}

impl TableGrid {
    fn range(&self, axis: GridAxis) -> Option<(f64, f64)> {
        self.ranges[axis as usize]
    }

    /// Whether a sample at `mach`, `alpha` (rad) and deflections `d` is off this table's grid
    /// on each axis (Mach, α, the deflection it is looked up at).
    fn outside(&self, mach: f64, alpha: f64, d: &Deflections) -> [bool; 3] {
        let [d0, d1] = self.surface.deflections(d);
        [
            off(self.range(GridAxis::Mach), mach),
            off(self.range(GridAxis::Alpha), alpha),
            off(self.range(GridAxis::Delta), d0) || off(self.range(GridAxis::Delta), d1),
        ]
    }
}

/// The grids of every aerodynamic table, in SI (Mach, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct AeroGrid {
    tables: Vec<TableGrid>,
    /// The intersection of every table's range on each axis (Mach, α, an elevon's deflection,
    /// the rudder's): a sample inside all four is on every grid.
    common: [(f64, f64); 4],
}

/// A value, or an interval of values, off a table's grid: which table, which axis, and both
/// extents, for a message.
#[derive(Debug, Clone, PartialEq)]
pub struct OffGrid {
    /// The table (its name in database files).
    pub table: &'static str,
    /// The axis.
    pub axis: GridAxis,
    /// The values asked for, [lo, hi] (lo = hi for a single value).
    pub asked: (f64, f64),
    /// The table's grid on that axis.
    pub grid: (f64, f64),
}

impl std::fmt::Display for OffGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.axis;
        let asked = if self.asked.0 == self.asked.1 {
            a.show(self.asked.0)
        } else {
            format!("[{}, {}]", a.show(self.asked.0), a.show(self.asked.1))
        };
        let (name, axis) = match a {
            GridAxis::Mach => ("Mach", "Mach"),
            GridAxis::Alpha => ("α", "α"),
            GridAxis::Delta => ("the deflection", "deflection"),
        };
        write!(
            f,
            "{name} = {asked} is outside the {axis} grid [{}, {}] of the aerodynamic table `{}`",
            a.show(self.grid.0),
            a.show(self.grid.1),
            self.table
        )
    }
}

impl AeroGrid {
    /// The grids of a database's tables; None for the polynomials, which have no grid.
    pub fn of(aero: &AeroData) -> Option<Self> {
        let AeroData::Tables(set) = aero else {
            return None;
        };
        let tables = Term::ALL
            .iter()
            .map(|term| {
                let axes = set.table(*term).axes();
                let mut ranges = [None; 3];
                for (slot, axis) in ranges.iter_mut().zip(axes) {
                    *slot = Some(axis.range());
                }
                TableGrid {
                    name: term.name(),
                    ranges,
                    surface: Surface::of(*term),
                }
            })
            .collect();
        Some(Self::of_tables(tables))
    }

    /// The grid of these tables, with their intersection.
    fn of_tables(tables: Vec<TableGrid>) -> Self {
        let mut common = [(f64::NEG_INFINITY, f64::INFINITY); 4];
        for t in &tables {
            if t.surface == Surface::None && off(t.range(GridAxis::Delta), 0.0) {
                // A basic table with a deflection axis that does not hold 0 (looked up there):
                // off its grid at every sample, which only the table-by-table count reports.
                common[0] = (f64::INFINITY, f64::NEG_INFINITY);
                continue;
            }
            // The deflection slot: an elevon's, the rudder's, or none for a basic table
            // (looked up at 0, inside its range if it has one: above).
            let delta_slot = match t.surface {
                Surface::Elevons => Some(2),
                Surface::Rudder => Some(3),
                Surface::None => None,
            };
            let axes = [
                (Some(0), GridAxis::Mach),
                (Some(1), GridAxis::Alpha),
                (delta_slot, GridAxis::Delta),
            ];
            for (slot, axis) in axes {
                if let (Some(slot), Some((lo, hi))) = (slot, t.range(axis)) {
                    let c = &mut common[slot];
                    *c = (c.0.max(lo), c.1.min(hi));
                }
            }
        }
        Self { tables, common }
    }

    /// Whether a sample at `mach`, `alpha` (rad) and deflections `d` is on every table's grid
    /// (false for a NaN).
    #[inline]
    fn on_every_grid(&self, mach: f64, alpha: f64, d: &Deflections) -> bool {
        let within = |(lo, hi): (f64, f64), v: f64| v >= lo && v <= hi;
        let [m, a, e, r] = self.common;
        within(m, mach)
            && within(a, alpha)
            && within(e, d.flap + d.aileron)
            && within(e, d.flap - d.aileron)
            && within(r, d.tail)
    }

    /// The first table whose grid on `axis` does not hold all of [lo, hi].
    pub fn first_outside(&self, axis: GridAxis, lo: f64, hi: f64) -> Option<OffGrid> {
        self.tables.iter().find_map(|t| {
            let (glo, ghi) = t.range(axis)?;
            (!(lo >= glo && hi <= ghi)).then_some(OffGrid {
                table: t.name,
                axis,
                asked: (lo, hi),
                grid: (glo, ghi),
            })
        })
    }

    /// The first increment table whose deflection grid does not hold every deflection it is
    /// looked up at with each surface within `limit` (rad).
    pub fn first_outside_deflection(&self, limit: f64) -> Option<OffGrid> {
        self.tables.iter().find_map(|t| {
            let (glo, ghi) = t.range(GridAxis::Delta)?;
            let e = t.surface.extent(limit);
            (!(-e >= glo && e <= ghi)).then_some(OffGrid {
                table: t.name,
                axis: GridAxis::Delta,
                asked: (-e, e),
                grid: (glo, ghi),
            })
        })
    }
}

/// Samples off one table's grid on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Tally {
    samples: u64,
    first_t: f64,
}

/// The probe that counts the samples off each table's grid (see the module's documentation):
/// a [`GridCount`] shown every sample with the plant it borrows.
pub struct GridProbe<'a> {
    plant: &'a RlvPlant,
    count: GridCount,
}

impl<'a> GridProbe<'a> {
    /// A probe for the tables of `plant`'s aerodynamic data (one that counts nothing for the
    /// polynomials).
    pub fn new(plant: &'a RlvPlant) -> Self {
        Self {
            plant,
            count: GridCount::new(plant),
        }
    }

    /// What the run saw, for the summary.
    pub fn report(&self, policy: DomainPolicy) -> DomainReport {
        self.count.report(policy)
    }
}

/// The counts of samples off each table's grid, kept apart from the plant they are counted
/// against (for a caller that owns the plant elsewhere, as a simulation stepped from outside
/// does). Its buffers are sized before the run; a sample allocates nothing.
#[derive(Debug, Clone)]
pub struct GridCount {
    grid: Option<AeroGrid>,
    tallies: Vec<[Tally; 3]>,
}

impl GridCount {
    /// Counts for the tables of `plant`'s aerodynamic data (nothing for the polynomials).
    pub fn new(plant: &RlvPlant) -> Self {
        let grid = AeroGrid::of(plant.aero());
        let n = grid.as_ref().map_or(0, |g| g.tables.len());
        Self {
            grid,
            tallies: vec![[Tally::default(); 3]; n],
        }
    }

    /// What the samples counted so far saw, for the summary.
    pub fn report(&self, policy: DomainPolicy) -> DomainReport {
        let Some(grid) = &self.grid else {
            return DomainReport {
                policy,
                gridded: false,
                out_of_grid: Vec::new(),
            };
        };
        let out_of_grid = grid
            .tables
            .iter()
            .zip(&self.tallies)
            .flat_map(|(t, tallies)| {
                GridAxis::ALL
                    .iter()
                    .zip(tallies)
                    .filter(|(_, c)| c.samples > 0)
                    .map(|(axis, c)| OutOfGrid {
                        table: t.name.to_owned(),
                        axis: *axis,
                        samples: c.samples,
                        first_t_s: c.first_t,
                    })
            })
            .collect();
        DomainReport {
            policy,
            gridded: true,
            out_of_grid,
        }
    }
}

/// Whether `v` is off `range` (a NaN is off every grid).
#[inline]
fn off(range: Option<(f64, f64)>, v: f64) -> bool {
    range.is_some_and(|(lo, hi)| !(v >= lo && v <= hi))
}

impl Probe<State, RlvInput> for GridProbe<'_> {
    #[inline]
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.count.count(self.plant, r);
        Ok(Flow::Continue)
    }
}

impl GridCount {
    /// Counts the sample `r` of a run of `plant` (the plant whose data gave these counts).
    #[inline]
    pub fn count(&mut self, plant: &RlvPlant, r: &Record<State, RlvInput>) {
        let Some(grid) = &self.grid else {
            return;
        };
        // An altitude the atmosphere cannot evaluate stops the run at this sample anyway.
        let Ok(air) = plant.air_data(r.x[idx::H], r.x[idx::V]) else {
            return;
        };
        let alpha = r.x[idx::ALPHA];
        if grid.on_every_grid(air.mach, alpha, &r.input.deflections) {
            return;
        }
        for (t, tallies) in grid.tables.iter().zip(self.tallies.iter_mut()) {
            let outside = t.outside(air.mach, alpha, &r.input.deflections);
            for (c, out) in tallies.iter_mut().zip(outside) {
                if out {
                    if c.samples == 0 {
                        c.first_t = r.t;
                    }
                    c.samples += 1;
                }
            }
        }
    }
}

/// The samples of a run off one table's grid on one axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutOfGrid {
    /// The table (its name in database files, e.g. `CL_alpha`).
    pub table: String,
    /// The axis: `mach`, `alpha` or `delta`.
    pub axis: GridAxis,
    /// Samples whose state (Mach, α) or input (the deflection the table is looked up at) was off
    /// the grid on that axis.
    pub samples: u64,
    /// The time of the first such sample, s.
    pub first_t_s: f64,
}

/// The summary's `domain`: the scenario's policy and the samples off each table's grid.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DomainReport {
    /// The scenario's `domain` policy.
    pub policy: DomainPolicy,
    /// Whether the aerodynamic data have a grid (tables; false for the polynomials, which are
    /// evaluated anywhere and counted nowhere).
    pub gridded: bool,
    /// One entry per table and axis left at least once (empty: the run stayed on every grid).
    pub out_of_grid: Vec<OutOfGrid>,
}

/// A number as a person reads it: plain between 10⁻³ and 10⁶, in scientific notation beyond
/// (`1e300`, not three hundred digits).
pub(crate) fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// An angle in degrees wrapped to (−180°, 180°]; a value already there is returned unchanged,
/// to the bit.
pub fn wrap_deg(v: f64) -> f64 {
    if v > -180.0 && v <= 180.0 {
        return v;
    }
    let w = v.rem_euclid(360.0);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wrapping: the identity inside (−180, 180], whole turns removed outside.
    #[test]
    fn angles_wrap_to_the_half_open_turn() {
        let cases = [
            (0.0, 0.0),
            (-5.46, -5.46),
            (180.0, 180.0),
            (-180.0, 180.0),
            (3600.0, 0.0),
            (-3600.0, 0.0),
            (190.0, -170.0),
            (-190.0, 170.0),
            (540.0, 180.0),
            (725.5, 5.5),
        ];
        for (v, want) in cases {
            let got = wrap_deg(v);
            assert!((got - want).abs() < 1e-9, "{v} → {got}, want {want}");
            assert!(got > -180.0 && got <= 180.0, "{v} → {got}");
        }
        assert_eq!(wrap_deg(-5.46).to_bits(), (-5.46f64).to_bits());
    }

    /// The default tables: Mach 2.5–24, α −4°–12°, δ ±40°; an elevon carries twice the limit.
    #[test]
    fn the_default_grid_and_its_first_violations() {
        let grid = AeroGrid::of(&AeroData::winged_cone().unwrap()).unwrap();
        assert_eq!(grid.first_outside(GridAxis::Mach, 2.5, 24.0), None);
        assert_eq!(grid.first_outside(GridAxis::Alpha, -0.0698, 0.2094), None);
        let e = grid.first_outside(GridAxis::Alpha, 0.0, 89.99f64.to_radians());
        let e = e.unwrap();
        assert_eq!((e.table, e.axis), ("CL_alpha", GridAxis::Alpha));
        assert!(
            e.to_string()
                .contains("[0.0000°, 89.9900°] is outside the α grid [-4.0000°, 12.0000°]"),
            "{e}"
        );
        assert_eq!(grid.first_outside_deflection(20f64.to_radians()), None);
        let e = grid.first_outside_deflection(21f64.to_radians()).unwrap();
        assert_eq!((e.table, e.axis), ("CL_de", GridAxis::Delta));
        assert!(AeroGrid::of(&AeroData::Polynomials).is_none());
    }

    /// Whether any table of `grid` is off its grid at the sample, table by table (what the
    /// probe's slow path counts).
    fn off_some_table(grid: &AeroGrid, mach: f64, alpha: f64, d: &Deflections) -> bool {
        grid.tables
            .iter()
            .any(|t| t.outside(mach, alpha, d).contains(&true))
    }

    proptest::proptest! {
        /// The probe's fast path (every grid's intersection) says "on every grid" exactly when
        /// no table is off its grid, for grids whose tables differ in range (a basic table
        /// with a deflection axis among them) and the default database.
        #[test]
        fn the_fast_path_agrees_with_the_table_by_table_count(
            ranges in proptest::collection::vec((-2.0f64..2.0, 0.0f64..3.0), 12),
            mach in -1.0f64..4.0,
            alpha in -2.5f64..2.5,
            (flap, aileron, tail) in (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0),
        ) {
            let range = |k: usize| Some((ranges[k].0, ranges[k].0 + ranges[k].1));
            let table = |k: usize, surface: Surface, delta: bool| TableGrid {
                name: "t",
                ranges: [range(k), range(k + 1), delta.then(|| range(k + 2)).flatten()],
                surface,
            };
            let tables = [
                table(0, Surface::None, false),
                table(3, Surface::Elevons, true),
                table(6, Surface::Rudder, true),
                table(9, Surface::None, true),
            ];
            let d = Deflections { aileron, flap, tail };
            let default = AeroGrid::of(&AeroData::winged_cone().unwrap()).unwrap();
            for n in 1..=tables.len() {
                let grid = AeroGrid::of_tables(tables[..n].to_vec());
                proptest::prop_assert_eq!(
                    grid.on_every_grid(mach, alpha, &d),
                    !off_some_table(&grid, mach, alpha, &d)
                );
            }
            proptest::prop_assert_eq!(
                default.on_every_grid(mach, alpha, &d),
                !off_some_table(&default, mach, alpha, &d)
            );
        }
    }
}
