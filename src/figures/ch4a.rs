//! Chapter 4 figures 4.2–4.9: horizontal beds thermalized by a vibrating bumpy plate (§4.4)
//! and the steady range and multiple steady flows on a non-vibrating bumpy incline (§4.5).
//!
//! Every solution a figure uses is checked in `compute` for the global energy balance and the
//! mass hold-up ([`incline::checks`]); the bounds are stated where they are applied. The
//! `check` functions assert the trends the text states for each figure.

// `!(x <= bound)` is deliberate throughout: a NaN must fail a check, which `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{Figure, FigureError, PlotSpec, Table};
use incline::branch::{
    BranchFlow, FoldKind, HoldupBranch, HoldupBranchConfig, PhiBranchConfig, existence_edge,
    trace_holdup_branch,
};
use incline::scene::{DEFAULT_NU_TOP, StatisticalVibration};
use incline::{InclineError, Model, Scalars, Scene, Solution, checks};
use solve::root::{RootConfig, find_root};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_6, PI};
use std::sync::OnceLock;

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
            compute: fig4_2,
            check: check_fig4_2,
        },
        Figure {
            id: "fig4_3",
            group: "ch4",
            caption: "Figure 4.3: The profiles of granular temperature w and solid fraction nu for degree of \
                      vertical vibration V_n^2 = 0, 1, 2, 3 when alpha = 2, V_tau^2 = 0, m_t = 5, theta = pi/6, \
                      e = e_w = .9, and phi = 0. Ours: V_t^2 = 3 - V_n^2 and b_12 = 0 (zeta = 90 deg, the text's \
                      'perfectly out-of-phase').",
            compute: fig4_3,
            check: check_fig4_3,
        },
        Figure {
            id: "fig4_4",
            group: "ch4",
            caption: "Figure 4.4: The variation of granular temperature w at the top with bumpiness theta for \
                      degree of vertical vibration V_n^2 = 0, 1, 3/2, 2, 3 when alpha = 2, V_tau^2 = 0, m_t = 5, \
                      e = e_w = .9, and phi = 0. Ours: V_t^2 = 3 - V_n^2, b_12 = 0.",
            compute: fig4_4,
            check: check_fig4_4,
        },
        Figure {
            id: "fig4_5",
            group: "ch4",
            caption: "Figure 4.5: The variation of the slip velocity u/cos(zeta) with the degree of vertical \
                      vibration V_n^2 when theta = pi/6, m_t = 5, V_tau^2 = 0, e = e_w = .9, and phi = 0. \
                      Ours: alpha = 2 (not in the caption; the value of Figs 4.2-4.4 of the same section), \
                      V_t^2 = 3 - V_n^2, b_12 = V_t V_n cos(zeta) at zeta = 0; u is the uniform velocity \
                      u = -v of the bed.",
            compute: fig4_5,
            check: check_fig4_5,
        },
        Figure {
            id: "fig4_6",
            group: "ch4",
            caption: "Figure 4.6: The variation with bumpiness theta of the minimum and maximum angles phi for \
                      steady flows when alpha = 0 and e = e_w = .9. Ours: phi_max is the largest phi at which a \
                      cold flow (free-surface w = 1e-3) has a base; phi_beta2 is the phi at which that flow has \
                      depth beta = 2 (the text's lower curve); phi_exist is the smallest phi with any base, \
                      a fold of the branch of bases found by continuation.",
            compute: fig4_6,
            check: check_fig4_6,
        },
        Figure {
            id: "fig4_7",
            group: "ch4",
            caption: "Figure 4.7: The variation with coefficient of restitution e = e_w of the minimum and \
                      maximum angles phi for steady flows when theta = pi/6 and sigma/d = 1. Ours: alpha = 0; \
                      curves defined as in Fig 4.6.",
            compute: fig4_7,
            check: check_fig4_7,
        },
        Figure {
            id: "fig4_8",
            group: "ch4",
            caption: "Figure 4.8: The variation of mass hold-up m_t, mass flow rate m_dot, depth beta, average \
                      mean velocity u_bar, and average solid fraction nu_bar as functions of the granular \
                      temperature w at the top when phi = 13.5 deg, alpha = 0, theta = pi/6, sigma/d = 1, and \
                      e = e_w = .9. Ours: u_bar = m_dot/m_t, nu_bar = m_t/beta; the folds of m_t(w_top) from continuation \
                      are listed in the parameters.",
            compute: fig4_8,
            check: check_fig4_8,
        },
        Figure {
            id: "fig4_9",
            group: "ch4",
            caption: "Figure 4.9: The profiles of mean velocity u, granular temperature w, and solid fraction nu \
                      for mass hold-up m_t = 6.6, when alpha = 0, phi = 13.5 deg, theta = pi/6, sigma/d = 1, and \
                      e = e_w = .9. Ours: the three flows #1-#3 in order of free-surface temperature; above a \
                      column's free surface its free-surface state is continued; the three flows are also found \
                      as the crossings of the continuation branch with m_t = 6.6.",
            compute: fig4_9,
            check: check_fig4_9,
        },
    ]
}

/// e = e_w of every figure but 4.7.
const E: f64 = 0.9;
/// α of the horizontal beds, Figs 4.2–4.5.
const ALPHA_H: f64 = 2.0;
/// Global energy balance bound: 1e3 × the ODE rtol (1e-9) of the Default preset.
const ENERGY_TOL: f64 = 1e-6;
/// Hold-up bound: the event is located to ~1e-12 and the quadrature of ν to ~1e-11
/// (docs/parts/incline.md); 1e-8 relative = 10 × rtol leaves a margin.
const MASS_TOL: f64 = 1e-8;
/// Root-found quantities (Brent to 1e-12 on w_top, DOPRI5 rtol 1e-9) are stable to 6 digits.
const DIGITS: usize = 6;

