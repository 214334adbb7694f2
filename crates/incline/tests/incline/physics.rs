//! Physics checks, trends and extremes.

use incline::scene::{MethodName, PresetName, StatisticalVibration};
use incline::{InclineError, Model, Scene, SteadyFlows, catalogue, checks};
use solve::ode::Method;
use solve::shooting::Rejection;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_6};

fn normal(alpha: f64, vn2: f64) -> StatisticalVibration {
    // V_t² = 0 (Figs. 4.2-4.4): the rest is in τ.
    StatisticalVibration {
        alpha,
        vt2: 0.0,
        vn2,
        vtau2: 3.0 - vn2,
        ..Default::default()
    }
}

fn solve(scene: &Scene) -> (Model, Result<SteadyFlows, InclineError>) {
    let m = Model::new(scene).unwrap();
    let r = m.solve();
    (m, r)
}

fn rtol(model: &Model) -> f64 {
    match model.solver_record().ode.method {
        Method::DormandPrince { rtol, .. } | Method::Dop853 { rtol, .. } => rtol,
        Method::Rk4 { step, .. } => step.powi(4),
    }
}

/// Global energy balance (from (4.3)) and hold-up (4.23) on a grid of scenes. Rule: the
/// integrals are carried by the ODE with relative tolerance rtol over O(100-300) steps, so
/// the balance holds to 1e3·rtol relative; the rates-based base supply equals the integrated
/// flux −q(0) (the root of (4.22)) to the same bound; the event puts m on m_t to 1e-12·m_t.
#[test]
fn energy_balance_and_holdup_on_a_grid() {
    let scenes = [
        catalogue::fig4_2_bed(2.5),
        Scene::simple(0.9, 0.9, FRAC_PI_6, normal(2.0, 1.0), 0.0, 5.0),
        Scene::simple(0.8, 0.95, 1.0, normal(1.0, 2.0), 0.0, 10.0),
        catalogue::fig4_9_three_flows(),
        Scene::simple(0.9, 0.9, FRAC_PI_6, normal(1.0, 3.0), 13.5, 6.6),
        catalogue::vibrating_incline(
            FRAC_PI_3,
            catalogue::fig4_16_vibration(),
            5.0,
            catalogue::UPHILL_M_T,
        ),
    ];
    let mut count = 0;
    for scene in &scenes {
        let (model, flows) = solve(scene);
        let flows = flows.unwrap_or_else(|e| panic!("{e}"));
        let tol = 1e3 * rtol(&model);
        for s in &flows.solutions {
            let eb = checks::energy_balance(&model, s).unwrap();
            assert!(eb.relative_residual.abs() <= tol, "{eb:?}");
            let scale = eb.base_supply.abs().max(eb.dissipation);
            assert!((eb.base_supply - eb.base_flux).abs() <= tol * scale, "{eb:?}");
            assert!(
                (eb.dissipation - eb.dissipation_quadrature).abs() <= tol * eb.dissipation,
                "{eb:?}"
            );
            assert!(
                (eb.gravity_work - eb.gravity_work_by_parts).abs() <= tol * scale.max(eb.gravity_work),
                "{eb:?}"
            );
            // (4.19), (4.20) re-checked with the rates: round-off (64 ulp).
            assert!(eb.tangential_residual.abs() <= 64.0 * f64::EPSILON, "{eb:?}");
            assert!(eb.normal_residual.abs() <= 64.0 * f64::EPSILON, "{eb:?}");
            let mc = checks::mass_holdup(&model, s).unwrap();
            assert!((mc.integrated - mc.target).abs() <= 1e-12 * mc.target, "{mc:?}");
            assert!((mc.quadrature - mc.target).abs() <= tol * mc.target, "{mc:?}");
            count += 1;
        }
    }
    assert!(count >= scenes.len());
}

