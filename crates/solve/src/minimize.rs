//! Bracketed 1-D minimization and maximization: a coarse scan, then Brent's method.
//!
//! Chapter 6 asks for the vibration that drains a sieve fastest: α_opt(m_t) maximizing the
//! flow rate ṁ (Figs 6.11, 6.12) and the optimum V_n² at fixed α (Fig 6.17). Each value of
//! the objective is a steady solve, so the method must need few evaluations, and it must say
//! how well it located the extremum. This module knows only a scalar f(x) on [a, b].
//!
//! **Method** ([`minimize`], [`maximize`]): f is first sampled at
//! [`MinimizeConfig::scan_points`] points spanning [a, b] (ends included; linear or
//! geometric spacing), so that of several local extrema the best sampled one is taken (an
//! extremum narrower than the spacing can still be missed; [`Extremum::scan_extrema`] counts
//! the local extrema the scan saw). Brent's minimizer \[2, ch. 5\] (golden section with
//! parabolic interpolation through the three best points, the parabola accepted only when it
//! stays inside the bracket and shrinks the step) then runs on the two grid intervals around
//! the best sample, started from that sample with its two neighbours as the first parabola.
//! Where the best sample is an end of [a, b], golden-section probes of the end interval look
//! for an interior point better than the end; none down to the tolerance means the extremum
//! is at the bound (f monotone there), reported in [`Extremum::at_bound`], never silently.
//!
//! [`minimize_from`] and [`maximize_from`] skip the scan and start Brent at a caller's
//! interior point (e.g. the optimum at a neighbouring hold-up): they assume f unimodal on
//! [a, b], and check an end the final bracket touches, so that an optimum that moved out of
//! a narrow warm bracket is reported `at_bound` (widen the bracket and call again).
//!
//! Every evaluation counts against [`MinimizeConfig::max_evaluations`]; the caller's error is
//! `SolveError::System`, a NaN or infinite value `SolveError::NonFinite`.

use crate::Preset;
use crate::error::{SolveError, check};
use std::convert::Infallible;

/// (3 − √5)/2: the golden-section fraction.
const CGOLD: f64 = 0.381_966_011_250_105_1;

/// Settings of [`minimize`], [`maximize`] and their `_from` variants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinimizeConfig {
    /// Relative part of the x tolerance: Brent stops when the extremum is bracketed to within
    /// 4·tol(x), tol(x) = `x_rtol`·|x| + `x_atol` (at least 2ε|x|). Values below about
    /// √ε ≈ 1.5e-8 are limited by the rounding of f near a smooth extremum (f is flat there:
    /// f(x) − f* ∝ (x − x*)²). Finite, in [0, 1).
    pub x_rtol: f64,
    /// Absolute part of the x tolerance (matters where the extremum is near x = 0, e.g. a
    /// V_n² optimum). Finite, ≥ 0.
    pub x_atol: f64,
    /// Points of the coarse scan of [`minimize`], ends included (unused by the `_from`
    /// variants). ≥ 3.
    pub scan_points: usize,
    /// Geometric spacing of the scan (for ranges over decades, e.g. α ∈ [0.05, 10]); needs
    /// a > 0. Brent itself works in x; the `_from` variants ignore it.
    pub log: bool,
    /// Bound on the evaluations of f, scan included. ≥ `scan_points` + 1.
    pub max_evaluations: usize,
}

impl MinimizeConfig {
    /// The settings of a preset: `x_rtol` 1e-4 / 1e-6 / 2e-8, `x_atol` 1e-6 / 1e-8 / 1e-10,
    /// `scan_points` 5 / 9 / 17, linear spacing, `max_evaluations` 100 / 200 / 400.
    pub fn preset(p: Preset) -> Self {
        let (x_rtol, x_atol, scan_points, max_evaluations) = match p {
            Preset::Fast => (1e-4, 1e-6, 5, 100),
            Preset::Default => (1e-6, 1e-8, 9, 200),
            Preset::Accurate => (2e-8, 1e-10, 17, 400),
        };
        Self {
            x_rtol,
            x_atol,
            scan_points,
            log: false,
            max_evaluations,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        check(
            self.x_rtol.is_finite() && (0.0..1.0).contains(&self.x_rtol),
            "x_rtol",
            self.x_rtol,
            "finite, in [0, 1)",
        )?;
        check(
            self.x_atol.is_finite() && self.x_atol >= 0.0,
            "x_atol",
            self.x_atol,
            "finite, >= 0",
        )?;
        check(
            self.scan_points >= 3,
            "scan_points",
            self.scan_points as f64,
            ">= 3",
        )?;
        check(
            self.max_evaluations > self.scan_points,
            "max_evaluations",
            self.max_evaluations as f64,
            ">= scan_points + 1",
        )
    }

    /// The x tolerance at x (module rule), positive so that every step moves.
    fn tol(&self, x: f64) -> f64 {
        (self.x_rtol * x.abs() + self.x_atol)
            .max(2.0 * f64::EPSILON * x.abs())
            .max(f64::MIN_POSITIVE)
    }
}

impl Default for MinimizeConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// Which end of the interval an extremum lies at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bound {
    /// At a, the lower end.
    Lower,
    /// At b, the upper end.
    Upper,
}

