//! Controllers supplied by the caller: a design runs with one on its plant, dispersions and
//! metrics as `run_scenario_with` runs it; its dispersions are judged on those runs; the
//! manifest records it, and its results are rerun only with it.

use std::convert::Infallible;
use std::path::{Path, PathBuf};

use cascade_core::{
    BlockError, CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Reference, Vec3,
};
use rlv_campaign::table::{RunsLayout, RunsTable};
use rlv_campaign::{
    rerun, rerun_with, run_campaign, CampaignError, Controllers, Halt, Options, Prepared,
};
use rlv_sim::Built;

use crate::common::{folder, root};

/// Rate damping, u = −D w (N·m), blind to the observer's estimate.
#[derive(Debug, Clone, Copy)]
struct Damper(f64);

impl Controller for Damper {
    type State = u64;

    fn init(
        &self,
        _y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
    ) -> Result<u64, BlockError> {
        Ok(0)
    }

    fn step(
        &self,
        samples: &mut u64,
        y: &CascadeSample,
        _r: &Reference,
        _d: &DisturbanceEstimate,
        _dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        *samples += 1;
        Ok(ControlOutput {
            u: -self.0 * y.w,
            rate_command: Vec3::zeros(),
            rate_reference: Vec3::zeros(),
            rate_reference_dot: Vec3::zeros(),
            direct: None,
        })
    }
}

/// The damper for each run, its gain scaled by the run's nominal roll inertia.
fn damper(built: &Built) -> Result<Damper, Infallible> {
    Ok(Damper(2.0 * built.plant.vehicle().inertia[(0, 0)]))
}

/// The paper's design cut to 0.3 s and a copy of it named `own`, in `dir`, over `runs` runs of
/// an initial sideslip and the dispersions `more`.
fn campaign(dir: &Path, runs: u32, more: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron")).unwrap();
    std::fs::write(
        dir.join("paper.ron"),
        text.replace("duration_s: 40.0", "duration_s: 0.3"),
    )
    .unwrap();
    std::fs::write(
        dir.join("own.ron"),
        "Scenario(base: \"paper.ron\", name: \"own\")",
    )
    .unwrap();
    let text = format!(
        r#"Campaign(
    name: "supplied",
    scenarios: ["paper.ron", "own.ron"],
    runs: {runs},
    seed: 5,
    dispersions: [
        (name: "beta0", path: "initial.beta_deg", distribution: Uniform(low: 20.0, high: 35.0)),
        {more}
    ],
    requirements: [Completes(name: "completes")],
    retention: (series_every_s: 0.05, worst: 1, worst_by: "channels.*.rms_error_deg", failures: 1),
)"#
    );
    let path = dir.join("campaign.ron");
    std::fs::write(&path, text).unwrap();
    path
}

fn supplied() -> Controllers {
    Controllers::new().with("own", "rate damper, D = 2 I_xx", damper)
}

