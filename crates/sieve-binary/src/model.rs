//! The quasi-steady column of a binary mixture (§7.1, §7.3) and its conditions at the mesh
//! (§7.2).
//!
//! # The column
//! The mixture's momentum balance (7.2), Fick's law (7.3) and the energy balance (7.18) with
//! (7.19)–(7.21), integrated from the free surface down in the depth z = β − Y until the
//! column holds m_tA + m_tB, in the coordinate s = ln P as in the monosized crate: by
//! hydrostatics (7.2), P = P_top + m with m the hold-up above, so dz/ds = P/ν, and the column
//! ends at s = ln(P_top + m_tA + m_tB). The temperature is not a state: T = P/Z(n_A, n_B) with
//! Z = P/T of (7.7), which the slopes keep consistent ((7.8) is the derivative of P = ZT). The
//! state is
//!
//! | component | variable | why |
//! |---|---|---|
//! | ln n_A | log number density of A | a segregated column holds regions nearly free of one species: ln n_i keeps its relative accuracy there, and its slope is finite as n_i → 0 (`kinetic::BinaryCoefficients::log_slopes`) |
//! | ln n_B | log number density of B | as for A |
//! | Q | the energy flux, (7.19) | 0 at the free surface (7.27); dQ/dz = Γ (7.18) |
//! | z | the depth | β at the end |
//! | m_A | ∫ν_A dz, the hold-up of A above | its value at the end is the second condition (7.24) |
//!
//! # The free surface and the two unknowns
//! P and Q vanish only at infinite height (§7.3); the column starts where the mixture's ν is
//! `flow.nu_top` (a dilute top, as in the monosized crate), Q = 0, with two unknowns: the
//! temperature w_top = √T_top and the composition φ = ln(ν_B/ν_A) there. The text fixes P_top
//! = 1e-4 and shoots on n_A, n_B; this is the same two-parameter family.
//!
//! # The mesh
//! At the bottom of the column (the mesh plane Y = 0, the reading of the monosized crate), the
//! momentum balance (7.28) corrected determines the common shielding factor λ_A = λ_B (§7.3:
//! the species are close in size), and the energy balance (7.34) corrected is the first
//! residual; the second is the hold-up of A, m_A(end)/m_tA − 1 (that of B then holds by
//! hydrostatics). The rates are `boundary::sieve::binary`'s (the verified Chapter 5 kernel).

use boundary::Vibration;
use boundary::sieve::DEFAULT_RULE;
use boundary::sieve::binary::{Binary, BinaryRates};
use kinetic::{BinaryCoefficients, JenkinsMancini};
use solve::ode::{Method, OdeConfig, OdeSystem, Trajectory, integrate, integrate_to_end};

use crate::BinaryError;
use crate::scene::Scene;

/// Number of state components of the column.
pub const N_STATE: usize = 5;

/// The column stops as packed where the mixture's ν exceeds this. The contact values of (7.6)
/// diverge only at ν = 1, not at random close packing (about 0.64): the theory's cold dense
/// layers reach ν ≈ 0.9 (Fig 7.3's scene), which the closure allows and real spheres do not
/// ([`crate::QuasiSteady::nu_max`] reports how dense a state is).
pub const NU_GUARD: f64 = 0.9;
/// The column stops as running away hot where T exceeds this many times 1 + tr B (in
/// m_A gσ_A): with a collisional conductivity only (7.20), k ∝ n² → 0 as the hot base dilutes,
/// T' = −Q/k grows without bound, and the column has a singularity at a finite depth.
const T_GUARD: f64 = 1e4;
/// The column stops as diluted where ν falls below this fraction of ν_top.
const DILUTION_FACTOR: f64 = 1e-3;
/// The most steps of one refined shot: a column takes 50–300 at rtol 1e-9.
const MAX_STEPS: usize = 3_000;
/// The most steps of one scan shot (rtol 1e-4): 20–60 for a column that holds the hold-ups.
/// The columns that need more approach the ultra-dense or runaway edges and fail anyway; at
/// 1000 they made the first scan of Fig 7.8's cold solve take 4.9 ms, at 300 1.8 ms.
const MAX_SCAN_STEPS: usize = 300;
/// The scan's relative tolerance (the sign of the residual needs few digits).
pub(crate) const SCAN_RTOL: f64 = 1e-4;

