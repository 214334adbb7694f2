//! `solve::march` against exact solutions of dm/dt = −c·m^p and dm/dt = A·m: global error,
//! order, events, cessation, warm starts, every stop and error variant, a seeded property.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use solve::march::{MarchConfig, MarchEvent, MarchMethod, QuasiSteady, Stop, march};
use solve::{Preset, SolveError};

/// Tolerance rule: the global error of an accepted point is at most
/// K·(rtol·max|m| + atol), K = 50 — the rule of the ODE tests: local errors are held to the
/// tolerance, and on these contractive, O(1)-long problems they accumulate over at most a
/// few tens of effective steps.
const K: f64 = 50.0;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no steady state at m = {0}")]
struct Drained(f64);

/// The solved state the power-law system hands out: which call produced it and at what m.
#[derive(Debug, Clone, PartialEq)]
struct Solved<const N: usize> {
    id: usize,
    m: [f64; N],
}

/// One call of `rate`: its id, (t, m), and the warm state it was given.
#[derive(Debug, Clone)]
struct Call<const N: usize> {
    id: usize,
    m: [f64; N],
    warm: Option<Solved<N>>,
    ok: bool,
}

/// dm/dt = −c·m^p; no steady state (an Err) for m ≤ m_c, or a NaN rate there if `nan`.
struct PowerLaw {
    c: f64,
    p: f64,
    m_c: f64,
    nan: bool,
    calls: Vec<Call<1>>,
}

impl PowerLaw {
    fn new(c: f64, p: f64) -> Self {
        Self {
            c,
            p,
            m_c: 0.0,
            nan: false,
            calls: Vec::new(),
        }
    }
    fn exact(&self, m0: f64, t: f64) -> f64 {
        exact(self.c, self.p, m0, t)
    }
}

impl QuasiSteady<1> for PowerLaw {
    type State = Solved<1>;
    type Error = Drained;
    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 1],
        warm: Option<&Solved<1>>,
    ) -> Result<([f64; 1], Solved<1>), Drained> {
        let id = self.calls.len();
        let ok = m[0] > self.m_c;
        self.calls.push(Call {
            id,
            m: *m,
            warm: warm.cloned(),
            ok,
        });
        if !ok {
            return if self.nan {
                Ok(([f64::NAN], Solved { id, m: *m }))
            } else {
                Err(Drained(m[0]))
            };
        }
        Ok(([-self.c * m[0].powf(self.p)], Solved { id, m: *m }))
    }
}

/// m(t) of dm/dt = −c·m^p: (m0^{1−p} − (1−p)·c·t)^{1/(1−p)}, m0·e^{−ct} for p = 1; 0 once
/// drained (p < 1).
fn exact(c: f64, p: f64, m0: f64, t: f64) -> f64 {
    if (p - 1.0).abs() < 1e-12 {
        m0 * (-c * t).exp()
    } else {
        let base = m0.powf(1.0 - p) - (1.0 - p) * c * t;
        if base <= 0.0 {
            0.0
        } else {
            base.powf(1.0 / (1.0 - p))
        }
    }
}

/// Time for dm/dt = −c·m^p to go from m0 down to m1 (< m0).
fn exact_time(c: f64, p: f64, m0: f64, m1: f64) -> f64 {
    if (p - 1.0).abs() < 1e-12 {
        (m0 / m1).ln() / c
    } else {
        (m0.powf(1.0 - p) - m1.powf(1.0 - p)) / ((1.0 - p) * c)
    }
}

fn cfg(method: MarchMethod, rtol: f64) -> MarchConfig {
    MarchConfig {
        method,
        rtol,
        atol: rtol * 1e-3,
        ..MarchConfig::default()
    }
}

