//! Every root of a shooting residual in a range, or the root nearest a guess.
//!
//! A shooting method reduces a boundary-value problem to a scalar residual r(x) of one unknown
//! x (e.g. a free-surface temperature), each evaluation an integration. This module finds its
//! roots without knowing what x is; the application supplies the residual ([`Shooting`]) at
//! three fidelities ([`Fidelity`]: the scan's loose tolerances, an intermediate tolerance, and
//! its own), the full evaluation at a root ([`Shooting::shot`], e.g. a trajectory with its
//! profiles), and may evaluate batches and pairs in parallel.
//!
//! - [`all_roots`]: the adaptive bracket scan ([`crate::root::scan_adaptive_batch`]) over the
//!   range at scan fidelity, then each bracket refined ([`root_in_bracket`]) and handed to the
//!   application's acceptance test; the roots accepted, the brackets rejected with a typed
//!   [`Rejection`], and the samples of the scan.
//! - [`bracket_near`] / [`root_near`]: an outward bracket search from a guess (factors
//!   q, q², q⁴, … on both sides), then the same refinement: for sweeps and continuation, where
//!   a neighbouring root is known.
//! - [`root_continued`]: the ladder's predictor and full rounds from an accurate prediction
//!   (a tangent along a branch of roots), confined to a trust region: continuation without a
//!   scan or bracket search.
//! - [`roots_of_samples`]: the sign changes of an already sampled residual with a continuous
//!   interpolant (e.g. along one trajectory's dense output), each refined by Brent.
//!
//! # The refinement ladder ([`root_in_bracket`])
//! With a scan looser than the full fidelity ([`ShootingConfig::ladder`]):
//! 1. paired secant rounds ([`crate::root::paired_polish`]) at scan fidelity from the root of
//!    the scan bracket's chord, to `coarse_rel_tol` scan rtol (Brent at scan fidelity if they
//!    fail);
//! 2. one predictor round ([`crate::root::secant_pair_step`]) at the intermediate fidelity
//!    (`predictor_rel_tol` full rtol, or √(scan_rtol·rtol); skipped when rtol ≥ scan_rtol,
//!    and for a start already within the acceptance tolerance of step 3);
//! 3. rounds at full fidelity whose candidate is the full shot ([`crate::root::accept_pairs`]),
//!    accepted when the secant step from it is below `x_tol + polish_rel_tol·rtol·|x|`; that
//!    step is the reported error, and the accepted shot is the result.
//!
//! # What the scan cannot see (`shooting/resolve.rs`)
//! Before refining, [`all_roots`] bisects the edges of the evaluable domain (and looks for an
//! evaluable island between two kinds of failure), searches every dip of |r| deeper than
//! `dip_depth` below the chord of its neighbours (a local minimum over the samples without a
//! sign change) for a pair of close roots, and measures the scan's error where its signs may
//! be noise (at the ends of the evaluable runs where |r| falls towards them, at a deep dip's
//! bottom, and at the ends of a scan bracket that does not refine); where |r_scan| is not
//! above `trust_factor` times that error, the region is re-evaluated at full fidelity on the
//! fine grid. A sign change that fails across an unevaluable gap is split; roots refined to
//! the same point from two brackets are merged. [`Roots::resolution`] says what was done; the
//! private `resolve` module has the details.
//!
//! If step 3 fails, Brent at full fidelity on brackets around the coarse root (10, 100, 1000
//! scan rtol wide), then on the scan bracket widened by 0, 1, 2 steps ([`Widen`]). Without a
//! ladder, only the Brent stage. A sign change that is not a root (a pole: |r| at the refined
//! point stays above `pole_fraction` of the smaller end value) is rejected.

use std::convert::Infallible;

mod resolve;

use crate::Preset;
use crate::error::{SolveError, check};
use crate::root::{
    Accepted, RootConfig, ScanConfig, accept_pairs, find_root, find_root_from, paired_polish,
    scan_adaptive_batch, secant_pair_step,
};

/// Which accuracy an evaluation of the residual is wanted at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fidelity {
    /// The scan's loose tolerances (the sign and rough size of r).
    Scan,
    /// An intermediate relative tolerance (the predictor round of the ladder).
    Intermediate(f64),
    /// The application's own tolerances: the value the root is defined by.
    Full,
}

/// A scalar shooting residual r(x), supplied by the application.
///
/// Only [`Self::value`] and [`Self::shot`] are required; the batch and pair methods exist so
/// that the application can evaluate independent points in parallel (their defaults are
/// sequential, and results must not depend on the order).
pub trait Shooting {
    /// The application's error.
    type Error;
    /// What a full evaluation produces besides r (e.g. the trajectory).
    type Shot;

    /// r(x) at `fidelity`.
    ///
    /// # Errors
    /// The application's error (e.g. the integration failed at this x).
    fn value(&self, x: f64, fidelity: Fidelity) -> Result<f64, Self::Error>;

    /// The full evaluation at x: r(x) at [`Fidelity::Full`] and the shot. Its r must equal
    /// `value(x, Fidelity::Full)`.
    ///
    /// # Errors
    /// The application's error.
    fn shot(&self, x: f64) -> Result<(f64, Self::Shot), Self::Error>;

