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

mod adaptive {
    use super::ok;
    use solve::SolveError;
    use solve::root::{
        RootConfig, ScanConfig, accept_pairs, find_root, find_root_from, paired_polish, scan_adaptive,
        scan_brackets, secant_pair_step,
    };
    use std::cell::Cell;

    fn cfg(points: usize, stride: usize, log: bool) -> ScanConfig {
        ScanConfig {
            points,
            stride,
            log,
            bend: 0.5,
        }
    }

    /// stride 1 is the plain scan: the same samples and brackets.
    #[test]
    fn stride_one_is_the_fine_scan() {
        let f = |x: f64| (x - 0.3) * (x + 1.1) * (x - 2.05);
        let fine = scan_brackets(ok(f), -2.0, 3.0, 41, false);
        let ad = scan_adaptive(ok(f), -2.0, 3.0, &cfg(41, 1, false)).unwrap();
        assert_eq!(fine.brackets, ad.brackets);
        let xs = |s: &solve::root::Scan<std::convert::Infallible>| {
            s.samples.iter().map(|p| p.0).collect::<Vec<_>>()
        };
        assert_eq!(xs(&fine), xs(&ad));
    }

    /// A residual shaped like the incline's (≈ c/w for small w, three roots within a factor
    /// of 5 near w = 0.1–0.5, vanishing from below at large w) on the incline's log grid: the
    /// adaptive scan finds the fine scan's brackets, exactly, with far fewer evaluations.
    #[test]
    fn finds_the_fine_brackets_of_a_power_law_with_three_close_roots() {
        let f = |w: f64| -(w - 0.112) * (w - 0.247) * (w - 0.536) / (w * w * w * w * (1.0 + w));
        let fine = scan_brackets(ok(f), 1e-6, 20.0, 72, true);
        assert_eq!(fine.brackets.len(), 3);
        let n = Cell::new(0);
        let counted = |w: f64| {
            n.set(n.get() + 1);
            Ok::<f64, std::convert::Infallible>(f(w))
        };
        let ad = scan_adaptive(counted, 1e-6, 20.0, &cfg(72, 8, true)).unwrap();
        assert_eq!(ad.brackets, fine.brackets);
        assert_eq!(n.get(), ad.samples.len());
        println!("adaptive: {} of 72 evaluations", n.get());
        assert!(n.get() <= 36, "{} evaluations", n.get());
    }

    /// The fine scan finds brackets next to the edge of the domain (f fails beyond x = 4.3);
    /// the adaptive scan refines that edge down to the fine spacing and finds them too.
    #[test]
    fn refines_the_edge_of_the_domain() {
        let f = |x: f64| if x > 4.3 { Err("no column") } else { Ok(x - 4.2) };
        let fine = scan_brackets(f, 0.0, 10.0, 101, false);
        let ad = scan_adaptive(f, 0.0, 10.0, &cfg(101, 16, false)).unwrap();
        assert_eq!(fine.brackets, ad.brackets);
        assert_eq!(ad.brackets.len(), 1);
        assert!(
            ad.samples
                .iter()
                .any(|(x, r)| (*x - 4.3).abs() < 1e-12 && r.is_ok())
        );
    }

    /// A pair of roots without a sign change at the coarse points is found through the local
    /// minimum of |f| next to it.
    #[test]
    fn finds_a_hidden_pair_next_to_a_local_minimum() {
        let f = |x: f64| (x - 5.05) * (x - 5.35) + 0.01 * (x - 5.2) * (x - 5.2) * (x - 5.2) * (x - 5.2);
        let fine = scan_brackets(ok(f), 0.0, 10.0, 101, false);
        assert_eq!(fine.brackets.len(), 2);
        let ad = scan_adaptive(ok(f), 0.0, 10.0, &cfg(101, 16, false)).unwrap();
        assert_eq!(ad.brackets, fine.brackets);
    }

    /// Driving the resumable state by hand gives the scan of `scan_adaptive`; the brackets
    /// between passes are those of the samples so far; a wrong batch length is refused.
    #[test]
    fn resumable_scan_matches_and_checks_its_batches() {
        use solve::root::AdaptiveScan;
        let f = |w: f64| -(w - 0.112) * (w - 0.247) * (w - 0.536) / (w * w * w * w * (1.0 + w));
        let c = cfg(72, 8, true);
        let mut st = AdaptiveScan::<std::convert::Infallible>::new(1e-6, 20.0, &c).unwrap();
        let first = st.next_batch();
        assert_eq!(first, st.next_batch(), "the pending batch is handed out again");
        assert!(st.feed(vec![Ok(1.0)]).is_err());
        st.feed(first.iter().map(|&w| Ok(f(w))).collect()).unwrap();
        // After the first pass: one coarse sign change (three roots inside it).
        assert_eq!(st.brackets().len(), 1);
        loop {
            let xs = st.next_batch();
            if xs.is_empty() {
                break;
            }
            st.feed(xs.iter().map(|&w| Ok(f(w))).collect()).unwrap();
        }
        let manual = st.finish();
        let auto = scan_adaptive(ok(f), 1e-6, 20.0, &c).unwrap();
        assert_eq!(manual.brackets, auto.brackets);
        assert_eq!(manual.samples.len(), auto.samples.len());
    }

