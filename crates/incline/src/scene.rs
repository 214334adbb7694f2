//! Scenes: everything that defines one steady, fully developed flow problem of Chapter 4.
//!
//! A scene is plain data (serde, unknown keys refused); [`Scene::validate`] checks every value
//! and names the offending key and its allowed range, and [`crate::Model::new`] assembles the
//! validated closure, bumpy boundary and solver settings. No file format is chosen here: the
//! CLI reads and writes scenes.
//!
//! Layout: `[material]`, `[base]`, `[vibration.statistical]` or `[vibration.harmonic]`
//! ([`VibrationSpec`], from `boundary::spec`), `[flow]`, `[solver]` with the groups
//! `[solver.ode]`, `[solver.root]`, `[solver.scan]`, `[solver.checks]` ([`SolverSettings`]),
//! and `[profile]`. Each group validates itself and names its keys.

use boundary::vibration::Vibration;
use geometry::{BumpyWall, GeometryError};
use serde::{Deserialize, Serialize};
use solve::ode::{Method, OdeConfig};
use solve::root::RootConfig;
use solve::shooting::ScanStage;

/// The vibration spec lives in `boundary` (every application keeps it at the scene key
/// `vibration`); re-exported so that `incline::scene::StatisticalVibration` keeps working.
pub use boundary::spec::{AxisMotion, HarmonicVibration, StatisticalVibration, VibrationSpec};

use crate::InclineError;

/// Default free-surface solid fraction ν_top = 10⁻⁶ (§4.3: "we set ν at the free surface equal
/// to 10⁻⁶").
pub const DEFAULT_NU_TOP: f64 = 1e-6;
/// Default mass fraction that defines the depth β (§4.3: "the depth below which 99 % of the
/// mass hold-up is contained").
pub const DEFAULT_MASS_FRACTION: f64 = 0.99;
/// Largest accepted inclination (degrees): the steady ranges of Chapter 4 lie below 16°, and
/// cos φ enters (4.12) as the gravity that compresses the bed.
pub const MAX_PHI_DEG: f64 = 45.0;

/// One steady-flow problem: material, bumpy base, vibration, inclination and hold-up, solver
/// settings and the output grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Restitution coefficients and packing limit.
    pub material: Material,
    /// The bumpy base.
    pub base: Base,
    /// The base's vibration (default: none, α = 0).
    #[serde(default)]
    pub vibration: VibrationSpec,
    /// Inclination and hold-up (or free-surface temperature).
    pub flow: Flow,
    /// Solver preset and overrides.
    #[serde(default)]
    pub solver: SolverSettings,
    /// The grid on which profiles are reported.
    #[serde(default)]
    pub profile: ProfileGrid,
}

/// Material constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Coefficient of restitution between flow particles, (0, 1], eq. (2.7).
    pub e: f64,
    /// Coefficient of restitution between flow particles and the base, (0, 1], eq. (3.9).
    pub e_w: f64,
    /// Random close packing ν_m of the closure (2.9), default 0.65.
    #[serde(default = "default_nu_m")]
    pub nu_m: f64,
}

fn default_nu_m() -> f64 {
    kinetic::DEFAULT_NU_M
}

/// The bumpy base, §3.2: either the bumpiness θ (with optional σ̄/σ, default 1, i.e. d = σ),
/// or the hemisphere diameter d, spacing s and flow-particle diameter σ.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Base {
    /// Bumpiness θ (radians), (0, π/2].
    pub theta: Option<f64>,
    /// σ̄/σ = (1 + d/σ)/2 with `theta` (default 1).
    pub sigma_bar_over_sigma: Option<f64>,
    /// Hemisphere diameter d > 0 (with `s` and `sigma`).
    pub d: Option<f64>,
    /// Hemisphere spacing s ≥ 0.
    pub s: Option<f64>,
    /// Flow-particle diameter σ > 0.
    pub sigma: Option<f64>,
}

