//! What the sieving figures of §7.5 share: the sieve of Figs 7.8–7.32 (only A passes), the
//! rate curves ṁ_A(m_tA) and the histories from m_tA = 3, and a *family* of scenes (one
//! parameter varied about that sieve: Δ_A, α, V_n², m_tB or r) with the five tables each family
//! of the text draws — the flow rate against the hold-up, the histories, the times t* against
//! the parameter, and the profiles and velocities at m_tA = 3 — plus the profile and velocity
//! tables of any list of states (Figs 7.6, 7.7 draw states along one history).
//!
//! Column names carry a tag per curve (`a1.5`, `vn2`, …), built at run time and interned
//! ([`name`]) because a [`Table`]'s columns are `&'static str`.

use super::{
    DIGITS, Ledger, ZERO_FLOOR, common_parameters, err, fail, height_grid, line_plot, model, profile_rows,
    state,
};
use crate::figures::{Fidelity, FigureError, PlotSpec, Table};
use sieve_binary::{BinaryError, DrainEnd, DrainHistory, HistoryStop, Model, QuasiSteady, Scene};
use solve::Preset;
use solve::march::MarchConfig;
use std::collections::HashSet;
use std::sync::{Mutex, OnceLock, PoisonError};

/// The size ratio of the one-species-passing figures (Δ_B = Δ_A/r < 1 for Δ_A < 1.222).
pub(super) const R: f64 = 1.222;
/// The initial hold-ups.
pub(super) const M0: (f64, f64) = (3.0, 3.0);
/// The final hold-up of A.
pub(super) const M_END: f64 = 0.1;
/// The t* levels of A (Figs 7.10, 7.15, 7.20, 7.25, 7.30), then the end.
pub(super) const T_STAR_AT: [f64; 5] = [2.5, 2.0, 1.5, 1.0, 0.5];
/// The columns of a t* table after its abscissa.
pub(super) const T_STAR_COLUMNS: [&str; 6] =
    ["t_mA2.5", "t_mA2.0", "t_mA1.5", "t_mA1.0", "t_mA0.5", "t_mA0.1"];
/// Significant digits of a history's table: the march controls m(t) to rtol 1e-6, so times
/// and hold-ups are good to about five digits (a sixth would flip with the solver's noise).
pub(super) const HISTORY_DIGITS: usize = 5;

/// The march of a history: the Default preset (rtol 1e-6) at Full, rtol 1e-4 at Quick.
pub(super) fn march(fidelity: Fidelity) -> MarchConfig {
    let mut c = MarchConfig::preset(Preset::Default);
    if fidelity == Fidelity::Quick {
        c.rtol = 1e-4;
        c.atol = 1e-6;
    }
    c
}

/// The hold-ups of A of a rate curve, from M0 down to M_END (descending).
pub(super) fn holdups_a(fidelity: Fidelity) -> Vec<f64> {
    let n = match fidelity {
        Fidelity::Quick => 4,
        Fidelity::Full => 30,
    };
    (0..n)
        .map(|k| M0.0 - (M0.0 - M_END) * k as f64 / (n - 1) as f64)
        .collect()
}

/// The most halvings of a warm step in m_tA that fails (a step of 0.1 at the end of a curve
/// is half the hold-up there).
const MAX_HALVINGS: usize = 4;

/// The state at m_tA = `m` warm from `prev` (same m_tB); where the warm solve fails, through
/// the state halfway, recursively (at most `halvings` deep). Every state solved is recorded.
fn warm(
    base: &Model,
    prev: &QuasiSteady,
    m: f64,
    halvings: usize,
    ledger: &mut Ledger,
) -> Result<QuasiSteady, BinaryError> {
    let at = base.with_holdups(m, prev.m_t[1])?;
    match at.solve_near(prev) {
        Ok(s) => {
            ledger.state(&s);
            Ok(s)
        }
        Err(e) if halvings == 0 => Err(e),
        Err(_) => {
            let mid = warm(base, prev, 0.5 * (prev.m_t[0] + m), halvings - 1, ledger)?;
            warm(base, &mid, m, halvings - 1, ledger)
        }
    }
}

