//! The steady range in φ (`incline::range`): at a hold-up (the Fig 4.9 scene), the limits of
//! the cold flows at fixed w_top (Fig 4.6 at θ = π/6, against the committed figure), the zero
//! crossings of Fig 4.16 against the text, and the typed errors.

use incline::range::{
    CrossingConfig, DenseRangeConfig, EndKind, RangeConfig, RangeError, dense_limits, sign_change,
    steady_range, unique_flow,
};
use incline::{Model, Scalars, catalogue};
use std::f64::consts::PI;

/// True when the model at φ has a steady flow.
fn has_flow(model: &Model, phi: f64) -> bool {
    match model.with_phi(phi).unwrap().solve() {
        Ok(_) => true,
        Err(e) if e.is_no_flow() => false,
        Err(e) => panic!("phi = {phi}: {e}"),
    }
}

#[test]
fn the_steady_range_at_the_fig4_9_holdup_contains_13_5_and_lies_in_the_texts() {
    let model = Model::new(&catalogue::fig4_9_three_flows()).unwrap();
    let cfg = RangeConfig::default();
    let r = steady_range(&model, 13.5, &cfg).unwrap();
    eprintln!("steady range at m_t = 6.6: {r:?}");
    assert!(r.lo.phi_deg <= 13.5 && 13.5 <= r.hi.phi_deg, "{r:?}");
    for end in [r.lo, r.hi] {
        assert_eq!(end.kind, EndKind::Existence, "{end:?}");
        // The final bisection bracket: within 2·x_tol·max(1, φ) (Brent's half-width rule) and
        // one side with a flow, the other without, checked by independent solves.
        let (a, b) = end.bracket;
        assert!(a <= end.phi_deg && end.phi_deg <= b, "{end:?}");
        assert!(b - a <= 2.0 * cfg.edge.x_tol * b.max(1.0), "{end:?}");
        assert_ne!(has_flow(&model, a), has_flow(&model, b), "{end:?}");
    }
    // Text (under Fig 4.7): steady flows for 6.36° ≤ φ ≤ 15.87° at θ = π/6, e = e_w = 0.9,
    // given to 0.01°; the hold-up range lies inside it, to the text's last digit plus our
    // bisection bracket (2·x_tol·45 < 0.01°): 0.02°.
    let tol = 0.01 + 2.0 * cfg.edge.x_tol * 45.0;
    assert!(r.hi.phi_deg <= 15.87 + tol, "{r:?}");
    assert!(r.lo.phi_deg >= 6.36 - tol, "{r:?}");
    // Cost: the nearest search (1 solve: 13.5 has flows), the walk and ~7 bisections per end.
    assert!(r.solves < 40, "{} solves", r.solves);
}

/// `v` rounded as the figure CSV writes it (6 significant digits) agrees with `csv`: the
/// difference is at most half a unit in the 6th significant digit.
fn agrees_to_6_digits(v: f64, csv: f64) -> bool {
    let half_unit = 0.5 * 10f64.powi(csv.abs().log10().floor() as i32 - 5);
    (v - csv).abs() <= half_unit * (1.0 + 1e-9)
}

#[test]
fn the_cold_flow_limits_at_theta_pi_6_are_the_committed_fig4_6() {
    let csv = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../figures/ch4/fig4_6.csv"
    ))
    .unwrap();
    let theta = PI / 6.0;
    let row: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect::<Vec<f64>>())
        .find(|r| agrees_to_6_digits(theta, r[0]))
        .expect("a row at theta = pi/6");
    let model = Model::new(&catalogue::free_surface(theta, 0.9, 13.5, 1e-3)).unwrap();
    let l = dense_limits(&model, &DenseRangeConfig::default()).unwrap();
    eprintln!("dense limits: {l:?}");
    let ours = [l.exist.phi_deg, l.depth.phi_deg, l.max.phi_deg, l.fold.m];
    for (k, (v, c)) in ours.iter().zip(&row[1..]).enumerate() {
        assert!(agrees_to_6_digits(*v, *c), "column {k}: ours {v}, figure {c}");
    }
    assert_eq!(
        [l.exist.kind, l.depth.kind, l.max.kind],
        [EndKind::Fold, EndKind::Depth, EndKind::Asymptote]
    );
    assert!(l.probes.0 == 0 && l.probes.1 >= 2, "{:?}", l.probes);
    // φ_max lies within its bisection bracket, which starts at the last scan point with a flow.
    assert!(l.max.bracket.0 <= l.max.phi_deg && l.max.phi_deg <= l.max.bracket.1);
    assert!(l.last_scan_deg <= l.max.bracket.0);
    // The text's upper limit 15.87° to 0.1° (its last digit and our edge definition, as the
    // figure checks).
    assert!((l.max.phi_deg - 15.87).abs() <= 0.1, "{}", l.max.phi_deg);
}

