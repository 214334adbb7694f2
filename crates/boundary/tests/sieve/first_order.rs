//! First-order rates of Appendix 2 ([`Monosized::first_order`]) against (a) the directional
//! derivative of the verified full rates [`Monosized::rates`] and (b) the directional
//! derivative of the brute-force defining integrals of Chapter 5 (`reference::sieve`), both by
//! Richardson-extrapolated central differences with an error bound.

use boundary::reference::sieve::{collisional, transport};
use boundary::sieve::DEFAULT_RULE;
use boundary::sieve::first_order::{FirstOrderRates, Perturbation, ZerothOrder};
use boundary::sieve::monosized::{Monosized, MonosizedRates};
use boundary::{BoundaryError, FlowState, Vibration};
use geometry::quad::Rule;

pub const E_W: f64 = 0.85;

/// Verification rule: adaptive G7/K15 to 1e-13 relative.
pub const ADAPTIVE: Rule = Rule::Adaptive {
    abs_tol: 0.0,
    rel_tol: 1e-13,
    max_intervals: 2000,
};

/// Relative evaluation error of one [`Monosized::rates`] call (GL16 sums or adaptive to 1e-13:
/// ≤ 16 terms of round-off ≈ 45 ε, or the 1e-13 tolerance), taken as 1e-13 for both.
const RATES_EVAL_REL: f64 = 1e-13;

/// Relative evaluation error of the reference (`reference::sieve::REL_TOL` = 1e-10) × 10: the
/// adaptive error estimate is not a strict bound, and the conditional-Gaussian moments add their
/// own 1e-12.
const REF_EVAL_REL: f64 = 1e-9;

pub fn diag(b: [f64; 3]) -> Vibration {
    Vibration::from_matrix([[b[0], 0.0, 0.0], [0.0, b[1], 0.0], [0.0, 0.0, b[2]]]).unwrap()
}

/// A Richardson-extrapolated central difference of `g` at 0 and its error bound.
///
/// D(h) = (g(h) − g(−h))/(2h); R(h) = (4D(h/2) − D(h))/3 removes the h² term. The estimate
/// is R(h/2); its truncation error is bounded by |R(h/2) − R(h)| (R(h)'s own error is 16 times
/// larger, so the difference over-estimates R(h/2)'s), and evaluation errors of absolute size δ
/// enter R(h/2) at most as 6δ/h (sum of |coefficients| over 2h).
pub struct Derivative<const N: usize> {
    pub value: [f64; N],
    /// Truncation estimate |R(h/2) − R(h)|.
    pub truncation: [f64; N],
    /// Noise amplification 6/h (multiply by δ).
    pub noise_gain: f64,
}

pub fn richardson<const N: usize>(h: f64, mut g: impl FnMut(f64) -> [f64; N]) -> Derivative<N> {
    let d = |g: &mut dyn FnMut(f64) -> [f64; N], x: f64| {
        let (p, m) = (g(x), g(-x));
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = (p[k] - m[k]) / (2.0 * x);
        }
        out
    };
    let (d1, d2, d4) = (d(&mut g, h), d(&mut g, h / 2.0), d(&mut g, h / 4.0));
    let mut value = [0.0; N];
    let mut truncation = [0.0; N];
    for k in 0..N {
        let r1 = (4.0 * d2[k] - d1[k]) / 3.0;
        let r2 = (4.0 * d4[k] - d2[k]) / 3.0;
        value[k] = r2;
        truncation[k] = (r2 - r1).abs();
    }
    Derivative {
        value,
        truncation,
        noise_gain: 6.0 / h,
    }
}

/// The outputs compared, in order: ṁ, M̃^T, Ẽ^T, M^C_t, M^C_τ, 𝓕_t, 𝓕_τ, 𝓓_t, 𝓓_τ, P, Q.
pub const NAMES: [&str; 11] = [
    "m_dot", "M~T", "E~T", "MC_t", "MC_tau", "F_t", "F_tau", "D_t", "D_tau", "P", "Q",
];