fn err(id: &'static str) -> impl Fn(InclineError) -> FigureError {
    move |e| FigureError::compute(id, e)
}

fn fail(id: &'static str, reason: String) -> FigureError {
    FigureError::Check { figure: id, reason }
}

/// The energy balance and hold-up of one solution, within [`ENERGY_TOL`] and [`MASS_TOL`].
fn verify(id: &'static str, model: &Model, sol: &Solution) -> Result<(), FigureError> {
    let eb = checks::energy_balance(model, sol).map_err(err(id))?;
    if !(eb.relative_residual.abs() <= ENERGY_TOL) {
        return Err(fail(
            id,
            format!(
                "energy balance of solution #{} (w_top = {}): relative residual {:e}",
                sol.label, sol.scalars.w_top, eb.relative_residual
            ),
        ));
    }
    let m = checks::mass_holdup(model, sol).map_err(err(id))?;
    let scale = m.target.abs().max(f64::MIN_POSITIVE);
    if !((m.integrated - m.target).abs() <= MASS_TOL * scale
        && (m.quadrature - m.integrated).abs() <= MASS_TOL * scale)
    {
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

/// Horizontal-bed vibration with V_τ² = 0, V_t² = 3 − V_n², b₁₂ = V_tV_n cos ζ.
fn horizontal_vibration(vn2: f64, zeta_deg: f64) -> StatisticalVibration {
    StatisticalVibration {
        alpha: ALPHA_H,
        vt2: 3.0 - vn2,
        vn2,
        vtau2: 0.0,
        zeta_deg: Some(zeta_deg),
        ..StatisticalVibration::default()
    }
}

/// The unique steady solution of a hold-up scene (horizontal beds have one), verified.
/// With `guess`, the w_top scan is narrowed to [guess/2, 2·guess] (a continuation step from a
/// neighbouring scene); if that finds nothing, the full default range is scanned.
fn solve_unique(
    id: &'static str,
    scene: &Scene,
    guess: Option<f64>,
) -> Result<(Model, Solution), FigureError> {
    let full = |s: &Scene| -> Result<(Model, Vec<Solution>), FigureError> {
        let model = Model::new(s).map_err(err(id))?;
        let flows = model.solve().map_err(err(id))?;
        Ok((model, flows.solutions))
    };
    let (model, sols) = match guess {
        Some(w) => {
            let mut narrow = scene.clone();
            narrow.solver.w_top_min = 0.5 * w;
            narrow.solver.w_top_max = 2.0 * w;
            narrow.solver.scan_points = 5;
            match full(&narrow) {
                Ok(r) if r.1.len() == 1 => r,
                _ => full(scene)?,
            }
        }
        None => full(scene)?,
    };
    if sols.len() != 1 {
        return Err(fail(
            id,
            format!("expected one steady state, found {}", sols.len()),
        ));
    }
    let sol = sols
        .into_iter()
        .next()
        .ok_or_else(|| fail(id, "no solution".into()))?;
    verify(id, &model, &sol)?;
    Ok((model, sol))
}

/// (ν, w, u) at height y; above the column's free surface, the free-surface state.
fn state(id: &'static str, sol: &Solution, y: f64) -> Result<(f64, f64, f64), FigureError> {
    sol.at(y.min(sol.base.depth))
        .ok_or_else(|| fail(id, format!("no state at Y = {y}")))
}

/// Rows Y, then for each field selector one column per solution.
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

fn scalars_param(name: &'static str, s: &Scalars) -> (&'static str, String) {
    (
        name,
        format!(
            "w_top {:.6e}, w_base {:.6e}, beta {:.6e}, nu_bar {:.6e}, depth {:.6e}",
            s.w_top, s.w_base, s.beta, s.nu_mean, s.depth
        ),
    )
}

const FIG42_MT: [f64; 4] = [2.5, 5.0, 10.0, 20.0];

fn fig4_2() -> Result<Table, FigureError> {
    let id = "fig4_2";
    let mut sols = Vec::new();
    let mut params = vec![
        ("alpha", ALPHA_H.to_string()),
        ("V_n^2", "3 (V_t^2 = V_tau^2 = 0)".into()),
        ("theta", "pi/6".into()),
        ("e = e_w", E.to_string()),
        ("phi", "0".into()),
    ];
    for (k, &mt) in FIG42_MT.iter().enumerate() {
        let scene = Scene::simple(E, E, FRAC_PI_6, horizontal_vibration(3.0, 90.0), 0.0, mt);
        let (_, sol) = solve_unique(id, &scene, None)?;
        params.push(scalars_param(
            ["m_t=2.5", "m_t=5", "m_t=10", "m_t=20"][k],
            &sol.scalars,
        ));
        sols.push(sol);
    }
    let refs: Vec<&Solution> = sols.iter().collect();
    Ok(Table {
        id,
        title: "Horizontal bed: w and nu profiles for four hold-ups",
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.19)-(4.22) corrected, (4.23)",
        parameters: params,
        columns: vec![
            "Y", "w_mt2.5", "w_mt5", "w_mt10", "w_mt20", "nu_mt2.5", "nu_mt5", "nu_mt10", "nu_mt20",
        ],
        rows: profile_rows(id, &refs, 40.0, 81, &[1, 0])?,
        significant_digits: DIGITS,
        zero_floor: 1e-12,
        plot: line_plot(
            &[
                (1, "w, m_t = 2.5"),
                (2, "w, m_t = 5"),
                (3, "w, m_t = 10"),
                (4, "w, m_t = 20"),
            ],
            "Y",
            "w",
        ),
    })
}

/// "the effect of increasing the mass of the assembly from m_t = 2.5 to 20 is to decrease the
/// granular temperature everywhere, the decrease is far more pronounced near the top of the
/// assembly than at the base"; at m_t = 2.5 and 5 solid fractions "everywhere significantly
/// less than the random close packed value"; at m_t = 10 and 20 "an upper passive region, in
/// which the solid fraction is essentially constant and nearly equal to its maximum value".
fn check_fig4_2(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_2";
    let w: Vec<Vec<f64>> = ["w_mt2.5", "w_mt5", "w_mt10", "w_mt20"]
        .iter()
        .map(|c| t.values(c))
        .collect();
    let nu: Vec<Vec<f64>> = ["nu_mt2.5", "nu_mt5", "nu_mt10", "nu_mt20"]
        .iter()
        .map(|c| t.values(c))
        .collect();
    for i in 0..t.rows.len() {
        for k in 0..3 {
            if !(w[k][i] > w[k + 1][i]) {
                return Err(fail(
                    id,
                    format!(
                        "w does not fall with m_t at Y = {}: {} vs {}",
                        t.rows[i][0],
                        w[k][i],
                        w[k + 1][i]
                    ),
                ));
            }
        }
    }
    let last = t.rows.len() - 1;
    let (top_ratio, base_ratio) = (w[0][last] / w[3][last], w[0][0] / w[3][0]);
    // "far more pronounced near the top": at least ten times the base ratio.
    if !(top_ratio > 10.0 * base_ratio) {
        return Err(fail(
            id,
            format!("w(2.5)/w(20) at the top {top_ratio} is not far above the base ratio {base_ratio}"),
        ));
    }
    let nu_m = kinetic::DEFAULT_NU_M;
    for (k, label) in [(0, "2.5"), (1, "5")] {
        let max = nu[k].iter().cloned().fold(0.0, f64::max);
        if !(max < 0.9 * nu_m) {
            return Err(fail(
                id,
                format!("m_t = {label}: nu reaches {max}, not well below nu_m"),
            ));
        }
    }
    for (k, label) in [(2, "10"), (3, "20")] {
        let max = nu[k].iter().cloned().fold(0.0, f64::max);
        if !(max > 0.95 * nu_m) {
            return Err(fail(
                id,
                format!("m_t = {label}: no passive region near nu_m (max nu {max})"),
            ));
        }
    }
    Ok(())
}

const FIG43_VN2: [f64; 4] = [0.0, 1.0, 2.0, 3.0];

fn fig4_3() -> Result<Table, FigureError> {
    let id = "fig4_3";
    let mut sols = Vec::new();
    let mut params = vec![
        ("alpha", ALPHA_H.to_string()),
        ("m_t", "5".into()),
        ("V_tau^2", "0 (V_t^2 = 3 - V_n^2, b_12 = 0)".into()),
        ("theta", "pi/6".into()),
        ("e = e_w", E.to_string()),
        ("phi", "0".into()),
    ];
    for (k, &vn2) in FIG43_VN2.iter().enumerate() {
        let scene = Scene::simple(E, E, FRAC_PI_6, horizontal_vibration(vn2, 90.0), 0.0, 5.0);
        let (_, sol) = solve_unique(id, &scene, None)?;
        params.push(scalars_param(
            ["V_n^2=0", "V_n^2=1", "V_n^2=2", "V_n^2=3"][k],
            &sol.scalars,
        ));
        sols.push(sol);
    }
    let rows = profile_rows(id, &sols.iter().collect::<Vec<_>>(), 20.0, 81, &[1, 0])?;
    Ok(Table {
        id,
        title: "Horizontal bed: w and nu profiles for four degrees of normal vibration",
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.17)-(4.22) corrected, (4.23)",
        parameters: params,
        columns: vec![
            "Y", "w_vn0", "w_vn1", "w_vn2", "w_vn3", "nu_vn0", "nu_vn1", "nu_vn2", "nu_vn3",
        ],
        rows,
        significant_digits: DIGITS,
        zero_floor: 1e-12,
        plot: line_plot(
            &[
                (1, "w, V_n^2 = 0"),
                (2, "w, V_n^2 = 1"),
                (3, "w, V_n^2 = 2"),
                (4, "w, V_n^2 = 3"),
            ],
            "Y",
            "w",
        ),
    })
}

