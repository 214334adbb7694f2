//! Continuation of branches of steady flows (`incline::branch`): the flows at a hold-up found
//! on the traced branch agree with `Model::solve`'s scan (Fig. 4.9), the folds are the turning
//! points of the prescribed-w_top curve m_t(w_top) (Fig. 4.8), the lower edge of the steady
//! range is a fold of the branch of bases in φ while the upper edge is not (Figs 4.6, 4.7), and
//! bad input or a broken branch is a typed error.

use incline::branch::{
    BranchEnd, BranchError, FoldKind, HoldupBranch, HoldupBranchConfig, PhiBranchConfig, existence_edge,
    flows_at_holdup, follow_holdup_branch, follow_phi_branch, trace_holdup_branch,
};
use incline::scene::StatisticalVibration;
use incline::{InclineError, Model, Scene};
use std::f64::consts::FRAC_PI_6;
use std::sync::OnceLock;

/// Fig. 4.9's scene: α = 0, θ = π/6, e = e_w = 0.9, φ = 13.5°, m_t = 6.6.
fn fig49() -> Scene {
    Scene::simple(0.9, 0.9, FRAC_PI_6, StatisticalVibration::default(), 13.5, 6.6)
}

/// The same scene with the free-surface temperature prescribed (the §4.5 procedure).
fn with_w_top(scene: &Scene, w_top: f64) -> Scene {
    let mut s = scene.clone();
    s.flow.m_t = None;
    s.flow.w_top = Some(w_top);
    s
}

/// The hold-ups of every base of the §4.5 procedure at `w_top` (empty when there is none).
fn holdups_at(scene: &Scene, w_top: f64) -> Vec<f64> {
    match Model::new(&with_w_top(scene, w_top)).unwrap().solve() {
        Ok(f) => f.solutions.iter().map(|s| s.scalars.m_t).collect(),
        Err(InclineError::NoBase { .. }) => Vec::new(),
        Err(e) => panic!("{e}"),
    }
}

/// The branch of Fig. 4.9's scene over the model's whole w_top range [1e-6, 20], once.
fn fig49_branch() -> &'static (Model, HoldupBranch) {
    static B: OnceLock<(Model, HoldupBranch)> = OnceLock::new();
    B.get_or_init(|| {
        let model = Model::new(&fig49()).unwrap();
        let b = trace_holdup_branch(&model, &HoldupBranchConfig::for_model(&model)).unwrap();
        (model, b)
    })
}

/// Both routes are Brent roots (to x_tol) of the same deterministic residual, so each lies
/// within x_tol·max(1, w) + 2ε|w| of the one sign change; they agree to 4·x_tol·max(1, w).
/// The branch's crossing `a` (Brent on w_top to x_tol) and `solve`'s root `s` are the same
/// root: within 4·x_tol plus the error estimate `solve` states for its root (the last secant
/// step of its polish, `RootRecord::w_top_error`).
fn same_root(model: &Model, a: f64, s: &incline::Solution) -> bool {
    let b = s.scalars.w_top;
    (a - b).abs() <= 4.0 * model.solver_record().root.x_tol * a.max(1.0) + s.root.w_top_error
}

#[test]
fn the_branch_finds_the_three_flows_of_fig_4_9_that_solve_finds() {
    let model = Model::new(&fig49()).unwrap();
    let (branch, flows) = flows_at_holdup(&model).unwrap();
    branch.complete().unwrap();
    let solved = model.solve().unwrap();
    assert_eq!(flows.len(), 3, "{flows:?}");
    assert_eq!(solved.solutions.len(), 3);
    for (f, s) in flows.iter().zip(&solved.solutions) {
        assert!(
            same_root(&model, f.w_top, s),
            "{} vs {}",
            f.w_top,
            s.scalars.w_top
        );
        assert!(f.bracket.0 <= f.w_top && f.w_top <= f.bracket.1);
    }
    // The documented values (docs/validation.md) to their 5 digits.
    for (f, w) in flows.iter().zip([0.11234, 0.24668, 0.53568]) {
        assert!((f.w_top - w).abs() <= 5e-6, "{} vs {w}", f.w_top);
    }
    // Every branch point is a zero of the residual to the corrector tolerance: the secant
    // stops when its update is ≤ 1e-8·max(1, |ln w|, m) ≤ 1.4e-7, times |∇r| ≤ 1 here.
    let worst = branch.points.iter().map(|p| p.residual.abs()).fold(0.0, f64::max);
    assert!(worst <= 1.4e-7, "largest |r| on the branch {worst:e}");
    assert!(branch.points.windows(2).all(|p| p[1].w_top > p[0].w_top));
}

