//! `granbc sweep`: the scalars of every steady flow over a grid of one or two scene
//! parameters (dotted keys such as `flow.phi_deg`, `vibration.alpha`, `flow.w_top`,
//! `base.theta`).
//!
//! Points are independent solves, run in parallel on the current rayon pool; the collected
//! results keep the grid order and each point is computed by the same deterministic code
//! whatever thread runs it, so the table is byte-identical to a serial run (tested with a
//! one-thread pool).
//!
//! A sweep can also locate where scalars cross zero along the first parameter
//! ([`SweepTable::locate_zeros`], `--zero`): each sign change of a flow's scalar between two
//! neighbouring grid points (same flow label, same number of flows at both) is refined by
//! Brent on the parameter (`solve::root::find_root_from`, the bracket's values from the
//! table), every evaluation a solve of the edited scene. And it can plot chosen scalars against
//! the first parameter ([`SweepTable::plots`], `--plot`), one line per flow label (and per
//! value of the second parameter).

use crate::app::Application;
use crate::report::{Format, num, to_json};
use crate::scene_io::{SceneDoc, canonical_key, scene_from_table, set_key};
use crate::{CliError, report};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use granbc::plot::{self, PlotSpec};
use solve::Preset;
use solve::root::{RootConfig, find_root_from};

/// One swept parameter: `steps` values from `from` to `to` (both included), uniform or
/// log-spaced.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted scene key.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values, [1, 100000].
    pub steps: usize,
    /// Log-spaced (needs `from`, `to` > 0).
    pub log: bool,
}

impl Axis {
    /// The grid values; the last is exactly `to`.
    ///
    /// # Errors
    /// [`CliError::Sweep`] for a non-finite end, zero or too many steps, or a log grid with a
    /// non-positive end.
    pub fn values(&self) -> Result<Vec<f64>, CliError> {
        let k = &self.key;
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err(CliError::Sweep(format!(
                "--from/--to for `{k}` must be finite, got {} and {}",
                self.from, self.to
            )));
        }
        if !(1..=100_000).contains(&self.steps) {
            return Err(CliError::Sweep(format!(
                "--steps for `{k}` = {} is outside the allowed range [1, 100000]",
                self.steps
            )));
        }
        if self.log && !(self.from > 0.0 && self.to > 0.0) {
            return Err(CliError::Sweep(format!(
                "a log-spaced grid for `{k}` needs --from and --to > 0, got {} and {}",
                self.from, self.to
            )));
        }
        let n = self.steps;
        Ok((0..n)
            .map(|i| {
                if i + 1 == n && n > 1 {
                    self.to
                } else if n == 1 {
                    self.from
                } else {
                    let t = i as f64 / (n - 1) as f64;
                    snap(if self.log {
                        (self.from.ln() + t * (self.to.ln() - self.from.ln())).exp()
                    } else {
                        self.from + t * (self.to - self.from)
                    })
                }
            })
            .collect())
    }
}

/// A grid value within 4 ulps of a 12-significant-digit decimal is that decimal: the rounding
/// of exp/ln or of the interpolation (4.999999999999999 for the 5 of 2.5, 5, 10, 20;
/// 0.30000000000000004) is not the user's value. Values farther from such a decimal (e.g.
/// 2.5·2^(1/3)) are kept as computed.
fn snap(v: f64) -> f64 {
    match format!("{v:.11e}").parse::<f64>() {
        Ok(r) if (r - v).abs() <= 4.0 * f64::EPSILON * v.abs() => r,
        _ => v,
    }
}

/// A sweep request.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// One or two axes; with two, the grid is their product (the second varying fastest).
    pub axes: Vec<Axis>,
    /// `(key, total)`: set `key` = total − (value of the first axis) at every point, e.g.
    /// `vibration.vt2` = 3 − V_n² to keep V_t² + V_n² = 3 while V_n² is swept (Figs. 4.3, 4.5).
    pub complement: Option<(String, f64)>,
    /// Keys set equal to the first axis at every point (e.g. `material.e_w` while sweeping
    /// `material.e`, Fig. 4.7).
    pub same: Vec<String>,
}

