//! The `sieve` application (Chapter 6) and `granbc optimize`: quasi-steady states and
//! draining histories through `run` (JSON shape, CSV files), sweeps, `describe`, the optimum
//! vibration, typed errors with their exit codes, and every scene in `examples/ch6/`.

use crate::{examples_dir, scratch};
use clap::Parser;
use granbc_cli::CliError;
use granbc_cli::app::{Application, Report};
use granbc_cli::cli::{Cli, SWEEPABLE_KEYS_HEADING};
use granbc_cli::report::Format;
use granbc_cli::scene_io::{SceneDoc, Source, load_scene, lookup, parse_scene, scene_values, sweepable_keys};
use granbc_cli::sieve::{RunReport, SCALAR_COLUMNS, Sieve, run_scene};
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};
use sieve_mono::Model;
use std::path::PathBuf;
use std::process::Command;

fn ch6(stem: &str) -> PathBuf {
    examples_dir().join("ch6").join(format!("{stem}.toml"))
}

fn text(stem: &str) -> String {
    std::fs::read_to_string(ch6(stem)).unwrap()
}

fn doc(text: &str) -> SceneDoc<Sieve> {
    parse_scene::<Sieve>(text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn granbc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granbc"))
        .args(args)
        .output()
        .expect("the granbc binary runs")
}

/// A scratch scene file with `text`.
fn write_scene(dir: &std::path::Path, name: &str, text: &str) -> String {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// Fig 6.4's sieve drained from m_t = 2 to 1e-3: the thin hot bed's state ceases to exist on
/// the way (its free surface needs a lower flow.nu_top), so t* at 0.01 and at m_end is never
/// reached while t* at 1 is.
fn ceasing_history() -> String {
    text("fig6_04_history_delta")
        .replace("m_t = 20.0", "m_t = 2.0")
        .replace("m_end = 2.0", "m_end = 0.001")
        .replace("t_star = [16.0, 12.0, 8.0, 4.0]", "t_star = [1.0, 0.01]")
}

/// The scene echoed in a result's JSON text, read back. serde_json's default float parser
/// (no `float_roundtrip` feature) may miss the nearest double by one ulp, e.g. on the default
/// `solver.w_top_min = 1e-60`; the writer is exact (shortest round-trip text), so that value
/// is read from the text with Rust's exact parser, after checking the two differ by at most
/// 2 ulp (4.4e-16 relative).
fn echoed(json: &str) -> sieve_mono::Scene {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    let mut scene: sieve_mono::Scene = serde_json::from_value(v["scene"].clone()).unwrap();
    // `scene` is the first member holding `w_top_min` (settings has `w_top_range`).
    let at = json.find("\"w_top_min\": ").unwrap() + "\"w_top_min\": ".len();
    let end = at + json[at..].find([',', '\n']).unwrap();
    let exact: f64 = json[at..end].trim().parse().unwrap();
    let parsed = scene.solver.w_top_min;
    assert!((parsed / exact - 1.0).abs() <= 4.4e-16, "{parsed} vs {exact}");
    scene.solver.w_top_min = exact;
    scene
}

#[test]
fn a_state_run_has_the_library_state_its_scalars_and_profiles() {
    let d = doc(&text("fig6_01_profiles"));
    let RunReport::State(r) = run_scene(&d.scene).unwrap() else {
        panic!("a scene without [history] runs the state");
    };
    let state = Model::new(&d.scene).unwrap().unique_state().unwrap();
    assert_eq!(r.solutions.len(), 1);
    let sol = &r.solutions[0];
    let s = &sol.scalars;
    // The command computes nothing of its own: the library's state, bit for bit.
    assert_eq!(s.m_dot, state.m_dot);
    assert_eq!(s.w_top, state.w_top);
    assert_eq!(s.lambda, state.base.lambda);
    assert_eq!(s.m_t, 4.0);
    assert!(s.m_dot > 0.0 && s.lambda > 0.0);
    for (name, v) in SCALAR_COLUMNS.iter().zip(s.values()) {
        assert!(v.is_finite(), "{name} = {v}");
    }
    assert!(s.hydrostatic_residual <= r.settings.check_tolerance);
    assert!(s.energy_balance_residual <= r.settings.check_tolerance);
    let p = &sol.profiles;
    assert_eq!(p.y.len(), granbc_cli::sieve::PROFILE_POINTS);
    assert_eq!((p.nu.len(), p.w.len()), (p.y.len(), p.y.len()));
    assert_eq!(p.y[0], 0.0);
    assert_eq!(*p.y.last().unwrap(), s.depth);
    // The profile at the mesh is the end of the shot: the dense output at a step's end is
    // that step's state up to the rounding of the interpolant (1e-9 relative is far above it).
    assert!(
        (p.nu[0] / s.nu_base - 1.0).abs() < 1e-9,
        "{} vs {}",
        p.nu[0],
        s.nu_base
    );
    assert!((p.w[0] / s.w_base - 1.0).abs() < 1e-9);
    // The free surface is dilute (nu = flow.nu_top = 1e-6 there, to the same rounding).
    assert!((p.nu.last().unwrap() / 1e-6 - 1.0).abs() < 1e-9);
}

#[test]
fn the_json_of_a_state_echoes_the_scene() {
    let d = doc(&text("fig6_20_unequal_spacings"));
    let report = run_scene(&d.scene).unwrap();
    let json = granbc_cli::report::to_json(&report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["kind"], "state");
    assert_eq!(echoed(&json), d.scene);
    assert_eq!(v["scene"]["mesh"]["delta_tau"], 1.2);
    assert!(
        v["scene"].get("history").is_none(),
        "no history table: none echoed"
    );
    let sol = &v["solutions"][0];
    assert_eq!(sol["label"], "#1");
    for c in SCALAR_COLUMNS {
        assert!(sol["scalars"][c].is_f64(), "{c}");
    }
    for k in ["Y", "nu", "w"] {
        assert_eq!(sol["profiles"][k].as_array().unwrap().len(), 101, "{k}");
    }
    assert_eq!(v["settings"]["preset"], "default");
    // The integrators: DOP853 for the refined shots, DOPRI5 for the scan's.
    assert_eq!(v["settings"]["method"], "dop853");
    assert_eq!(v["settings"]["scan_method"], "dormand_prince");
}

#[test]
fn the_json_of_a_history_has_points_columns_t_star_and_stop() {
    let d = doc(&text("fig6_04_history_delta"));
    let report = run_scene(&d.scene).unwrap();
    let json = granbc_cli::report::to_json(&report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["kind"], "history");
    assert_eq!(v["alpha"], "scene");
    assert_eq!(echoed(&json), d.scene);
    let points = v["points"].as_array().unwrap();
    let col = |k: &str| -> Vec<f64> {
        v["history"][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (t, m, md) = (col("t"), col("m_t"), col("m_dot"));
    assert!(points.len() >= 3);
    assert_eq!(
        (t.len(), m.len(), md.len()),
        (points.len(), points.len(), points.len())
    );
    for (i, p) in points.iter().enumerate() {
        assert_eq!(p["t"].as_f64().unwrap(), t[i]);
        assert_eq!(p["m_t"].as_f64().unwrap(), m[i]);
        assert_eq!(p["m_dot"].as_f64().unwrap(), md[i]);
        for k in ["w_top", "nu_base", "w_base", "depth"] {
            assert!(p[k].as_f64().unwrap().is_finite(), "{k}");
        }
        assert!(p.get("alpha").is_none(), "the scene's alpha: no per-point alpha");
        assert!(
            p.get("correction").is_none(),
            "zeroth order: no per-point correction"
        );
    }
    assert_eq!(v["order"], "zeroth");
    assert_eq!((t[0], m[0]), (0.0, 20.0));
    assert!(t.windows(2).all(|w| w[1] > w[0]));
    assert!(m.windows(2).all(|w| w[1] < w[0]));
    // The text on Fig 6.4: the flow rate falls as the hold-up falls.
    assert!(md.windows(2).all(|w| w[1] < w[0]), "{md:?}");
    // t*: the requested hold-ups in order, then m_end; all reached, in increasing time.
    let ts = v["t_star"].as_array().unwrap();
    let ms: Vec<f64> = ts.iter().map(|x| x["m_t"].as_f64().unwrap()).collect();
    assert_eq!(ms, [16.0, 12.0, 8.0, 4.0, 2.0]);
    let times: Vec<f64> = ts.iter().map(|x| x["t"].as_f64().unwrap()).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    assert_eq!(v["stop"]["kind"], "reached");
    // The same history as the library's, bit for bit.
    let model = Model::new(&d.scene).unwrap();
    let h = d.scene.history.as_ref().unwrap();
    let lib = model.drain(h.m_end, &h.t_star, &d.scene.march_config()).unwrap();
    let lib_times: Vec<f64> = lib.t_star.iter().map(|(_, t)| t.unwrap()).collect();
    assert_eq!(times, lib_times);
    assert_eq!(
        v["cost"]["rate_evaluations"].as_u64().unwrap() as usize,
        lib.solves
    );
    // The march settings recorded are the preset's.
    assert_eq!(v["settings"]["march"]["rtol"], 1e-6);
    assert_eq!(v["settings"]["march"]["max_steps"], 10_000);
}

#[test]
fn a_history_that_ceases_reports_unreached_hold_ups_as_null() {
    let d = doc(&ceasing_history());
    let report = run_scene(&d.scene).unwrap();
    let v: serde_json::Value = serde_json::from_str(&granbc_cli::report::to_json(&report).unwrap()).unwrap();
    let ts = v["t_star"].as_array().unwrap();
    assert_eq!(ts.len(), 3);
    assert!(ts[0]["t"].as_f64().unwrap() > 0.0, "m_t = 1 is reached");
    assert!(ts[1]["t"].is_null() && ts[2]["t"].is_null(), "{ts:?}");
    assert_eq!(v["stop"]["kind"], "ceased");
    let last = v["points"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(v["stop"]["m_t"], last["m_t"]);
    assert_eq!(v["stop"]["t"], last["t"]);
    assert!(
        v["stop"]["reason"].as_str().unwrap().contains("flow.nu_top"),
        "{}",
        v["stop"]
    );
    // In CSV the unreached time is an empty cell with reached = false.
    let RunReport::History(h) = &report else {
        panic!("a history")
    };
    let csv = h.t_star_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "m_t,t,reached");
    assert!(lines[1].ends_with(",true"));
    assert_eq!(lines[2], "0.01,,false");
    assert_eq!(lines[3], "0.001,,false");
    assert!(report.summary().contains("not reached"));
}

/// CSV cells as numbers.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect()
}

#[test]
fn run_writes_the_csv_files_and_plots_of_states_and_histories() {
    let dir = scratch("sieve-files");
    let state = run_scene(&doc(&text("fig6_01_profiles")).scene).unwrap();
    let written = state.write(&dir.join("state"), Format::Csv, true).unwrap();
    let mut names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["nu.svg", "profile_1.csv", "scalars.csv", "w.svg"]);
    let scalars = std::fs::read_to_string(dir.join("state/scalars.csv")).unwrap();
    assert_eq!(
        scalars.lines().next().unwrap(),
        format!("label,{}", SCALAR_COLUMNS.join(","))
    );
    let profile = std::fs::read_to_string(dir.join("state/profile_1.csv")).unwrap();
    assert_eq!(profile.lines().next().unwrap(), "Y,nu,w");
    let RunReport::State(s) = &state else { panic!() };
    // CSV numbers are shortest round-trip text: they read back exactly.
    let p = rows(&profile);
    assert_eq!(p.len(), 101);
    for (k, row) in p.iter().enumerate() {
        assert_eq!(
            row,
            &vec![
                s.solutions[0].profiles.y[k],
                s.solutions[0].profiles.nu[k],
                s.solutions[0].profiles.w[k]
            ]
        );
    }
    assert!(
        std::fs::read_to_string(dir.join("state/nu.svg"))
            .unwrap()
            .contains("<polyline")
    );

    let history = run_scene(&doc(&text("fig6_04_history_delta")).scene).unwrap();
    let written = history.write(&dir.join("history"), Format::Csv, true).unwrap();
    let mut names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["history.csv", "m_dot.svg", "m_t.svg", "t_star.csv"]);
    let RunReport::History(h) = &history else { panic!() };
    let csv = std::fs::read_to_string(dir.join("history/history.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "t,m_t,m_dot,w_top,nu_base,w_base,depth"
    );
    let r = rows(&csv);
    assert_eq!(r.len(), h.points.len());
    for (row, p) in r.iter().zip(&h.points) {
        assert_eq!(row[..3], [p.t, p.m_t, p.m_dot]);
    }
    let ts = std::fs::read_to_string(dir.join("history/t_star.csv")).unwrap();
    assert_eq!(ts.lines().count(), 1 + 5);
    // JSON instead: one file, and the CSV files of the last run are removed.
    let written = history.write(&dir.join("history"), Format::Json, false).unwrap();
    assert_eq!(written.len(), 1);
    assert!(!dir.join("history/history.csv").exists());
    // `run --format csv` on stdout: the history table, then the t* table after a `#` line.
    let stdout = history.csv();
    assert!(stdout.starts_with("t,m_t,m_dot"));
    assert!(stdout.contains("\n\n# t_star"), "{stdout}");
    assert!(
        stdout
            .trim_end()
            .ends_with(&ts.lines().last().unwrap().to_string())
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_over_the_spacing_follows_fig_6_4() {
    let d = doc(&text("fig6_01_profiles"));
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "mesh.delta".into(),
            from: 1.05,
            to: 1.15,
            steps: 3,
            log: false,
        }],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(&d, &spec, false).unwrap();
    let v: serde_json::Value = serde_json::from_str(&table.json().unwrap()).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    let m_dot: Vec<f64> = pts
        .iter()
        .map(|p| {
            let sols = p["solutions"].as_array().unwrap();
            assert_eq!(sols.len(), 1, "{p}");
            sols[0]["scalars"]["m_dot"].as_f64().unwrap()
        })
        .collect();
    // The text on Fig 6.4: the flow rate rises with the spacing.
    assert!(m_dot[0] < m_dot[1] && m_dot[1] < m_dot[2], "{m_dot:?}");
    // The middle point is the run of the scene itself (Delta = 1.1), bit for bit.
    let RunReport::State(r) = run_scene(&d.scene).unwrap() else {
        panic!()
    };
    assert_eq!(m_dot[1], r.solutions[0].scalars.m_dot);
    let csv = table.csv();
    assert!(
        csv.starts_with(&format!("mesh.delta,label,{}", SCALAR_COLUMNS.join(","))),
        "{csv}"
    );
    // Fig 6.4 as a sweep of the history scene's hold-up: every point a state, down to and
    // below history.m_end (a sweep tabulates states; the history is not run), and the flow
    // rate falls with the hold-up.
    let d = doc(&text("fig6_04_history_delta"));
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "flow.m_t".into(),
            from: 1.0,
            to: 20.0,
            steps: 4,
            log: true,
        }],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(&d, &spec, false).unwrap();
    let v: serde_json::Value = serde_json::from_str(&table.json().unwrap()).unwrap();
    let m_dot: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p["solutions"][0]["scalars"]["m_dot"]
                .as_f64()
                .unwrap_or_else(|| panic!("{p}"))
        })
        .collect();
    assert_eq!(m_dot.len(), 4);
    assert!(m_dot.windows(2).all(|w| w[1] > w[0]), "{m_dot:?}");
}

