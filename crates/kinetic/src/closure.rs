//! The Jenkins–Richman closure for identical, nearly elastic, smooth spheres (§2.2).

use core::f64::consts::{PI, SQRT_2};

use crate::error::KineticError;

/// Default random-close-packing solid fraction ν_m used in the dissertation (§2.2).
pub const DEFAULT_NU_M: f64 = 0.65;

/// A value and its first derivative with respect to the solid fraction ν.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueAndSlope {
    /// The value.
    pub value: f64,
    /// Its derivative d/dν.
    pub slope: f64,
}

/// The Jenkins–Richman (1985) monosized closure with the Lun–Savage form of G, eq. (2.9),
/// validated at construction.
///
/// # Domain
/// `nu_m` ∈ (0, 1), finite; anything else is [`KineticError::OutOfRange`] with name `nu_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JenkinsRichman {
    nu_m: f64,
    /// The exponent 5ν_m/2 of eq. (2.9).
    exponent: f64,
    /// 8·(5ν_m/2) when that is an integer ≤ 64 (ν_m = 0.65 gives 13): t^{5ν_m/2} is then a
    /// product of t's integer power and square roots (`t_pow`).
    eighths: Option<u32>,
}

/// 8·`exponent` if it is an integer ≤ 64.
fn eighths_of(exponent: f64) -> Option<u32> {
    let k = 8.0 * exponent;
    (k.fract() == 0.0 && (1.0..=64.0).contains(&k)).then_some(k as u32)
}

impl Default for JenkinsRichman {
    /// ν_m = 0.65 ([`DEFAULT_NU_M`]), the value used throughout the dissertation.
    fn default() -> Self {
        Self::from_nu_m(DEFAULT_NU_M)
    }
}

