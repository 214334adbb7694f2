//! Branches of steady flows followed through folds (pseudo-arclength continuation).
//!
//! # Steady flows at fixed scene: the branch in (ln w_top, m_t)
//! For a scene (φ, θ, e, e_w, vibration) the shooting of §4.3 defines the residual
//! r(w_top, m_t) = H − w'_(4.22)/w at the depth where the hold-up (4.23) reaches m_t, with the
//! slip from (4.20) ([`Model::residual_for_holdup`]). Its zero set is one curve in the
//! (ln w_top, m_t) plane: the curve m_t(w_top) of Fig. 4.8. [`trace_holdup_branch`] follows it
//! by `solve::continuation::follow_both_ways` from one flow until it leaves the box
//! of free-surface temperatures, through the folds where dm_t/dw_top = 0 (refined to the
//! corrector tolerance), and [`HoldupBranch::flows_at`] returns every steady flow at a hold-up
//! as the intersections of the traced branch with m = m_t, each refined by Brent on w_top at
//! that m_t — an independent route to the scan of [`Model::solve`], which can miss two roots
//! closer together than its scan spacing but needs no continuation.
//!
//! # The edges of the steady range in φ: the branch in (ln m, φ)
//! At a fixed free-surface temperature the bases of the prescribed-w_top procedure (§4.5) are
//! the zeros of the same residual in (ln m, φ), m the hold-up at the base: r(m, φ) with the
//! model updated to each φ (`Model::with_phi`). [`follow_phi_branch`] follows them;
//! [`existence_edge`] follows them toward smaller φ to the first fold (`solve::continuation::follow_to_first_fold`). In
//! our model the lower existence edge of the cold flows (Figs 4.6, 4.7) is such a fold: the
//! dense base and a base inside the free-surface layer (ν_top = 10⁻⁶) approach and annihilate.
//! The upper edge φ_max is not a fold: the base of the cold flow moves to infinite depth (its
//! residual tends to zero from one side along a dilute tail) as φ → φ_max, so it is an
//! asymptote of the branch (docs/parts/continuation.md).
//!
//! # What lives here and what in `solve::continuation`
//! The generic machinery is `solve`'s: the cached residual (`Probe`), the two-way trace, the
//! chunked trace to the first fold, [`FoldKind`] and the noise-fold filter, and the end type
//! ([`BranchEnd`] is `solve::continuation::BranchEnd<InclineError>`). This module keeps the
//! physics: the residuals in (ln w_top, m_t) and (ln m, φ), their settings, the map back to
//! physical coordinates (w_top = eˣ, m = eˣ), and [`BranchError`], which names the physical
//! quantities of a failure.

use std::convert::Infallible;

use solve::SolveError;
use solve::continuation::{
    Branch, ContinuationConfig, Probe, drop_noise_folds, fold_kind, follow, follow_both_ways,
    follow_to_first_fold,
};
use solve::root::{RootConfig, find_root};

use crate::scene::Target;
use crate::{InclineError, Model, Scene};

/// Why a branch could not be traced or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BranchError {
    /// The model failed (invalid scene, or the residual failed at the start).
    #[error(transparent)]
    Model(#[from] InclineError),
    /// A continuation setting or input outside its allowed range.
    #[error("continuation setting `{name}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// No steady flow to start the branch from: the prescribed-w_top procedure found no base.
    #[error("no steady flow to start the branch at w_top = {w_top}: {source}")]
    NoStart {
        /// The free-surface temperature tried.
        w_top: f64,
        /// What the procedure reported.
        #[source]
        source: InclineError,
    },
    /// The start could not be corrected onto the branch.
    #[error(
        "the start ({x_name} = {x}, {p_name} = {p}) is not on or near the branch: residual {residual} after {iterations} corrector iterations"
    )]
    StartNotOnBranch {
        /// Name of the unknown.
        x_name: &'static str,
        /// Its value at the start.
        x: f64,
        /// Name of the parameter.
        p_name: &'static str,
        /// Its value at the start.
        p: f64,
        /// Corrector iterations.
        iterations: usize,
        /// Last residual.
        residual: f64,
    },
    /// The branch left the box before what was asked for (a fold, or the other end of the box).
    #[error("the branch left the box at {x_name} = {x}, {p_name} = {p} before {wanted}")]
    LeftRange {
        /// Name of the unknown.
        x_name: &'static str,
        /// Its value on the branch outside the box.
        x: f64,
        /// Name of the parameter.
        p_name: &'static str,
        /// Its value.
        p: f64,
        /// What was being looked for.
        wanted: &'static str,
    },
    /// The corrector failed at the smallest step: the branch cannot be continued.
    #[error(
        "the corrector failed near {x_name} = {x}, {p_name} = {p} at the smallest step: residual {residual} after {iterations} iterations"
    )]
    CorrectorFailed {
        /// Name of the unknown.
        x_name: &'static str,
        /// Its value at the predicted point.
        x: f64,
        /// Name of the parameter.
        p_name: &'static str,
        /// Its value.
        p: f64,
        /// Iterations of the last attempt.
        iterations: usize,
        /// Its last residual.
        residual: f64,
    },
    /// The residual failed (integration, packing, hold-up not reached) near a point of the
    /// branch, even at the smallest step.
    #[error("the residual failed near {x_name} = {x}, {p_name} = {p}")]
    ResidualFailed {
        /// Name of the unknown.
        x_name: &'static str,
        /// Its value.
        x: f64,
        /// Name of the parameter.
        p_name: &'static str,
        /// Its value.
        p: f64,
        /// The last model error met there, if the residual returned one (None: non-finite).
        #[source]
        source: Option<InclineError>,
    },
    /// The point budget ran out.
    #[error("the branch reached its bound of {points} points before {wanted}")]
    MaxPoints {
        /// Points traced.
        points: usize,
        /// What was being looked for.
        wanted: &'static str,
    },
    /// The branch closed on itself before what was asked for.
    #[error("the branch is a closed curve without {wanted}")]
    Closed {
        /// What was being looked for.
        wanted: &'static str,
    },
    /// A crossing of the branch with m = m_t could not be refined at that m_t.
    #[error("the crossing of m_t = {m_t} between w_top = {w_a} and {w_b} could not be refined: {source}")]
    Crossing {
        /// The hold-up.
        m_t: f64,
        /// One end of the bracket in w_top.
        w_a: f64,
        /// The other end.
        w_b: f64,
        /// The root finder's error.
        #[source]
        source: Box<SolveError<InclineError>>,
    },
}

