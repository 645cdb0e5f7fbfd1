//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 9 (CI time; see `.ci/run`).

mod adl_suite;
mod bench_suite;
mod codes;
mod common;
mod derived_suite;
mod faber_domains;
mod pddl_errors;
mod pddl_roundtrip;
mod properties;
mod validate;
