//! The quasi-steady state of a binary mixture at the hold-ups m_tA, m_tB (§7.3): two unknowns
//! at the free surface, w_top and φ = ln(ν_B/ν_A), matched to the energy balance at the mesh
//! (7.34) and to the hold-up of A (7.24).
//!
//! # How it is found
//! - **Cold** ([`Model::solve`]): nested one-dimensional searches. For a composition φ the
//!   energy residual is a function of w_top alone, the monosized problem of Chapter 6, solved
//!   by `solve::shooting` (the bracket scan and refinement ladder at the first φ, the outward
//!   bracket search from the last root after it). The hold-up residual of the state it gives,
//!   h(φ) = m_A/m_tA − 1, falls as φ rises (more B at the top, less A below); it is bracketed
//!   outward from the well-mixed composition φ₀ = ln(m_tB/m_tA) by steps 1, 2, 4, … and its
//!   root found by Brent's method. Then a two-unknown Newton iteration
//!   (`solve::newton`, both residuals at full fidelity) confirms the pair and gives the
//!   Jacobian a continuation reuses.
//! - **Warm** ([`Model::solve_near`]): the two-unknown Newton iteration from a nearby state
//!   (e.g. the last one of a history), with its Jacobian.
//!
//! # What the result holds
//! The base state and its flow rates ṁ_A, ṁ_B (7.41) corrected, the profiles ν_A, ν_B, w, Q
//! against Y, and the degree of segregation D of (7.46) corrected: ½∫|ν_A/m_tA − ν_B/m_tB| dY
//! (the printed ν̄_A in both denominators, `docs/errata.md`; with ν̄_i = m_ti/h the height h
//! cancels): 0 for a mixture of uniform composition, 1 for species that do not overlap.

use rayon::prelude::*;
use solve::Preset;
use solve::newton::{Differences, NewtonConfig, NewtonSystem};
use solve::ode::OdeConfig;
use solve::pool::in_pool;
use solve::root::{RootConfig, ScanConfig};
use solve::shooting::{self, Fidelity, Ladder, Shooting, ShootingConfig};

use crate::BinaryError;
use crate::model::{BaseState, Model, SCAN_RTOL, Shot};

/// The relative tolerance of the pilot shots of a cold solve's search in φ.
const PILOT_RTOL: f64 = 1e-6;
/// The pilot search in φ stops at a bracket this narrow.
const PILOT_PHI_TOL: f64 = 1e-4;
/// The trust region of a warm start about the last state, in (ln w_top, φ).
const WARM_REGION: [f64; 2] = [0.2, 1.0];
/// Halvings of a step in φ that leaves the branch of states.
const MAX_HALVINGS: usize = 6;
/// The first offset of a continued inner root, relative to the extrapolated w_top (about the
/// extrapolation's error in the composition's steps).
const CONTINUED_OFFSET: f64 = 1e-2;
/// A root of the inner problem continues the branch when its w_top is within this log-factor
/// of the extrapolated one.
const BRANCH_JUMP: f64 = 0.4;
/// The most outer evaluations of the bracket search in φ.
const MAX_OUTER: usize = 60;

/// The energy residual in w_top at a fixed composition φ at the free surface.
struct AtComposition<'a> {
    model: &'a Model,
    phi: f64,
}

impl AtComposition<'_> {
    fn ode(&self, fidelity: Fidelity) -> OdeConfig {
        let r = self.model.record();
        match fidelity {
            Fidelity::Scan => r.scan_ode,
            Fidelity::Full => r.ode,
            Fidelity::Intermediate(rtol) => r.ode.with_rtol(rtol),
        }
    }
}

