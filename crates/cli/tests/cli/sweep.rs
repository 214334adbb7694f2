//! Sweeps: parallel points give byte-identical tables to a serial (one-thread) run, and a
//! sweep point equals the run of the same scene.

use crate::example;
use granbc_cli::incline::{Incline, run_scene};
use granbc_cli::report::Format;
use granbc_cli::scene_io::{load_scene, parse_scene};
use granbc_cli::sweep::{Axis, SweepSpec, run_sweep};

fn spec() -> SweepSpec {
    SweepSpec {
        axes: vec![
            Axis {
                key: "flow.phi_deg".into(),
                from: 0.0,
                to: 10.0,
                steps: 5,
                log: false,
            },
            Axis {
                key: "vibration.alpha".into(),
                from: 1.0,
                to: 2.0,
                steps: 2,
                log: false,
            },
        ],
        complement: None,
        same: Vec::new(),
    }
}

#[test]
fn parallel_equals_serial_byte_for_byte() {
    let doc = load_scene::<Incline>(&example("fig4_16_phase_180")).unwrap();
    let serial_pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let serial = serial_pool.install(|| run_sweep(&doc, &spec(), false)).unwrap();
    // The global pool, and an explicit 4-thread pool so the test is parallel on any machine.
    let global = run_sweep(&doc, &spec(), false).unwrap();
    let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let parallel = four.install(|| run_sweep(&doc, &spec(), true)).unwrap();
    for f in [Format::Csv, Format::Json] {
        let s = serial.text(f).unwrap();
        assert_eq!(s.as_bytes(), global.text(f).unwrap().as_bytes());
        assert_eq!(s.as_bytes(), parallel.text(f).unwrap().as_bytes());
    }
    assert_eq!(serial.keys, ["flow.phi_deg", "vibration.statistical.alpha"]);
    assert_eq!(serial.points.len(), 10);
    // The second axis varies fastest.
    assert_eq!(serial.points[1].params, [0.0, 2.0]);
    assert!(serial.points.iter().all(|p| p.outcome.is_ok()));
}

#[test]
fn a_sweep_point_equals_the_run_of_its_scene() {
    let doc = load_scene::<Incline>(&example("fig4_16_phase_180")).unwrap();
    let table = run_sweep(&doc, &spec(), false).unwrap();
    // Point (phi = 5, alpha = 2) against the edited scene run directly.
    let text = std::fs::read_to_string(example("fig4_16_phase_180"))
        .unwrap()
        .replace("phi_deg = 2.12", "phi_deg = 5.0");
    let run = run_scene(&parse_scene::<Incline>(&text).unwrap().scene).unwrap();
    let point = table.points.iter().find(|p| p.params == [5.0, 2.0]).unwrap();
    let sols = point.outcome.as_ref().unwrap();
    assert_eq!(sols.len(), run.solutions.len());
    assert_eq!(sols[0].scalars, run.solutions[0].scalars);
}

#[test]
fn complement_and_same_keys() {
    let doc = load_scene::<Incline>(&example("fig4_03_bed_normal_fraction")).unwrap();
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "vibration.vn2".into(),
            from: 0.0,
            to: 3.0,
            steps: 4,
            log: false,
        }],
        complement: Some(("vibration.vt2".into(), 3.0)),
        same: Vec::new(),
    };
    let t = run_sweep(&doc, &spec, false).unwrap();
    assert!(t.points.iter().all(|p| p.outcome.is_ok()), "{:?}", t.points);
    // Fig. 4.3: the bed gets deeper as V_n^2 rises (tangential energy turned normal).
    let beta: Vec<f64> = t
        .points
        .iter()
        .map(|p| p.outcome.as_ref().unwrap()[0].scalars.beta)
        .collect();
    assert!(beta.windows(2).all(|w| w[1] > w[0]), "{beta:?}");
    let csv = t.csv();
    assert!(csv.starts_with("vibration.statistical.vn2,label,m_t,"), "{csv}");
    assert_eq!(csv.lines().count(), 5);

    let doc = load_scene::<Incline>(&example("fig4_06_incline_range_theta")).unwrap();
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "material.e".into(),
            from: 0.85,
            to: 0.95,
            steps: 2,
            log: false,
        }],
        complement: None,
        same: vec!["material.e_w".into()],
    };
    let t = run_sweep(&doc, &spec, false).unwrap();
    let v: serde_json::Value = serde_json::from_str(&t.json().unwrap()).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    assert_eq!(v["points"][1]["params"]["material.e"], 0.95);
    assert!(v["points"][1]["error"].is_null());
}

