//! Figs. 4.6, 4.7: the steady range in φ on a non-vibrating bumpy incline (α = 0, §4.5) against
//! the bumpiness θ and the restitution e = e_w: the smallest φ with a base (a fold of the branch
//! of bases), the φ of depth β = 2 and the largest φ of a cold flow.

use super::{DIGITS, E, MASS_TOL, err, fail, line_plot, verify};
use crate::figures::{FigureError, Table};
use incline::range::{self, DenseRangeConfig};
use incline::{Model, Scene, catalogue};
use std::f64::consts::{FRAC_PI_6, PI};

/// Free-surface temperature of the "cold" flows used for the range limits: on the plateau
/// where β no longer depends on w_top (at φ = 13.5°, β changes by 1.6e-4 between w_top = 1e-3
/// and 1e-2; at φ = 6°, by 1.2e-3 between 1e-5 and 1e-3).
const W_COLD: f64 = 1e-3;
/// The scene of the cold flows at (θ, e, φ).
fn cold_scene(theta: f64, e: f64, phi: f64) -> Scene {
    catalogue::free_surface(theta, e, phi, W_COLD)
}

/// The limits of the steady range at (θ, e) ([`range::dense_limits`]: φ_exist, a fold of the
/// branch of cold bases; φ_β2, Brent on β(φ) − 2; φ_max, bisection of the existence of a cold
/// flow), in degrees, and the hold-up of the base at φ_exist. The flows the table reports
/// (at φ_β2 and the last scan point with a cold flow) satisfy the energy balance and the
/// hold-up ([`verify`]; near-surface bases of hold-up ~1e-4 balance only to ~1e-4 relative,
/// and only their existence is used).
fn phi_limits(id: &'static str, theta: f64, e: f64, cfg: &DenseRangeConfig) -> Result<[f64; 4], FigureError> {
    let model = Model::new(&cold_scene(theta, e, cfg.scan_step_deg)).map_err(err(id))?;
    let l = range::dense_limits(&model, cfg)
        .map_err(|er| fail(id, format!("steady range at theta = {theta}, e = {e}: {er}")))?;
    for phi in [l.depth.phi_deg, l.last_scan_deg] {
        let flow = range::dense_flow(&model, phi, cfg.m_min).map_err(|er| FigureError::compute(id, er))?;
        let Some((m, sol)) = flow else {
            return Err(fail(id, format!("no cold flow at phi = {phi} inside the range")));
        };
        verify(id, &m, &sol, MASS_TOL)?;
    }
    Ok([l.exist.phi_deg, l.depth.phi_deg, l.max.phi_deg, l.fold.m])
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
    let cfg = DenseRangeConfig::default();
    let mut rows = Vec::new();
    for &x in xs {
        let (theta, e) = at(x);
        let l = phi_limits(id, theta, e, &cfg)?;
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
        // φ_max is bisected to x_tol = 1e-5 (DenseRangeConfig) (~1e-6 relative): 6 digits.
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
    let cfg = DenseRangeConfig::default();
    let (scan_step, probe, tol, m_min) = (cfg.scan_step_deg, cfg.fold_probe_deg, cfg.edge.x_tol, cfg.m_min);
    vec![
        ("alpha", "0".into()),
        extra,
        ("w_top of the cold flows", W_COLD.to_string()),
        ("bracketing scan in phi (deg)", scan_step.to_string()),
        (
            "phi_exist",
            format!(
                "fold of the branch of bases in (ln m, phi) (incline::branch::existence_edge), confirmed by 0 bases at -{probe} deg and 2 at +{probe} deg"
            ),
        ),
        (
            "phi_max",
            format!(
                "bisection of the existence of a cold flow to {tol} deg (an asymptote: the base depth diverges, not a fold)"
            ),
        ),
        ("m_max searched", "100".into()),
        (
            "smallest hold-up counted as a flow in the scan",
            m_min.to_string(),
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
