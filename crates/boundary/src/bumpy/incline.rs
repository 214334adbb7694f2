//! The dimensionless bumpy-wall conditions of §4.2, eqs. (4.17)–(4.22), written in w and the
//! dimensional α²V_i² (no Ω = w/α, so α = 0 is an ordinary value).
//!
//! Scaling: a = √(σg), w² = T/a², **B** of the [`Vibration`](crate::Vibration) in units of a²
//! (B/(σg) = α²[[V_t², b₁₂, ·], …]), P = P₂₂/(ρ_p a²), S = −P₁₂/(ρ_p a²), slip v = v₁/a,
//! lengths in σ. The flow is the steady parallel flow of §4.1: u = u₁(x₂), so the only
//! velocity gradient is u' = ∂u₁/∂x₂ of eq. (4.13).
//!
//! # Errata (evidence in `docs/parts/bumpy.md`)
//! * (4.20): the last factor `2/(1 + e_w)^4` is 1 when (1 + e_w)/2 is kept on every
//!   component of **M**, as in (4.19).
//! * (4.22): the leading minus sign is spurious: F − D = P[(S/P)v − 2𝓜w'/(𝔽√π)].

use super::BumpyBoundary;
use crate::BoundaryError;
use kinetic::Coefficients;

/// √π.
const SQRT_PI: f64 = 1.772_453_850_905_516;
/// √(π/2).
const SQRT_PI_OVER_2: f64 = 1.253_314_137_315_500_3;

fn check_w(w: f64) -> Result<f64, BoundaryError> {
    if w.is_finite() && w > 0.0 && w <= 1e75 {
        Ok(w)
    } else {
        Err(BoundaryError::OutOfRange {
            name: "w",
            value: w,
            range: "(0, 1e75]",
        })
    }
}

fn check_finite(name: &'static str, v: f64) -> Result<f64, BoundaryError> {
    if v.is_finite() && v.abs() <= 1e150 {
        Ok(v)
    } else {
        Err(BoundaryError::OutOfRange {
            name,
            value: v,
            range: "[-1e150, 1e150]",
        })
    }
}

/// Valid but extreme inputs whose result does not fit in an `f64` are reported, not returned.
fn finite_out(name: &'static str, v: f64) -> Result<f64, BoundaryError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(BoundaryError::NotRepresentable { quantity: name })
    }
}

impl BumpyBoundary {
    /// R* of eq. (4.21) in dimensional form: (2V₂² − V₁² − V₃²)/(2w² + V₁² + V₃²).
    pub fn r_star(&self, w: f64) -> Result<f64, BoundaryError> {
        let w = check_w(w)?;
        let b = self.vibration().b();
        Ok((2.0 * b[1][1] - b[0][0] - b[2][2]) / (2.0 * w * w + b[0][0] + b[2][2]))
    }

    /// The bracket (w² + V₂²)[1 − sin²θ R*/(2(1 + R*))] of eqs. (4.19)–(4.22).
    fn normal_factor(&self, w: f64) -> Result<f64, BoundaryError> {
        let r = self.r_star(w)?;
        let v2 = self.vibration().b()[1][1];
        Ok((w * w + v2) * (1.0 - self.s2() * r / (2.0 * (1.0 + r))))
    }

    /// P/λ from the normal momentum balance M₂ = P₂₂, eq. (4.19):
    /// P = λν(1 + e_w)/2 (w² + V₂²)[1 − sin²θ R*/(2(1 + R*))].
    ///
    /// # Domain
    /// ν ∈ [0, 1), w ∈ (0, 1e75].
    pub fn pressure_per_lambda(&self, nu: f64, w: f64) -> Result<f64, BoundaryError> {
        if !(nu.is_finite() && (0.0..1.0).contains(&nu)) {
            return Err(BoundaryError::OutOfRange {
                name: "nu",
                value: nu,
                range: "[0, 1)",
            });
        }
        Ok(0.5 * (1.0 + self.e_w()) * nu * self.normal_factor(w)?)
    }

    /// The shielding factor λ that makes M₂ equal a given pressure P, eq. (4.19).
    ///
    /// # Domain
    /// ν ∈ (0, 1), w ∈ (0, 1e75], P ≥ 0 finite.
    pub fn lambda_from_pressure(&self, nu: f64, w: f64, p: f64) -> Result<f64, BoundaryError> {
        if nu.is_nan() || nu <= 0.0 {
            return Err(BoundaryError::OutOfRange {
                name: "nu",
                value: nu,
                range: "(0, 1)",
            });
        }
        if !(p.is_finite() && p >= 0.0) {
            return Err(BoundaryError::OutOfRange {
                name: "P",
                value: p,
                range: "[0, inf)",
            });
        }
        finite_out("lambda", p / self.pressure_per_lambda(nu, w)?)
    }

