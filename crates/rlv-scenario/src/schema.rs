//! The scenario file's schema: what a RON scenario may say, with every number typed by what it
//! is ([`super::values`]), so that a value out of range is refused where it is written.
//!
//! Every field that has a unit carries it in its name (`*_deg`, `*_m`, `*_s`, `*_mps`, …);
//! unknown fields are errors. Nothing here is converted: degrees stay degrees until
//! [`Scenario::build`](super::Scenario::build).

use serde::{Deserialize, Serialize};
use sm_observers::Discretization;
use st_control::{AlgebraicLoop, FilterStart, SurfaceDerivative};

use crate::values::{
    loops, AltitudeM, AttackDeg, Count, DelaySamples, Finite, LoopCheck, NonNegative,
    NonSingularDeg, Positive, Seconds, SpeedMps, SurfaceLimitDeg,
};

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for output folders and in the summary.
    pub name: String,
    /// One sentence on what the scenario shows.
    pub description: String,
    /// Each documented change from the paper, with its reason.
    #[serde(default)]
    pub deviations: Vec<String>,
    /// Simulated duration, s.
    pub duration_s: Seconds,
    /// The sample time of the observer, filter, controller and allocation; at most
    /// `duration_s` (checked when built).
    pub sample_time_s: Seconds,
    /// RK4 steps of the plant per sample (default 1).
    #[serde(default = "one")]
    pub plant_substeps: Count,
    /// Write every n-th sample to the trajectory (default 10); metrics use every sample.
    #[serde(default = "ten")]
    pub log_every: Count,
    /// The vehicle file (default: the built-in Winged-Cone vehicle).
    #[serde(default)]
    pub vehicle: VehicleSource,
    /// The aerodynamic data (default: the built-in Winged-Cone tables).
    #[serde(default)]
    pub aero: AeroSource,
    /// The atmosphere model (default: US 1976).
    #[serde(default)]
    pub atmosphere: AtmosphereSpec,
    /// Where the speed of sound for the Mach number comes from.
    #[serde(default)]
    pub speed_of_sound: SoundSpec,
    /// Earth rotation rate, rad/s (default 0, as in the paper).
    #[serde(default)]
    pub earth_rotation_radps: Finite,
    /// The initial state.
    pub initial: Initial,
    /// The attitude commands Ω_d(t).
    pub commands: CommandSpec,
    /// How the moment command reaches the plant (directly, or through the surfaces).
    pub actuation: ActuationSpec,
    /// The sensors, the actuator dynamics and the computation delay between the vehicle and
    /// the flight computer (default: none, the paper's ideal loop).
    #[serde(default, skip_serializing_if = "DevicesSpec::is_ideal")]
    pub devices: DevicesSpec,
    /// True-plant disturbances and uncertainties.
    pub disturbances: DisturbanceSpec,
    /// The disturbance observer.
    pub observer: ObserverSpec,
    /// The command filter of the inner loop.
    pub filter: FilterSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// The disturbance and rate bounds the gain audit evaluates the conditions at.
    pub bounds: BoundsSpec,
    /// Settings of the summary metrics.
    #[serde(default)]
    pub metrics: MetricsSpec,
    /// What to do when the initial state, the commands or the deflection limits leave the
    /// aerodynamic tables' grid (default `Refuse`; see [`crate::domain`]).
    #[serde(default)]
    pub domain: crate::domain::DomainPolicy,
    /// How sensitive the run is to the last bit of its inputs, which decides how its results
    /// are compared with a reference (default `Smooth`; see [`result_compare`]). It does not
    /// change the run.
    #[serde(default)]
    pub sensitivity: result_compare::Sensitivity,
}

fn one() -> Count {
    Count::ONE
}
fn ten() -> Count {
    Count::known(10)
}

/// Which vehicle file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum VehicleSource {
    /// The default Winged-Cone vehicle.
    #[default]
    WingedCone,
    /// A vehicle file, relative to the scenario file.
    File(String),
}

/// Which aerodynamic data.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum AeroSource {
    /// The default Winged-Cone tables.
    #[default]
    WingedConeTables,
    /// The Winged-Cone polynomials, evaluated directly.
    WingedConePolynomials,
    /// A database file, relative to the scenario file.
    File(String),
}

