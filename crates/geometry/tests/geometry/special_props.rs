//! Seeded property tests of the constructors and evaluations (no panics; valid → finite;
//! invalid → typed error). A small SplitMix64 generator keeps them dependency-free.

use geometry::BumpyWall;
use geometry::GeometryError;
use geometry::special::{Cap, R_MAX};

/// SplitMix64 (Steele, Lea & Flood 2014), seeded.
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
    /// Extreme and random doubles: bounds' neighbours, denormals, ±inf, NaN, any bit pattern.
    pub fn nasty(&mut self, specials: &[f64]) -> f64 {
        match self.below(4) {
            0 => specials[self.below(specials.len() as u64) as usize],
            1 => f64::from_bits(self.next_u64()),
            2 => {
                let s = specials[self.below(specials.len() as u64) as usize];
                let k = self.below(5) as i64 - 2;
                f64::from_bits((s.to_bits() as i64).wrapping_add(k) as u64)
            }
            _ => self.uniform(-2.0, 2.0) * 10f64.powi(self.below(40) as i32 - 20),
        }
    }
}

const PI2: f64 = std::f64::consts::FRAC_PI_2;

fn specials() -> Vec<f64> {
    vec![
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
    let sp = specials();
    let mut rng = SplitMix(42);
    for _ in 0..20_000 {
        let theta = rng.nasty(&sp);
        let r = rng.nasty(&sp);
        match Cap::new(theta) {
            Ok(cap) => {
                assert!(theta > 0.0 && theta <= PI2);
                match cap.functions(r) {
                    Ok(f) => {
                        assert!(r > -1.0 && r <= R_MAX);
                        assert!(finite(&f), "θ={theta:e} R={r:e}: {f:?}");
                        // One-signed integrands keep their signs (docs: Q-identities).
                        assert!(f.i >= 0.0 && f.j <= 0.0 && f.x <= 0.0 && f.y >= 0.0);
                        assert!(f.t_tan >= 0.0 && f.t_norm >= 0.0);
                    }
                    Err(e) => {
                        assert!(!(r > -1.0 && r <= R_MAX), "R={r:e} rejected");
                        assert!(matches!(e, GeometryError::OutOfRange { name: "R", .. }));
                    }
                }
            }
            Err(e) => {
                assert!(!(theta > 0.0 && theta <= PI2), "θ={theta:e} rejected");
                assert!(matches!(e, GeometryError::OutOfRange { name: "theta", .. }));
            }
        }
    }
}

#[test]
fn bumpy_wall_constructors_never_panic() {
    let sp = specials();
    let mut rng = SplitMix(7);
    for _ in 0..20_000 {
        let (d, s, sigma) = (rng.nasty(&sp).abs(), rng.nasty(&sp).abs(), rng.nasty(&sp).abs());
        let (d, s, sigma) = if rng.below(2) == 0 {
            (d, s, sigma)
        } else {
            (1.0, rng.unit(), 1.0)
        };
        match BumpyWall::from_spheres(d, s, sigma) {
            Ok(w) => {
                let th = w.theta();
                assert!(th > 0.0 && th <= PI2 && w.sigma_bar_over_sigma().is_finite());
                assert!(w.cap().functions(0.5).is_ok());
            }
            Err(e) => assert!(matches!(e, GeometryError::OutOfRange { .. })),
        }
        let t = rng.nasty(&sp);
        match BumpyWall::from_theta(t) {
            Ok(w) => {
                assert_eq!(w.theta(), t);
                let q = rng.nasty(&sp);
                match w.with_sigma_bar_ratio(q) {
                    Ok(w) => assert_eq!(w.sigma_bar_over_sigma(), q),
                    Err(e) => {
                        assert!(!(q > 0.5 && q.is_finite()));
                        assert!(matches!(
                            e,
                            GeometryError::OutOfRange {
                                name: "sigma_bar_over_sigma",
                                ..
                            }
                        ));
                    }
                }
            }
            Err(e) => assert!(matches!(e, GeometryError::OutOfRange { name: "theta", .. })),
        }
    }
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
