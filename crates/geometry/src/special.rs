//! The bumpy-wall cap functions I, J, K, 𝓗, X, Y and the 𝔗 coefficients, eqs. (3.19)–(3.22),
//! (3.25), (3.27), (3.28), (3.32).
//!
//! All of them are φ-integrals over the accessible cap `φ ∈ [0, θ]` of a boundary hemisphere.
//! With `x = cos φ`, `c = cos θ` and `k·𝓑·k ∝ 1 + R x²` (R from eq. (3.19)) they are
//! combinations of
//!
//! ```text
//! Q(p, m) = ∫_c^1 (1 + R x²)^p x^m dx ,
//! ```
//!
//! namely (derived and tested, see `docs/parts/special.md`)
//!
//! | function | Q-identity |
//! |---|---|
//! | I, eq. (3.22) | `Q(−1/2, 0)` |
//! | J, eq. (3.21) | `−2 Q(1/2, 0)` |
//! | K, eq. (3.20) | `−Q(1/2, 0) − 4R Q(1/2, 2)` = `3 Q(1/2,0) − 4 Q(3/2,0)` |
//! | 𝓗, eq. (3.32) corrected | `8 Q(3/2, 0) − 3 I` |
//! | X, eq. (3.27) | `−2 Q(1/2, 3)` |
//! | Y, eq. (3.28) | `2 Q(1/2, 1) − 2 Q(1/2, 3)` |
//! | `t_tan = [K − (1+4R)J/2]/(2R)`, eq. (3.25) | `2 [Q(1/2, 0) − Q(1/2, 2)]` |
//! | `t_norm = (J − 2K)/(4R)`, eq. (3.25) | `2 Q(1/2, 2)` |
//!
//! Every integrand except those of K and 𝓗 has one sign, so these six are evaluated to full
//! relative accuracy on the whole domain `R ∈ (−1, 1e200]`, `θ ∈ (0, π/2]`; K and 𝓗 change
//! sign for `R < 0` and are accurate relative to `max(|f|, scale)` with the scales
//! [`CapFunctions::k_scale`], [`CapFunctions::h_scale`].
//!
//! # Method
//! [`Cap::functions`] picks, per call, the cheapest of three exact-to-round-off evaluations
//! (see [`Method`]): fixed 16-point Gauss–Legendre in `x` when the branch point of
//! `√(1 + R x²)` is far from `[c, 1]` (this covers small `|R|` — the removable singularities of
//! the printed `1/R`, `1/R²` forms — and small caps `θ → 0`); rearranged closed forms without
//! cancellation for large caps; and 16-point Gauss–Legendre in the angle
//! `t = asin(√−R x)` (where every integrand is a trigonometric polynomial, hence entire) for
//! `R → −1` with small caps, where `1 + R x²` nearly vanishes at `x = 1`.
//!
//! # Errata
//! The printed (3.32) has `(5 − 2R cos²θ)`; the defining integral (the lowest-order D of
//! eq. (3.16)) gives `(5 + 2R cos²θ)`. As printed, 𝓗 does not vanish as θ → 0.

use crate::GeometryError;
use crate::quad;

/// Largest accepted `R`: K and 𝓗 grow like `R^{3/2}` and would overflow `f64` beyond ~1e205.
pub const R_MAX: f64 = 1e200;

/// 16-point Gauss–Legendre nodes on `[−1, 1]` (positive half) and weights.
const GL16_X: [f64; 8] = [
    0.095_012_509_837_637_44,
    0.281_603_550_779_258_9,
    0.458_016_777_657_227_4,
    0.617_876_244_402_643_7,
    0.755_404_408_355_003,
    0.865_631_202_387_831_8,
    0.944_575_023_073_232_6,
    0.989_400_934_991_649_9,
];
const GL16_W: [f64; 8] = [
    0.189_450_610_455_068_5,
    0.182_603_415_044_923_6,
    0.169_156_519_395_002_5,
    0.149_595_988_816_576_7,
    0.124_628_971_255_533_9,
    0.095_158_511_682_492_78,
    0.062_253_523_938_647_89,
    0.027_152_459_411_754_09,
];
const N: usize = 16;

/// Node `i` of the 16-point rule as `(ξ_i, w_i)`, ascending in ξ.
#[inline]
fn gl16(i: usize) -> (f64, f64) {
    if i < 8 {
        (-GL16_X[7 - i], GL16_W[7 - i])
    } else {
        (GL16_X[i - 8], GL16_W[i - 8])
    }
}

