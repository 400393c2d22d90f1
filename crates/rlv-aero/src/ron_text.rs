//! Reading RON text with errors that say where and what: the line and column, the path of the
//! field being read, and what was expected there in plain words.
//!
//! Shared by the loaders of every RON file of the workspace (aerodynamic databases, vehicles,
//! scenarios), so that a misplaced comma or a bad byte is reported the same way in each:
//! `3:17: field `initial.alpha_deg`: expected a number (such as 5.0 or -1.5e-3)`.
//!
//! The field comes from the deserializer's path when the error is about a value (an unknown
//! field, a value out of range), and otherwise from the text before the error: the innermost
//! field whose name precedes it. Input echoed in a message is cut to [`ECHO_MAX`] characters.

use core::fmt;

use serde::de::DeserializeOwned;

/// How deeply brackets may nest in a file (each file format of the workspace needs fewer than
/// ten levels; the limit keeps a hostile file from exhausting the stack).
pub const RECURSION_LIMIT: usize = 64;

/// The most characters of the input a message repeats (longer runs end with `…`).
pub const ECHO_MAX: usize = 64;

/// Why RON text could not be read: where, in which field, and what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RonError {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
    /// Path of the field the error is in (`initial.alpha_deg`, `tables[3].axes[0].points`),
    /// when it is inside one.
    pub field: Option<String>,
    /// What is wrong and what to write instead.
    pub message: String,
}

impl fmt::Display for RonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: ", self.line, self.column)?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        f.write_str(&self.message)
    }
}

/// Parses `T` from RON text, every error located and explained. A leading byte-order mark
/// (which some editors write at the start of UTF-8 files) is skipped.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, RonError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let options = ron::Options::default().with_recursion_limit(RECURSION_LIMIT);
    let mut de = ron::Deserializer::from_str_with_options(text, &options)
        .map_err(|e| diagnose(text, &e, None))?;
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = known_path(e.path());
        diagnose(text, &de.span_error(e.into_inner()), path)
    })?;
    de.end()
        .map_err(|e| diagnose(text, &de.span_error(e), None))?;
    Ok(value)
}

/// The text of a file's bytes, or where its first byte that is not UTF-8 is.
pub fn utf8(bytes: &[u8]) -> Result<&str, RonError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        // The prefix is valid UTF-8 by definition of `valid_up_to`.
        let before = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let (line, column) = line_column(before);
        RonError {
            line,
            column,
            field: lexical_path(before),
            message: format!(
                "byte 0x{:02X} (offset {at}) is not UTF-8; save the file as UTF-8 text",
                bytes[at]
            ),
        }
    })
}

