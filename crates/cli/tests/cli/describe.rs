//! `describe`: the units of the scene and its results, and every scene value marked as set
//! in the file `(scene)` or a default `(default)`.

use crate::example;
use granbc_cli::incline::Incline;
use granbc_cli::scene_io::{Source, lookup, parse_scene, scene_values};
use std::process::Command;

fn describe(path: &std::path::Path) -> (String, Option<i32>) {
    let out = Command::new(env!("CARGO_BIN_EXE_granbc"))
        .arg("describe")
        .arg(path)
        .output()
        .expect("the granbc binary runs");
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        out.status.code(),
    )
}

#[test]
fn describe_states_the_units() {
    let (text, code) = describe(&example("fig4_16_phase_180"));
    assert_eq!(code, Some(0));
    for unit in [
        "lengths in sigma",
        "velocities in sqrt(g sigma)",
        "time in sqrt(sigma/g)",
        "hold-up m_t = integral of nu dY (eq. (4.23)): mass per unit base area in units of rho_p sigma",
        "m_dot = integral of nu u dY (eq. (4.24))",
        "alpha = V/sqrt(g sigma) (eq. (3.39))",
        "flow.phi_deg and zeta_deg in degrees, base.theta in radians",
    ] {
        assert!(text.contains(unit), "`{unit}` missing:\n{text}");
    }
}

#[test]
fn describe_marks_values_from_the_file_and_defaults() {
    let (text, _) = describe(&example("fig4_16_phase_180"));
    for line in [
        "  material.e = 0.9 (scene)",
        "  material.nu_m = 0.65 (default)",
        "  flow.m_t = 6.77 (scene)",
        "  flow.nu_top = 0.000001 (default)",
        "  vibration.statistical.zeta_deg = 180.0 (scene)",
        "  vibration.statistical.b12 = 0.0 (default)",
        "  solver.preset = \"default\" (default)",
        "  solver.ode.rtol = not set (default)",
    ] {
        assert!(text.lines().any(|l| l == line), "`{line}` missing:\n{text}");
    }
    // The vibration form the scene does not use is not listed.
    assert!(!text.contains("vibration.harmonic"), "{text}");
    // A default value written into the file becomes (scene).
    let dir = crate::scratch("describe");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("nu_m.toml");
    let scene = std::fs::read_to_string(example("fig4_16_phase_180")).unwrap();
    std::fs::write(
        &path,
        scene.replace("\ne_w = 0.9\n", "\ne_w = 0.9\nnu_m = 0.65\n"),
    )
    .unwrap();
    let (text, _) = describe(&path);
    assert!(
        text.lines().any(|l| l == "  material.nu_m = 0.65 (scene)"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// On every example: a value is marked (scene) exactly when the file's table has the key,
/// and such a value is the file's.
#[test]
fn the_source_of_every_value_is_the_file_table() {
    for entry in std::fs::read_dir(crate::examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let doc = parse_scene::<Incline>(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let values = scene_values(&doc).unwrap();
        assert!(values.len() >= 30, "{}", path.display());
        for v in &values {
            let in_file = lookup(&doc.table, &v.key);
            assert_eq!(
                v.source == Source::Scene,
                in_file.is_some(),
                "{}: {}",
                path.display(),
                v.key
            );
            if let (Some(file), Some(value)) = (in_file, &v.value) {
                // Integers written for float keys read back as floats (toml prints 2 as 2.0).
                let same = match (file, value.parse::<f64>()) {
                    (toml::Value::Integer(i), Ok(f)) => *i as f64 == f,
                    (toml::Value::Float(x), Ok(f)) => *x == f,
                    (other, _) => other.to_string() == *value,
                };
                assert!(
                    same,
                    "{}: {} = {file} in the file, {value} resolved",
                    path.display(),
                    v.key
                );
            }
        }
    }
}
