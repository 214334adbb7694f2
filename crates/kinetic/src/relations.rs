//! Dimensionless constitutive relations and the right-hand sides of the steady layer
//! equations: Chapter 4 (a = √(σg), w² = T/a², eqs. (4.4)–(4.12)) and Chapter 6
//! (𝒯 = T/(gσ), eqs. (6.6), (6.7), (6.26), (6.29), (6.30)).
//!
//! Every relation is written with the finite products νG = ν²g₀, ν/G = 1/g₀, G𝔽, G²E, G²𝓜
//! so that it is total on 0 ≤ ν < ν_m, including the dilute limit ν = 0.

use core::f64::consts::PI;

use crate::closure::Coefficients;
use crate::error::{KineticError, check_closed, check_finite, check_positive, finite};
use crate::restitution::Restitution;

/// √π.
const SQRT_PI: f64 = 1.772_453_850_905_516;

#[inline]
fn check_w_nonneg(name: &'static str, w: f64) -> Result<f64, KineticError> {
    check_closed(name, w, 0.0, f64::INFINITY, "[0, inf), finite")
}

#[inline]
fn check_cos_phi(cos_phi: f64) -> Result<f64, KineticError> {
    check_closed("cos_phi", cos_phi, 0.0, 1.0, "[0, 1]")
}

/// The unchecked formulas, shared by the checked relations below and by
/// [`Coefficients::column_slopes`] (inputs validated by the caller).
impl Coefficients {
    /// P = ν(1 + 4G)w², eq. (4.4).
    #[inline]
    fn p_kernel(&self, w: f64) -> f64 {
        self.nu * (4.0 * self.g + 1.0) * w * w
    }

    /// u' = 5𝔽w(S/P)√π/(2E), eq. (4.13), with 𝔽/E = G·(G𝔽)/(G²E).
    #[inline]
    fn du_kernel(&self, w: f64, r: f64) -> f64 {
        let f_over_e = self.g * (self.g + 0.25) / self.g2_e;
        2.5 * SQRT_PI * w * r * f_over_e
    }

    /// Γ = 24(1−e)νGw³/√π, eq. (4.7).
    #[inline]
    fn gamma_kernel(&self, w: f64, e: Restitution) -> f64 {
        24.0 * e.one_minus() * self.nu * self.g * w * w * w / SQRT_PI
    }

    /// χ² of eq. (4.10), with 𝔽²/E = (G𝔽)²/(G²E) and 1/𝓜 = G²/(G²𝓜).
    #[inline]
    fn chi2_kernel(&self, e: Restitution, r: f64) -> f64 {
        let gf = self.g + 0.25;
        let f2_over_e = gf * gf / self.g2_e;
        0.5 * self.inv_m() * (6.0 * e.one_minus() - 2.5 * PI * f2_over_e * r * r)
    }

    /// ν' of eq. (4.12), with 8G𝔽 = 2(4G + 1).
    #[inline]
    fn dnu_kernel(&self, w: f64, hh: f64, c: f64) -> f64 {
        let w2 = w * w;
        let p = 4.0 * self.g + 1.0;
        let num = -self.nu * c - 2.0 * p * hh * self.nu * w2;
        num / (w2 * (p + 4.0 * self.nu * self.dg))
    }

    /// H' of eq. (4.9) with the sign of χ² corrected.
    #[inline]
    fn dh_kernel(&self, w: f64, hh: f64, c: f64, chi2: f64) -> f64 {
        let h = self.h;
        (1.0 - 2.0 * h) * hh * c / ((4.0 * self.g + 1.0) * w * w) - (4.0 * h + 1.0) * hh * hh + chi2
    }
}

