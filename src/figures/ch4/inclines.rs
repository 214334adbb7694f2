//! Figs. 4.8–4.10, 4.12, 4.14–4.16, the scalars of flows on bumpy inclines (§4.5): the branch
//! of flows against the free-surface temperature at α = 0 and its three flows at m_t = 6.6
//! (Figs. 4.8, 4.9), the scalar sweeps in α and V_n² for three bumpinesses or inclinations
//! (Figs. 4.10, 4.12, 4.14, 4.15), and the flows driven uphill at ζ = 180° with the φ of their
//! zero crossings (Fig. 4.16).

use super::{
    DIGITS, E, ENERGY_TOL, EQUATIONS, HOLDUP_TOL, M_T, MASS_TOL, PHI_BASE, Point, ZERO_FLOOR, err, fail,
    follow, line_plot, profile_rows, solve_all, uphill_parameters, uphill_scene, verify, vibrating,
};
use crate::figures::{FigureError, PlotSpec, Table, format_sig};
use incline::Scalars;
use incline::branch::{BranchFlow, FoldKind, HoldupBranch, HoldupBranchConfig, trace_holdup_branch};
use incline::range::{self, CrossingConfig};
use incline::scene::DEFAULT_NU_TOP;
use incline::{Model, Scene, Solution, catalogue};
use solve::root::RootConfig;
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The vibration grid of Figs. 4.10 and 4.14: denser near α = 0, where the cold branches of
/// θ = π/4, π/3 start.
const ALPHAS: [f64; 14] = [
    0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0,
];
/// The V_n² grid of Figs. 4.12 and 4.15 (V_t² = 3 − V_n², V_τ² = 0).
const VN2S: [f64; 9] = [0.0, 0.375, 0.75, 1.125, 1.5, 1.875, 2.25, 2.625, 3.0];
/// The bumpinesses of Figs. 4.10, 4.12.
const THETAS: [f64; 3] = [PI / 6.0, PI / 4.0, PI / 3.0];
/// The inclinations (degrees) of Figs. 4.14, 4.15.
const PHIS: [f64; 3] = [13.6, 14.0, 14.4];

/// Points w_top = 0.01 k, k = 1..100, of Fig. 4.8.
const FIG48_N: usize = 100;

/// Box in w_top of the continuation for Figs 4.8, 4.9: below 1e-3 m_t(w_top) is on its
/// plateau near 7.07, above 5 it is below 1.41, so every crossing of m_t = 6.6 lies inside
/// (and Fig 4.9 checks that the crossings are exactly `Model::solve`'s over [1e-6, 20]).
const BRANCH_W: (f64, f64) = (1e-3, 5.0);

/// The branch of steady flows of the Figs 4.8/4.9 scene, traced once per process.
static INCLINE_BRANCH: OnceLock<Result<HoldupBranch, String>> = OnceLock::new();

/// The branch in (ln w_top, m_t) of the Figs 4.8/4.9 scene over [`BRANCH_W`], from the flow at
/// w_top = 0.01, complete (it leaves the box at both ends).
fn incline_branch(id: &'static str, model: &Model) -> Result<&'static HoldupBranch, FigureError> {
    let b = INCLINE_BRANCH.get_or_init(|| {
        let cfg = HoldupBranchConfig {
            w_range: BRANCH_W,
            w_start: 0.01,
            ..HoldupBranchConfig::for_model(model)
        };
        trace_holdup_branch(model, &cfg)
            .and_then(|b| b.complete().map(|()| b))
            .map_err(|e| e.to_string())
    });
    b.as_ref().map_err(|msg| fail(id, format!("continuation: {msg}")))
}

pub(super) fn fig4_8() -> Result<Table, FigureError> {
    let id = "fig4_8";
    let branch = incline_branch(
        id,
        &Model::new(&catalogue::fig4_9_three_flows()).map_err(err(id))?,
    )?;
    let kinds: Vec<FoldKind> = branch.folds.iter().map(|f| f.kind).collect();
    if kinds != [FoldKind::Minimum, FoldKind::Maximum] {
        return Err(fail(
            id,
            format!(
                "continuation folds {:?}: expected a minimum, then a maximum of m_t",
                branch.folds
            ),
        ));
    }
    let mut rows = Vec::new();
    for i in 1..=FIG48_N {
        let w = i as f64 / FIG48_N as f64;
        let model = Model::new(&catalogue::fig4_8_free_surface(w)).map_err(err(id))?;
        let flows = model.solve().map_err(err(id))?;
        if flows.solutions.len() != 1 {
            return Err(fail(
                id,
                format!("{} bases at w_top = {w}", flows.solutions.len()),
            ));
        }
        let sol = &flows.solutions[0];
        verify(id, &model, sol, MASS_TOL)?;
        let s = sol.scalars;
        rows.push(vec![w, s.m_t, s.m_dot, s.beta, s.u_mean, s.nu_mean]);
    }
    Ok(Table {
        id,
        title: "Incline, alpha = 0: m_t, m_dot, beta, u_bar, nu_bar against the free-surface temperature",
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.13), (4.19)-(4.22) corrected, (4.23), (4.24)",
        parameters: vec![
            ("phi", "13.5 deg".into()),
            ("alpha", "0".into()),
            ("theta", "pi/6 (sigma/d = 1)".into()),
            ("e = e_w", E.to_string()),
            (
                "procedure",
                "free-surface w prescribed, base where (4.22) holds (section 4.5)".into(),
            ),
            (
                "continuation",
                format!(
                    "pseudo-arclength in (ln w_top, m_t) on the hold-up residual (incline::branch), w_top in [{}, {}]",
                    BRANCH_W.0, BRANCH_W.1
                ),
            ),
            (
                "fold 1",
                format!(
                    "m_t {:.7e}, w_top {:.6e}, a minimum of m_t",
                    branch.folds[0].m_t, branch.folds[0].w_top
                ),
            ),
            (
                "fold 2",
                format!(
                    "m_t {:.7e}, w_top {:.6e}, a maximum of m_t",
                    branch.folds[1].m_t, branch.folds[1].w_top
                ),
            ),
        ],
        columns: vec!["w_top", "m_t", "m_dot", "beta", "u_bar", "nu_bar"],
        rows,
        significant_digits: DIGITS,
        zero_floor: 1e-300,
        plot: line_plot(
            &[(1, "m_t"), (3, "beta"), (4, "u_bar")],
            "w at the top",
            "m_t, beta, u_bar",
        ),
    })
}

