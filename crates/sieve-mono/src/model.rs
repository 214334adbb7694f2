//! The quasi-steady column of §6.3 and its boundary conditions at the sieve.
//!
//! # The column
//! The zeroth-order state on a horizontal sieve solves (6.24)–(6.27), rewritten as (6.28)–(6.30)
//! (the sign of the dissipation term of (6.29) corrected, `docs/errata.md`): with H₀ = w₀'/w₀
//! (so that 𝒯₀' = 2𝒯₀H₀, (6.28)), ν₀' from (6.30) and H₀' from (6.29). It is integrated from
//! the free surface (ν = `flow.nu_top`, H = 0 so that Q = 0, (6.31)) down in the depth
//! z = β − Y until it holds the hold-up m_t (6.23), in the coordinate s = ln P: by
//! hydrostatics (6.24) P = P_top + m, with m the hold-up above, so dz/ds = P/ν and the column
//! ends at s = ln(P_top + m_t). Why: a deep bed's free surface is a dilute layer whose
//! thickness is its temperature (m_t = 20: 𝒯 ≈ 2e-9), above a cold, nearly packed layer in
//! which the state is a power law in z over many decades. In z both need a fixed number of
//! steps per decade; in ln P the dilute layer's ν is exponential in z but linear in s, and
//! the packed layer's power laws are linear in s too (m_t = 20 at rtol 1e-9: 303 steps in z,
//! 218 in ln P; at m_t = 4, where the bed is shallow and warm, 96 and 108). The state is
//!
//! | component | variable | why |
//! |---|---|---|
//! | x | ln(ν/(ν_m − ν)) | resolves both the dilute top and the nearly packed, very cold layer of deep beds: an absolute error in x is a relative one in ν and in ν_m − ν |
//! | ln w | ln √𝒯 | w falls many decades to the free surface of a deep bed |
//! | H | w'/w | finite throughout (0 at the free surface) |
//! | z | ∫(P/ν) ds | the depth (β at the end) |
//! | g | ∫Γ dz | the energy dissipated above (a quadrature: the global energy balance) |
//!
//! # The sieve
//! At the bottom of the column (the mesh plane Y = 0: the reading this crate implements of
//! "at the sieve", with the particle centres' hold-up counted from there), the momentum
//! balance (6.32) corrected, P₀ = M^C(λ₀) − M̃^T, determines the shielding factor λ₀ (M^C is
//! linear in λ); the energy balance (6.33) corrected, Q₀ = 𝓕₀ − 𝓓₀ − Ẽ₀^T + (3/2)ṁ₁w₀², is
//! the shooting residual in w_top, with Q₀ = −k₀ 𝒯₀' = −2k₀𝒯₀H₀ from the column (6.5), (6.6).
//! The rates are `boundary::sieve::monosized`'s (the verified Chapter 5 rates at σ = 1).

use boundary::Vibration;
use boundary::sieve::DEFAULT_RULE;
use boundary::sieve::monosized::{Monosized, MonosizedRates};
use kinetic::{Coefficients, JenkinsRichman, Restitution};
use solve::ode::{Method, OdeConfig, OdeSystem, Trajectory, integrate, integrate_to_end};
use solve::root::{RootConfig, ScanConfig};
use solve::shooting::{Ladder, ShootingConfig};

use crate::SieveError;
use crate::scene::Scene;

/// Number of state components of the column.
pub const N_STATE: usize = 5;

/// ν is kept below ν_m(1 − PACKING_GUARD): the logit at the guard.
const PACKING_GUARD: f64 = 1e-100;
/// ln((1 − g)/g) at [`PACKING_GUARD`].
const X_GUARD: f64 = 230.258_509_299_404_57;
/// The column stops as diluted where ν falls below this fraction of ν_top.
const DILUTION_FACTOR: f64 = 1e-3;
/// The predictor round of the refinement runs at this many full rtol (`solve::shooting`'s
/// default is the geometric mean of the scan and full rtols, 3.2e-7 at the default preset):
/// at 3e-8 it puts the root within the acceptance tolerance of the first round of full shots,
/// which then needs no second round (at m_t = 4: 4 full shots → 2), and a DOP853 shot at 3e-8
/// costs only ~1.35 times one at 3.2e-7 (docs/performance.md).
const PREDICTOR_REL_TOL: f64 = 30.0;
/// The scan's relative tolerance (the sign of the residual needs few digits).
const SCAN_RTOL: f64 = 1e-4;
/// The step of ∂r/∂m_t along a shot ([`Model::residual_holdup_slope`]), relative to m_t: its
/// truncation error is ~1e-6 relative, and the dense output's error is smooth in s.
const HOLDUP_DIFFERENCE: f64 = 1e-3;

