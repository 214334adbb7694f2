//! Figs. 6.5, 6.9, 6.16 (draining histories m_t(t), ṁ(t) from m_t = 20 to 2) and Figs. 6.6,
//! 6.10, 6.19 (the times t* to reach m_t = 16, 12, 8, 4, 2 against Δ, α and V_n²). Each
//! history is `sieve_mono::Model::drain`; each curve is tabulated at the times its history
//! reaches the hold-ups of the grid (events of the march), with ṁ₁ at those hold-ups.

use super::{
    DELTA, Ledger, M_END, M0, T_STAR_AT, T_STAR_COLUMNS, ZERO_FLOOR, columns, curve, ends, fail, history,
    holdups, isotropic, line_plot, model, monotone, normal_fraction, rate_curve, time_digits, union_rows,
};
use crate::figures::{Fidelity, FigureError, Table};
use boundary::spec::StatisticalVibration;

/// The march's looser tolerance (the Fast preset's rtol, 1e-4) times the initial hold-up: the
/// slack of the mass bracket, since each tabulated hold-up's time is located to it.
const MASS_SLACK: f64 = 1e-4 * M0;

/// The histories of `curves` tabulated together ([`union_rows`]): columns t, then m_t and ṁ
/// of each curve.
fn history_rows(
    id: &'static str,
    curves: &[((f64, f64), StatisticalVibration)],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<Vec<f64>>, FigureError> {
    let m_ts = holdups(fidelity);
    let mut points = Vec::with_capacity(curves.len());
    for &(spacings, v) in curves {
        let base = model(id, spacings, v, M0)?;
        let times = super::history(id, &base, &m_ts, fidelity, ledger)?;
        let rates = rate_curve(id, &base, &m_ts, ledger)?;
        points.push(
            (0..m_ts.len())
                .map(|i| (times[i], vec![m_ts[i], rates[i]]))
                .collect::<Vec<_>>(),
        );
    }
    Ok(union_rows(&points))
}

fn history_table(
    id: &'static str,
    title: &'static str,
    columns: Vec<&'static str>,
    legends: &[&str],
    rows: Vec<Vec<f64>>,
    fidelity: Fidelity,
    (mut parameters, ledger): (Vec<(&'static str, String)>, &Ledger),
) -> Result<Table, FigureError> {
    parameters.push((
        "march",
        format!(
            "{:?} (rtol {:e})",
            super::march(fidelity).method,
            super::march(fidelity).rtol
        ),
    ));
    parameters.extend(ledger.parameters(id)?);
    let ys: Vec<(usize, &str)> = legends.iter().enumerate().map(|(i, l)| (i + 1, *l)).collect();
    Ok(Table {
        id,
        title,
        equations: "dm_t/dt = -m_dot(m_t) (6.35), m_dot of (6.34) corrected",
        parameters,
        columns,
        rows,
        significant_digits: time_digits(fidelity),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(&ys, "t", "m_t"),
    })
}

/// Each history of a union table (`m_t_*`, `m_dot_*` columns of one curve): starts at
/// (0, [`M0`]), m_t and ṁ fall with t, ends at [`M_END`], and conserves mass: ṁ falls along
/// the history, so m_t(0) − m_t(t_end) = ∫ṁ dt lies between the lower and upper Riemann sums
/// of ṁ on the tabulated times (within [`MASS_SLACK`]). Returns each curve's final time.
fn check_histories(
    id: &'static str,
    t: &Table,
    m_cols: &[&str],
    mdot_cols: &[&str],
) -> Result<Vec<f64>, FigureError> {
    let mut ends = Vec::with_capacity(m_cols.len());
    for (mc, dc) in m_cols.iter().zip(mdot_cols) {
        let m = curve(t, mc);
        let d = curve(t, dc);
        let (Some(first), Some(last)) = (m.first(), m.last()) else {
            return Err(fail(id, format!("{mc}: empty")));
        };
        if !(first.0 == 0.0 && first.1 == M0 && last.1 == M_END && d.len() == m.len()) {
            return Err(fail(id, format!("{mc}: starts at {first:?}, ends at {last:?}")));
        }
        monotone(id, mc, &m.iter().map(|p| p.1).collect::<Vec<_>>(), false)?;
        monotone(id, dc, &d.iter().map(|p| p.1).collect::<Vec<_>>(), false)?;
        let (mut lower, mut upper) = (0.0, 0.0);
        for w in d.windows(2) {
            let dt = w[1].0 - w[0].0;
            lower += w[1].1 * dt;
            upper += w[0].1 * dt;
        }
        let drained = M0 - M_END;
        if !(lower - MASS_SLACK <= drained && drained <= upper + MASS_SLACK) {
            return Err(fail(
                id,
                format!(
                    "{mc}: drained {drained} outside the Riemann bracket [{lower}, {upper}] of the integral of m_dot"
                ),
            ));
        }
        ends.push(last.0);
    }
    Ok(ends)
}

/// Fig 6.5: histories for Δ = 1.05, 1.1, 1.15 (α = 1, isotropic).
pub(super) fn fig6_5(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_5";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = [1.05, 1.1, 1.15]
        .iter()
        .map(|&d| ((d, d), isotropic(1.0)))
        .collect();
    let rows = history_rows(id, &curves, fidelity, &mut ledger)?;
    history_table(
        id,
        "Draining histories for three spacings",
        vec![
            "t",
            "m_t_d1.05",
            "m_t_d1.10",
            "m_t_d1.15",
            "m_dot_d1.05",
            "m_dot_d1.10",
            "m_dot_d1.15",
        ],
        &["Delta = 1.05", "Delta = 1.1", "Delta = 1.15"],
        rows,
        fidelity,
        (
            vec![("alpha", "1".into()), ("V_t^2 = V_n^2 = V_tau^2", "1".into())],
            &ledger,
        ),
    )
}

/// Every history conserves mass ([`check_histories`]); "the time to reach the final value
/// m_t = 2 of mass hold-up increases dramatically as the holes on the sieve get very small":
/// t(2) falls with Δ, and the ratio of consecutive times grows as Δ falls.
pub(super) fn check_fig6_5(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_5";
    ends(id, t)?;
    let ends = check_histories(
        id,
        t,
        &["m_t_d1.05", "m_t_d1.10", "m_t_d1.15"],
        &["m_dot_d1.05", "m_dot_d1.10", "m_dot_d1.15"],
    )?;
    monotone(id, "t(m_t = 2) across Delta", &ends, false)?;
    if !(ends[0] / ends[1] > ends[1] / ends[2]) {
        return Err(fail(
            id,
            format!("t(m_t = 2) = {ends:?}: the growth does not steepen as Delta falls"),
        ));
    }
    Ok(())
}

/// Fig 6.9: histories for α = 1, 2, 3 (Δ = 1.1, isotropic).
pub(super) fn fig6_9(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_9";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = [1.0, 2.0, 3.0]
        .iter()
        .map(|&a| ((DELTA, DELTA), isotropic(a)))
        .collect();
    let rows = history_rows(id, &curves, fidelity, &mut ledger)?;
    let ends: Vec<String> = (1..=3)
        .map(|c| {
            rows.iter()
                .rfind(|r| r[c].is_finite())
                .map_or("-".into(), |r| format!("{:.4e}", r[0]))
        })
        .collect();
    history_table(
        id,
        "Draining histories for three vibration intensities",
        vec![
            "t", "m_t_a1", "m_t_a2", "m_t_a3", "m_dot_a1", "m_dot_a2", "m_dot_a3",
        ],
        &["alpha = 1", "alpha = 2", "alpha = 3"],
        rows,
        fidelity,
        (
            vec![
                ("Delta", DELTA.to_string()),
                ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
                (
                    "t(m_t = 2) for alpha = 1, 2, 3 (the text: alpha = 2 first; not reproduced)",
                    ends.join(", "),
                ),
            ],
            &ledger,
        ),
    )
}

/// Every history conserves mass; at m_t = 20 the higher α flows faster (the text on Fig 6.8:
/// "higher vibrational energies yield higher mass flow rates when the mass hold-up is
/// relatively large"): ṁ at t = 0 (m_t = 20) rises with α. The text's "α = 2 reaches m_t = 2
/// first" is not asserted (not reproduced: α = 3 does; the times are in the parameters).
pub(super) fn check_fig6_9(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_9";
    ends(id, t)?;
    check_histories(
        id,
        t,
        &["m_t_a1", "m_t_a2", "m_t_a3"],
        &["m_dot_a1", "m_dot_a2", "m_dot_a3"],
    )?;
    let first: Vec<f64> = ["m_dot_a1", "m_dot_a2", "m_dot_a3"]
        .iter()
        .map(|c| curve(t, c).first().map_or(f64::NAN, |p| p.1))
        .collect();
    monotone(id, "m_dot at t = 0 across alpha", &first, true)
}

/// Fig 6.16: histories for V_n² = 0, 1, 2, 3 (V_τ² = 0, V_t² = 3 − V_n², α = 1, Δ = 1.1).
pub(super) fn fig6_16(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_16";
    let mut ledger = Ledger::default();
    let curves: Vec<_> = [0.0, 1.0, 2.0, 3.0]
        .iter()
        .map(|&v| ((DELTA, DELTA), normal_fraction(1.0, v)))
        .collect();
    let rows = history_rows(id, &curves, fidelity, &mut ledger)?;
    history_table(
        id,
        "Draining histories for four degrees of normal vibration",
        vec![
            "t",
            "m_t_vn0",
            "m_t_vn1",
            "m_t_vn2",
            "m_t_vn3",
            "m_dot_vn0",
            "m_dot_vn1",
            "m_dot_vn2",
            "m_dot_vn3",
        ],
        &["V_n^2 = 0", "V_n^2 = 1", "V_n^2 = 2", "V_n^2 = 3"],
        rows,
        fidelity,
        (
            vec![
                ("alpha", "1".into()),
                ("Delta", format!("{DELTA} (caption: 1; text: 1.1)")),
                ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
            ],
            &ledger,
        ),
    )
}

/// Every history conserves mass; ṁ at m_t = 20 rises with V_n² (the text on Fig 6.15) and the
/// overall time to m_t = 2 falls with V_n² (the text on Fig 6.19).
pub(super) fn check_fig6_16(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_16";
    ends(id, t)?;
    let ends = check_histories(
        id,
        t,
        &["m_t_vn0", "m_t_vn1", "m_t_vn2", "m_t_vn3"],
        &["m_dot_vn0", "m_dot_vn1", "m_dot_vn2", "m_dot_vn3"],
    )?;
    let first: Vec<f64> = ["m_dot_vn0", "m_dot_vn1", "m_dot_vn2", "m_dot_vn3"]
        .iter()
        .map(|c| curve(t, c).first().map_or(f64::NAN, |p| p.1))
        .collect();
    monotone(id, "m_dot at t = 0 across V_n^2", &first, true)?;
    monotone(id, "t(m_t = 2) across V_n^2", &ends, false)
}

/// t* at m_t = 16, 12, 8, 4, 2 for each scene of `scenes` (rows: the parameter, then the t*).
fn t_star_rows(
    id: &'static str,
    params: &[f64],
    scene: impl Fn(f64) -> ((f64, f64), StatisticalVibration),
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<Vec<f64>>, FigureError> {
    let m_ts: Vec<f64> = std::iter::once(M0).chain(T_STAR_AT).chain([M_END]).collect();
    params
        .iter()
        .map(|&p| {
            let (spacings, v) = scene(p);
            let base = model(id, spacings, v, M0)?;
            let times = history(id, &base, &m_ts, fidelity, ledger)?;
            Ok(std::iter::once(p).chain(times[1..].iter().copied()).collect())
        })
        .collect()
}

fn t_star_table(
    id: &'static str,
    title: &'static str,
    x: &'static str,
    rows: Vec<Vec<f64>>,
    fidelity: Fidelity,
    mut parameters: Vec<(&'static str, String)>,
    ledger: &Ledger,
) -> Result<Table, FigureError> {
    parameters.push(("m_t(t = 0)", M0.to_string()));
    parameters.push((
        "march",
        format!(
            "{:?} (rtol {:e})",
            super::march(fidelity).method,
            super::march(fidelity).rtol
        ),
    ));
    parameters.extend(ledger.parameters(id)?);
    let mut columns = vec![x];
    columns.extend(T_STAR_COLUMNS);
    Ok(Table {
        id,
        title,
        equations: "t* from dm_t/dt = -m_dot(m_t) (6.35), m_dot of (6.34) corrected",
        parameters,
        columns,
        rows,
        significant_digits: time_digits(fidelity),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[
                (1, "m_t = 16"),
                (2, "m_t = 12"),
                (3, "m_t = 8"),
                (4, "m_t = 4"),
                (5, "m_t = 2"),
            ],
            x,
            "t*",
        ),
    })
}

/// Fig 6.6: t* against Δ (α = 1, isotropic).
pub(super) fn fig6_6(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_6";
    let deltas: Vec<f64> = match fidelity {
        Fidelity::Full => (0..=13).map(|k| 1.04 + 0.02 * k as f64).collect(),
        Fidelity::Quick => vec![1.05, 1.1, 1.15, 1.2],
    };
    let mut ledger = Ledger::default();
    let rows = t_star_rows(id, &deltas, |d| ((d, d), isotropic(1.0)), fidelity, &mut ledger)?;
    t_star_table(
        id,
        "Time to reach a hold-up against the spacing",
        "Delta",
        rows,
        fidelity,
        vec![("alpha", "1".into()), ("V_t^2 = V_n^2 = V_tau^2", "1".into())],
        &ledger,
    )
}

/// "the time required to reach a prescribed value of m_t increases as the size of the holes
/// decreases … t* becomes much more sensitive to changes in the spacing as the holes become
/// increasingly close to the size of the particles": each t* falls with Δ, and the magnitude
/// of its slope between neighbouring spacings grows as Δ falls.
pub(super) fn check_fig6_6(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_6";
    ends(id, t)?;
    let d = t.values("Delta");
    for (k, col) in columns(id, t, &T_STAR_COLUMNS)?.iter().enumerate() {
        monotone(id, T_STAR_COLUMNS[k], col, false)?;
        let slopes: Vec<f64> = (1..d.len())
            .map(|i| (col[i - 1] - col[i]) / (d[i] - d[i - 1]))
            .collect();
        monotone(
            id,
            &format!("|dt*/dDelta| of {}", T_STAR_COLUMNS[k]),
            &slopes,
            false,
        )?;
    }
    Ok(())
}

/// Fig 6.10: t* against α (Δ = 1.1, isotropic).
pub(super) fn fig6_10(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_10";
    let alphas: Vec<f64> = match fidelity {
        Fidelity::Full => vec![0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0],
        Fidelity::Quick => vec![0.25, 1.0, 3.0, 8.0],
    };
    let mut ledger = Ledger::default();
    let rows = t_star_rows(
        id,
        &alphas,
        |a| ((DELTA, DELTA), isotropic(a)),
        fidelity,
        &mut ledger,
    )?;
    t_star_table(
        id,
        "Time to reach a hold-up against the vibration intensity",
        "alpha",
        rows,
        fidelity,
        vec![
            ("Delta", DELTA.to_string()),
            ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
        ],
        &ledger,
    )
}

/// "For relatively low values of α, as the total vibrational energy increases from zero, the
/// times required to reach a prescribed value of m_t decrease dramatically. As α continues to
/// increase, the times decrease at much lower rate, and for relatively low values of m_t, the
/// times actually increase with increasing α": every t* falls from the smallest α to α = 1,
/// its slope there is steeper than anywhere beyond α = 1; t*(m_t = 2) has its minimum inside
/// the range, and the α of each t*'s smallest tabulated value does not rise as the prescribed
/// m_t falls (16 → 2).
pub(super) fn check_fig6_10(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_10";
    ends(id, t)?;
    let a = t.values("alpha");
    let Some(one) = a.iter().position(|&x| x == 1.0) else {
        return Err(fail(id, "no row at alpha = 1".into()));
    };
    for (k, col) in columns(id, t, &T_STAR_COLUMNS)?.iter().enumerate() {
        monotone(id, T_STAR_COLUMNS[k], &col[..=one], false)?;
        let slope = |i: usize| (col[i] - col[i - 1]) / (a[i] - a[i - 1]);
        let steepest_low = (1..=one).map(slope).fold(f64::INFINITY, f64::min);
        let steepest_high = (one + 1..a.len()).map(slope).fold(f64::INFINITY, f64::min);
        if !(steepest_low < steepest_high) {
            return Err(fail(
                id,
                format!(
                    "{}: slope below alpha = 1 ({steepest_low}) not steeper than above ({steepest_high})",
                    T_STAR_COLUMNS[k]
                ),
            ));
        }
    }
    let argmins: Vec<f64> = columns(id, t, &T_STAR_COLUMNS)?
        .iter()
        .map(|col| {
            let i = (0..col.len())
                .min_by(|&i, &j| col[i].total_cmp(&col[j]))
                .unwrap_or(0);
            a[i]
        })
        .collect();
    let last = a.len() - 1;
    if !(argmins[4] < a[last] && argmins.windows(2).all(|w| w[1] <= w[0])) {
        return Err(fail(
            id,
            format!("alpha of the smallest t* for m_t = 16, 12, 8, 4, 2: {argmins:?}"),
        ));
    }
    Ok(())
}

/// Fig 6.19: t* against V_n² (V_τ² = 0, V_t² = 3 − V_n², α = 1, Δ = 1.1).
pub(super) fn fig6_19(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_19";
    let vn2s: Vec<f64> = match fidelity {
        Fidelity::Full => (0..=6).map(|k| 0.5 * k as f64).collect(),
        Fidelity::Quick => vec![0.0, 1.5, 3.0],
    };
    let mut ledger = Ledger::default();
    let rows = t_star_rows(
        id,
        &vn2s,
        |v| ((DELTA, DELTA), normal_fraction(1.0, v)),
        fidelity,
        &mut ledger,
    )?;
    t_star_table(
        id,
        "Time to reach a hold-up against the degree of normal vibration",
        "V_n^2",
        rows,
        fidelity,
        vec![
            ("alpha", "1".into()),
            ("Delta", format!("{DELTA} (caption: 1; text: 1.1)")),
            ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
        ],
        &ledger,
    )
}

/// "the *overall* time required to reach a lower value of mass hold-up decreases with
/// increasing normal component V_n²": every t* falls with V_n².
pub(super) fn check_fig6_19(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_19";
    ends(id, t)?;
    for (k, col) in columns(id, t, &T_STAR_COLUMNS)?.iter().enumerate() {
        monotone(id, T_STAR_COLUMNS[k], col, false)?;
    }
    Ok(())
}
