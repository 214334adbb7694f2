//! Figs 7.23–7.32: the sieve of Figs 7.8–7.10 (Δ_A = 1.1, α = 1, isotropic) with the hold-up
//! of the large species m_tB = 2, 3, 4 (Figs 7.23–7.27) and the size ratio r = 1.15, 1.2, 1.3
//! (Figs 7.28–7.32; Δ_B = Δ_A/r < 1: B cannot pass): ṁ_A against m_tA, the histories, t*
//! against the parameter, and the profiles and velocities at m_tA = 3.

use super::family::{Family, M0, R};
use super::shape::{beds, end, histories, interpolate, rates, speeds, spread, t_star};
use super::{fail, isotropic, monotone, scene};
use crate::figures::{Fidelity, FigureError, Table};

/// Figs 7.23–7.27: the hold-up of the large species m_tB.
const HOLDUP_B: Family = Family {
    name: "m_tB",
    tag: "mB",
    values: &[2.0, 3.0, 4.0],
    t_star_full: &[2.0, 2.5, 3.0, 3.5, 4.0],
    t_star_quick: &[2.0, 3.0, 4.0],
    t_star_accurate: false,
    scene: |m| scene(R, 0.95, 1.1, isotropic(1.0), (M0.0, m)),
    fixed: || {
        vec![
            ("r", R.to_string()),
            ("Delta_A", "1.1 (Delta_B = 0.9: B cannot pass)".into()),
            ("alpha", "1 (isotropic)".into()),
        ]
    },
};

/// Figs 7.28–7.32: the size ratio r.
const RATIO: Family = Family {
    name: "r",
    tag: "r",
    values: &[1.15, 1.2, 1.3],
    t_star_full: &[1.15, 1.175, 1.2, 1.225, 1.25, 1.275, 1.3],
    t_star_quick: &[1.15, 1.2, 1.3],
    t_star_accurate: true,
    scene: |r| scene(r, 0.95, 1.1, isotropic(1.0), M0),
    fixed: || {
        vec![
            ("Delta_A", "1.1 (Delta_B = Delta_A/r < 1: B cannot pass)".into()),
            ("alpha", "1 (isotropic)".into()),
            ("m_tB", "3".into()),
        ]
    },
};

/// Fig 7.23: ṁ_A against m_tA for m_tB = 2, 3, 4.
pub(super) fn fig7_23(fidelity: Fidelity) -> Result<Table, FigureError> {
    HOLDUP_B.rates(
        "fig7_23",
        "Flow rate of A against its hold-up for three hold-ups of B",
        fidelity,
    )
}

/// "the flow rates ṁ_A diminish as the mass holdup m_tA decreases … for a fixed instantaneous
/// value of m_tA, the corresponding mass flow rate ṁ_A increases with increasing m_tB … once
/// the assembly is segregated, … the degree of segregation actually increases as m_tB
/// increases": each curve falls with the hold-up; ṁ_A rises with m_tB at every m_tA; D rises
/// with m_tB at m_tA = 3 (at m_tA ≤ 0.2 it does not: caption).
pub(super) fn check_fig7_23(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_23";
    let r = rates(id, t)?;
    for i in 0..r.m.len() {
        monotone(
            id,
            &format!("m_dot_A against m_tB at m_tA = {}", r.m[i]),
            &r.row(i),
            true,
        )?;
    }
    monotone(id, "D against m_tB at m_tA = 3", &r.d_row(r.m.len() - 1), true)
}

/// Fig 7.24: the histories for the three m_tB.
pub(super) fn fig7_24(fidelity: Fidelity) -> Result<Table, FigureError> {
    HOLDUP_B.histories("fig7_24", "Sieving histories for three hold-ups of B", fidelity)
}

