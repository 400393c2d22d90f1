//! Scenario files (RON): the schema, the checked loader, and the builder of runtime objects.
//!
//! Every field that has a unit carries it in its name (`*_deg`, `*_m`, `*_s`, `*_mps`, …);
//! unknown fields are errors; parse errors name the file, line and column; value errors name
//! the field and what it must be. Angles are converted to radians here, once.

use std::path::Path;

use cascade_core::Vec3;
use rlv_aero::atmosphere::Atmosphere;
use rlv_aero::{AeroData, TableSet};
use rlv_dynamics::{idx, Actuation, Perturbations, RlvPlant, SpeedOfSound, State, Vehicle};
use serde::{Deserialize, Serialize};
use sm_filters::{FilterScheme, FirstOrder, IntegralSlidingFilter, Levant, StageGains};
use sm_observers::{Discretization, Ftsmdo, FtsmdoGains, FtsmdoLoop, LinearDob};
use st_control::{
    AlgebraicLoop, ConventionalSmc, FilterStart, ReachingGains, SmcLoopGains, StLoop,
    SuperTwistingCascade, SurfaceDerivative, SurfaceGains,
};

use crate::blocks::{AnyController, AnyFilter, AnyObserver};
use cascade_sim::{Commands, Timing};

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// Each documented change from the paper, with its reason.
    #[serde(default)]
    pub deviations: Vec<String>,
    pub duration_s: f64,
    pub sample_time_s: f64,
    #[serde(default = "one")]
    pub plant_substeps: u32,
    #[serde(default = "ten")]
    pub log_every: u32,
    #[serde(default)]
    pub vehicle: VehicleSource,
    #[serde(default)]
    pub aero: AeroSource,
    #[serde(default)]
    pub atmosphere: AtmosphereSpec,
    #[serde(default)]
    pub speed_of_sound: SoundSpec,
    #[serde(default)]
    pub earth_rotation_radps: f64,
    pub initial: Initial,
    pub commands: CommandSpec,
    pub actuation: ActuationSpec,
    pub disturbances: DisturbanceSpec,
    pub observer: ObserverSpec,
    pub filter: FilterSpec,
    pub controller: ControllerSpec,
    pub bounds: BoundsSpec,
    #[serde(default)]
    pub metrics: MetricsSpec,
}

fn one() -> u32 {
    1
}
fn ten() -> u32 {
    10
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
pub enum AtmosphereSpec {
    /// US Standard Atmosphere 1976 (to 120 km).
    #[default]
    Us1976,
    /// ρ = ρ₀ exp(−h/H).
    Exponential {
        /// ρ₀, kg/m³.
        rho0_kgpm3: f64,
        /// H, m.
        scale_height_m: f64,
    },
}

/// How the Mach number is formed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum SoundSpec {
    /// The atmosphere's local speed of sound.
    #[default]
    Local,
    /// A constant v_c, m/s (the paper's Ma = v/v_c).
    ConstantMps(f64),
}

/// The initial state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Initial {
    pub altitude_m: f64,
    pub velocity_mps: f64,
    pub flight_path_deg: f64,
    pub heading_deg: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub bank_deg: f64,
    pub rates_degps: [f64; 3],
    #[serde(default)]
    pub eta: [f64; 3],
    #[serde(default)]
    pub eta_dot_per_s: [f64; 3],
}

/// The attitude commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CommandSpec {
    /// Ω_d,i(t) = mean_i + amplitude_i · sin(2π t / period).
    Sine {
        /// Means [α, β, μ], deg.
        mean_deg: [f64; 3],
        /// Amplitudes [α, β, μ], deg.
        amplitude_deg: [f64; 3],
        /// Period, s.
        period_s: f64,
    },
}

/// The file's name (for errors) and its text.
fn read(path: &Path) -> Result<(String, String), ScenarioError> {
    let file = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((file, text)),
        Err(source) => Err(ScenarioError::Io { file, source }),
    }
}

