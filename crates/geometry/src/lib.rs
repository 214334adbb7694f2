//! Boundary geometry and its quadrature for kinetic-theory boundary conditions at
//! vibrating surfaces: bumpy walls of hemispheres (Chapter 3), sieve meshes of crossing
//! fibres (Chapter 5, Appendix 1), the cap functions I, J, K, H, X, Y and the quadrature
//! rules for the ξ- and φ-integrals.
//!
//! ```
//! use geometry::quad::{Quadrature, Preset};
//! let q = Quadrature::preset(Preset::Default);
//! let v = q.integrate(0.0, std::f64::consts::FRAC_PI_2, |x| x.cos()).unwrap();
//! assert!((v - 1.0).abs() < 1e-14);
//! ```

pub mod bumpy;
mod error;
pub mod quad;
pub mod sieve;
pub mod special;

pub use bumpy::BumpyWall;
pub use error::GeometryError;
pub use special::{Cap, CapFunctions};
