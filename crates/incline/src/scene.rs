//! Scenes: everything that defines one steady, fully developed flow problem of Chapter 4.
//!
//! A scene is plain data (serde, unknown keys refused); [`Scene::validate`] checks every value
//! and names the offending key and its allowed range, and [`crate::Model::new`] assembles the
//! validated closure, bumpy boundary and solver settings. No file format is chosen here: the
//! CLI reads and writes scenes.

use boundary::BoundaryError;
use boundary::vibration::{Harmonic, HarmonicAxis, Vibration, VibrationStats};
use geometry::{BumpyWall, GeometryError};
use serde::{Deserialize, Serialize};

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

/// The vibration of the base (§3.3), as in `boundary::vibration`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VibrationSpec {
    /// Statistical description: α, energy fractions, off-diagonal ratios.
    Statistical(StatisticalVibration),
    /// Harmonic motion of the three axes, eqs. (3.33)–(3.34).
    Harmonic(HarmonicVibration),
}

impl Default for VibrationSpec {
    /// No vibration (α = 0).
    fn default() -> Self {
        VibrationSpec::Statistical(StatisticalVibration {
            alpha: 0.0,
            ..StatisticalVibration::default()
        })
    }
}

/// α (3.39), V_t², V_n², V_τ² (3.40)–(3.41) and b_ij = B_ij/V²; the fractions default to the
/// isotropic 1, 1, 1 and the b_ij to 0. `zeta_deg` (phase between tangential and normal
/// motion, Fig. 3.5) sets b₁₂ = V_tV_n cos ζ instead of `b12`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatisticalVibration {
    /// α = V/√(σg) ≥ 0.
    pub alpha: f64,
    /// V_t².
    #[serde(default = "one")]
    pub vt2: f64,
    /// V_n².
    #[serde(default = "one")]
    pub vn2: f64,
    /// V_τ².
    #[serde(default = "one")]
    pub vtau2: f64,
    /// b₁₂ = B₁₂/V².
    #[serde(default)]
    pub b12: f64,
    /// b₁₃ = B₁₃/V².
    #[serde(default)]
    pub b13: f64,
    /// b₂₃ = B₂₃/V² (must be 0, §4.2).
    #[serde(default)]
    pub b23: f64,
    /// Phase ζ = ζ₁ − ζ₂ (degrees): b₁₂ = V_tV_n cos ζ (text after (4.20)).
    #[serde(default)]
    pub zeta_deg: Option<f64>,
}

fn one() -> f64 {
    1.0
}

impl Default for StatisticalVibration {
    fn default() -> Self {
        Self {
            alpha: 0.0,
            vt2: 1.0,
            vn2: 1.0,
            vtau2: 1.0,
            b12: 0.0,
            b13: 0.0,
            b23: 0.0,
            zeta_deg: None,
        }
    }
}

/// Harmonic vibration, eqs. (3.33), (3.34), (3.39).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicVibration {
    /// Tangential (x₁) axis.
    pub t: AxisMotion,
    /// Normal (x₂) axis.
    pub n: AxisMotion,
    /// Transverse (x₃) axis.
    pub tau: AxisMotion,
    /// Base angular frequency ω > 0.
    pub omega: f64,
    /// Flow-particle diameter σ > 0 (same length unit as the amplitudes).
    pub sigma: f64,
    /// Gravity g > 0 (consistent units).
    pub g: f64,
}

/// One axis of a harmonic vibration: ẋ_i = A_i n_i ω sin(n_i ω t + ζ_i).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisMotion {
    /// Amplitude A_i ≥ 0.
    pub amplitude: f64,
    /// Frequency multiple n_i ≥ 1 (default 1).
    #[serde(default = "one_u32")]
    pub multiple: u32,
    /// Phase ζ_i (degrees, default 0).
    #[serde(default)]
    pub phase_deg: f64,
}

