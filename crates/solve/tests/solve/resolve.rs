//! What the scan of `all_roots` cannot see at its own spacing and fidelity (issue 9): a pair of
//! close roots inside one grid interval, a residual below the scan's error, a root next to
//! the edge of the evaluable domain, and two brackets refined to one root. Each test also
//! turns the mechanism off and shows the root is then missed (or doubled), so that it tests
//! the mechanism and not the scan.

use solve::root::{RootConfig, ScanConfig};
use solve::shooting::{Fidelity, Ladder, Shooting, ShootingConfig, all_roots};

/// r(x) = `full(x)` at full fidelity, `full(x) + scan(x)` at scan fidelity (and half of it at
/// an intermediate one); an error where `evaluable(x)` is false; the shot is x itself.
struct Perturbed<F, S, D> {
    full: F,
    scan: S,
    evaluable: D,
}

impl<F: Fn(f64) -> f64, S: Fn(f64) -> f64, D: Fn(f64) -> bool> Shooting for Perturbed<F, S, D> {
    type Error = String;
    type Shot = f64;

    fn value(&self, x: f64, fidelity: Fidelity) -> Result<f64, String> {
        if !(self.evaluable)(x) {
            return Err(format!("not evaluable at {x}"));
        }
        let k = match fidelity {
            Fidelity::Scan => 1.0,
            Fidelity::Intermediate(_) => 0.5,
            Fidelity::Full => 0.0,
        };
        Ok((self.full)(x) + k * (self.scan)(x))
    }

    fn shot(&self, x: f64) -> Result<(f64, f64), String> {
        Ok((self.value(x, Fidelity::Full)?, x))
    }
}

/// 40 points on [0.5, 5] (spacing 0.115), the first pass every 4th.
fn config() -> ShootingConfig {
    ShootingConfig::new(
        (0.5, 5.0),
        ScanConfig {
            points: 40,
            stride: 4,
            log: false,
            bend: 0.5,
        },
        RootConfig::default(),
        Some(Ladder {
            scan_rtol: 1e-4,
            rtol: 1e-10,
        }),
    )
}

fn roots(p: &impl Shooting<Shot = f64, Error = String>, cfg: &ShootingConfig) -> Vec<f64> {
    all_roots(p, cfg, Ok)
        .unwrap()
        .accepted
        .iter()
        .map(|f| f.x)
        .collect()
}

/// The roots found agree with the expected ones to the rule: 1e-8 (the full rtol 1e-10 with
/// a margin for the secant's a-posteriori error estimate).
fn assert_roots(found: &[f64], expected: &[f64]) {
    assert_eq!(
        found.len(),
        expected.len(),
        "found {found:?}, expected {expected:?}"
    );
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).abs() < 1e-8, "found {found:?}, expected {expected:?}");
    }
}

#[test]
fn a_pair_of_roots_inside_one_grid_interval_is_found_by_searching_the_dip() {
    // Roots 2.00 and 2.06, both inside one fine interval (0.115): every sample is positive.
    let p = Perturbed {
        full: |x: f64| (x - 2.0) * (x - 2.06),
        scan: |x: f64| 1e-6 * x.sin(),
        evaluable: |_| true,
    };
    let cfg = config();
    assert_roots(&roots(&p, &cfg), &[2.0, 2.06]);
    let off = ShootingConfig {
        dip_evaluations: 0,
        ..cfg
    };
    assert!(roots(&p, &off).is_empty(), "the scan alone sees no sign change");
}

#[test]
fn a_dip_shallower_than_the_scan_error_is_decided_at_full_fidelity() {
    // The pair's dip (depth 9e-4) is hidden by a scan error of +2e-3 there: at scan fidelity
    // the residual never changes sign.
    let p = Perturbed {
        full: |x: f64| (x - 2.0) * (x - 2.06),
        scan: |_| 2e-3,
        evaluable: |_| true,
    };
    let all = all_roots(&p, &config(), Ok).unwrap();
    let found: Vec<f64> = all.accepted.iter().map(|f| f.x).collect();
    assert_roots(&found, &[2.0, 2.06]);
    assert!(all.resolution.dips >= 1);
}