impl From<SolveError<Infallible>> for BranchError {
    fn from(e: SolveError<Infallible>) -> Self {
        match e {
            SolveError::InvalidConfig { name, value, range } => {
                BranchError::OutOfRange { name, value, range }
            }
            other => BranchError::Model(InclineError::SolverConfig(other)),
        }
    }
}

/// Whether the parameter (m_t or φ) has a minimum or a maximum along the branch at a fold.
pub use solve::continuation::FoldKind;

/// How one end of a traced branch ended, in physical coordinates (x: w_top or the hold-up m;
/// p: m_t or φ in degrees), carrying the model error of a failed residual: the generic
/// [`solve::continuation::BranchEnd`] mapped from the continuation coordinates (ln w_top or
/// ln m). `FoldReached` ends a branch stopped at its first fold
/// ([`PhiBranchConfig::stop_at_first_fold`]).
pub type BranchEnd = solve::continuation::BranchEnd<InclineError>;

/// The typed error of an end that is not a wanted one, naming the physical quantities.
pub(crate) fn end_error(
    end: BranchEnd,
    names: (&'static str, &'static str),
    points: usize,
    wanted: &'static str,
) -> BranchError {
    let (x_name, p_name) = names;
    match end {
        BranchEnd::LeftBox { x, p } => BranchError::LeftRange {
            x_name,
            x,
            p_name,
            p,
            wanted,
        },
        BranchEnd::CorrectorFailed {
            x,
            p,
            iterations,
            residual,
        } => BranchError::CorrectorFailed {
            x_name,
            x,
            p_name,
            p,
            iterations,
            residual,
        },
        BranchEnd::ResidualFailed { x, p, error } => BranchError::ResidualFailed {
            x_name,
            x,
            p_name,
            p,
            source: error,
        },
        BranchEnd::MaxPoints | BranchEnd::FoldReached => BranchError::MaxPoints { points, wanted },
        BranchEnd::Closed => BranchError::Closed { wanted },
    }
}

/// The typed error of a continuation that could not start at `start` (physical coordinates).
fn start_error(
    e: SolveError<InclineError>,
    start: (f64, f64),
    names: (&'static str, &'static str),
) -> BranchError {
    let (x, p) = start;
    let (x_name, p_name) = names;
    match e {
        SolveError::System(inner) => BranchError::Model(inner),
        SolveError::InvalidConfig { name, value, range } => BranchError::OutOfRange { name, value, range },
        SolveError::NotConverged { iterations, residual } => BranchError::StartNotOnBranch {
            x_name,
            x,
            p_name,
            p,
            iterations,
            residual,
        },
        _ => BranchError::StartNotOnBranch {
            x_name,
            x,
            p_name,
            p,
            iterations: 0,
            residual: f64::NAN,
        },
    }
}

/// The residual at a branch point from the probe's cache (every branch point was evaluated
/// by the corrector, so this is a lookup; NaN only if it somehow was not and now fails).
fn point_residual<F: FnMut(f64, f64) -> Result<f64, InclineError>>(
    probe: &mut Probe<F, InclineError>,
    x: f64,
    p: f64,
) -> f64 {
    probe.eval(x, p).unwrap_or(f64::NAN)
}

/// The kind of a fold from the branch points around it; a fold always lies between points
/// of different parameter, so the fallback (the old rule's) is never taken in practice.
fn kind_of(points: &[(f64, f64)], fold: (f64, f64)) -> FoldKind {
    fold_kind(points, fold).unwrap_or(FoldKind::Maximum)
}

/// A point of the branch of steady flows in (w_top, m_t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// Free-surface temperature.
    pub w_top: f64,
    /// Hold-up (4.23).
    pub m_t: f64,
    /// The shooting residual H − w'_(4.22)/w there (zero to the corrector tolerance).
    pub residual: f64,
}

/// A fold of the branch of steady flows: a turning point of m_t(w_top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fold {
    /// Free-surface temperature at the fold.
    pub w_top: f64,
    /// The hold-up at the fold: the bound of a range of m_t with one more pair of flows.
    pub m_t: f64,
    /// Minimum or maximum of m_t along the branch.
    pub kind: FoldKind,
}

/// Settings of [`trace_holdup_branch`]. The continuation runs in x = ln w_top, p = m_t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupBranchConfig {
    /// Steps, corrector and point budget of `follow` (its box and direction are set from the
    /// fields below; both directions are followed).
    pub continuation: ContinuationConfig,
    /// Box in w_top, 0 < lo < hi < ∞: the branch is traced until it leaves it at both ends.
    pub w_range: (f64, f64),
    /// Box in m_t, 0 ≤ lo < hi.
    pub m_range: (f64, f64),
    /// Free-surface temperature of the first flow (inside `w_range`): the shallowest base of
    /// the prescribed-w_top procedure there with m_t in `m_range`.
    pub w_start: f64,
    /// Folds whose excursion in m_t to the neighbouring fold or branch end is at most
    /// `fold_tol·max(1, |m_t|)` are dropped as integration noise (on the plateau
    /// w_top < 1e-5 of Fig. 4.8 m_t(w_top) wiggles by ~4e-6 at the ODE rtol 1e-9; physical
    /// folds there have excursions ~1). ≥ 0.
    pub fold_tol: f64,
}

