//! Figs. 4.6, 4.7: the steady range in φ on a non-vibrating bumpy incline (α = 0, §4.5) against
//! the bumpiness θ and the restitution e = e_w: the smallest φ with a base (a fold of the branch
//! of bases), the φ of depth β = 2 and the largest φ of a cold flow.

use super::{DIGITS, E, MASS_TOL, err, fail, line_plot, verify};
use crate::figures::{FigureError, Table};
use incline::branch::{FoldKind, PhiBranchConfig, existence_edge};
use incline::{InclineError, Model, Scalars, Scene, catalogue};
use solve::root::{RootConfig, find_root};
use std::f64::consts::{FRAC_PI_6, PI};

/// Free-surface temperature of the "cold" flows used for the range limits: on the plateau
/// where β no longer depends on w_top (at φ = 13.5°, β changes by 1.6e-4 between w_top = 1e-3
/// and 1e-2; at φ = 6°, by 1.2e-3 between 1e-5 and 1e-3).
const W_COLD: f64 = 1e-3;
/// Step of the bracketing scan in φ (degrees) before the edges are refined.
const PHI_SCAN_STEP: f64 = 0.25;
/// Refinement tolerance of the edges (degrees).
const PHI_TOL: f64 = 1e-5;

/// Smallest hold-up of a base counted as a flow. The prescribed-w_top procedure also finds
/// bases inside the thin free-surface layer (depth ~1e-5, hold-up ~0.6 w_top², e.g. 6e-7 at
/// θ = 5π/12, φ = 14°; they persist up to φ = 22° there): artefacts of the relaxed free
/// surface ν = 1e-6, not flows. The dense flows near the lower edge hold 1e-2 (φ = 5.7°).
const M_MIN: f64 = 1e-3;

