//! The JSON object (scene echoed, settings, scalars under the names, profile
//! arrays), the CSV files and the SVG plots.

use crate::{example, scratch};
use granbc_cli::app::Report;
use granbc_cli::incline::{Incline, SCALAR_COLUMNS, run_scene};
use granbc_cli::report::Format;
use granbc_cli::scene_io::load_scene;
use incline::Scene;

#[test]
fn json_schema_and_scene_echo() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    let report = run_scene(&doc.scene).unwrap();
    let v: serde_json::Value = serde_json::from_str(&report.json().unwrap()).unwrap();
    for key in ["scene", "settings", "solutions", "rejected"] {
        assert!(v.get(key).is_some(), "missing `{key}`");
    }
    // The scene echo deserializes back to the same scene (deny_unknown_fields: no extras).
    let echoed: Scene = serde_json::from_value(v["scene"].clone()).unwrap();
    assert_eq!(echoed, doc.scene);
    for key in [
        "preset",
        "method",
        "rtol",
        "atol",
        "max_steps",
        "root_x_tol",
        "w_top_range",
        "scan_points",
    ] {
        assert!(v["settings"].get(key).is_some(), "settings lacks `{key}`");
    }
    assert_eq!(v["settings"]["method"], "dormand_prince");
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 3);
    for (i, sol) in sols.iter().enumerate() {
        assert_eq!(sol["label"], format!("#{}", i + 1));
        for key in [
            "beta", "m_dot", "slip", "u_top", "u_bottom", "u_mean", "nu_mean", "w_mean", "w_top", "w_base",
        ] {
            assert!(sol["scalars"][key].is_f64(), "scalar `{key}` missing in {sol}");
        }
        let p = &sol["profiles"];
        let len = |k: &str| p[k].as_array().map(Vec::len).unwrap_or(0);
        assert_eq!(len("Y"), doc.scene.profile.points);
        for k in ["nu", "w", "u"] {
            assert_eq!(len(k), len("Y"), "`{k}` and `Y` differ in length");
        }
        // Y runs from the base to the free surface (the total depth).
        let y = p["Y"].as_array().unwrap();
        assert_eq!(y[0].as_f64(), Some(0.0));
        assert_eq!(y[y.len() - 1].as_f64(), sol["scalars"]["depth"].as_f64());
    }
}

#[test]
fn csv_and_svg_files() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    let report = run_scene(&doc.scene).unwrap();
    let dir = scratch("csv");
    let files = report.write(&dir, Format::Csv, true).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "scalars.csv",
            "profile_1.csv",
            "profile_2.csv",
            "profile_3.csv",
            "nu.svg",
            "w.svg",
            "u.svg"
        ]
    );
    let scalars = std::fs::read_to_string(dir.join("scalars.csv")).unwrap();
    let lines: Vec<&str> = scalars.lines().collect();
    assert_eq!(lines[0], format!("label,{}", SCALAR_COLUMNS.join(",")));
    assert_eq!(lines.len(), 4);
    assert!(lines[3].starts_with("#3,"));
    // Each CSV number parses back to the exact value (shortest round-trip formatting).
    let beta3: f64 = lines[3].split(',').nth(2).unwrap().parse().unwrap();
    assert_eq!(beta3, report.solutions[2].scalars.beta);
    let prof = std::fs::read_to_string(dir.join("profile_2.csv")).unwrap();
    assert_eq!(prof.lines().next(), Some("Y,nu,w,u"));
    assert_eq!(prof.lines().count(), doc.scene.profile.points + 1);
    let svg = std::fs::read_to_string(dir.join("u.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polyline").count() == 3);
    let json_files = report.write(&dir, Format::Json, false).unwrap();
    assert!(json_files[0].ends_with("result.json"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn summary_lists_every_solution() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    let text = run_scene(&doc.scene).unwrap().summary();
    assert!(text.starts_with("3 steady flows at phi = 13.5 deg"), "{text}");
    assert!(text.contains("\n#3 "), "{text}");
}
