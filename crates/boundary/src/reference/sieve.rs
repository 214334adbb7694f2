//! Brute-force references for the sieve rates: the defining integrals (5.19), (5.24), (5.42)
//! (transport) and (5.28), (5.45), (5.46) with the frequency (5.18) (collisional), over one
//! periodic cell, with accessible contacts and open area found by a direct geometric test
//! (centre ≥ σ/2 from every fibre line) and the velocity integrals by
//! [`Conditional`](super::gauss::Conditional). Nothing here uses App. 1 or the erfc forms.
//!
//! Exact in slip, gradient (a linear velocity field) and off-diagonal B, so the deviation of
//! the closed forms measures their linearisation.

use super::gauss::{Mat6, Vec6, VelocityGaussian};
use crate::sieve::{SieveBoundary, SieveSpecies};
use crate::{BoundaryError, FlowState, Vibration};
use geometry::quad::{self, Rule};
use geometry::sieve::{Fibre, SieveMesh};
use std::f64::consts::FRAC_PI_2;

/// Relative tolerance of the φ- and position-integrations.
pub const REL_TOL: f64 = 1e-10;
/// Bisection steps locating a boundary of the accessible set (2^-60 of the scan step).
const BISECT: usize = 60;

/// Direct test: a sphere of diameter `sigma` touching a fibre of `family` at `position`
/// (along the fibre, from a crossing) with angle `phi` from N (towards +τ for t-fibres, +t for
/// τ-fibres) has its centre above the plane and ≥ σ/2 from every other fibre line.
pub fn contact_accessible(s_t: f64, s_tau: f64, sigma: f64, family: Fibre, position: f64, phi: f64) -> bool {
    if !(phi.abs() < FRAC_PI_2 && position.is_finite()) {
        return false;
    }
    let (s_along, s_par) = match family {
        Fibre::T => (s_t, s_tau),
        Fibre::Tau => (s_tau, s_t),
    };
    let a = 0.5 * sigma;
    let (s, c) = phi.sin_cos();
    let (lateral, height) = (a * s, a * c);
    let ok = |d_in_plane: f64| {
        let x = d_in_plane / a;
        let y = height / a;
        x * x + y * y >= 1.0
    };
    // Parallel fibres at lateral j·S_par, j ≠ 0: check those near the centre and the neighbours.
    let j0 = (lateral / s_par).round();
    for dj in -2..=2 {
        for j in [j0 + f64::from(dj), f64::from(dj)] {
            if j != 0.0 && !ok(lateral - j * s_par) {
                return false;
            }
        }
    }
    // Crossing fibres at along-positions i·S_along.
    let i0 = (position / s_along).round();
    for di in -2..=2 {
        if !ok(position - (i0 + f64::from(di)) * s_along) {
            return false;
        }
    }
    true
}

/// Measure of {x ∈ [a, b] : pred(x)} by a scan of `n` steps and [`BISECT`] bisections of
/// every change ([`quad::measure_where`]).
fn measure(pred: impl Fn(f64) -> bool, a: f64, b: f64, n: usize) -> f64 {
    quad::measure_where(pred, a, b, n, BISECT)
}

/// Accessible length along one fibre of `family` within one cell at contact angle `phi`.
pub fn accessible_length(s_t: f64, s_tau: f64, sigma: f64, family: Fibre, phi: f64) -> f64 {
    let s_along = match family {
        Fibre::T => s_t,
        Fibre::Tau => s_tau,
    };
    measure(
        |u| contact_accessible(s_t, s_tau, sigma, family, u, phi),
        0.0,
        s_along,
        32,
    )
}

/// The largest |φ| on the side `sign` (±1) at which some contact is accessible, by scan and
/// bisection on `accessible_length > 0`.
fn phi_edge(s_t: f64, s_tau: f64, sigma: f64, family: Fibre, sign: f64) -> f64 {
    let open = |p: f64| accessible_length(s_t, s_tau, sigma, family, sign * p) > 0.0;
    let n = 128;
    let top = FRAC_PI_2 * (1.0 - 1e-15);
    let mut last_true = 0.0;
    let mut first_false_after = None;
    for k in 0..=n {
        let p = top * k as f64 / n as f64;
        if open(p) {
            last_true = p;
            first_false_after = None;
        } else if first_false_after.is_none() {
            first_false_after = Some(p);
        }
    }
    match first_false_after {
        None => top,
        Some(hi0) => quad::bisect(last_true, hi0, BISECT, open).0,
    }
}

