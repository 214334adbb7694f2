//! Boundary vibration statistics, §3.3: the second moment **B** of the boundary's velocity
//! fluctuations in the (t, N, τ) = (1, 2, 3) frame, eq. (3.18).
//!
//! Units: **B** is stored in the units of the flow temperature T (a velocity squared). With the
//! scaling of Chapters 4 and 6 (a = √(σg)), B/(σg) = α²·[[V_t², b12, b13], [b12, V_n², b23],
//! [b13, b23, V_τ²]]. Every transfer rate is written in T and these dimensional components, so
//! α = 0 (no vibration, Figs 4.6-4.9) is an ordinary value and nothing divides by α.

use crate::BoundaryError;

/// Relative tolerance on V_t² + V_n² + V_τ² = 3, eq. (3.41), and on the symmetry of a given B.
pub const SUM_TOLERANCE: f64 = 1e-9;

/// Second moment of the boundary fluctuation velocity, eq. (3.18), validated positive semidefinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vibration {
    b: [[f64; 3]; 3],
}

/// Statistical description of a vibration, §3.3: α (3.39), the energy fractions (3.40) and the
/// off-diagonal ratios b_ij = B_ij/V² (as b12 after (4.20)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VibrationStats {
    /// α = V/√(σg) ≥ 0, eq. (3.39).
    pub alpha: f64,
    /// V_t² = B₁₁/V², in [0, 3].
    pub vt2: f64,
    /// V_n² = B₂₂/V², in [0, 3].
    pub vn2: f64,
    /// V_τ² = B₃₃/V², in [0, 3].
    pub vtau2: f64,
    /// b12 = B₁₂/V² (t–N).
    pub b12: f64,
    /// b13 = B₁₃/V² (t–τ).
    pub b13: f64,
    /// b23 = B₂₃/V² (N–τ).
    pub b23: f64,
}

impl VibrationStats {
    /// Diagonal vibration with the given fractions (off-diagonals zero).
    pub fn diagonal(alpha: f64, vt2: f64, vn2: f64, vtau2: f64) -> Self {
        Self {
            alpha,
            vt2,
            vn2,
            vtau2,
            b12: 0.0,
            b13: 0.0,
            b23: 0.0,
        }
    }
}

/// Harmonic motion of one axis, eq. (3.33): ẋ_i = A_i n_i ω sin(n_i ω t + ζ_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicAxis {
    /// Amplitude A_i ≥ 0 (a length).
    pub amplitude: f64,
    /// Integer multiple n_i ≥ 1 of the base frequency.
    pub multiple: u32,
    /// Phase ζ_i (radians).
    pub phase: f64,
}

/// Deterministic harmonic vibration on the t, N and τ axes, eqs. (3.33), (3.34), (3.39).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Axes in the order t, N, τ.
    pub axes: [HarmonicAxis; 3],
    /// Base angular frequency ω > 0.
    pub omega: f64,
    /// Flow-particle diameter σ > 0 (same length unit as the amplitudes).
    pub sigma: f64,
    /// Gravitational acceleration g > 0 (consistent units).
    pub g: f64,
}

fn finite(name: &'static str, value: f64) -> Result<f64, BoundaryError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BoundaryError::OutOfRange {
            name,
            value,
            range: "finite",
        })
    }
}

fn in_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    range: &'static str,
) -> Result<f64, BoundaryError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(BoundaryError::OutOfRange { name, value, range })
    }
}

impl Vibration {
    /// No vibration: B = 0 (α = 0).
    pub const NONE: Vibration = Vibration { b: [[0.0; 3]; 3] };

    /// Isotropic vibration of strength α: V_t² = V_n² = V_τ² = 1.
    pub fn isotropic(alpha: f64) -> Result<Self, BoundaryError> {
        Self::from_statistics(VibrationStats::diagonal(alpha, 1.0, 1.0, 1.0))
    }

