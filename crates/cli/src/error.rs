//! The command's error type: every failure names what went wrong in the user's terms (the
//! scene key and its allowed range, the range searched), and maps to a non-zero exit code.

use granbc::boundary::BoundaryError;
use granbc::geometry::GeometryError;
use incline::InclineError;
use std::path::PathBuf;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The scene file is not valid TOML.
    #[error("scene is not valid TOML: {message}")]
    Syntax {
        /// The parser's message (with line and column).
        message: String,
    },
    /// A key the scene format does not know (scenes refuse unknown keys).
    #[error("unknown scene key `{key}`{}; allowed here: {allowed}", line_note(*.line))]
    UnknownKey {
        /// The full dotted key, e.g. `flow.mt`.
        key: String,
        /// The keys allowed at that place.
        allowed: String,
        /// 1-based line in the scene text, if known.
        line: Option<usize>,
    },
    /// A key with a value of the wrong type or form (or a missing required key).
    #[error("scene key `{key}`: {message}{}", line_note(*.line))]
    BadValue {
        /// The dotted key (`.` for the whole scene).
        key: String,
        /// What is wrong.
        message: String,
        /// 1-based line in the scene text, if known.
        line: Option<usize>,
    },
    /// A scene value outside its allowed range.
    #[error("scene key `{key}` = {value} is outside the allowed range {range}")]
    OutOfRange {
        /// The dotted scene key.
        key: String,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        range: String,
    },
    /// Keys that must be given together, or exactly one of which must be given.
    #[error("scene keys {keys}: {reason}")]
    KeyChoice {
        /// The keys involved.
        keys: String,
        /// What is required.
        reason: String,
    },
    /// No steady flow exists for the scene in the range the solver searched.
    #[error(
        "no steady flow for this scene at phi = {phi_deg} deg: the base energy balance (eq. (4.22)) has no root for the free-surface temperature w_top in [{w_min}, {w_max}] ({points} points searched; {}). {hint}", residual_note(*.evaluated, *.r_first, *.r_last)
    )]
    NoSteadyFlow {
        /// Inclination (degrees).
        phi_deg: f64,
        /// Lower end of the searched w_top range (`solver.w_top_min`).
        w_min: f64,
        /// Upper end (`solver.w_top_max`).
        w_max: f64,
        /// Scan points.
        points: usize,
        /// Points at which the residual could be evaluated.
        evaluated: usize,
        /// Residual at the first evaluated point.
        r_first: f64,
        /// Residual at the last evaluated point.
        r_last: f64,
        /// What this means and what to change.
        hint: String,
    },
    /// A sweep request that cannot be carried out.
    #[error("sweep: {0}")]
    Sweep(String),
    /// Any other failure of the model or the solver (reported by the incline layer).
    #[error(transparent)]
    Incline(InclineError),
}

fn residual_note(evaluated: usize, r_first: f64, r_last: f64) -> String {
    if evaluated == 0 {
        "the integration from the free surface failed at every point (it reached packing or never reached the hold-up)".into()
    } else {
        format!(
            "residual evaluated at {evaluated} of them, from {r_first:e} to {r_last:e}, without a sign change"
        )
    }
}

fn line_note(line: Option<usize>) -> String {
    line.map_or(String::new(), |l| format!(" (line {l})"))
}

impl CliError {
    /// The process exit code: 2 for a bad scene or request, 3 when the model has no steady
    /// flow or the solver fails, 1 for I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Io { .. } => 1,
            CliError::NoSteadyFlow { .. } | CliError::Incline(_) => 3,
            _ => 2,
        }
    }

    /// The scene key this error names, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            CliError::UnknownKey { key, .. }
            | CliError::BadValue { key, .. }
            | CliError::OutOfRange { key, .. } => Some(key),
            CliError::KeyChoice { keys, .. } => Some(keys),
            _ => None,
        }
    }
}

