//! First-order corrections to the monosized sieve rates at Y = 0, §6.4 and Appendix 2:
//! M₁^C, M̃₁^T, 𝓕₁, 𝓓₁, Ẽ₁^T of eqs. (A2.7)–(A2.13), corrected (`docs/errata.md`,
//! `docs/parts/sieve.md`, "First-order rates (Appendix 2)").
//!
//! # Definition
//!
//! A first-order rate is the linearisation of the full rate ([`Monosized::rates`], the rates
//! verified against the defining integrals of Chapter 5) about the zeroth-order state
//! (ν₀, w₀, u = 0, ∂u/∂Y = 0, λ₀), in the direction of the first-order perturbation
//! (ν₁, 𝒯₁, u₁, u₁′, λ₁) of (6.38), (6.39), (A2.6):
//!
//! `X₁ = d/dε X(ν₀ + εν₁, w(ε), εu₁, εu₁′, λ₀ + ελ₁)|_{ε=0}` with `w(ε)² = 𝒯₀ + ε𝒯₁`.
//!
//! This is what "collecting first-order terms" in Appendix 2 means, stated so that it can be
//! checked: the tests compare every closed form below with a Richardson-extrapolated
//! directional derivative of [`Monosized::rates`] and of the brute-force defining integrals
//! (`reference::sieve`). The ordering of §6.3 (the open area (1 − r_t)(1 − r_τ) and ṁ counted as
//! small) is not applied: products such as M̃₀^T u₁ are kept, because they are of first order in
//! the perturbation (see the (6.57)–(6.58) rows of the errata).
//!
//! # Formulas (defining normalisation, σ = 1, h = ½, T₀ = w₀², B = α²V²)
//!
//! Per fibre family (t-fibres: p = τ, weight r_t, prefactor r_τ; τ-fibres swapped), with the
//! moments m_{qr} and integrals J_{qr} of the parent module at T₀, K₀ = (1 + e_w)ν₀λ₀,
//! K₁ = (1 + e_w)(ν₁λ₀ + ν₀λ₁), and the new integrals `I_{qr} = ∫_0^{π/2} w c^q s^r / σ_s dφ`:
//!
//! * M₁ (A2.8) = K₁·½(T₀m₁₀ + B_NN m₃₀ + B_pp m₁₂)
//!   + K₀[½𝒯₁m₁₀ − √(2/π)(u₁J₂₀ + ½u₁′(J₃₀ − J₂₀))]
//! * 𝓕₁ (A2.11) = K₁√(2/π)(B_NN J₂₀ + B_pp J₀₂) + K₀[½√(2/π)(B_NN I₂₀ + B_pp I₀₂)𝒯₁
//!   − u₁(B_NN m₃₀ + B_pp m₁₂) − ½u₁′(B_NN(m₄₀ − m₃₀) + B_pp(m₂₂ − m₁₂))]
//! * 𝓓₁ (A2.12) = ½(1 − e_w²)(ν₁λ₀ + ν₀λ₁)√(2/π)∫wσ_s³ + ½(1 − e_w²)ν₀λ₀[(3/2)√(2/π)J₀₀𝒯₁
//!   − (3/2)(u₁(T₀m₁₀ + B_NN m₃₀ + B_pp m₁₂) + ½u₁′(T₀(m₂₀ − m₁₀) + B_NN(m₄₀ − m₃₀) + B_pp(m₂₂ − m₁₂)))]
//!
//! (the T₀-derivative of σ_s(σ_s² − T) is (σ_s² − T)/(2σ_s) = (B_NN c² + B_pp s²)/(2σ_s): the
//! first of the three 𝒯₁ integrals of the printed (A2.11) vanishes identically, since
//! (𝒯₀ + B_pp) dR/d𝒯₀ = −R). With the open area f = (1 − r_t)(1 − r_τ), s₀² = T₀ + B_NN,
//! q = T₀/s₀² and Φ₁ = −u₁/(√2 s₀) ((6.12) at first order):
//!
//! * δṁ = f[(ν₁s₀ + ν₀𝒯₁/(2s₀))/√(2π) − ν₀u₁/2], the linearisation of (6.11) (written δṁ
//!   because the text's ṁ₁ is the flow rate (6.34) at the zeroth-order state, here ṁ₀);
//! * M̃₁^T (A2.9) = −(f/2)[ν₀𝒯₁ + ν₁T₀ + 2ν₀T₀Φ₁/√π] (correct as printed);
//! * Ẽ₁^T (A2.13) = f/(2√(2π))[ν₁T₀s₀(3 + q) + ν₀𝒯₁s₀(3 + 7q/2 − q²/2)] − (3/4)fν₀T₀u₁;
//! * P₁ = M₁^C − M̃₁^T, eq. (6.57) corrected;
//! * Q₁ = −M₀^C u₁ + 𝓕₁ − 𝓓₁ − Ẽ₁^T + (3/2)(δṁ T₀ + ṁ₀𝒯₁), eq. (6.58) corrected.
//!
//! ```
//! use boundary::sieve::{DEFAULT_RULE, monosized::Monosized};
//! use boundary::sieve::first_order::{Perturbation, ZerothOrder};
//! use boundary::Vibration;
//!
//! let vib = Vibration::from_matrix([[0.0; 3], [0.0, 2.0, 0.0], [0.0; 3]])?;
//! let mono = Monosized::new(0.6, 0.8, 0.85, vib, DEFAULT_RULE)?;
//! let zeroth = ZerothOrder { nu: 0.35, w: 0.9, lambda: 1.2 };
//! let pert = Perturbation { nu: 0.01, temperature: -0.02, lambda: 0.05, u: -0.01, dudy: 0.003 };
//! let first = mono.first_order(&zeroth, &pert)?;
//! // P₁ = M₁^C − M̃₁^T, eq. (6.57) corrected.
//! assert_eq!(first.pressure, first.momentum_collisional - first.momentum_transport);
//! # Ok::<(), boundary::BoundaryError>(())
//! ```
//!
//! [`Monosized::rates`]: super::monosized::Monosized::rates

