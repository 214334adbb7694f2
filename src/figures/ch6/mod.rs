//! Chapter 6 figures that the zeroth-order (quasi-steady) solution of §6.3 defines, by meaning:
//! [`rates`] (Figs. 6.4, 6.8, 6.15: ṁ against the hold-up m_t), [`histories`] (Figs. 6.5, 6.6,
//! 6.9, 6.10, 6.16, 6.19: draining histories m_t(t), ṁ(t) and the times t* to reach a
//! hold-up), [`optimum`] (Figs. 6.11–6.13, 6.17: α_opt, the optimum V_n² and the optimal
//! drain) and [`directions`] (Figs. 6.18, 6.22: ṁ against α by direction of vibration). This
//! module holds the chapter's list and what they share: scenes, grids, warm-started rate
//! curves, histories with their t*, and the table helpers.
//!
//! The profile figures 6.1–6.3, 6.7, 6.14, 6.20 and 6.21 ([`profiles`]) show the *corrected*
//! (first-order, §6.4) profiles of ν, w and u (Figs 6.1, 6.2 beside the zeroth order).
//!
//! Every state comes from `sieve_mono` (each already accepted by hydrostatics, the global
//! energy balance and the free-surface condition, `Model::solve`); each figure records the
//! largest residuals of its states and the number of quasi-steady solves it spent. Histories
//! are `Model::drain` (error-controlled `solve::march`) with the t* of each tabulated hold-up
//! located as an event, so a history's m_t(t) is tabulated at exact hold-ups.
//!
//! Each figure is [`Compute::ByFidelity`]: [`Fidelity::Quick`] uses fewer points and a looser
//! march (and optimizer), [`Fidelity::Full`] the committed grids.

// `!(x <= bound)` is deliberate throughout: a NaN must fail a check, which `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod directions;
mod histories;
mod optimum;
mod profiles;
mod rates;

use super::{Compute, Fidelity, Figure, FigureError, PlotSpec};
use boundary::spec::{StatisticalVibration, VibrationSpec};
use sieve_mono::scene::{Flow, Material, Mesh, SolverSettings};
use sieve_mono::{DrainHistory, HistoryStop, Model, QuasiSteady, Scene, SieveError};
use solve::Preset;
use solve::march::MarchConfig;
use solve::minimize::MinimizeConfig;

