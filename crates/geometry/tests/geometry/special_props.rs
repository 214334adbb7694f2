//! Seeded property tests of the constructors and evaluations (no panics; valid → finite;
//! invalid → typed error naming the parameter). `proptest` with a fixed-seed ChaCha runner
//! keeps them deterministic.

use geometry::BumpyWall;
use geometry::GeometryError;
use geometry::special::{Cap, R_MAX};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// SplitMix64 (Steele, Lea & Flood 2014), seeded. Kept for the random grid of
/// `special_quadrature` (an accuracy test, not a bad-input test).
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}

const PI2: f64 = std::f64::consts::FRAC_PI_2;

/// Bounds and their neighbours, denormals, ±0, tiny/huge, ±∞, NaN.
const SPECIALS: [f64; 21] = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-300,
    1e300,
    -1e300,
    f64::MIN_POSITIVE,
    1.0,
    -1.0,
    -1.0 + f64::EPSILON / 2.0,
    -1.0 + 1e-15,
    PI2,
    PI2 + 1e-16,
    f64::MAX,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    R_MAX,
    1e-6,
    0.5,
];

/// A runner with `cases` cases and a fixed ChaCha seed: the same inputs on every run.
fn runner(cases: u32, seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// Extreme and random doubles, a quarter each: a special value; any bit pattern (every NaN
/// payload, denormals, ±∞); a special value moved by −2..=2 ulp (both sides of every bound,
/// −1 ± ulp); a uniform value in (−2, 2) scaled by 10^(−20..19).
fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        select(&SPECIALS[..]),
        any::<u64>().prop_map(f64::from_bits),
        (select(&SPECIALS[..]), -2i64..=2)
            .prop_map(|(s, k)| f64::from_bits((s.to_bits() as i64).wrapping_add(k) as u64)),
        (-2.0..2.0f64, -20i32..20).prop_map(|(u, e)| u * 10f64.powi(e)),
    ]
}

fn finite(f: &geometry::CapFunctions) -> bool {
    [
        f.i, f.j, f.k, f.h, f.x, f.y, f.t_tan, f.t_norm, f.k_scale, f.h_scale,
    ]
    .iter()
    .all(|v| v.is_finite())
}

#[test]
fn cap_and_functions_never_panic() {
    runner(20_000, 42)
        .run(&(nasty(), nasty()), |(theta, r)| {
            match Cap::new(theta) {
                Ok(cap) => {
                    prop_assert!(theta > 0.0 && theta <= PI2, "θ={theta:e} accepted");
                    match cap.functions(r) {
                        Ok(f) => {
                            prop_assert!(r > -1.0 && r <= R_MAX, "R={r:e} accepted");
                            prop_assert!(finite(&f), "θ={theta:e} R={r:e}: {f:?}");
                            // One-signed integrands keep their signs (docs: Q-identities).
                            prop_assert!(
                                f.i >= 0.0 && f.j <= 0.0 && f.x <= 0.0 && f.y >= 0.0,
                                "θ={theta:e} R={r:e}: {f:?}"
                            );
                            prop_assert!(f.t_tan >= 0.0 && f.t_norm >= 0.0, "θ={theta:e} R={r:e}: {f:?}");
                        }
                        Err(e) => {
                            prop_assert!(!(r > -1.0 && r <= R_MAX), "R={r:e} rejected");
                            prop_assert!(
                                matches!(e, GeometryError::OutOfRange { name: "R", .. }),
                                "R={r:e}: {e:?}"
                            );
                        }
                    }
                }
                Err(e) => {
                    prop_assert!(!(theta > 0.0 && theta <= PI2), "θ={theta:e} rejected");
                    prop_assert!(
                        matches!(e, GeometryError::OutOfRange { name: "theta", .. }),
                        "θ={theta:e}: {e:?}"
                    );
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn bumpy_wall_constructors_never_panic() {
    // Half the sphere triples are extreme (|nasty|), half the admissible-looking d = σ = 1
    // with s ∈ [0, 1) (both sides of the flat-wall limit s = √3 − 1).
    let spheres = prop_oneof![
        (nasty(), nasty(), nasty()).prop_map(|(d, s, sigma)| (d.abs(), s.abs(), sigma.abs())),
        (Just(1.0), 0.0..1.0f64, Just(1.0)),
    ];
    runner(20_000, 7)
        .run(&(spheres, nasty(), nasty()), |((d, s, sigma), t, q)| {
            match BumpyWall::from_spheres(d, s, sigma) {
                Ok(w) => {
                    let th = w.theta();
                    prop_assert!(
                        th > 0.0 && th <= PI2 && w.sigma_bar_over_sigma().is_finite(),
                        "d={d:e} s={s:e} σ={sigma:e}: θ={th:e}"
                    );
                    prop_assert!(w.cap().functions(0.5).is_ok());
                }
                Err(e) => prop_assert!(
                    matches!(
                        e,
                        GeometryError::OutOfRange {
                            name: "d" | "s" | "sigma" | "theta",
                            ..
                        }
                    ),
                    "d={d:e} s={s:e} σ={sigma:e}: {e:?}"
                ),
            }
            match BumpyWall::from_theta(t) {
                Ok(w) => {
                    prop_assert_eq!(w.theta().to_bits(), t.to_bits());
                    match w.with_sigma_bar_ratio(q) {
                        Ok(w) => prop_assert_eq!(w.sigma_bar_over_sigma().to_bits(), q.to_bits()),
                        Err(e) => {
                            prop_assert!(!(q > 0.5 && q.is_finite()), "ratio {q:e} rejected");
                            prop_assert!(
                                matches!(
                                    e,
                                    GeometryError::OutOfRange {
                                        name: "sigma_bar_over_sigma",
                                        ..
                                    }
                                ),
                                "ratio {q:e}: {e:?}"
                            );
                        }
                    }
                }
                Err(e) => {
                    prop_assert!(!(t > 0.0 && t <= PI2), "θ={t:e} rejected");
                    prop_assert!(
                        matches!(e, GeometryError::OutOfRange { name: "theta", .. }),
                        "θ={t:e}: {e:?}"
                    );
                }
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn bounds_are_exact() {
    assert!(Cap::new(PI2).is_ok());
    assert!(Cap::new(f64::from_bits(PI2.to_bits() + 1)).is_err());
    assert!(Cap::new(5e-324).is_ok());
    assert!(Cap::new(0.0).is_err());
    let cap = Cap::new(1.0).unwrap();
    let just_above = f64::from_bits((-1.0f64).to_bits() - 1);
    assert!(just_above > -1.0);
    assert!(finite(&cap.functions(just_above).unwrap()));
    assert!(cap.functions(-1.0).is_err());
    assert!(finite(&cap.functions(R_MAX).unwrap()));
    assert!(cap.functions(f64::from_bits(R_MAX.to_bits() + 1)).is_err());
    assert!(cap.functions(f64::NAN).is_err());
}
