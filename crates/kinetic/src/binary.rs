//! The binary-mixture closure of Chapter 7 (§7.1): the simple dense theory of Jenkins and
//! Mancini for two species of smooth inelastic spheres, A (diameter σ_A, the unit of length)
//! and B (diameter σ_B = r σ_A), of equal material density.
//!
//! # Scaling (as in §7.1)
//! Number densities are scaled by the volume of an A particle: n_i = η_i πσ_A³/6, so the
//! solid fractions are ν_A = n_A and ν_B = r³n_B (7.5). The mixture temperature T (5.10) is
//! scaled by m_A a² with a = √(gσ_A), lengths by σ_A (Y = x₂/σ_A), the pressure by ρ_p a², the
//! energy flux by ρ_p a³ and the dissipation by ρ_p a³/σ_A; so g̃ = 1 in (7.2).
//!
//! # The relations
//! * K_ik = (1 + e_ik)/4 · g_ik (r_i + r_k)³ n_i n_k, eq. (7.4);
//! * g_ik = 1/(1 − ν) + 3c_ik ξ/(1 − ν)² + 2c_ik² ξ²/(1 − ν)³, c_ik = r_ir_k/(r_i + r_k),
//!   ξ = n_A + r²n_B, eq. (7.6) with the sign of its first term corrected (the
//!   Boublík–Mansoori–Carnahan–Starling–Leland contact values; g → 1 as ν → 0, and for one
//!   species g = (1 − ν/2)/(1 − ν)³, Carnahan–Starling);
//! * P = (n_A + n_B + K_AA + 2K_AB + K_BB)T, eq. (7.7), and the partial pressures
//!   P_A = (n_A + K_AA + K_AB)T, P_B = (n_B + K_AB + K_BB)T whose sum it is (7.3);
//! * k = [K_AA + 2K_AB((1 + r)/(1 + r³))(2r³/(1 + r³))^{1/2} + K_BB/r^{1/2}]T^{1/2}/√π,
//!   eq. (7.20) **corrected** (printed K_BB/r^{5/2}; `docs/errata.md`);
//! * Γ = (6/√π)[K_AA(1 − e_AA) + 2K_AB(1 − e_AB)((2 + 2r³)/r³)^{1/2}/(1 + r)
//!   + K_BB(1 − e_BB)/r^{5/2}]T^{3/2}, eq. (7.21).
//!
//! # The column's slopes
//! The momentum balance of the mixture (7.2), P' = −ν, and Fick's law (7.3) determine n_A' and
//! n_B' given T'. The text writes them as (7.8)–(7.17) ([`BinaryCoefficients::chi`],
//! [`BinaryCoefficients::beta`]); [`BinaryCoefficients::log_slopes`] solves the equivalent
//! species balances P_A' = −ν_A + f, P_B' = −ν_B − f, with the interaction force
//! f = −T K_AB[((1 − r³)/(1 + r³))(ln T)' + (ln n_B/n_A)'] that (7.3) defines, for
//! (ln n_A)', (ln n_B)' divided through by n_i T: every coefficient is then finite as n_A or
//! n_B → 0, where (7.16)–(7.17) would divide differences of O(1) terms by a vanishing n_i.
//!
//! Label invariance: a column of B alone is the one-species theory in B's own units (n = ν_B,
//! T/r⁴, lengths σ_B); tested, and it is what fixes the erratum in (7.20).

use crate::error::{KineticError, check_closed, check_finite, finite};

/// 1/√π.
const INV_SQRT_PI: f64 = 0.564_189_583_547_756_3;

/// Largest admissible size ratio r = σ_B/σ_A (and 1/smallest).
pub const SIZE_RATIO_LIMIT: f64 = 1e3;

/// The Jenkins–Mancini binary closure (§7.1) for size ratio r = σ_B/σ_A and the restitution
/// coefficients e_AA, e_AB, e_BB of the three kinds of collision, validated at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JenkinsMancini {
    r: f64,
    /// (1 + e_ik)/4 · (r_i + r_k)³ for AA, AB, BB.
    a: [f64; 3],
    /// 1 − e_ik for AA, AB, BB.
    one_minus_e: [f64; 3],
    /// c_ik = r_ir_k/(r_i + r_k) for AA, AB, BB.
    c: [f64; 3],
    /// The conductivity's weights of K_AA, K_AB, K_BB in (7.20) corrected.
    kw: [f64; 3],
    /// The dissipation's weights of K_ik(1 − e_ik) in (7.21).
    gw: [f64; 3],
    /// (1 − r³)/(1 + r³), the thermal-diffusion factor of (7.3).
    theta: f64,
}

/// Pair indices: AA, AB, BB.
const AA: usize = 0;
const AB: usize = 1;
const BB: usize = 2;

