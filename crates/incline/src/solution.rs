//! Steady solutions: every root of the shooting residual, their profiles and scalars
//! (β, ṁ (4.24), slip, u_top, u_bottom, ū, ν̄, w̄, w_top, w_base).

use rayon::prelude::*;
use serde::Serialize;
use solve::ode::Method;
use solve::ode::OdeConfig;
use solve::root::{
    RootConfig, ScanConfig, accept_pairs, find_root, find_root_from, paired_polish, scan_adaptive_batch,
    secant_pair_step,
};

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
    /// Residual evaluations spent refining the bracket, all stages (two per paired round; 0
    /// for an exact zero on the scan).
    pub iterations: usize,
    /// Error estimate of the root: the final Brent bracket width, or (method `"secant"`) the
    /// secant step from the accepted shot to the root of the chord through it and its
    /// partner, an a-posteriori estimate (the partner is much closer than the step, so the
    /// chord's root is far more accurate than the step). The ODE tolerance limits the
    /// accuracy of the residual itself: see `docs/performance.md`.
    pub w_top_error: f64,
    /// How the root was refined: `"secant"` (paired secant rounds from scan to the preset's
    /// tolerances, `Model::solve`), `"brent"` (Brent at the preset's tolerances), `"exact"` (a
    /// scan point with r = 0) or `"brent-on-column"` (prescribed w_top: Brent in the depth on the dense output of one
    /// shot; `w_top_error` is then the bracket width in depth).
    pub method: &'static str,
    /// Relative residual of the global energy balance ([`crate::checks::energy_residual`]);
    /// every returned solution has |residual| ≤ `solver.energy_tolerance`.
    pub energy_residual: f64,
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

/// The final paired rounds accept a candidate whose secant step is below this many ODE rtol
/// (relative to w_top): the residual is computed to about rtol and w_top to a few rtol
/// (measured against the accurate preset: 2e-10 at rtol 1e-9).
const POLISH_REL_TOL: f64 = 10.0;
/// Most residual evaluations of each paired stage before falling back to Brent.
const POLISH_ITERATIONS: usize = 8;
/// The coarse stage (paired rounds at scan tolerance, or its Brent fall-back) stops at an
/// estimated error of this many scan rtol (relative to w_top): the scan-tolerance residual
/// locates w_top to about 1e-3 (its noise divided by its slope, measured on the Chapter 4
/// scenes), no better.
const COARSE_REL_TOL: f64 = 10.0;
/// First offset of the coarse stage, relative to w_top: well inside the fine scan spacing
/// (27 %), below the error of the chord's root (a few per cent).
const COARSE_FIRST_OFFSET: f64 = 0.01;

/// Runs `f` on a worker of the rayon pool (on the current thread if it is one already).
/// Called from outside the pool, every `rayon::join` and parallel iterator of a solve would
/// be injected into the pool and the caller woken afterwards (about 9 µs each on the 2-core
/// VM); from inside, a join costs about 1.5 µs (docs/performance.md).
fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
    }
}

/// A root refined from a scan bracket.
struct Refined {
    w_top: f64,
    evaluations: usize,
    error: f64,
    method: &'static str,
    /// The full shot at `w_top` and its base, where the refinement made it.
    shot: Option<(Shot, BaseState)>,
}

/// The scan halves an interval where ln|r| deviates from a power law in w_top by more than
/// this at one of its ends (`solve::root::ScanConfig::bend`); measured on the Chapter 4
/// scenes, docs/performance.md.
pub const SCAN_BEND: f64 = 0.5;

impl Model {
    /// Every steady flow of the scene (§4.3): with a prescribed hold-up, scan w_top over the
    /// scene's range for sign changes of the base residual and refine each (paired secant
    /// rounds, [`Self::solve_near`]'s refinement); with a prescribed w_top, every depth (down
    /// to hold-up m_max) where the base residual changes sign along the column. Runs on the
    /// rayon pool (see `in_pool`).
    ///
    /// # Errors
    /// [`InclineError::NoSteadyState`] (with the range searched) or [`InclineError::NoBase`]
    /// when there is none; [`InclineError::Indeterminate`] when the residual vanishes
    /// identically.
    pub fn solve(&self) -> Result<SteadyFlows, InclineError> {
        in_pool(|| match self.target {
            Target::Holdup(m_t) => self.solve_holdup(m_t),
            Target::TopTemperature { w_top, m_max } => self.solve_top(w_top, m_max),
        })
    }

