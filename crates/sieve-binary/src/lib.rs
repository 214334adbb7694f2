//! Segregation and vibratory sieving of binary mixtures (Chapter 7): two species of smooth
//! inelastic spheres on a horizontal vibrating mesh, thermalized from below, segregating by
//! size and inelasticity and, where the holes let one or both species pass, draining slowly.
//!
//! - [`scene`]: scenes (the species, the mesh spacing Δ_A or Δ_B (7.44), vibration, the
//!   hold-ups m_tA, m_tB, solver settings) with typed validation naming each key.
//! - [`model`]: the quasi-steady column of (7.2)–(7.21) on the closure of
//!   `kinetic::JenkinsMancini`, and the mesh's balances (7.28), (7.34) corrected on the
//!   verified rates of `boundary::sieve::binary`.
//! - [`quasi`]: the quasi-steady state at two hold-ups: two unknowns at the free surface
//!   matched to the energy balance at the mesh and to the hold-up of A; its profiles, flow
//!   rates (7.41) and degree of segregation (7.46).
//! - [`velocity`]: the mean velocities u_A, u_B of (7.25)–(7.26) from accurate derivatives
//!   with respect to both hold-ups.
//! - [`drain`]: sieving histories of (m_tA, m_tB) with error control (`solve::march`), the
//!   times t* of either species and the moment ṁ_B overtakes ṁ_A.

pub mod drain;
pub mod error;
pub mod model;
pub mod quasi;
pub mod scene;
pub mod velocity;

pub use drain::{DrainEnd, DrainHistory, HistoryPoint, HistoryStop, Overtaking};
pub use error::BinaryError;
pub use model::{BaseState, Model, Shot, SolverRecord, StopReason};
pub use quasi::QuasiSteady;
pub use scene::Scene;
pub use velocity::VelocityProfile;
