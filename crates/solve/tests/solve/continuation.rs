//! Pseudo-arclength continuation through folds.

use solve::continuation::{
    BranchEnd, ContinuationConfig, FoldKind, Probe, drop_noise_folds, fold_kind, follow, follow_both_ways,
    follow_to_first_fold,
};
use solve::root::{RootConfig, find_root, scan_brackets};
use solve::{Preset, SolveError};
use std::cell::Cell;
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
        "parabola: {} points, folds {:?}, end {:?}",
        b.points.len(),
        b.folds,
        b.end
    );
    assert!(matches!(b.end, BranchEnd::LeftBox { p, .. } if p > 1.0));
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
            matches!(b.end, BranchEnd::LeftBox { x, .. } if x > 2.0),
            "{:?}",
            b.end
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
    assert_eq!(b.end, BranchEnd::Closed);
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
        matches!(b.end, BranchEnd::ResidualFailed { x, .. } if x > 0.49),
        "{:?}",
        b.end
    );
    assert!(b.points.len() > 10 && b.points.iter().all(|&(x, _)| x <= 0.5));
    // max_points.
    let cfg = ContinuationConfig {
        max_points: 7,
        ..ContinuationConfig::default()
    };
    let b = follow(ok(|x, p| x - p), (0.0, 0.0), &cfg).unwrap();
    assert_eq!((b.points.len(), b.end), (7, BranchEnd::MaxPoints));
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

#[test]
fn the_probe_caches_by_bits_and_keeps_the_last_error() {
    let calls = Cell::new(0);
    let mut probe = Probe::new(|x: f64, p: f64| {
        calls.set(calls.get() + 1);
        if x < 0.0 {
            Err(format!("x = {x} < 0"))
        } else {
            Ok(x * x - p)
        }
    });
    assert!(probe.is_empty());
    assert_eq!(probe.eval(2.0, 1.0), Ok(3.0));
    assert_eq!(probe.eval(2.0, 1.0), Ok(3.0));
    assert_eq!(calls.get(), 1, "the second evaluation is a cache hit");
    assert_eq!(probe.cached(2.0, 1.0), Some(3.0));
    // Keyed by bits: the next float, and −0 against +0, are other points.
    assert_eq!(probe.cached(2.0, f64::from_bits(1f64.to_bits() + 1)), None);
    assert_eq!(probe.eval(0.0, 0.0), Ok(0.0));
    assert_eq!(probe.eval(-0.0, 0.0), Ok(0.0));
    assert_eq!((probe.len(), probe.calls(), calls.get()), (3, 3, 3));
    // Errors are kept, not cached: the failing point is evaluated again.
    let e = Err("x = -1 < 0".to_string());
    assert_eq!(probe.eval(-1.0, 0.0), e);
    assert_eq!(probe.eval(-1.0, 0.0), e);
    assert_eq!((probe.len(), probe.calls(), calls.get()), (3, 5, 5));
    assert_eq!(probe.cached(-1.0, 0.0), None);
    // A later success does not clear the last error; taking it does.
    assert_eq!(probe.eval(3.0, 0.0), Ok(9.0));
    assert_eq!(probe.last_error().map(String::as_str), Some("x = -1 < 0"));
    assert_eq!(probe.take_last_error().as_deref(), Some("x = -1 < 0"));
    assert_eq!(probe.last_error(), None);
}

/// The folds of r = p − g(x) are the zeros of g' (exact ones here by Brent on g', to 1e-12).
/// A fold is refined by Brent on the central difference of ∂r/∂x along the branch, so it lies
/// within the corrector's x_tol of the zero of that difference, which is biased from the zero
/// of g' by h²|g'''|/6 / |g''| (h = fd_step·max(1, |x|)); tolerance: 10 times the sum.
fn fold_tol(cfg: &ContinuationConfig, x: f64, g2: f64, g3: f64) -> f64 {
    let h = cfg.fd_step * x.abs().max(1.0);
    10.0 * (cfg.corrector.x_tol + h * h * g3.abs() / 6.0 / g2.abs())
}

