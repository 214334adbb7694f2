//! Figs. 6.11–6.13 and 6.17: the vibration that drains fastest. α_opt(m_t) maximizing ṁ₁
//! (`Model::optimum_alpha`, warm-started along the hold-ups by `optimum_alpha_near`), the
//! draining history with α = α_opt(m_t) at every instant (`Model::drain_optimal`), and the
//! optimum degree of normal vibration V_n² at fixed α (`Model::optimum_normal_fraction`).

use super::{
    DELTA, Ledger, M_END, M0, ZERO_FLOOR, alpha_curve, columns, ends, fail, history, isotropic, line_plot,
    log_grid, march, minimize, model, monotone, normal_fraction, optimum_digits, rate_curve, time_digits,
    vibration,
};
use crate::figures::{Fidelity, FigureError, Table};
use boundary::spec::StatisticalVibration;
use sieve_mono::optimum::ALPHA_RANGE;
use sieve_mono::{Model, SieveError};
use solve::march::{MarchEvent, QuasiSteady as MarchSystem, Stop};
use solve::minimize::{Extremum, MinimizeConfig, maximize, maximize_from};

/// The hold-ups of Fig 6.11's curves.
const FIG6_11_MT: [f64; 6] = [2.0, 4.0, 8.0, 12.0, 16.0, 20.0];
const FIG6_11_COLUMNS: [&str; 8] = [
    "alpha",
    "m_dot_mt2",
    "m_dot_mt4",
    "m_dot_mt8",
    "m_dot_mt12",
    "m_dot_mt16",
    "m_dot_mt20",
    "opt_of_m_t",
];
/// ṁ at α_opt is the best value the maximizer evaluated; a grid point can exceed it only by
/// the maximizer's error in f: (4·x_rtol)² of the Fast preset (1.6e-7) times the curvature of
/// ln ṁ in ln α (order 1), plus the solves' 1e-8 — so 1e-6 relative.
const OPT_SLACK: f64 = 1e-6;
/// The optimum V_n² is located within its bracket, ≤ 4(x_rtol·|x| + x_atol) at the looser
/// (Fast) preset: 4(1e-4·3 + 1e-6).
const VN2_TOL: f64 = 4.0 * (1e-4 * 3.0 + 1e-6);

/// The hold-ups of the α_opt and V_n² curves, ascending: every 2 from 2 to 20 at Full, three
/// at Quick.
fn opt_holdups(fidelity: Fidelity) -> Vec<f64> {
    match fidelity {
        Fidelity::Full => (1..=10).map(|k| 2.0 * k as f64).collect(),
        Fidelity::Quick => vec![2.0, 8.0, 20.0],
    }
}

/// ṁ₁ of `model` with the statistical vibration `v`, its state warm-started in w_top from
/// `w` (the last state solved, updated; `Model::solve_near`), a full solve where that fails.
/// `Model::optimum_alpha` warm-starts only within one optimization; this carries the warm
/// start across the hold-ups of a curve and records every state in the figure's ledger, which
/// makes the optimal drains of Figs 6.12, 6.13 cheaper (same states: each is the one
/// quasi-steady state, accepted by the same checks).
fn m_dot_with(
    model: &Model,
    v: StatisticalVibration,
    w: &mut Option<f64>,
    ledger: &mut Ledger,
) -> Result<f64, SieveError> {
    let at = model.with_vibration(v)?;
    let s = match *w {
        Some(g) => at.solve_near(g).or_else(|_| at.unique_state()),
        None => at.unique_state(),
    }?;
    ledger.state(&s);
    *w = Some(s.w_top);
    Ok(s.m_dot)
}

