//! The NASA Winged-Cone coefficient fits in polynomial form.
//!
//! Source: Shaughnessy et al., NASA TM-102610 (1990), curve fits of Keshmiri, Colgren &
//! Mirmirani (AIAA 2005-6257 / 2007-6626), as transcribed in the project's vehicle data
//! (`vehicle-data.md` §2). Inside the fits α and δ are in **degrees**; the functions here
//! take radians and convert once. The fits are valid for Ma 2.5–24 and α −4°…12°; these
//! functions evaluate the polynomials wherever asked (the tables carry the range policy).

use crate::Term;

const DEG: f64 = 180.0 / core::f64::consts::PI;

/// Basis B13 = [1, Ma, α, αMa, Ma², α², (αMa)², Ma³, α³, Ma⁴, α⁴, Ma⁵, α⁵].
const CL_ALPHA: [f64; 13] = [
    -8.19e-2, 4.70e-2, 1.86e-2, -4.73e-4, -9.19e-3, -1.52e-4, 5.99e-7, 7.74e-4, 4.08e-6, -2.93e-5,
    -3.91e-7, 4.12e-7, 1.30e-8,
];
const CD_ALPHA: [f64; 13] = [
    8.717e-2, -3.307e-2, 3.179e-3, -1.250e-4, 5.036e-3, -1.100e-3, 1.405e-7, -3.658e-4, 3.175e-4,
    1.274e-5, -2.985e-5, -1.705e-7, 9.766e-7,
];
const CM_ALPHA: [f64; 13] = [
    -2.192e-2, 7.739e-3, -2.260e-3, 1.808e-4, -8.849e-4, 2.616e-4, -2.880e-7, 4.617e-5, -7.887e-5,
    -1.143e-6, 8.288e-6, 1.082e-8, -2.789e-7,
];
const CL_BETA: [f64; 13] = [
    -1.402e-1, 3.326e-2, -7.590e-4, 8.596e-6, -3.794e-3, 2.354e-6, -1.044e-8, 2.219e-4, -8.964e-18,
    -6.462e-6, 3.803e-19, 7.419e-8, -3.353e-21,
];
const CL_P: [f64; 13] = [
    -2.99e-1, 7.47e-2, 1.38e-3, -8.78e-5, -9.13e-3, -2.04e-4, -1.52e-7, 5.73e-4, -3.86e-5,
    -1.79e-5, 4.21e-6, 2.20e-7, -1.15e-7,
];
const CL_R: [f64; 13] = [
    3.82e-1, -1.06e-1, 1.94e-3, -8.15e-5, 1.45e-2, -9.76e-6, 4.49e-8, -1.02e-3, -2.70e-7, 3.56e-5,
    3.19e-8, -4.81e-7, -1.06e-9,
];
const CM_Q: [f64; 13] = [
    -1.36, 3.86e-1, 7.85e-4, 1.40e-4, -5.42e-2, 2.36e-3, -1.95e-6, 3.80e-3, -1.48e-3, -1.30e-4,
    1.69e-4, 1.71e-6, -5.93e-6,
];
const CN_R: [f64; 13] = [
    -2.41, 5.96e-1, -2.74e-3, 2.09e-4, -7.57e-2, 1.15e-3, -6.53e-8, 4.90e-3, -3.87e-4, -1.57e-4,
    3.60e-5, 1.96e-6, -1.18e-6,
];
const CN_P: [f64; 13] = [
    3.68e-1, -9.79e-2, 7.61e-16, 0.0, 1.24e-2, -4.64e-16, 0.0, -8.05e-4, 1.01e-16, 2.57e-5,
    -9.18e-18, -3.20e-7, 2.96e-19,
];
/// Basis [α, Ma, αMa, α², Ma², (αMa)², α³, Ma³, (αMa)³, α⁴, Ma⁴, (αMa)⁴, α⁵, Ma⁵, (αMa)⁵].
const CN_BETA: [f64; 15] = [
    6.998e-4,
    5.9115e-2,
    -7.525e-5,
    2.516e-4,
    -1.4824e-2,
    -2.1924e-7,
    -1.0777e-4,
    1.2692e-3,
    1.0707e-8,
    9.4989e-6,
    -4.7098e-5,
    -5.5472e-11,
    -2.5953e-7,
    6.4284e-7,
    8.5863e-14,
];
/// Basis [Ma, α, αMa, Ma², α², (αMa²)², (α²Ma)², (αMa)², (α²Ma²)², Ma³, α³, Ma⁴, α⁴, Ma⁵, α⁵].
const CY_BETA: [f64; 15] = [
    -2.9253e-1, 2.8803e-3, -2.8943e-4, 5.4822e-2, 7.3535e-4, -4.6490e-9, -2.0675e-8, 4.6205e-6,
    2.6144e-11, -4.3203e-3, -3.7405e-4, 1.5495e-4, 2.8183e-5, -2.0829e-6, -5.2083e-7,
];
/// Basis E8 = [1, α, Ma, αMa, δ, αδ, Maδ, αMaδ].
const CL_DE: [f64; 8] = [
    -1.45e-5, 1.01e-4, 7.10e-6, 4.70e-6, -4.14e-4, -3.51e-6, 8.72e-6, -1.70e-7,
];
const CM_DE: [f64; 8] = [
    -5.67e-5, -6.59e-5, -1.51e-6, -4.46e-6, 2.89e-4, 4.48e-6, -5.87e-6, 9.72e-8,
];
const CL_DR: [f64; 8] = [
    -5.0103e-19,
    6.2723e-20,
    2.3418e-20,
    -3.4201e-21,
    1.1441e-4,
    -2.6824e-6,
    -3.5496e-6,
    5.5547e-8,
];
const CN_DR: [f64; 8] = [
    2.85e-18, -3.59e-19, -1.26e-19, 1.57e-20, -5.28e-4, 1.39e-5, 1.65e-5, -3.13e-7,
];
/// Basis E9 = [1, α, Ma, α², Ma², δ, αMaδ, δ², (αMaδ)²].
const CD_DE: [f64; 9] = [
    4.5548e-4, 2.5411e-5, -1.1436e-4, 3.2187e-6, 3.0140e-6, -3.6417e-5, -5.3015e-7, 6.9629e-6,
    2.1026e-12,
];
const CD_DR: [f64; 9] = [
    7.50e-4, -2.29e-5, -9.69e-5, 8.76e-7, 2.70e-6, -1.83e-6, 9.13e-9, 1.97e-6, -1.77e-11,
];
const CY_DE: [f64; 9] = [
    -1.02e-6, -1.12e-7, 4.48e-7, 2.82e-9, -2.36e-8, 2.27e-7, 4.11e-9, -5.04e-8, 4.50e-14,
];
const CLL_DE: [f64; 9] = [
    3.570e-4, -9.569e-5, -3.598e-5, 4.950e-6, 1.411e-6, 1.170e-4, 2.794e-8, -1.160e-6, -4.641e-11,
];
const CN_DE: [f64; 9] = [
    2.10e-4, 1.83e-5, -3.56e-5, -6.39e-7, 8.16e-7, -1.30e-5, -8.93e-8, 1.97e-6, 1.41e-11,
];
/// Basis E7 = [1, α, Ma, δ, αδ, Maδ, αMaδ].
const CY_DR: [f64; 7] = [
    -1.43e-18, 4.86e-20, 1.86e-19, 3.84e-4, -1.17e-5, -1.07e-5, 2.60e-7,
];

