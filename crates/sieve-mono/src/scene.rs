//! Sieve scenes (Chapter 6): the material, the mesh, the vibration, the hold-up and the solver
//! settings, with typed validation naming each scene key.

use boundary::spec::VibrationSpec;
use serde::{Deserialize, Serialize};
use solve::Preset;
use solve::march::MarchConfig;

use crate::SieveError;

/// A monosized assembly on a horizontal vibrating sieve (§6.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The particles.
    pub material: Material,
    /// The sieve mesh.
    pub mesh: Mesh,
    /// The sieve's vibration (§3.3); absent: none.
    #[serde(default)]
    pub vibration: VibrationSpec,
    /// The hold-up on the sieve.
    pub flow: Flow,
    /// Solver settings.
    #[serde(default)]
    pub solver: SolverSettings,
    /// A draining history from `flow.m_t` (absent: the quasi-steady state at `flow.m_t`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<HistorySettings>,
}

/// A draining history dm_t/dt = −ṁ₁(m_t) (eq. (6.35), integrated with error control) from
/// the scene's hold-up `flow.m_t` down to `m_end`, with the times t* at which it reaches
/// each hold-up of `t_star`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistorySettings {
    /// The final hold-up, in [1e-3, flow.m_t).
    pub m_end: f64,
    /// Hold-ups whose time t* is reported, each in (m_end, flow.m_t); at most
    /// [`MAX_T_STAR`].
    #[serde(default)]
    pub t_star: Vec<f64>,
    /// `"optimal"`: the vibration intensity follows α_opt(m_t) ∈ [0.05, 10] at every instant
    /// (Fig 6.13); absent: the scene's α throughout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<HistoryAlpha>,
}

/// The most t* hold-ups a history reports (each is one event function of the march).
pub const MAX_T_STAR: usize = 100;

/// How a history chooses the vibration intensity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HistoryAlpha {
    /// α = α_opt(m_t), the intensity that maximizes ṁ₁ at each hold-up.
    Optimal,
}

/// Overrides of the time march of a history (`[solver.march]`); absent keys take the
/// preset's values (`solve::march::MarchConfig::preset`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarchSettings {
    /// Relative tolerance on m_t(t), [1e-12, 1e-2].
    pub rtol: Option<f64>,
    /// Absolute tolerance on m_t(t), [0, 1e-2].
    pub atol: Option<f64>,
    /// Bound on the march's attempted steps, [1, 1000000].
    pub max_steps: Option<usize>,
}

/// The particles: identical smooth inelastic spheres (§6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Coefficient of restitution between particles, (0, 1].
    pub e: f64,
    /// Coefficient of restitution between particles and the fibres, (0, 1].
    pub e_w: f64,
    /// Random close packing ν_m, (0, 0.74] (default 0.65).
    #[serde(default = "default_nu_m")]
    pub nu_m: f64,
}

fn default_nu_m() -> f64 {
    0.65
}

/// The mesh spacings in particle diameters, eq. (6.60): Δ_t = S_t/σ = 1/r_t and
/// Δ_τ = S_τ/σ = 1/r_τ. Either `delta` (equal spacings) or both `delta_t` and `delta_tau`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Equal spacings Δ = Δ_t = Δ_τ.
    pub delta: Option<f64>,
    /// Spacing of the fibres along t (between τ-fibres), in σ.
    pub delta_t: Option<f64>,
    /// Spacing of the fibres along τ, in σ.
    pub delta_tau: Option<f64>,
}

/// The largest spacing accepted, in particle diameters (a sieve much coarser than the
/// particles is not the small-hole regime of §6.3).
pub const MAX_DELTA: f64 = 10.0;

impl Mesh {
    /// (Δ_t, Δ_τ), each in (1, [`MAX_DELTA`]].
    ///
    /// # Errors
    /// [`SieveError::KeyChoice`] for `delta` with `delta_t`/`delta_tau`, or only one of these;
    /// [`SieveError::OutOfRange`] naming the key. A spacing ≤ 1 (holes the particles cannot
    /// pass: an impenetrable sieve, on which the bed does not drain) is refused: this crate
    /// models draining sieves.
    pub fn spacings(&self) -> Result<(f64, f64), SieveError> {
        let (t, tau) = match (self.delta, self.delta_t, self.delta_tau) {
            (Some(d), None, None) => (("mesh.delta", d), ("mesh.delta", d)),
            (None, Some(t), Some(tau)) => (("mesh.delta_t", t), ("mesh.delta_tau", tau)),
            (Some(_), _, _) => {
                return Err(SieveError::KeyChoice {
                    keys: "mesh.delta, mesh.delta_t, mesh.delta_tau",
                    reason: "give either delta (equal spacings) or both delta_t and delta_tau",
                });
            }
            _ => {
                return Err(SieveError::KeyChoice {
                    keys: "mesh.delta, mesh.delta_t, mesh.delta_tau",
                    reason: "the mesh needs delta, or both delta_t and delta_tau",
                });
            }
        };
        for (key, d) in [t, tau] {
            if !(d.is_finite() && d > 1.0 && d <= MAX_DELTA) {
                return Err(SieveError::OutOfRange {
                    key,
                    value: d,
                    range: "(1, 10] particle diameters (at 1 or below the particles cannot pass)",
                });
            }
        }
        Ok((t.1, tau.1))
    }
}

