//! The data-driven diagnostics folder and the code registries: every case
//! in `tests/diagnostics/` must report exactly the diagnostics its `%~`
//! comments expect (same severity, code and position; the message
//! containing the given text), together the cases must cover every
//! language code the compiler emits, and every code any crate emits has an
//! entry in a registry, every entry being emitted somewhere.

use faber_tests::{
    case_name, cases, codes_in_source, compare, diagnostics_dir, expectations, is_language_code,
    run_case, workspace_root,
};
use std::collections::BTreeSet;
use std::path::PathBuf;

/// Cases the folder must hold at the least.
const MIN_CASES: usize = 40;

#[test]
fn every_case_reports_exactly_what_it_expects() {
    let cases = cases();
    assert!(
        cases.len() >= MIN_CASES,
        "{} holds {} cases, fewer than {MIN_CASES}",
        diagnostics_dir().display(),
        cases.len()
    );
    let mut failures = vec![];
    for path in &cases {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = std::fs::read_to_string(path).unwrap_or_default();
        let expected = match expectations(&text) {
            Ok(e) => e,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        if expected.is_empty() {
            failures.push(format!(
                "{name}: expects nothing; a case is a failing input with `%~` lines"
            ));
            continue;
        }
        let got = match run_case(path) {
            Ok(g) => g,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        if let Some(report) = compare(&expected, &got) {
            let all: Vec<String> = got.iter().map(ToString::to_string).collect();
            failures.push(format!(
                "{name}:\n{report}\n  all reported:\n    {}",
                all.join("\n    ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} diagnostics cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

#[test]
fn every_language_code_in_the_compiler_has_a_case() {
    let emitted: BTreeSet<String> = codes_in_source(&[workspace_root().join("compiler/src")])
        .into_iter()
        .filter(|c| is_language_code(c))
        .collect();
    assert!(
        !emitted.is_empty(),
        "found no codes in compiler/src: is the scan broken?"
    );
    let mut covered = BTreeSet::new();
    for path in cases() {
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        for e in expectations(&text).unwrap_or_default() {
            covered.insert(e.code);
        }
    }
    let missing: Vec<&String> = emitted.difference(&covered).collect();
    assert!(
        missing.is_empty(),
        "codes emitted in compiler/src with no case in tests/diagnostics/: {missing:?}"
    );
}

#[test]
fn case_names_say_what_they_catch() {
    let bad: Vec<String> = cases()
        .iter()
        .map(|p| case_name(p))
        .filter(|n| {
            n.len() < 8
                || !n.contains('_')
                || n.chars()
                    .any(|c| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
        })
        .collect();
    assert!(
        bad.is_empty(),
        "case names must be snake_case phrases: {bad:?}"
    );
}

/// The `src/` folder of every crate of the workspace but `faber-tests`
/// (whose helpers name codes without emitting them), and the fuzz target:
/// where emitted codes are looked for.
fn crate_sources() -> Vec<PathBuf> {
    let root = workspace_root();
    let mut dirs: Vec<PathBuf> = faber_tests::walk::files_with_extension(&root, "toml")
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n == "Cargo.toml"))
        .filter_map(|p| p.parent().map(|d| d.join("src")))
        .filter(|d| d.is_dir() && !d.starts_with(root.join("tests")))
        .collect();
    dirs.push(root.join("fuzz/fuzz_targets"));
    dirs
}

/// Every registered code: the compiler's language and PDDL tables, the
/// engine's and the driver's.
fn registered() -> BTreeSet<&'static str> {
    use faber_compiler::codes::{LANGUAGE, PDDL};
    LANGUAGE
        .iter()
        .chain(PDDL)
        .chain(faber_logic::codes::ENGINE)
        .chain(faber_driver::codes::ROBOT)
        .chain(faber_world::codes::BACKEND)
        .map(|c| c.code)
        .collect()
}

#[test]
fn every_emitted_code_has_an_entry_and_every_entry_is_emitted() {
    let dirs = crate_sources();
    assert!(
        dirs.len() >= 8,
        "found only {} crate sources: {dirs:?}",
        dirs.len()
    );
    let emitted = codes_in_source(&dirs);
    assert!(
        emitted.len() > 90,
        "the scan found only {} codes: is it broken?",
        emitted.len()
    );
    let registered = registered();
    let unexplained: Vec<&String> = emitted
        .iter()
        .filter(|c| !registered.contains(c.as_str()))
        .collect();
    assert!(
        unexplained.is_empty(),
        "codes emitted with no entry in a registry (compiler/src/codes.rs, runtime/logic/src/codes.rs): {unexplained:?}"
    );
    let unused: Vec<&&str> = registered
        .iter()
        .filter(|c| !emitted.contains(**c))
        .collect();
    assert!(
        unused.is_empty(),
        "registered codes that no source emits (remove the entry, or emit it): {unused:?}"
    );
}