pub(super) fn figures() -> Vec<Figure> {
    let fig = |id, caption, compute, check| Figure {
        id,
        group: "ch6",
        caption,
        compute: Compute::ByFidelity(compute),
        check,
    };
    vec![
        fig(
            "fig6_1",
            "Figure 6.1: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             spacings Delta = 1.05, 1.1, 1.15 when alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_t = 4, and \
             e = e_w = .9. Ours: corrected (first-order) profiles beside the zeroth-order ones (nu0, w0, u0), \
             each corrected profile to its corrected height L (L and the zeroth-order depth beta in the \
             parameters); the plot shows nu against Y.",
            profiles::fig6_1,
            profiles::check_fig6_1,
        ),
        fig(
            "fig6_2",
            "Figure 6.2: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             spacings Delta = 1.2, 1.25, 1.3 when alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_t = 4, and \
             e = e_w = .9. Ours: corrected (first-order) profiles beside the zeroth-order ones (nu0, w0, u0), \
             each corrected profile to its corrected height L (L and the zeroth-order depth beta in the \
             parameters); the plot shows nu against Y.",
            profiles::fig6_2,
            profiles::check_fig6_2,
        ),
        fig(
            "fig6_3",
            "Figure 6.3: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             mass hold-up m_t = 2, 4, 8, 12, 16 when alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, Delta = 1.1, and \
             e = e_w = .9. Ours: corrected (first-order) profiles to the corrected height L (in the \
             parameters) for m_t = 2, 4; for m_t = 8, 12, 16 sieve-mono finds no first-order solution (the \
             corrected pressure does not vanish below the free surface) and the curves are zeroth order \
             (u = u_1, to the depth beta); the plot shows nu against Y.",
            profiles::fig6_3,
            profiles::check_fig6_3,
        ),
        fig(
            "fig6_4",
            "Figure 6.4: The variation of mass flow rate m_dot with mass hold-up m_t for spacings Delta = 1.05, \
             1.1, 1.15 when m_t(t=0) = 20, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and e = e_w = .9. Ours: the \
             zeroth-order (quasi-steady) rate (6.34) of the effusion law.",
            rates::fig6_4,
            rates::check_fig6_4,
        ),
        fig(
            "fig6_5",
            "Figure 6.5: The variation of mass hold-up m_t and mass flow rate m_dot with time t for spacings \
             Delta = 1.05, 1.1, 1.15 when m_t(t=0) = 20, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and \
             e = e_w = .9. Ours: error-controlled march (not the Euler step of (6.35)); the plot shows m_t(t), \
             m_dot(t) is in the table; each curve is tabulated at the times it reaches m_t = 19, 18, ..., 2.",
            histories::fig6_5,
            histories::check_fig6_5,
        ),
        fig(
            "fig6_6",
            "Figure 6.6: The variation of time t* to reach a prescribed m_t with spacing Delta for mass hold-up \
             m_t = 2, 4, 8, 12, 16 when m_t(t = 0) = 20, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and \
             e = e_w = .9.",
            histories::fig6_6,
            histories::check_fig6_6,
        ),
        fig(
            "fig6_7",
            "Figure 6.7: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             vibrational energy alpha = 1, 2, 3 when V_n^2 = V_t^2 = V_tau^2 = 1, m_t = 4, Delta = 1.1, and \
             e = e_w = .9. Ours: Delta = 1.1 (the caption; the text says Delta = 1 once, at which nothing \
             passes); corrected profiles to L for alpha = 1, 2, 3 (for alpha = 3 the first-order \
             secant starts from the energy condition imposed at beta, which predicts T1(0)); the plot \
             shows nu against Y.",
            profiles::fig6_7,
            profiles::check_fig6_7,
        ),
        fig(
            "fig6_8",
            "Figure 6.8: The variation of mass flow rate m_dot with mass hold-up m_t for vibrational energy \
             alpha = 1, 2, 3 when V_n^2 = V_t^2 = V_tau^2 = 1, m_t(t = 0) = 20, Delta = 1.1 and e = e_w = .9. \
             Ours: the hold-up below which alpha = 3 flows slower than alpha = 1 is in the parameters.",
            rates::fig6_8,
            rates::check_fig6_8,
        ),
        fig(
            "fig6_9",
            "Figure 6.9: The variation of mass hold-up m_t and mass flow rate m_dot with time t for vibrational \
             energy alpha = 1, 2, 3 when V_n^2 = V_t^2 = V_tau^2 = 1, m_t(t = 0) = 20, Delta = 1.1, and \
             e = e_w = .9. Ours: the plot shows m_t(t). NOT reproduced: the text says alpha = 2 reaches m_t = 2 \
             first; in our model alpha = 3 does (its flow rate falls below alpha = 2's only below m_t of about \
             2-3, too late to lose its lead); our t*(2) are in the parameters (docs/validation.md, Chapter 6).",
            histories::fig6_9,
            histories::check_fig6_9,
        ),
        fig(
            "fig6_10",
            "Figure 6.10: The variation of time t* to reach a prescribed m_t with vibrational energy alpha for \
             mass hold-up m_t = 2, 4, 8, 12, 16 when m_t(t = 0) = 20, V_n^2 = V_t^2 = V_tau^2 = 1, Delta = 1.1 \
             and e = e_w = .9.",
            histories::fig6_10,
            histories::check_fig6_10,
        ),
        fig(
            "fig6_11",
            "Figure 6.11: The variation of mass flow rate m_dot with vibrational energy alpha for mass hold-up \
             m_t = 4, 8, 12, 16, 20 when V_n^2 = V_t^2 = V_tau^2 = 1, Delta = 1.1, and e = e_w = .9. Ours: also \
             m_t = 2 (the text names 20 to 2); each curve's optimum alpha_opt (the text's dots) is a row of its \
             own, marked by the column opt_of_m_t.",
            optimum::fig6_11,
            optimum::check_fig6_11,
        ),
        fig(
            "fig6_12",
            "Figure 6.12: The variation of optimum vibrational energy alpha_opt with mass hold-up m_t (left \
             panel) and with time t (right panel) for normal (V_n^2 = 3), tangential (V_t^2 = 3) and isotropic \
             (V_n^2 = V_t^2 = V_tau^2 = 1) vibration, m_t from 20 to 2, Delta = 1.1, e = e_w = .9. Ours: the plot \
             shows the left panel; the times t at which the optimal drain (alpha = alpha_opt(m_t) at every \
             instant) reaches each m_t are in the table.",
            optimum::fig6_12,
            optimum::check_fig6_12,
        ),
        fig(
            "fig6_13",
            "Figure 6.13: m_dot against m_t (left) and m_t against t (right) for alpha = 1, 2, 3 and \
             alpha = alpha_opt(m_t), V_n^2 = V_t^2 = V_tau^2 = 1, Delta = 1.1, e = e_w = .9. Ours: the plot shows \
             the left panel; the times at which each drain reaches each m_t are in the table.",
            optimum::fig6_13,
            optimum::check_fig6_13,
        ),
        fig(
            "fig6_14",
            "Figure 6.14: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             degree of normal vibration V_n^2 = 0, 1, 2, 3 when alpha = 1, V_tau^2 = 0, m_t = 4, Delta = 1.1, \
             and e = e_w = .9. Ours: V_t^2 = 3 - V_n^2; corrected profiles to L; the plot shows nu against Y.",
            profiles::fig6_14,
            profiles::check_fig6_14,
        ),
        fig(
            "fig6_15",
            "Figure 6.15: The variation of mass flow rate m_dot with mass hold-up m_t for degree of normal \
             vibration V_n^2 = 0, 1, 2, 3 when alpha = 1, m_t(t = 0) = 20, Delta = 1, and e = e_w = .9. Ours: \
             Delta = 1.1 (the text's value; at Delta = 1 no particle passes), V_tau^2 = 0, V_t^2 = 3 - V_n^2. The advantage of normal vibration diminishes as m_t falls (m_dot(V_n^2 = 3)/m_dot(0) \
             = 2.09 at m_t = 20, 1.40 at m_t = 2), but the text's reversal at the lowest m_t is not reproduced \
             down to m_t = 2.",
            rates::fig6_15,
            rates::check_fig6_15,
        ),
        fig(
            "fig6_16",
            "Figure 6.16: The variation of mass hold-up m_t and mass flow rate m_dot with time t for degree of \
             normal vibration V_n^2 = 0, 1, 2, 3 when alpha = 1, m_t(t = 0) = 20, Delta = 1, and e = e_w = .9. \
             Ours: Delta = 1.1 (the text's value; at Delta = 1 no particle passes), V_tau^2 = 0, \
             V_t^2 = 3 - V_n^2; the plot shows m_t(t), m_dot(t) is in the table.",
            histories::fig6_16,
            histories::check_fig6_16,
        ),
        fig(
            "fig6_17",
            "Figure 6.17: The variation of optimum degree of normal vibration V_n^2 with mass hold-up m_t for \
             vibrational energy alpha = 1, 1.5, 2, 3 when Delta = 1.1, m_t(t = 0) = 20, and e = e_w = .9. Ours: \
             V_tau^2 = 0, V_t^2 = 3 - V_n^2 (the text); an optimum at V_n^2 = 3 is the end of the range. In our model alpha = 1 keeps \
             V_n^2 = 3 down to m_t = 2.",
            optimum::fig6_17,
            optimum::check_fig6_17,
        ),
        fig(
            "fig6_18",
            "Figure 6.18: The variation of mass flow rate m_dot with vibrational energy alpha for degree of \
             normal vibration V_n^2 = 0, 3 when Delta = 1.2, m_t = 4, and e = e_w = .9. Ours: V_tau^2 = 0, \
             V_t^2 = 3 - V_n^2; the alpha at which the two curves cross is in the parameters.",
            directions::fig6_18,
            directions::check_fig6_18,
        ),
        fig(
            "fig6_19",
            "Figure 6.19: The variation of time t* to reach a prescribed m_t with degree of normal vibration \
             V_n^2 for mass hold-up m_t = 2, 4, 8, 12, 16 when m_t(t = 0) = 20, alpha = 1, Delta = 1, and \
             e = e_w = .9. Ours: Delta = 1.1 (the text's value; at Delta = 1 no particle passes), V_tau^2 = 0, \
             V_t^2 = 3 - V_n^2.",
            histories::fig6_19,
            histories::check_fig6_19,
        ),
        fig(
            "fig6_20",
            "Figure 6.20: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             tangential vibration V_t^2 = 0, 1, 2, 3 with V_tau^2 = 0 (the text's solid curves) and \
             V_tau^2 = 0, 1, 2, 3 with V_t^2 = 0 (dashed), V_n^2 the rest of 3, when Delta_t = 1.1, \
             Delta_tau = 1.2, m_t = 4, alpha = 1, and e = e_w = .9. Ours: corrected profiles to L; the plot \
             shows nu against Y.",
            profiles::fig6_20,
            profiles::check_fig6_20,
        ),
        fig(
            "fig6_21",
            "Figure 6.21: The profiles of solid fraction nu, granular temperature w, and mean velocity u for \
             degree of tangential vibration V_t^2 = 0, 1, 2, 3 when V_n^2 = 0, Delta_t = 1.1, \
             Delta_tau = 1.2, m_t = 4, alpha = 1, and e = e_w = .9. Ours: V_tau^2 = 3 - V_t^2; corrected \
             profiles to L; the plot shows nu against Y. Not reproduced between V_t^2 = 0 and 1: there \
             the bed cools slightly (w at the mesh 1.059, 1.032) before it heats, dilutes, speeds up and \
             deepens from V_t^2 = 1 to 3 as the text says.",
            profiles::fig6_21,
            profiles::check_fig6_21,
        ),
        fig(
            "fig6_22",
            "Figure 6.22: The variation of mass flow rate m_dot with vibrational energy alpha for direction of \
             vibration V_n^2 = 3, V_tau^2 = 3, and V_t^2 = 3 when Delta_t = 1.1, Delta_tau = 1.2, m_t = 4, and \
             e = e_w = .9. Ours: the alpha at which the two tangential curves cross is in the parameters.",
            directions::fig6_22,
            directions::check_fig6_22,
        ),
    ]
}

