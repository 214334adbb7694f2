//! Integration tests of the granbc command: every example scene, the JSON and CSV formats,
//! error messages for bad scenes, sweeps (parallel = serial) and a smoke test of the binary.

mod application;
mod binary;
mod catalogue;
mod describe;
mod errors;
mod examples;
mod formats;
mod help;
mod plots;
mod range_edges;
mod sieve;
mod sieve_binary;
mod sweep;
mod sweep_outputs;
mod toy;
mod zeros;

use std::path::PathBuf;

/// The repository's `examples/` folder.
pub fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// One example scene by file stem.
pub fn example(stem: &str) -> PathBuf {
    examples_dir().join(format!("{stem}.toml"))
}

/// A fresh scratch folder under the target dir's temp area (no tempfile dependency).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granbc-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
