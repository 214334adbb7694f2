//! Brute-force bumpy-wall transfer rates: the defining integral (3.9) with the anisotropic
//! Maxwellian (3.10) and the corrected Maxwellian (3.11)–(3.12), evaluated without any of the
//! closed forms of Chapter 3.
//!
//! * k runs over the accessible cap φ ∈ [0, θ], ξ ∈ [0, 2π] (dk = sin φ dφ dξ) with nested
//!   adaptive Gauss–Kronrod ([`super::nested`]);
//! * the velocity integrals are the exact conditional-Gaussian expectations of
//!   [`super::gauss`];
//! * the mean fields are those at the contact x + σ̄k: the slip is
//!   v(k) = v − σ̄((k − N)·∇)u about the reference point x + σ̄N (T, ν, λ uniform);
//! * the weight of f is 1 + C·K̂·C/(2T²) with K̂ = −2√(2/π) A(ν) σ √T D̂ (3.12), σ = 1;
//!   [`Options::khat`] switches the K̂ part off.
//!
//! [`verification_grid`] compares [`BumpyBoundary`] with these integrals on the grid of
//! `docs/parts/bumpy.md`; [`neglect_orders`] measures the order of the neglected terms;
//! [`xi_convergence`] measures the Gauss–Legendre order of the ξ-rule.

use super::gauss::{Mat6, Vec6, VelocityGaussian};
use super::nested;
use crate::bumpy::{BumpyBoundary, Rates, XiSums};
use crate::vibration::VibrationStats;
use crate::{BoundaryError, FlowState, Vibration};
use geometry::BumpyWall;
use geometry::quad::Rule;
use kinetic::JenkinsRichman;
use std::f64::consts::PI;

/// Options of the brute-force evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance of each level of the nested k-quadrature.
    pub rel_tol: f64,
    /// Include the K̂ (velocity-gradient) part of the corrected Maxwellian (3.11).
    pub khat: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rel_tol: 1e-10,
            khat: true,
        }
    }
}

/// Which rate a nested integral computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Which {
    M(usize),
    F,
    D,
}