/// e = e_w of every Chapter 6 figure.
const E: f64 = 0.9;
/// The spacing of every equal-spacing figure but 6.4–6.6 and 6.18 (Figs 6.15, 6.16, 6.19 say
/// Δ = 1 in the caption and 1.1 in the text: at Δ = 1 nothing passes, so 1.1).
const DELTA: f64 = 1.1;
/// The initial hold-up of every history.
const M0: f64 = 20.0;
/// The final hold-up of every history.
const M_END: f64 = 2.0;
/// The hold-ups whose t* Figs 6.6, 6.10, 6.19 show (the final one, 2, last).
const T_STAR_AT: [f64; 4] = [16.0, 12.0, 8.0, 4.0];
/// The t* columns of Figs 6.6, 6.10, 6.19, in the order of [`T_STAR_AT`] then [`M_END`].
const T_STAR_COLUMNS: [&str; 5] = ["t_mt16", "t_mt12", "t_mt8", "t_mt4", "t_mt2"];
/// Quasi-steady states are root-found to ~1e-12 in w_top and integrated at rtol 1e-9 (the
/// Default preset), so ṁ₁ and the profiles are reproducible to ~1e-8: six digits are stable.
const RATE_DIGITS: usize = 6;
/// Below this a rate or hold-up is round-off (every ṁ₁ here is above 1e-5).
const ZERO_FLOOR: f64 = 1e-12;

