//! Per-evaluation cost of the transfer rates (issue targets: anisotropic bumpy wall with the
//! default ξ-rule ≤ 2 µs, isotropic closed form ≤ 0.2 µs, one sieve evaluation ≤ 2 µs).

use boundary::FlowState;
use boundary::bumpy::BumpyBoundary;
use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::vibration::{Vibration, VibrationStats};
use criterion::{Criterion, criterion_group, criterion_main};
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
    c.bench_function("sieve/anisotropic/can-pass", |b| {
        b.iter(|| {
            aniso
                .evaluate(0, black_box(&flow), black_box(1.0))
                .expect("rates")
        })
    });
    let blocked = SieveMesh::new(1.4, 0.8).expect("valid mesh");
    let aniso_b = SieveBoundary::new(blocked, &species, anisotropic(), DEFAULT_RULE).expect("valid sieve");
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
}

criterion_group!(benches, bumpy, sieve);
criterion_main!(benches);
