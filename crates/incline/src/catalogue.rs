//! The reference scenes of Chapter 4, built in one place: the figures (`granbc::figures`), the
//! tests, the benchmarks and `cargo xtask workprec` take their scenes from here, and the CLI
//! tests check that every `examples/*.toml` equals the catalogue scene of [`examples`].
//!
//! Every constructor goes through [`Scene::simple`] and plain field edits, so a change of the
//! scene's layout is local to this file. Each names the figure or section it reproduces; the
//! solver settings are the defaults (a figure that narrows its w_top scan for speed does so on
//! the scene it gets from here).
//!
//! Two spellings of π/6 (and of π/3) are in use and are kept apart so that no committed result
//! changes: [`THETA`] = `FRAC_PI_6` (correctly rounded) in Figs. 4.2–4.9, the benchmarks, the
//! tests and the work-precision tables, and [`PI_6_QUOTIENT`] = `PI / 6.0`, one ulp below, in
//! Figs. 4.10–4.15 and every example file (which writes `0.5235987755982988`); likewise
//! [`PI_3_QUOTIENT`] = `PI / 3.0` in Figs. 4.16, 4.17 and their example, `FRAC_PI_3` in the
//! tests. Unifying them is a regeneration of the figures on one side.

use crate::Scene;
use crate::scene::StatisticalVibration;
use std::f64::consts::{FRAC_PI_6, PI};

/// e = e_w of every Chapter 4 figure except Fig. 4.7 (which varies it).
pub const E: f64 = 0.9;
/// Bumpiness θ = π/6 (σ/d = 1) as `FRAC_PI_6`: Figs. 4.2–4.9, benchmarks, tests, work-precision.
pub const THETA: f64 = FRAC_PI_6;
/// θ = π/6 as `PI / 6.0` (one ulp below [`THETA`]): Figs. 4.10–4.15 and the example files.
pub const PI_6_QUOTIENT: f64 = PI / 6.0;
/// θ = π/3 as `PI / 3.0` (one ulp below `FRAC_PI_3`): Figs. 4.16, 4.17 and their example.
pub const PI_3_QUOTIENT: f64 = PI / 3.0;
/// Vibrational energy α of the horizontal beds, Figs. 4.2–4.5 (§4.4).
pub const BED_ALPHA: f64 = 2.0;
/// Hold-up of the horizontal beds of Figs. 4.3–4.5 (and the middle bed of Fig. 4.2).
pub const BED_M_T: f64 = 5.0;
/// Inclination (degrees) of Figs. 4.8–4.13 (§4.5).
pub const PHI_DEG: f64 = 13.5;
/// Hold-up of Figs. 4.9–4.15: the three steady flows of Fig. 4.9 at α = 0.
pub const M_T: f64 = 6.6;
/// Hold-up of the uphill flows of Figs. 4.16, 4.17.
pub const UPHILL_M_T: f64 = 6.77;

/// Chapter 4's two-dimensional vibration at total energy α (3.39): V_t² = 3 − V_n², V_τ² = 0
/// (3.40)–(3.41), with the phase ζ between tangential and normal motion (b₁₂ = V_tV_n cos ζ,
/// text after (4.20)) or, with `None`, b₁₂ = 0.
pub fn vibration(alpha: f64, vn2: f64, zeta_deg: Option<f64>) -> StatisticalVibration {
    StatisticalVibration {
        alpha,
        vt2: 3.0 - vn2,
        vn2,
        vtau2: 0.0,
        zeta_deg,
        ..StatisticalVibration::default()
    }
}

/// A horizontal bed (φ = 0, §4.4) of hold-up `m_t` on a base of bumpiness `theta`, e = e_w =
/// [`E`]: Figs. 4.2–4.5.
pub fn bed(theta: f64, vibration: StatisticalVibration, m_t: f64) -> Scene {
    Scene::simple(E, E, theta, vibration, 0.0, m_t)
}

