//! The `sieve` application (Chapter 6): monosized beds draining through a horizontal
//! vibrating sieve (`application = "sieve"`; the scene is [`sieve_mono::Scene`]).
//!
//! `granbc run` on a scene without a `[history]` table writes the quasi-steady state(s) at
//! `flow.m_t` (§6.3): `{ "kind": "state", "scene", "settings", "solutions": [ { "label",
//! "scalars", "profiles": { "Y", "nu", "w" }, "root" } ], "rejected" }`. With a `[history]`
//! table it writes the draining history from `flow.m_t` to `history.m_end` (eq. (6.35)
//! integrated with error control): `{ "kind": "history", "scene", "settings", "alpha",
//! "points": [ … ], "history": { "t", "m_t", "m_dot" }, "t_star": [ { "m_t", "t" } ], "stop",
//! "cost" }`, `t` null where a hold-up was not reached. `sweep` tabulates the quasi-steady
//! scalars ([`SCALAR_COLUMNS`]); `optimize` finds α_opt or the optimum V_n².

use crate::CliError;
use crate::app::{AppError, Application, ErrorKind, OptimizeReport, Report};
use crate::report::{Format, num, to_json};
use granbc::boundary::spec as boundary_spec;
use granbc::plot::{self, PlotSpec};
use serde::Serialize;
use sieve_mono::first::{FIRST_ORDER_ITERATIONS, FIRST_ORDER_TOLERANCE};
use sieve_mono::scene::{HistoryAlpha, HistorySettings, Order};
use sieve_mono::{DrainHistory, HistoryStop, Model, QuasiSteady, Scene, SieveError, SolverRecord};
use solve::march::{MarchConfig, MarchMethod};
use solve::minimize::{Bound, MinimizeConfig};
use solve::ode::Method;
use std::fmt::Write as _;

/// The Chapter 6 application.
#[derive(Debug, Clone, Copy)]
pub struct Sieve;

/// Points of the profiles of a quasi-steady state, from the mesh (Y = 0) to the free surface.
pub const PROFILE_POINTS: usize = 101;

/// The keys `granbc optimize --param` accepts for a sieve scene.
pub const OPTIMIZE_PARAMS: [&str; 2] = ["vibration.statistical.alpha", "vibration.statistical.vn2"];

/// The time march of a history, as a result records it (`solve::march::MarchConfig`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarchRecord {
    /// `dormand_prince` or `bogacki_shampine`.
    pub method: &'static str,
    /// Relative tolerance on m_t(t) (`solver.march.rtol`).
    pub rtol: f64,
    /// Absolute tolerance on m_t(t) (`solver.march.atol`).
    pub atol: f64,
    /// First step (`None`: estimated).
    pub first_step: Option<f64>,
    /// Smallest step (the resolution of the time where a state ceases to exist).
    pub min_step: f64,
    /// Largest step (`None`: unbounded).
    pub max_step: Option<f64>,
    /// Bound on attempted steps (`solver.march.max_steps`).
    pub max_steps: usize,
    /// Bound on rate evaluations (quasi-steady solves).
    pub max_evaluations: usize,
}

impl MarchRecord {
    /// The record of a march configuration.
    pub fn from_config(c: &MarchConfig) -> Self {
        MarchRecord {
            method: match c.method {
                MarchMethod::DormandPrince => "dormand_prince",
                MarchMethod::BogackiShampine => "bogacki_shampine",
            },
            rtol: c.rtol,
            atol: c.atol,
            first_step: c.first_step,
            min_step: c.min_step,
            max_step: c.max_step.is_finite().then_some(c.max_step),
            max_steps: c.max_steps,
            max_evaluations: c.max_evaluations,
        }
    }
}

/// The solver settings a sieve scene resolves to (from [`SolverRecord`] and the scene).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// Accuracy preset (`fast`, `default`, `accurate`).
    pub preset: &'static str,
    /// The integrator of the refined shots (`dop853`).
    pub method: &'static str,
    /// The integrator of the scan shots (`dormand_prince`).
    pub scan_method: &'static str,
    /// ODE relative tolerance of the refined shots.
    pub rtol: f64,
    /// ODE absolute tolerance of the refined shots.
    pub atol: f64,
    /// ODE relative tolerance of the scan shots.
    pub scan_rtol: f64,
    /// Step budget per integration.
    pub max_steps: usize,
    /// The range of w_top searched (`solver.w_top_min`, `solver.w_top_max`).
    pub w_top_range: [f64; 2],
    /// Scan points (log-spaced in w_top).
    pub scan_points: usize,
    /// First-pass stride of the scan.
    pub scan_stride: usize,
    /// Root finder: tolerance on w_top.
    pub root_x_tol: f64,
    /// Root finder: tolerance on the residual.
    pub root_f_tol: f64,
    /// Root finder: iteration bound.
    pub root_max_iterations: usize,
    /// Largest hydrostatic and global energy-balance residual of an accepted state.
    pub check_tolerance: f64,
    /// Largest P₀(β)/m_t at the free surface of an accepted state.
    pub surface_pressure_tolerance: f64,
    /// ν at the free surface (`flow.nu_top`).
    pub nu_top: f64,
    /// The time march of a history (used only with `[history]`).
    pub march: MarchRecord,
}

/// The name of an integrator in the settings JSON.
pub(crate) fn method_name(c: &solve::ode::OdeConfig) -> &'static str {
    match c.method {
        Method::DormandPrince { .. } => "dormand_prince",
        Method::Dop853 { .. } => "dop853",
        Method::Rk4 { .. } => "rk4",
    }
}