/// α_opt ∈ [`ALPHA_RANGE`] at `at`'s hold-up with `at`'s V_t², V_n², V_τ² (as
/// `Model::optimum_alpha`: log scan then Brent; from `guess` without a scan, as
/// `optimum_alpha_near`, falling back to the scan), every state warm-started ([`m_dot_with`]).
fn alpha_opt(
    at: &Model,
    v: StatisticalVibration,
    guess: Option<f64>,
    w: &mut Option<f64>,
    cfg: &MinimizeConfig,
    ledger: &mut Ledger,
) -> Result<Extremum, SieveError> {
    let cfg = MinimizeConfig { log: true, ..*cfg };
    let (a, b) = ALPHA_RANGE;
    let mut f = |alpha: f64| m_dot_with(at, StatisticalVibration { alpha, ..v }, w, ledger);
    let warm = guess.map(|g| maximize_from(&mut f, (a, b), g, &cfg));
    match warm {
        Some(Ok(e)) => Ok(e),
        _ => maximize(&mut f, a, b, &cfg).map_err(SieveError::from),
    }
}

/// α_opt at each hold-up of `m_ts` (descending), each warm-started from the previous one; an
/// optimum at an end of [`ALPHA_RANGE`] fails the figure.
fn alpha_opt_curve(
    id: &'static str,
    base: &Model,
    v: StatisticalVibration,
    m_ts: &[f64],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<Extremum>, FigureError> {
    let cfg = minimize(fidelity);
    let mut out: Vec<Extremum> = Vec::with_capacity(m_ts.len());
    let mut w = None;
    for &m in m_ts {
        let at = base.with_holdup(m).map_err(err(id))?;
        let o = alpha_opt(&at, v, out.last().map(|o| o.x), &mut w, &cfg, ledger).map_err(err(id))?;
        if o.at_bound.is_some() {
            return Err(fail(
                id,
                format!("alpha_opt at m_t = {m} is an end of {ALPHA_RANGE:?}: {o:?}"),
            ));
        }
        out.push(o);
    }
    Ok(out)
}

fn err(id: &'static str) -> impl Fn(SieveError) -> FigureError {
    super::err(id)
}

/// The crossing function g(m) = m − m* of a hold-up m* whose time is wanted.
type MarkFn = Box<dyn Fn(f64, &[f64; 1]) -> f64>;

/// The rate of the optimal drain (Fig 6.13, as `Model::drain_optimal`): at each hold-up
/// −ṁ₁ at α_opt(m_t), warm-started from the nearest solved state's α and w_top.
struct OptimalDrain<'a> {
    base: &'a Model,
    v: StatisticalVibration,
    cfg: MinimizeConfig,
    ledger: Ledger,
}

impl MarchSystem<1> for OptimalDrain<'_> {
    /// (α_opt, w_top) of the state.
    type State = (f64, Option<f64>);
    type Error = SieveError;

    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 1],
        warm: Option<&(f64, Option<f64>)>,
    ) -> Result<([f64; 1], (f64, Option<f64>)), SieveError> {
        let at = self.base.with_holdup(m[0])?;
        let (guess, mut w) = match warm {
            Some(&(a, w)) => (Some(a), w),
            None => (None, None),
        };
        let o = alpha_opt(&at, self.v, guess, &mut w, &self.cfg, &mut self.ledger)?;
        Ok(([-o.f], (o.x, w)))
    }
}

