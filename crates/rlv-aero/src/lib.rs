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
//!
//! # Example: coefficients and allocation at 30 km and 2400 m/s
//!
//! The air of the [US 1976 atmosphere](atmosphere::Atmosphere::Us1976), the coefficients of the
//! default tables against the published fits, and the deflections an
//! [`Allocator`](allocation::Allocator) finds for a commanded roll moment.
//!
//! ```rust
//! use nalgebra::Vector3;
//! use rlv_aero::allocation::{moments, Allocator};
//! use rlv_aero::atmosphere::Atmosphere;
//! use rlv_aero::{AeroData, Deflections, FlightCondition, Geometry};
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let air = Atmosphere::Us1976.air(30_000.0)?;
//!     assert!((air.density - 1.841e-2).abs() < 1e-4); // kg/m³, the standard's table value
//!     let speed = 2400.0;
//!     let qbar = 0.5 * air.density * speed * speed;
//!     let fc = FlightCondition {
//!         mach: speed / air.speed_of_sound,
//!         speed,
//!         alpha: 5f64.to_radians(),
//!         beta: 0.0,
//!         rates: [0.0; 3],
//!     };
//!     let (tables, g) = (AeroData::winged_cone()?, Geometry::WINGED_CONE);
//!     let c = tables.coefficients(&g, &fc, &Deflections::default())?;
//!     let fit = AeroData::Polynomials.coefficients(&g, &fc, &Deflections::default())?;
//!     assert!(c.lift > 0.0 && (c.lift - fit.lift).abs() < 1e-3 * fit.lift.abs());
//!     // Deflections for a roll moment of 1e5 N·m on top of the trim moment.
//!     let trim = moments(&tables, &g, &fc, &Deflections::default(), qbar)?;
//!     let command = trim + Vector3::new(1e5, 0.0, 0.0);
//!     let a = Allocator::default().allocate(
//!         &tables,
//!         &g,
//!         &fc,
//!         qbar,
//!         &command,
//!         &Deflections::default(),
//!     )?;
//!     assert!(a.error.norm() < 1e-3 * command.norm() && a.deflections.aileron != 0.0);
//!     Ok(())
//! }
//! ```

pub mod allocation;
pub mod atmosphere;
pub mod compact;
pub mod database;
pub mod elastic;
pub mod ron_text;
pub mod table;
pub mod winged_cone;

mod buildup;
mod error;
mod sources;
mod values;

pub use buildup::AeroPoint;
pub use database::{DatabaseError, SchemaProblem, TableSet, ZeroSlices};
pub use error::AeroError;
pub use sources::{AeroData, SLOPE_FD_STEP};
pub use values::{Coefficients, Deflections, FlightCondition, Geometry, Term, Want};

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The default Winged-Cone database, generated from the published fits (see `data/`).
pub const WINGED_CONE_DATABASE: &str = include_str!("../data/winged-cone.aero.ron");

/// [`WINGED_CONE_DATABASE`] in the compact binary form of [`compact`], which
/// [`AeroData::winged_cone`] loads (written by `cargo xtask gen-aero`).
pub const WINGED_CONE_COMPACT: &[u8] = include_bytes!("../data/winged-cone.aero.bin");
