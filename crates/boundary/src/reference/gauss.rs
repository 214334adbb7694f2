//! Half-space Gaussian expectations behind every brute-force reference integral.
//!
//! The flow-particle fluctuation C ~ N(0, T·I) (Maxwellian, eq. (3.11) or (5.11) with T → T/m) and
//! the boundary fluctuation Ψ ~ N(0, B) (anisotropic Maxwellian, eq. (3.10)) are independent, so
//! X = (C, Ψ) ∈ ℝ⁶ is Gaussian with covariance Σ = diag(T·I, B). Along a direction k the relative
//! normal velocity is s = g·k = v·k + Ψ·k − C·k, where v is the slip at the contact point.
//! Collisions need s > 0. Every transfer-rate integrand is s^n times a polynomial of degree ≤ 3 in X,
//! so we condition on s exactly (X | s is Gaussian with mean Σa(s−μ)/σ² and covariance
//! Σ − Σaaᵀ Σ/σ²) and integrate over s > 0 with adaptive Gauss–Kronrod.
//!
//! Nothing here uses the erfc closed forms of the dissertation: that is the point.

use crate::BoundaryError;
use geometry::quad;

/// 6-vector in X = (C₁, C₂, C₃, Ψ₁, Ψ₂, Ψ₃) coordinates.
pub type Vec6 = [f64; 6];
/// Symmetric 6×6 matrix in X coordinates.
pub type Mat6 = [[f64; 6]; 6];

/// Relative tolerance of the s-integrations.
pub const S_REL_TOL: f64 = 1e-12;

/// The joint Gaussian of (C, Ψ).
#[derive(Debug, Clone, Copy)]
pub struct VelocityGaussian {
    t: f64,
    b: [[f64; 3]; 3],
}

impl VelocityGaussian {
    /// C ~ N(0, t·I), Ψ ~ N(0, b); t > 0 (a temperature per unit mass).
    pub fn new(t: f64, b: [[f64; 3]; 3]) -> Result<Self, BoundaryError> {
        if !(t.is_finite() && t > 0.0) {
            return Err(BoundaryError::OutOfRange {
                name: "T",
                value: t,
                range: "(0, inf)",
            });
        }
        Ok(Self { t, b })
    }

    /// Σ·x for x in X coordinates.
    fn sigma_times(&self, x: &Vec6) -> Vec6 {
        let mut y = [0.0; 6];
        for i in 0..3 {
            y[i] = self.t * x[i];
            y[3 + i] = (0..3).map(|j| self.b[i][j] * x[3 + j]).sum();
        }
        y
    }

    /// Conditions on s = slip_k + g-fluctuation·k along the unit vector `k`.
    pub fn along(&self, k: [f64; 3], slip_k: f64) -> Conditional {
        let a: Vec6 = [-k[0], -k[1], -k[2], k[0], k[1], k[2]];
        let sa = self.sigma_times(&a);
        let var: f64 = a.iter().zip(&sa).map(|(x, y)| x * y).sum();
        Conditional {
            g: *self,
            mu: slip_k,
            var,
            sa,
        }
    }
}

/// The distribution of X given s = g·k, for one direction k.
#[derive(Debug, Clone, Copy)]
pub struct Conditional {
    g: VelocityGaussian,
    mu: f64,
    var: f64,
    sa: Vec6,
}

fn dot(a: &Vec6, b: &Vec6) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn mat_vec(m: &Mat6, x: &Vec6) -> Vec6 {
    let mut y = [0.0; 6];
    for (i, row) in m.iter().enumerate() {
        y[i] = dot(row, x);
    }
    y
}

impl Conditional {
    /// Mean of s (= v·k).
    pub fn mean(&self) -> f64 {
        self.mu
    }

    /// Variance of s (= T + k·B·k for unit k).
    pub fn variance(&self) -> f64 {
        self.var
    }

