//! Figs 7.13–7.22: the sieve of Figs 7.8–7.10 (r = 1.222, Δ_A = 1.1, m_tB = 3) under five
//! vibrational energies α (isotropic, Figs 7.13–7.17) and four degrees of normal vibration V_n²
//! (α = 1, V_τ² = 0, V_t² = 3 − V_n², Figs 7.18–7.22): ṁ_A against m_tA, the histories, t*
//! against the parameter, and the profiles and velocities at m_tA = 3.
//!
//! Every α of the text has states along its whole history: the strongest vibration, α = 3,
//! does too, although its cold search finds none at m_tA = 0.1 (the continuation from the
//! state before reaches it, [`super::family::rate_curve`]).

use super::family::{Family, M0, R};
use super::shape::{argmin, beds, end, histories, rates, speeds, spread, t_star};
use super::{fail, isotropic, monotone, scene, vibration};
use crate::figures::{Fidelity, FigureError, Table};

/// Figs 7.13–7.17: the vibrational energy α.
const ALPHA: Family = Family {
    name: "alpha",
    tag: "a",
    values: &[0.5, 1.0, 1.5, 2.0, 3.0],
    t_star_full: &[0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0],
    t_star_quick: &[0.5, 1.0, 3.0],
    t_star_accurate: false,
    scene: |a| scene(R, 0.95, 1.1, isotropic(a), M0),
    fixed: || {
        vec![
            ("r", R.to_string()),
            ("Delta_A", "1.1 (Delta_B = 0.9: B cannot pass)".into()),
            ("vibration", "isotropic, V_n^2 = V_t^2 = V_tau^2 = 1".into()),
            ("m_tB", "3".into()),
        ]
    },
};

