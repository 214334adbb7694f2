//! The `sieve-binary` application (Chapter 7): binary mixtures segregating and draining on a
//! horizontal vibrating sieve (`application = "sieve-binary"`; the scene is
//! [`sieve_binary::Scene`]).
//!
//! `granbc run` on a scene without a `[history]` table writes the quasi-steady state at
//! (`flow.m_ta`, `flow.m_tb`) (§7.3, [`sieve_binary::Model::solve`]): `{ "kind": "state",
//! "scene", "settings", "passes", "solutions": [ { "label": "state", "scalars", "profiles": {
//! "Y", "nu_a", "nu_b", "nu", "w", "q" }, "velocities": { "Y", "u_a", "u_b", … }, "root" } ]
//! }`. The velocities u_A, u_B of (7.25)–(7.26) cost several accurate solves: they are computed
//! only where a species passes the mesh (at an impenetrable mesh both are zero by definition,
//! and `velocities` is left out with a `velocities_note` saying why).
//!
//! With a `[history]` table it writes the sieving history d(m_tA, m_tB)/dt = −(ṁ_A, ṁ_B)
//! (eq. (7.42) integrated with error control, [`sieve_binary::Model::drain_scene`]): `{
//! "kind": "history", "scene", "settings", "passes", "end", "points": [ … ], "history": { "t",
//! "m_ta", "m_tb", "m_dot_a", "m_dot_b" }, "t_star": [ { "species", "m_t", "t" } ],
//! "overtaking", "stop": { "kind", … }, "cost": { "solves", "steps", "rejected" } }`, `t`
//! null where a hold-up was not reached, `overtaking` null unless ṁ_B overtakes ṁ_A (both
//! species passing, Fig 7.33). `sweep` tabulates the quasi-steady scalars
//! ([`SCALAR_COLUMNS`]).
//!
//! The application computes nothing of its own: every number is the library's (the profiles
//! are the library's dense output read at evenly spaced heights).

use crate::CliError;
use crate::app::{AppError, Application, ErrorKind, Report};
use crate::report::{Format, num, to_json};
use crate::sieve::{MarchRecord, method_name, svg, tolerances};
use serde::Serialize;
use sieve_binary::scene::PresetName;
use sieve_binary::{BinaryError, DrainHistory, HistoryStop, Model, QuasiSteady, Scene, SolverRecord};
use std::fmt::Write as _;

/// The Chapter 7 application.
#[derive(Debug, Clone, Copy)]
pub struct SieveBinary;

/// Points of the profiles of a state, evenly spaced from the mesh (Y = 0) to the free surface
/// (Y = β); the velocities are asked for at the same heights.
pub const PROFILE_POINTS: usize = 101;

/// The label of the one quasi-steady state of a run or a sweep point.
pub const STATE_LABEL: &str = "state";

/// The solver settings a binary scene resolves to (from [`SolverRecord`] and the scene).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// Accuracy preset (`fast`, `default`, `accurate`).
    pub preset: &'static str,
    /// The integrator of the refined shots (`dop853`).
    pub method: &'static str,
    /// ODE relative tolerance of the refined shots.
    pub rtol: f64,
    /// ODE absolute tolerance of the refined shots.
    pub atol: f64,
    /// Step budget of a refined shot.
    pub max_steps: usize,
    /// The integrator of the scan shots (`dormand_prince`).
    pub scan_method: &'static str,
    /// ODE relative tolerance of the scan shots.
    pub scan_rtol: f64,
    /// ODE absolute tolerance of the scan shots.
    pub scan_atol: f64,
    /// Step budget of a scan shot.
    pub scan_max_steps: usize,
    /// The range of w_top searched (`solver.w_top_min`, `solver.w_top_max`).
    pub w_top_range: [f64; 2],
    /// The largest |ln(ν_B/ν_A)| at the free surface searched (`solver.ln_ratio_max`).
    pub ln_ratio_max: f64,
    /// Largest relative residual of hydrostatics and of the hold-ups of an accepted state
    /// (`solver.check_tolerance`).
    pub check_tolerance: f64,
    /// The mixture's ν at the free surface (`flow.nu_top`).
    pub nu_top: f64,
    /// The time march of a history (used only with `[history]`).
    pub march: MarchRecord,
}

fn preset_name(p: PresetName) -> &'static str {
    match p {
        PresetName::Fast => "fast",
        PresetName::Default => "default",
        PresetName::Accurate => "accurate",
    }
}

impl Settings {
    /// The settings of a model's record and scene.
    pub fn new(r: &SolverRecord, scene: &Scene) -> Self {
        let (rtol, atol, max_steps) = tolerances(&r.ode);
        let (scan_rtol, scan_atol, scan_max_steps) = tolerances(&r.scan_ode);
        Settings {
            preset: preset_name(r.preset),
            method: method_name(&r.ode),
            rtol,
            atol,
            max_steps,
            scan_method: method_name(&r.scan_ode),
            scan_rtol,
            scan_atol,
            scan_max_steps,
            w_top_range: [r.w_range.0, r.w_range.1],
            ln_ratio_max: r.ln_ratio_max,
            check_tolerance: r.check_tolerance,
            nu_top: scene.flow.nu_top,
            march: MarchRecord::from_config(&scene.march_config()),
        }
    }

    /// One-line description.
    pub fn line(&self) -> String {
        format!(
            "preset {}; Dormand-Prince 8(5,3), rtol = {:e}, atol = {:e}, at most {} steps a shot (scan: Dormand-Prince 5(4) at {:e}); w_top searched in [{:e}, {:e}], |ln(nu_B/nu_A)| at the free surface up to {}; hydrostatics and hold-ups to {:e}",
            self.preset,
            self.rtol,
            self.atol,
            self.max_steps,
            self.scan_rtol,
            self.w_top_range[0],
            self.w_top_range[1],
            self.ln_ratio_max,
            self.check_tolerance,
        )
    }
}

