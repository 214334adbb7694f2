//! Transfer rates at an impenetrable bumpy wall that vibrates with three-dimensional
//! anisotropy, Chapter 3: the momentum supply **M** (eq. (3.23)), the energy supply F
//! (eq. (3.30)) and the dissipation D (eq. (3.31)); and their dimensionless Chapter 4 forms
//! (eqs. (4.19)–(4.22), in [`incline`]).
//!
//! # Units
//! As [`FlowState`]: velocities in a unit a, T and **B** in a², lengths in σ (σ = 1, so
//! σ̄ = [`BumpyWall::sigma_bar_over_sigma`]), densities as the solid fraction ν. M is then in
//! ρ_p a², F and D in ρ_p a³. The shielding factor λ of eq. (3.8) is an input.
//!
//! # Formula (as implemented; derivation and evidence in `docs/parts/bumpy.md`)
//! With b = V₁²cos²ξ + V₃²sin²ξ (3.24), p = T + b, R = (V₂² − b)/p (3.19), the cap
//! functions t_tan, t_norm, X, Y of [`geometry::special`] at (R, θ), s² = sin²θ,
//! c_m = √2/(π^{3/2}s²), Π = (1 + e_w)νλ/2 and ⟨·⟩ = ∫₀^{2π}·dξ:
//!
//! * M_t = Π{ s²B₁₂/2 + c_m[v_t⟨√p t_tan cos²ξ⟩ + σ̄((⟨√p t_tan cos²ξ⟩ − ⟨√p Y cos²ξ⟩)∂u_t/∂x_N
//!   − ⟨√p Y cos²ξ⟩ ∂u_N/∂x_t)] + M^c_t }, and M_τ likewise (B₂₃, sin²ξ);
//! * M_N = Π{ T + V₂² + (s²/2)[(V₁² + V₃²)/2 − V₂²] + c_m[v_N⟨√p t_norm⟩ + σ̄(⟨√p(X + t_norm)⟩
//!   ∂u_N/∂x_N − ⟨√p Y cos²ξ⟩∂u_t/∂x_t − ⟨√p Y sin²ξ⟩∂u_τ/∂x_τ)] + M^c_N };
//! * M^c_i = √(2/π) σ A(ν) √T [I_ijk + (2/3)N_iδ_jk] ∂u_k/∂x_j with I_ijk of eq. (3.29);
//! * F = (1 + e_w)νλ c_m ⟨√p (b t_tan + V₂² t_norm)/2⟩ (identical to eq. (3.30));
//! * D = (1 − e_w²)νλ (c_m/2) ⟨√p [(T + b) t_tan + (T + V₂²) t_norm]/2⟩ (identical to
//!   eq. (3.31) with 𝓗 corrected).
//!
//! These are the printed (3.23), (3.25), (3.26), (3.29)–(3.31) with (1 + e_w)/2 kept on every
//! component of **M** (as (4.19) does), (3.26) and (3.32) corrected, and F, D written with the
//! positive combinations t_tan, t_norm so that no cancellation occurs for weak vibration
//! (B ≪ T) — nothing divides by α or by R.
//!
//! # Regime
//! Exact for the zero-slip, zero-gradient vibration term of **M** (any B); first order in the
//! slip v, in σ̄∇u and in the off-diagonal B₁₂, B₁₃, B₂₃ otherwise (B₁₃ does not enter **M**;
//! B₁₂, B₁₃, B₂₃ enter F and D at second order, which is neglected, as is the
//! velocity-gradient correction to F and D).

pub mod incline;

use crate::{BoundaryError, FlowState, ModelDescription, Term, Vibration};
use geometry::quad::{Preset, Quadrature, Rule};
use geometry::{BumpyWall, Cap, CapFunctions};
use kinetic::JenkinsRichman;
use std::f64::consts::PI;

/// √2/π^{3/2}, the constant of eqs. (3.23), (3.30).
const SQRT2_OVER_PI32: f64 = 0.253_974_543_736_964_3;
/// √(2/π).
const SQRT_2_OVER_PI: f64 = 0.797_884_560_802_865_4;

/// Nodes of the first (cheapest) periodic (midpoint) ξ-rule on [0, π/2] of
/// [`Preset::Default`]: the smallest N whose largest relative error is ≤ 1e-10 on the
/// verification grid (2.3e-14; measured by the ignored test `bumpy::tests::xi_rule_table`,
/// table in `docs/parts/bumpy.md`). Where its a-priori estimate misses
/// [`DEFAULT_XI_TOL`], the preset moves up [`XI_LADDER`] or to the adaptive rule
/// ([`BumpyBoundary::with_preset`], `# Accuracy`).
pub const DEFAULT_XI_ORDER: usize = 8;
/// Nodes of the first periodic ξ-rule of [`Preset::Fast`] (≤ 1e-6 on the grid; guarded like
/// [`DEFAULT_XI_ORDER`], against [`FAST_XI_TOL`]).
pub const FAST_XI_ORDER: usize = 5;
/// Relative accuracy that [`Preset::Default`] guarantees for every ξ-integral ([`XiSums`]).
pub const DEFAULT_XI_TOL: f64 = 1e-10;
/// Relative accuracy that [`Preset::Fast`] guarantees for every ξ-integral.
pub const FAST_XI_TOL: f64 = 1e-6;
/// The periodic rules (node counts) a preset may move up to, above its first order, before it
/// falls back to the adaptive rule; precomputed at construction.
pub const XI_LADDER: [usize; 7] = [8, 12, 16, 24, 32, 48, 64];
/// Subinterval limit of the adaptive fallback and of [`Preset::Accurate`].
const ADAPTIVE_MAX_INTERVALS: usize = 200;

/// Largest accepted tr **B** (units of T): keeps (T + tr B)^{3/2}·λ within `f64`.
pub const MAX_TRACE_B: f64 = 1e150;
/// Smallest accepted bumpiness θ: below it sin⁴θ (the size of t_tan) underflows while the
/// 1/sin²θ of eq. (3.23) does not.
pub const MIN_THETA: f64 = 1e-60;
/// Largest accepted shielding factor λ.
pub const MAX_LAMBDA: f64 = 1e50;

