//! The vibration that drains fastest (Figs 6.11–6.13, 6.17): the intensity α_opt maximizing
//! ṁ₁ at a hold-up, and the degree of normal vibration V_n² maximizing it at a fixed α, by the
//! bracketed maximizer of `solve::minimize` (a coarse scan, then Brent's method; its final
//! bracket is the reported tolerance, and an optimum at an end of the range is reported as
//! such).

use boundary::spec::{StatisticalVibration, VibrationSpec};
use solve::minimize::{Bound, Extremum, MinimizeConfig, maximize, maximize_from};
use solve::pool::in_pool;
use std::cell::RefCell;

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

/// A prediction of w_top whose error estimate is below this (relative) is continued from
/// ([`Model::solve_predicted`]) rather than bracketed: the predictor round's first offset
/// then covers its error.
const CONTINUE_BELOW: f64 = 1e-3;

/// ln w_top at the parameter value `u` predicted from the solved points (u_i, ln w_i): the
/// parabola through the three nearest in u (interpolating or extrapolating), with its
/// difference from the line through the nearest two as the error estimate (conservative: it
/// estimates the line's error); with two points the line and no estimate; with one, its value.
/// Also |ln w_pred − ln w_nearest|, the change the prediction makes. `None` with no points.
fn predict_ln_w(points: &[(f64, f64)], u: f64) -> Option<(f64, f64, Option<f64>)> {
    let mut near: Vec<(f64, f64)> = points.to_vec();
    near.sort_by(|a, b| (a.0 - u).abs().total_cmp(&(b.0 - u).abs()));
    near.dedup_by(|a, b| a.0 == b.0);
    let &(u0, l0) = near.first()?;
    let Some(&(u1, l1)) = near.get(1) else {
        return Some((l0, 0.0, None));
    };
    let line = l0 + (l1 - l0) * (u - u0) / (u1 - u0);
    let Some(&(u2, l2)) = near.get(2) else {
        return Some((line, (line - l0).abs(), None));
    };
    // Lagrange's parabola through the three.
    let parabola = l0 * (u - u1) * (u - u2) / ((u0 - u1) * (u0 - u2))
        + l1 * (u - u0) * (u - u2) / ((u1 - u0) * (u1 - u2))
        + l2 * (u - u0) * (u - u1) / ((u2 - u0) * (u2 - u1));
    if !parabola.is_finite() {
        return Some((l0, 0.0, None));
    }
    Some((parabola, (parabola - l0).abs(), Some((parabola - line).abs())))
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

    /// ṁ₁ of the one quasi-steady state with the statistical vibration `v`, at the value `u`
    /// of the parameter varied (ln α, or V_n²), warm-started from the states solved so far
    /// (`solved`, updated): w_top predicted by [`predict_ln_w`]; where its error estimate is
    /// small (the optimizer's later points, close together), continued from the prediction
    /// ([`Model::solve_predicted`]), else an outward bracket search from it (a full solve
    /// where that fails).
    fn m_dot_with(
        &self,
        v: StatisticalVibration,
        u: f64,
        solved: &RefCell<Vec<(f64, f64)>>,
    ) -> Result<f64, SieveError> {
        let model = self.with_vibration(v)?;
        let predicted = predict_ln_w(&solved.borrow(), u);
        let state = match predicted {
            Some((ln_w, change, Some(err))) if err < CONTINUE_BELOW => model
                .solve_predicted(ln_w.exp(), err, change)
                .or_else(|_| model.unique_state())?,
            Some((ln_w, ..)) => {
                let (a, b) = model.shooting.range;
                model
                    .solve_near(ln_w.exp().clamp(a, b))
                    .or_else(|_| model.unique_state())?
            }
            None => model.unique_state()?,
        };
        solved.borrow_mut().push((u, state.w_top.ln()));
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
            let solved = RefCell::new(Vec::new());
            let f = |alpha: f64| self.m_dot_with(StatisticalVibration { alpha, ..v }, alpha.ln(), &solved);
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
            let solved = RefCell::new(Vec::new());
            let f = |alpha: f64| self.m_dot_with(StatisticalVibration { alpha, ..v }, alpha.ln(), &solved);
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
            let solved = RefCell::new(Vec::new());
            let f = |vn2: f64| {
                self.m_dot_with(
                    StatisticalVibration {
                        vn2,
                        vt2: 3.0 - vn2,
                        vtau2: 0.0,
                        ..v
                    },
                    vn2,
                    &solved,
                )
            };
            Ok(maximize(f, 0.0, 3.0, &cfg).map_err(SieveError::from)?.into())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::predict_ln_w;

    #[test]
    fn the_prediction_is_the_parabola_through_the_three_nearest_points() {
        assert_eq!(predict_ln_w(&[], 1.0), None);
        assert_eq!(predict_ln_w(&[(0.0, 2.0)], 1.0), Some((2.0, 0.0, None)));
        // Two points: the line, no error estimate.
        let (l, change, err) = predict_ln_w(&[(0.0, 1.0), (1.0, 3.0)], 2.0).unwrap();
        assert_eq!((l, change, err), (5.0, 2.0, None));
        // A parabola is reproduced exactly from any three of its points (the farthest of four
        // ignored); the estimate is its distance from the line through the nearest two.
        let q = |u: f64| 1.0 + 2.0 * u - 0.5 * u * u;
        let pts: Vec<(f64, f64)> = [0.0, 1.0, 3.0, 10.0].iter().map(|&u| (u, q(u))).collect();
        let (l, change, err) = predict_ln_w(&pts, 2.0).unwrap();
        assert!((l - q(2.0)).abs() < 1e-14, "{l}");
        // Nearest two to u = 2: 1 and 3; their line at 2 is (q(1) + q(3))/2 = 2.5, q(2) = 3.
        assert!((err.unwrap() - 0.5).abs() < 1e-14);
        assert!((change - (q(2.0) - q(1.0)).abs()).abs() < 1e-14);
        // Repeated points count once.
        let (l, ..) = predict_ln_w(&[(0.0, 1.0), (0.0, 1.0), (1.0, 2.0)], 0.5).unwrap();
        assert!((l - 1.5).abs() < 1e-15);
    }
}
