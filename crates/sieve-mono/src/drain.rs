//! Draining histories (§6.3): dm_t/dt = −ṁ₁(m_t), each rate a quasi-steady solve at the
//! current hold-up warm-started from the nearest solved state, integrated with error control
//! by `solve::march` (instead of the fixed forward-Euler step of (6.35)); the times t* to reach
//! given hold-ups located as events on the dense output.

use solve::march::{History, MarchConfig, MarchEvent, QuasiSteady as MarchSystem, Stop, march};
use solve::minimize::MinimizeConfig;
use solve::pool::in_pool;
use solve::shooting::{self, NearFailure};

use crate::SieveError;
use crate::first::{FIRST_ORDER_ITERATIONS, FIRST_ORDER_TOLERANCE};
use crate::model::Model;
use crate::quasi::{QuasiSteady, SieveShooting};
use crate::scene::Order;

/// The expected relative error of the tangent predictor of [`Model::solve_continued`] per
/// |Δ ln w_top|·|Δm_t|/m_t: the first offset of its predictor round.
const CONTINUATION_ERROR: f64 = 0.1;
/// The smallest half-width of the trust region in ln w_top.
const CONTINUATION_TRUST_FLOOR: f64 = 1e-3;

/// One accepted point of a history: a quasi-steady state at the hold-up of that time.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryPoint {
    /// Time, in √(σ/g).
    pub t: f64,
    /// Hold-up m_t.
    pub m_t: f64,
    /// Flow rate ṁ₁ through the sieve.
    pub m_dot: f64,
    /// The state's free-surface temperature.
    pub w_top: f64,
    /// ν₀ at the mesh.
    pub nu_base: f64,
    /// w₀ at the mesh.
    pub w_base: f64,
    /// Height of the bed β.
    pub depth: f64,
    /// The vibration intensity used, where the history chose it (α_opt, Fig 6.13).
    pub alpha: Option<f64>,
    /// The first-order correction of the rate, in a corrected history (`solver.order =
    /// "first"`): `m_dot` is then the corrected rate.
    pub first_order: Option<PointCorrection>,
}

/// The first-order correction (§6.4) of one point of a corrected history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointCorrection {
    /// The zeroth-order rate ṁ₁ (6.34) it corrects.
    pub m_dot_zeroth: f64,
    /// (ṁ − ṁ₀)/ṁ₀.
    pub correction: f64,
    /// The corrected height L.
    pub height: f64,
}

/// Why a history stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum HistoryStop {
    /// It reached the final hold-up.
    Reached,
    /// The quasi-steady state ceased to exist below the last accepted hold-up.
    Ceased {
        /// The last accepted time.
        t: f64,
        /// The last accepted hold-up.
        m_t: f64,
        /// Why the state at a lower hold-up could not be solved.
        error: Box<SieveError>,
    },
    /// A budget of the march ran out, or its step fell below the minimum.
    Budget {
        /// Which (`max_steps`, `max_evaluations`, `min_step`, non-finite rate).
        what: &'static str,
        /// The last accepted time.
        t: f64,
    },
}

/// A draining history m_t(t), ṁ(t) from the scene's hold-up to `m_end`.
#[derive(Debug, Clone, PartialEq)]
pub struct DrainHistory {
    /// The accepted points, from t = 0; a history that reaches `m_end` ends with the state at
    /// m_end at its time t* (not with the march step that crossed it).
    pub points: Vec<HistoryPoint>,
    /// (m*, t*): the time each requested hold-up was reached, in the order requested, then
    /// the final hold-up `m_end` (`None`: not reached before the history stopped).
    pub t_star: Vec<(f64, Option<f64>)>,
    /// Why it stopped.
    pub stop: HistoryStop,
    /// Quasi-steady solves (rate evaluations, failed ones included).
    pub solves: usize,
    /// Accepted and rejected march steps.
    pub steps: (usize, usize),
    /// The march settings.
    pub config: MarchConfig,
    /// The order of the rates: zeroth, or first-order corrected (`solver.order`).
    pub order: Order,
}

/// The crossing function g(m) = m − m* of a hold-up m* whose time t* is wanted.
type MarkFn = Box<dyn Fn(f64, &[f64; 1]) -> f64>;

/// The rate system of the optimal-vibration march: at each hold-up, α_opt (warm-started
/// from the nearest solved state's α) and −ṁ₁ there.
struct OptimalDrain<'a> {
    model: &'a Model,
    range: (f64, f64),
    cfg: MinimizeConfig,
}

