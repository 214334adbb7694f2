//! The mean velocity u₁(Y) (6.36)–(6.37) corrected: the mass balance at the sieve, the
//! derivative ∂P₀/∂m_t against the independently differenced ∂ν₀/∂m_t (hydrostatics), its
//! error estimate, and the uniform descent of a deep bed's packed top (Fig 6.3).

use sieve_mono::scene::PresetName;
use sieve_mono::{Model, Scene};

fn scene(m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[vibration.statistical]\nalpha = 1.0\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

#[test]
fn at_the_mesh_the_velocity_carries_the_flow_rate() {
    for m_t in [2.0, 4.0, 16.0] {
        let model = Model::new(&scene(m_t)).unwrap();
        let s = model.unique_state().unwrap();
        let v = model.velocity_profile(&s, 51).unwrap();
        // (6.10): −ν₀u₁ = ṁ₁ at Y = 0, i.e. ∂P₀(0)/∂m_t = 1 (the hold-up above the mesh is
        // m_t), to the event location of the accurate preset.
        assert_eq!(v.y[0], 0.0);
        assert!((v.dp_dm[0] - 1.0).abs() < 1e-9, "{}", v.dp_dm[0]);
        assert!((-s.base.nu * v.u[0] / s.m_dot - 1.0).abs() < 1e-9);
        // The Richardson error estimate is small below the top tenth of the bed.
        for (y, e) in v.y.iter().zip(&v.dp_dm_error) {
            if *y < 0.9 * s.base.depth {
                assert!(*e < 1e-6, "m_t = {m_t}, Y = {y}: {e}");
            }
        }
    }
}

#[test]
fn the_derivative_of_the_pressure_is_minus_the_integral_of_that_of_the_solid_fraction() {
    // d/dY (∂P₀/∂m_t) = −∂ν₀/∂m_t (hydrostatics (6.24) differentiated): the left side from
    // the profile by central differences in Y, the right from two accurate states at
    // m_t ± h differenced in ν₀ at fixed Y.
    let m_t = 4.0;
    let model = Model::new(&scene(m_t)).unwrap();
    let s = model.unique_state().unwrap();
    let v = model.velocity_profile(&s, 401).unwrap();
    let mut accurate = scene(m_t);
    accurate.solver.preset = PresetName::Accurate;
    let a = Model::new(&accurate).unwrap();
    let h = 1e-3 * m_t;
    let lo = a.with_holdup(m_t - h).unwrap().unique_state().unwrap();
    let hi = a.with_holdup(m_t + h).unwrap().unique_state().unwrap();
    let nu_m = 0.65;
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 1..v.y.len() - 1 {
        let y = v.y[i];
        if y > 0.8 * s.base.depth {
            break;
        }
        let lhs = (v.dp_dm[i + 1] - v.dp_dm[i - 1]) / (v.y[i + 1] - v.y[i - 1]);
        let dnu = (hi.at(y, nu_m).unwrap().0 - lo.at(y, nu_m).unwrap().0) / (2.0 * h);
        worst = worst.max((lhs + dnu).abs());
        scale = scale.max(dnu.abs());
    }
    // The rule: central differences in Y (ΔY ≈ 0.024) and in m_t (h = 4e-3) each err by
    // O(Δ²·f''') ~ 1e-4 of the scale here; 1e-3 of the largest |∂ν₀/∂m_t|.
    assert!(worst < 1e-3 * scale, "worst {worst}, scale {scale}");
}

#[test]
fn fig_6_3_a_deep_bed_descends_as_a_uniform_solid() {
    // m_t = 16: "the upper regions are unthermalized and move downward as a uniform
    // closed-packed solid".
    let model = Model::new(&scene(16.0)).unwrap();
    let s = model.unique_state().unwrap();
    let v = model.velocity_profile(&s, 101).unwrap();
    assert!(v.u.iter().all(|&u| u < 0.0), "downward everywhere");
    let beta = s.base.depth;
    let upper: Vec<f64> =
        v.y.iter()
            .zip(&v.u)
            .filter(|(y, _)| **y >= 0.4 * beta && **y <= 0.9 * beta)
            .map(|(_, u)| *u)
            .collect();
    let (lo, hi) = upper
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &u| {
            (a.min(u), b.max(u))
        });
    assert!((hi - lo) / lo.abs() < 0.01, "{upper:?}");
    // A shallow bed (m_t = 2) is thermalized throughout: u varies through the depth.
    let model = Model::new(&scene(2.0)).unwrap();
    let s = model.unique_state().unwrap();
    let v = model.velocity_profile(&s, 101).unwrap();
    let mid: Vec<f64> =
        v.y.iter()
            .zip(&v.u)
            .filter(|(y, _)| **y >= 0.1 * s.base.depth && **y <= 0.5 * s.base.depth)
            .map(|(_, u)| *u)
            .collect();
    assert!(mid.first().unwrap() / mid.last().unwrap() > 1.5, "{mid:?}");
}