fn err(id: &'static str) -> impl Fn(SieveError) -> FigureError {
    move |e| FigureError::compute(id, e)
}

fn fail(id: &'static str, reason: String) -> FigureError {
    FigureError::Check { figure: id, reason }
}

/// A statistical vibration of intensity α with the given V_t², V_n², V_τ² (no correlations).
fn vibration(alpha: f64, vt2: f64, vn2: f64, vtau2: f64) -> StatisticalVibration {
    StatisticalVibration {
        alpha,
        vt2,
        vn2,
        vtau2,
        ..StatisticalVibration::default()
    }
}

/// Isotropic vibration V_t² = V_n² = V_τ² = 1 of intensity α.
fn isotropic(alpha: f64) -> StatisticalVibration {
    vibration(alpha, 1.0, 1.0, 1.0)
}

/// V_τ² = 0, V_t² = 3 − V_n² (Figs 6.15–6.19).
fn normal_fraction(alpha: f64, vn2: f64) -> StatisticalVibration {
    vibration(alpha, 3.0 - vn2, vn2, 0.0)
}

/// The Chapter 6 sieve: spacings (Δ_t, Δ_τ), vibration, e = e_w = 0.9, hold-up m_t, the
/// default solver (ν_top = 1e-6 as in §6.4).
fn scene(spacings: (f64, f64), v: StatisticalVibration, m_t: f64) -> Scene {
    let mesh = if spacings.0 == spacings.1 {
        Mesh {
            delta: Some(spacings.0),
            ..Mesh::default()
        }
    } else {
        Mesh {
            delta: None,
            delta_t: Some(spacings.0),
            delta_tau: Some(spacings.1),
        }
    };
    Scene {
        material: Material {
            e: E,
            e_w: E,
            nu_m: 0.65,
        },
        mesh,
        vibration: VibrationSpec::Statistical(v),
        flow: Flow { m_t, nu_top: 1e-6 },
        solver: SolverSettings::default(),
        history: None,
    }
}

