//! Figs 7.2–7.5: segregation at an impenetrable vibrating mesh (§7.4): the profiles ν_A, ν_B,
//! w for sizes and inelasticities, and the degree of segregation D (7.46) corrected against the
//! hold-up, the vibration intensity and the degree of normal vibration.

use super::{
    DIGITS, Ledger, ZERO_FLOOR, column, common_parameters, fail, height_grid, isotropic, line_plot, model,
    monotone, profile_rows, scene, state, vibration,
};
use crate::figures::{Fidelity, FigureError, Table};
use boundary::spec::StatisticalVibration;
use sieve_binary::{Model, QuasiSteady};

/// The heights' spacing of the profile tables.
fn dy(fidelity: Fidelity) -> f64 {
    match fidelity {
        Fidelity::Quick => 0.5,
        Fidelity::Full => 0.1,
    }
}

/// One state of a profile figure: label, r, e_BB, Δ_A, vibration, (m_tA, m_tB).
type Case<'a> = (&'a str, f64, f64, f64, StatisticalVibration, (f64, f64));

/// A profile table of `cases`, with D, w_top and ν_max of each state in the parameters.
fn profile_table(
    id: &'static str,
    title: &'static str,
    cases: &[Case<'_>],
    columns: &[&'static str],
    mut parameters: Vec<(&'static str, String)>,
    fidelity: Fidelity,
) -> Result<Table, FigureError> {
    let mut ledger = Ledger::default();
    let mut states: Vec<(Model, QuasiSteady)> = Vec::new();
    for &(_, r, e_bb, delta, v, m) in cases {
        let mo = model(id, &scene(r, e_bb, delta, v, m))?;
        let s = state(id, &mo, &mut ledger)?;
        states.push((mo, s));
    }
    let ys = height_grid(&states, dy(fidelity));
    let rows = profile_rows(&states, &ys);
    let summary = states
        .iter()
        .zip(cases)
        .map(|((_, s), c)| {
            format!(
                "{}: D = {:.6}, w_top = {:.6}, ln(nu_B/nu_A)_top = {:.4}, beta = {:.4}, nu_max = {:.4}",
                c.0, s.segregation, s.top[0], s.top[1], s.base.depth, s.nu_max
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    parameters.push(("states", summary));
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    let n = cases.len();
    let legends: Vec<(usize, String)> = (0..n)
        .flat_map(|k| {
            [
                (1 + k, format!("nu_A {}", cases[k].0)),
                (1 + n + k, format!("nu_B {}", cases[k].0)),
            ]
        })
        .collect();
    Ok(Table {
        id,
        title,
        equations: "(7.2)-(7.21) with (7.6), (7.20) corrected; (7.28), (7.34) corrected at Y = 0",
        parameters,
        columns: columns.to_vec(),
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(crate::plot::PlotSpec {
            x: 0,
            ys: legends,
            x_label: "Y".into(),
            y_label: "nu_A, nu_B".into(),
        }),
    })
}

/// The values of a profile column at the mesh (row 0) and the finite column.
fn at_mesh(id: &'static str, t: &Table, col: &str) -> Result<f64, FigureError> {
    let c = column(id, t, col)?;
    match c.first() {
        Some((y, v)) if *y == 0.0 => Ok(*v),
        _ => Err(fail(id, format!("column {col} has no value at the mesh"))),
    }
}

const FIG7_2_COLUMNS: [&str; 13] = [
    "Y",
    "nuA_r1.00",
    "nuA_r1.05",
    "nuA_r1.10",
    "nuA_r1.15",
    "nuB_r1.00",
    "nuB_r1.05",
    "nuB_r1.10",
    "nuB_r1.15",
    "w_r1.00",
    "w_r1.05",
    "w_r1.10",
    "w_r1.15",
];

/// Fig 7.2: r = 1, 1.05, 1.1, 1.15 at Δ_A = 0.72, α = 1, e = 0.95, m = 1.5 each.
pub(super) fn fig7_2(fidelity: Fidelity) -> Result<Table, FigureError> {
    let cases: Vec<_> = [
        ("r = 1", 1.0),
        ("r = 1.05", 1.05),
        ("r = 1.1", 1.1),
        ("r = 1.15", 1.15),
    ]
    .iter()
    .map(|&(l, r)| (l, r, 0.95, 0.72, isotropic(1.0), (1.5, 1.5)))
    .collect();
    profile_table(
        "fig7_2",
        "Segregation by size at an impenetrable mesh",
        &cases,
        &FIG7_2_COLUMNS,
        vec![
            ("Delta_A", "0.72".into()),
            ("alpha", "1 (isotropic)".into()),
            ("m_tA = m_tB", "1.5".into()),
        ],
        fidelity,
    )
}

/// "When r = 1, the particles are identical … and the solid fraction profiles are the same. As
/// the size ratio r increases … the larger particles settle in greater numbers away from the
/// boundaries toward the middle region … whereas the smaller particles are most densely packed
/// near the vibrating surface": ν_A = ν_B at every height for r = 1; for r > 1 ν_A > ν_B at the
/// mesh, by more as r grows, and ν_B peaks inside the bed.
pub(super) fn check_fig7_2(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_2";
    let (a, b) = (column(id, t, "nuA_r1.00")?, column(id, t, "nuB_r1.00")?);
    for ((y, va), (_, vb)) in a.iter().zip(&b) {
        if !((va - vb).abs() <= 1e-6 * (va + vb) + 1e-12) {
            return Err(fail(id, format!("r = 1: nu_A = {va} and nu_B = {vb} at Y = {y}")));
        }
    }
    let mut excess = Vec::new();
    for r in ["1.05", "1.10", "1.15"] {
        let (ca, cb) = (format!("nuA_r{r}"), format!("nuB_r{r}"));
        let d = at_mesh(id, t, &ca)? - at_mesh(id, t, &cb)?;
        if !(d > 0.0) {
            return Err(fail(id, format!("r = {r}: nu_A - nu_B = {d} at the mesh")));
        }
        excess.push(d);
        let c = column(id, t, &cb)?;
        let top = c.last().map_or(0.0, |p| p.0);
        let peak = c.iter().max_by(|x, y| x.1.total_cmp(&y.1)).map_or(0.0, |p| p.0);
        if !(peak > 0.2 * top && peak < 0.8 * top) {
            return Err(fail(id, format!("r = {r}: nu_B peaks at Y = {peak} of {top}")));
        }
    }
    monotone(id, "nu_A - nu_B at the mesh against r", &excess, true)
}

const FIG7_3_COLUMNS: [&str; 10] = [
    "Y",
    "nuA_e0.95",
    "nuA_e0.90",
    "nuA_e0.85",
    "nuB_e0.95",
    "nuB_e0.90",
    "nuB_e0.85",
    "w_e0.95",
    "w_e0.90",
    "w_e0.85",
];

/// Fig 7.3: e_BB = 0.95, 0.9, 0.85 at r = 1, Δ_A = 0.9, m = 3 each.
pub(super) fn fig7_3(fidelity: Fidelity) -> Result<Table, FigureError> {
    let cases: Vec<_> = [("e_BB = 0.95", 0.95), ("e_BB = 0.9", 0.9), ("e_BB = 0.85", 0.85)]
        .iter()
        .map(|&(l, e)| (l, 1.0, e, 0.9, isotropic(1.0), (3.0, 3.0)))
        .collect();
    profile_table(
        "fig7_3",
        "Segregation by inelasticity at an impenetrable mesh",
        &cases,
        &FIG7_3_COLUMNS,
        vec![
            ("r", "1".into()),
            ("Delta_A", "0.9".into()),
            ("alpha", "1 (isotropic)".into()),
            ("m_tA = m_tB", "3".into()),
        ],
        fidelity,
    )
}

/// "When e_BB = 0.95 the particles are identical … As the particles of species B become more
/// dissipative … they increasingly concentrate in a region of higher temperatures near the
/// vibrating boundary, while … the more elastic particles of species A migrate to a region of
/// lower temperature much further away": identical profiles at e_BB = 0.95; ν_B > ν_A at the
/// mesh for 0.9 and 0.85, by a ratio that grows; the mesh is the hottest point.
pub(super) fn check_fig7_3(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_3";
    let (a, b) = (column(id, t, "nuA_e0.95")?, column(id, t, "nuB_e0.95")?);
    for ((y, va), (_, vb)) in a.iter().zip(&b) {
        if !((va - vb).abs() <= 1e-6 * (va + vb) + 1e-12) {
            return Err(fail(
                id,
                format!("e_BB = 0.95: nu_A = {va} and nu_B = {vb} at Y = {y}"),
            ));
        }
    }
    let mut ratio = Vec::new();
    for e in ["0.90", "0.85"] {
        let (va, vb) = (
            at_mesh(id, t, &format!("nuA_e{e}"))?,
            at_mesh(id, t, &format!("nuB_e{e}"))?,
        );
        if !(vb > va) {
            return Err(fail(
                id,
                format!("e_BB = {e}: nu_B = {vb} not above nu_A = {va} at the mesh"),
            ));
        }
        ratio.push(vb / va);
        let w = column(id, t, &format!("w_e{e}"))?;
        if !w.iter().all(|p| p.1 <= w[0].1) {
            return Err(fail(id, format!("e_BB = {e}: the mesh is not the hottest point")));
        }
    }
    monotone(id, "nu_B/nu_A at the mesh against 1 - e_BB", &ratio, true)
}

const FIG7_4_COLUMNS: [&str; 7] = [
    "Y",
    "nuA_r1.00",
    "nuA_r1.05",
    "nuB_r1.00",
    "nuB_r1.05",
    "w_r1.00",
    "w_r1.05",
];

/// Fig 7.4: r = 1, 1.05 at e_BB = 0.85, Δ_A = 0.9, m = 3 each.
pub(super) fn fig7_4(fidelity: Fidelity) -> Result<Table, FigureError> {
    let cases: Vec<_> = [("r = 1", 1.0), ("r = 1.05", 1.05)]
        .iter()
        .map(|&(l, r)| (l, r, 0.85, 0.9, isotropic(1.0), (3.0, 3.0)))
        .collect();
    profile_table(
        "fig7_4",
        "Size against inelasticity",
        &cases,
        &FIG7_4_COLUMNS,
        vec![
            ("e_BB", "0.85".into()),
            ("Delta_A", "0.9".into()),
            ("alpha", "1 (isotropic)".into()),
            ("m_tA = m_tB", "3".into()),
        ],
        fidelity,
    )
}

/// "When the species are of the same size (r = 1), the more dissipative particles (species B)
/// settle at the bottom … when the more dissipative particles B become just five percent larger
/// … the assembly rearranges itself with the larger particles B on the top and the smaller
/// particles A on the bottom."
pub(super) fn check_fig7_4(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_4";
    let (a1, b1) = (at_mesh(id, t, "nuA_r1.00")?, at_mesh(id, t, "nuB_r1.00")?);
    let (a5, b5) = (at_mesh(id, t, "nuA_r1.05")?, at_mesh(id, t, "nuB_r1.05")?);
    if !(b1 > a1 && a5 > b5) {
        return Err(fail(
            id,
            format!("at the mesh: r = 1 nu_A {a1}, nu_B {b1}; r = 1.05 nu_A {a5}, nu_B {b5}"),
        ));
    }
    Ok(())
}

/// D against one parameter: (x, D) rows.
fn d_table(
    id: &'static str,
    title: &'static str,
    x_name: &'static str,
    xs: &[f64],
    make: impl Fn(f64) -> (StatisticalVibration, (f64, f64)),
    parameters: Vec<(&'static str, String)>,
) -> Result<Table, FigureError> {
    let mut ledger = Ledger::default();
    let mut rows = Vec::new();
    for &x in xs {
        let (v, m) = make(x);
        let mo = model(id, &scene(1.15, 0.95, 0.72, v, m))?;
        let s = state(id, &mo, &mut ledger)?;
        rows.push(vec![x, s.segregation]);
    }
    let mut parameters = parameters;
    parameters.extend(common_parameters());
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title,
        equations: "(7.46) corrected: D = (1/2) int |nu_A/m_tA - nu_B/m_tB| dY",
        parameters,
        columns: vec![x_name, "D"],
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: line_plot(&[(1, "D")], x_name, "D"),
    })
}

fn grid(lo: f64, hi: f64, fidelity: Fidelity, full: usize) -> Vec<f64> {
    let n = match fidelity {
        Fidelity::Quick => 3,
        Fidelity::Full => full,
    };
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Fig 7.5, left: D against m_tA = m_tB from 1 to 3 (α = 1).
pub(super) fn fig7_5a(fidelity: Fidelity) -> Result<Table, FigureError> {
    d_table(
        "fig7_5a",
        "Degree of segregation against the hold-up",
        "m_t",
        &grid(1.0, 3.0, fidelity, 9),
        |m| (isotropic(1.0), (m, m)),
        vec![
            ("r", "1.15".into()),
            ("Delta_A", "0.72".into()),
            ("alpha", "1 (isotropic)".into()),
        ],
    )
}

/// Fig 7.5, middle: D against α from 0.5 to 1.5 (m = 1.5 each).
pub(super) fn fig7_5b(fidelity: Fidelity) -> Result<Table, FigureError> {
    d_table(
        "fig7_5b",
        "Degree of segregation against the vibration intensity",
        "alpha",
        &grid(0.5, 1.5, fidelity, 9),
        |a| (isotropic(a), (1.5, 1.5)),
        vec![
            ("r", "1.15".into()),
            ("Delta_A", "0.72".into()),
            ("m_tA = m_tB", "1.5".into()),
        ],
    )
}

/// Fig 7.5, right: D against V_n² from 0 to 3 (V_τ² = 0, α = 1, m = 1.5 each).
pub(super) fn fig7_5c(fidelity: Fidelity) -> Result<Table, FigureError> {
    d_table(
        "fig7_5c",
        "Degree of segregation against the degree of normal vibration",
        "Vn2",
        &grid(0.0, 3.0, fidelity, 7),
        |v| (vibration(1.0, 3.0 - v, v, 0.0), (1.5, 1.5)),
        vec![
            ("r", "1.15".into()),
            ("Delta_A", "0.72".into()),
            ("alpha", "1".into()),
            ("V_tau^2", "0".into()),
        ],
    )
}

fn check_d(id: &'static str, t: &Table, rising: bool) -> Result<(), FigureError> {
    let d: Vec<f64> = column(id, t, "D")?.iter().map(|p| p.1).collect();
    if !d.iter().all(|v| (0.0..=1.0).contains(v)) {
        return Err(fail(id, format!("D outside [0, 1]: {d:?}")));
    }
    monotone(id, "D", &d, rising)
}

/// "the degree of segregation decreases dramatically as the mass hold-ups m_tA = m_tB decrease
/// from 3 to 1.5": D rises with the hold-up from 1.5 to 3 (the statement's range; below it the
/// table goes on to m = 1, where D has a shallow minimum near 1.25, `docs/validation.md`), and
/// at least doubles from 1.5 to 3.
pub(super) fn check_fig7_5a(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_5a";
    let c = column(id, t, "D")?;
    if !c.iter().all(|p| (0.0..=1.0).contains(&p.1)) {
        return Err(fail(id, format!("D outside [0, 1]: {c:?}")));
    }
    let stated: Vec<f64> = c.iter().filter(|p| p.0 >= 1.5 - 1e-12).map(|p| p.1).collect();
    monotone(id, "D for m_t from 1.5 to 3", &stated, true)?;
    let at = |m: f64| c.iter().find(|p| (p.0 - m).abs() < 1e-12).map(|p| p.1);
    if let (Some(lo), Some(hi)) = (at(1.5), at(3.0))
        && !(hi > 2.0 * lo)
    {
        return Err(fail(
            id,
            format!("D(3) = {hi} is not dramatically above D(1.5) = {lo}"),
        ));
    }
    Ok(())
}

/// "as … the total vibrational energy α increases … the assemblies become less segregated".
pub(super) fn check_fig7_5b(t: &Table) -> Result<(), FigureError> {
    check_d("fig7_5b", t, false)
}

/// "as … the normal component V_n² of vibrational motion increases … the assemblies become
/// less segregated".
pub(super) fn check_fig7_5c(t: &Table) -> Result<(), FigureError> {
    check_d("fig7_5c", t, false)
}
