//! Foundation figures: reference tables of the cap functions and transfer rates, and the
//! bumpy-wall energy supply and dissipation against bumpiness.

use super::{Compute, Figure, FigureError, PlotSpec, Table};
use boundary::FlowState;
use boundary::bumpy::BumpyBoundary;
use boundary::reference;
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::vibration::{Vibration, VibrationStats};
use geometry::sieve::SieveMesh;
use geometry::{BumpyWall, Cap};
use std::f64::consts::PI;

pub(super) fn figures() -> Vec<Figure> {
    vec![
        Figure {
            id: "cap_functions",
            group: "foundation",
            caption: "Cap functions I, J, K, H, X, Y (eqs. (3.20)-(3.22), (3.27), (3.28), (3.32) corrected) \
                  and the coefficients of the tensor T (3.25), on a grid of R and theta.",
            compute: Compute::Single(cap_functions),
            check: check_cap_functions,
        },
        Figure {
            id: "bumpy_fd_vs_theta",
            group: "foundation",
            caption: "Bumpy wall: energy supply F (3.30) and dissipation D (3.31) against the bumpiness theta \
                  for normal (V_n^2 = 3), tangential (V_t^2 = 3) and isotropic vibration; alpha = 1, \
                  w^2 = 1, nu = 0.3, lambda = 1, e_w = 0.9, no slip. Per unit rho_p (sigma g)^{3/2}.",
            compute: Compute::Single(bumpy_fd_vs_theta),
            check: check_bumpy_fd_vs_theta,
        },
        Figure {
            id: "sieve_rates",
            group: "foundation",
            caption: "Sieve transfer rates of one species (sigma = 1, e = 0.9, lambda = 1, nu = 0.3, T = 1, at rest) \
                  for a mesh it can pass, one it cannot (S_tau < sigma < S_t) and one finer than it in both \
                  directions, under no, isotropic, vertical and anisotropic vibration. Eqs. (5.20), (5.27), \
                  (5.30)-(5.39), (5.44), (5.49)-(5.51) as corrected, normalised by the defining integral (5.18).",
            compute: Compute::Single(sieve_rates),
            check: check_sieve_rates,
        },
    ]
}

const CAP_R: [f64; 12] = [
    -0.999, -0.9, -0.5, -1e-3, -1e-9, 0.0, 1e-9, 1e-3, 0.5, 2.0, 10.0, 1e3,
];
const CAP_THETA: [f64; 5] = [1e-3, PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0];

fn cap_functions() -> Result<Table, FigureError> {
    let id = "cap_functions";
    let mut rows = Vec::new();
    for &theta in &CAP_THETA {
        let cap = Cap::new(theta).map_err(|e| FigureError::compute(id, e))?;
        for &r in &CAP_R {
            let f = cap.functions(r).map_err(|e| FigureError::compute(id, e))?;
            rows.push(vec![r, theta, f.i, f.j, f.k, f.h, f.x, f.y, f.t_tan, f.t_norm]);
        }
    }
    Ok(Table {
        id,
        title: "Cap functions of the bumpy wall",
        equations: "(3.20)-(3.22), (3.25), (3.27), (3.28), (3.32) corrected; see docs/errata.md",
        parameters: vec![("method", "geometry::Cap::functions (automatic method)".into())],
        columns: vec!["R", "theta", "I", "J", "K", "H", "X", "Y", "T_tan", "T_norm"],
        rows,
        // The functions are accurate to 1e-12 relative (tested against an mpmath table), so ten
        // significant digits are stable across platforms.
        significant_digits: 10,
        zero_floor: 1e-280,
        plot: None,
    })
}

