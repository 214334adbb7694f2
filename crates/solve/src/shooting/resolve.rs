//! What the scan of [`super::all_roots`] cannot see at its own spacing and fidelity.
//!
//! The scan samples r at loose tolerances on a grid, so it can miss roots in two ways:
//! - **a pair of close roots** inside one grid interval leaves no sign change, only a dip of
//!   |r| (a local minimum over the samples): [`dip_search`] minimizes |r| (with the sign of the
//!   dip) between the dip's neighbours, and a sample of the opposite sign splits it into two
//!   brackets;
//! - **a residual below the scan's own error**: where |r| is tiny (e.g. the very deep flows
//!   near the upper end of a steady range, where r → 0 as x grows), the scan's sign is noise,
//!   and a sign change seen at scan fidelity may be absent at full fidelity or the other way
//!   round. A sample is trusted when |r_scan| exceeds `trust_factor` times its measured error
//!   |r_full − r_scan|; where it is not, the samples around it whose |r| is below that
//!   threshold are re-evaluated at full fidelity on the fine grid ([`Resolver::rescan`]).
//!   This is measured, not assumed: the error is measured where a scan bracket failed to
//!   refine, at the ends of the evaluable runs where |r| falls towards the end, and at the
//!   bottom of each dip, and nowhere else, so a well-resolved residual costs nothing extra.
//!
//! Roots that two brackets refined to the same point are merged ([`merge`]).

use super::{Fidelity, Found, Shooting, ShootingConfig};
use crate::root::ScanConfig;

/// One sample of r: at x, its value where evaluable and finite, and whether it was evaluated
/// at full fidelity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Pt {
    pub x: f64,
    pub r: Option<f64>,
    pub full: bool,
    /// Where r could not be evaluated, the kind of failure ([`kind_of`]); 0 otherwise.
    pub kind: u64,
}

/// The kind of a failure: a hash of its enum variant (1 for a non-enum error type, whose
/// failures are all of one kind), never 0. Two neighbouring failures of different kinds (e.g.
/// columns that pack, then columns that do not reach the hold-up) bound two regimes, between
/// which r may be evaluable ([`Resolver::refine_edges`]).
pub(super) fn kind_of<E>(e: &E) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    std::mem::discriminant(e).hash(&mut h);
    h.finish() | 1
}

/// A sign change between consecutive evaluable samples (or an exact zero, lo = hi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bracket {
    pub lo: (f64, f64),
    pub hi: (f64, f64),
    /// Both end values are at full fidelity (their signs are the residual's own).
    pub full: bool,
    /// How many times [`Resolver::split`] divided the bracket it came from.
    pub splits: usize,
}

/// The samples being resolved, in increasing x, with the regions re-evaluated at full
/// fidelity and the counts the result reports.
pub(super) struct Resolver<'a, P: Shooting> {
    pub problem: &'a P,
    pub cfg: &'a ShootingConfig,
    pub pts: Vec<Pt>,
    /// Regions [a, b] whose samples are all at full fidelity.
    pub regions: Vec<(f64, f64)>,
    /// Dips searched.
    pub dips: usize,
    /// Evaluations spent here (not by the scan or the refinement).
    pub evaluations: usize,
    pub first_error: Option<P::Error>,
}

fn opposite(a: f64, b: f64) -> bool {
    (a > 0.0) != (b > 0.0)
}

impl<'a, P: Shooting> Resolver<'a, P> {
    pub fn new(problem: &'a P, cfg: &'a ShootingConfig, pts: Vec<Pt>, first_error: Option<P::Error>) -> Self {
        Resolver {
            problem,
            cfg,
            pts,
            regions: Vec::new(),
            dips: 0,
            evaluations: 0,
            first_error,
        }
    }

    /// The largest |r| sampled.
    fn largest(&self) -> f64 {
        self.pts
            .iter()
            .filter_map(|p| p.r)
            .fold(0.0_f64, |m, r| m.max(r.abs()))
    }

    fn in_region(&self, x: f64) -> bool {
        self.regions.iter().any(|&(a, b)| a <= x && x <= b)
    }

    /// Inserts (or replaces) samples, keeping the order.
    fn insert(&mut self, new: impl IntoIterator<Item = (f64, Result<f64, P::Error>, bool)>) {
        for (x, r, full) in new {
            let (r, kind) = match r {
                Ok(v) if v.is_finite() => (Some(v), 0),
                Ok(_) => (None, 0),
                Err(e) => {
                    let kind = kind_of(&e);
                    if self.first_error.is_none() {
                        self.first_error = Some(e);
                    }
                    (None, kind)
                }
            };
            let pt = Pt { x, r, full, kind };
            match self.pts.binary_search_by(|p| p.x.total_cmp(&x)) {
                Ok(i) => self.pts[i] = pt,
                Err(i) => self.pts.insert(i, pt),
            }
        }
    }

