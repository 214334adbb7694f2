//! `granbc range`: the ends of the steady range against the physics (a flow just inside each
//! end, none just outside), against the figures' Fig 4.6 limits, and as the user sees them
//! (text, JSON, help, failures).

use granbc_cli::incline::{Incline, range_report};
use granbc_cli::scene_io::parse_scene;
use incline::Model;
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

/// Offset from an end at which "just inside" and "just outside" are probed: 1e-3 deg, four
/// orders of magnitude above the reported tolerances (~1e-7 deg), so the probes test the
/// physics of the end, not its last digits.
const PROBE_DEG: f64 = 1e-3;

/// Fig 4.9 scene (m_t = 6.6): the lower end is a fold where flows #2 and #3 merge, the upper
/// end where the flow crosses the highest w_top searched while deepening without bound. Just
/// inside each end a flow exists, just outside none (the default solve misses the close pair
/// next to the fold, so existence there is shown by the flow nearest the fold's w_top).
#[test]
fn holdup_range_ends_are_where_flows_stop() {
    let sc = scene("fig4_09_three_flows");
    let r = range_report(&sc).unwrap();
    let (lo, hi) = (&r.ends[0], &r.ends[1]);
    assert_eq!((lo.end.as_str(), lo.kind.as_str()), ("lower", "fold"), "{lo:?}");
    assert_eq!(
        (hi.end.as_str(), hi.kind.as_str()),
        ("upper", "hot_limit"),
        "{hi:?}"
    );
    for e in [lo, hi] {
        assert!(e.tolerance > 0.0 && e.tolerance < PROBE_DEG / 100.0, "{e:?}");
    }
    let model = Model::new(&sc).unwrap();
    // Lower end: two flows near the fold's w_top just above it, none just below.
    let w_fold = lo.flow["w_top"];
    let inside = model.with_phi(lo.value + PROBE_DEG).unwrap();
    let near = inside.solve_near(w_fold).expect("a flow just above the fold");
    assert!(
        (near.scalars.w_top / w_fold).ln().abs() < 0.1,
        "{}",
        near.scalars.w_top
    );
    let outside = model.with_phi(lo.value - PROBE_DEG).unwrap();
    let e = outside.solve().unwrap_err();
    assert!(e.is_no_flow(), "{e}");
    assert!(outside.solve_near(w_fold).is_err());
    // Upper end: just below it the hold-up residual r(w_top) at m_t changes sign inside the
    // searched w_top range and has a root there (|r| at Brent's root far below its size at
    // the grid points: a flow, not a pole); just above, the solve finds no flow. (The default
    // solve misses the flow just below, rejecting its bracket: its scan shots at rtol 1e-4 do
    // not resolve r ~ 1e-8 of these deep flows; an issue-9 "flows missed near the ends" case.)
    let (w_min, w_max) = model.solver_record().w_range;
    let below = model.with_phi(hi.value - PROBE_DEG).unwrap();
    let res = |w: f64| {
        below
            .residual_for_holdup(w, sc.flow.m_t.unwrap())
            .map(|(_, b)| b.residual)
    };
    let n = 40;
    let ws: Vec<f64> = (0..=n)
        .map(|i| (w_min.ln() + (w_max.ln() - w_min.ln()) * i as f64 / n as f64).exp())
        .collect();
    let vals: Vec<(f64, f64)> = ws.iter().filter_map(|&w| res(w).ok().map(|v| (w, v))).collect();
    let bracket = vals
        .windows(2)
        .rev()
        .find(|p| (p[0].1 < 0.0) != (p[1].1 < 0.0))
        .map(|p| (p[0], p[1]))
        .expect("a sign change of the residual just below the upper end");
    let cfg = solve::root::RootConfig {
        x_tol: 1e-12,
        f_tol: 0.0,
        max_iterations: 200,
    };
    let root = solve::root::find_root(res, bracket.0.0, bracket.1.0, &cfg).unwrap();
    assert!(
        root.f.abs() <= 1e-3 * bracket.0.1.abs().min(bracket.1.1.abs()),
        "{root:?} {bracket:?}"
    );
    let e = model.with_phi(hi.value + PROBE_DEG).unwrap().solve().unwrap_err();
    assert!(e.is_no_flow(), "{e}");
    // The fold inside the range: where flows #1 and #2 merge (a maximum of phi), between the
    // ends; and the scene's phi lies in the range.
    assert!(
        r.folds
            .iter()
            .any(|f| f.kind == "maximum" && f.value > lo.value && f.value < hi.value)
    );
    assert!(lo.value < sc.flow.phi_deg && sc.flow.phi_deg < hi.value);
}

