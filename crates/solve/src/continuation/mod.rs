//! Pseudo-arclength continuation of a scalar residual r(x, p) = 0 through folds \[3\].
//!
//! The zero set of r in the (x, p) plane is followed by Euclidean arclength s: from a point
//! with unit tangent t ⊥ ∇r, a predictor step `ds·t` is corrected back onto r = 0 along the
//! line through the predicted point normal to t (the pseudo-arclength condition
//! t·(z − z_pred) = 0), which here is a scalar secant iteration. Unlike stepping in p, the walk
//! does not stall where the branch turns back in p (a fold, dp/ds = 0), so every branch
//! of solutions at a parameter value is reached. Folds are detected as sign changes of dp/ds
//! between consecutive points and refined by Brent's method on ∂r/∂x along the branch.
//! Gradients are central differences; scale x and p so that unit steps in each are
//! comparable, since the arclength is Euclidean in (x, p).
//!
//! On top of [`follow`], for the applications that trace branches of their residuals:
//! - [`Probe`]: the residual with a cache of every value it computed (keyed by the bits of
//!   (x, p)) and the last error it returned, so branch points carry their residual without
//!   another evaluation;
//! - [`follow_both_ways`]: the whole branch through a start, followed backward then forward
//!   and joined at the start ([`TwoWayBranch`], with both [`BranchEnd`]s);
//! - [`follow_to_first_fold`]: [`follow`] in chunks of a few points, stopped at the first fold;
//! - [`fold_kind`] ([`FoldKind::Minimum`] / [`FoldKind::Maximum`] of p) and
//!   [`drop_noise_folds`] (pairs of folds whose excursion in p is within a tolerance).
//!
//! Everything here is in continuation coordinates, the (x, p) the residual is called with; a
//! caller continuing in transformed coordinates (e.g. x = ln w) maps points and folds itself
//! and ends with [`BranchEnd::map_coords`].

use crate::Preset;
use crate::error::{SolveError, check};
use crate::root::{RootConfig, brent};
use std::convert::Infallible;

mod probe;
mod trace;

pub use probe::Probe;
pub use trace::{
    FoldKind, TwoWayBranch, drop_noise_folds, fold_kind, follow_both_ways, follow_to_first_fold,
};

/// Settings of [`follow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationConfig {
    /// First arclength step, in [ds_min, ds_max].
    pub ds: f64,
    /// Smallest step: a corrector failing at this step ends the branch. > 0.
    pub ds_min: f64,
    /// Largest step, ≥ ds_min, finite.
    pub ds_max: f64,
    /// Bound on the points of the branch (the start included), ≥ 2.
    pub max_points: usize,
    /// Box in x (lo < hi; infinite ends allowed): the branch ends when it leaves it.
    pub x_range: (f64, f64),
    /// Box in p (lo < hi; infinite ends allowed).
    pub p_range: (f64, f64),
    /// Initial direction of travel in p: +1 or −1 (only the sign is used; finite, ≠ 0).
    pub direction: f64,
    /// Corrector: convergence when the update along the normal line is at most
    /// `x_tol·max(1, |x|, |p|)` or |r| ≤ `f_tol`; at most `max_iterations` secant iterations.
    pub corrector: RootConfig,
    /// Relative step of the central differences for ∇r: h = fd_step·max(1, |x|) (and in p).
    /// In (0, 0.1].
    pub fd_step: f64,
}