    /// E[ sⁿ · P(X) · 1{s > 0} ] where P is 1, ℓ·X, XᵀAX or (ℓ·X)(XᵀAX) according to the
    /// arguments given.
    pub fn expect(&self, n: i32, lin: Option<&Vec6>, quad_form: Option<&Mat6>) -> Result<f64, BoundaryError> {
        let var = self.var;
        let sd = var.sqrt();
        // Conditional pieces: m(δ) = Σa δ/σ², Σc = Σ − Σa aᵀΣ/σ².
        let alpha_l = lin.map_or(0.0, |l| dot(l, &self.sa) / var);
        let (q2, trc, beta) = match quad_form {
            Some(a) => {
                let asa = mat_vec(a, &self.sa);
                let q2 = dot(&self.sa, &asa) / (var * var);
                // tr(AΣ) − (Σa)ᵀA(Σa)/σ²
                let mut tr = 0.0;
                for i in 0..6 {
                    let mut e = [0.0; 6];
                    e[i] = 1.0;
                    let se = self.g.sigma_times(&e);
                    tr += dot(&a[i], &se);
                }
                let trc = tr - dot(&self.sa, &asa) / var;
                let beta = match lin {
                    // 2 ℓᵀ Σc A Σa /σ²,  Σc A Σa = Σ(AΣa) − Σa (aᵀΣAΣa)/σ²
                    Some(l) => {
                        let s_asa = self.g.sigma_times(&asa);
                        let c = dot(&self.sa, &asa) / var;
                        let v: Vec6 = std::array::from_fn(|i| s_asa[i] - self.sa[i] * c);
                        2.0 * dot(l, &v) / var
                    }
                    None => 0.0,
                };
                (q2, trc, beta)
            }
            None => (0.0, 0.0, 0.0),
        };
        let poly = |d: f64| -> f64 {
            match (lin.is_some(), quad_form.is_some()) {
                (false, false) => 1.0,
                (true, false) => alpha_l * d,
                (false, true) => q2 * d * d + trc,
                (true, true) => alpha_l * d * (q2 * d * d + trc) + beta * d,
            }
        };
        let upper = self.mu.max(0.0) + 40.0 * sd;
        if upper <= 0.0 {
            return Ok(0.0);
        }
        let norm = 1.0 / (sd * (2.0 * std::f64::consts::PI).sqrt());
        let mu = self.mu;
        let integrand = |s: f64| {
            let d = s - mu;
            norm * (-0.5 * d * d / var).exp() * s.powi(n) * poly(d)
        };
        // Absolute floor: S_REL_TOL of the integrand's natural magnitude σⁿ·|P|(σ).
        let mag = (sd.max(mu.abs())).powi(n)
            * (1.0 + alpha_l.abs() * sd + q2.abs() * var + trc.abs() + beta.abs() * sd);
        let est = quad::adaptive(integrand, 0.0, upper, 1e-3 * S_REL_TOL * mag, S_REL_TOL, 4000)?;
        Ok(est.value)
    }
}

/// Seeded sampler of (C, Ψ) for Monte Carlo cross-checks.
#[derive(Debug, Clone)]
pub struct Sampler {
    rng: rand_chacha::ChaCha8Rng,
    sqrt_t: f64,
    chol: [[f64; 3]; 3],
}

impl Sampler {
    /// A sampler of `g` with the given seed.
    pub fn new(g: &VelocityGaussian, seed: u64) -> Self {
        use rand::SeedableRng;
        Self {
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(seed),
            sqrt_t: g.t.sqrt(),
            chol: cholesky_psd(&g.b),
        }
    }

