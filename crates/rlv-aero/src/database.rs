//! Whole-vehicle aerodynamic databases: the RON file format and its checked loader.
//!
//! # File format
//!
//! ```ron
//! AeroDatabase(
//!     name: "winged-cone",
//!     description: "…",
//!     provenance: ["…"],                // free text, one entry per block of numbers
//!     tables: [
//!         Table(
//!             coefficient: "CL_alpha",       // one of `Term::name()`
//!             source: "NASA TM-102610 …",    // provenance of this block
//!             out_of_range: Clamp,           // Clamp | Extrapolate | Error
//!             axes: [
//!                 Axis(quantity: "mach", unit: "1", points: [2.5, 3.0, …]),
//!                 Axis(quantity: "alpha", unit: "deg", points: [-4.0, …]),
//!             ],
//!             values: [ … ],                 // row-major, last axis fastest
//!         ),
//!     ],
//! )
//! ```
//!
//! Basic terms take the axes `(mach, alpha)`; control increments `(mach, alpha, delta)`.
//! Angle axes may be in `deg` or `rad`; they are converted to radians once, here, at load.
//! Every one of the 21 terms must be present exactly once.

use serde::{Deserialize, Serialize};

use crate::compact::CompactProblem;
use crate::ron_text::{self, ParseError};
use crate::table::{Axis, OutOfRange, Stack, Table, TableError};
use crate::Term;

/// One axis as written in a database file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Axis")]
pub struct AxisFile {
    /// `mach`, `alpha` or `delta`.
    pub quantity: String,
    /// `1` for Mach; `deg` or `rad` for angles.
    pub unit: String,
    /// Breakpoints, strictly increasing.
    pub points: Vec<f64>,
}

/// One coefficient table as written in a database file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Table")]
pub struct TableFile {
    /// Which term this is (see [`Term::name`]).
    pub coefficient: String,
    /// Where the numbers come from.
    pub source: String,
    /// What the table does outside its grid.
    pub out_of_range: OutOfRange,
    /// The axes, in the order the values are laid out.
    pub axes: Vec<AxisFile>,
    /// Values, row-major (last axis fastest), dimensionless.
    pub values: Vec<f64>,
}

/// A whole database as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "AeroDatabase")]
pub struct AeroDatabaseFile {
    /// Short name.
    pub name: String,
    /// What the database describes.
    pub description: String,
    /// Provenance notes.
    pub provenance: Vec<String>,
    /// The tables.
    pub tables: Vec<TableFile>,
}

/// Why a database could not be loaded. Every variant names the file.
///
/// A variant with a cause does not repeat it in its message: the cause is its
/// [`source`](std::error::Error::source), for the caller to print after it (as `anyhow`'s
/// `{:#}` does).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatabaseError {
    /// The file could not be read.
    #[error("{file}: cannot read the aerodynamic database")]
    Io {
        /// File name.
        file: String,
        /// The IO error.
        source: std::io::Error,
    },
    /// The file is not valid RON for this format (or not UTF-8 text): the file, the line and
    /// column, the field (`tables[3].axes[0].points`) and what to write instead.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// A table is malformed.
    #[error("{file}: malformed table")]
    Table {
        /// File name.
        file: String,
        /// The table problem.
        source: TableError,
    },
    /// A table names an unknown coefficient, repeats one, or has the wrong axes or units; or
    /// terms have no table.
    #[error("{file}: {problem}")]
    Schema {
        /// File name.
        file: String,
        /// Which table, what is wrong and what is expected.
        problem: SchemaProblem,
    },
    /// A compact (binary) database is malformed: truncated, of another layout version, or not
    /// one at all (see [`crate::compact`]).
    #[error(
        "{file}: byte {offset}: {problem}; regenerate the compact form with `cargo xtask gen-aero`"
    )]
    Compact {
        /// File name.
        file: String,
        /// Where in the data the problem was found.
        offset: usize,
        /// What is wrong.
        problem: CompactProblem,
    },
}

