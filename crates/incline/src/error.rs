//! The incline layer's error type.

use boundary::BoundaryError;
use boundary::spec::SpecError;
use geometry::GeometryError;
use kinetic::KineticError;
use solve::SolveError;
use solve::shooting::{Rejected, Rejection};
use std::convert::Infallible;

/// Why a scene is invalid or a steady flow could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InclineError {
    /// A scene value outside its allowed range; `key` is the scene key (`flow.phi_deg`, …).
    #[error("scene key `{key}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The scene key, as written in a scene file.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// Keys that must be given together, or exactly one of which must be given.
    #[error("scene keys {keys}: {reason}")]
    KeyChoice {
        /// The keys involved.
        keys: &'static str,
        /// What is required.
        reason: &'static str,
    },
    /// A vibration with B₂₃ ≠ 0: the x₃-balance of §4.2 needs M₃ = 0, hence B₂₃ = 0 by (3.23),
    /// and (4.20) is written for that case.
    #[error(
        "vibration has B23 = {b23} (in units of sigma g): a steady parallel flow needs M_3 = 0, which by eq. (3.23) requires B23 = 0 (section 4.2; eq. (4.20) assumes it)"
    )]
    B23NonZero {
        /// The rejected B₂₃/(σg).
        b23: f64,
    },
    /// The solid fraction reached the packing limit ν_m (guard: 1 − ν/ν_m below
    /// [`crate::model::PACKING_GUARD`]) before the requested hold-up.
    #[error(
        "the integration from the free surface reached random close packing (nu = {nu}, nu_m = {nu_m}) at depth {depth} with hold-up {mass} (target {target})"
    )]
    ReachedPacking {
        /// Depth below the free surface.
        depth: f64,
        /// Solid fraction reached.
        nu: f64,
        /// ν_m.
        nu_m: f64,
        /// Hold-up accumulated.
        mass: f64,
        /// The hold-up that was to be reached.
        target: f64,
    },
    /// The integration ended (range limit) before the hold-up target was reached.
    #[error("the hold-up {target} was not reached: {mass} at depth {depth}")]
    HoldupNotReached {
        /// Depth reached.
        depth: f64,
        /// Hold-up reached.
        mass: f64,
        /// The target.
        target: f64,
    },
    /// No steady state: the base residual of §4.3 has no sign change on the searched range of
    /// the free-surface temperature.
    #[error(
        "no steady state in range: the base energy residual has no sign change for w_top in [{w_min}, {w_max}] ({evaluated} of {points} scan points evaluated{}) at phi = {phi_deg} deg",
        residual_span(*evaluated, *r_first, *r_last)
    )]
    NoSteadyState {
        /// Lower end of the searched w_top range.
        w_min: f64,
        /// Upper end.
        w_max: f64,
        /// Scan points.
        points: usize,
        /// Scan points at which the residual could be evaluated.
        evaluated: usize,
        /// Residual at the first evaluated point (NaN if none).
        r_first: f64,
        /// Residual at the last evaluated point (NaN if none).
        r_last: f64,
        /// Inclination (degrees).
        phi_deg: f64,
    },
    /// With a prescribed free-surface temperature: no depth at which the base conditions
    /// (4.20), (4.22) hold, down to the hold-up `m_max` or the packing guard.
    #[error(
        "no steady state for w_top = {w_top}: the base energy residual has no sign change down to hold-up {mass} (m_max = {m_max}, depth {depth})"
    )]
    NoBase {
        /// The prescribed w_top.
        w_top: f64,
        /// Hold-up reached by the integration.
        mass: f64,
        /// The largest hold-up searched.
        m_max: f64,
        /// Depth reached.
        depth: f64,
    },
    /// The base residual vanishes identically (e = e_w = 1 with no vibration on a horizontal
    /// bed: no energy is supplied or dissipated, so the temperature is undetermined).
    #[error(
        "the base energy residual vanishes for every w_top (no energy supply or dissipation): the temperature is undetermined"
    )]
    Indeterminate,
    /// The vibration spec could not be built; the spec's error names the scene key
    /// (`vibration.statistical.vn2`, …).
    #[error(transparent)]
    Vibration(#[from] SpecError),
    /// A closure error.
    #[error(transparent)]
    Kinetic(#[from] KineticError),
    /// A boundary-condition error.
    #[error(transparent)]
    Boundary(#[from] BoundaryError),
    /// A geometry error (bumpy wall).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// An invalid solver setting.
    #[error(transparent)]
    SolverConfig(#[from] SolveError<Infallible>),
    /// The shooting residual could not be evaluated at any scan point: the integration from the
    /// free surface failed everywhere, for the reason of the first point (e.g. the hold-up is
    /// not reached, the step budget `solver.ode.max_steps` ran out, the step size underflowed).
    #[error(
        "no steady flow at phi = {phi_deg} deg: the integration from the free surface failed at all {points} points of w_top in [{w_min}, {w_max}]; at the first: {cause}"
    )]
    NoEvaluablePoint {
        /// Lower end of the searched w_top range.
        w_min: f64,
        /// Upper end.
        w_max: f64,
        /// Scan points.
        points: usize,
        /// Inclination (degrees).
        phi_deg: f64,
        /// Why the first point failed.
        cause: Box<InclineError>,
    },
    /// The residual changes sign (brackets were found), but every root in them was rejected:
    /// each bracket with its reason (e.g. an integration artefact failing the energy balance).
    #[error(
        "no steady flow at phi = {phi_deg} deg: the base residual changes sign, but every root was rejected: {}",
        rejections(rejected)
    )]
    AllRejected {
        /// Each bracket (in w_top, or in depth with w_top prescribed) and why its root was
        /// rejected.
        rejected: Vec<Rejected<InclineError>>,
        /// Inclination (degrees).
        phi_deg: f64,
    },
    /// The root found near a guess (`Model::solve_near`) failed a check.
    #[error("the steady flow found near w_top = {w_top} was rejected: {reason}")]
    Rejected {
        /// The guess.
        w_top: f64,
        /// Why.
        reason: Box<Rejection<InclineError>>,
    },
    /// A root of the shooting residual that fails the global energy balance (the relative
    /// residual of `crate::checks::energy_residual` exceeds `solver.checks.energy_tolerance`): an
    /// artefact of the integration, not a steady flow.
    #[error(
        "fails the global energy balance: relative residual {residual:e} > solver.checks.energy_tolerance = {tolerance:e} at w_top = {w_top} (an integration artefact, not a steady flow)"
    )]
    EnergyBalance {
        /// The relative residual.
        residual: f64,
        /// `solver.checks.energy_tolerance`.
        tolerance: f64,
        /// The free-surface temperature of the root.
        w_top: f64,
    },
    /// The global energy balance of a root could not be evaluated.
    #[error("energy balance not evaluable: {0}")]
    EnergyNotEvaluable(Box<InclineError>),
    /// A solve spent its run budget (`solver.budget.evaluations` or `solver.budget.seconds`)
    /// before it ended: a numerical failure, not "no flow".
    #[error(
        "run budget exhausted: {spent} of {limit} allowed by {key} (raise {key}, or use cheaper settings: a larger solver.ode.step, looser tolerances, a narrower w_top range)"
    )]
    BudgetExhausted {
        /// The budget setting (`solver.budget.evaluations` or `solver.budget.seconds`).
        key: &'static str,
        /// What was spent (evaluations, or seconds).
        spent: f64,
        /// The limit.
        limit: f64,
    },
    /// An integration or root-finding failure; the inner error carries the system's error.
    #[error("solver: {0}")]
    Solver(#[source] Box<SolveError<InclineError>>),
}

