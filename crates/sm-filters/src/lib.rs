//! Command filters that give a virtual command and its derivative to an inner loop.
//!
//! One job: implement [`cascade_core::CommandFilter`] in three ways a user can swap:
//!
//! - [`IntegralSlidingFilter`]: the finite-time integral sliding-mode filter of Theorem 3,
//!   Eq. (51), with an explicit (paper), sub-stepped or implicit discretization;
//! - [`Levant`]: Levant's first-order robust exact differentiator (super-twisting form);
//! - [`FirstOrder`]: a first-order low-pass, the command filter of conventional cascade SMC.
//!
//! Also [`audit_theorem3`] for condition (52) and the ball it guarantees, and
//! [`propose_stage_gains`] for gains that guarantee a requested ball.
//!
//! What it does not do: it does not know what the command means; it filters any 3-vector.
//!
//! Cargo feature `serde` (default): `Serialize` and `Deserialize` for the parameter and scheme
//! types ([`StageGains`], [`FilterScheme`]), so that configuration files can hold them; each
//! parameter is checked as it is read ([`cascade_core::de`]), so that a bad value is refused at
//! its own place in the file. Without it (`default-features = false`) the crate does not depend
//! on serde.
//!
//! Key design decision: the filter's output derivative ψ̇_k is the rate over the coming
//! sample, ψ_{k+1} = ψ_k + h ψ̇_k. For the explicit scheme that is exactly the right-hand side
//! of Eq. (51) at the sample. Near e = 0 the term κe/(‖e‖^{1/2} + σ) has gain κ/σ (10⁴ s⁻¹ with
//! the paper's κ = 10, σ = 0.001), so the explicit scheme at 1 ms is locally unstable there and
//! settles into bounded chattering where h·κ/(‖e‖^{1/2}+σ) ≈ 2, ‖e‖ ≈ 2·10⁻⁵ (paper notes,
//! item 19). Sub-stepping moves the instability below the sub-step; the implicit (backward
//! Euler) step is unconditionally stable and removes it, at the cost of one scalar root-find.
//!
//! # Example: a command and its derivative, without differentiating the command
//!
//! The error stays in the ball of Theorem 3 ([`ball_radius`]), and the derivative is the
//! filter's own.
//!
//! ```rust
//! use cascade_core::{CommandFilter, Vec3};
//! use sm_filters::{ball_radius, FilterError, FilterScheme, IntegralSlidingFilter, StageGains};
//!
//! fn main() -> Result<(), FilterError> {
//!     let g = StageGains::PAPER;
//!     let f = IntegralSlidingFilter::new(g, g, FilterScheme::Implicit)?;
//!     let h = 1e-3;
//!     let command = |t: f64| Vec3::new(0.1 * t, (2.0 * t).sin(), -0.3);
//!     let mut st = f.init(&command(0.0));
//!     let (mut psi, mut psi_dot) = (Vec3::zeros(), Vec3::zeros());
//!     for k in 0..3000 {
//!         (psi, psi_dot) = f.step(&mut st, &command(k as f64 * h), h);
//!     }
//!     let t = 2.999;
//!     // Theorem 3: the error enters the ball of radius (σ + bound/κ)², ‖v̇‖ ≤ 2.01 here.
//!     assert!((psi - command(t)).norm() < ball_radius(&g, 2.01));
//!     assert!((psi_dot - Vec3::new(0.1, 2.0 * (2.0 * t).cos(), 0.0)).norm() < 0.2);
//!     Ok(())
//! }
//! ```

use cascade_core::audit::{Audit, Condition, Relation};
use cascade_core::{sig, CommandFilter, OutputAhead, Vec3};

// The README's examples run as doctests too (without being part of the rendered docs).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// Why filter parameters are not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FilterError {
    /// A parameter is out of range.
    #[error("filter parameter {name} = {value} is invalid: {requirement}")]
    Parameter {
        /// Name in the paper's symbols.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
}

fn positive(name: &'static str, value: f64) -> Result<(), FilterError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FilterError::Parameter {
            name,
            value,
            requirement: "must be finite and > 0",
        })
    }
}