fn check_e(name: &'static str, e: f64) -> Result<f64, KineticError> {
    if e.is_finite() && e > 0.0 && e <= 1.0 {
        Ok(e)
    } else {
        Err(KineticError::OutOfRange {
            name,
            value: e,
            range: "(0, 1]",
        })
    }
}

impl JenkinsMancini {
    /// The closure for size ratio `r` ∈ [1e-3, 1e3] and restitutions e_AA, e_AB, e_BB ∈ (0, 1].
    /// (The text takes B larger and e_AB = (e_AA + e_BB)/2, §7.3; neither is required here.)
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] naming `r`, `e_AA`, `e_AB` or `e_BB`.
    pub fn new(r: f64, e_aa: f64, e_ab: f64, e_bb: f64) -> Result<Self, KineticError> {
        check_closed("r", r, 1.0 / SIZE_RATIO_LIMIT, SIZE_RATIO_LIMIT, "[1e-3, 1e3]")?;
        let e = [
            check_e("e_AA", e_aa)?,
            check_e("e_AB", e_ab)?,
            check_e("e_BB", e_bb)?,
        ];
        let r3 = r * r * r;
        let sum = [2.0, 1.0 + r, 2.0 * r];
        let a = std::array::from_fn(|i| 0.25 * (1.0 + e[i]) * sum[i] * sum[i] * sum[i]);
        let c = [0.5, r / (1.0 + r), 0.5 * r];
        let kw = [
            1.0,
            2.0 * (1.0 + r) / (1.0 + r3) * (2.0 * r3 / (1.0 + r3)).sqrt(),
            1.0 / r.sqrt(),
        ];
        let gw = [
            1.0,
            2.0 * ((2.0 + 2.0 * r3) / r3).sqrt() / (1.0 + r),
            1.0 / (r * r * r.sqrt()),
        ];
        Ok(Self {
            r,
            a,
            one_minus_e: e.map(|v| 1.0 - v),
            c,
            kw,
            gw,
            theta: (1.0 - r3) / (1.0 + r3),
        })
    }

    /// The size ratio r = σ_B/σ_A.
    #[must_use]
    pub fn size_ratio(&self) -> f64 {
        self.r
    }

    /// The thermal-diffusion factor (1 − r³)/(1 + r³) of Fick's law (7.3).
    #[must_use]
    pub fn thermal_diffusion_factor(&self) -> f64 {
        self.theta
    }

    /// The mixture's solid fraction ν = n_A + r³n_B, eq. (7.5) (unchecked).
    #[must_use]
    pub fn solid_fraction(&self, n_a: f64, n_b: f64) -> f64 {
        n_a + self.r * self.r * self.r * n_b
    }

    /// Every coefficient of §7.1 and its derivatives with respect to n_A, n_B at the number
    /// densities n_A, n_B ≥ 0 with ν = n_A + r³n_B < 1 (either may be 0; both 0 is the
    /// empty limit, where only the ratios of the log-slopes are undefined).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`n_A`, `n_B`, or `nu` for ν ≥ 1).
    pub fn eval(&self, n_a: f64, n_b: f64) -> Result<BinaryCoefficients, KineticError> {
        let n_a = check_closed("n_A", n_a, 0.0, f64::INFINITY, "[0, inf), finite")?;
        let n_b = check_closed("n_B", n_b, 0.0, f64::INFINITY, "[0, inf), finite")?;
        let r = self.r;
        let r2 = r * r;
        let nu = n_a + r2 * r * n_b;
        let gap = 1.0 - nu;
        if gap <= 0.0 || gap.is_nan() {
            return Err(KineticError::OutOfRange {
                name: "nu",
                value: nu,
                range: "[0, 1): nu = n_A + r^3 n_B",
            });
        }
        let xi = n_a + r2 * n_b;
        let ig = 1.0 / gap;
        let mut g = [0.0; 3];
        let mut dg = [[0.0; 2]; 3];
        for (i, &c) in self.c.iter().enumerate() {
            let cx = c * xi * ig;
            g[i] = ig * (1.0 + 3.0 * cx + 2.0 * cx * cx);
            // ∂g/∂ν at fixed ξ and ∂g/∂ξ at fixed ν; ∂ν/∂n = (1, r³), ∂ξ/∂n = (1, r²).
            let dg_dnu = ig * ig * (1.0 + 6.0 * cx + 6.0 * cx * cx);
            let dg_dxi = ig * ig * c * (3.0 + 4.0 * cx);
            dg[i] = [dg_dnu + dg_dxi, r2 * r * dg_dnu + r2 * dg_dxi];
        }
        let n = [n_a, n_b];
        // n_i n_k and its derivatives for AA, AB, BB.
        let nn = [n_a * n_a, n_a * n_b, n_b * n_b];
        let dnn = [[2.0 * n_a, 0.0], [n_b, n_a], [0.0, 2.0 * n_b]];
        let mut k = [0.0; 3];
        let mut dk = [[0.0; 2]; 3];
        for i in 0..3 {
            k[i] = self.a[i] * g[i] * nn[i];
            for j in 0..2 {
                dk[i][j] = self.a[i] * (dg[i][j] * nn[i] + g[i] * dnn[i][j]);
            }
        }
        // K_AA/n_A, K_AB/n_A, K_AB/n_B, K_BB/n_B without dividing by a vanishing n.
        let k_over = [
            self.a[AA] * g[AA] * n_a,
            self.a[AB] * g[AB] * n_b,
            self.a[AB] * g[AB] * n_a,
            self.a[BB] * g[BB] * n_b,
        ];
        Ok(BinaryCoefficients {
            closure: *self,
            n,
            nu,
            g,
            dg,
            k,
            dk,
            k_over,
        })
    }
}