/// The times at which the optimal drain (α = α_opt(m_t)) of `base` (at [`M0`]) reaches each
/// hold-up of `m_ts` (descending): `solve::march` with each t* an event, as
/// `Model::drain_optimal` does, on the warm-started rate [`OptimalDrain`].
fn optimal_times(
    id: &'static str,
    base: &Model,
    v: StatisticalVibration,
    m_ts: &[f64],
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<Vec<f64>, FigureError> {
    // The Fast optimizer inside the march: α_opt to 1e-4 relative moves ṁ by ~1e-8 (the
    // maximum is flat), far below the march's rtol.
    let mut system = OptimalDrain {
        base,
        v,
        cfg: minimize(Fidelity::Quick),
        ledger: Ledger::default(),
    };
    let marks: Vec<MarkFn> = m_ts[1..]
        .iter()
        .map(|&ms| Box::new(move |_t: f64, m: &[f64; 1]| m[0] - ms) as MarkFn)
        .collect();
    // The last mark (M_END) is terminal.
    let events: Vec<MarchEvent<'_, 1>> = marks
        .iter()
        .enumerate()
        .map(|(k, g)| MarchEvent {
            g: g.as_ref(),
            terminal: k + 2 == m_ts.len(),
        })
        .collect();
    let h = solve::march::march(
        &mut system,
        0.0,
        [M0],
        f64::INFINITY,
        &march(fidelity),
        &events,
        &[],
    )
    .map_err(|e| FigureError::compute(id, SieveError::from(e)))?;
    ledger.absorb(&system.ledger);
    if !matches!(h.stop, Stop::Event { .. }) {
        return Err(fail(
            id,
            format!("optimal drain stopped before m_t = {M_END}: {:?}", h.stop),
        ));
    }
    let mut out = vec![0.0];
    for k in 0..m_ts.len() - 1 {
        let hit = h
            .events
            .iter()
            .find(|e| e.index == k)
            .ok_or_else(|| fail(id, format!("m_t = {} not reached", m_ts[k + 1])))?;
        out.push(hit.t);
    }
    Ok(out)
}

/// Fig 6.11: ṁ against α at six hold-ups, with each α_opt.
pub(super) fn fig6_11(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_11";
    let alphas = match fidelity {
        Fidelity::Full => log_grid(0.1, 10.0, 25),
        Fidelity::Quick => log_grid(0.1, 10.0, 7),
    };
    let cfg = minimize(fidelity);
    let mut ledger = Ledger::default();
    let n = FIG6_11_MT.len();
    let mut rows: Vec<Vec<f64>> = alphas
        .iter()
        .map(|&a| {
            let mut r = vec![f64::NAN; n + 2];
            r[0] = a;
            r
        })
        .collect();
    let mut opts = Vec::with_capacity(n);
    for (c, &m) in FIG6_11_MT.iter().enumerate() {
        let base = model(id, (DELTA, DELTA), isotropic(1.0), m)?;
        for (i, v) in alpha_curve(id, &base, &alphas, &mut ledger)?
            .into_iter()
            .enumerate()
        {
            rows[i][c + 1] = v;
        }
        let o = alpha_opt(&base, isotropic(1.0), None, &mut None, &cfg, &mut ledger).map_err(err(id))?;
        let mut r = vec![f64::NAN; n + 2];
        r[0] = o.x;
        r[c + 1] = o.f;
        r[n + 1] = m;
        rows.push(r);
        opts.push(format!("{m}: {:.5} (bracket width {:.1e})", o.x, o.converged_to));
    }
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut parameters = vec![
        ("Delta", DELTA.to_string()),
        ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
        ("alpha_opt by m_t", opts.join("; ")),
        ("optimizer", format!("{:?}", MinimizeConfig { log: true, ..cfg })),
    ];
    parameters.extend(ledger.parameters(id)?);
    let legends = [
        "m_t = 2", "m_t = 4", "m_t = 8", "m_t = 12", "m_t = 16", "m_t = 20",
    ];
    Ok(Table {
        id,
        title: "Flow rate against vibration intensity at six hold-ups",
        equations: "(6.34) corrected, maximized over alpha",
        parameters,
        columns: FIG6_11_COLUMNS.to_vec(),
        rows,
        significant_digits: optimum_digits(fidelity),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &legends
                .iter()
                .enumerate()
                .map(|(i, l)| (i + 1, *l))
                .collect::<Vec<_>>(),
            "alpha",
            "m_dot",
        ),
    })
}

