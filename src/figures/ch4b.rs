//! Chapter 4, §4.5 from Fig. 4.10 on: vibrating bumpy inclines at a fixed hold-up — the effect
//! of the vibrational energy α, of its distribution V_n² between normal and tangential motion,
//! of the bumpiness θ and of the inclination φ (Figs. 4.10–4.15), and the flows driven uphill by
//! a phase difference ζ = 180° between normal and tangential vibration (Figs. 4.16, 4.17).
//!
//! Every point is the steady solution of `incline` (shooting of §4.3, every root in w_top).
//! Where several steady flows coexist (only at α ≤ 0.01 in these scenes: the three flows of
//! Figs. 4.8, 4.9), the figures follow one branch by continuity: the hottest flow (#3, largest
//! w_top) at the first point of a curve — the text: "the results demonstrate how the third flow
//! (#3) in Figures 4.8 and 4.9 evolve" — and then, at each next point, the solution nearest in
//! ln w_top to the previous one. The number of steady flows at each point is tabulated
//! (`n_*` columns); a point with none has `NaN` scalars and `n = 0`.
//!
//! Every solution used is checked while computing (global energy balance from (4.3) and the
//! hold-up (4.23), `incline::checks`); each figure's `check` re-solves the end points of its
//! curves independently, repeats both checks there and compares with the table, and asserts the
//! trends the text states.

use super::{Figure, FigureError, PlotSpec, Table};
use incline::scene::StatisticalVibration;
use incline::{InclineError, Model, Scene, Solution, checks};
use solve::root::{RootConfig, find_root};
use std::f64::consts::PI;

pub(super) fn figures() -> Vec<Figure> {
    vec![
        Figure {
            id: "fig4_10",
            group: "ch4",
            caption: "Figure 4.10: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with vibrational energy \
                      alpha for bumpiness theta = pi/6, pi/4, pi/3 when V_n^2 = 3, phi = 13.5 deg, m_t = 6.6, \
                      sigma/d = 1 and e = e_w = 0.9. Ours: the plot shows m_dot (all five in the table); branch #3 \
                      (the hottest) at alpha = 0, followed by continuity; no steady flow exists at alpha = 0 for \
                      theta = pi/4, pi/3 (NaN, n = 0).",
            compute: fig4_10,
            check: check_fig4_10,
        },
        Figure {
            id: "fig4_11",
            group: "ch4",
            caption: "Figure 4.11: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      vibrational energy alpha = 0, 1, 2, 3, 4 when V_n^2 = 3, phi = 13.5 deg, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: the plot shows u(Y) (w, nu in the table); \
                      at alpha = 0 the flow #3 of Fig. 4.9.",
            compute: fig4_11,
            check: check_fig4_11,
        },
        Figure {
            id: "fig4_12",
            group: "ch4",
            caption: "Figure 4.12: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with degree of normal \
                      vibration V_n^2 for bumpiness theta = pi/6, pi/4, pi/3 when alpha = 1, phi = 13.5 deg, \
                      m_t = 6.6, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, V_t^2 = 3 - V_n^2 (as the text \
                      says); the plot shows m_dot.",
            compute: fig4_12,
            check: check_fig4_12,
        },
        Figure {
            id: "fig4_13",
            group: "ch4",
            caption: "Figure 4.13: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      degree of normal vibrations V_n^2 = 0, 1, 2, 3 when alpha = 1, phi = 13.5 deg, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, V_t^2 = 3 - V_n^2; the plot \
                      shows u(Y).",
            compute: fig4_13,
            check: check_fig4_13,
        },
        Figure {
            id: "fig4_14",
            group: "ch4",
            caption: "Figure 4.14: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with vibrational energy \
                      alpha for angle of inclination phi = 13.6 deg, 14.4 deg when V_n^2 = 3, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: also phi = 14 deg (the text names \
                      13.6, 14, 14.4); the plot shows m_dot.",
            compute: fig4_14,
            check: check_fig4_14,
        },
        Figure {
            id: "fig4_15",
            group: "ch4",
            caption: "Figure 4.15: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with degree of normal \
                      vibration V_n^2 for angle of inclination phi = 13.6, 14, 14.4 deg when alpha = 1, \
                      V_tau^2 = 0, m_t = 6.6, theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: V_t^2 = 3 - V_n^2; \
                      the plot shows m_dot.",
            compute: fig4_15,
            check: check_fig4_15,
        },
        Figure {
            id: "fig4_16",
            group: "ch4",
            caption: "Figure 4.16: the variation of mass flow rate m_dot and the mean velocities u_top and u_bottom \
                      with angle of inclination phi when zeta = 180 deg, alpha = 2, V_t^2 = V_n^2 = 1.5, \
                      m_t = 6.77, theta = pi/3, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, \
                      b12 = V_t V_n cos zeta = -1.5; both panels in one plot; the zero crossings located by Brent \
                      on phi are in the parameters.",
            compute: fig4_16,
            check: check_fig4_16,
        },
        Figure {
            id: "fig4_17",
            group: "ch4",
            caption: "Figure 4.17: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      angle of inclinations phi = 0, 1.8, 2.12, 7.73, 10 deg when zeta = 180 deg, alpha = 2, \
                      V_t^2 = V_n^2 = 1.5, m_t = 6.77, theta = pi/3, sigma/d = 1 and e = e_w = 0.9. Ours: the plot \
                      shows u(Y) (w, nu in the table).",
            compute: fig4_17,
            check: check_fig4_17,
        },
    ]
}

