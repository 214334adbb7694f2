//! Figs. 6.4, 6.8, 6.15: the quasi-steady flow rate ṁ₁ (6.34) against the hold-up m_t, for
//! three spacings Δ, three intensities α and four degrees of normal vibration V_n².

use super::{
    DELTA, Ledger, RATE_DIGITS, ZERO_FLOOR, columns, crossing, ends, fail, holdups, isotropic, line_plot,
    model, monotone, normal_fraction, rate_curve,
};
use crate::figures::{Fidelity, FigureError, Table};
use boundary::spec::StatisticalVibration;

/// The spacings of Figs 6.4–6.6.
const DELTAS: [f64; 3] = [1.05, 1.1, 1.15];
/// The intensities of Figs 6.8, 6.9.
const ALPHAS: [f64; 3] = [1.0, 2.0, 3.0];
/// The degrees of normal vibration of Figs 6.15, 6.16.
const VN2S: [f64; 4] = [0.0, 1.0, 2.0, 3.0];

const FIG6_4_COLUMNS: [&str; 4] = ["m_t", "m_dot_d1.05", "m_dot_d1.10", "m_dot_d1.15"];
const FIG6_8_COLUMNS: [&str; 4] = ["m_t", "m_dot_a1", "m_dot_a2", "m_dot_a3"];
const FIG6_15_COLUMNS: [&str; 5] = ["m_t", "m_dot_vn0", "m_dot_vn1", "m_dot_vn2", "m_dot_vn3"];

