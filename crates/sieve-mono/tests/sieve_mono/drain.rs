//! Draining histories (§6.3 with `solve::march`): the times t* against an independent
//! quadrature of dt = −dm/ṁ(m), the trends of Figs 6.5 and 6.6, a history that stops where
//! the quasi-steady state ceases to exist, and bad requests.

use sieve_mono::{HistoryStop, Model, Scene, SieveError};
use solve::Preset;
use solve::march::MarchConfig;

fn scene(delta: f64, alpha: f64, m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = {delta}\n[vibration.statistical]\nalpha = {alpha}\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

fn t_star(delta: f64, alpha: f64) -> f64 {
    let h = Model::new(&scene(delta, alpha, 20.0))
        .unwrap()
        .drain(2.0, &[], &MarchConfig::preset(Preset::Default))
        .unwrap();
    assert_eq!(h.stop, HistoryStop::Reached);
    h.t_star.last().unwrap().1.unwrap()
}

/// 16-point Gauss–Legendre nodes and weights on [−1, 1].
fn gauss16() -> ([f64; 8], [f64; 8]) {
    (
        [
            0.095_012_509_837_637_44,
            0.281_603_550_779_258_9,
            0.458_016_777_657_227_4,
            0.617_876_244_402_643_7,
            0.755_404_408_355_003,
            0.865_631_202_387_831_7,
            0.944_575_023_073_232_6,
            0.989_400_934_991_649_9,
        ],
        [
            0.189_450_610_455_068_5,
            0.182_603_415_044_923_6,
            0.169_156_519_395_002_5,
            0.149_595_988_816_576_7,
            0.124_628_971_255_533_9,
            0.095_158_511_682_492_78,
            0.062_253_523_938_647_89,
            0.027_152_459_411_754_09,
        ],
    )
}

#[test]
fn the_time_to_drain_is_the_integral_of_dm_over_the_flow_rate() {
    // t*(m*) = ∫_{m*}^{m0} dm/ṁ(m): quasi-steady solves at Gauss–Legendre nodes in m,
    // independent of the march's steps in t.
    let model = Model::new(&scene(1.1, 1.0, 20.0)).unwrap();
    let h = model
        .drain(2.0, &[8.0], &MarchConfig::preset(Preset::Default))
        .unwrap();
    let quad = |a: f64, b: f64| {
        let (x, w) = gauss16();
        let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
        let mut s = 0.0;
        for (xi, wi) in x.iter().zip(w) {
            for m in [c - r * xi, c + r * xi] {
                s += wi / model.with_holdup(m).unwrap().unique_state().unwrap().m_dot;
            }
        }
        s * r
    };
    for (m_star, t) in &h.t_star {
        let reference = quad(*m_star, 20.0);
        let t = t.unwrap();
        eprintln!(
            "m* = {m_star}: march t* = {t}, quadrature {reference}, rel {:e}",
            t / reference - 1.0
        );
        // The rule: the march controls m_t(t) to rtol 1e-6; t* inherits that relative error
        // (times the ratio of the mean to the final rate, < 2 here) and the quadrature
        // converges to ~1e-8 on this smooth 1/ṁ(m): 1e-5 relative.
        assert!(
            (t / reference - 1.0).abs() < 1e-5,
            "m* = {m_star}: march {t}, quadrature {reference}"
        );
    }
    // Mass is conserved along the history: m_t decreases from 20 to 2 and ṁ > 0 throughout.
    assert!(
        h.points
            .windows(2)
            .all(|p| p[1].m_t < p[0].m_t && p[1].m_dot > 0.0)
    );
    assert!(h.points.len() >= 3 && (h.points[0].m_t - 20.0).abs() < 1e-12);
    // It ends at m_end itself, at t*, with the state solved there.
    let last = h.points.last().unwrap();
    let t_end = h.t_star.last().unwrap().1.unwrap();
    assert_eq!((last.m_t, last.t), (2.0, t_end));
    let direct = model.with_holdup(2.0).unwrap().unique_state().unwrap().m_dot;
    assert!(
        (last.m_dot / direct - 1.0).abs() < 1e-7,
        "{} vs {direct}",
        last.m_dot
    );
}

#[test]
fn figs_6_5_6_6_draining_slows_sharply_as_the_holes_close() {
    let t: Vec<f64> = [1.15, 1.1, 1.05].iter().map(|&d| t_star(d, 1.0)).collect();
    assert!(t[0] < t[1] && t[1] < t[2], "{t:?}");
    // "t* becomes much more sensitive to changes in the spacing as the holes become
    // increasingly close to the size of the particles": equal steps in Δ, growing ratios.
    assert!(t[2] / t[1] > t[1] / t[0], "{t:?}");
}

#[test]
fn a_history_stops_with_its_reason_where_the_state_ceases_to_exist() {
    // Draining a shallow bed towards m_t = 1e-3: below some hold-up the free surface at
    // nu_top = 1e-6 carries too much of the pressure (the state is refused), so the history
    // ceases there, with the time and hold-up reached and the reason.
    let model = Model::new(&scene(1.1, 1.0, 2.0)).unwrap();
    let h = model
        .drain(1e-3, &[1.0], &MarchConfig::preset(Preset::Default))
        .unwrap();
    match &h.stop {
        HistoryStop::Ceased { t, m_t, error } => {
            assert!(*t > 0.0 && *m_t < 2.0 && *m_t > 1e-3, "{:?}", h.stop);
            assert!(error.to_string().contains("flow.nu_top"), "{error}");
        }
        other => panic!("{other:?}"),
    }
    // t* of the final hold-up is reported as not reached, not as a number.
    assert_eq!(h.t_star.last().unwrap(), &(1e-3, None));
    assert!(
        h.t_star[0].1.is_some(),
        "m_t = 1 was reached first: {:?}",
        h.t_star
    );
}

#[test]
fn bad_history_requests_are_refused_by_name() {
    let model = Model::new(&scene(1.1, 1.0, 4.0)).unwrap();
    let cfg = MarchConfig::default();
    for (m_end, marks) in [
        (4.0, vec![]),
        (5.0, vec![]),
        (0.0, vec![]),
        (1.0, vec![5.0]),
        (1.0, vec![0.5]),
    ] {
        match model.drain(m_end, &marks, &cfg) {
            Err(SieveError::OutOfRange { key, .. }) => assert!(key == "m_end" || key == "t_star_at"),
            other => panic!("{m_end} {marks:?}: {other:?}"),
        }
    }
}

#[test]
fn a_history_reports_its_progress_in_hold_up() {
    use std::sync::{Arc, Mutex};
    let seen = Arc::new(Mutex::new(Vec::new()));
    let sink = seen.clone();
    let model = Model::new(&scene(1.1, 1.0, 20.0))
        .unwrap()
        .with_progress(Arc::new(move |m| sink.lock().unwrap().push(m)));
    let h = model
        .drain(2.0, &[], &MarchConfig::preset(Preset::Default))
        .unwrap();
    let seen = seen.lock().unwrap();
    // One report per quasi-steady solve of the history, every one inside (m_end - a step, m0],
    // the first at m0 and the last at m_end (the final state).
    assert_eq!(
        seen.len(),
        h.solves + 1,
        "the march's solves and the final state at m_end"
    );
    assert_eq!(seen[0], 20.0);
    assert_eq!(*seen.last().unwrap(), 2.0);
    assert!(seen.iter().all(|&m| m <= 20.0 && m > 0.0));
}

#[test]
fn a_corrected_history_drains_on_the_first_order_rates() {
    // solver.order = "first": every rate is the corrected one (§6.4), whose correction is
    // positive (Figs 6.1, 6.2), so the corrected bed drains faster; t* is the integral of dm over
    // the corrected rate, and each point records its correction.
    let delta = 1.2;
    let mut corrected = scene(delta, 1.0, 8.0);
    corrected.solver.order = sieve_mono::scene::Order::First;
    let cfg = MarchConfig::preset(Preset::Default);
    let model = Model::new(&corrected).unwrap();
    let h = model.drain(4.0, &[6.0], &cfg).unwrap();
    let z = Model::new(&scene(delta, 1.0, 8.0))
        .unwrap()
        .drain(4.0, &[6.0], &cfg)
        .unwrap();
    assert_eq!(h.stop, HistoryStop::Reached);
    assert_eq!(h.order, sieve_mono::scene::Order::First);
    assert_eq!(z.order, sieve_mono::scene::Order::Zeroth);
    assert!(z.points.iter().all(|p| p.first_order.is_none()));
    for p in &h.points {
        let c = p.first_order.expect("a corrected point");
        assert!(
            (p.m_dot / c.m_dot_zeroth - 1.0 - c.correction).abs() < 1e-12,
            "{p:?}"
        );
        assert!(c.correction > 0.005 && c.correction < 0.03, "{p:?}");
        assert!(c.height < p.depth, "{p:?}");
    }
    // Against a 16-point Gauss-Legendre quadrature of dm over the corrected rate.
    let (x, w) = gauss16();
    let (c, r) = (6.0, 2.0);
    let mut reference = 0.0;
    for (xi, wi) in x.iter().zip(w) {
        for m in [c - r * xi, c + r * xi] {
            let at = model.with_holdup(m).unwrap();
            let s = at.unique_state().unwrap();
            reference += wi / at.first_order(&s, 1e-10, 50).unwrap().m_dot;
        }
    }
    reference *= r;
    let t = h.t_star.last().unwrap().1.unwrap();
    let t0 = z.t_star.last().unwrap().1.unwrap();
    eprintln!("corrected t*(8 -> 4) = {t}, quadrature {reference}, zeroth order {t0}");
    assert!((t / reference - 1.0).abs() < 1e-5, "{t} vs {reference}");
    // Faster by about the mean correction.
    let mean = h
        .points
        .iter()
        .map(|p| p.first_order.unwrap().correction)
        .sum::<f64>()
        / h.points.len() as f64;
    assert!(
        t < t0 && ((t0 / t - 1.0) / mean - 1.0).abs() < 0.1,
        "{t} vs {t0}, mean correction {mean}"
    );
}

#[test]
fn an_optimal_history_refuses_first_order_rates_by_name() {
    let mut s = scene(1.1, 1.0, 8.0);
    s.solver.order = sieve_mono::scene::Order::First;
    let e = Model::new(&s)
        .unwrap()
        .drain_optimal(
            4.0,
            &[],
            &MarchConfig::preset(Preset::Fast),
            sieve_mono::optimum::ALPHA_RANGE,
            &solve::minimize::MinimizeConfig::preset(Preset::Fast),
        )
        .unwrap_err();
    assert!(
        matches!(e, SieveError::KeyChoice { keys, .. } if keys.contains("solver.order")),
        "{e}"
    );
}
