//! The serde vibration spec: TOML form, defaults, unknown keys, and every error naming its
//! scene key (the spec lives at the scene key `vibration`).

use boundary::spec::{AxisMotion, HarmonicVibration, SpecError, StatisticalVibration, VibrationSpec};
use boundary::vibration::{Vibration, VibrationStats};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A scene fragment holding the spec at `vibration`, as every application does.
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Doc {
    #[serde(default)]
    vibration: VibrationSpec,
}

fn parse(text: &str) -> Result<VibrationSpec, toml::de::Error> {
    toml::from_str::<Doc>(text).map(|d| d.vibration)
}

fn axis(amplitude: f64) -> AxisMotion {
    AxisMotion {
        amplitude,
        multiple: 1,
        phase_deg: 0.0,
    }
}

fn harmonic() -> HarmonicVibration {
    HarmonicVibration {
        t: axis(0.1),
        n: AxisMotion {
            phase_deg: 90.0,
            ..axis(0.2)
        },
        tau: axis(0.0),
        omega: 30.0,
        sigma: 1.0,
        g: 9.81,
    }
}

#[test]
fn toml_form_defaults_and_round_trip() {
    let spec =
        parse("[vibration.statistical]\nalpha = 2.0\nvt2 = 1.5\nvn2 = 1.5\nvtau2 = 0.0\nzeta_deg = 180.0\n")
            .unwrap();
    let VibrationSpec::Statistical(s) = spec else {
        panic!("{spec:?}")
    };
    assert_eq!(
        (s.alpha, s.vt2, s.vn2, s.vtau2, s.zeta_deg),
        (2.0, 1.5, 1.5, 0.0, Some(180.0))
    );
    // b12 = V_t V_n cos ζ = −1.5, in units of σg: α² b12 = −6 (Fig. 4.16); the cosine of
    // π rounds to −1 exactly, so the product is exact up to one rounding of α²·1.5.
    let v = spec.to_vibration().unwrap();
    assert!(
        (v.b()[0][1] + 6.0).abs() <= 4.0 * f64::EPSILON * 6.0,
        "{}",
        v.b()[0][1]
    );
    // Defaults: isotropic fractions, no off-diagonal terms; no table at all is α = 0.
    let iso = parse("[vibration.statistical]\nalpha = 1.0\n").unwrap();
    assert_eq!(
        iso,
        VibrationSpec::Statistical(StatisticalVibration {
            alpha: 1.0,
            ..StatisticalVibration::default()
        })
    );
    assert_eq!(iso.to_vibration().unwrap(), Vibration::isotropic(1.0).unwrap());
    let none = parse("").unwrap();
    assert_eq!(none.to_vibration().unwrap(), Vibration::NONE);
    // A harmonic spec: multiples and phases default to 1 and 0.
    let h = parse(
        "[vibration.harmonic]\nomega = 30.0\nsigma = 1.0\ng = 9.81\n[vibration.harmonic.t]\namplitude = 0.1\n\
         [vibration.harmonic.n]\namplitude = 0.2\nphase_deg = 90.0\n[vibration.harmonic.tau]\namplitude = 0.0\n",
    )
    .unwrap();
    assert_eq!(h, VibrationSpec::Harmonic(harmonic()));
    // Both forms survive a TOML round trip.
    for spec in [spec, h, none] {
        let doc = Doc { vibration: spec };
        let back: Doc = toml::from_str(&toml::to_string(&doc).unwrap()).unwrap();
        assert_eq!(back, doc);
    }
}

#[test]
fn unknown_keys_and_forms_are_refused() {
    for (text, name) in [
        ("[vibration.statistical]\nalpha = 1.0\nv_t2 = 1.0\n", "v_t2"),
        ("[vibration.random]\nalpha = 1.0\n", "random"),
        (
            "[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\nfrequency = 2.0\n",
            "frequency",
        ),
    ] {
        let e = parse(text).unwrap_err().to_string();
        assert!(e.contains(&format!("`{name}`")), "{e}");
    }
}

fn key_of(e: &SpecError) -> &'static str {
    e.key()
}

