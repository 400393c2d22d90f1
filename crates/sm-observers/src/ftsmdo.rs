//! The fast-terminal sliding-mode disturbance observer of Theorem 1, Eqs. (27)–(31).

use cascade_core::audit::{
    check_proposal_inputs, Audit, Condition, Proposal, ProposalError, Relation,
};
use cascade_core::{unit, CascadeSample, DisturbanceEstimate, Observer, Power, Vec3};

use crate::ObserverError;

/// Gains of one loop of the observer: α, k₁, k₂ and the exponent pair p > q > 0.
///
/// Read from a configuration file (feature `serde`), each gain is checked as it is read (α
/// finite and ≥ 0, the others finite and > 0); p > q is for [`validate`](Self::validate).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct FtsmdoGains {
    /// Switching gain α (units of the disturbance), condition (29): α ≥ d̄.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::non_negative")
    )]
    pub alpha: f64,
    /// k₁ > 0, gain of sig^{p/q}.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub k1: f64,
    /// k₂ > 0, gain of sig^{q/p}; it alone sets the finite-time bound.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub k2: f64,
    /// p, with p > q > 0.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub p: f64,
    /// q.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub q: f64,
}

impl FtsmdoGains {
    /// The published gains (Section 4.1): α = 3.5, k₁ = 80, k₂ = 0.2, p = 3, q = 2.
    pub const PAPER: FtsmdoGains = FtsmdoGains {
        alpha: 3.5,
        k1: 80.0,
        k2: 0.2,
        p: 3.0,
        q: 2.0,
    };

    /// Checks the structural part of (29) (signs and p > q > 0); α ≥ d̄ is for [`audit_theorem1`].
    pub fn validate(&self) -> Result<(), ObserverError> {
        let checks = [
            ("α", self.alpha, self.alpha >= 0.0, "must be finite and ≥ 0"),
            ("k₁", self.k1, self.k1 > 0.0, "must be finite and > 0"),
            ("k₂", self.k2, self.k2 > 0.0, "must be finite and > 0"),
            ("q", self.q, self.q > 0.0, "must be finite and > 0"),
            ("p", self.p, self.p > self.q, "must be finite and > q"),
        ];
        for (name, value, ok, requirement) in checks {
            if !(ok && value.is_finite()) {
                return Err(ObserverError::Gain {
                    name,
                    value,
                    requirement,
                });
            }
        }
        Ok(())
    }

    /// The exponents p/q and q/p of the continuous injection, classified once.
    fn powers(&self) -> [Power; 2] {
        [Power::new(self.p / self.q), Power::new(self.q / self.p)]
    }

    /// The injection of Eqs. (27)–(28) without its switching part,
    /// −k₁ sig^{p/q}(A) − k₂ sig^{q/p}(A), with the exponents classified once.
    #[inline]
    fn continuous_injection_with(&self, a: &Vec3, [pq, qp]: &[Power; 2]) -> Vec3 {
        -self.k1 * pq.sig_vec(a) - self.k2 * qp.sig_vec(a)
    }
}

/// How the switching term −α A/‖A‖ is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Discretization {
    /// Forward Euler of (30)–(31), the paper's: the injection uses A at the start of the step.
    Explicit,
    /// Implicit Euler of the set-valued switching term (event-capturing): it uses A at the end
    /// of the step, computed in closed form; the power terms stay explicit.
    Implicit,
}

/// One loop (Ω or w) of the observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FtsmdoLoop {
    gains: FtsmdoGains,
    discretization: Discretization,
    smoothing: Option<f64>,
    /// The exponents of the gains, classified once at construction.
    powers: [Power; 2],
}

/// The evolving state of one loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopState {
    /// Z, the observer's copy of the measured state (for Implicit: the prediction before the
    /// switching correction).
    pub z: Vec3,
    /// The estimation error A = Z − x after the last correction.
    pub a: Vec3,
    /// The raw estimate d̂ (the injection), Eqs. (27)–(28).
    pub raw: Vec3,
    /// The estimate handed out (smoothed if smoothing is on).
    pub estimate: Vec3,
    /// The continuous injection applied over the current interval (Implicit only).
    continuous: Vec3,
}

/// Checks the time constant of the optional smoothing: finite and > 0, or absent.
fn check_smoothing(smoothing: Option<f64>) -> Result<(), ObserverError> {
    match smoothing {
        Some(tau) if !(tau.is_finite() && tau > 0.0) => Err(ObserverError::Gain {
            name: "smoothing time constant",
            value: tau,
            requirement: "must be finite and > 0 (or absent)",
        }),
        _ => Ok(()),
    }
}

