//! The serialized form of a scenario while overrides are applied: a small tree in JSON's data
//! model whose numbers may be NaN or infinite ([`Node`]), read back through the schema's own
//! deserializers.

use serde::de::{self, IntoDeserializer};
use serde::Deserialize;

use super::describe;

/// A serialized value: JSON's data model, with numbers that may be NaN or infinite, and values
/// given as RON text ([`Node::Raw`]) that the schema's own types read.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Node<'r> {
    Null,
    Bool(bool),
    U64(u64),
    I64(i64),
    F64(f64),
    Str(String),
    Seq(Vec<Node<'r>>),
    /// Fields in the serializer's order; an enum variant is a map of one entry.
    Map(Vec<(String, Node<'r>)>),
    /// A value as RON text (`Implicit`, `FirstOrder(tau_s: 0.02)`, `1.5`), read by the RON
    /// parser with the visitor of the field's type: every check of a file applies to it.
    Raw(&'r str),
}

impl From<serde_json::Value> for Node<'_> {
    fn from(v: serde_json::Value) -> Self {
        use serde_json::Value;
        match v {
            Value::Null => Node::Null,
            Value::Bool(b) => Node::Bool(b),
            Value::Number(n) => match (n.as_u64(), n.as_i64()) {
                (Some(u), _) => Node::U64(u),
                (None, Some(i)) => Node::I64(i),
                (None, None) => Node::F64(n.as_f64().unwrap_or(f64::NAN)),
            },
            Value::String(s) => Node::Str(s),
            Value::Array(items) => Node::Seq(items.into_iter().map(Node::from).collect()),
            Value::Object(map) => Node::Map(map.into_iter().map(|(k, v)| (k, v.into())).collect()),
        }
    }
}

pub(super) type DeError = de::value::Error;

/// The `deserialize_*` methods without arguments: a [`Node::Raw`] is read by the RON parser
/// with the same request, any other node as [`de::Deserializer::deserialize_any`] reads it.
macro_rules! forward_to_any_or_raw {
    ($($method:ident)*) => {$(
        fn $method<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
            match self {
                Node::Raw(text) => raw(text, |d| d.$method(visitor)),
                node => node.deserialize_any(visitor),
            }
        }
    )*};
}

impl<'de> IntoDeserializer<'de, DeError> for Node<'de> {
    type Deserializer = Node<'de>;
    fn into_deserializer(self) -> Node<'de> {
        self
    }
}

/// Reads a node as `serde_json::Value` would be read: an enum from a name (unit variant) or
/// a map of one entry, an option from `null` or the value; a [`Node::Raw`] as the RON parser
/// reads its text with the same request.
impl<'de> de::Deserializer<'de> for Node<'de> {
    type Error = DeError;

    fn deserialize_any<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Node::Null => visitor.visit_unit(),
            Node::Bool(b) => visitor.visit_bool(b),
            Node::U64(n) => visitor.visit_u64(n),
            Node::I64(n) => visitor.visit_i64(n),
            Node::F64(x) => visitor.visit_f64(x),
            Node::Str(s) => visitor.visit_string(s),
            Node::Seq(items) => {
                let mut seq = de::value::SeqDeserializer::new(items.into_iter());
                let value = visitor.visit_seq(&mut seq)?;
                seq.end()?;
                Ok(value)
            }
            Node::Map(fields) => {
                let mut map = de::value::MapDeserializer::new(fields.into_iter());
                let value = visitor.visit_map(&mut map)?;
                map.end()?;
                Ok(value)
            }
            Node::Raw(text) => raw(text, |d| d.deserialize_any(visitor)),
        }
    }

    fn deserialize_option<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Node::Null => visitor.visit_none(),
            Node::Raw(text) => raw(text, |d| d.deserialize_option(visitor)),
            some => visitor.visit_some(some),
        }
    }

    fn deserialize_newtype_struct<V: de::Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_newtype_struct(name, visitor)),
            node => visitor.visit_newtype_struct(node),
        }
    }

    fn deserialize_enum<V: de::Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_enum(name, variants, visitor)),
            Node::Str(s) => visitor.visit_enum(IntoDeserializer::<DeError>::into_deserializer(s)),
            Node::Map(fields) if fields.len() == 1 => match fields.into_iter().next() {
                Some((variant, value)) => visitor.visit_enum(Variant { variant, value }),
                None => Err(de::Error::custom("an enum needs a variant")),
            },
            other => Err(de::Error::custom(format_args!(
                "expected an enum variant, found {}",
                describe(&other)
            ))),
        }
    }

    forward_to_any_or_raw! {
        deserialize_bool deserialize_i8 deserialize_i16 deserialize_i32 deserialize_i64
        deserialize_i128 deserialize_u8 deserialize_u16 deserialize_u32 deserialize_u64
        deserialize_u128 deserialize_f32 deserialize_f64 deserialize_char deserialize_str
        deserialize_string deserialize_bytes deserialize_byte_buf deserialize_unit
        deserialize_seq deserialize_map deserialize_identifier deserialize_ignored_any
    }

    fn deserialize_unit_struct<V: de::Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_unit_struct(name, visitor)),
            node => node.deserialize_any(visitor),
        }
    }

    fn deserialize_tuple<V: de::Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_tuple(len, visitor)),
            node => node.deserialize_any(visitor),
        }
    }

    fn deserialize_tuple_struct<V: de::Visitor<'de>>(
        self,
        name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_tuple_struct(name, len, visitor)),
            node => node.deserialize_any(visitor),
        }
    }

    fn deserialize_struct<V: de::Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Node::Raw(text) => raw(text, |d| d.deserialize_struct(name, fields, visitor)),
            node => node.deserialize_any(visitor),
        }
    }
}

