//! Each printed Appendix 2 form (A2.8), (A2.9), (A2.11)–(A2.13) and the first-order balances
//! (6.57), (6.58), written out literally here (with α = 1, so Ω² = 𝒯, V² = B) only to show
//! where they fail, against the first-order closed forms of `boundary::sieve::first_order`
//! (verified against the derivative of the defining integrals in `first_order.rs`). Numbers are
//! recorded in docs/errata.md and docs/parts/sieve.md (run with --nocapture).

use super::first_order::{ADAPTIVE, E_W, along, diag, richardson, scales};
use boundary::sieve::first_order::{FirstOrderRates, Perturbation, ZerothOrder};
use boundary::sieve::monosized::Monosized;
use geometry::quad::Quadrature;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

const R_T: f64 = 0.6;
const R_TAU: f64 = 0.8;
/// B/(gσ) = α²V² with α = 1: (V_t², V_n², V_τ²).
const B: [f64; 3] = [0.4, 3.2, 0.9];
const Z: ZerothOrder = ZerothOrder {
    nu: 0.35,
    w: 0.9,
    lambda: 1.2,
};

/// Both sides are adaptive quadratures to 1e-13 of the same integrands (or closed forms):
/// equal to 1e-11 of the rate's size (100× the quadrature tolerance, for the sums).
const SAME: f64 = 1e-11;
/// A printed form "fails" when it misses by more than 1 % of the first-order correction itself.
const FAILS: f64 = 1e-2;

fn quad(f: impl FnMut(f64) -> f64, upper: f64) -> f64 {
    Quadrature::new(ADAPTIVE)
        .unwrap()
        .integrate(0.0, upper, f)
        .unwrap()
}

fn mono() -> Monosized {
    Monosized::new(R_T, R_TAU, E_W, diag(B), ADAPTIVE).unwrap()
}

fn dir(nu: f64, temperature: f64, lambda: f64, u: f64, dudy: f64) -> Perturbation {
    Perturbation {
        nu,
        temperature,
        lambda,
        u,
        dudy,
    }
}