/// Solver settings actually used (recorded in every result).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverRecord {
    /// The preset.
    pub preset: crate::scene::PresetName,
    /// The ODE settings of the refined shots.
    pub ode: OdeConfig,
    /// The ODE settings of the scan shots.
    pub scan_ode: OdeConfig,
    /// The w_top range searched.
    pub w_range: (f64, f64),
    /// The bracket scan (log-spaced in w_top).
    pub scan: ScanConfig,
    /// The root finder of the refinement.
    pub root: RootConfig,
    /// Largest relative residual of the global energy balance and of hydrostatics.
    pub check_tolerance: f64,
}

/// A scene assembled: closure, restitution, sieve rates and solver settings.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) scene: Scene,
    pub(crate) closure: JenkinsRichman,
    pub(crate) nu_m: f64,
    pub(crate) e: Restitution,
    pub(crate) sieve: Monosized,
    /// (Δ_t, Δ_τ).
    pub(crate) spacings: (f64, f64),
    pub(crate) record: SolverRecord,
    pub(crate) shooting: ShootingConfig,
    pub(crate) conditions_at: ConditionsAt,
    pub(crate) flux: std::sync::Arc<dyn crate::flux::FluxLaw>,
    /// Called with the hold-up of every quasi-steady solve of a history (progress).
    pub(crate) progress: Option<ProgressHook>,
}

/// A history's progress report ([`Model::with_progress`]).
#[derive(Clone)]
pub(crate) struct ProgressHook(pub(crate) std::sync::Arc<dyn Fn(f64) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// Where the sieve's conditions are evaluated (the text is ambiguous: "at the sieve", and
/// "x + σN/2" in the derivation of Chapter 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ConditionsAt {
    /// At the mesh plane Y = 0: the column holding m_t ends there (the default, the reading
    /// this crate implements).
    #[default]
    Mesh,
    /// At the centres of the particles touching the mesh, Y = ½: the column ends there, and
    /// the layer 0 ≤ Y < ½ below the centres holds ½ν₀ of the hold-up (ν extended at its value
    /// at the centres), so the column above holds m_t − ½ν₀.
    Centres,
}

impl ConditionsAt {
    /// The height of the evaluation plane above the mesh.
    #[must_use]
    pub fn height(self) -> f64 {
        match self {
            ConditionsAt::Mesh => 0.0,
            ConditionsAt::Centres => 0.5,
        }
    }
}

/// How a shot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The column holds m_t (the event m = m_t).
    Target,
    /// ν reached the packing guard.
    Packing,
    /// ν fell below the dilution stop.
    Diluted,
    /// The depth limit was reached.
    DepthLimit,
}

