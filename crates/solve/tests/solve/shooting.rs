//! The shooting driver on residuals with known roots: every root in a range up the fidelity
//! ladder, the root nearest a guess, roots of a sampled residual, typed rejections and
//! settings errors.

use solve::SolveError;
use solve::root::{RootConfig, ScanConfig};
use solve::shooting::{
    Fidelity, Ladder, Method, NearFailure, Rejection, Shooting, ShootingConfig, Widen, all_roots,
    bracket_near, root_continued, root_near, roots_of_samples,
};
use std::cell::Cell;

/// A test residual r(x) = f(x), with a smooth perturbation of relative size `scan_rtol` at scan
/// fidelity and √(scan_rtol·rtol) at an intermediate one (as a loose integration would give),
/// the exact value at full fidelity; the shot is x itself. Counts evaluations.
struct Noisy<F> {
    f: F,
    scan_rtol: f64,
    evaluations: Cell<usize>,
    shots: Cell<usize>,
}

impl<F: Fn(f64) -> Result<f64, String>> Noisy<F> {
    fn new(f: F, scan_rtol: f64) -> Self {
        Noisy {
            f,
            scan_rtol,
            evaluations: Cell::new(0),
            shots: Cell::new(0),
        }
    }
}

impl<F: Fn(f64) -> Result<f64, String>> Shooting for Noisy<F> {
    type Error = String;
    type Shot = f64;

    fn value(&self, x: f64, fidelity: Fidelity) -> Result<f64, String> {
        self.evaluations.set(self.evaluations.get() + 1);
        let noise = match fidelity {
            Fidelity::Scan => self.scan_rtol,
            Fidelity::Intermediate(t) => t,
            Fidelity::Full => 0.0,
        };
        // A perturbation that shifts the root by about `noise` relative to x.
        (self.f)(x).map(|v| v + noise * (3.0 * x).sin() * x.abs().max(1.0))
    }

    fn shot(&self, x: f64) -> Result<(f64, f64), String> {
        self.shots.set(self.shots.get() + 1);
        Ok(((self.f)(x)?, x))
    }
}

fn cubic(x: f64) -> Result<f64, String> {
    Ok((x - 1.0) * (x - 2.5) * (x - 4.0))
}

fn config(ladder: Option<Ladder>) -> ShootingConfig {
    ShootingConfig::new(
        (0.5, 5.0),
        ScanConfig {
            points: 40,
            stride: 4,
            log: false,
            bend: 0.5,
        },
        RootConfig::default(),
        ladder,
    )
}

const LADDER: Ladder = Ladder {
    scan_rtol: 1e-3,
    rtol: 1e-9,
};

#[test]
fn every_root_of_a_cubic_up_the_ladder() {
    let p = Noisy::new(cubic, LADDER.scan_rtol);
    let cfg = config(Some(LADDER));
    let roots = all_roots(&p, &cfg, Ok).unwrap();
    assert!(roots.rejected.is_empty(), "{:?}", roots.rejected);
    let xs: Vec<f64> = roots.accepted.iter().map(|f| f.x).collect();
    assert_eq!(xs.len(), 3, "{xs:?}");
    for (f, exact) in roots.accepted.iter().zip([1.0, 2.5, 4.0]) {
        assert_eq!(f.method, Method::Secant);
        // The accepted candidate is within its reported error (the secant step) of the root,
        // and that error is within the acceptance rule x_tol + polish_rel_tol·rtol·|x|.
        let err = (f.x - exact).abs();
        let rule = cfg.root.x_tol + cfg.polish_rel_tol * LADDER.rtol * f.x.abs();
        assert!(
            err <= f.error.max(1e-15) * 1.5,
            "root {exact}: error {err:e} > reported {:e}",
            f.error
        );
        assert!(f.error <= rule, "reported {:e} > rule {rule:e}", f.error);
        assert_eq!(f.shot, f.x, "the accepted shot is the candidate's");
        assert!(f.residual.abs() < 1e-8);
        assert!(f.bracket.0 <= exact && exact <= f.bracket.1);
    }
    assert!(!roots.indeterminate());
    assert_eq!(roots.evaluated().count(), roots.samples.len());
}