impl Shooting for AtComposition<'_> {
    type Error = BinaryError;
    type Shot = (Shot, BaseState);

    fn value(&self, w: f64, fidelity: Fidelity) -> Result<f64, BinaryError> {
        Ok(self.model.residuals(w, self.phi, &self.ode(fidelity))?[0])
    }

    fn shot(&self, w: f64) -> Result<(f64, (Shot, BaseState)), BinaryError> {
        let shot = self.model.shoot(w, self.phi, &self.model.record().ode, true)?;
        let base = self.model.base(&shot)?;
        Ok((base.residuals[0], (shot, base)))
    }

    fn scan_values(&self, ws: &[f64]) -> Vec<Result<f64, BinaryError>> {
        ws.par_iter().map(|&w| self.value(w, Fidelity::Scan)).collect()
    }

    fn values(&self, ws: &[f64], fidelity: Fidelity) -> Vec<Result<f64, BinaryError>> {
        ws.par_iter().map(|&w| self.value(w, fidelity)).collect()
    }

    fn pair(&self, [x0, x1]: [f64; 2], fidelity: Fidelity) -> [Result<f64, BinaryError>; 2] {
        let (a, b) = rayon::join(|| self.value(x0, fidelity), || self.value(x1, fidelity));
        [a, b]
    }

    fn shot_and_value(
        &self,
        x0: f64,
        x1: f64,
    ) -> (
        Result<(f64, (Shot, BaseState)), BinaryError>,
        Result<f64, BinaryError>,
    ) {
        rayon::join(|| self.shot(x0), || self.value(x1, Fidelity::Full))
    }
}

/// The quasi-steady state at two hold-ups.
#[derive(Debug, Clone)]
pub struct QuasiSteady {
    /// The hold-ups (m_tA, m_tB) it holds.
    pub m_t: [f64; 2],
    /// The free-surface unknowns (w_top, φ = ln(ν_B/ν_A)).
    pub top: [f64; 2],
    /// The full shot (its dense trajectory: the profiles).
    pub shot: Shot,
    /// The state at the mesh and its balances.
    pub base: BaseState,
    /// (ṁ_A, ṁ_B), eq. (7.41) corrected (0 for a species that cannot pass).
    pub m_dot: [f64; 2],
    /// The degree of segregation D, eq. (7.46) corrected (module docs).
    pub segregation: f64,
    /// The largest ν of the mixture in the column. The closure's contact values diverge only
    /// at ν = 1, so cold dense layers can exceed random close packing (about 0.64), which
    /// real spheres cannot: such a state is the theory's, and this says how far it went.
    pub nu_max: f64,
    /// The Jacobian ∂(r_energy, r_holdup)/∂(ln w_top, φ) of the last Newton iteration.
    pub jacobian: Option<[[f64; 2]; 2]>,
    /// Residual evaluations (shots) the solve took.
    pub evaluations: usize,
}

/// One point of the profiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Height above the mesh Y.
    pub y: f64,
    /// ν_A.
    pub nu_a: f64,
    /// ν_B = r³n_B.
    pub nu_b: f64,
    /// w = √T.
    pub w: f64,
    /// The energy flux Q.
    pub q: f64,
}

/// The Newton residual on (ln w_top, φ) at full fidelity.
struct Pair<'a> {
    model: &'a Model,
}

impl NewtonSystem<2> for Pair<'_> {
    type Error = BinaryError;

    /// A column that does not hold the hold-ups (it packed, diluted or ran away) is a point
    /// outside the domain of the residuals: NaN, so that the line search shortens the step.
    fn residual(&self, x: &[f64; 2]) -> Result<[f64; 2], BinaryError> {
        match self.model.residuals(x[0].exp(), x[1], &self.model.record().ode) {
            Err(
                BinaryError::ShotEnded { .. }
                | BinaryError::NegativeShielding { .. }
                | BinaryError::Kinetic(_),
            ) => Ok([f64::NAN; 2]),
            Err(BinaryError::Solve(e)) if !matches!(*e, solve::SolveError::InvalidConfig { .. }) => {
                Ok([f64::NAN; 2])
            }
            other => other,
        }
    }

    /// Forward differences, both columns in parallel.
    fn jacobian(&self, x: &[f64; 2]) -> Option<Result<[[f64; 2]; 2], BinaryError>> {
        let h = fd_step(self.model.record().rtol);
        let f = |dx: [f64; 2]| self.residual(&[x[0] + dx[0], x[1] + dx[1]]);
        let (f0, (fa, fb)) = rayon::join(|| f([0.0, 0.0]), || rayon::join(|| f([h, 0.0]), || f([0.0, h])));
        Some((|| {
            let (f0, fa, fb) = (f0?, fa?, fb?);
            Ok([
                [(fa[0] - f0[0]) / h, (fb[0] - f0[0]) / h],
                [(fa[1] - f0[1]) / h, (fb[1] - f0[1]) / h],
            ])
        })())
    }
}