/// Continuation settings for the shooting residual: arclength steps 0.05 / 1e-6 / 1 in
/// (ln w_top, m_t) units, at most 2 000 points, secant corrector to 1e-8·max(1, |x|, |p|) in at
/// most 30 iterations (the residual is computed to the ODE rtol 1e-9, so a tighter corrector
/// would chase integration noise; the folds' m_t moved by < 1e-11 between 1e-7 and 1e-9),
/// central differences with h = 1e-5·max(1, |x|). The largest step 1 keeps the ~16 units of
/// arclength of Fig. 4.8's branch to ~60–90 points (tangents turn ≤ 30° per step).
fn branch_continuation() -> ContinuationConfig {
    ContinuationConfig {
        ds: 0.05,
        ds_min: 1e-6,
        ds_max: 1.0,
        max_points: 2000,
        corrector: RootConfig {
            x_tol: 1e-8,
            f_tol: 0.0,
            max_iterations: 30,
        },
        fd_step: 1e-5,
        ..ContinuationConfig::default()
    }
}

impl HoldupBranchConfig {
    /// The model's w_top scan range (`solver.scan.w_top_min`, `solver.scan.w_top_max`, as
    /// [`Model::solve`] scans), m_t in [0, `flow.m_max`], the start at the scene's prescribed
    /// w_top or else the geometric middle of the range, fold_tol 1e-5, and the continuation
    /// settings: arclength steps (first, smallest, largest) 0.05 / 1e-6 / 1 in (ln w_top, m_t)
    /// units, at most 2 000 points, a secant corrector to 1e-8·max(1, |x|, |p|) in at most 30
    /// iterations, central differences with h = 1e-5·max(1, |x|).
    pub fn for_model(model: &Model) -> Self {
        let (a, b) = model.solver_record().w_range;
        let w_start = match model.target() {
            Target::TopTemperature { w_top, .. } if w_top >= a && w_top <= b => w_top,
            _ => (a * b).sqrt(),
        };
        HoldupBranchConfig {
            continuation: branch_continuation(),
            w_range: (a, b),
            m_range: (0.0, model.scene().flow.m_max),
            w_start,
            fold_tol: 1e-5,
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`BranchError::OutOfRange`].
    pub fn validate(&self) -> Result<(), BranchError> {
        let (a, b) = self.w_range;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && a < b) {
            return Err(BranchError::OutOfRange {
                name: "w_range",
                value: a,
                range: "0 < lo < hi < inf",
            });
        }
        let (c, d) = self.m_range;
        if !(c.is_finite() && d.is_finite() && c >= 0.0 && c < d) {
            return Err(BranchError::OutOfRange {
                name: "m_range",
                value: c,
                range: "0 <= lo < hi < inf",
            });
        }
        if !(self.w_start >= a && self.w_start <= b) {
            return Err(BranchError::OutOfRange {
                name: "w_start",
                value: self.w_start,
                range: "inside w_range",
            });
        }
        if !(self.fold_tol.is_finite() && self.fold_tol >= 0.0) {
            return Err(BranchError::OutOfRange {
                name: "fold_tol",
                value: self.fold_tol,
                range: "finite, >= 0",
            });
        }
        self.continuation.validate()?;
        Ok(())
    }
}

/// The branch of steady flows of one scene in (w_top, m_t).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldupBranch {
    /// The points, in order along the branch, oriented so that the first has the smaller w_top.
    pub points: Vec<BranchPoint>,
    /// The folds, in the same order (noise folds dropped: [`HoldupBranchConfig::fold_tol`]).
    pub folds: Vec<Fold>,
    /// How the branch ended before its first point and after its last.
    pub ends: [BranchEnd; 2],
    /// Evaluations of the residual (shots), the start search excluded.
    pub evaluations: usize,
    /// The settings used.
    pub config: HoldupBranchConfig,
}

/// A steady flow found on a traced branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchFlow {
    /// Free-surface temperature.
    pub w_top: f64,
    /// The hold-up asked for.
    pub m_t: f64,
    /// The residual H − w'_(4.22)/w at the root.
    pub residual: f64,
    /// Brent iterations at that m_t.
    pub iterations: usize,
    /// The bracket in w_top from the two branch points either side of m = m_t.
    pub bracket: (f64, f64),
}

const HOLDUP_NAMES: (&str, &str) = ("w_top", "m_t");

fn holdup_phys(x: f64, p: f64) -> (f64, f64) {
    (x.exp(), p)
}

/// The shooting residual r(w_top, m_t) of §4.3 in the continuation coordinates (ln w_top, m_t).
fn holdup_residual(model: &Model) -> impl FnMut(f64, f64) -> Result<f64, InclineError> + '_ {
    move |x, m| model.residual_for_holdup(x.exp(), m).map(|(_, b)| b.residual)
}