    /// The scan's evaluations, one per point in order ([`Fidelity::Scan`] by default; an
    /// application may retry a failed point at a higher fidelity here).
    fn scan_values(&self, xs: &[f64]) -> Vec<Result<f64, Self::Error>> {
        xs.iter().map(|&x| self.value(x, Fidelity::Scan)).collect()
    }

    /// Values at one fidelity, one per point in order (the full-fidelity rescans of
    /// [`all_roots`]); sequential by default.
    fn values(&self, xs: &[f64], fidelity: Fidelity) -> Vec<Result<f64, Self::Error>> {
        xs.iter().map(|&x| self.value(x, fidelity)).collect()
    }

    /// Two values at one fidelity (a paired secant round).
    fn pair(&self, xs: [f64; 2], fidelity: Fidelity) -> [Result<f64, Self::Error>; 2] {
        [self.value(xs[0], fidelity), self.value(xs[1], fidelity)]
    }

    /// The full shot at `x0` and the full-fidelity value at `x1` (a candidate round).
    #[allow(clippy::type_complexity, reason = "a pair of the two results above")]
    fn shot_and_value(
        &self,
        x0: f64,
        x1: f64,
    ) -> (Result<(f64, Self::Shot), Self::Error>, Result<f64, Self::Error>) {
        (self.shot(x0), self.value(x1, Fidelity::Full))
    }
}

/// The relative tolerances of the scan and full fidelities, when they differ: the refinement
/// then climbs the ladder of the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ladder {
    /// Relative tolerance the scan-fidelity residual is computed to (> 0).
    pub scan_rtol: f64,
    /// Relative tolerance of the full fidelity (≥ 0; 0 for a fixed-step method).
    pub rtol: f64,
}

/// The scan stage of a shooting search: the bracket scan and the relative tolerance its
/// residuals are computed to (the scan fidelity of [`Ladder::scan_rtol`]; an application
/// never scans tighter than its full tolerance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanStage {
    /// The bracket scan ([`ScanConfig::preset`]).
    pub scan: ScanConfig,
    /// Relative (and absolute) tolerance of a scan-fidelity residual, in (0, 1].
    pub rtol: f64,
}

impl ScanStage {
    /// The settings of a preset, the same for every preset: the sign of a residual needs few
    /// digits, and brackets are refined at the preset's own tolerances (docs/performance.md:
    /// a scan shot at 1e-4 costs a fraction of one at 1e-9). [`ScanConfig::preset`] and
    /// `rtol` = 1e-4.
    pub fn preset(p: Preset) -> Self {
        let rtol = match p {
            Preset::Fast | Preset::Default | Preset::Accurate => 1e-4,
        };
        Self {
            scan: ScanConfig::preset(p),
            rtol,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    ///
    /// # Errors
    /// [`SolveError::InvalidConfig`].
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        self.scan.validate()?;
        check(
            self.rtol.is_finite() && self.rtol > 0.0 && self.rtol <= 1.0,
            "scan rtol",
            self.rtol,
            "(0, 1]",
        )
    }
}

impl Default for ScanStage {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// How a bracket is widened for the Brent fall-back: by `k` steps on each side, inside [a, b].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Widen {
    /// One step is one spacing of a scan's fine grid of `points` points on [a, b] (a ratio for
    /// a geometric grid).
    Grid {
        /// The scanned range.
        range: (f64, f64),
        /// Fine grid points.
        points: usize,
        /// Geometric spacing.
        log: bool,
    },
    /// One step is the factor `ratio` (> 1) on each end, inside `range`.
    Ratio {
        /// The allowed range.
        range: (f64, f64),
        /// The factor per step.
        ratio: f64,
    },
}

impl Widen {
    /// [lo, hi] widened by `k` steps, inside the range.
    #[must_use]
    pub fn apply(&self, (lo, hi): (f64, f64), k: f64) -> (f64, f64) {
        match *self {
            Widen::Grid {
                range: (a, b),
                points,
                log,
            } => {
                let n = points.max(2) as f64 - 1.0;
                if log {
                    let q = ((b / a).ln() * k / n).exp();
                    ((lo / q).max(a), (hi * q).min(b))
                } else {
                    let d = (b - a) * k / n;
                    ((lo - d).max(a), (hi + d).min(b))
                }
            }
            Widen::Ratio { range: (a, b), ratio } => {
                let g = ratio.powf(k);
                ((lo / g).max(a), (hi * g).min(b))
            }
        }
    }
}

/// Settings of the root search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingConfig {
    /// The range of x searched, a < b, both finite (both > 0 for a log scan or a search near
    /// a guess).
    pub range: (f64, f64),
    /// The bracket scan of [`all_roots`].
    pub scan: ScanConfig,
    /// Brent's settings at full fidelity (and the `x_tol` of the paired rounds).
    pub root: RootConfig,
    /// The scan and full tolerances when they differ (`None`: refine by Brent only).
    pub ladder: Option<Ladder>,
    /// The coarse stage stops at an estimated error of this many scan rtol (relative to x):
    /// the scan-fidelity residual locates x no better. > 0.
    pub coarse_rel_tol: f64,
    /// First offset of the coarse stage, relative to x: inside the scan spacing, below the
    /// error of the chord's root. > 0.
    pub coarse_first_offset: f64,
    /// The final rounds accept a candidate whose secant step is below this many full rtol
    /// (relative to x). ≥ 0.
    pub polish_rel_tol: f64,
    /// Most residual evaluations of each paired stage before falling back to Brent, ≥ 2.
    pub polish_iterations: usize,
    /// The rtol of the predictor round between the coarse and full stages, in units of the
    /// full rtol (finite, ≥ 1); `None`: the geometric mean of the scan and full rtols. A
    /// predictor within `polish_rel_tol` full rtol of the root lets the first round of full
    /// shots accept its candidate; a tighter one costs more per shot (as tol^(−1/(q+1)) for an
    /// integrator of order q).
    pub predictor_rel_tol: Option<f64>,
    /// A refined sign change is a pole, not a root, when |r| there exceeds this fraction of
    /// the smaller |r| at the bracket ends. > 0.
    pub pole_fraction: f64,
    /// First factor of the outward search of [`bracket_near`] (q, q², q⁴, …), > 1.
    pub near_ratio: f64,
    /// Most evaluations of the outward search, ≥ 1.
    pub near_evaluations: usize,
    /// Bisections of each edge of the evaluable domain (between a sample where r could be
    /// evaluated and one where it could not), so that a root next to the edge inside the last
    /// grid interval is bracketed. ≤ 64.
    pub edge_evaluations: usize,
    /// Most evaluations of the search of one dip of |r| for a pair of close roots (0: dips
    /// are not searched). ≤ 1000.
    pub dip_evaluations: usize,
    /// A dip is searched when its bottom lies below the chord of its neighbours by more than
    /// this fraction of its |r| (the scan's noise on a flat residual makes shallow dips of a
    /// few per cent). ≥ 0.
    pub dip_depth: f64,
    /// A scan-fidelity value is trusted when |r_scan| exceeds this many times its measured
    /// error |r_full − r_scan|; elsewhere the region is rescanned at full fidelity. ≥ 1.
    pub trust_factor: f64,
    /// The end of an evaluable run of samples is checked at full fidelity when |r| falls
    /// towards it and is below this fraction of the largest |r| sampled. [0, 1].
    pub tail_fraction: f64,
    /// Two roots closer than the larger of their error estimates and this many times |x| are
    /// one root. [0, 1e-3].
    pub merge_rel_tol: f64,
}

