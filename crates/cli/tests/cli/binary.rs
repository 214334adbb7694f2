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

/// Issue 9's output cases: `run --format csv` prints CSV; `--plot` without `--out` names
/// `run`; with `--format json` a failure is also a JSON object on stdout; a sweep in which no
/// point has a flow prints its table and exits 3 with a summary of the reasons.
#[test]
fn outputs_and_failures_as_a_user_sees_them() {
    let scene = example("fig4_09_three_flows");
    let scene = scene.to_str().unwrap();
    let out = granbc(&["run", scene, "--format", "csv"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("label,m_t,beta"), "{text}");
    assert_eq!(lines.filter(|l| l.starts_with('#')).count(), 3, "{text}");

    let out = granbc(&["run", scene, "--plot"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("run: --plot needs --out"), "{err}");

    let dir = crate::scratch("json-failure");
    std::fs::create_dir_all(&dir).unwrap();
    let steep = dir.join("steep.toml");
    let text = std::fs::read_to_string(example("fig4_09_three_flows")).unwrap();
    std::fs::write(&steep, text.replace("phi_deg = 13.5", "phi_deg = 25.0")).unwrap();
    let out = granbc(&["run", steep.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["exit_code"], 3);
    assert!(
        v["error"]["message"].as_str().unwrap().contains("no steady flow"),
        "{v}"
    );
    assert!(
        !String::from_utf8_lossy(&out.stderr).is_empty(),
        "the message goes to stderr too"
    );
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text.replace("e = 0.9", "e = 1.5")).unwrap();
    let out = granbc(&["run", bad.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "material.e");
    assert_eq!(v["error"]["value"], 1.5);
    assert_eq!(v["error"]["range"], "(0, 1]");

    let out = granbc(&[
        "sweep",
        steep.to_str().unwrap(),
        "--param",
        "flow.phi_deg",
        "--from",
        "20",
        "--to",
        "25",
        "--steps",
        "3",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).lines().count(),
        4,
        "header + 3 rows"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no point of the sweep has a solution (3 points)"),
        "{err}"
    );
    // Three distinct reasons (they name their φ), one point each.
    assert_eq!(err.matches("1 × no steady flow").count(), 3, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--out` writes through a temporary file and a rename, and a re-run leaves no stale file of
/// the earlier run (a three-flow result's `profile_3.csv` next to a one-flow result); files the
/// command did not write stay.
#[test]
fn out_folders_hold_only_the_last_run() {
    let dir = crate::scratch("stale");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let three = example("fig4_09_three_flows");
    let out = granbc(&["run", three.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(dir.join("profile_3.csv").exists());
    let one = example("fig4_02_bed_holdup");
    let out = granbc(&["run", one.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(out.status.success());
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    assert_eq!(names, ["notes.txt", "profile_1.csv", "scalars.csv"]);
    // No temporary file is left behind.
    let hidden: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert_eq!(hidden, [".granbc-run.files"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A write that fails part-way leaves every earlier file whole, no temporary file, and the
/// previous list of written files (so the next run still knows what to clean up).
#[test]
fn a_failed_write_leaves_whole_files() {
    let dir = crate::scratch("failed-write");
    let w = |files: &[(&str, &str)]| {
        let files: Vec<(String, String)> = files
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        granbc_cli::report::write_files(&dir, "test", &files)
    };
    w(&[("a.csv", "old a"), ("b.csv", "old b")]).unwrap();
    let e = w(&[("a.csv", "new a"), ("no/such/dir.csv", "x")]).unwrap_err();
    assert_eq!(e.exit_code(), 1, "{e}");
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "new a");
    assert_eq!(std::fs::read_to_string(dir.join("b.csv")).unwrap(), "old b");
    assert_eq!(
        std::fs::read_to_string(dir.join(".granbc-test.files")).unwrap(),
        "a.csv\nb.csv\n"
    );
    let tmp = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains(".tmp-")
        })
        .count();
    assert_eq!(tmp, 0);
    let _ = std::fs::remove_dir_all(&dir);
}