/// The branch of steady flows of `model`'s scene through the flow at `cfg.w_start`, followed in
/// both directions by pseudo-arclength continuation in (ln w_top, m_t) until it leaves the box
/// (or a corrector fails: see [`HoldupBranch::ends`]). The residual is the shooting residual
/// r = H − w'_(4.22)/w at the depth where (4.23) gives m_t, slip from (4.20).
///
/// # Errors
/// [`BranchError::OutOfRange`] for bad settings; [`BranchError::NoStart`] when the
/// prescribed-w_top procedure finds no base at `w_start` with m_t in the box;
/// [`BranchError::StartNotOnBranch`] / [`BranchError::Model`] when the start cannot be
/// corrected or its residual fails.
pub fn trace_holdup_branch(model: &Model, cfg: &HoldupBranchConfig) -> Result<HoldupBranch, BranchError> {
    cfg.validate()?;
    let mut scene = model.scene().clone();
    scene.flow.m_t = None;
    scene.flow.w_top = Some(cfg.w_start);
    scene.flow.m_max = cfg.m_range.1;
    let no_start = |source| BranchError::NoStart {
        w_top: cfg.w_start,
        source,
    };
    let flows = Model::new(&scene)?.solve().map_err(no_start)?;
    let m0 = flows
        .solutions
        .iter()
        .map(|s| s.scalars.m_t)
        .find(|m| *m >= cfg.m_range.0 && *m <= cfg.m_range.1)
        .ok_or(no_start(InclineError::NoBase {
            w_top: cfg.w_start,
            mass: f64::NAN,
            m_max: cfg.m_range.1,
            depth: f64::NAN,
        }))?;
    follow_holdup_branch(model, (cfg.w_start, m0), cfg)
}

/// As [`trace_holdup_branch`], from a given start (w_top, m_t) on or near the branch.
///
/// # Errors
/// As [`trace_holdup_branch`], without `NoStart`.
pub fn follow_holdup_branch(
    model: &Model,
    start: (f64, f64),
    cfg: &HoldupBranchConfig,
) -> Result<HoldupBranch, BranchError> {
    cfg.validate()?;
    if !(start.0 > 0.0 && start.0.is_finite()) {
        return Err(BranchError::OutOfRange {
            name: "start.w_top",
            value: start.0,
            range: "(0, inf)",
        });
    }
    let mut c = cfg.continuation;
    c.x_range = (cfg.w_range.0.ln(), cfg.w_range.1.ln());
    c.p_range = cfg.m_range;
    // Backward (toward smaller m_t first) then forward, whatever the configured direction.
    c.direction = 1.0;
    let z0 = (start.0.ln(), start.1);
    let mut probe = Probe::new(holdup_residual(model));
    let mut b = follow_both_ways(|x, p| probe.eval(x, p), z0, &c)
        .map_err(|e| start_error(e, holdup_phys(z0.0, z0.1), HOLDUP_NAMES))?;
    // Orient the branch toward increasing w_top.
    if b.points.len() >= 2 && b.points[0].0 > b.points[b.points.len() - 1].0 {
        b.reverse();
    }
    if let (Some(first), Some(last)) = (b.points.first(), b.points.last()) {
        drop_noise_folds(&mut b.folds, (first.1, last.1), cfg.fold_tol)?;
    }
    let points = b
        .points
        .iter()
        .map(|&(x, p)| BranchPoint {
            w_top: x.exp(),
            m_t: p,
            residual: point_residual(&mut probe, x, p),
        })
        .collect();
    let folds = b
        .folds
        .iter()
        .map(|&f| Fold {
            w_top: f.0.exp(),
            m_t: f.1,
            kind: kind_of(&b.points, f),
        })
        .collect();
    let [back, fwd] = b.ends;
    Ok(HoldupBranch {
        points,
        folds,
        ends: [back.map_coords(holdup_phys), fwd.map_coords(holdup_phys)],
        evaluations: probe.len(),
        config: *cfg,
    })
}

impl HoldupBranch {
    /// Ok when both ends of the branch left the box (so it holds every flow in the box).
    ///
    /// # Errors
    /// The typed error of the first end that did not leave the box
    /// ([`BranchError::CorrectorFailed`], [`BranchError::ResidualFailed`],
    /// [`BranchError::MaxPoints`], [`BranchError::Closed`]).
    pub fn complete(&self) -> Result<(), BranchError> {
        for end in &self.ends {
            if !matches!(end, BranchEnd::LeftBox { .. }) {
                return Err(end_error(
                    end.clone(),
                    HOLDUP_NAMES,
                    self.points.len(),
                    "leaving the w_top range at both ends",
                ));
            }
        }
        Ok(())
    }

    /// Every steady flow at hold-up `m_t`: the crossings of the branch with m = m_t, each
    /// refined by Brent on w_top with the residual of [`Model::residual_for_holdup`] at that
    /// m_t (the model's root settings), in order along the branch.
    ///
    /// # Errors
    /// [`BranchError::OutOfRange`] for a non-finite or non-positive m_t; the error of
    /// [`HoldupBranch::complete`] when the branch is not complete; [`BranchError::Crossing`]
    /// when a crossing does not bracket a root at m_t.
    pub fn flows_at(&self, model: &Model, m_t: f64) -> Result<Vec<BranchFlow>, BranchError> {
        if !(m_t.is_finite() && m_t > 0.0) {
            return Err(BranchError::OutOfRange {
                name: "m_t",
                value: m_t,
                range: "(0, inf)",
            });
        }
        self.complete()?;
        let root_cfg = model.solver_record().root;
        let mut out = Vec::new();
        for (i, pair) in self.points.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let (da, db) = (a.m_t - m_t, b.m_t - m_t);
            // An exact hit at a point is found once, from the segment that starts there (or
            // the last point).
            let hit_end = i + 2 == self.points.len() && db == 0.0;
            if !(da == 0.0 || ((da < 0.0) != (db < 0.0) && db != 0.0) || hit_end) {
                continue;
            }
            let (lo, hi) = (a.w_top.min(b.w_top), a.w_top.max(b.w_top));
            let exact = if da == 0.0 {
                Some(a.w_top)
            } else if hit_end {
                Some(b.w_top)
            } else {
                None
            };
            let root = match exact {
                Some(w) => {
                    let r = model.residual_for_holdup(w, m_t)?.1.residual;
                    (w, r, 0)
                }
                None => {
                    let r = find_root(
                        |w| model.residual_for_holdup(w, m_t).map(|(_, s)| s.residual),
                        lo,
                        hi,
                        &root_cfg,
                    )
                    .map_err(|e| BranchError::Crossing {
                        m_t,
                        w_a: a.w_top,
                        w_b: b.w_top,
                        source: Box::new(e),
                    })?;
                    (r.x, r.f, r.iterations)
                }
            };
            out.push(BranchFlow {
                w_top: root.0,
                m_t,
                residual: root.1,
                iterations: root.2,
                bracket: (lo, hi),
            });
        }
        Ok(out)
    }
}