    /// From the statistical description of §3.3; B/(σg) = α² [[V_t², b12, b13], …].
    ///
    /// # Domain
    /// α ∈ [0, 1e150]; each V² ∈ [0, 3] with V_t² + V_n² + V_τ² = 3 (relative tolerance
    /// [`SUM_TOLERANCE`]), eq. (3.41); b_ij finite with B positive semidefinite.
    pub fn from_statistics(s: VibrationStats) -> Result<Self, BoundaryError> {
        let alpha = in_range("alpha", s.alpha, 0.0, 1e150, "[0, 1e150]")?;
        let vt2 = in_range("V_t^2", s.vt2, 0.0, 3.0, "[0, 3]")?;
        let vn2 = in_range("V_n^2", s.vn2, 0.0, 3.0, "[0, 3]")?;
        let vtau2 = in_range("V_tau^2", s.vtau2, 0.0, 3.0, "[0, 3]")?;
        let sum = vt2 + vn2 + vtau2;
        if (sum - 3.0).abs() > 3.0 * SUM_TOLERANCE {
            return Err(BoundaryError::FractionSum { sum });
        }
        let b12 = finite("b12", s.b12)?;
        let b13 = finite("b13", s.b13)?;
        let b23 = finite("b23", s.b23)?;
        let a2 = alpha * alpha;
        let b = [
            [a2 * vt2, a2 * b12, a2 * b13],
            [a2 * b12, a2 * vn2, a2 * b23],
            [a2 * b13, a2 * b23, a2 * vtau2],
        ];
        // Check positive semidefiniteness on the fractions, so α = 0 does not hide a bad b_ij.
        check_psd(&[[vt2, b12, b13], [b12, vn2, b23], [b13, b23, vtau2]])?;
        Ok(Self { b })
    }

    /// From harmonic motion per axis, eqs. (3.33)-(3.34): B_ij = ½ A_i A_j n_i n_j ω² cos(ζ_i − ζ_j)
    /// when n_i = n_j and 0 otherwise, scaled by σg so that α follows (3.39).
    pub fn from_harmonic(h: Harmonic) -> Result<Self, BoundaryError> {
        let omega = in_range("omega", h.omega, f64::MIN_POSITIVE, 1e150, "(0, 1e150]")?;
        let sigma = in_range("sigma", h.sigma, f64::MIN_POSITIVE, 1e150, "(0, 1e150]")?;
        let g = in_range("g", h.g, f64::MIN_POSITIVE, 1e150, "(0, 1e150]")?;
        const AMP: [&str; 3] = ["A_1", "A_2", "A_3"];
        const PHASE: [&str; 3] = ["zeta_1", "zeta_2", "zeta_3"];
        let mut amp = [0.0; 3];
        for (i, ax) in h.axes.iter().enumerate() {
            amp[i] = in_range(AMP[i], ax.amplitude, 0.0, 1e150, "[0, 1e150]")?;
            finite(PHASE[i], ax.phase)?;
            if ax.multiple == 0 {
                return Err(BoundaryError::OutOfRange {
                    name: "n_i",
                    value: 0.0,
                    range: "integers >= 1",
                });
            }
        }
        let mut b = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let (ai, aj) = (&h.axes[i], &h.axes[j]);
                if ai.multiple == aj.multiple {
                    // Scale each factor by √(σg) first so the product cannot overflow needlessly.
                    let vi = amp[i] * f64::from(ai.multiple) * omega / (sigma * g).sqrt();
                    let vj = amp[j] * f64::from(aj.multiple) * omega / (sigma * g).sqrt();
                    b[i][j] = 0.5 * vi * vj * (ai.phase - aj.phase).cos();
                }
            }
        }
        Self::from_matrix(b)
    }

    /// From a symmetric positive semidefinite B in the units of T (eq. (3.18) ordering t, N, τ).
    pub fn from_matrix(b: [[f64; 3]; 3]) -> Result<Self, BoundaryError> {
        const NAMES: [[&str; 3]; 3] = [
            ["B11", "B12", "B13"],
            ["B21", "B22", "B23"],
            ["B31", "B32", "B33"],
        ];
        for i in 0..3 {
            for j in 0..3 {
                in_range(NAMES[i][j], b[i][j], -1e300, 1e300, "[-1e300, 1e300]")?;
            }
        }
        let scale = b[0][0].abs() + b[1][1].abs() + b[2][2].abs();
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if (b[i][j] - b[j][i]).abs() > SUM_TOLERANCE * scale.max(f64::MIN_POSITIVE) {
                return Err(BoundaryError::NotSymmetric { i: i + 1, j: j + 1 });
            }
        }
        let mut s = b;
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            let m = 0.5 * (b[i][j] + b[j][i]);
            s[i][j] = m;
            s[j][i] = m;
        }
        check_psd(&s)?;
        Ok(Self { b: s })
    }

    /// The matrix B (units of T), ordering t, N, τ.
    pub fn b(&self) -> &[[f64; 3]; 3] {
        &self.b
    }

    /// tr B = 3V², eq. (3.38).
    pub fn trace(&self) -> f64 {
        self.b[0][0] + self.b[1][1] + self.b[2][2]
    }

    /// α = V/√(σg) = √(tr B/3) in the scaled units, eq. (3.39).
    pub fn alpha(&self) -> f64 {
        (self.trace() / 3.0).sqrt()
    }

    /// Energy fractions (V_t², V_n², V_τ²), eq. (3.40); `None` without vibration.
    pub fn fractions(&self) -> Option<[f64; 3]> {
        let v2 = self.trace() / 3.0;
        (v2 > 0.0).then(|| [self.b[0][0] / v2, self.b[1][1] / v2, self.b[2][2] / v2])
    }

    /// Ω = w/α, the scaled temperature of §4.2 — an output only; `None` when α = 0.
    pub fn omega_of(&self, w: f64) -> Option<f64> {
        let a = self.alpha();
        (a > 0.0).then(|| w / a)
    }

    /// True when B is a multiple of the identity (including B = 0): the closed forms with R = 0 apply.
    pub fn is_isotropic(&self) -> bool {
        let b = &self.b;
        b[0][1] == 0.0 && b[0][2] == 0.0 && b[1][2] == 0.0 && b[0][0] == b[1][1] && b[1][1] == b[2][2]
    }

    /// True when some off-diagonal component is non-zero.
    pub fn has_off_diagonal(&self) -> bool {
        self.b[0][1] != 0.0 || self.b[0][2] != 0.0 || self.b[1][2] != 0.0
    }
}