impl Coefficients {
    /// Normal pressure P = 4νG𝔽w² = ν(1 + 4G)w², eqs. (4.4) and (6.26) (with 𝒯 = w²).
    ///
    /// # Domain
    /// `w` ≥ 0, finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`); [`KineticError::Overflow`] (`P`).
    pub fn pressure(&self, w: f64) -> Result<f64, KineticError> {
        let w = check_w_nonneg("w", w)?;
        finite("P", self.p_kernel(w))
    }

    /// Shear stress S = 2EPu'/(5𝔽w√π) = 8νGE w u'/(5√π), eq. (4.5).
    ///
    /// # Domain
    /// `w` ≥ 0, `du_dy` finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `du_dy`); [`KineticError::Overflow`] (`S`).
    pub fn shear_stress(&self, w: f64, du_dy: f64) -> Result<f64, KineticError> {
        let w = check_w_nonneg("w", w)?;
        let du = check_finite("du_dy", du_dy)?;
        // νGE = (ν/G)(G²E)
        finite("S", 8.0 * self.inv_g0 * self.g2_e * w * du / (5.0 * SQRT_PI))
    }

    /// Velocity gradient u' = 5𝔽w(S/P)√π/(2E) from the stress ratio, eq. (4.13).
    ///
    /// # Domain
    /// `w` ≥ 0, `stress_ratio` = S/P finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `stress_ratio`); [`KineticError::Overflow`] (`du_dy`).
    pub fn du_dy(&self, w: f64, stress_ratio: f64) -> Result<f64, KineticError> {
        let w = check_w_nonneg("w", w)?;
        let r = check_finite("stress_ratio", stress_ratio)?;
        finite("du_dy", self.du_kernel(w, r))
    }

    /// Energy flux q = 2𝓜Pw'/(𝔽√π) = 8νG𝓜w²w'/√π, eq. (4.6).
    ///
    /// # Domain
    /// `w` ≥ 0, `dw_dy` finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `dw_dy`); [`KineticError::Overflow`] (`q`).
    pub fn energy_flux(&self, w: f64, dw_dy: f64) -> Result<f64, KineticError> {
        let w = check_w_nonneg("w", w)?;
        let dw = check_finite("dw_dy", dw_dy)?;
        finite("q", 8.0 * self.inv_g0 * self.g2_m * w * w * dw / SQRT_PI)
    }

    /// Conductivity k = 4νG𝓜𝒯^{1/2}/√π, eq. (6.6); the energy flux is Q = −k d𝒯/dY (6.5).
    ///
    /// # Domain
    /// `temperature` 𝒯 ≥ 0, finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`temperature`); [`KineticError::Overflow`] (`k`).
    pub fn conductivity(&self, temperature: f64) -> Result<f64, KineticError> {
        let t = check_w_nonneg("temperature", temperature)?;
        finite("k", 4.0 * self.inv_g0 * self.g2_m * t.sqrt() / SQRT_PI)
    }

    /// Collisional dissipation Γ = 6(1−e)Pw/(𝔽√π) = 24(1−e)νGw³/√π, eqs. (4.7) and (6.7)
    /// (with 𝒯 = w²).
    ///
    /// # Domain
    /// `w` ≥ 0, finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`); [`KineticError::Overflow`] (`Gamma`).
    pub fn dissipation(&self, w: f64, e: Restitution) -> Result<f64, KineticError> {
        let w = check_w_nonneg("w", w)?;
        finite("Gamma", self.gamma_kernel(w, e))
    }

    /// χ² = [6(1−e) − 5π𝔽²(S/P)²/(2E)]/(2𝓜), eq. (4.10).
    ///
    /// # Domain
    /// `stress_ratio` = S/P finite (tan φ for steady incline flows, eq. (4.15)).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`stress_ratio`); [`KineticError::Overflow`] (`chi2`).
    pub fn chi_squared(&self, e: Restitution, stress_ratio: f64) -> Result<f64, KineticError> {
        let r = check_finite("stress_ratio", stress_ratio)?;
        finite("chi2", self.chi2_kernel(e, r))
    }