/// The keys listed after the sieve's heading in a help text.
fn listed_sieve_keys(help: &str) -> Vec<String> {
    let start = help
        .find(&format!("{SWEEPABLE_KEYS_HEADING} of `sieve`"))
        .unwrap_or_else(|| panic!("no sieve key list in\n{help}"));
    help[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .flat_map(|l| l.split(','))
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect()
}

#[test]
fn the_help_lists_the_sieve_keys_and_every_one_is_accepted_by_sweep() {
    use clap::CommandFactory;
    let help = Cli::command()
        .find_subcommand_mut("sweep")
        .unwrap()
        .render_help()
        .to_string();
    let keys = listed_sieve_keys(&help);
    assert_eq!(keys, sweepable_keys::<Sieve>().unwrap());
    for k in [
        "mesh.delta",
        "mesh.delta_t",
        "flow.m_t",
        "vibration.statistical.alpha",
        "history.m_end",
        "solver.march.rtol",
        "solver.march.max_steps",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} not listed: {keys:?}");
    }
    // Lists and names are not numbers.
    for k in ["history.t_star", "history.alpha", "solver.preset"] {
        assert!(!keys.iter().any(|x| x == k), "{k} listed");
    }
    let equal = doc(&text("fig6_01_profiles"));
    let unequal = doc(&text("fig6_20_unequal_spacings"));
    let harmonic = doc(&text("fig6_01_profiles").replace(
        "[vibration.statistical]\nalpha = 1.0\nvt2 = 1.0\nvn2 = 1.0\nvtau2 = 1.0\n",
        "[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\n[vibration.harmonic.t]\namplitude = 0.5\n[vibration.harmonic.n]\namplitude = 0.5\n[vibration.harmonic.tau]\namplitude = 0.0\n",
    ));
    let accepted = |key: &str| {
        [&equal, &unequal, &harmonic].iter().any(|d| {
            let resolved = toml::Table::try_from(&d.scene).unwrap();
            let value = match lookup(&resolved, key) {
                Some(toml::Value::Float(v)) => *v,
                Some(toml::Value::Integer(v)) => *v as f64,
                _ => 1.0,
            };
            let spec = SweepSpec {
                axes: vec![Axis {
                    key: key.into(),
                    from: value,
                    to: value,
                    steps: 1,
                    log: false,
                }],
                complement: None,
                same: Vec::new(),
            };
            run_sweep(*d, &spec, false).is_ok()
        })
    };
    for key in &keys {
        assert!(accepted(key), "listed key `{key}` refused by sweep");
    }
    for bad in ["mesh.spacing", "history", "solver.march.rtl"] {
        assert!(!accepted(bad), "{bad} accepted");
    }
}

