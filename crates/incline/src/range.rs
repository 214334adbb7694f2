//! The steady range in φ: where along the inclination steady flows exist, and the physics
//! searches over φ (§4.5, Figs 4.6, 4.7, 4.16).
//!
//! Three forms, one set of mechanics:
//! * [`steady_range`]: the inclinations at which a scene **at its hold-up** m_t (4.23) has a
//!   steady flow (what a request at an impossible φ is told; the CLI hint).
//! * [`dense_limits`]: the four limits of the **cold, dense flows at a fixed free-surface
//!   temperature** w_top (the prescribed-w_top procedure of §4.5; Figs 4.6, 4.7): φ_exist, the
//!   smallest φ with a base (a fold of the branch of bases in (ln m, φ), followed by
//!   [`crate::branch::existence_edge`], the only caller-facing route to it), the hold-up at that
//!   fold, φ at depth β = 2 (the text's lower curve) and φ_max, where the base depth diverges
//!   (an asymptote of the branch, not a fold: docs/parts/continuation.md).
//! * [`sign_change`]: the φ at which a scalar of the unique steady flow changes sign (the zero
//!   crossings of u_top, ṁ (4.24), u_bottom of Fig. 4.16).
//!
//! Shared mechanics: each φ is a cheap update of one model ([`Model::with_phi`], bit-identical
//! to a rebuild), never a rebuild; a bracketing walk in φ on a grid (`walk`); the edge of
//! existence between a φ with a flow and one without by Brent on the indicator ±1
//! ([`solve::root::find_root_from`]; on a ±1 indicator Brent's step is always the bisection, so
//! this is bisection to the root finder's tolerance, `x_tol·max(1, φ)`); scalar roots by Brent
//! on known bracket values (no solve is spent on the bracket ends). A φ "has no flow" when the
//! solve's error says so ([`InclineError::is_no_flow`]: no sign change, no base, every root
//! rejected, a column that never reaches its hold-up); any other failure
//! is an error ([`RangeError::Model`]), not silently "no flow". Every loop is bounded by a
//! setting; every result records its settings and its cost in solves.

use std::cell::Cell;

use solve::root::{Root, RootConfig, find_root_from};
use solve::{Preset, SolveError};

use crate::branch::{
    BranchEnd, BranchError, FoldKind, HoldupPhiBranch, HoldupPhiBranchConfig, HoldupPhiFold, PhiBranchConfig,
    PhiFold, PhiPoint, existence_edge, trace_holdup_phi_branch, trace_phi_branch,
};
use crate::scene::{MAX_PHI_DEG, Target};
use crate::{InclineError, Model, Scalars, Solution};
use solve::continuation::ContinuationConfig;

/// Why a steady range or a crossing could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RangeError {
    /// A setting or input outside its allowed range.
    #[error("range setting `{name}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// The model failed at an inclination other than by having no flow there.
    #[error("the model at phi = {phi_deg} deg failed: {source}")]
    Model {
        /// The inclination (degrees).
        phi_deg: f64,
        /// The model's error.
        #[source]
        source: InclineError,
    },
    /// No point of the search grid has a steady flow.
    #[error(
        "no steady flow at any of the {points} points of the {step_deg} deg grid in [{from_deg}, {to_deg}] deg"
    )]
    NoFlowOnGrid {
        /// Grid spacing (degrees).
        step_deg: f64,
        /// Points solved.
        points: usize,
        /// Lowest φ of the grid (degrees).
        from_deg: f64,
        /// Highest φ of the grid (degrees).
        to_deg: f64,
    },
    /// Steady flows up to the end of the search: the range has no upper edge below it.
    #[error("steady flows up to the end of the search at phi = {phi_deg} deg: no upper edge below it")]
    OpenAbove {
        /// The last φ searched (degrees), which has a flow.
        phi_deg: f64,
    },
    /// A root (edge of existence, depth, sign change) did not converge.
    #[error(
        "{what}: not converged after {iterations} iterations (bracket [{lo_deg}, {hi_deg}] deg, setting max_iterations)"
    )]
    NotConverged {
        /// What was being located.
        what: &'static str,
        /// The initial bracket (degrees).
        lo_deg: f64,
        /// The initial bracket (degrees).
        hi_deg: f64,
        /// Iterations spent.
        iterations: usize,
    },
    /// A root could not be located on its bracket for another reason (no sign change, a
    /// non-finite value).
    #[error("{what} on [{lo_deg}, {hi_deg}] deg: {reason}")]
    Root {
        /// What was being located.
        what: &'static str,
        /// The bracket (degrees).
        lo_deg: f64,
        /// The bracket (degrees).
        hi_deg: f64,
        /// The root finder's report.
        reason: String,
    },
    /// The continuation to the lower existence edge failed.
    #[error("lower existence edge from phi = {start_deg} deg: {source}")]
    Branch {
        /// The φ the branch was followed from (degrees).
        start_deg: f64,
        /// The continuation's error (boxed: it is large).
        #[source]
        source: Box<BranchError>,
    },
    /// The first fold of the branch is not the lower edge of the range: not a minimum of φ, or
    /// not between the last scan point without a flow and the first with one.
    #[error(
        "lower edge {fold:?} is not a minimum of phi between the scan points {below_deg} and {above_deg} deg"
    )]
    FoldNotBracketed {
        /// The fold found.
        fold: PhiFold,
        /// The scan point below (no flow; 0 if the scan started with a flow).
        below_deg: f64,
        /// The first scan point with a flow.
        above_deg: f64,
    },
    /// The §4.5 procedure does not confirm the fold: it should find no base just below it and
    /// two just above.
    #[error(
        "fold at phi = {phi_deg}: {below} bases {probe_deg} deg below (want 0), {above} above (want >= 2)"
    )]
    FoldNotConfirmed {
        /// The fold (degrees).
        phi_deg: f64,
        /// The probe offset (degrees).
        probe_deg: f64,
        /// Bases found below.
        below: usize,
        /// Bases found above.
        above: usize,
    },
    /// No dense flow in the range reaches the depth asked for.
    #[error("no dense flow of depth beta = {beta} in the range (deepest {deepest})")]
    NoDepth {
        /// The depth asked for.
        beta: f64,
        /// The largest depth met on the scan.
        deepest: f64,
    },
    /// A φ inside the range (between scan points with dense flows) has none.
    #[error("no dense flow at phi = {phi_deg} deg inside the range")]
    NoFlowInside {
        /// The inclination (degrees).
        phi_deg: f64,
    },
    /// Not exactly one steady flow at φ, so "the" scalar of the flow is undefined there.
    #[error(
        "{flows} steady flows at phi = {phi_deg} deg: the scalar of the flow is ambiguous (need exactly 1)"
    )]
    NotUnique {
        /// The inclination (degrees).
        phi_deg: f64,
        /// Flows found.
        flows: usize,
    },
    /// The scalar does not change sign on the grid.
    #[error("the scalar does not change sign on the {points} grid points in [{from_deg}, {to_deg}] deg")]
    NoSignChange {
        /// Grid start (degrees).
        from_deg: f64,
        /// Grid end (degrees).
        to_deg: f64,
        /// Grid points.
        points: usize,
    },
    /// [`dense_limits`] needs a scene with a prescribed free-surface temperature.
    #[error("the dense limits need a prescribed flow.w_top (the scene prescribes flow.m_t = {m_t})")]
    NeedsTopTemperature {
        /// The scene's hold-up.
        m_t: f64,
    },
    /// [`holdup_range`] needs a scene with a prescribed hold-up.
    #[error("the range at a hold-up needs a prescribed flow.m_t (the scene prescribes flow.w_top = {w_top})")]
    NeedsHoldup {
        /// The scene's free-surface temperature.
        w_top: f64,
    },
    /// The family at a fixed hold-up ended in a way that is no end of the steady range (a
    /// corrector or a residual that failed, the point budget).
    #[error("the family at m_t = {m_t} could not be followed to an end of the range: {reason}")]
    FamilyEnd {
        /// The hold-up.
        m_t: f64,
        /// The continuation's report.
        reason: String,
    },
}

/// The root finder's error on `what`, bracket (lo, hi), as a [`RangeError`]: the system's own
/// error is passed through.
fn root_error(what: &'static str, (lo_deg, hi_deg): (f64, f64), e: SolveError<RangeError>) -> RangeError {
    match e {
        SolveError::System(inner) => inner,
        SolveError::NotConverged { iterations, .. } => RangeError::NotConverged {
            what,
            lo_deg,
            hi_deg,
            iterations,
        },
        SolveError::InvalidConfig { name, value, range } => RangeError::OutOfRange { name, value, range },
        other => RangeError::Root {
            what,
            lo_deg,
            hi_deg,
            reason: other.to_string(),
        },
    }
}

/// Checks a root setting, naming it.
fn check_root(name: &'static str, cfg: &RootConfig) -> Result<(), RangeError> {
    cfg.validate().map_err(|e| match e {
        SolveError::InvalidConfig { value, range, .. } => RangeError::OutOfRange { name, value, range },
        _ => RangeError::OutOfRange {
            name,
            value: f64::NAN,
            range: "a valid root-finder setting",
        },
    })?;
    if cfg.max_iterations == 0 {
        return Err(RangeError::OutOfRange {
            name,
            value: 0.0,
            range: "max_iterations >= 1",
        });
    }
    Ok(())
}

