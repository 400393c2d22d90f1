//! The figures of `docs/figures/`: the paper's Figs. 1–8 from `paper.ron` (and the SMC for
//! Fig. 2) and the gain-study figure, drawn from the runs' logs.

use std::path::Path;

use anyhow::Result;

use super::report::ms;
use super::runs::{Run, Runs, FULL_RATE_S};
use crate::svg::{render, Panel, Series};

/// Every figure written, by file stem (`docs/figures/<stem>.svg`), in report order.
pub const FIGURES: [&str; 9] = [
    "fig1-attitude",
    "fig2-tracking-error",
    "fig3-rates",
    "fig4-d-omega",
    "fig5-d-w",
    "fig6-moments",
    "fig7-eta",
    "fig8-eta-dot",
    "gain-study",
];

/// Figures also written as PNG (shown in the README).
const README_PNG: [&str; 2] = ["fig1-attitude", "fig2-tracking-error"];

/// Fig. 2's y-range is set by the data from this time on, s (the start-up transient is clipped).
pub const TRACKING_ERROR_RANGE_FROM_S: f64 = 2.0;

/// Figs. 4 and 5's y-range is set by the data from this time on, s.
const DISTURBANCE_RANGE_FROM_S: f64 = 1.0;

/// The attitude-observer variants of the gain-study figure: scenario, label, colour. Drawn in
/// this order, so the implicit (smallest) trace stays visible on top.
pub const GAIN_STUDY: [(&str, &str, &str); 4] = [
    ("attitude-explicit", "explicit (published)", "#d62728"),
    ("attitude-smoothed", "explicit + smoothing", "#9467bd"),
    ("attitude-alpha-sized", "explicit, α_Ω = d̄_Ω", "#2ca02c"),
    ("paper", "implicit (paper.ron)", "#1f77b4"),
];