impl ContinuationConfig {
    /// Steps (ds, ds_min, ds_max) = (0.05, 1e-6, 0.2) / (0.02, 1e-8, 0.1) /
    /// (0.01, 1e-10, 0.05), up to 500 / 2 000 / 10 000 points, an unbounded box, direction +1,
    /// the corrector `RootConfig::preset(p)` with 30 iterations, fd_step 1e-5 / 5e-6 / 5e-6.
    pub fn preset(p: Preset) -> Self {
        let (ds, ds_min, ds_max, max_points, fd_step) = match p {
            Preset::Fast => (0.05, 1e-6, 0.2, 500, 1e-5),
            Preset::Default => (0.02, 1e-8, 0.1, 2000, 5e-6),
            Preset::Accurate => (0.01, 1e-10, 0.05, 10_000, 5e-6),
        };
        Self {
            ds,
            ds_min,
            ds_max,
            max_points,
            x_range: (f64::NEG_INFINITY, f64::INFINITY),
            p_range: (f64::NEG_INFINITY, f64::INFINITY),
            direction: 1.0,
            corrector: RootConfig {
                max_iterations: 30,
                ..RootConfig::preset(p)
            },
            fd_step,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        check(
            self.ds_min.is_finite() && self.ds_min > 0.0,
            "ds_min",
            self.ds_min,
            "finite, > 0",
        )?;
        check(
            self.ds_max.is_finite() && self.ds_max >= self.ds_min,
            "ds_max",
            self.ds_max,
            "finite, >= ds_min",
        )?;
        check(
            self.ds >= self.ds_min && self.ds <= self.ds_max,
            "ds",
            self.ds,
            "[ds_min, ds_max]",
        )?;
        check(self.max_points >= 2, "max_points", self.max_points as f64, ">= 2")?;
        check(
            self.x_range.0 < self.x_range.1,
            "x_range.0",
            self.x_range.0,
            "below x_range.1 (infinite ends allowed)",
        )?;
        check(
            self.p_range.0 < self.p_range.1,
            "p_range.0",
            self.p_range.0,
            "below p_range.1 (infinite ends allowed)",
        )?;
        check(
            self.direction.is_finite() && self.direction != 0.0,
            "direction",
            self.direction,
            "+1 or -1",
        )?;
        check(
            self.fd_step > 0.0 && self.fd_step <= 0.1,
            "fd_step",
            self.fd_step,
            "(0, 0.1]",
        )?;
        self.corrector.validate()
    }
}

impl Default for ContinuationConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// How a branch ended, in continuation coordinates (the (x, p) the residual is called with).
/// `E` is the caller's error type, carried in [`BranchEnd::ResidualFailed`]. A caller that
/// continues in transformed coordinates (e.g. x = ln w) reports the end in its own with
/// [`BranchEnd::map_coords`].
#[derive(Debug, Clone, PartialEq)]
pub enum BranchEnd<E> {
    /// The point budget (`max_points`) ran out.
    MaxPoints,
    /// The next point (x, p), on the branch, lies outside the box; it is not in the points.
    LeftBox {
        /// x of the point outside.
        x: f64,
        /// p of the point outside.
        p: f64,
    },
    /// The corrector failed even at `ds_min` from the predicted point (x, p) (for a restart
    /// of [`follow_to_first_fold`], from the restart point).
    CorrectorFailed {
        /// x of the predicted point.
        x: f64,
        /// p of the predicted point.
        p: f64,
        /// Iterations of the last attempt.
        iterations: usize,
        /// Its last residual r.
        residual: f64,
    },
    /// The residual returned an error or a non-finite value (or ∇r vanished) near (x, p),
    /// even at `ds_min`.
    ResidualFailed {
        /// x where r failed.
        x: f64,
        /// p where r failed.
        p: f64,
        /// The caller's error from the last attempt, if r returned one there (`None`: r was
        /// non-finite, or ∇r vanished).
        error: Option<E>,
    },
    /// The branch returned to its start: a closed curve, traversed once.
    Closed,
    /// [`follow_to_first_fold`] stopped after the first fold, as asked.
    FoldReached,
}

impl<E> BranchEnd<E> {
    /// The same end with its point mapped by `map` (continuation → physical coordinates,
    /// e.g. `|x, p| (x.exp(), p)` for x = ln w); ends without a point are unchanged.
    pub fn map_coords(self, map: impl Fn(f64, f64) -> (f64, f64)) -> Self {
        match self {
            BranchEnd::LeftBox { x, p } => {
                let (x, p) = map(x, p);
                BranchEnd::LeftBox { x, p }
            }
            BranchEnd::CorrectorFailed {
                x,
                p,
                iterations,
                residual,
            } => {
                let (x, p) = map(x, p);
                BranchEnd::CorrectorFailed {
                    x,
                    p,
                    iterations,
                    residual,
                }
            }
            BranchEnd::ResidualFailed { x, p, error } => {
                let (x, p) = map(x, p);
                BranchEnd::ResidualFailed { x, p, error }
            }
            other => other,
        }
    }
}

/// A branch of r(x, p) = 0 traced by [`follow`] (or [`follow_to_first_fold`]), in
/// continuation coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch<E> {
    /// Points (x, p) on the branch in order of travel, the (corrected) start first.
    pub points: Vec<(f64, f64)>,
    /// Folds (x, p) where dp/ds changes sign (turning points in p), refined to the
    /// corrector's tolerance, in order of travel ([`fold_kind`] classifies them).
    pub folds: Vec<(f64, f64)>,
    /// How the branch ended.
    pub end: BranchEnd<E>,
    /// Evaluations of r.
    pub evaluations: usize,
    /// The settings used.
    pub config: ContinuationConfig,
}

