//! The closure at a logit x = ln(ν/(ν_m − ν)) (`from_logit`, `eval_logit`) against its
//! definition and against `eval` at the same ν.

use kinetic::{JenkinsRichman, KineticError};

const EPS: f64 = f64::EPSILON;

fn grid() -> impl Iterator<Item = f64> {
    // −40 … 36 in steps of 0.37, plus 0 and the ends.
    (0..=206)
        .map(|k| -40.0 + 0.37 * f64::from(k))
        .chain([0.0, -40.0, 36.0])
}

/// ν + (ν_m − ν) = ν_m and ln(ν/(ν_m − ν)) = x, to a few ulps (scaled by |x| for the log).
#[test]
fn from_logit_inverts_the_logit() {
    for nu_m in [0.65, 0.5, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        for x in grid() {
            let (nu, gap) = cl.from_logit(x);
            assert!(
                ((nu + gap) - nu_m).abs() <= 2.0 * EPS * nu_m,
                "x {x}: {nu} + {gap}"
            );
            let back = (nu / gap).ln();
            assert!(
                (back - x).abs() <= 8.0 * EPS * x.abs().max(1.0),
                "x {x}: ln(nu/gap) = {back}"
            );
        }
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Where t = 1 − ν/ν_m is well conditioned from ν (x ≤ 0: t ≥ 1/2), `eval_logit(x)` equals
/// `eval(ν(x))` to a few dozen ulps in every coefficient; near packing (x > 0) `eval(ν)`
/// loses t to the rounding of ν, so there 1/g₀ is checked against t^{5ν_m/2} with t from the
/// exact gap: the ln/exp route agrees to a few ulps per unit of (5ν_m/2)|ln t|.
#[test]
fn eval_logit_matches_eval() {
    for nu_m in [0.65, 0.5, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        let p = 2.5 * nu_m;
        for x in grid() {
            let (nu, gap) = cl.from_logit(x);
            let a = cl.eval_logit(x).unwrap();
            assert_eq!(a.nu(), nu);
            let t = gap / nu_m;
            assert!(rel(a.t(), t) <= EPS, "x {x}");
            let tol_g0 = 16.0 * EPS * (1.0 + p * t.ln().abs());
            assert!(
                rel(a.g0().value, t.powf(-p)) <= tol_g0,
                "x {x}: g0 {} vs {}",
                a.g0().value,
                t.powf(-p)
            );
            if x <= 0.0 {
                let b = cl.eval(nu).unwrap();
                let tol = 64.0 * EPS;
                for (name, u, v) in [
                    ("G", a.g().value, b.g().value),
                    ("G'", a.g().slope, b.g().slope),
                    ("G''", a.d2g(), b.d2g()),
                    ("G²E", a.g2_e().value, b.g2_e().value),
                    ("G²M", a.g2_m().value, b.g2_m().value),
                    ("h", a.h().value, b.h().value),
                    ("h'", a.h().slope, b.h().slope),
                    ("1/M", a.inv_m(), b.inv_m()),
                ] {
                    let scale = v.abs().max(f64::MIN_POSITIVE);
                    assert!(((u - v) / scale).abs() <= tol, "x {x}: {name} {u} vs {v}");
                }
            }
        }
    }
}

/// NaN, ±∞ and an x where ν rounds to ν_m (above about 36.7) are refused, naming `x`.
#[test]
fn eval_logit_refuses_packing_and_non_finite() {
    let cl = JenkinsRichman::default();
    assert!(cl.eval_logit(36.0).is_ok());
    for bad in [37.0, 1e3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match cl.eval_logit(bad) {
            Err(KineticError::OutOfRange { name: "x", .. }) => {}
            other => panic!("x = {bad}: {other:?}"),
        }
    }
}

/// g₀ = t^{−5ν_m/2}: for ν_m = 0.65 (5ν_m/2 = 13/8) `eval` takes it from square roots, for other
/// ν_m from `powf`; both agree with `powf` to a few ulps at every t from 1 down to 1e-12
/// (rule: five correctly rounded operations, 8 ulps), in `eval` and in `eval_logit`.
#[test]
fn g0_by_square_roots_matches_powf() {
    for nu_m in [0.65, 0.64, 0.6] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        let p = 2.5 * nu_m;
        for k in 0..=240 {
            // t = 1 − ν/ν_m from 1 to 1e-12, log-spaced.
            let t = 10f64.powf(-12.0 * f64::from(k) / 240.0);
            let nu = nu_m * (1.0 - t);
            let t_exact = (nu_m - nu) / nu_m;
            let g0 = cl.eval(nu).unwrap().g0().value;
            let reference = t_exact.powf(-p);
            assert!(
                rel(g0, reference) <= 8.0 * EPS,
                "nu_m {nu_m}, t {t:e}: {g0} vs {reference}"
            );
        }
    }
}
