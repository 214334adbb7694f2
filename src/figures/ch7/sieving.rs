//! Figs 7.8–7.10 and 7.33: flows through a vibrating sieve (§7.5): ṁ_A against m_tA for three
//! spacings, the sieving histories, the times t* against the spacing, and the history when both
//! species pass.

use super::family::{
    Family, HISTORY_DIGITS, M0, R, T_STAR_COLUMNS, end_time, history, history_rows, holdups_a, march,
    rate_curve, t_star_plot, t_star_row,
};
use super::shape::{Profile, beds, end, histories, profile, rates, speeds, spread, tags};
use super::{
    DIGITS, Ledger, ZERO_FLOOR, column, common_parameters, fail, isotropic, line_plot, model, monotone, scene,
};
use crate::figures::{Fidelity, FigureError, Table};

const DELTAS: [f64; 3] = [1.05, 1.1, 1.15];
const FIG7_8_COLUMNS: [&str; 4] = ["m_tA", "m_dotA_d1.05", "m_dotA_d1.10", "m_dotA_d1.15"];

/// Fig 7.8: ṁ_A(m_tA) for Δ_A = 1.05, 1.1, 1.15 (r = 1.222, α = 1, m_tB = 3).
pub(super) fn fig7_8(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_8";
    let mut ledger = Ledger::default();
    let ms = holdups_a(fidelity);
    let mut cols = Vec::new();
    for d in DELTAS {
        let base = model(id, &scene(R, 0.95, d, isotropic(1.0), M0))?;
        let states = rate_curve(id, &base, &ms, &mut ledger)?;
        cols.push(states.iter().map(|s| s.m_dot[0]).collect::<Vec<_>>());
    }
    let mut rows: Vec<Vec<f64>> = (0..ms.len())
        .map(|i| std::iter::once(ms[i]).chain(cols.iter().map(|c| c[i])).collect())
        .collect();
    rows.reverse();
    let mut parameters = vec![
        ("r", R.to_string()),
        ("alpha", "1 (isotropic)".into()),
        ("m_tB", "3 (B cannot pass: Delta_B = Delta_A/r < 1)".into()),
    ];
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Flow rate of A against its hold-up for three spacings",
        equations: "(7.41) corrected at the quasi-steady states of section 7.3",
        parameters,
        columns: FIG7_8_COLUMNS.to_vec(),
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[(1, "Delta_A = 1.05"), (2, "Delta_A = 1.1"), (3, "Delta_A = 1.15")],
            "m_tA",
            "m_dot_A",
        ),
    })
}

/// "For any fixed Δ_A, the mass flow rate decreases as the mass hold-up decreases, and for any
/// value of mass hold-up m_t, the mass flow rate increases with spacing."
pub(super) fn check_fig7_8(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_8";
    let r = rates(id, t)?;
    for i in 0..r.m.len() {
        monotone(
            id,
            &format!("m_dot_A across Delta_A at m_tA = {}", r.m[i]),
            &r.row(i),
            true,
        )?;
    }
    Ok(())
}

const FIG7_9_COLUMNS: [&str; 7] = [
    "t",
    "mA_d1.05",
    "mA_d1.10",
    "mA_d1.15",
    "m_dotA_d1.05",
    "m_dotA_d1.10",
    "m_dotA_d1.15",
];

