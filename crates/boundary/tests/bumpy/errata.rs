//! Printed formulas of Chapter 3 against their defining integrals: each test states the
//! printed form, the corrected one, and checks both against the brute-force evaluation.

use crate::common::{base, opts};
use boundary::bumpy::BumpyBoundary;
use boundary::reference::bumpy::{self as refb, Case};
use boundary::reference::gauss::VelocityGaussian;
use boundary::vibration::VibrationStats;
use boundary::{FlowState, Vibration};
use geometry::{BumpyWall, Cap};
use kinetic::JenkinsRichman;
use std::f64::consts::PI;

/// (3.16): the bracket of D⁰ must be √πΦ(3/2+Φ²)erfc(−Φ) + (1+Φ²)exp(−Φ²) (a sum); the
/// printed product form vanishes at Φ = 0. E[s³; s > 0] = (2σ²)^{3/2}/(2√π)·bracket.
#[test]
fn eq_3_16_bracket_is_a_sum() {
    let g = VelocityGaussian::new(0.7, [[0.4, 0.0, 0.0], [0.0, 1.1, 0.0], [0.0, 0.0, 0.2]]).unwrap();
    let k = [0.3f64.sin(), 0.3f64.cos(), 0.0];
    for slip in [-0.6, 0.0, 0.25, 0.9] {
        let c = g.along(k, slip);
        let var = c.variance();
        let phi = slip / (2.0 * var).sqrt();
        let pre = (2.0 * var).powf(1.5) / (2.0 * PI.sqrt());
        let corrected =
            PI.sqrt() * phi * (1.5 + phi * phi) * libm::erfc(-phi) + (1.0 + phi * phi) * (-phi * phi).exp();
        let printed =
            PI.sqrt() * phi * (1.5 + phi * phi) * libm::erfc(-phi) * (1.0 + phi * phi) * (-phi * phi).exp();
        let exact = c.expect(3, None, None).unwrap();
        // The s-integral is converged to 1e-12 relative (gauss::S_REL_TOL); allow 10×.
        assert!((pre * corrected - exact).abs() <= 1e-11 * exact, "Phi = {phi}");
        if slip == 0.0 {
            assert_eq!(printed, 0.0);
        }
        println!(
            "(3.16) Phi={phi:+.4}: exact {exact:.12e}, corrected {:.12e}, printed {:.12e}",
            pre * corrected,
            pre * printed
        );
    }
}

/// D with 𝓗 of (3.32) as printed, (5 − 2R cos²θ), and corrected, (5 + 2R cos²θ), against
/// the defining integral. B axisymmetric about N so R is constant and ⟨·⟩ = 2π·(·).
#[test]
fn eq_3_32_sign() {
    let theta = PI / 3.0;
    let (alpha, t) = (1.0, 0.5);
    let wall = BumpyWall::from_theta(theta).unwrap();
    let vib = Vibration::from_statistics(VibrationStats::diagonal(alpha, 0.5, 2.0, 0.5)).unwrap();
    let flow = FlowState::at_rest(0.3, t);
    let e_w = 0.9;
    let reference = refb::rates(&wall, e_w, &vib, &flow, 1.0, &JenkinsRichman::default(), &opts()).unwrap();
    let closed = BumpyBoundary::new(wall, e_w, vib)
        .unwrap()
        .rates(&flow, 1.0)
        .unwrap();
    let cap = Cap::new(theta).unwrap();
    let b = 0.5;
    let r = (2.0 - b) / (t + b);
    let cf = cap.functions(r).unwrap();
    let c = theta.cos();
    let h_printed =
        (1.0 + r).sqrt() * (5.0 + 2.0 * r) - (1.0 + r * c * c).sqrt() * (5.0 - 2.0 * r * c * c) * c;
    let h_corrected =
        (1.0 + r).sqrt() * (5.0 + 2.0 * r) - (1.0 + r * c * c).sqrt() * (5.0 + 2.0 * r * c * c) * c;
    assert!((h_corrected - cf.h).abs() < 1e-13 * cf.h_scale);
    // D of (3.31): (1 − e_w²)νλ(T + V₂²)^{3/2} csc²θ/(8√2π^{3/2}) ⟨(𝓗 + 3I)/(1+R)^{3/2}⟩.
    let d_of = |h: f64| {
        (1.0 - e_w * e_w) * 0.3 * (t + 2.0f64).powf(1.5)
            / (theta.sin().powi(2) * 8.0 * 2f64.sqrt() * PI.powf(1.5))
            * 2.0
            * PI
            * (h + 3.0 * cf.i)
            / (1.0 + r).powf(1.5)
    };
    let (dp, dc) = (d_of(h_printed), d_of(h_corrected));
    println!(
        "(3.32) R={r}: reference {:.12e}, corrected {dc:.12e} ({:.1e}), printed {dp:.12e} ({:.3e}), rates() {:.12e}",
        reference.d,
        ((dc - reference.d) / reference.d).abs(),
        ((dp - reference.d) / reference.d).abs(),
        closed.d
    );
    // Exact regime: 100 × the reference tolerance.
    assert!(((dc - reference.d) / reference.d).abs() < 1e-8);
    assert!(((closed.d - reference.d) / reference.d).abs() < 1e-8);
    assert!(((dp - reference.d) / reference.d).abs() > 1e-2);
}

