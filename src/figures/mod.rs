//! The figure registry: what each figure computes and which physics it must satisfy.
//!
//! `cargo xtask figures` computes every [`Figure`] here at [`Fidelity::Full`], runs its
//! [`Figure::check`], and writes its table (CSV rounded to [`Table::significant_digits`], JSON
//! with the parameters) and plot ([`crate::plot`]); `cargo xtask figures --check` compares the
//! full tables with the committed CSV files. The test `tests/figures.rs` computes every figure
//! at [`Fidelity::Quick`], runs the same checks and pins each table with an insta snapshot.
//!
//! # Fidelity
//!
//! So that `cargo test` stays fast as figures are added, a figure may compute a cheaper table
//! for the test suite. The rule:
//!
//! - A figure whose table is cheap declares one table for every fidelity,
//!   [`Compute::Single`]: its quick table *is* its full table. The test checks it, snapshots it
//!   under its id and compares it with the committed CSV (so a stale committed figure fails
//!   `cargo test`). Every figure of the foundation and Chapter 4 is of this kind.
//! - A figure whose full table is expensive declares [`Compute::ByFidelity`] and computes a
//!   quick table (coarser grid, fewer points) at [`Fidelity::Quick`]. The test runs its physics
//!   check on the quick table and snapshots it under `<id>.quick`
//!   ([`Figure::snapshot_name`]); it is *not* compared with the committed CSV
//!   ([`Figure::matches_committed`]), which only `cargo xtask figures --check` compares, with the
//!   full table. The check must therefore hold on both tables. Every Chapter 6 figure is of
//!   this kind (each draws on tens to thousands of quasi-steady solves).
//!
//! Figures are grouped by meaning, a file per kind of figure rather than per size: `foundation`
//! (the boundary rates of Chapters 3 and 5), `ch4/` (`beds`, `ranges`, `inclines`,
//! `profiles`) and `ch6/` (`rates`, `histories`, `optimum`, `directions`: the zeroth-order
//! figures, and the profile figures 6.1–6.3, 6.7, 6.14, 6.20, 6.21 with the first-order
//! corrections of §6.4 where `Model::first_order` solves them, zeroth order elsewhere, named in
//! each caption).

mod ch4;
mod ch6;
mod ch7;
mod foundation;

pub use crate::plot::PlotSpec;
use std::fmt::Write as _;

/// Why a figure could not be produced, or failed its physics check.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A library call failed while computing the figure.
    #[error("figure {figure}: {source}")]
    Compute {
        /// Figure id.
        figure: &'static str,
        /// The library error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The computed data violate the physics the figure must show.
    #[error("figure {figure} fails its check: {reason}")]
    Check {
        /// Figure id.
        figure: &'static str,
        /// What failed, with numbers.
        reason: String,
    },
}

impl FigureError {
    pub(crate) fn compute<E: std::error::Error + Send + Sync + 'static>(figure: &'static str, e: E) -> Self {
        FigureError::Compute {
            figure,
            source: Box::new(e),
        }
    }
}

/// A computed figure: a table of numbers with its provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Figure id (file stem).
    pub id: &'static str,
    /// One-line title.
    pub title: &'static str,
    /// Equations behind the numbers.
    pub equations: &'static str,
    /// Parameters that made the table, as (name, value) pairs.
    pub parameters: Vec<(&'static str, String)>,
    /// Column names.
    pub columns: Vec<&'static str>,
    /// Rows of numbers.
    pub rows: Vec<Vec<f64>>,
    /// Significant digits kept in the CSV and snapshot (chosen from the accuracy of the method).
    pub significant_digits: usize,
    /// Values with |x| below this floor are written as 0 (their digits are round-off).
    pub zero_floor: f64,
    /// Plot, if the figure has one.
    pub plot: Option<PlotSpec>,
}

