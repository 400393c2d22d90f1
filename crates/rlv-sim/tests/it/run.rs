//! The run of a built scenario: stepping gives the bits of the whole run, the samples off each
//! aerodynamic table's grid are counted into the summary, and a summary written before the
//! domain was reported still reads.

use rlv_scenario::domain::{DomainPolicy, GridAxis};
use rlv_scenario::Scenario;
use rlv_sim::run_scenario;

use crate::common::scenarios;

const LOG: &str = "log_every: 10,";

/// paper.ron with each `(from, to)` replaced once (every `from` must be there), built.
fn build(edits: &[(&str, &str)]) -> rlv_scenario::Built {
    let mut t = std::fs::read_to_string(scenarios().join("paper.ron")).unwrap();
    for (from, to) in edits {
        assert!(t.contains(from), "paper.ron has no `{from}`");
        t = t.replacen(from, to, 1);
    }
    let s = Scenario::from_ron("x.ron", &t).unwrap();
    s.build("x.ron", &scenarios()).unwrap()
}

/// A built scenario steps one sample at a time on the engine, and stepping gives the same bits
/// as the whole run.
#[test]
fn a_built_scenario_steps_like_it_runs() {
    let path = scenarios().join("paper.ron");
    let mut s = Scenario::load(&path).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(0.2).unwrap();
    let b = s.build("paper.ron", &scenarios()).unwrap();
    let whole = run_scenario(&b, &mut ());
    assert!(whole.stop.is_none());
    let mut sim = b.simulation().unwrap();
    assert_eq!(sim.run_until(0.1, &mut ()), cascade_sim::Status::Running);
    while sim.step() == cascade_sim::Status::Running {}
    assert_eq!(sim.sample_index(), 200);
    let bits = |x: &rlv_dynamics::State| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(sim.state()), bits(&whole.final_state));
}

/// The run counts the samples off each table's grid: none for the paper's scenario; for a start
/// above the α grid (accepted under `Clamp`), every table's α axis from t = 0, and nothing on
/// the Mach or deflection axes; nothing counted, and no grid, for the polynomials.
#[test]
fn samples_off_the_grid_are_counted_per_table_and_axis() {
    const SHORT: (&str, &str) = ("duration_s: 40.0", "duration_s: 0.05");
    let run = |edits: &[(&str, &str)]| {
        let b = build(edits);
        run_scenario(&b, &mut ()).summary
    };
    let paper = run(&[SHORT]);
    assert!(paper.completed);
    assert_eq!(paper.domain.policy, DomainPolicy::Refuse);
    assert!(paper.domain.gridded);
    assert_eq!(paper.domain.out_of_grid, vec![]);

    let high = run(&[
        SHORT,
        ("alpha_deg: 5.62", "alpha_deg: 14.0"),
        (LOG, "log_every: 10, domain: Clamp,"),
    ]);
    assert_eq!(high.domain.policy, DomainPolicy::Clamp);
    let entries = &high.domain.out_of_grid;
    assert_eq!(entries.len(), 21, "{entries:#?}");
    for e in entries {
        assert_eq!(e.axis, GridAxis::Alpha, "{e:?}");
        assert_eq!(e.first_t_s, 0.0, "{e:?}");
        assert!(e.samples >= 1 && e.samples <= high.samples, "{e:?}");
        assert_eq!(e.samples, entries[0].samples, "{e:?}");
    }
    assert_eq!(entries[0].table, "CL_alpha");
    let json = serde_json::to_value(&high).unwrap();
    assert_eq!(json["domain"]["policy"], "Clamp");
    assert_eq!(json["domain"]["out_of_grid"][0]["axis"], "alpha");
    assert_eq!(json["domain"]["out_of_grid"][0]["first_t_s"], 0.0);

    let poly = run(&[
        SHORT,
        ("alpha_deg: 5.62", "alpha_deg: 14.0"),
        (LOG, "log_every: 10, aero: WingedConePolynomials,"),
    ]);
    assert!(!poly.domain.gridded && poly.domain.out_of_grid.is_empty());
}

/// A summary written before the domain was reported still reads, with an empty report.
#[test]
fn older_summaries_read_without_a_domain() {
    let b = build(&[("duration_s: 40.0", "duration_s: 0.01")]);
    let summary = run_scenario(&b, &mut ()).summary;
    let mut json = serde_json::to_value(&summary).unwrap();
    json.as_object_mut().unwrap().remove("domain");
    let back: rlv_sim::summary::Summary = serde_json::from_value(json).unwrap();
    assert_eq!(back.domain, rlv_scenario::domain::DomainReport::default());
}
