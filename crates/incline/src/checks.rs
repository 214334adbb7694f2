//! Physics checks of a steady solution: the global energy balance and the mass hold-up.
//!
//! # Global energy balance, from eq. (4.3)
//! Integrating q' + Su' − Γ = 0 over the column from the base (Y = 0) to the free surface
//! (Y = Y_s), where q = 0 because H = 0 (4.16):
//!
//! −q(0) + ∫₀^{Y_s} S u' dY = ∫₀^{Y_s} Γ dY.
//!
//! At the base, the energy balance (3.3) gives −q(0) = Q·N = M·v + F − D: the energy that
//! enters through the base, evaluated here **independently** of (4.22), from the rates
//! (3.23), (3.30), (3.31) of `BumpyBoundary::rates` with λ from (4.19). The work of gravity,
//! by parts with S' = −ν sin φ (4.1), is ∫S u' dY = ṁ sin φ + S(0)v − S(Y_s)u_top (the last
//! term is the tiny free-surface stress of ν_top). [`energy_balance`] evaluates every term
//! both ways: the integrals carried by the ODE and an independent composite Gauss–Legendre
//! quadrature of the dense output.

use boundary::bumpy::Rates;
use geometry::quad::GaussLegendre;
use serde::Serialize;

use crate::InclineError;
use crate::model::Model;
use crate::solution::Solution;

/// Gauss–Legendre points per accepted step in the quadrature checks (the dense output is a
/// quartic per step, so 5 points integrate it to round-off).
const GL_POINTS: usize = 5;

/// The terms of the global energy balance of one solution (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// F − D + M₁v at the base from the rates (3.23), (3.30), (3.31), λ from (4.19).
    pub base_supply: f64,
    /// −q(0) = −2𝓜Pw'/(𝔽√π) with the integrated w' at the base, eq. (4.6).
    pub base_flux: f64,
    /// ∫S u' dY carried by the ODE.
    pub gravity_work: f64,
    /// ṁ sin φ + S(0)v − S(Y_s)u_top (the same by parts).
    pub gravity_work_by_parts: f64,
    /// ∫Γ dY carried by the ODE, eq. (4.7).
    pub dissipation: f64,
    /// ∫Γ dY by composite Gauss–Legendre on the dense output.
    pub dissipation_quadrature: f64,
    /// (base_supply + gravity_work − dissipation)/scale, scale = the gross throughput
    /// |F| + |D| + |M₁v| + |gravity_work| + |dissipation|.
    pub relative_residual: f64,
    /// (M₁ + S(0))/P(0): the tangential balance (4.20) checked with the rates.
    pub tangential_residual: f64,
    /// (M₂ − P(0))/P(0): the normal balance (4.19).
    pub normal_residual: f64,
    /// The rates at the base.
    #[serde(skip)]
    pub rates: Rates,
}

/// The mass hold-up of one solution by two routes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassCheck {
    /// The prescribed m_t (or, with w_top prescribed, the computed one).
    pub target: f64,
    /// ∫ν dY carried by the ODE to the base.
    pub integrated: f64,
    /// ∫ν dY by composite Gauss–Legendre on the dense output.
    pub quadrature: f64,
}

/// Composite Gauss–Legendre of g(z, state) over the accepted steps of a solution's trajectory
/// from the free surface to the base.
fn column_quadrature(
    sol: &Solution,
    mut g: impl FnMut(&[f64; crate::model::N_STATE]) -> Result<f64, InclineError>,
) -> Result<f64, InclineError> {
    let gl = GaussLegendre::new(GL_POINTS)?;
    let traj = &sol.shot().trajectory;
    let zb = sol.base.depth;
    let mut total = 0.0;
    let mut err = None;
    for pair in traj.xs.windows(2) {
        let (a, b) = (pair[0], pair[1].min(zb));
        if b <= a {
            continue;
        }
        total += gl.integrate(a, b, |z| match traj.at(z).map(|s| g(&s)) {
            Some(Ok(v)) => v,
            Some(Err(e)) => {
                err.get_or_insert(e);
                f64::NAN
            }
            None => f64::NAN,
        });
        if pair[1] >= zb {
            break;
        }
    }
    if let Some(e) = err {
        return Err(e);
    }
    if !total.is_finite() {
        return Err(InclineError::OutOfRange {
            key: "quadrature",
            value: total,
            range: "finite",
        });
    }
    Ok(total)
}