    /// Every sign change between consecutive evaluable samples, and exact zeros.
    pub fn brackets(&self) -> Vec<Bracket> {
        let mut out = Vec::new();
        let mut prev: Option<Pt> = None;
        for p in &self.pts {
            let Some(y) = p.r else {
                prev = None;
                continue;
            };
            if y == 0.0 {
                out.push(Bracket {
                    lo: (p.x, 0.0),
                    hi: (p.x, 0.0),
                    full: p.full,
                    splits: 0,
                });
            } else if let Some(q) = prev
                && let Some(yq) = q.r
                && yq != 0.0
                && opposite(yq, y)
            {
                out.push(Bracket {
                    lo: (q.x, yq),
                    hi: (p.x, y),
                    full: q.full && p.full,
                    splits: 0,
                });
            }
            prev = Some(*p);
        }
        out
    }

    /// Indices of the dips: evaluable samples whose evaluable neighbours have the same sign
    /// and larger |r| (strictly on the left, so that a flat pair counts once), and that lie
    /// below the chord of their neighbours (in ln x on a log scan) by more than `dip_depth`
    /// of their own |r|: a residual that reaches zero between the samples bends by all of
    /// its value, while the scan's noise on a flat residual makes shallow dips of a few
    /// per cent.
    fn dips(&self) -> Vec<usize> {
        let p = &self.pts;
        let t = |x: f64| if self.cfg.scan.log && x > 0.0 { x.ln() } else { x };
        (1..p.len().saturating_sub(1))
            .filter(|&k| match (p[k - 1].r, p[k].r, p[k + 1].r) {
                (Some(l), Some(c), Some(r)) => {
                    if c == 0.0 || opposite(l, c) || opposite(c, r) || c.abs() >= l.abs() || c.abs() > r.abs()
                    {
                        return false;
                    }
                    let (tl, tc, tr) = (t(p[k - 1].x), t(p[k].x), t(p[k + 1].x));
                    let chord = l.abs() + (r.abs() - l.abs()) * (tc - tl) / (tr - tl);
                    chord - c.abs() > self.cfg.dip_depth * c.abs()
                }
                _ => false,
            })
            .collect()
    }

    /// Searches every dip (at the fidelity of its sample) for a sample of the opposite sign;
    /// where the scan-fidelity search finds none, one full evaluation at its bottom, and a
    /// full-fidelity search where that value is below the trust threshold.
    pub fn resolve_dips(&mut self) {
        if self.cfg.dip_evaluations == 0 {
            return;
        }
        // Dips found after a search (the search's own samples) are not searched again: the
        // list is taken once, from the right so that insertions keep the indices valid.
        let dips = self.dips();
        let largest = self.largest();
        for &k in dips.iter().rev() {
            self.dips += 1;
            let (a, c, b) = (self.pts[k - 1], self.pts[k], self.pts[k + 1]);
            let fidelity = if c.full { Fidelity::Full } else { Fidelity::Scan };
            let (best, crossed) = self.dip_search(a, c, b, fidelity);
            // The scan's error matters only where the dip's bottom is small: measured there,
            // as at the ends of the runs (`check_tails`).
            if crossed
                || self.cfg.ladder.is_none()
                || c.full
                || best.1.abs() >= self.cfg.tail_fraction * largest
            {
                continue;
            }
            self.evaluations += 1;
            // A full evaluation that fails where the scan's did not leaves the scan's value.
            let Ok(v) = self.problem.value(best.0, Fidelity::Full) else {
                continue;
            };
            if !v.is_finite() {
                continue;
            }
            let trusted = !opposite(v, best.1) && v.abs() > self.cfg.trust_factor * (v - best.1).abs();
            self.insert([(best.0, Ok(v), true)]);
            if !trusted {
                // The dip is as deep as the scan's error: search it again at full fidelity,
                // without the scan's samples inside it (their signs are not known).
                self.pts.retain(|p| p.x <= a.x || p.x >= b.x || p.full);
                let Some(k) = self.pts.iter().position(|p| p.x == best.0) else {
                    continue;
                };
                if let Some(r) = self.pts[k].r {
                    let c = Pt {
                        x: best.0,
                        r: Some(r),
                        full: true,
                        kind: 0,
                    };
                    self.dip_search(a, c, b, Fidelity::Full);
                }
            }
        }
    }

