//! Damped Newton on known systems: quadratic convergence, agreement with Brent, the line
//! search and the box, analytic against finite-difference Jacobians, warm and Broyden
//! Jacobians, every failure variant, and a seeded property test on near-linear systems.

use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use solve::newton::{Const, Differences, DimMin, NewtonConfig, Solution, WithJacobian, solve, solve_warm};
use solve::root::{RootConfig, find_root};
use solve::{NewtonPoint, Preset, SolveError};
use std::cell::RefCell;
use std::convert::Infallible;

/// x² + y² = 4, x·y = 1.
fn circle(x: &[f64; 2]) -> [f64; 2] {
    [x[0] * x[0] + x[1] * x[1] - 4.0, x[0] * x[1] - 1.0]
}

fn circle_jac(x: &[f64; 2]) -> [[f64; 2]; 2] {
    [[2.0 * x[0], 2.0 * x[1]], [x[1], x[0]]]
}

/// The root of [`circle`] near (2, 0.3): x² = 2 + √3, y = 1/x, i.e. ((√6 ± √2)/2).
fn circle_root() -> [f64; 2] {
    let (s6, s2) = (6f64.sqrt(), 2f64.sqrt());
    [(s6 + s2) / 2.0, (s6 - s2) / 2.0]
}

fn max_err<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    (0..N).fold(0.0, |m, i| f64::max(m, (a[i] - b[i]).abs()))
}

fn max_abs<const N: usize>(a: &[f64; N]) -> f64 {
    a.iter().fold(0.0, |m, v| f64::max(m, v.abs()))
}

/// Rule of the convergence test: the returned x + p is within ‖p‖ ≤ x_tol·(1 + ‖x‖) of the
/// root (its error is of order ‖p‖², so this is conservative), plus 4ε·‖x*‖ for rounding.
fn assert_within<const N: usize>(sol: &Solution<N>, exact: &[f64; N]) {
    let tol = sol.config.x_tol * (1.0 + max_abs(exact)) + 4.0 * f64::EPSILON * max_abs(exact);
    let err = max_err(&sol.x, exact);
    assert!(err <= tol, "{:?} vs {exact:?}: {err:e} > {tol:e}", sol.x);
}

#[test]
fn quadratic_convergence() {
    let seen = RefCell::new(Vec::new());
    let sys = WithJacobian {
        residual: |x: &[f64; 2]| {
            seen.borrow_mut().push(*x);
            Ok::<_, Infallible>(circle(x))
        },
        jacobian: |x: &[f64; 2]| Ok(circle_jac(x)),
    };
    // Undamped, so that the evaluated points are exactly the iterates.
    let cfg = NewtonConfig {
        damped: false,
        ..NewtonConfig::default()
    };
    let sol = solve(&sys, [2.0, 0.3], &cfg).unwrap();
    let root = circle_root();
    assert_within(&sol, &root);
    let errs: Vec<f64> = seen.borrow().iter().map(|x| max_err(x, &root)).collect();
    let shown: Vec<String> = errs.iter().map(|e| format!("{e:.2e}")).collect();
    println!(
        "circle: errors {}, {} iterations",
        shown.join(" "),
        sol.iterations
    );
    assert_eq!(errs.len(), sol.iterations + 1);
    // Rule: e_{k+1} ≤ ‖J(x*)⁻¹‖∞·M·e_k² asymptotically, M = 2 bounding the quadratic Taylor
    // remainder ½F''(e, e) in the max-norm (|e₁² + e₂²| ≤ 2e², |e₁e₂| ≤ e²); a factor 2 for
    // J(x_k) ≠ J(x*) at e_k ≤ 0.1; pairs whose e_{k+1} is at the rounding floor are skipped.
    let j = circle_jac(&root);
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv_norm = f64::max(j[1][1].abs() + j[0][1].abs(), j[1][0].abs() + j[0][0].abs()) / det.abs();
    let c = 2.0 * inv_norm * 2.0;
    let mut checked = 0;
    for w in errs.windows(2) {
        if w[0] <= 0.1 && w[1] > 1e-13 {
            let ratio = w[1] / (w[0] * w[0]);
            println!(
                "  e_k {:.2e} -> e_k+1 {:.2e}: e_k+1/e_k² = {ratio:.3} (bound {c:.3})",
                w[0], w[1]
            );
            assert!(ratio <= c, "{ratio} > {c}");
            checked += 1;
        }
    }
    assert!(checked >= 2, "only {checked} quadratic steps seen");
}

