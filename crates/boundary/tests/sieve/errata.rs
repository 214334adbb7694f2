//! Each suspected erratum of the sieve equations, confirmed or refuted against the defining
//! integrals (`boundary::reference::sieve`). The printed forms are written out here only to
//! show that they fail; numbers are recorded in docs/parts/sieve.md (run with --nocapture).

use boundary::reference::sieve::{accessible_length, collisional, open_area_fraction, transport};
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::{FlowState, Vibration};
use geometry::sieve::{Fibre, SieveMesh};
use std::f64::consts::PI;

/// Reference tolerance (1e-10 relative integrations) × 100.
const REF_TOL: f64 = 1e-8;

fn at_rest(t: f64) -> FlowState {
    FlowState::at_rest(0.3, t)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// (5.20): (1 − r_t)(1 − r_t) → (1 − r_t)(1 − r_τ) (open area of a disc centre in a rectangle).
#[test]
fn eq_5_20_open_area() {
    let (s_t, s_tau) = (1.7, 1.25);
    let (r_t, r_tau) = (1.0 / s_t, 1.0 / s_tau);
    let open = open_area_fraction(s_t, s_tau, 1.0);
    println!(
        "(5.20) open area: reference {open:.12}, (1-r_t)(1-r_tau) {:.12}, printed (1-r_t)^2 {:.12}",
        (1.0 - r_t) * (1.0 - r_tau),
        (1.0 - r_t).powi(2)
    );
    assert!(rel((1.0 - r_t) * (1.0 - r_tau), open) < REF_TOL);
    assert!(rel((1.0 - r_t).powi(2), open) > 1.0);
}

/// (5.44): printed {3/2 √πΦ erfc(−Φ) + e^{−Φ²}(1 + (2T + B)/(T + B))}; corrected
/// {3√πΦ erfc(−Φ) + e^{−Φ²}(3 + T/(T + B))} (`SieveBoundary`'s Ẽ^T). At rest without vibration the printed form is
/// 3/4 of the integral (effusion carries 2T per unit mass).
#[test]
fn eq_5_44_energy_transport() {
    let b_nn = 0.7;
    let vib = Vibration::from_matrix([[0.2, 0.0, 0.0], [0.0, b_nn, 0.0], [0.0, 0.0, 0.4]]).unwrap();
    let sieve = SieveBoundary::new(
        SieveMesh::new(1.7, 1.25).unwrap(),
        &[SieveSpecies::new(1.0, 0.8).unwrap()],
        vib,
        DEFAULT_RULE,
    )
    .unwrap();
    for v_n in [0.0, 0.3, -0.5] {
        let t = 0.8;
        let flow = FlowState {
            slip: [0.0, v_n, 0.0],
            ..at_rest(t)
        };
        let rf = transport(1.7, 1.25, 1.0, &flow, &vib).unwrap();
        let f = rf.open_fraction;
        let sn = (t + b_nn).sqrt();
        let phi = v_n / (2.0f64.sqrt() * sn);
        let pre = 0.3 * t * f * sn / (2.0 * (2.0 * PI).sqrt());
        let e = libm::erfc(-phi);
        let printed =
            pre * (1.5 * PI.sqrt() * phi * e + (-phi * phi).exp() * (1.0 + (2.0 * t + b_nn) / (t + b_nn)));
        // The corrected form is the library's (one implementation, `boundary::sieve`).
        let corrected = sieve.evaluate(0, &flow, 1.0).unwrap().energy_transport;
        println!(
            "(5.44) v_N = {v_n}: reference {:.10e}, corrected {corrected:.10e}, printed {printed:.10e} (ratio {:.4})",
            rf.energy_transport,
            printed / rf.energy_transport
        );
        assert!(rel(corrected, rf.energy_transport) < REF_TOL);
        assert!(rel(printed, rf.energy_transport) > 0.1);
    }
    let rf = transport(1.7, 1.25, 1.0, &at_rest(1.0), &Vibration::NONE).unwrap();
    let printed = 0.3 * rf.open_fraction * 1.5 / (2.0 * PI).sqrt();
    assert!(rel(printed / rf.energy_transport, 0.75) < REF_TOL);
}

/// (5.27) is right: −ρ(T/2) f erfc(−Φ) N.
#[test]
fn eq_5_27_confirmed() {
    let vib = Vibration::from_matrix([[0.2, 0.0, 0.0], [0.0, 0.7, 0.0], [0.0, 0.0, 0.4]]).unwrap();
    let flow = FlowState {
        slip: [0.1, 0.3, 0.0],
        ..at_rest(0.8)
    };
    let rf = transport(1.7, 1.25, 1.0, &flow, &vib).unwrap();
    let phi = 0.3 / (2.0f64.sqrt() * 1.5f64.sqrt());
    let printed = -0.3 * 0.8 / 2.0 * rf.open_fraction * libm::erfc(-phi);
    assert!(rel(printed, rf.momentum_transport[1]) < REF_TOL);
    assert!(rf.momentum_transport[0].abs() + rf.momentum_transport[2].abs() < REF_TOL * printed.abs());
}

/// (5.33): the N term, the τ·B·N coefficient and the overall normalisation (ratio π to the
/// defining integral; Chapter 6's (6.16) has 2π), on a mesh the species passes.
#[test]
fn eq_5_33_terms_and_normalisation() {
    let (s_t, s_tau) = (1.7, 1.25);
    let (r_t, r_tau) = (1.0 / s_t, 1.0 / s_tau);
    let (e, lambda, nu, t) = (0.8, 1.3, 0.3, 0.9);
    let (b22, b33, b23) = (2.0, 0.8, -0.1);
    let vib = Vibration::from_matrix([[0.5, 0.0, 0.0], [0.0, b22, b23], [0.0, b23, b33]]).unwrap();
    let rf = collisional(s_t, s_tau, 1.0, e, lambda, &at_rest(t), &vib).unwrap();
    let k = nu * (1.0 + e) * lambda * r_tau;
    let bracket = |c: f64| (1.0 - r_t / 2.0) * t + (2.0 / 3.0 * b22 + b33 / 3.0) - c * r_t * (b22 + b33);
    // Printed prefactor 2/(√2π^{3/2}) · π^{1/2}/(2√2) = 1/(2π).
    let printed_n = k / (2.0 * PI) * bracket(1.0);
    let corrected_n = k / 2.0 * bracket(0.25);
    let printed_tau = k / (3.0 * PI) * (1.0 - r_t / 2.0) * b23;
    let corrected_tau = k / 3.0 * (1.0 - 0.75 * r_t) * b23;
    println!(
        "(5.33) N: reference {:.10e}, corrected {corrected_n:.10e}, printed {printed_n:.10e}; printed*pi {:.10e}",
        rf.momentum[0][1],
        printed_n * PI
    );
    println!(
        "(5.33) tau.B.N: reference {:.10e}, corrected (1-3r_t/4) {corrected_tau:.10e}, printed (1-r_t/2)*pi {:.10e}",
        rf.momentum[0][2],
        printed_tau * PI
    );
    assert!(rel(corrected_n, rf.momentum[0][1]) < REF_TOL);
    assert!(rel(corrected_tau, rf.momentum[0][2]) < REF_TOL);
    assert!(rel(printed_n * PI, rf.momentum[0][1]) > 0.1);
    assert!(rel(printed_tau * PI, rf.momentum[0][2]) > 0.05);
    // With the r_t/4 correction the printed normalisation is 1/π of the integral.
    assert!(rel(k / (2.0 * PI) * bracket(0.25) * PI, rf.momentum[0][1]) < REF_TOL);
    // (6.16): prefactor (1+e)νλr_τ/(√2π^{3/2}) · π^{1/2}α²/(2√2) = 1/(4π): ratio 2π.
    assert!(rel(k / (4.0 * PI) * bracket(0.25) * 2.0 * PI, rf.momentum[0][1]) < REF_TOL);
}

/// (5.36)–(5.39), cannot pass with S_τ < σ < S_t: C₂ (5.38) is right, C₁ (5.37) is not
/// ("3/4 + r_τ/4" must be 1), "B" is C₂, the τ-fibre T coefficient of (5.39) fails the same way.
#[test]
fn eq_5_36_to_5_39_cannot_pass() {
    let (s_t, s_tau): (f64, f64) = (1.4, 0.8);
    let (r_t, r_tau) = (1.0 / s_t, 1.0 / s_tau);
    let (e, lambda, nu) = (0.8, 1.3, 0.3);
    let s = 1.0 / r_tau;
    let c2_printed = (1.0 - r_t / r_tau) / (3.0 * r_tau.powi(3)) + r_t / (12.0 * r_tau.powi(4));
    let c1_printed = (1.0 - r_t / r_tau) * (3.0 / (4.0 * r_tau) + (3.0 * (1.0 / r_tau).asin()).sin() / 12.0)
        + r_t / (2.0 * r_tau * r_tau) * (0.75 + r_tau / 4.0 - 1.0 / (6.0 * r_tau * r_tau));
    let q = r_t * s;
    let c1_corrected = s * (1.0 - q / 2.0) - s.powi(3) * (1.0 / 3.0 - q / 4.0);
    // C₁ and C₂ separately: B = diag(0, b, 0) isolates C₁·b, B = diag(0, 0, b) gives C₂·b.
    let k = nu * (1.0 + e) * lambda * r_tau / 2.0;
    let t = 1e-12; // T → 0 leaves the V² terms (T itself enters as (C₁ + C₂)T).
    let b = 1.0;
    let r1 = collisional(
        s_t,
        s_tau,
        1.0,
        e,
        lambda,
        &at_rest(t),
        &Vibration::from_matrix([[0.0; 3], [0.0, b, 0.0], [0.0; 3]]).unwrap(),
    )
    .unwrap();
    let r2 = collisional(
        s_t,
        s_tau,
        1.0,
        e,
        lambda,
        &at_rest(t),
        &Vibration::from_matrix([[0.0; 3], [0.0; 3], [0.0, 0.0, b]]).unwrap(),
    )
    .unwrap();
    let c1_ref = (r1.momentum[0][1] / k - (c1_corrected + c2_printed) * t) / b;
    let c2_ref = (r2.momentum[0][1] / k - (c1_corrected + c2_printed) * t) / b;
    println!("(5.37) C1: reference {c1_ref:.10}, corrected {c1_corrected:.10}, printed {c1_printed:.10}");
    println!("(5.38) C2: reference {c2_ref:.10}, printed {c2_printed:.10}");
    assert!(rel(c1_corrected, c1_ref) < REF_TOL && rel(c2_printed, c2_ref) < REF_TOL);
    assert!(rel(c1_printed, c1_ref) > 1e-3);
    // τ·B·N coefficient: 2C₂ (the printed "B" is C₂ with the 1/π normalisation and factor √2/√2).
    let b23 = 0.1;
    let r3 = collisional(
        s_t,
        s_tau,
        1.0,
        e,
        lambda,
        &at_rest(1.0),
        &Vibration::from_matrix([[0.0; 3], [0.0, 0.5, b23], [0.0, b23, 0.5]]).unwrap(),
    )
    .unwrap();
    assert!(rel(2.0 * k * c2_printed * b23, r3.momentum[0][2]) < REF_TOL);
    // τ-fibres (5.39): T coefficient r_t·(1/(2r_τ)) (prefactor r_t, weight r_τ, sin φ_max = 1/r_τ);
    // printed r_t[(3/8)r_t/r_τ² + (1/8) r_t/r_τ].
    let rt = collisional(s_t, s_tau, 1.0, e, lambda, &at_rest(1.0), &Vibration::NONE).unwrap();
    let kt = nu * (1.0 + e) * lambda / 2.0;
    let coef_ref = rt.momentum[1][1] / kt;
    let coef_printed = r_t * (3.0 / 8.0 * r_t / (r_tau * r_tau) + r_t / (8.0 * r_tau));
    println!(
        "(5.39) T coefficient: reference {coef_ref:.10}, corrected r_t/(2 r_tau) {:.10}, printed {coef_printed:.10}",
        r_t / (2.0 * r_tau)
    );
    assert!(rel(r_t / (2.0 * r_tau), coef_ref) < REF_TOL);
    assert!(rel(coef_printed, coef_ref) > 1e-2);
}

/// φ_max: the same asin(min(S_t, S_τ)/σ) for both families (the text after (5.51) gives
/// asin(1/r_t) for τ-fibres).
#[test]
fn phi_max_both_families() {
    let (s_t, s_tau) = (0.8, 0.6);
    let rf = collisional(s_t, s_tau, 1.0, 0.8, 1.0, &at_rest(1.0), &Vibration::NONE).unwrap();
    let expected = 0.6f64.asin();
    println!(
        "phi_max: reference t-fibres {:.12}, tau-fibres {:.12}; asin(1/r_tau) {expected:.12}, printed asin(1/r_t) {:.12}",
        rf.phi_range[0].1,
        rf.phi_range[1].1,
        0.8f64.asin()
    );
    for a in 0..2 {
        assert!((rf.phi_range[a].1 - expected).abs() < 1e-12 && (rf.phi_range[a].0 + expected).abs() < 1e-12);
    }
}

/// (A1.15): ∫_cell ∫ F dφ dt = 2∫_0^{φ_max} F (S_t − σ sin φ) dφ, 4× the printed form. F = 1.
#[test]
fn eq_a1_15_factor_four() {
    let (s_t, s_tau) = (1.7, 1.25);
    let brute = geometry::quad::adaptive(
        |p| accessible_length(s_t, s_tau, 1.0, Fibre::T, p),
        -PI / 2.0,
        PI / 2.0,
        0.0,
        1e-11,
        400,
    )
    .unwrap()
    .value;
    let printed = (s_t * PI / 2.0 - 1.0) / 2.0;
    println!(
        "(A1.15) F = 1: brute {brute:.10}, printed {printed:.10}, ratio {:.10}",
        brute / printed
    );
    assert!(rel(brute / printed, 4.0) < 1e-9);
}

/// (5.50): prefactor r_τ (printed r_t) for t-fibres; (5.50)–(5.51) otherwise right apart from
/// the normalisation π; R_3i is (5.32).
#[test]
fn eq_5_50_5_51() {
    let (s_t, s_tau) = (1.7, 1.25);
    let (r_t, r_tau) = (1.0 / s_t, 1.0 / s_tau);
    let (e, lambda, nu, t) = (0.8, 1.3, 0.3, 0.9);
    let (b22, b33) = (2.0, 0.8);
    let vib = Vibration::from_matrix([[0.5, 0.0, 0.0], [0.0, b22, 0.0], [0.0, 0.0, b33]]).unwrap();
    let rf = collisional(s_t, s_tau, 1.0, e, lambda, &at_rest(t), &vib).unwrap();
    let r3 = (b22 - b33) / (t + b33);
    let q = geometry::quad::Quadrature::preset(geometry::quad::Preset::Accurate);
    let fi = q
        .integrate(0.0, PI / 2.0, |p| {
            let x = 1.0 + r3 * p.cos().powi(2);
            x.sqrt() * ((t + b33) * x - t) * (1.0 - r_t * p.sin())
        })
        .unwrap();
    let di = q
        .integrate(0.0, PI / 2.0, |p| {
            (1.0 + r3 * p.cos().powi(2)).powf(1.5) * (1.0 - r_t * p.sin())
        })
        .unwrap();
    let pre = 2.0 / (2.0f64.sqrt() * PI.powf(1.5));
    let f_printed = pre * (1.0 + e) * nu * lambda * r_t * (t + b33).sqrt() * fi;
    let f_rtau = pre * (1.0 + e) * nu * lambda * r_tau * (t + b33).sqrt() * fi;
    let d_printed = pre / 2.0 * (1.0 - e * e) * nu * lambda * r_tau * (t + b33).powf(1.5) * di;
    println!(
        "(5.50) F_t: reference {:.10e}, printed(r_t)*pi {:.10e}, with r_tau*pi {:.10e}",
        rf.energy_supply[0],
        f_printed * PI,
        f_rtau * PI
    );
    println!(
        "(5.51) D_t: reference {:.10e}, printed*pi {:.10e}",
        rf.dissipation[0],
        d_printed * PI
    );
    assert!(rel(f_rtau * PI, rf.energy_supply[0]) < REF_TOL);
    assert!(rel(d_printed * PI, rf.dissipation[0]) < REF_TOL);
    assert!(rel(f_printed * PI, rf.energy_supply[0]) > 0.1);
}

/// The printed (5.50)–(5.51) have no slip terms: their error is first order in v (ratio 2 when
/// v is halved), while the corrected forms are second order.
#[test]
fn f_d_slip_terms() {
    let vib = Vibration::from_matrix([[0.5, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.8]]).unwrap();
    let sb = SieveBoundary::new(
        SieveMesh::new(1.7, 1.25).unwrap(),
        &[SieveSpecies::new(1.0, 0.8).unwrap()],
        vib,
        DEFAULT_RULE,
    )
    .unwrap();
    let rest = sb.evaluate(0, &at_rest(0.9), 1.3).unwrap();
    let dev = |eps: f64| {
        let flow = FlowState {
            slip: [0.0, -eps, 0.0],
            ..at_rest(0.9)
        };
        let rf = collisional(1.7, 1.25, 1.0, 0.8, 1.3, &flow, &vib).unwrap();
        let c = sb.evaluate(0, &flow, 1.3).unwrap();
        let fr = rf.energy_supply[0] + rf.energy_supply[1];
        let dr = rf.dissipation[0] + rf.dissipation[1];
        [
            rel(rest.energy_supply, fr),
            rel(rest.dissipation, dr),
            rel(c.energy_supply, fr),
            rel(c.dissipation, dr),
        ]
    };
    let (a, b) = (dev(0.08), dev(0.04));
    println!(
        "slip 0.08: printed F {:.2e}, D {:.2e}; corrected F {:.2e}, D {:.2e}",
        a[0], a[1], a[2], a[3]
    );
    println!(
        "slip 0.04: printed F {:.2e}, D {:.2e}; corrected F {:.2e}, D {:.2e}",
        b[0], b[1], b[2], b[3]
    );
    for i in 0..2 {
        let r = a[i] / b[i];
        assert!((1.6..=2.4).contains(&r), "printed ratio {r}");
        let r = a[i + 2] / b[i + 2];
        assert!((3.0..=5.0).contains(&r), "corrected ratio {r}");
    }
}
