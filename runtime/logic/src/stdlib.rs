//! The engine's library: `stdlib/lists.fab`, read with the Prolog reader and
//! loaded into every database (as SWI-Prolog autoloads `library(lists)`),
//! and the engine's own helpers in Prolog ([`BAGS`]: the grouping of
//! `bagof/3` and `setof/3`; [`CONTROL`]: `repeat/0`).

use crate::db::Database;
use faber_compiler::SourceMap;

/// The source of `std::lists`.
pub const LISTS: &str = faber_stdlib::LISTS;

/// The part of `bagof/3` and `setof/3` that is Prolog, as SWI-Prolog's
/// `boot/bags.pl` has it: the built-in strips `V^` from the goal, finds the
/// witness `W` (the goal's free variables, as a term `v(…)`) and calls
/// `findall(W-T, G, Ps), '$bag_pick'(Ps, W, L, bag|set)`. The pairs'
/// witnesses are bound to one shared list of variables (so that answers
/// that differ only in fresh variables fall in one bag), sorted by witness
/// (`keysort/2` for bagof, `sort/2` for setof), and each run of identical
/// witnesses is one answer, the last one deterministic.
pub const BAGS: &str = r#"
'$bag_pick'(Ps, W, L, bag) :- '$bag_bind'(Ps, _), keysort(Ps, S), '$bag_groups'(S, W, L).
'$bag_pick'(Ps, W, L, set) :- '$bag_bind'(Ps, _), sort(Ps, S), '$bag_groups'(S, W, L0), sort(L0, L).
'$bag_bind'([], _).
'$bag_bind'([K-_|Ps], Vs) :- term_variables(K, Ks), '$bag_prefix'(Ks, Vs), '$bag_bind'(Ps, Vs).
'$bag_prefix'([], _).
'$bag_prefix'([V|Vs], [V|Ds]) :- '$bag_prefix'(Vs, Ds).
'$bag_groups'([K-T|Ps], W, L) :- '$bag_same'(Ps, K, Ts, Rest), '$bag_select'(Rest, K, [T|Ts], W, L).
'$bag_same'([K1-T|Ps], K, [T|Ts], Rest) :- K1 == K, !, '$bag_same'(Ps, K, Ts, Rest).
'$bag_same'(Rest, _, [], Rest).
'$bag_select'([], K, B, K, B).
'$bag_select'([_|_], K, B, K, B).
'$bag_select'([P|Ps], _, _, W, L) :- '$bag_groups'([P|Ps], W, L).
"#;

/// Control predicates that are plain Prolog: `repeat/0`, as the ISO
/// standard defines it (each retry is an inference, so the step limit, the
/// clock and Ctrl-C at the top level stop `repeat, fail`).
pub const CONTROL: &str = r#"
repeat.
repeat :- repeat.
"#;

/// The engine's helpers in Prolog, each with the name its diagnostics use.
const HELPERS: [(&str, &str); 2] = [
    ("faber_logic::stdlib::BAGS", BAGS),
    ("faber_logic::stdlib::CONTROL", CONTROL),
];

/// Loads the library into a fresh database. The library is part of the
/// engine, so a clause that does not read or load is a bug: debug builds
/// stop here, and the tests check it too (see `stdlib_loads_cleanly`); a
/// release build skips the clause rather than panicking.
pub(crate) fn load(db: &mut Database) {
    let mut sources = SourceMap::new();
    let file = sources.add("stdlib/lists.fab", LISTS);
    let (clauses, diags) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    debug_assert!(diags.is_empty(), "std::lists does not read: {diags:?}");
    let errors = db.consult(&clauses);
    debug_assert!(errors.is_empty(), "std::lists does not load: {errors:?}");
    for (name, text) in HELPERS {
        let helper = sources.add(name, text);
        let (clauses, diags) =
            faber_compiler::prolog::parse_program(&sources, helper, db.symbols_mut());
        debug_assert!(diags.is_empty(), "{name} does not read: {diags:?}");
        let errors = db.consult(&clauses);
        debug_assert!(errors.is_empty(), "{name} does not load: {errors:?}");
    }
    db.mark_library();
}

/// The diagnostics and load errors of the library (empty when it is sound).
pub fn check() -> Vec<String> {
    let mut db = Database::with_symbols_bare();
    let mut sources = SourceMap::new();
    let file = sources.add("stdlib/lists.fab", LISTS);
    let (clauses, diags) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    let mut out: Vec<String> = diags
        .iter()
        .map(|d| format!("{}: {}", d.code, d.message))
        .collect();
    out.extend(db.consult(&clauses).iter().map(|e| e.to_string()));
    for (name, text) in HELPERS {
        let helper = sources.add(name, text);
        let (clauses, diags) =
            faber_compiler::prolog::parse_program(&sources, helper, db.symbols_mut());
        out.extend(diags.iter().map(|d| format!("{}: {}", d.code, d.message)));
        out.extend(db.consult(&clauses).iter().map(|e| e.to_string()));
    }
    out
}