/// "The right panel actually shows that beyond a certain time the flow rates ṁ_A are smaller
/// for larger values of m_tB. However, the cumulative effect of higher flow rates before that
/// time is sufficient to ensure that the total time required to reach m_tA = .1 decreases with
/// increasing m_tB": every history drains at a falling rate; ṁ_A rises with m_tB at t = 0 and
/// falls with it at the first end (the largest m_tB's; the others' ṁ_A(t) interpolated
/// linearly between their points); the time to m_tA = 0.1 falls with m_tB.
pub(super) fn check_fig7_24(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_24";
    let hs = histories(id, t)?;
    let ends: Vec<f64> = hs.iter().map(|h| end(h)).collect();
    monotone(id, "the time to m_tA = 0.1 against m_tB", &ends, false)?;
    let at = |when: f64| -> Result<Vec<f64>, FigureError> {
        hs.iter()
            .map(|h| {
                let c: Vec<(f64, f64)> = h.iter().map(|p| (p.0, p.2)).collect();
                interpolate(&c, when).ok_or_else(|| fail(id, format!("no m_dot_A at t = {when}")))
            })
            .collect()
    };
    monotone(id, "m_dot_A against m_tB at t = 0", &at(0.0)?, true)?;
    let first = ends.iter().fold(f64::INFINITY, |m, e| m.min(*e));
    monotone(
        id,
        &format!("m_dot_A against m_tB at t = {first}"),
        &at(first)?,
        false,
    )
}

/// Fig 7.25: t* against m_tB.
pub(super) fn fig7_25(fidelity: Fidelity) -> Result<Table, FigureError> {
    HOLDUP_B.t_star(
        "fig7_25",
        "Time to reach a hold-up of A against the hold-up of B",
        fidelity,
    )
}

/// "In all cases, the time to reach a prescribed value of m_tA decreases as the total mass
/// hold-up m_tB increases": t* falls with m_tB at every level.
pub(super) fn check_fig7_25(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_25";
    let (_, levels) = t_star(id, t)?;
    for (k, l) in levels.iter().enumerate() {
        monotone(id, &format!("t* of level {k} against m_tB"), l, false)?;
    }
    Ok(())
}

/// Fig 7.26: the profiles at m_tA = 3 for the three m_tB.
pub(super) fn fig7_26(fidelity: Fidelity) -> Result<Table, FigureError> {
    HOLDUP_B.profiles(
        "fig7_26",
        "Profiles at m_tA = 3 for three hold-ups of B",
        fidelity,
    )
}

/// "As m_tB increases, the region dominated by the presence of small particles A (near the
/// sieve) and the region dominated by large particles B (above it) become more segregated, and
/// the transition between the two regions becomes more distinct. Interestingly, at this value
/// of m_tA (= 3.0), adding more large particles B does not lower the granular temperature of
/// the mixture significantly": every bed has the three layers; D (from the table) rises with
/// m_tB and the transition thins (at m_tB = 2 A's share never falls below 0.1: no region of B
/// alone); w at the mesh falls by less than 10 % from m_tB = 2 to 4 (our reading of "not
/// significantly"; ours 4 %, while the mass on the sieve grows from 5 to 7).
pub(super) fn check_fig7_26(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_26";
    let b = beds(id, t)?;
    monotone(id, "D against m_tB", &b.d, true)?;
    monotone(
        id,
        "the thickness of the transition against m_tB",
        &b.transition,
        false,
    )?;
    let (first, last) = (b.w0[0], b.w0[b.w0.len() - 1]);
    if !(last < first && last > 0.9 * first) {
        return Err(fail(id, format!("w at the mesh: {:?}", b.w0)));
    }
    Ok(())
}

/// Fig 7.27: the velocities at m_tA = 3 for the three m_tB.
pub(super) fn fig7_27(fidelity: Fidelity) -> Result<Table, FigureError> {
    HOLDUP_B.velocities(
        "fig7_27",
        "Velocities at m_tA = 3 for three hold-ups of B",
        fidelity,
    )
}

/// "Figure 7.27 shows the corresponding mean velocity profiles u_A and u_B with shapes similar
/// to those shown in Figure 7.7": each profile has its shape ([`super::shape::Velocity::falls`]
/// everywhere). (At m_tB = 2 no A rises anywhere: caption.)
pub(super) fn check_fig7_27(t: &Table) -> Result<(), FigureError> {
    speeds("fig7_27", t).map(|_| ())
}

/// Fig 7.28: ṁ_A against m_tA for r = 1.15, 1.2, 1.3.
pub(super) fn fig7_28(fidelity: Fidelity) -> Result<Table, FigureError> {
    RATIO.rates(
        "fig7_28",
        "Flow rate of A against its hold-up for three size ratios",
        fidelity,
    )
}

