//! Closed forms C_1, C_2 (5.37)–(5.38), the τ-fibre coefficients of (5.39), the can-pass
//! coefficients of (5.33) and the trigonometric moments, each against the φ-integral it
//! stands for.

use crate::{CASES, reference_integral, species};
use geometry::sieve::{Fibre, MAX_MOMENT_ORDER, SieveMesh, moment};
use std::f64::consts::FRAC_PI_2;

/// Rule for closed form vs adaptive reference (rel 1e-14): 10× the reference tolerance
/// plus 64ε for the closed form's own round-off.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= (1e-13 + 64.0 * f64::EPSILON) * b.abs().max(a.abs()) + 1e-300
}

/// Relative deviation, for reporting.
fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

#[test]
fn constants_match_their_phi_integrals() {
    let (mut worst_c, mut worst_w): (f64, f64) = (0.0, 0.0);
    for c in CASES {
        let sp = species(c);
        for f in Fibre::ALL {
            let r = sp.weight_ratio(f);
            let pm = sp.phi_max();
            let w = move |p: f64| 1.0 - r * p.sin();
            let c0 = reference_integral(|p| p.cos() * w(p), 0.0, pm);
            let c1 = reference_integral(|p| p.cos().powi(3) * w(p), 0.0, pm);
            let c2 = reference_integral(|p| p.sin().powi(2) * p.cos() * w(p), 0.0, pm);
            let k = sp.constants(f);
            worst_c = worst_c.max(rel(k.c0, c0)).max(rel(k.c1, c1)).max(rel(k.c2, c2));
            assert!(close(k.c0, c0), "{} {:?}: c0 {} vs {c0}", c.name, f, k.c0);
            assert!(close(k.c1, c1), "{} {:?}: C1 {} vs {c1}", c.name, f, k.c1);
            assert!(close(k.c2, c2), "{} {:?}: C2 {} vs {c2}", c.name, f, k.c2);
            for n in 0..=6 {
                for m in 0..=6 {
                    let v = sp.weighted_moment(f, n, m).unwrap();
                    let refv = reference_integral(
                        |p| p.cos().powi(n as i32) * p.sin().powi(m as i32) * w(p),
                        0.0,
                        pm,
                    );
                    worst_w = worst_w.max(rel(v, refv));
                    assert!(close(v, refv), "{} {:?} n={n} m={m}: {v} vs {refv}", c.name, f);
                }
            }
        }
        // "(5.36) and (5.39) are identical when S_t = S_τ".
        if c.s_t == c.s_tau {
            assert_eq!(sp.constants(Fibre::T), sp.constants(Fibre::Tau));
        }
    }
    println!("largest relative deviation: C0/C1/C2 {worst_c:.2e}, weighted moments {worst_w:.2e}");
}

/// Can-pass limits, (5.33): c0 = 1 − r/2, C1 = 2/3 − r/4, C2 = 1/3 − r/4, so the N-term
/// reads (1 − r_t/2)T + (2/3)V₂² + (1/3)V₃² − (r_t/4)(V₂² + V₃²) (printed −r_t(…)), and the
/// τ·B·N term 2·C2 = (2/3)(1 − 3r_t/4) (printed (2/3)(1 − r_t/2)).
#[test]
fn can_pass_coefficients_of_5_33() {
    for &(s_t, s_tau) in &[(1.5, 1.5), (2.0, 1.3), (1.3, 2.0), (4.0, 1.1)] {
        let sp = SieveMesh::new(s_t, s_tau).unwrap().species(1.0).unwrap();
        assert!(sp.can_pass());
        for f in Fibre::ALL {
            let r = sp.weight_ratio(f);
            let k = sp.constants(f);
            assert!(close(k.c0, 1.0 - r / 2.0));
            assert!(close(k.c1, 2.0 / 3.0 - r / 4.0));
            assert!(close(k.c2, 1.0 / 3.0 - r / 4.0));
            let printed_tbn = 2.0 / 3.0 * (1.0 - r / 2.0);
            assert!(
                (2.0 * k.c2 - printed_tbn).abs() > 0.1 * r,
                "τ·B·N printed form would agree"
            );
            assert!(close(2.0 * k.c2, 2.0 / 3.0 * (1.0 - 0.75 * r)));
        }
    }
}

fn c1_printed(rt: f64, rtau: f64) -> f64 {
    (1.0 - rt / rtau) * (3.0 / (4.0 * rtau) + (3.0 * (1.0 / rtau).asin()).sin() / 12.0)
        + rt / (2.0 * rtau * rtau) * (0.75 + rtau / 4.0 - 1.0 / (6.0 * rtau * rtau))
}

fn c2_printed(rt: f64, rtau: f64) -> f64 {
    (1.0 - rt / rtau) / (3.0 * rtau.powi(3)) + rt / (12.0 * rtau.powi(4))
}

