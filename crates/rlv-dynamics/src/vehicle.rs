//! The vehicle: mass, inertia, geometry, elastic modes and their aero-elastic coefficients,
//! read from a RON file whose units are stated and converted once, here.

use cascade_core::fmt::Num;
use cascade_core::Mat3;
use rlv_aero::elastic::ElasticAero;
use rlv_aero::ron_text;
use rlv_aero::Geometry;
use serde::{Deserialize, Serialize};

use crate::DynamicsError;

mod checks;
pub(crate) use checks::sanity;
pub use checks::{
    ReferenceDimension, VehicleOrigin, VehicleProblem, GEOMETRY_RANGE, INERTIA_RANGE_KGM2,
    MASS_RANGE_KG,
};

/// The default vehicle file (Winged-Cone aerodynamics, X-33 inertia, assumed elasticity).
pub const WINGED_CONE_VEHICLE: &str = include_str!("../data/winged-cone.vehicle.ron");

/// Unit of the inertia entries in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum InertiaUnit {
    /// kg·m².
    KgM2,
    /// slug·ft² (1 slug·ft² = 1.355 817 9 kg·m²), as printed in the paper.
    SlugFt2,
}

/// Unit of mass in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MassUnit {
    /// kg.
    Kg,
    /// slug (14.593 903 kg).
    Slug,
}

/// Inertia as written in a vehicle file (products of inertia with the −I_xz convention of
/// Eq. (24): the matrix is [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaFile {
    /// The unit of every entry below.
    pub unit: InertiaUnit,
    /// Roll moment of inertia I_xx.
    pub ixx: f64,
    /// Pitch moment of inertia I_yy.
    pub iyy: f64,
    /// Yaw moment of inertia I_zz.
    pub izz: f64,
    /// Product of inertia I_xz (entered as −I_xz in the matrix).
    pub ixz: f64,
    /// Product of inertia I_xy (entered as −I_xy in the matrix).
    pub ixy: f64,
    /// Product of inertia I_yz (entered as −I_yz in the matrix).
    pub iyz: f64,
}

/// One structural bending mode as written in a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeFile {
    /// Natural frequency ω_fi, rad/s.
    pub frequency_radps: f64,
    /// Structural damping ratio ξ_i.
    pub damping: f64,
}

/// A vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Vehicle")]
pub struct VehicleFile {
    /// The vehicle's name.
    pub name: String,
    /// Where each block of numbers comes from.
    pub provenance: Vec<String>,
    /// The unit of `mass`.
    pub mass_unit: MassUnit,
    /// Mass, in `mass_unit`.
    pub mass: f64,
    /// Inertia about the body axes, Eq. (24).
    pub inertia: InertiaFile,
    /// Reference geometry of the aerodynamic coefficients, SI.
    pub geometry: Geometry,
    /// Surface position limit, deg (the same for δ_a, δ_f, δ_t).
    pub surface_limit_deg: f64,
    /// The three bending modes of Eq. (1).
    pub modes: [ModeFile; 3],
    /// The elastic aerodynamic data of Eq. (2) and Remark 1.
    pub elastic: ElasticAero,
}

/// A structural mode in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// ω_fi, rad/s.
    pub frequency: f64,
    /// ξ_i.
    pub damping: f64,
}

/// A checked vehicle, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Inertia matrix I of Eq. (24), kg·m².
    pub inertia: Mat3,
    /// Reference geometry.
    pub geometry: Geometry,
    /// Surface position limit, rad.
    pub surface_limit: f64,
    /// The three retained modes of Eq. (1).
    pub modes: [Mode; 3],
    /// Elastic generalized-force coefficients and increments (Eq. (2), Remark 1).
    pub elastic: ElasticAero,
}

const SLUG_FT2: f64 = 1.355_817_9;
const SLUG: f64 = 14.593_903;

impl Vehicle {
    /// The default vehicle.
    pub fn winged_cone() -> Result<Self, DynamicsError> {
        Self::from_ron("winged-cone.vehicle.ron", WINGED_CONE_VEHICLE)
    }

    /// Parses and checks a vehicle file; `file` names it in errors.
    pub fn from_ron(file: &str, text: &str) -> Result<Self, DynamicsError> {
        let f: VehicleFile = ron_text::from_str(text).map_err(|e| e.in_file(file))?;
        Self::from_file_data(file, &f)
    }