/// Largest error over the accepted points, with the evaluation count.
fn run_power(p: f64, method: MarchMethod, rtol: f64) -> (f64, usize) {
    let (c, m0) = (1.0, 4.0);
    let t_end = exact_time(c, p, m0, 1.0);
    let mut sys = PowerLaw::new(c, p);
    let h = march(&mut sys, 0.0, [m0], t_end, &cfg(method, rtol), &[], &[]).unwrap();
    assert_eq!(h.stop, Stop::End);
    assert_eq!(h.points.last().unwrap().t, t_end);
    let err = h
        .points
        .iter()
        .map(|pt| (pt.m[0] - sys.exact(m0, pt.t)).abs())
        .fold(0.0, f64::max);
    (err, h.info.evaluations)
}

const POWERS: [f64; 4] = [0.5, 1.0, 1.5, 2.0];
const METHODS: [MarchMethod; 2] = [MarchMethod::BogackiShampine, MarchMethod::DormandPrince];

/// The tolerances each pair is held to the rule at. Bogacki–Shampine only down to 1e-8: its
/// embedded estimate is, to leading order, h³·m'''/48 (the two third-order error
/// coefficients of its 2nd-order solution are both 1/48), blind where m''' = 0 — and for
/// p = 1/2 the exact m(t) is a quadratic, m''' ≡ 0, so its error there grows like
/// rtol^0.73 instead of rtol and leaves the rule below rtol ≈ 1e-8 (measured: 2.3e-7 at
/// 1e-9 against 2.0e-7).
fn rtols(method: MarchMethod) -> &'static [f64] {
    match method {
        MarchMethod::BogackiShampine => &[1e-4, 1e-5, 1e-6, 1e-7, 1e-8],
        MarchMethod::DormandPrince => &[1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11],
    }
}

#[test]
fn power_laws_global_error_within_rule() {
    // m goes from 4 to 1 for every p: the rule is K·(rtol·4 + atol). The printed table
    // (error, evaluations) is the measurement behind the default method.
    for method in METHODS {
        for p in POWERS {
            let mut row = String::new();
            for &rtol in rtols(method) {
                let (err, evals) = run_power(p, method, rtol);
                let bound = K * (rtol * 4.0 + rtol * 1e-3);
                assert!(
                    err <= bound,
                    "{method:?} p = {p} rtol = {rtol}: error {err:.2e} > {bound:.2e}"
                );
                row += &format!(" | {err:.1e} ({evals})");
            }
            println!("{method:?} p = {p}{row}");
        }
    }
}

/// Observed order from the errors at two tolerances against the evaluations spent:
/// error ∝ evaluations^−order for a method of that order on a smooth problem.
#[test]
fn error_decreases_with_rtol_at_the_methods_order() {
    for (method, order) in [
        (MarchMethod::BogackiShampine, 3.0),
        (MarchMethod::DormandPrince, 5.0),
    ] {
        for p in POWERS {
            let tols = rtols(method);
            let (e1, n1) = run_power(p, method, tols[0]);
            let (e2, n2) = run_power(p, method, tols[tols.len() / 2]);
            let (e3, n3) = run_power(p, method, tols[tols.len() - 1]);
            assert!(
                e1 > e2 && e2 > e3,
                "{method:?} p = {p}: errors {e1:.1e} {e2:.1e} {e3:.1e}"
            );
            // The order from the two tighter tolerances: at the loosest a march is a handful
            // of steps, dominated by the first-step guess and the shortened last step.
            let observed = -(e3 / e2).ln() / (n3 as f64 / n2 as f64).ln();
            println!("{method:?} p = {p}: evaluations {n1} {n2} {n3}, observed order {observed:.2}");
            // Rough: the adaptive step sequence changes with rtol, so the order is checked
            // to within ±1. Not for p = 1/2: its exact m(t) is a quadratic, on which the
            // error terms of both pairs partly vanish (see `rtols`), so the observed order
            // is not the method's.
            if p != 0.5 {
                assert!(
                    (observed - order).abs() <= 1.0,
                    "{method:?} p = {p}: observed order {observed:.2}, expected {order}"
                );
            }
        }
    }
}