/// Fig 7.9: m_tA(t), ṁ_A(t) for the three spacings of Fig 7.8.
pub(super) fn fig7_9(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_9";
    let mut ledger = Ledger::default();
    let mut hs = Vec::new();
    for d in DELTAS {
        let m = model(id, &scene(R, 0.95, d, isotropic(1.0), M0))?;
        hs.push(history(id, &m, fidelity, &mut ledger)?);
    }
    let rows = history_rows(&hs);
    let ends = hs
        .iter()
        .zip(DELTAS)
        .map(|(h, d)| format!("Delta_A = {d}: t*(m_tA = 0.1) = {:.4}", end_time(h)))
        .collect::<Vec<_>>()
        .join("; ");
    let mut parameters = vec![
        ("r", R.to_string()),
        ("alpha", "1 (isotropic)".into()),
        ("m_tA(0), m_tB", "3, 3".into()),
        ("march", format!("solve::march, rtol {:e}", march(fidelity).rtol)),
        ("ends", ends),
    ];
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Sieving histories for three spacings",
        equations: "d m_tA/dt = -m_dot_A (7.42), integrated with error control",
        parameters,
        columns: FIG7_9_COLUMNS.to_vec(),
        rows,
        significant_digits: HISTORY_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[(1, "Delta_A = 1.05"), (2, "Delta_A = 1.1"), (3, "Delta_A = 1.15")],
            "t",
            "m_tA",
        ),
    })
}

/// Each history drains monotonically at a falling rate, and a wider spacing reaches m_tA = 0.1
/// sooner.
pub(super) fn check_fig7_9(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_9";
    let ends: Vec<f64> = histories(id, t)?.iter().map(|h| end(h)).collect();
    monotone(id, "the time to m_tA = 0.1 across Delta_A", &ends, false)
}

/// Fig 7.10: t* against Δ_A for m_tA = 2.5, 2, 1.5, 1, 0.5, 0.1 from 3.
pub(super) fn fig7_10(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_10";
    let mut ledger = Ledger::default();
    let deltas: Vec<f64> = match fidelity {
        Fidelity::Quick => vec![1.05, 1.1, 1.15],
        Fidelity::Full => vec![1.03, 1.04, 1.05, 1.07, 1.1, 1.13, 1.16, 1.2],
    };
    let mut rows = Vec::new();
    for d in deltas {
        let m = model(id, &scene(R, 0.95, d, isotropic(1.0), M0))?;
        rows.push(t_star_row(d, &history(id, &m, fidelity, &mut ledger)?));
    }
    let mut parameters = vec![
        ("r", R.to_string()),
        ("alpha", "1 (isotropic)".into()),
        ("m_tA(0), m_tB", "3, 3".into()),
        ("march", format!("solve::march, rtol {:e}", march(fidelity).rtol)),
    ];
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    let mut columns = vec!["Delta_A"];
    columns.extend(T_STAR_COLUMNS);
    Ok(Table {
        id,
        title: "Time to reach a hold-up of A against the spacing",
        equations: "t* located as events of the march of (7.42)",
        parameters,
        columns,
        rows,
        significant_digits: HISTORY_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: t_star_plot("Delta_A"),
    })
}

/// "The time t* required to reach a prescribed value of m_t increases as the size of the holes
/// decreases, and becomes much more sensitive to changes in the spacing as the holes become
/// increasingly close to the size of the particles": t* falls with Δ_A at every level, and its
/// slope is steeper over the first interval than over the last.
pub(super) fn check_fig7_10(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_10";
    for c in &T_STAR_COLUMNS {
        let v = column(id, t, c)?;
        monotone(id, c, &v.iter().map(|p| p.1).collect::<Vec<_>>(), false)?;
        let n = v.len();
        let first = (v[0].1 - v[1].1) / (v[1].0 - v[0].0);
        let last = (v[n - 2].1 - v[n - 1].1) / (v[n - 1].0 - v[n - 2].0);
        if !(first > last) {
            return Err(fail(
                id,
                format!("{c}: |dt*/dDelta| {first} near 1 is not above {last} at the widest spacing"),
            ));
        }
    }
    Ok(())
}

const FIG7_33_COLUMNS: [&str; 5] = ["t", "m_tA", "m_tB", "m_dotA", "m_dotB"];

