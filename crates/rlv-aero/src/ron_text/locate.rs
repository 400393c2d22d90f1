//! Where an error is and in which field: the parser's position turned into a line and a
//! column, and the path of the field read from the deserializer or, failing that, from the text
//! before the error.

use super::echo::{cut, shorten, PATH_MAX};
use super::explain::explain;
use super::RonError;

/// The deserializer's path, when every segment of it is known and it is not empty.
pub(super) fn known_path(path: &serde_path_to_error::Path) -> Option<String> {
    let known = path
        .iter()
        .all(|s| !matches!(s, serde_path_to_error::Segment::Unknown));
    (known && path.iter().next().is_some())
        .then(|| cut(&shorten_segments(&path.to_string()), PATH_MAX))
}

/// A field path with each of its names cut to [`ECHO_MAX`] characters (an unknown field's
/// name is the input's).
fn shorten_segments(path: &str) -> String {
    path.split('.').map(shorten).collect::<Vec<_>>().join(".")
}

/// The located, explained error for what the parser reported.
pub(super) fn diagnose(text: &str, e: &ron::error::SpannedError, path: Option<String>) -> RonError {
    let start = offset(text, e.span.start);
    let at = if is_about_a_value(&e.code) {
        value_start(text, start, offset(text, e.span.end))
    } else {
        // The parser stops before the blanks that precede what it could not read.
        text.len() - text[start..].trim_start().len()
    };
    let (line, column) = line_column(&text[..at]);
    let field = if is_about_a_value(&e.code) {
        path.or_else(|| lexical_path(&text[..at]))
    } else {
        lexical_path(&text[..at]).or(path)
    };
    RonError {
        line,
        column,
        field,
        message: explain(&e.code, line, column),
    }
}

/// Whether the error is about a value that was read whole (its type, its range, an unknown
/// or missing field), rather than about the syntax at a point.
fn is_about_a_value(code: &ron::Error) -> bool {
    use ron::Error as E;
    matches!(
        code,
        E::Message(_)
            | E::InvalidValueForType { .. }
            | E::ExpectedDifferentLength { .. }
            | E::NoSuchEnumVariant { .. }
            | E::NoSuchStructField { .. }
            | E::MissingStructField { .. }
            | E::DuplicateStructField { .. }
    )
}

/// Where the value that ends at `end` starts: `start` when the parser's span already starts
/// on it, otherwise the start of the number or word just before `end` (the parser's span may
/// start at an earlier token when the value was read without advancing it).
fn value_start(text: &str, start: usize, end: usize) -> usize {
    let token = text[..end]
        .trim_end_matches(|c: char| c.is_alphanumeric() || matches!(c, '.' | '+' | '-' | '_'))
        .len();
    if token < end {
        token
    } else {
        // A message of the schema's own about a syntax error it wraps: where the parser
        // stopped, past the blanks.
        text.len() - text[start..].trim_start().len()
    }
}

/// The byte offset of a parser position (1-based line and character column), clamped to the
/// text.
fn offset(text: &str, p: ron::error::Position) -> usize {
    let mut line = 1;
    let mut line_start = 0;
    if p.line > 1 {
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                line += 1;
                line_start = i + 1;
                if line == p.line {
                    break;
                }
            }
        }
    }
    text[line_start..]
        .char_indices()
        .nth(p.col.saturating_sub(1))
        .map_or(text.len(), |(i, _)| line_start + i)
}

/// Line and column (1-based, in characters) just after `before`: where the text that follows
/// `before` starts, as the errors of this module count them.
pub fn line_column(before: &str) -> (usize, usize) {
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, column)
}

/// One level of brackets while scanning: its kind, the field or variant being read in it, and
/// for a list the index of the element.
struct Frame {
    bracket: char,
    field: Option<String>,
    index: usize,
    /// The variant name written before this bracket (`Ftsmdo(`), if it is a field's value.
    variant: Option<String>,
}

