//! The command's error type: every failure names what went wrong in the user's terms (the
//! scene key and its allowed range, the range searched), and maps to a non-zero exit code.
//! Applications' errors arrive through [`crate::app::AppError`], already naming their keys.

use std::path::PathBuf;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The scene file is not valid TOML.
    #[error("scene is not valid TOML: {message}")]
    Syntax {
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key the scene format does not know (scenes refuse unknown keys).
    #[error("unknown scene key `{key}`{}; allowed here: {allowed}", line_note(*.line))]
    UnknownKey {
        /// The full dotted key, e.g. `flow.mt`.
        key: String,
        /// The keys allowed at that place.
        allowed: String,
        /// 1-based line in the scene text, if known.
        line: Option<usize>,
    },
    /// A key with a value of the wrong type or form (or a missing required key).
    #[error("scene key `{key}`: {message}{}", line_note(*.line))]
    BadValue {
        /// The dotted key (`.` for the whole scene).
        key: String,
        /// What is wrong.
        message: String,
        /// 1-based line in the scene text, if known.
        line: Option<usize>,
    },
    /// A scene value outside its allowed range.
    #[error("scene key `{key}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The dotted scene key.
        key: String,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        range: String,
    },
    /// Keys that must be given together, or exactly one of which must be given.
    #[error("scene keys {keys}: {reason}")]
    KeyChoice {
        /// The keys involved.
        keys: String,
        /// What is required.
        reason: String,
    },
    /// The model has no solution for the scene (e.g. no steady flow in the range searched).
    #[error("{message}{}", hint_note(hint))]
    NoSolution {
        /// What the application reported (the range searched, the residuals).
        message: String,
        /// What this means and what to change (empty when the application has no hint).
        hint: String,
    },
    /// A sweep request that cannot be carried out.
    #[error("sweep: {0}")]
    Sweep(String),
    /// No point of a sweep has a solution (the table, with each point's reason, was written).
    #[error("{0}")]
    NoPointSolved(String),
    /// A run request that cannot be carried out (e.g. `--plot` without `--out`).
    #[error("run: {0}")]
    Run(String),
    /// The scene's application does not offer this command (e.g. `granbc range` for an
    /// application without a steady range).
    #[error("the {application} application has no {command}")]
    Unsupported {
        /// The application the scene names.
        application: String,
        /// The command (`range`, `branch`, `optimize`).
        command: &'static str,
    },
    /// `granbc branch --param KEY` with a KEY the application cannot follow.
    #[error("branch: the {application} application cannot follow `{key}`; supported: {supported}")]
    UnsupportedParameter {
        /// The application the scene names.
        application: String,
        /// The key asked for.
        key: String,
        /// The keys it can follow, comma-separated.
        supported: String,
    },
    /// `granbc optimize --param KEY` with a KEY the application cannot optimize.
    #[error("optimize: the {application} application cannot optimize `{key}`; supported: {supported}")]
    OptimizeParameter {
        /// The application the scene names.
        application: String,
        /// The key asked for.
        key: String,
        /// The keys it can optimize, comma-separated.
        supported: String,
    },
    /// A range or branch request that cannot be carried out (e.g. `--plot` without `--out`).
    #[error("{command}: {message}")]
    Request {
        /// The command.
        command: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Any other failure of the model or the solver (reported by the application).
    #[error(transparent)]
    Failed(Box<dyn std::error::Error + Send + Sync>),
}

fn hint_note(hint: &str) -> String {
    if hint.is_empty() {
        String::new()
    } else {
        format!(". {hint}")
    }
}

fn line_note(line: Option<usize>) -> String {
    line.map_or(String::new(), |l| format!(" (line {l})"))
}

impl CliError {
    /// The process exit code: 2 for a bad scene or request, 3 when the model has no steady
    /// flow or the solver fails, 1 for I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Io { .. } => 1,
            CliError::NoSolution { .. } | CliError::NoPointSolved(_) | CliError::Failed(_) => 3,
            _ => 2,
        }
    }

    /// The failure as a JSON object (what `--format json` prints on stdout besides the message
    /// on stderr): `{ "error": { "message", "key", "value", "range", "exit_code" } }`, with
    /// `key`, `value`, `range` null where the error names none.
    pub fn json(&self) -> String {
        let (value, range) = match self {
            CliError::OutOfRange { value, range, .. } => (Some(*value), Some(range.as_str())),
            _ => (None, None),
        };
        let obj = serde_json::json!({
            "error": {
                "message": self.to_string(),
                "key": self.key(),
                "value": value,
                "range": range,
                "exit_code": self.exit_code(),
            }
        });
        let mut s = serde_json::to_string_pretty(&obj).unwrap_or_else(|_| "{}".into());
        s.push('\n');
        s
    }

    /// The scene key this error names, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            CliError::UnknownKey { key, .. }
            | CliError::BadValue { key, .. }
            | CliError::OutOfRange { key, .. } => Some(key),
            CliError::KeyChoice { keys, .. } => Some(keys),
            CliError::UnsupportedParameter { key, .. } | CliError::OptimizeParameter { key, .. } => Some(key),
            _ => None,
        }
    }
}