/// Each curve's α_opt row is its maximum (no grid point above it beyond [`OPT_SLACK`]) and
/// interior to the grid; α_opt falls with m_t (the text on Fig 6.12: "the value of α_opt
/// decreases as the mass hold-up decreases").
pub(super) fn check_fig6_11(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_11";
    ends(id, t)?;
    let c = columns(id, t, &FIG6_11_COLUMNS)?;
    let opt_col = &c[FIG6_11_COLUMNS.len() - 1];
    let mut alpha_opt = Vec::new();
    for (k, &m) in FIG6_11_MT.iter().enumerate() {
        let col = &c[k + 1];
        let Some(i) = opt_col.iter().position(|&x| x == m) else {
            return Err(fail(id, format!("no optimum row for m_t = {m}")));
        };
        let best = col[i];
        let above = col
            .iter()
            .enumerate()
            .find(|&(j, &v)| j != i && v.is_finite() && !(v <= best * (1.0 + OPT_SLACK)));
        if let Some((j, v)) = above {
            return Err(fail(
                id,
                format!(
                    "m_t = {m}: alpha = {} flows {v} > {best} at alpha_opt = {}",
                    c[0][j], c[0][i]
                ),
            ));
        }
        let finite: Vec<usize> = (0..col.len()).filter(|&j| col[j].is_finite()).collect();
        if !(finite.first() < Some(&i) && finite.last() > Some(&i)) {
            return Err(fail(
                id,
                format!("m_t = {m}: alpha_opt = {} not inside the grid", c[0][i]),
            ));
        }
        alpha_opt.push(c[0][i]);
    }
    monotone(id, "alpha_opt against m_t", &alpha_opt, true)
}

/// The three directions of Fig 6.12: normal, isotropic, tangential (V_t² = 3).
fn fig6_12_vibrations() -> [StatisticalVibration; 3] {
    [
        vibration(1.0, 0.0, 3.0, 0.0),
        isotropic(1.0),
        vibration(1.0, 3.0, 0.0, 0.0),
    ]
}

const FIG6_12_COLUMNS: [&str; 7] = [
    "m_t",
    "alpha_opt_normal",
    "alpha_opt_isotropic",
    "alpha_opt_tangential",
    "t_normal",
    "t_isotropic",
    "t_tangential",
];

/// Fig 6.12: α_opt against m_t and the optimal drain's times, for three directions.
pub(super) fn fig6_12(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_12";
    let mut m_ts = opt_holdups(fidelity);
    m_ts.reverse();
    let mut ledger = Ledger::default();
    let mut alpha_cols = Vec::new();
    let mut t_cols = Vec::new();
    for v in fig6_12_vibrations() {
        let base = model(id, (DELTA, DELTA), v, M0)?;
        alpha_cols.push(alpha_opt_curve(id, &base, v, &m_ts, fidelity, &mut ledger)?);
        t_cols.push(optimal_times(id, &base, v, &m_ts, fidelity, &mut ledger)?);
    }
    let mut rows: Vec<Vec<f64>> = (0..m_ts.len())
        .map(|i| {
            let mut r = vec![m_ts[i]];
            r.extend(alpha_cols.iter().map(|c| c[i].x));
            r.extend(t_cols.iter().map(|c| c[i]));
            r
        })
        .collect();
    rows.reverse();
    let mut parameters = vec![
        ("Delta", DELTA.to_string()),
        ("normal", "V_n^2 = 3, V_t^2 = V_tau^2 = 0".into()),
        ("tangential", "V_t^2 = 3, V_n^2 = V_tau^2 = 0".into()),
        ("isotropic", "V_t^2 = V_n^2 = V_tau^2 = 1".into()),
        ("alpha range", format!("{ALPHA_RANGE:?}")),
        (
            "optimizer",
            format!(
                "{:?}",
                MinimizeConfig {
                    log: true,
                    ..minimize(fidelity)
                }
            ),
        ),
        (
            "march",
            format!("rtol {:e} (optimizer inside it: Fast)", march(fidelity).rtol),
        ),
    ];
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Optimum vibration intensity against hold-up for three directions",
        equations: "(6.34) corrected, maximized over alpha; dm_t/dt = -m_dot(m_t; alpha_opt(m_t))",
        parameters,
        columns: FIG6_12_COLUMNS.to_vec(),
        rows,
        significant_digits: optimum_digits(fidelity).min(time_digits(fidelity)),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[(1, "normal"), (2, "isotropic"), (3, "tangential")],
            "m_t",
            "alpha_opt",
        ),
    })
}

