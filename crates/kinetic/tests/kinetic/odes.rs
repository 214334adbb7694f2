//! Re-derivation checks of eqs. (4.9), (4.12) and (6.29): at a state, the derivatives of the
//! primitive fields follow from the balance laws and constitutive relations alone; H' is then
//! the directional derivative of H(state) along those derivatives, taken by a central
//! difference, and compared with the closed-form right-hand sides.

use kinetic::{JenkinsRichman, Restitution};

use crate::common::{EPS, central, e_ref, f_ref, g_ref, m_ref};

const SQRT_PI: f64 = 1.772_453_850_905_516;

/// Tally of a corrected equation (error against the re-derivation, within `tol`) and of its
/// printed sign (gap to the re-derivation, which must be many tolerances).
#[derive(Debug, Clone, Copy)]
struct SignCheck {
    worst: f64,
    max_abs: f64,
    min_gap_abs: f64,
    min_printed_gap: f64,
}

impl Default for SignCheck {
    fn default() -> Self {
        SignCheck {
            worst: 0.0,
            max_abs: 0.0,
            min_gap_abs: f64::INFINITY,
            min_printed_gap: f64::INFINITY,
        }
    }
}

impl SignCheck {
    /// Records one state: `err` of the corrected form, `gap` of the printed form, `tol`.
    fn record(&mut self, err: f64, gap: f64, tol: f64) {
        self.worst = self.worst.max(err / tol);
        self.max_abs = self.max_abs.max(err);
        self.min_gap_abs = self.min_gap_abs.min(gap);
        self.min_printed_gap = self.min_printed_gap.min(gap / tol);
    }

    /// The printed sign misses by more than 1e3 tolerances at every state; prints the tally.
    fn assert_printed_distinguishable(&self, eq: &str) {
        let SignCheck {
            worst,
            max_abs,
            min_gap_abs,
            min_printed_gap,
        } = *self;
        assert!(
            min_printed_gap > 1e3,
            "{eq}: printed sign not distinguishable: {min_printed_gap}"
        );
        eprintln!(
            "{eq}: corrected largest |err|/tol = {worst:.3}; printed smallest |err|/tol = {min_printed_gap:.3e}; largest |err| = {max_abs:.2e}, printed smallest |err| = {min_gap_abs:.2e}"
        );
    }
}