/// The ODE tolerances of a Dormand–Prince configuration (0 for RK4, which the sieve does not use).
pub(crate) fn tolerances(c: &solve::ode::OdeConfig) -> (f64, f64, usize) {
    match c.method {
        Method::DormandPrince {
            rtol,
            atol,
            max_steps,
            ..
        }
        | Method::Dop853 {
            rtol,
            atol,
            max_steps,
            ..
        } => (rtol, atol, max_steps),
        Method::Rk4 { max_steps, .. } => (0.0, 0.0, max_steps),
    }
}

impl Settings {
    /// The settings of a model's record and scene.
    pub fn new(r: &SolverRecord, scene: &Scene) -> Self {
        let (rtol, atol, max_steps) = tolerances(&r.ode);
        let (scan_rtol, _, _) = tolerances(&r.scan_ode);
        Settings {
            preset: match r.preset {
                sieve_mono::scene::PresetName::Fast => "fast",
                sieve_mono::scene::PresetName::Default => "default",
                sieve_mono::scene::PresetName::Accurate => "accurate",
            },
            method: method_name(&r.ode),
            scan_method: method_name(&r.scan_ode),
            rtol,
            atol,
            scan_rtol,
            max_steps,
            w_top_range: [r.w_range.0, r.w_range.1],
            scan_points: r.scan.points,
            scan_stride: r.scan.stride,
            root_x_tol: r.root.x_tol,
            root_f_tol: r.root.f_tol,
            root_max_iterations: r.root.max_iterations,
            check_tolerance: r.check_tolerance,
            surface_pressure_tolerance: sieve_mono::quasi::SURFACE_PRESSURE_TOLERANCE,
            nu_top: scene.flow.nu_top,
            march: MarchRecord::from_config(&scene.march_config()),
        }
    }

    /// One-line description.
    pub fn line(&self) -> String {
        format!(
            "preset {}; Dormand-Prince 8(5,3), rtol = {:e}, atol = {:e} (scan: Dormand-Prince 5(4) at {:e}); w_top scanned in [{:e}, {:e}] on {} log-spaced points; root x_tol = {:e}; hydrostatics and energy balance to {:e}, P(beta)/m_t to {:e}",
            self.preset,
            self.rtol,
            self.atol,
            self.scan_rtol,
            self.w_top_range[0],
            self.w_top_range[1],
            self.scan_points,
            self.root_x_tol,
            self.check_tolerance,
            self.surface_pressure_tolerance,
        )
    }
}

/// The scalars of one quasi-steady state (the sweep's columns, [`SCALAR_COLUMNS`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scalars {
    /// The hold-up m_t (6.23).
    pub m_t: f64,
    /// ṁ₁, the flow rate through the sieve, eq. (6.34) corrected.
    pub m_dot: f64,
    /// The free-surface temperature w_top (the shooting unknown).
    pub w_top: f64,
    /// The depth of the bed β (height of the free surface above the mesh).
    pub depth: f64,
    /// ν₀ at the mesh.
    pub nu_base: f64,
    /// w₀ at the mesh.
    pub w_base: f64,
    /// λ₀, the shielding factor from the momentum balance (6.32) corrected.
    pub lambda: f64,
    /// |P₀(0) − P₀(β) − m_t|/m_t.
    pub hydrostatic_residual: f64,
    /// |Q₀(0) − ∫Γ₀ dY| relative to the gross energy throughput.
    pub energy_balance_residual: f64,
    /// P₀(β)/m_t, the pressure left at the free surface.
    pub surface_pressure: f64,
}

/// The scalar names in CSV column order (the fields of [`Scalars`]).
pub const SCALAR_COLUMNS: [&str; 10] = [
    "m_t",
    "m_dot",
    "w_top",
    "depth",
    "nu_base",
    "w_base",
    "lambda",
    "hydrostatic_residual",
    "energy_balance_residual",
    "surface_pressure",
];

impl Scalars {
    /// The scalars of a state at hold-up `m_t`.
    pub fn of(s: &QuasiSteady, m_t: f64) -> Self {
        Scalars {
            m_t,
            m_dot: s.m_dot,
            w_top: s.w_top,
            depth: s.base.depth,
            nu_base: s.base.nu,
            w_base: s.base.w,
            lambda: s.base.lambda,
            hydrostatic_residual: s.hydrostatic_residual,
            energy_balance_residual: s.energy_balance_residual,
            surface_pressure: s.surface_pressure,
        }
    }

    /// The values in [`SCALAR_COLUMNS`] order.
    pub fn values(&self) -> [f64; 10] {
        [
            self.m_t,
            self.m_dot,
            self.w_top,
            self.depth,
            self.nu_base,
            self.w_base,
            self.lambda,
            self.hydrostatic_residual,
            self.energy_balance_residual,
            self.surface_pressure,
        ]
    }
}

/// Profiles ν₀(Y), w₀(Y) of a state, as JSON arrays `Y`, `nu`, `w`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Profiles {
    /// Height above the mesh.
    #[serde(rename = "Y")]
    pub y: Vec<f64>,
    /// ν₀(Y).
    pub nu: Vec<f64>,
    /// w₀(Y).
    pub w: Vec<f64>,
}

/// How a state's root was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    /// The scan bracket in w_top.
    pub bracket: [f64; 2],
    /// The residual at the root.
    pub residual: f64,
    /// Residual evaluations of the refinement.
    pub evaluations: usize,
    /// The error estimate of w_top.
    pub w_top_error: f64,
}

/// One quasi-steady state of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSolution {
    /// `#1`, `#2`, … in order of increasing w_top.
    pub label: String,
    /// The scalars.
    pub scalars: Scalars,
    /// ν₀ and w₀ on [`PROFILE_POINTS`] points from the mesh to the free surface.
    pub profiles: Profiles,
    /// How the root was found.
    pub root: Root,
    /// The first-order corrections (§6.4), with `solver.order = "first"`; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_order: Option<FirstOrderReport>,
}

