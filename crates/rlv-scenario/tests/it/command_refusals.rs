//! Command profiles refused or noted: each refusal of steps, tables and table files names the
//! field (and for a file its line and column) and the fix; bank values are wrapped with a note.

use crate::common::*;
use rlv_scenario::{CommandProblem, InvalidScenario, LineProblem, Scenario, ScenarioError};

/// Steps at `(at_s, to_deg)` over `rise_s`, from (5, 0, −5)°.
fn steps(steps: &[(f64, [f64; 3])], rise_s: f64) -> String {
    let steps: Vec<String> = steps
        .iter()
        .map(|(at, [a, b, m])| format!("(at_s: {at:?}, to_deg: ({a:?}, {b:?}, {m:?}))"))
        .collect();
    format!(
        "Steps(initial_deg: (5.0, 0.0, -5.0), steps: [{}], rise_s: {rise_s:?})",
        steps.join(", ")
    )
}

/// Each refused profile of the scenario file: the commands and the fragments of the message
/// (the field, the value, the fix).
#[test]
fn each_refused_profile_names_the_field_and_the_fix() {
    let to = [6.0, 1.0, -3.0];
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "steps out of order",
            steps(&[(5.0, to), (4.0, to)], 0.5),
            vec![
                "field `commands.Steps.steps`",
                "steps[1].at_s = 4 s starts before steps[0] is complete at 5.5 s (its at_s + rise_s)",
                "give the steps in increasing time",
            ],
        ),
        (
            "a step inside the rise before",
            steps(&[(5.0, to), (10.0, to), (10.4, to)], 0.5),
            vec![
                "field `commands.Steps.steps`",
                "steps[2].at_s = 10.4 s starts before steps[1] is complete at 10.5 s",
                "or shorten rise_s",
            ],
        ),
        (
            "two ideal steps at one time",
            steps(&[(5.0, to), (5.0, to)], 0.0),
            vec![
                "field `commands.Steps.steps`",
                "steps[1].at_s = 5 s starts with steps[0]; give the steps in increasing time",
            ],
        ),
        (
            "a rise shorter than a sample",
            steps(&[(5.0, to)], 0.0005),
            vec![
                "field `commands.Steps.rise_s`",
                "rise_s = 5e-4 s is shorter than a sample (0.001 s)",
                "give 0 for ideal steps or at least sample_time_s",
            ],
        ),
        (
            "a commanded α of a step beyond 90°",
            steps(&[(5.0, [95.0, 0.0, 0.0])], 0.5),
            vec![
                "field `commands.Steps.steps`",
                "steps[0].to_deg[0] = 95°: keep the commanded α strictly inside ±90°",
            ],
        ),
        (
            "an initial β at the singularity margin",
            "Steps(initial_deg: (5.0, 89.5, -5.0), steps: [], rise_s: 0.0)".to_owned(),
            vec![
                "field `commands.Steps.initial_deg`",
                "initial_deg[1] = 89.5°: keep the commanded β strictly inside ±89°",
            ],
        ),
        (
            "a bank of a point beyond ten turns",
            "Table(points: [(t_s: 0.0, deg: (5.0, 0.0, 4000.0))])".to_owned(),
            vec![
                "field `commands.Table.points`",
                "points[0].deg[2] (bank) = 4000°: more than ten turns; give the bank within ±3600°",
            ],
        ),
        (
            "a step across ±180° in bank (170° to 190°, wrapped to −170°)",
            "Steps(initial_deg: (5.0, 0.0, 170.0), steps: [(at_s: 5.0, to_deg: (5.0, 0.0, 190.0))], rise_s: 0.5)"
                .to_owned(),
            vec![
                "field `commands.Steps.steps`",
                "steps[0].to_deg[2] (bank) = -170° after 170°: the bank would turn the long way round",
                "keep consecutive bank values within 180° of each other",
            ],
        ),
        (
            "a table across ±180° in bank",
            "Table(points: [(t_s: 0.0, deg: (5.0, 0.0, -175.0)), (t_s: 1.0, deg: (5.0, 0.0, 175.0))])"
                .to_owned(),
            vec![
                "field `commands.Table.points`",
                "points[1].deg[2] (bank) = 175° after -175°",
            ],
        ),
        (
            "a table without points",
            "Table(points: [])".to_owned(),
            vec![
                "field `commands.Table.points`",
                "a table needs at least one point",
            ],
        ),
        (
            "points out of order",
            "Table(points: [(t_s: 2.0, deg: (5.0, 0.0, -5.0)), (t_s: 2.0, deg: (6.0, 0.0, -5.0))])"
                .to_owned(),
            vec![
                "field `commands.Table.points`",
                "points[1].t_s = 2 s is not after points[0].t_s = 2 s",
                "give the points in strictly increasing time",
            ],
        ),
        (
            "a commanded α of steps off the tables' grid",
            steps(&[(5.0, [13.0, 0.0, -5.0])], 0.5),
            vec![
                "field `commands`",
                "α = [5.0000°, 13.0000°] is outside the α grid",
                "the lowest to the highest of initial_deg[0] and the steps' to_deg[0]",
                "set `domain: Clamp` to accept it",
            ],
        ),
        (
            "a commanded α of a table off the tables' grid",
            "Table(points: [(t_s: 0.0, deg: (-5.0, 0.0, -5.0))])".to_owned(),
            vec![
                "field `commands`",
                "the lowest to the highest of the points' deg[0]",
            ],
        ),
    ];
    let dir = commands_folder("refused");
    for (what, commands, fragments) in cases {
        let e = build_with_commands(&dir, &commands)
            .map_err(|e| chain(&e))
            .err()
            .unwrap_or_else(|| panic!("{what}: accepted"));
        for f in fragments {
            assert!(e.contains(f), "{what}: `{f}` not in: {e}");
        }
    }
}