/// Bernstein-ellipse parameter below which the x-rule is not trusted: the 16-point error
/// falls like ρ^{−32}; ρ = 3.5 gives ≈ 4e−18 times the integrand's size on the ellipse.
const RHO_MIN: f64 = 3.5;

/// For `R < 0`, the angle rule is used instead of the closed forms when the angular width Δ
/// of the cap (in `t = asin(√−R x)`) is below this (closed forms lose ~ε/Δ² there).
const DELTA_CLOSED: f64 = 0.6;

/// Below this `|ζ| = |R| I₀²`, I is summed from its Taylor series in ζ (continuity at R = 0).
const ZETA_SERIES: f64 = 1e-3;

/// Which evaluation [`Cap::functions_by_method`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The cheapest accurate one of the three below (what [`Cap::functions`] does).
    Auto,
    /// Closed forms of eqs. (3.20)–(3.22), (3.27), (3.28), (3.32), rearranged so that the
    /// differences `√(1+R) − √(1+R c²)`, `asinh − asinh` are formed without cancellation.
    /// Not defined at `R = 0`; loses accuracy ~ε/|R| for small |R| and ~ε/Δ² for small caps.
    Closed,
    /// 16-point Gauss–Legendre in `x ∈ [c, 1]` of the Q-integrands; accurate when the branch
    /// point `x = ±(−R)^{−1/2}` lies outside the Bernstein ellipse ρ = 3.5 of `[c, 1]`.
    LegendreX,
    /// 16-point Gauss–Legendre in the angle `t = asin(√−R x)` (or `asinh(√R x)`), measured
    /// down from the rim `x = 1`; the integrands are entire. Not defined at `R = 0`.
    LegendreAngle,
}

/// The accessible cap `φ ∈ [0, θ]` of a boundary hemisphere, with the quantities every
/// evaluation of the cap functions shares. Built by [`Cap::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct Cap {
    theta: f64,
    c: f64,
    s2: f64,
    /// 1 − cos θ, without cancellation.
    u: f64,
    /// x-rule nodes x_i, x_i², 1 − x_i² (accurate near x = 1), weights w_i (1 − c)/2.
    gx: [f64; N],
    gx2: [f64; N],
    gomx2: [f64; N],
    gw: [f64; N],
    /// The x-rule is used for `−r_g_neg ≤ R ≤ r_g_pos`.
    r_g_pos: f64,
    r_g_neg: f64,
}

/// The cap functions at one `(R, θ)`, eqs. (3.20)–(3.22), (3.25), (3.27), (3.28), (3.32).
///
/// All fields are dimensionless; their Q-identities are in the [module docs](self).
#[derive(Clone, Copy, Debug)]
pub struct CapFunctions {
    /// I(R, θ), eq. (3.22).
    ///
    /// # Formula
    /// `I = [asinh√R − asinh(√R c)]/√R` (R > 0), `[asin√−R − asin(√−R c)]/√−R` (R < 0),
    /// `1 − c` at R = 0; `= Q(−1/2, 0)`.
    pub i: f64,
    /// J(R, θ), eq. (3.21).
    ///
    /// # Formula
    /// `J = (1 + R c²)^{1/2} c − (1 + R)^{1/2} − I = −2 Q(1/2, 0)`.
    pub j: f64,
    /// K(R, θ), eq. (3.20).
    ///
    /// # Formula
    /// `K = (1 + R c²)^{3/2} c − (1 + R)^{3/2} = −Q(1/2,0) − 4R Q(1/2,2)`.
    pub k: f64,
    /// 𝓗(R, θ), eq. (3.32) corrected (`5 + 2Rc²`, see the module's Errata).
    ///
    /// # Formula
    /// `𝓗 = (1 + R)^{1/2}(5 + 2R) − (1 + R c²)^{1/2}(5 + 2R c²) c = 8 Q(3/2, 0) − 3 I`.
    pub h: f64,
    /// X(R, θ), eq. (3.27).
    ///
    /// # Formula
    /// `X = 2/(15R²)[(1 + Rc²)^{3/2}(3Rc² − 2) − (1 + R)^{3/2}(3R − 2)] = −2 Q(1/2, 3)`.
    pub x: f64,
    /// Y(R, θ), eq. (3.28).
    ///
    /// # Formula
    /// `Y = X − 2/(3R)[(1 + Rc²)^{3/2} − (1 + R)^{3/2}] = 2 Q(1/2,1) − 2 Q(1/2,3)`.
    pub y: f64,
    /// Tangential coefficient of 𝔗_ik in eq. (3.25) (before its 1/sin²θ); also the ratio
    /// in eq. (3.23) divided by 2.
    ///
    /// # Formula
    /// `t_tan = [K − (1 + 4R) J/2]/(2R) = 2 [Q(1/2,0) − Q(1/2,2)] = 2∫_c^1 (1+Rx²)^{1/2}(1−x²) dx`;
    /// `t_tan → 2(1 − c) − 2(1 − c³)/3` as R → 0.
    pub t_tan: f64,
    /// Normal coefficient of 𝔗_ik in eq. (3.25) (before its 1/sin²θ).
    ///
    /// # Formula
    /// `t_norm = (J − 2K)/(4R) = 2 Q(1/2, 2)`; `t_norm → 2(1 − c³)/3` as R → 0.
    pub t_norm: f64,
    /// `3 Q(1/2,0) + 4 Q(3/2,0) ≥ ∫|integrand of K|`: the scale K's error is relative to.
    pub k_scale: f64,
    /// `8 Q(3/2,0) + 3 I ≥ ∫|integrand of 𝓗|`: the scale 𝓗's error is relative to.
    pub h_scale: f64,
}

