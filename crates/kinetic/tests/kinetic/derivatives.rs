//! Values against the printed formulas and analytic ν-derivatives against central finite
//! differences, over ν_m ∈ {0.65, 0.3, 0.9, 0.999} and ν from 1e-8·ν_m to ν_m(1 − 1e-6).

use kinetic::{Coefficients, JenkinsRichman, ValueAndSlope};

use crate::common::{EPS, NU_FRACTIONS, NU_MS, a_ref, central, e_ref, f_ref, g_ref, m_ref, step};

type Pick = fn(&Coefficients) -> ValueAndSlope;

fn picks() -> Vec<(&'static str, Pick)> {
    vec![
        ("G", |c| c.g()),
        ("g0", |c| c.g0()),
        ("G*F", |c| c.g_f()),
        ("G^2*E", |c| c.g2_e()),
        ("G^2*M", |c| c.g2_m()),
        ("G*A", |c| c.g_a()),
        ("F", |c| c.f().unwrap()),
        ("E", |c| c.e().unwrap()),
        ("M", |c| c.m().unwrap()),
        ("A", |c| c.a().unwrap()),
        ("h", |c| c.h()),
        ("G'", |c| ValueAndSlope {
            value: c.g().slope,
            slope: c.d2g(),
        }),
    ]
}

#[test]
fn values_match_printed_formulas() {
    let mut worst = 0.0_f64;
    for &nu_m in &NU_MS {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for &fr in &NU_FRACTIONS {
            let nu = fr * nu_m;
            let c = cl.eval(nu).unwrap();
            let t = 1.0 - nu / nu_m;
            // Rule: the reference forms 1 − ν/ν_m with absolute error ≤ 2ε, and t^{−5ν_m/2}
            // amplifies it by 5ν_m/2 relative to t; plus 16 ulp for the remaining flops.
            let rel = 16.0 * EPS + 2.5 * nu_m * 2.0 * EPS / t;
            let pairs = [
                ("G", c.g().value, g_ref(nu, nu_m)),
                ("F", c.f().unwrap().value, f_ref(nu, nu_m)),
                ("E", c.e().unwrap().value, e_ref(nu, nu_m)),
                ("M", c.m().unwrap().value, m_ref(nu, nu_m)),
                ("A", c.a().unwrap().value, a_ref(nu, nu_m)),
                ("G*F", c.g_f().value, g_ref(nu, nu_m) * f_ref(nu, nu_m)),
                ("G^2*E", c.g2_e().value, g_ref(nu, nu_m).powi(2) * e_ref(nu, nu_m)),
                ("G^2*M", c.g2_m().value, g_ref(nu, nu_m).powi(2) * m_ref(nu, nu_m)),
                ("G*A", c.g_a().value, g_ref(nu, nu_m) * a_ref(nu, nu_m)),
                ("1/M", c.inv_m(), 1.0 / m_ref(nu, nu_m)),
            ];
            for (name, got, want) in pairs {
                let err = (got - want).abs() / want.abs();
                assert!(
                    err <= rel,
                    "{name} at nu={nu}, nu_m={nu_m}: {got} vs {want}, rel err {err:e} > {rel:e}"
                );
                worst = worst.max(err / rel);
            }
        }
    }
    eprintln!("values: largest |rel err|/tol = {worst:.3}");
}

#[test]
fn analytic_slopes_match_central_differences() {
    let mut worst = 0.0_f64;
    let mut worst_rel = 0.0_f64;
    let mut unresolved = Vec::new();
    for &nu_m in &NU_MS {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for &fr in &NU_FRACTIONS {
            let nu = fr * nu_m;
            let c = cl.eval(nu).unwrap();
            for (name, pick) in picks() {
                // 𝔽, E, 𝓜, A vary on the scale ν near 0 (1/G); the others only on ν_m − ν,
                // limited so that ν − 2h ≥ 0.
                let h = if matches!(name, "F" | "E" | "M" | "A") {
                    step(nu, nu_m)
                } else {
                    (EPS.cbrt() * (nu_m - nu)).min(nu / 2.5)
                };
                let analytic = pick(&c).slope;
                let fd = central(|x| pick(&cl.eval(x).unwrap()).value, nu, h);
                // Rule: FD error bound (see common::central) + 16 ulp on the analytic slope.
                let tol = fd.tol + 16.0 * EPS * analytic.abs();
                let err = (analytic - fd.d).abs();
                assert!(
                    err <= tol,
                    "d{name}/dnu at nu={nu}, nu_m={nu_m}: analytic {analytic}, FD {} (tol {tol:e}, err {err:e})",
                    fd.d
                );
                worst = worst.max(err / tol);
                if fd.tol < 1e-3 * analytic.abs() {
                    worst_rel = worst_rel.max(err / analytic.abs());
                } else {
                    unresolved.push((name, nu_m, fr));
                }
            }
        }
    }
    eprintln!(
        "slopes: largest |err|/tol = {worst:.3}, largest relative deviation (FD resolved to 1e-3) = {worst_rel:.2e}; FD unresolved: {unresolved:?}"
    );
    // Only functions that saturate next to packing (𝔽, E, 𝓜, A → constants, h → 0, with
    // slopes ~ G'/G² far below ε·value/h) may be below the FD resolution there.
    assert!(
        unresolved
            .iter()
            .all(|u| matches!(u.0, "h" | "F" | "E" | "M" | "A") && u.2 >= 0.99),
        "{unresolved:?}"
    );
}