/// The path of the innermost field whose value `before` ends in (`observer.Ftsmdo.attitude.k1`,
/// `tables[2].values`), read from the text: each `name:` names the field of its bracket, each
/// `Name(` right after a field's colon is a variant, each comma in a list moves to the next
/// element.
pub(super) fn lexical_path(before: &str) -> Option<String> {
    let mut frames: Vec<Frame> = Vec::new();
    // The word just read (a field or variant name), and whether a field's colon precedes it.
    let mut word: Option<&str> = None;
    let mut after_colon = false;
    let mut rest = before;
    while let Some(c) = rest.chars().next() {
        let n = token_len(rest);
        let token = &rest[..n];
        rest = &rest[n..];
        if c.is_whitespace() || token.starts_with("//") || token.starts_with("/*") {
            continue;
        }
        if c.is_alphabetic() || c == '_' {
            word = Some(token);
            continue;
        }
        match c {
            '(' | '[' | '{' => frames.push(Frame {
                bracket: c,
                field: None,
                index: 0,
                variant: word
                    .filter(|w| after_colon && *w != "Some")
                    .map(str::to_owned),
            }),
            ')' | ']' | '}' => {
                frames.pop();
            }
            ':' => {
                if let (Some(w), Some(top)) = (word, frames.last_mut()) {
                    if top.bracket == '(' {
                        top.field = Some(w.to_owned());
                    }
                }
            }
            ',' => {
                if let Some(top) = frames.last_mut() {
                    top.index += 1;
                }
            }
            _ => {}
        }
        word = None;
        after_colon = c == ':';
    }
    path_of(&frames)
}

/// The path a stack of frames describes.
fn path_of(frames: &[Frame]) -> Option<String> {
    let mut path = String::new();
    for f in frames {
        if let Some(v) = &f.variant {
            push_segment(&mut path, v);
        }
        match f.bracket {
            '[' => path.push_str(&format!("[{}]", f.index)),
            _ => {
                if let Some(name) = &f.field {
                    push_segment(&mut path, name);
                }
            }
        }
    }
    (!path.is_empty()).then(|| cut(&path, PATH_MAX))
}

fn push_segment(path: &mut String, name: &str) {
    if !path.is_empty() {
        path.push('.');
    }
    path.push_str(&shorten(name));
}

/// The length in bytes of the token `s` starts with: a comment, a string, a word or number,
/// a run of whitespace, or one character.
fn token_len(s: &str) -> usize {
    let first = s.chars().next().map_or(0, char::len_utf8);
    if let Some(body) = s.strip_prefix("//") {
        return 2 + body.find('\n').unwrap_or(body.len());
    }
    if let Some(body) = s.strip_prefix("/*") {
        return 2 + body.find("*/").map_or(body.len(), |i| i + 2);
    }
    if let Some(body) = s.strip_prefix('"') {
        return 1 + string_len(body);
    }
    let word = |c: char| c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-');
    let ws = s.find(|c: char| !c.is_whitespace()).unwrap_or(s.len());
    if ws > 0 {
        return ws;
    }
    let w = s.find(|c: char| !word(c)).unwrap_or(s.len());
    if w > 0 {
        w
    } else {
        first
    }
}

/// The length of a string's body and closing quote (to the end if unclosed).
fn string_len(body: &str) -> usize {
    let mut escaped = false;
    for (i, c) in body.char_indices() {
        match c {
            '\\' if !escaped => escaped = true,
            '"' if !escaped => return i + 1,
            _ => escaped = false,
        }
    }
    body.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lexical path: fields, variants after a field's colon, list indices; strings and
    /// comments skipped.
    #[test]
    fn the_path_is_read_from_the_text_before_the_error() {
        let cases: &[(&str, Option<&str>)] = &[
            ("", None),
            ("(a: ", Some("a")),
            ("Outer(a: 1.0, kind: Loop(gain: ", Some("kind.Loop.gain")),
            ("(t: [(x: 1), (x: [1, 2, ", Some("t[1].x[2]")),
            ("(s: \"a: (b: [\", // c: (\n d: ", Some("d")),
            ("(o: Some(", Some("o")),
            ("(a: (b: 1), c", Some("a")),
        ];
        for (before, path) in cases {
            assert_eq!(lexical_path(before).as_deref(), *path, "{before}");
        }
    }
}
