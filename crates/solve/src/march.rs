//! Error-controlled time marching of a quasi-steady state: dm/dt = −ṁ(m), where every
//! evaluation of the rate is itself a steady solve (eq. (6.35), §7.5).
//!
//! The dissertation steps eq. (6.35), m_t(t + δt) = m_t(t) − ṁ₁ δt, with a fixed forward-Euler
//! step. [`march`] replaces it by an embedded Runge–Kutta pair with step-size control (the
//! Dormand–Prince 5(4) tableau of [`crate::ode`] by default, or Bogacki–Shampine 3(2)),
//! so the number of steady solves follows the wanted accuracy. The caller's system
//! ([`QuasiSteady`]) returns the rate *and* the solved state (profiles, the shooting
//! unknowns), and receives the nearest previously solved state as a warm start.
//!
//! The march stops at `t_end`, at a terminal event (e.g. "the hold-up reached m*", located on
//! the continuous solution by Brent), or where the quasi-steady state **ceases to exist**: a
//! rate that fails at a trial point shrinks the step towards the last accepted point, and when
//! it still fails within [`MarchConfig::min_step`] of it the march stops with
//! [`Stop::Ceased`]. Every such stop returns the history computed so far in `Ok`
//! ([`History::stop`] says why it stopped; [`History::completed`] turns the abnormal stops
//! into a [`SolveError`]). `Err` is kept for what leaves nothing to return: invalid settings or
//! inputs, a rate that fails at the initial point, a non-finite event value.
//!
//! ```
//! use solve::march::{march, MarchConfig, MarchEvent, QuasiSteady, Stop};
//! use std::convert::Infallible;
//!
//! // dm/dt = −m: a "steady solve" that returns the rate and a payload (here just m).
//! struct Drain;
//! impl QuasiSteady<1> for Drain {
//!     type State = f64;
//!     type Error = Infallible;
//!     fn rate(&mut self, _t: f64, m: &[f64; 1], _warm: Option<&f64>)
//!         -> Result<([f64; 1], f64), Infallible> {
//!         Ok(([-m[0]], m[0]))
//!     }
//! }
//! // The time t* to drain from m = 20 to m* = 2 (exactly ln 10).
//! let g = |_t: f64, m: &[f64; 1]| m[0] - 2.0;
//! let events = [MarchEvent { g: &g, terminal: true }];
//! let cfg = MarchConfig::default();
//! let h = march(&mut Drain, 0.0, [20.0], f64::INFINITY, &cfg, &events, &[]).unwrap();
//! assert_eq!(h.stop, Stop::Event { index: 0 });
//! // Within the tests' rule 50·rtol·m0 / |dm/dt at m*| = 5e-4.
//! assert!((h.events[0].t - 10f64.ln()).abs() < 5e-4);
//! assert!(h.info.evaluations < 100);
//! ```

use crate::Preset;
use crate::error::{SolveError, check};
use crate::ode::{
    A21, A31, A32, A41, A42, A43, A51, A52, A53, A54, A61, A62, A63, A64, A65, A71, A73, A74, A75, A76, C2,
    C3, C4, C5, D1, D3, D4, D5, D6, D7, E1, E3, E4, E5, E6, E7, EVENT_TOL, FAC_MAX, FAC_MIN, dopri_dense,
    hermite, step_factor,
};
use crate::root::brent;
use std::convert::Infallible;

/// The caller's quasi-steady system: the rate dm/dt at a state m, from a steady solve.
pub trait QuasiSteady<const N: usize> {
    /// The solved state (the payload kept with each accepted point: profiles, shooting
    /// unknowns), also handed back as a warm start.
    type State;
    /// The caller's error: the steady solve failed (e.g. no steady state at this m).
    type Error: std::error::Error + Send + Sync + 'static;

    /// dm/dt at (t, m) and the solved state there. `warm` is the previously solved state
    /// nearest to `m` (in the error norm's scaling) among the last accepted point and the
    /// stages already solved in the current step attempt; `None` only at the initial point.
    ///
    /// An `Err` (or a non-finite rate) at a trial point is not fatal: the march shrinks the
    /// step, and stops with [`Stop::Ceased`] (or [`Stop::NonFinite`]) when it still fails
    /// within the minimum step of the last accepted point.
    fn rate(
        &mut self,
        t: f64,
        m: &[f64; N],
        warm: Option<&Self::State>,
    ) -> Result<([f64; N], Self::State), Self::Error>;
}