const E: f64 = 0.9;
const E_W: f64 = 0.9;
/// The hold-up of Figs. 4.9–4.15.
const M_T: f64 = 6.6;
/// The hold-up of Figs. 4.16, 4.17.
const M_T_UPHILL: f64 = 6.77;
const PHI_BASE: f64 = 13.5;
const EQUATIONS: &str = "(4.8), (4.9) with +chi^2, (4.10)-(4.13), (4.15), (4.19), (4.20) last factor 1, \
                         (4.22) without the leading minus, (4.23), (4.24); beta = 99 % mass depth (section 4.3)";
/// Root-found scalars (Brent on w_top to 1e-12, DOPRI5 rtol 1e-9) are reproducible to ~1e-8
/// relative, so six significant digits are stable.
const DIGITS: usize = 6;
/// Below this a value is round-off of an O(1)–O(100) quantity (absolute accuracy ~1e-8·scale);
/// the smallest physical values (ν ≥ ν_top = 1e-6) lie far above it.
const ZERO_FLOOR: f64 = 1e-9;
/// Energy balance rule of `incline`: relative residual ≤ 1e3·rtol (rtol = 1e-9).
const ENERGY_TOL: f64 = 1e-6;
/// Hold-up rule: the event m = m_t and the Gauss–Legendre quadrature of ν agree with the target
/// to 1e3·rtol.
const HOLDUP_TOL: f64 = 1e-6;
/// Points of the profile grid (Y from 0 to the largest β of the curves).
const PROFILE_POINTS: usize = 121;

/// The vibration grid of Figs. 4.10 and 4.14: denser near α = 0, where the cold branches of
/// θ = π/4, π/3 start.
const ALPHAS: [f64; 14] = [
    0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0,
];
/// The V_n² grid of Figs. 4.12 and 4.15 (V_t² = 3 − V_n², V_τ² = 0).
const VN2S: [f64; 9] = [0.0, 0.375, 0.75, 1.125, 1.5, 1.875, 2.25, 2.625, 3.0];
const THETAS: [f64; 3] = [PI / 6.0, PI / 4.0, PI / 3.0];
const PHIS: [f64; 3] = [13.6, 14.0, 14.4];

/// The w_top range scanned for steady flows, narrower than the default [1e-6, 20] (for speed):
/// every flow of these scenes has w_top in [0.043, 1.70], and the default range gives the same
/// flows (count and w_top to 1e-9) at all 159 points of Figs. 4.10, 4.12, 4.14–4.16 (checked
/// while writing this module).
const W_TOP_RANGE: (f64, f64) = (1e-3, 5.0);
/// Log-spaced scan points over [`W_TOP_RANGE`]: ratio 1.2 between neighbours, finer than the
/// default scan (1.27), so the three flows of Fig. 4.8 (w_top 0.11, 0.25, 0.54) are separated.
const SCAN_POINTS: usize = 48;

/// A scene of this module: base θ, statistical vibration (α, V_t², V_n², V_τ² = 0, optional
/// phase ζ), inclination φ (degrees), hold-up m_t.
fn scene(theta: f64, alpha: f64, vt2: f64, vn2: f64, zeta_deg: Option<f64>, phi: f64, m_t: f64) -> Scene {
    let vib = StatisticalVibration {
        alpha,
        vt2,
        vn2,
        vtau2: 0.0,
        zeta_deg,
        ..StatisticalVibration::default()
    };
    let mut sc = Scene::simple(E, E_W, theta, vib, phi, m_t);
    sc.solver.w_top_min = W_TOP_RANGE.0;
    sc.solver.w_top_max = W_TOP_RANGE.1;
    sc.solver.scan_points = SCAN_POINTS;
    sc
}

/// A solution used in a figure, with its model and the number of steady flows at its point.
struct Point {
    model: Model,
    sol: Solution,
    count: usize,
}