/// An extremum found by [`minimize`] or [`maximize`] (or their `_from` variants).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// The best point evaluated (the end itself when [`Self::at_bound`]).
    pub x: f64,
    /// f(x), the caller's value (the maximum for [`maximize`]).
    pub f: f64,
    /// The final bracket, lo ≤ x ≤ hi: for f unimodal on it, it holds the extremizer, so
    /// |x − x*| ≤ hi − lo.
    pub bracket: (f64, f64),
    /// Evaluations of f (scan included).
    pub evaluations: usize,
    /// hi − lo, the final bracket width: the error bound of `x` (≤ 4·tol(x) of
    /// [`MinimizeConfig::x_rtol`] on success).
    pub converged_to: f64,
    /// `Some` where the extremum is at an end of [a, b] (f monotone towards it): no interior
    /// point better than the end was found down to the tolerance.
    pub at_bound: Option<Bound>,
    /// Local extrema among the scan's samples (1 for a unimodal or monotone sample; more
    /// means the best of several was taken). 0 for the `_from` variants (no scan).
    pub scan_extrema: usize,
    /// The settings used.
    pub config: MinimizeConfig,
}

/// Minimum of `f` on [a, b]: the scan of [`MinimizeConfig::scan_points`], then Brent's
/// method around the best sample (module docs).
///
/// # Errors
/// `InvalidConfig` for bad settings, non-finite a or b, b ≤ a, or `log` with a ≤ 0;
/// `System` from f; `NonFinite { x }` where f is NaN or infinite; `MaxEvaluations` (with the
/// best x so far) when the budget runs out before the tolerance is met.
pub fn minimize<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    a: f64,
    b: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    scan_then_brent(f, 1.0, a, b, cfg)
}

/// Maximum of `f` on [a, b]: [`minimize`] of −f, reporting f itself. Same errors.
pub fn maximize<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    a: f64,
    b: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    scan_then_brent(f, -1.0, a, b, cfg)
}

/// Minimum of `f` on [a, b] by Brent's method from the interior point `x0`, without a scan:
/// f is assumed unimodal on [a, b]. An end the final bracket touches is evaluated, and
/// reported in `at_bound` when it is at least as good.
///
/// # Errors
/// As [`minimize`]; `InvalidConfig` (`x0`) unless a < x0 < b.
pub fn minimize_from<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    (a, b): (f64, f64),
    x0: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    brent_from(f, 1.0, (a, b), x0, cfg)
}

/// Maximum of `f` on [a, b] from the interior point `x0`: [`minimize_from`] of −f. Same
/// errors.
pub fn maximize_from<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    (a, b): (f64, f64),
    x0: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    brent_from(f, -1.0, (a, b), x0, cfg)
}

/// The caller's f times `sign`, counted against the budget.
struct Objective<F> {
    f: F,
    sign: f64,
    evaluations: usize,
    max: usize,
}

impl<F> Objective<F> {
    /// sign·f(x); `best` is the x reported when the budget is exhausted.
    fn eval<E>(&mut self, x: f64, best: f64) -> Result<f64, SolveError<E>>
    where
        F: FnMut(f64) -> Result<f64, E>,
    {
        if self.evaluations >= self.max {
            return Err(SolveError::MaxEvaluations {
                evaluations: self.max,
                x: best,
            });
        }
        self.evaluations += 1;
        let v = (self.f)(x).map_err(SolveError::System)?;
        if v.is_finite() {
            Ok(self.sign * v)
        } else {
            Err(SolveError::NonFinite { x })
        }
    }
}

fn check_interval(a: f64, b: f64, log: bool) -> Result<(), SolveError<Infallible>> {
    check(a.is_finite(), "a", a, "finite")?;
    check(b.is_finite() && b > a, "b", b, "finite, > a")?;
    check(!log || a > 0.0, "a", a, "> 0 with log spacing")
}

