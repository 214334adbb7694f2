//! A toy application with closed-form flows, so that the sweep machinery every application
//! shares (zero crossings, unpaired intervals, plots) is tested against exact answers.
//!
//! The scene `[p] x, y`; the flows at x:
//! - x < 2: one flow, s = x − 1 − y (a crossing at x = 1 + y);
//! - 2 ≤ x < 2.4: two flows, s = −1 and s = +1 (labelled by the order of s, so a flow
//!   labelled `#1` on both sides of x = 2 is not the same flow);
//! - x ≥ 2.4: one flow, s = x − 3 (a crossing at x = 3).
//!
//! Every flow also has k = 7 (a scalar that does not vary).

use granbc_cli::CliError;
use granbc_cli::app::{AppError, Application, ErrorKind, Report};
use granbc_cli::report::Format;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToyScene {
    pub p: ToyParams,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToyParams {
    pub x: f64,
    #[serde(default)]
    pub y: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ToyScalars {
    pub s: f64,
    pub k: f64,
}

#[derive(Debug)]
pub struct ToyError(f64);

impl std::fmt::Display for ToyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "p.x = {} is outside [-10, 10]", self.0)
    }
}

impl std::error::Error for ToyError {}

impl AppError for ToyError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::OutOfRange {
            key: "p.x".into(),
            value: self.0,
            range: "[-10, 10]".into(),
        }
    }
}

#[derive(Debug, Serialize)]
pub struct ToyReport(Vec<f64>);

impl Report for ToyReport {
    fn summary(&self) -> String {
        format!("{:?}\n", self.0)
    }
    fn csv(&self) -> String {
        self.summary()
    }
    fn files(&self, _: Format, _: bool) -> Result<Vec<(String, String)>, CliError> {
        Ok(vec![("toy.txt".into(), self.summary())])
    }
}

/// The flows' s at (x, y), in label order.
pub fn toy_flows(x: f64, y: f64) -> Vec<f64> {
    if (2.0..2.4).contains(&x) {
        vec![-1.0, 1.0]
    } else if x < 2.0 {
        vec![x - 1.0 - y]
    } else {
        vec![x - 3.0]
    }
}

pub struct Toy;

impl Application for Toy {
    const NAME: &'static str = "toy";
    type Scene = ToyScene;
    type Error = ToyError;
    type Report = ToyReport;
    type Scalars = ToyScalars;
    type Settings = ();
    const SCALAR_COLUMNS: &'static [&'static str] = &["s", "k"];

    fn validate(scene: &ToyScene) -> Result<(), ToyError> {
        if (-10.0..=10.0).contains(&scene.p.x) {
            Ok(())
        } else {
            Err(ToyError(scene.p.x))
        }
    }
    fn describe(_: &ToyScene) -> Result<String, ToyError> {
        Ok("toy\n".into())
    }
    fn settings(_: &ToyScene) -> Result<(), ToyError> {
        Ok(())
    }
    fn run(scene: &ToyScene) -> Result<ToyReport, CliError> {
        Ok(ToyReport(toy_flows(scene.p.x, scene.p.y)))
    }
    fn solve_point(scene: &ToyScene) -> Result<Vec<(String, ToyScalars)>, ToyError> {
        Self::validate(scene)?;
        Ok(toy_flows(scene.p.x, scene.p.y)
            .into_iter()
            .enumerate()
            .map(|(i, s)| (format!("#{}", i + 1), ToyScalars { s, k: 7.0 }))
            .collect())
    }
    fn scalar_values(s: &ToyScalars) -> Vec<f64> {
        vec![s.s, s.k]
    }
}

/// The toy scene text.
pub fn toy_text() -> &'static str {
    "application = \"toy\"\n[p]\nx = 0.5\n"
}