/// The rates of eq. (3.9) by brute force (see the module docs).
///
/// # Domain
/// As [`BumpyBoundary::rates`]; e_w ∈ (0, 1]; with a gradient and `khat`, ν < ν_m.
pub fn rates(
    wall: &BumpyWall,
    e_w: f64,
    vib: &Vibration,
    flow: &FlowState,
    lambda: f64,
    closure: &JenkinsRichman,
    opts: &Options,
) -> Result<Rates, BoundaryError> {
    flow.validate()?;
    let t = flow.temperature;
    let theta = wall.theta();
    let s2 = theta.sin().powi(2);
    let sb = wall.sigma_bar_over_sigma();
    let gauss = VelocityGaussian::new(t, *vib.b())?;
    let grad = flow.grad_u.unwrap_or([[0.0; 3]; 3]);
    // C-block of the quadratic form C·K̂·C/(2T²).
    let mut q: Mat6 = [[0.0; 6]; 6];
    let use_khat = opts.khat && flow.has_gradient();
    if use_khat {
        let co = closure.eval(flow.nu).map_err(|_| BoundaryError::OutOfRange {
            name: "nu",
            value: flow.nu,
            range: "[0, nu_m)",
        })?;
        let a = co.a().map_err(|_| BoundaryError::OutOfRange {
            name: "nu",
            value: flow.nu,
            range: "(0, nu_m) (A(nu) diverges at 0)",
        })?;
        let div = grad[0][0] + grad[1][1] + grad[2][2];
        let kfac = -2.0 * (2.0 / PI).sqrt() * a.value * t.sqrt();
        for i in 0..3 {
            for j in 0..3 {
                let d = 0.5 * (grad[i][j] + grad[j][i]) - if i == j { div / 3.0 } else { 0.0 };
                q[i][j] = kfac * d / (2.0 * t * t);
            }
        }
    }
    let tr = vib.trace();
    let vmag2: f64 = flow.slip.iter().map(|v| v * v).sum();
    let area = PI * s2;
    let mag = |which: Which| match which {
        Which::M(_) => 0.5 * (t + tr + vmag2) * area,
        Which::F => (tr * (t + tr).sqrt()).max(f64::MIN_POSITIVE) * area,
        Which::D => (t + tr + vmag2).powf(1.5) * area,
    };
    let eval = |which: Which| -> Result<f64, BoundaryError> {
        let abs_tol = 1e-3 * opts.rel_tol * mag(which);
        nested(
            |phi, xi| {
                let (sp, cp) = phi.sin_cos();
                let (sx, cx) = xi.sin_cos();
                let k = [sp * cx, cp, sp * sx];
                let km = [k[0], k[1] - 1.0, k[2]];
                let mut slip_k = 0.0;
                for i in 0..3 {
                    let vi = flow.slip[i] - sb * (0..3).map(|j| km[j] * grad[i][j]).sum::<f64>();
                    slip_k += vi * k[i];
                }
                let cond = gauss.along(k, slip_k);
                let qf = use_khat.then_some(&q);
                let val = match which {
                    Which::M(i) => {
                        let mut e = cond.expect(2, None, None)?;
                        if let Some(qm) = qf {
                            e += cond.expect(2, None, Some(qm))?;
                        }
                        k[i] * e
                    }
                    Which::F => {
                        let lin: Vec6 = [0.0, 0.0, 0.0, k[0], k[1], k[2]];
                        let mut e = cond.expect(2, Some(&lin), None)?;
                        if let Some(qm) = qf {
                            e += cond.expect(2, Some(&lin), Some(qm))?;
                        }
                        e
                    }
                    Which::D => {
                        let mut e = cond.expect(3, None, None)?;
                        if let Some(qm) = qf {
                            e += cond.expect(3, None, Some(qm))?;
                        }
                        0.5 * (1.0 - e_w) * e
                    }
                };
                Ok(val * sp)
            },
            0.0,
            theta,
            |_| (0.0, 2.0 * PI),
            opts.rel_tol,
            abs_tol,
        )
    };
    let pre = (1.0 + e_w) * flow.nu * lambda / (PI * s2);
    let f = if tr > 0.0 { pre * eval(Which::F)? } else { 0.0 };
    let d = if e_w < 1.0 { pre * eval(Which::D)? } else { 0.0 };
    Ok(Rates {
        m: [
            pre * eval(Which::M(0))?,
            pre * eval(Which::M(1))?,
            pre * eval(Which::M(2))?,
        ],
        f,
        d,
    })
}

pub use super::Row;

/// A point of the verification grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Bumpiness θ.
    pub theta: f64,
    /// Vibration strength α.
    pub alpha: f64,
    /// Energy fractions (V_t², V_n², V_τ²).
    pub fractions: [f64; 3],
    /// b₁₂ = B₁₂/V².
    pub b12: f64,
    /// Temperature T.
    pub t: f64,
    /// Slip v_t/√T.
    pub slip: f64,
    /// Shear σ̄ (∂u_t/∂x_N)/√T; ∂u_τ/∂x_N is set to half of it.
    pub shear: f64,
    /// Wall restitution.
    pub e_w: f64,
}

impl Case {
    fn label(&self) -> String {
        format!(
            "theta={:.4} alpha={} V2=({},{},{}) b12={} T={} slip={} shear={} e_w={}",
            self.theta,
            self.alpha,
            self.fractions[0],
            self.fractions[1],
            self.fractions[2],
            self.b12,
            self.t,
            self.slip,
            self.shear,
            self.e_w
        )
    }

    fn build(&self) -> Result<(BumpyWall, Vibration, FlowState), BoundaryError> {
        let wall = BumpyWall::from_theta(self.theta)?;
        let vib = Vibration::from_statistics(VibrationStats {
            b12: self.b12,
            ..VibrationStats::diagonal(
                self.alpha,
                self.fractions[0],
                self.fractions[1],
                self.fractions[2],
            )
        })?;
        let sq = self.t.sqrt();
        let sb = wall.sigma_bar_over_sigma();
        let mut g = [[0.0; 3]; 3];
        g[0][1] = self.shear * sq / sb;
        g[2][1] = 0.5 * self.shear * sq / sb;
        let flow = FlowState {
            nu: 0.3,
            temperature: self.t,
            slip: [self.slip * sq, 0.0, 0.0],
            grad_u: (self.shear != 0.0).then_some(g),
        };
        Ok((wall, vib, flow))
    }

