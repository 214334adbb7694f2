//! `granbc run`: solve one scene and write its result as JSON, CSV, SVG or a text summary.
//!
//! The JSON object is `{ "scene": …, "settings": …, "solutions": [ { "label", "scalars",
//! "profiles": { "Y", "nu", "w", "u" }, "root" } ], "rejected": [ … ] }`: the scene echoed
//! back in the scene format, the solver settings actually used, and every steady flow (a
//! scene can have several, Fig. 4.8), each labelled `#1`, `#2`, … in order of increasing
//! free-surface temperature.

use crate::CliError;
use granbc::plot::{self, PlotSpec};
use incline::{Model, Profiles, RootRecord, Scalars, Scene, SolverRecord, SteadyFlows};
use serde::Serialize;
use solve::ode::Method;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The solver settings a result was computed with (from [`SolverRecord`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// Accuracy preset (`fast`, `default`, `accurate`).
    pub preset: &'static str,
    /// `dormand_prince` or `rk4`.
    pub method: &'static str,
    /// Relative tolerance (Dormand–Prince).
    pub rtol: Option<f64>,
    /// Absolute tolerance (Dormand–Prince).
    pub atol: Option<f64>,
    /// First step (Dormand–Prince; `None`: Hairer's estimate).
    pub initial_step: Option<f64>,
    /// Fixed step (RK4).
    pub step: Option<f64>,
    /// Step budget per integration.
    pub max_steps: usize,
    /// Root finder: tolerance on the unknown.
    pub root_x_tol: f64,
    /// Root finder: tolerance on the residual.
    pub root_f_tol: f64,
    /// Root finder: iteration bound.
    pub root_max_iterations: usize,
    /// ξ-quadrature preset of the bumpy boundary.
    pub xi_preset: &'static str,
    /// Range of the free-surface temperature w_top scanned for roots.
    pub w_top_range: [f64; 2],
    /// Scan points.
    pub scan_points: usize,
    /// Log-spaced scan.
    pub scan_log: bool,
    /// First-pass stride of the adaptive scan.
    pub scan_stride: usize,
    /// Relative (and absolute) tolerance of the scan shots (Dormand–Prince; `None`: the
    /// solver's own settings).
    pub scan_rtol: Option<f64>,
    /// Largest |relative residual| of the global energy balance of a returned solution.
    pub energy_tolerance: f64,
    /// ν at the free surface (§4.3).
    pub nu_top: f64,
    /// Mass fraction below the depth β (§4.3).
    pub mass_fraction: f64,
}

fn preset_name<T: std::fmt::Debug>(p: T) -> &'static str {
    match format!("{p:?}").as_str() {
        "Fast" => "fast",
        "Accurate" => "accurate",
        _ => "default",
    }
}

impl Settings {
    /// The settings of a solver record.
    pub fn from_record(r: &SolverRecord) -> Self {
        let (method, rtol, atol, initial_step, step, max_steps) = match r.ode.method {
            Method::DormandPrince {
                rtol,
                atol,
                initial_step,
                max_steps,
            } => (
                "dormand_prince",
                Some(rtol),
                Some(atol),
                initial_step,
                None,
                max_steps,
            ),
            Method::Rk4 { step, max_steps } => ("rk4", None, None, None, Some(step), max_steps),
        };
        Settings {
            preset: preset_name(r.preset),
            method,
            rtol,
            atol,
            initial_step,
            step,
            max_steps,
            root_x_tol: r.root.x_tol,
            root_f_tol: r.root.f_tol,
            root_max_iterations: r.root.max_iterations,
            xi_preset: preset_name(r.xi_preset),
            w_top_range: [r.w_range.0, r.w_range.1],
            scan_points: r.scan_points,
            scan_log: r.scan_log,
            scan_stride: r.scan_stride,
            scan_rtol: match r.scan_ode.method {
                Method::DormandPrince { rtol, .. } if r.scan_ode != r.ode => Some(rtol),
                _ => None,
            },
            energy_tolerance: r.energy_tolerance,
            nu_top: r.nu_top,
            mass_fraction: r.mass_fraction,
        }
    }

    /// One-line description.
    pub fn line(&self) -> String {
        let method = match (self.rtol, self.atol, self.step) {
            (Some(r), Some(a), _) => format!("Dormand-Prince 5(4), rtol = {r:e}, atol = {a:e}"),
            (_, _, Some(h)) => format!("RK4, step = {h}"),
            _ => self.method.to_string(),
        };
        let scan_tol = self
            .scan_rtol
            .map_or(String::new(), |t| format!(" at rtol {t:e}"));
        format!(
            "preset {}; {method}; root x_tol = {:e}; w_top scanned in [{}, {}] on {} {} points (every {} first){scan_tol}; energy balance to {:e}",
            self.preset,
            self.root_x_tol,
            self.w_top_range[0],
            self.w_top_range[1],
            self.scan_points,
            if self.scan_log { "log-spaced" } else { "uniform" },
            self.scan_stride,
            self.energy_tolerance
        )
    }
}

