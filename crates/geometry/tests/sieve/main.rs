//! Verification of the sieve geometry (§5.3–§5.6, App. 1) against its definitions: the
//! geometric predicate, brute-force cell integrals, Monte Carlo, and quadrature of the
//! φ-integrals behind every closed form.

mod constants;
mod fuzz;
mod measure;
mod predicate;

use geometry::sieve::{SieveMesh, SpeciesMesh};

/// A named test mesh with σ = 1.
pub struct Case {
    /// Regime label.
    pub name: &'static str,
    /// S_t in units of σ.
    pub s_t: f64,
    /// S_τ in units of σ.
    pub s_tau: f64,
}

/// Every geometric regime, in both orientations, including σ equal to a spacing.
pub const CASES: &[Case] = &[
    Case {
        name: "pass, equal",
        s_t: 1.5,
        s_tau: 1.5,
    },
    Case {
        name: "pass, S_t > S_tau",
        s_t: 2.0,
        s_tau: 1.3,
    },
    Case {
        name: "pass, S_t < S_tau",
        s_t: 1.3,
        s_tau: 2.0,
    },
    Case {
        name: "S_tau < sigma < S_t",
        s_t: 1.4,
        s_tau: 0.8,
    },
    Case {
        name: "S_t < sigma < S_tau",
        s_t: 0.8,
        s_tau: 1.4,
    },
    Case {
        name: "sigma > both, S_t > S_tau",
        s_t: 0.9,
        s_tau: 0.6,
    },
    Case {
        name: "sigma > both, S_t < S_tau",
        s_t: 0.6,
        s_tau: 0.9,
    },
    Case {
        name: "sigma > both, equal",
        s_t: 0.7,
        s_tau: 0.7,
    },
    Case {
        name: "sigma = S_t < S_tau",
        s_t: 1.0,
        s_tau: 1.5,
    },
    Case {
        name: "sigma = S_tau < S_t",
        s_t: 1.5,
        s_tau: 1.0,
    },
    Case {
        name: "sigma = S_t = S_tau",
        s_t: 1.0,
        s_tau: 1.0,
    },
    Case {
        name: "sigma >> S",
        s_t: 0.2,
        s_tau: 0.15,
    },
];

/// The σ = 1 species on the case's mesh.
pub fn species(c: &Case) -> SpeciesMesh {
    SieveMesh::new(c.s_t, c.s_tau).unwrap().species(1.0).unwrap()
}

/// Reference ∫_a^b f by adaptive G7/K15 to 1e-14 relative (plus a 1e-300 absolute floor).
pub fn reference_integral<F: FnMut(f64) -> f64>(f: F, a: f64, b: f64) -> f64 {
    geometry::quad::adaptive(f, a, b, 1e-300, 1e-14, 2000)
        .unwrap()
        .value
}