    /// Brent's minimization of s·r over (a.x, b.x) from c (s: the sign of r at c), in ln x on
    /// a log scan, stopped at the first sample of the opposite sign, at the x tolerance
    /// 1e-4 of the interval, or after `dip_evaluations`. Inserts every sample; returns the
    /// lowest (x, r) and whether the sign changed.
    fn dip_search(&mut self, a: Pt, c: Pt, b: Pt, fidelity: Fidelity) -> ((f64, f64), bool) {
        let log = self.cfg.scan.log && a.x > 0.0;
        // The search variable t: ln x on a log scan.
        let to_t = |x: f64| if log { x.ln() } else { x };
        let to_x = |t: f64| if log { t.exp() } else { t };
        let Some(rc) = c.r else {
            return ((c.x, f64::NAN), false);
        };
        let s = rc.signum();
        let mut evaluated: Vec<(f64, Result<f64, P::Error>, bool)> = Vec::new();
        let full = fidelity == Fidelity::Full;
        let problem = self.problem;
        let mut g = |t: f64| {
            let x = to_x(t);
            let r = problem.value(x, fidelity);
            let v = match &r {
                Ok(v) if v.is_finite() => Some(s * v),
                _ => None,
            };
            evaluated.push((x, r, full));
            v
        };
        let (lo, hi) = (to_t(a.x), to_t(b.x));
        let tol = 1e-4 * (hi - lo);
        let best = brent_min(
            &mut g,
            (lo, hi),
            (to_t(c.x), s * rc),
            tol,
            self.cfg.dip_evaluations,
        );
        self.evaluations += evaluated.len();
        self.insert(evaluated);
        ((to_x(best.0), s * best.1), best.1 <= 0.0)
    }

    /// Bisects every edge of the evaluable domain (consecutive samples, one evaluable and one
    /// not) `edge_evaluations` times, at the evaluable sample's fidelity: a root next to the
    /// edge (e.g. the deepest flow before the columns stop reaching the hold-up) lies inside
    /// the last grid interval, where the scan cannot halve further. Between consecutive
    /// failures of different kinds ([`kind_of`]), bisects for an evaluable island.
    pub fn refine_edges(&mut self) {
        let edges: Vec<(Pt, Pt)> = self
            .pts
            .windows(2)
            .filter(|w| w[0].r.is_some() != w[1].r.is_some())
            .map(|w| (w[0], w[1]))
            .collect();
        self.bisect_edges(edges);
        let regimes: Vec<(Pt, Pt)> = self
            .pts
            .windows(2)
            .filter(|w| w[0].r.is_none() && w[1].r.is_none() && w[0].kind != 0 && w[1].kind != 0)
            .filter(|w| w[0].kind != w[1].kind)
            .map(|w| (w[0], w[1]))
            .collect();
        for (p, q) in regimes {
            self.bisect_regimes(p, q);
        }
    }

    /// Bisects between two failures of different kinds (`edge_evaluations` times, at scan
    /// fidelity) for an evaluable island between the two regimes; where one is found, both
    /// its edges are bisected.
    fn bisect_regimes(&mut self, p: Pt, q: Pt) {
        let (mut lo, mut hi) = (p, q);
        for _ in 0..self.cfg.edge_evaluations {
            let x = self.middle(lo.x, hi.x);
            if x <= lo.x || x >= hi.x {
                return;
            }
            let fidelity = if p.full { Fidelity::Full } else { Fidelity::Scan };
            let r = self.problem.value(x, fidelity);
            self.evaluations += 1;
            let pt = Pt {
                x,
                r: r.as_ref().ok().copied().filter(|v| v.is_finite()),
                full: p.full,
                kind: r.as_ref().err().map_or(0, kind_of),
            };
            self.insert([(x, r, p.full)]);
            if pt.r.is_some() {
                self.bisect_edge(lo, pt);
                self.bisect_edge(pt, hi);
                return;
            }
            if pt.kind == lo.kind {
                lo = pt;
            } else if pt.kind == hi.kind {
                hi = pt;
            } else {
                // A third kind: no longer two regimes.
                return;
            }
        }
    }

    /// `edge_evaluations` bisections of the edge between consecutive samples p and q (one
    /// evaluable), at the evaluable one's fidelity; the samples are inserted.
    fn bisect_edge(&mut self, p: Pt, q: Pt) {
        self.bisect_edges(vec![(p, q)]);
    }

