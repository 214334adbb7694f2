//! Integration tests of the geometry crate (one binary, modules per topic).

mod bumpy;
mod special_props;
mod special_quadrature;
mod special_reference;
