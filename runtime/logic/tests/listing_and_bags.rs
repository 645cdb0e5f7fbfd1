//! `listing/1` and `bagof/3`/`setof/3` beyond what the differential tests
//! reach: a long body and deeply nested control constructs list without
//! recursion past a fixed depth, and the bags' corner cases (errors, a
//! variable goal, nested `^`).

use faber_logic::{Database, Options, toplevel};

fn run(db: &mut Database, goal: &str) -> (Vec<String>, String) {
    let q = db.query_text(goal).value.expect("the goal reads");
    let opts = Options {
        max_cells: 1 << 26,
        ..Options::default()
    };
    let mut sols = db.solve(&q, opts, None);
    let mut answers = Vec::new();
    let mut output = String::new();
    for r in sols.by_ref() {
        match r {
            Ok(a) => answers.push(toplevel::format_answer(db, &a)),
            Err(e) => answers.push(format!("error({})", e.formal())),
        }
    }
    output.push_str(&sols.take_output());
    (answers, output)
}

fn db(program: &str) -> Database {
    let mut db = Database::new();
    let r = db.consult_text("t.pl", program);
    assert!(!r.has_errors(), "{:?}", r.diagnostics);
    db
}

#[test]
fn a_long_body_lists_one_goal_a_line() {
    let n = 20_000;
    let goals: Vec<String> = (0..n).map(|i| format!("g({i})")).collect();
    let mut d = db(&format!("g(_).\nlong :- {}.\n", goals.join(", ")));
    let (answers, out) = run(&mut d, "listing(long)");
    assert_eq!(answers, ["true"]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), n + 2, "head, {n} goals, blank line");
    assert_eq!(lines[0], "long :-");
    assert_eq!(lines[1], "    g(0),");
    assert_eq!(lines[n], format!("    g({}).", n - 1));
    assert_eq!(lines[n + 1], "");
}

#[test]
fn deep_control_constructs_list_in_bounded_depth() {
    // 200 nested if-then-elses: the first 64 are laid out in blocks, the
    // rest written on one line by the iterative writer
    let mut body = String::from("a");
    for _ in 0..200 {
        body = format!("( a -> {body} ; a )");
    }
    let mut d = db(&format!("a.\ndeep :- {body}.\n"));
    let (answers, out) = run(&mut d, "listing(deep)");
    assert_eq!(answers, ["true"]);
    assert!(
        out.starts_with("deep :-\n    (   a\n    ->  (   a\n"),
        "{out}"
    );
    let blocks = out.lines().filter(|l| l.contains("(   a")).count();
    assert_eq!(blocks, 64, "{out}");
    assert!(out.contains("(a->(a->"), "the rest inline: {out}");
    assert!(out.ends_with(").\n\n"), "{out}");
}

#[test]
fn bags_raise_and_fail_as_swi_does() {
    let mut d = db("p(1, a). p(2, b). p(3, a).\n");
    assert_eq!(
        run(&mut d, "bagof(X, G, L)").0,
        ["error(instantiation_error)"]
    );
    assert_eq!(
        run(&mut d, "setof(X, 1, L)").0,
        ["error(type_error(callable,1))"]
    );
    assert_eq!(run(&mut d, "bagof(X, p(X, c), L)").0, Vec::<String>::new());
    assert_eq!(
        run(&mut d, "bagof(X, p(X, Y), L)").0,
        ["Y = a,\nL = [1, 3]", "Y = b,\nL = [2]"]
    );
    assert_eq!(run(&mut d, "setof(X, Y^p(X, Y), L)").0, ["L = [1, 2, 3]"]);
    assert_eq!(
        run(&mut d, "G = p(X, Y), setof(X, Y^G, L)").0,
        ["G = p(X, Y),\nL = [1, 2, 3]"]
    );
    assert_eq!(
        run(&mut d, "setof(Y-X, Z^W^p(X, Y), L)").0,
        ["L = [a-1, a-3, b-2]"]
    );
}
