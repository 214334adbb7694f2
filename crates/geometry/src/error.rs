//! The geometry layer's error type.

/// Invalid geometry or quadrature input, or a quadrature that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A Gauss–Legendre order outside `1 ..= 1024` (or zero subintervals).
    #[error("quadrature order {value} is outside the allowed range 1..=1024")]
    QuadratureOrder {
        /// The rejected order.
        value: usize,
    },
    /// Tolerances must be finite, non-negative and not both zero.
    #[error(
        "quadrature tolerances abs_tol = {abs_tol}, rel_tol = {rel_tol}: each must be finite and ≥ 0, and not both 0"
    )]
    Tolerance {
        /// Absolute tolerance given.
        abs_tol: f64,
        /// Relative tolerance given.
        rel_tol: f64,
    },
    /// The adaptive rule ran out of subintervals.
    #[error(
        "adaptive quadrature did not converge after {intervals} subintervals: value {value}, error estimate {abs_error}"
    )]
    QuadratureNotConverged {
        /// Subintervals used.
        intervals: usize,
        /// Best estimate.
        value: f64,
        /// Its error estimate.
        abs_error: f64,
    },
    /// The integrand returned NaN or an infinity (or the range is not finite).
    #[error("the integrand or the integration range is not finite")]
    NonFiniteIntegrand,
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The parameter's name, as in the dissertation (e.g. `theta`, `R`, `S_t`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, e.g. `(0, π/2]`.
        range: &'static str,
    },
}
