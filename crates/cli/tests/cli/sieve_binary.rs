//! The `sieve-binary` application (Chapter 7): quasi-steady states (scalars, profiles,
//! velocities where a species passes) and sieving histories (t* by species, the overtaking of
//! Fig 7.33) through `run`, sweeps with a point without a state, typed errors naming the keys
//! with their exit codes, `describe`, and every scene in `examples/ch7/`.

use crate::{examples_dir, scratch};
use clap::Parser;
use granbc_cli::app::{Application, Report, with_application};
use granbc_cli::cli::{Cli, SWEEPABLE_KEYS_HEADING};
use granbc_cli::report::Format;
use granbc_cli::scene_io::{SceneDoc, Source, load_scene, lookup, parse_scene, scene_values, sweepable_keys};
use granbc_cli::sieve_binary::{
    PROFILE_POINTS, RunReport, SCALAR_COLUMNS, STATE_LABEL, SieveBinary, StopReport, profiles_at, run_scene,
};
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};
use sieve_binary::Model;
use std::path::PathBuf;
use std::process::Command;

fn ch7(stem: &str) -> PathBuf {
    examples_dir().join("ch7").join(format!("{stem}.toml"))
}

fn text(stem: &str) -> String {
    std::fs::read_to_string(ch7(stem)).unwrap()
}