/// The branch of `model`'s scene over the model's w_top range ([`HoldupBranchConfig::for_model`])
/// and every steady flow on it at the model's prescribed hold-up.
///
/// # Errors
/// [`BranchError::OutOfRange`] when the model prescribes w_top instead of m_t; the errors of
/// [`trace_holdup_branch`] and [`HoldupBranch::flows_at`].
pub fn flows_at_holdup(model: &Model) -> Result<(HoldupBranch, Vec<BranchFlow>), BranchError> {
    let m_t = match model.target() {
        Target::Holdup(m_t) => m_t,
        Target::TopTemperature { w_top, .. } => {
            return Err(BranchError::OutOfRange {
                name: "flow.w_top",
                value: w_top,
                range: "unset: the flows at a hold-up need a prescribed flow.m_t",
            });
        }
    };
    let branch = trace_holdup_branch(model, &HoldupBranchConfig::for_model(model))?;
    let flows = branch.flows_at(model, m_t)?;
    Ok((branch, flows))
}

/// A point of the branch of bases at fixed w_top in (m, φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiPoint {
    /// Hold-up at the base.
    pub m: f64,
    /// Inclination (degrees).
    pub phi_deg: f64,
    /// The shooting residual there.
    pub residual: f64,
}

/// A fold of the branch of bases in φ: an edge of the range of φ with a base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiFold {
    /// Inclination at the fold (degrees).
    pub phi_deg: f64,
    /// Hold-up of the base at the fold (where the two bases merge).
    pub m: f64,
    /// Minimum or maximum of φ along the branch.
    pub kind: FoldKind,
}

/// Settings of [`follow_phi_branch`]. The continuation runs in x = ln m, p = φ (degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiBranchConfig {
    /// Steps, corrector, point budget and the direction of travel in φ (its box is set from
    /// the fields below).
    pub continuation: ContinuationConfig,
    /// Box in the hold-up m, 0 < lo < hi.
    pub m_range: (f64, f64),
    /// Box in φ (degrees), inside [0, 45].
    pub phi_range_deg: (f64, f64),
    /// Stop after the first fold (the continuation is run in chunks of `chunk_points`).
    pub stop_at_first_fold: bool,
    /// Points per chunk when stopping at the first fold, ≥ 2.
    pub chunk_points: usize,
}

impl Default for PhiBranchConfig {
    /// The continuation settings of the hold-up branch with a first step of 1 (the largest;
    /// the corrector halves it where needed), toward smaller φ, at most 400 points, m in
    /// [1e-9, 100], φ in [0.01°, 45°], stopping at the first fold, chunks of 4 points (the
    /// cold-flow edges of Figs 4.6, 4.7 are reached in 4–7 points; 12–20 ms each).
    fn default() -> Self {
        PhiBranchConfig {
            continuation: ContinuationConfig {
                ds: 1.0,
                direction: -1.0,
                max_points: 400,
                ..branch_continuation()
            },
            m_range: (1e-9, 100.0),
            phi_range_deg: (0.01, crate::scene::MAX_PHI_DEG),
            stop_at_first_fold: true,
            chunk_points: 4,
        }
    }
}

impl PhiBranchConfig {
    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`BranchError::OutOfRange`].
    pub fn validate(&self) -> Result<(), BranchError> {
        let (a, b) = self.m_range;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && a < b) {
            return Err(BranchError::OutOfRange {
                name: "m_range",
                value: a,
                range: "0 < lo < hi < inf",
            });
        }
        let (c, d) = self.phi_range_deg;
        if !(c >= 0.0 && d <= crate::scene::MAX_PHI_DEG && c < d) {
            return Err(BranchError::OutOfRange {
                name: "phi_range_deg",
                value: c,
                range: "0 <= lo < hi <= 45",
            });
        }
        if self.chunk_points < 2 {
            return Err(BranchError::OutOfRange {
                name: "chunk_points",
                value: self.chunk_points as f64,
                range: ">= 2",
            });
        }
        self.continuation.validate()?;
        Ok(())
    }
}

/// The branch of bases at fixed w_top in (m, φ).
#[derive(Debug, Clone, PartialEq)]
pub struct PhiBranch {
    /// The free-surface temperature.
    pub w_top: f64,
    /// Points in order of travel.
    pub points: Vec<PhiPoint>,
    /// Folds in order of travel.
    pub folds: Vec<PhiFold>,
    /// How the branch ended.
    pub end: BranchEnd,
    /// Evaluations of the residual.
    pub evaluations: usize,
}

const PHI_NAMES: (&str, &str) = ("m", "phi_deg");

fn phi_phys(x: f64, p: f64) -> (f64, f64) {
    (x.exp(), p)
}

