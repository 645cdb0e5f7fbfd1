//! Issue 25 (item 3): cyclic terms (rational trees, made by `X = f(X)`
//! without the occurs check) are written as SWI-Prolog 9.0.4 writes them.
//! Answers name a cycle back to an answer variable's value by the variable
//! (`X = f(X)`) and other cycles `_S1`, `_S2`, … with `% where` lines;
//! `write/1` and its kin write `@(Template, [S_1=Value, …])`. Every row
//! below was taken from `swipl` 9.0.4 (`printf '%s\n' 'GOAL.' | swipl -q`),
//! except where a comment says how faber differs.

use faber_logic::toplevel;
use faber_logic::{Database, EngineError, Options};

/// The program some rows call: `p/1` makes a term whose cycle no answer
/// variable names; `q/2` builds `h(A)` in a clause head; `tails/3` lists
/// the first `N` tails of a list (the list's own cells).
const PROGRAM: &str = "p(h(G, G)) :- G = g(G).
q(A, h(A)).
tails(_, 0, []) :- !.
tails(L, N, [L|M]) :- L = [_|T], N1 is N - 1, tails(T, N1, M).
";

fn db() -> Database {
    let mut db = Database::new();
    let r = db.consult_text("t.pl", PROGRAM);
    assert!(
        r.diagnostics.is_empty(),
        "does not load: {:?}",
        r.diagnostics
    );
    db
}

/// The first answer of `goal` as the top level prints it (cut at depth
/// 10), and the text the goal wrote; or the error.
fn run(db: &mut Database, goal: &str, opts: Options) -> Result<(String, String), EngineError> {
    let q = db.query_text(goal).value.expect("the goal reads");
    let mut sols = db.solve(&q, opts, None);
    let a = sols.next().expect("an answer")?;
    let out = sols.take_output();
    Ok((toplevel::format_answer(db, &a), out))
}

