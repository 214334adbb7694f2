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
    /// The depth limit of the columns (`solver.ode.max_depth`); `None`: `max_depth_rule`.
    pub max_depth: Option<f64>,
    /// How the depth limit is set: the setting, or the default rule (flows deeper than it are
    /// not found).
    pub max_depth_rule: &'static str,
    /// Wall-clock budget of each solve (`solver.budget.seconds`).
    pub budget_seconds: f64,
    /// Evaluation budget of each solve (`solver.budget.evaluations`).
    pub budget_evaluations: u64,
}

/// The default depth limit of a column, in words ([`incline::Model::max_depth`]).
pub const DEFAULT_DEPTH_RULE: &str =
    "100 times the depth an isothermal column at the shot's w_top needs to hold m_t";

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
            Method::Dop853 {
                rtol,
                atol,
                initial_step,
                max_steps,
            } => ("dop853", Some(rtol), Some(atol), initial_step, None, max_steps),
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
            max_depth: r.max_depth,
            max_depth_rule: if r.max_depth.is_some() {
                "solver.ode.max_depth"
            } else {
                DEFAULT_DEPTH_RULE
            },
            budget_seconds: r.budget.seconds,
            budget_evaluations: r.budget.evaluations,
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
        let depth = self.max_depth.map_or_else(
            || "100 x the isothermal depth".to_string(),
            |d| format!("{d} (solver.ode.max_depth)"),
        );
        format!(
            "preset {}; {method}; root x_tol = {:e}; w_top scanned in [{}, {}] on {} {} points (every {} first){scan_tol}; energy balance to {:e}; columns to depth {depth}; budget {} s, {:e} evaluations per solve",
            self.preset,
            self.root_x_tol,
            self.w_top_range[0],
            self.w_top_range[1],
            self.scan_points,
            if self.scan_log { "log-spaced" } else { "uniform" },
            self.scan_stride,
            self.energy_tolerance,
            self.budget_seconds,
            self.budget_evaluations as f64,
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
    /// What resolving the scan did beyond it.
    pub resolution: ScanResolution,
}

/// What resolving the scan did beyond it (`solve::shooting::Resolution`): dips of the
/// residual searched for a pair of close flows, w_top regions rescanned at full fidelity
/// because the scan's signs were not trusted there, flows merged (found from two brackets),
/// and the residual evaluations spent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScanResolution {
    /// Dips searched.
    pub dips: usize,
    /// Regions [a, b] of w_top rescanned at full fidelity.
    pub rescanned: Vec<[f64; 2]>,
    /// Flows merged into another.
    pub merged: usize,
    /// Residual evaluations spent.
    pub evaluations: usize,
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
    let found = steady_range(model, phi_deg, &cfg);
    // Above the range the flows deepen without bound: the depth limit is what a user meets.
    let above = matches!(&found, Ok(r) if phi_deg > r.hi.phi_deg);
    let range = match found {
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
    };
    Some(format!(
        "{range} `granbc range` finds both ends by continuation, with the criterion of each.{}",
        if above {
            depth_limit_note(model)
        } else {
            String::new()
        }
    ))
}

/// Where the columns at the top of the w_top range stop at the depth limit before they hold
/// m_t, a flow deeper than the limit may exist there: say so, naming the settings (one shot).
fn depth_limit_note(model: &Model) -> String {
    let incline::scene::Target::Holdup(m_t) = model.target() else {
        return String::new();
    };
    let w = model.solver_record().w_range.1;
    let limit = model.max_depth(w, m_t);
    match model.holdup_residual(w, m_t) {
        Err(InclineError::HoldupNotReached { depth, mass, .. }) if depth >= limit * (1.0 - 1e-9) => format!(
            " The columns at w_top = {w} stop at the depth limit {limit:.6} before they hold m_t (hold-up {mass:.6} there): a deeper flow is not searched; raise solver.ode.max_depth{} or solver.scan.w_top_max to look for one.",
            if model.solver_record().max_depth.is_none() {
                " (default: 100 times the isothermal depth)"
            } else {
                ""
            }
        ),
        _ => String::new(),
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
                reason: r.to_string(),
            })
            .collect(),
        resolution: ScanResolution {
            dips: flows.resolution.dips,
            rescanned: flows.resolution.rescanned.iter().map(|&(a, b)| [a, b]).collect(),
            merged: flows.resolution.merged,
            evaluations: flows.resolution.evaluations,
        },
    })
}