fn out_of_range(name: &'static str, value: f64, range: &'static str) -> RangeError {
    RangeError::OutOfRange { name, value, range }
}

/// What kind of end of a range a limit is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndKind {
    /// The boundary between a φ with a steady flow and one without, located by bisection of
    /// the existence of a flow (the ends of [`steady_range`]).
    Existence,
    /// The end of the searched interval of φ: flows exist there, so the range may continue.
    GridEnd,
    /// A fold of the branch of bases in (ln m, φ): two bases merge and none exists beyond
    /// (φ_exist of Figs 4.6, 4.7).
    Fold,
    /// Where the base depth diverges as φ approaches it (φ_max of Figs 4.6, 4.7): located by
    /// bisection of the existence of a flow, since the branch has no fold there.
    Asymptote,
    /// Where the flow reaches a given depth β (φ_β2 of Figs 4.6, 4.7), by Brent on β(φ).
    Depth,
    /// The family at a fixed hold-up tends to a limit as w_top → 0 ([`holdup_range`]): the
    /// end is where it crosses the lowest w_top searched (`solver.scan.w_top_min`), by Brent
    /// on φ at that w_top.
    ColdLimit,
    /// The family at a fixed hold-up grows deeper and hotter without bound toward this φ
    /// ([`holdup_range`]): the end is where it crosses the highest w_top searched
    /// (`solver.scan.w_top_max`), by Brent on φ at that w_top.
    HotLimit,
    /// The onset of a packed base: beyond it the column packs before it holds m_t
    /// ([`holdup_range`]; located to the last continuation step).
    Packed,
    /// The family at a fixed w_top thins to nothing toward this φ ([`top_range`]): its hold-up
    /// falls below the smallest searched; located to the last continuation step.
    Vanishing,
    /// The family at a fixed w_top grows to the largest hold-up searched (`flow.m_max`) toward
    /// this φ ([`top_range`]); located to the last continuation step.
    HoldupLimit,
}

impl EndKind {
    /// The criterion that defines an end of this kind, in words.
    pub fn criterion(self) -> &'static str {
        match self {
            EndKind::Existence => "edge of existence (bisection of the existence of a flow)",
            EndKind::GridEnd => "end of the searched interval of phi (flows exist there)",
            EndKind::Fold => "fold of the family: two flows merge and none exists beyond",
            EndKind::Asymptote => "asymptote: the base depth diverges as phi approaches it",
            EndKind::Depth => "the flow reaches the given depth beta",
            EndKind::ColdLimit => "asymptote as w_top -> 0: the family crosses the lowest w_top searched",
            EndKind::HotLimit => {
                "asymptote as w_top grows (the flow deepens without bound): the family crosses the highest w_top searched"
            }
            EndKind::Packed => "onset of a packed base: beyond it the column packs before it holds m_t",
            EndKind::Vanishing => {
                "the flow thins to nothing: the hold-up of the family falls below the smallest searched"
            }
            EndKind::HoldupLimit => "the hold-up of the family reaches the largest searched (flow.m_max)",
        }
    }

    /// A short name (`fold`, `cold_limit`, …) for tables and JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            EndKind::Existence => "existence",
            EndKind::GridEnd => "grid_end",
            EndKind::Fold => "fold",
            EndKind::Asymptote => "asymptote",
            EndKind::Depth => "depth",
            EndKind::ColdLimit => "cold_limit",
            EndKind::HotLimit => "hot_limit",
            EndKind::Packed => "packed",
            EndKind::Vanishing => "vanishing",
            EndKind::HoldupLimit => "holdup_limit",
        }
    }
}

/// One end of a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeEnd {
    /// The end (degrees): the root finder's estimate.
    pub phi_deg: f64,
    /// What kind of end.
    pub kind: EndKind,
    /// An interval known to contain the end (degrees, lo ≤ hi); for an existence edge the
    /// final bisection bracket, one end with a flow and one without.
    pub bracket: (f64, f64),
}

/// Settings of [`steady_range`] (the range at a fixed hold-up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeConfig {
    /// Grid spacing (degrees) of the walk, in [1e-3, 45]. A range narrower than this can be
    /// missed.
    pub grid_step_deg: f64,
    /// Smallest φ searched (degrees), > 0: φ = 0 is the horizontal bed of §4.4, not an incline.
    pub phi_min_deg: f64,
    /// Largest φ searched (degrees), ≤ 45.
    pub phi_max_deg: f64,
    /// Bisection of each end: converged when the bracket half-width is at most
    /// `x_tol·max(1, φ)`.
    pub edge: RootConfig,
}

impl RangeConfig {
    /// A 1° grid on [0.01°, 45°] for every preset; the ends bisected to x_tol 1e-3 (Fast),
    /// 1e-4 (Default: a bracket of at most 2·1e-4·45 = 0.009° on (0, 45]) or 1e-6 (Accurate), at
    /// most 64 bisections (each halves the bracket: 1° reaches 1e-6·45° in 15).
    pub fn preset(p: Preset) -> Self {
        let x_tol = match p {
            Preset::Fast => 1e-3,
            Preset::Default => 1e-4,
            Preset::Accurate => 1e-6,
        };
        RangeConfig {
            grid_step_deg: 1.0,
            phi_min_deg: 0.01,
            phi_max_deg: MAX_PHI_DEG,
            edge: RootConfig {
                x_tol,
                f_tol: 0.0,
                max_iterations: 64,
            },
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`RangeError::OutOfRange`].
    pub fn validate(&self) -> Result<(), RangeError> {
        if !(1e-3..=MAX_PHI_DEG).contains(&self.grid_step_deg) {
            return Err(out_of_range("grid_step_deg", self.grid_step_deg, "[1e-3, 45]"));
        }
        if !(self.phi_min_deg > 0.0 && self.phi_min_deg < self.phi_max_deg) {
            return Err(out_of_range(
                "phi_min_deg",
                self.phi_min_deg,
                "0 < phi_min_deg < phi_max_deg",
            ));
        }
        if self.phi_max_deg.is_nan() || self.phi_max_deg > MAX_PHI_DEG {
            return Err(out_of_range("phi_max_deg", self.phi_max_deg, "(phi_min_deg, 45]"));
        }
        check_root("edge", &self.edge)
    }
}

impl Default for RangeConfig {
    /// [`RangeConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// The inclinations at which a scene at its hold-up has a steady flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyRange {
    /// The lower end ([`EndKind::Existence`], or [`EndKind::GridEnd`] at `phi_min_deg`).
    pub lo: RangeEnd,
    /// The upper end ([`EndKind::Existence`], or [`EndKind::GridEnd`] at `phi_max_deg`).
    pub hi: RangeEnd,
    /// Solves of the model spent.
    pub solves: usize,
    /// The settings used.
    pub config: RangeConfig,
}

/// Whether a solve result is a flow (`Some`), no flow (`None`: [`InclineError::is_no_flow`]) or
/// a failure.
fn flows_or_none(model: &Model, phi_deg: f64) -> Result<Option<(Model, Vec<Solution>)>, RangeError> {
    let model_err = |source| RangeError::Model { phi_deg, source };
    let m = model.with_phi(phi_deg).map_err(model_err)?;
    match m.solve() {
        Ok(f) => Ok(Some((m, f.solutions))),
        Err(e) if e.is_no_flow() => Ok(None),
        Err(e) => Err(model_err(e)),
    }
}

/// The points φ = `start` + k·`step` (k = 0, 1, …; `step` signed) inside [lo, hi], each probed,
/// up to and including the first whose presence of a flow is `stop_at` (at most the number of
/// grid points in [lo, hi]).
fn walk<T>(
    probe: &mut impl FnMut(f64) -> Result<Option<T>, RangeError>,
    start: f64,
    step: f64,
    (lo, hi): (f64, f64),
    stop_at: bool,
) -> Result<Vec<(f64, Option<T>)>, RangeError> {
    let steps = ((hi - lo) / step.abs()).floor() as usize + 1;
    let mut visited = Vec::new();
    for k in 0..=steps {
        let phi = start + k as f64 * step;
        if !(phi >= lo && phi <= hi) {
            break;
        }
        let v = probe(phi)?;
        let stop = v.is_some() == stop_at;
        visited.push((phi, v));
        if stop {
            break;
        }
    }
    Ok(visited)
}

/// The edge of existence between `inside` (a flow) and `outside` (none): Brent on the
/// indicator ±1 (pure bisection), from known end values.
fn existence_edge_between(
    has_flow: &mut impl FnMut(f64) -> Result<bool, RangeError>,
    inside: f64,
    outside: f64,
    cfg: &RootConfig,
    what: &'static str,
) -> Result<(Root, (f64, f64)), RangeError> {
    let r = find_root_from(
        |p| has_flow(p).map(|b| if b { 1.0 } else { -1.0 }),
        (inside, 1.0),
        (outside, -1.0),
        cfg,
    )
    .map_err(|e| root_error(what, (inside.min(outside), inside.max(outside)), e))?;
    let bracket = r.bracket;
    Ok((r, bracket))
}

/// The steady range in φ of `model`'s scene at its hold-up (every other value unchanged):
/// from the grid point φ + k·`grid_step_deg` nearest to `phi_deg` with a steady flow
/// (k = 0, −1, +1, −2, …, inside [`phi_min_deg`, `phi_max_deg`]), a walk on that grid to the
/// first point without a flow on either side, and bisection of each end
/// ([`EndKind::Existence`]); where the walk reaches the end of the searched interval, that end
/// is probed and reported as [`EndKind::GridEnd`] if it has a flow. Of several disjoint
/// intervals the nearest is reported; one narrower than the grid step can be missed.
///
/// [`phi_min_deg`]: RangeConfig::phi_min_deg
/// [`phi_max_deg`]: RangeConfig::phi_max_deg
///
/// # Errors
/// [`RangeError::OutOfRange`] for bad settings or a `phi_deg` outside [0, 45];
/// [`RangeError::NoFlowOnGrid`] when no grid point has a flow; [`RangeError::Model`] when a
/// solve fails other than by finding no flow; [`RangeError::NotConverged`].
pub fn steady_range(model: &Model, phi_deg: f64, cfg: &RangeConfig) -> Result<SteadyRange, RangeError> {
    cfg.validate()?;
    if !(0.0..=MAX_PHI_DEG).contains(&phi_deg) {
        return Err(out_of_range("phi_deg", phi_deg, "[0, 45]"));
    }
    let solves = Cell::new(0usize);
    let mut has_flow = |p: f64| -> Result<bool, RangeError> {
        solves.set(solves.get() + 1);
        Ok(flows_or_none(model, p)?.is_some())
    };
    let step = cfg.grid_step_deg;
    let domain = (cfg.phi_min_deg, cfg.phi_max_deg);
    let inside = |p: f64| p >= domain.0 && p <= domain.1;
    // Nearest grid point with a flow, alternating below and above; k·step spans the domain
    // within `n` steps.
    let n = ((domain.1 - domain.0) / step).ceil() as usize + 1;
    let mut found = None;
    let mut points = 0;
    'search: for k in 0..=n {
        let ks = k as f64 * step;
        let candidates = if k == 0 {
            [phi_deg, f64::NAN]
        } else {
            [phi_deg - ks, phi_deg + ks]
        };
        for p in candidates {
            if inside(p) {
                points += 1;
                if has_flow(p)? {
                    found = Some(p);
                    break 'search;
                }
            }
        }
    }
    let Some(ok) = found else {
        return Err(RangeError::NoFlowOnGrid {
            step_deg: step,
            points,
            from_deg: domain.0,
            to_deg: domain.1,
        });
    };
    let mut end = |dir: f64| -> Result<RangeEnd, RangeError> {
        let mut probe = |p: f64| has_flow(p).map(|b| b.then_some(()));
        let visited = walk(&mut probe, ok + dir * step, dir * step, domain, false)?;
        let good = visited.iter().rev().find(|v| v.1.is_some()).map_or(ok, |v| v.0);
        let outside = match visited.last() {
            Some((p, None)) => *p,
            _ => {
                // Flows up to the next grid point outside the domain: probe the domain's end.
                let edge = if dir > 0.0 { domain.1 } else { domain.0 };
                if has_flow(edge)? {
                    return Ok(RangeEnd {
                        phi_deg: edge,
                        kind: EndKind::GridEnd,
                        bracket: (edge, edge),
                    });
                }
                edge
            }
        };
        let what = if dir > 0.0 {
            "upper end of the steady range"
        } else {
            "lower end of the steady range"
        };
        let (r, bracket) = existence_edge_between(&mut has_flow, good, outside, &cfg.edge, what)?;
        Ok(RangeEnd {
            phi_deg: r.x,
            kind: EndKind::Existence,
            bracket,
        })
    };
    let lo = end(-1.0)?;
    let hi = end(1.0)?;
    Ok(SteadyRange {
        lo,
        hi,
        solves: solves.get(),
        config: *cfg,
    })
}

