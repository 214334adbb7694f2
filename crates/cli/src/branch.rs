//! `granbc branch SCENE.toml --param KEY`: the solution family of a scene followed in one of
//! its parameters through its folds by continuation (for `incline`: the hold-up m_t against
//! the free-surface temperature w_top of Fig. 4.8, or the inclination φ), as a table of
//! points with the folds marked, in CSV or JSON, and an SVG plot. The report is
//! application-agnostic; [`crate::app::Application::branch`] fills it.

use crate::CliError;
use crate::app::{AppVisitor, Application};
use crate::report::{Format, num, to_json, write_files};
use crate::scene_io::parse_scene;
use granbc::plot::{self, PlotSpec};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A fold of the family: a turning point of the parameter along it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchFoldReport {
    /// `minimum` or `maximum` of the parameter along the family.
    pub kind: String,
    /// The values at the fold, in [`BranchReport::columns`] order (NaN where not known at
    /// the fold itself; JSON null).
    pub values: Vec<f64>,
}

/// What the branch cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct BranchCost {
    /// Residual evaluations of the continuation.
    pub evaluations: usize,
    /// Solves for the scalars at the points.
    pub solves: usize,
}

/// Everything `granbc branch` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchReport {
    /// The application.
    pub application: String,
    /// The dotted scene key followed (the first column).
    pub parameter: String,
    /// What is held fixed, in words.
    pub fixed: String,
    /// Column names: the parameter, the unknown of the family (e.g. w_top), then the main
    /// scalars of the solution at each point.
    pub columns: Vec<String>,
    /// One row per point, in order along the family (NaN, JSON null, where a scalar could
    /// not be evaluated at that point).
    pub points: Vec<Vec<f64>>,
    /// The folds in order along the family.
    pub folds: Vec<BranchFoldReport>,
    /// How the family ended before its first point and after its last, in words.
    pub ends: [String; 2],
    /// The column plotted on the x axis (log-scaled when `log_x`).
    pub plot_x: usize,
    /// Plot x on a log10 axis.
    pub log_x: bool,
    /// The settings used (the application's).
    pub settings: serde_json::Value,
    /// What it cost.
    pub cost: BranchCost,
}

/// Index of the point nearest a fold, as `fold` column text.
fn fold_marks(r: &BranchReport) -> Vec<String> {
    let mut marks = vec![String::new(); r.points.len()];
    for f in &r.folds {
        let (Some(&p), Some(&x)) = (f.values.first(), f.values.get(r.plot_x)) else {
            continue;
        };
        let nearest = r
            .points
            .iter()
            .enumerate()
            .filter(|(_, row)| row.len() > r.plot_x)
            .min_by(|a, b| {
                let d = |row: &Vec<f64>| (row[0] - p).abs() + (row[r.plot_x] - x).abs() / x.abs().max(1e-300);
                d(a.1).total_cmp(&d(b.1))
            });
        if let Some((i, _)) = nearest {
            marks[i] = format!("near_{}", f.kind);
        }
    }
    marks
}

impl BranchReport {
    /// `branch.csv`: the columns and a `fold` column (`near_minimum` / `near_maximum` at the
    /// point nearest each fold, else empty).
    pub fn csv(&self) -> String {
        let mut s = format!("{},fold\n", self.columns.join(","));
        for (row, mark) in self.points.iter().zip(fold_marks(self)) {
            let cells: Vec<String> = row.iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{},{mark}", cells.join(","));
        }
        s
    }

    /// `folds.csv`: `kind` and the columns at each fold.
    pub fn folds_csv(&self) -> String {
        let mut s = format!("kind,{}\n", self.columns.join(","));
        for f in &self.folds {
            let cells: Vec<String> = f.values.iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{},{}", f.kind, cells.join(","));
        }
        s
    }

