//! Dimensionless sieve rates of a binary mixture, Chapter 7 (§7.1–§7.2), eqs. (7.28)–(7.41)
//! corrected (`docs/errata.md`, Chapter 7): an adapter over [`SieveBoundary`], as
//! [`super::monosized`] is for Chapter 6.
//!
//! # Scaling
//!
//! Species A is the reference, σ_A = 1 (r_A = 1); species B has r = σ_B/σ_A, eq. (7.1) (any
//! r that [`SieveSpecies::new`] accepts; the text takes B the larger, this is not required).
//!
//! * Lengths in σ_A: the spacings S_t, S_τ are Δ_A of (7.44) (Δ_B = Δ_A/r, (7.45)), and
//!   r_ti = r_i/S_t, r_τi = r_i/S_τ.
//! * Equal material densities (ρ_pA = ρ_pB; the text uses r³ as the mass ratio, m_i = r_i³m_A).
//! * Number densities n_i are scaled by the volume of an A particle, so the solid fractions
//!   are ν_A = n_A, ν_B = r³n_B (before (7.2), and (7.5)).
//! * T is scaled by m_A gσ_A (a = √(gσ_A)), so species i's velocity variance is T/m_i = T/r_i³
//!   in units of gσ_A. The vibration enters only through the dimensional second moment
//!   B/(gσ_A) = α²V² ([`Vibration`]), exactly as in [`super::monosized`]: the text's
//!   Ω² = T/α² never appears, and α = 0 is an ordinary value.
//! * Rates are in ρ_pA (gσ_A)^{k/2}: k = 1 for ṁ_i, 2 for momentum, 3 for energy.
//!
//! # Evaluation
//!
//! There is no second implementation of any rate: [`Binary`] holds one [`SieveBoundary`] with
//! the two species (σ = 1, e_Aw) and (σ = r, e_Bw) on the mesh (S_t, S_τ), and evaluates each
//! species present (n_i > 0) at
//! `FlowState { nu: r_i³n_i, temperature: T/r_i³, slip: [0.0; 3], grad_u: None }`
//! (quasi-steady, §7.1: no mean velocity, no gradient) with the common shielding factor λ.
//! The shielding factor is common to both species, λ_A = λ_B, as §7.3 assumes for particles
//! close in size. Only normal (N = Y) components are reported: the tangential momentum vanishes
//! unless B has t–N or τ–N correlations, which the phase of Chapter 7's vibration excludes.
//!
//! In these variables the Chapter 7 forms are the Chapter 5 ones with ρ_i = r_i³n_i and T/m_i =
//! T/r_i³, in the normalisation of the defining integral (5.18): the printed (7.30), (7.32),
//! (7.33), (7.36), (7.37) are 1/π of it, as Chapter 5's are. The ratios R_ti, R_τi of
//! (7.38)–(7.39) are (B_NN − B_pp)/(T/r_i³ + B_pp) with p = t, τ; when they vanish (isotropic
//! or no vibration) every rate is a closed form, otherwise F_i and D_i use the φ-rule.
//!
//! Holes too small to pass make the sieve impenetrable for that species (σ_i ≥ S_t or
//! σ_i ≥ S_τ): it has no transport terms (ṁ_i = M̃_i^T = Ẽ_i^T = 0, as after (7.33) and (7.40))
//! and collides with the fibres over φ ≤ asin(min(S_t, S_τ)/σ_i), (7.32)–(7.33).
//!
//! Signs are the kernel's: ṁ_i > 0 is mass leaving the flow through the sieve (the printed
//! (7.41) carries a minus, against (7.42)), M̃_i^T ≤ 0. The balances, with the signs of the
//! control volume ((7.28) and (7.34) print M^C + M̃^T and + Ẽ^T, and (7.34) drops the
//! (3/2)ṁ_iT/m_i of (5.43)):
//!
//! * P = Σ_i (M_i^C − M̃_i^T), eq. (7.28) corrected;
//! * Q = Σ_i (F_i − D_i − Ẽ_i^T + (3/2) ṁ_i T/r_i³), eq. (7.34) corrected (M^C·v = 0).
//!
//! ```
//! use boundary::sieve::{binary::Binary, DEFAULT_RULE};
//! use boundary::Vibration;
//!
//! // Δ_A = 1.2 in both directions, B 10 % larger (Δ_B = 1.09), e_w = e_ii = 0.95, α = 1.
//! let vib = Vibration::isotropic(1.0)?;
//! let bin = Binary::new(1.2, 1.2, 1.1, [0.95, 0.95], vib, DEFAULT_RULE)?;
//! assert!(bin.can_pass(0)? && bin.can_pass(1)?);
//! let qs = bin.quasi_steady(0.2, 0.15, 0.8, 1.5)?; // n_A, n_B, T, P at the sieve
//! assert!(qs.lambda > 0.0 && qs.mass_flux[0] > 0.0 && qs.mass_flux[1] > 0.0);
//! println!("{}", bin.describe());
//! # Ok::<(), boundary::BoundaryError>(())
//! ```

