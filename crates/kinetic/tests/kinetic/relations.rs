//! The dimensionless relations (4.4)–(4.7), (6.6), (6.7), (6.26) against the dimensional
//! Chapter 2 relations (2.7)–(2.11) and against each other, plus the dilute limits against
//! the Chapman–Enskog hard-sphere viscosity and conductivity.

use std::f64::consts::PI;

use kinetic::{JenkinsRichman, Restitution};

use crate::common::{EPS, e_ref, f_ref, g_ref, m_ref};

const SQRT_PI: f64 = 1.772_453_850_905_516;

fn close(name: &str, got: f64, want: f64, ulps: f64) {
    let tol = ulps * EPS * want.abs().max(got.abs());
    assert!(
        (got - want).abs() <= tol,
        "{name}: got {got}, want {want}, diff {:e} > tol {tol:e}",
        (got - want).abs()
    );
}

/// Dimensional Chapter 2: ρ = ρ_p ν, μ (2.8), P (2.10), Q (2.11), γ (2.7), then the Chapter 4
/// scalings S = −P₁₂/(ρ_p a²), P = P₂₂/(ρ_p a²), q = −Q₂/(ρ_p a³), Γ = σγ/(ρ_p a³), a = √(σg).
#[test]
fn chapter4_relations_follow_from_chapter2() {
    let (sigma, grav, rho_p): (f64, f64, f64) = (3.0e-3, 9.81, 2600.0);
    let a = (sigma * grav).sqrt();
    for &nu_m in &[0.65, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for &nu in &[0.01, 0.2, 0.4, 0.6 * nu_m / 0.65] {
            let c = cl.eval(nu).unwrap();
            let (w, du, dw) = (0.8, 0.37, -0.12);
            let e = Restitution::new(0.85).unwrap();
            let (g, f, ee, m) = (g_ref(nu, nu_m), f_ref(nu, nu_m), e_ref(nu, nu_m), m_ref(nu, nu_m));
            let t = w * w * a * a;
            let rho = rho_p * nu;
            let mu = 8.0 * sigma * rho * g * t.sqrt() / (5.0 * SQRT_PI);
            // Simple shear u₁(x₂): D₁₂ = ½ du₁/dx₂, tr D = 0.
            let du1_dx2 = du * a / sigma;
            let p22 = 4.0 * rho * g * f * t;
            let p12 = -2.0 * mu * ee * 0.5 * du1_dx2;
            let dt_dx2 = 2.0 * w * dw * a * a / sigma;
            let q2 = -2.5 * mu * m * dt_dx2;
            let gamma = 15.0 * mu * (1.0 - e.get()) * t / (sigma * sigma);
            // Rule: ≤ 30 flops on each side, each ≤ ½ ulp, plus the powf of G: 64 ulp.
            close("P (4.4)", c.pressure(w).unwrap(), p22 / (rho_p * a * a), 64.0);
            close(
                "S (4.5)",
                c.shear_stress(w, du).unwrap(),
                -p12 / (rho_p * a * a),
                64.0,
            );
            close(
                "q (4.6)",
                c.energy_flux(w, dw).unwrap(),
                -q2 / (rho_p * a.powi(3)),
                64.0,
            );
            close(
                "Gamma (4.7)",
                c.dissipation(w, e).unwrap(),
                sigma * gamma / (rho_p * a.powi(3)),
                64.0,
            );
            // The printed dimensionless forms, written in P:
            let p = 4.0 * nu * g * f * w * w;
            close(
                "S as printed (4.5)",
                c.shear_stress(w, du).unwrap(),
                2.0 * ee * p * du / (5.0 * f * w * SQRT_PI),
                64.0,
            );
            close(
                "q as printed (4.6)",
                c.energy_flux(w, dw).unwrap(),
                2.0 * m * p * dw / (f * SQRT_PI),
                64.0,
            );
            close(
                "Gamma as printed (4.7)",
                c.dissipation(w, e).unwrap(),
                6.0 * (1.0 - e.get()) * p * w / (f * SQRT_PI),
                64.0,
            );
            // (4.13) inverts (4.5): u' from S/P reproduces du.
            let s = c.shear_stress(w, du).unwrap();
            close("u' (4.13)", c.du_dy(w, s / p).unwrap(), du, 64.0);
        }
    }
}

