//! Unit tests of the engine: unification, indexing, cut and negation,
//! limits, deep recursion and long lists, assert/retract, spatial
//! predicates on hand-made states, coverage tests, top-level printing and
//! the top-level session, engine errors and load problems as diagnostics,
//! states interned by name.

use faber_compiler::ir::{
    self, Attr, Constraint, Extent, LinExpr, PredId, Rel, SortId, SpatialBody, SpatialDef, State,
};
use faber_logic::toplevel::{self, Reply, Session};
use faber_logic::{Database, EngineError, Options, StateIndex};

fn db(program: &str) -> Database {
    let mut db = Database::new();
    let r = db.consult_text("t.pl", program);
    assert!(
        r.diagnostics.is_empty(),
        "program does not load: {:?}",
        r.diagnostics
    );
    db
}

/// All answers as `['X'=…]` lists, or the error's formal term.
fn ask_with(db: &mut Database, goal: &str, opts: Options) -> Result<Vec<String>, EngineError> {
    let q = db.query_text(goal).value.expect("goal reads");
    let mut out = Vec::new();
    for a in db.solve(&q, opts, None) {
        out.push(toplevel::format_bindings_list(db, &a?));
    }
    Ok(out)
}

fn ask(db: &mut Database, goal: &str) -> Vec<String> {
    ask_with(db, goal, Options::default()).expect("no error")
}

#[test]
fn unification_binds_shares_and_fails() {
    let mut d = db("");
    assert_eq!(ask(&mut d, "f(X, b) = f(a, Y)"), ["['X'=a,'Y'=b]"]);
    assert_eq!(ask(&mut d, "f(X, X) = f(a, Y)"), ["['X'=a,'Y'=a]"]);
    assert!(ask(&mut d, "f(X, X) = f(a, b)").is_empty());
    assert_eq!(ask(&mut d, "[H|T] = [1,2,3]"), ["['H'=1,'T'=[2,3]]"]);
    assert!(ask(&mut d, "f(a) = g(a)").is_empty());
    assert!(ask(&mut d, "1 = 1.0").is_empty());
    // occurs check: off by default, on in unify_with_occurs_check/2 and the option
    assert!(ask(&mut d, "unify_with_occurs_check(X, f(X))").is_empty());
    let oc = Options {
        occurs_check: true,
        ..Options::default()
    };
    assert!(ask_with(&mut d, "X = f(X)", oc).expect("runs").is_empty());
    // \= leaves no bindings behind
    assert_eq!(ask(&mut d, "\\+ X = a, X = b"), Vec::<String>::new());
    assert_eq!(ask(&mut d, "f(X) \\= g(X), X = b"), ["['X'=b]"]);
}

#[test]
fn first_argument_indexing_selects_clauses_in_order() {
    let mut d = db("p(a, 1). p(b, 2). p(X, 3) :- X = c. p(a, 4). p([_|_], 5). p(f(_), 6).");
    assert_eq!(
        ask(&mut d, "p(a, N)"),
        ["['N'=1]", "['N'=4]"].map(String::from)
    );
    assert_eq!(ask(&mut d, "p(c, N)"), ["['N'=3]"].map(String::from));
    assert_eq!(ask(&mut d, "p([x], N)"), ["['N'=5]"].map(String::from));
    assert_eq!(ask(&mut d, "p(f(y), N)"), ["['N'=6]"].map(String::from));
    assert!(ask(&mut d, "p(zzz, N)").is_empty());
    assert_eq!(
        ask(&mut d, "findall(N, p(_, N), L)")[0],
        "['N'=A,'L'=[1,2,3,4,5,6]]"
    );
}

#[test]
fn many_facts_index_through_the_hash_map() {
    let facts: String = (0..2000).map(|i| format!("f({i}, v{i}).\n")).collect();
    let mut d = db(&facts);
    assert_eq!(ask(&mut d, "f(1234, V)"), ["['V'=v1234]"]);
    let opts = Options {
        max_steps: Some(10),
        ..Options::default()
    };
    // one call, not a scan of 2000 clauses
    assert_eq!(
        ask_with(&mut d, "f(1999, V)", opts).expect("indexed"),
        ["['V'=v1999]"]
    );
}