impl JenkinsRichman {
    /// The closure with maximum solid fraction `nu_m`, eq. (2.9).
    ///
    /// # Domain
    /// 0 < `nu_m` < 1.
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`nu_m`) for NaN, ±∞ or a value outside (0, 1).
    pub fn new(nu_m: f64) -> Result<Self, KineticError> {
        if nu_m.is_finite() && nu_m > 0.0 && nu_m < 1.0 {
            Ok(Self::from_nu_m(nu_m))
        } else {
            Err(KineticError::OutOfRange {
                name: "nu_m",
                value: nu_m,
                range: "(0, 1)",
            })
        }
    }

    fn from_nu_m(nu_m: f64) -> Self {
        let exponent = 2.5 * nu_m;
        Self {
            nu_m,
            exponent,
            eighths: eighths_of(exponent),
        }
    }

    /// t^{5ν_m/2} = 1/g₀ at t = 1 − ν/ν_m, eq. (2.9). Where 5ν_m/2 = k/8 (the dissertation's
    /// ν_m = 0.65 gives 13/8): t^{⌊k/8⌋} times the square roots t^{1/2}, t^{1/4}, t^{1/8} the
    /// binary digits of k mod 8 select — correctly rounded operations, so a few ulps at every
    /// t, and several times cheaper than `powf` (tested against it); else `powf`.
    #[inline(always)]
    fn t_pow(&self, t: f64) -> f64 {
        match self.eighths {
            Some(k) => {
                let s1 = t.sqrt();
                let s2 = s1.sqrt();
                let s3 = s2.sqrt();
                let mut v = t.powi((k / 8) as i32);
                for (bit, root) in [(4, s1), (2, s2), (1, s3)] {
                    if (k % 8) & bit != 0 {
                        v *= root;
                    }
                }
                v
            }
            None => t.powf(self.exponent),
        }
    }

    /// The maximum solid fraction ν_m.
    #[must_use]
    pub fn nu_m(&self) -> f64 {
        self.nu_m
    }

    /// Every closure coefficient of §2.2, §3.2 and §4.1 and its ν-derivative at solid
    /// fraction `nu`: one power t^{5ν_m/2} (`powf`, or three square roots for ν_m = 0.65), a
    /// handful of divisions, no allocation.
    ///
    /// # Formula
    /// With t = 1 − ν/ν_m, g₀ = t^{−5ν_m/2} and G = ν g₀ (2.9):
    /// G' = g₀ (1 + 5ν/(2t)), G'' = (5 g₀/(2t)) (1 + 5ν/(2t) + 1/t).
    ///
    /// # Domain
    /// 0 ≤ `nu` < ν_m (−0.0 is taken as 0). At ν = 0, G = 0 and 𝔽, E, 𝓜, A are infinite:
    /// see [`Coefficients::f`].
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`nu`) for NaN, ±∞ or a value outside [0, ν_m).
    ///
    /// Inlined so that a caller needing only some coefficients (the column's right-hand side)
    /// lets the compiler drop the rest (10 % of a shot's instructions).
    #[inline(always)]
    pub fn eval(&self, nu: f64) -> Result<Coefficients, KineticError> {
        if !(nu.is_finite() && nu >= 0.0 && nu < self.nu_m) {
            return Err(KineticError::OutOfRange {
                name: "nu",
                value: nu,
                range: "[0, nu_m)",
            });
        }
        let nu = nu + 0.0;
        // ν_m − ν is exact for ν ≥ ν_m/2 (Sterbenz), so t keeps full relative accuracy next to
        // the packing singularity; ν < ν_m makes it ≥ about 2⁻⁵³, hence g₀ ≤ about 1e40.
        let t = (self.nu_m - nu) / self.nu_m;
        Ok(self.coefficients(nu, t, self.t_pow(t)))
    }

    /// ν and ν_m − ν at the logit x = ln(ν/(ν_m − ν)) (the state of a column integrated from
    /// a dilute free surface to packing, where ν and ν_m − ν both span many decades): one
    /// exponential, of −|x| (it never overflows), and both results to full relative accuracy.
    /// ±∞ give (ν_m, 0) and (0, ν_m); NaN gives NaN.
    #[must_use]
    #[inline]
    pub fn from_logit(&self, x: f64) -> (f64, f64) {
        let (nu, gap, _) = self.logit_parts(x);
        (nu, gap)
    }

    /// ν, ν_m − ν and e^{−|x|} at the logit x ([`Self::from_logit`] keeps the first two).
    #[inline(always)]
    fn logit_parts(&self, x: f64) -> (f64, f64, f64) {
        let e = (-x.abs()).exp();
        let big = self.nu_m / (1.0 + e);
        let small = big * e;
        if x >= 0.0 {
            (big, small, e)
        } else {
            (small, big, e)
        }
    }

    /// [`Self::eval`] at the logit x = ln(ν/(ν_m − ν)) ([`Self::from_logit`]), with t = 1 − ν/ν_m
    /// from the exact gap. For ν_m = 0.65, t^{13/8} by square roots as in [`Self::eval`];
    /// otherwise without `powf`: ln t = −(max(x, 0) + ln(1 + e^{−|x|})) is exact to rounding
    /// for every x, so 1/g₀ = exp((5ν_m/2)·ln t) costs an `ln_1p` and an `exp` (together about
    /// half a `powf`) and agrees with t^{5ν_m/2} to a few ulps per unit of (5ν_m/2)|ln t|
    /// (tested).
    ///
    /// # Errors
    /// [`KineticError::OutOfRange`] (`x`) for NaN, ±∞ or an x so large that ν rounds to ν_m
    /// (above about 36.7).
    #[inline(always)]
    pub fn eval_logit(&self, x: f64) -> Result<Coefficients, KineticError> {
        // e is kept for ln t (`exp` is not a pure function to the compiler, so a second call
        // would not be merged).
        let (nu, gap, e) = self.logit_parts(x);
        if !(x.is_finite() && gap > 0.0 && nu < self.nu_m) {
            return Err(KineticError::OutOfRange {
                name: "x",
                value: x,
                range: "finite, with nu = nu_m/(1 + e^-x) < nu_m",
            });
        }
        let t = gap / self.nu_m;
        let inv_g0 = if self.eighths.is_some() {
            self.t_pow(t)
        } else {
            let ln_t = -(x.max(0.0) + e.ln_1p());
            (self.exponent * ln_t).exp()
        };
        Ok(self.coefficients(nu, t, inv_g0))
    }

    /// The coefficients at ν from t = 1 − ν/ν_m and 1/g₀ = t^{5ν_m/2}.
    #[inline(always)]
    fn coefficients(&self, nu: f64, t: f64, inv_g0: f64) -> Coefficients {
        let inv_t = 1.0 / t;
        let g0 = 1.0 / inv_g0;
        let g = nu * g0;
        // a = ν G'/G = 1 + 5ν/(2t); d(ν/t)/dν = 1/t².
        let a = 1.0 + 2.5 * nu * inv_t;
        let da = 2.5 * inv_t * inv_t;
        let dg = g0 * a;
        let dg0 = 2.5 * g0 * inv_t;
        let d2g = dg0 * (a + inv_t);

        let ge = g + 0.625;
        let gm = g + 5.0 / 12.0;
        let g2_e = g * g + PI / 12.0 * ge * ge;
        let dg2_e = (2.0 * g + PI / 6.0 * ge) * dg;
        let dg2_m_dg = 2.0 * g + 9.0 * PI / 16.0 * gm;
        let g2_m = g * g + 9.0 * PI / 32.0 * gm * gm;
        let dg2_m = dg2_m_dg * dg;

        // h of eq. (4.11) rewritten without 1/G: multiplying numerator and denominator by ν,
        //   h = a·B(G) / (2c),  c = 1 + 4νG'/(4G+1),
        //   B(G) = (15π/64)(G + 5/12)/(G²𝓜) − 1/(4G+1),
        // which is finite at ν = 0 (B = 1, a = c = 1, h = 1/2) with no cancellation there.
        let inv_p = 1.0 / (4.0 * g + 1.0);
        let inv_g2_m = 1.0 / g2_m;
        let k15 = 15.0 * PI / 64.0;
        let b = k15 * gm * inv_g2_m - inv_p;
        let db_dg = k15 * inv_g2_m * (1.0 - gm * dg2_m_dg * inv_g2_m) + 4.0 * inv_p * inv_p;
        let db = db_dg * dg;
        let x = 4.0 * nu * dg * inv_p;
        let c = 1.0 + x;
        let dc = 4.0 * (dg + nu * d2g) * inv_p - 4.0 * x * dg * inv_p;
        let inv_c = 1.0 / c;
        let h = 0.5 * a * b * inv_c;
        let dh = (0.5 * (da * b + a * db) - h * dc) * inv_c;

        Coefficients {
            nu,
            t,
            inv_g0,
            g0,
            dg0,
            g,
            dg,
            d2g,
            g2_e,
            dg2_e,
            g2_m,
            dg2_m,
            h,
            dh,
        }
    }
}