impl InclineError {
    /// True when the error says the scene has no steady flow (the physics: no sign change, no
    /// base, every root rejected, or a column that never reaches its hold-up or packs before),
    /// false for an invalid scene or a numerical failure (a step budget, an underflowing step),
    /// which must not be read as "no flow" by searches over a parameter.
    #[must_use]
    pub fn is_no_flow(&self) -> bool {
        let physical = |e: &InclineError| {
            matches!(
                e,
                InclineError::HoldupNotReached { .. } | InclineError::ReachedPacking { .. }
            )
        };
        match self {
            InclineError::NoSteadyState { .. } | InclineError::NoBase { .. } => true,
            // Every root rejected by the physics (a pole, the energy balance, no bracket at the
            // preset's tolerances), not by an integration that failed numerically.
            InclineError::AllRejected { rejected, .. } => rejected.iter().all(|(_, r)| match r {
                Rejection::NotRefined(SolveError::System(e)) => physical(e),
                _ => true,
            }),
            InclineError::NoEvaluablePoint { cause, .. } => physical(cause),
            _ => false,
        }
    }
}

impl From<SolveError<InclineError>> for InclineError {
    fn from(e: SolveError<InclineError>) -> Self {
        match e {
            // The system's own error is reported as itself, not wrapped.
            SolveError::System(inner) => inner,
            other => InclineError::Solver(Box::new(other)),
        }
    }
}

/// "[a, b]: reason; …" for [`InclineError::AllRejected`].
fn rejections(rejected: &[Rejected<InclineError>]) -> String {
    rejected
        .iter()
        .map(|((a, b), r)| format!("[{a}, {b}]: {r}"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// "; residual from a to b", or why there is none, for [`InclineError::NoSteadyState`].
fn residual_span(evaluated: usize, r_first: f64, r_last: f64) -> String {
    if evaluated == 0 {
        "; the integration from the free surface failed at every point".to_string()
    } else {
        format!("; residual from {r_first} to {r_last}")
    }
}