/// Incline flow, Chapter 4 (σg/a² = 1). State (ν, w, q) plus the shear stress S.
/// Only (4.2)–(4.7) are used:
///   P = 4νG𝔽w² (4.4),  w' = q𝔽√π/(2𝓜P) (4.6),  u' = 5𝔽wS√π/(2EP) (4.5),
///   Γ = 6(1−e)Pw/(𝔽√π) (4.7),  q' = Γ − Su' (4.3),  P' = −ν cos φ (4.2) ⇒ ν'.
#[test]
fn eq_4_9_rederived_chi2_enters_with_plus() {
    let nu_m = 0.65;
    let cl = JenkinsRichman::new(nu_m).unwrap();
    let p_of = |nu: f64, w: f64| 4.0 * nu * g_ref(nu, nu_m) * f_ref(nu, nu_m) * w * w;
    let big_h_of = |nu: f64, w: f64, q: f64| {
        let wp = q * f_ref(nu, nu_m) * SQRT_PI / (2.0 * m_ref(nu, nu_m) * p_of(nu, w));
        wp / w
    };
    let mut tally = SignCheck::default();
    let mut max_dnu_dev = 0.0_f64;
    for nu in [0.05, 0.2, 0.4, 0.55, 0.62] {
        for w in [0.5, 1.3] {
            for big_h in [-0.3, 0.1] {
                for ratio in [0.2, 0.6] {
                    for cos_phi in [1.0, 0.8] {
                        for e in [0.8, 0.95] {
                            let c = cl.eval(nu).unwrap();
                            let er = Restitution::new(e).unwrap();
                            let (f, ee, m) = (f_ref(nu, nu_m), e_ref(nu, nu_m), m_ref(nu, nu_m));
                            let p = p_of(nu, w);
                            let s = ratio * p;
                            let wp = big_h * w;
                            let q = 2.0 * m * p * wp / (f * SQRT_PI);
                            let up = 5.0 * f * w * s * SQRT_PI / (2.0 * ee * p);
                            let gamma = 6.0 * (1.0 - e) * p * w / (f * SQRT_PI);
                            let qp = gamma - s * up;
                            // P(ν, w)' = P_ν ν' + P_w w' = −ν cos φ, with P_ν = (4G + 1 + 4νG')w²
                            // (G' verified against FD in derivatives.rs) and P_w = 2P/w.
                            let p_nu = (4.0 * g_ref(nu, nu_m) + 1.0 + 4.0 * nu * c.g().slope) * w * w;
                            let nup = (-nu * cos_phi - 2.0 * p / w * wp) / p_nu;
                            // (4.12) as printed.
                            let nup_lib = c.dnu_dy(w, big_h, cos_phi).unwrap();
                            max_dnu_dev = max_dnu_dev.max((nup_lib - nup).abs() / nup.abs());
                            assert!(
                                (nup_lib - nup).abs() <= 64.0 * EPS * nup.abs().max(nu * cos_phi / (w * w)),
                                "(4.12) nu'={nup_lib} vs {nup}"
                            );
                            // Directional derivative of H along (ν', w', q').
                            let scale = 1.0 / (nup.abs() / nu.min(nu_m - nu) + wp.abs() / w).max(1.0);
                            let fd = central(
                                |d| big_h_of(nu + d * nup, w + d * wp, q + d * qp),
                                0.0,
                                EPS.cbrt() * scale,
                            );
                            let lib = c.dh_dy(w, big_h, cos_phi, er, ratio).unwrap();
                            let chi2 = c.chi_squared(er, ratio).unwrap();
                            let printed = lib - 2.0 * chi2;
                            // Rule: FD bound (common::central) + 64 ulp of the largest term.
                            let terms = (1.0 - 2.0 * c.h().value).abs() * big_h.abs()
                                / ((4.0 * c.g().value + 1.0) * w * w)
                                + (4.0 * c.h().value + 1.0) * big_h * big_h
                                + chi2.abs();
                            let tol = fd.tol + 64.0 * EPS * terms;
                            let err = (lib - fd.d).abs();
                            assert!(
                                err <= tol,
                                "(4.9) corrected at nu={nu} w={w} H={big_h} r={ratio} cos={cos_phi} e={e}: {lib} vs FD {} (err {err:e} tol {tol:e})",
                                fd.d
                            );
                            tally.record(err, (printed - fd.d).abs(), tol);
                        }
                    }
                }
            }
        }
    }
    // As printed (−χ²) the equation misses by 2|χ²|, many tolerances away at every state.
    tally.assert_printed_distinguishable("(4.9)");
    eprintln!("(4.9): (4.12) largest rel dev = {max_dnu_dev:.2e}");
}