/// A negative step time is refused as it is read, at its line, naming its field.
#[test]
fn a_negative_time_is_refused_where_it_is_written() {
    let text = with_commands(&steps(&[(-1.0, [6.0, 1.0, -3.0])], 0.5));
    let e = Scenario::from_ron("x.ron", &text).unwrap_err();
    assert_eq!(e.field(), Some("commands.Steps.steps[0].at_s"), "{e}");
    assert!(e.to_string().contains("must be finite and ≥ 0"), "{e}");
}

/// Steps whose times are sums that round (0.1 + 0.2 > 0.3) are in order; the refusal is typed.
#[test]
fn a_step_at_the_end_of_the_rise_before_is_in_order() {
    let dir = commands_folder("rounding");
    let to = [6.0, 1.0, -3.0];
    build_with_commands(&dir, &steps(&[(0.1, to), (0.3, START)], 0.2))
        .unwrap_or_else(|e| panic!("{}", chain(&e)));
    let s = Scenario::from_ron(
        "x.ron",
        &with_commands(&steps(&[(5.0, to), (5.2, to)], 0.5)),
    )
    .unwrap();
    let problem = match s.build("x.ron", &dir) {
        Err(ScenarioError::Invalid {
            problem: InvalidScenario::Profile { problem },
            ..
        }) => problem,
        other => panic!("{:?}", other.map(|_| ())),
    };
    assert!(
        matches!(problem, CommandProblem::StepOrder { index: 1, at_s, earliest_s } if at_s == 5.2 && earliest_s == 5.5),
        "{problem:?}"
    );
}

const START: [f64; 3] = [5.0, 0.0, -5.0];

