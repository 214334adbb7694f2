//! Seeded random and extreme inputs to every public constructor and evaluation of the sieve
//! module: valid input gives finite output, invalid input a typed error, nothing panics.
//! `proptest` with a fixed-seed ChaCha runner keeps the inputs the same on every run.

use geometry::GeometryError;
use geometry::quad::Quadrature;
use geometry::sieve::reference::{accessible_length, contact_measure_by_mc, open_area_fraction_by_mc};
use geometry::sieve::{Fibre, SieveMesh, moment};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;

/// Special values: ±0, denormals, tiny/huge, MAX, NaN, ±∞, O(1) values, ±π/2 and their
/// neighbouring doubles (the bound of `half_length` and `accessible`).
const SPECIAL: &[f64] = &[
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    1e300,
    -1e300,
    f64::MAX,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1.0,
    -1.0,
    0.5,
    2.0,
    FRAC_PI_2,
    -FRAC_PI_2,
    f64::from_bits(FRAC_PI_2.to_bits() + 1),
    f64::from_bits(FRAC_PI_2.to_bits() - 1),
    -f64::from_bits(FRAC_PI_2.to_bits() + 1),
];

/// A third each: a special value; log-uniform magnitude 1e-320..1e308 (a quarter negative);
/// an O(1) value in [−0.5, 2.5).
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        select(SPECIAL),
        (-320.0..308.0f64, 0u8..4).prop_map(|(e, sign)| {
            let mag = 10f64.powf(e);
            if sign == 0 { -mag } else { mag }
        }),
        -0.5..2.5f64,
    ]
}

fn is_typed(e: &GeometryError) -> bool {
    matches!(e, GeometryError::OutOfRange { .. })
}

#[test]
fn random_and_extreme_inputs_never_panic_and_stay_finite() {
    const CASES: u32 = 6000;
    let quad = Quadrature::default();
    let valid_species = Cell::new(0usize);
    // (S_t, S_τ, σ, which of σ/S_t/S_τ is used as σ, per-fibre (position, φ)).
    let inputs = (
        value(),
        value(),
        value(),
        0u8..7,
        proptest::array::uniform2((value(), value())),
    );
    TestRunner::new_with_rng(
        Config {
            cases: CASES,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[0x51; 32]),
    )
    .run(&inputs, |(a, b, sigma, pick, pos_phi)| {
        // Two cases in seven put σ exactly on a spacing.
        let sigma = match pick {
            0 => a,
            1 => b,
            _ => sigma,
        };
        let ok = |x: f64| x.is_finite() && x > 0.0;
        let mesh = match SieveMesh::new(a, b) {
            Ok(m) => {
                prop_assert!(ok(a) && ok(b), "{a} {b} accepted");
                m
            }
            Err(e) => {
                prop_assert!(!(ok(a) && ok(b)) && is_typed(&e), "{a} {b}: {e:?}");
                return Ok(());
            }
        };
        prop_assert_eq!(SieveMesh::from_ratios(a, b), Ok(mesh));
        let sp = match mesh.species(sigma) {
            Ok(sp) => sp,
            Err(e) => {
                prop_assert!(is_typed(&e), "{e:?}");
                prop_assert!(
                    !ok(sigma) || !(sigma / a).is_finite() || !(sigma / b).is_finite(),
                    "{a} {b} {sigma}"
                );
                return Ok(());
            }
        };
        valid_species.set(valid_species.get() + 1);
        let ctx = format!("S_t={a:e} S_tau={b:e} sigma={sigma:e}");
        prop_assert!(sp.r_t().is_finite() && sp.r_tau().is_finite(), "{ctx}");
        let oa = sp.open_area_fraction();
        prop_assert!((0.0..=1.0).contains(&oa), "{ctx}: open area {oa}");
        prop_assert_eq!(sp.can_pass(), sigma < a && sigma < b, "{}", ctx);
        let pm = sp.phi_max();
        prop_assert!(pm > 0.0 && pm <= FRAC_PI_2, "{ctx}: φ_max {pm}");
        prop_assert!(
            sp.sin_phi_max() > 0.0 && sp.sin_phi_max() <= 1.0,
            "{ctx}: sin φ_max {}",
            sp.sin_phi_max()
        );
        for (f, (pos, phi)) in Fibre::ALL.into_iter().zip(pos_phi) {
            let k = sp.constants(f);
            for v in [k.c0, k.c1, k.c2] {
                prop_assert!(v.is_finite() && v >= 0.0, "{ctx}: constants {k:?}");
            }
            prop_assert!(
                sp.prefactor(f).is_finite() && sp.weight_ratio(f).is_finite(),
                "{ctx}"
            );
            for (n, m) in [(0, 0), (1, 0), (3, 0), (1, 2), (2, 2), (32, 31)] {
                match sp.weighted_moment(f, n, m) {
                    Ok(v) => {
                        prop_assert!(v.is_finite() && v >= 0.0, "{ctx}: moment {n} {m} = {v}")
                    }
                    Err(e) => prop_assert!(false, "{ctx}: moment {n} {m}: {e:?}"),
                }
            }
            prop_assert!(sp.weighted_moment(f, 0, 32).is_err(), "{ctx}");
            match sp.phi_integral(f, &quad, |p| p.cos()) {
                Ok(v) => prop_assert!(v.is_finite() && v >= 0.0, "{ctx}: phi_integral {v}"),
                Err(e) => prop_assert!(false, "{ctx}: phi_integral {e:?}"),
            }
            match sp.contact_measure(f, &quad, |p| (1.0 + 0.5 * p.cos().powi(2)).sqrt()) {
                Ok(v) => prop_assert!(v.is_finite() && v >= 0.0, "{ctx}: contact_measure {v}"),
                Err(e) => prop_assert!(false, "{ctx}: contact_measure {e:?}"),
            }
            match sp.phi_m(f, pos) {
                Ok(x) => prop_assert!(
                    pos.is_finite() && (0.0..=FRAC_PI_2).contains(&x),
                    "{ctx} position={pos:e}: φ_m {x}"
                ),
                Err(e) => prop_assert!(!pos.is_finite() && is_typed(&e), "{ctx} position={pos:e}: {e:?}"),
            }
            match sp.half_length(f, phi) {
                Ok(x) => prop_assert!(
                    phi.abs() <= FRAC_PI_2 && x.is_finite() && x >= 0.0,
                    "{ctx} phi={phi:e}: t_max {x}"
                ),
                Err(e) => prop_assert!(
                    (phi.is_nan() || phi.abs() > FRAC_PI_2) && is_typed(&e),
                    "{ctx} phi={phi:e}: {e:?}"
                ),
            }
            let w = sp.weight(f, phi);
            prop_assert!((0.0..=1.0).contains(&w), "{ctx} phi={phi:e}: weight {w}");
            if sp.accessible(f, pos, phi) {
                prop_assert!(
                    pos.is_finite() && phi.abs() < FRAC_PI_2,
                    "{ctx}: accessible at position={pos:e} phi={phi:e}"
                );
            }
            // Contact at the hole centre straight above the fibre is always accessible.
            prop_assert!(sp.accessible(f, 0.5 * mesh.along_spacing(f), 0.0), "{ctx}");
        }
        let sw = sp.swapped();
        prop_assert_eq!(sw.constants(Fibre::T), sp.constants(Fibre::Tau), "{}", ctx);
        Ok(())
    })
    .unwrap();
    // The generator must reach the evaluations often enough to test them (~1/4 of cases).
    let valid = valid_species.get();
    assert!(valid > 500, "too few valid species drawn: {valid} of {CASES}");
}

