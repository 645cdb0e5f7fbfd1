//! Issue 25 (engine part), the reliability review's reproducers as tests:
//! built-ins that ran past `--max-steps` and `--timeout-ms`, a memory limit
//! that built-ins ignored, cyclic terms that took minutes and gigabytes, a
//! 50,000-link `->` chain that overflowed the stack while compiling, and a
//! heap that was never reclaimed while a deterministic recursion ran.
//! Each must end with an answer or a limit's error, in bounded memory.

use faber_logic::toplevel;
use faber_logic::{Database, EngineError, Options};
use std::time::Duration;

fn db(program: &str) -> Database {
    let mut db = Database::new();
    let r = db.consult_text("t.pl", program);
    assert!(
        r.diagnostics.is_empty(),
        "does not load: {:?}",
        r.diagnostics
    );
    db
}

/// All answers as `['X'=…]` lists, or the first error.
fn ask(db: &mut Database, goal: &str, opts: Options) -> Result<Vec<String>, EngineError> {
    let q = db.query_text(goal).value.expect("goal reads");
    let mut out = Vec::new();
    for a in db.solve(&q, opts, None) {
        out.push(toplevel::format_bindings_list(db, &a?));
    }
    Ok(out)
}

fn steps(n: u64) -> Options {
    Options {
        max_steps: Some(n),
        ..Options::default()
    }
}

fn timeout(ms: u64) -> Options {
    Options {
        max_steps: None,
        timeout: Some(Duration::from_millis(ms)),
        ..Options::default()
    }
}

fn cells(n: usize) -> Options {
    Options {
        max_steps: None,
        max_cells: n,
        ..Options::default()
    }
}

#[test]
fn backtracking_into_built_ins_counts_steps_and_checks_the_clock() {
    let mut d = db("");
    for goal in ["between(1, inf, X), fail", "length(L, N), fail"] {
        assert_eq!(
            ask(&mut d, goal, steps(100_000)),
            Err(EngineError::StepLimit { limit: 100_000 }),
            "{goal}"
        );
        assert_eq!(
            ask(&mut d, goal, timeout(200)),
            Err(EngineError::TimeLimit { millis: 200 }),
            "{goal}"
        );
    }
}

#[test]
fn a_walk_over_a_huge_term_counts_against_the_step_limit() {
    // a term shared 40 times over is 2^40 nodes as a tree; comparing and
    // unifying it with another such term, and `ground/1`, walk its distinct
    // compounds only once the walk is long, so this ends, and fast
    let mut d = db("sq(0, T, T) :- !.\nsq(N, T, R) :- M is N - 1, sq(M, f(T, T), R).");
    let r = ask(
        &mut d,
        "sq(40, a, _X), sq(40, a, _Y), _X == _Y, _X = _Y, ground(_X)",
        steps(1_000_000),
    );
    assert_eq!(r.map(|a| a.len()), Ok(1));
}

#[test]
fn the_memory_limit_is_checked_inside_built_ins() {
    let mut d = db("");
    let limit = 1 << 20;
    for goal in [
        "length(L, 9223372036854775807)",
        "length(L, 2000000)",
        "findall(X, between(1, 100000000, X), L)",
        "functor(T, f, 100000000)",
        "numlist(1, 3000000, L)",
        "tab(100000000)",
    ] {
        assert_eq!(
            ask(&mut d, goal, cells(limit)),
            Err(EngineError::MemoryLimit { cells: limit }),
            "{goal}"
        );
    }
    // under the limit the same built-ins answer
    assert_eq!(
        ask(
            &mut d,
            "length(L, 1000), findall(X, between(1, 1000, X), K)",
            cells(limit)
        )
        .map(|a| a.len()),
        Ok(1)
    );
}

#[test]
fn the_default_memory_limit_fits_the_machine() {
    let opts = Options::default();
    assert!(opts.max_cells <= faber_logic::limits::MAX_CELLS);
    assert!(opts.max_cells >= 1 << 16);
}

#[test]
fn cyclic_terms_unify_compare_copy_and_print() {
    let mut d = db("");
    let o = || steps(1_000_000);
    assert_eq!(
        ask(&mut d, "X = f(X)", o()),
        Ok(vec!["['X'=f(X)]".to_string()])
    );
    assert_eq!(
        ask(&mut d, "X = f(X), Y = f(Y), X = Y", o()),
        Ok(vec!["['X'=f(Y),'Y'=f(Y)]".to_string()])
    );
    assert_eq!(
        ask(&mut d, "X = f(X), Y = f(Y), X == Y", o()).map(|a| a.len()),
        Ok(1)
    );
    assert_eq!(
        ask(&mut d, "X = f(X, a), Y = f(Y, b), X = Y", o()),
        Ok(vec![])
    );
    assert_eq!(
        ask(&mut d, "X = f(X), ground(X)", o()).map(|a| a.len()),
        Ok(1)
    );
    assert_eq!(ask(&mut d, "X = f(X, _), ground(X)", o()), Ok(vec![]));
    // the copy is the same rational tree: its argument is itself
    assert_eq!(
        ask(
            &mut d,
            "X = f(X), copy_term(X, Y), Y = f(Z), Z == Y, Y == X",
            o()
        )
        .map(|a| a.len()),
        Ok(1)
    );
    assert_eq!(
        ask(&mut d, "X = g(X, V), term_variables(X, Vs)", o()),
        Ok(vec!["['X'=g(X,A),'V'=A,'Vs'=[A]]".to_string()])
    );
    assert_eq!(ask(&mut d, "L = [a|L], is_list(L)", o()), Ok(vec![]));
    assert!(matches!(
        ask(&mut d, "L = [a|L], length(L, N)", o()),
        Err(EngineError::Type {
            expected: "list",
            ..
        })
    ));
    assert_eq!(
        ask(
            &mut d,
            "X = f(X), findall(X, true, [Y]), Y = f(Y1), Y1 == Y",
            o()
        )
        .map(|a| a.len()),
        Ok(1)
    );
}