/// The finite-difference step of the Newton Jacobian: √rtol, balancing the residuals' ODE
/// error (~rtol/h) against the truncation (~h).
fn fd_step(rtol: f64) -> f64 {
    rtol.sqrt().clamp(1e-7, 1e-2)
}

impl Model {
    fn shooting_config(&self) -> Result<ShootingConfig, BinaryError> {
        let r = self.record();
        let preset = r.preset.solve();
        let rtol = r.rtol;
        let scan_rtol = SCAN_RTOL.max(rtol);
        let mut scan = ScanConfig::preset(preset);
        scan.log = true;
        if let Some(n) = self.scene().solver.scan_points {
            scan.points = n;
            scan.stride = scan.stride.min(n - 1).max(1);
        }
        let ladder = (scan_rtol > rtol).then_some(Ladder { scan_rtol, rtol });
        let cfg = ShootingConfig::new(r.w_range, scan, RootConfig::preset(preset), ladder);
        cfg.validate()?;
        Ok(cfg)
    }

    fn newton_config(&self) -> NewtonConfig<2> {
        let r = self.record();
        let mut cfg = NewtonConfig::preset(match r.preset {
            crate::scene::PresetName::Fast => Preset::Fast,
            _ => Preset::Default,
        });
        cfg.differences = Differences::Forward;
        cfg.fd_step = fd_step(r.rtol);
        // Converged at a step of a few ODE tolerances in ln w_top and φ.
        cfg.x_tol = 10.0 * r.rtol;
        cfg.max_iterations = 20;
        cfg.max_evaluations = 200;
        cfg.lower = [r.w_range.0.ln(), -r.ln_ratio_max];
        cfg.upper = [r.w_range.1.ln(), r.ln_ratio_max];
        cfg
    }

