//! Flows through a vibrating sieve (§7.5): flow rates, sieving histories, t*, and the text's
//! statements (Figs 7.8, 7.23, 7.33).

use crate::common::{scene, solve};
use sieve_binary::{BinaryError, DrainEnd, HistoryStop, Model};
use solve::Preset;
use solve::march::MarchConfig;

/// The §7.5 sieve: r = 1.222, Δ_A = 1.1 (Δ_B = 0.9: only A passes), e = 0.95, α = 1.
fn fig7_8(m_ta: f64, m_tb: f64) -> sieve_binary::Scene {
    scene(1.222, 0.95, 1.1, (m_ta, m_tb), 1.0, None)
}

#[test]
fn only_the_smaller_species_passes_and_its_rate_rises_with_the_spacing() {
    let mut last = 0.0;
    for delta in [1.05, 1.1, 1.15] {
        let (model, q) = solve(&scene(1.222, 0.95, delta, (3.0, 3.0), 1.0, None));
        assert!(model.sieve().can_pass(0).unwrap() && !model.sieve().can_pass(1).unwrap());
        assert_eq!(q.m_dot[1], 0.0);
        assert!(q.m_dot[0] > last, "Delta_A = {delta}: m_dot_A = {}", q.m_dot[0]);
        last = q.m_dot[0];
    }
}

#[test]
fn fig_7_23_more_large_particles_speed_the_small_ones_through() {
    // At a given m_tA, ṁ_A rises with m_tB (the overburden on the layer of A at the mesh).
    for m_ta in [3.0, 0.5] {
        let rates: Vec<f64> = [2.0, 3.0, 4.0]
            .iter()
            .map(|&m_tb| solve(&fig7_8(m_ta, m_tb)).1.m_dot[0])
            .collect();
        assert!(rates.windows(2).all(|w| w[1] > w[0]), "m_tA = {m_ta}: {rates:?}");
    }
}

#[test]
fn a_history_conserves_mass_and_agrees_with_the_quadrature_of_dm_over_m_dot() {
    // Fig 7.8's sieve from m_tA = 3 to 1 (m_tB = 3 stays): the march's t* against an
    // independent Gauss–Legendre quadrature of t* = ∫ dm/ṁ_A(m) with solves at its nodes.
    let model = Model::new(&fig7_8(3.0, 3.0)).unwrap();
    let cfg = MarchConfig::preset(Preset::Default);
    let h = model.drain(DrainEnd::HoldupA(1.0), &[2.0], &[], &cfg).unwrap();
    assert_eq!(h.stop, HistoryStop::Reached);
    let last = h.points.last().unwrap();
    assert!(
        (last.m_t[0] - 1.0).abs() < 1e-12 && last.m_t[1] == 3.0,
        "{:?}",
        last.m_t
    );
    assert!(
        h.points.windows(2).all(|w| w[1].m_dot[0] < w[0].m_dot[0]),
        "m_dot_A falls as m_tA falls"
    );
    // 8-point Gauss–Legendre on [m*, 3] for m* = 2 and 1.
    let (x, w) = (
        [
            0.183_434_642_495_650,
            0.525_532_409_916_329,
            0.796_666_477_413_627,
            0.960_289_856_497_536,
        ],
        [
            0.362_683_783_378_362,
            0.313_706_645_877_887,
            0.222_381_034_453_374,
            0.101_228_536_290_376,
        ],
    );
    let t_star = |m_star: f64| -> f64 {
        let (c, hw) = (0.5 * (3.0 + m_star), 0.5 * (3.0 - m_star));
        let mut sum = 0.0;
        for (xi, wi) in x.iter().zip(w) {
            for sgn in [-1.0, 1.0] {
                let m = c + sgn * xi * hw;
                let q = model.with_holdups(m, 3.0).unwrap().solve().unwrap();
                sum += wi / q.m_dot[0];
            }
        }
        sum * hw
    };
    let march_t2 = h.t_star_a[0].1.unwrap();
    let end_t = last.t;
    for (m_star, t_march) in [(2.0, march_t2), (1.0, end_t)] {
        let t_quad = t_star(m_star);
        // The march controls m(t) to rtol 1e-6: a t* good to ~1e-5 (the quadrature's own
        // error at 8 nodes on a smooth 1/ṁ is far below).
        assert!(
            (t_march / t_quad - 1.0).abs() < 2e-5,
            "m* = {m_star}: march {t_march}, quadrature {t_quad}"
        );
    }
}