/// Fig. 4.2: larger m_t → colder everywhere, far more at the top than at the base
/// (α = 2, V_n² = 3, θ = π/6, e = e_w = 0.9, φ = 0).
#[test]
fn fig_4_2_heavier_beds_are_colder_especially_at_the_top() {
    let mut rows = Vec::new();
    for mt in [2.5, 5.0, 10.0, 20.0] {
        let (_, f) = solve(&catalogue::fig4_2_bed(mt));
        let f = f.unwrap_or_else(|e| panic!("m_t = {mt}: {e}"));
        assert_eq!(f.solutions.len(), 1, "m_t = {mt}");
        let s = f.solutions[0].scalars;
        rows.push((mt, s.w_top, s.w_base));
    }
    for p in rows.windows(2) {
        let ((_, t0, b0), (_, t1, b1)) = (p[0], p[1]);
        assert!(t1 < t0 && b1 < b0, "{rows:?}");
        assert!(t1 / t0 < b1 / b0, "{rows:?}");
    }
}

/// Fig. 4.3: as V_n² rises (V_t² = 0, α = 2, m_t = 5, θ = π/6), the bed gets deeper, more
/// dilute and hotter; b12 = 0, so there is no slip.
#[test]
fn fig_4_3_normal_vibration_thermalizes_better() {
    let mut prev: Option<incline::Scalars> = None;
    for vn2 in [0.0, 1.0, 2.0, 3.0] {
        let (_, f) = solve(&Scene::simple(0.9, 0.9, FRAC_PI_6, normal(2.0, vn2), 0.0, 5.0));
        let f = f.unwrap_or_else(|e| panic!("V_n^2 = {vn2}: {e}"));
        let s = f.solutions[0].scalars;
        assert_eq!(s.slip, 0.0);
        if let Some(p) = prev {
            assert!(
                s.beta > p.beta && s.nu_mean < p.nu_mean && s.w_top > p.w_top,
                "{p:?}\n{s:?}"
            );
        }
        prev = Some(s);
    }
}

/// Fig. 4.5 / §4.4: a horizontal bed moves uniformly at the slip driven by b12 = V_tV_n cos ζ,
/// proportional to cos ζ (the temperature does not depend on b12 at the order kept).
#[test]
fn horizontal_bed_moves_uniformly_with_the_b12_slip() {
    let mut u = Vec::new();
    for zeta in [0.0, 60.0, 90.0] {
        let vib = catalogue::vibration(catalogue::BED_ALPHA, 1.5, Some(zeta));
        let (_, f) = solve(&catalogue::bed(FRAC_PI_6, vib, 5.0));
        let f = f.unwrap();
        let sol = &f.solutions[0];
        let s = sol.scalars;
        let p = sol.profiles(21, None).unwrap();
        assert!(p.u.iter().all(|&x| x == s.u_bottom));
        assert_eq!(s.u_top, s.u_bottom);
        assert_eq!(s.u_bottom, -s.slip);
        assert!((s.m_dot - s.u_bottom * s.m_t).abs() <= 1e-12 * s.m_dot.abs().max(1e-300));
        u.push(s.u_bottom);
    }
    assert!(u[0].abs() > 1e-3);
    // cos 60° = 1/2 (to the root tolerance of w_top), cos 90° ≈ 6e-17.
    assert!((u[1] / u[0] - 0.5).abs() < 1e-9, "{u:?}");
    assert!(u[2].abs() < 1e-12 * u[0].abs(), "{u:?}");
}

