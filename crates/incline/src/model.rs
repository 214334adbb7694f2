//! The assembled model of a scene and the shooting of §4.3.
//!
//! # The column equations, eqs. (4.8), (4.9), (4.12), (4.13), (4.23)
//! With S/P = tan φ everywhere (4.15; integrating (4.1)–(4.2) from the free surface gives
//! S = sin φ ∫ν, P = cos φ ∫ν plus the tiny free-surface pressure), the layer is integrated
//! downward in the depth z = Y_surface − Y from the free surface, where ν = ν_top, H = 0
//! (4.16) and w = w_top. The state is
//!
//! | index | variable | d/dz |
//! |---|---|---|
//! | 0 | x = ln(ν/(ν_m − ν)) | −ν'·ν_m/(ν(ν_m − ν)), ν' of (4.12) |
//! | 1 | ln w | −H, (4.8) |
//! | 2 | H = w'/w | −H' of (4.9) (χ² sign corrected) |
//! | 3 | m = ∫ν dz | ν, (4.23) |
//! | 4 | U = ∫u' dz | u' of (4.13) |
//! | 5 | ∫νU dz | νU |
//! | 6 | ∫Γ dz | Γ of (4.7) |
//! | 7 | ∫S u' dz | tan φ·P·u' |
//! | 8 | ∫w dz | w |
//! | 9 | ∫νw dz | νw |
//!
//! (primes are d/dY). The logit of ν and ln w keep ν ∈ (0, ν_m) and w > 0 for every finite
//! state, so a trial step of the integrator can never leave the closure's domain; a guard
//! event stops the integration when 1 − ν/ν_m falls below [`PACKING_GUARD`].
//!
//! The velocity needs no second pass: u(Y) = u_base + ∫₀^Y u' dY with u_base = −v (U = 0 at
//! the base, v = U − u the slip) is u(z) = −v + U(z_b) − U(z) at depth z, and
//! ṁ = ∫νu dY (4.24) = (−v + U(z_b)) m_t − ∫νU dz. This is the integration of (4.13) from the
//! base upward, done on the same steps.
//!
//! # Base conditions and residual
//! At the base (where m = m_t, or where the residual vanishes when w_top is prescribed) the
//! slip v follows from (4.20) (last factor 1) and the required w' from (4.22) (no leading
//! minus), both from `boundary::bumpy`; the shooting residual is
//! r = H_base − w'_(4.22)/w_base, the integrated H minus the one the energy balance at the base
//! requires.

use boundary::FlowState;
use boundary::bumpy::BumpyBoundary;
use kinetic::{Coefficients, JenkinsRichman, Restitution};
use solve::ode::{Method, OdeConfig, OdeSystem, Trajectory, integrate, integrate_to_end};
use solve::root::{RootConfig, ScanConfig};
use solve::shooting::{Ladder, ShootingConfig};

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use crate::InclineError;
use crate::scene::{Scene, Target};

/// Number of state components of the column ODE (module docs).
pub const N_STATE: usize = 10;
/// The integration stops when 1 − ν/ν_m falls below this (the closure is evaluated to about
/// 2⁻⁵³ of ν_m; 1e-10 leaves six digits of 1 − ν/ν_m).
pub const PACKING_GUARD: f64 = 1e-10;
/// The logit x = ln(ν/(ν_m − ν)) at [`PACKING_GUARD`]: ln((1 − g)/g).
const X_GUARD: f64 = 23.025_850_929_840_457;

/// Solver settings actually used (recorded in every result).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverRecord {
    /// The preset named in the scene.
    pub preset: crate::scene::PresetName,
    /// The ODE method and tolerances.
    pub ode: OdeConfig,
    /// The root-finder settings.
    pub root: RootConfig,
    /// The boundary's ξ-quadrature preset.
    pub xi_preset: geometry::quad::Preset,
    /// The w_top range scanned for brackets.
    pub w_range: (f64, f64),
    /// The bracket scan: points, first-pass stride (1: every point), log spacing, bend
    /// (`solve::shooting::ScanStage::preset` with the scene's `solver.scan` overrides).
    pub scan: ScanConfig,
    /// The ODE settings of the scan shots (brackets are refined with `ode`).
    pub scan_ode: OdeConfig,
    /// The ξ-quadrature preset of the scan shots' base conditions: the preset's, except
    /// `default` in place of the adaptive rule of `accurate`.
    pub scan_xi_preset: geometry::quad::Preset,
    /// Largest |relative residual| of the global energy balance of a returned solution.
    pub energy_tolerance: f64,
    /// ν at the free surface.
    pub nu_top: f64,
    /// Mass fraction defining β.
    pub mass_fraction: f64,
    /// The run budget of each solve (`solver.budget`).
    pub budget: crate::scene::Budget,
    /// The depth limit of every column (`solver.ode.max_depth`); `None`: 100 times the depth
    /// an isothermal column at the shot's w_top needs ([`Model::max_depth`]). A flow deeper
    /// than the limit is not found: its columns stop before they hold m_t.
    pub max_depth: Option<f64>,
}