/// Which atmosphere.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AtmosphereSpec {
    /// US Standard Atmosphere 1976 (to 120 km).
    #[default]
    Us1976,
    /// ρ = ρ₀ exp(−h/H).
    Exponential {
        /// ρ₀, kg/m³.
        rho0_kgpm3: NonNegative,
        /// H, m.
        scale_height_m: Positive,
    },
}

/// How the Mach number is formed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum SoundSpec {
    /// The atmosphere's local speed of sound.
    #[default]
    Local,
    /// A constant v_c, m/s (the paper's Ma = v/v_c).
    ConstantMps(Positive),
}

/// The initial state. The angles that the equations divide the cosine of (β, γ, latitude) stay
/// inside ±89°, α inside ±90°.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Altitude h, m.
    pub altitude_m: AltitudeM,
    /// Speed v, m/s.
    pub velocity_mps: SpeedMps,
    /// Flight-path angle γ, deg.
    pub flight_path_deg: NonSingularDeg,
    /// Heading χ, deg.
    pub heading_deg: Finite,
    /// Latitude, deg.
    pub latitude_deg: NonSingularDeg,
    /// Longitude, deg.
    pub longitude_deg: Finite,
    /// Angle of attack α, deg.
    pub alpha_deg: AttackDeg,
    /// Sideslip β, deg.
    pub beta_deg: NonSingularDeg,
    /// Bank μ, deg.
    pub bank_deg: Finite,
    /// Body rates [p, q, r], deg/s.
    pub rates_degps: [Finite; 3],
    /// Modal coordinates η₁, η₂, η₃ (default 0).
    #[serde(default)]
    pub eta: [Finite; 3],
    /// Modal rates η̇₁, η̇₂, η̇₃, per s (default 0).
    #[serde(default)]
    pub eta_dot_per_s: [Finite; 3],
}

/// The attitude commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum CommandSpec {
    /// Ω_d,i(t) = mean_i + amplitude_i · sin(2π t / period).
    Sine {
        /// Means [α, β, μ], deg.
        mean_deg: [Finite; 3],
        /// Amplitudes [α, β, μ], deg.
        amplitude_deg: [Finite; 3],
        /// Period, s.
        period_s: Seconds,
    },
}

/// The deflection limit the allocation uses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SurfaceLimit {
    /// The vehicle file's `surface_limit_deg`.
    Vehicle,
    /// This limit instead of the vehicle's, deg.
    Override(SurfaceLimitDeg),
}

/// How moments reach the vehicle (paper notes, item 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ActuationSpec {
    /// Commanded moments applied; deflections only drive elastic modes and force increments.
    Paper {
        /// Deflection limit used by the allocation.
        surface_limit_deg: SurfaceLimit,
        /// Refresh the allocation's control effectiveness every n-th sample (default 1).
        #[serde(default = "one")]
        jacobian_every: Count,
    },
    /// Deflections limited; the applied moment is the aero model's.
    Surfaces {
        /// Deflection limit.
        surface_limit_deg: SurfaceLimit,
        /// Refresh the allocation's control effectiveness every n-th sample (default 1).
        #[serde(default = "one")]
        jacobian_every: Count,
    },
}

impl ActuationSpec {
    /// The deflection limit and the refresh interval, whichever the mode.
    pub fn allocation(&self) -> (SurfaceLimit, Count) {
        match *self {
            ActuationSpec::Paper {
                surface_limit_deg,
                jacobian_every,
            }
            | ActuationSpec::Surfaces {
                surface_limit_deg,
                jacobian_every,
            } => (surface_limit_deg, jacobian_every),
        }
    }
}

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

