//! Output helpers shared by every application: the output format, numbers for CSV, JSON
//! text, and writing a result's files into a folder.

use crate::CliError;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Output format of `run` and `sweep`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// Comma-separated values (one file per table).
    #[default]
    Csv,
    /// One JSON object.
    Json,
}

/// A number for CSV: shortest round-trip text, in exponent form outside [1e-4, 1e15)
/// (deterministic: Rust's float formatting is exact and platform-independent).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        String::new()
    } else if x == 0.0 {
        "0".into()
    } else if (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `value` as pretty-printed, newline-terminated JSON.
///
/// # Errors
/// [`CliError::BadValue`] if serialization fails (it cannot for the command's types).
pub fn to_json<T: Serialize + ?Sized>(value: &T) -> Result<String, CliError> {
    let mut s = serde_json::to_string_pretty(value).map_err(|e| CliError::BadValue {
        key: ".".into(),
        message: e.to_string(),
        line: None,
    })?;
    s.push('\n');
    Ok(s)
}

/// Writes `(name, text)` files into `dir`, creating it.
///
/// # Errors
/// [`CliError::Io`].
pub fn write_files(dir: &Path, files: &[(String, String)]) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = Vec::with_capacity(files.len());
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|source| CliError::Io {
            path: path.clone(),
            source,
        })?;
        written.push(path);
    }
    Ok(written)
}
