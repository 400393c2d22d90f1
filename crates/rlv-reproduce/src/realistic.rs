//! The loop as it would fly: the scenarios of `scenarios/realistic/` side by side with their
//! ideal counterparts, the sample-time study, the baselines at no more effort and the
//! surface-mode study.
//!
//! The sample-time study ([`sample_time`]) runs each design on its scenario with the paper's
//! ideal loop (exact sensors, no delay, no actuator dynamics: sampling is the only change) at
//! every sample time, the plant integrated with RK4 at the sample time up to
//! [`PLANT_STEP_S`] and at that fixed step beyond (`plant_substeps` = h / 1 ms). A design whose
//! gains depend on the sample time (the designed SMC's boundary layer) is designed again at
//! each; where its design has no solution the point says so. Each point ends by its
//! [`Outcome`]: the tracking metrics, or the time the run left the model's domain.

pub mod before;
mod effort;
mod figures;
mod sample_time;
mod surfaces;

use rlv_scenario::{DevicesSpec, ScenarioError};
use rlv_sim::summary::Summary;
use rlv_sim::{run_scenario, Scenario};

pub use effort::EqualEffort;
pub use figures::write_figures;
#[cfg(test)]
pub use figures::FIGURES;
pub use sample_time::{Point, PLANT_STEP_S};
pub use surfaces::ScaledPoint;

use crate::cases::{Case, Runs};
use crate::error::ReproduceError;
use crate::progress::{Progress, StudyKind};
use crate::report::{ms, plain};
use crate::runs::Run;

/// How a variant of a scenario ended: it ran, or its design was refused (a gain that has no
/// solution at this sample time or scale).
pub enum Outcome {
    /// It was built and ran (to its end or to a stop): its summary.
    Ran(Box<Summary>),
    /// It could not be built.
    Refused(Box<ScenarioError>),
}

impl Outcome {
    /// The summary of a run that was built.
    pub fn summary(&self) -> Option<&Summary> {
        match self {
            Outcome::Ran(s) => Some(s),
            Outcome::Refused(_) => None,
        }
    }

    /// The summary of a run that was built, owned.
    pub fn into_summary(self) -> Option<Summary> {
        match self {
            Outcome::Ran(s) => Some(*s),
            Outcome::Refused(_) => None,
        }
    }
}

/// `s`, a variant of `run`'s scenario, built from `run`'s file and folder and run.
fn run_variant(run: &Run, s: &Scenario) -> Outcome {
    match s.build(&run.file, &run.folder) {
        Ok(built) => Outcome::Ran(Box::new(run_scenario(&built, &mut ()).summary)),
        Err(e) => Outcome::Refused(Box::new(e)),
    }
}

/// Why a design was refused, in a few words: for a gain its controller refused, what the
/// requirement says to do (the advice after its colon: "lower the bandwidth or the sample
/// time"); otherwise the innermost cause.
fn refusal(e: &ScenarioError) -> String {
    if let ScenarioError::Controller {
        source: st_control::ControlError::Gain { requirement, .. },
        ..
    } = e
    {
        return requirement
            .rsplit_once(": ")
            .map_or(*requirement, |(_, advice)| advice)
            .to_owned();
    }
    let mut cause: &dyn std::error::Error = e;
    while let Some(inner) = cause.source() {
        cause = inner;
    }
    cause.to_string()
}