/// Inclination and what fixes the flow: the hold-up m_t (4.23) or the free-surface
/// temperature w_top (the modified procedure of Fig. 4.8). Exactly one of `m_t`, `w_top`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flow {
    /// Inclination φ (degrees), [0, 45]; 0 is a horizontal bed (§4.4).
    #[serde(default)]
    pub phi_deg: f64,
    /// Mass hold-up m_t = ∫ν dY, eq. (4.23).
    pub m_t: Option<f64>,
    /// Free-surface temperature w_top (prescribed instead of m_t).
    pub w_top: Option<f64>,
    /// Free-surface solid fraction (§4.3: 10⁻⁶).
    #[serde(default = "default_nu_top")]
    pub nu_top: f64,
    /// Mass fraction below the depth β (§4.3: 0.99).
    #[serde(default = "default_mass_fraction")]
    pub mass_fraction: f64,
    /// With `w_top`: the largest hold-up searched for a base (default 100).
    #[serde(default = "default_m_max")]
    pub m_max: f64,
}

fn default_nu_top() -> f64 {
    DEFAULT_NU_TOP
}
fn default_mass_fraction() -> f64 {
    DEFAULT_MASS_FRACTION
}
fn default_m_max() -> f64 {
    100.0
}

/// Accuracy preset of the whole solve (ODE, root finder, boundary ξ-rule). Each delivers the
/// relative accuracy of [`PresetName::stated_accuracy`]: w_top to 1e-4 / 1e-7 / 1e-10 and
/// β, ṁ to 1e-3 / 1e-6 / 1e-9 (fast / default / accurate).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PresetName {
    /// Loose tolerances.
    Fast,
    /// The everyday setting.
    #[default]
    Default,
    /// Tight tolerances.
    Accurate,
}

impl PresetName {
    /// The solver layer's preset.
    pub fn solve(self) -> solve::Preset {
        match self {
            PresetName::Fast => solve::Preset::Fast,
            PresetName::Default => solve::Preset::Default,
            PresetName::Accurate => solve::Preset::Accurate,
        }
    }
    /// The boundary's ξ-quadrature preset.
    pub fn quad(self) -> geometry::quad::Preset {
        match self {
            PresetName::Fast => geometry::quad::Preset::Fast,
            PresetName::Default => geometry::quad::Preset::Default,
            PresetName::Accurate => geometry::quad::Preset::Accurate,
        }
    }
    /// The relative accuracy each preset delivers for every flow, for hold-ups m_t from 1e-3 to
    /// 200 wherever flows exist, as (w_top, β and ṁ): fast (1e-4, 1e-3), default (1e-7, 1e-6),
    /// accurate (1e-10, 1e-9) — 100 and 1000 times the preset's ODE rtol (1e-6 / 1e-9 /
    /// 1e-12). Measured against the accurate preset at rtol 1e-13 (tables in
    /// `docs/performance.md`): w_top at most 4.7e-5 / 7.0e-8 / 1.3e-11, β and ṁ at most
    /// 1.3e-4 / 2.1e-7 / 8e-11, the largest at m_t ≈ 0.01–1, where a local error of rtol per
    /// step is amplified into w_top and β. Tested in `tests/incline/budget.rs`.
    pub fn stated_accuracy(self) -> (f64, f64) {
        match self {
            PresetName::Fast => (1e-4, 1e-3),
            PresetName::Default => (1e-7, 1e-6),
            PresetName::Accurate => (1e-10, 1e-9),
        }
    }

    /// The name in the scene format: `fast`, `default`, `accurate`.
    pub fn as_str(self) -> &'static str {
        match self {
            PresetName::Fast => "fast",
            PresetName::Default => "default",
            PresetName::Accurate => "accurate",
        }
    }
    /// The preset whose ξ-rule is `p` (the inverse of [`Self::quad`]).
    pub fn from_quad(p: geometry::quad::Preset) -> Self {
        match p {
            geometry::quad::Preset::Fast => PresetName::Fast,
            geometry::quad::Preset::Default => PresetName::Default,
            geometry::quad::Preset::Accurate => PresetName::Accurate,
        }
    }
}

/// Integration method override.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MethodName {
    /// Adaptive Dormand–Prince 5(4).
    DormandPrince,
    /// Fixed-step classical RK4 (the dissertation's method, §4.3).
    Rk4,
}

impl MethodName {
    /// The name in the scene format: `dormand_prince`, `rk4`.
    pub fn as_str(self) -> &'static str {
        match self {
            MethodName::DormandPrince => "dormand_prince",
            MethodName::Rk4 => "rk4",
        }
    }
}