use super::{LAMBDA_LIMIT, SieveBoundary, SieveSpecies};
use crate::model::{ModelDescription, Term};
use crate::{BoundaryError, FlowState, Vibration};
use geometry::quad::Rule;
use geometry::sieve::SieveMesh;

/// Admissible T/r_i³ of a species present: the range of w² of `Monosized::rates` (a normal
/// positive number within [`FlowState::validate`]'s bound).
const SPECIES_T_MIN: f64 = 1e-300;
/// Upper end of the admissible T/r_i³, [`FlowState::validate`]'s bound.
const SPECIES_T_MAX: f64 = 1e150;

/// A binary mixture (species A: σ_A = 1; species B: σ_B = r) on a vibrating sieve, §7.1–§7.2,
/// over one [`SieveBoundary`].
#[derive(Debug, Clone, PartialEq)]
pub struct Binary {
    sieve: SieveBoundary,
    mesh: SieveMesh,
    r: f64,
}

/// The dimensionless rates of one species, §7.2 (units ρ_pA (gσ_A)^{k/2}); normal (N = Y)
/// components.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BinarySpeciesRates {
    /// ṁ_i, eq. (7.41) corrected ((1 − r_ti)(1 − r_τi); positive out of the flow).
    pub mass_flux: f64,
    /// M̃_i^T, eq. (7.31) (negative: the integral (5.24)).
    pub momentum_transport: f64,
    /// M_i^C = M_it^C + M_iτ^C, eqs. (7.29)–(7.33) corrected.
    pub momentum_collisional: f64,
    /// 𝓕_i = 𝓕_it + 𝓕_iτ, eqs. (7.35)–(7.36).
    pub energy_supply: f64,
    /// 𝓓_i = 𝓓_it + 𝓓_iτ, eqs. (7.35), (7.37).
    pub dissipation: f64,
    /// Ẽ_i^T, eq. (7.40) corrected (the corrected (5.44) at Φ = 0).
    pub energy_transport: f64,
}

/// All rates of the mixture at the sieve, with the balances they imply.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BinaryRates {
    /// Species A (index 0) and B (index 1); zero for a species absent (n_i = 0).
    pub species: [BinarySpeciesRates; 2],
    /// The pressure the momentum balance requires, P = Σ_i (M_i^C − M̃_i^T), eq. (7.28)
    /// corrected.
    pub pressure: f64,
    /// The energy flux the energy balance requires,
    /// Q = Σ_i (𝓕_i − 𝓓_i − Ẽ_i^T + (3/2) ṁ_i T/r_i³), eq. (7.34) corrected.
    pub energy_flux: f64,
}

/// The quasi-steady sieve conditions at the bottom of a column with a given pressure, §7.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinaryQuasiSteady {
    /// λ_A = λ_B from the momentum balance (7.28) corrected.
    pub lambda: f64,
    /// Q from the energy balance (7.34) corrected, at that λ.
    pub energy_flux: f64,
    /// (ṁ_A, ṁ_B), eq. (7.41) corrected.
    pub mass_flux: [f64; 2],
    /// All rates at that λ.
    pub rates: BinaryRates,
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