/// True-plant disturbances and uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// d_Ω = fraction · F_Ω (the paper's ±10 %: 0.1 or −0.1).
    pub f_omega_fraction: Finite,
    /// Amplitude of the paper's d_w, ft·lbf (the paper's 10⁶).
    pub d_w_amplitude_ftlbf: Finite,
    /// Time shift t₀ of d_w, s, in [0, 1000] (default 0, the paper's): the plant carries
    /// d_w(t + t₀), so a campaign can disperse the phase of its sines (d_w is periodic in
    /// 1000 s).
    #[serde(default)]
    pub d_w_time_shift_s: NonNegative,
    /// Scales of the true [I_xx, I_yy, I_zz] (default 1).
    #[serde(default = "unit3")]
    pub inertia_scale: [Positive; 3],
    /// Scales of the true [C_L, C_D, C_Y, C_l, C_m, C_n].
    #[serde(default = "unit6")]
    pub aero_scale: [Positive; 6],
    /// Scale of the true mass (default 1): the true plant's Eqs. (6)–(8) and F_Ω; the blocks'
    /// model keeps the vehicle's mass.
    #[serde(default = "unit1")]
    pub mass_scale: Positive,
    /// Scales of the elastic modes' natural frequencies ω_f1..3 of Eq. (1) (default 1). The
    /// controllers and observers do not model the modes, so these change the truth only.
    #[serde(default = "unit3")]
    pub mode_frequency_scale: [Positive; 3],
    /// Scales of the modes' damping ratios ξ_1..3 (default 1).
    #[serde(default = "unit3")]
    pub mode_damping_scale: [Positive; 3],
}

fn unit1() -> Positive {
    Positive::ONE
}
fn unit3() -> [Positive; 3] {
    [Positive::ONE; 3]
}
fn unit6() -> [Positive; 6] {
    [Positive::ONE; 6]
}

/// One loop of the FTSMDO, Eqs. (27)–(31): α ≥ 0, k₁, k₂ > 0 and p > q > 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FtsmdoLoopSpec {
    /// Switching gain α ≥ 0 (condition (29): α ≥ d̄).
    pub alpha: NonNegative,
    /// k₁ > 0, gain of sig^{p/q}.
    pub k1: Positive,
    /// k₂ > 0, gain of sig^{q/p}.
    pub k2: Positive,
    /// p, with p > q.
    pub p: Positive,
    /// q > 0.
    pub q: Positive,
    /// How the switching term is sampled.
    pub discretization: Discretization,
    /// Time constant of an optional first-order smoothing of the estimate, s.
    #[serde(default)]
    pub smoothing_tau_s: Option<Seconds>,
}

impl FtsmdoLoopSpec {
    /// The loop's gains for `sm-observers`.
    pub fn gains(&self) -> sm_observers::FtsmdoGains {
        sm_observers::FtsmdoGains {
            alpha: self.alpha.get(),
            k1: self.k1.get(),
            k2: self.k2.get(),
            p: self.p.get(),
            q: self.q.get(),
        }
    }
}

impl LoopCheck for FtsmdoLoopSpec {
    /// The structural part of condition (29), as `sm-observers` states it.
    fn check(&self) -> Result<(), String> {
        self.gains().validate().map_err(|e| e.to_string())
    }
}

/// Which observer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ObserverSpec {
    /// None: d̂ = 0.
    None,
    /// The FTSMDO of Theorem 1.
    Ftsmdo {
        /// Attitude loop, Eq. (30).
        #[serde(deserialize_with = "loops::attitude_observer")]
        attitude: FtsmdoLoopSpec,
        /// Rate loop, Eq. (31).
        #[serde(deserialize_with = "loops::rate_observer")]
        rate: FtsmdoLoopSpec,
    },
    /// The linear baseline.
    Linear {
        /// Attitude-loop bandwidth, rad/s.
        #[serde(deserialize_with = "loops::attitude_observer")]
        attitude_bandwidth_radps: Positive,
        /// Rate-loop bandwidth, rad/s.
        #[serde(deserialize_with = "loops::rate_observer")]
        rate_bandwidth_radps: Positive,
    },
}

/// One stage of the integral sliding-mode filter, Eq. (51): κ, σ > 0 and μ_f > 0 s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    /// κ of Eq. (51), rad/s².
    pub kappa: Positive,
    /// σ of Eq. (51), rad/s.
    pub sigma: Positive,
    /// μ of Eq. (51), s.
    pub mu_s: Seconds,
}