/// The state at the bottom of a column that holds m_t, and the sieve's balances there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseState {
    /// The height of the free surface above the mesh, β (the column's depth, plus ½ when the
    /// conditions are evaluated at the particle centres).
    pub depth: f64,
    /// The hold-up below the evaluation plane (0 at the mesh; ½ν₀ at the centres): the column
    /// holds m_t minus this.
    pub layer: f64,
    /// ν₀ at the mesh.
    pub nu: f64,
    /// w₀ at the mesh.
    pub w: f64,
    /// H₀ = w₀'/w₀ at the mesh.
    pub big_h: f64,
    /// P₀ = ν₀(1 + 4G₀)𝒯₀ at the mesh, eq. (6.26); hydrostatics: = m_t.
    pub pressure: f64,
    /// Q₀ = −2k₀𝒯₀H₀ at the mesh from the column, eqs. (6.5), (6.6), (6.28).
    pub energy_flux: f64,
    /// The energy dissipated in the column, ∫Γ₀ dY (full shots only: 0 in a residual-only
    /// shot); the global energy balance: = Q₀.
    pub dissipated: f64,
    /// λ₀ from the momentum balance (6.32) corrected.
    pub lambda: f64,
    /// The sieve's rates at (ν₀, w₀, λ₀), u = 0 (ṁ₁ of (6.34) is `rates.mass_flux`).
    pub rates: MonosizedRates,
    /// The energy residual (Q₀ from the column − Q₀ from (6.33)), relative to the gross
    /// energy throughput |Q₀| + 𝓕 + 𝓓 + |Ẽ^T| + (3/2)ṁ₁w₀².
    pub residual: f64,
}

/// One shot: the trajectory from the free surface and how it ended.
#[derive(Debug, Clone)]
pub struct Shot {
    /// The trajectory in s = ln P with the state [x, ln w, H, z, ∫Γ] (module docs);
    /// [`Shot::state_at_depth`] reads it in the depth z.
    pub trajectory: Trajectory<N_STATE>,
    /// P at the free surface, P_top = ν_top(1 + 4G)𝒯 at w_top (the hold-up above s is
    /// e^s − P_top).
    pub surface_pressure: f64,
    /// How it ended.
    pub stop: StopReason,
    /// The free-surface temperature it started from.
    pub w_top: f64,
}

/// The state in the depth layout [x, ln w, H, m, ∫Γ] (m the hold-up above) of the
/// trajectory point (s, y).
fn depth_layout(p_top: f64, s: f64, y: &[f64; N_STATE]) -> [f64; N_STATE] {
    [y[0], y[1], y[2], s.exp() - p_top, y[4]]
}

impl Shot {
    /// The depth at which the shot ended (0 for an empty trajectory).
    #[must_use]
    pub fn end_depth(&self) -> f64 {
        self.trajectory.ys.last().map_or(0.0, |y| y[3])
    }

    /// The end state in the depth layout [x, ln w, H, m, ∫Γ] (m the hold-up above).
    #[must_use]
    pub fn end_state(&self) -> Option<[f64; N_STATE]> {
        let (&s, y) = (self.trajectory.xs.last()?, self.trajectory.ys.last()?);
        Some(depth_layout(self.surface_pressure, s, y))
    }

    /// The state at depth z ∈ [0, end depth] in the depth layout [x, ln w, H, m, ∫Γ] (m the
    /// hold-up above): the point of the dense output whose z is z
    /// ([`Trajectory::where_component`], z increasing along the shot). `None` outside the
    /// integrated range or from a shot that kept no trajectory.
    #[must_use]
    pub fn state_at_depth(&self, z: f64) -> Option<[f64; N_STATE]> {
        let (s, y) = self.trajectory.where_component(3, z)?;
        Some(depth_layout(self.surface_pressure, s, &y))
    }
}

/// The column ODE in s = ln P (dz/ds = P/ν; d/dz = −d/dY).
struct Column<'a> {
    model: &'a Model,
    /// P_top: the hold-up above s is e^s − P_top.
    p_top: f64,
    target: f64,
    /// Integrate the dissipation ∫Γ dz (the full shot's energy balance); residual-only shots
    /// skip it (a quadrature: the other components' steps are the same either way).
    dissipation: bool,
}

