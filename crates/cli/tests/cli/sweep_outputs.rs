//! `granbc sweep --zero … --plot` as a user runs it: the crossings table after the sweep
//! table on stdout, `crossings.csv`, the JSON member and the plots with `--out`.

use crate::example;
use std::process::Command;

fn granbc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(args)
        .output()
        .expect("the granbc binary runs")
}

const SWEEP: [&str; 10] = [
    "--param",
    "flow.phi_deg",
    "--from",
    "0",
    "--to",
    "10",
    "--steps",
    "21",
    "--quiet",
    "--zero",
];

#[test]
fn zero_crossings_on_stdout_and_in_files() {
    let scene = example("fig4_16_phase_180");
    let scene = scene.to_str().unwrap();
    let mut args = vec!["sweep", scene];
    args.extend(SWEEP);
    args.extend(["u_top,m_dot", "--zero", "u_bottom", "--zero-tol", "1e-7"]);
    let out = granbc(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let (table, crossings) = text
        .split_once("\n\n# zero crossings of u_top, m_dot, u_bottom")
        .unwrap();
    assert_eq!(table.lines().count(), 1 + 21);
    assert!(crossings.contains("x_tol = 1e-7"), "{crossings}");
    let rows: Vec<&str> = crossings.lines().skip(2).collect();
    assert_eq!(rows.len(), 3, "{crossings}");
    assert!(
        rows.iter().all(|r| r.contains(",#1,") && r.ends_with(",found,")),
        "{crossings}"
    );

    let dir = crate::scratch("sweep-zero");
    let d = dir.to_str().unwrap();
    let mut args = vec!["sweep", scene];
    args.extend(SWEEP);
    args.extend(["u_bottom", "--out", d, "--format", "json", "--plot"]);
    let out = granbc(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    let c = &json["crossings"];
    assert_eq!(c["parameter"], "flow.phi_deg");
    assert_eq!(c["config"]["x_tol"], 1e-6);
    let phi = c["rows"][0]["param"].as_f64().unwrap();
    assert!((7.5..8.0).contains(&phi), "{phi}");
    let csv = std::fs::read_to_string(dir.join("crossings.csv")).unwrap();
    assert!(
        csv.starts_with("# zero crossings of u_bottom in flow.phi_deg"),
        "{csv}"
    );
    // Default plot columns: the first four that vary (m_t is fixed in this sweep).
    for s in ["beta", "depth", "m_dot", "slip"] {
        let svg = std::fs::read_to_string(dir.join(format!("plot_{s}.svg"))).unwrap();
        assert_eq!(svg.matches("<polyline").count(), 1, "{s}");
    }
    assert!(!dir.join("plot_m_t.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);

    // --plot needs --out; an unknown column is refused by name before any solve.
    let mut args = vec!["sweep", scene];
    args.extend(SWEEP);
    args.extend(["u_bottom", "--plot"]);
    let out = granbc(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--plot needs --out"));
    let mut args = vec!["sweep", scene];
    args.extend(SWEEP);
    args.push("u_botom");
    let out = granbc(&args);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--zero `u_botom` is not a scalar column; one of m_t, beta"),
        "{err}"
    );
}