/// Which species pass the mesh (Δ_i > 1, §7.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Passes {
    /// Species A (the reference, diameter σ_A).
    pub a: bool,
    /// Species B (diameter r σ_A).
    pub b: bool,
}

impl Passes {
    /// What the model's mesh lets through.
    ///
    /// # Errors
    /// The rates' errors (none for species 0 and 1).
    pub fn of(model: &Model) -> Result<Self, BinaryError> {
        Ok(Passes {
            a: model.sieve().can_pass(0)?,
            b: model.sieve().can_pass(1)?,
        })
    }

    /// In words, e.g. `species A passes, species B cannot`.
    pub fn text(&self) -> String {
        let word = |p: bool| if p { "passes" } else { "cannot pass" };
        let tail = match (self.a, self.b) {
            (false, false) => ": an impenetrable mesh, nothing drains (section 7.4)",
            (true, true) => ": both drain (Fig 7.33)",
            _ => "",
        };
        format!("species A {}, species B {}{tail}", word(self.a), word(self.b))
    }
}

/// The scalars of one quasi-steady state (the sweep's columns, [`SCALAR_COLUMNS`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scalars {
    /// The hold-up of A, m_tA = ∫ν_A dY (7.24).
    pub m_ta: f64,
    /// The hold-up of B, m_tB = ∫ν_B dY.
    pub m_tb: f64,
    /// ṁ_A, the flow rate of A through the mesh, eq. (7.41) corrected (0 where A cannot pass).
    pub m_dot_a: f64,
    /// ṁ_B, eq. (7.41) corrected.
    pub m_dot_b: f64,
    /// The free-surface temperature w_top = √T_top (the first shooting unknown).
    pub w_top: f64,
    /// φ = ln(ν_B/ν_A) at the free surface (the second shooting unknown).
    pub ln_ratio_top: f64,
    /// The degree of segregation D, eq. (7.46) corrected: 0 mixed, 1 fully segregated.
    pub segregation: f64,
    /// The height β of the free surface above the mesh.
    pub depth: f64,
    /// ν_A at the mesh.
    pub nu_a_base: f64,
    /// ν_B = r³ n_B at the mesh.
    pub nu_b_base: f64,
    /// w = √T at the mesh.
    pub w_base: f64,
    /// λ_A = λ_B, the shielding factor from the momentum balance (7.28) corrected.
    pub lambda: f64,
    /// The largest ν = ν_A + ν_B in the column (the closure allows ν up to
    /// [`sieve_binary::model::NU_GUARD`], beyond the random close packing of real spheres).
    pub nu_max: f64,
}

/// The scalar names in CSV column order (the fields of [`Scalars`]).
pub const SCALAR_COLUMNS: [&str; 13] = [
    "m_ta",
    "m_tb",
    "m_dot_a",
    "m_dot_b",
    "w_top",
    "ln_ratio_top",
    "segregation",
    "depth",
    "nu_a_base",
    "nu_b_base",
    "w_base",
    "lambda",
    "nu_max",
];

impl Scalars {
    /// The scalars of a state of a scene with size ratio `r`.
    pub fn of(s: &QuasiSteady, r: f64) -> Self {
        Scalars {
            m_ta: s.m_t[0],
            m_tb: s.m_t[1],
            m_dot_a: s.m_dot[0],
            m_dot_b: s.m_dot[1],
            w_top: s.top[0],
            ln_ratio_top: s.top[1],
            segregation: s.segregation,
            depth: s.base.depth,
            nu_a_base: s.base.n[0],
            nu_b_base: r.powi(3) * s.base.n[1],
            w_base: s.base.temperature.sqrt(),
            lambda: s.base.lambda,
            nu_max: s.nu_max,
        }
    }

    /// The values in [`SCALAR_COLUMNS`] order.
    pub fn values(&self) -> [f64; 13] {
        [
            self.m_ta,
            self.m_tb,
            self.m_dot_a,
            self.m_dot_b,
            self.w_top,
            self.ln_ratio_top,
            self.segregation,
            self.depth,
            self.nu_a_base,
            self.nu_b_base,
            self.w_base,
            self.lambda,
            self.nu_max,
        ]
    }
}

/// Profiles of a state against the height above the mesh, as JSON arrays.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Profiles {
    /// Height above the mesh.
    #[serde(rename = "Y")]
    pub y: Vec<f64>,
    /// ν_A(Y).
    pub nu_a: Vec<f64>,
    /// ν_B(Y).
    pub nu_b: Vec<f64>,
    /// ν = ν_A + ν_B, the mixture's solid fraction.
    pub nu: Vec<f64>,
    /// w(Y) = √T.
    pub w: Vec<f64>,
    /// The energy flux Q(Y) (7.19), positive upward.
    pub q: Vec<f64>,
}

/// The profiles of `state` at the heights `ys` (each in [0, β]), from
/// [`sieve_binary::Model::profile_at`] (its dense output). Heights outside [0, β] are left out.
///
/// # Errors
/// None for a state the model solved (the signature keeps the room for one).
pub fn profiles_at(model: &Model, state: &QuasiSteady, ys: &[f64]) -> Result<Profiles, BinaryError> {
    let mut p = Profiles::default();
    for pt in ys.iter().filter_map(|&y| model.profile_at(state, y)) {
        p.y.push(pt.y);
        p.nu_a.push(pt.nu_a);
        p.nu_b.push(pt.nu_b);
        p.nu.push(pt.nu_a + pt.nu_b);
        p.w.push(pt.w);
        p.q.push(pt.q);
    }
    Ok(p)
}

/// [`PROFILE_POINTS`] evenly spaced heights from 0 to `beta` (the last exactly `beta`).
pub fn heights(beta: f64) -> Vec<f64> {
    let n = PROFILE_POINTS - 1;
    (0..=n)
        .map(|k| if k == n { beta } else { beta * k as f64 / n as f64 })
        .collect()
}