impl OdeSystem<N_STATE> for Column<'_> {
    type Error = SieveError;

    /// The dissipation integral is a quadrature (weight 0): the steps are the core's.
    fn error_weights(&self) -> [f64; N_STATE] {
        [1.0, 1.0, 1.0, 1.0, 0.0]
    }

    /// The depth of a small hold-up is small: its absolute tolerance scales with min(1, m_t)
    /// (as Chapter 4's hold-up integral, issue 9); the others are controlled absolutely.
    fn atol_scales(&self) -> [f64; N_STATE] {
        [1.0, 1.0, 1.0, self.target.min(1.0), 1.0]
    }

    /// The step the column needs shrinks steadily into its packed layer (solve's predictive
    /// controller: ~30 % fewer rejected trials, 15–25 % fewer right-hand sides per shot).
    fn predictive_steps(&self) -> bool {
        true
    }

    /// A trial stage whose closure inputs are out of range (w underflowed to 0, a slope
    /// overflowed) is one step too long: the loose scan tolerance tries long steps, and the
    /// solution on shorter ones stays in range. Packing stays final (it is a stop, tested by
    /// the event before the guard).
    fn stage_error_rejects_step(&self, e: &SieveError) -> bool {
        matches!(e, SieveError::Kinetic(_))
    }

    fn rhs(&self, s: f64, y: &[f64; N_STATE]) -> Result<[f64; N_STATE], SieveError> {
        let m = self.model;
        let p = s.exp();
        let co = m.coefficients(y[3], p - self.p_top, y[0], self.target)?;
        let (nu, gap) = (co.nu(), m.nu_m * co.t());
        let w = y[1].exp();
        // (6.29) corrected and (6.30) are (4.9) and (4.12) at φ = 0, S/P = 0 (χ² = 3(1−e)/𝓜):
        // the fused kernels of `kinetic` (the same values as `dh0_dy_sieve`, `dnu0_dy_sieve`,
        // tested there), the inputs validated once.
        let slopes = co.core_slopes(w, y[2], 1.0, m.e, 0.0)?;
        let (dnu, dh) = (slopes.dnu_dy, slopes.dh_dy);
        let gamma = if self.dissipation {
            co.dissipation(w, m.e)?
        } else {
            0.0
        };
        // dx/dν = ν_m/(ν(ν_m − ν)); d/dz = −d/dY; dz/ds = P/ν (hydrostatics, dP/dz = ν).
        let dz_ds = p / nu;
        let dz = [-dnu * (m.nu_m / (nu * gap)), -y[2], -dh, 1.0, gamma];
        Ok(dz.map(|d| d * dz_ds))
    }
}

impl Model {
    /// Validates the scene and assembles the model.
    ///
    /// # Errors
    /// The scene's errors ([`Scene::validate`], the vibration's [`SieveError::Vibration`]),
    /// the closure's and the sieve rates'.
    pub fn new(scene: &Scene) -> Result<Self, SieveError> {
        scene.validate()?;
        let closure = JenkinsRichman::new(scene.material.nu_m)?;
        let e = Restitution::new(scene.material.e)?;
        let vibration: Vibration = scene.vibration.to_vibration()?;
        let spacings = scene.mesh.spacings()?;
        let sieve = Monosized::new(
            1.0 / spacings.0,
            1.0 / spacings.1,
            scene.material.e_w,
            vibration,
            DEFAULT_RULE,
        )?;
        let s = &scene.solver;
        let preset = s.preset;
        let rtol = s.rtol.unwrap_or(preset.rtol());
        let dp = |rtol: f64| OdeConfig {
            method: Method::DormandPrince {
                rtol,
                atol: rtol,
                initial_step: None,
                max_steps: 100_000,
            },
        };
        // The full shots (and the ladder's intermediate ones) by DOP853, the scan's by DOPRI5:
        // at rtol 1e-9 the higher order takes about 30 % fewer right-hand sides on this column,
        // at the scan's 1e-4 about 20 % more (docs/performance.md).
        let ode = OdeConfig {
            method: Method::Dop853 {
                rtol,
                atol: rtol,
                initial_step: None,
                max_steps: 100_000,
            },
        };
        let scan_rtol = SCAN_RTOL.max(rtol);
        let scan_ode = dp(scan_rtol);
        let mut scan = ScanConfig::preset(preset.solve());
        scan.log = true;
        if let Some(n) = s.scan_points {
            scan.points = n;
            scan.stride = scan.stride.min(n - 1).max(1);
        }
        let root = RootConfig::preset(preset.solve());
        let ladder = (scan_rtol > rtol).then_some(Ladder { scan_rtol, rtol });
        let w_range = (s.w_top_min, s.w_top_max);
        let shooting = ShootingConfig {
            predictor_rel_tol: Some(PREDICTOR_REL_TOL),
            ..ShootingConfig::new(w_range, scan, root, ladder)
        };
        shooting.validate()?;
        Ok(Model {
            scene: scene.clone(),
            closure,
            nu_m: scene.material.nu_m,
            e,
            sieve,
            spacings,
            record: SolverRecord {
                preset,
                ode,
                scan_ode,
                w_range,
                scan,
                root,
                check_tolerance: s.check_tolerance,
            },
            shooting,
            conditions_at: ConditionsAt::Mesh,
            flux: std::sync::Arc::new(crate::flux::Effusion),
            progress: None,
        })
    }

