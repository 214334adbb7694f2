//! Figs. 6.1–6.3, 6.7, 6.14, 6.20, 6.21: the corrected (first-order, §6.4) profiles of the
//! solid fraction ν, the temperature w = √𝒯 and the mean velocity u against the height Y.
//!
//! Each curve is one quasi-steady state (`Model::unique_state`), its first-order correction
//! (`Model::first_order`: ν₀ + ν₁, w = √(𝒯₀ + 𝒯₁) at the integration's steps, up to the
//! corrected height L of (6.54)) and its corrected velocity (6.59) (`Model::corrected_velocity`,
//! on uniform heights up to the lowest L of its perturbed states). Figs 6.1 and 6.2 also show
//! the zeroth order: ν₀, w₀ from the state's dense output (exact at every height up to the
//! zeroth-order depth β) and u₁ (6.37) from `Model::velocity_profile`.
//!
//! Where `sieve-mono` finds no first-order solution (a typed `SieveError::FirstOrder`: the
//! corrected pressure does not vanish below the free surface, so far for the deep beds
//! m_t ≥ 8 and for α = 3 at m_t = 4), the curve is the zeroth order (ν₀, w₀ and u₁ on the
//! velocity profile's heights, to β), and the table's parameters name it.
//!
//! The table holds every series at its own heights, no interpolation: the rows are the union
//! of every curve's heights (ascending), and a column is finite only at its own curve's
//! heights (the corrected ν and w at the integration's steps, u at the velocity profile's),
//! NaN elsewhere (the plot draws each column through its finite points); ν₀ and w₀, being
//! dense, are given at every row up to β. The first finite row of a column is the mesh,
//! Y = 0, its last the column's top (L for a corrected ν or w). States are cached across
//! figures (the Δ = 1.1, α = 1, m_t = 4 isotropic state appears in Figs 6.1, 6.3 and 6.7).

use super::{DELTA, Ledger, ZERO_FLOOR, err, fail, isotropic, model, vibration};
use crate::figures::{Fidelity, FigureError, PlotSpec, Table};
use boundary::spec::StatisticalVibration;
use sieve_mono::{QuasiSteady, SieveError};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// The hold-up of every profile figure but 6.3.
const M_T: f64 = 4.0;
/// The first-order energy condition (6.56) to 1e-10 of |Q₀(0)|, at most 50 secant iterations
/// (4–6 suffice, `docs/parts/sieve-mono.md`).
const FIRST_TOL: f64 = 1e-10;
const FIRST_ITERATIONS: usize = 50;
/// Six digits: the profiles are integrated at rtol 1e-9 and the first-order problem solved to
/// 1e-10, while u comes from a Richardson difference whose error estimates are 1e-9–1e-7 of
/// ∂P/∂m_t ≈ 1 below the top tenth of the bed (`docs/parts/sieve-mono.md`).
const DIGITS: usize = 6;
/// The spacings of Figs 6.20, 6.21.
const UNEQUAL: (f64, f64) = (1.1, 1.2);

/// The number of heights of each velocity profile (the plot's resolution of u).
fn resolution(fidelity: Fidelity) -> usize {
    match fidelity {
        Fidelity::Full => 101,
        Fidelity::Quick => 26,
    }
}

/// One series on its own heights (ascending).
#[derive(Clone, Debug)]
struct Series {
    y: Vec<f64>,
    v: Vec<f64>,
}

impl Series {
    fn top(&self) -> f64 {
        self.y.last().copied().unwrap_or(f64::NAN)
    }
}

/// What a figure draws of one state.
#[derive(Clone, Debug)]
struct Curve {
    state: QuasiSteady,
    nu_m: f64,
    nu: Series,
    w: Series,
    u: Series,
    /// u₁ (6.37), computed when a figure shows the zeroth order or the first order fails.
    u0: Option<Series>,
    /// Whether the curve is first order (else `sieve-mono` found no first-order solution and
    /// the curve is the zeroth order).
    first: bool,
    /// The corrected height L (β for a zeroth-order curve).
    depth: f64,
    /// (ṁ − ṁ₀)/ṁ₀.
    correction: f64,
    iterations: usize,
}

type Key = [u64; 8];

fn cache() -> &'static Mutex<HashMap<Key, Curve>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Curve>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// One curve of a figure: spacings, vibration, hold-up and legend suffix.
#[derive(Clone, Copy)]
struct Case {
    spacings: (f64, f64),
    v: StatisticalVibration,
    m_t: f64,
}

/// What a figure computed: its curves and the cost.
struct Solved {
    curves: Vec<Curve>,
    /// First-order corrections solved (not cached), each with its sensitivity states; each
    /// corrected velocity adds four.
    first_orders: usize,
    velocities: usize,
}