/// The mean velocities normal to the mesh (7.25)–(7.26) of a state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Velocities {
    /// Heights above the mesh (those of the profiles below the free surface of every
    /// perturbed state the derivatives need).
    #[serde(rename = "Y")]
    pub y: Vec<f64>,
    /// u_A(Y), negative downward.
    pub u_a: Vec<f64>,
    /// u_B(Y).
    pub u_b: Vec<f64>,
    /// The steps h of the differences in m_tA and m_tB (0 where the rate it multiplies is 0).
    pub step: [f64; 2],
    /// The largest estimated absolute error of the derivatives ∂N_i/∂m_tj.
    pub derivative_error: f64,
}

/// How a state's pair of unknowns was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    /// The energy residual at the mesh (7.34), relative to the gross energy throughput.
    pub energy_residual: f64,
    /// The hold-up residual of A, ln(m_A/m_tA).
    pub holdup_residual: f64,
    /// Shots the solve took.
    pub evaluations: usize,
}

/// The quasi-steady state of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateSolution {
    /// [`STATE_LABEL`].
    pub label: String,
    /// The scalars.
    pub scalars: Scalars,
    /// The profiles on [`PROFILE_POINTS`] heights from the mesh to the free surface.
    pub profiles: Profiles,
    /// u_A, u_B where a species passes the mesh; absent otherwise (see `velocities_note`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocities: Option<Velocities>,
    /// Why `velocities` is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocities_note: Option<String>,
    /// How the state was found.
    pub root: Root,
}

/// `granbc run` of a scene without `[history]`: the quasi-steady state at the hold-ups.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateReport {
    /// `state`.
    pub kind: &'static str,
    /// The scene, echoed back.
    pub scene: Scene,
    /// The solver settings used.
    pub settings: Settings,
    /// Which species pass the mesh.
    pub passes: Passes,
    /// The state (one: the cold solve finds one pair of free-surface unknowns).
    pub solutions: Vec<StateSolution>,
}

/// One accepted point of a history: the quasi-steady scalars at that time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryPointReport {
    /// Time, in √(σ_A/g).
    pub t: f64,
    /// Hold-up of A.
    pub m_ta: f64,
    /// Hold-up of B.
    pub m_tb: f64,
    /// ṁ_A.
    pub m_dot_a: f64,
    /// ṁ_B.
    pub m_dot_b: f64,
    /// w_top.
    pub w_top: f64,
    /// φ = ln(ν_B/ν_A) at the free surface.
    pub ln_ratio_top: f64,
    /// The degree of segregation D (7.46) corrected.
    pub segregation: f64,
    /// Depth β.
    pub depth: f64,
    /// ν_A at the mesh.
    pub nu_a_base: f64,
    /// ν_B at the mesh.
    pub nu_b_base: f64,
    /// w at the mesh.
    pub w_base: f64,
}

/// The history as columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryArrays {
    /// Times of the accepted points.
    pub t: Vec<f64>,
    /// Hold-ups of A.
    pub m_ta: Vec<f64>,
    /// Hold-ups of B.
    pub m_tb: Vec<f64>,
    /// Flow rates of A.
    pub m_dot_a: Vec<f64>,
    /// Flow rates of B.
    pub m_dot_b: Vec<f64>,
}

/// The time t* at which one species reached a hold-up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TStar {
    /// `A` or `B`.
    pub species: &'static str,
    /// The hold-up of that species.
    pub m_t: f64,
    /// The time it was reached; `None` (null): not reached before the history stopped.
    pub t: Option<f64>,
}

/// Where the history was asked to end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndReport {
    /// `history.m_end_a`, `history.m_end_b` or `history.t_end`.
    pub key: &'static str,
    /// Its value.
    pub value: f64,
}

/// The moment ṁ_B overtakes ṁ_A.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OvertakingReport {
    /// The time.
    pub t: f64,
    /// m_tA then.
    pub m_ta: f64,
    /// m_tB then.
    pub m_tb: f64,
    /// The fraction of A passed by then, 1 − m_tA(t)/m_tA(0).
    pub passed_a: f64,
    /// The fraction of B passed by then.
    pub passed_b: f64,
    /// The common flow rate there.
    pub m_dot: f64,
}

/// Why a history stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopReport {
    /// It reached its end.
    Reached,
    /// The quasi-steady state ceased to exist beyond the last accepted point.
    Ceased {
        /// The last accepted time.
        t: f64,
        /// The last accepted hold-up of A.
        m_ta: f64,
        /// The last accepted hold-up of B.
        m_tb: f64,
        /// Why the state beyond could not be solved.
        message: String,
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
                m_ta: m_t[0],
                m_tb: m_t[1],
                message: error.to_string(),
            },
            HistoryStop::Budget { what, t } => StopReport::Budget { what, t: *t },
        }
    }

    fn text(&self) -> String {
        match self {
            StopReport::Reached => "reached the end".into(),
            StopReport::Ceased {
                t,
                m_ta,
                m_tb,
                message,
            } => format!(
                "the quasi-steady state ceased to exist beyond (m_tA, m_tB) = ({m_ta}, {m_tb}) (t = {t}): {message}"
            ),
            StopReport::Budget { what, t } => format!("stopped by the march's {what} at t = {t}"),
        }
    }
}

/// The cost of a history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryCost {
    /// Quasi-steady solves (rate evaluations, failed ones and the overtaking's included).
    pub solves: usize,
    /// Accepted march steps.
    pub steps: usize,
    /// Rejected march steps.
    pub rejected: usize,
}

