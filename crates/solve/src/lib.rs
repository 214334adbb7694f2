//! Numerical solvers for granbc: ODE integration with event location, bracketed root finding,
//! damped Newton for small systems, and pseudo-arclength continuation of a scalar residual.
//!
//! This crate knows ODEs, residuals and tolerances, never the physics: the applications
//! (e.g. the shooting method of §4.3) build their right-hand sides and residuals on top.
//!
//! - [`ode`]: adaptive Dormand–Prince 5(4) or 8(5,3) (DOP853) with Hairer's dense outputs, or
//!   the classical fixed-step RK4 that §4.3 uses; an optional event stops the integration where a function
//!   of the state crosses zero, located on the continuous solution (not the nearest step).
//! - [`root`]: Brent's bracketed root finder with bounded iterations, and a bracket scan that
//!   finds every sign change in a range.
//! - [`shooting`]: every root of a scalar shooting residual in a range, or the one nearest a
//!   guess: the scan, the ladder of refinement from scan to full fidelity (paired secant
//!   rounds, Brent fall-back) with the reported error, and typed rejections.
//! - [`newton`]: damped Newton's method for N equations in N unknowns (the two-unknown
//!   shooting of chapter 7): finite-difference or analytic Jacobians, LU with a condition
//!   check, Armijo backtracking, box bounds, scaled convergence test.
//! - [`minimize`]: the extremum of a scalar f(x) on [a, b] (α_opt of Chapter 6): a coarse
//!   scan for the best of several local extrema, then Brent's minimizer with its final bracket
//!   reported, and an extremum at an end of the interval reported as such.
//! - [`pool`]: runs a solve on the rayon pool once, so that its paired shots and scan
//!   batches join cheaply.
//! - [`continuation`]: follows r(x, p) = 0 through folds and locates the folds.
//! - [`march`]: error-controlled time marching of a quasi-steady state dm/dt = −ṁ(m) whose
//!   every rate is a steady solve (eq. (6.35)), warm-started, with events (the time to reach
//!   a hold-up) and a typed stop where the steady state ceases to exist.
//!
//! Every function takes a plain settings struct ([`ode::OdeConfig`], [`root::RootConfig`],
//! [`newton::NewtonConfig`], [`continuation::ContinuationConfig`], [`march::MarchConfig`],
//! [`minimize::MinimizeConfig`]) with
//! `preset(`[`Preset`]`)` and `Default`, and returns a result that records the settings used
//! and its cost, or a typed [`SolveError`].
//!
//! ```
//! use solve::{Preset, ode::{integrate, OdeConfig, OdeSystem}, root::{find_root, RootConfig}};
//! use std::convert::Infallible;
//!
//! // y'' = -y as a first-order system; y = cos x first crosses zero at π/2.
//! struct Oscillator;
//! impl OdeSystem<2> for Oscillator {
//!     type Error = Infallible;
//!     fn rhs(&self, _x: f64, y: &[f64; 2]) -> Result<[f64; 2], Infallible> {
//!         Ok([y[1], -y[0]])
//!     }
//! }
//! let cfg = OdeConfig::preset(Preset::Default);
//! let event = |_x: f64, y: &[f64; 2]| y[0];
//! let traj = integrate(&Oscillator, 0.0, [1.0, 0.0], 10.0, &cfg, Some(&event)).unwrap();
//! let (x_event, _) = traj.event.unwrap();
//! assert!((x_event - std::f64::consts::FRAC_PI_2).abs() < 1e-8);
//!
//! // The same point by bracketed root finding on cos.
//! let root = find_root(|x| Ok::<_, Infallible>(x.cos()), 1.0, 2.0, &RootConfig::default()).unwrap();
//! assert!((root.x - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! ```
//!
//! # References
//! 1. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//!    Springer 1993, §II.4–II.6 (DOPRI5 coefficients, step-size control, dense output).
//! 2. R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall 1973, ch. 4.
//! 3. H. B. Keller, *Lectures on Numerical Methods in Bifurcation Problems*, Tata Institute 1987
//!    (pseudo-arclength continuation).
//! 4. P. Bogacki, L. F. Shampine, "A 3(2) pair of Runge–Kutta formulas", *Appl. Math. Lett.*
//!    2 (1989) 321–325.
//! 5. J. E. Dennis, R. B. Schnabel, *Numerical Methods for Unconstrained Optimization and
//!    Nonlinear Equations*, SIAM 1996, ch. 6 and 8 (backtracking line search, Broyden's update).
//! 6. K. Gustafsson, "Control-theoretic techniques for stepsize selection in implicit
//!    Runge–Kutta methods", *ACM Trans. Math. Software* 20 (1994) 496–517; E. Hairer,
//!    G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996, §IV.8
//!    (the predictive step-size controller).

pub mod continuation;
mod dop853;
pub mod error;
pub mod march;
pub mod minimize;
pub mod newton;
pub mod ode;
pub mod pool;
pub mod root;
pub mod shooting;

pub use error::{NewtonPoint, SolveError};

/// Accuracy preset shared by every settings struct of this crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Preset {
    /// Loose tolerances for sweeps and previews.
    Fast,
    /// The everyday setting.
    #[default]
    Default,
    /// Tight tolerances for reference solutions.
    Accurate,
}