/// All steady flows of a scene; `None` when there is none in the scanned w_top range.
fn solve_all(id: &'static str, sc: &Scene) -> Result<Option<(Model, Vec<Solution>)>, FigureError> {
    let model = Model::new(sc).map_err(|e| FigureError::compute(id, e))?;
    match model.solve() {
        Ok(f) => Ok(Some((model, f.solutions))),
        Err(InclineError::NoSteadyState { .. }) => Ok(None),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// Energy balance and hold-up of one solution (rules [`ENERGY_TOL`], [`HOLDUP_TOL`]).
fn conservation(id: &'static str, model: &Model, sol: &Solution) -> Result<(), FigureError> {
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    let eb = checks::energy_balance(model, sol).map_err(|e| FigureError::compute(id, e))?;
    if eb.relative_residual.abs() > ENERGY_TOL || !eb.relative_residual.is_finite() {
        return Err(fail(format!(
            "energy balance: relative residual {:e} (supply {}, gravity work {}, dissipation {}) at w_top = {}",
            eb.relative_residual, eb.base_supply, eb.gravity_work, eb.dissipation, sol.scalars.w_top
        )));
    }
    let m = checks::mass_holdup(model, sol).map_err(|e| FigureError::compute(id, e))?;
    if (m.integrated - m.target).abs() > HOLDUP_TOL * m.target
        || (m.quadrature - m.target).abs() > HOLDUP_TOL * m.target
    {
        return Err(fail(format!(
            "hold-up: target {}, integrated {}, quadrature {}",
            m.target, m.integrated, m.quadrature
        )));
    }
    Ok(())
}

/// Follows one branch along a curve of scenes (module docs): the hottest flow at the first point
/// that has any, then the flow nearest in ln w_top. Each chosen solution passes
/// [`conservation`].
fn follow(id: &'static str, scenes: &[Scene]) -> Result<Vec<Option<Point>>, FigureError> {
    let mut out = Vec::with_capacity(scenes.len());
    let mut prev: Option<f64> = None;
    for sc in scenes {
        let Some((model, sols)) = solve_all(id, sc)? else {
            out.push(None);
            continue;
        };
        let count = sols.len();
        let key = |s: &Solution| match prev {
            None => -s.scalars.w_top,
            Some(w) => (s.scalars.w_top.ln() - w.ln()).abs(),
        };
        let Some(sol) = sols.into_iter().min_by(|a, b| key(a).total_cmp(&key(b))) else {
            out.push(None);
            continue;
        };
        conservation(id, &model, &sol)?;
        prev = Some(sol.scalars.w_top);
        out.push(Some(Point { model, sol, count }));
    }
    Ok(out)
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

/// A table of the five scalars against one parameter for several curves.
struct ScalarSweep {
    id: &'static str,
    title: &'static str,
    x_name: &'static str,
    x_label: &'static str,
    xs: &'static [f64],
    curves: Vec<(String, [&'static str; SCALARS_PER_CURVE], Vec<Scene>)>,
    parameters: Vec<(&'static str, String)>,
}

fn scalar_sweep(sw: ScalarSweep) -> Result<Table, FigureError> {
    let mut columns = vec![sw.x_name];
    let mut blocks = Vec::new();
    let mut ys = Vec::new();
    for (label, cols, scenes) in &sw.curves {
        columns.extend_from_slice(cols);
        // ṁ of each curve is the plotted panel.
        ys.push((
            1 + SCALARS_PER_CURVE * blocks.len() + 1,
            format!("m_dot, {label}"),
        ));
        blocks.push(follow(sw.id, scenes)?);
    }
    let rows = sw
        .xs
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
    let mut parameters = sw.parameters;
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
        id: sw.id,
        title: sw.title,
        equations: EQUATIONS,
        parameters,
        columns,
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys,
            x_label: sw.x_label.into(),
            y_label: "mass flow rate m_dot".into(),
        }),
    })
}

fn fig4_10() -> Result<Table, FigureError> {
    let cols = curve_columns!("th30", "th45", "th60");
    let curves = THETAS
        .iter()
        .zip(cols)
        .zip(["theta = pi/6", "theta = pi/4", "theta = pi/3"])
        .map(|((&th, c), l)| {
            let scenes = ALPHAS
                .iter()
                .map(|&a| scene(th, a, 0.0, 3.0, None, PHI_BASE, M_T))
                .collect();
            (l.to_string(), c, scenes)
        })
        .collect();
    scalar_sweep(ScalarSweep {
        id: "fig4_10",
        title: "Fig 4.10: beta, m_dot, u_bar, nu_bar, w_bar against alpha (theta = pi/6, pi/4, pi/3)",
        x_name: "alpha",
        x_label: "vibrational energy alpha",
        xs: &ALPHAS,
        curves,
        parameters: vec![
            ("V_n^2", "3 (V_t^2 = V_tau^2 = 0)".into()),
            ("phi", "13.5 deg".into()),
            ("m_t", M_T.to_string()),
        ],
    })
}

fn fig4_12() -> Result<Table, FigureError> {
    let cols = curve_columns!("th30", "th45", "th60");
    let curves = THETAS
        .iter()
        .zip(cols)
        .zip(["theta = pi/6", "theta = pi/4", "theta = pi/3"])
        .map(|((&th, c), l)| {
            let scenes = VN2S
                .iter()
                .map(|&v| scene(th, 1.0, 3.0 - v, v, None, PHI_BASE, M_T))
                .collect();
            (l.to_string(), c, scenes)
        })
        .collect();
    scalar_sweep(ScalarSweep {
        id: "fig4_12",
        title: "Fig 4.12: beta, m_dot, u_bar, nu_bar, w_bar against V_n^2 (theta = pi/6, pi/4, pi/3)",
        x_name: "Vn2",
        x_label: "degree of normal vibration V_n^2",
        xs: &VN2S,
        curves,
        parameters: vec![
            ("alpha", "1".into()),
            ("V_t^2", "3 - V_n^2 (V_tau^2 = 0)".into()),
            ("phi", "13.5 deg".into()),
            ("m_t", M_T.to_string()),
        ],
    })
}

fn fig4_14() -> Result<Table, FigureError> {
    let cols = curve_columns!("phi13.6", "phi14", "phi14.4");
    let curves = PHIS
        .iter()
        .zip(cols)
        .map(|(&phi, c)| {
            let scenes = ALPHAS
                .iter()
                .map(|&a| scene(PI / 6.0, a, 0.0, 3.0, None, phi, M_T))
                .collect();
            (format!("phi = {phi} deg"), c, scenes)
        })
        .collect();
    scalar_sweep(ScalarSweep {
        id: "fig4_14",
        title: "Fig 4.14: beta, m_dot, u_bar, nu_bar, w_bar against alpha (phi = 13.6, 14, 14.4 deg)",
        x_name: "alpha",
        x_label: "vibrational energy alpha",
        xs: &ALPHAS,
        curves,
        parameters: vec![
            ("V_n^2", "3 (V_t^2 = V_tau^2 = 0)".into()),
            ("theta", "pi/6".into()),
            ("m_t", M_T.to_string()),
        ],
    })
}

fn fig4_15() -> Result<Table, FigureError> {
    let cols = curve_columns!("phi13.6", "phi14", "phi14.4");
    let curves = PHIS
        .iter()
        .zip(cols)
        .map(|(&phi, c)| {
            let scenes = VN2S
                .iter()
                .map(|&v| scene(PI / 6.0, 1.0, 3.0 - v, v, None, phi, M_T))
                .collect();
            (format!("phi = {phi} deg"), c, scenes)
        })
        .collect();
    scalar_sweep(ScalarSweep {
        id: "fig4_15",
        title: "Fig 4.15: beta, m_dot, u_bar, nu_bar, w_bar against V_n^2 (phi = 13.6, 14, 14.4 deg)",
        x_name: "Vn2",
        x_label: "degree of normal vibration V_n^2",
        xs: &VN2S,
        curves,
        parameters: vec![
            ("alpha", "1".into()),
            ("V_t^2", "3 - V_n^2 (V_tau^2 = 0)".into()),
            ("theta", "pi/6".into()),
            ("m_t", M_T.to_string()),
        ],
    })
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
            conservation(id, &model, sol)?;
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
fn check_fig4_10(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_10";
    for (k, l) in ["theta = pi/6", "theta = pi/4", "theta = pi/3"]
        .iter()
        .enumerate()
    {
        check_monotone(id, t, k, l)?;
    }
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
    check_endpoints(
        id,
        t,
        &|k, a| scene(THETAS[k], a, 0.0, 3.0, None, PHI_BASE, M_T),
        3,
    )
}

/// Fig. 4.12, text: "For a fixed value of θ, as the vibrational energy is converted from
/// tangential motion (V_n² = 0) to normal motion (V_n² = 3), the flows becomes deeper, faster,
/// more dilute, and more thermalized. … the changes observed as the vibrations are converted
/// from tangential to normal are more dramatic as the bumpiness decreases." The second statement
/// is asserted for the absolute changes of β, ṁ, ū and w̄ (ours do not bear it out for ν̄ or for
/// relative changes: docs/parts/validation-b.md).
fn check_fig4_12(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_12";
    for (k, l) in ["theta = pi/6", "theta = pi/4", "theta = pi/3"]
        .iter()
        .enumerate()
    {
        check_monotone(id, t, k, l)?;
    }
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
    check_endpoints(
        id,
        t,
        &|k, v| scene(THETAS[k], 1.0, 3.0 - v, v, None, PHI_BASE, M_T),
        3,
    )
}

/// Fig. 4.14, text: "as either the total vibrational energy or the degree of normal vibrations
/// increases, flows becomes deeper, faster, more dilute, and more thermalized. However, these
/// figures indicate that for a fixed α or V_n², the flows become significantly deeper, and
/// faster, more dilute, and more thermalized even as the angle of inclination increases only
/// modestly."
fn check_fig4_14(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_14";
    for k in 0..3 {
        check_monotone(id, t, k, &format!("phi = {} deg", PHIS[k]))?;
    }
    check_ordering(id, t, 1.0, "increasing phi")?;
    check_endpoints(id, t, &|k, a| scene(PI / 6.0, a, 0.0, 3.0, None, PHIS[k], M_T), 3)
}

/// Fig. 4.15: the statements quoted for Fig. 4.14, against V_n².
fn check_fig4_15(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_15";
    for k in 0..3 {
        check_monotone(id, t, k, &format!("phi = {} deg", PHIS[k]))?;
    }
    check_ordering(id, t, 1.0, "increasing phi")?;
    check_endpoints(
        id,
        t,
        &|k, v| scene(PI / 6.0, 1.0, 3.0 - v, v, None, PHIS[k], M_T),
        3,
    )
}

// ---------------------------------------------------------------------------------------------
// Profiles (Figs. 4.11, 4.13, 4.17)

/// Profiles of several solutions on a common Y grid from the base to the highest free surface
/// (ν = ν_top); `NaN` above a solution's own free surface, where there is no material.
struct ProfileSet {
    id: &'static str,
    title: &'static str,
    labels: &'static [&'static str],
    /// Column names: u, w, nu blocks, one column per curve each.
    columns: [&'static [&'static str]; 3],
    /// The scenes, followed as one branch (continuity), as in the scalar sweeps.
    scenes: Vec<Scene>,
    /// Parameters recorded with the table.
    parameters: Vec<(&'static str, String)>,
}

fn profile_table(ps: ProfileSet) -> Result<Table, FigureError> {
    let points = follow(ps.id, &ps.scenes)?;
    let mut sols = Vec::with_capacity(points.len());
    for (p, l) in points.into_iter().zip(ps.labels) {
        match p {
            Some(p) => sols.push(p),
            None => {
                return Err(FigureError::Check {
                    figure: ps.id,
                    reason: format!("no steady flow for {l}"),
                });
            }
        }
    }
    let y_max = sols.iter().map(|p| p.sol.scalars.depth).fold(0.0, f64::max);
    let mut columns = vec!["Y"];
    for block in ps.columns {
        columns.extend_from_slice(block);
    }
    let n = sols.len();
    let mut rows = Vec::with_capacity(PROFILE_POINTS);
    for i in 0..PROFILE_POINTS {
        let y = y_max * i as f64 / (PROFILE_POINTS - 1) as f64;
        let mut row = vec![f64::NAN; 1 + 3 * n];
        row[0] = y;
        for (k, p) in sols.iter().enumerate() {
            if let Some((nu, w, u)) = p.sol.at(y) {
                row[1 + k] = u;
                row[1 + n + k] = w;
                row[1 + 2 * n + k] = nu;
            }
        }
        rows.push(row);
    }
    let mut parameters = ps.parameters;
    parameters.push(("e = e_w", E.to_string()));
    parameters.push((
        "Y grid",
        format!("{PROFILE_POINTS} points from 0 to the highest free surface"),
    ));
    for (p, l) in sols.iter().zip(ps.labels) {
        let s = &p.sol.scalars;
        parameters.push((
            l,
            format!(
                "beta = {}, m_dot = {}, w_top = {}, slip = {}, steady flows at this point: {}",
                super::format_sig(s.beta, DIGITS, ZERO_FLOOR),
                super::format_sig(s.m_dot, DIGITS, ZERO_FLOOR),
                super::format_sig(s.w_top, DIGITS, ZERO_FLOOR),
                super::format_sig(s.slip, DIGITS, ZERO_FLOOR),
                p.count
            ),
        ));
    }
    Ok(Table {
        id: ps.id,
        title: ps.title,
        equations: EQUATIONS,
        parameters,
        columns,
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys: (0..n).map(|k| (1 + k, format!("u, {}", ps.labels[k]))).collect(),
            x_label: "height above the base Y".into(),
            y_label: "mean velocity u".into(),
        }),
    })
}

