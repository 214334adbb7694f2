//! The mean velocity normal to the sieve, u₁(Y), eqs. (6.36)–(6.37) corrected.
//!
//! With dm_t/dt = −ṁ₁, the balance of mass (6.1) at first order is
//! −ṁ₁ ∂ν₀/∂m_t + d(ν₀u₁)/dY = 0 ((6.36) is printed with +ṁ₁). Integrated from Y to the free
//! surface, where ν₀u₁ → 0, with ∫_Y^β ν₀ dY' = P₀(Y) ((6.24) and P₀(β) = 0):
//!
//! u₁(Y) = −(ṁ₁/ν₀(Y)) ∂P₀/∂m_t|_Y,
//!
//! negative (the bed moves down); at the mesh ∂P₀(0)/∂m_t = 1 and ν₀u₁(0) = −ṁ₁, the mass
//! balance (6.10) — the printed (6.37) lacks the minus (u positive downward), `docs/errata.md`.
//!
//! ∂P₀/∂m_t at fixed height Y is a Richardson-extrapolated central difference of P₀(Y; m_t)
//! = (the hold-up above Y) between quasi-steady states at m_t ± h and m_t ± h/2, each solved at
//! the accurate preset (rtol 1e-12), with the difference of the two orders as its error
//! estimate: not a difference of two loosely converged solves.

use crate::SieveError;
use crate::model::Model;
use crate::quasi::QuasiSteady;
use crate::scene::PresetName;

/// u₁ on a grid of heights, with ∂P₀/∂m_t and its error estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityProfile {
    /// Heights above the mesh (the part of the requested grid below every perturbed state's
    /// free surface).
    pub y: Vec<f64>,
    /// u₁(Y), in √(gσ) (negative: downward).
    pub u: Vec<f64>,
    /// ∂P₀/∂m_t at each Y (1 at the mesh, falling to 0 at the free surface).
    pub dp_dm: Vec<f64>,
    /// The estimated absolute error of each ∂P₀/∂m_t (|D(h/2) − D(h)|/3).
    pub dp_dm_error: Vec<f64>,
    /// The step h of the difference.
    pub step: f64,
}

/// The relative step h/m_t of the central difference (its truncation error ~ h², the
/// accurate preset's noise ~ 1e-12/h).
const REL_STEP: f64 = 1e-3;

/// Derivatives with respect to the hold-up at fixed height: Richardson-extrapolated central
/// differences between four quasi-steady states at m_t ± h, m_t ± h/2, solved at the accurate
/// preset (module docs).
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// The states at m_t − h, m_t + h, m_t − h/2, m_t + h/2.
    states: [QuasiSteady; 4],
    /// The step h.
    pub step: f64,
    pub(crate) nu_m: f64,
}

/// ∂/∂m_t at one height, each with its error estimate |D(h/2) − D(h)|/3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives {
    /// ∂P₀/∂m_t (the hold-up above Y).
    pub pressure: f64,
    /// Its error estimate.
    pub pressure_error: f64,
    /// ∂ν₀/∂m_t.
    pub nu: f64,
    /// ∂𝒯₀/∂m_t.
    pub temperature: f64,
}

impl Sensitivity {
    /// The four perturbed states around `state` (a state of `model`).
    ///
    /// # Errors
    /// The perturbed solves' errors (e.g. a hold-up at the end of the accepted range).
    pub fn new(model: &Model, state: &QuasiSteady) -> Result<Self, SieveError> {
        let m_t = model.scene.flow.m_t;
        let h = REL_STEP * m_t;
        let mut accurate = model.scene.clone();
        accurate.solver.preset = PresetName::Accurate;
        accurate.solver.rtol = None;
        let base = model.carry_to(Model::new(&accurate)?);
        let solve_at = |m: f64| -> Result<QuasiSteady, SieveError> {
            let at = base.with_holdup(m)?;
            at.solve_continued(state).or_else(|_| at.unique_state())
        };
        Ok(Sensitivity {
            states: [
                solve_at(m_t - h)?,
                solve_at(m_t + h)?,
                solve_at(m_t - 0.5 * h)?,
                solve_at(m_t + 0.5 * h)?,
            ],
            step: h,
            nu_m: model.nu_m,
        })
    }

    /// The lowest free surface of the perturbed states: the derivatives exist below it.
    #[must_use]
    pub fn top(&self) -> f64 {
        self.states
            .iter()
            .map(|s| s.base.depth)
            .fold(f64::INFINITY, f64::min)
    }

    /// The derivatives at height `y` ≥ 0 (above a perturbed state's free surface, its
    /// isothermal atmosphere stands in: beyond [`Self::top`] they are the derivatives of a
    /// surface layer, not of the bed).
    #[must_use]
    pub fn at(&self, y: f64) -> Option<Derivatives> {
        let mut v = [[0.0; 3]; 4];
        for (k, s) in self.states.iter().enumerate() {
            // Above a perturbed state's free surface its isothermal atmosphere continues it
            // (`QuasiSteady::state_at_height`), so that the derivatives exist up to and above
            // the unperturbed state's own surface (the corrected height L lies near it).
            let st = s.state_at_height(y, self.nu_m)?;
            let nu = self.nu_m / (1.0 + (-st[0]).exp());
            let w = st[1].exp();
            v[k] = [st[3], nu, w * w];
        }
        let h = self.step;
        let rich = |i: usize| {
            let d1 = (v[1][i] - v[0][i]) / (2.0 * h);
            let d2 = (v[3][i] - v[2][i]) / h;
            (d2 + (d2 - d1) / 3.0, (d2 - d1).abs() / 3.0)
        };
        let (pressure, pressure_error) = rich(0);
        Some(Derivatives {
            pressure,
            pressure_error,
            nu: rich(1).0,
            temperature: rich(2).0,
        })
    }
}

impl Model {
    /// u₁(Y) of `state` (a quasi-steady state of this model) on `n` heights uniform from the
    /// mesh to the free surface (module docs).
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] (`profile.points`) for n outside [2, 100000]; the perturbed
    /// solves' errors (e.g. a hold-up at the end of the accepted range).
    pub fn velocity_profile(&self, state: &QuasiSteady, n: usize) -> Result<VelocityProfile, SieveError> {
        if !(2..=100_000).contains(&n) {
            return Err(SieveError::OutOfRange {
                key: "profile.points",
                value: n as f64,
                range: "[2, 100000]",
            });
        }
        let sens = Sensitivity::new(self, state)?;
        let top = sens.top().min(state.base.depth);
        let mut out = VelocityProfile {
            y: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
            dp_dm: Vec::with_capacity(n),
            dp_dm_error: Vec::with_capacity(n),
            step: sens.step,
        };
        for i in 0..n {
            let y = if i == n - 1 {
                top
            } else {
                top * i as f64 / (n - 1) as f64
            };
            let (Some(d), Some((nu, _))) = (sens.at(y), state.at(y, self.nu_m)) else {
                continue;
            };
            out.y.push(y);
            out.dp_dm.push(d.pressure);
            out.dp_dm_error.push(d.pressure_error);
            out.u.push(-state.m_dot * d.pressure / nu);
        }
        Ok(out)
    }
}
