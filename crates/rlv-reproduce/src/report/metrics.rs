//! The metrics table: every run's summary in one row.

use rlv_sim::summary::Summary;
use serde::Serialize;

use super::format::{by_value, completion, joined, sci, secs};
use crate::cases::{Case, Runs};

#[derive(Debug, Default, Serialize)]
pub(super) struct Metrics {
    settle_band_deg: String,
    estimate_from: String,
    metrics_rows: String,
}

/// The settling band, the estimate window and one row per run.
pub(super) fn metrics(runs: &Runs) -> Metrics {
    let paper = &runs[Case::Paper];
    Metrics {
        settle_band_deg: format!("{}", paper.summary.settle_band_deg),
        estimate_from: by_value(runs, |r| secs(r.scenario.metrics.estimate_from_s())),
        metrics_rows: runs
            .iter()
            .map(|r| metrics_row(&r.scenario.name, &r.summary))
            .collect::<Vec<_>>()
            .join("\n"),
    }
}

/// One run's row of the metrics table. A run that stopped early shows how and when, not the
/// peaks it reached on its way out (they grow with the time it stops: a last-bit change of the
/// inputs moves them by orders of magnitude).
fn metrics_row(name: &str, m: &Summary) -> String {
    let peaks = |cells: String| {
        if m.completed {
            cells
        } else {
            ["—"; 3].join(" / ")
        }
    };
    format!(
        "| `{name}` | {} | {} | {} | {} | {:.3} | {:.4} | {} | {} | {} | {:.0} % |",
        completion(m),
        joined(&m.channels, |c| format!("{:.2}", c.settle_time_s)),
        joined(&m.channels, |c| format!("{:.4}", c.rms_error_deg)),
        joined(&m.channels, |c| match c.residual_amplitude_deg.value() {
            Some(_) => format!(
                "{:.1e} @ {:.0}",
                c.residual_amplitude_deg, c.residual_frequency_hz
            ),
            None => "—".to_owned(),
        }),
        m.d_omega_estimate.relative,
        m.d_w_estimate.relative,
        peaks(joined(&m.moments, |x| sci(&x.peak_nm))),
        joined(&m.moments, |x| sci(&x.variation_rate_after_1s_nmps)),
        peaks(joined(&m.elastic, |e| format!("{:.3}", e.peak))),
        m.saturation.fraction_any.map(|f| 100.0 * f),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run that stopped before the estimate window prints "—" for what it did not measure,
    /// never 0.
    #[test]
    fn a_stopped_run_prints_no_zero_for_missing_metrics() {
        let stop = cascade_sim::Stop::<std::io::Error> {
            t: 0.0,
            k: 0,
            stage: cascade_sim::Stage::Recording,
            reason: cascade_sim::StopReason::Requested,
        };
        let mut metrics = rlv_sim::metrics::RlvMetrics::new(40_000, 1e-3, 1e-3, 1.0);
        cascade_sim::Probe::<rlv_dynamics::State, rlv_dynamics::RlvInput>::finish(
            &mut metrics,
            0,
            Some(&stop),
        );
        let m = metrics.summary("stopped");
        let row = metrics_row("stopped", &m);
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // The d̂_Ω and d̂_w columns, then the moment peaks and variations.
        for (i, cell) in cells.iter().enumerate().skip(6).take(4) {
            assert!(cell.split(" / ").all(|c| c == "—"), "column {i}: {row}");
        }
        assert_eq!(cells[cells.len() - 2], "— %", "saturation: {row}");
    }
}