/// The transfer rates at one boundary point: **M** (t, N, τ), F and D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Momentum supply **M**, eq. (3.23), components (t, N, τ), units ρ_p a².
    pub m: [f64; 3],
    /// Energy supply F, eq. (3.30), units ρ_p a³.
    pub f: f64,
    /// Energy dissipation D, eq. (3.31), units ρ_p a³.
    pub d: f64,
}

/// How the ξ-integrals are evaluated; chosen at construction from **B** and the rule.
#[derive(Debug, Clone)]
enum XiMethod {
    /// B = βI (including B = 0): R ≡ 0, cap functions precomputed.
    Isotropic { beta: f64, cf: CapFunctions },
    /// V₁² = V₃²: b and R independent of ξ; one cap-function call per evaluation.
    Axisymmetric,
    /// Gauss–Legendre on [0, π/2] with nodes u = cos²ξ and weights ×4 (ξ-symmetry).
    Legendre { order: usize, u: Vec<f64>, w: Vec<f64> },
    /// Midpoint rule on [0, π/2] (Gauss–Chebyshev in cos 2ξ), nodes u = cos²ξ, weights ×4.
    Periodic { nodes: usize, u: Vec<f64>, w: Vec<f64> },
    /// Adaptive G7/K15 on [0, π/2], one integral per ξ-sum.
    Adaptive(Quadrature),
    /// A preset: the first periodic rule of `rungs` whose a-priori error estimate meets `tol`
    /// at the current T, else `fallback` (adaptive to `tol`); see `# Accuracy` on
    /// [`BumpyBoundary::with_preset`].
    Guarded {
        tol: f64,
        rungs: Vec<Rung>,
        fallback: Quadrature,
    },
}

/// One periodic rule of a preset's ladder.
#[derive(Debug, Clone)]
struct Rung {
    /// N.
    nodes: usize,
    /// u_j = cos²ξ_j, ξ_j = (j + ½)π/(2N); every weight is 2π/N.
    u: Vec<f64>,
    /// The rule is used when ρ − 1 ≥ this, i.e. ρ^(−2N) ≤ tol: expm1(ln(1/tol)/(2N)).
    min_rho_m1: f64,
}

impl Rung {
    fn new(nodes: usize, tol: f64) -> Self {
        let u = (0..nodes)
            .map(|j| {
                let c = ((j as f64 + 0.5) * PI / (2.0 * nodes as f64)).cos();
                c * c
            })
            .collect();
        Self {
            nodes,
            u,
            min_rho_m1: (-tol.ln() / (2.0 * nodes as f64)).exp_m1(),
        }
    }
}

/// The nearest singularity of the ξ-integrands, for ρ (`# Accuracy` on
/// [`BumpyBoundary::with_preset`]): b* = −(T + V₂²cos²θ)/sin²θ against the b-range
/// [b_min, b_min + 2h] of eq. (3.24).
#[derive(Debug, Clone, Copy)]
struct XiSingularity {
    /// min(V₁², V₃²).
    b_min: f64,
    /// 1/h, h = |V₁² − V₃²|/2 > 0.
    inv_half: f64,
    /// V₂² cos²θ.
    v2c2: f64,
    /// 1/sin²θ.
    inv_s2: f64,
}

impl XiSingularity {
    /// ρ − 1 at temperature t (> 0; +∞ when it overflows, never NaN for valid inputs):
    /// δ = (b_min − b*)/h = |z*| − 1, ρ − 1 = δ + √(δ(2 + δ)), free of cancellation as ρ → 1.
    #[inline]
    fn rho_minus_one(&self, t: f64) -> f64 {
        let delta = (self.b_min + (t + self.v2c2) * self.inv_s2) * self.inv_half;
        delta + (delta * (2.0 + delta)).sqrt()
    }
}

/// ρ^(−2N) from ρ − 1, the a-priori relative error estimate of the N-node periodic ξ-rule.
fn periodic_estimate(rho_m1: f64, nodes: usize) -> f64 {
    (-2.0 * nodes as f64 * rho_m1.ln_1p()).exp()
}

/// The ξ-integrals ⟨·⟩ = ∫₀^{2π} dξ that all rates are built from (module docs), with
/// p = T + b, b of eq. (3.24) and the cap functions at R(ξ) of eq. (3.19).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct XiSums {
    /// ⟨√p t_tan cos²ξ⟩
    pub a1: f64,
    /// ⟨√p t_norm⟩
    pub a2: f64,
    /// ⟨√p t_tan sin²ξ⟩
    pub a3: f64,
    /// ⟨√p X⟩
    pub x0: f64,
    /// ⟨√p Y cos²ξ⟩
    pub y1: f64,
    /// ⟨√p Y sin²ξ⟩
    pub y3: f64,
    /// ⟨√p (b t_tan + V₂² t_norm)/2⟩ (F)
    pub f: f64,
    /// ⟨√p ((T + b) t_tan + (T + V₂²) t_norm)/2⟩ (D)
    pub d: f64,
}

impl XiSums {
    /// Adds `w` times the integrands at u = cos²ξ.
    #[inline]
    fn add(&mut self, w: f64, u: f64, t: f64, v2: f64, b: f64, cf: &CapFunctions) {
        let sp = (t + b).sqrt();
        let ws = w * sp;
        self.a1 += ws * cf.t_tan * u;
        self.a3 += ws * cf.t_tan * (1.0 - u);
        self.a2 += ws * cf.t_norm;
        self.x0 += ws * cf.x;
        self.y1 += ws * cf.y * u;
        self.y3 += ws * cf.y * (1.0 - u);
        self.f += ws * 0.5 * (b * cf.t_tan + v2 * cf.t_norm);
        self.d += ws * 0.5 * ((t + b) * cf.t_tan + (t + v2) * cf.t_norm);
    }

    fn component(&self, i: usize) -> f64 {
        [
            self.a1, self.a2, self.a3, self.x0, self.y1, self.y3, self.f, self.d,
        ][i]
    }
}