/// The states at each m_tA of `ms` (descending) at the m_tB of `base`, each solve warm from the
/// last, cold where that fails, and where that fails too (the cold search can miss a state the
/// continuation reaches, e.g. α = 3 at m_tA = 0.1) warm through intermediate hold-ups.
pub(super) fn rate_curve(
    id: &'static str,
    base: &Model,
    ms: &[f64],
    ledger: &mut Ledger,
) -> Result<Vec<QuasiSteady>, FigureError> {
    let m_tb = base.scene().flow.m_tb;
    let mut out: Vec<QuasiSteady> = Vec::with_capacity(ms.len());
    for &m in ms {
        let at = base.with_holdups(m, m_tb).map_err(err(id))?;
        let s = match out.last() {
            Some(p) => match warm(base, p, m, 0, ledger) {
                Ok(s) => s,
                Err(_) => match at.solve() {
                    Ok(s) => {
                        ledger.state(&s);
                        s
                    }
                    Err(e) => warm(base, p, m, MAX_HALVINGS, ledger).map_err(|_| err(id)(e))?,
                },
            },
            None => state(id, &at, ledger)?,
        };
        out.push(s);
    }
    Ok(out)
}

/// The history of one scene from its hold-ups to m_tA = M_END with the t* levels of A; a
/// history that stops before (a state ceased to exist, a budget ran out) fails the figure.
pub(super) fn history(
    id: &'static str,
    m: &Model,
    fidelity: Fidelity,
    ledger: &mut Ledger,
) -> Result<DrainHistory, FigureError> {
    let h = m
        .drain(DrainEnd::HoldupA(M_END), &T_STAR_AT, &[], &march(fidelity))
        .map_err(err(id))?;
    if h.stop != HistoryStop::Reached {
        return Err(fail(id, format!("the history stopped: {:?}", h.stop)));
    }
    ledger.solves += h.solves;
    Ok(h)
}

/// The accepted points of each history on the union of their times: t, then m_tA of each, then
/// ṁ_A of each (NaN where a history has no point).
pub(super) fn history_rows(hs: &[DrainHistory]) -> Vec<Vec<f64>> {
    let mut ts: Vec<f64> = hs.iter().flat_map(|h| h.points.iter().map(|p| p.t)).collect();
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    let n = hs.len();
    ts.iter()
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
        .collect()
}

/// The time a history ends (reaches M_END).
pub(super) fn end_time(h: &DrainHistory) -> f64 {
    h.points.last().map_or(f64::NAN, |p| p.t)
}

/// A t* row: `x`, then the time of each of T_STAR_AT and of the end.
pub(super) fn t_star_row(x: f64, h: &DrainHistory) -> Vec<f64> {
    let mut row = vec![x];
    row.extend(h.t_star_a.iter().map(|(_, t)| t.unwrap_or(f64::NAN)));
    row.push(end_time(h));
    row
}

/// The plot of a t* table: each level against column 0.
pub(super) fn t_star_plot(x_label: &str) -> Option<PlotSpec> {
    Some(PlotSpec {
        x: 0,
        ys: T_STAR_COLUMNS
            .iter()
            .enumerate()
            .map(|(k, c)| (k + 1, c.replace("t_mA", "m_tA = ")))
            .collect(),
        x_label: x_label.into(),
        y_label: "t*".into(),
    })
}

/// `s` as a `&'static str`, each distinct name allocated once per process (a [`Table`]'s
/// columns are `&'static str`; a family's are built from its tags at run time).
pub(super) fn name(s: String) -> &'static str {
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut set = NAMES
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(PoisonError::into_inner);
    if let Some(n) = set.get(s.as_str()) {
        return n;
    }
    let n: &'static str = Box::leak(s.into_boxed_str());
    set.insert(n);
    n
}

/// `prefix` + each tag, interned.
pub(super) fn tagged(prefix: &str, tags: &[String]) -> Vec<&'static str> {
    tags.iter().map(|t| name(format!("{prefix}{t}"))).collect()
}