    fn solve_holdup(&self, m_t: f64) -> Result<SteadyFlows, InclineError> {
        let (a, b) = self.record.w_range;
        let scan_ode = self.record.scan_ode;
        let one = |w: f64| match self.scan_residual(w, m_t) {
            // A column that runs out of mass is a physical outcome; any other failure at the
            // scan's loose tolerances (a step past the packing guard, an overflow) is
            // retried at the preset's.
            Err(e) if scan_ode != self.record.ode && !matches!(e, InclineError::HoldupNotReached { .. }) => {
                self.holdup_residual(w, m_t)
            }
            r => r,
        };
        // The points of each scan pass are independent: evaluated on the machine's cores
        // (rayon; the result does not depend on the number of threads).
        let scan = scan_adaptive_batch(
            |ws: &[f64]| ws.par_iter().map(|&w| one(w)).collect(),
            a,
            b,
            &ScanConfig {
                points: self.record.scan_points,
                stride: self.record.scan_stride,
                log: self.record.scan_log,
                bend: SCAN_BEND,
            },
        )?;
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
        // One fine-grid spacing (ratio for a log grid), to widen a bracket whose ends do not
        // change sign at the preset's tolerances (the scan ran at looser ones).
        let n = self.record.scan_points.max(2) as f64 - 1.0;
        let widen = |lo: f64, hi: f64, k: f64| -> (f64, f64) {
            if self.record.scan_log {
                let q = ((b / a).ln() * k / n).exp();
                ((lo / q).max(a), (hi * q).min(b))
            } else {
                let d = (b - a) * k / n;
                ((lo - d).max(a), (hi + d).min(b))
            }
        };
        for &(lo, hi) in &scan.brackets {
            match self.flow_in_bracket(m_t, (lo, hi), value_at(lo), value_at(hi), &widen) {
                Ok(sol) => self.accept(sol, (lo, hi), &mut solutions, &mut rejected),
                Err(reason) => rejected.push(((lo, hi), reason)),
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
                phi_deg: self.scene.flow.phi_deg,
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

    /// The steady flow in a bracket of the shooting residual (values at scan tolerance):
    /// the refined root ([`Self::refine_bracket`]), the full shot there and its scalars; a
    /// sign change that is not a root (a pole: |r| stays above 1e-3 of the bracket ends) is
    /// refused. `Err` carries the reason.
    fn flow_in_bracket(
        &self,
        m_t: f64,
        (lo, hi): (f64, f64),
        r_lo: Option<f64>,
        r_hi: Option<f64>,
        widen: &dyn Fn(f64, f64, f64) -> (f64, f64),
    ) -> Result<Solution, String> {
        let refined = self
            .refine_bracket(m_t, (lo, hi), r_lo, r_hi, widen)
            .map_err(|e| e.to_string())?;
        let w = refined.w_top;
        // The full shot (with the quadratures) at the root, unless the refinement made it:
        // the same steps and residual as the core.
        let (shot, base) = match refined.shot {
            Some(s) => s,
            None => self.residual_for_holdup(w, m_t).map_err(|e| e.to_string())?,
        };
        let ends = r_lo
            .unwrap_or(f64::INFINITY)
            .abs()
            .min(r_hi.unwrap_or(f64::INFINITY).abs());
        let f = base.residual;
        if lo != hi && f.abs() > 1e-3 * ends {
            return Err(format!("sign change is not a root: |r| = {f:e} at w_top = {w}"));
        }
        let root = RootRecord {
            bracket: (lo, hi),
            residual: f,
            iterations: refined.evaluations,
            w_top_error: refined.error,
            method: refined.method,
            energy_residual: f64::NAN,
            ode_steps: shot.trajectory.info.steps,
            ode_error_estimate: shot.trajectory.info.error_estimate,
        };
        self.assemble(shot, base, root).map_err(|e| e.to_string())
    }

    /// The steady flow with hold-up m_t nearest to a guess of w_top — for sweeps and
    /// continuation, where a neighbouring solution is known: no scan, a bracket search
    /// outward from `w_guess` at scan tolerances (factors q = 1.05, q², q⁴, … on both sides,
    /// inside `solver.w_top_min..w_top_max`), then the refinement and checks of
    /// [`Model::solve`] (paired secant rounds from scan to the preset's tolerances,
    /// energy balance). The nearest sign change is taken; other flows farther away are not
    /// looked for (use [`Model::solve`] for all of them).
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] for a guess outside the w_top range or a scene with a
    /// prescribed w_top; [`InclineError::NoSteadyState`] when no sign change is found within
    /// the range (about 20 shots at most: q doubles its exponent each step);
    /// [`InclineError::Rejected`] when the root found there
    /// fails a check (the reason is given).
    pub fn solve_near(&self, w_guess: f64) -> Result<Solution, InclineError> {
        in_pool(|| self.solve_near_in_pool(w_guess))
    }

    fn solve_near_in_pool(&self, w_guess: f64) -> Result<Solution, InclineError> {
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
        let (a, b) = self.record.w_range;
        if !(w_guess.is_finite() && w_guess >= a && w_guess <= b) {
            return Err(InclineError::OutOfRange {
                key: "w_guess",
                value: w_guess,
                range: "[solver.w_top_min, solver.w_top_max]",
            });
        }
        let r = |w: f64| self.scan_residual(w, m_t).ok().filter(|v| v.is_finite());
        // The last point evaluated on each side (outward from the guess), while that side is
        // alive (evaluable and inside the range).
        let r0 = r(w_guess);
        let mut evaluated = 1;
        let mut sides: [Option<(f64, f64)>; 2] = [r0.map(|f| (w_guess, f)), r0.map(|f| (w_guess, f))];
        let mut bracket = (r0 == Some(0.0)).then_some(((w_guess, 0.0), (w_guess, 0.0)));
        let mut q: f64 = 1.05;
        let mut reach = (w_guess, w_guess);
        let mut reach_r = (r0.unwrap_or(f64::NAN), r0.unwrap_or(f64::NAN));
        let mut evaluable = usize::from(r0.is_some());
        while bracket.is_none() && sides.iter().any(Option::is_some) && evaluated < 80 {
            for (k, side) in sides.iter_mut().enumerate() {
                let Some((x0, f0)) = *side else { continue };
                let x = if k == 0 {
                    (w_guess / q).max(a)
                } else {
                    (w_guess * q).min(b)
                };
                if x == x0 {
                    *side = None;
                    continue;
                }
                evaluated += 1;
                *side = r(x).map(|f| (x, f));
                if let Some((_, f)) = *side {
                    evaluable += 1;
                    if k == 0 {
                        reach.0 = x;
                        reach_r.0 = f;
                    } else {
                        reach.1 = x;
                        reach_r.1 = f;
                    }
                    if bracket.is_none() && (f == 0.0 || (f > 0.0) != (f0 > 0.0)) {
                        bracket = Some(if k == 0 {
                            ((x, f), (x0, f0))
                        } else {
                            ((x0, f0), (x, f))
                        });
                    }
                }
            }
            q *= q;
        }
        let Some(((lo, flo), (hi, fhi))) = bracket else {
            return Err(InclineError::NoSteadyState {
                w_min: reach.0,
                w_max: reach.1,
                points: evaluated,
                evaluated: evaluable,
                r_first: reach_r.0,
                r_last: reach_r.1,
                phi_deg: self.scene.flow.phi_deg,
            });
        };
        // Fall-back brackets: the search bracket widened by 5 % steps.
        let widen = |l: f64, h: f64, k: f64| -> (f64, f64) {
            let g = 1.05f64.powf(k);
            ((l / g).max(a), (h * g).min(b))
        };
        let sol = self
            .flow_in_bracket(m_t, (lo, hi), Some(flo), Some(fhi), &widen)
            .map_err(|reason| InclineError::Rejected {
                w_top: w_guess,
                reason,
            })?;
        let mut kept = Vec::new();
        let mut rejected = Vec::new();
        self.accept(sol, (lo, hi), &mut kept, &mut rejected);
        match (kept.pop(), rejected.pop()) {
            (Some(s), _) => Ok(s),
            (None, Some((_, reason))) => Err(InclineError::Rejected {
                w_top: w_guess,
                reason,
            }),
            (None, None) => Err(InclineError::Indeterminate),
        }
    }

    /// The root in a scan bracket at the preset's tolerances. With looser scan tolerances, a
    /// ladder of paired secant rounds (each round's two shots on the machine's cores; the
    /// result does not depend on the number of threads):
    /// 1. from the root of the scan bracket's chord (a few per cent off), rounds at scan
    ///    tolerance until the estimated error is [`COARSE_REL_TOL`] scan rtol (about 1e-3, the
    ///    scan residual's own accuracy in w_top; one round where the residual is nearly
    ///    linear, more where it is strongly curved; Brent at scan tolerance if they fail);
    /// 2. one round at the geometric mean of the scan's and the preset's rtol (to about 1e-5,
    ///    so that step 3 needs two rounds: one to move, one to confirm);
    /// 3. rounds at the preset's tolerances whose candidate is a full shot, accepted when the
    ///    secant step from it is below `root.x_tol + 10·rtol·w_top` ([`POLISH_REL_TOL`]); that
    ///    step is the reported error, and the accepted shot is the solution.
    ///
    /// If step 3 leaves the bracket or does not converge, Brent with the preset's settings on
    /// brackets around the coarse root (10, 100, 1000 times the scan rtol wide) and then on
    /// the scan bracket widened by up to two grid spacings.
    fn refine_bracket(
        &self,
        m_t: f64,
        (lo, hi): (f64, f64),
        r_lo: Option<f64>,
        r_hi: Option<f64>,
        widen: &dyn Fn(f64, f64, f64) -> (f64, f64),
    ) -> Result<Refined, InclineError> {
        let mut residual = |w: f64| self.holdup_residual(w, m_t);
        if lo == hi {
            residual(lo)?;
            return Ok(Refined {
                w_top: lo,
                evaluations: 1,
                error: 0.0,
                method: "exact",
                shot: None,
            });
        }
        let scan_ode = self.record.scan_ode;
        let mut spent = 0;
        let mut candidates: Vec<(f64, f64)> = Vec::new();
        if let (Some(fa), Some(fb), Method::DormandPrince { rtol: scan_rtol, .. }) =
            (r_lo, r_hi, scan_ode.method)
            && scan_ode != self.record.ode
        {
            // The two predictor stages evaluate the core with the scan's ξ-rule (they only
            // have to land near the root); the accepted rounds use the preset's.
            let pairs = |ode: OdeConfig| {
                move |[x0, x1]: [f64; 2]| {
                    let (a, b) = rayon::join(
                        || self.core_residual(x0, m_t, &ode, &self.scan_boundary),
                        || self.core_residual(x1, m_t, &ode, &self.scan_boundary),
                    );
                    [a, b]
                }
            };
            let cfg = RootConfig {
                max_iterations: POLISH_ITERATIONS,
                ..self.record.root
            };
            // A failure at scan tolerance (e.g. a shot reaching the packing guard) only skips
            // to the brackets below.
            let chord = (lo - fa * (hi - lo) / (fb - fa)).clamp(lo, hi);
            let coarse = match paired_polish(
                pairs(scan_ode),
                chord,
                COARSE_FIRST_OFFSET * chord,
                (lo, hi),
                COARSE_REL_TOL * scan_rtol,
                &cfg,
            ) {
                Ok(p) => Ok((p.x, p.evaluations)),
                Err(_) => find_root_from(
                    |w| self.scan_residual(w, m_t),
                    (lo, fa),
                    (hi, fb),
                    &RootConfig {
                        x_tol: COARSE_REL_TOL * scan_rtol * lo,
                        ..self.record.root
                    },
                )
                .map(|r| (r.x, r.iterations)),
            };
            if let Ok((coarse_x, coarse_evaluations)) = coarse {
                spent += coarse_evaluations;
                let rtol = match self.record.ode.method {
                    Method::DormandPrince { rtol, .. } => rtol,
                    Method::Rk4 { .. } => 0.0,
                };
                let bounds = widen(lo, hi, 1.0);
                // The predictor round: skipped for RK4 or a preset no tighter than the scan.
                let (start, offset) = match self.record.ode.method {
                    Method::DormandPrince {
                        initial_step,
                        max_steps,
                        ..
                    } if rtol < scan_rtol => {
                        let mid = (scan_rtol * rtol).sqrt();
                        let rung = OdeConfig {
                            method: Method::DormandPrince {
                                rtol: mid,
                                atol: mid,
                                initial_step,
                                max_steps,
                            },
                        };
                        match secant_pair_step(pairs(rung), coarse_x, scan_rtol * coarse_x, bounds) {
                            Ok(step) => {
                                spent += 2;
                                (step.next, 10.0 * mid * step.next)
                            }
                            Err(_) => (coarse_x, scan_rtol * coarse_x),
                        }
                    }
                    _ => (coarse_x, scan_rtol * coarse_x),
                };
                let full_and_core = |x0: f64, x1: f64| {
                    rayon::join(
                        || {
                            self.residual_for_holdup(x0, m_t)
                                .map(|(shot, base)| (base.residual, (shot, base)))
                        },
                        || self.holdup_residual(x1, m_t),
                    )
                };
                match accept_pairs(full_and_core, start, offset, bounds, POLISH_REL_TOL * rtol, &cfg) {
                    Ok(a) => {
                        return Ok(Refined {
                            w_top: a.x,
                            evaluations: spent + a.evaluations,
                            error: a.step,
                            method: "secant",
                            shot: Some(a.payload),
                        });
                    }
                    Err(solve::SolveError::System(e)) => return Err(e),
                    Err(_) => spent += POLISH_ITERATIONS,
                }
                let mut delta = 10.0 * scan_rtol;
                for _ in 0..3 {
                    candidates.push((
                        (coarse_x * (1.0 - delta)).max(lo),
                        (coarse_x * (1.0 + delta)).min(hi),
                    ));
                    delta *= 10.0;
                }
            }
        }
        for k in [0.0, 1.0, 2.0] {
            candidates.push(widen(lo, hi, k));
        }
        let mut last = None;
        for (l, h) in candidates {
            match find_root(&mut residual, l, h, &self.record.root) {
                Ok(r) => {
                    return Ok(Refined {
                        w_top: r.x,
                        evaluations: spent + r.evaluations,
                        error: r.bracket.1 - r.bracket.0,
                        method: "brent",
                        shot: None,
                    });
                }
                Err(e @ solve::SolveError::NoBracket { .. }) => {
                    spent += 2;
                    last = Some(e);
                }
                Err(e) => return Err(e.into()),
            }
        }
        Err(last.map_or(InclineError::Indeterminate, InclineError::from))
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
                Ok((z0, 0.0, 0, 0.0))
            } else {
                find_root(residual_at, z0, z1, &self.record.root)
                    .map(|r| (r.x, r.f, r.iterations, r.bracket.1 - r.bracket.0))
                    .map_err(InclineError::from)
            };
            let (zb, f, iterations, width) = match found {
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
                w_top_error: width,
                method: if r0 == 0.0 { "exact" } else { "brent-on-column" },
                energy_residual: f64::NAN,
                ode_steps: traj.info.steps,
                ode_error_estimate: traj.info.error_estimate,
            };
            let sol = self.assemble(shot.clone(), base, root)?;
            self.accept(sol, (z0, z1), &mut solutions, &mut rejected);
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

    /// Keeps (and labels #1, #2, … in the order kept) a solution that satisfies the global
    /// energy balance to `solver.energy_tolerance`
    /// ([`crate::checks::energy_residual`], recorded in [`RootRecord::energy_residual`]);
    /// anything else is not a steady flow of the equations but an artefact of the integration
    /// (e.g. a false root of fixed-step RK4 in a stiff cold column) and goes to `rejected`.
    fn accept(
        &self,
        mut sol: Solution,
        bracket: (f64, f64),
        solutions: &mut Vec<Solution>,
        rejected: &mut Vec<((f64, f64), String)>,
    ) {
        let tol = self.record.energy_tolerance;
        match crate::checks::energy_residual(self, &sol) {
            Ok(r) if r.abs() <= tol => {
                sol.root.energy_residual = r;
                sol.label = solutions.len() + 1;
                solutions.push(sol);
            }
            Ok(r) => rejected.push((
                bracket,
                format!(
                    "fails the global energy balance: relative residual {r:e} > solver.energy_tolerance = {tol:e} at w_top = {} (an integration artefact, not a steady flow)",
                    sol.scalars.w_top
                ),
            )),
            Err(e) => rejected.push((bracket, format!("energy balance not evaluable: {e}"))),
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
