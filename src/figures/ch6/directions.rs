//! Figs. 6.18, 6.22: the flow rate ṁ₁ against the vibration intensity α at m_t = 4 for
//! vibration in different directions: normal against tangential (Fig 6.18, Δ = 1.2), and
//! normal against tangential along either fibre direction of a sieve with unequal spacings
//! Δ_t = 1.1, Δ_τ = 1.2 (Fig 6.22).

use super::{
    Ledger, RATE_DIGITS, ZERO_FLOOR, alpha_curve, columns, crossing, ends, fail, line_plot, log_grid, model,
    vibration,
};
use crate::figures::{Fidelity, FigureError, Table};
use boundary::spec::StatisticalVibration;

/// The hold-up of Figs 6.18, 6.22.
const M_T: f64 = 4.0;

/// The α grid (log-spaced over [0.1, 10]).
fn alphas(fidelity: Fidelity) -> Vec<f64> {
    match fidelity {
        Fidelity::Full => log_grid(0.1, 10.0, 25),
        Fidelity::Quick => log_grid(0.1, 10.0, 7),
    }
}

/// Rows α, then ṁ₁ of each vibration direction.
fn alpha_rows(
    id: &'static str,
    spacings: (f64, f64),
    directions: &[StatisticalVibration],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), FigureError> {
    let a = alphas(fidelity);
    let mut cols = Vec::new();
    for &v in directions {
        let base = model(id, spacings, v, M_T)?;
        cols.push(alpha_curve(id, &base, &a, ledger)?);
    }
    Ok((a, cols))
}

fn rows_of(a: &[f64], cols: &[Vec<f64>]) -> Vec<Vec<f64>> {
    (0..a.len())
        .map(|i| std::iter::once(a[i]).chain(cols.iter().map(|c| c[i])).collect())
        .collect()
}

fn describe(x: Option<f64>) -> String {
    x.map_or("none in the range".to_string(), |x| format!("{x:.3}"))
}

const FIG6_18_COLUMNS: [&str; 3] = ["alpha", "m_dot_vn0", "m_dot_vn3"];

/// Fig 6.18: V_n² = 0 (V_t² = 3) and V_n² = 3 at Δ = 1.2, m_t = 4.
pub(super) fn fig6_18(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_18";
    let mut ledger = Ledger::default();
    let dirs = [vibration(1.0, 3.0, 0.0, 0.0), vibration(1.0, 0.0, 3.0, 0.0)];
    let (a, cols) = alpha_rows(id, (1.2, 1.2), &dirs, fidelity, &mut ledger)?;
    let mut parameters = vec![
        ("Delta", "1.2".into()),
        ("m_t", M_T.to_string()),
        ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
        (
            "alpha where the curves cross (linear interpolation)",
            describe(crossing(&a, &cols[0], &cols[1])),
        ),
    ];
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Flow rate against vibration intensity: normal and tangential",
        equations: "(6.34) corrected",
        parameters,
        columns: FIG6_18_COLUMNS.to_vec(),
        rows: rows_of(&a, &cols),
        significant_digits: RATE_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(&[(1, "V_n^2 = 0"), (2, "V_n^2 = 3")], "alpha", "m_dot"),
    })
}

/// "When α is relatively low … purely normal vibrations result in higher mass flow rate. But
/// at higher values of α … purely tangential vibrations result in higher mass flow rates": at
/// the smallest α normal flows faster, at the largest tangential does.
pub(super) fn check_fig6_18(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_18";
    let c = columns(id, t, &FIG6_18_COLUMNS)?;
    let (lo, hi) = ends(id, t)?;
    if !(c[2][lo] > c[1][lo] && c[1][hi] > c[2][hi]) {
        return Err(fail(
            id,
            format!(
                "no exchange: at alpha = {} normal {} vs tangential {}; at alpha = {} normal {} vs tangential {}",
                c[0][lo], c[2][lo], c[1][lo], c[0][hi], c[2][hi], c[1][hi]
            ),
        ));
    }
    Ok(())
}

const FIG6_22_COLUMNS: [&str; 4] = ["alpha", "m_dot_vn3", "m_dot_vt3", "m_dot_vtau3"];

/// Fig 6.22: V_n² = 3, V_t² = 3, V_τ² = 3 at Δ_t = 1.1, Δ_τ = 1.2, m_t = 4.
pub(super) fn fig6_22(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_22";
    let mut ledger = Ledger::default();
    let dirs = [
        vibration(1.0, 0.0, 3.0, 0.0),
        vibration(1.0, 3.0, 0.0, 0.0),
        vibration(1.0, 0.0, 0.0, 3.0),
    ];
    let (a, cols) = alpha_rows(id, (1.1, 1.2), &dirs, fidelity, &mut ledger)?;
    let mut parameters = vec![
        ("Delta_t", "1.1".into()),
        ("Delta_tau", "1.2".into()),
        ("m_t", M_T.to_string()),
        (
            "alpha where V_t^2 = 3 and V_tau^2 = 3 cross (linear interpolation)",
            describe(crossing(&a, &cols[1], &cols[2])),
        ),
        (
            "alpha where V_n^2 = 3 and V_t^2 = 3 cross",
            describe(crossing(&a, &cols[0], &cols[1])),
        ),
    ];
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Flow rate against vibration intensity on unequal spacings, by direction",
        equations: "(6.34) corrected, (6.60) with Delta_t != Delta_tau",
        parameters,
        columns: FIG6_22_COLUMNS.to_vec(),
        rows: rows_of(&a, &cols),
        significant_digits: RATE_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[(1, "V_n^2 = 3"), (2, "V_t^2 = 3"), (3, "V_tau^2 = 3")],
            "alpha",
            "m_dot",
        ),
    })
}

/// "when α is low the flow rates are higher due to shaking in the direction in which the
/// spacing is smallest (V_t² = 3), and when α is high the flow rates are higher due to shaking
/// in the direction in which the spacing is largest (V_τ² = 3) … purely normal vibrations
/// V_n² = 3 … enhance the flows more effectively (than tangential vibrations) when α is low,
/// and less effectively when α is high": at the smallest α, normal > V_t² = 3 > V_τ² = 3; at
/// the largest, the order is reversed.
pub(super) fn check_fig6_22(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_22";
    let c = columns(id, t, &FIG6_22_COLUMNS)?;
    let (lo, hi) = ends(id, t)?;
    let low = c[1][lo] > c[2][lo] && c[2][lo] > c[3][lo];
    let high = c[1][hi] < c[2][hi] && c[2][hi] < c[3][hi];
    if !(low && high) {
        return Err(fail(
            id,
            format!(
                "orders at alpha = {}: {:?}; at alpha = {}: {:?}",
                c[0][lo], &t.rows[lo], c[0][hi], &t.rows[hi]
            ),
        ));
    }
    Ok(())
}