impl StageSpec {
    /// The stage's gains for `sm-filters`.
    pub fn gains(&self) -> sm_filters::StageGains {
        sm_filters::StageGains {
            kappa: self.kappa.get(),
            sigma: self.sigma.get(),
            mu: self.mu_s.get(),
        }
    }
}

impl LoopCheck for StageSpec {
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// How the integral sliding-mode filter is discretized (see [`sm_filters::FilterScheme`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FilterSchemeSpec {
    /// One forward-Euler step per sample (the paper's).
    Explicit,
    /// `n` forward-Euler sub-steps per sample with the command held.
    Substeps(Count),
    /// One backward-Euler step per sample.
    Implicit,
}

impl FilterSchemeSpec {
    /// The scheme for `sm-filters`.
    pub fn scheme(self) -> sm_filters::FilterScheme {
        match self {
            FilterSchemeSpec::Explicit => sm_filters::FilterScheme::Explicit,
            FilterSchemeSpec::Substeps(n) => sm_filters::FilterScheme::Substeps(n.get()),
            FilterSchemeSpec::Implicit => sm_filters::FilterScheme::Implicit,
        }
    }
}

/// Which command filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FilterSpec {
    /// Theorem 3, Eq. (51).
    IntegralSliding {
        /// Stage 1.
        #[serde(deserialize_with = "loops::filter_stage1")]
        stage1: StageSpec,
        /// Stage 2.
        #[serde(deserialize_with = "loops::filter_stage2")]
        stage2: StageSpec,
        /// Discretization.
        scheme: FilterSchemeSpec,
    },
    /// Levant's differentiator.
    Levant {
        /// Bound on the command's second derivative, rad/s³.
        lipschitz: Positive,
        /// Sub-steps per sample.
        substeps: Count,
    },
    /// First-order low-pass.
    FirstOrder {
        /// Time constant, s.
        tau_s: Seconds,
    },
}

/// Gains of a fast sliding surface, Eqs. (37) and (60): l₀, l₁, l₂ > 0 and m > n > 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// l₀ of the surfaces (37)/(60).
    pub l0: Positive,
    /// l₁ of the surfaces (37)/(60).
    pub l1: Positive,
    /// l₂ of the surfaces (37)/(60).
    pub l2: Positive,
    /// m of the exponent n/m (odd integers in the paper).
    pub m: Positive,
    /// n of the exponent n/m.
    pub n: Positive,
}

impl SurfaceSpec {
    /// The surface's gains for `st-control`.
    pub fn gains(&self) -> st_control::SurfaceGains {
        st_control::SurfaceGains {
            l0: self.l0.get(),
            l1: self.l1.get(),
            l2: self.l2.get(),
            m: self.m.get(),
            n: self.n.get(),
        }
    }
}

impl LoopCheck for SurfaceSpec {
    fn check(&self) -> Result<(), String> {
        if self.m > self.n {
            Ok(())
        } else {
            Err(format!(
                "surface exponent m = {} must exceed n = {} (the fast surface needs m > n > 0)",
                self.m, self.n
            ))
        }
    }
}

/// Gains of a super-twisting reaching law, Eqs. (38) and (61): λ₁…λ₄ > 0 (conditions (40) and
/// (63) are for the gain audit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReachingSpec {
    /// λ₁ of the reaching laws (38)/(61).
    pub lambda1: Positive,
    /// λ₂ of the reaching laws (38)/(61).
    pub lambda2: Positive,
    /// λ₃ of the reaching laws (38)/(61).
    pub lambda3: Positive,
    /// λ₄ of the reaching laws (38)/(61).
    pub lambda4: Positive,
}

impl ReachingSpec {
    /// The reaching law's gains for `st-control`.
    pub fn gains(&self) -> st_control::ReachingGains {
        st_control::ReachingGains {
            lambda1: self.lambda1.get(),
            lambda2: self.lambda2.get(),
            lambda3: self.lambda3.get(),
            lambda4: self.lambda4.get(),
        }
    }
}

impl LoopCheck for ReachingSpec {
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// One loop of the conventional SMC: K (1/s), ρ and φ, all > 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmcLoopSpec {
    /// Linear gain k of the surface feedback.
    pub k: Positive,
    /// Switching gain ρ.
    pub rho: Positive,
    /// Boundary-layer width φ of the saturated switching term.
    pub phi: Positive,
}

