//! What a valid vehicle is: the checks of a vehicle's values, the sane ranges of its mass,
//! inertia and geometry, and the typed problem each refusal reports.

use core::fmt;

use cascade_core::fmt::Num;
use rlv_aero::Geometry;

use super::{InertiaError, Vehicle};

/// The sane range of a vehicle's mass, kg: from a 1 kg model to 100 000 t (the Saturn V weighed
/// 2 900 t at lift-off). Outside it the accelerations of Eqs. (5)–(8) are meaningless.
pub const MASS_RANGE_KG: (f64, f64) = (1.0, 1e8);

/// The sane range of each principal moment of inertia, kg·m² (the default vehicle's are about
/// 6·10⁵ to 1.5·10⁶). Outside it I⁻¹ of Eq. (24) over- or underflows the rate dynamics.
pub const INERTIA_RANGE_KGM2: (f64, f64) = (1.0, 1e12);

/// The sane range of the reference area, span and chord, m (m² for the area).
pub const GEOMETRY_RANGE: (f64, f64) = (1e-3, 1e4);

/// Where a refused vehicle comes from (see [`DynamicsError::Vehicle`](crate::DynamicsError::Vehicle)):
/// a file, or code that built it and gave it to the plant's builder.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum VehicleOrigin {
    /// Read from this file (the name given to [`Vehicle::from_ron`], or the path given to
    /// [`Vehicle::load`]). Shown as the file name.
    File(String),
    /// Built in code, with this name, and refused by
    /// [`RlvPlantBuilder::build`](crate::RlvPlantBuilder::build). Shown as ``vehicle `name` ``.
    Built(String),
}

impl fmt::Display for VehicleOrigin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VehicleOrigin::File(file) => f.write_str(file),
            VehicleOrigin::Built(name) => write!(f, "vehicle `{name}`"),
        }
    }
}

/// One of the reference dimensions of the aerodynamic coefficients ([`Geometry`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceDimension {
    /// The reference area S, m².
    Area,
    /// The reference span b, m.
    Span,
    /// The reference chord c̄, m.
    Chord,
}

impl ReferenceDimension {
    /// The field of a vehicle file that holds it (`geometry.area_m2`).
    pub fn field(self) -> &'static str {
        match self {
            ReferenceDimension::Area => "geometry.area_m2",
            ReferenceDimension::Span => "geometry.span_m",
            ReferenceDimension::Chord => "geometry.chord_m",
        }
    }

    /// Each dimension with its value in `g`: area, span, chord.
    pub(crate) fn of(g: &Geometry) -> [(Self, f64); 3] {
        [
            (ReferenceDimension::Area, g.area_m2),
            (ReferenceDimension::Span, g.span_m),
            (ReferenceDimension::Chord, g.chord_m),
        ]
    }
}

/// What is wrong with a vehicle (see [`DynamicsError::Vehicle`](crate::DynamicsError::Vehicle)),
/// with the value that is wrong. The first group are the checks of a vehicle file's values as
/// written ([`Vehicle::from_file_data`]); the second, the sane ranges of a vehicle in SI, which a
/// file's vehicle passes too and the plant's builder checks for a vehicle built in code.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum VehicleProblem {
    /// The mass is not finite and positive.
    MassNotPositive {
        /// The mass as written, in the file's `mass_unit`.
        mass: f64,
    },
    /// A reference dimension is not finite and positive.
    GeometryNotPositive {
        /// Which one.
        dimension: ReferenceDimension,
        /// Its value as written, m (m² for the area).
        value: f64,
    },
    /// The inertia block is not the inertia of a physical body (boxed: the largest problem by
    /// far, and a rare one, kept out of the size of every [`DynamicsError`](crate::DynamicsError)).
    Inertia(Box<InertiaError>),
    /// The surface limit of a file is outside (0, 45] deg (beyond 45° the aerodynamic data do
    /// not apply).
    SurfaceLimitDeg {
        /// The limit as written, deg.
        limit_deg: f64,
    },
    /// A structural mode's natural frequency is not finite and positive.
    ModeFrequency {
        /// The mode's index in `modes` (from 0; the message says `mode index + 1`).
        index: usize,
        /// The frequency as written, rad/s.
        frequency_radps: f64,
    },
    /// A structural mode's damping ratio is outside [0, 1).
    ModeDamping {
        /// The mode's index in `modes` (from 0).
        index: usize,
        /// The damping ratio as written.
        damping: f64,
    },
    /// An elastic coefficient is not finite.
    ElasticNotFinite {
        /// The mode's index in `elastic.modes` (from 0).
        index: usize,
        /// The coefficient's field name (`lift_per_eta`, `n_delta[1]`).
        coefficient: &'static str,
        /// Its value.
        value: f64,
    },
    /// The mass is outside [`MASS_RANGE_KG`].
    MassOutOfRange {
        /// The mass, kg.
        mass_kg: f64,
    },
    /// A principal moment of inertia is outside [`INERTIA_RANGE_KGM2`].
    PrincipalMomentOutOfRange {
        /// The first principal moment outside the range, kg·m².
        moment_kgm2: f64,
    },
    /// A reference dimension is outside [`GEOMETRY_RANGE`].
    GeometryOutOfRange {
        /// Which one.
        dimension: ReferenceDimension,
        /// Its value, m (m² for the area).
        value: f64,
    },
    /// The surface limit is outside (0, 45°].
    SurfaceLimitOutOfRange {
        /// The limit, rad.
        limit_rad: f64,
    },
}