/// `granbc run` of a scene with `[history]`: the sieving history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryReport {
    /// `history`.
    pub kind: &'static str,
    /// The scene, echoed back.
    pub scene: Scene,
    /// The solver settings used (the march's in `settings.march`).
    pub settings: Settings,
    /// Which species pass the mesh.
    pub passes: Passes,
    /// Where the history was asked to end.
    pub end: EndReport,
    /// Every accepted point (the last one at the end hold-up when it was reached).
    pub points: Vec<HistoryPointReport>,
    /// The history as columns.
    pub history: HistoryArrays,
    /// The times of the `history.t_star_a` hold-ups, of the `history.t_star_b` hold-ups, then
    /// of the end hold-up (`history.m_end_a` or `m_end_b`; none for `history.t_end`).
    pub t_star: Vec<TStar>,
    /// When ṁ_B overtakes ṁ_A (only where both species pass); null if it does not within
    /// the history.
    pub overtaking: Option<OvertakingReport>,
    /// Why it stopped.
    pub stop: StopReport,
    /// What it cost.
    pub cost: HistoryCost,
}

/// What `granbc run` produces for a binary scene.
// One report per run: the size difference of the variants costs nothing, and boxing them
// would only obscure the matches.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RunReport {
    /// The quasi-steady state at the hold-ups.
    State(StateReport),
    /// A sieving history.
    History(HistoryReport),
}

/// The velocities of a state, or why there are none.
fn velocities(model: &Model, state: &QuasiSteady, ys: &[f64]) -> (Option<Velocities>, Option<String>) {
    if state.m_dot.iter().all(|m| *m == 0.0) {
        return (
            None,
            Some(
                "neither species passes the mesh: u_A = u_B = 0 by (7.25)-(7.26) (m_dot_A = m_dot_B = 0), not computed"
                    .into(),
            ),
        );
    }
    match model.velocities(state, ys) {
        Ok(v) => {
            let derivative_error = v
                .dn_dm_error
                .iter()
                .flatten()
                .flatten()
                .fold(0.0_f64, |m, e| m.max(*e));
            (
                Some(Velocities {
                    y: v.y,
                    u_a: v.u_a,
                    u_b: v.u_b,
                    step: v.step,
                    derivative_error,
                }),
                None,
            )
        }
        Err(e) => (
            None,
            Some(format!(
                "the perturbed states the derivatives of (7.25)-(7.26) need could not be solved: {e}"
            )),
        ),
    }
}

/// The quasi-steady state of a validated scene at its hold-ups, with its profiles and (where a
/// species passes) its velocities.
///
/// # Errors
/// The model's errors as [`CliError`]s (no state: [`CliError::NoSolution`], exit 3).
pub fn run_state(scene: &Scene) -> Result<StateReport, CliError> {
    let model = Model::new(scene)?;
    let passes = Passes::of(&model)?;
    let state = model.solve()?;
    let ys = heights(state.base.depth);
    let profiles = profiles_at(&model, &state, &ys)?;
    let (velocities, velocities_note) = velocities(&model, &state, &ys);
    Ok(StateReport {
        kind: "state",
        scene: scene.clone(),
        settings: Settings::new(model.record(), scene),
        passes,
        solutions: vec![StateSolution {
            label: STATE_LABEL.into(),
            scalars: Scalars::of(&state, scene.material.r),
            profiles,
            velocities,
            velocities_note,
            root: Root {
                energy_residual: state.base.residuals[0],
                holdup_residual: state.base.residuals[1],
                evaluations: state.evaluations,
            },
        }],
    })
}

/// The end of a scene's history as a report.
fn end_report(h: &sieve_binary::scene::HistorySettings) -> Result<EndReport, BinaryError> {
    Ok(match h.end()? {
        sieve_binary::DrainEnd::HoldupA(m) => EndReport {
            key: "history.m_end_a",
            value: m,
        },
        sieve_binary::DrainEnd::HoldupB(m) => EndReport {
            key: "history.m_end_b",
            value: m,
        },
        sieve_binary::DrainEnd::Time(t) => EndReport {
            key: "history.t_end",
            value: t,
        },
    })
}

/// The sieving history of a validated scene with `[history]`.
///
/// # Errors
/// The model's errors as [`CliError`]s: a history that cannot drain (neither species passes,
/// or its end or a t* names a species that cannot) names the keys (exit 2); no initial state
/// is exit 3.
pub fn run_history(scene: &Scene) -> Result<HistoryReport, CliError> {
    let Some(h) = &scene.history else {
        return Err(BinaryError::KeyChoice {
            keys: "history",
            reason: "the scene has no [history] table".into(),
        }
        .into());
    };
    let end = end_report(h)?;
    let model = Model::new(scene)?;
    let passes = Passes::of(&model)?;
    let d: DrainHistory = model.drain_scene()?;
    let points: Vec<HistoryPointReport> = d
        .points
        .iter()
        .map(|p| HistoryPointReport {
            t: p.t,
            m_ta: p.m_t[0],
            m_tb: p.m_t[1],
            m_dot_a: p.m_dot[0],
            m_dot_b: p.m_dot[1],
            w_top: p.top[0],
            ln_ratio_top: p.top[1],
            segregation: p.segregation,
            depth: p.depth,
            nu_a_base: p.nu_base[0],
            nu_b_base: p.nu_base[1],
            w_base: p.w_base,
        })
        .collect();
    let mut t_star: Vec<TStar> = d
        .t_star_a
        .iter()
        .map(|&(m_t, t)| TStar { species: "A", m_t, t })
        .chain(d.t_star_b.iter().map(|&(m_t, t)| TStar { species: "B", m_t, t }))
        .collect();
    // The end hold-up: the history ends with the state there when it reaches it.
    let reached = d.stop == HistoryStop::Reached;
    let last_t = points.last().map(|p| p.t);
    match end.key {
        "history.m_end_a" | "history.m_end_b" => t_star.push(TStar {
            species: if end.key.ends_with('a') { "A" } else { "B" },
            m_t: end.value,
            t: if reached { last_t } else { None },
        }),
        _ => {}
    }
    Ok(HistoryReport {
        kind: "history",
        scene: scene.clone(),
        settings: Settings::new(model.record(), scene),
        passes,
        end,
        history: HistoryArrays {
            t: points.iter().map(|p| p.t).collect(),
            m_ta: points.iter().map(|p| p.m_ta).collect(),
            m_tb: points.iter().map(|p| p.m_tb).collect(),
            m_dot_a: points.iter().map(|p| p.m_dot_a).collect(),
            m_dot_b: points.iter().map(|p| p.m_dot_b).collect(),
        },
        points,
        t_star,
        overtaking: d.overtaking.map(|o| OvertakingReport {
            t: o.t,
            m_ta: o.m_t[0],
            m_tb: o.m_t[1],
            passed_a: o.passed[0],
            passed_b: o.passed[1],
            m_dot: o.m_dot,
        }),
        stop: StopReport::of(&d.stop),
        cost: HistoryCost {
            solves: d.solves,
            steps: d.steps.0,
            rejected: d.steps.1,
        },
    })
}

