//! ODE integration: adaptive Dormand–Prince 5(4) or 8(5,3) (DOP853) with dense output, or
//! fixed-step RK4 (§4.3), with an optional event located on the continuous solution.

use crate::Preset;
use crate::dop853;
use crate::error::{SolveError, check};
use crate::root::{RootConfig, brent};
use std::convert::Infallible;

/// A first-order system dy/dx = f(x, y) of `N` equations.
pub trait OdeSystem<const N: usize> {
    /// The caller's error type.
    type Error: std::error::Error + Send + Sync + 'static;
    /// dy/dx at (x, y); an Err stops the integration and is returned as
    /// [`SolveError::System`].
    fn rhs(&self, x: f64, y: &[f64; N]) -> Result<[f64; N], Self::Error>;

    /// Weight of each component in the Dormand–Prince error norm, each finite and ≥ 0 with a
    /// positive sum (else every weight is taken as 1). Weight 0 excludes a *quadrature*
    /// component — one that no derivative depends on, like ∫g(y) dx — from step-size
    /// control: it is integrated on the steps the other components choose, with their order,
    /// and the other components' trajectory is then exactly that of the system without it.
    /// Default: 1 for every component.
    fn error_weights(&self) -> [f64; N] {
        [1.0; N]
    }

    /// Scale of each component's absolute tolerance: component `i` is controlled to
    /// `atol·s_i + rtol·|y_i|`, each `s_i` finite and > 0 (else every scale is taken as 1). A
    /// component whose values are all O(s) (a hold-up integral that ends at a small target)
    /// needs `s_i` ≈ s: with 1, `atol` would let its relative error grow as `atol/s`.
    /// Default: 1 for every component.
    fn atol_scales(&self) -> [f64; N] {
        [1.0; N]
    }

    /// Whether the Dormand–Prince steps also follow Gustafsson's predictive controller (the
    /// smaller of its factor and the standard one after two accepted steps; crate reference
    /// 6): for a system whose required step shrinks steadily along the solution, where the
    /// standard factor alone keeps proposing about the last step and every other trial is
    /// rejected (the sieve's column, whose errors rise into its packed layer: DOP853 rejected
    /// ~30 % of its trials there). Where the required step does not trend, it only shortens
    /// some steps (the incline's solves took 3–5 % longer with it). Default: false.
    fn predictive_steps(&self) -> bool {
        false
    }

    /// Whether the error `e` of a Dormand–Prince trial stage rejects the step (retried
    /// shorter, as a non-finite stage is) instead of ending the integration: for a system whose
    /// domain ends (a packing limit) where a long trial step may reach past it while the
    /// solution, on shorter steps, stops at an event before it. When the step cannot shrink
    /// further, the last such error is returned. Errors at accepted points always end the
    /// integration. Default: never.
    fn stage_error_rejects_step(&self, e: &Self::Error) -> bool {
        let _ = e;
        false
    }
}

/// An event function g(x, y): the integration stops where it crosses zero.
pub type Event<'a, const N: usize> = &'a dyn Fn(f64, &[f64; N]) -> f64;

/// The integration method and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4) \[1\] with dense output. A step is accepted when the RMS
    /// over components of `err_i / (atol·s_i + rtol·max(|y_i|, |y_i'|))` (weighted by
    /// [`OdeSystem::error_weights`], `s_i` from [`OdeSystem::atol_scales`]) is ≤ 1, where `err_i` is
    /// the embedded 4th-order local-error estimate (the 5th-order solution is propagated).
    DormandPrince {
        /// Relative tolerance, in [0, 1].
        rtol: f64,
        /// Absolute tolerance, finite and ≥ 0; `rtol + atol > 0`.
        atol: f64,
        /// First step size (magnitude; finite, > 0), or `None` for Hairer's estimate.
        initial_step: Option<f64>,
        /// Bound on attempted steps (accepted + rejected), ≥ 1.
        max_steps: usize,
    },
    /// Adaptive Dormand–Prince 8(5,3) (Hairer's DOP853 \[1, §II.10\]): 12 stages, FSAL, the
    /// 8th-order solution propagated, Hairer's error estimate combining the embedded 5th- and
    /// 3rd-order ones, and the 7th-order dense output (three more stages, on the steps whose
    /// continuous extension is kept or locates an event). The norm, weights, scales and
    /// settings are those of [`Method::DormandPrince`]. Fewer right-hand sides than DOPRI5 at
    /// tight tolerances (about 30 % fewer on the sieve's column at rtol 1e-9), more at loose
    /// ones.
    Dop853 {
        /// Relative tolerance, in [0, 1].
        rtol: f64,
        /// Absolute tolerance, finite and ≥ 0; `rtol + atol > 0`.
        atol: f64,
        /// First step size (magnitude; finite, > 0), or `None` for Hairer's estimate.
        initial_step: Option<f64>,
        /// Bound on attempted steps (accepted + rejected), ≥ 1.
        max_steps: usize,
    },
    /// Classical fixed-step fourth-order Runge–Kutta, the method of §4.3. The last step is
    /// shortened to end exactly at `x_end`.
    Rk4 {
        /// Step size (magnitude; finite, > 0).
        step: f64,
        /// Bound on steps, ≥ 1.
        max_steps: usize,
    },
}

/// Settings of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeConfig {
    /// Method and tolerances.
    pub method: Method,
}

impl OdeConfig {
    /// The same settings at relative and absolute tolerance `rtol` (the intermediate fidelity
    /// of a shooting ladder); a fixed-step RK4 has no tolerance and is returned unchanged.
    #[must_use]
    pub fn with_rtol(self, rtol: f64) -> Self {
        match self.method {
            Method::DormandPrince {
                initial_step,
                max_steps,
                ..
            } => OdeConfig {
                method: Method::DormandPrince {
                    rtol,
                    atol: rtol,
                    initial_step,
                    max_steps,
                },
            },
            Method::Dop853 {
                initial_step,
                max_steps,
                ..
            } => OdeConfig {
                method: Method::Dop853 {
                    rtol,
                    atol: rtol,
                    initial_step,
                    max_steps,
                },
            },
            Method::Rk4 { .. } => self,
        }
    }

