//! What the command needs of an application: its scene type, how to validate, run, describe
//! and sweep a scene, and how its errors name scene keys. `run`, `sweep` and `describe` are
//! written once against [`Application`]; each application ([`crate::incline::Incline`],
//! Chapter 4; [`crate::sieve::Sieve`], Chapter 6; [`crate::sieve_binary::SieveBinary`],
//! Chapter 7) implements it in its own module.
//!
//! # Which application a scene file is for
//! A scene file names its application in the top-level key `application` (e.g.
//! `application = "incline"`); the rest of the file is that application's scene. A file
//! without the key is an `incline` scene (the scenes of Chapter 4 predate the key).

use crate::CliError;
use crate::report::Format;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// The top-level scene key naming the application.
pub const APPLICATION_KEY: &str = "application";

/// The application of a scene file without [`APPLICATION_KEY`].
pub const DEFAULT_APPLICATION: &str = crate::incline::Incline::NAME;

/// The names of every application the command knows, in the order listed in messages.
pub const APPLICATIONS: &[&str] = &[
    crate::incline::Incline::NAME,
    crate::sieve::Sieve::NAME,
    crate::sieve_binary::SieveBinary::NAME,
];

/// How an application's error reads to the command: the scene key it names, and whether the
/// scene is at fault (exit code 2) or the model has no solution or the solver failed (3).
#[derive(Debug, Clone, PartialEq)]
pub enum ErrorKind {
    /// A scene value outside its allowed range.
    OutOfRange {
        /// The dotted scene key.
        key: String,
        /// The value.
        value: f64,
        /// The allowed range.
        range: String,
    },
    /// Keys that must be given together, or of which exactly one must be given.
    KeyChoice {
        /// The keys.
        keys: String,
        /// What is required.
        reason: String,
    },
    /// The model has no solution for the scene (e.g. no steady state in the range searched),
    /// in the application's words.
    NoSolution {
        /// What was searched and found.
        message: String,
    },
    /// Any other failure of the model or the solver.
    Failed,
}

/// An application's error, as the command reports it.
pub trait AppError: std::error::Error + Send + Sync + 'static {
    /// What kind of failure it is, with the scene key where it names one.
    fn kind(&self) -> ErrorKind;
}

/// The result of `granbc run` for one scene.
pub trait Report: Serialize {
    /// A human-readable summary (what `run` prints without `--out` and `--format`).
    fn summary(&self) -> String;
    /// The scalar table as CSV: a header, then one row per solution (what `run --format csv`
    /// prints without `--out`).
    fn csv(&self) -> String;
    /// The files `run --out DIR` writes, as (file name, text): the JSON object, or the CSV
    /// tables; with `plot`, SVG plots too.
    ///
    /// # Errors
    /// A [`CliError`] if a table cannot be produced.
    fn files(&self, format: Format, plot: bool) -> Result<Vec<(String, String)>, CliError>;

    /// Writes [`Self::files`] into `dir` (created if needed), atomically and removing the
    /// files an earlier `run` wrote there and this one does not
    /// ([`crate::report::write_files`]); returns the paths written.
    ///
    /// # Errors
    /// [`CliError::Io`] and those of [`Self::files`].
    fn write(
        &self,
        dir: &std::path::Path,
        format: Format,
        plot: bool,
    ) -> Result<Vec<std::path::PathBuf>, CliError> {
        crate::report::write_files(dir, "run", &self.files(format, plot)?)
    }
}