/// One solution at a sweep point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSolution<S> {
    /// `#1`, `#2`, ….
    pub label: String,
    /// Its scalars.
    pub scalars: S,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint<S> {
    /// The axis values.
    pub params: Vec<f64>,
    /// The solutions, or why there are none (the error message).
    pub outcome: Result<Vec<PointSolution<S>>, String>,
}

/// The result of a sweep of application `A`.
#[derive(Debug)]
pub struct SweepTable<A: Application> {
    /// The canonical dotted keys of the axes.
    pub keys: Vec<String>,
    /// The complement key and total, if any.
    pub complement: Option<(String, f64)>,
    /// The base scene.
    pub scene: A::Scene,
    /// Solver settings of the base scene.
    pub settings: A::Settings,
    /// Points in grid order.
    pub points: Vec<SweepPoint<A::Scalars>>,
    /// The grid's shape: (values of the first axis, values of the second axis, 1 without
    /// one); point `i·shape.1 + j` has the first axis's `i`-th and the second's `j`-th value.
    pub shape: (usize, usize),
    /// The zero crossings, once located ([`SweepTable::locate_zeros`]).
    pub crossings: Option<Crossings>,
}

/// The edited scene of one point.
fn point_scene<A: Application>(
    doc: &SceneDoc<A>,
    spec: &SweepSpec,
    params: &[f64],
) -> Result<A::Scene, CliError> {
    let mut table = doc.table.clone();
    for (axis, v) in spec.axes.iter().zip(params) {
        set_key(&mut table, &axis.key, *v)?;
    }
    if let (Some((key, total)), Some(v)) = (&spec.complement, params.first()) {
        set_key(&mut table, key, total - v)?;
    }
    if let Some(v) = params.first() {
        for key in &spec.same {
            set_key(&mut table, key, *v)?;
        }
    }
    scene_from_table::<A>(&table)
}

fn solve_point<A: Application>(
    doc: &SceneDoc<A>,
    spec: &SweepSpec,
    params: Vec<f64>,
) -> SweepPoint<A::Scalars> {
    let outcome = point_scene(doc, spec, &params)
        .and_then(|scene| Ok(A::solve_point(&scene)?))
        .map(|sols| {
            sols.into_iter()
                .map(|(label, scalars)| PointSolution { label, scalars })
                .collect()
        })
        .map_err(|e| e.to_string());
    SweepPoint { params, outcome }
}

