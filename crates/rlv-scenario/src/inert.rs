//! Fields that a scenario's configuration does not read, and why: the explanation a campaign
//! gives when a dispersion of such a field changes nothing ([`Scenario::inert_reason`]).
//!
//! The campaign decides inertness by running (two ends of a distribution that give bit-identical
//! runs); this module only says *why* for the cases the schema knows, and what to disperse
//! instead, so that the refusal is actionable.

use crate::schema::ActuationSpec;
use crate::{FieldPath, Scenario};

/// Why a field has no effect in a scenario, and what acts in its place.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InertReason {
    /// Why nothing reads it, in words.
    pub why: String,
    /// The field that expresses the same uncertainty in this configuration, when there is one.
    pub instead: Option<String>,
}

/// The moment coefficients' names in `aero_scale[3..6]` order.
const MOMENTS: [&str; 3] = ["C_l", "C_m", "C_n"];

impl Scenario {
    /// Why the field at `path` (resolved, [`Scenario::resolve`]) is not read in this scenario's
    /// configuration, when the schema knows it; `None` otherwise (which does not mean the
    /// field acts).
    pub fn inert_reason(&self, path: &FieldPath) -> Option<InertReason> {
        let resolved = self.resolve(path).ok()?.to_string();
        let index = |prefix: &str| {
            resolved
                .strip_prefix(prefix)
                .and_then(|rest| rest.strip_suffix(']'))
                .and_then(|i| i.parse::<usize>().ok())
        };
        match self.actuation {
            ActuationSpec::Paper { .. } => match index("disturbances.aero_scale[") {
                Some(i @ 3..=5) => Some(InertReason {
                    why: format!(
                        "in paper actuation the commanded moment is applied as such, so the true \
                         plant never evaluates the aerodynamic moment coefficient {} that \
                         `aero_scale[{i}]` scales",
                        MOMENTS[i - 3]
                    ),
                    instead: Some(format!("disturbances.moment_effectiveness[{}]", i - 3)),
                }),
                _ => None,
            },
            ActuationSpec::Surfaces { .. } => {
                index("disturbances.moment_effectiveness[").map(|i| InertReason {
                    why: "`moment_effectiveness` scales the applied moment of paper actuation; \
                          in surface actuation the applied moment is the aerodynamic model's at \
                          the deflections"
                        .to_owned(),
                    instead: (i < 3).then(|| format!("disturbances.aero_scale[{}]", i + 3)),
                })
            }
        }
    }
}