/// The units of every quantity of a Chapter 4 scene and result, as `describe` states them:
/// the nondimensionalization of §4.1 with the characteristic velocity a = √(σg) of an
/// unconfined flow compressed by gravity (σ the flow-particle diameter, g gravity, ρ_p the
/// particles' mass density): Y ≡ x₂/σ, u ≡ u₁/a, w² ≡ T/a², α = V/a (3.39), and the
/// integrals m_t = ∫ν dY (4.23) and ṁ = ∫νu dY (4.24).
pub const UNITS: &str = "\
units (section 4.1, characteristic velocity a = sqrt(g sigma); sigma the flow-particle diameter, g gravity, rho_p the particles' mass density):
  lengths in sigma: Y, beta, depth, profile.y_max, solver.ode.step, solver.ode.max_depth
  velocities in sqrt(g sigma): u (u_top, u_bottom, u_mean, slip) and w (w_top, w_base, w_mean, w_mass_mean; w^2 = T/(g sigma) is the granular temperature), flow.w_top
  time in sqrt(sigma/g) (no time enters a steady flow; for comparison with Chapters 6 and 7)
  hold-up m_t = integral of nu dY (eq. (4.23)): mass per unit base area in units of rho_p sigma
  mass flow rate m_dot = integral of nu u dY (eq. (4.24)): mass per unit time and unit width in units of rho_p sigma sqrt(g sigma)
  vibration: alpha = V/sqrt(g sigma) (eq. (3.39)); vt2, vn2, vtau2 are fractions of V^2 (sum 3, eq. (3.40)); b12, b13, b23 = B_ij/V^2; B/(sigma g) as printed
  angles: flow.phi_deg and zeta_deg in degrees, base.theta in radians; e, e_w, nu, nu_m dimensionless
  base.d, base.s, base.sigma and the harmonic amplitudes, omega, sigma, g: any consistent units (only their ratios and alpha enter)