/// `granbc run` of a binary scene: the sieving history with `[history]`, else the state.
///
/// # Errors
/// As [`run_state`] and [`run_history`].
pub fn run_scene(scene: &Scene) -> Result<RunReport, CliError> {
    match &scene.history {
        Some(_) => Ok(RunReport::History(run_history(scene)?)),
        None => Ok(RunReport::State(run_state(scene)?)),
    }
}

impl StateReport {
    /// `scalars.csv`: a header, then one row (the state).
    pub fn scalars_csv(&self) -> String {
        let mut s = format!("label,{}\n", SCALAR_COLUMNS.join(","));
        for sol in &self.solutions {
            let cells: Vec<String> = sol.scalars.values().iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{},{}", sol.label, cells.join(","));
        }
        s
    }

    /// `profile.csv`: `Y,nu_a,nu_b,nu,w,q` of the state.
    pub fn profile_csv(&self) -> Option<String> {
        let p = &self.solutions.first()?.profiles;
        let mut s = String::from("Y,nu_a,nu_b,nu,w,q\n");
        for k in 0..p.y.len() {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{}",
                num(p.y[k]),
                num(p.nu_a[k]),
                num(p.nu_b[k]),
                num(p.nu[k]),
                num(p.w[k]),
                num(p.q[k])
            );
        }
        Some(s)
    }

    /// `velocities.csv`: `Y,u_a,u_b`, where the state has velocities.
    pub fn velocities_csv(&self) -> Option<String> {
        let v = self.solutions.first()?.velocities.as_ref()?;
        let mut s = String::from("Y,u_a,u_b\n");
        for k in 0..v.y.len() {
            let _ = writeln!(s, "{},{},{}", num(v.y[k]), num(v.u_a[k]), num(v.u_b[k]));
        }
        Some(s)
    }

    fn summary(&self) -> String {
        let mut s = String::new();
        let f = &self.scene.flow;
        let _ = writeln!(
            s,
            "quasi-steady state of the binary mixture at m_tA = {}, m_tB = {} on the sieve (section 7.3); {}",
            f.m_ta,
            f.m_tb,
            self.passes.text()
        );
        let _ = writeln!(s, "solver: {}", self.settings.line());
        for sol in &self.solutions {
            for (name, v) in SCALAR_COLUMNS.iter().zip(sol.scalars.values()) {
                let _ = writeln!(s, "  {name:<14}{v:>14.6e}");
            }
            let _ = writeln!(
                s,
                "  residuals: energy at the mesh {:.3e}, hold-up of A {:.3e} ({} shots)",
                sol.root.energy_residual, sol.root.holdup_residual, sol.root.evaluations
            );
            match (&sol.velocities, &sol.velocities_note) {
                (Some(v), _) => {
                    let ext = |u: &[f64]| {
                        u.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                            (a.min(*x), b.max(*x))
                        })
                    };
                    let (a0, a1) = ext(&v.u_a);
                    let (b0, b1) = ext(&v.u_b);
                    let _ = writeln!(
                        s,
                        "velocities (7.25)-(7.26) on {} heights: u_A in [{a0:.3e}, {a1:.3e}], u_B in [{b0:.3e}, {b1:.3e}] (derivative error estimate {:.1e})",
                        v.y.len(),
                        v.derivative_error
                    );
                }
                (None, Some(note)) => {
                    let _ = writeln!(s, "velocities: {note}");
                }
                (None, None) => {}
            }
        }
        s
    }

    /// `nu.svg` (ν_A, ν_B, ν), `w.svg` against Y; `u.svg` (u_A, u_B) where there are
    /// velocities.
    fn plots(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let Some(sol) = self.solutions.first() else {
            return out;
        };
        let p = &sol.profiles;
        let rows: Vec<Vec<f64>> = (0..p.y.len())
            .map(|k| vec![p.y[k], p.nu_a[k], p.nu_b[k], p.nu[k], p.w[k]])
            .collect();
        out.push((
            "nu.svg".into(),
            svg(
                "Solid fractions nu_A(Y), nu_B(Y), nu(Y)",
                &rows,
                "Y",
                &[(1, "nu_A".into()), (2, "nu_B".into()), (3, "nu".into())],
                "nu",
            ),
        ));
        out.push((
            "w.svg".into(),
            svg("Temperature w(Y)", &rows, "Y", &[(4, "w".into())], "w"),
        ));
        if let Some(v) = &sol.velocities {
            let rows: Vec<Vec<f64>> = (0..v.y.len()).map(|k| vec![v.y[k], v.u_a[k], v.u_b[k]]).collect();
            out.push((
                "u.svg".into(),
                svg(
                    "Mean velocities u_A(Y), u_B(Y)",
                    &rows,
                    "Y",
                    &[(1, "u_A".into()), (2, "u_B".into())],
                    "u",
                ),
            ));
        }
        out
    }
}

/// The columns of `history.csv`.
pub const HISTORY_COLUMNS: [&str; 12] = [
    "t",
    "m_ta",
    "m_tb",
    "m_dot_a",
    "m_dot_b",
    "w_top",
    "ln_ratio_top",
    "segregation",
    "depth",
    "nu_a_base",
    "nu_b_base",
    "w_base",
];

