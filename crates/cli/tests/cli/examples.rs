//! Every example scene loads, describes and solves; the figure families of Chapter 4 are all
//! covered.

use crate::{example, examples_dir};
use granbc_cli::incline::{Incline, run_scene};
use granbc_cli::scene_io::load_scene;

/// The example of each figure family of Chapter 4 (Figs. 4.2-4.17).
const FAMILIES: [(&str, &str); 11] = [
    ("4.2", "fig4_02_bed_holdup"),
    ("4.3", "fig4_03_bed_normal_fraction"),
    ("4.4", "fig4_04_bed_bumpiness"),
    ("4.5", "fig4_05_bed_slip"),
    ("4.6, 4.7", "fig4_06_incline_range_theta"),
    ("4.8", "fig4_08_incline_free_surface"),
    ("4.9", "fig4_09_three_flows"),
    ("4.10, 4.11", "fig4_10_incline_alpha"),
    ("4.12, 4.13", "fig4_12_incline_normal_fraction"),
    ("4.14", "fig4_14_incline_alpha_phi"),
    ("4.15", "fig4_15_incline_normal_fraction_phi"),
];

#[test]
fn every_figure_family_has_an_example() {
    for (fig, stem) in FAMILIES.iter().chain(&[("4.16, 4.17", "fig4_16_phase_180")]) {
        assert!(example(stem).is_file(), "no example for Fig. {fig}: {stem}.toml");
    }
}

#[test]
fn every_example_solves() {
    let mut n = 0;
    let mut entries: Vec<_> = std::fs::read_dir(examples_dir())
        .expect("examples/ exists")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    entries.sort();
    for path in entries {
        let doc = load_scene::<Incline>(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let text = doc
            .scene
            .describe()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(text.contains("solver:"), "{}", path.display());
        let report = run_scene(&doc.scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!report.solutions.is_empty(), "{}", path.display());
        for sol in &report.solutions {
            let s = &sol.scalars;
            for (name, v) in granbc_cli::incline::SCALAR_COLUMNS
                .iter()
                .zip(granbc_cli::incline::scalar_values(s))
            {
                assert!(v.is_finite(), "{}: {name} = {v}", path.display());
            }
            if let Some(m_t) = doc.scene.flow.m_t {
                // The hold-up event is located on the dense output of a Dormand-Prince run
                // with rtol = 1e-9 (default preset): allow 100 rtol relative.
                assert!(
                    (s.m_t - m_t).abs() <= 100.0 * 1e-9 * m_t,
                    "{}: m_t = {} vs {m_t}",
                    path.display(),
                    s.m_t
                );
            }
            if doc.scene.flow.phi_deg == 0.0 {
                // Horizontal bed (section 4.4): uniform velocity equal to -slip, so
                // u_top = u_bottom and m_dot = u m_t exactly (no velocity ODE).
                assert_eq!(s.u_top, s.u_bottom, "{}", path.display());
                assert_eq!(s.u_bottom, -s.slip, "{}", path.display());
            }
        }
        n += 1;
    }
    assert!(n >= 12, "only {n} example scenes");
}

#[test]
fn fig4_09_has_three_flows() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    let report = run_scene(&doc.scene).unwrap();
    let labels: Vec<&str> = report.solutions.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(labels, ["#1", "#2", "#3"]);
    // Labelled by increasing free-surface temperature; #3 the fastest and most dilute (text
    // under Fig. 4.9).
    let w: Vec<f64> = report.solutions.iter().map(|s| s.scalars.w_top).collect();
    assert!(w[0] < w[1] && w[1] < w[2], "{w:?}");
    let (s1, s3) = (&report.solutions[0].scalars, &report.solutions[2].scalars);
    assert!(s3.m_dot > s1.m_dot && s3.nu_mean < s1.nu_mean);
}