/// Forward Euler (eq. (6.35)) with n equal steps: its error at t_end.
fn euler_error(p: f64, n: usize) -> f64 {
    let (c, m0) = (1.0, 4.0);
    let t_end = exact_time(c, p, m0, 1.0);
    let dt = t_end / n as f64;
    let mut m = m0;
    for _ in 0..n {
        m -= c * m.powf(p) * dt;
    }
    (m - exact(c, p, m0, t_end)).abs()
}

#[test]
fn far_fewer_solves_than_forward_euler_of_the_same_accuracy() {
    for (p, method) in POWERS.iter().flat_map(|&p| METHODS.map(|m| (p, m))) {
        let (err, evals) = run_power(p, method, 1e-6);
        // "Far fewer": forward Euler with 100 times the march's solves is still less
        // accurate. Its first-order error C/n then gives the count it would need.
        let n = 100 * evals;
        let e_euler = euler_error(p, n);
        assert!(
            e_euler > err,
            "{method:?} p = {p}: Euler {n} steps {e_euler:.1e} <= {err:.1e}"
        );
        let needed = (e_euler * n as f64 / err).ceil();
        println!(
            "{method:?} p = {p}: march {evals} solves (error {err:.1e}); forward Euler {n} \
             steps: {e_euler:.1e}, ~{needed:.0} for the march's error"
        );
    }
}

#[test]
fn time_to_reach_a_hold_up_by_event() {
    for method in METHODS {
        for p in POWERS {
            let (c, m0, m_star) = (1.0, 4.0, 1.5);
            let t_star = exact_time(c, p, m0, m_star);
            let g = move |_t: f64, m: &[f64; 1]| m[0] - m_star;
            let ev = [MarchEvent {
                g: &g,
                terminal: true,
            }];
            let config = cfg(method, 1e-6);
            let mut sys = PowerLaw::new(c, p);
            let h = march(&mut sys, 0.0, [m0], 100.0, &config, &ev, &[]).unwrap();
            assert_eq!(h.stop, Stop::Event { index: 0 });
            let hit = h.events[0];
            // Rule: the state error K·(rtol·m0 + atol) over the rate |c·m*^p| at m*.
            let bound = K * (config.rtol * m0 + config.atol) / (c * m_star.powf(p));
            assert!(
                (hit.t - t_star).abs() <= bound,
                "{method:?} p = {p}: t* {} vs {t_star}",
                hit.t
            );
            // The event state is on the level set to Brent's tolerance (1e-14 of the step,
            // times the rate ≤ c·m0^p over a step ≤ t_end).
            assert!((hit.m[0] - m_star).abs() <= 1e-12, "{:?}", hit.m);
            // The step containing the event is kept whole: the history ends at or past t*.
            assert!(h.points.last().unwrap().t >= hit.t);
            assert!(h.points[h.points.len() - 2].t < hit.t);
        }
    }
}

#[test]
fn drain_to_zero_stops_with_ceased_near_the_exact_time() {
    for method in METHODS {
        // p = 1/2: m = (√m0 − c·t/2)², empty at t_c = 2√m0/c; no steady state for m ≤ 0.
        let (c, m0) = (1.0_f64, 4.0_f64);
        let t_c = 2.0 * m0.sqrt() / c;
        let config = cfg(method, 1e-6);
        let mut sys = PowerLaw::new(c, 0.5);
        let h = march(&mut sys, 0.0, [m0], 10.0, &config, &[], &[]).unwrap();
        let Stop::Ceased { t, m, ref error } = h.stop else {
            panic!("{method:?}: stopped with {:?}", h.stop);
        };
        // Rule: the march's m is within E = K·(rtol·m0 + atol) of the exact one, and
        // m = (c/2)²·(t_c − t)², so before t_c the last accepted point is at most 2√E/c (+
        // min_step) early; a numerical m ≤ E left at t_c drains within 2√E/c more.
        let e = K * (config.rtol * m0 + config.atol);
        let bound = 2.0 * e.sqrt() / c + config.min_step;
        println!(
            "{method:?}: ceased after t = {t} (t_c = {t_c}, m = {:.1e}), {} solves, {} failed steps",
            m[0], h.info.evaluations, h.info.failed
        );
        assert!((t_c - t).abs() <= bound, "{method:?}: t = {t}, t_c = {t_c}");
        let late = sys.calls.iter().filter(|c| c.m[0] < 1e-4).count();
        println!("{method:?}: {late} of {} solves at m < 1e-4", sys.calls.len());
        assert!(m[0] > 0.0 && error.0 <= 0.0);
        // The history is kept, up to the last accepted point.
        let last = h.points.last().unwrap();
        assert_eq!((last.t, last.m), (t, m));
        assert!(h.points.len() > 5 && h.points.iter().all(|pt| pt.m[0] > 0.0));
        assert!(h.info.failed >= 1 && h.info.failed <= h.info.rejected);
        let error = error.clone();
        assert_eq!(h.completed().unwrap_err(), SolveError::Ceased { x: t, error });
    }
}