/// The first-order corrections of a state (§6.4): which order was used and how large the
/// correction is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstOrderReport {
    /// The corrected flow rate, (6.11) at the corrected state at the mesh.
    pub m_dot: f64,
    /// The zeroth-order flow rate ṁ₁ (6.34) it corrects.
    pub m_dot_zeroth: f64,
    /// (ṁ − ṁ₁)/ṁ₁.
    pub correction: f64,
    /// The corrected height L (P₀ + P₁ = 0 there).
    pub depth: f64,
    /// 𝒯₁ and ν₁ at the mesh, λ₁.
    pub t1_base: f64,
    /// ν₁ at the mesh.
    pub nu1_base: f64,
    /// λ₁ from (6.57) corrected.
    pub lambda1: f64,
    /// The corrected profiles on the integration's steps: Y, ν, w, P.
    pub profile: Vec<[f64; 4]>,
}

/// A bracket of the scan whose refinement was rejected.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rejected {
    /// The bracket in w_top.
    pub bracket: [f64; 2],
    /// Why.
    pub reason: String,
}

/// `granbc run` of a scene without `[history]`: the quasi-steady states at `flow.m_t`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateReport {
    /// `state`.
    pub kind: &'static str,
    /// The scene, echoed back.
    pub scene: Scene,
    /// The solver settings used.
    pub settings: Settings,
    /// Every state.
    pub solutions: Vec<StateSolution>,
    /// Rejected brackets.
    pub rejected: Vec<Rejected>,
}

/// One accepted step of a history: the quasi-steady scalars at that time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryPointReport {
    /// Time, in √(σ/g).
    pub t: f64,
    /// Hold-up m_t.
    pub m_t: f64,
    /// Flow rate ṁ₁.
    pub m_dot: f64,
    /// Free-surface temperature.
    pub w_top: f64,
    /// ν₀ at the mesh.
    pub nu_base: f64,
    /// w₀ at the mesh.
    pub w_base: f64,
    /// Depth β.
    pub depth: f64,
    /// α used at this step (`history.alpha = "optimal"`: α_opt(m_t)); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// The zeroth-order rate that `m_dot` corrects (`solver.order = "first"`); absent
    /// otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub m_dot_zeroth: Option<f64>,
    /// The relative first-order correction (m_dot − m_dot_zeroth)/m_dot_zeroth; absent at
    /// zeroth order.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub correction: Option<f64>,
    /// The corrected height L; absent at zeroth order.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corrected_height: Option<f64>,
}

/// The history as columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryArrays {
    /// Times of the accepted steps.
    pub t: Vec<f64>,
    /// Hold-ups.
    pub m_t: Vec<f64>,
    /// Flow rates.
    pub m_dot: Vec<f64>,
}

/// The time t* at which a hold-up was reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TStar {
    /// The hold-up.
    pub m_t: f64,
    /// The time it was reached (located on the dense output); `None` (null): not reached
    /// before the history stopped.
    pub t: Option<f64>,
}

/// Why a history stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopReport {
    /// It reached `history.m_end`.
    Reached,
    /// The quasi-steady state ceased to exist below the last accepted hold-up.
    Ceased {
        /// The last accepted time.
        t: f64,
        /// The last accepted hold-up.
        m_t: f64,
        /// Why the state below could not be solved.
        reason: String,
    },
    /// A budget of the march ran out (`max_steps`, `max_evaluations`, `min_step`, …).
    Budget {
        /// Which.
        what: &'static str,
        /// The last accepted time.
        t: f64,
    },
}

impl StopReport {
    fn of(s: &HistoryStop) -> Self {
        match s {
            HistoryStop::Reached => StopReport::Reached,
            HistoryStop::Ceased { t, m_t, error } => StopReport::Ceased {
                t: *t,
                m_t: *m_t,
                reason: error.to_string(),
            },
            HistoryStop::Budget { what, t } => StopReport::Budget { what, t: *t },
        }
    }

    fn text(&self) -> String {
        match self {
            StopReport::Reached => "reached history.m_end".into(),
            StopReport::Ceased { t, m_t, reason } => {
                format!("the quasi-steady state ceased to exist below m_t = {m_t} (t = {t}): {reason}")
            }
            StopReport::Budget { what, t } => format!("stopped by the march's {what} at t = {t}"),
        }
    }
}

/// The cost of a history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryCost {
    /// Rate evaluations of the march, failed ones included: each a quasi-steady solve, or
    /// with `history.alpha = "optimal"` an optimization of α (many solves).
    pub rate_evaluations: usize,
    /// Accepted march steps.
    pub steps: usize,
    /// Rejected march steps.
    pub rejected_steps: usize,
}

/// `granbc run` of a scene with `[history]`: the draining history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryReport {
    /// `history`.
    pub kind: &'static str,
    /// The scene, echoed back.
    pub scene: Scene,
    /// The solver settings used (the march's in `settings.march`).
    pub settings: Settings,
    /// `scene` (the scene's α throughout) or `optimal` (α_opt(m_t) at every rate).
    pub alpha: &'static str,
    /// The order of the rates: `zeroth` (§6.3) or `first` (corrected, §6.4).
    pub order: Order,
    /// Every accepted step.
    pub points: Vec<HistoryPointReport>,
    /// The history as columns.
    pub history: HistoryArrays,
    /// The times of the `history.t_star` hold-ups, then of `history.m_end`.
    pub t_star: Vec<TStar>,
    /// Why it stopped.
    pub stop: StopReport,
    /// What it cost.
    pub cost: HistoryCost,
}

/// What `granbc run` produces for a sieve scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RunReport {
    /// The quasi-steady states at `flow.m_t`.
    State(StateReport),
    /// A draining history.
    History(HistoryReport),
}

