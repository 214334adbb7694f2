//! Closed forms of `boundary::sieve` vs `boundary::reference::sieve` (defining integrals).

use boundary::reference::sieve::{Case, Row, cases, compare};
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::{FlowState, Vibration};
use geometry::quad::Rule;
use geometry::sieve::SieveMesh;

/// Exact closed forms vs references: the reference φ- and s-integrations run to relative
/// tolerance 1e-10 / 1e-12 and GL16 is ≤ 1e-9 for |R| ≤ 30 (measured, docs/parts/sieve.md);
/// allow 10× the sum.
const EXACT_TOL: f64 = 2e-8;

fn case(
    name: &str,
    s_t: f64,
    s_tau: f64,
    sigma: f64,
    b: [[f64; 3]; 3],
    slip: [f64; 3],
    grad: Option<[[f64; 3]; 3]>,
) -> Case {
    Case {
        name: name.to_string(),
        s_t,
        s_tau,
        sigma,
        e: 0.8,
        lambda: 1.3,
        flow: FlowState {
            nu: 0.3,
            temperature: 0.9,
            slip,
            grad_u: grad,
        },
        b,
    }
}

const MESHES: [(&str, f64, f64, f64); 5] = [
    ("pass St>Stau", 1.7, 1.25, 1.0),
    ("pass St<Stau", 1.25, 1.7, 1.0),
    ("no-pass sigma>both", 0.8, 0.6, 1.0),
    ("Stau<sigma<St", 1.4, 0.8, 1.0),
    ("St<sigma<Stau", 0.8, 1.4, 1.0),
];
const DIAG: [[f64; 3]; 3] = [[0.5, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.8]];

fn get<'a>(rows: &'a [Row], rate: &str) -> &'a Row {
    rows.iter().find(|r| r.rate == rate).unwrap()
}

/// At rest with diagonal B every closed form (including R ≠ 0 quadrature, can-pass and
/// cannot-pass, both orientations) is exact: only quadrature error remains.
#[test]
fn at_rest_diagonal_vibration_is_exact() {
    for (m, s_t, s_tau, sigma) in MESHES {
        for b in [DIAG, [[0.0; 3]; 3]] {
            let rows = compare(&case(m, s_t, s_tau, sigma, b, [0.0; 3], None), DEFAULT_RULE).unwrap();
            for r in &rows {
                assert!(r.rel_dev <= EXACT_TOL, "{r:?}");
            }
        }
    }
}

/// The transport rates (5.20), (5.27), (5.44) are exact erfc forms: exact with any slip.
#[test]
fn transport_exact_with_slip() {
    for slip in [[0.3, -0.4, 0.2], [0.0, 1.5, 0.0], [0.0, -2.0, 0.1]] {
        let rows = compare(&case("pass", 1.7, 1.25, 1.0, DIAG, slip, None), DEFAULT_RULE).unwrap();
        for r in rows.iter().filter(|r| r.rate.contains("(5.")) {
            assert!(r.rel_dev <= EXACT_TOL, "{r:?}");
        }
    }
}

/// Deviation of the linearised collisional rates scales as ε² in the slip (ratio of deviations
/// at ε and ε/2 → 4; the ε³ term makes it 4(1 + O(ε)), so accept [3, 5]) — F and D included,
/// because they keep their O(v) terms.
#[test]
fn collisional_slip_error_is_second_order() {
    let eps = 0.08;
    for (m, s_t, s_tau, sigma) in [MESHES[0], MESHES[3]] {
        let dev = |e: f64| {
            compare(
                &case(m, s_t, s_tau, sigma, DIAG, [1.5 * e, -e, 0.7 * e], None),
                DEFAULT_RULE,
            )
            .unwrap()
        };
        let (a, b) = (dev(eps), dev(eps / 2.0));
        for rate in [
            "MC_N t-fibres",
            "MC_N tau-fibres",
            "F t-fibres",
            "F tau-fibres",
            "D t-fibres",
            "D tau-fibres",
        ] {
            let ratio = get(&a, rate).rel_dev / get(&b, rate).rel_dev;
            assert!((3.0..=5.0).contains(&ratio), "{m} {rate}: ratio {ratio}");
        }
    }
}

