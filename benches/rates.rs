//! Per-evaluation cost of the transfer rates (issue targets: anisotropic bumpy wall with the
//! default ξ-rule ≤ 2 µs, isotropic closed form ≤ 0.2 µs, one sieve evaluation ≤ 2 µs), of
//! Chapter 6's monosized sieve adapter, of the sieve geometry's reduced φ-integral, of the bumpy wall's
//! fixed ξ-rules and of the cap functions in each regime of their automatic method.
//! (These replace the `#[ignore]`d timing tests of `boundary` and `geometry`.)

use boundary::FlowState;
use boundary::bumpy::BumpyBoundary;
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::vibration::{Vibration, VibrationStats};
use criterion::{Criterion, criterion_group, criterion_main};
use geometry::quad::Rule;
use geometry::sieve::SieveMesh;
use geometry::{BumpyWall, Cap};
use std::hint::black_box;

fn anisotropic() -> Vibration {
    Vibration::from_statistics(VibrationStats {
        alpha: 1.5,
        vt2: 1.8,
        vn2: 0.8,
        vtau2: 0.4,
        b12: 0.2,
        b13: 0.0,
        b23: 0.0,
    })
    .expect("valid vibration")
}

fn sheared_flow() -> FlowState {
    FlowState {
        nu: 0.3,
        temperature: 0.9,
        slip: [0.05, 0.0, 0.0],
        grad_u: Some([[0.0, 0.1, 0.0], [0.0; 3], [0.0; 3]]),
    }
}

fn bumpy(c: &mut Criterion) {
    let wall = BumpyWall::from_theta(std::f64::consts::FRAC_PI_6).expect("valid wall");
    let flow = sheared_flow();
    let aniso = BumpyBoundary::new(wall.clone(), 0.9, anisotropic()).expect("valid boundary");
    c.bench_function("bumpy/anisotropic/default", |b| {
        b.iter(|| aniso.rates(black_box(&flow), black_box(1.0)).expect("rates"))
    });
    // The fixed ξ-rules behind the presets (docs/parts/bumpy.md), on the same case.
    for (name, rule) in [
        ("bumpy/anisotropic/periodic-5", Rule::Periodic { nodes: 5 }),
        ("bumpy/anisotropic/periodic-6", Rule::Periodic { nodes: 6 }),
        ("bumpy/anisotropic/periodic-8", Rule::Periodic { nodes: 8 }),
        (
            "bumpy/anisotropic/gauss-legendre-6",
            Rule::GaussLegendre { order: 6 },
        ),
        (
            "bumpy/anisotropic/gauss-legendre-10",
            Rule::GaussLegendre { order: 10 },
        ),
    ] {
        let bc = BumpyBoundary::with_rule(wall.clone(), 0.9, anisotropic(), rule).expect("valid boundary");
        c.bench_function(name, |b| {
            b.iter(|| bc.rates(black_box(&flow), black_box(1.0)).expect("rates"))
        });
    }
    let iso =
        BumpyBoundary::new(wall, 0.9, Vibration::isotropic(1.5).expect("valid")).expect("valid boundary");
    c.bench_function("bumpy/isotropic/closed-form", |b| {
        b.iter(|| iso.rates(black_box(&flow), black_box(1.0)).expect("rates"))
    });
    let cap = Cap::new(std::f64::consts::FRAC_PI_6).expect("valid cap");
    c.bench_function("geometry/cap-functions", |b| {
        b.iter(|| cap.functions(black_box(0.37)).expect("valid"))
    });
}

/// `Cap::functions` by the method its automatic choice takes (θ = 0.9): Gauss–Legendre in x at
/// small and at large R > 0, Gauss–Legendre in the angle and the closed forms as R → −1 (the
/// R-ranges of the former `#[ignore]`d timing loop). The bench asserts the method.
fn cap_functions(c: &mut Criterion) {
    use geometry::special::Method;
    let cap = Cap::new(0.9).expect("valid cap");
    for (name, r, method) in [
        (
            "geometry/cap-functions/legendre-x/R=0.15",
            0.15,
            Method::LegendreX,
        ),
        ("geometry/cap-functions/legendre-x/R=25", 25.0, Method::LegendreX),
        (
            "geometry/cap-functions/legendre-angle/R=-0.8",
            -0.8,
            Method::LegendreAngle,
        ),
        ("geometry/cap-functions/closed/R=-0.95", -0.95, Method::Closed),
    ] {
        assert_eq!(cap.auto_method(r), method, "{name}");
        c.bench_function(name, |b| b.iter(|| cap.functions(black_box(r)).expect("valid")));
    }
}

