//! Why a scenario could not be read or built.

/// Why a scenario could not be read or built. Every variant names the file.
///
/// A variant with a cause does not repeat it in its message: the cause is its
/// [`source`](std::error::Error::source), for the caller to print after it (as `anyhow`'s
/// `{:#}` does: `paper.ron: field `vehicle`: cannot load the vehicle: v.ron:3:5: …`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Cannot read the file.
    #[error("{file}: cannot read the scenario")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// An input file (the scenario, or the vehicle or aero file it names) cannot be read, is
    /// not a regular file, is larger than [`rlv_files::MAX_INPUT_BYTES`], or is not UTF-8
    /// text.
    #[error("{file}: {}", input_context(.field, .path))]
    Input {
        /// The scenario file.
        file: String,
        /// The field that names the input file (`vehicle`, `aero`); `None` for the scenario
        /// itself.
        field: Option<&'static str>,
        /// The input file.
        path: String,
        /// Cause.
        source: rlv_files::FileError,
    },
    /// Not valid for the schema: RON syntax, an unknown or missing field, a wrong type, or a
    /// value out of its range (with the loop or stage it belongs to).
    #[error("{file}:{line}:{column}: {}{message}", field_prefix(.field))]
    Parse {
        /// File.
        file: String,
        /// Line (1-based) of the offending value.
        line: usize,
        /// Column (1-based) of the offending value.
        column: usize,
        /// Path of the field in the schema (`observer.Ftsmdo.attitude.k1`), when the error
        /// is inside one.
        field: Option<String>,
        /// What is wrong and what it must be.
        message: String,
    },
    /// Values that are each in range do not fit together (e.g. a sample time longer than the
    /// run).
    #[error("{file}: field `{field}`: {problem}")]
    Invalid {
        /// File.
        file: String,
        /// Field.
        field: &'static str,
        /// What is wrong and what to do.
        problem: String,
    },
    /// The initial state, the commands or the deflection limits leave the grid of an
    /// aerodynamic table and the scenario's `domain` policy is `Refuse`.
    #[error("{file}: field `{field}`: {problem}")]
    Domain {
        /// File.
        file: String,
        /// Field.
        field: &'static str,
        /// What is off which grid, and what to do.
        problem: String,
    },
    /// The vehicle file cannot be loaded.
    #[error("{file}: field `vehicle`: cannot load the vehicle")]
    Vehicle {
        /// File.
        file: String,
        /// Cause.
        source: rlv_dynamics::DynamicsError,
    },
    /// The aerodynamic data cannot be loaded.
    #[error("{file}: field `aero`: cannot load the aerodynamic data")]
    Aero {
        /// File.
        file: String,
        /// Cause (boxed: a database error is large, and rare).
        source: Box<rlv_aero::DatabaseError>,
    },
    /// The plant refused the vehicle with the scenario's perturbations.
    #[error("{file}: the plant cannot be built from `vehicle` and `disturbances`")]
    Plant {
        /// File.
        file: String,
        /// Cause.
        source: rlv_dynamics::DynamicsError,
    },
    /// The initial state is outside the model's domain.
    #[error("{file}: field `initial`: the initial state is outside the model's domain")]
    Initial {
        /// File.
        file: String,
        /// Cause.
        source: rlv_dynamics::DynamicsError,
    },
    /// The observer refused its gains (a combination the schema does not check).
    #[error("{file}: field `observer`: the observer refused its gains")]
    Observer {
        /// File.
        file: String,
        /// Cause.
        source: sm_observers::ObserverError,
    },
    /// The command filter refused its parameters (a combination the schema does not check).
    #[error("{file}: field `filter`: the filter refused its parameters")]
    Filter {
        /// File.
        file: String,
        /// Cause.
        source: sm_filters::FilterError,
    },
    /// The controller refused its gains (a combination the schema does not check).
    #[error("{file}: field `controller`: the controller refused its gains")]
    Controller {
        /// File.
        file: String,
        /// Cause.
        source: st_control::ControlError,
    },
}

/// "field `path`: " when the error is inside a field.
fn field_prefix(field: &Option<String>) -> String {
    field
        .as_ref()
        .map_or(String::new(), |f| format!("field `{f}`: "))
}

/// "cannot read the scenario", or "field `vehicle`: cannot read PATH".
fn input_context(field: &Option<&'static str>, path: &str) -> String {
    match field {
        None => "cannot read the scenario".to_owned(),
        Some(f) => format!("field `{f}`: cannot read {path}"),
    }
}

impl ScenarioError {
    /// A parse error of `file`, where the reader located it.
    pub(super) fn parse(file: &str, e: rlv_aero::ron_text::RonError) -> Self {
        ScenarioError::Parse {
            file: file.to_owned(),
            line: e.line,
            column: e.column,
            field: e.field,
            message: e.message,
        }
    }
}