#[test]
fn answers_name_cycles_as_swi_does() {
    let mut d = db();
    for (goal, want) in [
        // the cases of the issue
        ("X = f(X)", "X = f(X)"),
        ("X = f(Y), Y = g(X)", "X = f(g(X)),\nY = g(X)"),
        ("X = [a|X]", "X = [a|X]"),
        ("X = f(X), Y = X", "X = Y, Y = f(Y)"),
        (
            "X = f(Y), Y = g(Y)",
            "X = f(_S1), % where\n    _S1 = g(_S1),\nY = g(_S1)",
        ),
        ("A = [1,2|A], B = g(A, A)", "A = [1, 2|A],\nB = g(A, A)"),
        // more of SWI's choices
        (
            "X = f(Y), Y = g(Y), Z = 1",
            "X = f(_S1), % where\n    _S1 = g(_S1),\nY = g(_S1),\nZ = 1",
        ),
        (
            "X = h(G, G), G = g(G)",
            "X = h(_S1, _S1), % where\n    _S1 = g(_S1),\nG = g(_S1)",
        ),
        (
            "X = h(A, B), A = a(A), B = b(B), Y = k(A)",
            "X = h(_S1, _S2), % where\n    _S1 = a(_S1),\n    _S2 = b(_S2),\n\
             A = a(_S1),\nB = b(_S2),\nY = k(_S1)",
        ),
        ("X = [a|X], Y = [b|Y]", "X = [a|X],\nY = [b|Y]"),
        (
            "X = f(X, Y), Y = g(Y, X)",
            "X = _S1, % where\n    _S1 = f(_S1, _S2),\n    _S2 = g(_S2, _S1),\nY = g(_S2, _S1)",
        ),
        (
            "A = a(B), B = b(A), T = t(A, B)",
            "A = a(b(A)),\nB = b(A),\nT = t(A, b(A))",
        ),
        ("X = f(X), Y = g(X)", "X = f(X),\nY = g(X)"),
        (
            "T = h(A, B), A = a(B), B = b(A)",
            "T = h(a(_S1), _S1), % where\n    _S1 = b(a(_S1)),\nA = a(_S1),\nB = b(a(_S1))",
        ),
        ("X = f(X), Y = X, Z = Y", "X = Y, Y = Z, Z = f(Z)"),
        // `==` joins equal rational trees, as SWI's top level does
        ("X = f(X), Y = f(Y)", "X = Y, Y = f(Y)"),
        (
            "X = f(Y, Z), Y = g(Y), Z = g(Z)",
            "X = f(_S1, _S2), % where\n    _S1 = g(_S1),\n    _S2 = g(_S2),\nY = Z, Z = g(_S2)",
        ),
        (
            "X = f(X), Y = f(X), Z = g(Y, Y)",
            "X = Y, Y = f(_S1), % where\n    _S1 = f(_S1),\nZ = g(f(_S1), f(_S1))",
        ),
        (
            "length(L, 3), append(L, T, T)",
            "L = [_A, _B, _C],\nT = [_A, _B, _C|T]",
        ),
        ("X = f(X, Y)", "X = f(X, Y)"),
        ("X = f(X), Y = [X]", "X = f(X),\nY = [X]"),
        ("X = (a :- X)", "X = (a:-X)"),
        ("X = - X", "X = -X"),
        ("X = [X]", "X = [X]"),
        ("p(X)", "X = h(_S1, _S1), % where\n    _S1 = g(_S1)"),
        // the depth limit cuts the finite form as SWI cuts it
        (
            "X = [1,2,3,4,5,6,7,8,9,10,11,12|X]",
            "X = [1, 2, 3, 4, 5, 6, 7, 8, 9|...]",
        ),
        (
            "X = f(f(f(f(f(f(f(f(f(f(f(f(X))))))))))))",
            "X = f(f(f(f(f(f(f(f(f(f(...))))))))))",
        ),
        // SWI names a compound by where a reference to it is stored, and
        // `q/2`'s head stores `X`'s value itself, so SWI writes
        // `Y = h(f(X))`; faber names the compound wherever it is met
        ("X = f(X), q(X, Y)", "X = f(X),\nY = h(X)"),
        // acyclic answers are as before
        ("X = f(Y), Y = g(Z)", "X = f(g(Z)),\nY = g(Z)"),
        ("X = f(A, A), Y = A", "X = f(Y, Y),\nA = Y"),
    ] {
        let got = run(&mut d, goal, Options::default()).map(|(a, _)| a);
        assert_eq!(got.as_deref(), Ok(want), "{goal}");
    }
}

#[test]
fn writes_use_swis_at_form() {
    let mut d = db();
    for (goal, want) in [
        ("X = f(X), write(X), nl", "@(S_1,[S_1=f(S_1)])\n"),
        ("X = f(X), print(X), nl", "@(S_1,[S_1=f(S_1)])\n"),
        ("X = f(X), writeq(X), nl", "@(S_1,[S_1=f(S_1)])\n"),
        (
            "X = f(X), format('~w|~q|~p~n', [X, X, X])",
            "@(S_1,[S_1=f(S_1)])|@(S_1,[S_1=f(S_1)])|@(S_1,[S_1=f(S_1)])\n",
        ),
        (
            "X = f(Y), Y = g(Y), write(X), nl",
            "@(f(S_1),[S_1=g(S_1)])\n",
        ),
        (
            "X = h(A, B), A = a(A), B = b(B), write(X), nl",
            "@(h(S_1,S_2),[S_1=a(S_1),S_2=b(S_2)])\n",
        ),
        (
            "T = h(A, B), A = a(B), B = b(A), write(T), nl",
            "@(h(a(S_1),S_1),[S_1=b(a(S_1))])\n",
        ),
        (
            "X = f('A b', X), writeq(X), nl, write(X), nl",
            "@(S_1,[S_1=f('A b',S_1)])\n@(S_1,[S_1=f(A b,S_1)])\n",
        ),
        ("L = [a|L], write(L), nl", "@(S_1,[S_1=[a|S_1]])\n"),
        (
            "X = f(X), write(g(X, X)), nl",
            "@(g(S_1,S_1),[S_1=f(S_1)])\n",
        ),
        ("X = (a :- X), write(X), nl", "@(S_1,[S_1=(a:-S_1)])\n"),
        (
            "length(L0, 3), maplist(=(a), L0), append(L0, L, L), write(L), nl",
            "@(S_1,[S_1=[a,a,a|S_1]])\n",
        ),
        // SWI writes the variable `_5672`; faber writes `_G<n>`
        (
            "X = f(X, 1), print(f(X, Y, Y)), nl",
            "@(f(S_1,_G0,_G0),[S_1=f(S_1,1)])\n",
        ),
        // acyclic terms are as before
        ("write(f(X, 'A b', [1, 2])), nl", "f(_G0,A b,[1,2])\n"),
    ] {
        let got = run(&mut d, goal, Options::default()).map(|(_, out)| out);
        assert_eq!(got.as_deref(), Ok(want), "{goal}");
    }
}

