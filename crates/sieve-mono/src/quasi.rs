//! Quasi-steady states (§6.3): every root of the sieve's energy residual in w_top at the
//! scene's hold-up, each checked by hydrostatics and the global energy balance, with its
//! flow rate ṁ₁ (6.34) and profiles.

use rayon::prelude::*;
use solve::ode::OdeConfig;
use solve::pool::in_pool;
use solve::shooting::{self, Fidelity, Found, Rejected, Shooting};

use crate::SieveError;
use crate::model::{BaseState, Model, N_STATE, Shot, SolverRecord};

/// The largest pressure P₀(β)/m_t an accepted state may carry at its free surface: the free
/// surface at ν = `flow.nu_top` stands for P = 0 (6.31); a hot, thin bed needs a smaller
/// `flow.nu_top`.
pub const SURFACE_PRESSURE_TOLERANCE: f64 = 1e-3;

/// One quasi-steady state.
#[derive(Debug, Clone)]
pub struct QuasiSteady {
    /// The free-surface temperature w_top (the shooting unknown).
    pub w_top: f64,
    /// The state at the mesh and the sieve's balances.
    pub base: BaseState,
    /// ṁ₁: the flow rate through the sieve by the model's flux law (effusion, eq. (6.34)
    /// corrected, by default; [`crate::flux`]), in ρ_p σ √(gσ) per unit area.
    pub m_dot: f64,
    /// The name of the flux law that gave `m_dot`.
    pub flux_law: &'static str,
    /// The root: bracket, error estimate, evaluations.
    pub root: RootRecord,
    /// |P₀(0) − P₀(β) − m_t|/m_t: hydrostatics, (6.24) integrated (the accuracy of the
    /// integration).
    pub hydrostatic_residual: f64,
    /// P₀(β)/m_t: the pressure the free surface at ν = `flow.nu_top` still carries, which the
    /// free-surface condition (6.31) sets to 0 (small for every state accepted).
    pub surface_pressure: f64,
    /// |Q₀(0) − ∫Γ₀ dY| relative to the gross energy throughput (|Q₀| + ∫Γ₀ + 𝓕 + 𝓓 + |Ẽ^T|
    /// + (3/2)ṁ₁w₀²): the global energy balance, (6.25) integrated.
    pub energy_balance_residual: f64,
    /// The branch of states through this one, to first order in the hold-up (`None` where
    /// the root was not refined by secant rounds, or for the conditions at the centres):
    /// what [`Model::solve_continued`] predicts from.
    pub tangent: Option<Tangent>,
    pub(crate) shot: Shot,
}

/// d ln w_top/d m_t along a branch of quasi-steady states at the hold-up `m_t`: by the
/// implicit function theorem on r(w_top, m_t) = 0, −(∂r/∂m_t)/(w_top ∂r/∂w_top), with
/// ∂r/∂w_top the accepted secant round's chord and ∂r/∂m_t the residual of the root's own
/// column cut a little higher (`Model::residual_holdup_slope`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// The hold-up of the state.
    pub m_t: f64,
    /// d ln w_top/d m_t there.
    pub dln_w_dm: f64,
}

/// How a root was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootRecord {
    /// The bracket it was refined from: the scan's, or for a continued root
    /// ([`Model::solve_continued`]) the accepted point and the root of its last step.
    pub bracket: (f64, f64),
    /// The residual at the root.
    pub residual: f64,
    /// Residual evaluations of the refinement.
    pub evaluations: usize,
    /// The error estimate of w_top.
    pub w_top_error: f64,
}

/// Profiles on a uniform grid in Y (mesh at Y = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Profiles {
    /// Height above the mesh.
    pub y: Vec<f64>,
    /// ν₀(Y).
    pub nu: Vec<f64>,
    /// w₀(Y).
    pub w: Vec<f64>,
}

/// Every quasi-steady state at the scene's hold-up.
#[derive(Debug, Clone)]
pub struct QuasiSteadyStates {
    /// The states, in increasing w_top.
    pub states: Vec<QuasiSteady>,
    /// Brackets that gave no accepted state, with the reason.
    pub rejected: Vec<Rejected<SieveError>>,
    /// The settings used.
    pub settings: SolverRecord,
}

impl QuasiSteady {
    /// The trajectory from the free surface.
    #[must_use]
    pub fn shot(&self) -> &Shot {
        &self.shot
    }

    /// ν₀ and w₀ at height `y` above the mesh; `None` outside [0, β].
    #[must_use]
    pub fn at(&self, y: f64, nu_m: f64) -> Option<(f64, f64)> {
        let zb = self.base.depth;
        if !(0.0..=zb).contains(&y) {
            return None;
        }
        // Below the evaluation plane (the centres' reading), the layer has the column's end
        // values.
        let end = self.shot.end_depth();
        let s = self.shot.state_at_depth((zb - y).min(end))?;
        Some((nu_m / (1.0 + (-s[0]).exp()), s[1].exp()))
    }