#[test]
fn cut_prunes_clause_alternatives_and_is_local_in_call_and_conditions() {
    let mut d = db("a(1). a(2). a(3).
        t1(X) :- a(X), !.
        t2(X) :- call((a(X), !)).
        t3(X) :- ( a(X), ! -> true ; true ).
        t4(X) :- ( a(X), X > 1, ! ; X = 9 ).
        t5(X) :- t1(X).
        t5(7).");
    assert_eq!(ask(&mut d, "t1(X)"), ["['X'=1]"]);
    assert_eq!(ask(&mut d, "t2(X)"), ["['X'=1]"]);
    assert_eq!(ask(&mut d, "t3(X)"), ["['X'=1]"]);
    // the cut in a disjunction cuts the clause: no `X = 9`
    assert_eq!(ask(&mut d, "t4(X)"), ["['X'=2]"]);
    // a cut inside t1 does not prune t5's own alternatives
    assert_eq!(
        ask(&mut d, "t5(X)"),
        ["['X'=1]", "['X'=7]"].map(String::from)
    );
}

#[test]
fn negation_and_if_then_else() {
    let mut d = db("p(a). p(b). q(b). r(X) :- p(X), \\+ q(X).");
    assert_eq!(ask(&mut d, "r(X)"), ["['X'=a]"]);
    assert_eq!(ask(&mut d, "\\+ p(c)"), ["[]"]);
    assert!(ask(&mut d, "\\+ p(a)").is_empty());
    assert_eq!(
        ask(&mut d, "( p(X) -> Y = yes ; Y = no )"),
        ["['X'=a,'Y'=yes]"]
    );
    assert_eq!(ask(&mut d, "( p(c) -> Y = yes ; Y = no )"), ["['Y'=no]"]);
    assert!(ask(&mut d, "( p(c) -> true )").is_empty());
}

#[test]
fn runaway_recursion_ends_with_the_step_limit() {
    let mut d = db("loop(X) :- loop(X).");
    let opts = Options {
        max_steps: Some(100_000),
        ..Options::default()
    };
    let e = ask_with(&mut d, "loop(1)", opts).expect_err("must stop");
    assert_eq!(e, EngineError::StepLimit { limit: 100_000 });
    assert!(e.to_string().contains("step limit"), "{e}");
    assert_eq!(e.code(), "E0901");
}

#[test]
fn runaway_recursion_ends_with_the_time_limit() {
    let mut d = db("loop(X) :- loop(X).");
    let opts = Options {
        max_steps: None,
        timeout: Some(std::time::Duration::from_millis(50)),
        ..Options::default()
    };
    let e = ask_with(&mut d, "loop(1)", opts).expect_err("must stop");
    assert_eq!(e.code(), "E0902");
    assert!(e.to_string().contains("time limit"), "{e}");
}

#[test]
fn growing_terms_end_with_the_memory_limit() {
    let mut d = db("grow(L) :- grow([x|L]).");
    let opts = Options {
        max_steps: None,
        max_cells: 1 << 16,
        ..Options::default()
    };
    let e = ask_with(&mut d, "grow([])", opts).expect_err("must stop");
    assert_eq!(e.code(), "E0906");
}

#[test]
fn arithmetic_errors_name_the_goal() {
    let mut d = db("");
    let e = ask_with(&mut d, "X is foo + 1", Options::default()).expect_err("type error");
    assert_eq!(e.code(), "E0903");
    assert!(e.to_string().contains("is foo+1"), "{e}");
    assert!(e.to_string().contains("foo/0"), "{e}");
    let e = ask_with(&mut d, "X is Y + 1", Options::default()).expect_err("instantiation");
    assert_eq!(e.code(), "E0905");
    let e = ask_with(&mut d, "X is 1 // 0", Options::default()).expect_err("zero");
    assert_eq!(e.formal(), "evaluation_error(zero_divisor)");
    let e = ask_with(&mut d, "nope(1)", Options::default()).expect_err("unknown");
    assert_eq!(e.formal(), "existence_error(procedure,nope/1)");
    assert_eq!(e.code(), "E0904");
}

#[test]
fn million_deep_recursion_and_million_element_list() {
    let mut d = db("count(0) :- !.
        count(N) :- N1 is N - 1, count(N1).
        len([], 0).
        len([_|T], N) :- len(T, N0), N is N0 + 1.
        mk(0, []) :- !.
        mk(N, [N|T]) :- N1 is N - 1, mk(N1, T).");
    let opts = Options {
        max_steps: Some(50_000_000),
        ..Options::default()
    };
    assert_eq!(
        ask_with(&mut d, "count(1000000)", opts.clone()).expect("runs"),
        ["[]"]
    );
    // len/2 is not tail recursive: a million frames deep
    assert_eq!(
        ask_with(
            &mut d,
            "mk(1000000, L), len(L, N), last(L, X)",
            opts.clone()
        )
        .expect("runs")
        .len(),
        1
    );
    let q = d
        .query_text("numlist(1, 1000000, L), msort(L, S), length(S, N)")
        .value
        .expect("reads");
    let a = d
        .solve(&q, opts, None)
        .next()
        .expect("an answer")
        .expect("no error");
    let n = a.get("N").expect("N bound");
    assert_eq!(n.root(), &faber_logic::Node::Int(1_000_000));
    // a million-element answer prints without overflowing the stack
    let text = d.write(a.get("S").expect("S"), Some(&a));
    assert!(text.starts_with("[1,2,3,") && text.ends_with(",1000000]"));
}

#[test]
fn answers_are_lazy() {
    let mut d = db("nat(0). nat(s(X)) :- nat(X).");
    let q = d.query_text("nat(X)").value.expect("reads");
    let first: Vec<_> = d.solve(&q, Options::default(), None).take(3).collect();
    assert_eq!(first.len(), 3);
}

#[test]
fn assert_and_retract_between_queries() {
    let mut d = db("");
    let (t, names) = faber_compiler::prolog::parse_query("fact(1)", d.symbols_mut())
        .value
        .expect("reads");
    let c = ir::Clause {
        head: t,
        body: vec![],
        var_names: names,
        span: None,
    };
    d.assertz(&c).expect("asserts");
    assert_eq!(ask(&mut d, "fact(X)"), ["['X'=1]"]);
    assert!(d.retract(&c));
    assert!(
        ask(&mut d, "fact(X)").is_empty(),
        "retracted, still defined: fails"
    );
}

#[test]
fn a_program_replaces_a_library_predicate() {
    let mut d = db("append(_, _, mine).");
    assert_eq!(ask(&mut d, "append(a, b, X)"), ["['X'=mine]"]);
}

/// The first answer to `goal`, at the default options.
fn first_answer(d: &mut Database, goal: &str) -> faber_logic::Answer {
    let q = d.query_text(goal).value.expect("reads");
    d.solve(&q, Options::default(), None)
        .next()
        .expect("answer")
        .expect("ok")
}

#[test]
fn top_level_answers_print_as_swi_does() {
    let mut d = db("");
    let a = first_answer(&mut d, "X = [1,2], Y = 'A b', Z = f(W, W), V = U");
    assert_eq!(
        toplevel::format_answer(&d, &a),
        "X = [1, 2],\nY = 'A b',\nZ = f(W, W),\nV = U"
    );
    let a = first_answer(&mut d, "true");
    assert_eq!(toplevel::format_answer(&d, &a), "true");
    let a = first_answer(&mut d, "X is 2.0 * 3, Y = -(1), Z = 1 - -1");
    assert_eq!(
        toplevel::format_answer(&d, &a),
        "X = 6.0,\nY = - 1,\nZ = 1- -1"
    );
}

/// Answers are cut at depth 10 as SWI's top level cuts them, or printed in
/// full; a term a million deep prints either way without recursion.
#[test]
fn long_answers_are_cut_at_depth_ten_or_printed_in_full() {
    let mut d = db("deep(0, a) :- !.\ndeep(N, f(T)) :- N1 is N - 1, deep(N1, T).\n");
    let a = first_answer(&mut d, "numlist(1, 12, L), deep(12, T)");
    assert_eq!(
        toplevel::format_answer(&d, &a),
        "L = [1, 2, 3, 4, 5, 6, 7, 8, 9|...],\nT = f(f(f(f(f(f(f(f(f(f(...))))))))))"
    );
    assert_eq!(
        toplevel::format_answer_with(&d, &a, None),
        "L = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12],\nT = f(f(f(f(f(f(f(f(f(f(f(f(a))))))))))))"
    );
    let q = d.query_text("deep(1000000, T)").value.expect("reads");
    let opts = Options {
        max_cells: 1 << 26,
        ..Options::default()
    };
    let a = d.solve(&q, opts, None).next().expect("answer").expect("ok");
    let cut = toplevel::format_answer(&d, &a);
    assert_eq!(cut, "T = f(f(f(f(f(f(f(f(f(f(...))))))))))");
    let full = toplevel::format_answer_with(&d, &a, None);
    assert_eq!(full.len(), "T = ".len() + 1_000_000 * 3 + 1);
    assert!(full.starts_with("T = f(f(f(") && full.contains("f(f(a))"));
}

#[test]
fn stdlib_loads_cleanly() {
    assert_eq!(faber_logic::stdlib::check(), Vec::<String>::new());
}

// ----- spatial predicates on hand-made states --------------------------------

fn ext(xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Extent {
    Extent {
        xmin,
        ymin,
        xmax,
        ymax,
    }
}

fn le(terms: Vec<(f64, u32, Attr)>, constant: f64) -> Constraint {
    Constraint {
        expr: LinExpr { terms, constant },
        rel: Rel::Le,
        tolerance: 0.0,
        span: None,
    }
}

/// `in_side(O, T, S)`: left => O.xmax <= T.xmid; right => O.xmin >= T.xmid.
/// `inside(O, T)`: O's extent within T's.
fn spatial_db() -> (Database, StateIndex) {
    let mut d = Database::new();
    let left = d.intern("left");
    let right = d.intern("right");
    let in_side = d.intern("in_side");
    let inside = d.intern("inside");
    d.add_spatial(
        in_side,
        SpatialDef {
            pred: PredId(0),
            params: vec![SortId(0), SortId(0), SortId(1)],
            tolerance: 0.001,
            body: SpatialBody::Cases {
                param: 2,
                cases: vec![
                    (
                        left,
                        vec![le(vec![(1.0, 0, Attr::Xmax), (-1.0, 1, Attr::Xmid)], 0.0)],
                    ),
                    (
                        right,
                        vec![le(vec![(-1.0, 0, Attr::Xmin), (1.0, 1, Attr::Xmid)], 0.0)],
                    ),
                ],
            },
        },
    );
    d.add_spatial(
        inside,
        SpatialDef {
            pred: PredId(1),
            params: vec![SortId(0), SortId(0)],
            tolerance: 0.001,
            body: SpatialBody::All(vec![
                le(vec![(1.0, 1, Attr::Xmin), (-1.0, 0, Attr::Xmin)], 0.0),
                le(vec![(1.0, 0, Attr::Xmax), (-1.0, 1, Attr::Xmax)], 0.0),
                le(vec![(1.0, 1, Attr::Ymin), (-1.0, 0, Attr::Ymin)], 0.0),
                le(vec![(1.0, 0, Attr::Ymax), (-1.0, 1, Attr::Ymax)], 0.0),
            ]),
        },
    );
    let tube = d.intern("tube");
    let cube = d.intern("cube");
    let hook = d.intern("hook");
    let state = StateIndex::new(&State {
        name: d.intern("s0"),
        extents: vec![
            (tube, ext(0.0, 0.0, 1.0, 2.0)),
            (cube, ext(0.1, 0.5, 0.3, 0.7)),
            (hook, ext(0.6, 1.0, 0.9, 1.2)),
        ],
    });
    (d, state)
}

fn ask_state(d: &mut Database, goal: &str, s: &StateIndex) -> Vec<String> {
    let q = d.query_text(goal).value.expect("reads");
    d.solve(&q, Options::default(), Some(s.clone()))
        .map(|a| toplevel::format_bindings_list(d, &a.expect("no error")))
        .collect()
}

#[test]
fn spatial_literals_evaluate_their_constraints() {
    let (mut d, s) = spatial_db();
    assert_eq!(ask_state(&mut d, "in_side(cube, tube, left)", &s), ["[]"]);
    assert!(ask_state(&mut d, "in_side(cube, tube, right)", &s).is_empty());
    assert_eq!(ask_state(&mut d, "in_side(hook, tube, right)", &s), ["[]"]);
    assert!(ask_state(&mut d, "inside(tube, cube)", &s).is_empty());
    assert_eq!(ask_state(&mut d, "inside(cube, tube)", &s), ["[]"]);
    // an object that is not in the state: false
    assert!(ask_state(&mut d, "inside(ghost, tube)", &s).is_empty());
}

#[test]
fn spatial_literals_enumerate_cases_and_objects_in_order() {
    let (mut d, s) = spatial_db();
    assert_eq!(
        ask_state(&mut d, "in_side(cube, tube, S)", &s),
        ["['S'=left]"]
    );
    assert_eq!(
        ask_state(&mut d, "in_side(O, tube, S)", &s),
        ["['O'=cube,'S'=left]", "['O'=hook,'S'=right]"].map(String::from)
    );
    assert_eq!(
        ask_state(&mut d, "inside(O, T), O \\== T", &s),
        ["['O'=cube,'T'=tube]", "['O'=hook,'T'=tube]"].map(String::from)
    );
}

#[test]
fn spatial_literal_without_a_state_is_an_error() {
    let (mut d, _) = spatial_db();
    let e = ask_with(&mut d, "inside(cube, tube)", Options::default()).expect_err("no state");
    assert_eq!(e.code(), "E0907");
}

#[test]
fn coverage_of_a_clause_on_states() {
    let (mut d, s) = spatial_db();
    let text = "tool_pose(Hook, Box) :- inside(Box, Tube), inside(Hook, Tube), Hook \\== Tube, \
                in_side(Box, Tube, Side), \\+ in_side(Hook, Tube, Side).";
    let (clauses, diags) = {
        let mut sources = faber_compiler::SourceMap::new();
        let f = sources.add("h.pl", text);
        faber_compiler::prolog::parse_program(&sources, f, d.symbols_mut())
    };
    assert!(diags.is_empty(), "{diags:?}");
    let hook = d.intern("hook");
    let cube = d.intern("cube");
    let tp = d.intern("tool_pose");
    let example = ir::Term::Compound(tp, vec![ir::Term::Atom(hook), ir::Term::Atom(cube)]);
    assert!(d.covers(&clauses[0], &example, &s).expect("runs"));
    let ghost = d.intern("ghost");
    let absent = ir::Term::Compound(tp, vec![ir::Term::Atom(ghost), ir::Term::Atom(cube)]);
    assert!(!d.covers(&clauses[0], &absent, &s).expect("runs"));
    let cov = d.prepare_coverage(&clauses[0]).expect("prepares");
    let mut c = d.coverer(Options::default());
    // the same machine, many states: the hook moved to the left half no longer covers
    let tube = d.symbols().get("tube").expect("interned");
    let moved = StateIndex::from_extents(vec![
        (tube, ext(0.0, 0.0, 1.0, 2.0)),
        (cube, ext(0.1, 0.5, 0.3, 0.7)),
        (hook, ext(0.2, 1.0, 0.4, 1.2)),
    ]);
    assert!(c.covers(&cov, &example, &s).expect("runs"));
    assert!(!c.covers(&cov, &example, &moved).expect("runs"));
    assert!(c.covers(&cov, &example, &s).expect("runs"));
}

#[test]
fn from_domain_loads_clauses_declarations_and_spatial() {
    let mut dom = ir::Domain::default();
    let p = dom.symbols.intern("attached");
    let q = dom.symbols.intern("unused");
    let a = dom.symbols.intern("handle");
    let b = dom.symbols.intern("hook");
    dom.predicates.push(ir::PredicateDef {
        name: p,
        kind: ir::PredKind::Structural,
        args: vec![SortId(0), SortId(0)],
        arg_names: vec![None, None],
        span: None,
    });
    dom.predicates.push(ir::PredicateDef {
        name: q,
        kind: ir::PredKind::Derived,
        args: vec![SortId(0)],
        arg_names: vec![None],
        span: None,
    });
    dom.clauses.push(ir::Clause {
        head: ir::Term::Compound(p, vec![ir::Term::Atom(a), ir::Term::Atom(b)]),
        body: vec![],
        var_names: vec![],
        span: None,
    });
    let mut d = Database::from_domain(&dom).expect("loads");
    assert_eq!(ask(&mut d, "attached(handle, X)"), ["['X'=hook]"]);
    // declared but without clauses: fails, no existence error
    assert!(ask(&mut d, "unused(_)").is_empty());
}

#[test]
fn flat_heads_match_and_build_with_repeated_variables() {
    // heads whose arguments are simple or flat compounds take the fast
    // head-unification path (first occurrences stored without a check)
    let mut d = db("p([X|X], X).\n\
         q(f(X, Y), X, Y).\n\
         r(X, [X|T], T).\n\
         r(X, [_|T], R) :- r(X, T, R).\n\
         s(g(A, A), [A]).\n\
         t([X|Y], Y, X) :- X = Y.");
    assert_eq!(ask(&mut d, "p(A, B)"), ["['A'=[A|A],'B'=A]"]);
    assert_eq!(ask(&mut d, "p([1|Y], Z)"), ["['Y'=1,'Z'=1]"]);
    assert!(ask(&mut d, "p([1|2], Z)").is_empty());
    assert_eq!(ask(&mut d, "q(T, 1, 2)"), ["['T'=f(1,2)]"]);
    assert_eq!(ask(&mut d, "q(f(a, b), P, Q)"), ["['P'=a,'Q'=b]"]);
    assert_eq!(
        ask(&mut d, "r(E, [1, 2, 1], R)"),
        ["['E'=1,'R'=[2,1]]", "['E'=2,'R'=[1]]", "['E'=1,'R'=[]]"].map(String::from)
    );
    assert_eq!(ask(&mut d, "s(g(1, B), L)"), ["['B'=1,'L'=[1]]"]);
    assert!(ask(&mut d, "s(g(1, 2), L)").is_empty());
    assert_eq!(ask(&mut d, "t(L, a, X)"), ["['L'=[a|a],'X'=a]"]);
    assert!(ask(&mut d, "t([b|c], c, b)").is_empty());
}

/// The replies of a top-level session, answers written as a top level
/// writes them (` ;` before another answer, `.` after the last).
fn replies(d: &mut Database, goal: &str, limit: usize) -> (Vec<String>, bool) {
    let q = d.query_text(goal).value.expect("reads");
    let mut s = Session::new(d, &q, Options::default(), None).with_limit(limit);
    let mut out = Vec::new();
    for r in s.by_ref() {
        out.push(match r {
            Reply::Output(t) => format!("output {t}"),
            Reply::Answer { answer, last } => {
                let end = if last { "." } else { " ;" };
                format!("{}{end}", toplevel::format_answer(d, &answer))
            }
            Reply::False => "false.".into(),
            Reply::Error(e) => format!("error {}", e.code()),
        });
    }
    (out, s.stopped_at_limit())
}

#[test]
fn a_session_says_which_answer_is_the_last() {
    let mut d = db("p(1). p(2).");
    assert_eq!(replies(&mut d, "p(X)", usize::MAX).0, ["X = 1 ;", "X = 2."]);
    assert_eq!(replies(&mut d, "p(1)", usize::MAX).0, ["true."]);
    assert_eq!(replies(&mut d, "p(3)", usize::MAX).0, ["false."]);
}

#[test]
fn a_session_stops_at_its_limit_with_the_last_answer_ended() {
    let mut d = db("p(1). p(2). p(3).");
    assert_eq!(
        replies(&mut d, "p(X)", 2),
        (vec!["X = 1 ;".to_string(), "X = 2.".to_string()], true)
    );
    assert!(replies(&mut d, "p(X)", 3).1, "three found: at the limit");
    assert!(!replies(&mut d, "p(X)", 4).1);
}

#[test]
fn a_session_places_output_as_the_one_shot_top_level_prints_it() {
    let mut d = db("");
    // output found while looking for the next answer comes after an answer
    // that has a successor, before one that is the last
    assert_eq!(
        replies(&mut d, "member(X, [1, 2]), write(X)", usize::MAX).0,
        ["output 1", "X = 1 ;", "output 2", "X = 2."]
    );
    assert_eq!(
        replies(&mut d, "write(hi), fail", usize::MAX).0,
        ["output hi", "false."]
    );
}

#[test]
fn a_session_ends_with_the_error_after_the_answers_before_it() {
    let mut d = db("");
    assert_eq!(
        replies(&mut d, "member(X, [1, a]), Y is X + 1", usize::MAX).0,
        ["X = 1,\nY = 2.", "error E0903"]
    );
    assert_eq!(
        replies(&mut d, "X is foo + 1", usize::MAX).0,
        ["error E0903"]
    );
}

#[test]
fn engine_errors_become_diagnostics_with_their_code() {
    let e = EngineError::StepLimit { limit: 10 };
    let span = faber_compiler::Span::new(faber_compiler::FileId(3), 2, 9);
    let d = e.to_diagnostic(span);
    assert_eq!(d.code, "E0901");
    assert_eq!(d.message, "step limit exceeded: more than 10 inferences");
    assert_eq!(d.primary, span);
    assert!(d.is_error());
    assert_eq!(e.to_string(), format!("E0901: {}", e.message()));
}

#[test]
fn a_goal_that_does_not_read_or_compile_is_a_diagnostic() {
    let mut d = db("");
    let r = d.query_text("p(");
    assert!(r.value.is_none());
    assert!(r.has_errors(), "{:?}", r.diagnostics);
    let r = d.query_text("X = 1, 2");
    assert!(r.value.is_none());
    assert_eq!(
        r.diagnostics.iter().map(|d| d.code).collect::<Vec<_>>(),
        ["E0909"],
        "a number is not callable"
    );
}

#[test]
fn load_problems_are_warnings_at_their_clause_and_the_rest_loads() {
    let mut d = Database::new();
    let text = "p(1).\n:- fail.\n:- write(hi).\n:- foo.\nq(2).";
    let r = d.consult_text("t.pl", text);
    assert!(!r.has_errors(), "{:?}", r.diagnostics);
    let found: Vec<_> = r
        .diagnostics
        .iter()
        .map(|d| (d.code, d.message.as_str(), &text[d.primary.range()]))
        .collect();
    assert_eq!(
        found,
        [
            ("E0911", "cannot load: directive failed", ":- fail."),
            (
                "E0904",
                "directive raised: unknown procedure `foo/0`",
                ":- foo."
            ),
        ]
    );
    assert_eq!(r.value.expect("a report").output, "hi");
    assert_eq!(ask(&mut d, "p(X), q(Y)"), ["['X'=1,'Y'=2]"]);
    let r = d.consult_text("bad.pl", "p(.\nr(3).");
    assert!(r.has_errors(), "a syntax error is an error");
    assert_eq!(ask(&mut d, "r(X)"), ["['X'=3]"], "the other clauses load");
}

#[test]
fn a_state_from_another_table_is_interned_by_name() {
    let (mut d, _) = spatial_db();
    let mut other = ir::Interner::default();
    let pad = other.intern("padding");
    let hook = other.intern("hook");
    let cube = other.intern("cube");
    assert_ne!(Some(hook), d.symbols().get("hook"), "the tables differ");
    let state = State {
        name: pad,
        extents: vec![
            (hook, ext(0.6, 1.0, 0.9, 1.2)),
            (cube, ext(0.1, 0.5, 0.3, 0.7)),
        ],
    };
    let s = StateIndex::from_state(&mut d, &state, &other).expect("all symbols are other's");
    let names: Vec<_> = s
        .objects()
        .map(|o| d.symbols().name(o).to_string())
        .collect();
    assert_eq!(names, ["hook", "cube"]);
    let foreign = ir::Symbol(other.len() as u32 + 5);
    let broken = State {
        name: pad,
        extents: vec![(foreign, ext(0.0, 0.0, 1.0, 1.0))],
    };
    assert_eq!(
        StateIndex::from_state(&mut d, &broken, &other),
        Err(faber_logic::ForeignSymbol(foreign))
    );
    let named = StateIndex::from_named(&mut d, [("tube", ext(0.0, 0.0, 1.0, 2.0))]);
    assert_eq!(named.objects().collect::<Vec<_>>(), [d.intern("tube")]);
}
