//! `granbc branch`: the folds of the Fig 4.8 family against the figures code, the family
//! through every flow `run` finds, and the CSV/JSON/SVG outputs.

use granbc::figures::{Fidelity, registry};
use granbc_cli::CliError;
use granbc_cli::app::Application;
use granbc_cli::incline::{Incline, branch_report};
use granbc_cli::scene_io::parse_scene;
use std::path::PathBuf;
use std::process::Command;

fn example(stem: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/{stem}.toml"))
}

fn scene(stem: &str) -> incline::Scene {
    let text = std::fs::read_to_string(example(stem)).unwrap();
    parse_scene::<Incline>(&text).unwrap().scene
}

fn granbc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(args)
        .output()
        .expect("the granbc binary runs")
}

/// The fold values the Fig 4.8 figure computes (its parameters `fold 1`, `fold 2`:
/// "m_t 6.4739858e0, w_top 1.886786e-1, …"), parsed from the figure table.
fn figure_folds() -> Vec<(f64, f64)> {
    let fig = registry().into_iter().find(|f| f.id == "fig4_8").expect("fig4_8");
    let t = fig.table(Fidelity::Quick).unwrap();
    ["fold 1", "fold 2"]
        .iter()
        .map(|key| {
            let text = &t.parameters.iter().find(|(k, _)| k == key).unwrap().1;
            let num = |name: &str| -> f64 {
                let rest = &text[text.find(name).unwrap() + name.len()..];
                rest.trim_start()
                    .split([',', ' '])
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            };
            (num("m_t"), num("w_top"))
        })
        .collect()
}

/// The Fig 4.8 scene (w_top = 0.3 prescribed): `branch --param flow.m_t` finds the figure's two
/// folds, a minimum then a maximum of m_t, to the figure's printed digits (m_t to 8
/// significant digits, w_top to 7: half a unit of the last printed digit, relative) — the
/// figure traces the same family over a smaller box from another start.
#[test]
fn fig4_8_folds_are_the_figures() {
    let r = branch_report(&scene("fig4_08_incline_free_surface"), "flow.m_t").unwrap();
    let want = figure_folds();
    let kinds: Vec<&str> = r.folds.iter().map(|f| f.kind.as_str()).collect();
    assert_eq!(kinds, ["minimum", "maximum"]);
    for (f, (m, w)) in r.folds.iter().zip(want) {
        assert!((f.values[0] - m).abs() <= 5e-8 * m, "m_t {} vs {m}", f.values[0]);
        assert!(
            (f.values[1] - w).abs() <= 5e-7 * w,
            "w_top {} vs {w}",
            f.values[1]
        );
    }
}

/// Every flow `run` finds lies on the branch: for each flow at the scene's own parameter, a
/// segment of the branch brackets both its w_top and the parameter value (the family crosses
/// the scene's parameter there), and the number of such crossings equals the number of flows.
#[test]
fn the_branch_passes_through_every_run_flow() {
    let sc = scene("fig4_09_three_flows");
    let run = Incline::run(&sc).unwrap();
    assert_eq!(run.solutions.len(), 3);
    for (key, value) in [("flow.m_t", 6.6), ("flow.phi_deg", 13.5)] {
        let r = branch_report(&sc, key).unwrap();
        let segs: Vec<(f64, f64)> = r
            .points
            .windows(2)
            .filter(|p| (p[0][0] - value) * (p[1][0] - value) <= 0.0)
            .map(|p| (p[0][1].min(p[1][1]), p[0][1].max(p[1][1])))
            .collect();
        assert_eq!(segs.len(), run.solutions.len(), "{key}: crossings {segs:?}");
        // The branch's points are on the family to the corrector tolerance
        // x_tol·max(1, |ln w_top|, |p|) in ln w_top (its own start, a run flow, included).
        let x_tol = r.settings["corrector_x_tol"].as_f64().unwrap();
        for s in &run.solutions {
            let w = s.scalars.w_top;
            let tol = x_tol * 1f64.max(w.ln().abs()).max(value);
            assert!(
                segs.iter()
                    .any(|(a, b)| a.ln() - tol <= w.ln() && w.ln() <= b.ln() + tol),
                "{key}: flow {} at w_top {w} not on the branch {segs:?}",
                s.label
            );
        }
        // Where the scalars were evaluated at a point, the point is a flow of that parameter.
        let beta = r.columns.iter().position(|c| c == "beta").unwrap();
        let evaluated = r.points.iter().filter(|p| p[beta].is_finite()).count();
        assert!(
            evaluated * 10 >= r.points.len() * 9,
            "{key}: {evaluated} of {}",
            r.points.len()
        );
    }
}