#[test]
fn none_one_two_or_three_flows_between_the_folds_as_solve_finds() {
    let (model, branch) = fig49_branch();
    // m_t above the maximum fold, between the plateau and it, between the folds, below both.
    for (m_t, count) in [(7.9, 0), (7.5, 2), (7.0, 3), (6.6, 3), (5.0, 1)] {
        let flows = branch.flows_at(model, m_t).unwrap();
        assert_eq!(flows.len(), count, "m_t = {m_t}: {flows:?}");
        let mut scene = fig49();
        scene.flow.m_t = Some(m_t);
        match Model::new(&scene).unwrap().solve() {
            Ok(s) => {
                assert_eq!(s.solutions.len(), count, "m_t = {m_t}");
                for (f, s) in flows.iter().zip(&s.solutions) {
                    assert!(same_root(model, f.w_top, s), "m_t = {m_t}");
                }
            }
            Err(InclineError::NoSteadyState { .. }) => assert_eq!(count, 0),
            Err(e) => panic!("{e}"),
        }
    }
}

#[test]
fn the_folds_are_the_turning_points_of_the_prescribed_w_top_curve() {
    let (_, branch) = fig49_branch();
    let kinds: Vec<FoldKind> = branch.folds.iter().map(|f| f.kind).collect();
    assert_eq!(
        kinds,
        [FoldKind::Minimum, FoldKind::Maximum],
        "{:?}",
        branch.folds
    );
    let scene = fig49();
    for (f, m_ref) in branch.folds.iter().zip([6.474, 7.802]) {
        // The grid of Fig 4.8 (step 0.01) gives 6.474 and 7.802 to its 4 digits.
        assert!((f.m_t - m_ref).abs() <= 1e-3, "{f:?}");
        // Independently, prescribing w_top at the fold gives the fold's hold-up: the fold is
        // on the branch to the corrector tolerance 1e-8·max(1, |ln w|, m) ≈ 8e-8; 1e-6 is that
        // with a margin of ~10 for the ODE rtol 1e-9 of both routes.
        let m_here = holdups_at(&scene, f.w_top);
        assert_eq!(m_here.len(), 1);
        assert!((m_here[0] - f.m_t).abs() <= 1e-6, "{} vs {}", m_here[0], f.m_t);
        // And it is an extremum of m_t(w_top): 2 % either side the curve lies beyond it by
        // ~|m''|(0.02 w)²/2 ≈ 4e-4 ≫ the 1e-6 above.
        for w in [0.98 * f.w_top, 1.02 * f.w_top] {
            let m = holdups_at(&scene, w)[0];
            match f.kind {
                FoldKind::Minimum => assert!(m > f.m_t + 1e-6, "{m} at {w}"),
                FoldKind::Maximum => assert!(m < f.m_t - 1e-6, "{m} at {w}"),
            }
        }
    }
}

/// The cold flows of Figs 4.6, 4.7 at θ = π/6, e = e_w = 0.9.
fn cold(phi: f64) -> Scene {
    let mut s = Scene::simple(0.9, 0.9, FRAC_PI_6, StatisticalVibration::default(), phi, 1.0);
    s.flow.m_t = None;
    s.flow.w_top = Some(1e-3);
    s
}