impl ShootingConfig {
    /// The refinement settings the Chapter 4 solves were measured with (docs/performance.md):
    /// coarse stage to 10 scan rtol from a first offset of 1 %, candidates accepted at 10 full
    /// rtol, 8 evaluations per paired stage, poles at 1e-3 of the end residuals, an outward
    /// search by factors 1.05, 1.05², … for at most 80 evaluations; each edge of the evaluable
    /// domain bisected 4 times; dips 10 % below the chord of their neighbours searched with at
    /// most 20 evaluations, scan values trusted above 10 times their measured error, run
    /// ends checked below 1 % of the largest |r|, roots merged within 1e-8·|x|.
    pub fn new(range: (f64, f64), scan: ScanConfig, root: RootConfig, ladder: Option<Ladder>) -> Self {
        ShootingConfig {
            range,
            scan,
            root,
            ladder,
            coarse_rel_tol: 10.0,
            coarse_first_offset: 0.01,
            polish_rel_tol: 10.0,
            polish_iterations: 8,
            predictor_rel_tol: None,
            pole_fraction: 1e-3,
            near_ratio: 1.05,
            near_evaluations: 80,
            edge_evaluations: 4,
            dip_evaluations: 20,
            dip_depth: 0.1,
            trust_factor: 10.0,
            tail_fraction: 1e-2,
            merge_rel_tol: 1e-8,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    ///
    /// # Errors
    /// [`SolveError::InvalidConfig`].
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        let (a, b) = self.range;
        check(
            a.is_finite() && b.is_finite() && a < b,
            "range",
            a,
            "a < b, both finite",
        )?;
        self.scan.validate()?;
        self.root.validate()?;
        if let Some(l) = self.ladder {
            check(
                l.scan_rtol.is_finite() && l.scan_rtol > 0.0,
                "ladder.scan_rtol",
                l.scan_rtol,
                "finite, > 0",
            )?;
            check(
                l.rtol.is_finite() && l.rtol >= 0.0,
                "ladder.rtol",
                l.rtol,
                "finite, >= 0",
            )?;
        }
        let positive = |name, v: f64| check(v.is_finite() && v > 0.0, name, v, "finite, > 0");
        positive("coarse_rel_tol", self.coarse_rel_tol)?;
        positive("coarse_first_offset", self.coarse_first_offset)?;
        positive("pole_fraction", self.pole_fraction)?;
        check(
            self.polish_rel_tol.is_finite() && self.polish_rel_tol >= 0.0,
            "polish_rel_tol",
            self.polish_rel_tol,
            "finite, >= 0",
        )?;
        check(
            self.polish_iterations >= 2,
            "polish_iterations",
            self.polish_iterations as f64,
            ">= 2",
        )?;
        if let Some(k) = self.predictor_rel_tol {
            check(k.is_finite() && k >= 1.0, "predictor_rel_tol", k, "finite, >= 1")?;
        }
        check(
            self.near_ratio.is_finite() && self.near_ratio > 1.0,
            "near_ratio",
            self.near_ratio,
            "finite, > 1",
        )?;
        check(
            self.near_evaluations >= 1,
            "near_evaluations",
            self.near_evaluations as f64,
            ">= 1",
        )?;
        check(
            self.edge_evaluations <= 64,
            "edge_evaluations",
            self.edge_evaluations as f64,
            "<= 64",
        )?;
        check(
            self.dip_evaluations <= 1000,
            "dip_evaluations",
            self.dip_evaluations as f64,
            "<= 1000",
        )?;
        check(
            self.dip_depth.is_finite() && self.dip_depth >= 0.0,
            "dip_depth",
            self.dip_depth,
            "finite, >= 0",
        )?;
        check(
            self.trust_factor.is_finite() && self.trust_factor >= 1.0,
            "trust_factor",
            self.trust_factor,
            "finite, >= 1",
        )?;
        check(
            (0.0..=1.0).contains(&self.tail_fraction),
            "tail_fraction",
            self.tail_fraction,
            "[0, 1]",
        )?;
        check(
            (0.0..=1e-3).contains(&self.merge_rel_tol),
            "merge_rel_tol",
            self.merge_rel_tol,
            "[0, 1e-3]",
        )
    }

    /// The widening of a scan bracket: one step per fine grid spacing.
    #[must_use]
    pub fn grid_widen(&self) -> Widen {
        Widen::Grid {
            range: self.range,
            points: self.scan.points,
            log: self.scan.log,
        }
    }
}

/// How a root was refined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Paired secant rounds up the ladder, ending on an accepted full shot.
    Secant,
    /// Brent at full fidelity.
    Brent,
    /// A sample with r = 0 exactly.
    Exact,
}

