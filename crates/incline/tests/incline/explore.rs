//! Explorations behind `#[ignore]` (run with `--ignored --nocapture`): the numbers quoted in
//! docs/parts/incline.md (Fig. 4.2/4.3/4.9/4.16 rows, the steady range at alpha = 0).

use incline::scene::StatisticalVibration;
use incline::{Model, Scene, catalogue, checks};
use std::f64::consts::FRAC_PI_6;

fn run(scene: &Scene) {
    let model = Model::new(scene).unwrap();
    let t = std::time::Instant::now();
    match model.solve() {
        Ok(f) => {
            println!("solve {:?}, rejected {:?}", t.elapsed(), f.rejected);
            for s in &f.solutions {
                let eb = checks::energy_balance(&model, s).unwrap();
                let mc = checks::mass_holdup(&model, s).unwrap();
                println!(
                    "#{} {:?}\n   root {:?}\n   energy {:?}\n   mass {:?}",
                    s.label, s.scalars, s.root, eb, mc
                );
            }
        }
        Err(e) => {
            println!("error {e}");
        }
    }
}

#[test]
#[ignore]
fn explore() {
    for mt in [2.5, 5.0, 10.0, 20.0] {
        println!("--- Fig 4.2 m_t = {mt}");
        run(&catalogue::fig4_2_bed(mt));
    }
    for phi in [6.0, 10.0, 13.5, 15.0, 16.0] {
        println!("--- alpha 0 phi = {phi}");
        run(&catalogue::alpha0_incline(catalogue::THETA, phi, 6.6));
    }
}

#[test]
#[ignore]
fn explore_errors() {
    let m = Model::new(&catalogue::fig4_2_bed(20.0)).unwrap();
    for w in [1e-4, 1e-3, 0.005, 0.02, 0.1, 1.0, 5.0] {
        println!(
            "m20 w {w}: {:?}",
            m.residual_for_holdup(w, 20.0).map(|r| r.1.residual)
        );
    }
    let m = Model::new(&catalogue::alpha0_incline(catalogue::THETA, 10.0, 6.6)).unwrap();
    for w in [1e-4, 1e-3, 0.005, 0.02, 0.1, 1.0, 5.0, 20.0] {
        println!(
            "phi10 w {w}: {:?}",
            m.residual_for_holdup(w, 6.6).map(|r| r.1.residual)
        );
    }
}

#[test]
#[ignore]
fn explore_m20() {
    let m = Model::new(&catalogue::fig4_2_bed(20.0)).unwrap();
    for k in 0..30 {
        let w = 1e-8 * 10f64.powf(k as f64 * 0.2);
        let r = m.residual_for_holdup(w, 20.0);
        match r {
            Ok((s, b)) => println!(
                "w {w:e}: r {:e} nu_b {} w_b {} depth {} steps {}",
                b.residual, b.nu, b.w, b.depth, s.trajectory.info.steps
            ),
            Err(e) => println!("w {w:e}: {e}"),
        }
    }
}

/// The steady range at α = 0, θ = π/6, e = e_w = 0.9 (text under Fig. 4.7: 6.36°-15.87°):
/// for each φ, the w_top-prescribed procedure over a w_top grid; report the largest β found.
#[test]
#[ignore]
fn explore_steady_range() {
    let phis: Vec<f64> = (0..=10)
        .map(|k| 5.5 + 0.05 * k as f64)
        .chain((0..=10).map(|k| 15.5 + 0.05 * k as f64))
        .collect();
    for phi in phis {
        let mut scene = catalogue::alpha0_incline(catalogue::THETA, phi, 1.0);
        scene.flow.m_t = None;
        let mut best: Option<(f64, f64, f64)> = None;
        let mut nsol = 0;
        for j in 0..40 {
            let w = 1e-3 * 10f64.powf(j as f64 * 0.1);
            scene.flow.w_top = Some(w);
            let m = Model::new(&scene).unwrap();
            if let Ok(f) = m.solve() {
                for s in &f.solutions {
                    nsol += 1;
                    let sc = s.scalars;
                    if best.is_none_or(|b| sc.beta > b.0) {
                        best = Some((sc.beta, sc.m_t, w));
                    }
                }
            }
        }
        println!("phi {phi:5.2}: {nsol} bases; max beta {:?}", best);
    }
}

#[test]
#[ignore]
fn explore_rows() {
    let row = |tag: String, scene: &Scene| {
        let m = Model::new(scene).unwrap();
        match m.solve() {
            Ok(f) => {
                for s in &f.solutions {
                    let c = s.scalars;
                    let eb = checks::energy_balance(&m, s).unwrap();
                    println!(
                        "{tag} #{}: w_top {:.5e} w_base {:.4} beta {:.3} nu_mean {:.4} m_dot {:.4} slip {:.4} u_top {:.4} w_mean {:.4} E-res {:.1e}",
                        s.label,
                        c.w_top,
                        c.w_base,
                        c.beta,
                        c.nu_mean,
                        c.m_dot,
                        c.slip,
                        c.u_top,
                        c.w_mean,
                        eb.relative_residual
                    );
                }
            }
            Err(e) => println!("{tag}: {e}"),
        }
    };
    for mt in [2.5, 5.0, 10.0, 20.0] {
        row(format!("fig4.2 m_t={mt}"), &catalogue::fig4_2_bed(mt));
    }
    for vn2 in [0.0, 1.0, 2.0, 3.0] {
        let vib = StatisticalVibration {
            alpha: 2.0,
            vt2: 0.0,
            vn2,
            vtau2: 3.0 - vn2,
            ..Default::default()
        };
        row(
            format!("fig4.3 vn2={vn2}"),
            &Scene::simple(0.9, 0.9, FRAC_PI_6, vib, 0.0, 5.0),
        );
    }
    row("fig4.9".into(), &catalogue::fig4_9_three_flows());
    for phi in [0.0, 1.8, 2.12, 7.73, 10.0] {
        let vib = catalogue::fig4_16_vibration();
        row(
            format!("fig4.16 phi={phi}"),
            &catalogue::vibrating_incline(std::f64::consts::FRAC_PI_3, vib, phi, catalogue::UPHILL_M_T),
        );
    }
}
