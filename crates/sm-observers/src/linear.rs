//! A linear disturbance observer (the classical baseline; no finite-time claim).
//!
//! Per loop: Ż = a + d̂ + l₁ (x − Z), d̂̇ = l₂ (x − Z), explicit Euler. With l₁ = 2ω₀ and
//! l₂ = ω₀² the error dynamics have a double pole at −ω₀, and a constant disturbance is
//! recovered exactly; a varying one with a lag of about 2/ω₀.

use cascade_core::{CascadeSample, DisturbanceEstimate, Observer, Vec3};

use crate::ObserverError;

/// A linear observer for both loops with bandwidth ω₀ (rad/s) per loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearDob {
    /// Bandwidth of the attitude loop, rad/s.
    pub attitude_bandwidth: f64,
    /// Bandwidth of the rate loop, rad/s.
    pub rate_bandwidth: f64,
}

/// Observer state of one loop: (Z, d̂).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearDobState {
    z: [Vec3; 2],
    d: [Vec3; 2],
}

impl LinearDob {
    /// A checked observer; explicit Euler needs ω₀ h < 1 to be stable at sample time h.
    pub fn new(attitude_bandwidth: f64, rate_bandwidth: f64) -> Result<Self, ObserverError> {
        for (name, v) in [
            ("ω₀ (attitude)", attitude_bandwidth),
            ("ω₀ (rate)", rate_bandwidth),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ObserverError::Gain {
                    name,
                    value: v,
                    requirement: "must be finite and > 0",
                });
            }
        }
        Ok(Self {
            attitude_bandwidth,
            rate_bandwidth,
        })
    }

    fn bandwidth(&self, k: usize) -> f64 {
        [self.attitude_bandwidth, self.rate_bandwidth][k]
    }
}

impl Observer for LinearDob {
    type State = LinearDobState;

    fn init(&self, y: &CascadeSample) -> LinearDobState {
        LinearDobState {
            z: [y.omega, y.w],
            d: [Vec3::zeros(); 2],
        }
    }

    fn correct(&self, s: &mut LinearDobState, _y: &CascadeSample, _dt: f64) -> DisturbanceEstimate {
        DisturbanceEstimate {
            d_omega: s.d[0],
            d_w: s.d[1],
        }
    }

    fn predict(&self, s: &mut LinearDobState, y: &CascadeSample, u: &Vec3, dt: f64) {
        let known = [y.terms.attitude_drift(&y.w), y.terms.rate_drift(&y.w, u)];
        let x = [y.omega, y.w];
        for k in 0..2 {
            let w0 = self.bandwidth(k);
            let e = x[k] - s.z[k];
            s.z[k] += dt * (known[k] + s.d[k] + 2.0 * w0 * e);
            s.d[k] += dt * w0 * w0 * e;
        }
    }
}
