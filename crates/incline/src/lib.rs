//! Steady, fully developed flows of identical inelastic spheres on vibrating bumpy bases
//! (Chapter 4): horizontal beds thermalized by a vibrating plate (§4.4) and flows down
//! vibrating bumpy inclines (§4.5).
//!
//! A [`Scene`] (material, bumpy base, vibration, inclination φ, and the hold-up m_t or the
//! free-surface temperature w_top) is validated and assembled into a [`Model`];
//! [`Model::solve`] runs the shooting of §4.3 and returns every steady flow ([`SteadyFlows`]),
//! each with its profiles ν(Y), w(Y), u(Y) and scalars ([`Scalars`]: β, ṁ (4.24), slip,
//! u_top, u_bottom, ū, ν̄, w̄, w_top, w_base). [`checks`] verifies the global energy balance
//! (from (4.3)) and the hold-up (4.23) of a solution.
//!
//! Equations used (with the verified corrections of `docs/errata.md`): (4.8), (4.9) with
//! `+ χ²`, (4.10)–(4.13) from `kinetic`; (4.15) S/P = tan φ everywhere; the base conditions
//! (4.19), (4.20) with last factor 1, (4.22) without the leading minus, written in w and
//! α²V² so that α = 0 is ordinary, from `boundary::bumpy`.
//!
//! ```
//! use incline::{Model, Scene};
//! use incline::scene::StatisticalVibration;
//!
//! // A horizontal bed (φ = 0) on a base with θ = π/6, vibrated normally with α = 2 (Fig. 4.2).
//! let vib = StatisticalVibration { alpha: 2.0, vt2: 0.0, vn2: 3.0, vtau2: 0.0, ..Default::default() };
//! let scene = Scene::simple(0.9, 0.9, std::f64::consts::FRAC_PI_6, vib, 0.0, 5.0);
//! let flows = Model::new(&scene)?.solve()?;
//! let s = &flows.solutions[0].scalars;
//! assert!((s.m_t - 5.0).abs() < 1e-8 && s.w_base > s.w_top && s.slip == 0.0);
//! # Ok::<(), incline::InclineError>(())
//! ```

pub mod branch;
pub mod catalogue;
pub mod checks;
mod error;
pub mod model;
pub mod range;
pub mod scene;
pub mod solution;

pub use error::InclineError;
pub use model::{BaseState, Model, Progress, ProgressReport, Shot, SolverRecord, StopReason};
pub use scene::Scene;
pub use solution::{Profiles, RootMethod, RootRecord, Scalars, Solution, SteadyFlows};

use boundary::FlowState;
use solve::ode::Method;

impl Model {
    /// What the scene computes: the model terms (from `BumpyBoundary::describe_for` at a
    /// representative base state carrying the slip and velocity gradient the scene produces),
    /// the column equations and the solver settings.
    pub fn describe(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let sc = &self.scene;
        let horizontal = self.is_horizontal();
        let b = self.boundary.vibration().b();
        let slip = if horizontal && b[0][1] == 0.0 { 0.0 } else { 1e-3 };
        let mut grad = [[0.0; 3]; 3];
        grad[0][1] = 1e-3;
        let flow = FlowState {
            nu: 0.3,
            temperature: 1.0,
            slip: [slip, 0.0, 0.0],
            grad_u: (!horizontal).then_some(grad),
        };
        let _ = writeln!(
            out,
            "scene: e = {}, e_w = {}, nu_m = {}, phi = {} deg ({}), {}",
            sc.material.e,
            sc.material.e_w,
            sc.material.nu_m,
            sc.flow.phi_deg,
            if horizontal {
                "horizontal bed, section 4.4"
            } else {
                "incline, section 4.5"
            },
            match self.target {
                scene::Target::Holdup(m) => format!("hold-up m_t = {m} (eq. (4.23))"),
                scene::Target::TopTemperature { w_top, m_max } =>
                    format!("free-surface w_top = {w_top}, bases searched up to m = {m_max}"),
            }
        );
        let _ = writeln!(
            out,
            "vibration: alpha = {:.6}, B/(sigma g) = [[{:.6}, {:.6}, {:.6}], [., {:.6}, {:.6}], [., ., {:.6}]]",
            self.boundary.vibration().alpha(),
            b[0][0],
            b[0][1],
            b[0][2],
            b[1][1],
            b[1][2],
            b[2][2]
        );
        let _ = writeln!(out, "column (free surface to base, depth coordinate):");
        let _ = writeln!(out, "  w' = wH                                 eq. (4.8)");
        let _ = writeln!(out, "  H' = ... + chi^2 (sign corrected)       eqs. (4.9)-(4.11)");
        let _ = writeln!(out, "  nu'                                     eq. (4.12)");
        if horizontal {
            let _ = writeln!(
                out,
                "  u' = 0: uniform velocity = -slip        section 4.4 (S = 0)"
            );
        } else {
            let _ = writeln!(
                out,
                "  u' with S/P = tan phi                   eqs. (4.13), (4.15)"
            );
        }
        let _ = writeln!(
            out,
            "  free surface: nu = {:e}, H = 0; beta = depth holding {} of m_t   section 4.3",
            self.record.nu_top, self.record.mass_fraction
        );
        let _ = writeln!(
            out,
            "base: lambda from (4.19); slip from (4.20) (last factor 1); w' from (4.22) (no leading minus)"
        );
        let _ = write!(out, "{}", self.boundary.describe_for(&flow));
        let r = &self.record;
        let method = match r.ode.method {
            Method::DormandPrince {
                rtol,
                atol,
                max_steps,
                ..
            } => format!("Dormand-Prince 5(4), rtol = {rtol:e}, atol = {atol:e}, max_steps = {max_steps}"),
            Method::Dop853 {
                rtol,
                atol,
                max_steps,
                ..
            } => format!("Dormand-Prince 8(5,3), rtol = {rtol:e}, atol = {atol:e}, max_steps = {max_steps}"),
            Method::Rk4 { step, max_steps } => format!("RK4, step = {step}, max_steps = {max_steps}"),
        };
        let _ = writeln!(out, "solver: preset {:?}; {method}", r.preset);
        let scan_tol = match r.scan_ode.method {
            Method::DormandPrince { rtol, .. } if r.scan_ode != r.ode => {
                format!("scan shots at rtol = atol = {rtol:e}")
            }
            _ => "scan shots at the solver's settings".to_string(),
        };
        let _ = writeln!(
            out,
            "scan: w_top in [{}, {}], {} {} points, every {} first, halved where a root may hide; {scan_tol}",
            r.w_range.0,
            r.w_range.1,
            r.scan.points,
            if r.scan.log { "log-spaced" } else { "uniform" },
            r.scan.stride
        );
        let _ = writeln!(
            out,
            "roots: paired secant rounds (two shots at a time) at scan tolerance, at sqrt(scan rtol * rtol), then at the solver's until the full shot's secant step is below 10 rtol w_top (Brent fallback, x_tol = {:e}, max_iterations = {}); solutions kept if |energy balance residual| <= {:e}",
            r.root.x_tol, r.root.max_iterations, r.energy_tolerance
        );
        let _ = writeln!(
            out,
            "xi-quadrature preset: {:?} (scan shots: {:?})",
            r.xi_preset, r.scan_xi_preset
        );
        out
    }
}

impl Scene {
    /// [`Model::describe`] of this scene.
    ///
    /// # Errors
    /// As [`Model::new`].
    pub fn describe(&self) -> Result<String, InclineError> {
        Ok(Model::new(self)?.describe())
    }
}
