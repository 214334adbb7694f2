//! The elastic limit e → 1 (issue 9, case 1): the Fig. 4.2 bed with e up to 1 has its steady
//! flow, and the global energy balance, scaled by the gross throughput |F| + |D| + … rather than
//! by the net supply F − D that vanishes with the dissipation, accepts it.

use incline::{Model, catalogue};

fn bed(e: f64) -> Model {
    let mut s = catalogue::fig4_2_bed(5.0);
    s.material.e = e;
    Model::new(&s).unwrap()
}

#[test]
fn the_bed_has_its_flow_up_to_the_elastic_limit() {
    for e in [0.5, 0.9, 0.999999, 0.99999999, 1.0] {
        let model = bed(e);
        let flows = model.solve().unwrap_or_else(|err| panic!("e = {e}: {err}"));
        assert_eq!(flows.solutions.len(), 1, "e = {e}");
        let sol = &flows.solutions[0];
        let w = sol.scalars.w_top;
        // Rule: the balance holds to about 1e3·rtol for Dormand–Prince at rtol 1e-9
        // (`solver.checks.energy_tolerance` docs); 1e-6 leaves a margin of 1000.
        assert!(
            sol.root.energy_residual.abs() < 1e-6,
            "e = {e}: {}",
            sol.root.energy_residual
        );
        // A true root of the shooting residual: the residual changes sign across it.
        let r = |x: f64| model.holdup_residual(x, 5.0).unwrap();
        let h = 10.0 * sol.root.w_top_error.max(1e-9 * w);
        assert!(
            r(w - h) * r(w + h) < 0.0,
            "e = {e}: no sign change around w_top = {w}"
        );
    }
    // The limit is continuous: e = 1 − 1e-8 and e = 1 agree to the shift of the root, which is
    // O(1 − e) relative (measured: 3e-6 at 1 − 1e-8).
    let w1 = bed(1.0).solve().unwrap().solutions[0].scalars.w_top;
    let w8 = bed(0.99999999).solve().unwrap().solutions[0].scalars.w_top;
    assert!((w1 / w8 - 1.0).abs() < 1e-5, "{w1} vs {w8}");
    // The text of issue 9 quotes w_top = 14.1014886 at e = 1.
    assert!((w1 - 14.1014886).abs() < 1e-6, "{w1}");
}