/// Settings of [`dense_limits`] (the limits of the cold, dense flows at a fixed w_top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseRangeConfig {
    /// Step (degrees) of the bracketing scan φ = k·step, k = 1, 2, … up to 45°, in [1e-3, 45].
    pub scan_step_deg: f64,
    /// Smallest hold-up of a base counted as a flow, > 0. The prescribed-w_top procedure also
    /// finds bases inside the thin free-surface layer (depth ~1e-5, hold-up ~0.6 w_top², e.g.
    /// 6e-7 at θ = 5π/12, φ = 14°; they persist up to φ = 22° there): artefacts of the relaxed
    /// free surface ν = 1e-6, not flows. The dense flows near the lower edge hold 1e-2
    /// (φ = 5.7°).
    pub m_min: f64,
    /// Bisection of φ_max (the existence of a dense flow): half-width `x_tol·max(1, φ)`.
    pub edge: RootConfig,
    /// Brent on β(φ) − `depth_beta`.
    pub depth: RootConfig,
    /// The depth β of the lower curve (the text's: 2), > 0.
    pub depth_beta: f64,
    /// Offset (degrees) at which the fold φ_exist is confirmed by the §4.5 procedure itself:
    /// no base at φ_exist − δ, two at φ_exist + δ (their hold-ups then differ by a factor ~2,
    /// which the column scan resolves), in (0, scan_step_deg).
    pub fold_probe_deg: f64,
    /// The continuation to the fold (toward smaller φ).
    pub branch: PhiBranchConfig,
}

