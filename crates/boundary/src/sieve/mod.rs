//! Transfer rates at a vibrating sieve, per species, Chapter 5 (§5.4–§5.6), with the
//! corrections recorded in `docs/parts/sieve.md`; Chapter 6's monosized dimensionless forms
//! are an adapter over [`SieveBoundary`] in [`monosized`].
//!
//! # Model
//!
//! Fibres are lines (geometry in [`geometry::sieve`]). Species i has diameter σ_i (in the
//! reference-diameter units of the velocity gradient), wall restitution e_i and shielding
//! factor λ_i; the flow is the plain Maxwellian (5.11) with temperature T/m_i (pass it as
//! [`FlowState::temperature`]) and the sieve velocity the anisotropic Maxwellian with
//! second moment B ([`Vibration`], units of T). Densities are solid fractions (ρ_i = ρ_p ν_i),
//! so every rate is in units of ρ_p times a power of the velocity unit.
//!
//! Normalisation: the defining integrals (5.19), (5.24), (5.42) and, for the collisional
//! rates, the collision frequency (5.18) `σ_iλ_i/(2S_tS_τ) f_i p (g·k) dφ dt` over one
//! periodic cell. For one fibre family a (t or τ) this reduces to
//! `λ_i p_a ∫_0^{φ_max} G_even(φ)(1 − r_a sin φ) dφ` ([`SpeciesMesh::prefactor`] p_a = r_τ for
//! t-fibres, r_t for τ-fibres; weight ratio r_a = r_t, r_τ). The printed Chapter 5 forms are
//! 1/π of this and the Chapter 6 forms 1/(2π) (a factor λ would absorb, but Chapter 6 mixes
//! them in (6.32)); here there is one normalisation, the defining integral's.
//!
//! Linearisation (as in §5.5): the collisional rates are expanded to first order in the slip
//! v, in σ∇u and in the off-diagonal B_{N p}; the velocity at the contact point is
//! `v(x + σk/2) = v − (σ/2)((k − N)·∇)u` about the reference point x + σN/2. Unlike the
//! printed (5.50)–(5.51), F and D keep their O(v) and O(σ∇u) terms (they are of the same
//! order as the M^C·v term of the energy balance (5.43)). The transport rates (5.20),
//! (5.27), (5.44) are exact (erfc forms) in the slip given.
//!
//! Per fibre family with in-plane direction p across the fibre (p = τ for t-fibres, t for
//! τ-fibres), `k = cos φ N + sin φ p`, `σ_s(φ)² = T + cos²φ B_NN + sin²φ B_pp` (the
//! (1 + R cos²φ) of (5.31)–(5.32) times T + B_pp), `w(φ) = 1 − r_a sin φ`,
//! `m_{qr} = ∫_0^{φ_max} w cos^qφ sin^rφ dφ`, `J_{qr} = ∫_0^{φ_max} w σ_s cos^qφ sin^rφ dφ`,
//! h = σ_i/2, K = ν_i(1 + e_i)λ_i p_a:
//!
//! * `M_N = K[½(T m10 + B_NN m30 + B_pp m12) + √(2/π)(v_N J20 − h(∂_N u_N (J30 − J20) + ∂_p u_p J12))]`
//! * `M_p = K[B_Np m12 + √(2/π)(v_p J02 − h(∂_p u_N J12 + ∂_N u_p (J12 − J02)))]`
//! * `F = K[√(2/π)(B_NN J20 + B_pp J02) + v_N(B_NN m30 + B_pp m12) − h(∂_N u_N (B_NN(m40 − m30) + B_pp(m22 − m12)) + ∂_p u_p (B_NN m22 + B_pp m04))]`
//! * `D = ν_i(1 − e_i²)λ_i p_a/2 · [√(2/π)∫wσ_s³ + (3/2)(v_N(T m10 + B_NN m30 + B_pp m12) − h(∂_N u_N (T(m20 − m10) + B_NN(m40 − m30) + B_pp(m22 − m12)) + ∂_p u_p (T m02 + B_NN m22 + B_pp m04)))]`
//!
//! The m are closed forms ([`SpeciesMesh::weighted_moment`]); the J need quadrature unless
//! B_NN = B_pp (R = 0: isotropic or no vibration), when `J_{qr} = √(T + B_NN) m_{qr}`.
//!
//! [`SpeciesMesh::prefactor`]: geometry::sieve::SpeciesMesh::prefactor
//! [`SpeciesMesh::weighted_moment`]: geometry::sieve::SpeciesMesh::weighted_moment

