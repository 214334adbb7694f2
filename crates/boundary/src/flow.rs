//! The flow's mean fields at the boundary, as the transfer rates need them.

use crate::BoundaryError;

/// Mean fields of the flow next to the boundary, evaluated at the contact reference point
/// (x + σ̄N for a bumpy wall, eq. (3.23); x + σ_i N/2 at a sieve, eq. (5.33)).
///
/// Units: velocities in any unit a (e.g. √(σg)), temperature T in a² (per unit mass; at a sieve
/// pass T/m_i), lengths in flow-particle diameters σ (so ∂u_k/∂x_j is in a/σ), and densities as
/// solid fractions ν (ρ = ρ_p ν): every rate is then in units of ρ_p times a power of a.
/// The components use the (t, N, τ) = (1, 2, 3) frame of eq. (3.18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowState {
    /// Solid fraction ν ≥ 0 (of the species, at a sieve).
    pub nu: f64,
    /// Granular temperature T > 0 per unit mass (T/m_i at a sieve), units a².
    pub temperature: f64,
    /// Slip velocity v = U − u (t, N, τ), eq. (3.3)/(5.12).
    pub slip: [f64; 3],
    /// Velocity gradient, `grad_u[k][j]` = ∂u_k/∂x_j in a/σ; `None` when the flow has none.
    pub grad_u: Option<[[f64; 3]; 3]>,
}

impl FlowState {
    /// A flow at rest relative to the boundary, without velocity gradients.
    pub fn at_rest(nu: f64, temperature: f64) -> Self {
        Self {
            nu,
            temperature,
            slip: [0.0; 3],
            grad_u: None,
        }
    }

    /// Checks every field: ν ∈ [0, 1), T ∈ (0, 1e150], slip and gradient finite with |·| ≤ 1e150.
    pub fn validate(&self) -> Result<(), BoundaryError> {
        let bad = |name, value, range| Err(BoundaryError::OutOfRange { name, value, range });
        if !(self.nu.is_finite() && (0.0..1.0).contains(&self.nu)) {
            return bad("nu", self.nu, "[0, 1)");
        }
        if !(self.temperature.is_finite() && self.temperature > 0.0 && self.temperature <= 1e150) {
            return bad("T", self.temperature, "(0, 1e150]");
        }
        const SLIP: [&str; 3] = ["v_1", "v_2", "v_3"];
        for (i, v) in self.slip.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= 1e150) {
                return bad(SLIP[i], *v, "[-1e150, 1e150]");
            }
        }
        if let Some(g) = &self.grad_u {
            for row in g {
                for v in row {
                    if !(v.is_finite() && v.abs() <= 1e150) {
                        return bad("du_k/dx_j", *v, "[-1e150, 1e150]");
                    }
                }
            }
        }
        Ok(())
    }

    /// True when a non-zero velocity gradient is present.
    pub fn has_gradient(&self) -> bool {
        self.grad_u.is_some_and(|g| g.iter().flatten().any(|v| *v != 0.0))
    }
}
