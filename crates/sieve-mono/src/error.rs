//! Typed errors of the Chapter 6 monosized sieving model.

use boundary::BoundaryError;
use boundary::spec::SpecError;
use kinetic::KineticError;
use solve::SolveError;

/// Why a sieve scene or a quasi-steady state failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SieveError {
    /// A scene value or setting outside its allowed range.
    #[error("`{key}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The dotted scene key.
        key: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// Two keys that exclude each other, or a key that needs another.
    #[error("{keys}: {reason}")]
    KeyChoice {
        /// The keys.
        keys: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The vibration of the scene.
    #[error(transparent)]
    Vibration(#[from] SpecError),
    /// The closure failed (e.g. a state past random close packing).
    #[error("closure: {0}")]
    Kinetic(#[from] KineticError),
    /// The sieve rates failed.
    #[error("sieve rates: {0}")]
    Boundary(#[from] BoundaryError),
    /// The integration or root finding failed.
    #[error("solver: {0}")]
    Solve(Box<SolveError<SieveError>>),
    /// The column packed (ν reached the packing guard) before it held the hold-up.
    #[error(
        "the column from w_top = {w_top} reached random close packing at depth {depth} holding {mass} of m_t = {target}"
    )]
    ReachedPacking {
        /// The free-surface temperature of the shot.
        w_top: f64,
        /// Depth reached.
        depth: f64,
        /// Hold-up reached.
        mass: f64,
        /// The hold-up to be reached.
        target: f64,
    },
    /// The column ended (diluted or at the depth limit) before it held the hold-up.
    #[error("the column from w_top = {w_top} ended at depth {depth} holding {mass} of m_t = {target}")]
    HoldupNotReached {
        /// The free-surface temperature of the shot.
        w_top: f64,
        /// Depth reached.
        depth: f64,
        /// Hold-up reached.
        mass: f64,
        /// The hold-up to be reached.
        target: f64,
    },
    /// The momentum balance at the sieve (6.32) needs a negative shielding factor: the
    /// momentum carried out through the holes exceeds the pressure on the mesh.
    #[error(
        "the momentum balance at the sieve (6.32) needs lambda = {lambda} < 0 (pressure {pressure}, transported {transport})"
    )]
    NegativeShielding {
        /// The λ₀ the balance requires.
        lambda: f64,
        /// P₀ at the mesh.
        pressure: f64,
        /// M̃^T, the momentum carried by the particles leaving.
        transport: f64,
    },
    /// No quasi-steady state: the energy residual at the sieve has no root in the searched
    /// range of the free-surface temperature.
    #[error(
        "no quasi-steady state at m_t = {m_t}: the energy balance at the sieve (6.33) has no root for w_top in [{w_min}, {w_max}] ({evaluated} of {points} scan points evaluated{})",
        span(*r_first, *r_last)
    )]
    NoQuasiSteadyState {
        /// The hold-up.
        m_t: f64,
        /// Lowest w_top searched.
        w_min: f64,
        /// Highest w_top searched.
        w_max: f64,
        /// Scan points.
        points: usize,
        /// Scan points where the residual could be evaluated.
        evaluated: usize,
        /// The residual at the first evaluated point.
        r_first: f64,
        /// The residual at the last evaluated point.
        r_last: f64,
    },
    /// No scan point could be evaluated: the first point's own error.
    #[error(
        "no quasi-steady state at m_t = {m_t}: the column could not be integrated at any of the {points} scan points of w_top in [{w_min}, {w_max}] (solver.w_top_min, solver.w_top_max); at the first: {cause}"
    )]
    NoEvaluablePoint {
        /// The hold-up.
        m_t: f64,
        /// Lowest w_top searched.
        w_min: f64,
        /// Highest w_top searched.
        w_max: f64,
        /// Scan points.
        points: usize,
        /// The first point's error.
        cause: Box<SieveError>,
    },
    /// The residual changes sign, but every root was rejected.
    #[error(
        "no quasi-steady state at m_t = {m_t}: every root of the energy residual was rejected: {}",
        list(rejected)
    )]
    AllRejected {
        /// The hold-up.
        m_t: f64,
        /// Each bracket and why.
        rejected: Vec<solve::shooting::Rejected<SieveError>>,
    },
    /// The first-order problem (§6.4) could not be solved.
    #[error("first-order correction (section 6.4): {reason}: {value:e}")]
    FirstOrder {
        /// Why.
        reason: &'static str,
        /// The value concerned (a height, or the last residual).
        value: f64,
    },
    /// A root was found but a physics check refused it.
    #[error("the state at w_top = {w_top} fails {check}: {value:e} > {tolerance:e}")]
    CheckFailed {
        /// The root.
        w_top: f64,
        /// Which check (`energy balance`, `hydrostatics`).
        check: &'static str,
        /// Its relative residual.
        value: f64,
        /// The allowed residual.
        tolerance: f64,
    },
}

fn list(rejected: &[solve::shooting::Rejected<SieveError>]) -> String {
    rejected
        .iter()
        .map(|((a, b), r)| format!("[{a}, {b}]: {r}"))
        .collect::<Vec<_>>()
        .join("; ")
}

fn span(a: f64, b: f64) -> String {
    if a.is_finite() && b.is_finite() {
        format!("; residual from {a:e} to {b:e} without a sign change")
    } else {
        String::new()
    }
}

impl From<SolveError<SieveError>> for SieveError {
    fn from(e: SolveError<SieveError>) -> Self {
        match e {
            // The model's own error, passed through the solver.
            SolveError::System(inner) => inner,
            other => SieveError::Solve(Box::new(other)),
        }
    }
}

impl From<SolveError<std::convert::Infallible>> for SieveError {
    fn from(e: SolveError<std::convert::Infallible>) -> Self {
        SieveError::Solve(Box::new(e.widen()))
    }
}

impl SieveError {
    /// The dotted scene key the error names, if any.
    #[must_use]
    pub fn key(&self) -> Option<&'static str> {
        match self {
            SieveError::OutOfRange { key, .. } => Some(key),
            SieveError::KeyChoice { keys, .. } => Some(keys),
            SieveError::Vibration(e) => Some(e.key()),
            _ => None,
        }
    }
}
