//! What the checks of the sieving figures read off their tables: the curves of a family
//! (found by their column tags), the layers of a profile, the velocities of a state, the
//! histories and the t* levels.

use super::family::T_STAR_COLUMNS;
use super::{column, fail, monotone};
use crate::figures::{FigureError, Table};

/// The tags of the columns named `prefix` + tag, in column order.
pub(super) fn tags(t: &Table, prefix: &str) -> Vec<String> {
    t.columns
        .iter()
        .filter_map(|c| c.strip_prefix(prefix))
        .map(str::to_string)
        .collect()
}

/// The finite points (column 0, `prefix` + `tag`).
pub(super) fn series(
    id: &'static str,
    t: &Table,
    prefix: &str,
    tag: &str,
) -> Result<Vec<(f64, f64)>, FigureError> {
    column(id, t, &format!("{prefix}{tag}"))
}

/// The ordinates of [`series`].
pub(super) fn values(id: &'static str, t: &Table, prefix: &str, tag: &str) -> Result<Vec<f64>, FigureError> {
    Ok(series(id, t, prefix, tag)?.into_iter().map(|p| p.1).collect())
}

/// The largest relative spread (max − min)/min of positive numbers.
pub(super) fn spread(xs: &[f64]) -> f64 {
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(*x), b.max(*x))
    });
    (hi - lo) / lo
}

/// Index of the smallest value (NaN never smallest).
pub(super) fn argmin(xs: &[f64]) -> usize {
    (0..xs.len())
        .min_by(|&i, &j| xs[i].total_cmp(&xs[j]))
        .unwrap_or(0)
}

/// Linear interpolation of the points `c` (ascending abscissae) at `x`, `None` outside them.
pub(super) fn interpolate(c: &[(f64, f64)], x: f64) -> Option<f64> {
    c.windows(2).find(|w| w[0].0 <= x && x <= w[1].0).map(|w| {
        let (a, b) = (w[0], w[1]);
        if b.0 == a.0 {
            a.1
        } else {
            a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
        }
    })
}

/// One state's profiles read off a profile table (the rows inside its bed).
pub(super) struct Profile {
    pub y: Vec<f64>,
    pub nu_a: Vec<f64>,
    pub nu_b: Vec<f64>,
    pub w: Vec<f64>,
}

/// The profile of the curve `tag` of a profile table.
pub(super) fn profile(id: &'static str, t: &Table, tag: &str) -> Result<Profile, FigureError> {
    let cols: Vec<usize> = ["nuA_", "nuB_", "w_"]
        .iter()
        .map(|p| {
            t.column(&format!("{p}{tag}"))
                .ok_or_else(|| fail(id, format!("no column {p}{tag}")))
        })
        .collect::<Result<_, _>>()?;
    let rows: Vec<&Vec<f64>> = t
        .rows
        .iter()
        .filter(|r| cols.iter().all(|&c| r[c].is_finite()))
        .collect();
    if rows.len() < 3 || rows[0][0] != 0.0 {
        return Err(fail(
            id,
            format!("{tag}: {} rows in the bed, from the mesh", rows.len()),
        ));
    }
    Ok(Profile {
        y: rows.iter().map(|r| r[0]).collect(),
        nu_a: rows.iter().map(|r| r[cols[0]]).collect(),
        nu_b: rows.iter().map(|r| r[cols[1]]).collect(),
        w: rows.iter().map(|r| r[cols[2]]).collect(),
    })
}

impl Profile {
    /// The highest tabulated height of the bed.
    pub fn depth(&self) -> f64 {
        self.y.last().copied().unwrap_or(f64::NAN)
    }

    /// The mixture's solid fraction ν = ν_A + ν_B at each height.
    pub fn nu(&self) -> Vec<f64> {
        self.nu_a.iter().zip(&self.nu_b).map(|(a, b)| a + b).collect()
    }

    /// The largest ν of the column.
    pub fn nu_max(&self) -> f64 {
        self.nu().into_iter().fold(0.0, f64::max)
    }

