//! Issue 9, cases 3 and 4 and "validation ranges that work": each preset's stated accuracy from
//! small to large hold-ups, the run budget of a solve (evaluations and wall clock) with its
//! typed error, the progress hook, and the ends of the accepted ranges of the tolerances and
//! budgets.

use incline::scene::PresetName;
use incline::{InclineError, Model, ProgressReport, Scene, catalogue};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

fn example(stem: &str) -> Scene {
    catalogue::examples()
        .into_iter()
        .find(|(n, _)| *n == stem)
        .unwrap_or_else(|| panic!("no example {stem}"))
        .1
}

fn at_holdup(stem: &str, m_t: f64) -> Scene {
    let mut s = example(stem);
    s.flow.m_t = Some(m_t);
    s
}

/// (w_top, β, ṁ) of every flow.
fn flows(s: &Scene) -> Vec<(f64, f64, f64)> {
    let f = Model::new(s).unwrap().solve().unwrap();
    f.solutions
        .iter()
        .map(|x| (x.scalars.w_top, x.scalars.beta, x.scalars.m_dot))
        .collect()
}

/// Case 3: at m_t = 1e-3 the default preset's w_top erred by 6.7e-7 (the hold-up's absolute
/// tolerance did not scale with m_t). Each preset meets `PresetName::stated_accuracy` against
/// the accurate preset at rtol 1e-13, atol 1e-15 (the work-precision reference), on the Fig.
/// 4.2 bed at m_t = 1e-3 and 25 (the largest of the grid in docs/performance.md with a flow)
/// and the Fig. 4.10 vibrating incline at m_t = 2 and 45.
#[test]
fn each_preset_meets_its_stated_accuracy_from_small_to_large_holdups() {
    for (stem, m_t) in [
        ("fig4_02_bed_holdup", 1e-3),
        ("fig4_02_bed_holdup", 25.0),
        ("fig4_10_incline_alpha", 2.0),
        ("fig4_10_incline_alpha", 45.0),
    ] {
        let mut reference = at_holdup(stem, m_t);
        reference.solver.preset = PresetName::Accurate;
        reference.solver.ode.rtol = Some(1e-13);
        reference.solver.ode.atol = Some(1e-15);
        let reference = flows(&reference);
        assert!(!reference.is_empty());
        for preset in [PresetName::Fast, PresetName::Default, PresetName::Accurate] {
            let mut s = at_holdup(stem, m_t);
            s.solver.preset = preset;
            let got = flows(&s);
            assert_eq!(got.len(), reference.len(), "{stem} m_t = {m_t} {preset:?}");
            let (tol_w, tol_profile) = preset.stated_accuracy();
            for (g, r) in got.iter().zip(&reference) {
                let ctx = format!("{stem} m_t = {m_t} {preset:?}: {g:?} vs {r:?}");
                // Relative errors; ṁ = 0 exactly on a horizontal bed (both sides).
                assert!((g.0 - r.0).abs() <= tol_w * r.0.abs(), "w_top {ctx}");
                assert!((g.1 - r.1).abs() <= tol_profile * r.1.abs(), "beta {ctx}");
                assert!((g.2 - r.2).abs() <= tol_profile * r.2.abs(), "m_dot {ctx}");
            }
        }
    }
}

/// An RK4 scene whose shots are long (the Fig. 4.2 bed at the smallest step, 1e-4, and the
/// largest step budget: ~10⁶ steps per shot).
fn slow_rk4() -> Scene {
    let mut s = example("fig4_02_bed_holdup");
    s.solver.ode.method = Some(incline::scene::MethodName::Rk4);
    s.solver.ode.step = Some(1e-4);
    s.solver.ode.max_steps = Some(100_000_000);
    s
}

