//! Steady solutions: every root of the shooting residual, their profiles and scalars
//! (β, ṁ (4.24), slip, u_top, u_bottom, ū, ν̄, w̄, w_top, w_base).

use rayon::prelude::*;
use serde::Serialize;
use solve::pool::in_pool;
use solve::root::find_root;
use solve::shooting::{self, Fidelity, Found, NearFailure, Rejected, Rejection, Shooting};

use crate::InclineError;
use crate::model::{BaseState, Meter, Model, N_STATE, Shot, SolverRecord};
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
    /// Residual evaluations spent refining the bracket, all stages (two per paired round; 0
    /// for an exact zero on the scan).
    pub iterations: usize,
    /// Error estimate of the root: the final Brent bracket width, or (method `"secant"`) the
    /// secant step from the accepted shot to the root of the chord through it and its
    /// partner, an a-posteriori estimate (the partner is much closer than the step, so the
    /// chord's root is far more accurate than the step). The ODE tolerance limits the
    /// accuracy of the residual itself: see `docs/performance.md`.
    pub w_top_error: f64,
    /// How the root was refined.
    pub method: RootMethod,
    /// Relative residual of the global energy balance ([`crate::checks::energy_residual`]);
    /// every returned solution has |residual| ≤ `solver.checks.energy_tolerance`.
    pub energy_residual: f64,
    /// ODE steps of the final integration.
    pub ode_steps: usize,
    /// The integrator's rough global-error indicator (Dormand–Prince), if any.
    pub ode_error_estimate: Option<f64>,
}

/// How a root was refined ([`RootRecord::method`]); serialized as its lower-case name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RootMethod {
    /// Paired secant rounds from scan to the preset's tolerances ending on an accepted full
    /// shot (`solve::shooting`, [`Model::solve`]).
    Secant,
    /// Brent at the preset's tolerances.
    Brent,
    /// A scan point (or column sample) with r = 0.
    Exact,
    /// Prescribed w_top: Brent in the depth on the dense output of one shot;
    /// [`RootRecord::w_top_error`] is then the bracket width in depth.
    BrentOnColumn,
}

impl RootMethod {
    /// The name as serialized (`"secant"`, `"brent"`, `"exact"`, `"brent-on-column"`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            RootMethod::Secant => "secant",
            RootMethod::Brent => "brent",
            RootMethod::Exact => "exact",
            RootMethod::BrentOnColumn => "brent-on-column",
        }
    }
}

impl std::fmt::Display for RootMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl From<shooting::Method> for RootMethod {
    fn from(m: shooting::Method) -> Self {
        match m {
            shooting::Method::Secant => RootMethod::Secant,
            shooting::Method::Brent => RootMethod::Brent,
            shooting::Method::Exact => RootMethod::Exact,
        }
    }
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
    pub rejected: Vec<Rejected<InclineError>>,
    /// The solver settings.
    pub settings: SolverRecord,
    /// What resolving the scan did and cost (prescribed hold-up: dips searched, regions
    /// rescanned at full fidelity, roots merged; `solve::shooting::Resolution`); empty with a
    /// prescribed w_top.
    pub resolution: shooting::Resolution,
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

/// The shooting residual in w_top at a prescribed hold-up, for `solve::shooting`: the core
/// residual at the scan's tolerances and ξ-rule ([`Model::scan_residual`]), at an intermediate
/// rtol with the scan's ξ-rule, or at the preset's ([`Model::holdup_residual`]); the full shot
/// ([`Model::residual_for_holdup`]). Pairs and scan batches run on the machine's cores (the
/// results do not depend on the number of threads).
struct HoldupShooting<'a> {
    model: &'a Model,
    m_t: f64,
    /// The solve's run budget, charged by every shot.
    meter: &'a Meter<'a>,
}

