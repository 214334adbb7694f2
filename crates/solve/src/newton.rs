//! Damped Newton's method for small systems F(x) = 0 of `N` equations in `N` unknowns (the
//! two-unknown shooting of chapter 7 matches two free-surface values to two hold-ups).
//!
//! Each iteration forms the Jacobian J at the iterate x — the caller's
//! ([`NewtonSystem::jacobian`]), forward or central finite differences, a Jacobian passed in
//! from a previous solve ([`solve_warm`]), or optionally Broyden's rank-one update of the
//! last one — and solves J p = −F by LU with partial pivoting (nalgebra) on the scaled
//! Jacobian Ĵ = D_F⁻¹ J D_x (D_x = diag(`x_scale`), D_F = diag(`f_scale`)). A Jacobian whose
//! reciprocal 1-norm condition number 1/(‖Ĵ‖₁‖Ĵ⁻¹‖₁) is below `min_rcond` is a typed
//! [`SolveError::SingularJacobian`], never a NaN step.
//!
//! **Globalisation.** A step that would leave the box [`lower`, `upper`] is shortened along
//! its direction to `boundary_fraction` of the way to the boundary. Then a backtracking line
//! search halves the step fraction λ (at most `max_halvings` times) until the Armijo
//! condition on φ = ½‖F̂‖₂² (F̂ = D_F⁻¹F) holds: φ(x + λp) ≤ (1 − 2·`armijo`·λ)·φ(x), the
//! model slope of φ along the Newton direction being −2φ. A trial point with a non-finite
//! residual counts as no decrease (the step is halved). With `damped = false` every
//! (box-shortened) step is taken as it is: plain Newton.
//!
//! **Convergence** (norms are scaled max-norms, ‖v‖ = maxᵢ |vᵢ|/`x_scale`ᵢ for unknowns and
//! maxᵢ |Fᵢ|/`f_scale`ᵢ for residuals): when the Newton step p at the iterate x satisfies
//! ‖p‖ ≤ `x_tol`·(1 + ‖x‖), the point x + p is evaluated and returned (its error is then
//! of order ‖p‖², and ‖p‖ is recorded as a conservative estimate); or when ‖F(x)‖ ≤ `f_tol`
//! at an evaluated iterate (x0 included).
//!
//! **Cost** is bounded by `max_iterations` and by `max_evaluations` residual evaluations
//! (those of the finite differences and of the line search included).
//!
//! ```
//! use solve::newton::{NewtonConfig, solve};
//! use std::convert::Infallible;
//!
//! // x² + y² = 4, x·y = 1, with a positive box on both unknowns.
//! let f = |x: &[f64; 2]| Ok::<_, Infallible>([x[0] * x[0] + x[1] * x[1] - 4.0, x[0] * x[1] - 1.0]);
//! let cfg = NewtonConfig { lower: [0.0; 2], ..NewtonConfig::default() };
//! let sol = solve(&f, [2.0, 0.3], &cfg).unwrap();
//! let exact = [(6f64.sqrt() + 2f64.sqrt()) / 2.0, (6f64.sqrt() - 2f64.sqrt()) / 2.0];
//! assert!((sol.x[0] - exact[0]).abs() < 1e-12 && (sol.x[1] - exact[1]).abs() < 1e-12);
//! ```

use crate::Preset;
use crate::error::{NewtonPoint, SolveError, check};
use nalgebra::{SMatrix, SVector};
use std::convert::Infallible;

/// nalgebra's dimension types, re-exported for the bound
/// `Const<N>: DimMin<Const<N>, Output = Const<N>>` that the LU of an N×N matrix needs. It holds
/// for every concrete `N` a caller writes (nalgebra implements it up to 127); only code generic
/// over `N` has to repeat it.
pub use nalgebra::{Const, DimMin};

