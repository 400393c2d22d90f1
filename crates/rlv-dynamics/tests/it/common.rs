//! Helpers shared by this crate's integration tests.

use rlv_aero::AeroData;
use rlv_dynamics::{RlvPlant, RlvPlantBuilder, Vehicle};

/// A builder of the default vehicle on the default tables, every setting at the paper's
/// default.
pub fn builder() -> RlvPlantBuilder {
    RlvPlant::builder(
        Vehicle::winged_cone().unwrap(),
        AeroData::winged_cone().unwrap(),
    )
}

/// The paper's plant: [`builder`], built.
pub fn plant() -> RlvPlant {
    builder().build().unwrap()
}