fn model(
    id: &'static str,
    spacings: (f64, f64),
    v: StatisticalVibration,
    m_t: f64,
) -> Result<Model, FigureError> {
    Model::new(&scene(spacings, v, m_t)).map_err(err(id))
}

/// The hold-ups of the ṁ(m_t) curves and of the tabulated histories, from [`M0`] down to
/// [`M_END`]: every unit at Full, five at Quick.
fn holdups(fidelity: Fidelity) -> Vec<f64> {
    match fidelity {
        Fidelity::Full => (0..=18).map(|k| M0 - k as f64).collect(),
        Fidelity::Quick => vec![20.0, 14.0, 8.0, 4.0, 2.0],
    }
}

/// The march of the histories: the Default preset (rtol 1e-6 on m_t) at Full, Fast (1e-4) at
/// Quick.
fn march(fidelity: Fidelity) -> MarchConfig {
    MarchConfig::preset(match fidelity {
        Fidelity::Full => Preset::Default,
        Fidelity::Quick => Preset::Fast,
    })
}

/// Significant digits of times from a march at `fidelity`: its rtol (1e-6, 1e-4) leaves about
/// five (three) stable digits.
fn time_digits(fidelity: Fidelity) -> usize {
    match fidelity {
        Fidelity::Full => 5,
        Fidelity::Quick => 3,
    }
}

/// The optimizer of α_opt and the optimum V_n²: Default (x_rtol 1e-6) at Full, Fast (1e-4) at
/// Quick.
fn minimize(fidelity: Fidelity) -> MinimizeConfig {
    MinimizeConfig::preset(match fidelity {
        Fidelity::Full => Preset::Default,
        Fidelity::Quick => Preset::Fast,
    })
}

/// Significant digits of an optimum located to `x_rtol` (1e-6 → 5, 1e-4 → 3).
fn optimum_digits(fidelity: Fidelity) -> usize {
    match fidelity {
        Fidelity::Full => 5,
        Fidelity::Quick => 3,
    }
}

/// The largest hydrostatic and global energy-balance residual a figure's state may have: the
/// default `solver.check_tolerance`, to which `Model::solve` already holds every state (the
/// figures re-assert it, and record the bound rather than the round-off itself).
const CHECK_TOLERANCE: f64 = 1e-5;

/// What a figure's states cost and how well they satisfy their checks.
#[derive(Debug, Default, Clone, Copy)]
struct Ledger {
    /// Quasi-steady solves (rate evaluations of histories included).
    solves: usize,
    /// Largest hydrostatic residual of a state.
    hydrostatics: f64,
    /// Largest global energy-balance residual of a state.
    energy: f64,
}

impl Ledger {
    fn state(&mut self, s: &QuasiSteady) {
        self.solves += 1;
        self.hydrostatics = self.hydrostatics.max(s.hydrostatic_residual);
        self.energy = self.energy.max(s.energy_balance_residual);
    }

    fn absorb(&mut self, other: &Ledger) {
        self.solves += other.solves;
        self.hydrostatics = self.hydrostatics.max(other.hydrostatics);
        self.energy = self.energy.max(other.energy);
    }

    /// The ledger as table parameters, after checking every state's residuals against
    /// [`CHECK_TOLERANCE`] (a NaN fails).
    fn parameters(&self, id: &'static str) -> Result<Vec<(&'static str, String)>, FigureError> {
        if !(self.hydrostatics <= CHECK_TOLERANCE && self.energy <= CHECK_TOLERANCE) {
            return Err(fail(
                id,
                format!(
                    "a state's residuals: hydrostatics {:e}, energy balance {:e}",
                    self.hydrostatics, self.energy
                ),
            ));
        }
        Ok(vec![
            ("quasi-steady solves", self.solves.to_string()),
            (
                "conservation",
                format!(
                    "every state: hydrostatics and global energy balance to {CHECK_TOLERANCE:e} (relative)"
                ),
            ),
        ])
    }
}