/// (3.30) as printed is right: its bracket equals the t_tan/t_norm form used by `rates`.
#[test]
fn eq_3_30_as_printed() {
    let theta = PI / 5.0;
    let cap = Cap::new(theta).unwrap();
    for (t, b, v2) in [(1.0, 0.3, 2.0), (0.01, 4.0, 0.0), (0.2, 0.0, 3.0)] {
        let r: f64 = (v2 - b) / (t + b);
        let cf = cap.functions(r).unwrap();
        let printed =
            (t + v2).sqrt() / (1.0 + r).sqrt() * (0.5 * ((t + b) / 4.0 - b) * cf.j - (t + b) / 4.0 * cf.k);
        let ours = (t + b).sqrt() * 0.5 * (b * cf.t_tan + v2 * cf.t_norm);
        // Printed form cancels for R < 0 (K changes sign): tolerance relative to the scale of K.
        let scale = (t + b).sqrt() * (t + b) * cf.k_scale;
        assert!((printed - ours).abs() < 1e-13 * scale, "{printed} {ours}");
    }
}

/// (3.26): X N_iN_jN_k and Y multiplying all three terms. The printed form (Y on the first
/// term only) gives 𝔗_tNt = +cos²ξ/sin²θ instead of −Y cos²ξ/sin²θ; the shear part of M_t then
/// fails the defining integral. Compares the shear response ∂M_t/∂u' (difference of two
/// gradients, reference with the K̂ part included as in the closed form).
#[test]
fn eq_3_26_tensor() {
    let c0 = Case {
        fractions: [1.0, 1.0, 1.0],
        ..base()
    }; // isotropic: ⟨√p cos²ξ⟩ = π√p
    let c1 = Case { shear: 0.01, ..c0 };
    let (cl1, rf1) = c1.compare(&opts()).unwrap();
    let (cl0, rf0) = c0.compare(&opts()).unwrap();
    let d_ref = rf1.m[0] - rf0.m[0];
    let d_closed = cl1.m[0] - cl0.m[0];
    // Printed: replace (a1 − y1) by (a1 + π√p) in the Taylor term: Π c_m σ̄ u' (π√p + y1).
    let wall = BumpyWall::from_theta(c0.theta).unwrap();
    let sb = wall.sigma_bar_over_sigma();
    let bc = BumpyBoundary::new(wall, 0.9, Vibration::isotropic(1.0).unwrap()).unwrap();
    let s = bc.xi_sums(1.0).unwrap();
    let s2 = c0.theta.sin().powi(2);
    let c_m = 2f64.sqrt() / PI.powf(1.5) / s2;
    let pre = 0.5 * 1.9 * 0.3;
    let u = 0.01 / sb; // shear·√T/σ̄
    let p = 2.0f64; // T + b
    let d_printed = d_closed + pre * c_m * sb * u * (PI * p.sqrt() + s.y1);
    println!("(3.26) dM_t: reference {d_ref:.10e}, corrected {d_closed:.10e}, printed {d_printed:.10e}");
    // Second-order allowance relative to dM_t: shear² = 1e-4.
    assert!(((d_closed - d_ref) / d_ref).abs() < 1e-3);
    assert!(((d_printed - d_ref) / d_ref).abs() > 0.1);
}