#[test]
fn scalar_agrees_with_brent() {
    let f = |x: f64| x * x * x - 2.0 * x - 5.0;
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let brent = find_root(|x| Ok::<_, Infallible>(f(x)), 2.0, 3.0, &RootConfig::preset(p)).unwrap();
        let cfg = NewtonConfig::preset(p);
        let newton = solve(&|x: &[f64; 1]| Ok::<_, Infallible>([f(x[0])]), [2.5], &cfg).unwrap();
        // Rule: Newton within x_tol·(1 + |x|), Brent within 2·(x_tol·max(1, |x|) + 4ε|x|).
        let x = brent.x.abs();
        let tol = cfg.x_tol * (1.0 + x) + 2.0 * (brent.config.x_tol * x.max(1.0) + 4.0 * f64::EPSILON * x);
        let diff = (newton.x[0] - brent.x).abs();
        println!(
            "{p:?}: |newton − brent| {diff:.1e} (tol {tol:.1e}); {} vs {} evaluations",
            newton.evaluations, brent.evaluations
        );
        assert!(diff <= tol, "{diff:e} > {tol:e}");
    }
}

#[test]
fn line_search_rescues_divergent_start() {
    let atan = WithJacobian {
        residual: |x: &[f64; 1]| Ok::<_, Infallible>([x[0].atan()]),
        jacobian: |x: &[f64; 1]| Ok([[1.0 / (1.0 + x[0] * x[0])]]),
    };
    // Plain Newton on arctan diverges from |x0| > 1.39: 1.5 → −1.69 → 2.32 → −5.11.
    let plain = NewtonConfig {
        damped: false,
        ..NewtonConfig::default()
    };
    match solve(
        &atan,
        [1.5],
        &NewtonConfig {
            max_iterations: 3,
            ..plain
        },
    ) {
        Err(SolveError::NewtonNotConverged { iterations, at, .. }) => {
            assert_eq!(iterations, 3);
            assert!(at.x[0].abs() > 5.0, "{:?}", at.x);
        }
        other => panic!("{other:?}"),
    }
    // Left to run, it fails with a typed error (the iterates overflow).
    let e = solve(&atan, [1.5], &plain).unwrap_err();
    println!("plain Newton on arctan from 1.5: {e}");
    // Damped, it converges to 0.
    let sol = solve(&atan, [1.5], &NewtonConfig::default()).unwrap();
    println!("damped: x = {:e}, {} iterations", sol.x[0], sol.iterations);
    assert_within(&sol, &[0.0]);
    // The same in 2-D with finite differences, both components far out.
    let f =
        |x: &[f64; 2]| Ok::<_, Infallible>([(x[0] - 1.0).atan(), (x[1] + 2.0).atan() + 0.1 * (x[0] - 1.0)]);
    let plain2 = NewtonConfig {
        damped: false,
        ..NewtonConfig::default()
    };
    assert!(solve(&f, [4.0, 3.0], &plain2).is_err());
    let sol = solve(&f, [4.0, 3.0], &NewtonConfig::default()).unwrap();
    assert_within(&sol, &[1.0, -2.0]);
}

#[test]
fn analytic_jacobian_matches_differences() {
    let root = circle_root();
    let analytic = WithJacobian {
        residual: |x: &[f64; 2]| Ok::<_, Infallible>(circle(x)),
        jacobian: |x: &[f64; 2]| Ok(circle_jac(x)),
    };
    let fd = |x: &[f64; 2]| Ok::<_, Infallible>(circle(x));
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let cfg = NewtonConfig::preset(p);
        let a = solve(&analytic, [2.0, 0.3], &cfg).unwrap();
        let d = solve(&fd, [2.0, 0.3], &cfg).unwrap();
        println!(
            "{p:?}: analytic err {:.1e} ({} it., {} evaluations); {:?} differences err {:.1e} ({} it., {} evaluations)",
            max_err(&a.x, &root),
            a.iterations,
            a.evaluations,
            cfg.differences,
            max_err(&d.x, &root),
            d.iterations,
            d.evaluations
        );
        assert_within(&a, &root);
        assert_within(&d, &root);
        assert!(a.evaluations < d.evaluations);
        assert_eq!(a.jacobian_evaluations, a.iterations);
        // Each Jacobian costs N = 2 (forward) or 2N = 4 (central) evaluations here (no bound is
        // near); every iteration has at least one trial evaluation, plus the one at x0.
        let per = if cfg.differences == Differences::Forward {
            2
        } else {
            4
        };
        assert!(d.evaluations >= 1 + d.iterations + per * d.jacobian_evaluations);
    }
}

