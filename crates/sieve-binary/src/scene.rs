//! Binary scenes (Chapter 7): the two species, the mesh, the vibration, the two hold-ups and
//! the solver settings, with typed validation naming each scene key.
//!
//! Species A is the reference (lengths in σ_A, temperature in m_A gσ_A); B has diameter
//! σ_B = r σ_A and the same material density (the text's r³ mass ratio, §7.1). The text
//! takes B as the larger (r > 1); r < 1 is accepted too.

use boundary::spec::VibrationSpec;
use serde::{Deserialize, Serialize};
use solve::Preset;
use solve::march::MarchConfig;

use crate::BinaryError;

/// A binary mixture on a horizontal vibrating mesh (§7.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The two species.
    pub material: Material,
    /// The mesh.
    pub mesh: Mesh,
    /// The mesh's vibration (§3.3) in units of gσ_A; absent: none.
    #[serde(default)]
    pub vibration: VibrationSpec,
    /// The hold-ups on the mesh.
    pub flow: Flow,
    /// Solver settings.
    #[serde(default)]
    pub solver: SolverSettings,
    /// A sieving history from the scene's hold-ups (absent: the quasi-steady state there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<HistorySettings>,
}

/// A sieving history d(m_tA, m_tB)/dt = −(ṁ_A, ṁ_B) (eq. (7.42), integrated with error
/// control) from the scene's hold-ups to exactly one end: `m_end_a`, `m_end_b` or `t_end`;
/// with the times t* at which each species reaches each of its `t_star` hold-ups.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistorySettings {
    /// End when the hold-up of A falls to this, in [1e-4, flow.m_ta).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m_end_a: Option<f64>,
    /// End when the hold-up of B falls to this, in [1e-4, flow.m_tb).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m_end_b: Option<f64>,
    /// End at this time, in √(σ_A/g), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_end: Option<f64>,
    /// Hold-ups of A whose time is reported (at most 100), each in [1e-4, flow.m_ta).
    #[serde(default)]
    pub t_star_a: Vec<f64>,
    /// Hold-ups of B whose time is reported (at most 100), each in [1e-4, flow.m_tb).
    #[serde(default)]
    pub t_star_b: Vec<f64>,
}

impl HistorySettings {
    /// The end of the history.
    ///
    /// # Errors
    /// [`BinaryError::KeyChoice`] unless exactly one of `history.m_end_a`, `history.m_end_b`,
    /// `history.t_end` is given.
    pub fn end(&self) -> Result<crate::DrainEnd, BinaryError> {
        match (self.m_end_a, self.m_end_b, self.t_end) {
            (Some(m), None, None) => Ok(crate::DrainEnd::HoldupA(m)),
            (None, Some(m), None) => Ok(crate::DrainEnd::HoldupB(m)),
            (None, None, Some(t)) => Ok(crate::DrainEnd::Time(t)),
            _ => Err(BinaryError::KeyChoice {
                keys: "history.m_end_a, history.m_end_b, history.t_end",
                reason: "a history needs exactly one end: m_end_a, m_end_b or t_end".into(),
            }),
        }
    }
}

/// Overrides of the time march of a history (`[solver.march]`); absent keys take the
/// preset's values (`solve::march::MarchConfig::preset`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarchSettings {
    /// Relative tolerance on m_tA(t), m_tB(t), [1e-12, 1e-2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute tolerance, [0, 1e-2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Bound on the march's attempted steps, [1, 1000000].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<usize>,
}

/// The species: smooth inelastic spheres A and B (§7.1). Restitution between particles of
/// the same species e_AA, e_BB; between species e_AB (default (e_AA + e_BB)/2); with the mesh
/// e_Aw, e_Bw (default e_AA, e_BB: the text's choice, §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Size ratio r = σ_B/σ_A, [0.1, 10].
    pub r: f64,
    /// e_AA, (0, 1].
    pub e_aa: f64,
    /// e_BB, (0, 1].
    pub e_bb: f64,
    /// e_AB, (0, 1]; absent: (e_AA + e_BB)/2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub e_ab: Option<f64>,
    /// e_Aw, (0, 1]; absent: e_AA.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub e_aw: Option<f64>,
    /// e_Bw, (0, 1]; absent: e_BB.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub e_bw: Option<f64>,
}

impl Material {
    /// (e_AA, e_AB, e_BB, e_Aw, e_Bw) with the defaults filled in.
    #[must_use]
    pub fn restitutions(&self) -> [f64; 5] {
        let e_ab = self.e_ab.unwrap_or(0.5 * (self.e_aa + self.e_bb));
        [
            self.e_aa,
            e_ab,
            self.e_bb,
            self.e_aw.unwrap_or(self.e_aa),
            self.e_bw.unwrap_or(self.e_bb),
        ]
    }
}

/// The mesh: equal spacings S in both fibre directions (7.43), given as Δ_A = S/σ_A or
/// Δ_B = S/σ_B (7.44); both may be given if they agree, Δ_B = Δ_A/r (7.45). A species passes
/// where its Δ > 1; Δ ≤ 1 makes the mesh impenetrable to it (§7.4).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Δ_A = S/σ_A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_a: Option<f64>,
    /// Δ_B = S/σ_B.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_b: Option<f64>,
}

/// The smallest and largest Δ_A accepted (fibres closer than a tenth of a particle, or
/// spacings beyond the small-hole regime of §7.5, are outside the model).
pub const DELTA_RANGE: (f64, f64) = (0.1, 10.0);