/// A scene assembled and validated: closure, restitution, boundary and solver settings.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) scene: Scene,
    pub(crate) closure: JenkinsRichman,
    pub(crate) nu_m: f64,
    pub(crate) e: Restitution,
    pub(crate) boundary: BumpyBoundary,
    /// The boundary with the scan's ξ-rule (see [`SolverRecord::scan_xi_preset`]).
    pub(crate) scan_boundary: BumpyBoundary,
    pub(crate) phi: f64,
    pub(crate) sin_phi: f64,
    pub(crate) cos_phi: f64,
    pub(crate) tan_phi: f64,
    pub(crate) target: Target,
    pub(crate) record: SolverRecord,
    /// The settings of `solve::shooting` for the w_top search (from `record`).
    pub(crate) shooting: ShootingConfig,
    /// The progress hook of long solves ([`Model::with_progress`]).
    pub(crate) progress: Option<ProgressHook>,
}

/// What a progress hook ([`Model::with_progress`]) is told about a running solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressReport {
    /// Right-hand-side evaluations of the column ODE so far in this solve, all threads (counted
    /// in chunks of [`METER_CHUNK`]).
    pub evaluations: u64,
    /// The evaluation budget (`solver.budget.evaluations`).
    pub max_evaluations: u64,
    /// Wall-clock time since the solve started.
    pub elapsed: Duration,
    /// The wall-clock budget (`solver.budget.seconds`).
    pub max_seconds: f64,
    /// Depth below the free surface of the integration that reported (in σ).
    pub depth: f64,
}

/// A progress hook: called from the solver's threads (at most once per interval, see
/// [`Model::with_progress`]) while a solve runs. Any `Fn(&ProgressReport) + Send + Sync` is one.
pub trait Progress: Send + Sync {
    /// One report.
    fn report(&self, report: &ProgressReport);
}

impl<F: Fn(&ProgressReport) + Send + Sync> Progress for F {
    fn report(&self, report: &ProgressReport) {
        self(report);
    }
}

/// An installed progress hook and the least time between two of its calls.
#[derive(Clone)]
pub(crate) struct ProgressHook {
    hook: Arc<dyn Progress>,
    interval: Duration,
}

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProgressHook")
            .field("interval", &self.interval)
            .finish_non_exhaustive()
    }
}

/// Right-hand-side evaluations counted locally by one integration before they are charged to
/// the solve's budget (one atomic add and one clock read per chunk keep the metering off the
/// hot path; a budget is therefore exceeded by at most one chunk per thread).
pub const METER_CHUNK: u32 = 256;

/// The run budget of one solve (`solver.budget`): evaluations and wall clock shared by every
/// integration of the solve, on every thread, and the progress hook.
pub(crate) struct Meter<'a> {
    start: Instant,
    max_seconds: f64,
    max_evaluations: u64,
    spent: AtomicU64,
    /// 0: within budget; 1: evaluations exhausted; 2: wall clock exhausted.
    exhausted: AtomicU8,
    /// Nanoseconds since `start` of the last progress report.
    last_report: AtomicU64,
    progress: Option<&'a ProgressHook>,
}

impl<'a> Meter<'a> {
    /// A fresh budget for one solve of `model`.
    pub(crate) fn new(model: &'a Model) -> Self {
        let b = &model.record.budget;
        Meter {
            start: Instant::now(),
            max_seconds: b.seconds,
            max_evaluations: b.evaluations,
            spent: AtomicU64::new(0),
            exhausted: AtomicU8::new(0),
            last_report: AtomicU64::new(0),
            progress: model.progress.as_ref(),
        }
    }

