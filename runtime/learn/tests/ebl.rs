//! The initial hypothesis by explanation-based learning on the paper's
//! demonstration: it must be `domains/tube_pull/expected/initial.fab`'s up
//! to variable names and literal order; the errors of a bad learning task.

use faber_ir::ir::{self, Extent, Term};
use faber_learn::{Background, LearnError, clause, ebl};

fn show(bg: &Background, c: &ir::Clause) -> String {
    let d = bg.domain();
    let lits = clause::literals(bg, &c.body);
    let name = |v: u32| {
        c.var_names
            .get(v as usize)
            .map_or(format!("_{v}"), |s| d.symbols.name(*s).to_string())
    };
    fn term(d: &ir::Domain, t: &Term, name: &dyn Fn(u32) -> String) -> String {
        match t {
            Term::Var(v) => name(*v),
            Term::Atom(a) => d.symbols.name(*a).to_string(),
            Term::Int(i) => i.to_string(),
            Term::Float(x) => x.to_string(),
            Term::Str(s) => format!("{s:?}"),
            Term::Compound(f, a) => format!(
                "{}({})",
                d.symbols.name(*f),
                a.iter()
                    .map(|x| term(d, x, name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
    let body: Vec<String> = lits.iter().map(|l| term(d, l, &name)).collect();
    format!(
        "{} :-\n    {}",
        term(d, &c.head, &name),
        body.join(",\n    ")
    )
}

fn mirrored(s: &ir::State) -> ir::State {
    let mut m = s.clone();
    for (_, e) in &mut m.extents {
        *e = Extent {
            xmin: -e.xmax,
            xmax: -e.xmin,
            ..*e
        };
    }
    m
}

#[test]
fn the_initial_hypothesis_is_the_papers() {
    let d = faber_tests::compile_shipped("domains/tube_pull/expected/initial.fab");
    let mut bg = Background::new(&d).expect("the engine loads the domain");
    let task = &d.learning[0];
    let h = ebl::initial_for_task(&mut bg, task).expect("an initial hypothesis");
    let want = &d.hypotheses[0];
    assert_eq!(h.concept, want.concept);
    assert!(
        clause::variant(&bg, &h.hs, &want.hs),
        "hs:\n{}\nexpected:\n{}",
        show(&bg, &h.hs),
        show(&bg, &want.hs)
    );
    assert_eq!(clause::literals(&bg, &h.hs.body).len(), 14);
    assert!(
        clause::variant(&bg, &h.hg, &want.hg),
        "hg: {}",
        show(&bg, &h.hg)
    );
    assert_eq!(h.examples.len(), 1);
    assert_eq!(h.examples[0].atom, want.examples[0].atom);
    assert_eq!(h.examples[0].label, ir::Label::Positive);
    // the engine agrees: hs covers the teacher's example
    assert!(
        bg.covers(&h.hs, &h.examples[0].atom, &h.examples[0].state)
            .expect("no engine error")
    );
}

#[test]
fn variables_are_named_by_role() {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut bg = Background::new(&d).expect("the engine loads the domain");
    let h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("an initial hypothesis");
    let names: Vec<&str> =
        h.hs.var_names
            .iter()
            .map(|s| bg.domain().symbols.name(*s))
            .collect();
    assert_eq!(names, ["Handle", "Cube", "Hook", "Tube"]);
}

#[test]
fn the_mirrored_state_gives_the_left_literals() {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut bg = Background::new(&d).expect("the engine loads the domain");
    let demo = &d.demos[0];
    let concept = d.symbols.get("tool_pose").expect("tool_pose");
    let atom = ebl::demo_example(&d, demo, concept).expect("the demo's example");
    let c = ebl::saturate(&mut bg, &atom, &mirrored(&demo.state)).expect("a bottom clause");
    let text = show(&bg, &c);
    for want in [
        "in_tube_side(Cube, Tube, left)",
        "in_tube_side(Hook, Tube, left)",
        "touching(Handle, Cube, left)",
        "touching(Hook, Cube, back)",
        // structure does not change with the state
        "attached_side(Handle, Hook, right)",
    ] {
        assert!(text.contains(want), "{want} missing from\n{text}");
    }
    for not in [
        "in_tube_side(Cube, Tube, right)",
        "touching(Handle, Cube, right)",
    ] {
        assert!(!text.contains(not), "{not} in\n{text}");
    }
}

#[test]
fn a_concept_that_is_not_an_effect_of_the_demo_is_an_error_at_the_demo() {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut bg = Background::new(&d).expect("the engine loads the domain");
    let demo = &d.demos[0];
    let other = d.symbols.get("out_of_tube").expect("out_of_tube");
    let e = ebl::initial(&mut bg, demo, other).expect_err("out_of_tube is pull's effect");
    assert!(matches!(e, LearnError::ConceptNotAnEffect { .. }), "{e:?}");
    assert_eq!(e.span(), demo.span);
    assert!(e.span().is_some());
    assert!(e.to_string().contains("out_of_tube"), "{e}");
}

#[test]
fn a_missing_demo_is_an_error_at_the_task() {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut bg = Background::new(&d).expect("the engine loads the domain");
    let mut task = d.learning[0].clone();
    task.demo = d.symbols.get("cube").expect("a symbol that names no demo");
    let e = ebl::initial_for_task(&mut bg, &task).expect_err("no demo named cube");
    assert!(matches!(e, LearnError::DemoMissing { .. }), "{e:?}");
    assert_eq!(e.span(), task.span);
}