fn cold_holdups(phi: f64) -> Vec<f64> {
    holdups_at(&cold(phi), 1e-3)
}

#[test]
fn the_lower_edge_of_the_steady_range_is_a_fold_of_the_bases() {
    // Start at the dense cold flow at 5.75° (the figures' first scan point) and descend.
    let m0 = cold_holdups(5.75).into_iter().find(|m| *m >= 1e-3).unwrap();
    let (fold, branch) = existence_edge(&cold(5.75), 1e-3, (m0, 5.75), &PhiBranchConfig::default()).unwrap();
    assert_eq!(fold.kind, FoldKind::Minimum);
    assert_eq!(branch.end, BranchEnd::FoldReached);
    assert!(fold.phi_deg > 5.5 && fold.phi_deg < 5.75, "{fold:?}");
    // The defining property, by the §4.5 procedure itself: no base 1e-3° below the fold, and
    // 1e-3° above it two bases whose hold-ups straddle the fold's.
    assert!(cold_holdups(fold.phi_deg - 1e-3).is_empty());
    let above = cold_holdups(fold.phi_deg + 1e-3);
    assert!(
        above.len() >= 2 && above[0] < fold.m && fold.m < above[1],
        "{above:?} around {}",
        fold.m
    );
}

#[test]
fn the_upper_edge_is_an_asymptote_not_a_fold() {
    // The deep cold flow at 15.5°, followed toward larger φ: its hold-up grows without a turn
    // in φ until it leaves the box at m = 60, below the bisected edge 15.834°.
    let m0 = cold_holdups(15.5)[0];
    let mut cfg = PhiBranchConfig {
        stop_at_first_fold: false,
        m_range: (1e-9, 60.0),
        ..PhiBranchConfig::default()
    };
    cfg.continuation.direction = 1.0;
    let b = follow_phi_branch(&cold(15.5), 1e-3, (m0, 15.5), &cfg).unwrap();
    assert!(b.folds.is_empty(), "{:?}", b.folds);
    assert!(
        matches!(b.end, BranchEnd::LeftBox { x, .. } if x > 60.0),
        "{:?}",
        b.end
    );
    assert!(
        b.points
            .windows(2)
            .all(|p| p[1].phi_deg > p[0].phi_deg && p[1].m > p[0].m)
    );
    let last = b.points.last().unwrap();
    assert!(last.phi_deg > 15.8 && last.phi_deg < 15.834, "{last:?}");
    // Past the asymptote there is no base at all.
    assert!(cold_holdups(15.85).is_empty());
}

#[test]
fn a_branch_that_leaves_its_box_before_the_fold_is_a_typed_error() {
    let m0 = cold_holdups(5.75).into_iter().find(|m| *m >= 1e-3).unwrap();
    let cfg = PhiBranchConfig {
        phi_range_deg: (5.7, 45.0),
        ..PhiBranchConfig::default()
    };
    match existence_edge(&cold(5.75), 1e-3, (m0, 5.75), &cfg) {
        Err(BranchError::LeftRange { p, wanted, .. }) => {
            assert!(p < 5.7, "{p}");
            assert_eq!(wanted, "a fold in phi");
        }
        other => panic!("{other:?}"),
    }
    let cfg = PhiBranchConfig {
        continuation: solve::continuation::ContinuationConfig {
            max_points: 2,
            ..PhiBranchConfig::default().continuation
        },
        ..PhiBranchConfig::default()
    };
    assert!(matches!(
        existence_edge(&cold(5.75), 1e-3, (m0, 5.75), &cfg),
        Err(BranchError::MaxPoints { .. })
    ));
}