fn sieve(c: &mut Criterion) {
    let flow = FlowState {
        nu: 0.3,
        temperature: 0.9,
        slip: [0.0, 0.02, 0.0],
        grad_u: Some([[0.0; 3], [0.0, 0.05, 0.0], [0.0; 3]]),
    };
    let pass = SieveMesh::new(1.4, 1.2).expect("valid mesh");
    let species = [SieveSpecies::new(1.0, 0.9).expect("valid species")];
    let aniso = SieveBoundary::new(pass, &species, anisotropic(), DEFAULT_RULE).expect("valid sieve");
    assert!(aniso.species()[0].can_pass());
    c.bench_function("sieve/anisotropic/can-pass", |b| {
        b.iter(|| {
            aniso
                .evaluate(0, black_box(&flow), black_box(1.0))
                .expect("rates")
        })
    });
    let blocked = SieveMesh::new(1.4, 0.8).expect("valid mesh");
    let aniso_b = SieveBoundary::new(blocked, &species, anisotropic(), DEFAULT_RULE).expect("valid sieve");
    assert!(!aniso_b.species()[0].can_pass());
    c.bench_function("sieve/anisotropic/cannot-pass", |b| {
        b.iter(|| {
            aniso_b
                .evaluate(0, black_box(&flow), black_box(1.0))
                .expect("rates")
        })
    });
    let iso = SieveBoundary::new(
        pass,
        &species,
        Vibration::isotropic(1.5).expect("valid"),
        DEFAULT_RULE,
    )
    .expect("valid sieve");
    c.bench_function("sieve/isotropic/closed-form", |b| {
        b.iter(|| iso.evaluate(0, black_box(&flow), black_box(1.0)).expect("rates"))
    });
    let iso_b = SieveBoundary::new(
        blocked,
        &species,
        Vibration::isotropic(1.5).expect("valid"),
        DEFAULT_RULE,
    )
    .expect("valid sieve");
    c.bench_function("sieve/isotropic/cannot-pass", |b| {
        b.iter(|| {
            iso_b
                .evaluate(0, black_box(&flow), black_box(1.0))
                .expect("rates")
        })
    });
}

/// Chapter 6's monosized adapter (one species, σ = 1, on a `SieveBoundary`): the cost the
/// Chapter 6 solver pays per boundary evaluation.
fn monosized(c: &mut Criterion) {
    use boundary::sieve::monosized::Monosized;
    let (r_t, r_tau) = (1.0 / 1.4, 1.0 / 1.2);
    let aniso = Monosized::new(r_t, r_tau, 0.9, anisotropic(), DEFAULT_RULE).expect("valid assembly");
    c.bench_function("monosized/anisotropic", |b| {
        b.iter(|| {
            aniso
                .rates(
                    black_box(0.3),
                    black_box(0.9),
                    black_box(0.02),
                    black_box(0.05),
                    1.0,
                )
                .expect("rates")
        })
    });
    let iso = Vibration::isotropic(1.5).expect("valid");
    let iso = Monosized::new(r_t, r_tau, 0.9, iso, DEFAULT_RULE).expect("valid assembly");
    c.bench_function("monosized/isotropic", |b| {
        b.iter(|| {
            iso.rates(
                black_box(0.3),
                black_box(0.9),
                black_box(0.02),
                black_box(0.05),
                1.0,
            )
            .expect("rates")
        })
    });
}

/// The reduced φ-integral of the sieve geometry with the default rule (GL16): through the
/// generic closure, and through a prepared [`geometry::sieve::PhiRule`] (cos/sin precomputed).
fn phi_integral(c: &mut Criterion) {
    use geometry::quad::{GaussLegendre, Quadrature};
    use geometry::sieve::Fibre;
    let sp = SieveMesh::new(1.2, 0.9)
        .expect("valid mesh")
        .species(1.0)
        .expect("valid species");
    let q = Quadrature::default();
    c.bench_function("geometry/phi-integral/closure", |b| {
        b.iter(|| {
            let r = black_box(0.5);
            sp.phi_integral(Fibre::T, &q, |p| (1.0 + r * p.cos().powi(2)).powf(1.5))
                .expect("integral")
        })
    });
    let rule = sp.phi_rule(Fibre::T, &GaussLegendre::new(16).expect("valid order"));
    c.bench_function("geometry/phi-integral/prepared", |b| {
        b.iter(|| {
            let r = black_box(0.5);
            rule.integrate(|nd| {
                let x = 1.0 + r * nd.cos * nd.cos;
                x * x.sqrt()
            })
        })
    });
}

criterion_group!(benches, bumpy, cap_functions, sieve, monosized, phi_integral);
criterion_main!(benches);
