//! Monosized dimensionless sieve rates of Chapter 6, eqs. (6.11)–(6.22) and (6.32)–(6.34),
//! corrected (see `docs/parts/sieve.md`).
//!
//! Scaling: lengths in σ, velocities in √(gσ), rates in ρ_p (gσ)^{n/2}; w² = T/(gσ); the
//! vibration enters only through the dimensional B/(gσ) = α²V² ([`Vibration::b`]), so α = 0
//! is allowed and nothing divides by Ω = w/α. Y is the N direction, u = u_2 and the slip is
//! v_N = −u (the sieve has no mean motion). The species passes (0 < r_t, r_τ < 1), so
//! φ_max = π/2 and the moments of (1 − r sin φ) are the printed constants.
//!
//! Normalisation: the defining integral (5.18), the same as [`crate::sieve`]; these forms
//! equal the Chapter 5 functions for one species with σ = 1, m = 1 exactly (up to round-off).
//! The printed (6.16), (6.20), (6.21) are 1/(2π) of this, while (6.32) uses 1/π.

use super::{INV_SQRT_2PI, SQRT_2_OVER_PI};
use crate::{BoundaryError, Vibration};
use geometry::quad::Quadrature;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

/// A monosized assembly on a sieve it passes through, §6.2.
#[derive(Debug, Clone, PartialEq)]
pub struct Monosized {
    r_t: f64,
    r_tau: f64,
    e_w: f64,
    quad: Quadrature,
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

/// The closed-form moments ∫_0^{π/2}(1 − r sin φ) cos^q φ sin^s φ dφ used below (m02 = π/4 − 2r/3
/// and m04 = 3π/16 − 8r/15 multiply ∂u_p/∂x_p, absent in Chapter 6).
struct PiHalfMoments {
    m10: f64,
    m20: f64,
    m30: f64,
    m12: f64,
    m40: f64,
    m22: f64,
}

impl PiHalfMoments {
    fn new(r: f64) -> Self {
        Self {
            m10: 1.0 - r / 2.0,
            m20: PI / 4.0 - r / 3.0,
            m30: 2.0 / 3.0 - r / 4.0,
            m12: 1.0 / 3.0 - r / 4.0,
            m40: 3.0 * PI / 16.0 - r / 5.0,
            m22: PI / 16.0 - 2.0 * r / 15.0,
        }
    }
}

impl Monosized {
    /// r_t = σ/S_t, r_τ = σ/S_τ ∈ (0, 1) (the species passes), e_w ∈ (0, 1]; `quad` is the rule
    /// of the φ-integrals with (1 + R cos²φ)^{1/2} (e.g. [`super::DEFAULT_RULE`]).
    pub fn new(r_t: f64, r_tau: f64, e_w: f64, quad: Quadrature) -> Result<Self, BoundaryError> {
        range("r_t", r_t, r_t > 0.0 && r_t < 1.0, "(0, 1)")?;
        range("r_tau", r_tau, r_tau > 0.0 && r_tau < 1.0, "(0, 1)")?;
        range("e_w", e_w, e_w > 0.0 && e_w <= 1.0, "(0, 1]")?;
        Ok(Self {
            r_t,
            r_tau,
            e_w,
            quad,
        })
    }

    fn open(&self) -> f64 {
        (1.0 - self.r_t) * (1.0 - self.r_tau)
    }

