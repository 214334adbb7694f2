//! Independent brute-force evaluations of the defining integrals of the transfer rates.
//!
//! These are slow and exact to quadrature tolerance; they exist so that tests, `cargo xtask
//! verify` and sceptical users can check every closed form against the integral it came from.

pub mod bumpy;
pub mod gauss;
pub mod sieve;

use crate::BoundaryError;
use geometry::quad;
use std::cell::Cell;

/// ∫_{x0}^{x1} ∫_{y0(x)}^{y1(x)} f(x, y) dy dx by nested adaptive Gauss–Kronrod, each level to
/// relative tolerance `rel_tol` (absolute floor `abs_tol`).
pub fn nested<F, Y>(
    mut f: F,
    x0: f64,
    x1: f64,
    y_range: Y,
    rel_tol: f64,
    abs_tol: f64,
) -> Result<f64, BoundaryError>
where
    F: FnMut(f64, f64) -> Result<f64, BoundaryError>,
    Y: Fn(f64) -> (f64, f64),
{
    let failure: Cell<Option<BoundaryError>> = Cell::new(None);
    let outer = quad::adaptive(
        |x| {
            let (y0, y1) = y_range(x);
            if y1 <= y0 {
                return 0.0;
            }
            let inner = quad::adaptive(
                |y| match f(x, y) {
                    Ok(v) => v,
                    Err(e) => {
                        failure.set(Some(e));
                        0.0
                    }
                },
                y0,
                y1,
                abs_tol,
                rel_tol,
                2000,
            );
            match inner {
                Ok(e) => e.value,
                Err(e) => {
                    failure.set(Some(e.into()));
                    0.0
                }
            }
        },
        x0,
        x1,
        abs_tol,
        rel_tol,
        2000,
    );
    if let Some(e) = failure.take() {
        return Err(e);
    }
    Ok(outer?.value)
}

/// One comparison of a closed form with its defining integral (a row of `cargo xtask verify`).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The case (geometry, vibration, temperature, slip, gradient).
    pub case: String,
    /// The rate or component, e.g. `"M_N"` or `"F t-fibres"`.
    pub rate: &'static str,
    /// The closed form.
    pub closed: f64,
    /// The brute-force evaluation of the defining integral.
    pub reference: f64,
    /// |closed − reference| / scale, scale = the size of the rate (the norm of the reference
    /// vector for components of a momentum rate; 0 when both vanish).
    pub rel_dev: f64,
}
