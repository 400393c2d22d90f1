//! What failed, read off an error's chain of causes: the kind (the error type and its variant,
//! `"scenario.parse"`, `"override.unknown_field"`, `"campaign.selection"`), and where (the
//! file, the field, the line and the column), for the attributes of the Python exception.
//!
//! The kind is that of the outermost error of the chain whose type is known here: the failure
//! of the call. The place is that error's, except that a located parse error anywhere in the
//! chain (a scenario's, a vehicle file's, an aerodynamic database's, a campaign's, a file that
//! is not UTF-8) gives the file, line, column and field where the text must change: the
//! innermost such error, which is the most precise.
//!
//! The libraries name their variants (`ScenarioError::kind`, `OverrideError::kind`,
//! `BudgetError::kind`, `CampaignError::kind`); the errors of `rlv-files` and `rlv-reproduce`,
//! which have no such method, are named here.

use std::error::Error;

use rlv_aero::ron_text::ParseError;
use rlv_campaign::error::Location;
use rlv_campaign::CampaignError;
use rlv_files::FileError;
use rlv_reproduce::ReproduceError;
use rlv_scenario::{OverrideError, ScenarioError};
use rlv_sim::budget::BudgetError;

/// What failed and where.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct Failure {
    /// The error type and its variant, `"scenario.parse"`.
    pub kind: String,
    /// The file, as the error names it.
    pub file: Option<String>,
    /// The field (a path in the file's schema, or the override's path).
    pub field: Option<String>,
    /// The line in the file (1-based).
    pub line: Option<usize>,
    /// The column in the line (1-based, in characters).
    pub column: Option<usize>,
}

impl Failure {
    /// A failure of `kind`, nowhere in particular.
    pub(crate) fn new(kind: &str) -> Self {
        Self {
            kind: kind.to_owned(),
            ..Self::default()
        }
    }

    /// This failure in `file`.
    pub(crate) fn in_file(mut self, file: impl Into<String>) -> Self {
        self.file = Some(file.into());
        self
    }

    /// This failure at `field`.
    pub(crate) fn at_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    /// The kind `"<of>.<variant>"`, in `file` at `field`.
    fn of(of: &str, variant: &str, file: Option<&str>, field: Option<&str>) -> Self {
        Self {
            kind: format!("{of}.{variant}"),
            file: file.map(str::to_owned),
            field: field.map(str::to_owned),
            ..Self::default()
        }
    }

    /// This failure with the place of the located parse error `p`.
    fn located(mut self, p: Place) -> Self {
        self.file = Some(p.file);
        self.field = p.field;
        self.line = Some(p.line);
        self.column = p.column;
        self
    }
}

/// The failure `e` describes (`"other"` when no error of its chain is known here).
pub(crate) fn failure(e: &(dyn Error + 'static)) -> Failure {
    let mut found: Option<Failure> = None;
    let mut place = None;
    let mut cause = Some(e);
    while let Some(link) = cause {
        cause = link.source();
        if found.is_none() {
            found = known(link);
        }
        if let Some(p) = parse_place(link) {
            place = Some(p);
        }
    }
    let found = found.unwrap_or_else(|| Failure::new("other"));
    match place {
        Some(p) => found.located(p),
        None => found,
    }
}

/// `e` as a `T`, held as itself or boxed (a boxed cause is its box, for a downcast).
fn as_a<'a, T: Error + 'static>(e: &'a (dyn Error + 'static)) -> Option<&'a T> {
    e.downcast_ref::<T>()
        .or_else(|| e.downcast_ref::<Box<T>>().map(|b| &**b))
}

