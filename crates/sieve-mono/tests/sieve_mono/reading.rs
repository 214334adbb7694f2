//! The two readings of "at the sieve" (the mesh plane Y = 0, implemented; the particle
//! centres Y = ½): how much the other changes ṁ and t* (reported in docs/validation.md).

use sieve_mono::{ConditionsAt, Model, Scene};
use solve::Preset;
use solve::march::MarchConfig;

fn scene(m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[vibration.statistical]\nalpha = 1.0\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

#[test]
fn the_centres_reading_holds_less_above_the_plane_and_drains_more_slowly() {
    let mut ratios = Vec::new();
    for m_t in [20.0, 4.0, 2.0] {
        let mesh = Model::new(&scene(m_t)).unwrap();
        let centres = mesh.with_conditions_at(ConditionsAt::Centres);
        let (a, b) = (mesh.unique_state().unwrap(), centres.unique_state().unwrap());
        // Both states satisfy their own hydrostatics (the centres' column holds m_t − ½ν₀).
        assert!(a.hydrostatic_residual < 1e-7 && b.hydrostatic_residual < 1e-7);
        assert!((b.base.layer - 0.5 * b.base.nu).abs() < 1e-15);
        ratios.push(b.m_dot / a.m_dot);
        eprintln!(
            "m_t = {m_t}: m_dot mesh {:e}, centres {:e} ({:+.3} %)",
            a.m_dot,
            b.m_dot,
            100.0 * (b.m_dot / a.m_dot - 1.0)
        );
    }
    // A lighter column on the evaluation plane is less compressed there: a few per cent at
    // most, and the two readings agree in every trend.
    assert!(
        ratios.iter().all(|r| *r < 1.0 && (r - 1.0).abs() < 0.1),
        "{ratios:?}"
    );
    let cfg = MarchConfig::preset(Preset::Default);
    let t = |m: &Model| m.drain(2.0, &[], &cfg).unwrap().t_star.last().unwrap().1.unwrap();
    let mesh = Model::new(&scene(20.0)).unwrap();
    let (ta, tb) = (t(&mesh), t(&mesh.with_conditions_at(ConditionsAt::Centres)));
    eprintln!(
        "t*(20 -> 2): mesh {ta}, centres {tb} ({:+.3} %)",
        100.0 * (tb / ta - 1.0)
    );
    assert!(tb > ta && (tb / ta - 1.0).abs() < 0.1, "{ta} {tb}");
}
