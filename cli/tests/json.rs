//! Every `--json` output is one JSON document: for each command that has
//! `--json` (read from its `--help`), a success and failures (a file with
//! errors, a missing file, a usage problem) are run, and the whole of
//! standard output must be one JSON value (nothing after it, so that
//! Python's `json.load` reads it) with the schema version `faber_json` and
//! the `command`; a failure's document says why (`error`, or its
//! diagnostics). The slow commands run their cheapest cases: `eval` and
//! `sim` one run each, `demo` at a given pose; `study` and `learn` on
//! success are checked by the study test (`study.rs`) on the study it runs
//! anyway (its rerun with nothing to do, `--status`, and `learn --resume
//! --json` replaying a seed's checkpoint without physics), so that no
//! learning run is made for this module alone.

use crate::common::{faber, temp, text};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

/// A file with an error (E0204).
const BAD: &str = "tests/cli/inputs/sort_clash.fab";
/// A file that is not there.
const MISSING: &str = "no/such/file.fab";

/// Runs `faber args…` and checks its standard output: one JSON document
/// of `command`, exit `code`; a failure's document says why. The document.
pub(crate) fn doc(command: &str, args: &[&str], code: i32) -> Value {
    let o = faber(args);
    let out = text(&o.stdout);
    let v: Value = serde_json::from_str(&out).unwrap_or_else(|e| {
        panic!(
            "faber {}: standard output is not one JSON value ({e}):\n{out}\n--- stderr\n{}",
            args.join(" "),
            text(&o.stderr)
        )
    });
    let shown = || {
        format!(
            "faber {}: {v:#}\n--- stderr\n{}",
            args.join(" "),
            text(&o.stderr)
        )
    };
    assert_eq!(o.status.code(), Some(code), "{}", shown());
    assert_eq!(v["faber_json"], 1, "{}", shown());
    assert_eq!(v["command"], command, "{}", shown());
    assert!(v["diagnostics"].is_array(), "{}", shown());
    if code != 0 && v.get("exit").is_some() {
        assert_eq!(v["exit"], code, "{}", shown());
        assert!(
            !v["error"].is_null(),
            "the error document says why: {}",
            shown()
        );
    }
    v
}

/// The codes of a document's diagnostics.
fn codes(v: &Value) -> Vec<String> {
    v["diagnostics"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|d| d["code"].as_str())
                .map(String::from)
                .collect()
        })
        .unwrap_or_default()
}