pub fn full(m: &MonosizedRates) -> [f64; 11] {
    [
        m.mass_flux,
        m.momentum_transport,
        m.energy_transport,
        m.momentum_by_fibre[0],
        m.momentum_by_fibre[1],
        m.energy_supply_by_fibre[0],
        m.energy_supply_by_fibre[1],
        m.dissipation_by_fibre[0],
        m.dissipation_by_fibre[1],
        m.pressure,
        m.energy_flux,
    ]
}

pub fn first(m: &FirstOrderRates) -> [f64; 11] {
    [
        m.mass_flux,
        m.momentum_transport,
        m.energy_transport,
        m.momentum_by_fibre[0],
        m.momentum_by_fibre[1],
        m.energy_supply_by_fibre[0],
        m.energy_supply_by_fibre[1],
        m.dissipation_by_fibre[0],
        m.dissipation_by_fibre[1],
        m.pressure,
        m.energy_flux,
    ]
}

/// The size of each zeroth-order rate, on which evaluation errors are measured (𝓕 vanishes
/// with B, so it is measured with 𝓓; Q and P with all the terms that make them up).
pub fn scales(r: &MonosizedRates) -> [f64; 11] {
    let (f, d) = (r.energy_supply.abs(), r.dissipation);
    let q = f + d + r.energy_transport + 1.5 * r.mass_flux * 4.0;
    [
        r.mass_flux,
        r.momentum_transport.abs(),
        r.energy_transport,
        r.momentum_collisional.abs(),
        r.momentum_collisional.abs(),
        f + d,
        f + d,
        d,
        d,
        r.momentum_collisional.abs() + r.momentum_transport.abs(),
        q + r.momentum_collisional.abs(),
    ]
}

/// The point at distance ε along the perturbation: (ν, w, u, ∂u/∂Y, λ) with w² = 𝒯₀ + ε𝒯₁.
pub fn along(z: &ZerothOrder, p: &Perturbation, eps: f64) -> (f64, f64, f64, f64, f64) {
    (
        z.nu + eps * p.nu,
        (z.w * z.w + eps * p.temperature).sqrt(),
        eps * p.u,
        eps * p.dudy,
        z.lambda + eps * p.lambda,
    )
}

pub fn zeroth_states() -> [ZerothOrder; 3] {
    [
        ZerothOrder {
            nu: 0.35,
            w: 0.9,
            lambda: 1.2,
        },
        // Dilute and hot.
        ZerothOrder {
            nu: 0.05,
            w: 2.5,
            lambda: 0.3,
        },
        // Dense and cold (the bottom of a deep bed).
        ZerothOrder {
            nu: 0.55,
            w: 0.15,
            lambda: 3.0,
        },
    ]
}

/// Each perturbation component alone (so every coefficient is checked by itself), then all
/// together; sizes relative to the zeroth-order state (ν₁/ν₀, 𝒯₁/𝒯₀ of a few per cent …).
pub fn perturbations(z: &ZerothOrder) -> Vec<Perturbation> {
    let zero = Perturbation {
        nu: 0.0,
        temperature: 0.0,
        lambda: 0.0,
        u: 0.0,
        dudy: 0.0,
    };
    let (t0, w0) = (z.w * z.w, z.w);
    vec![
        Perturbation {
            nu: 0.1 * z.nu,
            ..zero
        },
        Perturbation {
            temperature: -0.2 * t0,
            ..zero
        },
        Perturbation {
            lambda: 0.15 * z.lambda,
            ..zero
        },
        Perturbation { u: -0.3 * w0, ..zero },
        Perturbation {
            dudy: 0.25 * w0,
            ..zero
        },
        Perturbation {
            nu: -0.07 * z.nu,
            temperature: 0.15 * t0,
            lambda: -0.1 * z.lambda,
            u: 0.2 * w0,
            dudy: -0.3 * w0,
        },
    ]
}

pub fn vibrations() -> [[f64; 3]; 5] {
    [
        [0.0; 3],
        [1.0; 3],
        [0.4, 3.2, 0.9],
        [0.0, 4.0, 0.0],
        // Tangential only: R < 0 on both families.
        [2.0, 0.0, 0.5],
    ]
}