/// Solver settings, grouped as in the scene file (`[solver]`, `[solver.ode]`, `[solver.root]`,
/// `[solver.scan]`, `[solver.checks]`). A numerical-method setting left out (`None`) takes
/// the value of the preset, which `solve` owns (`OdeConfig::preset`, `RootConfig::preset`,
/// `solve::shooting::ScanStage::preset`); the physical search range of w_top and the
/// acceptance test of a solution are this crate's.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// The accuracy preset of the whole solve (ODE, root finder, boundary ξ-rule).
    #[serde(default)]
    pub preset: PresetName,
    /// The integration of the column (`solver.ode`).
    #[serde(default)]
    pub ode: OdeSettings,
    /// The root finder (`solver.root`).
    #[serde(default)]
    pub root: RootSettings,
    /// The bracket scan in w_top (`solver.scan`).
    #[serde(default)]
    pub scan: ScanSettings,
    /// The acceptance test of a solution (`solver.checks`).
    #[serde(default)]
    pub checks: CheckSettings,
    /// The run budget of each solve (`solver.budget`).
    #[serde(default)]
    pub budget: BudgetSettings,
}

impl SolverSettings {
    /// Checks every group ([`OdeSettings::validate`], [`RootSettings::validate`],
    /// [`ScanSettings::validate`], [`CheckSettings::validate`]).
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming the first key out of range (`solver.ode.rtol`, …).
    pub fn validate(&self) -> Result<(), InclineError> {
        self.ode.validate()?;
        self.root.validate()?;
        self.scan.validate()?;
        self.checks.validate()?;
        self.budget.validate()
    }
}

/// Default `solver.budget.seconds`: ten minutes of wall clock per solve (a default solve takes
/// about a millisecond; an RK4 solve at h = 0.01 on the full w_top range takes minutes).
pub const DEFAULT_BUDGET_SECONDS: f64 = 600.0;
/// Default `solver.budget.evaluations`: 10⁹ right-hand-side evaluations per solve (a default
/// solve needs about 10⁴; at ~0.1 µs each, 10⁹ are 2–3 minutes on one core).
pub const DEFAULT_BUDGET_EVALUATIONS: u64 = 1_000_000_000;

/// `[solver.budget]`: what one solve ([`crate::Model::solve`], [`crate::Model::solve_near`],
/// or one single shot or residual) may spend, over all its integrations and threads. A solve
/// that exceeds either ends with [`InclineError::BudgetExhausted`] naming the key. The
/// evaluation budget is deterministic (counted in chunks of [`crate::model::METER_CHUNK`]
/// per integration); the wall clock is the backstop.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BudgetSettings {
    /// Wall-clock seconds per solve, [0.1, 1e6] (default [`DEFAULT_BUDGET_SECONDS`]).
    pub seconds: Option<f64>,
    /// Right-hand-side evaluations of the column ODE per solve, [1e5, 1e12] (default
    /// [`DEFAULT_BUDGET_EVALUATIONS`]; a default solve of the examples needs 10⁴–10⁵).
    pub evaluations: Option<u64>,
}

/// The run budget of each solve, resolved from [`BudgetSettings`] (recorded in
/// [`crate::SolverRecord::budget`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Wall-clock seconds per solve.
    pub seconds: f64,
    /// Right-hand-side evaluations per solve.
    pub evaluations: u64,
}

impl BudgetSettings {
    /// Checks the overrides given.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `solver.budget.<key>` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        if let Some(t) = self.seconds {
            check("solver.budget.seconds", t, (0.1..=1e6).contains(&t), "[0.1, 1e6]")?;
        }
        if let Some(n) = self.evaluations {
            check(
                "solver.budget.evaluations",
                n as f64,
                (100_000..=1_000_000_000_000).contains(&n),
                "[1e5, 1e12]",
            )?;
        }
        Ok(())
    }

    /// The budget with the defaults filled in.
    pub fn budget(&self) -> Budget {
        Budget {
            seconds: self.seconds.unwrap_or(DEFAULT_BUDGET_SECONDS),
            evaluations: self.evaluations.unwrap_or(DEFAULT_BUDGET_EVALUATIONS),
        }
    }
}

