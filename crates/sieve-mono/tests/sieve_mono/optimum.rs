//! The optimum vibration (Figs 6.11, 6.12, 6.17): α_opt and the optimum V_n² against the
//! flow rate on either side, and the text's trends.

use sieve_mono::optimum::ALPHA_RANGE;
use sieve_mono::{Model, Scene};
use solve::Preset;
use solve::minimize::{Bound, MinimizeConfig};

fn scene(vib: &str, m_t: f64) -> Scene {
    toml::from_str(&format!(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[vibration.statistical]\n{vib}\n[flow]\nm_t = {m_t}\n"
    ))
    .unwrap()
}

fn cfg() -> MinimizeConfig {
    MinimizeConfig::preset(Preset::Default)
}

fn alpha_opt(vib: &str, m_t: f64) -> f64 {
    Model::new(&scene(vib, m_t))
        .unwrap()
        .optimum_alpha(ALPHA_RANGE, &cfg())
        .unwrap()
        .value
}

#[test]
fn alpha_opt_is_a_maximum_of_the_flow_rate() {
    let model = Model::new(&scene("alpha = 1.0", 8.0)).unwrap();
    let o = model.optimum_alpha(ALPHA_RANGE, &cfg()).unwrap();
    assert!(o.at_bound.is_none(), "{o:?}");
    // The bracket holds the optimum and is within the maximizer's stopping rule
    // (4·(x_rtol·|x| + x_atol), the default preset's x_rtol = 1e-6, x_atol = 1e-8).
    let tol = 4.0 * (1e-6 * o.value + 1e-8);
    assert!(
        o.bracket.0 <= o.value && o.value <= o.bracket.1 && o.bracket.1 - o.bracket.0 <= tol,
        "{o:?}"
    );
    // Independent solves 1 % either side flow slower.
    for alpha in [0.99 * o.value, 1.01 * o.value] {
        let s = toml::to_string(&scene(&format!("alpha = {alpha}"), 8.0)).unwrap();
        let q = Model::new(&toml::from_str::<Scene>(&s).unwrap())
            .unwrap()
            .unique_state()
            .unwrap();
        assert!(q.m_dot < o.m_dot, "alpha = {alpha}: {} >= {}", q.m_dot, o.m_dot);
    }
}

#[test]
fn fig_6_12_alpha_opt_falls_with_the_holdup_and_normal_vibration_needs_least() {
    let a: Vec<f64> = [20.0, 8.0, 2.0]
        .iter()
        .map(|&m| alpha_opt("alpha = 1.0", m))
        .collect();
    assert!(a[0] > a[1] && a[1] > a[2], "{a:?}");
    // "the total energy required to optimize the flow rates decreases as the vibrational
    // energy is converted from tangential to normal" (at m_t = 8).
    let normal = alpha_opt("alpha = 1.0\nvn2 = 3.0\nvt2 = 0.0\nvtau2 = 0.0", 8.0);
    let isotropic = a[1];
    let tangential = alpha_opt("alpha = 1.0\nvn2 = 0.0\nvt2 = 3.0\nvtau2 = 0.0", 8.0);
    assert!(
        normal < isotropic && isotropic < tangential,
        "{normal} {isotropic} {tangential}"
    );
}

#[test]
fn fig_6_17_purely_normal_vibration_is_optimal_only_when_deep_and_weak() {
    let vn2 = |vib: &str, m_t: f64| {
        Model::new(&scene(vib, m_t))
            .unwrap()
            .optimum_normal_fraction(&cfg())
            .unwrap()
    };
    // alpha = 1, m_t = 20: V_n^2 = 3 (at the end of [0, 3], reported as such).
    let deep_weak = vn2("alpha = 1.0", 20.0);
    assert_eq!(deep_weak.at_bound, Some(Bound::Upper), "{deep_weak:?}");
    assert_eq!(deep_weak.value, 3.0);
    // Stronger vibration or a shallower bed: some normal energy is better turned tangential.
    let strong = vn2("alpha = 3.0", 8.0);
    let shallow_strong = vn2("alpha = 3.0", 2.0);
    assert!(strong.at_bound.is_none() && strong.value < 3.0, "{strong:?}");
    assert!(
        shallow_strong.value < strong.value,
        "{shallow_strong:?} vs {strong:?}"
    );
}

#[test]
fn a_harmonic_vibration_or_a_bad_range_is_refused() {
    let model = Model::new(&scene("alpha = 1.0", 4.0)).unwrap();
    assert!(model.optimum_alpha((0.0, 1.0), &cfg()).is_err());
    assert!(model.optimum_alpha((2.0, 1.0), &cfg()).is_err());
    let harmonic: Scene = toml::from_str(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[flow]\nm_t = 4.0\n[vibration.harmonic]\nomega = 1.0\nsigma = 1.0\ng = 1.0\nt = { amplitude = 0.0 }\nn = { amplitude = 1.0 }\ntau = { amplitude = 0.0 }\n",
    )
    .unwrap();
    let e = Model::new(&harmonic)
        .unwrap()
        .optimum_alpha(ALPHA_RANGE, &cfg())
        .unwrap_err();
    assert_eq!(e.key(), Some("vibration.harmonic"), "{e}");
}

#[test]
fn fig_6_13_optimal_vibration_drains_fastest_at_every_time() {
    use solve::march::MarchConfig;
    let march = MarchConfig::preset(Preset::Default);
    let fast = MinimizeConfig::preset(Preset::Fast);
    let optimal = Model::new(&scene("alpha = 1.0", 20.0))
        .unwrap()
        .drain_optimal(2.0, &[], &march, ALPHA_RANGE, &fast)
        .unwrap();
    let t_opt = optimal.t_star.last().unwrap().1.unwrap();
    // alpha_opt falls along the history (Fig 6.12, right panel).
    let alphas: Vec<f64> = optimal.points.iter().map(|p| p.alpha.unwrap()).collect();
    assert!(alphas.windows(2).all(|a| a[1] < a[0]), "{alphas:?}");
    for alpha in [1.0, 2.0, 3.0] {
        let fixed = Model::new(&scene(&format!("alpha = {alpha}"), 20.0))
            .unwrap()
            .drain(2.0, &[], &march)
            .unwrap();
        let t_fixed = fixed.t_star.last().unwrap().1.unwrap();
        assert!(
            t_opt < t_fixed,
            "alpha = {alpha}: optimal {t_opt} vs fixed {t_fixed}"
        );
        // At every point of the fixed history, the optimal one holds less (its m_t(t) from
        // the optimal history's points, linearly interpolated in t: m_t is convex in t, so
        // the chord lies above it and the comparison is conservative).
        for p in &fixed.points[1..] {
            if p.t >= t_opt {
                break;
            }
            let k = optimal.points.iter().position(|q| q.t >= p.t).unwrap();
            let (a, b) = (&optimal.points[k - 1], &optimal.points[k]);
            let m_opt = a.m_t + (b.m_t - a.m_t) * (p.t - a.t) / (b.t - a.t);
            assert!(
                m_opt < p.m_t,
                "alpha = {alpha}, t = {}: optimal {m_opt} vs {}",
                p.t,
                p.m_t
            );
        }
    }
    eprintln!("t* optimal {t_opt}, {} solves", optimal.solves);
}