/// "As w increases, the flows become deeper, faster, and more dilute. The mass hold-up varies
/// in a more complicated way … none, one, two or three steady flows are possible at the same
/// mass-hold-up": m_t(w_top) has two folds (a minimum, then a maximum) and m_t = 6.6 is met
/// exactly three times (Fig 4.9).
pub(super) fn check_fig4_8(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_8";
    let w = t.values("w_top");
    let m = t.values("m_t");
    let beta = t.values("beta");
    let u = t.values("u_bar");
    let nu = t.values("nu_bar");
    for i in 1..w.len() {
        // Ours: ū peaks near w_top = 0.93 (ṁ then falls faster than m_t), so "faster" is
        // asserted up to w_top = 0.9 (docs/parts/validation-a.md).
        let faster = w[i] > 0.9 || u[i] > u[i - 1];
        if !(beta[i] > beta[i - 1] && faster && nu[i] < nu[i - 1]) {
            return Err(fail(
                id,
                format!("not deeper, faster and more dilute at w_top = {}", w[i]),
            ));
        }
    }
    let turns: Vec<f64> = (1..m.len() - 1)
        .filter(|&i| (m[i] - m[i - 1]) * (m[i + 1] - m[i]) < 0.0)
        .map(|i| w[i])
        .collect();
    if turns.len() != 2 {
        return Err(fail(
            id,
            format!("m_t(w_top) has {} folds, at {turns:?}", turns.len()),
        ));
    }
    // The continuation's folds are the grid's turns refined: within one grid step of the
    // turning sample, and beyond it in m_t by at most |m''|Δw²/8 (a parabola through the
    // turn, m'' from the second difference there), times 2 for the variation of m''.
    for (k, key) in ["fold 1", "fold 2"].iter().enumerate() {
        let get =
            |n: &str| param_value(t, key, n).ok_or_else(|| fail(id, format!("parameter {key} {n} missing")));
        let (mf, wf) = (get("m_t")?, get("w_top")?);
        let i = (1..m.len() - 1)
            .filter(|&i| (m[i] - m[i - 1]) * (m[i + 1] - m[i]) < 0.0)
            .nth(k)
            .ok_or_else(|| fail(id, "grid turn missing".into()))?;
        let bound = 2.0 * (m[i - 1] - 2.0 * m[i] + m[i + 1]).abs() / 8.0;
        let dw = w[i + 1] - w[i];
        // Fold 1 is a minimum (the grid lies above it), fold 2 a maximum.
        let beyond = if k == 0 { m[i] - mf } else { mf - m[i] };
        if !((wf - w[i]).abs() <= dw && (0.0..=bound).contains(&beyond)) {
            return Err(fail(
                id,
                format!(
                    "{key} (m_t {mf}, w_top {wf}) is not the refined grid turn (m_t {}, w_top {}; bound {bound:e})",
                    m[i], w[i]
                ),
            ));
        }
    }
    let crossings = m.windows(2).filter(|p| (p[0] - M_T) * (p[1] - M_T) < 0.0).count();
    if crossings != 3 {
        return Err(fail(id, format!("m_t = 6.6 is met {crossings} times")));
    }
    Ok(())
}