/// Line and column (1-based) of a field in scenario text: the first non-comment occurrence of
/// `name:` for the path's last segment (searched after its parent's `parent:` when there is one).
pub fn locate_field(text: &str, field: &str) -> Option<(usize, usize)> {
    let first = field.split([' ', '/']).next()?;
    let mut parts: Vec<&str> = first.split('.').collect();
    let leaf = parts.pop()?;
    let mut from = 0;
    for parent in parts {
        from = find_key(text, parent, from)?.0 + parent.len();
    }
    let (offset, _) = find_key(text, leaf, from)?;
    let line = text[..offset].matches('\n').count() + 1;
    let column = offset - text[..offset].rfind('\n').map_or(0, |i| i + 1) + 1;
    Some((line, column))
}

fn find_key(text: &str, key: &str, from: usize) -> Option<(usize, ())> {
    let mut start = from;
    while let Some(i) = text.get(start..)?.find(key) {
        let at = start + i;
        let before = text[..at].chars().next_back();
        let after = text[at + key.len()..].trim_start();
        let line_start = text[..at].rfind('\n').map_or(0, |j| j + 1);
        let prefix = &text[line_start..at];
        let in_comment = prefix.contains("//");
        let in_string = prefix.matches('"').count() % 2 == 1;
        let word_start = before.is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
        if word_start
            && !in_comment
            && !in_string
            && (after.starts_with(':') || after.starts_with('('))
        {
            return Some((at, ()));
        }
        start = at + key.len();
    }
    None
}

/// The sine commands at run time (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineCommands {
    /// Means, rad.
    pub mean: Vec3,
    /// Amplitudes, rad.
    pub amplitude: Vec3,
    /// Angular frequency, rad/s.
    pub omega: f64,
}

impl Commands for SineCommands {
    #[inline]
    fn reference(&self, t: f64) -> cascade_core::Reference {
        let (s, c) = (self.omega * t).sin_cos();
        cascade_core::Reference {
            omega_d: self.mean + self.amplitude * s,
            omega_d_dot: self.amplitude * (self.omega * c),
        }
    }
}

/// How moments reach the vehicle (paper notes, item 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ActuationSpec {
    /// Commanded moments applied; deflections only drive elastic modes and force increments.
    Paper {
        /// Deflection limit used by the allocation, deg.
        surface_limit_deg: f64,
        /// Refresh the allocation's control effectiveness every n-th sample (default 1).
        #[serde(default = "one")]
        jacobian_every: u32,
    },
    /// Deflections limited; the applied moment is the aero model's.
    Surfaces {
        /// Deflection limit, deg.
        surface_limit_deg: f64,
        /// Refresh the allocation's control effectiveness every n-th sample (default 1).
        #[serde(default = "one")]
        jacobian_every: u32,
    },
}

/// True-plant disturbances and uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct DisturbanceSpec {
    /// d_Ω = fraction · F_Ω (the paper's ±10 %: 0.1 or −0.1).
    pub f_omega_fraction: f64,
    /// Amplitude of the paper's d_w, ft·lbf (the paper's 10⁶).
    pub d_w_amplitude_ftlbf: f64,
    #[serde(default = "unit3")]
    pub inertia_scale: [f64; 3],
    /// Scales of the true [C_L, C_D, C_Y, C_l, C_m, C_n].
    #[serde(default = "unit6")]
    pub aero_scale: [f64; 6],
}

fn unit3() -> [f64; 3] {
    [1.0; 3]
}
fn unit6() -> [f64; 6] {
    [1.0; 6]
}

/// One loop of the FTSMDO.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct FtsmdoLoopSpec {
    pub alpha: f64,
    pub k1: f64,
    pub k2: f64,
    pub p: f64,
    pub q: f64,
    pub discretization: Discretization,
    #[serde(default)]
    pub smoothing_tau_s: Option<f64>,
}

/// Which observer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ObserverSpec {
    /// None: d̂ = 0.
    None,
    /// The FTSMDO of Theorem 1.
    Ftsmdo {
        /// Attitude loop, Eq. (30).
        attitude: FtsmdoLoopSpec,
        /// Rate loop, Eq. (31).
        rate: FtsmdoLoopSpec,
    },
    /// The linear baseline.
    Linear {
        /// Attitude-loop bandwidth, rad/s.
        attitude_bandwidth_radps: f64,
        /// Rate-loop bandwidth, rad/s.
        rate_bandwidth_radps: f64,
    },
}

/// One stage of the integral sliding-mode filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct StageSpec {
    pub kappa: f64,
    pub sigma: f64,
    pub mu_s: f64,
}

