//! Property tests: every plan returned validates; A* plans are no longer
//! than GBFS plans; A* with LM-cut or h_max is as short as uninformed A*
//! (admissibility); all searches agree on unsolvability; the PDDL reader
//! never panics on arbitrary text.

use faber_compiler::ir::{
    self, ActionSchema, Domain, Interner, Literal, PredKind, PredicateDef, Problem, SortDef, Term,
};
use faber_compiler::pddl;
use faber_compiler::span::FileId;
use faber_plan::{Algorithm, Heuristic, Limit, Limits, Options, Outcome, plan, texts, validate};
use proptest::prelude::*;
use std::time::Duration;

/// A random propositional STRIPS task: `nf` facts, actions as (pre, add, del) bit masks.
fn domain(nf: usize, actions: &[(u16, u16, u16)], init: u16, goal: u16) -> Domain {
    let mut symbols = Interner::default();
    let object = symbols.intern("object");
    let facts: Vec<ir::Symbol> = (0..nf).map(|i| symbols.intern(&format!("p{i}"))).collect();
    let atoms = |mask: u16| -> Vec<Term> {
        (0..nf)
            .filter(|i| mask >> i & 1 == 1)
            .map(|i| Term::Atom(facts[i]))
            .collect()
    };
    let mut d = Domain {
        format_version: ir::FORMAT_VERSION,
        name: "random".into(),
        sorts: vec![SortDef {
            name: object,
            parents: vec![],
            values: None,
            builtin: true,
            span: None,
        }],
        ..Domain::default()
    };
    for &f in &facts {
        d.predicates.push(PredicateDef {
            name: f,
            kind: PredKind::Fluent,
            args: vec![],
            arg_names: vec![],
            span: None,
        });
    }
    for (i, &(pre, add, del)) in actions.iter().enumerate() {
        let name = symbols.intern(&format!("a{i}"));
        d.actions.push(ActionSchema {
            name,
            params: vec![],
            pre: atoms(pre)
                .into_iter()
                .map(|atom| Literal {
                    positive: true,
                    atom,
                })
                .collect(),
            add: atoms(add),
            del: atoms(del & !add),
            does: vec![],
            span: None,
        });
    }
    let pname = symbols.intern("p");
    d.problems.push(Problem {
        name: pname,
        scene: None,
        objects: vec![],
        init: atoms(init),
        goal: atoms(goal)
            .into_iter()
            .map(|atom| Literal {
                positive: true,
                atom,
            })
            .collect(),
        span: None,
    });
    d.symbols = symbols;
    d
}

fn run(d: &Domain, algorithm: Algorithm, heuristic: Heuristic) -> Option<usize> {
    let opts = Options {
        algorithm,
        heuristic,
        limits: Limits {
            expansions: Some(100_000),
            ..Limits::default()
        },
    };
    let p = &d.problems[0];
    let r = plan(d, p, &opts).expect("grounds");
    match &r.outcome {
        Outcome::Solved(steps) => {
            if let Err(f) = validate(d, p, steps) {
                panic!(
                    "{:?}/{:?} returned an invalid plan: {}",
                    algorithm,
                    heuristic,
                    f.message(&texts(d, steps, None))
                );
            }
            Some(steps.len())
        }
        Outcome::Unsolvable(_) => None,
        Outcome::Limit(l) => panic!("tiny tasks never hit the limit: {l}"),
    }
}