#[test]
fn points_without_a_flow_are_rows_not_failures() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "flow.phi_deg".into(),
            from: 13.5,
            to: 25.0,
            steps: 2,
            log: false,
        }],
        complement: None,
        same: Vec::new(),
    };
    let t = run_sweep(&doc, &spec, false).unwrap();
    assert_eq!(t.points[0].outcome.as_ref().map(Vec::len), Ok(3));
    let err = t.points[1].outcome.as_ref().unwrap_err();
    assert!(err.contains("no steady flow"), "{err}");
    let csv = t.csv();
    assert_eq!(csv.lines().count(), 1 + 3 + 1);
    assert!(csv.lines().last().unwrap().ends_with('"'), "{csv}");
}

/// A swept key the scene file does not set yet: an integer key (`solver.scan.points`, absent
/// from the examples) takes the integral grid values, and a float key absent from the file
/// reads an integral value too.
#[test]
fn keys_absent_from_the_file_take_integral_values() {
    let doc = load_scene::<Incline>(&example("fig4_09_three_flows")).unwrap();
    assert!(
        doc.table.get("solver").is_none(),
        "the example sets no solver keys"
    );
    let mut table = doc.table.clone();
    granbc_cli::scene_io::set_key(&mut table, "solver.scan.points", 24.0).unwrap();
    granbc_cli::scene_io::set_key(&mut table, "solver.checks.energy_tolerance", 1.0).unwrap();
    let scene = granbc_cli::scene_io::scene_from_table::<Incline>(&table).unwrap();
    assert_eq!(scene.solver.scan.points, Some(24));
    assert_eq!(scene.solver.checks.energy_tolerance, 1.0);
    // The integer key refuses a fractional value, naming itself.
    granbc_cli::scene_io::set_key(&mut table, "solver.scan.points", 24.5).unwrap();
    let e = granbc_cli::scene_io::scene_from_table::<Incline>(&table).unwrap_err();
    assert_eq!(e.key(), Some("solver.scan.points"), "{e}");
    // A float key written as an integer in the file takes fractional values.
    let mut t = doc.table.clone();
    granbc_cli::scene_io::set_key(&mut t, "flow.phi_deg", 14.0).unwrap();
    granbc_cli::scene_io::set_key(&mut t, "flow.phi_deg", 13.75).unwrap();
    let s = granbc_cli::scene_io::scene_from_table::<Incline>(&t).unwrap();
    assert_eq!(s.flow.phi_deg, 13.75);
    // And a whole sweep over it runs (every point has the three flows of Fig. 4.9).
    let spec = SweepSpec {
        axes: vec![Axis {
            key: "solver.scan.points".into(),
            from: 24.0,
            to: 72.0,
            steps: 3,
            log: false,
        }],
        complement: None,
        same: vec![],
    };
    let table = run_sweep(&doc, &spec, false).unwrap();
    for p in &table.points {
        assert_eq!(p.outcome.as_ref().map(Vec::len), Ok(3), "{:?}", p.params);
    }
}

/// Grid values are the user's numbers: a log grid 2.5 … 20 in 4 steps is exactly 2.5, 5, 10,
/// 20 (not 4.999999999999999), a uniform 0 … 0.3 in 4 steps exactly 0, 0.1, 0.2, 0.3; values
/// that are not short decimals stay as computed.
#[test]
fn grid_values_hit_round_numbers_exactly() {
    let axis = |from: f64, to: f64, steps: usize, log: bool| Axis {
        key: "flow.m_t".into(),
        from,
        to,
        steps,
        log,
    };
    assert_eq!(axis(2.5, 20.0, 4, true).values().unwrap(), [2.5, 5.0, 10.0, 20.0]);
    assert_eq!(axis(0.0, 0.3, 4, false).values().unwrap(), [0.0, 0.1, 0.2, 0.3]);
    assert_eq!(
        axis(1e-3, 1.0, 4, true).values().unwrap(),
        [1e-3, 1e-2, 1e-1, 1.0]
    );
    let v = axis(1.0, 2.0, 3, true).values().unwrap();
    assert_eq!(
        v[1],
        (0.5 * 2f64.ln()).exp(),
        "an irrational point is kept as computed"
    );
    assert!((v[1] - std::f64::consts::SQRT_2).abs() < 4.0 * f64::EPSILON);
}
