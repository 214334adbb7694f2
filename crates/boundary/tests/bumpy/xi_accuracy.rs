//! The ξ-rule presets are honest: at every state (including T ≪ B with one tangential V² ≈ 0,
//! where the fixed periodic rule converges arbitrarily slowly) each preset meets its stated
//! relative accuracy on every ξ-integral, against the Accurate preset (adaptive G7/K15 to
//! 1e-13), by moving up its ladder of periodic rules or falling back to the adaptive rule
//! (`# Accuracy` on `BumpyBoundary::with_preset`).

use boundary::bumpy::{BumpyBoundary, DEFAULT_XI_ORDER, DEFAULT_XI_TOL, FAST_XI_TOL, XiSums};
use boundary::vibration::{Vibration, VibrationStats};
use boundary::{BoundaryError, FlowState};
use geometry::BumpyWall;
use geometry::quad::{Preset, Rule};
use std::f64::consts::PI;

/// Safety factor on a preset's tolerance: the guard selects N with the a-priori estimate
/// ρ^(−2N) ≤ tol (measured error/estimate ≤ 0.16), and the fallback's adaptive estimate
/// |K15 − G7| bounds its error; the factor 2 covers the reference's own 1e-13 and round-off
/// (≤ 1e-15 relative), which matter only against the Default tolerance 1e-10 — both are
/// ≪ 1e-10, so in effect the assertion is `error ≤ tol`.
const SAFETY: f64 = 2.0;

/// One case: θ, (V_t², V_n², V_τ²), α, T.
type Case = (f64, [f64; 3], f64, f64);

/// The anisotropic verification grid (48 cases).
fn grid() -> Vec<Case> {
    let mut out = Vec::new();
    for theta in [PI / 12.0, PI / 6.0, PI / 3.0, PI / 2.0 - 0.01] {
        for fr in [[2.0, 0.0, 1.0], [1.0, 1.5, 0.5]] {
            for alpha in [1.0, 2.0] {
                for t in [0.01, 1.0, 100.0] {
                    out.push((theta, fr, alpha, t));
                }
            }
        }
    }
    out
}

/// Extremes: V₁² = 0 or V₃² = 0, V₂² = 0 or dominant, θ → 0 and θ → π/2, T from 1e-4 to 1e8
/// (96 cases).
fn extremes() -> Vec<Case> {
    let mut out = Vec::new();
    for theta in [0.01, PI / 6.0, PI / 2.0 - 1e-6, PI / 2.0] {
        for fr in [[0.0, 1.0, 2.0], [2.0, 1.0, 0.0], [3.0, 0.0, 0.0], [0.0, 2.9, 0.1]] {
            for t in [1e-4, 1e-2, 1.0, 100.0, 1e4, 1e8] {
                out.push((theta, fr, 1.0, t));
            }
        }
    }
    out
}

/// The T ≪ B corner: T ∈ {1e-6, 1e-3}, one tangential V² = ε ∈ {0, 1e-3} (either one), V₂² = 0
/// or 1, θ ∈ {π/2, π/3, 0.01} (36 cases).
fn corner() -> Vec<Case> {
    let mut out = Vec::new();
    for theta in [PI / 2.0, PI / 3.0, 0.01] {
        for eps in [0.0, 1e-3] {
            for fr in [
                [3.0 - eps, 0.0, eps],
                [eps, 0.0, 3.0 - eps],
                [2.0 - eps, 1.0, eps],
            ] {
                for t in [1e-6, 1e-3] {
                    out.push((theta, fr, 1.0, t));
                }
            }
        }
    }
    out
}

fn boundary(case: &Case, preset: Preset) -> Result<BumpyBoundary, BoundaryError> {
    let (theta, fr, alpha, _) = *case;
    let wall = BumpyWall::from_theta(theta)?;
    let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, fr[0], fr[1], fr[2]))?;
    BumpyBoundary::with_preset(wall, 0.9, vib, preset)
}

fn sums(case: &Case, preset: Preset) -> XiSums {
    boundary(case, preset).unwrap().xi_sums(case.3).unwrap()
}

fn parts(s: &XiSums) -> [f64; 8] {
    [s.a1, s.a2, s.a3, s.x0, s.y1, s.y3, s.f, s.d]
}

/// Largest relative deviation over the eight ξ-integrals (each is one-signed).
fn max_rel(a: &XiSums, b: &XiSums) -> f64 {
    parts(a)
        .iter()
        .zip(parts(b))
        .map(|(x, y)| if *x == y { 0.0 } else { (x - y).abs() / y.abs() })
        .fold(0.0, f64::max)
}