#[test]
fn threshold_cessation_located_to_the_state_error() {
    // No steady state below m_c = 0.25 (p = 1/2): t_c = 2(√m0 − √m_c)/c, reached with a
    // non-zero rate, so the time error is the state error over the rate, plus min_step.
    let (c, m0, m_c) = (1.0_f64, 4.0_f64, 0.25_f64);
    let t_c = 2.0 * (m0.sqrt() - m_c.sqrt()) / c;
    let config = cfg(MarchMethod::BogackiShampine, 1e-6);
    let mut sys = PowerLaw {
        m_c,
        ..PowerLaw::new(c, 0.5)
    };
    let h = march(&mut sys, 0.0, [m0], 10.0, &config, &[], &[]).unwrap();
    let Stop::Ceased { t, .. } = h.stop else {
        panic!("stopped with {:?}", h.stop);
    };
    let bound = K * (config.rtol * m0 + config.atol) / (c * m_c.sqrt()) + config.min_step;
    assert!((t - t_c).abs() <= bound, "t = {t}, t_c = {t_c}");
    println!(
        "threshold: |t − t_c| = {:.1e}, {} solves",
        (t - t_c).abs(),
        h.info.evaluations
    );
}

#[test]
fn non_finite_rate_stops_with_non_finite() {
    let mut sys = PowerLaw {
        nan: true,
        ..PowerLaw::new(1.0, 0.5)
    };
    let config = cfg(MarchMethod::BogackiShampine, 1e-6);
    let h = march(&mut sys, 0.0, [4.0], 10.0, &config, &[], &[]).unwrap();
    let Stop::NonFinite { t, m } = h.stop else {
        panic!("stopped with {:?}", h.stop);
    };
    assert_eq!(h.points.last().unwrap().t, t);
    assert!(m[0] > 0.0 && (4.0 - t) <= 2.0 * (K * 4e-6_f64).sqrt() + config.min_step);
    assert_eq!(h.completed().unwrap_err(), SolveError::NonFinite { x: t });
}

/// dm/dt = A·m, A = [[−2, 1], [1, −2]]: m = 2e^{−t}(1, 1) + e^{−3t}(1, −1) from (3, 1).
struct Linear2 {
    evaluations: usize,
}
impl QuasiSteady<2> for Linear2 {
    type State = [f64; 2];
    type Error = Drained;
    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 2],
        _warm: Option<&[f64; 2]>,
    ) -> Result<([f64; 2], [f64; 2]), Drained> {
        self.evaluations += 1;
        Ok(([-2.0 * m[0] + m[1], m[0] - 2.0 * m[1]], *m))
    }
}

fn linear2_exact(t: f64) -> [f64; 2] {
    let (a, b) = (2.0 * (-t).exp(), (-3.0 * t).exp());
    [a + b, a - b]
}

