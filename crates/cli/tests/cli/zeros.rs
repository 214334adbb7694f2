//! `sweep --zero`: sign changes of a scalar along the first parameter, per flow label,
//! refined by Brent; never paired across a change in the number of flows; and the same
//! crossings as the library's `incline::range::sign_change` on the Fig. 4.16 scene.

use crate::example;
use crate::toy::{Toy, toy_text};
use granbc_cli::incline::Incline;
use granbc_cli::report::Format;
use granbc_cli::scene_io::{load_scene, parse_scene};
use granbc_cli::sweep::{Axis, CrossingStatus, SweepSpec, ZeroConfig, ZeroRequest, run_sweep};
use incline::Model;
use incline::range::{CrossingConfig, sign_change};
use solve::root::RootConfig;

fn axis(key: &str, from: f64, to: f64, steps: usize) -> Axis {
    Axis {
        key: key.into(),
        from,
        to,
        steps,
        log: false,
    }
}

fn spec(axes: Vec<Axis>) -> SweepSpec {
    SweepSpec {
        axes,
        complement: None,
        same: Vec::new(),
    }
}

fn request(scalars: &[&str], x_tol: f64) -> ZeroRequest {
    ZeroRequest {
        scalars: scalars.iter().map(|s| s.to_string()).collect(),
        config: ZeroConfig {
            x_tol,
            ..ZeroConfig::default()
        },
    }
}

/// Brent's result is the end of its final bracket with the smaller |f| and the bracket
/// contains the root, so |x − root| ≤ the bracket's width ≤ 2·x_tol·max(1, |x|) (its
/// half-width bound, solve::root::RootConfig) plus rounding (4ε|x|).
fn brent_bound(x_tol: f64, x: f64) -> f64 {
    2.0 * x_tol * x.abs().max(1.0) + 4.0 * f64::EPSILON * x.abs()
}

#[test]
fn toy_crossings_are_found_and_never_paired_across_a_change_in_the_number_of_flows() {
    let doc = parse_scene::<Toy>(toy_text()).unwrap();
    // x = 0, 0.4, …, 3.6 at y = 0 and 0.1.
    let sp = spec(vec![axis("p.x", 0.0, 3.6, 10), axis("p.y", 0.0, 0.1, 2)]);
    let mut table = run_sweep(&doc, &sp, false).unwrap();
    let x_tol = 1e-9;
    table.locate_zeros(&doc, &sp, &request(&["s"], x_tol)).unwrap();
    let c = table.crossings.as_ref().unwrap();
    assert_eq!(c.parameter, "p.x");
    assert_eq!(c.second_parameter.as_deref(), Some("p.y"));
    assert_eq!(c.config.x_tol, x_tol);
    for y in [0.0, 0.1] {
        let rows: Vec<_> = c.rows.iter().filter(|r| r.second == Some(y)).collect();
        let found: Vec<_> = rows
            .iter()
            .filter(|r| r.status == CrossingStatus::Found)
            .collect();
        // Exactly the two true crossings, x = 1 + y and x = 3.
        assert_eq!(found.len(), 2, "{rows:#?}");
        for (r, root) in found.iter().zip([1.0 + y, 3.0]) {
            let x = r.param.unwrap();
            assert!((x - root).abs() <= brent_bound(x_tol, x), "{x} vs {root}");
            let [lo, hi] = r.bracket.unwrap();
            assert!(lo <= root && root <= hi, "{lo} {hi} {root}");
            assert!(r.grid[0] < root && root < r.grid[1]);
            assert_eq!(r.label.as_deref(), Some("#1"));
            assert!(r.evaluations >= 1 && r.evaluations == r.iterations, "{r:?}");
        }
        // 1 → 2 flows on [1.6, 2.0] (label #1 goes from s = +0.6 to s = −1: pairing by label
        // would report a crossing that is not one) and 2 → 1 on [2.0, 2.4]: unpaired.
        let unpaired: Vec<_> = rows
            .iter()
            .filter(|r| r.status == CrossingStatus::Unpaired)
            .collect();
        assert_eq!(unpaired.len(), 2, "{rows:#?}");
        assert_eq!(unpaired[0].flows, [1, 2]);
        assert_eq!(unpaired[1].flows, [2, 1]);
        assert!((unpaired[0].grid[0] - 1.6).abs() < 1e-12 && unpaired[0].grid[1] == 2.0);
        assert!(
            unpaired[0].note.contains("the number of flows changes"),
            "{}",
            unpaired[0].note
        );
        assert!(unpaired.iter().all(|r| r.label.is_none() && r.param.is_none()));
        assert_eq!(rows.len(), 4, "no other rows: {rows:#?}");
    }
    // The outputs: the CSV table follows the sweep table; the JSON has the crossings.
    let csv = table.text(Format::Csv).unwrap();
    let (_, tail) = csv.split_once("\n# zero crossings of s in p.x").unwrap();
    assert!(tail.contains("x_tol = 1e-9"), "{tail}");
    let lines: Vec<&str> = tail.lines().skip(1).collect();
    assert!(
        lines[0].starts_with("p.x,label,scalar,p.y,grid_lo,grid_hi"),
        "{}",
        lines[0]
    );
    assert_eq!(lines.len(), 1 + 8);
    assert_eq!(lines.iter().filter(|l| l.contains(",found,")).count(), 4);
    let json: serde_json::Value = serde_json::from_str(&table.text(Format::Json).unwrap()).unwrap();
    let rows = json["crossings"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 8);
    assert_eq!(json["crossings"]["config"]["x_tol"], 1e-9);
    assert_eq!(rows[0]["status"], "found");
    assert!(rows[0]["evaluations"].as_u64().unwrap() >= 1);
}

