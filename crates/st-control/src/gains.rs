//! Gains of the fast surfaces and super-twisting reaching laws, and the conditions of
//! Theorems 2 and 4.

use cascade_core::audit::{
    check_proposal_inputs, first_invalid, Audit, Condition, NamedValue, Proposal, ProposalError,
    Relation,
};
use cascade_core::Mat3;

use crate::ControlError;

/// Gains of a fast sliding surface, Eqs. (37) and (60):
/// S = l₀ E + l₁ sig^{(m+n)/n}(E) + l₂ sig^{(n+m)/m}(E), with l₀, l₁, l₂ > 0 and m > n > 0.
///
/// Read from a configuration file (feature `serde`), each gain is checked as it is read (finite
/// and > 0); m > n, the condition between them, is
/// [`validate_exponents`](Self::validate_exponents)'s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SurfaceGains {
    /// l₀ > 0, gain of the linear term E.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub l0: f64,
    /// l₁ > 0, gain of sig^{(m+n)/n}(E).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub l1: f64,
    /// l₂ > 0, gain of sig^{(n+m)/m}(E).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub l2: f64,
    /// m, with m > n > 0.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub m: f64,
    /// n > 0.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub n: f64,
}

/// Gains of a multivariable super-twisting reaching law, Eqs. (38) and (61):
/// Ṡ = −λ₁S − λ₂S/‖S‖^{1/2} + z, ż = −λ₃S − λ₄S/‖S‖.
///
/// Read from a configuration file (feature `serde`), each gain is checked as it is read (finite
/// and > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct ReachingGains {
    /// λ₁ > 0, gain of the linear term −λ₁S.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub lambda1: f64,
    /// λ₂ > 0, gain of −λ₂S/‖S‖^{1/2}.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub lambda2: f64,
    /// λ₃ > 0, gain of the linear term of the integrator, ż = −λ₃S − ….
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub lambda3: f64,
    /// λ₄ > 0, gain of the switching term of the integrator, −λ₄S/‖S‖.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub lambda4: f64,
}

impl SurfaceGains {
    /// The published outer-loop surface: l_Ω0 = 0.95, l_Ω1 = 2, l_Ω2 = 1, m = 1.5, n = 0.6.
    pub const PAPER_OUTER: SurfaceGains = SurfaceGains {
        l0: 0.95,
        l1: 2.0,
        l2: 1.0,
        m: 1.5,
        n: 0.6,
    };
    /// The published inner-loop surface: l_w0 = 1, l_w1 = 3, l_w2 = 1.2, m = 1.5, n = 0.75.
    pub const PAPER_INNER: SurfaceGains = SurfaceGains {
        l0: 1.0,
        l1: 3.0,
        l2: 1.2,
        m: 1.5,
        n: 0.75,
    };

    /// Checks l₀, l₁, l₂ > 0 and m > n > 0.
    pub fn validate(&self, which: &str) -> Result<(), ControlError> {
        let checks = [
            ("l0", self.l0, self.l0 > 0.0, "must be finite and > 0"),
            ("l1", self.l1, self.l1 > 0.0, "must be finite and > 0"),
            ("l2", self.l2, self.l2 > 0.0, "must be finite and > 0"),
            ("n", self.n, self.n > 0.0, "must be finite and > 0"),
            ("m", self.m, self.m > self.n, "must be finite and > n"),
        ];
        check_all(which, &checks)
    }

    /// Checks m > n, the one condition of the surfaces (37)/(60) between their gains, for gains
    /// whose own ranges were checked as they were read (a configuration file's; [`validate`]
    /// checks everything).
    ///
    /// [`validate`]: Self::validate
    pub fn validate_exponents(&self) -> Result<(), ControlError> {
        if self.m > self.n {
            Ok(())
        } else {
            Err(ControlError::SurfaceExponents {
                m: self.m,
                n: self.n,
            })
        }
    }
}

impl ReachingGains {
    /// The published outer-loop reaching law: λ_Ω = (3.6, 2, 0.4, 0.75).
    pub const PAPER_OUTER: ReachingGains = ReachingGains {
        lambda1: 3.6,
        lambda2: 2.0,
        lambda3: 0.4,
        lambda4: 0.75,
    };
    /// The published inner-loop reaching law: λ_w = (4.5, 3, 0.2, 0.15).
    pub const PAPER_INNER: ReachingGains = ReachingGains {
        lambda1: 4.5,
        lambda2: 3.0,
        lambda3: 0.2,
        lambda4: 0.15,
    };