impl DenseRangeConfig {
    /// Scan step 0.25°, m_min 1e-3, fold probe 1e-3°, β = 2 and the default
    /// [`PhiBranchConfig`] for every preset; φ_max bisected to x_tol 1e-4 / 1e-5 / 1e-7 and
    /// φ_β2 by Brent to 1e-6 / 1e-8 / 1e-10 (Fast / Default / Accurate), at most 100
    /// iterations each (the scan brackets are 0.25° wide: 1e-7·45° is reached in 16
    /// bisections).
    pub fn preset(p: Preset) -> Self {
        let (edge_tol, depth_tol) = match p {
            Preset::Fast => (1e-4, 1e-6),
            Preset::Default => (1e-5, 1e-8),
            Preset::Accurate => (1e-7, 1e-10),
        };
        let root = |x_tol| RootConfig {
            x_tol,
            f_tol: 0.0,
            max_iterations: 100,
        };
        DenseRangeConfig {
            scan_step_deg: 0.25,
            m_min: 1e-3,
            edge: root(edge_tol),
            depth: root(depth_tol),
            depth_beta: 2.0,
            fold_probe_deg: 1e-3,
            branch: PhiBranchConfig::default(),
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`RangeError::OutOfRange`]; the branch settings' errors as [`RangeError::Branch`].
    pub fn validate(&self) -> Result<(), RangeError> {
        if !(1e-3..=MAX_PHI_DEG).contains(&self.scan_step_deg) {
            return Err(out_of_range("scan_step_deg", self.scan_step_deg, "[1e-3, 45]"));
        }
        if !(self.m_min > 0.0 && self.m_min.is_finite()) {
            return Err(out_of_range("m_min", self.m_min, "(0, inf)"));
        }
        if !(self.depth_beta > 0.0 && self.depth_beta.is_finite()) {
            return Err(out_of_range("depth_beta", self.depth_beta, "(0, inf)"));
        }
        if !(self.fold_probe_deg > 0.0 && self.fold_probe_deg < self.scan_step_deg) {
            return Err(out_of_range(
                "fold_probe_deg",
                self.fold_probe_deg,
                "(0, scan_step_deg)",
            ));
        }
        check_root("edge", &self.edge)?;
        check_root("depth", &self.depth)?;
        self.branch.validate().map_err(|source| RangeError::Branch {
            start_deg: f64::NAN,
            source: Box::new(source),
        })
    }
}

impl Default for DenseRangeConfig {
    /// [`DenseRangeConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// The limits of the cold, dense flows at a fixed free-surface temperature (Figs 4.6, 4.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseLimits {
    /// The free-surface temperature.
    pub w_top: f64,
    /// φ_exist: the smallest φ with a base ([`EndKind::Fold`]), bracketed by the scan.
    pub exist: RangeEnd,
    /// The fold at φ_exist, with the hold-up of the base where the two bases merge.
    pub fold: PhiFold,
    /// φ at depth β = `depth_beta` ([`EndKind::Depth`]; [`EndKind::Fold`] at φ_exist when the
    /// first dense flow of the scan is already that deep).
    pub depth: RangeEnd,
    /// φ_max: the largest φ with a dense flow ([`EndKind::Asymptote`]).
    pub max: RangeEnd,
    /// The last scan point with a dense flow (degrees).
    pub last_scan_deg: f64,
    /// Bases the §4.5 procedure finds at φ_exist ∓ `fold_probe_deg` (0 and ≥ 2).
    pub probes: (usize, usize),
    /// Solves of the model spent (scan, probes, bisection, Brent).
    pub solves: usize,
    /// Residual evaluations of the continuation to the fold.
    pub branch_evaluations: usize,
    /// The settings used.
    pub config: DenseRangeConfig,
}

/// The dense flow at φ: the per-φ model ([`Model::with_phi`]) and the shallowest base of the
/// prescribed-w_top procedure with hold-up at least `m_min`, or `None` (no base, or only
/// bases in the free-surface layer).
///
/// # Errors
/// [`RangeError::Model`] when the model fails other than by finding no base.
pub fn dense_flow(model: &Model, phi_deg: f64, m_min: f64) -> Result<Option<(Model, Solution)>, RangeError> {
    Ok(flows_or_none(model, phi_deg)?
        .and_then(|(m, sols)| sols.into_iter().find(|s| s.scalars.m_t >= m_min).map(|s| (m, s))))
}

/// The limits of the steady range of the cold, dense flows of `model`'s scene at its
/// prescribed free-surface temperature w_top (Figs 4.6, 4.7; the scene's φ is not used):
///
/// * a scan φ = k·`scan_step_deg` from below to the first point with a dense flow
///   ([`dense_flow`]) and on to the first without one;
/// * φ_exist: the fold of the branch of bases in (ln m, φ) followed from the first dense flow
///   toward smaller φ ([`existence_edge`]; the dense base and a base inside the free-surface
///   layer merge there and no base exists below), required to be a minimum of φ between the
///   scan points around it and confirmed by the §4.5 procedure: no base at
///   φ_exist − `fold_probe_deg`, at least two at φ_exist + `fold_probe_deg`;
/// * φ_max: bisection of the existence of a dense flow between the last scan point with one
///   and the next (the base depth diverges there, so it is no fold);
/// * φ_β: Brent on β(φ) − `depth_beta` between the scan points that bracket it.
///
/// # Errors
/// [`RangeError::NeedsTopTemperature`] for a hold-up scene; [`RangeError::OutOfRange`] for bad
/// settings; [`RangeError::NoFlowOnGrid`]; [`RangeError::OpenAbove`] when dense flows reach
/// 45°; [`RangeError::Branch`], [`RangeError::FoldNotBracketed`],
/// [`RangeError::FoldNotConfirmed`] for the lower edge; [`RangeError::NoDepth`],
/// [`RangeError::NoFlowInside`]; [`RangeError::NotConverged`]; [`RangeError::Model`].
pub fn dense_limits(model: &Model, cfg: &DenseRangeConfig) -> Result<DenseLimits, RangeError> {
    let w_top = match model.target() {
        Target::TopTemperature { w_top, .. } => w_top,
        Target::Holdup(m_t) => return Err(RangeError::NeedsTopTemperature { m_t }),
    };
    cfg.validate()?;
    let solves = Cell::new(0usize);
    let mut dense = |p: f64| -> Result<Option<Scalars>, RangeError> {
        solves.set(solves.get() + 1);
        Ok(dense_flow(model, p, cfg.m_min)?.map(|(_, s)| s.scalars))
    };
    let step = cfg.scan_step_deg;
    let domain = (step, MAX_PHI_DEG);
    // Up to the first dense flow, then on to the first φ without one.
    let below = walk(&mut dense, step, step, domain, true)?;
    let (phi0, first) = match below.last() {
        Some((p, Some(s))) => (*p, *s),
        _ => {
            return Err(RangeError::NoFlowOnGrid {
                step_deg: step,
                points: below.len(),
                from_deg: domain.0,
                to_deg: domain.1,
            });
        }
    };
    let lo_out = if below.len() >= 2 {
        below[below.len() - 2].0
    } else {
        0.0
    };
    let mut scan = vec![(phi0, first)];
    let above = walk(&mut dense, phi0 + step, step, domain, false)?;
    let mut phi_out = None;
    for (p, s) in above {
        match s {
            Some(s) => scan.push((p, s)),
            None => phi_out = Some(p),
        }
    }
    let last = scan[scan.len() - 1].0;
    let Some(phi_out) = phi_out else {
        return Err(RangeError::OpenAbove { phi_deg: last });
    };
    // Lower edge: the fold of the branch of bases, followed from the first dense flow.
    let start_model = model.with_phi(phi0).map_err(|source| RangeError::Model {
        phi_deg: phi0,
        source,
    })?;
    let (fold, branch) =
        existence_edge(start_model.scene(), w_top, (first.m_t, phi0), &cfg.branch).map_err(|source| {
            RangeError::Branch {
                start_deg: phi0,
                source: Box::new(source),
            }
        })?;
    let exist = fold.phi_deg;
    if !(fold.kind == FoldKind::Minimum && exist > lo_out && exist < phi0) {
        return Err(RangeError::FoldNotBracketed {
            fold,
            below_deg: lo_out,
            above_deg: phi0,
        });
    }
    let base_count = |p: f64| -> Result<usize, RangeError> {
        solves.set(solves.get() + 1);
        Ok(flows_or_none(model, p)?.map_or(0, |(_, s)| s.len()))
    };
    let probes = (
        base_count(exist - cfg.fold_probe_deg)?,
        base_count(exist + cfg.fold_probe_deg)?,
    );
    if !(probes.0 == 0 && probes.1 >= 2) {
        return Err(RangeError::FoldNotConfirmed {
            phi_deg: exist,
            probe_deg: cfg.fold_probe_deg,
            below: probes.0,
            above: probes.1,
        });
    }
    // Upper edge: bisection of the existence of a dense flow.
    let mut has_flow = |p: f64| dense(p).map(|s| s.is_some());
    let (r, bracket) =
        existence_edge_between(&mut has_flow, last, phi_out, &cfg.edge, "upper existence edge")?;
    let max = RangeEnd {
        phi_deg: r.x,
        kind: EndKind::Asymptote,
        bracket,
    };
    // Depth β: Brent on β(φ) − β between the scan points that bracket it.
    let target = cfg.depth_beta;
    let depth = match scan.iter().position(|s| s.1.beta >= target) {
        Some(0) => RangeEnd {
            phi_deg: exist,
            kind: EndKind::Fold,
            bracket: (exist, exist),
        },
        Some(k) => {
            let (a, b) = (scan[k - 1], scan[k]);
            let r = find_root_from(
                |p| {
                    dense(p)?
                        .map(|s| s.beta - target)
                        .ok_or(RangeError::NoFlowInside { phi_deg: p })
                },
                (a.0, a.1.beta - target),
                (b.0, b.1.beta - target),
                &cfg.depth,
            )
            .map_err(|e| root_error("depth", (a.0, b.0), e))?;
            RangeEnd {
                phi_deg: r.x,
                kind: EndKind::Depth,
                bracket: r.bracket,
            }
        }
        None => {
            return Err(RangeError::NoDepth {
                beta: target,
                deepest: scan.iter().map(|s| s.1.beta).fold(f64::NEG_INFINITY, f64::max),
            });
        }
    };
    Ok(DenseLimits {
        w_top,
        exist: RangeEnd {
            phi_deg: exist,
            kind: EndKind::Fold,
            bracket: (lo_out, phi0),
        },
        fold,
        depth,
        max,
        last_scan_deg: last,
        probes,
        solves: solves.get(),
        branch_evaluations: branch.evaluations,
        config: *cfg,
    })
}

/// Settings of [`sign_change`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossingConfig {
    /// The bracketing grid in φ (degrees): `points` points φ_i = from + (to − from)·i/(points − 1),
    /// 0 ≤ from < to ≤ 45.
    pub grid_deg: (f64, f64),
    /// Grid points, in [2, 100 000].
    pub points: usize,
    /// Brent on φ in the first bracket.
    pub root: RootConfig,
}

