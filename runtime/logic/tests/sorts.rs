//! Sorts at run time: a database loaded from a domain lets a spatial
//! literal's object arguments range only over the state's objects of their
//! parameters' sorts, and fails a bound argument of another sort, as the
//! checker demands of clauses; a database without a domain tries every
//! object. Also the hypothesis test of `coverage`: hs and hg on labelled
//! examples.

use faber_compiler::resolve::NoFiles;
use faber_compiler::{SourceMap, ir};
use faber_logic::toplevel;
use faber_logic::{Covered, Database, ExampleTest, Options, StateIndex, test_hypothesis};

const DOMAIN: &str = "module tiny;
use std::geometry;
use std::tools;
sort cube <: object;
sort table <: object;
object bench: table;
object tube: tube;
object cube: cube;
tool stick {
    part handle: bar(0.40, 0.02, 0.02);
}
state on_bench {
    bench: (-0.6, 0.2, 0.6, 1.0);
    tube: (-0.1, 0.5, 0.1, 0.8);
    cube: (0.025, 0.7, 0.075, 0.75);
    stick_handle: (0.3, 0.3, 0.32, 0.7);
}
derived in_any_tube(o: object);
in_any_tube(O) :- in_tube(O, _).
hypothesis in_any_tube {
    hg: in_any_tube(O) :- true.
    hs: in_any_tube(O) :- in_tube(O, T), in_tube_side(O, T, right).
    example 1 positive sim: in_any_tube(cube) in on_bench;
    example 2 negative sim: in_any_tube(stick_handle) in on_bench;
}
";

fn domain() -> ir::Domain {
    let mut sources = SourceMap::new();
    let root = sources.add("tiny.fab", DOMAIN);
    let faber_compiler::Reported {
        value: d,
        diagnostics: diags,
    } = faber_compiler::compile(&mut sources, root, &mut NoFiles);
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:#?}");
    d.expect("the domain checks")
}

/// All answers of `goal` in the domain's state, as `['X'=…]` lists.
fn ask(db: &mut Database, state: &StateIndex, goal: &str) -> Vec<String> {
    let q = db.query_text(goal).value.expect("the goal reads");
    db.solve(&q, Options::default(), Some(state.clone()))
        .map(|a| toplevel::format_bindings_list(db, &a.expect("no engine error")))
        .collect()
}

fn loaded() -> (Database, StateIndex) {
    let d = domain();
    let db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
    let state = StateIndex::new(&d.states[0]);
    (db, state)
}

#[test]
fn an_unbound_tube_argument_ranges_over_tubes_only() {
    let (mut db, s) = loaded();
    // the bench is not a tube, so the cube is in exactly one: no `T = bench`
    assert_eq!(ask(&mut db, &s, "in_tube(cube, T)"), ["['T'=tube]"]);
    assert_eq!(
        ask(&mut db, &s, "in_tube(O, T)"),
        ["['O'=tube,'T'=tube]", "['O'=cube,'T'=tube]"]
    );
    // only the tube can be in itself
    assert_eq!(ask(&mut db, &s, "in_tube(X, X)"), ["['X'=tube]"]);
}

#[test]
fn a_bound_argument_of_another_sort_fails() {
    let (mut db, s) = loaded();
    assert!(ask(&mut db, &s, "in_tube(cube, bench)").is_empty());
    assert_eq!(ask(&mut db, &s, "in_tube(cube, tube)"), ["[]"]);
}

#[test]
fn parts_of_tools_have_the_sort_part() {
    let d = domain();
    let sorts = faber_logic::ObjectSorts::of_domain(&d);
    let handle = d.symbols.get("stick_handle").expect("a part object");
    let part = d.sort_named("part").expect("std::tools declares part");
    let tube = d.sort_named("tube").expect("std::geometry declares tube");
    let object = d.sort_named("object").expect("built in");
    assert_eq!(sorts.sort_of(handle), Some(part));
    assert!(sorts.fits(handle, object));
    assert!(!sorts.fits(handle, tube));
}

#[test]
fn an_undeclared_object_counts_as_an_object_only() {
    let (mut db, s) = loaded();
    let mut named: Vec<(String, ir::Extent)> = vec![];
    for o in s.objects() {
        let e = *s.get(o).expect("listed");
        named.push((db.symbols().name(o).to_string(), e));
    }
    named.push((
        "pipe".into(),
        ir::Extent {
            xmin: -0.5,
            ymin: 0.2,
            xmax: 0.5,
            ymax: 1.0,
        },
    ));
    let s = StateIndex::from_named(&mut db, named.iter().map(|(n, e)| (n.as_str(), *e)));
    // `pipe` (from a simulator, say) is an object but no tube: though the
    // cube lies within its extent, nothing is in it
    assert_eq!(ask(&mut db, &s, "in_tube(cube, T)"), ["['T'=tube]"]);
    assert!(ask(&mut db, &s, "in_tube(O, pipe)").is_empty());
    assert_eq!(
        ask(&mut db, &s, "in_tube(pipe, pipe)"),
        Vec::<String>::new()
    );
}

#[test]
fn a_database_without_a_domain_tries_every_object() {
    let d = domain();
    let mut db = Database::with_symbols(d.symbols.clone());
    for def in &d.spatial {
        db.add_spatial(d.pred(def.pred).name, def.clone());
    }
    let s = StateIndex::new(&d.states[0]);
    // Prolog has no sorts: the bench is a "tube", and so is the cube itself
    assert_eq!(
        ask(&mut db, &s, "in_tube(cube, T)"),
        ["['T'=bench]", "['T'=tube]", "['T'=cube]"]
    );
}

#[test]
fn a_hypothesis_test_reports_both_boundaries_per_example() {
    let d = domain();
    let mut db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
    let h = &d.hypotheses[0];
    let tests = test_hypothesis(&mut db, h, Options::default(), None).expect("no engine error");
    let both = Covered { hs: true, hg: true };
    let hg_only = Covered {
        hs: false,
        hg: true,
    };
    assert_eq!(
        tests,
        [
            ExampleTest {
                index: 0,
                own: both,
                given: None
            },
            ExampleTest {
                index: 1,
                own: hg_only,
                given: None
            },
        ]
    );
    // the positive example agrees; hg = true covers the negative one, which
    // a consistent version space must not
    assert!(tests[0].own.agrees(h.examples[0].label));
    assert!(!tests[1].own.agrees(h.examples[1].label));
}

#[test]
fn a_hypothesis_test_also_runs_in_a_given_state() {
    let d = domain();
    let mut db = Database::from_domain(&d).unwrap_or_else(|e| panic!("{e:?}"));
    let mut moved = d.states[0].clone();
    for (o, e) in &mut moved.extents {
        if d.name(*o) == "cube" {
            e.xmin = -0.075;
            e.xmax = -0.025;
        }
    }
    let given = StateIndex::new(&moved);
    let tests = test_hypothesis(&mut db, &d.hypotheses[0], Options::default(), Some(&given))
        .expect("no engine error");
    // the cube moved to the tube's left half: hs (right half) no longer covers
    assert_eq!(
        tests[0].given,
        Some(Covered {
            hs: false,
            hg: true
        })
    );
    assert_eq!(tests[0].own, Covered { hs: true, hg: true });
}