#[test]
fn two_hold_ups_with_events_on_combinations() {
    for method in METHODS {
        let config = cfg(method, 1e-7);
        // m_A + m_B = 4e^{−t} reaches 1 at ln 4 (terminal); m_A − m_B = 2e^{−3t} reaches 0.5 at
        // ln(4)/3 (recorded only).
        let sum = |_t: f64, m: &[f64; 2]| m[0] + m[1] - 1.0;
        let diff = |_t: f64, m: &[f64; 2]| m[0] - m[1] - 0.5;
        let ev = [
            MarchEvent {
                g: &sum,
                terminal: true,
            },
            MarchEvent {
                g: &diff,
                terminal: false,
            },
        ];
        let outputs = [0.1, 0.5, 1.0, 5.0];
        let mut sys = Linear2 { evaluations: 0 };
        let h = march(&mut sys, 0.0, [3.0, 1.0], 10.0, &config, &ev, &outputs).unwrap();
        assert_eq!(h.stop, Stop::Event { index: 0 });
        assert_eq!(h.events.len(), 2);
        assert_eq!((h.events[0].index, h.events[1].index), (1, 0));
        let scale = K * (config.rtol * 3.0 + config.atol);
        // Rule: state error over the rate of the combination (|d(m_A ∓ m_B)/dt| = 1 and 1.5).
        let t_diff = 4f64.ln() / 3.0;
        assert!(
            (h.events[1].t - 4f64.ln()).abs() <= scale / 1.0,
            "{:?}",
            h.events[1]
        );
        assert!((h.events[0].t - t_diff).abs() <= scale / 1.5, "{:?}", h.events[0]);
        for pt in &h.points {
            let e = linear2_exact(pt.t);
            assert!((pt.m[0] - e[0]).abs().max((pt.m[1] - e[1]).abs()) <= scale);
            assert_eq!(pt.state, pt.m, "the payload is the state solved there");
        }
        // Outputs from the dense output, without solves: the ones reached, within the rule.
        assert_eq!(h.outputs.len(), 3, "5.0 is beyond the terminal event");
        for &(t, m) in &h.outputs {
            let e = linear2_exact(t);
            assert!((m[0] - e[0]).abs().max((m[1] - e[1]).abs()) <= scale, "t = {t}");
        }
        assert_eq!(sys.evaluations, h.info.evaluations);
        let mut plain = Linear2 { evaluations: 0 };
        let h2 = march(&mut plain, 0.0, [3.0, 1.0], 10.0, &config, &ev, &[]).unwrap();
        assert_eq!(h2.info.evaluations, h.info.evaluations, "outputs cost no solves");
        assert_eq!(h2.points.len(), h.points.len());
        // Dense output between accepted points (`at`) follows the exact solution.
        let t_last = h.points.last().unwrap().t;
        for i in 0..=200 {
            let t = t_last * (i as f64 / 200.0);
            let (m, e) = (h.at(t).unwrap(), linear2_exact(t));
            assert!((m[0] - e[0]).abs().max((m[1] - e[1]).abs()) <= scale, "t = {t}");
        }
        assert_eq!(h.at(t_last + 1.0), None);
        assert_eq!(h.at(f64::NAN), None);
    }
}

#[test]
fn warm_start_is_the_nearest_previously_solved_state() {
    for method in METHODS {
        // Cessation at the end exercises failed trials too.
        let mut sys = PowerLaw::new(1.0, 0.5);
        let h = march(&mut sys, 0.0, [4.0], 10.0, &cfg(method, 1e-6), &[], &[]).unwrap();
        assert!(matches!(h.stop, Stop::Ceased { .. }));
        let calls = &sys.calls;
        assert_eq!(calls.len(), h.info.evaluations);
        assert!(calls[0].warm.is_none());
        // Ids of the accepted points' states, in order.
        let accepted: Vec<usize> = h.points.iter().map(|pt| pt.state.id).collect();
        for (pt, &id) in h.points.iter().zip(&accepted) {
            assert_eq!(pt.state.m, pt.m, "the payload was solved at the point");
            assert!(calls[id].ok);
        }
        let scale = |m: f64| 1e-9 + 1e-6 * m.abs();
        for call in &calls[1..] {
            let warm = call.warm.as_ref().expect("a warm start after the first solve");
            // A real state: returned earlier by a successful call, at the m it says.
            assert!(warm.id < call.id && calls[warm.id].ok);
            assert_eq!(calls[warm.id].m, warm.m);
            // From the last accepted point or a later stage (never an older point) ...
            let last_acc = *accepted.iter().filter(|&&a| a < call.id).max().unwrap();
            assert!(
                warm.id >= last_acc,
                "call {}: warm {} older than {last_acc}",
                call.id,
                warm.id
            );
            // ... and no farther from the trial m than the last accepted point.
            let d = |m: f64| ((call.m[0] - m) / scale(call.m[0])).abs();
            assert!(d(warm.m[0]) <= d(calls[last_acc].m[0]));
        }
    }
}

