//! Scene validation: every bad key named; the one mesh's two spacings must agree (7.45).

use sieve_binary::{BinaryError, Model, Scene};

fn parse(src: &str) -> Scene {
    toml::from_str(src).expect("parses")
}

const BASE: &str =
    "[material]\nr = 1.2\ne_aa = 0.95\ne_bb = 0.9\n[mesh]\ndelta_a = 0.9\n[flow]\nm_ta = 1.0\nm_tb = 1.0\n";

fn key_of(src: &str) -> Option<&'static str> {
    match Model::new(&parse(src)) {
        Err(e) => e.key(),
        Ok(_) => None,
    }
}

#[test]
fn defaults_follow_the_text() {
    // e_AB = (e_AA + e_BB)/2 and e_iw = e_ii (§7.3).
    let s = parse(BASE);
    assert_eq!(s.material.restitutions(), [0.95, 0.925, 0.9, 0.95, 0.9]);
    assert_eq!(s.mesh.delta_a(1.2).unwrap(), 0.9);
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        ("r = 1.2", "r = 0.0", "material.r"),
        ("r = 1.2", "r = 11.0", "material.r"),
        ("e_aa = 0.95", "e_aa = 1.5", "material.e_aa"),
        ("e_bb = 0.9", "e_bb = -0.1", "material.e_bb"),
        ("e_bb = 0.9", "e_bb = 0.9\ne_ab = 0.0", "material.e_ab"),
        ("e_bb = 0.9", "e_bb = 0.9\ne_bw = 2.0", "material.e_bw"),
        ("delta_a = 0.9", "delta_a = 0.05", "mesh.delta_a"),
        ("m_ta = 1.0", "m_ta = 0.0", "flow.m_ta"),
        ("m_tb = 1.0", "m_tb = 1000.0", "flow.m_tb"),
        ("m_tb = 1.0", "m_tb = 1.0\nnu_top = 0.1", "flow.nu_top"),
    ];
    for (from, to, key) in cases {
        let src = BASE.replace(from, to);
        assert_eq!(key_of(&src), Some(key), "{to}");
    }
    let nan = BASE.replace("m_ta = 1.0", "m_ta = nan");
    assert_eq!(key_of(&nan), Some("flow.m_ta"));
    let solver = format!("{BASE}[solver]\nrtol = 1.0\n");
    assert_eq!(key_of(&solver), Some("solver.rtol"));
    let unknown = format!("{BASE}[solver]\nbogus = 1\n");
    assert!(toml::from_str::<Scene>(&unknown).is_err());
}

#[test]
fn the_two_spacings_of_one_mesh_must_agree() {
    // Δ_B = Δ_A/r (7.45): both keys are accepted when they agree.
    let both = BASE.replace("delta_a = 0.9", "delta_a = 1.2\ndelta_b = 1.0");
    assert!(Model::new(&parse(&both)).is_ok());
    let only_b = BASE.replace("delta_a = 0.9", "delta_b = 1.0");
    assert_eq!(parse(&only_b).mesh.delta_a(1.2).unwrap(), 1.2);
    // A larger species said to pass a mesh the smaller cannot: refused, naming the keys.
    let bad = BASE.replace("delta_a = 0.9", "delta_a = 0.9\ndelta_b = 1.1");
    match Model::new(&parse(&bad)) {
        Err(BinaryError::KeyChoice { keys, reason }) => {
            assert!(
                keys.contains("mesh.delta_a") && keys.contains("mesh.delta_b") && keys.contains("material.r")
            );
            assert!(reason.contains("which species can pass"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let none = BASE.replace("delta_a = 0.9", "");
    assert!(matches!(
        Model::new(&parse(&none)),
        Err(BinaryError::KeyChoice { .. })
    ));
}

#[test]
fn a_history_has_exactly_one_end() {
    let two = format!("{BASE}[history]\nm_end_a = 0.5\nt_end = 100.0\n");
    assert!(matches!(
        Model::new(&parse(&two)),
        Err(BinaryError::KeyChoice { keys, .. }) if keys.contains("history.m_end_a")
    ));
    let none = format!("{BASE}[history]\nt_star_a = [0.5]\n");
    assert!(matches!(
        Model::new(&parse(&none)),
        Err(BinaryError::KeyChoice { .. })
    ));
    let one = format!("{BASE}[history]\nm_end_a = 0.5\nt_star_a = [0.8]\n[solver.march]\nrtol = 1e-5\n");
    let s = parse(&one);
    assert!(Model::new(&s).is_ok());
    assert_eq!(s.march_config().rtol, 1e-5);
    let bad = format!("{BASE}[solver.march]\nrtol = 1.0\n");
    assert_eq!(key_of(&bad), Some("solver.march.rtol"));
}