/// Outcome of one corrector run.
enum Correct {
    Ok { x: f64, p: f64, iterations: usize },
    Failed { iterations: usize, residual: f64 },
    System { x: f64, p: f64 },
}

struct Walker<'a, E, R> {
    r: R,
    cfg: &'a ContinuationConfig,
    evals: usize,
    /// The caller's error from the last failed evaluation of the current attempt.
    error: Option<E>,
}

impl<E, R: FnMut(f64, f64) -> Result<f64, E>> Walker<'_, E, R> {
    /// r(x, p): `Ok(None)` when non-finite, `Err` for the caller's error.
    fn eval(&mut self, x: f64, p: f64) -> Result<Option<f64>, E> {
        self.evals += 1;
        let v = (self.r)(x, p)?;
        Ok(v.is_finite().then_some(v))
    }

    /// r(x, p), `None` when it fails (its error kept in `self.error`) or is non-finite.
    fn value(&mut self, x: f64, p: f64) -> Option<f64> {
        match self.eval(x, p) {
            Ok(v) => v,
            Err(e) => {
                self.error = Some(e);
                None
            }
        }
    }

    /// ∇r by central differences; `None` on any failure.
    fn grad(&mut self, x: f64, p: f64) -> Option<(f64, f64)> {
        let hx = self.cfg.fd_step * x.abs().max(1.0);
        let hp = self.cfg.fd_step * p.abs().max(1.0);
        let mut v = |x, p| self.value(x, p);
        let rx = (v(x + hx, p)? - v(x - hx, p)?) / (2.0 * hx);
        let rp = (v(x, p + hp)? - v(x, p - hp)?) / (2.0 * hp);
        (rx.is_finite() && rp.is_finite() && (rx != 0.0 || rp != 0.0)).then_some((rx, rp))
    }

    /// Solve r(z0 + σ n) = 0 for σ by secant from σ = 0, the first slope being `slope`,
    /// with |σ| ≤ `reach`.
    fn correct(&mut self, z0: (f64, f64), n: (f64, f64), slope: f64, reach: f64) -> Correct {
        let at = |s: f64| (z0.0 + s * n.0, z0.1 + s * n.1);
        let g = |w: &mut Self, s: f64| -> Result<f64, (f64, f64)> {
            let (x, p) = at(s);
            w.value(x, p).ok_or((x, p))
        };
        let (mut s0, mut g0) = match g(self, 0.0) {
            Ok(v) => (0.0, v),
            Err((x, p)) => return Correct::System { x, p },
        };
        let c = &self.cfg.corrector;
        if g0 == 0.0 || g0.abs() <= c.f_tol {
            return Correct::Ok {
                x: z0.0,
                p: z0.1,
                iterations: 0,
            };
        }
        let mut slope = slope;
        for it in 1..=c.max_iterations {
            if slope == 0.0 || !slope.is_finite() {
                return Correct::Failed {
                    iterations: it - 1,
                    residual: g0,
                };
            }
            let s1 = s0 - g0 / slope;
            if s1.is_nan() || s1.abs() > reach {
                return Correct::Failed {
                    iterations: it,
                    residual: g0,
                };
            }
            let g1 = match g(self, s1) {
                Ok(v) => v,
                Err((x, p)) => return Correct::System { x, p },
            };
            let (x, p) = at(s1);
            let tol = c.x_tol * x.abs().max(p.abs()).max(1.0) + 2.0 * f64::EPSILON * reach;
            if g1 == 0.0 || g1.abs() <= c.f_tol || (s1 - s0).abs() <= tol {
                return Correct::Ok { x, p, iterations: it };
            }
            slope = (g1 - g0) / (s1 - s0);
            (s0, g0) = (s1, g1);
        }
        Correct::Failed {
            iterations: c.max_iterations,
            residual: g0,
        }
    }
}