/// The scene key of a boundary-layer parameter name (the boundary names parameters as in the
/// dissertation; a scene user needs the key).
fn vibration_key(name: &str) -> String {
    match name {
        "alpha" => "vibration.statistical.alpha".into(),
        "V_t^2" => "vibration.statistical.vt2".into(),
        "V_n^2" => "vibration.statistical.vn2".into(),
        "V_tau^2" => "vibration.statistical.vtau2".into(),
        "omega" => "vibration.harmonic.omega".into(),
        "sigma" => "vibration.harmonic.sigma".into(),
        "g" => "vibration.harmonic.g".into(),
        other => format!("vibration ({other})"),
    }
}

fn geometry_key(name: &str) -> String {
    match name {
        "theta" => "base.theta".into(),
        "sigma_bar/sigma" | "sigma_bar_over_sigma" => "base.sigma_bar_over_sigma".into(),
        "d" => "base.d".into(),
        "s" => "base.s".into(),
        "sigma" => "base.sigma".into(),
        other => format!("base ({other})"),
    }
}

impl From<InclineError> for CliError {
    fn from(e: InclineError) -> Self {
        match e {
            InclineError::OutOfRange { key, value, range } => CliError::OutOfRange {
                key: key.into(),
                value,
                range: range.into(),
            },
            InclineError::KeyChoice { keys, reason } => CliError::KeyChoice {
                keys: keys.into(),
                reason: reason.into(),
            },
            InclineError::B23NonZero { b23 } => CliError::OutOfRange {
                key: "vibration.statistical.b23".into(),
                value: b23,
                range: "{0} (a steady parallel flow needs M_3 = 0, hence B23 = 0 by eq. (3.23), section 4.2)"
                    .into(),
            },
            InclineError::Boundary(BoundaryError::OutOfRange { name, value, range }) => {
                CliError::OutOfRange {
                    key: vibration_key(name),
                    value,
                    range: range.into(),
                }
            }
            InclineError::Boundary(BoundaryError::FractionSum { sum }) => CliError::OutOfRange {
                key: "vibration.statistical.vt2 + vn2 + vtau2".into(),
                value: sum,
                range: "{3} (eq. (3.41))".into(),
            },
            InclineError::Boundary(BoundaryError::NotPositiveSemidefinite { min_minor }) => {
                CliError::KeyChoice {
                    keys: "vibration.statistical.b12, b13, b23 (or zeta_deg)".into(),
                    reason: format!(
                        "the second moment B is not positive semidefinite (smallest principal minor {min_minor:e}); |b_ij| must not exceed sqrt(V_i^2 V_j^2)"
                    ),
                }
            }
            InclineError::Geometry(GeometryError::OutOfRange { name, value, range })
            | InclineError::Boundary(BoundaryError::Geometry(GeometryError::OutOfRange {
                name,
                value,
                range,
            })) => CliError::OutOfRange {
                key: geometry_key(name),
                value,
                range: range.into(),
            },
            InclineError::NoSteadyState {
                w_min,
                w_max,
                points,
                evaluated,
                r_first,
                r_last,
                phi_deg,
            } => {
                let hint = if phi_deg > 0.0 {
                    "The inclination is probably outside the steady range of this scene (above it the flow accelerates; well below it gravity cannot overcome the base's resistance), or the hold-up admits no steady flow there. Lower or raise flow.phi_deg (`granbc sweep --param flow.phi_deg` maps the range), or widen solver.w_top_min / solver.w_top_max."
                } else {
                    "The vibration cannot hold this bed in a steady thermalized state in that range; widen solver.w_top_min / solver.w_top_max or change the vibration."
                };
                CliError::NoSteadyFlow {
                    phi_deg,
                    w_min,
                    w_max,
                    points,
                    evaluated,
                    r_first,
                    r_last,
                    hint: hint.into(),
                }
            }
            other => CliError::Incline(other),
        }
    }
}