    /// `branch.svg`: the parameter against the unknown of the family (log10 axis when
    /// `log_x`), drawn in order along the family; each fold as a short horizontal segment
    /// through it (the family's tangent there: the parameter is stationary at a fold), a
    /// series of its own.
    pub fn svg(&self) -> String {
        let tx = |x: f64| if self.log_x { x.log10() } else { x };
        let nf = self.folds.len();
        let width = 2 + nf;
        let mut rows: Vec<Vec<f64>> = self
            .points
            .iter()
            .filter(|r| r.len() > self.plot_x)
            .map(|r| {
                let mut row = vec![f64::NAN; width];
                row[0] = tx(r[self.plot_x]);
                row[1] = r[0];
                row
            })
            .collect();
        // The tick's half-length: 2 % of the x extent of the family.
        let (xlo, xhi) = rows
            .iter()
            .map(|r| r[0])
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let half = if xhi > xlo { 0.02 * (xhi - xlo) } else { 0.1 };
        let mut ys = vec![(1, self.parameter.clone())];
        for (k, f) in self.folds.iter().enumerate() {
            if let (Some(&p), Some(&x)) = (f.values.first(), f.values.get(self.plot_x)) {
                for dx in [-half, half] {
                    let mut row = vec![f64::NAN; width];
                    row[0] = tx(x) + dx;
                    row[2 + k] = p;
                    rows.push(row);
                }
                ys.push((2 + k, format!("fold {} ({})", k + 1, f.kind)));
            }
        }
        let xname = &self.columns[self.plot_x.min(self.columns.len() - 1)];
        let spec = PlotSpec {
            x: 0,
            ys,
            x_label: if self.log_x {
                format!("log10 {xname}")
            } else {
                xname.clone()
            },
            y_label: self.parameter.clone(),
        };
        plot::render(
            &format!("{} along the family at {}", self.parameter, self.fixed),
            &rows,
            &spec,
        )
    }

    /// The files `--out DIR` writes: `branch.csv` + `folds.csv`, or `branch.json`; with
    /// `plot`, `branch.svg`.
    ///
    /// # Errors
    /// [`CliError::BadValue`] if JSON serialization fails (it cannot for these types).
    pub fn files(&self, format: Format, plot: bool) -> Result<Vec<(String, String)>, CliError> {
        let mut files = match format {
            Format::Csv => vec![
                ("branch.csv".to_string(), self.csv()),
                ("folds.csv".to_string(), self.folds_csv()),
            ],
            Format::Json => vec![("branch.json".to_string(), to_json(self)?)],
        };
        if plot {
            files.push(("branch.svg".into(), self.svg()));
        }
        Ok(files)
    }
}

/// `granbc branch` for the application of the scene.
pub(crate) struct BranchVisit {
    /// The scene text.
    pub text: String,
    /// The key to follow.
    pub param: String,
    /// The folder to write into (None: the table on stdout).
    pub out: Option<PathBuf>,
    /// The format.
    pub format: Format,
    /// Also write the SVG plot.
    pub plot: bool,
}

impl AppVisitor for BranchVisit {
    type Output = Result<Option<String>, CliError>;
    /// The text for stdout (None when the files were written).
    fn visit<A: Application>(self) -> Result<Option<String>, CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        if !A::BRANCH_PARAMS.contains(&self.param.as_str()) {
            return Err(crate::app::unsupported_parameter::<A>(&self.param));
        }
        if self.plot && self.out.is_none() {
            return Err(CliError::Request {
                command: "branch",
                message: "--plot needs --out DIR (plots are files)".into(),
            });
        }
        let report = A::branch(&doc.scene, &self.param)?;
        match self.out {
            Some(dir) => {
                for f in write_files(&dir, "branch", &report.files(self.format, self.plot)?)? {
                    eprintln!("wrote {}", f.display());
                }
                Ok(None)
            }
            None => Ok(Some(match self.format {
                Format::Csv => report.csv(),
                Format::Json => to_json(&report)?,
            })),
        }
    }
}
