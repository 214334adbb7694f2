//! First-order corrections (§6.4, Appendix 2): the linear problem for P₁, 𝒯₁, Q₁ and ν₁ on the
//! quasi-steady state, with the finite depth L, and the corrected flow rate.
//!
//! The equations, with dm_t/dt = −ṁ₁ (the text's +ṁ₁ ∂/∂m_t in (6.44), (6.50) has the sign of
//! (6.36), corrected as there; `docs/errata.md`), upward in Y from the mesh:
//! - P₁' = −ν₁ (6.43);
//! - 𝒯₁' = (−2k₁𝒯₀H₀ − Q₁)/k₀ (6.48);
//! - Q₁' = (3/2)ν₀(ṁ₁ ∂𝒯₀/∂m_t − 2u₁𝒯₀H₀) − P₀u₁' − Γ₁ (6.50) corrected;
//! - ν₁ from (6.46), k₁ from (6.49), Γ₁ the linearisation of (6.7),
//!   (24(1−e)w₀/√π)[(G₀ + ν₀G₀')𝒯₀ν₁ + (3/2)ν₀G₀𝒯₁] ((6.51) is printed with k₁'s factor
//!   𝓜₀/(2𝒯₀) on 𝒯₁);
//! - u₁ = −(ṁ₁/ν₀)∂P₀/∂m_t and u₁' from it (`velocity`), ∂P₀/∂m_t, ∂ν₀/∂m_t, ∂𝒯₀/∂m_t from
//!   [`Sensitivity`].
//!
//! At the mesh, P₁(0) = 0 (6.55); the momentum condition (6.57) corrected, P₁ = M₁^C − M̃₁^T,
//! fixes λ₁ (P₁ at the sieve is linear in λ₁), and the energy condition (6.58) corrected gives
//! Q₁(0) (`boundary::sieve::first_order`). The integration stops at the height L where
//! P₀ + P₁ = 0 (6.54); the unknown 𝒯₁(0) is found by secant iteration until Q₀(L) + Q₁(L) = 0
//! (6.56), as the text does by Newton–Raphson. The corrected flow rate is (6.11) at
//! ν₀ + ν₁, 𝒯₀ + 𝒯₁, u₁ and λ₀ + λ₁ at the mesh.

use boundary::sieve::first_order::{FirstOrderRates, Perturbation, ZerothOrder};
use kinetic::Coefficients;
use solve::SolveError;
use solve::ode::{Method, OdeConfig, OdeSystem, Trajectory, integrate, integrate_to_end};

use crate::SieveError;
use crate::model::{Model, N_STATE};
use crate::quasi::QuasiSteady;
use crate::velocity::Sensitivity;

/// The zeroth-order fields and their hold-up derivatives at one height.
struct Fields {
    co: Coefficients,
    nu: f64,
    w: f64,
    t: f64,
    big_h: f64,
    pressure: f64,
    u: f64,
    du: f64,
    dt_dm: f64,
}

impl Fields {
    /// The zeroth-order energy flux Q₀ = −2k₀𝒯₀H₀ here, eqs. (6.5), (6.6), (6.28).
    fn energy_flux(&self) -> Result<f64, SieveError> {
        Ok(-2.0 * self.co.conductivity(self.t)? * self.t * self.big_h)
    }
}

/// The first-order problem on one quasi-steady state.
struct FirstOrder<'a> {
    model: &'a Model,
    state: &'a QuasiSteady,
    sens: &'a Sensitivity,
}

const SQRT_PI: f64 = 1.772_453_850_905_516;

/// The default energy-condition tolerance of the first-order correction (relative to |Q₀(0)|),
/// as `granbc` and corrected histories use it.
pub const FIRST_ORDER_TOLERANCE: f64 = 1e-10;
/// The default bound on the secant iterations of the first-order correction.
pub const FIRST_ORDER_ITERATIONS: usize = 50;