/// Largest deviation of `preset` from Accurate over `cases`, with the worst case.
fn worst(cases: &[Case], preset: Preset) -> (f64, Case) {
    let mut w = (0.0, cases[0]);
    for c in cases {
        let e = max_rel(&sums(c, preset), &sums(c, Preset::Accurate));
        if e > w.0 {
            w = (e, *c);
        }
    }
    w
}

fn check(cases: &[Case], name: &str) {
    for (preset, tol) in [(Preset::Default, DEFAULT_XI_TOL), (Preset::Fast, FAST_XI_TOL)] {
        let (e, c) = worst(cases, preset);
        assert!(
            e <= SAFETY * tol,
            "{preset:?} on the {name}: {e:e} > {SAFETY} x {tol:e} at {c:?}"
        );
    }
}

#[test]
fn presets_meet_their_tolerance_on_the_grid() {
    check(&grid(), "grid");
}

#[test]
fn presets_meet_their_tolerance_on_the_extremes() {
    check(&extremes(), "extremes");
}

#[test]
fn presets_meet_their_tolerance_in_the_t_much_less_than_b_corner() {
    check(&corner(), "T << B corner");
}

/// The guard keeps the cheap rule at ordinary states (the benchmark state), raises N where
/// ρ^(−2N) misses the tolerance, and falls back to the adaptive rule in the corner; the
/// description names the choice.
#[test]
fn guard_choice_is_reported() {
    let ordinary = (PI / 6.0, [1.8, 0.8, 0.4], 1.5, 0.9);
    let bc = boundary(&ordinary, Preset::Default).unwrap();
    assert_eq!(
        bc.xi_rule_at(0.9),
        Some(Rule::Periodic {
            nodes: DEFAULT_XI_ORDER
        })
    );
    let text = bc.describe_for(&FlowState::at_rest(0.3, 0.9)).to_string();
    assert!(
        text.contains("N = 8 over xi") && !text.contains("raised"),
        "{text}"
    );

    // θ = π/2, (3, 0, 0), T = 1: b* = −1, b-range [0, 3], z* = −1 − δ with δ = 2/3, so
    // ρ = 1 + δ + √(δ(2 + δ)) = 3; 3^-16 = 2.3e-8 misses 1e-10, so N is raised.
    let edge = (PI / 2.0, [3.0, 0.0, 0.0], 1.0, 1.0);
    let bc = boundary(&edge, Preset::Default).unwrap();
    let rho = bc.xi_convergence_factor(1.0).unwrap();
    assert!((rho - 3.0).abs() <= 8.0 * f64::EPSILON * rho, "{rho}");
    let Some(Rule::Periodic { nodes }) = bc.xi_rule_at(1.0) else {
        panic!("{:?}", bc.xi_rule_at(1.0));
    };
    // The smallest N with 3^(−2N) ≤ 1e-10 is 11; the ladder's next is 12.
    let needed = (1e10f64.ln() / (2.0 * rho.ln())).ceil() as usize;
    assert!(
        nodes >= needed && nodes > DEFAULT_XI_ORDER,
        "N = {nodes}, need {needed}"
    );
    let text = bc.describe_for(&FlowState::at_rest(0.3, 1.0)).to_string();
    assert!(
        text.contains(&format!("N = {nodes} over xi")) && text.contains("raised"),
        "{text}"
    );

    let far = boundary(&(PI / 2.0, [3.0, 0.0, 0.0], 1.0, 1e-6), Preset::Default).unwrap();
    assert!(matches!(
        far.xi_rule_at(1e-6),
        Some(Rule::Adaptive { rel_tol, .. }) if rel_tol == DEFAULT_XI_TOL
    ));
    let text = far.describe_for(&FlowState::at_rest(0.3, 1e-6)).to_string();
    assert!(
        text.contains("adaptive G7/K15") && text.contains("fallback"),
        "{text}"
    );
    assert!(far.describe().to_string().contains("N raised up to 64"));

    // An explicit rule is used as given (unguarded), and its estimate is reported.
    let fixed = BumpyBoundary::with_rule(
        BumpyWall::from_theta(PI / 2.0).unwrap(),
        0.9,
        Vibration::from_statistics(VibrationStats::diagonal(1.0, 3.0, 0.0, 0.0)).unwrap(),
        Rule::Periodic { nodes: 8 },
    )
    .unwrap();
    assert_eq!(fixed.xi_rule_at(1e-6), Some(Rule::Periodic { nodes: 8 }));
    let text = fixed.describe_for(&FlowState::at_rest(0.3, 1e-6)).to_string();
    assert!(text.contains("unguarded"), "{text}");
    // Closed forms need no ξ-rule.
    let iso = BumpyBoundary::new(
        BumpyWall::from_theta(0.5).unwrap(),
        0.9,
        Vibration::isotropic(1.0).unwrap(),
    )
    .unwrap();
    assert_eq!(iso.xi_rule_at(1.0), None);
    assert_eq!(iso.xi_convergence_factor(1.0), None);
}