    /// Charges `n` evaluations made at depth `z`; the budget error once either limit is passed
    /// (and at every later charge: an exhausted budget stays exhausted).
    #[cold]
    fn charge(&self, n: u32, z: f64) -> Result<(), InclineError> {
        let spent = self.spent.fetch_add(u64::from(n), Ordering::Relaxed) + u64::from(n);
        let elapsed = self.start.elapsed();
        if spent > self.max_evaluations {
            let _ = self
                .exhausted
                .compare_exchange(0, 1, Ordering::Relaxed, Ordering::Relaxed);
        } else if elapsed.as_secs_f64() > self.max_seconds {
            let _ = self
                .exhausted
                .compare_exchange(0, 2, Ordering::Relaxed, Ordering::Relaxed);
        }
        if let Some(e) = self.error() {
            return Err(e);
        }
        if let Some(p) = self.progress {
            let now = elapsed.as_nanos() as u64;
            let last = self.last_report.load(Ordering::Relaxed);
            let due = now.saturating_sub(last) >= p.interval.as_nanos() as u64;
            // One thread wins each interval.
            if due
                && self
                    .last_report
                    .compare_exchange(last, now.max(1), Ordering::Relaxed, Ordering::Relaxed)
                    .is_ok()
            {
                p.hook.report(&ProgressReport {
                    evaluations: spent,
                    max_evaluations: self.max_evaluations,
                    elapsed,
                    max_seconds: self.max_seconds,
                    depth: z,
                });
            }
        }
        Ok(())
    }

    /// The budget error if the budget is exhausted ([`InclineError::BudgetExhausted`]).
    pub(crate) fn error(&self) -> Option<InclineError> {
        match self.exhausted.load(Ordering::Relaxed) {
            1 => Some(InclineError::BudgetExhausted {
                key: "solver.budget.evaluations",
                spent: self.spent.load(Ordering::Relaxed) as f64,
                limit: self.max_evaluations as f64,
            }),
            2 => Some(InclineError::BudgetExhausted {
                key: "solver.budget.seconds",
                // To the millisecond: the message is read by a person.
                spent: (self.start.elapsed().as_secs_f64() * 1e3).round() / 1e3,
                limit: self.max_seconds,
            }),
            _ => None,
        }
    }

    /// `Err` with the budget error if the budget is exhausted, else `result` (a failure caused
    /// by the budget is reported as the budget, not as what it broke).
    pub(crate) fn check<T>(&self, result: Result<T, InclineError>) -> Result<T, InclineError> {
        match self.error() {
            Some(e) => Err(e),
            None => result,
        }
    }
}

/// The local evaluation counter of one integration ([`METER_CHUNK`]).
pub(crate) struct Tally<'a> {
    meter: &'a Meter<'a>,
    count: Cell<u32>,
}

impl<'a> Tally<'a> {
    pub(crate) fn new(meter: &'a Meter<'a>) -> Self {
        Tally {
            meter,
            count: Cell::new(0),
        }
    }

    /// Counts one evaluation at depth `z`, charging the meter every [`METER_CHUNK`].
    #[inline(always)]
    fn tick(&self, z: f64) -> Result<(), InclineError> {
        let n = self.count.get() + 1;
        if n >= METER_CHUNK {
            self.count.set(0);
            self.meter.charge(n, z)
        } else {
            self.count.set(n);
            Ok(())
        }
    }
}

/// The state at the base of one shot and the base conditions evaluated there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseState {
    /// Depth of the base below the free surface (the total integrated depth).
    pub depth: f64,
    /// ν at the base.
    pub nu: f64,
    /// w at the base.
    pub w: f64,
    /// H = w'/w at the base from the integration.
    pub h: f64,
    /// Slip v = U − u from (4.20) (U = 0, so u_base = −v).
    pub slip: f64,
    /// w' required by (4.22) at that slip.
    pub w_prime_required: f64,
    /// Residual r = H − w'_required/w.
    pub residual: f64,
    /// The state vector at the base.
    pub(crate) y: [f64; N_STATE],
}

/// One integration from the free surface.
#[derive(Debug, Clone)]
pub struct Shot {
    /// w at the free surface.
    pub w_top: f64,
    /// The trajectory (depth z from the free surface), with dense output.
    pub trajectory: Trajectory<N_STATE>,
    /// Why it stopped.
    pub stop: StopReason,
    /// ν_m of the closure (to decode the logit state).
    pub(crate) nu_m: f64,
}

/// Why an integration from the free surface stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The hold-up target was reached (event m = target).
    Target,
    /// 1 − ν/ν_m fell below [`PACKING_GUARD`].
    Packing,
    /// ν fell below [`DILUTION_FACTOR`]·ν_top below the surface: the temperature diverges with
    /// depth and the hold-up saturates below the target.
    Diluted,
    /// The depth limit [`Model::max_depth`] was reached.
    DepthLimit,
}

/// The integration stops (as [`StopReason::Diluted`]) when ν falls below this multiple of
/// ν_top: a column whose temperature grows so fast with depth that ν decays 1000-fold adds
/// no more mass (observed: the hold-up then saturates, e.g. at 19.3 for w_top = 1e-3 in the
/// Fig. 4.2 bed).
pub const DILUTION_FACTOR: f64 = 1e-3;