fn doc(text: &str) -> SceneDoc<SieveBinary> {
    parse_scene::<SieveBinary>(text).unwrap_or_else(|e| panic!("{e}\n{text}"))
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

fn json(report: &RunReport) -> serde_json::Value {
    serde_json::from_str(&granbc_cli::report::to_json(report).unwrap()).unwrap()
}

fn sweep(d: &SceneDoc<SieveBinary>, key: &str, from: f64, to: f64, steps: usize) -> serde_json::Value {
    let spec = SweepSpec {
        axes: vec![Axis {
            key: key.into(),
            from,
            to,
            steps,
            log: false,
        }],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(d, &spec, false).unwrap();
    serde_json::from_str(&table.json().unwrap()).unwrap()
}

#[test]
fn the_application_is_dispatched_by_name_and_refuses_other_scenes() {
    struct Probe;
    impl granbc_cli::app::AppVisitor for Probe {
        type Output = &'static str;
        fn visit<A: Application>(self) -> &'static str {
            A::NAME
        }
    }
    assert_eq!(with_application("sieve-binary", Probe).unwrap(), "sieve-binary");
    assert!(granbc_cli::app::APPLICATIONS.contains(&"sieve-binary"));
    // A monosized sieve scene is not a binary one: the application key is named.
    let mono = std::fs::read_to_string(examples_dir().join("ch6/fig6_01_profiles.toml")).unwrap();
    let e = parse_scene::<SieveBinary>(&mono).unwrap_err();
    assert_eq!(e.key(), Some("application"), "{e}");
    assert!(e.to_string().contains("not `sieve-binary`"), "{e}");
}

#[test]
fn a_state_where_a_passes_has_the_library_state_profiles_and_velocities() {
    // Fig 7.26's sieve at m_tA = m_tB = 3: only A passes.
    let d = doc(&text("fig7_23_holdup_b"));
    let RunReport::State(r) = run_scene(&d.scene).unwrap() else {
        panic!("a scene without [history] runs the state");
    };
    let model = Model::new(&d.scene).unwrap();
    let state = model.solve().unwrap();
    assert_eq!((r.passes.a, r.passes.b), (true, false));
    assert_eq!(r.solutions.len(), 1);
    let sol = &r.solutions[0];
    assert_eq!(sol.label, STATE_LABEL);
    let s = &sol.scalars;
    // The command computes nothing of its own: the library's state, bit for bit.
    assert_eq!([s.m_dot_a, s.m_dot_b], state.m_dot);
    assert_eq!([s.w_top, s.ln_ratio_top], state.top);
    assert_eq!(s.segregation, state.segregation);
    assert_eq!(s.lambda, state.base.lambda);
    assert_eq!((s.m_ta, s.m_tb), (3.0, 3.0));
    assert!(s.m_dot_a > 0.0 && s.m_dot_b == 0.0, "{s:?}");
    for (name, v) in SCALAR_COLUMNS.iter().zip(s.values()) {
        assert!(v.is_finite(), "{name} = {v}");
    }
    // Profiles: 101 heights from the mesh to the free surface, read from the dense output.
    let p = &sol.profiles;
    assert_eq!(p.y.len(), PROFILE_POINTS);
    for col in [&p.nu_a, &p.nu_b, &p.nu, &p.w, &p.q] {
        assert_eq!(col.len(), PROFILE_POINTS);
    }
    assert_eq!((p.y[0], *p.y.last().unwrap()), (0.0, s.depth));
    assert!((p.nu_a[0] / s.nu_a_base - 1.0).abs() < 1e-12);
    assert!((p.nu_b[0] / s.nu_b_base - 1.0).abs() < 1e-12);
    assert!((p.w[0] / s.w_base - 1.0).abs() < 1e-12);
    assert!((p.nu.last().unwrap() / d.scene.flow.nu_top - 1.0).abs() < 1e-9);
    assert!(p.y.windows(2).all(|w| w[1] > w[0]));
    // At the heights of the library's stored points the resampling is the library's profile.
    let lib = model.profiles(&state).unwrap();
    let ys: Vec<f64> = lib.iter().map(|q| q.y).collect();
    let at = profiles_at(&model, &state, &ys).unwrap();
    assert_eq!(at.y.len(), lib.len());
    for (k, q) in lib.iter().enumerate() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs() + 1e-300;
        assert!(
            close(at.nu_a[k], q.nu_a) && close(at.nu_b[k], q.nu_b) && close(at.w[k], q.w),
            "Y = {}: {} {} {} vs {q:?}",
            q.y,
            at.nu_a[k],
            at.nu_b[k],
            at.w[k]
        );
    }
    // The hold-up of A is the integral of nu_A (trapezoid on 101 points: a few per mille).
    let m_a: f64 =
        p.y.windows(2)
            .zip(p.nu_a.windows(2))
            .map(|(y, n)| 0.5 * (y[1] - y[0]) * (n[0] + n[1]))
            .sum();
    assert!((m_a / 3.0 - 1.0).abs() < 1e-2, "{m_a}");
    // Velocities on the same heights (those below every perturbed free surface): at the mesh
    // nu_A u_A = -m_dot_A, what leaves through the holes.
    let v = sol.velocities.as_ref().expect("A passes: velocities");
    assert!(sol.velocities_note.is_none());
    assert!(
        v.y.len() >= PROFILE_POINTS - 2 && v.y.len() <= PROFILE_POINTS,
        "{}",
        v.y.len()
    );
    assert_eq!(v.y[..], p.y[..v.y.len()]);
    assert_eq!((v.u_a.len(), v.u_b.len()), (v.y.len(), v.y.len()));
    assert!(
        (p.nu_a[0] * v.u_a[0] + s.m_dot_a).abs() <= 1e-8 * s.m_dot_a,
        "{} vs {}",
        p.nu_a[0] * v.u_a[0],
        s.m_dot_a
    );
    assert!(
        v.step[0] > 0.0 && v.step[1] == 0.0,
        "B's rate is 0: no difference in m_tB"
    );
    assert!(v.derivative_error < 1e-5);
    // The JSON layout.
    let j = json(&RunReport::State(r.clone()));
    assert_eq!(j["kind"], "state");
    assert_eq!(j["passes"]["a"], true);
    assert_eq!(j["passes"]["b"], false);
    let sj = &j["solutions"][0];
    assert_eq!(sj["label"], "state");
    for c in SCALAR_COLUMNS {
        assert!(sj["scalars"][c].is_f64(), "{c}");
    }
    for k in ["Y", "nu_a", "nu_b", "nu", "w", "q"] {
        assert_eq!(sj["profiles"][k].as_array().unwrap().len(), 101, "{k}");
    }
    for k in ["Y", "u_a", "u_b"] {
        assert_eq!(sj["velocities"][k].as_array().unwrap().len(), v.y.len(), "{k}");
    }
    assert!(sj.get("velocities_note").is_none());
    assert_eq!(j["settings"]["method"], "dop853");
    assert_eq!(j["settings"]["scan_method"], "dormand_prince");
    assert_eq!(j["settings"]["rtol"], 1e-9);
    let echoed: sieve_binary::Scene = serde_json::from_value(j["scene"].clone()).unwrap();
    assert_eq!(echoed, d.scene);
    assert!(j["scene"].get("history").is_none());
}

