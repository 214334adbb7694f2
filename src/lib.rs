//! granbc: kinetic-theory boundary conditions for granular flows at vibrating surfaces.
//!
//! This root package re-exports the layers — [`kinetic`] (constitutive closures),
//! [`geometry`] (boundary geometry and quadrature), [`boundary`] (vibration statistics and
//! transfer rates) — and owns the figure registry that `cargo xtask figures` regenerates and the
//! one SVG renderer ([`plot`]) that the figures and the command line draw with.
//!
//! ```
//! use granbc::boundary::vibration::Vibration;
//! let v = Vibration::isotropic(1.0).unwrap();
//! assert!(v.is_isotropic());
//! ```

pub use boundary;
pub use geometry;
pub use kinetic;

pub mod figures;
pub mod plot;