const ALPHA_PROFILES: [f64; 5] = [0.0, 1.0, 2.0, 3.0, 4.0];
const VN2_PROFILES: [f64; 4] = [0.0, 1.0, 2.0, 3.0];
const PHI_PROFILES: [f64; 5] = [0.0, 1.8, 2.12, 7.73, 10.0];

fn fig4_11_scenes() -> Vec<Scene> {
    ALPHA_PROFILES
        .iter()
        .map(|&a| scene(PI / 6.0, a, 0.0, 3.0, None, PHI_BASE, M_T))
        .collect()
}

fn fig4_13_scenes() -> Vec<Scene> {
    VN2_PROFILES
        .iter()
        .map(|&v| scene(PI / 6.0, 1.0, 3.0 - v, v, None, PHI_BASE, M_T))
        .collect()
}

fn fig4_17_scenes() -> Vec<Scene> {
    PHI_PROFILES.iter().map(|&p| uphill_scene(p)).collect()
}

fn fig4_11() -> Result<Table, FigureError> {
    profile_table(ProfileSet {
        id: "fig4_11",
        title: "Fig 4.11: u, w, nu profiles for alpha = 0, 1, 2, 3, 4",
        labels: &["alpha = 0", "alpha = 1", "alpha = 2", "alpha = 3", "alpha = 4"],
        columns: [
            &["u_a0", "u_a1", "u_a2", "u_a3", "u_a4"],
            &["w_a0", "w_a1", "w_a2", "w_a3", "w_a4"],
            &["nu_a0", "nu_a1", "nu_a2", "nu_a3", "nu_a4"],
        ],
        scenes: fig4_11_scenes(),
        parameters: vec![
            ("V_n^2", "3 (V_t^2 = V_tau^2 = 0)".into()),
            ("phi", "13.5 deg".into()),
            ("theta", "pi/6".into()),
            ("m_t", M_T.to_string()),
            (
                "branch",
                "alpha = 0: flow #3 of Fig. 4.9 (hottest), then nearest in ln w_top".into(),
            ),
        ],
    })
}