use super::monosized::{Monosized, MonosizedRates};
use super::{FamilyData, INV_SQRT_2PI, PhiRule, SQRT_2_OVER_PI, geometry_err};
use crate::BoundaryError;
use std::f64::consts::{PI, SQRT_2};

/// The zeroth-order (quasi-steady) state at the sieve, §6.3: ν₀, w₀ = √𝒯₀ and λ₀ of (6.32).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZerothOrder {
    /// ν₀(0) ∈ [0, 1).
    pub nu: f64,
    /// w₀(0) = √𝒯₀ ∈ [1e-150, 1e75].
    pub w: f64,
    /// λ₀ ∈ [0, 1e6], the shielding factor determined by (6.32).
    pub lambda: f64,
}

/// The first-order perturbation at the sieve, eqs. (6.38), (6.39), (A2.6): any finite values
/// with |·| ≤ 1e150 (the correction is linear in them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// ν₁(0).
    pub nu: f64,
    /// 𝒯₁(0), the correction to the temperature 𝒯 = w² (not to w).
    pub temperature: f64,
    /// λ₁, the correction to the shielding factor, fixed by (6.57).
    pub lambda: f64,
    /// u₁(0), the lowest-order mean velocity (6.37) (positive away from the sieve).
    pub u: f64,
    /// u₁′(0) = ∂u₁/∂Y.
    pub dudy: f64,
}

