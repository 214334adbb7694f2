//! Chapter 4 figures, by meaning: [`beds`] (Figs. 4.2–4.5: horizontal beds thermalized by a
//! vibrating bumpy plate, §4.4), [`ranges`] (Figs. 4.6, 4.7: the steady range in φ on a
//! non-vibrating incline), [`inclines`] (Figs. 4.8–4.10, 4.12, 4.14–4.16: the branch of flows
//! at α = 0, the three flows at m_t = 6.6, the scalar sweeps in α, V_n², θ, φ and the uphill
//! crossings at ζ = 180°) and [`profiles`] (Figs. 4.11, 4.13, 4.17: u, w, ν against Y). This
//! module holds the chapter's list and what the four share: error mapping, the conservation
//! check, profile rows, plot specs, branch following and the constants.
//!
//! Every scene comes from [`incline::catalogue`]. Every solution a figure uses is checked in
//! `compute` for the global energy balance (from (4.3)) and the mass hold-up (4.23)
//! ([`incline::checks`], rule in [`verify`]); the `check` functions assert the trends the text
//! states for each figure, re-solving end points independently where a table alone cannot.
//!
//! Where several steady flows coexist on a vibrating incline (only at α ≤ 0.01 in these scenes:
//! the three flows of Figs. 4.8, 4.9), the figures follow one branch by continuity ([`follow`]):
//! the hottest flow (#3, largest w_top) at the first point of a curve — the text: "the results
//! demonstrate how the third flow (#3) in Figures 4.8 and 4.9 evolve" — and then, at each next
//! point, the solution nearest in ln w_top to the previous one. The number of steady flows at
//! each point is tabulated (`n_*` columns); a point with none has `NaN` scalars and `n = 0`.
//!
//! Every Chapter 4 figure is cheap (the chapter runs in about a second), so each is
//! [`Compute::Single`]: its quick table is its full table.

// `!(x <= bound)` is deliberate throughout: a NaN must fail a check, which `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod beds;
mod inclines;
mod profiles;
mod ranges;

use super::{Compute, Figure, FigureError, PlotSpec};
use incline::{InclineError, Model, Scene, Solution, catalogue, checks};

