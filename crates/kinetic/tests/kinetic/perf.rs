//! Timing of the hot path (run by hand or by `cargo xtask verify`: `--ignored`).

use std::hint::black_box;
use std::time::Instant;

use kinetic::{JenkinsRichman, Restitution};

/// One `eval` plus the (4.9) and (4.12) right-hand sides; prints ns per call.
#[test]
#[ignore = "timing, run with --ignored --nocapture"]
fn eval_cost() {
    let cl = JenkinsRichman::default();
    let e = Restitution::new(0.9).unwrap();
    let n = 2_000_000;
    // Baseline: one powf per iteration (the load on a shared machine scales both).
    let start = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let t = black_box(1.0 - 0.9 * (i as f64) / (n as f64));
        acc += t.powf(1.625);
    }
    let per_pow = start.elapsed().as_secs_f64() / n as f64 * 1e9;
    let start = Instant::now();
    for i in 0..n {
        let nu = black_box(0.6 * (i as f64) / (n as f64));
        let c = cl.eval(nu).unwrap();
        acc += c.h().slope + c.g2_m().value;
    }
    let per_eval = start.elapsed().as_secs_f64() / n as f64 * 1e9;
    let start = Instant::now();
    for i in 0..n {
        let nu = black_box(0.6 * (i as f64) / (n as f64));
        let c = cl.eval(nu).unwrap();
        acc += c.dh_dy(1.1, -0.2, 0.97, e, 0.24).unwrap() + c.dnu_dy(1.1, -0.2, 0.97).unwrap();
    }
    let per_rhs = start.elapsed().as_secs_f64() / n as f64 * 1e9;
    eprintln!(
        "powf: {per_pow:.1} ns; eval: {per_eval:.1} ns; eval + (4.9) + (4.12): {per_rhs:.1} ns (checksum {acc:e})"
    );
    assert!(acc.is_finite());
}