/// Open-area fraction of a cell: points of the mesh plane at least σ/2 from every fibre line,
/// eq. (5.19), by nested scans with bisection.
pub fn open_area_fraction(s_t: f64, s_tau: f64, sigma: f64) -> f64 {
    let a = 0.5 * sigma;
    let far = |x: f64, s: f64| {
        let i0 = (x / s).round();
        (-2..=2).all(|d| (x - (i0 + f64::from(d)) * s).abs() >= a)
    };
    let inner = |t: f64| measure(|tau| far(t, s_t) && far(tau, s_tau), 0.0, s_tau, 32);
    // The inner length is piecewise constant in t: integrate it over the located pieces.
    let n = 32;
    let mut total = 0.0;
    let mut x0 = 0.0;
    let mut l0 = inner(0.0);
    for k in 1..=n {
        let x1 = s_t * k as f64 / n as f64;
        let l1 = inner(x1);
        if l0 == l1 {
            total += l0 * (x1 - x0);
        } else {
            let (lo, hi) = quad::bisect(x0, x1, BISECT, |m| inner(m) == l0);
            let xs = 0.5 * (lo + hi);
            total += l0 * (xs - x0) + l1 * (x1 - xs);
        }
        x0 = x1;
        l0 = l1;
    }
    total / (s_t * s_tau)
}

/// Transport rates by their defining integrals (5.19), (5.24), (5.42).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportReference {
    /// ṁ, eq. (5.19).
    pub mass_flux: f64,
    /// M̃^T, eq. (5.24).
    pub momentum_transport: [f64; 3],
    /// Ẽ^T, eq. (5.42).
    pub energy_transport: f64,
    /// The open-area fraction found.
    pub open_fraction: f64,
}

/// Transport rates of a species of diameter `sigma` on the mesh (S_t, S_τ) in `flow`.
pub fn transport(
    s_t: f64,
    s_tau: f64,
    sigma: f64,
    flow: &FlowState,
    vib: &Vibration,
) -> Result<TransportReference, BoundaryError> {
    flow.validate()?;
    let open = open_area_fraction(s_t, s_tau, sigma);
    let g = VelocityGaussian::new(flow.temperature, *vib.b())?;
    let cond = g.along([0.0, 1.0, 0.0], flow.slip[1]);
    let rho = flow.nu * open;
    let mut m = [0.0; 3];
    for (l, ml) in m.iter_mut().enumerate() {
        let mut lin: Vec6 = [0.0; 6];
        lin[l] = 1.0;
        *ml = rho * cond.expect(1, Some(&lin), None)?;
    }
    let mut half_c2: Mat6 = [[0.0; 6]; 6];
    for (i, row) in half_c2.iter_mut().enumerate().take(3) {
        row[i] = 0.5;
    }
    Ok(TransportReference {
        mass_flux: rho * cond.expect(1, None, None)?,
        momentum_transport: m,
        energy_transport: rho * cond.expect(1, None, Some(&half_c2))?,
        open_fraction: open,
    })
}

/// Collisional rates per fibre family (index 0: t-fibres, 1: τ-fibres) by (5.28), (5.45),
/// (5.46) with frequency (5.18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionalReference {
    /// M^C per family.
    pub momentum: [[f64; 3]; 2],
    /// F per family.
    pub energy_supply: [f64; 2],
    /// D per family.
    pub dissipation: [f64; 2],
    /// The accessible φ-range found per family (φ⁻, φ⁺).
    pub phi_range: [(f64, f64); 2],
}