/// Figs. 4.8-4.9: at α = 0, φ = 13.5°, θ = π/6, e = e_w = 0.9 there are three steady flows at
/// m_t = 6.6; the hottest at the top (#3) is the fastest and most dilute.
#[test]
fn fig_4_9_three_flows_at_mt_6_6() {
    let (_, f) = solve(&catalogue::fig4_9_three_flows());
    let f = f.unwrap();
    assert_eq!(
        f.solutions.len(),
        3,
        "{:?}",
        f.solutions.iter().map(|s| s.scalars.w_top).collect::<Vec<_>>()
    );
    let s: Vec<_> = f.solutions.iter().map(|s| s.scalars).collect();
    for (i, sol) in f.solutions.iter().enumerate() {
        assert_eq!(sol.label, i + 1);
    }
    for p in s.windows(2) {
        assert!(p[1].w_top > p[0].w_top && p[1].m_dot > p[0].m_dot && p[1].nu_mean < p[0].nu_mean);
        assert!(p[1].beta > p[0].beta && p[1].w_mean > p[0].w_mean);
    }
    // Downhill flow with downhill slip (u_bottom > 0) and u rising to the surface.
    assert!(s.iter().all(|x| x.u_bottom > 0.0 && x.u_top > x.u_bottom));
}

/// The modified procedure of Fig. 4.8: prescribing w_top of a hold-up solution recovers its
/// hold-up (first base below the surface).
#[test]
fn prescribed_w_top_recovers_the_holdup() {
    let scene = catalogue::fig4_9_three_flows();
    let (model, f) = solve(&scene);
    let f = f.unwrap();
    let tol = 1e3 * rtol(&model);
    for sol in &f.solutions {
        let mut s2 = scene.clone();
        s2.flow.m_t = None;
        s2.flow.w_top = Some(sol.scalars.w_top);
        let (_, g) = solve(&s2);
        let g = g.unwrap();
        let best = g
            .solutions
            .iter()
            .map(|x| (x.scalars.m_t - 6.6).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(best <= tol * 6.6 + 1e-6, "{best}");
    }
}

#[test]
fn profiles_span_base_to_surface() {
    let (_, f) = solve(&catalogue::fig4_9_three_flows());
    let f = f.unwrap();
    let sol = &f.solutions[0];
    let p = sol.profiles(51, None).unwrap();
    let s = sol.scalars;
    assert_eq!(p.y.len(), 51);
    assert_eq!(p.y[0], 0.0);
    assert_eq!(p.y[50], s.depth);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(p.nu[0], s.nu_base) < 1e-12 && rel(p.w[0], s.w_base) < 1e-12);
    assert!(rel(p.u[0], s.u_bottom) < 1e-12 && rel(p.u[50], s.u_top) < 1e-12);
    assert!(rel(p.w[50], s.w_top) < 1e-12 && rel(p.nu[50], 1e-6) < 1e-9);
    let q = sol.profiles(11, Some(s.beta)).unwrap();
    assert_eq!(q.y[10], s.beta);
}

/// Above the steady range (α = 0, θ = π/6, e = e_w = 0.9: the text's upper limit 15.87°) the
/// error says "no steady state in range" and names the range searched.
#[test]
fn above_the_steady_range_is_a_typed_error() {
    let (_, f) = solve(&catalogue::alpha0_incline(catalogue::THETA, 16.0, 6.6));
    let e = f.unwrap_err();
    assert!(
        matches!(e, InclineError::NoSteadyState { w_min, w_max, .. } if w_min == 1e-6 && w_max == 20.0),
        "{e}"
    );
    assert!(e.to_string().contains("no steady state in range"));
}