/// One application of the command.
pub trait Application: Send + Sync + 'static {
    /// The name a scene file gives in `application = "…"`.
    const NAME: &'static str;
    /// The scene (serde; unknown keys refused).
    type Scene: Serialize + DeserializeOwned + Clone + Send + Sync;
    /// The application's error.
    type Error: AppError;
    /// What `run` produces.
    type Report: Report;
    /// The scalars of one solution, as a sweep tabulates them.
    type Scalars: Serialize + Clone + Send + Sync;
    /// The solver settings a scene resolves to, as a sweep records them.
    type Settings: Serialize + Clone + Send + Sync;
    /// Column names of [`Self::scalar_values`], in order.
    const SCALAR_COLUMNS: &'static [&'static str];

    /// Checks every value of a scene.
    ///
    /// # Errors
    /// The error names the key and its allowed range.
    fn validate(scene: &Self::Scene) -> Result<(), Self::Error>;

    /// The model terms the scene activates and the solver settings, as text.
    ///
    /// # Errors
    /// As [`Self::validate`].
    fn describe(scene: &Self::Scene) -> Result<String, Self::Error>;

    /// The solver settings the scene resolves to.
    ///
    /// # Errors
    /// As [`Self::validate`].
    fn settings(scene: &Self::Scene) -> Result<Self::Settings, Self::Error>;

    /// Solves a validated scene: every solution with its profiles.
    ///
    /// # Errors
    /// A [`CliError`] saying why there is no solution (with hints where the application can
    /// give them).
    fn run(scene: &Self::Scene) -> Result<Self::Report, CliError>;

    /// The solutions of one sweep point: (label, scalars) each.
    ///
    /// # Errors
    /// The application's error (a point without a solution is a row with the reason).
    fn solve_point(scene: &Self::Scene) -> Result<Vec<(String, Self::Scalars)>, Self::Error>;

    /// The scalars in [`Self::SCALAR_COLUMNS`] order.
    fn scalar_values(scalars: &Self::Scalars) -> Vec<f64>;

    /// The dotted scene keys `granbc branch --param` can follow (empty: no `branch`).
    const BRANCH_PARAMS: &'static [&'static str] = &[];

    /// `granbc range`: the range of the application's control parameter in which the scene
    /// has a solution, each end with the criterion that defines it
    /// ([`crate::range::RangeReport`]). Optional: the default is
    /// [`CliError::Unsupported`].
    ///
    /// # Errors
    /// [`CliError::Unsupported`] for an application without a range; the application's
    /// errors otherwise.
    fn range(scene: &Self::Scene) -> Result<crate::range::RangeReport, CliError> {
        let _ = scene;
        Err(CliError::Unsupported {
            application: Self::NAME.into(),
            command: "range",
        })
    }

    /// `granbc branch --param KEY`: the solution family of the scene followed in `key` through
    /// its folds ([`crate::branch::BranchReport`]). Optional: the default is
    /// [`CliError::Unsupported`].
    ///
    /// # Errors
    /// [`CliError::Unsupported`] for an application without branches;
    /// [`CliError::UnsupportedParameter`] for a key not in [`Self::BRANCH_PARAMS`]; the
    /// application's errors otherwise.
    fn branch(scene: &Self::Scene, key: &str) -> Result<crate::branch::BranchReport, CliError> {
        let _ = (scene, key);
        Err(CliError::Unsupported {
            application: Self::NAME.into(),
            command: "branch",
        })
    }

    /// The dotted scene keys `granbc optimize --param` can optimize (empty: no `optimize`).
    const OPTIMIZE_PARAMS: &'static [&'static str] = &[];

    /// `granbc optimize --param KEY`: the value of `key` (canonical dotted form) maximizing
    /// the application's objective at the scene ([`OptimizeReport`]). Optional: the default
    /// is [`CliError::Unsupported`].
    ///
    /// # Errors
    /// [`CliError::Unsupported`] for an application without an optimum;
    /// [`CliError::OptimizeParameter`] for a key not in [`Self::OPTIMIZE_PARAMS`]; the
    /// application's errors otherwise.
    fn optimize(scene: &Self::Scene, key: &str) -> Result<OptimizeReport, CliError> {
        let _ = (scene, key);
        Err(CliError::Unsupported {
            application: Self::NAME.into(),
            command: "optimize",
        })
    }
}

/// The typed error for an `optimize --param` key that `A` cannot optimize, listing the keys it
/// can.
pub fn unsupported_optimize<A: Application>(key: &str) -> CliError {
    if A::OPTIMIZE_PARAMS.is_empty() {
        return CliError::Unsupported {
            application: A::NAME.into(),
            command: "optimize",
        };
    }
    CliError::OptimizeParameter {
        application: A::NAME.into(),
        key: key.into(),
        supported: A::OPTIMIZE_PARAMS.join(", "),
    }
}