/// Collisional rates of a species (σ, e, λ) on the mesh (S_t, S_τ) in `flow` (slip at
/// x + σN/2, exact linear velocity field `grad_u`).
#[allow(clippy::too_many_arguments)] // the physical parameters of (5.28)
pub fn collisional(
    s_t: f64,
    s_tau: f64,
    sigma: f64,
    e: f64,
    lambda: f64,
    flow: &FlowState,
    vib: &Vibration,
) -> Result<CollisionalReference, BoundaryError> {
    flow.validate()?;
    let g = VelocityGaussian::new(flow.temperature, *vib.b())?;
    let grad = flow.grad_u.unwrap_or([[0.0; 3]; 3]);
    let pre = flow.nu * (1.0 + e) * lambda * sigma / (2.0 * s_t * s_tau);
    let mut out = CollisionalReference {
        momentum: [[0.0; 3]; 2],
        energy_supply: [0.0; 2],
        dissipation: [0.0; 2],
        phi_range: [(0.0, 0.0); 2],
    };
    for (a, family) in [Fibre::T, Fibre::Tau].into_iter().enumerate() {
        let p = match family {
            Fibre::T => 2,
            Fibre::Tau => 0,
        };
        let lo = -phi_edge(s_t, s_tau, sigma, family, -1.0);
        let hi = phi_edge(s_t, s_tau, sigma, family, 1.0);
        out.phi_range[a] = (lo, hi);
        // quantity: 0 = M_N, 1 = M_p, 2 = F, 3 = D
        let integrand = |q: usize, phi: f64| -> Result<f64, BoundaryError> {
            let len = accessible_length(s_t, s_tau, sigma, family, phi);
            if len == 0.0 {
                return Ok(0.0);
            }
            let (s, c) = phi.sin_cos();
            let mut k = [0.0; 3];
            k[1] = c;
            k[p] = s;
            let km = [k[0], k[1] - 1.0, k[2]];
            let mut v = flow.slip;
            for (l, vl) in v.iter_mut().enumerate() {
                *vl -= 0.5 * sigma * (0..3).map(|j| grad[l][j] * km[j]).sum::<f64>();
            }
            let vk = v[0] * k[0] + v[1] * k[1] + v[2] * k[2];
            let cond = g.along(k, vk);
            let val = match q {
                0 => c * cond.expect(2, None, None)?,
                1 => s * cond.expect(2, None, None)?,
                2 => {
                    let lin: Vec6 = [0.0, 0.0, 0.0, k[0], k[1], k[2]];
                    cond.expect(2, Some(&lin), None)?
                }
                _ => 0.5 * (1.0 - e) * cond.expect(3, None, None)?,
            };
            Ok(len * val)
        };
        let mut res = [0.0; 4];
        for (q, r) in res.iter_mut().enumerate() {
            let mut total = 0.0;
            for (x0, x1) in [(lo, 0.0), (0.0, hi)] {
                if x1 <= x0 {
                    continue;
                }
                let mut failure = None;
                let est = quad::adaptive(
                    |phi| match integrand(q, phi) {
                        Ok(v) => v,
                        Err(err) => {
                            failure = Some(err);
                            0.0
                        }
                    },
                    x0,
                    x1,
                    0.0,
                    REL_TOL,
                    400,
                );
                if let Some(err) = failure {
                    return Err(err);
                }
                total += est?.value;
            }
            *r = pre * total;
        }
        out.momentum[a][1] = res[0];
        out.momentum[a][p] = res[1];
        out.energy_supply[a] = res[2];
        out.dissipation[a] = res[3];
    }
    Ok(out)
}

pub use super::Row;

/// One verification case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Name.
    pub name: String,
    /// S_t.
    pub s_t: f64,
    /// S_τ.
    pub s_tau: f64,
    /// σ.
    pub sigma: f64,
    /// e.
    pub e: f64,
    /// λ.
    pub lambda: f64,
    /// The flow.
    pub flow: FlowState,
    /// B (units of T).
    pub b: [[f64; 3]; 3],
}

fn rel(closed: f64, reference: f64, scale: f64) -> f64 {
    if scale == 0.0 {
        (closed - reference).abs()
    } else {
        (closed - reference).abs() / scale
    }
}

/// Rows comparing [`SieveBoundary`] (rule `rule`) with the defining integrals for `case`.
pub fn compare(case: &Case, rule: Rule) -> Result<Vec<Row>, BoundaryError> {
    let vib = Vibration::from_matrix(case.b)?;
    let mesh = SieveMesh::new(case.s_t, case.s_tau)?;
    let sb = SieveBoundary::new(mesh, &[SieveSpecies::new(case.sigma, case.e)?], vib, rule)?;
    let c = sb.evaluate(0, &case.flow, case.lambda)?;
    let tr = transport(case.s_t, case.s_tau, case.sigma, &case.flow, &vib)?;
    let col = collisional(
        case.s_t,
        case.s_tau,
        case.sigma,
        case.e,
        case.lambda,
        &case.flow,
        &vib,
    )?;
    let name = case.name.clone();
    let mut rows = Vec::new();
    let mut push = |rate: &'static str, closed: f64, reference: f64, scale: f64| {
        rows.push(Row {
            case: name.clone(),
            rate,
            closed,
            reference,
            rel_dev: rel(closed, reference, scale),
        });
    };
    push("m_dot (5.20)", c.mass_flux, tr.mass_flux, tr.mass_flux.abs());
    let mt_scale = tr.momentum_transport.iter().map(|x| x * x).sum::<f64>().sqrt();
    const MT: [&str; 3] = ["M~T_t (5.27)", "M~T_N (5.27)", "M~T_tau (5.27)"];
    for l in 0..3 {
        push(MT[l], c.momentum_transport[l], tr.momentum_transport[l], mt_scale);
    }
    push(
        "E~T (5.44)",
        c.energy_transport,
        tr.energy_transport,
        tr.energy_transport.abs(),
    );
    const MC: [[&str; 3]; 2] = [
        ["MC_t t-fibres", "MC_N t-fibres", "MC_tau t-fibres"],
        ["MC_t tau-fibres", "MC_N tau-fibres", "MC_tau tau-fibres"],
    ];
    const FD: [[&str; 2]; 2] = [["F t-fibres", "F tau-fibres"], ["D t-fibres", "D tau-fibres"]];
    for a in 0..2 {
        let scale = col.momentum[a].iter().map(|x| x * x).sum::<f64>().sqrt();
        for l in 0..3 {
            push(MC[a][l], c.momentum_by_fibre[a][l], col.momentum[a][l], scale);
        }
        push(
            FD[0][a],
            c.energy_supply_by_fibre[a],
            col.energy_supply[a],
            col.energy_supply[a].abs(),
        );
        push(
            FD[1][a],
            c.dissipation_by_fibre[a],
            col.dissipation[a],
            col.dissipation[a].abs(),
        );
    }
    Ok(rows)
}