/// Formats `x` with `digits` significant digits (`{:.Ne}`, correctly rounded and
/// libc-independent), writing values below `floor` as 0 and normalising −0.
pub fn format_sig(x: f64, digits: usize, floor: f64) -> String {
    if x.abs() < floor || x == 0.0 {
        return "0".to_string();
    }
    format!("{:.*e}", digits.saturating_sub(1), x)
}

impl Table {
    /// The CSV text (header line of column names, rounded values).
    pub fn csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .map(|v| format_sig(*v, self.significant_digits, self.zero_floor))
                .collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    /// Snapshot text: a provenance header, then the CSV.
    pub fn snapshot_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# {}: {}", self.id, self.title);
        let _ = writeln!(s, "# equations: {}", self.equations);
        let _ = writeln!(
            s,
            "# {} significant digits; |x| < {:e} written as 0",
            self.significant_digits, self.zero_floor
        );
        for (k, v) in &self.parameters {
            let _ = writeln!(s, "# {k} = {v}");
        }
        s.push_str(&self.csv());
        s
    }

    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    /// The values of one column.
    pub fn values(&self, name: &str) -> Vec<f64> {
        match self.column(name) {
            Some(i) => self.rows.iter().map(|r| r[i]).collect(),
            None => Vec::new(),
        }
    }

    /// The SVG of the table's plot ([`crate::plot::render`]), if it has one.
    pub fn svg(&self) -> Option<String> {
        self.plot
            .as_ref()
            .map(|spec| crate::plot::render(self.title, &self.rows, spec))
    }
}

/// How much work a figure's table may take: [`Fidelity::Quick`] for `cargo test`,
/// [`Fidelity::Full`] for `cargo xtask figures` (module docs: the rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fidelity {
    /// The test suite's table: cheap, checked and snapshotted.
    Quick,
    /// The committed table.
    Full,
}

/// How a figure computes its table.
#[derive(Debug, Clone, Copy)]
pub enum Compute {
    /// One table at every fidelity: the quick table is the full table.
    Single(fn() -> Result<Table, FigureError>),
    /// A table per fidelity; the quick table differs from the full one.
    ByFidelity(fn(Fidelity) -> Result<Table, FigureError>),
}

/// A figure of the registry.
#[derive(Debug, Clone, Copy)]
pub struct Figure {
    /// Id, unique; also the file stem.
    pub id: &'static str,
    /// Output group (sub-folder of `figures/`).
    pub group: &'static str,
    /// Caption shown beside the plot.
    pub caption: &'static str,
    /// Computes the table (at a [`Fidelity`], or one table for all).
    pub compute: Compute,
    /// The physics the table must satisfy (a limit, a conservation law, a stated trend), at
    /// every fidelity.
    pub check: fn(&Table) -> Result<(), FigureError>,
}

impl Figure {
    /// Whether the quick table is the full table ([`Compute::Single`]).
    pub fn quick_is_full(&self) -> bool {
        matches!(self.compute, Compute::Single(_))
    }

    /// Computes the table at `fidelity` (no check).
    pub fn table(&self, fidelity: Fidelity) -> Result<Table, FigureError> {
        match self.compute {
            Compute::Single(f) => f(),
            Compute::ByFidelity(f) => f(fidelity),
        }
    }

    /// Computes the table at `fidelity` and runs its check on it.
    pub fn run(&self, fidelity: Fidelity) -> Result<Table, FigureError> {
        let t = self.table(fidelity)?;
        (self.check)(&t)?;
        Ok(t)
    }

    /// The insta snapshot name of the table at `fidelity`: the id, or `<id>.quick` for a quick
    /// table that differs from the full one.
    pub fn snapshot_name(&self, fidelity: Fidelity) -> String {
        if fidelity == Fidelity::Quick && !self.quick_is_full() {
            format!("{}.quick", self.id)
        } else {
            self.id.to_string()
        }
    }

    /// Whether the table at `fidelity` is the one committed under `figures/` (and so is
    /// compared with it): the full table, and the quick one where it is the full one.
    pub fn matches_committed(&self, fidelity: Fidelity) -> bool {
        fidelity == Fidelity::Full || self.quick_is_full()
    }
}