/// Writes every figure of [`FIGURES`] to `docs/figures/`.
pub fn write(root: &Path, runs: &Runs) -> Result<()> {
    let dir = root.join("docs/figures");
    std::fs::create_dir_all(&dir)?;
    let p = runs.get("paper")?;
    let smc = runs.get("paper-smc")?;
    let t = p.logged.col("t_s");
    let every = format!("every {} ms", ms(p.log_interval()));
    let three = |names: [&str; 3],
                 cmd: Option<[&str; 3]>,
                 labels: [&str; 3],
                 scale: fn(f64) -> f64,
                 from: Option<f64>|
     -> Vec<Panel<'_>> {
        (0..3)
            .map(|i| {
                let mut series = vec![Series {
                    label: "measured",
                    color: "#1f77b4",
                    dashed: false,
                    x: t,
                    y: p.logged.col(names[i]).iter().map(|v| scale(*v)).collect(),
                }];
                if let Some(c) = cmd {
                    series.push(Series {
                        label: if c[0].starts_with("d_") {
                            "estimate"
                        } else {
                            "command"
                        },
                        color: "#d62728",
                        dashed: true,
                        x: t,
                        y: p.logged.col(c[i]).iter().map(|v| scale(*v)).collect(),
                    });
                }
                Panel {
                    ylabel: labels[i].into(),
                    series,
                    range_from_x: from,
                }
            })
            .collect()
    };
    let deg = |v: f64| v.to_degrees();
    let id = |v: f64| v;
    // SVG for the docs; PNG as well for the two figures the README shows.
    let write = |name: &str, svg: String| -> Result<()> {
        anyhow::ensure!(
            FIGURES.contains(&name),
            "figure `{name}` is missing from FIGURES"
        );
        std::fs::write(dir.join(format!("{name}.svg")), &svg)?;
        if README_PNG.contains(&name) {
            crate::svg::to_png(&svg, &dir.join(format!("{name}.png")))?;
        }
        Ok(())
    };
    write(
        "fig1-attitude",
        render(
            "Fig. 1 — attitude tracking (proposed design)",
            "t (s)",
            &three(
                ["alpha_rad", "beta_rad", "mu_rad"],
                Some(["alpha_cmd_rad", "beta_cmd_rad", "mu_cmd_rad"]),
                ["α (deg)", "β (deg)", "μ (deg)"],
                deg,
                None,
            ),
        ),
    )?;
    let errs: Vec<Panel<'_>> = (0..3)
        .map(|i| {
            let (m, c) = (
                ["alpha_rad", "beta_rad", "mu_rad"][i],
                ["alpha_cmd_rad", "beta_cmd_rad", "mu_cmd_rad"][i],
            );
            let e = |r: &Run| {
                r.logged
                    .col(m)
                    .iter()
                    .zip(r.logged.col(c))
                    .map(|(a, b)| (a - b).to_degrees())
                    .collect::<Vec<_>>()
            };
            Panel {
                ylabel: ["α error (deg)", "β error (deg)", "μ error (deg)"][i].into(),
                series: vec![
                    Series {
                        label: "proposed",
                        color: "#1f77b4",
                        dashed: false,
                        x: t,
                        y: e(p),
                    },
                    Series {
                        label: "conventional SMC",
                        color: "#ff7f0e",
                        dashed: true,
                        x: smc.logged.col("t_s"),
                        y: e(smc),
                    },
                ],
                range_from_x: Some(TRACKING_ERROR_RANGE_FROM_S),
            }
        })
        .collect();
    write(
        "fig2-tracking-error",
        render(
            "Fig. 2 — tracking errors: proposed vs conventional SMC",
            "t (s)",
            &errs,
        ),
    )?;
    let mut rates = three(
        ["p_radps", "q_radps", "r_radps"],
        None,
        ["p (deg/s)", "q (deg/s)", "r (deg/s)"],
        deg,
        None,
    );
    for (i, panel) in rates.iter_mut().enumerate() {
        panel.series.push(Series {
            label: "rate command (filter output)",
            color: "#2ca02c",
            dashed: true,
            x: t,
            y: p.logged
                .deg(["p_cmd_radps", "q_cmd_radps", "r_cmd_radps"][i]),
        });
    }
    write(
        "fig3-rates",
        render("Fig. 3 — angular rates", "t (s)", &rates),
    )?;
    let dist = |truth: [&'static str; 3], est: [&'static str; 3], unit: &str| -> Vec<Panel<'_>> {
        (0..3)
            .map(|i| Panel {
                ylabel: format!("component {} ({unit})", i + 1),
                series: vec![
                    Series {
                        label: "experienced by the plant",
                        color: "#1f77b4",
                        dashed: false,
                        x: t,
                        y: p.logged.col(truth[i]).to_vec(),
                    },
                    Series {
                        label: "estimate",
                        color: "#d62728",
                        dashed: true,
                        x: t,
                        y: p.logged.col(est[i]).to_vec(),
                    },
                ],
                range_from_x: Some(DISTURBANCE_RANGE_FROM_S),
            })
            .collect()
    };
    write(
        "fig4-d-omega",
        render(
            &format!("Fig. 4 — uncertainty d_Ω and its estimate ({every})"),
            "t (s)",
            &dist(
                ["d_omega1", "d_omega2", "d_omega3"],
                ["d_omega_hat1", "d_omega_hat2", "d_omega_hat3"],
                "rad/s",
            ),
        ),
    )?;
    write(
        "fig5-d-w",
        render(
            &format!("Fig. 5 — disturbance d_w and its estimate ({every})"),
            "t (s)",
            &dist(
                ["d_w1", "d_w2", "d_w3"],
                ["d_w_hat1", "d_w_hat2", "d_w_hat3"],
                "rad/s²",
            ),
        ),
    )?;
    write(
        "fig6-moments",
        render(
            "Fig. 6 — commanded moments",
            "t (s)",
            &three(
                [
                    "roll_moment_cmd_nm",
                    "pitch_moment_cmd_nm",
                    "yaw_moment_cmd_nm",
                ],
                None,
                ["L̄ (N·m)", "M̄ (N·m)", "N̄ (N·m)"],
                id,
                None,
            ),
        ),
    )?;
    write(
        "fig7-eta",
        render(
            "Fig. 7 — elastic coordinates",
            "t (s)",
            &three(["eta1", "eta2", "eta3"], None, ["η₁", "η₂", "η₃"], id, None),
        ),
    )?;
    write(
        "fig8-eta-dot",
        render(
            "Fig. 8 — elastic coordinate rates",
            "t (s)",
            &three(
                ["eta1_dot", "eta2_dot", "eta3_dot"],
                None,
                ["η̇₁ (1/s)", "η̇₂ (1/s)", "η̇₃ (1/s)"],
                id,
                None,
            ),
        ),
    )?;
    gain_study_figure(runs, &dir)
}

/// The attitude-observer variants over the first [`FULL_RATE_S`] seconds of their runs, at
/// every sample (a decimated log would alias the period-2 chatter into a constant offset;
/// paper notes, item 25).
fn gain_study_figure(runs: &Runs, dir: &Path) -> Result<()> {
    let data: Vec<(&str, &str, &Run)> = GAIN_STUDY
        .iter()
        .map(|(name, label, color)| Ok((*label, *color, runs.get(name)?)))
        .collect::<Result<_>>()?;
    let panel = |ylabel: &str, column: &str| Panel {
        ylabel: ylabel.into(),
        series: data
            .iter()
            .map(|(label, color, r)| Series {
                label,
                color,
                dashed: false,
                x: r.full_rate.col("t_s"),
                y: r.full_rate.col(column).to_vec(),
            })
            .collect(),
        range_from_x: None,
    };
    let panels = [
        panel("N̄ command (N·m)", "yaw_moment_cmd_nm"),
        panel("d̂_Ω,3 (rad/s)", "d_omega_hat3"),
    ];
    let title = format!(
        "Gain study — attitude observer discretization (first {} s, every sample)",
        super::report::plain(FULL_RATE_S, 3)
    );
    std::fs::write(dir.join("gain-study.svg"), render(&title, "t (s)", &panels))?;
    Ok(())
}