    /// `edge_evaluations` bisections of each edge (p, q) (one of them evaluable), at the
    /// evaluable sample's fidelity; a round's midpoints of all edges are evaluated together
    /// ([`Shooting::values`], on the application's cores), so that the edges of a scan cost
    /// one edge's rounds. Each edge's points are those of its own bisection; the samples are
    /// inserted.
    fn bisect_edges(&mut self, edges: Vec<(Pt, Pt)>) {
        // (good, bad) per edge.
        let mut live: Vec<(Pt, Pt)> = edges
            .into_iter()
            .map(|(p, q)| if p.r.is_some() { (p, q) } else { (q, p) })
            .collect();
        let mut new = Vec::new();
        for _ in 0..self.cfg.edge_evaluations {
            let round: Vec<(usize, f64)> = live
                .iter()
                .enumerate()
                .map(|(i, (g, b))| (i, self.middle(g.x, b.x)))
                .filter(|&(i, x)| x != live[i].0.x && x != live[i].1.x)
                .collect();
            if round.is_empty() {
                break;
            }
            for full in [false, true] {
                let batch: Vec<(usize, f64)> = round
                    .iter()
                    .copied()
                    .filter(|&(i, _)| live[i].0.full == full)
                    .collect();
                if batch.is_empty() {
                    continue;
                }
                let xs: Vec<f64> = batch.iter().map(|&(_, x)| x).collect();
                let fidelity = if full { Fidelity::Full } else { Fidelity::Scan };
                let values = self.problem.values(&xs, fidelity);
                for ((i, x), r) in batch.into_iter().zip(values) {
                    let pt = Pt {
                        x,
                        r: r.as_ref().ok().copied().filter(|v| v.is_finite()),
                        full,
                        kind: r.as_ref().err().map_or(0, kind_of),
                    };
                    if pt.r.is_some() {
                        live[i].0 = pt;
                    } else {
                        live[i].1 = pt;
                    }
                    new.push((x, r, full));
                }
            }
        }
        self.evaluations += new.len();
        self.insert(new);
    }

    /// The middle of [a, b]: geometric on a log scan.
    fn middle(&self, a: f64, b: f64) -> f64 {
        if self.cfg.scan.log && a > 0.0 && b > 0.0 {
            (a * b).sqrt()
        } else {
            0.5 * (a + b)
        }
    }

    /// A sign change whose refinement failed, although its signs are the residual's own, may
    /// span a gap where r cannot be evaluated (e.g. an island of flows between columns that
    /// pack and columns that do not reach the hold-up): one evaluation at its middle, and if
    /// that fails, the gap's two edges bisected ([`Self::bisect_edge`]). Returns the
    /// brackets inside it now (with one more split), none once it was split
    /// `edge_evaluations` times.
    pub fn split(&mut self, br: &Bracket) -> Vec<Bracket> {
        if br.lo.0 == br.hi.0 || br.splits >= self.cfg.edge_evaluations {
            return Vec::new();
        }
        let x = self.middle(br.lo.0, br.hi.0);
        if x <= br.lo.0 || x >= br.hi.0 {
            return Vec::new();
        }
        let fidelity = if br.full { Fidelity::Full } else { Fidelity::Scan };
        let r = self.problem.value(x, fidelity);
        self.evaluations += 1;
        let evaluable = matches!(&r, Ok(v) if v.is_finite());
        self.insert([(x, r, br.full)]);
        if !evaluable {
            let end = |(x, r): (f64, f64)| Pt {
                x,
                r: Some(r),
                full: br.full,
                kind: 0,
            };
            let mid = Pt {
                x,
                r: None,
                full: br.full,
                kind: 1,
            };
            self.bisect_edge(end(br.lo), mid);
            self.bisect_edge(mid, end(br.hi));
        }
        self.brackets()
            .into_iter()
            .filter(|b| b.lo.0 >= br.lo.0 && b.hi.0 <= br.hi.0)
            .map(|b| Bracket {
                splits: br.splits + 1,
                ..b
            })
            .collect()
    }