    /// ν' = (−ν cos φ − 8G𝔽Hνw²)/(w²(1 + 4G + 4ν dG/dν)), eq. (4.12); with cos φ = 1 and
    /// w² = 𝒯 it is eq. (6.30).
    ///
    /// # Domain
    /// `w` > 0, `big_h` = w'/w finite, `cos_phi` ∈ [0, 1].
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `H`, `cos_phi`); [`KineticError::Overflow`] (`dnu_dy`).
    pub fn dnu_dy(&self, w: f64, big_h: f64, cos_phi: f64) -> Result<f64, KineticError> {
        // The (w, H, cos φ) checks are spelled out in each relation: one shared helper made
        // the shooting's core right-hand side (which calls `core_slopes`) 0.8 % dearer per
        // Chapter 4 solve (callgrind; the optimizer no longer folded the checks).
        let w = check_positive("w", w, "(0, inf), finite")?;
        let hh = check_finite("H", big_h)?;
        let c = check_cos_phi(cos_phi)?;
        finite("dnu_dy", self.dnu_kernel(w, hh, c))
    }

    /// ν₀' of eq. (6.30): [`Self::dnu_dy`] with cos φ = 1 and w² = 𝒯₀.
    ///
    /// # Domain
    /// `temperature` > 0, `big_h` finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`temperature`, `H`); [`KineticError::Overflow`] (`dnu_dy`).
    pub fn dnu0_dy_sieve(&self, temperature: f64, big_h: f64) -> Result<f64, KineticError> {
        let t = check_positive("temperature", temperature, "(0, inf), finite")?;
        self.dnu_dy(t.sqrt(), big_h, 1.0)
    }

    /// H' of the energy equation for incline flows, eq. (4.9) **with the sign of χ² corrected**:
    /// H' = (1 − 2h) H cos φ/((4G + 1)w²) − (4h + 1)H² + χ², with χ² from eq. (4.10).
    /// The printed `− χ²` contradicts (4.2)–(4.7); see docs/parts/kinetic.md.
    ///
    /// # Domain
    /// `w` > 0, `big_h` = w'/w finite, `cos_phi` ∈ [0, 1], `stress_ratio` = S/P finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `H`, `cos_phi`, `stress_ratio`);
    /// [`KineticError::Overflow`] (`dH_dy`).
    pub fn dh_dy(
        &self,
        w: f64,
        big_h: f64,
        cos_phi: f64,
        e: Restitution,
        stress_ratio: f64,
    ) -> Result<f64, KineticError> {
        let w = check_positive("w", w, "(0, inf), finite")?;
        let hh = check_finite("H", big_h)?;
        let c = check_cos_phi(cos_phi)?;
        let chi2 = self.chi_squared(e, stress_ratio)?;
        finite("dH_dy", self.dh_kernel(w, hh, c, chi2))
    }

    /// H₀' for the quasi-steady layer on a sieve, eq. (6.29) **with the sign of the
    /// dissipation term corrected**: H₀' = (1 − 2h)H₀/((4G + 1)𝒯₀) − (4h + 1)H₀² + 3(1−e)/𝓜.
    /// It is eq. (4.9) with φ = 0, S = 0, w² = 𝒯₀.
    ///
    /// # Domain
    /// `temperature` > 0, `big_h` = 𝒯₀'/(2𝒯₀) finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`temperature`, `H`); [`KineticError::Overflow`] (`dH_dy`).
    pub fn dh0_dy_sieve(&self, temperature: f64, big_h: f64, e: Restitution) -> Result<f64, KineticError> {
        let t = check_positive("temperature", temperature, "(0, inf), finite")?;
        let hh = check_finite("H", big_h)?;
        let h = self.h;
        finite(
            "dH_dy",
            (1.0 - 2.0 * h) * hh / ((4.0 * self.g + 1.0) * t) - (4.0 * h + 1.0) * hh * hh
                + 3.0 * e.one_minus() * self.inv_m(),
        )
    }
}

