//! The figure registry: what each figure computes and which physics it must satisfy.
//!
//! `cargo xtask figures` computes every [`Figure`] here, runs its [`Figure::check`], and writes
//! its table (CSV rounded to [`Table::significant_digits`], JSON with the parameters) and plot.
//! The test `tests/figures.rs` runs the same checks and pins each table with an insta snapshot.

mod ch4a;
mod ch4b;
mod foundation;
pub mod svg;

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

/// What to draw from a table's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Column used as abscissa.
    pub x: usize,
    /// Columns drawn as lines, with their legend labels.
    pub ys: Vec<(usize, String)>,
    /// Axis labels.
    pub x_label: String,
    /// Axis labels.
    pub y_label: String,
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
    /// Computes the table.
    pub compute: fn() -> Result<Table, FigureError>,
    /// The physics the table must satisfy (a limit, a conservation law, a stated trend).
    pub check: fn(&Table) -> Result<(), FigureError>,
}

impl Figure {
    /// Computes the table and runs its check.
    pub fn run(&self) -> Result<Table, FigureError> {
        let t = (self.compute)()?;
        (self.check)(&t)?;
        Ok(t)
    }
}

/// Every figure, in order.
pub fn registry() -> Vec<Figure> {
    let mut figures = foundation::figures();
    figures.extend(ch4a::figures());
    figures.extend(ch4b::figures());
    figures
}
