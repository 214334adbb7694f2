//! Steady solutions: every root of the shooting residual, their profiles and scalars
//! (β, ṁ (4.24), slip, u_top, u_bottom, ū, ν̄, w̄, w_top, w_base).

use serde::Serialize;
use solve::root::{find_root, scan_brackets};

use crate::InclineError;
use crate::model::{BaseState, Model, N_STATE, Shot, SolverRecord};
use crate::scene::Target;

/// The scalars of one steady solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scalars {
    /// Mass hold-up m_t = ∫₀^{Y_s} ν dY, eq. (4.23) (the prescribed one, to the event
    /// tolerance, or the computed one when w_top is prescribed).
    pub m_t: f64,
    /// β: the height above the base below which the fraction `mass_fraction` (0.99) of m_t
    /// lies, §4.3.
    pub beta: f64,
    /// Total integrated depth Y_s from the base to the free surface (ν = ν_top).
    pub depth: f64,
    /// Mass flow rate ṁ = ∫νu dY over the whole column, eq. (4.24).
    pub m_dot: f64,
    /// Slip v = U − u at the base from (4.20) (U = 0): u_bottom = −v.
    pub slip: f64,
    /// u at the free surface.
    pub u_top: f64,
    /// u at the base (= −slip).
    pub u_bottom: f64,
    /// ū = ṁ/m_t (mass-weighted mean velocity).
    pub u_mean: f64,
    /// ν̄ = m_t/β.
    pub nu_mean: f64,
    /// w̄: depth average of w over the depth β, (1/β)∫₀^β w dY.
    pub w_mean: f64,
    /// Mass-weighted mean temperature ∫νw dY/m_t (for comparison with w̄).
    pub w_mass_mean: f64,
    /// w at the free surface.
    pub w_top: f64,
    /// w at the base.
    pub w_base: f64,
    /// ν at the base.
    pub nu_base: f64,
}

/// Profiles on a grid uniform in Y (base Y = 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Profiles {
    /// Height above the base.
    #[serde(rename = "Y")]
    pub y: Vec<f64>,
    /// Solid fraction ν(Y).
    pub nu: Vec<f64>,
    /// Temperature measure w(Y) = √(T/(σg)).
    pub w: Vec<f64>,
    /// Mean velocity u(Y)/√(σg).
    pub u: Vec<f64>,
}

/// How the root in w_top (or in depth) was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootRecord {
    /// The bracket from the scan.
    pub bracket: (f64, f64),
    /// The final residual r = H − w'_(4.22)/w at the base.
    pub residual: f64,
    /// Root-finder iterations (0 for an exact zero on the scan).
    pub iterations: usize,
    /// ODE steps of the final integration.
    pub ode_steps: usize,
    /// The integrator's rough global-error indicator (Dormand–Prince), if any.
    pub ode_error_estimate: Option<f64>,
}

/// One steady flow.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Label #1, #2, … in order of increasing w_top (or depth).
    pub label: usize,
    /// The scalars.
    pub scalars: Scalars,
    /// The base state and base conditions.
    pub base: BaseState,
    /// The root record.
    pub root: RootRecord,
    pub(crate) shot: Shot,
    pub(crate) u_offset: f64,
}

/// Every steady solution of a scene, with the scan and the solver settings.
#[derive(Debug, Clone)]
pub struct SteadyFlows {
    /// The solutions, labelled #1, #2, ….
    pub solutions: Vec<Solution>,
    /// The scan: (w_top, residual) where it could be evaluated (hold-up mode), or (depth,
    /// residual) along the column (w_top mode).
    pub scan: Vec<(f64, Option<f64>)>,
    /// Brackets whose refinement failed or converged to a sign change that is not a root (a
    /// pole of the residual), with the reason.
    pub rejected: Vec<((f64, f64), String)>,
    /// The solver settings.
    pub settings: SolverRecord,
}

impl Solution {
    /// The trajectory from the free surface (depth coordinate).
    pub fn shot(&self) -> &Shot {
        &self.shot
    }

    /// The state (ν, w, u) at height `y` above the base; `None` outside [0, depth].
    pub fn at(&self, y: f64) -> Option<(f64, f64, f64)> {
        let zb = self.base.depth;
        if !(0.0..=zb).contains(&y) {
            return None;
        }
        let s = self.shot.trajectory.at(zb - y)?;
        let (nu, w, _) = self.model_fields(&s);
        Some((nu, w, self.u_offset - s[4]))
    }

    fn model_fields(&self, s: &[f64; N_STATE]) -> (f64, f64, f64) {
        let nu_m = self.shot.nu_m;
        (nu_m / (1.0 + (-s[0]).exp()), s[1].exp(), s[2])
    }