/// The column ODE of the module docs, in the depth z.
pub(crate) struct Column<'a> {
    pub model: &'a Model,
    pub target_mass: f64,
    pub tally: Tally<'a>,
}

impl Model {
    /// Validates the scene and assembles closure, boundary (with the preset's ξ-rule) and
    /// solver settings.
    ///
    /// # Errors
    /// Everything [`Scene::validate`] reports, and invalid solver overrides
    /// ([`InclineError::SolverConfig`]).
    pub fn new(scene: &Scene) -> Result<Self, InclineError> {
        let parts = scene.parts()?;
        let s = &scene.solver;
        let preset = s.preset;
        let boundary =
            BumpyBoundary::with_preset(parts.wall.clone(), parts.e_w, parts.vibration, preset.quad())?
                .with_closure(parts.closure);
        let scan_xi_preset = match preset.quad() {
            geometry::quad::Preset::Accurate => geometry::quad::Preset::Default,
            p => p,
        };
        let scan_boundary =
            BumpyBoundary::with_preset(parts.wall, parts.e_w, parts.vibration, scan_xi_preset)?
                .with_closure(parts.closure);
        let ode = s.ode.config(preset)?;
        let stage = s.scan.stage(preset)?;
        let scan_ode = match ode.method {
            Method::DormandPrince {
                rtol,
                atol,
                initial_step,
                max_steps,
            } => OdeConfig {
                method: Method::DormandPrince {
                    rtol: rtol.max(stage.rtol),
                    atol: atol.max(stage.rtol),
                    initial_step,
                    max_steps,
                },
            },
            Method::Dop853 {
                rtol,
                atol,
                initial_step,
                max_steps,
            } => OdeConfig {
                method: Method::Dop853 {
                    rtol: rtol.max(stage.rtol),
                    atol: atol.max(stage.rtol),
                    initial_step,
                    max_steps,
                },
            },
            // RK4 (the dissertation's method) scans with its own step.
            Method::Rk4 { .. } => ode,
        };
        scan_ode.validate()?;
        let root = s.root.config(preset)?;
        let phi = parts.phi;
        // The refinement ladder where the scan's tolerances differ from the preset's.
        let ladder = match (scan_ode.method, ode.method) {
            (Method::DormandPrince { rtol: scan_rtol, .. }, Method::DormandPrince { rtol, .. })
                if scan_ode != ode =>
            {
                Some(Ladder { scan_rtol, rtol })
            }
            _ => None,
        };
        let shooting = ShootingConfig::new(s.scan.range(), stage.scan, root, ladder);
        Ok(Model {
            scene: scene.clone(),
            closure: parts.closure,
            nu_m: parts.closure.nu_m(),
            e: parts.e,
            boundary,
            scan_boundary,
            phi,
            sin_phi: phi.sin(),
            cos_phi: phi.cos(),
            tan_phi: phi.tan(),
            target: parts.target,
            record: SolverRecord {
                preset,
                ode,
                root,
                xi_preset: preset.quad(),
                scan_xi_preset,
                w_range: s.scan.range(),
                scan: stage.scan,
                scan_ode,
                energy_tolerance: s.checks.energy_tolerance,
                nu_top: scene.flow.nu_top,
                mass_fraction: scene.flow.mass_fraction,
                budget: s.budget.budget(),
                max_depth: scene.solver.ode.max_depth,
            },
            shooting,
            progress: None,
        })
    }

    /// The same model at inclination `phi_deg` (degrees): only φ and its sines change; the
    /// closure, the boundary (which does not depend on φ) and the solver settings are kept,
    /// so a sweep or continuation in φ does not rebuild them at every residual evaluation.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] (`flow.phi_deg`) outside [0, 45].
    pub fn with_phi(&self, phi_deg: f64) -> Result<Model, InclineError> {
        crate::scene::check_phi_deg(phi_deg)?;
        let mut m = self.clone();
        m.scene.flow.phi_deg = phi_deg;
        let phi = phi_deg.to_radians();
        m.phi = phi;
        m.sin_phi = phi.sin();
        m.cos_phi = phi.cos();
        m.tan_phi = phi.tan();
        Ok(m)
    }

    /// The same model with the prescribed hold-up `m_t` (replacing a prescribed hold-up or
    /// free-surface temperature); everything else is kept.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] (`flow.m_t`) outside (0, 1000].
    pub fn with_holdup(&self, m_t: f64) -> Result<Model, InclineError> {
        let m_t = crate::scene::check_holdup(m_t)?;
        let mut m = self.clone();
        m.scene.flow.m_t = Some(m_t);
        m.scene.flow.w_top = None;
        m.target = Target::Holdup(m_t);
        Ok(m)
    }

