//! Bad scenes name the key and the allowed range; impossible requests say what was searched
//! and where the steady range is; nothing panics.

use crate::example;
use granbc_cli::CliError;
use granbc_cli::incline::{Incline, run_scene};
use granbc_cli::scene_io::parse_scene;
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};

/// The Fig. 4.9 example without its comments (so that edits hit only keys).
fn fig09() -> String {
    std::fs::read_to_string(example("fig4_09_three_flows"))
        .unwrap()
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn unknown_key_is_named_with_its_path_and_the_allowed_keys() {
    let text = fig09().replace("m_t = 6.6", "m_t = 6.6\nmt = 3");
    let e = parse_scene::<Incline>(&text).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, CliError::UnknownKey { ref key, line: Some(_), .. } if key == "flow.mt"),
        "{msg}"
    );
    assert!(msg.contains("`m_t`") && msg.contains("`phi_deg`"), "{msg}");
    assert_eq!(e.exit_code(), 2);
    // An unknown table and an unknown vibration form.
    let e = parse_scene::<Incline>(&format!("{}\n[solvr]\npreset = \"fast\"\n", fig09())).unwrap_err();
    assert_eq!(e.key(), Some("solvr"), "{e}");
    let e = parse_scene::<Incline>(&fig09().replace("[flow]", "[vibration.random]\nalpha = 1.0\n[flow]"))
        .unwrap_err();
    assert_eq!(e.key(), Some("vibration.random"), "{e}");
    assert!(e.to_string().contains("`statistical`"), "{e}");
}

#[test]
fn out_of_range_values_name_key_and_range() {
    let vib = "[vibration.statistical]\nalpha = 1.0\nvt2 = 0.0\nvn2 = 3.0\nvtau2 = 0.0\n[flow]";
    let cases: [(String, &str, &str); 6] = [
        (fig09().replace("e = 0.9", "e = 1.5"), "material.e", "(0, 1]"),
        (
            fig09().replace("phi_deg = 13.5", "phi_deg = 60.0"),
            "flow.phi_deg",
            "[0, 45]",
        ),
        (
            fig09().replace("theta = 0.5235987755982988", "theta = 2.0"),
            "base.theta",
            "(0, pi/2]",
        ),
        (
            fig09().replace("[flow]", &vib.replace("vn2 = 3.0", "vn2 = 3.5")),
            "vibration.statistical.vn2",
            "[0, 3]",
        ),
        (
            fig09().replace("[flow]", &vib.replace("alpha = 1.0", "alpha = -1.0")),
            "vibration.statistical.alpha",
            "[0, ",
        ),
        (
            fig09().replace(
                "[flow]",
                &vib.replace("vn2 = 3.0\nvtau2 = 0.0", "vn2 = 2.0\nvtau2 = 1.0\nb23 = 0.5"),
            ),
            "vibration.statistical.b23",
            "{0}",
        ),
    ];
    for (text, key, range) in cases {
        let e = parse_scene::<Incline>(&text).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.key(), Some(key), "{msg}");
        assert!(msg.contains(range), "{msg}");
        assert_eq!(e.exit_code(), 2);
    }
}

#[test]
fn wrong_types_and_missing_keys() {
    let e = parse_scene::<Incline>(&fig09().replace("m_t = 6.6", "m_t = \"six\"")).unwrap_err();
    assert!(
        matches!(e, CliError::BadValue { ref key, .. } if key == "flow.m_t"),
        "{e}"
    );
    let e = parse_scene::<Incline>("[material]\ne = 0.9\ne_w = 0.9\n[flow]\nm_t = 1.0\n").unwrap_err();
    assert_eq!(e.key(), Some("base"), "{e}");
    let e = parse_scene::<Incline>(&fig09().replace("m_t = 6.6", "m_t = 6.6\nw_top = 0.3")).unwrap_err();
    assert!(matches!(e, CliError::KeyChoice { .. }), "{e}");
    assert!(e.to_string().contains("flow.m_t, flow.w_top"), "{e}");
}

#[test]
fn garbage_never_panics() {
    for text in [
        "",
        "[[",
        "material = 3",
        "[material]\ne = nan\ne_w = 0.9",
        "\u{0}\u{1}",
        "[flow]\nphi_deg = inf",
    ] {
        assert!(parse_scene::<Incline>(text).is_err(), "{text:?} was accepted");
    }
}

#[test]
fn phi_above_the_steady_range_says_so_and_gives_the_range() {
    let doc = parse_scene::<Incline>(&fig09().replace("phi_deg = 13.5", "phi_deg = 20.0")).unwrap();
    let e = run_scene(&doc.scene).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, CliError::NoSolution { .. }), "{msg}");
    assert_eq!(e.exit_code(), 3);
    assert!(
        msg.contains("w_top in [0.000001, 20]"),
        "searched range missing: {msg}"
    );
    assert!(msg.contains("outside the steady range"), "{msg}");
    // The steady range reported contains the scene's own phi = 13.5 deg (three flows there).
    let lo_hi = msg
        .split("phi in [")
        .nth(1)
        .and_then(|s| s.split(']').next())
        .unwrap();
    let v: Vec<f64> = lo_hi.split(',').map(|x| x.trim().parse().unwrap()).collect();
    assert!(v[0] <= 13.5 && 13.5 <= v[1] && v[1] < 20.0, "{msg}");
}