/// What `granbc optimize` reports: the value of one scene parameter that maximizes the
/// application's objective (the sieve: ṁ₁), located by a bracketed maximizer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimizeReport {
    /// The application.
    pub application: String,
    /// The dotted scene key optimized.
    pub parameter: String,
    /// The objective maximized, in words (e.g. `m_dot`).
    pub objective: String,
    /// What is held fixed, in words.
    pub fixed: String,
    /// The range searched.
    pub range: [f64; 2],
    /// The optimal value.
    pub value: f64,
    /// The objective there.
    pub objective_value: f64,
    /// The maximizer's final bracket: the optimum lies in it.
    pub bracket: [f64; 2],
    /// The bracket's width: the tolerance the optimum is located to.
    pub tolerance: f64,
    /// `lower` or `upper` when the optimum is an end of the range (the objective monotone
    /// towards it); `None` for an interior optimum.
    pub at_bound: Option<String>,
    /// How it was located, in words.
    pub method: String,
    /// The settings used (the maximizer's and the solver's).
    pub settings: serde_json::Value,
    /// Solves spent.
    pub solves: usize,
}

impl OptimizeReport {
    /// A human-readable summary.
    pub fn summary(&self) -> String {
        format!(
            "{} optimum of {} ({}; {}): {} = {} with {} = {}
  bracket [{}, {}] (tolerance {:e}){}; {} solves
  method: {}
",
            self.application,
            self.objective,
            self.parameter,
            self.fixed,
            self.parameter,
            self.value,
            self.objective,
            self.objective_value,
            self.bracket[0],
            self.bracket[1],
            self.tolerance,
            match &self.at_bound {
                Some(b) => format!(
                    "; at the {b} bound of the range [{}, {}] (the objective rises towards it)",
                    self.range[0], self.range[1]
                ),
                None => format!("; interior to the range [{}, {}]", self.range[0], self.range[1]),
            },
            self.solves,
            self.method,
        )
    }

    /// One-row CSV: `parameter,value,OBJECTIVE,bracket_lo,bracket_hi,tolerance,at_bound,range_lo,range_hi,solves`.
    pub fn csv(&self) -> String {
        use crate::report::num;
        format!(
            "parameter,value,{},bracket_lo,bracket_hi,tolerance,at_bound,range_lo,range_hi,solves
{},{},{},{},{},{},{},{},{},{}
",
            self.objective,
            self.parameter,
            num(self.value),
            num(self.objective_value),
            num(self.bracket[0]),
            num(self.bracket[1]),
            num(self.tolerance),
            self.at_bound.as_deref().unwrap_or(""),
            num(self.range[0]),
            num(self.range[1]),
            self.solves
        )
    }
}

/// The typed error for a `branch --param` key that `A` cannot follow, listing the keys it can.
pub fn unsupported_parameter<A: Application>(key: &str) -> CliError {
    if A::BRANCH_PARAMS.is_empty() {
        return CliError::Unsupported {
            application: A::NAME.into(),
            command: "branch",
        };
    }
    CliError::UnsupportedParameter {
        application: A::NAME.into(),
        key: key.into(),
        supported: A::BRANCH_PARAMS.join(", "),
    }
}

/// Something to do with the application a scene names: `visit::<A>()` is called with the
/// application's type.
pub trait AppVisitor {
    /// What the visit returns.
    type Output;
    /// The work, for application `A`.
    fn visit<A: Application>(self) -> Self::Output;
}

/// Calls `visitor` with the application called `name`.
///
/// # Errors
/// [`CliError::UnknownKey`] (key `application`) for a name no application has.
pub fn with_application<V: AppVisitor>(name: &str, visitor: V) -> Result<V::Output, CliError> {
    match name {
        crate::incline::Incline::NAME => Ok(visitor.visit::<crate::incline::Incline>()),
        crate::sieve::Sieve::NAME => Ok(visitor.visit::<crate::sieve::Sieve>()),
        crate::sieve_binary::SieveBinary::NAME => Ok(visitor.visit::<crate::sieve_binary::SieveBinary>()),
        other => Err(CliError::BadValue {
            key: APPLICATION_KEY.into(),
            message: format!(
                "unknown application `{other}`; one of {}",
                APPLICATIONS.join(", ")
            ),
            line: None,
        }),
    }
}

impl<E: AppError> From<E> for CliError {
    fn from(e: E) -> Self {
        match e.kind() {
            ErrorKind::OutOfRange { key, value, range } => CliError::OutOfRange { key, value, range },
            ErrorKind::KeyChoice { keys, reason } => CliError::KeyChoice { keys, reason },
            ErrorKind::NoSolution { message } => CliError::NoSolution {
                message,
                hint: String::new(),
            },
            ErrorKind::Failed => CliError::Failed(Box::new(e)),
        }
    }
}