/// One loop of the observer as a configuration file writes it: the gains of Eqs. (27)–(31),
/// how the switching term is sampled, and the optional smoothing of the estimate.
///
/// Read from a file (feature `serde`), each number is checked as it is read (α finite and
/// ≥ 0, k₁, k₂, p, q finite and > 0, the smoothing a finite time > 0 s), so that a parser that
/// locates its errors reports a bad value at the value; the condition between the gains
/// (p > q) is [`validate`](Self::validate)'s, and [`build`](Self::build) makes the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct FtsmdoLoopConfig {
    /// Switching gain α ≥ 0 (condition (29): α ≥ d̄).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::non_negative")
    )]
    pub alpha: f64,
    /// k₁ > 0, gain of sig^{p/q}.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub k1: f64,
    /// k₂ > 0, gain of sig^{q/p}.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub k2: f64,
    /// p, with p > q.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub p: f64,
    /// q > 0.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub q: f64,
    /// How the switching term is sampled.
    pub discretization: Discretization,
    /// Time constant of an optional first-order smoothing of the estimate, s (`None`: off).
    #[cfg_attr(
        feature = "serde",
        serde(default, deserialize_with = "cascade_core::de::option_time_s")
    )]
    pub smoothing_tau_s: Option<f64>,
}

impl FtsmdoLoopConfig {
    /// The loop's gains.
    pub fn gains(&self) -> FtsmdoGains {
        FtsmdoGains {
            alpha: self.alpha,
            k1: self.k1,
            k2: self.k2,
            p: self.p,
            q: self.q,
        }
    }

    /// Checks what [`FtsmdoLoop::new`] checks: the structural part of condition (29)
    /// ([`FtsmdoGains::validate`]: signs and p > q > 0) and the smoothing's time constant.
    pub fn validate(&self) -> Result<(), ObserverError> {
        self.gains().validate()?;
        check_smoothing(self.smoothing_tau_s)
    }

    /// The loop ([`FtsmdoLoop::new`] with these gains, discretization and smoothing).
    pub fn build(&self) -> Result<FtsmdoLoop, ObserverError> {
        FtsmdoLoop::new(self.gains(), self.discretization, self.smoothing_tau_s)
    }
}