/// Sieve, Chapter 6 quasi-steady state (φ = 0, no shear). State (ν, 𝒯, Q); only
/// (6.24)–(6.27) with (6.6), (6.7) are used:
///   𝒯' = −Q/k, Q' = −Γ, P = ν(1+4G)𝒯 with P' = −ν ⇒ ν', H = 𝒯'/(2𝒯) (6.28).
#[test]
fn eq_6_29_rederived_dissipation_enters_with_plus() {
    let e = 0.9;
    let er = Restitution::new(e).unwrap();
    let mut tally = SignCheck::default();
    for &nu_m in &[0.65, 0.9] {
        let cl = JenkinsRichman::new(nu_m).unwrap();
        let k_of = |nu: f64, t: f64| 4.0 * nu * g_ref(nu, nu_m) * m_ref(nu, nu_m) * t.sqrt() / SQRT_PI;
        let big_h_of = |nu: f64, t: f64, qq: f64| -qq / k_of(nu, t) / (2.0 * t);
        for fr in [0.02, 0.3, 0.6, 0.95] {
            let nu = fr * nu_m;
            for temp in [0.2, 2.5] {
                for big_h in [-0.4, -0.05, 0.2] {
                    let c = cl.eval(nu).unwrap();
                    let g = g_ref(nu, nu_m);
                    let tp = 2.0 * temp * big_h;
                    let qq = -k_of(nu, temp) * tp;
                    let gamma = 24.0 * (1.0 - e) * nu * g * temp.powf(1.5) / SQRT_PI;
                    let qqp = -gamma;
                    let p_nu = (1.0 + 4.0 * g + 4.0 * nu * c.g().slope) * temp;
                    let nup = (-nu - nu * (1.0 + 4.0 * g) * tp) / p_nu;
                    // (6.30) as printed.
                    let nup_lib = c.dnu0_dy_sieve(temp, big_h).unwrap();
                    assert!(
                        (nup_lib - nup).abs() <= 64.0 * EPS * nup.abs().max(nu / temp),
                        "(6.30) {nup_lib} vs {nup}"
                    );
                    let scale = 1.0 / (nup.abs() / nu.min(nu_m - nu) + tp.abs() / temp).max(1.0);
                    let fd = central(
                        |d| big_h_of(nu + d * nup, temp + d * tp, qq + d * qqp),
                        0.0,
                        EPS.cbrt() * scale,
                    );
                    let lib = c.dh0_dy_sieve(temp, big_h, er).unwrap();
                    let diss = 3.0 * (1.0 - e) / m_ref(nu, nu_m);
                    let printed = lib - 2.0 * diss;
                    // Also: (6.29) is (4.9) with cos φ = 1, S = 0, w² = 𝒯.
                    let via_4_9 = c.dh_dy(temp.sqrt(), big_h, 1.0, er, 0.0).unwrap();
                    let terms = lib.abs() + 2.0 * big_h * big_h * 5.0 + diss + big_h.abs() / temp;
                    let tol = fd.tol + 64.0 * EPS * terms;
                    assert!((via_4_9 - lib).abs() <= 64.0 * EPS * terms);
                    let err = (lib - fd.d).abs();
                    assert!(
                        err <= tol,
                        "(6.29) corrected at nu={nu} T={temp} H={big_h}: {lib} vs FD {} (err {err:e} tol {tol:e})",
                        fd.d
                    );
                    tally.record(err, (printed - fd.d).abs(), tol);
                }
            }
        }
    }
    tally.assert_printed_distinguishable("(6.29)");
}

/// `column_slopes` and `core_slopes` are the separate relations fused: identical results on a
/// grid from the dilute limit to next to packing, both stress ratios, and the same typed
/// errors.
#[test]
fn column_slopes_equal_the_separate_relations() {
    use kinetic::{JenkinsRichman, KineticError, Restitution};
    let jr = JenkinsRichman::default();
    let e = Restitution::new(0.9).unwrap();
    for nu in [0.0, 1e-9, 1e-3, 0.1, 0.3, 0.5, 0.6, 0.649, 0.65 * (1.0 - 1e-10)] {
        let co = jr.eval(nu).unwrap();
        for (w, h, c, r) in [
            (1e-3, 0.0, 1.0, 0.0),
            (0.7, -0.12, 0.97, 0.24),
            (5.0, 3.0, 0.5, 1.0),
        ] {
            let s = co.column_slopes(w, h, c, e, r).unwrap();
            assert_eq!(s.dnu_dy, co.dnu_dy(w, h, c).unwrap());
            assert_eq!(s.dh_dy, co.dh_dy(w, h, c, e, r).unwrap());
            assert_eq!(s.du_dy, co.du_dy(w, r).unwrap());
            assert_eq!(s.dissipation, co.dissipation(w, e).unwrap());
            assert_eq!(s.pressure, co.pressure(w).unwrap());
            let core = co.core_slopes(w, h, c, e, r).unwrap();
            assert_eq!((core.dnu_dy, core.dh_dy), (s.dnu_dy, s.dh_dy));
        }
    }
    let co = jr.eval(0.3).unwrap();
    for (w, h, c, r, name) in [
        (0.0, 0.0, 1.0, 0.0, "w"),
        (1.0, f64::NAN, 1.0, 0.0, "H"),
        (1.0, 0.0, 1.5, 0.0, "cos_phi"),
        (1.0, 0.0, 1.0, f64::INFINITY, "stress_ratio"),
    ] {
        match co.column_slopes(w, h, c, e, r) {
            Err(KineticError::OutOfRange { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
        match co.core_slopes(w, h, c, e, r) {
            Err(KineticError::OutOfRange { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        co.column_slopes(1e-200, 1e200, 1.0, e, 0.0),
        Err(KineticError::Overflow { .. })
    ));
    assert!(matches!(
        co.core_slopes(1e-200, 1e200, 1.0, e, 0.0),
        Err(KineticError::Overflow { .. })
    ));
}