    /// The inner root in w_top at composition φ: near `w_guess` if given, else by the scan
    /// (the first root when there are several). Returns (w_top, base, evaluations).
    fn inner(
        &self,
        phi: f64,
        w_guess: Option<f64>,
        cfg: &ShootingConfig,
    ) -> Result<(f64, BaseState, usize), BinaryError> {
        let p = AtComposition { model: self, phi };
        if let Some(w) = w_guess {
            // Continuing a branch of states: the root near the extrapolated w_top, or none (a
            // root far from it belongs to another branch, and h would jump there).
            let f = &self.scene().flow;
            let ended = |why: String| BinaryError::NoQuasiSteadyState {
                m_ta: f.m_ta,
                m_tb: f.m_tb,
                reason: format!(
                    "the branch of states followed from ln(nu_B/nu_A) = {:.6} at the free surface ends before the hold-up of A is matched, at {phi:.6}: {why}",
                    (f.m_tb / f.m_ta).ln()
                ),
            };
            // First the ladder's rounds from the extrapolated w_top inside a trust region (no
            // bracket search: 2–4 shots), then the outward bracket search from it.
            let (a, b) = cfg.range;
            let w = w.clamp(a, b);
            let trust = ((w * (-BRANCH_JUMP).exp()).max(a), (w * BRANCH_JUMP.exp()).min(b));
            if let Ok(found) = shooting::root_continued(&p, w, CONTINUED_OFFSET * w, trust, cfg) {
                return Ok((found.x, found.shot.1, found.evaluations));
            }
            return match shooting::root_near(&p, w, cfg) {
                Ok(found) if (found.x / w).ln().abs() <= BRANCH_JUMP => {
                    Ok((found.x, found.shot.1, found.evaluations))
                }
                Ok(found) => Err(ended(format!(
                    "the nearest root w_top = {:e} is off the branch (extrapolated {w:e})",
                    found.x
                ))),
                Err(shooting::NearFailure::NoSignChange(n)) => Err(ended(format!(
                    "no sign change of the energy residual for w_top in [{:e}, {:e}] around {w:e} (residuals {:e}, {:e}; {} of {} points evaluable)",
                    n.reach.0, n.reach.1, n.residuals.0, n.residuals.1, n.evaluated, n.points
                ))),
                Err(shooting::NearFailure::Rejected { bracket, rejection }) => Err(ended(format!(
                    "the bracket [{:e}, {:e}] of w_top gave no root: {rejection}",
                    bracket.0, bracket.1
                ))),
            };
        }
        let roots = shooting::all_roots(&p, cfg, |found| Ok((found.x, found.shot.1, found.evaluations)))
            .map_err(BinaryError::from)?;
        let evaluable = roots.samples.iter().filter(|p| p.1.is_some()).count();
        let (n, first_error) = (roots.samples.len(), roots.first_error);
        let Some(first) = roots.accepted.into_iter().next() else {
            let f = &self.scene().flow;
            let why = match first_error {
                Some(e) if evaluable < n => format!(
                    "; {evaluable} of {n} scan points could be integrated to the hold-ups, the first that could not: {e}"
                ),
                _ => String::new(),
            };
            return Err(BinaryError::NoQuasiSteadyState {
                m_ta: f.m_ta,
                m_tb: f.m_tb,
                reason: format!(
                    "at ln(nu_B/nu_A) = {phi} at the free surface, the energy balance at the mesh (7.34) has no root for w_top in [{:e}, {:e}] (solver.w_top_min, solver.w_top_max){why}",
                    cfg.range.0, cfg.range.1
                ),
            });
        };
        Ok(first)
    }

    /// The quasi-steady state at the scene's hold-ups from nothing (module docs).
    ///
    /// # Errors
    /// [`BinaryError::NoQuasiSteadyState`] when no composition in ±`solver.ln_ratio_max` gives
    /// the hold-up of A, or the inner search finds no root; [`BinaryError::NotConverged`]
    /// from the final Newton iteration; shot and rate errors.
    pub fn solve(&self) -> Result<QuasiSteady, BinaryError> {
        in_pool(|| self.solve_cold())
    }

