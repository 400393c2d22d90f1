//! From a checked scenario to the runtime objects: the plant, the blocks, the commands, the
//! timing and the initial state. Angles are converted to radians here, once.
//!
//! Every value was checked as it was read ([`super::values`]); what is left here are the
//! checks between fields, the model's domain ([`crate::domain`]: angles wrapped or refused,
//! the initial state, the commands and the deflection limits against the aerodynamic tables'
//! grid, sane ranges of the environment and the perturbations) and the checked constructors of
//! the crates that own the objects.

use std::path::Path;

use cascade_core::Vec3;
use rlv_aero::allocation::Allocator;
use rlv_aero::atmosphere::{checked_speed_of_sound, Atmosphere, AtmosphereError};
use rlv_aero::{AeroData, TableSet};
use rlv_dynamics::{idx, Actuation, Earth, Perturbations, RlvPlant, SpeedOfSound, State, Vehicle};
use sm_filters::{FirstOrder, IntegralSlidingFilter, Levant};
use sm_observers::{Ftsmdo, FtsmdoLoop, LinearDob};
use st_control::{ConventionalSmc, NdiCascade, NdiLoopGains, StLoop, SuperTwistingCascade};

use crate::blocks::{AnyController, AnyFilter, AnyObserver};
use crate::domain::{short, wrap_deg, AeroGrid, DomainPolicy, GridAxis, OffGrid};
use crate::schema::{
    ActuationSpec, AeroSource, AtmosphereSpec, CommandSpec, ControllerSpec, FilterSpec,
    FtsmdoLoopSpec, ObserverSpec, Scenario, SoundSpec, SurfaceLimit, VehicleSource,
};
use crate::values::{Finite, NonNegative};
use crate::{ScenarioError, SineCommands};
use cascade_devices::actuator::{Actuator, Dynamics, Limits};
use cascade_devices::sensor::{Channel, Sensor};
use cascade_sim::{Devices, Timing};
use rlv_dynamics::actuators::Actuators;

/// The most samples a run keeps metrics for.
const MAX_SAMPLES: f64 = 1e8;

/// 1 ft·lbf in N·m.
const FT_LBF: f64 = 1.355_817_9;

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
    /// The sensors and the computation delay between the plant and the blocks.
    pub devices: Devices,
    /// Record every n-th sample in the trajectory (1: every sample).
    pub log_every: u32,
    /// Initial state.
    pub x0: State,
    /// What the build changed in the scenario's values, one sentence each (e.g. a bank angle
    /// wrapped to (−180°, 180°]); empty when it took every value as written.
    pub notes: Vec<String>,
}

impl Scenario {
    /// Checks the fields against each other and builds the runtime objects. `file` names the
    /// scenario in errors; relative vehicle and aero paths are resolved against `base`.
    pub fn build(&self, file: &str, base: &Path) -> Result<Built, ScenarioError> {
        crate::limits::check_bounds(self, file)?;
        let timing = self.timing(file)?;
        let mut notes = Vec::new();
        let plant = self.plant(file, base, &timing)?;
        let x0 = self.initial_state(file, &mut notes)?;
        let commands = self.commands(file, &mut notes)?;
        self.check_grid(file, &plant, &x0)?;
        Ok(Built {
            plant,
            x0,
            observer: self.observer(file)?,
            controller: self.controller(file)?,
            commands,
            timing,
            devices: self.devices(file)?,
            log_every: self.log_every.get(),
            notes,
        })
    }

    /// The timing: the sample time fits in the run, and the run's samples in the metrics.
    fn timing(&self, file: &str) -> Result<Timing, ScenarioError> {
        let invalid = |field, problem| ScenarioError::Invalid {
            file: file.to_owned(),
            field,
            problem,
        };
        let (duration, h) = (self.duration_s.get(), self.sample_time_s.get());
        if h > duration {
            return Err(invalid(
                "sample_time_s",
                format!("{h} s must not exceed duration_s = {duration} s; shorten the sample time or lengthen the run"),
            ));
        }
        let samples = duration / h;
        if samples > MAX_SAMPLES {
            return Err(invalid(
                "duration_s",
                format!("{samples:.3e} samples is more than the {MAX_SAMPLES:e} a run may have; shorten the run or lengthen sample_time_s"),
            ));
        }
        let timing = Timing {
            sample_time: h,
            substeps: self.plant_substeps.get(),
            duration,
        };
        let last_sample_s = timing.samples().saturating_sub(1) as f64 * h;
        self.metrics.check(file, duration, last_sample_s)?;
        Ok(timing)
    }