/// Follows the bases of the prescribed-w_top procedure (§4.5) of `scene` at free-surface
/// temperature `w_top` in (ln m, φ) from `start` = (m, φ in degrees), in the direction
/// `cfg.continuation.direction` in φ: the zeros of r(m, φ) = H − w'_(4.22)/w at the depth
/// where (4.23) gives m, with the model updated to each φ (`Model::with_phi`; its prescribed
/// m_t or w_top is not used).
///
/// # Errors
/// [`BranchError::OutOfRange`] for bad settings or w_top; [`BranchError::Model`] for an
/// invalid scene or a residual failing at the start; [`BranchError::StartNotOnBranch`].
pub fn follow_phi_branch(
    scene: &Scene,
    w_top: f64,
    start: (f64, f64),
    cfg: &PhiBranchConfig,
) -> Result<PhiBranch, BranchError> {
    cfg.validate()?;
    if !(w_top.is_finite() && w_top > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "w_top",
            value: w_top,
            range: "(0, inf)",
        });
    }
    if !(start.0.is_finite() && start.0 > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "start.m",
            value: start.0,
            range: "(0, inf)",
        });
    }
    // One model; each φ is a cheap update (`Model::with_phi`), not a rebuild.
    let base = Model::new(scene)?;
    let residual = move |x: f64, phi: f64| -> Result<f64, InclineError> {
        let model = base.with_phi(phi)?;
        model.residual_for_holdup(w_top, x.exp()).map(|(_, b)| b.residual)
    };
    let mut probe = Probe::new(residual);
    let mut c = cfg.continuation;
    c.x_range = (cfg.m_range.0.ln(), cfg.m_range.1.ln());
    c.p_range = cfg.phi_range_deg;
    let z0 = (start.0.ln(), start.1);
    let r = |x, p| probe.eval(x, p);
    let traced: Result<Branch<InclineError>, _> = if cfg.stop_at_first_fold {
        follow_to_first_fold(r, z0, &c, cfg.chunk_points)
    } else {
        follow(r, z0, &c)
    };
    let b = traced.map_err(|e| start_error(e, phi_phys(z0.0, z0.1), PHI_NAMES))?;
    let points = b
        .points
        .iter()
        .map(|&(x, p)| PhiPoint {
            m: x.exp(),
            phi_deg: p,
            residual: point_residual(&mut probe, x, p),
        })
        .collect();
    let folds = b
        .folds
        .iter()
        .map(|&f| PhiFold {
            phi_deg: f.1,
            m: f.0.exp(),
            kind: kind_of(&b.points, f),
        })
        .collect();
    Ok(PhiBranch {
        w_top,
        points,
        folds,
        end: b.end.map_coords(phi_phys),
        evaluations: probe.len(),
    })
}

/// The edge of the range of φ with a base at free-surface temperature `w_top`: the first fold
/// of the branch of bases followed from `start` = (m, φ in degrees) in the direction
/// `cfg.continuation.direction` in φ (toward smaller φ by default). For the cold flows of
/// Figs 4.6, 4.7 this is φ_exist, where the dense base and a base inside the free-surface
/// layer merge.
///
/// # Errors
/// As [`follow_phi_branch`]; and when the branch ends without a fold, the typed error of its
/// end: [`BranchError::LeftRange`], [`BranchError::CorrectorFailed`],
/// [`BranchError::ResidualFailed`], [`BranchError::MaxPoints`].
pub fn existence_edge(
    scene: &Scene,
    w_top: f64,
    start: (f64, f64),
    cfg: &PhiBranchConfig,
) -> Result<(PhiFold, PhiBranch), BranchError> {
    let cfg = PhiBranchConfig {
        stop_at_first_fold: true,
        ..*cfg
    };
    let b = follow_phi_branch(scene, w_top, start, &cfg)?;
    match b.folds.first() {
        Some(f) => Ok((*f, b)),
        None => Err(end_error(
            b.end.clone(),
            PHI_NAMES,
            b.points.len(),
            "a fold in phi",
        )),
    }
}

/// A point of the branch of steady flows at a fixed hold-up in (w_top, φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupPhiPoint {
    /// Free-surface temperature.
    pub w_top: f64,
    /// Inclination (degrees).
    pub phi_deg: f64,
    /// The shooting residual H − w'_(4.22)/w there (zero to the corrector tolerance).
    pub residual: f64,
}

/// A fold of the branch at a fixed hold-up in (w_top, φ): an end of the steady range in φ,
/// where two flows of the same hold-up merge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupPhiFold {
    /// Free-surface temperature at the fold.
    pub w_top: f64,
    /// Inclination at the fold (degrees).
    pub phi_deg: f64,
    /// Minimum or maximum of φ along the branch.
    pub kind: FoldKind,
}

/// Settings of [`trace_holdup_phi_branch`] and [`holdup_phi_edge`]. The continuation runs in
/// x = ln w_top, p = φ (degrees) at a fixed hold-up m_t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupPhiBranchConfig {
    /// Steps, corrector, point budget and the direction of travel in φ (its box is set from
    /// the fields below).
    pub continuation: ContinuationConfig,
    /// Box in w_top, 0 < lo < hi < ∞.
    pub w_range: (f64, f64),
    /// Box in φ (degrees), inside [0, 45].
    pub phi_range_deg: (f64, f64),
    /// Points per chunk of [`holdup_phi_edge`] (which stops after the first fold), ≥ 2.
    pub chunk_points: usize,
    /// Folds whose excursion in φ to the neighbouring fold or branch end is at most
    /// `fold_tol·max(1, φ)` are dropped as integration noise ([`HoldupBranchConfig::fold_tol`]),
    /// ≥ 0.
    pub fold_tol: f64,
}

