//! The reduced φ-integration (A1.12)–(A1.15) against brute force built on the predicate,
//! and the open-area fraction of (5.20) by Monte Carlo.

use crate::{CASES, species};
use geometry::quad::{Preset, Quadrature};
use geometry::sieve::reference::{
    accessible_length, contact_measure_by_geometry, contact_measure_by_mc, open_area_fraction_by_mc,
};
use geometry::sieve::{Fibre, SieveMesh};

type Integrand = (&'static str, fn(f64) -> f64);

/// Even integrands of the rates (5.29), (5.47), (5.48) at Φ = 0, and an uneven one to
/// exercise the symmetrisation of `contact_measure`.
const INTEGRANDS: &[Integrand] = &[
    ("1", |_| 1.0),
    ("cos", |p| p.cos()),
    ("cos^3", |p| p.cos().powi(3)),
    ("sin^2 cos", |p| p.sin().powi(2) * p.cos()),
    ("(1+0.7cos^2)^1.5", |p| (1.0 + 0.7 * p.cos().powi(2)).powf(1.5)),
    ("uneven cos(1+sin)", |p| p.cos() * (1.0 + p.sin())),
];

/// The reduced form, `prefactor · ∫_0^{φmax} F (1 − r sin φ)`, equals the brute-force cell
/// integral `σ/(2 S_t S_τ) ∫∫ 1_acc F dφ dt` for every regime and both families.
/// Rule: brute force is adaptive to rel 1e-10 and the reduced form adaptive to ≈1e-13, so
/// allow 10 × 1e-10 relative.
#[test]
fn reduced_integral_matches_brute_force_cell_integral() {
    brute_force_check(&[4, 5], 32);
}

#[test]
#[ignore = "all integrands, finer position scan; run with --ignored"]
fn reduced_integral_matches_brute_force_all_integrands() {
    brute_force_check(&[0, 1, 2, 3, 4, 5], 256);
}

fn brute_force_check(which: &[usize], cells: usize) {
    let q = Quadrature::new(geometry::quad::Rule::Adaptive {
        abs_tol: 1e-300,
        rel_tol: 1e-13,
        max_intervals: 500,
    })
    .unwrap();
    let mut worst: f64 = 0.0;
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            for &(name, g) in which.iter().map(|&i| &INTEGRANDS[i]) {
                let reduced = sp.contact_measure(f, &q, g).unwrap();
                let brute = contact_measure_by_geometry(&sp, f, g, 1e-10, cells)
                    .unwrap()
                    .value;
                let rel = (reduced - brute).abs() / brute.abs();
                worst = worst.max(rel);
                assert!(
                    rel < 1e-9,
                    "{} {:?} F={name}: reduced {reduced} brute {brute} rel {rel:e}",
                    c.name,
                    f
                );
                // Printed (A1.15): Z = ∫ F (S_t − σ sin φ)/2 dφ, i.e. ¼ of 2∫F(S_t − σ sin φ).
                let s_a = sp.mesh().along_spacing(f);
                let printed = sp.phi_integral(f, &q, |p| 0.5 * (g(p) + g(-p))).unwrap() * s_a / 2.0;
                let cell = brute / (sp.sigma() / (2.0 * c.s_t * c.s_tau));
                assert!(
                    (cell / printed - 4.0).abs() < 1e-8,
                    "{}: ratio {}",
                    c.name,
                    cell / printed
                );
            }
        }
    }
    println!("largest relative deviation reduced vs brute-force cell integral: {worst:.3e}");
}

/// Seeded Monte Carlo over (position, φ) of the indicator agrees within 5 standard errors
/// (a 5σ rule: false-failure probability ≈ 6e-7 per comparison).
#[test]
fn reduced_integral_matches_monte_carlo() {
    let q = Quadrature::preset(Preset::Accurate);
    let mut worst_z: f64 = 0.0;
    for (i, c) in CASES.iter().enumerate() {
        let sp = species(c);
        for f in Fibre::ALL {
            let g = |p: f64| p.cos().powi(2);
            let reduced = sp.contact_measure(f, &q, g).unwrap();
            let mc = contact_measure_by_mc(&sp, f, g, 200_000, 0x5eed_0000 + i as u64).unwrap();
            let z = (mc.mean - reduced).abs() / mc.std_error;
            worst_z = worst_z.max(z);
            assert!(
                z < 5.0,
                "{} {:?}: MC {} ± {} vs {reduced}",
                c.name,
                f,
                mc.mean,
                mc.std_error
            );
        }
    }
    println!("largest MC deviation of the contact measure: {worst_z:.2} standard errors");
}