/// The typed failure of a first-order integration in Y that stopped at x. Above β the
/// atmosphere is as thin as w_top²: a trial that reaches it without P₀ + P₁ falling to P_top is
/// one whose corrected pressure does not vanish. Below β a step too small for Y is the top
/// layer of a deep bed, whose scales (w_top² ≈ 1e-19 at m_t = 40) lie below the resolution of
/// Y near β (~1e-14 β).
fn first_order_failure(e: SolveError<SieveError>, beta: f64) -> SieveError {
    match e {
        SolveError::StepSizeTooSmall { x, .. }
        | SolveError::MaxSteps { x, .. }
        | SolveError::NonFinite { x }
            if x > beta =>
        {
            SieveError::FirstOrder {
                reason: "the corrected pressure P0 + P1 does not vanish below the free surface",
                value: x,
            }
        }
        SolveError::StepSizeTooSmall { x, .. } => SieveError::FirstOrder {
            reason: "the integration in Y cannot resolve the bed's top layer (thinner than the resolution of Y near the free surface: a bed this deep is corrected only to zeroth order)",
            value: x,
        },
        other => SieveError::from(other),
    }
}

/// How far above β (in scale heights w_top² of the free surface's atmosphere) the corrected
/// surface L is searched: P₀ + P₁ reaches P_top within it unless P₁(β)/P_top > e^60.
const ATMOSPHERE_HEIGHTS: f64 = 60.0;

impl FirstOrder<'_> {
    fn fields(&self, y: f64) -> Result<Fields, SieveError> {
        let m = self.model;
        let st: [f64; N_STATE] = self
            .state
            .state_at_height(y, m.nu_m)
            .ok_or(SieveError::OutOfRange {
                key: "Y",
                value: y,
                range: "[0, inf)",
            })?;
        let co = m.closure.eval_logit(st[0])?;
        let nu = co.nu();
        let w = st[1].exp();
        let t = w * w;
        let big_h = st[2];
        let d = self.sens.at(y).ok_or(SieveError::OutOfRange {
            key: "Y",
            value: y,
            range: "below the perturbed states' free surfaces",
        })?;
        let m_dot = self.state.m_dot;
        let dnu = co.dnu0_dy_sieve(t, big_h)?;
        let u = -m_dot * d.pressure / nu;
        // u₁' with d(∂P₀/∂m_t)/dY = −∂ν₀/∂m_t.
        let du = m_dot * (d.nu / nu + d.pressure * dnu / (nu * nu));
        Ok(Fields {
            pressure: co.pressure(w)?,
            co,
            nu,
            w,
            t,
            big_h,
            u,
            du,
            dt_dm: d.temperature,
        })
    }

    /// ν₁ from (6.46), k₁ from (6.49), Γ₁ from the linearised (6.7), at the fields `f`.
    fn algebraic(&self, f: &Fields, p1: f64, t1: f64) -> Result<(f64, f64, f64), SieveError> {
        let co = &f.co;
        let g = co.g();
        let e = co.e()?.value;
        let g0 = co.g0();
        let g2m = co.g2_m();
        let one_4g = 1.0 + 4.0 * g.value;
        let mu = 8.0 * f.nu * g.value * f.w / (5.0 * SQRT_PI);
        let nu1 = (3.0 * (p1 - f.nu * one_4g * t1) + mu * (5.0 + 4.0 * e) * f.du)
            / (3.0 * f.t * (one_4g + 4.0 * f.nu * g.slope));
        // νG𝓜 = G²𝓜/g₀ and its slope in ν.
        let ngm = g2m.value / g0.value;
        let dngm = (g2m.slope * g0.value - g2m.value * g0.slope) / (g0.value * g0.value);
        let k1 = 4.0 * f.w / SQRT_PI * (dngm * nu1 + ngm * t1 / (2.0 * f.t));
        let one_minus_e = self.model.e.one_minus();
        let gamma1 = 24.0 * one_minus_e * f.w / SQRT_PI
            * ((g.value + f.nu * g.slope) * f.t * nu1 + 1.5 * f.nu * g.value * t1);
        Ok((nu1, k1, gamma1))
    }
}