impl Cap {
    /// The cap of bumpiness θ (§3.2), `θ ∈ (0, π/2]`.
    ///
    /// # Domain
    /// θ must be finite with `0 < θ ≤ π/2` (the `f64` nearest π/2 is accepted), else
    /// [`GeometryError::OutOfRange`]. For θ below ~1e−70 the functions (which vanish like
    /// `1 − cos θ` or its square) underflow gradually; they stay finite.
    pub fn new(theta: f64) -> Result<Cap, GeometryError> {
        if !(theta > 0.0 && theta <= std::f64::consts::FRAC_PI_2) {
            return Err(GeometryError::OutOfRange {
                name: "theta",
                value: theta,
                range: "(0, π/2]",
            });
        }
        let (sn, c) = theta.sin_cos();
        let sh = (0.5 * theta).sin();
        let u = 2.0 * sh * sh;
        let s2 = sn * sn;
        let mut gx = [0.0; N];
        let mut gx2 = [0.0; N];
        let mut gomx2 = [0.0; N];
        let mut gw = [0.0; N];
        for i in 0..N {
            let (xi, w) = gl16(i);
            // 1 − x is formed from 1 − c directly so that it is accurate at x → 1.
            let omx = 0.5 * u * (1.0 - xi);
            let x = 1.0 - omx;
            gx[i] = x;
            gx2[i] = x * x;
            gomx2[i] = omx * (2.0 - omx);
            gw[i] = 0.5 * u * w;
        }
        // Ellipse with foci c, 1 through a point z: |z − c| + |z − 1| = (1 − c)(ρ + 1/ρ)/2.
        let l = 0.5 * (RHO_MIN + 1.0 / RHO_MIN) * u;
        // R < 0: z = 1/√−R on the real axis; d₁ + d₂ = 2/√−R − 1 − c ≥ l.
        let r_g_neg = (2.0 / (l + 1.0 + c)).powi(2).min(1.0);
        // R > 0: z = i/√R; √(c² + v) + √(1 + v) ≥ l with v = 1/R.
        let r_g_pos = if l <= 1.0 + c {
            f64::INFINITY
        } else {
            let p = 0.5 * (l + s2 / l);
            1.0 / ((p - 1.0) * (p + 1.0))
        };
        Ok(Cap {
            theta,
            c,
            s2,
            u,
            gx,
            gx2,
            gomx2,
            gw,
            r_g_pos,
            r_g_neg,
        })
    }

    /// The bumpiness θ.
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// cos θ.
    pub fn cos_theta(&self) -> f64 {
        self.c
    }

    /// sin²θ (the 1/sin²θ of eqs. (3.23), (3.25), (3.26), (3.30), (3.31)).
    pub fn sin2_theta(&self) -> f64 {
        self.s2
    }

    /// `1 − cos θ`, computed as `2 sin²(θ/2)` (no cancellation as θ → 0).
    pub fn one_minus_cos_theta(&self) -> f64 {
        self.u
    }

    /// All cap functions at R (eq. (3.19)), eqs. (3.20)–(3.22), (3.25), (3.27), (3.28),
    /// (3.32); relative error ≲ 1e−14 (measured, `docs/parts/special.md`).
    ///
    /// # Domain
    /// `−1 < R ≤` [`R_MAX`], finite; otherwise [`GeometryError::OutOfRange`].
    #[inline]
    pub fn functions(&self, r: f64) -> Result<CapFunctions, GeometryError> {
        check_r(r)?;
        Ok(self.eval(r, self.auto_method(r)))
    }

