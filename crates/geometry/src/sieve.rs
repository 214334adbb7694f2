//! Sieve-mesh geometry: the accessible contacts of a flow sphere on a mesh of crossing
//! line fibres, and the reduced φ-integrals of the collisional rates, §5.3, §5.5–§5.6, App. 1.
//!
//! # Geometry (re-derived; see `docs/parts/sieve-geometry.md`)
//!
//! The fibres are lines of zero thickness in the sieve plane. *t-fibres* run along `t` at
//! `τ = j·S_τ`; *τ-fibres* run along `τ` at `t = i·S_t`; one periodic cell is `S_t × S_τ`.
//! A sphere of diameter σ touching a t-fibre at position `t` with angle φ from the normal `N`
//! has its centre at `(t, τ = (σ/2) sin φ, z = (σ/2) cos φ)` and `k = cos φ N + sin φ τ`
//! (for a τ-fibre `k = cos φ N + sin φ t`; the printed "similarly … τ_i" is an erratum).
//! The contact is accessible when the sphere meets no other fibre and `|φ| < π/2`:
//!
//! * a parallel neighbour at lateral distance `S_p` (S_τ for t-fibres, S_t for τ-fibres)
//!   is missed iff `σ |sin φ| ≤ S_p`, eq. (A1.8);
//! * a crossing fibre at distance `d` along the fibre is missed iff `(σ/2)|sin φ| ≤ d`,
//!   eqs. (A1.5)–(A1.6), (A1.10).
//!
//! Hence at a position with distance `d` to the nearest crossing,
//! `sin φ_m = min(1, S_p/σ, 2d/σ)` ([`SpeciesMesh::phi_m`]); inverted, the accessible
//! positions at angle φ form an interval of length `S_a − σ|sin φ|` about the hole centre
//! (eq. (A1.14), `S_a` = S_t for t-fibres, S_τ for τ-fibres, [`SpeciesMesh::half_length`])
//! for `|φ| ≤ φ_max` with `sin φ_max = min(1, S_t/σ, S_τ/σ)` — the **same** φ_max for both
//! families ([`SpeciesMesh::phi_max`]; the text after (5.51) and (7.39) gives asin(1/r_t)
//! for τ-fibres, an erratum when S_t > S_τ).
//!
//! # Normalisation of the reduced integrals
//!
//! For an even `F(φ)` the cell integral is
//! `Z = ∫_cell ∫ F dφ dt = 2 S_a ∫_0^{φ_max} F(φ)(1 − r_a sin φ) dφ` (4× the printed
//! (A1.15)), with `r_a = σ/S_a` ([`SpeciesMesh::weight_ratio`]: r_t for t-fibres, r_τ for
//! τ-fibres). The geometric factor of the collision frequency (5.18) is therefore
//!
//! `σ/(2 S_t S_τ) ∫ F dk = p_a · ∫_0^{φ_max} F(φ)(1 − r_a sin φ) dφ`,
//!
//! with the per-family prefactor `p_a` ([`SpeciesMesh::prefactor`]) = r_τ for t-fibres and
//! r_t for τ-fibres (the fibre length per unit sieve area times σ). So (5.18) reads
//! `λ_i · prefactor · phi_integral` ([`SpeciesMesh::phi_integral`],
//! [`SpeciesMesh::contact_measure`]; hot-path form with precomputed nodes:
//! [`SpeciesMesh::phi_rule`] → [`PhiRule`]). Closed forms: [`SpeciesMesh::constants`]
//! (`C_1`, `C_2` of (5.37)–(5.38), corrected), [`SpeciesMesh::weighted_moment`], [`moment`].
//! Brute-force references built on the predicate alone: [`mod@reference`].
//!
//! ```
//! use geometry::sieve::{Fibre, SieveMesh};
//! use geometry::quad::{Preset, Quadrature};
//! let mesh = SieveMesh::new(1.2, 0.9).unwrap();
//! let sp = mesh.species(1.0).unwrap(); // passes the t-gap, not the τ-gap
//! assert!(!sp.can_pass());
//! assert!((sp.phi_max().sin() - 0.9).abs() < 1e-15);
//! let q = Quadrature::preset(Preset::Default);
//! // ∫_0^{φ_max} cos φ (1 − r_t sin φ) dφ = C_1 + C_2 of eqs. (5.37)-(5.38), corrected.
//! let v = sp.phi_integral(Fibre::T, &q, |p| p.cos()).unwrap();
//! let c = sp.constants(Fibre::T);
//! assert!((v - (c.c1 + c.c2)).abs() < 1e-14);
//! ```