/// A system F(x) = 0 of `N` equations in `N` unknowns.
///
/// Closures `Fn(&[f64; N]) -> Result<[f64; N], E>` implement it (with finite-difference
/// Jacobians); [`WithJacobian`] pairs a closure with an analytic Jacobian.
pub trait NewtonSystem<const N: usize> {
    /// The caller's error type, returned as [`SolveError::System`].
    type Error;

    /// The residual vector F(x).
    fn residual(&self, x: &[f64; N]) -> Result<[f64; N], Self::Error>;

    /// The Jacobian J\[i\]\[j\] = ∂Fᵢ/∂xⱼ at x (row-major), or `None` (the default) for finite
    /// differences of [`Self::residual`] as [`NewtonConfig::differences`] says.
    fn jacobian(&self, x: &[f64; N]) -> Option<Result<[[f64; N]; N], Self::Error>> {
        let _ = x;
        None
    }
}

impl<const N: usize, E, F> NewtonSystem<N> for F
where
    F: Fn(&[f64; N]) -> Result<[f64; N], E>,
{
    type Error = E;

    fn residual(&self, x: &[f64; N]) -> Result<[f64; N], E> {
        self(x)
    }
}

/// A residual closure paired with its analytic (or sensitivity) Jacobian closure.
#[derive(Debug, Clone, Copy)]
pub struct WithJacobian<F, J> {
    /// x ↦ F(x).
    pub residual: F,
    /// x ↦ J(x), row-major: `J[i][j]` = ∂Fᵢ/∂xⱼ.
    pub jacobian: J,
}

impl<const N: usize, E, F, J> NewtonSystem<N> for WithJacobian<F, J>
where
    F: Fn(&[f64; N]) -> Result<[f64; N], E>,
    J: Fn(&[f64; N]) -> Result<[[f64; N]; N], E>,
{
    type Error = E;

    fn residual(&self, x: &[f64; N]) -> Result<[f64; N], E> {
        (self.residual)(x)
    }

    fn jacobian(&self, x: &[f64; N]) -> Option<Result<[[f64; N]; N], E>> {
        Some((self.jacobian)(x))
    }
}

/// Finite-difference scheme of the Jacobian (when the system gives none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Differences {
    /// (F(x + hⱼeⱼ) − F(x))/hⱼ: N evaluations, error O(h) (optimal `fd_step` ≈ √ε).
    Forward,
    /// (F(x + hⱼeⱼ) − F(x − hⱼeⱼ))/2hⱼ: 2N evaluations, error O(h²) (optimal `fd_step` ≈ ε^⅓).
    /// Where one side would leave the box, the one-sided difference into it is used.
    Central,
}

/// Settings of [`solve`] and [`solve_warm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonConfig<const N: usize> {
    /// Converged when the Newton step p satisfies ‖p‖ ≤ `x_tol`·(1 + ‖x‖) (scaled max-norms,
    /// module docs). Finite, ≥ 0.
    pub x_tol: f64,
    /// Also converged when ‖F(x)‖ ≤ `f_tol` (scaled max-norm; 0: only an exact zero stops on
    /// the residual). Finite, ≥ 0.
    pub f_tol: f64,
    /// Bound on the Newton iterations (accepted steps). ≥ 1.
    pub max_iterations: usize,
    /// Bound on the residual evaluations (finite differences and line search included). ≥ 1.
    pub max_evaluations: usize,
    /// Finite-difference scheme, used when the system gives no Jacobian.
    pub differences: Differences,
    /// Relative finite-difference step: hⱼ = `fd_step`·max(|xⱼ|, `x_scale`ⱼ). In (0, 1).
    pub fd_step: f64,
    /// Backtracking line search on ½‖F̂‖² (true), or plain Newton taking every full
    /// (box-shortened) step (false).
    pub damped: bool,
    /// Armijo constant c of the sufficient-decrease test φ(λ) ≤ (1 − 2cλ)·φ(0). In (0, 0.5).
    pub armijo: f64,
    /// Bound on the step halvings of one line search. At most 100.
    pub max_halvings: usize,
    /// Smallest reciprocal 1-norm condition number of the scaled Jacobian accepted for a
    /// Newton step. Finite, in [0, 1).
    pub min_rcond: f64,
    /// Lower bounds of the unknowns (−∞ for none). Not NaN, < `upper`.
    pub lower: [f64; N],
    /// Upper bounds of the unknowns (+∞ for none). Not NaN, > `lower`.
    pub upper: [f64; N],
    /// A step that would leave the box is shortened to this fraction of the way to the
    /// boundary (below 1, iterates stay strictly inside where they start inside). In (0, 1].
    pub boundary_fraction: f64,
    /// Typical magnitude of each unknown: the unit of the convergence test and of the
    /// finite-difference step floor. Finite, > 0.
    pub x_scale: [f64; N],
    /// Typical magnitude of each residual component: the unit of `f_tol`, of the line
    /// search's φ and of the condition estimate. Finite, > 0.
    pub f_scale: [f64; N],
    /// Update the Jacobian by Broyden's rank-one formula after each accepted step instead of
    /// forming it anew (one residual evaluation per iteration instead of N + 1 with forward
    /// differences); a fresh Jacobian is formed whenever an updated (or warm) one gives a
    /// singular system or a failed line search.
    pub broyden: bool,
}