    fn solve_cold(&self) -> Result<QuasiSteady, BinaryError> {
        // Elastic particles on an elastic mesh dissipate nothing: the energy the vibration
        // supplies has nowhere to go, and there is no steady state.
        let f = self.scene().flow;
        if self.scene().material.restitutions().iter().all(|&e| e == 1.0) && self.record().trace_b > 0.0 {
            return Err(BinaryError::NoQuasiSteadyState {
                m_ta: f.m_ta,
                m_tb: f.m_tb,
                reason: "every restitution (material.e_aa, e_bb, e_ab, e_aw, e_bw) is 1: nothing dissipates the energy the vibrating mesh supplies".into(),
            });
        }
        // The search in φ runs on pilot shots; the Newton iteration then corrects the pair at
        // full tolerance (a few iterations: the pilot is ~PILOT_RTOL and PILOT_PHI_TOL off).
        let pilot = if self.record().rtol < PILOT_RTOL {
            self.with_rtol(PILOT_RTOL)
        } else {
            self.clone()
        };
        let cfg = pilot.shooting_config()?;
        let lim = self.record().ln_ratio_max;
        let mut evaluations = 0;
        // (φ, ln w_top, h) of the inner roots so far: the w_top of a new φ is extrapolated from
        // the two nearest.
        let mut seen: Vec<(f64, f64, f64)> = Vec::new();
        let mut h = |phi: f64| -> Result<f64, BinaryError> {
            let mut near: Vec<&(f64, f64, f64)> = seen.iter().collect();
            near.sort_by(|x, y| (x.0 - phi).abs().total_cmp(&(y.0 - phi).abs()));
            let guess = match near.as_slice() {
                [] => None,
                [p] => Some(p.1.exp()),
                [p, q, ..] => {
                    let slope = if p.0 != q.0 {
                        (p.1 - q.1) / (p.0 - q.0)
                    } else {
                        0.0
                    };
                    Some((p.1 + slope * (phi - p.0)).exp())
                }
            };
            let (w, base, n) = pilot.inner(phi, guess, &cfg)?;
            evaluations += n;
            let v = base.residuals[1];
            seen.push((phi, w.ln(), v));
            Ok(v)
        };
        let no_match = |phi: f64, h: f64| BinaryError::NoQuasiSteadyState {
            m_ta: f.m_ta,
            m_tb: f.m_tb,
            reason: format!(
                "the hold-up of A cannot be matched for ln(nu_B/nu_A) at the free surface in [-{lim}, {lim}] (solver.ln_ratio_max): ln(m_A/m_tA) = {h:e} at {phi}"
            ),
        };
        // h = ln(m_A/m_tA) falls as φ rises, with a slope of order −1 (less near a segregated
        // state): secant steps from φ₀ (the first with slope −1), growing at most 4-fold, a
        // step off the end of the branch halved, until the sign changes; then Brent's method
        // on the bracket to PILOT_PHI_TOL.
        // The first composition: the well-mixed one; where the energy balance has no root
        // there, compositions farther out on both sides, 2, 4, 8, … away.
        let mixed = (f.m_tb / f.m_ta).ln().clamp(-lim, lim);
        let (phi0, h0) = 'first: {
            let first_error = match h(mixed) {
                Ok(v) => break 'first (mixed, v),
                Err(e @ BinaryError::NoQuasiSteadyState { .. }) => e,
                Err(e) => return Err(e),
            };
            let mut tried = vec![mixed];
            let mut d = 2.0;
            while d <= 2.0 * lim {
                for phi in [mixed - d, mixed + d] {
                    if phi.abs() <= lim {
                        tried.push(phi);
                        if let Ok(v) = h(phi) {
                            break 'first (phi, v);
                        }
                    }
                }
                d *= 2.0;
            }
            let BinaryError::NoQuasiSteadyState { reason, .. } = first_error else {
                return Err(first_error);
            };
            let list = tried
                .iter()
                .map(|p| format!("{p:.3}"))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(BinaryError::NoQuasiSteadyState {
                m_ta: f.m_ta,
                m_tb: f.m_tb,
                reason: format!(
                    "the energy balance at the mesh (7.34) has no root in w_top at any of the free-surface compositions ln(nu_B/nu_A) = {list} (at the well-mixed one: {reason}) (a strongly heated bed's base can run away hot first: the conductivity (7.20) is collisional only)"
                ),
            });
        };
        let search: Result<f64, BinaryError> = 'search: {
            let (mut a, mut ha) = (phi0, h0);
            let mut last_step = ha;
            let mut slope = -1.0_f64;
            let mut outer = 1;
            let bracket = loop {
                if ha == 0.0 {
                    break 'search Ok(a);
                }
                let mut step = -ha / slope;
                step = step.signum() * step.abs().clamp(1e-3, 4.0 * last_step.abs().max(0.25));
                let mut b = (a + step).clamp(-lim, lim);
                if b == a {
                    break 'search Err(no_match(a, ha));
                }
                let mut halvings = 0;
                let hb = loop {
                    outer += 1;
                    match h(b) {
                        Ok(v) => break v,
                        Err(_) if halvings < MAX_HALVINGS && outer < MAX_OUTER => {
                            halvings += 1;
                            b = 0.5 * (a + b);
                        }
                        Err(e) => break 'search Err(e),
                    }
                };
                if hb == 0.0 {
                    break 'search Ok(b);
                }
                if (hb > 0.0) != (ha > 0.0) {
                    break ((a, ha), (b, hb));
                }
                let sl = (hb - ha) / (b - a);
                // A secant slope of the wrong sign: keep the last (h falls with φ).
                if sl < 0.0 && sl.is_finite() {
                    slope = sl;
                }
                if outer > MAX_OUTER {
                    break 'search Err(no_match(b, hb));
                }
                (a, ha, last_step) = (b, hb, b - a);
            };
            let root_cfg = RootConfig {
                x_tol: PILOT_PHI_TOL,
                ..RootConfig::preset(self.record().preset.solve())
            };
            solve::root::find_root_from(&mut h, bracket.0, bracket.1, &root_cfg)
                .map(|r| r.x)
                .map_err(BinaryError::from)
        };
        // The pilot point with the smallest |h| (the root, or the best found before a failure
        // near a fold of the inner problem), then Newton at full tolerance; where either the
        // search or Newton fails, the curve of states is followed through its folds.
        let best = seen
            .iter()
            .min_by(|x, y| x.2.abs().total_cmp(&y.2.abs()))
            .copied()
            .unwrap_or((phi0, 0.0, h0));
        let start = match &search {
            Ok(phi) => seen
                .iter()
                .min_by(|x, y| (x.0 - phi).abs().total_cmp(&(y.0 - phi).abs()))
                .map_or([best.1, best.0], |p| [p.1, *phi]),
            Err(_) => [best.1, best.0],
        };
        let last = *seen.last().unwrap_or(&best);
        let dir = if last.2 > 0.0 { 1.0 } else { -1.0 };
        let first_error = match (&search, self.newton_from(start, None, None)) {
            (_, Ok(mut q)) => {
                q.evaluations += evaluations;
                return Ok(q);
            }
            (Err(e), _) => e.clone(),
            (Ok(_), Err(e)) => e,
        };
        if seen.is_empty() {
            return Err(first_error);
        }
        let (x, n) = pilot.through_folds((last.1, last.0), dir)?;
        let mut q = self.newton_from(x, None, None)?;
        q.evaluations += evaluations + n;
        Ok(q)
    }

    /// From a state (ln w_top, φ) = `start` on the curve r_energy = 0, follows the curve by
    /// pseudo-arclength continuation (`solve::continuation`, x = ln w_top, p = φ, first
    /// towards `dir` in φ) until the hold-up residual h changes sign; returns the point of
    /// the pair with the smaller |h| and the shots spent.
    fn through_folds(&self, start: (f64, f64), dir: f64) -> Result<([f64; 2], usize), BinaryError> {
        let f = self.scene().flow;
        let lim = self.record().ln_ratio_max;
        let ode = self.record().ode;
        let mut h_at: std::collections::HashMap<(u64, u64), f64> = std::collections::HashMap::new();
        let mut r = |x: f64, p: f64| -> Result<f64, BinaryError> {
            let v = self.residuals(x.exp(), p, &ode)?;
            h_at.insert((x.to_bits(), p.to_bits()), v[1]);
            Ok(v[0])
        };
        let mut cfg = solve::continuation::ContinuationConfig::preset(Preset::Fast);
        cfg.ds = 0.2;
        cfg.ds_min = 1e-4;
        cfg.ds_max = 1.0;
        cfg.max_points = 200;
        cfg.direction = dir;
        cfg.fd_step = 1e-3;
        cfg.x_range = (self.record().w_range.0.ln(), self.record().w_range.1.ln());
        cfg.p_range = (-lim, lim);
        cfg.corrector.x_tol = 1e-8;
        let branch = solve::continuation::follow(&mut r, start, &cfg).map_err(BinaryError::from)?;
        let hs: Vec<Option<f64>> = branch
            .points
            .iter()
            .map(|z| h_at.get(&(z.0.to_bits(), z.1.to_bits())).copied())
            .collect();
        for k in 1..branch.points.len() {
            if let (Some(a), Some(b)) = (hs[k - 1], hs[k])
                && (a > 0.0) != (b > 0.0)
            {
                let z = if a.abs() < b.abs() {
                    branch.points[k - 1]
                } else {
                    branch.points[k]
                };
                return Ok(([z.0, z.1], branch.evaluations));
            }
        }
        Err(BinaryError::NoQuasiSteadyState {
            m_ta: f.m_ta,
            m_tb: f.m_tb,
            reason: format!(
                "along the curve of states that meet the energy balance at the mesh, followed through its folds from ln(nu_B/nu_A) = {:.4} at the free surface ({} points), the hold-up of A is never matched",
                start.1,
                branch.points.len()
            ),
        })
    }

    /// The quasi-steady state near `prev` (a state at nearby hold-ups or settings): the
    /// two-unknown Newton iteration from its free-surface values and Jacobian.
    ///
    /// # Errors
    /// [`BinaryError::NotConverged`] (with both residuals); shot and rate errors.
    pub fn solve_near(&self, prev: &QuasiSteady) -> Result<QuasiSteady, BinaryError> {
        // Within a trust region about the last state: the Newton step of a Jacobian near a
        // fold is long, and may reach another state (another branch) instead of this one's.
        let x0 = [prev.top[0].ln(), prev.top[1]];
        let region = (
            [x0[0] - WARM_REGION[0], x0[1] - WARM_REGION[1]],
            [x0[0] + WARM_REGION[0], x0[1] + WARM_REGION[1]],
        );
        in_pool(|| self.newton_from(x0, prev.jacobian, Some(region)))
    }

    fn newton_from(
        &self,
        x0: [f64; 2],
        jacobian: Option<[[f64; 2]; 2]>,
        region: Option<([f64; 2], [f64; 2])>,
    ) -> Result<QuasiSteady, BinaryError> {
        let mut cfg = self.newton_config();
        // From a warm Jacobian, Broyden's updates: one shot per iteration instead of three.
        // Measured: a 1 % step in m_tA at Fig 7.8's and Fig 7.2's scenes takes 0.5-0.9 ms with
        // them, 1.1-2.0 ms with a fresh difference Jacobian each iteration, same state to 1e-11.
        cfg.broyden = jacobian.is_some();
        if let Some((lo, hi)) = region {
            for i in 0..2 {
                cfg.lower[i] = cfg.lower[i].max(lo[i]);
                cfg.upper[i] = cfg.upper[i].min(hi[i]);
            }
        }
        let sol = solve::newton::solve_warm(&Pair { model: self }, x0, jacobian, &cfg).map_err(|e| {
            let f = &self.scene().flow;
            match e {
                solve::SolveError::NewtonNotConverged { iterations, at, .. } => BinaryError::NotConverged {
                    m_ta: f.m_ta,
                    m_tb: f.m_tb,
                    iterations,
                    r_energy: at.residual.first().copied().unwrap_or(f64::NAN),
                    r_holdup: at.residual.get(1).copied().unwrap_or(f64::NAN),
                },
                other => BinaryError::from(other),
            }
        })?;
        let (w, phi) = (sol.x[0].exp(), sol.x[1]);
        let shot = self.shoot(w, phi, &self.record().ode, true)?;
        let base = self.base(&shot)?;
        let tol = self.record().check_tolerance;
        for (check, v) in [
            ("energy balance at the mesh (7.34)", base.residuals[0]),
            ("hold-up of A (7.24)", base.residuals[1]),
        ] {
            if v.is_nan() || v.abs() > tol {
                return Err(BinaryError::CheckFailed {
                    check,
                    value: v.abs(),
                    tolerance: tol,
                });
            }
        }
        let segregation = self.segregation(&shot);
        let r3 = self.scene().material.r.powi(3);
        let nu_max = shot
            .trajectory
            .ys
            .iter()
            .map(|y| y[0].exp() + r3 * y[1].exp())
            .fold(0.0_f64, f64::max);
        let f = self.scene().flow;
        Ok(QuasiSteady {
            m_t: [f.m_ta, f.m_tb],
            nu_max,
            top: [w, phi],
            m_dot: [base.rates.species[0].mass_flux, base.rates.species[1].mass_flux],
            segregation,
            jacobian: sol.jacobian,
            evaluations: sol.evaluations + 1,
            shot,
            base,
        })
    }

    /// D = ½∫|ν_A/m_tA − ν_B/m_tB| dY over the column (7.46) corrected: Gauss–Legendre on
    /// each step of the dense trajectory (in s, dY = (P/ν) ds), split where the integrand
    /// changes sign.
    fn segregation(&self, shot: &Shot) -> f64 {
        let f = self.scene().flow;
        let r3 = self.scene().material.r.powi(3);
        let tr = &shot.trajectory;
        let diff = |s: f64| -> Option<(f64, f64)> {
            let y = tr.at(s)?;
            let (na, nb) = (y[0].exp(), r3 * y[1].exp());
            Some((na / f.m_ta - nb / f.m_tb, s.exp() / (na + nb)))
        };
        // 5-point Gauss–Legendre on [0, 1].
        const X: [f64; 5] = [
            0.046_910_077_030_668,
            0.230_765_344_947_158,
            0.5,
            0.769_234_655_052_842,
            0.953_089_922_969_332,
        ];
        const W: [f64; 5] = [
            0.118_463_442_528_095,
            0.239_314_335_249_683,
            0.284_444_444_444_444,
            0.239_314_335_249_683,
            0.118_463_442_528_095,
        ];
        let gl = |a: f64, b: f64| -> f64 {
            X.iter()
                .zip(W)
                .filter_map(|(&x, w)| diff(a + x * (b - a)).map(|(d, j)| w * d.abs() * j))
                .sum::<f64>()
                * (b - a)
        };
        let mut total = 0.0;
        for k in 0..tr.xs.len().saturating_sub(1) {
            let (a, b) = (tr.xs[k], tr.xs[k + 1]);
            let (Some((da, _)), Some((db, _))) = (diff(a), diff(b)) else {
                continue;
            };
            if (da > 0.0) != (db > 0.0) && da != 0.0 && db != 0.0 {
                // The crossing, by bisection on the dense output.
                let (mut lo, mut hi) = (a, b);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    match diff(mid) {
                        Some((dm, _)) if (dm > 0.0) == (da > 0.0) => lo = mid,
                        _ => hi = mid,
                    }
                }
                total += gl(a, lo) + gl(lo, b);
            } else {
                total += gl(a, b);
            }
        }
        0.5 * total
    }
}