/// Fig. 4.2: the horizontal bed of hold-up `m_t` (2.5, 5, 10, 20 in the figure) vibrated
/// normally, α = 2, V_n² = 3 (V_t² = V_τ² = 0), θ = π/6. With `m_t` = [`BED_M_T`] it is also the
/// horizontal-bed benchmark and work-precision scene.
pub fn fig4_2_bed(m_t: f64) -> Scene {
    bed(THETA, vibration(BED_ALPHA, 3.0, None), m_t)
}

/// A non-vibrating (α = 0) incline of bumpiness `theta` at φ = `phi_deg` with hold-up `m_t`,
/// e = e_w = [`E`] (§4.5, Figs. 4.8, 4.9).
pub fn alpha0_incline(theta: f64, phi_deg: f64, m_t: f64) -> Scene {
    Scene::simple(E, E, theta, StatisticalVibration::default(), phi_deg, m_t)
}

/// Fig. 4.9: the α = 0 incline at θ = [`THETA`], φ = 13.5°, m_t = 6.6, which has three steady
/// flows.
pub fn fig4_9_three_flows() -> Scene {
    alpha0_incline(THETA, PHI_DEG, M_T)
}

/// A non-vibrating (α = 0) incline with the free-surface temperature `w_top` prescribed and the
/// hold-up an output (the modified procedure of §4.5): bumpiness `theta`, e = e_w = `e`,
/// inclination `phi_deg`. The cold flows of the steady range, Figs. 4.6, 4.7.
pub fn free_surface(theta: f64, e: f64, phi_deg: f64, w_top: f64) -> Scene {
    let mut s = Scene::simple(e, e, theta, StatisticalVibration::default(), phi_deg, 1.0);
    s.flow.m_t = None;
    s.flow.w_top = Some(w_top);
    s
}

/// Fig. 4.8: the α = 0 incline at φ = 13.5°, θ = π/6 with free-surface temperature `w_top`.
pub fn fig4_8_free_surface(w_top: f64) -> Scene {
    free_surface(THETA, E, PHI_DEG, w_top)
}

/// A vibrating incline (§4.5, Figs. 4.10–4.17): bumpiness `theta`, inclination `phi_deg`,
/// hold-up `m_t`, e = e_w = [`E`].
pub fn vibrating_incline(theta: f64, vibration: StatisticalVibration, phi_deg: f64, m_t: f64) -> Scene {
    Scene::simple(E, E, theta, vibration, phi_deg, m_t)
}

/// Figs. 4.16, 4.17: α = 2, V_t² = V_n² = 1.5, V_τ² = 0, ζ = 180° (b₁₂ = −1.5), the vibration
/// that drives the flow uphill.
pub fn fig4_16_vibration() -> StatisticalVibration {
    vibration(2.0, 1.5, Some(180.0))
}

/// Figs. 4.16, 4.17: the uphill flow at φ = `phi_deg`, θ = [`PI_3_QUOTIENT`], m_t = 6.77.
pub fn fig4_16_uphill(phi_deg: f64) -> Scene {
    vibrating_incline(PI_3_QUOTIENT, fig4_16_vibration(), phi_deg, UPHILL_M_T)
}

/// The anisotropic vibration of the solve benchmark and work-precision tables: α = 1,
/// V_t² = V_n² = 1.5, V_τ² = 0, b₁₂ = 0.75 (ζ = 60°), so b₁₂ ≠ 0 and B₂₃ = 0.
pub fn anisotropic_vibration() -> StatisticalVibration {
    StatisticalVibration {
        b12: 0.75,
        ..vibration(1.0, 1.5, None)
    }
}

/// The benchmark's vibrating incline: [`anisotropic_vibration`] at θ = π/6, φ = 13.5°,
/// m_t = 6.6 (one steady flow).
pub fn anisotropic_incline() -> Scene {
    vibrating_incline(THETA, anisotropic_vibration(), PHI_DEG, M_T)
}

