//! The command-line cases of `tests/cli/` and `tests/pddl/cli/`: each `.toml` file runs `faber`
//! with arguments and states its exit code, standard output and standard
//! error (trycmd; `...` and `[..]` match any lines or text). Cases run in
//! the repository root (`fs.cwd = "../.."`) unless they bring a sandbox
//! (`CASE.in/` copied to a temporary folder, compared with `CASE.out/`).
//!
//! Cargo builds the binary for this test (`CARGO_BIN_EXE_faber`), so it is
//! never stale. `TRYCMD=overwrite cargo test -p faber --test cli` rewrites the
//! expectations from the current output.

use faber_tests::workspace_root;

#[test]
fn cli_cases() {
    let faber = env!("CARGO_BIN_EXE_faber");
    let root = workspace_root().join("tests");
    trycmd::TestCases::new()
        .register_bin("faber", std::path::Path::new(faber))
        .case(root.join("cli").join("*.toml"))
        .case(root.join("pddl").join("cli").join("*.toml"));
}
