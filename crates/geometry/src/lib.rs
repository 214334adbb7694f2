//! Boundary geometry and its quadrature for kinetic-theory boundary conditions at
//! vibrating surfaces: bumpy walls of hemispheres (Chapter 3), sieve meshes of crossing
//! fibres (Chapter 5, Appendix 1), the cap functions I, J, K, H, X, Y and the quadrature
//! rules for the ξ- and φ-integrals.
//!
//! ```
//! use geometry::{BumpyWall, Cap};
//! use geometry::sieve::{Fibre, SieveMesh};
//! use geometry::quad::{Preset, Quadrature};
//!
//! // A wall of hemispheres (d = σ, spacing s = σ/2): θ = asin((1 + s/d)/(1 + σ/d)).
//! let wall = BumpyWall::from_spheres(1.0, 0.5, 1.0)?;
//! assert!((wall.theta() - (0.75f64).asin()).abs() < 1e-15);
//!
//! // Cap functions at R = 0 (isotropic vibration): I = 1 − cos θ, eq. (3.22).
//! let f = Cap::new(wall.theta())?.functions(0.0)?;
//! assert!((f.i - (1.0 - wall.theta().cos())).abs() < 1e-15);
//!
//! // A sieve the particle cannot pass (S_τ < σ < S_t): contacts limited to φ ≤ asin(S_τ/σ).
//! let species = SieveMesh::new(1.4, 0.8)?.species(1.0)?;
//! assert!(!species.can_pass());
//! assert!((species.phi_max() - (0.8f64).asin()).abs() < 1e-15);
//!
//! // ∫_0^{φ_max} (1 − r_t sin φ) dφ along the t-fibres, with a prepared quadrature rule.
//! let q = Quadrature::preset(Preset::Default);
//! let w = species.phi_integral(Fibre::T, &q, |_| 1.0)?;
//! assert!(w > 0.0);
//! # Ok::<(), geometry::GeometryError>(())
//! ```

pub mod bumpy;
mod error;
pub mod quad;
pub mod sieve;
pub mod special;

pub use bumpy::BumpyWall;
pub use error::GeometryError;
pub use special::{Cap, CapFunctions};
