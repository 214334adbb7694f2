//! The binary closure of §7.1 (`kinetic::JenkinsMancini`): derivatives against central
//! differences, the slopes against finite differences of the relations they come from
//! ((7.2), (7.3), (7.7)), the printed (7.8)–(7.17), and the limits and invariances: dilute,
//! tracer, identical species, and the relabelling of the species (which fixes (7.20)).

use kinetic::{JenkinsMancini, KineticError};

/// Compositions (n_A, n_B) for r: dilute to dense (ν up to ~0.6), lopsided both ways.
fn compositions(r: f64) -> Vec<(f64, f64)> {
    let r3 = r * r * r;
    let mut v = vec![];
    for nu in [1e-4, 0.05, 0.2, 0.4, 0.6] {
        for x_b in [0.02, 0.3, 0.5, 0.8, 0.98] {
            // x_b = ν_B/ν.
            v.push(((1.0 - x_b) * nu, x_b * nu / r3));
        }
    }
    v
}

const RATIOS: [f64; 4] = [1.0, 1.05, 1.222, 2.0];

fn closure(r: f64) -> JenkinsMancini {
    JenkinsMancini::new(r, 0.95, 0.9, 0.85).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn contact_values_tend_to_one_dilute_and_are_carnahan_starling_for_equal_sizes() {
    let c = closure(1.5).eval(0.0, 0.0).unwrap();
    assert_eq!(c.contact_values(), [1.0, 1.0, 1.0]);
    // r = 1: every pair has the one-species Carnahan–Starling value at the total ν.
    for &(a, b) in &compositions(1.0) {
        let c = closure(1.0).eval(a, b).unwrap();
        let nu = a + b;
        let cs = (1.0 - 0.5 * nu) / (1.0 - nu).powi(3);
        for g in c.contact_values() {
            assert!(rel(g, cs) < 1e-14, "g = {g}, CS = {cs} at nu = {nu}");
        }
    }
    // One species of any size alone: CS at its own ν (g_BB with n_A = 0).
    for &r in &RATIOS {
        let nu_b = 0.37;
        let c = closure(r).eval(0.0, nu_b / r.powi(3)).unwrap();
        let cs = (1.0 - 0.5 * nu_b) / (1.0 - nu_b).powi(3);
        assert!(rel(c.contact_values()[2], cs) < 1e-14);
    }
}

#[test]
fn derivatives_of_g_and_k_match_central_differences() {
    let mut worst = 0.0_f64;
    for &r in &RATIOS {
        let cl = closure(r);
        for &(a, b) in &compositions(r) {
            let c = cl.eval(a, b).unwrap();
            for j in 0..2 {
                // g varies on the scale ν ~ 1; K_ik ∝ n_i n_k varies on the scale n_j: one step
                // for each, within [0, n_j].
                let nj = [a, b][j];
                let fd = |h: f64, pick: &dyn Fn(&kinetic::BinaryCoefficients) -> f64| {
                    let (mut p, mut m) = ([a, b], [a, b]);
                    p[j] += h;
                    m[j] -= h;
                    let (cp, cm) = (cl.eval(p[0], p[1]).unwrap(), cl.eval(m[0], m[1]).unwrap());
                    (pick(&cp) - pick(&cm)) / (2.0 * h)
                };
                for i in 0..3 {
                    let fd_g = fd((1e-6_f64).min(0.5 * nj), &|c| c.contact_values()[i]);
                    let fd_k = fd(1e-4 * nj, &|c| c.k()[i]);
                    let (an_g, an_k) = (c.contact_value_slopes()[i][j], c.k_slopes()[i][j]);
                    let scale_k = an_k.abs().max(c.k()[i] / nj).max(1e-300);
                    let e_g = (fd_g - an_g).abs() / an_g.abs().max(1.0);
                    let e_k = (fd_k - an_k).abs() / scale_k;
                    worst = worst.max(e_g).max(e_k);
                }
            }
        }
    }
    assert!(worst < 1e-7, "worst relative difference {worst:e}");
}

/// P_A, P_B and P at (n, T).
fn pressures(cl: &JenkinsMancini, n: [f64; 2], t: f64) -> ([f64; 2], f64) {
    let c = cl.eval(n[0], n[1]).unwrap();
    (c.partial_pressures(t).unwrap(), c.pressure(t).unwrap())
}

#[test]
fn the_slopes_satisfy_the_momentum_balance_and_ficks_law_by_finite_differences() {
    let mut worst = 0.0_f64;
    for &r in &RATIOS {
        let cl = closure(r);
        let r3 = r.powi(3);
        for &(a, b) in &compositions(r) {
            for (t, dt) in [(0.7, -0.3), (0.05, 0.02), (3.0, -2.0)] {
                let c = cl.eval(a, b).unwrap();
                let [la, lb] = c.log_slopes(t, dt).unwrap();
                // Along Y: n_i(Y) = n_i e^{y_i' Y}, T(Y) = T + T' Y; central differences.
                let h = 1e-5 / (la.abs() + lb.abs() + (dt / t).abs() + 1.0);
                let at = |y: f64| pressures(&cl, [a * (la * y).exp(), b * (lb * y).exp()], t + dt * y);
                let ((pa_p, p_p), (pa_m, p_m)) = (at(h), at(-h));
                let dp = (p_p - p_m) / (2.0 * h);
                let dpa = (pa_p[0] - pa_m[0]) / (2.0 * h);
                let dpb = (pa_p[1] - pa_m[1]) / (2.0 * h);
                let nu = a + r3 * b;
                let (nu_a, nu_b) = (a, r3 * b);
                // (7.2): P' = −ν.
                let e1 = (dp + nu).abs() / nu;
                // (7.3): ν_B P_A'/(νT) − ν_A P_B'/(νT) + K_AB[θ(ln T)' + (ln n_B/n_A)'] = 0,
                // each term compared with the size of the largest.
                let k_ab = c.k()[1];
                let th = cl.thermal_diffusion_factor();
                let terms = [
                    nu_b * dpa / (nu * t),
                    -nu_a * dpb / (nu * t),
                    k_ab * (th * dt / t + lb - la),
                ];
                let size = terms.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                let e2 = terms.iter().sum::<f64>().abs() / size;
                worst = worst.max(e1).max(e2);
            }
        }
    }
    assert!(worst < 1e-6, "worst residual {worst:e}");
}

#[test]
fn the_printed_chi_and_beta_give_the_same_slopes() {
    // (7.16), (7.17) from (7.9)–(7.15), where both densities are comparable (the printed
    // forms divide by n_i; the log form does not).
    let mut worst = 0.0_f64;
    for &r in &RATIOS {
        let cl = closure(r);
        for &(a, b) in &compositions(r) {
            let c = cl.eval(a, b).unwrap();
            let (t, dt) = (0.4, -0.15);
            let x = c.chi().unwrap();
            let be = c.beta(t, dt).unwrap();
            let det = x[0][0] * x[1][1] - x[0][1] * x[1][0];
            let na = (x[1][1] * be[0] - x[0][1] * be[1]) / det;
            let nb = (x[0][0] * be[1] - x[1][0] * be[0]) / det;
            let [la, lb] = c.log_slopes(t, dt).unwrap();
            let scale = (la * a).abs().max((lb * b).abs() * r.powi(3)).max(1e-300);
            worst = worst
                .max((na - la * a).abs() / scale)
                .max(r.powi(3) * (nb - lb * b).abs() / scale);
        }
    }
    assert!(worst < 1e-9, "worst {worst:e}");
}

#[test]
fn dilute_limit_is_two_ideal_gases_in_the_barometric_law() {
    let r = 1.222;
    let cl = closure(r);
    let (a, b) = (1e-12, 2e-12);
    let (t, dt) = (0.8, -0.1);
    let c = cl.eval(a, b).unwrap();
    assert!(rel(c.pressure(t).unwrap(), (a + b) * t) < 1e-8);
    let [la, lb] = c.log_slopes(t, dt).unwrap();
    // n_i T ∝ exp(−m_i Y/T): (ln n_i)' = −m_i/T − T'/T with m_A = 1, m_B = r³.
    assert!(rel(la, -1.0 / t - dt / t) < 1e-7, "{la}");
    assert!(rel(lb, -r.powi(3) / t - dt / t) < 1e-7, "{lb}");
    // k and Γ are collisional: quadratic in n.
    let c2 = cl.eval(2.0 * a, 2.0 * b).unwrap();
    let ratio_k = c2.conductivity(t).unwrap() / c.conductivity(t).unwrap();
    let ratio_g = c2.dissipation(t).unwrap() / c.dissipation(t).unwrap();
    assert!((ratio_k - 4.0).abs() < 1e-7 && (ratio_g - 4.0).abs() < 1e-7);
}

#[test]
fn a_vanishing_species_has_the_slope_of_a_tracer_and_no_cancellation() {
    // n_B → 0: (ln n_B)' tends to a finite tracer slope; no 0/0 and no loss of digits.
    for &r in &RATIOS {
        let cl = closure(r);
        let (t, dt) = (0.3, -0.05);
        let at = |b: f64| cl.eval(0.3, b).unwrap().log_slopes(t, dt).unwrap();
        let (s0, s1, s2) = (at(0.0), at(1e-200), at(1e-9));
        assert!(s0[1].is_finite());
        assert!(rel(s0[0], s1[0]) < 1e-15 && rel(s0[1], s1[1]) < 1e-15);
        // Linear in n_B near 0: the 1e-9 value differs by O(1e-9).
        assert!(rel(s0[1], s2[1]) < 1e-7, "{s0:?} {s2:?}");
        // The A slope at n_B = 0 is the one-species slope (the same at any r).
        let alone = JenkinsMancini::new(1.0, 0.95, 0.9, 0.85).unwrap();
        let ref_a = alone.eval(0.3, 0.0).unwrap().log_slopes(t, dt).unwrap()[0];
        assert!(rel(s0[0], ref_a) < 1e-14);
        // n_A → 0 likewise.
        let bt = |a: f64| cl.eval(a, 0.2 / r.powi(3)).unwrap().log_slopes(t, dt).unwrap();
        let (u0, u1) = (bt(0.0), bt(1e-200));
        assert!(u0[0].is_finite() && rel(u0[0], u1[0]) < 1e-15 && rel(u0[1], u1[1]) < 1e-15);
    }
}

#[test]
fn identical_species_are_one_species_split_anyhow() {
    let cl = JenkinsMancini::new(1.0, 0.9, 0.9, 0.9).unwrap();
    let (t, dt) = (0.5, -0.2);
    for nu in [0.01, 0.3, 0.55] {
        let one = cl.eval(nu, 0.0).unwrap();
        for x in [0.1, 0.5, 0.9] {
            let c = cl.eval(x * nu, (1.0 - x) * nu).unwrap();
            assert!(rel(c.pressure(t).unwrap(), one.pressure(t).unwrap()) < 1e-14);
            assert!(rel(c.conductivity(t).unwrap(), one.conductivity(t).unwrap()) < 1e-14);
            assert!(rel(c.dissipation(t).unwrap(), one.dissipation(t).unwrap()) < 1e-14);
            let [la, lb] = c.log_slopes(t, dt).unwrap();
            let l1 = one.log_slopes(t, dt).unwrap()[0];
            assert!(rel(la, lb) < 1e-13 && rel(la, l1) < 1e-13, "{la} {lb} {l1}");
        }
    }
}

/// The mixture seen with B as the reference species: r' = 1/r, e_AA' = e_BB, number
/// densities in σ_B³ (n_A' = r³n_B, n_B' = r³n_A), T' = T/r⁴, Y' = Y/r.
#[test]
fn relabelling_the_species_changes_nothing_but_units() {
    let (e_aa, e_ab, e_bb) = (0.95, 0.9, 0.85);
    let mut worst = 0.0_f64;
    for &r in &[1.05, 1.222, 2.0, 0.5] {
        let cl = JenkinsMancini::new(r, e_aa, e_ab, e_bb).unwrap();
        let sw = JenkinsMancini::new(1.0 / r, e_bb, e_ab, e_aa).unwrap();
        let r3 = r.powi(3);
        for &(a, b) in &compositions(r) {
            let (t, dt) = (0.6, -0.25);
            let c = cl.eval(a, b).unwrap();
            let s = sw.eval(r3 * b, r3 * a).unwrap();
            let (ts, dts) = (t / r.powi(4), dt / r.powi(3));
            // P in ρ_p g σ: P' = P/r; Q = −kT' in ρ_p (gσ)^{3/2}: k' = r^{3/2}k; Γ in
            // ρ_p g^{3/2} σ^{1/2}: Γ' = Γ/√r; slopes in 1/σ: ×r, species swapped.
            let checks = [
                (s.pressure(ts).unwrap(), c.pressure(t).unwrap() / r),
                (
                    s.conductivity(ts).unwrap(),
                    c.conductivity(t).unwrap() * r.powf(1.5),
                ),
                (s.dissipation(ts).unwrap(), c.dissipation(t).unwrap() / r.sqrt()),
            ];
            for (x, y) in checks {
                worst = worst.max(rel(x, y));
            }
            let [la, lb] = c.log_slopes(t, dt).unwrap();
            let [sa, sb] = s.log_slopes(ts, dts).unwrap();
            let scale = la.abs().max(lb.abs());
            worst = worst.max((sa - r * lb).abs() / (r * scale));
            worst = worst.max((sb - r * la).abs() / (r * scale));
        }
    }
    assert!(worst < 1e-12, "worst {worst:e}");
}

#[test]
fn the_printed_conductivity_of_7_20_breaks_relabelling() {
    // Evidence for the erratum: with K_BB/r^{5/2} (printed) a column of B alone would
    // conduct r² times less than the same particles labelled A (in B's units). The corrected
    // weight is 1/√r.
    let r = 1.222;
    let cl = closure(r);
    let sw = JenkinsMancini::new(1.0 / r, 0.85, 0.9, 0.95).unwrap();
    let (b, t) = (0.4 / r.powi(3), 0.6);
    let c = cl.eval(0.0, b).unwrap();
    let s = sw.eval(r.powi(3) * b, 0.0).unwrap();
    let k_as_a = s.conductivity(t / r.powi(4)).unwrap() / r.powf(1.5);
    let printed = c.k()[2] / r.powf(2.5) * t.sqrt() / std::f64::consts::PI.sqrt();
    assert!(rel(c.conductivity(t).unwrap(), k_as_a) < 1e-13);
    assert!(rel(printed * r * r, k_as_a) < 1e-13);
}

#[test]
fn elastic_collisions_dissipate_nothing() {
    let cl = JenkinsMancini::new(1.3, 1.0, 1.0, 1.0).unwrap();
    assert_eq!(cl.eval(0.2, 0.1).unwrap().dissipation(0.7).unwrap(), 0.0);
}

#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let name = |e: KineticError| match e {
        KineticError::OutOfRange { name, .. } => name,
        other => panic!("unexpected {other:?}"),
    };
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e4, 1e-4] {
        assert_eq!(name(JenkinsMancini::new(r, 0.9, 0.9, 0.9).unwrap_err()), "r");
    }
    assert_eq!(name(JenkinsMancini::new(1.1, 0.0, 0.9, 0.9).unwrap_err()), "e_AA");
    assert_eq!(name(JenkinsMancini::new(1.1, 0.9, 1.1, 0.9).unwrap_err()), "e_AB");
    assert_eq!(
        name(JenkinsMancini::new(1.1, 0.9, 0.9, f64::NAN).unwrap_err()),
        "e_BB"
    );
    let cl = closure(1.2);
    assert_eq!(name(cl.eval(-0.1, 0.1).unwrap_err()), "n_A");
    assert_eq!(name(cl.eval(0.1, f64::NAN).unwrap_err()), "n_B");
    assert_eq!(name(cl.eval(0.5, 0.5).unwrap_err()), "nu");
    let c = cl.eval(0.2, 0.1).unwrap();
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(name(c.pressure(t).unwrap_err()), "T");
        assert_eq!(name(c.log_slopes(t, 0.0).unwrap_err()), "T");
    }
    assert_eq!(name(c.log_slopes(1.0, f64::NAN).unwrap_err()), "dT_dY");
    assert_eq!(
        name(cl.eval(0.0, 0.0).unwrap().log_slopes(1.0, 0.0).unwrap_err()),
        "n"
    );
    assert!(cl.eval(0.0, 0.1).unwrap().chi().is_none());
}
