//! The planner on faber's own domains, compiled by the checker: the paper's
//! `tube_pull` (pick up a tool, position it, pull) and blocks world.

use faber_compiler::resolve::NoFiles;
use faber_compiler::{SourceMap, ir};
use faber_plan::{Algorithm, Heuristic, Limits, Options, Outcome, plan, texts, validate};
use std::path::Path;

fn compile(rel: &str) -> ir::Domain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut map = SourceMap::new();
    let root = map.add(path.display().to_string(), text);
    let faber_compiler::Reported {
        value: ir,
        diagnostics: diags,
    } = faber_compiler::compile(&mut map, root, &mut NoFiles);
    let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
    assert!(errors.is_empty(), "{rel} does not compile: {errors:#?}");
    ir.unwrap_or_else(|| panic!("{rel}: no IR"))
}

fn problem<'a>(d: &'a ir::Domain, name: &str) -> &'a ir::Problem {
    d.problems
        .iter()
        .find(|p| d.name(p.name) == name)
        .unwrap_or_else(|| panic!("no problem {name}"))
}

fn solve(
    d: &ir::Domain,
    p: &ir::Problem,
    algorithm: Algorithm,
    heuristic: Heuristic,
) -> Vec<String> {
    let opts = Options {
        algorithm,
        heuristic,
        limits: Limits::default(),
    };
    let r = plan(d, p, &opts).expect("grounds");
    let Outcome::Solved(steps) = &r.outcome else {
        panic!("no plan: {:?}", r.outcome);
    };
    validate(d, p, steps).unwrap_or_else(|f| panic!("{}", f.message(&texts(d, steps, None))));
    steps
        .iter()
        .map(|s| d.name(d.actions[s.schema].name).to_string())
        .collect()
}

#[test]
fn tube_pull_picks_up_a_tool_positions_it_and_pulls() {
    let d = compile("domains/tube_pull/tube_pull.fab");
    let p = problem(&d, "cube_out");
    for (a, h) in [
        (Algorithm::Gbfs, Heuristic::Ff),
        (Algorithm::Astar, Heuristic::LmCut),
    ] {
        let actions = solve(&d, p, a, h);
        assert_eq!(actions.len(), 3, "{actions:?}");
        assert!(actions[0].starts_with("pick"), "{actions:?}");
        assert_eq!(&actions[1..], ["position_tool", "pull"]);
    }
}

#[test]
fn blocks_world_solves_the_sussman_anomaly_optimally() {
    let d = compile("domains/blocks/blocks.fab");
    let p = problem(&d, "sussman");
    assert_eq!(solve(&d, p, Algorithm::Astar, Heuristic::LmCut).len(), 6);
    assert_eq!(solve(&d, p, Algorithm::Astar, Heuristic::Max).len(), 6);
    assert!(solve(&d, p, Algorithm::Gbfs, Heuristic::Add).len() >= 6);
}

#[test]
fn a_rule_in_a_precondition_is_evaluated_in_every_state_and_plans_validate() {
    let d = compile("domains/blocks/tower.fab");
    let p = problem(&d, "mark_top");
    for (a, h) in [
        (Algorithm::Astar, Heuristic::LmCut),
        (Algorithm::Astar, Heuristic::Max),
    ] {
        let actions = solve(&d, p, a, h);
        assert_eq!(actions.len(), 5, "{actions:?}");
        assert_eq!(actions.last().map(String::as_str), Some("mark"));
    }
    for h in [Heuristic::Ff, Heuristic::Add] {
        assert!(solve(&d, p, Algorithm::Gbfs, h).len() >= 5);
    }
}

#[test]
fn a_rule_in_a_goal_is_reached_optimally() {
    let d = compile("domains/blocks/tower.fab");
    let p = problem(&d, "c_over_a");
    assert_eq!(solve(&d, p, Algorithm::Astar, Heuristic::LmCut).len(), 2);
}

#[test]
fn the_validator_rejects_a_step_whose_rule_precondition_does_not_hold() {
    let d = compile("domains/blocks/tower.fab");
    let p = problem(&d, "mark_top");
    let sym = |n: &str| d.symbols.get(n).unwrap_or_else(|| panic!("no symbol {n}"));
    let schema = |n: &str| {
        d.actions
            .iter()
            .position(|a| d.name(a.name) == n)
            .unwrap_or_else(|| panic!("no action {n}"))
    };
    let step = |a: &str, args: &[&str]| faber_plan::Step {
        schema: schema(a),
        args: args.iter().map(|s| sym(s)).collect(),
    };
    // b on c, but a still on the table: a is not above c.
    let steps = [
        step("pick_up", &["b"]),
        step("stack", &["b", "c"]),
        step("mark", &["a", "c"]),
    ];
    let f = validate(&d, p, &steps).expect_err("a is not above c");
    assert_eq!(f.step(), Some(2));
    assert!(f.message(&texts(&d, &steps, None)).contains("above(a, c)"));
}