/// A family of sieving scenes: one parameter varied about the sieve of Figs 7.8–7.12.
pub(super) struct Family {
    /// The parameter's column name (the abscissa of the t* table) and legend name.
    pub name: &'static str,
    /// The tag prefix of its columns (`a` → `m_dotA_a1.5`).
    pub tag: &'static str,
    /// The values of the text's curves.
    pub values: &'static [f64],
    /// The t* table's values at Full (a finer grid than the curves where the text's figure
    /// is a curve in the parameter).
    pub t_star_full: &'static [f64],
    /// The t* table's values at Quick.
    pub t_star_quick: &'static [f64],
    /// Whether the Quick t* table marches at the Full tolerance: where t* differs across the
    /// family by less than the Quick march resolves (r: 5e-5 of t* between neighbours at
    /// m_tA = 2.5, against the Quick rtol 1e-4).
    pub t_star_accurate: bool,
    /// The scene at a value, at the initial hold-ups.
    pub scene: fn(f64) -> Scene,
    /// What every scene of the family keeps fixed, as table parameters.
    pub fixed: fn() -> Vec<(&'static str, String)>,
}

impl Family {
    /// The column tag of a value: the prefix and the value's shortest form.
    pub fn tag_of(&self, x: f64) -> String {
        format!("{}{x}", self.tag)
    }

    fn tags(&self) -> Vec<String> {
        self.values.iter().map(|&x| self.tag_of(x)).collect()
    }

    fn legends(&self) -> Vec<String> {
        self.values
            .iter()
            .map(|x| format!("{} = {x}", self.name))
            .collect()
    }

    fn models(&self, id: &'static str) -> Result<Vec<Model>, FigureError> {
        self.values.iter().map(|&x| model(id, &(self.scene)(x))).collect()
    }

