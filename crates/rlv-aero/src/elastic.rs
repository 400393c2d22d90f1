//! Elastic generalized forces, Eq. (2), and the elastic coefficient increments of Remark 1.
//!
//! Model (a Parker-style fit; `vehicle-data.md` §3):
//!
//! ```text
//! N_i   = q̄ S C_Ni                                                          (2)
//! C_Ni  = N_i^{α²} α² + N_i^α α + N_i^0 + Σ_k N_i^{δk} δ_k + Σ_j N_i^{ηj} η_j
//! ΔC_X  = Σ_i C_X^{ηi} η_i      for X ∈ {L, D, l, m}   (Remark 1: lift, drag, roll, pitch)
//! ```
//!
//! α and δ in rad. η_i are modal coordinates of modes normalised to unit generalized mass, so
//! Eq. (1) reads η̈ + 2ξωη̇ + ω²η = N with N in N/kg^{1/2} (numerically N_i as printed).
//! The coefficient values of the default vehicle are **assumed** (no public source); their
//! sizing argument is in the vehicle file.

use serde::{Deserialize, Serialize};

use crate::{Deflections, Geometry};

/// Aero-elastic coefficients of one bending mode (all per rad or per unit η).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeAero {
    /// N_i^{α²}, per rad².
    pub n_alpha2: f64,
    /// N_i^α, per rad.
    pub n_alpha: f64,
    /// N_i^0.
    pub n_0: f64,
    /// N_i^δ for [δ_a, δ_f, δ_t], per rad.
    pub n_delta: [f64; 3],
    /// N_i^{ηj} for j = 1..3 (aeroelastic stiffness coupling).
    pub n_eta: [f64; 3],
    /// ∂C_L/∂η_i.
    pub lift_per_eta: f64,
    /// ∂C_D/∂η_i.
    pub drag_per_eta: f64,
    /// ∂C_l/∂η_i (roll).
    pub roll_per_eta: f64,
    /// ∂C_m/∂η_i (pitch).
    pub pitch_per_eta: f64,
}

/// The elastic increments of lift, drag, roll and pitch coefficients (Remark 1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElasticIncrements {
    /// ΔC_L.
    pub lift: f64,
    /// ΔC_D.
    pub drag: f64,
    /// ΔC_l.
    pub roll: f64,
    /// ΔC_m.
    pub pitch: f64,
}

/// The aero-elastic model of the three retained modes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticAero {
    /// One entry per retained mode (n_v = 3).
    pub modes: [ModeAero; 3],
}

impl ElasticAero {
    /// The first coefficient that is not finite, as (mode index from 0, the field's name as in
    /// a vehicle file, its value); `None` when all are finite.
    pub fn first_not_finite(&self) -> Option<(usize, &'static str, f64)> {
        self.modes.iter().enumerate().find_map(|(i, m)| {
            let named = [
                ("n_alpha2", m.n_alpha2),
                ("n_alpha", m.n_alpha),
                ("n_0", m.n_0),
                ("n_delta[0]", m.n_delta[0]),
                ("n_delta[1]", m.n_delta[1]),
                ("n_delta[2]", m.n_delta[2]),
                ("n_eta[0]", m.n_eta[0]),
                ("n_eta[1]", m.n_eta[1]),
                ("n_eta[2]", m.n_eta[2]),
                ("lift_per_eta", m.lift_per_eta),
                ("drag_per_eta", m.drag_per_eta),
                ("roll_per_eta", m.roll_per_eta),
                ("pitch_per_eta", m.pitch_per_eta),
            ];
            named
                .into_iter()
                .find(|(_, v)| !v.is_finite())
                .map(|(name, v)| (i, name, v))
        })
    }

    /// The generalized-force coefficients C_Ni (dimensionless), Eq. (2).
    pub fn force_coefficients(&self, alpha: f64, d: &Deflections, eta: &[f64; 3]) -> [f64; 3] {
        let delta = d.to_array();
        self.modes.map(|m| {
            m.n_alpha2 * alpha * alpha
                + m.n_alpha * alpha
                + m.n_0
                + dot3(&m.n_delta, &delta)
                + dot3(&m.n_eta, eta)
        })
    }

    /// The generalized forces N_i = q̄ S C_Ni of Eq. (2); `qbar` in Pa.
    pub fn generalized_forces(
        &self,
        geometry: &Geometry,
        qbar: f64,
        alpha: f64,
        d: &Deflections,
        eta: &[f64; 3],
    ) -> [f64; 3] {
        self.force_coefficients(alpha, d, eta)
            .map(|c| qbar * geometry.area_m2 * c)
    }

    /// The elastic increments ΔC_L, ΔC_D, ΔC_l, ΔC_m at modal coordinates η (Remark 1).
    pub fn increments(&self, eta: &[f64; 3]) -> ElasticIncrements {
        let mut inc = ElasticIncrements::default();
        for (m, e) in self.modes.iter().zip(eta) {
            inc.lift += m.lift_per_eta * e;
            inc.drag += m.drag_per_eta * e;
            inc.roll += m.roll_per_eta * e;
            inc.pitch += m.pitch_per_eta * e;
        }
        inc
    }
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
