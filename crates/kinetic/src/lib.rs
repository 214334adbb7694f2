//! kinetic