impl MarchSystem<1> for OptimalDrain<'_> {
    type State = (QuasiSteady, f64);
    type Error = SieveError;

    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 1],
        warm: Option<&(QuasiSteady, f64)>,
    ) -> Result<([f64; 1], (QuasiSteady, f64)), SieveError> {
        if let Some(report) = &self.model.progress {
            (report.0)(m[0]);
        }
        let at = self.model.with_holdup(m[0])?;
        let opt = match warm {
            Some((_, alpha)) => at
                .optimum_alpha_near(self.range, *alpha, &self.cfg)
                .or_else(|_| at.optimum_alpha(self.range, &self.cfg))?,
            None => at.optimum_alpha(self.range, &self.cfg)?,
        };
        let state = at.with_alpha(opt.value)?.unique_state()?;
        Ok(([-state.m_dot], (state, opt.value)))
    }
}

/// A state of [`Drain`]: the quasi-steady state, its first-order correction (corrected
/// histories) and the rate used.
type CorrectedState = (QuasiSteady, Option<PointCorrection>, f64);

/// The rate system of the march: −ṁ₁ at each hold-up, warm-started in w_top; with
/// `corrected`, the first-order corrected rate (§6.4) of each state.
struct Drain<'a> {
    model: &'a Model,
    corrected: bool,
}

impl MarchSystem<1> for Drain<'_> {
    type State = CorrectedState;
    type Error = SieveError;

    fn rate(
        &mut self,
        _t: f64,
        m: &[f64; 1],
        warm: Option<&CorrectedState>,
    ) -> Result<([f64; 1], CorrectedState), SieveError> {
        if let Some(report) = &self.model.progress {
            (report.0)(m[0]);
        }
        let at = self.model.with_holdup(m[0])?;
        let state = match warm {
            Some((w, ..)) => at.solve_continued(w).or_else(|_| at.unique_state())?,
            None => at.unique_state()?,
        };
        if !self.corrected {
            let m_dot = state.m_dot;
            return Ok(([-m_dot], (state, None, m_dot)));
        }
        let c = at.first_order(&state, FIRST_ORDER_TOLERANCE, FIRST_ORDER_ITERATIONS)?;
        let point = PointCorrection {
            m_dot_zeroth: state.m_dot,
            correction: c.correction,
            height: c.depth,
        };
        Ok(([-c.m_dot], (state, Some(point), c.m_dot)))
    }
}

impl Model {
    /// The quasi-steady state nearest to a guess of w_top (a bracket search outward from
    /// `w_guess`, `solve::shooting::root_near`, then the refinement and checks of
    /// [`Model::solve`]): for histories and sweeps, where a neighbouring state is known.
    ///
    /// # Errors
    /// [`SieveError::NoQuasiSteadyState`] when no sign change is found near the guess; the
    /// root's rejection otherwise.
    pub fn solve_near(&self, w_guess: f64) -> Result<QuasiSteady, SieveError> {
        let (a, b) = self.shooting.range;
        if !(w_guess.is_finite() && (a..=b).contains(&w_guess)) {
            return Err(SieveError::OutOfRange {
                key: "w_guess",
                value: w_guess,
                range: "[solver.w_top_min, solver.w_top_max]",
            });
        }
        let problem = SieveShooting { model: self };
        let found =
            in_pool(|| shooting::root_near(&problem, w_guess, &self.shooting)).map_err(|e| match e {
                NearFailure::NoSignChange(n) => SieveError::NoQuasiSteadyState {
                    m_t: self.scene.flow.m_t,
                    w_min: n.reach.0,
                    w_max: n.reach.1,
                    points: n.points,
                    evaluated: n.evaluated,
                    r_first: n.residuals.0,
                    r_last: n.residuals.1,
                },
                NearFailure::Rejected { bracket, rejection } => SieveError::AllRejected {
                    m_t: self.scene.flow.m_t,
                    rejected: vec![(bracket, rejection)],
                },
            })?;
        self.accept(found)
    }

    /// The quasi-steady state at this model's hold-up on the branch of `from`, a state of the
    /// same scene at a nearby hold-up (histories, sweeps in m_t): w_top predicted along
    /// `from`'s tangent ([`crate::quasi::Tangent`]), then the ladder's predictor round and
    /// rounds of full shots from there (`solve::shooting::root_continued`: no scan, no bracket
    /// search), confined to half the predicted change of ln w_top around the prediction, and
    /// the checks of [`Model::solve`]. Where `from` has no tangent or the continuation fails
    /// (a prediction that is off, a state that fails its checks), [`Model::solve_near`] from
    /// the prediction: the same state at the cost of a bracket search.
    ///
    /// # Errors
    /// As [`Model::solve_near`].
    pub fn solve_continued(&self, from: &QuasiSteady) -> Result<QuasiSteady, SieveError> {
        let (a, b) = self.shooting.range;
        let Some(t) = from.tangent else {
            return self.solve_near(from.w_top.clamp(a, b));
        };
        let m = self.scene.flow.m_t;
        let dln = t.dln_w_dm * (m - t.m_t);
        let prediction = from.w_top * dln.exp();
        if !prediction.is_finite() {
            return self.solve_near(from.w_top.clamp(a, b));
        }
        // The tangent's error is second order: ~ |Δ ln w|·|Δm|/m times a constant, measured at
        // 0.003–0.3 on Fig 6.4's sieve for 1 % steps at m_t = 2 to 40 (docs/performance.md).
        let expected = CONTINUATION_ERROR * dln.abs() * ((m - t.m_t) / t.m_t).abs();
        self.solve_predicted(prediction, expected, dln.abs())
    }