#[test]
fn budgets_and_step_underflow_stop_with_the_history() {
    let t_end = exact_time(1.0, 1.0, 4.0, 1.0);
    // Step budget.
    let config = MarchConfig {
        max_steps: 3,
        ..cfg(MarchMethod::BogackiShampine, 1e-8)
    };
    let mut sys = PowerLaw::new(1.0, 1.0);
    let h = march(&mut sys, 0.0, [4.0], t_end, &config, &[], &[]).unwrap();
    let Stop::MaxSteps { steps: 3, t } = h.stop else {
        panic!("{:?}", h.stop);
    };
    assert!(t < t_end && h.info.steps + h.info.rejected == 3);
    assert_eq!(h.points.last().unwrap().t, t);
    assert_eq!(
        h.completed().unwrap_err(),
        SolveError::MaxSteps { steps: 3, x: t }
    );

    // Evaluation budget.
    let config = MarchConfig {
        max_evaluations: 8,
        ..cfg(MarchMethod::BogackiShampine, 1e-8)
    };
    let mut sys = PowerLaw::new(1.0, 1.0);
    let h = march(&mut sys, 0.0, [4.0], t_end, &config, &[], &[]).unwrap();
    let Stop::MaxEvaluations { evaluations: 8, t } = h.stop else {
        panic!("{:?}", h.stop);
    };
    assert_eq!((h.info.evaluations, sys.calls.len()), (8, 8));
    assert!(
        t < t_end && h.points.len() == 3,
        "1 + 3 + 3 solves, the last step cut short"
    );
    assert_eq!(
        h.completed().unwrap_err(),
        SolveError::MaxEvaluations { evaluations: 8, x: t }
    );

    // The error test rejects a min_step step: dm/dt = +m² blows up at t = 1.
    let config = cfg(MarchMethod::BogackiShampine, 1e-6);
    let mut sys = PowerLaw::new(-1.0, 2.0);
    let h = march(&mut sys, 0.0, [1.0], 2.0, &config, &[], &[]).unwrap();
    let Stop::StepSizeTooSmall { t, step } = h.stop else {
        panic!("{:?}", h.stop);
    };
    // Rule: 1/m obeys d(1/m)/dt = −1 exactly, so a relative error ε of m shifts the blow-up
    // time by ε; by the error rule ε ≤ K·rtol.
    assert!((t - 1.0).abs() <= K * config.rtol, "t = {t}");
    assert!(step < config.min_step, "step = {step}");
    assert_eq!(
        h.completed().unwrap_err(),
        SolveError::StepSizeTooSmall { x: t, step }
    );

    // A step below 10 ulp of t.
    let config = MarchConfig {
        min_step: 1e-6,
        max_step: 1e-6,
        ..MarchConfig::default()
    };
    let mut sys = PowerLaw::new(1.0, 1.0);
    let h = march(&mut sys, 1e12, [4.0], 2e12, &config, &[], &[]).unwrap();
    assert_eq!(h.stop, Stop::StepSizeTooSmall { t: 1e12, step: 1e-6 });
    assert_eq!(h.points.len(), 1);

    // End at t0: one solve, one point.
    let mut sys = PowerLaw::new(1.0, 1.0);
    let h = march(&mut sys, 0.0, [4.0], 0.0, &MarchConfig::default(), &[], &[0.0]).unwrap();
    assert_eq!(
        (h.stop.clone(), h.points.len(), h.info.evaluations),
        (Stop::End, 1, 1)
    );
    assert_eq!(h.outputs, vec![(0.0, [4.0])]);
    assert!(h.completed().is_ok());
}