/// The deserializer's path, when every segment of it is known and it is not empty.
fn known_path(path: &serde_path_to_error::Path) -> Option<String> {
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
fn diagnose(text: &str, e: &ron::error::SpannedError, path: Option<String>) -> RonError {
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

/// Line and column (1-based, in characters) just after `before`.
fn line_column(before: &str) -> (usize, usize) {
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
fn lexical_path(before: &str) -> Option<String> {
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

/// `s`, cut to [`ECHO_MAX`] characters with `…` if longer.
pub fn shorten(s: &str) -> String {
    cut(s, ECHO_MAX)
}

/// `s`, cut to `max` characters with `…` if longer.
fn cut(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_owned(),
    }
}

/// The longest field path shown, in characters (a file nested thousands deep has a path as
/// long).
const PATH_MAX: usize = 4 * ECHO_MAX;

/// `s` with every run of non-space characters longer than [`ECHO_MAX`] cut (for messages that
/// quote the input).
pub fn shorten_runs(s: &str) -> String {
    let mut out = String::with_capacity(s.len().min(4 * ECHO_MAX));
    let mut run = 0;
    let mut cut = false;
    for c in s.chars() {
        if c.is_whitespace() {
            run = 0;
            cut = false;
            out.push(c);
        } else if run < ECHO_MAX {
            run += 1;
            out.push(c);
        } else if !cut {
            cut = true;
            out.push('…');
        }
    }
    out
}

/// What the parser's error means, in plain words, with what to write instead.
fn explain(code: &ron::Error, line: usize, column: usize) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        k1: f64,
        list: Vec<f64>,
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    enum Kind {
        Loop { gain: f64, inner: Inner },
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        a: f64,
        kind: Kind,
    }

    /// Each kind of mistake: where it is reported (the first `at` from where `to` starts), in
    /// which field, and in what words.
    #[test]
    fn mistakes_are_located_named_and_explained() {
        let ok = "(a: 1.0, kind: Loop(gain: 2.0, inner: (k1: 3.0, list: [1.0, 2.0])))";
        assert!(from_str::<Outer>(ok).is_ok());
        type Case = (
            &'static str,
            &'static str,
            &'static str,
            Option<&'static str>,
            &'static str,
        );
        let cases: &[Case] = &[
            (
                "k1: 3.0",
                "k1: x3",
                "x3",
                Some("kind.Loop.inner.k1"),
                "expected a number",
            ),
            ("a: 1.0,", "a: 1.0", "kind", Some("a"), "expected `,`"),
            (
                "[1.0, 2.0]",
                "[1.0, 2.0 3.0]",
                "3.0",
                Some("kind.Loop.inner.list[1]"),
                "expected `,`",
            ),
            (
                "k1: 3.0",
                "k2: 3.0",
                "k2",
                Some("kind.Loop.inner.k2"),
                "unknown field `k2`; expected one of `k1`, `list`",
            ),
            (
                "gain:",
                "gian:",
                ")))",
                Some("kind.Loop"),
                "the field `gain` is missing; add it",
            ),
            (
                "Loop",
                "Lop",
                "Lop",
                Some("kind"),
                "unknown variant `Lop`; expected one of `Loop`",
            ),
            (
                "])))",
                "]))) extra",
                "extra",
                None,
                "unexpected text after the end",
            ),
        ];
        for (from, to, at, field, fragment) in cases {
            let text = ok.replacen(from, to, 1);
            let start = text.find(to).unwrap();
            let column = start + text[start..].find(at).unwrap() + 1;
            let e = from_str::<Outer>(&text).unwrap_err();
            assert_eq!(e.line, 1, "{text}: {e}");
            assert!(
                e.column.abs_diff(column) <= 1,
                "{text}: {e} (expected column {column})"
            );
            assert_eq!(e.field.as_deref(), *field, "{text}: {e}");
            assert!(e.message.contains(fragment), "{text}: {e}");
        }
    }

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

    /// Deep nesting is refused with the limit, without asking the user to change the parser's
    /// options.
    #[test]
    fn deep_nesting_is_refused_with_the_limit() {
        let e = from_str::<ron::Value>(&"[".repeat(100_000)).unwrap_err();
        assert!(e.message.contains("the file nests too deeply at 1:"), "{e}");
        assert!(
            e.message.contains(&format!("more than {RECURSION_LIMIT}")),
            "{e}"
        );
        assert!(!e.message.contains("ron::Options"), "{e}");
        assert_eq!(e.line, 1);
    }

    /// The first byte that is not UTF-8 is located; the cause is said once.
    #[test]
    fn bytes_that_are_not_utf8_are_located() {
        let e = utf8(b"(a: 1.0,\n kind: \xFF)").unwrap_err();
        assert_eq!((e.line, e.column), (2, 8), "{e}");
        assert_eq!(e.field.as_deref(), Some("kind"), "{e}");
        assert!(e.message.starts_with("byte 0xFF (offset 16)"), "{e}");
        assert_eq!(e.message.matches("not UTF-8").count(), 1, "{e}");
        assert_eq!(utf8(b"ok"), Ok("ok"));
    }

    /// Echoed input is cut to ECHO_MAX characters, counted in characters, not bytes.
    #[test]
    fn echoed_input_is_cut() {
        let long = "é".repeat(ECHO_MAX + 1);
        let cut = shorten(&long);
        assert_eq!(cut.chars().count(), ECHO_MAX + 1);
        assert!(cut.ends_with('…'));
        assert_eq!(shorten("short"), "short");
        let runs = shorten_runs(&format!("a {} b", "x".repeat(10_000)));
        assert_eq!(runs, format!("a {}… b", "x".repeat(ECHO_MAX)));
        let text = format!("(a: 1.0, {}: 2.0)", "z".repeat(1 << 20));
        let e = from_str::<Outer>(&text).unwrap_err();
        assert!(e.to_string().len() < 400, "{} bytes", e.to_string().len());
    }
}