/// The cold flow at φ: the shallowest base of the prescribed-w_top procedure with hold-up at
/// least [`M_MIN`], or None.
/// With `check`, its energy balance and hold-up are verified (done for the flows the table
/// reports; near-surface bases of hold-up ~1e-4 balance only to ~1e-4 relative, and only
/// their existence is used).
fn cold_flow(
    id: &'static str,
    theta: f64,
    e: f64,
    phi: f64,
    check: bool,
) -> Result<Option<Scalars>, FigureError> {
    let model = Model::new(&cold_scene(theta, e, phi)).map_err(err(id))?;
    match model.solve() {
        Ok(f) => match f.solutions.iter().find(|s| s.scalars.m_t >= M_MIN) {
            Some(sol) => {
                if check {
                    verify(id, &model, sol, MASS_TOL)?;
                }
                Ok(Some(sol.scalars))
            }
            None => Ok(None),
        },
        Err(InclineError::NoBase { .. }) => Ok(None),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// Inclination offset (degrees) at which the fold φ_exist is confirmed by the §4.5 procedure
/// itself: no base at φ_exist − δ, two at φ_exist + δ (their hold-ups then differ by a factor
/// ~2, which the column scan resolves).
const EDGE_PROBE: f64 = 1e-3;

/// The scene of the cold flows at (θ, e, φ).
fn cold_scene(theta: f64, e: f64, phi: f64) -> Scene {
    catalogue::free_surface(theta, e, phi, W_COLD)
}

/// Number of bases of the §4.5 procedure at free-surface temperature [`W_COLD`] (every base,
/// whatever its hold-up).
fn base_count(id: &'static str, theta: f64, e: f64, phi: f64) -> Result<usize, FigureError> {
    match Model::new(&cold_scene(theta, e, phi)).map_err(err(id))?.solve() {
        Ok(f) => Ok(f.solutions.len()),
        Err(InclineError::NoBase { .. }) => Ok(0),
        Err(e) => Err(FigureError::compute(id, e)),
    }
}

/// The limits of the steady range at (θ, e): φ_exist, φ_β2, φ_max (degrees) and the hold-up
/// of the base at φ_exist.
///
/// φ_exist is a fold of the branch of cold bases in (ln m, φ): the dense base and a base
/// inside the free-surface layer merge there and no base exists below. It is found by
/// pseudo-arclength continuation from the first scan point with a cold flow toward smaller φ
/// ([`existence_edge`]), then confirmed by the §4.5 procedure at φ_exist ± [`EDGE_PROBE`].
/// φ_max is not a fold (the base depth diverges as φ → φ_max; docs/parts/continuation.md), so
/// it stays a bisection of the existence of a cold flow; φ_β2 is Brent on β(φ) − 2.
fn phi_limits(id: &'static str, theta: f64, e: f64) -> Result<[f64; 4], FigureError> {
    let mut scan: Vec<(f64, Option<Scalars>)> = Vec::new();
    let mut phi = PHI_SCAN_STEP;
    // Scan up to the first φ without a base after one with a base (bounded by 45°).
    while phi <= incline::scene::MAX_PHI_DEG {
        let f = cold_flow(id, theta, e, phi, false)?;
        let stop = f.is_none() && scan.iter().any(|s| s.1.is_some());
        scan.push((phi, f));
        if stop {
            break;
        }
        phi += PHI_SCAN_STEP;
    }
    let first = scan.iter().position(|s| s.1.is_some());
    let last = scan.iter().rposition(|s| s.1.is_some());
    let (Some(first), Some(last)) = (first, last) else {
        return Err(fail(
            id,
            format!("no steady flow at theta = {theta}, e = {e} for phi up to 45 deg"),
        ));
    };
    if last + 1 >= scan.len() {
        return Err(fail(
            id,
            format!("steady flows up to 45 deg at theta = {theta}, e = {e}"),
        ));
    }
    if scan[first..=last].iter().any(|s| s.1.is_none()) {
        return Err(fail(
            id,
            format!("the steady range at theta = {theta}, e = {e} has a gap"),
        ));
    }
    // Lower edge: the fold of the branch of bases, followed from the first cold flow.
    let (phi0, m0) = match &scan[first] {
        (p, Some(s)) => (*p, s.m_t),
        _ => return Err(fail(id, "no cold flow at the first scan point".into())),
    };
    let (fold, _) = existence_edge(
        &cold_scene(theta, e, phi0),
        W_COLD,
        (m0, phi0),
        &PhiBranchConfig::default(),
    )
    .map_err(|er| {
        fail(
            id,
            format!("lower existence edge at theta = {theta}, e = {e}: {er}"),
        )
    })?;
    let exist_min = fold.phi_deg;
    let lo_out = if first == 0 { 0.0 } else { scan[first - 1].0 };
    if !(fold.kind == FoldKind::Minimum && exist_min > lo_out && exist_min < phi0) {
        return Err(fail(
            id,
            format!(
                "lower edge {fold:?} is not a minimum of phi between the scan points {lo_out} and {phi0}"
            ),
        ));
    }
    let below = base_count(id, theta, e, exist_min - EDGE_PROBE)?;
    let above = base_count(id, theta, e, exist_min + EDGE_PROBE)?;
    if !(below == 0 && above >= 2) {
        return Err(fail(
            id,
            format!(
                "fold at phi = {exist_min}: {below} bases {EDGE_PROBE} deg below (want 0), {above} above (want >= 2)"
            ),
        ));
    }
    let cfg = RootConfig {
        x_tol: PHI_TOL,
        f_tol: 0.0,
        max_iterations: 100,
    };
    // Upper edge: a bracketed root of the existence indicator ±1 (bisection to PHI_TOL).
    let mut indicator = |p: f64| -> Result<f64, FigureError> {
        Ok(if cold_flow(id, theta, e, p, false)?.is_some() {
            1.0
        } else {
            -1.0
        })
    };
    let phi_max = find_root(&mut indicator, scan[last].0, scan[last + 1].0, &cfg)
        .map_err(|e| fail(id, format!("upper existence edge: {e}")))?
        .x;
    // β = 2: Brent on β(φ) − 2 between the scan points that bracket it.
    let betas: Vec<(f64, f64)> = scan[first..=last]
        .iter()
        .filter_map(|(p, s)| s.map(|s| (*p, s.beta)))
        .collect();
    let beta2 = match betas.iter().position(|b| b.1 >= 2.0) {
        Some(0) => exist_min,
        Some(k) => {
            find_root(
                |p| -> Result<f64, FigureError> {
                    cold_flow(id, theta, e, p, false)?
                        .map(|s| s.beta - 2.0)
                        .ok_or_else(|| fail(id, format!("no cold flow at phi = {p} inside the range")))
                },
                betas[k - 1].0,
                betas[k].0,
                &RootConfig { x_tol: 1e-8, ..cfg },
            )
            .map_err(|e| fail(id, format!("beta = 2: {e}")))?
            .x
        }
        None => {
            return Err(fail(
                id,
                format!("no cold flow of depth 2 at theta = {theta}, e = {e}"),
            ));
        }
    };
    // The flows the table reports satisfy the energy balance and hold-up.
    cold_flow(id, theta, e, beta2, true)?;
    cold_flow(id, theta, e, scan[last].0, true)?;
    Ok([exist_min, beta2, phi_max, fold.m])
}

fn limits_table(
    id: &'static str,
    title: &'static str,
    xname: &'static str,
    xs: &[f64],
    at: impl Fn(f64) -> (f64, f64),
    params: Vec<(&'static str, String)>,
    x_label: &str,
) -> Result<Table, FigureError> {
    let mut rows = Vec::new();
    for &x in xs {
        let (theta, e) = at(x);
        let l = phi_limits(id, theta, e)?;
        rows.push(vec![x, l[0], l[1], l[2], l[3]]);
    }
    Ok(Table {
        id,
        title,
        equations: "(4.8), (4.9) with +chi^2, (4.12), (4.19)-(4.22) corrected at alpha = 0; free-surface w prescribed",
        parameters: params,
        columns: vec![
            xname,
            "phi_exist_deg",
            "phi_beta2_deg",
            "phi_max_deg",
            "m_at_phi_exist",
        ],
        rows,
        // φ_exist is a fold (quadratic in the arclength: converged far below 1e-6 relative);
        // φ_max is bisected to PHI_TOL = 1e-5 deg (~1e-6 relative): 6 digits.
        significant_digits: DIGITS,
        zero_floor: 1e-300,
        plot: line_plot(
            &[
                (2, "phi at beta = 2 (lower curve)"),
                (3, "phi_max (upper curve)"),
                (1, "smallest phi with a base (fold)"),
            ],
            x_label,
            "phi (deg)",
        ),
    })
}

fn limit_params(extra: (&'static str, String)) -> Vec<(&'static str, String)> {
    vec![
        ("alpha", "0".into()),
        extra,
        ("w_top of the cold flows", W_COLD.to_string()),
        ("bracketing scan in phi (deg)", PHI_SCAN_STEP.to_string()),
        (
            "phi_exist",
            format!(
                "fold of the branch of bases in (ln m, phi) (incline::branch::existence_edge), confirmed by 0 bases at -{EDGE_PROBE} deg and 2 at +{EDGE_PROBE} deg"
            ),
        ),
        (
            "phi_max",
            format!(
                "bisection of the existence of a cold flow to {PHI_TOL} deg (an asymptote: the base depth diverges, not a fold)"
            ),
        ),
        ("m_max searched", "100".into()),
        (
            "smallest hold-up counted as a flow in the scan",
            M_MIN.to_string(),
        ),
    ]
}

const FIG46_THETA: [f64; 7] = [
    PI / 12.0,
    PI / 8.0,
    PI / 6.0,
    PI / 4.0,
    PI / 3.0,
    5.0 * PI / 12.0,
    PI / 2.0,
];

pub(super) fn fig4_6() -> Result<Table, FigureError> {
    limits_table(
        "fig4_6",
        "Steady range of phi against bumpiness, alpha = 0",
        "theta",
        &FIG46_THETA,
        |th| (th, E),
        limit_params(("e = e_w", E.to_string())),
        "bumpiness theta (rad)",
    )
}

/// The text's range at θ = π/6, e = e_w = 0.9: 6.36°–15.87°.
const TEXT_RANGE: (f64, f64) = (6.36, 15.87);

/// "The area between the curves … corresponds to the values of φ and θ for which steady,
/// fully developed flows are possible"; "As θ increases … the angle of inclination φ must
/// increase": both curves rise with θ. At θ = π/6 the upper limit is the text's 15.87° to
/// 0.1° (its last digit and our edge definition; the lower limit differs, docs/validation).
pub(super) fn check_fig4_6(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_6";
    check_limits(id, t)?;
    for col in ["phi_beta2_deg", "phi_max_deg"] {
        let v = t.values(col);
        if !v.windows(2).all(|p| p[1] > p[0]) {
            return Err(fail(id, format!("{col} does not rise with theta: {v:?}")));
        }
    }
    let row = t
        .rows
        .iter()
        .find(|r| (r[0] - FRAC_PI_6).abs() < 1e-12)
        .ok_or_else(|| fail(id, "no row at theta = pi/6".into()))?;
    if (row[3] - TEXT_RANGE.1).abs() > 0.1 {
        return Err(fail(
            id,
            format!("phi_max at theta = pi/6 is {}, text {}", row[3], TEXT_RANGE.1),
        ));
    }
    Ok(())
}

/// Common: φ_exist ≤ φ_β2 < φ_max.
fn check_limits(id: &'static str, t: &Table) -> Result<(), FigureError> {
    for r in &t.rows {
        if !(r[1] <= r[2] && r[2] < r[3]) {
            return Err(fail(
                id,
                format!("limits out of order at {}: {:?}", r[0], &r[1..4]),
            ));
        }
    }
    Ok(())
}

const FIG47_E: [f64; 7] = [0.80, 0.84, 0.88, 0.90, 0.92, 0.94, 0.96];

pub(super) fn fig4_7() -> Result<Table, FigureError> {
    limits_table(
        "fig4_7",
        "Steady range of phi against e = e_w, alpha = 0, theta = pi/6",
        "e",
        &FIG47_E,
        |e| (FRAC_PI_6, e),
        limit_params(("theta", "pi/6 (sigma/d = 1)".into())),
        "e = e_w",
    )
}

/// "As the flow becomes more dissipative (i.e. as e = e_w decreases), the range of
/// inclinations at which steady fully developed flows are possible generally increases" and
/// "as e = e_w decreases, the energy supplied by both gravity and slip work must increase":
/// φ_max rises and the range φ_max − φ_β2 widens as e falls; φ_max at e = 0.9 is the text's.
pub(super) fn check_fig4_7(t: &Table) -> Result<(), FigureError> {
    let id = "fig4_7";
    check_limits(id, t)?;
    let v = t.values("phi_max_deg");
    if !v.windows(2).all(|p| p[1] < p[0]) {
        return Err(fail(id, format!("phi_max does not fall as e rises: {v:?}")));
    }
    let width: Vec<f64> = t.rows.iter().map(|r| r[3] - r[2]).collect();
    if !width.windows(2).all(|p| p[1] < p[0]) {
        return Err(fail(
            id,
            format!("the range phi_max - phi_beta2 does not widen as e falls: {width:?}"),
        ));
    }
    let row = t
        .rows
        .iter()
        .find(|r| (r[0] - E).abs() < 1e-12)
        .ok_or_else(|| fail(id, "no row at e = 0.9".into()))?;
    if (row[3] - TEXT_RANGE.1).abs() > 0.1 {
        return Err(fail(
            id,
            format!("phi_max at e = 0.9 is {}, text {}", row[3], TEXT_RANGE.1),
        ));
    }
    Ok(())
}