/// "Initially, when m_tA = 3, the mixture is highly segregated for all values of r shown. The
/// region near the sieve is populated entirely by small particles A and is therefore identical
/// in all three cases. Consequently Figure 7.28 indicates that the flow rates are identical …
/// at any intermediate value of m_tA, both the degree of segregation and the flow rates
/// increase with increasing values of r": each curve falls with the hold-up; at m_tA = 3 the
/// rates agree to 1 % (ours 0.03 %); D rises with r at every m_tA; ṁ_A rises with r at every
/// m_tA from 1 to 2.5 (the intermediate t* levels; at m_tA ≤ 0.5 r = 1.3 falls below r = 1.2:
/// caption).
pub(super) fn check_fig7_28(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_28";
    let r = rates(id, t)?;
    let top = r.row(r.m.len() - 1);
    if !(spread(&top) < 0.01) {
        return Err(fail(id, format!("m_dot_A at m_tA = 3: {top:?}")));
    }
    for i in 0..r.m.len() {
        monotone(
            id,
            &format!("D against r at m_tA = {}", r.m[i]),
            &r.d_row(i),
            true,
        )?;
        if (1.0..=2.5).contains(&r.m[i]) {
            monotone(
                id,
                &format!("m_dot_A against r at m_tA = {}", r.m[i]),
                &r.row(i),
                true,
            )?;
        }
    }
    Ok(())
}

/// Fig 7.29: the histories for the three r.
pub(super) fn fig7_29(fidelity: Fidelity) -> Result<Table, FigureError> {
    RATIO.histories("fig7_29", "Sieving histories for three size ratios", fidelity)
}

/// "Figure 7.29 shows the corresponding explicit time variations of mass hold-up m_tA and mass
/// flow rate ṁ_A": every history drains monotonically at a falling rate.
pub(super) fn check_fig7_29(t: &Table) -> Result<(), FigureError> {
    histories("fig7_29", t).map(|_| ())
}

/// Fig 7.30: t* against r.
pub(super) fn fig7_30(fidelity: Fidelity) -> Result<Table, FigureError> {
    RATIO.t_star(
        "fig7_30",
        "Time to reach a hold-up of A against the size ratio",
        fidelity,
    )
}

/// "the times t* decrease, but only very slightly with increasing r": at each intermediate
/// level (2.5 … 0.5) t* falls with r. (How slightly is not asserted: over r = 1.15–1.3 it falls
/// by 0.2 % at m_tA = 2.5 but by 10 % at 0.5; at m_tA = 0.1 t* is least near r = 1.225:
/// caption.)
pub(super) fn check_fig7_30(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_30";
    let (_, levels) = t_star(id, t)?;
    for (k, l) in levels[..5].iter().enumerate() {
        monotone(id, &format!("t* of level {k} against r"), l, false)?;
    }
    Ok(())
}

/// Fig 7.31: the profiles at m_tA = 3 for the three r.
pub(super) fn fig7_31(fidelity: Fidelity) -> Result<Table, FigureError> {
    RATIO.profiles("fig7_31", "Profiles at m_tA = 3 for three size ratios", fidelity)
}

/// "At this initial stage of the sieving process, the species are almost perfectly segregated.
/// The profiles of solid fraction ν_A and ν_B and granular temperature w … at the sieve
/// corresponding to different values of r are nearly identical": every bed has the three
/// layers (A alone at the mesh); ν_A and w at the mesh agree to 1 % across r (ours 0.13 %,
/// 0.20 %).
pub(super) fn check_fig7_31(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_31";
    let b = beds(id, t)?;
    for (what, v) in [("nu_A", &b.nu_a0), ("w", &b.w0)] {
        if !(spread(v) < 0.01) {
            return Err(fail(id, format!("{what} at the mesh: {v:?}")));
        }
    }
    Ok(())
}

/// Fig 7.32: the velocities at m_tA = 3 for the three r.
pub(super) fn fig7_32(fidelity: Fidelity) -> Result<Table, FigureError> {
    RATIO.velocities(
        "fig7_32",
        "Velocities at m_tA = 3 for three size ratios",
        fidelity,
    )
}

/// "as well as the mean normal velocity u_A at the sieve corresponding to different values of
/// r are nearly identical": each profile has the shape of Fig 7.7
/// ([`super::shape::Velocity::falls`] everywhere), and u_A at the mesh agrees to 1 % across r
/// (ours 0.16 %). (At r = 1.3 no A rises anywhere: caption.)
pub(super) fn check_fig7_32(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_32";
    let mesh = speeds(id, t)?.down_a;
    if !(spread(&mesh) < 0.01) {
        return Err(fail(id, format!("-u_A at the mesh: {mesh:?}")));
    }
    Ok(())
}