#[test]
fn two_ways_through_an_s_curve_finds_both_folds_in_order() {
    // r = p − (x³ − x): fold maximum at x = −1/√3, p = 2/(3√3), minimum at (1/√3, −2/(3√3)).
    let r = |x: f64, p: f64| p - (x * x * x - x);
    let (xf, pf) = (1.0 / 3f64.sqrt(), 2.0 / (3.0 * 3f64.sqrt()));
    let cfg = ContinuationConfig {
        x_range: (-2.0, 2.0),
        ..ContinuationConfig::default()
    };
    let mut probe = Probe::new(ok(r));
    let mut b = follow_both_ways(|x, p| probe.eval(x, p), (0.0, 0.0), &cfg).unwrap();
    // Backward (p decreasing from the start) is x increasing here: orient toward increasing x.
    assert!(b.points[0].0 > b.points[b.points.len() - 1].0);
    b.reverse();
    assert!(
        matches!(b.ends, [BranchEnd::LeftBox { x: a, .. }, BranchEnd::LeftBox { x: z, .. }] if a < -2.0 && z > 2.0),
        "{:?}",
        b.ends
    );
    assert!(
        b.points.windows(2).all(|w| w[1].0 > w[0].0),
        "a graph over x, in order"
    );
    on_curve(&b.points, r, 10.0);
    let kinds: Vec<_> = b.folds.iter().map(|&f| fold_kind(&b.points, f)).collect();
    assert_eq!(kinds, [Some(FoldKind::Maximum), Some(FoldKind::Minimum)]);
    for (&(x, p), (xe, pe)) in b.folds.iter().zip([(-xf, pf), (xf, -pf)]) {
        // g'' = 6x, g''' = 6.
        let tol = fold_tol(&cfg, xe, 6.0 * xe, 6.0);
        println!(
            "fold ({x}, {p}): errors {:.1e} {:.1e}, tol {tol:.1e}",
            x - xe,
            p - pe
        );
        assert!(
            (x - xe).abs() <= tol && (p - pe).abs() <= tol,
            "({x}, {p}) vs ({xe}, {pe})"
        );
    }
    // Every point carries its residual in the probe; the forward half's start (r there and
    // the 4 points of its ∇r, at least) repeats the backward half's, so those are cache hits.
    assert!(b.points.iter().all(|&(x, p)| probe.cached(x, p) == Some(r(x, p))));
    assert_eq!(probe.calls(), probe.len());
    assert!(
        b.evaluations >= probe.calls() + 5,
        "{} vs {}",
        b.evaluations,
        probe.calls()
    );
}