fn one_u32() -> u32 {
    1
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

/// Accuracy preset of the whole solve (ODE, root finder, boundary ξ-rule).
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

/// Solver preset and overrides (each `None` keeps the preset's value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// The preset.
    #[serde(default)]
    pub preset: PresetName,
    /// Integration method.
    pub method: Option<MethodName>,
    /// Relative tolerance (Dormand–Prince).
    pub rtol: Option<f64>,
    /// Absolute tolerance (Dormand–Prince).
    pub atol: Option<f64>,
    /// Step in Y (RK4).
    pub step: Option<f64>,
    /// Step budget per integration.
    pub max_steps: Option<usize>,
    /// Root tolerance on w_top.
    pub root_x_tol: Option<f64>,
    /// Lower end of the w_top range searched for roots.
    #[serde(default = "default_w_min")]
    pub w_top_min: f64,
    /// Upper end of the w_top range.
    #[serde(default = "default_w_max")]
    pub w_top_max: f64,
    /// Points of the bracket scan in w_top.
    #[serde(default = "default_scan_points")]
    pub scan_points: usize,
    /// Log-spaced scan (default true).
    #[serde(default = "default_true")]
    pub scan_log: bool,
    /// The scan evaluates every `scan_stride`-th of the `scan_points` first and halves an
    /// interval only where a root may hide in it (`solve::root::scan_adaptive`); 1 evaluates
    /// every point; a stride beyond `scan_points` starts from the two ends. Default 8.
    #[serde(default = "default_scan_stride")]
    pub scan_stride: usize,
    /// Relative (and absolute) tolerance of the scan shots (Dormand–Prince): the sign of the
    /// residual needs few digits; brackets are refined at the preset's tolerances. Never
    /// tighter than `rtol`. Default 1e-4.
    #[serde(default = "default_scan_rtol")]
    pub scan_rtol: f64,
    /// A solution whose global energy balance (`checks::energy_residual`) is off by more than
    /// this relative amount is rejected as an integration artefact (the balance holds to
    /// ~1e3·rtol for Dormand–Prince; RK4 at h = 0.01 produced a false root with −0.40).
    /// Default 1e-3.
    #[serde(default = "default_energy_tolerance")]
    pub energy_tolerance: f64,
    /// Largest depth integrated (default: from the isothermal scale height, see
    /// [`crate::Model::max_depth`]).
    pub max_depth: Option<f64>,
}

fn default_w_min() -> f64 {
    1e-6
}
fn default_w_max() -> f64 {
    20.0
}
fn default_scan_points() -> usize {
    72
}
fn default_scan_stride() -> usize {
    8
}
fn default_scan_rtol() -> f64 {
    1e-4
}
fn default_energy_tolerance() -> f64 {
    1e-3
}
fn default_true() -> bool {
    true
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            preset: PresetName::Default,
            method: None,
            rtol: None,
            atol: None,
            step: None,
            max_steps: None,
            root_x_tol: None,
            w_top_min: default_w_min(),
            w_top_max: default_w_max(),
            scan_points: default_scan_points(),
            scan_log: true,
            scan_stride: default_scan_stride(),
            scan_rtol: default_scan_rtol(),
            energy_tolerance: default_energy_tolerance(),
            max_depth: None,
        }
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

    /// Checks every value of the scene; the error names the key and its allowed range.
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
        let m = &self.material;
        check("material.e", m.e, m.e > 0.0 && m.e <= 1.0, "(0, 1]")?;
        check("material.e_w", m.e_w, m.e_w > 0.0 && m.e_w <= 1.0, "(0, 1]")?;
        check("material.nu_m", m.nu_m, m.nu_m > 0.0 && m.nu_m < 1.0, "(0, 1)")?;
        let closure = kinetic::JenkinsRichman::new(m.nu_m)?;
        let e = kinetic::Restitution::new(m.e)?;
        let wall = self.wall()?;
        let vibration = self.vibration()?;
        let b23 = vibration.b()[1][2];
        // Round-off of a harmonic phase difference of 90° (cos = 6e-17) is not a B₂₃.
        if b23.abs() > 1e-12 * vibration.trace() {
            return Err(InclineError::B23NonZero { b23 });
        }
        let f = &self.flow;
        check_phi_deg(f.phi_deg)?;
        check(
            "flow.nu_top",
            f.nu_top,
            f.nu_top > 0.0 && f.nu_top <= 1e-2,
            "(0, 1e-2]",
        )?;
        if f.nu_top >= 0.5 * m.nu_m {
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
        let target = match (f.m_t, f.w_top) {
            (Some(mt), None) => Target::Holdup(check_holdup(mt)?),
            (None, Some(w)) => {
                let w_top = check("flow.w_top", w, w > 0.0 && w <= 1e3, "(0, 1000]")?;
                let m_max = check(
                    "flow.m_max",
                    f.m_max,
                    f.m_max > 0.0 && f.m_max <= 1e4,
                    "(0, 10000]",
                )?;
                Target::TopTemperature { w_top, m_max }
            }
            _ => {
                return Err(InclineError::KeyChoice {
                    keys: "flow.m_t, flow.w_top",
                    reason: "give exactly one",
                });
            }
        };
        let s = &self.solver;
        if let Some(r) = s.rtol {
            check("solver.rtol", r, r > 0.0 && r < 1.0, "(0, 1)")?;
        }
        if let Some(a) = s.atol {
            check("solver.atol", a, a > 0.0 && a < 1.0, "(0, 1)")?;
        }
        if let Some(h) = s.step {
            check("solver.step", h, h > 0.0 && h <= 10.0, "(0, 10]")?;
        }
        if let Some(n) = s.max_steps {
            check(
                "solver.max_steps",
                n as f64,
                (10..=100_000_000).contains(&n),
                "[10, 1e8]",
            )?;
        }
        if let Some(t) = s.root_x_tol {
            check("solver.root_x_tol", t, t > 0.0 && t < 1.0, "(0, 1)")?;
        }
        check(
            "solver.w_top_min",
            s.w_top_min,
            s.w_top_min > 0.0 && s.w_top_min <= 1e3,
            "(0, 1000]",
        )?;
        check(
            "solver.w_top_max",
            s.w_top_max,
            s.w_top_max > s.w_top_min && s.w_top_max <= 1e3,
            "(w_top_min, 1000]",
        )?;
        check(
            "solver.scan_points",
            s.scan_points as f64,
            (2..=10_000).contains(&s.scan_points),
            "[2, 10000]",
        )?;
        check(
            "solver.scan_stride",
            s.scan_stride as f64,
            (1..=10_000).contains(&s.scan_stride),
            "[1, 10000]",
        )?;
        check(
            "solver.scan_rtol",
            s.scan_rtol,
            s.scan_rtol > 0.0 && s.scan_rtol <= 1e-3,
            "(0, 1e-3]",
        )?;
        check(
            "solver.energy_tolerance",
            s.energy_tolerance,
            s.energy_tolerance > 0.0 && s.energy_tolerance <= 1.0,
            "(0, 1]",
        )?;
        if let Some(d) = s.max_depth {
            check("solver.max_depth", d, d > 0.0 && d <= 1e12, "(0, 1e12]")?;
        }
        let p = &self.profile;
        check(
            "profile.points",
            p.points as f64,
            (2..=100_000).contains(&p.points),
            "[2, 100000]",
        )?;
        if let Some(y) = p.y_max {
            check("profile.y_max", y, y > 0.0, "(0, inf)")?;
        }
        Ok(Parts {
            closure,
            e,
            wall,
            e_w: m.e_w,
            vibration,
            phi: f.phi_deg.to_radians(),
            target,
        })
    }

    fn wall(&self) -> Result<BumpyWall, InclineError> {
        let b = &self.base;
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

    fn vibration(&self) -> Result<Vibration, InclineError> {
        match self.vibration {
            VibrationSpec::Statistical(v) => {
                let b12 = match v.zeta_deg {
                    Some(z) => {
                        if v.b12 != 0.0 {
                            return Err(InclineError::KeyChoice {
                                keys: "vibration.statistical.b12, vibration.statistical.zeta_deg",
                                reason: "give at most one (b12 = V_t V_n cos zeta)",
                            });
                        }
                        check("vibration.statistical.zeta_deg", z, true, "finite")?;
                        (v.vt2.max(0.0) * v.vn2.max(0.0)).sqrt() * z.to_radians().cos()
                    }
                    None => v.b12,
                };
                Vibration::from_statistics(VibrationStats {
                    alpha: v.alpha,
                    vt2: v.vt2,
                    vn2: v.vn2,
                    vtau2: v.vtau2,
                    b12,
                    b13: v.b13,
                    b23: v.b23,
                })
                .map_err(vibration_error)
            }
            VibrationSpec::Harmonic(h) => {
                let axis = |a: AxisMotion| HarmonicAxis {
                    amplitude: a.amplitude,
                    multiple: a.multiple,
                    phase: a.phase_deg.to_radians(),
                };
                Vibration::from_harmonic(Harmonic {
                    axes: [axis(h.t), axis(h.n), axis(h.tau)],
                    omega: h.omega,
                    sigma: h.sigma,
                    g: h.g,
                })
                .map_err(vibration_error)
            }
        }
    }
}