/// The range of α searched by `optimize` and by optimal histories (the extremes).
pub const ALPHA_RANGE: (f64, f64) = sieve_mono::optimum::ALPHA_RANGE;

/// The quasi-steady states of a validated scene at `flow.m_t`, with their first-order
/// corrections when `solver.order = "first"`.
///
/// # Errors
/// The model's errors as [`CliError`]s (no state: [`CliError::NoSolution`], exit 3).
pub fn run_state(scene: &Scene) -> Result<StateReport, CliError> {
    let model = Model::new(scene)?;
    let states = model.solve()?;
    let m_t = scene.flow.m_t;
    let mut solutions = Vec::with_capacity(states.states.len());
    for (i, s) in states.states.iter().enumerate() {
        let p = s.profiles(PROFILE_POINTS, scene.material.nu_m)?;
        solutions.push(StateSolution {
            label: format!("#{}", i + 1),
            scalars: Scalars::of(s, m_t),
            profiles: Profiles {
                y: p.y,
                nu: p.nu,
                w: p.w,
            },
            root: Root {
                bracket: [s.root.bracket.0, s.root.bracket.1],
                residual: s.root.residual,
                evaluations: s.root.evaluations,
                w_top_error: s.root.w_top_error,
            },
            first_order: match scene.solver.order {
                Order::Zeroth => None,
                Order::First => {
                    let c = model.first_order(s, FIRST_ORDER_TOLERANCE, FIRST_ORDER_ITERATIONS)?;
                    Some(FirstOrderReport {
                        m_dot: c.m_dot,
                        m_dot_zeroth: s.m_dot,
                        correction: c.correction,
                        depth: c.depth,
                        t1_base: c.t1_base,
                        nu1_base: c.nu1_base,
                        lambda1: c.lambda1,
                        profile: c.profile.clone(),
                    })
                }
            },
        });
    }
    Ok(StateReport {
        kind: "state",
        scene: scene.clone(),
        settings: Settings::new(&states.settings, scene),
        solutions,
        rejected: states
            .rejected
            .iter()
            .map(|((a, b), r)| Rejected {
                bracket: [*a, *b],
                reason: r.to_string(),
            })
            .collect(),
    })
}

/// A progress bar on stderr while a history runs (indicatif hides it when stderr is not a
/// terminal): the fraction of the mass to drain that the solves have reached, from the
/// library's progress report (`sieve_mono::Model::with_progress`), in thousandths.
fn history_bar(message: String) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(1000);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {percent}% {elapsed}") {
        bar.set_style(style);
    }
    bar.set_message(message);
    bar
}

/// The draining history of a validated scene with `[history]`.
///
/// # Errors
/// The model's errors as [`CliError`]s (the initial state's failure: exit 3).
pub fn run_history(scene: &Scene, h: &HistorySettings) -> Result<HistoryReport, CliError> {
    scene.validate_history()?;
    let cfg = scene.march_config();
    let bar = history_bar(format!(
        "draining m_t = {} to {}{}",
        scene.flow.m_t,
        h.m_end,
        if h.alpha.is_some() { " with alpha_opt" } else { "" }
    ));
    let (m0, m_end) = (scene.flow.m_t, h.m_end);
    let report_bar = bar.clone();
    // The trial stages of the march are not monotone in m_t: the bar keeps its highest point.
    let model = Model::new(scene)?.with_progress(std::sync::Arc::new(move |m: f64| {
        let done = ((m0 - m) / (m0 - m_end)).clamp(0.0, 1.0);
        let pos = (1000.0 * done) as u64;
        if pos > report_bar.position() {
            report_bar.set_position(pos);
        }
    }));
    let result: Result<DrainHistory, SieveError> = match h.alpha {
        None => model.drain(h.m_end, &h.t_star, &cfg),
        Some(HistoryAlpha::Optimal) => model.drain_optimal(
            h.m_end,
            &h.t_star,
            &cfg,
            ALPHA_RANGE,
            &MinimizeConfig::preset(scene.solver.preset.solve()),
        ),
    };
    bar.finish_and_clear();
    let d = result?;
    let points: Vec<HistoryPointReport> = d
        .points
        .iter()
        .map(|p| HistoryPointReport {
            t: p.t,
            m_t: p.m_t,
            m_dot: p.m_dot,
            w_top: p.w_top,
            nu_base: p.nu_base,
            w_base: p.w_base,
            depth: p.depth,
            alpha: p.alpha,
            m_dot_zeroth: p.first_order.map(|c| c.m_dot_zeroth),
            correction: p.first_order.map(|c| c.correction),
            corrected_height: p.first_order.map(|c| c.height),
        })
        .collect();
    Ok(HistoryReport {
        kind: "history",
        scene: scene.clone(),
        settings: Settings::new(model.solver_record(), scene),
        alpha: if h.alpha.is_some() { "optimal" } else { "scene" },
        order: d.order,
        history: HistoryArrays {
            t: points.iter().map(|p| p.t).collect(),
            m_t: points.iter().map(|p| p.m_t).collect(),
            m_dot: points.iter().map(|p| p.m_dot).collect(),
        },
        points,
        t_star: d.t_star.iter().map(|&(m_t, t)| TStar { m_t, t }).collect(),
        stop: StopReport::of(&d.stop),
        cost: HistoryCost {
            rate_evaluations: d.solves,
            steps: d.steps.0,
            rejected_steps: d.steps.1,
        },
    })
}

/// `granbc run` of a sieve scene: the draining history with `[history]`, else the states.
///
/// # Errors
/// As [`run_state`] and [`run_history`].
pub fn run_scene(scene: &Scene) -> Result<RunReport, CliError> {
    match &scene.history {
        Some(h) => Ok(RunReport::History(run_history(scene, h)?)),
        None => Ok(RunReport::State(run_state(scene)?)),
    }
}

