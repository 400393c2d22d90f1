//! The values of the figures' captions, and each scenario's documented deviations.

use rlv_dynamics::idx;
use serde::Serialize;

use super::format::{largest, ms, plain, secs};
use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::figures::{Sources, TRACKING_ERROR_RANGE_FROM_S};
use crate::runs::Run;

#[derive(Debug, Default, Serialize)]
pub(super) struct Figures {
    tracking_error_range_from: String,
    beta0_deg: String,
    /// How Figs. 1–8 and the deflections were sampled and drawn.
    figure_sampling: String,
    /// The limit cycle of `paper.ron` against the Nyquist frequency of its decimated log.
    limit_cycle_vs_log: String,
}

/// The values of the figures' captions.
pub(super) fn figures(runs: &Runs) -> Result<Figures, ReproduceError> {
    let paper = &runs[Case::Paper];
    let sources = Sources::of(runs)?;
    Ok(Figures {
        tracking_error_range_from: secs(TRACKING_ERROR_RANGE_FROM_S),
        beta0_deg: plain(paper.built.x0[idx::BETA].to_degrees(), 2),
        figure_sampling: sources.sampling,
        limit_cycle_vs_log: limit_cycle_vs_log(paper),
    })
}

/// "The loop's limit cycle (65 Hz, …) is faster than the Nyquist frequency of the 10 ms log
/// (50 Hz), which would draw it as a false 35 Hz wave", or what holds instead.
fn limit_cycle_vs_log(paper: &Run) -> String {
    let log = paper.log_interval();
    let (rate, nyquist) = (1.0 / log, 0.5 / log);
    let f = largest(
        paper
            .summary
            .channels
            .iter()
            .filter_map(|c| c.residual_frequency_hz.value()),
    );
    let log_words = format!(
        "the Nyquist frequency of the {} ms log ({} Hz)",
        ms(log),
        plain(nyquist, 1)
    );
    if !f.is_finite() {
        return format!(
            "`{}` has no measured limit cycle to compare with {log_words}",
            paper.file
        );
    }
    let cycle = format!(
        "The limit cycle of `{}` (the largest residual frequency of its channels, {} Hz)",
        paper.file,
        plain(f, 1)
    );
    if f > nyquist {
        let alias = (f - rate * (f / rate).round()).abs();
        format!(
            "{cycle} is faster than {log_words}, which would draw it as a false {} Hz wave",
            plain(alias, 1)
        )
    } else {
        format!("{cycle} is below {log_words}; the log resolves it, and the figures show its extent per column")
    }
}

/// Each scenario's description and deviations, quoted.
pub(super) fn deviations(runs: &Runs) -> String {
    runs.iter()
        .map(|r| {
            let name = &r.scenario.name;
            let mut block = format!("**`{}`** ({name}): {}\n\n", r.file, r.scenario.description);
            for d in &r.scenario.deviations {
                block.push_str(&format!("- {d}\n"));
            }
            block
        })
        .collect::<Vec<_>>()
        .join("\n")
}
