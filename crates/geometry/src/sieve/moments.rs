//! Closed-form trigonometric moments `∫_0^a cos^n φ sin^m φ dφ`, the building blocks of the
//! isotropic sieve closed forms, eqs. (5.33), (5.36)–(5.39).
//!
//! Evaluated as the scaled moment `Ĩ(n, m) = I(n, m)/sin^{m+1} a`, which is O(1) for every
//! `a ∈ (0, π/2]` (→ 1/(m+1) as a → 0), so tiny φ_max (σ ≫ S) neither underflows nor
//! cancels:
//! * n is reduced by the positive (stable) recurrence
//!   `Ĩ(n,m) = cos^{n−1}a/(n+m) + (n−1)/(n+m) Ĩ(n−2,m)`, down to `Ĩ(1,m) = 1/(m+1)` or `Ĩ(0,m)`;
//! * `Ĩ(0,m)` for `sin a ≤ 0.9` from the all-positive series
//!   `∫_0^s x^m (1−x²)^{−1/2} dx = Σ_k C(2k,k)4^{−k} s^{m+2k+1}/(m+2k+1)`, otherwise by
//!   `Ĩ(0,m) = [(m−1) Ĩ(0,m−2) − cos a]/(m sin²a)` from `Ĩ(0,0) = a/sin a`,
//!   `Ĩ(0,1) = 1/(1 + cos a)` (amplification ≤ 0.81^{−16} ≈ 30 at m = 32).

use crate::GeometryError;
use std::f64::consts::FRAC_PI_2;

/// Largest exponent `n` or `m` accepted by [`moment`].
pub const MAX_MOMENT_ORDER: u32 = 32;

pub(crate) fn powi(x: f64, k: u32) -> f64 {
    // k ≤ MAX_MOMENT_ORDER + 1, so the cast is lossless.
    x.powi(k as i32)
}

fn order_error(name: &'static str, value: u32) -> GeometryError {
    GeometryError::OutOfRange {
        name,
        value: f64::from(value),
        range: "0 ..= 32 (MAX_MOMENT_ORDER)",
    }
}

/// `∫_0^a cos^n φ sin^m φ dφ` in closed form (reduction formulas), for `a ∈ [0, π/2]` and
/// `n, m ≤` [`MAX_MOMENT_ORDER`]. Used by the isotropic forms of eqs. (5.33), (5.36)–(5.39).
///
/// ```
/// use geometry::sieve::moment;
/// // ∫_0^{π/2} cos³φ dφ = 2/3
/// assert!((moment(3, 0, std::f64::consts::FRAC_PI_2).unwrap() - 2.0 / 3.0).abs() < 1e-15);
/// ```
pub fn moment(n: u32, m: u32, a: f64) -> Result<f64, GeometryError> {
    if !(0.0..=FRAC_PI_2).contains(&a) {
        return Err(GeometryError::OutOfRange {
            name: "a",
            value: a,
            range: "[0, π/2]",
        });
    }
    let (s, c) = a.sin_cos();
    Ok(powi(s, m + 1) * scaled_moment_sc(n, m, a, s, c.max(0.0))?)
}

/// `Ĩ(n, m) = I(n, m, a)/s^{m+1}` with `s = sin a` (cos a from s, accurate when s is primary).
pub(crate) fn scaled_moment(n: u32, m: u32, a: f64, s: f64) -> Result<f64, GeometryError> {
    let c = ((1.0 - s) * (1.0 + s)).max(0.0).sqrt();
    scaled_moment_sc(n, m, a, s, c)
}

fn scaled_moment_sc(n: u32, m: u32, a: f64, s: f64, c: f64) -> Result<f64, GeometryError> {
    if n > MAX_MOMENT_ORDER {
        return Err(order_error("n", n));
    }
    if m > MAX_MOMENT_ORDER {
        return Err(order_error("m", m));
    }
    let mf = f64::from(m);
    // Ĩ(1, m) = 1/(m+1) exactly; Ĩ(0, m) → 1/(m+1) as a → 0.
    let mut v = if !n.is_multiple_of(2) || s == 0.0 {
        1.0 / (mf + 1.0)
    } else {
        scaled_sin_moment(m, a, s, c)
    };
    let mut k = 2 + n % 2;
    while k <= n {
        let kf = f64::from(k);
        v = powi(c, k - 1) / (kf + mf) + (kf - 1.0) / (kf + mf) * v;
        k += 2;
    }
    Ok(v)
}

/// `Ĩ(0, m) = ∫_0^a sin^m φ dφ / s^{m+1}`.
fn scaled_sin_moment(m: u32, a: f64, s: f64, c: f64) -> f64 {
    let mf = f64::from(m);
    if s <= 0.9 {
        let s2 = s * s;
        let mut b = 1.0; // C(2k,k)/4^k
        let mut p = 1.0; // s^{2k}
        let mut sum = 0.0;
        // 0.81^k/√k < 1e-17 by k ≈ 180; 400 bounds the loop.
        for k in 0..400u32 {
            let kf = f64::from(k);
            let term = b * p / (mf + 2.0 * kf + 1.0);
            sum += term;
            if term <= 0.5 * f64::EPSILON * sum {
                break;
            }
            b *= (2.0 * kf + 1.0) / (2.0 * kf + 2.0);
            p *= s2;
        }
        sum
    } else {
        let s2 = s * s;
        let mut even = a / s; // Ĩ(0,0)
        let mut odd = 1.0 / (1.0 + c); // Ĩ(0,1)
        let mut j = 2;
        while j <= m {
            let jf = f64::from(j);
            if j.is_multiple_of(2) {
                even = ((jf - 1.0) * even - c) / (jf * s2);
            } else {
                odd = ((jf - 1.0) * odd - c) / (jf * s2);
            }
            j += 1;
        }
        if m.is_multiple_of(2) { even } else { odd }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let h = FRAC_PI_2;
        // Wallis and elementary values.
        assert!((moment(0, 0, h).unwrap() - h).abs() < 4.0 * f64::EPSILON);
        assert!((moment(0, 2, h).unwrap() - h / 2.0).abs() < 4.0 * f64::EPSILON);
        assert!((moment(1, 3, h).unwrap() - 0.25).abs() < 4.0 * f64::EPSILON);
        assert!((moment(2, 2, h).unwrap() - h / 8.0).abs() < 4.0 * f64::EPSILON);
        assert_eq!(moment(4, 4, 0.0).unwrap(), 0.0);
        assert!(moment(0, 0, -0.1).is_err());
        assert!(moment(33, 0, 0.1).is_err());
    }
}
