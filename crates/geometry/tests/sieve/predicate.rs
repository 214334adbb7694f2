//! The geometric predicate against the App. 1 limits (A1.3)–(A1.14) on dense grids.

use crate::{CASES, species};
use geometry::sieve::{Fibre, SpeciesMesh};
use std::f64::consts::FRAC_PI_2;

/// Compares `accessible` with `|φ| ≤ φ_m(u)` and with `|u − S_a/2| ≤ t_max(φ)` on an
/// `n × n` grid (positions over two cells, shifted to exercise periodicity), skipping
/// points within `band` of either boundary (tangency is decided by round-off there).
/// Returns (points compared, mismatches).
fn grid_check(sp: &SpeciesMesh, family: Fibre, n: usize, band: f64) -> (usize, usize) {
    let s_a = sp.mesh().along_spacing(family);
    let (mut compared, mut bad) = (0, 0);
    for i in 0..n {
        let u = -s_a + 2.0 * s_a * (i as f64 + 0.37) / n as f64;
        let pm = sp.phi_m(family, u).unwrap();
        for k in 0..n {
            let phi = -FRAC_PI_2 + std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
            let geo = sp.accessible(family, u, phi);
            // φ_m form, (A1.3), (A1.6), (A1.8), (A1.10).
            if (phi.abs() - pm).abs() > band {
                compared += 1;
                if geo != (phi.abs() < pm) {
                    bad += 1;
                }
            }
            // Inverse form, (A1.14): centred coordinate of u.
            let uc = (u.rem_euclid(s_a) - 0.5 * s_a).abs();
            let hl = sp.half_length(family, phi).unwrap();
            let near_phi_max = (phi.abs() - sp.phi_max()).abs() <= band;
            if (uc - hl).abs() > band * s_a && !near_phi_max {
                compared += 1;
                if geo != (uc < hl) {
                    bad += 1;
                }
            }
        }
    }
    (compared, bad)
}

#[test]
fn predicate_matches_appendix_1_limits_on_grid() {
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            // Band: 1e-12 rad, far above the ~1e-15 round-off of the tangency test.
            let (n, bad) = grid_check(&sp, f, 160, 1e-12);
            assert_eq!(bad, 0, "{} {:?}: {bad} of {n} grid points disagree", c.name, f);
            assert!(
                n > 160 * 160,
                "{}: grid too sparse after skipping the band",
                c.name
            );
        }
    }
}

#[test]
#[ignore = "dense grid; run with --ignored"]
fn predicate_matches_appendix_1_limits_dense() {
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            let (n, bad) = grid_check(&sp, f, 1500, 1e-12);
            assert_eq!(bad, 0, "{} {:?}: {bad} of {n}", c.name, f);
        }
    }
}

/// Locates the φ-boundary of the predicate by bisection at many positions and compares it
/// with φ_m(u). Rule: the tangency test decides `sin²φ ≤ x` with an absolute round-off of a
/// few ε, so the boundary moves by ~ε/(sin φ_m cos φ_m); allowed 64·ε/(sin φ_m cos φ_m)
/// (60 bisections resolve 2^-60·π/2 ≈ 1.4e-18, negligible).
#[test]
fn phi_boundary_located_by_bisection_matches_phi_m() {
    let mut worst: f64 = 0.0;
    let mut worst_ratio: f64 = 0.0;
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            let s_a = sp.mesh().along_spacing(f);
            for i in 1..200 {
                let u = s_a * i as f64 / 200.0;
                let pm = sp.phi_m(f, u).unwrap();
                assert!(pm <= sp.phi_max() + 1e-15, "{}: φ_m exceeds φ_max", c.name);
                if pm >= FRAC_PI_2 - 1e-12 {
                    // Whole half-range accessible: check just inside the plane.
                    assert!(sp.accessible(f, u, FRAC_PI_2 - 1e-9), "{}", c.name);
                    continue;
                }
                let (mut lo, mut hi) = (0.0, FRAC_PI_2);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if sp.accessible(f, u, m) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                let d = (0.5 * (lo + hi) - pm).abs();
                let tol = 64.0 * f64::EPSILON / (pm.sin() * pm.cos());
                worst = worst.max(d);
                worst_ratio = worst_ratio.max(d / tol);
                assert!(d <= tol, "{} {:?} u={u}: |Δφ| = {d:e} > {tol:e}", c.name, f);
                // Symmetry φ → −φ of the predicate.
                assert_eq!(sp.accessible(f, u, -0.5 * lo), sp.accessible(f, u, 0.5 * lo));
            }
        }
    }
    println!("largest |φ-boundary(bisection) − φ_m| = {worst:.3e} ({worst_ratio:.3} of the allowance)");
}

/// φ_max is the same for both families and equals asin(min(S_t, S_τ)/σ) (errata: text
/// after (5.51) and (7.39) gives asin(1/r_t) for τ-fibres). Each family's largest
/// accessible angle is found from the predicate alone, by bisection over φ of
/// "some position along the fibre is accessible" (sampled finely around the hole centre).
#[test]
fn phi_max_from_predicate_for_both_families() {
    for c in CASES {
        let sp = species(c);
        let expect = (c.s_t.min(c.s_tau)).min(1.0).asin();
        assert!((sp.phi_max() - expect).abs() < 4.0 * f64::EPSILON, "{}", c.name);
        for f in Fibre::ALL {
            let s_a = sp.mesh().along_spacing(f);
            let any =
                |phi: f64| (0..=400).any(|i| sp.accessible(f, s_a * (0.25 + 0.5 * i as f64 / 400.0), phi));
            let (mut lo, mut hi) = (0.0, FRAC_PI_2);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if any(m) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            let found = 0.5 * (lo + hi);
            // Bisection resolution 1.4e-18 plus round-off of the tangency test (~1e-15).
            assert!(
                (found - sp.phi_max()).abs() < 1e-12,
                "{} {:?}: {found} vs {}",
                c.name,
                f,
                sp.phi_max()
            );
            // Printed claim for τ-fibres: asin(1/r_t) = asin(S_t/σ), clamped to π/2.
            if f == Fibre::Tau && c.s_t > c.s_tau && c.s_tau < 1.0 {
                let printed = (c.s_t.min(1.0)).asin();
                assert!(
                    (printed - found).abs() > 1e-3,
                    "{}: printed φ_max would agree",
                    c.name
                );
            }
        }
    }
}

/// With σ above both spacings the contacts near the hole centre remain accessible for
/// every |φ| < φ_max, and (A1.14) gives t_max > 0 there.
#[test]
fn sigma_above_both_spacings_keeps_accessible_contacts() {
    for c in CASES.iter().filter(|c| c.s_t < 1.0 && c.s_tau < 1.0) {
        let sp = species(c);
        for f in Fibre::ALL {
            let s_a = sp.mesh().along_spacing(f);
            for k in 0..100 {
                let phi = sp.phi_max() * (k as f64 + 0.5) / 100.0;
                assert!(sp.half_length(f, phi).unwrap() > 0.0, "{}", c.name);
                assert!(sp.accessible(f, 0.5 * s_a, phi), "{} {:?} φ={phi}", c.name, f);
                assert!(!sp.accessible(f, 0.5 * s_a, sp.phi_max() + 1e-9));
            }
        }
    }
}