#[test]
fn csv_json_svg_and_errors() {
    let s = example("fig4_08_incline_free_surface");
    let s = s.to_str().unwrap();
    let dir = std::env::temp_dir().join(format!("granbc-branch-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = granbc(&[
        "branch",
        s,
        "--param",
        "flow.m_t",
        "--out",
        dir.to_str().unwrap(),
        "--plot",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("branch.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["flow.m_t", "w_top", "beta"]);
    assert_eq!(header.last(), Some(&"fold"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 10 && rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(
        rows.iter()
            .filter(|r| r.last().unwrap().starts_with("near_"))
            .count(),
        2
    );
    let folds = std::fs::read_to_string(dir.join("folds.csv")).unwrap();
    assert_eq!(folds.lines().count(), 3, "{folds}");
    assert!(folds.lines().nth(1).unwrap().starts_with("minimum,"));
    let svg = std::fs::read_to_string(dir.join("branch.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..40.min(svg.len())]
    );
    assert!(svg.contains("polyline"));
    // JSON on stdout: columns, equal-length rows, folds with kind and values.
    let out = granbc(&["branch", s, "--param", "flow.m_t", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ncol = v["columns"].as_array().unwrap().len();
    assert!(
        v["points"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p.as_array().unwrap().len() == ncol)
    );
    assert_eq!(v["folds"].as_array().unwrap().len(), 2);
    assert_eq!(v["folds"][0]["values"].as_array().unwrap().len(), ncol);
    // An unsupported key is a typed error listing the supported ones, exit 2, JSON object.
    let out = granbc(&["branch", s, "--param", "base.theta", "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "base.theta");
    let msg = v["error"]["message"].as_str().unwrap();
    assert!(msg.contains("flow.m_t") && msg.contains("flow.phi_deg"), "{msg}");
    let e = branch_report(&scene("fig4_08_incline_free_surface"), "base.theta").unwrap_err();
    assert!(matches!(e, CliError::UnsupportedParameter { .. }), "{e}");
    // --plot without --out, and the help's example.
    let out = granbc(&["branch", s, "--param", "flow.m_t", "--plot"]);
    assert_eq!(out.status.code(), Some(2));
    let out = granbc(&["branch", "--help"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("granbc branch examples/"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// At a prescribed w_top (the cold example of Figs 4.6, 4.7) `branch --param flow.phi_deg`
/// follows the bases in (m, φ) from the shallowest dense base (m ≥ 1e-3): it passes through
/// that base as `run` finds it at the scene's φ (a crossing segment of φ = 10° brackets its
/// hold-up, to the corrector tolerance), and one of its folds is the lower end φ_exist that
/// `range` finds by the one-way continuation from another start (to the sum of the two
/// corrector tolerances).
#[test]
fn the_phi_family_at_a_fixed_w_top_holds_the_range_fold() {
    let sc = scene("range/fig4_06_cold_range");
    let r = branch_report(&sc, "flow.phi_deg").unwrap();
    assert_eq!(&r.columns[..2], ["flow.phi_deg", "m_t"]);
    let x_tol = r.settings["corrector_x_tol"].as_f64().unwrap();
    let run = Incline::run(&sc).unwrap();
    let dense: Vec<f64> = run
        .solutions
        .iter()
        .map(|s| s.scalars.m_t)
        .filter(|m| *m >= 1e-3)
        .collect();
    assert!(!dense.is_empty());
    let phi = sc.flow.phi_deg;
    for m in dense.iter().take(1) {
        let tol = x_tol * 1f64.max(m.ln().abs()).max(phi);
        let on = r.points.windows(2).any(|p| {
            let (a, b) = (p[0][1].min(p[1][1]), p[0][1].max(p[1][1]));
            (p[0][0] - phi) * (p[1][0] - phi) <= 0.0 && a.ln() - tol <= m.ln() && m.ln() <= b.ln() + tol
        });
        assert!(on, "the dense base m_t = {m} at phi = {phi} is not on the family");
    }
    let range = granbc_cli::incline::range_report(&sc).unwrap();
    let lo = &range.ends[0];
    assert!(
        r.folds
            .iter()
            .any(|f| f.kind == "minimum" && (f.values[0] - lo.value).abs() <= 2.0 * lo.tolerance),
        "folds {:?}, range lower end {lo:?}",
        r.folds
    );
}
