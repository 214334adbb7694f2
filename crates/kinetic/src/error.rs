//! The kinetic layer's error type.

/// Invalid closure input, a coefficient that diverges where it was asked for, or a result that
/// does not fit in an `f64`.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KineticError {
    /// A parameter outside its allowed range (NaN and ±∞ are always outside).
    #[error("{name} = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The parameter's name, as in the dissertation (`nu`, `nu_m`, `e`, `w`, …).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, e.g. `[0, nu_m)`.
        range: &'static str,
    },
    /// A coefficient that grows like a power of 1/G and is not representable at this ν
    /// (it is infinite at ν = 0, and overflows `f64` for ν below about 1e-100).
    /// The finite products (`G𝔽`, `G²E`, `G²𝓜`, `G·A`) and the dimensionless relations stay
    /// finite on the whole domain.
    #[error(
        "{quantity} diverges as nu -> 0 and is not representable at nu = {nu}; use the finite product {finite}"
    )]
    Divergent {
        /// The coefficient asked for (`F`, `E`, `M`, `A`).
        quantity: &'static str,
        /// The solid fraction.
        nu: f64,
        /// The finite product that should be used instead.
        finite: &'static str,
    },
    /// Valid, finite inputs whose result exceeds the `f64` range.
    #[error("{quantity} overflows f64 for these (valid) inputs")]
    Overflow {
        /// The quantity that overflowed (`P`, `S`, `q`, …).
        quantity: &'static str,
    },
}

/// `Ok(value)` if `value` is finite, else [`KineticError::Overflow`].
#[inline]
pub(crate) fn finite(quantity: &'static str, value: f64) -> Result<f64, KineticError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(KineticError::Overflow { quantity })
    }
}

/// Accept a finite value in `[lo, hi]` (closed), else [`KineticError::OutOfRange`].
#[inline]
pub(crate) fn check_closed(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> Result<f64, KineticError> {
    if value.is_finite() && value >= lo && value <= hi {
        // −0.0 is normalised to +0.0 so that downstream signs are clean.
        Ok(value + 0.0)
    } else {
        Err(KineticError::OutOfRange { name, value, range })
    }
}

/// Accept any finite value, else [`KineticError::OutOfRange`] with range `(-inf, inf)`.
#[inline]
pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<f64, KineticError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(KineticError::OutOfRange {
            name,
            value,
            range: "(-inf, inf), finite",
        })
    }
}

/// Accept a finite value > 0, else [`KineticError::OutOfRange`].
#[inline]
pub(crate) fn check_positive(
    name: &'static str,
    value: f64,
    range: &'static str,
) -> Result<f64, KineticError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(KineticError::OutOfRange { name, value, range })
    }
}
