//! `granbc sweep`: the scalars of every steady flow over a grid of one or two scene
//! parameters (dotted keys such as `flow.phi_deg`, `vibration.alpha`, `flow.w_top`,
//! `base.theta`).
//!
//! Points are independent solves, run in parallel on the current rayon pool; the collected
//! results keep the grid order and each point is computed by the same deterministic code
//! whatever thread runs it, so the table is byte-identical to a serial run (tested with a
//! one-thread pool).

use crate::app::Application;
use crate::report::{Format, num, to_json};
use crate::scene_io::{SceneDoc, canonical_key, scene_from_table, set_key};
use crate::{CliError, report};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
        };
        to_json(&doc)
    }

    /// The table in `format`.
    ///
    /// # Errors
    /// As [`SweepTable::json`].
    pub fn text(&self, format: Format) -> Result<String, CliError> {
        match format {
            Format::Csv => Ok(self.csv()),
            Format::Json => self.json(),
        }
    }

    /// Writes `sweep.csv` or `sweep.json` into `dir`.
    ///
    /// # Errors
    /// [`CliError::Io`].
    pub fn write(&self, dir: &Path, format: Format) -> Result<Vec<PathBuf>, CliError> {
        let name = match format {
            Format::Csv => "sweep.csv",
            Format::Json => "sweep.json",
        };
        report::write_files(dir, "sweep", &[(name.to_string(), self.text(format)?)])
    }
}
