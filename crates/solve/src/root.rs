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

/// [`find_root`] on a bracket whose end values f(a), f(b) are already known (e.g. from a
/// scan): no evaluation is spent on the ends. Same errors as [`find_root`].
pub fn find_root_from<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    cfg: &RootConfig,
) -> Result<Root, SolveError<E>> {
    cfg.validate().map_err(SolveError::widen)?;
    for (name, v) in [("a", a), ("b", b), ("f(a)", fa), ("f(b)", fb)] {
        check(v.is_finite(), name, v, "finite").map_err(SolveError::widen)?;
    }
    let eval = |x: f64| -> Result<f64, SolveError<E>> {
        let v = f(x).map_err(SolveError::System)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(SolveError::NonFinite { x })
        }
    };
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

/// Settings of [`scan_adaptive`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanConfig {
    /// Points of the fine grid spanning [a, b] (ends included), ≥ 2: the resolution of
    /// [`scan_brackets`] with the same `n`.
    pub points: usize,
    /// The first pass evaluates every `stride`-th fine point (and the last), ≥ 1; 1 is the
    /// plain fine scan.
    pub stride: usize,
    /// Geometric spacing (both ends > 0).
    pub log: bool,
    /// An interval is halved when ln|f| bends at one of its ends by more than this: the
    /// change of slope of ln|f| across the sample times the spacing (the deviation from a
    /// power law, in ln|f|), finite, ≥ 0.
    pub bend: f64,
}

impl ScanConfig {
    /// The settings of a preset, the same for every preset (the resolution of a scan is a
    /// property of the residual, not of the accuracy asked for; the Chapter 4 solves were
    /// measured with them, docs/performance.md): 72 points, stride 8, bend 0.5, uniform
    /// spacing (a caller whose range spans decades sets `log`).
    pub fn preset(p: Preset) -> Self {
        // One value for every preset, spelled out per preset so that a change is deliberate.
        let (points, stride, bend) = match p {
            Preset::Fast | Preset::Default | Preset::Accurate => (72, 8, 0.5),
        };
        Self {
            points,
            stride,
            log: false,
            bend,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        check(self.points >= 2, "points", self.points as f64, ">= 2")?;
        check(self.stride >= 1, "stride", self.stride as f64, ">= 1")?;
        check(
            self.bend.is_finite() && self.bend >= 0.0,
            "bend",
            self.bend,
            "finite, >= 0",
        )
    }
}

impl Default for ScanConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// The sign-change brackets of f on the fine grid of `cfg`, evaluating f on every
/// `stride`-th grid point first and halving an interval (down to the fine spacing) only
/// where a root may hide in it.
///
/// An interval between consecutive samples is halved when
/// - f changes sign or vanishes on it (so that several roots inside are separated as the
///   fine scan separates them),
/// - f could be evaluated at one end and not at the other (the fine scan may find brackets
///   next to the edge of the domain),
/// - |f| has a local minimum over the samples at one of its ends (a pair of roots can hide
///   next to it without a sign change), or
/// - ln|f| bends at one of its ends by more than `bend` (see [`ScanConfig::bend`]).
///
/// Elsewhere f follows a power law (in the grid variable) between samples and the fine scan
/// would find no bracket there. The result has the form of [`scan_brackets`] (samples in
/// increasing grid order); with `stride = 1` it is identical to it. Like any scan it can miss
/// a pair of roots narrower than the spacing it sampled at.
///
/// # Errors
/// `InvalidConfig` for bad settings. Non-finite ends, or `log` with an end ≤ 0, give an
/// empty scan (no samples), as in [`scan_brackets`].
pub fn scan_adaptive<E, F: FnMut(f64) -> Result<f64, E>>(
    mut f: F,
    a: f64,
    b: f64,
    cfg: &ScanConfig,
) -> Result<Scan<E>, SolveError<Infallible>> {
    scan_adaptive_batch(|xs| xs.iter().map(|&x| f(x)).collect(), a, b, cfg)
}

/// [`scan_adaptive`] with f evaluated a batch at a time: the points of the first pass, then
/// those of each halving pass (independent of each other, so the caller may evaluate them
/// in parallel; the result does not depend on the order). `eval` must return one value per
/// point, in order.
///
/// # Errors
/// As [`scan_adaptive`]; `InvalidConfig` (`batch`) if `eval` returns a wrong number of
/// values.
pub fn scan_adaptive_batch<E, F: FnMut(&[f64]) -> Vec<Result<f64, E>>>(
    mut eval: F,
    a: f64,
    b: f64,
    cfg: &ScanConfig,
) -> Result<Scan<E>, SolveError<Infallible>> {
    let mut scan = AdaptiveScan::new(a, b, cfg)?;
    loop {
        let xs = scan.next_batch();
        if xs.is_empty() {
            return Ok(scan.finish());
        }
        scan.feed(eval(&xs))?;
    }
}

/// The adaptive scan of [`scan_adaptive`] as a resumable state: ask for the next batch of
/// points, feed their values, repeat until the batch is empty, then [`Self::finish`]. Between
/// passes the brackets found so far ([`Self::brackets`]) are available, so that a caller can
/// start refining a root while the scan goes on. Bounded: every pass adds a sample or is the
/// last, so there are at most `points` passes.
#[derive(Debug)]
pub struct AdaptiveScan<E> {
    cfg: ScanConfig,
    a: f64,
    b: f64,
    values: Vec<Option<Result<f64, E>>>,
    finite: Vec<Option<f64>>,
    /// Grid indices of the batch handed out and not yet fed.
    pending: Vec<usize>,
    started: bool,
    empty: bool,
}

impl<E> AdaptiveScan<E> {
    /// A scan of [a, b] with `cfg`; non-finite ends, or `log` with an end ≤ 0, give a scan with
    /// no points (as [`scan_brackets`]).
    ///
    /// # Errors
    /// `InvalidConfig` for bad settings.
    pub fn new(a: f64, b: f64, cfg: &ScanConfig) -> Result<Self, SolveError<Infallible>> {
        cfg.validate()?;
        let empty = !a.is_finite() || !b.is_finite() || (cfg.log && (a <= 0.0 || b <= 0.0));
        let n = cfg.points;
        Ok(Self {
            cfg: *cfg,
            a,
            b,
            values: (0..n).map(|_| None).collect(),
            finite: vec![None; n],
            pending: Vec::new(),
            started: false,
            empty,
        })
    }