fn blocks_problem(n: usize, init: &[usize], goal: &[usize]) -> String {
    // `init[i]`/`goal[i]` < i means block i sits on that block, otherwise on the table.
    let name = |i: usize| format!("b{i}");
    let mut s = String::from("(define (problem r) (:domain blocks) (:objects");
    for i in 0..n {
        s.push(' ');
        s.push_str(&name(i));
    }
    s.push_str(") (:init (handempty)");
    let mut covered = vec![false; n];
    for i in 0..n {
        if init[i] < i {
            s.push_str(&format!(" (on {} {})", name(i), name(init[i])));
            covered[init[i]] = true;
        } else {
            s.push_str(&format!(" (ontable {})", name(i)));
        }
    }
    for (i, &c) in covered.iter().enumerate() {
        if !c {
            s.push_str(&format!(" (clear {})", name(i)));
        }
    }
    s.push_str(") (:goal (and");
    for (i, &g) in goal.iter().enumerate().take(n) {
        if g < i {
            s.push_str(&format!(" (on {} {})", name(i), name(g)));
        }
    }
    s.push_str(")))");
    s
}

/// Parents that form towers: each block's support is a lower-numbered block
/// that nothing else sits on yet, or the table.
fn towers(n: usize, choice: &[usize]) -> Vec<usize> {
    let mut top_taken = vec![false; n];
    let mut out = Vec::with_capacity(n);
    for (i, &ch) in choice.iter().enumerate().take(n) {
        let c = ch % (i + 1);
        if c < i && !top_taken[c] {
            top_taken[c] = true;
            out.push(c);
        } else {
            out.push(n);
        }
    }
    out
}

const BLOCKS: &str = "(define (domain blocks) (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x) :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x) :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x ?y) :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x ?y) :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))";

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_strips_tasks_agree_across_searches(
        nf in 2usize..8,
        actions in prop::collection::vec((any::<u16>(), any::<u16>(), any::<u16>()), 1..10),
        init in any::<u16>(),
        goal in any::<u16>(),
    ) {
        let mask = (1u16 << nf) - 1;
        // Sparse preconditions so that many tasks are solvable.
        let actions: Vec<(u16, u16, u16)> = actions.iter().map(|&(p, a, d)| (p & (p >> 3) & mask, a & mask, d & mask)).collect();
        let d = domain(nf, &actions, init & mask, goal & mask);
        let blind = run(&d, Algorithm::Astar, Heuristic::Blind);
        let lmcut = run(&d, Algorithm::Astar, Heuristic::LmCut);
        let hmax = run(&d, Algorithm::Astar, Heuristic::Max);
        prop_assert_eq!(lmcut, blind, "LM-cut is admissible");
        prop_assert_eq!(hmax, blind, "h_max is admissible");
        for h in [Heuristic::Ff, Heuristic::Add, Heuristic::Max, Heuristic::LmCut] {
            let g = run(&d, Algorithm::Gbfs, h);
            prop_assert_eq!(g.is_some(), blind.is_some(), "same solvability with {:?}", h);
            if let (Some(g), Some(b)) = (g, blind) {
                prop_assert!(b <= g, "A* ({b}) no longer than GBFS ({g})");
            }
        }
    }

    #[test]
    fn random_blocks_problems_plan_validly_and_astar_is_optimal(
        n in 2usize..6,
        ci in prop::collection::vec(any::<usize>(), 6),
        cg in prop::collection::vec(any::<usize>(), 6),
    ) {
        let text = blocks_problem(n, &towers(n, &ci), &towers(n, &cg));
        let ((d, _), _) = pddl::read_ir(FileId(0), BLOCKS, FileId(1), &text).into_result().expect("reads");
        let gbfs = run(&d, Algorithm::Gbfs, Heuristic::Ff).expect("blocks world is always solvable");
        let astar = run(&d, Algorithm::Astar, Heuristic::LmCut).expect("solvable");
        let hmax = run(&d, Algorithm::Astar, Heuristic::Max).expect("solvable");
        prop_assert!(astar <= gbfs);
        prop_assert_eq!(astar, hmax);
    }

    #[test]
    fn the_pddl_reader_never_panics(text in "[()a-z?: \\-\\n;]{0,200}") {
        let _ = pddl::read::read_domain(FileId(0), &text).into_result();
        let _ = pddl::plan::read_plan(FileId(0), &text).into_result();
    }
}