/// What is wrong with the tables of a database (see [`DatabaseError::Schema`]). Each names
/// the table (or the missing terms) and says what is expected.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum SchemaProblem {
    /// A table's `coefficient` is none of the terms' names ([`Term::name`]).
    UnknownCoefficient {
        /// The name as written, cut to [`ron_text::ECHO_MAX`] characters.
        coefficient: String,
    },
    /// A second table of a term.
    Repeated {
        /// The term.
        term: Term,
    },
    /// A table's axes are not the quantities its term needs, in order.
    WrongAxes {
        /// The table's term.
        term: Term,
        /// The quantities of its axes as written, each cut to [`ron_text::ECHO_MAX`]
        /// characters.
        got: Vec<String>,
        /// The quantities the term needs: `mach`, `alpha` and, for a control increment,
        /// `delta`.
        expected: &'static [&'static str],
    },
    /// An axis is in a unit its quantity cannot be in.
    WrongUnit {
        /// The table's term.
        term: Term,
        /// The axis's quantity (`mach`, `alpha` or `delta`).
        quantity: String,
        /// The unit as written, cut to [`ron_text::ECHO_MAX`] characters.
        unit: String,
    },
    /// Terms have no table (a database needs every one of [`Term::ALL`]).
    Missing {
        /// The terms without a table, in [`Term::ALL`] order.
        terms: Vec<Term>,
    },
}

impl core::fmt::Display for SchemaProblem {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SchemaProblem::UnknownCoefficient { coefficient } => write!(
                f,
                "table `{coefficient}`: unknown coefficient; expected one of {}",
                Term::ALL.map(|t| t.name()).join(", ")
            ),
            SchemaProblem::Repeated { term } => {
                write!(f, "table `{}`: appears twice; keep one", term.name())
            }
            SchemaProblem::WrongAxes {
                term,
                got,
                expected,
            } => write!(
                f,
                "table `{}`: axes are {got:?}; this term needs {expected:?}",
                term.name()
            ),
            SchemaProblem::WrongUnit {
                term,
                quantity,
                unit,
            } => write!(
                f,
                "table `{}`: axis `{quantity}` has unit `{unit}`; use \"1\" for mach, \"deg\" or \"rad\" for angles",
                term.name()
            ),
            SchemaProblem::Missing { terms } => write!(
                f,
                "table `{}`: missing; a database needs every term",
                terms.iter().map(|t| t.name()).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

/// A loaded database: one checked table per [`Term`], axes in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSet {
    name: String,
    tables: Vec<Table>,
    zero: Option<ZeroSlices>,
    /// Some exactly when the grids are shared.
    stacks: Option<Stacks>,
}

/// The tables of a shared-grid database stacked by what the build-up asks together (see
/// [`crate::table::Stack`]): the force terms and the moment terms, basic, of an elevon and of
/// the rudder, in the lane order of [`lane`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stacks {
    /// CL_α, CD_α, CY_β.
    pub basic_forces: Stack<3>,
    /// Cm_α, Cl_β, Cl_p, Cl_r, Cm_q, Cn_r, Cn_p, Cn_β.
    pub basic_moments: Stack<8>,
    /// CL_δ, CD_δ, CY_δ.
    pub elevon_forces: Stack<3>,
    /// Cl_δ, Cm_δ, Cn_δ.
    pub elevon_moments: Stack<3>,
    /// CD_δr, CY_δr.
    pub rudder_forces: Stack<2>,
    /// Cl_δr, Cn_δr.
    pub rudder_moments: Stack<2>,
}