/// The hold-up and the free surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flow {
    /// Mass hold-up m_t = ∫ν dY, eq. (6.23), in ρ_p σ per unit area, [1e-3, 100].
    pub m_t: f64,
    /// ν at the free surface where the integration starts (§6.4: ν₀ = 1e-6), (0, 1e-3].
    #[serde(default = "default_nu_top")]
    pub nu_top: f64,
}

fn default_nu_top() -> f64 {
    1e-6
}

/// The order of the solution (`solver.order`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Order {
    /// The quasi-steady state of §6.3.
    #[default]
    Zeroth,
    /// With the first-order corrections of §6.4 (the text uses them from about Δ = 1.2 on).
    First,
}

/// The name of a preset in a scene file.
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
    /// The solver preset.
    #[must_use]
    pub fn solve(self) -> Preset {
        match self {
            PresetName::Fast => Preset::Fast,
            PresetName::Default => Preset::Default,
            PresetName::Accurate => Preset::Accurate,
        }
    }

    /// The ODE rtol of the preset (atol = rtol; the hold-up integral's scaled by min(1, m_t)).
    #[must_use]
    pub fn rtol(self) -> f64 {
        match self {
            PresetName::Fast => 1e-6,
            PresetName::Default => 1e-9,
            PresetName::Accurate => 1e-12,
        }
    }
}

/// Solver settings; every field overrides the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// Accuracy preset.
    #[serde(default)]
    pub preset: PresetName,
    /// ODE relative (and absolute) tolerance, [1e-14, 1e-4].
    pub rtol: Option<f64>,
    /// Lowest free-surface temperature w_top searched, (0, w_top_max).
    #[serde(default = "default_w_min")]
    pub w_top_min: f64,
    /// Highest free-surface temperature w_top searched, (w_top_min, 1e4].
    #[serde(default = "default_w_max")]
    pub w_top_max: f64,
    /// Scan points (log-spaced), [8, 10000].
    pub scan_points: Option<usize>,
    /// Largest relative residual of the global energy balance and of hydrostatics of an
    /// accepted state, [1e-10, 1e-2].
    #[serde(default = "default_check_tol")]
    pub check_tolerance: f64,
    /// Overrides of the time march of a history.
    #[serde(default)]
    pub march: MarchSettings,
    /// The order of the solution: `zeroth` (the quasi-steady state of §6.3, the default) or
    /// `first` (with the corrections of §6.4: the corrected flow rate, height L and profiles).
    #[serde(default)]
    pub order: Order,
}

fn default_w_min() -> f64 {
    1e-60
}
fn default_w_max() -> f64 {
    1e3
}
fn default_check_tol() -> f64 {
    1e-5
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            preset: PresetName::Default,
            rtol: None,
            w_top_min: default_w_min(),
            w_top_max: default_w_max(),
            scan_points: None,
            check_tolerance: default_check_tol(),
            march: MarchSettings::default(),
            order: Order::Zeroth,
        }
    }
}

fn out_of_range(key: &'static str, value: f64, range: &'static str) -> SieveError {
    SieveError::OutOfRange { key, value, range }
}

