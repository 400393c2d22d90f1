//! The simulation of a built scenario: the engine of `cascade-sim` with the scenario's plant,
//! blocks, commands, timing, sensors, devices and initial state, ready to step or run.

use cascade_sim::{ClosedLoop, Simulation, Stop};
use rlv_dynamics::DynamicsError;

use crate::Built;

/// The simulation of a built scenario, ready to step (borrowing the plant; the blocks are
/// small values and copied in).
pub type ScenarioSimulation<'a> = Simulation<
    &'a rlv_dynamics::RlvPlant,
    crate::blocks::AnyObserver,
    crate::blocks::AnyController,
    crate::SineCommands,
    rlv_dynamics::RlvSensors,
>;

/// The simulation of a built scenario that owns its plant, for a caller that keeps it beyond
/// the [`Built`] (the Python package's `Simulation`, for one).
pub type OwnedSimulation = Simulation<
    rlv_dynamics::RlvPlant,
    crate::blocks::AnyObserver,
    crate::blocks::AnyController,
    crate::SineCommands,
    rlv_dynamics::RlvSensors,
>;

impl Built {
    /// The simulation of this scenario at t = 0, ready to step (`step`, `run_until`,
    /// `step_with_input`); fails where the run would stop at its first sample.
    pub fn simulation(&self) -> Result<ScenarioSimulation<'_>, Stop<DynamicsError>> {
        let parts = ClosedLoop {
            plant: &self.plant,
            observer: self.observer,
            controller: self.controller,
            commands: self.commands,
        };
        Simulation::builder(parts, self.timing, self.x0)
            .sensing(self.sensors)
            .devices(self.devices)
            .build()
    }

    /// [`Built::simulation`], the plant moved into the simulation: the same run, bit for bit.
    pub fn into_simulation(self) -> Result<OwnedSimulation, Stop<DynamicsError>> {
        let parts = ClosedLoop {
            plant: self.plant,
            observer: self.observer,
            controller: self.controller,
            commands: self.commands,
        };
        Simulation::builder(parts, self.timing, self.x0)
            .sensing(self.sensors)
            .devices(self.devices)
            .build()
    }
}
