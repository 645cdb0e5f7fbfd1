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
    let (ir, diags) = faber_compiler::compile(&mut map, root, &mut NoFiles);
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
