//! Any field of a scenario set by its path to a value written in RON ([`Setting`],
//! [`Scenario::with_settings`]): a number, a name, an enum variant with its fields, a group of
//! fields, `Some(…)` or `None`. What `rlv-sim run --set PATH=VALUE` and a scenario's `base`
//! layers apply.
//!
//! The value is put at its path in the scenario's serialized tree as RON text, and the tree is
//! read back through the schema: the RON parser reads the text with the visitor of the field's
//! own type, so a value gets every check the same text in a file gets (its range, an unknown
//! variant, a missing field, the conditions of a loop), with the field named.

use std::fmt;
use std::str::FromStr;

use super::node::Node;
use super::{refused, tree, unfill, FieldPath, OverrideError, Walk};
use crate::schema::Scenario;

/// A field and the value to give it, as RON text: `controller.derivative=Paper`,
/// `initial.beta_deg=1.5`, `filter=FirstOrder(tau_s: 0.02)`.
///
/// Parsed from `PATH=VALUE` (split at the first `=`, blanks around either part ignored);
/// [`Display`](fmt::Display) writes it back in that form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Setting {
    /// The field, as in dispersions ([`FieldPath`]); an enum field is named by itself
    /// (`controller`) to switch its variant, or through it (`controller.derivative`).
    pub path: FieldPath,
    /// The value as RON text, as the field would be written in a scenario file.
    pub value: String,
}

impl FromStr for Setting {
    type Err = OverrideError;

    fn from_str(text: &str) -> Result<Self, OverrideError> {
        let Some((path, value)) = text.split_once('=') else {
            return Err(OverrideError::NoValue {
                text: rlv_aero::ron_text::shorten(text),
            });
        };
        let value = value.trim();
        if value.is_empty() {
            return Err(OverrideError::NoValue {
                text: rlv_aero::ron_text::shorten(text),
            });
        }
        Ok(Setting {
            path: path.trim().parse()?,
            value: value.to_owned(),
        })
    }
}

impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.path, self.value)
    }
}

impl Scenario {
    /// This scenario with the field at each setting's path replaced by its value, checked as a
    /// file is. Settings apply in order (a later one wins over an earlier one of the same
    /// field; one inside a field an earlier one replaced is refused, as the replaced value is
    /// text until the end); the checks run once, on the result.
    ///
    /// With no settings the result equals `self`.
    pub fn with_settings(&self, settings: &[Setting]) -> Result<Scenario, OverrideError> {
        let mut t = tree(self)?;
        let mut resolved = Vec::with_capacity(settings.len());
        for s in settings {
            let mut walk = Walk::new(&s.path).ending_anywhere();
            let node = walk.down(&mut t, 0)?;
            *node = Node::Raw(&s.value);
            resolved.push(walk.resolved);
        }
        unfill(&mut t);
        serde_path_to_error::deserialize(t).map_err(|e| {
            let paths: Vec<&FieldPath> = settings.iter().map(|s| &s.path).collect();
            refused(&e, &paths, &resolved)
        })
    }
}