/// (a) Every first-order rate equals the directional derivative of [`Monosized::rates`] at the
/// zeroth-order state, with the default rule (GL16: the closed forms and the differences see the
/// same nodes) and with the adaptive rule.
#[test]
fn first_order_is_derivative_of_full_rates() {
    // h = 0.1 on perturbations of ≤ 0.3 relative: steps ≤ 3e-2 relative, so the h⁴ truncation is
    // ~1e-9 and the noise 6δ/h = 60δ.
    let h = 0.1;
    let mut worst = 0.0f64;
    let mut count = 0;
    for rule in [DEFAULT_RULE, ADAPTIVE] {
        for (r_t, r_tau) in [(0.6, 0.8), (0.9, 0.3), (0.5, 0.5)] {
            for b in vibrations() {
                let mono = Monosized::new(r_t, r_tau, E_W, diag(b), rule).unwrap();
                for z in zeroth_states() {
                    for p in perturbations(&z) {
                        let got = mono.first_order(&z, &p).unwrap();
                        let s = scales(&got.zeroth);
                        let want = richardson(h, |eps| {
                            let (nu, w, u, dudy, lambda) = along(&z, &p, eps);
                            full(&mono.rates(nu, w, u, dudy, lambda).unwrap())
                        });
                        let g = first(&got);
                        for k in 0..11 {
                            let delta = RATES_EVAL_REL * s[k];
                            let bound = want.truncation[k] + want.noise_gain * delta;
                            // Twice the bound, plus the closed form's own round-off (δ).
                            let tol = 2.0 * bound + delta;
                            let dev = (g[k] - want.value[k]).abs();
                            assert!(
                                dev <= tol,
                                "{rule:?} r = ({r_t}, {r_tau}) B = {b:?} {z:?} {p:?}: {}: closed {} vs \
                                 derivative {} (dev {dev:e}, tol {tol:e})",
                                NAMES[k],
                                g[k],
                                want.value[k]
                            );
                            // The bound is not vacuous: far below the size of the rates.
                            assert!(bound <= 1e-8 * s[k], "{}: bound {bound:e}", NAMES[k]);
                            worst = worst.max(dev / s[k]);
                            count += 1;
                        }
                    }
                }
            }
        }
    }
    println!("first order vs derivative of rates: {count} comparisons, worst |dev|/scale {worst:e}");
}

/// (b) The collisional and transport first-order rates equal the directional derivative of the
/// brute-force defining integrals (5.19), (5.24), (5.42), (5.28), (5.45), (5.46) of
/// `reference::sieve` (exact in slip and gradient, nested adaptive quadrature over φ and the
/// conditional Gaussian): the linearisation of Chapter 5 and the first-order rates agree.
#[test]
fn first_order_is_derivative_of_defining_integrals() {
    let h = 0.1;
    let mut worst = 0.0f64;
    for (r_t, r_tau) in [(0.6, 0.8), (0.9, 0.3)] {
        for b in [[0.0; 3], [0.4, 3.2, 0.9], [2.0, 0.0, 0.5]] {
            let vib = diag(b);
            let mono = Monosized::new(r_t, r_tau, E_W, vib, ADAPTIVE).unwrap();
            let (s_t, s_tau) = (1.0 / r_t, 1.0 / r_tau);
            for z in [zeroth_states()[0], zeroth_states()[2]] {
                let ps = perturbations(&z);
                // The temperature, slip and gradient directions (ν and λ enter the prefactor
                // only) and the mixed one.
                for p in [ps[1], ps[3], ps[4], ps[5]] {
                    let got = mono.first_order(&z, &p).unwrap();
                    let want = richardson(h, |eps| {
                        let (nu, w, u, dudy, lambda) = along(&z, &p, eps);
                        let mut g = [[0.0; 3]; 3];
                        g[1][1] = dudy;
                        let flow = FlowState {
                            nu,
                            temperature: w * w,
                            slip: [0.0, -u, 0.0],
                            grad_u: Some(g),
                        };
                        let tr = transport(s_t, s_tau, 1.0, &flow, &vib).unwrap();
                        let c = collisional(s_t, s_tau, 1.0, E_W, lambda, &flow, &vib).unwrap();
                        [
                            tr.mass_flux,
                            tr.momentum_transport[1],
                            tr.energy_transport,
                            c.momentum[0][1],
                            c.momentum[1][1],
                            c.energy_supply[0],
                            c.energy_supply[1],
                            c.dissipation[0],
                            c.dissipation[1],
                        ]
                    });
                    let s = scales(&got.zeroth);
                    let g = first(&got);
                    if (r_t, b) == (0.6, [0.4, 3.2, 0.9]) && z == zeroth_states()[0] {
                        // The numbers quoted in docs/errata.md.
                        for k in 0..9 {
                            println!(
                                "{p:?} {}: closed {:.10e}, defining {:.10e}",
                                NAMES[k], g[k], want.value[k]
                            );
                        }
                    }
                    for k in 0..9 {
                        let delta = REF_EVAL_REL * s[k];
                        let bound = want.truncation[k] + want.noise_gain * delta;
                        // Twice the bound, plus the closed form's adaptive quadrature (1e-13).
                        let tol = 2.0 * bound + 1e-12 * s[k];
                        let dev = (g[k] - want.value[k]).abs();
                        assert!(
                            dev <= tol,
                            "r = ({r_t}, {r_tau}) B = {b:?} {z:?} {p:?}: {}: closed {} vs defining \
                             {} (dev {dev:e}, tol {tol:e})",
                            NAMES[k],
                            g[k],
                            want.value[k]
                        );
                        assert!(bound <= 1e-6 * s[k], "{}: bound {bound:e}", NAMES[k]);
                        worst = worst.max(dev / s[k]);
                    }
                }
            }
        }
    }
    println!("first order vs derivative of defining integrals: worst |dev|/scale {worst:e}");
}

