//! The standard library, written in faber and embedded in the binary.
//!
//! `use std::NAME;` loads `stdlib/NAME.fab` (embedded by the `faber-stdlib`
//! crate) through the ordinary parser.

/// `(module name, source)` of every stdlib module (from `faber-stdlib`).
pub use faber_stdlib::MODULES;

/// The source of `std::name`, if there is such a module.
pub fn source(name: &str) -> Option<&'static str> {
    MODULES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// The display name of a stdlib module (`std::geometry`).
pub fn display_name(name: &str) -> String {
    format!("std::{name}")
}