#[test]
fn two_ways_round_a_circle_closes_once() {
    let r = |x: f64, p: f64| x * x + p * p - 1.0;
    let cfg = ContinuationConfig::default();
    let b = follow_both_ways(ok(r), (1.0, 0.0), &cfg).unwrap();
    assert_eq!(b.ends, [BranchEnd::Closed, BranchEnd::Closed]);
    // Only the backward half was traced: the same points as one `follow` against
    // `direction`, reversed, at the same cost.
    let once = follow(
        ok(r),
        (1.0, 0.0),
        &ContinuationConfig {
            direction: -1.0,
            ..cfg
        },
    )
    .unwrap();
    assert_eq!(once.end, BranchEnd::Closed);
    assert_eq!(b.points, once.points.iter().rev().copied().collect::<Vec<_>>());
    assert_eq!(b.evaluations, once.evaluations);
    on_curve(&b.points, r, 1.0);
    // Once round: the traversed angle is 2π to within the closing distance, the last point
    // being within ds/2 ≤ ds_max/2 of the start (chord 2 sin(θ/2)).
    let turn: f64 = b
        .points
        .windows(2)
        .map(|w| {
            let d = w[1].1.atan2(w[1].0) - w[0].1.atan2(w[0].0);
            (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        })
        .sum();
    let slack = 2.0 * (0.25 * cfg.ds_max).asin();
    assert!(
        (turn.abs() - std::f64::consts::TAU).abs() <= slack,
        "turned {turn}"
    );
    // Folds at p = 1 then p = −1 in the joined order (the backward half reversed).
    let kinds: Vec<_> = b.folds.iter().map(|&f| fold_kind(&b.points, f)).collect();
    assert_eq!(kinds, [Some(FoldKind::Maximum), Some(FoldKind::Minimum)]);
    for (&(x, p), pe) in b.folds.iter().zip([1.0, -1.0]) {
        assert!(x.abs() <= 1e-8 && (p - pe).abs() <= 1e-8, "({x}, {p})");
    }
}

#[test]
fn the_noise_filter_drops_tiny_fold_pairs_and_keeps_the_physical_pair() {
    // p = g(x) = x³ − x + ε sin(kx): where |3x² − 1| < εk (near the physical folds ±1/√3)
    // the wiggle makes g' change sign twice more, a pair of tiny folds on each side.
    let (eps, k) = (1e-3, 120.0);
    let g = move |x: f64| x * x * x - x + eps * (k * x).sin();
    let g1 = move |x: f64| 3.0 * x * x - 1.0 + eps * k * (k * x).cos();
    let g2 = move |x: f64| 6.0 * x - eps * k * k * (k * x).sin();
    let g3 = move |x: f64| 6.0 - eps * k * k * k * (k * x).cos();
    let r = move |x: f64, p: f64| p - g(x);
    // Steps of at most a tenth of the wiggle's wavelength 2π/k ≈ 0.052, so none is jumped.
    let cfg = ContinuationConfig {
        x_range: (-2.0, 2.0),
        ds: 0.005,
        ds_max: 0.005,
        max_points: 10_000,
        ..ContinuationConfig::default()
    };
    let mut b = follow_both_ways(ok(r), (0.0, g(0.0)), &cfg).unwrap();
    b.reverse();
    // Every zero of g' is found as a fold, in order, refined.
    let scan = scan_brackets(|x| Ok::<_, Infallible>(g1(x)), -2.0, 2.0, 40_001, false);
    let exact: Vec<f64> = scan
        .brackets
        .iter()
        .map(|&(a, c)| {
            find_root(|x| Ok::<_, Infallible>(g1(x)), a, c, &RootConfig::default())
                .unwrap()
                .x
        })
        .collect();
    assert_eq!(b.folds.len(), 6, "{:?} vs {exact:?}", b.folds);
    assert_eq!(exact.len(), 6);
    for (&(x, p), &xe) in b.folds.iter().zip(&exact) {
        let tol = fold_tol(&cfg, xe, g2(xe), g3(xe));
        assert!(
            (x - xe).abs() <= tol && (p - g(xe)).abs() <= tol,
            "({x}, {p}) vs {xe}: tol {tol:e}"
        );
    }
    let raw = b.folds.clone();
    let ends = (b.points[0].1, b.points[b.points.len() - 1].1);
    // The rule: a tiny pair lies within half a wavelength π/k where |g'| ≤ εk, so its
    // excursion in p is at most 2ε (the wiggle) + εk·π/k (the cubic) = (2 + π)ε; tolerance
    // 10ε (|p| < 1 here, so the scale max(1, |p|) is 1). The physical pair's excursion is
    // ≈ 4/(3√3) ≈ 0.77, far above.
    let tol = 10.0 * eps;
    let gaps: Vec<f64> = raw.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    let tiny = gaps
        .iter()
        .filter(|&&d| d <= (2.0 + std::f64::consts::PI) * eps)
        .count();
    assert_eq!(tiny, 4, "{gaps:?}");
    assert!(gaps.iter().any(|&d| d > 0.7), "{gaps:?}");
    // With a zero tolerance nothing goes.
    let mut none = raw.clone();
    assert_eq!(drop_noise_folds(&mut none, ends, 0.0), Ok(0));
    assert_eq!(none, raw);
    let mut kept = raw.clone();
    assert_eq!(drop_noise_folds(&mut kept, ends, tol), Ok(4));
    let kinds: Vec<_> = kept.iter().map(|&f| fold_kind(&b.points, f)).collect();
    assert_eq!(
        kinds,
        [Some(FoldKind::Maximum), Some(FoldKind::Minimum)],
        "{kept:?}"
    );
    // The kept pair are raw folds, the outermost in p of their clusters: the kept maximum
    // bounds every fold's p from above, the minimum from below.
    assert!(kept.iter().all(|f| raw.contains(f)));
    assert!(
        raw.iter().all(|f| f.1 <= kept[0].1 && f.1 >= kept[1].1),
        "{raw:?} / {kept:?}"
    );
    assert!(kept[0].0 < 0.0 && kept[1].0 > 0.0);
    // Bad tolerances are typed errors.
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        assert!(matches!(
            drop_noise_folds(&mut kept.clone(), ends, bad),
            Err(SolveError::InvalidConfig { name: "tol", .. })
        ));
    }
    // A fold with no branch point of another p has no kind.
    assert_eq!(fold_kind(&[(0.0, 1.0), (2.0, 1.0)], (1.0, 1.0)), None);
}