pub mod binary;
pub mod first_order;
pub mod monosized;

use crate::model::{ModelDescription, Term};
use crate::{BoundaryError, FlowState, Vibration};
use geometry::quad::{GaussLegendre, Quadrature, Rule};
use geometry::sieve::{Fibre, SieveMesh};
use std::f64::consts::{FRAC_2_SQRT_PI, PI, SQRT_2};

/// √(2/π).
const SQRT_2_OVER_PI: f64 = FRAC_2_SQRT_PI / SQRT_2;
/// 1/√(2π).
const INV_SQRT_2PI: f64 = FRAC_2_SQRT_PI / (2.0 * SQRT_2);

/// Largest admissible species diameter ratio to the reference diameter (and 1/smallest).
pub const SIGMA_LIMIT: f64 = 1e6;
/// Largest admissible shielding factor λ.
pub const LAMBDA_LIMIT: f64 = 1e6;
/// Largest admissible tr B (units of T), matching the bound on T of [`FlowState::validate`].
pub const TRACE_B_LIMIT: f64 = 1e150;

/// A flow species as the sieve sees it: diameter σ_i and particle–sieve restitution e_i, §5.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SieveSpecies {
    sigma: f64,
    restitution: f64,
}

impl SieveSpecies {
    /// σ_i ∈ [1e-6, 1e6] (units of the reference diameter), e_i ∈ (0, 1].
    pub fn new(sigma: f64, restitution: f64) -> Result<Self, BoundaryError> {
        if !(sigma.is_finite() && (1.0 / SIGMA_LIMIT..=SIGMA_LIMIT).contains(&sigma)) {
            return Err(BoundaryError::OutOfRange {
                name: "sigma_i",
                value: sigma,
                range: "[1e-6, 1e6]",
            });
        }
        if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
            return Err(BoundaryError::OutOfRange {
                name: "e_i",
                value: restitution,
                range: "(0, 1]",
            });
        }
        Ok(Self { sigma, restitution })
    }
}

/// The closed-form weighted moments `m_{qr} = ∫_0^{φ_max}(1 − r_a sin φ) cos^qφ sin^rφ dφ`,
/// each multiplied by the family prefactor p_a (so extreme σ/S neither overflow nor
/// underflow).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Moments {
    m00: f64,
    m10: f64,
    m20: f64,
    m02: f64,
    m30: f64,
    m12: f64,
    m40: f64,
    m22: f64,
    m04: f64,
}

/// The σ_s-weighted integrals `J_{qr}` (times p_a) and `∫wσ_s³` (times p_a).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct SigmaIntegrals {
    j20: f64,
    j02: f64,
    j30: f64,
    j12: f64,
    j_cubed: f64,
}

/// One fibre family as seen by one species: moments, quadrature nodes and the index p.
#[derive(Debug, Clone, PartialEq)]
struct FamilyData {
    /// Component index of the in-plane direction across the fibre: 2 (τ) or 0 (t).
    p: usize,
    phi_max: f64,
    r: f64,
    /// p_a, `SpeciesMesh::prefactor`.
    pre: f64,
    m: Moments,
    /// Gauss–Legendre nodes on [0, φ_max]: cos², and weights × p_a × (1 − r_a sin φ) × c^q s^r.
    c2: Vec<f64>,
    w00: Vec<f64>,
    w20: Vec<f64>,
    w02: Vec<f64>,
    w30: Vec<f64>,
    w12: Vec<f64>,
}