/// A temporary path as an argument.
fn arg(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

/// The paper's final hypothesis with a rule that warns (W0001, a
/// singleton): what made `eval` and `sim` print the warnings as a JSON
/// array of their own before the result.
fn warning_hypothesis(dir: &Path) -> std::path::PathBuf {
    let root = faber_tests::workspace_root();
    let text = std::fs::read_to_string(root.join("domains/tube_pull/expected/final.fab"))
        .expect("final.fab");
    let domain = root.join("domains/tube_pull/tube_pull.fab");
    let text = text.replace(
        "use \"../tube_pull.fab\";",
        &format!("use \"{}\";", domain.display()),
    );
    assert!(
        text.contains(&domain.display().to_string()),
        "the use is made absolute"
    );
    let file = dir.join("warns.fab");
    std::fs::write(
        &file,
        format!(
            "{text}\nderived edge(a: object, b: object);\nderived linked(a: object, b: object);\nlinked(A, B) :- edge(A, _C).\n"
        ),
    )
    .expect("written");
    file
}

#[test]
fn the_language_commands_print_one_document() {
    let dir = temp("json-lang");
    let d = |n: &str| dir.join(n).display().to_string();

    let v = doc("check", &["check", "--json", "domains/tube_pull"], 0);
    assert_eq!(v["errors"], 0);
    let v = doc("check", &["check", "--json", BAD], 1);
    assert_eq!(codes(&v), ["E0204"]);
    doc("check", &["check", "--json", MISSING], 2);
    doc("check", &["check", "--json", "--bogus", "x.fab"], 2);

    let v = doc("explain", &["explain", "E0204", "--json"], 0);
    assert_eq!(v["code"], "E0204");
    assert!(
        v["explanation"]
            .as_str()
            .is_some_and(|e| e.contains("Erroneous example"))
    );
    let v = doc("explain", &["explain", "--json"], 0);
    assert!(v["codes"].as_array().is_some_and(|c| c.len() > 100), "{v}");
    doc("explain", &["explain", "E9999", "--json"], 2);

    let messy = dir.join("messy.fab");
    std::fs::write(&messy, "sort   box <: object ;\n").expect("writes");
    let v = doc("fmt", &["fmt", "--check", "--json", "domains/blocks"], 0);
    assert_eq!(v["files"][0]["status"], "unchanged", "{v}");
    let v = doc("fmt", &["fmt", "--check", "--json", &d("messy.fab")], 1);
    assert_eq!(v["files"][0]["status"], "unformatted", "{v}");
    std::fs::write(&messy, "sort box <: object\nobject b: box;\n").expect("writes");
    let v = doc("fmt", &["fmt", "--json", &d("messy.fab")], 1);
    assert_eq!(v["files"][0]["status"], "failed", "{v}");
    assert_eq!(codes(&v), ["E0001"], "{v}");
    doc("fmt", &["fmt", "--json", MISSING], 2);

    let v = doc(
        "compile",
        &["compile", "--json", "domains/blocks/blocks.fab"],
        0,
    );
    assert!(v["ir"]["actions"].is_array(), "the IR is inside: {v}");
    let v = doc(
        "compile",
        &[
            "compile",
            "--json",
            "domains/blocks/blocks.fab",
            "-o",
            &d("b.json"),
        ],
        0,
    );
    assert_eq!(v["output"], d("b.json"));
    doc("compile", &["compile", "--json", BAD], 1);
    doc("compile", &["compile", "--json", MISSING], 2);

    let (initial, fin) = (
        "domains/tube_pull/expected/initial.fab",
        "domains/tube_pull/expected/final.fab",
    );
    let v = doc("diff", &["diff", "--json", initial, fin], 1);
    assert_eq!(v["same"], false);
    doc("diff", &["diff", "--json", fin, fin], 0);
    let v = doc("diff", &["diff", "--json", BAD, fin], 2);
    assert_eq!(codes(&v), ["E0204"]);
    doc("diff", &["diff", "--json", MISSING, fin], 2);

    let tube = "domains/tube_pull/tube_pull.fab";
    let v = doc(
        "draw",
        &[
            "draw",
            tube,
            "--tool",
            "hook_n3",
            "-o",
            &d("h.svg"),
            "--json",
        ],
        0,
    );
    assert_eq!(v["view"], "tool");
    doc(
        "draw",
        &["draw", tube, "--tool", "hook_n3", "-o", "-", "--json"],
        2,
    );
    doc(
        "draw",
        &[
            "draw",
            tube,
            "--tool",
            "no_such",
            "-o",
            &d("x.svg"),
            "--json",
        ],
        2,
    );
    doc(
        "draw",
        &["draw", BAD, "--tool", "x", "-o", &d("x.svg"), "--json"],
        1,
    );
    doc(
        "draw",
        &["draw", MISSING, "--tool", "x", "-o", &d("x.svg"), "--json"],
        2,
    );

    let v = doc(
        "plan",
        &["plan", "--json", "domains/blocks/blocks.fab", "sussman"],
        0,
    );
    assert_eq!(v["status"], "solved");
    doc("plan", &["plan", "--json", BAD], 1);
    doc("plan", &["plan", "--json", MISSING], 2);

    let (bd, bp) = (
        "bench/data/pddl/blocks/domain.pddl",
        "bench/data/pddl/blocks/probBLOCKS-4-0.pddl",
    );
    let v = doc(
        "validate",
        &[
            "validate",
            "--json",
            "domains/blocks/tower.fab",
            "mark_top",
            "tests/cli/inputs/tower_mark_top.plan",
        ],
        0,
    );
    assert_eq!(v["valid"], true);
    let v = doc(
        "validate",
        &[
            "validate",
            "--json",
            bd,
            bp,
            "tests/cli/inputs/blocks_4_0_faber_plan_step_missing.txt",
        ],
        1,
    );
    assert_eq!(codes(&v), ["E0807"], "a plan file with an error: {v}");
    let v = doc(
        "validate",
        &[
            "validate",
            "--json",
            "bench/data/pddl-adl/assembly/domain.pddl",
            "bench/data/pddl-adl/assembly/p01.pddl",
            "tests/pddl/cli/inputs/assembly_p01_step_missing.plan",
        ],
        1,
    );
    assert_eq!(v["valid"], false);
    assert_eq!(v["failed_step"], 1);
    doc(
        "validate",
        &[
            "validate",
            "--json",
            bd,
            bp,
            "tests/cli/inputs/not_utf8.fab",
        ],
        1,
    );
    doc("validate", &["validate", "--json", bd, bp, MISSING], 2);
    doc("validate", &["validate", "--json", BAD, "p", MISSING], 1);

    let (gd, gp) = (
        "bench/data/pddl/gripper/domain.pddl",
        "bench/data/pddl/gripper/prob02.pddl",
    );
    let v = doc("pddl import", &["pddl", "import", "--json", gd, gp], 0);
    assert!(
        v["text"].as_str().is_some_and(|t| t.contains("module")),
        "{v}"
    );
    doc(
        "pddl import",
        &["pddl", "import", "--json", gd, gp, "-o", &d("g.fab")],
        0,
    );
    std::fs::write(dir.join("bad.pddl"), "(define (domain d) (:action").expect("written");
    doc(
        "pddl import",
        &["pddl", "import", "--json", &d("bad.pddl")],
        1,
    );
    doc("pddl import", &["pddl", "import", "--json", MISSING], 2);
    let v = doc(
        "pddl export",
        &[
            "pddl",
            "export",
            "--json",
            "domains/blocks/blocks.fab",
            "-o",
            &d("pddl"),
        ],
        0,
    );
    assert!(
        v["written"].as_array().is_some_and(|w| !w.is_empty()),
        "{v}"
    );
    doc(
        "pddl export",
        &["pddl", "export", "--json", BAD, "-o", &d("pddl")],
        1,
    );
    doc(
        "pddl export",
        &[
            "pddl",
            "export",
            "--json",
            "domains/blocks/blocks.fab",
            "--problem",
            "nope",
            "-o",
            &d("pddl"),
        ],
        2,
    );
    doc(
        "pddl export",
        &["pddl", "export", "--json", MISSING, "-o", &d("pddl")],
        2,
    );

    let v = doc(
        "query",
        &["query", "--json", "examples/family.pl", "ancestor(tom, X)"],
        0,
    );
    assert_eq!(v["count"], 5);
    doc(
        "query",
        &["query", "--json", "tests/cli/inputs/app.pl", "app(X, Y"],
        1,
    );
    doc("query", &["query", "--json", BAD, "true"], 1);
    doc("query", &["query", "--json", "no/such.pl", "true"], 2);

    let v = doc("test", &["test", "--json", initial], 0);
    assert_eq!(v["disagreements"], 0);
    doc(
        "test",
        &["test", "--json", "tests/cli/inputs/negative_unmarked.fab"],
        1,
    );
    doc("test", &["test", "--json", BAD], 1);
    doc("test", &["test", "--json", MISSING], 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_world_commands_print_one_document_with_the_hypothesis_warnings_inside() {
    let dir = temp("json-world");
    let warns = warning_hypothesis(&dir);
    let fin = "domains/tube_pull/expected/final.fab";

    let v = doc(
        "eval",
        &["eval", fin, "domains/tube_pull", "--runs", "1", "--json"],
        0,
    );
    assert_eq!(v["runs"], 1);
    let v = doc(
        "eval",
        &[
            "eval",
            arg(&warns),
            "domains/tube_pull",
            "--runs",
            "1",
            "--json",
        ],
        0,
    );
    assert_eq!(codes(&v), ["W0001"], "the warning is inside the document");
    doc("eval", &["eval", BAD, "domains/tube_pull", "--json"], 1);
    doc("eval", &["eval", MISSING, "domains/tube_pull", "--json"], 2);
    doc(
        "eval",
        &["eval", fin, "domains/tube_pull", "--runs", "0", "--json"],
        2,
    );

    let v = doc(
        "sim",
        &[
            "sim",
            "domains/tube_pull",
            "--seed",
            "3",
            "--hypothesis",
            arg(&warns),
            "--json",
        ],
        0,
    );
    assert_eq!(codes(&v), ["W0001"], "the warning is inside the document");
    doc("sim", &["sim", BAD, "--json"], 1);
    doc("sim", &["sim", MISSING, "--json"], 2);
    doc(
        "sim",
        &["sim", "domains/tube_pull", "--tool", "no_such", "--json"],
        2,
    );

    let v = doc("perceive", &["perceive", "domains/tube_pull", "--json"], 0);
    assert!(v["state"].is_array());
    doc("perceive", &["perceive", BAD, "--json"], 1);
    doc("perceive", &["perceive", MISSING, "--json"], 2);
    doc(
        "perceive",
        &[
            "perceive",
            "domains/tube_pull",
            "--image",
            "tests/cli/inputs/robot/small_view.png",
            "--json",
        ],
        2,
    );

    let out = dir.join("demo.fab");
    let v = doc(
        "demo",
        &[
            "demo",
            "domains/tube_pull",
            "--tool",
            "hook_n3",
            "--pose",
            "0.015,0.562,0",
            "-o",
            arg(&out),
            "--json",
        ],
        0,
    );
    assert_eq!(v["tool"], "hook_n3");
    assert!(v["state"]["hook_n3_hook"].is_array(), "{v}");
    assert!(out.exists(), "the demonstration is written");
    doc(
        "demo",
        &["demo", BAD, "--tool", "x", "-o", arg(&out), "--json"],
        1,
    );
    doc(
        "demo",
        &["demo", MISSING, "--tool", "x", "-o", arg(&out), "--json"],
        2,
    );
    doc(
        "demo",
        &[
            "demo",
            "domains/tube_pull",
            "--tool",
            "no_such",
            "-o",
            arg(&out),
            "--json",
        ],
        2,
    );

    doc("learn", &["learn", BAD, "--json"], 1);
    doc("learn", &["learn", MISSING, "--json"], 2);
    doc(
        "learn",
        &["learn", "domains/tube_pull", "--real", "ros", "--json"],
        2,
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_study_and_learn_print_one_document_when_they_fail() {
    // Their documents on success are read by the study test
    // (`study.rs`), on the study it has run: a run with nothing to do,
    // `--status`, and a seed's learning replayed from its checkpoint.
    let dir = temp("json-study");
    doc(
        "study",
        &["study", "--status", arg(&dir.join("none")), "--json"],
        2,
    );
    doc(
        "study",
        &[
            "study",
            BAD,
            "--seeds",
            "1",
            "-o",
            arg(&dir.join("bad")),
            "--json",
        ],
        1,
    );
    doc("study", &["study", "domains/tube_pull", "--json"], 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_command_with_json_is_checked() {
    // The commands with `--json` in their help, as this module names them.
    let with_json: BTreeSet<String> = crate::help_examples::commands()
        .into_iter()
        .filter(|(_, h)| h.contains("--json"))
        .filter(|(w, _)| !w.is_empty() && w != &["pddl"])
        .map(|(w, _)| w.join(" "))
        .collect();
    let tested: BTreeSet<String> = [
        "check",
        "compile",
        "demo",
        "diff",
        "draw",
        "eval",
        "explain",
        "fmt",
        "learn",
        "perceive",
        "plan",
        "pddl export",
        "pddl import",
        "query",
        "sim",
        "study",
        "test",
        "validate",
    ]
    .into_iter()
    .map(String::from)
    .collect();
    assert_eq!(
        with_json, tested,
        "a command with --json that this module does not run, or one gone"
    );
}