impl Model {
    /// The profile point of `state` at height `y` above the mesh, on the dense trajectory;
    /// `None` above the free surface (or for a non-finite `y`).
    #[must_use]
    pub fn profile_at(&self, state: &QuasiSteady, y: f64) -> Option<ProfilePoint> {
        let z = state.base.depth - y;
        if !(z >= 0.0 && y >= 0.0) {
            return None;
        }
        let tr = &state.shot.trajectory;
        let (s, st) = if y == 0.0 {
            (*tr.xs.last()?, *tr.ys.last()?)
        } else {
            tr.where_component(3, z)?
        };
        let (na, nb) = (st[0].exp(), st[1].exp());
        let c = self.closure().eval(na, nb).ok()?;
        Some(ProfilePoint {
            y,
            nu_a: na,
            nu_b: self.scene().material.r.powi(3) * nb,
            w: (s.exp() / c.pressure_factor()).sqrt(),
            q: st[2],
        })
    }

    /// The profiles of `state` at the stored points of its trajectory, from the mesh (Y = 0)
    /// up to the free surface.
    ///
    /// # Errors
    /// Closure errors (none for a state this model solved).
    pub fn profiles(&self, state: &QuasiSteady) -> Result<Vec<ProfilePoint>, BinaryError> {
        let tr = &state.shot.trajectory;
        let beta = state.base.depth;
        let r3 = self.scene().material.r.powi(3);
        let mut out = Vec::with_capacity(tr.xs.len());
        for (&s, y) in tr.xs.iter().zip(&tr.ys) {
            let (na, nb) = (y[0].exp(), y[1].exp());
            let c = self.closure().eval(na, nb)?;
            out.push(ProfilePoint {
                y: beta - y[3],
                nu_a: na,
                nu_b: r3 * nb,
                w: (s.exp() / c.pressure_factor()).sqrt(),
                q: y[2],
            });
        }
        out.reverse();
        Ok(out)
    }
}