/// The first-order rates are linear in the perturbation: the sum of the single-component
/// corrections is the correction of the sum, and doubling doubles (to round-off, 1e-14 of the
/// rates' size: a handful of products per term).
#[test]
fn first_order_is_linear() {
    let mono = Monosized::new(0.6, 0.8, E_W, diag([0.4, 3.2, 0.9]), DEFAULT_RULE).unwrap();
    let z = zeroth_states()[0];
    let ps = perturbations(&z);
    let total = first(&mono.first_order(&z, &ps[5]).unwrap());
    let parts: Vec<[f64; 11]> = [ps[0], ps[1], ps[2], ps[3], ps[4]]
        .iter()
        .zip([-0.7, -0.75, -2.0 / 3.0, -2.0 / 3.0, -1.2])
        .map(|(p, c)| {
            let scaled = Perturbation {
                nu: c * p.nu,
                temperature: c * p.temperature,
                lambda: c * p.lambda,
                u: c * p.u,
                dudy: c * p.dudy,
            };
            first(&mono.first_order(&z, &scaled).unwrap())
        })
        .collect();
    let s = scales(&mono.rates(z.nu, z.w, 0.0, 0.0, z.lambda).unwrap());
    for k in 0..11 {
        let sum: f64 = parts.iter().map(|q| q[k]).sum();
        assert!(
            (sum - total[k]).abs() <= 1e-14 * s[k],
            "{}: {sum} vs {}",
            NAMES[k],
            total[k]
        );
    }
}

/// At zero perturbation every correction is zero, and the zeroth-order rates are
/// `Monosized::rates` at u = 0.
#[test]
fn zero_perturbation_gives_zero() {
    let mono = Monosized::new(0.6, 0.8, E_W, diag([0.4, 3.2, 0.9]), DEFAULT_RULE).unwrap();
    let z = zeroth_states()[1];
    let p = Perturbation {
        nu: 0.0,
        temperature: 0.0,
        lambda: 0.0,
        u: 0.0,
        dudy: 0.0,
    };
    let r = mono.first_order(&z, &p).unwrap();
    assert!(first(&r).iter().all(|v| *v == 0.0), "{r:?}");
    assert_eq!(r.zeroth, mono.rates(z.nu, z.w, 0.0, 0.0, z.lambda).unwrap());
}