    fn normal_pair(&mut self) -> (f64, f64) {
        use rand::Rng;
        // Box–Muller; u1 in (0, 1].
        let u1 = 1.0 - (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let u2 = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let r = (-2.0 * u1.ln()).sqrt();
        let th = 2.0 * std::f64::consts::PI * u2;
        (r * th.cos(), r * th.sin())
    }

    /// A uniform number in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        use rand::Rng;
        (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// One draw of X = (C, Ψ).
    pub fn draw(&mut self) -> Vec6 {
        let (z0, z1) = self.normal_pair();
        let (z2, z3) = self.normal_pair();
        let (z4, z5) = self.normal_pair();
        let zc = [z0, z1, z2];
        let zp = [z3, z4, z5];
        let mut x = [0.0; 6];
        for i in 0..3 {
            x[i] = self.sqrt_t * zc[i];
            x[3 + i] = (0..3).map(|j| self.chol[i][j] * zp[j]).sum();
        }
        x
    }
}

/// Lower-triangular L with L Lᵀ = B for positive semidefinite B (zero pivots allowed).
fn cholesky_psd(b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut l = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let s: f64 = b[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                l[i][i] = s.max(0.0).sqrt();
            } else if l[j][j] > 0.0 {
                l[i][j] = s / l[j][j];
            }
        }
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conditional-Gaussian expectations agree with plain seeded Monte Carlo within
    /// 5 standard errors (a failure probability of ~1e-6 per comparison).
    #[test]
    fn conditional_expectations_match_monte_carlo() {
        let b = [[0.9, 0.2, 0.05], [0.2, 1.4, -0.1], [0.05, -0.1, 0.4]];
        let g = VelocityGaussian::new(0.7, b).unwrap();
        let k = {
            let v = [0.3f64, 0.8, -0.5];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0] / n, v[1] / n, v[2] / n]
        };
        let slip = 0.35;
        let cond = g.along(k, slip);
        let lin: Vec6 = [0.2, -0.4, 0.1, 0.5, 0.3, -0.2];
        let mut a: Mat6 = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                a[i][j] = if i == j {
                    1.0 + 0.1 * i as f64
                } else {
                    0.05 * ((i + j) as f64 - 5.0)
                };
            }
        }
        let cases: [(i32, Option<&Vec6>, Option<&Mat6>); 5] = [
            (0, None, None),
            (3, None, None),
            (2, Some(&lin), None),
            (1, None, Some(&a)),
            (2, Some(&lin), Some(&a)),
        ];
        let mut sampler = Sampler::new(&g, 20261213);
        let n = 400_000;
        let mut sums = [0.0; 5];
        let mut sq = [0.0; 5];
        for _ in 0..n {
            let x = sampler.draw();
            let s = slip + dot(&[-k[0], -k[1], -k[2], k[0], k[1], k[2]], &x);
            if s <= 0.0 {
                continue;
            }
            let lx = dot(&lin, &x);
            let xax = dot(&x, &mat_vec(&a, &x));
            for (c, (pw, l, q)) in cases.iter().enumerate() {
                let mut v = s.powi(*pw);
                if l.is_some() {
                    v *= lx;
                }
                if q.is_some() {
                    v *= xax;
                }
                sums[c] += v;
                sq[c] += v * v;
            }
        }
        for (c, (pw, l, q)) in cases.iter().enumerate() {
            let mean = sums[c] / n as f64;
            let se = ((sq[c] / n as f64 - mean * mean) / n as f64).sqrt();
            let exact = cond.expect(*pw, *l, *q).unwrap();
            assert!(
                (mean - exact).abs() < 5.0 * se,
                "case {c}: MC {mean} ± {se}, quadrature {exact}"
            );
        }
    }

    /// Half-moments of a normal with known closed forms (zero mean): E[s; s>0] = σ/√(2π),
    /// E[s²; s>0] = σ²/2.
    #[test]
    fn half_moments_zero_mean() {
        let g = VelocityGaussian::new(1.3, [[0.0; 3]; 3]).unwrap();
        let c = g.along([0.0, 1.0, 0.0], 0.0);
        let sd = 1.3f64.sqrt();
        let e1 = c.expect(1, None, None).unwrap();
        let e2 = c.expect(2, None, None).unwrap();
        assert!((e1 - sd / (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-13);
        assert!((e2 - 1.3 / 2.0).abs() < 1e-13);
    }
}
