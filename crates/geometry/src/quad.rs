//! Quadrature rules for the ξ-integrals on [0, 2π] and the φ-integrals on [0, φ_max].
//!
//! Three rules are offered:
//! * [`GaussLegendre`] of order `n`: fixed cost, exact for polynomials of degree `2n − 1`;
//!   the integrands of Chapters 3 and 5 are smooth (analytic) on their ranges, so the error
//!   falls geometrically with `n`. Nodes come from Newton's method on the three-term
//!   recurrence and are computed once, when the rule is built.
//! * [`Periodic`] (the N-point midpoint rule): for integrands that are analytic and *even
//!   about both ends* of [a, b] — i.e. whose even reflection is a smooth function of period
//!   2(b − a), such as any g(cos²ξ) on [0, π/2] — it is the trapezoid rule over a full period,
//!   equivalently Gauss–Chebyshev in x = cos(π(ξ − a)/(b − a)): exact for the cosine
//!   polynomials Σ_k c_k cos(kπ(ξ − a)/(b − a)) of degree k ≤ 2N − 1 and geometrically
//!   convergent, needing fewer nodes than Gauss–Legendre there (Gauss–Legendre clusters its
//!   nodes at the ends, which a periodic integrand does not need). For other integrands it is
//!   only second-order accurate: do not use it for non-periodic integrands (the sieve's
//!   φ-integrals, for example).
//! * [`adaptive`] Gauss–Kronrod (G7/K15) with global bisection to an absolute or relative
//!   tolerance, for references and for integrands with unknown smoothness.
//!
//! [`Rule`] names a choice and [`Quadrature`] is a prepared, reusable rule. [`Rule::preset`]
//! names Gauss–Legendre/adaptive rules usable on any smooth integrand; the bumpy wall's
//! ξ-presets (periodic rule) are `boundary::bumpy::xi_rule`.
//!
//! For the brute-force references, [`measure_where`] measures the set where a predicate holds
//! (a scan with [`bisect`] at every change of state).

use crate::GeometryError;

/// Named accuracy presets shared by every layer of granbc.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// Cheapest rule meeting ~1e-6 relative accuracy on the transfer-rate integrands.
    Fast,
    /// The measured default (~1e-10 relative accuracy on the transfer-rate integrands).
    #[default]
    Default,
    /// Near round-off accuracy.
    Accurate,
}

/// A quadrature rule choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Gauss–Legendre of the given order (number of nodes), `1 ..= 1024`.
    GaussLegendre {
        /// Number of nodes.
        order: usize,
    },
    /// The midpoint rule with `nodes` equal panels, `1 ..= 1024` ([`Periodic`]): only for
    /// integrands even about both ends of the range (even periodic integrands such as
    /// g(cos²ξ) on [0, π/2]).
    Periodic {
        /// Number of nodes.
        nodes: usize,
    },
    /// Adaptive Gauss–Kronrod (G7/K15) to `max(abs_tol, rel_tol·|I|)`.
    Adaptive {
        /// Absolute tolerance, ≥ 0.
        abs_tol: f64,
        /// Relative tolerance, ≥ 0 (one of the two must be > 0).
        rel_tol: f64,
        /// Maximum number of subintervals, ≥ 1.
        max_intervals: usize,
    },
}

impl Rule {
    /// The rule behind a named preset (chosen by measurement, see `docs/verification.md`).
    pub fn preset(preset: Preset) -> Self {
        match preset {
            Preset::Fast => Rule::GaussLegendre { order: 8 },
            Preset::Default => Rule::GaussLegendre { order: 16 },
            Preset::Accurate => Rule::Adaptive {
                abs_tol: 0.0,
                rel_tol: 1e-13,
                max_intervals: 200,
            },
        }
    }
}

impl Default for Rule {
    fn default() -> Self {
        Rule::preset(Preset::Default)
    }
}

/// A quadrature estimate with its error bound and cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The integral.
    pub value: f64,
    /// Estimated absolute error (for Gauss–Legendre and the periodic rule: 0.0, no estimate
    /// is made).
    pub abs_error: f64,
    /// Number of integrand evaluations.
    pub evaluations: usize,
}

