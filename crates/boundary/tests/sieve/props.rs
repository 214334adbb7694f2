//! Seeded property tests: valid input → finite rates, invalid → typed error, never a panic.

use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::{BoundaryError, FlowState, Vibration};
use geometry::sieve::SieveMesh;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e-300),
        Just(1e300),
        1e-8..1e8f64,
        0.1..10.0f64,
    ]
}

/// The error variants construction and evaluation may return.
fn typed(err: &BoundaryError) -> bool {
    matches!(
        err,
        BoundaryError::OutOfRange { .. }
            | BoundaryError::Geometry(_)
            | BoundaryError::NotRepresentable { .. }
    )
}

fn config() -> Config {
    Config {
        cases: 400,
        rng_seed: RngSeed::Fixed(20_261_213),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Construction and evaluation over random and extreme values (σ equal to a spacing,
    /// T tiny/huge, e at 0 and 1, NaN/∞).
    #[test]
    fn construction_and_evaluation_total(
        s_t in extreme(), s_tau in extreme(), sig_choice in 0usize..4, sigma_raw in extreme(),
        e in prop_oneof![Just(0.0), Just(1.0), Just(1.0 + 1e-12), Just(f64::NAN), 0.0..1.0f64],
        t in prop_oneof![Just(1e-300), Just(1e150), Just(f64::NAN), Just(0.0), 1e-6..1e6f64],
        alpha in prop_oneof![Just(0.0), Just(1e-100), Just(1e60), 0.0..10.0f64],
        vn2 in 0.0..3.0f64, split in 0.0..1.0f64,
        v in prop::array::uniform3(prop_oneof![Just(0.0), Just(1e100), Just(f64::NAN), -1.0..1.0f64]),
        g in prop_oneof![Just(None), Just(Some(1e100)), Just(Some(f64::INFINITY)), (-1.0..1.0f64).prop_map(Some)],
        lambda in prop_oneof![Just(0.0), Just(1e6), Just(2e6), Just(f64::NAN), 0.0..3.0f64],
    ) {
        // σ equal to a spacing is a branch boundary.
        let sigma = match sig_choice { 0 => s_t, 1 => s_tau, 2 => s_t.min(s_tau), _ => sigma_raw };
        let Ok(mesh) = SieveMesh::new(s_t, s_tau) else { return Ok(()); };
        let Ok(sp) = SieveSpecies::new(sigma, e) else {
            prop_assert!(!(sigma.is_finite() && (1e-6..=1e6).contains(&sigma) && e > 0.0 && e <= 1.0));
            return Ok(());
        };
        let rest = 3.0 - vn2;
        let stats = boundary::vibration::VibrationStats::diagonal(alpha, rest * split, vn2, rest * (1.0 - split));
        let vib = Vibration::from_statistics(stats).unwrap_or(Vibration::NONE);
        let sb = match SieveBoundary::new(mesh, &[sp], vib, DEFAULT_RULE) {
            Ok(sb) => sb,
            Err(err) => {
                prop_assert!(typed(&err));
                return Ok(());
            }
        };
        let flow = FlowState { nu: 0.3, temperature: t, slip: v, grad_u: g.map(|x| [[x; 3]; 3]) };
        match sb.evaluate(0, &flow, lambda) {
            Ok(r) => {
                for x in [r.mass_flux, r.energy_transport, r.energy_supply, r.dissipation]
                    .into_iter()
                    .chain(r.momentum_collisional)
                    .chain(r.momentum_transport)
                {
                    prop_assert!(x.is_finite());
                }
                prop_assert!(r.mass_flux >= 0.0 && r.dissipation.is_finite());
            }
            Err(err) => prop_assert!(typed(&err)),
        }
        prop_assert!(sb.evaluate(1, &flow, lambda).is_err());
    }
}
