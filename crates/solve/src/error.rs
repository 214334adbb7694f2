//! The one error type of the solver layer.

use std::convert::Infallible;

/// Why a solve failed. `E` is the caller's own error type (from an ODE right-hand side, a
/// residual or an event), carried unchanged in [`SolveError::System`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError<E> {
    /// The caller's right-hand side or residual returned an error.
    #[error("the system being solved failed: {0}")]
    System(#[source] E),
    /// A setting or input is outside its allowed range.
    #[error("invalid setting `{name}` = {value}: allowed {range}")]
    InvalidConfig {
        /// Name of the setting or input.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// f(a) and f(b) have the same sign (or one is not finite), so [a, b] brackets no root.
    #[error("no sign change on [{a}, {b}]: f(a) = {fa}, f(b) = {fb}")]
    NoBracket {
        /// Left end.
        a: f64,
        /// Right end.
        b: f64,
        /// f(a).
        fa: f64,
        /// f(b).
        fb: f64,
    },
    /// An open iteration (a paired secant round) stepped to `x` outside [lo, hi], or stalled
    /// on a flat chord (`x` is then the point where it stalled).
    #[error("iterate {x} left [{lo}, {hi}] (or the secant is flat there)")]
    LeftInterval {
        /// The iterate.
        x: f64,
        /// Lower end of the allowed interval.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// An iteration hit its bound before meeting its tolerance.
    #[error("not converged after {iterations} iterations; last residual {residual}")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The last residual (signed value of the function at the best point).
        residual: f64,
    },
    /// The adaptive step size fell below what f64 can resolve at `x`.
    #[error("step size {step} too small at x = {x}")]
    StepSizeTooSmall {
        /// Where the integrator stopped.
        x: f64,
        /// The step it would have needed.
        step: f64,
    },
    /// The step budget ran out before the end of the range.
    #[error("step limit {steps} reached at x = {x}")]
    MaxSteps {
        /// The step budget (attempted steps, accepted and rejected).
        steps: usize,
        /// Where the integrator stopped.
        x: f64,
    },
    /// A state, derivative, residual or event value was NaN or infinite.
    #[error("non-finite value at x = {x}")]
    NonFinite {
        /// Where it appeared.
        x: f64,
    },
    /// The evaluation budget (calls of the caller's system) ran out before the end.
    #[error("evaluation limit {evaluations} reached at x = {x}")]
    MaxEvaluations {
        /// The evaluation budget.
        evaluations: usize,
        /// The last accepted point.
        x: f64,
    },
    /// The caller's system stopped having a solution: it failed at every trial point down to
    /// the minimum step beyond `x`, the last point where it was solved (a quasi-steady state
    /// that ceased to exist, [`crate::march`]).
    #[error("the solved state ceased to exist after x = {x}: {error}")]
    Ceased {
        /// The last point where the system was solved.
        x: f64,
        /// The caller's error at the first failing trial point beyond it.
        #[source]
        error: E,
    },
    /// Newton's method ([`crate::newton`]) used up its iterations or residual evaluations
    /// before meeting its tolerance.
    #[error(
        "Newton not converged after {iterations} iterations ({evaluations} residual evaluations) \
         at x = {:?}; residual {:?}", .at.x, .at.residual
    )]
    NewtonNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Residual evaluations done.
        evaluations: usize,
        /// The last accepted iterate and the residual vector F(x) there.
        at: Box<NewtonPoint>,
    },
    /// The Jacobian at `x` is singular or too ill-conditioned for a Newton step: its
    /// reciprocal 1-norm condition number (of the scaled Jacobian) is `rcond`, below the
    /// setting `min_rcond` (0: exactly singular or a non-finite step; NaN: a non-finite entry).
    #[error("singular Jacobian at x = {x:?}: reciprocal condition number {rcond:e} (minimum {min_rcond:e})")]
    SingularJacobian {
        /// Where the Jacobian was formed.
        x: Box<[f64]>,
        /// Its reciprocal condition number.
        rcond: f64,
        /// The threshold it fell below.
        min_rcond: f64,
    },
    /// The backtracking line search found no step along the Newton direction from `x` with
    /// sufficient decrease of ½‖F‖² (Armijo) within its halvings, even with a fresh Jacobian.
    #[error(
        "line search failed at x = {:?} (iteration {iterations}): no sufficient decrease down \
         to step fraction {step:e}; residual {:?}", .at.x, .at.residual
    )]
    LineSearchFailed {
        /// Iterations done before this one.
        iterations: usize,
        /// The iterate the search started from and the residual vector F(x) there.
        at: Box<NewtonPoint>,
        /// The last (smallest) step fraction tried.
        step: f64,
    },
    /// A residual vector with a NaN or infinite component, where no backtracking can
    /// avoid it (at the start, in a finite-difference Jacobian, or in an undamped step).
    #[error("non-finite residual {:?} at x = {:?}", .at.residual, .at.x)]
    NonFiniteResidual {
        /// Where it was evaluated and the residual vector.
        at: Box<NewtonPoint>,
    },
}