    /// Dormand–Prince with (rtol, atol) = (1e-6, 1e-9) / (1e-9, 1e-12) / (1e-12, 1e-14) and
    /// at most 100 000 steps.
    pub fn preset(p: Preset) -> Self {
        let (rtol, atol) = match p {
            Preset::Fast => (1e-6, 1e-9),
            Preset::Default => (1e-9, 1e-12),
            Preset::Accurate => (1e-12, 1e-14),
        };
        Self {
            method: Method::DormandPrince {
                rtol,
                atol,
                initial_step: None,
                max_steps: 100_000,
            },
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        match self.method {
            Method::DormandPrince {
                rtol,
                atol,
                initial_step,
                max_steps,
            }
            | Method::Dop853 {
                rtol,
                atol,
                initial_step,
                max_steps,
            } => {
                check(
                    (0.0..=1.0).contains(&rtol),
                    "rtol",
                    rtol,
                    "[0, 1], with rtol + atol > 0",
                )?;
                check(
                    atol.is_finite() && atol >= 0.0,
                    "atol",
                    atol,
                    "finite, >= 0, with rtol + atol > 0",
                )?;
                check(
                    rtol + atol > 0.0,
                    "atol",
                    atol,
                    "finite, >= 0, with rtol + atol > 0",
                )?;
                if let Some(h) = initial_step {
                    check(h.is_finite() && h > 0.0, "initial_step", h, "finite, > 0")?;
                }
                check(max_steps >= 1, "max_steps", max_steps as f64, ">= 1")
            }
            Method::Rk4 { step, max_steps } => {
                check(step.is_finite() && step > 0.0, "step", step, "finite, > 0")?;
                check(max_steps >= 1, "max_steps", max_steps as f64, ">= 1")
            }
        }
    }
}

impl Default for OdeConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// Cost and accuracy record of an integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeInfo {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (Dormand–Prince only; a step with a non-finite stage value is rejected
    /// and retried shorter).
    pub rejected: usize,
    /// Right-hand-side evaluations, including those of event refinement.
    pub rhs_evaluations: usize,
    /// Dormand–Prince: the sum over accepted steps of the largest component of the embedded
    /// local-error estimate — the global error if errors neither grow nor cancel (a rough
    /// indicator, not a bound). `None` for RK4, which has no built-in estimate.
    pub error_estimate: Option<f64>,
    /// The method and settings used.
    pub method: Method,
}

/// Continuous extension of one accepted step.
#[derive(Debug, Clone)]
enum Segment<const N: usize> {
    /// Hairer's DOPRI5 dense-output coefficients and the full step size.
    Dopri { h: f64, r: [[f64; N]; 5] },
    /// Cubic Hermite data: the step (to the event point, if cut short) and the derivatives
    /// at both ends.
    Hermite { h: f64, f0: [f64; N], f1: [f64; N] },
    /// DOP853's 7th-order dense-output coefficients (y = y₀ + the nested polynomial) and the
    /// full step size.
    Dop853 { h: f64, f: Box<[[f64; N]; 7]> },
}

impl<const N: usize> Segment<N> {
    /// The step size the polynomial is scaled to.
    fn h(&self) -> f64 {
        match self {
            Segment::Dopri { h, .. } | Segment::Hermite { h, .. } | Segment::Dop853 { h, .. } => *h,
        }
    }

    /// The state at t = (x − x₀)/h, from the step's ends y0, y1.
    fn eval(&self, y0: &[f64; N], y1: &[f64; N], t: f64) -> [f64; N] {
        match self {
            Segment::Dopri { r, .. } => dopri_dense(r, t),
            // An event step cut to a subnormal length leaves nothing to interpolate.
            Segment::Hermite { h, .. } if *h == 0.0 => *y0,
            Segment::Hermite { h, f0, f1 } => hermite(y0, y1, f0, f1, *h, t),
            Segment::Dop853 { f, .. } => std::array::from_fn(|j| y0[j] + dop853_poly(f, t, j).0),
        }
    }

    /// d/dt of component j at t.
    fn slope(&self, y0: &[f64; N], y1: &[f64; N], t: f64, j: usize) -> f64 {
        match self {
            Segment::Dopri { r, .. } => dopri_dense_slope(r, t, j),
            Segment::Hermite { h, f0, f1 } => hermite_slope(y0, y1, f0, f1, *h, t, j),
            Segment::Dop853 { f, .. } => dop853_poly(f, t, j).1,
        }
    }
}

/// DOP853's dense polynomial of component j at t and its slope:
/// t(F₀ + (1−t)(F₁ + t(F₂ + (1−t)(F₃ + t(F₄ + (1−t)(F₅ + tF₆)))))).
fn dop853_poly<const N: usize>(f: &[[f64; N]; 7], t: f64, j: usize) -> (f64, f64) {
    let (mut v, mut dv) = (0.0, 0.0);
    for (i, fi) in f.iter().rev().enumerate() {
        v += fi[j];
        // Multiplied alternately by t and by 1 − t, innermost first.
        if i % 2 == 0 {
            dv = dv * t + v;
            v *= t;
        } else {
            dv = dv * (1.0 - t) - v;
            v *= 1.0 - t;
        }
    }
    (v, dv)
}

/// y + h·Σ_{i<n} c_i k_i.
fn dop853_combination<const N: usize>(
    y: &[f64; N],
    h: f64,
    c: &[f64],
    k: &[[f64; N]; 16],
    n: usize,
) -> [f64; N] {
    let mut out = *y;
    for (ci, ki) in c.iter().zip(k).take(n) {
        if *ci != 0.0 {
            for j in 0..N {
                out[j] += h * ci * ki[j];
            }
        }
    }
    out
}

/// Which embedded pair [`Ctx::dopri`] steps with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pair {
    Dp5,
    Dp853,
}

impl Pair {
    /// The order q + 1 of the step-size rule err^(−1/(q+1)) (and of Hairer's starting step).
    fn order(self) -> f64 {
        match self {
            Pair::Dp5 => 5.0,
            Pair::Dp853 => 8.0,
        }
    }
}

