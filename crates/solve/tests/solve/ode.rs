//! ODE integrators against exact solutions; events; every error variant.

use solve::ode::{Method, OdeConfig, OdeSystem, integrate};
use solve::{Preset, SolveError};
use std::convert::Infallible;
use std::f64::consts::{FRAC_PI_2, LN_2};

/// A closure as an infallible system.
struct F<const N: usize, G: Fn(f64, &[f64; N]) -> [f64; N]>(G);
impl<const N: usize, G: Fn(f64, &[f64; N]) -> [f64; N]> OdeSystem<N> for F<N, G> {
    type Error = Infallible;
    fn rhs(&self, x: f64, y: &[f64; N]) -> Result<[f64; N], Infallible> {
        Ok((self.0)(x, y))
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
#[error("rhs refused x = {0}")]
struct Refused(f64);

/// Fails beyond x = 0.3.
struct Failing;
impl OdeSystem<1> for Failing {
    type Error = Refused;
    fn rhs(&self, x: f64, y: &[f64; 1]) -> Result<[f64; 1], Refused> {
        if x > 0.3 { Err(Refused(x)) } else { Ok([-y[0]]) }
    }
}

fn dp(rtol: f64, atol: f64) -> OdeConfig {
    OdeConfig {
        method: Method::DormandPrince {
            rtol,
            atol,
            initial_step: None,
            max_steps: 100_000,
        },
    }
}

fn rk4(step: f64) -> OdeConfig {
    OdeConfig {
        method: Method::Rk4 {
            step,
            max_steps: 1_000_000,
        },
    }
}

/// Tolerance rule for DP: the global error is at most K_DP·(rtol·max|y| + atol), K_DP = 50
/// (local errors are held to the tolerance; over these O(10)-long contractive or neutral
/// problems they accumulate over at most a few tens of effective steps).
const K_DP: f64 = 50.0;

fn max_err<const N: usize>(xs: &[f64], ys: &[[f64; N]], exact: impl Fn(f64) -> [f64; N]) -> f64 {
    xs.iter()
        .zip(ys)
        .map(|(&x, y)| {
            let e = exact(x);
            (0..N).map(|j| (y[j] - e[j]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn dormand_prince_meets_tolerance_on_exact_solutions() {
    let decay = F(|_x, y: &[f64; 1]| [-y[0]]);
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let lam = 50.0;
    let logistic = F(move |_x, y: &[f64; 1]| [lam * y[0] * (1.0 - y[0])]);
    let y0l = 1e-3;
    let exact_l = move |x: f64| [1.0 / (1.0 + (1.0 / y0l - 1.0) * (-lam * x).exp())];
    for (rtol, atol) in [(1e-6, 1e-9), (1e-9, 1e-12), (1e-12, 1e-14)] {
        let cfg = dp(rtol, atol);
        let t = integrate(&decay, 0.0, [1.0], 10.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, |x| [(-x).exp()]);
        println!("decay rtol {rtol:e}: err {e:.2e}, steps {}", t.info.steps);
        assert!(e <= K_DP * (rtol + atol), "decay rtol {rtol}: {e}");
        assert_eq!(*t.xs.last().unwrap(), 10.0);

        let t = integrate(&osc, 0.0, [1.0, 0.0], 20.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, |x| [x.cos(), -x.sin()]);
        println!("oscillator rtol {rtol:e}: err {e:.2e}, steps {}", t.info.steps);
        assert!(e <= K_DP * (rtol + atol), "oscillator rtol {rtol}: {e}");

        let t = integrate(&logistic, 0.0, [y0l], 1.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, exact_l);
        println!(
            "logistic rtol {rtol:e}: err {e:.2e}, steps {} rejected {}",
            t.info.steps, t.info.rejected
        );
        assert!(e <= K_DP * (rtol + atol), "logistic rtol {rtol}: {e}");
        // The recorded estimate is a positive, finite indicator (not a bound).
        let est = t.info.error_estimate.unwrap();
        assert!(est > 0.0 && est.is_finite());
        assert_eq!(t.info.method, cfg.method);
        assert_eq!(
            t.info.rhs_evaluations,
            2 + 6 * (t.info.steps + t.info.rejected),
            "FSAL: f(x0), 1 for the initial-step estimate, 6 per attempted step"
        );
    }
}

#[test]
fn dense_output_meets_tolerance_between_steps() {
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let (rtol, atol) = (1e-9, 1e-12);
    let t = integrate(&osc, 0.0, [1.0, 0.0], 20.0, &dp(rtol, atol), None).unwrap();
    let mut worst = 0.0_f64;
    for i in 0..=2000 {
        let x = 20.0 * i as f64 / 2000.0;
        let y = t.at(x).unwrap();
        worst = worst.max((y[0] - x.cos()).abs()).max((y[1] + x.sin()).abs());
    }
    println!("dense output max error {worst:.2e}");
    assert!(worst <= K_DP * (rtol + atol), "{worst}");
    assert!(t.at(20.0 + 1e-9).is_none() && t.at(-1e-9).is_none() && t.at(f64::NAN).is_none());
}

#[test]
fn rk4_is_fourth_order() {
    // Harmonic oscillator over [0, 10]; halving h must divide the error by 2^4 = 16. Allowed
    // observed order 4 ± 0.15 (the asymptotic regime is reached for h ≤ 0.1 here).
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let err = |h: f64| {
        let t = integrate(&osc, 0.0, [1.0, 0.0], 10.0, &rk4(h), None).unwrap();
        assert_eq!(*t.xs.last().unwrap(), 10.0);
        max_err(&t.xs, &t.ys, |x| [x.cos(), -x.sin()])
    };
    let hs = [0.1, 0.05, 0.025, 0.0125];
    let es: Vec<f64> = hs.iter().map(|&h| err(h)).collect();
    for w in es.windows(2) {
        let order = (w[0] / w[1]).log2();
        println!("RK4 errors {:.3e} -> {:.3e}: order {order:.3}", w[0], w[1]);
        assert!((order - 4.0).abs() < 0.15, "order {order}");
    }
    // Decay: RK4's error constant for y' = -y is |e^{-h} - R(h)| ≈ h^5/120 per step,
    // so over x ∈ [0, 10] the error is ≤ 10·h^4/120·max e^{-x} ≤ h^4 / 12 (with h = 0.1).
    let decay = F(|_x, y: &[f64; 1]| [-y[0]]);
    let t = integrate(&decay, 0.0, [1.0], 10.0, &rk4(0.1), None).unwrap();
    let e = max_err(&t.xs, &t.ys, |x| [(-x).exp()]);
    println!("RK4 decay h = 0.1: {e:.3e}");
    assert!(e <= 0.1f64.powi(4) / 12.0, "{e}");
    assert_eq!(t.info.steps, 100);
    assert_eq!(t.info.rhs_evaluations, 1 + 4 * 100);
    // A step that does not divide the range: the last step is shortened to land on x_end.
    let t = integrate(&decay, 0.0, [1.0], 1.05, &rk4(0.1), None).unwrap();
    assert_eq!(t.xs.len(), 12);
    assert_eq!(*t.xs.last().unwrap(), 1.05);
    assert!((t.ys.last().unwrap()[0] - (-1.05f64).exp()).abs() <= 0.1f64.powi(4) / 12.0);
}

#[test]
fn integrates_backward() {
    // y' = y from x = 1 down to 0: y(0) = 1.
    let grow = F(|_x, y: &[f64; 1]| [y[0]]);
    let e1 = 1f64.exp();
    let t = integrate(&grow, 1.0, [e1], 0.0, &dp(1e-10, 1e-12), None).unwrap();
    assert_eq!(*t.xs.last().unwrap(), 0.0);
    assert!(t.xs.windows(2).all(|w| w[1] < w[0]));
    let e = max_err(&t.xs, &t.ys, |x| [x.exp()]);
    println!("backward DP: {e:.2e}");
    assert!(e <= K_DP * (1e-10 * e1 + 1e-12), "{e}");
    let mid = t.at(0.5).unwrap()[0];
    assert!((mid - 0.5f64.exp()).abs() <= K_DP * (1e-10 * e1 + 1e-12));
    let t = integrate(&grow, 1.0, [e1], 0.0, &rk4(0.01), None).unwrap();
    assert_eq!(t.xs.len(), 101);
    let e = max_err(&t.xs, &t.ys, |x| [x.exp()]);
    // Same rule as the forward decay case: h^4/12 · max|y| = h^4/12 · e.
    assert!(e <= 0.01f64.powi(4) / 12.0 * e1, "{e}");
    assert!((t.at(0.505).unwrap()[0] - 0.505f64.exp()).abs() <= 0.01f64.powi(4) * e1);
    // x0 == x_end: the trajectory is the start point.
    let t = integrate(&grow, 2.0, [1.0], 2.0, &OdeConfig::default(), None).unwrap();
    assert_eq!((t.xs.len(), t.info.steps), (1, 0));
    assert_eq!(t.at(2.0), Some([1.0]));
}

#[test]
fn events_are_located_on_the_continuous_solution() {
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let cross = |_x: f64, y: &[f64; 2]| y[0];
    // DP: located to the integrator's accuracy, K_DP·tol (|y'| = 1 at the crossing).
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        let cfg = OdeConfig::preset(p);
        let Method::DormandPrince { rtol, atol, .. } = cfg.method else {
            unreachable!()
        };
        let t = integrate(&osc, 0.0, [1.0, 0.0], 10.0, &cfg, Some(&cross)).unwrap();
        let (xe, ye) = t.event.unwrap();
        let n = t.xs.len();
        let h_last = t.xs[n - 2] - t.xs[n - 3];
        println!(
            "{p:?}: event error {:.2e} (step {h_last:.2e}, {} steps)",
            (xe - FRAC_PI_2).abs(),
            t.info.steps
        );
        assert!((xe - FRAC_PI_2).abs() <= K_DP * (rtol + atol), "{p:?}: {xe}");
        assert!(ye[0].abs() <= 1e-14, "g(x_event) = {}", ye[0]);
        assert_eq!((t.xs[n - 1], t.ys[n - 1]), (xe, ye));
        // Not a step end: the refined point is far (relative to its accuracy) from both
        // neighbouring step ends.
        assert!((t.xs[n - 2] - FRAC_PI_2).abs() > 1e3 * (xe - FRAC_PI_2).abs());
    }
    // RK4, step 0.1: grid points 1.5, 1.6 are 0.03-0.07 from π/2; refined by re-stepping,
    // the error is RK4's: ≤ h^4/12 as above.
    let t = integrate(&osc, 0.0, [1.0, 0.0], 10.0, &rk4(0.1), Some(&cross)).unwrap();
    let (xe, _) = t.event.unwrap();
    println!("RK4 h=0.1 event error {:.2e}", (xe - FRAC_PI_2).abs());
    assert!((xe - FRAC_PI_2).abs() <= 0.1f64.powi(4) / 12.0, "{xe}");
    assert!((t.at(1.55).unwrap()[0] - 1.55f64.cos()).abs() <= 0.1f64.powi(4));

    // A mass-like integral m(x) = ∫ e^{-x} reaching 1/2 at x = ln 2.
    let mass = F(|x, _y: &[f64; 1]| [(-x).exp()]);
    let target = |_x: f64, y: &[f64; 1]| y[0] - 0.5;
    let t = integrate(&mass, 0.0, [0.0], 5.0, &OdeConfig::default(), Some(&target)).unwrap();
    let (xe, ye) = t.event.unwrap();
    println!("mass event DP error {:.2e}", (xe - LN_2).abs());
    // |dm/dx| = 1/2 at the event: x error ≤ 2·K_DP·tol.
    assert!((xe - LN_2).abs() <= 2.0 * K_DP * (1e-9 + 1e-12), "{xe}");
    assert!((ye[0] - 0.5).abs() <= 1e-15);
    let t = integrate(&mass, 0.0, [0.0], 5.0, &rk4(0.25), Some(&target)).unwrap();
    let (xe, _) = t.event.unwrap();
    println!("mass event RK4 h=0.25 error {:.2e}", (xe - LN_2).abs());
    // Quadrature case of RK4 = Simpson: error per step ≤ h^5/2880·max|f''''|, ·2 for dm/dx.
    assert!((xe - LN_2).abs() <= 2.0 * 0.25f64.powi(4) / 2880.0, "{xe}");
    // Backward with an event: from x = 5 down, m decreasing from its value at 5.
    let m5 = 1.0 - (-5f64).exp();
    let t = integrate(&mass, 5.0, [m5], 0.0, &OdeConfig::default(), Some(&target)).unwrap();
    assert!((t.event.unwrap().0 - LN_2).abs() <= 2.0 * K_DP * (1e-9 * m5 + 1e-12));
    // No crossing: no event, ends at x_end.
    let never = |_x: f64, _y: &[f64; 1]| 1.0;
    let t = integrate(&mass, 0.0, [0.0], 5.0, &OdeConfig::default(), Some(&never)).unwrap();
    assert!(t.event.is_none() && *t.xs.last().unwrap() == 5.0);
}

#[test]
fn every_error_variant() {
    let decay = F(|_x, y: &[f64; 1]| [-y[0]]);
    // MaxSteps, both methods.
    let few = OdeConfig {
        method: Method::DormandPrince {
            rtol: 1e-12,
            atol: 1e-14,
            initial_step: None,
            max_steps: 5,
        },
    };
    assert!(matches!(
        integrate(&decay, 0.0, [1.0], 100.0, &few, None),
        Err(SolveError::MaxSteps { steps: 5, .. })
    ));
    let few = OdeConfig {
        method: Method::Rk4 {
            step: 1.0,
            max_steps: 10,
        },
    };
    assert!(matches!(
        integrate(&decay, 0.0, [1.0], 100.0, &few, None),
        Err(SolveError::MaxSteps { steps: 10, x }) if x == 10.0
    ));
    // StepSizeTooSmall: y' = y² blows up at x = 1.
    let blow = F(|_x, y: &[f64; 1]| [y[0] * y[0]]);
    match integrate(&blow, 0.0, [1.0], 2.0, &OdeConfig::default(), None) {
        Err(SolveError::StepSizeTooSmall { x, step }) => {
            println!("blow-up stopped at x = {x}, step {step:e}");
            assert!((x - 1.0).abs() < 1e-6 && step < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // NonFinite: NaN start, NaN derivative, NaN event; RK4 meeting a NaN stage.
    let nan = F(|_x, _y: &[f64; 1]| [f64::NAN]);
    assert!(matches!(
        integrate(&decay, 0.0, [f64::NAN], 1.0, &OdeConfig::default(), None),
        Err(SolveError::NonFinite { x: 0.0 })
    ));
    assert!(matches!(
        integrate(&nan, 0.0, [1.0], 1.0, &OdeConfig::default(), None),
        Err(SolveError::NonFinite { x: 0.0 })
    ));
    let bad_event = |x: f64, _y: &[f64; 1]| if x > 0.5 { f64::NAN } else { 1.0 };
    assert!(matches!(
        integrate(&decay, 0.0, [1.0], 1.0, &OdeConfig::default(), Some(&bad_event)),
        Err(SolveError::NonFinite { x }) if x > 0.5
    ));
    let late_nan = F(|x, y: &[f64; 1]| [if x > 0.5 { f64::NAN } else { -y[0] }]);
    assert!(matches!(
        integrate(&late_nan, 0.0, [1.0], 1.0, &rk4(0.1), None),
        Err(SolveError::NonFinite { x }) if x > 0.5 && x <= 0.6 + 1e-12
    ));
    // DP cannot step past a NaN wall: it shrinks onto it and reports the step size.
    assert!(matches!(
        integrate(&late_nan, 0.0, [1.0], 1.0, &OdeConfig::default(), None),
        Err(SolveError::StepSizeTooSmall { x, .. }) if (x - 0.5).abs() < 1e-9
    ));
    // System: the caller's error, unchanged.
    for cfg in [OdeConfig::default(), rk4(0.1)] {
        match integrate(&Failing, 0.0, [1.0], 1.0, &cfg, None) {
            Err(SolveError::System(Refused(x))) => assert!(x > 0.3),
            other => panic!("{other:?}"),
        }
    }
    // InvalidConfig names the setting.
    let bad = |rtol: f64, atol: f64| match integrate(&decay, 0.0, [1.0], 1.0, &dp(rtol, atol), None) {
        Err(SolveError::InvalidConfig { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(bad(f64::NAN, 1e-9), "rtol");
    assert_eq!(bad(2.0, 1e-9), "rtol");
    assert_eq!(bad(1e-6, -1.0), "atol");
    assert_eq!(bad(0.0, 0.0), "atol");
    assert!(matches!(
        integrate(&decay, 0.0, [1.0], 1.0, &rk4(0.0), None),
        Err(SolveError::InvalidConfig { name: "step", .. })
    ));
    assert!(matches!(
        integrate(&decay, 0.0, [1.0], f64::INFINITY, &OdeConfig::default(), None),
        Err(SolveError::InvalidConfig { name: "x_end", .. })
    ));
}

/// y' = −y + sin x, y(0) = 1, with the quadrature q' = y² appended (weight 0).
struct WithQuadrature;
impl OdeSystem<2> for WithQuadrature {
    type Error = Infallible;
    fn rhs(&self, x: f64, y: &[f64; 2]) -> Result<[f64; 2], Infallible> {
        Ok([-y[0] + x.sin(), y[0] * y[0]])
    }
    fn error_weights(&self) -> [f64; 2] {
        [1.0, 0.0]
    }
}

/// A zero error weight takes the quadrature out of step-size control: the controlled
/// component's trajectory is bit for bit that of the system without it, and the quadrature
/// is still accurate to the tolerance (exact ∫y² against a tight reference run).
#[test]
fn zero_weight_quadrature_follows_the_core_steps() {
    let core = F(|x: f64, y: &[f64; 1]| [-y[0] + x.sin()]);
    let cfg = dp(1e-9, 1e-9);
    let a = integrate(&WithQuadrature, 0.0, [1.0, 0.0], 5.0, &cfg, None).unwrap();
    let b = integrate(&core, 0.0, [1.0], 5.0, &cfg, None).unwrap();
    assert_eq!(a.xs, b.xs);
    for (ya, yb) in a.ys.iter().zip(&b.ys) {
        assert_eq!(ya[0], yb[0]);
    }
    let full = F(|x: f64, y: &[f64; 2]| [-y[0] + x.sin(), y[0] * y[0]]);
    let reference = integrate(&full, 0.0, [1.0, 0.0], 5.0, &dp(1e-13, 1e-13), None).unwrap();
    let q = a.ys.last().unwrap()[1];
    let q_ref = reference.ys.last().unwrap()[1];
    // Rule: K_DP·(rtol·|q| + atol), as for a controlled component.
    assert!(
        (q - q_ref).abs() <= K_DP * (1e-9 * q_ref.abs() + 1e-9),
        "{q} vs {q_ref}"
    );
}

/// integrate_to_end takes the same steps and ends on the same state bit for bit (with and
/// without an event), stores only the ends, and `at` answers only there.
#[test]
fn integrate_to_end_matches_integrate() {
    use solve::ode::integrate_to_end;
    let sys = F(|_x: f64, y: &[f64; 2]| [y[1], -y[0]]);
    let ev = |_x: f64, y: &[f64; 2]| y[0] + 0.5;
    for (cfg, event) in [
        (dp(1e-9, 1e-12), None),
        (dp(1e-6, 1e-9), Some(&ev as &dyn Fn(f64, &[f64; 2]) -> f64)),
        (rk4(0.01), None),
        (rk4(0.01), Some(&ev as &dyn Fn(f64, &[f64; 2]) -> f64)),
    ] {
        let a = integrate(&sys, 0.0, [1.0, 0.0], 10.0, &cfg, event).unwrap();
        let b = integrate_to_end(&sys, 0.0, [1.0, 0.0], 10.0, &cfg, event).unwrap();
        assert_eq!(a.xs.last(), b.xs.last());
        assert_eq!(a.ys.last(), b.ys.last());
        assert_eq!(a.event, b.event);
        assert_eq!(a.info.steps, b.info.steps);
        assert_eq!(b.xs.len(), 2);
        let (x0, x1) = (b.xs[0], b.xs[1]);
        assert_eq!(b.at(x0), Some([1.0, 0.0]));
        assert_eq!(b.at(x1), b.ys.last().copied());
        assert_eq!(b.at(0.5 * (x0 + x1)), None);
    }
}

/// y' = −y on y > 0.2, refusing states below (a domain that ends): with
/// `stage_error_rejects_step`, trial stages that reach past it reject their step.
struct Domain {
    rejects: bool,
}
impl OdeSystem<1> for Domain {
    type Error = Refused;
    fn rhs(&self, x: f64, y: &[f64; 1]) -> Result<[f64; 1], Refused> {
        if y[0] < 0.2 { Err(Refused(x)) } else { Ok([-y[0]]) }
    }
    fn stage_error_rejects_step(&self, _e: &Refused) -> bool {
        self.rejects
    }
}

#[test]
fn stage_errors_can_reject_the_step() {
    // The solution e^{−x} stays in the domain until x = ln 5 ≈ 1.609; a first step of 1.5
    // from x = 0 has stages below 0.2 (the Euler stage at x = 0.3 is fine, later ones are
    // not for a long step), but the solution to x = 1.5 does not leave the domain.
    let cfg = OdeConfig {
        method: Method::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
            initial_step: Some(1.5),
            max_steps: 10_000,
        },
    };
    // Without the hook the long trial step's stage error ends the integration.
    let stiff = integrate(&Domain { rejects: false }, 0.0, [1.0], 1.5, &cfg, None);
    let with = integrate(&Domain { rejects: true }, 0.0, [1.0], 1.5, &cfg, None).expect("in the domain");
    let end = with.ys.last().expect("end")[0];
    assert!((end - (-1.5f64).exp()).abs() < 1e-9, "{end}");
    assert!(with.info.rejected >= 1);
    if let Ok(t) = &stiff {
        // A long first step that happened to stay in the domain would make this test vacuous.
        panic!("the first step should have left the domain: {:?}", t.info);
    }
    // Past the end of the domain the step cannot shrink onto a valid stage: the last stage
    // error is returned, not a step-size failure.
    match integrate(&Domain { rejects: true }, 0.0, [1.0], 3.0, &cfg, None) {
        Err(SolveError::System(Refused(x))) => assert!((x - 5f64.ln()).abs() < 1e-6, "{x}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_monotone_component_is_inverted_on_the_dense_output() {
    // y0 = e^x (increasing), y1 = e^{−x} (decreasing), y2 = sin x (not monotone: unused).
    let sys = F(|x: f64, y: &[f64; 3]| [y[0], -y[1], x.cos()]);
    let ev = |_x: f64, y: &[f64; 3]| 5.0 - y[0];
    for (cfg, tol) in [(dp(1e-10, 1e-12), 1e-8), (rk4(0.01), 1e-7)] {
        let tr = integrate(&sys, 0.0, [1.0, 1.0, 0.0], 3.0, &cfg, Some(&ev)).expect("integrates");
        // The event cut the last step short at x = ln 5.
        let end = *tr.xs.last().expect("end");
        assert!((end - 5f64.ln()).abs() < 1e-8);
        for v in [1.0, 1.3, 2.0, 3.7, 4.999] {
            let (x, y) = tr.where_component(0, v).expect("inside");
            assert!((x - v.ln()).abs() < tol, "{v}: {x}");
            assert!((y[0] - v).abs() < 1e-12 * v.max(1.0), "{v}: {y:?}");
            let (x1, y1) = tr.where_component(1, 1.0 / v).expect("inside");
            assert!((x1 - v.ln()).abs() < tol, "{v}: {x1}");
            assert!((y1[0] - v).abs() < tol * v, "{y1:?}");
        }
        // Outside the range, or an unknown component.
        assert!(tr.where_component(0, 0.9).is_none());
        assert!(tr.where_component(0, 5.1).is_none());
        assert!(tr.where_component(3, 2.0).is_none());
        assert!(tr.where_component(0, f64::NAN).is_none());
    }
}

#[test]
fn with_rtol_changes_only_the_tolerances() {
    let cfg = OdeConfig {
        method: Method::DormandPrince {
            rtol: 1e-9,
            atol: 1e-12,
            initial_step: Some(0.1),
            max_steps: 123,
        },
    };
    assert_eq!(
        cfg.with_rtol(1e-5).method,
        Method::DormandPrince {
            rtol: 1e-5,
            atol: 1e-5,
            initial_step: Some(0.1),
            max_steps: 123,
        }
    );
    assert_eq!(rk4(0.01).with_rtol(1e-5), rk4(0.01));
}

fn dop853(rtol: f64, atol: f64) -> OdeConfig {
    OdeConfig {
        method: Method::Dop853 {
            rtol,
            atol,
            initial_step: None,
            max_steps: 100_000,
        },
    }
}

#[test]
fn dop853_meets_tolerance_on_exact_solutions_with_fewer_evaluations() {
    let decay = F(|_x, y: &[f64; 1]| [-y[0]]);
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let lam = 50.0;
    let logistic = F(move |_x, y: &[f64; 1]| [lam * y[0] * (1.0 - y[0])]);
    let y0l = 1e-3;
    let exact_l = move |x: f64| [1.0 / (1.0 + (1.0 / y0l - 1.0) * (-lam * x).exp())];
    for (rtol, atol) in [(1e-6, 1e-9), (1e-9, 1e-12), (1e-12, 1e-14)] {
        let cfg = dop853(rtol, atol);
        let t = integrate(&decay, 0.0, [1.0], 10.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, |x| [(-x).exp()]);
        assert!(e <= K_DP * (rtol + atol), "decay rtol {rtol}: {e}");
        assert_eq!(*t.xs.last().unwrap(), 10.0);
        let t = integrate(&osc, 0.0, [1.0, 0.0], 20.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, |x| [x.cos(), -x.sin()]);
        let t5 = integrate(&osc, 0.0, [1.0, 0.0], 20.0, &dp(rtol, atol), None).unwrap();
        println!(
            "oscillator rtol {rtol:e}: err {e:.2e}, {} evaluations (DP5 {})",
            t.info.rhs_evaluations, t5.info.rhs_evaluations
        );
        assert!(e <= K_DP * (rtol + atol), "oscillator rtol {rtol}: {e}");
        if rtol <= 1e-9 {
            assert!(t.info.rhs_evaluations < t5.info.rhs_evaluations, "{rtol}");
        }
        let t = integrate(&logistic, 0.0, [y0l], 1.0, &cfg, None).unwrap();
        let e = max_err(&t.xs, &t.ys, exact_l);
        assert!(e <= K_DP * (rtol + atol), "logistic rtol {rtol}: {e}");
        assert_eq!(t.info.method, cfg.method);
        // FSAL: f(x0), 1 for the initial-step estimate, 12 per attempted step, 3 more per
        // stored step for the dense output.
        assert_eq!(
            t.info.rhs_evaluations,
            2 + 12 * (t.info.steps + t.info.rejected) + 3 * t.info.steps,
            "{:?}",
            t.info
        );
        let end = solve::ode::integrate_to_end(&logistic, 0.0, [y0l], 1.0, &cfg, None).unwrap();
        assert_eq!(
            end.info.rhs_evaluations,
            2 + 12 * (end.info.steps + end.info.rejected)
        );
        assert_eq!(end.ys.last(), t.ys.last());
    }
}

#[test]
fn dop853_dense_output_events_and_inversion() {
    let osc = F(|_x, y: &[f64; 2]| [y[1], -y[0]]);
    let (rtol, atol) = (1e-9, 1e-12);
    let t = integrate(&osc, 0.0, [1.0, 0.0], 20.0, &dop853(rtol, atol), None).unwrap();
    let mut worst = 0.0_f64;
    for i in 0..=2000 {
        let x = 20.0 * i as f64 / 2000.0;
        let y = t.at(x).unwrap();
        worst = worst.max((y[0] - x.cos()).abs()).max((y[1] + x.sin()).abs());
    }
    println!(
        "DOP853 dense output max error {worst:.2e} over {} steps",
        t.info.steps
    );
    assert!(worst <= K_DP * (rtol + atol), "{worst}");
    // An event on the 7th-order continuous extension.
    let cross = |_x: f64, y: &[f64; 2]| y[0];
    let t = integrate(&osc, 0.0, [1.0, 0.0], 10.0, &dop853(rtol, atol), Some(&cross)).unwrap();
    let (xe, ye) = t.event.unwrap();
    assert!((xe - FRAC_PI_2).abs() <= K_DP * (rtol + atol), "{xe}");
    assert!(ye[0].abs() <= 1e-14);
    // A monotone component inverted on it: y1 = −sin x falls on [0, π/2].
    let t = integrate(&osc, 0.0, [1.0, 0.0], 1.5, &dop853(rtol, atol), None).unwrap();
    for v in [-0.1, -0.5, -0.9] {
        let (x, _) = t.where_component(1, v).unwrap();
        assert!((x - (-v).asin()).abs() < 1e-8, "{v}: {x}");
    }
}

#[test]
fn dop853_stage_errors_reject_the_step_too() {
    let cfg = OdeConfig {
        method: Method::Dop853 {
            rtol: 1e-10,
            atol: 1e-12,
            initial_step: Some(1.5),
            max_steps: 10_000,
        },
    };
    let t = integrate(&Domain { rejects: true }, 0.0, [1.0], 1.5, &cfg, None).unwrap();
    assert!((t.ys.last().unwrap()[0] - (-1.5f64).exp()).abs() < 1e-9);
    // Past the end of the domain: the last stage error, at the domain's end x = ln 5.
    match integrate(&Domain { rejects: true }, 0.0, [1.0], 3.0, &cfg, None) {
        Err(SolveError::System(Refused(x))) => assert!((x - 5f64.ln()).abs() < 1e-6, "{x}"),
        other => panic!("{other:?}"),
    }
    // The settings are validated as Dormand–Prince's are.
    assert!(matches!(
        dop853(f64::NAN, 1e-9).validate(),
        Err(SolveError::InvalidConfig { name: "rtol", .. })
    ));
}

/// y' = y² (towards its pole at x = 1: y = 1/(1 − x)), opting in to the predictive
/// controller.
struct Pole;
impl OdeSystem<1> for Pole {
    type Error = Infallible;
    fn rhs(&self, _x: f64, y: &[f64; 1]) -> Result<[f64; 1], Infallible> {
        Ok([y[0] * y[0]])
    }
    fn predictive_steps(&self) -> bool {
        true
    }
}

/// Along y' = y² towards its pole at x = 1 the step each point needs shrinks steadily. The
/// standard controller alone keeps proposing about the last step: DOP853 had 41 of its 85
/// trials rejected. With the predictive factor (crate reference 6,
/// `OdeSystem::predictive_steps`) it follows the trend (1 rejection). The accepted steps'
/// errors are held to the tolerance either way, and the error at y = 1000 stays ~1e-7
/// relative (the pole amplifies the local errors).
#[test]
fn the_predictive_controller_follows_a_shrinking_step() {
    let standard = F(|_x, y: &[f64; 1]| [y[0] * y[0]]);
    let x_end = 0.999;
    for cfg in [dp(1e-9, 1e-12), dop853(1e-9, 1e-12)] {
        let t = integrate(&Pole, 0.0, [1.0], x_end, &cfg, None).unwrap();
        let s = integrate(&standard, 0.0, [1.0], x_end, &cfg, None).unwrap();
        let rel = (t.ys.last().unwrap()[0] * (1.0 - x_end) - 1.0).abs();
        let rel_s = (s.ys.last().unwrap()[0] * (1.0 - x_end) - 1.0).abs();
        println!(
            "{:?}: predictive {} steps, {} rejected, rel error {rel:.1e}; standard {} / {}, {rel_s:.1e}",
            cfg.method, t.info.steps, t.info.rejected, s.info.steps, s.info.rejected
        );
        assert!(10 * t.info.rejected <= t.info.steps, "{:?}", t.info);
        assert!(t.info.rejected <= s.info.rejected);
        assert!(rel < 1e-6 && rel_s < 1e-6, "{rel} {rel_s}");
    }
    // DOP853's standard controller: about every other trial rejected.
    let s = integrate(&standard, 0.0, [1.0], x_end, &dop853(1e-9, 1e-12), None).unwrap();
    assert!(3 * s.info.rejected >= s.info.steps, "{:?}", s.info);
}
