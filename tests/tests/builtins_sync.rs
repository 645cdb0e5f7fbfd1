//! The checker's list of built-in predicates (`faber_compiler::builtins`)
//! must be the engine's table (`runtime/logic/src/builtins.rs`) plus its
//! control constructs: a built-in the engine has but the checker does not
//! know would be reported as unknown, and the other way round a call the
//! checker accepts would fail at run time.

use std::path::Path;

fn engine_table() -> Vec<(String, usize)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime/logic/src/builtins.rs");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let start = text
        .find("pub(crate) const BUILTINS")
        .expect("the engine's BUILTINS table");
    let mut out = vec![];
    for line in text[start..].lines().skip(1) {
        let l = line.trim();
        if l.starts_with("];") {
            break;
        }
        // ("name", arity, Variant),
        let Some(rest) = l.strip_prefix("(\"") else {
            continue;
        };
        let Some(end) = rest.find("\", ") else {
            continue;
        };
        let name = rest[..end].replace("\\\\", "\\");
        let arity: usize = rest[end + 3..]
            .split(',')
            .next()
            .and_then(|a| a.trim().parse().ok())
            .unwrap_or_else(|| panic!("bad table line: {l}"));
        out.push((name, arity));
    }
    assert!(out.len() > 50, "read only {} engine built-ins", out.len());
    out
}

#[test]
fn checker_and_engine_agree_on_builtins() {
    let engine = engine_table();
    let control = ["!", ",", ";", "->", "*->", "halt"];
    let checker: Vec<(String, usize)> = faber_compiler::builtins::PREDICATES
        .iter()
        .filter(|(n, _)| !control.contains(n))
        .map(|(n, a)| (n.to_string(), *a))
        .collect();
    let missing: Vec<_> = engine.iter().filter(|b| !checker.contains(b)).collect();
    let extra: Vec<_> = checker.iter().filter(|b| !engine.contains(b)).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "engine built-ins the checker does not know: {missing:?}\nchecker built-ins the engine does not have: {extra:?}"
    );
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
