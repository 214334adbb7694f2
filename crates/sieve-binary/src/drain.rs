//! Sieving histories (§7.5): d(m_tA, m_tB)/dt = −(ṁ_A, ṁ_B), each rate a quasi-steady solve at
//! the current hold-ups warm-started from the nearest solved state, integrated with error
//! control by `solve::march` (instead of the fixed forward-Euler step of (7.42)); the times t*
//! to reach given hold-ups of either species located as events on the dense output; and, when
//! both species pass (Fig 7.33), the moment ṁ_B overtakes ṁ_A.

use solve::march::{History, MarchConfig, MarchEvent, QuasiSteady as MarchSystem, Stop, march};
use solve::pool::in_pool;
use solve::root::{RootConfig, find_root_from};

use crate::BinaryError;
use crate::model::Model;
use crate::quasi::QuasiSteady;

/// Where a history ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DrainEnd {
    /// When the hold-up of A falls to this value.
    HoldupA(f64),
    /// When the hold-up of B falls to this value.
    HoldupB(f64),
    /// At this time (in √(σ_A/g)).
    Time(f64),
}

/// One accepted point of a history: a quasi-steady state at the hold-ups of that time.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryPoint {
    /// Time, in √(σ_A/g).
    pub t: f64,
    /// (m_tA, m_tB).
    pub m_t: [f64; 2],
    /// (ṁ_A, ṁ_B), (7.41) corrected.
    pub m_dot: [f64; 2],
    /// The free-surface unknowns (w_top, ln ν_B/ν_A).
    pub top: [f64; 2],
    /// (ν_A, ν_B) at the mesh.
    pub nu_base: [f64; 2],
    /// w at the mesh.
    pub w_base: f64,
    /// Height of the bed β.
    pub depth: f64,
    /// Degree of segregation D (7.46) corrected.
    pub segregation: f64,
}

/// Why a history stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum HistoryStop {
    /// It reached its end.
    Reached,
    /// The quasi-steady state ceased to exist beyond the last accepted point.
    Ceased {
        /// The last accepted time.
        t: f64,
        /// The last accepted hold-ups.
        m_t: [f64; 2],
        /// Why the state beyond could not be solved.
        error: Box<BinaryError>,
    },
    /// A budget of the march ran out, or its step fell below the minimum.
    Budget {
        /// Which (`max_steps`, `max_evaluations`, `min_step`, non-finite rate).
        what: &'static str,
        /// The last accepted time.
        t: f64,
    },
}

/// The moment ṁ_B overtakes ṁ_A (both species passing, Fig 7.33).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overtaking {
    /// The time.
    pub t: f64,
    /// (m_tA, m_tB) then.
    pub m_t: [f64; 2],
    /// The fraction of each species that has passed by then, 1 − m_ti(t)/m_ti(0).
    pub passed: [f64; 2],
    /// The common flow rate there.
    pub m_dot: f64,
}

/// A sieving history (m_tA(t), m_tB(t)), (ṁ_A(t), ṁ_B(t)).
#[derive(Debug, Clone, PartialEq)]
pub struct DrainHistory {
    /// The accepted points from t = 0; a history that reaches its end ends with the state at
    /// the end (not the march step that crossed it).
    pub points: Vec<HistoryPoint>,
    /// (m*, t*) for species A: each requested hold-up and its time (`None`: not reached).
    pub t_star_a: Vec<(f64, Option<f64>)>,
    /// (m*, t*) for species B.
    pub t_star_b: Vec<(f64, Option<f64>)>,
    /// When ṁ_B overtakes ṁ_A, if it does within the history.
    pub overtaking: Option<Overtaking>,
    /// Why it stopped.
    pub stop: HistoryStop,
    /// Quasi-steady solves (rate evaluations, failed ones included; the overtaking's too).
    pub solves: usize,
    /// Accepted and rejected march steps.
    pub steps: (usize, usize),
    /// The march settings.
    pub config: MarchConfig,
}

/// The rate system of the march: −(ṁ_A, ṁ_B) at each pair of hold-ups, warm-started from the
/// nearest solved state (the cold search where the warm start fails).
struct Drain<'a> {
    model: &'a Model,
}

impl Drain<'_> {
    fn state(&self, m: &[f64; 2], warm: Option<&QuasiSteady>) -> Result<QuasiSteady, BinaryError> {
        let at = self.model.with_holdups_in_history(m[0], m[1])?;
        match warm {
            Some(w) => at.solve_near(w).or_else(|_| at.solve()),
            None => at.solve(),
        }
    }
}

impl MarchSystem<2> for Drain<'_> {
    type State = QuasiSteady;
    type Error = BinaryError;

    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 2],
        warm: Option<&QuasiSteady>,
    ) -> Result<([f64; 2], QuasiSteady), BinaryError> {
        let s = self.state(m, warm)?;
        Ok(([-s.m_dot[0], -s.m_dot[1]], s))
    }
}

/// The crossing function of a hold-up level of one species.
type MarkFn = Box<dyn Fn(f64, &[f64; 2]) -> f64>;

