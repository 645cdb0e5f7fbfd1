//! Every integration test of this crate in one binary: each file of
//! `tests/` is a module here, so the crate links one test binary
//! instead of 10 (CI time; see `.ci/run`).

mod codes;
mod cyclic_terms_written_as_swi;
mod engine;
mod interrupt;
mod issue_25_engine_limits;
mod issue_index_past_eight_keys;
mod listing_and_bags;
mod sorts;
mod swi_diff;