/// The stages a trial step keeps for its error estimate and continuous extension.
enum Stages<const N: usize> {
    /// DOPRI5: the error estimate h·Σe_i k_i, and k1, k3, …, k7.
    Dp5 { est: [f64; N], k: [[f64; N]; 6] },
    /// DOP853: its 13 stages (16 with the dense output's).
    Dp853 { k: Box<[[f64; N]; 16]> },
}

/// One trial step: the new state, f there (the next step's first stage), and its stages.
struct Trial<const N: usize> {
    y: [f64; N],
    k_new: [f64; N],
    stages: Stages<N>,
}

type TrialResult<const N: usize, S> = Result<Option<Trial<N>>, SolveError<<S as OdeSystem<N>>::Error>>;

impl<const N: usize> Trial<N> {
    /// The scaled error norm of the step from y (≤ 1: accepted): the weighted RMS of DOPRI5's
    /// estimate, or Hairer's combination of DOP853's 5th- and 3rd-order estimates.
    fn error_norm(&self, h: f64, y: &[f64; N], rtol: f64, at: &[f64; N], wt: &[f64; N], wsum: f64) -> f64 {
        if N == 0 {
            return 0.0;
        }
        let sc = |j: usize| at[j] + rtol * y[j].abs().max(self.y[j].abs());
        match &self.stages {
            Stages::Dp5 { est, .. } => {
                ((0..N).map(|j| wt[j] * (est[j] / sc(j)).powi(2)).sum::<f64>() / wsum).sqrt()
            }
            Stages::Dp853 { k } => {
                let (mut e5, mut e3) = (0.0, 0.0);
                for j in 0..N {
                    let (mut a5, mut a3) = (0.0, 0.0);
                    for i in 0..13 {
                        a5 += dop853::E5[i] * k[i][j];
                        a3 += dop853::E3[i] * k[i][j];
                    }
                    e5 += wt[j] * (a5 / sc(j)).powi(2);
                    e3 += wt[j] * (a3 / sc(j)).powi(2);
                }
                if e5 == 0.0 && e3 == 0.0 {
                    0.0
                } else {
                    h.abs() * e5 / ((e5 + 0.01 * e3) * wsum).sqrt()
                }
            }
        }
    }

    /// The largest component of the step's error estimate (the trajectory's error record).
    fn estimate_max(&self, h: f64) -> f64 {
        match &self.stages {
            Stages::Dp5 { est, .. } => est.iter().fold(0.0_f64, |m, e| m.max(e.abs())),
            Stages::Dp853 { k } => (0..N)
                .map(|j| (h * (0..13).map(|i| dop853::E5[i] * k[i][j]).sum::<f64>()).abs())
                .fold(0.0_f64, f64::max),
        }
    }
}

/// The result of [`integrate`].
#[derive(Debug, Clone)]
pub struct Trajectory<const N: usize> {
    /// Accepted points, from x0 to x_end or the event point.
    pub xs: Vec<f64>,
    /// The state at each of `xs`.
    pub ys: Vec<[f64; N]>,
    /// Where the event fired (also the last point), if it did.
    pub event: Option<(f64, [f64; N])>,
    /// Cost, error estimate and settings.
    pub info: OdeInfo,
    segments: Vec<Segment<N>>,
}

impl<const N: usize> Trajectory<N> {
    /// State at any x in the integrated range (DOPRI5 dense output, 4th order; DOP853's, 7th
    /// order; cubic Hermite for RK4, 3rd order locally, matching RK4's 4th-order global error). `None` outside the
    /// range or for non-finite x; from [`integrate_to_end`], `None` except at the two stored
    /// points.
    pub fn at(&self, x: f64) -> Option<[f64; N]> {
        let (&first, &last) = (self.xs.first()?, self.xs.last()?);
        let (lo, hi) = (first.min(last), first.max(last));
        if !(lo..=hi).contains(&x) {
            return None;
        }
        if self.segments.is_empty() || self.segments.len() + 1 != self.xs.len() {
            // From `integrate_to_end` (or a zero-length range): only the stored points.
            return self.xs.iter().position(|&xi| xi == x).map(|i| self.ys[i]);
        }
        let forward = last >= first;
        // Index of the segment whose start is the last point not beyond x.
        let i = self
            .xs
            .partition_point(|&xi| if forward { xi <= x } else { xi >= x })
            .saturating_sub(1)
            .min(self.segments.len() - 1);
        let x0 = self.xs[i];
        let y0 = &self.ys[i];
        if x == x0 {
            return Some(*y0);
        }
        let seg = &self.segments[i];
        let h = seg.h();
        if h == 0.0 {
            return Some(*y0);
        }
        Some(seg.eval(y0, &self.ys[i + 1], (x - x0) / h))
    }
}

impl<const N: usize> Trajectory<N> {
    /// The point (x, y) where component `j`, monotone along the trajectory, takes `value` on
    /// the continuous extension: the step whose stored ends bracket it, then Newton's method on
    /// that step's polynomial with its exact derivative, safeguarded by bisection (a few
    /// polynomial evaluations; for reading a solution in another variable, e.g. a depth
    /// integrated as a state). `None` for `j` ≥ N, a non-finite value, a value outside the
    /// component's range at the stored points, or, between stored points, a trajectory from
    /// [`integrate_to_end`].
    #[must_use]
    pub fn where_component(&self, j: usize, value: f64) -> Option<(f64, [f64; N])> {
        if j >= N || !value.is_finite() {
            return None;
        }
        let (first, last) = (self.ys.first()?[j], self.ys.last()?[j]);
        let inc = last >= first;
        if !((first.min(last))..=(first.max(last))).contains(&value) {
            return None;
        }
        let n = self.xs.len();
        let i = self
            .ys
            .partition_point(|y| if inc { y[j] <= value } else { y[j] >= value })
            .saturating_sub(1)
            .min(n.saturating_sub(2));
        if self.ys[i][j] == value || n < 2 {
            return Some((self.xs[i], self.ys[i]));
        }
        if self.ys[i + 1][j] == value {
            return Some((self.xs[i + 1], self.ys[i + 1]));
        }
        if self.segments.len() + 1 != n {
            return None;
        }
        let seg = &self.segments[i];
        let (x0, y0, y1) = (self.xs[i], &self.ys[i], &self.ys[i + 1]);
        let h = seg.h();
        if h == 0.0 {
            return Some((x0, *y0));
        }
        // The step may end short of its polynomial's θ = 1 (an event).
        let t_end = (self.xs[i + 1] - x0) / h;
        let eval = |t: f64| -> ([f64; N], f64) { (seg.eval(y0, y1, t), seg.slope(y0, y1, t, j)) };
        let (g_lo, g_hi) = (y0[j] - value, y1[j] - value);
        if (g_lo > 0.0) == (g_hi > 0.0) {
            return None;
        }
        let (mut lo, mut hi) = (0.0, t_end);
        let mut t = t_end * (value - y0[j]) / (y1[j] - y0[j]);
        let mut y = eval(t).0;
        for _ in 0..60 {
            let (yt, slope) = eval(t);
            y = yt;
            let g = y[j] - value;
            if g == 0.0 {
                break;
            }
            if (g > 0.0) == (g_lo > 0.0) {
                lo = t;
            } else {
                hi = t;
            }
            let mut next = t - g / slope;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let done = (next - t).abs() <= 4.0 * f64::EPSILON * t_end.max(t.abs());
            t = next;
            if done || hi - lo <= 4.0 * f64::EPSILON * t_end {
                y = eval(t).0;
                break;
            }
        }
        Some((x0 + t * h, y))
    }
}