impl Binary {
    /// S_t, S_τ in σ_A units (Δ_A of (7.44); each finite and > 0, as [`SieveMesh::new`]
    /// accepts), r = σ_B/σ_A ∈ [1e-6, 1e6], e_w = [e_Aw, e_Bw] ∈ (0, 1] (the text takes
    /// e_iw = e_ii, §7.3: the caller's choice), the vibration B/(gσ_A) (tr B ≤ 1e150) and the
    /// rule of the φ-integrals ([`super::DEFAULT_RULE`]; `Rule::Adaptive` for verification;
    /// `Rule::Periodic` is rejected, as by [`SieveBoundary::new`]).
    pub fn new(
        s_t: f64,
        s_tau: f64,
        r: f64,
        e_w: [f64; 2],
        vibration: Vibration,
        rule: Rule,
    ) -> Result<Self, BoundaryError> {
        let lim = super::SIGMA_LIMIT;
        range("r", r, (1.0 / lim..=lim).contains(&r), "[1e-6, 1e6]")?;
        range("e_Aw", e_w[0], e_w[0] > 0.0 && e_w[0] <= 1.0, "(0, 1]")?;
        range("e_Bw", e_w[1], e_w[1] > 0.0 && e_w[1] <= 1.0, "(0, 1]")?;
        let mesh = SieveMesh::new(s_t, s_tau)?;
        let species = [SieveSpecies::new(1.0, e_w[0])?, SieveSpecies::new(r, e_w[1])?];
        let sieve = SieveBoundary::new(mesh, &species, vibration, rule)?;
        Ok(Self { sieve, mesh, r })
    }

    /// r = σ_B/σ_A, eq. (7.1).
    pub fn size_ratio(&self) -> f64 {
        self.r
    }

    /// Whether species i (0 = A, 1 = B) passes the mesh (σ_i < S_t and σ_i < S_τ, §7.2).
    pub fn can_pass(&self, species: usize) -> Result<bool, BoundaryError> {
        self.sieve
            .species()
            .get(species)
            .map(|s| s.can_pass())
            .ok_or(BoundaryError::OutOfRange {
                name: "species",
                value: species as f64,
                range: "0 (A) or 1 (B)",
            })
    }

    /// All rates of §7.2 at number densities n_A, n_B ≥ 0 (finite, with the mixture solid
    /// fraction ν = n_A + r³n_B of (7.5) in (0, 1), so at least one species is present),
    /// T > 0 with T/r_i³ ∈ [1e-300, 1e150] for each species present (the range of
    /// [`FlowState::temperature`]), and the common shielding factor λ ∈ [0, 1e6]: eqs. (7.29)–(7.41)
    /// corrected, each evaluated by [`SieveBoundary::evaluate`], and the balances (7.28), (7.34)
    /// corrected. A species with n_i = 0 contributes nothing (it is not evaluated).
    pub fn rates(
        &self,
        n_a: f64,
        n_b: f64,
        temperature: f64,
        lambda: f64,
    ) -> Result<BinaryRates, BoundaryError> {
        let n = [
            range("n_A", n_a, n_a >= 0.0, "[0, 1) with n_A + r^3 n_B < 1")?,
            range("n_B", n_b, n_b >= 0.0, "[0, 1/r^3) with n_A + r^3 n_B < 1")?,
        ];
        let r3 = [1.0, self.r * self.r * self.r];
        let nu = [n[0], r3[1] * n[1]];
        let total = nu[0] + nu[1];
        range("nu = n_A + r^3 n_B", total, total > 0.0 && total < 1.0, "(0, 1)")?;
        range("T", temperature, temperature > 0.0, "(0, inf)")?;
        range(
            "lambda",
            lambda,
            (0.0..=LAMBDA_LIMIT).contains(&lambda),
            "[0, 1e6]",
        )?;
        let mut out = BinaryRates::default();
        for i in 0..2 {
            if n[i] == 0.0 {
                continue;
            }
            let t_i = temperature / r3[i];
            if !(SPECIES_T_MIN..=SPECIES_T_MAX).contains(&t_i) {
                return Err(BoundaryError::OutOfRange {
                    name: "T",
                    value: temperature,
                    range: "T/r_i^3 in [1e-300, 1e150] for each species present",
                });
            }
            let flow = FlowState {
                nu: nu[i],
                temperature: t_i,
                slip: [0.0; 3],
                grad_u: None,
            };
            let s = self.sieve.evaluate(i, &flow, lambda)?;
            out.species[i] = BinarySpeciesRates {
                mass_flux: s.mass_flux,
                momentum_transport: s.momentum_transport[1],
                momentum_collisional: s.momentum_collisional[1],
                energy_supply: s.energy_supply,
                dissipation: s.dissipation,
                energy_transport: s.energy_transport,
            };
            // (7.28), (7.34) corrected: what leaves through the holes removes momentum and
            // energy; species i's own variance T/m_i enters the enthalpy-like (3/2)ṁ_i term.
            out.pressure += s.momentum_collisional[1] - s.momentum_transport[1];
            out.energy_flux += s.energy_supply - s.dissipation - s.energy_transport + 1.5 * s.mass_flux * t_i;
        }
        if !(out.pressure.is_finite() && out.energy_flux.is_finite()) {
            return Err(BoundaryError::NotRepresentable {
                quantity: "binary sieve rate",
            });
        }
        Ok(out)
    }