impl<const N: usize> NewtonConfig<N> {
    /// The settings of a preset: `x_tol` 1e-8 / 1e-12 / 1e-14; forward differences with
    /// `fd_step` √ε ≈ 1.5e-8 (Fast, Default) or central with ε^⅓ ≈ 6.1e-6 (Accurate); and for
    /// all three: `f_tol` 0, 50 iterations, 1000 evaluations, damped with `armijo` 1e-4 and 20
    /// halvings, `min_rcond` 1e-12 (a condition number up to 1e12, where a step still keeps
    /// about four digits in f64), no bounds, `boundary_fraction` 0.9, unit scales, no Broyden.
    pub fn preset(p: Preset) -> Self {
        let (x_tol, differences, fd_step) = match p {
            Preset::Fast => (1e-8, Differences::Forward, f64::EPSILON.sqrt()),
            Preset::Default => (1e-12, Differences::Forward, f64::EPSILON.sqrt()),
            Preset::Accurate => (1e-14, Differences::Central, f64::EPSILON.cbrt()),
        };
        Self {
            x_tol,
            f_tol: 0.0,
            max_iterations: 50,
            max_evaluations: 1000,
            differences,
            fd_step,
            damped: true,
            armijo: 1e-4,
            max_halvings: 20,
            min_rcond: 1e-12,
            lower: [f64::NEG_INFINITY; N],
            upper: [f64::INFINITY; N],
            boundary_fraction: 0.9,
            x_scale: [1.0; N],
            f_scale: [1.0; N],
            broyden: false,
        }
    }

    /// `InvalidConfig` naming the first setting out of range (for the per-unknown arrays,
    /// the first component out of range).
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(nonneg(self.x_tol), "x_tol", self.x_tol, "finite, >= 0")?;
        check(nonneg(self.f_tol), "f_tol", self.f_tol, "finite, >= 0")?;
        check(
            self.max_iterations >= 1,
            "max_iterations",
            self.max_iterations as f64,
            ">= 1",
        )?;
        check(
            self.max_evaluations >= 1,
            "max_evaluations",
            self.max_evaluations as f64,
            ">= 1",
        )?;
        check(
            self.fd_step > 0.0 && self.fd_step < 1.0,
            "fd_step",
            self.fd_step,
            "in (0, 1)",
        )?;
        check(
            self.armijo > 0.0 && self.armijo < 0.5,
            "armijo",
            self.armijo,
            "in (0, 0.5)",
        )?;
        check(
            self.max_halvings <= 100,
            "max_halvings",
            self.max_halvings as f64,
            "<= 100",
        )?;
        check(
            self.min_rcond >= 0.0 && self.min_rcond < 1.0,
            "min_rcond",
            self.min_rcond,
            "in [0, 1)",
        )?;
        for i in 0..N {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            check(lo < f64::INFINITY, "lower", lo, "not NaN, < +inf, < upper")?;
            check(hi > f64::NEG_INFINITY, "upper", hi, "not NaN, > -inf, > lower")?;
            check(lo < hi, "upper", hi, "not NaN, > -inf, > lower")?;
        }
        check(
            self.boundary_fraction > 0.0 && self.boundary_fraction <= 1.0,
            "boundary_fraction",
            self.boundary_fraction,
            "in (0, 1]",
        )?;
        for s in self.x_scale {
            check(s.is_finite() && s > 0.0, "x_scale", s, "finite, > 0")?;
        }
        for s in self.f_scale {
            check(s.is_finite() && s > 0.0, "f_scale", s, "finite, > 0")?;
        }
        Ok(())
    }
}

