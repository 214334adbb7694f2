//! What an assembled boundary evaluates: printed by `describe()` so users (and the CLI) can see
//! which terms a scene activated and how each is computed.

use std::fmt;

/// One term of an assembled boundary condition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Term {
    /// What it is, e.g. `"energy supply F"`.
    pub name: &'static str,
    /// Where it comes from, e.g. `"eq. (3.30)"`.
    pub equation: &'static str,
    /// How it is evaluated, e.g. `"closed form (R = 0)"` or `"Gauss-Legendre n = 16 over xi"`.
    pub method: String,
}

/// The model an assembled boundary evaluates.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ModelDescription {
    /// The boundary, e.g. `"bumpy wall, theta = 0.5236"`.
    pub boundary: String,
    /// The terms evaluated, in order.
    pub terms: Vec<Term>,
    /// Terms left out because the scene does not need them, with the reason.
    pub omitted: Vec<(&'static str, &'static str)>,
}

impl fmt::Display for ModelDescription {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.boundary)?;
        for t in &self.terms {
            writeln!(f, "  {:<40} {:<16} {}", t.name, t.equation, t.method)?;
        }
        for (name, why) in &self.omitted {
            writeln!(f, "  (omitted) {name}: {why}")?;
        }
        Ok(())
    }
}