/// Runs the sweep on the current rayon pool (the global one unless called inside
/// `ThreadPool::install`), with a progress bar on stderr when `progress` is set.
///
/// # Errors
/// [`CliError::Sweep`] for a bad grid; a key the scene format does not know, a wrongly typed
/// key or a key conflict at the first point ([`CliError::UnknownKey`], [`CliError::BadValue`],
/// [`CliError::KeyChoice`]). A point without a steady flow is not an error: its row carries
/// the reason.
pub fn run_sweep<A: Application>(
    doc: &SceneDoc<A>,
    spec: &SweepSpec,
    progress: bool,
) -> Result<SweepTable<A>, CliError> {
    if spec.axes.is_empty() || spec.axes.len() > 2 {
        return Err(CliError::Sweep(format!(
            "one or two parameters, got {}",
            spec.axes.len()
        )));
    }
    let grids: Vec<Vec<f64>> = spec.axes.iter().map(Axis::values).collect::<Result<_, _>>()?;
    let mut points: Vec<Vec<f64>> = Vec::new();
    match grids.as_slice() {
        [a] => points.extend(a.iter().map(|v| vec![*v])),
        [a, b] => {
            for x in a {
                points.extend(b.iter().map(|y| vec![*x, *y]));
            }
        }
        _ => {}
    }
    // A key the format does not know, or that conflicts with the scene, fails every point:
    // report it once instead of as a table of errors.
    if let Some(first) = points.first()
        && let Err(
            e @ (CliError::UnknownKey { .. }
            | CliError::BadValue { .. }
            | CliError::KeyChoice { .. }
            | CliError::Syntax { .. }),
        ) = point_scene(doc, spec, first)
    {
        return Err(e);
    }
    let settings = A::settings(&doc.scene)?;
    let bar = if progress {
        let bar = indicatif::ProgressBar::new(points.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points, {elapsed} elapsed, eta {eta}",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let results: Vec<SweepPoint<A::Scalars>> = points
        .into_par_iter()
        .map(|p| {
            let r = solve_point(doc, spec, p);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    Ok(SweepTable {
        keys: spec
            .axes
            .iter()
            .map(|a| canonical_key(&doc.table, &a.key))
            .collect(),
        complement: spec
            .complement
            .as_ref()
            .map(|(k, t)| (canonical_key(&doc.table, k), *t)),
        scene: doc.scene.clone(),
        settings,
        points: results,
        shape: (
            grids.first().map_or(0, Vec::len),
            grids.get(1).map_or(1, Vec::len),
        ),
        crossings: None,
    })
}

/// A CSV cell holding free text.
fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

#[derive(Serialize)]
struct JsonPoint<'a, S> {
    params: serde_json::Map<String, serde_json::Value>,
    solutions: &'a [PointSolution<S>],
    error: Option<&'a str>,
}

#[derive(Serialize)]
struct JsonSweep<'a, Sc, Se, S> {
    scene: &'a Sc,
    settings: &'a Se,
    parameters: &'a [String],
    complement: Option<serde_json::Value>,
    points: Vec<JsonPoint<'a, S>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    crossings: Option<&'a Crossings>,
}

impl<A: Application> SweepTable<A> {
    /// When every point failed: a summary of the failures (how many points, and each distinct
    /// reason with its count, most frequent first); `None` when a point has a solution.
    pub fn failure_summary(&self) -> Option<String> {
        if self.points.is_empty() || self.points.iter().any(|p| p.outcome.is_ok()) {
            return None;
        }
        let mut reasons: Vec<(&str, usize)> = Vec::new();
        for p in &self.points {
            if let Err(e) = &p.outcome {
                match reasons.iter_mut().find(|(r, _)| *r == e.as_str()) {
                    Some((_, n)) => *n += 1,
                    None => reasons.push((e.as_str(), 1)),
                }
            }
        }
        reasons.sort_by_key(|r| std::cmp::Reverse(r.1));
        let mut s = format!(
            "no point of the sweep has a solution ({} points)",
            self.points.len()
        );
        for (r, n) in reasons {
            let _ = write!(s, "\n  {n} × {r}");
        }
        Some(s)
    }

    /// The CSV table: the axis keys, `label`, the scalars and `error`; one row per solution
    /// (a point with several flows has several rows), one row with the error for a point with
    /// none.
    pub fn csv(&self) -> String {
        let mut s = format!(
            "{},label,{},error\n",
            self.keys.join(","),
            A::SCALAR_COLUMNS.join(",")
        );
        for p in &self.points {
            let params: Vec<String> = p.params.iter().map(|v| num(*v)).collect();
            match &p.outcome {
                Ok(sols) => {
                    for sol in sols {
                        let cells: Vec<String> =
                            A::scalar_values(&sol.scalars).iter().map(|v| num(*v)).collect();
                        let _ = writeln!(s, "{},{},{},", params.join(","), sol.label, cells.join(","));
                    }
                }
                Err(e) => {
                    let _ = writeln!(
                        s,
                        "{},,{}{}",
                        params.join(","),
                        ",".repeat(A::SCALAR_COLUMNS.len()),
                        quote(e)
                    );
                }
            }
        }
        s
    }

    /// The JSON object: base scene, settings, parameter keys and every point with its
    /// solutions (label and scalars) or its error.
    ///
    /// # Errors
    /// [`CliError::BadValue`] if serialization fails (it cannot for these types).
    pub fn json(&self) -> Result<String, CliError> {
        let points = self
            .points
            .iter()
            .map(|p| {
                let mut params = serde_json::Map::new();
                for (k, v) in self.keys.iter().zip(&p.params) {
                    params.insert(k.clone(), serde_json::json!(v));
                }
                let (solutions, error): (&[PointSolution<A::Scalars>], Option<&str>) = match &p.outcome {
                    Ok(s) => (s, None),
                    Err(e) => (&[], Some(e)),
                };
                JsonPoint {
                    params,
                    solutions,
                    error,
                }
            })
            .collect();
        let doc = JsonSweep {
            scene: &self.scene,
            settings: &self.settings,
            parameters: &self.keys,
            complement: self
                .complement
                .as_ref()
                .map(|(k, t)| serde_json::json!({ "key": k, "total_minus_first_parameter": t })),
            points,
            crossings: self.crossings.as_ref(),
        };
        to_json(&doc)
    }

    /// The table in `format`; with located crossings, the CSV is followed by a blank line, a
    /// `#` line giving the root finder's settings and the crossings table
    /// ([`Crossings::csv`]), and the JSON object has a `crossings` member.
    ///
    /// # Errors
    /// As [`SweepTable::json`].
    pub fn text(&self, format: Format) -> Result<String, CliError> {
        match format {
            Format::Csv => {
                let mut s = self.csv();
                if let Some(c) = &self.crossings {
                    let _ = write!(s, "\n# {}\n{}", c.heading(), c.csv());
                }
                Ok(s)
            }
            Format::Json => self.json(),
        }
    }

    /// Writes `sweep.csv` or `sweep.json` into `dir` (and `crossings.csv` when crossings were
    /// located).
    ///
    /// # Errors
    /// [`CliError::Io`].
    pub fn write(&self, dir: &Path, format: Format) -> Result<Vec<PathBuf>, CliError> {
        self.write_with(dir, format, None)
    }

    /// [`Self::write`], and with `plot` the SVG plots of those scalar columns
    /// ([`Self::plots`]); every file through [`report::write_files`] (atomic, stale files of
    /// an earlier sweep removed).
    ///
    /// # Errors
    /// [`CliError::Io`]; [`CliError::Sweep`] for a column that is not a scalar.
    pub fn write_with(
        &self,
        dir: &Path,
        format: Format,
        plot: Option<&[String]>,
    ) -> Result<Vec<PathBuf>, CliError> {
        let name = match format {
            Format::Csv => "sweep.csv",
            Format::Json => "sweep.json",
        };
        let table = match format {
            Format::Csv => self.csv(),
            Format::Json => self.json()?,
        };
        let mut files = vec![(name.to_string(), table)];
        if let Some(c) = &self.crossings {
            files.push(("crossings.csv".into(), format!("# {}\n{}", c.heading(), c.csv())));
        }
        if let Some(columns) = plot {
            files.extend(self.plots(columns)?);
        }
        report::write_files(dir, "sweep", &files)
    }

    /// The number of values of the second axis (1 for a one-parameter sweep).
    fn second_count(&self) -> usize {
        self.shape.1.max(1)
    }

    /// The default columns of `--plot`: the first four scalar columns whose values are not
    /// the same at every solution of the sweep (a column held fixed, e.g. the hold-up of a
    /// sweep at fixed m_t, says nothing as a line).
    pub fn default_plot_columns(&self) -> Vec<String> {
        let values: Vec<Vec<f64>> = self
            .points
            .iter()
            .filter_map(|p| p.outcome.as_ref().ok())
            .flatten()
            .map(|s| A::scalar_values(&s.scalars))
            .collect();
        A::SCALAR_COLUMNS
            .iter()
            .enumerate()
            .filter(|(c, _)| {
                let mut finite = values.iter().map(|v| v[*c]).filter(|v| v.is_finite());
                finite.next().is_some_and(|first| finite.any(|v| v != first))
            })
            .take(4)
            .map(|(_, name)| (*name).to_string())
            .collect()
    }

    /// SVG plots (`plot_<column>.svg`, rendered by `granbc::plot`) of each scalar column
    /// against the first parameter: one line per flow label, and with a second parameter one
    /// line per (label, second-parameter value). A label is drawn where the point has a flow
    /// of that label (labels count flows in order of the application's own, so a label can
    /// jump between flows where the number of flows changes). A column without a finite value
    /// gives no file.
    ///
    /// # Errors
    /// [`CliError::Sweep`] for a column that is not a scalar column of the application.
    pub fn plots(&self, columns: &[String]) -> Result<Vec<(String, String)>, CliError> {
        let cols: Vec<(usize, &str)> = columns
            .iter()
            .map(|c| column_index::<A>(c, "--plot-y").map(|i| (i, c.as_str())))
            .collect::<Result<_, _>>()?;
        let n2 = self.second_count();
        let n1 = self.points.len() / n2;
        // The lines: for each second-parameter value, the labels in order of first appearance,
        // sorted as numbers (#2 before #10).
        let mut lines: Vec<(usize, String)> = Vec::new();
        for j in 0..n2 {
            let mut labels: Vec<String> = Vec::new();
            for i in 0..n1 {
                if let Ok(sols) = &self.points[i * n2 + j].outcome {
                    for s in sols {
                        if !labels.contains(&s.label) {
                            labels.push(s.label.clone());
                        }
                    }
                }
            }
            labels.sort_by(|a, b| (a.len(), a).cmp(&(b.len(), b)));
            lines.extend(labels.into_iter().map(|l| (j, l)));
        }
        let second_name = self.keys.get(1).map(|k| k.rsplit('.').next().unwrap_or(k));
        let mut out = Vec::new();
        for (c, name) in cols {
            let rows: Vec<Vec<f64>> = (0..n1)
                .map(|i| {
                    let mut row = vec![self.points[i * n2].params[0]];
                    for (j, label) in &lines {
                        let v = match &self.points[i * n2 + j].outcome {
                            Ok(sols) => sols
                                .iter()
                                .find(|s| &s.label == label)
                                .map_or(f64::NAN, |s| A::scalar_values(&s.scalars)[c]),
                            Err(_) => f64::NAN,
                        };
                        row.push(v);
                    }
                    row
                })
                .collect();
            let ys: Vec<(usize, String)> = lines
                .iter()
                .enumerate()
                .filter(|(k, _)| rows.iter().any(|r| r[k + 1].is_finite()))
                .map(|(k, (j, label))| {
                    let legend = match (second_name, self.points[*j].params.get(1)) {
                        (Some(n), Some(v)) => format!("{label}, {n} = {}", num(*v)),
                        _ => label.clone(),
                    };
                    (k + 1, legend)
                })
                .collect();
            if ys.is_empty() {
                continue;
            }
            let spec = PlotSpec {
                x: 0,
                ys,
                x_label: self.keys[0].clone(),
                y_label: name.to_string(),
            };
            let title = format!("{name} against {}", self.keys[0]);
            out.push((format!("plot_{name}.svg"), plot::render(&title, &rows, &spec)));
        }
        Ok(out)
    }

    /// Locates the zero crossings of `request.scalars` along the first parameter
    /// ([`Crossings`]) and stores them in [`Self::crossings`]. For each value of the second
    /// parameter (if any) and each pair of neighbouring grid points:
    /// - with the same number of flows at both, each label whose scalar changes sign
    ///   (`(v_i < 0) != (v_{i+1} < 0)`, as `incline::range::sign_change`) is refined by Brent on
    ///   the parameter, each evaluation a solve of the edited scene; an evaluation with another
    ///   number of flows stops it ([`CrossingStatus::Failed`], saying so);
    /// - with different numbers of flows (or a point without a flow next to one with flows), no
    ///   label is paired across the change: one [`CrossingStatus::Unpaired`] row per scalar
    ///   says what changed.
    ///
    /// Brackets are refined in parallel and collected in table order (deterministic).
    ///
    /// # Errors
    /// [`CliError::Sweep`] for a bad request ([`ZeroRequest::validate`]).
    pub fn locate_zeros(
        &mut self,
        doc: &SceneDoc<A>,
        spec: &SweepSpec,
        request: &ZeroRequest,
    ) -> Result<(), CliError> {
        let cols = request.validate::<A>()?;
        let n2 = self.second_count();
        let n1 = self.points.len() / n2;
        let key = &self.keys[0];
        let mut tasks: Vec<Task> = Vec::new();
        for j in 0..n2 {
            for i in 0..n1.saturating_sub(1) {
                let (p, q) = (&self.points[i * n2 + j], &self.points[(i + 1) * n2 + j]);
                let grid = [p.params[0], q.params[0]];
                let second = p.params.get(1).copied();
                let count =
                    |o: &Result<Vec<PointSolution<A::Scalars>>, String>| o.as_ref().map_or(0, Vec::len);
                let (np, nq) = (count(&p.outcome), count(&q.outcome));
                if np != nq {
                    let why = |o: &Result<Vec<PointSolution<A::Scalars>>, String>, x: f64| match o {
                        Ok(s) => format!("{} flow{} at {key} = {}", s.len(), plural(s.len()), num(x)),
                        Err(e) => format!("no flow at {key} = {} ({e})", num(x)),
                    };
                    let note = format!(
                        "{}, {}: the number of flows changes, so no flow is paired across this interval",
                        why(&p.outcome, grid[0]),
                        why(&q.outcome, grid[1])
                    );
                    for (_, name) in &cols {
                        tasks.push(Task::Unpaired {
                            scalar: name.clone(),
                            second,
                            grid,
                            flows: [np, nq],
                            note: note.clone(),
                        });
                    }
                    continue;
                }
                let (Ok(sp), Ok(sq)) = (&p.outcome, &q.outcome) else {
                    continue;
                };
                for (c, name) in &cols {
                    for (k, (a, b)) in sp.iter().zip(sq).enumerate() {
                        let va = A::scalar_values(&a.scalars)[*c];
                        let vb = A::scalar_values(&b.scalars)[*c];
                        if va.is_finite() && vb.is_finite() && (va < 0.0) != (vb < 0.0) {
                            tasks.push(Task::Refine {
                                scalar: name.clone(),
                                column: *c,
                                index: k,
                                label: a.label.clone(),
                                flows: np,
                                second,
                                grid,
                                values: [va, vb],
                            });
                        }
                    }
                }
            }
        }
        let rows: Vec<ZeroCrossing> = tasks
            .into_par_iter()
            .map(|t| t.run(doc, spec, key, &request.config))
            .collect();
        self.crossings = Some(Crossings {
            parameter: key.clone(),
            second_parameter: self.keys.get(1).cloned(),
            scalars: cols.into_iter().map(|(_, n)| n).collect(),
            config: request.config,
            rows,
        });
        Ok(())
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// The index of a scalar column of `A`.
fn column_index<A: Application>(name: &str, option: &str) -> Result<usize, CliError> {
    A::SCALAR_COLUMNS.iter().position(|c| *c == name).ok_or_else(|| {
        CliError::Sweep(format!(
            "{option} `{name}` is not a scalar column; one of {}",
            A::SCALAR_COLUMNS.join(", ")
        ))
    })
}

/// Settings of the zero-crossing refinement of `sweep --zero`: Brent's method on the first
/// parameter (`solve::root`), every evaluation one solve of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ZeroConfig {
    /// Brent stops when its bracket's half-width is at most `x_tol·max(1, |x|)` (absolute
    /// below |x| = 1, relative above; `solve::root::RootConfig::x_tol`), in [1e-15, 0.1].
    pub x_tol: f64,
    /// Bound on Brent's iterations per crossing (each one solve), [1, 1000].
    pub max_iterations: usize,
}

impl ZeroConfig {
    /// x_tol 1e-4 / 1e-6 / 1e-8 (Fast / Default / Accurate; the scalars of a solve are
    /// accurate to about 1e-8 relative, so a tighter x_tol only chases solver noise), at most
    /// 100 iterations (Brent needs about 10 on a smooth scalar).
    pub fn preset(p: Preset) -> Self {
        ZeroConfig {
            x_tol: match p {
                Preset::Fast => 1e-4,
                Preset::Default => 1e-6,
                Preset::Accurate => 1e-8,
            },
            max_iterations: 100,
        }
    }

    /// Checks the settings.
    ///
    /// # Errors
    /// [`CliError::Sweep`] naming the option and its allowed range.
    pub fn validate(&self) -> Result<(), CliError> {
        if !(1e-15..=0.1).contains(&self.x_tol) {
            return Err(CliError::Sweep(format!(
                "--zero-tol = {} is outside the allowed range [1e-15, 0.1]",
                self.x_tol
            )));
        }
        if !(1..=1000).contains(&self.max_iterations) {
            return Err(CliError::Sweep(format!(
                "--zero-max-iterations = {} is outside the allowed range [1, 1000]",
                self.max_iterations
            )));
        }
        Ok(())
    }

    fn root(&self) -> RootConfig {
        RootConfig {
            x_tol: self.x_tol,
            f_tol: 0.0,
            max_iterations: self.max_iterations,
        }
    }
}

impl Default for ZeroConfig {
    /// [`ZeroConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// What `sweep --zero` asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroRequest {
    /// Scalar columns of the application (e.g. `u_bottom`), at least one.
    pub scalars: Vec<String>,
    /// The root finder's settings.
    pub config: ZeroConfig,
}

impl ZeroRequest {
    /// Checks the request against application `A`: every name a scalar column, no name twice,
    /// and the settings; returns (column index, name) each.
    ///
    /// # Errors
    /// [`CliError::Sweep`] naming the bad option.
    pub fn validate<A: Application>(&self) -> Result<Vec<(usize, String)>, CliError> {
        self.config.validate()?;
        if self.scalars.is_empty() {
            return Err(CliError::Sweep("--zero needs at least one scalar column".into()));
        }
        let mut cols: Vec<(usize, String)> = Vec::with_capacity(self.scalars.len());
        for name in &self.scalars {
            let c = column_index::<A>(name, "--zero")?;
            if cols.iter().any(|(k, _)| *k == c) {
                return Err(CliError::Sweep(format!("--zero `{name}` is given twice")));
            }
            cols.push((c, name.clone()));
        }
        Ok(cols)
    }
}

/// What happened at one interval of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossingStatus {
    /// Brent converged: the crossing is in `bracket`.
    Found,
    /// The scalar changes sign but Brent stopped (the note says why).
    Failed,
    /// The number of flows differs at the two grid points: nothing is paired.
    Unpaired,
}

impl CrossingStatus {
    fn as_str(self) -> &'static str {
        match self {
            CrossingStatus::Found => "found",
            CrossingStatus::Failed => "failed",
            CrossingStatus::Unpaired => "unpaired",
        }
    }
}

/// One row of the crossings table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZeroCrossing {
    /// The scalar column.
    pub scalar: String,
    /// The flow label (`#1`, …); `None` for [`CrossingStatus::Unpaired`].
    pub label: Option<String>,
    /// The second parameter's value, in a two-parameter sweep.
    pub second: Option<f64>,
    /// The neighbouring grid values of the first parameter that bracket the sign change.
    pub grid: [f64; 2],
    /// The scalar at the two grid values (`None` when unpaired).
    pub grid_values: Option<[f64; 2]>,
    /// The number of flows at the two grid values.
    pub flows: [usize; 2],
    /// The parameter value of the crossing (Brent's estimate, the end of `bracket` with the
    /// smaller |scalar|).
    pub param: Option<f64>,
    /// The scalar there.
    pub residual: Option<f64>,
    /// Brent's final bracket (ordered), containing the sign change: its width bounds the
    /// error of `param`.
    pub bracket: Option<[f64; 2]>,
    /// Brent's iterations.
    pub iterations: usize,
    /// Solves spent on the refinement (the grid points' own solves not counted).
    pub evaluations: usize,
    /// What happened.
    pub status: CrossingStatus,
    /// Why, for a failed or unpaired row.
    pub note: String,
}

