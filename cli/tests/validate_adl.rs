//! `faber validate` on the IPC ADL domains (`bench/data/pddl-adl`), which
//! it replays as the PDDL files write them: every plan `faber plan` finds
//! is accepted, and every plan with one step left out or two neighbouring
//! steps swapped gets the verdict, and the failing step, that the other
//! replay (`faber_plan::validate`, on the normalised IR the planner runs
//! on) gives. Also what reads a source file or standard input as text
//! (`faber fmt -`), and the examples of `faber pddl import`'s code E0812.

use crate::common::{faber, json, temp, text};
use faber_compiler::pddl::{self, plan::read_plan};
use faber_compiler::span::{FileId, SourceMap};
use faber_tests::workspace_root;
use std::io::Write;
use std::process::{Command, Stdio};

/// (domain folder, problem) of every ADL benchmark problem.
const PROBLEMS: &[(&str, &str)] = &[
    ("miconic-simpleadl", "p01"),
    ("miconic-simpleadl", "p02"),
    ("miconic-fulladl", "p01"),
    ("miconic-fulladl", "p02"),
    ("miconic-fulladl", "p03"),
    ("assembly", "p01"),
    ("assembly", "p02"),
    ("schedule", "p01"),
    ("schedule", "p02"),
];

/// The failing step (1-based) the IR replay gives a plan, `Ok(None)` for
/// a valid plan, `Err(())` for a failure at no step (the goal).
fn ir_verdict(d: &faber_compiler::ir::Domain, plan: &str) -> Result<Option<usize>, ()> {
    let (written, _) = read_plan(FileId(9), plan)
        .into_result()
        .expect("the plan reads");
    let p = &d.problems[0];
    match faber_plan::resolve(d, p, &written).and_then(|s| faber_plan::validate(d, p, &s)) {
        Ok(_) => Ok(None),
        Err(f) => f.step().map(|i| Some(i + 1)).ok_or(()),
    }
}

/// The same from `faber validate --json` on the plan written to `file`.
fn cli_verdict(domain: &str, problem: &str, file: &std::path::Path) -> Result<Option<usize>, ()> {
    let path = file.to_str().expect("a UTF-8 temporary path");
    let out = faber(&["validate", "--json", domain, problem, path]);
    let v = json(&out);
    if v["valid"] == true {
        assert!(out.status.success(), "{v}");
        return Ok(None);
    }
    assert_eq!(out.status.code(), Some(1), "{v}");
    let code = v["diagnostics"][0]["code"].as_str().unwrap_or_default();
    match v["failed_step"].as_u64() {
        Some(i) => {
            assert!(["E0808", "E0809"].contains(&code), "{v}");
            Ok(Some(i as usize))
        }
        None => {
            assert_eq!(code, "E0810", "{v}");
            Err(())
        }
    }
}

