//! Foundation figures: reference tables of the cap functions and transfer rates, and the
//! bumpy-wall energy supply and dissipation against bumpiness.

use super::{Figure, FigureError, Table};
use geometry::Cap;
use std::f64::consts::PI;

pub(super) fn figures() -> Vec<Figure> {
    vec![Figure {
        id: "cap_functions",
        group: "foundation",
        caption: "Cap functions I, J, K, H, X, Y (eqs. (3.20)-(3.22), (3.27), (3.28), (3.32) corrected) \
                  and the coefficients of the tensor T (3.25), on a grid of R and theta.",
        compute: cap_functions,
        check: check_cap_functions,
    }]
}

const CAP_R: [f64; 12] = [-0.999, -0.9, -0.5, -1e-3, -1e-9, 0.0, 1e-9, 1e-3, 0.5, 2.0, 10.0, 1e3];
const CAP_THETA: [f64; 5] = [1e-3, PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0];

fn cap_functions() -> Result<Table, FigureError> {
    let id = "cap_functions";
    let mut rows = Vec::new();
    for &theta in &CAP_THETA {
        let cap = Cap::new(theta).map_err(|e| FigureError::compute(id, e))?;
        for &r in &CAP_R {
            let f = cap.functions(r).map_err(|e| FigureError::compute(id, e))?;
            rows.push(vec![r, theta, f.i, f.j, f.k, f.h, f.x, f.y, f.t_tan, f.t_norm]);
        }
    }
    Ok(Table {
        id,
        title: "Cap functions of the bumpy wall",
        equations: "(3.20)-(3.22), (3.25), (3.27), (3.28), (3.32) corrected; see docs/errata.md",
        parameters: vec![("method", "geometry::Cap::functions (automatic method)".into())],
        columns: vec!["R", "theta", "I", "J", "K", "H", "X", "Y", "T_tan", "T_norm"],
        rows,
        // The functions are accurate to 1e-12 relative (tested against an mpmath table), so ten
        // significant digits are stable across platforms.
        significant_digits: 10,
        zero_floor: 1e-280,
        plot: None,
    })
}

/// Each tabulated value agrees with the adaptive quadrature of its defining Q-integral, and
/// I is continuous across R = 0.
fn check_cap_functions(t: &Table) -> Result<(), FigureError> {
    let id = "cap_functions";
    let fail = |reason: String| FigureError::Check { figure: id, reason };
    for row in &t.rows {
        let (r, theta) = (row[0], row[1]);
        let cap = Cap::new(theta).map_err(|e| FigureError::compute(id, e))?;
        let q = cap.functions_by_quadrature(r, 1e-13).map_err(|e| FigureError::compute(id, e))?;
        let pairs = [
            ("I", row[2], q.i, q.i.abs()),
            ("J", row[3], q.j, q.j.abs()),
            ("K", row[4], q.k, q.k_scale),
            ("H", row[5], q.h, q.h_scale),
            ("X", row[6], q.x, q.x.abs()),
            ("Y", row[7], q.y, q.y.abs()),
            ("T_tan", row[8], q.t_tan, q.t_tan.abs()),
            ("T_norm", row[9], q.t_norm, q.t_norm.abs()),
        ];
        for (name, v, reference, scale) in pairs {
            // Quadrature tolerance 1e-13 times a safety factor of 100.
            if (v - reference).abs() > 1e-11 * scale {
                return Err(fail(format!(
                    "{name}(R = {r}, theta = {theta}) = {v} but its defining integral gives {reference}"
                )));
            }
        }
        let (below, above) = (
            cap.functions(-1e-15).map_err(|e| FigureError::compute(id, e))?,
            cap.functions(1e-15).map_err(|e| FigureError::compute(id, e))?,
        );
        if (below.i - above.i).abs() > 1e-13 * above.i {
            return Err(fail(format!("I jumps across R = 0 at theta = {theta}: {} vs {}", below.i, above.i)));
        }
    }
    Ok(())
}