/// The zero crossings of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossings {
    /// The canonical key of the first parameter (the one refined).
    pub parameter: String,
    /// The second parameter, in a two-parameter sweep.
    pub second_parameter: Option<String>,
    /// The scalar columns asked for.
    pub scalars: Vec<String>,
    /// The root finder's settings used.
    pub config: ZeroConfig,
    /// One row per sign change found (found or failed) and per unpaired interval and scalar,
    /// in grid order.
    pub rows: Vec<ZeroCrossing>,
}

impl Crossings {
    /// A one-line statement of what was computed and with which settings.
    pub fn heading(&self) -> String {
        format!(
            "zero crossings of {} in {} (Brent on the parameter to x_tol = {:e}: final bracket half-width <= x_tol*max(1, |x|); at most {} iterations); {} row{}",
            self.scalars.join(", "),
            self.parameter,
            self.config.x_tol,
            self.config.max_iterations,
            self.rows.len(),
            plural(self.rows.len())
        )
    }

    /// The CSV table: `{parameter},label,scalar,[{second},]grid_lo,grid_hi,value_lo,
    /// value_hi,flows_lo,flows_hi,bracket_lo,bracket_hi,residual,iterations,evaluations,
    /// status,note`; the first column is the crossing's parameter value (empty when none).
    pub fn csv(&self) -> String {
        let second = self
            .second_parameter
            .as_ref()
            .map_or(String::new(), |k| format!("{k},"));
        let mut s = format!(
            "{},label,scalar,{second}grid_lo,grid_hi,value_lo,value_hi,flows_lo,flows_hi,bracket_lo,bracket_hi,residual,iterations,evaluations,status,note\n",
            self.parameter
        );
        let opt = |v: Option<f64>| v.map_or(String::new(), num);
        for r in &self.rows {
            let second = match (&self.second_parameter, r.second) {
                (Some(_), v) => format!("{},", opt(v)),
                (None, _) => String::new(),
            };
            let _ = writeln!(
                s,
                "{},{},{},{second}{},{},{},{},{},{},{},{},{},{},{},{},{}",
                opt(r.param),
                r.label.as_deref().unwrap_or(""),
                r.scalar,
                num(r.grid[0]),
                num(r.grid[1]),
                opt(r.grid_values.map(|v| v[0])),
                opt(r.grid_values.map(|v| v[1])),
                r.flows[0],
                r.flows[1],
                opt(r.bracket.map(|b| b[0])),
                opt(r.bracket.map(|b| b[1])),
                opt(r.residual),
                r.iterations,
                r.evaluations,
                r.status.as_str(),
                if r.note.is_empty() {
                    String::new()
                } else {
                    quote(&r.note)
                }
            );
        }
        s
    }
}

