//! First-order corrections (§6.4): the conditions at both ends, the finite height L, and the
//! corrections' order: proportional to the flow rate, so that they vanish as Δ → 1⁺.

use sieve_mono::{Model, Scene, SieveError};

fn scene(delta: f64, alpha: f64, m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = {delta}\n[vibration.statistical]\nalpha = {alpha}\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

#[test]
fn the_corrected_state_meets_its_conditions_at_both_ends() {
    let model = Model::new(&scene(1.2, 1.0, 4.0)).unwrap();
    let s = model.unique_state().unwrap();
    let c = model.first_order(&s, 1e-10, 30).unwrap();
    // (6.56) at L, to the secant's tolerance.
    assert!(c.residual.abs() <= 1e-10, "{c:?}");
    // (6.54): the corrected pressure falls to the zeroth order's free-surface pressure P_top
    // (its own surface criterion, ν = ν_top; the corrected hold-up above L vanishes) at L,
    // below the zeroth-order free surface (Figs 6.1, 6.2: the corrected solution has a
    // finite height).
    let last = c.profile.last().unwrap();
    let p_top = s.shot().surface_pressure;
    assert!(
        (last[0] - c.depth).abs() < 1e-9 && (last[3] - p_top).abs() < 1e-9 * s.base.pressure,
        "{last:?}"
    );
    assert!(c.pressure_at(c.depth).unwrap().abs() < 1e-9 * s.base.pressure);
    assert!(
        c.depth < s.base.depth,
        "L = {} vs beta = {}",
        c.depth,
        s.base.depth
    );
    // (6.55): at the mesh the corrected pressure is still the hold-up.
    let first = c.profile[0];
    assert_eq!(first[0], 0.0);
    assert!(
        (first[3] - s.base.pressure).abs() < 1e-12 * s.base.pressure,
        "{first:?}"
    );
    // The corrected flow rate by the full (6.11) and by its linearisation agree to second
    // order in the correction.
    assert!(
        (c.m_dot - c.m_dot_linear).abs() < 10.0 * c.correction.powi(2) * s.m_dot,
        "{c:?}"
    );
}

#[test]
fn the_corrections_are_first_order_in_the_flow_rate() {
    // Every first-order field is proportional to ṁ₁, so the relative correction of the flow
    // rate divided by ṁ₁ barely changes while ṁ₁ falls a hundredfold as the holes close.
    let mut ratios = Vec::new();
    for delta in [1.2, 1.1, 1.05, 1.02] {
        let model = Model::new(&scene(delta, 1.0, 4.0)).unwrap();
        let s = model.unique_state().unwrap();
        let c = model.first_order(&s, 1e-10, 30).unwrap();
        assert!(c.correction > 0.0, "delta {delta}: {c:?}");
        ratios.push(c.correction / s.m_dot);
    }
    for r in &ratios {
        assert!((r / ratios[0] - 1.0).abs() < 0.05, "{ratios:?}");
    }
}

#[test]
fn bad_first_order_settings_are_refused() {
    let model = Model::new(&scene(1.1, 1.0, 4.0)).unwrap();
    let s = model.unique_state().unwrap();
    for (tol, it) in [(0.0, 10), (1.0, 10), (1e-9, 0), (1e-9, 1000)] {
        assert!(
            matches!(model.first_order(&s, tol, it), Err(SieveError::OutOfRange { .. })),
            "{tol} {it}"
        );
    }
}

#[test]
fn the_corrected_velocity_carries_the_corrected_flow_rate_and_stays_near_the_zeroth_order_one() {
    let model = Model::new(&scene(1.2, 1.0, 4.0)).unwrap();
    let s = model.unique_state().unwrap();
    let c = model.first_order(&s, 1e-10, 30).unwrap();
    let t0 = std::time::Instant::now();
    let u = model.corrected_velocity(&s, &c, 41, 1e-10).unwrap();
    eprintln!("corrected velocity in {:.0} ms", t0.elapsed().as_secs_f64() * 1e3);
    // At the mesh the corrected pressure is the hold-up (∂/∂m_t = 1) and −νu = ṁ (6.10),
    // to the Richardson error of the perturbed corrected states.
    assert_eq!(u.y[0], 0.0);
    assert!((u.dp_dm[0] - 1.0).abs() < 1e-6, "{}", u.dp_dm[0]);
    // Below the top tenth, within a few times the correction of the zeroth-order u₁.
    let u0 = model.velocity_profile(&s, 41).unwrap();
    for (k, y) in u.y.iter().enumerate() {
        if *y > 0.8 * c.depth {
            break;
        }
        let j =
            u0.y.iter()
                .position(|v| (v - y).abs() < 1e-9 * (1.0 + y))
                .or_else(|| u0.y.iter().position(|v| v >= y));
        let Some(j) = j else { continue };
        let rel = (u.u[k] / u0.u[j] - 1.0).abs();
        assert!(
            rel < 10.0 * c.correction + 0.05,
            "Y = {y}: {} vs {} ({rel})",
            u.u[k],
            u0.u[j]
        );
    }
}

#[test]
fn a_deep_bed_is_corrected_up_to_just_below_its_zeroth_order_surface() {
    // m_t = 8, 12, 16: the corrected height lies within hundredths of the zeroth-order surface,
    // above the perturbed states' surfaces (the sensitivity extends to it).
    for m_t in [8.0, 12.0, 16.0] {
        let model = Model::new(&scene(1.1, 1.0, m_t)).unwrap();
        let s = model.unique_state().unwrap();
        let c = model.first_order(&s, 1e-10, 50).unwrap();
        assert!(c.residual.abs() <= 1e-10, "{c:?}");
        assert!(
            c.depth < s.base.depth && s.base.depth - c.depth < 0.1,
            "m_t = {m_t}: L = {}, beta = {}",
            c.depth,
            s.base.depth
        );
        assert!(c.correction > 0.0 && c.correction < 0.01, "{}", c.correction);
    }
}

#[test]
fn strongly_vibrated_beds_are_corrected_from_the_energy_condition_at_the_free_surface() {
    // alpha = 3, 5, 10 at m_t = 4 (Fig 6.7): from T1(0) = 0 the corrected pressure grows
    // without bound above beta; the energy condition at beta (linear in T1(0)) predicts T1(0)
    // and the secant converges from there, to a surface L below beta.
    let mut previous = 0.0;
    for alpha in [1.0, 3.0, 5.0, 10.0] {
        let model = Model::new(&scene(1.1, alpha, 4.0)).unwrap();
        let s = model.unique_state().unwrap();
        let c = model.first_order(&s, 1e-10, 50).unwrap();
        assert!(c.residual.abs() <= 1e-10, "alpha {alpha}: {c:?}");
        assert!(
            c.depth < s.base.depth,
            "alpha {alpha}: L {} beta {}",
            c.depth,
            s.base.depth
        );
        assert!(c.pressure_at(c.depth).unwrap().abs() < 1e-9 * s.base.pressure);
        // A first-order correction: small, positive, and growing with the vibration.
        assert!(
            c.correction > previous && c.correction < 0.02,
            "alpha {alpha}: {}",
            c.correction
        );
        previous = c.correction;
    }
}

#[test]
fn the_zeroth_order_continues_above_its_surface_as_its_atmosphere() {
    let model = Model::new(&scene(1.1, 1.0, 4.0)).unwrap();
    let s = model.unique_state().unwrap();
    let nu_m = model.scene().material.nu_m;
    let beta = s.base.depth;
    let t = s.w_top * s.w_top;
    let below = s.state_at_height(beta - 1e-9, nu_m).unwrap();
    let at = s.state_at_height(beta, nu_m).unwrap();
    let above = s.state_at_height(beta + 1e-9, nu_m).unwrap();
    for k in 0..4 {
        assert!(
            (below[k] - at[k]).abs() < 1e-6 && (above[k] - at[k]).abs() < 1e-6,
            "{k}: {below:?} {at:?} {above:?}"
        );
    }
    // Hydrostatics in the atmosphere: dm/dy = -nu, and nu decays with the scale height w_top^2.
    let nu = |y: f64| nu_m / (1.0 + (-s.state_at_height(y, nu_m).unwrap()[0]).exp());
    for dy in [0.5 * t, 3.0 * t, 10.0 * t] {
        let y = beta + dy;
        let h = 1e-4 * t;
        let dm = (s.state_at_height(y + h, nu_m).unwrap()[3] - s.state_at_height(y - h, nu_m).unwrap()[3])
            / (2.0 * h);
        assert!((dm + nu(y)).abs() < 1e-3 * nu(y), "{dm} vs {}", nu(y));
        assert!((nu(y) / nu(beta) - (-dy / t).exp()).abs() < 1e-9);
    }
    assert!(s.state_at_height(-1.0, nu_m).is_none());
}

#[test]
fn a_bed_too_deep_for_the_first_order_integration_fails_with_a_typed_reason() {
    // m_t = 40: the top layer (w_top^2 ~ 1e-19) is thinner than the resolution of Y near beta;
    // the correction fails by name, not as a bare step-size error.
    let model = Model::new(&scene(1.2, 1.0, 40.0)).unwrap();
    let s = model.unique_state().unwrap();
    match model.first_order(&s, 1e-10, 50) {
        Err(SieveError::FirstOrder { reason, .. }) => assert!(reason.contains("resolve"), "{reason}"),
        other => panic!("{other:?}"),
    }
}