#[test]
fn a_tighter_predictor_saves_rounds_of_full_shots_at_the_same_accuracy() {
    // The intermediate residual shifts the root by about its rtol: at the default
    // √(scan·full) = 3.2e-6 the first full round's step exceeds 10·rtol and a second round
    // follows; at 3·rtol the predictor is inside the acceptance rule and one round does.
    let run = |k: Option<f64>| {
        let p = Noisy::new(cubic, LADDER.scan_rtol);
        let cfg = ShootingConfig {
            predictor_rel_tol: k,
            ..config(Some(LADDER))
        };
        let roots = all_roots(&p, &cfg, Ok).unwrap();
        let xs: Vec<f64> = roots.accepted.iter().map(|f| f.x).collect();
        let rule = cfg.root.x_tol + cfg.polish_rel_tol * LADDER.rtol * 4.0;
        for (x, exact) in xs.iter().zip([1.0, 2.5, 4.0]) {
            assert!((x - exact).abs() <= rule, "{k:?}: {x} vs {exact}");
        }
        (xs.len(), p.shots.get())
    };
    let (n0, shots0) = run(None);
    let (n1, shots1) = run(Some(3.0));
    assert_eq!((n0, n1), (3, 3));
    assert!(
        shots1 < shots0,
        "full shots: {shots1} with the tight predictor, {shots0} without"
    );
}

#[test]
fn without_a_ladder_brent_refines_at_full_fidelity() {
    let p = Noisy::new(cubic, 0.0);
    let cfg = config(None);
    let roots = all_roots(&p, &cfg, Ok).unwrap();
    assert_eq!(roots.accepted.len(), 3);
    for (f, exact) in roots.accepted.iter().zip([1.0, 2.5, 4.0]) {
        assert_eq!(f.method, Method::Brent);
        assert!((f.x - exact).abs() <= f.error + 1e-15, "{} vs {exact}", f.x);
    }
    // Brent's results come with no shot: one full shot per root afterwards.
    assert_eq!(p.shots.get(), 3);
}

#[test]
fn a_pole_is_rejected_and_a_refused_root_is_reported() {
    // r = 1/(x − 3) changes sign at the pole x = 3 without a root; x = 1.5 is a root the
    // application refuses.
    let p = Noisy::new(
        |x| {
            if x == 3.0 {
                Err("pole".into())
            } else {
                Ok((x - 1.5) / (x - 3.0))
            }
        },
        0.0,
    );
    let cfg = config(None);
    let roots = all_roots(&p, &cfg, |f| {
        if f.x < 2.0 {
            Err(format!("refused {:.9}", f.x))
        } else {
            Ok(f)
        }
    })
    .unwrap();
    assert!(roots.accepted.is_empty());
    assert_eq!(roots.rejected.len(), 2, "{:?}", roots.rejected);
    assert!(matches!(&roots.rejected[0].1, Rejection::Refused(m) if m == "refused 1.500000000"));
    match &roots.rejected[1] {
        ((lo, hi), Rejection::Pole { x, residual, ends }) => {
            assert!(*lo < 3.0 && 3.0 < *hi);
            assert!((x - 3.0).abs() < 1e-6);
            assert!(residual.abs() > cfg.pole_fraction * ends);
        }
        other => panic!("{other:?}"),
    }
    // The messages are for people: the pole's names the point.
    assert!(roots.rejected[1].1.to_string().contains("not a root"));
}