impl HoldupPhiBranchConfig {
    /// The model's w_top scan range (as [`Model::solve`] scans, so that the branch and the
    /// solve see the same flows), φ in [0.01°, 45°], chunks of 4 points, fold_tol 1e-5 and the
    /// continuation settings of [`HoldupBranchConfig::for_model`] with a first step of 0.2
    /// (the corrector halves it where needed), toward larger φ.
    pub fn for_model(model: &Model) -> Self {
        HoldupPhiBranchConfig {
            continuation: Self::default_continuation(),
            w_range: model.solver_record().w_range,
            phi_range_deg: (0.01, crate::scene::MAX_PHI_DEG),
            chunk_points: 4,
            fold_tol: 1e-5,
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`BranchError::OutOfRange`].
    pub fn validate(&self) -> Result<(), BranchError> {
        let (a, b) = self.w_range;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && a < b) {
            return Err(BranchError::OutOfRange {
                name: "w_range",
                value: a,
                range: "0 < lo < hi < inf",
            });
        }
        let (c, d) = self.phi_range_deg;
        if !(c >= 0.0 && d <= crate::scene::MAX_PHI_DEG && c < d) {
            return Err(BranchError::OutOfRange {
                name: "phi_range_deg",
                value: c,
                range: "0 <= lo < hi <= 45",
            });
        }
        if self.chunk_points < 2 {
            return Err(BranchError::OutOfRange {
                name: "chunk_points",
                value: self.chunk_points as f64,
                range: ">= 2",
            });
        }
        if !(self.fold_tol.is_finite() && self.fold_tol >= 0.0) {
            return Err(BranchError::OutOfRange {
                name: "fold_tol",
                value: self.fold_tol,
                range: "finite, >= 0",
            });
        }
        self.continuation.validate()?;
        Ok(())
    }

    /// The continuation settings of [`HoldupPhiBranchConfig::for_model`].
    pub fn default_continuation() -> ContinuationConfig {
        ContinuationConfig {
            ds: 0.2,
            direction: 1.0,
            ..branch_continuation()
        }
    }

    /// The continuation settings with the box of these settings.
    fn boxed(&self) -> ContinuationConfig {
        let mut c = self.continuation;
        c.x_range = (self.w_range.0.ln(), self.w_range.1.ln());
        c.p_range = self.phi_range_deg;
        c
    }
}

/// The branch of steady flows at a fixed hold-up in (w_top, φ).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldupPhiBranch {
    /// The hold-up.
    pub m_t: f64,
    /// The points in order of travel in the configured direction.
    pub points: Vec<HoldupPhiPoint>,
    /// The folds, in the same order (noise folds dropped: [`HoldupPhiBranchConfig::fold_tol`]).
    pub folds: Vec<HoldupPhiFold>,
    /// How the branch ended before its first point and after its last.
    pub ends: [BranchEnd; 2],
    /// Evaluations of the residual (shots).
    pub evaluations: usize,
    /// The settings used.
    pub config: HoldupPhiBranchConfig,
}

/// One side of the branch at a fixed hold-up followed from a flow to its first fold
/// ([`holdup_phi_edge`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldupPhiEdge {
    /// The first fold, if the branch reached one.
    pub fold: Option<HoldupPhiFold>,
    /// The points in order of travel (the corrected start first).
    pub points: Vec<HoldupPhiPoint>,
    /// How the branch ended ([`BranchEnd::FoldReached`] with a fold).
    pub end: BranchEnd,
    /// Evaluations of the residual (shots).
    pub evaluations: usize,
}

const HOLDUP_PHI_NAMES: (&str, &str) = ("w_top", "phi_deg");

/// The shooting residual at a fixed hold-up in the continuation coordinates (ln w_top, φ), on
/// one model updated to each φ (`Model::with_phi`, a cheap update).
fn holdup_phi_residual(model: &Model, m_t: f64) -> impl FnMut(f64, f64) -> Result<f64, InclineError> + '_ {
    move |x, phi| {
        model
            .with_phi(phi)?
            .residual_for_holdup(x.exp(), m_t)
            .map(|(_, b)| b.residual)
    }
}

fn check_holdup_phi_start(m_t: f64, start: (f64, f64)) -> Result<(), BranchError> {
    if !(m_t.is_finite() && m_t > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "m_t",
            value: m_t,
            range: "(0, inf)",
        });
    }
    if !(start.0.is_finite() && start.0 > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "start.w_top",
            value: start.0,
            range: "(0, inf)",
        });
    }
    Ok(())
}

/// The branch of steady flows of `model`'s scene at hold-up `m_t` (4.23) in (w_top, φ): the
/// zeros of r(w_top, φ) = H − w'_(4.22)/w at the depth where (4.23) gives m_t, with the model
/// updated to each φ, followed both ways from `start` = (w_top, φ in degrees) by
/// pseudo-arclength continuation in (ln w_top, φ) through its folds (the ends of the steady
/// range at that hold-up) until it leaves the box or a corrector fails ([`HoldupPhiBranch::ends`]).
///
/// # Errors
/// [`BranchError::OutOfRange`] for bad settings, m_t or start; [`BranchError::Model`] /
/// [`BranchError::StartNotOnBranch`] when the start's residual fails or it cannot be
/// corrected onto the branch.
pub fn trace_holdup_phi_branch(
    model: &Model,
    m_t: f64,
    start: (f64, f64),
    cfg: &HoldupPhiBranchConfig,
) -> Result<HoldupPhiBranch, BranchError> {
    cfg.validate()?;
    check_holdup_phi_start(m_t, start)?;
    let c = cfg.boxed();
    let z0 = (start.0.ln(), start.1);
    let mut probe = Probe::new(holdup_phi_residual(model, m_t));
    let mut b = follow_both_ways(|x, p| probe.eval(x, p), z0, &c)
        .map_err(|e| start_error(e, phi_phys(z0.0, z0.1), HOLDUP_PHI_NAMES))?;
    if let (Some(first), Some(last)) = (b.points.first(), b.points.last()) {
        drop_noise_folds(&mut b.folds, (first.1, last.1), cfg.fold_tol)?;
    }
    let points = b
        .points
        .iter()
        .map(|&(x, p)| HoldupPhiPoint {
            w_top: x.exp(),
            phi_deg: p,
            residual: point_residual(&mut probe, x, p),
        })
        .collect();
    let folds = b
        .folds
        .iter()
        .map(|&f| HoldupPhiFold {
            w_top: f.0.exp(),
            phi_deg: f.1,
            kind: kind_of(&b.points, f),
        })
        .collect();
    let [back, fwd] = b.ends;
    Ok(HoldupPhiBranch {
        m_t,
        points,
        folds,
        ends: [back.map_coords(phi_phys), fwd.map_coords(phi_phys)],
        evaluations: probe.len(),
        config: *cfg,
    })
}

