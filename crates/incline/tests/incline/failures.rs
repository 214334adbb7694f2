//! Failures say what they are (issue 9): a step budget or an underflowing step is reported as
//! such, not as "reached packing or never reached the hold-up", and is not "no flow".

use incline::{InclineError, Model, catalogue};

#[test]
fn an_exhausted_step_budget_is_named() {
    // The smallest step budget, 1000, at rtol 1e-16 (the tightest accepted, for the scan shots
    // too): every shot to hold-up 6.6 needs more steps.
    let mut s = catalogue::fig4_9_three_flows();
    s.solver.ode.rtol = Some(1e-16);
    s.solver.scan.rtol = Some(1e-16);
    s.solver.ode.max_steps = Some(1000);
    let e = Model::new(&s).unwrap().solve().unwrap_err();
    let msg = e.to_string();
    match &e {
        InclineError::NoEvaluablePoint { cause, points, .. } => {
            assert!(*points >= 2);
            assert!(cause.to_string().contains("step limit 1000"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        msg.contains("failed at all") && msg.contains("step limit 1000"),
        "{msg}"
    );
    assert!(!e.is_no_flow(), "a step budget is not the physics");
}

#[test]
fn an_atol_that_underflows_every_step_is_refused() {
    // atol = 1e-300 made every step underflow (issue 9); it is now outside the accepted range
    // (tests/incline/budget.rs checks that the ends of the range solve).
    let mut s = catalogue::fig4_9_three_flows();
    s.solver.ode.atol = Some(1e-300);
    let e = Model::new(&s).unwrap_err();
    assert!(
        matches!(
            e,
            InclineError::OutOfRange {
                key: "solver.ode.atol",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_column_that_never_reaches_its_holdup_is_no_flow() {
    // Far above the steady range every column runs out of mass before m_t (the flow
    // accelerates): that is the physics, and searches read it as "no flow".
    let s = catalogue::fig4_9_three_flows();
    let e = Model::new(&s)
        .unwrap()
        .with_phi(25.0)
        .unwrap()
        .solve()
        .unwrap_err();
    assert!(e.is_no_flow(), "{e}");
}