    fn grid(&self, i: usize) -> f64 {
        let n = self.cfg.points;
        if i == 0 {
            self.a
        } else if i == n - 1 {
            self.b
        } else if self.cfg.log {
            let (la, lb) = (self.a.ln(), self.b.ln());
            (la + (lb - la) * (i as f64 / (n - 1) as f64)).exp()
        } else {
            self.a + (self.b - self.a) * (i as f64 / (n - 1) as f64)
        }
    }

    /// The points of the next pass (the first pass, then the midpoints of the intervals where
    /// a root may hide); empty when the scan is complete. Calling it again before
    /// [`Self::feed`] returns the same batch.
    pub fn next_batch(&mut self) -> Vec<f64> {
        if self.empty {
            return Vec::new();
        }
        if self.pending.is_empty() {
            self.pending = if self.started {
                self.halves()
            } else {
                self.first_pass()
            };
            self.started = true;
        }
        self.pending.iter().map(|&i| self.grid(i)).collect()
    }

    /// The values at the points of the last [`Self::next_batch`], in order.
    ///
    /// # Errors
    /// `InvalidConfig` (`batch`) for a wrong number of values.
    pub fn feed(&mut self, vs: Vec<Result<f64, E>>) -> Result<(), SolveError<Infallible>> {
        check(
            vs.len() == self.pending.len(),
            "batch",
            vs.len() as f64,
            "one value per point of the last batch",
        )?;
        for (i, v) in std::mem::take(&mut self.pending).into_iter().zip(vs) {
            self.finite[i] = match &v {
                Ok(y) if y.is_finite() => Some(*y),
                _ => None,
            };
            self.values[i] = Some(v);
        }
        Ok(())
    }

    fn first_pass(&self) -> Vec<usize> {
        let n = self.cfg.points;
        let mut first: Vec<usize> = (0..n).step_by(self.cfg.stride).collect();
        if first.last() != Some(&(n - 1)) {
            first.push(n - 1);
        }
        first
    }

