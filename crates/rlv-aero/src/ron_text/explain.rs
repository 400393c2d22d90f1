//! What the parser's errors mean, in plain words, with what to write instead.

use super::echo::{shorten, shorten_runs};
use super::RECURSION_LIMIT;

/// What the parser's error means, in plain words, with what to write instead.
pub(super) fn explain(code: &ron::Error, line: usize, column: usize) -> String {
    use ron::Error as E;
    if let Some(plain) = plain(code) {
        return plain.to_owned();
    }
    match code {
        E::ExceededRecursionLimit => format!(
            "the file nests too deeply at {line}:{column} (more than {RECURSION_LIMIT} levels of brackets); remove the extra brackets"
        ),
        E::UnexpectedChar(c) => {
            format!("unexpected character {c:?}; expected a value, a field name or a bracket")
        }
        E::InvalidIntegerDigit { digit, base } => {
            format!("{digit:?} is not a digit of a base-{base} number")
        }
        E::NoSuchStructField {
            expected, found, ..
        } => format!(
            "unknown field `{}`; expected one of {}",
            shorten(found),
            one_of(expected)
        ),
        E::NoSuchEnumVariant {
            expected, found, ..
        } => format!(
            "unknown variant `{}`; expected one of {}",
            shorten(found),
            one_of(expected)
        ),
        E::MissingStructField { field, .. } => format!("the field `{field}` is missing; add it"),
        E::DuplicateStructField { field, .. } => {
            format!("the field `{field}` is given twice; keep one")
        }
        E::ExpectedDifferentStructName { expected, found } => format!(
            "expected `{expected}(…)`, found `{}`; write `{expected}` or no name",
            shorten(found)
        ),
        E::InvalidIdentifier(s) | E::SuggestRawIdentifier(s) => {
            format!("`{}` is not a valid name", shorten(s))
        }
        E::Message(m) => in_plain_words(m),
        other => shorten_runs(&other.to_string()),
    }
}

/// The plain words for the errors that are one fixed phrase.
fn plain(code: &ron::Error) -> Option<&'static str> {
    use ron::Error as E;
    Some(match code {
        E::Eof => "the file ends too early: a value or a closing bracket is missing",
        E::ExpectedArray => "expected a list in square brackets, such as [1.0, 2.0]",
        E::ExpectedArrayEnd => "expected `]` to close the list, or `,` before the next element",
        E::ExpectedBoolean => "expected `true` or `false`",
        E::ExpectedComma => "expected `,` between two fields or elements, or a closing bracket",
        E::ExpectedFloat => "expected a number (such as 5.0 or -1.5e-3)",
        E::ExpectedInteger => "expected a whole number (such as 10)",
        E::ExpectedOption => "expected `Some(value)` or `None`",
        E::ExpectedOptionEnd | E::ExpectedStructLikeEnd => {
            "expected `)` to close the parentheses, or `,` before the next field"
        }
        E::ExpectedMap => "expected a map in braces `{ … }`",
        E::ExpectedMapColon => "expected `:` after the field name",
        E::ExpectedMapEnd => "expected `}` to close the map",
        E::ExpectedStructLike | E::ExpectedNamedStructLike(_) => {
            "expected `(` to open the field list"
        }
        E::ExpectedUnit => "expected `()`",
        E::ExpectedString => "expected a string in double quotes",
        E::ExpectedStringEnd => "the string is not closed: add the closing `\"`",
        E::ExpectedIdentifier => "expected a field or variant name",
        E::FloatUnderscore | E::UnderscoreAtBeginning => {
            "a number cannot contain `_` here; remove it"
        }
        E::UnclosedBlockComment => "the block comment is not closed: add `*/`",
        E::TrailingCharacters => "unexpected text after the end of the file's value; remove it",
        E::IntegerOutOfBounds => {
            "the whole number does not fit this field (it is negative, or too large for it): give one in the field's documented range"
        }
        E::Utf8Error(_) => "the text is not UTF-8; save the file as UTF-8 text",
        _ => return None,
    })
}

/// The parser's fixed phrases that a schema may wrap in a message of its own (as a loop's
/// reader does: "in the rate observer: Expected float").
const PHRASES: &[ron::Error] = &[
    ron::Error::Eof,
    ron::Error::ExpectedArray,
    ron::Error::ExpectedArrayEnd,
    ron::Error::ExpectedBoolean,
    ron::Error::ExpectedComma,
    ron::Error::ExpectedFloat,
    ron::Error::ExpectedInteger,
    ron::Error::ExpectedOption,
    ron::Error::ExpectedStructLikeEnd,
    ron::Error::ExpectedMapColon,
    ron::Error::ExpectedStructLike,
    ron::Error::ExpectedString,
    ron::Error::ExpectedStringEnd,
    ron::Error::ExpectedIdentifier,
    ron::Error::IntegerOutOfBounds,
];

/// A schema's own message, with a parser phrase it ends in put in plain words and echoed
/// input cut.
fn in_plain_words(message: &str) -> String {
    for code in PHRASES {
        let phrase = code.to_string();
        if let Some(head) = message.strip_suffix(phrase.as_str()) {
            if let Some(plain) = plain(code) {
                return format!("{}{plain}", shorten_runs(head));
            }
        }
    }
    shorten_runs(message)
}

/// `a`, `b` or `c`, as a list of names.
fn one_of(names: &[&str]) -> String {
    match names {
        [] => "none (this has no fields)".to_owned(),
        _ => names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", "),
    }
}
