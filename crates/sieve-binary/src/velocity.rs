//! The mean velocities normal to the mesh, u_A(Y) and u_B(Y), eqs. (7.25)–(7.26).
//!
//! With dm_ti/dt = −ṁ_i (ṁ_i ≥ 0 leaving through the mesh), the first-order balances of mass
//! (7.22)–(7.23) are −ṁ_A ∂n_i/∂m_tA − ṁ_B ∂n_i/∂m_tB + ∂(n_iu_i)/∂Y = 0 (printed with +ṁ:
//! the text's ṁ of (7.41) is negative). Integrated from Y to the free surface, where
//! n_iu_i → 0, with N_i(Y) = ∫_Y^β n_i dy:
//!
//! u_i(Y) = −[ṁ_A ∂N_i/∂m_tA + ṁ_B ∂N_i/∂m_tB] / n_i(Y),
//!
//! negative where species i moves down. At the mesh N_A(0) = m_tA and N_B(0) = m_tB/r³, so
//! n_iu_i(0) = −ṁ_i/r_i³: what leaves through the holes (and u_i(0) = 0 for a species that
//! cannot pass).
//!
//! ∂N_i/∂m_tj at fixed height is a Richardson-extrapolated central difference between
//! quasi-steady states at m_tj ± h and m_tj ± h/2, each solved at the accurate preset (rtol
//! 1e-12) warm from the state, with |D(h/2) − D(h)|/3 as its error estimate. The derivatives
//! in m_tB are skipped when ṁ_B = 0 (a species that cannot pass), and those in m_tA when
//! ṁ_A = 0: only what (7.25)–(7.26) multiply by a non-zero rate.

use crate::BinaryError;
use crate::model::Model;
use crate::quasi::QuasiSteady;
use crate::scene::PresetName;

/// The relative step h/m_tj of the central differences (truncation ~ h², the accurate
/// preset's noise ~ 1e-12/h).
const REL_STEP: f64 = 1e-3;

/// u_A, u_B on a grid of heights, with the derivatives and their error estimates.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityProfile {
    /// Heights above the mesh (the requested grid below every perturbed state's free surface).
    pub y: Vec<f64>,
    /// u_A(Y), in √(gσ_A) (negative: downward).
    pub u_a: Vec<f64>,
    /// u_B(Y).
    pub u_b: Vec<f64>,
    /// ∂N_i/∂m_tj at each Y: `dn_dm[k][i][j]` for height k, species i, hold-up j.
    pub dn_dm: Vec<[[f64; 2]; 2]>,
    /// The estimated absolute error of each derivative.
    pub dn_dm_error: Vec<[[f64; 2]; 2]>,
    /// The steps h of the differences in m_tA and m_tB (0 where skipped).
    pub step: [f64; 2],
}

/// (N_A(Y), N_B(Y)): the number of particles of each species above the height Y of `state`
/// (the hold-up of A above, and that of B over r³); `None` above its free surface.
fn above(model: &Model, state: &QuasiSteady, y: f64) -> Option<[f64; 2]> {
    let r3 = model.scene().material.r.powi(3);
    let z = state.base.depth - y;
    if z < 0.0 {
        return None;
    }
    let (s, st) = if z == 0.0 {
        (state.shot.trajectory.xs[0], state.shot.trajectory.ys[0])
    } else {
        state.shot.trajectory.where_component(3, z)?
    };
    let m_a = st[4];
    let m_b = s.exp() - state.shot.surface_pressure - m_a;
    Some([m_a, m_b / r3])
}

impl Model {
    /// u_A and u_B of `state` (a state of this model) at the heights `ys` (those below the
    /// free surface of every perturbed state are kept), (7.25)–(7.26) (module docs).
    ///
    /// # Errors
    /// The perturbed solves' errors (e.g. a hold-up at the end of the accepted range).
    pub fn velocities(&self, state: &QuasiSteady, ys: &[f64]) -> Result<VelocityProfile, BinaryError> {
        let mut accurate = self.scene().clone();
        accurate.solver.preset = PresetName::Accurate;
        accurate.solver.rtol = None;
        let base = Model::new(&accurate)?;
        let f = self.scene().flow;
        let m = [f.m_ta, f.m_tb];
        let centre = base.with_holdups(m[0], m[1])?.solve_near(state)?;
        let wanted = [state.m_dot[0] != 0.0, state.m_dot[1] != 0.0];
        // For each hold-up j: the states at m_j − h, m_j + h, m_j − h/2, m_j + h/2.
        let mut sets: [Option<[QuasiSteady; 4]>; 2] = [None, None];
        let mut step = [0.0; 2];
        for j in 0..2 {
            if !wanted[j] {
                continue;
            }
            let h = REL_STEP * m[j];
            step[j] = h;
            let at = |d: f64| -> Result<QuasiSteady, BinaryError> {
                let mut mm = m;
                mm[j] += d;
                base.with_holdups(mm[0], mm[1])?.solve_near(&centre)
            };
            let (lo, hi) = rayon::join(|| at(-h), || at(h));
            let (lo2, hi2) = rayon::join(|| at(-0.5 * h), || at(0.5 * h));
            sets[j] = Some([lo?, hi?, lo2?, hi2?]);
        }
        let mut out = VelocityProfile {
            y: Vec::new(),
            u_a: Vec::new(),
            u_b: Vec::new(),
            dn_dm: Vec::new(),
            dn_dm_error: Vec::new(),
            step,
        };
        let r3 = self.scene().material.r.powi(3);
        'heights: for &y in ys {
            let Some(here) = self.profile_at(&centre, y) else {
                continue;
            };
            let n_here = [here.nu_a, here.nu_b];
            let mut d = [[0.0; 2]; 2];
            let mut e = [[0.0; 2]; 2];
            for j in 0..2 {
                let Some(s) = &sets[j] else { continue };
                let mut vals = [[0.0; 2]; 4];
                for (k, st) in s.iter().enumerate() {
                    match above(self, st, y) {
                        Some(v) => vals[k] = v,
                        None => continue 'heights,
                    }
                }
                let h = step[j];
                for i in 0..2 {
                    let dh = (vals[1][i] - vals[0][i]) / (2.0 * h);
                    let dh2 = (vals[3][i] - vals[2][i]) / h;
                    d[i][j] = (4.0 * dh2 - dh) / 3.0;
                    e[i][j] = (dh2 - dh).abs() / 3.0;
                }
            }
            let md = state.m_dot;
            let u = |i: usize| -> f64 {
                let n = [n_here[0], n_here[1] / r3][i];
                if n > 0.0 {
                    -(md[0] * d[i][0] + md[1] * d[i][1]) / n
                } else {
                    0.0
                }
            };
            out.y.push(y);
            out.u_a.push(u(0));
            out.u_b.push(u(1));
            out.dn_dm.push(d);
            out.dn_dm_error.push(e);
        }
        Ok(out)
    }
}
