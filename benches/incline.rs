//! Cost of the Chapter 4 solves on the reference scenes of `incline::catalogue` (issue 3 targets: one steady solve with anisotropic vibration
//! at the `default` preset ≤ 1 ms; the Fig. 4.8 sweep ≤ 100 ms). Results and the work-precision
//! table: `docs/performance.md`.
//!
//! Run: `cargo bench --bench incline -- --warm-up-time 1 --measurement-time 5`.

use criterion::{Criterion, criterion_group, criterion_main};
use incline::{Model, Scene, catalogue};
use std::hint::black_box;

/// Fig. 4.8: α = 0, θ = π/6, e = e_w = 0.9, φ = 13.5°, w_top prescribed (hold-up m_t is an
/// output): 40 points w_top = 0.025 k, k = 1..40 (the three flows of Fig. 4.9 at m_t = 6.6 have
/// w_top = 0.112, 0.247, 0.536).
fn fig_4_8_scenes() -> Vec<Scene> {
    (1..=40)
        .map(|k| catalogue::fig4_8_free_surface(0.025 * f64::from(k)))
        .collect()
}

fn solves(c: &mut Criterion) {
    let mut g = c.benchmark_group("incline");
    g.sample_size(10);

    let aniso = Model::new(&catalogue::anisotropic_incline()).expect("valid scene");
    g.bench_function("solve/anisotropic-incline/default", |b| {
        b.iter(|| black_box(&aniso).solve().expect("steady flow"))
    });

    // The same flow from a guess 1 % off (a sweep or continuation step): no scan.
    let w_root = aniso.solve().expect("steady flow").solutions[0].scalars.w_top;
    g.bench_function("solve-near/anisotropic-incline/default", |b| {
        b.iter(|| {
            black_box(&aniso)
                .solve_near(black_box(1.01 * w_root))
                .expect("steady flow")
        })
    });

    // The units a solve repeats: one full shot at the root (profiles, quadratures), one
    // residual of the four-component core at the preset's and at the scan's tolerances.
    g.bench_function("shot/anisotropic-incline/default", |b| {
        b.iter(|| {
            black_box(&aniso)
                .residual_for_holdup(black_box(w_root), 6.6)
                .expect("shot")
                .1
                .residual
        })
    });
    g.bench_function("core-residual/anisotropic-incline/default", |b| {
        b.iter(|| {
            black_box(&aniso)
                .holdup_residual(black_box(w_root), 6.6)
                .expect("shot")
        })
    });
    let mut scan = catalogue::anisotropic_incline();
    // The scan shots' tolerance: the preset's (solve::shooting::ScanStage) unless overridden.
    let scan_rtol = scan
        .solver
        .scan
        .rtol
        .unwrap_or(solve::shooting::ScanStage::preset(scan.solver.preset.solve()).rtol);
    scan.solver.ode.rtol = Some(scan_rtol);
    let scan = Model::new(&scan).expect("valid scene");
    g.bench_function("core-residual/anisotropic-incline/scan-tolerance", |b| {
        b.iter(|| {
            black_box(&scan)
                .holdup_residual(black_box(w_root), 6.6)
                .expect("shot")
        })
    });

    let scenes = fig_4_8_scenes();
    g.bench_function("sweep/fig4.8/40-points/default", |b| {
        b.iter(|| {
            let mut bases = 0;
            for s in &scenes {
                // A point with no base below m_max is a valid outcome of the sweep.
                if let Ok(f) = Model::new(black_box(s)).expect("valid scene").solve() {
                    bases += f.solutions.len();
                }
            }
            bases
        })
    });

    let bed = Model::new(&catalogue::fig4_2_bed(catalogue::BED_M_T)).expect("valid scene");
    g.bench_function("solve/horizontal-bed-fig4.2/default", |b| {
        b.iter(|| black_box(&bed).solve().expect("steady flow"))
    });
    g.finish();
}

criterion_group!(benches, solves);
criterion_main!(benches);
