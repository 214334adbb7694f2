//! Segregation at an impenetrable vibrating mesh (§7.4, Figs 7.2–7.5): identical species, the
//! relabelling of the species, and the text's statements.

use crate::common::{base_fractions, fig7_2, scene, solve};

#[test]
fn identical_species_have_identical_profiles_and_no_segregation() {
    // r = 1, e_AA = e_BB, equal loads: the labels mean nothing.
    let (model, q) = solve(&scene(1.0, 0.95, 0.72, (1.5, 1.5), 1.0, None));
    assert!(q.top[1].abs() < 1e-7, "phi_top = {}", q.top[1]);
    for p in model.profiles(&q).unwrap() {
        assert!(
            (p.nu_a - p.nu_b).abs() <= 1e-7 * (p.nu_a + p.nu_b) + 1e-300,
            "{p:?}"
        );
    }
    assert!(q.segregation < 1e-7, "D = {}", q.segregation);
    // Unequal loads of identical particles: a uniform composition ν_B/ν_A = 2, and D = 0 —
    // with (7.46) as printed (ν̄_A in both denominators) D would be 1/2 here.
    let (model, q) = solve(&scene(1.0, 0.95, 0.72, (1.0, 2.0), 1.0, None));
    assert!((q.top[1] - 2f64.ln()).abs() < 1e-7);
    for p in model.profiles(&q).unwrap().iter().filter(|p| p.nu_a > 1e-12) {
        assert!((p.nu_b / p.nu_a - 2.0).abs() < 1e-6, "{p:?}");
    }
    assert!(q.segregation < 1e-7, "D = {}", q.segregation);
}

#[test]
fn relabelling_the_species_changes_nothing_but_units() {
    // Fig 7.2's r = 1.15 mixture with B as the reference species: r' = 1/r, Δ' = Δ_A/r,
    // hold-ups in ρ_p σ_B (m' = m/r), α' = α/√r (B/(gσ_B)); then T' = T/r⁴ (w' = w/r²),
    // φ' = −φ, heights /r, and D is the same.
    // B also more dissipative (e_BB = 0.9), so the restitutions swap too.
    let r: f64 = 1.15;
    let (_, q) = solve(&scene(r, 0.9, 0.72, (1.5, 1.5), 1.0, None));
    let mut s = scene(1.0 / r, 0.95, 0.72 / r, (1.5 / r, 1.5 / r), 1.0 / r.sqrt(), None);
    s.material.e_aa = 0.9;
    let (_, p) = solve(&s);
    assert!(
        (p.top[0] - q.top[0] / (r * r)).abs() < 1e-6 * p.top[0],
        "{} {}",
        p.top[0],
        q.top[0]
    );
    assert!((p.top[1] + q.top[1]).abs() < 1e-6, "{} {}", p.top[1], q.top[1]);
    assert!((p.base.depth - q.base.depth / r).abs() < 1e-6 * p.base.depth);
    assert!(
        (p.segregation - q.segregation).abs() < 1e-6,
        "{} {}",
        p.segregation,
        q.segregation
    );
    assert!((p.base.lambda - q.base.lambda).abs() < 1e-6 * q.base.lambda);
}

#[test]
fn fig_7_2_smaller_particles_gather_at_the_vibrating_base() {
    let mut last_d = 0.0;
    for r in [1.05, 1.1, 1.15] {
        let (model, q) = solve(&fig7_2(r));
        let (a, b) = base_fractions(&model, &q);
        assert!(a > b, "r = {r}: nu_A(0) = {a}, nu_B(0) = {b}");
        // The larger particles settle away from the boundaries, in the middle.
        let prof = model.profiles(&q).unwrap();
        let peak_b = prof.iter().max_by(|x, y| x.nu_b.total_cmp(&y.nu_b)).unwrap();
        assert!(
            peak_b.y > 0.2 * q.base.depth && peak_b.y < 0.8 * q.base.depth,
            "{peak_b:?}"
        );
        // More size disparity, more segregation.
        assert!(q.segregation > last_d, "r = {r}: D = {}", q.segregation);
        last_d = q.segregation;
    }
}

#[test]
fn fig_7_3_the_more_dissipative_species_gathers_at_the_base() {
    // r = 1, e_AA = 0.95, e_BB = 0.9 and 0.85, Δ_A = 0.9, m = 3 each.
    let mut last_b = 0.0;
    for e_bb in [0.9, 0.85] {
        let (model, q) = solve(&scene(1.0, e_bb, 0.9, (3.0, 3.0), 1.0, None));
        let (a, b) = base_fractions(&model, &q);
        assert!(b > a, "e_BB = {e_bb}: nu_A(0) = {a}, nu_B(0) = {b}");
        assert!(b / a > last_b, "more inelastic, more of it at the base");
        last_b = b / a;
    }
}

#[test]
fn fig_7_4_five_percent_larger_dissipative_particles_reverse_it() {
    // e_BB = 0.85 and B 5 % larger: the smaller, more elastic A gathers at the base.
    let (model, q) = solve(&scene(1.05, 0.85, 0.9, (3.0, 3.0), 1.0, None));
    let (a, b) = base_fractions(&model, &q);
    assert!(a > b, "nu_A(0) = {a}, nu_B(0) = {b}");
}

#[test]
fn fig_7_5_segregation_rises_with_the_hold_up_and_falls_with_vibration() {
    let d = |m: f64, alpha: f64, vn2: Option<f64>| {
        solve(&scene(1.15, 0.95, 0.72, (m, m), alpha, vn2)).1.segregation
    };
    let by_m: Vec<f64> = [1.5, 2.25, 3.0].iter().map(|&m| d(m, 1.0, None)).collect();
    assert!(by_m.windows(2).all(|w| w[1] > w[0]), "{by_m:?}");
    let by_alpha: Vec<f64> = [0.5, 1.0, 1.5].iter().map(|&a| d(1.5, a, None)).collect();
    assert!(by_alpha.windows(2).all(|w| w[1] < w[0]), "{by_alpha:?}");
    let by_vn2: Vec<f64> = [0.0, 1.5, 3.0].iter().map(|&v| d(1.5, 1.0, Some(v))).collect();
    assert!(by_vn2.windows(2).all(|w| w[1] < w[0]), "{by_vn2:?}");
}
