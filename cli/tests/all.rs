//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary instead
//! of one per file (CI time; see `.ci/run`).

mod cli;
mod common;
mod deep_input;
mod draw_geometry;
mod eval;
mod help_examples;
mod json;
mod kills;
mod learn;
mod plan_then_validate;
mod repl;
mod sim;
mod snapshots;
mod study;
mod validate_adl;