impl<const N: usize> Default for NewtonConfig<N> {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// A root found by [`solve`] or [`solve_warm`], with its cost and error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// The root.
    pub x: [f64; N],
    /// F(x), the residual vector.
    pub f: [f64; N],
    /// Newton iterations (accepted steps).
    pub iterations: usize,
    /// Residual evaluations (finite differences and line search included).
    pub evaluations: usize,
    /// Jacobians formed (analytic or by finite differences; Broyden updates and a warm
    /// Jacobian passed in are not counted).
    pub jacobian_evaluations: usize,
    /// Scaled max-norm of the last step taken (0 if x0 was accepted): when converged on
    /// `x_tol`, a conservative estimate of the error of `x` (which is then of order step²).
    pub step: f64,
    /// The last Jacobian used (row-major; for Broyden, updated to `x`), to pass to
    /// [`solve_warm`] for a nearby problem; `None` if x0 was accepted without one.
    pub jacobian: Option<[[f64; N]; N]>,
    /// The settings used.
    pub config: NewtonConfig<N>,
}

/// The root of `sys` from the start `x0` by damped Newton's method (module docs).
///
/// # Errors
/// `InvalidConfig` for bad settings or an `x0` that is not finite or outside the box;
/// `System` for an error of the caller's residual or Jacobian; `NonFiniteResidual` for a
/// non-finite residual at x0, in a finite difference or in an undamped step;
/// `SingularJacobian`; `LineSearchFailed`; `NewtonNotConverged` (with the last iterate and
/// its residual vector) when the iterations or evaluations run out.
pub fn solve<const N: usize, S>(
    sys: &S,
    x0: [f64; N],
    cfg: &NewtonConfig<N>,
) -> Result<Solution<N>, SolveError<S::Error>>
where
    S: NewtonSystem<N> + ?Sized,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    solve_warm(sys, x0, None, cfg)
}

/// [`solve`] whose first iteration uses `jacobian` (row-major, e.g. [`Solution::jacobian`] of
/// a solve at nearby parameters) instead of forming one: with a warm start x0 this can save
/// the first Jacobian's N (forward) or 2N (central) evaluations. If it gives a singular
/// system or a failed line search, a fresh Jacobian is formed at x0.
///
/// # Errors
/// As [`solve`]; `InvalidConfig` (`jacobian`) for a non-finite entry.
pub fn solve_warm<const N: usize, S>(
    sys: &S,
    x0: [f64; N],
    jacobian: Option<[[f64; N]; N]>,
    cfg: &NewtonConfig<N>,
) -> Result<Solution<N>, SolveError<S::Error>>
where
    S: NewtonSystem<N> + ?Sized,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    cfg.validate().map_err(SolveError::widen)?;
    for i in 0..N {
        let v = x0[i];
        check(
            v.is_finite() && cfg.lower[i] <= v && v <= cfg.upper[i],
            "x0",
            v,
            "finite, in [lower, upper]",
        )
        .map_err(SolveError::widen)?;
    }
    if let Some(j) = &jacobian {
        for v in j.iter().flatten() {
            check(v.is_finite(), "jacobian", *v, "finite").map_err(SolveError::widen)?;
        }
    }
    Run {
        sys,
        cfg,
        evaluations: 0,
        jacobians: 0,
        iterations: 0,
    }
    .iterate(x0, jacobian)
}