/// How a shot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// It holds the hold-ups (the column's end).
    Target,
    /// ν reached [`NU_GUARD`].
    Packing,
    /// ν fell below 1e-3 ν_top.
    Diluted,
    /// T exceeded 1e4(1 + tr B): the hot base runs away (the collisional conductivity
    /// vanishes with the density).
    Runaway,
    /// The depth limit ([`Model::max_depth`]).
    DepthLimit,
}

impl StopReason {
    fn describe(self) -> &'static str {
        match self {
            StopReason::Target => "held the hold-ups",
            StopReason::Packing => "packed (nu = 0.9)",
            StopReason::Runaway => {
                "ran away hot (T above 1e4 (1 + tr B): a collisional conductivity vanishes with the density)"
            }
            StopReason::Diluted => "diluted",
            StopReason::DepthLimit => "reached the depth limit",
        }
    }
}

/// One shot: the trajectory from the free surface and how it ended.
#[derive(Debug, Clone)]
pub struct Shot {
    /// The trajectory in s = ln P with the state [ln n_A, ln n_B, Q, z, m_A] (module docs).
    pub trajectory: Trajectory<N_STATE>,
    /// P at the free surface (the hold-up above s is e^s − P_top).
    pub surface_pressure: f64,
    /// How it ended.
    pub stop: StopReason,
    /// The free-surface unknowns (w_top, φ = ln(ν_B/ν_A)).
    pub top: [f64; 2],
}

impl Shot {
    /// The depth at which the shot ended.
    #[must_use]
    pub fn end_depth(&self) -> f64 {
        self.trajectory.ys.last().map_or(0.0, |y| y[3])
    }
}

/// The state at the bottom of a column that holds the hold-ups, and the mesh's balances there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseState {
    /// The height β of the free surface above the mesh.
    pub depth: f64,
    /// (n_A, n_B) at the mesh.
    pub n: [f64; 2],
    /// T at the mesh.
    pub temperature: f64,
    /// P at the mesh (hydrostatics: P_top + m_tA + m_tB).
    pub pressure: f64,
    /// Q at the mesh from the column (= ∫Γ dY).
    pub energy_flux: f64,
    /// The hold-up of A in the column.
    pub holdup_a: f64,
    /// λ_A = λ_B from the momentum balance (7.28) corrected.
    pub lambda: f64,
    /// The mesh's rates at the base (ṁ_i of (7.41) in `rates.species[i].mass_flux`).
    pub rates: BinaryRates,
    /// The residuals: energy (Q from the column − Q from (7.34), relative to the gross energy
    /// throughput) and the hold-up of A, ln(m_A/m_tA) (nearly linear in φ: m_A spans decades
    /// over the compositions searched).
    pub residuals: [f64; 2],
}

/// The column ODE in s = ln P.
struct Column<'a> {
    model: &'a Model,
}

impl Column<'_> {
    fn state(&self, s: f64, y: &[f64; N_STATE]) -> Result<(BinaryCoefficients, f64), BinaryError> {
        let c = self.model.closure.eval(y[0].exp(), y[1].exp())?;
        let t = s.exp() / c.pressure_factor();
        Ok((c, t))
    }
}

impl OdeSystem<N_STATE> for Column<'_> {
    type Error = BinaryError;

    /// The hold-up of A is controlled relative to the smaller of 1 and m_tA.
    fn atol_scales(&self) -> [f64; N_STATE] {
        let m = self.model.scene.flow;
        [1.0, 1.0, 1.0, 1.0, m.m_ta.min(1.0)]
    }

    /// A trial stage past ν = 1 (where the closure is undefined) is a step too long.
    fn stage_error_rejects_step(&self, e: &BinaryError) -> bool {
        matches!(e, BinaryError::Kinetic(_))
    }

    fn rhs(&self, s: f64, y: &[f64; N_STATE]) -> Result<[f64; N_STATE], BinaryError> {
        let p = s.exp();
        let (c, t) = self.state(s, y)?;
        let k = c.conductivity(t)?;
        // (7.19): T' = −Q/k (Y upward); the slopes are in Y.
        let dt_dy = -y[2] / k;
        let [la, lb] = c.log_slopes(t, dt_dy)?;
        let gamma = c.dissipation(t)?;
        // dz/ds = P/ν (hydrostatics, dP/dz = ν); d/dz = −d/dY; dQ/dz = Γ (7.18).
        let dz_ds = p / c.solid_fraction();
        let nu_a = c.solid_fractions()[0];
        Ok([-la * dz_ds, -lb * dz_ds, gamma * dz_ds, dz_ds, nu_a * dz_ds])
    }
}

