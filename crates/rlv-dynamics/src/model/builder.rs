//! The checked construction of an [`RlvPlant`].

use cascade_core::{Mat3, Vec3};
use rlv_aero::allocation::Allocator;
use rlv_aero::atmosphere::Atmosphere;
use rlv_aero::AeroData;

use super::{Actuation, Earth, Perturbations, RlvPlant, SpeedOfSound};
use crate::{DynamicsError, InertiaMatrix, Vehicle};

/// Builds an [`RlvPlant`]; every setting starts at the paper's default.
///
/// ```
/// use rlv_aero::AeroData;
/// use rlv_dynamics::{Actuation, RlvPlant, Vehicle};
///
/// let plant = RlvPlant::builder(Vehicle::winged_cone()?, AeroData::Polynomials)
///     .actuation(Actuation::Surfaces)
///     .build()?;
/// assert_eq!(plant.actuation(), Actuation::Surfaces);
/// # Ok::<(), rlv_dynamics::DynamicsError>(())
/// ```
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct RlvPlantBuilder {
    vehicle: Vehicle,
    aero: AeroData,
    atmosphere: Atmosphere,
    speed_of_sound: SpeedOfSound,
    earth: Earth,
    actuation: Actuation,
    allocator: Allocator,
    perturbations: Perturbations,
}

impl RlvPlantBuilder {
    /// The paper's defaults: US 1976 atmosphere with local speed of sound, non-rotating Earth,
    /// paper actuation, an allocator limited to the vehicle's surface limit on every surface
    /// (one Newton iteration, exact achieved moment, effectiveness refreshed every sample), no
    /// perturbations.
    pub fn new(vehicle: Vehicle, aero: AeroData) -> Self {
        let limit = vehicle.surface_limit;
        Self {
            vehicle,
            aero,
            atmosphere: Atmosphere::Us1976,
            speed_of_sound: SpeedOfSound::Local,
            earth: Earth::default(),
            actuation: Actuation::Paper,
            allocator: Allocator {
                limits: [limit; 3],
                iterations: 1,
                exact_achieved: true,
                jacobian_every: 1,
            },
            perturbations: Perturbations::NONE,
        }
    }

    /// The atmosphere (default US 1976).
    pub fn atmosphere(mut self, atmosphere: Atmosphere) -> Self {
        self.atmosphere = atmosphere;
        self
    }

    /// How the Mach number is formed (default: the atmosphere's local speed of sound).
    pub fn speed_of_sound(mut self, speed_of_sound: SpeedOfSound) -> Self {
        self.speed_of_sound = speed_of_sound;
        self
    }

    /// The Earth model (default [`Earth::default`]: WGS-84 radius and μ, no rotation).
    pub fn earth(mut self, earth: Earth) -> Self {
        self.earth = earth;
        self
    }

    /// How the commanded moment reaches the vehicle (default [`Actuation::Paper`]).
    pub fn actuation(mut self, actuation: Actuation) -> Self {
        self.actuation = actuation;
        self
    }

    /// The allocator from moments to deflections (default: see [`RlvPlantBuilder::new`]).
    pub fn allocator(mut self, allocator: Allocator) -> Self {
        self.allocator = allocator;
        self
    }

    /// The true-plant perturbations (default [`Perturbations::NONE`]).
    pub fn perturbations(mut self, perturbations: Perturbations) -> Self {
        self.perturbations = perturbations;
        self
    }

    /// The plant, with the nominal and true inertia inverted once here.
    ///
    /// Fails with [`DynamicsError::SingularInertia`] if either matrix cannot be inverted (for
    /// the true one: an `inertia_scale` entry that is not finite and > 0).
    pub fn build(self) -> Result<RlvPlant, DynamicsError> {
        let inertia_inv = inverse(&self.vehicle.inertia, InertiaMatrix::Nominal)?;
        let (inertia_true, inertia_true_inv) =
            perturbed_inertia(&self.vehicle.inertia, &self.perturbations)?;
        Ok(RlvPlant {
            vehicle: self.vehicle,
            aero: self.aero,
            atmosphere: self.atmosphere,
            speed_of_sound: self.speed_of_sound,
            earth: self.earth,
            actuation: self.actuation,
            allocator: self.allocator,
            perturbations: self.perturbations,
            inertia_true,
            inertia_true_inv,
            inertia_inv,
        })
    }
}

/// The true inertia of the perturbed plant and its inverse: rows and columns of the nominal
/// inertia scaled by √s, so that diagonal entries scale by s and symmetry is kept.
pub(super) fn perturbed_inertia(
    nominal: &Mat3,
    p: &Perturbations,
) -> Result<(Mat3, Mat3), DynamicsError> {
    let sqrt = Vec3::from(p.inertia_scale).map(f64::sqrt);
    let d = Mat3::from_diagonal(&sqrt);
    let inertia = d * nominal * d;
    Ok((inertia, inverse(&inertia, InertiaMatrix::True)?))
}

/// The inverse of an inertia matrix, or the error that names it: a matrix with a non-finite
/// entry, or whose inverse has one, counts as singular.
fn inverse(m: &Mat3, matrix: InertiaMatrix) -> Result<Mat3, DynamicsError> {
    m.try_inverse()
        .filter(|inv| m.iter().chain(inv.iter()).all(|v| v.is_finite()))
        .ok_or(DynamicsError::SingularInertia { matrix })
}