#[test]
fn a_failing_residual_ends_the_branch_with_the_callers_error() {
    let failing = |x: f64, p: f64| if x > 0.5 { Err("refused") } else { Ok(x - p) };
    let cfg = ContinuationConfig {
        x_range: (-1.0, 1.0),
        ..ContinuationConfig::default()
    };
    let b = follow(failing, (0.0, 0.0), &cfg).unwrap();
    assert!(
        matches!(b.end, BranchEnd::ResidualFailed { x, error: Some("refused"), .. } if x > 0.49),
        "{:?}",
        b.end
    );
    // A non-finite residual carries no error.
    let nan = |x: f64, p: f64| Ok::<_, &str>(if x > 0.5 { f64::NAN } else { x - p });
    let b = follow(nan, (0.0, 0.0), &cfg).unwrap();
    assert!(
        matches!(b.end, BranchEnd::ResidualFailed { error: None, .. }),
        "{:?}",
        b.end
    );
    // Both ways through a probe: one end leaves the box, the other carries the error, which
    // the probe kept too.
    let mut probe = Probe::new(failing);
    let b = follow_both_ways(|x, p| probe.eval(x, p), (0.0, 0.0), &cfg).unwrap();
    assert!(
        matches!(
            &b.ends,
            [BranchEnd::LeftBox { x: a, .. }, BranchEnd::ResidualFailed { x: z, error: Some("refused"), .. }]
                if *a < -1.0 && *z > 0.49
        ),
        "{:?}",
        b.ends
    );
    assert_eq!(probe.last_error(), Some(&"refused"));
    // Mapped to physical coordinates (say x = ln w), the error is kept.
    let end = b.ends[1].clone().map_coords(|x, p| (x.exp(), p));
    assert!(
        matches!(end, BranchEnd::ResidualFailed { x, error: Some("refused"), .. } if x > 0.49f64.exp()),
        "{end:?}"
    );
    assert_eq!(
        BranchEnd::<&str>::LeftBox { x: 0.0, p: 2.0 }.map_coords(|x, p| (x.exp(), -p)),
        BranchEnd::LeftBox { x: 1.0, p: -2.0 }
    );
    assert_eq!(
        BranchEnd::<&str>::Closed.map_coords(|x, p| (x.exp(), p)),
        BranchEnd::Closed
    );
    // The chunked trace ends the same way.
    let b = follow_to_first_fold(failing, (0.0, 0.0), &cfg, 4).unwrap();
    assert!(
        matches!(b.end, BranchEnd::ResidualFailed { x, error: Some("refused"), .. } if x > 0.49),
        "{:?}",
        b.end
    );
    assert!(b.points.len() > 10 && b.folds.is_empty());
}

#[test]
fn the_chunked_trace_stops_at_the_first_fold() {
    // r = x³ − x − p from x = −2: the first fold is the maximum of p at x = −1/√3.
    let r = |x: f64, p: f64| x * x * x - x - p;
    let (xf, pf) = (1.0 / 3f64.sqrt(), 2.0 / (3.0 * 3f64.sqrt()));
    // Each chunk restarts at the first step ds: the largest, as the corrector halves it
    // where needed (otherwise the chunks crawl at ds).
    let cfg = ContinuationConfig {
        x_range: (-2.0, 2.0),
        ds: 0.1,
        ds_max: 0.1,
        ..ContinuationConfig::default()
    };
    let whole = follow(ok(r), (-2.0, -6.0), &cfg).unwrap();
    let b = follow_to_first_fold(ok(r), (-2.0, -6.0), &cfg, 4).unwrap();
    assert_eq!(b.end, BranchEnd::FoldReached);
    assert_eq!(b.folds.len(), 1, "{:?}", b.folds);
    let (x, p) = b.folds[0];
    // g = x³ − x: g'' = 6x, g''' = 6.
    let tol = fold_tol(&cfg, xf, 6.0 * xf, 6.0);
    assert!((x + xf).abs() <= tol && (p - pf).abs() <= tol, "({x}, {p})");
    assert_eq!(fold_kind(&b.points, b.folds[0]), Some(FoldKind::Maximum));
    on_curve(&b.points, r, 10.0);
    // It stopped within a chunk of the fold: fewer points and evaluations than the whole
    // branch, and no point more than a chunk (3 steps of at most ds_max) past it.
    println!(
        "chunked: {} points, {} evaluations; whole: {}, {}",
        b.points.len(),
        b.evaluations,
        whole.points.len(),
        whole.evaluations
    );
    assert!(b.points.len() < whole.points.len() && b.evaluations < whole.evaluations);
    let past = |q: &(f64, f64)| (q.0 - x).hypot(q.1 - p);
    assert!(
        b.points
            .iter()
            .filter(|q| q.0 > x)
            .all(|q| past(q) <= 3.0 * cfg.ds_max),
        "{:?}",
        b.points.last()
    );
    // Without a fold: the budget ends it (the last chunk may pass it by chunk_points − 2),
    // or the box does.
    let line = |x: f64, p: f64| x - p;
    let budget = ContinuationConfig { max_points: 5, ..cfg };
    let b = follow_to_first_fold(ok(line), (0.0, 0.0), &budget, 4).unwrap();
    assert_eq!(b.end, BranchEnd::MaxPoints);
    assert!((5..=5 + 4 - 2).contains(&b.points.len()), "{}", b.points.len());
    let b = follow_to_first_fold(ok(line), (0.0, 0.0), &cfg, 4).unwrap();
    assert!(
        matches!(b.end, BranchEnd::LeftBox { x, .. } if x > 2.0),
        "{:?}",
        b.end
    );
    assert!(b.folds.is_empty());
    assert!(matches!(
        follow_to_first_fold(ok(line), (0.0, 0.0), &cfg, 1),
        Err(SolveError::InvalidConfig {
            name: "chunk_points",
            ..
        })
    ));
}
