//! Figs 7.6, 7.7: the profiles and velocities of the states along one history (α = 1.5):
//! m_tA = 3, 2.5, …, 0.1 at m_tB = 3, each solved warm from the last.

use super::family::{Curve, M0, R, profile_table, rate_curve, velocity_table};
use super::shape::{profile, tags, velocity};
use super::{Ledger, err, fail, isotropic, model, monotone, scene};
use crate::figures::{Fidelity, FigureError, Table};

/// The hold-ups of A of the states (the text's seven at Full).
fn holdups(fidelity: Fidelity) -> &'static [f64] {
    match fidelity {
        Fidelity::Quick => &[3.0, 1.5, 0.5],
        Fidelity::Full => &[3.0, 2.5, 2.0, 1.5, 1.0, 0.5, 0.1],
    }
}

fn states(id: &'static str, fidelity: Fidelity, ledger: &mut Ledger) -> Result<Vec<Curve>, FigureError> {
    let base = model(id, &scene(R, 0.95, 1.1, isotropic(1.5), M0))?;
    let ms = holdups(fidelity);
    let states = rate_curve(id, &base, ms, ledger)?;
    ms.iter()
        .zip(states)
        .map(|(&m, s)| {
            Ok(Curve {
                tag: format!("m{m}"),
                legend: format!("m_tA = {m}"),
                model: base.with_holdups(m, M0.1).map_err(err(id))?,
                state: s,
            })
        })
        .collect()
}

fn parameters(fidelity: Fidelity) -> Vec<(&'static str, String)> {
    let mut p = vec![
        (
            "m_tA",
            holdups(fidelity)
                .iter()
                .map(f64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        ),
        (
            "along the history",
            "each state solved warm from the last (through intermediate hold-ups where a step fails)".into(),
        ),
        ("r", R.to_string()),
        ("Delta_A", "1.1 (Delta_B = 0.9: B cannot pass)".into()),
        ("alpha", "1.5 (isotropic)".into()),
        ("m_tB", "3".into()),
    ];
    p.extend(super::common_parameters());
    p
}

/// Fig 7.6: ν_A, ν_B, w, ν at m_tA = 3, 2.5, …, 0.1.
pub(super) fn fig7_6(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_6";
    let mut ledger = Ledger::default();
    let curves = states(id, fidelity, &mut ledger)?;
    profile_table(
        id,
        "Profiles along a sieving history",
        &curves,
        parameters(fidelity),
        &ledger,
        fidelity,
    )
}

/// The hold-up of A of a curve tagged `m<m_tA>`.
fn holdup(id: &'static str, tag: &str) -> Result<f64, FigureError> {
    tag.strip_prefix('m')
        .and_then(|m| m.parse().ok())
        .ok_or_else(|| fail(id, format!("tag {tag} names no hold-up")))
}

/// "Initially (at m_tA = 3), the assembly is segregated with a region of small particles A
/// near the sieve, a region of larger particles away from the boundary, and a thin layer of
/// trapped small particles near the free surface. As the particles of species A pass through
/// the sieve, the mass hold-up m_tA and the solid fraction ν_A decrease to zero, and species B
/// rearranges itself until its solid fraction profile takes the familiar shapes seen (in
/// Section 4.4) in monosized assemblies … the temperatures themselves increase everywhere in
/// the remaining assembly": at m_tA = 3 the three layers ([`super::shape::Profile::layered`]);
/// the largest ν_A falls from each state to the next; w rises from each state to the next at
/// every height of both beds; at the last state ν_B rises from the mesh to one maximum inside
/// the bed and falls from it to the free surface.
pub(super) fn check_fig7_6(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_6";
    let tags = tags(t, "nuA_");
    let ps = tags
        .iter()
        .map(|g| profile(id, t, g))
        .collect::<Result<Vec<_>, _>>()?;
    let (Some(first), Some(last)) = (ps.first(), ps.last()) else {
        return Err(fail(id, "no curves".into()));
    };
    if holdup(id, &tags[0])? != 3.0 {
        return Err(fail(id, format!("the first state is {}", tags[0])));
    }
    first.layered().map_err(|e| fail(id, format!("m_tA = 3: {e}")))?;
    let peaks: Vec<f64> = ps
        .iter()
        .map(|p| p.nu_a.iter().fold(0.0, |m: f64, v| m.max(*v)))
        .collect();
    monotone(id, "the largest nu_A along the history", &peaks, false)?;
    for (k, pair) in ps.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        for (i, y) in a.y.iter().enumerate() {
            if let Some(j) = b.y.iter().position(|h| h == y)
                && !(b.w[j] > a.w[i])
            {
                return Err(fail(
                    id,
                    format!(
                        "w at Y = {y} does not rise from {} ({}) to {} ({})",
                        tags[k],
                        a.w[i],
                        tags[k + 1],
                        b.w[j]
                    ),
                ));
            }
        }
    }
    let peak = (0..last.y.len())
        .max_by(|&i, &j| last.nu_b[i].total_cmp(&last.nu_b[j]))
        .unwrap_or(0);
    let rising = last.nu_b[..=peak].windows(2).all(|w| w[1] >= w[0]);
    let falling = last.nu_b[peak..].windows(2).all(|w| w[1] <= w[0]);
    if !(peak > 0 && peak + 1 < last.y.len() && rising && falling) {
        return Err(fail(
            id,
            format!(
                "{}: nu_B is not one hump (peak at Y = {}, rising {rising}, falling {falling})",
                tags[tags.len() - 1],
                last.y[peak]
            ),
        ));
    }
    Ok(())
}

