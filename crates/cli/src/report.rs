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

/// Writes `(name, text)` files into `dir` (created if needed) for the command `owner` (`run`,
/// `sweep`), atomically and without leaving stale files:
/// - each file is written to a temporary file in `dir` and renamed over its name, so a failed
///   write leaves the previous good file (and no partial one);
/// - `dir/.granbc-{owner}.files` lists what the command wrote last time; files listed there
///   and not written this time (e.g. `profile_3.csv` of a three-flow scene, re-run with one
///   flow) are removed, then the list is replaced. Files the command did not write are never
///   touched.
///
/// # Errors
/// [`CliError::Io`].
pub fn write_files(dir: &Path, owner: &str, files: &[(String, String)]) -> Result<Vec<PathBuf>, CliError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CliError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let manifest = dir.join(format!(".granbc-{owner}.files"));
    let previous = std::fs::read_to_string(&manifest).unwrap_or_default();
    let mut written = Vec::with_capacity(files.len());
    for (name, text) in files {
        let path = dir.join(name);
        write_atomic(&path, text).map_err(io(&path))?;
        written.push(path);
    }
    for old in previous.lines().filter(|l| !l.is_empty()) {
        // Only plain file names that this command wrote before (no paths out of `dir`).
        if old.contains(['/', '\\']) || old.starts_with('.') || files.iter().any(|(n, _)| n == old) {
            continue;
        }
        match std::fs::remove_file(dir.join(old)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(&dir.join(old))(e)),
        }
    }
    let list: String = files.iter().map(|(n, _)| format!("{n}\n")).collect();
    write_atomic(&manifest, &list).map_err(io(&manifest))?;
    Ok(written)
}

/// `text` into `path` through a temporary file in the same folder and a rename.
fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map_or_else(Default::default, |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
