//! What the flight computer knows of the RLV's state: the sensors of the attitude angles, the
//! body rates and the navigation quantities, and what the nominal model assumes of the rest
//! ([`cascade_core::Sensing`]).
//!
//! The measured state x̂ that the observer, the controller and the allocation are evaluated at
//! (G_Ω, F_Ω, G_w, F_w of Eqs. (23)–(25) and the allocation's q̄, Mach, α, β) is:
//!
//! | components        | in x̂                                                         |
//! |-------------------|---------------------------------------------------------------|
//! | α, β, μ           | the attitude sensor's reading                                 |
//! | p, q, r           | the rate sensor's reading                                     |
//! | h, v, γ           | the navigation sensor's reading (h and v give Mach and q̄)     |
//! | η, η̇              | the true modal state, or 0 ([`ModalKnowledge`])                |
//! | χ, latitude, longitude | 0: no model term of the blocks reads them             |
//!
//! Each sensor is a [`Sensor`] of `cascade-devices` (white noise, bias, quantization, delay),
//! with its own noise streams of one seed. With exact sensors and [`ModalKnowledge::Exact`] the
//! stage is exact ([`Sensing::is_exact`]): the blocks are evaluated at the true state, the
//! paper's loop bit for bit.

use cascade_core::{Plant, Sensing, Vec3};
use cascade_devices::sensor::{Sensor, SensorState};

use crate::state::{idx, State};

/// The noise stream of the first attitude channel ([`RlvSensors::seed`]; the channels take
/// streams 0–2).
pub const ATTITUDE_STREAM: u64 = 0;
/// The noise stream of the first rate channel (streams 3–5).
pub const RATE_STREAM: u64 = 3;
/// The noise stream of the first navigation channel (streams 6–8).
pub const NAVIGATION_STREAM: u64 = 6;

/// What the flight computer knows of the elastic modes η, η̇ (Eqs. (1)–(2)), which no sensor
/// of [`RlvSensors`] reads: the nominal model's elastic increments of lift (Remark 1) and the
/// elastic moment that the allocation subtracts from the command are taken at it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum ModalKnowledge {
    /// The true modal state, as if measured without error (the paper's loop, where the model
    /// terms are those of the true state).
    #[default]
    Exact,
    /// Not known: η = η̇ = 0 in the nominal model, the elastic effects left to the observers as
    /// part of the lumped disturbances.
    Unknown,
}

/// The RLV's sensing stage: the sensors of [α, β, μ] (rad), [p, q, r] (rad/s) and
/// [h (m), v (m/s), γ (rad)], the knowledge of the elastic modes, and the seed of the noise.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RlvSensors {
    /// The sensor of Ω = [α, β, μ], rad.
    pub attitude: Sensor,
    /// The sensor of w = [p, q, r], rad/s.
    pub rate: Sensor,
    /// The navigation and air-data sensor of [h, v, γ]: altitude in m, speed in m/s and
    /// flight-path angle in rad.
    pub navigation: Sensor,
    /// What the nominal model takes for η, η̇.
    pub modes: ModalKnowledge,
    /// Seed of the noise: the attitude channels draw from streams 0–2 of it, the rate
    /// channels from 3–5, the navigation channels from 6–8.
    pub seed: u64,
}

impl RlvSensors {
    /// The measured state at `x` ([`Sensing::measure`]).
    fn measured(&self, memory: &mut [SensorState; 3], x: &State) -> State {
        let [a, r, n] = memory;
        let read = |s: &Sensor, m: &mut SensorState, first: usize| {
            s.measure(m, &Vec3::new(x[first], x[first + 1], x[first + 2]))
        };
        let omega = read(&self.attitude, a, idx::ALPHA);
        let w = read(&self.rate, r, idx::P);
        let nav = self
            .navigation
            .measure(n, &Vec3::new(x[idx::H], x[idx::V], x[idx::GAMMA]));
        let mut xm = *x;
        for i in 0..3 {
            xm[idx::ALPHA + i] = omega[i];
            xm[idx::P + i] = w[i];
        }
        xm[idx::H] = nav[0];
        xm[idx::V] = nav[1];
        xm[idx::GAMMA] = nav[2];
        for i in [idx::CHI, idx::LAT, idx::LON] {
            xm[i] = 0.0;
        }
        if self.modes == ModalKnowledge::Unknown {
            for i in 0..3 {
                xm[idx::ETA + i] = 0.0;
                xm[idx::ETA_DOT + i] = 0.0;
            }
        }
        xm
    }
}

impl<P: Plant<State = State> + ?Sized> Sensing<P> for RlvSensors {
    type Memory = [SensorState; 3];

    fn is_exact(&self) -> bool {
        self.attitude.is_exact()
            && self.rate.is_exact()
            && self.navigation.is_exact()
            && self.modes == ModalKnowledge::Exact
    }

    fn start(&self, sample_time: f64) -> [SensorState; 3] {
        [
            self.attitude.start(self.seed, ATTITUDE_STREAM, sample_time),
            self.rate.start(self.seed, RATE_STREAM, sample_time),
            self.navigation
                .start(self.seed, NAVIGATION_STREAM, sample_time),
        ]
    }

    #[inline]
    fn measure(&self, _plant: &P, memory: &mut [SensorState; 3], _t: f64, x: &State) -> State {
        self.measured(memory, x)
    }
}
