//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 7 (CI time; see `.ci/run`).

mod builtins_sync;
mod diagnostics;
mod ir_invariants;
mod paper_hypotheses;
mod problem_objects;
mod reference;
mod tidy;