#[test]
fn invalid_settings_and_inputs_are_typed_errors() {
    let base = MarchConfig::default();
    let bad: [(MarchConfig, &str); 14] = [
        (MarchConfig { rtol: -1e-6, ..base }, "rtol"),
        (MarchConfig { rtol: 1.0, ..base }, "rtol"),
        (
            MarchConfig {
                rtol: f64::NAN,
                ..base
            },
            "rtol",
        ),
        (MarchConfig { atol: -1.0, ..base }, "atol"),
        (
            MarchConfig {
                atol: f64::INFINITY,
                ..base
            },
            "atol",
        ),
        (
            MarchConfig {
                rtol: 0.0,
                atol: 0.0,
                ..base
            },
            "atol",
        ),
        (
            MarchConfig {
                first_step: Some(0.0),
                ..base
            },
            "first_step",
        ),
        (
            MarchConfig {
                first_step: Some(f64::NAN),
                ..base
            },
            "first_step",
        ),
        (
            MarchConfig {
                min_step: 0.0,
                ..base
            },
            "min_step",
        ),
        (
            MarchConfig {
                min_step: f64::INFINITY,
                ..base
            },
            "min_step",
        ),
        (
            MarchConfig {
                max_step: 1e-9,
                ..base
            },
            "max_step",
        ),
        (
            MarchConfig {
                max_step: f64::NAN,
                ..base
            },
            "max_step",
        ),
        (MarchConfig { max_steps: 0, ..base }, "max_steps"),
        (
            MarchConfig {
                max_evaluations: 0,
                ..base
            },
            "max_evaluations",
        ),
    ];
    for (config, field) in bad {
        let Err(SolveError::InvalidConfig { name, .. }) = config.validate() else {
            panic!("{field} accepted: {config:?}");
        };
        assert_eq!(name, field);
        let mut sys = PowerLaw::new(1.0, 1.0);
        let r = march(&mut sys, 0.0, [4.0], 1.0, &config, &[], &[]);
        assert!(matches!(r, Err(SolveError::InvalidConfig { name, .. }) if name == field));
        assert!(sys.calls.is_empty(), "no solve on invalid settings");
    }
    for p in [Preset::Fast, Preset::Default, Preset::Accurate] {
        assert!(MarchConfig::preset(p).validate().is_ok());
    }
    assert_eq!(MarchConfig::default(), MarchConfig::preset(Preset::Default));

    let cfg = MarchConfig::default();
    let name_of = |r: Result<_, SolveError<Drained>>| match r {
        Err(SolveError::InvalidConfig { name, .. }) => name,
        other => panic!(
            "{:?}",
            other.map(|_: solve::march::History<1, Solved<1>, Drained>| ())
        ),
    };
    let mut sys = PowerLaw::new(1.0, 1.0);
    assert_eq!(
        name_of(march(&mut sys, f64::NAN, [4.0], 1.0, &cfg, &[], &[])),
        "t0"
    );
    assert_eq!(
        name_of(march(&mut sys, 0.0, [4.0], -1.0, &cfg, &[], &[])),
        "t_end"
    );
    assert_eq!(
        name_of(march(&mut sys, 0.0, [4.0], f64::NAN, &cfg, &[], &[])),
        "t_end"
    );
    assert_eq!(
        name_of(march(&mut sys, 0.0, [4.0], 1.0, &cfg, &[], &[2.0])),
        "outputs"
    );
    assert_eq!(
        name_of(march(&mut sys, 0.0, [4.0], 1.0, &cfg, &[], &[f64::NAN])),
        "outputs"
    );
    assert!(sys.calls.is_empty());

    // Non-finite m0; a rate that fails or is NaN at t0; a NaN event value.
    let r = march(&mut sys, 0.0, [f64::NAN], 1.0, &cfg, &[], &[]);
    assert_eq!(r.unwrap_err(), SolveError::NonFinite { x: 0.0 });
    let r = march(&mut sys, 0.0, [-1.0], 1.0, &cfg, &[], &[]);
    assert_eq!(r.unwrap_err(), SolveError::System(Drained(-1.0)));
    let mut nan_sys = PowerLaw {
        nan: true,
        ..PowerLaw::new(1.0, 1.0)
    };
    let r = march(&mut nan_sys, 0.0, [-1.0], 1.0, &cfg, &[], &[]);
    assert_eq!(r.unwrap_err(), SolveError::NonFinite { x: 0.0 });
    let g = |t: f64, _m: &[f64; 1]| if t > 0.5 { f64::NAN } else { 1.0 };
    let ev = [MarchEvent {
        g: &g,
        terminal: false,
    }];
    let r = march(&mut sys, 0.0, [4.0], 1.0, &cfg, &ev, &[]);
    assert!(matches!(r, Err(SolveError::NonFinite { x }) if x > 0.5));
}

