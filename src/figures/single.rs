//! Shim for `foundation.rs`, which still builds its figures with a bare
//! `compute: fn() -> Result<Table, FigureError>` (edited elsewhere; see the module of the
//! same name in the report): it is compiled as a child of this module, whose `Figure` is that
//! older shape, and its figures are converted to [`super::Figure`] with
//! [`Compute::Single`](super::Compute::Single). Delete this file (and declare `mod foundation;`
//! in `figures/mod.rs`) once `foundation.rs` writes `compute: Compute::Single(f)`.

use super::Compute;
pub(super) use super::{FigureError, PlotSpec, Table};

/// A figure with one table for every fidelity, in the shape `foundation.rs` builds.
pub(super) struct Figure {
    pub(super) id: &'static str,
    pub(super) group: &'static str,
    pub(super) caption: &'static str,
    pub(super) compute: fn() -> Result<Table, FigureError>,
    pub(super) check: fn(&Table) -> Result<(), FigureError>,
}

#[path = "foundation.rs"]
mod foundation;

/// The foundation figures, as registry figures.
pub(super) fn figures() -> Vec<super::Figure> {
    foundation::figures()
        .into_iter()
        .map(|f| super::Figure {
            id: f.id,
            group: f.group,
            caption: f.caption,
            compute: Compute::Single(f.compute),
            check: f.check,
        })
        .collect()
}
