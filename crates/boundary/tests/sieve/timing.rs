//! Rough per-evaluation cost (informational; `--ignored --nocapture`, release for real numbers).

use boundary::sieve::{DEFAULT_RULE, SieveBoundary, SieveSpecies};
use boundary::{FlowState, Vibration};
use geometry::sieve::SieveMesh;

#[test]
#[ignore]
fn timing() {
    let mesh = SieveMesh::new(1.6, 1.3).unwrap();
    let sp = [
        SieveSpecies::new(1.0, 0.8).unwrap(),
        SieveSpecies::new(1.5, 0.8).unwrap(),
    ];
    let flow = FlowState {
        nu: 0.3,
        temperature: 0.7,
        slip: [0.01, -0.02, 0.015],
        grad_u: Some([[0.01; 3]; 3]),
    };
    for (name, vib) in [
        (
            "anisotropic",
            Vibration::from_matrix([[0.5, 0.05, 0.0], [0.05, 2.0, -0.04], [0.0, -0.04, 0.8]]).unwrap(),
        ),
        ("isotropic", Vibration::isotropic(1.0).unwrap()),
    ] {
        let sb = SieveBoundary::new(mesh, &sp, vib, DEFAULT_RULE).unwrap();
        for i in 0..2 {
            let n = 200_000;
            let t0 = std::time::Instant::now();
            let mut acc = 0.0;
            for k in 0..n {
                let mut f = flow;
                f.slip[1] += 1e-9 * k as f64;
                acc += std::hint::black_box(sb.evaluate(i, &f, 1.0).unwrap()).dissipation;
            }
            let pass = sb.species()[i].can_pass();
            println!(
                "{name}, species {i} (passes: {pass}): {:.3} us/evaluation [{acc:.3}]",
                t0.elapsed().as_secs_f64() / n as f64 * 1e6
            );
        }
    }
}
