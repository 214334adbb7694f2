//! Brent's method on known functions; the bracket scan.

use solve::root::{RootConfig, find_root, scan_brackets};
use solve::{Preset, SolveError};
use std::convert::Infallible;
use std::f64::consts::FRAC_PI_2;

fn ok(f: impl Fn(f64) -> f64) -> impl FnMut(f64) -> Result<f64, Infallible> {
    move |x| Ok(f(x))
}

/// Error rule: the root lies in the returned bracket, whose half-width is at most
/// tol = x_tol·max(1, |x|) + 2ε|x| (plus one ulp of slack for the final step).
fn within(root: &solve::root::Root, exact: f64) {
    let tol = root.config.x_tol * root.x.abs().max(1.0) + 4.0 * f64::EPSILON * root.x.abs();
    assert!(
        (root.x - exact).abs() <= 2.0 * tol,
        "{} vs {exact}: {:e} > {:e}",
        root.x,
        (root.x - exact).abs(),
        2.0 * tol
    );
}

#[test]
fn known_roots() {
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let cfg = RootConfig::preset(p);
        let r = find_root(ok(f64::cos), 1.0, 2.0, &cfg).unwrap();
        println!(
            "{p:?} cos: err {:.1e}, {} iterations",
            (r.x - FRAC_PI_2).abs(),
            r.iterations
        );
        within(&r, FRAC_PI_2);
        assert_eq!(r.evaluations, r.iterations + 2);
        // Wilkinson's classic x³ − 2x − 5.
        let r = find_root(ok(|x| x * x * x - 2.0 * x - 5.0), 3.0, 2.0, &cfg).unwrap();
        within(&r, 2.094_551_481_542_326_5);
        // Flat but simple: x³ − 1e-9 has f'(1e-3) = 3e-6 (and the bracket is 2000 roots wide).
        let r = find_root(ok(|x| x * x * x - 1e-9), -1.0, 1.0, &cfg).unwrap();
        println!(
            "{p:?} flat: err {:.1e}, {} iterations",
            (r.x - 1e-3).abs(),
            r.iterations
        );
        within(&r, 1e-3);
        // Tiny scale: Brent is invariant to scaling f.
        let r = find_root(ok(|x| 1e-200 * (x - 0.7)), 0.0, 1.0, &cfg).unwrap();
        within(&r, 0.7);
        // A huge bracket stays bounded.
        let r = find_root(ok(|x| x - 3.0), -1e300, 1e300, &cfg).unwrap();
        within(&r, 3.0);
        assert!(r.bracket.0 <= r.x && r.x <= r.bracket.1);
    }
    // Exact zero at an end.
    let r = find_root(ok(|x| x - 1.0), 1.0, 5.0, &RootConfig::default()).unwrap();
    assert_eq!((r.x, r.iterations), (1.0, 0));
    // f_tol stops early with |f| below it.
    let cfg = RootConfig {
        f_tol: 1e-3,
        ..RootConfig::default()
    };
    let r = find_root(ok(f64::cos), 1.0, 2.0, &cfg).unwrap();
    assert!(r.f.abs() <= 1e-3);
}

#[test]
fn typed_failures() {
    let cfg = RootConfig::default();
    match find_root(ok(|x| x * x + 1.0), -1.0, 1.0, &cfg) {
        Err(SolveError::NoBracket { a, b, fa, fb }) => {
            assert_eq!((a, b, fa, fb), (-1.0, 1.0, 2.0, 2.0))
        }
        other => panic!("{other:?}"),
    }
    let three = RootConfig {
        max_iterations: 3,
        ..cfg
    };
    match find_root(ok(|x| x.powi(3) - 1e-9), -1.0, 1.0, &three) {
        Err(SolveError::NotConverged { iterations, residual }) => {
            println!("NotConverged after {iterations}: residual {residual:e}");
            assert_eq!(iterations, 3);
            assert!(residual != 0.0 && residual.is_finite());
        }
        other => panic!("{other:?}"),
    }
    let r: Result<_, SolveError<&str>> =
        find_root(|x| if x > 0.5 { Err("no") } else { Ok(x - 0.75) }, 0.0, 1.0, &cfg);
    assert!(matches!(r, Err(SolveError::System("no"))));
    assert!(matches!(
        find_root(ok(|x| if x > 0.6 { f64::NAN } else { x - 0.5 }), 0.0, 1.0, &cfg),
        Err(SolveError::NonFinite { x: 1.0 })
    ));
    assert!(matches!(
        find_root(ok(|x| x), f64::NAN, 1.0, &cfg),
        Err(SolveError::InvalidConfig { name: "a", .. })
    ));
    let bad = RootConfig { x_tol: -1.0, ..cfg };
    assert!(matches!(
        find_root(ok(|x| x), -1.0, 1.0, &bad),
        Err(SolveError::InvalidConfig { name: "x_tol", .. })
    ));
    let bad = RootConfig {
        max_iterations: 0,
        ..cfg
    };
    assert!(matches!(
        find_root(ok(|x| x), -1.0, 1.0, &bad),
        Err(SolveError::InvalidConfig {
            name: "max_iterations",
            ..
        })
    ));
}

#[test]
fn scan_finds_every_root_of_a_cubic() {
    let cubic = |x: f64| (x - 1.0) * (x + 0.5) * (x - 2.0);
    let scan = scan_brackets(ok(cubic), -2.0, 3.0, 41, false);
    assert_eq!(scan.samples.len(), 41);
    // -0.5, 1 and 2 are grid points of this 0.125 grid: exact zeros give (x, x) brackets.
    let roots: Vec<f64> = scan
        .brackets
        .iter()
        .map(|&(a, b)| find_root(ok(cubic), a, b, &RootConfig::default()).unwrap().x)
        .collect();
    assert_eq!(roots.len(), 3, "{:?}", scan.brackets);
    for (r, exact) in roots.iter().zip([-0.5, 1.0, 2.0]) {
        assert!((r - exact).abs() <= 1e-12, "{r}");
    }
    // Off-grid roots: a shifted cubic.
    let shifted = |x: f64| cubic(x - 0.01);
    let scan = scan_brackets(ok(shifted), -2.0, 3.0, 40, false);
    assert_eq!(scan.brackets.len(), 3);
    for (&(a, b), exact) in scan.brackets.iter().zip([-0.49, 1.01, 2.01]) {
        let r = find_root(ok(shifted), a, b, &RootConfig::default()).unwrap();
        assert!((r.x - exact).abs() <= 2e-12 * exact.abs().max(1.0), "{}", r.x);
    }
    // Log-spaced, with failing samples skipped and reported.
    let scan = scan_brackets(
        |x: f64| {
            if (2.0..3.0).contains(&x) {
                Err("hole")
            } else {
                Ok(x.ln())
            }
        },
        0.1,
        10.0,
        30,
        true,
    );
    assert_eq!(scan.samples.first().unwrap().0, 0.1);
    assert_eq!(scan.samples.last().unwrap().0, 10.0);
    assert_eq!(scan.brackets.len(), 1);
    assert!(scan.brackets[0].0 < 1.0 && 1.0 < scan.brackets[0].1);
    assert!(scan.samples.iter().any(|(_, v)| v.is_err()));
    // Invalid ranges give an empty scan.
    assert!(scan_brackets(ok(|x| x), -1.0, 1.0, 10, true).samples.is_empty());
    assert!(
        scan_brackets(ok(|x| x), f64::NAN, 1.0, 10, false)
            .samples
            .is_empty()
    );
    assert_eq!(scan_brackets(ok(|x| x), -1.0, 1.0, 0, false).samples.len(), 2);
}