    /// The lowest height at which A's share ν_A/ν falls through `share` (linear interpolation
    /// between rows), if it does.
    pub fn share_falls(&self, share: f64) -> Option<f64> {
        let f: Vec<f64> = self.nu().iter().zip(&self.nu_a).map(|(n, a)| a / n).collect();
        (1..f.len())
            .find(|&k| f[k - 1] >= share && f[k] < share)
            .map(|k| self.y[k - 1] + (self.y[k] - self.y[k - 1]) * (f[k - 1] - share) / (f[k - 1] - f[k]))
    }

    /// The thickness of the transition from the region of A at the mesh to the region of B
    /// above: from where A's share falls through 0.9 to where it falls through 0.1 (infinite
    /// when it never does: no region of B alone).
    pub fn transition(&self) -> f64 {
        match (self.share_falls(0.9), self.share_falls(0.1)) {
            (Some(a), Some(b)) => b - a,
            _ => f64::INFINITY,
        }
    }

    /// The degree of segregation (7.46) corrected, ½∫|ν_A/m_A − ν_B/m_B| dY, by the trapezoidal
    /// rule on the table's heights with m_A, m_B its own integrals of ν_A, ν_B (to about 3e-3 on
    /// the quick grid, 3e-4 on the full one, against the states' D).
    pub fn segregation(&self) -> f64 {
        let trapezoid = |f: &[f64]| -> f64 {
            (1..f.len())
                .map(|k| 0.5 * (f[k - 1] + f[k]) * (self.y[k] - self.y[k - 1]))
                .sum()
        };
        let (ma, mb) = (trapezoid(&self.nu_a), trapezoid(&self.nu_b));
        let d: Vec<f64> = self
            .nu_a
            .iter()
            .zip(&self.nu_b)
            .map(|(a, b)| (a / ma - b / mb).abs())
            .collect();
        0.5 * trapezoid(&d)
    }