pub(super) fn fig4_9() -> Result<Table, FigureError> {
    let id = "fig4_9";
    let model = Model::new(&catalogue::fig4_9_three_flows()).map_err(err(id))?;
    let flows = model.solve().map_err(err(id))?;
    if flows.solutions.len() != 3 {
        return Err(fail(
            id,
            format!(
                "{} steady flows at m_t = 6.6, the text has three",
                flows.solutions.len()
            ),
        ));
    }
    let mut params = vec![
        ("m_t", M_T.to_string()),
        ("phi", "13.5 deg".into()),
        ("alpha", "0".into()),
        ("theta", "pi/6 (sigma/d = 1)".into()),
        ("e = e_w", E.to_string()),
    ];
    for (k, sol) in flows.solutions.iter().enumerate() {
        verify(id, &model, sol, MASS_TOL)?;
        let s = sol.scalars;
        params.push((
            ["#1", "#2", "#3"][k],
            format!(
                "w_top {:.6e}, beta {:.6e}, nu_bar {:.6e}, w_bar {:.6e}, u_bar {:.6e}, m_dot {:.6e}, slip {:.6e}, u_top {:.6e}",
                s.w_top, s.beta, s.nu_mean, s.w_mean, s.u_mean, s.m_dot, s.slip, s.u_top
            ),
        ));
    }
    // The independent route: the crossings of the continuation's branch with m = 6.6, each
    // refined by Brent at that m_t (to x_tol·max(1, w) + 2ε|w| of the residual's sign change).
    // Model::solve's root is within its reported error (`w_top_error`, the secant step from
    // the accepted shot) of the same sign change, so they agree to that plus 4·x_tol·max(1, w).
    let branch = incline_branch(id, &model)?;
    let on_branch: Vec<BranchFlow> = branch
        .flows_at(&model, M_T)
        .map_err(|e| fail(id, format!("continuation: {e}")))?;
    let x_tol = model.solver_record().root.x_tol;
    let agree = on_branch.len() == flows.solutions.len()
        && on_branch.iter().zip(&flows.solutions).all(|(b, s)| {
            (b.w_top - s.scalars.w_top).abs() <= 4.0 * x_tol * s.scalars.w_top.max(1.0) + s.root.w_top_error
        });
    if !agree {
        return Err(fail(
            id,
            format!(
                "continuation flows at m_t = 6.6 {:?} differ from Model::solve's {:?}",
                on_branch.iter().map(|b| b.w_top).collect::<Vec<_>>(),
                flows
                    .solutions
                    .iter()
                    .map(|s| s.scalars.w_top)
                    .collect::<Vec<_>>()
            ),
        ));
    }
    for (k, b) in on_branch.iter().enumerate() {
        params.push((
            ["branch #1", "branch #2", "branch #3"][k],
            format!(
                "w_top {:.6e}, the crossing of the continuation branch with m_t = 6.6 (equals #{} to 4 x_tol + its w_top_error)",
                b.w_top,
                k + 1,
            ),
        ));
    }
    let refs: Vec<&Solution> = flows.solutions.iter().collect();
    Ok(Table {
        id,
        title: "Incline, alpha = 0: the three steady flows at m_t = 6.6",
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.13), (4.19)-(4.22) corrected, (4.23)",
        parameters: params,
        columns: vec![
            "Y", "u_1", "u_2", "u_3", "w_1", "w_2", "w_3", "nu_1", "nu_2", "nu_3",
        ],
        rows: profile_rows(id, &refs, 30.0, 61, &[2, 1, 0])?,
        significant_digits: DIGITS,
        zero_floor: 1e-12,
        plot: line_plot(&[(1, "u, #1"), (2, "u, #2"), (3, "u, #3")], "Y", "u"),
    })
}

/// Reads "name value" from a "#k" parameter of Fig 4.9.
fn param_value(t: &Table, key: &str, name: &str) -> Option<f64> {
    let (_, v) = t.parameters.iter().find(|(k, _)| *k == key)?;
    v.split(", ")
        .find_map(|kv| kv.strip_prefix(name)?.trim().parse().ok())
}

/// "The flow (#3) with a highest granular temperature at the top is significantly faster, more
/// thermalized, and more dilute than the other two (#1 and #2)"; each flow, found by the
/// hold-up procedure of §4.3, is recovered by the prescribed-w_top procedure of §4.5 with
/// hold-up 6.6 (the two procedures agree).
pub(super) fn check_fig4_9(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_9";
    let get =
        |k: &str, n: &str| param_value(t, k, n).ok_or_else(|| fail(id, format!("parameter {k} {n} missing")));
    let mut v = Vec::new();
    for k in ["#1", "#2", "#3"] {
        v.push([
            get(k, "w_top")?,
            get(k, "u_bar")?,
            get(k, "w_bar")?,
            get(k, "nu_bar")?,
        ]);
    }
    for j in 0..2 {
        let (a, b) = (v[j], v[2]);
        if !(b[0] > a[0] && b[1] > 2.0 * a[1] && b[2] > a[2] && b[3] < a[3]) {
            return Err(fail(
                id,
                format!(
                    "#3 {b:?} not hotter at the top, much faster, more thermalized and more dilute than #{} {a:?}",
                    j + 1
                ),
            ));
        }
    }
    for (k, vals) in v.iter().enumerate() {
        let model = Model::new(&catalogue::fig4_8_free_surface(vals[0])).map_err(err(id))?;
        let flows = model.solve().map_err(err(id))?;
        let best = flows
            .solutions
            .iter()
            .map(|s| s.scalars.m_t)
            .min_by(|a, b| (a - M_T).abs().total_cmp(&(b - M_T).abs()))
            .unwrap_or(f64::NAN);
        // w_top is read back at 6 significant digits; dm_t/dw_top ≤ 20 on this curve, so the
        // hold-up is recovered to 20·5e-6·w_top ≤ 1e-4.
        if !((best - M_T).abs() <= 1e-4) {
            return Err(fail(
                id,
                format!("#{}: prescribing w_top gives m_t = {best}", k + 1),
            ));
        }
    }
    // The continuation's flows (read back at 6 digits) are the same three.
    for (k, vals) in v.iter().enumerate() {
        let key = ["branch #1", "branch #2", "branch #3"][k];
        let wb = get(key, "w_top")?;
        // Both printed with 6 significant digits from values equal to 4e-12: equal to 1e-6.
        if !((wb - vals[0]).abs() <= 1e-6 * vals[0]) {
            return Err(fail(id, format!("{key}: w_top {wb}, Model::solve {}", vals[0])));
        }
    }
    let nu1 = t.values("nu_1");
    if nu1.first().is_none_or(|&n| n <= DEFAULT_NU_TOP) {
        return Err(fail(id, "empty profile".into()));
    }
    Ok(())
}

