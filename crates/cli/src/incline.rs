//! The `incline` application (Chapter 4): steady flows on vibrating bumpy beds and inclines.
//!
//! `granbc run` writes `{ "scene": …, "settings": …, "solutions": [ { "label", "scalars",
//! "profiles": { "Y", "nu", "w", "u" }, "root" } ], "rejected": [ … ] }`: the scene echoed
//! back in the scene format, the solver settings actually used, and every steady flow (a
//! scene can have several, Fig. 4.8), each labelled `#1`, `#2`, … in order of increasing
//! free-surface temperature.

use crate::CliError;
use crate::app::{AppError, Application, ErrorKind, Report};
use crate::report::{Format, num, to_json};
use granbc::boundary::spec::SpecError;
use granbc::plot::{self, PlotSpec};
use incline::scene::{MethodName, PresetName};
use incline::{InclineError, Model, Profiles, RootRecord, Scalars, Scene, SolverRecord, SteadyFlows};
use serde::Serialize;
use solve::ode::Method;
use std::fmt::Write as _;

/// The Chapter 4 application.
#[derive(Debug, Clone, Copy)]
pub struct Incline;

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
                MethodName::DormandPrince.as_str(),
                Some(rtol),
                Some(atol),
                initial_step,
                None,
                max_steps,
            ),
            Method::Rk4 { step, max_steps } => {
                (MethodName::Rk4.as_str(), None, None, None, Some(step), max_steps)
            }
        };
        Settings {
            preset: r.preset.as_str(),
            method,
            rtol,
            atol,
            initial_step,
            step,
            max_steps,
            root_x_tol: r.root.x_tol,
            root_f_tol: r.root.f_tol,
            root_max_iterations: r.root.max_iterations,
            xi_preset: PresetName::from_quad(r.xi_preset).as_str(),
            w_top_range: [r.w_range.0, r.w_range.1],
            scan_points: r.scan.points,
            scan_log: r.scan.log,
            scan_stride: r.scan.stride,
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
/// The model and solver errors as [`CliError`]s; no steady flow is [`CliError::NoSolution`]
/// with the range searched and, on an incline, the steady range in φ around the scene's.
///
/// A solve that runs longer than [`PROGRESS_INTERVAL`] prints a progress line to stderr every
/// [`PROGRESS_INTERVAL`] (terminal or not: a log of a long run shows it is alive), with the
/// time and evaluations spent against `solver.budget`.
pub fn run_scene(scene: &Scene) -> Result<RunReport, CliError> {
    let model = Model::new(scene)?.with_progress(std::sync::Arc::new(print_progress), PROGRESS_INTERVAL);
    match model.solve() {
        Ok(flows) => report(scene, &flows),
        Err(e) => {
            let hint = no_flow_hint(&model, &e);
            let mut err = CliError::from(e);
            if let (CliError::NoSolution { hint: h, .. }, Some(hint)) = (&mut err, hint) {
                *h = hint;
            }
            Err(err)
        }
    }
}

/// The least time between two progress lines of a long run (and before the first).
pub const PROGRESS_INTERVAL: std::time::Duration = std::time::Duration::from_secs(2);

/// One progress line of a long solve on stderr.
fn print_progress(p: &incline::ProgressReport) {
    eprintln!(
        "granbc: still solving after {:.1} s (solver.budget.seconds = {}): {:.3e} of {:.3e} right-hand-side evaluations (solver.budget.evaluations), integrating at depth {:.6}",
        p.elapsed.as_secs_f64(),
        p.max_seconds,
        p.evaluations as f64,
        p.max_evaluations as f64,
        p.depth
    );
}

/// What a user can do when a scene has no steady flow in the range searched: on an incline,
/// the steady range in φ at the scene's hold-up ([`incline::range::steady_range`]).
fn no_flow_hint(model: &Model, e: &InclineError) -> Option<String> {
    use incline::range::{EndKind, RangeConfig, RangeError, steady_range};
    // Only where the physics has no flow: a failing integration (a step budget, an
    // underflowing step) says so itself, and no φ walk would help.
    let (InclineError::NoSteadyState { phi_deg, .. }
    | InclineError::NoEvaluablePoint { phi_deg, .. }
    | InclineError::AllRejected { phi_deg, .. }) = *e
    else {
        return None;
    };
    if !e.is_no_flow() {
        return None;
    }
    if phi_deg <= 0.0 {
        return Some(
            "The vibration cannot hold this bed in a steady thermalized state in that range; widen solver.scan.w_top_min / solver.scan.w_top_max or change the vibration."
                .into(),
        );
    }
    let cfg = RangeConfig::default();
    let step = cfg.grid_step_deg;
    // The final bisection bracket is at most 2·x_tol·max(1, φ) ≤ 2·x_tol·45 wide.
    let tol = 2.0 * cfg.edge.x_tol * cfg.phi_max_deg;
    // An end at the edge of the searched interval has flows there: the range may go on.
    let open = |r: &incline::range::SteadyRange| {
        if r.lo.kind == EndKind::GridEnd || r.hi.kind == EndKind::GridEnd {
            format!(
                " (flows up to the end of the search [{}, {}] deg)",
                cfg.phi_min_deg, cfg.phi_max_deg
            )
        } else {
            String::new()
        }
    };
    Some(match steady_range(model, phi_deg, &cfg) {
        Ok(r) if (r.lo.phi_deg..=r.hi.phi_deg).contains(&phi_deg) => format!(
            "Flows at neighbouring inclinations exist (steady range at this hold-up about [{:.2}, {:.2}] deg, walking from phi in {step} deg steps and bisecting each end to a {tol:.3} deg bracket); widen solver.scan.w_top_min / solver.scan.w_top_max or raise solver.scan.points.",
            r.lo.phi_deg, r.hi.phi_deg,
        ),
        Ok(r) => format!(
            "phi = {phi_deg} deg is outside the steady range of this scene: at this hold-up steady flows exist for phi in [{:.2}, {:.2}] deg{} (found walking from phi in {step} deg steps, each end bisected to a {tol:.3} deg bracket){}.",
            r.lo.phi_deg,
            r.hi.phi_deg,
            open(&r),
            if phi_deg > r.hi.phi_deg {
                "; above it the flow accelerates"
            } else {
                ""
            }
        ),
        Err(RangeError::NoFlowOnGrid {
            step_deg,
            from_deg,
            to_deg,
            ..
        }) => format!(
            "No inclination on a {step_deg} deg grid over [{from_deg}, {to_deg}] deg has a steady flow at this hold-up; change the material, base, vibration or flow.m_t."
        ),
        Err(er) => format!("The steady range in phi at this hold-up could not be determined: {er}."),
    })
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
                reason: r.to_string(),
            })
            .collect(),
    })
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
        to_json(self)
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
}