/// Reads the row θ = π/6 of the committed figures/ch4/fig4_6.csv (computed by the figures
/// code, `cargo xtask figures`): φ_exist, φ_β2, φ_max.
fn fig4_6_row() -> [f64; 3] {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../figures/ch4/fig4_6.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let row: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| (r[0] - std::f64::consts::FRAC_PI_6).abs() < 1e-5)
        .expect("a row at theta = pi/6");
    [row[1], row[2], row[3]]
}

/// The cold-flow example is the θ = π/6, e = 0.9 point of Fig 4.6: `range` gives that row of
/// the figure's table to the table's 6 significant digits (half a unit of the 6th digit
/// relative, plus the end's own tolerance), and φ_max is the text's 15.87° to 0.1° (as the
/// figure's own check).
#[test]
fn cold_range_is_the_fig4_6_row() {
    let r = range_report(&scene("range/fig4_06_cold_range")).unwrap();
    let want = fig4_6_row();
    let got = [r.ends[0].value, r.ends[2].value, r.ends[1].value];
    let kinds: Vec<&str> = r.ends.iter().map(|e| e.kind.as_str()).collect();
    assert_eq!(kinds, ["fold", "asymptote", "depth"]);
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        let tol = 5e-6 * w.abs() + [&r.ends[0], &r.ends[2], &r.ends[1]][k].tolerance;
        assert!((g - w).abs() <= tol, "limit {k}: range {g}, fig4_6.csv {w}");
    }
    assert!((r.ends[1].value - 15.87).abs() < 0.1);
}

