//! Generated documents (a report) compared line by line with their committed copy.

use crate::compare::Difference;
use crate::rules::{Rule, ORDER_FACTOR};
use crate::text::texts_agree;

/// Line-by-line comparison of two generated documents (a report): each line must read the
/// same once its numbers are set aside, and each number agree within a factor of
/// [`ORDER_FACTOR`]. The numbers themselves are checked, with their own rules, in the data the
/// document is generated from; this catches a stale document, not a moved number.
pub fn compare_document(name: &str, committed: &str, now: &str) -> Vec<Difference> {
    let r = Rule::Factor {
        factor: ORDER_FACTOR,
        floor: 1e-9,
    };
    let mut out: Vec<Difference> = committed
        .lines()
        .zip(now.lines())
        .enumerate()
        .filter(|(_, (a, b))| !texts_agree(a, b, r, true))
        .map(|(i, (a, b))| Difference {
            path: format!("{name} line {}", i + 1),
            committed: format!("\n    {a}\n"),
            now: format!("\n    {b}\n"),
            rule: format!("the same text, numbers {r}"),
        })
        .collect();
    let (na, nb) = (committed.lines().count(), now.lines().count());
    if na != nb {
        out.push(Difference {
            path: name.to_owned(),
            committed: format!("{na} lines"),
            now: format!("{nb} lines"),
            rule: "the same number of lines".into(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn documents_compare_line_by_line() {
        let d = compare_document("r.md", "a 1.0 b\nc\n", "a 1.5 b\nc\n");
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(compare_document("r.md", "a 1.0 b\n", "a 100 b\n").len(), 1);
        assert_eq!(compare_document("r.md", "holds\n", "fails\n").len(), 1);
        assert_eq!(
            compare_document("r.md", "a\n", "a\nb\n")[0].rule,
            "the same number of lines"
        );
    }
}