    /// Closed form and reference at this case, λ = 1.
    pub fn compare(&self, opts: &Options) -> Result<(Rates, Rates), BoundaryError> {
        let (wall, vib, flow) = self.build()?;
        let closure = JenkinsRichman::default();
        let bc = BumpyBoundary::new(wall.clone(), self.e_w, vib)?;
        let closed = bc.rates(&flow, 1.0)?;
        let reference = rates(&wall, self.e_w, &vib, &flow, 1.0, &closure, opts)?;
        Ok((closed, reference))
    }

    /// The five comparison rows of this case.
    pub fn rows(&self, opts: &Options) -> Result<Vec<Row>, BoundaryError> {
        let (c, r) = self.compare(opts)?;
        Ok(rows_of(&self.label(), &c, &r))
    }
}

/// Rows comparing two sets of rates.
pub fn rows_of(case: &str, c: &Rates, r: &Rates) -> Vec<Row> {
    let mnorm = r.m.iter().map(|x| x * x).sum::<f64>().sqrt();
    let dev = |a: f64, b: f64, scale: f64| {
        let d = (a - b).abs();
        if d == 0.0 { 0.0 } else { d / scale }
    };
    const NAMES: [&str; 3] = ["M_t", "M_N", "M_tau"];
    let mut out: Vec<Row> = (0..3)
        .map(|i| Row {
            case: case.to_string(),
            rate: NAMES[i],
            closed: c.m[i],
            reference: r.m[i],
            rel_dev: dev(c.m[i], r.m[i], mnorm),
        })
        .collect();
    out.push(Row {
        case: case.to_string(),
        rate: "F",
        closed: c.f,
        reference: r.f,
        rel_dev: dev(c.f, r.f, r.f.abs()),
    });
    out.push(Row {
        case: case.to_string(),
        rate: "D",
        closed: c.d,
        reference: r.d,
        rel_dev: dev(c.d, r.d, r.d.abs()),
    });
    out
}

/// The grid of `docs/parts/bumpy.md`: θ ∈ {π/12, π/6, π/3, π/2 − 0.01}; V_n² ∈ {0, 1.5, 3} with
/// V_t² : V_τ² = 2 : 1; α ∈ {0, 1, 2}; T ∈ {0.01, 1, 100}; with and without slip (v_t = 0.02√T)
/// and shear (σ̄u' = 0.02√T); b₁₂ = 0.02 where V_t²V_n² > 0; e_w = 0.9.
pub fn grid_cases() -> Vec<Case> {
    let thetas = [PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0 - 0.01];
    let fracs = [[2.0, 0.0, 1.0], [1.0, 1.5, 0.5], [0.0, 3.0, 0.0]];
    let mut out = Vec::new();
    for &theta in &thetas {
        for &alpha in &[0.0, 1.0, 2.0] {
            for (fi, fr) in fracs.iter().enumerate() {
                if alpha == 0.0 && fi > 0 {
                    continue; // B = 0: the fractions do not matter.
                }
                for &t in &[0.01, 1.0, 100.0] {
                    for &(slip, shear) in &[(0.0, 0.0), (0.02, 0.0), (0.0, 0.02), (0.02, 0.02)] {
                        let b12 = if fr[0] * fr[1] > 0.0 && alpha > 0.0 {
                            0.02
                        } else {
                            0.0
                        };
                        out.push(Case {
                            theta,
                            alpha,
                            fractions: *fr,
                            b12,
                            t,
                            slip,
                            shear,
                            e_w: 0.9,
                        });
                    }
                }
            }
        }
    }
    out
}

/// Every row of the full verification grid ([`grid_cases`]) with the default [`Options`].
pub fn verification_grid() -> Result<Vec<Row>, BoundaryError> {
    let opts = Options::default();
    let mut out = Vec::new();
    for case in grid_cases() {
        out.extend(case.rows(&opts)?);
    }
    Ok(out)
}