/// The branch at hold-up `m_t` followed from the flow `start` = (w_top, φ in degrees) in the
/// direction `direction` in φ (its sign) to its first fold, in chunks of
/// [`HoldupPhiBranchConfig::chunk_points`] (`solve::continuation::follow_to_first_fold`):
/// the end of the steady range on that side when it is a fold, located to the corrector
/// tolerance `x_tol·max(1, |ln w_top|, φ)`; otherwise how the branch ended (left the box in
/// w_top, e.g. w_top → 0; a residual that failed, e.g. a packed base).
///
/// # Errors
/// As [`trace_holdup_phi_branch`]; [`BranchError::OutOfRange`] for a `direction` that is zero
/// or not finite.
pub fn holdup_phi_edge(
    model: &Model,
    m_t: f64,
    start: (f64, f64),
    direction: f64,
    cfg: &HoldupPhiBranchConfig,
) -> Result<HoldupPhiEdge, BranchError> {
    cfg.validate()?;
    check_holdup_phi_start(m_t, start)?;
    if !(direction.is_finite() && direction != 0.0) {
        return Err(BranchError::OutOfRange {
            name: "direction",
            value: direction,
            range: "finite, != 0",
        });
    }
    let mut c = cfg.boxed();
    c.direction = direction.signum();
    let z0 = (start.0.ln(), start.1);
    let mut probe = Probe::new(holdup_phi_residual(model, m_t));
    let b = follow_to_first_fold(|x, p| probe.eval(x, p), z0, &c, cfg.chunk_points)
        .map_err(|e| start_error(e, phi_phys(z0.0, z0.1), HOLDUP_PHI_NAMES))?;
    let fold = b.folds.first().map(|&f| HoldupPhiFold {
        w_top: f.0.exp(),
        phi_deg: f.1,
        kind: kind_of(&b.points, f),
    });
    let points = b
        .points
        .iter()
        .map(|&(x, p)| HoldupPhiPoint {
            w_top: x.exp(),
            phi_deg: p,
            residual: point_residual(&mut probe, x, p),
        })
        .collect();
    Ok(HoldupPhiEdge {
        fold,
        points,
        end: b.end.map_coords(phi_phys),
        evaluations: probe.len(),
    })
}

/// The branch of bases of the prescribed-w_top procedure (§4.5) of `scene` at free-surface
/// temperature `w_top` in (m, φ), followed both ways from `start` = (m, φ in degrees) through
/// its folds ([`follow_phi_branch`] one way; `cfg.stop_at_first_fold` and `chunk_points` are
/// not used here), in order of travel in `cfg.continuation.direction`.
///
/// # Errors
/// As [`follow_phi_branch`].
pub fn trace_phi_branch(
    scene: &Scene,
    w_top: f64,
    start: (f64, f64),
    cfg: &PhiBranchConfig,
) -> Result<(PhiBranch, [BranchEnd; 2]), BranchError> {
    cfg.validate()?;
    if !(w_top.is_finite() && w_top > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "w_top",
            value: w_top,
            range: "(0, inf)",
        });
    }
    if !(start.0.is_finite() && start.0 > 0.0) {
        return Err(BranchError::OutOfRange {
            name: "start.m",
            value: start.0,
            range: "(0, inf)",
        });
    }
    let base = Model::new(scene)?;
    let residual = move |x: f64, phi: f64| -> Result<f64, InclineError> {
        base.with_phi(phi)?
            .residual_for_holdup(w_top, x.exp())
            .map(|(_, b)| b.residual)
    };
    let mut probe = Probe::new(residual);
    let mut c = cfg.continuation;
    c.x_range = (cfg.m_range.0.ln(), cfg.m_range.1.ln());
    c.p_range = cfg.phi_range_deg;
    let z0 = (start.0.ln(), start.1);
    let b = follow_both_ways(|x, p| probe.eval(x, p), z0, &c)
        .map_err(|e| start_error(e, phi_phys(z0.0, z0.1), PHI_NAMES))?;
    let points = b
        .points
        .iter()
        .map(|&(x, p)| PhiPoint {
            m: x.exp(),
            phi_deg: p,
            residual: point_residual(&mut probe, x, p),
        })
        .collect();
    let folds = b
        .folds
        .iter()
        .map(|&f| PhiFold {
            phi_deg: f.1,
            m: f.0.exp(),
            kind: kind_of(&b.points, f),
        })
        .collect();
    let [back, fwd] = b.ends;
    let ends = [back.map_coords(phi_phys), fwd.map_coords(phi_phys)];
    Ok((
        PhiBranch {
            w_top,
            points,
            folds,
            end: ends[1].clone(),
            evaluations: probe.len(),
        },
        ends,
    ))
}