";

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
        let res = &self.resolution;
        if !res.rescanned.is_empty() || res.merged > 0 {
            let regions: Vec<String> = res
                .rescanned
                .iter()
                .map(|[a, b]| format!("[{a:.6}, {b:.6}]"))
                .collect();
            let _ = writeln!(
                s,
                "scan resolved: w_top rescanned at full fidelity in {} (the scan's signs were its noise there); {} flow(s) found twice merged",
                if regions.is_empty() {
                    "no region".to_string()
                } else {
                    regions.join(", ")
                },
                res.merged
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
        let mut text = scene.describe()?;
        text.push_str(UNITS);
        Ok(text)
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

    const BRANCH_PARAMS: &'static [&'static str] = &BRANCH_PARAMS;

    fn range(scene: &Scene) -> Result<crate::range::RangeReport, CliError> {
        range_report(scene)
    }

    fn branch(scene: &Scene, key: &str) -> Result<crate::branch::BranchReport, CliError> {
        branch_report(scene, key)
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

// ---- `granbc range` and `granbc branch` for the incline (issue 9) ----

/// A [`incline::range::RangeError`] as the command reports it: a model failure through the
/// model's own error (its key, its exit code), no flow as [`CliError::NoSolution`], any
/// other failure of the search as [`CliError::Failed`].
fn range_error(e: incline::range::RangeError) -> CliError {
    use incline::range::RangeError as R;
    match e {
        R::Model { source, .. } if !source.is_no_flow() => CliError::from(source),
        e @ (R::Model { .. }
        | R::NoFlowOnGrid { .. }
        | R::OpenAbove { .. }
        | R::NoDepth { .. }
        | R::NoFlowInside { .. }) => CliError::NoSolution {
            message: e.to_string(),
            hint: String::new(),
        },
        other => CliError::Failed(Box::new(other)),
    }
}

/// A [`incline::branch::BranchError`] as the command reports it (a model error through the
/// model's own error).
fn branch_error(e: incline::branch::BranchError) -> CliError {
    match e {
        incline::branch::BranchError::Model(m) => CliError::from(m),
        other => CliError::Failed(Box::new(other)),
    }
}

fn flow_map(pairs: &[(&str, f64)]) -> std::collections::BTreeMap<String, f64> {
    pairs.iter().map(|(k, v)| ((*k).to_string(), *v)).collect()
}

fn fold_name(k: incline::branch::FoldKind) -> String {
    match k {
        incline::branch::FoldKind::Minimum => "minimum".into(),
        incline::branch::FoldKind::Maximum => "maximum".into(),
    }
}

/// `granbc range` of an incline scene: at a prescribed hold-up, both ends of the steady range
/// in φ by continuation of the family of flows in (w_top, φ)
/// ([`incline::range::holdup_range`]); at a prescribed w_top, the limits of the cold, dense
/// flows of Figs 4.6, 4.7 ([`incline::range::dense_limits`]: the fold φ_exist, φ_max and φ at
/// β = 2).
///
/// # Errors
/// The scene's errors; [`CliError::NoSolution`] when no flow is found; [`CliError::Failed`]
/// when an end cannot be located.
pub fn range_report(scene: &Scene) -> Result<crate::range::RangeReport, CliError> {
    use crate::range::{RangeCost, RangeEndReport, RangeFoldReport, RangeReport};
    use incline::range::{
        DenseRangeConfig, EndKind, HoldupRangeConfig, dense_flow, dense_limits, holdup_range,
    };
    use incline::scene::Target;
    let model = Model::new(scene)?;
    let solver = serde_json::to_value(Settings::from_record(model.solver_record())).unwrap_or_default();
    let preset = scene.solver.preset.solve();
    match model.target() {
        Target::Holdup(m_t) => {
            let cfg = HoldupRangeConfig::preset(preset);
            let r = holdup_range(&model, &cfg).map_err(range_error)?;
            let end = |name: &str, e: incline::range::HoldupRangeEnd| RangeEndReport {
                end: name.into(),
                value: e.phi_deg,
                kind: e.kind.as_str().into(),
                criterion: e.kind.criterion().into(),
                tolerance: e.tolerance_deg,
                flow: flow_map(&[("w_top", e.w_top), ("depth", e.depth), ("m_t", m_t)]),
            };
            let c = &cfg.continuation;
            Ok(RangeReport {
                application: Incline::NAME.into(),
                parameter: "flow.phi_deg".into(),
                fixed: format!("m_t = {m_t}"),
                method: format!(
                    "pseudo-arclength continuation of the flows of hold-up m_t in (ln w_top, phi) from the {} flow(s) at phi = {} deg, w_top in [{}, {}] (solver.scan); folds to the corrector tolerance {:e}*max(1, |ln w_top|, phi); ends at the w_top range by Brent on phi to {:e}*max(1, phi)",
                    r.start.1,
                    r.start.0,
                    model.solver_record().w_range.0,
                    model.solver_record().w_range.1,
                    c.corrector.x_tol,
                    cfg.end.x_tol
                ),
                ends: vec![end("lower", r.lo), end("upper", r.hi)],
                folds: r
                    .folds()
                    .iter()
                    .map(|f| RangeFoldReport {
                        kind: fold_name(f.kind),
                        value: f.phi_deg,
                        flow: flow_map(&[("w_top", f.w_top), ("m_t", m_t)]),
                    })
                    .collect(),
                settings: serde_json::json!({
                    "corrector_x_tol": c.corrector.x_tol,
                    "ds": c.ds, "ds_min": c.ds_min, "ds_max": c.ds_max,
                    "max_points": c.max_points,
                    "fold_tol": cfg.fold_tol,
                    "end_x_tol": cfg.end.x_tol,
                    "end_max_iterations": cfg.end.max_iterations,
                    "end_expansions": cfg.end_expansions,
                    "search_grid_step_deg": cfg.search.grid_step_deg,
                    "phi_range_deg": [cfg.search.phi_min_deg, cfg.search.phi_max_deg],
                    "solver": solver,
                }),
                cost: RangeCost {
                    solves: r.solves,
                    evaluations: r.evaluations,
                },
            })
        }
        Target::TopTemperature { w_top, .. } => {
            let cfg = DenseRangeConfig::preset(preset);
            // The cold-flow limits of Figs 4.6, 4.7 where the scene is a cold one; otherwise
            // (the family of bases leaves its box before the dense branch's fold, or has no
            // dense flow) the range of the family at this w_top.
            let l = match dense_limits(&model, &cfg) {
                Ok(l) => l,
                Err(
                    incline::range::RangeError::Branch { .. }
                    | incline::range::RangeError::FoldNotBracketed { .. }
                    | incline::range::RangeError::FoldNotConfirmed { .. }
                    | incline::range::RangeError::NoFlowOnGrid { .. }
                    | incline::range::RangeError::OpenAbove { .. }
                    | incline::range::RangeError::NoDepth { .. },
                ) => return top_range_report(&model, w_top, preset, solver),
                Err(e) => return Err(range_error(e)),
            };
            let flow_at = |phi: f64| -> Result<std::collections::BTreeMap<String, f64>, CliError> {
                Ok(match dense_flow(&model, phi, cfg.m_min).map_err(range_error)? {
                    Some((_, s)) => flow_map(&[
                        ("phi_deg", phi),
                        ("w_top", w_top),
                        ("m_t", s.scalars.m_t),
                        ("beta", s.scalars.beta),
                        ("depth", s.scalars.depth),
                    ]),
                    None => flow_map(&[("w_top", w_top)]),
                })
            };
            let half = |e: &incline::range::RangeEnd| e.bracket.1 - e.bracket.0;
            let fold_tol = cfg.branch.continuation.corrector.x_tol * l.exist.phi_deg.max(1.0);
            let ends = vec![
                RangeEndReport {
                    end: "lower".into(),
                    value: l.exist.phi_deg,
                    kind: EndKind::Fold.as_str().into(),
                    criterion: "fold of the family of bases in (ln m, phi): the dense base and a base in the free-surface layer merge; none below".into(),
                    tolerance: fold_tol,
                    flow: flow_map(&[("w_top", w_top), ("m_t", l.fold.m)]),
                },
                RangeEndReport {
                    end: "upper".into(),
                    value: l.max.phi_deg,
                    kind: l.max.kind.as_str().into(),
                    criterion: l.max.kind.criterion().into(),
                    tolerance: half(&l.max),
                    // The flow just inside (the bracket's side with a flow).
                    flow: flow_at(l.max.bracket.0)?,
                },
                RangeEndReport {
                    end: format!("beta = {}", cfg.depth_beta),
                    value: l.depth.phi_deg,
                    kind: l.depth.kind.as_str().into(),
                    criterion: format!(
                        "the dense flow reaches depth beta = {} (the lower curve of Figs 4.6, 4.7)",
                        cfg.depth_beta
                    ),
                    tolerance: half(&l.depth),
                    flow: flow_at(l.depth.phi_deg)?,
                },
            ];
            Ok(RangeReport {
                application: Incline::NAME.into(),
                parameter: "flow.phi_deg".into(),
                fixed: format!("w_top = {w_top}"),
                method: format!(
                    "the cold, dense flows at fixed w_top (section 4.5): a scan in phi every {} deg; phi_exist by continuation of the bases in (ln m, phi) to their fold (corrector {:e}), confirmed by 0 bases {} deg below and >= 2 above; phi_max by bisection of the existence of a dense flow (m >= {}) to {:e}*max(1, phi); beta = {} by Brent to {:e}",
                    cfg.scan_step_deg,
                    cfg.branch.continuation.corrector.x_tol,
                    cfg.fold_probe_deg,
                    cfg.m_min,
                    cfg.edge.x_tol,
                    cfg.depth_beta,
                    cfg.depth.x_tol
                ),
                ends,
                folds: vec![RangeFoldReport {
                    kind: fold_name(l.fold.kind),
                    value: l.fold.phi_deg,
                    flow: flow_map(&[("w_top", w_top), ("m_t", l.fold.m)]),
                }],
                settings: serde_json::json!({
                    "scan_step_deg": cfg.scan_step_deg,
                    "m_min": cfg.m_min,
                    "edge_x_tol": cfg.edge.x_tol,
                    "depth_x_tol": cfg.depth.x_tol,
                    "depth_beta": cfg.depth_beta,
                    "fold_probe_deg": cfg.fold_probe_deg,
                    "corrector_x_tol": cfg.branch.continuation.corrector.x_tol,
                    "solver": solver,
                }),
                cost: RangeCost {
                    solves: l.solves,
                    evaluations: l.branch_evaluations,
                },
            })
        }
    }
}

/// The keys `granbc branch --param` follows for an incline scene.
pub const BRANCH_PARAMS: [&str; 2] = ["flow.m_t", "flow.phi_deg"];

/// Columns of the branch table after the parameter and the family's unknown.
const BRANCH_SCALARS: [&str; 6] = ["beta", "depth", "m_dot", "u_mean", "nu_mean", "slip"];

fn branch_scalars(s: Option<&Scalars>) -> [f64; 6] {
    s.map_or([f64::NAN; 6], |s| {
        [s.beta, s.depth, s.m_dot, s.u_mean, s.nu_mean, s.slip]
    })
}

fn end_text(end: &incline::branch::BranchEnd, names: (&str, &str)) -> String {
    use incline::branch::BranchEnd as E;
    match end {
        E::LeftBox { x, p } => format!("left the box at {} = {x}, {} = {p}", names.0, names.1),
        E::CorrectorFailed { x, p, .. } => {
            format!("corrector failed near {} = {x}, {} = {p}", names.0, names.1)
        }
        E::ResidualFailed { x, p, error } => format!(
            "residual failed near {} = {x}, {} = {p}{}",
            names.0,
            names.1,
            error.as_ref().map_or(String::new(), |e| format!(": {e}"))
        ),
        E::MaxPoints => "point budget (max_points) exhausted".into(),
        E::Closed => "closed curve".into(),
        E::FoldReached => "stopped at the first fold".into(),
    }
}

/// The scalars of the flow of `scene` at inclination `phi_deg`, free-surface temperature `w`
/// and hold-up `m` (a point of a family): the base of the prescribed-w_top procedure (§4.5) at
/// (φ, w) whose hold-up is m to 1e-6 relative (the family's points are on it to the corrector
/// tolerance ~1e-8). Unlike a solve near a guess it cannot land on a neighbouring flow at a
/// fold. `None` when the procedure finds no such base.
fn flow_at(scene: &Scene, phi_deg: f64, w: f64, m: f64) -> Option<Scalars> {
    let mut sc = scene.clone();
    sc.flow.phi_deg = phi_deg;
    sc.flow.w_top = Some(w);
    sc.flow.m_t = None;
    sc.flow.m_max = sc.flow.m_max.max(2.0 * m);
    let flows = Model::new(&sc).ok()?.solve().ok()?;
    flows
        .solutions
        .into_iter()
        .find(|s| (s.scalars.m_t / m).ln().abs() <= 1e-6)
        .map(|s| s.scalars)
}

/// `granbc branch --param KEY` of an incline scene: `flow.m_t`, the hold-up family against
/// w_top through its folds ([`incline::branch::follow_holdup_branch`] from the first flow of
/// a hold-up scene, [`incline::branch::trace_holdup_branch`] from the prescribed w_top);
/// `flow.phi_deg`, the family in φ at the scene's hold-up
/// ([`incline::range::holdup_range`]'s families) or at its prescribed w_top
/// ([`incline::branch::trace_phi_branch`]). Each point carries the scalars of the flow there
/// (from the prescribed-w_top procedure at the point; NaN where it finds no base of that hold-up).
///
/// # Errors
/// [`CliError::UnsupportedParameter`] for another key; the scene's, solve's and
/// continuation's errors.
pub fn branch_report(scene: &Scene, key: &str) -> Result<crate::branch::BranchReport, CliError> {
    use crate::branch::{BranchCost, BranchFoldReport, BranchReport};
    use incline::branch::{
        HoldupBranchConfig, PhiBranchConfig, follow_holdup_branch, trace_holdup_branch, trace_phi_branch,
    };
    use incline::range::{HoldupRangeConfig, dense_flow, holdup_range};
    use incline::scene::Target;
    let model = Model::new(scene)?;
    let solver = serde_json::to_value(Settings::from_record(model.solver_record())).unwrap_or_default();
    let mut columns: Vec<String> = vec![key.to_string()];
    let mut solves = 0;
    match (key, model.target()) {
        ("flow.m_t", target) => {
            let cfg = HoldupBranchConfig::for_model(&model);
            let b = match target {
                Target::Holdup(m_t) => {
                    let flows = model.solve()?;
                    solves += 1;
                    let w = flows.solutions.first().map_or(cfg.w_start, |s| s.scalars.w_top);
                    follow_holdup_branch(&model, (w, m_t), &cfg)
                }
                Target::TopTemperature { .. } => trace_holdup_branch(&model, &cfg),
            }
            .map_err(branch_error)?;
            columns.push("w_top".into());
            columns.extend(BRANCH_SCALARS.iter().map(|s| s.to_string()));
            columns.push("residual".into());
            let mut points = Vec::with_capacity(b.points.len());
            for p in &b.points {
                solves += 1;
                let s = flow_at(scene, scene.flow.phi_deg, p.w_top, p.m_t);
                let mut row = vec![p.m_t, p.w_top];
                row.extend(branch_scalars(s.as_ref()));
                row.push(p.residual);
                points.push(row);
            }
            let nan_tail = vec![f64::NAN; BRANCH_SCALARS.len() + 1];
            let folds = b
                .folds
                .iter()
                .map(|f| BranchFoldReport {
                    kind: fold_name(f.kind),
                    values: [vec![f.m_t, f.w_top], nan_tail.clone()].concat(),
                })
                .collect();
            let c = &cfg.continuation;
            Ok(BranchReport {
                application: Incline::NAME.into(),
                parameter: key.into(),
                fixed: format!("phi = {} deg", scene.flow.phi_deg),
                columns,
                points,
                folds,
                ends: [
                    end_text(&b.ends[0], ("w_top", "m_t")),
                    end_text(&b.ends[1], ("w_top", "m_t")),
                ],
                plot_x: 1,
                log_x: true,
                settings: serde_json::json!({
                    "w_range": [cfg.w_range.0, cfg.w_range.1],
                    "m_range": [cfg.m_range.0, cfg.m_range.1],
                    "fold_tol": cfg.fold_tol,
                    "corrector_x_tol": c.corrector.x_tol,
                    "ds": c.ds, "ds_min": c.ds_min, "ds_max": c.ds_max,
                    "max_points": c.max_points,
                    "solver": solver,
                }),
                cost: BranchCost {
                    evaluations: b.evaluations,
                    solves,
                },
            })
        }
        ("flow.phi_deg", Target::Holdup(m_t)) => {
            let cfg = HoldupRangeConfig::preset(scene.solver.preset.solve());
            let r = holdup_range(&model, &cfg).map_err(range_error)?;
            solves += r.solves;
            columns.push("w_top".into());
            columns.extend(BRANCH_SCALARS.iter().map(|s| s.to_string()));
            columns.push("residual".into());
            columns.push("family".into());
            let mut points = Vec::new();
            for (k, fam) in r.families.iter().enumerate() {
                for p in &fam.points {
                    solves += 1;
                    let s = flow_at(scene, p.phi_deg, p.w_top, m_t);
                    let mut row = vec![p.phi_deg, p.w_top];
                    row.extend(branch_scalars(s.as_ref()));
                    row.push(p.residual);
                    row.push((k + 1) as f64);
                    points.push(row);
                }
            }
            let folds = r
                .families
                .iter()
                .enumerate()
                .flat_map(|(k, fam)| {
                    fam.folds.iter().map(move |f| BranchFoldReport {
                        kind: fold_name(f.kind),
                        values: [
                            vec![f.phi_deg, f.w_top],
                            vec![f64::NAN; BRANCH_SCALARS.len() + 1],
                            vec![(k + 1) as f64],
                        ]
                        .concat(),
                    })
                })
                .collect();
            let names = ("w_top", "phi_deg");
            let first = &r.families[0];
            let c = &cfg.continuation;
            Ok(BranchReport {
                application: Incline::NAME.into(),
                parameter: key.into(),
                fixed: format!("m_t = {m_t}"),
                columns,
                points,
                folds,
                ends: [end_text(&first.ends[0], names), end_text(&first.ends[1], names)],
                plot_x: 1,
                log_x: true,
                settings: serde_json::json!({
                    "w_range": [first.config.w_range.0, first.config.w_range.1],
                    "phi_range_deg": [first.config.phi_range_deg.0, first.config.phi_range_deg.1],
                    "fold_tol": cfg.fold_tol,
                    "corrector_x_tol": c.corrector.x_tol,
                    "ds": c.ds, "ds_min": c.ds_min, "ds_max": c.ds_max,
                    "max_points": c.max_points,
                    "solver": solver,
                }),
                cost: BranchCost {
                    evaluations: r.evaluations,
                    solves,
                },
            })
        }
        ("flow.phi_deg", Target::TopTemperature { w_top, .. }) => {
            let cfg = PhiBranchConfig::default();
            let phi = scene.flow.phi_deg;
            let m_min = incline::range::DenseRangeConfig::default().m_min;
            solves += 1;
            let start = dense_flow(&model, phi, m_min).map_err(range_error)?.ok_or_else(|| {
                CliError::NoSolution {
                    message: format!("no base of hold-up >= {m_min} at phi = {phi} deg, w_top = {w_top} to start the family from"),
                    hint: String::new(),
                }
            })?;
            let (b, ends) =
                trace_phi_branch(scene, w_top, (start.1.scalars.m_t, phi), &cfg).map_err(branch_error)?;
            columns.push("m_t".into());
            columns.extend(BRANCH_SCALARS.iter().map(|s| s.to_string()));
            columns.push("residual".into());
            let mut points = Vec::with_capacity(b.points.len());
            for p in &b.points {
                solves += 1;
                let s = flow_at(scene, p.phi_deg, w_top, p.m);
                let mut row = vec![p.phi_deg, p.m];
                row.extend(branch_scalars(s.as_ref()));
                row.push(p.residual);
                points.push(row);
            }
            let folds = b
                .folds
                .iter()
                .map(|f| BranchFoldReport {
                    kind: fold_name(f.kind),
                    values: [vec![f.phi_deg, f.m], vec![f64::NAN; BRANCH_SCALARS.len() + 1]].concat(),
                })
                .collect();
            let c = &cfg.continuation;
            Ok(BranchReport {
                application: Incline::NAME.into(),
                parameter: key.into(),
                fixed: format!("w_top = {w_top}"),
                columns,
                points,
                folds,
                ends: [
                    end_text(&ends[0], ("m", "phi_deg")),
                    end_text(&ends[1], ("m", "phi_deg")),
                ],
                plot_x: 1,
                log_x: true,
                settings: serde_json::json!({
                    "m_range": [cfg.m_range.0, cfg.m_range.1],
                    "phi_range_deg": [cfg.phi_range_deg.0, cfg.phi_range_deg.1],
                    "corrector_x_tol": c.corrector.x_tol,
                    "ds": c.ds, "ds_min": c.ds_min, "ds_max": c.ds_max,
                    "max_points": c.max_points,
                    "solver": solver,
                }),
                cost: BranchCost {
                    evaluations: b.evaluations,
                    solves,
                },
            })
        }
        (other, _) => Err(crate::app::unsupported_parameter::<Incline>(other)),
    }
}

/// `granbc range` of a w_top scene that is not one of the cold flows of Figs 4.6, 4.7: the
/// family of bases at this w_top followed both ways from every flow at the scene's φ
/// ([`incline::range::top_range`]).
fn top_range_report(
    model: &Model,
    w_top: f64,
    preset: solve::Preset,
    solver: serde_json::Value,
) -> Result<crate::range::RangeReport, CliError> {
    use crate::range::{RangeCost, RangeEndReport, RangeFoldReport, RangeReport};
    use incline::range::{TopRangeConfig, TopRangeEnd, top_range};
    let cfg = TopRangeConfig::preset(preset);
    let r = top_range(model, &cfg).map_err(range_error)?;
    let end = |name: &str, e: TopRangeEnd| RangeEndReport {
        end: name.into(),
        value: e.phi_deg,
        kind: e.kind.as_str().into(),
        criterion: e.kind.criterion().into(),
        tolerance: e.tolerance_deg,
        flow: flow_map(&[("w_top", w_top), ("m_t", e.m)]),
    };
    let c = &cfg.branch.continuation;
    Ok(RangeReport {
        application: Incline::NAME.into(),
        parameter: "flow.phi_deg".into(),
        fixed: format!("w_top = {w_top}"),
        method: format!(
            "pseudo-arclength continuation of the bases at w_top = {w_top} in (ln m, phi) both ways from the {} flow(s) at phi = {} deg ({} famil{}), m in [{}, {}] (flow.m_max); folds to the corrector tolerance {:e}*max(1, phi); an asymptote bracketed by the existence of a flow to {:e}*max(1, phi); other ends to the last continuation step (not a cold scene: the limits of Figs 4.6, 4.7 need the dense branch's fold)",
            r.start.1,
            r.start.0,
            r.families,
            if r.families == 1 { "y" } else { "ies" },
            cfg.branch.m_range.0,
            model.scene().flow.m_max,
            c.corrector.x_tol,
            cfg.asymptote_x_tol,
        ),
        ends: vec![end("lower", r.lo), end("upper", r.hi)],
        folds: r
            .folds
            .iter()
            .map(|f| RangeFoldReport {
                kind: fold_name(f.kind),
                value: f.phi_deg,
                flow: flow_map(&[("w_top", w_top), ("m_t", f.m)]),
            })
            .collect(),
        settings: serde_json::json!({
            "corrector_x_tol": c.corrector.x_tol,
            "ds": c.ds, "ds_min": c.ds_min, "ds_max": c.ds_max,
            "max_points": c.max_points,
            "m_range": [cfg.branch.m_range.0, model.scene().flow.m_max],
            "asymptote_x_tol": cfg.asymptote_x_tol,
            "phi_range_deg": [cfg.branch.phi_range_deg.0, cfg.branch.phi_range_deg.1],
            "solver": solver,
        }),
        cost: RangeCost {
            solves: 1 + r.solves,
            evaluations: r.evaluations,
        },
    })
}
