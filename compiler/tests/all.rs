//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 5 (CI time; see `.ci/run`).

#[path = "../../tests/src/walk.rs"]
mod walk;

mod deep_input;
mod modules_syntax;
mod no_panic;
mod print_ir;
mod roundtrip;