    /// The plant: vehicle, aero data, environment, actuation and the true-plant perturbations.
    fn plant(&self, file: &str, base: &Path, timing: &Timing) -> Result<RlvPlant, ScenarioError> {
        let mut vehicle = self.vehicle(file, base)?;
        self.check_scales(file)?;
        // The modes' scales act on the truth only (no block models the modes); at 1 they
        // leave every bit as it was.
        let d = &self.disturbances;
        for (mode, (f, z)) in vehicle
            .modes
            .iter_mut()
            .zip(d.mode_frequency_scale.iter().zip(&d.mode_damping_scale))
        {
            mode.frequency *= f.get();
            mode.damping *= z.get();
        }
        // RK4 is stable for a lightly damped mode while hω stays inside its stability region
        // (2√2 ≈ 2.83 on the imaginary axis); beyond it the mode grows without bound.
        const RK4_LIMIT: f64 = 2.8;
        let step = timing.sample_time / f64::from(timing.substeps.max(1));
        for (k, mode) in vehicle.modes.iter().enumerate() {
            let h_omega = step * mode.frequency;
            if !(h_omega <= RK4_LIMIT) {
                let needed = (timing.sample_time * mode.frequency / RK4_LIMIT).ceil();
                return Err(invalid(
                    file,
                    "plant_substeps",
                    format!(
                        "mode {} at {} rad/s (the vehicle's frequency × disturbances.mode_frequency_scale[{k}]) times the integration step {} s is {}, beyond RK4's stability limit {RK4_LIMIT}: raise plant_substeps to at least {} or lower the frequency",
                        k + 1,
                        short(mode.frequency),
                        short(step),
                        short(h_omega),
                        short(needed)
                    ),
                ));
            }
        }
        let allocator = self.allocator(&vehicle);
        let actuators = self.actuators(file, &allocator, timing)?;
        let atmosphere = self.atmosphere(file)?;
        let speed_of_sound = self.speed_of_sound(file)?;
        RlvPlant::builder(vehicle, self.aero(file, base)?)
            .atmosphere(atmosphere)
            .speed_of_sound(speed_of_sound)
            .earth(Earth {
                rotation: self.earth_rotation_radps.get(),
                ..Earth::default()
            })
            .actuation(self.actuation_mode())
            .allocator(allocator)
            .perturbations(self.perturbations())
            .actuators(actuators)
            .build()
            .map_err(|source| ScenarioError::Plant {
                file: file.to_owned(),
                source,
            })
    }

    fn vehicle(&self, file: &str, base: &Path) -> Result<Vehicle, ScenarioError> {
        match &self.vehicle {
            VehicleSource::WingedCone => Vehicle::winged_cone(),
            VehicleSource::File(p) => {
                let path = base.join(p);
                // A file that cannot be read is an input error with the operating system's
                // cause (a missing file is `FileNotFoundError` in Python), as for the aero file.
                let text = rlv_files::read_text(&path).map_err(|source| ScenarioError::Input {
                    file: file.to_owned(),
                    field: Some("vehicle"),
                    path: path.display().to_string(),
                    source,
                })?;
                Vehicle::from_ron(&path.display().to_string(), &text)
            }
        }
        .map_err(|source| ScenarioError::Vehicle {
            file: file.to_owned(),
            source,
        })
    }

