//! Brute-force references for the sieve geometry, built only on the geometric predicate
//! [`SpeciesMesh::accessible`] (never on the App. 1 formulas), for the tests (`cargo xtask
//! verify` uses `boundary::reference` instead): the cell integral of (A1.12) by located
//! boundaries and adaptive quadrature, and seeded Monte Carlo of (A1.12) and of the open area
//! of (5.19)–(5.20).

use super::{Fibre, SpeciesMesh};
use crate::GeometryError;
use crate::quad::{Estimate, GaussLegendre, adaptive, measure_where};
use std::f64::consts::{FRAC_PI_2, PI};

/// A Monte Carlo mean with its standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct McEstimate {
    /// Sample mean.
    pub mean: f64,
    /// Standard error of the mean, `sd/√n`.
    pub std_error: f64,
    /// Number of samples.
    pub samples: usize,
}

/// Largest sample count or scan resolution accepted (bounds the work).
pub const MAX_SAMPLES: usize = 1_000_000_000;

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, seeded, reproducible.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform on [0, 1) with 53 random bits.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

fn check_count(name: &'static str, n: usize) -> Result<(), GeometryError> {
    if n == 0 || n > MAX_SAMPLES {
        return Err(GeometryError::OutOfRange {
            name,
            value: n as f64,
            range: "1 ..= 1e9",
        });
    }
    Ok(())
}

/// Measure of the accessible positions `u ∈ [0, S_a)` along one fibre of `family` at angle
/// `phi`: the predicate is sampled at `cells + 1` equidistant points and every change of
/// state is located by 64 bisections. (A set narrower than one cell that starts and ends
/// inside a cell is missed; the accessible sets here are single intervals.)
pub fn accessible_length(
    species: &SpeciesMesh,
    family: Fibre,
    phi: f64,
    cells: usize,
) -> Result<f64, GeometryError> {
    check_count("cells", cells)?;
    Ok(length_unchecked(species, family, phi, cells))
}

fn length_unchecked(sp: &SpeciesMesh, family: Fibre, phi: f64, cells: usize) -> f64 {
    // The last sample is u = S_a, the next crossing (same state as u = 0 by periodicity).
    let s_a = sp.mesh().along_spacing(family);
    measure_where(|u| sp.accessible(family, u, phi), 0.0, s_a, cells, 64)
}

/// The (5.18) normalisation σ/(2 S_t S_τ) of the cell integral (A1.12).
fn normalisation(species: &SpeciesMesh) -> f64 {
    let mesh = species.mesh();
    species.sigma() / (2.0 * mesh.s_t()) / mesh.s_tau()
}

/// Number of fixed φ-panels the reference integration starts from (so that narrow
/// supports, |φ| < φ_max ≪ 1, are seen by the first nodes).
const PANELS: usize = 64;

/// `σ/(2 S_t S_τ) ∫_{−π/2}^{π/2} F(φ) L(φ) dφ`, `L` = [`accessible_length`] — the (5.18)
/// normalisation of the cell integral (A1.12) for one fibre family. The φ-range is cut into
/// 64 equal panels; each is integrated by adaptive G7/K15 to `rel_tol` relative to the
/// whole (estimated first by a 15-point Gauss–Legendre pass), so the jump at φ_max is
/// resolved by bisection. Supports narrower than π/64 may be missed (φ_max ≥ 0.05 is safe).
pub fn contact_measure_by_geometry<F: FnMut(f64) -> f64>(
    species: &SpeciesMesh,
    family: Fibre,
    mut f: F,
    rel_tol: f64,
    cells: usize,
) -> Result<Estimate, GeometryError> {
    check_count("cells", cells)?;
    let pre = normalisation(species);
    let mut g = |phi: f64| f(phi) * length_unchecked(species, family, phi, cells);
    let h = PI / PANELS as f64;
    let edge = |k: usize| -FRAC_PI_2 + h * k as f64;
    let gl = GaussLegendre::new(15)?;
    let crude: f64 = (0..PANELS)
        .map(|k| gl.integrate(edge(k), edge(k + 1), &mut g).abs())
        .sum();
    let abs_tol = (rel_tol * crude / PANELS as f64).max(f64::MIN_POSITIVE);
    let mut total = Estimate {
        value: 0.0,
        abs_error: 0.0,
        evaluations: PANELS * gl.order(),
    };
    for k in 0..PANELS {
        let e = adaptive(&mut g, edge(k), edge(k + 1), abs_tol, rel_tol, 4000)?;
        total.value += e.value;
        total.abs_error += e.abs_error;
        total.evaluations += e.evaluations;
    }
    total.value *= pre;
    total.abs_error *= pre;
    Ok(total)
}

/// Seeded Monte Carlo of the same quantity as [`contact_measure_by_geometry`]: contacts
/// `(u, φ)` uniform on `[0, S_a) × (−π/2, π/2)`, weighted by `F(φ)` times the indicator.
pub fn contact_measure_by_mc<F: FnMut(f64) -> f64>(
    species: &SpeciesMesh,
    family: Fibre,
    mut f: F,
    samples: usize,
    seed: u64,
) -> Result<McEstimate, GeometryError> {
    check_count("samples", samples)?;
    let s_a = species.mesh().along_spacing(family);
    let scale = normalisation(species) * s_a * PI;
    let mut rng = SplitMix64(seed);
    let (mut sum, mut sum2) = (0.0, 0.0);
    for _ in 0..samples {
        let u = rng.next_f64() * s_a;
        let phi = (rng.next_f64() - 0.5) * PI;
        let x = if species.accessible(family, u, phi) {
            scale * f(phi)
        } else {
            0.0
        };
        sum += x;
        sum2 += x * x;
    }
    Ok(mean_and_error(sum, sum2, samples))
}

/// Seeded Monte Carlo of the open-area fraction: a centre uniform in the cell passes when it
/// is at least σ/2 from every fibre line in the plane (the vertical projection of the sphere
/// misses the mesh), §5.4, (5.19).
pub fn open_area_fraction_by_mc(
    species: &SpeciesMesh,
    samples: usize,
    seed: u64,
) -> Result<McEstimate, GeometryError> {
    check_count("samples", samples)?;
    let mesh = species.mesh();
    let a = 0.5 * species.sigma();
    let mut rng = SplitMix64(seed);
    let mut hits = 0usize;
    for _ in 0..samples {
        let t = rng.next_f64() * mesh.s_t();
        let tau = rng.next_f64() * mesh.s_tau();
        // Nearest τ-fibre (t = i S_t) and nearest t-fibre (τ = j S_τ).
        let dt = t.min(mesh.s_t() - t);
        let dtau = tau.min(mesh.s_tau() - tau);
        if dt >= a && dtau >= a {
            hits += 1;
        }
    }
    let h = hits as f64;
    Ok(mean_and_error(h, h, samples))
}

fn mean_and_error(sum: f64, sum2: f64, n: usize) -> McEstimate {
    let nf = n as f64;
    let mean = sum / nf;
    let var = if n > 1 {
        ((sum2 - nf * mean * mean) / (nf - 1.0)).max(0.0)
    } else {
        0.0
    };
    McEstimate {
        mean,
        std_error: (var / nf).sqrt(),
        samples: n,
    }
}
