//! The template's tests: placeholders and values match one to one, every figure is shown, and
//! the prose states no number of its own.

use std::collections::BTreeSet;

use super::{template, ReportValues, TEMPLATE};
use crate::figures::FIGURES;

/// The template's placeholders and the computed values match one to one: filling it with
/// every value succeeds (no placeholder without a value, no value unused).
#[test]
fn placeholders_and_values_match_one_to_one() {
    let values = ReportValues::default().to_map().unwrap();
    let names: BTreeSet<&str> = template::placeholders(TEMPLATE)
        .unwrap()
        .into_iter()
        .collect();
    let keys: BTreeSet<&str> = values.keys().map(String::as_str).collect();
    let missing: Vec<_> = names.difference(&keys).collect();
    let unused: Vec<_> = keys.difference(&names).collect();
    assert!(
        missing.is_empty() && unused.is_empty(),
        "placeholders without a value: {missing:?}; values without a placeholder: {unused:?}"
    );
    template::fill(TEMPLATE, &values).unwrap();
}

/// The report shows every figure that is written, and only those.
#[test]
fn the_report_shows_every_figure() {
    let shown: BTreeSet<&str> = TEMPLATE
        .split("](figures/")
        .skip(1)
        .filter_map(|rest| rest.split_once(".svg)").map(|(stem, _)| stem))
        .collect();
    let written = FIGURES.into_iter().chain(crate::realistic::FIGURES);
    assert_eq!(shown, written.collect::<BTreeSet<_>>());
}

/// Names that contain digits and are not numbers.
const NAMES_WITH_DIGITS: [&str; 3] = ["IJCAS 2022", "X-33", "u_{k−1}"];

/// Words before a digit that make it a label: equation, figure, section, theorem and
/// paper-notes item numbers.
const LABEL_WORDS: [&str; 6] = ["Eq. ", "Fig. ", "Figs. ", "Section ", "Theorem ", "item "];

/// Number words state a number as surely as digits do.
const NUMBER_WORDS: [&str; 14] = [
    "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "dozen", "hundred",
    "thousand", "twice", "orders",
];

fn is_digit(c: char) -> bool {
    c.is_ascii_digit() || "⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c)
}

/// The template's prose with what may hold digits removed: placeholders, code spans and
/// link targets (file and command names), and [`NAMES_WITH_DIGITS`].
fn prose(template: &str) -> String {
    let mut out = String::new();
    let mut rest = template;
    loop {
        let next = ["{{", "`", "]("]
            .iter()
            .filter_map(|m| rest.find(m).map(|i| (i, *m)))
            .min();
        let Some((i, open)) = next else {
            out.push_str(rest);
            break;
        };
        out.push_str(&rest[..i]);
        let close = match open {
            "{{" => "}}",
            "`" => "`",
            _ => ")",
        };
        let after = &rest[i + open.len()..];
        let end = after.find(close).map_or(after.len(), |j| j + close.len());
        out.push_str(if open == "](" { "]" } else { " " });
        rest = &after[end..];
    }
    NAMES_WITH_DIGITS
        .iter()
        .fold(out, |s, name| s.replace(name, " "))
}

/// The rule for numbers in the template: a digit (ASCII, or a superscript such as the
/// ⁸ of "10⁸") states a number, and every number must be a computed value. So a digit in
/// the template's own text is allowed only when it is not a number but
/// - part of a symbol: right after a letter or `_` (η1, ψ_w1, s², fig1), or
/// - a label: an equation number in parentheses, "(39)", or a number right after one of
///   [`LABEL_WORDS`] ("Fig. 2", "Section 4", "item 12"), or
/// - inside a placeholder, a code span or a link target (names of files and commands),
///   or one of [`NAMES_WITH_DIGITS`].
///
/// Units never come with a literal number ("1 ms" is a placeholder: the sample time is
/// the scenario's), and the words of [`NUMBER_WORDS`] do not appear at all.
#[test]
fn the_template_states_no_number_of_its_own() {
    let text = prose(TEMPLATE);
    let bad = literal_numbers(&text);
    assert!(
        bad.is_empty(),
        "numbers written into the template: {bad:#?}"
    );
    let words = number_words(&text);
    assert!(words.is_empty(), "number words in the template: {words:?}");
}

/// Each number in `text` that the rule does not allow, with the text before it.
fn literal_numbers(text: &str) -> Vec<String> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut bad = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let (at, c) = chars[i];
        if !is_digit(c) {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && is_digit(chars[j].1) {
            j += 1;
        }
        let before = text[..at].chars().next_back();
        let after = chars.get(j).map(|(_, c)| *c);
        let symbol = before.is_some_and(|b| b.is_alphabetic() || b == '_');
        let equation = before == Some('(') && after == Some(')');
        let label = LABEL_WORDS.iter().any(|w| text[..at].ends_with(w));
        if !(symbol || equation || label) {
            let end = chars.get(j).map_or(text.len(), |(e, _)| *e);
            let from = text[..at]
                .char_indices()
                .rev()
                .nth(30)
                .map_or(0, |(s, _)| s);
            bad.push(format!("…{}…", &text[from..end]));
        }
        i = j;
    }
    bad
}

fn number_words(text: &str) -> Vec<&str> {
    text.split(|c: char| !c.is_alphanumeric())
        .filter(|w| NUMBER_WORDS.contains(&w.to_lowercase().as_str()))
        .collect()
}

#[test]
fn the_rule_catches_literal_numbers() {
    for literal in [
        "stop within 0.3 s",
        "moments of order 10⁸ N·m",
        "at the full 1 ms sample rate",
        "±20° of aileron",
        "(about 1e-3 rad/s)",
        "in (0, 45]",
    ] {
        assert!(!literal_numbers(&prose(literal)).is_empty(), "{literal}");
    }
    for word in ["three orders of magnitude", "four places", "Twice the peak"] {
        assert!(!number_words(word).is_empty(), "{word}");
    }
    for allowed in [
        "Eq. (2) and (39)/(62)",
        "Fig. 3, Section 4, item 12, Theorem 1",
        "η1, ψ_w1, rad/s², λ₃",
        "`fig1-attitude.svg`, {{x_2}}, ![a](figures/fig2.svg)",
        "Yang et al. (IJCAS 2022), X-33, u_{k−1}",
        "one candidate, the often-cited often",
    ] {
        let text = prose(allowed);
        assert!(literal_numbers(&text).is_empty(), "{allowed}: {text}");
        assert!(number_words(&text).is_empty(), "{allowed}");
    }
}