    /// The same model with a progress hook: every solve ([`Model::solve`],
    /// [`Model::solve_near`], and each single shot or residual) calls `hook` from its threads
    /// at most once per `interval` (the CLI uses 0.5 s) while it integrates, with the
    /// evaluations spent, the time elapsed and the depth reached (checked every
    /// [`METER_CHUNK`] right-hand-side evaluations). `Duration::ZERO` reports every chunk.
    #[must_use]
    pub fn with_progress(mut self, hook: Arc<dyn Progress>, interval: Duration) -> Model {
        self.progress = Some(ProgressHook { hook, interval });
        self
    }

    /// The scene this model was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The assembled bumpy boundary.
    pub fn boundary(&self) -> &BumpyBoundary {
        &self.boundary
    }

    /// The solver settings used.
    pub fn solver_record(&self) -> &SolverRecord {
        &self.record
    }

    /// The target (hold-up or free-surface temperature).
    pub fn target(&self) -> Target {
        self.target
    }

    /// Inclination φ in radians.
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// True for a horizontal bed (φ = 0, §4.4): S = 0 everywhere, u' = 0, uniform velocity.
    pub fn is_horizontal(&self) -> bool {
        self.tan_phi == 0.0
    }

    /// The closure.
    pub fn closure(&self) -> &JenkinsRichman {
        &self.closure
    }

    /// The restitution e between flow particles.
    pub fn restitution(&self) -> Restitution {
        self.e
    }

    /// sin φ, cos φ, tan φ.
    pub fn trig(&self) -> (f64, f64, f64) {
        (self.sin_phi, self.cos_phi, self.tan_phi)
    }

    /// Largest depth integrated for a free-surface temperature `w_top` and hold-up target
    /// `mass`: the scene's `solver.ode.max_depth`, else 100 times the depth an isothermal column
    /// at w_top needs, (w²/cos φ)·ln(1 + m cos φ/(ν_top w²)) + m/ν_m (a temperature rising
    /// downward lengthens the scale height; the factor 100 is a margin, the integrator's
    /// adaptive steps make it cheap).
    pub fn max_depth(&self, w_top: f64, mass: f64) -> f64 {
        if let Some(d) = self.scene.solver.ode.max_depth {
            return d;
        }
        let w2 = w_top * w_top;
        let c = self.cos_phi;
        let nu_top = self.record.nu_top;
        100.0 * ((w2 / c) * (1.0 + mass * c / (nu_top * w2)).ln() + mass / self.nu_m + 1.0)
    }

    /// ν from the logit state x = ln(ν/(ν_m − ν)), and ν_m − ν
    /// ([`kinetic::JenkinsRichman::from_logit`]).
    #[inline]
    pub(crate) fn nu_of(&self, x: f64) -> (f64, f64) {
        self.closure.from_logit(x)
    }

    /// The initial state at the free surface: ν = ν_top, w = w_top, H = 0, integrals 0.
    pub(crate) fn top_state(&self, w_top: f64) -> [f64; N_STATE] {
        let nu_top = self.record.nu_top;
        let mut y = [0.0; N_STATE];
        y[0] = (nu_top / (self.nu_m - nu_top)).ln();
        y[1] = w_top.ln();
        y
    }

    /// ν, w, H from a state vector.
    #[inline]
    pub(crate) fn fields(&self, y: &[f64; N_STATE]) -> (f64, f64, f64) {
        (self.nu_of(y[0]).0, y[1].exp(), y[2])
    }

    /// Integrates from the free surface at `w_top` down to hold-up `mass` (event m = mass,
    /// located on the dense output), to the packing guard, to the dilution stop or to the
    /// depth limit ([`Shot::stop`] says which).
    ///
    /// # Errors
    /// Closure and solver errors.
    /// One call is one run: its budget is `solver.budget`.
    pub fn shoot_to_mass(&self, w_top: f64, mass: f64) -> Result<Shot, InclineError> {
        let meter = Meter::new(self);
        meter.check(self.shoot_to_mass_metered(w_top, mass, &meter))
    }

    /// [`Self::shoot_to_mass`] charged to `meter`.
    pub(crate) fn shoot_to_mass_metered(
        &self,
        w_top: f64,
        mass: f64,
        meter: &Meter<'_>,
    ) -> Result<Shot, InclineError> {
        let col = Column {
            model: self,
            target_mass: mass,
            tally: Tally::new(meter),
        };
        let ode = self.record.ode;
        let (trajectory, stop) = self.shoot_system(&col, self.top_state(w_top), w_top, mass, &ode, true)?;
        Ok(Shot {
            w_top,
            trajectory,
            stop,
            nu_m: self.nu_m,
        })
    }