#[test]
fn bounds_keep_iterates_inside() {
    #[derive(Debug, thiserror::Error)]
    #[error("outside the domain at {0:?}")]
    struct Domain([f64; 2]);
    let (lower, upper) = ([0.0, 0.0], [10.0, 10.0]);
    let seen = RefCell::new(Vec::new());
    // ln x = 0, ln y = 1: Newton's y-step from 8 is 8 − 8(ln 8 − 1) = −0.64, below the box.
    let f = |x: &[f64; 2]| {
        seen.borrow_mut().push(*x);
        if x[0] <= 0.0 || x[1] <= 0.0 {
            Err(Domain(*x))
        } else {
            Ok([x[0].ln(), x[1].ln() - 1.0])
        }
    };
    let plain = NewtonConfig {
        damped: false,
        ..NewtonConfig::default()
    };
    match solve(&f, [3.0, 8.0], &plain) {
        Err(SolveError::System(Domain(x))) => assert!(x[1] < 0.0, "{x:?}"),
        other => panic!("{other:?}"),
    }
    for damped in [false, true] {
        seen.borrow_mut().clear();
        let cfg = NewtonConfig {
            damped,
            lower,
            upper,
            ..NewtonConfig::default()
        };
        let sol = solve(&f, [3.0, 8.0], &cfg).unwrap();
        assert_within(&sol, &[1.0, std::f64::consts::E]);
        let points = seen.borrow();
        println!(
            "damped {damped}: {} evaluations, all inside the box",
            points.len()
        );
        for x in points.iter() {
            for i in 0..2 {
                assert!(lower[i] < x[i] && x[i] <= upper[i], "{x:?}");
            }
        }
    }
    // Starting on the upper bound: the finite difference steps into the box.
    let g = |x: &[f64; 2]| Ok::<_, Infallible>([x[0] - 2.0, x[1] - 3.0]);
    let cfg = NewtonConfig {
        upper: [5.0, 5.0],
        lower: [1.0, 1.0],
        ..NewtonConfig::default()
    };
    let sol = solve(&g, [5.0, 1.0], &cfg).unwrap();
    assert_within(&sol, &[2.0, 3.0]);
}