/// Bank values of steps and tables are wrapped to (−180°, 180°], each with a note naming it.
#[test]
fn profile_banks_wrap_with_a_note() {
    let dir = commands_folder("wrap");
    let built = build_with_commands(&dir, &steps(&[(5.0, [5.0, 0.0, 190.0])], 0.5))
        .unwrap_or_else(|e| panic!("{}", chain(&e)));
    assert_eq!(
        built.notes,
        ["commands.Steps.steps[0].to_deg[2] (bank) = 190° wrapped to -170° (angles are taken in (−180°, 180°])"]
    );
    let r = cascade_sim::Commands::reference(&built.commands, 6.0);
    assert!((r.omega_d[2] - (-170f64).to_radians()).abs() < 1e-12);
    std::fs::write(
        dir.join("profile.csv"),
        "t_s,alpha_deg,beta_deg,bank_deg\n0,5,0,-5\n10,5,0,-365\n",
    )
    .unwrap();
    let built = build_with_commands(&dir, "TableFile(file: \"profile.csv\")")
        .unwrap_or_else(|e| panic!("{}", chain(&e)));
    let notes = built.notes.join("\n");
    assert!(
        notes.contains("profile.csv line 3 (bank_deg) = -365° wrapped to -5°"),
        "{notes}"
    );
    // Many wrapped lines are one note, naming the first three and counting the rest.
    let many: String = (0..5)
        .map(|i| format!("{},5,0,{}\n", 10 * (i + 1), -365 - i))
        .collect();
    std::fs::write(
        dir.join("profile.csv"),
        format!("t_s,alpha_deg,beta_deg,bank_deg\n0,5,0,-5\n{many}"),
    )
    .unwrap();
    let built = build_with_commands(&dir, "TableFile(file: \"profile.csv\")")
        .unwrap_or_else(|e| panic!("{}", chain(&e)));
    let table: Vec<&String> = built
        .notes
        .iter()
        .filter(|n| n.contains("profile.csv"))
        .collect();
    assert_eq!(table.len(), 1, "{:?}", built.notes);
    assert!(
        table[0].ends_with(": 5 bank values wrapped (angles are taken in (−180°, 180°]): line 3 (bank_deg) = -365° wrapped to -5°, line 4 (bank_deg) = -366° wrapped to -6°, line 5 (bank_deg) = -367° wrapped to -7° and 2 more"),
        "{}",
        table[0]
    );
}

/// Every bad line of a table file: the file's text and the fragments of the message (the
/// file, the line, the column and its name, the fix).
#[test]
fn each_bad_line_of_a_table_file_names_the_line_the_column_and_the_fix() {
    const HEADER: &str = "t_s,alpha_deg,beta_deg,bank_deg\n";
    let good = "0,5,0,-5\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "a wrong header",
            "t_s,alpha,beta_deg,bank_deg\n0,5,0,-5\n".to_owned(),
            vec![
                "line 1, column 2 (alpha_deg)",
                "found `t_s,alpha,beta_deg,bank_deg` where the header `t_s,alpha_deg,beta_deg,bank_deg` must be",
            ],
        ),
        (
            "no header",
            "0,5,0,-5\n".to_owned(),
            vec!["line 1, column 1 (t_s)", "where the header"],
        ),
        (
            "a missing column",
            format!("{HEADER}{good}1,5,0\n"),
            vec![
                "line 3, column 4 (bank_deg)",
                "the line has 3 columns; write four, `t_s,alpha_deg,beta_deg,bank_deg`",
            ],
        ),
        (
            "an extra column",
            format!("{HEADER}# a comment\n{good}1,5,0,-5,7\n"),
            vec!["line 4, column 5 (beyond the header)", "the line has 5 columns"],
        ),
        (
            "text for a number",
            format!("{HEADER}{good}1,five,0,-5\n"),
            vec![
                "line 3, column 2 (alpha_deg)",
                "`five` is not a number; write a decimal number (such as 5.0)",
            ],
        ),
        (
            "an empty value",
            format!("{HEADER}{good}1,5,,-5\n"),
            vec!["line 3, column 3 (beta_deg)", "the value is missing"],
        ),
        (
            "NaN",
            format!("{HEADER}{good}1,5,0,NaN\n"),
            vec![
                "line 3, column 4 (bank_deg)",
                "NaN must be finite; write a number in that range",
            ],
        ),
        (
            "a negative time",
            format!("{HEADER}-1,5,0,-5\n"),
            vec!["line 2, column 1 (t_s)", "-1 must be finite and ≥ 0"],
        ),
        (
            "a bank across ±180°",
            format!("{HEADER}0,5,0,170\n10,5,0,-170\n"),
            vec![
                "line 3, column 4 (bank_deg)",
                "-170° after 170°: the bank would turn the long way round",
            ],
        ),
        (
            "times not increasing",
            format!("{HEADER}{good}\n2,5,0,-5\n1.5,5,0,-5\n"),
            vec![
                "line 5, column 1 (t_s)",
                "t_s = 1.5 s is not after the line before (2 s); give the points in strictly increasing time",
            ],
        ),
        (
            "a commanded β beyond its limit",
            format!("{HEADER}{good}1,5,-89.5,-5\n"),
            vec![
                "line 3, column 3 (beta_deg)",
                "-89.5°: keep the commanded β strictly inside ±89°",
            ],
        ),
        (
            "a bank beyond ten turns",
            format!("{HEADER}{good}1,5,0,1e5\n"),
            vec!["line 3, column 4 (bank_deg)", "more than ten turns"],
        ),
        (
            "no points",
            format!("{HEADER}# nothing yet\n"),
            vec!["has no point after its header; give one point a line"],
        ),
        ("an empty file", String::new(), vec!["has no point after its header"]),
    ];
    let dir = commands_folder("file-lines");
    let csv = dir.join("profile.csv");
    for (what, text, fragments) in cases {
        std::fs::write(&csv, text).unwrap();
        let e = build_with_commands(&dir, "TableFile(file: \"profile.csv\")")
            .map_err(|e| chain(&e))
            .err()
            .unwrap_or_else(|| panic!("{what}: accepted"));
        let prefix = format!("field `commands.TableFile.file`: {}", csv.display());
        assert!(e.contains(&prefix), "{what}: `{prefix}` not in: {e}");
        for f in fragments {
            assert!(e.contains(f), "{what}: `{f}` not in: {e}");
        }
    }
}