/// A scalar of a steady flow.
type Scalar = fn(&Scalars) -> f64;

#[test]
fn the_fig4_16_crossings_are_the_texts() {
    let model = Model::new(&catalogue::fig4_16_uphill(0.0)).unwrap();
    let cfg = CrossingConfig {
        grid_deg: (0.0, 10.0),
        points: 21,
        ..CrossingConfig::default()
    };
    let scalars: [(&str, Scalar, f64); 3] = [
        ("u_top", |s| s.u_top, 1.80),
        ("m_dot", |s| s.m_dot, 2.12),
        ("u_bottom", |s| s.u_bottom, 7.73),
    ];
    for (name, f, text) in scalars {
        let c = sign_change(&model, f, &cfg).unwrap();
        eprintln!("{name}: {c:?}");
        // The text gives the crossings to 0.01° read from its computation; the figure's rule:
        // 0.1° (1 % of the plotted 0–10° range).
        assert!((c.phi_deg - text).abs() <= 0.1, "{name}: {} vs {text}", c.phi_deg);
        assert!(
            c.grid_bracket.0 < c.phi_deg && c.phi_deg < c.grid_bracket.1,
            "{c:?}"
        );
        // The scalar at the root, re-solved independently, is zero to the slope times x_tol
        // (|dv/dφ| ≲ 10 per degree on Fig 4.16's curves, x_tol·max(1, φ) ≤ 1e-5°): 1e-4.
        let v = f(&unique_flow(&model, c.phi_deg).unwrap().1.scalars);
        assert!(v.abs() <= 1e-4, "{name} = {v} at {}", c.phi_deg);
    }
}

#[test]
fn range_errors_are_typed() {
    let model = Model::new(&catalogue::fig4_9_three_flows()).unwrap();
    // No flow anywhere on the searched grid.
    let steep = RangeConfig {
        phi_min_deg: 30.0,
        grid_step_deg: 5.0,
        ..RangeConfig::default()
    };
    match steady_range(&model, 40.0, &steep) {
        Err(RangeError::NoFlowOnGrid { points, from_deg, .. }) => assert!(points == 4 && from_deg == 30.0),
        other => panic!("{other:?}"),
    }
    // A bisection budget too small: the typed NotConverged (φ = 15 has a flow, 16 none).
    let short = RangeConfig {
        phi_min_deg: 15.0,
        phi_max_deg: 17.0,
        edge: solve::root::RootConfig {
            max_iterations: 1,
            ..RangeConfig::default().edge
        },
        ..RangeConfig::default()
    };
    match steady_range(&model, 15.0, &short) {
        Err(RangeError::NotConverged {
            iterations: 1,
            lo_deg,
            hi_deg,
            ..
        }) => {
            assert!(lo_deg == 15.0 && hi_deg == 16.0)
        }
        other => panic!("{other:?}"),
    }
    // Bad settings and inputs name the setting.
    let bad = |name| move |e: RangeError| matches!(e, RangeError::OutOfRange { name: n, .. } if n == name);
    for (cfg, name) in [
        (
            RangeConfig {
                grid_step_deg: 0.0,
                ..RangeConfig::default()
            },
            "grid_step_deg",
        ),
        (
            RangeConfig {
                phi_min_deg: f64::NAN,
                ..RangeConfig::default()
            },
            "phi_min_deg",
        ),
        (
            RangeConfig {
                phi_max_deg: 50.0,
                ..RangeConfig::default()
            },
            "phi_max_deg",
        ),
    ] {
        assert!(steady_range(&model, 13.5, &cfg).is_err_and(bad(name)), "{name}");
    }
    assert!(steady_range(&model, -1.0, &RangeConfig::default()).is_err_and(bad("phi_deg")));
    let dense = DenseRangeConfig {
        m_min: -1.0,
        ..DenseRangeConfig::default()
    };
    let cold = Model::new(&catalogue::free_surface(PI / 6.0, 0.9, 13.5, 1e-3)).unwrap();
    assert!(dense_limits(&cold, &dense).is_err_and(bad("m_min")));
    let probe = DenseRangeConfig {
        fold_probe_deg: 1.0,
        ..DenseRangeConfig::default()
    };
    assert!(dense_limits(&cold, &probe).is_err_and(bad("fold_probe_deg")));
    assert!(matches!(
        dense_limits(&model, &DenseRangeConfig::default()),
        Err(RangeError::NeedsTopTemperature { m_t: 6.6 })
    ));
    let one = CrossingConfig {
        points: 1,
        ..CrossingConfig::default()
    };
    assert!(sign_change(&model, |s| s.m_dot, &one).is_err_and(bad("points")));
    // Three flows at φ = 13.5° (Fig 4.9): "the" scalar is ambiguous.
    assert!(matches!(
        unique_flow(&model, 13.5),
        Err(RangeError::NotUnique { flows: 3, .. })
    ));
}

