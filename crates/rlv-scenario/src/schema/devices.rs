//! The devices between the vehicle and the flight computer a scenario may add to the paper's
//! ideal loop: the sensors (what the flight computer knows of the state), the computation
//! delay, the surfaces' actuators and a moment lag.

use serde::{Deserialize, Serialize};

use crate::values::{DelaySamples, Finite, NonNegative, Positive, Seconds};

/// The devices of the loop ([`rlv_dynamics::RlvSensors`], [`cascade_sim::Devices`],
/// [`rlv_dynamics::actuators`]); each field is optional and the default is the paper's ideal
/// loop.
///
/// The observer, the controller and the allocation are evaluated at the measured state: the
/// sensors' readings of Ω, w, h, v and γ, the elastic modes as `modal_states` says, and 0 for
/// the heading, latitude and longitude, which no term they use reads.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DevicesSpec {
    /// Seed of the sensor noise (each channel draws from its own stream of it).
    pub seed: u64,
    /// The sensor of Ω = [α, β, μ].
    pub attitude_sensor: AttitudeSensorSpec,
    /// The sensor of w = [p, q, r].
    pub rate_sensor: RateSensorSpec,
    /// The navigation and air-data sensor of altitude, speed (hence Mach and q̄) and
    /// flight-path angle.
    pub navigation_sensor: NavigationSensorSpec,
    /// What the nominal model takes for the elastic modes η, η̇, which no sensor reads.
    pub modal_states: ModalStatesSpec,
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
    /// Whether the loop is the paper's: exact sensors, the modes known, no delay, no actuator
    /// dynamics.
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

/// The navigation and air-data sensor: one channel each for altitude, speed and flight-path
/// angle, and one delay.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigationSensorSpec {
    /// Altitude h, m.
    pub altitude: AltitudeChannelSpec,
    /// Speed v, m/s.
    pub speed: SpeedChannelSpec,
    /// Flight-path angle γ, deg.
    pub flight_path: FlightPathChannelSpec,
    /// Delay, samples.
    pub delay_samples: DelaySamples,
}

/// The altitude channel of the navigation sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AltitudeChannelSpec {
    /// White-noise density, m/√Hz.
    pub noise_m_per_rthz: NonNegative,
    /// Constant bias, m.
    pub bias_m: Finite,
    /// Quantum, m (0: none).
    pub quantum_m: NonNegative,
}

/// The speed channel of the navigation sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedChannelSpec {
    /// White-noise density, m/s/√Hz.
    pub noise_mps_per_rthz: NonNegative,
    /// Constant bias, m/s.
    pub bias_mps: Finite,
    /// Quantum, m/s (0: none).
    pub quantum_mps: NonNegative,
}

/// The flight-path-angle channel of the navigation sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightPathChannelSpec {
    /// White-noise density, deg/√Hz.
    pub noise_deg_per_rthz: NonNegative,
    /// Constant bias, deg.
    pub bias_deg: Finite,
    /// Quantum, deg (0: none).
    pub quantum_deg: NonNegative,
}

/// What the nominal model takes for the elastic modes ([`rlv_dynamics::ModalKnowledge`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ModalStatesSpec {
    /// The true η, η̇, as if measured without error (the paper's loop).
    #[default]
    Exact,
    /// Unknown: η = η̇ = 0 in the nominal model; the elastic effects are left to the observers.
    Unknown,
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