/// A plot of `ys` columns of `rows` against column 0.
pub(crate) fn svg(
    title: &str,
    rows: &[Vec<f64>],
    x_label: &str,
    ys: &[(usize, String)],
    y_label: &str,
) -> String {
    plot::render(
        title,
        rows,
        &PlotSpec {
            x: 0,
            ys: ys.to_vec(),
            x_label: x_label.into(),
            y_label: y_label.into(),
        },
    )
}

impl StateReport {
    /// `scalars.csv`: a header, then one row per state.
    pub fn scalars_csv(&self) -> String {
        let mut s = format!("label,{}\n", SCALAR_COLUMNS.join(","));
        for sol in &self.solutions {
            let cells: Vec<String> = sol.scalars.values().iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{},{}", sol.label, cells.join(","));
        }
        s
    }

    /// The profile CSV of state `i` (`Y,nu,w`).
    pub fn profile_csv(&self, i: usize) -> Option<String> {
        let p = &self.solutions.get(i)?.profiles;
        let mut s = String::from("Y,nu,w\n");
        for k in 0..p.y.len() {
            let _ = writeln!(s, "{},{},{}", num(p.y[k]), num(p.nu[k]), num(p.w[k]));
        }
        Some(s)
    }

    fn summary(&self) -> String {
        let mut s = String::new();
        let n = self.solutions.len();
        let order = match self.scene.solver.order {
            Order::Zeroth => "section 6.3, zeroth order",
            Order::First => "section 6.3 with the first-order corrections of section 6.4",
        };
        let _ = writeln!(
            s,
            "{n} quasi-steady state{} at m_t = {} on the sieve ({order})",
            if n == 1 { "" } else { "s" },
            self.scene.flow.m_t
        );
        let _ = writeln!(s, "solver: {}", self.settings.line());
        // Each column as wide as its name (the residual names are long) and at least 13.
        let widths: Vec<usize> = SCALAR_COLUMNS.iter().map(|c| (c.len() + 1).max(13)).collect();
        let _ = writeln!(
            s,
            "{:<6}{}",
            "label",
            SCALAR_COLUMNS
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect::<String>()
        );
        for sol in &self.solutions {
            let _ = writeln!(
                s,
                "{:<6}{}",
                sol.label,
                sol.scalars
                    .values()
                    .iter()
                    .zip(&widths)
                    .map(|(v, w)| format!("{v:>w$.6e}"))
                    .collect::<String>()
            );
        }
        for sol in &self.solutions {
            if let Some(c) = &sol.first_order {
                let _ = writeln!(
                    s,
                    "{} first order: m_dot = {:.6e} (zeroth order {:.6e}, correction {:+.3} %), height L = {:.6}, T1(0) = {:.3e}, nu1(0) = {:.3e}, lambda1 = {:.3e}",
                    sol.label,
                    c.m_dot,
                    c.m_dot_zeroth,
                    100.0 * c.correction,
                    c.depth,
                    c.t1_base,
                    c.nu1_base,
                    c.lambda1
                );
            }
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

    /// `nu.svg`, `w.svg` against Y (`nu_N.svg`, `w_N.svg` per state when there are several).
    fn plots(&self) -> Vec<(String, String)> {
        type Field = fn(&Profiles) -> &Vec<f64>;
        let fields: [(&str, &str, Field); 2] = [
            ("nu", "Solid fraction nu(Y)", |p| &p.nu),
            ("w", "Granular temperature w(Y)", |p| &p.w),
        ];
        let mut out = Vec::new();
        for (stem, title, field) in fields {
            for (i, sol) in self.solutions.iter().enumerate() {
                let p = &sol.profiles;
                let rows: Vec<Vec<f64>> = p.y.iter().zip(field(p)).map(|(y, v)| vec![*y, *v]).collect();
                let name = if self.solutions.len() == 1 {
                    format!("{stem}.svg")
                } else {
                    format!("{stem}_{}.svg", i + 1)
                };
                out.push((name, svg(title, &rows, "Y", &[(1, sol.label.clone())], stem)));
            }
        }
        out
    }
}

impl HistoryReport {
    /// `history.csv`: `t,m_t,m_dot,w_top,nu_base,w_base,depth` (and `alpha` for an optimal
    /// history, `m_dot_zeroth,correction,corrected_height` for a corrected one), one row per
    /// accepted step.
    pub fn history_csv(&self) -> String {
        let optimal = self.alpha == "optimal";
        let corrected = self.order == Order::First;
        let mut s = String::from("t,m_t,m_dot,w_top,nu_base,w_base,depth");
        if optimal {
            s.push_str(",alpha");
        }
        if corrected {
            s.push_str(",m_dot_zeroth,correction,corrected_height");
        }
        s.push('\n');
        for p in &self.points {
            let _ = write!(
                s,
                "{},{},{},{},{},{},{}",
                num(p.t),
                num(p.m_t),
                num(p.m_dot),
                num(p.w_top),
                num(p.nu_base),
                num(p.w_base),
                num(p.depth)
            );
            if optimal {
                let _ = write!(s, ",{}", p.alpha.map_or(String::new(), num));
            }
            if corrected {
                for v in [p.m_dot_zeroth, p.correction, p.corrected_height] {
                    let _ = write!(s, ",{}", v.map_or(String::new(), num));
                }
            }
            s.push('\n');
        }
        s
    }

    /// `t_star.csv`: `m_t,t,reached` (an empty `t` and `reached = false` where the hold-up
    /// was not reached).
    pub fn t_star_csv(&self) -> String {
        let mut s = String::from("m_t,t,reached\n");
        for ts in &self.t_star {
            let _ = writeln!(
                s,
                "{},{},{}",
                num(ts.m_t),
                ts.t.map_or(String::new(), num),
                ts.t.is_some()
            );
        }
        s
    }

    fn summary(&self) -> String {
        let mut s = String::new();
        let h = self.scene.history.as_ref();
        let _ = writeln!(
            s,
            "draining history from m_t = {} to {} ({}; {}): {} accepted steps, {} rejected, {} rate evaluations",
            self.scene.flow.m_t,
            h.map_or(f64::NAN, |h| h.m_end),
            if self.alpha == "optimal" {
                "alpha = alpha_opt(m_t)"
            } else {
                "the scene's vibration"
            },
            match self.order {
                Order::Zeroth => "zeroth-order rates, section 6.3",
                Order::First => "first-order corrected rates, section 6.4",
            },
            self.cost.steps,
            self.cost.rejected_steps,
            self.cost.rate_evaluations
        );
        let _ = writeln!(s, "stop: {}", self.stop.text());
        let m = &self.settings.march;
        let _ = writeln!(
            s,
            "march: {}, rtol = {:e}, atol = {:e}, at most {} steps; solver: {}",
            m.method,
            m.rtol,
            m.atol,
            m.max_steps,
            self.settings.line()
        );
        for ts in &self.t_star {
            let _ = writeln!(
                s,
                "t* at m_t = {}: {}",
                ts.m_t,
                ts.t.map_or("not reached".to_string(), |t| format!("{t:.6e}"))
            );
        }
        if let (Some(first), Some(last)) = (self.points.first(), self.points.last()) {
            let _ = writeln!(
                s,
                "m_dot from {:.6e} (t = 0) to {:.6e} (t = {:.6e}, m_t = {:.6})",
                first.m_dot, last.m_dot, last.t, last.m_t
            );
            if let (Some(c0), Some(c1)) = (first.correction, last.correction) {
                let _ = writeln!(
                    s,
                    "first-order correction of m_dot: {:+.3} % at m_t = {} to {:+.3} % at m_t = {:.6}",
                    100.0 * c0,
                    first.m_t,
                    100.0 * c1,
                    last.m_t
                );
            }
        }
        s
    }

    fn plots(&self) -> Vec<(String, String)> {
        let rows = |f: fn(&HistoryPointReport) -> f64| -> Vec<Vec<f64>> {
            self.points.iter().map(|p| vec![p.t, f(p)]).collect()
        };
        vec![
            (
                "m_t.svg".into(),
                svg(
                    "Hold-up m_t(t)",
                    &rows(|p| p.m_t),
                    "t",
                    &[(1, "m_t".into())],
                    "m_t",
                ),
            ),
            (
                "m_dot.svg".into(),
                svg(
                    "Flow rate m_dot(t)",
                    &rows(|p| p.m_dot),
                    "t",
                    &[(1, "m_dot".into())],
                    "m_dot",
                ),
            ),
        ]
    }
}

impl Report for RunReport {
    fn summary(&self) -> String {
        match self {
            RunReport::State(r) => r.summary(),
            RunReport::History(r) => r.summary(),
        }
    }

    /// The scalar table of the states; for a history, `history.csv`, a blank line, a `#`
    /// line and `t_star.csv`.
    fn csv(&self) -> String {
        match self {
            RunReport::State(r) => r.scalars_csv(),
            RunReport::History(r) => format!(
                "{}\n# t_star: the time each hold-up was reached (t empty: not reached)\n{}",
                r.history_csv(),
                r.t_star_csv()
            ),
        }
    }

    /// `result.json`, or `scalars.csv` + `profile_N.csv` (states) / `history.csv` +
    /// `t_star.csv` (history); with `plot`, `nu.svg`, `w.svg` (states) or `m_t.svg`,
    /// `m_dot.svg` (history).
    fn files(&self, format: Format, plot: bool) -> Result<Vec<(String, String)>, CliError> {
        let mut files: Vec<(String, String)> = Vec::new();
        match (format, self) {
            (Format::Json, _) => files.push(("result.json".into(), to_json(self)?)),
            (Format::Csv, RunReport::State(r)) => {
                files.push(("scalars.csv".into(), r.scalars_csv()));
                for i in 0..r.solutions.len() {
                    if let Some(text) = r.profile_csv(i) {
                        files.push((format!("profile_{}.csv", i + 1), text));
                    }
                }
            }
            (Format::Csv, RunReport::History(r)) => {
                files.push(("history.csv".into(), r.history_csv()));
                files.push(("t_star.csv".into(), r.t_star_csv()));
            }
        }
        if plot {
            files.extend(match self {
                RunReport::State(r) => r.plots(),
                RunReport::History(r) => r.plots(),
            });
        }
        Ok(files)
    }
}

/// The units of a Chapter 6 scene and result, as `describe` states them (the
/// nondimensionalization of §6.2: lengths in σ, velocities in √(gσ), time in √(σ/g)).
pub const UNITS: &str = "\
units (section 6.2, characteristic velocity a = sqrt(g sigma); sigma the particle diameter, g gravity, rho_p the particles' mass density):
  lengths in sigma: Y (height above the mesh plane), depth (beta); mesh spacings delta, delta_t, delta_tau in particle diameters (eq. (6.60): r_t = 1/delta_t, r_tau = 1/delta_tau)
  velocities in sqrt(g sigma): w (w_top, w_base; w^2 = T/(g sigma) is the granular temperature)
  time in sqrt(sigma/g): t and t* of a history
  hold-up m_t = integral of nu dY (eq. (6.23)), history.m_end, history.t_star: mass per unit sieve area in units of rho_p sigma
  flow rate m_dot (eq. (6.34)): mass per unit time and unit sieve area in units of rho_p sigma sqrt(g sigma)
  vibration: alpha = V/sqrt(g sigma) (eq. (3.39)); vt2, vn2, vtau2 are fractions of V^2 (sum 3, eq. (3.40)); b12, b13, b23 = B_ij/V^2
  lambda (the fibres' shielding factor), e, e_w, nu, nu_m: dimensionless
";

/// `describe` of a sieve scene: the model terms, the corrected equations used, the solver and
/// history settings and the units.
///
/// # Errors
/// The scene's and the model's errors.
pub fn describe(scene: &Scene) -> Result<String, SieveError> {
    scene.validate_history()?;
    let model = Model::new(scene)?;
    let (dt, dtau) = model.spacings();
    let (rt, rtau) = (1.0 / dt, 1.0 / dtau);
    let v = scene.vibration.to_vibration()?;
    let b = v.b();
    let m = &scene.material;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "scene: e = {}, e_w = {}, nu_m = {}; hold-up m_t = {} (eq. (6.23)); horizontal sieve, section 6.3",
        m.e, m.e_w, m.nu_m, scene.flow.m_t
    );
    let _ = writeln!(
        out,
        "mesh: delta_t = {dt}, delta_tau = {dtau} (eq. (6.60)); r_t = {rt:.6}, r_tau = {rtau:.6}; open area (1 - r_t)(1 - r_tau) = {:.6}",
        (1.0 - rt) * (1.0 - rtau)
    );
    let _ = writeln!(
        out,
        "vibration: alpha = {:.6}, B/(sigma g) = [[{:.6}, {:.6}, {:.6}], [., {:.6}, {:.6}], [., ., {:.6}]]",
        v.alpha(),
        b[0][0],
        b[0][1],
        b[0][2],
        b[1][1],
        b[1][2],
        b[2][2]
    );
    let _ = writeln!(
        out,
        "column (free surface to the mesh, depth coordinate z = beta - Y), zeroth order:"
    );
    let _ = writeln!(out, "  T0' = 2 T0 H0                               eq. (6.28)");
    let _ = writeln!(
        out,
        "  H0' with + 3(1 - e)/M0 (sign corrected)     eq. (6.29), docs/errata.md"
    );
    let _ = writeln!(out, "  nu0'                                        eq. (6.30)");
    let _ = writeln!(
        out,
        "  free surface: nu = {:e}, H = 0 (Q = 0), P(beta)/m_t <= {:e}   eq. (6.31)",
        scene.flow.nu_top,
        sieve_mono::quasi::SURFACE_PRESSURE_TOLERANCE
    );
    let _ = writeln!(
        out,
        "  integrated in s = ln P (P = P_top + hold-up above; full shots DOP853, scan shots Dormand-Prince 5(4)); state: logit(nu/nu_m), ln w, H = w'/w, depth z, dissipation integral"
    );
    let _ = writeln!(
        out,
        "sieve (boundary conditions at the mesh plane Y = 0), rates of boundary::sieve::monosized:"
    );
    let _ = writeln!(
        out,
        "  lambda0 from M^C - M~^T = P0 (Omega^2 terms, one normalisation)   eq. (6.32) corrected"
    );
    let _ = writeln!(
        out,
        "  Q0 = F0 - D0 - E~0^T + (3/2) m_dot w0^2 = -2 k0 T0 H0: the shooting residual in w_top   eq. (6.33) corrected"
    );
    let _ = writeln!(
        out,
        "  m_dot with (1 - r_t)(1 - r_tau) (the effusion law)   eq. (6.34) corrected"
    );
    let _ = writeln!(
        out,
        "mass-flux law: {} (sieve_mono::flux; a discrete-element simulation of the Fig 6.4 case passes several to tens of times more: docs/validation.md)",
        model.flux_law()
    );
    let _ = writeln!(
        out,
        "order of the solution: {} (solver.order)",
        match scene.solver.order {
            Order::Zeroth => "zeroth (section 6.3)",
            Order::First => "first (section 6.4 corrections added to run's states)",
        }
    );
    let _ = writeln!(
        out,
        "checks: hydrostatics |P0(0) - P0(beta) - m_t|/m_t and the global energy balance to {:e}",
        scene.solver.check_tolerance
    );
    let settings = Settings::new(model.solver_record(), scene);
    let _ = writeln!(out, "solver: {}", settings.line());
    match &scene.history {
        None => {
            let _ = writeln!(out, "run: the quasi-steady state(s) at m_t = {}", scene.flow.m_t);
        }
        Some(h) => {
            let mk = &settings.march;
            let _ = writeln!(
                out,
                "run: the draining history dm_t/dt = -m_dot(m_t) (eq. (6.35), error-controlled {} instead of forward Euler; rtol = {:e}, atol = {:e}, at most {} steps) from m_t = {} to {}; t* at {:?}; {}",
                mk.method,
                mk.rtol,
                mk.atol,
                mk.max_steps,
                scene.flow.m_t,
                h.m_end,
                h.t_star,
                match h.alpha {
                    Some(HistoryAlpha::Optimal) => format!(
                        "alpha = alpha_opt(m_t) in [{}, {}] at every rate",
                        ALPHA_RANGE.0, ALPHA_RANGE.1
                    ),
                    None => "the scene's vibration throughout".to_string(),
                }
            );
        }
    }
    out.push_str(UNITS);
    Ok(out)
}

/// `granbc optimize` of a sieve scene: α_opt in [0.05, 10] (key
/// `vibration.statistical.alpha`, Figs 6.11, 6.12) or the optimum V_n² in [0, 3] with
/// V_t² = 3 − V_n², V_τ² = 0 (key `vibration.statistical.vn2`, Fig 6.17), at the scene's
/// hold-up.
///
/// # Errors
/// [`CliError::OptimizeParameter`] for another key; the model's errors (a harmonic
/// vibration names `vibration.harmonic`).
pub fn optimize_report(scene: &Scene, key: &str) -> Result<OptimizeReport, CliError> {
    let model = Model::new(scene)?;
    let cfg = MinimizeConfig::preset(scene.solver.preset.solve());
    let (opt, range, fixed) = match key {
        "vibration.statistical.alpha" => {
            let o = model.optimum_alpha(ALPHA_RANGE, &cfg)?;
            let fixed = match scene.vibration {
                boundary_spec::VibrationSpec::Statistical(v) => format!(
                    "m_t = {}, V_t^2 = {}, V_n^2 = {}, V_tau^2 = {}",
                    scene.flow.m_t, v.vt2, v.vn2, v.vtau2
                ),
                boundary_spec::VibrationSpec::Harmonic(_) => format!("m_t = {}", scene.flow.m_t),
            };
            (o, ALPHA_RANGE, fixed)
        }
        "vibration.statistical.vn2" => {
            let o = model.optimum_normal_fraction(&cfg)?;
            let alpha = match scene.vibration {
                boundary_spec::VibrationSpec::Statistical(v) => v.alpha,
                boundary_spec::VibrationSpec::Harmonic(_) => f64::NAN,
            };
            (
                o,
                (0.0, 3.0),
                format!(
                    "m_t = {}, alpha = {alpha}, V_t^2 = 3 - V_n^2, V_tau^2 = 0",
                    scene.flow.m_t
                ),
            )
        }
        other => return Err(crate::app::unsupported_optimize::<Sieve>(other)),
    };
    let settings = Settings::new(model.solver_record(), scene);
    Ok(OptimizeReport {
        application: Sieve::NAME.into(),
        parameter: key.into(),
        objective: "m_dot".into(),
        fixed,
        range: [range.0, range.1],
        value: opt.value,
        objective_value: opt.m_dot,
        bracket: [opt.bracket.0, opt.bracket.1],
        tolerance: opt.bracket.1 - opt.bracket.0,
        at_bound: opt.at_bound.map(|b| match b {
            Bound::Lower => "lower".to_string(),
            Bound::Upper => "upper".to_string(),
        }),
        method: format!(
            "a {} scan of {} points over [{}, {}], then Brent's maximizer to x_rtol = {:e}, x_atol = {:e} (solve::minimize); every evaluation a quasi-steady solve",
            if key.ends_with("alpha") {
                "log-spaced"
            } else {
                "uniform"
            },
            cfg.scan_points,
            range.0,
            range.1,
            cfg.x_rtol,
            cfg.x_atol
        ),
        settings: serde_json::json!({
            "x_rtol": cfg.x_rtol,
            "x_atol": cfg.x_atol,
            "scan_points": cfg.scan_points,
            "max_evaluations": cfg.max_evaluations,
            "solver": serde_json::to_value(settings).unwrap_or_default(),
        }),
        solves: opt.solves,
    })
}

impl Application for Sieve {
    const NAME: &'static str = "sieve";
    type Scene = Scene;
    type Error = SieveError;
    type Report = RunReport;
    type Scalars = Scalars;
    type Settings = Settings;
    const SCALAR_COLUMNS: &'static [&'static str] = &SCALAR_COLUMNS;

    /// The scene's ranges. The history against the hold-up (`history.m_end` below
    /// `flow.m_t`, …: [`Scene::validate_history`]) is checked where a history is run or
    /// described, not here: a sweep tabulates states, and sweeping `flow.m_t` of a history
    /// scene (ṁ against m_t, Fig 6.4) passes hold-ups at and below `history.m_end`.
    fn validate(scene: &Scene) -> Result<(), SieveError> {
        scene.validate()
    }

    fn describe(scene: &Scene) -> Result<String, SieveError> {
        describe(scene)
    }

    fn settings(scene: &Scene) -> Result<Settings, SieveError> {
        Ok(Settings::new(Model::new(scene)?.solver_record(), scene))
    }

    fn run(scene: &Scene) -> Result<RunReport, CliError> {
        run_scene(scene)
    }

    /// The quasi-steady states at `flow.m_t` (a sweep tabulates states, not histories).
    fn solve_point(scene: &Scene) -> Result<Vec<(String, Scalars)>, SieveError> {
        let states = Model::new(scene)?.solve()?;
        Ok(states
            .states
            .iter()
            .enumerate()
            .map(|(i, s)| (format!("#{}", i + 1), Scalars::of(s, scene.flow.m_t)))
            .collect())
    }

    fn scalar_values(s: &Scalars) -> Vec<f64> {
        s.values().to_vec()
    }

    const OPTIMIZE_PARAMS: &'static [&'static str] = &OPTIMIZE_PARAMS;

    fn optimize(scene: &Scene, key: &str) -> Result<OptimizeReport, CliError> {
        optimize_report(scene, key)
    }
}

impl AppError for SieveError {
    fn kind(&self) -> ErrorKind {
        match self {
            SieveError::OutOfRange { key, value, range } => ErrorKind::OutOfRange {
                key: (*key).into(),
                value: *value,
                range: (*range).into(),
            },
            SieveError::KeyChoice { keys, reason } => ErrorKind::KeyChoice {
                keys: (*keys).into(),
                reason: (*reason).into(),
            },
            SieveError::Vibration(spec) => spec.kind(),
            SieveError::NoQuasiSteadyState { .. }
            | SieveError::NoEvaluablePoint { .. }
            | SieveError::AllRejected { .. }
            | SieveError::CheckFailed { .. }
            | SieveError::ReachedPacking { .. }
            | SieveError::HoldupNotReached { .. }
            | SieveError::NegativeShielding { .. } => ErrorKind::NoSolution {
                message: self.to_string(),
            },
            _ => ErrorKind::Failed,
        }
    }
}
