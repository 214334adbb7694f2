//! Scene validation: every error names the key and the allowed range.

use incline::scene::{StatisticalVibration, VibrationSpec};
use incline::{InclineError, Model, Scene, catalogue};

/// The Fig. 4.2 bed at m_t = 5 (`incline::catalogue`).
fn base_scene() -> Scene {
    catalogue::fig4_2_bed(5.0)
}

fn key_of(e: InclineError) -> &'static str {
    match e {
        InclineError::OutOfRange { key, .. } => key,
        InclineError::KeyChoice { keys, .. } => keys,
        other => panic!("unexpected error {other}"),
    }
}

/// One scene edit.
type Edit = Box<dyn Fn(&mut Scene)>;

#[test]
fn out_of_range_values_name_their_key() {
    let cases: Vec<(&str, Edit)> = vec![
        ("material.e", Box::new(|s| s.material.e = 1.2)),
        ("material.e_w", Box::new(|s| s.material.e_w = 0.0)),
        ("material.nu_m", Box::new(|s| s.material.nu_m = f64::NAN)),
        ("base.theta", Box::new(|s| s.base.theta = Some(2.0))),
        ("flow.phi_deg", Box::new(|s| s.flow.phi_deg = -1.0)),
        ("flow.phi_deg", Box::new(|s| s.flow.phi_deg = 60.0)),
        ("flow.m_t", Box::new(|s| s.flow.m_t = Some(0.0))),
        ("flow.nu_top", Box::new(|s| s.flow.nu_top = 0.5)),
        ("flow.mass_fraction", Box::new(|s| s.flow.mass_fraction = 1.0)),
        ("solver.rtol", Box::new(|s| s.solver.rtol = Some(0.0))),
        ("solver.w_top_max", Box::new(|s| s.solver.w_top_max = 1e-7)),
        ("solver.scan_points", Box::new(|s| s.solver.scan_points = 1)),
        ("solver.scan_stride", Box::new(|s| s.solver.scan_stride = 0)),
        ("solver.scan_rtol", Box::new(|s| s.solver.scan_rtol = 0.1)),
        ("solver.scan_rtol", Box::new(|s| s.solver.scan_rtol = f64::NAN)),
        (
            "solver.energy_tolerance",
            Box::new(|s| s.solver.energy_tolerance = 0.0),
        ),
        ("profile.points", Box::new(|s| s.profile.points = 0)),
        ("flow.m_t, flow.w_top", Box::new(|s| s.flow.w_top = Some(1.0))),
        ("flow.m_t, flow.w_top", Box::new(|s| s.flow.m_t = None)),
        (
            "base.theta, base.d, base.s, base.sigma",
            Box::new(|s| s.base.d = Some(1.0)),
        ),
    ];
    for (key, f) in cases {
        let mut s = base_scene();
        f(&mut s);
        let e = s.validate().expect_err(key);
        let msg = e.to_string();
        assert_eq!(key_of(e), key, "{msg}");
        assert!(msg.contains(key), "{msg}");
    }
}

#[test]
fn b23_is_refused_with_the_reason() {
    let mut s = base_scene();
    s.vibration = VibrationSpec::Statistical(StatisticalVibration {
        alpha: 1.0,
        b23: 0.2,
        ..Default::default()
    });
    let e = s.validate().unwrap_err();
    assert!(matches!(e, InclineError::B23NonZero { .. }), "{e}");
    assert!(e.to_string().contains("M_3 = 0"), "{e}");
}

#[test]
fn vibration_errors_come_from_boundary_and_name_the_scene_key() {
    // The boundary's check of eq. (3.41) (V_t² + V_n² + V_τ² = 3), reported under the keys.
    let mut s = base_scene();
    s.vibration = VibrationSpec::Statistical(StatisticalVibration {
        alpha: 1.0,
        vn2: 3.0,
        ..Default::default()
    });
    assert!(
        matches!(
            s.validate(),
            Err(InclineError::OutOfRange { key: "vibration.statistical.vt2 + vn2 + vtau2", value, .. }) if value == 5.0
        ),
        "{:?}",
        s.validate()
    );
    // A fraction outside [0, 3] names its own key.
    s.vibration = VibrationSpec::Statistical(StatisticalVibration {
        alpha: 1.0,
        vt2: 0.0,
        vn2: 3.5,
        vtau2: -0.5,
        ..Default::default()
    });
    assert!(matches!(
        s.validate(),
        Err(InclineError::OutOfRange {
            key: "vibration.statistical.vn2",
            ..
        })
    ));
}

#[test]
fn toml_round_trip_and_unknown_keys() {
    let text = r#"
[material]
e = 0.9
e_w = 0.9

[base]
theta = 0.5235987755982988

[vibration.statistical]
alpha = 2.0
vt2 = 1.5
vn2 = 1.5
vtau2 = 0.0
zeta_deg = 180.0

[flow]
phi_deg = 5.0
m_t = 6.77

[solver]
preset = "fast"
"#;
    let scene: Scene = toml::from_str(text).unwrap();
    assert_eq!(scene.material.nu_m, 0.65);
    assert_eq!(scene.flow.nu_top, 1e-6);
    let model = Model::new(&scene).unwrap();
    // b12 = V_t V_n cos ζ = −1.5 (Fig. 4.16), in units of σg: α² b12 = −6.
    assert!((model.boundary().vibration().b()[0][1] + 6.0).abs() < 1e-12);
    let back: Scene = toml::from_str(&toml::to_string(&scene).unwrap()).unwrap();
    assert_eq!(back, scene);
    let bad = text.replace("m_t = 6.77", "m_t = 6.77\nmt = 3");
    assert!(toml::from_str::<Scene>(&bad).is_err());
}

#[test]
fn describe_lists_terms_and_settings() {
    let mut s = base_scene();
    s.flow.phi_deg = 10.0;
    let d = s.describe().unwrap();
    for needle in [
        "eq. (4.8)",
        "(4.20)",
        "(4.22)",
        "energy supply F",
        "velocity-gradient",
        "Dormand-Prince",
        "Brent",
    ] {
        assert!(d.contains(needle), "missing {needle} in\n{d}");
    }
}