fn solve_cases(
    id: &'static str,
    cases: &[Case],
    zeroth: bool,
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Solved, FigureError> {
    let n_u = resolution(fidelity);
    let mut out = Solved {
        curves: Vec::with_capacity(cases.len()),
        first_orders: 0,
        velocities: 0,
    };
    for c in cases {
        let key: Key = [
            c.spacings.0.to_bits(),
            c.spacings.1.to_bits(),
            c.v.alpha.to_bits(),
            c.v.vt2.to_bits(),
            c.v.vn2.to_bits(),
            c.v.vtau2.to_bits(),
            c.m_t.to_bits(),
            n_u as u64,
        ];
        let cached = cache().lock().ok().and_then(|m| m.get(&key).cloned());
        let m = model(id, c.spacings, c.v, c.m_t)?;
        let mut curve = match cached {
            Some(curve) => curve,
            None => {
                let s = m.unique_state().map_err(err(id))?;
                ledger.solves += 1;
                let nu_m = m.scene().material.nu_m;
                out.first_orders += 1;
                match m.first_order(&s, FIRST_TOL, FIRST_ITERATIONS) {
                    Ok(fo) => {
                        let cu = m.corrected_velocity(&s, &fo, n_u, FIRST_TOL).map_err(err(id))?;
                        out.velocities += 1;
                        let col = |k: usize| Series {
                            y: fo.profile.iter().map(|p| p[0]).collect(),
                            v: fo.profile.iter().map(|p| p[k]).collect(),
                        };
                        Curve {
                            nu_m,
                            nu: col(1),
                            w: col(2),
                            u: Series { y: cu.y, v: cu.u },
                            u0: None,
                            first: true,
                            depth: fo.depth,
                            correction: fo.correction,
                            iterations: fo.iterations,
                            state: s,
                        }
                    }
                    // The zeroth order where the first-order problem has no solution (module docs).
                    Err(SieveError::FirstOrder { .. }) => {
                        let vp = m.velocity_profile(&s, n_u).map_err(err(id))?;
                        let mut y = vp.y.clone();
                        if y.last().is_some_and(|t| *t < s.base.depth) {
                            y.push(s.base.depth);
                        }
                        let fields: Option<Vec<(f64, f64)>> = y.iter().map(|&h| s.at(h, nu_m)).collect();
                        let fields =
                            fields.ok_or_else(|| fail(id, "a zeroth-order profile off its bed".into()))?;
                        Curve {
                            nu_m,
                            nu: Series {
                                y: y.clone(),
                                v: fields.iter().map(|f| f.0).collect(),
                            },
                            w: Series {
                                y,
                                v: fields.iter().map(|f| f.1).collect(),
                            },
                            u: Series {
                                y: vp.y.clone(),
                                v: vp.u.clone(),
                            },
                            u0: Some(Series { y: vp.y, v: vp.u }),
                            first: false,
                            depth: s.base.depth,
                            correction: 0.0,
                            iterations: 0,
                            state: s,
                        }
                    }
                    Err(e) => return Err(err(id)(e)),
                }
            }
        };
        if zeroth && curve.u0.is_none() {
            let vp = m.velocity_profile(&curve.state, n_u).map_err(err(id))?;
            curve.u0 = Some(Series { y: vp.y, v: vp.u });
        }
        if let Ok(mut map) = cache().lock() {
            map.insert(key, curve.clone());
        }
        ledger.hydrostatics = ledger.hydrostatics.max(curve.state.hydrostatic_residual);
        ledger.energy = ledger.energy.max(curve.state.energy_balance_residual);
        out.curves.push(curve);
    }
    Ok(out)
}

/// The value of `s` at height `y` if `y` is one of its own heights, else NaN.
fn own(s: &Series, y: f64) -> f64 {
    s.y.iter().position(|h| *h == y).map_or(f64::NAN, |i| s.v[i])
}

/// The table of a profile figure: the columns of the module docs.
#[allow(clippy::too_many_arguments)]
fn profile_table(
    id: &'static str,
    title: &'static str,
    columns: &[&'static str],
    legends: &[&str],
    solved: &Solved,
    zeroth: bool,
    fidelity: Fidelity,
    mut parameters: Vec<(&'static str, String)>,
    ledger: &Ledger,
) -> Result<Table, FigureError> {
    let n_u = resolution(fidelity);
    let cs = &solved.curves;
    let n = cs.len();
    let want = 1 + n * if zeroth { 6 } else { 3 };
    if columns.len() != want || legends.len() != n {
        return Err(fail(id, format!("{} columns for {n} curves", columns.len())));
    }
    let mut ys: Vec<f64> = Vec::new();
    for c in cs {
        ys.extend(c.nu.y.iter().chain(&c.w.y).chain(&c.u.y));
        if zeroth {
            ys.extend(c.u0.iter().flat_map(|s| s.y.iter()));
        }
    }
    if !(ys.iter().all(|y| y.is_finite()) && cs.iter().all(|c| c.nu.top() > 0.0 && c.u.top() > 0.0)) {
        return Err(fail(id, "a profile without heights".into()));
    }
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let rows: Vec<Vec<f64>> = ys
        .into_iter()
        .map(|y| {
            let mut r = vec![y];
            r.extend(cs.iter().map(|c| own(&c.nu, y)));
            r.extend(cs.iter().map(|c| own(&c.w, y)));
            r.extend(cs.iter().map(|c| own(&c.u, y)));
            if zeroth {
                let z = |c: &Curve| {
                    if y <= c.state.base.depth {
                        c.state.at(y, c.nu_m)
                    } else {
                        None
                    }
                };
                r.extend(cs.iter().map(|c| z(c).map_or(f64::NAN, |p| p.0)));
                r.extend(cs.iter().map(|c| z(c).map_or(f64::NAN, |p| p.1)));
                r.extend(cs.iter().map(|c| c.u0.as_ref().map_or(f64::NAN, |s| own(s, y))));
            }
            r
        })
        .collect();
    let zeroth_only: Vec<&str> = cs
        .iter()
        .zip(legends)
        .filter(|(c, _)| !c.first)
        .map(|(_, l)| *l)
        .collect();
    // A zeroth-order curve has no L and no correction: "zeroth order" stands in their place.
    let fmt = |f: &dyn Fn(&Curve) -> f64, all: bool| {
        cs.iter()
            .zip(legends)
            .map(|(c, l)| {
                if all || c.first {
                    format!("{l}: {:.5}", f(c))
                } else {
                    format!("{l}: zeroth order")
                }
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    parameters.extend([
        ("corrected height L", fmt(&|c| c.depth, false)),
        ("zeroth-order depth beta", fmt(&|c| c.state.base.depth, true)),
        (
            "flow-rate correction (m_dot - m_dot_0)/m_dot_0",
            fmt(&|c| c.correction, false),
        ),
        (
            "heights",
            format!(
                "each series at its own: corrected nu, w at the first-order integration's steps, u at \
                 {n_u} uniform heights; NaN elsewhere"
            ),
        ),
        (
            "curves of zeroth order (sieve-mono: no first-order solution, the corrected pressure does \
             not vanish below the free surface)",
            if zeroth_only.is_empty() {
                "none".to_string()
            } else {
                zeroth_only.join("; ")
            },
        ),
        (
            "first-order corrections attempted",
            format!(
                "{} (secant iterations {}), corrected velocities {} (each four more corrected states); \
                 the rest cached from an earlier figure",
                solved.first_orders,
                cs.iter().map(|c| c.iterations).sum::<usize>(),
                solved.velocities
            ),
        ),
    ]);
    parameters.extend(ledger.parameters(id)?);
    let mut lines: Vec<(usize, String)> = legends
        .iter()
        .enumerate()
        .map(|(i, l)| (1 + i, (*l).to_string()))
        .collect();
    if zeroth {
        lines.extend(
            legends
                .iter()
                .enumerate()
                .map(|(i, l)| (1 + 3 * n + i, format!("{l} (zeroth order)"))),
        );
    }
    Ok(Table {
        id,
        title,
        equations: "(6.28)-(6.30) corrected; first order (6.43)-(6.58) corrected; u (6.37), (6.59) corrected",
        parameters,
        columns: columns.to_vec(),
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys: lines,
            x_label: "Y".into(),
            y_label: "nu".into(),
        }),
    })
}

// ---- reading a profile table back (the checks) ----

/// Column index of quantity `q` (0 ν, 1 w, 2 u, 3 ν₀, 4 w₀, 5 u₁) of curve `c` of `n`.
fn col(q: usize, n: usize, c: usize) -> usize {
    1 + q * n + c
}

/// The number of curves of a table with `per` quantities per curve, or a typed failure.
fn curves_in(id: &'static str, t: &Table, per: usize, n: usize) -> Result<(), FigureError> {
    if t.columns.len() != 1 + per * n || t.rows.len() < 2 || t.rows.iter().any(|r| r.len() != t.columns.len())
    {
        return Err(fail(
            id,
            format!(
                "{} columns, {} rows: not {n} profiles",
                t.columns.len(),
                t.rows.len()
            ),
        ));
    }
    Ok(())
}

/// The finite (Y, value) points of column `c`.
fn points(t: &Table, c: usize) -> Vec<(f64, f64)> {
    t.rows
        .iter()
        .filter(|r| r[c].is_finite())
        .map(|r| (r[0], r[c]))
        .collect()
}

/// The value at the mesh (Y = 0) and the top (the last finite Y) of column `c`.
fn mesh_and_top(id: &'static str, t: &Table, c: usize) -> Result<(f64, f64), FigureError> {
    let p = points(t, c);
    match (p.first(), p.last()) {
        (Some(&(0.0, v0)), Some(&(top, _))) => Ok((v0, top)),
        _ => Err(fail(
            id,
            format!("column {} does not start at the mesh", t.columns[c]),
        )),
    }
}

/// Fails unless `xs` is strictly monotone (rising if `rising`).
fn strictly(id: &'static str, what: &str, xs: &[f64], rising: bool) -> Result<(), FigureError> {
    super::monotone(id, what, xs, rising)
}

/// "The region near the sieve is the most thermalized and most dilute … the granular
/// temperature decreases monotonically from the bottom to the top … the solid fraction
/// increases from its value at the sieve to its maximum value somewhere within the flow after
/// which it decreases to its free surface value": on the corrected profile of every curve, w
/// falls strictly along the grid, ν rises strictly to an interior maximum and falls strictly
/// after it.
fn typical_shape(id: &'static str, t: &Table, n: usize) -> Result<(), FigureError> {
    for c in 0..n {
        let w: Vec<f64> = points(t, col(1, n, c)).iter().map(|p| p.1).collect();
        strictly(id, &format!("w of curve {c}"), &w, false)?;
        let nu: Vec<f64> = points(t, col(0, n, c)).iter().map(|p| p.1).collect();
        let k = nu
            .iter()
            .enumerate()
            .fold(0, |b, (i, v)| if *v > nu[b] { i } else { b });
        if k == 0 || k + 1 >= nu.len() {
            return Err(fail(
                id,
                format!("nu of curve {c} has its maximum at an end (row {k})"),
            ));
        }
        strictly(id, &format!("nu of curve {c} below its maximum"), &nu[..=k], true)?;
        strictly(id, &format!("nu of curve {c} above its maximum"), &nu[k..], false)?;
    }
    Ok(())
}

/// At the mesh ν falls, w rises, |u| rises and the corrected height L rises along the curves
/// `order` (indices into the table's curves): "more dilute, more thermalized, faster (and
/// deeper)".
fn hotter_along(
    id: &'static str,
    t: &Table,
    n: usize,
    order: &[usize],
    deeper: bool,
) -> Result<(), FigureError> {
    let mut nu = Vec::new();
    let mut w = Vec::new();
    let mut u = Vec::new();
    let mut l = Vec::new();
    for &c in order {
        let (v, top) = mesh_and_top(id, t, col(0, n, c))?;
        nu.push(v);
        l.push(top);
        w.push(mesh_and_top(id, t, col(1, n, c))?.0);
        u.push(mesh_and_top(id, t, col(2, n, c))?.0.abs());
    }
    strictly(id, &format!("nu at the mesh along curves {order:?}"), &nu, false)?;
    strictly(id, &format!("w at the mesh along curves {order:?}"), &w, true)?;
    strictly(id, &format!("|u| at the mesh along curves {order:?}"), &u, true)?;
    if deeper {
        strictly(id, &format!("L along curves {order:?}"), &l, true)?;
    }
    Ok(())
}

// ---- the figures ----

const FIG6_1_COLUMNS: [&str; 19] = [
    "Y",
    "nu_d1.05",
    "nu_d1.10",
    "nu_d1.15",
    "w_d1.05",
    "w_d1.10",
    "w_d1.15",
    "u_d1.05",
    "u_d1.10",
    "u_d1.15",
    "nu0_d1.05",
    "nu0_d1.10",
    "nu0_d1.15",
    "w0_d1.05",
    "w0_d1.10",
    "w0_d1.15",
    "u0_d1.05",
    "u0_d1.10",
    "u0_d1.15",
];
const FIG6_2_COLUMNS: [&str; 19] = [
    "Y",
    "nu_d1.20",
    "nu_d1.25",
    "nu_d1.30",
    "w_d1.20",
    "w_d1.25",
    "w_d1.30",
    "u_d1.20",
    "u_d1.25",
    "u_d1.30",
    "nu0_d1.20",
    "nu0_d1.25",
    "nu0_d1.30",
    "w0_d1.20",
    "w0_d1.25",
    "w0_d1.30",
    "u0_d1.20",
    "u0_d1.25",
    "u0_d1.30",
];
const FIG6_3_COLUMNS: [&str; 16] = [
    "Y", "nu_mt2", "nu_mt4", "nu_mt8", "nu_mt12", "nu_mt16", "w_mt2", "w_mt4", "w_mt8", "w_mt12", "w_mt16",
    "u_mt2", "u_mt4", "u_mt8", "u_mt12", "u_mt16",
];
const FIG6_7_COLUMNS: [&str; 10] = [
    "Y", "nu_a1", "nu_a2", "nu_a3", "w_a1", "w_a2", "w_a3", "u_a1", "u_a2", "u_a3",
];
const FIG6_14_COLUMNS: [&str; 13] = [
    "Y", "nu_vn0", "nu_vn1", "nu_vn2", "nu_vn3", "w_vn0", "w_vn1", "w_vn2", "w_vn3", "u_vn0", "u_vn1",
    "u_vn2", "u_vn3",
];
const FIG6_20_COLUMNS: [&str; 25] = [
    "Y", "nu_vt0", "nu_vt1", "nu_vt2", "nu_vt3", "nu_vtau0", "nu_vtau1", "nu_vtau2", "nu_vtau3", "w_vt0",
    "w_vt1", "w_vt2", "w_vt3", "w_vtau0", "w_vtau1", "w_vtau2", "w_vtau3", "u_vt0", "u_vt1", "u_vt2",
    "u_vt3", "u_vtau0", "u_vtau1", "u_vtau2", "u_vtau3",
];
const FIG6_21_COLUMNS: [&str; 13] = [
    "Y", "nu_vt0", "nu_vt1", "nu_vt2", "nu_vt3", "w_vt0", "w_vt1", "w_vt2", "w_vt3", "u_vt0", "u_vt1",
    "u_vt2", "u_vt3",
];

fn equal(d: f64, v: StatisticalVibration, m_t: f64) -> Case {
    Case {
        spacings: (d, d),
        v,
        m_t,
    }
}

fn unequal(v: StatisticalVibration) -> Case {
    Case {
        spacings: UNEQUAL,
        v,
        m_t: M_T,
    }
}

fn isotropic_parameters() -> Vec<(&'static str, String)> {
    vec![
        ("alpha", "1".into()),
        ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
        ("m_t", "4".into()),
        ("e = e_w", "0.9".into()),
    ]
}

fn spacing_figure(
    id: &'static str,
    title: &'static str,
    deltas: [f64; 3],
    columns: &[&'static str],
    legends: &[&str],
    fidelity: Fidelity,
) -> Result<Table, FigureError> {
    let mut ledger = Ledger::default();
    let cases: Vec<Case> = deltas.iter().map(|&d| equal(d, isotropic(1.0), M_T)).collect();
    let solved = solve_cases(id, &cases, true, fidelity, &mut ledger)?;
    profile_table(
        id,
        title,
        columns,
        legends,
        &solved,
        true,
        fidelity,
        isotropic_parameters(),
        &ledger,
    )
}

/// Fig 6.1: Δ = 1.05, 1.1, 1.15, zeroth order and corrected.
pub(super) fn fig6_1(fidelity: Fidelity) -> Result<Table, FigureError> {
    spacing_figure(
        "fig6_1",
        "Corrected and zeroth-order profiles for three spacings",
        [1.05, 1.1, 1.15],
        &FIG6_1_COLUMNS,
        &["Delta = 1.05", "Delta = 1.1", "Delta = 1.15"],
        fidelity,
    )
}

/// Fig 6.2: Δ = 1.2, 1.25, 1.3, zeroth order and corrected.
pub(super) fn fig6_2(fidelity: Fidelity) -> Result<Table, FigureError> {
    spacing_figure(
        "fig6_2",
        "Corrected and zeroth-order profiles for three larger spacings",
        [1.2, 1.25, 1.3],
        &FIG6_2_COLUMNS,
        &["Delta = 1.2", "Delta = 1.25", "Delta = 1.3"],
        fidelity,
    )
}

/// Figs 6.1, 6.2: the typical shape ([`typical_shape`]); "whereas the zeroth order solutions
/// are of infinite height, the solution procedure for the corrected solutions determines a
/// finite height L": L < β for each Δ; the corrections grow with Δ: the relative difference of
/// the corrected and the zeroth-order w at the mesh rises with Δ, as does |u| at the mesh ("the
/// flow rates and therefore the velocities … increase significantly as the spacing increases").
fn check_spacing(id: &'static str, t: &Table) -> Result<(), FigureError> {
    let n = 3;
    curves_in(id, t, 6, n)?;
    typical_shape(id, t, n)?;
    let mut dw = Vec::new();
    for c in 0..n {
        let (w, l) = mesh_and_top(id, t, col(1, n, c))?;
        let (w0, beta) = mesh_and_top(id, t, col(4, n, c))?;
        if !(l < beta) {
            return Err(fail(
                id,
                format!("curve {c}: corrected height {l} not below beta = {beta}"),
            ));
        }
        dw.push((w - w0).abs() / w0);
    }
    strictly(id, "the correction of w at the mesh along Delta", &dw, true)?;
    hotter_along(id, t, n, &[0, 1, 2], false)
}

/// Fig 6.1's check ([`check_spacing`]).
pub(super) fn check_fig6_1(t: &Table) -> Result<(), FigureError> {
    check_spacing("fig6_1", t)
}

/// Fig 6.2's check ([`check_spacing`]).
pub(super) fn check_fig6_2(t: &Table) -> Result<(), FigureError> {
    check_spacing("fig6_2", t)
}

/// The hold-ups of Fig 6.3.
const FIG6_3_HOLDUPS: [f64; 5] = [2.0, 4.0, 8.0, 12.0, 16.0];

/// Fig 6.3: m_t = 2, 4, 8, 12, 16 at Δ = 1.1 (corrected).
pub(super) fn fig6_3(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_3";
    let mut ledger = Ledger::default();
    let cases: Vec<Case> = FIG6_3_HOLDUPS
        .iter()
        .map(|&m| equal(DELTA, isotropic(1.0), m))
        .collect();
    let solved = solve_cases(id, &cases, false, fidelity, &mut ledger)?;
    let spread = |c: usize| {
        let s = band_spread(&solved.curves[c].u);
        format!("{s:.3e}")
    };
    profile_table(
        id,
        "Corrected profiles for five hold-ups",
        &FIG6_3_COLUMNS,
        &["m_t = 2", "m_t = 4", "m_t = 8", "m_t = 12", "m_t = 16"],
        &solved,
        false,
        fidelity,
        vec![
            ("alpha", "1".into()),
            ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
            ("Delta", DELTA.to_string()),
            ("e = e_w", "0.9".into()),
            (
                "spread of u over 0.4-0.9 of its height, (max - min)/|mean|: m_t = 2, 16",
                format!("{}, {}", spread(0), spread(4)),
            ),
        ],
        &ledger,
    )
}

/// (max − min)/|mean| of the series' values on heights in [0.4, 0.9] of its top.
fn band_spread(s: &Series) -> f64 {
    let top = s.top();
    let vs: Vec<f64> =
        s.y.iter()
            .zip(&s.v)
            .filter(|(y, _)| **y >= 0.4 * top && **y <= 0.9 * top)
            .map(|p| *p.1)
            .collect();
    if vs.is_empty() {
        return f64::NAN;
    }
    let (lo, hi) = vs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(*v), b.max(*v))
    });
    let mean = vs.iter().sum::<f64>() / vs.len() as f64;
    (hi - lo) / mean.abs()
}

/// A uniform solid-like region moves at one speed: u varies by less than 1 % over the band
/// (the zeroth-order u₁ of m_t = 16 is uniform there to 0.01 %, `docs/parts/sieve-mono.md`);
/// a thermalized bed with no solid region by more than 10 % (an order of magnitude apart).
const UNIFORM: f64 = 0.01;
const NONUNIFORM: f64 = 0.1;

/// "At relatively high values of mass hold-up … only a small region near the sieve is
/// thermalized. The upper regions are unthermalized and move downward as a uniform
/// closed-packed solid. At relatively low values … they are thermalized (and relatively
/// dilute) throughout … the mean velocity is non-uniform": over 0.4–0.9 of the height of the
/// velocity profile, u of m_t = 16 is uniform to [`UNIFORM`] and downward, u of m_t = 2 varies
/// by more than [`NONUNIFORM`]; ν at the mesh rises with m_t (the dilute sieve region of the
/// shallow bed). Not asserted: the height does not grow with m_t from 2 to 4 (the hot m_t = 2
/// bed expands, L = 9.45 against 9.09 at m_t = 4; from 8 on β grows).
pub(super) fn check_fig6_3(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_3";
    let n = FIG6_3_HOLDUPS.len();
    curves_in(id, t, 3, n)?;
    let series = |c: usize| {
        let p = points(t, col(2, n, c));
        Series {
            y: p.iter().map(|q| q.0).collect(),
            v: p.iter().map(|q| q.1).collect(),
        }
    };
    let (deep, shallow) = (series(n - 1), series(0));
    let (sd, ss) = (band_spread(&deep), band_spread(&shallow));
    if !(sd <= UNIFORM && deep.v.iter().all(|u| *u < 0.0) && ss > NONUNIFORM) {
        return Err(fail(
            id,
            format!("u over 0.4-0.9 of the height varies by {sd} at m_t = 16 and {ss} at m_t = 2"),
        ));
    }
    let mut nu = Vec::new();
    for c in 0..n {
        nu.push(mesh_and_top(id, t, col(0, n, c))?.0);
    }
    strictly(id, "nu at the mesh along m_t", &nu, true)
}

/// Fig 6.7: α = 1, 2, 3 at m_t = 4, Δ = 1.1 (corrected).
pub(super) fn fig6_7(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_7";
    let mut ledger = Ledger::default();
    let cases: Vec<Case> = [1.0, 2.0, 3.0]
        .iter()
        .map(|&a| equal(DELTA, isotropic(a), M_T))
        .collect();
    let solved = solve_cases(id, &cases, false, fidelity, &mut ledger)?;
    profile_table(
        id,
        "Corrected profiles for three vibration intensities",
        &FIG6_7_COLUMNS,
        &["alpha = 1", "alpha = 2", "alpha = 3"],
        &solved,
        false,
        fidelity,
        vec![
            ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
            ("m_t", "4".into()),
            ("Delta", format!("{DELTA} (the caption; the text says 1 once)")),
            ("e = e_w", "0.9".into()),
        ],
        &ledger,
    )
}

/// "Increasing the total vibrational energy α makes the flows more thermalized, more dilute,
/// and faster": [`hotter_along`] α = 1, 2, 3 (α = 3 is zeroth order, module docs: its
/// differences from α = 2 are tens of percent, its first-order correction would be ~0.5 %).
pub(super) fn check_fig6_7(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_7";
    curves_in(id, t, 3, 3)?;
    hotter_along(id, t, 3, &[0, 1, 2], false)
}

/// Fig 6.14: V_n² = 0, 1, 2, 3 (V_τ² = 0, V_t² = 3 − V_n²) at α = 1, m_t = 4, Δ = 1.1.
pub(super) fn fig6_14(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_14";
    let mut ledger = Ledger::default();
    let cases: Vec<Case> = [0.0, 1.0, 2.0, 3.0]
        .iter()
        .map(|&v| equal(DELTA, super::normal_fraction(1.0, v), M_T))
        .collect();
    let solved = solve_cases(id, &cases, false, fidelity, &mut ledger)?;
    profile_table(
        id,
        "Corrected profiles for four degrees of normal vibration",
        &FIG6_14_COLUMNS,
        &["V_n^2 = 0", "V_n^2 = 1", "V_n^2 = 2", "V_n^2 = 3"],
        &solved,
        false,
        fidelity,
        vec![
            ("alpha", "1".into()),
            ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
            ("m_t", "4".into()),
            ("Delta", DELTA.to_string()),
            ("e = e_w", "0.9".into()),
        ],
        &ledger,
    )
}

/// "As the vibrational energy evolves from purely tangential (V_n² = 0) to purely normal
/// (V_n² = 3), the flow becomes more dilute, more thermalized, and faster": [`hotter_along`]
/// V_n² = 0, 1, 2, 3.
pub(super) fn check_fig6_14(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_14";
    curves_in(id, t, 3, 4)?;
    hotter_along(id, t, 4, &[0, 1, 2, 3], false)
}

fn unequal_parameters() -> Vec<(&'static str, String)> {
    vec![
        ("Delta_t, Delta_tau", format!("{}, {}", UNEQUAL.0, UNEQUAL.1)),
        ("alpha", "1".into()),
        ("m_t", "4".into()),
        ("e = e_w", "0.9".into()),
    ]
}

/// Fig 6.20: V_t² = 0..3 with V_τ² = 0, then V_τ² = 0..3 with V_t² = 0 (V_n² the rest of 3),
/// at Δ_t = 1.1, Δ_τ = 1.2.
pub(super) fn fig6_20(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_20";
    let mut ledger = Ledger::default();
    let mut cases: Vec<Case> = (0..4)
        .map(|k| unequal(vibration(1.0, k as f64, 3.0 - k as f64, 0.0)))
        .collect();
    cases.extend((0..4).map(|k| unequal(vibration(1.0, 0.0, 3.0 - k as f64, k as f64))));
    let solved = solve_cases(id, &cases, false, fidelity, &mut ledger)?;
    let mut p = unequal_parameters();
    p.push((
        "V_t^2 = V_tau^2 = 0",
        "one scene (purely normal vibration): its two curves are one computation".into(),
    ));
    profile_table(
        id,
        "Corrected profiles for tangential vibration along t and along tau",
        &FIG6_20_COLUMNS,
        &[
            "V_t^2 = 0",
            "V_t^2 = 1",
            "V_t^2 = 2",
            "V_t^2 = 3",
            "V_tau^2 = 0",
            "V_tau^2 = 1",
            "V_tau^2 = 2",
            "V_tau^2 = 3",
        ],
        &solved,
        false,
        fidelity,
        p,
        &ledger,
    )
}

/// "The flows for tangential vibrations V_t² = 1, 2, 3 in the t-direction are more thermalized,
/// more dilute, faster, and deeper than the corresponding flows for V_τ² = 1, 2, 3 … when
/// V_τ² = V_t² = 0 … the flows in both cases are identical … when the vibrational energy evolves
/// from purely tangential to purely normal, the flow becomes deeper, more dilute, more
/// thermalized, and faster": [`hotter_along`] (τ-curve k, t-curve k) for k = 1, 2, 3 and along
/// V_n² = 0..3 in each set; the two k = 0 columns equal.
pub(super) fn check_fig6_20(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_20";
    let n = 8;
    curves_in(id, t, 3, n)?;
    for k in 1..4 {
        hotter_along(id, t, n, &[4 + k, k], true)?;
    }
    hotter_along(id, t, n, &[3, 2, 1, 0], true)?;
    hotter_along(id, t, n, &[7, 6, 5, 4], true)?;
    for q in 0..3 {
        let (a, b) = (points(t, col(q, n, 0)), points(t, col(q, n, 4)));
        if a != b {
            return Err(fail(
                id,
                format!("the V_t^2 = V_tau^2 = 0 curves differ in quantity {q}"),
            ));
        }
    }
    Ok(())
}

/// Fig 6.21: V_n² = 0, V_t² = 0, 1, 2, 3 (V_τ² = 3 − V_t²) at Δ_t = 1.1, Δ_τ = 1.2.
pub(super) fn fig6_21(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_21";
    let mut ledger = Ledger::default();
    let cases: Vec<Case> = (0..4)
        .map(|k| unequal(vibration(1.0, k as f64, 0.0, 3.0 - k as f64)))
        .collect();
    let solved = solve_cases(id, &cases, false, fidelity, &mut ledger)?;
    let mut p = unequal_parameters();
    p.push(("V_n^2", "0 (V_tau^2 = 3 - V_t^2)".into()));
    profile_table(
        id,
        "Corrected profiles for tangential vibration turned from tau to t",
        &FIG6_21_COLUMNS,
        &["V_t^2 = 0", "V_t^2 = 1", "V_t^2 = 2", "V_t^2 = 3"],
        &solved,
        false,
        fidelity,
        p,
        &ledger,
    )
}

/// "As the energy of vibration is converted from the t-direction to the τ-direction, the flows
/// become less thermalized, less dilute, slower, and more shallow": [`hotter_along`]
/// V_t² = 1, 2, 3, and V_t² = 3 against V_t² = 0. Not reproduced from V_t² = 0 to 1: mixing
/// the two directions first cools the bed slightly (w(0) = 1.059 at V_t² = 0, 1.032 at 1), a
/// reversal recorded in the caption, not asserted away.
pub(super) fn check_fig6_21(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_21";
    curves_in(id, t, 3, 4)?;
    hotter_along(id, t, 4, &[1, 2, 3], true)?;
    hotter_along(id, t, 4, &[0, 3], true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A series is read at its own heights only: exact there, NaN between them.
    #[test]
    fn a_series_is_read_at_its_own_heights() {
        let s = Series {
            y: vec![0.0, 0.5, 1.0],
            v: vec![3.0, 2.0, 1.0],
        };
        assert_eq!((own(&s, 0.5), s.top()), (2.0, 1.0));
        assert!(own(&s, 0.25).is_nan() && own(&s, 1.5).is_nan());
    }

    /// Fig 6.1's check fails when the Δ = 1.05 and 1.15 curves are swapped (the corrections
    /// and the velocities would fall with Δ).
    #[test]
    fn the_spacing_check_fails_when_the_spacings_are_swapped() {
        let mut t = fig6_1(Fidelity::Quick).unwrap();
        assert!(check_fig6_1(&t).is_ok());
        for r in &mut t.rows {
            for q in 0..6 {
                r.swap(col(q, 3, 0), col(q, 3, 2));
            }
        }
        assert!(check_fig6_1(&t).is_err());
    }

    /// Fig 6.7's check fails when α = 1 and α = 3 are swapped (the flow would cool with α).
    #[test]
    fn a_profile_check_fails_on_a_table_that_contradicts_the_text() {
        let mut t = fig6_7(Fidelity::Quick).unwrap();
        assert!(check_fig6_7(&t).is_ok());
        for r in &mut t.rows {
            for q in 0..3 {
                r.swap(col(q, 3, 0), col(q, 3, 2));
            }
        }
        assert!(check_fig6_7(&t).is_err());
    }
}