/// A validated species on a given mesh, with everything that does not depend on the flow
/// precomputed (moments, nodes): eqs. (5.20)–(5.51).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeciesOnSieve {
    species: SieveSpecies,
    open: f64,
    families: [FamilyData; 2],
}

/// All transfer rates of one species, eqs. (5.20), (5.27), (5.30), (5.44), (5.49); units of
/// ρ_p times powers of the velocity unit. Vector components in the (t, N, τ) frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeciesRates {
    /// ṁ_i, mass passing from the flow side through the sieve per unit area and time, eq. (5.20).
    pub mass_flux: f64,
    /// M̃_i^T, fluctuation momentum carried through by the passing mass, eq. (5.27) (the
    /// integral (5.24); it points along −N).
    pub momentum_transport: [f64; 3],
    /// Ẽ_i^T, fluctuation energy carried through, eq. (5.44) corrected.
    pub energy_transport: f64,
    /// M_i^C = M_it^C + M_iτ^C, eq. (5.30).
    pub momentum_collisional: [f64; 3],
    /// (M_it^C, M_iτ^C): t-fibre and τ-fibre contributions, eqs. (5.33)/(5.36), (5.39).
    pub momentum_by_fibre: [[f64; 3]; 2],
    /// F_i = F_it + F_iτ, eq. (5.49).
    pub energy_supply: f64,
    /// (F_it, F_iτ), eq. (5.50) corrected.
    pub energy_supply_by_fibre: [f64; 2],
    /// D_i = D_it + D_iτ, eq. (5.49).
    pub dissipation: f64,
    /// (D_it, D_iτ), eq. (5.51) corrected.
    pub dissipation_by_fibre: [f64; 2],
}

fn geometry_err(e: geometry::GeometryError) -> BoundaryError {
    BoundaryError::Geometry(e)
}

/// How the σ_s-weighted φ-integrals are evaluated.
#[derive(Debug, Clone, PartialEq)]
enum PhiRule {
    /// Precomputed Gauss–Legendre nodes (allocation-free evaluation).
    Nodes(usize),
    /// A prepared adaptive rule (for verification; may allocate).
    Adaptive(Quadrature),
}

impl SpeciesOnSieve {
    fn build(mesh: &SieveMesh, species: SieveSpecies, rule: &PhiRule) -> Result<Self, BoundaryError> {
        let sm = mesh.species(species.sigma).map_err(geometry_err)?;
        let open = sm.open_area_fraction();
        let fam = |fibre: Fibre| -> Result<FamilyData, BoundaryError> {
            let pre = sm.prefactor(fibre);
            let mom = |q: u32, r: u32| -> Result<f64, BoundaryError> {
                Ok(pre * sm.weighted_moment(fibre, q, r).map_err(geometry_err)?)
            };
            let m = Moments {
                m00: mom(0, 0)?,
                m10: mom(1, 0)?,
                m20: mom(2, 0)?,
                m02: mom(0, 2)?,
                m30: mom(3, 0)?,
                m12: mom(1, 2)?,
                m40: mom(4, 0)?,
                m22: mom(2, 2)?,
                m04: mom(0, 4)?,
            };
            let phi_max = sm.phi_max();
            let r = sm.weight_ratio(fibre);
            let (mut c2, mut w00, mut w20, mut w02, mut w30, mut w12) =
                (vec![], vec![], vec![], vec![], vec![], vec![]);
            if let PhiRule::Nodes(order) = rule {
                let gl = GaussLegendre::new(*order).map_err(geometry_err)?;
                let h = 0.5 * phi_max;
                for (x, wx) in gl.nodes().iter().zip(gl.weights()) {
                    let phi = h * (1.0 + x);
                    let (s, c) = phi.sin_cos();
                    let w = pre * h * wx * (1.0 - r * s).max(0.0);
                    c2.push(c * c);
                    w00.push(w);
                    w20.push(w * c * c);
                    w02.push(w * s * s);
                    w30.push(w * c * c * c);
                    w12.push(w * c * s * s);
                }
            }
            Ok(FamilyData {
                p: match fibre {
                    Fibre::T => 2,
                    Fibre::Tau => 0,
                },
                phi_max,
                r,
                pre,
                m,
                c2,
                w00,
                w20,
                w02,
                w30,
                w12,
            })
        };
        Ok(Self {
            species,
            open,
            families: [fam(Fibre::T)?, fam(Fibre::Tau)?],
        })
    }

