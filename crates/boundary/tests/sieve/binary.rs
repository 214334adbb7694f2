//! Chapter 7 binary forms ([`Binary`], an adapter over `SieveBoundary` with σ_A = 1, σ_B = r):
//! the reductions to the monosized adapter (one species; species B in its own units; identical
//! species), the printed Chapter 7 closed forms where they should agree and the size of the
//! (7.40) and (7.30) errata, the impenetrable cases, the quasi-steady λ elimination and bad
//! input. Numbers for `docs/errata.md` are printed (run with --nocapture).

use boundary::reference::sieve::{collisional, transport};
use boundary::sieve::DEFAULT_RULE;
use boundary::sieve::binary::{Binary, BinaryRates, BinarySpeciesRates};
use boundary::sieve::monosized::{Monosized, MonosizedRates};
use boundary::vibration::VibrationStats;
use boundary::{BoundaryError, FlowState, Vibration};
use geometry::quad::{self, Rule};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::f64::consts::PI;

/// Same integrals by the same kernel, inputs rescaled (T/r³ vs T/r⁴·r, 1/(1/S), √T²): allow
/// 1e-13 relative (≈ 500 ε; the φ-sums have 16 terms).
const ROUND: f64 = 1e-13;

/// Independent adaptive integrals (rel 1e-12) against the kernel's adaptive rule (rel 1e-12):
/// 1e-10 relative.
const QUAD_TOL: f64 = 1e-10;

/// Defining integrals of `reference::sieve` (rel 1e-10) × 100, as `errata.rs`.
const REF_TOL: f64 = 1e-8;

const ADAPTIVE: Rule = Rule::Adaptive {
    abs_tol: 0.0,
    rel_tol: 1e-12,
    max_intervals: 200,
};

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= ROUND * scale.max(a.abs()).max(b.abs())
}

fn diag(b: [f64; 3]) -> Vibration {
    Vibration::from_matrix([[b[0], 0.0, 0.0], [0.0, b[1], 0.0], [0.0, 0.0, b[2]]]).unwrap()
}

fn scaled(v: &Vibration, f: f64) -> Vibration {
    let mut b = *v.b();
    for row in &mut b {
        for x in row {
            *x *= f;
        }
    }
    Vibration::from_matrix(b).unwrap()
}

/// Isotropic (closed forms, R = 0) and anisotropic (φ-quadrature) vibrations, B/(gσ_A).
fn vibrations() -> [Vibration; 2] {
    [Vibration::isotropic(1.3).unwrap(), diag([0.4, 3.2, 0.9])]
}

/// (ṁ, M̃^T, M^C, 𝓕, 𝓓, Ẽ^T) and the unit exponent k of each (ρ_pA (gσ_A)^{k/2}).
fn fields(s: &BinarySpeciesRates) -> [(f64, i32); 6] {
    [
        (s.mass_flux, 1),
        (s.momentum_transport, 2),
        (s.momentum_collisional, 2),
        (s.energy_supply, 3),
        (s.dissipation, 3),
        (s.energy_transport, 3),
    ]
}

fn mono_fields(m: &MonosizedRates) -> [f64; 6] {
    [
        m.mass_flux,
        m.momentum_transport,
        m.momentum_collisional,
        m.energy_supply,
        m.dissipation,
        m.energy_transport,
    ]
}

/// Scale for Q (a difference of rates): |𝓕| + 𝓓 + Ẽ^T of all species.
fn q_scale(r: &BinaryRates) -> f64 {
    r.species
        .iter()
        .map(|s| s.energy_supply.abs() + s.dissipation + s.energy_transport)
        .sum()
}