#[test]
fn a_failing_full_shot_is_a_typed_rejection() {
    // Fine at scan fidelity, fails at full fidelity near the root.
    struct FailsNearRoot;
    impl Shooting for FailsNearRoot {
        type Error = String;
        type Shot = ();
        fn value(&self, x: f64, fidelity: Fidelity) -> Result<f64, String> {
            match fidelity {
                Fidelity::Scan => Ok(x - 2.0),
                _ if (x - 2.0).abs() < 0.5 => Err(format!("fails at {x}")),
                _ => Ok(x - 2.0),
            }
        }
        fn shot(&self, x: f64) -> Result<(f64, ()), String> {
            self.value(x, Fidelity::Full).map(|v| (v, ()))
        }
    }
    let roots = all_roots(&FailsNearRoot, &config(Some(LADDER)), Ok).unwrap();
    assert!(roots.accepted.is_empty());
    match &roots.rejected[..] {
        [(_, Rejection::NotRefined(SolveError::System(m)))] => assert!(m.starts_with("fails at")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn identically_zero_is_indeterminate() {
    let p = Noisy::new(|_| Ok(0.0), 0.0);
    let roots = all_roots(&p, &config(None), Ok).unwrap();
    assert!(roots.indeterminate());
}

#[test]
fn the_root_nearest_a_guess() {
    let p = Noisy::new(cubic, LADDER.scan_rtol);
    let cfg = config(Some(LADDER));
    // From 2.3 outward by 1.05, 1.05², …: 2.5 is met first (2.3·1.05² = 2.536).
    let ((lo, _), (hi, _)) = bracket_near(&p, 2.3, &cfg).unwrap();
    assert!(lo < 2.5 && 2.5 < hi, "[{lo}, {hi}]");
    let f = root_near(&p, 2.3, &cfg).unwrap();
    assert!((f.x - 2.5).abs() <= f.error * 1.5 + 1e-15);
    assert_eq!(f.method, Method::Secant);
    // A guess on a root is an exact hit of the scan-fidelity residual only if it vanishes
    // there; with a root-free residual the search reports how far it reached.
    let none = Noisy::new(|x| Ok(x * x + 1.0), 0.0);
    match root_near(&none, 2.0, &cfg) {
        Err(NearFailure::NoSignChange(n)) => {
            assert_eq!(n.reach, cfg.range);
            assert!(n.points <= cfg.near_evaluations);
            assert_eq!(n.evaluated, n.points);
            assert!((n.residuals.0 - 1.25).abs() < 1e-12 && (n.residuals.1 - 26.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // A residual that cannot be evaluated anywhere: the search stops at once.
    let dead = Noisy::new(|_| Err("dead".into()), 0.0);
    match root_near(&dead, 2.0, &cfg) {
        Err(NearFailure::NoSignChange(n)) => {
            assert_eq!((n.points, n.evaluated), (1, 0));
            assert!(n.residuals.0.is_nan());
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_root_continued_from_a_prediction() {
    let cfg = config(Some(LADDER));
    // A prediction 1e-4 off the root at 2.5, with an offset of that size: the predictor round
    // and rounds of full shots, no scan (the intermediate noise of `Noisy`, 1e-6, takes two
    // full rounds), fewer evaluations than the bracket search from the same point.
    let p = Noisy::new(cubic, LADDER.scan_rtol);
    let pred = 2.5 * (1.0 + 1e-4);
    let f = root_continued(&p, pred, 2.5e-4, (2.4, 2.6), &cfg).unwrap();
    assert!((f.x - 2.5).abs() <= 10.0 * LADDER.rtol * 2.5, "{f:?}");
    assert!((f.x - 2.5).abs() <= f.error * 1.5 + 1e-15, "{f:?}");
    assert_eq!(f.evaluations, p.evaluations.get() + p.shots.get(), "{f:?}");
    assert!(f.evaluations <= 6, "{f:?}");
    let near = Noisy::new(cubic, LADDER.scan_rtol);
    root_near(&near, pred, &cfg).unwrap();
    assert!(near.evaluations.get() + near.shots.get() > f.evaluations);
    assert_eq!(f.method, Method::Secant);
    assert!(f.bracket.0 <= f.x && f.x <= f.bracket.1);
    // The slope is r'(2.5) = (2.5 − 1)(2.5 − 4) = −2.25, to about the last offset.
    let slope = f.slope.unwrap();
    assert!((slope + 2.25).abs() < 1e-5, "{slope}");
    // A prediction expected within the acceptance tolerance (10 rtol) skips the predictor
    // round: one round of full shots.
    let p = Noisy::new(cubic, LADDER.scan_rtol);
    let f = root_continued(&p, 2.5 * (1.0 + 1e-10), 2.5e-10, (2.4, 2.6), &cfg).unwrap();
    assert_eq!((f.evaluations, p.shots.get()), (2, 1), "{f:?}");
    assert!((f.x - 2.5).abs() <= 10.0 * LADDER.rtol * 2.5, "{f:?}");
    // A root outside the trust region is not found: the iterate leaves it.
    let p = Noisy::new(cubic, LADDER.scan_rtol);
    match root_continued(&p, 2.3, 1e-3, (2.2, 2.4), &cfg) {
        Err(SolveError::LeftInterval { lo, hi, .. }) => assert_eq!((lo, hi), (2.2, 2.4)),
        other => panic!("{other:?}"),
    }
    // Settings: a prediction outside the trust region, a trust region outside the range, no
    // ladder.
    for (pred, trust, c) in [
        (2.45, (2.46, 2.6), cfg),
        (2.5, (0.1, 2.6), cfg),
        (2.5, (2.4, 2.6), config(None)),
    ] {
        match root_continued(&p, pred, 1e-4, trust, &c) {
            Err(SolveError::InvalidConfig { name, .. }) => {
                assert!(["prediction", "trust", "ladder"].contains(&name), "{name}");
            }
            other => panic!("{other:?}"),
        }
    }
    // A failing shot is the system's error.
    let dead = Noisy::new(|_| Err("dead".into()), 0.0);
    assert!(matches!(
        root_continued(&dead, 2.5, 1e-4, (2.4, 2.6), &cfg),
        Err(SolveError::System(_))
    ));
}

#[test]
fn widening_steps() {
    let grid = Widen::Grid {
        range: (1.0, 100.0),
        points: 3,
        log: true,
    };
    // Two intervals of a factor 10 each: one step widens by 10 on each side, clipped.
    let (lo, hi) = grid.apply((5.0, 6.0), 1.0);
    assert!((lo - 1.0).abs() < 1e-12 && (hi - 60.0).abs() < 1e-9);
    let lin = Widen::Grid {
        range: (0.0, 10.0),
        points: 11,
        log: false,
    };
    assert_eq!(lin.apply((4.0, 5.0), 2.0), (2.0, 7.0));
    let ratio = Widen::Ratio {
        range: (0.1, 10.0),
        ratio: 2.0,
    };
    assert_eq!(ratio.apply((1.0, 2.0), 2.0), (0.25, 8.0));
    assert_eq!(ratio.apply((1.0, 2.0), 0.0), (1.0, 2.0));
}

#[test]
fn roots_of_a_sampled_residual() {
    // sin on a grid: roots at π and 2π; an exact zero at the sample x = 0 (bracketing [0, h]).
    let h = 0.3;
    let samples: Vec<(f64, Option<f64>)> = (0..=24)
        .map(|k| (k as f64 * h, Some((k as f64 * h).sin())))
        .collect();
    let found = roots_of_samples(
        &samples,
        |x: f64| Ok::<_, String>(x.sin()),
        &RootConfig::default(),
        1e-3,
    );
    let roots: Vec<_> = found.iter().map(|r| r.as_ref().unwrap()).collect();
    assert_eq!(roots.len(), 3, "{roots:?}");
    assert_eq!(roots[0].method, Method::Exact);
    assert_eq!((roots[0].x, roots[0].iterations), (0.0, 0));
    for (r, exact) in roots[1..]
        .iter()
        .zip([std::f64::consts::PI, 2.0 * std::f64::consts::PI])
    {
        assert_eq!(r.method, Method::Brent);
        assert!((r.x - exact).abs() <= r.error + 1e-15);
        assert!(r.bracket.0 <= exact && exact <= r.bracket.1);
    }
    // A pole between samples (tan at π/2) is rejected; an unevaluable sample is skipped.
    let samples = vec![
        (1.4, Some(1.4f64.tan())),
        (1.7, Some(1.7f64.tan())),
        (1.8, None),
        (2.0, Some(1.0)),
    ];
    let found = roots_of_samples(
        &samples,
        |x: f64| Ok::<_, String>(x.tan()),
        &RootConfig::default(),
        1e-3,
    );
    assert!(
        matches!(found[..], [Err(((1.4, 1.7), Rejection::Pole { .. }))]),
        "{found:?}"
    );
}

#[test]
fn every_setting_is_validated() {
    let good = config(Some(LADDER));
    assert!(good.validate().is_ok());
    type Edit = Box<dyn Fn(&mut ShootingConfig)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("range", Box::new(|c| c.range = (2.0, 1.0))),
        ("range", Box::new(|c| c.range = (0.0, f64::INFINITY))),
        ("points", Box::new(|c| c.scan.points = 1)),
        ("x_tol", Box::new(|c| c.root.x_tol = -1.0)),
        (
            "ladder.scan_rtol",
            Box::new(|c| {
                c.ladder = Some(Ladder {
                    scan_rtol: 0.0,
                    rtol: 1e-9,
                })
            }),
        ),
        (
            "ladder.rtol",
            Box::new(|c| {
                c.ladder = Some(Ladder {
                    scan_rtol: 1e-3,
                    rtol: f64::NAN,
                })
            }),
        ),
        ("coarse_rel_tol", Box::new(|c| c.coarse_rel_tol = 0.0)),
        ("coarse_first_offset", Box::new(|c| c.coarse_first_offset = -1.0)),
        ("pole_fraction", Box::new(|c| c.pole_fraction = f64::INFINITY)),
        ("polish_rel_tol", Box::new(|c| c.polish_rel_tol = -1.0)),
        ("polish_iterations", Box::new(|c| c.polish_iterations = 1)),
        ("predictor_rel_tol", Box::new(|c| c.predictor_rel_tol = Some(0.5))),
        ("near_ratio", Box::new(|c| c.near_ratio = 1.0)),
        ("near_evaluations", Box::new(|c| c.near_evaluations = 0)),
    ];
    for (name, edit) in cases {
        let mut c = good;
        edit(&mut c);
        match c.validate() {
            Err(SolveError::InvalidConfig { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
        // all_roots refuses the settings before evaluating anything.
        let p = Noisy::new(cubic, 0.0);
        assert!(matches!(
            all_roots(&p, &c, Ok),
            Err(SolveError::InvalidConfig { .. })
        ));
        assert_eq!(p.evaluations.get(), 0);
    }
}

/// The error type travels by value through every ODE step of a shooting residual: variants
/// that carry vectors box them (`NewtonPoint`), so `SolveError` stays as small as its scalar
/// variants (inline vectors grew it from 48 to 72 bytes and cost 4 % instructions per Chapter 4
/// solve).
#[test]
fn solve_error_stays_small() {
    assert!(
        std::mem::size_of::<SolveError<std::convert::Infallible>>() <= 48,
        "{} bytes",
        std::mem::size_of::<SolveError<std::convert::Infallible>>()
    );
}