impl Shooting for HoldupShooting<'_> {
    type Error = InclineError;
    type Shot = (Shot, BaseState);

    fn value(&self, w: f64, fidelity: Fidelity) -> Result<f64, InclineError> {
        let m = self.model;
        match fidelity {
            Fidelity::Scan => m.core_residual(w, self.m_t, &m.record.scan_ode, &m.scan_boundary, self.meter),
            Fidelity::Intermediate(rtol) => {
                let ode = m.record.ode.with_rtol(rtol);
                m.core_residual(w, self.m_t, &ode, &m.scan_boundary, self.meter)
            }
            Fidelity::Full => m.core_residual(w, self.m_t, &m.record.ode, &m.boundary, self.meter),
        }
    }

    fn shot(&self, w: f64) -> Result<(f64, (Shot, BaseState)), InclineError> {
        let (shot, base) = self.model.residual_for_holdup_metered(w, self.m_t, self.meter)?;
        Ok((base.residual, (shot, base)))
    }

    fn scan_values(&self, ws: &[f64]) -> Vec<Result<f64, InclineError>> {
        let m = self.model;
        let retry = m.record.scan_ode != m.record.ode;
        ws.par_iter()
            .map(|&w| match self.value(w, Fidelity::Scan) {
                // A column that runs out of mass is a physical outcome; any other failure at
                // the scan's loose tolerances (a step past the packing guard, an overflow) is
                // retried at the preset's.
                Err(e)
                    if retry
                        && !matches!(
                            e,
                            InclineError::HoldupNotReached { .. } | InclineError::BudgetExhausted { .. }
                        ) =>
                {
                    self.value(w, Fidelity::Full)
                }
                r => r,
            })
            .collect()
    }

    fn values(&self, ws: &[f64], fidelity: Fidelity) -> Vec<Result<f64, InclineError>> {
        ws.par_iter().map(|&w| self.value(w, fidelity)).collect()
    }

    fn pair(&self, [x0, x1]: [f64; 2], fidelity: Fidelity) -> [Result<f64, InclineError>; 2] {
        let (a, b) = rayon::join(|| self.value(x0, fidelity), || self.value(x1, fidelity));
        [a, b]
    }

    fn shot_and_value(
        &self,
        x0: f64,
        x1: f64,
    ) -> (
        Result<(f64, (Shot, BaseState)), InclineError>,
        Result<f64, InclineError>,
    ) {
        rayon::join(|| self.shot(x0), || self.value(x1, Fidelity::Full))
    }
}

impl Model {
    /// Every steady flow of the scene (§4.3): with a prescribed hold-up, every root of the
    /// shooting residual in w_top over the scene's range (`solve::shooting::all_roots`: the
    /// adaptive scan, then paired secant rounds from scan to the preset's tolerances); with a
    /// prescribed w_top, every depth (down to hold-up m_max) where the base residual changes
    /// sign along the column. Each root is checked by the global energy balance
    /// ([`Self::solve`]'s rejection of artefacts). Runs on the rayon pool (`solve::pool::in_pool`).
    ///
    /// # Errors
    /// [`InclineError::NoSteadyState`] (with the range searched) or [`InclineError::NoBase`]
    /// when there is none; [`InclineError::Indeterminate`] when the residual vanishes
    /// identically.
    ///
    /// Every solve has the run budget `solver.budget` ([`InclineError::BudgetExhausted`]).
    pub fn solve(&self) -> Result<SteadyFlows, InclineError> {
        in_pool(|| {
            let meter = Meter::new(self);
            // Whatever failed once the budget ran out, the budget is the reason.
            meter.check(match self.target {
                Target::Holdup(m_t) => self.solve_holdup(m_t, &meter),
                Target::TopTemperature { w_top, m_max } => self.solve_top(w_top, m_max, &meter),
            })
        })
    }