/// Solver settings actually used (recorded in every result).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverRecord {
    /// The preset.
    pub preset: crate::scene::PresetName,
    /// The relative (and absolute) tolerance of the refined shots.
    pub rtol: f64,
    /// The ODE settings of the refined shots.
    pub ode: OdeConfig,
    /// The ODE settings of the scan shots.
    pub scan_ode: OdeConfig,
    /// The w_top range searched.
    pub w_range: (f64, f64),
    /// The largest |φ| at the free surface searched.
    pub ln_ratio_max: f64,
    /// tr B/(gσ_A), the vibration's scale of temperature (0: no vibration).
    pub trace_b: f64,
    /// Largest relative residual of hydrostatics and of the hold-ups of an accepted state.
    pub check_tolerance: f64,
}

/// A validated binary scene with its closure and mesh rates.
#[derive(Debug, Clone)]
pub struct Model {
    scene: Scene,
    closure: JenkinsMancini,
    sieve: Binary,
    delta_a: f64,
    /// tr B/(gσ_A), the vibration's scale of temperature.
    trace_b: f64,
    record: SolverRecord,
}

impl Model {
    /// Validates the scene and assembles the model.
    ///
    /// # Errors
    /// The scene's errors ([`Scene::validate`], the vibration's [`BinaryError::Vibration`]),
    /// the closure's and the mesh rates'.
    pub fn new(scene: &Scene) -> Result<Self, BinaryError> {
        scene.validate()?;
        let m = &scene.material;
        let [e_aa, e_ab, e_bb, e_aw, e_bw] = m.restitutions();
        let closure = JenkinsMancini::new(m.r, e_aa, e_ab, e_bb)?;
        let vibration: Vibration = scene.vibration.to_vibration()?;
        let delta_a = scene.mesh.delta_a(m.r)?;
        let trace_b = vibration.trace();
        let sieve = Binary::new(delta_a, delta_a, m.r, [e_aw, e_bw], vibration, DEFAULT_RULE)?;
        let s = &scene.solver;
        let rtol = s.rtol.unwrap_or(s.preset.rtol());
        let cfg = |method: fn(f64) -> Method, rtol: f64| OdeConfig { method: method(rtol) };
        // A column takes 50-300 steps; one that needs thousands is approaching a singularity
        // of the theory (a runaway or an ultra-dense layer) and fails either way: the step
        // limit stops it early.
        let ode = cfg(
            |rtol| Method::Dop853 {
                rtol,
                atol: rtol,
                initial_step: None,
                max_steps: MAX_STEPS,
            },
            rtol,
        );
        let scan_ode = cfg(
            |rtol| Method::DormandPrince {
                rtol,
                atol: rtol,
                initial_step: None,
                max_steps: MAX_SCAN_STEPS,
            },
            SCAN_RTOL.max(rtol),
        );
        Ok(Model {
            scene: scene.clone(),
            closure,
            sieve,
            delta_a,
            trace_b,
            record: SolverRecord {
                preset: s.preset,
                rtol,
                ode,
                scan_ode,
                w_range: (s.w_top_min, s.w_top_max),
                ln_ratio_max: s.ln_ratio_max,
                trace_b,
                check_tolerance: s.check_tolerance,
            },
        })
    }

    /// The same model with the refined shots at relative tolerance `rtol` (at most the scan's).
    #[must_use]
    pub(crate) fn with_rtol(&self, rtol: f64) -> Self {
        let mut m = self.clone();
        m.record.rtol = rtol;
        m.record.ode = m.record.ode.with_rtol(rtol);
        m
    }

    /// The same model at other hold-ups.
    ///
    /// # Errors
    /// [`BinaryError::OutOfRange`] naming `flow.m_ta` or `flow.m_tb`.
    pub fn with_holdups(&self, m_ta: f64, m_tb: f64) -> Result<Self, BinaryError> {
        let mut scene = self.scene.clone();
        scene.flow.m_ta = m_ta;
        scene.flow.m_tb = m_tb;
        scene.validate()?;
        Ok(Model {
            scene,
            ..self.clone()
        })
    }