mod moments;
pub mod reference;

pub use moments::{MAX_MOMENT_ORDER, moment};

use crate::GeometryError;
use crate::quad::Quadrature;
use std::f64::consts::FRAC_PI_2;

/// A fibre family of the mesh, §5.3, Fig. 5.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fibre {
    /// Fibres running along `t` (at `τ = j·S_τ`); `k = cos φ N + sin φ τ`.
    T,
    /// Fibres running along `τ` (at `t = i·S_t`); `k = cos φ N + sin φ t`.
    Tau,
}

impl Fibre {
    /// Both families, t first.
    pub const ALL: [Fibre; 2] = [Fibre::T, Fibre::Tau];

    /// The other family (the role it plays in the mesh with `S_t ↔ S_τ` swapped).
    pub fn other(self) -> Fibre {
        match self {
            Fibre::T => Fibre::Tau,
            Fibre::Tau => Fibre::T,
        }
    }
}

/// A periodic mesh of crossing line fibres with spacings `S_t` (between τ-fibres, i.e. the
/// cell length along t) and `S_τ` (between t-fibres), §5.3.
///
/// Both orders `S_t ≥ S_τ` (the dissertation's WLOG) and `S_t < S_τ` are allowed and kept as
/// given; [`SieveMesh::swapped`] and [`SieveMesh::canonical`] map between the orientations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SieveMesh {
    s_t: f64,
    s_tau: f64,
}

fn check_positive(name: &'static str, value: f64) -> Result<f64, GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::OutOfRange {
            name,
            value,
            range: "(0, ∞), finite",
        })
    }
}

impl SieveMesh {
    /// A mesh from its spacings `S_t`, `S_τ` (each finite and > 0), Fig. 5.2.
    pub fn new(s_t: f64, s_tau: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            s_t: check_positive("S_t", s_t)?,
            s_tau: check_positive("S_tau", s_tau)?,
        })
    }

    /// A mesh from the spacing ratios `Δ_t = S_t/σ_ref`, `Δ_τ = S_τ/σ_ref` of eq. (7.44):
    /// lengths in units of a reference diameter, so `species(1.0)` is the reference species.
    pub fn from_ratios(delta_t: f64, delta_tau: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            s_t: check_positive("Delta_t", delta_t)?,
            s_tau: check_positive("Delta_tau", delta_tau)?,
        })
    }

    /// `S_t`, the spacing of the τ-fibres (cell length along t).
    pub fn s_t(&self) -> f64 {
        self.s_t
    }

    /// `S_τ`, the spacing of the t-fibres (cell length along τ).
    pub fn s_tau(&self) -> f64 {
        self.s_tau
    }

    /// Length of one fibre of `family` per cell (the spacing of the fibres crossing it):
    /// `S_t` for t-fibres, `S_τ` for τ-fibres.
    pub fn along_spacing(&self, family: Fibre) -> f64 {
        match family {
            Fibre::T => self.s_t,
            Fibre::Tau => self.s_tau,
        }
    }

    /// Distance between neighbouring parallel fibres of `family`: `S_τ` for t-fibres,
    /// `S_t` for τ-fibres.
    pub fn parallel_spacing(&self, family: Fibre) -> f64 {
        self.along_spacing(family.other())
    }

    /// The same mesh with the roles of t and τ exchanged (`S_t ↔ S_τ`): its t-fibres are
    /// this mesh's τ-fibres.
    pub fn swapped(&self) -> SieveMesh {
        SieveMesh {
            s_t: self.s_tau,
            s_tau: self.s_t,
        }
    }

    /// `true` when `S_t ≥ S_τ`, the orientation Chapter 5 and App. 1 assume.
    pub fn is_canonical(&self) -> bool {
        self.s_t >= self.s_tau
    }

    /// The orientation with `S_t ≥ S_τ`, and whether it was obtained by swapping (then the
    /// canonical [`Fibre::T`] results belong to this mesh's [`Fibre::Tau`], and vice versa).
    pub fn canonical(&self) -> (SieveMesh, bool) {
        if self.is_canonical() {
            (*self, false)
        } else {
            (self.swapped(), true)
        }
    }

    /// The geometry seen by a species of diameter `sigma` (finite, > 0, with σ/S_t and
    /// σ/S_τ finite), §5.4–§5.6.
    pub fn species(&self, sigma: f64) -> Result<SpeciesMesh, GeometryError> {
        let sigma = check_positive("sigma", sigma)?;
        let r_t = sigma / self.s_t;
        let r_tau = sigma / self.s_tau;
        if !(r_t.is_finite() && r_tau.is_finite()) {
            return Err(GeometryError::OutOfRange {
                name: "sigma",
                value: sigma,
                range: "(0, ∞) with σ/S_t and σ/S_tau finite",
            });
        }
        let s_min = self.s_t.min(self.s_tau);
        // sin φ_max = min(1, S_min/σ); q_a = r_a sin φ_max, formed from spacings so that it
        // neither overflows nor underflows when σ/S is extreme.
        let (sin_phi_max, q_t, q_tau) = if sigma <= s_min {
            (1.0, r_t, r_tau)
        } else {
            (s_min / sigma, s_min / self.s_t, s_min / self.s_tau)
        };
        Ok(SpeciesMesh {
            mesh: *self,
            sigma,
            r_t,
            r_tau,
            sin_phi_max,
            phi_max: sin_phi_max.asin(),
            q_t,
            q_tau,
        })
    }
}