    /// Profiles on `n` points uniform in Y from the base to `y_max` (default and upper limit:
    /// the free surface), from the integrator's dense output.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] for n < 2 or a non-positive `y_max`.
    pub fn profiles(&self, n: usize, y_max: Option<f64>) -> Result<Profiles, InclineError> {
        if !(2..=100_000).contains(&n) {
            return Err(InclineError::OutOfRange {
                key: "profile.points",
                value: n as f64,
                range: "[2, 100000]",
            });
        }
        let top = match y_max {
            Some(y) if y.is_finite() && y > 0.0 => y.min(self.base.depth),
            Some(y) => {
                return Err(InclineError::OutOfRange {
                    key: "profile.y_max",
                    value: y,
                    range: "(0, inf)",
                });
            }
            None => self.base.depth,
        };
        let mut p = Profiles {
            y: Vec::with_capacity(n),
            nu: Vec::with_capacity(n),
            w: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
        };
        for i in 0..n {
            let y = if i == n - 1 {
                top
            } else {
                top * i as f64 / (n - 1) as f64
            };
            let (nu, w, u) = self.at(y).ok_or(InclineError::OutOfRange {
                key: "profile.y_max",
                value: y,
                range: "[0, depth]",
            })?;
            p.y.push(y);
            p.nu.push(nu);
            p.w.push(w);
            p.u.push(u);
        }
        Ok(p)
    }
}

impl Model {
    /// Every steady flow of the scene (§4.3): with a prescribed hold-up, scan w_top over the
    /// scene's range for sign changes of the base residual and refine each (Brent); with a
    /// prescribed w_top, every depth (down to hold-up m_max) where the base residual changes
    /// sign along the column.
    ///
    /// # Errors
    /// [`InclineError::NoSteadyState`] (with the range searched) or [`InclineError::NoBase`]
    /// when there is none; [`InclineError::Indeterminate`] when the residual vanishes
    /// identically.
    pub fn solve(&self) -> Result<SteadyFlows, InclineError> {
        match self.target {
            Target::Holdup(m_t) => self.solve_holdup(m_t),
            Target::TopTemperature { w_top, m_max } => self.solve_top(w_top, m_max),
        }
    }

    fn solve_holdup(&self, m_t: f64) -> Result<SteadyFlows, InclineError> {
        let (a, b) = self.record.w_range;
        let scan = scan_brackets(
            |w| self.residual_for_holdup(w, m_t).map(|(_, base)| base.residual),
            a,
            b,
            self.record.scan_points,
            self.record.scan_log,
        );
        let evaluated: Vec<(f64, f64)> = scan
            .samples
            .iter()
            .filter_map(|(x, r)| match r {
                Ok(v) if v.is_finite() => Some((*x, *v)),
                _ => None,
            })
            .collect();
        if !evaluated.is_empty() && evaluated.iter().all(|(_, r)| *r == 0.0) {
            return Err(InclineError::Indeterminate);
        }
        let value_at = |x: f64| evaluated.iter().find(|(xi, _)| *xi == x).map(|(_, r)| *r);
        let mut solutions = Vec::new();
        let mut rejected = Vec::new();
        for &(lo, hi) in &scan.brackets {
            let root = if lo == hi {
                Ok((lo, 0.0, 0))
            } else {
                find_root(
                    |w| self.residual_for_holdup(w, m_t).map(|(_, base)| base.residual),
                    lo,
                    hi,
                    &self.record.root,
                )
                .map(|r| (r.x, r.f, r.iterations))
                .map_err(InclineError::from)
            };
            let (w, f, iterations) = match root {
                Ok(r) => r,
                Err(e) => {
                    rejected.push(((lo, hi), e.to_string()));
                    continue;
                }
            };
            // A sign change through a pole of the residual converges with |r| large.
            let ends = value_at(lo)
                .unwrap_or(f64::INFINITY)
                .abs()
                .min(value_at(hi).unwrap_or(f64::INFINITY).abs());
            if lo != hi && f.abs() > 1e-3 * ends {
                rejected.push((
                    (lo, hi),
                    format!("sign change is not a root: |r| = {f:e} at w_top = {w}"),
                ));
                continue;
            }
            match self.residual_for_holdup(w, m_t) {
                Ok((shot, base)) => {
                    let root = RootRecord {
                        bracket: (lo, hi),
                        residual: base.residual,
                        iterations,
                        ode_steps: shot.trajectory.info.steps,
                        ode_error_estimate: shot.trajectory.info.error_estimate,
                    };
                    solutions.push(self.assemble(shot, base, root, solutions.len() + 1)?);
                }
                Err(e) => rejected.push(((lo, hi), e.to_string())),
            }
        }
        if solutions.is_empty() {
            return Err(InclineError::NoSteadyState {
                w_min: a,
                w_max: b,
                points: scan.samples.len(),
                evaluated: evaluated.len(),
                r_first: evaluated.first().map_or(f64::NAN, |s| s.1),
                r_last: evaluated.last().map_or(f64::NAN, |s| s.1),
                phi_deg: self.phi.to_degrees(),
            });
        }
        Ok(SteadyFlows {
            solutions,
            scan: scan
                .samples
                .iter()
                .map(|(x, r)| (*x, r.as_ref().ok().copied().filter(|v| v.is_finite())))
                .collect(),
            rejected,
            settings: self.record,
        })
    }

