//! The steady range in φ of a scene at its hold-up: where a request at an impossible
//! inclination is told what inclinations would work (a walk of [`Model::solve`] over φ by
//! cheap updates, [`Model::with_phi`]).

use crate::Model;
use crate::scene::MAX_PHI_DEG;

/// Grid spacing (degrees) of the walk over (0, 45].
pub const GRID_STEP_DEG: f64 = 1.0;
/// Bisection tolerance (degrees) on each end of the range.
pub const TOLERANCE_DEG: f64 = 0.01;

/// The inclinations at which the scene, with its hold-up and every other value unchanged,
/// has a steady flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyRange {
    /// Smallest φ (degrees) with a steady flow, to [`TOLERANCE_DEG`].
    pub lo: f64,
    /// Largest φ (degrees) with a steady flow, to [`TOLERANCE_DEG`].
    pub hi: f64,
}

/// True when the model at inclination `phi_deg` (a cheap update, [`Model::with_phi`]) has at
/// least one steady flow.
pub fn has_steady_flow(model: &Model, phi_deg: f64) -> bool {
    model.with_phi(phi_deg).and_then(|m| m.solve()).is_ok()
}

/// Bisection between `good` (has a flow) and `bad` (has none), to [`TOLERANCE_DEG`]; returns
/// the last good φ.
fn refine(model: &Model, mut good: f64, mut bad: f64) -> f64 {
    // |good − bad| halves each pass: at most log2(GRID_STEP/TOL) + 1 = 8 passes.
    for _ in 0..64 {
        if (good - bad).abs() <= TOLERANCE_DEG {
            break;
        }
        let mid = 0.5 * (good + bad);
        if has_steady_flow(model, mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// The steady range of φ in (0, 45] degrees around `phi_deg` (a φ without a steady flow)
/// for the scene's hold-up: the nearest φ with a flow on a [`GRID_STEP_DEG`] grid on either
/// side of `phi_deg`, a walk in [`GRID_STEP_DEG`] steps to both ends of that interval, and
/// bisection of each end to [`TOLERANCE_DEG`]. `None` when no grid point has a steady flow.
/// A range narrower than the grid step can be missed; of several disjoint intervals the
/// nearest is reported.
pub fn steady_range(model: &Model, phi_deg: f64) -> Option<SteadyRange> {
    let n = (MAX_PHI_DEG / GRID_STEP_DEG).round() as usize;
    let inside = |p: f64| p > 0.0 && p <= MAX_PHI_DEG;
    // Nearest grid point with a flow, alternating below and above (at most 2n solves).
    let mut found = None;
    'search: for k in 1..=n {
        for p in [
            phi_deg - k as f64 * GRID_STEP_DEG,
            phi_deg + k as f64 * GRID_STEP_DEG,
        ] {
            if inside(p) && has_steady_flow(model, p) {
                found = Some(p);
                break 'search;
            }
        }
    }
    let ok = found?;
    // Walk to each end (at most n steps each), then bisect between the last good and the
    // first bad grid point; at the ends of (0, 45] the end itself is reported.
    let end = |dir: f64| {
        let mut good = ok;
        for _ in 0..n {
            let next = good + dir * GRID_STEP_DEG;
            if !inside(next) {
                let edge = if dir > 0.0 { MAX_PHI_DEG } else { TOLERANCE_DEG };
                return if has_steady_flow(model, edge) {
                    edge
                } else {
                    refine(model, good, edge)
                };
            }
            if !has_steady_flow(model, next) {
                return refine(model, good, next);
            }
            good = next;
        }
        good
    };
    let lo = end(-1.0);
    let hi = end(1.0);
    Some(SteadyRange { lo, hi })
}