    /// Integrates `system` (the full column or its core) from the free surface toward
    /// hold-up `mass`; the event and the stop reasons of [`Self::shoot_to_mass`]. Without
    /// `store`, only the end point is kept.
    fn shoot_system<const K: usize, S: OdeSystem<K>>(
        &self,
        system: &S,
        y0: [f64; K],
        w_top: f64,
        mass: f64,
        ode: &OdeConfig,
        store: bool,
    ) -> Result<(Trajectory<K>, StopReason), InclineError>
    where
        InclineError: From<solve::SolveError<S::Error>>,
    {
        if !(w_top.is_finite() && w_top > 0.0) {
            return Err(InclineError::OutOfRange {
                key: "w_top",
                value: w_top,
                range: "(0, inf)",
            });
        }
        let nu_low = DILUTION_FACTOR * self.record.nu_top;
        let x_low = (nu_low / (self.nu_m - nu_low)).ln();
        let event = |_z: f64, y: &[f64; K]| (mass - y[3]).min(X_GUARD - y[0]).min(y[0] - x_low);
        let z_max = self.max_depth(w_top, mass);
        let trajectory = if store {
            integrate(system, 0.0, y0, z_max, ode, Some(&event))?
        } else {
            integrate_to_end(system, 0.0, y0, z_max, ode, Some(&event))?
        };
        let stop = match trajectory.event {
            Some((_, y)) => {
                let (a, b, c) = (mass - y[3], X_GUARD - y[0], y[0] - x_low);
                if a <= b && a <= c {
                    StopReason::Target
                } else if b <= c {
                    StopReason::Packing
                } else {
                    StopReason::Diluted
                }
            }
            None => StopReason::DepthLimit,
        };
        Ok((trajectory, stop))
    }

    /// The shooting residual r(w_top) of [`Self::residual_for_holdup`] alone, from the core
    /// of the column ODE (ν, w, H and the hold-up; module docs): the quadratures of the
    /// velocity and the checks do not feed back and are not error-controlled, so the core
    /// takes exactly the same steps and gives exactly the same residual at a fraction of the
    /// cost. This is what the scan and the root finder evaluate.
    ///
    /// # Errors
    /// As [`Self::residual_for_holdup`].
    pub fn holdup_residual(&self, w_top: f64, m_t: f64) -> Result<f64, InclineError> {
        let meter = Meter::new(self);
        meter.check(self.core_residual(w_top, m_t, &self.record.ode, &self.boundary, &meter))
    }

    /// The core residual as the scan of [`Model::solve`] evaluates it: at the scan's ODE
    /// tolerances (`SolverRecord::scan_ode`) and the scan's ξ-rule (the default rule where the
    /// preset's is the adaptive one of `accurate`: the sign of the residual needs few digits,
    /// and the adaptive rule made a scan shot 4× dearer).
    ///
    /// # Errors
    /// As [`Self::residual_for_holdup`].
    pub fn scan_residual(&self, w_top: f64, m_t: f64) -> Result<f64, InclineError> {
        let meter = Meter::new(self);
        meter.check(self.core_residual(w_top, m_t, &self.record.scan_ode, &self.scan_boundary, &meter))
    }

    /// The core residual at the given ODE settings and boundary, charged to `meter`.
    pub(crate) fn core_residual(
        &self,
        w_top: f64,
        m_t: f64,
        ode: &OdeConfig,
        boundary: &BumpyBoundary,
        meter: &Meter<'_>,
    ) -> Result<f64, InclineError> {
        let core = Core {
            model: self,
            target_mass: m_t,
            tally: Tally::new(meter),
        };
        let full = self.top_state(w_top);
        let y0 = [full[0], full[1], full[2], full[3]];
        let (traj, stop) = self.shoot_system(&core, y0, w_top, m_t, ode, false)?;
        let (_, y) = self.target_end(&traj, stop, m_t)?;
        let (nu, _) = self.nu_of(y[0]);
        Ok(self.base_conditions_on(boundary, nu, y[1].exp(), y[2])?.2)
    }

    /// The last point (depth, state) of a shot (the full column or its core: components 0 and
    /// 3 are the logit of ν and the hold-up) that stopped at the hold-up target m_t, else the
    /// error of how it stopped.
    fn target_end<const K: usize>(
        &self,
        traj: &Trajectory<K>,
        stop: StopReason,
        m_t: f64,
    ) -> Result<(f64, [f64; K]), InclineError> {
        let (z, y) = match (traj.xs.last(), traj.ys.last()) {
            (Some(z), Some(y)) => (*z, *y),
            _ => {
                return Err(InclineError::HoldupNotReached {
                    depth: 0.0,
                    mass: 0.0,
                    target: m_t,
                });
            }
        };
        self.check_stop(stop, z, y[0], y[3], m_t)?;
        Ok((z, y))
    }

