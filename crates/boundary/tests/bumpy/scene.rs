//! Scene-dependent assembly: the closed-form paths agree with the ξ-quadrature path, the
//! description lists what is evaluated, and the rules behave as documented.

use boundary::bumpy::BumpyBoundary;
use boundary::vibration::VibrationStats;
use boundary::{FlowState, Vibration};
use geometry::BumpyWall;
use geometry::quad::{Preset, Rule};

fn flow() -> FlowState {
    FlowState {
        nu: 0.3,
        temperature: 0.8,
        slip: [0.05, 0.0, -0.02],
        grad_u: Some([[0.01, 0.03, 0.0], [0.005, -0.01, 0.0], [0.0, 0.02, 0.0]]),
    }
}

fn close(a: &boundary::bumpy::Rates, b: &boundary::bumpy::Rates, tol: f64) {
    let sc = a.m.iter().map(|x| x.abs()).sum::<f64>();
    for i in 0..3 {
        assert!(
            (a.m[i] - b.m[i]).abs() <= tol * sc,
            "M_{i}: {} {}",
            a.m[i],
            b.m[i]
        );
    }
    assert!(
        (a.f - b.f).abs() <= tol * a.f.abs().max(1e-300),
        "F {} {}",
        a.f,
        b.f
    );
    assert!((a.d - b.d).abs() <= tol * a.d.abs(), "D {} {}", a.d, b.d);
}

/// The isotropic and axisymmetric closed forms equal the adaptive ξ-quadrature of a B a
/// relative 1e-13 away (the rates are smooth in B: 1e-13 perturbation plus 1e-12 quadrature).
#[test]
fn closed_paths_match_quadrature() {
    let wall = BumpyWall::from_theta(0.7).unwrap();
    let accurate = Rule::preset(Preset::Accurate);
    for fr in [[1.0, 1.0, 1.0], [0.5, 2.0, 0.5], [1.5, 0.0, 1.5]] {
        let vib = Vibration::from_statistics(VibrationStats::diagonal(1.3, fr[0], fr[1], fr[2])).unwrap();
        let mut b = *vib.b();
        b[2][2] *= 1.0 + 1e-13;
        let pert = Vibration::from_matrix(b).unwrap();
        let closed = BumpyBoundary::new(wall.clone(), 0.8, vib).unwrap();
        let quad = BumpyBoundary::with_rule(wall.clone(), 0.8, pert, accurate).unwrap();
        let gl = BumpyBoundary::new(wall.clone(), 0.8, pert).unwrap();
        let (a, q, g) = (
            closed.rates(&flow(), 1.3).unwrap(),
            quad.rates(&flow(), 1.3).unwrap(),
            gl.rates(&flow(), 1.3).unwrap(),
        );
        close(&a, &q, 1e-11);
        close(&a, &g, 1e-11);
    }
}

/// Default GL order against the adaptive rule on an anisotropic B: within the 1e-10 the order
/// was chosen for.
#[test]
fn default_order_meets_its_accuracy() {
    let wall = BumpyWall::from_theta(1.2).unwrap();
    let vib = Vibration::from_statistics(VibrationStats {
        b12: 0.2,
        ..VibrationStats::diagonal(2.0, 2.0, 0.5, 0.5)
    })
    .unwrap();
    let gl = BumpyBoundary::new(wall.clone(), 0.9, vib).unwrap();
    let ad = BumpyBoundary::with_preset(wall, 0.9, vib, Preset::Accurate).unwrap();
    for t in [0.01, 1.0, 100.0] {
        let f = FlowState {
            temperature: t,
            ..flow()
        };
        close(&gl.rates(&f, 1.0).unwrap(), &ad.rates(&f, 1.0).unwrap(), 1e-10);
    }
}

#[test]
fn describe_lists_terms() {
    let wall = BumpyWall::from_theta(0.5).unwrap();
    let iso = BumpyBoundary::new(wall.clone(), 0.9, Vibration::isotropic(1.0).unwrap()).unwrap();
    let d = iso.describe_for(&FlowState::at_rest(0.3, 1.0));
    let text = d.to_string();
    assert!(text.contains("closed form (isotropic"), "{text}");
    assert!(d.omitted.iter().any(|(n, _)| n.contains("velocity-gradient")));
    assert!(d.omitted.iter().any(|(n, _)| n.contains("slip")));
    assert!(d.omitted.iter().any(|(n, _)| n.contains("tangential vibration")));
    let vib = Vibration::from_statistics(VibrationStats {
        b12: 0.1,
        ..VibrationStats::diagonal(1.0, 1.0, 1.5, 0.5)
    })
    .unwrap();
    let an = BumpyBoundary::new(wall.clone(), 1.0, vib).unwrap();
    let d = an.describe();
    let text = d.to_string();
    let xi = format!(
        "midpoint (Gauss-Chebyshev in cos 2xi) N = {}",
        boundary::bumpy::DEFAULT_XI_ORDER
    );
    assert!(text.contains(&xi), "{text}");
    assert!(text.contains("M^c") && text.contains("(3.26)"), "{text}");
    assert!(d.omitted.iter().any(|(n, _)| n.contains("dissipation")));
    let none = BumpyBoundary::new(wall, 0.9, Vibration::NONE).unwrap();
    assert!(
        none.describe()
            .omitted
            .iter()
            .any(|(n, _)| n.contains("supply F"))
    );
}

/// No allocation or branch surprises: without slip and gradient the rates do not depend on
/// a gradient of zeros, and B₁₃ does not enter M.
#[test]
fn zero_gradient_and_b13() {
    let wall = BumpyWall::from_theta(0.9).unwrap();
    let vib = Vibration::from_statistics(VibrationStats {
        b13: 0.3,
        ..VibrationStats::diagonal(1.0, 1.2, 1.0, 0.8)
    })
    .unwrap();
    let vib0 = Vibration::from_statistics(VibrationStats::diagonal(1.0, 1.2, 1.0, 0.8)).unwrap();
    let a = BumpyBoundary::new(wall.clone(), 0.9, vib).unwrap();
    let b = BumpyBoundary::new(wall, 0.9, vib0).unwrap();
    let f0 = FlowState::at_rest(0.3, 1.0);
    let f1 = FlowState {
        grad_u: Some([[0.0; 3]; 3]),
        ..f0
    };
    assert_eq!(a.rates(&f0, 1.0).unwrap(), a.rates(&f1, 1.0).unwrap());
    assert_eq!(a.rates(&f0, 1.0).unwrap(), b.rates(&f0, 1.0).unwrap());
}
