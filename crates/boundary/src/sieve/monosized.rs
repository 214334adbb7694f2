//! Monosized dimensionless sieve rates of Chapter 6, eqs. (6.11)–(6.22) and (6.32)–(6.34),
//! corrected (see `docs/parts/sieve.md`): a dimensionless adapter over [`SieveBoundary`].
//!
//! Scaling: lengths in σ, velocities in √(gσ), rates in ρ_p (gσ)^{n/2}; w² = T/(gσ); the
//! vibration enters only through the dimensional B/(gσ) = α²V² ([`Vibration::b`]), so α = 0
//! is allowed and nothing divides by Ω = w/α. Y is the N direction, u = u_2 and the slip is
//! v_N = −u (the sieve has no mean motion). The species passes (0 < r_t, r_τ < 1), so
//! φ_max = π/2 and the moments of (1 − r sin φ) are the constants printed in Chapter 6.
//!
//! There is no second implementation of the rates: [`Monosized`] holds a [`SieveBoundary`] for
//! one species with σ = 1, m = 1 on the mesh S_t = 1/r_t, S_τ = 1/r_τ and evaluates it on the
//! [`FlowState`] (ν, T = w², slip (0, −u, 0), ∂u_N/∂x_N = ∂u/∂Y). The Chapter 6 forms are
//! therefore the Chapter 5 ones, in the normalisation of the defining integral (5.18): the
//! printed (6.16), (6.20), (6.21) are 1/(2π) of this, while (6.32) uses 1/π.
//!
//! The first-order corrections of §6.4 and Appendix 2, the linearisation of [`Monosized::rates`]
//! about the zeroth-order state, are [`Monosized::first_order`] ([`super::first_order`]).
//!
//! ```
//! use boundary::sieve::{monosized::Monosized, DEFAULT_RULE};
//! use boundary::Vibration;
//!
//! // r_t = 0.6, r_τ = 0.8, e_w = 0.85, vertical vibration B/(gσ) = diag(0, 2, 0).
//! let vib = Vibration::from_matrix([[0.0; 3], [0.0, 2.0, 0.0], [0.0; 3]])?;
//! let mono = Monosized::new(0.6, 0.8, 0.85, vib, DEFAULT_RULE)?;
//! let r = mono.rates(0.35, 0.9, 0.02, -0.01, 1.0)?;
//! assert!(r.mass_flux > 0.0 && r.pressure > 0.0);
//! # Ok::<(), boundary::BoundaryError>(())
//! ```

use super::{SieveBoundary, SieveSpecies};
use crate::{BoundaryError, FlowState, Vibration};
use geometry::quad::Rule;
use geometry::sieve::SieveMesh;

/// A monosized assembly on a sieve it passes through, §6.2: one species (σ = 1, m = 1) on a
/// [`SieveBoundary`].
#[derive(Debug, Clone, PartialEq)]
pub struct Monosized {
    sieve: SieveBoundary,
}

/// The dimensionless rates of §6.2 (units ρ_p (gσ)^{n/2}); normal (N = Y) components.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MonosizedRates {
    /// ṁ, eq. (6.11) corrected ((1 − r_t)(1 − r_τ)).
    pub mass_flux: f64,
    /// M̃^T, eq. (6.14) corrected (w² for Ω; the integral (5.24), negative).
    pub momentum_transport: f64,
    /// M^C = M_t^C + M_τ^C, eq. (6.15).
    pub momentum_collisional: f64,
    /// (M_t^C, M_τ^C), eq. (6.16) corrected.
    pub momentum_by_fibre: [f64; 2],
    /// 𝓕 = 𝓕_t + 𝓕_τ, eq. (6.19).
    pub energy_supply: f64,
    /// (𝓕_t, 𝓕_τ), eq. (6.20) corrected (prefactor, slip and gradient terms).
    pub energy_supply_by_fibre: [f64; 2],
    /// 𝓓 = 𝓓_t + 𝓓_τ, eq. (6.19).
    pub dissipation: f64,
    /// (𝓓_t, 𝓓_τ), eq. (6.21) corrected.
    pub dissipation_by_fibre: [f64; 2],
    /// Ẽ^T, eq. (6.22) corrected.
    pub energy_transport: f64,
    /// The pressure the momentum balance requires, P = M^C − M̃^T, eq. (6.13) corrected.
    pub pressure: f64,
    /// The energy flux the energy balance requires,
    /// Q = −M^C u + 𝓕 − 𝓓 − Ẽ^T + (3/2) ṁ w², eq. (6.18) corrected.
    pub energy_flux: f64,
}

/// Quasi-steady boundary values at Φ = 0 (u = 0, no gradient), §6.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiSteady {
    /// P₀, eq. (6.32) corrected.
    pub pressure: f64,
    /// Q₀ = 𝓕₀ − 𝓓₀ − Ẽ₀^T + (3/2) ṁ₁ w₀², eq. (6.33) corrected.
    pub energy_flux: f64,
    /// ṁ₁, eq. (6.34) corrected.
    pub mass_flux: f64,
}

