//! An IPC domain with derived predicates: the IPC-2004 promela
//! "philosophers" domain (`bench/data/pddl-derived/philosophers`, with its
//! source in `SOURCE.txt`). Its two derived predicates have `exists`,
//! `forall`, `or`, `not` and `=` in their rules, and two actions a
//! `forall` precondition; the reader normalises them into rules of helper
//! derived predicates as Fast Downward does.
//!
//! GBFS with h_FF solves all five problems (two to six philosophers) and
//! faber's validator accepts every plan. h_FF sees the goal's negated
//! derived condition through negated axioms (`blocked` holds when no
//! transition of the process can fire): its initial value is 3 per
//! philosopher, as Fast Downward's h_FF; with the negation dropped it was
//! 0 and the fifth problem took a minute. There is no second opinion from
//! pyperplan here: it does not support derived predicates. Fast Downward
//! does (`plan_bench --derived` compares the two).

use faber_compiler::pddl;
use faber_compiler::span::SourceMap;
use faber_plan::{Algorithm, Heuristic, Options, Outcome, plan, texts, validate};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench/data/pddl-derived/philosophers")
}

fn load(problem: &str) -> faber_compiler::ir::Domain {
    let (dp, pp) = (dir().join("domain.pddl"), dir().join(problem));
    let dt = std::fs::read_to_string(&dp).unwrap_or_else(|e| panic!("{}: {e}", dp.display()));
    let pt = std::fs::read_to_string(&pp).unwrap_or_else(|e| panic!("{}: {e}", pp.display()));
    let mut map = SourceMap::new();
    let df = map.add(dp.display().to_string(), dt.clone());
    let pf = map.add(pp.display().to_string(), pt.clone());
    match pddl::read_ir(df, &dt, pf, &pt).into_result() {
        Ok(((ir, _), _)) => ir,
        Err(e) => panic!("{problem}: {e:#?}"),
    }
}

#[test]
fn gbfs_ff_solves_the_five_philosophers_problems_and_the_validator_accepts_the_plans() {
    // Plan lengths found by GBFS h_FF (9 steps per philosopher; Fast
    // Downward's lama-first finds 18, 27, 68, 93, 102), and the initial
    // h_FF (Fast Downward's h_FF: 6 on p01).
    let expected = [
        ("p01-phil2.pddl", 18, 6),
        ("p02-phil3.pddl", 27, 9),
        ("p03-phil4.pddl", 36, 12),
        ("p04-phil5.pddl", 45, 15),
        ("p05-phil6.pddl", 54, 18),
    ];
    for (problem, length, h0) in expected {
        let ir = load(problem);
        let p = &ir.problems[0];
        let opts = Options {
            algorithm: Algorithm::Gbfs,
            heuristic: Heuristic::Ff,
            ..Options::default()
        };
        let r = plan(&ir, p, &opts).expect("grounds");
        let Outcome::Solved(steps) = &r.outcome else {
            panic!("{problem}: {:?}", r.outcome);
        };
        assert_eq!(steps.len(), length, "{problem}");
        assert_eq!(r.stats.initial_h, Some(h0), "{problem}");
        if let Err(f) = validate(&ir, p, steps) {
            panic!("{problem}: {}", f.message(&texts(&ir, steps, None)));
        }
    }
}

#[test]
fn the_validator_rejects_a_philosophers_plan_cut_short_at_the_derived_goal() {
    let ir = load("p01-phil2.pddl");
    let p = &ir.problems[0];
    let r = plan(&ir, p, &Options::default()).expect("grounds");
    let steps = r.outcome.plan().expect("solved").to_vec();
    let cut = &steps[..steps.len() - 1];
    let f = validate(&ir, p, cut).expect_err("the last philosopher is not blocked yet");
    assert!(
        f.message(&texts(&ir, cut, None)).contains("blocked"),
        "{f:?}"
    );
}

#[test]
fn the_forall_precondition_blocks_a_transition_while_a_queue_is_unsettled() {
    // After a write, the queue is unsettled until its tail advances: no
    // `perform-trans` step may come between (the `forall (?q - queue)
    // (settled ?q)` precondition, through its helper predicate).
    let ir = load("p01-phil2.pddl");
    let p = &ir.problems[0];
    let r = plan(&ir, p, &Options::default()).expect("grounds");
    let steps = r.outcome.plan().expect("solved").to_vec();
    let names = texts(&ir, &steps, None);
    let write = names
        .iter()
        .position(|t| t.starts_with("(queue_write"))
        .expect("a write");
    assert!(names[write + 1].starts_with("(advance_"), "{names:#?}");
    let mut early = steps[..=write].to_vec();
    let perform = steps[write + 1..]
        .iter()
        .zip(&names[write + 1..])
        .find(|(_, n)| n.starts_with("(perform_trans"))
        .map(|(s, _)| s.clone())
        .expect("a transition");
    early.push(perform);
    let f = validate(&ir, p, &early).expect_err("a queue is unsettled");
    assert!(
        f.message(&texts(&ir, &early, None))
            .contains("perform_trans_some_not_1"),
        "{f:?}"
    );
}