/// Every figure, in order.
pub fn registry() -> Vec<Figure> {
    let mut figures = foundation::figures();
    figures.extend(ch4::figures());
    figures.extend(ch6::figures());
    figures.extend(ch7::figures());
    figures
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dummy(fidelity: Fidelity) -> Result<Table, FigureError> {
        let n = match fidelity {
            Fidelity::Quick => 3,
            Fidelity::Full => 11,
        };
        Ok(Table {
            id: "dummy",
            title: "x^2 on [0, 1]",
            equations: "y = x^2",
            parameters: vec![("points", n.to_string())],
            columns: vec!["x", "y"],
            rows: (0..n)
                .map(|i| {
                    let x = i as f64 / (n - 1) as f64;
                    vec![x, x * x]
                })
                .collect(),
            significant_digits: 6,
            zero_floor: 1e-300,
            plot: None,
        })
    }

    fn dummy_full() -> Result<Table, FigureError> {
        dummy(Fidelity::Full)
    }

    /// y = x² at every row (to one ulp: the table computes x·x) and y(1) = 1.
    fn check_dummy(t: &Table) -> Result<(), FigureError> {
        let ok = t.rows.iter().all(|r| (r[1] - r[0] * r[0]).abs() <= f64::EPSILON)
            && t.rows.last().is_some_and(|r| r[1] == 1.0);
        if ok {
            Ok(())
        } else {
            Err(FigureError::Check {
                figure: "dummy",
                reason: "not x^2".into(),
            })
        }
    }

    /// At least five rows: the quick dummy table fails it, so the check is seen to run on the
    /// quick table.
    fn check_five_rows(t: &Table) -> Result<(), FigureError> {
        if t.rows.len() >= 5 {
            Ok(())
        } else {
            Err(FigureError::Check {
                figure: "dummy",
                reason: format!("{} rows", t.rows.len()),
            })
        }
    }

    fn figure(compute: Compute, check: fn(&Table) -> Result<(), FigureError>) -> Figure {
        Figure {
            id: "dummy",
            group: "test",
            caption: "a dummy",
            compute,
            check,
        }
    }

    #[test]
    fn a_quick_table_that_differs_is_checked_and_snapshotted_apart() {
        let fig = figure(Compute::ByFidelity(dummy), check_dummy);
        assert!(!fig.quick_is_full());
        let quick = fig.run(Fidelity::Quick).unwrap();
        let full = fig.run(Fidelity::Full).unwrap();
        assert_eq!((quick.rows.len(), full.rows.len()), (3, 11));
        assert_ne!(quick.csv(), full.csv());
        assert_eq!(fig.snapshot_name(Fidelity::Quick), "dummy.quick");
        assert_eq!(fig.snapshot_name(Fidelity::Full), "dummy");
        assert!(!fig.matches_committed(Fidelity::Quick));
        assert!(fig.matches_committed(Fidelity::Full));
        // The check runs on the quick table: one that only the full table passes fails there.
        let strict = figure(Compute::ByFidelity(dummy), check_five_rows);
        assert!(matches!(
            strict.run(Fidelity::Quick),
            Err(FigureError::Check { .. })
        ));
        assert!(strict.run(Fidelity::Full).is_ok());
    }

    #[test]
    fn a_single_table_is_its_own_quick_table() {
        let fig = figure(Compute::Single(dummy_full), check_dummy);
        assert!(fig.quick_is_full());
        assert_eq!(fig.snapshot_name(Fidelity::Quick), "dummy");
        assert!(fig.matches_committed(Fidelity::Quick));
        assert_eq!(
            fig.run(Fidelity::Quick).unwrap(),
            fig.run(Fidelity::Full).unwrap()
        );
    }

    #[test]
    fn every_registered_id_is_unique() {
        let mut ids: Vec<_> = registry().iter().map(|f| f.id).collect();
        let n = ids.len();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), n);
    }
}