#[test]
fn a_supplied_design_runs_as_run_scenario_with_runs_it() {
    let dir = folder("supplied", "rows");
    let file = campaign(&dir, 6, "");
    let p = Prepared::load_with(&file, supplied()).unwrap();
    let out = dir.join("out");
    let options = Options {
        jobs: 2,
        ..Options::default()
    };
    let o = run_campaign(&p, "campaign.ron", &out, options, &mut |_| {}, &|| Halt::No).unwrap();
    assert_eq!(o.manifest.controllers, supplied().entries());
    let table =
        RunsTable::read_csv(&out.join("runs.csv"), &RunsLayout::of_campaign(&p, None)).unwrap();
    let rms = table.metric("channels.beta.rms_error_deg").unwrap();
    for run in 0..6 {
        let row = |d: usize| {
            table
                .rows
                .iter()
                .find(|r| r.run == run && r.design == d)
                .unwrap()
        };
        // The supplied design, by hand: its run's scenario, built, run with the damper.
        let s = p.scenario(1, &p.values(run)).unwrap();
        let built = s.build("own.ron", &dir).unwrap();
        let own = damper(&built).unwrap();
        let report = rlv_sim::run_scenario_with(&built, own, &mut (), &mut ());
        let by_hand = &report.summary.channels[1].rms_error_deg;
        assert_eq!(
            row(1).metrics[rms].map(f64::to_bits),
            by_hand.value().map(f64::to_bits)
        );
        // Not the scenario's own controller, which the first design runs on the same case.
        assert_ne!(row(0).metrics[rms], row(1).metrics[rms], "run {run}");
        assert_eq!(row(0).values, row(1).values);
    }
    // The command line supplies no controller: it refuses to rerun these results, naming them.
    let e = rerun(&out, 2, None, Some(&file)).unwrap_err().to_string();
    assert!(e.contains("own (rate damper, D = 2 I_xx)"), "{e}");
    assert!(e.contains("rerun_with"), "{e}");
    // Nor a different controller for the design.
    let other = Controllers::new().with("own", "rate damper, D = 3 I_xx", |b: &Built| {
        Ok::<_, Infallible>(Damper(3.0 * b.plant.vehicle().inertia[(0, 0)]))
    });
    let e = rerun_with(&out, 2, None, Some(&file), other).unwrap_err();
    assert!(e.to_string().contains("D = 3 I_xx"), "{e}");
    // With the same controller, the rerun is the row bit for bit.
    let again = rerun_with(&out, 2, Some("own"), Some(&file), supplied()).unwrap();
    assert_eq!(again.len(), 1);
    assert!(
        again[0].differences.is_empty(),
        "{:?}",
        again[0].differences
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Loads the campaign with `more` dispersions and the damper supplied; its error, as text.
fn refused(tag: &str, more: &str, controllers: Controllers) -> String {
    let dir = folder("supplied", tag);
    let out = Prepared::load_with(&campaign(&dir, 4, more), controllers);
    let _ = std::fs::remove_dir_all(&dir);
    match out {
        Ok(_) => panic!("{tag}: the campaign was accepted"),
        Err(e) => rlv_campaign::chain(&e as &CampaignError),
    }
}

#[test]
fn a_dispersion_the_supplied_controller_never_reads_is_refused() {
    // The scenario's controller section does not run in the supplied design.
    let gain = r#"(name: "l0", path: "controller.outer_surface.l0", distribution: Uniform(low: 0.9, high: 1.0)),"#;
    let e = refused("controller", gain, supplied());
    assert!(e.contains("dispersions[1].path"), "{e}");
    assert!(e.contains("design `own`'s controller section"), "{e}");
    assert!(e.contains("only"), "{e}");
    // Limited to the design that runs it, it is accepted.
    let dir = folder("supplied", "only");
    let only = gain.replace("),", ", only: [\"paper\"]),");
    Prepared::load_with(&campaign(&dir, 4, &only), supplied()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // The command filter is part of the scenario's controller: judged on the damper's runs,
    // its gain acts on nothing in the supplied design (on the scenario's controller it acts).
    let filter = r#"(name: "kappa", path: "filter.stage1.kappa", distribution: Uniform(low: 9.0, high: 11.0)),"#;
    let e = refused("filter", filter, supplied());
    assert!(e.contains("dispersions[1].path"), "{e}");
    assert!(e.contains("design `own`"), "{e}");
    assert!(e.contains("supplied by the caller"), "{e}");
    let dir = folder("supplied", "filter-own");
    Prepared::load(&campaign(&dir, 4, filter)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // A supply that cannot make the controller at an end of a dispersion.
    let never = Controllers::new().with("own", "x", |_: &Built| {
        Err::<Damper, _>("no gains for this vehicle")
    });
    let e = refused("never", "", never);
    assert!(e.contains("beta0"), "{e}");
    assert!(
        e.contains(
            "the controller supplied for the design could not be made: no gains for this vehicle"
        ),
        "{e}"
    );
    // A controller for a design the campaign does not have.
    let e = refused("unknown", "", Controllers::new().with("mine", "x", damper));
    assert!(
        e.contains("`mine`, which is not a design of this campaign (paper, own)"),
        "{e}"
    );
}

#[test]
fn a_run_whose_supplied_controller_cannot_be_made_is_an_invalid_row() {
    let dir = folder("supplied", "invalid");
    let file = campaign(&dir, 8, "");
    // Refused between 24° and 30° of initial sideslip; the ends of the distribution (20°, 35°)
    // are accepted, so the campaign runs.
    let picky = Controllers::new().with("own", "picky damper", |b: &Built| {
        let beta = b.scenario().initial.beta_deg.get();
        match (24.0..30.0).contains(&beta) {
            true => Err(format!("no gains for β₀ = {beta}°")),
            false => Ok(Damper(1.0e6)),
        }
    });
    let p = Prepared::load_with(&file, picky).unwrap();
    let out = dir.join("out");
    run_campaign(
        &p,
        "campaign.ron",
        &out,
        Options::default(),
        &mut |_| {},
        &|| Halt::No,
    )
    .unwrap();
    let table =
        RunsTable::read_csv(&out.join("runs.csv"), &RunsLayout::of_campaign(&p, None)).unwrap();
    let mut invalid = 0;
    for row in table.rows.iter().filter(|r| r.design == 1) {
        let picked = (24.0..30.0).contains(&row.values[0]);
        assert_eq!(
            row.stop_kind.as_deref() == Some("invalid"),
            picked,
            "{row:?}"
        );
        if picked {
            invalid += 1;
            let m = row.stop_message.as_deref().unwrap();
            assert!(
                m.contains("design `own` could not be made: no gains for β₀"),
                "{m}"
            );
        }
    }
    // The seed puts some runs in the refused range and some outside it.
    assert!(0 < invalid && invalid < 8, "{invalid}");
    // Rerun, an invalid row is the same invalid row, with no trajectory.
    let picked = table
        .rows
        .iter()
        .find(|r| r.design == 1 && r.stop_kind.as_deref() == Some("invalid"))
        .unwrap()
        .run;
    let picky = Controllers::new().with("own", "picky damper", |b: &Built| {
        let beta = b.scenario().initial.beta_deg.get();
        match (24.0..30.0).contains(&beta) {
            true => Err(format!("no gains for β₀ = {beta}°")),
            false => Ok(Damper(1.0e6)),
        }
    });
    let again = rerun_with(&out, picked, Some("own"), Some(&file), picky.clone()).unwrap();
    assert!(
        again[0].differences.is_empty(),
        "{:?}",
        again[0].differences
    );
    assert!(!out.join(&again[0].trajectory).exists());
    // A campaign with a supplied design runs whole: its shards could not be merged.
    let shard = Options {
        shard: Some("1/2".parse().unwrap()),
        ..Options::default()
    };
    let p = Prepared::load_with(&file, picky).unwrap();
    let e = run_campaign(
        &p,
        "campaign.ron",
        &dir.join("shards"),
        shard,
        &mut |_| {},
        &|| Halt::No,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("(own) runs whole, not as a shard"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