fn fig4_13() -> Result<Table, FigureError> {
    profile_table(ProfileSet {
        id: "fig4_13",
        title: "Fig 4.13: u, w, nu profiles for V_n^2 = 0, 1, 2, 3",
        labels: &["V_n^2 = 0", "V_n^2 = 1", "V_n^2 = 2", "V_n^2 = 3"],
        columns: [
            &["u_vn0", "u_vn1", "u_vn2", "u_vn3"],
            &["w_vn0", "w_vn1", "w_vn2", "w_vn3"],
            &["nu_vn0", "nu_vn1", "nu_vn2", "nu_vn3"],
        ],
        scenes: fig4_13_scenes(),
        parameters: vec![
            ("alpha", "1".into()),
            ("V_t^2", "3 - V_n^2 (V_tau^2 = 0)".into()),
            ("phi", "13.5 deg".into()),
            ("theta", "pi/6".into()),
            ("m_t", M_T.to_string()),
        ],
    })
}

fn uphill_scene(phi: f64) -> Scene {
    scene(PI / 3.0, 2.0, 1.5, 1.5, Some(180.0), phi, M_T_UPHILL)
}

fn fig4_17() -> Result<Table, FigureError> {
    profile_table(ProfileSet {
        id: "fig4_17",
        title: "Fig 4.17: u, w, nu profiles for phi = 0, 1.8, 2.12, 7.73, 10 deg (zeta = 180 deg)",
        labels: &[
            "phi = 0 deg",
            "phi = 1.8 deg",
            "phi = 2.12 deg",
            "phi = 7.73 deg",
            "phi = 10 deg",
        ],
        columns: [
            &["u_phi0", "u_phi1.8", "u_phi2.12", "u_phi7.73", "u_phi10"],
            &["w_phi0", "w_phi1.8", "w_phi2.12", "w_phi7.73", "w_phi10"],
            &["nu_phi0", "nu_phi1.8", "nu_phi2.12", "nu_phi7.73", "nu_phi10"],
        ],
        scenes: fig4_17_scenes(),
        parameters: uphill_parameters(),
    })
}