/// `[solver.ode]`: the integration of the column (each `None` keeps the preset's value).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OdeSettings {
    /// Integration method (default: the preset's, Dormand–Prince).
    pub method: Option<MethodName>,
    /// Relative tolerance (Dormand–Prince), [1e-16, 1e-4]: the range in which the example
    /// scenes still solve (at 1e-3 the Fig. 4.2 bed's root fails its energy balance; 1e-16 is
    /// about the rounding of the state).
    pub rtol: Option<f64>,
    /// Absolute tolerance (Dormand–Prince), [1e-100, 1e-3]; default: `rtol` (see
    /// [`Self::config`]). Below about 1e-200 the error scale of the components that start at 0
    /// (H and the hold-up) underflows and every solve fails; above 1e-3 nothing is controlled.
    pub atol: Option<f64>,
    /// Step in Y (RK4), [1e-4, 0.1]: at 0.3 the Fig. 4.9 incline loses one of its three flows
    /// and at 1 the Fig. 4.2 bed's root fails its energy balance; below 1e-4 a shot needs more
    /// than the default 10⁷ steps and a solve more than the default budget.
    pub step: Option<f64>,
    /// Step budget per integration, [1000, 1e8]: at 500 the accurate preset cannot reach the
    /// base of the Fig. 4.2 bed; every solve is bounded by `solver.budget` as well.
    pub max_steps: Option<usize>,
    /// Largest depth integrated, (0, 1e12] (default: from the isothermal scale height, see
    /// [`crate::Model::max_depth`]).
    pub max_depth: Option<f64>,
}

impl OdeSettings {
    /// Checks the overrides given.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `solver.ode.<key>` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        if let Some(r) = self.rtol {
            check("solver.ode.rtol", r, (1e-16..=1e-4).contains(&r), "[1e-16, 1e-4]")?;
        }
        if let Some(a) = self.atol {
            check(
                "solver.ode.atol",
                a,
                (1e-100..=1e-3).contains(&a),
                "[1e-100, 1e-3]",
            )?;
        }
        if let Some(h) = self.step {
            check("solver.ode.step", h, (1e-4..=0.1).contains(&h), "[1e-4, 0.1]")?;
        }
        if let Some(n) = self.max_steps {
            check(
                "solver.ode.max_steps",
                n as f64,
                (1000..=100_000_000).contains(&n),
                "[1000, 1e8]",
            )?;
        }
        if let Some(d) = self.max_depth {
            check("solver.ode.max_depth", d, d > 0.0 && d <= 1e12, "(0, 1e12]")?;
        }
        Ok(())
    }

    /// The ODE settings: `OdeConfig::preset(preset)` with the overrides. RK4 steps by
    /// default 0.05 / 0.01 / 0.002 (in σ; fast / default / accurate) for at most 10⁷ steps;
    /// Dormand–Prince takes atol = rtol unless `atol` is given.
    ///
    /// # Errors
    /// [`InclineError::SolverConfig`] if the assembled settings are invalid.
    pub fn config(&self, preset: PresetName) -> Result<OdeConfig, InclineError> {
        let mut ode = OdeConfig::preset(preset.solve());
        let base_steps = match ode.method {
            Method::DormandPrince { max_steps, .. }
            | Method::Dop853 { max_steps, .. }
            | Method::Rk4 { max_steps, .. } => max_steps,
        };
        let max_steps = self.max_steps.unwrap_or(base_steps);
        ode.method = match (self.method, ode.method) {
            (Some(MethodName::Rk4), _) => Method::Rk4 {
                step: self.step.unwrap_or(match preset {
                    PresetName::Fast => 0.05,
                    PresetName::Default => 0.01,
                    PresetName::Accurate => 0.002,
                }),
                max_steps: self.max_steps.unwrap_or(10_000_000),
            },
            (
                _,
                Method::DormandPrince {
                    rtol, initial_step, ..
                },
            ) => {
                let rtol = self.rtol.unwrap_or(rtol);
                Method::DormandPrince {
                    rtol,
                    // The state holds O(1) logits and logarithms and integrals that start at 0
                    // and grow to O(1) or more: an absolute tolerance equal to rtol controls
                    // them relative to their eventual size, not to their tiny values near the
                    // free surface (1.7x fewer steps at the same accuracy of β, ṁ, w_top:
                    // docs/performance.md). The hold-up integral's atol is scaled by
                    // min(1, m_t) in the column itself (`OdeSystem::atol_scales`).
                    atol: self.atol.unwrap_or(rtol),
                    initial_step,
                    max_steps,
                }
            }
            (_, m) => m,
        };
        ode.validate()?;
        Ok(ode)
    }
}