    /// Reads a vehicle file from disk.
    pub fn load(path: &std::path::Path) -> Result<Self, DynamicsError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| DynamicsError::VehicleRead {
            file: file.clone(),
            source,
        })?;
        let text = ron_text::utf8(&bytes).map_err(|e| e.in_file(file.as_str()))?;
        Self::from_ron(&file, text)
    }

    /// Converts units and checks physical validity: every value as written (finite, positive,
    /// a damping ratio below 1, a physical inertia), then the sane ranges of the vehicle in SI.
    pub fn from_file_data(file: &str, f: &VehicleFile) -> Result<Self, DynamicsError> {
        Self::checked(f).map_err(|problem| DynamicsError::Vehicle {
            vehicle: VehicleOrigin::File(file.to_owned()),
            problem,
        })
    }

    /// The vehicle of file data in SI, or the first problem of its values.
    fn checked(f: &VehicleFile) -> Result<Self, VehicleProblem> {
        let mass = f.mass
            * match f.mass_unit {
                MassUnit::Kg => 1.0,
                MassUnit::Slug => SLUG,
            };
        if !(mass.is_finite() && mass > 0.0) {
            return Err(VehicleProblem::MassNotPositive { mass: f.mass });
        }
        let g = f.geometry;
        for (dimension, value) in ReferenceDimension::of(&g) {
            if !(value.is_finite() && value > 0.0) {
                return Err(VehicleProblem::GeometryNotPositive { dimension, value });
            }
        }
        let inertia =
            inertia_matrix(&f.inertia).map_err(|e| VehicleProblem::Inertia(Box::new(e)))?;
        // The same bound as a scenario's override: beyond 45° the aerodynamic data do not apply.
        if !(f.surface_limit_deg > 0.0 && f.surface_limit_deg <= 45.0) {
            return Err(VehicleProblem::SurfaceLimitDeg {
                limit_deg: f.surface_limit_deg,
            });
        }
        for (index, m) in f.modes.iter().enumerate() {
            if !(m.frequency_radps.is_finite() && m.frequency_radps > 0.0) {
                return Err(VehicleProblem::ModeFrequency {
                    index,
                    frequency_radps: m.frequency_radps,
                });
            }
            if !(m.damping.is_finite() && (0.0..1.0).contains(&m.damping)) {
                return Err(VehicleProblem::ModeDamping {
                    index,
                    damping: m.damping,
                });
            }
        }
        if let Some((index, coefficient, value)) = f.elastic.first_not_finite() {
            return Err(VehicleProblem::ElasticNotFinite {
                index,
                coefficient,
                value,
            });
        }
        let vehicle = Self {
            name: f.name.clone(),
            mass,
            inertia,
            geometry: g,
            surface_limit: f.surface_limit_deg.to_radians(),
            modes: f.modes.map(|m| Mode {
                frequency: m.frequency_radps,
                damping: m.damping,
            }),
            elastic: f.elastic,
        };
        sanity(&vehicle)?;
        Ok(vehicle)
    }
}

/// Why an inertia block is not the inertia of a physical body.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InertiaError {
    /// An entry is NaN or infinite.
    #[error("entries must be finite")]
    NonFinite,
    /// The matrix is not positive definite.
    #[error("the matrix [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]] with Ixx = {}, Iyy = {}, Izz = {}, Ixy = {}, Ixz = {}, Iyz = {} is not positive definite (its smallest eigenvalue is {} in the file's unit); moments of inertia must be positive and dominate the products", Num(*.ixx), Num(*.iyy), Num(*.izz), Num(*.ixy), Num(*.ixz), Num(*.iyz), Num(*.smallest_eigenvalue))]
    NotPositiveDefinite {
        /// I_xx as given, in the file's unit.
        ixx: f64,
        /// I_yy as given.
        iyy: f64,
        /// I_zz as given.
        izz: f64,
        /// I_xy as given (the matrix holds −I_xy).
        ixy: f64,
        /// I_xz as given.
        ixz: f64,
        /// I_yz as given.
        iyz: f64,
        /// The matrix's smallest eigenvalue, in the file's unit (zero or negative).
        smallest_eigenvalue: f64,
    },
    /// The principal moments violate a triangle inequality.
    #[error("principal moments [{}, {}, {}] kg·m² violate the triangle inequality (no physical body has them)", Num(.principal[0]), Num(.principal[1]), Num(.principal[2]))]
    Triangle {
        /// The principal moments, kg·m².
        principal: [f64; 3],
    },
}

/// The inertia matrix of Eq. (24) in kg·m², checked symmetric positive definite and
/// satisfying the triangle inequalities of a physical body.
pub fn inertia_matrix(i: &InertiaFile) -> Result<Mat3, InertiaError> {
    let s = match i.unit {
        InertiaUnit::KgM2 => 1.0,
        InertiaUnit::SlugFt2 => SLUG_FT2,
    };
    let m = Mat3::new(
        i.ixx, -i.ixy, -i.ixz, //
        -i.ixy, i.iyy, -i.iyz, //
        -i.ixz, -i.iyz, i.izz,
    ) * s;
    if m.iter().any(|v| !v.is_finite()) {
        return Err(InertiaError::NonFinite);
    }
    if m.cholesky().is_none() {
        return Err(InertiaError::NotPositiveDefinite {
            ixx: i.ixx,
            iyy: i.iyy,
            izz: i.izz,
            ixy: i.ixy,
            ixz: i.ixz,
            iyz: i.iyz,
            smallest_eigenvalue: m.symmetric_eigenvalues().min() / s,
        });
    }
    let eig = m.symmetric_eigenvalues();
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a + b < c || a + c < b || b + c < a {
        return Err(InertiaError::Triangle {
            principal: [a, b, c],
        });
    }
    Ok(m)
}
