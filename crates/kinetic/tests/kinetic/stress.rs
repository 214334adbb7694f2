//! The reading of A in eq. (3.12), checked against the defining integrals of the kinetic and
//! collisional stresses and against E of eq. (2.10).
//!
//! Kinetic stress: ρ⟨C⊗C⟩ over the corrected Maxwellian (3.11) is ρ(Tδ + K̂) (test 1), so by
//! (3.12) its deviatoric part is ρK̂ = −2√(2/π) A ρσ√T D̂.
//! Collisional stress (smooth spheres, e → 1, lowest order in gradients):
//! θ ∝ ∫_{S²} k⊗k ∫∫_{g·k>0} (g·k)² f(c₁) f(c₂) dc₁dc₂ dk, whose K̂-part relative to its
//! T-part is β/α = 2/5 (test 2); with the isotropic collisional pressure 4ρGT of (2.10) the
//! K̂-part is (8/5)ρGK̂. Adding the gradient part −2μD̂ (the "1" of E) the deviatoric stress is
//! −[2√(2/π)ρσ√T A(1 + 8G/5) + 2μ] D̂, which must equal −2μE D̂ (test 3).

use std::f64::consts::{PI, SQRT_2};

use kinetic::JenkinsRichman;

use crate::common::EPS;

/// 3-point Gauss–Hermite rule for ∫ e^{−x²} p(x) dx, exact for deg p ≤ 5.
fn gauss_hermite3() -> [(f64, f64); 3] {
    let x = 1.5_f64.sqrt();
    let sp = PI.sqrt();
    [(-x, sp / 6.0), (0.0, 2.0 * sp / 3.0), (x, sp / 6.0)]
}

/// A symmetric traceless K̂ with all components non-zero.
fn k_hat() -> [[f64; 3]; 3] {
    [[0.3, -0.11, 0.07], [-0.11, -0.05, 0.13], [0.07, 0.13, -0.25]]
}

fn quad(x: &[f64; 3], k: &[[f64; 3]; 3], y: &[f64; 3]) -> f64 {
    let mut s = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            s += x[i] * k[i][j] * y[j];
        }
    }
    s
}

/// Test 1: ∫ C_iC_j f dC / n = Tδ_ij + K̂_ij for f of eq. (3.11) (exact quadrature).
#[test]
fn second_moment_of_corrected_maxwellian() {
    let t: f64 = 1.7;
    let kh = k_hat();
    let gh = gauss_hermite3();
    let mut m = [[0.0; 3]; 3];
    for &(x0, w0) in &gh {
        for &(x1, w1) in &gh {
            for &(x2, w2) in &gh {
                // C = √(2T) x; (2πT)^{−3/2} dC = π^{−3/2} dx.
                let c = [x0, x1, x2].map(|x| (2.0 * t).sqrt() * x);
                let corr = 1.0 + quad(&c, &kh, &c) / (2.0 * t * t);
                let wt = w0 * w1 * w2 / PI.powf(1.5);
                for i in 0..3 {
                    for j in 0..3 {
                        m[i][j] += wt * c[i] * c[j] * corr;
                    }
                }
            }
        }
    }
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { t } else { 0.0 } + kh[i][j];
            // Rule: 27 nodes × 3 terms, 64 ulp of T.
            assert!(
                (m[i][j] - want).abs() <= 64.0 * EPS * t,
                "M[{i}][{j}] = {}",
                m[i][j]
            );
        }
    }
}