pub(super) fn figures() -> Vec<Figure> {
    vec![
        Figure {
            id: "fig4_2",
            group: "ch4",
            caption: "Figure 4.2: The profiles of granular temperature w and solid fraction nu for mass hold-up \
                      m_t = 2.5, 5, 10, 20 when alpha = 2, V_n^2 = 3, theta = pi/6, e = e_w = .9, and phi = 0. \
                      Ours: above each column's free surface (nu = 1e-6) the free-surface state is continued \
                      so that all curves share one Y grid; beta (the 99 % depth, the text's solid dots) is \
                      listed in the parameters.",
            compute: Compute::Single(beds::fig4_2),
            check: beds::check_fig4_2,
        },
        Figure {
            id: "fig4_3",
            group: "ch4",
            caption: "Figure 4.3: The profiles of granular temperature w and solid fraction nu for degree of \
                      vertical vibration V_n^2 = 0, 1, 2, 3 when alpha = 2, V_tau^2 = 0, m_t = 5, theta = pi/6, \
                      e = e_w = .9, and phi = 0. Ours: V_t^2 = 3 - V_n^2 and b_12 = 0 (zeta = 90 deg, the text's \
                      'perfectly out-of-phase').",
            compute: Compute::Single(beds::fig4_3),
            check: beds::check_fig4_3,
        },
        Figure {
            id: "fig4_4",
            group: "ch4",
            caption: "Figure 4.4: The variation of granular temperature w at the top with bumpiness theta for \
                      degree of vertical vibration V_n^2 = 0, 1, 3/2, 2, 3 when alpha = 2, V_tau^2 = 0, m_t = 5, \
                      e = e_w = .9, and phi = 0. Ours: V_t^2 = 3 - V_n^2, b_12 = 0.",
            compute: Compute::Single(beds::fig4_4),
            check: beds::check_fig4_4,
        },
        Figure {
            id: "fig4_5",
            group: "ch4",
            caption: "Figure 4.5: The variation of the slip velocity u/cos(zeta) with the degree of vertical \
                      vibration V_n^2 when theta = pi/6, m_t = 5, V_tau^2 = 0, e = e_w = .9, and phi = 0. \
                      Ours: alpha = 2 (not in the caption; the value of Figs 4.2-4.4 of the same section), \
                      V_t^2 = 3 - V_n^2, b_12 = V_t V_n cos(zeta) at zeta = 0; u is the uniform velocity \
                      u = -v of the bed.",
            compute: Compute::Single(beds::fig4_5),
            check: beds::check_fig4_5,
        },
        Figure {
            id: "fig4_6",
            group: "ch4",
            caption: "Figure 4.6: The variation with bumpiness theta of the minimum and maximum angles phi for \
                      steady flows when alpha = 0 and e = e_w = .9. Ours: phi_max is the largest phi at which a \
                      cold flow (free-surface w = 1e-3) has a base; phi_beta2 is the phi at which that flow has \
                      depth beta = 2 (the text's lower curve); phi_exist is the smallest phi with any base, \
                      a fold of the branch of bases found by continuation.",
            compute: Compute::Single(ranges::fig4_6),
            check: ranges::check_fig4_6,
        },
        Figure {
            id: "fig4_7",
            group: "ch4",
            caption: "Figure 4.7: The variation with coefficient of restitution e = e_w of the minimum and \
                      maximum angles phi for steady flows when theta = pi/6 and sigma/d = 1. Ours: alpha = 0; \
                      curves defined as in Fig 4.6.",
            compute: Compute::Single(ranges::fig4_7),
            check: ranges::check_fig4_7,
        },
        Figure {
            id: "fig4_8",
            group: "ch4",
            caption: "Figure 4.8: The variation of mass hold-up m_t, mass flow rate m_dot, depth beta, average \
                      mean velocity u_bar, and average solid fraction nu_bar as functions of the granular \
                      temperature w at the top when phi = 13.5 deg, alpha = 0, theta = pi/6, sigma/d = 1, and \
                      e = e_w = .9. Ours: u_bar = m_dot/m_t, nu_bar = m_t/beta; the folds of m_t(w_top) from continuation \
                      are listed in the parameters.",
            compute: Compute::Single(inclines::fig4_8),
            check: inclines::check_fig4_8,
        },
        Figure {
            id: "fig4_9",
            group: "ch4",
            caption: "Figure 4.9: The profiles of mean velocity u, granular temperature w, and solid fraction nu \
                      for mass hold-up m_t = 6.6, when alpha = 0, phi = 13.5 deg, theta = pi/6, sigma/d = 1, and \
                      e = e_w = .9. Ours: the three flows #1-#3 in order of free-surface temperature; above a \
                      column's free surface its free-surface state is continued; the three flows are also found \
                      as the crossings of the continuation branch with m_t = 6.6.",
            compute: Compute::Single(inclines::fig4_9),
            check: inclines::check_fig4_9,
        },
        Figure {
            id: "fig4_10",
            group: "ch4",
            caption: "Figure 4.10: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with vibrational energy \
                      alpha for bumpiness theta = pi/6, pi/4, pi/3 when V_n^2 = 3, phi = 13.5 deg, m_t = 6.6, \
                      sigma/d = 1 and e = e_w = 0.9. Ours: the plot shows m_dot (all five in the table); branch #3 \
                      (the hottest) at alpha = 0, followed by continuity; no steady flow exists at alpha = 0 for \
                      theta = pi/4, pi/3 (NaN, n = 0).",
            compute: Compute::Single(inclines::fig4_10),
            check: inclines::check_fig4_10,
        },
        Figure {
            id: "fig4_11",
            group: "ch4",
            caption: "Figure 4.11: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      vibrational energy alpha = 0, 1, 2, 3, 4 when V_n^2 = 3, phi = 13.5 deg, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: the plot shows u(Y) (w, nu in the table); \
                      at alpha = 0 the flow #3 of Fig. 4.9.",
            compute: Compute::Single(profiles::fig4_11),
            check: profiles::check_fig4_11,
        },
        Figure {
            id: "fig4_12",
            group: "ch4",
            caption: "Figure 4.12: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with degree of normal \
                      vibration V_n^2 for bumpiness theta = pi/6, pi/4, pi/3 when alpha = 1, phi = 13.5 deg, \
                      m_t = 6.6, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, V_t^2 = 3 - V_n^2 (as the text \
                      says); the plot shows m_dot.",
            compute: Compute::Single(inclines::fig4_12),
            check: inclines::check_fig4_12,
        },
        Figure {
            id: "fig4_13",
            group: "ch4",
            caption: "Figure 4.13: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      degree of normal vibrations V_n^2 = 0, 1, 2, 3 when alpha = 1, phi = 13.5 deg, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, V_t^2 = 3 - V_n^2; the plot \
                      shows u(Y).",
            compute: Compute::Single(profiles::fig4_13),
            check: profiles::check_fig4_13,
        },
        Figure {
            id: "fig4_14",
            group: "ch4",
            caption: "Figure 4.14: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with vibrational energy \
                      alpha for angle of inclination phi = 13.6 deg, 14.4 deg when V_n^2 = 3, m_t = 6.6, \
                      theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: also phi = 14 deg (the text names \
                      13.6, 14, 14.4); the plot shows m_dot.",
            compute: Compute::Single(inclines::fig4_14),
            check: inclines::check_fig4_14,
        },
        Figure {
            id: "fig4_15",
            group: "ch4",
            caption: "Figure 4.15: the variation of depth beta, mass flow rate m_dot, average mean velocity u_bar, \
                      average solid fraction nu_bar and average granular temperature w_bar with degree of normal \
                      vibration V_n^2 for angle of inclination phi = 13.6, 14, 14.4 deg when alpha = 1, \
                      V_tau^2 = 0, m_t = 6.6, theta = pi/6, sigma/d = 1 and e = e_w = 0.9. Ours: V_t^2 = 3 - V_n^2; \
                      the plot shows m_dot.",
            compute: Compute::Single(inclines::fig4_15),
            check: inclines::check_fig4_15,
        },
        Figure {
            id: "fig4_16",
            group: "ch4",
            caption: "Figure 4.16: the variation of mass flow rate m_dot and the mean velocities u_top and u_bottom \
                      with angle of inclination phi when zeta = 180 deg, alpha = 2, V_t^2 = V_n^2 = 1.5, \
                      m_t = 6.77, theta = pi/3, sigma/d = 1 and e = e_w = 0.9. Ours: V_tau^2 = 0, \
                      b12 = V_t V_n cos zeta = -1.5; both panels in one plot; the zero crossings located by Brent \
                      on phi are in the parameters.",
            compute: Compute::Single(inclines::fig4_16),
            check: inclines::check_fig4_16,
        },
        Figure {
            id: "fig4_17",
            group: "ch4",
            caption: "Figure 4.17: the profiles of mean velocity u, granular temperature w and solid fraction nu for \
                      angle of inclinations phi = 0, 1.8, 2.12, 7.73, 10 deg when zeta = 180 deg, alpha = 2, \
                      V_t^2 = V_n^2 = 1.5, m_t = 6.77, theta = pi/3, sigma/d = 1 and e = e_w = 0.9. Ours: the plot \
                      shows u(Y) (w, nu in the table).",
            compute: Compute::Single(profiles::fig4_17),
            check: profiles::check_fig4_17,
        },
    ]
}