    /// The three layers of a segregated bed on a sieve (Figs 7.6, 7.11, 7.16, 7.21, 7.26, 7.31
    /// at m_tA = 3): a region of several diameters at the mesh occupied (to 1 %) by A alone,
    /// ν_A > ν_B up to a region where B dominates, and above it a layer of trapped A (ν_A rises
    /// past 0.05 there) thinner than a quarter of the bed (where ν_A > 0.01). Returns what
    /// fails.
    pub fn layered(&self) -> Result<(), String> {
        let n = self.y.len();
        let b_dominant: Vec<usize> = (0..n).filter(|&k| self.nu_b[k] > self.nu_a[k]).collect();
        let (Some(&lo), Some(&hi)) = (b_dominant.first(), b_dominant.last()) else {
            return Err("no region where B dominates".into());
        };
        let pure = (0..lo)
            .take_while(|&k| self.nu_b[k] <= 0.01 * (self.nu_a[k] + self.nu_b[k]))
            .last()
            .map_or(0.0, |k| self.y[k]);
        if !(pure >= 2.0) {
            return Err(format!(
                "A alone (nu_B <= 1 % of nu) only up to Y = {pure} (B dominates from {})",
                self.y[lo]
            ));
        }
        let top: Vec<usize> = (hi + 1..n).collect();
        let peak = top.iter().map(|&k| self.nu_a[k]).fold(0.0, f64::max);
        let present: Vec<f64> = top
            .iter()
            .filter(|&&k| self.nu_a[k] > 0.01)
            .map(|&k| self.y[k])
            .collect();
        let thickness = match (present.first(), present.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        if !(peak > 0.05 && thickness < 0.25 * self.depth()) {
            return Err(format!(
                "above the region of B (to Y = {}): nu_A peaks at {peak} in a layer {thickness} thick of a bed {} deep",
                self.y[hi],
                self.depth()
            ));
        }
        Ok(())
    }
}

/// The measures of each profile of a family table, in column order: w, ν, ν_A at the mesh,
/// the largest ν, the depth, the top of the region of A alone (A's share of ν falls through
/// 0.9), the thickness of the transition ([`Profile::transition`]) and D from the table
/// ([`Profile::segregation`]).
pub(super) struct Beds {
    pub w0: Vec<f64>,
    pub nu0: Vec<f64>,
    pub nu_a0: Vec<f64>,
    pub nu_max: Vec<f64>,
    pub depth: Vec<f64>,
    pub pure: Vec<f64>,
    pub transition: Vec<f64>,
    pub d: Vec<f64>,
}

/// Every profile of a family table has the three layers ([`Profile::layered`]);
/// returns their measures.
pub(super) fn beds(id: &'static str, t: &Table) -> Result<Beds, FigureError> {
    let mut b = Beds {
        w0: Vec::new(),
        nu0: Vec::new(),
        nu_a0: Vec::new(),
        nu_max: Vec::new(),
        depth: Vec::new(),
        pure: Vec::new(),
        transition: Vec::new(),
        d: Vec::new(),
    };
    for g in tags(t, "nuA_") {
        let p = profile(id, t, &g)?;
        p.layered().map_err(|e| fail(id, format!("{g}: {e}")))?;
        b.w0.push(p.w[0]);
        b.nu0.push(p.nu_a[0] + p.nu_b[0]);
        b.nu_a0.push(p.nu_a[0]);
        b.nu_max.push(p.nu_max());
        b.depth.push(p.depth());
        b.pure.push(p.share_falls(0.9).unwrap_or(f64::NAN));
        b.transition.push(p.transition());
        b.d.push(p.segregation());
    }
    Ok(b)
}

/// One state's velocities read off a velocity table (the rows inside its bed; u_i NaN where the
/// table leaves it out).
pub(super) struct Velocity {
    pub y: Vec<f64>,
    pub u_a: Vec<f64>,
    pub u_b: Vec<f64>,
    pub nu_a: Vec<f64>,
    pub nu_b: Vec<f64>,
}

/// The velocities of the curve `tag` of a velocity table.
pub(super) fn velocity(id: &'static str, t: &Table, tag: &str) -> Result<Velocity, FigureError> {
    let cols: Vec<usize> = ["uA_", "uB_", "nuA_", "nuB_"]
        .iter()
        .map(|p| {
            t.column(&format!("{p}{tag}"))
                .ok_or_else(|| fail(id, format!("no column {p}{tag}")))
        })
        .collect::<Result<_, _>>()?;
    let rows: Vec<&Vec<f64>> = t
        .rows
        .iter()
        .filter(|r| r[cols[0]].is_finite() || r[cols[1]].is_finite())
        .collect();
    if rows.len() < 3 || rows[0][0] != 0.0 {
        return Err(fail(
            id,
            format!("{tag}: {} velocity rows, from the mesh", rows.len()),
        ));
    }
    let col = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    Ok(Velocity {
        y: col(0),
        u_a: col(cols[0]),
        u_b: col(cols[1]),
        nu_a: col(cols[2]),
        nu_b: col(cols[3]),
    })
}

impl Velocity {
    /// The largest |u| of finite values.
    pub fn fastest(u: &[f64]) -> f64 {
        u.iter()
            .filter(|v| v.is_finite())
            .fold(0.0, |m, v| m.max(v.abs()))
    }

    /// The shape every velocity profile of §7.5 shares ("similar to those shown in Figure
    /// 7.7"): A moves down at the mesh, B moves down wherever ν_B exceeds `nu_b_min` above the
    /// mesh, and u_B at the mesh vanishes (B cannot pass) to 1e-4 of B's fastest speed, where
    /// B is present there. Returns what fails.
    pub fn falls(&self, nu_b_min: f64) -> Result<(), String> {
        if !(self.u_a[0] < 0.0) {
            return Err(format!("u_A = {} at the mesh", self.u_a[0]));
        }
        let rising: Vec<f64> = (1..self.y.len())
            .filter(|&k| self.nu_b[k] > nu_b_min && !(self.u_b[k] < 0.0) && !self.u_b[k].is_nan())
            .map(|k| self.y[k])
            .collect();
        if !rising.is_empty() {
            return Err(format!("u_B >= 0 at Y = {rising:?}"));
        }
        let fastest = Self::fastest(&self.u_b);
        if self.u_b[0].is_finite() && !(self.u_b[0].abs() <= 1e-4 * fastest) {
            return Err(format!("u_B = {} at the mesh, fastest B {fastest}", self.u_b[0]));
        }
        Ok(())
    }