#[test]
fn describe_names_the_corrected_equations_the_units_and_the_sources() {
    let out = granbc(&["describe", ch6("fig6_04_history_delta").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let t = String::from_utf8_lossy(&out.stdout);
    for s in [
        "eq. (6.28)",
        "eq. (6.29), docs/errata.md",
        "eq. (6.30)",
        "eq. (6.31)",
        "eq. (6.32) corrected",
        "eq. (6.33) corrected",
        "eq. (6.34) corrected",
        "mesh plane Y = 0",
        "mass-flux law: effusion (5.20)/(6.34)",
        "order of the solution: zeroth",
        "delta_t = 1.1, delta_tau = 1.1",
        "eq. (6.35)",
        "solver: preset default",
        "time in sqrt(sigma/g): t and t* of a history",
        "mass per unit time and unit sieve area",
        "  history.m_end = 2.0 (scene)",
        "  history.alpha = not set (default)",
        "  solver.march.rtol = not set (default)",
        "  material.nu_m = 0.65 (default)",
    ] {
        assert!(t.contains(s), "`{s}` missing:\n{t}");
    }
    // On every ch6 example: a value is marked (scene) exactly when the file has the key.
    for path in ch6_examples() {
        let d = load_scene::<Sieve>(&path).unwrap();
        for v in scene_values(&d).unwrap() {
            assert_eq!(
                v.source == Source::Scene,
                lookup(&d.table, &v.key).is_some(),
                "{}: {}",
                path.display(),
                v.key
            );
        }
    }
}

/// The Brent rule of `solve::minimize`: the final bracket is at most 4·tol(x),
/// tol(x) = x_rtol·|x| + x_atol (x_rtol = 1e-6, x_atol = 1e-8 at the default preset).
fn brent_bound(x: f64) -> f64 {
    4.0 * (1e-6 * x.abs() + 1e-8)
}

/// ṁ₁ of the scene with the statistical vibration edited.
fn m_dot_with(text: &str, edit: &[(&str, f64)]) -> f64 {
    let mut d = doc(text);
    let granbc::boundary::spec::VibrationSpec::Statistical(v) = &mut d.scene.vibration else {
        panic!("statistical")
    };
    for (k, x) in edit {
        match *k {
            "alpha" => v.alpha = *x,
            "vn2" => v.vn2 = *x,
            "vt2" => v.vt2 = *x,
            _ => unreachable!(),
        }
    }
    Model::new(&d.scene).unwrap().unique_state().unwrap().m_dot
}

#[test]
fn optimize_finds_alpha_opt_and_the_optimum_normal_fraction() {
    // alpha_opt at m_t = 8: interior, within Brent's bound, and a maximum of independent solves.
    let t = text("fig6_11_optimum_alpha");
    let r = Sieve::optimize(&doc(&t).scene, "vibration.statistical.alpha").unwrap();
    assert_eq!(r.range, [0.05, 10.0]);
    assert_eq!(r.at_bound, None);
    assert!(r.bracket[0] <= r.value && r.value <= r.bracket[1]);
    assert_eq!(r.tolerance, r.bracket[1] - r.bracket[0]);
    assert!(r.tolerance <= brent_bound(r.value), "{}", r.tolerance);
    // The optimizer warm-starts each solve from the previous w_top; a cold solve at the same
    // alpha reaches the same root by another path: equal to the default preset's accuracy
    // (w_top to 1e-7, docs/performance.md; m_dot follows), not bit for bit.
    let cold = m_dot_with(&t, &[("alpha", r.value)]);
    assert!(
        (r.objective_value / cold - 1.0).abs() < 1e-7,
        "{} vs {cold}",
        r.objective_value
    );
    for f in [0.99, 1.01] {
        assert!(
            m_dot_with(&t, &[("alpha", r.value * f)]) < r.objective_value,
            "alpha x {f}"
        );
    }
    // The optimum V_n^2 at alpha = 3, m_t = 8: interior (Fig 6.17: the bed is thermalized).
    let t = text("fig6_17_optimum_normal");
    let r = Sieve::optimize(&doc(&t).scene, "vibration.statistical.vn2").unwrap();
    assert_eq!(r.range, [0.0, 3.0]);
    assert_eq!(r.at_bound, None);
    assert!(r.tolerance <= brent_bound(r.value));
    assert!(r.fixed.contains("V_t^2 = 3 - V_n^2, V_tau^2 = 0"), "{}", r.fixed);
    for dv in [-0.03, 0.03] {
        let vn2 = r.value + dv;
        assert!(m_dot_with(&t, &[("vn2", vn2), ("vt2", 3.0 - vn2)]) < r.objective_value);
    }
    // At alpha = 1, m_t = 4 purely normal vibration drains fastest: the upper bound.
    let t = text("fig6_14_normal_fraction");
    let r = Sieve::optimize(&doc(&t).scene, "vibration.statistical.vn2").unwrap();
    assert_eq!(r.at_bound.as_deref(), Some("upper"));
    assert_eq!(r.value, 3.0);
    assert!(r.objective_value > m_dot_with(&t, &[("vn2", 2.9), ("vt2", 0.1)]));

    // The binary: short keys, JSON, CSV.
    let out = granbc(&[
        "optimize",
        ch6("fig6_11_optimum_alpha").to_str().unwrap(),
        "--param",
        "vibration.alpha",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["parameter"], "vibration.statistical.alpha");
    assert!(v["at_bound"].is_null());
    for k in ["value", "objective_value", "tolerance"] {
        assert!(v[k].is_f64(), "{k}");
    }
    assert_eq!(v["bracket"].as_array().unwrap().len(), 2);
    let out = granbc(&[
        "optimize",
        ch6("fig6_14_normal_fraction").to_str().unwrap(),
        "--param",
        "vibration.vn2",
        "--format",
        "csv",
    ]);
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(csv.starts_with("parameter,value,m_dot,"), "{csv}");
    assert!(csv.lines().nth(1).unwrap().contains(",upper,"), "{csv}");
}

#[test]
fn optimize_refuses_other_keys_applications_and_vibrations_by_name() {
    let e = Sieve::optimize(&doc(&text("fig6_11_optimum_alpha")).scene, "flow.m_t").unwrap_err();
    assert!(
        matches!(e, CliError::OptimizeParameter { ref key, .. } if key == "flow.m_t"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("vibration.statistical.alpha, vibration.statistical.vn2")
    );
    assert_eq!(e.exit_code(), 2);
    // incline has no optimum: exit 2 with the message.
    let out = granbc(&[
        "optimize",
        crate::example("fig4_09_three_flows").to_str().unwrap(),
        "--param",
        "vibration.alpha",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the incline application has no optimize"));
    // A harmonic vibration cannot be optimized: the key named, exit 2, JSON failure object.
    let dir = scratch("sieve-optimize");
    let harmonic = write_scene(
        &dir,
        "harmonic.toml",
        &text("fig6_11_optimum_alpha").replace(
            "[vibration.statistical]\nalpha = 3.0\n",
            "[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\n[vibration.harmonic.t]\namplitude = 0.0\n[vibration.harmonic.n]\namplitude = 1.0\n[vibration.harmonic.tau]\namplitude = 0.0\n",
        ),
    );
    let out = granbc(&[
        "optimize",
        &harmonic,
        "--param",
        "vibration.statistical.alpha",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "vibration.harmonic");
    assert_eq!(v["error"]["exit_code"], 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sieve_scenes_name_the_key() {
    let history = text("fig6_04_history_delta");
    let cases: [(String, &str); 10] = [
        (history.replace("m_end = 2.0", "m_ned = 2.0"), "history.m_ned"),
        (
            history.replace("[history]", "[solver.march]\nrtl = 1e-6\n\n[history]"),
            "solver.march.rtl",
        ),
        (history.replace("m_end = 2.0", "m_end = 25.0"), "history.m_end"),
        (history.replace("m_end = 2.0", "m_end = 0.0"), "history.m_end"),
        (
            history.replace("[16.0, 12.0, 8.0, 4.0]", "[16.0, 30.0]"),
            "history.t_star",
        ),
        (
            history.replace("[16.0, 12.0, 8.0, 4.0]", "[16.0, 1.0]"),
            "history.t_star",
        ),
        (
            history.replace("[history]", "[solver.march]\nrtol = 0.5\n\n[history]"),
            "solver.march.rtol",
        ),
        (
            history.replace("[history]", "[solver.march]\natol = -1e-9\n\n[history]"),
            "solver.march.atol",
        ),
        (
            history.replace("[history]", "[solver.march]\nmax_steps = 0\n\n[history]"),
            "solver.march.max_steps",
        ),
        (history.replace("delta = 1.1", "delta = 1.0"), "mesh.delta"),
    ];
    for (t, key) in &cases {
        // Refused when read, or (the history against the hold-up) when run.
        let e = match parse_scene::<Sieve>(t) {
            Err(e) => e,
            Ok(d) => Sieve::run(&d.scene).unwrap_err(),
        };
        assert_eq!(e.key(), Some(*key), "{e}");
        assert_eq!(e.exit_code(), 2, "{e}");
    }
    // The history against the hold-up is checked when the history runs (and in describe), not
    // when a scene is read: a sweep of flow.m_t passes below history.m_end.
    let low = parse_scene::<Sieve>(&cases[2].0).unwrap();
    assert_eq!(
        Sieve::describe(&low.scene).unwrap_err().key(),
        Some("history.m_end")
    );
    // An unknown choice of alpha names the key it is under.
    let e = parse_scene::<Sieve>(&history.replace("t_star = [16.0, 12.0, 8.0, 4.0]", "alpha = \"best\""))
        .unwrap_err();
    assert!(e.key().is_some_and(|k| k.starts_with("history.alpha")), "{e}");
    assert!(e.to_string().contains("optimal"), "{e}");
    // The binary: exit 2 with a JSON failure object naming the key and its range.
    let dir = scratch("sieve-errors");
    let bad = write_scene(&dir, "bad.toml", &cases[2].0);
    let out = granbc(&["run", &bad, "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "history.m_end");
    assert_eq!(v["error"]["value"], 25.0);
    assert!(v["error"]["range"].as_str().unwrap().contains("flow.m_t"));
    // No quasi-steady state in the w_top range searched: exit 3, the range in the message.
    let none = write_scene(
        &dir,
        "none.toml",
        &text("fig6_01_profiles").replace("[flow]", "[solver]\nw_top_min = 1e-3\nw_top_max = 1e-2\n\n[flow]"),
    );
    let out = granbc(&["run", &none, "--format", "json"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["exit_code"], 3);
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("no quasi-steady state"),
        "{v}"
    );
    // A history whose initial state does not exist fails the same way.
    let none_history = write_scene(
        &dir,
        "none_history.toml",
        &history.replace("[flow]", "[solver]\nw_top_min = 1e-3\nw_top_max = 1e-2\n\n[flow]"),
    );
    let out = granbc(&["run", &none_history]);
    assert_eq!(out.status.code(), Some(3));
    // A history that ceases on the way is a result (exit 0), its stop in the summary.
    let ceasing = write_scene(&dir, "ceasing.toml", &ceasing_history());
    let out = granbc(&["run", &ceasing]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("ceased to exist"));
    let _ = std::fs::remove_dir_all(&dir);
}

fn ch6_examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples_dir().join("ch6"))
        .expect("examples/ch6 exists")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_ch6_example_runs_and_its_commands_parse() {
    let readme = std::fs::read_to_string(examples_dir().join("ch6/README.md")).unwrap();
    let paths = ch6_examples();
    assert!(paths.len() >= 9, "{paths:?}");
    // Every figure family of Chapter 6 has a scene in the README's table.
    for fig in [
        "6.1–6.3",
        "6.4–6.6",
        "6.7–6.10",
        "6.11, 6.12",
        "6.13",
        "6.14–6.16",
        "6.17",
        "6.20–6.22",
    ] {
        assert!(readme.contains(fig), "README lacks Figs {fig}");
    }
    for path in &paths {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            readme.contains(&format!("`{name}`")),
            "README does not list {name}"
        );
        let t = std::fs::read_to_string(path).unwrap();
        // Every command in the header comment parses and names this scene.
        let commands: Vec<&str> = t
            .lines()
            .filter_map(|l| l.trim_start_matches('#').trim_start().strip_prefix("granbc "))
            .collect();
        assert!(!commands.is_empty(), "{name}: no command in its header");
        for c in &commands {
            assert!(c.contains(&format!("examples/ch6/{name}")), "{name}: {c}");
            let args = std::iter::once("granbc").chain(c.split_whitespace());
            if let Err(e) = Cli::try_parse_from(args) {
                panic!("{name}: `granbc {c}` does not parse: {e}");
            }
        }
        let d = load_scene::<Sieve>(path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(Sieve::describe(&d.scene).unwrap().contains("solver: preset"));
        match run_scene(&d.scene).unwrap_or_else(|e| panic!("{name}: {e}")) {
            RunReport::State(r) => {
                assert!(!r.solutions.is_empty(), "{name}");
                for s in &r.solutions {
                    assert!(s.scalars.values().iter().all(|v| v.is_finite()), "{name}");
                    assert!(s.scalars.m_dot > 0.0, "{name}");
                    assert!(
                        s.scalars.hydrostatic_residual <= r.settings.check_tolerance,
                        "{name}"
                    );
                }
            }
            RunReport::History(h) => {
                assert_eq!(h.stop, granbc_cli::sieve::StopReport::Reached, "{name}");
                assert!(h.t_star.iter().all(|t| t.t.is_some()), "{name}");
                assert!(h.points.windows(2).all(|w| w[1].m_t < w[0].m_t), "{name}");
                if h.alpha == "optimal" {
                    // alpha_opt falls as the bed drains (the text on Fig 6.12).
                    let a: Vec<f64> = h.points.iter().map(|p| p.alpha.unwrap()).collect();
                    assert!(a.windows(2).all(|w| w[1] < w[0]), "{name}: {a:?}");
                }
            }
        }
    }
}

#[test]
fn the_optimize_help_has_examples_and_the_keys() {
    use clap::CommandFactory;
    let help = Cli::command()
        .find_subcommand_mut("optimize")
        .unwrap()
        .render_help()
        .to_string();
    let examples: Vec<&str> = help
        .lines()
        .filter_map(|l| l.strip_prefix("  granbc optimize "))
        .collect();
    assert!(examples.len() >= 2, "{help}");
    for e in examples {
        let file = e.split_whitespace().find(|w| w.starts_with("examples/")).unwrap();
        assert!(
            examples_dir()
                .join(file.trim_start_matches("examples/"))
                .is_file(),
            "{file}"
        );
    }
    assert!(help.contains("Keys `sieve` scenes can optimize (--param): vibration.statistical.alpha, vibration.statistical.vn2"), "{help}");
    assert!(!help.contains("Keys `incline` scenes can optimize"), "{help}");
}

#[test]
fn a_first_order_run_says_which_order_it_used_and_how_large_the_correction_is() {
    let t = format!("{}\n[solver]\norder = \"first\"\n", text("fig6_01_profiles"));
    let scene = doc(&t).scene;
    let RunReport::State(r) = run_scene(&scene).unwrap() else {
        panic!("a state scene")
    };
    let c = r.solutions[0]
        .first_order
        .as_ref()
        .expect("first-order corrections");
    // The library's corrections of the same state.
    let model = Model::new(&scene).unwrap();
    let s = model.unique_state().unwrap();
    let lib = model.first_order(&s, 1e-10, 50).unwrap();
    assert_eq!(c.m_dot, lib.m_dot);
    assert_eq!(c.m_dot_zeroth, s.m_dot);
    assert!(c.correction > 0.0 && c.depth < s.base.depth, "{c:?}");
    let summary = RunReport::State(r.clone()).summary();
    assert!(
        summary.contains("first-order corrections of section 6.4"),
        "{summary}"
    );
    assert!(summary.contains("correction +"), "{summary}");
    // The zeroth order (the default) has no first_order member in the JSON.
    let zeroth = doc(&text("fig6_01_profiles")).scene;
    let RunReport::State(z) = run_scene(&zeroth).unwrap() else {
        panic!("a state scene")
    };
    assert!(z.solutions[0].first_order.is_none());
    // An unknown order is refused by the scene format, naming the key.
    let bad = format!("{}\n[solver]\norder = \"second\"\n", text("fig6_01_profiles"));
    let e = parse_scene::<Sieve>(&bad).unwrap_err();
    assert!(e.to_string().contains("order"), "{e}");
}

#[test]
fn a_corrected_history_says_so_and_carries_each_correction() {
    // solver.order = "first" on a history: the corrected rates, per point the zeroth-order
    // rate, the correction and L, in the JSON, the CSV and the summary.
    let t = text("fig6_04_history_delta")
        .replace("delta = 1.1", "delta = 1.2")
        .replace("m_t = 20.0", "m_t = 8.0")
        .replace("m_end = 2.0", "m_end = 4.0")
        .replace("t_star = [16.0, 12.0, 8.0, 4.0]", "t_star = [6.0]")
        + "\n[solver]\norder = \"first\"\n";
    let d = doc(&t);
    let report = run_scene(&d.scene).unwrap();
    let json = granbc_cli::report::to_json(&report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["order"], "first");
    let lib = Model::new(&d.scene)
        .unwrap()
        .drain(4.0, &[6.0], &d.scene.march_config())
        .unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), lib.points.len());
    for (p, q) in points.iter().zip(&lib.points) {
        let c = q.first_order.unwrap();
        // serde_json's float parsing may differ from the value in the last bit.
        let same = |k: &str, x: f64| (p[k].as_f64().unwrap() / x - 1.0).abs() < 1e-15;
        assert!(
            same("m_dot", q.m_dot) && same("m_dot_zeroth", c.m_dot_zeroth),
            "{p}"
        );
        assert!(
            same("correction", c.correction) && same("corrected_height", c.height),
            "{p}"
        );
        assert!(c.correction > 0.0);
    }
    let RunReport::History(h) = &report else {
        panic!("a history")
    };
    let csv = h.history_csv();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",m_dot_zeroth,correction,corrected_height"),
        "{csv}"
    );
    let summary = report.summary();
    assert!(summary.contains("first-order corrected rates"), "{summary}");
    assert!(
        summary.contains("first-order correction of m_dot: +"),
        "{summary}"
    );
}