fn uphill_parameters() -> Vec<(&'static str, String)> {
    vec![
        ("alpha", "2".into()),
        ("V_t^2 = V_n^2", "1.5 (V_tau^2 = 0)".into()),
        ("zeta", "180 deg: b12 = V_t V_n cos zeta = -1.5".into()),
        ("theta", "pi/3".into()),
        ("m_t", M_T_UPHILL.to_string()),
    ]
}

/// Per-profile quantities from a profile table: u at the base and at the highest grid point
/// below the free surface, w and ν at the base, the trapezoid hold-up ∫ν dY over the grid points
/// below the free surface and the height below which half of it lies.
struct ProfileStats {
    u_base: f64,
    u_top: f64,
    w_base: f64,
    nu_base: f64,
    mass: f64,
    half_height: f64,
}

fn profile_stats(t: &Table, n: usize) -> Vec<ProfileStats> {
    let ys: Vec<f64> = t.rows.iter().map(|r| r[0]).collect();
    (0..n)
        .map(|k| {
            let col = |off: usize| -> Vec<f64> { t.rows.iter().map(|r| r[1 + off * n + k]).collect() };
            let len = t.rows.iter().take_while(|r| r[1 + 2 * n + k].is_finite()).count();
            let (u, w, nu) = (&col(0)[..len], &col(1)[..len], &col(2)[..len]);
            let mut cum = vec![0.0];
            for i in 1..len {
                let last = cum[i - 1];
                cum.push(last + 0.5 * (ys[i] - ys[i - 1]) * (nu[i] + nu[i - 1]));
            }
            let mass = cum[cum.len() - 1];
            let half = cum.iter().position(|m| *m >= 0.5 * mass).unwrap_or(0);
            ProfileStats {
                u_base: u[0],
                u_top: u[u.len() - 1],
                w_base: w[0],
                nu_base: nu[0],
                mass,
                half_height: ys[half],
            }
        })
        .collect()
}

/// Common checks of a profile table: each curve finite from the base up to its free surface and
/// `NaN` only above it, ν ∈ (0, ν_m), w > 0 there, and the trapezoid hold-up up to the last grid
/// point below the free surface equal to m_t within 1 % (rule: the trapezoid error on the grid
/// plus the mass above the last grid point, where ν is near ν_top; measured below 0.5 %).
fn check_profiles_common(
    id: &'static str,
    t: &Table,
    n: usize,
    m_t: f64,
) -> Result<Vec<ProfileStats>, FigureError> {
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    for k in 0..n {
        let len = t.rows.iter().take_while(|r| r[1 + 2 * n + k].is_finite()).count();
        if len < 20
            || t.rows[len..]
                .iter()
                .any(|r| (0..3).any(|b| !r[1 + b * n + k].is_nan()))
        {
            return Err(fail(format!(
                "curve {k}: values beyond its free surface, or too few points ({len})"
            )));
        }
        for r in &t.rows[..len] {
            let (u, w, nu) = (r[1 + k], r[1 + n + k], r[1 + 2 * n + k]);
            if !u.is_finite() || !w.is_finite() {
                return Err(fail(format!("curve {k}: non-finite u or w at Y = {}", r[0])));
            }
            if w <= 0.0 || nu <= 0.0 || nu >= kinetic::DEFAULT_NU_M {
                return Err(fail(format!("curve {k} at Y = {}: w = {w}, nu = {nu}", r[0])));
            }
        }
    }
    let stats = profile_stats(t, n);
    for (k, s) in stats.iter().enumerate() {
        if (s.mass - m_t).abs() > 0.01 * m_t {
            return Err(fail(format!(
                "curve {k}: trapezoid hold-up {} on the grid, expected {m_t} within 1 %",
                s.mass
            )));
        }
    }
    Ok(stats)
}

/// Re-solves the scenes of a profile figure independently (same branch rule), repeats the
/// conservation checks, and compares u, w, ν of the table at the base and at the highest grid
/// point below each free surface with the re-solved dense output (1e-6 relative: solver rtol
/// 1e-9 × 1e3). Returns the re-solved scalars.
fn resolve_profiles(
    id: &'static str,
    t: &Table,
    scenes: &[Scene],
) -> Result<Vec<incline::Scalars>, FigureError> {
    let n = scenes.len();
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    let mut out = Vec::with_capacity(n);
    for (k, p) in follow(id, scenes)?.into_iter().enumerate() {
        let Some(p) = p else {
            return Err(fail(format!("curve {k}: re-solve finds no steady flow")));
        };
        let len = t.rows.iter().take_while(|r| r[1 + 2 * n + k].is_finite()).count();
        for r in [&t.rows[0], &t.rows[len.max(1) - 1]] {
            let Some((nu, w, u)) = p.sol.at(r[0]) else {
                return Err(fail(format!(
                    "curve {k}: Y = {} outside the re-solved column",
                    r[0]
                )));
            };
            for (ours, table, name) in [
                (u, r[1 + k], "u"),
                (w, r[1 + n + k], "w"),
                (nu, r[1 + 2 * n + k], "nu"),
            ] {
                if (ours - table).abs() > 1e-6 * ours.abs().max(1e-3) {
                    return Err(fail(format!(
                        "curve {k}, Y = {}: {name} re-solved {ours}, table {table}",
                        r[0]
                    )));
                }
            }
        }
        out.push(p.sol.scalars);
    }
    Ok(out)
}

