//! Eqs. (4.19)–(4.22) against an independent assembly from the verified rates (3.23),
//! (3.30), (3.31) and the constitutive relations (4.4)–(4.6), (4.13) of the kinetic crate.

use boundary::bumpy::BumpyBoundary;
use boundary::vibration::VibrationStats;
use boundary::{FlowState, Vibration};
use geometry::BumpyWall;
use kinetic::JenkinsRichman;
use std::f64::consts::PI;

struct Setup {
    bc: BumpyBoundary,
    nu: f64,
    w: f64,
    sp: f64,
}

fn setups() -> Vec<Setup> {
    let mut out = Vec::new();
    for (theta, alpha, fr, b12) in [
        (PI / 6.0, 1.0, [1.0, 1.5, 0.5], 0.3),
        (PI / 3.0, 2.0, [2.0, 0.0, 1.0], 0.0),
        (PI / 12.0, 0.0, [1.0, 1.0, 1.0], 0.0),
        (1.5, 1.5, [0.0, 3.0, 0.0], 0.0),
    ] {
        let vib = Vibration::from_statistics(VibrationStats {
            b12,
            ..VibrationStats::diagonal(alpha, fr[0], fr[1], fr[2])
        })
        .unwrap();
        let wall = BumpyWall::from_theta(theta)
            .unwrap()
            .with_sigma_bar_ratio(1.2)
            .unwrap();
        for (nu, w, sp) in [(0.3, 1.1, 0.35), (0.05, 0.4, 0.0), (0.55, 2.0, -0.2)] {
            out.push(Setup {
                bc: BumpyBoundary::new(wall.clone(), 0.85, vib).unwrap(),
                nu,
                w,
                sp,
            });
        }
    }
    out
}

/// Round-off rule: every quantity is a short sum of O(1) terms: 1e3·ε relative to the
/// largest term of the balance.
const TOL: f64 = 1e3 * f64::EPSILON;

/// Assemble: P from (4.4); λ from (4.19); S = (S/P)P; u' from (4.13) and S from (4.5); slip
/// from (4.20); w' from (4.22). Then the rates at that state must satisfy M₂ = P, M₁ = −S and
/// M₁v + F − D = −q with q from (4.6).
#[test]
fn assembled_balances_hold() {
    let closure = JenkinsRichman::default();
    for s in setups() {
        let co = closure.eval(s.nu).unwrap();
        let p = co.pressure(s.w).unwrap();
        let lambda = s.bc.lambda_from_pressure(s.nu, s.w, p).unwrap();
        let du = co.du_dy(s.w, s.sp).unwrap();
        let shear = co.shear_stress(s.w, du).unwrap();
        assert!((shear - s.sp * p).abs() <= TOL * p.abs());
        let v = s.bc.slip_from_tangential_balance(&co, s.w, s.sp).unwrap();
        let wp = s.bc.dw_dy_from_energy_balance(&co, s.w, v, s.sp).unwrap();
        let mut g = [[0.0; 3]; 3];
        g[0][1] = du;
        let flow = FlowState {
            nu: s.nu,
            temperature: s.w * s.w,
            slip: [v, 0.0, 0.0],
            grad_u: Some(g),
        };
        let r = s.bc.rates(&flow, lambda).unwrap();
        let q = co.energy_flux(s.w, wp).unwrap();
        assert!((r.m[1] - p).abs() <= TOL * p, "M_2 {} P {}", r.m[1], p);
        assert!((r.m[0] + shear).abs() <= TOL * p, "M_1 {} -S {}", r.m[0], -shear);
        let lhs = r.m[0] * v + r.f - r.d;
        let scale = (r.m[0] * v).abs() + r.f + r.d + q.abs();
        assert!((lhs + q).abs() <= TOL * scale, "energy {lhs} vs -q {}", -q);
    }
}

