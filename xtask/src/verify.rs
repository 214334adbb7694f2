//! `cargo xtask verify`: the full verification grids (closed forms against their defining
//! integrals), tabulated into `docs/verification-grid.csv`.

use anyhow::Result;
use std::path::Path;

/// Runs every grid and writes the table.
pub fn run(_root: &Path, _args: &[String]) -> Result<()> {
    println!("verification grids: none registered yet");
    Ok(())
}