fn dot<const N: usize>(c: &[f64; N], b: [f64; N]) -> f64 {
    c.iter().zip(b).map(|(c, b)| c * b).sum()
}

fn b13(m: f64, a: f64) -> [f64; 13] {
    let am = a * m;
    let (m2, a2) = (m * m, a * a);
    [
        1.0,
        m,
        a,
        am,
        m2,
        a2,
        am * am,
        m2 * m,
        a2 * a,
        m2 * m2,
        a2 * a2,
        m2 * m2 * m,
        a2 * a2 * a,
    ]
}

fn cn_beta_basis(m: f64, a: f64) -> [f64; 15] {
    let am = a * m;
    let p = |x: f64, k: i32| x.powi(k);
    [
        a,
        m,
        am,
        p(a, 2),
        p(m, 2),
        p(am, 2),
        p(a, 3),
        p(m, 3),
        p(am, 3),
        p(a, 4),
        p(m, 4),
        p(am, 4),
        p(a, 5),
        p(m, 5),
        p(am, 5),
    ]
}

fn cy_beta_basis(m: f64, a: f64) -> [f64; 15] {
    let p = |x: f64, k: i32| x.powi(k);
    [
        m,
        a,
        a * m,
        p(m, 2),
        p(a, 2),
        p(a * m * m, 2),
        p(a * a * m, 2),
        p(a * m, 2),
        p(a * a * m * m, 2),
        p(m, 3),
        p(a, 3),
        p(m, 4),
        p(a, 4),
        p(m, 5),
        p(a, 5),
    ]
}

