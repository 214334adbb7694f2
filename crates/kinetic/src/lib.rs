//! Kinetic theory for dry granular flows of identical, nearly elastic, smooth spheres: the
//! Jenkins–Richman (1985, ref. 1) closure of Chapter 2 with the Lun–Savage radial distribution
//! (eq. (2.9)), the coefficient A of the corrected Maxwellian (eq. (3.12)), the function h of
//! eq. (4.11), the dimensionless constitutive relations of Chapters 4 and 6 and the
//! right-hand sides of the steady layer equations (4.9), (4.12), (6.29), (6.30); and the
//! binary-mixture closure of Chapter 7 ([`JenkinsMancini`], eqs. (7.2)–(7.21), module docs
//! of its coefficients [`BinaryCoefficients`]).
//!
//! **Architecture invariant:** every function is closed-form and total on its validated
//! domain; no iteration, no quadrature, no I/O, no allocation.
//!
//! ```
//! use kinetic::{JenkinsRichman, KineticError, Restitution};
//!
//! let closure = JenkinsRichman::default(); // ν_m = 0.65
//! let c = closure.eval(0.3)?;              // one power of t: G, G', G'', h, h' and the products
//! let e = Restitution::new(0.9)?;
//!
//! // Eq. (4.4): P = 4νG𝔽w², and 4G𝔽 = 4G + 1 as in eq. (6.26).
//! let (g, f) = (c.g().value, c.f()?.value);
//! let w = 1.2;
//! let p = c.pressure(w)?;
//! assert!((p - 4.0 * 0.3 * g * f * w * w).abs() <= 8.0 * f64::EPSILON * p);
//!
//! // Eq. (4.9) (sign of χ² corrected) for a bed heated from below (φ = 0, S = 0).
//! let dh = c.dh_dy(w, -0.2, 1.0, e, 0.0)?;
//! assert!(dh.is_finite());
//!
//! // ν = 0 is in the domain: 𝔽 = 1 + 1/(4G) diverges there, the products stay finite.
//! let dilute = closure.eval(0.0)?;
//! assert!(matches!(dilute.f(), Err(KineticError::Divergent { .. })));
//! assert_eq!(dilute.g_f().value, 0.25);
//! assert_eq!(dilute.h().value, 0.5);
//!
//! // Out-of-range input is a typed error naming the parameter.
//! assert!(matches!(closure.eval(0.65), Err(KineticError::OutOfRange { name: "nu", .. })));
//! # Ok::<(), KineticError>(())
//! ```
//!
//! # Conventions
//! Chapter 4 scales velocities by a = √(σg), so w² = T/(σg); Chapter 6 writes 𝒯 = T/(gσ) = w².
//! Derivatives are with respect to the dimensionless height Y = x₂/σ (primes) or the solid
//! fraction ν ([`ValueAndSlope::slope`]).
//!
//! # Departures from the printed text
//! * Eq. (4.9): the χ² term enters with `+`, not `−`; eq. (6.29): `+ 3(1−e)/𝓜₀`.
//!   Both follow from (4.2)–(4.7) / (6.24)–(6.27) and are checked numerically in the tests.
//! * Eq. (3.12): A = π[1 + 5/(8G)]/(12√2) (the √2 in the denominator).
//! * Eq. (7.6): g_ik = +1/(1 − ν) + …, not −1/(1 − ν) (g → 1 as ν → 0; Carnahan–Starling for
//!   one species). Eq. (7.20): the K_BB term is K_BB/r^{1/2}, not K_BB/r^{5/2} (a column of B
//!   alone must conduct as the same particles labelled A; tested).
//!
//! Evidence and numbers: `docs/parts/kinetic.md`.
//!
//! # References
//! 1. J. T. Jenkins, M. W. Richman, Grad's 13-moment system for a dense gas of inelastic
//!    spheres, Arch. Ration. Mech. Anal. 87 (1985).
//! 2. C. K. K. Lun, S. B. Savage, The effects of an impact velocity dependent coefficient of
//!    restitution on stresses developed by sheared granular materials, Acta Mech. 63 (1986).
//! 3. N. F. Carnahan, K. E. Starling, Equation of state for nonattracting rigid spheres,
//!    J. Chem. Phys. 51 (1969).
//! 4. J. T. Jenkins, F. Mancini, Balance laws and constitutive relations for plane flows of a
//!    dense, binary mixture of smooth, nearly elastic, circular disks, J. Appl. Mech. 54
//!    (1987), the simple theory Chapter 7 uses in its three-dimensional form.

mod binary;
mod closure;
mod error;
mod relations;
mod restitution;

pub use binary::{BinaryCoefficients, JenkinsMancini, SIZE_RATIO_LIMIT};
pub use closure::{Coefficients, DEFAULT_NU_M, JenkinsRichman, ValueAndSlope};
pub use error::KineticError;
pub use relations::{ColumnSlopes, CoreSlopes};
pub use restitution::Restitution;