    /// The slip v = v₁/a from the tangential momentum balance M₁ = P₁₂ = −S, eq. (4.20)
    /// corrected (last factor 1), with λ eliminated by (4.19) and u' by (4.13):
    ///
    /// −(√2 v/π^{3/2}) ⟨√(w² + b) 𝔗₁₁⟩ = (sin²θ/2) B₁₂
    ///   + (√2/π^{3/2}) σ̄ u' ⟨√(w² + b)[𝔗₁₁ − Y cos²ξ/sin²θ] − (σA/(4σ̄)) w sin²θ⟩
    ///   + (S/P)(w² + V₂²)[1 − sin²θ R*/(2(1 + R*))],
    ///
    /// with 𝔗₁₁ = cos²ξ t_tan/sin²θ (3.25) and ⟨·⟩ = ∫₀^{2π} dξ (this is the printed equation
    /// times α², so B₁₂ = α²b₁₂ and √(Ω² + b*) → √(w² + b)).
    ///
    /// # Domain
    /// `co` at 0 < ν < ν_m (A(ν) diverges at ν = 0); w ∈ (0, 1e75]; S/P finite.
    pub fn slip_from_tangential_balance(
        &self,
        co: &Coefficients,
        w: f64,
        stress_ratio: f64,
    ) -> Result<f64, BoundaryError> {
        let w = check_w(w)?;
        let sp = check_finite("S/P", stress_ratio)?;
        let a = co.a()?.value;
        let du = co.du_dy(w, sp)?;
        let s = self.xi_sums(w * w)?;
        let c_m = self.c_m();
        let s2 = self.s2();
        let sb = self.sigma_bar();
        let b12 = self.vibration().b()[0][1];
        let lhs_coef = c_m * s.a1;
        // ⟨(σA/(4σ̄)) w sin²θ⟩ = 2π σA w sin²θ/(4σ̄), times σ̄ √2/π^{3/2}.
        let grad = du * (c_m * sb * (s.a1 - s.y1) - 0.5 * std::f64::consts::SQRT_2 / SQRT_PI * a * w * s2);
        let rhs = 0.5 * s2 * b12 + grad + sp * self.normal_factor(w)?;
        finite_out("v", -rhs / lhs_coef)
    }

    /// w' = dw/dY at the wall from the energy balance M·v + F − D = Q·N, eq. (4.22) corrected
    /// (no leading minus), written in w:
    ///
    /// √(π/2)(1 + e_w)(w² + V₂²)^{1/2} sin²θ [1 − sin²θR*/(2(1+R*))]/2 · {(S/P)v − 2𝓜w'/(𝔽√π)}
    ///   = (1 + e_w)/π ⟨(1+R)^{−1/2}[½((w² + b)/4 − b)J − (w² + b)K/4]⟩
    ///   − (1 − e_w²)(w² + V₂²)/(16π) ⟨(𝓗 + 3I)/(1 + R)^{3/2}⟩.
    ///
    /// The two ⟨·⟩ are evaluated through their identities with t_tan, t_norm (module docs of
    /// [`crate::bumpy`]), which have no cancellation.
    ///
    /// # Domain
    /// `co` at 0 ≤ ν < ν_m; w ∈ (0, 1e75]; v and S/P finite.
    pub fn dw_dy_from_energy_balance(
        &self,
        co: &Coefficients,
        w: f64,
        slip: f64,
        stress_ratio: f64,
    ) -> Result<f64, BoundaryError> {
        let w = check_w(w)?;
        let v = check_finite("v", slip)?;
        let sp = check_finite("S/P", stress_ratio)?;
        let s = self.xi_sums(w * w)?;
        let e_w = self.e_w();
        let v2 = self.vibration().b()[1][1];
        let root = (w * w + v2).sqrt();
        let pi = std::f64::consts::PI;
        // ⟨(1+R)^{-1/2}[…]⟩ = f/√(w²+V₂²),  ⟨(𝓗+3I)(1+R)^{-3/2}⟩ = 8d/(w²+V₂²)^{3/2}.
        let rhs = ((1.0 + e_w) * s.f - 0.5 * (1.0 - e_w * e_w) * s.d) / (pi * root);
        let lhs_coef = SQRT_PI_OVER_2 * (1.0 + e_w) * self.normal_factor(w)? / root * self.s2() / 2.0;
        // 𝔽/𝓜 = (G𝔽)G/(G²𝓜), finite on [0, ν_m).
        let f_over_m = co.g_f().value * co.g().value / co.g2_m().value;
        let w_prime = 0.5 * SQRT_PI * f_over_m * (sp * v - rhs / lhs_coef);
        finite_out("w'", w_prime)
    }
}