impl HistoryReport {
    /// `history.csv`: [`HISTORY_COLUMNS`], one row per accepted point.
    pub fn history_csv(&self) -> String {
        let mut s = HISTORY_COLUMNS.join(",");
        s.push('\n');
        for p in &self.points {
            let cells = [
                p.t,
                p.m_ta,
                p.m_tb,
                p.m_dot_a,
                p.m_dot_b,
                p.w_top,
                p.ln_ratio_top,
                p.segregation,
                p.depth,
                p.nu_a_base,
                p.nu_b_base,
                p.w_base,
            ];
            let cells: Vec<String> = cells.iter().map(|v| num(*v)).collect();
            let _ = writeln!(s, "{}", cells.join(","));
        }
        s
    }

    /// `t_star.csv`: `species,m_t,t,reached` (an empty `t` and `reached = false` where the
    /// hold-up was not reached).
    pub fn t_star_csv(&self) -> String {
        let mut s = String::from("species,m_t,t,reached\n");
        for ts in &self.t_star {
            let _ = writeln!(
                s,
                "{},{},{},{}",
                ts.species,
                num(ts.m_t),
                ts.t.map_or(String::new(), num),
                ts.t.is_some()
            );
        }
        s
    }

    /// `overtaking.csv`: `t,m_ta,m_tb,passed_a,passed_b,m_dot`, where ṁ_B overtakes ṁ_A.
    pub fn overtaking_csv(&self) -> Option<String> {
        let o = self.overtaking?;
        Some(format!(
            "t,m_ta,m_tb,passed_a,passed_b,m_dot\n{},{},{},{},{},{}\n",
            num(o.t),
            num(o.m_ta),
            num(o.m_tb),
            num(o.passed_a),
            num(o.passed_b),
            num(o.m_dot)
        ))
    }