/// e = e_w of every figure but 4.7.
const E: f64 = catalogue::E;
/// The hold-up of Figs. 4.9–4.15.
const M_T: f64 = catalogue::M_T;
/// The inclination (degrees) of Figs. 4.8–4.13.
const PHI_BASE: f64 = catalogue::PHI_DEG;
/// Root-found quantities (Brent to 1e-12 on w_top, DOPRI5 rtol 1e-9) are reproducible to ~1e-8
/// relative, so six significant digits are stable.
const DIGITS: usize = 6;
/// Below this a value of the vibrating-incline tables is round-off of an O(1)–O(100) quantity
/// (absolute accuracy ~1e-8·scale); the smallest physical values (ν ≥ ν_top = 1e-6) lie far
/// above it.
const ZERO_FLOOR: f64 = 1e-9;
/// Global energy balance bound: 1e3 × the ODE rtol (1e-9) of the Default preset.
const ENERGY_TOL: f64 = 1e-6;
/// Hold-up bound of the horizontal beds and the α = 0 inclines (Figs. 4.2–4.9): the event is
/// located to ~1e-12 and the quadrature of ν to ~1e-11 (docs/parts/incline.md); 1e-8 relative
/// = 10 × rtol leaves a margin.
const MASS_TOL: f64 = 1e-8;
/// Hold-up bound of the vibrating inclines (Figs. 4.10–4.17): the event m = m_t and the
/// Gauss–Legendre quadrature of ν agree with the target to 1e3·rtol.
const HOLDUP_TOL: f64 = 1e-6;
/// The equations behind the vibrating-incline tables (Figs. 4.10–4.17).
const EQUATIONS: &str = "(4.8), (4.9) with +chi^2, (4.10)-(4.13), (4.15), (4.19), (4.20) last factor 1, \
                         (4.22) without the leading minus, (4.23), (4.24); beta = 99 % mass depth (section 4.3)";