/// Parameters of one stage of Eq. (51): κ, σ, μ_f.
///
/// Read from a configuration file (feature `serde`) as `(kappa, sigma, mu_s)`, each checked as
/// it is read: κ (rad/s²) and σ (rad/s) finite and > 0, μ_f a finite time > 0 s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct StageGains {
    /// κ_w, gain of the finite-time term.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub kappa: f64,
    /// σ_w, small regularization of ‖e‖^{1/2}.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub sigma: f64,
    /// μ_f, time constant of the linear term, s (`mu_s` in files).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "mu_s", deserialize_with = "cascade_core::de::time_s")
    )]
    pub mu: f64,
}

impl StageGains {
    /// The published values: κ = 10, σ = 0.001, μ_f = 0.01 s.
    pub const PAPER: StageGains = StageGains {
        kappa: 10.0,
        sigma: 0.001,
        mu: 0.01,
    };

    /// ė = rate(e) of Eq. (51)/(53) with the command held: −κe/(‖e‖^{1/2}+σ) − e/μ.
    #[inline]
    pub fn rate(&self, e: &Vec3) -> Vec3 {
        -e * self.gain(e.norm())
    }

    /// The scalar g(r) with ė = −g(‖e‖) e.
    #[inline]
    fn gain(&self, r: f64) -> f64 {
        self.kappa / (r.sqrt() + self.sigma) + 1.0 / self.mu
    }

    fn validate(&self) -> Result<(), FilterError> {
        positive("κ", self.kappa)?;
        positive("σ", self.sigma)?;
        positive("μ_f", self.mu)
    }

    /// Backward-Euler step of ė = −g(‖e‖)e over h: e⁺ = e/(1 + h g(‖e⁺‖)), solved for ‖e⁺‖.
    fn implicit_step(&self, e: &Vec3, h: f64) -> Vec3 {
        let r0 = e.norm();
        if r0 == 0.0 {
            return *e;
        }
        // φ(s) = s²(1 + h/μ) + hκ s²/(s + σ) − r0 is increasing in s = √r, with φ(0) = −r0 < 0
        // and φ(√r0) > 0. Bisection on [0, √r0], stopped once the bracket is narrower than
        // 10⁻¹⁵ of its upper end (at most 60 halvings); the last midpoint is the root.
        let phi =
            |s: f64| s * s * (1.0 + h / self.mu) + h * self.kappa * s * s / (s + self.sigma) - r0;
        let (mut lo, mut hi) = (0.0, r0.sqrt());
        let mut s = hi;
        for _ in 0..60 {
            s = 0.5 * (lo + hi);
            if phi(s) > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            if hi - lo <= 1e-15 * hi.max(1e-300) {
                break;
            }
        }
        e * (s * s / r0)
    }
}

/// How Eq. (51) is advanced over one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FilterScheme {
    /// One forward-Euler step per sample (the paper's): bounded chattering near e = 0.
    Explicit,
    /// `n` forward-Euler sub-steps per sample with the command held.
    Substeps(u32),
    /// One backward-Euler step per sample (unconditionally stable, no chattering).
    Implicit,
}

/// The finite-time integral sliding-mode filter of Theorem 3, Eq. (51).
///
/// Stage 1 drives ψ_w1 to the command w̄_d; stage 2 drives ψ_w2 to ψ_w1 (with e_f2 = ψ_w2 − ψ_w1,
/// paper notes, item 16). The inner loop uses ψ_w1 and its derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralSlidingFilter {
    /// Stage 1 (κ_w1, σ_w1, μ_f1).
    pub stage1: StageGains,
    /// Stage 2 (κ_w2, σ_w2, μ_f2).
    pub stage2: StageGains,
    /// Discretization.
    pub scheme: FilterScheme,
}

/// State of the two stages: (ψ_w1, ψ_w2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsfState {
    /// ψ_w1.
    pub psi1: Vec3,
    /// ψ_w2.
    pub psi2: Vec3,
}

