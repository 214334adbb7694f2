//! Integration tests of the solver layer: exact solutions, convergence order, event
//! location, root finding, Newton for small systems, continuation through folds, and seeded
//! robustness properties.

mod continuation;
mod march;
mod minimize;
mod newton;
mod ode;
mod props;
mod resolve;
mod root;
mod shooting;