    fn aero(&self, file: &str, base: &Path) -> Result<AeroData, ScenarioError> {
        match &self.aero {
            AeroSource::WingedConeTables => AeroData::winged_cone(),
            AeroSource::WingedConePolynomials => Ok(AeroData::Polynomials),
            AeroSource::File(p) => {
                let (path, text) = input(file, "aero", &base.join(p))?;
                match text {
                    Ok(text) => TableSet::from_ron(&path, &text).map(AeroData::Tables),
                    Err(source) => Err(rlv_aero::DatabaseError::Io { file: path, source }),
                }
            }
        }
        .map_err(|source| ScenarioError::Aero {
            file: file.to_owned(),
            source: Box::new(source),
        })
    }

    /// The atmosphere, its parameters within their sane ranges
    /// ([`rlv_aero::atmosphere::RHO0_RANGE_KGPM3`], [`rlv_aero::atmosphere::SCALE_HEIGHT_RANGE_M`]).
    fn atmosphere(&self, file: &str) -> Result<Atmosphere, ScenarioError> {
        match self.atmosphere {
            AtmosphereSpec::Us1976 => Ok(Atmosphere::Us1976),
            AtmosphereSpec::Exponential {
                rho0_kgpm3,
                scale_height_m,
            } => Atmosphere::exponential(rho0_kgpm3.get(), scale_height_m.get()).map_err(|e| {
                let field = match e {
                    AtmosphereError::Parameter { name: "rho0", .. } => {
                        "atmosphere.Exponential.rho0_kgpm3"
                    }
                    _ => "atmosphere.Exponential.scale_height_m",
                };
                invalid(file, field, e.to_string())
            }),
        }
    }

    /// The speed of sound; a constant one within
    /// [`rlv_aero::atmosphere::SPEED_OF_SOUND_RANGE_MPS`].
    fn speed_of_sound(&self, file: &str) -> Result<SpeedOfSound, ScenarioError> {
        match self.speed_of_sound {
            SoundSpec::Local => Ok(SpeedOfSound::Local),
            SoundSpec::ConstantMps(c) => checked_speed_of_sound(c.get())
                .map(SpeedOfSound::Constant)
                .map_err(|e| invalid(file, "speed_of_sound", e.to_string())),
        }
    }