impl OdeSystem<3> for FirstOrder<'_> {
    type Error = SieveError;

    fn rhs(&self, y: f64, s: &[f64; 3]) -> Result<[f64; 3], SieveError> {
        let f = self.fields(y)?;
        let (p1, t1, q1) = (s[0], s[1], s[2]);
        let (nu1, k1, gamma1) = self.algebraic(&f, p1, t1)?;
        let k0 = f.co.conductivity(f.t)?;
        let dp1 = -nu1;
        let dt1 = (-2.0 * k1 * f.t * f.big_h - q1) / k0;
        let dq1 = 1.5 * f.nu * (self.state.m_dot * f.dt_dm - 2.0 * f.u * f.t * f.big_h)
            - f.pressure * f.du
            - gamma1;
        Ok([dp1, dt1, dq1])
    }
}

/// One shot of the secant iteration on 𝒯₁(0).
struct Trial {
    residual: f64,
    depth: f64,
    nu1: f64,
    lambda1: f64,
    /// δṁ.
    dm: f64,
    /// ṁ₀.
    m0: f64,
    profile: Vec<[f64; 4]>,
    trajectory: Trajectory<3>,
}

/// The first-order corrected state (§6.4).
#[derive(Debug, Clone)]
pub struct Corrected {
    /// The corrected height L of the bed (P₀ + P₁ = 0 there, (6.54)).
    pub depth: f64,
    /// 𝒯₁(0), the shooting unknown.
    pub t1_base: f64,
    /// ν₁(0).
    pub nu1_base: f64,
    /// λ₁ from (6.57) corrected.
    pub lambda1: f64,
    /// The corrected flow rate: (6.11) at ν₀ + ν₁, 𝒯₀ + 𝒯₁, u₁, λ₀ + λ₁ at the mesh.
    pub m_dot: f64,
    /// The first-order flow rate ṁ₀ + δṁ (the linearisation of (6.11)).
    pub m_dot_linear: f64,
    /// (ṁ − ṁ₀)/ṁ₀: how large the correction is.
    pub correction: f64,
    /// The energy condition at L, (Q₀ + Q₁)(L)/|Q₀(0)|, at the accepted 𝒯₁(0).
    pub residual: f64,
    /// Secant iterations on 𝒯₁(0).
    pub iterations: usize,
    /// The corrected profiles: Y, ν₀ + ν₁, w = √(𝒯₀ + 𝒯₁), P₀ + P₁, up to L (at the
    /// integration's steps; [`Corrected::pressure_at`] anywhere).
    pub profile: Vec<[f64; 4]>,
    /// (P₁, 𝒯₁, Q₁) in Y, with its dense output.
    pub(crate) trajectory: Trajectory<3>,
    /// The quasi-steady state corrected.
    pub(crate) zeroth: QuasiSteady,
    /// Its hold-up derivatives (four accurate solves), reused by
    /// [`Model::corrected_velocity`].
    pub(crate) sens: Sensitivity,
}

impl Corrected {
    /// The corrected pressure P₀ + P₁ − P_top at height `y` ∈ [0, L]: the hold-up above y
    /// (0 at L).
    #[must_use]
    pub fn pressure_at(&self, y: f64) -> Option<f64> {
        if !(0.0..=self.depth).contains(&y) {
            return None;
        }
        let p1 = self.trajectory.at(y)?[0];
        let st = self.zeroth.state_at_height(y, self.sens.nu_m)?;
        Some(st[3] + p1)
    }
}