    #[test]
    fn bad_settings_are_typed_errors() {
        for (c, name) in [
            (cfg(1, 1, false), "points"),
            (cfg(10, 0, false), "stride"),
            (
                ScanConfig {
                    bend: f64::NAN,
                    ..cfg(10, 2, false)
                },
                "bend",
            ),
        ] {
            match scan_adaptive(ok(|x| x), 0.0, 1.0, &c) {
                Err(SolveError::InvalidConfig { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{other:?}"),
            }
        }
        // Non-finite ends or a log scan through 0: an empty scan, as scan_brackets.
        assert!(
            scan_adaptive(ok(|x| x), -1.0, 1.0, &cfg(10, 2, true))
                .unwrap()
                .samples
                .is_empty()
        );
        assert!(
            scan_adaptive(ok(|x| x), f64::NAN, 1.0, &cfg(10, 2, false))
                .unwrap()
                .samples
                .is_empty()
        );
        // A stride beyond the grid starts from the two ends.
        let s = scan_adaptive(ok(|x| x - 0.5), 0.0, 1.0, &cfg(10, 100, false)).unwrap();
        assert_eq!(s.brackets.len(), 1);
    }

    /// find_root_from uses the given end values (no evaluation spent on them) and agrees
    /// with find_root.
    #[test]
    fn find_root_from_known_ends() {
        let n = Cell::new(0);
        let f = |x: f64| {
            n.set(n.get() + 1);
            Ok::<f64, std::convert::Infallible>(x.cos())
        };
        let c = RootConfig::default();
        let a = find_root_from(f, (1.0, 1f64.cos()), (2.0, 2f64.cos()), &c).unwrap();
        assert_eq!(n.get(), a.iterations);
        let b = find_root(ok(f64::cos), 1.0, 2.0, &c).unwrap();
        assert_eq!(a.x, b.x);
        assert!(matches!(
            find_root_from(ok(f64::cos), (1.0, 1.0), (2.0, 2.0), &c),
            Err(SolveError::NoBracket { .. })
        ));
        assert!(matches!(
            find_root_from(ok(f64::cos), (1.0, f64::NAN), (2.0, -1.0), &c),
            Err(SolveError::InvalidConfig { .. })
        ));
    }

    const ROOT: f64 = 0.686_300_791_5;

    /// A smooth test function with a simple root at ROOT, curvature ratio f''/2f' ≈ −1.9.
    fn f(x: f64) -> Result<f64, std::convert::Infallible> {
        Ok((-(x - ROOT) * 3.0).exp_m1() * (1.0 + x * x))
    }

    fn both(
        mut g: impl FnMut(f64) -> Result<f64, std::convert::Infallible>,
    ) -> impl FnMut([f64; 2]) -> [Result<f64, std::convert::Infallible>; 2] {
        move |[a, b]| [g(a), g(b)]
    }

    /// One paired round: exact on a line; on a parabola the new error is c·e·(e − h) with
    /// c = f''/(2f') (the chord's error), to rounding.
    #[test]
    fn secant_pair_step_is_the_chord_root() {
        let line = |x: f64| Ok::<f64, std::convert::Infallible>(2.0 * (x - 0.3));
        let s = secant_pair_step(both(line), 0.5, 0.01, (0.0, 1.0)).unwrap();
        assert!((s.next - 0.3).abs() <= 4.0 * f64::EPSILON, "{}", s.next);
        assert_eq!(s.points, [0.5, 0.51]);
        // f = (x − r) + k(x − r)²: chord root error k·e·(e + h)/(1 + k(2e + h)) for the points
        // r + e, r + e + h.
        let (r, k) = (0.4, 0.7);
        let para = move |x: f64| Ok::<f64, std::convert::Infallible>((x - r) + k * (x - r) * (x - r));
        let (e, h) = (1e-2, 3e-3);
        let s = secant_pair_step(both(para), r + e, h, (0.0, 1.0)).unwrap();
        let predicted = k * e * (e + h) / (1.0 + k * (2.0 * e + h));
        assert!(
            ((s.next - r) - predicted).abs() <= 1e-15,
            "{} vs {predicted}",
            s.next - r
        );
        // The offset flips side at the boundary; a flat chord or bad input is refused.
        let s = secant_pair_step(both(line), 0.995, 0.01, (0.0, 1.0)).unwrap();
        assert_eq!(s.points[1], 0.995 - 0.01);
        let flat = |_x: f64| Ok::<f64, std::convert::Infallible>(1.0);
        assert!(matches!(
            secant_pair_step(both(flat), 0.5, 0.01, (0.0, 1.0)),
            Err(SolveError::LeftInterval { .. })
        ));
        assert!(matches!(
            secant_pair_step(both(line), 0.5, 0.0, (0.0, 1.0)),
            Err(SolveError::InvalidConfig { name: "h", .. })
        ));
        assert!(matches!(
            secant_pair_step(both(line), 1.5, 0.1, (0.0, 1.0)),
            Err(SolveError::InvalidConfig { name: "x", .. })
        ));
    }

    /// Paired rounds converge quadratically from a root known to 1e-3: the returned iterate is
    /// within its error estimate of the root, in two or three rounds; failures are typed.
    #[test]
    fn paired_polish_converges_and_bounds_its_error() {
        let c = RootConfig::default();
        for start in [ROOT * (1.0 + 1e-3), ROOT * (1.0 - 1e-2)] {
            let mut calls = 0;
            let p = paired_polish(
                |xs: [f64; 2]| {
                    calls += 1;
                    [f(xs[0]), f(xs[1])]
                },
                start,
                1e-4 * start,
                (0.5, 0.9),
                1e-12,
                &c,
            )
            .unwrap();
            assert!(
                (p.x - ROOT).abs() <= p.step.max(4.0 * f64::EPSILON),
                "{} {:e}",
                p.x,
                p.step
            );
            assert!(p.step <= c.x_tol + 1e-12 * p.x.abs(), "{:e}", p.step);
            assert_eq!(p.evaluations, 2 * calls);
            assert!(calls <= 4, "{calls} rounds from {start}");
        }
        assert!(matches!(
            paired_polish(both(f), 0.85, 1e-3, (0.8, 0.9), 1e-12, &c),
            Err(SolveError::LeftInterval { .. })
        ));
        let one = RootConfig {
            max_iterations: 2,
            ..c
        };
        assert!(matches!(
            paired_polish(both(f), 0.7, 1e-3, (0.5, 0.9), 1e-15, &one),
            Err(SolveError::NotConverged { iterations: 2, .. })
        ));
    }

    /// The accepted point is an evaluated candidate whose payload comes back with it; its
    /// reported step bounds its true error (the secant from a much closer pair), and it is at
    /// most the tolerance. The partner never becomes the answer.
    #[test]
    fn accept_pairs_returns_an_evaluated_candidate() {
        let c = RootConfig::default();
        let mut candidates = Vec::new();
        let a = accept_pairs(
            |x0: f64, x1: f64| {
                candidates.push(x0);
                (f(x0).map(|v| (v, x0.to_bits())), f(x1))
            },
            ROOT * (1.0 + 3e-4),
            1e-5,
            (0.5, 0.9),
            1e-10,
            &c,
        )
        .unwrap();
        assert_eq!(a.payload, a.x.to_bits());
        assert_eq!(candidates.last(), Some(&a.x));
        assert_eq!(a.evaluations, 2 * candidates.len());
        assert!(a.step <= c.x_tol + 1e-10 * a.x, "{:e}", a.step);
        let err = (a.x - ROOT).abs();
        assert!(
            err <= 2.0 * a.step + 4.0 * f64::EPSILON,
            "error {err:e} vs step {:e}",
            a.step
        );
        assert!(candidates.len() <= 3, "{} rounds", candidates.len());
        // A candidate exactly at the root is accepted at once with step 0.
        let line = |x: f64| Ok::<f64, std::convert::Infallible>(x - 0.5);
        let a = accept_pairs(
            |x0, x1| (line(x0).map(|v| (v, ())), line(x1)),
            0.5,
            1e-3,
            (0.0, 1.0),
            0.0,
            &c,
        )
        .unwrap();
        assert_eq!((a.x, a.step, a.evaluations), (0.5, 0.0, 2));
        // The budget: NotConverged carries the last candidate's residual.
        let one = RootConfig {
            max_iterations: 3,
            ..c
        };
        assert!(matches!(
            accept_pairs(
                |x0, x1| (f(x0).map(|v| (v, ())), f(x1)),
                0.7,
                1e-3,
                (0.5, 0.9),
                1e-15,
                &one
            ),
            Err(SolveError::NotConverged { iterations: 2, .. })
        ));
    }
}
