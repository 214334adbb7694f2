//! Chapter 7 figures of binary mixtures, by meaning: [`segregation`] (Figs 7.2–7.5: profiles
//! and the degree of segregation at an impenetrable mesh) and the flows through a sieve that
//! passes one or both species (§7.5): [`sieving`] (Figs 7.8–7.12 and 7.33: the spacings and
//! both species passing), [`draining`] (Figs 7.6, 7.7: profiles and velocities along one
//! history), [`vibration`](mod@vibration) (Figs 7.13–7.22: the vibrational energy and its direction) and
//! [`mixture`] (Figs 7.23–7.32: the hold-up of the large species and the size ratio). What the
//! sieving figures share is in [`family`] (the sieve, rate curves, histories, a family of scenes
//! and its five tables) and [`shape`] (what their checks read off a table). This module holds
//! the chapter's list and what every figure shares: scenes, solves on a height grid, the table
//! helpers.
//!
//! Every state comes from `sieve_binary` (each accepted with both residuals — the energy
//! balance at the mesh (7.34) and the hold-up of A (7.24) — within the check tolerance,
//! `Model::solve`); each figure records the largest residual of its states and the number of
//! quasi-steady solves it spent. Each figure is [`Compute::ByFidelity`]:
//! [`Fidelity::Quick`](super::Fidelity::Quick) uses fewer points,
//! [`Fidelity::Full`](super::Fidelity::Full) the committed grids.