/// Case 4 with a work budget (deterministic): the solve ends with `BudgetExhausted` naming
/// `solver.budget.evaluations`, having spent more than the limit; not "no flow".
#[test]
fn an_exhausted_evaluation_budget_is_a_typed_error() {
    let mut s = slow_rk4();
    s.solver.budget.evaluations = Some(100_000);
    let e = Model::new(&s).unwrap().solve().unwrap_err();
    match e {
        InclineError::BudgetExhausted { key, spent, limit } => {
            assert_eq!(key, "solver.budget.evaluations");
            assert_eq!(limit, 1e5);
            assert!(spent > limit, "{spent}");
        }
        ref other => panic!("{other:?}"),
    }
    assert!(!e.is_no_flow());
    assert!(e.to_string().contains("solver.budget.evaluations"), "{e}");
    // solve_near and a single shot are runs with the same budget.
    let m = Model::new(&s).unwrap();
    let near = m.solve_near(0.5).unwrap_err();
    assert!(
        matches!(
            near,
            InclineError::BudgetExhausted {
                key: "solver.budget.evaluations",
                ..
            }
        ),
        "{near:?}"
    );
}

/// Case 4 (rk4, step 1e-6 … ran for minutes): with the wall-clock budget at its smallest,
/// 0.1 s, a scene whose single shot needs ~4·10⁶ evaluations ends with the typed error naming
/// `solver.budget.seconds` (the assertion is on the error, not on a time).
#[test]
fn an_exhausted_wall_clock_budget_is_a_typed_error() {
    let mut s = slow_rk4();
    s.solver.budget.seconds = Some(0.1);
    s.solver.budget.evaluations = Some(1_000_000_000_000);
    let e = Model::new(&s).unwrap().solve().unwrap_err();
    match e {
        InclineError::BudgetExhausted { key, spent, limit } => {
            assert_eq!(key, "solver.budget.seconds");
            assert_eq!(limit, 0.1);
            // Reported to the millisecond.
            assert!(spent >= limit, "{spent}");
        }
        other => panic!("{other:?}"),
    }
}

/// The progress hook is called (with `Duration::ZERO`, at every charged chunk of evaluations)
/// with evaluations within the budget and the depth of the integration; the result does not
/// change.
#[test]
fn the_progress_hook_reports_evaluations_and_depth() {
    let s = example("fig4_02_bed_holdup");
    let calls = Arc::new(AtomicUsize::new(0));
    let reports: Arc<Mutex<Vec<ProgressReport>>> = Arc::default();
    let (c, r) = (calls.clone(), reports.clone());
    let hook = move |p: &ProgressReport| {
        c.fetch_add(1, Ordering::Relaxed);
        r.lock().unwrap().push(*p);
    };
    let plain = Model::new(&s).unwrap().solve().unwrap();
    let m = Model::new(&s)
        .unwrap()
        .with_progress(Arc::new(hook), Duration::ZERO);
    let with = m.solve().unwrap();
    assert_eq!(
        plain.solutions[0].scalars.w_top.to_bits(),
        with.solutions[0].scalars.w_top.to_bits()
    );
    assert!(calls.load(Ordering::Relaxed) >= 1);
    for p in reports.lock().unwrap().iter() {
        assert!(p.evaluations > 0 && p.evaluations <= p.max_evaluations, "{p:?}");
        assert!(p.depth.is_finite() && p.depth >= 0.0, "{p:?}");
        assert_eq!(p.max_seconds, incline::scene::DEFAULT_BUDGET_SECONDS);
    }
    assert_eq!(
        m.solver_record().budget.evaluations,
        incline::scene::DEFAULT_BUDGET_EVALUATIONS
    );
}

type Edit = fn(&mut Scene, f64);