/// Gauss–Legendre nodes and weights on [−1, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// Largest supported order.
    pub const MAX_ORDER: usize = 1024;

    /// Builds the `order`-point rule, `1 ..= 1024`.
    pub fn new(order: usize) -> Result<Self, GeometryError> {
        if order == 0 || order > Self::MAX_ORDER {
            return Err(GeometryError::QuadratureOrder { value: order });
        }
        let n = order;
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            // Tricomi's initial guess, then Newton on P_n; converges in a few steps.
            let k = i as f64 + 1.0;
            let mut x = (std::f64::consts::PI * (k - 0.25) / (nf + 0.5)).cos()
                * (1.0 - (nf - 1.0) / (8.0 * nf * nf * nf));
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre_with_derivative(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 1e-16 * x.abs().max(1e-300) {
                    break;
                }
            }
            let (_, d) = legendre_with_derivative(n, x);
            if d.is_finite() {
                dp = d;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[i] = -x;
            weights[i] = w;
            nodes[n - 1 - i] = x;
            weights[n - 1 - i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Ok(Self { nodes, weights })
    }

    /// Number of nodes.
    pub fn order(&self) -> usize {
        self.nodes.len()
    }

    /// Nodes on [−1, 1], ascending.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights matching [`Self::nodes`].
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// ∫_a^b f(x) dx.
    #[inline]
    pub fn integrate<F: FnMut(f64) -> f64>(&self, a: f64, b: f64, mut f: F) -> f64 {
        let h = 0.5 * (b - a);
        let m = 0.5 * (b + a);
        let mut s = 0.0;
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            s += w * f(m + h * x);
        }
        s * h
    }
}

/// The N-point midpoint rule on [0, 1], x_j = (j + ½)/N, w_j = 1/N: the rule for integrands
/// that are even about both ends of the range (module docs). On [0, π/2] with f = g(cos²ξ)
/// it is N-point Gauss–Chebyshev in x = cos 2ξ: exact for polynomials in cos 2ξ of degree
/// ≤ 2N − 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Periodic {
    nodes: Vec<f64>,
}

impl Periodic {
    /// Largest supported number of nodes.
    pub const MAX_NODES: usize = 1024;

    /// Builds the `nodes`-point rule, `1 ..= 1024`.
    pub fn new(nodes: usize) -> Result<Self, GeometryError> {
        if nodes == 0 || nodes > Self::MAX_NODES {
            return Err(GeometryError::QuadratureOrder { value: nodes });
        }
        let nf = nodes as f64;
        Ok(Self {
            nodes: (0..nodes).map(|j| (j as f64 + 0.5) / nf).collect(),
        })
    }

    /// Number of nodes.
    pub fn order(&self) -> usize {
        self.nodes.len()
    }

    /// Nodes on [0, 1], ascending (every weight is 1/N).
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// ∫_a^b f(x) dx.
    #[inline]
    pub fn integrate<F: FnMut(f64) -> f64>(&self, a: f64, b: f64, mut f: F) -> f64 {
        let h = b - a;
        let mut s = 0.0;
        for x in &self.nodes {
            s += f(a + h * x);
        }
        s * h / self.nodes.len() as f64
    }
}

/// P_n(x) and P_n'(x) by the three-term recurrence.
fn legendre_with_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    let nf = n as f64;
    let d = nf * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

// Gauss–Kronrod 7/15 abscissae and weights (QUADPACK qk15).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One G7/K15 panel: (Kronrod value, |Kronrod − Gauss|).
fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut rk = fc * WGK[7];
    let mut rg = fc * WG[3];
    for j in 0..7 {
        let x = h * XGK[j];
        let s = f(c - x) + f(c + x);
        rk += WGK[j] * s;
        if j % 2 == 1 {
            rg += WG[j / 2] * s;
        }
    }
    (rk * h, ((rk - rg) * h).abs())
}