impl CrossingConfig {
    /// A 1° grid over [0°, 45°] (46 points) for every preset; Brent to x_tol 1e-4 / 1e-6 /
    /// 1e-8 (Fast / Default / Accurate; the scalars of a flow are accurate to ~1e-8 relative),
    /// at most 100 iterations.
    pub fn preset(p: Preset) -> Self {
        let x_tol = match p {
            Preset::Fast => 1e-4,
            Preset::Default => 1e-6,
            Preset::Accurate => 1e-8,
        };
        CrossingConfig {
            grid_deg: (0.0, MAX_PHI_DEG),
            points: 46,
            root: RootConfig {
                x_tol,
                f_tol: 0.0,
                max_iterations: 100,
            },
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`RangeError::OutOfRange`].
    pub fn validate(&self) -> Result<(), RangeError> {
        let (a, b) = self.grid_deg;
        if !(a >= 0.0 && a < b && b <= MAX_PHI_DEG) {
            return Err(out_of_range("grid_deg", a, "0 <= from < to <= 45"));
        }
        if !(2..=100_000).contains(&self.points) {
            return Err(out_of_range("points", self.points as f64, "[2, 100000]"));
        }
        check_root("root", &self.root)
    }
}

impl Default for CrossingConfig {
    /// [`CrossingConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// A sign change of a scalar of the steady flow over φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The φ of the sign change (degrees), Brent's estimate.
    pub phi_deg: f64,
    /// The scalar there (zero to the root tolerance).
    pub value: f64,
    /// The grid points that bracket it (degrees).
    pub grid_bracket: (f64, f64),
    /// Brent's iterations.
    pub iterations: usize,
    /// Solves of the model spent (grid walk and Brent).
    pub solves: usize,
    /// The settings used.
    pub config: CrossingConfig,
}

/// The unique steady flow of `model`'s scene at φ (a cheap update, [`Model::with_phi`]), with
/// its per-φ model.
///
/// # Errors
/// [`RangeError::NotUnique`] when there is no flow or several; [`RangeError::Model`].
pub fn unique_flow(model: &Model, phi_deg: f64) -> Result<(Model, Solution), RangeError> {
    match flows_or_none(model, phi_deg)? {
        Some((m, mut sols)) if sols.len() == 1 => match sols.pop() {
            Some(s) => Ok((m, s)),
            None => Err(RangeError::NotUnique { phi_deg, flows: 0 }),
        },
        Some((_, sols)) => Err(RangeError::NotUnique {
            phi_deg,
            flows: sols.len(),
        }),
        None => Err(RangeError::NotUnique { phi_deg, flows: 0 }),
    }
}

/// The first φ of the grid at which `scalar` of the unique steady flow of `model`'s scene at
/// its hold-up ([`unique_flow`]) changes sign (`(v_i < 0) ≠ (v_{i+1} < 0)`), walking the grid
/// from its start, refined by Brent on φ (`solve::root::find_root_from`, the bracket's values
/// from the walk). E.g. the zero crossings of u_top, ṁ (4.24) and u_bottom of Fig. 4.16.
///
/// # Errors
/// [`RangeError::OutOfRange`] for bad settings; [`RangeError::NoSignChange`];
/// [`RangeError::NotUnique`] at a φ without exactly one flow; [`RangeError::NotConverged`];
/// [`RangeError::Root`] for a non-finite scalar; [`RangeError::Model`].
pub fn sign_change(
    model: &Model,
    scalar: impl Fn(&Scalars) -> f64,
    cfg: &CrossingConfig,
) -> Result<Crossing, RangeError> {
    cfg.validate()?;
    let solves = Cell::new(0usize);
    let f = |p: f64| -> Result<f64, RangeError> {
        solves.set(solves.get() + 1);
        Ok(scalar(&unique_flow(model, p)?.1.scalars))
    };
    let (from, to) = cfg.grid_deg;
    let n = cfg.points;
    let at = |i: usize| from + (to - from) * i as f64 / (n - 1) as f64;
    let mut prev = (at(0), f(at(0))?);
    for i in 1..n {
        let next = (at(i), f(at(i))?);
        if (prev.1 < 0.0) != (next.1 < 0.0) {
            let r = find_root_from(&f, prev, next, &cfg.root)
                .map_err(|e| root_error("sign change", (prev.0, next.0), e))?;
            return Ok(Crossing {
                phi_deg: r.x,
                value: r.f,
                grid_bracket: (prev.0, next.0),
                iterations: r.iterations,
                solves: solves.get(),
                config: *cfg,
            });
        }
        prev = next;
    }
    Err(RangeError::NoSignChange {
        from_deg: from,
        to_deg: to,
        points: n,
    })
}

/// Settings of [`holdup_range`] (the steady range at a fixed hold-up, by continuation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupRangeConfig {
    /// The continuation of the family in (ln w_top, φ) (its box in w_top is the model's scan
    /// range, so that the range is the one `Model::solve` sees; its box in φ is
    /// [`phi_min_deg`, `phi_max_deg`] of `search`). The folds are located to its corrector
    /// tolerance `x_tol·max(1, |ln w_top|, φ)`.
    ///
    /// [`phi_min_deg`]: RangeConfig::phi_min_deg
    /// [`phi_max_deg`]: RangeConfig::phi_max_deg
    pub continuation: ContinuationConfig,
    /// Noise folds: [`HoldupPhiBranchConfig::fold_tol`].
    pub fold_tol: f64,
    /// Brent on φ where the family crosses the end of the w_top range ([`EndKind::ColdLimit`],
    /// [`EndKind::HotLimit`]): converged to `x_tol·max(1, φ)`.
    pub end: RootConfig,
    /// Bracket search for that Brent: from a first half-width of the last continuation step
    /// in φ, doubled at most `end_expansions` times, in [1, 60].
    pub end_expansions: usize,
    /// The grid walk from the scene's φ to the nearest φ with a flow, when the scene's φ has
    /// none (its `grid_step_deg`, `phi_min_deg`, `phi_max_deg`; `edge` is not used).
    pub search: RangeConfig,
}

impl HoldupRangeConfig {
    /// The continuation of [`HoldupPhiBranchConfig::for_model`] (arclength steps 0.2 first,
    /// 1e-6 smallest, 1 largest in (ln w_top, φ in degrees), at most 2 000 points) with the
    /// corrector to x_tol 1e-6 / 1e-8 / 1e-10 (Fast / Default / Accurate; the residual is
    /// computed to the ODE rtol 1e-9 of the default preset, so tighter is noise), fold_tol
    /// 1e-5, the end crossings by Brent to the same x_tol in at most 100 iterations with at
    /// most 40 bracket doublings, and the search grid of [`RangeConfig::preset`].
    pub fn preset(p: Preset) -> Self {
        let x_tol = match p {
            Preset::Fast => 1e-6,
            Preset::Default => 1e-8,
            Preset::Accurate => 1e-10,
        };
        let mut continuation = HoldupPhiBranchConfig::default_continuation();
        continuation.corrector.x_tol = x_tol;
        HoldupRangeConfig {
            continuation,
            fold_tol: 1e-5,
            end: RootConfig {
                x_tol,
                f_tol: 0.0,
                max_iterations: 100,
            },
            end_expansions: 40,
            search: RangeConfig::preset(p),
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`RangeError::OutOfRange`].
    pub fn validate(&self) -> Result<(), RangeError> {
        self.search.validate()?;
        check_root("end", &self.end)?;
        if !(1..=60).contains(&self.end_expansions) {
            return Err(out_of_range(
                "end_expansions",
                self.end_expansions as f64,
                "[1, 60]",
            ));
        }
        if !(self.fold_tol.is_finite() && self.fold_tol >= 0.0) {
            return Err(out_of_range("fold_tol", self.fold_tol, "finite, >= 0"));
        }
        self.continuation.validate().map_err(|e| match e {
            SolveError::InvalidConfig { name, value, range } => RangeError::OutOfRange { name, value, range },
            _ => out_of_range("continuation", f64::NAN, "a valid continuation setting"),
        })
    }

    /// The branch settings for `model` (its scan range in w_top).
    pub fn branch(&self, model: &Model) -> HoldupPhiBranchConfig {
        HoldupPhiBranchConfig {
            continuation: self.continuation,
            phi_range_deg: (self.search.phi_min_deg, self.search.phi_max_deg),
            fold_tol: self.fold_tol,
            ..HoldupPhiBranchConfig::for_model(model)
        }
    }
}

impl Default for HoldupRangeConfig {
    /// [`HoldupRangeConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// One end of the steady range at a fixed hold-up, with the flow there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldupRangeEnd {
    /// The end (degrees).
    pub phi_deg: f64,
    /// What defines it: [`EndKind::Fold`], [`EndKind::ColdLimit`], [`EndKind::HotLimit`],
    /// [`EndKind::Packed`] or [`EndKind::GridEnd`].
    pub kind: EndKind,
    /// The accuracy of `phi_deg` (degrees): the corrector tolerance at a fold, Brent's final
    /// bracket at a limit, the last continuation step at a packed base, 0 at a grid end.
    pub tolerance_deg: f64,
    /// The free-surface temperature of the flow at the end.
    pub w_top: f64,
    /// The depth of that flow (base below the free surface), from its shot; NaN where the
    /// shot fails at the end itself (a packed base).
    pub depth: f64,
}

/// The steady range in φ of a scene at its hold-up, both ends found by continuation of the
/// family of flows in (w_top, φ) ([`holdup_range`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldupRange {
    /// The hold-up.
    pub m_t: f64,
    /// The lower end.
    pub lo: HoldupRangeEnd,
    /// The upper end.
    pub hi: HoldupRangeEnd,
    /// The traced families (one per connected component met at the start φ).
    pub families: Vec<HoldupPhiBranch>,
    /// The φ the families were started from (degrees) and the flows found there.
    pub start: (f64, usize),
    /// Solves of the model (the search for a start, the flow at a grid end).
    pub solves: usize,
    /// Residual evaluations (shots) of the continuation, the end crossings and the depths of
    /// the flows at the ends.
    pub evaluations: usize,
    /// The settings used.
    pub config: HoldupRangeConfig,
}

impl HoldupRange {
    /// Every fold of the traced families, in order along each.
    pub fn folds(&self) -> Vec<HoldupPhiFold> {
        self.families
            .iter()
            .flat_map(|f| f.folds.iter().copied())
            .collect()
    }
}

/// Whether the family crosses φ = `phi` on a segment whose w_top interval contains `w` (so the
/// flow at (w, φ) lies on it; segments are short, and flows at one φ are far apart in w_top
/// except next to a fold, where both lie on the family anyway).
fn passes(b: &HoldupPhiBranch, phi: f64, w: f64) -> bool {
    b.points.windows(2).any(|p| {
        let (a, c) = (p[0], p[1]);
        let crosses = (a.phi_deg - phi) * (c.phi_deg - phi) <= 0.0;
        crosses && w >= a.w_top.min(c.w_top) * (1.0 - 1e-9) && w <= a.w_top.max(c.w_top) * (1.0 + 1e-9)
    })
}