/// The closure coefficients at one solid fraction, from [`JenkinsRichman::eval`].
///
/// Holds G, its derivatives, the products G𝔽, G²E, G²𝓜, G·A (finite on all of [0, ν_m)) and
/// h. 𝔽, E, 𝓜 and A themselves grow like 1/G or 1/G² as ν → 0 and are infinite at ν = 0, so
/// their accessors return a `Result`; the dimensionless constitutive relations
/// (see the methods in `relations`) are written with the finite products and are total.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    pub(crate) nu: f64,
    /// 1 − ν/ν_m.
    pub(crate) t: f64,
    /// ν/G = 1/g₀ = (1 − ν/ν_m)^{5ν_m/2}, finite and = 1 at ν = 0.
    pub(crate) inv_g0: f64,
    pub(crate) g0: f64,
    pub(crate) dg0: f64,
    pub(crate) g: f64,
    pub(crate) dg: f64,
    pub(crate) d2g: f64,
    pub(crate) g2_e: f64,
    pub(crate) dg2_e: f64,
    pub(crate) g2_m: f64,
    pub(crate) dg2_m: f64,
    pub(crate) h: f64,
    pub(crate) dh: f64,
}

/// 1/(12√2), the constant of A in eq. (3.12).
const A_COEF: f64 = PI / (12.0 * SQRT_2);

impl Coefficients {
    /// The solid fraction ν.
    #[must_use]
    #[inline]
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// t = 1 − ν/ν_m, the relative distance from packing (full relative accuracy next to
    /// packing).
    #[must_use]
    #[inline]
    pub fn t(&self) -> f64 {
        self.t
    }