impl SmcLoopSpec {
    /// The loop's gains for `st-control`.
    pub fn gains(&self) -> st_control::SmcLoopGains {
        st_control::SmcLoopGains {
            k: self.k.get(),
            rho: self.rho.get(),
            phi: self.phi.get(),
        }
    }
}

impl LoopCheck for SmcLoopSpec {
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// One SMC loop designed by its reaching condition ([`st_control::SmcDesignSpec`]): the
/// bound d̄ is the scenario's (`bounds`; for the outer loop d̄_Ω plus what the inner loop leaves
/// in its layer), the sample time the scenario's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmcDesignLoopSpec {
    /// Reaching margin η > 0 (ρ = d̄ + η), units of the loop's rate.
    pub eta: Positive,
    /// Linear gain K = bandwidth, 1/s.
    pub bandwidth_radps: Positive,
    /// c in (0, 1]: the sampled layer h (K + ρ/φ) = c (smaller: thicker layer, smoother).
    pub layer_margin: Positive,
}

impl LoopCheck for SmcDesignLoopSpec {
    fn check(&self) -> Result<(), String> {
        if self.layer_margin.get() <= 1.0 {
            Ok(())
        } else {
            Err(format!(
                "layer_margin = {} must be at most 1 (h (K + ρ/φ) ≤ 1 keeps the sampled layer from overshooting)",
                self.layer_margin
            ))
        }
    }
}

/// One NDI loop: PI gains from a bandwidth and a damping (K_P = 2ζω, K_I = ω²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NdiLoopSpec {
    /// ω, rad/s.
    pub bandwidth_radps: Positive,
    /// ζ.
    pub damping: Positive,
    /// Clamp of each integral state (anti-windup; units of the loop's state × s); `None`: no
    /// clamp.
    #[serde(default)]
    pub integral_limit: Option<Positive>,
}

impl LoopCheck for NdiLoopSpec {
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ControllerSpec {
    /// The paper's design, Theorems 2 and 4.
    SuperTwisting {
        /// Surface (37).
        #[serde(deserialize_with = "loops::outer_controller")]
        outer_surface: SurfaceSpec,
        /// Reaching law (38).
        #[serde(deserialize_with = "loops::outer_controller")]
        outer_reaching: ReachingSpec,
        /// Surface (60).
        #[serde(deserialize_with = "loops::inner_controller")]
        inner_surface: SurfaceSpec,
        /// Reaching law (61).
        #[serde(deserialize_with = "loops::inner_controller")]
        inner_reaching: ReachingSpec,
        /// Surface derivative (paper notes, item 11).
        derivative: SurfaceDerivative,
        /// Algebraic loop (item 12).
        algebraic_loop: AlgebraicLoop,
        /// Filter start (item 26).
        filter_start: FilterStart,
    },
    /// The conventional cascade SMC.
    ConventionalSmc {
        /// Outer loop: K (1/s), ρ (rad/s), φ (rad).
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: SmcLoopSpec,
        /// Inner loop: K (1/s), ρ (rad/s²), φ (rad/s).
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: SmcLoopSpec,
    },
    /// The conventional cascade SMC with gains designed by its reaching condition for the
    /// scenario's bounds (Shtessel, Hall & Jackson 2000).
    DesignedSmc {
        /// Outer loop.
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: SmcDesignLoopSpec,
        /// Inner loop.
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: SmcDesignLoopSpec,
    },
    /// Cascade nonlinear dynamic inversion with PI loops (da Costa, Chu & Mulder 2003).
    Ndi {
        /// Outer loop.
        #[serde(deserialize_with = "loops::outer_controller")]
        outer: NdiLoopSpec,
        /// Inner loop.
        #[serde(deserialize_with = "loops::inner_controller")]
        inner: NdiLoopSpec,
        /// Subtract the observer's estimates in both loops (default false: a plain NDI).
        #[serde(default)]
        use_estimate: bool,
    },
}

/// Bounds used by the gain audit (Theorems 1–4) and by the design of a `DesignedSmc`; they do
/// not affect a run otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// d̄_Ω ≥ ‖d_Ω‖, rad/s.
    pub d_omega_radps: NonNegative,
    /// d̄_w ≥ ‖d_w‖, rad/s².
    pub d_w_radps2: NonNegative,
    /// B_Ω ≥ ‖d/dt d̃_Ω‖, rad/s².
    pub b_omega: NonNegative,
    /// B_w ≥ ‖d/dt d̃_w‖, rad/s³.
    pub b_w: NonNegative,
    /// ω̄_d^U ≥ ‖ẇ_d‖, rad/s².
    pub rate_command_rate_radps2: NonNegative,
    /// ψ_d^U ≥ ‖ψ̇_w1‖, rad/s².
    pub psi_rate_radps2: NonNegative,
    /// The filter error at which (52) is evaluated, rad/s.
    pub filter_error_radps: NonNegative,
}