/// A study: each design of `designs` (label and scenario) run again with each of `values`
/// applied by `vary`, a point (`point` of the value and its outcome) per value, reported to
/// `progress` design by design.
fn sweep<V: Copy, P>(
    runs: &Runs,
    designs: &[(&'static str, Case)],
    values: impl Fn() -> Vec<V>,
    vary: impl Fn(&Run, V) -> Result<Scenario, ReproduceError>,
    point: impl Fn(V, Outcome) -> P,
    study: StudyKind,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Vec<Study<P>>, ReproduceError> {
    designs
        .iter()
        .map(|&(label, case)| {
            let run = &runs[case];
            let points = values()
                .into_iter()
                .map(|v| Ok(point(v, run_variant(run, &vary(run, v)?))))
                .collect::<Result<Vec<_>, ReproduceError>>()?;
            progress(Progress::Study {
                study,
                scenario: case,
                points: points.len(),
            });
            Ok(Study {
                label,
                scenario: case,
                points,
            })
        })
        .collect()
}

/// Whether a run holds the case: it completes and every channel settles in its band.
pub fn holds(s: &Summary) -> bool {
    s.completed && s.channels.iter().all(|c| c.settle_time_s.value().is_some())
}

/// The study of one design: one point per sample time ([`Point`]) or per scale
/// ([`ScaledPoint`]).
pub struct Study<P = Point> {
    /// Its label.
    pub label: &'static str,
    /// Its scenario.
    pub scenario: Case,
    /// One point per sample time or scale.
    pub points: Vec<P>,
}

/// The largest RMS tracking error over α, β, μ, deg, of a completed run.
pub fn worst_rms_deg(s: &Summary) -> Option<f64> {
    if !s.completed {
        return None;
    }
    s.channels
        .iter()
        .map(|c| c.rms_error_deg.value())
        .try_fold(0.0f64, |m, v| v.map(|v| m.max(v)))
}

/// An outcome in words: why the design could not be built, `completed(summary, worst RMS
/// error)` for a completed run, or when the run stopped.
fn outcome_words(outcome: &Outcome, completed: impl Fn(&Summary, f64) -> String) -> String {
    match outcome {
        Outcome::Refused(e) => format!("not designable ({})", refusal(e)),
        Outcome::Ran(s) => match (worst_rms_deg(s), &s.stop) {
            (Some(e), _) => completed(s, e),
            (None, Some(stop)) => format!("left at {} s", plain(stop.t_s, 2)),
            (None, None) => "no metrics".to_owned(),
        },
    }
}

/// The control activity of a run: the largest `variation_rate_after_1s_nmps` over the three
/// moments, N·m/s (∞ for a run that did not complete).
pub fn activity(s: &Summary) -> f64 {
    if !s.completed {
        return f64::INFINITY;
    }
    s.moments
        .iter()
        .map(|m| {
            m.variation_rate_after_1s_nmps
                .value()
                .unwrap_or(f64::INFINITY)
        })
        .fold(0.0, f64::max)
}

/// The RMS errors α / β / μ of a completed run, deg, or when it stopped.
fn rms_text(s: &Summary) -> String {
    match worst_rms_deg(s) {
        Some(_) => s
            .channels
            .iter()
            .map(|c| format!("{:.3}", c.rms_error_deg))
            .collect::<Vec<_>>()
            .join(" / "),
        None => format!(
            "stopped at {} s",
            plain(s.stop.as_ref().map_or(s.simulated_time_s, |x| x.t_s), 2)
        ),
    }
}

/// [`activity`] in a table cell ("—" for a run that did not complete).
fn activity_text(s: &Summary) -> String {
    let a = activity(s);
    if a.is_finite() {
        format!("{a:.2e}")
    } else {
        "—".to_owned()
    }
}

/// The ideal run a realistic scenario is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ideal {
    /// Another scenario's run.
    Run(Case),
    /// The same scenario run again without its devices.
    WithoutDevices,
    /// None: the ideal loop is chaotic (a last-bit change decides whether it holds), so no
    /// single run stands for it.
    Chaotic,
}

/// The realistic scenarios and the ideal run each is compared with.
pub const REALISTIC: [(Case, Ideal); 7] = [
    (Case::RealisticProposed, Ideal::Run(Case::Paper)),
    (Case::RealisticSmc, Ideal::Run(Case::PaperSmc)),
    (Case::RealisticSmcDesigned, Ideal::WithoutDevices),
    (Case::RealisticNdi, Ideal::WithoutDevices),
    (Case::RealisticSurfaces, Ideal::Chaotic),
    (Case::RealisticSurfacesSmcDesigned, Ideal::WithoutDevices),
    (Case::RealisticSurfacesNdi, Ideal::WithoutDevices),
];

/// The largest share of samples with a surface's actuator at its rate limit (0 without any).
fn largest_rate_limited(s: &Summary) -> f64 {
    s.saturation
        .fraction_rate_limited
        .iter()
        .filter_map(|f| f.value())
        .fold(0.0, f64::max)
}

/// One row of the realistic comparison: the realistic run beside its ideal counterpart.
pub fn realistic_row(real: &Summary, ideal: Option<&Summary>, name: &str) -> String {
    let none = || "—".to_owned();
    let rate_limited = largest_rate_limited(real);
    format!(
        "| `{name}` | {} | {} | {} | {} | {:.0} % | {:.1} % |",
        ideal.map_or_else(none, rms_text),
        rms_text(real),
        ideal.map_or_else(none, activity_text),
        activity_text(real),
        real.saturation.fraction_any.value().unwrap_or(f64::NAN) * 100.0,
        rate_limited * 100.0,
    )
}

/// What this section runs besides the scenarios: the studies and the equal-effort tuning.
pub struct Section {
    /// One study per design of the sample-time study.
    pub studies: Vec<Study>,
    /// One per baseline of the equal-effort tuning.
    pub efforts: Vec<EqualEffort>,
    /// The realistic scenarios compared with themselves without devices, run so.
    pub ideal: Vec<(Case, Summary)>,
    /// The surface-mode study: one per design.
    pub surfaces: Vec<Study<ScaledPoint>>,
    /// The realistic scenarios' summaries before the sensing stage ([`before`]).
    pub before: Vec<(Case, Summary)>,
}

impl Section {
    /// The run of `case` without its devices.
    pub fn ideal_of(&self, case: Case) -> Result<&Summary, ReproduceError> {
        self.ideal
            .iter()
            .find(|(c, _)| *c == case)
            .map(|(_, s)| s)
            .ok_or(ReproduceError::NoIdealRun { name: case.name() })
    }
}

/// Runs the studies and the tuning, telling `progress` of each design done; reads the earlier
/// realistic summaries of the checkout at `root` ([`before::load`]).
pub fn run(
    runs: &Runs,
    root: &std::path::Path,
    progress: &mut dyn FnMut(Progress<'_>),
) -> Result<Section, ReproduceError> {
    let studies = sample_time::study(runs, progress)?;
    let target = effort::target(runs);
    if !target.is_finite() {
        return Err(ReproduceError::NoActivity {
            name: effort::TARGET.name(),
        });
    }
    let efforts = effort::equal_effort(runs, target, progress)?;
    let ideal = REALISTIC
        .iter()
        .filter(|(_, ideal)| *ideal == Ideal::WithoutDevices)
        .map(|&(case, _)| Ok((case, without_devices(&runs[case])?)))
        .collect::<Result<Vec<_>, ReproduceError>>()?;
    let surfaces = surfaces::study(runs, progress)?;
    Ok(Section {
        studies,
        efforts,
        ideal,
        surfaces,
        before: before::load(root)?,
    })
}

/// `run`'s scenario run again without its devices.
fn without_devices(run: &Run) -> Result<Summary, ReproduceError> {
    let mut s = run.scenario.clone();
    s.devices = DevicesSpec::default();
    match run_variant(run, &s) {
        Outcome::Ran(summary) => Ok(*summary),
        Outcome::Refused(source) => Err(ReproduceError::Variant {
            file: run.file.clone(),
            study: "ideal-loop comparison",
            variant: format!("{} without its devices", s.name),
            source,
        }),
    }
}

/// The report's values of this section.
#[derive(Debug, Default, serde::Serialize)]
pub struct Values {
    realistic_rows: String,
    before_rows: String,
    before_dir: String,
    sample_time_rows: String,
    sample_time_holding: String,
    study_h_min: String,
    study_h_max: String,
    plant_step: String,
    effort_rows: String,
    effort_scales: String,
    effort_binding: String,
    surface_rows: String,
    surface_holding: String,
    surface_scales: String,
}

/// The values for these runs and this study.
pub fn values(runs: &Runs, section: &Section) -> Result<Values, ReproduceError> {
    let studies = &section.studies;
    let listed = |scales: &mut dyn Iterator<Item = f64>| {
        scales.map(|k| plain(k, 3)).collect::<Vec<_>>().join(", ")
    };
    Ok(Values {
        realistic_rows: realistic_rows(runs, section)?,
        before_rows: before::rows(runs, &section.before),
        before_dir: before::BEFORE_DIR.to_owned(),
        sample_time_rows: sample_time::table(studies),
        sample_time_holding: sample_time::holding(studies),
        study_h_min: ms(sample_time::SAMPLE_TIMES_S[0]),
        study_h_max: ms(sample_time::SAMPLE_TIMES_S[sample_time::SAMPLE_TIMES_S.len() - 1]),
        plant_step: ms(PLANT_STEP_S),
        effort_rows: effort::table(runs, section),
        effort_binding: effort::binding(runs, section),
        effort_scales: listed(&mut effort::effort_scales()),
        surface_rows: surfaces::table(&section.surfaces),
        surface_holding: surfaces::holding(&section.surfaces),
        surface_scales: listed(&mut surfaces::surface_scales()),
    })
}

/// The rows of the realistic comparison, one per scenario of [`REALISTIC`].
fn realistic_rows(runs: &Runs, section: &Section) -> Result<String, ReproduceError> {
    let rows = REALISTIC
        .iter()
        .map(|&(real, ideal)| {
            let ideal = match ideal {
                Ideal::Run(case) => Some(&runs[case].summary),
                Ideal::WithoutDevices => Some(section.ideal_of(real)?),
                Ideal::Chaotic => None,
            };
            Ok(realistic_row(&runs[real].summary, ideal, real.name()))
        })
        .collect::<Result<Vec<_>, ReproduceError>>()?;
    Ok(rows.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A refused gain is told by its requirement's advice, as the study's table shows it;
    /// another refusal by its innermost cause.
    #[test]
    fn a_refused_gain_reads_as_its_advice() {
        let e = ScenarioError::Controller {
            file: "x.ron".into(),
            source: st_control::ControlError::Gain {
                name: "K·h (bandwidth × sample_time)".into(),
                value: 1.5,
                requirement: "must be below layer_margin: lower the bandwidth or the sample time",
            },
        };
        let words = outcome_words(&Outcome::Refused(Box::new(e)), |_, _| String::new());
        assert_eq!(
            words,
            "not designable (lower the bandwidth or the sample time)"
        );
        let e = ScenarioError::Io {
            file: "x.ron".into(),
            source: std::io::Error::other("no such design"),
        };
        assert_eq!(refusal(&e), "no such design");
    }
}