#[test]
fn warm_and_broyden_jacobians() {
    let root = circle_root();
    let fd = |x: &[f64; 2]| Ok::<_, Infallible>(circle(x));
    let cold = solve(&fd, [2.0, 0.3], &NewtonConfig::default()).unwrap();
    // Broyden: one Jacobian by differences, then rank-one updates.
    let cfg = NewtonConfig {
        broyden: true,
        ..NewtonConfig::default()
    };
    let b = solve(&fd, [2.0, 0.3], &cfg).unwrap();
    println!(
        "Broyden: {} it., {} evaluations, {} Jacobians; fresh: {} it., {} evaluations",
        b.iterations, b.evaluations, b.jacobian_evaluations, cold.iterations, cold.evaluations
    );
    assert_within(&b, &root);
    assert!(b.jacobian_evaluations < b.iterations);
    // A nearby problem (x² + y² = 4.1) from the old root with the old Jacobian: no Jacobian
    // is formed for the first step.
    let near = |x: &[f64; 2]| Ok::<_, Infallible>([x[0] * x[0] + x[1] * x[1] - 4.1, x[0] * x[1] - 1.0]);
    let fresh = solve(&near, cold.x, &NewtonConfig::default()).unwrap();
    let warm = solve_warm(&near, cold.x, cold.jacobian, &NewtonConfig::default()).unwrap();
    println!(
        "nearby: warm {} evaluations ({} Jacobians), cold {} ({})",
        warm.evaluations, warm.jacobian_evaluations, fresh.evaluations, fresh.jacobian_evaluations
    );
    assert_eq!(warm.jacobian_evaluations + 1, fresh.jacobian_evaluations);
    assert!(warm.evaluations < fresh.evaluations);
    // Both within x_tol·(1 + ‖x‖) of the same root.
    assert!(max_err(&warm.x, &fresh.x) <= 2.0 * warm.config.x_tol * (1.0 + max_abs(&fresh.x)));
    // A useless warm Jacobian (singular) is replaced by a fresh one.
    let bad = solve_warm(
        &fd,
        [2.0, 0.3],
        Some([[1.0, 1.0], [1.0, 1.0]]),
        &NewtonConfig::default(),
    )
    .unwrap();
    assert_within(&bad, &root);
    // A warm Jacobian of the wrong sign points uphill: its line search fails through every
    // halving (1 + 20 trials after x0), then a fresh Jacobian takes over.
    let j = circle_jac(&[2.0, 0.3]);
    let uphill = [[-j[0][0], -j[0][1]], [-j[1][0], -j[1][1]]];
    let sol = solve_warm(&fd, [2.0, 0.3], Some(uphill), &NewtonConfig::default()).unwrap();
    assert_within(&sol, &root);
    assert!(sol.evaluations > 1 + 21 && sol.jacobian_evaluations >= 1);
}