/// `[solver.root]`: the root finder on w_top (`None` keeps the preset's value).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RootSettings {
    /// Root tolerance on w_top, (0, 1e-2] (`RootConfig::x_tol`): at 0.1 the Fig. 4.2 bed's
    /// root is rejected (the refinement stops short of the root); the presets' stated accuracy
    /// (`PresetName::stated_accuracy`) holds with the preset's own x_tol.
    pub x_tol: Option<f64>,
}

impl RootSettings {
    /// Checks the override given.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `solver.root.x_tol` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        if let Some(t) = self.x_tol {
            check("solver.root.x_tol", t, t > 0.0 && t <= 1e-2, "(0, 1e-2]")?;
        }
        Ok(())
    }

    /// `RootConfig::preset(preset)` with the override.
    ///
    /// # Errors
    /// [`InclineError::SolverConfig`] if the assembled settings are invalid.
    pub fn config(&self, preset: PresetName) -> Result<RootConfig, InclineError> {
        let mut root = RootConfig::preset(preset.solve());
        if let Some(t) = self.x_tol {
            root.x_tol = t;
        }
        root.validate()?;
        Ok(root)
    }
}

/// `[solver.scan]`: the bracket scan in w_top. The range is physics (where steady flows are
/// looked for); points, stride and the scan tolerance are numerics (`None`: the preset's,
/// `solve::shooting::ScanStage::preset`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScanSettings {
    /// Lower end of the w_top range searched for roots, (0, 1000] (default 1e-6).
    #[serde(default = "default_w_min")]
    pub w_top_min: f64,
    /// Upper end of the w_top range, (w_top_min, 1000] (default 20).
    #[serde(default = "default_w_max")]
    pub w_top_max: f64,
    /// Log-spaced scan (default true: the range spans decades).
    #[serde(default = "default_true")]
    pub log: bool,
    /// Points of the bracket scan in w_top, [2, 10000] (preset: 72).
    pub points: Option<usize>,
    /// The scan evaluates every `stride`-th of the `points` first and halves an interval only
    /// where a root may hide in it (`solve::root::scan_adaptive`); 1 evaluates every point; a
    /// stride beyond `points` starts from the two ends. [1, 10000] (preset: 8).
    pub stride: Option<usize>,
    /// Relative (and absolute) tolerance of the scan shots (Dormand–Prince): the sign of the
    /// residual needs few digits; brackets are refined at the preset's tolerances. Never
    /// tighter than `solver.ode.rtol`. (0, 1e-3] (preset: 1e-4).
    pub rtol: Option<f64>,
}

fn default_w_min() -> f64 {
    1e-6
}
fn default_w_max() -> f64 {
    20.0
}
fn default_true() -> bool {
    true
}

impl Default for ScanSettings {
    fn default() -> Self {
        Self {
            w_top_min: default_w_min(),
            w_top_max: default_w_max(),
            log: true,
            points: None,
            stride: None,
            rtol: None,
        }
    }
}

