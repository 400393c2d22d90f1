//! Input echoed in a message, cut to a bounded length.

use super::ECHO_MAX;

/// `s`, cut to [`ECHO_MAX`] characters with `…` if longer.
pub fn shorten(s: &str) -> String {
    cut(s, ECHO_MAX)
}

/// `s`, cut to `max` characters with `…` if longer.
pub(super) fn cut(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_owned(),
    }
}

/// The longest field path shown, in characters (a file nested thousands deep has a path as
/// long).
pub(super) const PATH_MAX: usize = 4 * ECHO_MAX;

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
