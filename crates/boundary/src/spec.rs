//! The serde form of a vibration, §3.3: what a scene file says about the boundary's motion,
//! and [`VibrationSpec::to_vibration`], which validates it and builds the [`Vibration`].
//!
//! # The scene key `vibration`
//! Every application keeps its spec at the top-level scene key `vibration`, so every error
//! names a full dotted scene key: `vibration.statistical.alpha`,
//! `vibration.harmonic.t.amplitude`, …. In TOML:
//!
//! ```toml
//! [vibration.statistical]
//! alpha = 2.0      # α (3.39)
//! vt2 = 1.5        # V_t², V_n², V_τ² (3.40), sum 3 (3.41); default 1 each
//! vn2 = 1.5
//! vtau2 = 0.0
//! zeta_deg = 180.0 # or b12 (default 0); b13, b23 default 0
//! ```
//!
//! or `[vibration.harmonic]` with `omega`, `sigma`, `g` and the tables `[vibration.harmonic.t]`,
//! `.n`, `.tau` (`amplitude`, `multiple` (default 1), `phase_deg` (default 0)). Unknown keys are
//! refused. Rules that only one application imposes (Chapter 4's B₂₃ = 0) stay with it.

use serde::{Deserialize, Serialize};

use crate::BoundaryError;
use crate::vibration::{Harmonic, HarmonicAxis, Vibration, VibrationStats};

/// A vibration spec that cannot be built, with the dotted scene key it names.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    /// A value outside its allowed range.
    #[error("scene key `{key}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The dotted scene key (`vibration.statistical.vn2`, …).
        key: &'static str,
        /// Rejected value.
        value: f64,
        /// Allowed range.
        range: &'static str,
    },
    /// Keys that exclude each other.
    #[error("scene keys {keys}: {reason}")]
    KeyChoice {
        /// The keys involved.
        keys: &'static str,
        /// What to give instead.
        reason: &'static str,
    },
    /// The second moment B is not positive semidefinite (|b_ij| above √(V_i² V_j²)).
    #[error(
        "scene keys vibration.statistical.b12, b13, b23 (or zeta_deg): the second moment B is not positive semidefinite (smallest principal minor {min_minor:e}); |b_ij| must not exceed sqrt(V_i^2 V_j^2)"
    )]
    NotPositiveSemidefinite {
        /// The smallest principal minor of B.
        min_minor: f64,
    },
    /// Any other error of the vibration constructors.
    #[error(transparent)]
    Boundary(BoundaryError),
}

impl SpecError {
    /// The dotted scene key (or keys) the error names.
    pub fn key(&self) -> &'static str {
        match self {
            SpecError::OutOfRange { key, .. } => key,
            SpecError::KeyChoice { keys, .. } => keys,
            SpecError::NotPositiveSemidefinite { .. } => "vibration.statistical.b12",
            SpecError::Boundary(_) => "vibration",
        }
    }
}

/// The vibration of a boundary (§3.3): statistically or as harmonic motion of the three axes.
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
        VibrationSpec::Statistical(StatisticalVibration::default())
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
    /// b₂₃ = B₂₃/V².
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
    /// No vibration (α = 0), isotropic fractions, no off-diagonal terms.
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

impl StatisticalVibration {
    /// b₁₂: `b12`, or V_tV_n cos ζ with `zeta_deg` (text after (4.20)).
    ///
    /// # Errors
    /// [`SpecError::KeyChoice`] with both `b12` ≠ 0 and `zeta_deg`; [`SpecError::OutOfRange`]
    /// (`vibration.statistical.zeta_deg`) for a non-finite phase.
    pub fn b12(&self) -> Result<f64, SpecError> {
        match self.zeta_deg {
            Some(z) => {
                if self.b12 != 0.0 {
                    return Err(SpecError::KeyChoice {
                        keys: "vibration.statistical.b12, vibration.statistical.zeta_deg",
                        reason: "give at most one (b12 = V_t V_n cos zeta)",
                    });
                }
                if !z.is_finite() {
                    return Err(SpecError::OutOfRange {
                        key: "vibration.statistical.zeta_deg",
                        value: z,
                        range: "finite",
                    });
                }
                // Negative fractions are refused by the constructor; clamp only so that the
                // error reported is that one, not a NaN here.
                Ok((self.vt2.max(0.0) * self.vn2.max(0.0)).sqrt() * z.to_radians().cos())
            }
            None => Ok(self.b12),
        }
    }