    /// Every inertia and aerodynamic scale of the true plant within
    /// [`rlv_dynamics::PERTURBATION_SCALE_RANGE`], and the d_w time shift within one period.
    fn check_scales(&self, file: &str) -> Result<(), ScenarioError> {
        let (lo, hi) = rlv_dynamics::PERTURBATION_SCALE_RANGE;
        let d = &self.disturbances;
        let lists: [(&'static str, &[crate::values::Positive], &[&str]); 5] = [
            (
                "disturbances.inertia_scale",
                &d.inertia_scale,
                &["I_xx", "I_yy", "I_zz"],
            ),
            (
                "disturbances.aero_scale",
                &d.aero_scale,
                &["C_L", "C_D", "C_Y", "C_l", "C_m", "C_n"],
            ),
            (
                "disturbances.mass_scale",
                std::slice::from_ref(&d.mass_scale),
                &["m"],
            ),
            (
                "disturbances.mode_frequency_scale",
                &d.mode_frequency_scale,
                &["omega_f1", "omega_f2", "omega_f3"],
            ),
            (
                "disturbances.mode_damping_scale",
                &d.mode_damping_scale,
                &["xi_1", "xi_2", "xi_3"],
            ),
        ];
        for (field, values, names) in lists {
            for (k, (v, name)) in values.iter().zip(names).enumerate() {
                if !(lo..=hi).contains(&v.get()) {
                    return Err(invalid(
                        file,
                        field,
                        format!("entry {k} ({name}) = {} is outside [{lo}, {hi}]; a true plant more than ten times off its model is not an uncertainty the design addresses (1 for none)", short(v.get())),
                    ));
                }
            }
        }
        let shift = d.d_w_time_shift_s.get();
        if shift > Perturbations::D_W_PERIOD {
            return Err(invalid(
                file,
                "disturbances.d_w_time_shift_s",
                format!("{} s is more than 1000 s; d_w is periodic in 1000 s, so a shift in [0, 1000] reaches every phase (0 for the paper's)", short(shift)),
            ));
        }
        Ok(())
    }

    fn actuation_mode(&self) -> Actuation {
        match self.actuation {
            ActuationSpec::Paper { .. } => Actuation::Paper,
            ActuationSpec::Surfaces { .. } => Actuation::Surfaces,
        }
    }

    /// The allocation: the vehicle's deflection limit unless the scenario overrides it, one
    /// Newton iteration, the effectiveness refreshed every `jacobian_every` samples.
    fn allocator(&self, vehicle: &Vehicle) -> Allocator {
        let (limit, every) = self.actuation.allocation();
        let limit = match limit {
            SurfaceLimit::Vehicle => vehicle.surface_limit,
            SurfaceLimit::Override(deg) => deg.get().to_radians(),
        };
        Allocator {
            limits: [limit; 3],
            iterations: 1,
            // In paper mode the commanded moment is applied as such; the allocation error is
            // only a diagnostic there, and its linear prediction saves one moment evaluation
            // per sample.
            exact_achieved: self.actuation_mode() == Actuation::Surfaces,
            jacobian_every: every.get(),
        }
    }

    /// The surfaces' actuators (position limits: the allocation's) and the moment lag,
    /// discretized for the plant's integration step.
    fn actuators(
        &self,
        file: &str,
        allocator: &Allocator,
        timing: &Timing,
    ) -> Result<Actuators, ScenarioError> {
        let d = &self.devices;
        if d.moment_lag_s.is_some() && self.actuation_mode() == Actuation::Surfaces {
            return Err(invalid(
                file,
                "devices.moment_lag_s",
                "a moment lag applies to paper actuation only (with surface actuation the moment is the surfaces'); remove it or model the surfaces with devices.surface_actuators".to_owned(),
            ));
        }
        let surfaces = match d.surface_actuators {
            None => None,
            Some(spec) => {
                let rate = spec.rate_limit_degps.get().to_radians();
                let one = |i: usize| {
                    Actuator::new(
                        spec.dynamics.dynamics(),
                        Limits {
                            position: allocator.limits[i],
                            rate,
                        },
                    )
                };
                let all = [one(0), one(1), one(2)];
                let [a, f, t] = all.map(|r| {
                    r.map_err(|e| invalid(file, "devices.surface_actuators", e.to_string()))
                });
                Some([a?, f?, t?])
            }
        };
        let moment = match d.moment_lag_s {
            None => None,
            Some(tau) => Some(
                Actuator::new(
                    Dynamics::FirstOrder {
                        bandwidth_radps: 1.0 / tau.get(),
                    },
                    Limits {
                        position: f64::INFINITY,
                        rate: f64::INFINITY,
                    },
                )
                .map_err(|e| invalid(file, "devices.moment_lag_s", e.to_string()))?,
            ),
        };
        let step = timing.sample_time / f64::from(timing.substeps.max(1));
        Actuators::new(surfaces, moment, step)
            .map_err(|e| invalid(file, "devices.surface_actuators", e.to_string()))
    }

    /// The sensors (in radians) and the computation delay.
    fn devices(&self, file: &str) -> Result<Devices, ScenarioError> {
        let d = &self.devices;
        let (a, r) = (&d.attitude_sensor, &d.rate_sensor);
        let channels =
            |noise: &[NonNegative; 3], bias: &[Finite; 3], quantum: &[NonNegative; 3]| {
                [0, 1, 2].map(|i| Channel {
                    noise_density: noise[i].get().to_radians(),
                    bias: bias[i].get().to_radians(),
                    quantum: quantum[i].get().to_radians(),
                })
            };
        let attitude = Sensor::new(
            "attitude",
            channels(&a.noise_deg_per_rthz, &a.bias_deg, &a.quantum_deg),
            a.delay_samples.get(),
        )
        .map_err(|e| invalid(file, "devices.attitude_sensor", e.to_string()))?;
        let rate = Sensor::new(
            "rate",
            channels(&r.noise_degps_per_rthz, &r.bias_degps, &r.quantum_degps),
            r.delay_samples.get(),
        )
        .map_err(|e| invalid(file, "devices.rate_sensor", e.to_string()))?;
        Ok(Devices {
            attitude,
            rate,
            computation_delay: d.computation_delay_samples.get(),
            seed: d.seed,
        })
    }

    fn perturbations(&self) -> Perturbations {
        let d = &self.disturbances;
        Perturbations {
            f_omega_fraction: d.f_omega_fraction.get(),
            d_w_amplitude: d.d_w_amplitude_ftlbf.get() * FT_LBF,
            inertia_scale: d.inertia_scale.map(f64::from),
            aero_scale: d.aero_scale.map(f64::from),
            mass_scale: d.mass_scale.get(),
            d_w_time_shift: d.d_w_time_shift_s.get(),
        }
    }

    /// The initial state in SI and radians, checked against the model's domain. Bank, heading
    /// and longitude are wrapped to (−180°, 180°] (with a note when that changes them); α, β, γ
    /// and latitude were refused outside their ranges as they were read.
    fn initial_state(&self, file: &str, notes: &mut Vec<String>) -> Result<State, ScenarioError> {
        let i = &self.initial;
        let r = |d: f64| d.to_radians();
        let mut wrapped = |field: &'static str, d: f64| {
            turns_checked(file, field, d)?;
            let w = wrap_deg(d);
            if w != d {
                notes.push(format!(
                    "{field} = {}° wrapped to {}° (angles are taken in (−180°, 180°])",
                    short(d),
                    short(w)
                ));
            }
            Ok::<f64, ScenarioError>(w.to_radians())
        };
        let mut x = State::zeros();
        x[idx::H] = i.altitude_m.get();
        x[idx::V] = i.velocity_mps.get();
        x[idx::GAMMA] = r(i.flight_path_deg.get());
        x[idx::CHI] = wrapped("initial.heading_deg", i.heading_deg.get())?;
        x[idx::LAT] = r(i.latitude_deg.get());
        x[idx::LON] = wrapped("initial.longitude_deg", i.longitude_deg.get())?;
        x[idx::ALPHA] = r(i.alpha_deg.get());
        x[idx::BETA] = r(i.beta_deg.get());
        x[idx::MU] = wrapped("initial.bank_deg", i.bank_deg.get())?;
        // Beyond ten turns a second no attitude loop is flying the vehicle, and the products of
        // such rates overflow the controller's terms at the first sample.
        const RATE_LIMIT_DEGPS: f64 = 3600.0;
        if let Some(k) = (0..3).find(|&k| i.rates_degps[k].get().abs() > RATE_LIMIT_DEGPS) {
            return Err(invalid(
                file,
                "initial.rates_degps",
                format!(
                    "rate {} = {} deg/s: give body rates within ±{RATE_LIMIT_DEGPS} deg/s",
                    ["p", "q", "r"][k],
                    short(i.rates_degps[k].get())
                ),
            ));
        }
        for k in 0..3 {
            x[idx::P + k] = r(i.rates_degps[k].get());
            x[idx::ETA + k] = i.eta[k].get();
            x[idx::ETA_DOT + k] = i.eta_dot_per_s[k].get();
        }
        rlv_dynamics::state::check(&x).map_err(|source| ScenarioError::Initial {
            file: file.to_owned(),
            source,
        })?;
        Ok(x)
    }

