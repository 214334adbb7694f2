//! Seeded random and extreme inputs to every public constructor and evaluation of the sieve
//! module: valid input gives finite output, invalid input a typed error, nothing panics.
//! (A hand-rolled SplitMix64 drives it: `proptest` is not a dev-dependency of this crate.)

use geometry::GeometryError;
use geometry::quad::Quadrature;
use geometry::sieve::reference::{accessible_length, contact_measure_by_mc, open_area_fraction_by_mc};
use geometry::sieve::{Fibre, SieveMesh, moment};
use std::f64::consts::FRAC_PI_2;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Special values a third of the time, otherwise log-uniform magnitudes 1e-320..1e308
    /// with random sign (a quarter negative) or O(1) values.
    fn value(&mut self) -> f64 {
        const SPECIAL: &[f64] = &[
            0.0,
            -0.0,
            5e-324,
            f64::MIN_POSITIVE,
            1e-300,
            1e300,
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
        ];
        match self.next() % 3 {
            0 => SPECIAL[(self.next() % SPECIAL.len() as u64) as usize],
            1 => {
                let mag = 10f64.powf(-320.0 + 628.0 * self.unit());
                if self.next().is_multiple_of(4) { -mag } else { mag }
            }
            _ => 3.0 * self.unit() - 0.5,
        }
    }
}

fn is_typed(e: &GeometryError) -> bool {
    matches!(e, GeometryError::OutOfRange { .. })
}

#[test]
fn random_and_extreme_inputs_never_panic_and_stay_finite() {
    let mut rng = Rng(0x51e7_e202);
    let quad = Quadrature::default();
    let mut valid_species = 0usize;
    for case in 0..6000 {
        let (a, b, sigma) = (rng.value(), rng.value(), rng.value());
        // Every so often put σ exactly on a spacing.
        let sigma = match case % 7 {
            0 => a,
            1 => b,
            _ => sigma,
        };
        let ok = |x: f64| x.is_finite() && x > 0.0;
        let mesh = match SieveMesh::new(a, b) {
            Ok(m) => {
                assert!(ok(a) && ok(b));
                m
            }
            Err(e) => {
                assert!(!(ok(a) && ok(b)) && is_typed(&e), "{a} {b}: {e:?}");
                continue;
            }
        };
        assert_eq!(SieveMesh::from_ratios(a, b).unwrap(), mesh);
        let sp = match mesh.species(sigma) {
            Ok(sp) => sp,
            Err(e) => {
                assert!(is_typed(&e));
                assert!(
                    !ok(sigma) || !(sigma / a).is_finite() || !(sigma / b).is_finite(),
                    "{a} {b} {sigma}"
                );
                continue;
            }
        };
        valid_species += 1;
        let ctx = format!("S_t={a:e} S_tau={b:e} sigma={sigma:e}");
        assert!(sp.r_t().is_finite() && sp.r_tau().is_finite(), "{ctx}");
        let oa = sp.open_area_fraction();
        assert!((0.0..=1.0).contains(&oa), "{ctx}: open area {oa}");
        assert_eq!(sp.can_pass(), sigma < a && sigma < b);
        let pm = sp.phi_max();
        assert!(pm > 0.0 && pm <= FRAC_PI_2, "{ctx}: φ_max {pm}");
        assert!(sp.sin_phi_max() > 0.0 && sp.sin_phi_max() <= 1.0);
        for f in Fibre::ALL {
            let k = sp.constants(f);
            for v in [k.c0, k.c1, k.c2] {
                assert!(v.is_finite() && v >= 0.0, "{ctx}: constants {k:?}");
            }
            assert!(sp.prefactor(f).is_finite() && sp.weight_ratio(f).is_finite());
            for (n, m) in [(0, 0), (1, 0), (3, 0), (1, 2), (2, 2), (32, 31)] {
                let v = sp.weighted_moment(f, n, m).unwrap();
                assert!(v.is_finite() && v >= 0.0, "{ctx}: moment {n} {m} = {v}");
            }
            assert!(sp.weighted_moment(f, 0, 32).is_err());
            let v = sp.phi_integral(f, &quad, |p| p.cos()).unwrap();
            assert!(v.is_finite() && v >= 0.0, "{ctx}: phi_integral {v}");
            let v = sp
                .contact_measure(f, &quad, |p| (1.0 + 0.5 * p.cos().powi(2)).sqrt())
                .unwrap();
            assert!(v.is_finite() && v >= 0.0, "{ctx}: contact_measure {v}");
            let (pos, phi) = (rng.value(), rng.value());
            match sp.phi_m(f, pos) {
                Ok(x) => assert!(
                    pos.is_finite() && (0.0..=FRAC_PI_2).contains(&x),
                    "{ctx}: φ_m {x}"
                ),
                Err(e) => assert!(!pos.is_finite() && is_typed(&e)),
            }
            match sp.half_length(f, phi) {
                Ok(x) => assert!(
                    phi.abs() <= FRAC_PI_2 && x.is_finite() && x >= 0.0,
                    "{ctx}: t_max {x}"
                ),
                Err(e) => assert!((phi.is_nan() || phi.abs() > FRAC_PI_2) && is_typed(&e)),
            }
            let w = sp.weight(f, phi);
            assert!((0.0..=1.0).contains(&w), "{ctx}: weight {w}");
            let acc = sp.accessible(f, pos, phi);
            if acc {
                assert!(pos.is_finite() && phi.abs() < FRAC_PI_2);
            }
            // Contact at the hole centre straight above the fibre is always accessible.
            assert!(sp.accessible(f, 0.5 * mesh.along_spacing(f), 0.0), "{ctx}");
        }
        let sw = sp.swapped();
        assert_eq!(sw.constants(Fibre::T), sp.constants(Fibre::Tau));
    }
    assert!(
        valid_species > 500,
        "too few valid species drawn: {valid_species}"
    );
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