#[test]
fn found_plans_are_accepted_and_plans_with_a_step_dropped_or_swapped_fail_at_the_step_the_ir_replay_names()
 {
    let dir = temp("validate-adl");
    let root = workspace_root();
    let (mut variants, mut refused, mut at_a_step) = (0, 0, 0);
    for &(domain, problem) in PROBLEMS {
        let dp = format!("bench/data/pddl-adl/{domain}/domain.pddl");
        let pp = format!("bench/data/pddl-adl/{domain}/{problem}.pddl");
        // `faber plan`'s report, saved as printed, is accepted.
        let planned = faber(&["plan", &dp, &pp]);
        assert!(planned.status.success(), "{}", text(&planned.stderr));
        let report = dir.join(format!("{domain}-{problem}.txt"));
        std::fs::write(&report, &planned.stdout).expect("writes");
        assert_eq!(
            cli_verdict(&dp, &pp, &report),
            Ok(None),
            "{domain}/{problem}"
        );
        let steps: Vec<String> = json(&faber(&["plan", "--json", &dp, &pp]))["plan"]
            .as_array()
            .expect("a plan")
            .iter()
            .map(|s| s.as_str().expect("a step").to_string())
            .collect();
        let (dt, pt) = (
            std::fs::read_to_string(root.join(&dp)).expect("reads"),
            std::fs::read_to_string(root.join(&pp)).expect("reads"),
        );
        let mut sources = SourceMap::new();
        let df = sources.add(dp.clone(), dt.clone());
        let pf = sources.add(pp.clone(), pt.clone());
        let ((d, _), _) = pddl::read_ir(df, &dt, pf, &pt)
            .into_result()
            .expect("the problem reads");
        let mut plans: Vec<(String, Vec<String>)> = Vec::new();
        for i in 0..steps.len() {
            let mut dropped = steps.clone();
            dropped.remove(i);
            plans.push((format!("without step {}", i + 1), dropped));
            if i + 1 < steps.len() {
                let mut swapped = steps.clone();
                swapped.swap(i, i + 1);
                plans.push((format!("steps {} and {} swapped", i + 1, i + 2), swapped));
            }
        }
        for (what, plan) in plans {
            let body: String = plan.iter().map(|s| format!("{s}\n")).collect();
            let file = dir.join("variant.plan");
            std::fs::write(&file, &body).expect("writes");
            let got = cli_verdict(&dp, &pp, &file);
            let want = ir_verdict(&d, &body);
            assert_eq!(got, want, "{domain}/{problem} {what}:\n{body}");
            variants += 1;
            refused += usize::from(got != Ok(None));
            at_a_step += usize::from(matches!(got, Ok(Some(_))));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("{variants} variants: {refused} refused, {at_a_step} of them at a step");
    // Most variants are refused, many of them at a step (not the goal).
    assert!(variants >= 150, "{variants} variants");
    assert!(
        refused * 10 >= variants * 7,
        "{refused} of {variants} refused"
    );
    assert!(
        at_a_step * 2 >= variants,
        "{at_a_step} of {variants} at a step"
    );
}

#[test]
fn standard_input_that_is_not_utf8_is_e0006_for_fmt() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_faber"))
        .args(["fmt", "-"])
        .env("NO_COLOR", "1")
        .current_dir(workspace_root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("faber runs");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(b"module m;\n% caf\xE9\n")
        .expect("writes");
    let out = child.wait_with_output().expect("faber ends");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(out.stdout.is_empty(), "nothing is formatted");
    assert!(
        err.starts_with(
            "[E0006] Error: `<stdin>` is not valid UTF-8: byte 0xE9 at offset 15 (line 2)"
        ),
        "{err}"
    );
}

#[test]
fn the_e0812_examples_are_refused_and_accepted_by_pddl_import() {
    let info = faber_compiler::codes::PDDL
        .iter()
        .find(|c| c.code == "E0812")
        .expect("E0812 is registered");
    let blocks = faber_compiler::codes::examples(info.explanation);
    let [bad, good, ..] = blocks.as_slice() else {
        panic!("E0812 has two examples");
    };
    let dir = temp("e0812");
    let (bad_path, good_path) = (dir.join("bad.pddl"), dir.join("good.pddl"));
    std::fs::write(&bad_path, bad).expect("writes");
    std::fs::write(&good_path, good).expect("writes");
    let arg = |p: &std::path::Path| p.to_str().expect("a UTF-8 temporary path").to_string();
    let refused = faber(&["pddl", "import", "--json", &arg(&bad_path)]);
    let accepted = faber(&["pddl", "import", &arg(&good_path)]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(refused.status.code(), Some(1), "{}", text(&refused.stderr));
    let v = json(&refused);
    assert_eq!(v["command"], "pddl import", "{v}");
    let codes: Vec<&str> = v["diagnostics"]
        .as_array()
        .expect("a list of diagnostics")
        .iter()
        .filter_map(|d| d["code"].as_str())
        .collect();
    assert_eq!(codes, ["E0812"], "{v}");
    assert!(accepted.status.success(), "{}", text(&accepted.stderr));
    assert!(
        text(&accepted.stdout).contains("action light(x: object)"),
        "{}",
        text(&accepted.stdout)
    );
}