/// "In all cases, the value of α_opt decreases as the mass hold-up decreases (and time
/// increases) … the total energy required to optimize the flow rates decreases as the
/// vibrational energy is converted from tangential to normal": each α_opt rises with m_t,
/// normal < isotropic < tangential at every m_t, and each optimal drain's time falls with m_t
/// (from t = 0 at m_t = 20).
pub(super) fn check_fig6_12(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_12";
    let c = columns(id, t, &FIG6_12_COLUMNS)?;
    for k in 1..FIG6_12_COLUMNS.len() {
        monotone(id, FIG6_12_COLUMNS[k], &c[k], k <= 3)?;
    }
    for (i, r) in t.rows.iter().enumerate() {
        monotone(
            id,
            &format!("alpha_opt across directions at m_t = {}", r[0]),
            &[c[1][i], c[2][i], c[3][i]],
            true,
        )?;
    }
    let (_, last) = ends(id, t)?;
    if !(c[0][last] == M0 && (4..=6).all(|k| c[k][last] == 0.0)) {
        return Err(fail(
            id,
            "the optimal drains do not start at t = 0, m_t = 20".into(),
        ));
    }
    Ok(())
}

const FIG6_13_COLUMNS: [&str; 10] = [
    "m_t",
    "m_dot_a1",
    "m_dot_a2",
    "m_dot_a3",
    "m_dot_opt",
    "alpha_opt",
    "t_a1",
    "t_a2",
    "t_a3",
    "t_opt",
];

/// Fig 6.13: α = 1, 2, 3 and α_opt(m_t): ṁ against m_t and the drains' times.
pub(super) fn fig6_13(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_13";
    let mut m_ts = opt_holdups(fidelity);
    m_ts.reverse();
    let mut ledger = Ledger::default();
    let mut rates = Vec::new();
    let mut times = Vec::new();
    for a in [1.0, 2.0, 3.0] {
        let base = model(id, (DELTA, DELTA), isotropic(a), M0)?;
        rates.push(rate_curve(id, &base, &m_ts, &mut ledger)?);
        times.push(history(id, &base, &m_ts, fidelity, &mut ledger)?);
    }
    let base = model(id, (DELTA, DELTA), isotropic(1.0), M0)?;
    let opt = alpha_opt_curve(id, &base, isotropic(1.0), &m_ts, fidelity, &mut ledger)?;
    let t_opt = optimal_times(id, &base, isotropic(1.0), &m_ts, fidelity, &mut ledger)?;
    let mut rows: Vec<Vec<f64>> = (0..m_ts.len())
        .map(|i| {
            let mut r = vec![m_ts[i]];
            r.extend(rates.iter().map(|c| c[i]));
            r.push(opt[i].f);
            r.push(opt[i].x);
            r.extend(times.iter().map(|c| c[i]));
            r.push(t_opt[i]);
            r
        })
        .collect();
    rows.reverse();
    let mut parameters = vec![
        ("Delta", DELTA.to_string()),
        ("V_t^2 = V_n^2 = V_tau^2", "1".into()),
        ("alpha range", format!("{ALPHA_RANGE:?}")),
        (
            "optimizer",
            format!(
                "{:?}",
                MinimizeConfig {
                    log: true,
                    ..minimize(fidelity)
                }
            ),
        ),
        (
            "march",
            format!("rtol {:e} (optimizer inside it: Fast)", march(fidelity).rtol),
        ),
    ];
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Flow rate against hold-up with the optimum vibration",
        equations: "(6.34) corrected; alpha_opt maximizes it; dm_t/dt = -m_dot(m_t)",
        parameters,
        columns: FIG6_13_COLUMNS.to_vec(),
        rows,
        significant_digits: optimum_digits(fidelity).min(time_digits(fidelity)),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[
                (1, "alpha = 1"),
                (2, "alpha = 2"),
                (3, "alpha = 3"),
                (4, "alpha_opt"),
            ],
            "m_t",
            "m_dot",
        ),
    })
}

