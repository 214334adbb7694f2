//! Quasi-steady states on a vibrating sieve (§6.3): their balances, the flow rate (6.34), the
//! trends the text states for Figs 6.4 and 6.8, and the extremes (Δ → 1⁺, deep and thin beds,
//! weak and strong vibration, e → 1, bad scenes).

use sieve_mono::{Model, QuasiSteady, Scene, SieveError};

/// The text's standard case (Figs 6.1–6.19): isotropic vibration V_n² = V_t² = V_τ² = 1,
/// e = e_w = 0.9, equal spacings Δ.
fn scene(delta: f64, alpha: f64, m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = {delta}\n[vibration.statistical]\nalpha = {alpha}\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

fn only_state(s: &Scene) -> QuasiSteady {
    let states = Model::new(s).unwrap().solve().unwrap();
    assert_eq!(states.states.len(), 1, "{:?}", states.rejected);
    states.states.into_iter().next().unwrap()
}

fn m_dot(delta: f64, alpha: f64, m_t: f64) -> f64 {
    only_state(&scene(delta, alpha, m_t)).m_dot
}

#[test]
fn a_state_satisfies_hydrostatics_the_energy_balance_and_the_sieve_balances() {
    let s = only_state(&scene(1.1, 1.0, 4.0));
    // The rule: the default preset integrates to rtol = atol = 1e-9 over a column ~10 deep;
    // its integral identities hold to 1e-7 (100 times the step tolerance).
    assert!(s.hydrostatic_residual < 1e-7, "{}", s.hydrostatic_residual);
    assert!(s.energy_balance_residual < 1e-7, "{}", s.energy_balance_residual);
    assert!(s.surface_pressure < 1e-6, "{}", s.surface_pressure);
    // The root: w_top is accepted when its secant step is below 10·rtol·w_top (the reported
    // error), and the energy residual (6.33), itself integrated to rtol = 1e-9, vanishes to
    // that scale: below 10·rtol. (Until session 9 a second round of full shots over-converged
    // it to ~1e-11; the rule never promised that, and the residual is not known below ~rtol.)
    let rtol = 1e-9;
    assert!(
        s.root.w_top_error <= 10.0 * rtol * s.w_top + 1e-12,
        "{:?}",
        s.root
    );
    assert!(s.root.residual.abs() < 10.0 * rtol, "{:?}", s.root);
    // (6.32) corrected: P0 = M^C(lambda0) - M~^T at the base, to rounding.
    let r = s.base.rates;
    assert!(
        (r.momentum_collisional - r.momentum_transport - s.base.pressure).abs() < 1e-12 * s.base.pressure
    );
    assert!(s.base.lambda > 0.0);
    // The profile: dilute and hot at the sieve, denser above (Fig 6.1), w falling upward.
    let p = s.profiles(201, 0.65).unwrap();
    let max_nu = p.nu.iter().copied().fold(0.0, f64::max);
    assert!(
        max_nu > p.nu[0] && p.nu[0] > *p.nu.last().unwrap(),
        "{:?}",
        &p.nu[..5]
    );
    assert!(
        p.w.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)),
        "w falls upward"
    );
}

#[test]
fn the_flow_rate_is_the_corrected_6_34_at_the_base() {
    let (delta, alpha) = (1.15, 2.0);
    let s = only_state(&scene(delta, alpha, 4.0));
    let r = 1.0 / delta;
    // (6.34) with (1 - r_t)(1 - r_tau): nu0 alpha (Omega0^2 + Vn^2)^{1/2} (2 pi)^{-1/2}, with
    // alpha^2 Omega0^2 = w0^2 and V_n^2 = 1.
    let closed = s.base.nu * (s.base.w.powi(2) + alpha * alpha).sqrt() / (2.0 * std::f64::consts::PI).sqrt()
        * (1.0 - r)
        * (1.0 - r);
    assert!((s.m_dot / closed - 1.0).abs() < 1e-12, "{} vs {closed}", s.m_dot);
}

#[test]
fn fig_6_4_the_flow_rate_rises_with_the_spacing_and_falls_with_the_holdup() {
    for m_t in [20.0, 8.0, 2.0] {
        let rates: Vec<f64> = [1.05, 1.1, 1.15].iter().map(|&d| m_dot(d, 1.0, m_t)).collect();
        assert!(rates.windows(2).all(|w| w[1] > w[0]), "m_t = {m_t}: {rates:?}");
    }
    for delta in [1.05, 1.1, 1.15] {
        let rates: Vec<f64> = [20.0, 8.0, 2.0].iter().map(|&m| m_dot(delta, 1.0, m)).collect();
        assert!(
            rates.windows(2).all(|w| w[1] < w[0]),
            "delta = {delta}: {rates:?}"
        );
    }
}

