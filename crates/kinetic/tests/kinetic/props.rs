//! Seeded property tests: random and extreme values (NaN, ±∞, ±0, denormals, 1e±300, values
//! one ulp either side of every bound) fed to every public constructor and evaluation.
//! Valid input ⇒ finite output; invalid ⇒ the typed error naming the parameter; no panics.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

use kinetic::{Coefficients, JenkinsRichman, KineticError, Restitution};

fn specials() -> Vec<f64> {
    vec![
        0.0,
        -0.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        1e-300,
        -1e-300,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN,
        1.0,
        -1.0,
        1.0_f64.next_down(),
        1.0_f64.next_up(),
        0.65,
        0.65_f64.next_down(),
        0.65_f64.next_up(),
        1e-154,
        1e-160,
    ]
}

fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::ANY,
        proptest::sample::select(specials()),
        -3.0..3.0_f64,
        (0.0..1.0_f64).prop_map(|u| 10f64.powf(-300.0 * u)),
    ]
}

/// ν relative to ν_m: arbitrary, inside, or at/next to either bound.
fn nu_for(nu_m: f64, sel: u8, u: f64, raw: f64) -> f64 {
    match sel % 9 {
        0 => raw,
        1 => u * nu_m,
        2 => nu_m.next_down(),
        3 => nu_m,
        4 => nu_m.next_up(),
        5 => 0.0,
        6 => -0.0,
        7 => 5e-324,
        _ => nu_m * (1.0 - u * 1e-12),
    }
}

fn config() -> Config {
    Config {
        cases: 4000,
        rng_seed: RngSeed::Fixed(0x006b_696e_6574_6963),
        failure_persistence: None,
        ..Config::default()
    }
}

fn ok_or_typed(r: Result<f64, KineticError>, allowed: &[&str]) -> Result<(), TestCaseError> {
    match r {
        Ok(v) => prop_assert!(v.is_finite(), "non-finite Ok({v})"),
        Err(KineticError::OutOfRange { name, .. }) => {
            prop_assert!(allowed.contains(&name), "unexpected name {name}")
        }
        Err(KineticError::Overflow { .. }) => {}
        Err(other) => prop_assert!(false, "unexpected error {other:?}"),
    }
    Ok(())
}

fn valid_w(w: f64) -> bool {
    w.is_finite() && w >= 0.0
}

fn check_coefficients(c: &Coefficients) -> Result<(), TestCaseError> {
    let vals = [
        c.nu(),
        c.g().value,
        c.g().slope,
        c.d2g(),
        c.g0().value,
        c.g0().slope,
        c.g_f().value,
        c.g_f().slope,
        c.g2_e().value,
        c.g2_e().slope,
        c.g2_m().value,
        c.g2_m().slope,
        c.g_a().value,
        c.g_a().slope,
        c.h().value,
        c.h().slope,
        c.inv_m(),
    ];
    for (i, v) in vals.iter().enumerate() {
        prop_assert!(v.is_finite(), "accessor {i} = {v} at nu = {}", c.nu());
    }
    // h > 0 everywhere: a = νG'/G > 0, c > 0 and (4G+1)(G²𝓜)·B is a quadratic in G with
    // positive coefficients. (h ≤ 1/2 is not general: for tiny ν_m, h → 1/(8G) ≫ 1 at packing.)
    prop_assert!(c.h().value > 0.0, "h = {}", c.h().value);
    for r in [c.f(), c.e(), c.m(), c.a()] {
        match r {
            Ok(v) => prop_assert!(v.value.is_finite() && v.slope.is_finite()),
            // Only where 1/G³ (in the slopes of E, 𝓜) or 1/G overflows: G < about 1e-103.
            Err(KineticError::Divergent { .. }) => prop_assert!(c.g().value < 1e-100),
            Err(other) => prop_assert!(false, "unexpected {other:?}"),
        }
    }
    Ok(())
}