fn e8(m: f64, a: f64, d: f64) -> [f64; 8] {
    [1.0, a, m, a * m, d, a * d, m * d, a * m * d]
}

fn e9(m: f64, a: f64, d: f64) -> [f64; 9] {
    let amd = a * m * d;
    [1.0, a, m, a * a, m * m, d, amd, d * d, amd * amd]
}

fn e7(m: f64, a: f64, d: f64) -> [f64; 7] {
    [1.0, a, m, d, a * d, m * d, a * m * d]
}

/// Evaluates one term of the Winged-Cone fits.
///
/// `alpha` and `delta` in rad (converted to degrees for the fit); `mach` dimensionless.
/// Basic terms ignore `delta`. Per-radian derivatives (Cl_β, Cn_β, CY_β) are per rad of β;
/// damping terms multiply the nondimensional rates p b/2V, q c̄/2V, r b/2V.
pub fn polynomial(term: Term, mach: f64, alpha: f64, delta: f64) -> f64 {
    let (m, a, d) = (mach, alpha * DEG, delta * DEG);
    match term {
        Term::ClAlpha => dot(&CL_ALPHA, b13(m, a)),
        Term::CdAlpha => dot(&CD_ALPHA, b13(m, a)),
        Term::CmAlpha => dot(&CM_ALPHA, b13(m, a)),
        Term::CRollBeta => dot(&CL_BETA, b13(m, a)),
        Term::CRollP => dot(&CL_P, b13(m, a)),
        Term::CRollR => dot(&CL_R, b13(m, a)),
        Term::CmQ => dot(&CM_Q, b13(m, a)),
        Term::CnR => dot(&CN_R, b13(m, a)),
        Term::CnP => dot(&CN_P, b13(m, a)),
        Term::CnBeta => dot(&CN_BETA, cn_beta_basis(m, a)),
        Term::CyBeta => dot(&CY_BETA, cy_beta_basis(m, a)),
        Term::ClElevon => dot(&CL_DE, e8(m, a, d)),
        Term::CdElevon => dot(&CD_DE, e9(m, a, d)),
        Term::CdRudder => dot(&CD_DR, e9(m, a, d)),
        Term::CyElevon => dot(&CY_DE, e9(m, a, d)),
        Term::CyRudder => dot(&CY_DR, e7(m, a, d)),
        Term::CRollElevon => dot(&CLL_DE, e9(m, a, d)),
        Term::CRollRudder => dot(&CL_DR, e8(m, a, d)),
        Term::CmElevon => dot(&CM_DE, e8(m, a, d)),
        Term::CnElevon => dot(&CN_DE, e9(m, a, d)),
        Term::CnRudder => dot(&CN_DR, e8(m, a, d)),
    }
}

/// The grid of the generated Winged-Cone database: Mach 2.5–24 by 0.5; α −4°…12° (the fit's
/// validity range) by 0.5° for the basic terms, whose α⁴ and α⁵ terms curve strongly, and by 1°
/// for the control increments; δ −40°…40° by 5° (an elevon carries flap ± aileron).
/// Returns (mach, α basic, α increments, δ), in degrees for the angles.
pub fn database_grid() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mach = (0..=43).map(|i| 2.5 + 0.5 * i as f64).collect();
    let alpha_fine = (0..=32).map(|i| -4.0 + 0.5 * i as f64).collect();
    let alpha = (0..=16).map(|i| -4.0 + i as f64).collect();
    let delta = (0..=16).map(|i| -40.0 + 5.0 * i as f64).collect();
    (mach, alpha_fine, alpha, delta)
}

/// Rounds to six significant figures (keeps the generated file readable and diff-friendly).
fn round6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32 - 5;
    let s = 10f64.powi(-e);
    (x * s).round() / s
}