fn out_of_range(r: Result<FirstOrderRates, BoundaryError>) -> &'static str {
    match r {
        Err(BoundaryError::OutOfRange { name, .. }) => name,
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

/// Bad input gets a typed error naming the parameter; valid but extreme input that overflows is
/// reported, not returned.
#[test]
fn first_order_rejects_bad_input() {
    let mono = Monosized::new(0.6, 0.8, E_W, diag([0.4, 3.2, 0.9]), DEFAULT_RULE).unwrap();
    let z = zeroth_states()[0];
    let p = perturbations(&z)[5];
    for (bad, name) in [
        (Perturbation { nu: f64::NAN, ..p }, "nu_1"),
        (
            Perturbation {
                temperature: f64::INFINITY,
                ..p
            },
            "T_1",
        ),
        (Perturbation { lambda: 1e200, ..p }, "lambda_1"),
        (Perturbation { u: -1e151, ..p }, "u_1"),
        (
            Perturbation {
                dudy: f64::NEG_INFINITY,
                ..p
            },
            "du_1/dY",
        ),
    ] {
        assert_eq!(out_of_range(mono.first_order(&z, &bad)), name);
    }
    for (bad, name) in [
        (ZerothOrder { nu: 1.0, ..z }, "nu"),
        (ZerothOrder { w: 0.0, ..z }, "w"),
        (ZerothOrder { w: f64::NAN, ..z }, "w"),
        (ZerothOrder { lambda: -1.0, ..z }, "lambda_i"),
    ] {
        let n = out_of_range(mono.first_order(&bad, &p));
        assert!(n.contains(name), "{n} vs {name}");
    }
    // w₀ = 1e75 (𝒯₀ = 1e150) and λ₁ = 1e150: 𝓓₁ ∝ λ₁𝒯₀^{3/2} overflows.
    let hot = ZerothOrder {
        nu: 0.3,
        w: 1e75,
        lambda: 1.0,
    };
    let big = Perturbation { lambda: 1e150, ..p };
    assert!(matches!(
        mono.first_order(&hot, &big),
        Err(BoundaryError::NotRepresentable { .. })
    ));
}

/// The default rule (GL16) against the adaptive rule for the first-order rates, including the
/// new 1/σ_s integrals of the 𝒯₁ terms, in the corners where GL16 is least accurate for the
/// zeroth-order rates (`docs/parts/sieve.md`, "Default rule"): R → −1 (B_NN = 0, 𝒯₀ small) and
/// R ≫ 1 (vertical vibration, 𝒯₀ small). Measured values in docs/parts/sieve.md.
#[test]
fn default_rule_vs_adaptive_first_order() {
    // (B, w₀, allowed relative deviation, on the zeroth-order rate's size × 0.3, the largest
    // relative perturbation). Rule: 10× the deviation measured when this rule was checked
    // (docs/parts/sieve.md: 3.7e-16 → round-off 1e-14 there, 2.0e-10, 4.1e-8, 3.0e-10); the
    // test guards the documented accuracy against regressions, it does not derive it.
    let cases = [
        ([0.5, 2.0, 0.5], 1.0, 1e-14),
        ([2.0, 0.0, 0.5], 0.3, 2e-9),
        ([2.0, 0.0, 0.5], 0.1, 4e-7),
        ([0.0, 3.0, 0.0], 0.0316, 3e-9),
    ];
    for (b, w, allowed) in cases {
        let z = ZerothOrder {
            nu: 0.4,
            w,
            lambda: 1.1,
        };
        let gl = Monosized::new(0.6, 0.8, E_W, diag(b), DEFAULT_RULE).unwrap();
        let ad = Monosized::new(0.6, 0.8, E_W, diag(b), ADAPTIVE).unwrap();
        let mut worst = 0.0f64;
        for p in perturbations(&z) {
            let (x, y) = (gl.first_order(&z, &p).unwrap(), ad.first_order(&z, &p).unwrap());
            let s = scales(&y.zeroth);
            let rho = 0.3;
            let (fx, fy) = (first(&x), first(&y));
            for k in 0..11 {
                worst = worst.max((fx[k] - fy[k]).abs() / (rho * s[k]));
            }
        }
        println!("GL16 vs adaptive, first order, B = {b:?}, w0 = {w}: worst {worst:e}");
        assert!(worst <= allowed, "B = {b:?}, w0 = {w}: {worst:e}");
    }
}