/// Figs 7.18–7.22: the degree of normal vibration V_n² (V_τ² = 0, V_t² = 3 − V_n²).
const NORMAL: Family = Family {
    name: "Vn2",
    tag: "vn",
    values: &[0.0, 1.0, 2.0, 3.0],
    t_star_full: &[0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
    t_star_quick: &[0.0, 1.0, 2.0, 3.0],
    t_star_accurate: false,
    scene: |v| scene(R, 0.95, 1.1, vibration(1.0, 3.0 - v, v, 0.0), M0),
    fixed: || {
        vec![
            ("r", R.to_string()),
            ("Delta_A", "1.1 (Delta_B = 0.9: B cannot pass)".into()),
            ("alpha", "1".into()),
            ("V_tau^2, V_t^2", "0, 3 - V_n^2".into()),
            ("m_tB", "3".into()),
        ]
    },
};

/// The index of the first curve whose parameter exceeds `x`.
fn after(f: &Family, x: f64) -> usize {
    f.values.iter().take_while(|v| **v <= x).count()
}

/// Fig 7.13: ṁ_A against m_tA for α = 0.5, 1, 1.5, 2, 3.
pub(super) fn fig7_13(fidelity: Fidelity) -> Result<Table, FigureError> {
    ALPHA.rates(
        "fig7_13",
        "Flow rate of A against its hold-up for five vibrational energies",
        fidelity,
    )
}

/// "For fixed values of α, the flow rates decrease with decreasing mass hold-up. Initially,
/// when the mass hold-up m_tA = 3, for example, the flow rates ṁ_A increase with increases in
/// α … for relatively low mass hold-ups, the flow rates decrease monotonically with increasing
/// values of α": each curve falls with the hold-up; at m_tA = 3 ṁ_A rises with α up to 1.5
/// only (beyond it falls: caption); at some hold-up in the lower half (m_tA ≤ 1.5) ṁ_A falls
/// with α across all five; at m_tA = 0.1 it falls with α from α = 1 (α = 0.5 is below α = 1
/// there: caption).
pub(super) fn check_fig7_13(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_13";
    let r = rates(id, t)?;
    let top = r.m.len() - 1;
    monotone(
        id,
        "m_dot_A at m_tA = 3 for alpha <= 1.5",
        &r.row(top)[..after(&ALPHA, 1.5)],
        true,
    )?;
    let low = (0..r.m.len()).filter(|&i| r.m[i] <= 1.5).find(|&i| {
        let row = r.row(i);
        row.windows(2).all(|w| w[1] < w[0])
    });
    if low.is_none() {
        return Err(fail(
            id,
            "at no hold-up m_tA <= 1.5 does m_dot_A fall with alpha".into(),
        ));
    }
    monotone(
        id,
        "m_dot_A at m_tA = 0.1 for alpha >= 1",
        &r.row(0)[after(&ALPHA, 0.5)..],
        false,
    )
}

/// Fig 7.14: the histories for the five α.
pub(super) fn fig7_14(fidelity: Fidelity) -> Result<Table, FigureError> {
    ALPHA.histories(
        "fig7_14",
        "Sieving histories for five vibrational energies",
        fidelity,
    )
}

/// "sieving at the highest value (α = 3) requires the longest time reach the final value
/// m_tA = .1": every history drains at a falling rate, and α = 3's ends last.
pub(super) fn check_fig7_14(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_14";
    let ends: Vec<f64> = histories(id, t)?.iter().map(|h| end(h)).collect();
    let slowest = (0..ends.len()).max_by(|&i, &j| ends[i].total_cmp(&ends[j]));
    if slowest != Some(ends.len() - 1) {
        return Err(fail(id, format!("the times to m_tA = 0.1: {ends:?}")));
    }
    Ok(())
}

/// Fig 7.15: t* against α (a finer grid at Full).
pub(super) fn fig7_15(fidelity: Fidelity) -> Result<Table, FigureError> {
    ALPHA.t_star(
        "fig7_15",
        "Time to reach a hold-up of A against the vibrational energy",
        fidelity,
    )
}

/// "For relatively low values of α, as the total vibrational energy increases, the times
/// required to reach a prescribed value of m_t decreases … However, there is a value of α that
/// minimizes the time to reach any intermediate value of m_tA, and further increases in α
/// actually increase the time required": t* falls from the first α of the grid to the second
/// at every level, and at each intermediate level (2.5 … 0.5) its minimum over α lies inside
/// the grid. (That "the decrease is more substantial as the final value of m_tA decreases"
/// holds only from m_tA = 2.5 to 1: caption.)
pub(super) fn check_fig7_15(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_15";
    let (xs, levels) = t_star(id, t)?;
    for (k, l) in levels.iter().enumerate() {
        if !(l[1] < l[0]) {
            return Err(fail(
                id,
                format!("level {k}: t* {l:?} does not fall at low alpha"),
            ));
        }
        let i = argmin(l);
        if k < 5 && !(i > 0 && i + 1 < l.len()) {
            return Err(fail(
                id,
                format!("level {k}: t* {l:?} is least at alpha = {}", xs[i]),
            ));
        }
    }
    Ok(())
}

/// Fig 7.16: the profiles at m_tA = 3 for the five α.
pub(super) fn fig7_16(fidelity: Fidelity) -> Result<Table, FigureError> {
    ALPHA.profiles(
        "fig7_16",
        "Profiles at m_tA = 3 for five vibrational energies",
        fidelity,
    )
}

/// "These profiles have the same qualitative features as those shown in Figures 7.6 and 7.7 (at
/// the early stages of sieving) … increasing the total vibrational energy α makes the flows more
/// thermalized, more dilute, and faster": every bed has the three layers; w at the mesh rises
/// with α, ν at the mesh and the largest ν fall, and the bed grows deeper.
pub(super) fn check_fig7_16(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_16";
    let b = beds(id, t)?;
    monotone(id, "w at the mesh against alpha", &b.w0, true)?;
    monotone(id, "nu at the mesh against alpha", &b.nu0, false)?;
    monotone(id, "the largest nu against alpha", &b.nu_max, false)?;
    monotone(id, "the depth of the bed against alpha", &b.depth, true)
}

/// Fig 7.17: the velocities at m_tA = 3 for the five α.
pub(super) fn fig7_17(fidelity: Fidelity) -> Result<Table, FigureError> {
    ALPHA.velocities(
        "fig7_17",
        "Velocities at m_tA = 3 for five vibrational energies",
        fidelity,
    )
}

/// "Figure 7.17 shows the corresponding mean velocity profiles u_A and u_B with shapes similar
/// to those shown in Figure 7.7 … increasing the total vibrational energy α makes the flows …
/// faster": each profile has the shape of Fig 7.7 ([`super::shape::Velocity::falls`]
/// everywhere) and A's downward speed at the mesh grows with α. (B's largest downward speed
/// falls again at α = 3, and A's upward band almost vanishes at α = 0.5: caption.)
pub(super) fn check_fig7_17(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_17";
    monotone(id, "-u_A at the mesh against alpha", &speeds(id, t)?.down_a, true)
}

/// Fig 7.18: ṁ_A against m_tA for V_n² = 0, 1, 2, 3.
pub(super) fn fig7_18(fidelity: Fidelity) -> Result<Table, FigureError> {
    NORMAL.rates(
        "fig7_18",
        "Flow rate of A against its hold-up for four degrees of normal vibration",
        fidelity,
    )
}

/// "the flow rates decrease with decreasing mass hold-up … a sieve vibrating with more of its
/// energy distributed in the normal direction produces higher mass flow rates ṁ_A when the
/// mass hold-up m_tA is relatively large, but lower mass flow rates ṁ_A when the mass hold-up
/// m_tA is small": each curve falls with the hold-up; at m_tA = 3 ṁ_A rises with V_n²; at
/// m_tA = 0.1 purely normal vibration (V_n² = 3) gives less than purely tangential (0), and ṁ_A
/// falls with V_n² from 1 to 3 (V_n² = 0 is below V_n² = 1 there: caption).
pub(super) fn check_fig7_18(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_18";
    let r = rates(id, t)?;
    monotone(id, "m_dot_A at m_tA = 3 against Vn2", &r.row(r.m.len() - 1), true)?;
    let low = r.row(0);
    if !(low[low.len() - 1] < low[0]) {
        return Err(fail(id, format!("m_dot_A at m_tA = 0.1: {low:?}")));
    }
    monotone(
        id,
        "m_dot_A at m_tA = 0.1 for Vn2 >= 1",
        &low[after(&NORMAL, 0.0)..],
        false,
    )
}

/// Fig 7.19: the histories for the four V_n².
pub(super) fn fig7_19(fidelity: Fidelity) -> Result<Table, FigureError> {
    NORMAL.histories(
        "fig7_19",
        "Sieving histories for four degrees of normal vibration",
        fidelity,
    )
}

/// "Figure 7.19 shows the corresponding explicit time variations of mass hold-up m_tA and mass
/// flow rate ṁ_A": every history drains monotonically at a falling rate.
pub(super) fn check_fig7_19(t: &Table) -> Result<(), FigureError> {
    histories("fig7_19", t).map(|_| ())
}

/// Fig 7.20: t* against V_n².
pub(super) fn fig7_20(fidelity: Fidelity) -> Result<Table, FigureError> {
    NORMAL.t_star(
        "fig7_20",
        "Time to reach a hold-up of A against the degree of normal vibration",
        fidelity,
    )
}

/// "Typically there is an optimum value of V_n² that minimizes the time to reach a prescribed
/// intermediate value of m_tA … However, according to Figure 7.20 the time required to reach
/// any intermediate value of mass hold-up m_tA depends only modestly on the value of V_n²": at
/// most (three or more) of the five intermediate levels the least t* over V_n² lies inside the
/// grid; at every level the slowest V_n² takes less than 1.5 times the fastest's time (our
/// reading of "modestly"; ours at most 1.33, at m_tA = 2.5).
pub(super) fn check_fig7_20(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_20";
    let (xs, levels) = t_star(id, t)?;
    let inside = levels[..5]
        .iter()
        .filter(|l| {
            let i = argmin(l);
            i > 0 && i + 1 < xs.len()
        })
        .count();
    if inside < 3 {
        return Err(fail(
            id,
            format!("an optimum Vn2 inside the grid at {inside} of 5 levels"),
        ));
    }
    for (k, l) in levels.iter().enumerate() {
        if !(spread(l) < 0.5) {
            return Err(fail(id, format!("level {k}: t* {l:?} varies by {}", spread(l))));
        }
    }
    Ok(())
}

/// Fig 7.21: the profiles at m_tA = 3 for the four V_n².
pub(super) fn fig7_21(fidelity: Fidelity) -> Result<Table, FigureError> {
    NORMAL.profiles(
        "fig7_21",
        "Profiles at m_tA = 3 for four degrees of normal vibration",
        fidelity,
    )
}

/// "In all cases, there is a region of several particle diameters within the sieve that is
/// occupied entirely by small particles A, as well as a layer of small particles trapped at
/// the top of the assembly … As the tangential vibrations are converted to normal vibrations,
/// the assemblies become significantly more thermalized … The region populated only by small
/// particles immediately above the sieve becomes deeper and more dilute; the transition to the
/// region of large particles becomes more mixed; and the trapped layer of small particles at
/// the top of the assemblies remains": every bed has the three layers; with V_n², w at the mesh
/// rises, the height where A's share of ν falls below 0.9 rises, ν_A at the mesh falls, and the
/// transition (A's share from 0.9 to 0.1) thickens.
pub(super) fn check_fig7_21(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_21";
    let b = beds(id, t)?;
    monotone(id, "w at the mesh against Vn2", &b.w0, true)?;
    monotone(id, "the top of the region of A alone against Vn2", &b.pure, true)?;
    monotone(id, "nu_A at the mesh against Vn2", &b.nu_a0, false)?;
    monotone(
        id,
        "the thickness of the transition against Vn2",
        &b.transition,
        true,
    )
}

/// Fig 7.22: the velocities at m_tA = 3 for the four V_n².
pub(super) fn fig7_22(fidelity: Fidelity) -> Result<Table, FigureError> {
    NORMAL.velocities(
        "fig7_22",
        "Velocities at m_tA = 3 for four degrees of normal vibration",
        fidelity,
    )
}

/// "For purely tangential vibrations the flows are only slightly thermalized and relatively
/// slow … As the tangential vibrations are converted to normal vibrations, the assemblies
/// become significantly more thermalized and faster": each profile has the shape of Fig 7.7
/// ([`super::shape::Velocity::falls`] everywhere); A's downward speed at the mesh, its largest
/// upward speed and B's largest downward speed all grow with V_n².
pub(super) fn check_fig7_22(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_22";
    let s = speeds(id, t)?;
    monotone(id, "-u_A at the mesh against Vn2", &s.down_a, true)?;
    monotone(id, "the largest upward u_A against Vn2", &s.up_a, true)?;
    monotone(id, "the largest downward speed of B against Vn2", &s.down_b, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::ch7::family::T_STAR_COLUMNS;

    fn t_star_table(rows: Vec<Vec<f64>>) -> Table {
        let mut columns = vec!["alpha"];
        columns.extend(T_STAR_COLUMNS);
        Table {
            id: "fig7_15",
            title: "test",
            equations: "",
            parameters: Vec::new(),
            columns,
            rows,
            significant_digits: 5,
            zero_floor: 0.0,
            plot: None,
        }
    }

    /// t* with a least value inside the α grid at every level passes; t* that falls all the way
    /// to α = 3 (no optimum) fails.
    #[test]
    fn the_t_star_check_needs_an_optimum_alpha() {
        let row = |a: f64, s: f64| {
            std::iter::once(a)
                .chain([1.0, 2.0, 3.0, 4.0, 5.0, 9.0].iter().map(|v| v * s))
                .collect::<Vec<f64>>()
        };
        let optimum = t_star_table(vec![row(0.5, 1.2), row(1.0, 1.0), row(3.0, 1.3)]);
        assert!(check_fig7_15(&optimum).is_ok());
        let falling = t_star_table(vec![row(0.5, 1.2), row(1.0, 1.0), row(3.0, 0.9)]);
        assert!(check_fig7_15(&falling).is_err());
    }
}