/// d/dt of component `j` of [`dopri_dense`].
fn dopri_dense_slope<const N: usize>(r: &[[f64; N]; 5], t: f64, j: usize) -> f64 {
    let s = 1.0 - t;
    let c = r[3][j] + s * r[4][j];
    let b = r[2][j] + t * c;
    let a = r[1][j] + s * b;
    let dc = -r[4][j];
    let db = c + t * dc;
    let da = -b + s * db;
    a + t * da
}

/// d/dt of component `j` of [`hermite`].
fn hermite_slope<const N: usize>(
    y0: &[f64; N],
    y1: &[f64; N],
    f0: &[f64; N],
    f1: &[f64; N],
    h: f64,
    t: f64,
    j: usize,
) -> f64 {
    let d00 = 6.0 * t * t - 6.0 * t;
    let d10 = 3.0 * t * t - 4.0 * t + 1.0;
    let d01 = -d00;
    let d11 = 3.0 * t * t - 2.0 * t;
    d00 * y0[j] + d10 * h * f0[j] + d01 * y1[j] + d11 * h * f1[j]
}

pub(crate) fn hermite<const N: usize>(
    y0: &[f64; N],
    y1: &[f64; N],
    f0: &[f64; N],
    f1: &[f64; N],
    h: f64,
    t: f64,
) -> [f64; N] {
    let h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t);
    let h10 = t * (1.0 - t) * (1.0 - t);
    let h01 = t * t * (3.0 - 2.0 * t);
    let h11 = t * t * (t - 1.0);
    std::array::from_fn(|j| h00 * y0[j] + h10 * h * f0[j] + h01 * y1[j] + h11 * h * f1[j])
}

pub(crate) fn dopri_dense<const N: usize>(r: &[[f64; N]; 5], t: f64) -> [f64; N] {
    let s = 1.0 - t;
    std::array::from_fn(|j| r[0][j] + t * (r[1][j] + s * (r[2][j] + t * (r[3][j] + s * r[4][j]))))
}

// Dormand–Prince 5(4) tableau [1, Table II.5.2], dense output [1, §II.6].
pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;
pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// The predictive factor of Gustafsson's controller after an accepted step of length h and
/// error `err` that followed an accepted step of length `h_acc` and error `err_acc`
/// (crate reference 6, as in RADAU5):
/// `SAFETY·(h/h_acc)·(err_acc/err²)^(−exponent)`, clamped as [`step_factor`]. Where the error
/// grows along the solution (a required step that shrinks step by step, as down the sieve's
/// column, whose errors rise steadily into its packed layer), the standard factor keeps
/// proposing the last step and every other trial is rejected; the predictive one follows the
/// trend. The step taken is the smaller of the two proposals ([`OdeSystem::predictive_steps`]).
#[inline(always)]
pub(crate) fn predictive_factor(h_ratio: f64, err: f64, err_acc: f64, exponent: f64, fac_max: f64) -> f64 {
    if err == 0.0 {
        return fac_max;
    }
    (SAFETY * h_ratio * (err_acc / (err * err)).powf(-exponent)).clamp(FAC_MIN, fac_max)
}

/// The error of the earlier step is taken at least this large (a step far inside the
/// tolerance says little about the trend; RADAU5's floor).
const PREDICTIVE_ERR_FLOOR: f64 = 1e-2;

/// Step-size controller: safety factor and bounds on the change per step \[1, §II.4\].
pub(crate) const SAFETY: f64 = 0.9;
pub(crate) const FAC_MIN: f64 = 0.2;
pub(crate) const FAC_MAX: f64 = 5.0;

/// The step-size factor after a step with scaled error `err` (≥ 0, finite):
/// `SAFETY·err^exponent` clamped to [`FAC_MIN`, `fac_max`], `fac_max` for a zero error
/// \[1, §II.4\]. `exponent` is −1/(q + 1) for an embedded estimate of order q.
#[inline(always)]
pub(crate) fn step_factor(err: f64, exponent: f64, fac_max: f64) -> f64 {
    if err == 0.0 {
        fac_max
    } else {
        (SAFETY * err.powf(exponent)).clamp(FAC_MIN, fac_max)
    }
}

/// The absolute tolerance of each component, `atol·s_i` with the scales of `system`
/// ([`OdeSystem::atol_scales`]; all 1 if any is not finite and > 0).
fn atols<const N: usize, S: OdeSystem<N>>(system: &S, atol: f64) -> [f64; N] {
    let s = system.atol_scales();
    if s.iter().all(|v| v.is_finite() && *v > 0.0) {
        s.map(|v| atol * v)
    } else {
        [atol; N]
    }
}

