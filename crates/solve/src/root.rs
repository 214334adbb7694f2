//! Bracketed root finding (Brent) and a bracket scan for every sign change in a range.
//!
//! Brent's method \[2\] keeps a bracket [b, c] with f(b)·f(c) ≤ 0 at every iteration and takes
//! an inverse-quadratic or secant step (the derivative-free form of Newton acceleration)
//! only when it stays well inside the bracket and shrinks it fast enough; otherwise it bisects.
//! The bracket therefore shrinks at least as fast as bisection every few iterations, and the
//! iteration count is bounded by [`RootConfig::max_iterations`] in any case.

use crate::Preset;
use crate::error::{SolveError, check};
use std::convert::Infallible;

/// Settings of [`find_root`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootConfig {
    /// Converged when the bracket half-width is at most `x_tol·max(1, |x|) + 2ε|x|`
    /// (relative for |x| > 1, absolute below). Finite, ≥ 0.
    pub x_tol: f64,
    /// Also converged when |f(x)| ≤ `f_tol` (0: only an exact zero stops early). Finite, ≥ 0.
    pub f_tol: f64,
    /// Bound on the iterations (function evaluations beyond the two end points). ≥ 1.
    pub max_iterations: usize,
}

impl RootConfig {
    /// The settings of a preset: `x_tol` 1e-8 / 1e-12 / 1e-15, `f_tol` 0, 200 iterations.
    pub fn preset(p: Preset) -> Self {
        let x_tol = match p {
            Preset::Fast => 1e-8,
            Preset::Default => 1e-12,
            Preset::Accurate => 1e-15,
        };
        Self {
            x_tol,
            f_tol: 0.0,
            max_iterations: 200,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        check(
            self.x_tol.is_finite() && self.x_tol >= 0.0,
            "x_tol",
            self.x_tol,
            "finite, >= 0",
        )?;
        check(
            self.f_tol.is_finite() && self.f_tol >= 0.0,
            "f_tol",
            self.f_tol,
            "finite, >= 0",
        )?;
        check(
            self.max_iterations >= 1,
            "max_iterations",
            self.max_iterations as f64,
            ">= 1",
        )
    }
}

impl Default for RootConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// A root found by [`find_root`], with its cost and error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root (the bracket end with the smaller |f|).
    pub x: f64,
    /// f(x), the residual.
    pub f: f64,
    /// Iterations done.
    pub iterations: usize,
    /// Function evaluations (iterations + 2).
    pub evaluations: usize,
    /// The final bracket, ordered (lo ≤ hi), containing a sign change: its width bounds the
    /// error in `x`.
    pub bracket: (f64, f64),
    /// The settings used.
    pub config: RootConfig,
}

/// Bracketed root of `f` on [a, b] by Brent's method \[2\].
///
/// f(a) and f(b) must differ in sign (or one be exactly zero), else `NoBracket`; a non-finite
/// value of f is `NonFinite { x }`; an `Err` from f is returned as `System`; running out of
/// iterations is `NotConverged` with the last residual f(x).
pub fn find_root<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    a: f64,
    b: f64,
    cfg: &RootConfig,
) -> Result<Root, SolveError<E>> {
    cfg.validate().map_err(SolveError::widen)?;
    check(a.is_finite(), "a", a, "finite").map_err(SolveError::widen)?;
    check(b.is_finite(), "b", b, "finite").map_err(SolveError::widen)?;
    let mut eval = |x: f64| -> Result<f64, SolveError<E>> {
        let v = f(x).map_err(SolveError::System)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(SolveError::NonFinite { x })
        }
    };
    let fa = eval(a)?;
    let fb = if a == b { fa } else { eval(b)? };
    brent(eval, a, fa, b, fb, cfg)
}