/// Closed-form φ-moments of the normal-momentum term, eqs. (5.33), (5.36)–(5.39), corrected.
///
/// With `w(φ) = 1 − r_a sin φ` ([`SpeciesMesh::weight_ratio`]) and `a = φ_max`:
/// * `c0 = ∫_0^a cos φ w dφ` — multiplies `T/m` (= `1 − r/2` when the species passes);
/// * `c1 = ∫_0^a cos³φ w dφ` — multiplies `V_2²` (N-direction); `C_1` of (5.37)
///   (= `2/3 − r/4` when it passes);
/// * `c2 = ∫_0^a sin²φ cos φ w dφ` — multiplies the in-plane `V²` across the fibre; `C_2` of
///   (5.38) (= `1/3 − r/4` when it passes); the off-diagonal `τ·B·N` term carries `2·c2`.
///
/// `c0 = c1 + c2`. No 2/π normalisation: these are the plain integrals. With
/// `s = sin φ_max`, `q = r_a s`: `c1 = s(1 − q/2) − s³(1/3 − q/4)`, `c2 = s³(1/3 − q/4)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FibreConstants {
    /// `∫_0^{φ_max} cos φ (1 − r sin φ) dφ`.
    pub c0: f64,
    /// `∫_0^{φ_max} cos³φ (1 − r sin φ) dφ`, `C_1` of eq. (5.37) (corrected).
    pub c1: f64,
    /// `∫_0^{φ_max} sin²φ cos φ (1 − r sin φ) dφ`, `C_2` of eq. (5.38).
    pub c2: f64,
}

/// The mesh as seen by one species of diameter σ: `r_t = σ/S_t`, `r_τ = σ/S_τ`, the
/// accessible contacts of App. 1 and the reduced φ-integrals of (5.33)–(5.51).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeciesMesh {
    mesh: SieveMesh,
    sigma: f64,
    r_t: f64,
    r_tau: f64,
    sin_phi_max: f64,
    phi_max: f64,
    q_t: f64,
    q_tau: f64,
}

impl SpeciesMesh {
    /// The mesh.
    pub fn mesh(&self) -> SieveMesh {
        self.mesh
    }

    /// The diameter σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// `r_t = σ/S_t`, text after (5.19) (corrected: the printed text names r_t twice).
    pub fn r_t(&self) -> f64 {
        self.r_t
    }

    /// `r_τ = σ/S_τ`, text after (5.21).
    pub fn r_tau(&self) -> f64 {
        self.r_tau
    }

