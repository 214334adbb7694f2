//! The boundary layer's error type.

use geometry::GeometryError;

/// Invalid boundary input, or a reference integral that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BoundaryError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// Parameter name as in the dissertation.
        name: &'static str,
        /// Rejected value.
        value: f64,
        /// Allowed range.
        range: &'static str,
    },
    /// The energy fractions must sum to 3, eq. (3.41).
    #[error("V_t^2 + V_n^2 + V_tau^2 = {sum}, but eq. (3.41) requires 3")]
    FractionSum {
        /// The sum given.
        sum: f64,
    },
    /// B must be symmetric.
    #[error("B is not symmetric: B{i}{j} != B{j}{i}")]
    NotSymmetric {
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
    },
    /// B must be positive semidefinite (a second moment).
    #[error("B is not positive semidefinite (smallest principal minor {min_minor}); a second moment must be")]
    NotPositiveSemidefinite {
        /// Smallest principal minor found.
        min_minor: f64,
    },
    /// Valid but extreme inputs whose result does not fit in an `f64`: reported, never returned.
    #[error("{quantity} is not representable as a finite f64 for these (valid but extreme) inputs")]
    NotRepresentable {
        /// The quantity that overflowed.
        quantity: &'static str,
    },
    /// The momentum balance at a sieve, eq. (7.28) corrected, has no admissible common
    /// shielding factor: λ = (P + Σ_i M̃_i^T)/Σ_i M_i^C(λ = 1) is negative (the pressure is
    /// less than the momentum carried out through the holes) or not finite (no collisional
    /// momentum to scale).
    #[error(
        "the momentum balance at the sieve (7.28) needs lambda = {lambda}, not a finite number >= 0 (pressure P = {pressure}, momentum transported through the holes sum M~_i^T = {transport})"
    )]
    NegativeShielding {
        /// The λ the balance requires.
        lambda: f64,
        /// The pressure P at the sieve.
        pressure: f64,
        /// Σ_i M̃_i^T (≤ 0), the momentum carried by the particles leaving.
        transport: f64,
    },
    /// A closure (kinetic-layer) error, e.g. A(ν) diverging at ν = 0.
    #[error(transparent)]
    Kinetic(#[from] kinetic::KineticError),
    /// A geometry or quadrature error.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}
