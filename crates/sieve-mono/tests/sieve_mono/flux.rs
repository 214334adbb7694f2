//! The mass-flux law is a replaceable part: a second law installed without touching the rest
//! changes ṁ and t* as it should.

use sieve_mono::{BaseState, FluxLaw, Model, Scene};
use solve::Preset;
use solve::march::MarchConfig;
use std::sync::Arc;

/// A test law: k times effusion (the DEM's excess over effusion is of this kind, several to
/// tens of times).
#[derive(Debug)]
struct Scaled(f64);

impl FluxLaw for Scaled {
    fn name(&self) -> &'static str {
        "scaled effusion (test)"
    }
    fn mass_flux(&self, base: &BaseState, _m_t: f64) -> f64 {
        self.0 * base.rates.mass_flux
    }
}

#[test]
fn a_second_flux_law_changes_the_rate_and_the_draining_time_and_nothing_else() {
    let s: Scene = toml::from_str(
        "[material]\ne = 0.9\ne_w = 0.9\n[mesh]\ndelta = 1.1\n[vibration.statistical]\nalpha = 1.0\n[flow]\nm_t = 20.0\n",
    )
    .unwrap();
    let effusion = Model::new(&s).unwrap();
    assert_eq!(effusion.flux_law(), "effusion (5.20)/(6.34)");
    let tripled = effusion.with_flux_law(Arc::new(Scaled(3.0)));
    let (a, b) = (effusion.unique_state().unwrap(), tripled.unique_state().unwrap());
    assert_eq!(b.flux_law, "scaled effusion (test)");
    assert_eq!(a.w_top, b.w_top, "the quasi-steady state itself is the same");
    assert!((b.m_dot / a.m_dot - 3.0).abs() < 1e-14);
    // t* = ∫dm/ṁ: a third, to the march's tolerance (rtol 1e-6).
    let cfg = MarchConfig::preset(Preset::Default);
    let t = |m: &Model| m.drain(2.0, &[], &cfg).unwrap().t_star.last().unwrap().1.unwrap();
    let (ta, tb) = (t(&effusion), t(&tripled));
    assert!((3.0 * tb / ta - 1.0).abs() < 1e-5, "{ta} {tb}");
}