/// Mass-weighted moments of a profile column: the 99 % height and the mean ν over it,
/// recomputed from the table by the trapezoidal rule (coarse, but the trend is large).
fn depth_99(y: &[f64], nu: &[f64]) -> f64 {
    let mut cum = vec![0.0];
    for i in 1..y.len() {
        let c = cum[i - 1] + 0.5 * (nu[i] + nu[i - 1]) * (y[i] - y[i - 1]);
        cum.push(c);
    }
    let total = cum[cum.len() - 1];
    let target = 0.99 * total;
    for i in 1..y.len() {
        if cum[i] >= target {
            let f = (target - cum[i - 1]) / (cum[i] - cum[i - 1]);
            return y[i - 1] + f * (y[i] - y[i - 1]);
        }
    }
    y[y.len() - 1]
}

/// "As V_n² increases … the boundary becomes more effective at thermalizing the assembly and
/// the flow becomes deeper, more thermalized, and more dilute"; b₁₂ = 0, so no slip.
fn check_fig4_3(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_3";
    let y = t.values("Y");
    let mut prev: Option<(f64, f64, f64)> = None;
    for k in 0..4 {
        let nu = t.values(["nu_vn0", "nu_vn1", "nu_vn2", "nu_vn3"][k]);
        let w = t.values(["w_vn0", "w_vn1", "w_vn2", "w_vn3"][k]);
        let beta = depth_99(&y, &nu);
        let nu_bar = nu.iter().sum::<f64>() * (y[1] - y[0]) / beta;
        let w_base = w[0];
        if let Some((b0, n0, w0)) = prev
            && !(beta > b0 && nu_bar < n0 && w_base > w0)
        {
            return Err(fail(
                id,
                format!(
                    "V_n^2 = {k}: beta {beta} (prev {b0}), nu_bar {nu_bar} (prev {n0}), w_base {w_base} (prev {w0}): not deeper, more dilute and hotter"
                ),
            ));
        }
        for i in 0..y.len() {
            if k > 0 && !(w[i] > t.values(["w_vn0", "w_vn1", "w_vn2", "w_vn3"][k - 1])[i]) {
                return Err(fail(id, format!("V_n^2 = {k}: not hotter at Y = {}", y[i])));
            }
        }
        prev = Some((beta, nu_bar, w_base));
    }
    Ok(())
}