/// The embedded Runge–Kutta pair of [`march`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MarchMethod {
    /// Dormand–Prince 5(4) \[1\] (the tableau of [`crate::ode`]): FSAL, 6 new evaluations per
    /// step, Hairer's 4th-order dense output. The default: on the test problems it reaches
    /// every error from 1e-4 down with fewer solves than Bogacki–Shampine
    /// (`docs/parts/solve.md`).
    #[default]
    DormandPrince,
    /// Bogacki–Shampine 3(2) \[4\]: FSAL, 3 new evaluations per step, the 3rd-order solution
    /// propagated, cubic Hermite dense output (3rd order). Cheaper steps, but more of them
    /// for the same error; its embedded estimate is, to leading order, h³·m'''/48, blind
    /// where m''' = 0 (it under-estimates the error of a drain whose m(t) is nearly
    /// quadratic).
    BogackiShampine,
}

/// Settings of [`march`].
///
/// A step is accepted when the RMS over components of
/// `err_i / (atol + rtol·max(|m_i|, |m_i'|))` is ≤ 1, `err_i` the embedded local-error
/// estimate; the next step is `h·0.9·err^(−1/(q+1))` clamped to ×[0.2, 5] (no growth right
/// after a rejection), q the order of the embedded estimate — the controller of
/// [`crate::ode`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchConfig {
    /// The Runge–Kutta pair.
    pub method: MarchMethod,
    /// Relative tolerance, in [0, 1).
    pub rtol: f64,
    /// Absolute tolerance, finite and ≥ 0; `rtol + atol > 0`.
    pub atol: f64,
    /// First step (finite, > 0; clamped to [`min_step`, `max_step`]), or `None` for
    /// `0.5·(d0/d1)·d0^(−1/(q+1))` with d0, d1 the scaled norms of m0 and dm/dt (the first
    /// factor of Hairer's estimate, without its extra evaluation).
    ///
    /// [`min_step`]: MarchConfig::min_step
    /// [`max_step`]: MarchConfig::max_step
    pub first_step: Option<f64>,
    /// Smallest step, finite and > 0: a rate that fails on a trial step this short stops the
    /// march ([`Stop::Ceased`]), so it is also the resolution of the time where the state
    /// ceases to exist; a step this short rejected by the error test stops it with
    /// [`Stop::StepSizeTooSmall`].
    pub min_step: f64,
    /// Largest step, ≥ `min_step` (may be +∞).
    pub max_step: f64,
    /// Bound on attempted steps (accepted + rejected), ≥ 1.
    pub max_steps: usize,
    /// Bound on calls of [`QuasiSteady::rate`] (the steady solves), ≥ 1.
    pub max_evaluations: usize,
}

impl MarchConfig {
    /// Dormand–Prince with (rtol, atol, min_step) = (1e-4, 1e-7, 1e-6) / (1e-6, 1e-9, 1e-8)
    /// / (1e-9, 1e-12, 1e-10); no first step (estimated), max step +∞, 10 000 steps,
    /// 50 000 evaluations.
    pub fn preset(p: Preset) -> Self {
        let (rtol, atol, min_step) = match p {
            Preset::Fast => (1e-4, 1e-7, 1e-6),
            Preset::Default => (1e-6, 1e-9, 1e-8),
            Preset::Accurate => (1e-9, 1e-12, 1e-10),
        };
        Self {
            method: MarchMethod::DormandPrince,
            rtol,
            atol,
            first_step: None,
            min_step,
            max_step: f64::INFINITY,
            max_steps: 10_000,
            max_evaluations: 50_000,
        }
    }