/// The base supply F − D + M₁v from the rates, the rates, P(0) and the closure at the base.
fn base_supply(
    model: &Model,
    sol: &Solution,
) -> Result<(f64, Rates, f64, kinetic::Coefficients), InclineError> {
    let base = &sol.base;
    let (flow, co) = model.base_flow(base)?;
    let p0 = co.pressure(base.w)?;
    let lambda = model.boundary().lambda_from_pressure(base.nu, base.w, p0)?;
    let rates = model.boundary().rates(&flow, lambda)?;
    Ok((rates.f - rates.d + rates.m[0] * base.slip, rates, p0, co))
}

/// The scale of the global energy balance: the gross energy throughput
/// |F| + |D| + |M₁v| + |∫Su' dY| + |∫Γ dY|, every term that enters or leaves, not their net.
/// In the elastic limit (e → 1, Γ → 0, on a bed with no gravity work) the net supply
/// F − D + M₁v itself tends to zero, and a residual scaled by it would reject the true flow;
/// the gross throughput stays finite wherever the base vibrates or the flow moves.
fn energy_scale(rates: &Rates, slip: f64, gravity_work: f64, dissipation: f64) -> f64 {
    (rates.f.abs() + rates.d.abs() + (rates.m[0] * slip).abs() + gravity_work.abs() + dissipation.abs())
        .max(f64::MIN_POSITIVE)
}

/// The relative residual of the global energy balance alone (module docs),
/// (F − D + M₁v + ∫Su' dY − ∫Γ dY)/scale (the gross throughput, `energy_scale`) with the
/// integrals the ODE carries: the cheap test [`Model::solve`] applies to every solution it
/// returns (see `solver.checks.energy_tolerance`).
///
/// # Errors
/// Closure or boundary errors at the base state.
pub fn energy_residual(model: &Model, sol: &Solution) -> Result<f64, InclineError> {
    let (supply, rates, ..) = base_supply(model, sol)?;
    let yb = sol.base.y;
    let scale = energy_scale(&rates, sol.base.slip, yb[7], yb[6]);
    Ok((supply + yb[7] - yb[6]) / scale)
}

/// The global energy balance of a solution (module docs).
///
/// # Errors
/// Closure or boundary errors at the base state.
pub fn energy_balance(model: &Model, sol: &Solution) -> Result<EnergyBalance, InclineError> {
    let base = &sol.base;
    let (base_supply, rates, p0, co) = base_supply(model, sol)?;
    let (sin_phi, _, tan_phi) = model.trig();
    let s0 = tan_phi * p0;
    let base_flux = -co.energy_flux(base.w, base.w * base.h)?;
    let yb = base.y;
    let gravity_work = yb[7];
    // Free-surface stress S = tan φ·P(ν_top, w_top).
    let top = sol.shot().trajectory.ys.first().copied().unwrap_or(yb);
    let (nu_t, w_t, _) = model.fields(&top);
    let s_top = tan_phi * model.closure().eval(nu_t)?.pressure(w_t)?;
    let sc = &sol.scalars;
    let gravity_work_by_parts = sc.m_dot * sin_phi + s0 * base.slip - s_top * sc.u_top;
    let dissipation = yb[6];
    let e = model.restitution();
    let closure = *model.closure();
    let dissipation_quadrature = column_quadrature(sol, |s| {
        let (nu, w, _) = model.fields(s);
        Ok(closure.eval(nu)?.dissipation(w, e)?)
    })?;
    let scale = energy_scale(&rates, base.slip, gravity_work, dissipation);
    Ok(EnergyBalance {
        base_supply,
        base_flux,
        gravity_work,
        gravity_work_by_parts,
        dissipation,
        dissipation_quadrature,
        relative_residual: (base_supply + gravity_work - dissipation) / scale,
        tangential_residual: (rates.m[0] + s0) / p0,
        normal_residual: (rates.m[1] - p0) / p0,
        rates,
    })
}

/// The mass hold-up of a solution by the ODE and by quadrature of the dense output.
///
/// # Errors
/// Only if the dense output is unavailable on the column (not expected).
pub fn mass_holdup(model: &Model, sol: &Solution) -> Result<MassCheck, InclineError> {
    let target = match model.target() {
        crate::scene::Target::Holdup(m) => m,
        crate::scene::Target::TopTemperature { .. } => sol.scalars.m_t,
    };
    let quadrature = column_quadrature(sol, |s| Ok(model.fields(s).0))?;
    Ok(MassCheck {
        target,
        integrated: sol.base.y[3],
        quadrature,
    })
}