/// The same for the gradient terms (a linear velocity field, exact in the reference).
#[test]
fn collisional_gradient_error_is_second_order() {
    let eps = 0.08;
    let g = |e: f64| {
        Some([
            [0.3 * e, 0.5 * e, 0.0],
            [0.2 * e, -e, 0.4 * e],
            [0.0, 0.6 * e, 0.2 * e],
        ])
    };
    let dev = |e: f64| compare(&case("grad", 1.7, 1.25, 1.0, DIAG, [0.0; 3], g(e)), DEFAULT_RULE).unwrap();
    let (a, b) = (dev(eps), dev(eps / 2.0));
    for rate in [
        "MC_N t-fibres",
        "MC_N tau-fibres",
        "F t-fibres",
        "D t-fibres",
        "D tau-fibres",
    ] {
        let (da, db) = (get(&a, rate).rel_dev, get(&b, rate).rel_dev);
        // Some gradient components enter only at second order: then both are below EXACT_TOL.
        if da > 100.0 * EXACT_TOL {
            let ratio = da / db;
            assert!((3.0..=5.0).contains(&ratio), "{rate}: ratio {ratio}");
        }
    }
}

/// Off-diagonal B enters F and D at second order (ratio → 4 when b₁₂, b₂₃ are halved) and
/// M^C exactly at rest.
#[test]
fn off_diagonal_vibration_orders() {
    let b = |x: f64| {
        [
            [0.5, 0.1 * x, 0.0],
            [0.1 * x, 2.0, -0.08 * x],
            [0.0, -0.08 * x, 0.8],
        ]
    };
    let dev = |x: f64| {
        compare(
            &case("offdiag", 1.7, 1.25, 1.0, b(x), [0.0; 3], None),
            DEFAULT_RULE,
        )
        .unwrap()
    };
    let (a, h) = (dev(1.0), dev(0.5));
    for rate in ["F t-fibres", "F tau-fibres", "D t-fibres", "D tau-fibres"] {
        let ratio = get(&a, rate).rel_dev / get(&h, rate).rel_dev;
        assert!((3.0..=5.0).contains(&ratio), "{rate}: ratio {ratio}");
    }
    for r in a.iter().filter(|r| r.rate.starts_with("MC")) {
        assert!(r.rel_dev <= EXACT_TOL, "{r:?}");
    }
}

/// The fast subset of the published grid runs (reference::sieve::cases(false)); the
/// collisional deviations stay at the size of the neglected second-order terms
/// (ε = 0.02 slip: ε² ≈ 4e-4; off-diagonal b ≈ 0.05: b² ≈ 2.5e-3) — bounded by 2e-3.
#[test]
fn fast_grid() {
    for c in cases(false) {
        for r in compare(&c, DEFAULT_RULE).unwrap() {
            assert!(r.rel_dev <= 2e-3, "{r:?}");
        }
    }
}

/// The full grid of `cargo xtask verify` (the rows it tabulates), here with the assertions:
/// prints the largest deviation per rate.
#[test]
#[ignore = "full verification grid; run with --ignored --nocapture"]
fn full_grid() {
    let rows = boundary::reference::sieve::verification_rows(true).unwrap();
    let mut worst: Vec<(&str, f64, String)> = Vec::new();
    for r in &rows {
        match worst.iter_mut().find(|w| w.0 == r.rate) {
            Some(w) if w.1 < r.rel_dev => {
                w.1 = r.rel_dev;
                w.2 = r.case.clone();
            }
            Some(_) => {}
            None => worst.push((r.rate, r.rel_dev, r.case.clone())),
        }
        assert!(r.rel_dev <= 2e-3, "{r:?}");
        if r.case.ends_with("rest") && !r.case.contains("aniso") {
            assert!(r.rel_dev <= EXACT_TOL, "{r:?}");
        }
    }
    for w in worst {
        println!("{:20} {:.2e}  ({})", w.0, w.1, w.2);
    }
    println!("{} rows", rows.len());
}

