//! The attitude commands at run time.

use cascade_core::{Reference, Vec3};

use cascade_sim::Commands;

/// The sine commands at run time (rad): Ω_d(t) = mean + amplitude · sin(ω t).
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
    /// Ω_d and its derivative Ω̇_d = amplitude · ω cos(ω t), rad and rad/s.
    #[inline]
    fn reference(&self, t: f64) -> Reference {
        let (s, c) = (self.omega * t).sin_cos();
        Reference {
            omega_d: self.mean + self.amplitude * s,
            omega_d_dot: self.amplitude * (self.omega * c),
        }
    }
}