/// The state of one solve: the counters the budgets bound.
struct Run<'a, const N: usize, S: ?Sized> {
    sys: &'a S,
    cfg: &'a NewtonConfig<N>,
    evaluations: usize,
    jacobians: usize,
    iterations: usize,
}

fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|c| c.is_finite())
}

impl<const N: usize, S> Run<'_, N, S>
where
    S: NewtonSystem<N> + ?Sized,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    /// F at `x`, or `NewtonNotConverged` at the current iterate `(at, f_at)` when the
    /// evaluation budget is spent.
    fn eval(
        &mut self,
        x: &[f64; N],
        at: &[f64; N],
        f_at: &[f64; N],
    ) -> Result<[f64; N], SolveError<S::Error>> {
        if self.evaluations >= self.cfg.max_evaluations {
            return Err(self.not_converged(at, f_at));
        }
        self.evaluations += 1;
        self.sys.residual(x).map_err(SolveError::System)
    }

    fn not_converged(&self, x: &[f64; N], f: &[f64; N]) -> SolveError<S::Error> {
        SolveError::NewtonNotConverged {
            iterations: self.iterations,
            evaluations: self.evaluations,
            at: NewtonPoint::boxed(x, f),
        }
    }

    /// Scaled max-norm of a vector of unknowns.
    fn norm_x(&self, v: &[f64; N]) -> f64 {
        (0..N).fold(0.0, |m, i| f64::max(m, (v[i] / self.cfg.x_scale[i]).abs()))
    }

    /// Scaled max-norm of a residual vector.
    fn norm_f(&self, f: &[f64; N]) -> f64 {
        (0..N).fold(0.0, |m, i| f64::max(m, (f[i] / self.cfg.f_scale[i]).abs()))
    }

    /// φ = ½‖F̂‖₂², the merit function of the line search.
    fn phi(&self, f: &[f64; N]) -> f64 {
        0.5 * (0..N).map(|i| (f[i] / self.cfg.f_scale[i]).powi(2)).sum::<f64>()
    }

    /// The Jacobian at x (where F = fx): the caller's, or finite differences.
    fn jacobian(&mut self, x: &[f64; N], fx: &[f64; N]) -> Result<[[f64; N]; N], SolveError<S::Error>> {
        self.jacobians += 1;
        if let Some(j) = self.sys.jacobian(x) {
            return j.map_err(SolveError::System);
        }
        let cfg = self.cfg;
        let mut jac = [[0.0; N]; N];
        for j in 0..N {
            let (lo, hi) = (cfg.lower[j], cfg.upper[j]);
            let h = cfg.fd_step * x[j].abs().max(cfg.x_scale[j]);
            let (up, down) = (x[j] + h <= hi, x[j] - h >= lo);
            let mut column = [0.0; N];
            if cfg.differences == Differences::Central && up && down {
                let (mut xp, mut xm) = (*x, *x);
                xp[j] = x[j] + h;
                xm[j] = x[j] - h;
                let fp = self.fd_eval(&xp, x, fx)?;
                let fm = self.fd_eval(&xm, x, fx)?;
                // The step actually represented, not the nominal h.
                let d = xp[j] - xm[j];
                for i in 0..N {
                    column[i] = (fp[i] - fm[i]) / d;
                }
            } else {
                // One-sided, into the box; a box narrower than h: half the wider side.
                let s = if up {
                    h
                } else if down {
                    -h
                } else if hi - x[j] >= x[j] - lo {
                    0.5 * (hi - x[j])
                } else {
                    -0.5 * (x[j] - lo)
                };
                let mut xs = *x;
                xs[j] = x[j] + s;
                let fs = self.fd_eval(&xs, x, fx)?;
                let d = xs[j] - x[j];
                for i in 0..N {
                    column[i] = (fs[i] - fx[i]) / d;
                }
            }
            for i in 0..N {
                jac[i][j] = column[i];
            }
        }
        Ok(jac)
    }

    /// A finite-difference evaluation, which must be finite.
    fn fd_eval(
        &mut self,
        x: &[f64; N],
        at: &[f64; N],
        f_at: &[f64; N],
    ) -> Result<[f64; N], SolveError<S::Error>> {
        let f = self.eval(x, at, f_at)?;
        if all_finite(&f) {
            Ok(f)
        } else {
            Err(SolveError::NonFiniteResidual {
                at: NewtonPoint::boxed(x, &f),
            })
        }
    }

    /// The Newton step p = −J⁻¹F, solved on the scaled Jacobian by LU with partial pivoting,
    /// after the condition check.
    fn newton_step(
        &self,
        jac: &[[f64; N]; N],
        x: &[f64; N],
        f: &[f64; N],
    ) -> Result<[f64; N], SolveError<S::Error>> {
        let cfg = self.cfg;
        let singular = |rcond: f64| SolveError::SingularJacobian {
            x: x.as_slice().into(),
            rcond,
            min_rcond: cfg.min_rcond,
        };
        let jhat = SMatrix::<f64, N, N>::from_fn(|i, j| jac[i][j] * cfg.x_scale[j] / cfg.f_scale[i]);
        if !jhat.iter().all(|v| v.is_finite()) {
            return Err(singular(f64::NAN));
        }
        let lu = jhat.lu();
        let Some(inverse) = lu.try_inverse() else {
            return Err(singular(0.0));
        };
        let norm1 = |m: &SMatrix<f64, N, N>| {
            m.column_iter()
                .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0, f64::max)
        };
        let rcond = 1.0 / (norm1(&jhat) * norm1(&inverse));
        let rcond = if rcond.is_finite() { rcond } else { 0.0 };
        if rcond < cfg.min_rcond || rcond == 0.0 {
            return Err(singular(rcond));
        }
        let minus_f = SVector::<f64, N>::from_fn(|i, _| -f[i] / cfg.f_scale[i]);
        let Some(p) = lu.solve(&minus_f) else {
            return Err(singular(0.0));
        };
        let p: [f64; N] = std::array::from_fn(|j| p[j] * cfg.x_scale[j]);
        if all_finite(&p) { Ok(p) } else { Err(singular(0.0)) }
    }

    /// The largest step fraction in (0, 1] keeping x + λp in the box: 1 if the full step
    /// stays inside, else `boundary_fraction` of the way to the boundary.
    fn box_fraction(&self, x: &[f64; N], p: &[f64; N]) -> f64 {
        let cfg = self.cfg;
        let mut t: f64 = 1.0;
        for i in 0..N {
            let to = x[i] + p[i];
            if to > cfg.upper[i] {
                t = t.min((cfg.upper[i] - x[i]) / p[i]);
            } else if to < cfg.lower[i] {
                t = t.min((cfg.lower[i] - x[i]) / p[i]);
            }
        }
        if t < 1.0 { t * cfg.boundary_fraction } else { 1.0 }
    }

    /// x + λp, clamped into the box (only rounding can push it out).
    fn trial(&self, x: &[f64; N], p: &[f64; N], lambda: f64) -> [f64; N] {
        std::array::from_fn(|i| (x[i] + lambda * p[i]).clamp(self.cfg.lower[i], self.cfg.upper[i]))
    }

    fn iterate(
        mut self,
        x0: [f64; N],
        warm: Option<[[f64; N]; N]>,
    ) -> Result<Solution<N>, SolveError<S::Error>> {
        let cfg = self.cfg;
        let mut x = x0;
        let mut f = self.eval(&x0, &x0, &[f64::NAN; N])?;
        if !all_finite(&f) {
            return Err(SolveError::NonFiniteResidual {
                at: NewtonPoint::boxed(&x, &f),
            });
        }
        let done = |run: &Self, x, f, step, jacobian| Solution {
            x,
            f,
            iterations: run.iterations,
            evaluations: run.evaluations,
            jacobian_evaluations: run.jacobians,
            step,
            jacobian,
            config: *cfg,
        };
        if self.norm_f(&f) <= cfg.f_tol {
            return Ok(done(&self, x, f, 0.0, warm));
        }
        // The Jacobian for the next step, and whether it was formed at x (fresh) or is a
        // warm or Broyden-updated one (which a failure replaces by a fresh one).
        let mut jac: Option<([[f64; N]; N], bool)> = warm.map(|j| (j, false));
        loop {
            if self.iterations >= cfg.max_iterations {
                return Err(self.not_converged(&x, &f));
            }
            let (j, fresh) = match jac {
                Some(v) => v,
                None => (self.jacobian(&x, &f)?, true),
            };
            let p = match self.newton_step(&j, &x, &f) {
                Ok(p) => p,
                Err(_) if !fresh => {
                    jac = None;
                    continue;
                }
                Err(e) => return Err(e),
            };
            let small = self.norm_x(&p) <= cfg.x_tol * (1.0 + self.norm_x(&x));
            // Line search: a converged step or plain Newton takes the first trial as it is.
            let phi0 = self.phi(&f);
            let mut lambda = self.box_fraction(&x, &p);
            let halvings = if cfg.damped && !small { cfg.max_halvings } else { 0 };
            let mut accepted = None;
            for _ in 0..=halvings {
                let xt = self.trial(&x, &p, lambda);
                let ft = self.eval(&xt, &x, &f)?;
                let finite = all_finite(&ft);
                if !cfg.damped || small {
                    if !finite {
                        return Err(SolveError::NonFiniteResidual {
                            at: NewtonPoint::boxed(&xt, &ft),
                        });
                    }
                    accepted = Some((xt, ft));
                    break;
                }
                if finite && self.phi(&ft) <= (1.0 - 2.0 * cfg.armijo * lambda) * phi0 {
                    accepted = Some((xt, ft));
                    break;
                }
                lambda *= 0.5;
            }
            let Some((xt, ft)) = accepted else {
                if !fresh {
                    jac = None;
                    continue;
                }
                return Err(SolveError::LineSearchFailed {
                    iterations: self.iterations,
                    at: NewtonPoint::boxed(&x, &f),
                    step: lambda * 2.0,
                });
            };
            self.iterations += 1;
            let s: [f64; N] = std::array::from_fn(|i| xt[i] - x[i]);
            let step = self.norm_x(&s);
            let used = if cfg.broyden {
                broyden_update(&j, &s, &f, &ft, &cfg.x_scale)
            } else {
                j
            };
            jac = cfg.broyden.then_some((used, false));
            x = xt;
            f = ft;
            if small || self.norm_f(&f) <= cfg.f_tol {
                return Ok(done(&self, x, f, step, Some(used)));
            }
        }
    }
}

/// Broyden's ("good") rank-one update in the scaled unknowns: J + (y − Js)·(D⁻²s)ᵀ/(sᵀD⁻²s),
/// with s the step, y the change of F and D = diag(x_scale); J unchanged for a zero step.
fn broyden_update<const N: usize>(
    j: &[[f64; N]; N],
    s: &[f64; N],
    f0: &[f64; N],
    f1: &[f64; N],
    x_scale: &[f64; N],
) -> [[f64; N]; N] {
    let w: [f64; N] = std::array::from_fn(|k| s[k] / (x_scale[k] * x_scale[k]));
    let denom: f64 = (0..N).map(|k| w[k] * s[k]).sum();
    if !(denom > 0.0 && denom.is_finite()) {
        return *j;
    }
    let mut out = *j;
    for i in 0..N {
        let js: f64 = (0..N).map(|k| j[i][k] * s[k]).sum();
        let r = (f1[i] - f0[i]) - js;
        for k in 0..N {
            out[i][k] += r * w[k] / denom;
        }
    }
    if out.iter().flatten().all(|v| v.is_finite()) {
        out
    } else {
        *j
    }
}
