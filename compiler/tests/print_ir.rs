//! IR clauses print back to source that compiles to the same IR
//! (`print::ir_clause`, through `unlower`): every clause of the tube_pull
//! domain, the hypotheses of its `expected/` files, and hand-made clauses
//! with lists, operators, negation, quoted atoms and numbers.

use faber_compiler::ast::{Item, Module};
use faber_compiler::ir::{self, Interner};
use faber_compiler::resolve::{Loader, normalise_path};
use faber_compiler::unlower::VarNames;
use faber_compiler::{FileId, SourceMap, compile, print, prolog, syntax};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Loads `use "…"` files relative to the file that names them.
struct Files;

impl Loader for Files {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String> {
        let dir = Path::new(from).parent().unwrap_or(Path::new("."));
        let p = normalise_path(&dir.join(path));
        let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        Ok((p.display().to_string(), text))
    }
}

/// Compiles `text` as the file `name`; fails the test on any error.
fn compile_text(name: &Path, text: &str) -> ir::Domain {
    compile_root(name, text).0
}

/// As [`compile_text`], with the root file's id.
fn compile_root(name: &Path, text: &str) -> (ir::Domain, FileId) {
    let mut sources = SourceMap::new();
    let id = sources.add(name.display().to_string(), text);
    let faber_compiler::Reported {
        value: d,
        diagnostics: diags,
    } = compile(&mut sources, id, &mut Files);
    let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
    assert!(
        errors.is_empty(),
        "{}: {errors:#?}\n--- text ---\n{text}",
        name.display()
    );
    (d.unwrap_or_else(|| panic!("{}: no IR", name.display())), id)
}

fn read(rel: &str) -> (PathBuf, String) {
    let p = normalise_path(&root().join(rel));
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    (p, text)
}

/// The one clause a printed clause parses to.
fn parse_clause(text: &str) -> faber_compiler::ast::Clause {
    let (m, d) = syntax::parse(FileId(0), text);
    assert!(d.is_empty(), "{text}: {d:#?}");
    match m.items.as_slice() {
        [Item::Clause(c)] => c.clone(),
        other => panic!("{text}: not one clause: {other:#?}"),
    }
}

/// A clause without its span, to compare what it says.
fn meaning(c: &ir::Clause) -> (ir::Term, Vec<ir::Term>, Vec<ir::Symbol>) {
    (c.head.clone(), c.body.clone(), c.var_names.clone())
}

/// `c` printed with its own variable names, and parsed back.
fn reprinted(c: &ir::Clause, symbols: &Interner) -> faber_compiler::ast::Clause {
    parse_clause(&print::ir_clause(c, symbols, VarNames::Table(&c.var_names)))
}

/// `m` printed without its comments (which the rewritten items no longer
/// sit among), to be compiled again.
fn text_of(m: &Module) -> String {
    print::module(
        &Module {
            comments: vec![],
            ..m.clone()
        },
        "",
    )
}

#[test]
fn every_tube_pull_clause_prints_back_to_itself() {
    let (path, text) = read("domains/tube_pull/tube_pull.fab");
    let before = compile_text(&path, &text);
    let (mut m, _) = syntax::parse(FileId(0), &text);
    let root_file = before.clauses.iter().find_map(|c| c.span).map(|s| s.file);
    let mut replaced = 0;
    for c in before
        .clauses
        .iter()
        .filter(|c| c.span.map(|s| s.file) == root_file)
    {
        let Some(span) = c.span else { continue };
        let at = m.items.iter().position(|i| {
            let s = i.span();
            (s.start, s.end) == (span.start, span.end)
        });
        if let Some(at) = at {
            m.items[at] = Item::Clause(reprinted(c, &before.symbols));
            replaced += 1;
        }
    }
    let clause_items = m
        .items
        .iter()
        .filter(|i| matches!(i, Item::Clause(_)))
        .count();
    assert!(
        replaced > 0 && replaced == clause_items,
        "{replaced} of {clause_items} clauses"
    );
    let after = compile_text(&path, &text_of(&m));
    let want: Vec<_> = before.clauses.iter().map(meaning).collect();
    let got: Vec<_> = after.clauses.iter().map(meaning).collect();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g, w);
    }
}