/// Each tabulated value agrees with the adaptive quadrature of its defining Q-integral, and
/// I is continuous across R = 0.
fn check_cap_functions(t: &Table) -> Result<(), FigureError> {
    let id = "cap_functions";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    for row in &t.rows {
        let (r, theta) = (row[0], row[1]);
        let cap = Cap::new(theta).map_err(|e| FigureError::compute(id, e))?;
        let q = cap
            .functions_by_quadrature(r, 1e-13)
            .map_err(|e| FigureError::compute(id, e))?;
        let pairs = [
            ("I", row[2], q.i, q.i.abs()),
            ("J", row[3], q.j, q.j.abs()),
            ("K", row[4], q.k, q.k_scale),
            ("H", row[5], q.h, q.h_scale),
            ("X", row[6], q.x, q.x.abs()),
            ("Y", row[7], q.y, q.y.abs()),
            ("T_tan", row[8], q.t_tan, q.t_tan.abs()),
            ("T_norm", row[9], q.t_norm, q.t_norm.abs()),
        ];
        for (name, v, reference, scale) in pairs {
            // Quadrature tolerance 1e-13 times a safety factor of 100.
            if (v - reference).abs() > 1e-11 * scale {
                return Err(fail(format!(
                    "{name}(R = {r}, theta = {theta}) = {v} but its defining integral gives {reference}"
                )));
            }
        }
        let (below, above) = (
            cap.functions(-1e-15).map_err(|e| FigureError::compute(id, e))?,
            cap.functions(1e-15).map_err(|e| FigureError::compute(id, e))?,
        );
        if (below.i - above.i).abs() > 1e-13 * above.i {
            return Err(fail(format!(
                "I jumps across R = 0 at theta = {theta}: {} vs {}",
                below.i, above.i
            )));
        }
    }
    Ok(())
}

const FD_E_W: f64 = 0.9;
const FD_NU: f64 = 0.3;