impl Model {
    /// The first-order corrections of `state` (a quasi-steady state of this model): the
    /// problem of the module docs, 𝒯₁(0) by secant iteration to `tol` in the energy condition
    /// (relative to |Q₀(0)|), at most `max_iterations`.
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] for bad settings; [`SieveError::FirstOrder`] when the
    /// integration does not reach P₀ + P₁ = 0 or the iteration does not converge; the
    /// perturbed solves', closure and rate errors.
    pub fn first_order(
        &self,
        state: &QuasiSteady,
        tol: f64,
        max_iterations: usize,
    ) -> Result<Corrected, SieveError> {
        if !(tol.is_finite() && (1e-14..=1e-2).contains(&tol)) {
            return Err(SieveError::OutOfRange {
                key: "first_order.tolerance",
                value: tol,
                range: "[1e-14, 1e-2]",
            });
        }
        if !(1..=200).contains(&max_iterations) {
            return Err(SieveError::OutOfRange {
                key: "first_order.max_iterations",
                value: max_iterations as f64,
                range: "[1, 200]",
            });
        }
        let sens = Sensitivity::new(self, state)?;
        let problem = FirstOrder {
            model: self,
            state,
            sens: &sens,
        };
        // The corrected surface L is where P₀ + P₁ falls to the zeroth order's free-surface
        // pressure P_top (the zeroth order's own surface criterion, ν = ν_top). It lies below β
        // where P₁ < 0 at the top, above it where P₁ > 0 (a strongly vibrated bed): there the
        // zeroth order continues as its isothermal atmosphere, in which P₀ + P₁ decays with
        // the scale height w_top², so L − β ≈ w_top² ln(1 + P₁(β)/P_top); searched up to
        // ATMOSPHERE_HEIGHTS scale heights above β.
        let p_top = state.shot().surface_pressure;
        let top = state.base.depth + ATMOSPHERE_HEIGHTS * state.w_top * state.w_top;
        let f0 = problem.fields(0.0)?;
        let q0_base = state.base.energy_flux;
        let zeroth = ZerothOrder {
            nu: state.base.nu,
            w: state.base.w,
            lambda: state.base.lambda,
        };
        let rtol = match self.record.ode.method {
            Method::DormandPrince { rtol, .. } | Method::Dop853 { rtol, .. } => rtol,
            Method::Rk4 { .. } => 1e-9,
        };
        let ode = OdeConfig {
            method: Method::DormandPrince {
                rtol,
                atol: rtol * (state.base.pressure.abs() + q0_base.abs()).max(1e-300),
                initial_step: None,
                max_steps: 100_000,
            },
        };
        // The sieve's conditions at 𝒯₁(0) = τ: ν₁(0) from (6.46) with P₁(0) = 0 (6.55), λ₁ from
        // (6.57) corrected (P₁ at the sieve is linear in λ₁), and the first-order rates there.
        let at_sieve = |tau: f64| -> Result<(f64, f64, FirstOrderRates), SieveError> {
            let (nu1, _, _) = problem.algebraic(&f0, 0.0, tau)?;
            let pert = |lambda: f64| Perturbation {
                nu: nu1,
                temperature: tau,
                lambda,
                u: f0.u,
                dudy: f0.du,
            };
            let r0 = self.sieve.first_order(&zeroth, &pert(0.0))?;
            let r1 = self.sieve.first_order(&zeroth, &pert(1.0))?;
            let lambda1 = -r0.pressure / (r1.pressure - r0.pressure);
            Ok((nu1, lambda1, self.sieve.first_order(&zeroth, &pert(lambda1))?))
        };
        // One shot from 𝒯₁(0) = τ: the boundary values, the integration to L, the residual.
        let shot = |tau: f64| -> Result<Trial, SieveError> {
            let (nu1, lambda1, r) = at_sieve(tau)?;
            let y0 = [0.0, tau, r.energy_flux];
            let event = |y: f64, s: &[f64; 3]| match problem.fields(y) {
                Ok(f) => f.pressure + s[0] - p_top,
                Err(_) => f64::NAN,
            };
            let traj = integrate(&problem, 0.0, y0, top, &ode, Some(&event))
                .map_err(|e| first_order_failure(e, state.base.depth))?;
            let Some((l, s)) = traj.event else {
                return Err(SieveError::FirstOrder {
                    reason: "the corrected pressure P0 + P1 does not vanish below the free surface",
                    value: top,
                });
            };
            let q0_l = problem.fields(l)?.energy_flux()?;
            let residual = (q0_l + s[2]) / q0_base.abs().max(f64::MIN_POSITIVE);
            let profile = traj
                .xs
                .iter()
                .zip(&traj.ys)
                .filter_map(|(&y, s)| {
                    let f = problem.fields(y).ok()?;
                    let (n1, _, _) = problem.algebraic(&f, s[0], s[1]).ok()?;
                    Some([y, f.nu + n1, (f.t + s[1]).max(0.0).sqrt(), f.pressure + s[0]])
                })
                .collect();
            Ok(Trial {
                residual,
                depth: l,
                nu1,
                lambda1,
                dm: r.mass_flux,
                m0: r.zeroth.mass_flux,
                profile,
                trajectory: traj,
            })
        };
        // Secant on τ: the problem is linear in τ but for the dependence of L. The second
        // start is ṁ₁𝒯₀(0), the size of a first-order temperature. A trial whose corrected
        // pressure does not vanish below the free surface (a τ far from the root, with P₁ > 0
        // at the top) is pulled halfway back towards the last good one, at most 30 times.
        let scale = state.m_dot * f0.t;
        let (mut a, mut b) = (0.0, scale);
        let mut iterations = 2;
        let mut ra = match shot(a) {
            Ok(t) => t.residual,
            // 𝒯₁(0) = 0 is too far from the root for its corrected pressure to vanish (a
            // strongly vibrated bed: P₁ grows without bound above β). The energy condition
            // imposed at β instead of L (the same to first order: Q₀(β) = 0 and L − β = O(ε))
            // is linear in τ: two integrations to β predict τ, and the secant starts there.
            Err(SieveError::FirstOrder { .. }) => {
                let at_beta = |tau: f64| -> Result<f64, SieveError> {
                    let (_, _, r) = at_sieve(tau)?;
                    let end = integrate_to_end(
                        &problem,
                        0.0,
                        [0.0, tau, r.energy_flux],
                        state.base.depth,
                        &ode,
                        None,
                    )
                    .map_err(|e| first_order_failure(e, state.base.depth))?;
                    let s = end.ys.last().copied().unwrap_or([f64::NAN; 3]);
                    let q0_b = problem.fields(state.base.depth)?.energy_flux()?;
                    Ok((q0_b + s[2]) / q0_base.abs().max(f64::MIN_POSITIVE))
                };
                let (r0, r1) = (at_beta(0.0)?, at_beta(scale)?);
                iterations += 2;
                let tau = scale * r0 / (r0 - r1);
                if !tau.is_finite() {
                    return Err(SieveError::FirstOrder {
                        reason: "the energy condition at the free surface does not depend on T1(0)",
                        value: r0,
                    });
                }
                (a, b) = (tau, tau + 1e-3 * scale);
                shot(a)?.residual
            }
            Err(e) => return Err(e),
        };
        let mut retreats = 0;
        // The second start, pulled towards the first while its column diverges (a deep bed's
        // cold top amplifies a too large 𝒯₁(0)).
        let mut out = loop {
            match shot(b) {
                Ok(r) => break r,
                Err(SieveError::FirstOrder { .. }) if retreats < 30 => {
                    retreats += 1;
                    iterations += 1;
                    b = a + 0.5 * (b - a);
                }
                Err(e) => return Err(e),
            }
        };
        while out.residual.abs() > tol && iterations < max_iterations {
            let denom = out.residual - ra;
            if denom == 0.0 || !denom.is_finite() {
                break;
            }
            let mut c = b - out.residual * (b - a) / denom;
            let next = loop {
                iterations += 1;
                match shot(c) {
                    Ok(r) => break r,
                    Err(SieveError::FirstOrder { .. }) if retreats < 30 && iterations < max_iterations => {
                        retreats += 1;
                        c = 0.5 * (b + c);
                    }
                    Err(e) => return Err(e),
                }
            };
            a = b;
            ra = out.residual;
            b = c;
            out = next;
        }
        let Trial {
            residual,
            depth,
            nu1: nu1_base,
            lambda1,
            dm,
            m0,
            profile,
            trajectory,
        } = out;
        let full = self.sieve.rates(
            state.base.nu + nu1_base,
            (f0.t + b).max(0.0).sqrt(),
            f0.u,
            f0.du,
            state.base.lambda + lambda1,
        )?;
        Ok(Corrected {
            depth,
            t1_base: b,
            nu1_base,
            lambda1,
            m_dot: full.mass_flux,
            m_dot_linear: m0 + dm,
            correction: (full.mass_flux - m0) / m0,
            residual,
            iterations,
            profile,
            trajectory,
            zeroth: state.clone(),
            sens,
        })
    }
}

