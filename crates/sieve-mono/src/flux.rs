//! The mass-flux law through the sieve: a replaceable part.
//!
//! The dissertation's law is effusion, (5.20)/(6.34): the particles that cross the open area
//! of the mesh with a downward velocity, at the quasi-steady state's ν₀, w₀ (`Effusion`, the
//! default; the figures' flow rates are its). A discrete-element simulation of the Fig 6.4
//! case passes several to tens of times more mass (the fibres funnel resting particles into
//! the holes and the bed's weight pushes them through), which effusion does not count; a
//! second law is added by implementing [`FluxLaw`] and installing it with
//! [`crate::Model::with_flux_law`], without touching the rest. The sieve's balances of
//! momentum and energy keep their transport terms (M̃^T, Ẽ^T, (3/2)ṁw²) from effusion.

use crate::model::BaseState;

/// A law for the mass flux ṁ through the sieve, from the quasi-steady state at the mesh.
pub trait FluxLaw: std::fmt::Debug + Send + Sync {
    /// A short name, recorded in every result.
    fn name(&self) -> &'static str;

    /// ṁ in ρ_p σ √(gσ) per unit area, ≥ 0, at the state `base` holding `m_t`.
    fn mass_flux(&self, base: &BaseState, m_t: f64) -> f64;
}

/// Effusion, eq. (6.34) corrected ((1 − r_t)(1 − r_τ)): the rate the sieve's rates carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Effusion;

impl FluxLaw for Effusion {
    fn name(&self) -> &'static str {
        "effusion (5.20)/(6.34)"
    }

    fn mass_flux(&self, base: &BaseState, _m_t: f64) -> f64 {
        base.rates.mass_flux
    }
}