#[test]
fn with_the_occurs_check_cyclic_terms_are_refused() {
    let mut d = db("");
    let oc = Options {
        occurs_check: true,
        ..Options::default()
    };
    assert_eq!(ask(&mut d, "X = f(X)", oc.clone()), Ok(vec![]));
    assert_eq!(ask(&mut d, "X = [a|X]", oc.clone()), Ok(vec![]));
    assert_eq!(ask(&mut d, "X = f(Y), Y = g(X)", oc), Ok(vec![]));
}

#[test]
fn a_50000_link_arrow_chain_compiles_and_runs() {
    let chain = vec!["true"; 50_000].join(" -> ");
    let mut d = db(&format!("p :- {chain}.\nq :- \\+ ({chain} -> fail)."));
    assert_eq!(ask(&mut d, "p", Options::default()).map(|a| a.len()), Ok(1));
    assert_eq!(ask(&mut d, "q", Options::default()).map(|a| a.len()), Ok(1));
    let disj = vec!["fail"; 50_000].join(" ; ");
    let mut d = db(&format!("r :- {disj} ; true."));
    assert_eq!(ask(&mut d, "r", Options::default()).map(|a| a.len()), Ok(1));
}

const NREV: &str = "app([], L, L).
app([H|T], L, [H|R]) :- app(T, L, R).
nrev([], []).
nrev([H|T], R) :- nrev(T, RT), app(RT, [H], R).
range(N, N, [N]) :- !.
range(I, N, [I|T]) :- I < N, I1 is I+1, range(I1, N, T).
loop_nrev(0, _) :- !.
loop_nrev(N, L) :- nrev(L, _), N1 is N-1, loop_nrev(N1, L).";

#[test]
fn a_deterministic_loop_runs_in_a_bounded_heap() {
    // 20,000 nrev30 calls make ~20 million cells of garbage (320 MB)
    let mut d = db(NREV);
    let q = d
        .query_text("range(1, 30, L), loop_nrev(20000, L), nrev(L, R)")
        .value
        .expect("reads");
    let mut sols = d.solve(&q, cells(4 << 20), None);
    let a = sols.next().expect("an answer").expect("no error");
    assert!(sols.collections() > 0, "the heap was never collected");
    assert!(
        sols.heap_cells() < 4 << 20,
        "heap of {} cells",
        sols.heap_cells()
    );
    let r = d.write(a.get("R").expect("R"), Some(&a));
    assert!(r.starts_with("[30,29,28,") && r.ends_with(",2,1]"), "{r}");
}

#[test]
fn collections_keep_choicepoints_and_bindings_intact() {
    // garbage enough for several collections between the choicepoints'
    // creation and the backtracking into them
    let mut d = db("churn(0) :- !.
churn(N) :- g(N, _), M is N - 1, churn(M).
g(N, f(N, [N, N], h(N))).
p(X, L) :- length(L, 3), L = [X|_], churn(300000).
p(b, [b]).
keep(T) :- churn(300000), T = t(1, [2, 3], \"s\").");
    let o = || cells(64 << 20);
    assert_eq!(
        ask(&mut d, "between(1, 3, X), churn(300000), Y is X * 2", o()),
        Ok(vec![
            "['X'=1,'Y'=2]".to_string(),
            "['X'=2,'Y'=4]".to_string(),
            "['X'=3,'Y'=6]".to_string()
        ])
    );
    assert_eq!(
        ask(&mut d, "findall(X-L, p(X, L), R)", o()),
        Ok(vec!["['X'=A,'L'=B,'R'=[C-[C,D,E],b-[b]]]".to_string()])
    );
    assert_eq!(
        ask(&mut d, "X = f(Y, Z), keep(Y), Z = [Y], churn(300000)", o()),
        Ok(vec!["['X'=f(t(1,[2,3],\"s\"),[t(1,[2,3],\"s\")]),'Y'=t(1,[2,3],\"s\"),'Z'=[t(1,[2,3],\"s\")]]".to_string()])
    );
    assert_eq!(
        ask(
            &mut d,
            "catch((churn(300000), throw(e(_, 1))), e(_, W), true), W == 1",
            o()
        )
        .map(|a| a.len()),
        Ok(1)
    );
}
