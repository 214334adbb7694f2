//! Smoke test of the built `granbc` binary: exit codes and streams.

use crate::example;
use std::process::Command;

fn granbc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(args)
        .output()
        .expect("the granbc binary runs")
}

#[test]
fn binary_describe_run_and_errors() {
    let scene = example("fig4_16_phase_180");
    let scene = scene.to_str().unwrap();
    let out = granbc(&["describe", scene]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("solver: preset") && text.contains("vibration: alpha = 2"),
        "{text}"
    );

    let out = granbc(&["run", scene, "--format", "json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solutions"].as_array().unwrap().len(), 1);

    let bad = crate::scratch("bin");
    std::fs::create_dir_all(&bad).unwrap();
    let path = bad.join("bad.toml");
    let text = std::fs::read_to_string(example("fig4_16_phase_180")).unwrap();
    std::fs::write(&path, text.replace("[base]", "e_ww = 1\n\n[base]")).unwrap();
    let out = granbc(&["run", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("material.e_ww") && !err.contains("panicked"),
        "{err}"
    );

    let out = granbc(&["run", "/nonexistent/scene.toml"]);
    assert_eq!(out.status.code(), Some(1));
    let out = granbc(&["sweep", scene, "--param", "flow.phi_deg", "--from", "0"]);
    assert_eq!(out.status.code(), Some(2), "clap usage errors exit 2");
    let _ = std::fs::remove_dir_all(&bad);
}