/// An assembled bumpy-wall boundary: geometry, e_w, vibration and the ξ-rule, validated once.
///
/// ```
/// use boundary::{bumpy::BumpyBoundary, FlowState, Vibration};
/// use geometry::BumpyWall;
/// let wall = BumpyWall::from_theta(std::f64::consts::FRAC_PI_6).unwrap();
/// let bc = BumpyBoundary::new(wall, 0.9, Vibration::isotropic(1.0).unwrap()).unwrap();
/// let r = bc.rates(&FlowState::at_rest(0.3, 2.0), 1.0).unwrap();
/// // Isotropic B, no slip: M_N = (1+e_w)/2 νλ (T + V²), eq. (3.23).
/// assert!((r.m[1] - 0.95 * 0.3 * 3.0).abs() < 1e-14);
/// ```
#[derive(Debug, Clone)]
pub struct BumpyBoundary {
    wall: BumpyWall,
    cap: Cap,
    e_w: f64,
    vib: Vibration,
    closure: JenkinsRichman,
    rule: Rule,
    method: XiMethod,
    /// `None` when no ξ-quadrature is needed (isotropic or axisymmetric **B**).
    sing: Option<XiSingularity>,
    s2: f64,
    sigma_bar: f64,
}

/// Which ξ-rule an evaluation uses (the guard's choice for presets).
#[derive(Debug, Clone, Copy)]
enum XiPick<'a> {
    /// A closed form or a fixed rule given to [`BumpyBoundary::with_rule`].
    Fixed,
    /// A rung of a preset's ladder.
    Rung(&'a Rung),
    /// A preset's adaptive fallback.
    Fallback(&'a Quadrature),
}

fn out_of_range(name: &'static str, value: f64, range: &'static str) -> BoundaryError {
    BoundaryError::OutOfRange { name, value, range }
}

impl BumpyBoundary {
    /// A bumpy wall with restitution `e_w` and vibration `vibration`, the default ξ-rule
    /// ([`Preset::Default`]) and the default closure (ν_m = 0.65) for A(ν) of eq. (3.12).
    ///
    /// # Domain
    /// `e_w` ∈ (0, 1]; θ ≥ [`MIN_THETA`]; tr **B** ≤ [`MAX_TRACE_B`]. Otherwise
    /// [`BoundaryError::OutOfRange`].
    ///
    /// The ξ-integrals meet [`DEFAULT_XI_TOL`] at every state (see `# Accuracy` on
    /// [`BumpyBoundary::with_preset`]).
    pub fn new(wall: BumpyWall, e_w: f64, vibration: Vibration) -> Result<Self, BoundaryError> {
        Self::with_preset(wall, e_w, vibration, Preset::Default)
    }

    /// As [`BumpyBoundary::new`] with the ξ-rule of a named preset: Fast ([`FAST_XI_TOL`] =
    /// 1e-6, from the periodic rule with [`FAST_XI_ORDER`] nodes), Default ([`DEFAULT_XI_TOL`]
    /// = 1e-10, from [`DEFAULT_XI_ORDER`] nodes), Accurate (adaptive G7/K15 to 1e-13).
    ///
    /// # Accuracy
    /// Every ξ-integrand is an analytic function g(x) of x = cos 2ξ on [−1, 1] (b =
    /// V₁²cos²ξ + V₃²sin²ξ = m + d·x, eq. (3.24), m = (V₁² + V₃²)/2, d = (V₁² − V₃²)/2, and
    /// the weights cos²ξ = (1 + x)/2, sin²ξ = (1 − x)/2), and the N-node midpoint rule in ξ on
    /// [0, π/2] is N-point Gauss–Chebyshev in x, whose error for g analytic inside the
    /// Bernstein ellipse E_ρ (foci ±1, semi-axes sum ρ) is O(ρ^(−2N)).
    ///
    /// *Singularities.* Every integrand is √p times a cap function times a polynomial in b,
    /// and √p·√(1 + Rx'²) = √(T + V₂²x'² + b(1 − x'²)) (p = T + b, R of eq. (3.19)), so each is
    /// ∫_{cosθ}^1 w(x')√(T + V₂²x'² + b(1 − x'²)) dx' × polynomial(b). As a function of b this
    /// has branch points only on the cut b ≤ b* = −(T + V₂²cos²θ)/sin²θ (x' = cosθ; x' → 1
    /// gives b → −∞). The branch point b = −T of √p alone and the pole R → ∞ of the cap
    /// functions cancel in the product (at b = −T the radicand is (T + V₂²)x'² > 0): b = −T
    /// is not a singularity. (b* ≤ −T always, so counting b = −T as "the nearer one" would be
    /// wrongly pessimistic by up to 1/sin²θ.) The cut lies left of the b-range [min V², max V²]
    /// ⊂ [0, ∞), so the largest ellipse passes through z* = (b* − m)/d, |z*| > 1, and
    /// ρ = |z*| + √(z*² − 1); with δ = |z*| − 1 = (min(V₁², V₃²) − b*)/|d| it is evaluated as
    /// ρ − 1 = δ + √(δ(2 + δ)) (no cancellation as ρ → 1).
    ///
    /// *Guard.* At each evaluation (one square root, a few flops, no allocation) the Fast and
    /// Default presets use the first N of {`FAST_XI_ORDER` or `DEFAULT_XI_ORDER`} ∪
    /// [`XI_LADDER`] with ρ^(−2N) ≤ tol (compared as ρ − 1 ≥ expm1(ln(1/tol)/(2N)),
    /// thresholds precomputed), else adaptive G7/K15 to rel. tol (at most 200 subintervals,
    /// [`BoundaryError::Geometry`] if it cannot converge). ρ^(−2N) was measured to be
    /// conservative: error/estimate ≤ 0.16 over the grid and the extremes, ≤ 0.089 for the
    /// ladder's N over the grid, the extremes and the T ≪ B corner (`docs/parts/bumpy.md`). ρ → 1, so N → ∞, when T ≪ B, V₂²cos²θ ≪ B and one
    /// tangential V² ≈ 0 (b* → 0⁻ next to an end of the b-range); there the fallback is
    /// used. [`BumpyBoundary::describe_for`] names the rule chosen for a state and
    /// [`BumpyBoundary::xi_rule_at`] returns it. [`BumpyBoundary::with_rule`] is unguarded.
    pub fn with_preset(
        wall: BumpyWall,
        e_w: f64,
        vibration: Vibration,
        preset: Preset,
    ) -> Result<Self, BoundaryError> {
        let (first, tol) = match preset {
            Preset::Fast => (FAST_XI_ORDER, FAST_XI_TOL),
            Preset::Default => (DEFAULT_XI_ORDER, DEFAULT_XI_TOL),
            Preset::Accurate => return Self::with_rule(wall, e_w, vibration, xi_rule(preset)),
        };
        let mut bc = Self::with_rule(wall, e_w, vibration, xi_rule(preset))?;
        if matches!(bc.method, XiMethod::Periodic { .. }) {
            let rungs = std::iter::once(first)
                .chain(XI_LADDER.into_iter().filter(|&n| n > first))
                .map(|n| Rung::new(n, tol))
                .collect();
            bc.method = XiMethod::Guarded {
                tol,
                rungs,
                fallback: Quadrature::new(Rule::Adaptive {
                    abs_tol: 0.0,
                    rel_tol: tol,
                    max_intervals: ADAPTIVE_MAX_INTERVALS,
                })?,
            };
        }
        Ok(bc)
    }

    /// As [`BumpyBoundary::new`] with an explicit quadrature rule for the ξ-integral over
    /// [0, π/2] (the integrands are even under ξ → −ξ and ξ → π − ξ, so [`Rule::Periodic`] is
    /// the efficient choice). The rule is used only when **B** is neither isotropic nor
    /// axisymmetric about N (V₁² = V₃²). The rule is used as given at every state, without
    /// the accuracy guard of the presets (`# Accuracy` on [`BumpyBoundary::with_preset`]);
    /// [`BumpyBoundary::describe_for`] reports its a-priori error estimate.
    pub fn with_rule(
        wall: BumpyWall,
        e_w: f64,
        vibration: Vibration,
        rule: Rule,
    ) -> Result<Self, BoundaryError> {
        if !(e_w.is_finite() && e_w > 0.0 && e_w <= 1.0) {
            return Err(out_of_range("e_w", e_w, "(0, 1]"));
        }
        let theta = wall.theta();
        if theta.is_nan() || theta < MIN_THETA {
            return Err(out_of_range("theta", theta, "[1e-60, pi/2]"));
        }
        let tr = vibration.trace();
        if tr.is_nan() || tr > MAX_TRACE_B {
            return Err(out_of_range("tr B", tr, "[0, 1e150]"));
        }
        let cap = wall.cap();
        let b = vibration.b();
        let method = if vibration.is_isotropic() {
            XiMethod::Isotropic {
                beta: b[0][0],
                cf: cap.functions(0.0)?,
            }
        } else if b[0][0] == b[2][2] {
            XiMethod::Axisymmetric
        } else {
            match Quadrature::new(rule)? {
                Quadrature::GaussLegendre(gl) => {
                    let q = PI / 4.0;
                    let (u, w) = gl
                        .nodes()
                        .iter()
                        .zip(gl.weights())
                        .map(|(x, wt)| {
                            let xi = q * (1.0 + x);
                            let c = xi.cos();
                            // ×4 for the four quarter periods.
                            (c * c, 4.0 * q * wt)
                        })
                        .unzip();
                    XiMethod::Legendre {
                        order: gl.order(),
                        u,
                        w,
                    }
                }
                Quadrature::Periodic(pr) => {
                    let n = pr.order();
                    let (u, w) = pr
                        .nodes()
                        .iter()
                        .map(|x| {
                            let c = (0.5 * PI * x).cos();
                            // ∫₀^{2π} = 4∫₀^{π/2}, equal weights (π/2)/N.
                            (c * c, 2.0 * PI / n as f64)
                        })
                        .unzip();
                    XiMethod::Periodic { nodes: n, u, w }
                }
                q @ Quadrature::Adaptive { .. } => XiMethod::Adaptive(q),
            }
        };
        let sing = match method {
            XiMethod::Isotropic { .. } | XiMethod::Axisymmetric => None,
            _ => {
                let c = cap.cos_theta();
                Some(XiSingularity {
                    b_min: b[0][0].min(b[2][2]),
                    inv_half: 2.0 / (b[0][0] - b[2][2]).abs(),
                    v2c2: b[1][1] * c * c,
                    inv_s2: 1.0 / cap.sin2_theta(),
                })
            }
        };
        Ok(Self {
            sing,
            s2: cap.sin2_theta(),
            sigma_bar: wall.sigma_bar_over_sigma(),
            cap,
            wall,
            e_w,
            vib: vibration,
            closure: JenkinsRichman::default(),
            rule,
            method,
        })
    }

    /// Replaces the closure that supplies A(ν) of eq. (3.12) (for the M^c term).
    pub fn with_closure(mut self, closure: JenkinsRichman) -> Self {
        self.closure = closure;
        self
    }

    /// The wall geometry.
    pub fn wall(&self) -> &BumpyWall {
        &self.wall
    }

    /// The wall restitution e_w.
    pub fn e_w(&self) -> f64 {
        self.e_w
    }

    /// The vibration **B**.
    pub fn vibration(&self) -> &Vibration {
        &self.vib
    }

    /// The ξ-rule given at construction (used only for anisotropic, non-axisymmetric **B**).
    pub fn rule(&self) -> Rule {
        self.rule
    }

    /// The ξ-integrals at temperature `t` with this boundary's ξ-method.
    ///
    /// # Domain
    /// `t` finite, 0 < t ≤ 1e150 ([`BoundaryError::OutOfRange`]); R ≤ [`geometry::special::R_MAX`].
    pub fn xi_sums(&self, t: f64) -> Result<XiSums, BoundaryError> {
        if !(t.is_finite() && t > 0.0 && t <= 1e150) {
            return Err(out_of_range("T", t, "(0, 1e150]"));
        }
        let b = self.vib.b();
        let (v1, v2, v3) = (b[0][0], b[1][1], b[2][2]);
        let mut s = XiSums::default();
        match &self.method {
            XiMethod::Isotropic { beta, cf } => {
                // ⟨cos²ξ⟩ = 2π·½, ⟨1⟩ = 2π.
                s.add(2.0 * PI, 0.5, t, *beta, *beta, cf);
            }
            XiMethod::Axisymmetric => {
                let r = (v2 - v1) / (t + v1);
                let cf = self.cap.functions(r)?;
                s.add(2.0 * PI, 0.5, t, v2, v1, &cf);
            }
            XiMethod::Legendre { u, w, .. } | XiMethod::Periodic { u, w, .. } => {
                for (&u, &w) in u.iter().zip(w) {
                    let bb = v1 * u + v3 * (1.0 - u);
                    let cf = self.cap.functions((v2 - bb) / (t + bb))?;
                    s.add(w, u, t, v2, bb, &cf);
                }
            }
            XiMethod::Adaptive(q) => s = self.adaptive_sums(q, t)?,
            XiMethod::Guarded { rungs, fallback, .. } => match self.rung(rungs, t) {
                Some(r) => {
                    let w = 2.0 * PI / r.nodes as f64;
                    for &u in &r.u {
                        let bb = v1 * u + v3 * (1.0 - u);
                        let cf = self.cap.functions((v2 - bb) / (t + bb))?;
                        s.add(w, u, t, v2, bb, &cf);
                    }
                }
                None => s = self.adaptive_sums(fallback, t)?,
            },
        }
        Ok(s)
    }

    /// The guard's choice at temperature `t` (`# Accuracy` on [`BumpyBoundary::with_preset`]).
    fn pick(&self, t: f64) -> XiPick<'_> {
        match &self.method {
            XiMethod::Guarded { rungs, fallback, .. } => self
                .rung(rungs, t)
                .map_or(XiPick::Fallback(fallback), XiPick::Rung),
            _ => XiPick::Fixed,
        }
    }

    /// The first rung whose a-priori estimate ρ^(−2N) meets the preset's tolerance at `t`;
    /// `None`: the adaptive fallback.
    #[inline]
    fn rung<'a>(&self, rungs: &'a [Rung], t: f64) -> Option<&'a Rung> {
        // `sing` is always present with a guarded method (non-axisymmetric B).
        let rm1 = self.sing.map_or(0.0, |s| s.rho_minus_one(t));
        rungs.iter().find(|r| rm1 >= r.min_rho_m1)
    }

    /// The convergence factor ρ > 1 of the periodic ξ-rule at temperature `t` (error
    /// ≈ ρ^(−2N); `# Accuracy` on [`BumpyBoundary::with_preset`]); `None` when **B** is
    /// isotropic or axisymmetric (no ξ-quadrature). May be +∞ (b* far from the b-range).
    pub fn xi_convergence_factor(&self, t: f64) -> Option<f64> {
        self.sing.map(|s| 1.0 + s.rho_minus_one(t))
    }

    /// The ξ-rule that [`BumpyBoundary::xi_sums`] and [`BumpyBoundary::rates`] use at
    /// temperature `t`: for a preset the guard's choice (a [`Rule::Periodic`] of the ladder or
    /// the adaptive fallback), for [`BumpyBoundary::with_rule`] the rule given; `None` when no
    /// ξ-quadrature is needed (isotropic or axisymmetric **B**).
    pub fn xi_rule_at(&self, t: f64) -> Option<Rule> {
        match (&self.method, self.pick(t)) {
            (XiMethod::Isotropic { .. } | XiMethod::Axisymmetric, _) => None,
            (_, XiPick::Rung(r)) => Some(Rule::Periodic { nodes: r.nodes }),
            (
                _,
                XiPick::Fallback(Quadrature::Adaptive {
                    abs_tol,
                    rel_tol,
                    max_intervals,
                }),
            ) => Some(Rule::Adaptive {
                abs_tol: *abs_tol,
                rel_tol: *rel_tol,
                max_intervals: *max_intervals,
            }),
            _ => Some(self.rule),
        }
    }

    /// The eight ξ-integrals by the adaptive rule `q`, one integral each.
    fn adaptive_sums(&self, q: &Quadrature, t: f64) -> Result<XiSums, BoundaryError> {
        let b = self.vib.b();
        let (v1, v2, v3) = (b[0][0], b[1][1], b[2][2]);
        let mut out = [0.0; 8];
        for (i, o) in out.iter_mut().enumerate() {
            let mut fail = None;
            let val = q.integrate(0.0, PI / 2.0, |xi| {
                let c = xi.cos();
                let u = c * c;
                let bb = v1 * u + v3 * (1.0 - u);
                match self.cap.functions((v2 - bb) / (t + bb)) {
                    Ok(cf) => {
                        let mut one = XiSums::default();
                        one.add(4.0, u, t, v2, bb, &cf);
                        one.component(i)
                    }
                    Err(e) => {
                        fail = Some(e);
                        0.0
                    }
                }
            });
            if let Some(e) = fail {
                return Err(e.into());
            }
            *o = val?;
        }
        Ok(XiSums {
            a1: out[0],
            a2: out[1],
            a3: out[2],
            x0: out[3],
            y1: out[4],
            y3: out[5],
            f: out[6],
            d: out[7],
        })
    }

    /// The normal vibration bracket of eq. (3.23): T + V₂² + (s²/2)[(V₁² + V₃²)/2 − V₂²] (exact
    /// for any **B** at zero slip); M_N = (1 + e_w)νλ/2 times this without slip or gradient.
    pub(crate) fn normal_bracket(&self, t: f64) -> f64 {
        let b = self.vib.b();
        t + b[1][1] + 0.5 * self.s2 * (0.5 * (b[0][0] + b[2][2]) - b[1][1])
    }

    /// c_m = √2/(π^{3/2} sin²θ).
    pub(crate) fn c_m(&self) -> f64 {
        SQRT2_OVER_PI32 / self.s2
    }

    /// sin²θ.
    pub(crate) fn s2(&self) -> f64 {
        self.s2
    }

    /// σ̄/σ.
    pub(crate) fn sigma_bar(&self) -> f64 {
        self.sigma_bar
    }

    /// **M**, F and D at the flow state `flow` with shielding factor `lambda`, eqs. (3.23),
    /// (3.30), (3.31) (as corrected, see the module docs). Terms the state does not need (no
    /// slip, no velocity gradient) are skipped.
    ///
    /// # Domain
    /// `flow` valid ([`FlowState::validate`]); λ ∈ [0, [`MAX_LAMBDA`]]; with a velocity
    /// gradient, ν < ν_m of the closure (A(ν) of eq. (3.12)). R of eq. (3.19) must not exceed
    /// [`geometry::special::R_MAX`] (T ≳ 1e-200·V₂²), else [`BoundaryError::Geometry`].
    pub fn rates(&self, flow: &FlowState, lambda: f64) -> Result<Rates, BoundaryError> {
        flow.validate()?;
        if !(lambda.is_finite() && (0.0..=MAX_LAMBDA).contains(&lambda)) {
            return Err(out_of_range("lambda", lambda, "[0, 1e50]"));
        }
        let t = flow.temperature;
        let b = self.vib.b();
        let s = self.xi_sums(t)?;
        let c_m = self.c_m();
        let s2 = self.s2;
        let v = flow.slip;
        let mut m = [
            0.5 * s2 * b[0][1] + c_m * v[0] * s.a1,
            self.normal_bracket(t) + c_m * v[1] * s.a2,
            0.5 * s2 * b[1][2] + c_m * v[2] * s.a3,
        ];
        if let Some(g) = flow.grad_u.filter(|_| flow.has_gradient()) {
            let sb = self.sigma_bar;
            // Taylor term about x + σ̄N, ∂u_k/∂x_j (𝔗_ijk + 𝔗_ik N_j), eqs. (3.25), (3.26).
            m[0] += c_m * sb * ((s.a1 - s.y1) * g[0][1] - s.y1 * g[1][0]);
            m[1] += c_m * sb * ((s.x0 + s.a2) * g[1][1] - s.y1 * g[0][0] - s.y3 * g[2][2]);
            m[2] += c_m * sb * ((s.a3 - s.y3) * g[2][1] - s.y3 * g[1][2]);
            // M^c: √(2/π) σ A √T [I_ijk + (2/3) N_i δ_jk] ∂u_k/∂x_j, eqs. (3.17), (3.29).
            let co = self
                .closure
                .eval(flow.nu)
                .map_err(|_| out_of_range("nu", flow.nu, "[0, nu_m) of the closure"))?;
            // νA = (ν/G)(G·A) stays finite at ν = 0; the Π below carries ν, so divide it out
            // by working with νA and a Π without ν.
            let nu_a = co.g_a().value / co.g0().value;
            let kc = SQRT_2_OVER_PI * nu_a * t.sqrt();
            let div = g[0][0] + g[1][1] + g[2][2];
            let mc = [
                -0.5 * s2 * (g[0][1] + g[1][0]),
                (s2 - 2.0) * g[1][1] - 0.5 * s2 * (g[0][0] + g[2][2]) + 2.0 / 3.0 * div,
                -0.5 * s2 * (g[2][1] + g[1][2]),
            ];
            let pre_no_nu = 0.5 * (1.0 + self.e_w) * lambda;
            let pre = pre_no_nu * flow.nu;
            let mut out = [0.0; 3];
            for i in 0..3 {
                out[i] = pre * m[i] + pre_no_nu * kc * mc[i];
            }
            return self.finish(out, &s, flow.nu, lambda);
        }
        let pre = 0.5 * (1.0 + self.e_w) * flow.nu * lambda;
        self.finish([pre * m[0], pre * m[1], pre * m[2]], &s, flow.nu, lambda)
    }

    fn finish(&self, m: [f64; 3], s: &XiSums, nu: f64, lambda: f64) -> Result<Rates, BoundaryError> {
        let c_m = self.c_m();
        let f = (1.0 + self.e_w) * nu * lambda * c_m * s.f;
        let d = (1.0 - self.e_w * self.e_w) * nu * lambda * 0.5 * c_m * s.d;
        Ok(Rates { m, f, d })
    }

    /// How the ξ-integrals are evaluated, for `describe`; with `t`, the rule chosen at that T
    /// and its a-priori error estimate.
    fn xi_method_text(&self, t: Option<f64>) -> String {
        const SYM: &str = "over xi in [0, pi/2], x4 by symmetry";
        let periodic = |n: usize| format!("midpoint (Gauss-Chebyshev in cos 2xi) N = {n} {SYM}");
        let adaptive = |q: &Quadrature| match q {
            Quadrature::Adaptive { rel_tol, abs_tol, .. } => {
                format!("adaptive G7/K15 {SYM} (rel {rel_tol:e}, abs {abs_tol:e})")
            }
            _ => format!("adaptive {SYM}"),
        };
        let rho_m1 = t.and_then(|t| self.sing.map(|s| s.rho_minus_one(t)));
        match &self.method {
            XiMethod::Isotropic { .. } => "closed form (isotropic B: R = 0, no xi-quadrature)".into(),
            XiMethod::Axisymmetric => "closed form (V1^2 = V3^2: R independent of xi)".into(),
            XiMethod::Legendre { order, .. } => format!("Gauss-Legendre n = {order} {SYM}"),
            XiMethod::Periodic { nodes, .. } => match rho_m1 {
                Some(r) => format!(
                    "{} (fixed rule, unguarded: a-priori error rho^-2N = {:.1e}, rho = {:.4})",
                    periodic(*nodes),
                    periodic_estimate(r, *nodes),
                    1.0 + r
                ),
                None => periodic(*nodes),
            },
            XiMethod::Adaptive(q) => adaptive(q),
            XiMethod::Guarded { tol, rungs, fallback } => {
                let first = rungs.first().map_or(0, |r| r.nodes);
                let last = rungs.last().map_or(0, |r| r.nodes);
                match (t.map(|t| self.pick(t)), rho_m1) {
                    (Some(XiPick::Rung(r)), Some(rm1)) => format!(
                        "{} (a-priori error rho^-2N = {:.1e} <= {tol:e}, rho = {:.4}{})",
                        periodic(r.nodes),
                        periodic_estimate(rm1, r.nodes),
                        1.0 + rm1,
                        if r.nodes > first {
                            format!("; N raised from {first}")
                        } else {
                            String::new()
                        }
                    ),
                    (Some(XiPick::Fallback(q)), Some(rm1)) => format!(
                        "{} (fallback: the midpoint rule would need N > {last} for {tol:e}, \
                         rho = {:.6}, rho^-{} = {:.1e})",
                        adaptive(q),
                        1.0 + rm1,
                        2 * last,
                        periodic_estimate(rm1, last)
                    ),
                    _ => format!(
                        "{}; N raised up to {last}, else {}, where the a-priori error \
                         rho^-2N exceeds {tol:e}",
                        periodic(first),
                        adaptive(fallback)
                    ),
                }
            }
        }
    }

    /// What [`BumpyBoundary::rates`] evaluates for any flow state: every term, with gradient
    /// and slip terms marked as evaluated only when the state carries them.
    pub fn describe(&self) -> ModelDescription {
        self.describe_impl(None)
    }

    /// What [`BumpyBoundary::rates`] evaluates for this flow state.
    pub fn describe_for(&self, flow: &FlowState) -> ModelDescription {
        self.describe_impl(Some(flow))
    }

    fn describe_impl(&self, flow: Option<&FlowState>) -> ModelDescription {
        let xi = self.xi_method_text(flow.map(|f| f.temperature));
        let b = self.vib.b();
        let mut terms = vec![Term {
            name: "normal stress and vibration term of M",
            equation: "eq. (3.23)",
            method: "closed form (exact for any B at zero slip)".into(),
        }];
        let mut omitted = Vec::new();
        if b[0][1] != 0.0 || b[1][2] != 0.0 {
            terms.push(Term {
                name: "tangential vibration term of M (B12, B23)",
                equation: "eq. (3.23)",
                method: "closed form".into(),
            });
        } else {
            omitted.push(("tangential vibration term of M", "B12 = B23 = 0"));
        }
        if b[0][2] != 0.0 {
            omitted.push(("B13", "does not enter M (3.23); second order in F, D"));
        }
        let slip = flow.is_none_or(|f| f.slip.iter().any(|v| *v != 0.0));
        if slip {
            terms.push(Term {
                name: "slip term of M",
                equation: "eqs. (3.23), (3.25)",
                method: format!("{xi}{}", if flow.is_none() { "; only when v != 0" } else { "" }),
            });
        } else {
            omitted.push(("slip term of M", "v = 0"));
        }
        let grad = flow.is_none_or(FlowState::has_gradient);
        if grad {
            let when = if flow.is_none() {
                "; only when grad u != 0"
            } else {
                ""
            };
            terms.push(Term {
                name: "velocity-gradient Taylor term of M",
                equation: "eqs. (3.23), (3.25), (3.26)",
                method: format!("{xi}{when}"),
            });
            terms.push(Term {
                name: "corrected-Maxwellian term M^c",
                equation: "eqs. (3.12), (3.17), (3.29)",
                method: format!("closed form, A(nu) from kinetic{when}"),
            });
        } else {
            omitted.push(("velocity-gradient terms of M", "grad u = 0"));
        }
        if self.vib.trace() > 0.0 {
            terms.push(Term {
                name: "energy supply F",
                equation: "eq. (3.30)",
                method: xi.clone(),
            });
        } else {
            omitted.push(("energy supply F", "B = 0 (F = 0 exactly)"));
        }
        if self.e_w < 1.0 {
            terms.push(Term {
                name: "energy dissipation D",
                equation: "eqs. (3.31), (3.32) corrected",
                method: xi,
            });
        } else {
            omitted.push(("energy dissipation D", "e_w = 1 (D = 0 exactly)"));
        }
        ModelDescription {
            boundary: format!(
                "bumpy wall, theta = {:.4}, sigma_bar/sigma = {:.4}, e_w = {}",
                self.wall.theta(),
                self.sigma_bar,
                self.e_w
            ),
            terms,
            omitted,
        }
    }
}