/// A point of a Newton iteration and its residual vector, carried by the Newton failures
/// (boxed, so that vector-carrying variants do not enlarge every `SolveError`: the ODE and
/// root-finding results on the shooting's hot path move `SolveError`s by value).
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonPoint {
    /// The point x.
    pub x: Vec<f64>,
    /// F(x).
    pub residual: Vec<f64>,
}

impl NewtonPoint {
    /// The boxed point (x, F(x)).
    #[must_use]
    pub fn boxed(x: &[f64], residual: &[f64]) -> Box<Self> {
        Box::new(NewtonPoint {
            x: x.to_vec(),
            residual: residual.to_vec(),
        })
    }
}

impl SolveError<Infallible> {
    /// The same error in a `SolveError<E>` of any caller error type (a configuration error
    /// carries no caller error).
    pub fn widen<E>(self) -> SolveError<E> {
        match self {
            SolveError::System(never) => match never {},
            SolveError::InvalidConfig { name, value, range } => {
                SolveError::InvalidConfig { name, value, range }
            }
            SolveError::NoBracket { a, b, fa, fb } => SolveError::NoBracket { a, b, fa, fb },
            SolveError::LeftInterval { x, lo, hi } => SolveError::LeftInterval { x, lo, hi },
            SolveError::NotConverged { iterations, residual } => {
                SolveError::NotConverged { iterations, residual }
            }
            SolveError::StepSizeTooSmall { x, step } => SolveError::StepSizeTooSmall { x, step },
            SolveError::MaxSteps { steps, x } => SolveError::MaxSteps { steps, x },
            SolveError::NonFinite { x } => SolveError::NonFinite { x },
            SolveError::MaxEvaluations { evaluations, x } => SolveError::MaxEvaluations { evaluations, x },
            SolveError::Ceased { error: never, .. } => match never {},
            SolveError::NewtonNotConverged {
                iterations,
                evaluations,
                at,
            } => SolveError::NewtonNotConverged {
                iterations,
                evaluations,
                at,
            },
            SolveError::SingularJacobian { x, rcond, min_rcond } => {
                SolveError::SingularJacobian { x, rcond, min_rcond }
            }
            SolveError::LineSearchFailed { iterations, at, step } => {
                SolveError::LineSearchFailed { iterations, at, step }
            }
            SolveError::NonFiniteResidual { at } => SolveError::NonFiniteResidual { at },
        }
    }
}

/// `InvalidConfig` unless `ok`.
pub(crate) fn check(
    ok: bool,
    name: &'static str,
    value: f64,
    range: &'static str,
) -> Result<(), SolveError<Infallible>> {
    if ok {
        Ok(())
    } else {
        Err(SolveError::InvalidConfig { name, value, range })
    }
}