/// The t-length of accessible contacts is `max(0, S_a − σ|sin φ|)` for |φ| ≤ φ_max and 0
/// beyond, (A1.13)–(A1.14); the weight `w(φ)` and `half_length` agree with it.
/// Rule: 64 bisections locate each end to ≲ 1e-15·S_a; allow 1e-13·S_a.
#[test]
fn accessible_length_is_twice_t_max() {
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            let s_a = sp.mesh().along_spacing(f);
            for k in 0..=64 {
                let phi = -1.5 + 3.0 * k as f64 / 64.0;
                let l = accessible_length(&sp, f, phi, 64).unwrap();
                let hl = sp.half_length(f, phi).unwrap();
                assert!(
                    (l - 2.0 * hl).abs() < 1e-13 * s_a,
                    "{} {:?} φ={phi}: {l} vs {}",
                    c.name,
                    f,
                    2.0 * hl
                );
                assert!((s_a * sp.weight(f, phi) - 2.0 * hl).abs() < 1e-13 * s_a);
            }
        }
    }
}

/// The prepared rule reproduces `phi_integral` with the same Gauss–Legendre order
/// (same nodes, weights refactored: rule k·ε·n with n = 16 nodes, k = 8).
#[test]
fn phi_rule_matches_phi_integral() {
    let gl = geometry::quad::GaussLegendre::new(16).unwrap();
    let q = Quadrature::GaussLegendre(gl.clone());
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            let rule = sp.phi_rule(f, &gl);
            assert_eq!(rule.prefactor(), sp.prefactor(f));
            let a = rule.integrate(|n| n.cos * n.cos * (1.0 + 0.4 * n.cos * n.cos).sqrt());
            let b = sp
                .phi_integral(f, &q, |p| p.cos().powi(2) * (1.0 + 0.4 * p.cos().powi(2)).sqrt())
                .unwrap();
            assert!(
                (a - b).abs() <= 8.0 * f64::EPSILON * 16.0 * b.abs(),
                "{}: {a} vs {b}",
                c.name
            );
        }
    }
}

/// Swapping S_t ↔ S_τ exchanges the families exactly.
#[test]
fn swapped_mesh_exchanges_families() {
    let q = Quadrature::default();
    for c in CASES {
        let sp = species(c);
        let sw = sp.swapped();
        let (canon, swapped) = sp.mesh().canonical();
        assert!(canon.is_canonical());
        assert_eq!(swapped, c.s_t < c.s_tau);
        for f in Fibre::ALL {
            let g = |p: f64| (1.0 + 0.3 * p.cos().powi(2)).sqrt();
            assert_eq!(
                sp.contact_measure(f, &q, g).unwrap(),
                sw.contact_measure(f.other(), &q, g).unwrap()
            );
            assert_eq!(
                sp.weighted_moment(f, 2, 1).unwrap(),
                sw.weighted_moment(f.other(), 2, 1).unwrap()
            );
        }
    }
}

/// (5.20): open area `(1 − r_t)(1 − r_τ)` (printed `(1 − r_t)(1 − r_t)`), Monte Carlo over
/// the cell, 5-standard-error rule; the printed form is rejected by > 20 standard errors
/// when S_t ≠ S_τ.
#[test]
fn open_area_fraction_by_monte_carlo() {
    for (i, c) in CASES.iter().enumerate() {
        let sp = species(c);
        let mc = open_area_fraction_by_mc(&sp, 400_000, 0xa12e_a000 + i as u64).unwrap();
        let exact = sp.open_area_fraction();
        if !sp.can_pass() {
            assert_eq!(mc.mean, 0.0, "{}", c.name);
            assert_eq!(exact, 0.0);
            continue;
        }
        let z = (mc.mean - exact).abs() / mc.std_error;
        assert!(
            z < 5.0,
            "{}: MC {} ± {} vs {exact}",
            c.name,
            mc.mean,
            mc.std_error
        );
        let printed = (1.0 - sp.r_t()).powi(2);
        if c.s_t != c.s_tau {
            let zp = (mc.mean - printed).abs() / mc.std_error;
            println!(
                "{}: MC {:.5} ± {:.5}, (1-r_t)(1-r_tau) = {exact:.5} ({z:.2} se), printed (1-r_t)^2 = {printed:.5} ({zp:.0} se)",
                c.name, mc.mean, mc.std_error
            );
            assert!(zp > 20.0, "{}: printed form not rejected", c.name);
        }
    }
    // Limits: r → 0 passes everything, σ = spacing passes nothing.
    let m = SieveMesh::new(1.0, 2.0).unwrap();
    assert_eq!(m.species(1e-300).unwrap().open_area_fraction(), 1.0);
    assert_eq!(m.species(1.0).unwrap().open_area_fraction(), 0.0);
}

#[test]
#[ignore = "heavy Monte Carlo; run with --ignored"]
fn reduced_integral_matches_monte_carlo_heavy() {
    let q = Quadrature::preset(Preset::Accurate);
    for (i, c) in CASES.iter().enumerate() {
        let sp = species(c);
        for f in Fibre::ALL {
            let g = |p: f64| (1.0 + 0.7 * p.cos().powi(2)).powf(1.5);
            let reduced = sp.contact_measure(f, &q, g).unwrap();
            let mc = contact_measure_by_mc(&sp, f, g, 20_000_000, 0xbeef_0000 + i as u64).unwrap();
            let z = (mc.mean - reduced).abs() / mc.std_error;
            assert!(z < 5.0, "{} {:?}: z = {z}", c.name, f);
        }
    }
}
