//! Every error variant, for every parameter name, on out-of-range input.

use kinetic::{JenkinsRichman, KineticError, Restitution};

fn name_of(r: Result<impl std::fmt::Debug, KineticError>) -> &'static str {
    match r {
        Err(KineticError::OutOfRange { name, .. }) => name,
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn out_of_range_names_the_parameter() {
    for bad in [
        0.0,
        -0.0,
        1.0,
        -0.1,
        1.5,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        assert_eq!(name_of(JenkinsRichman::new(bad)), "nu_m");
    }
    let cl = JenkinsRichman::default();
    for bad in [
        0.65,
        0.7,
        -1e-300,
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        -5e-324,
    ] {
        assert_eq!(name_of(cl.eval(bad)), "nu");
    }
    for bad in [0.0, -0.0, 1.0 + f64::EPSILON, -0.5, f64::NAN, f64::INFINITY] {
        assert_eq!(name_of(Restitution::new(bad)), "e");
    }
    let c = cl.eval(0.3).unwrap();
    let e = Restitution::new(0.9).unwrap();
    let nan = f64::NAN;
    assert_eq!(name_of(c.pressure(-1.0)), "w");
    assert_eq!(name_of(c.pressure(nan)), "w");
    assert_eq!(name_of(c.shear_stress(1.0, nan)), "du_dy");
    assert_eq!(name_of(c.shear_stress(f64::INFINITY, 1.0)), "w");
    assert_eq!(name_of(c.du_dy(1.0, f64::INFINITY)), "stress_ratio");
    assert_eq!(name_of(c.energy_flux(1.0, nan)), "dw_dy");
    assert_eq!(name_of(c.conductivity(-1e-300)), "temperature");
    assert_eq!(name_of(c.dissipation(-0.1, e)), "w");
    assert_eq!(name_of(c.chi_squared(e, nan)), "stress_ratio");
    assert_eq!(name_of(c.dnu_dy(0.0, 0.1, 1.0)), "w");
    assert_eq!(name_of(c.dnu_dy(1.0, nan, 1.0)), "H");
    assert_eq!(name_of(c.dnu_dy(1.0, 0.1, 1.0 + 1e-15)), "cos_phi");
    assert_eq!(name_of(c.dnu_dy(1.0, 0.1, -0.1)), "cos_phi");
    assert_eq!(name_of(c.dh_dy(1.0, 0.1, 0.5, e, nan)), "stress_ratio");
    assert_eq!(name_of(c.dh_dy(-1.0, 0.1, 0.5, e, 0.0)), "w");
    assert_eq!(name_of(c.dnu0_dy_sieve(0.0, 0.1)), "temperature");
    assert_eq!(name_of(c.dh0_dy_sieve(1.0, f64::NEG_INFINITY, e)), "H");
    // The message states the value and the allowed range.
    let msg = cl.eval(0.7).unwrap_err().to_string();
    assert!(msg.contains("nu = 0.7") && msg.contains("[0, nu_m)"), "{msg}");
}

#[test]
fn divergent_coefficients_at_zero_and_overflow() {
    let cl = JenkinsRichman::default();
    for nu in [0.0, -0.0, 5e-324, 1e-200] {
        let c = cl.eval(nu).unwrap();
        for (q, r) in [("F", c.f()), ("E", c.e()), ("M", c.m()), ("A", c.a())] {
            match r {
                Err(KineticError::Divergent { quantity, .. }) => assert_eq!(quantity, q),
                other => panic!("{q} at nu={nu}: expected Divergent, got {other:?}"),
            }
        }
        // The finite products are available and the relations are total.
        assert!(c.g_f().value.is_finite() && c.g2_e().value.is_finite());
        assert!(c.pressure(1.0).unwrap().is_finite());
        assert!(c.shear_stress(1.0, 1.0).unwrap() > 0.0);
    }
    // Small but representable ν: the coefficients themselves are fine.
    assert!(cl.eval(1e-100).unwrap().m().is_ok());
    let c = cl.eval(0.3).unwrap();
    assert!(matches!(
        c.pressure(1e300),
        Err(KineticError::Overflow { quantity: "P" })
    ));
    let msg = cl.eval(0.0).unwrap().e().unwrap_err().to_string();
    assert!(msg.contains("E diverges") && msg.contains("G^2*E"), "{msg}");
}
