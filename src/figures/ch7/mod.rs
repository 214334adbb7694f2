//! Chapter 7 figures of binary mixtures, by meaning: [`segregation`] (Figs 7.2–7.5: profiles
//! and the degree of segregation at an impenetrable mesh) and [`sieving`] (the flows through
//! a sieve that passes one or both species: flow rates against the hold-up, histories, the
//! times t*). This module holds the chapter's list and what they share: scenes, solves on a
//! height grid, histories, the table helpers.
//!
//! Every state comes from `sieve_binary` (each accepted with both residuals — the energy
//! balance at the mesh (7.34) and the hold-up of A (7.24) — within the check tolerance,
//! `Model::solve`); each figure records the largest residual of its states and the number of
//! quasi-steady solves it spent. Each figure is [`Compute::ByFidelity`]: [`Fidelity::Quick`]
//! uses fewer points, [`Fidelity::Full`] the committed grids.

// `!(x <= bound)` is deliberate throughout: a NaN must fail a check, which `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod segregation;
mod sieving;

use super::{Compute, Figure, FigureError, PlotSpec, Table};
use boundary::spec::{StatisticalVibration, VibrationSpec};
use sieve_binary::scene::{Flow, Material, Mesh, SolverSettings};
use sieve_binary::{BinaryError, Model, QuasiSteady, Scene};

pub(super) fn figures() -> Vec<Figure> {
    let fig = |id, caption, compute, check| Figure {
        id,
        group: "ch7",
        caption,
        compute: Compute::ByFidelity(compute),
        check,
    };
    vec![
        fig(
            "fig7_2",
            "Figure 7.2: The profiles of solid fraction nu_A and nu_B for the individual species, and the \
             mixture temperature w for size ratio r = 1, 1.05, 1.1, and 1.15 when alpha = 1, V_n^2 = V_t^2 = \
             V_tau^2 = 1, Delta_A = 0.72, e_AA = e_BB = 0.95, and m_tA = m_tB = 1.5. Ours: the quasi-steady \
             states of section 7.3 at an impenetrable mesh; the plot shows nu_A and nu_B against Y.",
            segregation::fig7_2,
            segregation::check_fig7_2,
        ),
        fig(
            "fig7_3",
            "Figure 7.3: The profiles of solid fraction nu_A and nu_B for the individual species, and the \
             mixture temperature w for coefficient of restitution e_AA = 0.95, e_BB = 0.95, 0.9, and 0.85 \
             when r = 1, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, Delta_A = 0.9, and m_tA = m_tB = 3. Ours: \
             e_AB = (e_AA + e_BB)/2, e_iw = e_ii (section 7.3); the plot shows nu_A and nu_B against Y.",
            segregation::fig7_3,
            segregation::check_fig7_3,
        ),
        fig(
            "fig7_4",
            "Figure 7.4: The profiles of solid fraction nu_A and nu_B for the individual species, and the \
             mixture temperature w for size ratio r = 1, 1.05 when e_AA = 0.95, e_BB = 0.85, alpha = 1, \
             V_n^2 = V_t^2 = V_tau^2 = 1, Delta_A = 0.9, and m_tA = m_tB = 3.",
            segregation::fig7_4,
            segregation::check_fig7_4,
        ),
        fig(
            "fig7_5a",
            "Figure 7.5 (left panel): The degree of segregation D against the mass hold-up m_tA = m_tB when \
             alpha = 1 and V_n^2 = V_t^2 = V_tau^2 = 1; e_AA = e_BB = 0.95, r = 1.15, Delta_A = 0.72. Ours: \
             D of (7.46) corrected, (1/2) int |nu_A/m_tA - nu_B/m_tB| dY.",
            segregation::fig7_5a,
            segregation::check_fig7_5a,
        ),
        fig(
            "fig7_5b",
            "Figure 7.5 (middle panel): The degree of segregation D against the vibrational energy alpha when \
             V_n^2 = V_t^2 = V_tau^2 = 1 and m_tA = m_tB = 1.5; e_AA = e_BB = 0.95, r = 1.15, Delta_A = 0.72. \
             Ours: alpha up to 1.5 (for stronger vibration the hot base of this bed runs away and there is no \
             state: the conductivity (7.20) is collisional only).",
            segregation::fig7_5b,
            segregation::check_fig7_5b,
        ),
        fig(
            "fig7_5c",
            "Figure 7.5 (right panel): The degree of segregation D against the degree of normal vibration \
             V_n^2 when alpha = 1, V_tau^2 = 0 (V_t^2 = 3 - V_n^2) and m_tA = m_tB = 1.5; e_AA = e_BB = 0.95, \
             r = 1.15, Delta_A = 0.72.",
            segregation::fig7_5c,
            segregation::check_fig7_5c,
        ),
        fig(
            "fig7_8",
            "Figure 7.8: The variation of mass flow rate m_dot_A with mass hold-up m_tA for spacing Delta_A = \
             1.05, 1.1, 1.15 when r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_tB = 3, and e_AA = \
             e_BB = 0.95. Ours: only A passes (Delta_B = Delta_A/r < 1); the effusion law (7.41) corrected.",
            sieving::fig7_8,
            sieving::check_fig7_8,
        ),
        fig(
            "fig7_9",
            "Figure 7.9: The variations of mass hold-up m_tA and mass flow rate m_dot_A with time t for spacing \
             Delta_A = 1.05, 1.1, 1.15 when r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_tB = 3, and \
             e_AA = e_BB = 0.95. Ours: histories from m_tA = 3 integrated with error control \
             (solve::march); the plot shows m_tA against t.",
            sieving::fig7_9,
            sieving::check_fig7_9,
        ),
        fig(
            "fig7_10",
            "Figure 7.10: The variation of time t* to reach a prescribed value of m_tA with spacing Delta_A for \
             mass hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5 when r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 \
             = 1, m_tB = 3, and e_AA = e_BB = 0.95; from m_tA = 3.",
            sieving::fig7_10,
            sieving::check_fig7_10,
        ),
        fig(
            "fig7_33",
            "Figure 7.33: The variations of mass hold-up m_tA and m_tB, mass flow rate m_dot_A and m_dot_B with \
             time t when r = 1.02, alpha = 1, m_tB(t = 0) = m_tA(t = 0) = 3, and e_AA = e_BB = 0.95. Ours: \
             Delta_A = 1.07 and isotropic vibration V_n^2 = V_t^2 = V_tau^2 = 1 (the text; the caption has \
             V_tau^2 = 0); both species pass; the history to m_tA = 0.1; the plot shows the two flow rates.",
            sieving::fig7_33,
            sieving::check_fig7_33,
        ),
    ]
}

