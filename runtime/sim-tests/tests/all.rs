//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 3 (CI time; see `.ci/run`).

mod acting;
mod codes;
mod common;
mod kin;
mod perception;
mod physics;
mod realism;
mod transit;
mod zoo;
