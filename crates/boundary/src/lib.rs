//! Vibration statistics and boundary-condition assembly: the rates at which momentum and
//! energy (and, at a sieve, mass) are transferred between a granular flow and a vibrating
//! boundary (Chapters 3 and 5).
//!
//! The main entry points are [`bumpy::BumpyBoundary`] (an impenetrable bumpy wall, eqs. (3.23),
//! (3.30), (3.31)) and [`sieve::SieveBoundary`] (a vibrating sieve, eqs. (5.20)–(5.51)), each
//! assembled once from geometry, restitution and [`Vibration`] and then evaluated at a
//! [`FlowState`]. Every closed form has a brute-force counterpart in [`mod@reference`].
//!
//! ```
//! use boundary::bumpy::BumpyBoundary;
//! use boundary::vibration::{Vibration, VibrationStats};
//! use boundary::FlowState;
//! use geometry::BumpyWall;
//!
//! // A bumpy wall (θ = π/6) vibrating mostly normally with α = 1.5.
//! let vib = Vibration::from_statistics(VibrationStats::diagonal(1.5, 0.5, 2.0, 0.5))?;
//! let wall = BumpyWall::from_theta(std::f64::consts::FRAC_PI_6)?;
//! let b = BumpyBoundary::new(wall, 0.9, vib)?;
//! let rates = b.rates(&FlowState::at_rest(0.3, 1.0), 1.0)?;
//! assert!(rates.m[1] > 0.0 && rates.f > 0.0 && rates.d > 0.0);
//! println!("{}", b.describe());
//! # Ok::<(), boundary::BoundaryError>(())
//! ```

pub mod bumpy;
mod error;
pub mod flow;
pub mod model;
pub mod reference;
pub mod sieve;
pub mod vibration;

pub use error::BoundaryError;
pub use flow::FlowState;
pub use model::{ModelDescription, Term};
pub use vibration::Vibration;
