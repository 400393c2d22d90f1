//! Structured reports of Lyapunov gain conditions.
//!
//! Each theorem's conditions are sufficient for its convergence claim. A report lists every
//! inequality with both sides evaluated, so a user can see which one fails and by how much.
//! A condition that does not hold is a diagnostic, not an error: the closed loop may still
//! converge (the conditions are not necessary).

use std::fmt;

/// The relation between the two sides of a condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// lhs > rhs.
    Greater,
    /// lhs ≥ rhs.
    GreaterEq,
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Relation::Greater => ">",
            Relation::GreaterEq => ">=",
        })
    }
}

/// One inequality of a gain condition, both sides evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// What the left side is, in the paper's symbols (e.g. "λ_Ω2").
    pub lhs_name: String,
    /// Value of the left side.
    pub lhs: f64,
    /// The relation that must hold.
    pub relation: Relation,
    /// What the right side is (e.g. "(2 B_Ω)^{1/2}").
    pub rhs_name: String,
    /// Value of the right side (NaN or ∞ when it is undefined for these gains).
    pub rhs: f64,
}

impl Condition {
    /// A condition lhs ⋈ rhs.
    pub fn new(lhs_name: &str, lhs: f64, relation: Relation, rhs_name: &str, rhs: f64) -> Self {
        Self {
            lhs_name: lhs_name.to_owned(),
            lhs,
            relation,
            rhs_name: rhs_name.to_owned(),
            rhs,
        }
    }

    /// Whether it holds: false when the right side is NaN, and when the left side is not finite
    /// (an infinite gain is not a gain a loop can apply; the constructors refuse it too).
    pub fn holds(&self) -> bool {
        self.lhs.is_finite()
            && match self.relation {
                Relation::Greater => self.lhs > self.rhs,
                Relation::GreaterEq => self.lhs >= self.rhs,
            }
    }
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}] {} = {:.6} {} {} = {:.6}",
            if self.holds() { "holds" } else { "FAILS" },
            self.lhs_name,
            self.lhs,
            self.relation,
            self.rhs_name,
            self.rhs
        )
    }
}

/// A theorem's gain conditions, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Audit {
    /// Which theorem and equation (e.g. "Theorem 2, condition (40)").
    pub theorem: String,
    /// The bounds the conditions were evaluated with, as (name, value): norms, bounds on
    /// norms, sample times, so each a finite non-negative number.
    pub bounds: Vec<(String, f64)>,
    /// Every inequality.
    pub conditions: Vec<Condition>,
}

impl Audit {
    /// Whether every condition holds, with every bound a finite non-negative number (a
    /// negative or NaN bound would make some conditions hold for any gains).
    pub fn holds(&self) -> bool {
        self.invalid_bounds().next().is_none() && self.conditions.iter().all(Condition::holds)
    }

    /// The bounds that are not finite non-negative numbers: the audit cannot hold with them.
    pub fn invalid_bounds(&self) -> impl Iterator<Item = &(String, f64)> {
        self.bounds
            .iter()
            .filter(|(_, v)| !(v.is_finite() && *v >= 0.0))
    }

    /// The conditions that do not hold.
    pub fn failures(&self) -> impl Iterator<Item = &Condition> {
        self.conditions.iter().filter(|c| !c.holds())
    }
}

impl fmt::Display for Audit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let bounds: Vec<String> = self
            .bounds
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        writeln!(
            f,
            "{} ({}): {}",
            self.theorem,
            bounds.join(", "),
            if self.holds() {
                "all conditions hold"
            } else {
                "NOT satisfied"
            }
        )?;
        for (n, v) in self.invalid_bounds() {
            writeln!(
                f,
                "  [INVALID] bound {n} = {v}: give a finite, non-negative number"
            )?;
        }
        for c in &self.conditions {
            writeln!(f, "  {c}")?;
        }
        Ok(())
    }
}

/// Why a gain proposal could not be made: one of its inputs, or a gain it would propose, is not
/// a finite number in its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{input} = {} cannot be used to propose gains: {requirement}", crate::fmt::Num(*.value))]
pub struct ProposalError {
    /// The input or gain, in the paper's symbols.
    pub input: String,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

/// A named value with whether it is in range and what the range is, for [`first_invalid`]:
/// (name, value, in range, requirement).
pub type NamedValue<'a> = (&'a str, f64, bool, &'static str);

/// The first of `values` that is not finite or not in range (the gains' and the proposals'
/// input checks).
pub fn first_invalid<'a, 'b>(values: &'b [NamedValue<'a>]) -> Option<&'b NamedValue<'a>> {
    values
        .iter()
        .find(|(_, value, ok, _)| !(*ok && value.is_finite()))
}

/// Checks a proposal's inputs: the first that is not finite or not in range is the error.
pub fn check_proposal_inputs(inputs: &[NamedValue<'_>]) -> Result<(), ProposalError> {
    match first_invalid(inputs) {
        None => Ok(()),
        Some(&(name, value, _, requirement)) => Err(ProposalError {
            input: name.to_owned(),
            value,
            requirement,
        }),
    }
}

/// The result of a gain proposal: the gains and what was changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposal<G> {
    /// Gains that satisfy the conditions with the requested margin.
    pub gains: G,
    /// Each changed gain: (name, old value, new value).
    pub changed: Vec<(String, f64, f64)>,
}
