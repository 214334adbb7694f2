//! Chapter 6 monosized forms ([`Monosized`], an adapter over `SieveBoundary` with σ = 1):
//! against the defining integrals, against the numbers of the implementation it replaced, and
//! the corrected quasi-steady closed forms (6.32)–(6.34).

use boundary::reference::sieve::{collisional, transport};
use boundary::sieve::DEFAULT_RULE;
use boundary::sieve::monosized::{Monosized, MonosizedRates};
use boundary::{FlowState, Vibration};
use geometry::quad::Rule;

/// Same integrals, nodes mapped by different (equivalent) arithmetic, and r recomputed as
/// 1/(1/r): allow 1e-13 relative (≈ 500 ε, the sums have 16 terms and a few cancelling
/// contributions).
const ROUND: f64 = 1e-13;

/// Closed forms vs references, as `agreement.rs`: reference integrations to 1e-10 / 1e-12 and
/// GL16 ≤ 1e-9 for |R| ≤ 30, 10× the sum.
const EXACT_TOL: f64 = 2e-8;

/// Linearised collisional rates at slip and gradient ε = 0.02 (relative to w = 1): the bound of
/// the verification grid at the same ε (`agreement.rs::fast_grid`; ε² ≈ 4e-4, coefficients ≤ 3).
const LINEAR_TOL: f64 = 2e-3;

const E_W: f64 = 0.85;
const NU: f64 = 0.35;
const LAMBDA: f64 = 1.2;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= ROUND * scale.max(a.abs()).max(b.abs())
}

fn diag(b: [f64; 3]) -> Vibration {
    Vibration::from_matrix([[b[0], 0.0, 0.0], [0.0, b[1], 0.0], [0.0, 0.0, b[2]]]).unwrap()
}

