//! granbc