/// The steady range in φ of `model`'s scene at its hold-up m_t (4.23), both ends found by
/// continuation of the family of flows in (w_top, φ) at that m_t
/// ([`crate::branch::trace_holdup_phi_branch`]) from the flows at the scene's φ (or, when it
/// has none, at the nearest point with a flow of the grid of `cfg.search`), each connected
/// family traced once. The ends are the smallest and largest φ of the families, each with the
/// criterion that defines it:
/// * [`EndKind::Fold`]: an extremum of φ along the family, where two flows merge (refined to
///   the corrector tolerance);
/// * [`EndKind::ColdLimit`] / [`EndKind::HotLimit`]: an end of the family where it leaves the
///   searched w_top range at its low end (the family tends to a limit as w_top → 0) or its high
///   end (deepening without bound), located by Brent on φ at that w_top;
/// * [`EndKind::Packed`]: an end where the residual fails because the column packs;
/// * [`EndKind::GridEnd`]: the family reaches the end of the searched φ interval.
///
/// # Errors
/// [`RangeError::NeedsHoldup`] for a w_top scene; [`RangeError::OutOfRange`] for bad settings;
/// [`RangeError::NoFlowOnGrid`] when no grid point has a flow; [`RangeError::Branch`] when a
/// family cannot be started; [`RangeError::FamilyEnd`] for an end that is none of the above;
/// [`RangeError::NotConverged`] / [`RangeError::Root`] for an end crossing; [`RangeError::Model`].
pub fn holdup_range(model: &Model, cfg: &HoldupRangeConfig) -> Result<HoldupRange, RangeError> {
    let m_t = match model.target() {
        Target::Holdup(m_t) => m_t,
        Target::TopTemperature { w_top, .. } => return Err(RangeError::NeedsHoldup { w_top }),
    };
    cfg.validate()?;
    let search = &cfg.search;
    let phi0 = model.scene().flow.phi_deg;
    // The flows at the scene's φ, or at the nearest grid point with a flow.
    let step = search.grid_step_deg;
    let domain = (search.phi_min_deg, search.phi_max_deg);
    let n = ((domain.1 - domain.0) / step).ceil() as usize + 1;
    let mut solves = 0;
    let mut start = None;
    'search: for k in 0..=n {
        let ks = k as f64 * step;
        let candidates = if k == 0 {
            [phi0, f64::NAN]
        } else {
            [phi0 - ks, phi0 + ks]
        };
        for p in candidates {
            if p >= domain.0 && p <= domain.1 {
                solves += 1;
                if let Some((_, sols)) = flows_or_none(model, p)? {
                    start = Some((p, sols));
                    break 'search;
                }
            }
        }
    }
    let Some((phi_s, sols)) = start else {
        return Err(RangeError::NoFlowOnGrid {
            step_deg: step,
            points: solves,
            from_deg: domain.0,
            to_deg: domain.1,
        });
    };
    let bcfg = cfg.branch(model);
    let mut families: Vec<HoldupPhiBranch> = Vec::new();
    for s in &sols {
        let w = s.scalars.w_top;
        if families.iter().any(|f| passes(f, phi_s, w)) {
            continue;
        }
        let fam =
            trace_holdup_phi_branch(model, m_t, (w, phi_s), &bcfg).map_err(|source| RangeError::Branch {
                start_deg: phi_s,
                source: Box::new(source),
            })?;
        families.push(fam);
    }
    let mut evaluations: usize = families.iter().map(|f| f.evaluations).sum();
    // Candidate ends: the folds and both ends of every family.
    let tol = |w: f64, p: f64| cfg.continuation.corrector.x_tol * 1f64.max(w.ln().abs()).max(p.abs());
    // The depth of the flow at an end: one more shot each, counted.
    let depth_shots = Cell::new(0usize);
    let depth_at = |w: f64, p: f64| -> f64 {
        depth_shots.set(depth_shots.get() + 1);
        model
            .with_phi(p)
            .and_then(|m| m.residual_for_holdup(w, m_t))
            .map_or(f64::NAN, |(_, b)| b.depth)
    };
    let mut ends: Vec<HoldupRangeEnd> = Vec::new();
    for fam in &families {
        for f in &fam.folds {
            ends.push(HoldupRangeEnd {
                phi_deg: f.phi_deg,
                kind: EndKind::Fold,
                tolerance_deg: tol(f.w_top, f.phi_deg),
                w_top: f.w_top,
                depth: depth_at(f.w_top, f.phi_deg),
            });
        }
        let (Some(&first), Some(&last)) = (fam.points.first(), fam.points.last()) else {
            continue;
        };
        for (end, inside) in [(&fam.ends[0], first), (&fam.ends[1], last)] {
            let e = family_end(model, m_t, end, inside, cfg, &mut evaluations, &mut solves)?;
            if let Some(mut e) = e {
                if e.depth.is_nan() && e.kind != EndKind::Packed {
                    e.depth = depth_at(e.w_top, e.phi_deg);
                }
                ends.push(e);
            }
        }
    }
    let lo = ends
        .iter()
        .copied()
        .min_by(|a, b| a.phi_deg.total_cmp(&b.phi_deg));
    let hi = ends
        .iter()
        .copied()
        .max_by(|a, b| a.phi_deg.total_cmp(&b.phi_deg));
    let (Some(lo), Some(hi)) = (lo, hi) else {
        return Err(RangeError::FamilyEnd {
            m_t,
            reason: "the family is a closed curve without folds".into(),
        });
    };
    Ok(HoldupRange {
        m_t,
        lo,
        hi,
        families,
        start: (phi_s, sols.len()),
        solves,
        evaluations: evaluations + depth_shots.get(),
        config: *cfg,
    })
}

/// The end of the range where a family ends (`None` for a closed family), from how it ended
/// and its last point `inside`.
fn family_end(
    model: &Model,
    m_t: f64,
    end: &BranchEnd,
    inside: crate::branch::HoldupPhiPoint,
    cfg: &HoldupRangeConfig,
    evaluations: &mut usize,
    solves: &mut usize,
) -> Result<Option<HoldupRangeEnd>, RangeError> {
    let bcfg = cfg.branch(model);
    let (w_lo, w_hi) = bcfg.w_range;
    let (p_lo, p_hi) = bcfg.phi_range_deg;
    match end {
        BranchEnd::Closed => Ok(None),
        BranchEnd::LeftBox { x: w, p } if *w <= w_lo || *w >= w_hi => {
            let (kind, w_b) = if *w <= w_lo {
                (EndKind::ColdLimit, w_lo)
            } else {
                (EndKind::HotLimit, w_hi)
            };
            let (phi, width, evals) = crossing_at_w(model, m_t, w_b, inside, *w, *p, cfg)?;
            *evaluations += evals;
            Ok(Some(HoldupRangeEnd {
                phi_deg: phi,
                kind,
                tolerance_deg: width,
                w_top: w_b,
                depth: f64::NAN,
            }))
        }
        BranchEnd::LeftBox { p, .. } => {
            // The flow at the edge itself: the one nearest the family's last point.
            let edge = if *p <= p_lo { p_lo } else { p_hi };
            *solves += 1;
            let flow = model
                .with_phi(edge)
                .and_then(|m| m.with_holdup(m_t))
                .and_then(|m| m.solve_near(inside.w_top))
                .map_err(|source| RangeError::Model {
                    phi_deg: edge,
                    source,
                })?;
            Ok(Some(HoldupRangeEnd {
                phi_deg: edge,
                kind: EndKind::GridEnd,
                tolerance_deg: 0.0,
                w_top: flow.scalars.w_top,
                depth: flow.scalars.depth,
            }))
        }
        BranchEnd::ResidualFailed {
            p,
            error: Some(InclineError::ReachedPacking { .. }),
            ..
        } => Ok(Some(HoldupRangeEnd {
            phi_deg: inside.phi_deg,
            kind: EndKind::Packed,
            tolerance_deg: (p - inside.phi_deg).abs(),
            w_top: inside.w_top,
            depth: f64::NAN,
        })),
        other => Err(RangeError::FamilyEnd {
            m_t,
            reason: format!(
                "after w_top = {}, phi = {} deg: {other:?}",
                inside.w_top, inside.phi_deg
            ),
        }),
    }
}