const FIG44_VN2: [f64; 5] = [0.0, 1.0, 1.5, 2.0, 3.0];
const FIG44_N: usize = 20;

fn fig4_4() -> Result<Table, FigureError> {
    let id = "fig4_4";
    let thetas: Vec<f64> = (1..=FIG44_N)
        .map(|k| FRAC_PI_2 * k as f64 / FIG44_N as f64)
        .collect();
    let mut rows: Vec<Vec<f64>> = thetas.iter().map(|&th| vec![th]).collect();
    for &vn2 in &FIG44_VN2 {
        let mut guess = None;
        for (i, &theta) in thetas.iter().enumerate() {
            let scene = Scene::simple(E, E, theta, horizontal_vibration(vn2, 90.0), 0.0, 5.0);
            let (_, sol) = solve_unique(id, &scene, guess)?;
            guess = Some(sol.scalars.w_top);
            rows[i].push(sol.scalars.w_top);
        }
    }
    Ok(Table {
        id,
        title: "Horizontal bed: free-surface temperature against bumpiness",
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.17)-(4.22) corrected, (4.23)",
        parameters: vec![
            ("alpha", ALPHA_H.to_string()),
            ("m_t", "5".into()),
            ("V_tau^2", "0 (V_t^2 = 3 - V_n^2, b_12 = 0)".into()),
            ("e = e_w", E.to_string()),
            ("phi", "0".into()),
            (
                "continuation",
                "w_top of the previous theta brackets the next root: [w/2, 2w], else the full scan".into(),
            ),
        ],
        columns: vec![
            "theta",
            "w_top_vn0",
            "w_top_vn1",
            "w_top_vn1.5",
            "w_top_vn2",
            "w_top_vn3",
        ],
        rows,
        significant_digits: DIGITS,
        zero_floor: 1e-300,
        plot: line_plot(
            &[
                (1, "V_n^2 = 0"),
                (2, "V_n^2 = 1"),
                (3, "V_n^2 = 3/2"),
                (4, "V_n^2 = 2"),
                (5, "V_n^2 = 3"),
            ],
            "bumpiness theta (rad)",
            "w at the top",
        ),
    })
}

/// "When the vibrations are due entirely to tangential motion (V_n² = 0), the temperatures
/// increase dramatically as the boundaries evolve from perfectly flat to extremely bumpy …
/// when … entirely to normal motion (V_n² = 3), the temperature actually decrease"; "the
/// increase … when V_n² = 0 is far more pronounced than the decrease … when V_n² = 3"; and
/// "eventually the boundary becomes so bumpy that the tangential vibrations are more
/// effective": the V_n² = 0 and 3 curves cross, and beyond, w_top falls as V_n² rises.
fn check_fig4_4(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_4";
    let th = t.values("theta");
    let tan = t.values("w_top_vn0");
    let nor = t.values("w_top_vn3");
    let n = th.len();
    for i in 1..n {
        if !(tan[i] > tan[i - 1]) {
            return Err(fail(
                id,
                format!("V_n^2 = 0: w_top does not rise at theta = {}", th[i]),
            ));
        }
        if !(nor[i] < nor[i - 1]) {
            return Err(fail(
                id,
                format!("V_n^2 = 3: w_top does not fall at theta = {}", th[i]),
            ));
        }
    }
    let (rise, drop) = (tan[n - 1] / tan[0], nor[0] / nor[n - 1]);
    if !(rise > drop) {
        return Err(fail(
            id,
            format!("tangential rise x{rise} not larger than normal drop x{drop}"),
        ));
    }
    if !(tan[0] < nor[0] && tan[n - 1] > nor[n - 1]) {
        return Err(fail(id, "the V_n^2 = 0 and 3 curves do not cross".into()));
    }
    // Beyond the crossing, converting tangential to normal energy cools the bed: at θ = π/2
    // pure tangential vibration gives the hottest bed. (Ours falls from V_n² = 0 to 2 and
    // rises by 0.2 % from 2 to 3, so strict monotony is not asserted: docs/parts/validation-a.md.)
    let last = &t.rows[n - 1];
    if !last[2..].iter().all(|w| *w < last[1]) {
        return Err(fail(
            id,
            format!("at theta = pi/2, V_n^2 = 0 is not the hottest: {:?}", &last[1..]),
        ));
    }
    Ok(())
}

