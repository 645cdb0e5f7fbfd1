//! insta snapshots of the rendered diagnostics, with the source beside them:
//! each `.fab` case of `tests/diagnostics/` is run through the built binary
//! as `NO_COLOR=1 faber check CASE`, and its source, exit code and standard
//! error are compared with `cli/tests/snapshots/CASE.snap`.
//!
//! Cargo builds the binary for this test (`CARGO_BIN_EXE_faber`), so it is
//! never stale. Accept new or changed snapshots with `INSTA_UPDATE=always
//! cargo test -p faber --test snapshots` and review the `.snap` files; with `CI=true` a changed
//! snapshot fails. `.pl` cases are left out: `faber check` reads faber, and
//! their diagnostics come from the Prolog reader.

use faber_tests::{case_name, cases, workspace_root};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::process::Command;

#[test]
fn rendered_diagnostics_match_their_snapshots() {
    let faber = env!("CARGO_BIN_EXE_faber");
    let root = workspace_root();
    let mut settings = insta::Settings::clone_current();
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    let mut failed = vec![];
    let mut count = 0;
    for path in cases()
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "fab"))
    {
        let name = case_name(path);
        let rel = path.strip_prefix(&root).unwrap_or(path);
        let rel = rel.to_string_lossy().replace('\\', "/");
        let source = std::fs::read_to_string(path).unwrap_or_default();
        let out = Command::new(faber)
            .args(["check", &rel])
            .current_dir(&root)
            .env("NO_COLOR", "1")
            .output()
            .unwrap_or_else(|e| panic!("cannot run {faber}: {e}"));
        let stderr = String::from_utf8_lossy(&out.stderr);
        let code = out
            .status
            .code()
            .map_or("signal".to_string(), |c| c.to_string());
        let text = format!("--- {rel}\n{source}\n--- faber check {rel} (exit {code})\n{stderr}");
        count += 1;
        let result = catch_unwind(AssertUnwindSafe(|| {
            settings.bind(|| insta::assert_snapshot!(name.clone(), text));
        }));
        if result.is_err() {
            failed.push(name);
        }
    }
    assert!(count > 0, "no `.fab` cases found");
    assert!(
        failed.is_empty(),
        "{} snapshots differ: {failed:?}",
        failed.len()
    );
}