impl Report for RunReport {
    fn summary(&self) -> String {
        RunReport::summary(self)
    }

    fn csv(&self) -> String {
        self.scalars_csv()
    }

    /// `result.json`, or `scalars.csv` and `profile_1.csv`, …; with `plot`, `nu.svg`,
    /// `w.svg`, `u.svg`.
    fn files(&self, format: Format, plot: bool) -> Result<Vec<(String, String)>, CliError> {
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
        Ok(files)
    }
}

impl Application for Incline {
    const NAME: &'static str = "incline";
    type Scene = Scene;
    type Error = InclineError;
    type Report = RunReport;
    type Scalars = Scalars;
    type Settings = Settings;
    const SCALAR_COLUMNS: &'static [&'static str] = &SCALAR_COLUMNS;

    fn validate(scene: &Scene) -> Result<(), InclineError> {
        scene.validate()
    }

    fn describe(scene: &Scene) -> Result<String, InclineError> {
        scene.describe()
    }

    fn settings(scene: &Scene) -> Result<Settings, InclineError> {
        Ok(Settings::from_record(Model::new(scene)?.solver_record()))
    }

    fn run(scene: &Scene) -> Result<RunReport, CliError> {
        run_scene(scene)
    }

    fn solve_point(scene: &Scene) -> Result<Vec<(String, Scalars)>, InclineError> {
        let flows = Model::new(scene)?.solve()?;
        Ok(flows
            .solutions
            .iter()
            .map(|s| (format!("#{}", s.label), s.scalars))
            .collect())
    }

    fn scalar_values(s: &Scalars) -> Vec<f64> {
        scalar_values(s).to_vec()
    }
}

impl AppError for SpecError {
    fn kind(&self) -> ErrorKind {
        match *self {
            SpecError::OutOfRange { key, value, range } => ErrorKind::OutOfRange {
                key: key.into(),
                value,
                range: range.into(),
            },
            SpecError::KeyChoice { keys, reason } => ErrorKind::KeyChoice {
                keys: keys.into(),
                reason: reason.into(),
            },
            SpecError::NotPositiveSemidefinite { min_minor } => ErrorKind::KeyChoice {
                keys: "vibration.statistical.b12, b13, b23 (or zeta_deg)".into(),
                reason: format!(
                    "the second moment B is not positive semidefinite (smallest principal minor {min_minor:e}); |b_ij| must not exceed sqrt(V_i^2 V_j^2)"
                ),
            },
            SpecError::Boundary(_) => ErrorKind::Failed,
        }
    }
}

impl AppError for InclineError {
    fn kind(&self) -> ErrorKind {
        match *self {
            InclineError::Vibration(ref spec) => spec.kind(),
            InclineError::OutOfRange { key, value, range } => ErrorKind::OutOfRange {
                key: key.into(),
                value,
                range: range.into(),
            },
            InclineError::KeyChoice { keys, reason } => ErrorKind::KeyChoice {
                keys: keys.into(),
                reason: reason.into(),
            },
            InclineError::B23NonZero { b23 } => ErrorKind::OutOfRange {
                key: "vibration.statistical.b23".into(),
                value: b23,
                range: "{0} (a steady parallel flow needs M_3 = 0, hence B23 = 0 by eq. (3.23), section 4.2)"
                    .into(),
            },
            InclineError::NoSteadyState {
                w_min,
                w_max,
                points,
                evaluated,
                r_first,
                r_last,
                phi_deg,
            } => ErrorKind::NoSolution {
                message: format!(
                    "no steady flow for this scene at phi = {phi_deg} deg: the base energy balance (eq. (4.22)) has no root for the free-surface temperature w_top in [{w_min}, {w_max}] ({points} points searched; {})",
                    if evaluated == 0 {
                        "the integration from the free surface failed at every point (it reached packing or never reached the hold-up)".to_string()
                    } else {
                        format!(
                            "residual evaluated at {evaluated} of them, from {r_first:e} to {r_last:e}, without a sign change"
                        )
                    }
                ),
            },
            InclineError::NoBase { .. }
            | InclineError::Indeterminate
            | InclineError::Rejected { .. }
            | InclineError::AllRejected { .. }
            | InclineError::NoEvaluablePoint { .. } => ErrorKind::NoSolution {
                message: self.to_string(),
            },
            _ => ErrorKind::Failed,
        }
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