/// (4.20) with the printed last factor 2/(1 + e_w)⁴ and (4.22) with the printed leading minus
/// fail the same assembly by O(1) (numbers printed for docs/parts/bumpy.md).
#[test]
fn printed_4_20_and_4_22_fail() {
    let closure = JenkinsRichman::default();
    let s = &setups()[0];
    let co = closure.eval(s.nu).unwrap();
    let p = co.pressure(s.w).unwrap();
    let lambda = s.bc.lambda_from_pressure(s.nu, s.w, p).unwrap();
    let du = co.du_dy(s.w, s.sp).unwrap();
    let shear = s.sp * p;
    let e_w = s.bc.e_w();
    // (4.20): −L v = A₀ + (S/P)N·f with f = 1 (corrected) or 2/(1+e_w)⁴ (printed), so
    // v_printed = v − (f − 1)(S/P)N/L, L = c_m⟨√p t_tan cos²ξ⟩, N the bracket of (4.19).
    let v1 = s.bc.slip_from_tangential_balance(&co, s.w, s.sp).unwrap();
    let f = 2.0 / (1.0 + e_w).powi(4);
    // the stress term alone: −(S/P)N/L; N/L from the normal factor via pressure_per_lambda.
    let n_fac = s.bc.pressure_per_lambda(s.nu, s.w).unwrap() / (0.5 * (1.0 + e_w) * s.nu);
    let mut g = [[0.0; 3]; 3];
    g[0][1] = du;
    let rates_at = |v: f64| {
        s.bc.rates(
            &FlowState {
                nu: s.nu,
                temperature: s.w * s.w,
                slip: [v, 0.0, 0.0],
                grad_u: Some(g),
            },
            lambda,
        )
        .unwrap()
    };
    // L from the slip response of M₁: ∂M₁/∂v / Π.
    let pi_ = 0.5 * (1.0 + e_w) * s.nu * lambda;
    let l = (rates_at(1.0).m[0] - rates_at(0.0).m[0]) / pi_;
    let v_printed = v1 - (f - 1.0) * s.sp * n_fac / l;
    let res_c = (rates_at(v1).m[0] + shear) / p;
    let res_p = (rates_at(v_printed).m[0] + shear) / p;
    println!(
        "(4.20) e_w={e_w}: residual (M_1 + S)/P corrected {res_c:.2e}, printed factor {res_p:.3e}; v {v1:.6} vs {v_printed:.6}"
    );
    assert!(res_c.abs() < TOL && res_p.abs() > 1e-2);
    // (4.22) with the leading minus: w' solves −LHS = RHS; LHS is affine in w', so flipping
    // the sign of LHS amounts to w'_printed with (S/P)v − 2𝓜w'/(𝔽√π) → −((F−D)/P).
    let wp = s.bc.dw_dy_from_energy_balance(&co, s.w, v1, s.sp).unwrap();
    let r = rates_at(v1);
    let fm = co.g_f().value * co.g().value / co.g2_m().value; // 𝔽/𝓜
    let wp_printed = 0.5 * PI.sqrt() * fm * (s.sp * v1 + (r.f - r.d) / p);
    let resid = |wp: f64| (r.m[0] * v1 + r.f - r.d + co.energy_flux(s.w, wp).unwrap()) / (r.f + r.d);
    println!(
        "(4.22): relative energy residual corrected {:.2e}, printed sign {:.3e}; w' {wp:.6} vs {wp_printed:.6}",
        resid(wp),
        resid(wp_printed)
    );
    assert!(resid(wp).abs() < TOL && resid(wp_printed).abs() > 1e-2);
}

/// (4.19) written with R* (4.21) equals the normal component of the verified M (no slip, no
/// gradient: those do not enter M₂ for this flow).
#[test]
fn eq_4_19_matches_m_n() {
    for s in setups() {
        let flow = FlowState::at_rest(s.nu, s.w * s.w);
        let m = s.bc.rates(&flow, 1.0).unwrap().m[1];
        let p = s.bc.pressure_per_lambda(s.nu, s.w).unwrap();
        assert!((m - p).abs() <= TOL * m, "{m} {p}");
    }
}

/// α = 0 is ordinary (no Ω = w/α): finite values, and the slip vanishes on a level bed at
/// rest (S/P = 0, no B₁₂).
#[test]
fn alpha_zero_is_regular() {
    let co = JenkinsRichman::default().eval(0.3).unwrap();
    let bc = BumpyBoundary::new(BumpyWall::from_theta(0.5).unwrap(), 0.9, Vibration::NONE).unwrap();
    assert_eq!(bc.slip_from_tangential_balance(&co, 0.7, 0.0).unwrap(), 0.0);
    let wp = bc.dw_dy_from_energy_balance(&co, 0.7, 0.0, 0.0).unwrap();
    // Without vibration the wall only dissipates: the flux into the wall needs w' > 0.
    assert!(wp > 0.0 && wp.is_finite());
}