fn name_of(err: &BoundaryError) -> &'static str {
    match err {
        BoundaryError::OutOfRange { name, .. } => name,
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

const E_W: [f64; 2] = [0.85, 0.7];
const LAMBDA: f64 = 1.2;

/// With n_B = 0 every rate of A and the balances are `Monosized::new(1/S_t, 1/S_τ, e_Aw)`'s
/// at ν = n_A, w = √T; B contributes exactly nothing (also when B is the smaller species).
#[test]
fn species_a_alone_is_the_monosized_adapter() {
    for (s_t, s_tau) in [(1.7, 1.25), (1.1, 3.0)] {
        for r in [1.15, 0.8] {
            for vib in vibrations() {
                for rule in [DEFAULT_RULE, ADAPTIVE] {
                    let (n_a, t) = (0.35, 0.9);
                    let bin = Binary::new(s_t, s_tau, r, E_W, vib, rule).unwrap();
                    let got = bin.rates(n_a, 0.0, t, LAMBDA).unwrap();
                    let m = Monosized::new(1.0 / s_t, 1.0 / s_tau, E_W[0], vib, rule)
                        .unwrap()
                        .rates(n_a, t.sqrt(), 0.0, 0.0, LAMBDA)
                        .unwrap();
                    let ctx = format!("S = ({s_t}, {s_tau}), r = {r}, B = {:?}, {rule:?}", vib.b());
                    for ((x, _), y) in fields(&got.species[0]).into_iter().zip(mono_fields(&m)) {
                        assert!(close(x, y, 0.0), "{ctx}: {x} vs monosized {y}");
                    }
                    assert!(fields(&got.species[1]).iter().all(|(x, _)| *x == 0.0), "{ctx}");
                    assert!(close(got.pressure, m.pressure, 0.0), "{ctx}");
                    assert!(close(got.energy_flux, m.energy_flux, q_scale(&got)), "{ctx}");
                }
            }
        }
    }
}

/// Species B alone is the monosized problem in B's own units (σ_B, √(gσ_B), ρ_p(gσ_B)^{k/2}):
/// r_t = σ_B/S_t = r/S_t, B/(gσ_B) = B/(r gσ_A), ν = r³n_B, and w² = T_dim/(m_B gσ_B) =
/// T m_A gσ_A/(r³m_A · r gσ_A) = T/r⁴. A rate in ρ_p(gσ_A)^{k/2} is the B-unit rate times
/// (gσ_B/gσ_A)^{k/2} = r^{k/2}: ṁ × r^{1/2}, M̃^T, M^C, P × r, 𝓕, 𝓓, Ẽ^T, Q × r^{3/2}.
#[test]
fn species_b_alone_is_monosized_in_its_own_units() {
    let (s_t, s_tau) = (1.7, 1.45);
    for r in [1.3, 0.7] {
        for vib in vibrations() {
            let (n_b, t) = (0.12, 0.9);
            let got = Binary::new(s_t, s_tau, r, E_W, vib, DEFAULT_RULE)
                .unwrap()
                .rates(0.0, n_b, t, LAMBDA)
                .unwrap();
            let m = Monosized::new(r / s_t, r / s_tau, E_W[1], scaled(&vib, 1.0 / r), DEFAULT_RULE)
                .unwrap()
                .rates(r.powi(3) * n_b, (t / r.powi(4)).sqrt(), 0.0, 0.0, LAMBDA)
                .unwrap();
            let ctx = format!("r = {r}, B = {:?}", vib.b());
            for ((x, k), y) in fields(&got.species[1]).into_iter().zip(mono_fields(&m)) {
                let unit = r.powf(0.5 * f64::from(k));
                assert!(close(x, unit * y, 0.0), "{ctx}: k = {k}: {x} vs {}", unit * y);
            }
            assert!(fields(&got.species[0]).iter().all(|(x, _)| *x == 0.0), "{ctx}");
            assert!(close(got.pressure, r * m.pressure, 0.0), "{ctx}");
            assert!(
                close(got.energy_flux, r.powf(1.5) * m.energy_flux, q_scale(&got)),
                "{ctx}"
            );
        }
    }
}

/// With both species present, relabelling (B the reference: S → S/r, r → 1/r,
/// e_w swapped, B → B/r, n'_A = r³n_B, n'_B = r³n_A (number densities in the volume of the new
/// reference), T → T/r⁴) gives the same rates in the new units: species swap, × r^{k/2}.
#[test]
fn relabelling_the_species_changes_only_the_units() {
    let (s_t, s_tau) = (1.7, 1.45);
    for r in [1.3, 0.8] {
        for vib in vibrations() {
            let (n_a, n_b, t) = (0.2, 0.1, 0.9);
            let got = Binary::new(s_t, s_tau, r, E_W, vib, DEFAULT_RULE)
                .unwrap()
                .rates(n_a, n_b, t, LAMBDA)
                .unwrap();
            let r3 = r.powi(3);
            let swapped = Binary::new(
                s_t / r,
                s_tau / r,
                1.0 / r,
                [E_W[1], E_W[0]],
                scaled(&vib, 1.0 / r),
                DEFAULT_RULE,
            )
            .unwrap()
            .rates(r3 * n_b, r3 * n_a, t / r.powi(4), LAMBDA)
            .unwrap();
            let ctx = format!("r = {r}, B = {:?}", vib.b());
            for i in 0..2 {
                for ((x, k), (y, _)) in fields(&got.species[i])
                    .into_iter()
                    .zip(fields(&swapped.species[1 - i]))
                {
                    let unit = r.powf(0.5 * f64::from(k));
                    assert!(close(x, unit * y, 0.0), "{ctx}: species {i}, k = {k}");
                }
            }
            assert!(close(got.pressure, r * swapped.pressure, 0.0), "{ctx}");
            assert!(
                close(got.energy_flux, r.powf(1.5) * swapped.energy_flux, q_scale(&got)),
                "{ctx}"
            );
        }
    }
}

/// Identical species (r = 1, e_Aw = e_Bw): each species carries its share n_i/(n_A + n_B) of
/// the monosized rates at ν = n_A + n_B; P and Q are the monosized ones.
#[test]
fn identical_species_share_the_monosized_rates() {
    for (s_t, s_tau) in [(1.7, 1.25), (0.9, 0.8)] {
        for vib in vibrations() {
            let (n_a, n_b, t, e) = (0.2, 0.15, 0.9, 0.85);
            let got = Binary::new(s_t, s_tau, 1.0, [e, e], vib, DEFAULT_RULE)
                .unwrap()
                .rates(n_a, n_b, t, LAMBDA)
                .unwrap();
            // Monosized needs a passing mesh; on (0.9, 0.8) (impenetrable) the one-species
            // binary at the total density stands in for it.
            let (mono, p, q) = if s_t > 1.0 && s_tau > 1.0 {
                let m = Monosized::new(1.0 / s_t, 1.0 / s_tau, e, vib, DEFAULT_RULE)
                    .unwrap()
                    .rates(n_a + n_b, t.sqrt(), 0.0, 0.0, LAMBDA)
                    .unwrap();
                (mono_fields(&m), m.pressure, m.energy_flux)
            } else {
                let one = Binary::new(s_t, s_tau, 1.0, [e, e], vib, DEFAULT_RULE)
                    .unwrap()
                    .rates(n_a + n_b, 0.0, t, LAMBDA)
                    .unwrap();
                (
                    fields(&one.species[0]).map(|(x, _)| x),
                    one.pressure,
                    one.energy_flux,
                )
            };
            let ctx = format!("S = ({s_t}, {s_tau}), B = {:?}", vib.b());
            for (i, n) in [n_a, n_b].into_iter().enumerate() {
                let share = n / (n_a + n_b);
                for ((x, _), y) in fields(&got.species[i]).into_iter().zip(mono) {
                    assert!(
                        close(x, share * y, 0.0),
                        "{ctx}: species {i}: {x} vs {}",
                        share * y
                    );
                }
            }
            assert!(close(got.pressure, p, 0.0), "{ctx}");
            assert!(close(got.energy_flux, q, q_scale(&got)), "{ctx}");
        }
    }
}

/// Chapter 7 test cases in the text's variables: (S_t, S_τ, r, α, (V_t², V_n², V_τ²), Ω).
type TextCase = (f64, f64, f64, f64, [f64; 3], f64);

/// Both species pass in every case (S > r_i).
const PASSING: [TextCase; 4] = [
    (1.2, 1.2, 1.1, 1.0, [1.0, 1.0, 1.0], 0.9),
    (1.7, 1.45, 1.3, 1.5, [0.5, 2.0, 0.5], 0.6),
    (2.0, 1.6, 0.75, 0.8, [1.4, 0.3, 1.3], 1.7),
    (1.3, 1.8, 1.2, 2.0, [0.2, 2.6, 0.2], 0.4),
];

fn text_vibration(c: &TextCase) -> Vibration {
    let (_, _, _, alpha, v, _) = *c;
    Vibration::from_statistics(VibrationStats::diagonal(alpha, v[0], v[1], v[2])).unwrap()
}

fn text_binary(c: &TextCase, rule: Rule) -> (Binary, Vibration, f64) {
    let (s_t, s_tau, r, alpha, _, omega) = *c;
    let vib = text_vibration(c);
    let bin = Binary::new(s_t, s_tau, r, E_W, vib, rule).unwrap();
    (bin, vib, alpha * alpha * omega * omega) // T = α²Ω²
}

const N: [f64; 2] = [0.25, 0.12];

/// (7.41) (magnitude; ours is positive out of the flow, the printed minus contradicts
/// (7.42)) with (1 − r_ti)(1 − r_τi) for the printed (1 − r_ti)(1 − r_ti), and (7.31) as printed:
/// ṁ_i = n_i r_i³ α (Ω²/r_i³ + V_n²)^{1/2}(1 − r_ti)(1 − r_τi)/√(2π),
/// M̃_i^T = −(n_i α²Ω²/2)(1 − r_ti)(1 − r_τi) (= −ν_i(T/r_i³)/2 · open).
#[test]
fn transport_is_printed_7_41_and_7_31() {
    for c in &PASSING {
        let (s_t, s_tau, r, alpha, v, omega) = *c;
        let (bin, _, t) = text_binary(c, DEFAULT_RULE);
        let got = bin.rates(N[0], N[1], t, LAMBDA).unwrap();
        for (i, ri) in [1.0, r].into_iter().enumerate() {
            let ri3 = ri * ri * ri;
            let open = (1.0 - ri / s_t) * (1.0 - ri / s_tau);
            let mdot = N[i] * ri3 * alpha * (omega * omega / ri3 + v[1]).sqrt() * open / (2.0 * PI).sqrt();
            let mt = -N[i] * alpha * alpha * omega * omega / 2.0 * open;
            let s = &got.species[i];
            assert!(
                close(s.mass_flux, mdot, 0.0),
                "{c:?} species {i}: {} vs {mdot}",
                s.mass_flux
            );
            assert!(close(s.momentum_transport, mt, 0.0), "{c:?} species {i}");
            assert!(s.mass_flux > 0.0);
        }
    }
}

/// (7.30) with the corrections of (5.33) (−(r_ti/4)(V_n² + V_τ²), normalisation × π, so
/// the prefactor is (1+e_i)r_i³λn_i r_τi/2 · α²) and the τ-fibre term from it by r_ti ↔ r_τi,
/// V_τ → V_t; the printed instruction "V_τ replaced by V_n" gives (2V_n²/3 + V_n²/3) and fails
/// whenever V_t ≠ V_n.
#[test]
fn collisional_momentum_is_7_30_corrected() {
    for c in &PASSING {
        let (s_t, s_tau, r, alpha, [vt2, vn2, vtau2], omega) = *c;
        let (bin, _, t) = text_binary(c, DEFAULT_RULE);
        let got = bin.rates(N[0], N[1], t, LAMBDA).unwrap();
        for (i, ri) in [1.0, r].into_iter().enumerate() {
            let ri3 = ri * ri * ri;
            let (r_t, r_tau) = (ri / s_t, ri / s_tau);
            let o2 = omega * omega / ri3;
            let k = (1.0 + E_W[i]) * ri3 * LAMBDA * N[i] / 2.0 * alpha * alpha;
            // (7.30) for a family with weight ratio ra, prefactor rb, in-plane V² across it vp2.
            let family = |ra: f64, rb: f64, vp2: f64| {
                k * rb * ((1.0 - ra / 2.0) * o2 + (2.0 * vn2 / 3.0 + vp2 / 3.0) - ra / 4.0 * (vn2 + vp2))
            };
            let corrected = family(r_t, r_tau, vtau2) + family(r_tau, r_t, vt2);
            let as_printed = family(r_t, r_tau, vtau2) + family(r_tau, r_t, vn2);
            let mc = got.species[i].momentum_collisional;
            assert!(
                close(mc, corrected, 0.0),
                "{c:?} species {i}: {mc} vs (7.30) {corrected}"
            );
            if i == 1 && c == &PASSING[1] {
                // Species B by the defining integral (5.28) in Chapter 7 units.
                let flow = FlowState::at_rest(ri3 * N[1], t / ri3);
                let rf = collisional(s_t, s_tau, ri, E_W[1], LAMBDA, &flow, &text_vibration(c)).unwrap();
                let m_ref = rf.momentum[0][1] + rf.momentum[1][1];
                println!("(7.30) species B, case {c:?}: defining integral {m_ref:.10e}, ours {mc:.10e}");
                assert!((mc - m_ref).abs() <= REF_TOL * m_ref);
            }
            if (vt2 - vn2).abs() > 0.5 {
                println!(
                    "(7.30) tau-fibre by V_tau -> V_n, case {c:?} species {i}: M^C {mc:.10e}, printed rule {as_printed:.10e} (ratio {:.5})",
                    as_printed / mc
                );
                // The printed rule's error, k r_t (V_n² − V_t²)(1/3 − r_τ/4), is not small.
                let derived = k * r_t * (vn2 - vt2) * (1.0 / 3.0 - r_tau / 4.0);
                assert!(close(as_printed - mc, derived, mc), "{c:?}");
                assert!(derived.abs() > 0.01 * mc, "{c:?}");
            }
        }
    }
}

/// (7.36)–(7.37) with R_ti, R_τi of (7.38)–(7.39), integrated independently in the text's
/// variables (Ω, V², r_i) and × π (the normalisation of (5.18)), equal the kernel's 𝓕_i, 𝓓_i:
/// the kernel's R = (B_NN − B_pp)/(T/m_i + B_pp) is r_i³(V_n² − V_p²)/(Ω² + r_i³V_p²). Also for
/// a species that cannot pass, with φ_max = asin(1/r_τi) as printed after (7.39) (S_t ≥ S_τ).
#[test]
fn energy_rates_are_7_36_7_37_with_7_38_7_39() {
    let mut cases = PASSING.to_vec();
    // B cannot pass (S_τ < σ_B < S_t); then A passes, B is impenetrable.
    cases.push((1.25, 1.1, 1.15, 1.2, [0.6, 1.8, 0.6], 0.8));
    cases.push((0.95, 0.9, 1.1, 1.0, [1.5, 0.5, 1.0], 1.1));
    let mut reference_checked = 0;
    for c in &cases {
        let (s_t, s_tau, r, alpha, [vt2, vn2, vtau2], omega) = *c;
        let (bin, _, t) = text_binary(c, ADAPTIVE);
        let got = bin.rates(N[0], N[1], t, LAMBDA).unwrap();
        for (i, ri) in [1.0, r].into_iter().enumerate() {
            let ri3 = ri * ri * ri;
            let (r_t, r_tau) = (ri / s_t, ri / s_tau);
            let o2 = omega * omega / ri3;
            let phi_max = if bin.can_pass(i).unwrap() {
                PI / 2.0
            } else {
                assert!(s_t >= s_tau);
                (1.0 / r_tau).asin()
            };
            let int =
                |f: &dyn Fn(f64) -> f64| quad::adaptive(f, 0.0, phi_max, 0.0, 1e-12, 200).unwrap().value;
            let (e, n) = (E_W[i], N[i]);
            let pre = ri3 * LAMBDA * n / (2.0f64.sqrt() * PI.powf(1.5)) * PI;
            // (7.36), (7.37) for a family: weight ratio ra, prefactor rb, in-plane V² across vp2.
            let family = |ra: f64, rb: f64, vp2: f64| {
                let big_r = ri3 * (vn2 - vp2) / (omega * omega + ri3 * vp2); // (7.38)/(7.39)
                let s2 = o2 + vp2;
                let f = 2.0
                    * (1.0 + e)
                    * pre
                    * rb
                    * alpha.powi(3)
                    * s2.sqrt()
                    * int(&|phi: f64| {
                        let g = 1.0 + big_r * phi.cos().powi(2);
                        g.sqrt() * (s2 * g - o2) * (1.0 - ra * phi.sin())
                    });
                let d = 2.0 * (1.0 - e * e) * pre / 2.0
                    * rb
                    * alpha.powi(3)
                    * s2.powf(1.5)
                    * int(&|phi: f64| {
                        let g = 1.0 + big_r * phi.cos().powi(2);
                        g.powf(1.5) * (1.0 - ra * phi.sin())
                    });
                (f, d)
            };
            let (ft, dt) = family(r_t, r_tau, vtau2);
            let (ftau, dtau) = family(r_tau, r_t, vt2);
            let s = &got.species[i];
            let (f, d) = (ft + ftau, dt + dtau);
            assert!(
                (s.energy_supply - f).abs() <= QUAD_TOL * f.abs(),
                "{c:?} {i}: F {} vs {f}",
                s.energy_supply
            );
            assert!(
                (s.dissipation - d).abs() <= QUAD_TOL * d,
                "{c:?} {i}: D {} vs {d}",
                s.dissipation
            );
            if i == 1 && !bin.can_pass(1).unwrap() && bin.can_pass(0).unwrap() {
                // Species B on the mesh it cannot pass, by the defining integrals (5.28),
                // (5.45), (5.46) in Chapter 7 units (σ = r, ν = r³n_B, T/r³).
                let flow = FlowState::at_rest(ri3 * n, t / ri3);
                let vib = text_vibration(c);
                let rf = collisional(s_t, s_tau, ri, e, LAMBDA, &flow, &vib).unwrap();
                let sum = |x: [f64; 2]| x[0] + x[1];
                let m_ref = rf.momentum[0][1] + rf.momentum[1][1];
                assert!((s.momentum_collisional - m_ref).abs() <= REF_TOL * m_ref, "{c:?}");
                assert!((f - sum(rf.energy_supply)).abs() <= REF_TOL * f, "{c:?}");
                assert!((d - sum(rf.dissipation)).abs() <= REF_TOL * d, "{c:?}");
                reference_checked += 1;
            }
        }
    }
    assert_eq!(reference_checked, 1);
}

/// (7.40) as printed, n_iα³Ω²/√(2π) (1 − r_ti)(1 − r_ti)(Ω²/r_i³ + V_n²)^{1/2}
/// (1 + (2Ω² + V_n²)/(Ω² + V_n²)), against ours, the corrected (5.44) at Φ = 0:
/// Ẽ_i^T = n_iα³Ω²(Ω²/r_i³ + V_n²)^{1/2}(1 − r_ti)(1 − r_τi)(3 + q_i)/(2√(2π)),
/// q_i = (T/m_i)/(T/m_i + B_NN) = Ω²/(Ω² + r_i³V_n²). So printed/ours =
/// 2[1 + (2Ω² + V_n²)/(Ω² + V_n²)]/(3 + q_i) · (1 − r_ti)/(1 − r_τi): a factor 2 against (5.44),
/// its bracket erratum, r_i³ missing from the bracket, and the open area. Ours is the defining
/// integral (5.42) for species B (σ = r) in Chapter 7 units.
#[test]
fn energy_transport_7_40_as_printed_differs_by_the_derived_factor() {
    for c in &PASSING {
        let (s_t, s_tau, r, alpha, v, omega) = *c;
        let vn2 = v[1];
        let (bin, vib, t) = text_binary(c, DEFAULT_RULE);
        let got = bin.rates(N[0], N[1], t, LAMBDA).unwrap();
        let o2 = omega * omega;
        for (i, ri) in [1.0, r].into_iter().enumerate() {
            let ri3 = ri * ri * ri;
            let (r_t, r_tau) = (ri / s_t, ri / s_tau);
            let printed = N[i] * alpha.powi(3) * o2 / (2.0 * PI).sqrt()
                * (1.0 - r_t)
                * (1.0 - r_t)
                * (o2 / ri3 + vn2).sqrt()
                * (1.0 + (2.0 * o2 + vn2) / (o2 + vn2));
            let q = o2 / (o2 + ri3 * vn2);
            let factor =
                2.0 * (1.0 + (2.0 * o2 + vn2) / (o2 + vn2)) / (3.0 + q) * (1.0 - r_t) / (1.0 - r_tau);
            let ours = got.species[i].energy_transport;
            println!(
                "(7.40) case {c:?} species {i}: ours {ours:.10e}, printed {printed:.10e}, printed/ours {:.6} (derived {factor:.6}; with S_t = S_tau {:.6})",
                printed / ours,
                factor * (1.0 - r_tau) / (1.0 - r_t)
            );
            assert!(close(printed / ours, factor, 0.0), "{c:?} {i}");
            assert!((factor - 1.0).abs() > 0.25, "{c:?} {i}: printed/ours = {factor}");
            if i == 1 && c == &PASSING[0] {
                let flow = FlowState::at_rest(ri3 * N[1], t / ri3);
                let rf = transport(s_t, s_tau, ri, &flow, &vib).unwrap();
                println!(
                    "(7.40) defining integral (5.42), species B: {:.10e}",
                    rf.energy_transport
                );
                assert!((ours - rf.energy_transport).abs() <= REF_TOL * ours);
                assert!((printed / rf.energy_transport - 1.0).abs() > 0.25);
            }
        }
    }
}

/// Spacing below σ_A (Δ_A = 0.72 of Fig. 7.2): neither species passes, every transport term
/// and mass flux is exactly 0 and P = Σ M^C; between σ_A and σ_B only the smaller passes.
#[test]
fn impenetrable_and_partly_penetrable_meshes() {
    let vib = Vibration::isotropic(1.0).unwrap();
    let bin = Binary::new(0.72, 0.72, 1.1, [0.95, 0.95], vib, DEFAULT_RULE).unwrap();
    assert!(!bin.can_pass(0).unwrap() && !bin.can_pass(1).unwrap());
    let got = bin.rates(0.3, 0.2, 0.8, LAMBDA).unwrap();
    for s in &got.species {
        assert_eq!([s.mass_flux, s.momentum_transport, s.energy_transport], [0.0; 3]);
        assert!(s.momentum_collisional > 0.0 && s.dissipation > 0.0);
    }
    let mc = got.species[0].momentum_collisional + got.species[1].momentum_collisional;
    assert_eq!(got.pressure, mc);
    let qs = bin.quasi_steady(0.3, 0.2, 0.8, 2.0).unwrap();
    assert_eq!(qs.mass_flux, [0.0, 0.0]);
    assert!(close(qs.lambda, 2.0 / (mc / LAMBDA), 0.0));
    assert!(bin.describe().boundary.contains("species A cannot pass"));
    // σ_A < S < σ_B, and the same with B the smaller species.
    for (r, small) in [(1.1, 0), (0.9, 1)] {
        let s = if small == 0 { 1.05 } else { 0.95 };
        let bin = Binary::new(s, s, r, [0.95, 0.9], vib, DEFAULT_RULE).unwrap();
        assert!(bin.can_pass(small).unwrap() && !bin.can_pass(1 - small).unwrap());
        let got = bin.rates(0.3, 0.2, 0.8, LAMBDA).unwrap();
        let (pass, stuck) = (&got.species[small], &got.species[1 - small]);
        assert!(pass.mass_flux > 0.0 && pass.momentum_transport < 0.0 && pass.energy_transport > 0.0);
        assert_eq!(
            [stuck.mass_flux, stuck.momentum_transport, stuck.energy_transport],
            [0.0; 3]
        );
        let d = bin.describe();
        let label = ["A", "B"];
        assert!(
            d.boundary.contains(&format!("species {} passes", label[small])),
            "{}",
            d.boundary
        );
        assert!(
            d.boundary
                .contains(&format!("species {} cannot pass", label[1 - small]))
        );
        assert!(d.boundary.contains("lambda_A = lambda_B"));
    }
}

/// describe() reports closed forms for R = 0 and the φ-rule otherwise.
#[test]
fn describe_reports_the_evaluation() {
    let [iso, aniso] = vibrations();
    let d = Binary::new(1.2, 1.2, 1.1, E_W, iso, DEFAULT_RULE)
        .unwrap()
        .describe();
    assert!(d.terms.iter().any(|t| t.method.contains("closed form (R = 0)")));
    assert!(!d.terms.iter().any(|t| t.method.contains("Gauss-Legendre")));
    let d = Binary::new(1.2, 1.2, 1.1, E_W, aniso, DEFAULT_RULE)
        .unwrap()
        .describe();
    println!("{d}");
    assert!(d.terms.iter().any(|t| t.method.contains("Gauss-Legendre n = 16")));
    assert!(d.terms.iter().any(|t| t.equation.contains("(7.28)")));
    assert!(d.terms.iter().any(|t| t.equation.contains("(7.34)")));
}

/// λ from `quasi_steady` reproduces P through `rates`, Q and ṁ are those of `rates` at that
/// λ, and a pressure too small to hold what is carried out through the holes is a typed error.
#[test]
fn quasi_steady_round_trip_and_negative_shielding() {
    for c in &PASSING {
        for p in [0.3, 1.5, 40.0] {
            let (bin, _, t) = text_binary(c, DEFAULT_RULE);
            let qs = bin.quasi_steady(N[0], N[1], t, p).unwrap();
            let r = bin.rates(N[0], N[1], t, qs.lambda).unwrap();
            assert!(qs.lambda > 0.0);
            assert!(close(r.pressure, p, 0.0), "{c:?}: P {} vs {p}", r.pressure);
            assert!(close(qs.energy_flux, r.energy_flux, q_scale(&r)), "{c:?}");
            assert_eq!(qs.mass_flux, [r.species[0].mass_flux, r.species[1].mass_flux]);
            assert_eq!(qs.rates, r);
        }
        // Half the momentum carried out through the holes: λ < 0.
        let (bin, _, t) = text_binary(c, DEFAULT_RULE);
        let unit = bin.rates(N[0], N[1], t, 1.0).unwrap();
        let carried = -(unit.species[0].momentum_transport + unit.species[1].momentum_transport);
        assert!(carried > 0.0);
        match bin.quasi_steady(N[0], N[1], t, 0.5 * carried) {
            Err(
                e @ BoundaryError::NegativeShielding {
                    lambda,
                    pressure,
                    transport,
                },
            ) => {
                assert!(lambda < 0.0 && pressure == 0.5 * carried && transport == -carried);
                let msg = e.to_string();
                assert!(
                    msg.contains("lambda = -") && msg.contains(&format!("P = {pressure}")),
                    "{msg}"
                );
            }
            other => panic!("{c:?}: expected NegativeShielding, got {other:?}"),
        }
    }
    // A pressure needing λ > 1e6 is out of range, not silently evaluated.
    let (bin, _, t) = text_binary(&PASSING[0], DEFAULT_RULE);
    let err = bin.quasi_steady(N[0], N[1], t, 1e12).unwrap_err();
    assert_eq!(name_of(&err), "lambda (from P by eq. (7.28))");
}

/// Bad input: typed errors naming the parameter, never a panic or a NaN.
#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let vib = Vibration::isotropic(1.0).unwrap();
    let new = |s: f64, r: f64, e: [f64; 2]| Binary::new(s, s, r, e, vib, DEFAULT_RULE);
    for r in [f64::NAN, 0.0, -1.0, 5e-7, 2e6, f64::INFINITY] {
        assert_eq!(name_of(&new(1.2, r, E_W).unwrap_err()), "r", "r = {r}");
    }
    for e in [0.0, 1.1, f64::NAN] {
        assert_eq!(name_of(&new(1.2, 1.1, [e, 0.9]).unwrap_err()), "e_Aw");
        assert_eq!(name_of(&new(1.2, 1.1, [0.9, e]).unwrap_err()), "e_Bw");
    }
    for s in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(new(s, 1.1, E_W), Err(BoundaryError::Geometry(_))),
            "S = {s}"
        );
    }
    assert!(Binary::new(1.2, 1.2, 1.1, E_W, vib, Rule::Periodic { nodes: 8 }).is_err());
    let bin = new(1.2, 1.1, E_W).unwrap();
    assert_eq!(name_of(&bin.can_pass(2).unwrap_err()), "species");
    let cases: [(f64, f64, f64, f64, &str); 18] = [
        (f64::NAN, 0.1, 1.0, 1.0, "n_A"),
        (-0.1, 0.1, 1.0, 1.0, "n_A"),
        (f64::INFINITY, 0.1, 1.0, 1.0, "n_A"),
        (0.1, f64::NAN, 1.0, 1.0, "n_B"),
        (0.1, -1e-300, 1.0, 1.0, "n_B"),
        (0.0, 0.0, 1.0, 1.0, "nu = n_A + r^3 n_B"),
        (0.5, 0.5, 1.0, 1.0, "nu = n_A + r^3 n_B"), // 0.5 + 1.331·0.5 > 1
        (0.1, 0.1, 0.0, 1.0, "T"),
        (0.1, 0.1, -1.0, 1.0, "T"),
        (0.1, 0.1, f64::NAN, 1.0, "T"),
        (0.1, 0.1, f64::INFINITY, 1.0, "T"),
        (0.1, 0.1, 1e-300, 1.0, "T"), // T/r_B³ < 1e-300
        (0.1, 0.1, 1.1e150, 1.0, "T"),
        (0.1, 0.1, 1.0, -1.0, "lambda"),
        (0.1, 0.1, 1.0, f64::NAN, "lambda"),
        (0.1, 0.1, 1.0, 2e6, "lambda"),
        (0.1, 0.1, 1.0, f64::INFINITY, "lambda"),
        (0.1, 0.0, 1e-301, 1.0, "T"),
    ];
    for (n_a, n_b, t, lambda, name) in cases {
        let err = bin.rates(n_a, n_b, t, lambda).unwrap_err();
        assert_eq!(name_of(&err), name, "{:?}", (n_a, n_b, t, lambda));
    }
    // T = 1e-300 is admissible for A alone (T/r_B³ would not be, but B is absent).
    assert!(bin.rates(0.1, 0.0, 1e-300, 1.0).is_ok());
    for p in [f64::NAN, -1.0, f64::INFINITY] {
        assert_eq!(name_of(&bin.quasi_steady(0.1, 0.1, 1.0, p).unwrap_err()), "P");
    }
}