/// The bindings as `faber query --json` writes them (each value alone,
/// variables `_G<n>`): a cycle back to an answer variable's value is
/// that variable's name.
#[test]
fn each_bindings_value_is_finite() {
    let mut d = db();
    let q = d.query_text("X = f(Y), Y = g(X)").value.expect("reads");
    let a = d
        .solve(&q, Options::default(), None)
        .next()
        .expect("an answer")
        .expect("no error");
    let texts: Vec<String> = a
        .bindings
        .iter()
        .map(|b| toplevel::write_with(&d, &a, &b.value, &|n| format!("_G{n}")))
        .collect();
    assert_eq!(texts, ["f(g(X))", "g(X)"]);
    assert!(a.bindings.iter().all(|b| b.cycles.is_empty()));
    let q = d.query_text("X = f(Y), Y = g(Y)").value.expect("reads");
    let a = d
        .solve(&q, Options::default(), None)
        .next()
        .expect("an answer")
        .expect("no error");
    let cycles: Vec<(String, String)> = a.bindings[0]
        .cycles
        .iter()
        .map(|(n, v)| {
            (
                n.clone(),
                toplevel::write_with(&d, &a, v, &|n| format!("_G{n}")),
            )
        })
        .collect();
    assert_eq!(cycles, [("_S1".to_string(), "g(_S1)".to_string())]);
}

/// A cyclic list of 100,000 elements is answered and written within the
/// default limits (SWI-Prolog answers the same), and under a small step
/// limit the walks end with the limit's error.
#[test]
fn a_deep_cyclic_list_is_written_within_limits() {
    let mut d = db();
    let (answer, _) = run(
        &mut d,
        "length(L0, 100000), append(L0, L, L)",
        Options::default(),
    )
    .expect("no error");
    assert_eq!(
        answer,
        "L0 = [_A, _B, _C, _D, _E, _F, _G, _H, _I|...],\nL = [_A, _B, _C, _D, _E, _F, _G, _H, _I|...]"
    );
    let (_, out) = run(
        &mut d,
        "length(L0, 100000), maplist(=(a), L0), append(L0, L, L), write(L)",
        Options::default(),
    )
    .expect("no error");
    let want = format!("@(S_1,[S_1=[{}|S_1]])", vec!["a"; 100_000].join(","));
    assert_eq!(out, want);
}

/// The worst case of choosing the compounds to name: 20,000 of them, each
/// checked for a cycle along the ones written in full before it (about
/// 2 × 10^8 cells), ends at the step limit, as an answer and as a write.
#[test]
fn naming_many_compounds_ends_at_the_step_limit() {
    let mut d = db();
    let steps = Options {
        max_steps: Some(1_000_000),
        ..Options::default()
    };
    // the tails in reverse order: each is checked along all those after it
    let make = "length(_L0, 20000), append(_L0, _L, _L), tails(_L, 20000, _T), reverse(_T, M)";
    let got = run(&mut d, make, steps.clone());
    assert!(matches!(got, Err(EngineError::StepLimit { .. })), "{got:?}");
    let got = run(&mut d, &format!("{make}, write(M), fail"), steps);
    assert!(matches!(got, Err(EngineError::StepLimit { .. })), "{got:?}");
}