/// Text after (3.29): as R → 0 the ξ-integral of 𝔗_ijk tends to ½ of that of I_ijk.
#[test]
fn text_after_3_29_half() {
    for theta in [0.2, PI / 6.0, 1.2] {
        let cf = Cap::new(theta).unwrap().functions(0.0).unwrap();
        let s2 = f64::sin(theta).powi(2);
        // NNN: 2π X/s² vs 2π (s² − 2); Ntt: π Y/s² vs 2π(−s²/2).
        let r_nnn = (cf.x / s2) / (s2 - 2.0);
        let r_ntt = (PI * cf.y / s2) / (2.0 * PI * s2 / 2.0);
        assert!(
            (r_nnn - 0.5).abs() < 1e-13 && (r_ntt - 0.5).abs() < 1e-13,
            "{r_nnn} {r_ntt}"
        );
    }
}

/// (3.14) at Φ = 0 and the (1 + e_w)/2 of (4.19): ∫_cap k_N dk = π sin²θ, so M_N = (1+e_w)/2
/// νλT without vibration; (3.23) as printed (no (1 + e_w)/2) is the limit e_w → 1 and is off
/// by 2/(1 + e_w) − 1 at e_w < 1.
#[test]
fn e_w_prefactor() {
    for e_w in [0.5, 0.9, 1.0] {
        let c = Case {
            e_w,
            alpha: 0.0,
            ..base()
        };
        let (cl, rf) = c.compare(&opts()).unwrap();
        let printed = cl.m[1] * 2.0 / (1.0 + e_w);
        let dev_printed = ((printed - rf.m[1]) / rf.m[1]).abs();
        assert!(((cl.m[1] - rf.m[1]) / rf.m[1]).abs() < 1e-9);
        assert!((dev_printed - (2.0 / (1.0 + e_w) - 1.0)).abs() < 1e-9);
        assert!((cl.m[1] - 0.5 * (1.0 + e_w) * 0.3 * c.t).abs() < 1e-15);
        println!("e_w={e_w}: printed (3.23) off by {dev_printed:.4e}");
    }
}

/// The K̂ part of the corrected Maxwellian (3.11) is the M^c term of (3.23): without it the
/// reference misses a first-order shear response, with it the closed form agrees to second
/// order (shear 0.02: allowance 4e-4 relative to |M|).
#[test]
fn khat_part_is_m_c() {
    let c = Case {
        shear: 0.02,
        theta: PI / 3.0,
        ..base()
    };
    let with = c.rows(&opts()).unwrap();
    let without = c
        .rows(&boundary::reference::bumpy::Options {
            khat: false,
            ..opts()
        })
        .unwrap();
    for (a, b) in with.iter().zip(&without) {
        println!(
            "K-hat on/off {}: deviation {:.3e} / {:.3e}",
            a.rate, a.rel_dev, b.rel_dev
        );
    }
    assert!(
        with[0].rel_dev < 4e-4 && without[0].rel_dev > 4e-4 && without[0].rel_dev > 1e4 * with[0].rel_dev
    );
}