    /// The same species on the swapped mesh ([`SieveMesh::swapped`]).
    pub fn swapped(&self) -> SpeciesMesh {
        SpeciesMesh {
            mesh: self.mesh.swapped(),
            sigma: self.sigma,
            r_t: self.r_tau,
            r_tau: self.r_t,
            sin_phi_max: self.sin_phi_max,
            phi_max: self.phi_max,
            q_t: self.q_tau,
            q_tau: self.q_t,
        }
    }

    /// Whether the species passes through the holes: `σ < S_t` and `σ < S_τ`, §5.4.
    pub fn can_pass(&self) -> bool {
        self.sigma < self.mesh.s_t && self.sigma < self.mesh.s_tau
    }

    /// Open-area fraction `(1 − r_t)(1 − r_τ)` of a cell through which a centre passes, or 0
    /// when the species cannot pass; eqs. (5.20), (5.27), (5.44) (corrected: (5.20), (6.11),
    /// (6.14), (7.41) print `(1 − r_t)(1 − r_t)`).
    pub fn open_area_fraction(&self) -> f64 {
        if self.can_pass() {
            (1.0 - self.r_t) * (1.0 - self.r_tau)
        } else {
            0.0
        }
    }

    /// `sin φ_max = min(1, S_t/σ, S_τ/σ)`, the same for both fibre families.
    pub fn sin_phi_max(&self) -> f64 {
        self.sin_phi_max
    }

    /// The largest accessible contact angle, for either fibre family: π/2 when the species
    /// passes, `asin(min(S_t, S_τ)/σ)` otherwise — `asin(1/r_τ)` when `S_t ≥ S_τ`, App. 1
    /// after (A1.14); text after (5.51) and (7.39) (corrected for τ-fibres).
    pub fn phi_max(&self) -> f64 {
        self.phi_max
    }

    /// `r_a` in the weight `1 − r_a sin φ` of the reduced integral, (A1.14)–(A1.15):
    /// `r_t` for t-fibres, `r_τ` for τ-fibres.
    pub fn weight_ratio(&self, family: Fibre) -> f64 {
        match family {
            Fibre::T => self.r_t,
            Fibre::Tau => self.r_tau,
        }
    }

    /// The per-family prefactor `σ · S_a / (S_t S_τ)`: `r_τ` for t-fibres, `r_t` for
    /// τ-fibres, eqs. (5.33), (5.50)–(5.51) (corrected: (5.50) prints `r_t` for t-fibres).
    pub fn prefactor(&self, family: Fibre) -> f64 {
        self.weight_ratio(family.other())
    }

    fn q(&self, family: Fibre) -> f64 {
        match family {
            Fibre::T => self.q_t,
            Fibre::Tau => self.q_tau,
        }
    }

    /// The weight `max(0, 1 − r_a sin φ)` on `[0, φ_max]` (0 outside `|φ| ≤ φ_max`), the
    /// accessible fraction of a fibre's length at angle φ, (A1.14).
    pub fn weight(&self, family: Fibre, phi: f64) -> f64 {
        // NaN falls through to 0 as well.
        if phi.is_nan() || phi.abs() > self.phi_max {
            return 0.0;
        }
        (1.0 - self.weight_ratio(family) * phi.sin().abs()).max(0.0)
    }

    /// The limiting angle `φ_m` at a contact `position` along a fibre of `family` (measured
    /// from a crossing, any finite value; periodic), eqs. (A1.3), (A1.6), (A1.8), (A1.10):
    /// `sin φ_m = min(1, S_p/σ, 2d/σ)`, `d` the distance to the nearest crossing fibre and
    /// `S_p` the parallel spacing. Contacts with `|φ| < φ_m` are accessible.
    pub fn phi_m(&self, family: Fibre, position: f64) -> Result<f64, GeometryError> {
        if !position.is_finite() {
            return Err(GeometryError::OutOfRange {
                name: "position",
                value: position,
                range: "finite",
            });
        }
        let s_a = self.mesh.along_spacing(family);
        let s_p = self.mesh.parallel_spacing(family);
        let u = position.rem_euclid(s_a);
        let d = u.min(s_a - u).max(0.0);
        let s = (s_p / self.sigma).min(2.0 * d / self.sigma).min(1.0);
        Ok(s.asin())
    }