/// The corrected mean velocity (6.59) corrected: u(Y) = −(ṁ/ν(Y)) ∂(P₀ + P₁)/∂m_t.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrectedVelocity {
    /// Heights (below every perturbed corrected height).
    pub y: Vec<f64>,
    /// u(Y) (negative: downward).
    pub u: Vec<f64>,
    /// ∂(P₀ + P₁)/∂m_t.
    pub dp_dm: Vec<f64>,
    /// Its error estimate (|D(h/2) − D(h)|/3).
    pub dp_dm_error: Vec<f64>,
}

impl Model {
    /// u(Y) of the corrected state `c` of `state` on `n` heights from the mesh (6.59), its
    /// sign corrected as (6.37): ∂(P₀ + P₁)/∂m_t by a Richardson central difference of the
    /// corrected pressure of four corrected states at m_t ± h, m_t ± h/2 (h = 1e-3 m_t), each
    /// solved with [`Self::first_order`] at `tol`, and ṁ, ν the corrected ones.
    ///
    /// # Errors
    /// As [`Self::first_order`] at the perturbed hold-ups; [`SieveError::OutOfRange`]
    /// (`profile.points`).
    pub fn corrected_velocity(
        &self,
        state: &QuasiSteady,
        c: &Corrected,
        n: usize,
        tol: f64,
    ) -> Result<CorrectedVelocity, SieveError> {
        if !(2..=100_000).contains(&n) {
            return Err(SieveError::OutOfRange {
                key: "profile.points",
                value: n as f64,
                range: "[2, 100000]",
            });
        }
        let m_t = self.scene.flow.m_t;
        let h = 1e-3 * m_t;
        let at = |m: f64| -> Result<Corrected, SieveError> {
            let model = self.with_holdup(m)?;
            let q = model.solve_continued(state).or_else(|_| model.unique_state())?;
            model.first_order(&q, tol, 50)
        };
        let cs = [at(m_t - h)?, at(m_t + h)?, at(m_t - 0.5 * h)?, at(m_t + 0.5 * h)?];
        let top = cs.iter().map(|c| c.depth).fold(c.depth, f64::min);
        let mut out = CorrectedVelocity {
            y: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
            dp_dm: Vec::with_capacity(n),
            dp_dm_error: Vec::with_capacity(n),
        };
        // The fields of `c`'s own state, on the derivatives its correction already computed.
        let problem = FirstOrder {
            model: self,
            state,
            sens: &c.sens,
        };
        for i in 0..n {
            let y = if i == n - 1 {
                top
            } else {
                top * i as f64 / (n - 1) as f64
            };
            let p: Option<Vec<f64>> = cs.iter().map(|c| c.pressure_at(y)).collect();
            let (Some(p), Some(s)) = (p, c.trajectory.at(y)) else {
                continue;
            };
            let d1 = (p[1] - p[0]) / (2.0 * h);
            let d2 = (p[3] - p[2]) / h;
            let d = d2 + (d2 - d1) / 3.0;
            let f = problem.fields(y)?;
            let (nu1, _, _) = problem.algebraic(&f, s[0], s[1])?;
            out.y.push(y);
            out.dp_dm.push(d);
            out.dp_dm_error.push((d2 - d1).abs() / 3.0);
            out.u.push(-c.m_dot * d / (f.nu + nu1));
        }
        Ok(out)
    }
}