    /// The same model reporting the progress of a history: `report` is called with the hold-up
    /// of every quasi-steady solve of [`Model::drain`] / [`Model::drain_optimal`] (the trial
    /// stages of the march included, so not monotone; a progress bar takes the lowest so far).
    #[must_use]
    pub fn with_progress(&self, report: std::sync::Arc<dyn Fn(f64) + Send + Sync>) -> Model {
        Model {
            progress: Some(ProgressHook(report)),
            ..self.clone()
        }
    }

    /// The same model with the mass-flux law `law` ([`crate::flux`]).
    #[must_use]
    pub fn with_flux_law(&self, law: std::sync::Arc<dyn crate::flux::FluxLaw>) -> Model {
        Model {
            flux: law,
            ..self.clone()
        }
    }

    /// The name of the mass-flux law.
    #[must_use]
    pub fn flux_law(&self) -> &'static str {
        self.flux.name()
    }

    /// The same model with the sieve's conditions evaluated at `at` ([`ConditionsAt`]).
    #[must_use]
    pub fn with_conditions_at(&self, at: ConditionsAt) -> Model {
        Model {
            conditions_at: at,
            ..self.clone()
        }
    }

    /// This model's conditions and flux law on `other` (a model rebuilt from an edited scene).
    pub(crate) fn carry_to(&self, other: Model) -> Model {
        Model {
            conditions_at: self.conditions_at,
            flux: self.flux.clone(),
            progress: self.progress.clone(),
            ..other
        }
    }

    /// Where the sieve's conditions are evaluated.
    #[must_use]
    pub fn conditions_at(&self) -> ConditionsAt {
        self.conditions_at
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The solver settings used.
    #[must_use]
    pub fn solver_record(&self) -> &SolverRecord {
        &self.record
    }

    /// The mesh spacings (Δ_t, Δ_τ).
    #[must_use]
    pub fn spacings(&self) -> (f64, f64) {
        self.spacings
    }

    /// The same model at hold-up `m_t` (a cheap update: nothing else changes).
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] (`flow.m_t`).
    pub fn with_holdup(&self, m_t: f64) -> Result<Model, SieveError> {
        let mut m = self.clone();
        m.scene.flow.m_t = m_t;
        m.scene.validate()?;
        Ok(m)
    }

    /// The closure at the logit x, guarded against packing (at depth z, hold-up above m).
    fn coefficients(&self, z: f64, mass: f64, x: f64, target: f64) -> Result<Coefficients, SieveError> {
        self.closure
            .eval_logit(x)
            .ok()
            .filter(|c| c.t() > PACKING_GUARD * 1e-3)
            .ok_or(SieveError::ReachedPacking {
                w_top: f64::NAN,
                depth: z,
                mass,
                target,
            })
    }

    /// The largest depth integrated from `w_top`: 100 times the depth an isothermal column at
    /// w_top needs to hold m_t, w²·ln(1 + m_t/(ν_top w²)) + m_t/ν_m (+1), as in Chapter 4.
    #[must_use]
    pub fn max_depth(&self, w_top: f64) -> f64 {
        let w2 = w_top * w_top;
        let m = self.scene.flow.m_t;
        let nu_top = self.scene.flow.nu_top;
        100.0 * (w2 * (1.0 + m / (nu_top * w2)).ln() + m / self.nu_m + 1.0)
    }

    /// Integrates from the free surface at `w_top` down to the hold-up m_t (s = ln(P_top +
    /// m_t), less the contact layer at the centres), to the packing guard, to the dilution
    /// stop or to the depth limit; `store` keeps the dense trajectory (profiles), else only the
    /// end point.
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] (`w_top`), closure and solver errors.
    pub fn shoot(&self, w_top: f64, ode: &OdeConfig, store: bool) -> Result<Shot, SieveError> {
        if !(w_top.is_finite() && w_top > 0.0) {
            return Err(SieveError::OutOfRange {
                key: "w_top",
                value: w_top,
                range: "(0, inf)",
            });
        }
        let target = self.scene.flow.m_t;
        let nu_top = self.scene.flow.nu_top;
        let x_top = (nu_top / (self.nu_m - nu_top)).ln();
        let nu_low = DILUTION_FACTOR * nu_top;
        let x_low = (nu_low / (self.nu_m - nu_low)).ln();
        let p_top = self.closure.eval(nu_top)?.pressure(w_top)?;
        if !(p_top.is_finite() && p_top > 0.0) {
            return Err(SieveError::OutOfRange {
                key: "w_top",
                value: w_top,
                range: "a free-surface pressure that is finite and > 0",
            });
        }
        let (s_top, s_end) = (p_top.ln(), (p_top + target).ln());
        let y0 = [x_top, w_top.ln(), 0.0, 0.0, 0.0];
        let system = Column {
            model: self,
            p_top,
            target,
            dissipation: store,
        };
        // The hold-up the column itself must hold: m_t, less the contact layer below the
        // centres when the conditions are evaluated there (½ν at the column's end).
        let nu_m = self.nu_m;
        let centres = self.conditions_at == ConditionsAt::Centres;
        let short = move |s: f64, x: f64| {
            if centres {
                target - (s.exp() - p_top) - 0.5 * nu_m / (1.0 + (-x).exp())
            } else {
                f64::INFINITY
            }
        };
        let z_max = self.max_depth(w_top);
        let event = |s: f64, y: &[f64; N_STATE]| {
            short(s, y[0])
                .min(X_GUARD - y[0])
                .min(y[0] - x_low)
                .min(z_max - y[3])
        };
        let run = if store { integrate } else { integrate_to_end };
        let trajectory =
            run(&system, s_top, y0, s_end, ode, Some(&event)).map_err(|e| match SieveError::from(e) {
                SieveError::ReachedPacking {
                    depth, mass, target, ..
                } => SieveError::ReachedPacking {
                    w_top,
                    depth,
                    mass,
                    target,
                },
                other => other,
            })?;
        let stop = match trajectory.event {
            Some((s, y)) => {
                let g = [short(s, y[0]), X_GUARD - y[0], y[0] - x_low, z_max - y[3]];
                let k = (0..4).min_by(|&a, &b| g[a].total_cmp(&g[b])).unwrap_or(0);
                [
                    StopReason::Target,
                    StopReason::Packing,
                    StopReason::Diluted,
                    StopReason::DepthLimit,
                ][k]
            }
            None => StopReason::Target,
        };
        Ok(Shot {
            trajectory,
            surface_pressure: p_top,
            stop,
            w_top,
        })
    }

    /// The base state of a shot that holds m_t, with λ₀ from (6.32) and the energy residual
    /// of (6.33) (module docs).
    ///
    /// # Errors
    /// [`SieveError::ReachedPacking`] / [`SieveError::HoldupNotReached`] for a shot that
    /// stopped before m_t; [`SieveError::NegativeShielding`]; closure and rate errors.
    pub fn base(&self, shot: &Shot) -> Result<BaseState, SieveError> {
        let target = self.scene.flow.m_t;
        let Some(y) = shot.end_state() else {
            return Err(SieveError::HoldupNotReached {
                w_top: shot.w_top,
                depth: 0.0,
                mass: 0.0,
                target,
            });
        };
        let z = shot.end_depth();
        match shot.stop {
            StopReason::Target => {}
            StopReason::Packing => {
                return Err(SieveError::ReachedPacking {
                    w_top: shot.w_top,
                    depth: z,
                    mass: y[3],
                    target,
                });
            }
            StopReason::Diluted | StopReason::DepthLimit => {
                return Err(SieveError::HoldupNotReached {
                    w_top: shot.w_top,
                    depth: z,
                    mass: y[3],
                    target,
                });
            }
        }
        self.base_from(z, &y, target)
    }

    /// The base state of a column whose end (evaluation plane) is at depth z with state `y`
    /// in the depth layout [x, ln w, H, m, ∫Γ], for hold-up `target`: λ₀ from (6.32) and the
    /// energy residual of (6.33).
    fn base_from(&self, z: f64, y: &[f64; N_STATE], target: f64) -> Result<BaseState, SieveError> {
        let co = self.coefficients(z, y[3], y[0], target)?;
        let nu = co.nu();
        let w = y[1].exp();
        let t = w * w;
        let big_h = y[2];
        let pressure = co.pressure(w)?;
        let energy_flux = -2.0 * co.conductivity(t)? * t * big_h;
        // (6.32) corrected: P₀ = λ₀ M^C(λ = 1) − M̃^T (M̃^T < 0: carried out through the holes).
        let unit = self.sieve.rates(nu, w, 0.0, 0.0, 1.0)?;
        let lambda = (pressure + unit.momentum_transport) / unit.momentum_collisional;
        if !(lambda.is_finite() && lambda >= 0.0) {
            return Err(SieveError::NegativeShielding {
                lambda,
                pressure,
                transport: unit.momentum_transport,
            });
        }
        let rates = self.sieve.rates(nu, w, 0.0, 0.0, lambda)?;
        let gross = energy_flux.abs()
            + rates.energy_supply.abs()
            + rates.dissipation.abs()
            + rates.energy_transport.abs()
            + (1.5 * rates.mass_flux * t).abs();
        let residual = if gross > 0.0 {
            (energy_flux - rates.energy_flux) / gross
        } else {
            0.0
        };
        Ok(BaseState {
            depth: z + self.conditions_at.height(),
            layer: match self.conditions_at {
                ConditionsAt::Mesh => 0.0,
                ConditionsAt::Centres => 0.5 * nu,
            },
            nu,
            w,
            big_h,
            pressure,
            energy_flux,
            dissipated: y[4],
            lambda,
            rates,
            residual,
        })
    }

    /// The shooting residual at `w_top` with `ode` (no trajectory kept).
    ///
    /// # Errors
    /// As [`Self::shoot`] and [`Self::base`].
    pub fn residual(&self, w_top: f64, ode: &OdeConfig) -> Result<f64, SieveError> {
        let shot = self.shoot(w_top, ode, false)?;
        Ok(self.base(&shot)?.residual)
    }

    /// ∂r/∂m_t at fixed w_top: the energy residual of `shot`'s column cut at the hold-ups
    /// m_t − h and m_t − 2h (its dense output; the column above a hold-up does not depend on
    /// the hold-up below it), by the one-sided second-order difference with h = 1e-3·m_t.
    /// `None` for the conditions at the centres (their end is an event, not a fixed s), a shot
    /// that did not end at m_t, or a residual that could not be evaluated.
    pub(crate) fn residual_holdup_slope(&self, shot: &Shot, r0: f64) -> Option<f64> {
        if self.conditions_at != ConditionsAt::Mesh || shot.stop != StopReason::Target {
            return None;
        }
        let m_t = self.scene.flow.m_t;
        let h = HOLDUP_DIFFERENCE * m_t;
        let r = |m: f64| -> Option<f64> {
            let s = (shot.surface_pressure + m).ln();
            let raw = shot.trajectory.at(s)?;
            let y = depth_layout(shot.surface_pressure, s, &raw);
            self.base_from(raw[3], &y, m).ok().map(|b| b.residual)
        };
        let slope = (3.0 * r0 - 4.0 * r(m_t - h)? + r(m_t - 2.0 * h)?) / (2.0 * h);
        slope.is_finite().then_some(slope)
    }
}
