//! The bracketed 1-D optimizer: exact extrema of closed forms, the scan choosing the higher of
//! two maxima, extrema at a bound, the reported bracket as an error bound, evaluation counts,
//! typed errors and seeded properties.

use proptest::prelude::*;
use solve::minimize::{Bound, Extremum, MinimizeConfig, maximize, maximize_from, minimize, minimize_from};
use solve::{Preset, SolveError};
use std::cell::Cell;
use std::convert::Infallible;

const PRESETS: [Preset; 3] = [Preset::Fast, Preset::Default, Preset::Accurate];

fn ok(f: impl Fn(f64) -> f64) -> impl FnMut(f64) -> Result<f64, Infallible> {
    move |x| Ok(f(x))
}

/// The module's tolerance at x: x_rtol·|x| + x_atol (at least 2ε|x|).
fn tol(cfg: &MinimizeConfig, x: f64) -> f64 {
    (cfg.x_rtol * x.abs() + cfg.x_atol).max(2.0 * f64::EPSILON * x.abs())
}

/// Error rule: x* lies in the reported bracket up to `noise`, so |x − x*| ≤ converged_to +
/// noise; the bracket is within the stopping rule, width ≤ 4·tol(x) (Brent stops when
/// max(x − a, b − x) ≤ 2·tol(x)); x lies in the bracket. `noise` is the radius around x* where
/// f differs from f* by less than its rounding, so that comparisons there are blind:
/// √(2·δf/|f''(x*)|) with δf = 4ε|f*| (0 where the ordering of f is exact).
fn within(e: &Extremum, exact: f64, noise: f64) {
    assert!(
        (e.x - exact).abs() <= e.converged_to + noise,
        "x = {} vs {exact}: error {:e} > width {:e} + noise {noise:e}",
        e.x,
        (e.x - exact).abs(),
        e.converged_to
    );
    assert!(e.converged_to <= stop_width(e));
    assert!(e.bracket.0 <= e.x && e.x <= e.bracket.1);
    assert_eq!(e.converged_to, e.bracket.1 - e.bracket.0);
    assert!(e.evaluations <= e.config.max_evaluations);
}

/// The stopping rule's width: 4·tol at Brent's last x, an end of the reported bracket (the
/// other end being x itself or, at a bound, the interval's end); a few ulp for the rounding of
/// the bracket ends.
fn stop_width(e: &Extremum) -> f64 {
    let t = tol(&e.config, e.bracket.0).max(tol(&e.config, e.bracket.1));
    4.0 * t * (1.0 + 8.0 * f64::EPSILON)
}

fn noise(f_star: f64, f2: f64) -> f64 {
    (2.0 * 4.0 * f64::EPSILON * f_star.abs() / f2.abs()).sqrt()
}

/// Evaluation bound checked here: the scan, plus twice the golden-section count from the
/// first bracket (`width`) to the stopping width 4·tol, plus 4 (end probes and the final
/// tol-sized steps). Brent's safeguard takes a golden step whenever a parabolic step is not
/// under half the step before last, so the count stays near golden section's even where the
/// parabolas do not help; the factor 2 is this suite's allowance, not a theorem.
fn evaluation_bound(cfg: &MinimizeConfig, width: f64, x: f64) -> usize {
    let golden = ((width / (4.0 * tol(cfg, x))).ln() / (1.0 / 0.618_033_988_75_f64).ln()).ceil();
    cfg.scan_points + 2 * golden.max(0.0) as usize + 4
}

