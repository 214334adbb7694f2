//! Seeded property tests: random and extreme settings and inputs give a result or a typed
//! error, never a panic or an unbounded loop (every budget below is finite and small).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use solve::continuation::{ContinuationConfig, follow};
use solve::ode::{Event, Method, OdeConfig, OdeSystem, integrate};
use solve::root::{RootConfig, find_root, scan_brackets};
use std::convert::Infallible;

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(1e-300),
        Just(1e-16),
        Just(1e-9),
        Just(1.0),
        Just(-1.0),
        Just(1e300),
        Just(-1e300),
        -10.0..10.0f64,
        0.0..1e-3f64,
    ]
}

fn runner(cases: u32) -> TestRunner {
    seeded_runner(cases, 11)
}

/// A reproducible proptest runner: `cases` cases from the ChaCha seed `[seed; 32]`, nothing
/// persisted (shared with the Newton properties).
pub(crate) fn seeded_runner(cases: u32, seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// y'' = -k y (+ y² for blow-up when c ≠ 0).
struct Sys {
    k: f64,
    c: f64,
}
impl OdeSystem<2> for Sys {
    type Error = Infallible;
    fn rhs(&self, _x: f64, y: &[f64; 2]) -> Result<[f64; 2], Infallible> {
        Ok([y[1], -self.k * y[0] + self.c * y[0] * y[0]])
    }
}

#[test]
fn integrate_is_total() {
    let strat = (
        (special(), special(), prop::option::of(special())),
        (special(), 1usize..3000, any::<bool>()),
        (special(), special(), special(), special()),
        (special(), special(), any::<bool>()),
    );
    runner(600)
        .run(
            &strat,
            |((rtol, atol, h0), (step, max_steps, use_rk4), (x0, x_end, y0, y1), (k, c, ev))| {
                let cfg = OdeConfig {
                    method: if use_rk4 {
                        Method::Rk4 { step, max_steps }
                    } else {
                        Method::DormandPrince {
                            rtol,
                            atol,
                            initial_step: h0,
                            max_steps,
                        }
                    },
                };
                let event = |_x: f64, y: &[f64; 2]| y[0];
                let event: Option<Event<'_, 2>> = if ev { Some(&event) } else { None };
                if let Ok(t) = integrate(&Sys { k, c }, x0, [y0, y1], x_end, &cfg, event) {
                    prop_assert!(t.xs.len() == t.ys.len() && !t.xs.is_empty());
                    prop_assert!(t.ys.iter().flatten().all(|v| v.is_finite()));
                    prop_assert!(t.info.steps + t.info.rejected <= max_steps);
                    let mid = 0.5 * (t.xs[0] + t.xs[t.xs.len() - 1]);
                    if let Some(y) = t.at(mid) {
                        prop_assert!(y.iter().all(|v| v.is_finite()));
                    }
                }
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn roots_and_scans_are_total() {
    let strat = (
        (special(), special(), 0usize..300),
        (special(), special(), special()),
        (0usize..200, any::<bool>()),
    );
    runner(2000)
        .run(&strat, |((x_tol, f_tol, it), (a, b, s), (n, log))| {
            let cfg = RootConfig {
                x_tol,
                f_tol,
                max_iterations: it,
            };
            let f = |x: f64| Ok::<_, Infallible>((x - s).sin() * x.abs().sqrt() + s * 1e-3);
            if let Ok(r) = find_root(f, a, b, &cfg) {
                prop_assert!(r.x.is_finite() && r.f.is_finite() && r.iterations <= it);
            }
            let scan = scan_brackets(f, a, b, n, log);
            prop_assert!(scan.samples.len() <= n.max(2));
            Ok(())
        })
        .unwrap();
}

#[test]
fn follow_is_total() {
    let strat = (
        (special(), special(), special(), 2usize..400),
        (special(), special(), special(), special()),
        (special(), special(), special()),
    );
    runner(400)
        .run(
            &strat,
            |((ds, ds_min, ds_max, max_points), (x0, p0, dir, fd), (lo, hi, a))| {
                let cfg = ContinuationConfig {
                    ds,
                    ds_min,
                    ds_max,
                    max_points,
                    x_range: (lo, hi),
                    p_range: (f64::NEG_INFINITY, f64::INFINITY),
                    direction: dir,
                    corrector: RootConfig::default(),
                    fd_step: fd,
                };
                let r = |x: f64, p: f64| Ok::<_, Infallible>(x * x * x - a * x - p);
                if let Ok(b) = follow(r, (x0, p0), &cfg) {
                    prop_assert!(b.points.len() <= max_points);
                    prop_assert!(b.points.iter().all(|(x, p)| x.is_finite() && p.is_finite()));
                }
                // Valid settings with an extreme start or parameter.
                let cfg = ContinuationConfig {
                    max_points: max_points.min(100),
                    ..ContinuationConfig::default()
                };
                if let Ok(b) = follow(r, (x0, p0), &cfg) {
                    prop_assert!(b.points.len() <= cfg.max_points);
                }
                Ok(())
            },
        )
        .unwrap();
}