fn unit(v: (f64, f64)) -> (f64, f64) {
    let n = v.0.hypot(v.1);
    (v.0 / n, v.1 / n)
}

fn inside(cfg: &ContinuationConfig, x: f64, p: f64) -> bool {
    x >= cfg.x_range.0 && x <= cfg.x_range.1 && p >= cfg.p_range.0 && p <= cfg.p_range.1
}

/// Follow the zero set of r(x, p) = 0 by pseudo-arclength continuation from `start` = (x, p)
/// on or near it, first in the direction of `cfg.direction` in p, through folds; stop at the
/// box limits, `max_points`, a return to the start, or when a corrector fails at `ds_min`
/// (reported in [`Branch::end`] with the last residual, or the caller's error when r failed;
/// the points found are kept).
///
/// # Errors
/// `InvalidConfig` for bad settings or a start outside the box (or non-finite); `System`
/// when r fails at the start; `NotConverged` when the start cannot be corrected onto the
/// curve within `ds_max` along ∇r (or ∇r vanishes there).
pub fn follow<E, R: FnMut(f64, f64) -> Result<f64, E>>(
    r: R,
    start: (f64, f64),
    cfg: &ContinuationConfig,
) -> Result<Branch<E>, SolveError<E>> {
    cfg.validate().map_err(SolveError::widen)?;
    // Each start coordinate must be finite and inside its range (NaN fails both comparisons).
    let check_start = |v: f64, (lo, hi): (f64, f64), name: &'static str, range: &'static str| {
        check(v.is_finite() && v >= lo && v <= hi, name, v, range).map_err(SolveError::widen::<E>)
    };
    check_start(start.0, cfg.x_range, "start.0", "finite, inside x_range")?;
    check_start(start.1, cfg.p_range, "start.1", "finite, inside p_range")?;
    let mut w = Walker {
        r,
        cfg,
        evals: 0,
        error: None,
    };
    let r0 = match w.eval(start.0, start.1) {
        Err(e) => return Err(SolveError::System(e)),
        Ok(None) => return Err(SolveError::NonFinite { x: start.0 }),
        Ok(Some(v)) => v,
    };
    let not_conv = |iterations, residual| SolveError::NotConverged { iterations, residual };
    let g = w.grad(start.0, start.1).ok_or(not_conv(0, r0))?;
    let gn = g.0.hypot(g.1);
    let z = match w.correct(start, unit(g), gn, cfg.ds_max) {
        Correct::Ok { x, p, .. } => (x, p),
        Correct::Failed { iterations, residual } => return Err(not_conv(iterations, residual)),
        Correct::System { .. } => return Err(not_conv(0, r0)),
    };
    let mut grad = w.grad(z.0, z.1).ok_or(not_conv(0, r0))?;
    let mut t = unit((-grad.1, grad.0));
    if t.1 * cfg.direction < 0.0 || (t.1 == 0.0 && t.0 < 0.0) {
        t = (-t.0, -t.1);
    }
    let start_t = t;
    let mut points = vec![z];
    let mut folds = Vec::new();
    let mut ds = cfg.ds;
    // The tangent may turn by at most ~30° per step; sharper turns are retried shorter.
    let cos_max_turn = 30f64.to_radians().cos();
    let end = loop {
        if points.len() >= cfg.max_points {
            break BranchEnd::MaxPoints;
        }
        // The error carried by a failed end is the one of the last attempt.
        w.error = None;
        let z = *points.last().unwrap_or(&start);
        let pred = (z.0 + ds * t.0, z.1 + ds * t.1);
        // Normal line through the prediction; the slope of r along it is |∇r| at z.
        let n = unit(grad);
        let slope = grad.0.hypot(grad.1);
        let outcome = w.correct(pred, n, slope, ds);
        let failure = match outcome {
            Correct::Ok { x, p, iterations } => match w.grad(x, p) {
                Some(gq) => {
                    let mut tq = unit((-gq.1, gq.0));
                    if tq.0 * t.0 + tq.1 * t.1 < 0.0 {
                        tq = (-tq.0, -tq.1);
                    }
                    let turn = tq.0 * t.0 + tq.1 * t.1;
                    if turn < cos_max_turn && ds > cfg.ds_min {
                        None
                    } else {
                        if !inside(cfg, x, p) {
                            break BranchEnd::LeftBox { x, p };
                        }
                        if t.1 != 0.0 && tq.1 != 0.0 && (t.1 > 0.0) != (tq.1 > 0.0) {
                            folds.push(refine_fold(&mut w, z, t, grad, ds, (x, p), gq));
                        }
                        points.push((x, p));
                        let back = (x - points[0].0).hypot(p - points[0].1);
                        if points.len() > 3 && back < 0.5 * ds && tq.0 * start_t.0 + tq.1 * start_t.1 > 0.0 {
                            break BranchEnd::Closed;
                        }
                        t = tq;
                        grad = gq;
                        let grow = if iterations <= 3 {
                            1.5
                        } else if iterations >= 8 {
                            0.5
                        } else {
                            1.0
                        };
                        ds = (ds * grow).clamp(cfg.ds_min, cfg.ds_max);
                        continue;
                    }
                }
                None => Some(BranchEnd::ResidualFailed {
                    x,
                    p,
                    error: w.error.take(),
                }),
            },
            Correct::Failed { iterations, residual } => Some(BranchEnd::CorrectorFailed {
                x: pred.0,
                p: pred.1,
                iterations,
                residual,
            }),
            Correct::System { x, p } => Some(BranchEnd::ResidualFailed {
                x,
                p,
                error: w.error.take(),
            }),
        };
        if ds <= cfg.ds_min {
            break failure.unwrap_or(BranchEnd::CorrectorFailed {
                x: pred.0,
                p: pred.1,
                iterations: 0,
                residual: f64::NAN,
            });
        }
        ds = (0.5 * ds).max(cfg.ds_min);
    };
    Ok(Branch {
        points,
        folds,
        end,
        evaluations: w.evals,
        config: *cfg,
    })
}