    /// The error of a shot that did not stop at the hold-up target.
    fn check_stop(&self, stop: StopReason, z: f64, x: f64, mass: f64, m_t: f64) -> Result<(), InclineError> {
        match stop {
            StopReason::Target => Ok(()),
            StopReason::Packing => Err(InclineError::ReachedPacking {
                depth: z,
                nu: self.nu_of(x).0,
                nu_m: self.nu_m,
                mass,
                target: m_t,
            }),
            StopReason::Diluted | StopReason::DepthLimit => Err(InclineError::HoldupNotReached {
                depth: z,
                mass,
                target: m_t,
            }),
        }
    }

    /// Slip from (4.20), w' from (4.22) and the residual r = H − w'_(4.22)/w at a base with
    /// ν, w and H = w'/w.
    fn base_conditions(&self, nu: f64, w: f64, h: f64) -> Result<(f64, f64, f64), InclineError> {
        self.base_conditions_on(&self.boundary, nu, w, h)
    }

    /// [`Self::base_conditions`] with the given boundary (the scan's ξ-rule).
    fn base_conditions_on(
        &self,
        boundary: &BumpyBoundary,
        nu: f64,
        w: f64,
        h: f64,
    ) -> Result<(f64, f64, f64), InclineError> {
        let co = self.closure.eval(nu)?;
        let slip = boundary.slip_from_tangential_balance(&co, w, self.tan_phi)?;
        let w_prime_required = boundary.dw_dy_from_energy_balance(&co, w, slip, self.tan_phi)?;
        Ok((slip, w_prime_required, h - w_prime_required / w))
    }

    /// The base conditions at depth `z` of a state `y`: slip from (4.20), w' from (4.22) and
    /// the residual r = H − w'_(4.22)/w.
    ///
    /// # Errors
    /// Closure and boundary errors (e.g. an unrepresentable slip).
    pub fn base_state(&self, z: f64, y: &[f64; N_STATE]) -> Result<BaseState, InclineError> {
        let (nu, w, h) = self.fields(y);
        let (slip, w_prime_required, residual) = self.base_conditions(nu, w, h)?;
        Ok(BaseState {
            depth: z,
            nu,
            w,
            h,
            slip,
            w_prime_required,
            residual,
            y: *y,
        })
    }

    /// The shooting residual r(w_top) for a prescribed hold-up m_t (§4.3): integrate to
    /// m = m_t and evaluate r = H − w'_(4.22)/w there.
    ///
    /// # Errors
    /// [`InclineError::ReachedPacking`] if the column reaches the packing guard before m_t;
    /// integration, closure and boundary errors.
    pub fn residual_for_holdup(&self, w_top: f64, m_t: f64) -> Result<(Shot, BaseState), InclineError> {
        let meter = Meter::new(self);
        meter.check(self.residual_for_holdup_metered(w_top, m_t, &meter))
    }

    /// [`Self::residual_for_holdup`] charged to `meter`.
    pub(crate) fn residual_for_holdup_metered(
        &self,
        w_top: f64,
        m_t: f64,
        meter: &Meter<'_>,
    ) -> Result<(Shot, BaseState), InclineError> {
        let shot = self.shoot_to_mass_metered(w_top, m_t, meter)?;
        let (z, y) = self.target_end(&shot.trajectory, shot.stop, m_t)?;
        let base = self.base_state(z, &y)?;
        Ok((shot, base))
    }

    /// The flow state at the base for `boundary::bumpy::BumpyBoundary::rates`: ν, T = w², slip
    /// (v, 0, 0) and ∂u₁/∂x₂ = u' of (4.13).
    pub(crate) fn base_flow(&self, base: &BaseState) -> Result<(FlowState, Coefficients), InclineError> {
        let co = self.closure.eval(base.nu)?;
        let du = if self.is_horizontal() {
            0.0
        } else {
            co.du_dy(base.w, self.tan_phi)?
        };
        let mut g = [[0.0; 3]; 3];
        g[0][1] = du;
        Ok((
            FlowState {
                nu: base.nu,
                temperature: base.w * base.w,
                slip: [base.slip, 0.0, 0.0],
                grad_u: if du != 0.0 { Some(g) } else { None },
            },
            co,
        ))
    }
}

/// The core of the column ODE: components 0–3 of the module docs (x, ln w, H, m), the only
/// ones the shooting residual depends on.
pub(crate) struct Core<'a> {
    pub model: &'a Model,
    pub target_mass: f64,
    pub tally: Tally<'a>,
}

