//! The command-line cases of `tests/cli/` and `tests/pddl/cli/`: each `.toml` file runs `faber`
//! with arguments and states its exit code, standard output and standard
//! error (trycmd; `...` and `[..]` match any lines or text). Cases run in
//! the repository root (`fs.cwd = "../.."`) unless they bring a sandbox
//! (`CASE.in/` copied to a temporary folder, compared with `CASE.out/`).
//!
//! The binary is not built here: run `cargo build` first (CI does).
//! `TRYCMD=overwrite cargo test -p faber-tests --test cli` rewrites the
//! expectations from the current output.

use faber_tests::{faber_binary, workspace_root};

#[test]
fn cli_cases() {
    let faber = faber_binary().unwrap_or_else(|e| panic!("{e}"));
    let root = workspace_root().join("tests");
    trycmd::TestCases::new()
        .register_bin("faber", faber)
        .case(root.join("cli").join("*.toml"))
        .case(root.join("pddl").join("cli").join("*.toml"));
}