    /// Midpoints of the intervals to halve (module rule of [`scan_adaptive`]).
    fn halves(&self) -> Vec<usize> {
        let (values, finite) = (&self.values, &self.finite);
        let idx: Vec<usize> = (0..self.cfg.points).filter(|&i| values[i].is_some()).collect();
        let m = idx.len();
        let suspicious: Vec<bool> = (0..m)
            .map(|k| {
                let Some(y) = finite[idx[k]] else { return false };
                let left = if k > 0 {
                    finite[idx[k - 1]].map(|v| (idx[k - 1], v))
                } else {
                    None
                };
                let right = if k + 1 < m {
                    finite[idx[k + 1]].map(|v| (idx[k + 1], v))
                } else {
                    None
                };
                let local_min = (left.is_some() || right.is_some())
                    && left.is_none_or(|(_, l)| y.abs() <= l.abs())
                    && right.is_none_or(|(_, r)| y.abs() <= r.abs());
                let bend = match (left, right) {
                    (Some((il, l)), Some((ir, r))) if l != 0.0 && r != 0.0 && y != 0.0 => {
                        let (gl, gc, gr) = (l.abs().ln(), y.abs().ln(), r.abs().ln());
                        let (hl, hr) = ((idx[k] - il) as f64, (ir - idx[k]) as f64);
                        let slope_change = (gr - gc) / hr - (gc - gl) / hl;
                        (slope_change * hl.max(hr)).abs() > self.cfg.bend
                    }
                    _ => false,
                };
                local_min || bend
            })
            .collect();
        let mut halves = Vec::new();
        for k in 0..m.saturating_sub(1) {
            let (i, j) = (idx[k], idx[k + 1]);
            if j - i < 2 {
                continue;
            }
            let refine = match (finite[i], finite[j]) {
                (Some(y0), Some(y1)) => {
                    y0 == 0.0 || y1 == 0.0 || (y0 > 0.0) != (y1 > 0.0) || suspicious[k] || suspicious[k + 1]
                }
                (Some(_), None) | (None, Some(_)) => true,
                (None, None) => false,
            };
            if refine {
                halves.push((i + j) / 2);
            }
        }
        halves
    }

    /// The sign-change brackets among the samples so far, with the end values:
    /// `((x_i, f_i), (x_j, f_j))` for consecutive evaluable samples of opposite sign, and
    /// `((x, 0), (x, 0))` for an exact zero.
    pub fn brackets(&self) -> Vec<((f64, f64), (f64, f64))> {
        let mut out = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        for i in 0..self.cfg.points {
            if self.values[i].is_none() {
                continue;
            }
            match self.finite[i] {
                Some(y) => {
                    let x = self.grid(i);
                    if y == 0.0 {
                        out.push(((x, 0.0), (x, 0.0)));
                    } else if let Some((xp, yp)) = prev
                        && yp != 0.0
                        && (yp > 0.0) != (y > 0.0)
                    {
                        out.push(((xp, yp), (x, y)));
                    }
                    prev = Some((x, y));
                }
                None => prev = None,
            }
        }
        out
    }

    /// The samples and brackets, as [`scan_brackets`] returns them.
    pub fn finish(self) -> Scan<E> {
        let brackets = self.brackets().into_iter().map(|(l, h)| (l.0, h.0)).collect();
        let grid: Vec<f64> = (0..self.cfg.points).map(|i| self.grid(i)).collect();
        let samples = self
            .values
            .into_iter()
            .zip(grid)
            .filter_map(|(v, x)| v.map(|v| (x, v)))
            .collect();
        Scan { brackets, samples }
    }
}

/// One round of a paired secant ([`secant_pair_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStep {
    /// The root of the chord through the two evaluated points.
    pub next: f64,
    /// The two points evaluated, the first being the iterate.
    pub points: [f64; 2],
    /// f at the two points.
    pub values: [f64; 2],
}

impl PairStep {
    /// |next − points\[i\]|, the step from evaluated point i.
    #[must_use]
    pub fn step_from(&self, i: usize) -> f64 {
        (self.next - self.points[i]).abs()
    }

    /// The step from the evaluated point nearest to `next`.
    #[must_use]
    pub fn step(&self) -> f64 {
        self.step_from(0).min(self.step_from(1))
    }
}

/// The points of one paired round: x and x + h, the offset taken on the other side where it
/// would leave [lo, hi].
fn pair_points<E>(x: f64, h: f64, (lo, hi): (f64, f64)) -> Result<[f64; 2], SolveError<E>> {
    let x1 = if (lo..=hi).contains(&(x + h)) {
        x + h
    } else {
        x - h
    };
    if !(lo..=hi).contains(&x1) || x1 == x {
        return Err(SolveError::LeftInterval { x: x1, lo, hi });
    }
    Ok([x, x1])
}

