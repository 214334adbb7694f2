//! Integration tests of the Chapter 7 binary model (one binary, modules per topic).

mod common;
mod physics;
mod scene;
mod segregation;
mod sieving;
mod velocity;
