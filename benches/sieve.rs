//! Cost of the Chapter 6 solves (issue 10 targets: one quasi-steady solve ≤ 1 ms cold and
//! ≤ 0.2 ms warm-started (`solve-continued`, from the last state); a history from m_t = 20 to 2 ≤ 50 ms; α_opt at one hold-up ≤ 10 ms),
//! side by side with the Chapter 4 ones (`benches/incline.rs`). Results: `docs/performance.md`.
//!
//! Run: `cargo bench --bench sieve -- --warm-up-time 1 --measurement-time 5`.

use criterion::{Criterion, criterion_group, criterion_main};
use sieve_mono::{Model, Scene};
use solve::Preset;
use solve::march::MarchConfig;
use solve::minimize::MinimizeConfig;
use std::hint::black_box;

/// Fig 6.4's sieve: Δ = 1.1, α = 1, isotropic vibration, e = e_w = 0.9.
fn scene(m_t: f64) -> Scene {
    serde_json::from_value(serde_json::json!({
        "material": { "e": 0.9, "e_w": 0.9 },
        "mesh": { "delta": 1.1 },
        "vibration": { "statistical": { "alpha": 1.0 } },
        "flow": { "m_t": m_t },
    }))
    .expect("valid scene")
}

fn solves(c: &mut Criterion) {
    let mut g = c.benchmark_group("sieve");
    g.sample_size(10);
    for m_t in [4.0, 20.0] {
        let model = Model::new(&scene(m_t)).expect("valid scene");
        g.bench_function(format!("solve/fig6.4-m{m_t}/default"), |b| {
            b.iter(|| black_box(&model).solve().expect("state"))
        });
        // The next hold-up of a history (1 % lower), from the last w_top (a bracket search)
        // and from the last state (its tangent: how a history continues).
        let state = model.unique_state().expect("state");
        let w = state.w_top;
        let next = model.with_holdup(0.99 * m_t).expect("valid");
        g.bench_function(format!("solve-near/fig6.4-m{m_t}/default"), |b| {
            b.iter(|| black_box(&next).solve_near(w).expect("state"))
        });
        g.bench_function(format!("solve-continued/fig6.4-m{m_t}/default"), |b| {
            b.iter(|| black_box(&next).solve_continued(&state).expect("state"))
        });
        // The same warm solves as a history makes them: ten steps of 1 % in m_t, each from the
        // last w_top, inside one pool entry (a history runs in one; a solve called alone
        // wakes the pool's second core for itself). Time per solve = time / 10.
        let steps: Vec<Model> = (1..=10)
            .map(|k| model.with_holdup(m_t * 0.99f64.powi(k)).expect("valid"))
            .collect();
        g.bench_function(format!("solve-near-x10-in-pool/fig6.4-m{m_t}/default"), |b| {
            b.iter(|| {
                solve::pool::in_pool(|| {
                    let mut w = w;
                    for m in &steps {
                        w = black_box(m).solve_near(w).expect("state").w_top;
                    }
                    w
                })
            })
        });
        g.bench_function(
            format!("solve-continued-x10-in-pool/fig6.4-m{m_t}/default"),
            |b| {
                b.iter(|| {
                    solve::pool::in_pool(|| {
                        let mut s = state.clone();
                        for m in &steps {
                            s = black_box(m).solve_continued(&s).expect("state");
                        }
                        s.w_top
                    })
                })
            },
        );
    }
    let model = Model::new(&scene(20.0)).expect("valid scene");
    let march = MarchConfig::preset(Preset::Default);
    g.bench_function("history/fig6.5-20-to-2/default", |b| {
        b.iter(|| black_box(&model).drain(2.0, &[], &march).expect("history"))
    });
    for p in [Preset::Fast, Preset::Default] {
        let cfg = MinimizeConfig::preset(p);
        g.bench_function(format!("alpha-opt/fig6.11-m20/{p:?}"), |b| {
            b.iter(|| {
                black_box(&model)
                    .optimum_alpha((0.05, 10.0), &cfg)
                    .expect("optimum")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, solves);
criterion_main!(benches);