/// The w_top range scanned for steady flows on the vibrating inclines, narrower than the
/// default [1e-6, 20] (for speed): every flow of these scenes has w_top in [0.043, 1.70], and the
/// default range gives the same flows (count and w_top to 1e-9) at all 159 points of Figs.
/// 4.10, 4.12, 4.14–4.16 (checked while writing these figures).
const W_TOP_RANGE: (f64, f64) = (1e-3, 5.0);
/// Log-spaced scan points over [`W_TOP_RANGE`]: ratio 1.2 between neighbours, finer than the
/// default scan (1.27), so the three flows of Fig. 4.8 (w_top 0.11, 0.25, 0.54) are separated.
const SCAN_POINTS: usize = 48;

fn err(id: &'static str) -> impl Fn(InclineError) -> FigureError {
    move |e| FigureError::compute(id, e)
}

fn fail(id: &'static str, reason: String) -> FigureError {
    FigureError::Check { figure: id, reason }
}

/// The energy balance (relative residual within [`ENERGY_TOL`]) and the hold-up (the event and
/// the quadrature within `holdup_tol` of the target, relative) of one solution.
fn verify(id: &'static str, model: &Model, sol: &Solution, holdup_tol: f64) -> Result<(), FigureError> {
    let eb = checks::energy_balance(model, sol).map_err(err(id))?;
    if !(eb.relative_residual.abs() <= ENERGY_TOL) {
        return Err(fail(
            id,
            format!(
                "energy balance of solution #{} (w_top = {}): relative residual {:e} (supply {}, gravity work {}, dissipation {})",
                sol.label,
                sol.scalars.w_top,
                eb.relative_residual,
                eb.base_supply,
                eb.gravity_work,
                eb.dissipation
            ),
        ));
    }
    let m = checks::mass_holdup(model, sol).map_err(err(id))?;
    let bound = holdup_tol * m.target.abs().max(f64::MIN_POSITIVE);
    if !((m.integrated - m.target).abs() <= bound && (m.quadrature - m.target).abs() <= bound) {
        return Err(fail(
            id,
            format!(
                "hold-up of solution #{}: target {}, integrated {}, quadrature {}",
                sol.label, m.target, m.integrated, m.quadrature
            ),
        ));
    }
    Ok(())
}

/// (ν, w, u) at height y; above the column's free surface, the free-surface state.
fn state(id: &'static str, sol: &Solution, y: f64) -> Result<(f64, f64, f64), FigureError> {
    sol.at(y.min(sol.base.depth))
        .ok_or_else(|| fail(id, format!("no state at Y = {y}")))
}

