//! A command table read from a CSV file: the header `t_s,alpha_deg,beta_deg,bank_deg`, then one
//! point a line (times in seconds, angles in degrees; `#` starts a comment line, blanks around
//! a value are ignored). Every value is checked on its line, so that an error names the file,
//! the line, the column and what to write.

use std::path::Path;

use cascade_core::Vec3;
use csv::{ReaderBuilder, StringRecord, Trim};

use super::commands::{profile_angle, Refused};
use super::invalid;
use crate::commands::{TableCommands, TablePoint};
use crate::domain::short;
use crate::problem::{CommandProblem, InvalidScenario, LineProblem, ProfileValue};
use crate::schema::TABLE_FILE_HEADER;
use crate::values::{Finite, NonNegative};
use crate::ScenarioError;

/// The field that names the table file.
const FIELD: &str = "commands.TableFile.file";

/// The table of the CSV file at `path` (named in errors as the scenario `file` names it), its
/// wrapped bank values noted.
pub(super) fn read(
    file: &str,
    path: &Path,
    notes: &mut Vec<String>,
) -> Result<TableCommands, ScenarioError> {
    let name = path.display().to_string();
    let text = rlv_files::read_text(path).map_err(|source| ScenarioError::Input {
        file: file.to_owned(),
        field: Some(FIELD),
        path: name.clone(),
        source,
    })?;
    parse(&name, &text, notes)
        .map_err(|problem| invalid(file, InvalidScenario::Profile { problem }))
}

/// At most this many wrapped bank values of a table file are noted one by one; more are one
/// note, which names the first of them and counts the rest.
const WRAPPED_NOTED: usize = 3;

/// Notes the bank values of the file `name` that were wrapped, as (line, column index, value,
/// wrapped value), deg: one note each, or one note for all when there are many.
fn note_wrapped(name: &str, wrapped: &[(usize, usize, f64, f64)], notes: &mut Vec<String>) {
    let one = |&(line, k, d, w): &(usize, usize, f64, f64)| {
        format!(
            "line {line} ({}) = {}° wrapped to {}°",
            TABLE_FILE_HEADER[k + 1],
            short(d),
            short(w)
        )
    };
    const WHY: &str = "(angles are taken in (−180°, 180°])";
    if wrapped.len() <= WRAPPED_NOTED {
        notes.extend(wrapped.iter().map(|x| format!("{name} {} {WHY}", one(x))));
        return;
    }
    let first: Vec<String> = wrapped[..WRAPPED_NOTED].iter().map(one).collect();
    notes.push(format!(
        "{name}: {} bank values wrapped {WHY}: {} and {} more",
        wrapped.len(),
        first.join(", "),
        wrapped.len() - WRAPPED_NOTED
    ));
}

/// The table of the CSV `text` of the file `name`.
fn parse(name: &str, text: &str, notes: &mut Vec<String>) -> Result<TableCommands, CommandProblem> {
    let at = |line: usize, column: usize, problem| CommandProblem::FileLine {
        path: name.to_owned(),
        line,
        column,
        problem,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let (mut points, mut lines, mut wrapped) = (Vec::new(), Vec::new(), Vec::new());
    let mut record = StringRecord::new();
    let mut header = false;
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                let line = e.position().map_or(1, |p| p.line() as usize);
                let message = e.to_string();
                return Err(at(line, 1, LineProblem::Syntax { message }));
            }
        }
        let line = record.position().map_or(1, |p| p.line() as usize);
        if !header {
            check_header(&record).map_err(|(column, problem)| at(line, column, problem))?;
            header = true;
            continue;
        }
        let point = point(&record, |k, d, w| wrapped.push((line, k, d, w)));
        points.push(point.map_err(|(column, problem)| at(line, column, problem))?);
        lines.push(line);
    }
    note_wrapped(name, &wrapped, notes);
    TableCommands::new(points).map_err(|problem| match problem {
        CommandProblem::PointOrder {
            index,
            t_s,
            previous_t_s,
        } => at(
            lines.get(index).copied().unwrap_or(0),
            1,
            LineProblem::TimeOrder { t_s, previous_t_s },
        ),
        CommandProblem::BankAcross {
            value: ProfileValue::Point(index),
            from_deg,
            to_deg,
        } => at(
            lines.get(index).copied().unwrap_or(0),
            4,
            LineProblem::BankAcross { from_deg, to_deg },
        ),
        CommandProblem::NoPoints => CommandProblem::EmptyFile {
            path: name.to_owned(),
        },
        other => other,
    })
}

/// The first line must be the header, column by column; the error is the first column that
/// differs (from 1).
fn check_header(record: &StringRecord) -> Result<(), (usize, LineProblem)> {
    let differs = (0..record.len().max(TABLE_FILE_HEADER.len()))
        .find(|&j| record.get(j) != TABLE_FILE_HEADER.get(j).copied());
    match differs {
        None => Ok(()),
        Some(j) => Err((
            j + 1,
            LineProblem::Header {
                found: record.iter().collect::<Vec<_>>().join(","),
            },
        )),
    }
}

/// The point of a line: four numbers, the time ≥ 0, the angles finite and within their ranges;
/// `wrapped(k, deg, wrapped)` hears of each angle that was wrapped. The error is the column
/// (from 1) and what is wrong there.
fn point(
    record: &StringRecord,
    mut wrapped: impl FnMut(usize, f64, f64),
) -> Result<TablePoint, (usize, LineProblem)> {
    if record.len() != TABLE_FILE_HEADER.len() {
        return Err((
            record.len().min(TABLE_FILE_HEADER.len()) + 1,
            LineProblem::Columns {
                found: record.len(),
            },
        ));
    }
    let number = |j: usize| {
        let text = record.get(j).unwrap_or_default();
        let v: f64 = text.parse().map_err(|_| {
            (
                j + 1,
                LineProblem::NotANumber {
                    text: text.to_owned(),
                },
            )
        })?;
        let checked = if j == 0 {
            NonNegative::new(v).map(NonNegative::get)
        } else {
            Finite::new(v).map(Finite::get)
        };
        checked.map_err(|error| (j + 1, LineProblem::Value { error }))
    };
    let t = number(0)?;
    let mut deg = [0.0; 3];
    for (k, d) in deg.iter_mut().enumerate() {
        let v = number(k + 1)?;
        *d = profile_angle(k, v).map_err(|refused| {
            let problem = match refused {
                Refused::Limit(angle, limit_rad) => LineProblem::Angle {
                    angle,
                    angle_deg: v,
                    limit_rad,
                },
                Refused::Turns => LineProblem::BankTurns { bank_deg: v },
            };
            (k + 2, problem)
        })?;
        if *d != v {
            wrapped(k, v, *d);
        }
    }
    Ok(TablePoint {
        t,
        value: Vec3::from(deg.map(f64::to_radians)),
    })
}