impl Method {
    /// Lower-case name (`"secant"`, `"brent"`, `"exact"`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Secant => "secant",
            Method::Brent => "brent",
            Method::Exact => "exact",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A refined root with its full shot.
#[derive(Debug, Clone, PartialEq)]
pub struct Found<S> {
    /// The root.
    pub x: f64,
    /// r(x) at full fidelity.
    pub residual: f64,
    /// The bracket it was refined from.
    pub bracket: (f64, f64),
    /// Residual evaluations spent refining (two per paired round; the scan's not counted).
    pub evaluations: usize,
    /// Error estimate of x: the accepted secant step, or the final Brent bracket width.
    pub error: f64,
    /// How it was refined.
    pub method: Method,
    /// dr/dx at x at full fidelity where the refinement ended on a secant round: the slope of
    /// the chord through x and its partner (the last offset, ~ the error of the round before,
    /// away), to about that offset times r''/r'. `None` after Brent or an exact zero.
    pub slope: Option<f64>,
    /// The full shot at x.
    pub shot: S,
}

/// Why a bracket did not give an accepted root.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Rejection<E> {
    /// The refinement failed (no bracket at full fidelity, not converged, the residual failed).
    #[error("refinement failed: {0}")]
    NotRefined(SolveError<E>),
    /// A sign change that is not a root: |r| at the refined point stays large.
    #[error("sign change is not a root: |r| = {residual:e} at x = {x} (ends: |r| >= {ends:e})")]
    Pole {
        /// The refined point.
        x: f64,
        /// r there.
        residual: f64,
        /// The smaller |r| at the bracket ends.
        ends: f64,
    },
    /// The application's acceptance test refused the root (or failed).
    #[error("{0}")]
    Refused(E),
}

/// A bracket [lo, hi] and why it gave no accepted root.
pub type Rejected<E> = ((f64, f64), Rejection<E>);

/// A sign change of r with its end values: ((lo, r(lo)), (hi, r(hi))).
pub type SignChange = ((f64, f64), (f64, f64));

/// The outcome of [`all_roots`].
#[derive(Debug, Clone)]
pub struct Roots<T, E> {
    /// The accepted roots, in increasing x.
    pub accepted: Vec<T>,
    /// The brackets that gave no accepted root, with the reason.
    pub rejected: Vec<Rejected<E>>,
    /// The scan: (x, r) in increasing x; `None` where r could not be evaluated or was not finite.
    pub samples: Vec<(f64, Option<f64>)>,
    /// The error of the first scan point (in increasing x) where r could not be evaluated, if
    /// any: what to report when no point could be.
    pub first_error: Option<E>,
    /// What resolving the scan cost and found (module docs, "What the scan cannot see").
    pub resolution: Resolution,
}

/// What [`all_roots`] did beyond the scan and the refinement of its brackets.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Resolution {
    /// Edges of the evaluable domain bisected are counted in `evaluations`; dips of |r|
    /// searched for a pair of close roots.
    pub dips: usize,
    /// Regions [a, b] re-evaluated at full fidelity because the scan's signs were not
    /// trusted there.
    pub rescanned: Vec<(f64, f64)>,
    /// Roots merged into another (refined to the same point from two brackets).
    pub merged: usize,
    /// Residual evaluations spent on dips, error measurements and rescans.
    pub evaluations: usize,
}

impl<T, E> Roots<T, E> {
    /// Samples at which r could be evaluated.
    pub fn evaluated(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.samples.iter().filter_map(|&(x, r)| r.map(|r| (x, r)))
    }

    /// True when r was evaluable somewhere and vanished at every evaluated sample (the
    /// residual is identically zero: no root is determined).
    #[must_use]
    pub fn indeterminate(&self) -> bool {
        let mut any = false;
        for (_, r) in self.evaluated() {
            if r != 0.0 {
                return false;
            }
            any = true;
        }
        any
    }
}