#[test]
fn an_impenetrable_mesh_omits_the_velocities_and_says_why_and_writes_its_files() {
    // Fig 7.2: neither species passes (Delta_A = 0.72, Delta_B = 0.626); through the binary.
    let out = granbc(&[
        "run",
        ch7("fig7_02_segregation_size").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["kind"], "state");
    assert_eq!(
        (j["passes"]["a"].clone(), j["passes"]["b"].clone()),
        (false.into(), false.into())
    );
    let s = &j["solutions"][0];
    assert!(s.get("velocities").is_none(), "{}", s["velocities"]);
    assert!(
        s["velocities_note"]
            .as_str()
            .unwrap()
            .contains("neither species passes"),
        "{}",
        s["velocities_note"]
    );
    assert_eq!(s["scalars"]["m_dot_a"], 0.0);
    assert_eq!(s["scalars"]["m_dot_b"], 0.0);
    // The smaller particles gather at the vibrating base (the text on Fig 7.2).
    assert!(s["scalars"]["nu_a_base"].as_f64().unwrap() > s["scalars"]["nu_b_base"].as_f64().unwrap());
    let d = s["scalars"]["segregation"].as_f64().unwrap();
    assert!(d > 0.0 && d < 1.0, "{d}");
    // The files: no velocities.csv or u.svg without velocities.
    let dir = scratch("binary-files");
    let report = run_scene(&doc(&text("fig7_02_segregation_size")).scene).unwrap();
    let mut names: Vec<String> = report
        .write(&dir, Format::Csv, true)
        .unwrap()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["nu.svg", "profile.csv", "scalars.csv", "w.svg"]);
    let profile = std::fs::read_to_string(dir.join("profile.csv")).unwrap();
    assert_eq!(profile.lines().next().unwrap(), "Y,nu_a,nu_b,nu,w,q");
    assert_eq!(profile.lines().count(), 1 + PROFILE_POINTS);
    let scalars = std::fs::read_to_string(dir.join("scalars.csv")).unwrap();
    assert_eq!(
        scalars.lines().next().unwrap(),
        format!("label,{}", SCALAR_COLUMNS.join(","))
    );
    assert!(
        scalars.lines().nth(1).unwrap().starts_with("state,1.5,1.5,0,0,"),
        "{scalars}"
    );
    // nu.svg draws nu_A, nu_B and nu.
    let svg = std::fs::read_to_string(dir.join("nu.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 3, "{svg}");
    assert!(
        report
            .summary()
            .contains("species A cannot pass, species B cannot pass")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Fig 7.8's sieve (alpha = 1) drained from m_tA = 3 for t = 500 only: m_tA = 2.5 and 2 are
/// reached (t* = 208, 425), 1.5 is not (661).
fn short_history() -> String {
    text("fig7_06_sieving_history")
        .replace("alpha = 1.5", "alpha = 1.0")
        .replace("m_end_a = 0.1", "t_end = 500.0")
        .replace(
            "t_star_a = [2.5, 2.0, 1.5, 1.0, 0.5]",
            "t_star_a = [2.5, 2.0, 1.5]",
        )
}

#[test]
fn a_history_reports_t_star_by_species_null_where_not_reached() {
    let d = doc(&short_history());
    let report = run_scene(&d.scene).unwrap();
    let j = json(&report);
    assert_eq!(j["kind"], "history");
    assert_eq!(j["end"]["key"], "history.t_end");
    assert_eq!(j["end"]["value"], 500.0);
    let points = j["points"].as_array().unwrap();
    assert!(points.len() >= 3, "{}", points.len());
    let col = |k: &str| -> Vec<f64> {
        j["history"][k]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for k in ["t", "m_ta", "m_tb", "m_dot_a", "m_dot_b"] {
        let c = col(k);
        assert_eq!(c.len(), points.len(), "{k}");
        for (p, x) in points.iter().zip(&c) {
            assert_eq!(p[k].as_f64().unwrap(), *x, "{k}");
        }
    }
    for p in points {
        for k in [
            "w_top",
            "ln_ratio_top",
            "segregation",
            "depth",
            "nu_a_base",
            "nu_b_base",
            "w_base",
        ] {
            assert!(p[k].as_f64().unwrap().is_finite(), "{k}");
        }
    }
    let (t, m_a, m_b, md_b) = (col("t"), col("m_ta"), col("m_tb"), col("m_dot_b"));
    assert_eq!((t[0], m_a[0]), (0.0, 3.0));
    assert!(t.windows(2).all(|w| w[1] > w[0]));
    assert!(m_a.windows(2).all(|w| w[1] < w[0]));
    // B cannot pass: its hold-up stays and its rate is 0.
    assert!(m_b.iter().all(|m| *m == 3.0) && md_b.iter().all(|m| *m == 0.0));
    assert_eq!(*t.last().unwrap(), 500.0);
    // t*: species and level in order; 1.5 not reached (null); no entry for a time end.
    let ts = j["t_star"].as_array().unwrap();
    assert_eq!(ts.len(), 3);
    for (x, m) in ts.iter().zip([2.5, 2.0, 1.5]) {
        assert_eq!(x["species"], "A");
        assert_eq!(x["m_t"], m);
    }
    let t1 = ts[0]["t"].as_f64().unwrap();
    let t2 = ts[1]["t"].as_f64().unwrap();
    assert!(0.0 < t1 && t1 < t2 && t2 < 500.0, "{t1} {t2}");
    assert!(ts[2]["t"].is_null(), "{}", ts[2]);
    // Only A passes: no overtaking (null, not absent).
    assert!(j.get("overtaking").is_some_and(serde_json::Value::is_null));
    assert_eq!(j["stop"]["kind"], "reached");
    for k in ["solves", "steps", "rejected"] {
        assert!(j["cost"][k].is_u64(), "{k}");
    }
    // The library's history, bit for bit.
    let lib = Model::new(&d.scene).unwrap().drain_scene().unwrap();
    assert_eq!(lib.t_star_a[0].1, Some(t1));
    assert_eq!(lib.points.len(), points.len());
    assert_eq!(j["cost"]["solves"].as_u64().unwrap() as usize, lib.solves);
    assert_eq!(j["settings"]["march"]["rtol"], 1e-6);
    // CSV: the unreached time is an empty cell with reached = false; the files and plots.
    let RunReport::History(h) = &report else {
        panic!("a history")
    };
    assert_eq!(h.stop, StopReport::Reached);
    let csv = h.t_star_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "species,m_t,t,reached");
    assert!(lines[1].starts_with("A,2.5,") && lines[1].ends_with(",true"));
    assert_eq!(lines[3], "A,1.5,,false");
    let stdout = report.csv();
    assert!(stdout.starts_with(&granbc_cli::sieve_binary::HISTORY_COLUMNS.join(",")));
    assert!(stdout.contains("\n\n# t_star"), "{stdout}");
    assert!(!stdout.contains("# overtaking"));
    let dir = scratch("binary-history");
    let mut names: Vec<String> = report
        .write(&dir, Format::Csv, true)
        .unwrap()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "history.csv",
            "m_dot.svg",
            "m_t.svg",
            "segregation.svg",
            "t_star.csv"
        ]
    );
    let summary = report.summary();
    assert!(summary.contains("not reached"), "{summary}");
    assert!(
        summary.contains("overtaking: none (only one species passes)"),
        "{summary}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn when_both_pass_the_history_locates_the_overtaking_of_fig_7_33() {
    let d = doc(&text("fig7_33_both_pass"));
    let report = run_scene(&d.scene).unwrap();
    let j = json(&report);
    assert_eq!(j["passes"]["a"], true);
    assert_eq!(j["passes"]["b"], true);
    let o = &j["overtaking"];
    let passed_a = o["passed_a"].as_f64().unwrap();
    let passed_b = o["passed_b"].as_f64().unwrap();
    // The text: after about two thirds of A but only one third of B have passed.
    assert!((0.6..0.75).contains(&passed_a), "A passed: {passed_a}");
    assert!((0.28..0.4).contains(&passed_b), "B passed: {passed_b}");
    let (m_ta, m_tb) = (o["m_ta"].as_f64().unwrap(), o["m_tb"].as_f64().unwrap());
    assert!((passed_a - (1.0 - m_ta / 3.0)).abs() < 1e-12);
    assert!((passed_b - (1.0 - m_tb / 3.0)).abs() < 1e-12);
    assert!(o["m_dot"].as_f64().unwrap() > 0.0);
    // Before the overtaking m_dot_A > m_dot_B, after it m_dot_B >= m_dot_A.
    let t_o = o["t"].as_f64().unwrap();
    for p in j["points"].as_array().unwrap() {
        let (a, b) = (p["m_dot_a"].as_f64().unwrap(), p["m_dot_b"].as_f64().unwrap());
        if p["t"].as_f64().unwrap() < t_o {
            assert!(a > b, "{p}");
        } else {
            assert!(b >= a, "{p}");
        }
    }
    // t*: A at 2 and 1, B at 2, then the end m_tA = 0.1 at the last point.
    let ts = j["t_star"].as_array().unwrap();
    let species: Vec<&str> = ts.iter().map(|x| x["species"].as_str().unwrap()).collect();
    assert_eq!(species, ["A", "A", "B", "A"]);
    let levels: Vec<f64> = ts.iter().map(|x| x["m_t"].as_f64().unwrap()).collect();
    assert_eq!(levels, [2.0, 1.0, 2.0, 0.1]);
    assert!(
        ts.iter().all(|x| x["t"].as_f64().is_some_and(|t| t > 0.0)),
        "{ts:?}"
    );
    let last = j["points"].as_array().unwrap().last().unwrap();
    assert_eq!(ts[3]["t"], last["t"]);
    assert!((last["m_ta"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(j["stop"]["kind"], "reached");
    // The overtaking as a table, on stdout and in a file.
    let RunReport::History(h) = &report else {
        panic!("a history")
    };
    let csv = h.overtaking_csv().unwrap();
    assert!(csv.starts_with("t,m_ta,m_tb,passed_a,passed_b,m_dot\n"), "{csv}");
    assert!(report.csv().contains("\n# overtaking"));
    let names: Vec<String> = report
        .files(Format::Csv, false)
        .unwrap()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert_eq!(names, ["history.csv", "t_star.csv", "overtaking.csv"]);
    let summary = report.summary();
    assert!(summary.contains("m_dot_B overtakes m_dot_A at t = "), "{summary}");
    assert!(summary.contains("both drain"), "{summary}");
}

#[test]
fn sweeps_tabulate_states_and_a_point_without_one_is_a_row_with_its_reason() {
    // The spacing of Fig 7.8's sieve: A passes only above Delta_A = 1, faster as it widens.
    let d = doc(&text("fig7_23_holdup_b"));
    let v = sweep(&d, "mesh.delta_a", 0.95, 1.15, 5);
    let m_dot: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let sols = p["solutions"].as_array().unwrap();
            assert_eq!(sols.len(), 1, "{p}");
            assert_eq!(sols[0]["label"], "state");
            assert_eq!(sols[0]["scalars"]["m_dot_b"], 0.0, "B never passes here");
            sols[0]["scalars"]["m_dot_a"].as_f64().unwrap()
        })
        .collect();
    assert_eq!(m_dot[..2], [0.0, 0.0], "Delta_A = 0.95, 1: A cannot pass");
    assert!(
        0.0 < m_dot[2] && m_dot[2] < m_dot[3] && m_dot[3] < m_dot[4],
        "{m_dot:?}"
    );
    // The point Delta_A = 1.1 is the run of the scene itself: equal in the release build, and
    // to an ulp in the test profile (the two call paths round one operation differently there;
    // noted on issue 11, not yet traced).
    let RunReport::State(r) = run_scene(&d.scene).unwrap() else {
        panic!()
    };
    let run = r.solutions[0].scalars.m_dot_a;
    assert!(
        (m_dot[3] - run).abs() <= 2.0 * f64::EPSILON * run,
        "{} vs {run}",
        m_dot[3]
    );
    // Strong vibration of Fig 7.2's bed: no column meets the energy balance at alpha = 3.
    let d = doc(&text("fig7_02_segregation_size"));
    let v = sweep(&d, "vibration.statistical.alpha", 1.0, 3.0, 3);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    assert_eq!(pts[0]["solutions"].as_array().unwrap().len(), 1);
    assert!(pts[0]["error"].is_null());
    let last = &pts[2];
    assert!(last["solutions"].as_array().unwrap().is_empty(), "{last}");
    assert!(
        last["error"].as_str().unwrap().contains("no quasi-steady state"),
        "{last}"
    );
    // The same sweep as CSV: the row carries the reason in the error column.
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "vibration.alpha".into(),
            from: 3.0,
            to: 3.0,
            steps: 1,
            log: false,
        }],
        complement: None,
        same: Vec::new(),
    };
    let table = run_sweep(&d, &spec, false).unwrap();
    let csv = table.csv();
    assert!(
        csv.starts_with(&format!(
            "vibration.statistical.alpha,label,{},error",
            SCALAR_COLUMNS.join(",")
        )),
        "{csv}"
    );
    assert!(
        csv.lines().nth(1).unwrap().contains("no quasi-steady state"),
        "{csv}"
    );
    assert!(table.failure_summary().is_some(), "no point has a state");
}

/// The keys listed after the binary application's heading in a help text.
fn listed_binary_keys(help: &str) -> Vec<String> {
    let start = help
        .find(&format!("{SWEEPABLE_KEYS_HEADING} of `sieve-binary`"))
        .unwrap_or_else(|| panic!("no sieve-binary key list in\n{help}"));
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
fn the_help_lists_the_binary_keys_and_every_one_is_accepted_by_sweep() {
    use clap::CommandFactory;
    let help = Cli::command()
        .find_subcommand_mut("sweep")
        .unwrap()
        .render_help()
        .to_string();
    let keys = listed_binary_keys(&help);
    assert_eq!(keys, sweepable_keys::<SieveBinary>().unwrap());
    for k in [
        "mesh.delta_a",
        "mesh.delta_b",
        "flow.m_ta",
        "flow.m_tb",
        "material.r",
        "material.e_bb",
        "material.e_ab",
        "vibration.statistical.alpha",
        "vibration.statistical.vn2",
        "history.m_end_a",
        "history.t_end",
        "solver.march.rtol",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} not listed: {keys:?}");
    }
    for k in ["history.t_star_a", "history.t_star_b", "solver.preset"] {
        assert!(!keys.iter().any(|x| x == k), "{k} listed");
    }
    // A one-point sweep of each key (at the scene's value, 1 where it has none) is accepted in
    // one of: the Delta_A scene, the same mesh as Delta_B, the same with a harmonic vibration.
    let base = text("fig7_02_segregation_size");
    let by_b = base.replace("delta_a = 0.72", &format!("delta_b = {}", 0.72 / 1.15));
    let harmonic = base.replace(
        "[vibration.statistical]\nalpha = 1.0\n",
        "[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\n[vibration.harmonic.t]\namplitude = 0.5\n[vibration.harmonic.n]\namplitude = 0.5\n[vibration.harmonic.tau]\namplitude = 0.0\n",
    );
    let docs = [doc(&base), doc(&by_b), doc(&harmonic)];
    let accepted = |key: &str| {
        docs.iter().any(|d| {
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
            run_sweep(d, &spec, false).is_ok()
        })
    };
    for key in &keys {
        assert!(accepted(key), "listed key `{key}` refused by sweep");
    }
    for bad in ["mesh.delta", "flow.m_t", "history", "solver.march.rtl"] {
        assert!(!accepted(bad), "{bad} accepted");
    }
}

#[test]
fn bad_binary_scenes_name_the_keys() {
    let state = text("fig7_02_segregation_size");
    let history = text("fig7_06_sieving_history");
    let cases: [(String, &str); 9] = [
        // One mesh: delta_B = delta_A/r (7.45), and the two disagree.
        (
            state.replace("delta_a = 0.72", "delta_a = 0.72\ndelta_b = 0.9"),
            "mesh.delta_a, mesh.delta_b, material.r",
        ),
        (
            state.replace("delta_a = 0.72\n", ""),
            "mesh.delta_a, mesh.delta_b",
        ),
        // A history has exactly one end.
        (
            history.replace("m_end_a = 0.1", "m_end_a = 0.1\nt_end = 100.0"),
            "history.m_end_a, history.m_end_b, history.t_end",
        ),
        (state.replace("r = 1.15", "r = 20.0"), "material.r"),
        (state.replace("e_bb = 0.95", "e_bb = 1.5"), "material.e_bb"),
        (state.replace("m_tb = 1.5", "m_tb = 0.0"), "flow.m_tb"),
        (state.replace("m_tb = 1.5", "m_tc = 1.5"), "flow.m_tc"),
        // Refused when the history runs: an end above the hold-up, B's end on a sieve B
        // cannot pass.
        (
            history.replace("m_end_a = 0.1", "m_end_a = 4.0"),
            "history.m_end_a",
        ),
        (
            history
                .replace("m_end_a = 0.1", "m_end_b = 1.0")
                .replace("t_star_a = [2.5, 2.0, 1.5, 1.0, 0.5]", ""),
            "history.m_end_b",
        ),
    ];
    for (t, key) in &cases {
        let e = match parse_scene::<SieveBinary>(t) {
            Err(e) => e,
            Ok(d) => SieveBinary::run(&d.scene).unwrap_err(),
        };
        assert_eq!(e.key(), Some(*key), "{e}");
        assert_eq!(e.exit_code(), 2, "{e}");
    }
    // The contradiction through the binary: exit 2, a JSON failure naming the keys.
    let dir = scratch("binary-errors");
    let bad = write_scene(&dir, "bad.toml", &cases[0].0);
    let out = granbc(&["run", &bad, "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["key"], "mesh.delta_a, mesh.delta_b, material.r");
    assert!(v["error"]["message"].as_str().unwrap().contains("(7.45)"), "{v}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("mesh.delta_a, mesh.delta_b"), "{stderr}");
    // A history on a mesh neither species passes names the mesh keys.
    let none_pass = write_scene(
        &dir,
        "none_pass.toml",
        &history.replace("delta_a = 1.1", "delta_a = 0.9"),
    );
    let out = granbc(&["run", &none_pass]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("mesh.delta_a, material.r"));
    // No quasi-steady state (alpha = 3 on Fig 7.2's bed): exit 3 with the reason.
    let strong = write_scene(&dir, "strong.toml", &state.replace("alpha = 1.0", "alpha = 3.0"));
    let out = granbc(&["run", &strong, "--format", "json"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("no quasi-steady state"),
        "{v}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn describe_lists_which_species_pass_the_equations_and_the_sources() {
    let describe = |stem: &str| {
        let out = granbc(&["describe", ch7(stem).to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{stem}");
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let t = describe("fig7_02_segregation_size");
    for s in [
        "species A cannot pass, species B cannot pass: an impenetrable mesh",
        "Delta_A = S/sigma_A = 0.72 (mesh.delta_a), Delta_B = Delta_A/r = 0.626087",
        "e_AB = 0.95 (default: (e_AA + e_BB)/2)",
        "e_Bw = 0.95 (default: e_BB)",
        "eq. (7.2)",
        "eq. (7.28)",
        "eq. (7.34) corrected",
        "eq. (7.41) corrected",
        "eq. (7.46) corrected",
        "velocities u_A, u_B (7.25)-(7.26): zero at an impenetrable mesh",
        "binary sieve (Chapter 7)",
        "solver: preset default",
        "run: the quasi-steady state at m_tA = 1.5, m_tB = 1.5",
        "time in sqrt(sigma_A/g)",
        "  material.e_ab = not set (default)",
        "  mesh.delta_a = 0.72 (scene)",
        "  flow.nu_top = 0.000001 (default)",
    ] {
        assert!(t.contains(s), "`{s}` missing:\n{t}");
    }
    let t = describe("fig7_06_sieving_history");
    assert!(t.contains("species A passes, species B cannot pass"), "{t}");
    assert!(t.contains("to history.m_end_a = 0.1"), "{t}");
    assert!(t.contains("a species that cannot pass keeps its hold-up"), "{t}");
    let t = describe("fig7_33_both_pass");
    assert!(
        t.contains("species A passes, species B passes: both drain"),
        "{t}"
    );
    assert!(t.contains("the moment m_dot_B overtakes m_dot_A located"), "{t}");
    // The mesh given as Delta_B: Delta_A = r Delta_B.
    let by_b = doc(&text("fig7_33_both_pass").replace("delta_a = 1.07", "delta_b = 1.05"));
    let t = SieveBinary::describe(&by_b.scene).unwrap();
    assert!(t.contains("Delta_A = S/sigma_A = 1.071"), "{t}");
    assert!(t.contains("(mesh.delta_b)"), "{t}");
}

fn ch7_examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples_dir().join("ch7"))
        .expect("examples/ch7 exists")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_ch7_example_parses_validates_describes_and_its_commands_parse() {
    let readme = std::fs::read_to_string(examples_dir().join("ch7/README.md")).unwrap();
    let paths = ch7_examples();
    assert!(paths.len() >= 5, "{paths:?}");
    for fig in ["7.2, 7.5", "7.3, 7.4", "7.6–7.12", "7.23–7.27", "7.33"] {
        assert!(readme.contains(fig), "README lacks Figs {fig}");
    }
    for path in &paths {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            readme.contains(&format!("`{name}`")),
            "README does not list {name}"
        );
        let t = std::fs::read_to_string(path).unwrap();
        assert!(t.starts_with("# Fig"), "{name}: no figure family in its header");
        let commands: Vec<&str> = t
            .lines()
            .filter_map(|l| l.trim_start_matches('#').trim_start().strip_prefix("granbc "))
            .collect();
        assert!(!commands.is_empty(), "{name}: no command in its header");
        for c in &commands {
            assert!(c.contains(&format!("examples/ch7/{name}")), "{name}: {c}");
            let args = std::iter::once("granbc").chain(c.split_whitespace());
            if let Err(e) = Cli::try_parse_from(args) {
                panic!("{name}: `granbc {c}` does not parse: {e}");
            }
        }
        let d = load_scene::<SieveBinary>(path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            SieveBinary::describe(&d.scene)
                .unwrap()
                .contains("solver: preset")
        );
        // A value is marked (scene) exactly when the file has the key.
        for v in scene_values(&d).unwrap() {
            assert_eq!(
                v.source == Source::Scene,
                lookup(&d.table, &v.key).is_some(),
                "{name}: {}",
                v.key
            );
        }
        // The states solve here (the histories are run by the tests above: fig7_33 whole,
        // fig7_06 for t = 500).
        if d.scene.history.is_none() {
            let RunReport::State(r) = run_scene(&d.scene).unwrap_or_else(|e| panic!("{name}: {e}")) else {
                panic!("{name}: a state")
            };
            let s = &r.solutions[0].scalars;
            assert!(s.values().iter().all(|v| v.is_finite()), "{name}");
            assert!((0.0..=1.0).contains(&s.segregation), "{name}");
        }
    }
}
