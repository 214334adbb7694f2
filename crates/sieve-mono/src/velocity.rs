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
        let m_t = self.scene.flow.m_t;
        let h = REL_STEP * m_t;
        let mut accurate = self.scene.clone();
        accurate.solver.preset = PresetName::Accurate;
        accurate.solver.rtol = None;
        let base = Model::new(&accurate)?;
        // The four perturbed states, each warm-started from `state`'s w_top.
        let solve_at = |m: f64| -> Result<QuasiSteady, SieveError> {
            let at = base.with_holdup(m)?;
            at.solve_near(state.w_top).or_else(|_| at.unique_state())
        };
        let states = [
            solve_at(m_t - h)?,
            solve_at(m_t + h)?,
            solve_at(m_t - 0.5 * h)?,
            solve_at(m_t + 0.5 * h)?,
        ];
        // The hold-up above height Y of a state: m(z) at depth z = β − Y.
        let above = |s: &QuasiSteady, y: f64| -> Option<f64> {
            let z = s.base.depth - y;
            if z < 0.0 {
                return None;
            }
            s.shot().trajectory.at(z).map(|st| st[3])
        };
        let top = states
            .iter()
            .map(|s| s.base.depth)
            .fold(state.base.depth, f64::min);
        let nu_m = self.nu_m;
        let mut out = VelocityProfile {
            y: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
            dp_dm: Vec::with_capacity(n),
            dp_dm_error: Vec::with_capacity(n),
            step: h,
        };
        for i in 0..n {
            let y = if i == n - 1 {
                top
            } else {
                top * i as f64 / (n - 1) as f64
            };
            let p: Vec<f64> = match states.iter().map(|s| above(s, y)).collect::<Option<Vec<f64>>>() {
                Some(p) => p,
                None => continue,
            };
            let d1 = (p[1] - p[0]) / (2.0 * h);
            let d2 = (p[3] - p[2]) / h;
            let d = d2 + (d2 - d1) / 3.0;
            let Some((nu, _)) = state.at(y, nu_m) else {
                continue;
            };
            out.y.push(y);
            out.dp_dm.push(d);
            out.dp_dm_error.push((d2 - d1).abs() / 3.0);
            out.u.push(-state.m_dot * d / nu);
        }
        Ok(out)
    }
}