    fn solve_holdup(&self, m_t: f64, meter: &Meter<'_>) -> Result<SteadyFlows, InclineError> {
        let problem = HoldupShooting {
            model: self,
            m_t,
            meter,
        };
        let mut kept = 0;
        let roots = shooting::all_roots(&problem, &self.shooting, |found| {
            let sol = self.accept(self.found_solution(found)?)?;
            kept += 1;
            Ok(Solution { label: kept, ..sol })
        })?;
        if roots.indeterminate() {
            return Err(InclineError::Indeterminate);
        }
        if roots.accepted.is_empty() && !roots.rejected.is_empty() {
            return Err(InclineError::AllRejected {
                rejected: roots.rejected,
                phi_deg: self.scene.flow.phi_deg,
            });
        }
        if roots.accepted.is_empty() {
            let (a, b) = self.shooting.range;
            let evaluated: Vec<(f64, f64)> = roots.evaluated().collect();
            if let (true, Some(cause)) = (evaluated.is_empty(), roots.first_error) {
                return Err(InclineError::NoEvaluablePoint {
                    w_min: a,
                    w_max: b,
                    points: roots.samples.len(),
                    phi_deg: self.scene.flow.phi_deg,
                    cause: Box::new(cause),
                });
            }
            return Err(InclineError::NoSteadyState {
                w_min: a,
                w_max: b,
                points: roots.samples.len(),
                evaluated: evaluated.len(),
                r_first: evaluated.first().map_or(f64::NAN, |s| s.1),
                r_last: evaluated.last().map_or(f64::NAN, |s| s.1),
                phi_deg: self.scene.flow.phi_deg,
            });
        }
        Ok(SteadyFlows {
            solutions: roots.accepted,
            scan: roots.samples,
            rejected: roots.rejected,
            settings: self.record,
            resolution: roots.resolution,
        })
    }

    /// The solution at a root refined by `solve::shooting`, with its root record.
    fn found_solution(&self, found: Found<(Shot, BaseState)>) -> Result<Solution, InclineError> {
        let (shot, base) = found.shot;
        let root = RootRecord {
            bracket: found.bracket,
            residual: found.residual,
            iterations: found.evaluations,
            w_top_error: found.error,
            method: found.method.into(),
            energy_residual: f64::NAN,
            ode_steps: shot.trajectory.info.steps,
            ode_error_estimate: shot.trajectory.info.error_estimate,
        };
        self.assemble(shot, base, root)
    }

