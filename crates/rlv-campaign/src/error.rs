//! Why a campaign could not be read, checked, run or rerun.

/// Why a campaign could not be read, checked, run or rerun. Every variant names the file and,
/// where there is one, the field and what to do.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CampaignError {
    /// The campaign file (or a scenario it names) cannot be read: missing, not a regular file,
    /// too large, not UTF-8.
    #[error("{file}: cannot read it")]
    Input {
        /// The file.
        file: String,
        /// Cause.
        source: rlv_files::FileError,
    },
    /// Not valid for the schema (RON syntax, an unknown or missing field, a value out of range):
    /// where, the field's path in the campaign schema, and what it must be.
    #[error("{file}:{error}")]
    Parse {
        /// File.
        file: String,
        /// The line, column, field and message.
        error: rlv_aero::ron_text::RonError,
    },
    /// A field that is valid alone but not in this campaign.
    #[error("{file}: field `{field}`: {problem}")]
    Invalid {
        /// File.
        file: String,
        /// Field.
        field: String,
        /// What is wrong and what to do.
        problem: String,
    },
    /// A scenario file named by `scenarios[index]` cannot be read.
    #[error("{file}: field `scenarios[{index}]`")]
    Scenario {
        /// The campaign file.
        file: String,
        /// Which scenario.
        index: usize,
        /// Cause.
        source: Box<CampaignError>,
    },
    /// A scenario file named by `scenarios[index]` is not a valid scenario.
    #[error("{file}: field `scenarios[{index}]`")]
    ScenarioFile {
        /// The campaign file.
        file: String,
        /// Which scenario.
        index: usize,
        /// Cause.
        source: Box<rlv_scenario::ScenarioError>,
    },
    /// A dispersion's field refuses a value its distribution can give.
    #[error(
        "{file}: dispersion `{dispersion}` on design `{design}`: the value {value}: {problem}"
    )]
    Dispersion {
        /// The campaign file.
        file: String,
        /// The dispersion's name.
        dispersion: String,
        /// The design's scenario name.
        design: String,
        /// The value tried (an end of the distribution).
        value: f64,
        /// What the scenario said, and so what to change.
        problem: String,
    },
    /// Reading or writing the results folder failed.
    #[error("{path}: {what}")]
    Io {
        /// The file or folder.
        path: String,
        /// What was being done.
        what: &'static str,
        /// Cause.
        source: std::io::Error,
    },
    /// Writing a results table failed (an encoder error, not IO).
    #[error("{path}: writing the table: {message}")]
    Table {
        /// The file.
        path: String,
        /// The encoder's message.
        message: String,
    },
    /// A results folder is not what this version writes, or does not match its inputs.
    #[error("{path}: {problem}")]
    Results {
        /// The file or folder.
        path: String,
        /// What is wrong and what to do.
        problem: String,
    },
    /// A run or design that the campaign does not have.
    #[error("{problem}")]
    Selection {
        /// What is wrong and what to do.
        problem: String,
    },
}