    /// Checks λ₁…λ₄ > 0 (the reaching law's own requirement; (40) is for [`audit_theorem2`]).
    pub fn validate(&self, which: &str) -> Result<(), ControlError> {
        let checks = [
            (
                "λ1",
                self.lambda1,
                self.lambda1 > 0.0,
                "must be finite and > 0",
            ),
            (
                "λ2",
                self.lambda2,
                self.lambda2 > 0.0,
                "must be finite and > 0",
            ),
            (
                "λ3",
                self.lambda3,
                self.lambda3 > 0.0,
                "must be finite and > 0",
            ),
            (
                "λ4",
                self.lambda4,
                self.lambda4 > 0.0,
                "must be finite and > 0",
            ),
        ];
        check_all(which, &checks)
    }

    /// Right-hand sides of (40)/(63) at the bound B: (λ₂ min, λ₃ min, λ₄ min).
    fn thresholds(&self, b: f64) -> (f64, f64, f64) {
        let (l1, l2, l4) = (self.lambda1, self.lambda2, self.lambda4);
        let l2min = (2.0 * b).sqrt();
        let denom = l2 * l2 * l4 - 3.0 * b * l2 * l2 - 2.0 * b * b;
        let l3min = if denom > 0.0 {
            (3.0 * l1 * l2 * l2 + 6.0 * l1 * b).powi(2) / denom + 2.0 * l1 * l1
        } else {
            f64::INFINITY
        };
        let l4min = (3.0 * b + 2.0 * b * b / (l2 * l2)).max((-2.0 * l1 * l2 * l2 + l1 * b) / l1);
        (l2min, l3min, l4min)
    }
}

fn check_all(which: &str, checks: &[NamedValue<'_>]) -> Result<(), ControlError> {
    match first_invalid(checks) {
        None => Ok(()),
        Some(&(name, value, _, requirement)) => Err(ControlError::Gain {
            name: format!("{name} ({which})"),
            value,
            requirement,
        }),
    }
}

/// Which loop of the cascade a reaching law closes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoopKind {
    /// The outer (attitude, Ω) loop: Theorem 2, condition (40).
    Outer,
    /// The inner (rate, w) loop: Theorem 4, condition (63).
    Inner,
}

impl LoopKind {
    /// The loop's subscript in the paper's symbols: Ω or w.
    pub fn symbol(self) -> &'static str {
        match self {
            LoopKind::Outer => "Ω",
            LoopKind::Inner => "w",
        }
    }

    /// The theorem and condition that state the loop's gain requirement.
    fn condition(self) -> &'static str {
        match self {
            LoopKind::Outer => "Theorem 2, condition (40)",
            LoopKind::Inner => "Theorem 4, condition (63)",
        }
    }
}

/// Condition (40) (outer loop, Theorem 2) or (63) (inner loop, Theorem 4) with the bound
/// B ≥ ‖d/dt d̃‖ on the derivative of the estimation error.
///
/// λ₃'s threshold is +∞ when λ₂²λ₄ − 3Bλ₂² − 2B² ≤ 0 (then no λ₃ satisfies the condition).
pub fn audit_theorem2(which: LoopKind, g: &ReachingGains, b: f64) -> Audit {
    let (l2min, l3min, l4min) = g.thresholds(b);
    let symbol = which.symbol();
    let n = |s: &str| format!("{s}_{symbol}");
    Audit {
        theorem: format!("{}, {symbol} loop", which.condition()),
        bounds: vec![(n("B"), b)],
        conditions: vec![
            Condition::new(&n("λ1"), g.lambda1, Relation::Greater, "0", 0.0),
            Condition::new(&n("λ2"), g.lambda2, Relation::Greater, "(2B)^{1/2}", l2min),
            Condition::new(
                &n("λ3"),
                g.lambda3,
                Relation::Greater,
                "(3λ1λ2²+6λ1B)²/(λ2²λ4−3Bλ2²−2B²) + 2λ1²",
                l3min,
            ),
            Condition::new(
                &n("λ4"),
                g.lambda4,
                Relation::Greater,
                "max{3B+2B²/λ2², (−2λ1λ2²+λ1B)/λ1}",
                l4min,
            ),
        ],
    }
}