/// One interval of the grid to report.
enum Task {
    Refine {
        scalar: String,
        column: usize,
        index: usize,
        label: String,
        flows: usize,
        second: Option<f64>,
        grid: [f64; 2],
        values: [f64; 2],
    },
    Unpaired {
        scalar: String,
        second: Option<f64>,
        grid: [f64; 2],
        flows: [usize; 2],
        note: String,
    },
}

impl Task {
    fn run<A: Application>(
        self,
        doc: &SceneDoc<A>,
        spec: &SweepSpec,
        key: &str,
        cfg: &ZeroConfig,
    ) -> ZeroCrossing {
        match self {
            Task::Unpaired {
                scalar,
                second,
                grid,
                flows,
                note,
            } => ZeroCrossing {
                scalar,
                label: None,
                second,
                grid,
                grid_values: None,
                flows,
                param: None,
                residual: None,
                bracket: None,
                iterations: 0,
                evaluations: 0,
                status: CrossingStatus::Unpaired,
                note,
            },
            Task::Refine {
                scalar,
                column,
                index,
                label,
                flows,
                second,
                grid,
                values,
            } => {
                let mut evaluations = 0usize;
                let f = |x: f64| -> Result<f64, String> {
                    evaluations += 1;
                    let params: Vec<f64> = std::iter::once(x).chain(second).collect();
                    let scene = point_scene(doc, spec, &params).map_err(|e| e.to_string())?;
                    let sols = A::solve_point(&scene).map_err(|e| format!("at {key} = {}: {e}", num(x)))?;
                    if sols.len() != flows {
                        return Err(format!(
                            "{} flow{} at {key} = {} inside the bracket, {flows} at its ends: a flow appears or vanishes there, so {label} is not followed",
                            sols.len(),
                            plural(sols.len()),
                            num(x)
                        ));
                    }
                    Ok(A::scalar_values(&sols[index].1)[column])
                };
                let result = find_root_from(f, (grid[0], values[0]), (grid[1], values[1]), &cfg.root());
                let mut row = ZeroCrossing {
                    scalar,
                    label: Some(label),
                    second,
                    grid,
                    grid_values: Some(values),
                    flows: [flows, flows],
                    param: None,
                    residual: None,
                    bracket: None,
                    iterations: 0,
                    evaluations,
                    status: CrossingStatus::Failed,
                    note: String::new(),
                };
                match result {
                    Ok(r) => {
                        row.param = Some(r.x);
                        row.residual = Some(r.f);
                        row.bracket = Some([r.bracket.0, r.bracket.1]);
                        row.iterations = r.iterations;
                        row.status = CrossingStatus::Found;
                    }
                    Err(e) => row.note = e.to_string(),
                }
                row
            }
        }
    }
}