/// "At every intermediate value of mass hold-up, the mass flow rate corresponding to
/// vibration energies α_opt are highest, and therefore at every intermediate time the
/// remaining mass hold-up is lowest": ṁ_opt ≥ ṁ(α = 1, 2, 3) (within [`OPT_SLACK`]) at every
/// m_t, and the optimal drain reaches every hold-up below 20 first (m_t(t) falls, so reaching
/// each m_t first is holding less at every time).
pub(super) fn check_fig6_13(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_13";
    ends(id, t)?;
    let c = columns(id, t, &FIG6_13_COLUMNS)?;
    for (i, r) in t.rows.iter().enumerate() {
        for k in 1..=3 {
            if !(c[k][i] <= c[4][i] * (1.0 + OPT_SLACK)) {
                return Err(fail(
                    id,
                    format!(
                        "m_t = {}: {} = {} above the optimum {}",
                        r[0], FIG6_13_COLUMNS[k], c[k][i], c[4][i]
                    ),
                ));
            }
            if r[0] < M0 && !(c[9][i] < c[5 + k][i]) {
                return Err(fail(
                    id,
                    format!(
                        "m_t = {}: optimal drain at t = {} not before {} = {}",
                        r[0],
                        c[9][i],
                        FIG6_13_COLUMNS[5 + k],
                        c[5 + k][i]
                    ),
                ));
            }
        }
    }
    monotone(id, "alpha_opt against m_t", &c[5], true)
}

const FIG6_17_COLUMNS: [&str; 5] = ["m_t", "vn2_opt_a1", "vn2_opt_a1.5", "vn2_opt_a2", "vn2_opt_a3"];

/// Fig 6.17: the optimum V_n² (V_τ² = 0, V_t² = 3 − V_n²) against m_t for α = 1, 1.5, 2, 3.
pub(super) fn fig6_17(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig6_17";
    let m_ts = opt_holdups(fidelity);
    let cfg = minimize(fidelity);
    let mut ledger = Ledger::default();
    let mut cols = Vec::new();
    let mut bounds = Vec::new();
    for a in [1.0, 1.5, 2.0, 3.0] {
        let base = model(id, (DELTA, DELTA), normal_fraction(a, 3.0), M0)?;
        let mut col = Vec::with_capacity(m_ts.len());
        let mut w = None;
        for &m in &m_ts {
            // As `Model::optimum_normal_fraction` (linear scan of [0, 3], then Brent), every
            // state warm-started in w_top ([`m_dot_with`]).
            let at = base.with_holdup(m).map_err(err(id))?;
            let f = |vn2: f64| m_dot_with(&at, normal_fraction(a, vn2), &mut w, &mut ledger);
            let o = maximize(f, 0.0, 3.0, &MinimizeConfig { log: false, ..cfg })
                .map_err(|e| FigureError::compute(id, SieveError::from(e)))?;
            if o.at_bound.is_some() {
                bounds.push(format!("(alpha {a}, m_t {m})"));
            }
            col.push(o.x);
        }
        cols.push(col);
    }
    let rows: Vec<Vec<f64>> = (0..m_ts.len())
        .map(|i| {
            std::iter::once(m_ts[i])
                .chain(cols.iter().map(|c| c[i]))
                .collect()
        })
        .collect();
    let mut parameters = vec![
        ("Delta", DELTA.to_string()),
        ("V_tau^2", "0 (V_t^2 = 3 - V_n^2)".into()),
        ("optimum at V_n^2 = 3 (end of the range)", bounds.join(" ")),
        ("optimizer", format!("{:?}", MinimizeConfig { log: false, ..cfg })),
    ];
    parameters.extend(ledger.parameters(id)?);
    Ok(Table {
        id,
        title: "Optimum degree of normal vibration against hold-up",
        equations: "(6.34) corrected, maximized over V_n^2 in [0, 3]",
        parameters,
        columns: FIG6_17_COLUMNS.to_vec(),
        rows,
        significant_digits: optimum_digits(fidelity),
        zero_floor: ZERO_FLOOR,
        plot: line_plot(
            &[
                (1, "alpha = 1"),
                (2, "alpha = 1.5"),
                (3, "alpha = 2"),
                (4, "alpha = 3"),
            ],
            "m_t",
            "V_n^2 optimum",
        ),
    })
}