    /// The same model at hold-ups a history passes on its way to its end: any positive, finite
    /// hold-ups, below the scene's range too (the march's trial stages overshoot an end level
    /// of 1e-4 by a fraction of a step).
    pub(crate) fn with_holdups_in_history(&self, m_ta: f64, m_tb: f64) -> Result<Self, BinaryError> {
        for (key, v) in [("flow.m_ta", m_ta), ("flow.m_tb", m_tb)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(BinaryError::OutOfRange {
                    key,
                    value: v,
                    range: "(0, 100] along a history",
                });
            }
        }
        let mut scene = self.scene.clone();
        scene.flow.m_ta = m_ta;
        scene.flow.m_tb = m_tb;
        Ok(Model {
            scene,
            ..self.clone()
        })
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The closure (§7.1).
    #[must_use]
    pub fn closure(&self) -> &JenkinsMancini {
        &self.closure
    }

    /// The mesh rates (§7.2).
    #[must_use]
    pub fn sieve(&self) -> &Binary {
        &self.sieve
    }

    /// Δ_A = S/σ_A.
    #[must_use]
    pub fn delta_a(&self) -> f64 {
        self.delta_a
    }

    /// The solver settings in use.
    #[must_use]
    pub fn record(&self) -> &SolverRecord {
        &self.record
    }

    /// (ln n_A, ln n_B) at the free surface for composition φ = ln(ν_B/ν_A) there, at ν_top.
    fn top_densities(&self, phi: f64) -> [f64; 2] {
        let ln_nu = self.scene.flow.nu_top.ln();
        // ln(1 + e^φ) without overflow.
        let softplus = phi.max(0.0) + (-phi.abs()).exp().ln_1p();
        let r3 = self.scene.material.r.powi(3);
        [ln_nu - softplus, ln_nu + phi - softplus - r3.ln()]
    }

    /// The largest depth integrated: 100 times the depth an isothermal column at T_top needs,
    /// as in the monosized crate.
    #[must_use]
    pub fn max_depth(&self, w_top: f64) -> f64 {
        let f = &self.scene.flow;
        let (w2, m) = (w_top * w_top, f.m_ta + f.m_tb);
        // The heavier species sets the scale height T/(m g); the lighter is lighter.
        let r3 = self.scene.material.r.powi(3).max(1.0);
        100.0 * (w2 * (1.0 + r3 * m / (f.nu_top * w2)).ln() + m / NU_GUARD + 1.0)
    }

    /// Integrates from the free surface at (w_top, φ) down to the total hold-up, or to a stop;
    /// `store` keeps the dense trajectory (profiles), else only the end point.
    ///
    /// # Errors
    /// [`BinaryError::OutOfRange`] (`w_top`, `phi`), closure and solver errors.
    pub fn shoot(&self, w_top: f64, phi: f64, ode: &OdeConfig, store: bool) -> Result<Shot, BinaryError> {
        if !(w_top.is_finite() && w_top > 0.0) {
            return Err(BinaryError::OutOfRange {
                key: "w_top",
                value: w_top,
                range: "(0, inf)",
            });
        }
        if !(phi.is_finite() && phi.abs() <= 700.0) {
            return Err(BinaryError::OutOfRange {
                key: "phi = ln(nu_B/nu_A) at the free surface",
                value: phi,
                range: "[-700, 700]",
            });
        }
        let f = &self.scene.flow;
        let [la, lb] = self.top_densities(phi);
        let c = self.closure.eval(la.exp(), lb.exp())?;
        let p_top = c.pressure(w_top * w_top)?;
        if !(p_top.is_finite() && p_top > 0.0) {
            return Err(BinaryError::OutOfRange {
                key: "w_top",
                value: w_top,
                range: "a free-surface pressure that is finite and > 0",
            });
        }
        let (s_top, s_end) = (p_top.ln(), (p_top + f.m_ta + f.m_tb).ln());
        let y0 = [la, lb, 0.0, 0.0, 0.0];
        let system = Column { model: self };
        let r3 = self.scene.material.r.powi(3);
        let nu_low = DILUTION_FACTOR * f.nu_top;
        let z_max = self.max_depth(w_top);
        let nu = |y: &[f64; N_STATE]| y[0].exp() + r3 * y[1].exp();
        let ln_t_max = (T_GUARD * (1.0 + self.trace_b)).ln();
        let ln_t = |s: f64, y: &[f64; N_STATE]| {
            self.closure
                .eval(y[0].exp(), y[1].exp())
                .map_or(f64::NEG_INFINITY, |c| s - c.pressure_factor().ln())
        };
        let guards = |s: f64, y: &[f64; N_STATE]| {
            [
                NU_GUARD - nu(y),
                nu(y) - nu_low,
                ln_t_max - ln_t(s, y),
                z_max - y[3],
            ]
        };
        let event = |s: f64, y: &[f64; N_STATE]| {
            let g = guards(s, y);
            g[0].min(g[1] / nu_low).min(g[2]).min(g[3])
        };
        let run = if store { integrate } else { integrate_to_end };
        let trajectory = run(&system, s_top, y0, s_end, ode, Some(&event))?;
        let stop = match trajectory.event {
            Some((s, y)) => {
                let mut g = guards(s, &y);
                g[1] /= nu_low;
                let k = (0..4).min_by(|&a, &b| g[a].total_cmp(&g[b])).unwrap_or(0);
                [
                    StopReason::Packing,
                    StopReason::Diluted,
                    StopReason::Runaway,
                    StopReason::DepthLimit,
                ][k]
            }
            None => StopReason::Target,
        };
        Ok(Shot {
            trajectory,
            surface_pressure: p_top,
            stop,
            top: [w_top, phi],
        })
    }