/// Adaptive Gauss–Kronrod G7/K15 on [a, b] to `max(abs_tol, rel_tol·|I|)`.
///
/// Returns [`GeometryError::QuadratureNotConverged`] (with the estimate reached) when
/// `max_intervals` subintervals do not meet the tolerance, and
/// [`GeometryError::NonFiniteIntegrand`] when the integrand is not finite.
pub fn adaptive<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    abs_tol: f64,
    rel_tol: f64,
    max_intervals: usize,
) -> Result<Estimate, GeometryError> {
    check_adaptive(abs_tol, rel_tol, max_intervals)?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(GeometryError::NonFiniteIntegrand);
    }
    // (a, b, value, error)
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(max_intervals.min(1024));
    let (v, e) = gk15(&mut f, a, b);
    panels.push((a, b, v, e));
    let mut evaluations = 15;
    loop {
        let total: f64 = panels.iter().map(|p| p.2).sum();
        let err: f64 = panels.iter().map(|p| p.3).sum();
        if !(total.is_finite() && err.is_finite()) {
            return Err(GeometryError::NonFiniteIntegrand);
        }
        let target = abs_tol.max(rel_tol * total.abs());
        // Round-off floor: an error below 50 ε |I| cannot be improved by bisection.
        if err <= target || err <= 50.0 * f64::EPSILON * total.abs() {
            return Ok(Estimate {
                value: total,
                abs_error: err,
                evaluations,
            });
        }
        if panels.len() >= max_intervals {
            return Err(GeometryError::QuadratureNotConverged {
                intervals: panels.len(),
                value: total,
                abs_error: err,
            });
        }
        let (imax, _) = panels
            .iter()
            .enumerate()
            .fold((0, -1.0), |acc, (i, p)| if p.3 > acc.1 { (i, p.3) } else { acc });
        let (pa, pb, _, _) = panels.swap_remove(imax);
        let mid = 0.5 * (pa + pb);
        let (v1, e1) = gk15(&mut f, pa, mid);
        let (v2, e2) = gk15(&mut f, mid, pb);
        evaluations += 30;
        panels.push((pa, mid, v1, e1));
        panels.push((mid, pb, v2, e2));
    }
}

fn check_adaptive(abs_tol: f64, rel_tol: f64, max_intervals: usize) -> Result<(), GeometryError> {
    let ok = |t: f64| t.is_finite() && t >= 0.0;
    if !ok(abs_tol) || !ok(rel_tol) || (abs_tol == 0.0 && rel_tol == 0.0) {
        return Err(GeometryError::Tolerance { abs_tol, rel_tol });
    }
    if max_intervals == 0 {
        return Err(GeometryError::QuadratureOrder { value: 0 });
    }
    Ok(())
}

/// A prepared rule: Gauss–Legendre nodes are computed once.
#[derive(Debug, Clone, PartialEq)]
pub enum Quadrature {
    /// Fixed Gauss–Legendre.
    GaussLegendre(GaussLegendre),
    /// Midpoint rule for even periodic integrands.
    Periodic(Periodic),
    /// Adaptive G7/K15.
    Adaptive {
        /// Absolute tolerance.
        abs_tol: f64,
        /// Relative tolerance.
        rel_tol: f64,
        /// Maximum number of subintervals.
        max_intervals: usize,
    },
}

impl Quadrature {
    /// Prepares `rule`, validating its parameters.
    pub fn new(rule: Rule) -> Result<Self, GeometryError> {
        match rule {
            Rule::GaussLegendre { order } => Ok(Quadrature::GaussLegendre(GaussLegendre::new(order)?)),
            Rule::Periodic { nodes } => Ok(Quadrature::Periodic(Periodic::new(nodes)?)),
            Rule::Adaptive {
                abs_tol,
                rel_tol,
                max_intervals,
            } => {
                check_adaptive(abs_tol, rel_tol, max_intervals)?;
                Ok(Quadrature::Adaptive {
                    abs_tol,
                    rel_tol,
                    max_intervals,
                })
            }
        }
    }