/// The failure of one link of a chain, when its type is known here.
fn known(e: &(dyn Error + 'static)) -> Option<Failure> {
    if let Some(e) = as_a::<ScenarioError>(e) {
        return Some(scenario(e));
    }
    if let Some(e) = as_a::<OverrideError>(e) {
        return Some(Failure::of("override", e.kind(), None, override_field(e)));
    }
    if let Some(e) = as_a::<BudgetError>(e) {
        let (file, field) = match e {
            BudgetError::TooLarge { file, field, .. } => (Some(file.as_str()), Some(*field)),
            _ => (None, None),
        };
        return Some(Failure::of("budget", e.kind(), file, field));
    }
    if let Some(e) = as_a::<CampaignError>(e) {
        return Some(campaign(e));
    }
    if let Some(e) = as_a::<ReproduceError>(e) {
        return Some(reproduce(e));
    }
    as_a::<FileError>(e).map(file)
}

fn scenario(e: &ScenarioError) -> Failure {
    let file = match e {
        ScenarioError::Parse(p) => Some(p.file()),
        ScenarioError::Io { file, .. }
        | ScenarioError::Input { file, .. }
        | ScenarioError::Invalid { file, .. }
        | ScenarioError::Domain { file, .. }
        | ScenarioError::Vehicle { file, .. }
        | ScenarioError::Aero { file, .. }
        | ScenarioError::Plant { file, .. }
        | ScenarioError::Initial { file, .. }
        | ScenarioError::Observer { file, .. }
        | ScenarioError::Filter { file, .. }
        | ScenarioError::Controller { file, .. } => Some(file.as_str()),
        _ => None,
    };
    Failure::of("scenario", e.kind(), file, e.field())
}

/// The field an override error is about: the path as given, or where the schema refused it.
fn override_field(e: &OverrideError) -> Option<&str> {
    match e {
        OverrideError::BadPath { text, .. } => Some(text),
        OverrideError::Refused { field, .. } => Some(field),
        OverrideError::UnknownField { path, .. }
        | OverrideError::WrongVariant { path, .. }
        | OverrideError::NotAContainer { path, .. }
        | OverrideError::IndexOutOfRange { path, .. }
        | OverrideError::NotANumber { path, .. }
        | OverrideError::NotSet { path, .. }
        | OverrideError::NotAnInteger { path, .. } => Some(path),
        _ => None,
    }
}

fn campaign(e: &CampaignError) -> Failure {
    use CampaignError as C;
    let file = match e {
        C::Input { file, .. }
        | C::Parse { file, .. }
        | C::Invalid { file, .. }
        | C::Scenario { file, .. }
        | C::ScenarioFile { file, .. }
        | C::Budget { file, .. }
        | C::Dispersion { file, .. } => Some(file.as_str()),
        C::Io { path, .. }
        | C::Table { path, .. }
        | C::Results { path, .. }
        | C::Runs { path, .. } => Some(path.as_str()),
        C::MissingRuns { folder, .. } => Some(folder.as_str()),
        _ => None,
    };
    let field = match e {
        C::Invalid { field, .. } => Some(field.clone()),
        C::Scenario { index, .. } | C::ScenarioFile { index, .. } | C::Budget { index, .. } => {
            Some(format!("scenarios[{index}]"))
        }
        _ => None,
    };
    let mut f = Failure::of("campaign", e.kind(), file, field.as_deref());
    if let C::Runs {
        at: Some(Location::Line(line)),
        ..
    } = e
    {
        f.line = usize::try_from(*line).ok();
    }
    f
}

/// An error of `rlv-files`.
fn file(e: &FileError) -> Failure {
    Failure::of(
        "file",
        e.kind(),
        Some(&e.path().display().to_string()),
        None,
    )
}

/// An error of `rlv-reproduce`.
fn reproduce(e: &ReproduceError) -> Failure {
    let field = match e {
        ReproduceError::Value { field, .. } => Some(*field),
        _ => None,
    };
    Failure::of("reproduce", e.kind(), e.file().as_deref(), field)
}

/// Where a located parse error is.
struct Place {
    file: String,
    field: Option<String>,
    line: usize,
    column: Option<usize>,
}

impl Place {
    fn of(p: &ParseError) -> Self {
        Self {
            file: p.file().to_owned(),
            field: p.field().map(str::to_owned),
            line: p.line(),
            column: Some(p.column()),
        }
    }
}

/// The place of a located parse error held by `e`, if it holds one (the errors that wrap a
/// [`ParseError`] transparently do not return it as a cause, so each is asked).
fn parse_place(e: &(dyn Error + 'static)) -> Option<Place> {
    if let Some(p) = as_a::<ParseError>(e) {
        return Some(Place::of(p));
    }
    if let Some(ScenarioError::Parse(p)) = as_a::<ScenarioError>(e) {
        return Some(Place::of(p));
    }
    if let Some(rlv_dynamics::DynamicsError::VehicleParse(p)) = as_a(e) {
        return Some(Place::of(p));
    }
    if let Some(rlv_aero::DatabaseError::Parse(p)) = as_a(e) {
        return Some(Place::of(p));
    }
    if let Some(CampaignError::Parse { file, error }) = as_a::<CampaignError>(e) {
        return Some(Place {
            file: file.clone(),
            field: error.field.clone(),
            line: error.line,
            column: Some(error.column),
        });
    }
    match as_a::<FileError>(e) {
        Some(FileError::NotUtf8 {
            path, line, column, ..
        }) => Some(Place {
            file: path.display().to_string(),
            field: None,
            line: *line,
            column: Some(*column),
        }),
        _ => None,
    }
}
