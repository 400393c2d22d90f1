//! A plant and a PD law to test blocks on, and conformance suites for every trait of `cascade-core`.
//!
//! The [`DoubleIntegrator`] is the simplest plant in the cascade form (21)–(22):
//! Ω̇ = w + d_Ω(t), ẇ = u + d_w(t) (G_Ω = I, F_Ω = 0, G_w = 0, F_w = I). It lets the observer,
//! filter and controller crates test themselves on the same engine the vehicle runs on,
//! without a vehicle. The suites in [`conformance`] are generic over the trait: every
//! implementation in the workspace runs the same checks.

use core::ops::{Add, Mul};

use cascade_core::{
    BlockError, CascadeSample, CascadeTerms, ControlOutput, Controller, DisturbanceEstimate, Mat3,
    Plant, Reference, Sensing, Vec3,
};
use cascade_devices::sensor::{Sensor, SensorState};

use crate::engine::Commands;
use crate::probe::{Flow, Probe, ProbeError, Record};

pub mod conformance;

/// The state (Ω, w) of a plant whose state is its cascade part only.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CascadeState {
    /// Outer state Ω.
    pub omega: Vec3,
    /// Inner state w.
    pub w: Vec3,
}

impl Add for CascadeState {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            omega: self.omega + o.omega,
            w: self.w + o.w,
        }
    }
}

impl Mul<f64> for CascadeState {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self {
            omega: self.omega * s,
            w: self.w * s,
        }
    }
}

/// Why the double integrator cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DoubleIntegratorError {
    /// The state or the input is NaN or infinite.
    #[error("{quantity} is not finite at t = {t} s; the loop has diverged")]
    NonFinite {
        /// Which quantity.
        quantity: &'static str,
        /// Time, s.
        t: f64,
    },
}

/// The double-integrator cascade Ω̇ = w + d_Ω(t), ẇ = u + d_w(t).
#[derive(Debug, Clone, Copy)]
pub struct DoubleIntegrator {
    /// The disturbances (d_Ω(t), d_w(t)).
    pub disturbance: fn(f64) -> (Vec3, Vec3),
}

impl DoubleIntegrator {
    /// Smooth disturbances with ‖d_Ω‖ ≤ 0.6 and ‖d_w‖ ≤ 2.6 and bounded derivatives.
    pub const SMOOTH: Self = Self {
        disturbance: smooth_disturbance,
    };

    /// The known terms: G_Ω = I, F_Ω = 0, G_w = 0, F_w = I.
    pub fn terms() -> CascadeTerms {
        CascadeTerms {
            g_omega: Mat3::identity(),
            f_omega: Vec3::zeros(),
            g_w: Mat3::zeros(),
            f_w: Mat3::identity(),
        }
    }
}

/// The disturbances of [`DoubleIntegrator::SMOOTH`].
pub fn smooth_disturbance(t: f64) -> (Vec3, Vec3) {
    (
        Vec3::new(
            0.3 + 0.2 * (0.5 * t).sin(),
            -0.2 + 0.1 * (0.3 * t).cos(),
            0.1 * (0.7 * t).sin(),
        ),
        Vec3::new(
            1.5 + 0.5 * (0.4 * t).sin(),
            1.0 + 0.5 * (0.25 * t).cos(),
            -1.2 + 0.3 * (0.6 * t).sin(),
        ),
    )
}

fn finite(quantity: &'static str, t: f64, v: &Vec3) -> Result<(), DoubleIntegratorError> {
    if cascade_core::all_finite(v) {
        Ok(())
    } else {
        Err(DoubleIntegratorError::NonFinite { quantity, t })
    }
}

impl Plant for DoubleIntegrator {
    type State = CascadeState;
    type Input = Vec3;
    type Actuator = ();
    type Error = DoubleIntegratorError;

    fn derivative(
        &self,
        t: f64,
        x: &CascadeState,
        u: &Vec3,
    ) -> Result<CascadeState, DoubleIntegratorError> {
        let (d_omega, d_w) = (self.disturbance)(t);
        Ok(CascadeState {
            omega: x.w + d_omega,
            w: u + d_w,
        })
    }

    fn sample(&self, t: f64, x: &CascadeState) -> Result<CascadeSample, DoubleIntegratorError> {
        finite("Ω", t, &x.omega)?;
        finite("w", t, &x.w)?;
        Ok(CascadeSample {
            t,
            omega: x.omega,
            w: x.w,
            terms: Self::terms(),
        })
    }