/// Each bad value, with the scene key and the range the error must carry.
#[test]
fn every_error_names_its_key_and_range() {
    let stat = |f: &dyn Fn(&mut StatisticalVibration)| {
        let mut s = StatisticalVibration {
            alpha: 1.0,
            ..StatisticalVibration::default()
        };
        f(&mut s);
        VibrationSpec::Statistical(s)
    };
    let harm = |f: &dyn Fn(&mut HarmonicVibration)| {
        let mut h = harmonic();
        f(&mut h);
        VibrationSpec::Harmonic(h)
    };
    let cases: Vec<(VibrationSpec, &str, &str)> = vec![
        (
            stat(&|s| s.alpha = -1.0),
            "vibration.statistical.alpha",
            "[0, 1e150]",
        ),
        (
            stat(&|s| s.alpha = f64::NAN),
            "vibration.statistical.alpha",
            "[0, 1e150]",
        ),
        (
            stat(&|s| {
                s.vt2 = 3.5;
                s.vn2 = 0.0;
                s.vtau2 = -0.5;
            }),
            "vibration.statistical.vt2",
            "[0, 3]",
        ),
        (
            stat(&|s| {
                s.vt2 = 0.0;
                s.vn2 = 3.5;
                s.vtau2 = -0.5;
            }),
            "vibration.statistical.vn2",
            "[0, 3]",
        ),
        (
            stat(&|s| {
                s.vt2 = 0.0;
                s.vn2 = -0.5;
                s.vtau2 = 3.5;
            }),
            "vibration.statistical.vn2",
            "[0, 3]",
        ),
        (
            stat(&|s| {
                s.vt2 = 0.0;
                s.vn2 = 0.0;
                s.vtau2 = 3.5;
            }),
            "vibration.statistical.vtau2",
            "[0, 3]",
        ),
        (
            stat(&|s| s.vn2 = 2.0),
            "vibration.statistical.vt2 + vn2 + vtau2",
            "{3} (eq. (3.41))",
        ),
        (stat(&|s| s.b12 = f64::NAN), "vibration.statistical.b12", "finite"),
        (
            stat(&|s| s.b13 = f64::INFINITY),
            "vibration.statistical.b13",
            "finite",
        ),
        (stat(&|s| s.b23 = f64::NAN), "vibration.statistical.b23", "finite"),
        (
            stat(&|s| s.zeta_deg = Some(f64::NAN)),
            "vibration.statistical.zeta_deg",
            "finite",
        ),
        (
            stat(&|s| {
                s.zeta_deg = Some(30.0);
                s.b12 = 0.5;
            }),
            "vibration.statistical.b12, vibration.statistical.zeta_deg",
            "give at most one",
        ),
        (
            stat(&|s| s.b12 = 1.5),
            "vibration.statistical.b12",
            "not positive semidefinite",
        ),
        (harm(&|h| h.omega = 0.0), "vibration.harmonic.omega", "(0, 1e150]"),
        (
            harm(&|h| h.sigma = -1.0),
            "vibration.harmonic.sigma",
            "(0, 1e150]",
        ),
        (harm(&|h| h.g = f64::NAN), "vibration.harmonic.g", "(0, 1e150]"),
        (
            harm(&|h| h.t.amplitude = -0.1),
            "vibration.harmonic.t.amplitude",
            "[0, 1e150]",
        ),
        (
            harm(&|h| h.n.amplitude = f64::NAN),
            "vibration.harmonic.n.amplitude",
            "[0, 1e150]",
        ),
        (
            harm(&|h| h.tau.amplitude = -1.0),
            "vibration.harmonic.tau.amplitude",
            "[0, 1e150]",
        ),
        (
            harm(&|h| h.t.phase_deg = f64::NAN),
            "vibration.harmonic.t.phase_deg",
            "finite",
        ),
        (
            harm(&|h| h.n.phase_deg = f64::INFINITY),
            "vibration.harmonic.n.phase_deg",
            "finite",
        ),
        (
            harm(&|h| h.tau.phase_deg = -f64::INFINITY),
            "vibration.harmonic.tau.phase_deg",
            "finite",
        ),
        (
            harm(&|h| h.t.multiple = 0),
            "vibration.harmonic.t.multiple",
            "integers >= 1",
        ),
        (
            harm(&|h| h.n.multiple = 0),
            "vibration.harmonic.n.multiple",
            "integers >= 1",
        ),
        (
            harm(&|h| h.tau.multiple = 0),
            "vibration.harmonic.tau.multiple",
            "integers >= 1",
        ),
    ];
    for (spec, key, range) in cases {
        let e = spec.to_vibration().expect_err(key);
        let msg = e.to_string();
        assert_eq!(key_of(&e), key, "{msg}");
        assert!(msg.contains(key) && msg.contains(range), "{key}: {msg}");
        if let SpecError::OutOfRange { range: r, .. } = e {
            assert_eq!(r, range, "{msg}");
        }
    }
    // A phase in degrees is reported in degrees.
    let e = harm(&|h| h.n.phase_deg = f64::INFINITY)
        .to_vibration()
        .unwrap_err();
    assert!(
        matches!(e, SpecError::OutOfRange { value, .. } if value == f64::INFINITY),
        "{e}"
    );
}

/// Seeded: for any statistical spec, `to_vibration` agrees with the boundary constructor on
/// success, and every error names a key under `vibration.statistical`.
#[test]
fn statistical_spec_matches_the_constructor() {
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 1000,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]),
    );
    let value = prop_oneof![
        -1.0f64..4.0,
        Just(0.0),
        Just(3.0),
        Just(f64::NAN),
        Just(f64::INFINITY)
    ];
    let strategy = (
        0.0f64..3.0,
        value.clone(),
        value.clone(),
        value.clone(),
        value,
        proptest::option::of(-360.0f64..360.0),
    );
    runner
        .run(&strategy, |(alpha, vt2, vn2, b12, b13, zeta)| {
            let vtau2 = 3.0 - vt2 - vn2;
            let s = StatisticalVibration {
                alpha,
                vt2,
                vn2,
                vtau2,
                b12: if zeta.is_some() { 0.0 } else { b12 },
                b13,
                b23: 0.0,
                zeta_deg: zeta,
            };
            match VibrationSpec::Statistical(s).to_vibration() {
                Ok(v) => {
                    let direct = Vibration::from_statistics(VibrationStats {
                        b12: s.b12().unwrap(),
                        b13,
                        ..VibrationStats::diagonal(alpha, vt2, vn2, vtau2)
                    })
                    .map(|d| *d.b());
                    prop_assert_eq!(Ok(*v.b()), direct);
                }
                Err(e) => prop_assert!(e.key().starts_with("vibration.statistical."), "{}", e),
            }
            Ok(())
        })
        .unwrap();
}