/// Sylvester-type test with a round-off allowance: all principal minors ≥ −tol.
fn check_psd(m: &[[f64; 3]; 3]) -> Result<(), BoundaryError> {
    let scale = m[0][0]
        .abs()
        .max(m[1][1].abs())
        .max(m[2][2].abs())
        .max(f64::MIN_POSITIVE);
    let n = [
        [m[0][0] / scale, m[0][1] / scale, m[0][2] / scale],
        [m[1][0] / scale, m[1][1] / scale, m[1][2] / scale],
        [m[2][0] / scale, m[2][1] / scale, m[2][2] / scale],
    ];
    let tol = 64.0 * f64::EPSILON;
    let d1 = [n[0][0], n[1][1], n[2][2]];
    let d2 = [
        n[0][0] * n[1][1] - n[0][1] * n[1][0],
        n[0][0] * n[2][2] - n[0][2] * n[2][0],
        n[1][1] * n[2][2] - n[1][2] * n[2][1],
    ];
    let d3 = n[0][0] * (n[1][1] * n[2][2] - n[1][2] * n[2][1])
        - n[0][1] * (n[1][0] * n[2][2] - n[1][2] * n[2][0])
        + n[0][2] * (n[1][0] * n[2][1] - n[1][1] * n[2][0]);
    let min = d1.iter().chain(d2.iter()).copied().fold(d3, f64::min);
    if min < -tol || !min.is_finite() {
        return Err(BoundaryError::NotPositiveSemidefinite {
            min_minor: min * scale,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_round_trip_and_validation() {
        let v = Vibration::from_statistics(VibrationStats {
            alpha: 2.0,
            vt2: 1.5,
            vn2: 1.0,
            vtau2: 0.5,
            b12: 0.3,
            b13: 0.0,
            b23: 0.0,
        })
        .unwrap();
        assert!((v.alpha() - 2.0).abs() < 1e-15);
        let f = v.fractions().unwrap();
        assert!((f[0] - 1.5).abs() < 1e-15 && (f[1] - 1.0).abs() < 1e-15);
        assert_eq!(v.b()[0][1], 4.0 * 0.3);
        assert!(matches!(
            Vibration::from_statistics(VibrationStats::diagonal(1.0, 1.0, 1.0, 1.1)),
            Err(BoundaryError::FractionSum { .. })
        ));
        // |b12| > √(V_t² V_n²) is not a second moment.
        let bad = VibrationStats {
            b12: 1.3,
            ..VibrationStats::diagonal(1.0, 1.5, 1.0, 0.5)
        };
        assert!(matches!(
            Vibration::from_statistics(bad),
            Err(BoundaryError::NotPositiveSemidefinite { .. })
        ));
        // …even at α = 0.
        let bad0 = VibrationStats { alpha: 0.0, ..bad };
        assert!(Vibration::from_statistics(bad0).is_err());
        assert!(Vibration::isotropic(0.0).unwrap().is_isotropic());
        assert_eq!(Vibration::isotropic(0.0).unwrap().fractions(), None);
        assert!(matches!(
            Vibration::isotropic(f64::NAN),
            Err(BoundaryError::OutOfRange { name: "alpha", .. })
        ));
    }

    #[test]
    fn harmonic_matches_time_average() {
        // B_ij is the time average of ẋ_i ẋ_j over the longest period, eq. (3.34).
        let h = Harmonic {
            axes: [
                HarmonicAxis {
                    amplitude: 0.7,
                    multiple: 1,
                    phase: 0.4,
                },
                HarmonicAxis {
                    amplitude: 1.1,
                    multiple: 1,
                    phase: -0.3,
                },
                HarmonicAxis {
                    amplitude: 0.5,
                    multiple: 2,
                    phase: 1.0,
                },
            ],
            omega: 3.0,
            sigma: 1.0,
            g: 1.0,
        };
        let v = Vibration::from_harmonic(h).unwrap();
        let n = 20_000;
        let period = 2.0 * std::f64::consts::PI / h.omega;
        let mut avg = [[0.0; 3]; 3];
        for s in 0..n {
            let t = period * (s as f64 + 0.5) / n as f64;
            let xd: Vec<f64> = h
                .axes
                .iter()
                .map(|a| {
                    let w = f64::from(a.multiple) * h.omega;
                    a.amplitude * w * (w * t + a.phase).sin()
                })
                .collect();
            for i in 0..3 {
                for j in 0..3 {
                    avg[i][j] += xd[i] * xd[j] / n as f64;
                }
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                // Midpoint rule on a trigonometric polynomial is exact up to round-off.
                assert!((avg[i][j] - v.b()[i][j]).abs() < 1e-12, "{i}{j}");
            }
        }
        // α from (3.39): √(Σ A_i² ω_i²)/√(6σg).
        let s: f64 = h
            .axes
            .iter()
            .map(|a| (a.amplitude * f64::from(a.multiple) * h.omega).powi(2))
            .sum();
        assert!((v.alpha() - (s / 6.0).sqrt()).abs() < 1e-14);
    }

    /// Eq. (3.37) by eliminating t from (3.35)-(3.36): with X₁′ = (X₁ − X₂)/√2 and
    /// X₂′ = (X₁ + X₂)/√2 the trajectory is X₁′²/(2 sin²(ζ/2)) + X₂′²/(2 cos²(ζ/2)) = 1 (the
    /// printed form lacks the squares), and in-phase motion (ζ = 0) runs along X₂′, not X₁′.
    #[test]
    fn trajectory_ellipse_3_37() {
        let s2 = std::f64::consts::FRAC_1_SQRT_2;
        for zeta in [0.3f64, 1.0, 2.0, 2.8] {
            let (sh, ch) = ((zeta / 2.0).sin(), (zeta / 2.0).cos());
            let mut printed_max: f64 = 0.0;
            for k in 0..64 {
                let wt = 2.0 * std::f64::consts::PI * k as f64 / 64.0;
                let (x1, x2) = ((wt + zeta).cos(), wt.cos());
                let (p1, p2) = (s2 * (x1 - x2), s2 * (x1 + x2));
                let corrected = p1 * p1 / (2.0 * sh * sh) + p2 * p2 / (2.0 * ch * ch);
                assert!((corrected - 1.0).abs() < 1e-13, "zeta = {zeta}: {corrected}");
                printed_max = printed_max.max((p1 / (2.0 * sh * sh) + p2 / (2.0 * ch * ch) - 1.0).abs());
            }
            assert!(
                printed_max > 0.5,
                "the printed (3.37) should fail; max residual {printed_max}"
            );
        }
        // ζ = 0: X₁ = X₂, so X₁′ = 0 and the motion is along X₂′.
        let (x1, x2) = (0.37f64, 0.37f64);
        assert_eq!(s2 * (x1 - x2), 0.0);
    }
}