    /// Measures the scan's error at the ends of the evaluable runs where |r| falls towards
    /// the end and is below `tail_fraction` of the largest |r| sampled, and rescans where the
    /// scan's sign is not trusted there.
    pub fn check_tails(&mut self) {
        if self.cfg.ladder.is_none() {
            return;
        }
        let largest = self.largest();
        let mut suspects = Vec::new();
        let n = self.pts.len();
        for j in 0..n {
            let (Some(r), false) = (self.pts[j].r, self.pts[j].full) else {
                continue;
            };
            let left = (j > 0).then(|| self.pts[j - 1].r).flatten();
            let right = self.pts.get(j + 1).and_then(|p| p.r);
            // An end of a run: evaluable on one side only.
            let inner = match (left, right) {
                (Some(l), None) | (None, Some(l)) => l,
                _ => continue,
            };
            if r.abs() < inner.abs() && r.abs() < self.cfg.tail_fraction * largest {
                suspects.push(j);
            }
        }
        for j in suspects.into_iter().rev() {
            let Pt { x, r: Some(scan), .. } = self.pts[j] else {
                continue;
            };
            if self.in_region(x) {
                continue;
            }
            let full = self.problem.value(x, Fidelity::Full);
            self.evaluations += 1;
            match full {
                Ok(v) if v.is_finite() => {
                    let d = (v - scan).abs();
                    self.pts[j] = Pt {
                        x,
                        r: Some(v),
                        full: true,
                        kind: 0,
                    };
                    if opposite(v, scan) || scan.abs() <= self.cfg.trust_factor * d {
                        self.rescan(x, x, d);
                    }
                }
                // The scan's value stands: the full evaluation failed where the scan's did not.
                _ => {}
            }
        }
    }

    /// Measures the scan's error at the ends of a scan bracket that did not refine (2 full
    /// evaluations) and, where the scan's signs are not trusted there, rescans around it.
    /// Returns whether it rescanned (the bracket's samples were replaced).
    pub fn check_bracket(&mut self, br: &Bracket) -> bool {
        if self.cfg.ladder.is_none() || br.full || self.in_region(br.lo.0) || self.in_region(br.hi.0) {
            return false;
        }
        let [fl, fh] = self.problem.pair([br.lo.0, br.hi.0], Fidelity::Full);
        self.evaluations += 2;
        let (Ok(fl), Ok(fh)) = (fl, fh) else { return false };
        if !(fl.is_finite() && fh.is_finite()) {
            return false;
        }
        let d = (fl - br.lo.1).abs().max((fh - br.hi.1).abs());
        let k = self.cfg.trust_factor;
        let trusted = !opposite(fl, br.lo.1)
            && !opposite(fh, br.hi.1)
            && br.lo.1.abs() > k * d
            && br.hi.1.abs() > k * d;
        if trusted {
            return false;
        }
        self.rescan(br.lo.0, br.hi.0, d);
        true
    }

    /// Re-evaluates at full fidelity, on the fine grid and at the samples already there, the
    /// region around [x0, x1] over which
    /// the scan-fidelity |r| stays below `trust_factor`·d (bounded by the first trusted or
    /// unevaluable sample on each side, or the range), and replaces its samples.
    fn rescan(&mut self, x0: f64, x1: f64, d: f64) {
        let threshold = self.cfg.trust_factor * d;
        let untrusted = |p: &Pt| p.r.is_some_and(|r| !p.full && r.abs() <= threshold);
        let pts = &self.pts;
        let Some(i0) = pts.iter().position(|p| p.x >= x0) else {
            return;
        };
        let Some(i1) = pts.iter().rposition(|p| p.x <= x1) else {
            return;
        };
        let mut l = i0;
        while l > 0 && untrusted(&pts[l - 1]) {
            l -= 1;
        }
        let mut r = i1;
        while r + 1 < pts.len() && untrusted(&pts[r + 1]) {
            r += 1;
        }
        let (a, b) = self.cfg.range;
        let lo = if l > 0 { pts[l - 1].x } else { a };
        let hi = if r + 1 < pts.len() { pts[r + 1].x } else { b };
        if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
            return;
        }
        // The main scan's fine spacing over [lo, hi], ends included, at most the scan's points.
        let span = |u: f64, v: f64| if self.cfg.scan.log { (v / u).ln() } else { v - u };
        let fine = span(a, b) / (self.cfg.scan.points - 1) as f64;
        let steps = (span(lo, hi) / fine).ceil();
        let points = if steps.is_finite() {
            (steps as usize + 1).clamp(3, self.cfg.scan.points)
        } else {
            3
        };
        let sub = ScanConfig {
            points,
            stride: 1,
            ..self.cfg.scan
        };
        // The fine grid and the samples already there (e.g. an edge's bisections), all at
        // full fidelity.
        let mut xs: Vec<f64> = (0..sub.points).map(|i| grid(lo, hi, &sub, i)).collect();
        xs.extend(self.pts.iter().map(|p| p.x).filter(|&x| lo < x && x < hi));
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let values = self.problem.values(&xs, Fidelity::Full);
        self.evaluations += xs.len();
        self.pts.retain(|p| p.x < lo || p.x > hi);
        self.insert(xs.into_iter().zip(values).map(|(x, v)| (x, v, true)));
        self.regions.push((lo, hi));
    }

    /// The brackets with an end in the region most recently rescanned (its samples are new).
    pub fn last_region_brackets(&self) -> Vec<Bracket> {
        let Some(&(lo, hi)) = self.regions.last() else {
            return Vec::new();
        };
        self.brackets()
            .into_iter()
            .filter(|b| b.hi.0 >= lo && b.lo.0 <= hi)
            .collect()
    }

    /// Whether a bracket no longer holds: its end samples were replaced (by a rescan) since it
    /// was formed, or are no longer consecutive.
    pub fn superseded(&self, br: &Bracket) -> bool {
        let Ok(i) = self.pts.binary_search_by(|p| p.x.total_cmp(&br.lo.0)) else {
            return true;
        };
        if self.pts[i].r != Some(br.lo.1) {
            return true;
        }
        if br.lo.0 == br.hi.0 {
            return false;
        }
        // The next sample must be the bracket's other end, with its value.
        self.pts
            .get(i + 1)
            .is_none_or(|p| p.x != br.hi.0 || p.r != Some(br.hi.1))
    }
}

