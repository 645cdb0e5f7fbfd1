//! The standard library, written in faber and embedded in the binary.
//!
//! `use std::NAME;` loads `stdlib/NAME.fab` through the ordinary parser.

/// `(module name, source)` of every stdlib module.
pub const MODULES: &[(&str, &str)] = &[
    ("geometry", include_str!("../../stdlib/geometry.fab")),
    ("tools", include_str!("../../stdlib/tools.fab")),
    ("gripper", include_str!("../../stdlib/gripper.fab")),
];

/// The source of `std::name`, if there is such a module.
pub fn source(name: &str) -> Option<&'static str> {
    MODULES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// The display name of a stdlib module (`std::geometry`).
pub fn display_name(name: &str) -> String {
    format!("std::{name}")
}