/// The root of the chord through the evaluated pair, inside [lo, hi]; an exact zero at a point
/// is that point.
fn pair_chord<E>(
    points: [f64; 2],
    values: [Result<f64, E>; 2],
    (lo, hi): (f64, f64),
) -> Result<PairStep, SolveError<E>> {
    let mut fs = [0.0; 2];
    for ((v, r), xi) in fs.iter_mut().zip(values).zip(points) {
        *v = r.map_err(SolveError::System)?;
        if !v.is_finite() {
            return Err(SolveError::NonFinite { x: xi });
        }
    }
    let ([x0, x1], [f0, f1]) = (points, fs);
    let next = if f0 == 0.0 {
        x0
    } else if f1 == 0.0 {
        x1
    } else if f1 == f0 {
        return Err(SolveError::LeftInterval { x: x1, lo, hi });
    } else {
        x1 - f1 * (x1 - x0) / (f1 - f0)
    };
    if !next.is_finite() || next < lo || next > hi {
        return Err(SolveError::LeftInterval { x: next, lo, hi });
    }
    Ok(PairStep {
        next,
        points,
        values: fs,
    })
}

/// One round of a paired secant: f at x and at x + h evaluated together (`f` receives both
/// points, so that the caller can evaluate them in parallel; the offset is taken on the other
/// side where x + h would leave [lo, hi]), and the root of the chord through the two. With
/// |h| about the error of x, the next iterate's error is about c·e·|e − h| (c = f''/2f'):
/// quadratic, like Newton's method, at the cost of one evaluation on two cores.
///
/// # Errors
/// `InvalidConfig` for a non-finite or zero `h` or an `x` outside [lo, hi]; `LeftInterval`
/// when the chord is flat or its root leaves [lo, hi]; `NonFinite`, `System` from f.
pub fn secant_pair_step<E, F: FnOnce([f64; 2]) -> [Result<f64, E>; 2]>(
    f: F,
    x: f64,
    h: f64,
    bounds: (f64, f64),
) -> Result<PairStep, SolveError<E>> {
    check_pair_start(x, h, bounds).map_err(SolveError::widen)?;
    let points = pair_points(x, h, bounds)?;
    pair_chord(points, f(points), bounds)
}

fn check_pair_start(x: f64, h: f64, (lo, hi): (f64, f64)) -> Result<(), SolveError<Infallible>> {
    check(h.is_finite() && h != 0.0, "h", h, "finite, non-zero")?;
    check(
        lo.is_finite() && hi.is_finite() && lo <= x && x <= hi,
        "x",
        x,
        "inside [lo, hi], both finite",
    )
}

/// The settings of the paired iterations: `cfg` valid, `rel_tol` finite and ≥ 0.
fn check_pair_settings(cfg: &RootConfig, rel_tol: f64) -> Result<(), SolveError<Infallible>> {
    cfg.validate()?;
    check(
        rel_tol.is_finite() && rel_tol >= 0.0,
        "rel_tol",
        rel_tol,
        "finite, >= 0",
    )
}

/// `NotConverged` (with the last residual) when another round of two evaluations would
/// exceed `cfg.max_iterations`.
fn check_budget<E>(evaluations: usize, cfg: &RootConfig, last_f: f64) -> Result<(), SolveError<E>> {
    if evaluations + 2 > cfg.max_iterations {
        return Err(SolveError::NotConverged {
            iterations: evaluations,
            residual: last_f,
        });
    }
    Ok(())
}

/// The offset of the next round: a tenth of the last step (so that the pair nearly brackets
/// the next iterate's error), at least `floor`, in the direction of the last step.
fn next_offset(step: &PairStep, floor: f64) -> f64 {
    let near = if step.step_from(0) <= step.step_from(1) {
        step.points[0]
    } else {
        step.points[1]
    };
    (0.1 * step.step()).max(floor).copysign(step.next - near)
}

/// A root polished by [`paired_polish`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polished {
    /// The last chord root (not evaluated).
    pub x: f64,
    /// The error estimate of `x`: the last step, or the bound ρ/(1 − ρ)·step of a contraction
    /// with rate ρ (the ratio of the last two steps) where that is smaller.
    pub step: f64,
    /// Evaluations of f done.
    pub evaluations: usize,
}