#[test]
fn every_clause_of_the_tube_pull_domain_reads_back_as_prolog() {
    let (path, text) = read("domains/tube_pull/tube_pull.fab");
    let d = compile_text(&path, &text);
    assert!(d.clauses.len() > 20, "{} clauses", d.clauses.len());
    for c in &d.clauses {
        let printed = print::ir_clause(c, &d.symbols, VarNames::Table(&c.var_names));
        let mut symbols = d.symbols.clone();
        let back = read_prolog(&printed, &mut symbols);
        assert_eq!(back.len(), 1, "{printed}");
        assert_eq!(meaning(&back[0]), meaning(c), "{printed}");
    }
}

#[test]
fn the_expected_hypotheses_print_back_to_themselves() {
    for rel in [
        "domains/tube_pull/expected/initial.fab",
        "domains/tube_pull/expected/final.fab",
    ] {
        let (path, text) = read(rel);
        let before = compile_text(&path, &text);
        assert!(!before.hypotheses.is_empty(), "{rel}: no hypotheses");
        let (mut m, _) = syntax::parse(FileId(0), &text);
        let mut k = 0;
        for item in &mut m.items {
            if let Item::Hypothesis(h) = item {
                let ir = &before.hypotheses[k];
                h.hg = reprinted(&ir.hg, &before.symbols);
                h.hs = reprinted(&ir.hs, &before.symbols);
                k += 1;
            }
        }
        assert_eq!(k, before.hypotheses.len(), "{rel}");
        let after = compile_text(&path, &text_of(&m));
        for (a, b) in after.hypotheses.iter().zip(&before.hypotheses) {
            assert_eq!(meaning(&a.hg), meaning(&b.hg), "{rel}");
            assert_eq!(meaning(&a.hs), meaning(&b.hs), "{rel}");
        }
    }
}

/// Reads Prolog clauses straight to IR.
fn read_prolog(text: &str, symbols: &mut Interner) -> Vec<ir::Clause> {
    let mut sources = SourceMap::new();
    let id = sources.add("hand.pl", text);
    let (clauses, d) = prolog::parse_program(&sources, id, symbols);
    assert!(d.is_empty(), "{text}: {d:#?}");
    clauses
}

#[test]
fn hand_made_clauses_print_back_to_themselves() {
    let src = r#"
        p([1, 2.5, -3|T], T, [], [[a]|[]]).
        q(X, Y) :- X is -(1) + Y * 2 - (3 - 4) ** 2 ^ 2, Y =.. [f|_], X \== Y, 0 =:= X mod 2.
        r(X) :- \+ member(X, [a, 'B', 'hello world', 'it''s', '\n', [], '[]', '{}', ';']), !.
        s('A b', "a \"string\"\n", 'x\x1B\y', 0.1, 1.0e100, -0.0, 1.5e-7, 9223372036854775807).
        t(X) :- ( X = a -> true ; X = b ; \+ \+ X = c ), \+ (X = d, X = e).
        u(- a, -(-(1)), - (-), 1 - -1, a = \+ b, f(:-, (a :- b)), {x, y}, '|'(a, b), (a | b)).
        v(_, _, X, X, _Named).
        w(X, Y) :- X @< Y ; X == Y, a:b:c = Y, X = (p :- q, r).
    "#;
    let mut symbols = Interner::default();
    let clauses = read_prolog(src, &mut symbols);
    assert_eq!(clauses.len(), 8);
    for c in &clauses {
        for names in [VarNames::Table(&c.var_names), VarNames::Letters] {
            let text = print::ir_clause(c, &symbols, names);
            let mut again = symbols.clone();
            let back = read_prolog(&text, &mut again);
            assert_eq!(back.len(), 1, "{text}");
            assert_eq!(back[0].head, c.head, "{text}");
            assert_eq!(back[0].body, c.body, "{text}");
            if matches!(names, VarNames::Table(_)) {
                assert_eq!(back[0].var_names, c.var_names, "{text}");
            }
        }
    }
}

#[test]
fn learned_clauses_print_in_the_fmt_layout() {
    let mut symbols = Interner::default();
    let c = &read_prolog("p(X, [a|Y]) :- q(X), \\+ r(Y, 'a b').", &mut symbols)[0];
    assert_eq!(
        print::ir_clause(c, &symbols, VarNames::Table(&c.var_names)),
        "p(X, [a|Y]) :- q(X), \\+ r(Y, 'a b')."
    );
    assert_eq!(
        print::ir_clause(c, &symbols, VarNames::Letters),
        "p(A, [a|B]) :- q(A), \\+ r(B, 'a b')."
    );
}