    /// As [`Cap::functions`] with a forced [`Method`], for verification and benches.
    ///
    /// # Domain
    /// As [`Cap::functions`]; [`Method::Closed`] and [`Method::LegendreAngle`] also need
    /// `R ≠ 0` ([`GeometryError::OutOfRange`] otherwise).
    pub fn functions_by_method(&self, r: f64, method: Method) -> Result<CapFunctions, GeometryError> {
        check_r(r)?;
        let m = match method {
            Method::Auto => self.auto_method(r),
            m => m,
        };
        if r == 0.0 && matches!(m, Method::Closed | Method::LegendreAngle) {
            return Err(GeometryError::OutOfRange {
                name: "R",
                value: r,
                range: "R ≠ 0 for this method",
            });
        }
        Ok(self.eval(r, m))
    }

    /// The method [`Cap::functions`] uses at R.
    pub fn auto_method(&self, r: f64) -> Method {
        if (r >= 0.0 && r <= self.r_g_pos) || (r < 0.0 && -r <= self.r_g_neg) {
            Method::LegendreX
        } else if r > 0.0 || self.angle_width(r) >= DELTA_CLOSED {
            Method::Closed
        } else {
            Method::LegendreAngle
        }
    }

    /// Angular width Δ of the cap in `t = asin(√−R x)` (R < 0) or `asinh(√R x)` (R > 0).
    fn angle_width(&self, r: f64) -> f64 {
        let p = Prim::new(self, r);
        p.delta()
    }

    fn eval(&self, r: f64, m: Method) -> CapFunctions {
        match m {
            Method::Closed => self.closed(r),
            Method::LegendreAngle => self.legendre_angle(r),
            Method::LegendreX | Method::Auto => self.legendre_x(r),
        }
    }

    fn closed(&self, r: f64) -> CapFunctions {
        let p = Prim::new(self, r);
        let (c, s2, u) = (self.c, self.s2, self.u);
        let (a, b, b2, apb) = (p.a, p.b, p.b2, p.a + p.b);
        let i = p.i();
        // I/I₀ and the well-conditioned Q(1/2, 0) (module docs, docs/parts/special.md).
        let g = i / p.i0;
        let q0 = if r > 0.0 {
            0.5 * p.i0 * (g + a * b + r * c)
        } else {
            0.5 * p.i0 * ((g - 1.0) + a * apb - r * u)
        };
        let s3 = (1.0 + r) + a * b + b2;
        let amb = r * s2 / apb; // √(1+R) − √(1+Rc²)
        let minus_k = amb * s3 + u * b2 * b; // (1+R)^{3/2} − c (1+Rc²)^{3/2}
        let q2 = (minus_k - q0) / (4.0 * r);
        let q1 = s2 * s3 / (3.0 * apb);
        let q3 = s2 * (3.0 * b2 * b + (3.0 * r - 2.0) * (s3 / apb)) / (15.0 * r);
        let h = amb * (5.0 + 2.0 * r) + u * b * (5.0 + 2.0 * r * (1.0 + c + c * c));
        let q30 = (h + 3.0 * i) / 8.0;
        CapFunctions {
            i,
            j: -2.0 * q0,
            k: -minus_k,
            h,
            x: -2.0 * q3,
            y: 2.0 * (q1 - q3),
            t_tan: 2.0 * (q0 - q2),
            t_norm: 2.0 * q2,
            k_scale: 3.0 * q0 + 4.0 * q30,
            h_scale: 8.0 * q30 + 3.0 * i,
        }
    }

    fn legendre_x(&self, r: f64) -> CapFunctions {
        let mut sums = CapSums::default();
        let onepr = 1.0 + r;
        for n in 0..N {
            let (x, x2, omx2, w) = (self.gx[n], self.gx2[n], self.gomx2[n], self.gw[n]);
            // 1 + R x² without cancellation for R → −1.
            let w2 = if r < 0.0 { onepr - r * omx2 } else { 1.0 + r * x2 };
            let s = w2.sqrt();
            sums.add(w * s, x, x2, omx2, w2, r);
            // 8 s³ − 3/s.
            sums.sh += w * (8.0 * w2 * s - 3.0 / s);
        }
        let i = Prim::new(self, r).i();
        sums.finish(1.0, i)
    }