#[test]
fn a_corrector_that_cannot_converge_is_a_typed_error() {
    let (model, branch) = fig49_branch();
    let p = branch.points[branch.points.len() / 2];
    let mut cfg = HoldupBranchConfig::for_model(model);
    // One secant iteration and no step reduction (ds = ds_min = ds_max): the start, on the
    // branch to |r| ~ 1e-15, passes by f_tol; the first unit step cannot be corrected.
    cfg.continuation.ds = 1.0;
    cfg.continuation.ds_min = 1.0;
    cfg.continuation.ds_max = 1.0;
    cfg.continuation.corrector.max_iterations = 1;
    cfg.continuation.corrector.f_tol = 1e-12;
    let b = follow_holdup_branch(model, (p.w_top, p.m_t), &cfg).unwrap();
    assert!(
        b.ends
            .iter()
            .all(|e| matches!(e, BranchEnd::CorrectorFailed { .. })),
        "{:?}",
        b.ends
    );
    match b.flows_at(model, 6.6) {
        Err(BranchError::CorrectorFailed {
            iterations, residual, ..
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual.is_finite());
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn no_steady_flow_bad_input_and_extremes_are_typed_errors() {
    // Above the steady range (φ = 20° > φ_max = 15.83°): no flow to start from.
    let mut steep = fig49();
    steep.flow.phi_deg = 20.0;
    let model = Model::new(&steep).unwrap();
    // Every column packs or runs out of mass before m_t: no evaluable point, which is no flow.
    assert!(matches!(model.solve(), Err(ref e @ InclineError::NoEvaluablePoint { .. }) if e.is_no_flow()));
    match flows_at_holdup(&model) {
        Err(BranchError::NoStart { w_top, .. }) => assert!(w_top.is_finite() && w_top > 0.0),
        other => panic!("{other:?}"),
    }
    // A scene prescribing w_top has no hold-up to intersect.
    let top = Model::new(&with_w_top(&fig49(), 0.2)).unwrap();
    assert!(matches!(
        flows_at_holdup(&top),
        Err(BranchError::OutOfRange {
            name: "flow.w_top",
            ..
        })
    ));
    let (model, branch) = fig49_branch();
    for m in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
        assert!(matches!(
            branch.flows_at(model, m),
            Err(BranchError::OutOfRange { name: "m_t", .. })
        ));
    }
    let good = HoldupBranchConfig::for_model(model);
    for (cfg, name) in [
        (
            HoldupBranchConfig {
                w_range: (0.0, 1.0),
                ..good
            },
            "w_range",
        ),
        (
            HoldupBranchConfig {
                m_range: (5.0, 5.0),
                ..good
            },
            "m_range",
        ),
        (
            HoldupBranchConfig {
                w_start: 50.0,
                ..good
            },
            "w_start",
        ),
        (
            HoldupBranchConfig {
                fold_tol: f64::NAN,
                ..good
            },
            "fold_tol",
        ),
    ] {
        match trace_holdup_branch(model, &cfg) {
            Err(BranchError::OutOfRange { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(matches!(
        follow_holdup_branch(model, (f64::NAN, 6.6), &good),
        Err(BranchError::OutOfRange {
            name: "start.w_top",
            ..
        })
    ));
    let phi = PhiBranchConfig::default();
    for (w, start) in [
        (f64::NAN, (1e-2, 5.75)),
        (1e-3, (0.0, 5.75)),
        (-1.0, (1e-2, 5.75)),
    ] {
        assert!(matches!(
            follow_phi_branch(&cold(5.75), w, start, &phi),
            Err(BranchError::OutOfRange { .. })
        ));
    }
    assert!(matches!(
        follow_phi_branch(
            &cold(5.75),
            1e-3,
            (1e-2, 5.75),
            &PhiBranchConfig {
                phi_range_deg: (10.0, 50.0),
                ..phi
            }
        ),
        Err(BranchError::OutOfRange {
            name: "phi_range_deg",
            ..
        })
    ));
    // A start outside the φ box is refused by the continuation itself.
    assert!(matches!(
        follow_phi_branch(
            &cold(5.75),
            1e-3,
            (1e-2, 5.75),
            &PhiBranchConfig {
                phi_range_deg: (10.0, 20.0),
                ..phi
            }
        ),
        Err(BranchError::OutOfRange { .. })
    ));
}
