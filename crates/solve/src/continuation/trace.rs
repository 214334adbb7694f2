//! Whole branches on top of [`follow`]: both ways through a start, up to the first fold, and
//! the classification and noise filtering of folds. All in continuation coordinates.

use super::{Branch, BranchEnd, ContinuationConfig, follow};
use crate::error::{SolveError, check};
use std::convert::Infallible;

/// Whether the parameter p has a minimum or a maximum along the branch at a fold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoldKind {
    /// Local minimum of p (the branch turns back toward larger p).
    Minimum,
    /// Local maximum of p.
    Maximum,
}

/// A branch followed both ways from a start by [`follow_both_ways`], joined there.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoWayBranch<E> {
    /// Points (x, p) in order of travel along `config.direction`: the backward half reversed,
    /// then the (corrected) start, then the forward half.
    pub points: Vec<(f64, f64)>,
    /// Folds (x, p) in the same order, refined to the corrector's tolerance.
    pub folds: Vec<(f64, f64)>,
    /// How the branch ended before its first point and after its last.
    pub ends: [BranchEnd<E>; 2],
    /// Evaluations of r by both halves.
    pub evaluations: usize,
    /// The settings used.
    pub config: ContinuationConfig,
}

impl<E> TwoWayBranch<E> {
    /// The same branch in the opposite order (points, folds and ends reversed), e.g. to
    /// orient it toward increasing x.
    pub fn reverse(&mut self) {
        self.points.reverse();
        self.folds.reverse();
        self.ends.reverse();
    }
}

/// The whole branch of r(x, p) = 0 through `start`: [`follow`] against `cfg.direction` in p,
/// then (unless that half closed on itself) along it, joined at the start. For a closed curve
/// both ends are [`BranchEnd::Closed`] and the curve is traversed once, backward.
///
/// # Errors
/// As [`follow`] at the start (bad settings, a start outside the box, r failing at the start
/// or the start not correctable onto the curve).
pub fn follow_both_ways<E, R: FnMut(f64, f64) -> Result<f64, E>>(
    mut r: R,
    start: (f64, f64),
    cfg: &ContinuationConfig,
) -> Result<TwoWayBranch<E>, SolveError<E>> {
    let mut c = *cfg;
    c.direction = -cfg.direction.signum();
    let back = follow(&mut r, start, &c)?;
    let mut points: Vec<(f64, f64)> = back.points.iter().rev().copied().collect();
    let mut folds: Vec<(f64, f64)> = back.folds.iter().rev().copied().collect();
    let mut evaluations = back.evaluations;
    let fwd_end = if matches!(back.end, BranchEnd::Closed) {
        BranchEnd::Closed
    } else {
        c.direction = cfg.direction.signum();
        let fwd = follow(&mut r, start, &c)?;
        points.extend(fwd.points.iter().skip(1));
        folds.extend(fwd.folds.iter());
        evaluations += fwd.evaluations;
        fwd.end
    };
    Ok(TwoWayBranch {
        points,
        folds,
        ends: [back.end, fwd_end],
        evaluations,
        config: *cfg,
    })
}

/// [`follow`] from `start` in chunks of `chunk_points` points, each restarted from the last
/// point of the one before in its direction of travel in p, until the first fold: the branch
/// then ends [`BranchEnd::FoldReached`] with that fold (and any other of the same chunk).
/// Otherwise it ends as the last chunk did, or [`BranchEnd::MaxPoints`] once it holds
/// `cfg.max_points` points (the last chunk may add up to `chunk_points − 2` beyond). A restart
/// that cannot be corrected ends the branch ([`BranchEnd::CorrectorFailed`] or
/// [`BranchEnd::ResidualFailed`] at the restart point), the points found kept. At most one
/// chunk is traced past the fold; but each chunk restarts at the first step `cfg.ds`, so set
/// it to (near) `ds_max` and let the corrector halve it where needed, or the chunks crawl.
///
/// # Errors
/// `InvalidConfig` for `chunk_points` < 2; otherwise as [`follow`] at the start.
pub fn follow_to_first_fold<E, R: FnMut(f64, f64) -> Result<f64, E>>(
    mut r: R,
    start: (f64, f64),
    cfg: &ContinuationConfig,
    chunk_points: usize,
) -> Result<Branch<E>, SolveError<E>> {
    check(chunk_points >= 2, "chunk_points", chunk_points as f64, ">= 2").map_err(SolveError::widen)?;
    let budget = cfg.max_points;
    let mut c = *cfg;
    c.max_points = chunk_points.min(budget);
    let mut z = start;
    let mut points: Vec<(f64, f64)> = Vec::new();
    let mut folds: Vec<(f64, f64)> = Vec::new();
    let mut evaluations = 0;
    // Each chunk but the last adds at least one point, so at most `budget` chunks.
    let end = loop {
        let b = match follow(&mut r, z, &c) {
            Ok(b) => b,
            Err(e) if points.is_empty() => return Err(e),
            Err(e) => break restart_end(e, z)?,
        };
        evaluations += b.evaluations;
        let skip = usize::from(!points.is_empty());
        points.extend(b.points.iter().skip(skip));
        folds.extend(b.folds.iter());
        if !folds.is_empty() {
            break BranchEnd::FoldReached;
        }
        if !matches!(b.end, BranchEnd::MaxPoints) || points.len() >= budget {
            break b.end;
        }
        let n = b.points.len();
        if n >= 2 {
            let dp = b.points[n - 1].1 - b.points[n - 2].1;
            if dp != 0.0 {
                c.direction = dp.signum();
            }
        }
        match b.points.last() {
            Some(&q) => z = q,
            None => break b.end,
        }
    };
    Ok(Branch {
        points,
        folds,
        end,
        evaluations,
        config: *cfg,
    })
}