/// Where a term sits in [`Stacks`]: whether in a moment stack, and its lane.
#[inline(always)]
pub(crate) const fn lane(term: Term) -> (bool, usize) {
    match term {
        Term::ClAlpha | Term::ClElevon | Term::CdRudder => (false, 0),
        Term::CdAlpha | Term::CdElevon | Term::CyRudder => (false, 1),
        Term::CyBeta | Term::CyElevon => (false, 2),
        Term::CmAlpha | Term::CRollElevon | Term::CRollRudder => (true, 0),
        Term::CRollBeta | Term::CmElevon | Term::CnRudder => (true, 1),
        Term::CRollP | Term::CnElevon => (true, 2),
        Term::CRollR => (true, 3),
        Term::CmQ => (true, 4),
        Term::CnR => (true, 5),
        Term::CnP => (true, 6),
        Term::CnBeta => (true, 7),
    }
}

impl Stacks {
    fn of(tables: &[Table]) -> Option<Self> {
        let t = |term: Term| &tables[term as usize];
        use Term::*;
        Some(Self {
            basic_forces: Stack::of([t(ClAlpha), t(CdAlpha), t(CyBeta)])?,
            basic_moments: Stack::of([
                t(CmAlpha),
                t(CRollBeta),
                t(CRollP),
                t(CRollR),
                t(CmQ),
                t(CnR),
                t(CnP),
                t(CnBeta),
            ])?,
            elevon_forces: Stack::of([t(ClElevon), t(CdElevon), t(CyElevon)])?,
            elevon_moments: Stack::of([t(CRollElevon), t(CmElevon), t(CnElevon)])?,
            rudder_forces: Stack::of([t(CdRudder), t(CyRudder)])?,
            rudder_moments: Stack::of([t(CRollRudder), t(CnRudder)])?,
        })
        .filter(|s| s.basic_forces.axes() == 2 && s.elevon_forces.axes() == 3)
    }
}

/// The increment tables at zero deflection (see [`TableSet::zero_slices`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroSlices {
    /// One two-axis table per increment term, in [`Term::ALL`] order from [`Term::ClElevon`].
    tables: Vec<Table>,
}

impl ZeroSlices {
    /// The slice of an increment term (None for a deflection-independent term).
    #[inline]
    pub fn table(&self, term: Term) -> Option<&Table> {
        (term as usize)
            .checked_sub(Term::ClElevon as usize)
            .and_then(|k| self.tables.get(k))
    }
}

impl TableSet {
    /// Parses and checks a database from RON text; `file` names it in errors.
    pub fn from_ron(file: &str, text: &str) -> Result<Self, DatabaseError> {
        let parsed: AeroDatabaseFile = ron_text::from_str(text).map_err(|e| e.in_file(file))?;
        Self::from_file_data(file, parsed)
    }

    /// Decodes and checks a database in the compact binary form of [`crate::compact`] (how the
    /// default database is embedded); `file` names it in errors. The tables equal, bit for bit,
    /// those of the RON text the compact form was made from.
    pub fn from_compact(file: &str, bytes: &[u8]) -> Result<Self, DatabaseError> {
        Self::from_file_data(file, crate::compact::decode(file, bytes)?)
    }