/// Fig 7.33: both species pass (r = 1.02, Δ_A = 1.07), from 3 + 3 to m_tA = 0.1.
pub(super) fn fig7_33(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_33";
    let mut ledger = Ledger::default();
    let m = model(id, &scene(1.02, 0.95, 1.07, isotropic(1.0), M0))?;
    let h = history(id, &m, fidelity, &mut ledger)?;
    let rows = h
        .points
        .iter()
        .map(|p| vec![p.t, p.m_t[0], p.m_t[1], p.m_dot[0], p.m_dot[1]])
        .collect();
    let o = h
        .overtaking
        .ok_or_else(|| fail(id, "m_dot_B never overtakes m_dot_A".into()))?;
    let mut parameters = vec![
        ("r", "1.02".into()),
        ("Delta_A", "1.07 (Delta_B = 1.049: both pass)".into()),
        (
            "alpha",
            "1 (isotropic: the text; the caption has V_tau^2 = 0)".into(),
        ),
        ("march", format!("solve::march, rtol {:e}", march(fidelity).rtol)),
        (
            "m_dot_B overtakes m_dot_A",
            format!(
                "t = {:.4}: m_tA = {:.5}, m_tB = {:.5}, passed {:.4} of A and {:.4} of B, m_dot = {:.6e}",
                o.t, o.m_t[0], o.m_t[1], o.passed[0], o.passed[1], o.m_dot
            ),
        ),
    ];
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Both species passing",
        equations: "d(m_tA, m_tB)/dt = -(m_dot_A, m_dot_B) (7.42), integrated with error control",
        parameters,
        columns: FIG7_33_COLUMNS.to_vec(),
        rows,
        significant_digits: HISTORY_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(&[(3, "m_dot_A"), (4, "m_dot_B")], "t", "m_dot"),
    })
}

/// "initially the flow rate ṁ_A … is significantly higher than … ṁ_B … during these early
/// times the flow rate ṁ_B actually increases with time … For all times after approximately
/// two-thirds of species A but only about one-third of species B has passed through the sieve,
/// the flow rate ṁ_B is greater than ṁ_A": on the table, ṁ_A falls, ṁ_B rises over the first
/// step, the sign of ṁ_B − ṁ_A changes once, between rows where 0.6–0.75 of A and 0.28–0.4 of
/// B have passed (linear interpolation).
pub(super) fn check_fig7_33(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_33";
    let r = &t.rows;
    if r.len() < 3 {
        return Err(fail(id, format!("{} rows", r.len())));
    }
    if !(r[0][3] > 3.0 * r[0][4] && r[1][4] > r[0][4]) {
        return Err(fail(
            id,
            format!("the early rates: {:?} then {:?}", &r[0][3..], &r[1][3..]),
        ));
    }
    monotone(id, "m_dot_A", &r.iter().map(|x| x[3]).collect::<Vec<_>>(), false)?;
    let d: Vec<f64> = r.iter().map(|x| x[4] - x[3]).collect();
    let changes: Vec<usize> = (1..d.len())
        .filter(|&k| (d[k] > 0.0) != (d[k - 1] > 0.0))
        .collect();
    let [k] = changes.as_slice() else {
        return Err(fail(
            id,
            format!("m_dot_B - m_dot_A changes sign {} times", changes.len()),
        ));
    };
    let f = d[*k - 1] / (d[*k - 1] - d[*k]);
    let lerp = |c: usize| r[*k - 1][c] + f * (r[*k][c] - r[*k - 1][c]);
    let passed = [1.0 - lerp(1) / r[0][1], 1.0 - lerp(2) / r[0][2]];
    if !((0.6..0.75).contains(&passed[0]) && (0.28..0.4).contains(&passed[1])) {
        return Err(fail(
            id,
            format!("at the crossing {passed:?} of A and B have passed"),
        ));
    }
    Ok(())
}