fn vibration_cases() -> Result<[(&'static str, Vibration); 3], boundary::BoundaryError> {
    Ok([
        (
            "normal",
            Vibration::from_statistics(VibrationStats::diagonal(1.0, 0.0, 3.0, 0.0))?,
        ),
        (
            "tangential",
            Vibration::from_statistics(VibrationStats::diagonal(1.0, 3.0, 0.0, 0.0))?,
        ),
        ("isotropic", Vibration::isotropic(1.0)?),
    ])
}

fn fd_at(theta: f64, vib: Vibration) -> Result<(f64, f64), boundary::BoundaryError> {
    let wall = BumpyWall::from_theta(theta)?;
    let b = BumpyBoundary::new(wall, FD_E_W, vib)?;
    let r = b.rates(&FlowState::at_rest(FD_NU, 1.0), 1.0)?;
    Ok((r.f, r.d))
}

fn bumpy_fd_vs_theta() -> Result<Table, FigureError> {
    let id = "bumpy_fd_vs_theta";
    let cases = vibration_cases().map_err(|e| FigureError::compute(id, e))?;
    let n = 40;
    let mut rows = Vec::new();
    for i in 0..n {
        let theta = 0.02 + (PI / 2.0 - 0.02) * i as f64 / (n - 1) as f64;
        let mut row = vec![theta];
        for (_, vib) in &cases {
            let (f, d) = fd_at(theta, *vib).map_err(|e| FigureError::compute(id, e))?;
            row.push(f);
            row.push(d);
        }
        rows.push(row);
    }
    Ok(Table {
        id,
        title: "Bumpy wall: energy supply F and dissipation D against bumpiness",
        equations: "(3.30), (3.31) with (3.32) corrected; default xi-rule",
        parameters: vec![
            ("alpha", "1".into()),
            ("w^2", "1".into()),
            ("nu", FD_NU.to_string()),
            ("lambda", "1".into()),
            ("e_w", FD_E_W.to_string()),
            ("slip", "0".into()),
        ],
        columns: vec![
            "theta",
            "F_normal",
            "D_normal",
            "F_tangential",
            "D_tangential",
            "F_isotropic",
            "D_isotropic",
        ],
        rows,
        // The default xi-rule is accurate to ~1e-10 relative, so 8 digits are stable.
        significant_digits: 8,
        zero_floor: 1e-250,
        plot: Some(PlotSpec {
            x: 0,
            ys: vec![
                (1, "F, normal".into()),
                (2, "D, normal".into()),
                (3, "F, tangential".into()),
                (4, "D, tangential".into()),
                (5, "F, isotropic".into()),
                (6, "D, isotropic".into()),
            ],
            x_label: "bumpiness theta (rad)".into(),
            y_label: "F, D / rho_p (sigma g)^(3/2)".into(),
        }),
    })
}

/// Physics of the F, D figure, from the defining integral (3.9) directly:
/// * isotropic B: k·𝓑·k is constant over the cap, so F and D ∝ ∫dk/sin²θ = 2π/(1 + cos θ);
/// * θ → 0 (flat wall, k = N): with s = g·N ~ N(0, σ²), σ² = T + V₂², E[s³; s>0] = σ³√(2/π) and
///   E[Ψ_N | s] = V₂² s/σ², so F → (1+e_w)νλ V₂² σ √(2/π) and D → (1−e_w²)νλ σ³/√(2π);
///   tangential vibration (V₂ = 0) supplies nothing on a flat wall;
/// * θ = π/2 (full hemisphere): the integrands depend on (k·e)² only, for e = N or t, and a
///   hemisphere about N averages (k·t)² as the sphere does, so normal and tangential vibration
///   of equal energy give the same F and D;
/// * F ≥ 0 and D > 0 everywhere (k·B·k ≥ 0).
fn check_bumpy_fd_vs_theta(t: &Table) -> Result<(), FigureError> {
    let id = "bumpy_fd_vs_theta";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    for row in &t.rows {
        if row[1..].iter().step_by(2).any(|f| *f < 0.0) || row[2..].iter().step_by(2).any(|d| *d <= 0.0) {
            return Err(fail(format!(
                "negative F or non-positive D at theta = {}",
                row[0]
            )));
        }
    }
    let (f0, d0) = (
        t.rows[0][5] * (1.0 + t.rows[0][0].cos()),
        t.rows[0][6] * (1.0 + t.rows[0][0].cos()),
    );
    for row in &t.rows {
        let c = 1.0 + row[0].cos();
        // Rule: closed forms are exact here; allow 1e-12 relative for round-off.
        if (row[5] * c - f0).abs() > 1e-12 * f0 || (row[6] * c - d0).abs() > 1e-12 * d0 {
            return Err(fail(format!(
                "isotropic F, D not proportional to 1/(1 + cos theta) at theta = {}",
                row[0]
            )));
        }
    }
    let last = &t.rows[t.rows.len() - 1];
    if (last[1] - last[3]).abs() > 1e-9 * last[1] || (last[2] - last[4]).abs() > 1e-9 * last[2] {
        return Err(fail(format!(
            "at theta = pi/2 normal and tangential differ: F {} vs {}, D {} vs {}",
            last[1], last[3], last[2], last[4]
        )));
    }
    let cases = vibration_cases().map_err(|e| FigureError::compute(id, e))?;
    let theta = 1e-4;
    let sigma2: f64 = 1.0 + 3.0;
    let (f_n, d_n) = fd_at(theta, cases[0].1).map_err(|e| FigureError::compute(id, e))?;
    let (f_t, _) = fd_at(theta, cases[1].1).map_err(|e| FigureError::compute(id, e))?;
    let f_flat = (1.0 + FD_E_W) * FD_NU * 3.0 * sigma2.sqrt() * (2.0 / PI).sqrt();
    let d_flat = (1.0 - FD_E_W * FD_E_W) * FD_NU * sigma2.powf(1.5) / (2.0 * PI).sqrt();
    // The cap corrections are O(θ²) = 1e-8: tolerance 1e-7 relative.
    if (f_n - f_flat).abs() > 1e-7 * f_flat || (d_n - d_flat).abs() > 1e-7 * d_flat {
        return Err(fail(format!(
            "flat-wall limit: F = {f_n} (expected {f_flat}), D = {d_n} (expected {d_flat})"
        )));
    }
    if f_t > 1e-7 * f_n {
        return Err(fail(format!(
            "tangential vibration supplies F = {f_t} on a nearly flat wall"
        )));
    }
    Ok(())
}

const SIEVE_MESHES: [(f64, f64); 3] = [(1.7, 1.25), (1.4, 0.8), (0.8, 0.6)];
const SIEVE_VIBS: [(f64, [f64; 3]); 4] = [
    (0.0, [1.0, 1.0, 1.0]),
    (1.0, [1.0, 1.0, 1.0]),
    (1.0, [0.0, 3.0, 0.0]),
    (1.0, [1.8, 0.8, 0.4]),
];

fn sieve_row(s_t: f64, s_tau: f64, alpha: f64, v2: [f64; 3]) -> Result<Vec<f64>, boundary::BoundaryError> {
    let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, v2[0], v2[1], v2[2]))?;
    let mesh = SieveMesh::new(s_t, s_tau)?;
    let sb = SieveBoundary::new(mesh, &[SieveSpecies::new(1.0, 0.9)?], vib, DEFAULT_RULE)?;
    let r = sb.evaluate(0, &FlowState::at_rest(0.3, 1.0), 1.0)?;
    Ok(vec![
        s_t,
        s_tau,
        alpha,
        v2[0],
        v2[1],
        v2[2],
        r.mass_flux,
        r.momentum_transport[1],
        r.momentum_collisional[1],
        r.energy_transport,
        r.energy_supply,
        r.dissipation,
    ])
}