/// Fig 7.7: u_A, u_B at the states of Fig 7.6.
pub(super) fn fig7_7(fidelity: Fidelity) -> Result<Table, FigureError> {
    let id = "fig7_7";
    let mut ledger = Ledger::default();
    let curves = states(id, fidelity, &mut ledger)?;
    velocity_table(
        id,
        "Velocities along a sieving history",
        &curves,
        parameters(fidelity),
        &ledger,
        fidelity,
    )
}

/// "At first, although most of the small particles A move downward, there is a region (in this
/// case between about 6 to 8 particle diameters from the sieve) at which the small particles A
/// actually move away from the sieve … for times after which the mass hold-up m_tA = 1.5 …
/// the small particles move downward everywhere throughout the assembly. The mean velocities
/// u_A of the small particles at the sieve increase as the sieving proceeds … the mean
/// velocities u_B of the larger particles B are downward at all locations at all times … the
/// velocity u_B at the sieve must vanish … at least at the earliest times, … the large particles
/// B move with much higher velocities near the sieve":
/// - m_tA = 3: u_A > 0 at some height 6 ≤ Y ≤ 9; B's fastest (downward) speed is in the lower
///   half of the bed and more than twice |u_A| at its height;
/// - m_tA = 1.5 and 0.1 (where tabulated): u_A < 0 wherever ν_A > 0.01 (not at m_tA = 1, 0.5:
///   caption);
/// - |u_A| at the mesh rises along the history;
/// - every state: u_A < 0 and u_B ≈ 0 at the mesh; u_B < 0 at every height above the mesh for
///   m_tA ≥ 2, wherever ν_B > 0.01 for m_tA ≥ 1.5 (not for m_tA ≤ 1: caption)
///   ([`super::shape::Velocity::falls`]).
pub(super) fn check_fig7_7(t: &Table) -> Result<(), FigureError> {
    let id = "fig7_7";
    let mut at_mesh = Vec::new();
    for tag in tags(t, "uA_") {
        let m = holdup(id, &tag)?;
        let v = velocity(id, t, &tag)?;
        let nu_b_min = if m >= 2.0 {
            0.0
        } else if m >= 1.5 {
            0.01
        } else {
            f64::INFINITY
        };
        v.falls(nu_b_min)
            .map_err(|e| fail(id, format!("m_tA = {m}: {e}")))?;
        at_mesh.push(v.u_a[0].abs());
        let n = v.y.len();
        if m == 3.0 {
            if !(0..n).any(|k| (6.0..=9.0).contains(&v.y[k]) && v.u_a[k] > 0.0) {
                return Err(fail(
                    id,
                    "m_tA = 3: A moves down everywhere in 6 <= Y <= 9".into(),
                ));
            }
            let k = (0..n).min_by(|&i, &j| v.u_b[i].total_cmp(&v.u_b[j])).unwrap_or(0);
            if !(v.y[k] < 0.5 * v.y[n - 1] && v.u_b[k].abs() > 2.0 * v.u_a[k].abs()) {
                return Err(fail(
                    id,
                    format!(
                        "m_tA = 3: B is fastest at Y = {} (of {}): u_B = {}, u_A = {}",
                        v.y[k],
                        v.y[n - 1],
                        v.u_b[k],
                        v.u_a[k]
                    ),
                ));
            }
        }
        if m == 1.5 || m == 0.1 {
            let up: Vec<f64> = (0..n)
                .filter(|&k| v.nu_a[k] > 0.01 && !(v.u_a[k] < 0.0))
                .map(|k| v.y[k])
                .collect();
            if !up.is_empty() {
                return Err(fail(
                    id,
                    format!("m_tA = {m}: u_A >= 0 where nu_A > 0.01, at Y = {up:?}"),
                ));
            }
        }
    }
    monotone(id, "|u_A| at the mesh along the history", &at_mesh, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check of Fig 7.7 fails on a table where B moves up at the mesh state's top, and
    /// where no A rises at m_tA = 3.
    #[test]
    fn the_velocity_check_fails_on_tables_that_contradict_the_text() {
        let Ok(t) = fig7_7(Fidelity::Quick) else {
            panic!("fig7_7 does not compute");
        };
        assert!(check_fig7_7(&t).is_ok());
        let mut up = t.clone();
        let Some(c) = up.column("uB_m3") else {
            panic!("no uB_m3")
        };
        for r in &mut up.rows[3..6] {
            r[c] = r[c].abs();
        }
        assert!(check_fig7_7(&up).is_err());
        let mut down = t.clone();
        let Some(c) = down.column("uA_m3") else {
            panic!("no uA_m3")
        };
        for r in &mut down.rows {
            r[c] = -r[c].abs();
        }
        assert!(check_fig7_7(&down).is_err());
    }
}