#[test]
fn an_exhausted_search_space_is_reported_as_no_plan_not_as_a_limit() {
    // p0 can become p1 or p2 but not both: relaxed reachable, really unsolvable.
    let d = domain(
        3,
        &[(0b001, 0b010, 0b001), (0b001, 0b100, 0b001)],
        0b001,
        0b110,
    );
    for (a, h) in [
        (Algorithm::Gbfs, Heuristic::Ff),
        (Algorithm::Astar, Heuristic::LmCut),
    ] {
        let r = plan(
            &d,
            &d.problems[0],
            &Options {
                algorithm: a,
                heuristic: h,
                limits: Limits::default(),
            },
        )
        .expect("grounds");
        assert!(
            matches!(r.outcome, Outcome::Unsolvable(_)),
            "{:?}",
            r.outcome
        );
        let reason = r.outcome.reason();
        assert!(
            reason
                .as_deref()
                .is_some_and(|m| m.starts_with("no plan exists")),
            "{reason:?}"
        );
    }
    // A goal no action can reach is found during grounding.
    let d = domain(3, &[(0b001, 0b010, 0)], 0b001, 0b100);
    let r = plan(&d, &d.problems[0], &Options::default()).expect("grounds");
    assert!(
        matches!(&r.outcome, Outcome::Unsolvable(why) if why.contains("p2")),
        "{:?}",
        r.outcome
    );
}

#[test]
fn limits_end_the_search_with_a_message_naming_the_limit() {
    // All six blocks on the table, the goal one tower: blind A* needs thousands of expansions.
    let text = blocks_problem(
        6,
        &towers(6, &[0, 1, 2, 3, 4, 5]),
        &towers(6, &[0, 0, 1, 2, 3, 4]),
    );
    let ((d, _), _) = pddl::read_ir(FileId(0), BLOCKS, FileId(1), &text)
        .into_result()
        .expect("reads");
    let p = &d.problems[0];
    let cases = [
        (
            Limits {
                expansions: Some(10),
                ..Limits::default()
            },
            Limit::Expansions(10),
            "expansion limit of 10",
        ),
        (
            Limits {
                time: Some(Duration::ZERO),
                ..Limits::default()
            },
            Limit::Time(Duration::ZERO),
            "time limit",
        ),
        (
            Limits {
                memory: Some(1),
                ..Limits::default()
            },
            Limit::Memory(1),
            "memory limit",
        ),
    ];
    for (limits, limit, words) in cases {
        let opts = Options {
            algorithm: Algorithm::Astar,
            heuristic: Heuristic::Blind,
            limits,
        };
        let r = plan(&d, p, &opts).expect("grounds");
        assert_eq!(r.outcome, Outcome::Limit(limit));
        let reason = r.outcome.reason();
        assert!(
            reason.as_deref().is_some_and(|m| m.contains(words)),
            "{reason:?}"
        );
    }
}

#[test]
fn planning_is_deterministic() {
    let text = blocks_problem(
        5,
        &towers(5, &[0, 0, 1, 0, 3]),
        &towers(5, &[0, 0, 0, 2, 1]),
    );
    let ((d, _), _) = pddl::read_ir(FileId(0), BLOCKS, FileId(1), &text)
        .into_result()
        .expect("reads");
    for (a, h) in [
        (Algorithm::Gbfs, Heuristic::Ff),
        (Algorithm::Astar, Heuristic::LmCut),
        (Algorithm::Gbfs, Heuristic::Add),
    ] {
        let o = Options {
            algorithm: a,
            heuristic: h,
            limits: Limits::default(),
        };
        let first = plan(&d, &d.problems[0], &o).expect("grounds");
        for _ in 0..3 {
            let again = plan(&d, &d.problems[0], &o).expect("grounds");
            assert_eq!(again.outcome, first.outcome);
            assert_eq!(again.stats.expanded, first.stats.expanded);
        }
    }
}