    /// The commands in radians. The bank mean is wrapped to (−180°, 180°] (a whole turn is the
    /// same attitude); the commanded α must stay inside ±90° and β inside ±89°, the ranges the
    /// initial values are held to, whatever the domain policy.
    fn commands(&self, file: &str, notes: &mut Vec<String>) -> Result<SineCommands, ScenarioError> {
        let CommandSpec::Sine {
            mean_deg,
            amplitude_deg,
            period_s,
        } = self.commands;
        let mut mean = mean_deg.map(|d| d.get());
        let amplitude = amplitude_deg.map(|d| d.get());
        let half_turn = core::f64::consts::FRAC_PI_2;
        let singular = half_turn - rlv_dynamics::state::SINGULARITY_MARGIN;
        for (k, name, limit) in [(0, "α", half_turn), (1, "β", singular)] {
            let (lo, hi) = (mean[k] - amplitude[k].abs(), mean[k] + amplitude[k].abs());
            if !(lo.to_radians() > -limit && hi.to_radians() < limit) {
                return Err(invalid(
                    file,
                    "commands",
                    format!(
                        "the commanded {name} spans [{}°, {}°] (mean_deg[{k}] ± amplitude_deg[{k}]); keep it strictly inside ±{:.0}°",
                        short(lo),
                        short(hi),
                        limit.to_degrees()
                    ),
                ));
            }
        }
        if !(amplitude[2].abs() <= 180.0) {
            return Err(invalid(
                file,
                "commands",
                format!(
                    "amplitude_deg[2] (bank) = {}°: a bank amplitude beyond 180° repeats attitudes; keep it within ±180°",
                    short(amplitude[2])
                ),
            ));
        }
        // The sine must be resolved by the sampling (and 2π/period stay finite).
        let h = self.sample_time_s.get();
        if !(period_s.get() >= 2.0 * h) {
            return Err(invalid(
                file,
                "commands",
                format!(
                    "period_s = {} s is shorter than two samples ({} s): the commands would alias; give a period of at least 2 × sample_time_s",
                    short(period_s.get()),
                    short(2.0 * h)
                ),
            ));
        }
        turns_checked(file, "commands.mean_deg[2]", mean[2])?;
        let w = wrap_deg(mean[2]);
        if w != mean[2] {
            notes.push(format!(
                "commands.mean_deg[2] (bank) = {}° wrapped to {}° (angles are taken in (−180°, 180°])",
                short(mean[2]),
                short(w)
            ));
            mean[2] = w;
        }
        let v = |a: [f64; 3]| Vec3::from(a.map(f64::to_radians));
        Ok(SineCommands {
            mean: v(mean),
            amplitude: v(amplitude),
            omega: 2.0 * core::f64::consts::PI / period_s.get(),
        })
    }