/// The derivatives at ν = 0 exactly (one-sided FD would be needed there; check instead the
/// closed-form limits G'(0) = 1, G''(0) = 5, g₀'(0) = 5/2, (G²E)'(0) = 5π/48,
/// (G²𝓜)'(0) = 15π/64 — each by hand from the definitions — and forward FD).
#[test]
fn dilute_limits_of_slopes() {
    use std::f64::consts::PI;
    let cl = JenkinsRichman::default();
    let c = cl.eval(0.0).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 8.0 * EPS * b.abs().max(1.0);
    assert!(close(c.g().slope, 1.0));
    assert!(close(c.d2g(), 5.0));
    assert!(close(c.g0().slope, 2.5));
    assert!(close(c.g2_e().slope, 5.0 * PI / 48.0));
    assert!(close(c.g2_m().slope, 15.0 * PI / 64.0));
    // Forward difference (f(h) − f(0))/h with error ≤ h·max|f''|/2 + 2·16ε|f|/h.
    let hstep = 1e-6;
    let c1 = cl.eval(hstep).unwrap();
    let fwd = (c1.h().value - c.h().value) / hstep;
    // |h''| ≤ 2·|c2| ≈ 12.5 near 0 (series coefficient, see h_series_near_zero).
    let tol = hstep * 12.5 / 2.0 * 1.5 + 32.0 * EPS / hstep;
    assert!(
        (fwd - c.h().slope).abs() <= tol,
        "h'(0): {} vs forward FD {fwd}",
        c.h().slope
    );
}

/// h of eq. (4.11) evaluated from its definition, −(ln(𝓜/𝔽))'/(2(ln(νG𝔽))'), with both
/// logarithmic derivatives by central differences of the printed 𝔽, 𝓜, G.
#[test]
fn h_matches_its_definition() {
    let mut worst = 0.0_f64;
    let mut worst_rel = 0.0_f64;
    for &nu_m in &NU_MS {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for &fr in &NU_FRACTIONS {
            let nu = fr * nu_m;
            let h = step(nu, nu_m);
            let num = central(|x| (m_ref(x, nu_m) / f_ref(x, nu_m)).ln(), nu, h);
            let den = central(|x| (x * g_ref(x, nu_m) * f_ref(x, nu_m)).ln(), nu, h);
            let h_def = -num.d / (2.0 * den.d);
            // Rule: h = −N/(2D) ⇒ δh ≤ (δN + 2|h|δD)/(2|D|); plus 64 ulp on the closed form.
            // (Where N is below its own round-off floor — G ≳ 1e12 — the check is vacuous.)
            let got = cl.eval(nu).unwrap().h().value;
            let tol = (num.tol + 2.0 * h_def.abs() * den.tol) / (2.0 * den.d.abs()) + 64.0 * EPS * got.abs();
            let err = (got - h_def).abs();
            assert!(
                err <= tol,
                "h at nu={nu}, nu_m={nu_m}: closed form {got}, definition {h_def}, err {err:e} > tol {tol:e}"
            );
            worst = worst.max(err / tol);
            if tol < 0.01 * got.abs() {
                worst_rel = worst_rel.max(err / h_def.abs());
            }
        }
    }
    eprintln!("h vs (4.11): largest |err|/tol = {worst:.3}, largest relative deviation = {worst_rel:.2e}");
}

/// Near ν = 0 the definition (4.11) is 0/0-like (both logarithmic derivatives ~ 1/ν); the
/// closed form must follow the series h = 1/2 − (23/20)ν + c₂ν² + c₃ν³ + …, whose
/// coefficients for ν_m = 0.65 come from a symbolic (sympy) expansion of the printed (4.11):
/// c₂ = 92/325 − 512/(25π), c₃ = −22979/42250 + 9472/(125π).
#[test]
fn h_series_near_zero() {
    use std::f64::consts::PI;
    let c2 = 92.0 / 325.0 - 512.0 / (25.0 * PI);
    let c3 = -22979.0 / 42250.0 + 9472.0 / (125.0 * PI);
    let cl = JenkinsRichman::default();
    assert_eq!(cl.eval(0.0).unwrap().h().value, 0.5);
    let mut worst = 0.0_f64;
    for nu in [1e-300, 1e-100, 1e-12, 1e-8, 1e-6, 1e-4, 1e-3] {
        let c = cl.eval(nu).unwrap();
        let series = 0.5 - 1.15 * nu + c2 * nu * nu;
        // Rule: truncation ≤ 2|c₃|ν³ (the ν⁴ term is < |c₃|ν³ for ν ≤ 1e-3) + 16 ulp of 1/2.
        let tol = 2.0 * c3.abs() * nu.powi(3) + 16.0 * EPS * 0.5;
        let err = (c.h().value - series).abs();
        assert!(err <= tol, "h({nu}) = {} vs series {series}", c.h().value);
        worst = worst.max(err / tol);
        // slope: h' = −23/20 + 2c₂ν + 3c₃ν² …
        let slope_series = -1.15 + 2.0 * c2 * nu;
        let tol_s = 2.0 * 3.0 * c3.abs() * nu * nu + 64.0 * EPS;
        assert!(
            (c.h().slope - slope_series).abs() <= tol_s,
            "h'({nu}) = {} vs series {slope_series}",
            c.h().slope
        );
    }
    eprintln!("h series: largest |err|/tol = {worst:.3}");
}