/// Brent's state: bracket [a, b], best point x, second best w, previous w v, last step d,
/// the step before e.
#[derive(Debug, Clone, Copy)]
struct Local {
    a: f64,
    b: f64,
    x: f64,
    fx: f64,
    w: f64,
    fw: f64,
    v: f64,
    fv: f64,
    d: f64,
    e: f64,
}

/// Brent's minimizer \[2, ch. 5\] from `s` until max(x − a, b − x) ≤ 2·tol(x).
fn brent_local<E, F: FnMut(f64) -> Result<f64, E>>(
    obj: &mut Objective<F>,
    mut s: Local,
    cfg: &MinimizeConfig,
) -> Result<Local, SolveError<E>> {
    loop {
        let xm = 0.5 * (s.a + s.b);
        let tol1 = cfg.tol(s.x);
        let tol2 = 2.0 * tol1;
        if (s.x - xm).abs() <= tol2 - 0.5 * (s.b - s.a) {
            return Ok(s);
        }
        let mut golden = true;
        if s.e.abs() > tol1 {
            // The parabola through (x, w, v); its vertex is x + p/q.
            let r = (s.x - s.w) * (s.fx - s.fv);
            let mut q = (s.x - s.v) * (s.fx - s.fw);
            let mut p = (s.x - s.v) * q - (s.x - s.w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_prev = s.e;
            s.e = s.d;
            // Accept only a step inside the bracket and under half the step before last, so
            // that slow parabolic progress falls back to golden section.
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (s.a - s.x) && p < q * (s.b - s.x) {
                s.d = p / q;
                let u = s.x + s.d;
                if u - s.a < tol2 || s.b - u < tol2 {
                    s.d = tol1.copysign(xm - s.x);
                }
                golden = false;
            }
        }
        if golden {
            s.e = if s.x >= xm { s.a - s.x } else { s.b - s.x };
            s.d = CGOLD * s.e;
        }
        let u = if s.d.abs() >= tol1 {
            s.x + s.d
        } else {
            s.x + tol1.copysign(s.d)
        };
        let fu = obj.eval(u, s.x)?;
        if fu <= s.fx {
            if u >= s.x {
                s.a = s.x;
            } else {
                s.b = s.x;
            }
            (s.v, s.fv, s.w, s.fw, s.x, s.fx) = (s.w, s.fw, s.x, s.fx, u, fu);
        } else {
            if u < s.x {
                s.a = u;
            } else {
                s.b = u;
            }
            if fu <= s.fw || s.w == s.x {
                (s.v, s.fv, s.w, s.fw) = (s.w, s.fw, u, fu);
            } else if fu <= s.fv || s.v == s.x || s.v == s.w {
                (s.v, s.fv) = (u, fu);
            }
        }
    }
}

/// The result from signed values.
fn extremum<F>(
    obj: &Objective<F>,
    (x, gx): (f64, f64),
    (lo, hi): (f64, f64),
    at_bound: Option<Bound>,
    scan_extrema: usize,
    cfg: &MinimizeConfig,
) -> Extremum {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    Extremum {
        x,
        f: obj.sign * gx,
        bracket: (lo, hi),
        evaluations: obj.evaluations,
        converged_to: hi - lo,
        at_bound,
        scan_extrema,
        config: *cfg,
    }
}

/// The end check after Brent: an interval end `(end, g(end))` that the final bracket still
/// touches and that is at least as good as Brent's x is the extremum.
fn end_check(s: &Local, end: (f64, f64), bound: Bound) -> Option<(f64, f64, (f64, f64), Bound)> {
    let touches = match bound {
        Bound::Lower => s.a == end.0,
        Bound::Upper => s.b == end.0,
    };
    (touches && end.1 <= s.fx).then_some((end.0, end.1, (end.0, s.x), bound))
}

fn scan_then_brent<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    sign: f64,
    a: f64,
    b: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    cfg.validate().map_err(SolveError::widen)?;
    check_interval(a, b, cfg.log).map_err(SolveError::widen)?;
    let mut obj = Objective {
        f,
        sign,
        evaluations: 0,
        max: cfg.max_evaluations,
    };
    let n = cfg.scan_points;
    let (la, lb) = if cfg.log { (a.ln(), b.ln()) } else { (a, b) };
    // No capacity reserved from `scan_points`: the vectors grow with the evaluations done.
    let (mut xs, mut gs) = (Vec::new(), Vec::new());
    let mut best = 0;
    for i in 0..n {
        let t = la + (lb - la) * (i as f64 / (n - 1) as f64);
        // The ends exactly, so that `at_bound` reports a and b themselves.
        let x = match i {
            0 => a,
            _ if i == n - 1 => b,
            _ if cfg.log => t.exp(),
            _ => t,
        };
        let g = obj.eval(x, if i == 0 { a } else { xs[best] })?;
        if i > 0 && g < gs[best] {
            best = i;
        }
        gs.push(g);
        xs.push(x);
    }
    let scan_extrema = (0..n)
        .filter(|&i| (i == 0 || gs[i] < gs[i - 1]) && (i == n - 1 || gs[i] <= gs[i + 1]))
        .count();
    let i = best;
    let done = |obj: &Objective<F>, x, gx, br, at| extremum(obj, (x, gx), br, at, scan_extrema, cfg);
    let start = if i == 0 || i == n - 1 {
        // The best sample is an end: probe the end interval by golden section towards the end
        // until an interior point beats it (then Brent) or the interval is within tolerance.
        let (end, bound) = if i == 0 {
            (0, Bound::Lower)
        } else {
            (n - 1, Bound::Upper)
        };
        let other = if i == 0 { 1 } else { n - 2 };
        let (xe, ge) = (xs[end], gs[end]);
        let (mut far, mut gfar) = (xs[other], gs[other]);
        loop {
            if (far - xe).abs() <= 4.0 * cfg.tol(xe) {
                return Ok(done(&obj, xe, ge, (xe, far), Some(bound)));
            }
            let u = xe + CGOLD * (far - xe);
            let gu = obj.eval(u, xe)?;
            if gu < ge {
                break Local {
                    a: xe.min(far),
                    b: xe.max(far),
                    x: u,
                    fx: gu,
                    w: xe,
                    fw: ge,
                    v: far,
                    fv: gfar,
                    d: 0.0,
                    e: (far - xe).abs(),
                };
            }
            (far, gfar) = (u, gu);
        }
    } else {
        let (w, v) = if gs[i - 1] <= gs[i + 1] {
            (i - 1, i + 1)
        } else {
            (i + 1, i - 1)
        };
        Local {
            a: xs[i - 1],
            b: xs[i + 1],
            x: xs[i],
            fx: gs[i],
            w: xs[w],
            fw: gs[w],
            v: xs[v],
            fv: gs[v],
            d: 0.0,
            // The step before last: the bracket width, so that the first parabola (through
            // the three samples) may be tried.
            e: xs[i + 1] - xs[i - 1],
        }
    };
    let s = brent_local(&mut obj, start, cfg)?;
    let ends = [((a, gs[0]), Bound::Lower), ((b, gs[n - 1]), Bound::Upper)];
    for (end, bound) in ends {
        if let Some((x, gx, br, at)) = end_check(&s, end, bound) {
            return Ok(done(&obj, x, gx, br, Some(at)));
        }
    }
    Ok(done(&obj, s.x, s.fx, (s.a, s.b), None))
}

