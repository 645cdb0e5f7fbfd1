//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 8 (CI time; see `.ci/run`).

mod choose;
mod ebl;
mod goal;
mod places;
mod resume;
mod steps;
mod unexplained;
mod version_space;