/// The most (m*) levels a history reports per species.
pub const MAX_T_STAR: usize = 100;

impl Model {
    /// The history of the scene's `[history]` table with its `[solver.march]` settings.
    ///
    /// # Errors
    /// [`BinaryError::KeyChoice`] for a scene without `[history]` or without exactly one end;
    /// as [`Self::drain`].
    pub fn drain_scene(&self) -> Result<DrainHistory, BinaryError> {
        let Some(h) = &self.scene().history else {
            return Err(BinaryError::KeyChoice {
                keys: "history",
                reason: "the scene has no [history] table".into(),
            });
        };
        self.drain(h.end()?, &h.t_star_a, &h.t_star_b, &self.scene().march_config())
    }

    /// The sieving history from the scene's hold-ups to `end`, with the times t* at which the
    /// hold-up of A reaches each of `t_star_a` and that of B each of `t_star_b`, by
    /// `solve::march` with `cfg` (its rtol, atol control m_tA(t), m_tB(t)). A species that
    /// cannot pass keeps its hold-up. Where both pass, the moment ṁ_B overtakes ṁ_A is located
    /// (Brent's method in t on the dense output, a solve at each trial).
    ///
    /// # Errors
    /// [`BinaryError::KeyChoice`] when neither species can pass, or `end` names a species
    /// that cannot; [`BinaryError::OutOfRange`] for an end or a t* level outside the range the
    /// history passes; the initial state's error; invalid march settings.
    pub fn drain(
        &self,
        end: DrainEnd,
        t_star_a: &[f64],
        t_star_b: &[f64],
        cfg: &MarchConfig,
    ) -> Result<DrainHistory, BinaryError> {
        let pass = [self.sieve().can_pass(0)?, self.sieve().can_pass(1)?];
        if !pass[0] && !pass[1] {
            return Err(BinaryError::KeyChoice {
                keys: "mesh.delta_a, material.r",
                reason: format!(
                    "neither species passes a mesh of delta_A = {} (delta_B = {}): nothing drains; the quasi-steady state is the segregation of section 7.4",
                    self.delta_a(),
                    self.delta_a() / self.scene().material.r
                ),
            });
        }
        let f = self.scene().flow;
        let m0 = [f.m_ta, f.m_tb];
        let check = |key: &'static str, m: f64, i: usize| -> Result<(), BinaryError> {
            if !pass[i] {
                return Err(BinaryError::KeyChoice {
                    keys: key,
                    reason: format!(
                        "species {} cannot pass this mesh: its hold-up does not fall",
                        ["A", "B"][i]
                    ),
                });
            }
            if !(m.is_finite() && m >= 1e-4 && m < m0[i]) {
                return Err(BinaryError::OutOfRange {
                    key,
                    value: m,
                    range: "[1e-4, the initial hold-up of the species)",
                });
            }
            Ok(())
        };
        let (terminal, t_end): (Option<(usize, f64)>, f64) = match end {
            DrainEnd::HoldupA(m) => {
                check("history.m_end_a", m, 0)?;
                (Some((0, m)), f64::INFINITY)
            }
            DrainEnd::HoldupB(m) => {
                check("history.m_end_b", m, 1)?;
                (Some((1, m)), f64::INFINITY)
            }
            DrainEnd::Time(t) => {
                if !(t.is_finite() && t > 0.0) {
                    return Err(BinaryError::OutOfRange {
                        key: "history.t_end",
                        value: t,
                        range: "(0, inf)",
                    });
                }
                (None, t)
            }
        };
        for (key, levels, i) in [
            ("history.t_star_a", t_star_a, 0),
            ("history.t_star_b", t_star_b, 1),
        ] {
            if levels.len() > MAX_T_STAR {
                return Err(BinaryError::OutOfRange {
                    key,
                    value: levels.len() as f64,
                    range: "at most 100 hold-ups",
                });
            }
            for &m in levels {
                check(key, m, i)?;
            }
        }
        in_pool(|| self.run_history(terminal, t_end, t_star_a, t_star_b, pass, cfg))
    }

    fn run_history(
        &self,
        terminal: Option<(usize, f64)>,
        t_end: f64,
        t_star_a: &[f64],
        t_star_b: &[f64],
        pass: [bool; 2],
        cfg: &MarchConfig,
    ) -> Result<DrainHistory, BinaryError> {
        let f = self.scene().flow;
        let m0 = [f.m_ta, f.m_tb];
        let end_fn = terminal.map(|(i, m_end)| move |_t: f64, m: &[f64; 2]| m[i] - m_end);
        let marks: Vec<MarkFn> = t_star_a
            .iter()
            .map(|&ms| Box::new(move |_t: f64, m: &[f64; 2]| m[0] - ms) as MarkFn)
            .chain(
                t_star_b
                    .iter()
                    .map(|&ms| Box::new(move |_t: f64, m: &[f64; 2]| m[1] - ms) as MarkFn),
            )
            .collect();
        let mut events = Vec::new();
        if let Some(g) = &end_fn {
            events.push(MarchEvent { g, terminal: true });
        }
        events.extend(marks.iter().map(|g| MarchEvent {
            g: g.as_ref(),
            terminal: false,
        }));
        let offset = usize::from(end_fn.is_some());
        let mut system = Drain { model: self };
        let h: History<2, QuasiSteady, BinaryError> =
            march(&mut system, 0.0, m0, t_end, cfg, &events, &[]).map_err(BinaryError::from)?;
        let stop = match &h.stop {
            Stop::End | Stop::Event { .. } => HistoryStop::Reached,
            Stop::Ceased { t, m, error } => HistoryStop::Ceased {
                t: *t,
                m_t: *m,
                error: Box::new(error.clone()),
            },
            Stop::NonFinite { t, .. } => HistoryStop::Budget {
                what: "non-finite rate",
                t: *t,
            },
            Stop::MaxSteps { t, .. } => HistoryStop::Budget {
                what: "max_steps",
                t: *t,
            },
            Stop::MaxEvaluations { t, .. } => HistoryStop::Budget {
                what: "max_evaluations",
                t: *t,
            },
            Stop::StepSizeTooSmall { t, .. } => HistoryStop::Budget {
                what: "min_step",
                t: *t,
            },
        };
        let time_of = |k: usize| h.events.iter().find(|e| e.index == k).map(|e| e.t);
        let t_a = t_star_a
            .iter()
            .enumerate()
            .map(|(k, &m)| (m, time_of(offset + k)))
            .collect();
        let t_b = t_star_b
            .iter()
            .enumerate()
            .map(|(k, &m)| (m, time_of(offset + t_star_a.len() + k)))
            .collect();
        let point = |t: f64, s: &QuasiSteady| HistoryPoint {
            t,
            m_t: [s.m_t[0], s.m_t[1]],
            m_dot: s.m_dot,
            top: s.top,
            nu_base: [s.base.n[0], self.scene().material.r.powi(3) * s.base.n[1]],
            w_base: s.base.temperature.sqrt(),
            depth: s.base.depth,
            segregation: s.segregation,
        };
        let t_stop = if offset == 1 { time_of(0) } else { None };
        let mut solves = h.info.evaluations;
        let mut points: Vec<HistoryPoint> = h
            .points
            .iter()
            .filter(|p| t_stop.is_none_or(|te| p.t < te))
            .map(|p| point(p.t, &p.state))
            .collect();
        if let (Some(te), Some((i, m_end))) = (t_stop, terminal) {
            // The history ends at the end hold-up itself, solved warm from the last point.
            let warm = h.points.iter().rev().find(|p| p.t < te).map(|p| &p.state);
            let mut m = h.at(te).unwrap_or(m0);
            m[i] = m_end;
            let (_, s) = system.rate(te, &m, warm)?;
            solves += 1;
            points.push(point(te, &s));
        }
        let overtaking = if pass[0] && pass[1] {
            let (o, n) = self.overtaking(&h, &mut system);
            solves += n;
            o
        } else {
            None
        };
        Ok(DrainHistory {
            points,
            t_star_a: t_a,
            t_star_b: t_b,
            overtaking,
            stop,
            solves,
            steps: (h.info.steps, h.info.rejected),
            config: h.info.config,
        })
    }

    /// The first time ṁ_B − ṁ_A changes sign from negative between accepted points, refined
    /// by Brent's method in t (the hold-ups from the dense output, a warm solve at each trial).
    fn overtaking(
        &self,
        h: &History<2, QuasiSteady, BinaryError>,
        system: &mut Drain<'_>,
    ) -> (Option<Overtaking>, usize) {
        let d = |s: &QuasiSteady| s.m_dot[1] - s.m_dot[0];
        let f = self.scene().flow;
        let Some(k) = h
            .points
            .windows(2)
            .position(|w| d(&w[0].state) < 0.0 && d(&w[1].state) >= 0.0)
        else {
            return (None, 0);
        };
        let (p0, p1) = (&h.points[k], &h.points[k + 1]);
        let mut solves = 0;
        let mut last = p0.state.clone();
        let mut g = |t: f64| -> Result<f64, BinaryError> {
            let m = h.at(t).ok_or(BinaryError::OutOfRange {
                key: "t",
                value: t,
                range: "the history's time range",
            })?;
            let (_, s) = system.rate(t, &m, Some(&last))?;
            solves += 1;
            let v = d(&s);
            last = s;
            Ok(v)
        };
        let cfg = RootConfig {
            x_tol: 1e-9 * p1.t,
            ..RootConfig::default()
        };
        let root = find_root_from(&mut g, (p0.t, d(&p0.state)), (p1.t, d(&p1.state)), &cfg);
        let out = root.ok().and_then(|r| {
            let m = h.at(r.x)?;
            Some(Overtaking {
                t: r.x,
                m_t: m,
                passed: [1.0 - m[0] / f.m_ta, 1.0 - m[1] / f.m_tb],
                m_dot: last.m_dot[0],
            })
        });
        (out, solves)
    }
}
