//! §2.2 claim: G of (2.9) "agrees well with Carnahan–Starling ν(2 − ν)/2(1 − ν)³ for all
//! values of ν up to 0.5".

use kinetic::JenkinsRichman;

use crate::common::EPS;

/// Carnahan–Starling radial distribution at contact, g₀ = (2 − ν)/(2(1 − ν)³).
fn g0_cs(nu: f64) -> f64 {
    (2.0 - nu) / (2.0 * (1.0 - nu).powi(3))
}

/// The printed expression ν(2 − ν)/2(1 − ν)³ is ν·g₀ — a G, not a g₀: g₀_CS(0) = 1 with slope
/// 5/2, as the Lun–Savage g₀ = G/ν of (2.9), whereas the printed expression vanishes at ν = 0.
#[test]
fn printed_cs_expression_is_g_not_g0() {
    let cl = JenkinsRichman::default();
    let c0 = cl.eval(0.0).unwrap();
    assert_eq!(g0_cs(0.0), 1.0);
    assert_eq!(c0.g0().value, 1.0);
    let h = 1e-6;
    let slope_cs = (g0_cs(h) - g0_cs(-h)) / (2.0 * h);
    // Rule: central-difference truncation ≈ h²·|g₀'''|/6 (|g₀'''| < 100 near 0) + round-off.
    assert!((slope_cs - 2.5).abs() <= 100.0 * h * h / 6.0 + 4.0 * EPS / h);
    assert!((c0.g0().slope - 2.5).abs() <= 4.0 * EPS);
}

/// With ν_m = 0.65 the ratio G/G_CS is ≈ 1.10 at ν = 0.3 and ≈ 1.81 at ν = 0.5: the claim
/// holds only to about ν ≈ 0.2 (3.4 %). Numbers are printed for docs/parts/kinetic.md.
#[test]
fn ratio_to_carnahan_starling() {
    let cl = JenkinsRichman::default();
    let mut rows = Vec::new();
    for nu in [0.1, 0.2, 0.3, 0.4, 0.5] {
        let g = cl.eval(nu).unwrap().g().value;
        let g_cs = nu * g0_cs(nu);
        rows.push((nu, g / g_cs));
    }
    for (nu, r) in &rows {
        eprintln!("nu = {nu}: G/G_CS = {r:.4}");
    }
    // G/G_CS is increasing, > 1.10 at 0.3 and > 1.8 at 0.5: not "agreement up to 0.5".
    assert!(rows.windows(2).all(|w| w[1].1 > w[0].1));
    assert!(rows[2].1 > 1.10 && rows[2].1 < 1.11);
    assert!(rows[4].1 > 1.80 && rows[4].1 < 1.81);
}
