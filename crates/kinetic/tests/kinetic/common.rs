//! Reference implementations written directly from the printed formulas (ν > 0 only) and a
//! central-difference helper with an a-priori error estimate.

use std::f64::consts::{PI, SQRT_2};

pub const EPS: f64 = f64::EPSILON;

/// The ν_m values every grid is run for.
pub const NU_MS: [f64; 4] = [0.65, 0.3, 0.9, 0.999];

/// Solid fractions as fractions of ν_m, from dilute to 1e-6 short of packing.
pub const NU_FRACTIONS: [f64; 12] = [
    1e-8,
    1e-5,
    1e-3,
    0.01,
    0.1,
    0.3,
    0.5,
    0.7,
    0.9,
    0.99,
    0.999,
    1.0 - 1e-6,
];

/// G(ν) of eq. (2.9) as printed.
pub fn g_ref(nu: f64, nu_m: f64) -> f64 {
    nu / (1.0 - nu / nu_m).powf(2.5 * nu_m)
}
/// 𝔽 = 1 + 1/(4G), eq. (2.10).
pub fn f_ref(nu: f64, nu_m: f64) -> f64 {
    1.0 + 1.0 / (4.0 * g_ref(nu, nu_m))
}
/// E = 1 + π[1 + 5/(8G)]²/12, eq. (2.10).
pub fn e_ref(nu: f64, nu_m: f64) -> f64 {
    let x = 1.0 + 5.0 / (8.0 * g_ref(nu, nu_m));
    1.0 + PI * x * x / 12.0
}
/// 𝓜 = 1 + 9π[1 + 5/(12G)]²/32, eq. (2.11).
pub fn m_ref(nu: f64, nu_m: f64) -> f64 {
    let y = 1.0 + 5.0 / (12.0 * g_ref(nu, nu_m));
    1.0 + 9.0 * PI * y * y / 32.0
}
/// A = π[1 + 5/(8G)]/(12√2), eq. (3.12) in the corrected reading.
pub fn a_ref(nu: f64, nu_m: f64) -> f64 {
    PI * (1.0 + 5.0 / (8.0 * g_ref(nu, nu_m))) / (12.0 * SQRT_2)
}

/// A central difference and a bound on its error.
#[derive(Debug, Clone, Copy)]
pub struct Fd {
    pub d: f64,
    pub tol: f64,
}

/// Central difference D(h) = (f(x+h) − f(x−h))/(x+h − (x−h)) with the error rule
///   tol = 2·(|D(h) − D(2h)|/3 + 32·ε·max|f|/h),
/// i.e. the Richardson estimate of the O(h²) truncation error (D(h) − D(2h) = −3ch² + …)
/// plus round-off for values carrying up to 32 ulp each (the reference functions are a
/// few tens of flops including a powf), doubled because both parts are estimates.
pub fn central(f: impl Fn(f64) -> f64, x: f64, h: f64) -> Fd {
    let (xp, xm) = (x + h, x - h);
    let (xp2, xm2) = (x + 2.0 * h, x - 2.0 * h);
    let (fp, fm, fp2, fm2) = (f(xp), f(xm), f(xp2), f(xm2));
    let d1 = (fp - fm) / (xp - xm);
    let d2 = (fp2 - fm2) / (xp2 - xm2);
    let fmax = fp.abs().max(fm.abs()).max(fp2.abs()).max(fm2.abs());
    let trunc = (d1 - d2).abs() / 3.0;
    let round = 32.0 * EPS * fmax / h;
    Fd {
        d: d1,
        tol: 2.0 * (trunc + round),
    }
}

/// The FD step at ν: ε^{1/3} times the distance to the nearer singularity (ν = 0 for the
/// 1/G terms, ν_m for the packing singularity), so that ν ± 2h stays inside (0, ν_m).
pub fn step(nu: f64, nu_m: f64) -> f64 {
    EPS.cbrt() * nu.min(nu_m - nu)
}
