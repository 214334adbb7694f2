//! Cost of the kinetic-theory hot path: one closure evaluation `JenkinsRichman::eval` and the
//! right-hand sides (4.9), (4.12) of the column ODEs, with one `powf` as a machine baseline
//! (the load on a shared machine scales all three). Replaces the `#[ignore]`d timing test
//! `kinetic/tests/kinetic/perf.rs`.

use criterion::{Criterion, criterion_group, criterion_main};
use kinetic::{JenkinsRichman, Restitution};
use std::hint::black_box;

fn kinetic(c: &mut Criterion) {
    let cl = JenkinsRichman::default();
    let e = Restitution::new(0.9).expect("valid restitution");
    c.bench_function("kinetic/baseline-powf", |b| {
        b.iter(|| black_box(0.37f64).powf(1.625))
    });
    c.bench_function("kinetic/eval", |b| {
        b.iter(|| {
            let co = cl.eval(black_box(0.37)).expect("valid nu");
            co.h().slope + co.g2_m().value
        })
    });
    c.bench_function("kinetic/eval+rhs-4.9-4.12", |b| {
        b.iter(|| {
            let co = cl.eval(black_box(0.37)).expect("valid nu");
            co.dh_dy(1.1, -0.2, 0.97, e, 0.24).expect("rhs") + co.dnu_dy(1.1, -0.2, 0.97).expect("rhs")
        })
    });
}

criterion_group!(benches, kinetic);
criterion_main!(benches);
