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

//!
//! Code map: the value types a query is made with and answered in (`values.rs`), where the
//! term values come from (`sources.rs`: [`AeroData`], tables or polynomials, and its evaluation
//! entry points), and how terms become coefficients (`buildup.rs`: the build-up and the shared
//! [`AeroPoint`]). Every public item is re-exported at the crate root.

pub mod allocation;
pub mod atmosphere;
pub mod database;
pub mod elastic;
pub mod table;
pub mod winged_cone;

mod buildup;
mod error;
mod sources;
mod values;

pub use buildup::AeroPoint;
pub use database::{DatabaseError, TableSet, ZeroSlices};
pub use error::AeroError;
pub use sources::{AeroData, SLOPE_FD_STEP};
pub use values::{Coefficients, Deflections, FlightCondition, Geometry, Term, Want};

/// The default Winged-Cone database, generated from the published fits (see `data/`).
pub const WINGED_CONE_DATABASE: &str = include_str!("../data/winged-cone.aero.ron");