/// Brent's zeroin on a bracket whose end values are known.
pub(crate) fn brent<E, F: FnMut(f64) -> Result<f64, SolveError<E>>>(
    mut f: F,
    a0: f64,
    fa0: f64,
    b0: f64,
    fb0: f64,
    cfg: &RootConfig,
) -> Result<Root, SolveError<E>> {
    let done = |x: f64, fx: f64, lo: f64, hi: f64, iterations: usize| Root {
        x,
        f: fx,
        iterations,
        evaluations: iterations + 2,
        bracket: (lo.min(hi), lo.max(hi)),
        config: *cfg,
    };
    if fa0 == 0.0 {
        return Ok(done(a0, fa0, a0, a0, 0));
    }
    if fb0 == 0.0 {
        return Ok(done(b0, fb0, b0, b0, 0));
    }
    if (fa0 > 0.0) == (fb0 > 0.0) {
        return Err(SolveError::NoBracket {
            a: a0,
            b: b0,
            fa: fa0,
            fb: fb0,
        });
    }
    let (mut a, mut fa, mut b, mut fb) = (a0, fa0, b0, fb0);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut iterations = 0;
    loop {
        if (fb > 0.0) == (fc > 0.0) {
            // b and c must bracket the root: the previous point a does.
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = (2.0 * f64::EPSILON * b.abs() + cfg.x_tol * b.abs().max(1.0)).max(f64::MIN_POSITIVE);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 || fb.abs() <= cfg.f_tol {
            return Ok(done(b, fb, b, c, iterations));
        }
        if iterations >= cfg.max_iterations {
            return Err(SolveError::NotConverged {
                iterations,
                residual: fb,
            });
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant step.
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation through a, b, c.
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
        iterations += 1;
    }
}

/// The samples of a [`scan_brackets`] and the sign-change brackets found among them.
#[derive(Debug)]
pub struct Scan<E> {
    /// Brackets `(x_i, x_{i+1})` of consecutive finite samples with opposite signs, in scan
    /// order, plus `(x_i, x_i)` for a sample where f is exactly zero. Each holds a root.
    pub brackets: Vec<(f64, f64)>,
    /// Every sample: `Ok(f)` (possibly non-finite) or the caller's error. Brackets never use a
    /// failed or non-finite sample, so a root next to one may be missed: look here.
    pub samples: Vec<(f64, Result<f64, E>)>,
}

/// Sample f at `n` points spanning [a, b] (ends included; `log`: geometrically spaced) and
/// return every sign-change bracket, so that several coexisting roots are all found
/// (roots closer together than the spacing, or of even multiplicity, can be missed).
///
/// `n` below 2 is taken as 2. Non-finite ends, or `log` with an end ≤ 0, give an empty scan
/// (no samples): a valid scan always has at least two samples.
pub fn scan_brackets<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    a: f64,
    b: f64,
    n: usize,
    log: bool,
) -> Scan<E> {
    let mut scan = Scan {
        brackets: Vec::new(),
        samples: Vec::new(),
    };
    if !a.is_finite() || !b.is_finite() || (log && (a <= 0.0 || b <= 0.0)) {
        return scan;
    }
    let n = n.max(2);
    let (la, lb) = if log { (a.ln(), b.ln()) } else { (a, b) };
    let mut prev: Option<(f64, f64)> = None;
    for i in 0..n {
        let t = i as f64 / (n - 1) as f64;
        let x = if i == 0 {
            a
        } else if i == n - 1 {
            b
        } else if log {
            (la + (lb - la) * t).exp()
        } else {
            la + (lb - la) * t
        };
        let v = f(x);
        let good = match &v {
            Ok(y) if y.is_finite() => Some(*y),
            _ => None,
        };
        if let Some(y) = good {
            if y == 0.0 {
                scan.brackets.push((x, x));
            } else if let Some((xp, yp)) = prev
                && yp != 0.0
                && (yp > 0.0) != (y > 0.0)
            {
                scan.brackets.push((xp, x));
            }
            prev = Some((x, y));
        } else {
            prev = None;
        }
        scan.samples.push((x, v));
    }
    scan
}