    /// The state at any height y ≥ 0 in the depth layout [x, ln w, H, m, ∫Γ] (m: P₀ − P_top,
    /// the hold-up above y). Up to the free surface β it is the column's (below the evaluation
    /// plane, its end values); above β the column's dilute top continued as the isothermal
    /// atmosphere it is there ((6.24) with (6.26) in the dilute limit: H = 0,
    /// P₀ = νw_top², so ν = ν_top·e^{−(y−β)/w_top²} and
    /// m = P_top(e^{−(y−β)/w_top²} − 1)): the state a smaller `flow.nu_top` would have
    /// integrated, where the first-order surface L lies above β. `None` below 0 or
    /// non-finite.
    #[must_use]
    pub fn state_at_height(&self, y: f64, nu_m: f64) -> Option<[f64; N_STATE]> {
        let zb = self.base.depth;
        if !(y.is_finite() && y >= 0.0) {
            return None;
        }
        if y <= zb {
            let end = self.shot.end_depth();
            return self.shot.state_at_depth((zb - y).min(end));
        }
        let top = self.shot.trajectory.ys.first()?;
        let t = self.w_top * self.w_top;
        let decay = (-(y - zb) / t).exp();
        let nu_top = nu_m / (1.0 + (-top[0]).exp());
        let nu = nu_top * decay;
        let x = (nu / (nu_m - nu)).ln();
        Some([x, top[1], 0.0, self.shot.surface_pressure * (decay - 1.0), 0.0])
    }
}

/// The residual for `solve::shooting`: the scan's tolerance, an intermediate one, or the
/// preset's. Scan batches and paired shots run on the machine's cores (the results do not
/// depend on the number of threads).
pub(crate) struct SieveShooting<'a> {
    pub(crate) model: &'a Model,
}

impl SieveShooting<'_> {
    fn ode(&self, fidelity: Fidelity) -> OdeConfig {
        let r = &self.model.record;
        match fidelity {
            Fidelity::Scan => r.scan_ode,
            Fidelity::Full => r.ode,
            Fidelity::Intermediate(rtol) => r.ode.with_rtol(rtol),
        }
    }
}

impl Shooting for SieveShooting<'_> {
    type Error = SieveError;
    type Shot = (Shot, BaseState);

    fn value(&self, w: f64, fidelity: Fidelity) -> Result<f64, SieveError> {
        self.model.residual(w, &self.ode(fidelity))
    }

    fn shot(&self, w: f64) -> Result<(f64, (Shot, BaseState)), SieveError> {
        let shot = self.model.shoot(w, &self.model.record.ode, true)?;
        let base = self.model.base(&shot)?;
        Ok((base.residual, (shot, base)))
    }

    fn scan_values(&self, ws: &[f64]) -> Vec<Result<f64, SieveError>> {
        ws.par_iter().map(|&w| self.value(w, Fidelity::Scan)).collect()
    }

    fn values(&self, ws: &[f64], fidelity: Fidelity) -> Vec<Result<f64, SieveError>> {
        ws.par_iter().map(|&w| self.value(w, fidelity)).collect()
    }

    fn pair(&self, [x0, x1]: [f64; 2], fidelity: Fidelity) -> [Result<f64, SieveError>; 2] {
        let (a, b) = rayon::join(|| self.value(x0, fidelity), || self.value(x1, fidelity));
        [a, b]
    }

    fn shot_and_value(
        &self,
        x0: f64,
        x1: f64,
    ) -> (
        Result<(f64, (Shot, BaseState)), SieveError>,
        Result<f64, SieveError>,
    ) {
        rayon::join(|| self.shot(x0), || self.value(x1, Fidelity::Full))
    }
}

impl Model {
    /// Every quasi-steady state at the scene's hold-up (§6.3): the roots of the energy
    /// residual at the sieve in w_top (`solve::shooting::all_roots` over
    /// `solver.w_top_min..w_top_max`, log-spaced), each accepted when hydrostatics and the
    /// global energy balance hold to `solver.check_tolerance`.
    ///
    /// # Errors
    /// [`SieveError::NoQuasiSteadyState`] when the residual has no root in the range;
    /// [`SieveError::NoEvaluablePoint`] when no scan point could be integrated;
    /// [`SieveError::AllRejected`] when every root failed a check; solver errors for bad
    /// settings.
    pub fn solve(&self) -> Result<QuasiSteadyStates, SieveError> {
        in_pool(|| self.solve_in_pool())
    }