    fn parameters(&self, extra: Vec<(&'static str, String)>) -> Vec<(&'static str, String)> {
        let mut p = vec![(
            self.name,
            self.values
                .iter()
                .map(f64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        )];
        p.extend((self.fixed)());
        p.extend(extra);
        p.extend(common_parameters());
        p
    }

    /// The rate figure: ṁ_A and D against m_tA (ascending) for each value, the states warm
    /// along the curve from m_tA = 3.
    pub fn rates(
        &self,
        id: &'static str,
        title: &'static str,
        fidelity: Fidelity,
    ) -> Result<Table, FigureError> {
        let mut ledger = Ledger::default();
        let ms = holdups_a(fidelity);
        let mut curves = Vec::new();
        for m in self.models(id)? {
            curves.push(rate_curve(id, &m, &ms, &mut ledger)?);
        }
        let n = curves.len();
        let mut rows: Vec<Vec<f64>> = (0..ms.len())
            .map(|i| {
                let mut row = vec![ms[i]];
                row.extend(curves.iter().map(|c| c[i].m_dot[0]));
                row.extend(curves.iter().map(|c| c[i].segregation));
                row
            })
            .collect();
        rows.reverse();
        let tags = self.tags();
        let mut columns = vec!["m_tA"];
        columns.extend(tagged("m_dotA_", &tags));
        columns.extend(tagged("D_", &tags));
        let mut parameters = self.parameters(vec![(
            "D",
            "the degree of segregation (7.46) corrected of each state, (1/2) int |nu_A/m_tA - nu_B/m_tB| dY"
                .into(),
        )]);
        parameters.extend(ledger.parameters(id)?);
        let legends = self.legends();
        let ys: Vec<(usize, &str)> = (0..n).map(|k| (1 + k, legends[k].as_str())).collect();
        Ok(Table {
            id,
            title,
            equations: "(7.41) corrected at the quasi-steady states of section 7.3; D of (7.46) corrected",
            parameters,
            columns,
            rows,
            significant_digits: DIGITS,
            zero_floor: ZERO_FLOOR,
            plot: line_plot(&ys, "m_tA", "m_dot_A"),
        })
    }

    /// The history figure: m_tA(t) and ṁ_A(t) from m_tA = 3 to 0.1 for each value.
    pub fn histories(
        &self,
        id: &'static str,
        title: &'static str,
        fidelity: Fidelity,
    ) -> Result<Table, FigureError> {
        let mut ledger = Ledger::default();
        let mut hs = Vec::new();
        for m in self.models(id)? {
            hs.push(history(id, &m, fidelity, &mut ledger)?);
        }
        let ends = hs
            .iter()
            .zip(self.values)
            .map(|(h, x)| format!("{} = {x}: t*(m_tA = 0.1) = {:.4}", self.name, end_time(h)))
            .collect::<Vec<_>>()
            .join("; ");
        let mut parameters = self.parameters(vec![
            ("m_tA(0)", "3".into()),
            ("march", format!("solve::march, rtol {:e}", march(fidelity).rtol)),
            ("ends", ends),
        ]);
        parameters.extend(ledger.parameters(id)?);
        let tags = self.tags();
        let mut columns = vec!["t"];
        columns.extend(tagged("mA_", &tags));
        columns.extend(tagged("m_dotA_", &tags));
        let legends = self.legends();
        let ys: Vec<(usize, &str)> = legends
            .iter()
            .enumerate()
            .map(|(k, l)| (1 + k, l.as_str()))
            .collect();
        Ok(Table {
            id,
            title,
            equations: "d m_tA/dt = -m_dot_A (7.42), integrated with error control",
            parameters,
            columns,
            rows: history_rows(&hs),
            significant_digits: HISTORY_DIGITS,
            zero_floor: ZERO_FLOOR,
            plot: line_plot(&ys, "t", "m_tA"),
        })
    }

    /// The t* figure: the time to reach m_tA = 2.5, 2, 1.5, 1, 0.5, 0.1 from 3 against the
    /// parameter (on [`Family::t_star_full`] or [`Family::t_star_quick`]).
    pub fn t_star(
        &self,
        id: &'static str,
        title: &'static str,
        fidelity: Fidelity,
    ) -> Result<Table, FigureError> {
        let mut ledger = Ledger::default();
        let xs = match fidelity {
            Fidelity::Quick => self.t_star_quick,
            Fidelity::Full => self.t_star_full,
        };
        let marching = if self.t_star_accurate {
            Fidelity::Full
        } else {
            fidelity
        };
        let mut rows = Vec::new();
        for &x in xs {
            let m = model(id, &(self.scene)(x))?;
            rows.push(t_star_row(x, &history(id, &m, marching, &mut ledger)?));
        }
        let mut parameters = vec![(
            name(format!("{} (t* table)", self.name)),
            xs.iter().map(f64::to_string).collect::<Vec<_>>().join(", "),
        )];
        parameters.extend((self.fixed)());
        parameters.push(("m_tA(0)", "3".into()));
        parameters.push(("march", format!("solve::march, rtol {:e}", march(marching).rtol)));
        parameters.extend(common_parameters());
        parameters.extend(ledger.parameters(id)?);
        let mut columns = vec![self.name];
        columns.extend(T_STAR_COLUMNS);
        Ok(Table {
            id,
            title,
            equations: "t* located as events of the march of (7.42)",
            parameters,
            columns,
            rows,
            significant_digits: HISTORY_DIGITS,
            zero_floor: ZERO_FLOOR,
            plot: t_star_plot(self.name),
        })
    }

    /// The states at m_tA = 3 (cold solves), with their tags and legends.
    fn initial_states(&self, id: &'static str, ledger: &mut Ledger) -> Result<Vec<Curve>, FigureError> {
        let mut out = Vec::new();
        for (x, m) in self.values.iter().zip(self.models(id)?) {
            let s = m.solve().map_err(err(id))?;
            ledger.state(&s);
            out.push(Curve {
                tag: self.tag_of(*x),
                legend: format!("{} = {x}", self.name),
                model: m,
                state: s,
            });
        }
        Ok(out)
    }

    /// The profile figure at m_tA = 3.
    pub fn profiles(
        &self,
        id: &'static str,
        title: &'static str,
        fidelity: Fidelity,
    ) -> Result<Table, FigureError> {
        let mut ledger = Ledger::default();
        let curves = self.initial_states(id, &mut ledger)?;
        profile_table(
            id,
            title,
            &curves,
            self.parameters(vec![("m_tA", "3".into())]),
            &ledger,
            fidelity,
        )
    }

    /// The velocity figure at m_tA = 3.
    pub fn velocities(
        &self,
        id: &'static str,
        title: &'static str,
        fidelity: Fidelity,
    ) -> Result<Table, FigureError> {
        let mut ledger = Ledger::default();
        let curves = self.initial_states(id, &mut ledger)?;
        velocity_table(
            id,
            title,
            &curves,
            self.parameters(vec![("m_tA", "3".into())]),
            &ledger,
            fidelity,
        )
    }
}

/// One curve of a profile or velocity figure: a state, its model, its column tag and legend.
pub(super) struct Curve {
    pub tag: String,
    pub legend: String,
    pub model: Model,
    pub state: QuasiSteady,
}

/// The heights' spacing of the profile and velocity tables.
fn dy(fidelity: Fidelity) -> f64 {
    match fidelity {
        Fidelity::Quick => 0.25,
        Fidelity::Full => 0.1,
    }
}

fn pairs(curves: &[Curve]) -> Vec<(Model, QuasiSteady)> {
    curves
        .iter()
        .map(|c| (c.model.clone(), c.state.clone()))
        .collect()
}

/// The state summary of a profile or velocity table's parameters.
fn summary(curves: &[Curve]) -> String {
    curves
        .iter()
        .map(|c| {
            let s = &c.state;
            format!(
                "{}: m_tA = {}, m_dot_A = {:.6e}, D = {:.6}, beta = {:.4}, w_top = {:.6}, nu_max = {:.4}",
                c.legend, s.m_t[0], s.m_dot[0], s.segregation, s.base.depth, s.top[0], s.nu_max
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A profile table: Y, then ν_A, ν_B, w and ν = ν_A + ν_B of each curve on a uniform height
/// grid up to the highest free surface (NaN above a state's own).
pub(super) fn profile_table(
    id: &'static str,
    title: &'static str,
    curves: &[Curve],
    mut parameters: Vec<(&'static str, String)>,
    ledger: &Ledger,
    fidelity: Fidelity,
) -> Result<Table, FigureError> {
    let states = pairs(curves);
    let ys = height_grid(&states, dy(fidelity));
    let n = curves.len();
    let rows: Vec<Vec<f64>> = profile_rows(&states, &ys)
        .into_iter()
        .map(|mut row| {
            let nu: Vec<f64> = (0..n).map(|k| row[1 + k] + row[1 + n + k]).collect();
            row.extend(nu);
            row
        })
        .collect();
    let tags: Vec<String> = curves.iter().map(|c| c.tag.clone()).collect();
    let mut columns = vec!["Y"];
    for prefix in ["nuA_", "nuB_", "w_", "nu_"] {
        columns.extend(tagged(prefix, &tags));
    }
    parameters.push(("states", summary(curves)));
    parameters.extend(ledger.parameters(id)?);
    let legends: Vec<(usize, String)> = (0..n)
        .flat_map(|k| {
            [
                (1 + k, format!("nu_A {}", curves[k].legend)),
                (1 + n + k, format!("nu_B {}", curves[k].legend)),
            ]
        })
        .collect();
    Ok(Table {
        id,
        title,
        equations: "(7.2)-(7.21) with (7.6), (7.20) corrected; (7.28), (7.34) corrected at Y = 0",
        parameters,
        columns,
        rows,
        significant_digits: DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys: legends,
            x_label: "Y".into(),
            y_label: "nu_A, nu_B".into(),
        }),
    })
}

/// A velocity table: Y, then u_A, u_B and (to say where each species is present) ν_A, ν_B of
/// each curve on a uniform height grid, from `Model::velocities` (7.25)–(7.26). u_i is NaN above
/// a state's free surface (and in the top step of heights, above the free surface of the state
/// at m_tA − h of its difference), and where ν_i < ν_top = 1e-6, the solid fraction at which
/// the theory's column ends: there species i is absent and u_i = (flux)/n_i is the noise of
/// the difference over a vanishing density (e.g. u_B = +3.4e-3 at the mesh for α = 0.5, where
/// ν_B = 9e-11 and u_B vanishes in theory).
pub(super) fn velocity_table(
    id: &'static str,
    title: &'static str,
    curves: &[Curve],
    mut parameters: Vec<(&'static str, String)>,
    ledger: &Ledger,
    fidelity: Fidelity,
) -> Result<Table, FigureError> {
    let states = pairs(curves);
    let ys = height_grid(&states, dy(fidelity));
    let n = curves.len();
    let mut rows: Vec<Vec<f64>> = profile_rows(&states, &ys)
        .into_iter()
        .map(|p| {
            let mut row = vec![f64::NAN; 1 + 4 * n];
            row[0] = p[0];
            row[1 + 2 * n..1 + 4 * n].copy_from_slice(&p[1..1 + 2 * n]);
            row
        })
        .collect();
    let mut worst = 0.0_f64;
    let mut solves = 0;
    for (k, c) in curves.iter().enumerate() {
        let v = c.model.velocities(&c.state, &ys).map_err(err(id))?;
        solves += 1 + 4 * v.step.iter().filter(|h| **h > 0.0).count();
        for e in v.dn_dm_error.iter().flatten().flatten() {
            worst = worst.max(*e);
        }
        for (i, y) in v.y.iter().enumerate() {
            if let Some(row) = rows.iter_mut().find(|r| r[0] == *y) {
                for (col, u) in [(1 + k, v.u_a[i]), (1 + n + k, v.u_b[i])] {
                    if row[col + 2 * n] >= NU_TOP {
                        row[col] = u;
                    }
                }
            }
        }
    }
    let tags: Vec<String> = curves.iter().map(|c| c.tag.clone()).collect();
    let mut columns = vec!["Y"];
    for prefix in ["uA_", "uB_", "nuA_", "nuB_"] {
        columns.extend(tagged(prefix, &tags));
    }
    parameters.push(("states", summary(curves)));
    parameters.push((
        "velocities",
        format!(
            "(7.25)-(7.26): u_i = -(m_dot_A dN_i/dm_tA)/n_i, dN_i/dm_tA by Richardson-extrapolated central differences of states solved at rtol 1e-12 ({solves} solves); largest error estimate of a derivative {worst:.1e}; u_i left out (NaN) where nu_i < nu_top = 1e-6"
        ),
    ));
    parameters.extend(ledger.parameters(id)?);
    let legends: Vec<(usize, String)> = (0..n)
        .flat_map(|k| {
            [
                (1 + k, format!("u_A {}", curves[k].legend)),
                (1 + n + k, format!("u_B {}", curves[k].legend)),
            ]
        })
        .collect();
    Ok(Table {
        id,
        title,
        equations: "(7.25)-(7.26) with dm_tA/dt = -m_dot_A, at the quasi-steady states of section 7.3",
        parameters,
        columns,
        rows,
        significant_digits: VELOCITY_DIGITS,
        zero_floor: ZERO_FLOOR,
        plot: Some(PlotSpec {
            x: 0,
            ys: legends,
            x_label: "Y".into(),
            y_label: "u_A, u_B".into(),
        }),
    })
}

/// The free-surface solid fraction of every scene: below it a species is absent.
const NU_TOP: f64 = 1e-6;

/// Significant digits of a velocity table: the derivatives' error estimates reach 4e-6 of
/// ∂N_i/∂m_tA = O(1) (the solves are at rtol 1e-12, the differences Richardson-extrapolated),
/// so four digits of u are good where the species is present in measure.
const VELOCITY_DIGITS: usize = 4;