    fn legendre_angle(&self, r: f64) -> CapFunctions {
        let p = Prim::new(self, r);
        let delta = p.delta();
        let (a, kap) = (p.a, p.kappa);
        let aok = a / kap;
        let neg = r < 0.0;
        let mut sums = CapSums::default();
        for n in 0..N {
            let (xi, w) = gl16(n);
            let y = 0.5 * delta * (1.0 + xi);
            // t = t₁ − y, t₁ the rim (x = 1): s = cos t (cosh t), x = sin t/√|R| (sinh t/√|R|).
            let (s, omx) = if neg {
                let (shh, chh) = (0.5 * y).sin_cos();
                let (sy_, cy) = (2.0 * shh * chh, 1.0 - 2.0 * shh * shh);
                (a * cy + kap * sy_, 2.0 * shh * shh + aok * sy_)
            } else {
                let shh = (0.5 * y).sinh();
                let (sy_, cy) = (y.sinh(), 1.0 + 2.0 * shh * shh);
                (a * cy - kap * sy_, aok * sy_ - 2.0 * shh * shh)
            };
            let x = 1.0 - omx;
            let x2 = x * x;
            let omx2 = omx * (2.0 - omx);
            let w2 = s * s;
            // dx = s dt/√|R|; the common 1/√|R| is applied below.
            sums.add(w * w2, x, x2, omx2, w2, r);
            sums.sh += w * (8.0 * w2 * w2 - 3.0);
        }
        let i = delta / kap;
        sums.finish(0.5 * delta / kap, i)
    }

    /// Q(p, m) = ∫_c^1 (1 + R x²)^p x^m dx, eq. (3.19) ff., by adaptive Gauss–Kronrod
    /// ([`quad::adaptive`]) in `y = 1 − x` (so that `1 − x` and `1 + R x²` stay accurate at
    /// the rim), to relative tolerance `rel_tol`.
    pub fn q_by_quadrature(&self, r: f64, p: f64, m: i32, rel_tol: f64) -> Result<f64, GeometryError> {
        check_r(r)?;
        if !p.is_finite() {
            return Err(GeometryError::OutOfRange {
                name: "p",
                value: p,
                range: "finite",
            });
        }
        self.integrate_y(r, rel_tol, |x, _, w2| w2.powf(p) * x.powi(m))
    }

    /// ∫_c^1 f(x, 1 − x², 1 + R x²) dx by adaptive quadrature in y = 1 − x.
    fn integrate_y<F: Fn(f64, f64, f64) -> f64>(
        &self,
        r: f64,
        rel_tol: f64,
        f: F,
    ) -> Result<f64, GeometryError> {
        let onepr = 1.0 + r;
        let g = |y: f64| {
            let x = 1.0 - y;
            let omx2 = y * (2.0 - y);
            let w2 = if r < 0.0 {
                onepr - r * omx2
            } else {
                1.0 + r * x * x
            };
            f(x, omx2, w2)
        };
        quad::adaptive(g, 0.0, self.u, 0.0, rel_tol, 4000).map(|e| e.value)
    }

    /// All cap functions from their defining Q-integrals (module docs) by adaptive quadrature,
    /// each to relative tolerance `rel_tol` — the independent check of [`Cap::functions`].
    pub fn functions_by_quadrature(&self, r: f64, rel_tol: f64) -> Result<CapFunctions, GeometryError> {
        check_r(r)?;
        let i = self.integrate_y(r, rel_tol, |_, _, w2| 1.0 / w2.sqrt())?;
        let q0 = self.integrate_y(r, rel_tol, |_, _, w2| w2.sqrt())?;
        let q2 = self.integrate_y(r, rel_tol, |x, _, w2| w2.sqrt() * x * x)?;
        let qd = self.integrate_y(r, rel_tol, |_, d, w2| w2.sqrt() * d)?;
        let q3 = self.integrate_y(r, rel_tol, |x, _, w2| w2.sqrt() * x * x * x)?;
        let qy = self.integrate_y(r, rel_tol, |x, d, w2| w2.sqrt() * x * d)?;
        let q30 = self.integrate_y(r, rel_tol, |_, _, w2| w2 * w2.sqrt())?;
        Ok(CapFunctions {
            i,
            j: -2.0 * q0,
            k: 3.0 * q0 - 4.0 * q30,
            h: 8.0 * q30 - 3.0 * i,
            x: -2.0 * q3,
            y: 2.0 * qy,
            t_tan: 2.0 * qd,
            t_norm: 2.0 * q2,
            k_scale: 3.0 * q0 + 4.0 * q30,
            h_scale: 8.0 * q30 + 3.0 * i,
        })
    }
}

