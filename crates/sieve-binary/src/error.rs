//! Typed errors of the Chapter 7 binary-mixture model.

use boundary::BoundaryError;
use boundary::spec::SpecError;
use kinetic::KineticError;
use solve::SolveError;

/// Why a binary scene or a quasi-steady state failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BinaryError {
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
    /// Keys that exclude each other, contradict each other, or a key that needs another.
    #[error("{keys}: {reason}")]
    KeyChoice {
        /// The keys.
        keys: &'static str,
        /// Why.
        reason: String,
    },
    /// The vibration of the scene.
    #[error(transparent)]
    Vibration(#[from] SpecError),
    /// The closure failed (e.g. a state past ν = 1, where the contact values diverge).
    #[error("closure: {0}")]
    Kinetic(#[from] KineticError),
    /// The sieve rates failed.
    #[error("sieve rates: {0}")]
    Boundary(#[from] BoundaryError),
    /// The integration or root finding failed.
    #[error("solver: {0}")]
    Solve(Box<SolveError<BinaryError>>),
    /// A shot from the free-surface values (w_top, ν_B/ν_A there) did not hold the hold-ups.
    #[error(
        "the column from w_top = {w_top}, nu_B/nu_A = {ratio} at the free surface {reason} at depth {depth} holding {mass} of m_tA + m_tB = {target}"
    )]
    ShotEnded {
        /// The free-surface temperature of the shot.
        w_top: f64,
        /// ν_B/ν_A at the free surface.
        ratio: f64,
        /// How it ended (`packed`, `diluted`, `reached the depth limit`).
        reason: &'static str,
        /// Depth reached.
        depth: f64,
        /// Hold-up reached.
        mass: f64,
        /// The hold-up to be reached.
        target: f64,
    },
    /// The momentum balance at the sieve (7.28) needs a negative shielding factor.
    #[error("the momentum balance at the sieve (7.28) needs lambda = {lambda} < 0 (pressure {pressure})")]
    NegativeShielding {
        /// The λ the balance requires.
        lambda: f64,
        /// P at the mesh.
        pressure: f64,
    },
    /// No quasi-steady state was found in the searched free-surface range.
    #[error("no quasi-steady state at m_tA = {m_ta}, m_tB = {m_tb}: {reason}")]
    NoQuasiSteadyState {
        /// The hold-up of A.
        m_ta: f64,
        /// The hold-up of B.
        m_tb: f64,
        /// Why, with the range searched and the residuals seen.
        reason: String,
    },
    /// The two-unknown shooting stopped without meeting both conditions.
    #[error(
        "the shooting did not converge at m_tA = {m_ta}, m_tB = {m_tb} after {iterations} iterations: residuals (energy {r_energy:e}, hold-up of A {r_holdup:e})"
    )]
    NotConverged {
        /// The hold-up of A.
        m_ta: f64,
        /// The hold-up of B.
        m_tb: f64,
        /// Iterations made.
        iterations: usize,
        /// The energy residual at the sieve (7.34) at the last iterate.
        r_energy: f64,
        /// The relative hold-up residual of species A at the last iterate.
        r_holdup: f64,
    },
    /// A root was found but a physics check refused it.
    #[error("the state fails {check}: {value:e} > {tolerance:e}")]
    CheckFailed {
        /// Which check (`hydrostatics`, `hold-up of A`, `hold-up of B`).
        check: &'static str,
        /// Its relative residual.
        value: f64,
        /// The allowed residual.
        tolerance: f64,
    },
}

impl From<SolveError<BinaryError>> for BinaryError {
    fn from(e: SolveError<BinaryError>) -> Self {
        match e {
            // The model's own error, passed through the solver.
            SolveError::System(inner) => inner,
            other => BinaryError::Solve(Box::new(other)),
        }
    }
}

impl From<SolveError<std::convert::Infallible>> for BinaryError {
    fn from(e: SolveError<std::convert::Infallible>) -> Self {
        BinaryError::Solve(Box::new(e.widen()))
    }
}

impl BinaryError {
    /// The dotted scene key the error names, if any.
    #[must_use]
    pub fn key(&self) -> Option<&'static str> {
        match self {
            BinaryError::OutOfRange { key, .. } => Some(key),
            BinaryError::KeyChoice { keys, .. } => Some(keys),
            BinaryError::Vibration(e) => Some(e.key()),
            _ => None,
        }
    }
}