/// The §7.1 coefficients at one composition (n_A, n_B), from [`JenkinsMancini::eval`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinaryCoefficients {
    closure: JenkinsMancini,
    n: [f64; 2],
    nu: f64,
    g: [f64; 3],
    /// ∂g_ik/∂n_j.
    dg: [[f64; 2]; 3],
    k: [f64; 3],
    /// ∂K_ik/∂n_j.
    dk: [[f64; 2]; 3],
    /// K_AA/n_A, K_AB/n_A, K_AB/n_B, K_BB/n_B.
    k_over: [f64; 4],
}

fn check_t(t: f64) -> Result<f64, KineticError> {
    if t.is_finite() && t > 0.0 {
        Ok(t)
    } else {
        Err(KineticError::OutOfRange {
            name: "T",
            value: t,
            range: "(0, inf), finite",
        })
    }
}

impl BinaryCoefficients {
    /// (n_A, n_B).
    #[must_use]
    pub fn number_densities(&self) -> [f64; 2] {
        self.n
    }

    /// The solid fractions (ν_A, ν_B) = (n_A, r³n_B).
    #[must_use]
    pub fn solid_fractions(&self) -> [f64; 2] {
        let r = self.closure.r;
        [self.n[0], r * r * r * self.n[1]]
    }

    /// The mixture's solid fraction ν, eq. (7.5).
    #[must_use]
    pub fn solid_fraction(&self) -> f64 {
        self.nu
    }

    /// The contact values (g_AA, g_AB, g_BB), eq. (7.6) corrected.
    #[must_use]
    pub fn contact_values(&self) -> [f64; 3] {
        self.g
    }

    /// ∂g_ik/∂n_j for ik = AA, AB, BB and j = A, B.
    #[must_use]
    pub fn contact_value_slopes(&self) -> [[f64; 2]; 3] {
        self.dg
    }

    /// (K_AA, K_AB, K_BB), eq. (7.4).
    #[must_use]
    pub fn k(&self) -> [f64; 3] {
        self.k
    }

    /// ∂K_ik/∂n_j for ik = AA, AB, BB and j = A, B.
    #[must_use]
    pub fn k_slopes(&self) -> [[f64; 2]; 3] {
        self.dk
    }

    /// Z = P/T = n_A + n_B + K_AA + 2K_AB + K_BB, eq. (7.7).
    #[must_use]
    pub fn pressure_factor(&self) -> f64 {
        self.n[0] + self.n[1] + self.k[AA] + 2.0 * self.k[AB] + self.k[BB]
    }

    /// The normal pressure P = Z T, eq. (7.7).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`T`); [`KineticError::Overflow`] (`P`).
    pub fn pressure(&self, temperature: f64) -> Result<f64, KineticError> {
        let t = check_t(temperature)?;
        finite("P", self.pressure_factor() * t)
    }

    /// The partial pressures (P_A, P_B) = ((n_A + K_AA + K_AB)T, (n_B + K_AB + K_BB)T) whose
    /// gradients Fick's law (7.3) balances; P_A + P_B = P.
    ///
    /// # Errors
    /// As [`Self::pressure`].
    pub fn partial_pressures(&self, temperature: f64) -> Result<[f64; 2], KineticError> {
        let t = check_t(temperature)?;
        let k = &self.k;
        Ok([
            finite("P_A", (self.n[0] + k[AA] + k[AB]) * t)?,
            finite("P_B", (self.n[1] + k[AB] + k[BB]) * t)?,
        ])
    }