/// ṁ₁ at each hold-up of `m_ts` (in order), each state warm-started from the previous one's
/// w_top (`solve_near`), a full solve where that fails.
fn rate_curve(
    id: &'static str,
    base: &Model,
    m_ts: &[f64],
    ledger: &mut Ledger,
) -> Result<Vec<f64>, FigureError> {
    let mut out = Vec::with_capacity(m_ts.len());
    let mut prev: Option<f64> = None;
    for &m in m_ts {
        let at = base.with_holdup(m).map_err(err(id))?;
        let s = match prev {
            Some(w) => at.solve_near(w).or_else(|_| at.unique_state()),
            None => at.unique_state(),
        }
        .map_err(err(id))?;
        ledger.state(&s);
        prev = Some(s.w_top);
        out.push(s.m_dot);
    }
    Ok(out)
}

/// `m_dot` along the model's α for each α of `alphas` (at the model's hold-up), warm-started
/// in w_top from the previous α.
fn alpha_curve(
    id: &'static str,
    base: &Model,
    alphas: &[f64],
    ledger: &mut Ledger,
) -> Result<Vec<f64>, FigureError> {
    let mut out = Vec::with_capacity(alphas.len());
    let mut prev: Option<f64> = None;
    for &a in alphas {
        let at = base.with_alpha(a).map_err(err(id))?;
        let s = match prev {
            Some(w) => at.solve_near(w).or_else(|_| at.unique_state()),
            None => at.unique_state(),
        }
        .map_err(err(id))?;
        ledger.state(&s);
        prev = Some(s.w_top);
        out.push(s.m_dot);
    }
    Ok(out)
}

/// A history's times at the hold-ups `m_ts` (descending, from [`M0`] to [`M_END`]): t = 0 at
/// the first, the located t* of the others. A history that stops early fails the figure.
fn times_at(id: &'static str, h: &DrainHistory, m_ts: &[f64]) -> Result<Vec<f64>, FigureError> {
    if h.stop != HistoryStop::Reached {
        return Err(fail(id, format!("history stopped early: {:?}", h.stop)));
    }
    let mut out = vec![0.0];
    for &m in &m_ts[1..] {
        let t = h
            .t_star
            .iter()
            .find(|(ms, _)| *ms == m)
            .and_then(|(_, t)| *t)
            .ok_or_else(|| fail(id, format!("hold-up {m} not reached")))?;
        out.push(t);
    }
    Ok(out)
}