#[test]
fn a_flow_that_appears_inside_a_bracket_stops_the_refinement_with_the_reason() {
    let doc = parse_scene::<Toy>(toy_text()).unwrap();
    // x = 0, 1.2, 2.4, 3.6: [1.2, 2.4] has one flow at both ends with s = 0.2 and −0.6, but
    // two flows on [2, 2.4) inside, where Brent must look to shrink its bracket.
    let sp = spec(vec![axis("p.x", 0.0, 3.6, 4)]);
    let mut table = run_sweep(&doc, &sp, false).unwrap();
    table.locate_zeros(&doc, &sp, &request(&["s"], 1e-9)).unwrap();
    let rows = &table.crossings.as_ref().unwrap().rows;
    assert_eq!(rows.len(), 3, "{rows:#?}");
    assert_eq!(rows[0].status, CrossingStatus::Found);
    assert_eq!(rows[1].status, CrossingStatus::Failed);
    assert!(
        rows[1].note.contains("2 flows") && rows[1].note.contains("a flow appears or vanishes"),
        "{}",
        rows[1].note
    );
    assert!(rows[1].param.is_none() && rows[1].evaluations >= 1);
    assert_eq!(rows[2].status, CrossingStatus::Found);
}

#[test]
fn bad_zero_requests_are_refused_by_name() {
    let doc = parse_scene::<Toy>(toy_text()).unwrap();
    let sp = spec(vec![axis("p.x", 0.0, 1.0, 2)]);
    let mut table = run_sweep(&doc, &sp, false).unwrap();
    let e = table
        .locate_zeros(&doc, &sp, &request(&["u_bottom"], 1e-6))
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("`u_bottom` is not a scalar column; one of s, k"),
        "{e}"
    );
    assert_eq!(e.exit_code(), 2);
    let e = table.locate_zeros(&doc, &sp, &request(&["s"], 0.0)).unwrap_err();
    assert!(
        e.to_string()
            .contains("--zero-tol = 0 is outside the allowed range"),
        "{e}"
    );
    let e = table
        .locate_zeros(&doc, &sp, &request(&["s", "s"], 1e-6))
        .unwrap_err();
    assert!(e.to_string().contains("given twice"), "{e}");
    let mut r = request(&["s"], 1e-6);
    r.config.max_iterations = 0;
    let e = table.locate_zeros(&doc, &sp, &r).unwrap_err();
    assert!(e.to_string().contains("--zero-max-iterations = 0"), "{e}");
    assert!(table.crossings.is_none());
}

/// A scalar of a flow.
type Scalar = fn(&incline::Scalars) -> f64;

/// Fig. 4.16's crossings (u_top, ṁ, u_bottom against φ): the sweep's agree with what the
/// figures compute through `incline::range::sign_change` on the same grid (21 points over
/// [0°, 10°], Brent to x_tol 1e-6 on φ).
#[test]
fn fig4_16_crossings_agree_with_the_library() {
    let doc = load_scene::<Incline>(&example("fig4_16_phase_180")).unwrap();
    let sp = spec(vec![axis("flow.phi_deg", 0.0, 10.0, 21)]);
    let mut table = run_sweep(&doc, &sp, false).unwrap();
    let x_tol = 1e-6;
    table
        .locate_zeros(&doc, &sp, &request(&["u_top", "m_dot", "u_bottom"], x_tol))
        .unwrap();
    let rows = &table.crossings.as_ref().unwrap().rows;
    let model = Model::new(&doc.scene).unwrap();
    let cfg = CrossingConfig {
        grid_deg: (0.0, 10.0),
        points: 21,
        root: RootConfig {
            x_tol,
            f_tol: 0.0,
            max_iterations: 100,
        },
    };
    let scalars: [(&str, Scalar); 3] = [
        ("u_top", |s| s.u_top),
        ("m_dot", |s| s.m_dot),
        ("u_bottom", |s| s.u_bottom),
    ];
    assert_eq!(rows.len(), 3, "one crossing each: {rows:#?}");
    for (name, f) in scalars {
        let lib = sign_change(&model, f, &cfg).unwrap();
        let row = rows.iter().find(|r| r.scalar == name).unwrap();
        assert_eq!(row.status, CrossingStatus::Found, "{row:?}");
        assert_eq!(row.label.as_deref(), Some("#1"));
        assert_eq!(row.grid, [lib.grid_bracket.0, lib.grid_bracket.1], "{name}");
        let x = row.param.unwrap();
        // Both are Brent's estimates of the same root to the same x_tol: within the sum of
        // their error bounds.
        let tol = brent_bound(x_tol, x) + brent_bound(x_tol, lib.phi_deg);
        assert!((x - lib.phi_deg).abs() <= tol, "{name}: {x} vs {}", lib.phi_deg);
    }
}