/// A table file that cannot be read is the scenario's input error at the field that names it;
/// a typed problem carries the line and column.
#[test]
fn a_missing_table_file_is_an_input_error_of_its_field() {
    let dir = commands_folder("missing");
    let p = dir.join("x.ron");
    std::fs::write(&p, with_commands("TableFile(file: \"nowhere.csv\")")).unwrap();
    let e = Scenario::load_and_build(&p).err().unwrap();
    assert!(matches!(e, ScenarioError::Input { .. }), "{e:?}");
    assert_eq!(e.field(), Some("commands.TableFile.file"));
    assert!(chain(&e).contains("nowhere.csv"), "{}", chain(&e));
    std::fs::write(
        dir.join("bad.csv"),
        "t_s,alpha_deg,beta_deg,bank_deg\n0,x,0,0\n",
    )
    .unwrap();
    std::fs::write(&p, with_commands("TableFile(file: \"bad.csv\")")).unwrap();
    match Scenario::load_and_build(&p).err().unwrap() {
        ScenarioError::Invalid {
            problem:
                InvalidScenario::Profile {
                    problem:
                        CommandProblem::FileLine {
                            line: 2,
                            column: 2,
                            problem: LineProblem::NotANumber { text },
                            ..
                        },
                },
            ..
        } => assert_eq!(text, "x"),
        other => panic!("{other:?}"),
    }
}

/// A layer beside a base in another folder that names its table file by a relative path is
/// refused, as for a vehicle file: the file would be read from the layer's folder.
#[test]
fn a_relative_table_file_of_a_base_elsewhere_is_refused() {
    let dir = commands_folder("layer");
    std::fs::write(
        dir.join("with-table.ron"),
        with_commands("TableFile(file: \"profile.csv\")"),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let layer = dir.join("sub/layer.ron");
    std::fs::write(&layer, "(base: \"../with-table.ron\", name: \"x\")").unwrap();
    let e = Scenario::load(&layer).unwrap_err().to_string();
    assert!(e.contains("profile.csv") && e.contains("commands"), "{e}");
}