    /// Under [`DomainPolicy::Refuse`], the initial Mach and α, the commanded α and the
    /// deflections the limits allow must lie on the grid of every aerodynamic table (nothing to
    /// check for the polynomials, which have no grid).
    fn check_grid(&self, file: &str, plant: &RlvPlant, x0: &State) -> Result<(), ScenarioError> {
        let Some(grid) = AeroGrid::of(plant.aero()).filter(|_| self.domain == DomainPolicy::Refuse)
        else {
            return Ok(());
        };
        let off = |field: &'static str, what: String| {
            ScenarioError::Domain {
            file: file.to_owned(),
            field,
            problem: format!("{what}; set `domain: Clamp` to accept it (each table then applies its own out-of-range policy)"),
        }
        };
        let (h, v) = (x0[idx::H], x0[idx::V]);
        let mach = plant
            .air_data(h, v)
            .map_err(|source| ScenarioError::Initial {
                file: file.to_owned(),
                source,
            })?
            .mach;
        if let Some(e) = grid.first_outside(GridAxis::Mach, mach, mach) {
            return Err(off("initial.velocity_mps", format!("the initial {e} (v = {} m/s at h = {h} m, speed of sound {:.1} m/s); change velocity_mps, altitude_m or speed_of_sound", short(v), v / mach)));
        }
        let alpha = x0[idx::ALPHA];
        if let Some(e) = grid.first_outside(GridAxis::Alpha, alpha, alpha) {
            return Err(off("initial.alpha_deg", format!("the initial {e}")));
        }
        if let Some(e) = self.commanded_alpha_off(&grid) {
            return Err(off(
                "commands",
                format!("the commanded {e} (mean_deg[0] ± amplitude_deg[0])"),
            ));
        }
        let limit = plant
            .allocator()
            .limits
            .iter()
            .fold(0.0f64, |m, l| m.max(*l));
        if let Some(e) = grid.first_outside_deflection(limit) {
            return Err(off("actuation.surface_limit_deg", format!("with each surface within ±{:.4}°, {e} (an elevon carries flap and aileron together, up to twice the limit); lower the limit", limit.to_degrees())));
        }
        Ok(())
    }

    /// The commanded α's range off the grid, if it is.
    fn commanded_alpha_off(&self, grid: &AeroGrid) -> Option<OffGrid> {
        let CommandSpec::Sine {
            mean_deg,
            amplitude_deg,
            ..
        } = self.commands;
        let (m, a) = (mean_deg[0].get(), amplitude_deg[0].get().abs());
        grid.first_outside(GridAxis::Alpha, (m - a).to_radians(), (m + a).to_radians())
    }

    fn observer(&self, file: &str) -> Result<AnyObserver, ScenarioError> {
        let bad = |source| ScenarioError::Observer {
            file: file.to_owned(),
            source,
        };
        let ftsmdo_loop = |s: &FtsmdoLoopSpec| {
            FtsmdoLoop::new(
                s.gains(),
                s.discretization,
                s.smoothing_tau_s.map(f64::from),
            )
            .map_err(bad)
        };
        Ok(match &self.observer {
            ObserverSpec::None => AnyObserver::None(cascade_core::NoObserver),
            ObserverSpec::Ftsmdo { attitude, rate } => AnyObserver::Ftsmdo(Ftsmdo {
                attitude: ftsmdo_loop(attitude)?,
                rate: ftsmdo_loop(rate)?,
            }),
            ObserverSpec::Linear {
                attitude_bandwidth_radps,
                rate_bandwidth_radps,
            } => AnyObserver::Linear(
                LinearDob::new(attitude_bandwidth_radps.get(), rate_bandwidth_radps.get())
                    .map_err(bad)?,
            ),
        })
    }

    fn filter(&self, file: &str) -> Result<AnyFilter, ScenarioError> {
        let bad = |source| ScenarioError::Filter {
            file: file.to_owned(),
            source,
        };
        Ok(match self.filter {
            FilterSpec::IntegralSliding {
                stage1,
                stage2,
                scheme,
            } => AnyFilter::IntegralSliding(
                IntegralSlidingFilter::new(stage1.gains(), stage2.gains(), scheme.scheme())
                    .map_err(bad)?,
            ),
            FilterSpec::Levant {
                lipschitz,
                substeps,
            } => AnyFilter::Levant(Levant::new(lipschitz.get(), substeps.get()).map_err(bad)?),
            FilterSpec::FirstOrder { tau_s } => {
                AnyFilter::FirstOrder(FirstOrder::new(tau_s.get()).map_err(bad)?)
            }
        })
    }

    fn controller(&self, file: &str) -> Result<AnyController, ScenarioError> {
        let bad = |source| ScenarioError::Controller {
            file: file.to_owned(),
            source,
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
            } => {
                let st_loop =
                    |which,
                     surface: crate::schema::SurfaceSpec,
                     reaching: crate::schema::ReachingSpec| {
                        StLoop::new(
                            which,
                            surface.gains(),
                            reaching.gains(),
                            derivative,
                            algebraic_loop,
                        )
                        .map_err(bad)
                    };
                AnyController::SuperTwisting(SuperTwistingCascade {
                    outer: st_loop("outer", outer_surface, outer_reaching)?,
                    inner: st_loop("inner", inner_surface, inner_reaching)?,
                    filter,
                    filter_start,
                })
            }
            ControllerSpec::ConventionalSmc { outer, inner } => AnyController::Smc(
                ConventionalSmc::new(outer.gains(), inner.gains(), filter).map_err(bad)?,
            ),
            ControllerSpec::DesignedSmc { .. } => {
                let (outer, inner, _) = self.designed_smc(file)?;
                AnyController::Smc(ConventionalSmc::new(outer, inner, filter).map_err(bad)?)
            }
            ControllerSpec::Ndi {
                outer,
                inner,
                use_estimate,
            } => {
                let gains = |l: crate::schema::NdiLoopSpec| {
                    NdiLoopGains::from_bandwidth(l.bandwidth_radps.get(), l.damping.get())
                        .map(|g| {
                            g.with_integral_limit(
                                l.integral_limit.map_or(f64::INFINITY, |v| v.get()),
                            )
                        })
                        .map_err(bad)
                };
                AnyController::Ndi(
                    NdiCascade::new(gains(outer)?, gains(inner)?, filter, use_estimate)
                        .map_err(bad)?,
                )
            }
        })
    }

    /// The gains of a [`ControllerSpec::DesignedSmc`]: the inner loop for d̄_w, the outer for
    /// d̄_Ω plus what the inner loop leaves: with w = ψ + σ_w, the outer sliding variable obeys
    /// σ̇_Ω = … + d_Ω + G_Ω σ_w, so its bound is d̄_Ω + ‖G_Ω‖_∞ |σ_w|, with |σ_w| the inner
    /// layer bound and ‖G_Ω‖_∞ (Eq. (23)) taken at the initial α and β.
    /// Also returns the outer loop's bound d̄ (rad/s) that its ρ is sized for.
    pub fn designed_smc(
        &self,
        file: &str,
    ) -> Result<(st_control::SmcLoopGains, st_control::SmcLoopGains, f64), ScenarioError> {
        let ControllerSpec::DesignedSmc { outer, inner } = self.controller else {
            return Err(invalid(file, "controller", "not a DesignedSmc".to_owned()));
        };
        let bad = |source| ScenarioError::Controller {
            file: file.to_owned(),
            source,
        };
        let h = self.sample_time_s.get();
        let spec = |l: crate::schema::SmcDesignLoopSpec, bound: f64| st_control::SmcDesignSpec {
            bound,
            eta: l.eta.get(),
            bandwidth: l.bandwidth_radps.get(),
            sample_time: h,
            layer_margin: l.layer_margin.get(),
        };
        let b = &self.bounds;
        let inner =
            st_control::SmcLoopGains::designed(&spec(inner, b.d_w_radps2.get())).map_err(bad)?;
        let g = rlv_dynamics::model::g_omega(
            self.initial.alpha_deg.get().to_radians(),
            self.initial.beta_deg.get().to_radians(),
        );
        let g_norm = (0..3)
            .map(|i| g.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let outer_bound = b.d_omega_radps.get() + g_norm * inner.layer_bound(b.d_w_radps2.get());
        let outer = st_control::SmcLoopGains::designed(&spec(outer, outer_bound)).map_err(bad)?;
        Ok((outer, inner, outer_bound))
    }
}