    /// The prepared rule of a preset.
    pub fn preset(preset: Preset) -> Self {
        // Presets are valid by construction.
        match Self::new(Rule::preset(preset)) {
            Ok(q) => q,
            Err(_) => unreachable!("preset rules are valid"),
        }
    }

    /// ∫_a^b f, with an error estimate for the adaptive rule.
    pub fn estimate<F: FnMut(f64) -> f64>(
        &self,
        a: f64,
        b: f64,
        mut f: F,
    ) -> Result<Estimate, GeometryError> {
        match self {
            Quadrature::GaussLegendre(gl) => {
                let value = gl.integrate(a, b, &mut f);
                if !value.is_finite() {
                    return Err(GeometryError::NonFiniteIntegrand);
                }
                Ok(Estimate {
                    value,
                    abs_error: 0.0,
                    evaluations: gl.order(),
                })
            }
            Quadrature::Periodic(pr) => {
                let value = pr.integrate(a, b, &mut f);
                if !value.is_finite() {
                    return Err(GeometryError::NonFiniteIntegrand);
                }
                Ok(Estimate {
                    value,
                    abs_error: 0.0,
                    evaluations: pr.order(),
                })
            }
            Quadrature::Adaptive {
                abs_tol,
                rel_tol,
                max_intervals,
            } => adaptive(f, a, b, *abs_tol, *rel_tol, *max_intervals),
        }
    }

    /// ∫_a^b f; the value only.
    pub fn integrate<F: FnMut(f64) -> f64>(&self, a: f64, b: f64, f: F) -> Result<f64, GeometryError> {
        self.estimate(a, b, f).map(|e| e.value)
    }
}

impl Default for Quadrature {
    fn default() -> Self {
        Quadrature::preset(Preset::Default)
    }
}

/// Halves the bracket `[lo, hi]` of a change of state `steps` times: `keeps_lo(m)` says
/// whether the midpoint `m` is in the state of `lo` (it becomes `lo`) or not (it becomes `hi`).
/// Returns the final bracket; `steps` bounds the work.
pub fn bisect(mut lo: f64, mut hi: f64, steps: usize, mut keeps_lo: impl FnMut(f64) -> bool) -> (f64, f64) {
    for _ in 0..steps {
        let m = 0.5 * (lo + hi);
        if keeps_lo(m) {
            lo = m;
        } else {
            hi = m;
        }
    }
    (lo, hi)
}