/// e_AA of every figure of §7.4–7.5.
const E_AA: f64 = 0.95;
/// Significant digits of the tables (states to rtol 1e-9; profiles on the dense output).
const DIGITS: usize = 6;
/// Values below this are written as 0.
const ZERO_FLOOR: f64 = 1e-12;
/// The largest residual (energy, hold-up of A) of any state of a figure.
const CHECK_TOLERANCE: f64 = 1e-6;

fn err(id: &'static str) -> impl Fn(BinaryError) -> FigureError {
    move |e| FigureError::compute(id, e)
}

fn fail(id: &'static str, reason: String) -> FigureError {
    FigureError::Check { figure: id, reason }
}

fn vibration(alpha: f64, vt2: f64, vn2: f64, vtau2: f64) -> StatisticalVibration {
    StatisticalVibration {
        alpha,
        vt2,
        vn2,
        vtau2,
        ..StatisticalVibration::default()
    }
}

/// Isotropic vibration of intensity α.
fn isotropic(alpha: f64) -> StatisticalVibration {
    vibration(alpha, 1.0, 1.0, 1.0)
}

/// A binary scene: size ratio r, e_AA = 0.95 and e_BB (e_AB, e_iw the text's defaults), Δ_A,
/// the vibration and the hold-ups.
fn scene(r: f64, e_bb: f64, delta_a: f64, v: StatisticalVibration, m: (f64, f64)) -> Scene {
    Scene {
        material: Material {
            r,
            e_aa: E_AA,
            e_bb,
            e_ab: None,
            e_aw: None,
            e_bw: None,
        },
        mesh: Mesh {
            delta_a: Some(delta_a),
            delta_b: None,
        },
        vibration: VibrationSpec::Statistical(v),
        flow: Flow {
            m_ta: m.0,
            m_tb: m.1,
            nu_top: 1e-6,
        },
        solver: SolverSettings::default(),
        history: None,
    }
}

fn model(id: &'static str, s: &Scene) -> Result<Model, FigureError> {
    Model::new(s).map_err(err(id))
}