/// ṁ₁(m_t) for each (spacing, vibration) curve, rows in ascending m_t (the plot's order).
fn rate_table(
    id: &'static str,
    curves: &[((f64, f64), StatisticalVibration)],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<Vec<f64>>, FigureError> {
    let m_ts = holdups(fidelity);
    let mut cols = Vec::with_capacity(curves.len());
    for &(spacings, v) in curves {
        let base = model(id, spacings, v, m_ts[0])?;
        cols.push(rate_curve(id, &base, &m_ts, ledger)?);
    }
    let mut rows: Vec<Vec<f64>> = (0..m_ts.len())
        .map(|i| {
            std::iter::once(m_ts[i])
                .chain(cols.iter().map(|c| c[i]))
                .collect()
        })
        .collect();
    rows.reverse();
    Ok(rows)
}

fn table(
    id: &'static str,
    title: &'static str,
    columns: &[&'static str],
    legends: &[&str],
    rows: Vec<Vec<f64>>,
    mut parameters: Vec<(&'static str, String)>,
    ledger: &Ledger,
) -> Result<Table, FigureError> {
    parameters.extend(ledger.parameters(id)?);
    let ys: Vec<(usize, &str)> = legends.iter().enumerate().map(|(i, l)| (i + 1, *l)).collect();
    Ok(Table {
        id,
        title,
        equations: "(6.28)-(6.30), (6.32)-(6.34) corrected",
        parameters,
        columns: columns.to_vec(),
        rows,
        significant_digits: RATE_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(&ys, "m_t", "m_dot"),
    })
}

/// Fig 6.4: Δ = 1.05, 1.1, 1.15 at α = 1, isotropic vibration.
pub(super) fn fig6_4(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_4";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = DELTAS.iter().map(|&d| ((d, d), isotropic(1.0))).collect();
    let rows = rate_table(id, &curves, fidelity, &mut ledger)?;
    table(
        id,
        "Flow rate against hold-up for three spacings",
        &FIG6_4_COLUMNS,
        &["Delta = 1.05", "Delta = 1.1", "Delta = 1.15"],
        rows,
        vec![
            ("alpha", "1".into()),
            ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
            ("e = e_w", "0.9".into()),
        ],
        &ledger,
    )
}

/// "For any fixed Δ, the mass flow rate decreases as the mass hold-up decreases, and for any
/// value of mass hold-up m_t, the mass flow rate increases with spacing."
pub(super) fn check_fig6_4(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_4";
    ends(id, t)?;
    let c = columns(id, t, &FIG6_4_COLUMNS[1..])?;
    for (k, col) in c.iter().enumerate() {
        monotone(id, FIG6_4_COLUMNS[k + 1], col, true)?;
    }
    for (i, r) in t.rows.iter().enumerate() {
        monotone(
            id,
            &format!("m_dot across Delta at m_t = {}", r[0]),
            &[c[0][i], c[1][i], c[2][i]],
            true,
        )?;
    }
    Ok(())
}

/// Fig 6.8: α = 1, 2, 3 at Δ = 1.1, isotropic vibration.
pub(super) fn fig6_8(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_8";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = ALPHAS.iter().map(|&a| ((DELTA, DELTA), isotropic(a))).collect();
    let rows = rate_table(id, &curves, fidelity, &mut ledger)?;
    let m: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let a1: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    let a3: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    let cross = crossing(&m, &a3, &a1).map_or("none in the range".to_string(), |x| format!("{x:.3}"));
    table(
        id,
        "Flow rate against hold-up for three vibration intensities",
        &FIG6_8_COLUMNS,
        &["alpha = 1", "alpha = 2", "alpha = 3"],
        rows,
        vec![
            ("Delta", DELTA.to_string()),
            ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
            ("e = e_w", "0.9".into()),
            (
                "m_t where alpha = 3 and alpha = 1 flow equally (linear interpolation)",
                cross,
            ),
        ],
        &ledger,
    )
}

/// "For fixed values of α, the flow rates decrease with decreasing mass hold-up … sieves with
/// higher vibrational energies yield higher mass flow rates when the mass hold-up is relatively
/// large, but they yield lower mass flow rates when the mass hold-up is relatively low": at
/// m_t = 20 ṁ rises with α; at m_t = 2 α = 3 flows slower than α = 1 and 2.
pub(super) fn check_fig6_8(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_8";
    let c = columns(id, t, &FIG6_8_COLUMNS[1..])?;
    for (k, col) in c.iter().enumerate() {
        monotone(id, FIG6_8_COLUMNS[k + 1], col, true)?;
    }
    let (lo, hi) = ends(id, t)?;
    monotone(
        id,
        "m_dot across alpha at the largest m_t",
        &[c[0][hi], c[1][hi], c[2][hi]],
        true,
    )?;
    if !(c[2][lo] < c[0][lo] && c[2][lo] < c[1][lo]) {
        return Err(fail(
            id,
            format!(
                "at m_t = {}: alpha = 3 does not flow slowest ({} vs {}, {})",
                t.rows[lo][0], c[2][lo], c[0][lo], c[1][lo]
            ),
        ));
    }
    Ok(())
}

/// Fig 6.15: V_n² = 0, 1, 2, 3 (V_τ² = 0, V_t² = 3 − V_n²) at α = 1, Δ = 1.1.
pub(super) fn fig6_15(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_15";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = VN2S
        .iter()
        .map(|&v| ((DELTA, DELTA), normal_fraction(1.0, v)))
        .collect();
    let rows = rate_table(id, &curves, fidelity, &mut ledger)?;
    let m: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let v0: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    let v3: Vec<f64> = rows.iter().map(|r| r[4]).collect();
    let cross = crossing(&m, &v3, &v0).map_or("none in the range".to_string(), |x| format!("{x:.3}"));
    table(
        id,
        "Flow rate against hold-up for four degrees of normal vibration",
        &FIG6_15_COLUMNS,
        &["V_n^2 = 0", "V_n^2 = 1", "V_n^2 = 2", "V_n^2 = 3"],
        rows,
        vec![
            ("alpha", "1".into()),
            ("Delta", format!("{DELTA} (caption: 1; text: 1.1)")),
            ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
            ("e = e_w", "0.9".into()),
            (
                "m_t where V_n^2 = 3 and V_n^2 = 0 flow equally (linear interpolation)",
                cross,
            ),
        ],
        &ledger,
    )
}

/// "the flow rates decrease with decreasing mass hold-up … sieves with higher vibrational
/// components in the normal direction yield higher mass flow rates when the mass hold-up is
/// relatively large, but this effect diminishes as the mass hold up decreases": ṁ rises with
/// V_n² at m_t = 20, and the ratio ṁ(V_n² = 3)/ṁ(V_n² = 0) is smaller at m_t = 2 than at 20.
pub(super) fn check_fig6_15(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_15";
    let c = columns(id, t, &FIG6_15_COLUMNS[1..])?;
    for (k, col) in c.iter().enumerate() {
        monotone(id, FIG6_15_COLUMNS[k + 1], col, true)?;
    }
    let (lo, hi) = ends(id, t)?;
    monotone(
        id,
        "m_dot across V_n^2 at the largest m_t",
        &[c[0][hi], c[1][hi], c[2][hi], c[3][hi]],
        true,
    )?;
    let (r_hi, r_lo) = (c[3][hi] / c[0][hi], c[3][lo] / c[0][lo]);
    if !(r_lo < r_hi) {
        return Err(fail(
            id,
            format!(
                "the advantage of normal vibration does not diminish: ratio {r_hi} at the largest m_t, {r_lo} at the smallest"
            ),
        ));
    }
    Ok(())
}
