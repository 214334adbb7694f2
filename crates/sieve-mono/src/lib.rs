//! Vibratory sieving of monosized assemblies (Chapter 6): a bed of identical smooth inelastic
//! spheres on a horizontal vibrating sieve whose holes are slightly larger than the particles,
//! thermalized from below, draining slowly through the mesh.
//!
//! - [`scene`]: scenes (material, mesh spacings Δ_t, Δ_τ (6.60), vibration, hold-up, solver
//!   settings) with typed validation naming each key.
//! - [`model`]: the quasi-steady column (6.28)–(6.30) and the sieve's balances (6.32), (6.33)
//!   corrected (`docs/errata.md`), on the verified rates of `boundary::sieve::monosized`.
//! - [`quasi`]: every quasi-steady state at a hold-up (§6.3), its flow rate ṁ₁ (6.34) and
//!   profiles, checked by hydrostatics and the global energy balance.
//! - [`drain`]: draining histories m_t(t), ṁ(t) with error control (`solve::march`) and the
//!   times t* to reach given hold-ups.
//! - [`velocity`]: the mean velocity u₁(Y) of (6.36)–(6.37) corrected, from an accurate
//!   ∂P₀/∂m_t.
//! - [`optimum`]: the vibration intensity α_opt and the degree of normal vibration V_n² that
//!   maximize ṁ₁ (`solve::minimize`).
//!
//! ```
//! use sieve_mono::{Model, Scene};
//!
//! // Fig 6.4's sieve: Delta = 1.1, alpha = 1, isotropic vibration, e = e_w = 0.9, m_t = 4.
//! let scene: Scene = toml::from_str(r#"
//!     [material]
//!     e = 0.9
//!     e_w = 0.9
//!     [mesh]
//!     delta = 1.1
//!     [vibration.statistical]
//!     alpha = 1.0
//!     [flow]
//!     m_t = 4.0
//! "#).unwrap();
//! let states = Model::new(&scene)?.solve()?;
//! let s = &states.states[0];
//! assert!(s.m_dot > 0.0 && s.hydrostatic_residual < 1e-5);
//! # Ok::<(), sieve_mono::SieveError>(())
//! ```

pub mod drain;
pub mod error;
pub mod first;
pub mod flux;
pub mod model;
pub mod optimum;
pub mod quasi;
pub mod scene;
pub mod velocity;

pub use drain::{DrainHistory, HistoryPoint, HistoryStop, PointCorrection};
pub use error::SieveError;
pub use first::{Corrected, CorrectedVelocity};
pub use flux::{Effusion, FluxLaw};
pub use model::{BaseState, ConditionsAt, Model, Shot, SolverRecord, StopReason};
pub use optimum::Optimum;
pub use quasi::{Profiles, QuasiSteady, QuasiSteadyStates, RootRecord};
pub use scene::Scene;
pub use velocity::{Derivatives, Sensitivity, VelocityProfile};