/// The first-order corrections of every rate of [`MonosizedRates`] (each the linearisation
/// defined in the module documentation), and the zeroth-order rates they correct.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderRates {
    /// δṁ, the linearisation of (6.11): the corrected flow rate is ṁ₀ + δṁ, with ṁ₀ =
    /// `zeroth.mass_flux` (the text's ṁ₁ of (6.34)).
    pub mass_flux: f64,
    /// M̃₁^T, eq. (A2.9).
    pub momentum_transport: f64,
    /// M₁^C = M₁t^C + M₁τ^C, eq. (A2.7).
    pub momentum_collisional: f64,
    /// (M₁t^C, M₁τ^C), eq. (A2.8) corrected.
    pub momentum_by_fibre: [f64; 2],
    /// 𝓕₁ = 𝓕₁t + 𝓕₁τ, first of eqs. (A2.10).
    pub energy_supply: f64,
    /// (𝓕₁t, 𝓕₁τ), eq. (A2.11) corrected.
    pub energy_supply_by_fibre: [f64; 2],
    /// 𝓓₁ = 𝓓₁t + 𝓓₁τ, second of eqs. (A2.10).
    pub dissipation: f64,
    /// (𝓓₁t, 𝓓₁τ), eq. (A2.12) corrected.
    pub dissipation_by_fibre: [f64; 2],
    /// Ẽ₁^T, eq. (A2.13) corrected.
    pub energy_transport: f64,
    /// P₁ = M₁^C − M̃₁^T, the pressure the momentum balance requires, eq. (6.57) corrected.
    pub pressure: f64,
    /// Q₁ = −M₀^C u₁ + 𝓕₁ − 𝓓₁ − Ẽ₁^T + (3/2)(δṁ 𝒯₀ + ṁ₀𝒯₁), eq. (6.58) corrected.
    pub energy_flux: f64,
    /// The zeroth-order rates at (ν₀, w₀, u = 0, ∂u/∂Y = 0, λ₀), eqs. (6.32)–(6.34) corrected.
    pub zeroth: MonosizedRates,
}

/// `∫ w c²/σ_s`, `∫ w s²/σ_s` and `∫ w σ_s` over [0, φ_max] (times p_a): the T-derivatives of
/// the σ_s-weighted integrals of the parent module.
#[derive(Debug, Clone, Copy, PartialEq)]
struct InverseSigmaIntegrals {
    i20: f64,
    i02: f64,
    j00: f64,
}

impl FamilyData {
    fn inverse_sigma_integrals(
        &self,
        t: f64,
        b_nn: f64,
        b_pp: f64,
        rule: &PhiRule,
    ) -> Result<InverseSigmaIntegrals, BoundaryError> {
        let m = &self.m;
        if b_nn == b_pp {
            // R = 0: σ_s is constant (as in `sigma_integrals`).
            let s = (t + b_nn).sqrt();
            return Ok(InverseSigmaIntegrals {
                i20: m.m20 / s,
                i02: m.m02 / s,
                j00: s * m.m00,
            });
        }
        let d = b_nn - b_pp;
        let base = t + b_pp;
        match rule {
            PhiRule::Nodes(_) => {
                let mut out = InverseSigmaIntegrals {
                    i20: 0.0,
                    i02: 0.0,
                    j00: 0.0,
                };
                for i in 0..self.c2.len() {
                    let s = d.mul_add(self.c2[i], base).sqrt();
                    out.i20 += self.w20[i] / s;
                    out.i02 += self.w02[i] / s;
                    out.j00 = self.w00[i].mul_add(s, out.j00);
                }
                Ok(out)
            }
            PhiRule::Adaptive(q) => {
                let (r, pre) = (self.r, self.pre);
                // kind: 0 = c²/σ_s, 1 = s²/σ_s, 2 = σ_s.
                let int = |kind: u8| -> Result<f64, BoundaryError> {
                    let v = q
                        .integrate(0.0, self.phi_max, |phi| {
                            let (sn, c) = phi.sin_cos();
                            let sig = d.mul_add(c * c, base).sqrt();
                            let g = match kind {
                                0 => c * c / sig,
                                1 => sn * sn / sig,
                                _ => sig,
                            };
                            (1.0 - r * sn).max(0.0) * g
                        })
                        .map_err(geometry_err)?;
                    Ok(pre * v)
                };
                Ok(InverseSigmaIntegrals {
                    i20: int(0)?,
                    i02: int(1)?,
                    j00: int(2)?,
                })
            }
        }
    }