/// The end of a chunked branch whose restart at `z` (a point already on it) failed.
fn restart_end<E>(e: SolveError<E>, z: (f64, f64)) -> Result<BranchEnd<E>, SolveError<E>> {
    let (x, p) = z;
    match e {
        SolveError::System(error) => Ok(BranchEnd::ResidualFailed {
            x,
            p,
            error: Some(error),
        }),
        SolveError::NonFinite { .. } => Ok(BranchEnd::ResidualFailed { x, p, error: None }),
        SolveError::NotConverged { iterations, residual } => Ok(BranchEnd::CorrectorFailed {
            x,
            p,
            iterations,
            residual,
        }),
        other => Err(other),
    }
}

/// The kind of the fold at `fold` = (x, p) from the branch point nearest to it (Euclidean in
/// (x, p)) with a different p: a minimum if that point's p is larger. `None` when no point has
/// a p different from the fold's.
pub fn fold_kind(points: &[(f64, f64)], fold: (f64, f64)) -> Option<FoldKind> {
    let nearest = points.iter().filter(|q| q.1 != fold.1).min_by(|a, b| {
        let da = (a.0 - fold.0).hypot(a.1 - fold.1);
        let db = (b.0 - fold.0).hypot(b.1 - fold.1);
        da.total_cmp(&db)
    })?;
    Some(if nearest.1 > fold.1 {
        FoldKind::Minimum
    } else {
        FoldKind::Maximum
    })
}

/// Drops the folds that are noise of the residual rather than turning points of the branch:
/// a fold whose excursion in p to a neighbouring fold, or to an end of the branch (`ends`, the
/// p of its first and last point), is at most `tol·max(1, |p|)` (p of the earlier of the two
/// in the list) goes — with that neighbour when it is a fold (a pair of folds, so the kinds
/// still alternate), alone when it is an end — smallest excursion first, until every
/// excursion exceeds the tolerance. Returns the number of folds dropped.
///
/// # Errors
/// `InvalidConfig` for a `tol` that is negative or not finite.
pub fn drop_noise_folds(
    folds: &mut Vec<(f64, f64)>,
    ends: (f64, f64),
    tol: f64,
) -> Result<usize, SolveError<Infallible>> {
    check(tol.is_finite() && tol >= 0.0, "tol", tol, "finite, >= 0")?;
    let before = folds.len();
    // Each round drops one or two folds, so at most `before` rounds.
    while !folds.is_empty() {
        let n = folds.len();
        // The p of [end, folds…, end]; gap k lies between entries k and k + 1 and touches a fold.
        let p_at = |k: usize| match k {
            0 => ends.0,
            k if k == n + 1 => ends.1,
            k => folds[k - 1].1,
        };
        let Some((k, gap)) = (0..=n)
            .map(|k| (k, (p_at(k + 1) - p_at(k)).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        if gap > tol * p_at(k).abs().max(1.0) {
            break;
        }
        if k == 0 {
            folds.remove(0);
        } else if k == n {
            folds.remove(n - 1);
        } else {
            folds.drain(k - 1..=k);
        }
    }
    Ok(before - folds.len())
}