#[test]
fn quadratic_minimum() {
    let r = 0.3;
    for p in PRESETS {
        let cfg = MinimizeConfig::preset(p);
        // (x − r)² is exactly ordered near r (x − r is exact there, Sterbenz): no noise term.
        let e = minimize(ok(|x| (x - r) * (x - r)), -2.0, 3.0, &cfg).unwrap();
        println!(
            "{p:?} quadratic: error {:.1e}, width {:.1e}, {} evaluations",
            (e.x - r).abs(),
            e.converged_to,
            e.evaluations
        );
        within(&e, r, 0.0);
        assert_eq!(e.at_bound, None);
        assert_eq!(e.scan_extrema, 1);
        assert!(e.evaluations <= evaluation_bound(&cfg, 2.0 * 5.0 / (cfg.scan_points - 1) as f64, r));
        // Maximizing the negative is the same point and reports the caller's value.
        let m = maximize(ok(|x| -(x - r) * (x - r)), -2.0, 3.0, &cfg).unwrap();
        assert_eq!((m.x, m.f, m.evaluations), (e.x, -e.f, e.evaluations));
        // The minimum at x = 0: only the absolute tolerance controls it.
        let e = minimize(ok(|x| x * x), -1.0, 2.0, &cfg).unwrap();
        within(&e, 0.0, 0.0);
        assert!(e.converged_to <= 4.0 * cfg.x_atol * (1.0 + 1e-6) + 8.0 * cfg.x_rtol * e.x.abs());
    }
}

#[test]
fn flat_and_kinked_minima() {
    // (x − r)⁴ (f'' = 0: parabolas converge only linearly) and |x − r| (a kink): both
    // exactly ordered in |x − r|, so no noise term.
    let r = 0.3;
    for p in PRESETS {
        let cfg = MinimizeConfig::preset(p);
        let width = 2.0 * 5.0 / (cfg.scan_points - 1) as f64;
        let e = minimize(ok(|x| (x - r).powi(4)), -2.0, 3.0, &cfg).unwrap();
        let k = minimize(ok(|x| (x - r).abs()), -2.0, 3.0, &cfg).unwrap();
        println!(
            "{p:?} quartic: error {:.1e}, {} evaluations; kink: error {:.1e}, {} evaluations",
            (e.x - r).abs(),
            e.evaluations,
            (k.x - r).abs(),
            k.evaluations
        );
        for e in [e, k] {
            within(&e, r, 0.0);
            assert_eq!(e.at_bound, None);
            assert!(e.evaluations <= evaluation_bound(&cfg, width, r));
        }
    }
}

#[test]
fn x_exp_minus_x_maximum() {
    // f = x e^{-x}: maximum 1/e at x = 1, f''(1) = −1/e.
    let f = |x: f64| x * (-x).exp();
    let (f_star, f2) = ((-1.0f64).exp(), -(-1.0f64).exp());
    for p in PRESETS {
        for log in [false, true] {
            let cfg = MinimizeConfig {
                log,
                ..MinimizeConfig::preset(p)
            };
            let (a, b) = if log { (0.01, 100.0) } else { (0.0, 5.0) };
            let e = maximize(ok(f), a, b, &cfg).unwrap();
            println!(
                "{p:?} x e^-x (log {log}): error {:.1e}, width {:.1e}, {} evaluations",
                (e.x - 1.0).abs(),
                e.converged_to,
                e.evaluations
            );
            within(&e, 1.0, noise(f_star, f2));
            assert_eq!(e.at_bound, None);
            // f(x) ≤ f* and f* − f(x) ≈ |f''|(x − 1)²/2, at most that of the bracket width.
            assert!(e.f <= f_star + 4.0 * f64::EPSILON);
            assert!(
                f_star - e.f
                    <= 0.5 * f2.abs() * (e.converged_to + noise(f_star, f2)).powi(2) * 1.01
                        + 4.0 * f64::EPSILON
            );
            let width = if log {
                100.0
            } else {
                2.0 * 5.0 / (cfg.scan_points - 1) as f64
            };
            assert!(e.evaluations <= evaluation_bound(&cfg, width, 1.0));
        }
    }
}

/// 0.8 e^{−(x−1)²/0.1} + e^{−(x−3.1)²/0.1}: local maxima near 1 (0.8) and 3.1 (1). The other
/// bump's tail moves each by at most 0.8·(2·2.1/0.1)e^{−44}/(2/0.1) < 1e-19: negligible.
fn two_maxima(x: f64) -> f64 {
    0.8 * (-(x - 1.0) * (x - 1.0) / 0.1).exp() + (-(x - 3.1) * (x - 3.1) / 0.1).exp()
}