const FIG45_N: usize = 25;

fn fig4_5() -> Result<Table, FigureError> {
    let id = "fig4_5";
    let mut rows = Vec::new();
    let mut guess = None;
    for i in 0..FIG45_N {
        let vn2 = 3.0 * i as f64 / (FIG45_N - 1) as f64;
        let scene = Scene::simple(E, E, FRAC_PI_6, horizontal_vibration(vn2, 0.0), 0.0, 5.0);
        let (_, sol) = solve_unique(id, &scene, guess)?;
        guess = Some(sol.scalars.w_top);
        let s = sol.scalars;
        rows.push(vec![vn2, s.u_bottom, s.u_top, s.w_top]);
    }
    Ok(Table {
        id,
        title: "Horizontal bed: induced uniform velocity against the degree of normal vibration",
        equations: "(4.20) with S = 0 (slip from b_12 alone), (4.22), (4.23)",
        parameters: vec![
            (
                "alpha",
                format!("{ALPHA_H} (our choice: the caption omits alpha)"),
            ),
            ("m_t", "5".into()),
            ("theta", "pi/6".into()),
            ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
            ("zeta", "0 (b_12 = V_t V_n): u/cos(zeta) = u".into()),
            ("e = e_w", E.to_string()),
            ("phi", "0".into()),
        ],
        columns: vec!["V_n^2", "u_over_cos_zeta", "u_top", "w_top"],
        rows,
        significant_digits: DIGITS,
        // b_12 = 0 exactly at the ends gives an exact zero; 1e-12 is far below the interior values (~0.1).
        zero_floor: 1e-12,
        plot: line_plot(&[(1, "u / cos zeta")], "V_n^2", "u / cos zeta"),
    })
}

/// "The extreme cases where the vibrations are due entirely to tangential motion or entirely
/// to normal motion, the boundary does not induce any mean motion … the induced mean velocity
/// increases from zero to its maximum value, and then decrease back to zero"; "the mean
/// velocity scales with cos ζ" (re-solved at ζ = 60° at the maximum); the bed moves uniformly.
fn check_fig4_5(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_5";
    let vn2 = t.values("V_n^2");
    let u = t.values("u_over_cos_zeta");
    let u_top = t.values("u_top");
    let n = u.len();
    if u[0] != 0.0 || u[n - 1] != 0.0 {
        return Err(fail(
            id,
            format!("slip at V_n^2 = 0, 3: {}, {} (b_12 = 0 there)", u[0], u[n - 1]),
        ));
    }
    for i in 0..n {
        if u_top[i] != u[i] {
            return Err(fail(id, format!("bed not uniform at V_n^2 = {}", vn2[i])));
        }
    }
    let imax = (0..n)
        .max_by(|&a, &b| u[a].abs().total_cmp(&u[b].abs()))
        .unwrap_or(0);
    if imax == 0 || imax == n - 1 {
        return Err(fail(id, "no interior maximum of |u|".into()));
    }
    for i in 1..n {
        let rising = i <= imax;
        if rising != (u[i].abs() > u[i - 1].abs()) {
            return Err(fail(id, format!("|u| not unimodal at V_n^2 = {}", vn2[i])));
        }
    }
    let scene = Scene::simple(E, E, FRAC_PI_6, horizontal_vibration(vn2[imax], 60.0), 0.0, 5.0);
    let (_, sol) = solve_unique(id, &scene, None)?;
    let ratio = sol.scalars.u_bottom / u[imax];
    // cos 60° = 1/2; the temperature does not depend on b_12, so only the root tolerance and
    // the 6-digit rounding of the table enter: 1e-5 relative.
    if (ratio - 0.5).abs() > 1e-5 {
        return Err(fail(
            id,
            format!("u(zeta = 60 deg)/u(0) = {ratio}, not cos 60 deg"),
        ));
    }
    Ok(())
}

// ---- Figs 4.6, 4.7: the steady range at alpha = 0 ----

/// Free-surface temperature of the "cold" flows used for the range limits: on the plateau
/// where β no longer depends on w_top (at φ = 13.5°, β changes by 1.6e-4 between w_top = 1e-3
/// and 1e-2; at φ = 6°, by 1.2e-3 between 1e-5 and 1e-3).
const W_COLD: f64 = 1e-3;
/// Step of the bracketing scan in φ (degrees) before the edges are refined.
const PHI_SCAN_STEP: f64 = 0.25;
/// Refinement tolerance of the edges (degrees).
const PHI_TOL: f64 = 1e-5;

/// Smallest hold-up of a base counted as a flow. The prescribed-w_top procedure also finds
/// bases inside the thin free-surface layer (depth ~1e-5, hold-up ~0.6 w_top², e.g. 6e-7 at
/// θ = 5π/12, φ = 14°; they persist up to φ = 22° there): artefacts of the relaxed free
/// surface ν = 1e-6, not flows. The dense flows near the lower edge hold 1e-2 (φ = 5.7°).
const M_MIN: f64 = 1e-3;

