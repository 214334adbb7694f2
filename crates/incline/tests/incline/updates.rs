//! Cheap model updates (`Model::with_phi`, `Model::with_holdup`) give the model a rebuild from
//! the edited scene would give, bit for bit.

use incline::scene::StatisticalVibration;
use incline::{InclineError, Model, Scene};
use std::f64::consts::FRAC_PI_6;

fn incline_scene(phi: f64, m_t: f64) -> Scene {
    Scene::simple(0.9, 0.9, FRAC_PI_6, StatisticalVibration::default(), phi, m_t)
}

fn w_tops(model: &Model) -> Vec<f64> {
    model
        .solve()
        .expect("steady flows")
        .solutions
        .iter()
        .map(|s| s.scalars.w_top)
        .collect()
}

#[test]
fn with_phi_equals_a_rebuilt_model() {
    let base = Model::new(&incline_scene(13.0, 6.6)).unwrap();
    for phi in [13.5, 14.0, 0.0] {
        let updated = base.with_phi(phi).unwrap();
        let rebuilt = Model::new(&incline_scene(phi, 6.6)).unwrap();
        assert_eq!(updated.scene(), rebuilt.scene());
        assert_eq!(updated.trig(), rebuilt.trig());
        assert_eq!(updated.is_horizontal(), phi == 0.0);
        // (An unvibrated horizontal bed has no steady state: no energy supply.)
        if phi > 0.0 {
            assert_eq!(w_tops(&updated), w_tops(&rebuilt), "phi = {phi}");
        }
    }
    for bad in [-1.0, 45.5, f64::NAN] {
        assert!(matches!(
            base.with_phi(bad),
            Err(InclineError::OutOfRange {
                key: "flow.phi_deg",
                ..
            })
        ));
    }
}

#[test]
fn with_holdup_equals_a_rebuilt_model() {
    let base = Model::new(&incline_scene(13.5, 6.6)).unwrap();
    let updated = base.with_holdup(5.0).unwrap();
    let rebuilt = Model::new(&incline_scene(13.5, 5.0)).unwrap();
    assert_eq!(updated.scene(), rebuilt.scene());
    assert_eq!(updated.target(), rebuilt.target());
    assert_eq!(w_tops(&updated), w_tops(&rebuilt));
    // From a w_top-prescribed scene: the hold-up replaces it.
    let mut top = incline_scene(13.5, 1.0);
    top.flow.m_t = None;
    top.flow.w_top = Some(0.3);
    let from_top = Model::new(&top).unwrap().with_holdup(5.0).unwrap();
    assert_eq!(w_tops(&from_top), w_tops(&rebuilt));
    for bad in [0.0, -1.0, 1e4, f64::INFINITY] {
        assert!(matches!(
            base.with_holdup(bad),
            Err(InclineError::OutOfRange { key: "flow.m_t", .. })
        ));
    }
}

/// `InclineError` is returned by value from every right-hand-side evaluation of the column:
/// it stays at 64 bytes (it grew to 72 when a solver error variant carried vectors inline,
/// +4 % instructions per solve).
#[test]
fn incline_error_stays_small() {
    assert!(
        std::mem::size_of::<InclineError>() <= 64,
        "{} bytes",
        std::mem::size_of::<InclineError>()
    );
}