    /// `InvalidConfig` naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SolveError<Infallible>> {
        let tol_range = "rtol in [0, 1), atol finite >= 0, rtol + atol > 0";
        check((0.0..1.0).contains(&self.rtol), "rtol", self.rtol, tol_range)?;
        check(
            self.atol.is_finite() && self.atol >= 0.0,
            "atol",
            self.atol,
            tol_range,
        )?;
        check(self.rtol + self.atol > 0.0, "atol", self.atol, tol_range)?;
        if let Some(h) = self.first_step {
            check(h.is_finite() && h > 0.0, "first_step", h, "finite, > 0")?;
        }
        check(
            self.min_step.is_finite() && self.min_step > 0.0,
            "min_step",
            self.min_step,
            "finite, > 0",
        )?;
        check(
            self.max_step >= self.min_step,
            "max_step",
            self.max_step,
            ">= min_step (may be +inf)",
        )?;
        check(self.max_steps >= 1, "max_steps", self.max_steps as f64, ">= 1")?;
        check(
            self.max_evaluations >= 1,
            "max_evaluations",
            self.max_evaluations as f64,
            ">= 1",
        )
    }
}

impl Default for MarchConfig {
    fn default() -> Self {
        Self::preset(Preset::Default)
    }
}

/// An event function g(t, m) of [`march`], located where it crosses zero.
#[derive(Clone, Copy)]
pub struct MarchEvent<'a, const N: usize> {
    /// g(t, m); a non-finite value is an error ([`SolveError::NonFinite`]).
    pub g: &'a dyn Fn(f64, &[f64; N]) -> f64,
    /// Stop the march at the first crossing (else only record every crossing).
    pub terminal: bool,
}

impl<const N: usize> std::fmt::Debug for MarchEvent<'_, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MarchEvent")
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// A located event crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event in the `events` given to [`march`].
    pub index: usize,
    /// The crossing time (on the dense output, to 1e-14 of the step).
    pub t: f64,
    /// The state there, from the dense output (no solve).
    pub m: [f64; N],
}

/// An accepted point of the march: a steady solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Point<const N: usize, S> {
    /// Time.
    pub t: f64,
    /// State (the hold-ups).
    pub m: [f64; N],
    /// dm/dt there.
    pub rate: [f64; N],
    /// The caller's solved state there.
    pub state: S,
}

/// Why the march stopped. All but `End` and `Event` stop short of `t_end`; the history up to
/// the last accepted point is valid in every case.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop<const N: usize, E> {
    /// Reached `t_end`.
    End,
    /// A terminal event fired (the last of [`History::events`]); the step containing it is
    /// kept whole.
    Event {
        /// Index of the event.
        index: usize,
    },
    /// The quasi-steady state ceased to exist: the rate failed on every trial down to the
    /// minimum step beyond the last accepted point (t, m); `error` is the caller's error on
    /// the last such trial.
    Ceased {
        /// The last accepted time.
        t: f64,
        /// The last accepted state.
        m: [f64; N],
        /// The caller's error.
        error: E,
    },
    /// As `Ceased`, but the last failing trial returned a non-finite rate (or its stage
    /// state was non-finite) rather than an error.
    NonFinite {
        /// The last accepted time.
        t: f64,
        /// The last accepted state.
        m: [f64; N],
    },
    /// The step budget [`MarchConfig::max_steps`] ran out.
    MaxSteps {
        /// The budget.
        steps: usize,
        /// The last accepted time.
        t: f64,
    },
    /// The evaluation budget [`MarchConfig::max_evaluations`] ran out.
    MaxEvaluations {
        /// The budget.
        evaluations: usize,
        /// The last accepted time.
        t: f64,
    },
    /// The error test rejected a step of [`MarchConfig::min_step`], or the step fell below
    /// 10 ulp of t.
    StepSizeTooSmall {
        /// The last accepted time.
        t: f64,
        /// The step the controller asked for.
        step: f64,
    },
}

/// Cost and settings of a march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchInfo {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (by the error test or by a failed rate).
    pub rejected: usize,
    /// Of the rejected steps, those where the rate failed or was non-finite.
    pub failed: usize,
    /// Calls of [`QuasiSteady::rate`] (steady solves), failed ones included.
    pub evaluations: usize,
    /// The settings used.
    pub config: MarchConfig,
}

/// Continuous extension of one accepted step.
#[derive(Debug, Clone, PartialEq)]
enum Dense<const N: usize> {
    /// Cubic Hermite on the step's end points and rates (stored in the points).
    Hermite,
    /// Hairer's DOPRI5 coefficients.
    Dopri([[f64; N]; 5]),
}