    fn actuate(
        &self,
        t: f64,
        _x: &CascadeState,
        u: &Vec3,
        _actuator: &mut (),
    ) -> Result<Vec3, DoubleIntegratorError> {
        finite("u", t, u)?;
        Ok(*u)
    }

    fn cascade_part(&self, x: &CascadeState) -> (Vec3, Vec3) {
        (x.omega, x.w)
    }
}

/// Sensors of Ω and w for a plant whose state is its cascade part ([`CascadeState`]): the
/// measured state is the two readings.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CascadeSensors {
    /// The sensor of Ω.
    pub attitude: Sensor,
    /// The sensor of w.
    pub rate: Sensor,
    /// Seed of the noise: Ω's channels draw from streams 0–2 of it, w's from streams 3–5.
    pub seed: u64,
}

impl<P: Plant<State = CascadeState> + ?Sized> Sensing<P> for CascadeSensors {
    type Memory = [SensorState; 2];

    fn is_exact(&self) -> bool {
        self.attitude.is_exact() && self.rate.is_exact()
    }

    fn start(&self, sample_time: f64) -> [SensorState; 2] {
        [
            self.attitude.start(self.seed, 0, sample_time),
            self.rate.start(self.seed, 3, sample_time),
        ]
    }

    fn measure(
        &self,
        _plant: &P,
        [a, r]: &mut [SensorState; 2],
        _t: f64,
        x: &CascadeState,
    ) -> CascadeState {
        CascadeState {
            omega: self.attitude.measure(a, &x.omega),
            w: self.rate.measure(r, &x.w),
        }
    }
}

/// A controller that ignores the measurement and applies a known input u(t) (to test
/// observers on an input that does not depend on their estimates).
#[derive(Debug, Clone, Copy)]
pub struct OpenLoop {
    /// The input u(t).
    pub input: fn(f64) -> Vec3,
}

impl Controller for OpenLoop {
    type State = ();

    fn init(
        &self,
        _y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
    ) -> Result<(), BlockError> {
        Ok(())
    }

    fn step(
        &self,
        _s: &mut (),
        y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
        _dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        Ok(ControlOutput {
            u: (self.input)(y.t),
            rate_command: Vec3::zeros(),
            rate_reference: Vec3::zeros(),
            rate_reference_dot: Vec3::zeros(),
            direct: None,
        })
    }
}

/// A PD law with disturbance rejection, u = −4 (Ω − Ω_d) − 4 w − d̂_w, that echoes what it saw:
/// its rate command is the measured Ω and its rate reference the measured w, so that a test can
/// read from the record what the controller was shown (after sensors and delays).
#[derive(Debug, Clone, Copy, Default)]
pub struct Pd;

impl Controller for Pd {
    type State = ();

    fn init(
        &self,
        _y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
    ) -> Result<(), BlockError> {
        Ok(())
    }

    fn step(
        &self,
        _s: &mut (),
        y: &CascadeSample,
        r: &Reference,
        d: &DisturbanceEstimate,
        _dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        Ok(ControlOutput {
            u: -(y.omega - r.omega_d) * 4.0 - y.w * 4.0 - d.d_w,
            rate_command: y.omega,
            rate_reference: y.w,
            rate_reference_dot: Vec3::zeros(),
            direct: None,
        })
    }
}

/// Commands given by a function of time.
#[derive(Debug, Clone, Copy)]
pub struct CommandFn(pub fn(f64) -> Reference);

impl Commands for CommandFn {
    #[inline]
    fn reference(&self, t: f64) -> Reference {
        (self.0)(t)
    }
}

/// Commands that hold Ω_d = 0.
pub const ZERO_COMMAND: CommandFn = CommandFn(|_| Reference {
    omega_d: Vec3::new(0.0, 0.0, 0.0),
    omega_d_dot: Vec3::new(0.0, 0.0, 0.0),
});

/// A probe that keeps every record it sees (for tests and short runs: it grows with the run).
pub struct Trace<S, I> {
    /// The records, in sample order.
    pub records: Vec<Record<S, I>>,
}

impl<S, I> Default for Trace<S, I> {
    fn default() -> Self {
        Self {
            records: Vec::new(),
        }
    }
}

impl<S: Copy, I: Copy> Probe<S, I> for Trace<S, I> {
    fn observe(&mut self, rec: &Record<S, I>) -> Result<Flow, ProbeError> {
        self.records.push(*rec);
        Ok(Flow::Continue)
    }
}