/// Measure of {x ∈ [a, b] : pred(x)}: `pred` is sampled at `n + 1` equidistant points and every
/// change of state between two samples is located by `steps` bisections ([`bisect`]; the
/// crossing is the midpoint of the final bracket). A set that starts and ends between two
/// samples is missed, so `n` must resolve the narrowest gap or piece. Cost: `n + 1` calls plus
/// `steps` per change.
pub fn measure_where(mut pred: impl FnMut(f64) -> bool, a: f64, b: f64, n: usize, steps: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut total = 0.0;
    let mut x0 = a;
    let mut p0 = pred(a);
    for k in 1..=n {
        // The last sample is b itself, not a + n·h (which may round past it).
        let x1 = if k == n { b } else { a + h * k as f64 };
        let p1 = pred(x1);
        if p0 == p1 {
            if p0 {
                total += x1 - x0;
            }
        } else {
            let (lo, hi) = bisect(x0, x1, steps, |m| pred(m) == p0);
            let xs = 0.5 * (lo + hi);
            total += if p0 { xs - x0 } else { x1 - xs };
        }
        x0 = x1;
        p0 = p1;
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_known_nodes() {
        // 5-point rule: nodes ±0.9061798459386640, ±0.5384693101056831, 0;
        // weights 0.2369268850561891, 0.4786286704993665, 0.5688888888888889.
        let gl = GaussLegendre::new(5).unwrap();
        let x = [-0.906_179_845_938_664, -0.538_469_310_105_683_1, 0.0];
        let w = [
            0.236_926_885_056_189_1,
            0.478_628_670_499_366_5,
            0.568_888_888_888_888_9,
        ];
        for i in 0..3 {
            assert!((gl.nodes()[i] - x[i]).abs() < 1e-15);
            assert!((gl.weights()[i] - w[i]).abs() < 1e-15);
        }
        // Weights sum to 2 for every order (k·ε·n rule).
        for n in [1, 2, 7, 16, 64, 301, 1024] {
            let gl = GaussLegendre::new(n).unwrap();
            let s: f64 = gl.weights().iter().sum();
            assert!((s - 2.0).abs() < 4.0 * f64::EPSILON * n as f64, "n={n} sum={s}");
        }
    }

    #[test]
    fn gauss_legendre_exact_for_degree_2n_minus_1() {
        for n in 1..=20usize {
            let gl = GaussLegendre::new(n).unwrap();
            let d = 2 * n - 1;
            let v = gl.integrate(0.0, 1.0, |x| x.powi(d as i32));
            let exact = 1.0 / (d as f64 + 1.0);
            assert!((v - exact).abs() < 1e-14, "n={n}");
        }
    }

    #[test]
    fn adaptive_meets_tolerance_and_reports_failure() {
        let e = adaptive(|x: f64| x.sqrt(), 0.0, 1.0, 0.0, 1e-12, 500).unwrap();
        assert!((e.value - 2.0 / 3.0).abs() < 1e-11);
        let e = adaptive(
            |x: f64| (x * 40.0).cos(),
            0.0,
            std::f64::consts::PI,
            1e-14,
            0.0,
            500,
        )
        .unwrap();
        assert!(e.value.abs() < 1e-12);
        // 1/√x has an integrable singularity: two intervals are not enough.
        let r = adaptive(|x: f64| 1.0 / x.max(1e-300).sqrt(), 0.0, 1.0, 0.0, 1e-14, 2);
        assert!(matches!(r, Err(GeometryError::QuadratureNotConverged { .. })));
        assert!(matches!(
            adaptive(|_| f64::NAN, 0.0, 1.0, 0.0, 1e-8, 10),
            Err(GeometryError::NonFiniteIntegrand)
        ));
        assert!(matches!(
            Quadrature::new(Rule::GaussLegendre { order: 0 }),
            Err(GeometryError::QuadratureOrder { .. })
        ));
        assert!(matches!(
            Quadrature::new(Rule::Adaptive {
                abs_tol: 0.0,
                rel_tol: 0.0,
                max_intervals: 5
            }),
            Err(GeometryError::Tolerance { .. })
        ));
    }

    #[test]
    fn periodic_exact_for_cosine_polynomials_of_degree_below_2n() {
        use std::f64::consts::FRAC_PI_2;
        // ∫₀^{π/2} cos(2kξ) dξ = 0 for k ≥ 1 and π/2 for k = 0; the N-node rule is exact for
        // k ≤ 2N − 1 and not for k = 2N (it gives −π/2 there). Tolerance: k·ε·N rule with
        // k = 8 on values of size π/2 (node sums of N terms of size ≤ 1).
        for n in 1..=24usize {
            let q = Quadrature::new(Rule::Periodic { nodes: n }).unwrap();
            let tol = 8.0 * f64::EPSILON * n as f64 * FRAC_PI_2;
            for k in 0..2 * n {
                let v = q
                    .integrate(0.0, FRAC_PI_2, |x| (2.0 * k as f64 * x).cos())
                    .unwrap();
                let exact = if k == 0 { FRAC_PI_2 } else { 0.0 };
                assert!((v - exact).abs() < tol, "n={n} k={k} v={v}");
            }
            let v = q
                .integrate(0.0, FRAC_PI_2, |x| (4.0 * n as f64 * x).cos())
                .unwrap();
            assert!((v + FRAC_PI_2).abs() < tol, "n={n}: degree 2N must alias, v={v}");
            // Products of powers of cos²ξ and sin²ξ of total degree ≤ 2N − 1 are cosine
            // polynomials of that degree: ∫₀^{π/2} cos^{2i}ξ sin^{2j}ξ dξ = B(i+½, j+½)/2.
            for i in 0..n {
                let j = n - 1 - i;
                let v = q
                    .integrate(0.0, FRAC_PI_2, |x| {
                        x.cos().powi(2 * i as i32) * x.sin().powi(2 * j as i32)
                    })
                    .unwrap();
                assert!((v - half_beta(i, j)).abs() < tol, "n={n} i={i} j={j}");
            }
        }
        assert!(matches!(
            Quadrature::new(Rule::Periodic { nodes: 0 }),
            Err(GeometryError::QuadratureOrder { value: 0 })
        ));
        assert!(matches!(
            Periodic::new(1025),
            Err(GeometryError::QuadratureOrder { value: 1025 })
        ));
        let q = Quadrature::new(Rule::Periodic { nodes: 4 }).unwrap();
        assert!(matches!(
            q.integrate(0.0, 1.0, |_| f64::NAN),
            Err(GeometryError::NonFiniteIntegrand)
        ));
    }

    /// B(i+½, j+½)/2 = ∫₀^{π/2} cos^{2i} sin^{2j} = (π/2)·(2i−1)!!(2j−1)!!/(2(i+j))!!.
    fn half_beta(i: usize, j: usize) -> f64 {
        let mut v = std::f64::consts::FRAC_PI_2;
        // Build up one factor (2m−1)/(2m) per step of i + j, taking odd factors from i then j.
        let mut m = 0usize;
        for a in 1..=i {
            m += 1;
            v *= (2 * a - 1) as f64 / (2 * m) as f64;
        }
        for b in 1..=j {
            m += 1;
            v *= (2 * b - 1) as f64 / (2 * m) as f64;
        }
        v
    }

    #[test]
    fn periodic_converges_geometrically_on_an_even_periodic_integral() {
        use std::f64::consts::FRAC_PI_2;
        // ∫₀^{π/2} dξ/(1 + a cos²ξ) = π/(2√(1+a)). In x = cos 2ξ the integrand has a pole at
        // x* = −(1 + 2/a), so the N-node error is ≈ 2·(π/2)/√(1+a)·ρ^{−2N},
        // ρ = |x*| + √(x*² − 1). Tolerance: 4× that asymptote plus the k·ε·N round-off rule.
        for a in [0.5, 3.0, 30.0] {
            let exact = FRAC_PI_2 / (1.0f64 + a).sqrt();
            let xs: f64 = 1.0 + 2.0 / a;
            let rho = xs + (xs * xs - 1.0).sqrt();
            let mut prev = f64::INFINITY;
            for n in 1..=40usize {
                let q = Quadrature::new(Rule::Periodic { nodes: n }).unwrap();
                let v = q
                    .integrate(0.0, FRAC_PI_2, |x| 1.0 / (1.0 + a * x.cos().powi(2)))
                    .unwrap();
                let err = (v - exact).abs();
                let bound =
                    4.0 * 2.0 * exact * rho.powi(-2 * n as i32) + 8.0 * f64::EPSILON * n as f64 * exact;
                assert!(err <= bound, "a={a} n={n} err={err:e} bound={bound:e}");
                if err > 100.0 * f64::EPSILON * exact {
                    assert!(err < prev, "a={a} n={n}: error must fall");
                }
                prev = err;
            }
        }
        // Gauss–Legendre of the same order is less accurate on this periodic integrand
        // (a = 3, n = 8): the reason the periodic rule is the ξ-rule of the bumpy wall.
        let exact = FRAC_PI_2 / 2.0;
        let f = |x: f64| 1.0 / (1.0 + 3.0 * x.cos().powi(2));
        let ep = (Periodic::new(8).unwrap().integrate(0.0, FRAC_PI_2, f) - exact).abs();
        let eg = (GaussLegendre::new(8).unwrap().integrate(0.0, FRAC_PI_2, f) - exact).abs();
        assert!(ep < eg, "periodic {ep:e} vs Gauss-Legendre {eg:e}");
    }
}