/// Extremes: each converges (finite scalars, energy balance) or fails with a typed error;
/// never NaN, a panic or a hang.
#[test]
fn extremes_converge_or_fail_typed() {
    let iso = StatisticalVibration::default();
    let cases: Vec<(&str, Scene)> = vec![
        (
            "theta 1e-3",
            Scene::simple(0.9, 0.9, 1e-3, normal(2.0, 3.0), 0.0, 5.0),
        ),
        (
            "theta pi/2",
            Scene::simple(0.9, 0.9, FRAC_PI_2, normal(2.0, 3.0), 0.0, 5.0),
        ),
        (
            "e = e_w = 1, vibrating",
            Scene::simple(1.0, 1.0, FRAC_PI_6, normal(2.0, 3.0), 0.0, 5.0),
        ),
        (
            "e = e_w = 0.999",
            Scene::simple(0.999, 0.999, FRAC_PI_6, normal(2.0, 3.0), 0.0, 5.0),
        ),
        (
            "e = e_w = 1, alpha 0, flat",
            Scene::simple(1.0, 1.0, FRAC_PI_6, iso, 0.0, 5.0),
        ),
        (
            "alpha 0 horizontal",
            Scene::simple(0.9, 0.9, FRAC_PI_6, iso, 0.0, 5.0),
        ),
        (
            "alpha 10",
            Scene::simple(0.9, 0.9, FRAC_PI_6, normal(10.0, 3.0), 0.0, 5.0),
        ),
        (
            "V_n^2 = 0",
            Scene::simple(0.9, 0.9, FRAC_PI_6, normal(2.0, 0.0), 0.0, 5.0),
        ),
        ("m_t = 0.05", catalogue::fig4_2_bed(0.05)),
        ("m_t = 25", catalogue::fig4_2_bed(25.0)),
        (
            "phi 15.8, alpha 0",
            Scene::simple(0.9, 0.9, FRAC_PI_6, iso, 15.8, 6.6),
        ),
        (
            "phi 30, alpha 0",
            Scene::simple(0.9, 0.9, FRAC_PI_6, iso, 30.0, 6.6),
        ),
        (
            "phi 13.5, alpha 4",
            Scene::simple(0.9, 0.9, FRAC_PI_6, normal(4.0, 3.0), 13.5, 6.6),
        ),
    ];
    for (name, scene) in cases {
        let t = std::time::Instant::now();
        let (model, f) = solve(&scene);
        match f {
            Ok(f) => {
                for s in &f.solutions {
                    let sc = s.scalars;
                    for v in [
                        sc.beta, sc.m_dot, sc.slip, sc.u_top, sc.w_top, sc.w_base, sc.w_mean, sc.nu_mean,
                    ] {
                        assert!(v.is_finite(), "{name}: {sc:?}");
                    }
                    let eb = checks::energy_balance(&model, s).unwrap();
                    assert!(eb.relative_residual.abs() <= 1e3 * rtol(&model), "{name}: {eb:?}");
                }
                println!(
                    "{name}: {} solution(s), w_top {:?}",
                    f.solutions.len(),
                    f.solutions.iter().map(|s| s.scalars.w_top).collect::<Vec<_>>()
                );
            }
            Err(e) => {
                // A failure says why in numbers, never with a NaN standing for "none".
                assert!(!e.to_string().contains("NaN"), "{name}: {e}");
                println!("{name}: {e}");
            }
        }
        assert!(t.elapsed().as_secs_f64() < 20.0, "{name} took {:?}", t.elapsed());
    }
}

/// The dissertation's RK4 as an override gives the same root as Dormand–Prince.
#[test]
fn rk4_override_agrees() {
    let mut scene = catalogue::fig4_2_bed(5.0);
    // The root lies near w_top = 0.24; a narrow scan keeps the fixed-step runs short.
    scene.solver.scan.w_top_min = 0.1;
    scene.solver.scan.w_top_max = 1.0;
    scene.solver.scan.points = Some(6);
    let (_, a) = solve(&scene);
    scene.solver.ode.method = Some(MethodName::Rk4);
    scene.solver.preset = PresetName::Default;
    let (_, b) = solve(&scene);
    let (a, b) = (a.unwrap().solutions[0].scalars, b.unwrap().solutions[0].scalars);
    // RK4 with step 0.01: global error O(h⁴) ~ 1e-8 relative; allow 1e-6.
    assert!((a.w_top - b.w_top).abs() < 1e-6 * a.w_top, "{a:?}\n{b:?}");
}

