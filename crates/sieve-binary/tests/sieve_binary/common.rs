//! Scenes of §7.4 and helpers.

use sieve_binary::{Model, QuasiSteady, Scene};

/// A binary scene: size ratio r, e_AA = 0.95 and e_BB, Δ_A, the hold-ups, α and the vibration
/// (isotropic for `vn2` = None, else V_n² = vn2, V_t² = 3 − vn2, V_τ² = 0).
pub fn scene(r: f64, e_bb: f64, delta_a: f64, m: (f64, f64), alpha: f64, vn2: Option<f64>) -> Scene {
    let vib = vn2.map_or(String::new(), |v| {
        format!("vn2 = {v}\nvt2 = {}\nvtau2 = 0.0\n", 3.0 - v)
    });
    let src = format!(
        "[material]\nr = {r}\ne_aa = 0.95\ne_bb = {e_bb}\n[mesh]\ndelta_a = {delta_a}\n[vibration.statistical]\nalpha = {alpha}\n{vib}[flow]\nm_ta = {}\nm_tb = {}\n",
        m.0, m.1
    );
    toml::from_str(&src).expect("valid scene")
}

/// The Fig 7.2 scene at size ratio r: α = 1, isotropic, Δ_A = 0.72, e = 0.95, m = 1.5 each.
pub fn fig7_2(r: f64) -> Scene {
    scene(r, 0.95, 0.72, (1.5, 1.5), 1.0, None)
}

pub fn solve(scene: &Scene) -> (Model, QuasiSteady) {
    let model = Model::new(scene).expect("valid scene");
    let state = model.solve().unwrap_or_else(|e| panic!("no state: {e}"));
    (model, state)
}

/// (ν_A, ν_B) at the mesh.
pub fn base_fractions(model: &Model, q: &QuasiSteady) -> (f64, f64) {
    let r3 = model.scene().material.r.powi(3);
    (q.base.n[0], r3 * q.base.n[1])
}