    /// The half-length of the interval of accessible positions about the hole centre at
    /// contact angle `phi` ∈ `[−π/2, π/2]`, (A1.14): `(S_a − σ|sin φ|)/2` for `|φ| ≤ φ_max`,
    /// 0 beyond (where the parallel fibres block every position).
    pub fn half_length(&self, family: Fibre, phi: f64) -> Result<f64, GeometryError> {
        if phi.is_nan() || phi.abs() > FRAC_PI_2 {
            return Err(GeometryError::OutOfRange {
                name: "phi",
                value: phi,
                range: "[-π/2, π/2]",
            });
        }
        if phi.abs() > self.phi_max {
            return Ok(0.0);
        }
        let s_a = self.mesh.along_spacing(family);
        Ok((0.5 * (s_a - self.sigma * phi.sin().abs())).max(0.0))
    }

    /// Direct geometric test of a contact: the sphere touching a fibre of `family` at
    /// `position` (along the fibre, from a crossing) with angle `phi` (from `N`, towards
    /// `+τ` for t-fibres, `+t` for τ-fibres) is above the mesh (`|φ| < π/2`) and its centre
    /// is at least σ/2 from every other fibre line. Independent of the App. 1 formulas
    /// (nearest-fibre distances only). Non-finite input gives `false`.
    pub fn accessible(&self, family: Fibre, position: f64, phi: f64) -> bool {
        if phi.is_nan() || phi.abs() >= FRAC_PI_2 || !position.is_finite() {
            return false;
        }
        let s_a = self.mesh.along_spacing(family);
        let s_p = self.mesh.parallel_spacing(family);
        // Work in units of the radius σ/2: the centre is at lateral offset sin φ and height
        // cos φ; the parallel fibres at lateral offsets 2jρ (ρ = S_p/σ, possibly +∞ — then
        // they are out of reach). Ratios, not squares of lengths, so extreme σ/S neither
        // overflows nor underflows.
        let (sp, cp) = phi.sin_cos();
        let rho = s_p / self.sigma;
        // Nearest parallel fibre other than the touched one (j ≠ 0).
        let mut j = (0.5 * sp / rho).round();
        if j == 0.0 {
            j = if sp >= 0.0 { 1.0 } else { -1.0 };
        }
        let dl = sp - 2.0 * j * rho;
        // Nearest crossing fibre (lines at along-positions i·S_a).
        let u = position.rem_euclid(s_a);
        let du = 2.0 * (u.min(s_a - u) / self.sigma);
        dl * dl + cp * cp >= 1.0 && du * du + cp * cp >= 1.0
    }

    /// `∫_0^{φ_max} F(φ)(1 − r_a sin φ) dφ` with the prepared rule `quad`, eqs. (A1.13)–(A1.15)
    /// corrected; `r_a` = [`Self::weight_ratio`]. For even `F`,
    /// `σ/(2 S_t S_τ) ∫_{family} F dk = prefactor(family) · phi_integral(family, F)` — the
    /// (5.18) normalisation without `λ_i`. No allocation.
    pub fn phi_integral<F: FnMut(f64) -> f64>(
        &self,
        family: Fibre,
        quad: &Quadrature,
        mut f: F,
    ) -> Result<f64, GeometryError> {
        let r = self.weight_ratio(family);
        quad.integrate(0.0, self.phi_max, |phi| f(phi) * (1.0 - r * phi.sin()).max(0.0))
    }

    /// `σ/(2 S_t S_τ) ∫_cell ∫_{accessible} F(φ) dφ dt` for one fibre family, for any `F`
    /// (it is symmetrised: `prefactor · ∫_0^{φ_max} ½[F(φ)+F(−φ)](1 − r_a sin φ) dφ`),
    /// i.e. (5.18)'s `σλ/(2S_tS_τ)∫ dk` over that family divided by `λ_i`.
    pub fn contact_measure<F: FnMut(f64) -> f64>(
        &self,
        family: Fibre,
        quad: &Quadrature,
        mut f: F,
    ) -> Result<f64, GeometryError> {
        let v = self.phi_integral(family, quad, |p| 0.5 * (f(p) + f(-p)))?;
        Ok(self.prefactor(family) * v)
    }