fn flow(t: f64, slip: [f64; 3], grad: Option<[[f64; 3]; 3]>) -> FlowState {
    FlowState {
        nu: 0.3,
        temperature: t,
        slip,
        grad_u: grad,
    }
}

/// (name, slip, velocity gradient) of a verification case.
type SlipCase = (&'static str, [f64; 3], Option<[[f64; 3]; 3]>);

/// The verification grid: meshes (equal and unequal spacings, S_t < S_τ, can pass, cannot
/// pass, S_τ < σ < S_t), vibrations (none, isotropic, anisotropic with small B₁₂, B₂₃), with
/// and without slip and gradient. `full = false` gives the fast subset.
pub fn cases(full: bool) -> Vec<Case> {
    let meshes: &[(&str, f64, f64, f64)] = if full {
        &[
            ("pass equal", 1.5, 1.5, 1.0),
            ("pass St>Stau", 1.7, 1.25, 1.0),
            ("pass St<Stau", 1.25, 1.7, 1.0),
            ("no-pass sigma>both", 0.8, 0.6, 1.0),
            ("no-pass equal", 0.7, 0.7, 1.0),
            ("Stau<sigma<St", 1.4, 0.8, 1.0),
            ("St<sigma<Stau", 0.8, 1.4, 1.0),
            ("pass small sigma", 3.0, 2.0, 0.4),
        ]
    } else {
        &[("pass St>Stau", 1.7, 1.25, 1.0), ("Stau<sigma<St", 1.4, 0.8, 1.0)]
    };
    let aniso = [[0.5, 0.05, 0.0], [0.05, 2.0, -0.04], [0.0, -0.04, 0.8]];
    let vibs: &[(&str, [[f64; 3]; 3])] = if full {
        &[
            ("B=0", [[0.0; 3]; 3]),
            ("iso", [[0.7, 0.0, 0.0], [0.0, 0.7, 0.0], [0.0, 0.0, 0.7]]),
            ("aniso", aniso),
            ("vertical", [[0.0; 3], [0.0, 3.0, 0.0], [0.0; 3]]),
        ]
    } else {
        &[("aniso", aniso)]
    };
    let eps = 0.02;
    let slips: &[SlipCase] = &[
        ("rest", [0.0; 3], None),
        ("slip", [1.5 * eps, -eps, 0.7 * eps], None),
        (
            "slip+grad",
            [1.5 * eps, -eps, 0.7 * eps],
            Some([
                [0.3 * eps, 0.5 * eps, 0.0],
                [0.2 * eps, -eps, 0.4 * eps],
                [0.0, 0.6 * eps, 0.2 * eps],
            ]),
        ),
    ];
    let mut out = Vec::new();
    for (mname, s_t, s_tau, sigma) in meshes {
        for (vname, b) in vibs {
            for (sname, slip, grad) in slips {
                out.push(Case {
                    name: format!("{mname}, {vname}, {sname}"),
                    s_t: *s_t,
                    s_tau: *s_tau,
                    sigma: *sigma,
                    e: 0.8,
                    lambda: 1.3,
                    flow: flow(1.0, *slip, *grad),
                    b: *b,
                });
            }
        }
    }
    out
}

/// All rows of the grid ([`cases`]) with the default rule, for `cargo xtask verify`.
pub fn verification_rows(full: bool) -> Result<Vec<Row>, BoundaryError> {
    let mut rows = Vec::new();
    for case in cases(full) {
        rows.extend(compare(&case, crate::sieve::DEFAULT_RULE)?);
    }
    Ok(rows)
}
