//! The backends' registry of codes (`faber_world::codes::BACKEND`) keeps
//! the format of every registry, and each example does what it says: the
//! erroneous one declares a behaviour the simulator cannot run (W1101),
//! the corrected one none. And `docs/backends.md` lists every primitive
//! with its arguments.

use faber_compiler::SourceMap;
use faber_compiler::codes::{examples, format_problems};
use faber_compiler::resolve::NoFiles;
use faber_sim::PRIMITIVES;
use faber_world::codes::BACKEND;
use faber_world::unbound;

/// The behaviours of `text` the simulator cannot run.
fn unbound_in(text: &str) -> Vec<String> {
    let mut map = SourceMap::new();
    let root = map.add("example.fab", text);
    let r = faber_compiler::compile(&mut map, root, &mut NoFiles);
    let d = r
        .value
        .unwrap_or_else(|| panic!("{text}: {:#?}", r.diagnostics));
    unbound(&d, &PRIMITIVES)
        .into_iter()
        .map(|u| u.behaviour)
        .collect()
}

#[test]
fn the_registry_keeps_the_format_and_every_example_does_what_it_says() {
    let problems = format_problems(BACKEND, |c| c.starts_with("W11") && c.len() == 5);
    assert!(problems.is_empty(), "{problems:#?}");
    for c in BACKEND {
        let ex = examples(c.explanation);
        assert_eq!(
            ex.len(),
            2,
            "{}: an erroneous and a corrected example",
            c.code
        );
        assert!(
            !unbound_in(&ex[0]).is_empty(),
            "{}: the erroneous example is clean",
            c.code
        );
        assert_eq!(unbound_in(&ex[1]), Vec::<String>::new(), "{}", c.code);
    }
}

#[test]
fn a_behaviour_with_other_arguments_is_unbound_and_the_stdlibs_are_bound() {
    let wrong =
        "module w;\nbehaviour pull_back(t: object);\nbehaviour lift(t: object, height: number);\n";
    assert_eq!(unbound_in(wrong), ["pull_back"]);
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    assert!(unbound(&d, &PRIMITIVES).is_empty());
}

#[test]
fn the_docs_list_every_primitive_with_its_arguments() {
    let doc = std::fs::read_to_string(faber_tests::workspace_root().join("docs/backends.md"))
        .expect("docs/backends.md");
    for p in &PRIMITIVES {
        assert!(
            doc.contains(&format!("`{}`", p.signature())),
            "docs/backends.md does not list `{}`",
            p.signature()
        );
    }
}