/// Metric settings; each is optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsSpec {
    /// Tracking band for the settling time, deg.
    pub settle_band_deg: Positive,
    /// Estimation errors are averaged from this time on, s; `None`: the default
    /// [`MetricsSpec::DEFAULT_ESTIMATE_FROM_S`] (read through [`MetricsSpec::estimate_from_s`]).
    /// Written as a plain number.
    #[serde(
        deserialize_with = "plain_some",
        serialize_with = "plain_or_none",
        skip_serializing_if = "Option::is_none"
    )]
    pub estimate_from_s: Option<NonNegative>,
}

impl MetricsSpec {
    /// The estimate window's start when the scenario gives none, s.
    pub const DEFAULT_ESTIMATE_FROM_S: f64 = 1.0;

    /// The estimate window's start, s.
    pub fn estimate_from_s(&self) -> f64 {
        self.estimate_from_s
            .map_or(Self::DEFAULT_ESTIMATE_FROM_S, NonNegative::get)
    }

    /// Checks the settings against a run of `duration_s` s whose last sample is at
    /// `last_sample_s`: an `estimate_from_s` the scenario gives must open the window by the last
    /// sample (each value's own range is checked as it is read; the default is not refused: a
    /// run shorter than it reports its estimates as unavailable). The error names the field,
    /// the value and the fix.
    pub fn check(
        &self,
        file: &str,
        duration_s: f64,
        last_sample_s: f64,
    ) -> Result<(), crate::ScenarioError> {
        let Some(from) = self.estimate_from_s.map(NonNegative::get) else {
            return Ok(());
        };
        if from > last_sample_s {
            return Err(crate::ScenarioError::Invalid {
                file: file.to_owned(),
                field: "metrics.estimate_from_s",
                problem: format!("{from} s is after the last sample (t = {last_sample_s} s of duration_s = {duration_s} s), so no sample would be averaged; set it to at most {last_sample_s} s or lengthen the run"),
            });
        }
        Ok(())
    }
}

impl Default for MetricsSpec {
    fn default() -> Self {
        Self {
            settle_band_deg: Positive::known(0.1),
            estimate_from_s: None,
        }
    }
}

/// An optional number written without `Some(…)`.
fn plain_some<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<NonNegative>, D::Error> {
    NonNegative::deserialize(d).map(Some)
}

/// The number of an optional one (skipped when `None`).
fn plain_or_none<S: serde::Serializer>(v: &Option<NonNegative>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(v) => v.serialize(s),
        None => s.serialize_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults written with `known` are values their types accept.
    #[test]
    fn defaults_are_in_range() {
        let m = MetricsSpec::default();
        assert_eq!(
            Positive::new(m.settle_band_deg.get()),
            Ok(m.settle_band_deg)
        );
        assert!(NonNegative::new(MetricsSpec::DEFAULT_ESTIMATE_FROM_S).is_ok());
        assert_eq!(m.estimate_from_s(), MetricsSpec::DEFAULT_ESTIMATE_FROM_S);
        assert_eq!(Count::new(ten().get()), Ok(ten()));
        let max = cascade_devices::sensor::MAX_DELAY_SAMPLES.to_string();
        assert!(crate::values::DelaySamples::REQUIREMENT.ends_with(&format!("to {max}")));
    }
}