fn range(name: &'static str, v: f64, ok: bool, r: &'static str) -> Result<f64, BoundaryError> {
    if ok && v.is_finite() {
        Ok(v)
    } else {
        Err(BoundaryError::OutOfRange {
            name,
            value: v,
            range: r,
        })
    }
}

impl Monosized {
    /// r_t = σ/S_t, r_τ = σ/S_τ ∈ (0, 1) (the species passes), e_w ∈ (0, 1], the vibration
    /// B/(gσ) (tr B ≤ 1e150) and the rule of the φ-integrals with (1 + R cos²φ)^{1/2}
    /// ([`super::DEFAULT_RULE`]; `Rule::Adaptive` for verification; `Rule::Periodic` is
    /// rejected, as by [`SieveBoundary::new`]).
    pub fn new(
        r_t: f64,
        r_tau: f64,
        e_w: f64,
        vibration: Vibration,
        rule: Rule,
    ) -> Result<Self, BoundaryError> {
        range("r_t", r_t, r_t > 0.0 && r_t < 1.0, "(0, 1)")?;
        range("r_tau", r_tau, r_tau > 0.0 && r_tau < 1.0, "(0, 1)")?;
        range("e_w", e_w, e_w > 0.0 && e_w <= 1.0, "(0, 1]")?;
        // Lengths in σ: S = σ/r; 1/r is finite for every r ∈ (0, 1) except subnormals, where
        // the mesh rejects the infinite spacing with a typed error.
        let mesh = SieveMesh::new(1.0 / r_t, 1.0 / r_tau)?;
        let sieve = SieveBoundary::new(mesh, &[SieveSpecies::new(1.0, e_w)?], vibration, rule)?;
        Ok(Self { sieve })
    }

    /// All rates of §6.2 for solid fraction ν ∈ [0, 1), w ∈ [1e-150, 1e75], normal velocity u and
    /// ∂u/∂Y (|·| ≤ 1e150) and shielding factor λ ∈ [0, 1e6]: eqs. (6.11), (6.13)–(6.16),
    /// (6.18)–(6.22) corrected, evaluated by [`SieveBoundary::evaluate`]. At u = 0, ∂u/∂Y = 0
    /// these are the quasi-steady values (6.32)–(6.34) ([`Monosized::quasi_steady`]).
    pub fn rates(
        &self,
        nu: f64,
        w: f64,
        u: f64,
        dudy: f64,
        lambda: f64,
    ) -> Result<MonosizedRates, BoundaryError> {
        // ν and λ are checked by `evaluate`; w, u, ∂u/∂Y here, under the names of Chapter 6.
        // w ≥ 1e-150 keeps T = w² a normal positive number (FlowState: T ∈ (0, 1e150]).
        range("w", w, (1e-150..=1e75).contains(&w), "[1e-150, 1e75]")?;
        range("u", u, u.abs() <= 1e150, "[-1e150, 1e150]")?;
        range("du/dY", dudy, dudy.abs() <= 1e150, "[-1e150, 1e150]")?;
        let w2 = w * w;
        let mut grad = [[0.0; 3]; 3];
        grad[1][1] = dudy;
        let flow = FlowState {
            nu,
            temperature: w2,
            slip: [0.0, -u, 0.0],
            grad_u: (dudy != 0.0).then_some(grad),
        };
        let r = self.sieve.evaluate(0, &flow, lambda)?;
        let mut out = MonosizedRates {
            mass_flux: r.mass_flux,
            momentum_transport: r.momentum_transport[1],
            momentum_collisional: r.momentum_collisional[1],
            momentum_by_fibre: [r.momentum_by_fibre[0][1], r.momentum_by_fibre[1][1]],
            energy_supply: r.energy_supply,
            energy_supply_by_fibre: r.energy_supply_by_fibre,
            dissipation: r.dissipation,
            dissipation_by_fibre: r.dissipation_by_fibre,
            energy_transport: r.energy_transport,
            ..Default::default()
        };
        // (6.13), (6.18) corrected: what leaves through the holes removes momentum and energy.
        out.pressure = out.momentum_collisional - out.momentum_transport;
        out.energy_flux =
            -out.momentum_collisional * u + out.energy_supply - out.dissipation - out.energy_transport
                + 1.5 * out.mass_flux * w2;
        if !(out.pressure.is_finite() && out.energy_flux.is_finite()) {
            return Err(BoundaryError::NotRepresentable {
                quantity: "monosized sieve rate",
            });
        }
        Ok(out)
    }

    /// The boundary this adapter evaluates (for the first-order rates of `first_order`).
    pub(super) fn sieve(&self) -> &SieveBoundary {
        &self.sieve
    }

    /// Quasi-steady boundary values at Φ = 0 (u = 0, no gradient), eqs. (6.32)–(6.34)
    /// corrected, at ν₀, w₀, λ₀: the rates of [`Monosized::rates`] there.
    pub fn quasi_steady(&self, nu0: f64, w0: f64, lambda0: f64) -> Result<QuasiSteady, BoundaryError> {
        let r = self.rates(nu0, w0, 0.0, 0.0, lambda0)?;
        Ok(QuasiSteady {
            pressure: r.pressure,
            energy_flux: r.energy_flux,
            mass_flux: r.mass_flux,
        })
    }
}