fn check_r(r: f64) -> Result<(), GeometryError> {
    if r > -1.0 && r <= R_MAX {
        Ok(())
    } else {
        Err(GeometryError::OutOfRange {
            name: "R",
            value: r,
            range: "(−1, 1e200]",
        })
    }
}

/// Shared subexpressions at (R, θ): √|R|, √(1+R), √(1+Rc²), I₀ = sin²θ/(√(1+Rc²) + c√(1+R)).
struct Prim {
    r: f64,
    kappa: f64,
    a: f64,
    b: f64,
    b2: f64,
    i0: f64,
    c: f64,
}

impl Prim {
    #[inline]
    fn new(cap: &Cap, r: f64) -> Prim {
        let a = (1.0 + r).sqrt();
        // 1 + R c² = (1 + R) − R sin²θ: both terms ≥ 0 for R < 0.
        let b2 = if r < 0.0 {
            (1.0 + r) - r * cap.s2
        } else {
            1.0 + r * cap.c * cap.c
        };
        let b = b2.sqrt();
        Prim {
            r,
            kappa: r.abs().sqrt(),
            a,
            b,
            b2,
            i0: cap.s2 / (b + cap.c * a),
            c: cap.c,
        }
    }

    /// Δ = t₁ − t₀, the cap's width in t = asinh(√R x) (asin(√−R x)), without cancellation:
    /// sinh Δ (sin Δ) = √|R| I₀, cos Δ = √(1+R)√(1+Rc²) − R c.
    #[inline]
    fn delta(&self) -> f64 {
        let z = self.kappa * self.i0;
        if self.r > 0.0 {
            z.asinh()
        } else {
            z.atan2(self.a * self.b - self.r * self.c)
        }
    }

    /// I = Δ/√|R|, or I₀ Σ (−1)ⁿ aₙ ζⁿ (ζ = R I₀², the series of asinh z/z and asin z/z).
    #[inline]
    fn i(&self) -> f64 {
        let zeta = self.r * self.i0 * self.i0;
        if zeta.abs() < ZETA_SERIES {
            // aₙ = (2n)!/(4ⁿ (n!)² (2n+1)); |ζ|⁷ a₇ < 1e−22.
            let g = 1.0
                + zeta
                    * (-1.0 / 6.0
                        + zeta
                            * (3.0 / 40.0
                                + zeta
                                    * (-5.0 / 112.0
                                        + zeta
                                            * (35.0 / 1152.0
                                                + zeta * (-63.0 / 2816.0 + zeta * (231.0 / 13312.0))))));
            self.i0 * g
        } else {
            self.delta() / self.kappa
        }
    }
}

/// The 16-point sums of the cap integrands shared by `Cap::legendre_x` and
/// `Cap::legendre_angle` (the rules differ in their nodes and weights, not in the integrands);
/// `sh`, whose integrand differs between the two substitutions, is added by the caller.
#[derive(Default)]
struct CapSums {
    s0: f64,
    sq2: f64,
    sd: f64,
    sy: f64,
    sq3: f64,
    sk: f64,
    sh: f64,
    s30: f64,
}

impl CapSums {
    /// Adds one node: `ws` the weight times the integrand's common factor, `w2` = 1 + R x².
    #[inline]
    fn add(&mut self, ws: f64, x: f64, x2: f64, omx2: f64, w2: f64, r: f64) {
        self.s0 += ws;
        self.sq2 += ws * x2;
        self.sd += ws * omx2;
        self.sy += ws * x * omx2;
        self.sq3 += ws * x * x2;
        // 3 − 4(1 + R x²) = −1 − 4R x².
        self.sk += ws * (-1.0 - 4.0 * r * x2);
        self.s30 += ws * w2;
    }

    /// The functions from the sums times the rule's Jacobian `f` (1 for the rule in x), with
    /// I computed apart.
    #[inline]
    fn finish(&self, f: f64, i: f64) -> CapFunctions {
        CapFunctions {
            i,
            j: -2.0 * f * self.s0,
            k: f * self.sk,
            h: f * self.sh,
            x: -2.0 * f * self.sq3,
            y: 2.0 * f * self.sy,
            t_tan: 2.0 * f * self.sd,
            t_norm: 2.0 * f * self.sq2,
            k_scale: f * (3.0 * self.s0 + 4.0 * self.s30),
            h_scale: 8.0 * f * self.s30 + 3.0 * i,
        }
    }
}