    /// (M₁, 𝓕₁, 𝓓₁) of this family, eqs. (A2.8), (A2.11), (A2.12) corrected (module docs).
    fn first_order(
        &self,
        e: f64,
        z: &ZerothOrder,
        p: &Perturbation,
        b: &[[f64; 3]; 3],
        rule: &PhiRule,
    ) -> Result<(f64, f64, f64), BoundaryError> {
        let t0 = z.w * z.w;
        let (b_nn, b_pp) = (b[1][1], b[self.p][self.p]);
        let m = &self.m;
        let j = self.sigma_integrals(t0, b_nn, b_pp, rule)?;
        let inv = self.inverse_sigma_integrals(t0, b_nn, b_pp, rule)?;
        // σ = 1: the contact point is h = ½ above the reference point.
        let h = 0.5;
        let dlam = p.nu * z.lambda + z.nu * p.lambda;
        let (k0, k1) = ((1.0 + e) * z.nu * z.lambda, (1.0 + e) * dlam);
        let (kd0, kd1) = (0.5 * (1.0 - e * e) * z.nu * z.lambda, 0.5 * (1.0 - e * e) * dlam);
        let mom = t0 * m.m10 + b_nn * m.m30 + b_pp * m.m12;
        let m1 = k1 * 0.5 * mom
            + k0 * (0.5 * p.temperature * m.m10
                - SQRT_2_OVER_PI * (p.u * j.j20 + h * p.dudy * (j.j30 - j.j20)));
        let f1 = k1 * SQRT_2_OVER_PI * (b_nn * j.j20 + b_pp * j.j02)
            + k0 * (0.5 * SQRT_2_OVER_PI * (b_nn * inv.i20 + b_pp * inv.i02) * p.temperature
                - p.u * (b_nn * m.m30 + b_pp * m.m12)
                - h * p.dudy * (b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12)));
        let d1 = kd1 * SQRT_2_OVER_PI * j.j_cubed
            + kd0
                * (1.5 * SQRT_2_OVER_PI * inv.j00 * p.temperature
                    - 1.5
                        * (p.u * mom
                            + h * p.dudy
                                * (t0 * (m.m20 - m.m10) + b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12))));
        Ok((m1, f1, d1))
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), BoundaryError> {
    if v.is_finite() && v.abs() <= 1e150 {
        Ok(())
    } else {
        Err(BoundaryError::OutOfRange {
            name,
            value: v,
            range: "[-1e150, 1e150]",
        })
    }
}

impl Perturbation {
    /// Checks that every component is finite with |·| ≤ 1e150.
    pub fn validate(&self) -> Result<(), BoundaryError> {
        finite("nu_1", self.nu)?;
        finite("T_1", self.temperature)?;
        finite("lambda_1", self.lambda)?;
        finite("u_1", self.u)?;
        finite("du_1/dY", self.dudy)
    }
}