/// Figs 7.11, 7.12: the spacings of Figs 7.8–7.10 at m_tA = 3.
const SPACING: Family = Family {
    name: "Delta_A",
    tag: "d",
    values: &DELTAS,
    t_star_full: &DELTAS,
    t_star_quick: &DELTAS,
    t_star_accurate: false,
    scene: |d| scene(R, 0.95, d, isotropic(1.0), M0),
    fixed: || {
        vec![
            ("r", R.to_string()),
            ("alpha", "1 (isotropic)".into()),
            ("m_tB", "3 (B cannot pass: Delta_B = Delta_A/r < 1)".into()),
        ]
    },
};

/// Fig 7.11: ν_A, ν_B, w, ν at m_tA = 3 for Δ_A = 1.05, 1.1, 1.15.
pub(super) fn fig7_11(fidelity: Fidelity) -> Result<Table, FigureError> {
    SPACING.profiles("fig7_11", "Profiles at m_tA = 3 for three spacings", fidelity)
}

/// "because of the relatively small changes in Δ_A, the curves are quantitatively
/// indistinguishable from one another" (while ṁ_A grows 7.5-fold from Δ_A = 1.05 to 1.15, Fig
/// 7.8): every bed has the three layers ([`super::shape::Profile::layered`]); at every height
/// of all three beds ν_A, ν_B and ν differ by less than a tenth of the figure's largest ν, and
/// w by less than 5 % (our reading of "indistinguishable" on the text's axes; ours: 0.041,
/// 0.036, 0.042 of 0.69, and 2.4 %).
pub(super) fn check_fig7_11(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_11";
    beds(id, t)?;
    let ps = tags(t, "nuA_")
        .iter()
        .map(|g| profile(id, t, g))
        .collect::<Result<Vec<_>, _>>()?;
    let scale = ps.iter().map(|p| p.nu_max()).fold(0.0, f64::max);
    let n = ps.iter().map(|p| p.y.len()).min().unwrap_or(0);
    for k in 0..n {
        let at = |f: &dyn Fn(&Profile) -> f64| ps.iter().map(f).collect::<Vec<f64>>();
        for (what, v) in [
            ("nu_A", at(&|p| p.nu_a[k])),
            ("nu_B", at(&|p| p.nu_b[k])),
            ("nu", at(&|p| p.nu_a[k] + p.nu_b[k])),
        ] {
            let d = v.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x))
                - v.iter().fold(f64::INFINITY, |m, x| m.min(*x));
            if !(d < 0.1 * scale) {
                return Err(fail(
                    id,
                    format!("{what} differs by {d} at Y = {} ({v:?})", ps[0].y[k]),
                ));
            }
        }
        let w = at(&|p| p.w[k]);
        if !(spread(&w) < 0.05) {
            return Err(fail(
                id,
                format!("w differs by {} at Y = {} ({w:?})", spread(&w), ps[0].y[k]),
            ));
        }
    }
    Ok(())
}

/// Fig 7.12: u_A, u_B at m_tA = 3 for the three spacings.
pub(super) fn fig7_12(fidelity: Fidelity) -> Result<Table, FigureError> {
    SPACING.velocities("fig7_12", "Velocities at m_tA = 3 for three spacings", fidelity)
}

/// "the corresponding mean velocity profiles u_A and u_B with shapes similar to those shown in
/// Figure 7.7. The both the downward (and upward) velocities increase with increased
/// spacing": each profile has the shape of Fig 7.7 at m_tA = 3 ([`super::shape::Velocity::falls`]
/// everywhere, and a band where A rises); the downward speed of A at the mesh, the largest
/// upward u_A and the largest downward speed of B all grow with Δ_A.
pub(super) fn check_fig7_12(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_12";
    let s = speeds(id, t)?;
    if !s.up_a.iter().all(|u| *u > 0.0) {
        return Err(fail(id, format!("the largest upward u_A: {:?}", s.up_a)));
    }
    monotone(id, "-u_A at the mesh against Delta_A", &s.down_a, true)?;
    monotone(id, "the largest upward u_A against Delta_A", &s.up_a, true)?;
    monotone(
        id,
        "the largest downward speed of B against Delta_A",
        &s.down_b,
        true,
    )
}
