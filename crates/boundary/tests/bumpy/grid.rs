//! Closed forms (3.23), (3.30), (3.31) against the defining integral (3.9): a fast subset and
//! the full grid (ignored; also `reference::bumpy::verification_grid` for `cargo xtask verify`).

use crate::common::{allowed, base, check_rows, opts};
use boundary::reference::bumpy::{Case, grid_cases, neglect_orders};
use std::f64::consts::PI;

/// Exact regime (no slip, no gradient, diagonal B): the closed forms are exact, so they agree
/// to the quadrature tolerance; plus one case per small parameter and the extreme R ends.
#[test]
fn fast_subset() {
    let b = base();
    let cases = [
        b,
        Case {
            theta: PI / 2.0 - 0.01,
            fractions: [2.0, 0.0, 1.0],
            t: 0.01,
            alpha: 2.0,
            ..b
        }, // R → −1
        Case {
            theta: PI / 12.0,
            fractions: [0.0, 3.0, 0.0],
            t: 0.01,
            alpha: 2.0,
            ..b
        }, // R = 1200
        Case { b12: 0.02, ..b },
        Case { slip: 0.02, ..b },
        Case {
            shear: 0.02,
            theta: PI / 3.0,
            ..b
        },
        Case {
            alpha: 0.0,
            shear: 0.02,
            slip: 0.02,
            ..b
        },
    ];
    for c in &cases {
        check_rows(c, &c.rows(&opts()).unwrap());
    }
}

/// The deviation in the first case of `fast_subset` is at the quadrature level, not merely
/// within the second-order allowance.
#[test]
fn exact_regime_is_exact() {
    let c = base();
    for r in c.rows(&opts()).unwrap() {
        // Zero slip/gradient, diagonal B: nothing is neglected. 100 × the reference tolerance.
        assert!(r.rel_dev < 100.0 * crate::common::REF_TOL, "{r:?}");
    }
}

/// Observed orders of the neglected terms (ε = 0.08 and 0.04): second order or higher, except
/// where a component is exact (deviation at round-off, order meaningless).
#[test]
#[ignore = "about 20 s; run with --ignored"]
fn neglected_terms_are_second_order() {
    for o in neglect_orders().unwrap() {
        println!(
            "{:>6} {:.3e} {:.3e} order {:.2}   {}",
            o.rate, o.dev_eps, o.dev_half, o.order, o.case
        );
        if o.dev_eps > 1e-10 {
            // ≥ 2 up to the 1/ε contamination of the next order: log₂ ratio > 1.8.
            assert!(o.order > 1.8, "{o:?}");
        }
    }
}

/// The full grid of `docs/parts/bumpy.md`.
#[test]
#[ignore = "about a minute; run with --ignored (xtask verify tabulates these rows, unasserted)"]
fn full_grid() {
    let mut worst: std::collections::BTreeMap<&str, (f64, f64, String)> = Default::default();
    for c in grid_cases() {
        let rows = c.rows(&opts()).unwrap();
        check_rows(&c, &rows);
        for r in rows {
            let e = worst.entry(r.rate).or_insert((0.0, 0.0, String::new()));
            let ratio = r.rel_dev / allowed(&c);
            if r.rel_dev > e.0 {
                *e = (r.rel_dev, ratio.max(e.1), r.case.clone());
            } else if ratio > e.1 {
                e.1 = ratio;
            }
        }
    }
    for (k, (d, ratio, case)) in worst {
        println!("{k:>6}: largest deviation {d:.3e} (largest deviation/allowance {ratio:.3}) at {case}");
    }
}
