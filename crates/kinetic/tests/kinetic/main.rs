//! Integration tests of the kinetic crate (one binary, modules per topic).

mod binary;
mod common;
mod cs;
mod derivatives;
mod errors;
mod logit;
mod odes;
mod props;
mod relations;
mod stress;
