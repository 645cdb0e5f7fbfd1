//! Issue 26 (the top level's Ctrl-C): `Options::interrupt` stops a
//! runaway query from another thread with E0912, which `catch/3` does not
//! catch; and `Solutions::may_have_more` says when an answer is certainly
//! the last, so that a top level need not look ahead for the next.

use faber_logic::{Database, EngineError, Options};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn db(program: &str) -> Database {
    let mut db = Database::new();
    let r = db.consult_text("t.pl", program);
    assert!(r.diagnostics.is_empty(), "{:?}", r.diagnostics);
    db
}

/// Runs `goal` with no step or time limit and sets its interrupt flag
/// from another thread after 100 ms: the first reply and how long it took.
fn interrupted(d: &mut Database, goal: &str) -> (Option<Result<(), EngineError>>, Duration) {
    let q = d.query_text(goal).value.expect("goal reads");
    let flag = Arc::new(AtomicBool::new(false));
    let opts = Options {
        max_steps: None,
        interrupt: Some(flag.clone()),
        ..Options::default()
    };
    let setter = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(100));
        flag.store(true, Ordering::Relaxed);
    });
    let t = Instant::now();
    let first = d.solve(&q, opts, None).next().map(|r| r.map(|_| ()));
    let took = t.elapsed();
    setter.join().expect("the setter ends");
    (first, took)
}

#[test]
fn runaway_goals_end_with_e0912_when_interrupted() {
    let mut d = db("loop(X) :- loop(X).\nnat(0).\nnat(N) :- nat(M), N is M + 1.");
    for goal in [
        "repeat, fail",
        "between(1, inf, X), fail",
        "loop(1)",
        "nat(N), fail",
        "length(L, N), fail",
        // the interrupt is not an error `catch/3` may catch
        "catch((repeat, fail), _, true)",
    ] {
        let (first, took) = interrupted(&mut d, goal);
        assert_eq!(first, Some(Err(EngineError::Interrupted)), "{goal}");
        assert!(took < Duration::from_secs(10), "{goal} took {took:?}");
    }
    assert_eq!(EngineError::Interrupted.code(), "E0912");
    assert_eq!(
        EngineError::Interrupted.to_string(),
        "E0912: query interrupted"
    );
}

#[test]
fn a_flag_that_is_not_set_changes_nothing() {
    let mut d = db("p(1). p(2).");
    let q = d.query_text("p(X)").value.expect("goal reads");
    let opts = Options {
        interrupt: Some(Arc::new(AtomicBool::new(false))),
        ..Options::default()
    };
    assert_eq!(d.solve(&q, opts, None).count(), 2);
}

#[test]
fn may_have_more_is_false_after_a_last_answer_without_choicepoints() {
    // (goal, may_have_more after each answer)
    let cases: &[(&str, &[bool])] = &[
        ("X = 1", &[false]),
        ("true", &[false]),
        ("p(X)", &[true, false]),
        ("p(1)", &[false]),
        ("member(X, [a, b])", &[true, false]),
        ("between(1, 3, X)", &[true, true, false]),
        ("catch(X = 1, _, true)", &[false]),
        ("(X = 1 ; X = 2)", &[true, false]),
        ("once(p(X))", &[false]),
    ];
    let mut d = db("p(1). p(2).");
    for (goal, want) in cases {
        let q = d.query_text(goal).value.expect("goal reads");
        let mut sols = d.solve(&q, Options::default(), None);
        let mut got = Vec::new();
        while let Some(a) = sols.next() {
            a.expect("no error");
            got.push(sols.may_have_more());
        }
        assert_eq!(&got, want, "{goal}");
    }
}