/// Paired secant rounds ([`secant_pair_step`]) from `x0` with first offset `h0` until the
/// error estimate of the next iterate ([`Polished::step`]) is at most `x_tol + rel_tol·|x|`
/// (`x_tol` of `cfg`; `rel_tol` about the accuracy f is computed to); later offsets follow
/// `next_offset` with floor 10·(x_tol + rel_tol·|x|), so that the noise of f does not
/// dominate a chord. The converged iterate is returned unevaluated: a predictor for a more
/// accurate f.
///
/// # Errors
/// As [`secant_pair_step`]; `InvalidConfig` for bad settings; `NotConverged` when the next
/// round would exceed `cfg.max_iterations` evaluations. Any of these means: fall back to a
/// bracketing method.
pub fn paired_polish<E, F: FnMut([f64; 2]) -> [Result<f64, E>; 2]>(
    mut f: F,
    x0: f64,
    h0: f64,
    bounds: (f64, f64),
    rel_tol: f64,
    cfg: &RootConfig,
) -> Result<Polished, SolveError<E>> {
    check_pair_settings(cfg, rel_tol).map_err(SolveError::widen)?;
    let (mut x, mut h) = (x0, h0);
    let mut evaluations = 0;
    let mut last_step: Option<f64> = None;
    let mut last_f = f64::NAN;
    loop {
        check_budget(evaluations, cfg, last_f)?;
        let round = secant_pair_step(&mut f, x, h, bounds)?;
        evaluations += 2;
        let step = round.step();
        let estimate = match last_step {
            Some(prev) if step < prev => {
                let rho = step / prev;
                step.min(rho / (1.0 - rho) * step)
            }
            _ => step,
        };
        let tol = cfg.x_tol + rel_tol * round.next.abs();
        if estimate <= tol {
            return Ok(Polished {
                x: round.next,
                step: estimate,
                evaluations,
            });
        }
        last_step = Some(step);
        last_f = round.values[0];
        h = next_offset(&round, 10.0 * tol);
        x = round.next;
    }
}

/// A root accepted by [`accept_pairs`]: an evaluated point and what its evaluation produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Accepted<T> {
    /// The accepted point.
    pub x: f64,
    /// f there.
    pub f: f64,
    /// What the evaluation of `x` produced besides f (e.g. a whole solution).
    pub payload: T,
    /// |x − root of the chord through x and its partner|: the a-posteriori error estimate of
    /// `x` (a secant step from a pair much closer together than the step itself).
    pub step: f64,
    /// Evaluations of f done (candidates and partners).
    pub evaluations: usize,
    /// The last partner (x + h, f there): with (x, f) the chord, whose slope is f' at x to
    /// about |h|·f''.
    pub partner: (f64, f64),
}

/// Paired secant rounds that end on an evaluated point: each round evaluates the iterate x
/// as a candidate (`f` returns its value and a payload, e.g. the full solution there) together
/// with a partner x + h (value only), and accepts x when the chord's root is within
/// `x_tol + rel_tol·|x|` of it; otherwise the chord's root is the next candidate. Offsets
/// follow `next_offset` with floor 10·(x_tol + rel_tol·|x|). The caller gets the accepted
/// candidate's payload, so no further evaluation at the root is needed.
///
/// # Errors
/// As [`paired_polish`].
pub fn accept_pairs<T, E, F: FnMut(f64, f64) -> (Result<(f64, T), E>, Result<f64, E>)>(
    mut f: F,
    x0: f64,
    h0: f64,
    bounds: (f64, f64),
    rel_tol: f64,
    cfg: &RootConfig,
) -> Result<Accepted<T>, SolveError<E>> {
    check_pair_settings(cfg, rel_tol).map_err(SolveError::widen)?;
    let (mut x, mut h) = (x0, h0);
    let mut evaluations = 0;
    let mut last_f = f64::NAN;
    loop {
        check_budget(evaluations, cfg, last_f)?;
        check_pair_start(x, h, bounds).map_err(SolveError::widen)?;
        let points = pair_points(x, h, bounds)?;
        let (candidate, partner) = f(points[0], points[1]);
        evaluations += 2;
        let (fx, payload) = candidate.map_err(SolveError::System)?;
        let round = pair_chord(points, [Ok(fx), partner], bounds)?;
        let step = round.step_from(0);
        let tol = cfg.x_tol + rel_tol * x.abs();
        if step <= tol {
            return Ok(Accepted {
                x,
                f: fx,
                payload,
                step,
                evaluations,
                partner: (round.points[1], round.values[1]),
            });
        }
        last_f = fx;
        h = next_offset(&round, 10.0 * tol);
        x = round.next;
    }
}
