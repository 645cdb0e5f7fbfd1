//! The checker's list of built-in predicates (`faber_compiler::builtins`)
//! must be the engine's (`faber_logic::builtin_names`, its control
//! constructs and its table of built-ins), compared as values: a built-in
//! the engine has but the checker does not know would be reported as
//! unknown, and the other way round a call the checker accepts would fail at
//! run time.

/// Known to the checker, not run by the engine (yet): `*->` (soft cut) and
/// `halt`. A call of either is an unknown procedure at run time.
const CHECKER_ONLY: &[(&str, usize)] = &[("*->", 2), ("halt", 0)];

/// A built-in's name and arity.
type Indicator = (&'static str, usize);

/// `(engine built-ins the checker does not know, checker built-ins the
/// engine does not have)`.
fn differences(engine: &[Indicator], checker: &[Indicator]) -> (Vec<Indicator>, Vec<Indicator>) {
    let checker: Vec<_> = checker
        .iter()
        .copied()
        .filter(|b| !CHECKER_ONLY.contains(b))
        .collect();
    let missing = engine
        .iter()
        .copied()
        .filter(|b| !checker.contains(b))
        .collect();
    let extra = checker
        .iter()
        .copied()
        .filter(|b| !engine.contains(b))
        .collect();
    (missing, extra)
}

#[test]
fn checker_and_engine_agree_on_builtins() {
    let engine = faber_logic::builtin_names();
    let (missing, extra) = differences(&engine, faber_compiler::builtins::PREDICATES);
    assert!(
        missing.is_empty() && extra.is_empty(),
        "engine built-ins the checker does not know: {missing:?}\nchecker built-ins the engine does not have: {extra:?}"
    );
}

#[test]
fn a_builtin_missing_from_either_list_is_a_difference() {
    let engine = faber_logic::builtin_names();
    let checker = faber_compiler::builtins::PREDICATES;
    let without = |list: &[(&'static str, usize)]| -> Vec<(&'static str, usize)> {
        list.iter().copied().filter(|b| *b != ("succ", 2)).collect()
    };
    assert_eq!(
        differences(&engine, &without(checker)),
        (vec![("succ", 2)], vec![])
    );
    assert_eq!(
        differences(&without(&engine), checker),
        (vec![], vec![("succ", 2)])
    );
}

#[test]
fn the_engine_implements_the_control_constructs_it_compiles() {
    let engine = faber_logic::builtin_names();
    for c in [("!", 0), (",", 2), (";", 2), ("->", 2), ("call", 1)] {
        assert!(
            engine.contains(&c),
            "{c:?} not among the engine's built-ins"
        );
    }
}

#[test]
fn library_predicates_are_read_from_stdlib_lists() {
    let lib = faber_compiler::builtins::library();
    for p in [
        ("member", 2),
        ("append", 3),
        ("reverse", 2),
        ("nth0", 3),
        ("nth1", 3),
        ("last", 2),
    ] {
        assert!(
            lib.iter().any(|(n, a)| n == p.0 && *a == p.1),
            "{p:?} not in std::lists"
        );
    }
    assert!(
        !lib.iter().any(|(n, _)| n.starts_with('$')),
        "helpers must not be exported"
    );
}