/// "When the mass hold-up is relatively high and the total vibrational energy is relatively
/// low … the flow rates are maximized by purely normal vibrations (V_n² = 3). However, as
/// either the mass hold-up decreases or the total vibrational energy increases … the optimum
/// value of V_n² is less than 3": V_n² = 3 at α = 1, m_t = 20; the optimum does not rise as m_t
/// falls nor as α rises (within [`VN2_TOL`]); at α = 3, m_t = 2 it is below 3.
pub(super) fn check_fig6_17(t: &Table) -> Result<(), FigureError> {
    let id = "fig6_17";
    let c = columns(id, t, &FIG6_17_COLUMNS)?;
    let (lo, hi) = ends(id, t)?;
    if !(c[1][hi] == 3.0 && c[4][lo] < 3.0 - VN2_TOL) {
        return Err(fail(
            id,
            format!(
                "V_n^2 opt at alpha = 1, m_t = 20: {}; at alpha = 3, m_t = 2: {}",
                c[1][hi], c[4][lo]
            ),
        ));
    }
    for i in 0..t.rows.len() {
        for k in 1..=4 {
            if i > 0 && !(c[k][i - 1] <= c[k][i] + VN2_TOL) {
                return Err(fail(
                    id,
                    format!(
                        "{} rises as m_t falls to {}: {:?}",
                        FIG6_17_COLUMNS[k],
                        t.rows[i - 1][0],
                        c[k]
                    ),
                ));
            }
            if k > 1 && !(c[k][i] <= c[k - 1][i] + VN2_TOL) {
                return Err(fail(
                    id,
                    format!(
                        "at m_t = {}: the optimum V_n^2 rises with alpha: {:?}",
                        t.rows[i][0], &t.rows[i]
                    ),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The figures' warm-started α_opt and optimal drain ([`alpha_opt`], [`optimal_times`])
    /// against the library's cold `Model::optimum_alpha` and `Model::drain_optimal`.
    #[test]
    fn the_warm_started_optimum_and_drain_agree_with_the_library() {
        let id = "test";
        let v = isotropic(1.0);
        let cfg = minimize(Fidelity::Quick);
        let mut ledger = Ledger::default();
        // α_opt at m_t = 8: both brackets hold the one maximum, so they overlap.
        let at = model(id, (DELTA, DELTA), v, 8.0).unwrap();
        let ours = alpha_opt(&at, v, None, &mut None, &cfg, &mut ledger).unwrap();
        let lib = at.optimum_alpha(ALPHA_RANGE, &cfg).unwrap();
        assert!(
            ours.bracket.0 <= lib.bracket.1 && lib.bracket.0 <= ours.bracket.1,
            "{ours:?} vs {lib:?}"
        );
        // The optimal drain 20 -> 8 -> 2: both march the same rate to rtol 1e-4 (Fast) with
        // their own step sequences; each t* is within ~rtol·(steps) of the exact one, so they
        // agree to 10·rtol relative (measured: 1e-11, the same step sequence).
        let base = model(id, (DELTA, DELTA), v, M0).unwrap();
        let m_ts = [M0, 8.0, M_END];
        let ours = optimal_times(id, &base, v, &m_ts, Fidelity::Quick, &mut ledger).unwrap();
        let h = base
            .drain_optimal(M_END, &[8.0], &march(Fidelity::Quick), ALPHA_RANGE, &cfg)
            .unwrap();
        let lib: Vec<f64> = h.t_star.iter().map(|(_, t)| t.unwrap()).collect();
        let tol = 10.0 * march(Fidelity::Quick).rtol;
        for (a, b) in ours[1..].iter().zip(&lib) {
            assert!((a - b).abs() <= tol * b, "t* {a} vs {b} (library)");
        }
        eprintln!("t* ours {:?}, library {lib:?}", &ours[1..]);
    }
}
