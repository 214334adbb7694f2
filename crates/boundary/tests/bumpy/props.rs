//! Seeded property tests: construction and evaluation with random and extreme inputs never
//! panic; valid input gives finite rates, invalid input a typed error.

use boundary::bumpy::BumpyBoundary;
use boundary::vibration::VibrationStats;
use boundary::{BoundaryError, FlowState, Vibration};
use geometry::BumpyWall;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e-300),
        Just(5e-324),
        Just(1e300),
        Just(1e150),
        Just(1.0 - f64::EPSILON),
        Just(1.0),
        Just(std::f64::consts::FRAC_PI_2),
        Just(std::f64::consts::FRAC_PI_2 - 1e-12),
        Just(1e-12),
        0.0..3.0f64,
        -1.0..1.0f64,
    ]
}

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases: 3000,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7u8; 32]),
    )
}

#[test]
fn never_panics_valid_is_finite() {
    let strat = (
        special(), // theta
        special(), // e_w
        prop_oneof![
            Just(0.0),
            Just(1e-300),
            Just(1.0),
            Just(2.0),
            Just(1e75),
            Just(1e150),
            Just(f64::NAN)
        ], // alpha
        (0.0..3.0f64, 0.0..1.0f64), // V_n², share of t in the rest
        special(), // b12
        special(), // T
        (special(), special()), // slip_t, grad
        special(), // lambda
        0.0..0.7f64, // nu
    );
    runner()
        .run(
            &strat,
            |(theta, e_w, alpha, (vn2, share), b12, t, (v, g), lambda, nu)| {
                let wall = match BumpyWall::from_theta(theta) {
                    Ok(w) => w,
                    Err(_) => return Ok(()), // typed geometry error
                };
                let rest = 3.0 - vn2;
                let stats = VibrationStats {
                    b12: 0.1 * b12,
                    ..VibrationStats::diagonal(alpha, rest * share, vn2, rest * (1.0 - share))
                };
                let vib = match Vibration::from_statistics(stats) {
                    Ok(v) => v,
                    Err(_) => return Ok(()),
                };
                let bc = match BumpyBoundary::new(wall, e_w, vib) {
                    Ok(b) => b,
                    Err(e) => {
                        prop_assert!(matches!(e, BoundaryError::OutOfRange { .. }), "{:?}", e);
                        return Ok(());
                    }
                };
                let _ = bc.describe();
                let flow = FlowState {
                    nu,
                    temperature: t,
                    slip: [v, 0.0, 0.5 * v],
                    grad_u: Some([[0.0, g, 0.0], [0.1 * g, 0.0, 0.0], [0.0, 0.3 * g, 0.0]]),
                };
                match bc.rates(&flow, lambda) {
                    Ok(r) => {
                        prop_assert!(
                            r.m.iter().all(|x| x.is_finite()) && r.f.is_finite() && r.d.is_finite(),
                            "{:?} {:?} {}",
                            r,
                            flow,
                            lambda
                        );
                        prop_assert!(r.f >= 0.0 && r.d >= 0.0);
                    }
                    Err(e) => {
                        prop_assert!(
                            matches!(e, BoundaryError::OutOfRange { .. } | BoundaryError::Geometry(_)),
                            "{:?}",
                            e
                        );
                    }
                }
                if let (Ok(co), true) = (
                    kinetic::JenkinsRichman::default().eval(nu),
                    t.is_finite() && t > 0.0,
                ) {
                    let w = t.sqrt();
                    for r in [
                        bc.slip_from_tangential_balance(&co, w, v),
                        bc.dw_dy_from_energy_balance(&co, w, v, g),
                        bc.lambda_from_pressure(nu, w, lambda),
                    ] {
                        match r {
                            Ok(x) => prop_assert!(x.is_finite()),
                            Err(e) => prop_assert!(
                                matches!(
                                    e,
                                    BoundaryError::OutOfRange { .. }
                                        | BoundaryError::Geometry(_)
                                        | BoundaryError::Kinetic(_)
                                        | BoundaryError::NotRepresentable { .. }
                                ),
                                "{:?}",
                                e
                            ),
                        }
                    }
                }
                Ok(())
            },
        )
        .unwrap();
}

/// Each validation error names its parameter.
#[test]
fn typed_errors() {
    let wall = BumpyWall::from_theta(0.5).unwrap();
    let vib = Vibration::isotropic(1.0).unwrap();
    for e_w in [0.0, 1.0 + 1e-15, f64::NAN] {
        assert!(matches!(
            BumpyBoundary::new(wall.clone(), e_w, vib),
            Err(BoundaryError::OutOfRange { name: "e_w", .. })
        ));
    }
    let big = Vibration::isotropic(1e100).unwrap();
    assert!(matches!(
        BumpyBoundary::new(wall.clone(), 0.9, big),
        Err(BoundaryError::OutOfRange { name: "tr B", .. })
    ));
    let bc = BumpyBoundary::new(wall.clone(), 0.9, vib).unwrap();
    assert!(matches!(
        bc.rates(&FlowState::at_rest(0.3, 1.0), -1.0),
        Err(BoundaryError::OutOfRange { name: "lambda", .. })
    ));
    assert!(matches!(
        bc.rates(&FlowState::at_rest(0.3, 0.0), 1.0),
        Err(BoundaryError::OutOfRange { name: "T", .. })
    ));
    let f = FlowState {
        grad_u: Some([[0.0, 1.0, 0.0], [0.0; 3], [0.0; 3]]),
        ..FlowState::at_rest(0.7, 1.0)
    };
    assert!(matches!(
        bc.rates(&f, 1.0),
        Err(BoundaryError::OutOfRange { name: "nu", .. })
    ));
    // R beyond R_MAX (T ≪ V₂²): a typed geometry error, not an overflow.
    let vn = Vibration::from_statistics(VibrationStats::diagonal(1.0, 0.0, 3.0, 0.0)).unwrap();
    let bc = BumpyBoundary::new(wall, 0.9, vn).unwrap();
    assert!(matches!(
        bc.rates(&FlowState::at_rest(0.3, 1e-300), 1.0),
        Err(BoundaryError::Geometry(_))
    ));
    assert!(
        bc.rates(&FlowState::at_rest(0.3, 1e-190), 1.0)
            .unwrap()
            .d
            .is_finite()
    );
}