/// The order of a neglected term: deviation at a small parameter ε and at ε/2.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderRow {
    /// What is varied and the case.
    pub case: String,
    /// Rate component.
    pub rate: &'static str,
    /// |closed − reference| at ε (relative to the scale of [`Row::rel_dev`]).
    pub dev_eps: f64,
    /// The same at ε/2.
    pub dev_half: f64,
    /// log₂(dev_eps/dev_half).
    pub order: f64,
}

/// Builds a case from a base case and a small parameter.
type CaseMaker = fn(Case, f64) -> Case;

/// Measured orders of the neglected terms in slip, shear and b₁₂ (ε = 0.08, 0.04) at
/// θ = π/6, α = 1, (V_t², V_n², V_τ²) = (1, 1.5, 0.5), T = 1, e_w = 0.9.
pub fn neglect_orders() -> Result<Vec<OrderRow>, BoundaryError> {
    let base = Case {
        theta: PI / 6.0,
        alpha: 1.0,
        fractions: [1.0, 1.5, 0.5],
        b12: 0.0,
        t: 1.0,
        slip: 0.0,
        shear: 0.0,
        e_w: 0.9,
    };
    let opts = Options {
        rel_tol: 1e-12,
        ..Options::default()
    };
    let eps = 0.08;
    let mut out = Vec::new();
    let variants: [(&str, CaseMaker); 3] = [
        ("slip", |c, e| Case { slip: e, ..c }),
        ("shear", |c, e| Case { shear: e, ..c }),
        ("b12", |c, e| Case { b12: e, ..c }),
    ];
    for (name, make) in variants {
        let r1 = make(base, eps).rows(&opts)?;
        let r2 = make(base, eps / 2.0).rows(&opts)?;
        for (a, b) in r1.iter().zip(&r2) {
            out.push(OrderRow {
                case: format!("{name}: {}", a.case),
                rate: a.rate,
                dev_eps: a.rel_dev,
                dev_half: b.rel_dev,
                order: (a.rel_dev / b.rel_dev).log2(),
            });
        }
    }
    Ok(out)
}

/// Largest relative error of the eight ξ-integrals ([`XiSums`]) with Gauss–Legendre order
/// `n` on [0, π/2] against adaptive G7/K15 to 1e-14, over the anisotropic part of the grid
/// (θ × V² × α ∈ {1, 2} × T ∈ {0.01, 1, 100}); one `(n, error)` per order.
pub fn xi_convergence(orders: &[usize]) -> Result<Vec<(usize, f64)>, BoundaryError> {
    let thetas = [PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0 - 0.01];
    let fracs = [[2.0, 0.0, 1.0], [1.0, 1.5, 0.5]];
    let exact_rule = Rule::Adaptive {
        abs_tol: 0.0,
        rel_tol: 1e-14,
        max_intervals: 400,
    };
    let mut cases = Vec::new();
    for &theta in &thetas {
        for fr in &fracs {
            for &alpha in &[1.0, 2.0] {
                let wall = BumpyWall::from_theta(theta)?;
                let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, fr[0], fr[1], fr[2]))?;
                let exact = BumpyBoundary::with_rule(wall.clone(), 0.9, vib, exact_rule)?;
                for &t in &[0.01, 1.0, 100.0] {
                    cases.push((wall.clone(), vib, t, exact.xi_sums(t)?));
                }
            }
        }
    }
    let mut out = Vec::new();
    for &n in orders {
        let mut worst: f64 = 0.0;
        for (wall, vib, t, exact) in &cases {
            let bc = BumpyBoundary::with_rule(wall.clone(), 0.9, *vib, Rule::GaussLegendre { order: n })?;
            let s = bc.xi_sums(*t)?;
            worst = worst.max(max_rel(&s, exact));
        }
        out.push((n, worst));
    }
    Ok(out)
}

fn max_rel(a: &XiSums, b: &XiSums) -> f64 {
    let pa = [a.a1, a.a2, a.a3, a.x0, a.y1, a.y3, a.f, a.d];
    let pb = [b.a1, b.a2, b.a3, b.x0, b.y1, b.y3, b.f, b.d];
    pa.iter()
        .zip(&pb)
        .map(|(x, y)| if x == y { 0.0 } else { (x - y).abs() / y.abs() })
        .fold(0.0, f64::max)
}