    fn summary(&self) -> String {
        let mut s = String::new();
        let f = &self.scene.flow;
        let _ = writeln!(
            s,
            "sieving history from (m_tA, m_tB) = ({}, {}) to {} = {} (eq. (7.42)); {}; {} accepted steps, {} rejected, {} solves",
            f.m_ta,
            f.m_tb,
            self.end.key,
            self.end.value,
            self.passes.text(),
            self.cost.steps,
            self.cost.rejected,
            self.cost.solves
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
        if !self.t_star.is_empty() {
            let _ = writeln!(s, "t* (the time each hold-up was reached):");
            let _ = writeln!(s, "  {:<8}{:>12}{:>16}", "species", "m_t", "t*");
            for ts in &self.t_star {
                let _ = writeln!(
                    s,
                    "  {:<8}{:>12}{:>16}",
                    ts.species,
                    ts.m_t,
                    ts.t.map_or("not reached".to_string(), |t| format!("{t:.6e}"))
                );
            }
        }
        let _ = writeln!(
            s,
            "overtaking: {}",
            match (&self.overtaking, self.passes.a && self.passes.b) {
                (Some(o), _) => format!(
                    "m_dot_B overtakes m_dot_A at t = {:.6e}, (m_tA, m_tB) = ({:.6}, {:.6}), when {:.1} % of A and {:.1} % of B have passed; m_dot = {:.6e}",
                    o.t,
                    o.m_ta,
                    o.m_tb,
                    100.0 * o.passed_a,
                    100.0 * o.passed_b,
                    o.m_dot
                ),
                (None, true) => "m_dot_B does not overtake m_dot_A within the history".into(),
                (None, false) => "none (only one species passes)".into(),
            }
        );
        if let (Some(first), Some(last)) = (self.points.first(), self.points.last()) {
            let _ = writeln!(
                s,
                "m_dot_A from {:.6e} to {:.6e}, m_dot_B from {:.6e} to {:.6e}, D from {:.6} to {:.6} (t = 0 to {:.6e}; (m_tA, m_tB) = ({:.6}, {:.6}) at the end)",
                first.m_dot_a,
                last.m_dot_a,
                first.m_dot_b,
                last.m_dot_b,
                first.segregation,
                last.segregation,
                last.t,
                last.m_ta,
                last.m_tb
            );
        }
        s
    }

    fn plots(&self) -> Vec<(String, String)> {
        let rows: Vec<Vec<f64>> = self
            .points
            .iter()
            .map(|p| vec![p.t, p.m_ta, p.m_tb, p.m_dot_a, p.m_dot_b, p.segregation])
            .collect();
        vec![
            (
                "m_t.svg".into(),
                svg(
                    "Hold-ups m_tA(t), m_tB(t)",
                    &rows,
                    "t",
                    &[(1, "m_tA".into()), (2, "m_tB".into())],
                    "m_t",
                ),
            ),
            (
                "m_dot.svg".into(),
                svg(
                    "Flow rates m_dot_A(t), m_dot_B(t)",
                    &rows,
                    "t",
                    &[(3, "m_dot_A".into()), (4, "m_dot_B".into())],
                    "m_dot",
                ),
            ),
            (
                "segregation.svg".into(),
                svg("Degree of segregation D(t)", &rows, "t", &[(5, "D".into())], "D"),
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

    /// The scalar table of the state; for a history, `history.csv`, a blank line, a `#` line
    /// and `t_star.csv` (and the same for `overtaking.csv` where ṁ_B overtakes ṁ_A).
    fn csv(&self) -> String {
        match self {
            RunReport::State(r) => r.scalars_csv(),
            RunReport::History(r) => {
                let mut s = format!(
                    "{}\n# t_star: the time each hold-up was reached (t empty: not reached)\n{}",
                    r.history_csv(),
                    r.t_star_csv()
                );
                if let Some(o) = r.overtaking_csv() {
                    s.push_str("\n# overtaking: where m_dot_B overtakes m_dot_A\n");
                    s.push_str(&o);
                }
                s
            }
        }
    }

    /// `result.json`, or `scalars.csv` + `profile.csv` (+ `velocities.csv`) for a state,
    /// `history.csv` + `t_star.csv` (+ `overtaking.csv`) for a history; with `plot`, `nu.svg`,
    /// `w.svg` (+ `u.svg`) or `m_t.svg`, `m_dot.svg`, `segregation.svg`.
    fn files(&self, format: Format, plot: bool) -> Result<Vec<(String, String)>, CliError> {
        let mut files: Vec<(String, String)> = Vec::new();
        match (format, self) {
            (Format::Json, _) => files.push(("result.json".into(), to_json(self)?)),
            (Format::Csv, RunReport::State(r)) => {
                files.push(("scalars.csv".into(), r.scalars_csv()));
                if let Some(p) = r.profile_csv() {
                    files.push(("profile.csv".into(), p));
                }
                if let Some(v) = r.velocities_csv() {
                    files.push(("velocities.csv".into(), v));
                }
            }
            (Format::Csv, RunReport::History(r)) => {
                files.push(("history.csv".into(), r.history_csv()));
                files.push(("t_star.csv".into(), r.t_star_csv()));
                if let Some(o) = r.overtaking_csv() {
                    files.push(("overtaking.csv".into(), o));
                }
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

/// The units of a Chapter 7 scene and result, as `describe` states them (§7.1: species A is
/// the reference).
pub const UNITS: &str = "\
units (section 7.1: species A is the reference, sigma_A its diameter, m_A its mass, g gravity, rho_p the particles' mass density; B has diameter r sigma_A, the same density, mass r^3 m_A):
  lengths in sigma_A: Y (height above the mesh plane), depth (beta); delta_a = S/sigma_A, delta_b = S/sigma_B (eq. (7.44))
  velocities in sqrt(g sigma_A): w = sqrt(T) with T in m_A g sigma_A (w_top, w_base), u_A, u_B
  time in sqrt(sigma_A/g): t and t* of a history, history.t_end
  hold-ups m_tA = integral of nu_A dY, m_tB = integral of nu_B dY (eq. (7.24)), history.m_end_a, m_end_b, t_star_a, t_star_b: mass per unit sieve area in units of rho_p sigma_A
  flow rates m_dot_A, m_dot_B (eq. (7.41)): mass per unit time and unit sieve area in units of rho_p sigma_A sqrt(g sigma_A)
  vibration: alpha = V/sqrt(g sigma_A) (eq. (3.39)); vt2, vn2, vtau2 are fractions of V^2 (sum 3, eq. (3.40)); b12, b13, b23 = B_ij/V^2
  nu_A, nu_B, ln_ratio_top = ln(nu_B/nu_A) at the free surface, D, lambda, the restitutions: dimensionless
";

/// `describe` of a binary scene: the species and which pass the mesh, the column and mesh
/// equations, the segregation and velocities, the solver and history settings and the units.
///
/// # Errors
/// The scene's and the model's errors.
pub fn describe(scene: &Scene) -> Result<String, BinaryError> {
    let model = Model::new(scene)?;
    let passes = Passes::of(&model)?;
    let m = &scene.material;
    let [e_aa, e_ab, e_bb, e_aw, e_bw] = m.restitutions();
    let given = |v: Option<f64>, default: &str| {
        if v.is_some() {
            "(scene)".to_string()
        } else {
            format!("(default: {default})")
        }
    };
    let delta_a = model.delta_a();
    let delta_b = delta_a / m.r;
    let v = scene.vibration.to_vibration()?;
    let b = v.b();
    let f = &scene.flow;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "scene: binary mixture of smooth inelastic spheres (section 7.1), r = sigma_B/sigma_A = {} ({}); hold-ups m_tA = {}, m_tB = {} (eq. (7.24)); horizontal sieve, section 7.3",
        m.r,
        if m.r > 1.0 {
            "B the larger"
        } else if m.r < 1.0 {
            "B the smaller"
        } else {
            "equal sizes"
        },
        f.m_ta,
        f.m_tb
    );
    let _ = writeln!(
        out,
        "restitutions: e_AA = {e_aa} (scene), e_AB = {e_ab} {}, e_BB = {e_bb} (scene), e_Aw = {e_aw} {}, e_Bw = {e_bw} {}",
        given(m.e_ab, "(e_AA + e_BB)/2"),
        given(m.e_aw, "e_AA"),
        given(m.e_bw, "e_BB")
    );
    let _ = writeln!(
        out,
        "mesh: equal spacings S in both fibre directions (eq. (7.43)); Delta_A = S/sigma_A = {delta_a}{}, Delta_B = Delta_A/r = {delta_b:.6}{} (eqs. (7.44), (7.45))",
        if scene.mesh.delta_a.is_some() {
            " (mesh.delta_a)"
        } else {
            ""
        },
        if scene.mesh.delta_b.is_some() {
            " (mesh.delta_b)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        out,
        "passing (a species passes where its Delta > 1, section 7.2): {}",
        passes.text()
    );
    let _ = writeln!(
        out,
        "vibration: alpha = {:.6}, B/(sigma_A g) = [[{:.6}, {:.6}, {:.6}], [., {:.6}, {:.6}], [., ., {:.6}]]",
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
        "column (free surface to the mesh, depth coordinate z = beta - Y), closure kinetic::JenkinsMancini (section 7.1, contact values (7.6) corrected, docs/errata.md):"
    );
    let _ = writeln!(
        out,
        "  momentum balance of the mixture, dP/dz = nu       eq. (7.2)"
    );
    let _ = writeln!(
        out,
        "  diffusion of each species (Fick's law)            eq. (7.3)"
    );
    let _ = writeln!(
        out,
        "  energy: dQ/dz = Gamma, Q = -k dT/dY               eqs. (7.18)-(7.21), K_BB/r^(1/2) in (7.20) corrected, docs/errata.md"
    );
    let _ = writeln!(
        out,
        "  free surface: nu = {:e}, Q = 0; the unknowns w_top and ln(nu_B/nu_A) there   eq. (7.27)",
        f.nu_top
    );
    let _ = writeln!(
        out,
        "  integrated in s = ln P (P = P_top + hold-up above); state ln n_A, ln n_B, Q, z, m_A; T = P/Z(n_A, n_B); a shot stops as packed at nu = {}",
        sieve_binary::model::NU_GUARD
    );
    let _ = writeln!(
        out,
        "sieve (boundary conditions at the mesh plane Y = 0), rates of boundary::sieve::binary:"
    );
    let _ = writeln!(
        out,
        "  lambda_A = lambda_B from the momentum balance (7.28) corrected"
    );
    let _ = writeln!(
        out,
        "  Q = sum_i (F_i - D_i - E~_i^T + (3/2) m_dot_i T/r_i^3): the energy residual, matched in w_top   eq. (7.34) corrected"
    );
    let _ = writeln!(
        out,
        "  the hold-up of A in the column: the second residual, matched in ln(nu_B/nu_A) at the free surface   eq. (7.24)"
    );
    let _ = writeln!(
        out,
        "  m_dot_i with (1 - r_ti)(1 - r_taui), zero for a species that cannot pass   eq. (7.41) corrected"
    );
    for line in model.sieve().describe().to_string().lines() {
        let _ = writeln!(out, "  {line}");
    }
    let _ = writeln!(
        out,
        "degree of segregation D = (1/2) integral |nu_A/m_tA - nu_B/m_tB| dY (0 mixed, 1 fully segregated)   eq. (7.46) corrected, docs/errata.md"
    );
    let _ = writeln!(
        out,
        "velocities u_A, u_B (7.25)-(7.26): {}",
        if passes.a || passes.b {
            "computed by run (a state without [history]) from Richardson-extrapolated derivatives of the hold-ups above each height in m_tA, m_tB, each perturbed state at the accurate preset (4-8 extra solves)"
        } else {
            "zero at an impenetrable mesh (no species passes): not computed"
        }
    );
    let _ = writeln!(
        out,
        "checks: hydrostatics and the hold-ups of A and B to {:e} (solver.check_tolerance)",
        scene.solver.check_tolerance
    );
    let settings = Settings::new(model.record(), scene);
    let _ = writeln!(out, "solver: {}", settings.line());
    match &scene.history {
        None => {
            let _ = writeln!(
                out,
                "run: the quasi-steady state at m_tA = {}, m_tB = {} (a cold solve: nested searches in w_top and ln(nu_B/nu_A), then Newton on both)",
                f.m_ta, f.m_tb
            );
        }
        Some(h) => {
            let end = end_report(h)?;
            let mk = &settings.march;
            let _ = writeln!(
                out,
                "run: the sieving history d(m_tA, m_tB)/dt = -(m_dot_A, m_dot_B) (eq. (7.42), error-controlled {} instead of forward Euler; rtol = {:e}, atol = {:e}, at most {} steps; each rate a quasi-steady solve warm-started from the last) from (m_tA, m_tB) = ({}, {}) to {} = {}; t* of A at {:?}, of B at {:?}; {}",
                mk.method,
                mk.rtol,
                mk.atol,
                mk.max_steps,
                f.m_ta,
                f.m_tb,
                end.key,
                end.value,
                h.t_star_a,
                h.t_star_b,
                if passes.a && passes.b {
                    "the moment m_dot_B overtakes m_dot_A located (both pass, Fig 7.33)"
                } else {
                    "a species that cannot pass keeps its hold-up"
                }
            );
        }
    }
    out.push_str(UNITS);
    Ok(out)
}

impl Application for SieveBinary {
    const NAME: &'static str = "sieve-binary";
    type Scene = Scene;
    type Error = BinaryError;
    type Report = RunReport;
    type Scalars = Scalars;
    type Settings = Settings;
    const SCALAR_COLUMNS: &'static [&'static str] = &SCALAR_COLUMNS;

    /// The scene's ranges and its vibration. The history against the hold-ups and the mesh
    /// (`history.m_end_a` below `flow.m_ta`, an end or a t* for a species that cannot pass)
    /// is checked where the history runs: a sweep tabulates states, and sweeping `flow.m_ta`
    /// of a history scene passes hold-ups below its end.
    fn validate(scene: &Scene) -> Result<(), BinaryError> {
        scene.validate()?;
        scene.vibration.to_vibration()?;
        Ok(())
    }

    fn describe(scene: &Scene) -> Result<String, BinaryError> {
        describe(scene)
    }

    fn settings(scene: &Scene) -> Result<Settings, BinaryError> {
        Ok(Settings::new(Model::new(scene)?.record(), scene))
    }

    fn run(scene: &Scene) -> Result<RunReport, CliError> {
        run_scene(scene)
    }

    /// The quasi-steady state at the hold-ups (a sweep tabulates states, not histories, and
    /// computes no velocities).
    fn solve_point(scene: &Scene) -> Result<Vec<(String, Scalars)>, BinaryError> {
        let state = Model::new(scene)?.solve()?;
        Ok(vec![(STATE_LABEL.into(), Scalars::of(&state, scene.material.r))])
    }

    fn scalar_values(s: &Scalars) -> Vec<f64> {
        s.values().to_vec()
    }
}

impl AppError for BinaryError {
    fn kind(&self) -> ErrorKind {
        match self {
            BinaryError::OutOfRange { key, value, range } => ErrorKind::OutOfRange {
                key: (*key).into(),
                value: *value,
                range: (*range).into(),
            },
            BinaryError::KeyChoice { keys, reason } => ErrorKind::KeyChoice {
                keys: (*keys).into(),
                reason: reason.clone(),
            },
            BinaryError::Vibration(spec) => spec.kind(),
            BinaryError::NoQuasiSteadyState { .. }
            | BinaryError::NotConverged { .. }
            | BinaryError::CheckFailed { .. }
            | BinaryError::NegativeShielding { .. } => ErrorKind::NoSolution {
                message: self.to_string(),
            },
            _ => ErrorKind::Failed,
        }
    }
}