impl IntegralSlidingFilter {
    /// A checked filter.
    pub fn new(
        stage1: StageGains,
        stage2: StageGains,
        scheme: FilterScheme,
    ) -> Result<Self, FilterError> {
        stage1.validate()?;
        stage2.validate()?;
        if let FilterScheme::Substeps(0) = scheme {
            return Err(FilterError::Parameter {
                name: "substeps",
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        Ok(Self {
            stage1,
            stage2,
            scheme,
        })
    }

    fn advance(&self, g: &StageGains, psi: &Vec3, target: &Vec3, h: f64) -> Vec3 {
        let e = psi - target;
        let e_next = match self.scheme {
            FilterScheme::Explicit => e + h * g.rate(&e),
            FilterScheme::Substeps(n) => {
                let hs = h / n as f64;
                (0..n).fold(e, |e, _| e + hs * g.rate(&e))
            }
            FilterScheme::Implicit => g.implicit_step(&e, h),
        };
        target + e_next
    }
}

impl CommandFilter for IntegralSlidingFilter {
    type State = IsfState;

    fn init(&self, psi0: &Vec3) -> IsfState {
        IsfState {
            psi1: *psi0,
            psi2: *psi0,
        }
    }

    fn step(&self, st: &mut IsfState, command: &Vec3, h: f64) -> (Vec3, Vec3) {
        let psi1 = st.psi1;
        let next1 = self.advance(&self.stage1, &psi1, command, h);
        st.psi2 = self.advance(&self.stage2, &st.psi2, &psi1, h);
        st.psi1 = next1;
        (psi1, (next1 - psi1) / h)
    }
}

impl OutputAhead for IntegralSlidingFilter {
    #[inline]
    fn output(&self, st: &IsfState) -> Option<Vec3> {
        Some(st.psi1)
    }
}

/// Condition (52) of Theorem 3 for one stage, evaluated at the error norm `error_norm`.
///
/// `rate_bound` is ω̄_d^U (stage 1: a bound on ‖ẇ_d‖) or ψ_d^U (stage 2). With β = κ/rate_bound,
/// (52) reads: μ_f > 0, σ > 0, κ > 0 and ‖e‖^{1/2} > σ + 1/β, i.e. the error is outside the ball
/// ‖e‖ ≤ (σ + 1/β)², which it then enters in finite time (practical finite-time convergence,
/// paper notes, item 18).
pub fn audit_theorem3(stage: &str, g: &StageGains, rate_bound: f64, error_norm: f64) -> Audit {
    let n = |s: &str| format!("{s}_{stage}");
    let beta = g.kappa / rate_bound;
    Audit {
        theorem: format!("Theorem 3, condition (52), stage {stage}"),
        bounds: vec![
            (n("rate bound"), rate_bound),
            (n("‖e_f‖"), error_norm),
            (n("ball radius (σ+1/β)²"), ball_radius(g, rate_bound)),
        ],
        conditions: vec![
            Condition::new(&n("μ_f"), g.mu, Relation::Greater, "0", 0.0),
            Condition::new(&n("σ"), g.sigma, Relation::Greater, "0", 0.0),
            Condition::new(&n("κ = β·bound"), g.kappa, Relation::Greater, "0", 0.0),
            Condition::new(
                &n("‖e_f‖^{1/2}"),
                error_norm.sqrt(),
                Relation::Greater,
                &n("σ + 1/β"),
                g.sigma + 1.0 / beta,
            ),
        ],
    }
}

/// Stage gains whose ball (σ + bound/κ)² has radius at most `radius` (rad/s) for the rate bound
/// `rate_bound`: κ is raised to bound/(√radius − σ) (with a relative `margin`) if needed; σ is
/// halved until √radius > σ. Says which gains changed.
///
/// Fails when the rate bound is not a finite non-negative number, the radius not finite and
/// above 10⁻²⁴ (σ is halved no further than 10⁻¹²), the margin not a finite non-negative number,
/// a starting gain not finite, or the proposed κ not finite, naming it.
pub fn propose_stage_gains(
    g: &StageGains,
    rate_bound: f64,
    radius: f64,
    margin: f64,
) -> Result<cascade_core::audit::Proposal<StageGains>, cascade_core::audit::ProposalError> {
    use cascade_core::audit::check_proposal_inputs;
    check_proposal_inputs(&[
        (
            "rate bound",
            rate_bound,
            rate_bound >= 0.0,
            "finite and ≥ 0",
        ),
        ("radius", radius, radius > 1e-24, "finite and > 1e-24"),
        (
            "margin",
            margin,
            margin >= 0.0,
            "a relative margin, finite and ≥ 0",
        ),
        ("μ_f", g.mu, true, "a starting gain, finite"),
        ("σ", g.sigma, true, "a starting gain, finite"),
        ("κ", g.kappa, true, "a starting gain, finite"),
    ])?;
    let mut out = *g;
    let mut changed = Vec::new();
    let root = radius.sqrt();
    while out.sigma >= root && out.sigma > 1e-12 {
        changed.push(("σ".to_owned(), out.sigma, out.sigma / 2.0));
        out.sigma /= 2.0;
    }
    // √radius > σ here (radius > 10⁻²⁴ and σ is halved to at most 10⁻¹²): κ_min is ≥ 0.
    let kappa = rate_bound / (root - out.sigma) * (1.0 + margin);
    check_proposal_inputs(&[(
        "proposed κ",
        kappa,
        true,
        "finite only with a smaller rate bound or a larger radius",
    )])?;
    if !(out.kappa >= kappa) {
        changed.push(("κ".to_owned(), out.kappa, kappa));
        out.kappa = kappa;
    }
    Ok(cascade_core::audit::Proposal {
        gains: out,
        changed,
    })
}

/// The radius (σ + bound/κ)² of the ball Theorem 3 guarantees the filter error enters.
pub fn ball_radius(g: &StageGains, rate_bound: f64) -> f64 {
    (g.sigma + rate_bound / g.kappa).powi(2)
}

/// Levant's first-order robust exact differentiator, per component:
/// ż₀ = −λ₁ L^{1/2} sig^{1/2}(z₀ − f) + z₁, ż₁ = −λ₀ L sign(z₀ − f), explicit Euler with
/// `substeps` per sample. Output (z₀, z₁); exact after a finite time when |f̈| ≤ L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levant {
    /// Lipschitz constant L of the derivative to estimate (bound on |f̈|).
    pub lipschitz: f64,
    /// λ₁ (1.5 is the standard choice).
    pub lambda1: f64,
    /// λ₀ (1.1 is the standard choice).
    pub lambda0: f64,
    /// Sub-steps per sample (≥ 1).
    pub substeps: u32,
}

/// Levant differentiator state (z₀, z₁).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevantState {
    /// z₀, estimate of the signal.
    pub z0: Vec3,
    /// z₁, estimate of its derivative.
    pub z1: Vec3,
}

impl Levant {
    /// A checked differentiator with the standard λ₁ = 1.5, λ₀ = 1.1.
    pub fn new(lipschitz: f64, substeps: u32) -> Result<Self, FilterError> {
        positive("L", lipschitz)?;
        if substeps == 0 {
            return Err(FilterError::Parameter {
                name: "substeps",
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        Ok(Self {
            lipschitz,
            lambda1: 1.5,
            lambda0: 1.1,
            substeps,
        })
    }
}

impl CommandFilter for Levant {
    type State = LevantState;

    fn init(&self, psi0: &Vec3) -> LevantState {
        LevantState {
            z0: *psi0,
            z1: Vec3::zeros(),
        }
    }

    fn step(&self, st: &mut LevantState, f: &Vec3, h: f64) -> (Vec3, Vec3) {
        let out = *st;
        let hs = h / self.substeps as f64;
        let (l1, l0) = (
            self.lambda1 * self.lipschitz.sqrt(),
            self.lambda0 * self.lipschitz,
        );
        for _ in 0..self.substeps {
            let e = st.z0 - f;
            let dz0 = e.map(|x| -l1 * sig(x, 0.5)) + st.z1;
            let dz1 = e.map(|x| -l0 * sig(x, 0.0));
            st.z0 += hs * dz0;
            st.z1 += hs * dz1;
        }
        (out.z0, (st.z0 - out.z0) / h)
    }
}

impl OutputAhead for Levant {
    #[inline]
    fn output(&self, st: &LevantState) -> Option<Vec3> {
        Some(st.z0)
    }
}

/// A first-order low-pass command filter ψ̇ = (v − ψ)/τ, backward Euler (stable for any h).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrder {
    /// Time constant τ, s.
    pub tau: f64,
}

impl FirstOrder {
    /// A checked filter.
    pub fn new(tau: f64) -> Result<Self, FilterError> {
        positive("τ", tau)?;
        Ok(Self { tau })
    }
}

impl CommandFilter for FirstOrder {
    type State = Vec3;

    fn init(&self, psi0: &Vec3) -> Vec3 {
        *psi0
    }

    fn step(&self, psi: &mut Vec3, v: &Vec3, h: f64) -> (Vec3, Vec3) {
        let out = *psi;
        *psi += (v - *psi) * (h / (self.tau + h));
        (out, (*psi - out) / h)
    }
}

impl OutputAhead for FirstOrder {
    #[inline]
    fn output(&self, psi: &Vec3) -> Option<Vec3> {
        Some(*psi)
    }
}