#[test]
fn scan_picks_the_higher_maximum() {
    for p in PRESETS {
        let cfg = MinimizeConfig::preset(p);
        let e = maximize(ok(two_maxima), 0.0, 4.0, &cfg).unwrap();
        println!("{p:?} two maxima: x {}, {} evaluations", e.x, e.evaluations);
        within(&e, 3.1, noise(1.0, 2.0 / 0.1));
        assert_eq!(e.scan_extrema, 2);
        assert_eq!(e.at_bound, None);
        // Started from the lower peak without a scan, Brent finds that local maximum: the
        // scan is what picks the global one.
        let local = maximize_from(ok(two_maxima), (0.0, 2.0), 0.9, &cfg).unwrap();
        within(&local, 1.0, noise(0.8, 1.6 / 0.1));
        assert_eq!(local.scan_extrema, 0);
    }
}

#[test]
fn monotone_function_is_at_bound() {
    for p in PRESETS {
        let cfg = MinimizeConfig::preset(p);
        let e = maximize(ok(|x| x), 0.0, 1.0, &cfg).unwrap();
        assert_eq!((e.x, e.f, e.at_bound), (1.0, 1.0, Some(Bound::Upper)));
        assert!(e.bracket.1 == 1.0 && e.converged_to <= 4.0 * tol(&cfg, 1.0));
        let e = minimize(ok(|x| x), 0.0, 1.0, &cfg).unwrap();
        assert_eq!((e.x, e.at_bound), (0.0, Some(Bound::Lower)));
        println!("{p:?} monotone: {} evaluations", e.evaluations);
        let e = maximize(ok(f64::ln), 1.0, 10.0, &MinimizeConfig { log: true, ..cfg }).unwrap();
        assert_eq!((e.x, e.at_bound), (10.0, Some(Bound::Upper)));
        assert!(e.evaluations <= evaluation_bound(&cfg, 9.0, 10.0));
        // A minimum inside the first grid interval, 0.01 from the end: the end probes find it,
        // and it is not reported at the bound.
        let e = minimize(ok(|x| (x - 0.01) * (x - 0.01)), 0.0, 4.0, &cfg).unwrap();
        within(&e, 0.01, 0.0);
        assert_eq!(e.at_bound, None);
        // Likewise at the upper end.
        let e = maximize(ok(|x| -(x - 3.99) * (x - 3.99)), 0.0, 4.0, &cfg).unwrap();
        within(&e, 3.99, 0.0);
        assert_eq!(e.at_bound, None);
    }
}

#[test]
fn warm_start_from_an_interior_point() {
    let f = |x: f64| x * (-x).exp();
    let (f_star, f2) = ((-1.0f64).exp(), -(-1.0f64).exp());
    for p in PRESETS {
        let cfg = MinimizeConfig::preset(p);
        let e = maximize_from(ok(f), (0.5, 2.0), 0.7, &cfg).unwrap();
        println!("{p:?} warm x e^-x: {} evaluations", e.evaluations);
        within(&e, 1.0, noise(f_star, f2));
        assert_eq!(e.at_bound, None);
        // A warm bracket that misses the optimum (it moved below 1.5): the bound is reported.
        let e = maximize_from(ok(f), (1.5, 3.0), 2.0, &cfg).unwrap();
        assert_eq!((e.x, e.at_bound), (1.5, Some(Bound::Lower)));
        assert!(e.converged_to <= 4.0 * tol(&cfg, e.bracket.1) + 1e-15);
        let e = minimize_from(ok(|x| (x - 0.25) * (x - 0.25)), (0.0, 1.0), 0.9, &cfg).unwrap();
        within(&e, 0.25, 0.0);
    }
}