#[test]
fn every_entry_point_is_total() {
    let strat = (
        prop_oneof![wild(), 0.0..1.0_f64, Just(1.0_f64.next_down()), Just(5e-324)],
        any::<u8>(),
        0.0..1.0_f64,
        wild(),
        (wild(), wild(), wild(), wild()),
        (wild(), prop_oneof![wild(), 0.0..=1.0_f64]),
    );
    let mut runner = TestRunner::new(config());
    runner
        .run(&strat, |(nu_m, sel, u, raw, (w, x, y, e_raw), (hh, cos_phi))| {
            let cl = JenkinsRichman::new(nu_m);
            prop_assert_eq!(cl.is_ok(), nu_m.is_finite() && nu_m > 0.0 && nu_m < 1.0);
            let Ok(cl) = cl else { return Ok(()) };
            let nu = nu_for(nu_m, sel, u, raw);
            let r = cl.eval(nu);
            prop_assert_eq!(r.is_ok(), nu.is_finite() && nu >= 0.0 && nu < nu_m, "nu = {}", nu);
            let Ok(c) = r else { return Ok(()) };
            check_coefficients(&c)?;
            let er = Restitution::new(e_raw);
            prop_assert_eq!(er.is_ok(), e_raw.is_finite() && e_raw > 0.0 && e_raw <= 1.0);
            let e = er.unwrap_or(Restitution::new(0.9).unwrap());
            ok_or_typed(c.pressure(w), &["w"])?;
            ok_or_typed(c.shear_stress(w, x), &["w", "du_dy"])?;
            ok_or_typed(c.du_dy(w, x), &["w", "stress_ratio"])?;
            ok_or_typed(c.energy_flux(w, x), &["w", "dw_dy"])?;
            ok_or_typed(c.conductivity(w), &["temperature"])?;
            ok_or_typed(c.dissipation(w, e), &["w"])?;
            ok_or_typed(c.chi_squared(e, y), &["stress_ratio"])?;
            ok_or_typed(c.dnu_dy(w, hh, cos_phi), &["w", "H", "cos_phi"])?;
            ok_or_typed(c.dnu0_dy_sieve(w, hh), &["temperature", "H"])?;
            ok_or_typed(
                c.dh_dy(w, hh, cos_phi, e, y),
                &["w", "H", "cos_phi", "stress_ratio"],
            )?;
            ok_or_typed(c.dh0_dy_sieve(w, hh, e), &["temperature", "H"])?;
            // Invalid w must be rejected, valid moderate inputs must succeed.
            if !valid_w(w) {
                prop_assert!(c.pressure(w).is_err());
            }
            let moderate = |v: f64| v.is_finite() && v.abs() <= 1e3;
            if moderate(w)
                && w >= 1e-3
                && moderate(x)
                && moderate(y)
                && moderate(hh)
                && (0.0..=1.0).contains(&cos_phi)
            {
                prop_assert!(c.pressure(w).is_ok());
                prop_assert!(c.shear_stress(w, x).is_ok());
                prop_assert!(c.energy_flux(w, x).is_ok());
                prop_assert!(c.dissipation(w, e).is_ok());
                prop_assert!(c.chi_squared(e, y).is_ok());
                prop_assert!(c.dnu_dy(w, hh, cos_phi).is_ok());
                prop_assert!(c.dh_dy(w, hh, cos_phi, e, y).is_ok());
                prop_assert!(c.dh0_dy_sieve(w, hh, e).is_ok());
            }
            Ok(())
        })
        .unwrap();
}

/// Dense sweep next to the packing singularity for several ν_m: everything finite.
#[test]
fn next_to_packing_everything_is_finite() {
    for nu_m in [1e-300, 1e-3, 0.3, 0.65, 0.9, 1.0_f64.next_down()] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        let mut nu = nu_m.next_down();
        for _ in 0..64 {
            let c = cl.eval(nu).unwrap();
            check_coefficients(&c).unwrap();
            assert!(
                c.dh_dy(1.0, 0.3, 1.0, Restitution::new(0.5).unwrap(), 0.4)
                    .unwrap()
                    .is_finite()
            );
            nu = nu.next_down();
        }
    }
}