/// One steady flow of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolutionReport {
    /// `#1`, `#2`, … in order of increasing w_top.
    pub label: String,
    /// β, ṁ, slip, u_top, u_bottom, ū, ν̄, w̄, w_top, w_base, … (names as in the issue).
    pub scalars: Scalars,
    /// ν(Y), w(Y), u(Y) on the scene's profile grid, as arrays `Y`, `nu`, `w`, `u`.
    pub profiles: Profiles,
    /// How the root was found.
    pub root: RootRecord,
}

/// A bracket of the scan whose refinement was rejected.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rejected {
    /// The bracket in w_top (or depth).
    pub bracket: [f64; 2],
    /// Why.
    pub reason: String,
}

/// Everything `granbc run` reports for one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// The scene, echoed back in the scene format.
    pub scene: Scene,
    /// The solver settings used.
    pub settings: Settings,
    /// Every steady flow.
    pub solutions: Vec<SolutionReport>,
    /// Rejected brackets.
    pub rejected: Vec<Rejected>,
}

/// Solves a validated scene: every steady flow, with profiles on the scene's grid.
///
/// # Errors
/// The model and solver errors, mapped to [`CliError`] (e.g. [`CliError::NoSteadyFlow`] with
/// the range searched).
pub fn run_scene(scene: &Scene) -> Result<RunReport, CliError> {
    let model = Model::new(scene)?;
    match model.solve() {
        Ok(flows) => report(scene, &flows),
        Err(e) => {
            let mut err = CliError::from(e);
            if let CliError::NoSteadyFlow { phi_deg, hint, .. } = &mut err
                && *phi_deg > 0.0
            {
                *hint = match crate::range::steady_range(scene, *phi_deg) {
                    Some(r) if (r.lo..=r.hi).contains(phi_deg) => format!(
                        "Flows at neighbouring inclinations exist (steady range at this hold-up about [{:.2}, {:.2}] deg, walking from phi in {} deg steps and bisecting to {} deg); widen solver.w_top_min / solver.w_top_max or raise solver.scan_points.",
                        r.lo,
                        r.hi,
                        crate::range::GRID_STEP_DEG,
                        crate::range::TOLERANCE_DEG
                    ),
                    Some(r) => format!(
                        "phi = {phi_deg} deg is outside the steady range of this scene: at this hold-up steady flows exist for phi in [{:.2}, {:.2}] deg (found walking from phi in {} deg steps, ends bisected to {} deg){}.",
                        r.lo,
                        r.hi,
                        crate::range::GRID_STEP_DEG,
                        crate::range::TOLERANCE_DEG,
                        if *phi_deg > r.hi {
                            "; above it the flow accelerates"
                        } else {
                            ""
                        }
                    ),
                    None => format!(
                        "No inclination on a {} deg grid over (0, 45] has a steady flow at this hold-up; change the material, base, vibration or flow.m_t.",
                        crate::range::GRID_STEP_DEG
                    ),
                };
            }
            Err(err)
        }
    }
}

/// The report of solved flows.
///
/// # Errors
/// Profile-grid errors ([`CliError::OutOfRange`] on `profile.*`).
pub fn report(scene: &Scene, flows: &SteadyFlows) -> Result<RunReport, CliError> {
    let mut solutions = Vec::with_capacity(flows.solutions.len());
    for s in &flows.solutions {
        solutions.push(SolutionReport {
            label: format!("#{}", s.label),
            scalars: s.scalars,
            profiles: s.profiles(scene.profile.points, scene.profile.y_max)?,
            root: s.root,
        });
    }
    Ok(RunReport {
        scene: scene.clone(),
        settings: Settings::from_record(&flows.settings),
        solutions,
        rejected: flows
            .rejected
            .iter()
            .map(|((a, b), r)| Rejected {
                bracket: [*a, *b],
                reason: r.clone(),
            })
            .collect(),
    })
}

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

/// The scalar names in CSV column order (the fields of [`Scalars`]).
pub const SCALAR_COLUMNS: [&str; 14] = [
    "m_t",
    "beta",
    "depth",
    "m_dot",
    "slip",
    "u_top",
    "u_bottom",
    "u_mean",
    "nu_mean",
    "w_mean",
    "w_mass_mean",
    "w_top",
    "w_base",
    "nu_base",
];

/// The scalars in [`SCALAR_COLUMNS`] order.
pub fn scalar_values(s: &Scalars) -> [f64; 14] {
    [
        s.m_t,
        s.beta,
        s.depth,
        s.m_dot,
        s.slip,
        s.u_top,
        s.u_bottom,
        s.u_mean,
        s.nu_mean,
        s.w_mean,
        s.w_mass_mean,
        s.w_top,
        s.w_base,
        s.nu_base,
    ]
}

impl RunReport {
    /// The JSON object (pretty-printed, newline-terminated).
    ///
    /// # Errors
    /// [`CliError::BadValue`] if serialization fails (it cannot for these types).
    pub fn json(&self) -> Result<String, CliError> {
        let mut s = serde_json::to_string_pretty(self).map_err(|e| CliError::BadValue {
            key: ".".into(),
            message: e.to_string(),
            line: None,
        })?;
        s.push('\n');
        Ok(s)
    }

