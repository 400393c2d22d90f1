//! The devices between the vehicle and the flight computer a scenario may add to the paper's
//! ideal loop: the sensors, the computation delay, the surfaces' actuators and a moment lag.

use serde::{Deserialize, Serialize};

use crate::values::{DelaySamples, Finite, NonNegative, Positive, Seconds};

/// The devices of the loop ([`cascade_sim::Devices`], [`rlv_dynamics::actuators`]); each
/// field is optional and the default is the paper's ideal loop.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DevicesSpec {
    /// Seed of the sensor noise (each channel draws from its own stream of it).
    pub seed: u64,
    /// The sensor of Ω = [α, β, μ].
    pub attitude_sensor: AttitudeSensorSpec,
    /// The sensor of w = [p, q, r].
    pub rate_sensor: RateSensorSpec,
    /// Samples between a control output and its application (1: the input computed at a
    /// sample acts at the next).
    pub computation_delay_samples: DelaySamples,
    /// Dynamics and rate limits of the three surfaces' actuators (their position limits are
    /// the allocation's); `None`: the surfaces take their allocated deflections at once.
    pub surface_actuators: Option<SurfaceActuatorSpec>,
    /// Time constant of a first-order lag of the applied moment, s (paper actuation only).
    pub moment_lag_s: Option<Seconds>,
}

impl DevicesSpec {
    /// Whether the loop is the paper's: exact sensors, no delay, no actuator dynamics.
    pub fn is_ideal(&self) -> bool {
        *self == Self::default()
    }
}

/// The sensor of the attitude angles: per channel [α, β, μ].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeSensorSpec {
    /// White-noise density, deg/√Hz (the per-sample standard deviation is this over √h).
    pub noise_deg_per_rthz: [NonNegative; 3],
    /// Constant bias, deg.
    pub bias_deg: [Finite; 3],
    /// Quantum, deg (0: none).
    pub quantum_deg: [NonNegative; 3],
    /// Delay, samples.
    pub delay_samples: DelaySamples,
}

/// The sensor of the body rates: per channel [p, q, r].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RateSensorSpec {
    /// White-noise density, deg/s/√Hz (a gyro's angle random walk: ARW in °/√h ÷ 60).
    pub noise_degps_per_rthz: [NonNegative; 3],
    /// Constant bias, deg/s.
    pub bias_degps: [Finite; 3],
    /// Quantum, deg/s (0: none).
    pub quantum_degps: [NonNegative; 3],
    /// Delay, samples.
    pub delay_samples: DelaySamples,
}

/// The surface actuators' dynamics (the same for the three surfaces).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceActuatorSpec {
    /// The linear dynamics.
    pub dynamics: ActuatorDynamicsSpec,
    /// Rate limit, deg/s.
    pub rate_limit_degps: Positive,
}

/// Linear dynamics of an actuator ([`cascade_devices::actuator::Dynamics`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ActuatorDynamicsSpec {
    /// The position is the command (with the rate limit, a pure rate limiter).
    Ideal,
    /// ẋ = ω (c − x).
    FirstOrder {
        /// ω, rad/s.
        bandwidth_radps: Positive,
    },
    /// ẍ = ω² (c − x) − 2ζω ẋ.
    SecondOrder {
        /// ω, rad/s.
        natural_radps: Positive,
        /// ζ.
        damping: Positive,
    },
}

impl ActuatorDynamicsSpec {
    /// The dynamics for `cascade-devices`.
    pub fn dynamics(&self) -> cascade_devices::actuator::Dynamics {
        use cascade_devices::actuator::Dynamics;
        match *self {
            ActuatorDynamicsSpec::Ideal => Dynamics::Ideal,
            ActuatorDynamicsSpec::FirstOrder { bandwidth_radps } => Dynamics::FirstOrder {
                bandwidth_radps: bandwidth_radps.get(),
            },
            ActuatorDynamicsSpec::SecondOrder {
                natural_radps,
                damping,
            } => Dynamics::SecondOrder {
                natural_radps: natural_radps.get(),
                damping: damping.get(),
            },
        }
    }
}
