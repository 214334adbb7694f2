//! Every steady flow near the ends of the steady range, exactly once (issue 9, case 2): the
//! cases of the issue (the Fig 4.9 scene at φ = 13.425°, where a pair of flows hides inside one
//! scan interval; at φ = 15.6°, where the deep flow's residual is below the scan's error; the
//! flow reported twice at φ = 13.435°), and seeded random scenes within 0.5° of both ends of
//! their steady range against a much finer scan at full fidelity.

use incline::range::{RangeConfig, steady_range};
use incline::{InclineError, Model, Scene, SteadyFlows, catalogue};

fn at(phi_deg: f64, m_t: f64, e: f64) -> Scene {
    let mut s = catalogue::fig4_9_three_flows();
    s.flow.phi_deg = phi_deg;
    s.flow.m_t = Some(m_t);
    s.material.e = e;
    s.material.e_w = e;
    s
}

/// The reference: 800 scan points, every one evaluated, at the preset's own tolerance (no
/// scan fidelity: rtol 1e-9 = the default preset's), so its signs are the residual's own.
fn fine(scene: &Scene) -> Scene {
    let mut f = scene.clone();
    f.solver.scan.points = Some(800);
    f.solver.scan.stride = Some(1);
    f.solver.scan.rtol = Some(1e-9);
    f
}

fn w_tops(r: &Result<SteadyFlows, InclineError>) -> Vec<f64> {
    match r {
        Ok(f) => f.solutions.iter().map(|s| s.scalars.w_top).collect(),
        Err(e) if e.is_no_flow() => Vec::new(),
        Err(e) => panic!("not a no-flow outcome: {e}"),
    }
}

/// Two lists of flows agree: the same number, each w_top to 1e-6 relative (the default
/// preset's w_top is good to about 1e-8 here, docs/performance.md; a different flow differs
/// in the first digits).
fn same_flows(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| ((x - y) / y).abs() < 1e-6)
}

#[test]
fn the_pair_of_flows_at_13_425_deg_inside_one_scan_interval_is_found() {
    let flows = w_tops(&Model::new(&at(13.425, 6.6, 0.9)).unwrap().solve());
    // The values (a 400-point scan): w_top ≈ 0.375142 and 0.442051.
    assert!(same_flows_to(&flows, &[0.375142, 0.442051], 2e-6), "{flows:?}");
}

fn same_flows_to(a: &[f64], b: &[f64], rel: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| ((x - y) / y).abs() < rel)
}

#[test]
fn the_deep_flow_at_15_6_deg_is_found_whatever_the_scan_spacing() {
    let scene = at(15.6, 6.6, 0.9);
    for points in [72, 400] {
        let mut s = scene.clone();
        s.solver.scan.points = Some(points);
        s.solver.scan.stride = Some(if points == 72 { 8 } else { 1 });
        let r = Model::new(&s).unwrap().solve();
        let flows = w_tops(&r);
        // The deep flow: w_top ≈ 6.535, β ≈ 9246.
        assert!(
            same_flows_to(&flows, &[6.535269], 1e-6),
            "{points} points: {flows:?}"
        );
        let beta = r.unwrap().solutions[0].scalars.beta;
        assert!((beta / 9246.46 - 1.0).abs() < 1e-5, "{beta}");
    }
}

#[test]
fn the_flow_at_13_435_deg_is_reported_once() {
    // Three flows; the smallest (w_top ≈ 0.0048) was reported twice, equal to 9 digits.
    let flows = w_tops(&Model::new(&at(13.435, 6.6, 0.9)).unwrap().solve());
    assert_eq!(flows.len(), 3, "{flows:?}");
    let reference = w_tops(&Model::new(&fine(&at(13.435, 6.6, 0.9))).unwrap().solve());
    assert!(same_flows(&flows, &reference), "{flows:?} vs {reference:?}");
}

#[test]
fn seeded_scenes_near_both_ends_of_their_steady_range_agree_with_a_fine_scan() {
    // A fixed LCG: the scenes are the same on every run.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut checked = 0;
    let mut with_flows = 0;
    for _ in 0..4 {
        let m_t = (2f64.ln() + next() * (20f64 / 2.0).ln()).exp();
        let e = 0.85 + 0.1 * next();
        let model = Model::new(&at(13.5, m_t, e)).unwrap();
        let range = steady_range(&model, 13.5, &RangeConfig::default()).unwrap();
        for k in 0..4 {
            let end = if k % 2 == 0 {
                range.lo.phi_deg
            } else {
                range.hi.phi_deg
            };
            let phi = end + (next() - 0.5);
            let scene = at(phi, m_t, e);
            let default = w_tops(&Model::new(&scene).unwrap().solve());
            let reference = w_tops(&Model::new(&fine(&scene)).unwrap().solve());
            assert!(
                same_flows(&default, &reference),
                "m_t = {m_t}, e = {e}, phi = {phi}: default {default:?}, fine scan {reference:?}"
            );
            checked += 1;
            with_flows += usize::from(!reference.is_empty());
        }
    }
    // The sample has scenes on both sides of the ends.
    assert_eq!(checked, 16);
    assert!((4..16).contains(&with_flows), "{with_flows} of 16 with flows");
}