    fn solve_in_pool(&self) -> Result<QuasiSteadyStates, SieveError> {
        let problem = SieveShooting { model: self };
        let roots = shooting::all_roots(&problem, &self.shooting, |f| self.accept(f))?;
        if roots.accepted.is_empty() && !roots.rejected.is_empty() {
            return Err(SieveError::AllRejected {
                m_t: self.scene.flow.m_t,
                rejected: roots.rejected,
            });
        }
        if roots.accepted.is_empty() {
            let (a, b) = self.shooting.range;
            let evaluated: Vec<(f64, f64)> = roots.evaluated().collect();
            if let (true, Some(cause)) = (evaluated.is_empty(), roots.first_error) {
                return Err(SieveError::NoEvaluablePoint {
                    m_t: self.scene.flow.m_t,
                    w_min: a,
                    w_max: b,
                    points: roots.samples.len(),
                    cause: Box::new(cause),
                });
            }
            return Err(SieveError::NoQuasiSteadyState {
                m_t: self.scene.flow.m_t,
                w_min: a,
                w_max: b,
                points: roots.samples.len(),
                evaluated: evaluated.len(),
                r_first: evaluated.first().map_or(f64::NAN, |s| s.1),
                r_last: evaluated.last().map_or(f64::NAN, |s| s.1),
            });
        }
        Ok(QuasiSteadyStates {
            states: roots.accepted,
            rejected: roots.rejected,
            settings: self.record,
        })
    }

    /// A found root as a state, if its physics checks hold.
    pub(crate) fn accept(&self, f: Found<(Shot, BaseState)>) -> Result<QuasiSteady, SieveError> {
        let (shot, base) = f.shot;
        let m_t = self.scene.flow.m_t;
        let p_top = self
            .closure
            .eval(self.scene.flow.nu_top)
            .and_then(|c| c.pressure(f.x))
            .map_err(SieveError::from)?;
        // The column holds m_t less the layer below the evaluation plane.
        let hydrostatic_residual = (base.pressure - p_top - (m_t - base.layer)).abs() / m_t;
        let surface_pressure = p_top / m_t;
        // Relative to the gross energy throughput at the sieve, so that it stays defined as
        // e → 1 (no dissipation: Q₀ = ∫Γ₀ = 0, while the sieve still supplies and dissipates).
        let r = &base.rates;
        let gross = base.energy_flux.abs()
            + base.dissipated.abs()
            + r.energy_supply.abs()
            + r.dissipation.abs()
            + r.energy_transport.abs()
            + (1.5 * r.mass_flux * base.w * base.w).abs();
        let energy_balance_residual = if gross > 0.0 {
            (base.energy_flux - base.dissipated).abs() / gross
        } else {
            0.0
        };
        let tol = self.record.check_tolerance;
        for (check, value, tolerance) in [
            ("hydrostatics", hydrostatic_residual, tol),
            ("the global energy balance", energy_balance_residual, tol),
            (
                "the free-surface condition P = 0 (6.31) (lower flow.nu_top)",
                surface_pressure,
                SURFACE_PRESSURE_TOLERANCE,
            ),
        ] {
            // NaN fails too.
            if value.is_nan() || value > tolerance {
                return Err(SieveError::CheckFailed {
                    w_top: f.x,
                    check,
                    value,
                    tolerance,
                });
            }
        }
        let tangent = f.slope.and_then(|r_w| {
            let r_m = self.residual_holdup_slope(&shot, base.residual)?;
            let dln_w_dm = -r_m / (f.x * r_w);
            dln_w_dm.is_finite().then_some(Tangent { m_t, dln_w_dm })
        });
        Ok(QuasiSteady {
            tangent,
            w_top: f.x,
            m_dot: self.flux.mass_flux(&base, m_t),
            flux_law: self.flux.name(),
            base,
            root: RootRecord {
                bracket: f.bracket,
                residual: f.residual,
                evaluations: f.evaluations,
                w_top_error: f.error,
            },
            hydrostatic_residual,
            surface_pressure,
            energy_balance_residual,
            shot,
        })
    }
}

impl QuasiSteady {
    /// ν₀ and w₀ on `n` points uniform in Y from the mesh to the free surface.
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] (`profile.points`) for n outside [2, 100000].
    pub fn profiles(&self, n: usize, nu_m: f64) -> Result<Profiles, SieveError> {
        if !(2..=100_000).contains(&n) {
            return Err(SieveError::OutOfRange {
                key: "profile.points",
                value: n as f64,
                range: "[2, 100000]",
            });
        }
        let top = self.base.depth;
        let mut p = Profiles {
            y: Vec::with_capacity(n),
            nu: Vec::with_capacity(n),
            w: Vec::with_capacity(n),
        };
        for i in 0..n {
            let y = if i == n - 1 {
                top
            } else {
                top * i as f64 / (n - 1) as f64
            };
            let (nu, w) = self.at(y, nu_m).ok_or(SieveError::OutOfRange {
                key: "profile.y",
                value: y,
                range: "[0, depth]",
            })?;
            p.y.push(y);
            p.nu.push(nu);
            p.w.push(w);
        }
        Ok(p)
    }
}