impl ScanSettings {
    /// Checks the range and the overrides given.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `solver.scan.<key>` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        check(
            "solver.scan.w_top_min",
            self.w_top_min,
            self.w_top_min > 0.0 && self.w_top_min <= 1e3,
            "(0, 1000]",
        )?;
        check(
            "solver.scan.w_top_max",
            self.w_top_max,
            self.w_top_max > self.w_top_min && self.w_top_max <= 1e3,
            "(solver.scan.w_top_min, 1000]",
        )?;
        if let Some(n) = self.points {
            check(
                "solver.scan.points",
                n as f64,
                (2..=10_000).contains(&n),
                "[2, 10000]",
            )?;
        }
        if let Some(k) = self.stride {
            check(
                "solver.scan.stride",
                k as f64,
                (1..=10_000).contains(&k),
                "[1, 10000]",
            )?;
        }
        if let Some(r) = self.rtol {
            check("solver.scan.rtol", r, r > 0.0 && r <= 1e-3, "(0, 1e-3]")?;
        }
        Ok(())
    }

    /// The w_top range scanned.
    pub fn range(&self) -> (f64, f64) {
        (self.w_top_min, self.w_top_max)
    }

    /// The scan stage: `ScanStage::preset(preset)` with `log` and the overrides.
    ///
    /// # Errors
    /// [`InclineError::SolverConfig`] if the assembled settings are invalid.
    pub fn stage(&self, preset: PresetName) -> Result<ScanStage, InclineError> {
        let mut stage = ScanStage::preset(preset.solve());
        stage.scan.log = self.log;
        if let Some(n) = self.points {
            stage.scan.points = n;
        }
        if let Some(k) = self.stride {
            stage.scan.stride = k;
        }
        if let Some(r) = self.rtol {
            stage.rtol = r;
        }
        stage.validate()?;
        Ok(stage)
    }
}

/// `[solver.checks]`: the acceptance test of a solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSettings {
    /// A solution whose global energy balance (`checks::energy_residual`) is off by more than
    /// this relative amount is rejected as an integration artefact (the balance holds to
    /// ~1e3·rtol for Dormand–Prince; RK4 at h = 0.01 produced a false root with −0.40).
    /// [1e-4, 1], default 1e-3: at 1e-5 the fast preset's flow of the Fig. 4.2 bed at m_t = 25
    /// is rejected.
    #[serde(default = "default_energy_tolerance")]
    pub energy_tolerance: f64,
}

fn default_energy_tolerance() -> f64 {
    1e-3
}

impl Default for CheckSettings {
    fn default() -> Self {
        Self {
            energy_tolerance: default_energy_tolerance(),
        }
    }
}

impl CheckSettings {
    /// Checks the tolerance.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `solver.checks.energy_tolerance` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        check(
            "solver.checks.energy_tolerance",
            self.energy_tolerance,
            (1e-4..=1.0).contains(&self.energy_tolerance),
            "[1e-4, 1]",
        )
        .map(|_| ())
    }
}

/// Profiles are reported on `points` points uniform in Y from the base (Y = 0) to `y_max`
/// (default: the free surface, where ν = ν_top).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileGrid {
    /// Number of grid points, [2, 100000].
    #[serde(default = "default_points")]
    pub points: usize,
    /// Top of the grid (Y, in σ); `None`: the free surface.
    pub y_max: Option<f64>,
}

fn default_points() -> usize {
    101
}

impl Default for ProfileGrid {
    fn default() -> Self {
        Self {
            points: default_points(),
            y_max: None,
        }
    }
}

/// What fixes the solution: the hold-up or the free-surface temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Prescribed hold-up m_t, eq. (4.23): every w_top in the scan range that satisfies the
    /// base conditions.
    Holdup(f64),
    /// Prescribed free-surface temperature: every depth (up to hold-up `m_max`) at which the
    /// base conditions hold.
    TopTemperature {
        /// w_top.
        w_top: f64,
        /// Largest hold-up searched.
        m_max: f64,
    },
}

fn check(key: &'static str, value: f64, ok: bool, range: &'static str) -> Result<f64, InclineError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(InclineError::OutOfRange { key, value, range })
    }
}

/// `flow.phi_deg` in [0, 45].
pub(crate) fn check_phi_deg(phi_deg: f64) -> Result<f64, InclineError> {
    check(
        "flow.phi_deg",
        phi_deg,
        (0.0..=MAX_PHI_DEG).contains(&phi_deg),
        "[0, 45]",
    )
}

/// `flow.m_t` in (0, 1000].
pub(crate) fn check_holdup(m_t: f64) -> Result<f64, InclineError> {
    check("flow.m_t", m_t, m_t > 0.0 && m_t <= 1e3, "(0, 1000]")
}