#[test]
fn typed_failures() {
    let cfg = NewtonConfig::default();
    // Singular: F = (x + y, x + y − 1), analytic and by differences (exact here: dyadic x0 and
    // h = 2⁻²⁶, so every difference is exact and J = [[1, 1], [1, 1]] to the bit).
    let lin = |x: &[f64; 2]| Ok::<_, Infallible>([x[0] + x[1], x[0] + x[1] - 1.0]);
    let analytic = WithJacobian {
        residual: lin,
        jacobian: |_: &[f64; 2]| Ok([[1.0, 1.0], [1.0, 1.0]]),
    };
    for e in [
        solve(&analytic, [0.5, 0.25], &cfg).unwrap_err(),
        solve(&lin, [0.5, 0.25], &cfg).unwrap_err(),
    ] {
        println!("{e}");
        assert_eq!(
            e,
            SolveError::SingularJacobian {
                x: vec![0.5, 0.25].into(),
                rcond: 0.0,
                min_rcond: 1e-12
            }
        );
    }
    // Ill-conditioned: J = [[1, 1], [1, 1 + δ]] has rcond = δ/(2 + δ)² ≈ 2.5e-15 < 1e-12.
    let delta = (1.0 + 1e-14) - 1.0;
    let ill = WithJacobian {
        residual: |x: &[f64; 2]| Ok::<_, Infallible>([x[0] + x[1] - 2.0, x[0] + (1.0 + delta) * x[1] - 2.0]),
        jacobian: |_: &[f64; 2]| Ok([[1.0, 1.0], [1.0, 1.0 + delta]]),
    };
    match solve(&ill, [0.0, 0.0], &cfg) {
        Err(SolveError::SingularJacobian { rcond, .. }) => {
            // Rule: the LU recovers δ to an absolute ε, i.e. relative ε/δ ≈ 2 %; allow 5ε/δ.
            let expected = delta / ((2.0 + delta) * (2.0 + delta));
            assert!(
                (rcond / expected - 1.0).abs() <= 5.0 * f64::EPSILON / delta,
                "{rcond:e}"
            );
        }
        other => panic!("{other:?}"),
    }
    // Not converged after 2 iterations: the residual vector is F at the returned iterate.
    let fd = |x: &[f64; 2]| Ok::<_, Infallible>(circle(x));
    let e = solve(
        &fd,
        [2.0, 0.3],
        &NewtonConfig {
            max_iterations: 2,
            ..cfg
        },
    )
    .unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("after 2 iterations"));
    match e {
        SolveError::NewtonNotConverged { iterations, at, .. } => {
            let NewtonPoint { x, residual } = *at;
            assert_eq!(iterations, 2);
            assert_eq!(residual, circle(&[x[0], x[1]]).to_vec());
            assert!(max_abs(&[residual[0], residual[1]]) > 0.0);
        }
        other => panic!("{other:?}"),
    }
    // The evaluation budget: x0 (1) + differences (2) + trial (1) = 4, then the second
    // Jacobian cannot be formed.
    match solve(
        &fd,
        [2.0, 0.3],
        &NewtonConfig {
            max_evaluations: 4,
            ..cfg
        },
    ) {
        Err(SolveError::NewtonNotConverged {
            iterations: 1,
            evaluations: 4,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let cfg1 = NewtonConfig::<1>::default();
    // Line search out of halvings: arctan from 1.5, whose full step increases |F|.
    let atan = |x: &[f64; 1]| Ok::<_, Infallible>([x[0].atan()]);
    match solve(
        &atan,
        [1.5],
        &NewtonConfig {
            max_halvings: 0,
            ..cfg1
        },
    ) {
        Err(SolveError::LineSearchFailed {
            iterations: 0,
            at,
            step,
        }) => {
            assert_eq!((at.x, at.residual, step), (vec![1.5], vec![1.5f64.atan()], 1.0));
        }
        other => panic!("{other:?}"),
    }
    // The caller's error, at x0, from the Jacobian, and at a line-search trial point.
    #[derive(Debug, PartialEq, thiserror::Error)]
    #[error("bad x {0}")]
    struct Bad(f64);
    let at_start = |x: &[f64; 1]| if x[0] > 1.0 { Err(Bad(x[0])) } else { Ok([x[0]]) };
    assert_eq!(
        solve(&at_start, [2.0], &cfg1).unwrap_err(),
        SolveError::System(Bad(2.0))
    );
    let bad_jac = WithJacobian {
        residual: |x: &[f64; 1]| Ok([x[0] - 1.0]),
        jacobian: |x: &[f64; 1]| Err(Bad(x[0])),
    };
    assert_eq!(
        solve(&bad_jac, [3.0], &cfg1).unwrap_err(),
        SolveError::System(Bad(3.0))
    );
    let at_trial = |x: &[f64; 1]| {
        if x[0] < -1.6 {
            Err(Bad(x[0]))
        } else {
            Ok([x[0].atan()])
        }
    };
    match solve(&at_trial, [1.5], &cfg1) {
        Err(SolveError::System(Bad(x))) => assert!(x < -1.6),
        other => panic!("{other:?}"),
    }
    // Non-finite residuals: at x0; in a finite difference (x0 on the edge of a NaN region);
    // in an undamped step (ln from 3 steps to −0.30). Damped, the NaN trial is backtracked.
    let nan = |_: &[f64; 1]| Ok::<_, Infallible>([f64::NAN]);
    match solve(&nan, [1.0], &cfg1) {
        Err(SolveError::NonFiniteResidual { at }) => {
            assert_eq!(at.x, vec![1.0]);
            assert!(at.residual[0].is_nan());
        }
        other => panic!("{other:?}"),
    }
    let edge = |x: &[f64; 1]| Ok::<_, Infallible>([if x[0] > 1.0 { f64::NAN } else { x[0] - 2.0 }]);
    match solve(&edge, [1.0], &cfg1) {
        Err(SolveError::NonFiniteResidual { at }) => assert!(at.x[0] > 1.0),
        other => panic!("{other:?}"),
    }
    let ln = |x: &[f64; 1]| Ok::<_, Infallible>([x[0].ln()]);
    match solve(
        &ln,
        [3.0],
        &NewtonConfig {
            damped: false,
            ..cfg1
        },
    ) {
        Err(SolveError::NonFiniteResidual { at }) => {
            assert!(at.x[0] < 0.0 && at.residual[0].is_nan(), "{:?}", at.x)
        }
        other => panic!("{other:?}"),
    }
    assert_within(&solve(&ln, [3.0], &cfg1).unwrap(), &[1.0]);
}

#[test]
fn invalid_settings() {
    let f = |x: &[f64; 2]| Ok::<_, Infallible>(circle(x));
    let d = NewtonConfig::<2>::default();
    let nan = f64::NAN;
    let cases: Vec<(NewtonConfig<2>, &str)> = vec![
        (NewtonConfig { x_tol: -1.0, ..d }, "x_tol"),
        (NewtonConfig { x_tol: nan, ..d }, "x_tol"),
        (
            NewtonConfig {
                f_tol: f64::INFINITY,
                ..d
            },
            "f_tol",
        ),
        (NewtonConfig { f_tol: -1e-3, ..d }, "f_tol"),
        (
            NewtonConfig {
                max_iterations: 0,
                ..d
            },
            "max_iterations",
        ),
        (
            NewtonConfig {
                max_evaluations: 0,
                ..d
            },
            "max_evaluations",
        ),
        (NewtonConfig { fd_step: 0.0, ..d }, "fd_step"),
        (NewtonConfig { fd_step: 1.0, ..d }, "fd_step"),
        (NewtonConfig { fd_step: nan, ..d }, "fd_step"),
        (NewtonConfig { armijo: 0.0, ..d }, "armijo"),
        (NewtonConfig { armijo: 0.5, ..d }, "armijo"),
        (
            NewtonConfig {
                max_halvings: 101,
                ..d
            },
            "max_halvings",
        ),
        (
            NewtonConfig {
                min_rcond: -1e-3,
                ..d
            },
            "min_rcond",
        ),
        (NewtonConfig { min_rcond: 1.0, ..d }, "min_rcond"),
        (NewtonConfig { min_rcond: nan, ..d }, "min_rcond"),
        (
            NewtonConfig {
                lower: [nan, 0.0],
                ..d
            },
            "lower",
        ),
        (
            NewtonConfig {
                lower: [0.0, f64::INFINITY],
                ..d
            },
            "lower",
        ),
        (
            NewtonConfig {
                upper: [1.0, nan],
                ..d
            },
            "upper",
        ),
        (
            NewtonConfig {
                upper: [f64::NEG_INFINITY, 1.0],
                ..d
            },
            "upper",
        ),
        (
            NewtonConfig {
                lower: [1.0, 0.0],
                upper: [1.0, 1.0],
                ..d
            },
            "upper",
        ),
        (
            NewtonConfig {
                boundary_fraction: 0.0,
                ..d
            },
            "boundary_fraction",
        ),
        (
            NewtonConfig {
                boundary_fraction: 1.5,
                ..d
            },
            "boundary_fraction",
        ),
        (
            NewtonConfig {
                boundary_fraction: nan,
                ..d
            },
            "boundary_fraction",
        ),
        (
            NewtonConfig {
                x_scale: [1.0, 0.0],
                ..d
            },
            "x_scale",
        ),
        (
            NewtonConfig {
                x_scale: [f64::INFINITY, 1.0],
                ..d
            },
            "x_scale",
        ),
        (
            NewtonConfig {
                f_scale: [-1.0, 1.0],
                ..d
            },
            "f_scale",
        ),
        (
            NewtonConfig {
                f_scale: [1.0, nan],
                ..d
            },
            "f_scale",
        ),
    ];
    for (cfg, name) in cases {
        let e = solve(&f, [2.0, 0.3], &cfg).unwrap_err();
        match &e {
            SolveError::InvalidConfig { name: n, .. } => assert_eq!(*n, name, "{e}"),
            other => panic!("{name}: {other:?}"),
        }
        assert!(cfg.validate().is_err());
        assert!(e.to_string().contains(name), "{e}");
    }
    assert!(d.validate().is_ok());
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        assert!(NewtonConfig::<3>::preset(p).validate().is_ok());
    }
    assert_eq!(
        NewtonConfig::<2>::default(),
        NewtonConfig::preset(Preset::Default)
    );
    // Inputs: x0 not finite or outside the box; a warm Jacobian with a non-finite entry.
    let boxed = NewtonConfig {
        lower: [0.0, 0.0],
        ..d
    };
    for (x0, cfg) in [([nan, 0.3], d), ([2.0, f64::INFINITY], d), ([2.0, -0.1], boxed)] {
        match solve(&f, x0, &cfg) {
            Err(SolveError::InvalidConfig { name: "x0", .. }) => {}
            other => panic!("{other:?}"),
        }
    }
    match solve_warm(&f, [2.0, 0.3], Some([[1.0, nan], [0.0, 1.0]]), &d) {
        Err(SolveError::InvalidConfig { name: "jacobian", .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn exact_start_and_f_tol() {
    // x0 already a root: no iteration, no Jacobian.
    let f = |x: &[f64; 2]| Ok::<_, Infallible>([x[0] - 1.0, x[1] + 1.0]);
    let sol = solve(&f, [1.0, -1.0], &NewtonConfig::default()).unwrap();
    assert_eq!(
        (sol.iterations, sol.evaluations, sol.jacobian_evaluations),
        (0, 1, 0)
    );
    assert_eq!((sol.step, sol.jacobian), (0.0, None));
    // f_tol stops as soon as the scaled residual is below it.
    let cfg = NewtonConfig {
        f_tol: 1e-3,
        f_scale: [10.0, 10.0],
        ..NewtonConfig::default()
    };
    let sol = solve(&|x: &[f64; 2]| Ok::<_, Infallible>(circle(x)), [2.0, 0.3], &cfg).unwrap();
    assert!(max_abs(&sol.f) / 10.0 <= 1e-3);
}

fn runner(cases: u32) -> TestRunner {
    crate::props::seeded_runner(cases, 23)
}

/// F(x) = A x − b + ε·sin(x) with A diagonally dominant: |a_ii| ∈ [1.5, 3], |a_ij| ≤ 0.3,
/// N ≤ 4 (margin m = minᵢ(|a_ii| − Σ_{j≠i}|a_ij|) ≥ 0.6), ε ∈ [0, 0.2]. The Jacobian
/// A + ε·diag(cos x) — and its mean along any segment — keeps margin m − ε ≥ 0.4, so (Varah)
/// ‖x − x*‖∞ ≤ ‖F(x)‖∞/(m − ε): the error of the returned x is bounded from its residual.
fn near_linear<const N: usize>(cases: u32)
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let strat = (
        prop::collection::vec(-0.3..0.3f64, N * N),
        prop::collection::vec((1.5..3.0f64, any::<bool>()), N),
        prop::collection::vec(-10.0..10.0f64, N),
        prop::collection::vec(-10.0..10.0f64, N),
        0.0..0.2f64,
    );
    runner(cases)
        .run(&strat, |(off, diag, b, x0, eps)| {
            let mut a = [[0.0; N]; N];
            for i in 0..N {
                for j in 0..N {
                    a[i][j] = if i == j {
                        diag[i].0 * if diag[i].1 { 1.0 } else { -1.0 }
                    } else {
                        off[i * N + j]
                    };
                }
            }
            let b: [f64; N] = std::array::from_fn(|i| b[i]);
            let x0: [f64; N] = std::array::from_fn(|i| x0[i]);
            let f = |x: &[f64; N]| {
                Ok::<_, Infallible>(std::array::from_fn(|i| {
                    (0..N).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i] + eps * x[i].sin()
                }))
            };
            let cfg = NewtonConfig::<N>::default();
            let sol = solve(&f, x0, &cfg).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let margin = (0..N)
                .map(|i| a[i][i].abs() - (0..N).filter(|&j| j != i).map(|j| a[i][j].abs()).sum::<f64>())
                .fold(f64::INFINITY, f64::min);
            // Rounding of the computed residual: (N + 3)·ε·(Σ|a_ij x_j| + |b_i| + ε_nl).
            let x = sol.x;
            let gamma = (0..N)
                .map(|i| (0..N).map(|j| (a[i][j] * x[j]).abs()).sum::<f64>() + b[i].abs() + eps)
                .fold(0.0, f64::max)
                * (N as f64 + 3.0)
                * f64::EPSILON;
            let bound = (max_abs(&sol.f) + gamma) / (margin - eps);
            let tol = cfg.x_tol * (1.0 + max_abs(&x)) + 2.0 * gamma / (margin - eps);
            prop_assert!(bound <= tol, "N = {N}: error bound {bound:e} > {tol:e}");
            prop_assert!(sol.iterations <= cfg.max_iterations && sol.evaluations <= cfg.max_evaluations);
            Ok(())
        })
        .unwrap();
}

#[test]
fn near_linear_systems() {
    near_linear::<1>(200);
    near_linear::<2>(200);
    near_linear::<3>(200);
    near_linear::<4>(200);
}
