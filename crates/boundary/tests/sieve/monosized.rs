//! Chapter 6 monosized forms vs the Chapter 5 per-species functions with σ = 1 (one
//! normalisation: the defining integral (5.18)).

use boundary::sieve::monosized::Monosized;
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::{FlowState, Vibration};
use geometry::quad::Quadrature;
use geometry::sieve::SieveMesh;

/// Same integrals, nodes mapped by different (equivalent) arithmetic: allow 1e-13 relative
/// (≈ 500 ε, the sums have 16 terms and a few cancelling contributions).
const ROUND: f64 = 1e-13;

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= ROUND * scale.max(a.abs()).max(b.abs())
}

#[test]
fn chapter6_equals_chapter5_with_sigma_one() {
    let q = Quadrature::new(DEFAULT_RULE).unwrap();
    for (r_t, r_tau) in [(0.6, 0.8), (0.9, 0.3), (0.5, 0.5)] {
        for b in [
            [[0.0; 3]; 3],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [[0.4, 0.0, 0.0], [0.0, 3.2, 0.0], [0.0, 0.0, 0.9]],
            [[0.0; 3], [0.0, 4.0, 0.0], [0.0; 3]],
        ] {
            let vib = Vibration::from_matrix(b).unwrap();
            let mono = Monosized::new(r_t, r_tau, 0.85, q.clone()).unwrap();
            let sb = SieveBoundary::new(
                SieveMesh::new(1.0 / r_t, 1.0 / r_tau).unwrap(),
                &[SieveSpecies::new(1.0, 0.85).unwrap()],
                vib,
                DEFAULT_RULE,
            )
            .unwrap();
            for (w, u, dudy) in [(0.7, 0.0, 0.0), (1.3, 0.05, -0.02), (0.2, -0.03, 0.04)] {
                let (nu, lambda) = (0.35, 1.2);
                let m = mono.rates(nu, w, u, dudy, &vib, lambda).unwrap();
                let mut g = [[0.0; 3]; 3];
                g[1][1] = dudy;
                let flow = FlowState {
                    nu,
                    temperature: w * w,
                    slip: [0.0, -u, 0.0],
                    grad_u: Some(g),
                };
                let c = sb.evaluate(0, &flow, lambda).unwrap();
                let s = c.momentum_collisional[1].abs();
                assert!(
                    close(m.mass_flux, c.mass_flux, 0.0),
                    "m {} {}",
                    m.mass_flux,
                    c.mass_flux
                );
                assert!(close(m.momentum_transport, c.momentum_transport[1], 0.0));
                assert!(close(m.energy_transport, c.energy_transport, 0.0));
                for a in 0..2 {
                    assert!(close(m.momentum_by_fibre[a], c.momentum_by_fibre[a][1], s));
                    assert!(close(
                        m.energy_supply_by_fibre[a],
                        c.energy_supply_by_fibre[a],
                        c.energy_supply.abs()
                    ));
                    assert!(close(
                        m.dissipation_by_fibre[a],
                        c.dissipation_by_fibre[a],
                        c.dissipation
                    ));
                }
                // (6.13), (6.18) corrected, assembled from the Chapter 5 rates.
                let p = c.momentum_collisional[1] - c.momentum_transport[1];
                let qn =
                    c.momentum_collisional[1] * (-u) + c.energy_supply - c.dissipation - c.energy_transport
                        + 1.5 * c.mass_flux * w * w;
                assert!(close(m.pressure, p, 0.0));
                assert!(close(m.energy_flux, qn, c.energy_supply.abs() + c.dissipation));
            }
            // (6.32)-(6.34) = the rates at u = 0 without gradient.
            let qs = mono.quasi_steady(0.35, 0.9, &vib, 1.2).unwrap();
            let r0 = mono.rates(0.35, 0.9, 0.0, 0.0, &vib, 1.2).unwrap();
            assert!(
                close(qs.pressure, r0.pressure, 0.0),
                "{} {}",
                qs.pressure,
                r0.pressure
            );
            assert!(close(qs.mass_flux, r0.mass_flux, 0.0));
            assert!(close(
                qs.energy_flux,
                r0.energy_flux,
                r0.energy_supply + r0.dissipation
            ));
        }
    }
}

#[test]
fn monosized_rejects_bad_input() {
    let q = Quadrature::new(DEFAULT_RULE).unwrap();
    assert!(Monosized::new(1.0, 0.5, 0.9, q.clone()).is_err());
    assert!(Monosized::new(0.5, f64::NAN, 0.9, q.clone()).is_err());
    assert!(Monosized::new(0.5, 0.5, 1.1, q.clone()).is_err());
    let m = Monosized::new(0.5, 0.5, 0.9, q).unwrap();
    let v = Vibration::NONE;
    assert!(m.rates(0.3, 0.0, 0.0, 0.0, &v, 1.0).is_err());
    assert!(m.rates(1.0, 1.0, 0.0, 0.0, &v, 1.0).is_err());
    assert!(m.rates(0.3, 1.0, f64::INFINITY, 0.0, &v, 1.0).is_err());
    assert!(m.rates(0.3, 1.0, 0.0, 0.0, &v, -1.0).is_err());
    // α = 0 is an ordinary value: finite, and F = 0.
    let r = m.rates(0.3, 1.0, 0.01, 0.0, &v, 1.0).unwrap();
    assert_eq!(r.energy_supply, 0.0);
    assert!(r.dissipation > 0.0 && r.pressure > 0.0);
}