impl Material {
    /// Checks e, e_w and ν_m and builds the closure and the restitution.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `material.<key>` and its range.
    pub fn validate(&self) -> Result<(kinetic::JenkinsRichman, kinetic::Restitution), InclineError> {
        let m = self;
        check("material.e", m.e, m.e > 0.0 && m.e <= 1.0, "(0, 1]")?;
        check("material.e_w", m.e_w, m.e_w > 0.0 && m.e_w <= 1.0, "(0, 1]")?;
        check("material.nu_m", m.nu_m, m.nu_m > 0.0 && m.nu_m < 1.0, "(0, 1)")?;
        Ok((
            kinetic::JenkinsRichman::new(m.nu_m)?,
            kinetic::Restitution::new(m.e)?,
        ))
    }
}

impl Flow {
    /// Checks φ, ν_top (below ν_m/2 for the packing limit `nu_m`), the mass fraction and the
    /// target; returns the target.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `flow.<key>` and its range;
    /// [`InclineError::KeyChoice`] unless exactly one of `m_t`, `w_top` is given.
    pub fn validate(&self, nu_m: f64) -> Result<Target, InclineError> {
        let f = self;
        check_phi_deg(f.phi_deg)?;
        check(
            "flow.nu_top",
            f.nu_top,
            f.nu_top > 0.0 && f.nu_top <= 1e-2,
            "(0, 1e-2]",
        )?;
        if f.nu_top >= 0.5 * nu_m {
            return Err(InclineError::OutOfRange {
                key: "flow.nu_top",
                value: f.nu_top,
                range: "(0, nu_m/2)",
            });
        }
        check(
            "flow.mass_fraction",
            f.mass_fraction,
            f.mass_fraction >= 0.5 && f.mass_fraction < 1.0,
            "[0.5, 1)",
        )?;
        match (f.m_t, f.w_top) {
            (Some(mt), None) => Ok(Target::Holdup(check_holdup(mt)?)),
            (None, Some(w)) => {
                let w_top = check("flow.w_top", w, w > 0.0 && w <= 1e3, "(0, 1000]")?;
                let m_max = check(
                    "flow.m_max",
                    f.m_max,
                    f.m_max > 0.0 && f.m_max <= 1e4,
                    "(0, 10000]",
                )?;
                Ok(Target::TopTemperature { w_top, m_max })
            }
            _ => Err(InclineError::KeyChoice {
                keys: "flow.m_t, flow.w_top",
                reason: "give exactly one",
            }),
        }
    }
}

impl ProfileGrid {
    /// Checks the grid.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `profile.<key>` and its range.
    pub fn validate(&self) -> Result<(), InclineError> {
        check(
            "profile.points",
            self.points as f64,
            (2..=100_000).contains(&self.points),
            "[2, 100000]",
        )?;
        if let Some(y) = self.y_max {
            check("profile.y_max", y, y > 0.0, "(0, inf)")?;
        }
        Ok(())
    }
}

/// The vibration of a Chapter 4 base: the spec's ([`VibrationSpec::to_vibration`]) with
/// B₂₃ = 0 (§4.2: the N–τ moment would drive a transverse flow the column does not have).
///
/// # Errors
/// The spec's errors under their scene keys; [`InclineError::B23NonZero`].
pub fn chapter4_vibration(spec: &VibrationSpec) -> Result<Vibration, InclineError> {
    let vibration = spec.to_vibration()?;
    let b23 = vibration.b()[1][2];
    // Round-off of a harmonic phase difference of 90° (cos = 6e-17) is not a B₂₃.
    if b23.abs() > 1e-12 * vibration.trace() {
        return Err(InclineError::B23NonZero { b23 });
    }
    Ok(vibration)
}

impl Scene {
    /// A scene with a θ-base, statistical vibration and the hold-up m_t, every other setting
    /// default.
    pub fn simple(
        e: f64,
        e_w: f64,
        theta: f64,
        vibration: StatisticalVibration,
        phi_deg: f64,
        m_t: f64,
    ) -> Self {
        Scene {
            material: Material {
                e,
                e_w,
                nu_m: kinetic::DEFAULT_NU_M,
            },
            base: Base {
                theta: Some(theta),
                ..Base::default()
            },
            vibration: VibrationSpec::Statistical(vibration),
            flow: Flow {
                phi_deg,
                m_t: Some(m_t),
                w_top: None,
                nu_top: DEFAULT_NU_TOP,
                mass_fraction: DEFAULT_MASS_FRACTION,
                m_max: default_m_max(),
            },
            solver: SolverSettings::default(),
            profile: ProfileGrid::default(),
        }
    }

