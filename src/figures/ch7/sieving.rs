//! Figs 7.8–7.10 and 7.33: flows through a vibrating sieve (§7.5): ṁ_A against m_tA for three
//! spacings, the sieving histories, the times t* against the spacing, and the history when both
//! species pass.

use super::{
    DIGITS, Ledger, ZERO_FLOOR, column, common_parameters, err, fail, isotropic, line_plot, model, monotone,
    scene,
};
use crate::figures::{Fidelity, FigureError, Table};
use sieve_binary::{DrainEnd, DrainHistory, Model, QuasiSteady};
use solve::Preset;
use solve::march::MarchConfig;

/// The size ratio of the one-species-passing figures (Δ_B = Δ_A/r < 1 for Δ_A < 1.222).
const R: f64 = 1.222;
/// The initial hold-ups.
const M0: (f64, f64) = (3.0, 3.0);
/// The final hold-up of A.
const M_END: f64 = 0.1;
/// The t* levels of A (Fig 7.10), then the end.
const T_STAR_AT: [f64; 5] = [2.5, 2.0, 1.5, 1.0, 0.5];
/// Significant digits of a history's table: the march controls m(t) to rtol 1e-6, so times
/// and hold-ups are good to about five digits (a sixth would flip with the solver's noise).
const HISTORY_DIGITS: usize = 5;

fn march(fidelity: Fidelity) -> MarchConfig {
    let mut c = MarchConfig::preset(Preset::Default);
    if fidelity == Fidelity::Quick {
        c.rtol = 1e-4;
        c.atol = 1e-6;
    }
    c
}

fn holdups_a(fidelity: Fidelity) -> Vec<f64> {
    let n = match fidelity {
        Fidelity::Quick => 4,
        Fidelity::Full => 30,
    };
    (0..n)
        .map(|k| M0.0 - (M0.0 - M_END) * k as f64 / (n - 1) as f64)
        .collect()
}

/// ṁ_A at each m_tA of `ms` (descending), each solve warm from the last (cold where that fails).
fn rate_curve(
    id: &'static str,
    base: &Model,
    ms: &[f64],
    ledger: &mut Ledger,
) -> Result<Vec<f64>, FigureError> {
    let mut last: Option<QuasiSteady> = None;
    let mut out = Vec::with_capacity(ms.len());
    for &m in ms {
        let at = base.with_holdups(m, M0.1).map_err(err(id))?;
        let s = match &last {
            Some(p) => at.solve_near(p).or_else(|_| at.solve()),
            None => at.solve(),
        }
        .map_err(err(id))?;
        ledger.state(&s);
        out.push(s.m_dot[0]);
        last = Some(s);
    }
    Ok(out)
}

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
        cols.push(rate_curve(id, &base, &ms, &mut ledger)?);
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
    let cols: Vec<Vec<f64>> = FIG7_8_COLUMNS[1..]
        .iter()
        .map(|c| column(id, t, c).map(|v| v.iter().map(|p| p.1).collect()))
        .collect::<Result<_, _>>()?;
    for (k, c) in cols.iter().enumerate() {
        monotone(id, FIG7_8_COLUMNS[k + 1], c, true)?;
    }
    for i in 0..t.rows.len() {
        monotone(
            id,
            &format!("m_dot_A across Delta_A at m_tA = {}", t.rows[i][0]),
            &[cols[0][i], cols[1][i], cols[2][i]],
            true,
        )?;
    }
    Ok(())
}

/// The history of one scene from M0 to m_tA = M_END with the t* levels of A.
fn history(
    id: &'static str,
    m: &Model,
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<DrainHistory, FigureError> {
    let h = m
        .drain(DrainEnd::HoldupA(M_END), &T_STAR_AT, &[], &march(fidelity))
        .map_err(err(id))?;
    if h.stop != sieve_binary::HistoryStop::Reached {
        return Err(fail(id, format!("the history stopped: {:?}", h.stop)));
    }
    ledger.solves += h.solves;
    Ok(h)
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
    // The accepted points of each history, on the union of their times.
    let mut ts: Vec<f64> = hs.iter().flat_map(|h| h.points.iter().map(|p| p.t)).collect();
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    let n = hs.len();
    let rows = ts
        .iter()
        .map(|&t| {
            let mut row = vec![f64::NAN; 1 + 2 * n];
            row[0] = t;
            for (k, h) in hs.iter().enumerate() {
                if let Some(p) = h.points.iter().find(|p| p.t == t) {
                    row[1 + k] = p.m_t[0];
                    row[1 + n + k] = p.m_dot[0];
                }
            }
            row
        })
        .collect();
    let ends = hs
        .iter()
        .zip(DELTAS)
        .map(|(h, d)| {
            format!(
                "Delta_A = {d}: t*(m_tA = 0.1) = {:.4}",
                h.points.last().map_or(f64::NAN, |p| p.t)
            )
        })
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
    let mut ends = Vec::new();
    for k in 0..3 {
        let m = column(id, t, FIG7_9_COLUMNS[1 + k])?;
        let r = column(id, t, FIG7_9_COLUMNS[4 + k])?;
        monotone(
            id,
            FIG7_9_COLUMNS[1 + k],
            &m.iter().map(|p| p.1).collect::<Vec<_>>(),
            false,
        )?;
        monotone(
            id,
            FIG7_9_COLUMNS[4 + k],
            &r.iter().map(|p| p.1).collect::<Vec<_>>(),
            false,
        )?;
        ends.push(m.last().map_or(f64::NAN, |p| p.0));
    }
    monotone(id, "the time to m_tA = 0.1 across Delta_A", &ends, false)
}

const FIG7_10_COLUMNS: [&str; 7] = [
    "Delta_A", "t_mA2.5", "t_mA2.0", "t_mA1.5", "t_mA1.0", "t_mA0.5", "t_mA0.1",
];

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
        let h = history(id, &m, fidelity, &mut ledger)?;
        let mut row = vec![d];
        row.extend(h.t_star_a.iter().map(|(_, t)| t.unwrap_or(f64::NAN)));
        row.push(h.points.last().map_or(f64::NAN, |p| p.t));
        rows.push(row);
    }
    let mut parameters = vec![
        ("r", R.to_string()),
        ("alpha", "1 (isotropic)".into()),
        ("m_tA(0), m_tB", "3, 3".into()),
        ("march", format!("solve::march, rtol {:e}", march(fidelity).rtol)),
    ];
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    let ys: Vec<(usize, String)> = FIG7_10_COLUMNS[1..]
        .iter()
        .enumerate()
        .map(|(k, c)| (k + 1, c.replace("t_mA", "m_tA = ")))
        .collect();
    Ok(Table {
        id,
        title: "Time to reach a hold-up of A against the spacing",
        equations: "t* located as events of the march of (7.42)",
        parameters,
        columns: FIG7_10_COLUMNS.to_vec(),
        rows,
        significant_digits: HISTORY_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(crate::plot::PlotSpec {
            x: 0,
            ys,
            x_label: "Delta_A".into(),
            y_label: "t*".into(),
        }),
    })
}

/// "The time t* required to reach a prescribed value of m_t increases as the size of the holes
/// decreases, and becomes much more sensitive to changes in the spacing as the holes become
/// increasingly close to the size of the particles": t* falls with Δ_A at every level, and its
/// slope is steeper over the first interval than over the last.
pub(super) fn check_fig7_10(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_10";
    for c in &FIG7_10_COLUMNS[1..] {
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