/// Which command filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FilterSpec {
    /// Theorem 3, Eq. (51).
    IntegralSliding {
        /// Stage 1.
        stage1: StageSpec,
        /// Stage 2.
        stage2: StageSpec,
        /// Discretization.
        scheme: FilterScheme,
    },
    /// Levant's differentiator.
    Levant {
        /// Bound on the command's second derivative, rad/s³.
        lipschitz: f64,
        /// Sub-steps per sample.
        substeps: u32,
    },
    /// First-order low-pass.
    FirstOrder {
        /// Time constant, s.
        tau_s: f64,
    },
}

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ControllerSpec {
    /// The paper's design, Theorems 2 and 4.
    SuperTwisting {
        /// Surface (37).
        outer_surface: SurfaceGains,
        /// Reaching law (38).
        outer_reaching: ReachingGains,
        /// Surface (60).
        inner_surface: SurfaceGains,
        /// Reaching law (61).
        inner_reaching: ReachingGains,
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
        outer: SmcLoopGains,
        /// Inner loop: K (1/s), ρ (rad/s²), φ (rad/s).
        inner: SmcLoopGains,
    },
}

/// Bounds used by the gain audit (Theorems 1–4); they do not affect the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct BoundsSpec {
    /// d̄_Ω ≥ ‖d_Ω‖, rad/s.
    pub d_omega_radps: f64,
    /// d̄_w ≥ ‖d_w‖, rad/s².
    pub d_w_radps2: f64,
    /// B_Ω ≥ ‖d/dt d̃_Ω‖, rad/s².
    pub b_omega: f64,
    /// B_w ≥ ‖d/dt d̃_w‖, rad/s³.
    pub b_w: f64,
    /// ω̄_d^U ≥ ‖ẇ_d‖, rad/s².
    pub rate_command_rate_radps2: f64,
    /// ψ_d^U ≥ ‖ψ̇_w1‖, rad/s².
    pub psi_rate_radps2: f64,
    /// The filter error at which (52) is evaluated, rad/s.
    pub filter_error_radps: f64,
}

/// Metric settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct MetricsSpec {
    /// Tracking band for the settling time, deg.
    pub settle_band_deg: f64,
    /// Estimation errors are averaged from this time on, s.
    pub estimate_from_s: f64,
}

impl Default for MetricsSpec {
    fn default() -> Self {
        Self {
            settle_band_deg: 0.1,
            estimate_from_s: 1.0,
        }
    }
}

/// Why a scenario could not be loaded or built. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Cannot read the file.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// Not valid RON for the scenario schema (unknown or missing field, wrong type, …).
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// File.
        file: String,
        /// Line.
        line: usize,
        /// Column.
        column: usize,
        /// Parser message (names the field).
        message: String,
    },
    /// A value is out of range.
    #[error("{file}{at}: field `{field}`: {problem}")]
    Invalid {
        /// File.
        file: String,
        /// `:line:column` of the field in the file when known (see [`Scenario::load_and_build`]).
        at: String,
        /// Field path.
        field: String,
        /// What is wrong and what to do.
        problem: String,
    },
}

/// The runtime objects a scenario builds.
pub struct Built {
    /// The plant.
    pub plant: RlvPlant,
    /// The observer.
    pub observer: AnyObserver,
    /// The controller.
    pub controller: AnyController,
    /// The commands.
    pub commands: SineCommands,
    /// Timing.
    pub timing: Timing,
    /// Record every n-th sample in the trajectory (1: every sample).
    pub log_every: u32,
    /// Initial state.
    pub x0: State,
}