    /// The quasi-steady sieve conditions at the bottom of a column with pressure P ≥ 0
    /// (finite) there, at n_A, n_B, T as for [`Binary::rates`], §7.3: the common λ eliminated
    /// by the momentum balance (7.28) corrected, P = Σ_i (M_i^C(λ) − M̃_i^T) with M_i^C linear
    /// in λ (no slip) and M̃_i^T independent of it, so λ = (P + Σ_i M̃_i^T)/Σ_i M_i^C(1); then
    /// the energy flux the energy balance (7.34) corrected requires,
    /// Q = Σ_i (𝓕_i − 𝓓_i − Ẽ_i^T + (3/2) ṁ_i T/r_i³), and the mass fluxes ṁ_i, (7.41)
    /// corrected, all at that λ.
    ///
    /// Errors: [`BoundaryError::NegativeShielding`] when P is less than the momentum carried out
    /// through the holes (λ < 0) or λ is not finite; `OutOfRange` when λ > 1e6.
    pub fn quasi_steady(
        &self,
        n_a: f64,
        n_b: f64,
        temperature: f64,
        pressure: f64,
    ) -> Result<BinaryQuasiSteady, BoundaryError> {
        range("P", pressure, pressure >= 0.0, "[0, inf)")?;
        let unit = self.rates(n_a, n_b, temperature, 1.0)?;
        let (mut collisional, mut transport) = (0.0, 0.0);
        for s in &unit.species {
            collisional += s.momentum_collisional;
            transport += s.momentum_transport;
        }
        let lambda = (pressure + transport) / collisional;
        if !(lambda.is_finite() && lambda >= 0.0) {
            return Err(BoundaryError::NegativeShielding {
                lambda,
                pressure,
                transport,
            });
        }
        range(
            "lambda (from P by eq. (7.28))",
            lambda,
            lambda <= LAMBDA_LIMIT,
            "[0, 1e6]",
        )?;
        let rates = self.rates(n_a, n_b, temperature, lambda)?;
        Ok(BinaryQuasiSteady {
            lambda,
            energy_flux: rates.energy_flux,
            mass_flux: [rates.species[0].mass_flux, rates.species[1].mass_flux],
            rates,
        })
    }

    /// What this boundary evaluates: the kernel's terms (closed forms when R = 0, the φ-rule
    /// otherwise), which species pass, the common λ and the balances.
    pub fn describe(&self) -> ModelDescription {
        let mut d = self.sieve.describe(false);
        let pass = |i: usize| {
            if self.sieve.species()[i].can_pass() {
                "passes"
            } else {
                "cannot pass (the sieve is impenetrable for it)"
            }
        };
        d.boundary = format!(
            "binary sieve (Chapter 7), S_t = {}, S_tau = {} (sigma_A units), r = sigma_B/sigma_A = {}: \
             species A {}, species B {}; common shielding factor lambda_A = lambda_B (section 7.3); \
             eqs. (7.29)-(7.41) are the Chapter 5 terms below at nu_i = r_i^3 n_i, T/m_i = T/r_i^3",
            self.mesh.s_t(),
            self.mesh.s_tau(),
            self.r,
            pass(0),
            pass(1)
        );
        d.terms.push(Term {
            name: "pressure P = sum_i (M_i^C - M~_i^T)",
            equation: "eq. (7.28) corr.",
            method: "sum over the species present".into(),
        });
        d.terms.push(Term {
            name: "energy flux Q",
            equation: "eq. (7.34) corr.",
            method: "sum_i (F_i - D_i - E~_i^T + 3/2 m_i T/r_i^3) over the species present".into(),
        });
        d.omitted.push((
            "slip terms (mean velocities)",
            "quasi-steady (section 7.1): no mean velocity at the sieve",
        ));
        d.omitted.push((
            "tangential momentum components",
            "normal components only (no tangential motion in Chapter 7)",
        ));
        d
    }
}
