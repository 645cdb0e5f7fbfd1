//! The syntax of imports, scene variants, problems in scenes and
//! existential goals: each form parses to what it says and prints in one
//! canonical layout that parses back to the same tree.

use faber_compiler::FileId;
use faber_compiler::ast::{Item, Module, StateRef};
use faber_compiler::print;
use faber_compiler::syntax::parse;

fn parse_ok(text: &str) -> Module {
    let (m, d) = parse(FileId(0), text);
    assert!(d.is_empty(), "{text}: {d:#?}");
    m
}

/// Prints `text` and checks the printed text parses back to the same tree.
fn printed(text: &str) -> String {
    let m = parse_ok(text);
    let out = print::module(&m, text);
    let back = parse_ok(&out);
    assert_eq!(back.without_spans().items, m.without_spans().items, "{out}");
    out
}

#[test]
fn a_use_imports_by_name_or_under_an_alias() {
    let m = parse_ok("use \"d.fab\"::{a, b};\nuse \"e.fab\" as e;\nuse \"f.fab\";\n");
    let uses: Vec<_> = m
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Use(u) => Some(u),
            _ => None,
        })
        .collect();
    let names = |i: usize| {
        uses[i]
            .names
            .as_ref()
            .map(|ns| ns.iter().map(|n| n.name.as_str()).collect::<Vec<_>>())
    };
    assert_eq!(names(0), Some(vec!["a", "b"]));
    assert_eq!(uses[1].alias.as_ref().map(|a| a.name.as_str()), Some("e"));
    assert!(uses[2].alias.is_none() && uses[2].names.is_none());
    assert_eq!(
        printed("use   \"d.fab\" :: { a ,b } ;\nuse \"e.fab\"   as e;\n"),
        "use \"d.fab\"::{a, b};\nuse \"e.fab\" as e;\n"
    );
}

#[test]
fn a_scene_variant_and_a_problem_in_a_scene_keep_their_qualified_names() {
    let text = "scene near = tp::tube_world with {\n    cube at (0.05, 0.575, 0.025);\n}\n\nproblem p in tp::near {\n    goal: out(cube);\n}\n";
    assert_eq!(printed(text), text);
    let m = parse_ok(text);
    let Some(Item::Scene(s)) = m.items.first() else {
        panic!("no scene in {m:#?}");
    };
    assert_eq!(
        s.base.as_ref().map(|b| b.name.as_str()),
        Some("tp::tube_world")
    );
}

#[test]
fn an_existential_goal_prints_its_sorts_as_declarations_do() {
    let out = printed(
        "problem p in s {\n    goal: out(C) where C : cube, in_tube(C, tube), not held(C);\n}\n",
    );
    assert!(
        out.contains("goal: out(C) where C: cube, in_tube(C, tube), not held(C);"),
        "{out}"
    );
}

#[test]
fn an_inline_state_may_end_with_a_semicolon_as_a_named_one_does() {
    let text = "demo d {\n    action a(x);\n    state { x: (0.0, 0.0, 0.1, 0.1); };\n}\n";
    let m = parse_ok(text);
    let Some(Item::Demo(d)) = m.items.first() else {
        panic!("no demo in {m:#?}");
    };
    assert!(matches!(d.state, Some(StateRef::Inline(..))));
    assert!(!printed(text).contains("};"));
}
