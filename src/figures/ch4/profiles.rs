//! Figs. 4.11, 4.13, 4.17: the profiles u, w, ν against the height Y of flows on vibrating
//! bumpy inclines (§4.5) for five vibrational energies α, four degrees of normal vibration V_n²
//! and five inclinations φ of the uphill scene (ζ = 180°), on a common Y grid up to the highest
//! free surface.

use super::{
    DIGITS, E, EQUATIONS, M_T, PHI_BASE, ZERO_FLOOR, follow, uphill_parameters, uphill_scene, vibrating,
};
use crate::figures::{FigureError, PlotSpec, Table, format_sig};
use incline::{Scene, catalogue};
use std::f64::consts::PI;

/// Points of the profile grid (Y from 0 to the largest β of the curves).
const PROFILE_POINTS: usize = 121;
/// The hold-up of Figs. 4.16, 4.17.
const M_T_UPHILL: f64 = catalogue::UPHILL_M_T;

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
                format_sig(s.beta, DIGITS, ZERO_FLOOR),
                format_sig(s.m_dot, DIGITS, ZERO_FLOOR),
                format_sig(s.w_top, DIGITS, ZERO_FLOOR),
                format_sig(s.slip, DIGITS, ZERO_FLOOR),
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
        .map(|&a| vibrating(PI / 6.0, a, 3.0, PHI_BASE))
        .collect()
}

fn fig4_13_scenes() -> Vec<Scene> {
    VN2_PROFILES
        .iter()
        .map(|&v| vibrating(PI / 6.0, 1.0, v, PHI_BASE))
        .collect()
}

fn fig4_17_scenes() -> Vec<Scene> {
    PHI_PROFILES.iter().map(|&p| uphill_scene(p)).collect()
}

pub(super) fn fig4_11() -> Result<Table, FigureError> {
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

pub(super) fn fig4_13() -> Result<Table, FigureError> {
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

pub(super) fn fig4_17() -> Result<Table, FigureError> {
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
    check_windows(id, sc, labels, |a, b| {
        if deeper_faster && (b.beta <= a.beta || b.u_mean <= a.u_mean) {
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
        }
    })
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
    check_windows(id, stats, labels, |a, b| {
        if deeper && b.half_height <= a.half_height {
            Some("deeper (half-mass height)".to_string())
        } else if b.u_base <= a.u_base || b.u_top <= a.u_top {
            Some("faster (u at the base and at the top of the grid)".to_string())
        } else if b.w_base <= a.w_base {
            Some("more thermalized (w at the base)".to_string())
        } else if b.nu_base >= a.nu_base {
            Some("more dilute (nu at the base)".to_string())
        } else {
            None
        }
    })
}

/// The first pair of neighbouring curves (k, k + 1) for which `bad` names a trend that does not
/// hold, as the figure's check failure; Ok when every pair follows the trend.
fn check_windows<T>(
    id: &'static str,
    items: &[T],
    labels: &[&str],
    bad: impl Fn(&T, &T) -> Option<String>,
) -> Result<(), FigureError> {
    for (k, w) in items.windows(2).enumerate() {
        if let Some(what) = bad(&w[0], &w[1]) {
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
pub(super) fn check_fig4_11(t: &Table) -> Result<(), FigureError> {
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
pub(super) fn check_fig4_13(t: &Table) -> Result<(), FigureError> {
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
pub(super) fn check_fig4_17(t: &Table) -> Result<(), FigureError> {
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