/// Trend of the scalars along the curves of a profile figure: with `deeper_faster`, β and ū
/// increase; always w̄ increases ("more thermalized") and ν̄ decreases ("more dilute").
fn check_scalar_trend(
    id: &'static str,
    sc: &[incline::Scalars],
    labels: &[&str],
    deeper_faster: bool,
) -> Result<(), FigureError> {
    for (k, w) in sc.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let bad = if deeper_faster && (b.beta <= a.beta || b.u_mean <= a.u_mean) {
            Some(format!(
                "deeper and faster (beta {} -> {}, u_bar {} -> {})",
                a.beta, b.beta, a.u_mean, b.u_mean
            ))
        } else if b.w_mean <= a.w_mean || b.nu_mean >= a.nu_mean {
            Some(format!(
                "more thermalized and dilute (w_bar {} -> {}, nu_bar {} -> {})",
                a.w_mean, b.w_mean, a.nu_mean, b.nu_mean
            ))
        } else {
            None
        };
        if let Some(what) = bad {
            return Err(FigureError::Check {
                figure: id,
                reason: format!("from {} to {}: not {what}", labels[k], labels[k + 1]),
            });
        }
    }
    Ok(())
}

/// The text's "deeper, faster, more thermalized and more dilute" along the curves of a profile
/// figure: the half-mass height, u at the base and at the top of the grid, and w at the base
/// increase, ν at the base decreases. `deeper` is skipped where the text does not claim it.
fn check_profile_trend(
    id: &'static str,
    stats: &[ProfileStats],
    labels: &[&str],
    deeper: bool,
) -> Result<(), FigureError> {
    for (k, w) in stats.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let bad = if deeper && b.half_height <= a.half_height {
            Some("deeper (half-mass height)")
        } else if b.u_base <= a.u_base || b.u_top <= a.u_top {
            Some("faster (u at the base and at the top of the grid)")
        } else if b.w_base <= a.w_base {
            Some("more thermalized (w at the base)")
        } else if b.nu_base >= a.nu_base {
            Some("more dilute (nu at the base)")
        } else {
            None
        };
        if let Some(what) = bad {
            return Err(FigureError::Check {
                figure: id,
                reason: format!("from {} to {}: not {what}", labels[k], labels[k + 1]),
            });
        }
    }
    Ok(())
}

/// Fig. 4.11, text: "as the total vibrational energy α increases while the mass hold-up remains
/// unchanged, the assemblies become deeper, faster, more thermalized and more dilute. The mass
/// flow rates increase dramatically because … the relatively dense region of the flow gets only
/// slightly more dilute but moves at significantly higher speeds." Asserted: the trend, and
/// that ṁ at α = 4 is more than three times ṁ at α = 0 while ν at the base falls by less than
/// half (the dense region "only slightly more dilute").
fn check_fig4_11(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_11";
    let labels = ["alpha = 0", "alpha = 1", "alpha = 2", "alpha = 3", "alpha = 4"];
    let stats = check_profiles_common(id, t, 5, M_T)?;
    check_profile_trend(id, &stats, &labels, true)?;
    let sc = resolve_profiles(id, t, &fig4_11_scenes())?;
    check_scalar_trend(id, &sc, &labels, true)?;
    let flux = |k: usize| {
        let mut f = 0.0;
        for i in 1..t.rows.len() {
            let (a, b) = (&t.rows[i - 1], &t.rows[i]);
            if !(b[1 + k] * b[11 + k]).is_finite() {
                break;
            }
            f += 0.5 * (b[0] - a[0]) * (a[1 + k] * a[11 + k] + b[1 + k] * b[11 + k]);
        }
        f
    };
    let (f0, f4) = (flux(0), flux(4));
    // The dense region: the largest ν of the column.
    let nu_max = |k: usize| {
        t.rows
            .iter()
            .map(|r| r[11 + k])
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
    };
    let (d0, d4) = (nu_max(0), nu_max(4));
    if f4 <= 3.0 * f0 || d4 <= 0.5 * d0 {
        return Err(FigureError::Check {
            figure: id,
            reason: format!(
                "m_dot (trapezoid) {f0} -> {f4}, largest nu {d0} -> {d4}: not 'dramatic increase, slightly more dilute'"
            ),
        });
    }
    Ok(())
}

/// Fig. 4.13, text: "As V_n² increases from 0 to 3, the flows becomes faster, more thermalized,
/// and more dilute." (and deeper, Fig. 4.12).
fn check_fig4_13(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_13";
    let labels = ["V_n^2 = 0", "V_n^2 = 1", "V_n^2 = 2", "V_n^2 = 3"];
    let stats = check_profiles_common(id, t, 4, M_T)?;
    check_profile_trend(id, &stats, &labels, true)?;
    let sc = resolve_profiles(id, t, &fig4_13_scenes())?;
    check_scalar_trend(id, &sc, &labels, true)
}