/// Every root of `problem` in `cfg.range`: the adaptive scan at scan fidelity
/// ([`Shooting::scan_values`]); its dips searched and its untrusted regions rescanned at full
/// fidelity (module docs, "What the scan cannot see"); each sign-change bracket refined by
/// [`root_in_bracket`] (widened by grid spacings in the Brent fall-back; a bracket that does
/// not refine has its scan error measured and may be rescanned); coincident roots merged;
/// and each root, in increasing x, passed to `accept`, which turns it into the caller's result
/// or refuses it.
///
/// # Errors
/// `InvalidConfig` for bad settings (refinement failures are rejections, not errors).
pub fn all_roots<P: Shooting, T>(
    problem: &P,
    cfg: &ShootingConfig,
    mut accept: impl FnMut(Found<P::Shot>) -> Result<T, P::Error>,
) -> Result<Roots<T, P::Error>, SolveError<P::Error>> {
    cfg.validate().map_err(SolveError::widen)?;
    let (a, b) = cfg.range;
    let scan = scan_adaptive_batch(|xs: &[f64]| problem.scan_values(xs), a, b, &cfg.scan)
        .map_err(SolveError::widen)?;
    let mut first_error = None;
    let pts: Vec<resolve::Pt> = scan
        .samples
        .into_iter()
        .map(|(x, r)| match r {
            Ok(v) => resolve::Pt {
                x,
                r: Some(v).filter(|v| v.is_finite()),
                full: cfg.ladder.is_none(),
                kind: 0,
            },
            Err(e) => {
                let kind = resolve::kind_of(&e);
                first_error.get_or_insert(e);
                resolve::Pt {
                    x,
                    r: None,
                    full: cfg.ladder.is_none(),
                    kind,
                }
            }
        })
        .collect();
    let mut res = resolve::Resolver::new(problem, cfg, pts, first_error);
    res.refine_edges();
    res.check_tails();
    res.resolve_dips();
    let widen = cfg.grid_widen();
    let mut found = Vec::new();
    let mut rejected = Vec::new();
    let mut queue: std::collections::VecDeque<resolve::Bracket> = res.brackets().into();
    // Bounded: a bracket is refined once; a failed one rescans at most once (its region is
    // then at full fidelity, and brackets there do not rescan), each rescan adding at most
    // the brackets of its region.
    while let Some(br) = queue.pop_front() {
        if res.superseded(&br) {
            continue;
        }
        let (lo, hi) = (br.lo.0, br.hi.0);
        match root_in_bracket(problem, (lo, hi), (Some(br.lo.1), Some(br.hi.1)), widen, cfg) {
            Ok(f) => found.push(f),
            Err(r @ Rejection::NotRefined(_)) => {
                if res.check_bracket(&br) {
                    queue.retain(|q| !res.superseded(q));
                    queue.extend(res.last_region_brackets());
                    continue;
                }
                let parts = res.split(&br);
                if parts.is_empty() {
                    rejected.push(((lo, hi), r));
                } else {
                    queue.extend(parts);
                }
            }
            Err(r) => rejected.push(((lo, hi), r)),
        }
    }
    let (found, merged) = resolve::merge(found, cfg.merge_rel_tol);
    let mut accepted = Vec::new();
    for f in found {
        let bracket = f.bracket;
        match accept(f) {
            Ok(t) => accepted.push(t),
            Err(e) => rejected.push((bracket, Rejection::Refused(e))),
        }
    }
    rejected.sort_by(|p, q| p.0.0.total_cmp(&q.0.0));
    let resolution = Resolution {
        dips: res.dips,
        rescanned: res.regions.clone(),
        merged,
        evaluations: res.evaluations,
    };
    let samples = res.pts.iter().map(|p| (p.x, p.r)).collect();
    Ok(Roots {
        accepted,
        rejected,
        samples,
        first_error: res.first_error,
        resolution,
    })
}

/// A root refined from the scan bracket [lo, hi] (with the scan-fidelity values at its ends,
/// where known) by the ladder of the module docs, its full shot, and the pole test.
///
/// # Errors
/// [`Rejection::NotRefined`] when no stage finds the root; [`Rejection::Pole`].
pub fn root_in_bracket<P: Shooting>(
    problem: &P,
    (lo, hi): (f64, f64),
    (r_lo, r_hi): (Option<f64>, Option<f64>),
    widen: Widen,
    cfg: &ShootingConfig,
) -> Result<Found<P::Shot>, Rejection<P::Error>> {
    let refined = refine(problem, (lo, hi), (r_lo, r_hi), widen, cfg).map_err(Rejection::NotRefined)?;
    let (residual, shot) = match refined.shot {
        Some(s) => s,
        None => problem
            .shot(refined.x)
            .map_err(|e| Rejection::NotRefined(SolveError::System(e)))?,
    };
    let ends = r_lo
        .unwrap_or(f64::INFINITY)
        .abs()
        .min(r_hi.unwrap_or(f64::INFINITY).abs());
    if lo != hi && residual.abs() > cfg.pole_fraction * ends {
        return Err(Rejection::Pole {
            x: refined.x,
            residual,
            ends,
        });
    }
    Ok(Found {
        x: refined.x,
        residual,
        bracket: (lo, hi),
        evaluations: refined.evaluations,
        error: refined.error,
        method: refined.method,
        slope: refined.slope,
        shot,
    })
}

