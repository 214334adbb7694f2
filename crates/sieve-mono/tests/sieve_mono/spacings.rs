//! Unequal spacings Δ_t = 1.1 < Δ_τ = 1.2 (Figs 6.20–6.22): tangential vibration along t (the
//! direction of the smaller spacing) drives more collisions with the fibres than along τ.

use sieve_mono::{Model, QuasiSteady, Scene};

fn state(alpha: f64, (vt2, vtau2, vn2): (f64, f64, f64)) -> QuasiSteady {
    let s: Scene = toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta_t = 1.1\ndelta_tau = 1.2\n[vibration.statistical]\nalpha = {alpha}\nvt2 = {vt2}\nvtau2 = {vtau2}\nvn2 = {vn2}\n[flow]\nm_t = 4.0\n"
    ))
    .unwrap();
    Model::new(&s).unwrap().unique_state().unwrap()
}

const ALONG_T: (f64, f64, f64) = (3.0, 0.0, 0.0);
const ALONG_TAU: (f64, f64, f64) = (0.0, 3.0, 0.0);
const NORMAL: (f64, f64, f64) = (0.0, 0.0, 3.0);

#[test]
fn fig_6_21_vibration_along_the_closer_fibres_thermalizes_more() {
    // "the flows for tangential vibrations in the t-direction are more thermalized, more
    // dilute, faster, and deeper" (alpha = 1, m_t = 4).
    let (t, tau) = (state(1.0, ALONG_T), state(1.0, ALONG_TAU));
    assert!(t.base.w > tau.base.w, "hotter");
    assert!(t.base.nu < tau.base.nu, "more dilute");
    assert!(t.base.depth > tau.base.depth, "deeper");
    assert!(t.m_dot > tau.m_dot, "faster");
}

#[test]
fn fig_6_22_which_direction_drains_fastest_depends_on_the_intensity() {
    // Low alpha: the direction that transfers energy best drains fastest (normal, then t);
    // high alpha: the flows are already hot and dilute, and the order reverses.
    for alpha in [0.3, 1.0] {
        let (n, t, tau) = (
            state(alpha, NORMAL),
            state(alpha, ALONG_T),
            state(alpha, ALONG_TAU),
        );
        assert!(n.m_dot > t.m_dot && t.m_dot > tau.m_dot, "alpha = {alpha}");
    }
    for alpha in [3.0, 6.0] {
        let (t, tau) = (state(alpha, ALONG_T), state(alpha, ALONG_TAU));
        assert!(tau.m_dot > t.m_dot, "alpha = {alpha}");
    }
    let (n, t, tau) = (state(6.0, NORMAL), state(6.0, ALONG_T), state(6.0, ALONG_TAU));
    assert!(
        n.m_dot < t.m_dot && n.m_dot < tau.m_dot,
        "alpha = 6: normal least"
    );
}
