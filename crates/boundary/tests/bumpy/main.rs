//! Bumpy-wall transfer rates of Chapter 3 and the conditions of §4.2 against their defining
//! integrals (one integration-test binary, modules per topic).

mod common;
mod errata;
mod grid;
mod incline;
mod props;
mod scene;
mod xi_accuracy;