/// Fixed-step RK4 at h = 0.01 (§4.3's method) has a false root in the stiff cold column of
/// the α = 0 scene (w_top ≈ 0.0166, relative energy residual −0.40): `solve` rejects it
/// through the global energy balance and says why; a scan over the same range with
/// Dormand–Prince finds no flow there at all.
#[test]
fn rk4_false_root_is_rejected_by_the_energy_balance() {
    let mut scene = catalogue::fig4_9_three_flows();
    scene.solver.scan.w_top_min = 0.012;
    scene.solver.scan.w_top_max = 0.03;
    scene.solver.scan.points = Some(8);
    scene.solver.scan.stride = Some(1);
    let (_, dp) = solve(&scene);
    assert!(matches!(dp, Err(InclineError::NoSteadyState { .. })), "{dp:?}");
    scene.solver.ode.method = Some(MethodName::Rk4);
    scene.solver.ode.step = Some(0.01);
    let (_, rk) = solve(&scene);
    // The residual does change sign there: the error says so, with the rejected root and
    // its reason (issue 9: not "no sign change").
    match rk {
        Err(InclineError::AllRejected { ref rejected, .. }) => {
            assert_eq!(rejected.len(), 1, "{rejected:?}");
            assert!(
                matches!(rejected[0].1, Rejection::Refused(InclineError::EnergyBalance { residual, .. }) if residual < -0.1),
                "{rejected:?}"
            );
            let msg = rk.as_ref().unwrap_err().to_string();
            assert!(
                msg.contains("changes sign") && msg.contains("energy balance"),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
    // With the check relaxed the artefact comes back, with its residual on record.
    scene.solver.checks.energy_tolerance = 1.0;
    let (_, rk) = solve(&scene);
    let flows = rk.unwrap();
    assert_eq!(flows.solutions.len(), 1);
    let r = flows.solutions[0].root.energy_residual;
    assert!(r < -0.1, "{r}");
}

/// `Model::holdup_residual` (the four-component core the scan and the root finder use) is
/// the residual of the full shot bit for bit: the quadratures take no part in step control.
#[test]
fn core_residual_equals_the_full_shot() {
    let scenes = [
        catalogue::fig4_2_bed(5.0),
        catalogue::fig4_9_three_flows(),
        catalogue::vibrating_incline(
            FRAC_PI_3,
            catalogue::fig4_16_vibration(),
            7.73,
            catalogue::UPHILL_M_T,
        ),
    ];
    for s in &scenes {
        let m = Model::new(s).unwrap();
        let m_t = s.flow.m_t.unwrap();
        for w in [1e-4, 0.05, 0.2, 0.7, 2.0] {
            match (m.holdup_residual(w, m_t), m.residual_for_holdup(w, m_t)) {
                (Ok(a), Ok((_, b))) => assert_eq!(a, b.residual, "w_top = {w}"),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("w_top = {w}: {a:?} vs {:?}", b.map(|x| x.1.residual)),
            }
        }
    }
}

/// The adaptive scan at scan tolerances (the default) finds exactly the flows of the fine
/// scan at the preset's tolerances (`scan_stride = 1`, `scan_rtol` = rtol, every point at
/// full accuracy) on scenes with one and three flows, none, and a deep cold bed.
#[test]
fn adaptive_scan_finds_the_fine_scans_flows() {
    let aniso = catalogue::anisotropic_vibration();
    let scenes = [
        catalogue::alpha0_incline(catalogue::THETA, 13.5, 6.5),
        catalogue::alpha0_incline(catalogue::THETA, 13.5, 7.0),
        catalogue::alpha0_incline(catalogue::THETA, 13.5, 7.7),
        catalogue::vibrating_incline(catalogue::THETA, aniso, 0.0, catalogue::M_T),
        catalogue::vibrating_incline(catalogue::THETA, aniso, 15.0, catalogue::M_T),
        catalogue::fig4_2_bed(20.0),
    ];
    for s in &scenes {
        let mut fine = s.clone();
        fine.solver.scan.stride = Some(1);
        fine.solver.scan.rtol = Some(1e-9);
        let w = |sc: &Scene| -> Vec<f64> {
            Model::new(sc)
                .unwrap()
                .solve()
                .map(|f| f.solutions.iter().map(|x| x.scalars.w_top).collect())
                .unwrap_or_default()
        };
        let (a, b) = (w(&fine), w(s));
        assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
        // Both are roots to the preset's accuracy (rtol 1e-9 ⇒ w_top to ~1e-9 relative).
        for (x, y) in a.iter().zip(&b) {
            assert!((x / y - 1.0).abs() < 1e-8, "{a:?} vs {b:?}");
        }
    }
}

/// The same on seeded random scenes (xorshift, seed 12345: θ ∈ [0.2, 1.4], α ∈ {0, 0.5, 1, 2,
/// 3}, a random split of V² = 3 with b₁₂ up to 0.9·V_tV_n, φ ∈ [0°, 16°] or 0, m_t ∈ {0.3, 1,
/// 3, 6.6, 10}, e = e_w ∈ [0.8, 0.95]): the same number of flows, each w_top equal to 20·rtol
/// (the acceptance tolerance 10·rtol of the paired rounds, and as much again for the
/// residual's noise). Development: 380 such scenes, worst 8.2e-9.
#[test]
fn random_scenes_find_the_fine_scans_flows() {
    let mut seed: u64 = 12345;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut with_flows = 0;
    for _ in 0..24 {
        let theta = 0.2 + 1.2 * rnd();
        let alpha = [0.0, 0.5, 1.0, 2.0, 3.0][(rnd() * 5.0) as usize];
        let vn2 = 3.0 * rnd();
        let vt2 = (3.0 - vn2) * rnd();
        let b12 = (vt2 * vn2).sqrt() * (2.0 * rnd() - 1.0) * 0.9;
        let vib = StatisticalVibration {
            alpha,
            vt2,
            vn2,
            vtau2: 3.0 - vn2 - vt2,
            b12,
            ..Default::default()
        };
        let phi = if rnd() < 0.2 { 0.0 } else { 16.0 * rnd() };
        let m_t = [0.3, 1.0, 3.0, 6.6, 10.0][(rnd() * 5.0) as usize];
        let e = 0.8 + 0.15 * rnd();
        let scene = Scene::simple(e, e, theta, vib, phi, m_t);
        let mut fine = scene.clone();
        fine.solver.scan.stride = Some(1);
        fine.solver.scan.rtol = Some(1e-9);
        let flows = |sc: &Scene| -> Vec<f64> {
            Model::new(sc)
                .unwrap()
                .solve()
                .map(|f| f.solutions.iter().map(|x| x.scalars.w_top).collect())
                .unwrap_or_default()
        };
        let (a, b) = (flows(&fine), flows(&scene));
        assert_eq!(a.len(), b.len(), "{scene:?}: fine {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x / y - 1.0).abs() <= 2e-8, "{scene:?}: fine {a:?} vs {b:?}");
        }
        with_flows += usize::from(!a.is_empty());
    }
    // The seed gives scenes with and without flows (19 and 5 at the time of writing).
    assert!(with_flows >= 10, "{with_flows} of 24 scenes have flows");
}

/// `solve_near` from a guess finds the flow `solve` finds (the same root to the preset's
/// accuracy), each of the three at m_t = 6.6 from a guess next to it, and says why when it
/// cannot.
#[test]
fn solve_near_finds_the_nearest_flow() {
    let three = catalogue::fig4_9_three_flows();
    let m = Model::new(&three).unwrap();
    let all = m.solve().unwrap();
    assert_eq!(all.solutions.len(), 3);
    for (sol, guess) in all.solutions.iter().zip([0.1, 0.25, 0.6]) {
        let near = m.solve_near(guess).unwrap();
        let (a, b) = (sol.scalars.w_top, near.scalars.w_top);
        // Both converge to the root of the same residual: to ~10·rtol (1e-9) relative.
        assert!((a / b - 1.0).abs() < 1e-8, "{a} vs {b} from {guess}");
        assert!((sol.scalars.m_dot / near.scalars.m_dot - 1.0).abs() < 1e-7);
        assert!(near.root.energy_residual.abs() < 1e-6);
    }
    assert!(matches!(
        m.solve_near(100.0),
        Err(InclineError::OutOfRange { key: "w_guess", .. })
    ));
    assert!(matches!(
        m.solve_near(f64::NAN),
        Err(InclineError::OutOfRange { .. })
    ));
    // No steady flow at m_t = 25 (Fig 4.8's hold-up never reaches it).
    let none = catalogue::alpha0_incline(catalogue::THETA, 13.5, 25.0);
    assert!(matches!(
        Model::new(&none).unwrap().solve_near(0.3),
        Err(InclineError::NoSteadyState { .. })
    ));
    let mut top = three.clone();
    top.flow.m_t = None;
    top.flow.w_top = Some(0.3);
    assert!(matches!(
        Model::new(&top).unwrap().solve_near(0.3),
        Err(InclineError::OutOfRange {
            key: "flow.w_top",
            ..
        })
    ));
}

/// The refinement's answer is an evaluated full shot whose reported `w_top_error` (the secant
/// step from it to the root of the chord through it and a much closer partner) is its actual
/// distance from the residual's root: an independent Brent root of the same preset-tolerance
/// residual, to x_tol = 1e-15, lies that far away to 10 % (the chord's own error is
/// c·e·|e − h| with the partner offset h ≤ e/10, and the residual is smooth at this scale: the
/// ratio measured 0.999–1.001), plus 4·x_tol; and the error is within the acceptance tolerance
/// x_tol + 10·rtol·w_top. Scenes: the vibrating incline of the benchmark, the horizontal bed
/// of Fig 4.2, the three flows of Fig 4.9.
#[test]
fn the_accepted_root_is_within_its_reported_error() {
    let scenes = [
        catalogue::anisotropic_incline(),
        catalogue::fig4_2_bed(5.0),
        catalogue::fig4_9_three_flows(),
    ];
    let tight = solve::root::RootConfig {
        x_tol: 1e-15,
        f_tol: 0.0,
        max_iterations: 200,
    };
    let mut checked = 0;
    for scene in &scenes {
        let (m, flows) = solve(scene);
        let m_t = scene.flow.m_t.unwrap();
        let r = rtol(&m);
        let x_tol = m.solver_record().root.x_tol;
        for sol in &flows.unwrap().solutions {
            assert_eq!(sol.root.method, incline::RootMethod::Secant);
            let (w, err) = (sol.scalars.w_top, sol.root.w_top_error);
            assert!(err <= x_tol + 10.0 * r * w, "w_top {w}: error {err:e}");
            let brent = solve::root::find_root(
                |x| m.holdup_residual(x, m_t),
                w * (1.0 - 1e-6),
                w * (1.0 + 1e-6),
                &tight,
            )
            .unwrap()
            .x;
            let bound = 2.0 * err + r * w + 4.0 * tight.x_tol;
            assert!(
                (w - brent).abs() <= bound,
                "w_top {w} vs Brent {brent}: {:e} > {bound:e}",
                (w - brent).abs()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 5);
}

/// The scan evaluates each pass on rayon's pool: one thread and many give the same flows,
/// bit for bit.
#[test]
fn parallel_scan_is_deterministic() {
    let scene = catalogue::fig4_9_three_flows();
    let m = Model::new(&scene).unwrap();
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| m.solve().unwrap());
    let parallel = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(|| m.solve().unwrap());
    assert_eq!(serial.solutions.len(), 3);
    assert_eq!(serial.scan, parallel.scan);
    for (a, b) in serial.solutions.iter().zip(&parallel.solutions) {
        assert_eq!(a.scalars, b.scalars);
    }
}
