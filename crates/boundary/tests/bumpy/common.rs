//! Shared helpers.

use boundary::reference::bumpy::{Case, Options, Row};
use std::f64::consts::PI;

/// Relative tolerance of the brute-force integrals (each nested level).
pub const REF_TOL: f64 = 1e-10;

/// Tolerance rule for a closed form against the defining integral: the neglected terms are of
/// second order in the small parameters (slip/√T, σ̄∇u/√T, b₁₂) with an O(1) coefficient, plus
/// the reference's quadrature tolerance times 100 (two nested levels, five rates, cancellation
/// in the small tangential components measured against |M|).
pub fn allowed(case: &Case) -> f64 {
    case.slip.powi(2) + case.shear.powi(2) + case.b12.powi(2) + 100.0 * REF_TOL
}

/// The case used by several tests.
pub fn base() -> Case {
    Case {
        theta: PI / 6.0,
        alpha: 1.0,
        fractions: [1.0, 1.5, 0.5],
        b12: 0.0,
        t: 1.0,
        slip: 0.0,
        shear: 0.0,
        e_w: 0.9,
    }
}

/// Asserts every row within the tolerance rule.
pub fn check_rows(case: &Case, rows: &[Row]) {
    let tol = allowed(case);
    for r in rows {
        assert!(
            r.rel_dev <= tol,
            "{} {}: closed {:e}, reference {:e}, deviation {:e} > {:e}",
            r.case,
            r.rate,
            r.closed,
            r.reference,
            r.rel_dev,
            tol
        );
    }
}

/// Default reference options.
pub fn opts() -> Options {
    Options {
        rel_tol: REF_TOL,
        khat: true,
    }
}