/// What a figure's states cost and how well they meet their conditions.
#[derive(Debug, Default, Clone, Copy)]
struct Ledger {
    /// Quasi-steady solves (the shots of each are in `shots`).
    solves: usize,
    /// Residual evaluations (shots) of the solves.
    shots: usize,
    /// Largest |residual| of a state.
    residual: f64,
}

impl Ledger {
    fn state(&mut self, s: &QuasiSteady) {
        self.solves += 1;
        self.shots += s.evaluations;
        for r in s.base.residuals {
            self.residual = self.residual.max(r.abs());
        }
    }

    /// The ledger as table parameters, after checking every state's residuals against
    /// [`CHECK_TOLERANCE`] (a NaN fails).
    fn parameters(&self, id: &'static str) -> Result<Vec<(&'static str, String)>, FigureError> {
        if !(self.residual <= CHECK_TOLERANCE) {
            return Err(fail(id, format!("a state's residual {:e}", self.residual)));
        }
        Ok(vec![
            ("quasi-steady solves", self.solves.to_string()),
            (
                "conditions",
                format!(
                    "every state: energy balance at the mesh (7.34) and hold-up of A (7.24) to {CHECK_TOLERANCE:e}"
                ),
            ),
        ])
    }
}

/// The state of a scene (cold), recorded in the ledger.
fn state(id: &'static str, m: &Model, ledger: &mut Ledger) -> Result<QuasiSteady, FigureError> {
    let s = m.solve().map_err(err(id))?;
    ledger.state(&s);
    Ok(s)
}

/// Heights 0, dy, 2dy, … up to the highest free surface of `states`.
fn height_grid(states: &[(Model, QuasiSteady)], dy: f64) -> Vec<f64> {
    let top = states.iter().map(|(_, s)| s.base.depth).fold(0.0_f64, f64::max);
    let n = (top / dy).floor() as usize;
    (0..=n).map(|k| k as f64 * dy).collect()
}

/// Rows (Y, ν_A of each state, ν_B of each, w of each) on the height grid, NaN above a
/// state's free surface.
fn profile_rows(states: &[(Model, QuasiSteady)], ys: &[f64]) -> Vec<Vec<f64>> {
    let n = states.len();
    ys.iter()
        .map(|&y| {
            let mut row = vec![f64::NAN; 1 + 3 * n];
            row[0] = y;
            for (k, (m, s)) in states.iter().enumerate() {
                if let Some(p) = m.profile_at(s, y) {
                    row[1 + k] = p.nu_a;
                    row[1 + n + k] = p.nu_b;
                    row[1 + 2 * n + k] = p.w;
                }
            }
            row
        })
        .collect()
}

/// The finite values of column `col` of `t`, with their abscissae (column 0).
fn curve(t: &Table, col: &str) -> Vec<(f64, f64)> {
    match t.column(col) {
        Some(i) => t
            .rows
            .iter()
            .filter(|r| r[i].is_finite())
            .map(|r| (r[0], r[i]))
            .collect(),
        None => Vec::new(),
    }
}

fn column(id: &'static str, t: &Table, col: &str) -> Result<Vec<(f64, f64)>, FigureError> {
    let c = curve(t, col);
    if c.is_empty() {
        return Err(fail(id, format!("column {col} missing or empty")));
    }
    Ok(c)
}

fn monotone(id: &'static str, what: &str, ys: &[f64], rising: bool) -> Result<(), FigureError> {
    for w in ys.windows(2) {
        let ok = if rising { w[1] > w[0] } else { w[1] < w[0] };
        if !ok {
            return Err(fail(
                id,
                format!(
                    "{what} is not {}: {ys:?}",
                    if rising { "rising" } else { "falling" }
                ),
            ));
        }
    }
    Ok(())
}

fn line_plot(ys: &[(usize, &str)], x_label: &str, y_label: &str) -> Option<PlotSpec> {
    Some(PlotSpec {
        x: 0,
        ys: ys.iter().map(|&(i, l)| (i, l.to_string())).collect(),
        x_label: x_label.into(),
        y_label: y_label.into(),
    })
}

/// The scalar row parameters every figure records.
fn common_parameters() -> Vec<(&'static str, String)> {
    vec![
        ("e_AA", E_AA.to_string()),
        (
            "e_AB, e_Aw, e_Bw",
            "(e_AA + e_BB)/2, e_AA, e_BB (section 7.3)".into(),
        ),
        ("nu_top", "1e-6".into()),
        ("conditions at", "the mesh plane Y = 0".into()),
    ]
}
