//! The markdown of the report: the campaign, its pass rates and its worst cases, with the
//! figures' sections in their order.

use std::fmt::Write as _;

use crate::breakdown::{conclusions, failure_modes};
use crate::figures::{envelopes, histograms, paired, sensitivity};
use crate::stats::{sig, wilson, Z95};
use crate::{Campaign, Row, FAILED_LISTED, WORST_LISTED};

/// The markdown and the figures (file name, SVG) of the report.
pub(crate) fn compose(c: &Campaign) -> (String, Vec<(String, String)>) {
    let mut md = String::new();
    let mut figs = Vec::new();
    header(&mut md, c);
    conclusions(&mut md, c);
    failure_modes(&mut md, c);
    inputs(&mut md, c);
    pass_rates(&mut md, c);
    worst_cases(&mut md, c);
    histograms(&mut md, &mut figs, c);
    envelopes(&mut md, &mut figs, c);
    sensitivity(&mut md, &mut figs, c);
    paired(&mut md, &mut figs, c);
    (md, figs)
}

/// Escapes a table cell.
pub(crate) fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn header(md: &mut String, c: &Campaign) {
    let m = &c.manifest;
    let _ = writeln!(md, "# Campaign report: {}\n", cell(&m.campaign));
    if !m.description.is_empty() {
        let _ = writeln!(md, "{}\n", m.description.trim());
    }
    let designs: Vec<String> = m.designs.iter().map(|d| format!("`{d}`")).collect();
    let _ = writeln!(md, "- Designs: {}", designs.join(", "));
    for e in &m.controllers {
        let _ = writeln!(
            md,
            "- `{}` flown by a controller supplied by the caller: {}",
            e.design,
            cell(&e.controller)
        );
    }
    let _ = writeln!(
        md,
        "- Runs: {} planned, {} rows read (one per run and design)",
        m.runs,
        c.rows.len()
    );
    let _ = writeln!(md, "- Master seed: {}", m.master_seed);
    if !m.version.is_empty() {
        let _ = writeln!(md, "- Version: {}", m.version);
    }
    let _ = writeln!(
        md,
        "- Time series sampled every {} s",
        sig(m.series_every_s, 3)
    );
}

/// The dispersions and the requirements.
fn inputs(md: &mut String, c: &Campaign) {
    let m = &c.manifest;
    let _ = writeln!(md, "\n## Dispersions\n");
    let _ = writeln!(md, "| name | path | distribution |\n|---|---|---|");
    for d in &m.dispersions {
        let _ = writeln!(
            md,
            "| {} | `{}` | {} |",
            cell(&d.name),
            cell(&d.path),
            cell(&d.distribution)
        );
    }
    let _ = writeln!(md, "\n## Requirements\n");
    let _ = writeln!(md, "| name | description |\n|---|---|");
    for r in &m.requirements {
        let _ = writeln!(md, "| {} | {} |", cell(&r.name), cell(&r.description));
    }
}

/// The rows of design `d`, in file order.
pub(crate) fn of_design(c: &Campaign, d: usize) -> impl Iterator<Item = &Row> {
    c.rows.iter().filter(move |r| r.design == d)
}

fn rate_row(md: &mut String, design: &str, what: &str, passes: u64, n: u64) {
    let (lo, hi) = wilson(passes, n, Z95);
    let rate = if n == 0 {
        f64::NAN
    } else {
        passes as f64 / n as f64
    };
    let _ = writeln!(
        md,
        "| {} | {} | {passes} | {n} | {} | {}–{} |",
        cell(design),
        cell(what),
        sig(rate, 4),
        sig(lo, 4),
        sig(hi, 4)
    );
}

fn pass_rates(md: &mut String, c: &Campaign) {
    let _ = writeln!(md, "\n## Pass rates\n");
    let _ = writeln!(
        md,
        "Intervals are 95 % Wilson score intervals (Wilson 1927; z = {}). \"all\" is the \
         `pass` column: every requirement met.\n",
        sig(Z95, 4)
    );
    let _ = writeln!(
        md,
        "| design | requirement | passed | runs | rate | 95 % interval |\n|---|---|---|---|---|---|"
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let n = of_design(c, d).count() as u64;
        let passes = of_design(c, d).filter(|r| r.pass).count() as u64;
        rate_row(md, name, "all", passes, n);
        for (k, req) in c.manifest.requirements.iter().enumerate() {
            let passes = of_design(c, d)
                .filter(|r| r.requirements.get(k) == Some(&true))
                .count() as u64;
            rate_row(md, name, &req.name, passes, n);
        }
    }
    let _ = writeln!(
        md,
        "\n| design | completed | stopped early |\n|---|---|---|"
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let done = of_design(c, d).filter(|r| r.completed).count();
        let stopped = stop_kinds(of_design(c, d).filter(|r| !r.completed));
        let stopped = if stopped.is_empty() {
            "0".to_owned()
        } else {
            stopped
        };
        let _ = writeln!(md, "| {} | {done} | {} |", cell(name), cell(&stopped));
    }
}

/// How `rows` (runs that did not complete) stopped, by kind: "12 divergence, 1 domain" (kinds
/// in order; a row without a kind counts as "unstated"); empty for no row.
pub(crate) fn stop_kinds<'a>(rows: impl Iterator<Item = &'a Row>) -> String {
    let mut kinds: Vec<(&str, usize)> = Vec::new();
    for r in rows {
        let kind = if r.stop_kind.is_empty() {
            "unstated"
        } else {
            r.stop_kind.as_str()
        };
        match kinds.iter_mut().find(|(k, _)| *k == kind) {
            Some((_, n)) => *n += 1,
            None => kinds.push((kind, 1)),
        }
    }
    kinds.sort();
    let listed: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    listed.join(", ")
}

fn worst_cases(md: &mut String, c: &Campaign) {
    let _ = writeln!(md, "\n## Worst cases\n");
    let _ = writeln!(
        md,
        "Per design, the {WORST_LISTED} runs with the largest RMS tracking error over the three \
         channels (deg), and the runs that failed a requirement (at most {FAILED_LISTED} listed)."
    );
    for (d, name) in c.manifest.designs.iter().enumerate() {
        let mut ranked: Vec<(&Row, f64, &str)> = of_design(c, d)
            .filter_map(|r| r.max_rms().map(|(v, ch)| (r, v, ch)))
            .collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.run.cmp(&b.0.run)));
        let _ = writeln!(md, "\n### Design `{name}`\n");
        let _ = writeln!(
            md,
            "| rank | run | max RMS error (deg) | channel | pass |\n|---|---|---|---|---|"
        );
        for (i, (r, v, ch)) in ranked.iter().take(WORST_LISTED).enumerate() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {ch} | {} |",
                i + 1,
                r.run,
                sig(*v, 4),
                r.pass
            );
        }
        let mut failed: Vec<u64> = of_design(c, d).filter(|r| !r.pass).map(|r| r.run).collect();
        failed.sort_unstable();
        let listed: Vec<String> = failed
            .iter()
            .take(FAILED_LISTED)
            .map(u64::to_string)
            .collect();
        let more = failed.len().saturating_sub(FAILED_LISTED);
        let tail = if more > 0 {
            format!(" (and {more} more)")
        } else {
            String::new()
        };
        let list = if listed.is_empty() {
            "none".to_owned()
        } else {
            listed.join(", ")
        };
        let _ = writeln!(md, "\nFailed runs ({}): {list}{tail}", failed.len());
    }
}
