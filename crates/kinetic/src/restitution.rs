//! The coefficient of restitution between flow particles.

use crate::error::KineticError;

/// The coefficient of restitution e between flow particles, eq. (2.7), validated in (0, 1].
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Restitution(f64);

impl Restitution {
    /// Validate a coefficient of restitution.
    ///
    /// # Domain
    /// 0 < `e` ≤ 1 (e = 1: elastic, no collisional dissipation).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`e`) for NaN, ±∞ or a value outside (0, 1].
    pub fn new(e: f64) -> Result<Self, KineticError> {
        if e.is_finite() && e > 0.0 && e <= 1.0 {
            Ok(Self(e))
        } else {
            Err(KineticError::OutOfRange {
                name: "e",
                value: e,
                range: "(0, 1]",
            })
        }
    }

    /// The value e.
    #[must_use]
    #[inline]
    pub fn get(self) -> f64 {
        self.0
    }

    /// 1 − e, the inelasticity that drives the dissipation (2.7).
    #[must_use]
    #[inline]
    pub fn one_minus(self) -> f64 {
        1.0 - self.0
    }
}
