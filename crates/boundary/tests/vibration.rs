//! Bad input never panics: seeded property tests over the vibration and flow-state constructors.

use boundary::vibration::{Harmonic, HarmonicAxis, Vibration, VibrationStats};
use boundary::{BoundaryError, FlowState};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases: 2000,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    )
}

/// Random finite values plus every awkward one: denormals, ±0, huge, tiny, NaN, ±∞, the
/// neighbours of the bounds 0 and 3.
fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE / 8.0),
        Just(1e-300),
        Just(1e300),
        Just(-1e300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(3.0),
        Just(3.0 + f64::EPSILON * 4.0),
        Just(3.0 - f64::EPSILON * 4.0),
        Just(1.0),
        Just(1.5),
    ]
}

#[test]
fn statistics_constructor_is_total() {
    runner()
        .run(
            &(
                extreme(),
                extreme(),
                extreme(),
                extreme(),
                extreme(),
                extreme(),
                extreme(),
            ),
            |(alpha, vt2, vn2, vtau2, b12, b13, b23)| {
                let s = VibrationStats {
                    alpha,
                    vt2,
                    vn2,
                    vtau2,
                    b12,
                    b13,
                    b23,
                };
                match Vibration::from_statistics(s) {
                    Ok(v) => {
                        prop_assert!(v.b().iter().flatten().all(|x| x.is_finite()));
                        prop_assert!(v.alpha().is_finite() && v.alpha() >= 0.0);
                        let fine = alpha.is_finite() && (0.0..=1e150).contains(&alpha);
                        prop_assert!(fine);
                        prop_assert!(((vt2 + vn2 + vtau2) - 3.0).abs() <= 3e-9);
                    }
                    Err(
                        BoundaryError::OutOfRange { .. }
                        | BoundaryError::FractionSum { .. }
                        | BoundaryError::NotPositiveSemidefinite { .. },
                    ) => {}
                    Err(e) => prop_assert!(false, "unexpected error {e}"),
                }
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn matrix_and_harmonic_constructors_are_total() {
    runner()
        .run(&proptest::collection::vec(extreme(), 9), |m| {
            let b = [[m[0], m[1], m[2]], [m[1], m[4], m[5]], [m[2], m[5], m[8]]];
            if let Ok(v) = Vibration::from_matrix(b) {
                prop_assert!(v.trace().is_finite() && v.trace() >= 0.0);
            }
            let axis = |a: f64, p: f64, n: u32| HarmonicAxis {
                amplitude: a,
                multiple: n,
                phase: p,
            };
            let h = Harmonic {
                axes: [
                    axis(m[0], m[1], 1),
                    axis(m[2], m[3], 2),
                    axis(m[4], m[5], (m[6].abs() as u32) % 3),
                ],
                omega: m[6],
                sigma: m[7],
                g: m[8],
            };
            match Vibration::from_harmonic(h) {
                Ok(v) => prop_assert!(v.b().iter().flatten().all(|x| x.is_finite())),
                Err(BoundaryError::OutOfRange { .. } | BoundaryError::NotPositiveSemidefinite { .. }) => {}
                Err(e) => prop_assert!(false, "unexpected error {e}"),
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn flow_state_validation_is_total() {
    runner()
        .run(&proptest::collection::vec(extreme(), 6), |m| {
            let f = FlowState {
                nu: m[0],
                temperature: m[1],
                slip: [m[2], m[3], m[4]],
                grad_u: Some([[m[5], 0.0, 0.0], [0.0; 3], [0.0; 3]]),
            };
            let ok = f.validate().is_ok();
            let expect = m[0].is_finite()
                && (0.0..1.0).contains(&m[0])
                && m[1].is_finite()
                && m[1] > 0.0
                && m[1] <= 1e150
                && m[2..6].iter().all(|x| x.is_finite() && x.abs() <= 1e150);
            prop_assert_eq!(ok, expect);
            Ok(())
        })
        .unwrap();
}