/// Fig. 4.17, text: "When φ = 0, the velocity is uniform because the shear stress is zero. …
/// For φ = 1.8, the velocity at the surface is zero, and the flow is still moving up the hill.
/// For φ = 2.12, … the upper portion of the assembly is moving down and the lower half is moving
/// up … When φ = 7.73, there is no slip … for higher values of φ the slip is downward. In
/// general, the flows become more thermalized and dilute as the angle of inclination
/// increases." Asserted: u uniform at φ = 0 (to 1e-12 of |u|: no velocity ODE on a horizontal
/// bed, §4.4); u < 0 at the base for φ ≤ 2.12°, u changes sign in the column at 2.12°, u > 0
/// everywhere at 10°; |u_top| at 1.8° and |u_base| at 7.73° small against the column's velocity
/// scale (below 1 % and 2 % of max |u| of the curve: our crossings lie within 0.1° of the
/// text's); w̄ increases and ν̄ decreases with φ (the depth averages; at the base, w falls and ν
/// rises slightly from 0° to 1.8°: docs/parts/validation-b.md). The five flows are re-solved,
/// compared with the table and pass the conservation checks.
fn check_fig4_17(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_17";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    let n = 5;
    let stats = check_profiles_common(id, t, n, M_T_UPHILL)?;
    // u of curve k up to its free surface.
    let u = |k: usize| -> Vec<f64> {
        t.rows
            .iter()
            .map(|r| r[1 + k])
            .take_while(|v| v.is_finite())
            .collect()
    };
    let u0 = u(0);
    let scale = u0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if u0.iter().any(|v| (v - u0[0]).abs() > 1e-12 * scale) || u0[0] >= 0.0 {
        return Err(fail(format!(
            "phi = 0: u not uniform and negative (u_base = {})",
            u0[0]
        )));
    }
    let max_abs = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let (u1, u2, u3, u4) = (u(1), u(2), u(3), u(4));
    if stats[1].u_base >= 0.0 || stats[1].u_top.abs() > 0.01 * max_abs(&u1) {
        return Err(fail(format!(
            "phi = 1.8: u_base = {}, u at the top of the grid = {} (expected < 0 and ~0)",
            stats[1].u_base, stats[1].u_top
        )));
    }
    if !(stats[2].u_base < 0.0 && stats[2].u_top > 0.0) {
        return Err(fail(format!(
            "phi = 2.12: u from {} to {}: no counter-flow",
            stats[2].u_base, stats[2].u_top
        )));
    }
    if stats[3].u_base.abs() > 0.02 * max_abs(&u3) || u3.iter().skip(1).any(|v| *v <= 0.0) {
        return Err(fail(format!(
            "phi = 7.73: u_base = {} not ~0, or the column is not all moving down",
            stats[3].u_base
        )));
    }
    if u4.iter().any(|v| *v <= 0.0) || u2.is_empty() {
        return Err(fail("phi = 10: some of the column moves uphill".into()));
    }
    let sc = resolve_profiles(id, t, &fig4_17_scenes())?;
    let labels = PHI_PROFILES.map(|p| format!("phi = {p} deg"));
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    check_scalar_trend(id, &sc, &labels, false)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Fig. 4.16: flows driven uphill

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

/// Brent on φ (solve::root::find_root) of one scalar of the Fig. 4.16 flow, bracketed by the
/// grid's sign change; x_tol 1e-6 degrees (the scalars are accurate to ~1e-8 relative).
fn crossing(id: &'static str, which: usize, t: &Table) -> Result<f64, FigureError> {
    let col = 1 + which;
    let bracket = t
        .rows
        .windows(2)
        .find(|w| (w[0][col] < 0.0) != (w[1][col] < 0.0))
        .map(|w| (w[0][0], w[1][0]));
    let Some((a, b)) = bracket else {
        return Err(FigureError::Check {
            figure: id,
            reason: format!("{} does not change sign on the grid", TEXT_CROSSINGS[which].0),
        });
    };
    let cfg = RootConfig {
        x_tol: 1e-6,
        f_tol: 0.0,
        max_iterations: 100,
    };
    let f = |phi: f64| -> Result<f64, FigureError> {
        let p = uphill_point(id, phi)?;
        let s = &p.sol.scalars;
        Ok([s.u_top, s.m_dot, s.u_bottom][which])
    };
    match find_root(f, a, b, &cfg) {
        Ok(r) => Ok(r.x),
        Err(solve::SolveError::System(e)) => Err(e),
        Err(e) => Err(FigureError::Check {
            figure: id,
            reason: format!("root of {} on [{a}, {b}]: {e}", TEXT_CROSSINGS[which].0),
        }),
    }
}

fn fig4_16() -> Result<Table, FigureError> {
    let id = "fig4_16";
    let mut rows = Vec::with_capacity(PHI_GRID_POINTS);
    for i in 0..PHI_GRID_POINTS {
        let phi = PHI_GRID_MAX * i as f64 / (PHI_GRID_POINTS - 1) as f64;
        let p = uphill_point(id, phi)?;
        conservation(id, &p.model, &p.sol)?;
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
        let phi = crossing(id, which, &t)?;
        // 5 digits: Brent to 1e-6 degrees.
        t.parameters.push((
            name,
            format!(
                "{} (text {:.2})",
                super::format_sig(phi, 5, 0.0),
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
fn check_fig4_16(t: &Table) -> Result<(), FigureError> {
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
        conservation(id, &p.model, &p.sol)?;
    }
    Ok(())
}
