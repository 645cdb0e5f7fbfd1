//! The validator: a bad plan names its first failing step and the ground
//! precondition that does not hold; plans in the formats other planners
//! write are read; unknown actions and objects (when the plan file's steps
//! are resolved) and wrong sorts (when they are replayed) are reported.

use faber_compiler::ir::Domain;
use faber_compiler::pddl::{self, plan::read_plan};
use faber_compiler::span::{FileId, SourceMap, Span};
use faber_plan::{Failure, resolve, validate};

const DOMAIN: &str = "(define (domain bw) (:requirements :strips :typing :negative-preconditions)
  (:types block table - object)
  (:predicates (on ?x - block ?y - block) (ontable ?x - block) (clear ?x - block) (handempty) (holding ?x - block))
  (:action pick-up :parameters (?x - block) :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action stack :parameters (?x - block ?y - block) :precondition (and (holding ?x) (clear ?y) (not (on ?x ?y)))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y))))";
const PROBLEM: &str = "(define (problem p) (:domain bw) (:objects a b c - block t - table)
  (:init (clear a) (clear b) (clear c) (ontable a) (ontable b) (ontable c) (handempty))
  (:goal (and (on a b) (on b c))))";

fn domain() -> Domain {
    let ((d, _), _) = pddl::read_ir(FileId(0), DOMAIN, FileId(1), PROBLEM)
        .into_result()
        .expect("reads");
    d
}

/// The plan's steps as written (their texts, as messages show them) and where.
fn written(text: &str) -> (Vec<String>, Vec<Span>) {
    let steps = read_plan(FileId(2), text).value.expect("reads the plan");
    let texts = steps
        .iter()
        .map(|s| faber_plan::step_text(&s.action, s.args.iter().map(String::as_str)))
        .collect();
    (texts, steps.iter().map(|s| s.span).collect())
}

fn check(plan: &str) -> Result<(), Failure> {
    let d = domain();
    let p = &d.problems[0];
    let steps = resolve(
        &d,
        p,
        &read_plan(FileId(2), plan).value.expect("reads the plan"),
    )?;
    validate(&d, p, &steps).map(|_| ())
}

#[test]
fn a_valid_plan_in_other_planners_formats_passes() {
    assert_eq!(
        check("(pick-up b)\n(stack b c)\n(pick-up a)\n(stack a b)\n; cost = 4 (unit cost)\n"),
        Ok(())
    );
    assert_eq!(
        check("0: (PICK-UP B)\n1: (stack b c)\n2.000: (pick-up a) [1]\n3: (stack a b)\n"),
        Ok(())
    );
}

#[test]
fn the_first_failing_step_and_its_precondition_are_named() {
    let plan = "(pick-up b)\n(stack b c)\n(stack a b)\n(pick-up a)\n";
    let f = check(plan).expect_err("step 3 is not applicable");
    assert_eq!(
        f,
        Failure::NotApplicable {
            step: 2,
            precondition: "holding(a)".into(),
            why: None,
        }
    );
    let (texts, spans) = written(plan);
    let d = f.diagnostic(&texts, &spans, Span::new(FileId(2), 0, plan.len()));
    assert_eq!(d.code, "E0809");
    assert_eq!(&plan[d.primary.range()], "(stack a b)");
    assert!(
        d.message.contains("step 3") && d.message.contains("holding(a)"),
        "{}",
        d.message
    );
    // A precondition deleted by an earlier step.
    let f = check("(pick-up b)\n(stack b c)\n(pick-up a)\n(stack a b)\n(pick-up a)\n")
        .expect_err("a is not clear");
    assert!(matches!(f, Failure::NotApplicable { step: 4, .. }), "{f:?}");
}

#[test]
fn an_incomplete_plan_names_the_goal_left_false() {
    let f = check("(pick-up b)\n(stack b c)\n").expect_err("incomplete");
    assert_eq!(
        f,
        Failure::GoalNotReached {
            goal: "on(a, b)".into(),
            why: None,
        }
    );
    let mut map = SourceMap::new();
    let file = map.add("p.plan", "");
    assert_eq!(f.diagnostic(&[], &[], Span::new(file, 0, 0)).code, "E0810");
}

#[test]
fn unknown_actions_objects_and_sorts_are_reported() {
    assert_eq!(check("(fly a)\n"), Err(Failure::UnknownAction { step: 0 }));
    assert_eq!(
        check("(pick-up a b)\n"),
        Err(Failure::Arity {
            step: 0,
            expected: 1
        })
    );
    assert_eq!(
        check("(pick-up z)\n"),
        Err(Failure::UnknownObject {
            step: 0,
            object: "z".into()
        })
    );
    assert!(matches!(
        check("(pick-up t)\n"),
        Err(Failure::WrongSort { step: 0, .. })
    ));
}

#[test]
fn typed_steps_that_do_not_fit_the_domain_are_failures_not_panics() {
    let d = domain();
    let p = &d.problems[0];
    let a = d.symbols.get("a").expect("object a");
    let step = |schema, args| faber_plan::Step { schema, args };
    assert_eq!(
        validate(&d, p, &[step(99, vec![a])]),
        Err(Failure::UnknownAction { step: 0 })
    );
    assert_eq!(
        validate(&d, p, &[step(0, vec![a, a])]),
        Err(Failure::Arity {
            step: 0,
            expected: 1
        })
    );
    // `pick_up` (schema 0) takes a block; the symbol of the action's own
    // name is no object of the problem.
    let pick = d.actions[0].name;
    assert_eq!(
        validate(&d, p, &[step(0, vec![pick])]),
        Err(Failure::UnknownObject {
            step: 0,
            object: "pick_up".into()
        })
    );
}