impl Scene {
    /// Checks every value (the vibration is checked where the model builds it).
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] / [`SieveError::KeyChoice`] naming the first bad key.
    pub fn validate(&self) -> Result<(), SieveError> {
        let m = &self.material;
        for (key, v) in [("material.e", m.e), ("material.e_w", m.e_w)] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(out_of_range(key, v, "(0, 1]"));
            }
        }
        if !(m.nu_m.is_finite() && m.nu_m > 0.0 && m.nu_m <= 0.74) {
            return Err(out_of_range("material.nu_m", m.nu_m, "(0, 0.74]"));
        }
        self.mesh.spacings()?;
        let f = &self.flow;
        if !(f.m_t.is_finite() && (1e-3..=100.0).contains(&f.m_t)) {
            return Err(out_of_range("flow.m_t", f.m_t, "[1e-3, 100]"));
        }
        if !(f.nu_top.is_finite() && (1e-15..=1e-3).contains(&f.nu_top)) {
            return Err(out_of_range("flow.nu_top", f.nu_top, "[1e-15, 1e-3]"));
        }
        let s = &self.solver;
        if let Some(r) = s.rtol
            && !(r.is_finite() && (1e-14..=1e-4).contains(&r))
        {
            return Err(out_of_range("solver.rtol", r, "[1e-14, 1e-4]"));
        }
        if !(s.w_top_min.is_finite() && s.w_top_min > 0.0 && s.w_top_min < s.w_top_max) {
            return Err(out_of_range(
                "solver.w_top_min",
                s.w_top_min,
                "(0, solver.w_top_max)",
            ));
        }
        if !(s.w_top_max.is_finite() && s.w_top_max <= 1e4) {
            return Err(out_of_range(
                "solver.w_top_max",
                s.w_top_max,
                "(solver.w_top_min, 1e4]",
            ));
        }
        if let Some(n) = s.scan_points
            && !(8..=10_000).contains(&n)
        {
            return Err(out_of_range("solver.scan_points", n as f64, "[8, 10000]"));
        }
        if !(s.check_tolerance.is_finite() && (1e-10..=1e-2).contains(&s.check_tolerance)) {
            return Err(out_of_range(
                "solver.check_tolerance",
                s.check_tolerance,
                "[1e-10, 1e-2]",
            ));
        }
        let march = &s.march;
        if let Some(r) = march.rtol
            && !(r.is_finite() && (1e-12..=1e-2).contains(&r))
        {
            return Err(out_of_range("solver.march.rtol", r, "[1e-12, 1e-2]"));
        }
        if let Some(a) = march.atol
            && !(a.is_finite() && (0.0..=1e-2).contains(&a))
        {
            return Err(out_of_range("solver.march.atol", a, "[0, 1e-2]"));
        }
        if let Some(n) = march.max_steps
            && !(1..=1_000_000).contains(&n)
        {
            return Err(out_of_range("solver.march.max_steps", n as f64, "[1, 1000000]"));
        }
        if let Some(h) = &self.history {
            h.validate_ranges()?;
        }
        Ok(())
    }

    /// Checks the history against the scene's hold-up: `history.m_end` below `flow.m_t` and
    /// every `history.t_star` hold-up in (m_end, m_t). Not part of [`Scene::validate`],
    /// which every quasi-steady solve of a history calls at hold-ups below `flow.m_t`.
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] naming `history.m_end` or `history.t_star`.
    pub fn validate_history(&self) -> Result<(), SieveError> {
        let Some(h) = &self.history else {
            return Ok(());
        };
        h.validate_ranges()?;
        let m0 = self.flow.m_t;
        if h.m_end >= m0 {
            return Err(out_of_range(
                "history.m_end",
                h.m_end,
                "[1e-3, flow.m_t) (the history drains from flow.m_t)",
            ));
        }
        for &m in &h.t_star {
            if !(m > h.m_end && m < m0) {
                return Err(out_of_range(
                    "history.t_star",
                    m,
                    "(history.m_end, flow.m_t) (hold-ups the history passes)",
                ));
            }
        }
        Ok(())
    }

    /// The march settings of a history: the preset's (`MarchConfig::preset`) with the
    /// `[solver.march]` overrides.
    #[must_use]
    pub fn march_config(&self) -> MarchConfig {
        let m = &self.solver.march;
        let mut cfg = MarchConfig::preset(self.solver.preset.solve());
        if let Some(r) = m.rtol {
            cfg.rtol = r;
        }
        if let Some(a) = m.atol {
            cfg.atol = a;
        }
        if let Some(n) = m.max_steps {
            cfg.max_steps = n;
        }
        cfg
    }
}

impl HistorySettings {
    /// The ranges that do not depend on the hold-up: m_end in [1e-3, 100], each t* finite
    /// and positive, at most [`MAX_T_STAR`] of them (the order against m_end and m_t:
    /// [`Scene::validate_history`]).
    fn validate_ranges(&self) -> Result<(), SieveError> {
        if !(self.m_end.is_finite() && (1e-3..=100.0).contains(&self.m_end)) {
            return Err(out_of_range("history.m_end", self.m_end, "[1e-3, flow.m_t)"));
        }
        if self.t_star.len() > MAX_T_STAR {
            return Err(out_of_range(
                "history.t_star",
                self.t_star.len() as f64,
                "at most 100 hold-ups",
            ));
        }
        for &m in &self.t_star {
            if !(m.is_finite() && m > 0.0) {
                return Err(out_of_range(
                    "history.t_star",
                    m,
                    "(history.m_end, flow.m_t) (hold-ups the history passes)",
                ));
            }
        }
        Ok(())
    }
}