    /// The boundary layer's statistics (with b₁₂ from [`Self::b12`]).
    ///
    /// # Errors
    /// As [`Self::b12`].
    pub fn stats(&self) -> Result<VibrationStats, SpecError> {
        Ok(VibrationStats {
            alpha: self.alpha,
            vt2: self.vt2,
            vn2: self.vn2,
            vtau2: self.vtau2,
            b12: self.b12()?,
            b13: self.b13,
            b23: self.b23,
        })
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

impl AxisMotion {
    /// The boundary layer's axis (phase in radians).
    pub fn axis(&self) -> HarmonicAxis {
        HarmonicAxis {
            amplitude: self.amplitude,
            multiple: self.multiple,
            phase: self.phase_deg.to_radians(),
        }
    }
}

impl HarmonicVibration {
    /// The boundary layer's harmonic motion.
    pub fn harmonic(&self) -> Harmonic {
        Harmonic {
            axes: [self.t.axis(), self.n.axis(), self.tau.axis()],
            omega: self.omega,
            sigma: self.sigma,
            g: self.g,
        }
    }
}

impl VibrationSpec {
    /// Validates the spec and builds the vibration ([`Vibration::from_statistics`] or
    /// [`Vibration::from_harmonic`]).
    ///
    /// # Errors
    /// Every error names its scene key (module docs): [`SpecError::OutOfRange`] with the
    /// constructor's range, [`SpecError::KeyChoice`] (`b12` with `zeta_deg`),
    /// [`SpecError::NotPositiveSemidefinite`].
    pub fn to_vibration(&self) -> Result<Vibration, SpecError> {
        match self {
            VibrationSpec::Statistical(v) => {
                Vibration::from_statistics(v.stats()?).map_err(|e| key_error(e, None))
            }
            VibrationSpec::Harmonic(h) => {
                // The constructor names a zero multiple "n_i" without its axis: name it here.
                for (key, a) in [
                    ("vibration.harmonic.t.multiple", &h.t),
                    ("vibration.harmonic.n.multiple", &h.n),
                    ("vibration.harmonic.tau.multiple", &h.tau),
                ] {
                    if a.multiple == 0 {
                        return Err(SpecError::OutOfRange {
                            key,
                            value: 0.0,
                            range: "integers >= 1",
                        });
                    }
                }
                Vibration::from_harmonic(h.harmonic()).map_err(|e| key_error(e, Some(h)))
            }
        }
    }
}

/// A vibration constructor's error with the scene key of the parameter it names (the
/// boundary layer names parameters as the dissertation does).
fn key_error(e: BoundaryError, harmonic: Option<&HarmonicVibration>) -> SpecError {
    match e {
        BoundaryError::OutOfRange { name, value, range } => {
            let key = match name {
                "alpha" => "vibration.statistical.alpha",
                "V_t^2" => "vibration.statistical.vt2",
                "V_n^2" => "vibration.statistical.vn2",
                "V_tau^2" => "vibration.statistical.vtau2",
                "b12" => "vibration.statistical.b12",
                "b13" => "vibration.statistical.b13",
                "b23" => "vibration.statistical.b23",
                "omega" => "vibration.harmonic.omega",
                "sigma" => "vibration.harmonic.sigma",
                "g" => "vibration.harmonic.g",
                "A_1" => "vibration.harmonic.t.amplitude",
                "A_2" => "vibration.harmonic.n.amplitude",
                "A_3" => "vibration.harmonic.tau.amplitude",
                "zeta_1" => "vibration.harmonic.t.phase_deg",
                "zeta_2" => "vibration.harmonic.n.phase_deg",
                "zeta_3" => "vibration.harmonic.tau.phase_deg",
                "n_i" => "vibration.harmonic.*.multiple",
                _ => "vibration",
            };
            // The constructor sees phases in radians; report the degrees the scene gave.
            let value = match (name, harmonic) {
                ("zeta_1", Some(h)) => h.t.phase_deg,
                ("zeta_2", Some(h)) => h.n.phase_deg,
                ("zeta_3", Some(h)) => h.tau.phase_deg,
                _ => value,
            };
            SpecError::OutOfRange { key, value, range }
        }
        BoundaryError::FractionSum { sum } => SpecError::OutOfRange {
            key: "vibration.statistical.vt2 + vn2 + vtau2",
            value: sum,
            range: "{3} (eq. (3.41))",
        },
        BoundaryError::NotPositiveSemidefinite { min_minor } => {
            SpecError::NotPositiveSemidefinite { min_minor }
        }
        other => SpecError::Boundary(other),
    }
}
