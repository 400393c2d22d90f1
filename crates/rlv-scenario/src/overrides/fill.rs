//! The fields the schema skips when it serializes, restored in the tree while paths are walked
//! and removed again before the tree is read back.

use super::node::Node;
use super::{to_node, OverrideError};
use crate::schema::{DevicesSpec, Scenario};

/// The scenario's serialized form, with the skipped fields restored.
pub(super) fn tree<'r>(s: &Scenario) -> Result<Node<'r>, OverrideError> {
    let mut root = to_node(s)?;
    if let Node::Map(fields) = &mut root {
        if !fields.iter().any(|(k, _)| k == "devices") {
            fields.push(("devices".to_owned(), to_node(&DevicesSpec::default())?));
        }
        if let Some(Node::Map(metrics)) = field_mut(fields, "metrics") {
            for name in OPTIONAL_METRICS {
                if !metrics.iter().any(|(k, _)| k == name) {
                    metrics.push((name.to_owned(), Node::Null));
                }
            }
        }
    }
    Ok(root)
}

/// `metrics.estimate_from_s` and `settle_dwell_s`, skipped when `None` and read without
/// `Some(…)`: the `null` that stands for one while a path is walked must not reach its reader.
const OPTIONAL_METRICS: [&str; 2] = ["estimate_from_s", "settle_dwell_s"];

/// Removes what [`tree`] added that the deserializer would refuse.
pub(super) fn unfill(root: &mut Node<'_>) {
    if let Node::Map(fields) = root {
        if let Some(Node::Map(metrics)) = field_mut(fields, "metrics") {
            metrics.retain(|(k, v)| !(OPTIONAL_METRICS.contains(&k.as_str()) && *v == Node::Null));
        }
    }
}

fn field_mut<'a, 'r>(fields: &'a mut [(String, Node<'r>)], key: &str) -> Option<&'a mut Node<'r>> {
    fields.iter_mut().find(|(k, _)| k == key).map(|(_, v)| v)
}