/// The RON parser's reading of `text` with `read` (a request and the field type's visitor).
/// Its errors are located in the text and explained as a file's are, and reach the schema's
/// path tracking as messages ([`raw_message`]), so that the field they are in is named.
fn raw<'de, T>(
    text: &'de str,
    read: impl FnOnce(&mut ron::Deserializer<'de>) -> Result<T, ron::Error>,
) -> Result<T, DeError> {
    rlv_aero::ron_text::read_with(text, read).map_err(|e| de::Error::custom(raw_message(text, &e)))
}

/// The message of an error in the value `text`: `in the value `…`, LINE:COLUMN: …`, the
/// position within the value. [`split_raw_message`] takes it apart again.
fn raw_message(text: &str, e: &rlv_aero::ron_text::RonError) -> String {
    format!("{}{e}", raw_prefix(text))
}

fn raw_prefix(text: &str) -> String {
    format!("in the value `{}`, ", rlv_aero::ron_text::shorten(text))
}

/// The line, column (1-based, within the value `text`) and the rest of a message that
/// [`raw_message`] made for `text`; `None` for any other message. For a caller that knows where
/// the value is in a file of its own (a layer), to say where in that file the error is.
pub(crate) fn split_raw_message<'m>(
    text: &str,
    message: &'m str,
) -> Option<(usize, usize, &'m str)> {
    let rest = message.strip_prefix(raw_prefix(text).as_str())?;
    let (line, rest) = rest.split_once(':')?;
    let (column, rest) = rest.split_once(": ")?;
    Some((line.parse().ok()?, column.parse().ok()?, rest))
}

/// An enum variant and its content.
struct Variant<'de> {
    variant: String,
    value: Node<'de>,
}

impl<'de> de::EnumAccess<'de> for Variant<'de> {
    type Error = DeError;
    type Variant = Node<'de>;

    fn variant_seed<S: de::DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> Result<(S::Value, Node<'de>), DeError> {
        let name =
            seed.deserialize(IntoDeserializer::<DeError>::into_deserializer(self.variant))?;
        Ok((name, self.value))
    }
}

impl<'de> de::VariantAccess<'de> for Node<'de> {
    type Error = DeError;

    fn unit_variant(self) -> Result<(), DeError> {
        <()>::deserialize(self)
    }

    fn newtype_variant_seed<S: de::DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> Result<S::Value, DeError> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: de::Visitor<'de>>(
        self,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_any(self, visitor)
    }

    fn struct_variant<V: de::Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        de::Deserializer::deserialize_any(self, visitor)
    }
}