/// The closure at the state's ν (from its logit), with ν, ν_m − ν and w. Inlined into each
/// right-hand side so that the coefficients it does not use are never computed.
#[inline(always)]
fn column_state(
    m: &Model,
    target_mass: f64,
    z: f64,
    y: &[f64],
) -> Result<(Coefficients, f64, f64, f64), InclineError> {
    // From the logit directly: no `powf` (the closure's most expensive step). It fails only at
    // a NaN or an x where ν rounds to ν_m.
    let co = m
        .closure
        .eval_logit(y[0])
        .ok()
        .filter(|c| c.t() > PACKING_GUARD * 1e-3);
    let Some(co) = co else {
        // A trial step far past the guard event; the integrator cannot continue here.
        return Err(InclineError::ReachedPacking {
            depth: z,
            nu: m.nu_of(y[0]).0,
            nu_m: m.nu_m,
            mass: y[3],
            target: target_mass,
        });
    };
    Ok((co, co.nu(), m.nu_m * co.t(), y[1].exp()))
}

/// The core derivatives (d/dz = −d/dY) from ν' and H': logit ν, ln w, H, m.
#[inline]
fn core_derivatives(m: &Model, (nu, gap, h): (f64, f64, f64), dnu_dy: f64, dh_dy: f64) -> [f64; 4] {
    // dx/dν = 1/ν + 1/(ν_m − ν) = ν_m/(ν(ν_m − ν)).
    let dx = -dnu_dy * (m.nu_m / (nu * gap));
    [dx, -h, -dh_dy, nu]
}

/// The absolute-tolerance scales of the core components (logit ν, ln w, H, m): the hold-up
/// integral m runs from 0 to the target, so its absolute tolerance scales with
/// min(1, target) (at m_t = 1e-3 an unscaled atol = rtol let the default preset's w_top err by
/// 6.7e-7, issue 9); the logit of ν and ln w are controlled absolutely (an absolute error in
/// them is a relative one in ν, w), as is H.
#[inline]
fn core_atol_scales(target_mass: f64) -> [f64; 4] {
    let m = if target_mass.is_finite() && target_mass > 0.0 {
        target_mass.min(1.0)
    } else {
        1.0
    };
    [1.0, 1.0, 1.0, m]
}

impl OdeSystem<4> for Core<'_> {
    type Error = InclineError;

    fn atol_scales(&self) -> [f64; 4] {
        core_atol_scales(self.target_mass)
    }

    /// ν' and H' only ([`Coefficients::core_slopes`]): the same kernels, hence the same bits,
    /// as the full column's.
    fn rhs(&self, z: f64, y: &[f64; 4]) -> Result<[f64; 4], InclineError> {
        self.tally.tick(z)?;
        let m = self.model;
        let (co, nu, gap, w) = column_state(m, self.target_mass, z, y)?;
        let s = co.core_slopes(w, y[2], m.cos_phi, m.e, m.tan_phi)?;
        Ok(core_derivatives(m, (nu, gap, y[2]), s.dnu_dy, s.dh_dy))
    }
}

impl OdeSystem<N_STATE> for Column<'_> {
    type Error = InclineError;

    /// Components 4–9 are quadratures (nothing depends on them): the steps are those of the
    /// core, so [`Model::holdup_residual`] equals the residual of a full shot exactly.
    fn error_weights(&self) -> [f64; N_STATE] {
        [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    /// The core's scales ([`core_atol_scales`]), so that both take the same steps; the
    /// quadratures (weight 0) take 1.
    fn atol_scales(&self) -> [f64; N_STATE] {
        let c = core_atol_scales(self.target_mass);
        [c[0], c[1], c[2], c[3], 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    }

    fn rhs(&self, z: f64, y: &[f64; N_STATE]) -> Result<[f64; N_STATE], InclineError> {
        self.tally.tick(z)?;
        let m = self.model;
        let (co, nu, gap, w) = column_state(m, self.target_mass, z, y)?;
        let slopes = co.column_slopes(w, y[2], m.cos_phi, m.e, m.tan_phi)?;
        let d = core_derivatives(m, (nu, gap, y[2]), slopes.dnu_dy, slopes.dh_dy);
        let (du, s_du) = if m.tan_phi == 0.0 {
            // Horizontal bed, §4.4: S = 0, u' = 0; no velocity ODE.
            (0.0, 0.0)
        } else {
            (slopes.du_dy, m.tan_phi * slopes.pressure * slopes.du_dy)
        };
        Ok([
            d[0],
            d[1],
            d[2],
            d[3],
            du,
            nu * y[4],
            slopes.dissipation,
            s_du,
            w,
            nu * w,
        ])
    }
}
