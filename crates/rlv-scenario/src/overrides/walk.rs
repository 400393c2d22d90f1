//! The walk of a [`FieldPath`] down a scenario's serialized tree: through groups, lists, enum
//! layers (named or passed through) and `Some`, to the node the path names, with the path as
//! the deserializer names it; every way a path can miss is an [`OverrideError`] that says why.

use super::node::Node;
use super::path::{push_segment, Segment};
use super::{describe, group, list, names, variant_of, FieldPath, OverrideError, SerializeProblem};

/// A walk of a path down a tree: the path, the enum layer last passed through, and the path as
/// the deserializer names it (with the variants).
pub(super) struct Walk<'p> {
    path: &'p FieldPath,
    /// The enum field (as the path's prefix) and its variant, while inside that variant.
    variant: Option<(String, String)>,
    pub(super) resolved: String,
    /// Whether the walk ends where the path ends, at whatever is there (a group, an enum
    /// layer, a field not set), rather than at a number.
    any_value: bool,
}

impl<'p> Walk<'p> {
    pub(super) fn new(path: &'p FieldPath) -> Self {
        Walk {
            path,
            variant: None,
            resolved: String::new(),
            any_value: false,
        }
    }

    /// The walk of a [`Setting`]: it ends at the node the path names, whatever it holds.
    pub(super) fn ending_anywhere(mut self) -> Self {
        self.any_value = true;
        self
    }

    fn resolve(&mut self, step: &Segment) {
        let first = self.resolved.is_empty();
        push_segment(&mut self.resolved, first, step);
    }

    /// The node at the path's segments from `i` on, below `node`.
    pub(super) fn down<'n, 'r>(
        &mut self,
        node: &'n mut Node<'r>,
        i: usize,
    ) -> Result<&'n mut Node<'r>, OverrideError> {
        let seg = self.path.segments.get(i);
        if self.any_value && seg.is_none() {
            return Ok(node);
        }
        match node {
            Node::Map(fields) => match variant_of(fields) {
                Some(name) => {
                    let named = matches!(seg, Some(Segment::Field(f)) if *f == name);
                    self.resolve(&Segment::Field(name.clone()));
                    self.variant = Some((self.path.prefix(i), name));
                    match fields.first_mut() {
                        Some((_, inner)) => self.down(inner, i + usize::from(named)),
                        None => Err(OverrideError::Unrepresentable {
                            problem: SerializeProblem::EnumWithoutVariant,
                        }),
                    }
                }
                None => match seg {
                    None => Err(OverrideError::NotANumber {
                        path: self.path.to_string(),
                        found: group(fields),
                    }),
                    Some(Segment::Field(f)) => match fields.iter().position(|(k, _)| k == f) {
                        Some(p) => {
                            self.variant = None;
                            self.resolve(&Segment::Field(f.clone()));
                            self.down(&mut fields[p].1, i + 1)
                        }
                        None => Err(self.unknown(i, f, fields)),
                    },
                    Some(Segment::Index(k)) => Err(OverrideError::NotAContainer {
                        path: self.path.to_string(),
                        at: self.path.prefix(i),
                        found: group(fields),
                        wanted: format!("index [{k}]"),
                    }),
                },
            },
            Node::Seq(items) => match seg {
                Some(Segment::Index(k)) => {
                    let len = items.len();
                    match items.get_mut(*k) {
                        Some(item) => {
                            self.variant = None;
                            self.resolve(&Segment::Index(*k));
                            self.down(item, i + 1)
                        }
                        None => Err(OverrideError::IndexOutOfRange {
                            path: self.path.to_string(),
                            at: self.path.prefix(i),
                            index: *k,
                            len,
                        }),
                    }
                }
                None => Err(OverrideError::NotANumber {
                    path: self.path.to_string(),
                    found: list(items.len()),
                }),
                Some(Segment::Field(f)) => Err(OverrideError::NotAContainer {
                    path: self.path.to_string(),
                    at: self.path.prefix(i),
                    found: list(items.len()),
                    wanted: format!("field `{f}`"),
                }),
            },
            Node::Null => Err(OverrideError::NotSet {
                path: self.path.to_string(),
                at: self.path.prefix(i),
            }),
            leaf => match seg {
                None => Ok(leaf),
                Some(s) => Err(OverrideError::NotAContainer {
                    path: self.path.to_string(),
                    at: self.path.prefix(i),
                    found: describe(leaf),
                    wanted: wanted(s),
                }),
            },
        }
    }

    /// A name not among `fields`, inside the variant passed through last or not.
    fn unknown(&self, i: usize, field: &str, fields: &[(String, Node<'_>)]) -> OverrideError {
        let path = self.path.to_string();
        let fields = names(fields);
        match &self.variant {
            Some((at, variant)) => OverrideError::WrongVariant {
                path,
                at: at.clone(),
                variant: variant.clone(),
                field: field.to_owned(),
                fields,
            },
            None => OverrideError::UnknownField {
                path,
                at: self.path.prefix(i),
                field: field.to_owned(),
                fields,
            },
        }
    }
}

fn wanted(s: &Segment) -> String {
    match s {
        Segment::Field(f) => format!("field `{f}`"),
        Segment::Index(k) => format!("index [{k}]"),
    }
}