/// The draining history of `model` (at [`M0`]) to [`M_END`] with t* at the interior hold-ups
/// of `m_ts`, and its times at every hold-up of `m_ts`.
fn history(
    id: &'static str,
    model: &Model,
    m_ts: &[f64],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<f64>, FigureError> {
    let inner = &m_ts[1..m_ts.len() - 1];
    let h = model.drain(M_END, inner, &march(fidelity)).map_err(err(id))?;
    ledger.solves += h.solves;
    times_at(id, &h, m_ts)
}

/// Rows of curves with different abscissae (m_t(t) of several histories): the union of the
/// abscissae, ascending (equal ones merged), then for each ordinate k the column of each curve,
/// finite at that curve's own abscissae and NaN elsewhere (the plot leaves NaN out of a line).
fn union_rows(curves: &[Vec<(f64, Vec<f64>)>]) -> Vec<Vec<f64>> {
    let k = curves.first().and_then(|c| c.first()).map_or(0, |p| p.1.len());
    let n = curves.len();
    let mut xs: Vec<f64> = curves.iter().flatten().map(|p| p.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.into_iter()
        .map(|x| {
            let mut row = vec![f64::NAN; 1 + k * n];
            row[0] = x;
            for (c, curve) in curves.iter().enumerate() {
                if let Some(p) = curve.iter().find(|p| p.0 == x) {
                    for (j, y) in p.1.iter().enumerate() {
                        row[1 + j * n + c] = *y;
                    }
                }
            }
            row
        })
        .collect()
}

/// The finite points (x, y) of column `col` against column 0, in row order.
fn curve(t: &super::Table, col: &str) -> Vec<(f64, f64)> {
    match t.column(col) {
        Some(c) => t
            .rows
            .iter()
            .filter(|r| r[c].is_finite())
            .map(|r| (r[0], r[c]))
            .collect(),
        None => Vec::new(),
    }
}

/// The columns `cols` of a table, each as a vector; a missing column fails.
fn columns(id: &'static str, t: &super::Table, cols: &[&str]) -> Result<Vec<Vec<f64>>, FigureError> {
    cols.iter()
        .map(|c| match t.column(c) {
            Some(_) => Ok(t.values(c)),
            None => Err(fail(id, format!("no column {c}"))),
        })
        .collect()
}

/// Fails unless `ys` is strictly monotone in the row order (rising if `rising`).
fn monotone(id: &'static str, what: &str, ys: &[f64], rising: bool) -> Result<(), FigureError> {
    for (i, w) in ys.windows(2).enumerate() {
        let ok = if rising { w[1] > w[0] } else { w[1] < w[0] };
        if !ok {
            return Err(fail(
                id,
                format!(
                    "{what} not {} at row {}: {ys:?}",
                    if rising { "rising" } else { "falling" },
                    i + 1
                ),
            ));
        }
    }
    Ok(())
}

/// The first and last row of a table with at least two rows (a check compares its ends).
fn ends(id: &'static str, t: &super::Table) -> Result<(usize, usize), FigureError> {
    match t.rows.len() {
        n if n >= 2 => Ok((0, n - 1)),
        n => Err(fail(
            id,
            format!("{n} rows; the check compares the first and the last"),
        )),
    }
}

/// Where y_a − y_b changes sign along x (linear interpolation), if it does.
fn crossing(x: &[f64], a: &[f64], b: &[f64]) -> Option<f64> {
    let d: Vec<f64> = a.iter().zip(b).map(|(p, q)| p - q).collect();
    (1..x.len())
        .find(|&i| d[i - 1] * d[i] < 0.0)
        .map(|i| x[i - 1] + (x[i] - x[i - 1]) * d[i - 1] / (d[i - 1] - d[i]))
}

/// A line plot of the columns `ys` (index, legend) against column 0.
fn line_plot(ys: &[(usize, &str)], x_label: &str, y_label: &str) -> Option<PlotSpec> {
    Some(PlotSpec {
        x: 0,
        ys: ys.iter().map(|&(i, l)| (i, l.to_string())).collect(),
        x_label: x_label.into(),
        y_label: y_label.into(),
    })
}

/// Log-spaced α from `lo` to `hi` on `n` points.
fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i == n - 1 {
                hi
            } else {
                lo * (hi / lo).powf(i as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::Table;

    fn empty(id: &'static str, columns: Vec<&'static str>) -> Table {
        Table {
            id,
            title: "",
            equations: "",
            parameters: Vec::new(),
            columns,
            rows: Vec::new(),
            significant_digits: 6,
            zero_floor: 0.0,
            plot: None,
        }
    }

    /// A table without rows, or without the figure's columns, fails every check with a
    /// typed error (no panic).
    #[test]
    fn every_check_refuses_an_empty_table() {
        for fig in figures() {
            assert!((fig.check)(&empty(fig.id, Vec::new())).is_err(), "{}", fig.id);
            let mut one_row = empty(fig.id, vec!["x"]);
            one_row.rows.push(vec![1.0]);
            assert!((fig.check)(&one_row).is_err(), "{}", fig.id);
        }
    }

    /// Fig 6.4's check fails when the Δ = 1.05 and 1.15 curves are swapped (ṁ would fall with
    /// Δ), and Fig 6.8's when α = 1 and α = 3 are swapped at the smallest hold-up.
    #[test]
    fn the_checks_fail_on_tables_that_contradict_the_text() {
        let mut t = rates::fig6_4(Fidelity::Quick).unwrap();
        assert!(rates::check_fig6_4(&t).is_ok());
        for r in &mut t.rows {
            r.swap(1, 3);
        }
        assert!(rates::check_fig6_4(&t).is_err());
        let mut t = rates::fig6_8(Fidelity::Quick).unwrap();
        assert!(rates::check_fig6_8(&t).is_ok());
        t.rows[0].swap(1, 3);
        assert!(rates::check_fig6_8(&t).is_err());
    }
}