/// Validation ranges that work: each end of the accepted range of `solver.ode.rtol`,
/// `solver.ode.atol`, `solver.budget.seconds`, `solver.budget.evaluations`,
/// `solver.ode.max_steps`, `solver.root.x_tol` and `solver.checks.energy_tolerance` solves
/// the Fig. 4.2 example (its one flow), and a value just outside is `OutOfRange` naming the
/// key. (`solver.root.x_tol` has no lower end: 1e-300 stands for it.)
#[test]
fn the_ends_of_each_accepted_range_solve_and_just_outside_is_refused() {
    let cases: [(&str, f64, f64, f64, f64, Edit); 7] = [
        ("solver.ode.rtol", 1e-16, 1e-4, 0.99e-16, 1.01e-4, |s, v| {
            s.solver.ode.rtol = Some(v)
        }),
        ("solver.ode.atol", 1e-100, 1e-3, 0.99e-100, 1.01e-3, |s, v| {
            s.solver.ode.atol = Some(v)
        }),
        ("solver.budget.seconds", 0.1, 1e6, 0.099, 1.01e6, |s, v| {
            s.solver.budget.seconds = Some(v)
        }),
        (
            "solver.budget.evaluations",
            1e5,
            1e12,
            99_999.0,
            1e12 + 1.0,
            |s, v| s.solver.budget.evaluations = Some(v as u64),
        ),
        ("solver.ode.max_steps", 1000.0, 1e8, 999.0, 1e8 + 1.0, |s, v| {
            s.solver.ode.max_steps = Some(v as usize)
        }),
        ("solver.root.x_tol", 1e-300, 1e-2, 0.0, 1.01e-2, |s, v| {
            s.solver.root.x_tol = Some(v)
        }),
        (
            "solver.checks.energy_tolerance",
            1e-4,
            1.0,
            0.99e-4,
            1.01,
            |s, v| s.solver.checks.energy_tolerance = v,
        ),
    ];
    let base = example("fig4_02_bed_holdup");
    for (key, lo, hi, below, above, edit) in cases {
        for v in [lo, hi] {
            let mut s = base.clone();
            edit(&mut s, v);
            let f = Model::new(&s).unwrap().solve();
            assert!(
                f.as_ref().is_ok_and(|f| f.solutions.len() == 1),
                "{key} = {v}: {:?}",
                f.err()
            );
        }
        for v in [below, above] {
            let mut s = base.clone();
            edit(&mut s, v);
            match Model::new(&s) {
                Err(InclineError::OutOfRange { key: k, range, .. }) => {
                    assert_eq!(k, key);
                    assert!(!range.is_empty());
                }
                other => panic!("{key} = {v}: {:?}", other.map(|_| ())),
            }
        }
    }
}

/// The Fig. 4.2 bed at m_t = 1e-3 with RK4 at step `h`, on a w_top range of ±10 % around the
/// default solve's flow scanned at 3 points (hot columns run to the depth limit at a fixed
/// step): its one flow.
fn rk4_solves_at(h: f64) {
    let w = flows(&at_holdup("fig4_02_bed_holdup", 1e-3))[0].0;
    let mut s = at_holdup("fig4_02_bed_holdup", 1e-3);
    s.solver.scan.w_top_min = 0.9 * w;
    s.solver.scan.w_top_max = 1.1 * w;
    s.solver.scan.points = Some(3);
    s.solver.scan.stride = Some(1);
    s.solver.ode.method = Some(incline::scene::MethodName::Rk4);
    s.solver.ode.step = Some(h);
    let f = Model::new(&s).unwrap().solve();
    assert!(
        f.as_ref().is_ok_and(|f| f.solutions.len() == 1),
        "step {h}: {:?}",
        f.err()
    );
}

/// The RK4 step's accepted range [1e-4, 0.1]: the upper end solves (the lower end in
/// [`the_smallest_rk4_step_solves`]); just outside either end is refused.
#[test]
fn the_ends_of_the_rk4_step_range() {
    rk4_solves_at(0.1);
    for h in [0.99e-4, 0.101] {
        let mut s = at_holdup("fig4_02_bed_holdup", 1e-3);
        s.solver.ode.step = Some(h);
        assert!(
            matches!(
                Model::new(&s),
                Err(InclineError::OutOfRange {
                    key: "solver.ode.step",
                    ..
                })
            ),
            "step {h}"
        );
    }
}

/// The lower end of the RK4 step, 1e-4, solves too (17 s in release: ~10⁶ steps per shot,
/// hence not in the default suite; `cargo test --release -p incline -- --ignored smallest`).
#[test]
#[ignore = "17 s: run with --ignored"]
fn the_smallest_rk4_step_solves() {
    rk4_solves_at(1e-4);
}