impl Monosized {
    /// The first-order corrections of every sieve rate at Y = 0 about the zeroth-order state
    /// `zeroth`, in the direction `pert`: eqs. (A2.7)–(A2.13), (6.57), (6.58), corrected (the
    /// linearisation of [`Monosized::rates`], `first_order` module docs), with the zeroth-order
    /// rates.
    ///
    /// # Domain
    /// ν₀ ∈ [0, 1), w₀ ∈ [1e-150, 1e75], λ₀ ∈ [0, 1e6] (as [`Monosized::rates`]); every
    /// perturbation component finite with |·| ≤ 1e150. Errors: [`BoundaryError::OutOfRange`]
    /// naming the parameter, or [`BoundaryError::NotRepresentable`] when valid but extreme
    /// inputs overflow.
    ///
    /// # Errata
    /// See `docs/errata.md`, rows (A2.8)–(A2.13), (6.57), (6.58).
    pub fn first_order(
        &self,
        zeroth: &ZerothOrder,
        pert: &Perturbation,
    ) -> Result<FirstOrderRates, BoundaryError> {
        pert.validate()?;
        // Validates ν₀, w₀, λ₀ under their Chapter 6 names.
        let r0 = self.rates(zeroth.nu, zeroth.w, 0.0, 0.0, zeroth.lambda)?;
        let sieve = self.sieve();
        let sp = &sieve.species[0];
        let b = sieve.vibration.b();
        let e = sp.species.restitution;
        let mut out = FirstOrderRates {
            mass_flux: 0.0,
            momentum_transport: 0.0,
            momentum_collisional: 0.0,
            momentum_by_fibre: [0.0; 2],
            energy_supply: 0.0,
            energy_supply_by_fibre: [0.0; 2],
            dissipation: 0.0,
            dissipation_by_fibre: [0.0; 2],
            energy_transport: 0.0,
            pressure: 0.0,
            energy_flux: 0.0,
            zeroth: r0,
        };
        for (a, fam) in sp.families.iter().enumerate() {
            let (m1, f1, d1) = fam.first_order(e, zeroth, pert, b, &sieve.rule)?;
            out.momentum_by_fibre[a] = m1;
            out.energy_supply_by_fibre[a] = f1;
            out.dissipation_by_fibre[a] = d1;
        }
        out.momentum_collisional = out.momentum_by_fibre[0] + out.momentum_by_fibre[1];
        out.energy_supply = out.energy_supply_by_fibre[0] + out.energy_supply_by_fibre[1];
        out.dissipation = out.dissipation_by_fibre[0] + out.dissipation_by_fibre[1];
        // Transport (A2.9), (A2.13) and δṁ: the monosized species always passes (r < 1).
        let (t0, f) = (zeroth.w * zeroth.w, sp.open);
        let s0 = (t0 + b[1][1]).sqrt();
        let q = t0 / (s0 * s0);
        let phi1 = -pert.u / (SQRT_2 * s0);
        let (nu0, nu1, t1) = (zeroth.nu, pert.nu, pert.temperature);
        out.mass_flux = f * ((nu1 * s0 + nu0 * t1 / (2.0 * s0)) * INV_SQRT_2PI - 0.5 * nu0 * pert.u);
        out.momentum_transport = -0.5 * f * (nu0 * t1 + nu1 * t0 + 2.0 * nu0 * t0 * phi1 / PI.sqrt());
        out.energy_transport = 0.5
            * f
            * INV_SQRT_2PI
            * (nu1 * t0 * s0 * (3.0 + q) + nu0 * t1 * s0 * (3.0 + q * (3.5 - 0.5 * q)))
            - 0.75 * f * nu0 * t0 * pert.u;
        // (6.57), (6.58) corrected: the linearisations of P = M^C − M̃^T and
        // Q = −M^C u + 𝓕 − 𝓓 − Ẽ^T + (3/2)ṁw² (u₀ = 0).
        out.pressure = out.momentum_collisional - out.momentum_transport;
        out.energy_flux =
            -r0.momentum_collisional * pert.u + out.energy_supply - out.dissipation - out.energy_transport
                + 1.5 * (out.mass_flux * t0 + r0.mass_flux * t1);
        let all = [
            out.mass_flux,
            out.momentum_transport,
            out.momentum_collisional,
            out.energy_supply,
            out.dissipation,
            out.energy_transport,
            out.pressure,
            out.energy_flux,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(BoundaryError::NotRepresentable {
                quantity: "first-order monosized sieve rate",
            });
        }
        Ok(out)
    }
}