#[test]
fn a_residual_below_the_scan_error_is_rescanned_at_full_fidelity() {
    // r = 1e-6 (3 - x) at full fidelity; the scan adds an error of 1e-3 whose sign changes
    // at multiples of pi/3, so the scan's sign changes are all noise.
    let p = Perturbed {
        full: |x: f64| 1e-6 * (3.0 - x),
        scan: |x: f64| 1e-3 * (3.0 * x).sin(),
        evaluable: |_| true,
    };
    let all = all_roots(&p, &config(), Ok).unwrap();
    let found: Vec<f64> = all.accepted.iter().map(|f| f.x).collect();
    assert_roots(&found, &[3.0]);
    assert!(!all.resolution.rescanned.is_empty(), "{:?}", all.resolution);
}

#[test]
fn a_root_next_to_the_edge_of_the_evaluable_domain_is_found_by_bisecting_the_edge() {
    // The last evaluable grid point is 2.96 (r < 0), the next 3.08 is not evaluable.
    let p = Perturbed {
        full: |x: f64| x - 2.99,
        scan: |_| 0.0,
        evaluable: |x| x < 3.0,
    };
    let cfg = config();
    assert_roots(&roots(&p, &cfg), &[2.99]);
    let off = ShootingConfig {
        edge_evaluations: 0,
        ..cfg
    };
    assert!(roots(&p, &off).is_empty(), "the scan alone sees no sign change");
}

#[test]
fn two_brackets_refined_to_one_root_give_one_root() {
    // At scan fidelity r = (x − 3)((x − 3)²/h² − 1) with h = 0.15, which also vanishes at
    // 3 ± h, one grid interval away on each side; the brackets there refine to 3 at full
    // fidelity (their Brent fall-back widens them by grid spacings).
    let h2 = 0.15 * 0.15;
    let p = Perturbed {
        full: |x: f64| x - 3.0,
        scan: move |x: f64| (x - 3.0) * ((x - 3.0).powi(2) / h2 - 2.0),
        evaluable: |_| true,
    };
    let cfg = config();
    let all = all_roots(&p, &cfg, Ok).unwrap();
    let found: Vec<f64> = all.accepted.iter().map(|f| f.x).collect();
    assert_roots(&found, &[3.0]);
    // Three scan brackets (near 2.85, 3, 3.15), one root: two merged into it.
    assert_eq!(all.resolution.merged, 2, "{:?}", all.resolution);
}

#[test]
fn new_settings_out_of_range_are_refused() {
    type Set = fn(&mut ShootingConfig);
    let cases: [(&str, Set); 4] = [
        ("edge_evaluations", |c| c.edge_evaluations = 65),
        ("dip_evaluations", |c| c.dip_evaluations = 1001),
        ("trust_factor", |c| c.trust_factor = 0.5),
        ("tail_fraction", |c| c.tail_fraction = 1.5),
    ];
    for (name, set) in cases {
        let mut c = config();
        set(&mut c);
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    let mut c = config();
    c.merge_rel_tol = 1e-2;
    assert!(c.validate().unwrap_err().to_string().contains("merge_rel_tol"));
}

/// An error with two kinds, as an application's failures have (columns that pack, columns
/// that do not reach the hold-up).
#[derive(Debug)]
enum Regime {
    Below,
    Above,
}

/// r = x − 3.01, evaluable only on the island (2.99, 3.03), narrower than the grid spacing,
/// between failures of kind `Below` and `Above`.
struct Island;

impl Shooting for Island {
    type Error = Regime;
    type Shot = f64;

    fn value(&self, x: f64, _: Fidelity) -> Result<f64, Regime> {
        if x <= 2.99 {
            Err(Regime::Below)
        } else if x >= 3.03 {
            Err(Regime::Above)
        } else {
            Ok(x - 3.01)
        }
    }

    fn shot(&self, x: f64) -> Result<(f64, f64), Regime> {
        Ok((self.value(x, Fidelity::Full)?, x))
    }
}

#[test]
fn an_island_between_two_kinds_of_failure_is_found() {
    let cfg = config();
    let all = all_roots(&Island, &cfg, Ok).unwrap();
    let found: Vec<f64> = all.accepted.iter().map(|f| f.x).collect();
    assert_roots(&found, &[3.01]);
    let off = ShootingConfig {
        edge_evaluations: 0,
        ..cfg
    };
    let none = all_roots(&Island, &off, Ok).unwrap();
    assert!(none.accepted.is_empty() && none.evaluated().next().is_none());
}
