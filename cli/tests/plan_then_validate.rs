//! `faber plan D P > plan.txt && faber validate D P plan.txt`: the
//! planner's own report, saved as it prints it, validates against the same
//! domain and problem — the tube_pull domain and IPC problems of
//! `bench/data/pddl`, as text and as `--json` — and the same report with
//! one step removed does not.

use crate::common::{faber, text};
use std::process::Output;

/// Plans, saves the report, validates it; returns the report and the
/// validator's output.
fn plan_then_validate(domain: &str, problem: &str, tag: &str) -> (String, Output) {
    let plan = faber(&["plan", domain, problem]);
    assert!(
        plan.status.success(),
        "faber plan {domain} {problem} fails: {}",
        text(&plan.stderr)
    );
    let report = text(&plan.stdout);
    assert!(report.starts_with("plan for `"), "{report}");
    let dir = std::env::temp_dir().join(format!("faber_plan_validate_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join(format!("{tag}.txt"));
    std::fs::write(&file, &report).expect("writable");
    let path = file.to_string_lossy().into_owned();
    let v = faber(&["validate", domain, problem, &path]);
    (report, v)
}

#[test]
fn the_planners_report_validates() {
    let cases = [
        ("domains/tube_pull/tube_pull.fab", "cube_out", "tube_pull"),
        (
            "bench/data/pddl/blocks/domain.pddl",
            "bench/data/pddl/blocks/probBLOCKS-6-0.pddl",
            "blocks_6_0",
        ),
        (
            "bench/data/pddl/gripper/domain.pddl",
            "bench/data/pddl/gripper/prob01.pddl",
            "gripper_01",
        ),
        (
            "bench/data/pddl/logistics00/domain.pddl",
            "bench/data/pddl/logistics00/probLOGISTICS-4-0.pddl",
            "logistics_4_0",
        ),
    ];
    for (domain, problem, tag) in cases {
        let (report, v) = plan_then_validate(domain, problem, tag);
        let steps = report
            .lines()
            .filter(|l| l.trim_start().split_once(". (").is_some())
            .count();
        assert!(steps > 0, "{tag}: no steps in\n{report}");
        assert!(
            v.status.success(),
            "{tag}: the report does not validate:\n{report}\n{}",
            text(&v.stderr)
        );
        assert!(
            text(&v.stdout).starts_with(&format!("valid: {steps} step(s) reach the goal")),
            "{tag}: {}",
            text(&v.stdout)
        );
    }
}

#[test]
fn the_planners_json_report_validates() {
    let (domain, problem) = (
        "bench/data/pddl/gripper/domain.pddl",
        "bench/data/pddl/gripper/prob02.pddl",
    );
    let plan = faber(&["plan", "--json", domain, problem]);
    assert!(plan.status.success(), "{}", text(&plan.stderr));
    let report: serde_json::Value = serde_json::from_slice(&plan.stdout).expect("JSON");
    let steps = report["plan"].as_array().map_or(0, Vec::len);
    assert!(steps > 0, "{report}");
    let dir = std::env::temp_dir().join(format!("faber_plan_validate_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("gripper_02.json");
    std::fs::write(&file, &plan.stdout).expect("writable");
    let v = faber(&["validate", domain, problem, &file.to_string_lossy()]);
    assert!(v.status.success(), "{}", text(&v.stderr));
    assert!(
        text(&v.stdout).starts_with(&format!("valid: {steps} step(s)")),
        "{}",
        text(&v.stdout)
    );
}

#[test]
fn a_report_with_a_step_removed_is_refused() {
    let (report, _) = plan_then_validate(
        "bench/data/pddl/blocks/domain.pddl",
        "bench/data/pddl/blocks/probBLOCKS-4-0.pddl",
        "blocks_4_0",
    );
    let cut: String = report
        .split_inclusive('\n')
        .filter(|l| !l.trim_start().starts_with("2. ("))
        .collect();
    let dir = std::env::temp_dir().join(format!("faber_plan_validate_{}", std::process::id()));
    let file = dir.join("blocks_4_0_cut.txt");
    std::fs::write(&file, &cut).expect("writable");
    let v = faber(&[
        "validate",
        "bench/data/pddl/blocks/domain.pddl",
        "bench/data/pddl/blocks/probBLOCKS-4-0.pddl",
        &file.to_string_lossy(),
    ]);
    assert_eq!(v.status.code(), Some(1), "{}", text(&v.stderr));
    assert!(
        text(&v.stderr).contains("[E0807]") && text(&v.stderr).contains("but lists 9 step(s)"),
        "{}",
        text(&v.stderr)
    );
}