    /// G(ν) = ν/(1 − ν/ν_m)^{5ν_m/2} and dG/dν (the dG/dν of eq. (4.12)), eq. (2.9).
    #[must_use]
    #[inline]
    pub fn g(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.g,
            slope: self.dg,
        }
    }

    /// d²G/dν², used by dh/dν.
    #[must_use]
    #[inline]
    pub fn d2g(&self) -> f64 {
        self.d2g
    }

    /// The radial distribution function at contact g₀ = G/ν = (1 − ν/ν_m)^{−5ν_m/2}
    /// (Lun & Savage) and its slope, §2.2; g₀(0) = 1, g₀'(0) = 5/2.
    #[must_use]
    #[inline]
    pub fn g0(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.g0,
            slope: self.dg0,
        }
    }

    /// G𝔽 = G + 1/4, finite on [0, ν_m); eqs. (2.10), (4.4).
    #[must_use]
    #[inline]
    pub fn g_f(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.g + 0.25,
            slope: self.dg,
        }
    }

    /// G²E = G² + π(G + 5/8)²/12, finite on [0, ν_m); eq. (2.10).
    #[must_use]
    #[inline]
    pub fn g2_e(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.g2_e,
            slope: self.dg2_e,
        }
    }

    /// G²𝓜 = G² + 9π(G + 5/12)²/32, finite on [0, ν_m); eq. (2.11).
    #[must_use]
    #[inline]
    pub fn g2_m(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.g2_m,
            slope: self.dg2_m,
        }
    }

    /// G·A = π(G + 5/8)/(12√2), finite on [0, ν_m); eq. (3.12) in the reading
    /// A = π[1 + 5/(8G)]/(12√2) (see docs/parts/kinetic.md).
    #[must_use]
    #[inline]
    pub fn g_a(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: A_COEF * (self.g + 0.625),
            slope: A_COEF * self.dg,
        }
    }

    /// 𝔽(ν) = 1 + 1/(4G) and d𝔽/dν = −G'/(4G²), eq. (2.10).
    ///
    /// # Errors
    /// [`KineticError::Divergent`] where 𝔽 or its slope is not representable: at ν = 0
    /// (G = 0) and, for the slope, below ν ≈ 1e-154 (G² underflows).
    pub fn f(&self) -> Result<ValueAndSlope, KineticError> {
        let g = self.g;
        let value = 1.0 + 0.25 / g;
        let slope = -0.25 * self.dg / (g * g);
        self.divergent_check("F", "G*F = G + 1/4 (Coefficients::g_f)", value, slope)
    }

    /// E(ν) = 1 + π[1 + 5/(8G)]²/12 and dE/dν = −(5π/48)[1 + 5/(8G)] G'/G², eq. (2.10).
    ///
    /// # Errors
    /// [`KineticError::Divergent`] at ν = 0 and wherever E or its slope overflows.
    pub fn e(&self) -> Result<ValueAndSlope, KineticError> {
        let g = self.g;
        let x = 1.0 + 0.625 / g;
        let value = 1.0 + PI / 12.0 * x * x;
        let slope = -(5.0 * PI / 48.0) * x * self.dg / (g * g);
        self.divergent_check("E", "G^2*E (Coefficients::g2_e)", value, slope)
    }

    /// 𝓜(ν) = 1 + 9π[1 + 5/(12G)]²/32 and d𝓜/dν = −(15π/64)[1 + 5/(12G)] G'/G², eq. (2.11).
    ///
    /// # Errors
    /// [`KineticError::Divergent`] at ν = 0 and wherever 𝓜 or its slope overflows.
    pub fn m(&self) -> Result<ValueAndSlope, KineticError> {
        let g = self.g;
        let y = 1.0 + 5.0 / (12.0 * g);
        let value = 1.0 + 9.0 * PI / 32.0 * y * y;
        let slope = -(15.0 * PI / 64.0) * y * self.dg / (g * g);
        self.divergent_check("M", "G^2*M (Coefficients::g2_m)", value, slope)
    }

    /// A(ν) = π[1 + 5/(8G)]/(12√2) and dA/dν = −5πG'/(96√2 G²), eq. (3.12) as corrected
    /// (the reading consistent with E of eq. (2.10); see docs/parts/kinetic.md).
    ///
    /// # Errors
    /// [`KineticError::Divergent`] at ν = 0 and wherever A or its slope overflows.
    pub fn a(&self) -> Result<ValueAndSlope, KineticError> {
        let g = self.g;
        let value = A_COEF * (1.0 + 0.625 / g);
        let slope = -A_COEF * 0.625 * self.dg / (g * g);
        self.divergent_check("A", "G*A (Coefficients::g_a)", value, slope)
    }

    /// h(ν) of eq. (4.11) and dh/dν.
    ///
    /// # Formula
    /// h = −(ln(𝓜/𝔽))' / (2 (ln(νG𝔽))'), evaluated as a·B(G)/(2c) with a = νG'/G,
    /// c = 1 + 4νG'/(4G+1) and B = (15π/64)(G + 5/12)/(G²𝓜) − 1/(4G+1), which is finite at
    /// ν = 0: h(ν) = 1/2 − (23/20)ν + O(ν²).
    #[must_use]
    #[inline]
    pub fn h(&self) -> ValueAndSlope {
        ValueAndSlope {
            value: self.h,
            slope: self.dh,
        }
    }

    /// 1/𝓜 = G²/(G²𝓜), finite (and 0 at ν = 0); used in eqs. (4.10), (6.29).
    #[must_use]
    #[inline]
    pub fn inv_m(&self) -> f64 {
        self.g * self.g / self.g2_m
    }

    fn divergent_check(
        &self,
        quantity: &'static str,
        finite: &'static str,
        value: f64,
        slope: f64,
    ) -> Result<ValueAndSlope, KineticError> {
        if value.is_finite() && slope.is_finite() {
            Ok(ValueAndSlope { value, slope })
        } else {
            Err(KineticError::Divergent {
                quantity,
                nu: self.nu,
                finite,
            })
        }
    }
}