/// Calibration of the a-priori estimate: error of the fixed N-node periodic rule divided by
/// ρ^(−2N), over all three sets, for the ladder's N (where the error is above round-off).
fn calibration() -> (f64, String) {
    let mut w = (0.0, String::new());
    for c in grid().iter().chain(&extremes()).chain(&corner()) {
        let exact = sums(c, Preset::Accurate);
        let (theta, fr, alpha, t) = *c;
        let wall = BumpyWall::from_theta(theta).unwrap();
        let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, fr[0], fr[1], fr[2])).unwrap();
        for n in [5usize, 8, 12, 16, 24, 32, 48, 64] {
            let bc = BumpyBoundary::with_rule(wall.clone(), 0.9, vib, Rule::Periodic { nodes: n }).unwrap();
            let rho = bc.xi_convergence_factor(t).unwrap();
            let est = (-2.0 * n as f64 * rho.ln()).exp();
            let err = max_rel(&bc.xi_sums(t).unwrap(), &exact);
            if err > 1e-13 && err / est > w.0 {
                w = (
                    err / est,
                    format!("{c:?} N = {n}, rho = {rho:.5}, err {err:.1e}, est {est:.1e}"),
                );
            }
        }
    }
    w
}

/// Mean time per `xi_sums` over `cases` (best of 3 passes), ns.
fn time(cases: &[Case], preset: Preset) -> f64 {
    let bcs: Vec<_> = cases
        .iter()
        .map(|c| (boundary(c, preset).unwrap(), c.3))
        .collect();
    let reps = 20;
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t0 = std::time::Instant::now();
        let mut acc = 0.0;
        for _ in 0..reps {
            for (bc, t) in &bcs {
                acc += bc.xi_sums(std::hint::black_box(*t)).unwrap().f;
            }
        }
        std::hint::black_box(acc);
        best = best.min(t0.elapsed().as_secs_f64() * 1e9 / (reps * bcs.len()) as f64);
    }
    best
}

/// The measured table of `docs/parts/bumpy.md` (ξ-rule section): preset → largest error on
/// grid / extremes / corner → time; and the calibration of ρ^(−2N).
#[test]
#[ignore = "measurement table; run with --ignored --nocapture"]
fn xi_accuracy_table() {
    let sets = [("grid", grid()), ("extremes", extremes()), ("corner", corner())];
    println!("| preset | grid | extremes | corner | time grid | time extremes | time corner |");
    for preset in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let mut row = format!("| {preset:?} |");
        for (_, cases) in &sets {
            let (e, c) = if preset == Preset::Accurate {
                (0.0, cases[0])
            } else {
                worst(cases, preset)
            };
            row += &format!(" {e:.1e} ({:.3}, {:?}, T = {:e}) |", c.0, c.1, c.3);
        }
        for (_, cases) in &sets {
            row += &format!(" {:.2} us |", time(cases, preset) * 1e-3);
        }
        println!("{row}");
    }
    for (name, cases) in &sets {
        for preset in [Preset::Fast, Preset::Default] {
            let mut hist = std::collections::BTreeMap::new();
            for c in cases {
                let r = boundary(c, preset).unwrap().xi_rule_at(c.3);
                let key = match r {
                    Some(Rule::Periodic { nodes }) => format!("N={nodes:02}"),
                    _ => "adaptive".into(),
                };
                *hist.entry(key).or_insert(0) += 1;
            }
            println!("{name} {preset:?} rules: {hist:?}");
        }
    }
    let (ratio, at) = calibration();
    println!("largest error / rho^(-2N): {ratio:.2e} at {at}");
    // b = −T is not a singularity: at θ = 0.01 it is ~θ² closer to the b-range than b*.
    let c = (0.01, [3.0, 0.0, 0.0], 1.0, 1e-6);
    let vib = Vibration::from_statistics(VibrationStats::diagonal(1.0, 3.0, 0.0, 0.0)).unwrap();
    let bc = BumpyBoundary::with_rule(
        BumpyWall::from_theta(c.0).unwrap(),
        0.9,
        vib,
        Rule::Periodic { nodes: 64 },
    )
    .unwrap();
    let rho = bc.xi_convergence_factor(c.3).unwrap();
    let d = c.3 / 1.5;
    let rho_t = 1.0 + d + (d * (2.0 + d)).sqrt();
    let err = max_rel(&bc.xi_sums(c.3).unwrap(), &sums(&c, Preset::Accurate));
    println!(
        "{c:?} N = 64: err {err:.1e}; rho(b*) = {rho:.4} -> {:.1e}; rho(-T) = {rho_t:.6} -> {:.1e}",
        rho.powi(-128),
        rho_t.powi(-128)
    );
}