/// The error variants construction and `rates` may return.
fn typed(err: &BoundaryError) -> bool {
    matches!(
        err,
        BoundaryError::OutOfRange { .. }
            | BoundaryError::Geometry(_)
            | BoundaryError::NotRepresentable { .. }
    )
}

fn config() -> Config {
    Config {
        cases: 200,
        rng_seed: RngSeed::Fixed(20_261_214),
        failure_persistence: None,
        ..Config::default()
    }
}

fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e-300),
        Just(1e300),
        1e-6..1e6f64,
        0.01..1.0f64,
    ]
}

proptest! {
    #![proptest_config(config())]

    /// Any input: finite rates or a typed error, never a panic.
    #[test]
    fn binary_is_total(
        s in extreme(), r in extreme(), e in 0.0..1.2f64, alpha in 0.0..5.0f64,
        n_a in extreme(), n_b in extreme(), t in extreme(), lambda in extreme(), p in extreme(),
    ) {
        let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, 0.5, 2.0, 0.5)).unwrap();
        let bin = match Binary::new(s, 0.9 * s, r, [e, 0.9], vib, DEFAULT_RULE) {
            Ok(b) => b,
            Err(err) => {
                prop_assert!(typed(&err), "{:?}", err);
                return Ok(());
            }
        };
        match bin.rates(n_a, n_b, t, lambda) {
            Ok(x) => {
                prop_assert!(x.pressure.is_finite() && x.energy_flux.is_finite());
                for sp in &x.species {
                    prop_assert!(fields(sp).iter().all(|(v, _)| v.is_finite()));
                }
            }
            Err(err) => prop_assert!(typed(&err), "{:?}", err),
        }
        match bin.quasi_steady(n_a, n_b, t, p) {
            Ok(q) => prop_assert!(q.lambda.is_finite() && q.lambda >= 0.0 && q.energy_flux.is_finite()),
            Err(err) => prop_assert!(
                typed(&err) || matches!(err, BoundaryError::NegativeShielding { .. }),
                "{:?}",
                err
            ),
        }
    }
}