/// A root of [`refine`], with the full shot where the refinement made it.
struct Refined<S> {
    x: f64,
    evaluations: usize,
    error: f64,
    method: Method,
    slope: Option<f64>,
    shot: Option<(f64, S)>,
}

/// The ladder of the module docs on one bracket.
fn refine<P: Shooting>(
    problem: &P,
    (lo, hi): (f64, f64),
    (r_lo, r_hi): (Option<f64>, Option<f64>),
    widen: Widen,
    cfg: &ShootingConfig,
) -> Result<Refined<P::Shot>, SolveError<P::Error>> {
    let full = |x: f64| problem.value(x, Fidelity::Full);
    if lo == hi {
        full(lo).map_err(SolveError::System)?;
        return Ok(Refined {
            x: lo,
            evaluations: 1,
            error: 0.0,
            method: Method::Exact,
            slope: None,
            shot: None,
        });
    }
    let mut spent = 0;
    let mut candidates: Vec<(f64, f64)> = Vec::new();
    if let (Some(fa), Some(fb), Some(ladder)) = (r_lo, r_hi, cfg.ladder) {
        let scan_rtol = ladder.scan_rtol;
        let pairs = |fidelity: Fidelity| move |xs: [f64; 2]| problem.pair(xs, fidelity);
        let paired = RootConfig {
            max_iterations: cfg.polish_iterations,
            ..cfg.root
        };
        // A failure at scan fidelity only skips to the Brent brackets below.
        let chord = (lo - fa * (hi - lo) / (fb - fa)).clamp(lo, hi);
        let coarse = match paired_polish(
            pairs(Fidelity::Scan),
            chord,
            cfg.coarse_first_offset * chord,
            (lo, hi),
            cfg.coarse_rel_tol * scan_rtol,
            &paired,
        ) {
            Ok(p) => Ok((p.x, p.evaluations)),
            Err(_) => find_root_from(
                |x| problem.value(x, Fidelity::Scan),
                (lo, fa),
                (hi, fb),
                &RootConfig {
                    x_tol: cfg.coarse_rel_tol * scan_rtol * lo,
                    ..cfg.root
                },
            )
            .map(|r| (r.x, r.iterations)),
        };
        if let Ok((coarse_x, coarse_evaluations)) = coarse {
            spent += coarse_evaluations;
            let bounds = widen.apply((lo, hi), 1.0);
            match full_rounds(problem, coarse_x, scan_rtol * coarse_x, bounds, ladder, cfg) {
                Ok((a, predictor)) => {
                    return Ok(Refined {
                        x: a.x,
                        evaluations: spent + predictor + a.evaluations,
                        error: a.step,
                        method: Method::Secant,
                        slope: chord_slope(a.x, a.f, a.partner),
                        shot: Some((a.f, a.payload)),
                    });
                }
                Err(e @ SolveError::System(_)) => return Err(e),
                Err(_) => spent += cfg.polish_iterations,
            }
            let mut delta = 10.0 * scan_rtol;
            for _ in 0..3 {
                candidates.push((
                    (coarse_x * (1.0 - delta)).max(lo),
                    (coarse_x * (1.0 + delta)).min(hi),
                ));
                delta *= 10.0;
            }
        }
    }
    for k in [0.0, 1.0, 2.0] {
        candidates.push(widen.apply((lo, hi), k));
    }
    let mut last = None;
    for (l, h) in candidates {
        match find_root(full, l, h, &cfg.root) {
            Ok(r) => {
                return Ok(Refined {
                    x: r.x,
                    evaluations: spent + r.evaluations,
                    error: r.bracket.1 - r.bracket.0,
                    method: Method::Brent,
                    slope: None,
                    shot: None,
                });
            }
            // A candidate that does not bracket, or reaches past the evaluable domain (the
            // wider ones may, next to its edge), gives way to the next.
            Err(e @ (SolveError::NoBracket { .. } | SolveError::System(_))) => {
                spent += 2;
                last = Some(e);
            }
            Err(e) => return Err(e),
        }
    }
    // `candidates` always holds the three widened brackets, so `last` is set here.
    Err(last.unwrap_or(SolveError::NoBracket {
        a: lo,
        b: hi,
        fa: f64::NAN,
        fb: f64::NAN,
    }))
}

/// The slope of the chord through (x, f) and `partner`, if finite and non-zero.
fn chord_slope(x: f64, f: f64, (xp, fp): (f64, f64)) -> Option<f64> {
    let slope = (fp - f) / (xp - x);
    (slope.is_finite() && slope != 0.0).then_some(slope)
}

/// The root accepted by [`full_rounds`] and the evaluations of its predictor round.
type FullRounds<S, E> = Result<(Accepted<S>, usize), SolveError<E>>;