impl Scenario {
    /// Parses a scenario from RON text; `file` names it in errors.
    pub fn from_ron(file: &str, text: &str) -> Result<Self, ScenarioError> {
        ron::from_str(text).map_err(|e| ScenarioError::Parse {
            file: file.to_owned(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
    }

    /// Reads and parses a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let (file, text) = read(path)?;
        Self::from_ron(&file, &text)
    }

    /// Reads, parses, checks and builds a scenario file; value errors carry the line and column
    /// of the offending field. Relative vehicle and aero paths are resolved against the file's
    /// folder.
    pub fn load_and_build(path: &Path) -> Result<(Self, Built), ScenarioError> {
        let (file, text) = read(path)?;
        let s = Self::from_ron(&file, &text)?;
        let base = path.parent().unwrap_or(Path::new("."));
        match s.build(&file, base) {
            Ok(b) => Ok((s, b)),
            Err(ScenarioError::Invalid {
                file,
                field,
                problem,
                ..
            }) => Err(ScenarioError::Invalid {
                at: locate_field(&text, &field).map_or(String::new(), |(l, c)| format!(":{l}:{c}")),
                file,
                field,
                problem,
            }),
            Err(e) => Err(e),
        }
    }

    /// Checks values and builds the runtime objects. `file` names the scenario in errors;
    /// relative vehicle and aero paths are resolved against `base`.
    pub fn build(&self, file: &str, base: &Path) -> Result<Built, ScenarioError> {
        let inv = |field: &str, problem: String| ScenarioError::Invalid {
            file: file.to_owned(),
            at: String::new(),
            field: field.to_owned(),
            problem,
        };
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(inv(field, format!("{v} must be finite and > 0")))
            }
        };
        pos("duration_s", self.duration_s)?;
        pos("sample_time_s", self.sample_time_s)?;
        if self.sample_time_s > self.duration_s {
            return Err(inv("sample_time_s", "must not exceed duration_s".into()));
        }
        let samples = self.duration_s / self.sample_time_s;
        if samples > 1e8 {
            return Err(inv(
                "duration_s",
                format!("{samples:.3e} samples is more than the 1e8 a run keeps metrics for; shorten the run or lengthen sample_time_s"),
            ));
        }
        if self.plant_substeps == 0 || self.log_every == 0 {
            return Err(inv(
                "plant_substeps / log_every",
                "must be at least 1".into(),
            ));
        }
        let vehicle = match &self.vehicle {
            VehicleSource::WingedCone => Vehicle::winged_cone(),
            VehicleSource::File(p) => Vehicle::load(&base.join(p)),
        }
        .map_err(|e| inv("vehicle", e.to_string()))?;
        let aero = match &self.aero {
            AeroSource::WingedConeTables => AeroData::winged_cone().map_err(|e| e.to_string()),
            AeroSource::WingedConePolynomials => Ok(AeroData::Polynomials),
            AeroSource::File(p) => TableSet::load(&base.join(p))
                .map(AeroData::Tables)
                .map_err(|e| e.to_string()),
        }
        .map_err(|e| inv("aero", e))?;
        let mut plant = RlvPlant::new(vehicle, aero);
        plant.atmosphere = match self.atmosphere {
            AtmosphereSpec::Us1976 => Atmosphere::Us1976,
            AtmosphereSpec::Exponential {
                rho0_kgpm3,
                scale_height_m,
            } => {
                if !(rho0_kgpm3 >= 0.0 && scale_height_m > 0.0) {
                    return Err(inv(
                        "atmosphere",
                        "rho0_kgpm3 must be ≥ 0 and scale_height_m > 0".into(),
                    ));
                }
                Atmosphere::Exponential {
                    rho0: rho0_kgpm3,
                    scale_height: scale_height_m,
                }
            }
        };
        plant.speed_of_sound = match self.speed_of_sound {
            SoundSpec::Local => SpeedOfSound::Local,
            SoundSpec::ConstantMps(c) => {
                pos("speed_of_sound", c)?;
                SpeedOfSound::Constant(c)
            }
        };
        if !self.earth_rotation_radps.is_finite() {
            return Err(inv("earth_rotation_radps", "must be finite".into()));
        }
        plant.earth.rotation = self.earth_rotation_radps;
        let (actuation, limit_deg, every) = match self.actuation {
            ActuationSpec::Paper {
                surface_limit_deg,
                jacobian_every,
            } => (Actuation::Paper, surface_limit_deg, jacobian_every),
            ActuationSpec::Surfaces {
                surface_limit_deg,
                jacobian_every,
            } => (Actuation::Surfaces, surface_limit_deg, jacobian_every),
        };
        if every == 0 {
            return Err(inv("actuation.jacobian_every", "must be at least 1".into()));
        }
        plant.allocator.jacobian_every = every;
        // In paper mode the commanded moment is applied as such; the allocation error is only a
        // diagnostic there, and its linear prediction saves one moment evaluation per sample.
        plant.allocator.exact_achieved = actuation == Actuation::Surfaces;
        if !(limit_deg > 0.0 && limit_deg <= 45.0) {
            return Err(inv(
                "actuation.surface_limit_deg",
                format!("{limit_deg} must be in (0, 45]"),
            ));
        }
        plant.actuation = actuation;
        plant.allocator.limits = [limit_deg.to_radians(); 3];
        plant.set_perturbations(self.perturbations(file)?);
        Ok(Built {
            x0: self.initial_state(file)?,
            observer: self.observer(file)?,
            controller: self.controller(file)?,
            commands: self.commands(file)?,
            timing: Timing {
                sample_time: self.sample_time_s,
                substeps: self.plant_substeps,
                duration: self.duration_s,
            },
            log_every: self.log_every,
            plant,
        })
    }