    /// Whether the species passes through the holes (σ_i < S_t and σ_i < S_τ), §5.4.
    pub fn can_pass(&self) -> bool {
        self.open > 0.0
    }
}

/// The transport rates of a species that passes, the one implementation of eqs. (5.20), (5.27)
/// and (5.44) (corrected), with one erfc and one exp. `open` = (1 − r_t)(1 − r_τ), the open-area
/// fraction ((5.20), (6.11), (6.14) print (1 − r_t)(1 − r_t)); σ_N² = T + B_NN,
/// Φ = v_N/(√2 σ_N) (5.21). Returns (ṁ, M̃^T_N, Ẽ^T):
///
/// * ṁ = ρ f σ_N/√(2π) [√π Φ erfc(−Φ) + e^{−Φ²}], eq. (5.20);
/// * M̃^T_N = −ρ f (T/2) erfc(−Φ), eq. (5.27) (as printed; the t and τ components vanish);
/// * Ẽ^T = ρ f T σ_N/(2√(2π)) [3√π Φ erfc(−Φ) + e^{−Φ²}(3 + T/σ_N²)], eq. (5.44) corrected
///   (printed: 3/2 and 1 + (2T + B_NN)/(T + B_NN)).
///
/// Inputs are validated by the caller ([`SieveBoundary::evaluate`]).
fn transport_rates(nu: f64, temperature: f64, b_nn: f64, v_n: f64, open: f64) -> (f64, f64, f64) {
    let s2 = temperature + b_nn;
    let sn = s2.sqrt();
    let phi = v_n / (SQRT_2 * sn);
    let erfc = libm::erfc(-phi);
    let ex = (-phi * phi).exp();
    let a = PI.sqrt() * phi * erfc;
    let flux = nu * open * sn * INV_SQRT_2PI;
    (
        flux * (a + ex),
        -0.5 * nu * open * temperature * erfc,
        0.5 * flux * temperature * (3.0 * a + ex * (3.0 + temperature / s2)),
    )
}

impl FamilyData {
    /// The σ_s-weighted integrals for σ_s² = T + c² B_NN + s² B_pp.
    fn sigma_integrals(
        &self,
        t: f64,
        b_nn: f64,
        b_pp: f64,
        rule: &PhiRule,
    ) -> Result<SigmaIntegrals, BoundaryError> {
        if b_nn == b_pp {
            // R = 0 (5.31)-(5.32): σ_s is constant, every integral is a closed-form moment.
            let s = (t + b_nn).sqrt();
            let m = &self.m;
            return Ok(SigmaIntegrals {
                j20: s * m.m20,
                j02: s * m.m02,
                j30: s * m.m30,
                j12: s * m.m12,
                j_cubed: s * (t + b_nn) * m.m00,
            });
        }
        let d = b_nn - b_pp;
        let base = t + b_pp;
        match rule {
            PhiRule::Nodes(_) => {
                let mut j = SigmaIntegrals::default();
                for i in 0..self.c2.len() {
                    let s2 = d.mul_add(self.c2[i], base);
                    let s = s2.sqrt();
                    j.j20 = self.w20[i].mul_add(s, j.j20);
                    j.j02 = self.w02[i].mul_add(s, j.j02);
                    j.j30 = self.w30[i].mul_add(s, j.j30);
                    j.j12 = self.w12[i].mul_add(s, j.j12);
                    j.j_cubed = (self.w00[i] * s).mul_add(s2, j.j_cubed);
                }
                Ok(j)
            }
            PhiRule::Adaptive(q) => {
                let (r, pre) = (self.r, self.pre);
                let int = |qq: i32, rr: i32, cube: bool| -> Result<f64, BoundaryError> {
                    let v = q
                        .integrate(0.0, self.phi_max, |phi| {
                            let (s, c) = phi.sin_cos();
                            let s2 = d.mul_add(c * c, base);
                            let sig = s2.sqrt();
                            let g = if cube { sig * s2 } else { sig };
                            (1.0 - r * s).max(0.0) * g * c.powi(qq) * s.powi(rr)
                        })
                        .map_err(geometry_err)?;
                    Ok(pre * v)
                };
                Ok(SigmaIntegrals {
                    j20: int(2, 0, false)?,
                    j02: int(0, 2, false)?,
                    j30: int(3, 0, false)?,
                    j12: int(1, 2, false)?,
                    j_cubed: int(0, 0, true)?,
                })
            }
        }
    }
}