    /// The largest upward u_A, 0 where A moves down everywhere.
    pub fn rising_a(&self) -> f64 {
        self.u_a
            .iter()
            .filter(|u| u.is_finite())
            .fold(0.0, |m, u| m.max(*u))
    }

    /// The most negative u_B.
    pub fn falling_b(&self) -> f64 {
        self.u_b
            .iter()
            .filter(|u| u.is_finite())
            .fold(0.0, |m, u| m.min(*u))
    }
}

/// The speeds of the velocity profiles of a family table, in column order: A's downward speed
/// at the mesh, its largest upward speed (0 where A moves down everywhere) and B's largest
/// downward speed.
pub(super) struct Speeds {
    pub down_a: Vec<f64>,
    pub up_a: Vec<f64>,
    pub down_b: Vec<f64>,
}

/// The [`Speeds`] of a family table, after checking that every profile has the shape of Fig 7.7
/// at m_tA = 3 ([`Velocity::falls`] at every height where B is present).
pub(super) fn speeds(id: &'static str, t: &Table) -> Result<Speeds, FigureError> {
    let mut s = Speeds {
        down_a: Vec::new(),
        up_a: Vec::new(),
        down_b: Vec::new(),
    };
    for g in tags(t, "uA_") {
        let v = velocity(id, t, &g)?;
        v.falls(0.0).map_err(|e| fail(id, format!("{g}: {e}")))?;
        s.down_a.push(-v.u_a[0]);
        s.up_a.push(v.rising_a());
        s.down_b.push(-v.falling_b());
    }
    Ok(s)
}

/// The curves of a rate table (ṁ_A against m_tA ascending): for each tag, ṁ_A (and D, where
/// the table has it) at each row, after checking that ṁ_A falls as the hold-up falls ("the flow rates decrease with
/// decreasing mass hold-up").
pub(super) struct Rates {
    pub m: Vec<f64>,
    pub m_dot: Vec<Vec<f64>>,
    pub d: Vec<Vec<f64>>,
}

pub(super) fn rates(id: &'static str, t: &Table) -> Result<Rates, FigureError> {
    let tags = tags(t, "m_dotA_");
    let mut r = Rates {
        m: t.values("m_tA"),
        m_dot: Vec::new(),
        d: Vec::new(),
    };
    for tag in &tags {
        let c = values(id, t, "m_dotA_", tag)?;
        monotone(id, &format!("m_dot_A of {tag} against m_tA"), &c, true)?;
        r.m_dot.push(c);
        if t.column(&format!("D_{tag}")).is_some() {
            r.d.push(values(id, t, "D_", tag)?);
        }
    }
    if r.m_dot.len() < 2 || r.m_dot.iter().any(|c| c.len() != r.m.len()) {
        return Err(fail(
            id,
            format!("{} curves of {} rows", r.m_dot.len(), r.m.len()),
        ));
    }
    Ok(r)
}

impl Rates {
    /// ṁ_A of every curve at row `i`.
    pub fn row(&self, i: usize) -> Vec<f64> {
        self.m_dot.iter().map(|c| c[i]).collect()
    }