/// The six scalar columns of one curve: β, ṁ, ū, ν̄, w̄, number of steady flows.
macro_rules! curve_columns {
    ($($s:literal),*) => {
        [$([
            concat!("beta_", $s),
            concat!("mdot_", $s),
            concat!("ubar_", $s),
            concat!("nubar_", $s),
            concat!("wbar_", $s),
            concat!("n_", $s),
        ]),*]
    };
}

/// Per-curve column block: index 0..5 = β, ṁ, ū, ν̄, w̄, n.
const SCALARS_PER_CURVE: usize = 6;

fn scalar_cells(p: &Option<Point>) -> [f64; SCALARS_PER_CURVE] {
    match p {
        Some(p) => {
            let s = &p.sol.scalars;
            [s.beta, s.m_dot, s.u_mean, s.nu_mean, s.w_mean, p.count as f64]
        }
        None => [f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN, 0.0],
    }
}

/// The curves of a scalar-sweep figure: three bumpinesses θ = π/6, π/4, π/3 at φ = 13.5°
/// (Figs. 4.10, 4.12) or three inclinations φ = 13.6°, 14°, 14.4° at θ = π/6 (Figs. 4.14, 4.15).
#[derive(Clone, Copy)]
enum Curves {
    Theta,
    Phi,
}

impl Curves {
    /// (θ, φ in degrees) of curve `k`.
    fn theta_phi(self, k: usize) -> (f64, f64) {
        match self {
            Curves::Theta => (THETAS[k], PHI_BASE),
            Curves::Phi => (PI / 6.0, PHIS[k]),
        }
    }

    fn labels(self) -> [String; 3] {
        match self {
            Curves::Theta => ["theta = pi/6", "theta = pi/4", "theta = pi/3"].map(String::from),
            Curves::Phi => PHIS.map(|phi| format!("phi = {phi} deg")),
        }
    }

    fn columns(self) -> [[&'static str; SCALARS_PER_CURVE]; 3] {
        match self {
            Curves::Theta => curve_columns!("th30", "th45", "th60"),
            Curves::Phi => curve_columns!("phi13.6", "phi14", "phi14.4"),
        }
    }

    /// The parameter the curves share.
    fn parameter(self) -> (&'static str, String) {
        match self {
            Curves::Theta => ("phi", "13.5 deg".into()),
            Curves::Phi => ("theta", "pi/6".into()),
        }
    }
}

/// The abscissa of a scalar-sweep figure: the vibrational energy α at V_n² = 3 (Figs. 4.10,
/// 4.14) or the degree of normal vibration V_n² at α = 1 (Figs. 4.12, 4.15).
#[derive(Clone, Copy)]
enum Axis {
    Alpha,
    Vn2,
}

impl Axis {
    /// (α, V_n²) at abscissa `x`.
    fn alpha_vn2(self, x: f64) -> (f64, f64) {
        match self {
            Axis::Alpha => (x, 3.0),
            Axis::Vn2 => (1.0, x),
        }
    }

    fn xs(self) -> &'static [f64] {
        match self {
            Axis::Alpha => &ALPHAS,
            Axis::Vn2 => &VN2S,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Axis::Alpha => "alpha",
            Axis::Vn2 => "Vn2",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Axis::Alpha => "vibrational energy alpha",
            Axis::Vn2 => "degree of normal vibration V_n^2",
        }
    }

    /// The vibration parameters held fixed along the axis.
    fn parameters(self) -> Vec<(&'static str, String)> {
        match self {
            Axis::Alpha => vec![("V_n^2", "3 (V_t^2 = V_tau^2 = 0)".into())],
            Axis::Vn2 => vec![("alpha", "1".into()), ("V_t^2", "3 - V_n^2 (V_tau^2 = 0)".into())],
        }
    }
}

/// A table of the five scalars against one parameter for three curves (Figs. 4.10, 4.12, 4.14,
/// 4.15).
struct SweepFigure {
    id: &'static str,
    title: &'static str,
    curves: Curves,
    axis: Axis,
}

impl SweepFigure {
    /// The scene of curve `k` at abscissa `x`.
    fn scene(&self, k: usize, x: f64) -> Scene {
        let (theta, phi) = self.curves.theta_phi(k);
        let (alpha, vn2) = self.axis.alpha_vn2(x);
        vibrating(theta, alpha, vn2, phi)
    }