    fn solve_top(&self, w_top: f64, m_max: f64) -> Result<SteadyFlows, InclineError> {
        let shot = self.shoot_to_mass(w_top, m_max)?;
        let traj = &shot.trajectory;
        let mut samples: Vec<(f64, Option<f64>)> = Vec::with_capacity(traj.xs.len());
        for (z, y) in traj.xs.iter().zip(&traj.ys) {
            // The free surface itself (z = 0) is not a base.
            let r = if *z > 0.0 {
                self.base_state(*z, y)
                    .ok()
                    .map(|b| b.residual)
                    .filter(|r| r.is_finite())
            } else {
                None
            };
            samples.push((*z, r));
        }
        if samples.iter().filter_map(|s| s.1).count() > 0
            && samples.iter().filter_map(|s| s.1).all(|r| r == 0.0)
        {
            return Err(InclineError::Indeterminate);
        }
        let residual_at = |z: f64| -> Result<f64, InclineError> {
            let y = traj.at(z).ok_or(InclineError::OutOfRange {
                key: "depth",
                value: z,
                range: "the integrated range",
            })?;
            Ok(self.base_state(z, &y)?.residual)
        };
        let mut solutions = Vec::new();
        let mut rejected = Vec::new();
        for pair in samples.windows(2) {
            let ((z0, r0), (z1, r1)) = (pair[0], pair[1]);
            let (Some(r0), Some(r1)) = (r0, r1) else { continue };
            // An exact zero at a sample is a root there; otherwise a strict sign change.
            if r0 != 0.0 && (r1 == 0.0 || (r0 > 0.0) == (r1 > 0.0)) {
                continue;
            }
            let found = if r0 == 0.0 {
                Ok((z0, 0.0, 0))
            } else {
                find_root(residual_at, z0, z1, &self.record.root)
                    .map(|r| (r.x, r.f, r.iterations))
                    .map_err(InclineError::from)
            };
            let (zb, f, iterations) = match found {
                Ok(v) => v,
                Err(e) => {
                    rejected.push(((z0, z1), e.to_string()));
                    continue;
                }
            };
            if r0 != 0.0 && f.abs() > 1e-3 * r0.abs().min(r1.abs()) {
                rejected.push((
                    (z0, z1),
                    format!("sign change is not a root: |r| = {f:e} at depth {zb}"),
                ));
                continue;
            }
            let Some(y) = traj.at(zb) else { continue };
            let base = self.base_state(zb, &y)?;
            let root = RootRecord {
                bracket: (z0, z1),
                residual: base.residual,
                iterations,
                ode_steps: traj.info.steps,
                ode_error_estimate: traj.info.error_estimate,
            };
            solutions.push(self.assemble(shot.clone(), base, root, solutions.len() + 1)?);
        }
        if solutions.is_empty() {
            let (z, m) = traj
                .ys
                .last()
                .map_or((0.0, 0.0), |y| (traj.xs.last().copied().unwrap_or(0.0), y[3]));
            return Err(InclineError::NoBase {
                w_top,
                mass: m,
                m_max,
                depth: z,
            });
        }
        Ok(SteadyFlows {
            solutions,
            scan: samples,
            rejected,
            settings: self.record,
        })
    }

    /// Scalars of one solution from the base state and the trajectory (module docs of
    /// [`crate::model`]).
    fn assemble(
        &self,
        shot: Shot,
        base: BaseState,
        root: RootRecord,
        label: usize,
    ) -> Result<Solution, InclineError> {
        let yb = base.y;
        let zb = base.depth;
        let m_t = yb[3];
        let v = base.slip;
        let u_bottom = -v;
        // u(z) = −v + U(z_b) − U(z), eq. (4.13) integrated from the base; U ≡ 0 when φ = 0.
        let u_offset = u_bottom + yb[4];
        let u_top = u_offset;
        let m_dot = u_offset * m_t - yb[5];
        // β: the depth below which `mass_fraction` of m_t lies, i.e. m(z*) = (1 − f)m_t from
        // the top, β = z_b − z*.
        let m_above = (1.0 - self.record.mass_fraction) * m_t;
        let traj = &shot.trajectory;
        let z_star = find_root(
            |z| {
                traj.at(z)
                    .map(|s| s[3] - m_above)
                    .ok_or(InclineError::OutOfRange {
                        key: "depth",
                        value: z,
                        range: "the integrated range",
                    })
            },
            0.0,
            zb,
            &self.record.root,
        )?
        .x;
        let beta = zb - z_star;
        let w_above = traj.at(z_star).map_or(f64::NAN, |s| s[8]);
        let w_top = shot.w_top;
        let scalars = Scalars {
            m_t,
            beta,
            depth: zb,
            m_dot,
            slip: v,
            u_top,
            u_bottom,
            u_mean: m_dot / m_t,
            nu_mean: m_t / beta,
            w_mean: (yb[8] - w_above) / beta,
            w_mass_mean: yb[9] / m_t,
            w_top,
            w_base: base.w,
            nu_base: base.nu,
        };
        Ok(Solution {
            label,
            scalars,
            base,
            root,
            shot,
            u_offset,
        })
    }
}