/// The result of [`march`]: every accepted point with its solved state, the events, the
/// requested outputs, why it stopped, and the cost.
#[derive(Debug, Clone, PartialEq)]
pub struct History<const N: usize, S, E> {
    /// Accepted points, from t0 to where the march stopped.
    pub points: Vec<Point<N, S>>,
    /// Located event crossings, in time order.
    pub events: Vec<EventHit<N>>,
    /// (t, m) at each requested output time that the march reached, in the order requested
    /// (dense output, no solve).
    pub outputs: Vec<(f64, [f64; N])>,
    /// Why the march stopped.
    pub stop: Stop<N, E>,
    /// Cost and settings.
    pub info: MarchInfo,
    dense: Vec<Dense<N>>,
}

impl<const N: usize, S, E> History<N, S, E> {
    /// The state at any t between the first and the last accepted point, from the dense
    /// output (no solve); `None` outside or for a non-finite t.
    pub fn at(&self, t: f64) -> Option<[f64; N]> {
        let (first, last) = (self.points.first()?, self.points.last()?);
        if !(first.t..=last.t).contains(&t) {
            return None;
        }
        let i = self
            .points
            .partition_point(|p| p.t <= t)
            .saturating_sub(1)
            .min(self.dense.len().saturating_sub(1));
        if self.dense.is_empty() || t == self.points[i].t {
            return Some(self.points[i].m);
        }
        Some(self.dense_at(
            i,
            (t - self.points[i].t) / (self.points[i + 1].t - self.points[i].t),
        ))
    }

    /// Dense output of step `i` at the fraction θ of the step.
    fn dense_at(&self, i: usize, theta: f64) -> [f64; N] {
        let (p0, p1) = (&self.points[i], &self.points[i + 1]);
        match &self.dense[i] {
            Dense::Hermite => hermite(&p0.m, &p1.m, &p0.rate, &p1.rate, p1.t - p0.t, theta),
            Dense::Dopri(r) => dopri_dense(r, theta),
        }
    }

    /// `Ok(self)` if the march reached `t_end` or a terminal event; otherwise its stop as a
    /// [`SolveError`] (`Ceased`, `NonFinite`, `MaxSteps`, `MaxEvaluations`,
    /// `StepSizeTooSmall`, at the last accepted time), the history dropped — for callers that
    /// need the whole range.
    pub fn completed(self) -> Result<Self, SolveError<E>> {
        match self.stop {
            Stop::End | Stop::Event { .. } => Ok(self),
            Stop::Ceased { t, error, .. } => Err(SolveError::Ceased { x: t, error }),
            Stop::NonFinite { t, .. } => Err(SolveError::NonFinite { x: t }),
            Stop::MaxSteps { steps, t } => Err(SolveError::MaxSteps { steps, x: t }),
            Stop::MaxEvaluations { evaluations, t } => Err(SolveError::MaxEvaluations { evaluations, x: t }),
            Stop::StepSizeTooSmall { t, step } => Err(SolveError::StepSizeTooSmall { x: t, step }),
        }
    }
}

/// The [`History`] of a march of the system `Q`.
pub type MarchHistory<const N: usize, Q> =
    History<N, <Q as QuasiSteady<N>>::State, <Q as QuasiSteady<N>>::Error>;

/// An explicit FSAL Runge–Kutta pair: stage i at t + c_i·h from m + h·Σ_j a_ij k_j; the last
/// stage's state is the new solution, its rate the next step's first stage.
struct Tableau {
    c: &'static [f64],
    /// Rows 2..=s.
    a: &'static [&'static [f64]],
    /// Error weights b − b̂ over k_1..k_s.
    e: &'static [f64],
    /// −1/(q + 1), q the order of the embedded solution.
    exponent: f64,
}

/// Bogacki–Shampine 3(2) \[4\].
const BS3: Tableau = Tableau {
    c: &[0.0, 0.5, 0.75, 1.0],
    a: &[&[0.5], &[0.0, 0.75], &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0]],
    // b = (2/9, 1/3, 4/9, 0), b̂ = (7/24, 1/4, 1/3, 1/8).
    e: &[-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0],
    exponent: -1.0 / 3.0,
};

