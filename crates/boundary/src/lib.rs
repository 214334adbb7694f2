//! Vibration statistics and boundary-condition assembly: the rates at which momentum and
//! energy (and, at a sieve, mass) are transferred between a granular flow and a vibrating
//! boundary (Chapters 3 and 5).
//!
//! The main entry points are [`bumpy::BumpyBoundary`] (an impenetrable bumpy wall, eqs. (3.23),
//! (3.30), (3.31)) and [`sieve::SieveBoundary`] (a vibrating sieve, eqs. (5.20)–(5.51)), each
//! assembled once from geometry, restitution and [`Vibration`] and then evaluated at a
//! [`FlowState`]. The serde form of a vibration in a scene file is [`spec::VibrationSpec`].
//! Chapter 6's dimensionless monosized sieve forms,
//! [`sieve::monosized::Monosized`], are an adapter over [`sieve::SieveBoundary`]. Every closed
//! form has a brute-force counterpart in [`mod@reference`].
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
//!
//! A sieve the same way: one species (σ = 1, e = 0.8) on a mesh it passes through
//! (S_t = 1.7, S_τ = 1.25), the same vibration, a flow moving towards the sieve.
//!
//! ```
//! use boundary::sieve::{SieveBoundary, SieveSpecies, DEFAULT_RULE};
//! use boundary::vibration::{Vibration, VibrationStats};
//! use boundary::FlowState;
//! use geometry::sieve::SieveMesh;
//!
//! let vib = Vibration::from_statistics(VibrationStats::diagonal(1.5, 0.5, 2.0, 0.5))?;
//! let mesh = SieveMesh::new(1.7, 1.25)?;
//! let sieve = SieveBoundary::new(mesh, &[SieveSpecies::new(1.0, 0.8)?], vib, DEFAULT_RULE)?;
//! assert!(sieve.species()[0].can_pass()); // σ < S_t and σ < S_τ
//! let flow = FlowState { slip: [0.0, 0.05, 0.0], ..FlowState::at_rest(0.3, 1.0) };
//! let rates = sieve.evaluate(0, &flow, 1.0)?; // species 0, shielding factor λ = 1
//! assert!(rates.mass_flux > 0.0 && rates.momentum_collisional[1] > 0.0 && rates.dissipation > 0.0);
//! println!("{}", sieve.describe(false));
//! # Ok::<(), boundary::BoundaryError>(())
//! ```

pub mod bumpy;
mod error;
pub mod flow;
pub mod model;
pub mod reference;
pub mod sieve;
pub mod spec;
pub mod vibration;

pub use error::BoundaryError;
pub use flow::FlowState;
pub use model::{ModelDescription, Term};
pub use vibration::Vibration;