/// Collisional rates of one fibre family, eqs. (5.33)/(5.36)/(5.39), (5.50), (5.51) corrected
/// (formulas in the module documentation). Returns (M, F, D).
fn family_rates(
    fam: &FamilyData,
    sigma: f64,
    e: f64,
    lambda: f64,
    flow: &FlowState,
    b: &[[f64; 3]; 3],
    rule: &PhiRule,
) -> Result<([f64; 3], f64, f64), BoundaryError> {
    let p = fam.p;
    let t = flow.temperature;
    let (b_nn, b_pp, b_np) = (b[1][1], b[p][p], b[1][p]);
    let m = &fam.m;
    let j = fam.sigma_integrals(t, b_nn, b_pp, rule)?;
    let k = flow.nu * (1.0 + e) * lambda;
    let kd = 0.5 * flow.nu * (1.0 - e * e) * lambda;
    let (v_n, v_p) = (flow.slip[1], flow.slip[p]);
    // Leading (zero-slip) terms: exact for the Gaussian at Φ = 0.
    let mut mn = 0.5 * (t * m.m10 + b_nn * m.m30 + b_pp * m.m12) + SQRT_2_OVER_PI * v_n * j.j20;
    let mut mp = b_np * m.m12 + SQRT_2_OVER_PI * v_p * j.j02;
    let mut f = SQRT_2_OVER_PI * (b_nn * j.j20 + b_pp * j.j02) + v_n * (b_nn * m.m30 + b_pp * m.m12);
    let mut dd = SQRT_2_OVER_PI * j.j_cubed + 1.5 * v_n * (t * m.m10 + b_nn * m.m30 + b_pp * m.m12);
    if let Some(g) = flow.grad_u.filter(|_| flow.has_gradient()) {
        // v at x + σk/2 is v − (σ/2)((k − N)·∇)u; only the φ-even parts survive.
        let h = 0.5 * sigma;
        let (g_nn, g_pp, g_np, g_pn) = (g[1][1], g[p][p], g[1][p], g[p][1]);
        mn -= SQRT_2_OVER_PI * h * (g_nn * (j.j30 - j.j20) + g_pp * j.j12);
        mp -= SQRT_2_OVER_PI * h * (g_np * j.j12 + g_pn * (j.j12 - j.j02));
        f -= h
            * (g_nn * (b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12))
                + g_pp * (b_nn * m.m22 + b_pp * m.m04));
        dd -= 1.5
            * h
            * (g_nn * (t * (m.m20 - m.m10) + b_nn * (m.m40 - m.m30) + b_pp * (m.m22 - m.m12))
                + g_pp * (t * m.m02 + b_nn * m.m22 + b_pp * m.m04));
    }
    let mut mv = [0.0; 3];
    mv[1] = k * mn;
    mv[p] = k * mp;
    Ok((mv, k * f, kd * dd))
}