/// Dormand–Prince 5(4), the tableau of [`crate::ode`]; the 7th stage is f at the solution.
const DP5: Tableau = Tableau {
    c: &[0.0, C2, C3, C4, C5, 1.0, 1.0],
    a: &[
        &[A21],
        &[A31, A32],
        &[A41, A42, A43],
        &[A51, A52, A53, A54],
        &[A61, A62, A63, A64, A65],
        &[A71, 0.0, A73, A74, A75, A76],
    ],
    e: &[E1, 0.0, E3, E4, E5, E6, E7],
    exponent: -0.2,
};

/// Most stages of a pair here (DP5).
const MAX_STAGES: usize = 7;

fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// How a step attempt ended.
enum Attempt<E> {
    Solved,
    /// The rate failed (`Some`) or was non-finite (`None`) at stage fraction `c`.
    Failed {
        c: f64,
        error: Option<E>,
    },
    /// The evaluation budget ran out.
    Budget,
}

/// March dm/dt = `system.rate(t, m)` from (t0, m0) to `t_end` (t_end ≥ t0; +∞ marches until
/// an event, cessation or a budget ends it), with error control, events and dense output.
///
/// `events` are located between accepted points where g_k changes sign (or is exactly zero at
/// a step end; a zero at t0 does not fire, and two crossings inside one step cancel), by Brent
/// on the step's dense output, to 1e-14 of the step, without solves. `outputs` (each in
/// [t0, t_end]) are filled from the dense output for those the march reached.
///
/// # Errors
/// `InvalidConfig` for bad settings, a non-finite t0, a NaN t_end or t_end < t0, an output
/// time outside [t0, t_end]; `NonFinite` for a non-finite m0, rate at t0 or event value;
/// `System` when the rate fails at t0 (there is no state to march from); `NotConverged` if an
/// event's Brent iteration exceeds its 100 iterations. Every stop after the first solve is
/// `Ok` with [`History::stop`] saying why.
pub fn march<const N: usize, Q: QuasiSteady<N>>(
    system: &mut Q,
    t0: f64,
    m0: [f64; N],
    t_end: f64,
    config: &MarchConfig,
    events: &[MarchEvent<'_, N>],
    outputs: &[f64],
) -> Result<MarchHistory<N, Q>, SolveError<Q::Error>> {
    config.validate().map_err(SolveError::widen)?;
    check(t0.is_finite(), "t0", t0, "finite").map_err(SolveError::widen)?;
    check(t_end >= t0, "t_end", t_end, ">= t0 (may be +inf)").map_err(SolveError::widen)?;
    for &to in outputs {
        check((t0..=t_end).contains(&to), "outputs", to, "each in [t0, t_end]").map_err(SolveError::widen)?;
    }
    if !finite(&m0) {
        return Err(SolveError::NonFinite { x: t0 });
    }
    let tab = match config.method {
        MarchMethod::BogackiShampine => &BS3,
        MarchMethod::DormandPrince => &DP5,
    };
    let s = tab.c.len();
    let (rtol, atol) = (config.rtol, config.atol);
    let g_all = |t: f64, m: &[f64; N]| -> Result<Vec<f64>, SolveError<Q::Error>> {
        events
            .iter()
            .map(|ev| {
                let v = (ev.g)(t, m);
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(SolveError::NonFinite { x: t })
                }
            })
            .collect()
    };

    let mut evaluations = 1;
    let (k0, st0) = system.rate(t0, &m0, None).map_err(SolveError::System)?;
    if !finite(&k0) {
        return Err(SolveError::NonFinite { x: t0 });
    }
    let mut h_hist = History {
        points: vec![Point {
            t: t0,
            m: m0,
            rate: k0,
            state: st0,
        }],
        events: Vec::new(),
        outputs: Vec::new(),
        stop: Stop::End,
        info: MarchInfo {
            steps: 0,
            rejected: 0,
            failed: 0,
            evaluations,
            config: *config,
        },
        dense: Vec::new(),
    };
    let mut g_prev = g_all(t0, &m0)?;
    let (mut steps, mut rejected, mut failed) = (0usize, 0usize, 0usize);

    // The scaled RMS norm of the error test.
    let norm = |v: &[f64; N], y0: &[f64; N], y1: &[f64; N]| -> f64 {
        if N == 0 {
            return 0.0;
        }
        let sum: f64 = (0..N)
            .map(|j| (v[j] / (atol + rtol * y0[j].abs().max(y1[j].abs()))).powi(2))
            .sum();
        (sum / N as f64).sqrt()
    };
    let mut h = match config.first_step {
        Some(h) => h,
        None => {
            let d0 = norm(&m0, &m0, &m0);
            let d1 = norm(&k0, &m0, &m0);
            if d0 < 1e-10 || d1 < 1e-10 {
                1e-6
            } else {
                0.5 * (d0 / d1) * d0.powf(tab.exponent)
            }
        }
    };
    if !(h.is_finite() && h > 0.0) {
        // A zero scale (atol = 0 at m = 0) leaves no estimate.
        h = 1e-6;
    }
    h = h.clamp(config.min_step, config.max_step);
    let mut fac_max = FAC_MAX;
    // Earliest stage time known to fail beyond the last accepted point: later trials bisect
    // towards it, so the time where the state ceases is found in O(log) attempts.
    let mut t_fail: Option<f64> = None;
    let mut ks = [[0.0; N]; MAX_STAGES];
    let mut stage_states: Vec<([f64; N], Q::State)> = Vec::with_capacity(MAX_STAGES);

    let stop = loop {
        if t_end == t0 {
            break Stop::End;
        }
        let last_pt = h_hist.points.last().expect("the initial point is always there");
        let (t, m) = (last_pt.t, last_pt.m);
        if steps + rejected >= config.max_steps {
            break Stop::MaxSteps {
                steps: config.max_steps,
                t,
            };
        }
        if let Some(tf) = t_fail {
            if tf <= t {
                t_fail = None;
            } else {
                h = h.min(0.5 * (tf - t)).max(config.min_step);
            }
        }
        h = h.min(config.max_step);
        if h <= 10.0 * f64::EPSILON * t.abs() || h < f64::MIN_POSITIVE {
            break Stop::StepSizeTooSmall { t, step: h };
        }
        let mut last = false;
        if t + 1.01 * h >= t_end {
            h = t_end - t;
            last = true;
        }

        // One step attempt: stages 2..=s, each solved warm from the nearest solved state.
        ks[0] = last_pt.rate;
        stage_states.clear();
        let mut attempt = Attempt::Solved;
        for i in 1..s {
            let row = tab.a[i - 1];
            let mut y = m;
            for (j, &aij) in row.iter().enumerate() {
                for (yl, kl) in y.iter_mut().zip(&ks[j]) {
                    *yl += h * aij * kl;
                }
            }
            let ti = if last && tab.c[i] == 1.0 {
                t_end
            } else {
                t + tab.c[i] * h
            };
            if !finite(&y) {
                attempt = Attempt::Failed {
                    c: tab.c[i],
                    error: None,
                };
                break;
            }
            if evaluations >= config.max_evaluations {
                attempt = Attempt::Budget;
                break;
            }
            let scale: [f64; N] = std::array::from_fn(|j| atol + rtol * y[j].abs());
            let dist = |yc: &[f64; N]| -> f64 { (0..N).map(|j| ((y[j] - yc[j]) / scale[j]).powi(2)).sum() };
            let mut warm = &last_pt.state;
            let mut best = dist(&m);
            for (yc, st) in stage_states.iter().rev() {
                let d = dist(yc);
                if d < best {
                    best = d;
                    warm = st;
                }
            }
            evaluations += 1;
            match system.rate(ti, &y, Some(warm)) {
                Ok((k, st)) if finite(&k) => {
                    ks[i] = k;
                    stage_states.push((y, st));
                }
                Ok(_) => {
                    attempt = Attempt::Failed {
                        c: tab.c[i],
                        error: None,
                    };
                    break;
                }
                Err(e) => {
                    attempt = Attempt::Failed {
                        c: tab.c[i],
                        error: Some(e),
                    };
                    break;
                }
            }
        }
        match attempt {
            Attempt::Solved => {}
            Attempt::Budget => {
                break Stop::MaxEvaluations {
                    evaluations: config.max_evaluations,
                    t,
                };
            }
            Attempt::Failed { c, error } => {
                rejected += 1;
                failed += 1;
                if h <= config.min_step {
                    break match error {
                        Some(error) => Stop::Ceased { t, m, error },
                        None => Stop::NonFinite { t, m },
                    };
                }
                let tf = t + c * h;
                t_fail = Some(t_fail.map_or(tf, |old| old.min(tf)));
                h = (0.5 * c * h).max(config.min_step);
                fac_max = 1.0;
                continue;
            }
        }

        let y_new = stage_states.last().expect("s >= 2 stages").0;
        let k_new = ks[s - 1];
        let mut est = [0.0; N];
        for (ei, ki) in tab.e.iter().zip(&ks) {
            for (a, kl) in est.iter_mut().zip(ki) {
                *a += h * ei * kl;
            }
        }
        let err = norm(&est, &m, &y_new);
        let fac = if err.is_finite() {
            step_factor(err, tab.exponent, fac_max)
        } else {
            FAC_MIN
        };
        if !err.is_finite() || err > 1.0 {
            rejected += 1;
            if h <= config.min_step {
                break Stop::StepSizeTooSmall { t, step: h * fac };
            }
            h = (h * fac).max(config.min_step);
            fac_max = 1.0;
            continue;
        }

        // Accept.
        steps += 1;
        let t_new = if last { t_end } else { t + h };
        let dense = match config.method {
            MarchMethod::BogackiShampine => Dense::Hermite,
            MarchMethod::DormandPrince => {
                let k = &ks;
                let dy: [f64; N] = std::array::from_fn(|j| {
                    h * (D1 * k[0][j]
                        + D3 * k[2][j]
                        + D4 * k[3][j]
                        + D5 * k[4][j]
                        + D6 * k[5][j]
                        + D7 * k[6][j])
                });
                let ydiff: [f64; N] = std::array::from_fn(|j| y_new[j] - m[j]);
                let bspl: [f64; N] = std::array::from_fn(|j| h * k[0][j] - ydiff[j]);
                Dense::Dopri([
                    m,
                    ydiff,
                    bspl,
                    std::array::from_fn(|j| ydiff[j] - h * k[6][j] - bspl[j]),
                    dy,
                ])
            }
        };
        let (_, st_new) = stage_states.pop().expect("s >= 2 stages");
        h_hist.points.push(Point {
            t: t_new,
            m: y_new,
            rate: k_new,
            state: st_new,
        });
        h_hist.dense.push(dense);
        let step_index = h_hist.dense.len() - 1;

        let g_new = g_all(t_new, &y_new)?;
        let mut hits: Vec<EventHit<N>> = Vec::new();
        for (index, (&gp, &gn)) in g_prev.iter().zip(&g_new).enumerate() {
            let crossing = gn == 0.0 || (gp != 0.0 && (gp > 0.0) != (gn > 0.0));
            if !crossing {
                continue;
            }
            let (te, me) = if gn == 0.0 {
                (t_new, y_new)
            } else {
                let g = events[index].g;
                let hist = &h_hist;
                let gt = |theta: f64| -> Result<f64, SolveError<Q::Error>> {
                    let v = g(t + theta * (t_new - t), &hist.dense_at(step_index, theta));
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(SolveError::NonFinite {
                            x: t + theta * (t_new - t),
                        })
                    }
                };
                let theta = brent(gt, 0.0, gp, 1.0, gn, &EVENT_TOL)?.x;
                if theta == 1.0 {
                    (t_new, y_new)
                } else {
                    (t + theta * (t_new - t), h_hist.dense_at(step_index, theta))
                }
            };
            hits.push(EventHit { index, t: te, m: me });
        }
        hits.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.index.cmp(&b.index)));
        let mut terminal = None;
        for hit in hits {
            h_hist.events.push(hit);
            if events[hit.index].terminal {
                terminal = Some(hit.index);
                break;
            }
        }
        if let Some(index) = terminal {
            break Stop::Event { index };
        }
        g_prev = g_new;
        if last {
            break Stop::End;
        }
        h = (h * fac).max(config.min_step);
        fac_max = FAC_MAX;
    };

    h_hist.outputs = outputs
        .iter()
        .filter_map(|&to| h_hist.at(to).map(|m| (to, m)))
        .collect();
    h_hist.stop = stop;
    h_hist.info = MarchInfo {
        steps,
        rejected,
        failed,
        evaluations,
        config: *config,
    };
    Ok(h_hist)
}