/// The φ where the family at m_t crosses w_top = `w_b` (an end of the searched w_top range),
/// between its last point `inside` and the point (`w_out`, `p_out`) beyond: Brent on φ of the
/// residual at w_b, from a bracket grown around the interpolated φ. Returns (φ, the final
/// bracket width, residual evaluations).
fn crossing_at_w(
    model: &Model,
    m_t: f64,
    w_b: f64,
    inside: crate::branch::HoldupPhiPoint,
    w_out: f64,
    p_out: f64,
    cfg: &HoldupRangeConfig,
) -> Result<(f64, f64, usize), RangeError> {
    let evals = Cell::new(0usize);
    let r = |p: f64| -> Result<f64, RangeError> {
        evals.set(evals.get() + 1);
        let m = model
            .with_phi(p)
            .map_err(|source| RangeError::Model { phi_deg: p, source })?;
        m.residual_for_holdup(w_b, m_t)
            .map(|(_, b)| b.residual)
            .map_err(|source| RangeError::Model { phi_deg: p, source })
    };
    let (la, lb, lw) = (inside.w_top.ln(), w_out.ln(), w_b.ln());
    let t = if lb == la { 0.0 } else { (lw - la) / (lb - la) };
    let guess = inside.phi_deg + t * (p_out - inside.phi_deg);
    let (p_lo, p_hi) = (cfg.search.phi_min_deg, cfg.search.phi_max_deg);
    let mut h = (p_out - inside.phi_deg).abs().max(1e-9);
    let mut bracket = None;
    for _ in 0..cfg.end_expansions {
        let (a, b) = ((guess - h).max(p_lo), (guess + h).min(p_hi));
        let (fa, fb) = (r(a)?, r(b)?);
        if (fa < 0.0) != (fb < 0.0) || fa == 0.0 || fb == 0.0 {
            bracket = Some(((a, fa), (b, fb)));
            break;
        }
        h *= 2.0;
    }
    let Some((a, b)) = bracket else {
        return Err(RangeError::Root {
            what: "end of the family at the end of the w_top range",
            lo_deg: guess - h,
            hi_deg: guess + h,
            reason: format!(
                "no sign change of the residual at w_top = {w_b} after {} doublings",
                cfg.end_expansions
            ),
        });
    };
    let root = find_root_from(&r, a, b, &cfg.end)
        .map_err(|e| root_error("end of the family at the end of the w_top range", (a.0, b.0), e))?;
    Ok((root.x, root.bracket.1 - root.bracket.0, evals.get()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::branch::holdup_phi_edge;
    use crate::catalogue;

    /// The Fig 4.9 scene (m_t = 6.6): the lower end is a fold (a minimum of φ), found again by
    /// the one-way continuation from flow #3 toward smaller φ ([`holdup_phi_edge`], another
    /// start and another stepping) to the sum of the two corrector tolerances; the upper end
    /// is a hot limit at the highest w_top searched, its residual zero there to Brent's
    /// bracket; the start's three flows lie on one family.
    #[test]
    fn fig4_9_range_by_continuation() {
        let model = Model::new(&catalogue::fig4_9_three_flows()).unwrap();
        let cfg = HoldupRangeConfig::default();
        let r = holdup_range(&model, &cfg).unwrap();
        assert_eq!(r.families.len(), 1, "the three flows at 13.5 deg are one family");
        assert_eq!(r.start, (13.5, 3));
        assert_eq!((r.lo.kind, r.hi.kind), (EndKind::Fold, EndKind::HotLimit));
        let flows = model.solve().unwrap();
        let w3 = flows.solutions[2].scalars.w_top;
        let edge = holdup_phi_edge(&model, 6.6, (w3, 13.5), -1.0, &cfg.branch(&model)).unwrap();
        let fold = edge.fold.expect("a fold toward smaller phi");
        assert_eq!(fold.kind, FoldKind::Minimum);
        assert!(
            (fold.phi_deg - r.lo.phi_deg).abs() <= 2.0 * r.lo.tolerance_deg,
            "{fold:?} {:?}",
            r.lo
        );
        assert_eq!(r.hi.w_top, model.solver_record().w_range.1);
        assert!(r.hi.tolerance_deg <= 2.0 * cfg.end.x_tol * r.hi.phi_deg);
        assert!(r.lo.phi_deg < 13.5 && 13.5 < r.hi.phi_deg);
    }

    /// Fig 4.16's uphill flows (ζ = 180°) exist down to the horizontal bed: the family reaches
    /// the lowest φ searched, a grid end (the range may go on below), and ends above where it
    /// deepens without bound.
    #[test]
    fn fig4_16_range_reaches_the_grid_end() {
        let model = Model::new(&catalogue::fig4_16_uphill(2.12)).unwrap();
        let cfg = HoldupRangeConfig::default();
        let r = holdup_range(&model, &cfg).unwrap();
        assert_eq!(
            (r.lo.kind, r.lo.phi_deg),
            (EndKind::GridEnd, cfg.search.phi_min_deg)
        );
        assert_eq!(r.hi.kind, EndKind::HotLimit);
        assert!(r.hi.phi_deg > 2.12, "{:?}", r.hi);
        // The flow at the grid end is a flow of the scene there (its residual vanishes).
        let res = model
            .with_phi(r.lo.phi_deg)
            .unwrap()
            .residual_for_holdup(r.lo.w_top, r.m_t)
            .unwrap()
            .1
            .residual;
        assert!(res.abs() < 1e-6, "{res}");
    }

    #[test]
    fn holdup_range_refuses_a_w_top_scene_and_bad_settings() {
        let w_scene = catalogue::free_surface(0.5, 0.9, 10.0, 1e-3);
        let model = Model::new(&w_scene).unwrap();
        assert!(matches!(
            holdup_range(&model, &HoldupRangeConfig::default()),
            Err(RangeError::NeedsHoldup { .. })
        ));
        let model = Model::new(&catalogue::fig4_9_three_flows()).unwrap();
        let bad = HoldupRangeConfig {
            end_expansions: 0,
            ..HoldupRangeConfig::default()
        };
        assert!(matches!(
            holdup_range(&model, &bad),
            Err(RangeError::OutOfRange {
                name: "end_expansions",
                ..
            })
        ));
        let bad = HoldupRangeConfig {
            fold_tol: f64::NAN,
            ..HoldupRangeConfig::default()
        };
        assert!(matches!(
            holdup_range(&model, &bad),
            Err(RangeError::OutOfRange { name: "fold_tol", .. })
        ));
    }
}

/// Settings of [`top_range`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopRangeConfig {
    /// The continuation of the family of bases in (ln m, φ) (its `m_range` upper end is
    /// replaced by the scene's `flow.m_max`; `stop_at_first_fold` is not used).
    pub branch: PhiBranchConfig,
    /// Two flows at the scene's φ are on one traced family when its hold-up there agrees to
    /// this relative tolerance, > 0.
    pub same_flow_rel: f64,
    /// A family that ends (point budget, failing corrector) with its last this many points
    /// (at least 5) within 1e-4·max(1, φ) of each other approaches an asymptote in φ
    /// ([`EndKind::Asymptote`]), ≥ 2.
    pub stall_points: usize,
    /// An asymptote is then bracketed by the existence of a flow and bisected to this many
    /// times max(1, φ) (degrees), in [1e-12, 1e-2].
    pub asymptote_x_tol: f64,
}

impl TopRangeConfig {
    /// The continuation of [`PhiBranchConfig::default`] (at most 400 points), for every
    /// preset (its corrector tolerance is the accuracy of a fold); flows at the scene's φ one
    /// family within 1e-4 of their hold-up; an asymptote where the last 20 points stall,
    /// bisected by existence to 1e-4 (fast), 1e-6 (default), 1e-8 (accurate) times max(1, φ).
    pub fn preset(p: Preset) -> Self {
        TopRangeConfig {
            branch: PhiBranchConfig::default(),
            same_flow_rel: 1e-4,
            stall_points: 20,
            asymptote_x_tol: match p {
                Preset::Fast => 1e-4,
                Preset::Default => 1e-6,
                Preset::Accurate => 1e-8,
            },
        }
    }

    /// `OutOfRange` naming the first bad setting.
    ///
    /// # Errors
    /// [`RangeError::OutOfRange`] or [`RangeError::Branch`].
    pub fn validate(&self) -> Result<(), RangeError> {
        if !(self.same_flow_rel.is_finite() && self.same_flow_rel > 0.0) {
            return Err(out_of_range("same_flow_rel", self.same_flow_rel, "finite, > 0"));
        }
        if self.stall_points < 2 {
            return Err(out_of_range("stall_points", self.stall_points as f64, ">= 2"));
        }
        if !(1e-12..=1e-2).contains(&self.asymptote_x_tol) {
            return Err(out_of_range(
                "asymptote_x_tol",
                self.asymptote_x_tol,
                "[1e-12, 1e-2]",
            ));
        }
        self.branch.validate().map_err(|e| RangeError::Branch {
            start_deg: f64::NAN,
            source: Box::new(e),
        })
    }
}

impl Default for TopRangeConfig {
    /// [`TopRangeConfig::preset`] at [`Preset::Default`].
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// The span in φ of the last `n` points (at most as many as there are, at least 5) at the end
/// of `points` where `pt` lies, when it is below 1e-4·max(1, φ): the family stalls in φ
/// there (its hold-up grows while φ barely moves), and the span is how well the asymptote is
/// located.
fn stalled(points: &[PhiPoint], pt: PhiPoint, n: usize) -> Option<f64> {
    let n = n.min(points.len());
    if n < 5 {
        return None;
    }
    let tail = if points.first() == Some(&pt) {
        &points[..n]
    } else {
        &points[points.len() - n..]
    };
    let (lo, hi) = tail.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
        (a.min(q.phi_deg), b.max(q.phi_deg))
    });
    (hi - lo <= 1e-4 * pt.phi_deg.abs().max(1.0)).then_some(hi - lo)
}

/// One end of [`top_range`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopRangeEnd {
    /// The end (degrees).
    pub phi_deg: f64,
    /// What kind of end: [`EndKind::Fold`], [`EndKind::Vanishing`], [`EndKind::HoldupLimit`],
    /// [`EndKind::Packed`], [`EndKind::Asymptote`] or [`EndKind::GridEnd`].
    pub kind: EndKind,
    /// How well the end is located (degrees): the corrector tolerance at a fold, else the last
    /// continuation step in φ.
    pub tolerance_deg: f64,
    /// The hold-up of the flow at the end.
    pub m: f64,
}

/// The range in φ with a steady flow at a prescribed w_top ([`top_range`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TopRange {
    /// The lower end.
    pub lo: TopRangeEnd,
    /// The upper end.
    pub hi: TopRangeEnd,
    /// Every fold of the families traced.
    pub folds: Vec<PhiFold>,
    /// The scene's φ and the number of flows there.
    pub start: (f64, usize),
    /// Families traced (flows at the scene's φ on none traced before).
    pub families: usize,
    /// Solves spent bracketing asymptotes by the existence of a flow.
    pub solves: usize,
    /// Residual evaluations of the continuations.
    pub evaluations: usize,
}