/// An input file the scenario names, read within the input-file limits
/// ([`rlv_files::read_text`]): its name and its text, or the IO error for the loader to
/// report as it always has; a file that is not a regular file, too large or not UTF-8 is the
/// scenario's error at `field`.
fn input(
    file: &str,
    field: &'static str,
    path: &Path,
) -> Result<(String, Result<String, std::io::Error>), ScenarioError> {
    let name = path.display().to_string();
    match rlv_files::read_text(path) {
        Ok(text) => Ok((name, Ok(text))),
        Err(rlv_files::FileError::Io { error, .. }) => Ok((name, Err(error))),
        Err(source) => Err(ScenarioError::Input {
            file: file.to_owned(),
            field: Some(field),
            path: name,
            source,
        }),
    }
}

/// The most an angle that is taken modulo 360° may be (ten turns): beyond it the number is a
/// slip (1e19° is a bank of −80° once wrapped, and a different one for the next bit).
const MAX_WRAPPED_DEG: f64 = 3600.0;

/// Refuses an angle at `field` beyond [`MAX_WRAPPED_DEG`].
fn turns_checked(file: &str, field: &'static str, deg: f64) -> Result<(), ScenarioError> {
    if deg.abs() <= MAX_WRAPPED_DEG {
        return Ok(());
    }
    Err(invalid(
        file,
        field,
        format!(
            "{}° is more than ten turns: give the angle within ±{MAX_WRAPPED_DEG}° (it is taken modulo 360°)",
            short(deg)
        ),
    ))
}

/// A value that does not fit with the others, at `field`.
fn invalid(file: &str, field: &'static str, problem: String) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.to_owned(),
        field,
        problem,
    }
}
