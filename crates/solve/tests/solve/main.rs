//! Integration tests of the solver layer: exact solutions, convergence order, event
//! location, root finding, continuation through folds, and seeded robustness properties.

mod continuation;
mod march;
mod ode;
mod props;
mod root;
mod shooting;