#[test]
fn bad_sweeps_are_refused() {
    let doc = parse_scene::<Incline>(&fig09()).unwrap();
    let spec = |key: &str, steps| SweepSpec {
        axes: vec![Axis {
            key: key.into(),
            from: 13.0,
            to: 14.0,
            steps,
            log: false,
        }],
        complement: None,
        same: Vec::new(),
    };
    let e = run_sweep(&doc, &spec("flow.phii_deg", 3), false).unwrap_err();
    assert_eq!(e.key(), Some("flow.phii_deg"), "{e}");
    let e = run_sweep(&doc, &spec("flow.phi_deg", 0), false).unwrap_err();
    assert!(matches!(e, CliError::Sweep(_)), "{e}");
    // w_top on a hold-up scene conflicts with m_t.
    let e = run_sweep(&doc, &spec("flow.w_top", 2), false).unwrap_err();
    assert!(matches!(e, CliError::KeyChoice { .. }), "{e}");
}

/// The flat solver keys of the old layout (docs/parts/cli.md maps them to the groups) are
/// unknown keys, named with their full path; the grouped keys are read, and their range
/// errors name the grouped key.
#[test]
fn old_flat_solver_keys_are_refused_by_name() {
    for (old, new) in [
        ("scan_points = 20", "[solver.scan]\npoints = 20"),
        ("scan_stride = 4", "[solver.scan]\nstride = 4"),
        ("scan_log = false", "[solver.scan]\nlog = false"),
        ("scan_rtol = 1e-5", "[solver.scan]\nrtol = 1e-5"),
        ("w_top_min = 0.01", "[solver.scan]\nw_top_min = 0.01"),
        ("w_top_max = 10.0", "[solver.scan]\nw_top_max = 10.0"),
        ("root_x_tol = 1e-10", "[solver.root]\nx_tol = 1e-10"),
        ("rtol = 1e-8", "[solver.ode]\nrtol = 1e-8"),
        ("method = \"rk4\"", "[solver.ode]\nmethod = \"rk4\""),
        ("max_depth = 100.0", "[solver.ode]\nmax_depth = 100.0"),
        (
            "energy_tolerance = 1e-2",
            "[solver.checks]\nenergy_tolerance = 1e-2",
        ),
    ] {
        let text = format!("{}\n[solver]\n{old}\n", fig09());
        let e = parse_scene::<Incline>(&text).unwrap_err();
        let name = old.split(' ').next().unwrap();
        let key = format!("solver.{name}");
        assert!(
            matches!(e, CliError::UnknownKey { key: ref k, .. } if *k == key),
            "{old}: {e}"
        );
        assert!(e.to_string().contains(&key), "{e}");
        assert!(
            e.to_string().contains("`scan`"),
            "the allowed keys are listed: {e}"
        );
        assert_eq!(e.exit_code(), 2);
        let doc =
            parse_scene::<Incline>(&format!("{}\n{new}\n", fig09())).unwrap_or_else(|e| panic!("{new}: {e}"));
        assert_ne!(
            doc.scene.solver,
            incline::scene::SolverSettings::default(),
            "{new}"
        );
    }
    let e = parse_scene::<Incline>(&format!("{}\n[solver.scan]\npoints = 1\n", fig09())).unwrap_err();
    assert_eq!(e.key(), Some("solver.scan.points"), "{e}");
    assert!(e.to_string().contains("[2, 10000]"), "{e}");
    let e = parse_scene::<Incline>(&format!("{}\n[solver.ode]\nscan_rtol = 1e-4\n", fig09())).unwrap_err();
    assert_eq!(e.key(), Some("solver.ode.scan_rtol"), "{e}");
}

/// A vibration whose second moment is not positive semidefinite names the off-diagonal keys
/// once, with the smallest principal minor.
#[test]
fn a_non_positive_vibration_names_its_keys_once() {
    let vib = "[vibration.statistical]\nalpha = 1.0\nvt2 = 3.0\nvn2 = 0.0\nvtau2 = 0.0\nb12 = 0.5\n[flow]";
    let e = parse_scene::<Incline>(&fig09().replace("[flow]", vib)).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, CliError::KeyChoice { .. }), "{msg}");
    assert_eq!(e.key(), Some("vibration.statistical.b12, b13, b23 (or zeta_deg)"));
    assert_eq!(msg.matches("scene keys").count(), 1, "{msg}");
    assert!(msg.contains("smallest principal minor"), "{msg}");
    assert_eq!(e.exit_code(), 2);
}
