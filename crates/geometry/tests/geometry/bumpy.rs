//! Bumpy-wall geometry, §3.2.

use geometry::{BumpyWall, GeometryError};

#[test]
fn theta_and_sigma_bar_from_spheres() {
    // d = σ = 1, s = 0.2: sin θ = 1.2/2 = 0.6, σ̄/σ = 1.
    let w = BumpyWall::from_spheres(1.0, 0.2, 1.0).unwrap();
    assert!((w.theta() - 0.6f64.asin()).abs() <= 2.0 * f64::EPSILON);
    assert_eq!(w.sigma_bar_over_sigma(), 1.0);
    assert_eq!(w.cap().theta(), w.theta());
    // Touching hemispheres (s = 0), d = 2σ: sin θ = 2/3, σ̄/σ = 3/2.
    let w = BumpyWall::from_spheres(2.0, 0.0, 1.0).unwrap();
    assert!((w.theta().sin() - 2.0 / 3.0).abs() <= 2.0 * f64::EPSILON);
    assert_eq!(w.sigma_bar_over_sigma(), 1.5);
}

#[test]
fn flat_wall_contact_is_rejected_with_reason() {
    // d = σ = 1: the flow particle reaches the flat wall when s > √3 − 1 ≈ 0.732.
    let lim = 3f64.sqrt() - 1.0;
    assert!(BumpyWall::from_spheres(1.0, lim * (1.0 - 1e-12), 1.0).is_ok());
    let e = BumpyWall::from_spheres(1.0, lim * (1.0 + 1e-12), 1.0).unwrap_err();
    assert!(matches!(e, GeometryError::OutOfRange { name: "s", range, .. } if range.contains("flat wall")));
    // asin argument > 1 (s > σ).
    let e = BumpyWall::from_spheres(1.0, 1.5, 1.0).unwrap_err();
    assert!(matches!(e, GeometryError::OutOfRange { name: "s", range, .. } if range.contains("asin")));
    // At the grazing limit the particle's centre is exactly σ/2 above the wall.
    let (d, sigma) = (1.0f64, 1.0f64);
    let w = BumpyWall::from_spheres(d, lim * (1.0 - 1e-12), sigma).unwrap();
    let height = 0.5 * (d + sigma) * w.theta().cos();
    assert!((height - 0.5 * sigma).abs() < 1e-11);
}

#[test]
fn from_theta_defaults_and_bad_input() {
    let w = BumpyWall::from_theta(0.4).unwrap();
    assert_eq!(w.sigma_bar_over_sigma(), 1.0);
    let w = w.with_sigma_bar_ratio(0.75).unwrap();
    assert_eq!(w.sigma_bar_over_sigma(), 0.75);
    assert!(BumpyWall::from_theta(0.0).is_err());
    assert!(BumpyWall::from_theta(f64::NAN).is_err());
    assert!(BumpyWall::from_spheres(0.0, 0.1, 1.0).is_err());
    assert!(BumpyWall::from_spheres(1.0, -0.1, 1.0).is_err());
    assert!(BumpyWall::from_spheres(1.0, 0.1, f64::INFINITY).is_err());
    assert!(
        BumpyWall::from_theta(0.4)
            .unwrap()
            .with_sigma_bar_ratio(0.5)
            .is_err()
    );
}
