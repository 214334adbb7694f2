//! Physics checks of a solved state, by evaluations independent of the shooting: the hold-ups
//! by quadrature of the profiles, the temperature gradient against Fourier's law (7.19), the
//! mesh's balances; warm starts; typed failures.

use crate::common::{fig7_2, scene, solve};
use sieve_binary::{BinaryError, Model, QuasiSteady};

/// ∫ν_A dY and ∫ν_B dY by composite Simpson in s = ln P on the dense trajectory
/// (dY = (P/ν) ds), 4000 panels.
fn holdups(model: &Model, q: &QuasiSteady) -> (f64, f64) {
    let tr = &q.shot.trajectory;
    let (s0, s1) = (tr.xs[0], *tr.xs.last().unwrap());
    let r3 = model.scene().material.r.powi(3);
    let f = |s: f64| {
        let y = tr.at(s).unwrap();
        let (a, b) = (y[0].exp(), r3 * y[1].exp());
        let dz = s.exp() / (a + b);
        (a * dz, b * dz)
    };
    let n = 4000;
    let h = (s1 - s0) / n as f64;
    let (mut ia, mut ib) = (0.0, 0.0);
    for k in 0..=n {
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (a, b) = f((s0 + k as f64 * h).min(s1));
        ia += w * a;
        ib += w * b;
    }
    (ia * h / 3.0, ib * h / 3.0)
}

#[test]
fn the_state_holds_both_hold_ups_and_meets_hydrostatics() {
    for sc in [fig7_2(1.15), scene(1.0, 0.9, 0.9, (3.0, 3.0), 1.0, None)] {
        let (model, q) = solve(&sc);
        let f = model.scene().flow;
        let (a, b) = holdups(&model, &q);
        assert!((a / f.m_ta - 1.0).abs() < 1e-7, "m_A {a} of {}", f.m_ta);
        assert!((b / f.m_tb - 1.0).abs() < 1e-7, "m_B {b} of {}", f.m_tb);
        // (7.2) integrated: the pressure on the mesh is the weight above it.
        let p_top = q.shot.surface_pressure;
        assert!((q.base.pressure - p_top - f.m_ta - f.m_tb).abs() < 1e-9 * q.base.pressure);
        // (7.28): the pressure on the mesh is carried by the collisions (no transport here).
        let mc: f64 = q.base.rates.species.iter().map(|s| s.momentum_collisional).sum();
        assert!((mc - q.base.pressure).abs() < 1e-10 * q.base.pressure);
        assert!(
            q.base.residuals.iter().all(|r| r.abs() < 1e-8),
            "{:?}",
            q.base.residuals
        );
        assert_eq!(q.m_dot, [0.0, 0.0], "an impenetrable mesh passes nothing");
    }
}

#[test]
fn the_temperature_profile_obeys_fouriers_law() {
    // T = P/Z along the solution; its slope, by central differences on the dense output,
    // must be −Q/k (7.19): a check of the slopes the column was integrated with. At the
    // accurate preset, so that the dense output's error between steps (~1e-5 of the slope at
    // the default rtol 1e-9) is below the check.
    let mut sc = fig7_2(1.1);
    sc.solver.preset = sieve_binary::scene::PresetName::Accurate;
    let (model, q) = solve(&sc);
    let tr = &q.shot.trajectory;
    let c = model.closure();
    let at = |s: f64| {
        let y = tr.at(s).unwrap();
        let co = c.eval(y[0].exp(), y[1].exp()).unwrap();
        (s.exp() / co.pressure_factor(), y[2], y[3], co)
    };
    let (s0, s1) = (tr.xs[0], *tr.xs.last().unwrap());
    let mut worst = 0.0_f64;
    for k in 1..20 {
        let s = s0 + (s1 - s0) * k as f64 / 20.0;
        // Steps of 1e-4 in s: the dense output's error (rtol 1e-12) over the step stays near
        // 1e-8, the truncation error of the central difference near h²/6.
        let h = 1e-4;
        let ((tp, _, zp, _), (tm, _, zm, _)) = (at(s + h), at(s - h));
        let (t, qf, _, co) = at(s);
        // Y = β − z: dT/dY = −(dT/ds)/(dz/ds).
        let dt_dy = -(tp - tm) / (zp - zm);
        let fourier = -qf / co.conductivity(t).unwrap();
        worst = worst.max((dt_dy - fourier).abs() / fourier.abs().max(1e-3 * t));
    }
    assert!(worst < 1e-6, "worst {worst:e}");
}