    /// The base state of a shot that holds the hold-ups, with λ from (7.28) and both residuals.
    ///
    /// # Errors
    /// [`BinaryError::ShotEnded`] for a shot that stopped before the hold-ups;
    /// [`BinaryError::NegativeShielding`]; closure and rate errors.
    pub fn base(&self, shot: &Shot) -> Result<BaseState, BinaryError> {
        let f = &self.scene.flow;
        let (Some(&s), Some(y)) = (shot.trajectory.xs.last(), shot.trajectory.ys.last()) else {
            return Err(self.ended(shot, StopReason::Diluted, 0.0, 0.0));
        };
        if shot.stop != StopReason::Target {
            return Err(self.ended(shot, shot.stop, y[3], s.exp() - shot.surface_pressure));
        }
        let pressure = s.exp();
        let c = self.closure.eval(y[0].exp(), y[1].exp())?;
        let t = pressure / c.pressure_factor();
        let q = self
            .sieve
            .quasi_steady(y[0].exp(), y[1].exp(), t, pressure)
            .map_err(|e| match e {
                boundary::BoundaryError::NegativeShielding { lambda, pressure, .. } => {
                    BinaryError::NegativeShielding { lambda, pressure }
                }
                other => other.into(),
            })?;
        let rates = q.rates;
        let gross = y[2].abs()
            + rates
                .species
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let t_i = t / [1.0, self.scene.material.r.powi(3)][i];
                    r.energy_supply.abs()
                        + r.dissipation.abs()
                        + r.energy_transport.abs()
                        + (1.5 * r.mass_flux * t_i).abs()
                })
                .sum::<f64>();
        let r_energy = if gross > 0.0 {
            (y[2] - q.energy_flux) / gross
        } else {
            0.0
        };
        Ok(BaseState {
            depth: y[3],
            n: [y[0].exp(), y[1].exp()],
            temperature: t,
            pressure,
            energy_flux: y[2],
            holdup_a: y[4],
            lambda: q.lambda,
            rates,
            residuals: [r_energy, (y[4] / f.m_ta).ln()],
        })
    }

    fn ended(&self, shot: &Shot, stop: StopReason, depth: f64, mass: f64) -> BinaryError {
        let f = &self.scene.flow;
        BinaryError::ShotEnded {
            w_top: shot.top[0],
            ratio: shot.top[1].exp(),
            reason: stop.describe(),
            depth,
            mass,
            target: f.m_ta + f.m_tb,
        }
    }

    /// Both residuals at the free-surface values (w_top, φ) with `ode` (no trajectory kept).
    ///
    /// # Errors
    /// As [`Self::shoot`] and [`Self::base`].
    pub fn residuals(&self, w_top: f64, phi: f64, ode: &OdeConfig) -> Result<[f64; 2], BinaryError> {
        let shot = self.shoot(w_top, phi, ode, false)?;
        Ok(self.base(&shot)?.residuals)
    }
}