#[test]
fn invalid_counts_and_angles_are_typed_errors() {
    let sp = SieveMesh::new(1.2, 0.9).unwrap().species(1.0).unwrap();
    for bad in [0usize, 2_000_000_000] {
        assert!(matches!(
            accessible_length(&sp, Fibre::T, 0.1, bad),
            Err(GeometryError::OutOfRange { name: "cells", .. })
        ));
        assert!(matches!(
            contact_measure_by_mc(&sp, Fibre::T, |_| 1.0, bad, 1),
            Err(GeometryError::OutOfRange { name: "samples", .. })
        ));
        assert!(open_area_fraction_by_mc(&sp, bad, 1).is_err());
    }
    for a in [f64::NAN, f64::INFINITY, -1e-300, 2.0] {
        assert!(matches!(
            moment(1, 1, a),
            Err(GeometryError::OutOfRange { name: "a", .. })
        ));
    }
    assert!(matches!(
        sp.half_length(Fibre::Tau, f64::NAN),
        Err(GeometryError::OutOfRange { name: "phi", .. })
    ));
    assert!(matches!(
        sp.phi_m(Fibre::T, f64::INFINITY),
        Err(GeometryError::OutOfRange { name: "position", .. })
    ));
    assert!(matches!(
        SieveMesh::new(f64::NAN, 1.0),
        Err(GeometryError::OutOfRange { name: "S_t", .. })
    ));
    assert!(matches!(
        SieveMesh::new(1.0, -0.0),
        Err(GeometryError::OutOfRange { name: "S_tau", .. })
    ));
    assert!(matches!(
        SieveMesh::from_ratios(0.0, 1.0),
        Err(GeometryError::OutOfRange { name: "Delta_t", .. })
    ));
    assert!(matches!(
        SieveMesh::new(1e-300, 1.0).unwrap().species(1e300),
        Err(GeometryError::OutOfRange { name: "sigma", .. })
    ));
    assert!(!sp.accessible(Fibre::T, f64::NAN, 0.1));
    assert!(!sp.accessible(Fibre::T, 0.5, f64::NAN));
    assert!(!sp.accessible(Fibre::T, 0.5, FRAC_PI_2));
}