/// The steady range in φ at the scene's prescribed w_top: every flow at the scene's φ, its
/// family of bases in (ln m, φ) followed both ways through its folds
/// ([`crate::branch::trace_phi_branch`]), and the ends the extremes of φ over the families,
/// each typed by where it lies: at a fold, or where a family leaves its box (the hold-up
/// falls below the smallest searched, reaches `flow.m_max`, the column packs, or the φ
/// interval ends). For the cold flows of Figs 4.6, 4.7, [`dense_limits`] gives the figures'
/// limits (φ_exist, φ_max, φ at β = 2).
///
/// # Errors
/// [`RangeError::NeedsTopTemperature`] for a hold-up scene; [`RangeError::Model`] when the
/// scene's φ has no flow (or the solve fails); [`RangeError::Branch`] when a continuation
/// fails, or ends by a failure other than packing.
pub fn top_range(model: &Model, cfg: &TopRangeConfig) -> Result<TopRange, RangeError> {
    let (w_top, m_max) = match model.target() {
        Target::TopTemperature { w_top, m_max } => (w_top, m_max),
        Target::Holdup(m_t) => return Err(RangeError::NeedsTopTemperature { m_t }),
    };
    cfg.validate()?;
    // The families are traced from the flows at the scene's φ or, where it has none, at the
    // nearest φ of a 1° grid that has (nearest first, below before above).
    let scene_phi = model.scene().flow.phi_deg;
    let (lo_deg, hi_deg) = cfg.branch.phi_range_deg;
    let grid = (1..=45).flat_map(|k| [scene_phi - f64::from(k), scene_phi + f64::from(k)]);
    let mut tried = 0;
    let mut start = None;
    for phi in std::iter::once(scene_phi)
        .chain(grid)
        .filter(|p| (lo_deg..=hi_deg).contains(p))
    {
        tried += 1;
        if let Some((_, flows)) = flows_or_none(model, phi)? {
            start = Some((phi, flows));
            break;
        }
    }
    let Some((phi0, flows)) = start else {
        return Err(RangeError::NoFlowOnGrid {
            step_deg: 1.0,
            points: tried,
            from_deg: lo_deg,
            to_deg: hi_deg,
        });
    };
    let model_err = |source| RangeError::Model {
        phi_deg: phi0,
        source,
    };
    let mut branch_cfg = cfg.branch;
    branch_cfg.m_range.1 = m_max.max(branch_cfg.m_range.0 * 2.0);
    let (m_lo, m_hi) = branch_cfg.m_range;
    let branch_err = |source| RangeError::Branch {
        start_deg: phi0,
        source: Box::new(source),
    };
    let mut traced: Vec<Vec<PhiPoint>> = Vec::new();
    let mut folds = Vec::new();
    let mut ends: Vec<(PhiPoint, TopRangeEnd)> = Vec::new();
    let mut evaluations = 0;
    for flow in &flows {
        let m = flow.scalars.m_t;
        let on_traced = traced.iter().any(|pts| {
            pts.windows(2).any(|w| {
                let (a, b) = (w[0], w[1]);
                (a.phi_deg - phi0) * (b.phi_deg - phi0) <= 0.0 && a.phi_deg != b.phi_deg && {
                    let t = (phi0 - a.phi_deg) / (b.phi_deg - a.phi_deg);
                    let lm = a.m.ln() + t * (b.m.ln() - a.m.ln());
                    (lm - m.ln()).abs() < cfg.same_flow_rel.max((b.m / a.m).ln().abs())
                }
            })
        });
        if on_traced {
            continue;
        }
        let (b, two) = trace_phi_branch(model.scene(), w_top, (m, phi0), &branch_cfg).map_err(branch_err)?;
        evaluations += b.evaluations;
        folds.extend(b.folds.iter().copied());
        // The two ends of the family in order of travel: the first and last points.
        if let (Some(&first), Some(&last)) = (b.points.first(), b.points.last()) {
            for (end, pt, next) in [
                (&two[0], first, b.points.get(1)),
                (&two[1], last, b.points.iter().rev().nth(1)),
            ] {
                let step = match (end, stalled(&b.points, pt, cfg.stall_points)) {
                    (
                        BranchEnd::MaxPoints
                        | BranchEnd::CorrectorFailed { .. }
                        | BranchEnd::ResidualFailed { .. },
                        Some(span),
                    ) => span,
                    _ => next.map_or(0.0, |q| (q.phi_deg - pt.phi_deg).abs()),
                };
                let kind = match *end {
                    // x is the hold-up of the point outside the box.
                    BranchEnd::LeftBox { x, .. } if x <= m_lo => EndKind::Vanishing,
                    BranchEnd::LeftBox { x, .. } if x >= m_hi => EndKind::HoldupLimit,
                    BranchEnd::LeftBox { .. } => EndKind::GridEnd,
                    BranchEnd::ResidualFailed {
                        error: Some(InclineError::ReachedPacking { .. }),
                        ..
                    } => EndKind::Packed,
                    // A closed family has no ends: its extremes of φ are folds.
                    BranchEnd::Closed => continue,
                    // The point budget ran out (or the corrector failed) with φ stalled: the
                    // family approaches an asymptote in φ (the base deepens without bound, the
                    // hold-up saturates).
                    BranchEnd::MaxPoints
                    | BranchEnd::CorrectorFailed { .. }
                    | BranchEnd::ResidualFailed { .. }
                        if stalled(&b.points, pt, cfg.stall_points).is_some() =>
                    {
                        EndKind::Asymptote
                    }
                    ref other => {
                        return Err(branch_err(crate::branch::end_error(
                            other.clone(),
                            ("m", "phi_deg"),
                            b.points.len(),
                            "an end of the range",
                        )));
                    }
                };
                ends.push((
                    pt,
                    TopRangeEnd {
                        phi_deg: pt.phi_deg,
                        kind,
                        tolerance_deg: step,
                        m: pt.m,
                    },
                ));
            }
        }
        traced.push(b.points);
    }
    let all = traced.iter().flatten();
    let lowest = all.clone().min_by(|a, b| a.phi_deg.total_cmp(&b.phi_deg));
    let highest = all.max_by(|a, b| a.phi_deg.total_cmp(&b.phi_deg));
    let (Some(&lowest), Some(&highest)) = (lowest, highest) else {
        return Err(model_err(InclineError::Indeterminate));
    };
    let tol = |phi: f64| branch_cfg.continuation.corrector.x_tol * phi.abs().max(1.0);
    // An extreme of φ at a family's end is that end; elsewhere it is a fold.
    let end_at = |pt: PhiPoint| -> TopRangeEnd {
        if let Some((_, e)) = ends.iter().find(|(p, _)| *p == pt) {
            return *e;
        }
        let fold = folds.iter().min_by(|a, b| {
            (a.phi_deg - pt.phi_deg)
                .abs()
                .total_cmp(&(b.phi_deg - pt.phi_deg).abs())
        });
        match fold {
            Some(f) => TopRangeEnd {
                phi_deg: f.phi_deg,
                kind: EndKind::Fold,
                tolerance_deg: tol(f.phi_deg),
                m: f.m,
            },
            None => TopRangeEnd {
                phi_deg: pt.phi_deg,
                kind: EndKind::Fold,
                tolerance_deg: tol(pt.phi_deg),
                m: pt.m,
            },
        }
    };
    let (mut lo, mut hi) = (end_at(lowest), end_at(highest));
    let mut solves = 0;
    for (end, dir) in [(&mut lo, -1.0), (&mut hi, 1.0)] {
        if end.kind == EndKind::Asymptote {
            solves += bracket_asymptote(model, end, dir, cfg)?;
        }
    }
    Ok(TopRange {
        lo,
        hi,
        folds,
        start: (phi0, flows.len()),
        families: traced.len(),
        evaluations,
        solves,
    })
}

/// An asymptote's φ bracketed by the existence of a flow: outward from the last continuation
/// point (which has a flow) by steps 1e-4·max(1, φ), doubling, to the first φ without one,
/// then bisected to `cfg.asymptote_x_tol`·max(1, φ). The end becomes the last φ with a flow,
/// its tolerance the final bracket's width. Returns the solves spent.
fn bracket_asymptote(
    model: &Model,
    end: &mut TopRangeEnd,
    dir: f64,
    cfg: &TopRangeConfig,
) -> Result<usize, RangeError> {
    let (lo_deg, hi_deg) = cfg.branch.phi_range_deg;
    let scale = end.phi_deg.abs().max(1.0);
    let mut inside = end.phi_deg;
    let mut step = 1e-4 * scale;
    let mut solves = 0;
    let mut outside = None;
    for _ in 0..40 {
        let phi = (inside + dir * step).clamp(lo_deg, hi_deg);
        if phi == inside {
            break;
        }
        solves += 1;
        if flows_or_none(model, phi)?.is_some() {
            inside = phi;
            step *= 2.0;
        } else {
            outside = Some(phi);
            break;
        }
    }
    let Some(mut outside) = outside else {
        // Flows up to the end of the φ box: the family's stall was not its end.
        end.kind = EndKind::GridEnd;
        end.phi_deg = inside;
        end.tolerance_deg = 0.0;
        return Ok(solves);
    };
    for _ in 0..60 {
        if (outside - inside).abs() <= cfg.asymptote_x_tol * scale {
            break;
        }
        let mid = 0.5 * (inside + outside);
        solves += 1;
        if flows_or_none(model, mid)?.is_some() {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    end.phi_deg = inside;
    end.tolerance_deg = (outside - inside).abs();
    Ok(solves)
}