/// Gains meeting (40)/(63) at bound B with a relative `margin`: λ₂, λ₄ and then λ₃ are raised
/// to (1 + margin) times their thresholds where they fall short (λ₂ ≤ 0 with B = 0 becomes 1);
/// λ₁ is kept.
///
/// Fails when B is not a finite non-negative number, the margin not finite and > 0 (λ₄ on its
/// threshold leaves no finite λ₃), λ₁ not finite and > 0, a starting gain not finite, or a
/// proposed gain not finite (a margin so small that λ₃'s threshold overflows), naming it.
pub fn propose_reaching_gains(
    g: &ReachingGains,
    b: f64,
    margin: f64,
) -> Result<Proposal<ReachingGains>, ProposalError> {
    check_proposal_inputs(&[
        ("B", b, b >= 0.0, "a bound on ‖d/dt d̃‖, finite and ≥ 0"),
        (
            "margin",
            margin,
            margin > 0.0,
            "a relative margin, finite and > 0",
        ),
        (
            "λ1",
            g.lambda1,
            g.lambda1 > 0.0,
            "kept as given: finite and > 0",
        ),
        ("λ2", g.lambda2, true, "a starting gain, finite"),
        ("λ3", g.lambda3, true, "a starting gain, finite"),
        ("λ4", g.lambda4, true, "a starting gain, finite"),
    ])?;
    let mut out = *g;
    let mut changed = Vec::new();
    let k = 1.0 + margin;
    let (l2min, _, _) = out.thresholds(b);
    if !(out.lambda2 > l2min * k) && l2min > 0.0 {
        changed.push(("λ2".to_owned(), out.lambda2, l2min * k));
        out.lambda2 = l2min * k;
    } else if !(out.lambda2 > 0.0) {
        // B = 0: any λ₂ > 0 will do; there is no threshold to scale.
        changed.push(("λ2".to_owned(), out.lambda2, 1.0));
        out.lambda2 = 1.0;
    }
    let (_, _, l4min) = out.thresholds(b);
    if !(out.lambda4 > l4min) {
        let new = if l4min > 0.0 {
            l4min * k
        } else {
            out.lambda4.max(1e-3)
        };
        changed.push(("λ4".to_owned(), out.lambda4, new));
        out.lambda4 = new;
    }
    let (_, l3min, _) = out.thresholds(b);
    if !(out.lambda3 > l3min) {
        changed.push(("λ3".to_owned(), out.lambda3, l3min * k));
        out.lambda3 = l3min * k;
    }
    let too_small = "finite only with a larger margin";
    check_proposal_inputs(&[
        ("proposed λ2", out.lambda2, true, too_small),
        ("proposed λ3", out.lambda3, true, too_small),
        ("proposed λ4", out.lambda4, true, too_small),
    ])?;
    Ok(Proposal {
        gains: out,
        changed,
    })
}

/// The matrices Ξ_Ω1 and Ξ_Ω2 of Eq. (46), exactly as printed.
///
/// Ξ_Ω1 has (3,3) entry −1, so it is never positive definite (paper notes, item 15): the proof's
/// claim that both are positive definite under (40) cannot hold as printed.
pub fn xi_matrices(g: &ReachingGains, b: f64) -> (Mat3, Mat3) {
    let (l1, l2, l3, l4) = (g.lambda1, g.lambda2, g.lambda3, g.lambda4);
    let xi1 = Mat3::new(
        2.0 * l2 * l2 + l4 - b,
        0.0,
        0.0, //
        0.0,
        l1 * l1 + l3,
        -l1, //
        0.0,
        -l1,
        -1.0,
    );
    let c = -0.5 * l2 - b / l2;
    let xi2 = Mat3::new(
        0.5 * l2 * l2 + l4 - b,
        0.0,
        c, //
        0.0,
        2.5 * l1 * l1 + l3,
        -1.5 * l1, //
        c,
        -1.5 * l1,
        0.5,
    );
    (xi1, xi2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// m > n is checked on its own, with its own message; the published surfaces pass.
    #[test]
    fn surface_exponents_must_be_m_above_n() {
        for g in [SurfaceGains::PAPER_OUTER, SurfaceGains::PAPER_INNER] {
            assert_eq!(g.validate_exponents(), Ok(()));
        }
        let g = SurfaceGains {
            m: 0.5,
            ..SurfaceGains::PAPER_INNER
        };
        let e = g.validate_exponents().unwrap_err();
        assert_eq!(e, ControlError::SurfaceExponents { m: 0.5, n: 0.75 });
        assert_eq!(
            e.to_string(),
            "surface exponent m = 0.5 must exceed n = 0.75 (the fast surface needs m > n > 0)"
        );
    }
}