    fn table(&self) -> Result<Table, FigureError> {
        let xs = self.axis.xs();
        let mut columns = vec![self.axis.name()];
        let mut blocks = Vec::new();
        let mut ys = Vec::new();
        for (k, (label, cols)) in self.curves.labels().iter().zip(self.curves.columns()).enumerate() {
            columns.extend_from_slice(&cols);
            // ṁ of each curve is the plotted panel.
            ys.push((1 + SCALARS_PER_CURVE * k + 1, format!("m_dot, {label}")));
            let scenes: Vec<Scene> = xs.iter().map(|&x| self.scene(k, x)).collect();
            blocks.push(follow(self.id, &scenes)?);
        }
        let rows = xs
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let mut row = vec![*x];
                for b in &blocks {
                    row.extend_from_slice(&scalar_cells(&b[i]));
                }
                row
            })
            .collect();
        let mut parameters = self.axis.parameters();
        parameters.push(self.curves.parameter());
        parameters.push(("m_t", M_T.to_string()));
        parameters.push(("e = e_w", E.to_string()));
        parameters.push((
            "branch",
            "hottest (#3) at the first point with a steady flow, then nearest in ln w_top".into(),
        ));
        parameters.push((
            "conservation",
            format!(
                "every solution: energy balance relative residual <= {ENERGY_TOL:e}, hold-up to {HOLDUP_TOL:e}"
            ),
        ));
        Ok(Table {
            id: self.id,
            title: self.title,
            equations: EQUATIONS,
            parameters,
            columns,
            rows,
            significant_digits: DIGITS,
            zero_floor: ZERO_FLOOR,
            plot: Some(PlotSpec {
                x: 0,
                ys,
                x_label: self.axis.label().into(),
                y_label: "mass flow rate m_dot".into(),
            }),
        })
    }

    /// Along each curve "deeper, faster, more dilute and more thermalized" ([`check_monotone`]).
    fn check_monotone(&self, t: &Table) -> Result<(), FigureError> {
        for (k, label) in self.curves.labels().iter().enumerate() {
            check_monotone(self.id, t, k, label)?;
        }
        Ok(())
    }

    /// [`check_endpoints`] with this figure's scenes.
    fn check_endpoints(&self, t: &Table) -> Result<(), FigureError> {
        check_endpoints(self.id, t, &|k, x| self.scene(k, x), 3)
    }
}

const FIG4_10: SweepFigure = SweepFigure {
    id: "fig4_10",
    title: "Fig 4.10: beta, m_dot, u_bar, nu_bar, w_bar against alpha (theta = pi/6, pi/4, pi/3)",
    curves: Curves::Theta,
    axis: Axis::Alpha,
};
const FIG4_12: SweepFigure = SweepFigure {
    id: "fig4_12",
    title: "Fig 4.12: beta, m_dot, u_bar, nu_bar, w_bar against V_n^2 (theta = pi/6, pi/4, pi/3)",
    curves: Curves::Theta,
    axis: Axis::Vn2,
};
const FIG4_14: SweepFigure = SweepFigure {
    id: "fig4_14",
    title: "Fig 4.14: beta, m_dot, u_bar, nu_bar, w_bar against alpha (phi = 13.6, 14, 14.4 deg)",
    curves: Curves::Phi,
    axis: Axis::Alpha,
};
const FIG4_15: SweepFigure = SweepFigure {
    id: "fig4_15",
    title: "Fig 4.15: beta, m_dot, u_bar, nu_bar, w_bar against V_n^2 (phi = 13.6, 14, 14.4 deg)",
    curves: Curves::Phi,
    axis: Axis::Vn2,
};

pub(super) fn fig4_10() -> Result<Table, FigureError> {
    FIG4_10.table()
}

pub(super) fn fig4_12() -> Result<Table, FigureError> {
    FIG4_12.table()
}

pub(super) fn fig4_14() -> Result<Table, FigureError> {
    FIG4_14.table()
}

pub(super) fn fig4_15() -> Result<Table, FigureError> {
    FIG4_15.table()
}

/// One curve's scalars from a sweep table: (x, [β, ṁ, ū, ν̄, w̄, n]) for every row.
fn curve(t: &Table, k: usize) -> Vec<(f64, [f64; SCALARS_PER_CURVE])> {
    t.rows
        .iter()
        .map(|r| {
            let mut c = [0.0; SCALARS_PER_CURVE];
            c.copy_from_slice(&r[1 + SCALARS_PER_CURVE * k..1 + SCALARS_PER_CURVE * (k + 1)]);
            (r[0], c)
        })
        .collect()
}

const NAMES: [&str; 5] = ["beta", "m_dot", "u_bar", "nu_bar", "w_bar"];

