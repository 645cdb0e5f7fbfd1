//! The predicates the engine provides itself, as `(name, arity)`.
//!
//! The checker accepts calls to these without a declaration; the control
//! constructs among them have goal arguments that it checks in turn.

/// Built-in predicates of the engine: its control constructs and its table
/// of built-ins, plus `*->`/2 and `halt`/0, which the checker knows and the
/// engine does not run yet. The compiler cannot depend on the engine, so
/// this is a copy: `tests/tests/builtins_sync.rs` compares it with
/// `faber_logic::builtin_names()` by value.
pub const PREDICATES: &[(&str, usize)] = &[
    ("!", 0),
    (",", 2),
    (";", 2),
    ("->", 2),
    ("*->", 2),
    ("halt", 0),
    ("true", 0),
    ("otherwise", 0),
    ("fail", 0),
    ("false", 0),
    ("=", 2),
    ("\\=", 2),
    ("unify_with_occurs_check", 2),
    ("==", 2),
    ("\\==", 2),
    ("@<", 2),
    ("@>", 2),
    ("@=<", 2),
    ("@>=", 2),
    ("compare", 3),
    ("var", 1),
    ("nonvar", 1),
    ("atom", 1),
    ("number", 1),
    ("integer", 1),
    ("float", 1),
    ("atomic", 1),
    ("compound", 1),
    ("callable", 1),
    ("is_list", 1),
    ("ground", 1),
    ("string", 1),
    ("is", 2),
    ("=:=", 2),
    ("=\\=", 2),
    ("<", 2),
    (">", 2),
    ("=<", 2),
    (">=", 2),
    ("succ", 2),
    ("plus", 3),
    ("functor", 3),
    ("arg", 3),
    ("=..", 2),
    ("copy_term", 2),
    ("numbervars", 3),
    ("term_variables", 2),
    ("findall", 3),
    ("findall", 4),
    ("forall", 2),
    ("aggregate_all", 3),
    ("between", 3),
    ("length", 2),
    ("sort", 2),
    ("sort", 4),
    ("keysort", 2),
    ("call", 1),
    ("call", 2),
    ("call", 3),
    ("call", 4),
    ("call", 5),
    ("call", 6),
    ("call", 7),
    ("call", 8),
    ("\\+", 1),
    ("not", 1),
    ("once", 1),
    ("ignore", 1),
    ("catch", 3),
    ("throw", 1),
    ("atom_codes", 2),
    ("atom_chars", 2),
    ("char_code", 2),
    ("atom_length", 2),
    ("atom_number", 2),
    ("number_codes", 2),
    ("atom_concat", 3),
    ("atomic_list_concat", 2),
    ("atomic_list_concat", 3),
    ("upcase_atom", 2),
    ("downcase_atom", 2),
    ("sub_atom", 5),
    ("atom_string", 2),
    ("string_concat", 3),
    ("string_chars", 2),
    ("string_codes", 2),
    ("string_to_atom", 2),
    ("string_length", 2),
    ("number_string", 2),
    ("term_to_atom", 2),
    ("write", 1),
    ("print", 1),
    ("writeln", 1),
    ("writeq", 1),
    ("write_canonical", 1),
    ("nl", 0),
    ("tab", 1),
    ("format", 1),
    ("format", 2),
    ("statistics", 2),
    ("must_be", 2),
    ("bagof", 3),
    ("setof", 3),
    ("listing", 1),
];

/// The library predicates of `stdlib/lists.fab`, which the engine loads into
/// every database: callable without a `use`, and replaced by a program's own
/// definition (as SWI-Prolog's autoloaded library is).
pub fn library() -> &'static [(String, usize)] {
    static LIB: std::sync::OnceLock<Vec<(String, usize)>> = std::sync::OnceLock::new();
    LIB.get_or_init(|| {
        let text = faber_stdlib::LISTS;
        let (m, _) = crate::syntax::parse(crate::span::FileId(0), text);
        let mut out: Vec<(String, usize)> = vec![];
        for item in &m.items {
            if let crate::ast::Item::Clause(c) = item {
                let key = match &c.head.kind {
                    crate::ast::TermKind::Atom(a) => (a.clone(), 0),
                    crate::ast::TermKind::Compound { functor, args } => {
                        (functor.clone(), args.len())
                    }
                    _ => continue,
                };
                if !key.0.starts_with('$') && !out.contains(&key) {
                    out.push(key);
                }
            }
        }
        out
    })
}

/// True for a built-in predicate (which a program cannot redefine).
pub fn is_builtin(name: &str, arity: usize) -> bool {
    PREDICATES.contains(&(name, arity))
}

/// True for a library predicate of `stdlib/lists.fab`.
pub fn is_library(name: &str, arity: usize) -> bool {
    library().iter().any(|(n, a)| n == name && *a == arity)
}

/// Which arguments of a control construct are goals.
pub fn goal_args(name: &str, arity: usize) -> &'static [usize] {
    match (name, arity) {
        (",", 2) | (";", 2) | ("->", 2) | ("*->", 2) | ("forall", 2) => &[0, 1],
        ("\\+", 1) | ("not", 1) | ("call", 1) | ("once", 1) | ("ignore", 1) => &[0],
        ("findall", 3) | ("findall", 4) | ("aggregate_all", 3) => &[1],
        ("catch", 3) => &[0, 2],
        _ => &[],
    }
}