/// The scene of each example file `examples/<stem>.toml`, by stem: the base scene of the sweeps
/// the file's comments give (checked by the CLI tests). The files write π/6 as
/// [`PI_6_QUOTIENT`], so the Figs. 4.2–4.9 examples are those figures' families one ulp in θ
/// from the figures' [`THETA`] (module docs).
pub fn examples() -> Vec<(&'static str, Scene)> {
    let th = PI_6_QUOTIENT;
    let bed_at = |vn2, zeta| bed(th, vibration(BED_ALPHA, vn2, zeta), BED_M_T);
    let incline_at = |alpha, vn2, phi| vibrating_incline(th, vibration(alpha, vn2, None), phi, M_T);
    vec![
        ("fig4_02_bed_holdup", bed_at(3.0, None)),
        ("fig4_03_bed_normal_fraction", bed_at(1.0, None)),
        ("fig4_04_bed_bumpiness", bed_at(1.5, None)),
        ("fig4_05_bed_slip", bed_at(1.5, Some(0.0))),
        ("fig4_06_incline_range_theta", free_surface(th, E, 10.0, 0.3)),
        ("fig4_08_incline_free_surface", free_surface(th, E, PHI_DEG, 0.3)),
        ("fig4_09_three_flows", alpha0_incline(th, PHI_DEG, M_T)),
        ("fig4_10_incline_alpha", incline_at(1.0, 3.0, PHI_DEG)),
        ("fig4_12_incline_normal_fraction", incline_at(1.0, 2.0, PHI_DEG)),
        ("fig4_14_incline_alpha_phi", incline_at(1.0, 3.0, 14.0)),
        ("fig4_15_incline_normal_fraction_phi", incline_at(1.0, 2.0, 14.0)),
        ("fig4_16_phase_180", fig4_16_uphill(2.12)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_3;

    /// The catalogue's families reproduce the hand-written scenes they replaced, field for field.
    #[test]
    fn families_equal_the_scenes_they_replaced() {
        let normal = StatisticalVibration {
            alpha: 2.0,
            vt2: 0.0,
            vn2: 3.0,
            vtau2: 0.0,
            ..Default::default()
        };
        assert_eq!(
            fig4_2_bed(5.0),
            Scene::simple(0.9, 0.9, FRAC_PI_6, normal, 0.0, 5.0)
        );
        let uphill = StatisticalVibration {
            alpha: 2.0,
            vt2: 1.5,
            vn2: 1.5,
            vtau2: 0.0,
            zeta_deg: Some(180.0),
            ..Default::default()
        };
        assert_eq!(
            fig4_16_uphill(7.73),
            Scene::simple(0.9, 0.9, PI / 3.0, uphill, 7.73, 6.77)
        );
        assert_ne!(
            PI_3_QUOTIENT, FRAC_PI_3,
            "the two spellings of pi/3 differ (module docs)"
        );
        assert_ne!(
            PI_6_QUOTIENT, THETA,
            "the two spellings of pi/6 differ (module docs)"
        );
        let aniso = StatisticalVibration {
            alpha: 1.0,
            vt2: 1.5,
            vn2: 1.5,
            vtau2: 0.0,
            b12: 0.75,
            ..Default::default()
        };
        assert_eq!(
            anisotropic_incline(),
            Scene::simple(0.9, 0.9, FRAC_PI_6, aniso, 13.5, 6.6)
        );
        let free = fig4_8_free_surface(0.25);
        assert_eq!((free.flow.m_t, free.flow.w_top), (None, Some(0.25)));
    }

    /// Every example scene validates, and the stems are distinct.
    #[test]
    fn examples_validate() {
        let ex = examples();
        for (stem, scene) in &ex {
            scene.validate().unwrap_or_else(|e| panic!("{stem}: {e}"));
        }
        let mut stems: Vec<_> = ex.iter().map(|e| e.0).collect();
        stems.sort_unstable();
        stems.dedup();
        assert_eq!(stems.len(), ex.len());
    }
}
