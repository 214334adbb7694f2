//! The vibration that drains fastest (Figs 6.11–6.13, 6.17): the intensity α_opt maximizing
//! ṁ₁ at a hold-up, and the degree of normal vibration V_n² maximizing it at a fixed α, by the
//! bracketed maximizer of `solve::minimize` (a coarse scan, then Brent's method; its final
//! bracket is the reported tolerance, and an optimum at an end of the range is reported as
//! such).

use boundary::spec::{StatisticalVibration, VibrationSpec};
use solve::minimize::{Bound, Extremum, MinimizeConfig, maximize, maximize_from};
use solve::pool::in_pool;
use std::cell::Cell;

use crate::SieveError;
use crate::model::Model;

/// The optimum of one vibration parameter at the scene's hold-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The optimal value (α, or V_n²).
    pub value: f64,
    /// ṁ₁ there.
    pub m_dot: f64,
    /// The maximizer's bracket: the optimum lies in it (its width is the tolerance reached).
    pub bracket: (f64, f64),
    /// `Some` when the optimum is an end of the searched range (ṁ₁ monotone towards it).
    pub at_bound: Option<Bound>,
    /// Quasi-steady solves spent.
    pub solves: usize,
}

impl From<Extremum> for Optimum {
    fn from(e: Extremum) -> Self {
        Optimum {
            value: e.x,
            m_dot: e.f,
            bracket: e.bracket,
            at_bound: e.at_bound,
            solves: e.evaluations,
        }
    }
}

/// The range of α searched by [`Model::optimum_alpha`] by default: the extremes.
pub const ALPHA_RANGE: (f64, f64) = (0.05, 10.0);

impl Model {
    /// The statistical vibration of the scene.
    fn statistical(&self) -> Result<StatisticalVibration, SieveError> {
        match self.scene.vibration {
            VibrationSpec::Statistical(v) => Ok(v),
            VibrationSpec::Harmonic(_) => Err(SieveError::KeyChoice {
                keys: "vibration.harmonic",
                reason: "the optimum vibration varies alpha and V_n^2 of a statistical vibration (vibration.statistical)",
            }),
        }
    }

    /// The same scene with the statistical vibration `v` (a new model: the sieve rates
    /// depend on the vibration).
    ///
    /// # Errors
    /// As [`Model::new`].
    pub fn with_vibration(&self, v: StatisticalVibration) -> Result<Model, SieveError> {
        let mut scene = self.scene.clone();
        scene.vibration = VibrationSpec::Statistical(v);
        Ok(self.carry_to(Model::new(&scene)?))
    }

    /// The same scene with the statistical vibration's intensity α.
    ///
    /// # Errors
    /// [`SieveError::KeyChoice`] for a harmonic vibration; as [`Model::new`].
    pub fn with_alpha(&self, alpha: f64) -> Result<Model, SieveError> {
        let v = self.statistical()?;
        self.with_vibration(StatisticalVibration { alpha, ..v })
    }

    /// ṁ₁ of the one quasi-steady state with the statistical vibration `v`, warm-started
    /// from the w_top of the previous evaluation (`warm`, updated): neighbouring vibrations
    /// have neighbouring states, so an outward bracket search from it is enough (a full solve
    /// where it fails).
    fn m_dot_with(&self, v: StatisticalVibration, warm: &Cell<Option<f64>>) -> Result<f64, SieveError> {
        let model = self.with_vibration(v)?;
        let state = match warm.get() {
            Some(w) => model.solve_near(w).or_else(|_| model.unique_state())?,
            None => model.unique_state()?,
        };
        warm.set(Some(state.w_top));
        Ok(state.m_dot)
    }

    /// α_opt: the intensity α ∈ `range` (log-scanned) maximizing ṁ₁ at the scene's hold-up,
    /// with the scene's V_t², V_n², V_τ² (Figs 6.11, 6.12).
    ///
    /// # Errors
    /// [`SieveError::KeyChoice`] for a harmonic vibration; [`SieveError::OutOfRange`] for a
    /// range outside (0, 100]; a quasi-steady solve's error; the maximizer's.
    pub fn optimum_alpha(&self, range: (f64, f64), cfg: &MinimizeConfig) -> Result<Optimum, SieveError> {
        let v = self.statistical()?;
        if !(range.0 > 0.0 && range.0 < range.1 && range.1 <= 100.0) {
            return Err(SieveError::OutOfRange {
                key: "alpha range",
                value: range.0,
                range: "0 < lo < hi <= 100",
            });
        }
        let cfg = MinimizeConfig { log: true, ..*cfg };
        in_pool(|| {
            let warm = Cell::new(None);
            let f = |alpha: f64| self.m_dot_with(StatisticalVibration { alpha, ..v }, &warm);
            Ok(maximize(f, range.0, range.1, &cfg)
                .map_err(SieveError::from)?
                .into())
        })
    }

    /// α_opt as [`Self::optimum_alpha`], warm-started from `guess` (no scan: for histories,
    /// where α_opt moves slowly with m_t).
    ///
    /// # Errors
    /// As [`Self::optimum_alpha`].
    pub fn optimum_alpha_near(
        &self,
        range: (f64, f64),
        guess: f64,
        cfg: &MinimizeConfig,
    ) -> Result<Optimum, SieveError> {
        let v = self.statistical()?;
        in_pool(|| {
            let warm = Cell::new(None);
            let f = |alpha: f64| self.m_dot_with(StatisticalVibration { alpha, ..v }, &warm);
            Ok(maximize_from(f, range, guess, cfg)
                .map_err(SieveError::from)?
                .into())
        })
    }

    /// The degree of normal vibration V_n² ∈ [0, 3] maximizing ṁ₁ at the scene's α, with
    /// V_τ² = 0 and V_t² = 3 − V_n² (Fig 6.17).
    ///
    /// # Errors
    /// As [`Self::optimum_alpha`].
    pub fn optimum_normal_fraction(&self, cfg: &MinimizeConfig) -> Result<Optimum, SieveError> {
        let v = self.statistical()?;
        let cfg = MinimizeConfig { log: false, ..*cfg };
        in_pool(|| {
            let warm = Cell::new(None);
            let f = |vn2: f64| {
                self.m_dot_with(
                    StatisticalVibration {
                        vn2,
                        vt2: 3.0 - vn2,
                        vtau2: 0.0,
                        ..v
                    },
                    &warm,
                )
            };
            Ok(maximize(f, 0.0, 3.0, &cfg).map_err(SieveError::from)?.into())
        })
    }
}