impl VehicleProblem {
    /// The field of a vehicle file the problem is in (`mass`, `geometry.chord_m`,
    /// `modes.damping`).
    pub fn field(&self) -> &'static str {
        match self {
            VehicleProblem::MassNotPositive { .. } | VehicleProblem::MassOutOfRange { .. } => {
                "mass"
            }
            VehicleProblem::GeometryNotPositive { dimension, .. }
            | VehicleProblem::GeometryOutOfRange { dimension, .. } => dimension.field(),
            VehicleProblem::Inertia(_) | VehicleProblem::PrincipalMomentOutOfRange { .. } => {
                "inertia"
            }
            VehicleProblem::SurfaceLimitDeg { .. }
            | VehicleProblem::SurfaceLimitOutOfRange { .. } => "surface_limit_deg",
            VehicleProblem::ModeFrequency { .. } => "modes.frequency_radps",
            VehicleProblem::ModeDamping { .. } => "modes.damping",
            VehicleProblem::ElasticNotFinite { .. } => "elastic.modes",
        }
    }
}

/// The end of both surface-limit messages.
const SURFACE_LIMIT: &str = "must be in (0, 45] deg (beyond 45° the aerodynamic data do not apply)";

impl fmt::Display for VehicleProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VehicleProblem::MassNotPositive { mass: value }
            | VehicleProblem::GeometryNotPositive { value, .. } => {
                write!(f, "{} must be finite and positive", Num(*value))
            }
            VehicleProblem::Inertia(e) => write!(f, "{e}"),
            VehicleProblem::SurfaceLimitDeg { limit_deg } => {
                write!(f, "{} {SURFACE_LIMIT}", Num(*limit_deg))
            }
            VehicleProblem::ModeFrequency {
                index,
                frequency_radps,
            } => write!(
                f,
                "mode {} (modes[{index}]): {} must be finite and positive",
                index + 1,
                Num(*frequency_radps)
            ),
            VehicleProblem::ModeDamping { index, damping } => write!(
                f,
                "mode {} (modes[{index}]): {} must be in [0, 1)",
                index + 1,
                Num(*damping)
            ),
            VehicleProblem::ElasticNotFinite {
                index,
                coefficient,
                value,
            } => write!(
                f,
                "mode {} (entry {index}): `{coefficient}` = {} must be finite",
                index + 1,
                Num(*value)
            ),
            VehicleProblem::MassOutOfRange { mass_kg } => {
                let (lo, hi) = MASS_RANGE_KG;
                write!(
                    f,
                    "{} kg is outside [{lo}, {hi:e}] kg; give the vehicle's mass in `mass_unit`",
                    short(*mass_kg)
                )
            }
            VehicleProblem::PrincipalMomentOutOfRange { moment_kgm2 } => {
                let (lo, hi) = INERTIA_RANGE_KGM2;
                write!(
                    f,
                    "a principal moment of inertia is {moment_kgm2:e} kg·m², outside [{lo}, {hi:e}] kg·m²; check the entries and `unit`"
                )
            }
            VehicleProblem::GeometryOutOfRange { value, .. } => {
                let (lo, hi) = GEOMETRY_RANGE;
                write!(
                    f,
                    "{} is outside [{lo}, {hi:e}]; give it in metres (m² for the area)",
                    short(*value)
                )
            }
            VehicleProblem::SurfaceLimitOutOfRange { limit_rad } => {
                write!(f, "{}° {SURFACE_LIMIT}", limit_rad.to_degrees())
            }
        }
    }
}

/// A number as a person reads it: plain between 10⁻³ and 10⁶, in scientific notation beyond.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The first value of `v` outside its sane range: mass, principal moments, reference geometry
/// and the surface limit. A vehicle read from a file is checked here too; a [`Vehicle`] built
/// in code is checked by the plant's builder.
pub(crate) fn sanity(v: &Vehicle) -> Result<(), VehicleProblem> {
    let within = |x: f64, (lo, hi): (f64, f64)| x.is_finite() && (lo..=hi).contains(&x);
    if !within(v.mass, MASS_RANGE_KG) {
        return Err(VehicleProblem::MassOutOfRange { mass_kg: v.mass });
    }
    let principal = v.inertia.symmetric_eigenvalues();
    if let Some(m) = principal.iter().find(|m| !within(**m, INERTIA_RANGE_KGM2)) {
        return Err(VehicleProblem::PrincipalMomentOutOfRange { moment_kgm2: *m });
    }
    for (dimension, value) in ReferenceDimension::of(&v.geometry) {
        if !within(value, GEOMETRY_RANGE) {
            return Err(VehicleProblem::GeometryOutOfRange { dimension, value });
        }
    }
    if !(v.surface_limit > 0.0 && v.surface_limit <= 45f64.to_radians()) {
        return Err(VehicleProblem::SurfaceLimitOutOfRange {
            limit_rad: v.surface_limit,
        });
    }
    Ok(())
}
