//! `granbc range SCENE.toml`: the range of an application's control parameter (for
//! `incline`: the inclination φ) in which the scene has a solution, both ends with the
//! criterion that defines each (a fold of the solution family, an asymptote, the onset of a
//! packed base, …), the tolerance each end was located to and the solution there. The report
//! is application-agnostic; [`crate::app::Application::range`] fills it.

use crate::CliError;
use crate::app::{AppVisitor, Application};
use crate::report::{Format, num, to_json};
use crate::scene_io::parse_scene;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// One end (or another located limit) of a range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeEndReport {
    /// Which end: `lower`, `upper`, or the name of another limit (e.g. `beta = 2`).
    pub end: String,
    /// The value of the parameter there.
    pub value: f64,
    /// A short name of the criterion (`fold`, `hot_limit`, …).
    pub kind: String,
    /// The criterion that defines the end, in words.
    pub criterion: String,
    /// The accuracy of `value` (same unit): the tolerance it was located to.
    pub tolerance: f64,
    /// The solution at (or just inside) the end: named scalars (e.g. w_top, depth).
    pub flow: BTreeMap<String, f64>,
}

/// A fold of the solution family met while locating the range (possibly inside it).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeFoldReport {
    /// `minimum` or `maximum` of the parameter along the family.
    pub kind: String,
    /// The parameter at the fold.
    pub value: f64,
    /// Named scalars of the flow at the fold.
    pub flow: BTreeMap<String, f64>,
}

/// What the range cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct RangeCost {
    /// Full solves of the scene.
    pub solves: usize,
    /// Residual evaluations (continuation, root finding).
    pub evaluations: usize,
}

/// Everything `granbc range` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangeReport {
    /// The application.
    pub application: String,
    /// The dotted scene key of the parameter whose range this is (e.g. `flow.phi_deg`).
    pub parameter: String,
    /// What is held fixed along the range, in words (e.g. `m_t = 6.6`).
    pub fixed: String,
    /// How the ends were found, in words.
    pub method: String,
    /// The lower and upper ends, then any other limits located.
    pub ends: Vec<RangeEndReport>,
    /// Folds of the family met on the way (for a hold-up: the ends of the sub-ranges with
    /// more flows).
    pub folds: Vec<RangeFoldReport>,
    /// The settings used (the application's).
    pub settings: serde_json::Value,
    /// What it cost.
    pub cost: RangeCost,
}

impl RangeReport {
    /// The readable summary.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let (lo, hi) = (self.ends.first(), self.ends.get(1));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            let _ = writeln!(
                s,
                "{}: steady range [{}, {}] at {} ({})",
                self.parameter, lo.value, hi.value, self.fixed, self.application
            );
        }
        let _ = writeln!(s, "method: {}", self.method);
        for e in &self.ends {
            let flow: Vec<String> = e.flow.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            let _ = writeln!(
                s,
                "{:<7} {} = {} (+/- {:e}): {} [{}]; flow there: {}",
                e.end,
                self.parameter,
                e.value,
                e.tolerance,
                e.criterion,
                e.kind,
                flow.join(", ")
            );
        }
        for f in &self.folds {
            let flow: Vec<String> = f.flow.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            let _ = writeln!(
                s,
                "fold ({}) at {} = {}: {}",
                f.kind,
                self.parameter,
                f.value,
                flow.join(", ")
            );
        }
        let _ = writeln!(
            s,
            "cost: {} solves, {} residual evaluations",
            self.cost.solves, self.cost.evaluations
        );
        s
    }

    /// The ends as CSV: `end,value,kind,tolerance` and the flow's scalars (columns: the union
    /// of their names, sorted; a cell is empty where an end has no such scalar).
    pub fn csv(&self) -> String {
        let mut names: Vec<&String> = self.ends.iter().flat_map(|e| e.flow.keys()).collect();
        names.sort();
        names.dedup();
        let mut s = format!(
            "end,{},kind,tolerance{}\n",
            self.parameter,
            names.iter().map(|n| format!(",{n}")).collect::<String>()
        );
        for e in &self.ends {
            let cells: String = names
                .iter()
                .map(|n| format!(",{}", e.flow.get(*n).map_or(String::new(), |v| num(*v))))
                .collect();
            let _ = writeln!(
                s,
                "{},{},{},{}{cells}",
                e.end,
                num(e.value),
                e.kind,
                num(e.tolerance)
            );
        }
        s
    }

    /// The output in `format` (`None`: the summary).
    ///
    /// # Errors
    /// [`CliError::BadValue`] if JSON serialization fails (it cannot for these types).
    pub fn render(&self, format: Option<Format>) -> Result<String, CliError> {
        match format {
            None => Ok(self.text()),
            Some(Format::Csv) => Ok(self.csv()),
            Some(Format::Json) => to_json(self),
        }
    }
}

/// `granbc range` for the application of the scene: the rendered report.
pub(crate) struct RangeVisit {
    /// The scene text.
    pub text: String,
    /// Output format (`None`: the summary).
    pub format: Option<Format>,
}

impl AppVisitor for RangeVisit {
    type Output = Result<String, CliError>;
    fn visit<A: Application>(self) -> Result<String, CliError> {
        let doc = parse_scene::<A>(&self.text)?;
        A::range(&doc.scene)?.render(self.format)
    }
}