#[test]
fn range_as_the_user_sees_it() {
    let s = example("fig4_09_three_flows");
    let out = granbc(&["range", s.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("steady range") && text.contains("fold of the family"),
        "{text}"
    );
    let out = granbc(&["range", s.to_str().unwrap(), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["parameter"], "flow.phi_deg");
    assert_eq!(v["ends"].as_array().unwrap().len(), 2);
    for e in v["ends"].as_array().unwrap() {
        for k in ["end", "value", "kind", "criterion", "tolerance"] {
            assert!(!e[k].is_null(), "{k}: {e}");
        }
        assert!(e["flow"]["w_top"].is_f64(), "{e}");
    }
    assert!(v["cost"]["evaluations"].as_u64().unwrap() > 0);
    // CSV: a header naming the parameter, one row per end.
    let out = granbc(&["range", s.to_str().unwrap(), "--format", "csv"]);
    let csv = String::from_utf8_lossy(&out.stdout);
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("end,flow.phi_deg,kind,tolerance,"),
        "{csv}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(
        rows[0].starts_with("lower,") && rows[0].contains(",fold,"),
        "{csv}"
    );
    assert!(
        rows[1].starts_with("upper,") && rows[1].contains(",hot_limit,"),
        "{csv}"
    );
    // The help shows an example; the top-level help lists the command.
    let out = granbc(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("range") && help.contains("branch"), "{help}");
    let out = granbc(&["range", "--help"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("granbc range examples/"));
    // At a warm w_top (0.3, not a cold scene) the family of bases thins to nothing below and
    // approaches its asymptote above (incline::range::top_range; the ends are checked against
    // independent solves in the incline tests).
    let s = example("fig4_06_incline_range_theta");
    let out = granbc(&["range", s.to_str().unwrap(), "--format", "json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["ends"][0]["kind"], "vanishing", "{v}");
    assert_eq!(v["ends"][1]["kind"], "asymptote", "{v}");
    // A failure (a hold-up of 100, above the saturated hold-up of the columns ~51: no flow at
    // any inclination) exits 3 and prints the JSON failure object.
    let dir = std::env::temp_dir().join(format!("granbc-range-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let heavy = dir.join("heavy.toml");
    let t = std::fs::read_to_string(example("fig4_09_three_flows")).unwrap();
    std::fs::write(&heavy, t.replace("m_t = 6.6\n", "m_t = 100.0\n")).unwrap();
    let out = granbc(&["range", heavy.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["exit_code"], 3);
    assert!(
        v["error"]["message"].as_str().unwrap().contains("no steady flow"),
        "{v}"
    );
    // A bad scene exits 2 naming the key.
    let bad = dir.join("bad.toml");
    let t = std::fs::read_to_string(example("fig4_09_three_flows")).unwrap();
    std::fs::write(&bad, t.replace("e = 0.9\n", "e = 1.5\n")).unwrap();
    let out = granbc(&["range", bad.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "material.e");
    let _ = std::fs::remove_dir_all(&dir);
}

/// An application that implements only the required items of the trait: `range` and
/// `branch` answer with the typed "has no range/branch" error (exit 2), as a Chapter 6
/// application will until it implements them.
mod without_range {
    use granbc_cli::CliError;
    use granbc_cli::app::{AppError, Application, ErrorKind, Report, unsupported_parameter};
    use granbc_cli::report::Format;

    #[derive(Debug, thiserror::Error)]
    #[error("never")]
    pub struct Never;
    impl AppError for Never {
        fn kind(&self) -> ErrorKind {
            ErrorKind::Failed
        }
    }

    #[derive(serde::Serialize)]
    pub struct Nothing;
    impl Report for Nothing {
        fn summary(&self) -> String {
            String::new()
        }
        fn csv(&self) -> String {
            String::new()
        }
        fn files(&self, _: Format, _: bool) -> Result<Vec<(String, String)>, CliError> {
            Ok(Vec::new())
        }
    }

    pub struct Bare;
    impl Application for Bare {
        const NAME: &'static str = "bare";
        type Scene = ();
        type Error = Never;
        type Report = Nothing;
        type Scalars = ();
        type Settings = ();
        const SCALAR_COLUMNS: &'static [&'static str] = &[];
        fn validate(_: &()) -> Result<(), Never> {
            Ok(())
        }
        fn describe(_: &()) -> Result<String, Never> {
            Ok(String::new())
        }
        fn settings(_: &()) -> Result<(), Never> {
            Ok(())
        }
        fn run(_: &()) -> Result<Nothing, CliError> {
            Ok(Nothing)
        }
        fn solve_point(_: &()) -> Result<Vec<(String, ())>, Never> {
            Ok(Vec::new())
        }
        fn scalar_values(_: &()) -> Vec<f64> {
            Vec::new()
        }
    }

    #[test]
    fn an_application_without_range_or_branch_says_so() {
        let e = Bare::range(&()).unwrap_err();
        assert!(matches!(e, CliError::Unsupported { command: "range", .. }), "{e}");
        assert_eq!(e.to_string(), "the bare application has no range");
        assert_eq!(e.exit_code(), 2);
        let e = Bare::branch(&(), "flow.m_t").unwrap_err();
        assert_eq!(e.to_string(), "the bare application has no branch");
        let e = unsupported_parameter::<Bare>("flow.m_t");
        assert!(
            matches!(
                e,
                CliError::Unsupported {
                    command: "branch",
                    ..
                }
            ),
            "{e}"
        );
        let e = unsupported_parameter::<granbc_cli::incline::Incline>("base.theta");
        assert_eq!(e.key(), Some("base.theta"));
        assert_eq!(e.exit_code(), 2);
    }
}