/// A vibration constructor's error with the scene key of the parameter it names (the
/// boundary layer names parameters as the dissertation does).
fn vibration_error(e: BoundaryError) -> InclineError {
    match e {
        BoundaryError::OutOfRange { name, value, range } => {
            let key = match name {
                "alpha" => "vibration.statistical.alpha",
                "V_t^2" => "vibration.statistical.vt2",
                "V_n^2" => "vibration.statistical.vn2",
                "V_tau^2" => "vibration.statistical.vtau2",
                "omega" => "vibration.harmonic.omega",
                "sigma" => "vibration.harmonic.sigma",
                "g" => "vibration.harmonic.g",
                "b12" => "vibration.statistical.b12",
                "b13" => "vibration.statistical.b13",
                "b23" => "vibration.statistical.b23",
                "A_1" => "vibration.harmonic.t.amplitude",
                "A_2" => "vibration.harmonic.n.amplitude",
                "A_3" => "vibration.harmonic.tau.amplitude",
                "zeta_1" => "vibration.harmonic.t.phase_deg",
                "zeta_2" => "vibration.harmonic.n.phase_deg",
                "zeta_3" => "vibration.harmonic.tau.phase_deg",
                "n_i" => "vibration.harmonic.*.multiple",
                _ => "vibration",
            };
            InclineError::OutOfRange { key, value, range }
        }
        BoundaryError::FractionSum { sum } => InclineError::OutOfRange {
            key: "vibration.statistical.vt2 + vn2 + vtau2",
            value: sum,
            range: "{3} (eq. (3.41))",
        },
        BoundaryError::NotPositiveSemidefinite { min_minor } => {
            InclineError::VibrationNotPositive { min_minor }
        }
        other => InclineError::Boundary(other),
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
