//! Every number of a scenario scaled by one factor ([`Scenario::scaled`]): the probe of a
//! comparison's sensitivity to a last-bit change of every input at once.

use super::{refused, tree, unfill, Node, OverrideError};
use crate::schema::Scenario;

impl Scenario {
    /// This scenario with every real number it gives multiplied by `factor`: the disturbances,
    /// the initial state, the commands, every gain and bound, the devices, the timing and the
    /// metric settings. Whole numbers (counts, delays in samples, seeds) and choices are left
    /// as they are. The result is read back through the schema's checks, as a file is.
    ///
    /// A factor of 1 + 1e-12 is a last-bit change of every input at once: what a comparison of
    /// results must tolerate.
    pub fn scaled(&self, factor: f64) -> Result<Scenario, OverrideError> {
        let mut t = tree(self)?;
        scale(&mut t, factor);
        unfill(&mut t);
        serde_path_to_error::deserialize(t).map_err(|e| match refused(&e, &[], &[]) {
            OverrideError::Refused { field, message, .. } => OverrideError::Refused {
                path: format!("every number × {factor}"),
                field,
                message,
            },
            other => other,
        })
    }
}

fn scale(node: &mut Node<'_>, factor: f64) {
    match node {
        Node::F64(x) => *x *= factor,
        Node::Seq(items) => items.iter_mut().for_each(|n| scale(n, factor)),
        Node::Map(fields) => fields.iter_mut().for_each(|(_, n)| scale(n, factor)),
        Node::Null | Node::Bool(_) | Node::U64(_) | Node::I64(_) | Node::Str(_) | Node::Raw(_) => {}
    }
}