/// The error weights of `system` and their sum; all 1 (sum N) if they are invalid.
fn weights<const N: usize, S: OdeSystem<N>>(system: &S) -> ([f64; N], f64) {
    let w = system.error_weights();
    let sum: f64 = w.iter().sum();
    if w.iter().all(|v| v.is_finite() && *v >= 0.0) && sum > 0.0 && sum.is_finite() {
        (w, sum)
    } else {
        ([1.0; N], N as f64)
    }
}

#[inline(always)]
fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// h·Σ c_m k_m, summed in the order of the terms (fixed-size index loops the compiler unrolls
/// and vectorizes; with zip iterators here the optimizer left `Zip::next` as calls in `run`,
/// +1.5 % instructions per Chapter 4 solve, callgrind).
#[inline(always)]
fn combine<const N: usize, const M: usize>(h: f64, c: [f64; M], k: [&[f64; N]; M]) -> [f64; N] {
    let mut acc = [0.0; N];
    for m in 0..M {
        for j in 0..N {
            acc[j] += c[m] * k[m][j];
        }
    }
    for a in &mut acc {
        *a *= h;
    }
    acc
}

/// y + h·Σ c_m k_m, summed in the order of the terms.
#[inline(always)]
fn axpy<const N: usize, const M: usize>(y: &[f64; N], h: f64, c: [f64; M], k: [&[f64; N]; M]) -> [f64; N] {
    let mut acc = [0.0; N];
    for m in 0..M {
        for j in 0..N {
            acc[j] += c[m] * k[m][j];
        }
    }
    let mut out = *y;
    for j in 0..N {
        out[j] += h * acc[j];
    }
    out
}

/// Integrate from x0 toward x_end (x_end may be < x0).
///
/// If `event` is given, integration stops at the first point after x0 where `event(x, y)`
/// changes sign between accepted steps or is exactly zero at one; the crossing is refined by
/// Brent's method on the continuous solution (DOPRI5 dense output; for RK4 one RK4 step of
/// the needed length from the step start), to ~1e-14 of the step, so its accuracy is the
/// integrator's, not the step's. A zero of `event` at x0 itself does not fire, and two
/// crossings inside one step cancel and are missed.
///
/// # Errors
/// `InvalidConfig` for bad settings or non-finite x0, x_end; `NonFinite` for a non-finite
/// y0, derivative at an accepted point, RK4 stage or event value; `System` for an Err from the
/// right-hand side; `MaxSteps` when the step budget runs out; `StepSizeTooSmall` when the
/// adaptive step falls below 10 ulp of x.
pub fn integrate<const N: usize, S: OdeSystem<N>>(
    system: &S,
    x0: f64,
    y0: [f64; N],
    x_end: f64,
    config: &OdeConfig,
    event: Option<Event<'_, N>>,
) -> Result<Trajectory<N>, SolveError<S::Error>> {
    run(system, x0, y0, x_end, config, event, true)
}

/// [`integrate`] keeping only the start and the end (or event) point: the same steps, the
/// same end state bit for bit, without storing the trajectory or building the continuous
/// extension of steps where no event fires — for a shooting residual that needs only the
/// end. [`Trajectory::at`] answers only at the two stored points.
///
/// # Errors
/// As [`integrate`].
pub fn integrate_to_end<const N: usize, S: OdeSystem<N>>(
    system: &S,
    x0: f64,
    y0: [f64; N],
    x_end: f64,
    config: &OdeConfig,
    event: Option<Event<'_, N>>,
) -> Result<Trajectory<N>, SolveError<S::Error>> {
    run(system, x0, y0, x_end, config, event, false)
}

fn run<const N: usize, S: OdeSystem<N>>(
    system: &S,
    x0: f64,
    y0: [f64; N],
    x_end: f64,
    config: &OdeConfig,
    event: Option<Event<'_, N>>,
    store: bool,
) -> Result<Trajectory<N>, SolveError<S::Error>> {
    config.validate().map_err(SolveError::widen)?;
    check(x0.is_finite(), "x0", x0, "finite").map_err(SolveError::widen)?;
    check(x_end.is_finite(), "x_end", x_end, "finite").map_err(SolveError::widen)?;
    if !finite(&y0) {
        return Err(SolveError::NonFinite { x: x0 });
    }
    let mut ctx = Ctx {
        system,
        evals: 0,
        stage_error: None,
        event,
        store,
    };
    match config.method {
        Method::DormandPrince {
            rtol,
            atol,
            initial_step,
            max_steps,
        }
        | Method::Dop853 {
            rtol,
            atol,
            initial_step,
            max_steps,
        } => {
            let pair = if matches!(config.method, Method::Dop853 { .. }) {
                Pair::Dp853
            } else {
                Pair::Dp5
            };
            ctx.dopri(
                x0,
                y0,
                x_end,
                (rtol, atol),
                initial_step,
                max_steps,
                config.method,
                pair,
            )
        }
        Method::Rk4 { step, max_steps } => ctx.rk4(x0, y0, x_end, step, max_steps, config.method),
    }
}

struct Ctx<'a, const N: usize, S: OdeSystem<N>> {
    system: &'a S,
    evals: usize,
    /// The error of the last trial stage that rejected its step
    /// ([`OdeSystem::stage_error_rejects_step`]), cleared by an accepted step.
    stage_error: Option<S::Error>,
    event: Option<Event<'a, N>>,
    /// Keep every accepted point and its continuous extension ([`integrate`]); else only
    /// the ends ([`integrate_to_end`]).
    store: bool,
}

/// Precision of event refinement, as a fraction of the step.
pub(crate) const EVENT_TOL: RootConfig = RootConfig {
    x_tol: 1e-14,
    f_tol: 0.0,
    max_iterations: 100,
};