impl FtsmdoLoop {
    /// A loop with checked gains.
    pub fn new(
        gains: FtsmdoGains,
        discretization: Discretization,
        smoothing: Option<f64>,
    ) -> Result<Self, ObserverError> {
        gains.validate()?;
        check_smoothing(smoothing)?;
        Ok(Self {
            gains,
            discretization,
            smoothing,
            powers: gains.powers(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &FtsmdoGains {
        &self.gains
    }

    /// Sampling of the switching term.
    pub fn discretization(&self) -> Discretization {
        self.discretization
    }

    /// Time constant of the optional first-order smoothing of the estimate, s (None: off).
    pub fn smoothing(&self) -> Option<f64> {
        self.smoothing
    }

    /// Z(0) = x(0), so A(0) = 0 and d̂(0) = 0 (paper notes, item 10).
    pub fn init(&self, x: &Vec3) -> LoopState {
        LoopState {
            z: *x,
            a: Vec3::zeros(),
            raw: Vec3::zeros(),
            estimate: Vec3::zeros(),
            continuous: Vec3::zeros(),
        }
    }

    /// Uses the measurement `x` and returns the estimate d̂ (Eqs. (27)–(28)).
    pub fn correct(&self, st: &mut LoopState, x: &Vec3, h: f64) -> Vec3 {
        let g = &self.gains;
        match self.discretization {
            Discretization::Explicit => {
                st.a = st.z - x;
                st.raw = -g.alpha * unit(&st.a) + g.continuous_injection_with(&st.a, &self.powers);
            }
            Discretization::Implicit => {
                // Ā: error of the prediction made without the switching term.
                let a_bar = st.z - x;
                let n = a_bar.norm();
                let switching = if n <= h * g.alpha {
                    // The set-valued sign absorbs the whole error: A⁺ = 0.
                    -a_bar / h
                } else {
                    -g.alpha * a_bar / n
                };
                st.a = a_bar + h * switching;
                st.z = x + st.a;
                st.raw = switching + st.continuous;
            }
        }
        st.estimate = match self.smoothing {
            None => st.raw,
            // Backward-Euler low-pass: stable for any step.
            Some(tau) => st.estimate + (st.raw - st.estimate) * (h / (tau + h)),
        };
        st.estimate
    }

    /// Advances Z over one step with the known rate `known` (G w + F, or G_w w + F_w u).
    pub fn predict(&self, st: &mut LoopState, known: &Vec3, h: f64) {
        match self.discretization {
            Discretization::Explicit => st.z += h * (st.raw + known),
            Discretization::Implicit => {
                st.continuous = self.gains.continuous_injection_with(&st.a, &self.powers);
                st.z += h * (known + st.continuous);
            }
        }
    }
}

/// The two-loop observer of Theorem 1: one loop on Ω (Eq. (30)), one on w (Eq. (31)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ftsmdo {
    /// Outer (attitude) loop, estimating d_Ω.
    pub attitude: FtsmdoLoop,
    /// Inner (rate) loop, estimating d_w.
    pub rate: FtsmdoLoop,
}

/// The state of both loops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FtsmdoState {
    /// Attitude loop.
    pub attitude: LoopState,
    /// Rate loop.
    pub rate: LoopState,
}

impl Observer for Ftsmdo {
    type State = FtsmdoState;

    fn init(&self, y: &CascadeSample) -> FtsmdoState {
        FtsmdoState {
            attitude: self.attitude.init(&y.omega),
            rate: self.rate.init(&y.w),
        }
    }

    fn correct(&self, s: &mut FtsmdoState, y: &CascadeSample, dt: f64) -> DisturbanceEstimate {
        DisturbanceEstimate {
            d_omega: self.attitude.correct(&mut s.attitude, &y.omega, dt),
            d_w: self.rate.correct(&mut s.rate, &y.w, dt),
        }
    }

    fn predict(&self, s: &mut FtsmdoState, y: &CascadeSample, u: &Vec3, dt: f64) {
        self.attitude
            .predict(&mut s.attitude, &y.terms.attitude_drift(&y.w), dt);
        self.rate
            .predict(&mut s.rate, &y.terms.rate_drift(&y.w, u), dt);
    }
}

/// The finite-time bound of the proof of Theorem 1 (after Eq. (36)):
/// t_f ≤ V(0)^{(1−q/p)/2} / (2^{(q/p+1)/2} k₂ (1−q/p)/2), V(0) = ½‖A(0)‖², in s.
pub fn settling_time_bound(gains: &FtsmdoGains, initial_error: &Vec3) -> f64 {
    let r = gains.q / gains.p;
    let v0 = 0.5 * initial_error.norm_squared();
    let e = (1.0 - r) / 2.0;
    v0.powf(e) / (2f64.powf((r + 1.0) / 2.0) * gains.k2 * e)
}

/// Condition (29) of Theorem 1 for one loop, with the disturbance bound d̄ (‖d‖ ≤ d̄).
pub fn audit_theorem1(loop_name: &str, gains: &FtsmdoGains, d_bar: f64) -> Audit {
    let n = |s: &str| format!("{s}_{loop_name}");
    Audit {
        theorem: format!("Theorem 1, condition (29), {loop_name} loop"),
        bounds: vec![(n("d̄"), d_bar)],
        conditions: vec![
            Condition::new(&n("α"), gains.alpha, Relation::GreaterEq, &n("d̄"), d_bar),
            Condition::new(&n("k1"), gains.k1, Relation::Greater, "0", 0.0),
            Condition::new(&n("k2"), gains.k2, Relation::Greater, "0", 0.0),
            Condition::new(&n("p"), gains.p, Relation::Greater, &n("q"), gains.q),
            Condition::new(&n("q"), gains.q, Relation::Greater, "0", 0.0),
        ],
    }
}

/// Gains that satisfy (29) for the bound d̄ with a relative `margin` (e.g. 0.2 for 20 %):
/// α is raised to (1 + margin) d̄ if needed; non-positive k₁, k₂ are set to 1; an invalid
/// exponent pair becomes p = 3, q = 2.
///
/// Fails when d̄ is not a finite non-negative number, the margin not a finite non-negative
/// number, or a starting gain not finite, naming it.
pub fn propose_gains(
    gains: &FtsmdoGains,
    d_bar: f64,
    margin: f64,
) -> Result<Proposal<FtsmdoGains>, ProposalError> {
    check_proposal_inputs(&[
        ("d̄", d_bar, d_bar >= 0.0, "a bound on ‖d‖, finite and ≥ 0"),
        (
            "margin",
            margin,
            margin >= 0.0,
            "a relative margin, finite and ≥ 0",
        ),
        ("α", gains.alpha, true, "a starting gain, finite"),
        ("k1", gains.k1, true, "a starting gain, finite"),
        ("k2", gains.k2, true, "a starting gain, finite"),
        ("p", gains.p, true, "a starting exponent, finite"),
        ("q", gains.q, true, "a starting exponent, finite"),
    ])?;
    let mut g = *gains;
    let mut changed = Vec::new();
    let mut set = |name: &str, slot: &mut f64, new: f64| {
        changed.push((name.to_owned(), *slot, new));
        *slot = new;
    };
    if !(g.alpha >= d_bar * (1.0 + margin)) {
        set("α", &mut g.alpha, d_bar * (1.0 + margin));
    }
    if !(g.k1 > 0.0) {
        set("k1", &mut g.k1, 1.0);
    }
    if !(g.k2 > 0.0) {
        set("k2", &mut g.k2, 1.0);
    }
    if !(g.p > g.q && g.q > 0.0) {
        set("p", &mut g.p, 3.0);
        set("q", &mut g.q, 2.0);
    }
    check_proposal_inputs(&[(
        "proposed α",
        g.alpha,
        true,
        "(1 + margin) d̄ must be finite: use a smaller margin or bound",
    )])?;
    Ok(Proposal { gains: g, changed })
}