/// Point `i` of the grid of `cfg` on [a, b] (ends exact).
fn grid(a: f64, b: f64, cfg: &ScanConfig, i: usize) -> f64 {
    let n = cfg.points;
    if i == 0 {
        a
    } else if i == n - 1 {
        b
    } else if cfg.log {
        (a.ln() + (b.ln() - a.ln()) * (i as f64 / (n - 1) as f64)).exp()
    } else {
        a + (b - a) * (i as f64 / (n - 1) as f64)
    }
}

/// Brent's minimization (golden section with parabolic steps) of g over (lo, hi) from the
/// interior point `start` = (t, g(t)), stopped at the first value ≤ 0, at the tolerance `tol`
/// in t, when two evaluations in a row lower the minimum by less than a tenth of itself,
/// after `max_evals` evaluations, or at an unevaluable point (`None`). Returns the lowest
/// point.
fn brent_min(
    g: &mut impl FnMut(f64) -> Option<f64>,
    (mut a, mut b): (f64, f64),
    start: (f64, f64),
    tol: f64,
    max_evals: usize,
) -> (f64, f64) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    const STALL: f64 = 0.1;
    let mut stalled = 0;
    let (mut x, mut fx) = start;
    let (mut w, mut fw, mut v, mut fv) = (x, fx, x, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..max_evals {
        let xm = 0.5 * (a + b);
        let tol2 = 2.0 * tol;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) || fx <= 0.0 {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_prev = e;
            e = d;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let Some(fu) = g(u) else { break };
        // Stalled: two evaluations in a row lowered the minimum by less than `STALL` of
        // itself, so it converges to a positive value (a dip of |r|, not a pair of roots;
        // most dips are the scan's noise on a flat residual, and stop here after two).
        if fu > 0.0 && fx - fu < STALL * fu {
            stalled += 1;
            if stalled >= 2 {
                if fu < fx {
                    (x, fx) = (u, fu);
                }
                break;
            }
        } else {
            stalled = 0;
        }
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// Roots (in increasing x) with the ones that coincide merged: consecutive roots closer than
/// the larger of their error estimates and `merge_rel_tol`·|x| are one root, the one with the
/// smaller |r| kept. Returns the roots and how many were merged away.
pub(super) fn merge<S>(mut found: Vec<Found<S>>, merge_rel_tol: f64) -> (Vec<Found<S>>, usize) {
    found.sort_by(|p, q| p.x.total_cmp(&q.x));
    let before = found.len();
    let mut out: Vec<Found<S>> = Vec::with_capacity(before);
    for f in found {
        if let Some(last) = out.last_mut() {
            let gap = (f.x - last.x).abs();
            let within = last
                .error
                .abs()
                .max(f.error.abs())
                .max(merge_rel_tol * f.x.abs().max(last.x.abs()));
            if gap <= within {
                if f.residual.abs() < last.residual.abs() {
                    *last = f;
                }
                continue;
            }
        }
        out.push(f);
    }
    let merged = before - out.len();
    (out, merged)
}