fn outputs(m: &MonosizedRates) -> [f64; 11] {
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

/// Every rate against the brute-force defining integrals (5.19), (5.24), (5.42), (5.28),
/// (5.45), (5.46) of `reference::sieve` on the mesh S = σ/r with σ = 1, T = w², slip
/// (0, −u, 0) and ∂u_N/∂x_N = ∂u/∂Y: at rest exact, with slip and gradient to the linearisation.
#[test]
fn adapter_matches_defining_integrals() {
    for (r_t, r_tau) in [(0.6, 0.8), (0.9, 0.3)] {
        for (b, w, u, dudy) in [
            ([0.0; 3], 1.0, 0.0, 0.0),
            ([0.4, 3.2, 0.9], 1.0, 0.0, 0.0),
            ([0.4, 3.2, 0.9], 1.0, 0.02, -0.02),
        ] {
            let vib = diag(b);
            let m = Monosized::new(r_t, r_tau, E_W, vib, DEFAULT_RULE)
                .unwrap()
                .rates(NU, w, u, dudy, LAMBDA)
                .unwrap();
            let mut g = [[0.0; 3]; 3];
            g[1][1] = dudy;
            let flow = FlowState {
                nu: NU,
                temperature: w * w,
                slip: [0.0, -u, 0.0],
                grad_u: Some(g),
            };
            let (s_t, s_tau) = (1.0 / r_t, 1.0 / r_tau);
            let tr = transport(s_t, s_tau, 1.0, &flow, &vib).unwrap();
            let col = collisional(s_t, s_tau, 1.0, E_W, LAMBDA, &flow, &vib).unwrap();
            let ctx = format!("r = ({r_t}, {r_tau}), B = {b:?}, u = {u}, du/dY = {dudy}");
            let rel = |x: f64, y: f64, scale: f64| (x - y).abs() / scale;
            // The transport rates are exact erfc forms at any slip.
            assert!(rel(m.mass_flux, tr.mass_flux, tr.mass_flux) <= EXACT_TOL, "{ctx}");
            let mt = tr.momentum_transport[1];
            assert!(rel(m.momentum_transport, mt, mt.abs()) <= EXACT_TOL, "{ctx}");
            let et = tr.energy_transport;
            assert!(rel(m.energy_transport, et, et) <= EXACT_TOL, "{ctx}");
            let tol = if u == 0.0 && dudy == 0.0 {
                EXACT_TOL
            } else {
                LINEAR_TOL
            };
            for a in 0..2 {
                let norm = col.momentum[a].iter().map(|x| x * x).sum::<f64>().sqrt();
                let dev = rel(m.momentum_by_fibre[a], col.momentum[a][1], norm);
                assert!(dev <= tol, "{ctx}: M^C fibre {a}: {dev:e}");
                // F vanishes with B (both sides exactly): compare on the size of F + D then.
                let (f, d) = (col.energy_supply[a], col.dissipation[a]);
                let f_scale = if b == [0.0; 3] { f.abs() + d } else { f.abs() };
                let dev = rel(m.energy_supply_by_fibre[a], f, f_scale);
                assert!(dev <= tol, "{ctx}: F fibre {a}: {dev:e}");
                let dev = rel(m.dissipation_by_fibre[a], d, d);
                assert!(dev <= tol, "{ctx}: D fibre {a}: {dev:e}");
            }
        }
    }
}

/// (r_t, r_τ), diag B/(gσ), (w, u, ∂u/∂Y), then 11 outputs in the order of [`outputs`].
type Pin = ([f64; 2], [f64; 3], [f64; 3], [f64; 11]);

include!("monosized_pins.rs");

/// The adapter reproduces, to round-off, the numbers of the separate Chapter 6 implementation
/// it replaced (a regression pin, in addition to the reference check above).
#[test]
fn adapter_equals_previous_implementation() {
    for (r, b, [w, u, dudy], want) in PINS {
        let m = Monosized::new(r[0], r[1], E_W, diag(b), DEFAULT_RULE)
            .unwrap()
            .rates(NU, w, u, dudy, LAMBDA)
            .unwrap();
        let got = outputs(&m);
        // Scales: the fibre parts relative to their sum; Q relative to |𝓕| + 𝓓.
        let (mc, f, d) = (
            want[3].abs() + want[4].abs(),
            want[5].abs() + want[6].abs(),
            want[7] + want[8],
        );
        let scale = [0.0, 0.0, 0.0, mc, mc, f, f, d, d, 0.0, f + d];
        for k in 0..11 {
            assert!(
                close(got[k], want[k], scale[k]),
                "r = {r:?}, B = {b:?}, flow = {:?}, output {k}: {} vs pinned {}",
                [w, u, dudy],
                got[k],
                want[k]
            );
        }
    }
    for (r, b, [p, q, mdot]) in PINS_QS {
        let qs = Monosized::new(r[0], r[1], E_W, diag(b), DEFAULT_RULE)
            .unwrap()
            .quasi_steady(NU, 0.9, LAMBDA)
            .unwrap();
        let r0 = Monosized::new(r[0], r[1], E_W, diag(b), DEFAULT_RULE)
            .unwrap()
            .rates(NU, 0.9, 0.0, 0.0, LAMBDA)
            .unwrap();
        assert!(
            close(qs.pressure, p, 0.0),
            "{r:?} {b:?}: P₀ {} vs {p}",
            qs.pressure
        );
        assert!(close(qs.mass_flux, mdot, 0.0), "{r:?} {b:?}");
        assert!(
            close(qs.energy_flux, q, r0.energy_supply + r0.dissipation),
            "{r:?} {b:?}"
        );
    }
}

/// (6.32)–(6.34) corrected, written out:
/// `P₀ = (1+e_w)ν₀λ₀/2 · {w₀²[r_τ(1 − r_t/2) + r_t(1 − r_τ/2)] + r_τ(2B_NN/3 + B_ττ/3) +
/// r_t(2B_NN/3 + B_tt/3) − (r_t r_τ/4)(2B_NN + B_ττ + B_tt)} + ν₀w₀²(1 − r_t)(1 − r_τ)/2`
/// and `ṁ₁ = ν₀(w₀² + B_NN)^{1/2}(1 − r_t)(1 − r_τ)/√(2π)`: the quasi-steady values equal
/// them (printed: Ω for Ω², r(1 − r) for r(1 − r/2), 1/(2π)).
#[test]
fn quasi_steady_is_corrected_6_32_to_6_34() {
    for (r_t, r_tau) in [(0.6, 0.8), (0.9, 0.3), (0.5, 0.5)] {
        for b in [[0.0; 3], [1.0; 3], [0.4, 3.2, 0.9], [0.0, 4.0, 0.0]] {
            let (nu0, w0, lambda0) = (0.35, 0.9, 1.2);
            let qs = Monosized::new(r_t, r_tau, E_W, diag(b), DEFAULT_RULE)
                .unwrap()
                .quasi_steady(nu0, w0, lambda0)
                .unwrap();
            let [b_t, b_n, b_tau] = b;
            let w2 = w0 * w0;
            let open = (1.0 - r_t) * (1.0 - r_tau);
            let p = (1.0 + E_W) * nu0 * lambda0 / 2.0
                * (w2 * (r_tau * (1.0 - r_t / 2.0) + r_t * (1.0 - r_tau / 2.0))
                    + r_tau * (2.0 / 3.0 * b_n + b_tau / 3.0)
                    + r_t * (2.0 / 3.0 * b_n + b_t / 3.0)
                    - r_t * r_tau / 4.0 * (2.0 * b_n + b_tau + b_t))
                + 0.5 * nu0 * w2 * open;
            let mdot = nu0 * (w2 + b_n).sqrt() * open / (2.0 * std::f64::consts::PI).sqrt();
            assert!(
                close(qs.pressure, p, 0.0),
                "{r_t} {r_tau} {b:?}: {} vs {p}",
                qs.pressure
            );
            assert!(close(qs.mass_flux, mdot, 0.0), "{r_t} {r_tau} {b:?}");
        }
    }
}

/// The balances (6.13), (6.18) corrected are assembled from the rates with the sign of the
/// control-volume balance, and u enters as the slip v_N = −u.
#[test]
fn pressure_and_energy_flux_assembly() {
    let m = Monosized::new(0.6, 0.8, E_W, diag([0.4, 3.2, 0.9]), DEFAULT_RULE).unwrap();
    for (w, u, dudy) in [(0.7, 0.0, 0.0), (1.3, 0.05, -0.02), (0.2, -0.03, 0.04)] {
        let r = m.rates(NU, w, u, dudy, LAMBDA).unwrap();
        assert!(close(
            r.pressure,
            r.momentum_collisional - r.momentum_transport,
            0.0
        ));
        let q = -r.momentum_collisional * u + r.energy_supply - r.dissipation - r.energy_transport
            + 1.5 * r.mass_flux * w * w;
        assert!(close(r.energy_flux, q, r.energy_supply.abs() + r.dissipation));
        assert!(close(
            r.momentum_collisional,
            r.momentum_by_fibre[0] + r.momentum_by_fibre[1],
            0.0
        ));
    }
    // Flow towards the sieve (u < 0, v_N > 0) drains faster than flow away from it.
    let down = m.rates(NU, 1.0, -0.1, 0.0, LAMBDA).unwrap();
    let up = m.rates(NU, 1.0, 0.1, 0.0, LAMBDA).unwrap();
    assert!(down.mass_flux > up.mass_flux);
}

#[test]
fn monosized_rejects_bad_input() {
    let v = Vibration::NONE;
    assert!(Monosized::new(1.0, 0.5, 0.9, v, DEFAULT_RULE).is_err());
    assert!(Monosized::new(0.5, f64::NAN, 0.9, v, DEFAULT_RULE).is_err());
    assert!(Monosized::new(0.5, 0.5, 1.1, v, DEFAULT_RULE).is_err());
    assert!(Monosized::new(5e-324, 0.5, 0.9, v, DEFAULT_RULE).is_err());
    assert!(Monosized::new(0.5, 0.5, 0.9, v, Rule::Periodic { nodes: 8 }).is_err());
    let m = Monosized::new(0.5, 0.5, 0.9, v, DEFAULT_RULE).unwrap();
    assert!(m.rates(0.3, 0.0, 0.0, 0.0, 1.0).is_err());
    assert!(m.rates(0.3, 1e-200, 0.0, 0.0, 1.0).is_err());
    assert!(m.rates(1.0, 1.0, 0.0, 0.0, 1.0).is_err());
    assert!(m.rates(0.3, 1.0, f64::INFINITY, 0.0, 1.0).is_err());
    assert!(m.rates(0.3, 1.0, 0.0, f64::NAN, 1.0).is_err());
    assert!(m.rates(0.3, 1.0, 0.0, 0.0, -1.0).is_err());
    // α = 0 is an ordinary value: finite, and F = 0.
    let r = m.rates(0.3, 1.0, 0.01, 0.0, 1.0).unwrap();
    assert_eq!(r.energy_supply, 0.0);
    assert!(r.dissipation > 0.0 && r.pressure > 0.0);
}
