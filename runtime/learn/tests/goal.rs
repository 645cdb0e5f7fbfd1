//! The scenario's success test is the problem's goal, judged on a state
//! by each literal's numeric meaning: on the shipped tube_pull domain, the
//! goal `out_of_tube(cube, tube)` holds when the cube lies wholly in front
//! of the tube and not before; a state that does not show the cube cannot
//! be judged; and a goal of a fluent (which no camera sees) is refused
//! with the literal named.

use faber_ir::ir::{Domain, Extent, PredKind, State};
use faber_learn::scenario::{Scenario, Unjudgeable};
use faber_tests::compile_shipped;

/// The tube_pull state with the cube's extent `cube` (None: not seen).
fn state(d: &Domain, cube: Option<Extent>) -> State {
    let s = |n: &str| d.symbols.get(n).expect("a symbol");
    let tube = Extent {
        xmin: -0.1,
        ymin: 0.5,
        xmax: 0.1,
        ymax: 0.8,
    };
    let mut extents = vec![(s("tube"), tube)];
    if let Some(c) = cube {
        extents.push((s("cube"), c));
    }
    State {
        name: s("tube"),
        extents,
    }
}

fn cube_at(ymin: f64) -> Extent {
    Extent {
        xmin: 0.025,
        ymin,
        xmax: 0.075,
        ymax: ymin + 0.05,
    }
}

#[test]
fn the_goal_holds_when_the_cube_is_wholly_in_front_of_the_tube() {
    let d = compile_shipped("domains/tube_pull/tube_pull.fab");
    let s = Scenario::of_problem(d.clone(), Some("cube_out"), None).expect("a scenario");
    assert_eq!(s.goal().len(), 1);
    for (ymin, out) in [(0.7, false), (0.47, false), (0.45, true), (0.2, true)] {
        let j = s.judge(&state(&d, Some(cube_at(ymin)))).expect("judged");
        assert_eq!(j.achieved, out, "cube from y {ymin}: {j:?}");
        assert_eq!(j.literals.len(), 1);
        assert_eq!(s.success(&state(&d, Some(cube_at(ymin)))), out);
    }
    let unseen = s.judge(&state(&d, None));
    assert!(
        matches!(&unseen, Err(Unjudgeable::NotSeen { object, .. }) if object == "cube"),
        "{unseen:?}"
    );
    assert!(!s.shows(&state(&d, None)));
    assert!(s.shows(&state(&d, Some(cube_at(0.7)))));
    assert!(s.judgeable().is_ok());
}

#[test]
fn a_goal_no_camera_sees_is_refused_naming_its_literal() {
    let mut d = compile_shipped("domains/tube_pull/tube_pull.fab");
    // The goal's predicate made a fluent, as tube_pull had it before.
    let id = d.predicate("out_of_tube", 2).expect("declared");
    d.predicates[id.0 as usize].kind = PredKind::Fluent;
    let s = Scenario::of_problem(d.clone(), Some("cube_out"), None).expect("a scenario");
    let e = s.judgeable().expect_err("a fluent has no numeric meaning");
    let faber_learn::scenario::ScenarioError::Goal(e) = e else {
        panic!("{e:?}")
    };
    assert!(
        matches!(&e, Unjudgeable::NoMeaning { literal, kind } if literal == "out_of_tube(cube, tube)" && *kind == "a fluent"),
        "{e:?}"
    );
    assert!(e.to_string().contains("declare it `spatial`"), "{e}");
    assert!(!s.success(&state(&d, Some(cube_at(0.2)))));
}