impl<const N: usize, S: OdeSystem<N>> Ctx<'_, N, S> {
    /// The right-hand side; `Ok(None)` when it is not finite.
    #[inline(always)]
    fn f(&mut self, x: f64, y: &[f64; N]) -> Result<Option<[f64; N]>, SolveError<S::Error>> {
        self.evals += 1;
        let k = self.system.rhs(x, y).map_err(SolveError::System)?;
        Ok(finite(&k).then_some(k))
    }

    /// The right-hand side, non-finite being an error.
    fn f_req(&mut self, x: f64, y: &[f64; N]) -> Result<[f64; N], SolveError<S::Error>> {
        self.f(x, y)?.ok_or(SolveError::NonFinite { x })
    }

    fn g(&self, x: f64, y: &[f64; N]) -> Result<Option<f64>, SolveError<S::Error>> {
        match self.event {
            None => Ok(None),
            Some(ev) => {
                let v = ev(x, y);
                if v.is_finite() {
                    Ok(Some(v))
                } else {
                    Err(SolveError::NonFinite { x })
                }
            }
        }
    }

    fn info(&self, steps: usize, rejected: usize, err: Option<f64>, method: Method) -> OdeInfo {
        OdeInfo {
            steps,
            rejected,
            rhs_evaluations: self.evals,
            error_estimate: err,
            method,
        }
    }

    /// Hairer's starting step \[1, §II.4\], as a magnitude.
    #[allow(clippy::too_many_arguments, reason = "private helper of `dopri`")]
    fn initial_step(
        &mut self,
        x0: f64,
        y0: &[f64; N],
        f0: &[f64; N],
        span: f64,
        dir: f64,
        rtol: f64,
        atol: f64,
        order: f64,
    ) -> Result<f64, SolveError<S::Error>> {
        let (wt, wsum) = weights(self.system);
        let rms = |v: &dyn Fn(usize) -> f64| -> f64 {
            if N == 0 {
                0.0
            } else {
                ((0..N).map(|j| wt[j] * v(j) * v(j)).sum::<f64>() / wsum).sqrt()
            }
        };
        let at = atols(self.system, atol);
        let sk = |j: usize| at[j] + rtol * y0[j].abs();
        let d0 = rms(&|j| y0[j] / sk(j));
        let d1 = rms(&|j| f0[j] / sk(j));
        let h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(span);
        let y1 = axpy(y0, dir * h0, [1.0], [f0]);
        let f1 = match self.f(x0 + dir * h0, &y1) {
            Ok(Some(f1)) => f1,
            Ok(None) => return Ok(h0),
            Err(SolveError::System(e)) if self.system.stage_error_rejects_step(&e) => return Ok(h0),
            Err(e) => return Err(e),
        };
        let d2 = rms(&|j| (f1[j] - f0[j]) / sk(j)) / h0;
        let m = d1.max(d2);
        let h1 = if m <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / m).powf(1.0 / order)
        };
        Ok((100.0 * h0).min(h1).min(span))
    }

    #[allow(clippy::too_many_arguments, reason = "private worker of `integrate`")]
    fn dopri(
        &mut self,
        x0: f64,
        y0: [f64; N],
        x_end: f64,
        (rtol, atol): (f64, f64),
        initial_step: Option<f64>,
        max_steps: usize,
        method: Method,
        pair: Pair,
    ) -> Result<Trajectory<N>, SolveError<S::Error>> {
        let mut tr = Trajectory {
            xs: vec![x0],
            ys: vec![y0],
            event: None,
            info: self.info(0, 0, Some(0.0), method),
            segments: Vec::new(),
        };
        if x0 == x_end {
            return Ok(tr);
        }
        let dir = (x_end - x0).signum();
        let span = (x_end - x0).abs();
        let mut k1 = self.f_req(x0, &y0)?;
        let mut h = match initial_step {
            Some(h) => h.min(span),
            None => self.initial_step(x0, &y0, &k1, span, dir, rtol, atol, pair.order())?,
        } * dir;
        let (mut x, mut y) = (x0, y0);
        let (wt, wsum) = weights(self.system);
        let at = atols(self.system, atol);
        let mut g_prev = self.g(x0, &y0)?;
        let (mut steps, mut rejected) = (0usize, 0usize);
        let mut err_sum = 0.0;
        let mut fac_max = FAC_MAX;
        // The last accepted step and its error (floored), for the predictive controller.
        let predictive = self.system.predictive_steps();
        let mut accepted: Option<(f64, f64)> = None;
        loop {
            if steps + rejected >= max_steps {
                return Err(SolveError::MaxSteps { steps: max_steps, x });
            }
            if h.abs() <= 10.0 * f64::EPSILON * x.abs() || h.abs() < f64::MIN_POSITIVE {
                return Err(match self.stage_error.take() {
                    Some(e) => SolveError::System(e),
                    None => SolveError::StepSizeTooSmall { x, step: h.abs() },
                });
            }
            let mut last = false;
            if (x + 1.01 * h - x_end) * dir >= 0.0 {
                h = x_end - x;
                last = true;
            }
            let trial = match pair {
                Pair::Dp5 => self.dp5_trial(x, &y, &k1, h),
                Pair::Dp853 => self.dp853_trial(x, &y, &k1, h),
            }?;
            let Some(trial) = trial else {
                // A non-finite stage: retry shorter (the solution may be blowing up).
                rejected += 1;
                h *= FAC_MIN;
                fac_max = 1.0;
                continue;
            };
            let err = trial.error_norm(h, &y, rtol, &at, &wt, wsum);
            if !err.is_finite() {
                rejected += 1;
                h *= FAC_MIN;
                fac_max = 1.0;
                continue;
            }
            let exponent = -1.0 / pair.order();
            let mut fac = step_factor(err, exponent, fac_max);
            if err > 1.0 {
                rejected += 1;
                h *= fac;
                fac_max = 1.0;
                continue;
            }
            steps += 1;
            self.stage_error = None;
            err_sum += trial.estimate_max(h);
            let y_new = trial.y;
            let x_new = if last { x_end } else { x + h };
            let g_new = self.g(x_new, &y_new)?;
            let crossing = matches!((g_prev, g_new), (Some(gp), Some(gn))
                if gn == 0.0 || (gp != 0.0 && (gp > 0.0) != (gn > 0.0)));
            // The continuous extension is built only where it is kept or an event is located.
            let segment = if self.store || crossing {
                Some(self.segment(x, h, &y, &k1, &trial)?)
            } else {
                None
            };
            if let (true, Some(gp), Some(gn), Some(seg)) = (crossing, g_prev, g_new, &segment) {
                let (xe, ye) = if gn == 0.0 {
                    (x_new, y_new)
                } else {
                    let ev = self.event;
                    let gt = |t: f64| -> Result<f64, SolveError<S::Error>> {
                        let yt = seg.eval(&y, &y_new, t);
                        let v = ev.map_or(0.0, |e| e(x + t * h, &yt));
                        if v.is_finite() {
                            Ok(v)
                        } else {
                            Err(SolveError::NonFinite { x: x + t * h })
                        }
                    };
                    let root = brent(gt, 0.0, gp, 1.0, gn, &EVENT_TOL)?;
                    let t = root.x;
                    (if t == 1.0 { x_new } else { x + t * h }, seg.eval(&y, &y_new, t))
                };
                if self.store {
                    tr.segments.push(seg.clone());
                }
                tr.xs.push(xe);
                tr.ys.push(ye);
                tr.event = Some((xe, ye));
                tr.info = self.info(steps, rejected, Some(err_sum), method);
                return Ok(tr);
            }
            g_prev = g_new;
            if let (true, Some(seg)) = (self.store, segment) {
                tr.segments.push(seg);
            }
            if self.store || last {
                tr.xs.push(x_new);
                tr.ys.push(y_new);
            }
            if last {
                tr.info = self.info(steps, rejected, Some(err_sum), method);
                return Ok(tr);
            }
            x = x_new;
            y = y_new;
            k1 = trial.k_new;
            if predictive {
                if let Some((h_acc, err_acc)) = accepted {
                    fac = fac.min(predictive_factor(h / h_acc, err, err_acc, exponent, fac_max));
                }
                accepted = Some((h, err.max(PREDICTIVE_ERR_FLOOR)));
            }
            h *= fac;
            fac_max = FAC_MAX;
        }
    }

    /// One DOPRI5 trial step of size h; `None` if a stage is non-finite (or its error rejects
    /// the step, [`OdeSystem::stage_error_rejects_step`]).
    fn dp5_trial(&mut self, x: f64, y: &[f64; N], k1: &[f64; N], h: f64) -> TrialResult<N, S> {
        let Some((y5, _k2, k3, k4, k5, k6, k7)) = self.dopri_stages(x, y, k1, h)? else {
            return Ok(None);
        };
        // b2 = 0 in DOPRI5: k2 enters neither the solution nor the estimate.
        let est = combine(h, [E1, E3, E4, E5, E6, E7], [k1, &k3, &k4, &k5, &k6, &k7]);
        Ok(Some(Trial {
            y: y5,
            k_new: k7,
            stages: Stages::Dp5 {
                est,
                k: [*k1, k3, k4, k5, k6, k7],
            },
        }))
    }

    /// One DOP853 trial step of size h (12 stages and f at the new point); `None` as
    /// [`Self::dp5_trial`].
    fn dp853_trial(&mut self, x: f64, y: &[f64; N], k1: &[f64; N], h: f64) -> TrialResult<N, S> {
        let mut k = [[0.0; N]; 16];
        k[0] = *k1;
        for s in 1..12 {
            let ys = dop853_combination(y, h, &dop853::A[s], &k, s);
            match self.stage(x + dop853::C[s] * h, &ys)? {
                Some(v) => k[s] = v,
                None => return Ok(None),
            }
        }
        let y8 = dop853_combination(y, h, &dop853::B, &k, 12);
        if !finite(&y8) {
            return Ok(None);
        }
        match self.stage(x + h, &y8)? {
            Some(v) => k[12] = v,
            None => return Ok(None),
        }
        Ok(Some(Trial {
            y: y8,
            k_new: k[12],
            stages: Stages::Dp853 { k: Box::new(k) },
        }))
    }

    /// One stage evaluation: `None` when non-finite or when its error rejects the step.
    fn stage(&mut self, x: f64, y: &[f64; N]) -> Result<Option<[f64; N]>, SolveError<S::Error>> {
        match self.f(x, y) {
            Ok(v) => Ok(v),
            Err(SolveError::System(e)) if self.system.stage_error_rejects_step(&e) => {
                self.stage_error = Some(e);
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// The continuous extension of an accepted step from (x, y) of size h.
    fn segment(
        &mut self,
        x: f64,
        h: f64,
        y: &[f64; N],
        k1: &[f64; N],
        trial: &Trial<N>,
    ) -> Result<Segment<N>, SolveError<S::Error>> {
        Ok(match &trial.stages {
            Stages::Dp5 { k, .. } => {
                let [_, k3, k4, k5, k6, k7] = k;
                let dense = combine(h, [D1, D3, D4, D5, D6, D7], [k1, k3, k4, k5, k6, k7]);
                let ydiff: [f64; N] = std::array::from_fn(|j| trial.y[j] - y[j]);
                let bspl: [f64; N] = std::array::from_fn(|j| h * k1[j] - ydiff[j]);
                Segment::Dopri {
                    h,
                    r: [
                        *y,
                        ydiff,
                        bspl,
                        std::array::from_fn(|j| ydiff[j] - h * k7[j] - bspl[j]),
                        dense,
                    ],
                }
            }
            Stages::Dp853 { k } => {
                // The three extra stages of the dense output [Hairer's dop853, CONTD8].
                let mut k = **k;
                for s in 13..16 {
                    let ys = dop853_combination(y, h, &dop853::A[s], &k, s);
                    k[s] = self.f_req(x + dop853::C[s] * h, &ys)?;
                }
                let dy: [f64; N] = std::array::from_fn(|j| trial.y[j] - y[j]);
                let mut f = [[0.0; N]; 7];
                for j in 0..N {
                    f[0][j] = dy[j];
                    f[1][j] = h * k[0][j] - dy[j];
                    f[2][j] = 2.0 * dy[j] - h * (k[12][j] + k[0][j]);
                }
                for (r, row) in dop853::D.iter().enumerate() {
                    for (i, ki) in k.iter().enumerate() {
                        for j in 0..N {
                            f[3 + r][j] += h * row[i] * ki[j];
                        }
                    }
                }
                Segment::Dop853 { h, f: Box::new(f) }
            }
        })
    }

    /// The six new DOPRI5 stages; `None` if any is non-finite.
    #[allow(clippy::type_complexity, reason = "private: the stage vectors of one step")]
    fn dopri_stages(
        &mut self,
        x: f64,
        y: &[f64; N],
        k1: &[f64; N],
        h: f64,
    ) -> Result<
        Option<(
            [f64; N],
            [f64; N],
            [f64; N],
            [f64; N],
            [f64; N],
            [f64; N],
            [f64; N],
        )>,
        SolveError<S::Error>,
    > {
        macro_rules! stage {
            ($x:expr, $y:expr) => {
                match self.f($x, &$y) {
                    Ok(Some(k)) => k,
                    Ok(None) => return Ok(None),
                    Err(SolveError::System(e)) if self.system.stage_error_rejects_step(&e) => {
                        self.stage_error = Some(e);
                        return Ok(None);
                    }
                    Err(e) => return Err(e),
                }
            };
        }
        let k2 = stage!(x + C2 * h, axpy(y, h, [A21], [k1]));
        let k3 = stage!(x + C3 * h, axpy(y, h, [A31, A32], [k1, &k2]));
        let k4 = stage!(x + C4 * h, axpy(y, h, [A41, A42, A43], [k1, &k2, &k3]));
        let k5 = stage!(x + C5 * h, axpy(y, h, [A51, A52, A53, A54], [k1, &k2, &k3, &k4]));
        let k6 = stage!(
            x + h,
            axpy(y, h, [A61, A62, A63, A64, A65], [k1, &k2, &k3, &k4, &k5])
        );
        let y5 = axpy(y, h, [A71, A73, A74, A75, A76], [k1, &k3, &k4, &k5, &k6]);
        if !finite(&y5) {
            return Ok(None);
        }
        let k7 = stage!(x + h, y5);
        Ok(Some((y5, k2, k3, k4, k5, k6, k7)))
    }

    /// One classical RK4 step of size h from (x, y) with k1 = f(x, y) known.
    fn rk4_step(
        &mut self,
        x: f64,
        y: &[f64; N],
        k1: &[f64; N],
        h: f64,
    ) -> Result<[f64; N], SolveError<S::Error>> {
        let k2 = self.f_req(x + 0.5 * h, &axpy(y, 0.5 * h, [1.0], [k1]))?;
        let k3 = self.f_req(x + 0.5 * h, &axpy(y, 0.5 * h, [1.0], [&k2]))?;
        let k4 = self.f_req(x + h, &axpy(y, h, [1.0], [&k3]))?;
        let y1 = axpy(y, h / 6.0, [1.0, 2.0, 2.0, 1.0], [k1, &k2, &k3, &k4]);
        if finite(&y1) {
            Ok(y1)
        } else {
            Err(SolveError::NonFinite { x: x + h })
        }
    }

    fn rk4(
        &mut self,
        x0: f64,
        y0: [f64; N],
        x_end: f64,
        step: f64,
        max_steps: usize,
        method: Method,
    ) -> Result<Trajectory<N>, SolveError<S::Error>> {
        let mut tr = Trajectory {
            xs: vec![x0],
            ys: vec![y0],
            event: None,
            info: self.info(0, 0, None, method),
            segments: Vec::new(),
        };
        if x0 == x_end {
            return Ok(tr);
        }
        let dir = (x_end - x0).signum();
        let (mut x, mut y) = (x0, y0);
        let mut k1 = self.f_req(x0, &y0)?;
        let mut g_prev = self.g(x0, &y0)?;
        let mut steps = 0usize;
        loop {
            if steps >= max_steps {
                return Err(SolveError::MaxSteps { steps: max_steps, x });
            }
            // Grid points x0 + i·step (no accumulated rounding); the last one is x_end.
            let mut x_new = x0 + dir * step * (steps + 1) as f64;
            let last = (x_new - x_end) * dir > -1e-9 * step;
            if last {
                x_new = x_end;
            }
            let h = x_new - x;
            if h.abs() <= 10.0 * f64::EPSILON * x.abs() {
                return Err(SolveError::StepSizeTooSmall { x, step: h.abs() });
            }
            let y_new = self.rk4_step(x, &y, &k1, h)?;
            let k_new = self.f_req(x_new, &y_new)?;
            steps += 1;
            let g_new = self.g(x_new, &y_new)?;
            if let (Some(gp), Some(gn)) = (g_prev, g_new)
                && (gn == 0.0 || (gp != 0.0 && (gp > 0.0) != (gn > 0.0)))
            {
                let (xe, ye, ke) = if gn == 0.0 {
                    (x_new, y_new, k_new)
                } else {
                    let ev = self.event;
                    let (xs, ys, ks) = (x, y, k1);
                    let gt = |t: f64| -> Result<f64, SolveError<S::Error>> {
                        let yt = self.rk4_step(xs, &ys, &ks, t * h)?;
                        let v = ev.map_or(0.0, |e| e(xs + t * h, &yt));
                        if v.is_finite() {
                            Ok(v)
                        } else {
                            Err(SolveError::NonFinite { x: xs + t * h })
                        }
                    };
                    let t = brent(gt, 0.0, gp, 1.0, gn, &EVENT_TOL)?.x;
                    let xe = if t == 1.0 { x_new } else { x + t * h };
                    let ye = self.rk4_step(x, &y, &k1, xe - x)?;
                    let ke = self.f_req(xe, &ye)?;
                    (xe, ye, ke)
                };
                if self.store {
                    tr.segments.push(Segment::Hermite {
                        h: xe - x,
                        f0: k1,
                        f1: ke,
                    });
                }
                tr.xs.push(xe);
                tr.ys.push(ye);
                tr.event = Some((xe, ye));
                tr.info = self.info(steps, 0, None, method);
                return Ok(tr);
            }
            g_prev = g_new;
            if self.store {
                tr.segments.push(Segment::Hermite { h, f0: k1, f1: k_new });
            }
            if self.store || last {
                tr.xs.push(x_new);
                tr.ys.push(y_new);
            }
            if last {
                tr.info = self.info(steps, 0, None, method);
                return Ok(tr);
            }
            x = x_new;
            y = y_new;
            k1 = k_new;
        }
    }
}