    /// The quasi-steady state from a prediction of w_top with an expected relative error
    /// `expected`, made from a state whose ln w_top differs by `change` (continuation in m_t,
    /// or in a vibration parameter): `solve::shooting::root_continued` from it with a first
    /// offset of `expected`, inside half of `change` (at least 1e-3) around it, and the
    /// checks of [`Model::solve`]; [`Model::solve_near`] from the prediction where that fails.
    pub(crate) fn solve_predicted(
        &self,
        prediction: f64,
        expected: f64,
        change: f64,
    ) -> Result<QuasiSteady, SieveError> {
        let (a, b) = self.shooting.range;
        let prediction = prediction.clamp(a, b);
        in_pool(|| {
            let problem = SieveShooting { model: self };
            // A prediction expected within the acceptance tolerance skips the predictor round.
            let offset = expected * prediction;
            let half = (0.5 * change).max(CONTINUATION_TRUST_FLOOR);
            let trust = (
                (prediction * (-half).exp()).max(a),
                (prediction * half.exp()).min(b),
            );
            shooting::root_continued(&problem, prediction, offset, trust, &self.shooting)
                .ok()
                .and_then(|found| self.accept(found).ok())
                .map_or_else(|| self.solve_near(prediction), Ok)
        })
    }

    /// The one quasi-steady state at the scene's hold-up ([`Model::solve`]); the nearest to
    /// the middle of the log range if there were several.
    ///
    /// # Errors
    /// As [`Model::solve`].
    pub fn unique_state(&self) -> Result<QuasiSteady, SieveError> {
        let mut states = self.solve()?.states;
        // `solve` returns at least one state or an error.
        Ok(states.swap_remove(0))
    }

    /// The draining history from the scene's hold-up down to `m_end` (< `flow.m_t`), with the
    /// times t* at which it reaches each of `t_star_at` (hold-ups in (m_end, flow.m_t)),
    /// integrated by `solve::march` with `cfg` (its rtol, atol control the hold-up m_t(t)).
    /// The scene's `solver.order` chooses the rates: zeroth order (§6.3), or each state's
    /// first-order corrected rate (§6.4, [`Model::first_order`] at [`FIRST_ORDER_TOLERANCE`]);
    /// where a correction fails on the way, the history stops there with the reason
    /// ([`HistoryStop::Ceased`]).
    ///
    /// # Errors
    /// [`SieveError::OutOfRange`] for `m_end` not below the hold-up (or below 1e-3) or a
    /// t* hold-up outside (m_end, m_t); the initial state's error; invalid march settings.
    pub fn drain(
        &self,
        m_end: f64,
        t_star_at: &[f64],
        cfg: &MarchConfig,
    ) -> Result<DrainHistory, SieveError> {
        in_pool(|| {
            let corrected = self.scene.solver.order == Order::First;
            let mut system = Drain {
                model: self,
                corrected,
            };
            self.run_history(
                &mut system,
                m_end,
                t_star_at,
                cfg,
                |(s, c, m_dot): &CorrectedState| (s, None, *c, *m_dot),
            )
        })
    }

    /// The draining history when the vibration intensity follows α_opt(m_t) at every instant
    /// (Fig 6.13): each rate maximizes ṁ₁ over α ∈ `range` ([`Model::optimum_alpha`], then
    /// warm-started from the nearest solved α), with the scene's V_t², V_n², V_τ². Each point
    /// records the α used.
    ///
    /// # Errors
    /// As [`Self::drain`]; [`SieveError::KeyChoice`] for a harmonic vibration, or with
    /// `solver.order = "first"` (α_opt maximizes the zeroth-order rate).
    pub fn drain_optimal(
        &self,
        m_end: f64,
        t_star_at: &[f64],
        cfg: &MarchConfig,
        range: (f64, f64),
        opt: &MinimizeConfig,
    ) -> Result<DrainHistory, SieveError> {
        if self.scene.solver.order == Order::First {
            return Err(SieveError::KeyChoice {
                keys: "history.alpha = \"optimal\", solver.order = \"first\"",
                reason: "alpha_opt maximizes the zeroth-order flow rate: a history following it is zeroth order (set solver.order = \"zeroth\")",
            });
        }
        in_pool(|| {
            let mut system = OptimalDrain {
                model: self,
                range,
                cfg: *opt,
            };
            self.run_history(
                &mut system,
                m_end,
                t_star_at,
                cfg,
                |(s, a): &(QuasiSteady, f64)| (s, Some(*a), None, s.m_dot),
            )
        })
    }