/// Rows Y, then for each field selector (0 = ν, 1 = w, 2 = u) one column per solution, on
/// `n` points from 0 to `y_max`.
fn profile_rows(
    id: &'static str,
    sols: &[&Solution],
    y_max: f64,
    n: usize,
    fields: &[usize],
) -> Result<Vec<Vec<f64>>, FigureError> {
    let mut rows = Vec::with_capacity(n);
    for i in 0..n {
        let y = y_max * i as f64 / (n - 1) as f64;
        let mut row = vec![y];
        let states: Vec<(f64, f64, f64)> = sols.iter().map(|s| state(id, s, y)).collect::<Result<_, _>>()?;
        for &f in fields {
            for st in &states {
                row.push(match f {
                    0 => st.0,
                    1 => st.1,
                    _ => st.2,
                });
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

/// A line plot of the columns `ys` (index, legend) against column 0.
fn line_plot(ys: &[(usize, &str)], x_label: &str, y_label: &str) -> Option<PlotSpec> {
    Some(PlotSpec {
        x: 0,
        ys: ys.iter().map(|&(i, l)| (i, l.to_string())).collect(),
        x_label: x_label.into(),
        y_label: y_label.into(),
    })
}

/// `scene` with the vibrating-incline scan ([`W_TOP_RANGE`], [`SCAN_POINTS`]).
fn narrowed(mut scene: Scene) -> Scene {
    scene.solver.scan.w_top_min = W_TOP_RANGE.0;
    scene.solver.scan.w_top_max = W_TOP_RANGE.1;
    scene.solver.scan.points = Some(SCAN_POINTS);
    scene
}

/// The vibrating incline of Figs. 4.10–4.15 at bumpiness θ, energy α, V_n² (V_t² = 3 − V_n²,
/// V_τ² = 0), inclination φ (degrees) and m_t = 6.6, scanned over [`W_TOP_RANGE`].
fn vibrating(theta: f64, alpha: f64, vn2: f64, phi: f64) -> Scene {
    narrowed(catalogue::vibrating_incline(
        theta,
        catalogue::vibration(alpha, vn2, None),
        phi,
        M_T,
    ))
}

/// The uphill flow of Figs. 4.16, 4.17 at φ (degrees), scanned over [`W_TOP_RANGE`].
fn uphill_scene(phi: f64) -> Scene {
    narrowed(catalogue::fig4_16_uphill(phi))
}

/// The parameters of the uphill scenes, Figs. 4.16, 4.17.
fn uphill_parameters() -> Vec<(&'static str, String)> {
    vec![
        ("alpha", "2".into()),
        ("V_t^2 = V_n^2", "1.5 (V_tau^2 = 0)".into()),
        ("zeta", "180 deg: b12 = V_t V_n cos zeta = -1.5".into()),
        ("theta", "pi/3".into()),
        ("m_t", catalogue::UPHILL_M_T.to_string()),
    ]
}

/// A solution used in a figure, with its model and the number of steady flows at its point.
struct Point {
    model: Model,
    sol: Solution,
    count: usize,
}

/// All steady flows of a scene; `None` when there is none in the scanned w_top range (no sign
/// change, or every root rejected).
fn solve_all(id: &'static str, sc: &Scene) -> Result<Option<(Model, Vec<Solution>)>, FigureError> {
    let model = Model::new(sc).map_err(err(id))?;
    match model.solve() {
        Ok(f) => Ok(Some((model, f.solutions))),
        Err(e) if e.is_no_flow() => Ok(None),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// Follows one branch along a curve of scenes (module docs): the hottest flow at the first point
/// that has any, then the flow nearest in ln w_top. Each chosen solution passes [`verify`] with
/// [`HOLDUP_TOL`].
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
        verify(id, &model, &sol, HOLDUP_TOL)?;
        prev = Some(sol.scalars.w_top);
        out.push(Some(Point { model, sol, count }));
    }
    Ok(out)
}