/// The first ξ-rule of a preset: the periodic (midpoint) rule, N measured on the verification
/// grid (the ξ-integrands are functions of cos²ξ, so it is Gauss–Chebyshev in cos 2ξ and needs
/// fewer nodes than Gauss–Legendre, [`geometry::quad::Periodic`]); Accurate is adaptive.
/// [`BumpyBoundary::with_preset`] adds the accuracy guard (ladder and adaptive fallback,
/// `# Accuracy`); `with_rule(.., xi_rule(preset))` is this fixed rule, unguarded.
pub fn xi_rule(preset: Preset) -> Rule {
    match preset {
        Preset::Fast => Rule::Periodic { nodes: FAST_XI_ORDER },
        Preset::Default => Rule::Periodic {
            nodes: DEFAULT_XI_ORDER,
        },
        Preset::Accurate => Rule::Adaptive {
            abs_tol: 0.0,
            rel_tol: 1e-13,
            max_intervals: 200,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vibration::VibrationStats;

    /// One anisotropic case of the ξ-rule measurement: θ, (V_t², V_n², V_τ²), α, T.
    type XiCase = (f64, [f64; 3], f64, f64);

    /// The anisotropic cases of `reference::bumpy::xi_convergence` (θ × V² × α × T).
    fn grid_cases() -> Vec<XiCase> {
        let mut out = Vec::new();
        for theta in [PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0 - 0.01] {
            for fr in [[2.0, 0.0, 1.0], [1.0, 1.5, 0.5]] {
                for alpha in [1.0, 2.0] {
                    for t in [0.01, 1.0, 100.0] {
                        out.push((theta, fr, alpha, t));
                    }
                }
            }
        }
        out
    }

    /// Extremes: V₁² = 0 or V₃² = 0, T ≪ B and T ≫ B, θ → 0 and θ → π/2.
    fn extreme_cases(t_values: &[f64]) -> Vec<XiCase> {
        let mut out = Vec::new();
        for theta in [0.01, PI / 6.0, PI / 2.0 - 1e-6, PI / 2.0] {
            for fr in [[0.0, 1.0, 2.0], [2.0, 1.0, 0.0], [3.0, 0.0, 0.0], [0.0, 2.9, 0.1]] {
                for &t in t_values {
                    out.push((theta, fr, 1.0, t));
                }
            }
        }
        out
    }

    fn try_sums(case: &XiCase, rule: Rule) -> Result<XiSums, BoundaryError> {
        let (theta, fr, alpha, t) = *case;
        let wall = BumpyWall::from_theta(theta)?;
        let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, fr[0], fr[1], fr[2]))?;
        BumpyBoundary::with_rule(wall, 0.9, vib, rule)?.xi_sums(t)
    }

    fn sums(case: &XiCase, rule: Rule) -> XiSums {
        try_sums(case, rule).unwrap()
    }

    /// Adaptive to 1e-14; where round-off (error estimate at 50ε|I| with tiny |I|) stops
    /// it, 1e-13 (the Accurate preset).
    fn reference(case: &XiCase) -> XiSums {
        try_sums(case, EXACT).unwrap_or_else(|_| sums(case, xi_rule(Preset::Accurate)))
    }

    fn max_rel(a: &XiSums, b: &XiSums) -> f64 {
        (0..8)
            .map(|i| {
                let (x, y) = (a.component(i), b.component(i));
                if x == y { 0.0 } else { (x - y).abs() / y.abs() }
            })
            .fold(0.0, f64::max)
    }

    const EXACT: Rule = Rule::Adaptive {
        abs_tol: 0.0,
        rel_tol: 1e-14,
        max_intervals: 4000,
    };

    fn worst(cases: &[XiCase], exact: &[XiSums], rule: Rule) -> f64 {
        cases
            .iter()
            .zip(exact)
            .map(|(c, e)| max_rel(&sums(c, rule), e))
            .fold(0.0, f64::max)
    }

    /// The presets meet their accuracy on the verification grid: Default ≤ 1e-10 and Fast
    /// ≤ 1e-6 relative on every ξ-integral (the preset definitions), against adaptive 1e-14.
    #[test]
    fn xi_presets_meet_their_accuracy_on_the_grid() {
        let cases = grid_cases();
        let exact: Vec<_> = cases.iter().map(reference).collect();
        let d = worst(&cases, &exact, xi_rule(Preset::Default));
        assert!(d <= 1e-10, "Default: {d:e}");
        let f = worst(&cases, &exact, xi_rule(Preset::Fast));
        assert!(f <= 1e-6, "Fast: {f:e}");
    }

    /// The sieve's φ-integrands are not periodic: it rejects [`Rule::Periodic`] with a typed
    /// error rather than integrating them to second order only.
    #[test]
    fn sieve_rejects_the_periodic_rule() {
        use crate::sieve::{SieveBoundary, SieveSpecies};
        let mesh = geometry::sieve::SieveMesh::new(1.4, 1.2).unwrap();
        let species = [SieveSpecies::new(1.0, 0.9).unwrap()];
        let vib = Vibration::from_statistics(VibrationStats::diagonal(1.0, 1.0, 1.5, 0.5)).unwrap();
        let r = SieveBoundary::new(mesh, &species, vib, Rule::Periodic { nodes: 8 });
        assert!(matches!(r, Err(BoundaryError::OutOfRange { value, .. }) if value == 8.0));
    }

    /// The measurement behind the presets (`docs/parts/bumpy.md`): largest relative error of
    /// the eight ξ-integrals for the periodic (midpoint) rule and Gauss–Legendre, N = 3..=16.
    #[test]
    #[ignore = "measurement table; run with --ignored --nocapture"]
    fn xi_rule_table() {
        let sets: [(&str, Vec<XiCase>); 3] = [
            ("grid", grid_cases()),
            (
                "extremes, T in {1, 100, 1e4, 1e8}",
                extreme_cases(&[1.0, 100.0, 1e4, 1e8]),
            ),
            (
                "extremes, T in {1e-2, 1e-4} (T << B)",
                extreme_cases(&[1e-2, 1e-4]),
            ),
        ];
        for (name, cases) in &sets {
            let exact: Vec<_> = cases.iter().map(reference).collect();
            println!("{name} ({} cases)", cases.len());
            println!("| N | periodic | Gauss-Legendre |");
            for n in [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 16, 24, 32, 64] {
                let p = worst(cases, &exact, Rule::Periodic { nodes: n });
                let g = worst(cases, &exact, Rule::GaussLegendre { order: n });
                println!("| {n} | {p:.1e} | {g:.1e} |");
            }
            // A priori convergence factor: the integrands are ∫ w(x')√(T + V₂²x'² + b(1−x'²))dx'
            // over x' ∈ [cos θ, 1], singular in b at b* = −(T + V₂²cos²θ)/sin²θ; b is linear in
            // x = cos 2ξ, so Gauss–Chebyshev converges like ρ^(−2N).
            let mut worst_ratio: f64 = 0.0;
            let mut worst_case = String::new();
            for (c, e) in cases.iter().zip(&exact) {
                let (theta, fr, alpha, t) = *c;
                let (v1, v2, v3) = (
                    alpha * alpha * fr[0],
                    alpha * alpha * fr[1],
                    alpha * alpha * fr[2],
                );
                let (ct, st) = (theta.cos(), theta.sin());
                let bstar = -(t + v2 * ct * ct) / (st * st);
                let xs = (0.5 * (v1 + v3) - bstar) / (0.5 * (v1 - v3)).abs();
                let rho = xs + (xs * xs - 1.0).sqrt();
                for n in [4usize, 6, 8, 12, 16, 24, 32, 64] {
                    let err = max_rel(&sums(c, Rule::Periodic { nodes: n }), e);
                    let est = rho.powi(-2 * n as i32);
                    if err > 1e-14 && err / est > worst_ratio {
                        worst_ratio = err / est;
                        worst_case = format!("{c:?} N={n} rho={rho:.4} err={err:.1e} est={est:.1e}");
                    }
                }
            }
            println!("largest err / rho^(-2N): {worst_ratio:.2e} at {worst_case}");
            for n in [6usize, 8, 9] {
                let mut w = (0.0, String::new());
                for (c, e) in cases.iter().zip(&exact) {
                    let err = max_rel(&sums(c, Rule::Periodic { nodes: n }), e);
                    if err > w.0 {
                        w = (err, format!("{c:?}"));
                    }
                }
                println!("N={n}: worst {:.1e} at {}", w.0, w.1);
            }
        }
    }
}
