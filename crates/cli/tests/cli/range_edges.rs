//! The command near the ends of the steady range (issue 9, case 2): a run reports what
//! resolving the scan did (regions rescanned at full fidelity, flows merged) and the depth
//! limit of its columns; above the range, where the flows deepen without bound, the no-flow
//! message says when the columns stopped at the depth limit and which settings to raise.

use crate::{example, scratch};
use std::process::Command;

fn granbc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(args)
        .output()
        .expect("the granbc binary runs")
}

/// The Fig 4.9 scene with `edits` (find, replace) applied, written to a scratch file.
fn scene(name: &str, edits: &[(&str, &str)], extra: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = std::fs::read_to_string(example("fig4_09_three_flows")).unwrap();
    for (a, b) in edits {
        assert!(text.contains(a), "{a}");
        text = text.replace(a, b);
    }
    text.push_str(extra);
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_deep_flow_at_15_6_deg_on_a_fine_scan_reports_its_rescans_and_the_depth_limit() {
    let s = scene(
        "deep-flow",
        &[("phi_deg = 13.5", "phi_deg = 15.6")],
        "\n[solver.scan]\npoints = 400\nstride = 1\n",
    );
    let out = granbc(&["run", s.to_str().unwrap(), "--format", "json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let flows = v["solutions"].as_array().unwrap();
    assert_eq!(flows.len(), 1, "{v}");
    let w = flows[0]["scalars"]["w_top"].as_f64().unwrap();
    assert!((w / 6.535269 - 1.0).abs() < 1e-6, "{w}");
    // At 400 points the scan's signs are its noise on this deep flow's residual (|r| ~ 1e-8
    // against a scan error ~ 4e-7, where the old solve rejected every bracket): the result
    // says where it rescanned at full fidelity.
    let rescanned = v["resolution"]["rescanned"].as_array().unwrap();
    assert!(!rescanned.is_empty(), "{}", v["resolution"]);
    // The depth limit of the columns is part of the settings.
    assert!(v["settings"]["max_depth"].is_null(), "{v}");
    assert!(
        v["settings"]["max_depth_rule"]
            .as_str()
            .unwrap()
            .contains("isothermal")
    );
    let out = granbc(&["run", s.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("scan resolved: w_top rescanned at full fidelity"),
        "{text}"
    );
    assert!(
        text.contains("columns to depth 100 x the isothermal depth"),
        "{text}"
    );
}

#[test]
fn above_the_range_the_message_names_the_depth_limit_where_columns_stop_at_it() {
    // m_t = 12 at 16.5 deg (the range ends near 15.6 deg): the columns at w_top = 20 stop at
    // the depth limit before they hold the hold-up.
    let s = scene(
        "above",
        &[("phi_deg = 13.5", "phi_deg = 16.5"), ("m_t = 6.6", "m_t = 12")],
        "",
    );
    let out = granbc(&["run", s.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("outside the steady range"), "{err}");
    assert!(err.contains("stop at the depth limit"), "{err}");
    assert!(err.contains("solver.ode.max_depth"), "{err}");
    assert!(err.contains("granbc range"), "{err}");
    // With a depth limit set in the scene, the message names the value instead of the rule.
    let s = scene(
        "above-set",
        &[("phi_deg = 13.5", "phi_deg = 16.5"), ("m_t = 6.6", "m_t = 12")],
        "\n[solver.ode]\nmax_depth = 1000.0\n",
    );
    let out = granbc(&["run", s.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("stop at the depth limit 1000"), "{err}");
    assert!(!err.contains("(default: 100 times"), "{err}");
}