/// Steps 2 and 3 of the ladder (module docs) from `start`, with a first offset `offset` (about
/// the error of `start`): the predictor round at the intermediate fidelity, then the rounds
/// of full shots. Returns the accepted root and the evaluations of the predictor round.
fn full_rounds<P: Shooting>(
    problem: &P,
    start: f64,
    offset: f64,
    bounds: (f64, f64),
    ladder: Ladder,
    cfg: &ShootingConfig,
) -> FullRounds<P::Shot, P::Error> {
    let (scan_rtol, rtol) = (ladder.scan_rtol, ladder.rtol);
    let paired = RootConfig {
        max_iterations: cfg.polish_iterations,
        ..cfg.root
    };
    let rel_tol = cfg.polish_rel_tol * rtol;
    let accept = rel_tol * start.abs();
    // The predictor round, skipped for a start already within the acceptance tolerance (the
    // first round of full shots, with a pair 10 tolerances apart, accepts it) and for a full
    // fidelity no tighter than the scan.
    let (start, offset, spent) = if offset <= accept {
        (start, 10.0 * accept, 0)
    } else if rtol < scan_rtol {
        let mid = match cfg.predictor_rel_tol {
            Some(k) => (k * rtol).min(scan_rtol),
            None => (scan_rtol * rtol).sqrt(),
        };
        match secant_pair_step(
            |xs: [f64; 2]| problem.pair(xs, Fidelity::Intermediate(mid)),
            start,
            offset,
            bounds,
        ) {
            Ok(step) => (step.next, 10.0 * mid * step.next, 2),
            Err(_) => (start, offset, 0),
        }
    } else {
        (start, offset, 0)
    };
    let candidate = |x0: f64, x1: f64| problem.shot_and_value(x0, x1);
    accept_pairs(candidate, start, offset, bounds, rel_tol, &paired).map(|a| (a, spent))
}

/// No sign change found by the outward search of [`bracket_near`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoSignChange {
    /// The farthest points evaluated on each side (the guess where a side died at once).
    pub reach: (f64, f64),
    /// r at those points (NaN where none could be evaluated).
    pub residuals: (f64, f64),
    /// Points tried.
    pub points: usize,
    /// Points at which r could be evaluated.
    pub evaluated: usize,
}

/// A sign-change bracket ((lo, r_lo), (hi, r_hi)) of r at scan fidelity nearest to `guess`: r
/// at the guess, then at guess/q and guess·q for q = `near_ratio`, q², q⁴, … (inside
/// `cfg.range`), a side stopping where r cannot be evaluated or at the end of the range; the
/// first sign change (or exact zero) met is taken.
///
/// # Errors
/// [`NoSignChange`] with how far the search reached.
pub fn bracket_near<P: Shooting>(
    problem: &P,
    guess: f64,
    cfg: &ShootingConfig,
) -> Result<SignChange, NoSignChange> {
    let (a, b) = cfg.range;
    let r = |x: f64| problem.value(x, Fidelity::Scan).ok().filter(|v| v.is_finite());
    let r0 = r(guess);
    let mut points = 1;
    // The last point evaluated on each side, while that side is alive.
    let mut sides: [Option<(f64, f64)>; 2] = [r0.map(|f| (guess, f)), r0.map(|f| (guess, f))];
    let mut bracket = (r0 == Some(0.0)).then_some(((guess, 0.0), (guess, 0.0)));
    let mut q = cfg.near_ratio;
    let mut reach = (guess, guess);
    let mut reach_r = (r0.unwrap_or(f64::NAN), r0.unwrap_or(f64::NAN));
    let mut evaluated = usize::from(r0.is_some());
    while bracket.is_none() && sides.iter().any(Option::is_some) && points < cfg.near_evaluations {
        // This ring's points: both sides at once (a pair, on two cores) where both are alive.
        let xs = [(guess / q).max(a), (guess * q).min(b)];
        let live: [bool; 2] = std::array::from_fn(|k| sides[k].is_some_and(|(x0, _)| xs[k] != x0));
        let values: [Option<f64>; 2] = match live {
            [true, true] => problem
                .pair(xs, Fidelity::Scan)
                .map(|v| v.ok().filter(|v| v.is_finite())),
            [true, false] => [r(xs[0]), None],
            [false, true] => [None, r(xs[1])],
            [false, false] => [None, None],
        };
        for (k, side) in sides.iter_mut().enumerate() {
            let Some((x0, f0)) = *side else { continue };
            let x = xs[k];
            if !live[k] {
                *side = None;
                continue;
            }
            points += 1;
            *side = values[k].map(|f| (x, f));
            if let Some((_, f)) = *side {
                evaluated += 1;
                if k == 0 {
                    reach.0 = x;
                    reach_r.0 = f;
                } else {
                    reach.1 = x;
                    reach_r.1 = f;
                }
                if bracket.is_none() && (f == 0.0 || (f > 0.0) != (f0 > 0.0)) {
                    bracket = Some(if k == 0 {
                        ((x, f), (x0, f0))
                    } else {
                        ((x0, f0), (x, f))
                    });
                }
            }
        }
        q *= q;
    }
    bracket.ok_or(NoSignChange {
        reach,
        residuals: reach_r,
        points,
        evaluated,
    })
}

/// Why [`root_near`] found no root.
#[derive(Debug, Clone, PartialEq)]
pub enum NearFailure<E> {
    /// No sign change within the search's reach.
    NoSignChange(NoSignChange),
    /// The bracket found gave no root.
    Rejected {
        /// The bracket.
        bracket: (f64, f64),
        /// Why.
        rejection: Rejection<E>,
    },
}

