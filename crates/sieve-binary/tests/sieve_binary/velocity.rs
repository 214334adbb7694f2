//! The mean velocities u_A, u_B of (7.25)–(7.26): the mass balance at the mesh, the error
//! estimates of the derivatives, and the text's statements about Fig 7.7.

use crate::common::{scene, solve};

/// Fig 7.6's sieve: r = 1.222, Δ_A = 1.1, α = 1.5, m_tB = 3 (only A passes).
fn fig7_6(m_ta: f64) -> sieve_binary::Scene {
    scene(1.222, 0.95, 1.1, (m_ta, 3.0), 1.5, None)
}

fn heights() -> Vec<f64> {
    (0..=28).map(|k| 0.5 * k as f64).collect()
}

#[test]
fn at_the_mesh_the_flux_of_each_species_is_what_leaves() {
    for sc in [fig7_6(3.0), scene(1.02, 0.95, 1.07, (3.0, 3.0), 1.0, None)] {
        let (model, q) = solve(&sc);
        let v = model.velocities(&q, &heights()).unwrap();
        assert_eq!(v.y[0], 0.0);
        let r3 = model.scene().material.r.powi(3);
        let nu = [q.base.n[0], r3 * q.base.n[1]];
        // ν_i u_i(0) = −ṁ_i: ∂N_A(0)/∂m_tA = 1, ∂N_B(0)/∂m_tB = 1/r³ and the cross terms 0.
        for i in 0..2 {
            let flux = nu[i] * [v.u_a[0], v.u_b[0]][i];
            assert!(
                (flux + q.m_dot[i]).abs() <= 1e-8 * q.m_dot[0],
                "species {i}: {flux} vs {}",
                q.m_dot[i]
            );
        }
        // Every derivative is accurate to its estimate, and the estimates are small.
        let worst = v
            .dn_dm_error
            .iter()
            .flatten()
            .flatten()
            .fold(0.0_f64, |m, e| m.max(*e));
        assert!(worst < 1e-5, "worst derivative error estimate {worst:e}");
        assert!((v.dn_dm[0][0][0] - 1.0).abs() < 1e-8);
    }
}

#[test]
fn fig_7_7_small_particles_rise_to_the_trapped_layer_early_and_fall_everywhere_later() {
    // m_tA = 3: A moves up in a band 6–9 diameters above the mesh, to the small particles
    // trapped at the top; B moves down everywhere, fastest near the mesh.
    let (model, q) = solve(&fig7_6(3.0));
    let v = model.velocities(&q, &heights()).unwrap();
    let band: Vec<f64> =
        v.y.iter()
            .zip(&v.u_a)
            .filter(|(y, _)| (6.0..=9.0).contains(*y))
            .map(|(_, u)| *u)
            .collect();
    assert!(band.iter().any(|u| *u > 0.0), "u_A in 6..9: {band:?}");
    assert!(v.u_a[1..6].iter().all(|u| *u < 0.0), "A falls near the mesh");
    assert!(
        v.u_b[1..].iter().all(|u| *u < 0.0),
        "B falls everywhere: {:?}",
        v.u_b
    );
    // m_tA = 1.5 (half gone): A falls wherever it is present in measure (ν_A > 1e-2).
    let (model, q) = solve(&fig7_6(1.5));
    let v = model.velocities(&q, &heights()).unwrap();
    let prof = model.profiles(&q).unwrap();
    let nu_a = |y: f64| {
        prof.iter()
            .min_by(|a, b| (a.y - y).abs().total_cmp(&(b.y - y).abs()))
            .unwrap()
            .nu_a
    };
    for (y, u) in v.y.iter().zip(&v.u_a) {
        if nu_a(*y) > 1e-2 {
            assert!(*u < 0.0, "u_A({y}) = {u}");
        }
    }
}
