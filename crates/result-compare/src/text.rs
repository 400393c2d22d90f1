//! Numbers inside free text (a stop message, the reason a metric is unavailable): found where
//! they stand alone, set aside to compare the words, and compared by a rule.

use crate::rules::Rule;

/// A piece of text: words, or one number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Piece<'a> {
    /// Words and everything else that is not a number.
    Text(&'a str),
    /// A number, as written and as read.
    Number(&'a str, f64),
}

/// `text` split into numbers and the text between them. A number starts with a digit (or a
/// minus sign before one) that does not continue a word (`eta1`, `X-33` are words), and may
/// have a fraction and an exponent.
pub(crate) fn pieces(text: &str) -> Vec<Piece<'_>> {
    let b = text.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let digits = |mut j: usize| {
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j
    };
    let (mut out, mut start, mut i) = (Vec::new(), 0, 0);
    while i < b.len() {
        let after_word = i > 0 && (word(b[i - 1]) || b[i - 1] == b'-');
        let signed = b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit();
        if after_word || !(b[i].is_ascii_digit() || signed) {
            i += 1;
            continue;
        }
        let mut j = digits(i + usize::from(signed));
        if j + 1 < b.len() && b[j] == b'.' && b[j + 1].is_ascii_digit() {
            j = digits(j + 1);
        }
        if j + 1 < b.len() && (b[j] == b'e' || b[j] == b'E') {
            let k = j + 1 + usize::from(b[j + 1] == b'-' || b[j + 1] == b'+');
            if k < b.len() && b[k].is_ascii_digit() {
                j = digits(k);
            }
        }
        if let Ok(v) = text[i..j].parse::<f64>() {
            if start < i {
                out.push(Piece::Text(&text[start..i]));
            }
            out.push(Piece::Number(&text[i..j], v));
            start = j;
        }
        i = j.max(i + 1);
    }
    if start < b.len() {
        out.push(Piece::Text(&text[start..]));
    }
    out
}

/// `text` with every number printed by `r`.
pub(crate) fn reformat_numbers(text: &str, r: Rule) -> String {
    pieces(text)
        .into_iter()
        .map(|p| match p {
            Piece::Text(t) => t.to_owned(),
            Piece::Number(_, v) => r.format(v),
        })
        .collect()
}

/// True if `a` and `b` read the same once their numbers are set aside, and the numbers agree
/// by `r` (those of `a` known to their printed digits when `printed`).
pub(crate) fn texts_agree(a: &str, b: &str, r: Rule, printed: bool) -> bool {
    let (pa, pb) = (pieces(a), pieces(b));
    pa.len() == pb.len()
        && pa.iter().zip(&pb).all(|(x, y)| match (x, y) {
            (Piece::Text(x), Piece::Text(y)) => x == y,
            (Piece::Number(_, x), Piece::Number(_, y)) => {
                r.accepts(*x, if printed { r.resolution(*x) } else { 0.0 }, *y)
            }
            _ => false,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::{text_rule, Sensitivity};

    #[test]
    fn numbers_in_text_are_found_where_they_stand_alone() {
        let nums = |t: &str| -> Vec<f64> {
            pieces(t)
                .into_iter()
                .filter_map(|p| match p {
                    Piece::Number(_, v) => Some(v),
                    Piece::Text(_) => None,
                })
                .collect()
        };
        let cases: [(&str, &[f64]); 5] = [
            ("t = 0.0060 s (sample 6, during Integration)", &[0.006, 6.0]),
            ("beta = -1126396.346° reached ±89.0°", &[-1126396.346, 89.0]),
            ("eta1 and X-33 and d_w2 are words", &[]),
            (
                "Eqs. (12), (14): 1e-3 rad/s, 2.5E+4",
                &[12.0, 14.0, 1e-3, 2.5e4],
            ),
            ("x-1 y - 2 (-3)", &[2.0, -3.0]),
        ];
        for (t, want) in cases {
            assert_eq!(nums(t), want, "{t}");
        }
        assert_eq!(
            reformat_numbers(
                "alpha = 1.571209035807609 rad",
                text_rule(Sensitivity::Smooth)
            ),
            "alpha = 1.571209 rad"
        );
    }
}