fn brent_from<E, F: FnMut(f64) -> Result<f64, E>>(
    f: F,
    sign: f64,
    (a, b): (f64, f64),
    x0: f64,
    cfg: &MinimizeConfig,
) -> Result<Extremum, SolveError<E>> {
    cfg.validate().map_err(SolveError::widen)?;
    check_interval(a, b, false).map_err(SolveError::widen)?;
    check(a < x0 && x0 < b, "x0", x0, "inside (a, b)").map_err(SolveError::widen)?;
    let mut obj = Objective {
        f,
        sign,
        evaluations: 0,
        max: cfg.max_evaluations,
    };
    let g0 = obj.eval(x0, x0)?;
    let start = Local {
        a,
        b,
        x: x0,
        fx: g0,
        w: x0,
        fw: g0,
        v: x0,
        fv: g0,
        d: 0.0,
        e: 0.0,
    };
    let s = brent_local(&mut obj, start, cfg)?;
    for (end, bound) in [(a, Bound::Lower), (b, Bound::Upper)] {
        let touches = match bound {
            Bound::Lower => s.a == end,
            Bound::Upper => s.b == end,
        };
        if touches {
            let ge = obj.eval(end, s.x)?;
            if let Some((x, gx, br, at)) = end_check(&s, (end, ge), bound) {
                return Ok(extremum(&obj, (x, gx), br, Some(at), 0, cfg));
            }
        }
    }
    Ok(extremum(&obj, (s.x, s.fx), (s.a, s.b), None, 0, cfg))
}