#[test]
fn recorded_events_do_not_stop_and_first_step_is_honoured() {
    // Record every crossing of m = 3, 2, 1.5 on the way to t_end; a given first step.
    let (c, p, m0) = (1.0, 1.5, 4.0);
    let levels = [3.0_f64, 2.0, 1.5];
    let (g0, g1, g2) = (
        |_t: f64, m: &[f64; 1]| m[0] - 3.0,
        |_t: f64, m: &[f64; 1]| m[0] - 2.0,
        |_t: f64, m: &[f64; 1]| m[0] - 1.5,
    );
    let ev = [&g0 as &dyn Fn(f64, &[f64; 1]) -> f64, &g1, &g2].map(|g| MarchEvent { g, terminal: false });
    let config = MarchConfig {
        first_step: Some(1e-3),
        ..cfg(MarchMethod::BogackiShampine, 1e-6)
    };
    let t_end = exact_time(c, p, m0, 1.0);
    let mut sys = PowerLaw::new(c, p);
    let h = march(&mut sys, 0.0, [m0], t_end, &config, &ev, &[]).unwrap();
    assert_eq!(h.stop, Stop::End);
    assert_eq!(h.points[1].t, 1e-3);
    assert_eq!(
        h.events.iter().map(|e| e.index).collect::<Vec<_>>(),
        vec![0, 1, 2]
    );
    for e in &h.events {
        let bound = K * (config.rtol * m0 + config.atol) / (c * levels[e.index].powf(p));
        assert!(
            (e.t - exact_time(c, p, m0, levels[e.index])).abs() <= bound,
            "{e:?}"
        );
    }
}

#[test]
fn seeded_power_laws_within_the_rule() {
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 200,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[23u8; 32]),
    );
    let strategy = (
        0.1..5.0f64,
        0.3..2.5f64,
        0.5..20.0f64,
        0.1..0.9f64,
        prop_oneof![
            Just(MarchMethod::BogackiShampine),
            Just(MarchMethod::DormandPrince)
        ],
        prop_oneof![Just(1e-4), Just(1e-6), Just(1e-8)],
    );
    runner
        .run(&strategy, |(c, p, m0, frac, method, rtol)| {
            // March until m = frac·m0.
            let t_end = exact_time(c, p, m0, frac * m0);
            let config = cfg(method, rtol);
            let mut sys = PowerLaw::new(c, p);
            let h = march(&mut sys, 0.0, [m0], t_end, &config, &[], &[]).unwrap();
            prop_assert_eq!(&h.stop, &Stop::End);
            let bound = K * (rtol * m0 + config.atol);
            for pt in &h.points {
                let err = (pt.m[0] - exact(c, p, m0, pt.t)).abs();
                prop_assert!(err <= bound, "t = {}: error {:.2e} > {:.2e}", pt.t, err, bound);
            }
            Ok(())
        })
        .unwrap();
}
