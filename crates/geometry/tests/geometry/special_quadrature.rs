//! "The defining integral wins": closed/fast evaluation against adaptive Gauss–Kronrod of the
//! defining Q-integrals on a seeded random grid.

use super::special_props::SplitMix;
use geometry::special::{Cap, Method};

fn arr(f: &geometry::CapFunctions) -> [f64; 8] {
    [f.i, f.j, f.k, f.h, f.x, f.y, f.t_tan, f.t_norm]
}

#[test]
fn functions_agree_with_adaptive_quadrature_on_random_grid() {
    let mut rng = SplitMix(0x5eed_cafe);
    const TOL: f64 = 1e-13;
    for _ in 0..300 {
        let theta = match rng.below(3) {
            0 => 10f64.powf(rng.uniform(-6.0, 0.19)),
            _ => rng.uniform(1e-3, std::f64::consts::FRAC_PI_2),
        };
        let r = match rng.below(4) {
            0 => -1.0 + 10f64.powf(rng.uniform(-12.0, 0.0)),
            1 => rng.uniform(-1.0, 1.0) * 10f64.powf(rng.uniform(-10.0, 0.0)),
            2 => 10f64.powf(rng.uniform(-1.0, 6.0)),
            _ => rng.uniform(-0.99, 3.0),
        };
        let cap = Cap::new(theta).unwrap();
        let fast = cap.functions(r).unwrap();
        let quad = cap.functions_by_quadrature(r, TOL).unwrap();
        let (a, b) = (arr(&fast), arr(&quad));
        for n in 0..8 {
            // Each Q is converged to TOL relative (positive integrands); a function combines
            // at most two Q's with coefficients ≤ 8 relative to its scale: bound 20·TOL.
            let scale = match n {
                2 => fast.k_scale.max(fast.k.abs()),
                3 => fast.h_scale.max(fast.h.abs()),
                _ => a[n].abs(),
            };
            assert!(
                (a[n] - b[n]).abs() <= 20.0 * TOL * scale,
                "function {n} at R = {r:e}, θ = {theta:e}: fast {:e}, quadrature {:e} ({:?})",
                a[n],
                b[n],
                cap.auto_method(r)
            );
        }
    }
}

#[test]
fn q_by_quadrature_matches_elementary_values() {
    // R = 0: Q(p, m) = (1 − c^{m+1})/(m+1); R = 3, θ = π/2: Q(−1/2, 0) = asinh(√3)/√3.
    let cap = Cap::new(0.7).unwrap();
    let c: f64 = 0.7f64.cos();
    for m in 0..4 {
        let q = cap.q_by_quadrature(0.0, 0.5, m, 1e-14).unwrap();
        let want = (1.0 - c.powi(m + 1)) / (m as f64 + 1.0);
        assert!((q - want).abs() <= 1e-14 * want * 10.0);
    }
    let cap = Cap::new(std::f64::consts::FRAC_PI_2).unwrap();
    let q = cap.q_by_quadrature(3.0, -0.5, 0, 1e-14).unwrap();
    let want = 3f64.sqrt().asinh() / 3f64.sqrt();
    assert!((q - want).abs() <= 1e-13 * want);
}

#[test]
fn methods_agree_where_each_is_valid() {
    // Interior points where all three evaluations are accurate: they must agree to 1e−13
    // (the measured spread is ~1e−15; docs/parts/special.md).
    for &(r, th) in &[(-0.6, 0.4), (-0.3, 1.0), (0.7, 0.5), (2.0, 0.2)] {
        let cap = Cap::new(th).unwrap();
        let a = arr(&cap.functions_by_method(r, Method::Closed).unwrap());
        let b = arr(&cap.functions_by_method(r, Method::LegendreAngle).unwrap());
        for n in 0..8 {
            assert!(
                (a[n] - b[n]).abs() <= 1e-13 * a[n].abs().max(1e-300),
                "{n} R={r} θ={th}"
            );
        }
    }
    assert!(
        Cap::new(0.5)
            .unwrap()
            .functions_by_method(0.0, Method::Closed)
            .is_err()
    );
}

#[test]
fn i_is_continuous_across_r_zero() {
    for th in [1e-6, 0.3, std::f64::consts::FRAC_PI_2] {
        let cap = Cap::new(th).unwrap();
        let i0 = cap.functions(0.0).unwrap().i;
        assert!((i0 - cap.one_minus_cos_theta()).abs() <= 2.0 * f64::EPSILON * i0);
        for r in [-1e-300, 1e-300, -1e-12, 1e-12] {
            let i = cap.functions(r).unwrap().i;
            // dI/dR = −Q(1/2... ) is O(1): |I(R) − I(0)| ≤ |R| + 2ε I.
            assert!(
                (i - i0).abs() <= r.abs() + 2.0 * f64::EPSILON * i0,
                "θ={th} R={r}"
            );
        }
    }
}
