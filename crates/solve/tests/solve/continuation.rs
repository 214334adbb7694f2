//! Pseudo-arclength continuation through folds.

use solve::continuation::{ContinuationConfig, StopReason, follow};
use solve::{Preset, SolveError};
use std::convert::Infallible;

fn ok(f: impl Fn(f64, f64) -> f64) -> impl FnMut(f64, f64) -> Result<f64, Infallible> {
    move |x, p| Ok(f(x, p))
}

/// Every point lies on the curve: |r| at most a few ulps of the terms of r, times the
/// corrector's relative tolerance on the step (rule: |∇r|·x_tol·scale + 8ε·(term size)).
fn on_curve(points: &[(f64, f64)], r: impl Fn(f64, f64) -> f64, scale: f64) {
    for &(x, p) in points {
        assert!(r(x, p).abs() <= 1e-10 * scale, "r({x}, {p}) = {:e}", r(x, p));
    }
}

#[test]
fn parabola_through_its_fold() {
    // r = x² − p: from (1, 1) towards decreasing p, through the fold at (0, 0), out to p = 1.
    let r = |x: f64, p: f64| x * x - p;
    let cfg = ContinuationConfig {
        direction: -1.0,
        p_range: (-1.0, 1.0 + 1e-9),
        ..ContinuationConfig::default()
    };
    let b = follow(ok(r), (1.0, 1.0), &cfg).unwrap();
    println!(
        "parabola: {} points, folds {:?}, stop {:?}",
        b.points.len(),
        b.folds,
        b.stop
    );
    assert!(matches!(b.stop, StopReason::LeftBox { p, .. } if p > 1.0));
    assert_eq!(b.folds.len(), 1);
    let (xf, pf) = b.folds[0];
    assert!(xf.abs() <= 1e-8 && pf.abs() <= 1e-8, "fold at ({xf:e}, {pf:e})");
    on_curve(&b.points, r, 1.0);
    // Both halves of the branch were visited.
    assert!(b.points.iter().any(|&(x, _)| x < -0.9));
    assert!(b.points.iter().all(|&(_, p)| p >= -1e-12));
    assert_eq!(b.config, cfg);
}

#[test]
fn s_curve_two_folds_and_three_solutions() {
    // r = x³ − x − p: folds at x = ±1/√3, p = ∓2/(3√3); three solutions for |p| < 2/(3√3).
    let r = |x: f64, p: f64| x * x * x - x - p;
    let pf = 2.0 / (3.0 * 3f64.sqrt());
    let xf = 1.0 / 3f64.sqrt();
    for preset in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let cfg = ContinuationConfig {
            x_range: (-2.0, 2.0),
            ..ContinuationConfig::preset(preset)
        };
        let b = follow(ok(r), (-2.0, -6.0), &cfg).unwrap();
        assert!(
            matches!(b.stop, StopReason::LeftBox { x, .. } if x > 2.0),
            "{:?}",
            b.stop
        );
        assert_eq!(b.folds.len(), 2, "{:?}", b.folds);
        let e1 = (b.folds[0].0 + xf).abs().max((b.folds[0].1 - pf).abs());
        let e2 = (b.folds[1].0 - xf).abs().max((b.folds[1].1 + pf).abs());
        println!(
            "{preset:?}: {} points, {} evaluations, fold errors {e1:.1e} {e2:.1e}",
            b.points.len(),
            b.evaluations
        );
        assert!(e1 <= 1e-8 && e2 <= 1e-8, "{:?}", b.folds);
        on_curve(&b.points, r, 10.0);
        // Crossings of p = 0.1 along the branch: the three coexisting solutions.
        let crossings = b
            .points
            .windows(2)
            .filter(|w| (w[0].1 - 0.1) * (w[1].1 - 0.1) < 0.0)
            .count();
        assert_eq!(crossings, 3);
    }
}

#[test]
fn closed_curve_and_failures() {
    // The unit circle x² + p² = 1 returns to its start; folds at p = ±1.
    let r = |x: f64, p: f64| x * x + p * p - 1.0;
    let b = follow(ok(r), (1.0, 0.0), &ContinuationConfig::default()).unwrap();
    assert_eq!(b.stop, StopReason::Closed);
    assert_eq!(b.folds.len(), 2);
    for (x, p) in &b.folds {
        assert!(x.abs() <= 1e-8 && (p.abs() - 1.0).abs() <= 1e-8, "({x}, {p})");
    }
    // The start is corrected onto the curve.
    let b = follow(ok(r), (1.05, 0.0), &ContinuationConfig::default()).unwrap();
    assert!((b.points[0].0 - 1.0).abs() <= 1e-12);
    // A residual that fails beyond x = 0.5: the branch ends there, points kept.
    let failing = |x: f64, p: f64| if x > 0.5 { Err("refused") } else { Ok(x - p) };
    let b = follow(failing, (0.0, 0.0), &ContinuationConfig::default()).unwrap();
    assert!(
        matches!(b.stop, StopReason::SystemFailed { x, .. } if x > 0.49),
        "{:?}",
        b.stop
    );
    assert!(b.points.len() > 10 && b.points.iter().all(|&(x, _)| x <= 0.5));
    // max_points.
    let cfg = ContinuationConfig {
        max_points: 7,
        ..ContinuationConfig::default()
    };
    let b = follow(ok(|x, p| x - p), (0.0, 0.0), &cfg).unwrap();
    assert_eq!((b.points.len(), b.stop), (7, StopReason::MaxPoints));
    // Typed errors at the start.
    assert!(matches!(
        follow(ok(|x, p| x * x + p * p + 1.0), (0.0, 0.0), &cfg),
        Err(SolveError::NotConverged { .. })
    ));
    assert!(matches!(
        follow(|_, _| Err::<f64, _>("no"), (0.0, 0.0), &cfg),
        Err(SolveError::System("no"))
    ));
    let bad = ContinuationConfig { ds: 0.0, ..cfg };
    assert!(matches!(
        follow(ok(|x, p| x - p), (0.0, 0.0), &bad),
        Err(SolveError::InvalidConfig { name: "ds", .. })
    ));
    let boxed = ContinuationConfig {
        x_range: (1.0, 2.0),
        ..cfg
    };
    assert!(matches!(
        follow(ok(|x, p| x - p), (0.0, 0.0), &boxed),
        Err(SolveError::InvalidConfig { name: "start.0", .. })
    ));
}