    fn perturbations(&self, file: &str) -> Result<Perturbations, ScenarioError> {
        let d = &self.disturbances;
        let bad = |field: &str| ScenarioError::Invalid {
            file: file.to_owned(),
            at: String::new(),
            field: format!("disturbances.{field}"),
            problem: "must be finite (scales must be > 0)".into(),
        };
        if !d.f_omega_fraction.is_finite() {
            return Err(bad("f_omega_fraction"));
        }
        if !d.d_w_amplitude_ftlbf.is_finite() {
            return Err(bad("d_w_amplitude_ftlbf"));
        }
        if d.inertia_scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(bad("inertia_scale"));
        }
        if d.aero_scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(bad("aero_scale"));
        }
        Ok(Perturbations {
            f_omega_fraction: d.f_omega_fraction,
            d_w_amplitude: d.d_w_amplitude_ftlbf * 1.355_817_9,
            inertia_scale: d.inertia_scale,
            aero_scale: d.aero_scale,
        })
    }

    fn initial_state(&self, file: &str) -> Result<State, ScenarioError> {
        let i = &self.initial;
        let mut x = State::zeros();
        let r = |d: f64| d.to_radians();
        x[idx::H] = i.altitude_m;
        x[idx::V] = i.velocity_mps;
        x[idx::GAMMA] = r(i.flight_path_deg);
        x[idx::CHI] = r(i.heading_deg);
        x[idx::LAT] = r(i.latitude_deg);
        x[idx::LON] = r(i.longitude_deg);
        x[idx::ALPHA] = r(i.alpha_deg);
        x[idx::BETA] = r(i.beta_deg);
        x[idx::MU] = r(i.bank_deg);
        for k in 0..3 {
            x[idx::P + k] = r(i.rates_degps[k]);
            x[idx::ETA + k] = i.eta[k];
            x[idx::ETA_DOT + k] = i.eta_dot_per_s[k];
        }
        let fields = [
            "altitude_m",
            "latitude_deg",
            "longitude_deg",
            "velocity_mps",
            "heading_deg",
            "flight_path_deg",
            "alpha_deg",
            "beta_deg",
            "bank_deg",
            "rates_degps",
            "rates_degps",
            "rates_degps",
            "eta",
            "eta",
            "eta",
            "eta_dot_per_s",
            "eta_dot_per_s",
            "eta_dot_per_s",
        ];
        rlv_dynamics::state::check(&x).map_err(|e| {
            let field = rlv_dynamics::state::NAMES
                .iter()
                .position(|n| e.to_string().starts_with(&format!("{n} =")))
                .map(|k| fields[k])
                .unwrap_or("initial");
            ScenarioError::Invalid {
                file: file.to_owned(),
                at: String::new(),
                field: format!("initial.{field}"),
                problem: e.to_string(),
            }
        })?;
        if !(0.0..=120_000.0).contains(&i.altitude_m) {
            return Err(ScenarioError::Invalid {
                file: file.to_owned(),
                at: String::new(),
                field: "initial.altitude_m".into(),
                problem: format!(
                    "{} must be in [0, 120000] m (the atmosphere model's range)",
                    i.altitude_m
                ),
            });
        }
        Ok(x)
    }

    fn commands(&self, file: &str) -> Result<SineCommands, ScenarioError> {
        let CommandSpec::Sine {
            mean_deg,
            amplitude_deg,
            period_s,
        } = self.commands;
        if !(period_s.is_finite() && period_s > 0.0)
            || mean_deg
                .iter()
                .chain(&amplitude_deg)
                .any(|v| !v.is_finite())
        {
            return Err(ScenarioError::Invalid {
                file: file.to_owned(),
                at: String::new(),
                field: "commands".into(),
                problem: "means and amplitudes must be finite and period_s > 0".into(),
            });
        }
        let v = |a: [f64; 3]| Vec3::from(a.map(f64::to_radians));
        Ok(SineCommands {
            mean: v(mean_deg),
            amplitude: v(amplitude_deg),
            omega: 2.0 * core::f64::consts::PI / period_s,
        })
    }

    fn observer(&self, file: &str) -> Result<AnyObserver, ScenarioError> {
        let bad = |e: sm_observers::ObserverError| ScenarioError::Invalid {
            file: file.to_owned(),
            at: String::new(),
            field: "observer".into(),
            problem: e.to_string(),
        };
        Ok(match self.observer {
            ObserverSpec::None => AnyObserver::None(cascade_core::NoObserver),
            ObserverSpec::Ftsmdo { attitude, rate } => {
                let l = |s: FtsmdoLoopSpec| {
                    FtsmdoLoop::new(
                        FtsmdoGains {
                            alpha: s.alpha,
                            k1: s.k1,
                            k2: s.k2,
                            p: s.p,
                            q: s.q,
                        },
                        s.discretization,
                        s.smoothing_tau_s,
                    )
                };
                AnyObserver::Ftsmdo(Ftsmdo {
                    attitude: l(attitude).map_err(bad)?,
                    rate: l(rate).map_err(bad)?,
                })
            }
            ObserverSpec::Linear {
                attitude_bandwidth_radps,
                rate_bandwidth_radps,
            } => AnyObserver::Linear(
                LinearDob::new(attitude_bandwidth_radps, rate_bandwidth_radps).map_err(bad)?,
            ),
        })
    }

    fn filter(&self, file: &str) -> Result<AnyFilter, ScenarioError> {
        let bad = |e: sm_filters::FilterError| ScenarioError::Invalid {
            file: file.to_owned(),
            at: String::new(),
            field: "filter".into(),
            problem: e.to_string(),
        };
        let stage = |s: StageSpec| StageGains {
            kappa: s.kappa,
            sigma: s.sigma,
            mu: s.mu_s,
        };
        Ok(match self.filter {
            FilterSpec::IntegralSliding {
                stage1,
                stage2,
                scheme,
            } => AnyFilter::IntegralSliding(
                IntegralSlidingFilter::new(stage(stage1), stage(stage2), scheme).map_err(bad)?,
            ),
            FilterSpec::Levant {
                lipschitz,
                substeps,
            } => AnyFilter::Levant(Levant::new(lipschitz, substeps).map_err(bad)?),
            FilterSpec::FirstOrder { tau_s } => {
                AnyFilter::FirstOrder(FirstOrder::new(tau_s).map_err(bad)?)
            }
        })
    }

    fn controller(&self, file: &str) -> Result<AnyController, ScenarioError> {
        let bad = |e: st_control::ControlError| ScenarioError::Invalid {
            file: file.to_owned(),
            at: String::new(),
            field: "controller".into(),
            problem: e.to_string(),
        };
        let filter = self.filter(file)?;
        Ok(match self.controller {
            ControllerSpec::SuperTwisting {
                outer_surface,
                outer_reaching,
                inner_surface,
                inner_reaching,
                derivative,
                algebraic_loop,
                filter_start,
            } => AnyController::SuperTwisting(SuperTwistingCascade {
                outer: StLoop::new(
                    "outer",
                    outer_surface,
                    outer_reaching,
                    derivative,
                    algebraic_loop,
                )
                .map_err(bad)?,
                inner: StLoop::new(
                    "inner",
                    inner_surface,
                    inner_reaching,
                    derivative,
                    algebraic_loop,
                )
                .map_err(bad)?,
                filter,
                filter_start,
            }),
            ControllerSpec::ConventionalSmc { outer, inner } => {
                AnyController::Smc(ConventionalSmc::new(outer, inner, filter).map_err(bad)?)
            }
        })
    }
}

/// The block option types a scenario names, re-exported for tools that edit scenarios.
pub mod st_reexports {
    pub use sm_observers::Discretization;
    pub use st_control::{AlgebraicLoop, FilterStart, SurfaceDerivative};
}