/// "Deeper, faster, more dilute and more thermalized" along a curve with increasing x: β, ṁ, ū,
/// w̄ strictly increase and ν̄ strictly decreases between consecutive points with a flow.
fn check_monotone(id: &'static str, t: &Table, k: usize, label: &str) -> Result<(), FigureError> {
    let c = curve(t, k);
    let pts: Vec<_> = c.iter().filter(|(_, v)| v[5] > 0.0).collect();
    for w in pts.windows(2) {
        let ((x0, a), (x1, b)) = (w[0], w[1]);
        for (j, name) in NAMES.iter().enumerate() {
            let up = j != 3;
            if (up && b[j] <= a[j]) || (!up && b[j] >= a[j]) {
                return Err(FigureError::Check {
                    figure: id,
                    reason: format!(
                        "{label}: {name} should {} from x = {x0} ({}) to x = {x1} ({})",
                        if up { "increase" } else { "decrease" },
                        a[j],
                        b[j]
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Across curves k = 0, 1, 2 at every x where all have a flow: β, ṁ, ū, w̄ change in the
/// direction `sign` (+1: increase with k) and ν̄ in the opposite one.
fn check_ordering(id: &'static str, t: &Table, sign: f64, what: &str) -> Result<(), FigureError> {
    let curves: Vec<_> = (0..3).map(|k| curve(t, k)).collect();
    for i in 0..t.rows.len() {
        if curves.iter().any(|c| c[i].1[5] == 0.0) {
            continue;
        }
        for k in 0..2 {
            let (a, b) = (curves[k][i].1, curves[k + 1][i].1);
            for (j, name) in NAMES.iter().enumerate() {
                let s = if j == 3 { -sign } else { sign };
                if (b[j] - a[j]) * s <= 0.0 {
                    return Err(FigureError::Check {
                        figure: id,
                        reason: format!(
                            "{what}: {name} at x = {} goes from {} (curve {k}) to {} (curve {})",
                            t.rows[i][0],
                            a[j],
                            b[j],
                            k + 1
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Re-solves the end points of each curve independently (the same branch rule: at the first
/// point the hottest flow, at the last the flow nearest to the table's), repeats the
/// conservation checks and compares β, ṁ, ū, ν̄, w̄ with the table to 1e-6 relative (solver
/// rtol 1e-9 × 1e3).
fn check_endpoints(
    id: &'static str,
    t: &Table,
    make: &dyn Fn(usize, f64) -> Scene,
    curves: usize,
) -> Result<(), FigureError> {
    for k in 0..curves {
        let c = curve(t, k);
        let with_flow: Vec<_> = c.iter().filter(|(_, v)| v[5] > 0.0).collect();
        let (Some(first), Some(last)) = (with_flow.first(), with_flow.last()) else {
            return Err(FigureError::Check {
                figure: id,
                reason: format!("curve {k} has no steady flow"),
            });
        };
        for (x, v) in [first, last] {
            let Some((model, sols)) = solve_all(id, &make(k, *x))? else {
                return Err(FigureError::Check {
                    figure: id,
                    reason: format!("curve {k}, x = {x}: re-solve finds no steady flow"),
                });
            };
            if sols.len() as f64 != v[5] {
                return Err(FigureError::Check {
                    figure: id,
                    reason: format!("curve {k}, x = {x}: {} flows, table says {}", sols.len(), v[5]),
                });
            }
            let near = |s: &&Solution| (s.scalars.beta - v[0]).abs();
            let Some(sol) = sols.iter().min_by(|a, b| near(a).total_cmp(&near(b))) else {
                continue;
            };
            verify(id, &model, sol, HOLDUP_TOL)?;
            let s = &sol.scalars;
            for (j, (ours, name)) in [s.beta, s.m_dot, s.u_mean, s.nu_mean, s.w_mean]
                .iter()
                .zip(NAMES)
                .enumerate()
            {
                if (ours - v[j]).abs() > 1e-6 * ours.abs().max(1e-3) {
                    return Err(FigureError::Check {
                        figure: id,
                        reason: format!("curve {k}, x = {x}: {name} re-solved {ours}, table {}", v[j]),
                    });
                }
            }
        }
        // Where there is no flow the scalars are NaN, and only there.
        for (x, v) in &c {
            if (v[5] == 0.0) != v[0].is_nan() {
                return Err(FigureError::Check {
                    figure: id,
                    reason: format!("curve {k}, x = {x}: n = {} but beta = {}", v[5], v[0]),
                });
            }
        }
    }
    Ok(())
}

/// Fig. 4.10, text: "For any fixed value of θ, as the total vibrational energy α increases, the
/// flow becomes deeper, faster, more dilute, and more thermalized. For a fixed value of α, as the
/// bumpiness θ of the boundary increases, the flows become less deep, slower, more dense, and
/// less thermalized." Also: at α = 0, θ = π/6 the three flows of Fig. 4.8 (n = 3) and the curve
/// starts on #3; θ = π/4 and π/3 have no steady flow at α = 0 (φ = 13.5° lies below their steady
/// range: "as θ increases … the angle of inclination φ must increase", Fig. 4.6).
pub(super) fn check_fig4_10(t: &Table) -> Result<(), FigureError> {
    let id = FIG4_10.id;
    FIG4_10.check_monotone(t)?;
    check_ordering(id, t, -1.0, "increasing theta")?;
    let first = curve(t, 0)[0].1;
    if first[5] != 3.0 || curve(t, 1)[0].1[5] != 0.0 || curve(t, 2)[0].1[5] != 0.0 {
        return Err(FigureError::Check {
            figure: id,
            reason: format!(
                "at alpha = 0: {} flows for pi/6 (expected the 3 of Fig. 4.8), {} and {} for pi/4, pi/3 (expected 0)",
                first[5],
                curve(t, 1)[0].1[5],
                curve(t, 2)[0].1[5]
            ),
        });
    }
    FIG4_10.check_endpoints(t)
}

/// Fig. 4.12, text: "For a fixed value of θ, as the vibrational energy is converted from
/// tangential motion (V_n² = 0) to normal motion (V_n² = 3), the flows becomes deeper, faster,
/// more dilute, and more thermalized. … the changes observed as the vibrations are converted
/// from tangential to normal are more dramatic as the bumpiness decreases." The second statement
/// is asserted for the absolute changes of β, ṁ, ū and w̄ (ours do not bear it out for ν̄ or for
/// relative changes: docs/parts/validation-b.md).
pub(super) fn check_fig4_12(t: &Table) -> Result<(), FigureError> {
    let id = FIG4_12.id;
    FIG4_12.check_monotone(t)?;
    let change: Vec<[f64; SCALARS_PER_CURVE]> = (0..3)
        .map(|k| {
            let c = curve(t, k);
            let (a, b) = (c[0].1, c[c.len() - 1].1);
            let mut d = [0.0; SCALARS_PER_CURVE];
            for j in 0..SCALARS_PER_CURVE {
                d[j] = b[j] - a[j];
            }
            d
        })
        .collect();
    for j in [0, 1, 2, 4] {
        if !(change[0][j] > change[1][j] && change[1][j] > change[2][j]) {
            return Err(FigureError::Check {
                figure: id,
                reason: format!(
                    "change of {} from V_n^2 = 0 to 3 should shrink with theta: {}, {}, {}",
                    NAMES[j], change[0][j], change[1][j], change[2][j]
                ),
            });
        }
    }
    FIG4_12.check_endpoints(t)
}

/// Fig. 4.14, text: "as either the total vibrational energy or the degree of normal vibrations
/// increases, flows becomes deeper, faster, more dilute, and more thermalized. However, these
/// figures indicate that for a fixed α or V_n², the flows become significantly deeper, and
/// faster, more dilute, and more thermalized even as the angle of inclination increases only
/// modestly."
pub(super) fn check_fig4_14(t: &Table) -> Result<(), FigureError> {
    FIG4_14.check_monotone(t)?;
    check_ordering(FIG4_14.id, t, 1.0, "increasing phi")?;
    FIG4_14.check_endpoints(t)
}

/// Fig. 4.15: the statements quoted for Fig. 4.14, against V_n².
pub(super) fn check_fig4_15(t: &Table) -> Result<(), FigureError> {
    FIG4_15.check_monotone(t)?;
    check_ordering(FIG4_15.id, t, 1.0, "increasing phi")?;
    FIG4_15.check_endpoints(t)
}

/// The φ grid of Fig. 4.16 (degrees).
const PHI_GRID_POINTS: usize = 21;
const PHI_GRID_MAX: f64 = 10.0;
/// The text's crossings (under Fig. 4.16): u_top = 0, ṁ = 0, u_bottom = 0.
const TEXT_CROSSINGS: [(&str, f64); 3] = [("u_top", 1.80), ("m_dot", 2.12), ("u_bottom", 7.73)];
/// Tolerance on our crossings against the text's: 0.1° (1 % of the plotted 0–10° range — the
/// reading precision of the figure; the exact differences are in docs/parts/validation-b.md).
const CROSSING_TOL_DEG: f64 = 0.1;

/// The unique steady flow of the Fig. 4.16 scene at φ (the scene has one at every φ in
/// [0°, 10°]; several would make the scalar ambiguous and are refused).
fn uphill_point(id: &'static str, phi: f64) -> Result<Point, FigureError> {
    let sc = uphill_scene(phi);
    let Some((model, mut sols)) = solve_all(id, &sc)? else {
        return Err(FigureError::Check {
            figure: id,
            reason: format!("no steady flow at phi = {phi}"),
        });
    };
    if sols.len() != 1 {
        return Err(FigureError::Check {
            figure: id,
            reason: format!(
                "{} steady flows at phi = {phi}: the branch is ambiguous",
                sols.len()
            ),
        });
    }
    let Some(sol) = sols.pop() else {
        return Err(FigureError::Check {
            figure: id,
            reason: format!("no steady flow at phi = {phi}"),
        });
    };
    Ok(Point { model, sol, count: 1 })
}

/// The φ where one scalar of the Fig. 4.16 flow changes sign ([`range::sign_change`]): the
/// first sign change on the figure's grid, refined by Brent on φ to x_tol 1e-6 degrees (the
/// scalars are accurate to ~1e-8 relative).
fn crossing(id: &'static str, which: usize) -> Result<f64, FigureError> {
    let model = Model::new(&uphill_scene(0.0)).map_err(err(id))?;
    let cfg = CrossingConfig {
        grid_deg: (0.0, PHI_GRID_MAX),
        points: PHI_GRID_POINTS,
        root: RootConfig {
            x_tol: 1e-6,
            f_tol: 0.0,
            max_iterations: 100,
        },
    };
    let scalar = |s: &Scalars| [s.u_top, s.m_dot, s.u_bottom][which];
    range::sign_change(&model, scalar, &cfg)
        .map(|c| c.phi_deg)
        .map_err(|e| FigureError::Check {
            figure: id,
            reason: format!("the sign change of {}: {e}", TEXT_CROSSINGS[which].0),
        })
}

pub(super) fn fig4_16() -> Result<Table, FigureError> {
    let id = "fig4_16";
    let mut rows = Vec::with_capacity(PHI_GRID_POINTS);
    for i in 0..PHI_GRID_POINTS {
        let phi = PHI_GRID_MAX * i as f64 / (PHI_GRID_POINTS - 1) as f64;
        let p = uphill_point(id, phi)?;
        verify(id, &p.model, &p.sol, HOLDUP_TOL)?;
        let s = &p.sol.scalars;
        rows.push(vec![
            phi, s.u_top, s.m_dot, s.u_bottom, s.w_top, s.beta, s.nu_mean, s.w_mean,
        ]);
    }
    let mut t = Table {
        id,
        title: "Fig 4.16: m_dot, u_top, u_bottom against phi (zeta = 180 deg, alpha = 2)",
        equations: EQUATIONS,
        parameters: uphill_parameters(),
        columns: vec![
            "phi_deg", "u_top", "m_dot", "u_bottom", "w_top", "beta", "nubar", "wbar",
        ],
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys: vec![(2, "m_dot".into()), (1, "u_top".into()), (3, "u_bottom".into())],
            x_label: "angle of inclination phi (deg)".into(),
            y_label: "m_dot; u_top, u_bottom".into(),
        }),
    };
    t.parameters.push(("e = e_w", E.to_string()));
    t.parameters
        .push(("branch", "unique steady flow at every phi".into()));
    let names = [
        "phi at u_top = 0 (deg)",
        "phi at m_dot = 0 (deg)",
        "phi at u_bottom = 0 (deg)",
    ];
    for (which, name) in names.into_iter().enumerate() {
        let phi = crossing(id, which)?;
        // 5 digits: Brent to 1e-6 degrees.
        t.parameters.push((
            name,
            format!(
                "{} (text {:.2})",
                format_sig(phi, 5, 0.0),
                TEXT_CROSSINGS[which].1
            ),
        ));
    }
    Ok(t)
}

/// Fig. 4.16, text: "When φ = 0 the surface is horizontal, the flow rate and mean velocities are
/// uniform to the left (i.e. negative), and as a result u_top = u_bottom. As the angle of
/// inclination φ increases, the mass flow rate and the mean velocities u_top and u_bottom become
/// less negative and eventually increasingly positive. Interestingly, when φ = 1.80°, the
/// velocity u_top is exactly equal to zero … When φ is increased to 2.12°, the flow rate is
/// exactly equal to zero … it is not until φ reaches 7.73° that u_bottom reaches zero".
/// Asserted: u_top = u_bottom < 0 at φ = 0; ṁ, u_top, u_bottom increase with φ; each changes
/// sign once, at our Brent-located crossing (parameters), which lies within
/// [`CROSSING_TOL_DEG`] of the text's; the crossings are ordered u_top < ṁ < u_bottom; ṁ < 0
/// (flow driven uphill) at every grid φ below our ṁ crossing and > 0 above.
pub(super) fn check_fig4_16(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_16";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    let r0 = &t.rows[0];
    if r0[0] != 0.0 || r0[1] >= 0.0 || (r0[1] - r0[3]).abs() > 1e-12 * r0[1].abs() || r0[2] >= 0.0 {
        return Err(fail(format!(
            "phi = 0: u_top = {}, u_bottom = {}, m_dot = {} (expected equal and negative)",
            r0[1], r0[3], r0[2]
        )));
    }
    for w in t.rows.windows(2) {
        for (c, name) in [(1, "u_top"), (2, "m_dot"), (3, "u_bottom")] {
            if w[1][c] <= w[0][c] {
                return Err(fail(format!(
                    "{name} decreases from phi = {} to {}",
                    w[0][0], w[1][0]
                )));
            }
        }
    }
    let keys = [
        "phi at u_top = 0 (deg)",
        "phi at m_dot = 0 (deg)",
        "phi at u_bottom = 0 (deg)",
    ];
    let mut ours = [0.0; 3];
    for (i, key) in keys.iter().enumerate() {
        let Some((_, v)) = t.parameters.iter().find(|(k, _)| k == key) else {
            return Err(fail(format!("missing parameter {key}")));
        };
        let phi: f64 = v
            .split_whitespace()
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| fail(format!("unreadable {key} = {v}")))?;
        let text = TEXT_CROSSINGS[i].1;
        if (phi - text).abs() > CROSSING_TOL_DEG {
            return Err(fail(format!(
                "{} = 0 at phi = {phi} deg, the text says {text} (tolerance {CROSSING_TOL_DEG})",
                TEXT_CROSSINGS[i].0
            )));
        }
        ours[i] = phi;
        for r in &t.rows {
            let v = r[1 + i];
            if (r[0] < phi && v >= 0.0) || (r[0] > phi && v <= 0.0) {
                return Err(fail(format!(
                    "{} = {v} at phi = {} is on the wrong side of its crossing {phi}",
                    TEXT_CROSSINGS[i].0, r[0]
                )));
            }
        }
    }
    if !(ours[0] < ours[1] && ours[1] < ours[2]) {
        return Err(fail(format!(
            "crossings not ordered u_top < m_dot < u_bottom: {ours:?}"
        )));
    }
    // Energy balance and hold-up at the crossings, re-solved.
    for phi in ours {
        let p = uphill_point(id, phi)?;
        verify(id, &p.model, &p.sol, HOLDUP_TOL)?;
    }
    Ok(())
}