    /// The conductivity k, eq. (7.20) corrected (the energy flux is Q = −k T', (7.19)).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`T`); [`KineticError::Overflow`] (`k`).
    pub fn conductivity(&self, temperature: f64) -> Result<f64, KineticError> {
        let t = check_t(temperature)?;
        let w = &self.closure.kw;
        let s = w[AA] * self.k[AA] + w[AB] * self.k[AB] + w[BB] * self.k[BB];
        finite("k", INV_SQRT_PI * s * t.sqrt())
    }

    /// The collisional dissipation Γ, eq. (7.21).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`T`); [`KineticError::Overflow`] (`Gamma`).
    pub fn dissipation(&self, temperature: f64) -> Result<f64, KineticError> {
        let t = check_t(temperature)?;
        let (w, om) = (&self.closure.gw, &self.closure.one_minus_e);
        let s: f64 = (0..3).map(|i| w[i] * om[i] * self.k[i]).sum();
        finite("Gamma", 6.0 * INV_SQRT_PI * s * t * t.sqrt())
    }

    /// χ_ij of (7.9), (7.10), (7.13), (7.14) (row 1: the mixture's momentum balance; row 2:
    /// Fick's law). Row 2 divides by n_A and n_B: `None` if either is 0.
    #[must_use]
    pub fn chi(&self) -> Option<[[f64; 2]; 2]> {
        let (d, k) = (&self.dk, &self.k);
        if self.n[0] == 0.0 || self.n[1] == 0.0 {
            return None;
        }
        Some([
            [
                1.0 + d[AA][0] + 2.0 * d[AB][0] + d[BB][0],
                1.0 + d[AA][1] + 2.0 * d[AB][1] + d[BB][1],
            ],
            [
                1.0 + d[AA][0] + d[AB][0] - k[AB] / self.n[0],
                d[AA][1] + d[AB][1] + k[AB] / self.n[1],
            ],
        ])
    }

    /// β_1, β_2 of (7.11), (7.15) at T and T'.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`T`, `dT_dY`).
    pub fn beta(&self, temperature: f64, dt_dy: f64) -> Result<[f64; 2], KineticError> {
        let t = check_t(temperature)?;
        let dt = check_finite("dT_dY", dt_dy)?;
        let k = &self.k;
        let th = self.closure.theta;
        Ok([
            -(self.pressure_factor() * dt + self.nu) / t,
            -((self.n[0] + k[AA] + k[AB]) * dt + k[AB] * th * dt + self.n[0]) / t,
        ])
    }

    /// ((ln n_A)', (ln n_B)') at T and T' from the species balances (module docs; the same
    /// solution as (7.16), (7.17), divided by n_i). Finite as either n_i → 0: the log-slope of
    /// a vanishing species is that of a tracer in the other.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`T`, `dT_dY`, or `n` when both densities are 0);
    /// [`KineticError::Overflow`] (a singular system or a non-finite slope).
    pub fn log_slopes(&self, temperature: f64, dt_dy: f64) -> Result<[f64; 2], KineticError> {
        let t = check_t(temperature)?;
        let dt = check_finite("dT_dY", dt_dy)?;
        let [n_a, n_b] = self.n;
        if n_a == 0.0 && n_b == 0.0 {
            return Err(KineticError::OutOfRange {
                name: "n",
                value: 0.0,
                range: "n_A + n_B > 0",
            });
        }
        let (a, g, dg) = (&self.closure.a, &self.g, &self.dg);
        let [kaa_a, kab_a, kab_b, kbb_b] = self.k_over;
        let th = self.closure.theta;
        let r3 = self.closure.r.powi(3);
        let tl = dt / t;
        // (∂K_AA/∂n_B + ∂K_AB/∂n_B)·n_B/n_A and (∂K_BB/∂n_A + ∂K_AB/∂n_A)·n_A/n_B, expanded
        // so that nothing is divided by n.
        let cross_a = a[AA] * dg[AA][1] * n_a * n_b + a[AB] * (dg[AB][1] * n_b * n_b + g[AB] * n_b);
        let cross_b = a[BB] * dg[BB][0] * n_a * n_b + a[AB] * (dg[AB][0] * n_a * n_a + g[AB] * n_a);
        let d = &self.dk;
        let m = [
            [1.0 + d[AA][0] + d[AB][0] - kab_a, cross_a + kab_a],
            [cross_b + kab_b, 1.0 + d[BB][1] + d[AB][1] - kab_b],
        ];
        let rhs = [
            -1.0 / t - tl * (1.0 + kaa_a + kab_a + th * kab_a),
            -r3 / t - tl * (1.0 + kbb_b + kab_b - th * kab_b),
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if !(det.is_finite() && det != 0.0) {
            return Err(KineticError::Overflow {
                quantity: "Fick's-law system (singular)",
            });
        }
        let out = [
            (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det,
            (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det,
        ];
        Ok([finite("dln_nA_dY", out[0])?, finite("dln_nB_dY", out[1])?])
    }
}