#[test]
fn the_range_at_a_fixed_warm_w_top_ends_where_the_flow_vanishes_and_at_its_asymptote() {
    use incline::range::{TopRangeConfig, top_range};
    // w_top = 0.3 at theta = pi/6 (the Fig 4.6 sweep scene): not a cold scene, so the family
    // of bases has no dense fold; it thins to nothing below and saturates above.
    let (_, scene) = catalogue::examples()
        .into_iter()
        .find(|(n, _)| *n == "fig4_06_incline_range_theta")
        .unwrap();
    let model = Model::new(&scene).unwrap();
    let r = top_range(&model, &TopRangeConfig::default()).unwrap();
    eprintln!("{r:?}");
    assert_eq!(r.lo.kind, EndKind::Vanishing, "{r:?}");
    assert_eq!(r.hi.kind, EndKind::Asymptote, "{r:?}");
    assert!(r.lo.m < 1e-8 && r.hi.m > 10.0, "{r:?}");
    // Against the physics, by independent solves 0.01 deg inside and outside each end (a
    // hundred times the located tolerance): flows inside, none outside.
    for (phi, inside) in [
        (r.lo.phi_deg + 0.01, true),
        (r.lo.phi_deg - 0.01, false),
        (r.hi.phi_deg - 0.01, true),
        (r.hi.phi_deg + 0.01, false),
    ] {
        assert!(r.lo.tolerance_deg < 1e-4 && r.hi.tolerance_deg < 1e-4, "{r:?}");
        assert_eq!(has_flow(&model, phi), inside, "phi = {phi}: {r:?}");
    }
    // The asymptote is a bracket of existence: a flow at its end, none a tolerance beyond.
    assert!(has_flow(&model, r.hi.phi_deg), "{r:?}");
    assert!(!has_flow(&model, r.hi.phi_deg + r.hi.tolerance_deg), "{r:?}");
    // From another start on the same family (phi = 13.5 deg) the brackets overlap.
    let mut other = scene.clone();
    other.flow.phi_deg = 13.5;
    let r2 = top_range(&Model::new(&other).unwrap(), &TopRangeConfig::default()).unwrap();
    let (a, b) = (r.hi.phi_deg, r.hi.phi_deg + r.hi.tolerance_deg);
    let (c, d) = (r2.hi.phi_deg, r2.hi.phi_deg + r2.hi.tolerance_deg);
    assert!(a <= d && c <= b, "{r:?} vs {r2:?}");
    // A hold-up scene is refused by name.
    let holdup = Model::new(&catalogue::fig4_9_three_flows()).unwrap();
    assert!(matches!(
        top_range(&holdup, &TopRangeConfig::default()),
        Err(RangeError::NeedsTopTemperature { .. })
    ));
}