#[test]
fn budget_is_respected() {
    let calls = Cell::new(0usize);
    let f = |x: f64| {
        calls.set(calls.get() + 1);
        Ok::<_, Infallible>(x * (-x).exp())
    };
    let cfg = MinimizeConfig {
        max_evaluations: 11,
        ..MinimizeConfig::preset(Preset::Accurate)
    };
    let cfg = MinimizeConfig {
        scan_points: 9,
        ..cfg
    };
    match maximize(f, 0.0, 5.0, &cfg) {
        Err(SolveError::MaxEvaluations { evaluations, x }) => {
            assert_eq!(evaluations, 11);
            // The best point so far: within a grid spacing (5/8) of the maximum.
            assert!((x - 1.0).abs() <= 5.0 / 8.0, "{x}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(calls.get(), 11);
    calls.set(0);
    let e = maximize(f, 0.0, 5.0, &MinimizeConfig::default()).unwrap();
    assert_eq!(calls.get(), e.evaluations);
    calls.set(0);
    let e = maximize_from(f, (0.0, 5.0), 0.3, &MinimizeConfig::default()).unwrap();
    assert_eq!(calls.get(), e.evaluations);
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no steady state at {0}")]
struct NoState(f64);

#[test]
fn errors_are_typed() {
    let cfg = MinimizeConfig::default();
    // The caller's error propagates, and nothing is evaluated after it.
    let calls = Cell::new(0usize);
    let f = |x: f64| {
        calls.set(calls.get() + 1);
        if x > 2.0 {
            Err(NoState(x))
        } else {
            Ok(x * (-x).exp())
        }
    };
    let r = maximize(f, 0.0, 4.0, &cfg);
    assert_eq!(r, Err(SolveError::System(NoState(2.5))));
    assert_eq!(calls.get(), 6);
    calls.set(0);
    assert_eq!(
        maximize_from(f, (1.0, 3.0), 2.5, &cfg),
        Err(SolveError::System(NoState(2.5)))
    );
    assert_eq!(calls.get(), 1);
    // NaN and infinite values.
    let r = minimize(ok(|x| if x > 1.0 { f64::NAN } else { x * x }), 0.0, 4.0, &cfg);
    assert_eq!(r, Err(SolveError::NonFinite { x: 1.5 }));
    let r = maximize(ok(|x| if x < 0.5 { f64::INFINITY } else { -x }), 0.0, 4.0, &cfg);
    assert_eq!(r, Err(SolveError::NonFinite { x: 0.0 }));
    let r = minimize(ok(|x| (x - 0.3).ln()), 0.0, 1.0, &cfg);
    assert_eq!(r, Err(SolveError::NonFinite { x: 0.0 }));
    // Every setting and input.
    let bad = |c: MinimizeConfig| minimize(ok(|x| x * x), -1.0, 1.0, &c);
    let name = |r: Result<Extremum, SolveError<Infallible>>| match r {
        Err(SolveError::InvalidConfig { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    for v in [f64::NAN, -1e-9, 1.0, f64::INFINITY] {
        assert_eq!(name(bad(MinimizeConfig { x_rtol: v, ..cfg })), "x_rtol");
    }
    for v in [f64::NAN, -1e-9, f64::INFINITY] {
        assert_eq!(name(bad(MinimizeConfig { x_atol: v, ..cfg })), "x_atol");
    }
    for n in [0, 1, 2] {
        assert_eq!(
            name(bad(MinimizeConfig {
                scan_points: n,
                ..cfg
            })),
            "scan_points"
        );
    }
    assert_eq!(
        name(bad(MinimizeConfig {
            max_evaluations: cfg.scan_points,
            ..cfg
        })),
        "max_evaluations"
    );
    let g = ok(|x| x * x);
    assert_eq!(name(minimize(g, f64::NAN, 1.0, &cfg)), "a");
    let g = ok(|x| x * x);
    assert_eq!(name(minimize(g, 0.0, f64::INFINITY, &cfg)), "b");
    let g = ok(|x| x * x);
    assert_eq!(name(minimize(g, 1.0, 1.0, &cfg)), "b");
    let g = ok(|x| x * x);
    assert_eq!(name(minimize(g, 2.0, 1.0, &cfg)), "b");
    let g = ok(|x| x * x);
    assert_eq!(
        name(minimize(g, 0.0, 1.0, &MinimizeConfig { log: true, ..cfg })),
        "a"
    );
    for x0 in [0.0, 1.0, 2.0, f64::NAN] {
        let g = ok(|x| x * x);
        assert_eq!(name(minimize_from(g, (0.0, 1.0), x0, &cfg)), "x0");
    }
    // Settings are checked before any evaluation.
    calls.set(0);
    let _ = maximize(
        f,
        0.0,
        4.0,
        &MinimizeConfig {
            scan_points: 2,
            ..cfg
        },
    );
    assert_eq!(calls.get(), 0);
    assert!(MinimizeConfig::default().validate().is_ok());
    for p in PRESETS {
        assert!(MinimizeConfig::preset(p).validate().is_ok());
    }
}

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(0.0),
        Just(5e-324),
        Just(1e-300),
        Just(1e-16),
        Just(1e-9),
        Just(0.5),
        Just(1.0),
        Just(-1.0),
        Just(1e300),
        Just(-1e300),
        -10.0..10.0f64,
        0.0..1e-3f64,
    ]
}

/// Unimodal f = c(x − r)² + k(x − r)⁴ (exactly ordered in |x − r|, no noise term) on [a, b]:
/// the minimizer is r clamped to [a, b], within the reported bracket; an r outside gives
/// `at_bound` at the nearer end.
#[test]
fn unimodal_properties() {
    let strat = (
        (-5.0..5.0f64, 0.1..3.0f64, -10.0..10.0f64, 0.0..10.0f64),
        (1e-3..1e3f64, 3usize..40),
        (1e-10..1e-3f64, 0.0..1e-6f64),
    );
    crate::props::seeded_runner(400, 31)
        .run(&strat, |((a, width, r, k), (c, n), (x_rtol, x_atol))| {
            let b = a + width;
            let cfg = MinimizeConfig {
                x_rtol,
                x_atol,
                scan_points: n,
                log: false,
                max_evaluations: 400,
            };
            let f = |x: f64| {
                let d = x - r;
                Ok::<_, Infallible>(c * d * d + k * d * d * d * d)
            };
            let e = minimize(f, a, b, &cfg).unwrap();
            let exact = r.clamp(a, b);
            prop_assert!(e.evaluations <= cfg.max_evaluations);
            prop_assert!(e.bracket.0 <= e.x && e.x <= e.bracket.1);
            if r <= a || r >= b {
                let end = if r <= a {
                    (a, Bound::Lower)
                } else {
                    (b, Bound::Upper)
                };
                prop_assert_eq!((e.x, e.at_bound), (end.0, Some(end.1)));
            } else {
                prop_assert!(
                    (e.x - exact).abs() <= e.converged_to,
                    "{} vs {exact}: {:e}",
                    e.x,
                    e.converged_to
                );
                prop_assert!(e.converged_to <= stop_width(&e));
            }
            Ok(())
        })
        .unwrap();
}

/// Random and extreme settings and intervals: a result with finite numbers or a typed error,
/// the budget respected, never a panic.
#[test]
fn minimize_is_total() {
    let strat = (
        (special(), special(), 0usize..50, 0usize..200),
        (special(), special(), special(), any::<bool>()),
    );
    crate::props::seeded_runner(2000, 37)
        .run(&strat, |((x_rtol, x_atol, n, max), (a, b, s, log))| {
            let cfg = MinimizeConfig {
                x_rtol,
                x_atol,
                scan_points: n,
                log,
                max_evaluations: max,
            };
            let calls = Cell::new(0usize);
            let f = |x: f64| {
                calls.set(calls.get() + 1);
                Ok::<_, Infallible>((x - s).sin() * x.abs().sqrt() + s * 1e-3)
            };
            match minimize(f, a, b, &cfg) {
                Ok(e) => {
                    prop_assert!(e.x.is_finite() && e.f.is_finite() && e.converged_to >= 0.0);
                    prop_assert!(e.evaluations <= max && calls.get() == e.evaluations);
                }
                Err(SolveError::InvalidConfig { .. } | SolveError::NonFinite { .. }) => {}
                Err(SolveError::MaxEvaluations { evaluations, .. }) => prop_assert_eq!(evaluations, max),
                Err(other) => prop_assert!(false, "{other:?}"),
            }
            prop_assert!(calls.get() <= max);
            let mid = 0.5 * (a + b);
            calls.set(0);
            if let Ok(e) = maximize_from(f, (a, b), mid, &cfg) {
                prop_assert!(e.x.is_finite() && e.evaluations <= max);
            }
            prop_assert!(calls.get() <= max);
            Ok(())
        })
        .unwrap();
}