/// (5.37), (5.38) and (5.39) as printed, against the integrals (canonical S_t ≥ S_τ, σ > S_τ).
/// Outcome: (5.38) holds; (5.37) exceeds ∫cos³φ(1 − r_t sin φ) by (r_t/8r_τ)(1 − 1/r_τ);
/// (5.39)'s inner coefficients are (r_t/r_τ) × the τ-fibre integrals (plus the same extra
/// term in the V₂² and T coefficients).
#[test]
fn printed_cannot_pass_constants_5_37_to_5_39() {
    for &(s_t, s_tau) in &[(1.4, 0.8), (1.2, 0.9), (0.9, 0.6), (0.7, 0.7), (3.0, 0.5)] {
        let sp = SieveMesh::new(s_t, s_tau).unwrap().species(1.0).unwrap();
        let (rt, rtau) = (sp.r_t(), sp.r_tau());
        let kt = sp.constants(Fibre::T);
        let ktau = sp.constants(Fibre::Tau);
        // (5.38): correct.
        assert!(close(c2_printed(rt, rtau), kt.c2), "(5.38) {s_t} {s_tau}");
        // (5.37): off by exactly (r_t/(8 r_τ))(1 − 1/r_τ).
        let extra = rt / (8.0 * rtau) * (1.0 - 1.0 / rtau);
        let p37 = c1_printed(rt, rtau);
        assert!((p37 - kt.c1 - extra).abs() < 1e-14, "(5.37) pattern");
        // Corrected (5.37): (1 − r_t/r_τ)[3/(4r_τ) + sin(3 asin(1/r_τ))/12] + r_t/(2r_τ²)(1 − 1/(6r_τ²)).
        let c37 = (1.0 - rt / rtau) * (3.0 / (4.0 * rtau) + (3.0 * (1.0 / rtau).asin()).sin() / 12.0)
            + rt / (2.0 * rtau * rtau) * (1.0 - 1.0 / (6.0 * rtau * rtau));
        assert!(close(c37, kt.c1), "corrected (5.37)");
        // (5.39), τ-fibres (weight 1 − r_τ sin φ, φ_max = asin(1/r_τ)).
        let p39_t = 3.0 / 8.0 * rt / (rtau * rtau) + rt / (8.0 * rtau);
        let p39_v2 = rt / (2.0 * rtau * rtau) * (0.75 + rtau / 4.0 - 1.0 / (6.0 * rtau * rtau));
        let p39_v1 = rt / (12.0 * rtau.powi(4));
        let ratio = rt / rtau;
        assert!(close(p39_v1, ratio * ktau.c2), "(5.39) V1 coefficient");
        assert!(
            (p39_v2 - ratio * ktau.c1 - extra).abs() < 1e-14,
            "(5.39) V2 coefficient"
        );
        assert!(
            (p39_t - ratio * ktau.c0 - extra).abs() < 1e-14,
            "(5.39) T coefficient"
        );
        // The corrected τ-fibre constants: c0 = 1/(2r_τ), C1 = 1/(2r_τ) − 1/(12r_τ³), C2 = 1/(12r_τ³).
        assert!(close(ktau.c0, 1.0 / (2.0 * rtau)));
        assert!(close(ktau.c1, 1.0 / (2.0 * rtau) - 1.0 / (12.0 * rtau.powi(3))));
        assert!(close(ktau.c2, 1.0 / (12.0 * rtau.powi(3))));
        println!(
            "S_t={s_t} S_tau={s_tau}: C1 integral {:.12} printed(5.37) {p37:.12}; C2 integral {:.12} printed(5.38) {:.12}; \
             tau: c0 {:.12} printed {p39_t:.12}, c1 {:.12} printed {p39_v2:.12}, c2 {:.12} printed {p39_v1:.12}",
            kt.c1,
            kt.c2,
            c2_printed(rt, rtau),
            ktau.c0,
            ktau.c1,
            ktau.c2
        );
    }
}

/// `moment(n, m, a)` against adaptive quadrature, including tiny and near-π/2 limits.
#[test]
fn moments_match_quadrature() {
    let angles = [
        1e-12,
        1e-6,
        1e-3,
        0.1,
        0.5,
        1.0,
        0.9f64.asin() - 1e-9,
        0.9f64.asin() + 1e-9,
        1.2,
        FRAC_PI_2 - 1e-8,
        FRAC_PI_2,
    ];
    let mut orders: Vec<(u32, u32)> = (0..=8).flat_map(|n| (0..=8).map(move |m| (n, m))).collect();
    orders.extend([
        (MAX_MOMENT_ORDER, 0),
        (0, MAX_MOMENT_ORDER),
        (MAX_MOMENT_ORDER, MAX_MOMENT_ORDER),
        (17, 30),
    ]);
    let mut worst: f64 = 0.0;
    for &a in &angles {
        for &(n, m) in &orders {
            let v = moment(n, m, a).unwrap();
            let refv = reference_integral(|p| p.cos().powi(n as i32) * p.sin().powi(m as i32), 0.0, a);
            worst = worst.max(rel(v, refv));
            assert!(close(v, refv), "n={n} m={m} a={a}: {v:e} vs {refv:e}");
        }
    }
    println!("largest relative deviation of moment(n, m, a): {worst:.2e}");
    assert!(moment(MAX_MOMENT_ORDER + 1, 0, 0.3).is_err());
    assert!(moment(0, 0, f64::NAN).is_err());
    assert!(moment(0, 0, FRAC_PI_2 + 1e-15).is_err());
}