    /// The march of a history and its points, for any rate system whose state holds a
    /// quasi-steady state (and the α it used, if it chose one).
    fn run_history<Q>(
        &self,
        system: &mut Q,
        m_end: f64,
        t_star_at: &[f64],
        cfg: &MarchConfig,
        view: impl Fn(&Q::State) -> (&QuasiSteady, Option<f64>, Option<PointCorrection>, f64),
    ) -> Result<DrainHistory, SieveError>
    where
        Q: MarchSystem<1, Error = SieveError>,
    {
        let m0 = self.scene.flow.m_t;
        if !(m_end.is_finite() && m_end >= 1e-3 && m_end < m0) {
            return Err(SieveError::OutOfRange {
                key: "m_end",
                value: m_end,
                range: "[1e-3, flow.m_t)",
            });
        }
        for &m in t_star_at {
            if !(m.is_finite() && m > m_end && m < m0) {
                return Err(SieveError::OutOfRange {
                    key: "t_star_at",
                    value: m,
                    range: "(m_end, flow.m_t)",
                });
            }
        }
        let end = move |_t: f64, m: &[f64; 1]| m[0] - m_end;
        // One crossing function per t* hold-up: g(m) = m − m*.
        let marks: Vec<MarkFn> = t_star_at
            .iter()
            .map(|&ms| Box::new(move |_t: f64, m: &[f64; 1]| m[0] - ms) as MarkFn)
            .collect();
        let mut events = vec![MarchEvent {
            g: &end,
            terminal: true,
        }];
        events.extend(marks.iter().map(|g| MarchEvent {
            g: g.as_ref(),
            terminal: false,
        }));
        let h: History<1, Q::State, SieveError> =
            march(system, 0.0, [m0], f64::INFINITY, cfg, &events, &[]).map_err(SieveError::from)?;
        let stop = match h.stop {
            Stop::End | Stop::Event { .. } => HistoryStop::Reached,
            Stop::Ceased { t, m, error } => HistoryStop::Ceased {
                t,
                m_t: m[0],
                error: Box::new(error),
            },
            Stop::NonFinite { t, .. } => HistoryStop::Budget {
                what: "non-finite rate",
                t,
            },
            Stop::MaxSteps { t, .. } => HistoryStop::Budget { what: "max_steps", t },
            Stop::MaxEvaluations { t, .. } => HistoryStop::Budget {
                what: "max_evaluations",
                t,
            },
            Stop::StepSizeTooSmall { t, .. } => HistoryStop::Budget { what: "min_step", t },
        };
        let t_star = t_star_at
            .iter()
            .enumerate()
            .map(|(i, &ms)| (ms, h.events.iter().find(|e| e.index == i + 1).map(|e| e.t)))
            .collect();
        let point = |t: f64, m: f64, state: &Q::State| {
            let (q, alpha, first_order, m_dot) = view(state);
            HistoryPoint {
                t,
                m_t: m,
                m_dot,
                w_top: q.w_top,
                nu_base: q.base.nu,
                w_base: q.base.w,
                depth: q.base.depth,
                alpha,
                first_order,
            }
        };
        let t_end = h.events.iter().find(|e| e.index == 0).map(|e| e.t);
        // The march keeps the whole step that crossed m_end; the history ends at m_end itself:
        // the points before the crossing, then the state solved at m_end (warm-started from
        // the last point before it).
        let mut points: Vec<HistoryPoint> = h
            .points
            .iter()
            .filter(|p| t_end.is_none_or(|te| p.t < te))
            .map(|p| point(p.t, p.m[0], &p.state))
            .collect();
        if let Some(te) = t_end {
            let warm = h.points.iter().rev().find(|p| p.t < te).map(|p| &p.state);
            let (_, state) = system.rate(te, &[m_end], warm)?;
            points.push(point(te, m_end, &state));
        }
        // The final hold-up is the terminal event 0: its time, or not reached.
        let mut t_star: Vec<(f64, Option<f64>)> = t_star;
        t_star.push((m_end, t_end));
        Ok(DrainHistory {
            points,
            t_star,
            stop,
            solves: h.info.evaluations,
            steps: (h.info.steps, h.info.rejected),
            config: h.info.config,
            order: self.scene.solver.order,
        })
    }
}