    /// Reads, parses and checks a database file.
    pub fn load(path: &std::path::Path) -> Result<Self, DatabaseError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| DatabaseError::Io {
            file: file.clone(),
            source,
        })?;
        let text = ron_text::utf8(&bytes).map_err(|e| e.in_file(file.as_str()))?;
        Self::from_ron(&file, text)
    }

    /// Checks parsed file data and converts angle axes to radians.
    pub fn from_file_data(file: &str, data: AeroDatabaseFile) -> Result<Self, DatabaseError> {
        let mut slots: Vec<Option<Table>> = vec![None; Term::ALL.len()];
        for tf in data.tables {
            let schema = |problem: SchemaProblem| DatabaseError::Schema {
                file: file.to_owned(),
                problem,
            };
            let term = Term::from_name(&tf.coefficient).ok_or_else(|| {
                schema(SchemaProblem::UnknownCoefficient {
                    coefficient: ron_text::shorten(&tf.coefficient),
                })
            })?;
            if slots[term as usize].is_some() {
                return Err(schema(SchemaProblem::Repeated { term }));
            }
            let expected: &'static [&'static str] = if term.has_delta() {
                &["mach", "alpha", "delta"]
            } else {
                &["mach", "alpha"]
            };
            let got: Vec<String> = tf
                .axes
                .iter()
                .map(|a| ron_text::shorten(&a.quantity))
                .collect();
            if got != expected {
                return Err(schema(SchemaProblem::WrongAxes {
                    term,
                    got,
                    expected,
                }));
            }
            let mut axes = Vec::with_capacity(tf.axes.len());
            for a in &tf.axes {
                let scale = match (a.quantity.as_str(), a.unit.as_str()) {
                    ("mach", "1") => 1.0,
                    ("alpha" | "delta", "deg") => core::f64::consts::PI / 180.0,
                    ("alpha" | "delta", "rad") => 1.0,
                    (q, u) => {
                        return Err(schema(SchemaProblem::WrongUnit {
                            term,
                            quantity: q.to_owned(),
                            unit: ron_text::shorten(u),
                        }))
                    }
                };
                let points = a.points.iter().map(|p| p * scale).collect();
                axes.push(
                    Axis::new(&tf.coefficient, &a.quantity, points).map_err(|source| {
                        DatabaseError::Table {
                            file: file.to_owned(),
                            source,
                        }
                    })?,
                );
            }
            let table = Table::new(&tf.coefficient, axes, tf.values, tf.out_of_range).map_err(
                |source| DatabaseError::Table {
                    file: file.to_owned(),
                    source,
                },
            )?;
            slots[term as usize] = Some(table);
        }
        let missing: Vec<Term> = Term::ALL
            .into_iter()
            .filter(|t| slots[*t as usize].is_none())
            .collect();
        if !missing.is_empty() {
            return Err(DatabaseError::Schema {
                file: file.to_owned(),
                problem: SchemaProblem::Missing { terms: missing },
            });
        }
        let tables: Vec<Table> = slots.into_iter().flatten().collect();
        let same = |first: Term, pick: fn(&Term) -> bool| {
            Term::ALL
                .iter()
                .filter(|t| pick(t))
                .all(|t| tables[*t as usize].same_grid(&tables[first as usize]))
        };
        let shared =
            same(Term::ClAlpha, |t| !t.has_delta()) && same(Term::ClElevon, |t| t.has_delta());
        let zero = shared.then(|| zero_slices(&tables)).flatten();
        let stacks = shared.then(|| Stacks::of(&tables)).flatten();
        Ok(Self {
            name: data.name,
            tables,
            zero,
            stacks,
        })
    }

    /// The database name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether all basic tables share one grid and all increment tables another (then each
    /// coefficient evaluation locates Mach and α once).
    pub fn shared_grids(&self) -> bool {
        self.stacks.is_some()
    }

    /// The increment tables at zero deflection, for the model terms of Eqs. (23)–(25), which are
    /// evaluated with the surfaces at rest: on shared grids whose deflection axis spans δ = 0
    /// (see [`Table::slice_last_axis`]). Interpolating a slice at
    /// (Mach, α) gives the same bits as the increment table at (Mach, α, 0).
    pub fn zero_slices(&self) -> Option<&ZeroSlices> {
        self.zero.as_ref()
    }

    /// The stacked tables of a shared-grid database.
    #[inline]
    pub(crate) fn stacks(&self) -> Option<&Stacks> {
        self.stacks.as_ref()
    }

    /// The table of one term.
    pub fn table(&self, term: Term) -> &Table {
        &self.tables[term as usize]
    }
}

/// The zero-deflection slices of the increment tables, if δ = 0 is on every deflection axis.
fn zero_slices(tables: &[Table]) -> Option<ZeroSlices> {
    let tables = tables
        .iter()
        .zip(Term::ALL)
        .filter(|(_, term)| term.has_delta())
        .map(|(t, _)| match t.slice_last_axis(0.0) {
            Some((slice, false)) => Some(slice),
            _ => None,
        })
        .collect::<Option<Vec<Table>>>()?;
    Some(ZeroSlices { tables })
}