    /// Checks every value of the scene, group by group ([`Material::validate`],
    /// [`Base::wall`], [`chapter4_vibration`], [`Flow::validate`],
    /// [`SolverSettings::validate`], [`ProfileGrid::validate`]); the error names the key and
    /// its allowed range.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`], [`InclineError::KeyChoice`],
    /// [`InclineError::B23NonZero`] (B₂₃ ≠ 0 is refused: §4.2), and the boundary or geometry
    /// errors of the vibration and wall constructors.
    pub fn validate(&self) -> Result<(), InclineError> {
        self.parts().map(|_| ())
    }

    /// The validated parts: closure, restitution, wall, e_w, vibration, φ (radians), target.
    pub(crate) fn parts(&self) -> Result<Parts, InclineError> {
        let (closure, e) = self.material.validate()?;
        let wall = self.base.wall()?;
        let vibration = chapter4_vibration(&self.vibration)?;
        let target = self.flow.validate(self.material.nu_m)?;
        self.solver.validate()?;
        self.profile.validate()?;
        Ok(Parts {
            closure,
            e,
            wall,
            e_w: self.material.e_w,
            vibration,
            phi: self.flow.phi_deg.to_radians(),
            target,
        })
    }
}

impl Base {
    /// Checks the base keys and builds the bumpy wall.
    ///
    /// # Errors
    /// [`InclineError::OutOfRange`] naming `base.<key>`; [`InclineError::KeyChoice`] for a
    /// mixture of the θ and the sphere forms.
    pub fn wall(&self) -> Result<BumpyWall, InclineError> {
        let b = self;
        match (b.theta, b.d, b.s, b.sigma) {
            (Some(theta), None, None, None) => {
                check(
                    "base.theta",
                    theta,
                    theta > 0.0 && theta <= std::f64::consts::FRAC_PI_2,
                    "(0, pi/2]",
                )?;
                let w = BumpyWall::from_theta(theta).map_err(wall_error)?;
                match b.sigma_bar_over_sigma {
                    Some(r) => {
                        check("base.sigma_bar_over_sigma", r, r > 0.5, "(1/2, inf)")?;
                        w.with_sigma_bar_ratio(r).map_err(wall_error)
                    }
                    None => Ok(w),
                }
            }
            (None, Some(d), Some(s), Some(sigma)) => {
                if b.sigma_bar_over_sigma.is_some() {
                    return Err(InclineError::KeyChoice {
                        keys: "base.sigma_bar_over_sigma, base.d",
                        reason: "sigma_bar/sigma = (1 + d/sigma)/2 follows from d and sigma; give it only with theta",
                    });
                }
                check("base.d", d, d > 0.0, "(0, inf)")?;
                check("base.s", s, s >= 0.0, "[0, inf)")?;
                check("base.sigma", sigma, sigma > 0.0, "(0, inf)")?;
                BumpyWall::from_spheres(d, s, sigma).map_err(wall_error)
            }
            _ => Err(InclineError::KeyChoice {
                keys: "base.theta, base.d, base.s, base.sigma",
                reason: "give either theta alone or all of d, s and sigma",
            }),
        }
    }
}

/// A bumpy-wall constructor's error with the scene key of the parameter it names.
fn wall_error(e: GeometryError) -> InclineError {
    match e {
        GeometryError::OutOfRange { name, value, range } => {
            let key = match name {
                "theta" => "base.theta",
                "sigma_bar/sigma" | "sigma_bar_over_sigma" => "base.sigma_bar_over_sigma",
                "d" => "base.d",
                "s" => "base.s",
                "sigma" => "base.sigma",
                _ => "base",
            };
            InclineError::OutOfRange { key, value, range }
        }
        other => InclineError::Geometry(other),
    }
}

/// The validated pieces of a scene.
pub(crate) struct Parts {
    pub closure: kinetic::JenkinsRichman,
    pub e: kinetic::Restitution,
    pub wall: BumpyWall,
    pub e_w: f64,
    pub vibration: Vibration,
    pub phi: f64,
    pub target: Target,
}