    /// `scalars.csv`: a header, then one row per solution.
    pub fn scalars_csv(&self) -> String {
        let mut s = format!("label,{}\n", SCALAR_COLUMNS.join(","));
        for sol in &self.solutions {
            let cells: Vec<String> = scalar_values(&sol.scalars).iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{},{}", sol.label, cells.join(","));
        }
        s
    }

    /// The profile CSV of solution `i` (`Y,nu,w,u`).
    pub fn profile_csv(&self, i: usize) -> Option<String> {
        let p = &self.solutions.get(i)?.profiles;
        let mut s = String::from("Y,nu,w,u\n");
        for k in 0..p.y.len() {
            let _ = writeln!(
                s,
                "{},{},{},{}",
                num(p.y[k]),
                num(p.nu[k]),
                num(p.w[k]),
                num(p.u[k])
            );
        }
        Some(s)
    }

    /// SVG plots of ν, w and u against Y, one line per solution (file name, SVG text).
    pub fn plots(&self) -> Vec<(String, String)> {
        // A common Y grid: each solution's profile drawn where it exists (NaN beyond its
        // free surface is skipped by the renderer).
        let n = self.scene.profile.points.max(2);
        let top = self
            .solutions
            .iter()
            .filter_map(|s| s.profiles.y.last().copied())
            .fold(0.0_f64, f64::max);
        let specs: [PlotQuantity; 3] = [
            ("nu", "Solid fraction nu(Y)", "nu", |p| &p.nu),
            ("w", "Granular temperature w(Y)", "w", |p| &p.w),
            ("u", "Mean velocity u(Y)", "u", |p| &p.u),
        ];
        let mut out = Vec::new();
        for (stem, title, label, field) in specs {
            let rows: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    let y = top * i as f64 / (n - 1) as f64;
                    let mut row = vec![y];
                    for s in &self.solutions {
                        row.push(interp(&s.profiles.y, field(&s.profiles), y));
                    }
                    row
                })
                .collect();
            let spec = PlotSpec {
                x: 0,
                ys: self
                    .solutions
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (i + 1, s.label.clone()))
                    .collect(),
                x_label: "Y".into(),
                y_label: label.into(),
            };
            out.push((format!("{stem}.svg"), plot::render(title, &rows, &spec)));
        }
        out
    }

    /// A human-readable summary.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        let f = &self.scene.flow;
        let _ = writeln!(
            s,
            "{} steady flow{} at phi = {} deg ({})",
            self.solutions.len(),
            if self.solutions.len() == 1 { "" } else { "s" },
            f.phi_deg,
            if f.phi_deg == 0.0 {
                "horizontal bed"
            } else {
                "incline"
            }
        );
        let _ = writeln!(s, "solver: {}", self.settings.line());
        let _ = writeln!(
            s,
            "{:<6}{}",
            "label",
            SCALAR_COLUMNS
                .iter()
                .map(|c| format!("{c:>13}"))
                .collect::<String>()
        );
        for sol in &self.solutions {
            let _ = writeln!(
                s,
                "{:<6}{}",
                sol.label,
                scalar_values(&sol.scalars)
                    .iter()
                    .map(|v| format!("{:>13.6e}", if *v == 0.0 { 0.0 } else { *v }))
                    .collect::<String>()
            );
        }
        for r in &self.rejected {
            let _ = writeln!(
                s,
                "rejected bracket [{}, {}]: {}",
                r.bracket[0], r.bracket[1], r.reason
            );
        }
        s
    }

    /// Writes the result into `dir` (created if needed): `result.json`, or `scalars.csv` and
    /// `profile_1.csv`, …; with `plot`, `nu.svg`, `w.svg`, `u.svg`. Returns the files written.
    ///
    /// # Errors
    /// [`CliError::Io`].
    pub fn write(&self, dir: &Path, format: Format, plot: bool) -> Result<Vec<PathBuf>, CliError> {
        let mut files: Vec<(String, String)> = Vec::new();
        match format {
            Format::Json => files.push(("result.json".into(), self.json()?)),
            Format::Csv => {
                files.push(("scalars.csv".into(), self.scalars_csv()));
                for i in 0..self.solutions.len() {
                    if let Some(text) = self.profile_csv(i) {
                        files.push((format!("profile_{}.csv", i + 1), text));
                    }
                }
            }
        }
        if plot {
            files.extend(self.plots());
        }
        write_files(dir, &files)
    }
}

/// A plotted profile: file stem, title, axis label and the field.
type PlotQuantity = (
    &'static str,
    &'static str,
    &'static str,
    fn(&Profiles) -> &Vec<f64>,
);

/// Linear interpolation of (xs, ys) at x; NaN outside [xs₀, xs_last].
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let (Some(&first), Some(&last)) = (xs.first(), xs.last()) else {
        return f64::NAN;
    };
    if !(first..=last).contains(&x) {
        return f64::NAN;
    }
    let k = xs.partition_point(|v| *v < x);
    if k == 0 {
        return ys[0];
    }
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    if x1 == x0 {
        y1
    } else {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }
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