/// (6.26) ≡ (4.4), (6.7) ≡ (4.7) and Q = −k𝒯' (6.5)–(6.6) ≡ (4.6) with 𝒯 = w², Q = −q.
#[test]
fn chapter6_forms_agree_with_chapter4() {
    let e = Restitution::new(0.9).unwrap();
    for &nu_m in &[0.65, 0.3, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for fr in [1e-6, 0.1, 0.5, 0.9, 0.999] {
            let nu = fr * nu_m;
            let c = cl.eval(nu).unwrap();
            let (g, f, m) = (g_ref(nu, nu_m), f_ref(nu, nu_m), m_ref(nu, nu_m));
            for (w, dw) in [(0.3, 0.7), (1.7, -0.2)] {
                let temp = w * w;
                let dtemp = 2.0 * w * dw;
                // Rule as above (64 ulp); the reference powf near ν_m adds 5ν_m ε/t.
                let ulps = 64.0 + 5.0 * nu_m / (1.0 - fr);
                close(
                    "(6.26)",
                    c.pressure(w).unwrap(),
                    nu * (1.0 + 4.0 * g) * temp,
                    ulps,
                );
                close(
                    "(6.26) vs (4.4)",
                    nu * (1.0 + 4.0 * g) * temp,
                    4.0 * nu * g * f * w * w,
                    ulps,
                );
                let k = c.conductivity(temp).unwrap();
                close("(6.6) vs lib", k, 4.0 * nu * g * m * temp.sqrt() / SQRT_PI, ulps);
                let q_ch6 = k * dtemp; // q = −Q = k𝒯'
                close("(6.6) vs (4.6)", q_ch6, c.energy_flux(w, dw).unwrap(), ulps);
                let p = 4.0 * nu * g * f * w * w;
                close(
                    "(6.7) vs (4.7)",
                    24.0 * (1.0 - e.get()) * nu * g * temp.powf(1.5) / SQRT_PI,
                    6.0 * (1.0 - e.get()) * p * w / (f * SQRT_PI),
                    ulps,
                );
                close(
                    "(6.7) vs lib",
                    c.dissipation(w, e).unwrap(),
                    24.0 * (1.0 - e.get()) * nu * g * temp.powf(1.5) / SQRT_PI,
                    ulps,
                );
            }
        }
    }
}

/// Eq. (6.4): the normal stress for a flow u₂(x₂) normal to the sieve. From (2.10) with
/// tr D = D₂₂ = ∂u₂/∂x₂: P₂₂ = 4ρG𝔽T + [(2E − 5)/3 − 2E] μ ∂u₂/∂x₂ = … − (μ/3)(4E + 5)∂u₂/∂x₂.
#[test]
fn eq_6_4_coefficient_follows_from_2_10() {
    for &nu in &[0.05, 0.3, 0.6] {
        let ee = e_ref(nu, 0.65);
        let from_2_10 = (2.0 * ee - 5.0) / 3.0 - 2.0 * ee;
        close("(6.4)", from_2_10, -(4.0 * ee + 5.0) / 3.0, 8.0);
    }
}

/// ν → 0: S → μ₀ u'/(ρ_p σ a) and k → κ/(ρ_p σ a) with the Chapman–Enskog (first Sonine)
/// hard-sphere values μ₀ = (5/16)(m/σ²)√(T/π), κ = (75/64)(m/σ²)√(T/π) (in T = kT/m),
/// m = ρ_p πσ³/6, i.e. S/(w u') → 5√π/96 and k/w → 25√π/128. Both limits are independent of
/// the dissertation and test the dilute parts of E (2.10) and 𝓜 (2.11).
#[test]
fn dilute_limits_are_chapman_enskog() {
    let cl = JenkinsRichman::default();
    for nu in [0.0, 1e-300, 1e-12] {
        let c = cl.eval(nu).unwrap();
        let (w, du) = (1.3, 0.4);
        let mu0 = 5.0 / 16.0 * (PI / 6.0) / PI.sqrt(); // (5/16)(π/6)/√π · ρ_p σ √T
        let kappa0 = 75.0 / 64.0 * (PI / 6.0) / PI.sqrt();
        // Rule: 16 ulp, and the O(ν) correction (relative ≈ 2.5ν…30ν) for ν ≤ 1e-12.
        let tol_rel = 16.0 * EPS + 40.0 * nu;
        let s = c.shear_stress(w, du).unwrap();
        assert!((s / (mu0 * w * du) - 1.0).abs() <= tol_rel, "S dilute {s}");
        assert!((mu0 - 5.0 * PI.sqrt() / 96.0).abs() <= 4.0 * EPS);
        let k = c.conductivity(w * w).unwrap();
        assert!((k / (kappa0 * w) - 1.0).abs() <= tol_rel, "k dilute {k}");
        assert!((kappa0 - 25.0 * PI.sqrt() / 128.0).abs() <= 4.0 * EPS);
        // Γ and χ² vanish with ν (collisions cease); P → ν w².
        assert!(c.dissipation(w, Restitution::new(0.5).unwrap()).unwrap() <= 24.0 * nu * nu);
        assert!(c.chi_squared(Restitution::new(0.5).unwrap(), 0.3).unwrap().abs() <= 20.0 * nu * nu);
    }
}