impl Mesh {
    /// Δ_A for size ratio r.
    ///
    /// # Errors
    /// [`BinaryError::KeyChoice`] for neither key, or two that contradict (7.45);
    /// [`BinaryError::OutOfRange`] naming the key.
    pub fn delta_a(&self, r: f64) -> Result<f64, BinaryError> {
        let d = match (self.delta_a, self.delta_b) {
            (Some(a), None) => ("mesh.delta_a", a),
            (None, Some(b)) => ("mesh.delta_b", b * r),
            (Some(a), Some(b)) => {
                if !(a.is_finite() && b.is_finite()) || (a - b * r).abs() > 1e-9 * a.abs() {
                    return Err(BinaryError::KeyChoice {
                        keys: "mesh.delta_a, mesh.delta_b, material.r",
                        reason: format!(
                            "one mesh has delta_B = delta_A/r (7.45): delta_a = {a} and r = {r} give delta_b = {}, not {b}{}",
                            a / r,
                            if (a > 1.0) != (b > 1.0) {
                                " (the two would disagree on which species can pass)"
                            } else {
                                ""
                            }
                        ),
                    });
                }
                ("mesh.delta_a", a)
            }
            (None, None) => {
                return Err(BinaryError::KeyChoice {
                    keys: "mesh.delta_a, mesh.delta_b",
                    reason: "the mesh needs delta_a (S/sigma_A) or delta_b (S/sigma_B)".into(),
                });
            }
        };
        let (key, v) = d;
        if !(v.is_finite() && (DELTA_RANGE.0..=DELTA_RANGE.1).contains(&v)) {
            return Err(BinaryError::OutOfRange {
                key,
                value: if key == "mesh.delta_b" { v / r } else { v },
                range: "delta_A = S/sigma_A in [0.1, 10]",
            });
        }
        Ok(v)
    }
}

/// The hold-ups and the free surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flow {
    /// Mass hold-up of A, m_tA = ∫ν_A dY (7.24), in ρ_p σ_A per unit area, [1e-4, 100].
    pub m_ta: f64,
    /// Mass hold-up of B, m_tB = ∫ν_B dY, [1e-4, 100].
    pub m_tb: f64,
    /// The mixture's ν at the free surface where the integration starts, [1e-15, 1e-3].
    #[serde(default = "default_nu_top")]
    pub nu_top: f64,
}

fn default_nu_top() -> f64 {
    1e-6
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

    /// The ODE rtol of the preset (atol = rtol).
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Lowest free-surface w_top = √T_top searched, (0, w_top_max).
    #[serde(default = "default_w_min")]
    pub w_top_min: f64,
    /// Highest free-surface w_top searched, (w_top_min, 1e4].
    #[serde(default = "default_w_max")]
    pub w_top_max: f64,
    /// Largest |ln(ν_B/ν_A)| at the free surface searched, [1, 200].
    #[serde(default = "default_ratio_max")]
    pub ln_ratio_max: f64,
    /// Scan points (log-spaced in w_top) of each search in w_top, [8, 10000].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scan_points: Option<usize>,
    /// Largest relative residual of hydrostatics and of the hold-ups of an accepted state,
    /// [1e-10, 1e-2].
    #[serde(default = "default_check_tol")]
    pub check_tolerance: f64,
    /// Overrides of the time march of a history.
    #[serde(default)]
    pub march: MarchSettings,
}

fn default_w_min() -> f64 {
    1e-4
}
fn default_w_max() -> f64 {
    1e2
}
fn default_ratio_max() -> f64 {
    60.0
}
fn default_check_tol() -> f64 {
    1e-6
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            preset: PresetName::Default,
            rtol: None,
            w_top_min: default_w_min(),
            w_top_max: default_w_max(),
            ln_ratio_max: default_ratio_max(),
            scan_points: None,
            check_tolerance: default_check_tol(),
            march: MarchSettings::default(),
        }
    }
}

fn out_of_range(key: &'static str, value: f64, range: &'static str) -> BinaryError {
    BinaryError::OutOfRange { key, value, range }
}

impl Scene {
    /// Checks every value (the vibration is checked where the model builds it).
    ///
    /// # Errors
    /// [`BinaryError::OutOfRange`] / [`BinaryError::KeyChoice`] naming the first bad key.
    pub fn validate(&self) -> Result<(), BinaryError> {
        let m = &self.material;
        if !(m.r.is_finite() && (0.1..=10.0).contains(&m.r)) {
            return Err(out_of_range("material.r", m.r, "[0.1, 10]"));
        }
        let opt = |v: Option<f64>| v.unwrap_or(0.5);
        for (key, v) in [
            ("material.e_aa", m.e_aa),
            ("material.e_bb", m.e_bb),
            ("material.e_ab", opt(m.e_ab)),
            ("material.e_aw", opt(m.e_aw)),
            ("material.e_bw", opt(m.e_bw)),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(out_of_range(key, v, "(0, 1]"));
            }
        }
        self.mesh.delta_a(m.r)?;
        let f = &self.flow;
        for (key, v) in [("flow.m_ta", f.m_ta), ("flow.m_tb", f.m_tb)] {
            if !(v.is_finite() && (1e-4..=100.0).contains(&v)) {
                return Err(out_of_range(
                    key,
                    v,
                    "[1e-4, 100] (for one species alone, use a monosized sieve scene)",
                ));
            }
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
        if !(s.ln_ratio_max.is_finite() && (1.0..=200.0).contains(&s.ln_ratio_max)) {
            return Err(out_of_range("solver.ln_ratio_max", s.ln_ratio_max, "[1, 200]"));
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
            h.end()?;
        }
        Ok(())
    }

    /// The march settings of a history: the preset's with the `[solver.march]` overrides.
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