#[test]
fn fig_6_8_stronger_vibration_drains_faster_when_deep_and_slower_when_shallow() {
    assert!(m_dot(1.1, 3.0, 20.0) > m_dot(1.1, 1.0, 20.0));
    assert!(m_dot(1.1, 3.0, 2.0) < m_dot(1.1, 1.0, 2.0));
}

#[test]
fn as_the_holes_close_the_flow_rate_vanishes_smoothly() {
    // Delta -> 1+: the bed barely changes while m_dot ~ (1 - 1/Delta)^2 (the open area).
    let scaled: Vec<f64> = [1.1, 1.01, 1.001, 1.0001]
        .iter()
        .map(|&d: &f64| m_dot(d, 1.0, 4.0) / (1.0 - 1.0 / d).powi(2))
        .collect();
    for w in scaled.windows(2) {
        assert!((w[1] / w[0] - 1.0).abs() < 0.05, "{scaled:?}");
    }
}

#[test]
fn a_deep_bed_resolves_its_cold_top_layer() {
    // At m_t = 40 the free surface is ~1e-10 cold: the logit of nu and ln w resolve it.
    let s = only_state(&scene(1.1, 1.0, 40.0));
    assert!(s.w_top < 1e-8, "{}", s.w_top);
    assert!(
        s.hydrostatic_residual < 1e-7 && s.energy_balance_residual < 1e-7,
        "{s:?}"
    );
    // Beyond what the packing guard can represent the failure is typed, never NaN.
    match Model::new(&scene(1.1, 1.0, 100.0)).unwrap().solve() {
        Err(SieveError::NoEvaluablePoint { .. } | SieveError::NoQuasiSteadyState { .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_thin_hot_bed_needs_a_thinner_free_surface_and_says_so() {
    let thin = scene(1.1, 1.0, 1e-3);
    let e = Model::new(&thin).unwrap().solve().unwrap_err();
    assert!(matches!(e, SieveError::AllRejected { .. }), "{e}");
    assert!(e.to_string().contains("flow.nu_top"), "{e}");
    let mut thinner = thin.clone();
    thinner.flow.nu_top = 1e-10;
    let s = only_state(&thinner);
    assert!(
        s.surface_pressure < 1e-3 && s.hydrostatic_residual < 1e-7,
        "{s:?}"
    );
}

#[test]
fn weak_and_strong_vibration_normal_and_tangential_and_elastic_particles_converge() {
    let vib = |alpha: f64, vn2: f64, vt2: f64, vtau2: f64| {
        format!("[vibration.statistical]\nalpha = {alpha}\nvn2 = {vn2}\nvt2 = {vt2}\nvtau2 = {vtau2}\n")
    };
    let cases = [
        (0.05, vib(0.05, 1.0, 1.0, 1.0), 0.9),
        (10.0, vib(10.0, 1.0, 1.0, 1.0), 0.9),
        (1.0, vib(1.0, 3.0, 0.0, 0.0), 0.9),
        (1.0, vib(1.0, 0.0, 3.0, 0.0), 0.9),
        (1.0, vib(1.0, 1.0, 1.0, 1.0), 1.0),
    ];
    for (alpha, v, e) in cases {
        let text = format!("[material]\ne = {e}\ne_w = 0.9\n[mesh]\ndelta = 1.1\n{v}[flow]\nm_t = 4.0\n");
        let s = only_state(&toml::from_str(&text).unwrap());
        assert!(s.m_dot.is_finite() && s.m_dot > 0.0, "alpha {alpha}: {s:?}");
        assert!(
            s.hydrostatic_residual < 1e-7 && s.energy_balance_residual < 1e-6,
            "alpha {alpha}: {s:?}"
        );
    }
}

#[test]
fn bad_scenes_name_the_key() {
    let parse = |t: &str| -> Result<Model, SieveError> { Model::new(&toml::from_str::<Scene>(t).unwrap()) };
    let base = "[material]\ne = 0.9\ne_w = 0.9\n[flow]\nm_t = 4.0\n";
    let e = parse(&format!("{base}[mesh]\ndelta = 1.0\n")).unwrap_err();
    assert_eq!(e.key(), Some("mesh.delta"), "{e}");
    let e = parse(&format!("{base}[mesh]\ndelta = 1.1\ndelta_t = 1.2\n")).unwrap_err();
    assert!(matches!(e, SieveError::KeyChoice { .. }), "{e}");
    let e = parse(&format!("{base}[mesh]\ndelta_t = 1.2\n")).unwrap_err();
    assert!(matches!(e, SieveError::KeyChoice { .. }), "{e}");
    let e = parse("[material]\ne = 1.5\ne_w = 0.9\n[flow]\nm_t = 4.0\n[mesh]\ndelta = 1.1\n").unwrap_err();
    assert_eq!(e.key(), Some("material.e"), "{e}");
    let e = parse("[material]\ne = 0.9\ne_w = 0.9\n[flow]\nm_t = 0.0\n[mesh]\ndelta = 1.1\n").unwrap_err();
    assert_eq!(e.key(), Some("flow.m_t"), "{e}");
    assert!(toml::from_str::<Scene>(&format!("{base}[mesh]\ndelta = 1.1\nspacing = 2\n")).is_err());
}

#[test]
fn the_column_slopes_are_the_chapter_6_relations() {
    // The column uses kinetic's fused core_slopes at phi = 0, S/P = 0; they must be (6.29)
    // corrected and (6.30) as `dh0_dy_sieve`, `dnu0_dy_sieve` give them.
    let closure = kinetic::JenkinsRichman::new(0.65).unwrap();
    for e in [0.5, 0.9, 1.0] {
        let er = kinetic::Restitution::new(e).unwrap();
        for nu in [1e-6, 0.01, 0.2, 0.5, 0.64] {
            let co = closure.eval(nu).unwrap();
            for w in [1e-3, 0.3, 2.0] {
                for h in [-3.0, -0.1, 0.0, 0.4] {
                    let s = co.core_slopes(w, h, 1.0, er, 0.0).unwrap();
                    let (dnu, dh) = (
                        co.dnu0_dy_sieve(w * w, h).unwrap(),
                        co.dh0_dy_sieve(w * w, h, er).unwrap(),
                    );
                    // Rounding of the same expressions in another order: 1e-12 relative.
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300);
                    assert!(close(s.dnu_dy, dnu), "nu {nu} w {w} H {h}: {} vs {dnu}", s.dnu_dy);
                    assert!(
                        close(s.dh_dy, dh),
                        "nu {nu} w {w} H {h} e {e}: {} vs {dh}",
                        s.dh_dy
                    );
                }
            }
        }
    }
}

/// A state's tangent is d ln w_top/dm_t along its branch (against a central difference of
/// accurate solves); continuing from it to a 1 % lower hold-up gives the bracket search's
/// state from the predictor round and one round of full shots; a tangent from another scene
/// (α = 2) predicts badly and costs only the fall-back to the bracket search.
#[test]
fn a_state_continues_along_its_tangent() {
    for m_t in [4.0, 20.0] {
        let model = Model::new(&scene(1.1, 1.0, m_t)).unwrap();
        let s = model.unique_state().unwrap();
        let t = s.tangent.unwrap();
        assert_eq!(t.m_t, m_t);
        let ln_w = |m: f64| {
            let mut sc = scene(1.1, 1.0, m);
            sc.solver.preset = sieve_mono::scene::PresetName::Accurate;
            Model::new(&sc).unwrap().unique_state().unwrap().w_top.ln()
        };
        let h = 1e-3 * m_t;
        let d = (ln_w(m_t + h) - ln_w(m_t - h)) / (2.0 * h);
        println!("m_t {m_t}: tangent {} difference {d}", t.dln_w_dm);
        assert!(
            (t.dln_w_dm - d).abs() < 1e-3 * d.abs(),
            "m_t {m_t}: {} vs {d}",
            t.dln_w_dm
        );
        let next = model.with_holdup(0.99 * m_t).unwrap();
        let near = next.solve_near(s.w_top).unwrap();
        let cont = next.solve_continued(&s).unwrap();
        // Both roots are accepted within 10 rtol of w_top (rtol 1e-9).
        assert!(
            (cont.w_top / near.w_top - 1.0).abs() < 2e-8,
            "{} {}",
            cont.w_top,
            near.w_top
        );
        assert!((cont.m_dot / near.m_dot - 1.0).abs() < 1e-7);
        assert!(cont.root.evaluations <= 4, "{:?}", cont.root);
        assert!(cont.tangent.is_some());
        let other = Model::new(&scene(1.1, 2.0, m_t)).unwrap().unique_state().unwrap();
        let fallback = next.solve_continued(&other).unwrap();
        assert!((fallback.w_top / near.w_top - 1.0).abs() < 2e-8);
    }
}