/// The root nearest to `guess`: [`bracket_near`], then [`root_in_bracket`] with the bracket
/// widened by factors `near_ratio` in the Brent fall-back.
///
/// # Errors
/// [`NearFailure`].
pub fn root_near<P: Shooting>(
    problem: &P,
    guess: f64,
    cfg: &ShootingConfig,
) -> Result<Found<P::Shot>, NearFailure<P::Error>> {
    let ((lo, flo), (hi, fhi)) = bracket_near(problem, guess, cfg).map_err(NearFailure::NoSignChange)?;
    let widen = Widen::Ratio {
        range: cfg.range,
        ratio: cfg.near_ratio,
    };
    root_in_bracket(problem, (lo, hi), (Some(flo), Some(fhi)), widen, cfg).map_err(|rejection| {
        NearFailure::Rejected {
            bracket: (lo, hi),
            rejection,
        }
    })
}

/// A root continued from a prediction (e.g. the tangent predictor along a branch of roots in
/// a history or sweep): steps 2 and 3 of the ladder (module docs) from `prediction` with a
/// first offset `offset` (about the prediction's expected error), no scan and no bracket
/// search. Every iterate stays inside `trust` (where the caller's branch is the only root),
/// so a prediction that is off falls outside and fails rather than finding another root; the
/// caller then falls back to [`root_near`]. The result's `bracket` is the accepted point and
/// its partner.
///
/// # Errors
/// `InvalidConfig` without a ladder ([`ShootingConfig::ladder`]: the full rounds need its
/// rtol), for a prediction outside `trust` or a `trust` outside `cfg.range`; `LeftInterval`
/// when an iterate leaves `trust`; `NotConverged` after `polish_iterations`; `System` from
/// the shots.
pub fn root_continued<P: Shooting>(
    problem: &P,
    prediction: f64,
    offset: f64,
    trust: (f64, f64),
    cfg: &ShootingConfig,
) -> Result<Found<P::Shot>, SolveError<P::Error>> {
    let ladder = cfg.ladder.ok_or(SolveError::InvalidConfig {
        name: "ladder",
        value: f64::NAN,
        range: "a scan rtol and a full rtol (continuation runs the ladder's full rounds)",
    })?;
    let (a, b) = cfg.range;
    check(
        a <= trust.0 && trust.0 < trust.1 && trust.1 <= b,
        "trust",
        trust.0,
        "an interval inside the range",
    )
    .map_err(SolveError::widen)?;
    check(
        (trust.0..=trust.1).contains(&prediction),
        "prediction",
        prediction,
        "inside trust",
    )
    .map_err(SolveError::widen)?;
    let (acc, predictor) = full_rounds(problem, prediction, offset, trust, ladder, cfg)?;
    let (lo, hi) = if acc.partner.0 < acc.x {
        (acc.partner.0, acc.x)
    } else {
        (acc.x, acc.partner.0)
    };
    Ok(Found {
        x: acc.x,
        residual: acc.f,
        bracket: (lo, hi),
        evaluations: predictor + acc.evaluations,
        error: acc.step,
        method: Method::Secant,
        slope: chord_slope(acc.x, acc.f, acc.partner),
        shot: acc.payload,
    })
}

/// A root of a sampled residual found by [`roots_of_samples`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledRoot {
    /// The root.
    pub x: f64,
    /// r there.
    pub residual: f64,
    /// The samples bracketing it.
    pub bracket: (f64, f64),
    /// Brent iterations (0 for an exact zero at a sample).
    pub iterations: usize,
    /// The final Brent bracket width (0 for an exact zero).
    pub error: f64,
    /// [`Method::Brent`] or [`Method::Exact`].
    pub method: Method,
}

/// Every sign change between consecutive evaluable samples (x, r) of a residual whose
/// continuous form is `f` (e.g. along the dense output of one integration), refined by Brent
/// with `root`; an exact zero at a sample is a root there. Each entry is the root or, for its
/// bracket, the reason it was rejected (Brent failed, or a pole: |r| above `pole_fraction` of
/// the smaller end value).
pub fn roots_of_samples<E>(
    samples: &[(f64, Option<f64>)],
    mut f: impl FnMut(f64) -> Result<f64, E>,
    root: &RootConfig,
    pole_fraction: f64,
) -> Vec<Result<SampledRoot, Rejected<E>>> {
    let mut out = Vec::new();
    for pair in samples.windows(2) {
        let ((x0, r0), (x1, r1)) = (pair[0], pair[1]);
        let (Some(r0), Some(r1)) = (r0, r1) else { continue };
        if r0 != 0.0 && (r1 == 0.0 || (r0 > 0.0) == (r1 > 0.0)) {
            continue;
        }
        if r0 == 0.0 {
            out.push(Ok(SampledRoot {
                x: x0,
                residual: 0.0,
                bracket: (x0, x1),
                iterations: 0,
                error: 0.0,
                method: Method::Exact,
            }));
            continue;
        }
        let entry = match find_root(&mut f, x0, x1, root) {
            Err(e) => Err(((x0, x1), Rejection::NotRefined(e))),
            Ok(r) if r.f.abs() > pole_fraction * r0.abs().min(r1.abs()) => Err((
                (x0, x1),
                Rejection::Pole {
                    x: r.x,
                    residual: r.f,
                    ends: r0.abs().min(r1.abs()),
                },
            )),
            Ok(r) => Ok(SampledRoot {
                x: r.x,
                residual: r.f,
                bracket: (x0, x1),
                iterations: r.iterations,
                error: r.bracket.1 - r.bracket.0,
                method: Method::Brent,
            }),
        };
        out.push(entry);
    }
    out
}