    /// `∫_0^{φ_max} cos^n φ sin^m φ (1 − r_a sin φ) dφ` in closed form (scaled reduction
    /// formulas, see [`moment`]); `n, m ≤ MAX_MOMENT_ORDER − 1`.
    pub fn weighted_moment(&self, family: Fibre, n: u32, m: u32) -> Result<f64, GeometryError> {
        if m >= MAX_MOMENT_ORDER {
            return Err(GeometryError::OutOfRange {
                name: "m",
                value: f64::from(m),
                range: "0 ..= MAX_MOMENT_ORDER - 1",
            });
        }
        let s = self.sin_phi_max;
        let a = self.phi_max;
        let i0 = moments::scaled_moment(n, m, a, s)?;
        let i1 = moments::scaled_moment(n, m + 1, a, s)?;
        // I(n,m) − r I(n,m+1) = s^{m+1} [Ĩ(n,m) − q Ĩ(n,m+1)], q = r s ≤ 1.
        let v = moments::powi(s, m + 1) * (i0 - self.q(family) * i1);
        Ok(v.max(0.0))
    }

    /// The closed-form constants `c0`, `C_1`, `C_2` of eqs. (5.33), (5.36)–(5.39) for
    /// `family` (corrected; see [`FibreConstants`]).
    pub fn constants(&self, family: Fibre) -> FibreConstants {
        let s = self.sin_phi_max;
        let q = self.q(family);
        let s3 = s * s * s;
        let c2 = (s3 * (1.0 / 3.0 - 0.25 * q)).max(0.0);
        let c0 = (s * (1.0 - 0.5 * q)).max(0.0);
        let c1 = (c0 - c2).max(0.0);
        FibreConstants { c0, c1, c2 }
    }
}

/// One node of a prepared φ-rule: angle, its cosine and sine, and the full weight
/// (Gauss–Legendre weight × half-width × `1 − r_a sin φ`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhiNode {
    /// φ.
    pub phi: f64,
    /// cos φ.
    pub cos: f64,
    /// sin φ.
    pub sin: f64,
    /// Quadrature weight including the accessible-length factor `1 − r_a sin φ`.
    pub weight: f64,
}

/// A Gauss–Legendre rule on `[0, φ_max]` with the weight `1 − r_a sin φ` folded in, for one
/// species and fibre family: the hot-path form of [`SpeciesMesh::phi_integral`] (nodes,
/// sines and cosines computed once; evaluation allocates nothing).
#[derive(Debug, Clone, PartialEq)]
pub struct PhiRule {
    nodes: Vec<PhiNode>,
    prefactor: f64,
}

impl PhiRule {
    /// The nodes.
    pub fn nodes(&self) -> &[PhiNode] {
        &self.nodes
    }

    /// The family's prefactor ([`SpeciesMesh::prefactor`]).
    pub fn prefactor(&self) -> f64 {
        self.prefactor
    }

    /// `∫_0^{φ_max} F(φ)(1 − r_a sin φ) dφ`, `F` given the node (φ, cos φ, sin φ).
    #[inline]
    pub fn integrate<F: FnMut(&PhiNode) -> f64>(&self, mut f: F) -> f64 {
        self.nodes.iter().map(|n| n.weight * f(n)).sum()
    }
}

impl SpeciesMesh {
    /// Prepares the Gauss–Legendre rule `gl` on `[0, φ_max]` for `family` ([`PhiRule`]).
    pub fn phi_rule(&self, family: Fibre, gl: &crate::quad::GaussLegendre) -> PhiRule {
        let h = 0.5 * self.phi_max;
        let r = self.weight_ratio(family);
        let nodes = gl
            .nodes()
            .iter()
            .zip(gl.weights())
            .map(|(x, w)| {
                let phi = h * (1.0 + x);
                let (sin, cos) = phi.sin_cos();
                PhiNode {
                    phi,
                    cos,
                    sin,
                    weight: w * h * (1.0 - r * sin).max(0.0),
                }
            })
            .collect();
        PhiRule {
            nodes,
            prefactor: self.prefactor(family),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swapped_species_maps_families() {
        let sp = SieveMesh::new(1.3, 0.8).unwrap().species(1.0).unwrap();
        let sw = sp.swapped();
        assert_eq!(sw, sp.mesh().swapped().species(1.0).unwrap());
        for f in Fibre::ALL {
            assert_eq!(sp.constants(f), sw.constants(f.other()));
            assert_eq!(sp.prefactor(f), sw.prefactor(f.other()));
        }
    }
}
