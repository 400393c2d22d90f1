//! What checking a scenario reports: that it is valid (it was read and built), its timing and
//! cost, what the build changed in its values, and the gain audit of Theorems 1–4. One type,
//! [`ScenarioCheck`], written as text by the `rlv-sim check` command ([`fmt::Display`]) and
//! handed to the Python package as JSON ([`serde::Serialize`]).

use std::fmt;

use cascade_core::audit::Audit;
use rlv_scenario::Built;
use serde::ser::{SerializeSeq, SerializeStruct};
use serde::{Serialize, Serializer};

use crate::budget::{estimate, Budget};

/// The check of a built scenario.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioCheck {
    /// The scenario file, as the caller named it.
    pub file: String,
    /// The scenario's name.
    pub name: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Sample time, s.
    pub sample_time_s: f64,
    /// Samples of the run.
    pub samples: u64,
    /// What the run asks of the machine.
    #[serde(serialize_with = "budget_fields")]
    pub cost: Budget,
    /// What the build changed in the scenario's values, one sentence each.
    pub notes: Vec<String>,
    /// The gain conditions of Theorems 1–4 that apply to the scenario's blocks, at its bounds.
    #[serde(serialize_with = "audit_list")]
    pub audits: Vec<Audit>,
}

impl ScenarioCheck {
    /// The check of `built`, read from `file`.
    pub fn of(file: &str, built: &Built) -> Self {
        let s = built.scenario();
        Self {
            file: file.to_owned(),
            name: s.name.clone(),
            duration_s: s.duration_s.get(),
            sample_time_s: s.sample_time_s.get(),
            samples: built.timing.samples(),
            cost: estimate(built),
            notes: built.notes.clone(),
            audits: rlv_scenario::audit::audit(s),
        }
    }
}

/// The text the `rlv-sim check` command prints: the validity line with the cost, the notes,
/// then each audit (or that none applies).
impl fmt::Display for ScenarioCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: valid ({} s at {} ms, {} samples)\n  {}",
            self.file,
            self.duration_s,
            self.sample_time_s * 1e3,
            self.samples,
            self.cost
        )?;
        for note in &self.notes {
            writeln!(f, "note: {note}")?;
        }
        if self.audits.is_empty() {
            writeln!(f, "no gain conditions apply to these blocks")?;
        }
        self.audits.iter().try_for_each(|a| write!(f, "{a}"))
    }
}

/// A budget as its fields.
fn budget_fields<S: Serializer>(b: &Budget, s: S) -> Result<S::Ok, S::Error> {
    let mut out = s.serialize_struct("Budget", 8)?;
    out.serialize_field("samples", &b.samples)?;
    out.serialize_field("plant_substeps", &b.plant_substeps)?;
    out.serialize_field("rk4_steps", &b.rk4_steps)?;
    out.serialize_field("filter_substeps", &b.filter_substeps)?;
    out.serialize_field("filter_steps", &b.filter_steps)?;
    out.serialize_field("output_rows", &b.output_rows)?;
    out.serialize_field("output_bytes", &b.output_bytes)?;
    out.serialize_field("memory_bytes", &b.memory_bytes)?;
    out.end()
}

/// Audits as records: the theorem, its bounds, whether it holds, the bounds that are not
/// numbers it can hold with, and every condition with both sides.
pub fn audit_list<S: Serializer>(audits: &[Audit], s: S) -> Result<S::Ok, S::Error> {
    let mut out = s.serialize_seq(Some(audits.len()))?;
    for a in audits {
        out.serialize_element(&AuditRecord(a))?;
    }
    out.end()
}

/// An audit as a record ([`audit_list`]).
struct AuditRecord<'a>(&'a Audit);

impl Serialize for AuditRecord<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let a = self.0;
        let bounds: std::collections::BTreeMap<&str, f64> =
            a.bounds.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        let invalid: Vec<&str> = a.invalid_bounds().map(|(n, _)| n.as_str()).collect();
        let conditions: Vec<ConditionRecord<'_>> =
            a.conditions.iter().map(ConditionRecord).collect();
        let mut out = s.serialize_struct("Audit", 5)?;
        out.serialize_field("theorem", &a.theorem)?;
        out.serialize_field("bounds", &bounds)?;
        out.serialize_field("holds", &a.holds())?;
        out.serialize_field("invalid_bounds", &invalid)?;
        out.serialize_field("conditions", &conditions)?;
        out.end()
    }
}

/// A condition of an audit as a record.
struct ConditionRecord<'a>(&'a cascade_core::audit::Condition);

impl Serialize for ConditionRecord<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let c = self.0;
        let mut out = s.serialize_struct("Condition", 6)?;
        out.serialize_field("lhs_name", &c.lhs_name)?;
        out.serialize_field("lhs", &c.lhs)?;
        out.serialize_field("relation", &c.relation.to_string())?;
        out.serialize_field("rhs_name", &c.rhs_name)?;
        out.serialize_field("rhs", &c.rhs)?;
        out.serialize_field("holds", &c.holds())?;
        out.end()
    }
}