// `!(x <= bound)` is deliberate throughout: a NaN must fail a check, which `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod draining;
mod family;
mod mixture;
mod segregation;
mod shape;
mod sieving;
mod vibration;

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
            "fig7_6",
            "Figure 7.6: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for mass \
             hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5, 3 when Delta_A = 1.1, r = 1.222, alpha = \
             1.5, V_n^2 = V_t^2 = V_tau^2 = 1, m_tB = 3, and e_AA = e_BB = 0.95. Ours: the \
             quasi-steady states along the history, each solved warm from the last; the plot shows \
             nu_A and nu_B against Y (w and nu in the table).",
            draining::fig7_6,
            draining::check_fig7_6,
        ),
        fig(
            "fig7_7",
            "Figure 7.7: The profiles of mean velocities u_A and u_B for mass hold-up m_tA = 0.1, \
             0.5, 1, 1.5, 2, 2.5, 3 when Delta_A = 1.1, r = 1.222, alpha = 1.5, V_n^2 = V_t^2 = \
             V_tau^2 = 1, m_tB = 3, and e_AA = e_BB = 0.95. Ours: u_A, u_B of (7.25)-(7.26) at the \
             states of Fig 7.6, left out where the species' nu < 1e-6 (nu_A, nu_B in the table). \
             NOT reproduced: the text has A moving down everywhere once m_tA has fallen to 1.5, \
             and B down at all locations at all times. Ours: A moves down wherever nu_A > 0.01 at \
             m_tA = 1.5 and 0.1, but at m_tA = 1 and 0.5 it rises at Y = 10.9-11.2 and 11.0-11.2 \
             (nu_A up to 0.035, 0.021); B moves down wherever it is present for m_tA >= 2, but up \
             above Y = 11.2 at m_tA = 1.5 (nu_B < 1.2e-4 there), above Y = 9.8 at m_tA = 1 (nu_B \
             up to 0.15), 7.6 at 0.5 and 3.5 at 0.1 (nu_B up to 0.37): the draining bed heats and \
             grows taller (depth 12.4, 12.6, 13.1, 14.0, 14.9 at m_tA = 3, 1.5, 1, 0.5, 0.1).",
            draining::fig7_7,
            draining::check_fig7_7,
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
            "fig7_11",
            "Figure 7.11: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for \
             spacing Delta_A = 1.05, 1.1, 1.15 when r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 \
             = 1, m_tA = m_tB = 3, and e_AA = e_BB = 0.95. Ours: the plot shows nu_A and nu_B \
             against Y (w and nu in the table).",
            sieving::fig7_11,
            sieving::check_fig7_11,
        ),
        fig(
            "fig7_12",
            "Figure 7.12: The profiles of mean velocities u_A and u_B for spacing Delta_A = 1.05, \
             1.1, 1.15 when r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_tA = m_tB = 3, \
             and e_AA = e_BB = 0.95. Ours: u_A, u_B of (7.25)-(7.26), left out where the species' \
             nu < 1e-6.",
            sieving::fig7_12,
            sieving::check_fig7_12,
        ),
        fig(
            "fig7_13",
            "Figure 7.13: The variation of mass flow rate m_dot_A with mass hold-up m_tA for \
             vibrational energy alpha = 0.5, 1, 1.5, 2, 3 when r = 1.222, V_n^2 = V_t^2 = V_tau^2 \
             = 1, m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1 (the section's sieve; not \
             in the caption); D of each state in the table. NOT reproduced: at m_tA = 3 m_dot_A \
             rises with alpha only up to alpha = 1.5 (1.84e-3, 2.44e-3, 2.57e-3 at alpha = 0.5, 1, \
             1.5) and falls beyond (2.45e-3 at 2, 1.94e-3 at 3); at low hold-ups it falls with \
             alpha across all five alpha only for 0.4 <= m_tA <= 1.2: below, alpha = 0.5 flows \
             slower than alpha = 1 (7.37e-5 against 7.86e-5 at m_tA = 0.1).",
            vibration::fig7_13,
            vibration::check_fig7_13,
        ),
        fig(
            "fig7_14",
            "Figure 7.14: The variations of mass hold-up m_tA and mass flow rate m_dot_A with time \
             t for vibrational energy alpha = 0.5, 1, 1.5, 2, 3 when r = 1.222, V_n^2 = V_t^2 = \
             V_tau^2 = 1, m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1; histories from \
             m_tA = 3 integrated with error control (solve::march); every alpha has states along \
             its whole history; the plot shows m_tA against t.",
            vibration::fig7_14,
            vibration::check_fig7_14,
        ),
        fig(
            "fig7_15",
            "Figure 7.15: the variation of time t* to reach a prescribed value of m_tA with \
             vibrational energy alpha for mass hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5 when r = \
             1.222, V_n^2 = V_t^2 = V_tau^2 = 1, m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = \
             1.1, from m_tA = 3, alpha = 0.5, 0.75, ..., 3. Not reproduced: that the decrease of \
             t* at low alpha is 'more substantial as the final value of m_tA decreases': from \
             alpha = 0.5 to 0.75 t* falls by 46, 90, 129, 140, 117, 192 at m_tA = 2.5, 2, 1.5, 1, \
             0.5, 0.1 (by 17 % to 5 %, less as the level falls). The optimum alpha: 1.5 (m_tA = \
             2.5), 1.25 (2, 1.5), 1 (1, 0.5), 0.75 (0.1).",
            vibration::fig7_15,
            vibration::check_fig7_15,
        ),
        fig(
            "fig7_16",
            "Figure 7.16: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for \
             vibrational energy alpha = 0.5, 1, 1.5, 2, 3 when r = 1.222, V_n^2 = V_t^2 = V_tau^2 \
             = 1, m_tA = m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1; the plot shows \
             nu_A and nu_B against Y.",
            vibration::fig7_16,
            vibration::check_fig7_16,
        ),
        fig(
            "fig7_17",
            "Figure 7.17: The profiles of mean velocities u_A and u_B for vibrational energy alpha \
             = 0.5, 1, 1.5, 2, 3 when V_n^2 = V_t^2 = 1, m_tA = m_tB = 3, r = 1.222, and e_AA = \
             e_BB = 0.95. Ours: Delta_A = 1.1, V_tau^2 = 1; u_A, u_B left out where the species' \
             nu < 1e-6. Not reproduced: increasing alpha makes the flows 'faster' for A at the \
             mesh (u_A = -3.8e-3 to -2.9e-2), but B's largest downward speed rises only to alpha = \
             2 (6.0e-3, 1.73e-2, 2.03e-2, 2.06e-2) and falls at alpha = 3 (1.73e-2), and A's \
             upward band nearly vanishes at alpha = 0.5 (u_A = 1.1e-5 > 0 at one height, Y = 5.7).",
            vibration::fig7_17,
            vibration::check_fig7_17,
        ),
        fig(
            "fig7_18",
            "Figure 7.18: The variation of mass flow rate m_dot_A with mass hold-up m_tA for \
             degree of normal vibration V_n^2 = 0, 1, 2, 3 when r = 1.222, alpha = 1, V_tau^2 = 0, \
             m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1, V_t^2 = 3 - V_n^2; D of each \
             state in the table. Partly reproduced: at m_tA = 0.1 m_dot_A = 7.15e-5, 7.86e-5, \
             7.43e-5, 6.88e-5 for V_n^2 = 0, 1, 2, 3: more normal vibration lowers it from V_n^2 = \
             1 on, but purely tangential vibration is below V_n^2 = 1; over all four V_n^2 the \
             rate falls monotonically only at m_tA = 0.7-0.8.",
            vibration::fig7_18,
            vibration::check_fig7_18,
        ),
        fig(
            "fig7_19",
            "Figure 7.19: The variations of mass hold-up m_tA and mass flow rate m_dot_A with time \
             t for degree of normal vibration V_n^2 = 0, 1, 2, 3 when r = 1.222, alpha = 1, \
             V_tau^2 = 0, m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1, V_t^2 = 3 - \
             V_n^2; the plot shows m_tA against t.",
            vibration::fig7_19,
            vibration::check_fig7_19,
        ),
        fig(
            "fig7_20",
            "Figure 7.20: the variation of time t* to reach a prescribed value of m_tA with degree \
             of normal vibration V_n^2 for mass hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5 when r = \
             1.222, alpha = 1, V_tau^2 = 0, m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1, \
             V_t^2 = 3 - V_n^2, V_n^2 = 0, 0.5, ..., 3. The least t* is inside the V_n^2 range at \
             m_tA = 1.5, 1, 0.5 and 0.1 (at V_n^2 = 2.5, 2, 1, 1) but at V_n^2 = 3 for m_tA = 2.5 \
             and 2; the slowest V_n^2 takes 1.33, 1.30, 1.25, 1.17, 1.10, 1.10 times the fastest's \
             time at m_tA = 2.5, ..., 0.1.",
            vibration::fig7_20,
            vibration::check_fig7_20,
        ),
        fig(
            "fig7_21",
            "Figure 7.21: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for degree \
             of normal vibration V_n^2 = 0, 1, 2, 3 when r = 1.222, alpha = 1, V_tau^2 = 0, m_tA = \
             m_tB = 3, and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1, V_t^2 = 3 - V_n^2; the plot \
             shows nu_A and nu_B against Y.",
            vibration::fig7_21,
            vibration::check_fig7_21,
        ),
        fig(
            "fig7_22",
            "Figure 7.22: The profiles of mean velocities u_A and u_B for degree of normal \
             vibration V_n^2 = 0, 1, 2, 3 when r = 1.222, alpha = 1, V_tau^2 = 0, m_tA = m_tB = 3, \
             and e_AA = e_BB = 0.95. Ours: Delta_A = 1.1, V_t^2 = 3 - V_n^2; u_A, u_B left out \
             where the species' nu < 1e-6.",
            vibration::fig7_22,
            vibration::check_fig7_22,
        ),
        fig(
            "fig7_23",
            "Figure 7.23: The variation of mass flow rate m_dot_A with mass hold-up m_tA for mass \
             hold-up m_tB = 2, 3, 4 when Delta_A = 1.1, r = 1.222, alpha = 1, V_n^2 = V_t^2 = \
             V_tau^2 = 1, and e_AA = e_BB = 0.95. Ours: D of each state in the table. D rises with \
             m_tB at m_tA = 3 (0.704, 0.858, 0.942) but not at m_tA <= 0.2 (0.222, 0.218, 0.287 at \
             m_tA = 0.1).",
            mixture::fig7_23,
            mixture::check_fig7_23,
        ),
        fig(
            "fig7_24",
            "Figure 7.24: The variations of hold-up m_tA and mass flow rate m_dot_A with time t \
             for mass hold-up m_tB = 2, 3, 4 when Delta_A = 1.1, r = 1.222, alpha = 1, V_n^2 = \
             V_t^2 = V_tau^2 = 1, and e_AA = e_BB = 0.95. Ours: the plot shows m_tA against t \
             (m_dot_A in the table).",
            mixture::fig7_24,
            mixture::check_fig7_24,
        ),
        fig(
            "fig7_25",
            "Figure 7.25: The variation of time t* to reach a prescribed value of m_tA with mass \
             hold-up m_tB for mass hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5 when Delta_A = 1.1, r = \
             1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and e_AA = e_BB = 0.95. Ours: from \
             m_tA = 3, m_tB = 2, 2.5, 3, 3.5, 4.",
            mixture::fig7_25,
            mixture::check_fig7_25,
        ),
        fig(
            "fig7_26",
            "Figure 7.26: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for mass \
             hold-up m_tB = 2, 3, 4 when Delta_A = 1.1, r = 1.222, alpha = 1, V_n^2 = V_t^2 = \
             V_tau^2 = 1, m_tA = 3, and e_AA = e_BB = 0.95. Ours: the plot shows nu_A and nu_B \
             against Y.",
            mixture::fig7_26,
            mixture::check_fig7_26,
        ),
        fig(
            "fig7_27",
            "Figure 7.27: The profiles of u_A and u_B for mass hold-up m_tB = 2, 3, 4 when Delta_A \
             = 1.1, r = 1.222, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, m_tA = 3, and e_AA = e_BB = \
             0.95. Ours: u_A, u_B left out where the species' nu < 1e-6. At m_tB = 2 A moves down \
             everywhere: no upward band (its bed has no region of B alone).",
            mixture::fig7_27,
            mixture::check_fig7_27,
        ),
        fig(
            "fig7_28",
            "Figure 7.28: The variation of mass flow m_dot_A with mass hold-up m_tA for size ratio \
             r = 1.15, 1.2, 1.3 when Delta_A = 1.1, m_tB = 3, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = \
             1, and e_AA = e_BB = 0.95. Ours: D of each state in the table. NOT reproduced: \
             m_dot_A rises with r for 0.6 <= m_tA <= 3, but at m_tA <= 0.5 r = 1.3 flows slower \
             than r = 1.2 (4.79e-4 against 4.86e-4 at m_tA = 0.5; 8.15e-5, 8.01e-5, 7.14e-5 for r \
             = 1.15, 1.2, 1.3 at 0.1). At m_tA = 3 the rates agree to 0.03 %; D rises with r at \
             every m_tA.",
            mixture::fig7_28,
            mixture::check_fig7_28,
        ),
        fig(
            "fig7_29",
            "Figure 7.29: The variations of mass hold-up m_tA and mass flow rate m_dot_A with time \
             t for size ratio r = 1.15, 1.2, 1.3 when Delta_A = 1.1, m_tB = 3, alpha = 1, V_n^2 = \
             V_t^2 = V_tau^2 = 1, and e_AA = e_BB = 0.95. Ours: the plot shows m_tA against t.",
            mixture::fig7_29,
            mixture::check_fig7_29,
        ),
        fig(
            "fig7_30",
            "Figure 7.30: The variation of time t* to reach a prescribed value of m_tA with size \
             ratio r for mass hold-up m_tA = 0.1, 0.5, 1, 1.5, 2, 2.5 when Delta_A = 1.1, m_tB = \
             3, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and e_AA = e_BB = 0.95. Ours: from m_tA = \
             3, r = 1.15, 1.175, ..., 1.3. Over r = 1.15-1.3 t* falls by 0.17 %, 1.1 %, 4.2 %, 8.9 \
             %, 9.3 % at m_tA = 2.5, 2, 1.5, 1, 0.5 (whether 9 % is 'only very slightly' is a \
             reading); NOT reproduced at m_tA = 0.1: t* is least near r = 1.225 (3505.6) and \
             3605.0, 3601.6 at r = 1.15, 1.3.",
            mixture::fig7_30,
            mixture::check_fig7_30,
        ),
        fig(
            "fig7_31",
            "Figure 7.31: The profiles of solid fraction nu_A and nu_B for the individual species, \
             the mixture temperature w, and the mixture solid fraction nu = nu_A + nu_B for size \
             ratio r = 1.15, 1.2, 1.3 when Delta_A = 1.1, r = 1.222, alpha = 1, V_n^2 = V_t^2 = \
             V_tau^2 = 1, m_tB = m_tA = 3, and e_AA = e_BB = 0.95. Ours: r = 1.15, 1.2, 1.3 (the \
             caption also names r = 1.222, the other figures' value); the plot shows nu_A and nu_B \
             against Y.",
            mixture::fig7_31,
            mixture::check_fig7_31,
        ),
        fig(
            "fig7_32",
            "Figure 7.32: The profiles of mean velocity u_A and u_B for size ratio r = 1.15, 1.2, \
             1.3 when Delta_A = 1.1, m_tA = m_tB = 3, alpha = 1, V_n^2 = V_t^2 = V_tau^2 = 1, and \
             e_AA = e_BB = 0.95. Ours: u_A, u_B left out where the species' nu < 1e-6. At r = 1.3 \
             A moves down everywhere: no upward band.",
            mixture::fig7_32,
            mixture::check_fig7_32,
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
    /// Quasi-steady solves.
    solves: usize,
    /// Largest |residual| of a state.
    residual: f64,
}

impl Ledger {
    fn state(&mut self, s: &QuasiSteady) {
        self.solves += 1;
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
