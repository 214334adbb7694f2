//! Scene validation: every error names the key and the allowed range.

use boundary::spec::SpecError;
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
        ("solver.ode.rtol", Box::new(|s| s.solver.ode.rtol = Some(0.0))),
        (
            "solver.scan.w_top_max",
            Box::new(|s| s.solver.scan.w_top_max = 1e-7),
        ),
        ("solver.scan.points", Box::new(|s| s.solver.scan.points = Some(1))),
        ("solver.scan.stride", Box::new(|s| s.solver.scan.stride = Some(0))),
        ("solver.scan.rtol", Box::new(|s| s.solver.scan.rtol = Some(0.1))),
        (
            "solver.scan.rtol",
            Box::new(|s| s.solver.scan.rtol = Some(f64::NAN)),
        ),
        (
            "solver.checks.energy_tolerance",
            Box::new(|s| s.solver.checks.energy_tolerance = 0.0),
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

/// Every key of the solver groups, just outside its range on either side (and at NaN where
/// the key is a float): the error is `OutOfRange` naming the full dotted key, and the message
/// carries the allowed range.
#[test]
fn solver_groups_name_their_keys_and_ranges() {
    let cases: Vec<(&str, &str, Edit)> = vec![
        (
            "solver.ode.rtol",
            "[1e-16, 1e-4]",
            Box::new(|s| s.solver.ode.rtol = Some(1.0)),
        ),
        (
            "solver.ode.rtol",
            "[1e-16, 1e-4]",
            Box::new(|s| s.solver.ode.rtol = Some(f64::NAN)),
        ),
        (
            "solver.ode.atol",
            "[1e-100, 1e-3]",
            Box::new(|s| s.solver.ode.atol = Some(0.0)),
        ),
        (
            "solver.ode.atol",
            "[1e-100, 1e-3]",
            Box::new(|s| s.solver.ode.atol = Some(1.0)),
        ),
        (
            "solver.ode.step",
            "[1e-4, 0.1]",
            Box::new(|s| s.solver.ode.step = Some(0.0)),
        ),
        (
            "solver.ode.step",
            "[1e-4, 0.1]",
            Box::new(|s| s.solver.ode.step = Some(10.5)),
        ),
        (
            "solver.ode.max_steps",
            "[1000, 1e8]",
            Box::new(|s| s.solver.ode.max_steps = Some(9)),
        ),
        (
            "solver.ode.max_steps",
            "[1000, 1e8]",
            Box::new(|s| s.solver.ode.max_steps = Some(100_000_001)),
        ),
        (
            "solver.ode.max_depth",
            "(0, 1e12]",
            Box::new(|s| s.solver.ode.max_depth = Some(0.0)),
        ),
        (
            "solver.ode.max_depth",
            "(0, 1e12]",
            Box::new(|s| s.solver.ode.max_depth = Some(f64::INFINITY)),
        ),
        (
            "solver.root.x_tol",
            "(0, 1e-2]",
            Box::new(|s| s.solver.root.x_tol = Some(0.0)),
        ),
        (
            "solver.root.x_tol",
            "(0, 1e-2]",
            Box::new(|s| s.solver.root.x_tol = Some(1.0)),
        ),
        (
            "solver.scan.w_top_min",
            "(0, 1000]",
            Box::new(|s| s.solver.scan.w_top_min = 0.0),
        ),
        (
            "solver.scan.w_top_min",
            "(0, 1000]",
            Box::new(|s| s.solver.scan.w_top_min = 1e4),
        ),
        (
            "solver.scan.w_top_max",
            "(solver.scan.w_top_min, 1000]",
            Box::new(|s| s.solver.scan.w_top_max = 1e4),
        ),
        (
            "solver.scan.w_top_max",
            "(solver.scan.w_top_min, 1000]",
            Box::new(|s| s.solver.scan.w_top_max = s.solver.scan.w_top_min),
        ),
        (
            "solver.scan.points",
            "[2, 10000]",
            Box::new(|s| s.solver.scan.points = Some(10_001)),
        ),
        (
            "solver.scan.stride",
            "[1, 10000]",
            Box::new(|s| s.solver.scan.stride = Some(10_001)),
        ),
        (
            "solver.scan.rtol",
            "(0, 1e-3]",
            Box::new(|s| s.solver.scan.rtol = Some(0.0)),
        ),
        (
            "solver.checks.energy_tolerance",
            "[1e-4, 1]",
            Box::new(|s| s.solver.checks.energy_tolerance = 1.5),
        ),
        (
            "solver.checks.energy_tolerance",
            "[1e-4, 1]",
            Box::new(|s| s.solver.checks.energy_tolerance = f64::NAN),
        ),
    ];
    for (key, range, f) in cases {
        let mut s = base_scene();
        f(&mut s);
        // The group's own check and the scene's give the same error.
        let group = s.solver.validate().expect_err(key);
        let e = s.validate().expect_err(key);
        assert_eq!(e.to_string(), group.to_string());
        let msg = e.to_string();
        match e {
            InclineError::OutOfRange { key: k, range: r, .. } => {
                assert_eq!((k, r), (key, range), "{msg}");
            }
            other => panic!("{key}: unexpected {other}"),
        }
        assert!(msg.contains(key) && msg.contains(range), "{msg}");
    }
    // The edges of each range are accepted.
    let mut s = base_scene();
    s.solver.ode.step = Some(0.1);
    s.solver.ode.max_steps = Some(1000);
    s.solver.ode.max_depth = Some(1e12);
    s.solver.scan.points = Some(2);
    s.solver.scan.stride = Some(10_000);
    s.solver.scan.rtol = Some(1e-3);
    s.solver.checks.energy_tolerance = 1.0;
    s.validate().unwrap();
}

/// The solver's numerical settings left out take `solve`'s presets: today's values (72 scan
/// points, stride 8, bend 0.5, scan shots at rtol = atol = 1e-4) for every preset.
#[test]
fn scan_settings_come_from_the_solve_presets() {
    use incline::scene::PresetName;
    for preset in [PresetName::Fast, PresetName::Default, PresetName::Accurate] {
        let mut s = base_scene();
        s.solver.preset = preset;
        let m = Model::new(&s).unwrap();
        let r = m.solver_record();
        assert_eq!(
            (r.scan.points, r.scan.stride, r.scan.log, r.scan.bend),
            (72, 8, true, 0.5)
        );
        let stage = solve::shooting::ScanStage::preset(preset.solve());
        assert_eq!(stage.scan.points, r.scan.points);
        assert_eq!(stage.rtol, 1e-4);
        match (r.scan_ode.method, r.ode.method) {
            (
                solve::ode::Method::DormandPrince { rtol: scan, atol, .. },
                solve::ode::Method::DormandPrince { rtol, .. },
            ) => {
                assert_eq!((scan, atol), (rtol.max(1e-4), rtol.max(1e-4)), "{preset:?}");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(preset.as_str(), ["fast", "default", "accurate"][preset as usize]);
    }
    // An override wins.
    let mut s = base_scene();
    s.solver.scan.points = Some(20);
    s.solver.scan.stride = Some(1);
    s.solver.scan.log = false;
    let r = *Model::new(&s).unwrap().solver_record();
    assert_eq!((r.scan.points, r.scan.stride, r.scan.log), (20, 1, false));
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
            Err(InclineError::Vibration(SpecError::OutOfRange { key: "vibration.statistical.vt2 + vn2 + vtau2", value, .. })) if value == 5.0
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
        Err(InclineError::Vibration(SpecError::OutOfRange {
            key: "vibration.statistical.vn2",
            ..
        }))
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
    // The grouped solver tables, and the same scene back.
    let grouped = text.replace(
        "preset = \"fast\"",
        "preset = \"fast\"\n[solver.ode]\nmethod = \"rk4\"\nstep = 0.02\nmax_depth = 50.0\n[solver.root]\nx_tol = 1e-9\n[solver.scan]\nw_top_min = 0.01\npoints = 20\nlog = false\n[solver.checks]\nenergy_tolerance = 0.01",
    );
    let scene: Scene = toml::from_str(&grouped).unwrap();
    let s = &scene.solver;
    assert_eq!(s.ode.method, Some(incline::scene::MethodName::Rk4));
    assert_eq!(
        (s.ode.step, s.ode.max_depth, s.root.x_tol),
        (Some(0.02), Some(50.0), Some(1e-9))
    );
    assert_eq!(
        (s.scan.w_top_min, s.scan.w_top_max, s.scan.points),
        (0.01, 20.0, Some(20))
    );
    assert_eq!(
        (s.scan.log, s.scan.stride, s.checks.energy_tolerance),
        (false, None, 0.01)
    );
    let back: Scene = toml::from_str(&toml::to_string(&scene).unwrap()).unwrap();
    assert_eq!(back, scene);
    // The flat keys of the old layout are unknown keys now, each named.
    for (old, table) in [
        ("scan_points = 20", "solver"),
        ("root_x_tol = 1e-9", "solver"),
        ("energy_tolerance = 0.01", "solver"),
        ("rtol = 1e-6", "solver"),
        ("scan_rtol = 1e-4", "solver.scan"),
    ] {
        let doc = if table == "solver" {
            text.replace("preset = \"fast\"", &format!("preset = \"fast\"\n{old}"))
        } else {
            text.replace(
                "preset = \"fast\"",
                &format!("preset = \"fast\"\n[{table}]\n{old}"),
            )
        };
        let e = toml::from_str::<Scene>(&doc).unwrap_err().to_string();
        let name = old.split(' ').next().unwrap();
        assert!(
            e.contains("unknown field") && e.contains(&format!("`{name}`")),
            "{e}"
        );
    }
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
