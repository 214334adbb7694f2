//! Cost of the Chapter 7 solves (issue 11 targets: one binary quasi-steady solve ≤ 5 ms cold
//! and ≤ 1 ms warm-started (`solve-near`, from the state at a hold-up 1 % away); a whole
//! sieving history ≤ 0.5 s). Results: `docs/performance.md`.
//!
//! Run: `cargo bench --bench binary -- --warm-up-time 1 --measurement-time 5`.

use criterion::{Criterion, criterion_group, criterion_main};
use sieve_binary::{DrainEnd, Model, Scene};
use solve::Preset;
use solve::march::MarchConfig;
use std::hint::black_box;

/// A scene of §7.4–7.5: e_AA = e_BB = 0.95, isotropic vibration α = 1.
fn scene(r: f64, delta_a: f64, m: (f64, f64)) -> Scene {
    serde_json::from_value(serde_json::json!({
        "material": { "r": r, "e_aa": 0.95, "e_bb": 0.95 },
        "mesh": { "delta_a": delta_a },
        "vibration": { "statistical": { "alpha": 1.0 } },
        "flow": { "m_ta": m.0, "m_tb": m.1 },
    }))
    .expect("valid scene")
}

fn solves(c: &mut Criterion) {
    let mut g = c.benchmark_group("binary");
    g.sample_size(10);
    // Fig 7.2's segregating bed (r = 1.15, impenetrable) and Fig 7.8's sieve (r = 1.222, A
    // passes), each at its initial hold-ups.
    for (name, sc) in [
        ("fig7.2-r1.15", scene(1.15, 0.72, (1.5, 1.5))),
        ("fig7.8-d1.1", scene(1.222, 1.1, (3.0, 3.0))),
    ] {
        let model = Model::new(&sc).expect("valid scene");
        g.bench_function(format!("solve/{name}/default"), |b| {
            b.iter(|| black_box(&model).solve().expect("state"))
        });
        let state = model.solve().expect("state");
        let f = sc.flow;
        let next = model.with_holdups(0.99 * f.m_ta, f.m_tb).expect("valid");
        g.bench_function(format!("solve-near/{name}/default"), |b| {
            b.iter(|| black_box(&next).solve_near(&state).expect("state"))
        });
    }
    let model = Model::new(&scene(1.222, 1.1, (3.0, 3.0))).expect("valid scene");
    let march = MarchConfig::preset(Preset::Default);
    g.bench_function("history/fig7.9-3-to-0.1/default", |b| {
        b.iter(|| {
            black_box(&model)
                .drain(DrainEnd::HoldupA(0.1), &[], &[], &march)
                .expect("history")
        })
    });
    g.finish();
}

criterion_group!(benches, solves);
criterion_main!(benches);