/// β/α of the collisional transfer integral, by exact quadrature: 6-D Gauss–Hermite over
/// (C₁, C₂) (the integrand is even under (C₁,C₂) → −(C₁,C₂), so the g·k > 0 half is half of
/// the whole; degree 4) and Gauss–Legendre (3 nodes, cos θ) × trapezoid (6 nodes, azimuth) on
/// the sphere (degree 4 in k). The correction is linear in K̂ (nearly elastic theory).
fn collisional_ratio() -> (f64, f64) {
    let t: f64 = 0.9;
    let kh = k_hat();
    let gh = gauss_hermite3();
    let gl = [
        (-(0.6_f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6_f64).sqrt(), 5.0 / 9.0),
    ];
    let n_az = 6;
    let mut j = [[0.0; 3]; 3];
    let mut nodes: Vec<([f64; 3], f64)> = Vec::with_capacity(27);
    for &(a, wa) in &gh {
        for &(b, wb) in &gh {
            for &(c, wc) in &gh {
                nodes.push(([a, b, c], wa * wb * wc / PI.powf(1.5)));
            }
        }
    }
    for &(z, wz) in &gl {
        for ia in 0..n_az {
            let az = 2.0 * PI * (ia as f64) / (n_az as f64);
            let r = (1.0 - z * z).sqrt();
            let k = [r * az.cos(), r * az.sin(), z];
            let wk = wz * 2.0 * PI / (n_az as f64);
            let mut vel = 0.0;
            for (x1, w1) in &nodes {
                let c1 = x1.map(|x| (2.0 * t).sqrt() * x);
                for (x2, w2) in &nodes {
                    let c2 = x2.map(|x| (2.0 * t).sqrt() * x);
                    let g = [c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]];
                    let gk = g[0] * k[0] + g[1] * k[1] + g[2] * k[2];
                    let corr = (quad(&c1, &kh, &c1) + quad(&c2, &kh, &c2)) / (2.0 * t * t);
                    vel += w1 * w2 * 0.5 * gk * gk * (1.0 + corr);
                }
            }
            for a in 0..3 {
                for b in 0..3 {
                    j[a][b] += wk * k[a] * k[b] * vel;
                }
            }
        }
    }
    // J = αTδ + βK̂: α from the trace (tr K̂ = 0), β from each off-diagonal component.
    let alpha = (j[0][0] + j[1][1] + j[2][2]) / (3.0 * t);
    let beta = j[0][1] / kh[0][1];
    for (a, b) in [(0, 2), (1, 2)] {
        assert!((j[a][b] / kh[a][b] - beta).abs() <= 1e-12 * beta.abs());
    }
    (alpha, beta)
}

/// Test 2: the collisional K̂-transfer factor is 2/5, i.e. (8/5)ρGK̂ in the stress.
#[test]
fn collisional_transfer_factor_is_two_fifths() {
    let (alpha, beta) = collisional_ratio();
    // Rule: exact quadrature, 729² × 18 nodes summed: 1e4 ulp.
    assert!(
        (beta / alpha - 0.4).abs() <= 1e4 * EPS,
        "beta/alpha = {}",
        beta / alpha
    );
    eprintln!("collisional transfer beta/alpha = {:.15}", beta / alpha);
}

/// Test 3: with A = π[1 + 5/(8G)]/(12√2), (1 + 8G/5)√(2/π)·A + 8G/(5√π) = 8GE/(5√π)
/// for every G (multiplied by G to stay finite at ν = 0). The other reading,
/// A = π[1 + 5/(8G)]√2/12, doubles the kinetic+transfer part and misses by (8G/(5√π))(E − 1).
#[test]
fn reading_of_a_reproduces_e_of_2_10() {
    let ratio = 0.4; // verified in test 2
    let sqrt_pi = PI.sqrt();
    for &nu_m in &[0.65, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for fr in [0.0, 1e-6, 0.1, 0.4, 0.8, 0.99] {
            let c = cl.eval(fr * nu_m).unwrap();
            let g = c.g().value;
            let ga = c.g_a().value;
            let lhs = (1.0 + 4.0 * ratio * g) * (2.0 / PI).sqrt() * ga + 8.0 * g * g / (5.0 * sqrt_pi);
            let rhs = 8.0 * c.g2_e().value / (5.0 * sqrt_pi);
            // Rule: ~15 flops, 32 ulp.
            assert!(
                (lhs - rhs).abs() <= 32.0 * EPS * rhs,
                "nu={} lhs {lhs} rhs {rhs}",
                fr * nu_m
            );
            let ga_alt = PI * (g + 0.625) * SQRT_2 / 12.0;
            let lhs_alt =
                (1.0 + 4.0 * ratio * g) * (2.0 / PI).sqrt() * ga_alt + 8.0 * g * g / (5.0 * sqrt_pi);
            let miss = (lhs_alt - rhs) / rhs;
            assert!(miss > 0.1, "alternative reading should fail: {miss}");
        }
    }
    // Dilute limit of the kinetic stress alone: ρK̂ → −2μ₀D̂ with μ₀ = (5√π/96)ρ_pσ√T
    // (Chapman–Enskog): 2√(2/π)·(GA)(0)/g₀(0) = 2μ₀/(ρ_pσ√T).
    let c0 = JenkinsRichman::default().eval(0.0).unwrap();
    let kin = 2.0 * (2.0 / PI).sqrt() * c0.g_a().value;
    let mu0 = 5.0 * sqrt_pi / 96.0;
    assert!(
        (kin - 2.0 * mu0).abs() <= 16.0 * EPS * mu0,
        "{kin} vs {}",
        2.0 * mu0
    );
}