/// The cold flow at φ: the shallowest base of the prescribed-w_top procedure with hold-up at
/// least [`M_MIN`], or None.
/// With `check`, its energy balance and hold-up are verified (done for the flows the table
/// reports; near-surface bases of hold-up ~1e-4 balance only to ~1e-4 relative, and only
/// their existence is used).
fn cold_flow(
    id: &'static str,
    theta: f64,
    e: f64,
    phi: f64,
    check: bool,
) -> Result<Option<Scalars>, FigureError> {
    let model = Model::new(&cold_scene(theta, e, phi)).map_err(err(id))?;
    match model.solve() {
        Ok(f) => match f.solutions.iter().find(|s| s.scalars.m_t >= M_MIN) {
            Some(sol) => {
                if check {
                    verify(id, &model, sol)?;
                }
                Ok(Some(sol.scalars))
            }
            None => Ok(None),
        },
        Err(InclineError::NoBase { .. }) => Ok(None),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// Inclination offset (degrees) at which the fold φ_exist is confirmed by the §4.5 procedure
/// itself: no base at φ_exist − δ, two at φ_exist + δ (their hold-ups then differ by a factor
/// ~2, which the column scan resolves).
const EDGE_PROBE: f64 = 1e-3;

/// The scene of the cold flows at (θ, e, φ).
fn cold_scene(theta: f64, e: f64, phi: f64) -> Scene {
    let mut scene = Scene::simple(e, e, theta, StatisticalVibration::default(), phi, 1.0);
    scene.flow.m_t = None;
    scene.flow.w_top = Some(W_COLD);
    scene
}

/// Number of bases of the §4.5 procedure at free-surface temperature [`W_COLD`] (every base,
/// whatever its hold-up).
fn base_count(id: &'static str, theta: f64, e: f64, phi: f64) -> Result<usize, FigureError> {
    match Model::new(&cold_scene(theta, e, phi)).map_err(err(id))?.solve() {
        Ok(f) => Ok(f.solutions.len()),
        Err(InclineError::NoBase { .. }) => Ok(0),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// The limits of the steady range at (θ, e): φ_exist, φ_β2, φ_max (degrees) and the hold-up
/// of the base at φ_exist.
///
/// φ_exist is a fold of the branch of cold bases in (ln m, φ): the dense base and a base
/// inside the free-surface layer merge there and no base exists below. It is found by
/// pseudo-arclength continuation from the first scan point with a cold flow toward smaller φ
/// ([`existence_edge`]), then confirmed by the §4.5 procedure at φ_exist ± [`EDGE_PROBE`].
/// φ_max is not a fold (the base depth diverges as φ → φ_max; docs/parts/continuation.md), so
/// it stays a bisection of the existence of a cold flow; φ_β2 is Brent on β(φ) − 2.
fn phi_limits(id: &'static str, theta: f64, e: f64) -> Result<[f64; 4], FigureError> {
    let mut scan: Vec<(f64, Option<Scalars>)> = Vec::new();
    let mut phi = PHI_SCAN_STEP;
    // Scan up to the first φ without a base after one with a base (bounded by 45°).
    while phi <= incline::scene::MAX_PHI_DEG {
        let f = cold_flow(id, theta, e, phi, false)?;
        let stop = f.is_none() && scan.iter().any(|s| s.1.is_some());
        scan.push((phi, f));
        if stop {
            break;
        }
        phi += PHI_SCAN_STEP;
    }
    let first = scan.iter().position(|s| s.1.is_some());
    let last = scan.iter().rposition(|s| s.1.is_some());
    let (Some(first), Some(last)) = (first, last) else {
        return Err(fail(
            id,
            format!("no steady flow at theta = {theta}, e = {e} for phi up to 45 deg"),
        ));
    };
    if last + 1 >= scan.len() {
        return Err(fail(
            id,
            format!("steady flows up to 45 deg at theta = {theta}, e = {e}"),
        ));
    }
    if scan[first..=last].iter().any(|s| s.1.is_none()) {
        return Err(fail(
            id,
            format!("the steady range at theta = {theta}, e = {e} has a gap"),
        ));
    }
    // Lower edge: the fold of the branch of bases, followed from the first cold flow.
    let (phi0, m0) = match &scan[first] {
        (p, Some(s)) => (*p, s.m_t),
        _ => return Err(fail(id, "no cold flow at the first scan point".into())),
    };
    let (fold, _) = existence_edge(
        &cold_scene(theta, e, phi0),
        W_COLD,
        (m0, phi0),
        &PhiBranchConfig::default(),
    )
    .map_err(|er| {
        fail(
            id,
            format!("lower existence edge at theta = {theta}, e = {e}: {er}"),
        )
    })?;
    let exist_min = fold.phi_deg;
    let lo_out = if first == 0 { 0.0 } else { scan[first - 1].0 };
    if !(fold.kind == FoldKind::Minimum && exist_min > lo_out && exist_min < phi0) {
        return Err(fail(
            id,
            format!(
                "lower edge {fold:?} is not a minimum of phi between the scan points {lo_out} and {phi0}"
            ),
        ));
    }
    let below = base_count(id, theta, e, exist_min - EDGE_PROBE)?;
    let above = base_count(id, theta, e, exist_min + EDGE_PROBE)?;
    if !(below == 0 && above >= 2) {
        return Err(fail(
            id,
            format!(
                "fold at phi = {exist_min}: {below} bases {EDGE_PROBE} deg below (want 0), {above} above (want >= 2)"
            ),
        ));
    }
    let cfg = RootConfig {
        x_tol: PHI_TOL,
        f_tol: 0.0,
        max_iterations: 100,
    };
    // Upper edge: a bracketed root of the existence indicator ±1 (bisection to PHI_TOL).
    let mut indicator = |p: f64| -> Result<f64, FigureError> {
        Ok(if cold_flow(id, theta, e, p, false)?.is_some() {
            1.0
        } else {
            -1.0
        })
    };
    let phi_max = find_root(&mut indicator, scan[last].0, scan[last + 1].0, &cfg)
        .map_err(|e| fail(id, format!("upper existence edge: {e}")))?
        .x;
    // β = 2: Brent on β(φ) − 2 between the scan points that bracket it.
    let betas: Vec<(f64, f64)> = scan[first..=last]
        .iter()
        .filter_map(|(p, s)| s.map(|s| (*p, s.beta)))
        .collect();
    let beta2 = match betas.iter().position(|b| b.1 >= 2.0) {
        Some(0) => exist_min,
        Some(k) => {
            find_root(
                |p| -> Result<f64, FigureError> {
                    cold_flow(id, theta, e, p, false)?
                        .map(|s| s.beta - 2.0)
                        .ok_or_else(|| fail(id, format!("no cold flow at phi = {p} inside the range")))
                },
                betas[k - 1].0,
                betas[k].0,
                &RootConfig { x_tol: 1e-8, ..cfg },
            )
            .map_err(|e| fail(id, format!("beta = 2: {e}")))?
            .x
        }
        None => {
            return Err(fail(
                id,
                format!("no cold flow of depth 2 at theta = {theta}, e = {e}"),
            ));
        }
    };
    // The flows the table reports satisfy the energy balance and hold-up.
    cold_flow(id, theta, e, beta2, true)?;
    cold_flow(id, theta, e, scan[last].0, true)?;
    Ok([exist_min, beta2, phi_max, fold.m])
}

fn limits_table(
    id: &'static str,
    title: &'static str,
    xname: &'static str,
    xs: &[f64],
    at: impl Fn(f64) -> (f64, f64),
    params: Vec<(&'static str, String)>,
    x_label: &str,
) -> Result<Table, FigureError> {
    let mut rows = Vec::new();
    for &x in xs {
        let (theta, e) = at(x);
        let l = phi_limits(id, theta, e)?;
        rows.push(vec![x, l[0], l[1], l[2], l[3]]);
    }
    Ok(Table {
        id,
        title,
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.19)-(4.22) corrected at alpha = 0; free-surface w prescribed",
        parameters: params,
        columns: vec![
            xname,
            "phi_exist_deg",
            "phi_beta2_deg",
            "phi_max_deg",
            "m_at_phi_exist",
        ],
        rows,
        // φ_exist is a fold (quadratic in the arclength: converged far below 1e-6 relative);
        // φ_max is bisected to PHI_TOL = 1e-5 deg (~1e-6 relative): 6 digits.
        significant_digits: DIGITS,
        zero_floor: 1e-300,
        plot: line_plot(
            &[
                (2, "phi at beta = 2 (lower curve)"),
                (3, "phi_max (upper curve)"),
                (1, "smallest phi with a base (fold)"),
            ],
            x_label,
            "phi (deg)",
        ),
    })
}

fn limit_params(extra: (&'static str, String)) -> Vec<(&'static str, String)> {
    vec![
        ("alpha", "0".into()),
        extra,
        ("w_top of the cold flows", W_COLD.to_string()),
        ("bracketing scan in phi (deg)", PHI_SCAN_STEP.to_string()),
        (
            "phi_exist",
            format!(
                "fold of the branch of bases in (ln m, phi) (incline::branch::existence_edge), confirmed by 0 bases at -{EDGE_PROBE} deg and 2 at +{EDGE_PROBE} deg"
            ),
        ),
        (
            "phi_max",
            format!(
                "bisection of the existence of a cold flow to {PHI_TOL} deg (an asymptote: the base depth diverges, not a fold)"
            ),
        ),
        ("m_max searched", "100".into()),
        (
            "smallest hold-up counted as a flow in the scan",
            M_MIN.to_string(),
        ),
    ]
}

const FIG46_THETA: [f64; 7] = [
    PI / 12.0,
    PI / 8.0,
    PI / 6.0,
    PI / 4.0,
    PI / 3.0,
    5.0 * PI / 12.0,
    PI / 2.0,
];

fn fig4_6() -> Result<Table, FigureError> {
    limits_table(
        "fig4_6",
        "Steady range of phi against bumpiness, alpha = 0",
        "theta",
        &FIG46_THETA,
        |th| (th, E),
        limit_params(("e = e_w", E.to_string())),
        "bumpiness theta (rad)",
    )
}

/// The text's range at θ = π/6, e = e_w = 0.9: 6.36°–15.87°.
const TEXT_RANGE: (f64, f64) = (6.36, 15.87);

/// "The area between the curves … corresponds to the values of φ and θ for which steady,
/// fully developed flows are possible"; "As θ increases … the angle of inclination φ must
/// increase": both curves rise with θ. At θ = π/6 the upper limit is the text's 15.87° to
/// 0.1° (its last digit and our edge definition; the lower limit differs, docs/validation).
fn check_fig4_6(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_6";
    check_limits(id, t)?;
    for col in ["phi_beta2_deg", "phi_max_deg"] {
        let v = t.values(col);
        if !v.windows(2).all(|p| p[1] > p[0]) {
            return Err(fail(id, format!("{col} does not rise with theta: {v:?}")));
        }
    }
    let row = t
        .rows
        .iter()
        .find(|r| (r[0] - FRAC_PI_6).abs() < 1e-12)
        .ok_or_else(|| fail(id, "no row at theta = pi/6".into()))?;
    if (row[3] - TEXT_RANGE.1).abs() > 0.1 {
        return Err(fail(
            id,
            format!("phi_max at theta = pi/6 is {}, text {}", row[3], TEXT_RANGE.1),
        ));
    }
    Ok(())
}

/// Common: φ_exist ≤ φ_β2 < φ_max.
fn check_limits(id: &'static str, t: &Table) -> Result<(), FigureError> {
    for r in &t.rows {
        if !(r[1] <= r[2] && r[2] < r[3]) {
            return Err(fail(
                id,
                format!("limits out of order at {}: {:?}", r[0], &r[1..4]),
            ));
        }
    }
    Ok(())
}

const FIG47_E: [f64; 7] = [0.80, 0.84, 0.88, 0.90, 0.92, 0.94, 0.96];

fn fig4_7() -> Result<Table, FigureError> {
    limits_table(
        "fig4_7",
        "Steady range of phi against e = e_w, alpha = 0, theta = pi/6",
        "e",
        &FIG47_E,
        |e| (FRAC_PI_6, e),
        limit_params(("theta", "pi/6 (sigma/d = 1)".into())),
        "e = e_w",
    )
}

/// "As the flow becomes more dissipative (i.e. as e = e_w decreases), the range of
/// inclinations at which steady fully developed flows are possible generally increases" and
/// "as e = e_w decreases, the energy supplied by both gravity and slip work must increase":
/// φ_max rises and the range φ_max − φ_β2 widens as e falls; φ_max at e = 0.9 is the text's.
fn check_fig4_7(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_7";
    check_limits(id, t)?;
    let v = t.values("phi_max_deg");
    if !v.windows(2).all(|p| p[1] < p[0]) {
        return Err(fail(id, format!("phi_max does not fall as e rises: {v:?}")));
    }
    let width: Vec<f64> = t.rows.iter().map(|r| r[3] - r[2]).collect();
    if !width.windows(2).all(|p| p[1] < p[0]) {
        return Err(fail(
            id,
            format!("the range phi_max - phi_beta2 does not widen as e falls: {width:?}"),
        ));
    }
    let row = t
        .rows
        .iter()
        .find(|r| (r[0] - E).abs() < 1e-12)
        .ok_or_else(|| fail(id, "no row at e = 0.9".into()))?;
    if (row[3] - TEXT_RANGE.1).abs() > 0.1 {
        return Err(fail(
            id,
            format!("phi_max at e = 0.9 is {}, text {}", row[3], TEXT_RANGE.1),
        ));
    }
    Ok(())
}

// ---- Figs 4.8, 4.9: alpha = 0, phi = 13.5 deg ----

const PHI_48: f64 = 13.5;
const MT_49: f64 = 6.6;
const FIG48_N: usize = 100;

fn incline_scene(m_t: Option<f64>, w_top: Option<f64>) -> Scene {
    let mut s = Scene::simple(E, E, FRAC_PI_6, StatisticalVibration::default(), PHI_48, 1.0);
    s.flow.m_t = m_t;
    s.flow.w_top = w_top;
    s
}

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

fn fig4_8() -> Result<Table, FigureError> {
    let id = "fig4_8";
    let branch = incline_branch(
        id,
        &Model::new(&incline_scene(Some(MT_49), None)).map_err(err(id))?,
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
        let model = Model::new(&incline_scene(None, Some(w))).map_err(err(id))?;
        let flows = model.solve().map_err(err(id))?;
        if flows.solutions.len() != 1 {
            return Err(fail(
                id,
                format!("{} bases at w_top = {w}", flows.solutions.len()),
            ));
        }
        let sol = &flows.solutions[0];
        verify(id, &model, sol)?;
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
fn check_fig4_8(t: &Table) -> Result<(), FigureError> {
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
    let crossings = m
        .windows(2)
        .filter(|p| (p[0] - MT_49) * (p[1] - MT_49) < 0.0)
        .count();
    if crossings != 3 {
        return Err(fail(id, format!("m_t = 6.6 is met {crossings} times")));
    }
    Ok(())
}

fn fig4_9() -> Result<Table, FigureError> {
    let id = "fig4_9";
    let model = Model::new(&incline_scene(Some(MT_49), None)).map_err(err(id))?;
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
        ("m_t", MT_49.to_string()),
        ("phi", "13.5 deg".into()),
        ("alpha", "0".into()),
        ("theta", "pi/6 (sigma/d = 1)".into()),
        ("e = e_w", E.to_string()),
    ];
    for (k, sol) in flows.solutions.iter().enumerate() {
        verify(id, &model, sol)?;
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
        .flows_at(&model, MT_49)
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
fn check_fig4_9(t: &Table) -> Result<(), FigureError> {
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
        let model = Model::new(&incline_scene(None, Some(vals[0]))).map_err(err(id))?;
        let flows = model.solve().map_err(err(id))?;
        let best = flows
            .solutions
            .iter()
            .map(|s| s.scalars.m_t)
            .min_by(|a, b| (a - MT_49).abs().total_cmp(&(b - MT_49).abs()))
            .unwrap_or(f64::NAN);
        // w_top is read back at 6 significant digits; dm_t/dw_top ≤ 20 on this curve, so the
        // hold-up is recovered to 20·5e-6·w_top ≤ 1e-4.
        if !((best - MT_49).abs() <= 1e-4) {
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