#[test]
fn fig_7_33_b_overtakes_a_after_two_thirds_of_a_and_a_third_of_b_have_passed() {
    // r = 1.02, Δ_A = 1.07: both pass.
    let model = Model::new(&scene(1.02, 0.95, 1.07, (3.0, 3.0), 1.0, None)).unwrap();
    let cfg = MarchConfig::preset(Preset::Default);
    let h = model.drain(DrainEnd::HoldupA(0.3), &[], &[], &cfg).unwrap();
    let p0 = &h.points[0];
    assert!(
        p0.m_dot[0] > 3.0 * p0.m_dot[1],
        "A passes much faster at first: {:?}",
        p0.m_dot
    );
    // ṁ_A falls throughout; ṁ_B rises at first (the shielding by A diminishes), then falls.
    assert!(h.points.windows(2).all(|w| w[1].m_dot[0] < w[0].m_dot[0]));
    assert!(h.points[1].m_dot[1] > p0.m_dot[1]);
    let o = h.overtaking.expect("m_dot_B overtakes m_dot_A");
    assert!((0.6..0.75).contains(&o.passed[0]), "A passed: {}", o.passed[0]);
    assert!((0.28..0.4).contains(&o.passed[1]), "B passed: {}", o.passed[1]);
    // At the crossing both rates agree (its refinement): the states before and after it.
    let after = h.points.iter().find(|p| p.t > o.t).unwrap();
    assert!(after.m_dot[1] >= after.m_dot[0]);
}

#[test]
fn histories_refuse_what_cannot_drain() {
    let cfg = MarchConfig::preset(Preset::Default);
    // Neither passes (Δ_A = 0.9).
    let m = Model::new(&scene(1.222, 0.95, 0.9, (3.0, 3.0), 1.0, None)).unwrap();
    match m.drain(DrainEnd::HoldupA(1.0), &[], &[], &cfg) {
        Err(BinaryError::KeyChoice { keys, .. }) => assert!(keys.contains("mesh.delta_a")),
        other => panic!("{other:?}"),
    }
    // B cannot pass Fig 7.8's sieve: an end or a t* in m_tB is refused, naming the key.
    let m = Model::new(&fig7_8(3.0, 3.0)).unwrap();
    assert!(matches!(
        m.drain(DrainEnd::HoldupB(1.0), &[], &[], &cfg),
        Err(BinaryError::KeyChoice {
            keys: "history.m_end_b",
            ..
        })
    ));
    assert!(matches!(
        m.drain(DrainEnd::HoldupA(1.0), &[], &[2.0], &cfg),
        Err(BinaryError::KeyChoice {
            keys: "history.t_star_b",
            ..
        })
    ));
    assert!(matches!(
        m.drain(DrainEnd::HoldupA(4.0), &[], &[], &cfg),
        Err(BinaryError::OutOfRange {
            key: "history.m_end_a",
            ..
        })
    ));
    assert!(matches!(
        m.drain(DrainEnd::Time(f64::NAN), &[], &[], &cfg),
        Err(BinaryError::OutOfRange {
            key: "history.t_end",
            ..
        })
    ));
}

#[test]
fn a_history_reaches_the_smallest_end_hold_up() {
    // The march's trial stages overshoot an end at the scene's floor m_tA = 1e-4: the history
    // still ends there, with its t*.
    let model = Model::new(&fig7_8(0.5, 3.0)).unwrap();
    let cfg = MarchConfig::preset(Preset::Default);
    let h = model.drain(DrainEnd::HoldupA(1e-4), &[], &[], &cfg).unwrap();
    assert_eq!(h.stop, HistoryStop::Reached, "{:?}", h.stop);
    let last = h.points.last().unwrap();
    assert!((last.m_t[0] - 1e-4).abs() < 1e-12 && last.m_dot[0] > 0.0);
}
