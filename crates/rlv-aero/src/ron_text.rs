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

mod echo;
mod explain;
mod locate;

pub use echo::{shorten, shorten_runs};
pub use locate::line_column;
use locate::{diagnose, known_path, lexical_path};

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

impl RonError {
    /// This error, located in `file` (see [`ParseError`]).
    pub fn in_file(self, file: impl Into<String>) -> ParseError {
        ParseError::new(file, self)
    }
}

/// Why a file could not be read as RON: a [`RonError`] and the file it is in.
///
/// The one located parse error of the workspace: the loaders of aerodynamic databases
/// ([`DatabaseError::Parse`](crate::DatabaseError::Parse)), vehicles and scenarios all report
/// with it, so that each says the same, in the form compilers use and editors jump to:
///
/// ```text
/// paper.ron:3:17: field `initial.alpha_deg`: expected a number (such as 5.0 or -1.5e-3)
/// ```
///
/// (`file:line:column: `, then `field `path`: ` when the error is inside a field, then the
/// message). It has no [`source`](std::error::Error::source): the parser's explanation is its
/// message, so an error that wraps it (`#[error(transparent)]`) prints it once.
///
/// ```
/// use rlv_aero::ron_text::{self, ParseError};
///
/// let e: ParseError = ron_text::from_str::<f64>("x").unwrap_err().in_file("a.ron");
/// assert_eq!((e.file(), e.line(), e.column()), ("a.ron", 1, 1));
/// assert!(e.to_string().starts_with("a.ron:1:1: "));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    file: String,
    error: RonError,
}

impl ParseError {
    /// `error`, located in `file` (the name the user knows the file by: a path or a label).
    pub fn new(file: impl Into<String>, error: RonError) -> Self {
        Self {
            file: file.into(),
            error,
        }
    }

    /// The file.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Where in the file, in which field, and what is wrong.
    pub fn error(&self) -> &RonError {
        &self.error
    }

    /// Line (1-based).
    pub fn line(&self) -> usize {
        self.error.line
    }

    /// Column (1-based, in characters).
    pub fn column(&self) -> usize {
        self.error.column
    }

    /// Path of the field the error is in (`tables[3].axes[0].points`), when it is inside one.
    pub fn field(&self) -> Option<&str> {
        self.error.field.as_deref()
    }

    /// What is wrong and what to write instead.
    pub fn message(&self) -> &str {
        &self.error.message
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file, self.error)
    }
}

impl std::error::Error for ParseError {}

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

/// Reads RON `text` with the caller's `read` (a deserializer method and its visitor, or a
/// borrowed [`ron::value::RawValue`]), under the limits and with the errors of [`from_str`]:
/// located in `text` and explained, the field taken from the text before the error. For values
/// read where the type is known only to the caller (a field given on a command line, a part
/// of a file read later); nothing may follow the value but blanks and comments.
pub fn read_with<'de, T>(
    text: &'de str,
    read: impl FnOnce(&mut ron::Deserializer<'de>) -> Result<T, ron::Error>,
) -> Result<T, RonError> {
    let options = ron::Options::default().with_recursion_limit(RECURSION_LIMIT);
    let mut de = ron::Deserializer::from_str_with_options(text, &options)
        .map_err(|e| diagnose(text, &e, None))?;
    let value = read(&mut de).map_err(|e| diagnose(text, &de.span_error(e), None))?;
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

    /// A located error reads `file:line:column: field `path`: message` (the field part only
    /// when there is one) and has no source, so that an error wrapping it prints it once.
    #[test]
    fn a_parse_error_names_the_file_first() {
        let with = RonError {
            line: 3,
            column: 17,
            field: Some("initial.alpha_deg".into()),
            message: "expected a number".into(),
        };
        let e = with.clone().in_file("paper.ron");
        assert_eq!(
            e.to_string(),
            "paper.ron:3:17: field `initial.alpha_deg`: expected a number"
        );
        assert_eq!(
            (e.file(), e.line(), e.column(), e.field(), e.message()),
            (
                "paper.ron",
                3,
                17,
                Some("initial.alpha_deg"),
                "expected a number"
            )
        );
        assert_eq!(e.error(), &with);
        assert!(std::error::Error::source(&e).is_none());
        let without = RonError {
            field: None,
            ..with
        };
        assert_eq!(
            ParseError::new("a.ron", without).to_string(),
            "a.ron:3:17: expected a number"
        );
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