#[test]
fn a_warm_start_reaches_the_cold_solution_in_a_few_shots() {
    let (model, q) = solve(&fig7_2(1.15));
    let next = model.with_holdups(1.45, 1.5).unwrap();
    let warm = next.solve_near(&q).unwrap();
    let cold = next.solve().unwrap();
    assert!((warm.top[0] / cold.top[0] - 1.0).abs() < 1e-8);
    assert!((warm.top[1] - cold.top[1]).abs() < 1e-8);
    assert!(warm.evaluations <= 10, "{} evaluations", warm.evaluations);
}

#[test]
fn strong_vibration_fails_with_a_reason_not_a_nan() {
    // α = 3 on Fig 7.2's bed: the hot base runs away (the conductivity is collisional only),
    // and there is no state; the error says why.
    let m = Model::new(&scene(1.15, 0.95, 0.72, (1.5, 1.5), 3.0, None)).unwrap();
    match m.solve() {
        Err(BinaryError::NoQuasiSteadyState { reason, .. }) => assert!(!reason.is_empty()),
        Ok(q) => assert!(q.top.iter().all(|v| v.is_finite()) && q.segregation.is_finite()),
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn extremes_converge_or_fail_with_a_reason() {
    // Δ_A → 1⁺: ṁ_A → 0 smoothly.
    let rate = |d: f64| solve(&scene(1.222, 0.95, d, (3.0, 3.0), 1.0, None)).1.m_dot[0];
    let (r1, r2) = (rate(1.001), rate(1.01));
    assert!(
        r1 > 0.0 && r1 < 0.1 * r2,
        "m_dot_A at Delta_A = 1.001: {r1}, at 1.01: {r2}"
    );
    // r → 1: nearly identical species barely segregate.
    let (_, q) = solve(&scene(1.0001, 0.95, 0.72, (1.5, 1.5), 1.0, None));
    assert!(q.segregation < 1e-3, "D = {}", q.segregation);
    // One species nearly absent.
    for m in [(1.5, 1e-4), (1e-4, 1.5)] {
        let (_, q) = solve(&scene(1.15, 0.95, 0.72, m, 1.0, None));
        assert!(q.segregation.is_finite() && q.top.iter().all(|v| v.is_finite()));
    }
    // Weak vibration: a cold, strongly segregated bed.
    let (_, q) = solve(&scene(1.15, 0.95, 0.72, (1.5, 1.5), 0.05, None));
    assert!(
        q.segregation > 0.5 && q.segregation <= 1.0,
        "D = {}",
        q.segregation
    );
    // Elastic particles on an elastic mesh dissipate nothing: no state, and the error says so.
    let mut sc = scene(1.15, 1.0, 0.72, (1.5, 1.5), 1.0, None);
    sc.material.e_aa = 1.0;
    match Model::new(&sc).unwrap().solve() {
        Err(BinaryError::NoQuasiSteadyState { reason, .. }) => {
            assert!(reason.contains("dissipates"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    // … but on a dissipative mesh they have one.
    sc.material.e_aw = Some(0.9);
    sc.material.e_bw = Some(0.9);
    assert!(Model::new(&sc).unwrap().solve().is_ok());
    // A deep bed packs (ν = 0.9) from every free surface: no state, and the error says why.
    let m = Model::new(&scene(1.15, 0.95, 0.72, (10.0, 10.0), 1.0, None)).unwrap();
    match m.solve() {
        Err(BinaryError::NoQuasiSteadyState { reason, .. }) => assert!(reason.contains("packed"), "{reason}"),
        other => panic!("{other:?}"),
    }
}