/// The directions used: 𝒯₁, ν₁, λ₁, u₁, u₁′ alone.
fn directions() -> [(&'static str, Perturbation); 5] {
    [
        ("T_1", dir(0.0, -0.16, 0.0, 0.0, 0.0)),
        ("nu_1", dir(0.035, 0.0, 0.0, 0.0, 0.0)),
        ("lambda_1", dir(0.0, 0.0, 0.18, 0.0, 0.0)),
        ("u_1", dir(0.0, 0.0, 0.0, -0.27, 0.0)),
        ("u_1'", dir(0.0, 0.0, 0.0, 0.0, 0.22)),
    ]
}

/// One fibre family in the printed notation: the weight ratio r (r_t for t-fibres), the
/// prefactor ratio p (r_τ), V_p² (V_τ²) and R = (V_n² − V_p²)/(Ω₀² + V_p²), (6.17).
struct Family {
    r: f64,
    p: f64,
    b_pp: f64,
}

fn families() -> [Family; 2] {
    [
        Family {
            r: R_T,
            p: R_TAU,
            b_pp: B[2],
        },
        Family {
            r: R_TAU,
            p: R_T,
            b_pp: B[0],
        },
    ]
}

impl Family {
    fn a(&self, t0: f64) -> f64 {
        t0 + self.b_pp
    }
    fn big_r(&self, t0: f64) -> f64 {
        (B[1] - self.b_pp) / self.a(t0)
    }
}

/// (A2.8) as printed (prefactor 2(1+e_w)r_τ/(√2π^{3/2}), + u₁, ∫₀^{2π} in the u₁ term; the
/// ∂u₁/∂Y term read inside ν₀λ₀[…], the OCR's brackets being unbalanced), or with `fixed`
/// the sign −u₁ and ∫₀^{π/2} (the normalisation left as printed).
fn a2_8(f: &Family, p: &Perturbation, fixed: bool) -> f64 {
    let t0 = Z.w * Z.w;
    let (a, rr, r) = (f.a(t0), f.big_r(t0), f.r);
    let sq = |phi: f64| (1.0 + rr * phi.cos().powi(2)).sqrt() * (1.0 - r * phi.sin());
    let upper = if fixed { FRAC_PI_2 } else { 2.0 * PI };
    let sign = if fixed { -1.0 } else { 1.0 };
    let i_u = quad(|phi| sq(phi) * phi.cos().powi(2), upper);
    let i_g = quad(|phi| sq(phi) * (phi.cos().powi(2) - phi.cos().powi(3)), FRAC_PI_2);
    let c = PI.sqrt() / (2.0 * SQRT_2);
    let dl = p.nu * Z.lambda + Z.nu * p.lambda;
    2.0 * (1.0 + E_W) * f.p / (SQRT_2 * PI.powf(1.5))
        * (Z.nu
            * Z.lambda
            * (c * (1.0 - r / 2.0) * p.temperature
                + sign * p.u * a.sqrt() * i_u
                + 0.5 * p.dudy * a.sqrt() * i_g)
            + dl * c * ((1.0 - r / 2.0) * t0 + (2.0 / 3.0 * B[1] + f.b_pp / 3.0) - r / 4.0 * (B[1] + f.b_pp)))
}

/// (A2.11) as printed, with the prefactor α(Ω₀² + V_τ²) or (`fixed`) α(Ω₀² + V_τ²)^{1/2}.
fn a2_11(f: &Family, p: &Perturbation, fixed: bool) -> f64 {
    let t0 = Z.w * Z.w;
    let (a, rr, r) = (f.a(t0), f.big_r(t0), f.r);
    let dr = -(B[1] - f.b_pp) / (a * a);
    let t1 = p.temperature;
    let i1 = quad(
        |phi| {
            let c2 = phi.cos().powi(2);
            (1.0 + rr * c2).sqrt() * (a * dr * t1 * c2 + t1 * rr * c2) * (1.0 - r * phi.sin())
        },
        FRAC_PI_2,
    );
    let bracket = |c2: f64| a * (1.0 + rr * c2) - t0;
    let i2 = quad(
        |phi| {
            let c2 = phi.cos().powi(2);
            0.5 * dr * t1 * c2 / (1.0 + rr * c2).sqrt() * bracket(c2) * (1.0 - r * phi.sin())
        },
        FRAC_PI_2,
    );
    let i4 = quad(
        |phi| {
            let c2 = phi.cos().powi(2);
            (1.0 + rr * c2).sqrt() * bracket(c2) * (1.0 - r * phi.sin())
        },
        FRAC_PI_2,
    );
    let i3 = 0.5 * t1 / a * i4;
    let pre = if fixed { a.sqrt() } else { a };
    let dl = p.nu * Z.lambda + Z.nu * p.lambda;
    2.0 * (1.0 + E_W) * f.p * pre / (SQRT_2 * PI.powf(1.5)) * (Z.nu * Z.lambda * (i1 + i2 + i3) + dl * i4)
}

/// The first 𝒯₁ integral of (A2.11): identically zero, since (𝒯₀ + V_τ²) dR/d𝒯₀ = −R.
fn a2_11_first_integral(f: &Family) -> f64 {
    let t0 = Z.w * Z.w;
    let (a, rr) = (f.a(t0), f.big_r(t0));
    let dr = -(B[1] - f.b_pp) / (a * a);
    quad(
        |phi| {
            let c2 = phi.cos().powi(2);
            (1.0 + rr * c2).sqrt() * (a * dr * c2 + rr * c2) * (1.0 - f.r * phi.sin())
        },
        FRAC_PI_2,
    )
}

/// (A2.12) as printed.
fn a2_12(f: &Family, p: &Perturbation) -> f64 {
    let t0 = Z.w * Z.w;
    let (a, rr, r) = (f.a(t0), f.big_r(t0), f.r);
    let dr = -(B[1] - f.b_pp) / (a * a);
    let i32 = quad(
        |phi| (1.0 + rr * phi.cos().powi(2)).powf(1.5) * (1.0 - r * phi.sin()),
        FRAC_PI_2,
    );
    let i12 = quad(
        |phi| {
            let c2 = phi.cos().powi(2);
            1.5 * dr * p.temperature * c2 * (1.0 + rr * c2).sqrt() * (1.0 - r * phi.sin())
        },
        FRAC_PI_2,
    );
    let dl = p.nu * Z.lambda + Z.nu * p.lambda;
    (1.0 - E_W * E_W) * f.p / (SQRT_2 * PI.powf(1.5))
        * a.powf(1.5)
        * (Z.nu * Z.lambda * (1.5 / a * p.temperature * i32 + i12) + dl * i32)
}

fn open() -> f64 {
    (1.0 - R_T) * (1.0 - R_TAU)
}

/// Φ of (6.12) at first order: −u₁/[2(𝒯₀ + V_n²)]^{1/2}.
fn phi1(p: &Perturbation) -> f64 {
    -p.u / (2.0 * (Z.w * Z.w + B[1])).sqrt()
}

/// (A2.9) as printed.
fn a2_9(p: &Perturbation) -> f64 {
    let t0 = Z.w * Z.w;
    -open() / 2.0 * (Z.nu * p.temperature + p.nu * t0 + 2.0 * Z.nu * t0 * phi1(p) / PI.sqrt())
}

/// (A2.13) as printed (Ω₁² read as 𝒯₁, Φ as Φ₁).
fn a2_13(p: &Perturbation) -> f64 {
    let (t0, t1, bn, nu0) = (Z.w * Z.w, p.temperature, B[1], Z.nu);
    let s2 = t0 + bn;
    open() / (2f64.powf(1.5) * PI.sqrt() * s2.sqrt())
        * (nu0 * t0 * PI.sqrt() * phi1(p) * (3.0 + t0)
            + p.nu * t0 * (3.0 + 2.0 * t0)
            + 2.0 * s2 * nu0 * t1
            + nu0 * t1 / s2 * ((t0 / 2.0 + bn) + 2.0 * t0 * (1.5 * t0 + 2.0 * bn)))
        - open() * nu0 * t0 / 2.0 * p.u
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

fn closed(p: &Perturbation) -> FirstOrderRates {
    mono().first_order(&Z, p).unwrap()
}

/// (A2.8): normalisation 1/π (as (6.32); twice the linearisation of the printed (6.16)), the sign
/// of u₁ and the range ∫₀^{2π} of its integral.
#[test]
fn eq_a2_8_momentum() {
    for (name, p) in directions() {
        let c = closed(&p);
        let s = scales(&c.zeroth)[3];
        for (a, f) in families().iter().enumerate() {
            let want = c.momentum_by_fibre[a];
            let (lit, fix) = (a2_8(f, &p, false), a2_8(f, &p, true));
            println!(
                "(A2.8) fibre {a} {name}: closed {want:.10e}, printed {lit:.10e}, \
                 printed with -u, pi/2 {fix:.10e} (x pi {:.10e})",
                PI * fix
            );
            assert!(rel(PI * fix, want, s) <= SAME, "{name} fibre {a}");
            if want != 0.0 {
                // The printed normalisation alone is off by 1/π.
                assert!(rel(lit, want, want.abs()) > FAILS, "{name} fibre {a}");
            }
        }
    }
}

/// (A2.11): prefactor (Ω₀² + V_τ²) for (Ω₀² + V_τ²)^{1/2}, normalisation 1/π; no u₁, u₁′ terms
/// (those of the corrected (5.50)); the first 𝒯₁ integral vanishes identically.
#[test]
fn eq_a2_11_energy_supply() {
    for f in families() {
        let i1 = a2_11_first_integral(&f);
        println!("(A2.11) first integral / T_1: {i1:e}");
        // Round-off of a quadrature of terms of size |R| ≲ 3: 1e-14 × 3 × π/2.
        assert!(i1.abs() <= 1e-13);
    }
    for (name, p) in directions() {
        let c = closed(&p);
        let s = scales(&c.zeroth)[5];
        for (a, f) in families().iter().enumerate() {
            let want = c.energy_supply_by_fibre[a];
            let (lit, fix) = (a2_11(f, &p, false), a2_11(f, &p, true));
            println!(
                "(A2.11) fibre {a} {name}: closed {want:.10e}, printed {lit:.10e}, \
                 printed with ^(1/2) x pi {:.10e}",
                PI * fix
            );
            if name == "u_1" || name == "u_1'" {
                // The printed form has no slip or gradient terms: it gives 0.
                assert_eq!(lit, 0.0);
                assert!(rel(lit, want, want.abs()) > FAILS, "{name} fibre {a}");
            } else {
                assert!(rel(PI * fix, want, s) <= SAME, "{name} fibre {a}");
                assert!(rel(lit, want, want.abs()) > FAILS, "{name} fibre {a}");
            }
        }
    }
}

/// (A2.12): normalisation 1/π (twice the linearisation of the printed (6.21)); no u₁, u₁′ terms;
/// otherwise correct.
#[test]
fn eq_a2_12_dissipation() {
    for (name, p) in directions() {
        let c = closed(&p);
        let s = scales(&c.zeroth)[7];
        for (a, f) in families().iter().enumerate() {
            let want = c.dissipation_by_fibre[a];
            let lit = a2_12(f, &p);
            println!(
                "(A2.12) fibre {a} {name}: closed {want:.10e}, printed {lit:.10e} (x pi {:.10e})",
                PI * lit
            );
            if name == "u_1" || name == "u_1'" {
                assert_eq!(lit, 0.0);
                assert!(rel(lit, want, want.abs()) > FAILS, "{name} fibre {a}");
            } else {
                assert!(rel(PI * lit, want, s) <= SAME, "{name} fibre {a}");
                assert!(rel(lit, want, want.abs()) > FAILS, "{name} fibre {a}");
            }
        }
    }
}

/// (A2.9) is correct as printed (Φ read as Φ₁ of (6.12) with u₁); (A2.13) is not, in any
/// direction but u₁ (whose coefficient −(1/2) misses the −(3/4) of the linearised (5.44) too).
#[test]
fn eq_a2_9_and_a2_13_transport() {
    for (name, p) in directions() {
        let c = closed(&p);
        let sc = scales(&c.zeroth);
        let (m9, e13) = (a2_9(&p), a2_13(&p));
        println!(
            "(A2.9) {name}: closed {:.10e}, printed {m9:.10e}; (A2.13) {name}: closed {:.10e}, printed {e13:.10e}",
            c.momentum_transport, c.energy_transport
        );
        assert!(rel(m9, c.momentum_transport, sc[1]) <= SAME, "{name}");
        if name != "lambda_1" && name != "u_1'" {
            assert!(
                rel(e13, c.energy_transport, c.energy_transport.abs()) > FAILS,
                "{name}"
            );
        } else {
            // Neither form depends on λ₁ or u₁′.
            assert_eq!(e13, 0.0);
            assert_eq!(c.energy_transport, 0.0);
        }
    }
}

/// (6.57), (6.58) as printed, assembled from the corrected first-order rates, against the
/// directional derivatives of P and Q of `Monosized::rates`: P₁ = M₁^C + M̃₁^T has the sign of
/// (6.13); Q₁ = −P₀u₁ + 𝓕₁ − 𝓓₁ + Ẽ₁^T − (3/2)ṁ₁𝒯₀ has the signs of (6.18), −P₀ for −M₀^C, and
/// a term that does not vanish with the perturbation (the (3/2)ṁ𝒯 kept in (6.33) corrected).
#[test]
fn eq_6_57_6_58_balances() {
    let m = mono();
    for (name, p) in directions() {
        let c = m.first_order(&Z, &p).unwrap();
        let sc = scales(&c.zeroth);
        let d = richardson(0.1, |eps| {
            let (nu, w, u, dudy, lambda) = along(&Z, &p, eps);
            let r = m.rates(nu, w, u, dudy, lambda).unwrap();
            [r.pressure, r.energy_flux]
        });
        let t0 = Z.w * Z.w;
        let p_printed = c.momentum_collisional + c.momentum_transport;
        let q_printed = -c.zeroth.pressure * p.u + c.energy_supply - c.dissipation + c.energy_transport
            - 1.5 * c.zeroth.mass_flux * t0;
        println!(
            "(6.57) {name}: derivative {:.10e}, corrected {:.10e}, printed {p_printed:.10e}; \
             (6.58): derivative {:.10e}, corrected {:.10e}, printed {q_printed:.10e}",
            d.value[0], c.pressure, d.value[1], c.energy_flux
        );
        // The derivative's own bound (first_order.rs): 1e-9 of the size here.
        assert!(rel(c.pressure, d.value[0], sc[9]) <= 1e-9, "{name}");
        assert!(rel(c.energy_flux, d.value[1], sc[10]) <= 1e-9, "{name}");
        // The printed (6.57) misses by exactly 2M̃₁^T (the sign of M̃^T), far beyond the tolerance
        // (the open area makes M̃^T small: about 1 % of P₁ here).
        let miss = p_printed - d.value[0];
        assert!(rel(miss, 2.0 * c.momentum_transport, sc[9]) <= 1e-9, "{name}");
        if c.momentum_transport != 0.0 {
            assert!(miss.abs() > 1e3 * 1e-9 * sc[9], "{name}");
        }
        assert!(rel(q_printed, d.value[1], d.value[1].abs()) > FAILS, "{name}");
    }
}