    /// One fibre family (prefactor `pre`, weight ratio `r`, in-plane B_pp): (M, 𝓕, 𝓓) of
    /// eqs. (6.16), (6.20), (6.21) corrected.
    #[allow(clippy::too_many_arguments)] // the arguments are the physical parameters of (6.16)
    fn family(
        &self,
        pre: f64,
        r: f64,
        b_nn: f64,
        b_pp: f64,
        nu: f64,
        w: f64,
        u: f64,
        dudy: f64,
        lambda: f64,
    ) -> Result<(f64, f64, f64), BoundaryError> {
        let w2 = w * w;
        let m = PiHalfMoments::new(r);
        // α(Ω² + V_p²)^{1/2}(1 + R_p cos²φ)^{1/2} written without Ω: √(w² + B_pp + (B_NN − B_pp)cos²φ).
        let j = |q: i32, s: i32, cube: bool| -> Result<f64, BoundaryError> {
            self.quad
                .integrate(0.0, FRAC_PI_2, |phi| {
                    let (sn, cs) = phi.sin_cos();
                    let s2 = w2 + b_pp + (b_nn - b_pp) * cs * cs;
                    let g = if cube { s2 * s2.sqrt() } else { s2.sqrt() };
                    (1.0 - r * sn) * g * cs.powi(q) * sn.powi(s)
                })
                .map_err(BoundaryError::from)
        };
        let (j20, j02, j30) = (j(2, 0, false)?, j(0, 2, false)?, j(3, 0, false)?);
        let j3 = j(0, 0, true)?;
        let k = (1.0 + self.e_w) * nu * lambda * pre;
        let mc = k
            * (0.5 * ((1.0 - r / 2.0) * w2 + (2.0 / 3.0 * b_nn + b_pp / 3.0) - r / 4.0 * (b_nn + b_pp))
                - u * SQRT_2_OVER_PI * j20
                + 0.5 * dudy * SQRT_2_OVER_PI * (j20 - j30));
        let f = k
            * (SQRT_2_OVER_PI * (b_nn * j20 + b_pp * j02)
                - u * (b_nn * m.m30 + b_pp * m.m12)
                - 0.5 * dudy * (b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12)));
        let d = 0.5
            * (1.0 - self.e_w * self.e_w)
            * nu
            * lambda
            * pre
            * (SQRT_2_OVER_PI * j3
                + 1.5
                    * (-u * (w2 * m.m10 + b_nn * m.m30 + b_pp * m.m12)
                        - 0.5
                            * dudy
                            * (w2 * (m.m20 - m.m10) + b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12))));
        Ok((mc, f, d))
    }

    /// All rates of §6.2 for solid fraction ν ∈ [0, 1), w ∈ (0, 1e75], normal velocity u and
    /// ∂u/∂Y (|·| ≤ 1e150), vibration B/(gσ) and shielding factor λ ∈ [0, 1e6].
    pub fn rates(
        &self,
        nu: f64,
        w: f64,
        u: f64,
        dudy: f64,
        vib: &Vibration,
        lambda: f64,
    ) -> Result<MonosizedRates, BoundaryError> {
        range("nu", nu, (0.0..1.0).contains(&nu), "[0, 1)")?;
        range("w", w, w > 0.0 && w <= 1e75, "(0, 1e75]")?;
        range("u", u, u.abs() <= 1e150, "[-1e150, 1e150]")?;
        range("du/dY", dudy, dudy.abs() <= 1e150, "[-1e150, 1e150]")?;
        range(
            "lambda",
            lambda,
            (0.0..=super::LAMBDA_LIMIT).contains(&lambda),
            "[0, 1e6]",
        )?;
        let tr = vib.trace();
        range("tr B", tr, tr <= super::TRACE_B_LIMIT, "[0, 1e150]")?;
        let b = vib.b();
        let (b_t, b_n, b_tau) = (b[0][0], b[1][1], b[2][2]);
        let w2 = w * w;
        let sn = (w2 + b_n).sqrt();
        // (6.12): Φ = −u/[2(w² + α²V_n²)]^{1/2}.
        let phi = -u / (SQRT_2 * sn);
        let erfc = libm::erfc(-phi);
        let ex = (-phi * phi).exp();
        let open = self.open();
        let mut out = MonosizedRates {
            // (6.11) corrected.
            mass_flux: nu * sn * INV_SQRT_2PI * open * (PI.sqrt() * phi * erfc + ex),
            // (6.14) corrected.
            momentum_transport: -0.5 * nu * w2 * open * erfc,
            // (6.22) corrected.
            energy_transport: nu * w2 * open * sn * INV_SQRT_2PI / 2.0
                * (3.0 * PI.sqrt() * phi * erfc + ex * (3.0 + w2 / (w2 + b_n))),
            ..Default::default()
        };
        // t-fibres: prefactor r_τ, weight r_t, in-plane τ; τ-fibres: r_t, r_τ, t (after (6.17)).
        let (mt, ft, dt) = self.family(self.r_tau, self.r_t, b_n, b_tau, nu, w, u, dudy, lambda)?;
        let (ma, fa, da) = self.family(self.r_t, self.r_tau, b_n, b_t, nu, w, u, dudy, lambda)?;
        out.momentum_by_fibre = [mt, ma];
        out.energy_supply_by_fibre = [ft, fa];
        out.dissipation_by_fibre = [dt, da];
        out.momentum_collisional = mt + ma;
        out.energy_supply = ft + fa;
        out.dissipation = dt + da;
        out.pressure = out.momentum_collisional - out.momentum_transport;
        out.energy_flux =
            -out.momentum_collisional * u + out.energy_supply - out.dissipation - out.energy_transport
                + 1.5 * out.mass_flux * w2;
        let all = [
            out.pressure,
            out.energy_flux,
            out.energy_supply,
            out.dissipation,
            out.mass_flux,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(BoundaryError::NotRepresentable {
                quantity: "monosized sieve rate",
            });
        }
        Ok(out)
    }

    /// Quasi-steady boundary values, eqs. (6.32)–(6.34) corrected, at ν₀, w₀, λ₀.
    pub fn quasi_steady(
        &self,
        nu0: f64,
        w0: f64,
        vib: &Vibration,
        lambda0: f64,
    ) -> Result<QuasiSteady, BoundaryError> {
        let r = self.rates(nu0, w0, 0.0, 0.0, vib, lambda0)?;
        let b = vib.b();
        let (b_t, b_n, b_tau) = (b[0][0], b[1][1], b[2][2]);
        let (rt, ra) = (self.r_t, self.r_tau);
        let w2 = w0 * w0;
        let open = self.open();
        // (6.32) corrected: Ω²[r_τ(1 − r_t/2) + r_t(1 − r_τ/2)], normalisation (5.18), and
        // −M̃^T = +ν₀w₀²(1 − r_t)(1 − r_τ)/2.
        let pressure = (1.0 + self.e_w) * nu0 * lambda0 / 2.0
            * (w2 * (ra * (1.0 - rt / 2.0) + rt * (1.0 - ra / 2.0))
                + ra * (2.0 / 3.0 * b_n + b_tau / 3.0)
                + rt * (2.0 / 3.0 * b_n + b_t / 3.0)
                - rt * ra / 4.0 * (2.0 * b_n + b_tau + b_t))
            + 0.5 * nu0 * w2 * open;
        // (6.34) corrected.
        let mass_flux = nu0 * (w2 + b_n).sqrt() * INV_SQRT_2PI * open;
        let energy_flux = r.energy_supply - r.dissipation - r.energy_transport + 1.5 * mass_flux * w2;
        Ok(QuasiSteady {
            pressure,
            energy_flux,
            mass_flux,
        })
    }
}