fn sieve_rates() -> Result<Table, FigureError> {
    let id = "sieve_rates";
    let mut rows = Vec::new();
    for (s_t, s_tau) in SIEVE_MESHES {
        for (alpha, v2) in SIEVE_VIBS {
            rows.push(sieve_row(s_t, s_tau, alpha, v2).map_err(|e| FigureError::compute(id, e))?);
        }
    }
    Ok(Table {
        id,
        title: "Sieve transfer rates of one species at rest",
        equations: "(5.20), (5.27), (5.30)-(5.39), (5.44), (5.49)-(5.51) corrected; see docs/errata.md",
        parameters: vec![
            ("sigma", "1".into()),
            ("e", "0.9".into()),
            ("lambda", "1".into()),
            ("nu", "0.3".into()),
            ("T", "1".into()),
            ("phi-rule", "Gauss-Legendre n = 16".into()),
        ],
        columns: vec![
            "S_t", "S_tau", "alpha", "V_t^2", "V_n^2", "V_tau^2", "mdot", "MT_N", "MC_N", "ET", "F", "D",
        ],
        rows,
        // GL16 on the phi-integrals is accurate to ~1e-11 here (docs/verification.md): 8 digits.
        significant_digits: 8,
        zero_floor: 1e-250,
        plot: None,
    })
}

/// Each row against the defining integrals (5.19), (5.24), (5.28), (5.42), (5.45), (5.46) by brute
/// force (direct geometric accessibility test, exact velocity integrals); a species that cannot
/// pass carries nothing through; no vibration supplies no energy; swapping S_t and S_τ together
/// with V_t² and V_τ² changes no scalar rate.
fn check_sieve_rates(t: &Table) -> Result<(), FigureError> {
    let id = "sieve_rates";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    for row in &t.rows {
        let (s_t, s_tau, alpha) = (row[0], row[1], row[2]);
        let a2 = alpha * alpha;
        let case = reference::sieve::Case {
            name: format!("S = ({s_t}, {s_tau})"),
            s_t,
            s_tau,
            sigma: 1.0,
            e: 0.9,
            lambda: 1.0,
            flow: FlowState::at_rest(0.3, 1.0),
            b: [
                [a2 * row[3], 0.0, 0.0],
                [0.0, a2 * row[4], 0.0],
                [0.0, 0.0, a2 * row[5]],
            ],
        };
        let rows = reference::sieve::compare(&case, DEFAULT_RULE).map_err(|e| FigureError::compute(id, e))?;
        for r in rows {
            // At rest with diagonal B the closed forms are exact up to the phi-rule (~1e-11);
            // the reference integrates to 1e-10: allow 1e-8.
            if r.rel_dev > 1e-8 {
                return Err(fail(format!(
                    "{}: {} closed {} vs integral {}",
                    case.name, r.rate, r.closed, r.reference
                )));
            }
        }
        let can_pass = s_t > 1.0 && s_tau > 1.0;
        if !can_pass && (row[6] != 0.0 || row[7] != 0.0 || row[9] != 0.0) {
            return Err(fail(format!(
                "{}: a species that cannot pass carries mass or energy",
                case.name
            )));
        }
        if alpha == 0.0 && row[10] != 0.0 {
            return Err(fail(format!("{}: F = {} without vibration", case.name, row[10])));
        }
        let swapped = sieve_row(s_tau, s_t, alpha, [row[5], row[4], row[3]])
            .map_err(|e| FigureError::compute(id, e))?;
        for c in 6..12 {
            if (swapped[c] - row[c]).abs() > 1e-12 * row[c].abs().max(1e-300) {
                return Err(fail(format!(
                    "{}: column {} changes when t and tau swap",
                    case.name, t.columns[c]
                )));
            }
        }
    }
    Ok(())
}