/// A sieve boundary for a set of species, assembled once: eqs. (5.13), (5.20)–(5.51).
///
/// Only what the scene needs is evaluated: species that cannot pass get no transport terms;
/// fibre families with R = 0 (isotropic or no vibration) use closed forms; gradient terms
/// only when the flow has a gradient.
#[derive(Debug, Clone, PartialEq)]
pub struct SieveBoundary {
    mesh: SieveMesh,
    vibration: Vibration,
    rule: PhiRule,
    rule_spec: Rule,
    species: Vec<SpeciesOnSieve>,
}

/// Default φ-rule: Gauss–Legendre with 16 nodes on [0, φ_max] (chosen by measurement,
/// `docs/parts/sieve.md`).
pub const DEFAULT_RULE: Rule = Rule::GaussLegendre { order: 16 };

impl SieveBoundary {
    /// Assembles the boundary. `rule` is for the σ_s-weighted φ-integrals (Gauss–Legendre is
    /// allocation-free per evaluation; adaptive is for verification). tr B ≤ 1e150.
    pub fn new(
        mesh: SieveMesh,
        species: &[SieveSpecies],
        vibration: Vibration,
        rule: Rule,
    ) -> Result<Self, BoundaryError> {
        let tr = vibration.trace();
        if tr.is_nan() || tr > TRACE_B_LIMIT {
            return Err(BoundaryError::OutOfRange {
                name: "tr B",
                value: tr,
                range: "[0, 1e150]",
            });
        }
        let phi_rule = match rule {
            Rule::GaussLegendre { order } => {
                GaussLegendre::new(order).map_err(geometry_err)?;
                PhiRule::Nodes(order)
            }
            Rule::Adaptive { .. } => PhiRule::Adaptive(Quadrature::new(rule).map_err(geometry_err)?),
            // The midpoint rule is spectral only for even periodic integrands; the φ-integrands
            // on [0, φ_max] are not, so it would be silently second order here.
            Rule::Periodic { nodes } => {
                return Err(BoundaryError::OutOfRange {
                    name: "phi rule (Rule::Periodic nodes)",
                    value: nodes as f64,
                    range: "not accepted: use Rule::GaussLegendre or Rule::Adaptive (phi-integrands are not periodic)",
                });
            }
        };
        let species = species
            .iter()
            .map(|s| SpeciesOnSieve::build(&mesh, *s, &phi_rule))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            mesh,
            vibration,
            rule: phi_rule,
            rule_spec: rule,
            species,
        })
    }

    /// The species, in the order given.
    pub fn species(&self) -> &[SpeciesOnSieve] {
        &self.species
    }

    /// All rates of species `index` in `flow` (ν_i, T/m_i, slip v_i at x + σ_iN/2, ∇u) with
    /// shielding factor λ_i ∈ [0, 1e6]: eqs. (5.20), (5.27), (5.30), (5.44), (5.49).
    ///
    /// Errors: an index out of range, an invalid flow or λ, or (inputs near the limits) a
    /// rate that is not representable.
    pub fn evaluate(
        &self,
        index: usize,
        flow: &FlowState,
        lambda: f64,
    ) -> Result<SpeciesRates, BoundaryError> {
        let sp = self.species.get(index).ok_or(BoundaryError::OutOfRange {
            name: "species index",
            value: index as f64,
            range: "0 ..= number of species - 1",
        })?;
        flow.validate()?;
        if !(lambda.is_finite() && (0.0..=LAMBDA_LIMIT).contains(&lambda)) {
            return Err(BoundaryError::OutOfRange {
                name: "lambda_i",
                value: lambda,
                range: "[0, 1e6]",
            });
        }
        let b = self.vibration.b();
        let mut out = SpeciesRates::default();
        if sp.can_pass() {
            let (t, bn, vn) = (flow.temperature, b[1][1], flow.slip[1]);
            let (m, mt, et) = transport_rates(flow.nu, t, bn, vn, sp.open);
            out.mass_flux = m;
            out.momentum_transport[1] = mt;
            out.energy_transport = et;
        }
        let e = sp.species.restitution;
        for (a, fam) in sp.families.iter().enumerate() {
            let (m, f, d) = family_rates(fam, sp.species.sigma, e, lambda, flow, b, &self.rule)?;
            out.momentum_by_fibre[a] = m;
            out.energy_supply_by_fibre[a] = f;
            out.dissipation_by_fibre[a] = d;
        }
        for l in 0..3 {
            out.momentum_collisional[l] = out.momentum_by_fibre[0][l] + out.momentum_by_fibre[1][l];
        }
        out.energy_supply = out.energy_supply_by_fibre[0] + out.energy_supply_by_fibre[1];
        out.dissipation = out.dissipation_by_fibre[0] + out.dissipation_by_fibre[1];
        let all = [
            out.mass_flux,
            out.momentum_transport[1],
            out.energy_transport,
            out.momentum_collisional[0],
            out.momentum_collisional[1],
            out.momentum_collisional[2],
            out.energy_supply,
            out.dissipation,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(BoundaryError::NotRepresentable {
                quantity: "sieve rate",
            });
        }
        Ok(out)
    }

    /// What this boundary evaluates, for a flow with (`has_gradient`) or without a velocity
    /// gradient.
    pub fn describe(&self, has_gradient: bool) -> ModelDescription {
        let b = self.vibration.b();
        let method = |p: usize| -> String {
            if b[1][1] == b[p][p] {
                "closed form (R = 0)".to_string()
            } else {
                match self.rule_spec {
                    Rule::GaussLegendre { order } => format!("Gauss-Legendre n = {order} over phi"),
                    Rule::Periodic { nodes } => format!("midpoint n = {nodes} over phi"),
                    Rule::Adaptive { rel_tol, .. } => {
                        format!("adaptive G7/K15 rel_tol = {rel_tol:e} over phi")
                    }
                }
            }
        };
        let mut d = ModelDescription {
            boundary: format!(
                "sieve, S_t = {}, S_tau = {}, {} species",
                self.mesh.s_t(),
                self.mesh.s_tau(),
                self.species.len()
            ),
            ..Default::default()
        };
        let mut any_pass = false;
        for sp in &self.species {
            if sp.can_pass() {
                any_pass = true;
            }
        }
        if any_pass {
            d.terms.push(Term {
                name: "mass flux m_i",
                equation: "eq. (5.20)",
                method: "closed form (erfc)".into(),
            });
            d.terms.push(Term {
                name: "momentum transport M~_i^T",
                equation: "eq. (5.27)",
                method: "closed form (erfc)".into(),
            });
            d.terms.push(Term {
                name: "energy transport E~_i^T",
                equation: "eq. (5.44)",
                method: "closed form (erfc), corrected".into(),
            });
        }
        if self.species.iter().any(|s| !s.can_pass()) {
            d.omitted.push((
                "transport terms of species that cannot pass",
                "sigma_i >= min(S_t, S_tau): no open area",
            ));
        }
        for (name, eq, p) in [
            ("collisional momentum M_it^C (t-fibres)", "eqs. (5.33)/(5.36)", 2),
            (
                "collisional momentum M_itau^C (tau-fibres)",
                "eqs. (5.33)/(5.39)",
                0,
            ),
            ("energy supply F_it (t-fibres)", "eq. (5.50)", 2),
            ("energy supply F_itau (tau-fibres)", "eq. (5.50)", 0),
            ("dissipation D_it (t-fibres)", "eq. (5.51)", 2),
            ("dissipation D_itau (tau-fibres)", "eq. (5.51)", 0),
        ] {
            d.terms.push(Term {
                name,
                equation: eq,
                method: method(p),
            });
        }
        if !has_gradient {
            d.omitted
                .push(("velocity-gradient terms", "the flow has no velocity gradient"));
        }
        d
    }
}