/// The fold between z (tangent t, gradient gz) and q = corrected z + ds·t (gradient gq):
/// the zero of ∂r/∂x along the branch, by Brent on the predictor length s ∈ [0, ds]. If the
/// refinement fails, the linear interpolate of ∂r/∂x between z and q.
fn refine_fold<E, R: FnMut(f64, f64) -> Result<f64, E>>(
    w: &mut Walker<'_, E, R>,
    z: (f64, f64),
    t: (f64, f64),
    gz: (f64, f64),
    ds: f64,
    q: (f64, f64),
    gq: (f64, f64),
) -> (f64, f64) {
    let n = unit(gz);
    let slope = gz.0.hypot(gz.1);
    let mut found = (z.0, z.1);
    let cfg = w.cfg.corrector;
    let rx = |w: &mut Walker<'_, E, R>, s: f64| -> Result<(f64, (f64, f64)), SolveError<E>> {
        let pred = (z.0 + s * t.0, z.1 + s * t.1);
        match w.correct(pred, n, slope, ds.max(w.cfg.ds_min)) {
            Correct::Ok { x, p, .. } => match w.grad(x, p) {
                Some(g) => Ok((g.0, (x, p))),
                None => Err(SolveError::NonFinite { x }),
            },
            Correct::Failed { iterations, residual } => {
                Err(SolveError::NotConverged { iterations, residual })
            }
            Correct::System { x, .. } => Err(SolveError::NonFinite { x }),
        }
    };
    let res = brent(
        |s| {
            let (v, pt) = rx(w, s)?;
            found = pt;
            Ok(v)
        },
        0.0,
        gz.0,
        ds,
        gq.0,
        &cfg,
    );
    match res {
        Ok(root) if root.x == 0.0 => z,
        Ok(root) if root.x == ds => q,
        Ok(root) => match rx(w, root.x) {
            Ok((_, pt)) => pt,
            Err(_) => found,
        },
        Err(_) => {
            let a = gz.0 / (gz.0 - gq.0);
            (z.0 + a * (q.0 - z.0), z.1 + a * (q.1 - z.1))
        }
    }
}