    /// D of every curve at row `i`.
    pub fn d_row(&self, i: usize) -> Vec<f64> {
        self.d.iter().map(|c| c[i]).collect()
    }
}

/// A history read off a table: its (t, m_tA, ṁ_A) points.
pub(super) type History = Vec<(f64, f64, f64)>;

/// The histories of a history table (columns `mA_<tag>`, `m_dotA_<tag>`): each drains
/// monotonically at a falling rate; returns each as its (t, m_tA, ṁ_A) points.
pub(super) fn histories(id: &'static str, t: &Table) -> Result<Vec<History>, FigureError> {
    let mut out = Vec::new();
    for tag in tags(t, "mA_") {
        let m = series(id, t, "mA_", &tag)?;
        let r = series(id, t, "m_dotA_", &tag)?;
        monotone(
            id,
            &format!("mA_{tag}"),
            &m.iter().map(|p| p.1).collect::<Vec<_>>(),
            false,
        )?;
        monotone(
            id,
            &format!("m_dotA_{tag}"),
            &r.iter().map(|p| p.1).collect::<Vec<_>>(),
            false,
        )?;
        if m.len() != r.len() || m[0] != (0.0, 3.0) {
            return Err(fail(id, format!("history {tag} does not start at (0, 3)")));
        }
        out.push(m.iter().zip(&r).map(|(a, b)| (a.0, a.1, b.1)).collect());
    }
    if out.len() < 2 {
        return Err(fail(id, format!("{} histories", out.len())));
    }
    Ok(out)
}

/// The end time (m_tA = 0.1) of a history.
pub(super) fn end(h: &[(f64, f64, f64)]) -> f64 {
    h.last().map_or(f64::NAN, |p| p.0)
}

/// The columns of a t* table: the abscissae and, for each level (2.5, …, 0.5, then 0.1), its
/// times; each row's times rise as the level falls.
pub(super) fn t_star(id: &'static str, t: &Table) -> Result<(Vec<f64>, Vec<Vec<f64>>), FigureError> {
    let levels: Vec<Vec<f64>> = T_STAR_COLUMNS.iter().map(|c| t.values(c)).collect();
    let xs: Vec<f64> = t.rows.iter().map(|r| r[0]).collect();
    if xs.len() < 3 || levels.iter().any(|l| l.len() != xs.len()) {
        return Err(fail(id, format!("{} rows of t*", xs.len())));
    }
    for (i, x) in xs.iter().enumerate() {
        let row: Vec<f64> = levels.iter().map(|l| l[i]).collect();
        monotone(id, &format!("t* down the levels at {x}"), &row, true)?;
    }
    Ok((xs, levels))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bed of A at the mesh (Y < 4), B above (4 ≤ Y < 8) and, if `trapped`, a layer of A
    /// at the top (8 ≤ Y ≤ 9).
    fn bed(trapped: bool) -> Profile {
        let y: Vec<f64> = (0..=90).map(|k| 0.1 * f64::from(k)).collect();
        let a = |h: f64| {
            if h < 4.0 || (trapped && h >= 8.0) {
                0.3
            } else {
                0.001
            }
        };
        let b = |h: f64| {
            if (4.0..8.0).contains(&h) || (!trapped && h >= 8.0) {
                0.5
            } else {
                0.0
            }
        };
        Profile {
            nu_a: y.iter().map(|&h| a(h)).collect(),
            nu_b: y.iter().map(|&h| b(h)).collect(),
            w: vec![1.0; y.len()],
            y,
        }
    }

    #[test]
    fn a_bed_without_its_trapped_layer_is_not_layered() {
        assert!(bed(true).layered().is_ok());
        assert!(bed(false).layered().is_err());
        let p = bed(true);
        // A's share falls through 0.9 and 0.1 within one step at Y = 4: a sharp transition.
        assert!(p.transition() < 0.1);
        assert!(p.segregation() > 0.9);
    }

    #[test]
    fn rising_b_or_a_moving_b_at_the_mesh_fails_the_shape_of_fig_7_7() {
        let v = |u_b0: f64, u_b2: f64| Velocity {
            y: vec![0.0, 1.0, 2.0],
            u_a: vec![-1e-2, -5e-3, 1e-3],
            u_b: vec![u_b0, -2e-2, u_b2],
            nu_a: vec![0.3, 0.3, 0.1],
            nu_b: vec![1e-5, 1e-3, 0.5],
        };
        assert!(v(0.0, -1e-3).falls(0.0).is_ok());
        assert!(v(0.0, 1e-3).falls(0.0).is_err());
        assert!(v(0.0, 1e-3).falls(0.6).is_ok());
        assert!(v(1e-3, -1e-3).falls(0.0).is_err());
    }
}
