//! Helpers shared by this crate's integration tests.

use rlv_aero::AeroData;

pub use cascade_core::fmt::chain;

/// One degree in radians.
pub const DEG: f64 = core::f64::consts::PI / 180.0;

/// Both sources of the coefficients, named: the default tables on their shared grid and the
/// polynomials they were generated from.
pub fn sources() -> [(&'static str, AeroData); 2] {
    [
        ("tables", AeroData::winged_cone().unwrap()),
        ("polynomials", AeroData::Polynomials),
    ]
}