/// The slopes of the steady incline column at one point, from [`Coefficients::column_slopes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnSlopes {
    /// ν' of eq. (4.12).
    pub dnu_dy: f64,
    /// H' of eq. (4.9) with the sign of χ² corrected.
    pub dh_dy: f64,
    /// u' of eq. (4.13) (0 when S/P = 0).
    pub du_dy: f64,
    /// Γ of eq. (4.7).
    pub dissipation: f64,
    /// P of eq. (4.4).
    pub pressure: f64,
}

/// ν' and H' of the steady incline column at one point, from [`Coefficients::core_slopes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoreSlopes {
    /// ν' of eq. (4.12).
    pub dnu_dy: f64,
    /// H' of eq. (4.9) with the sign of χ² corrected.
    pub dh_dy: f64,
}

impl Coefficients {
    /// ν' and H' of the incline column: the two slopes the shooting needs to reach the
    /// hold-up (u', Γ and P only feed quadratures, [`Self::column_slopes`]). The same kernels
    /// as [`Self::dnu_dy`] and [`Self::dh_dy`] (identical results), the inputs validated once.
    ///
    /// # Domain
    /// `w` > 0, `big_h` = w'/w finite, `cos_phi` ∈ [0, 1], `stress_ratio` = S/P finite.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`w`, `H`, `cos_phi`, `stress_ratio`);
    /// [`KineticError::Overflow`] (`column slopes`) if ν', H' or χ² is not finite.
    #[inline]
    pub fn core_slopes(
        &self,
        w: f64,
        big_h: f64,
        cos_phi: f64,
        e: Restitution,
        stress_ratio: f64,
    ) -> Result<CoreSlopes, KineticError> {
        let w = check_positive("w", w, "(0, inf), finite")?;
        let hh = check_finite("H", big_h)?;
        let c = check_cos_phi(cos_phi)?;
        let r = check_finite("stress_ratio", stress_ratio)?;
        let dnu_dy = self.dnu_kernel(w, hh, c);
        let chi2 = self.chi2_kernel(e, r);
        let dh_dy = self.dh_kernel(w, hh, c, chi2);
        all_finite([dnu_dy, dh_dy, chi2])?;
        Ok(CoreSlopes { dnu_dy, dh_dy })
    }

    /// ν', H', u', Γ and P of the incline column at once: [`Self::core_slopes`] and the same
    /// kernels as [`Self::du_dy`], [`Self::dissipation`] and [`Self::pressure`] (the results are
    /// identical), with the inputs validated once, for the right-hand side of the column ODE.
    ///
    /// # Domain
    /// As [`Self::core_slopes`].
    ///
    /// # Errors
    /// As [`Self::core_slopes`]; [`KineticError::Overflow`] (`column slopes`) also if u', Γ or P
    /// is not finite.
    #[inline]
    pub fn column_slopes(
        &self,
        w: f64,
        big_h: f64,
        cos_phi: f64,
        e: Restitution,
        stress_ratio: f64,
    ) -> Result<ColumnSlopes, KineticError> {
        let CoreSlopes { dnu_dy, dh_dy } = self.core_slopes(w, big_h, cos_phi, e, stress_ratio)?;
        let du_dy = self.du_kernel(w, stress_ratio);
        let dissipation = self.gamma_kernel(w, e);
        let pressure = self.p_kernel(w);
        all_finite([du_dy, dissipation, pressure])?;
        Ok(ColumnSlopes {
            dnu_dy,
            dh_dy,
            du_dy,
            dissipation,
            pressure,
        })
    }
}

/// `Ok` if every value is finite, else [`KineticError::Overflow`] (`column slopes`).
#[inline]
fn all_finite<const N: usize>(values: [f64; N]) -> Result<(), KineticError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(KineticError::Overflow {
            quantity: "column slopes",
        })
    }
}