/// Swapping S_t ↔ S_τ with the vector components (t ↔ τ) and B maps the rates onto each other.
#[test]
fn orientation_symmetry() {
    let b = [[0.5, 0.07, 0.0], [0.07, 2.0, -0.05], [0.0, -0.05, 0.8]];
    let sw = |m: [[f64; 3]; 3]| {
        let p = [2, 1, 0];
        let mut o = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                o[i][j] = m[p[i]][p[j]];
            }
        }
        o
    };
    let flow = FlowState {
        nu: 0.2,
        temperature: 0.6,
        slip: [0.02, -0.03, 0.01],
        grad_u: Some([[0.01, 0.02, 0.0], [0.03, -0.02, 0.01], [0.0, 0.02, 0.015]]),
    };
    let flow_sw = FlowState {
        slip: [flow.slip[2], flow.slip[1], flow.slip[0]],
        grad_u: flow.grad_u.map(sw),
        ..flow
    };
    for (s_t, s_tau) in [(1.7, 1.25), (1.4, 0.8), (0.8, 0.6)] {
        let sp = [SieveSpecies::new(1.0, 0.7).unwrap()];
        let a = SieveBoundary::new(
            SieveMesh::new(s_t, s_tau).unwrap(),
            &sp,
            Vibration::from_matrix(b).unwrap(),
            DEFAULT_RULE,
        )
        .unwrap()
        .evaluate(0, &flow, 1.1)
        .unwrap();
        let z = SieveBoundary::new(
            SieveMesh::new(s_tau, s_t).unwrap(),
            &sp,
            Vibration::from_matrix(sw(b)).unwrap(),
            DEFAULT_RULE,
        )
        .unwrap()
        .evaluate(0, &flow_sw, 1.1)
        .unwrap();
        // Same arithmetic in a different order: a few ulps.
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-13 * x.abs().max(y.abs()).max(1e-300);
        assert!(close(a.energy_supply, z.energy_supply) && close(a.dissipation, z.dissipation));
        assert!(close(a.momentum_collisional[1], z.momentum_collisional[1]));
        assert!(close(a.momentum_collisional[0], z.momentum_collisional[2]));
        assert!(close(a.mass_flux, z.mass_flux));
    }
}

/// The adaptive rule agrees with the default Gauss–Legendre rule (measured default accuracy).
#[test]
fn default_rule_vs_adaptive() {
    let acc = Rule::Adaptive {
        abs_tol: 0.0,
        rel_tol: 1e-13,
        max_intervals: 500,
    };
    let sp = [SieveSpecies::new(1.0, 0.8).unwrap()];
    let flow = FlowState {
        nu: 0.3,
        temperature: 0.1,
        slip: [0.01, -0.02, 0.015],
        grad_u: Some([[0.01; 3]; 3]),
    };
    let vib = Vibration::from_matrix([[0.0; 3], [0.0, 3.0, 0.0], [0.0; 3]]).unwrap(); // R = 30
    let mesh = SieveMesh::new(1.6, 1.3).unwrap();
    let a = SieveBoundary::new(mesh, &sp, vib, acc)
        .unwrap()
        .evaluate(0, &flow, 1.0)
        .unwrap();
    let g = SieveBoundary::new(mesh, &sp, vib, DEFAULT_RULE)
        .unwrap()
        .evaluate(0, &flow, 1.0)
        .unwrap();
    for (x, y) in [
        (a.momentum_collisional[1], g.momentum_collisional[1]),
        (a.energy_supply, g.energy_supply),
        (a.dissipation, g.dissipation),
    ] {
        // GL16 measured ≤ 1e-10 at |R| ≤ 30 (docs/parts/sieve.md): bound 1e-9.
        assert!((x - y).abs() <= 1e-9 * x.abs(), "{x} {y}");
    }
}

/// describe(): what is evaluated and what is omitted.
#[test]
fn describe_lists_terms() {
    let mesh = SieveMesh::new(1.2, 0.9).unwrap();
    let sp = [
        SieveSpecies::new(1.0, 0.8).unwrap(),
        SieveSpecies::new(0.5, 0.8).unwrap(),
    ];
    let iso = SieveBoundary::new(mesh, &sp, Vibration::isotropic(1.0).unwrap(), DEFAULT_RULE).unwrap();
    let d = iso.describe(false);
    assert!(d.terms.iter().any(|t| t.equation == "eq. (5.20)"));
    assert!(
        d.terms
            .iter()
            .filter(|t| t.equation.contains("5.5"))
            .all(|t| t.method.contains("closed form"))
    );
    assert_eq!(d.omitted.len(), 2, "{d}");
    let one = [SieveSpecies::new(1.0, 0.8).unwrap()];
    let aniso = SieveBoundary::new(mesh, &one, Vibration::from_matrix(DIAG).unwrap(), DEFAULT_RULE).unwrap();
    let d = aniso.describe(true);
    assert!(!d.terms.iter().any(|t| t.equation == "eq. (5.20)"));
    assert!(d.terms.iter().any(|t| t.method.contains("Gauss-Legendre n = 16")));
    // The species cannot pass: no transport terms at all.
    let r = aniso.evaluate(0, &FlowState::at_rest(0.3, 1.0), 1.0).unwrap();
    assert_eq!(
        (r.mass_flux, r.momentum_transport, r.energy_transport),
        (0.0, [0.0; 3], 0.0)
    );
}