    /// The steady flow with hold-up m_t nearest to a guess of w_top — for sweeps and
    /// continuation, where a neighbouring solution is known: no scan, a bracket search
    /// outward from `w_guess` at scan tolerances (factors q = 1.05, q², q⁴, … on both sides,
    /// inside `solver.scan.w_top_min..w_top_max`; `solve::shooting::root_near`), then the
    /// refinement and checks of [`Model::solve`] (paired secant rounds from scan to the
    /// preset's tolerances, energy balance). The nearest sign change is taken; other flows
    /// farther away are not looked for (use [`Model::solve`] for all of them).
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] for a guess outside the w_top range or a scene with a
    /// prescribed w_top; [`InclineError::NoSteadyState`] when no sign change is found within
    /// the range (about 20 shots at most: q doubles its exponent each step);
    /// [`InclineError::Rejected`] when the root found there fails a check (the reason is
    /// given).
    pub fn solve_near(&self, w_guess: f64) -> Result<Solution, InclineError> {
        in_pool(|| {
            let meter = Meter::new(self);
            meter.check(self.solve_near_in_pool(w_guess, &meter))
        })
    }

    fn solve_near_in_pool(&self, w_guess: f64, meter: &Meter<'_>) -> Result<Solution, InclineError> {
        let m_t = match self.target {
            Target::Holdup(m_t) => m_t,
            Target::TopTemperature { w_top, .. } => {
                return Err(InclineError::OutOfRange {
                    key: "flow.w_top",
                    value: w_top,
                    range: "unset: solve_near searches in w_top for a prescribed hold-up flow.m_t",
                });
            }
        };
        let (a, b) = self.shooting.range;
        if !(w_guess.is_finite() && w_guess >= a && w_guess <= b) {
            return Err(InclineError::OutOfRange {
                key: "w_guess",
                value: w_guess,
                range: "[solver.scan.w_top_min, solver.scan.w_top_max]",
            });
        }
        let problem = HoldupShooting {
            model: self,
            m_t,
            meter,
        };
        let rejected = |reason| InclineError::Rejected {
            w_top: w_guess,
            reason: Box::new(reason),
        };
        let found = shooting::root_near(&problem, w_guess, &self.shooting).map_err(|e| match e {
            NearFailure::NoSignChange(n) => InclineError::NoSteadyState {
                w_min: n.reach.0,
                w_max: n.reach.1,
                points: n.points,
                evaluated: n.evaluated,
                r_first: n.residuals.0,
                r_last: n.residuals.1,
                phi_deg: self.scene.flow.phi_deg,
            },
            NearFailure::Rejected { rejection, .. } => rejected(rejection),
        })?;
        let sol = self
            .found_solution(found)
            .map_err(|e| rejected(Rejection::Refused(e)))?;
        let sol = self.accept(sol).map_err(|e| rejected(Rejection::Refused(e)))?;
        Ok(Solution { label: 1, ..sol })
    }

    fn solve_top(&self, w_top: f64, m_max: f64, meter: &Meter<'_>) -> Result<SteadyFlows, InclineError> {
        let shot = self.shoot_to_mass_metered(w_top, m_max, meter)?;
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
        let roots = shooting::roots_of_samples(
            &samples,
            residual_at,
            &self.record.root,
            self.shooting.pole_fraction,
        );
        for root in roots {
            let root = match root {
                Ok(r) => r,
                Err(rejection) => {
                    rejected.push(rejection);
                    continue;
                }
            };
            let Some(y) = traj.at(root.x) else { continue };
            let base = self.base_state(root.x, &y)?;
            let record = RootRecord {
                bracket: root.bracket,
                residual: base.residual,
                iterations: root.iterations,
                w_top_error: root.error,
                method: match root.method {
                    shooting::Method::Exact => RootMethod::Exact,
                    _ => RootMethod::BrentOnColumn,
                },
                energy_residual: f64::NAN,
                ode_steps: traj.info.steps,
                ode_error_estimate: traj.info.error_estimate,
            };
            let sol = self.assemble(shot.clone(), base, record)?;
            match self.accept(sol) {
                Ok(sol) => solutions.push(Solution {
                    label: solutions.len() + 1,
                    ..sol
                }),
                Err(e) => rejected.push((root.bracket, Rejection::Refused(e))),
            }
        }
        if solutions.is_empty() && !rejected.is_empty() {
            return Err(InclineError::AllRejected {
                rejected,
                phi_deg: self.scene.flow.phi_deg,
            });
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
            resolution: shooting::Resolution::default(),
        })
    }

    /// A solution that satisfies the global energy balance to `solver.checks.energy_tolerance`
    /// ([`crate::checks::energy_residual`], recorded in [`RootRecord::energy_residual`]);
    /// anything else is not a steady flow of the equations but an artefact of the integration
    /// (e.g. a false root of fixed-step RK4 in a stiff cold column).
    ///
    /// # Errors
    /// [`InclineError::EnergyBalance`], or [`InclineError::EnergyNotEvaluable`] with the
    /// reason.
    fn accept(&self, mut sol: Solution) -> Result<Solution, InclineError> {
        let tolerance = self.record.energy_tolerance;
        match crate::checks::energy_residual(self, &sol) {
            Ok(r) if r.abs() <= tolerance => {
                sol.root.energy_residual = r;
                Ok(sol)
            }
            Ok(residual) => Err(InclineError::EnergyBalance {
                residual,
                tolerance,
                w_top: sol.scalars.w_top,
            }),
            Err(e) => Err(InclineError::EnergyNotEvaluable(Box::new(e))),
        }
    }

    /// Scalars of one solution from the base state and the trajectory (module docs of
    /// [`crate::model`]).
    fn assemble(&self, shot: Shot, base: BaseState, root: RootRecord) -> Result<Solution, InclineError> {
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
            // Set by `accept`, in the order the solutions are kept.
            label: 0,
            scalars,
            base,
            root,
            shot,
            u_offset,
        })
    }
}