/// Builds the default database by sampling [`polynomial`] on [`database_grid`].
///
/// Tables clamp outside the grid (the fits are not valid there and their high-order terms
/// diverge); a clamped query is reported by [`crate::Coefficients::out_of_range`].
pub fn generate_database() -> crate::database::AeroDatabaseFile {
    use crate::database::{AeroDatabaseFile, AxisFile, TableFile};
    use crate::table::OutOfRange;
    let (mach, alpha_fine, alpha_coarse, delta) = database_grid();
    let axis = |q: &str, u: &str, p: &Vec<f64>| AxisFile {
        quantity: q.into(),
        unit: u.into(),
        points: p.clone(),
    };
    let tables = Term::ALL
        .iter()
        .map(|&term| {
            let alpha = if term.has_delta() {
                &alpha_coarse
            } else {
                &alpha_fine
            };
            let mut axes = vec![axis("mach", "1", &mach), axis("alpha", "deg", alpha)];
            let deltas: Vec<f64> = if term.has_delta() {
                axes.push(axis("delta", "deg", &delta));
                delta.clone()
            } else {
                vec![0.0]
            };
            let mut values = Vec::with_capacity(mach.len() * alpha.len() * deltas.len());
            for m in &mach {
                for a in alpha {
                    for d in &deltas {
                        values.push(round6(polynomial(term, *m, a / DEG, d / DEG)));
                    }
                }
            }
            TableFile {
                coefficient: term.name().into(),
                source: format!(
                    "{} fit of Keshmiri, Colgren & Mirmirani (AIAA 2005-6257) to NASA TM-102610, \
                     sampled by `cargo xtask gen-aero`",
                    term.name()
                ),
                out_of_range: OutOfRange::Clamp,
                axes,
                values,
            }
        })
        .collect();
    AeroDatabaseFile {
        name: "winged-cone".into(),
        description: "NASA Winged-Cone generic hypersonic vehicle, rigid-body aerodynamic \
                      coefficients. Angles in the axes are degrees; coefficients are \
                      dimensionless; Cl_beta, Cn_beta, CY_beta are per radian of sideslip; \
                      damping terms multiply p b/2V, q c/2V, r b/2V."
            .into(),
        provenance: vec![
            "Shaughnessy, Pinckney, McMinn, Cruz & Kelley, Hypersonic vehicle simulation model: \
             winged-cone configuration, NASA TM-102610 (1990)."
                .into(),
            "Polynomial fits: Keshmiri, Colgren & Mirmirani, AIAA 2005-6257 and AIAA 2007-6626; \
             coefficients as transcribed in the public MATLAB implementation \
             shizhuozhang/winged-cone-HFV-model-YkZ (AeroCoefficent.m)."
                .into(),
            "Cm_dr (rudder pitch moment) is omitted: the published fit is not an increment \
             (assumed, see vehicle-data.md 2.2)."
                .into(),
            "Sampled on Mach 2.5..24 step 0.5; alpha -4..12 deg step 0.5 (basic terms) or 1 \
             (increments); delta -40..40 deg step 5; rounded to 6 significant figures."
                .into(),
        ],
        tables,
    }
}

/// The default database as the RON text committed in `data/` (what `cargo xtask gen-aero` writes).
pub fn database_ron() -> String {
    let cfg = ron::ser::PrettyConfig::new()
        .compact_arrays(true)
        .struct_names(true)
        .depth_limit(4);
    ron::ser::to_string_pretty(&generate_database(), cfg).expect("the database serializes") + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Transcription check against `vehicle-data.md` §2.3 (2–3 significant figures).
    #[test]
    fn sanity_table_of_the_vehicle_data() {
        let rows: [(f64, f64, [f64; 6]); 4] = [
            (6.0, 5.0, [0.0775, 0.0151, -0.0039, -0.041, 0.038, -0.53]),
            (10.0, 5.0, [0.0587, 0.0112, 0.0008, -0.026, -0.031, -0.43]),
            (15.0, 10.0, [0.1119, 0.0280, 0.0016, -0.023, -0.070, -0.41]),
            (20.0, 10.0, [0.1061, 0.0256, 0.0043, -0.020, -0.078, -0.39]),
        ];
        let terms = [
            Term::ClAlpha,
            Term::CdAlpha,
            Term::CmAlpha,
            Term::CRollBeta,
            Term::CnBeta,
            Term::CyBeta,
        ];
        for (m, a, want) in rows {
            for (t, w) in terms.iter().zip(want) {
                let got = polynomial(*t, m, a / DEG, 0.0);
                // Half a unit in the last printed digit, plus 1 % for rounding of the inputs.
                let tol = 0.5 * 10f64.powi(w.abs().log10().floor() as i32 - 1) + 0.01 * w.abs();
                assert!(
                    (got - w).abs() <= tol,
                    "{t:?} at Ma {m}, α {a}°: {got} vs {w}"
                );
            }
        }
    }
}
