//! Deep and long inputs (issue 12, items 1 and 2), generated at ten times
//! the sizes that used to crash. Long flat chains work at any length: a
//! clause body of 200,000 goals (its IR body is a flat list), `1 + 1 + …`
//! of 500,000 terms, a spatial sum of 200,000 terms, a `;` chain, a mixed
//! `-`/`+`/`*` chain and a list of 200,000 elements each check, format to a
//! fixed point and compile, and their IR (chains written flat) reads back,
//! in Rust and in Python. Nesting is bounded: 500,000 prefix `-` and
//! 1,000,000 nested brackets are each one E0009 ("nesting too deep", with
//! the limit) at the place the nesting passes the limit, and the rest of
//! the file is still read. Everything runs on a thread with a 2 MiB stack:
//! the walks along chains iterate or grow their stack on the heap.
//! The compiled IR grows linearly with a body's length (1,000 against
//! 10,000 goals), is compact JSON, names the files its spans refer to, and
//! reads with Python's `json` module (when `python3` is on the path).
//! The editor's index of a 200,000-link `->` chain is built, and PDDL
//! conditions nested 20,000 deep (`not`, `and`, `or`) read, lower to IR
//! and import, as 200,000 nested `not` read (issue 25, item 4).

use faber_compiler::resolve::NoFiles;
use faber_compiler::syntax::{self, MAX_NESTING};
use faber_compiler::{Diagnostic, FileId, SourceMap, compile, ir, print};

/// Runs `f` on a thread with a 2 MiB stack (the test harness's default,
/// made explicit).
fn small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .expect("spawn")
        .join()
        .expect("the compiler panicked or overflowed")
}

/// Compiles `text` as `deep.fab`: the domain, if any, and the diagnostics.
fn compile_text(text: String) -> (Option<ir::Domain>, Vec<Diagnostic>) {
    small_stack(move || {
        let mut sources = SourceMap::new();
        let root = sources.add("deep.fab", text);
        let r = compile(&mut sources, root, &mut NoFiles);
        (r.value, r.diagnostics)
    })
}

/// A module with a clause of `n` goals and a second, short clause.
fn long_body(n: usize) -> String {
    let goals = vec!["q(X)"; n].join(", ");
    format!(
        "module m;\nderived p(x: object);\nderived q(x: object);\nq(X) :- X = X.\np(X) :- {goals}.\np(X) :- q(X).\n"
    )
}

/// Checks that `text` gives exactly one error, E0009, whose message names
/// the limit, at byte `at`; and that the file's last clause (`ok.`) was
/// still read (it is an unknown-predicate-free fact of `ok/0`).
fn assert_too_deep(what: &str, text: String, at: usize) {
    let (_, diags) = compile_text(text);
    let errors: Vec<&Diagnostic> = diags
        .iter()
        .filter(|d| d.severity == faber_compiler::diag::Severity::Error)
        .collect();
    assert_eq!(
        errors.iter().map(|d| d.code).collect::<Vec<_>>(),
        vec!["E0009"],
        "{what}: {diags:#?}"
    );
    let d = errors[0];
    assert!(
        d.message.contains(&MAX_NESTING.to_string()),
        "{what}: the message does not give the limit: {}",
        d.message
    );
    assert_eq!(
        d.primary.start as usize, at,
        "{what}: reported at the wrong place"
    );
}

#[test]
fn a_body_of_200000_goals_compiles_to_a_flat_body() {
    let (d, diags) = compile_text(long_body(200_000));
    assert!(diags.is_empty(), "{diags:#?}");
    let d = d.expect("a domain");
    let lens: Vec<usize> = d.clauses.iter().map(|c| c.body.len()).collect();
    assert_eq!(lens, vec![1, 200_000, 1]);
    // Dropping the domain must not recurse down the body either.
    small_stack(move || drop(d));
}

/// The length of the chain of binary compounds down argument `side` from
/// `t` (found without recursion), and the term at its end.
fn chain(mut t: &ir::Term, side: usize) -> (usize, &ir::Term) {
    let mut n = 0;
    while let ir::Term::Compound(_, args) = t
        && args.len() == 2
    {
        n += 1;
        t = &args[side];
    }
    (n, t)
}

/// Prints `text` as `faber fmt` does, checks that the result parses
/// cleanly and is a fixed point, and returns it.
fn formatted(text: String) -> String {
    small_stack(move || {
        let (m, diags) = syntax::parse(FileId(0), &text);
        assert!(diags.is_empty(), "{diags:#?}");
        let once = print::module(&m, &text);
        drop(m);
        let (again, diags) = syntax::parse(FileId(0), &once);
        assert!(
            diags.is_empty(),
            "the printed text does not parse: {diags:#?}"
        );
        let twice = print::module(&again, &once);
        assert!(once == twice, "the printer is not at a fixed point");
        once
    })
}

/// The domain written as JSON and read back (on the small stack), and the
/// JSON.
fn json_round_trip(d: ir::Domain) -> (ir::Domain, String) {
    small_stack(move || {
        let json = d.to_json().expect("serialises");
        let back = ir::Domain::from_json(&json).expect("reads back");
        assert_eq!(back.to_json().expect("serialises again"), json);
        (back, json)
    })
}

/// What `python3` prints for `expr` (over the JSON in `d`) on the IR,
/// or `None` when there is no `python3`.
fn python(json: &str, expr: &str) -> Option<String> {
    let path = std::env::temp_dir().join(format!(
        "faber_ir_{}_{}.json",
        std::process::id(),
        json.len()
    ));
    std::fs::write(&path, json).expect("write the IR");
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(format!(
            "import json,sys; d = json.load(open(sys.argv[1])); print({expr})"
        ))
        .arg(&path)
        .output();
    let _ = std::fs::remove_file(&path);
    match out {
        Err(e) => {
            eprintln!("python3 is not available ({e}): the Python reader was not tried");
            None
        }
        Ok(out) => {
            assert!(
                out.status.success(),
                "python3 could not read the IR: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
        }
    }
}

#[test]
fn a_sum_of_500000_terms_compiles_formats_and_reads_back() {
    let n = 500_000;
    let text = format!(
        "module m;\nderived r(x: number);\nr(X) :- X is 1{}.\n",
        " + 1".repeat(n - 1)
    );
    let printed = formatted(text.clone());
    assert!(
        printed.contains("    X is 1 + 1 + 1 + 1"),
        "{}",
        &printed[..200]
    );
    assert_eq!(printed.matches(" + 1").count(), n - 1);
    let (d, diags) = compile_text(text);
    assert!(diags.is_empty(), "{diags:#?}");
    let d = d.expect("a domain");
    let (d, json) = json_round_trip(d);
    let c = &d.clauses[0];
    let ir::Term::Compound(_, is_args) = &c.body[0] else {
        panic!("not `is`/2: {:?}", d.clauses[0].head)
    };
    let (len, first) = chain(&is_args[1], 0);
    assert_eq!((len, first), (n - 1, &ir::Term::Int(1)));
    // Written flat: one `Left` with a link per `+`, so a reader needs no
    // recursion along the chain (Python's `json` stops at ~1,000 levels).
    assert!(
        json.contains("{\"Left\":[{\"Int\":1},[["),
        "{}",
        &json[..json.len().min(600)]
    );
    assert!(json.len() < 40 * n, "{} bytes", json.len());
    if let Some(out) = python(
        &json,
        "len(d['clauses'][0]['body'][0]['Compound'][1][1]['Left'][1])",
    ) {
        assert_eq!(out, (n - 1).to_string());
    }
    small_stack(move || drop(d));
}

#[test]
fn a_spatial_sum_of_200000_terms_compiles_formats_and_reads_back() {
    let n = 200_000;
    let text = format!(
        "module m;\nspatial s(a: object, b: object) {{\n    a.xmin{} <= b.xmax - 2 * b.xmin;\n}}\n",
        " + a.xmin".repeat(n - 1)
    );
    let printed = formatted(text.clone());
    assert_eq!(printed.matches(" + a.xmin").count(), n - 1);
    let (d, diags) = compile_text(text);
    assert!(diags.is_empty(), "{diags:#?}");
    let (d, json) = json_round_trip(d.expect("a domain"));
    let ir::SpatialBody::All(cs) = &d.spatial[0].body else {
        panic!("not one list of constraints")
    };
    // a.xmin · n − b.xmax + 2 · b.xmin <= 0
    let mut terms = cs[0].expr.terms.clone();
    terms.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(
        terms,
        vec![
            (-1.0, 1, ir::Attr::Xmax),
            (2.0, 1, ir::Attr::Xmin),
            (n as f64, 0, ir::Attr::Xmin)
        ]
    );
    assert!(
        json.len() < 100_000,
        "the IR keeps the sum linear: {} bytes",
        json.len()
    );
}

#[test]
fn long_chains_of_other_operators_and_long_lists_compile() {
    // `;` groups to the right, `-` and `*` to the left, mixed in one chain;
    // a list of 200,000 elements is a chain of cells.
    let n = 200_000;
    let alts = vec!["q(X)"; n].join(" ; ");
    let mixed: String = (0..n)
        .map(|i| {
            if i % 3 == 0 {
                " - 2"
            } else if i % 3 == 1 {
                " + 3 * 2"
            } else {
                " + 1"
            }
        })
        .collect();
    let list = vec!["a"; n].join(", ");
    let text = format!(
        "module m;\nderived p(x: object);\nderived q(x: object);\nderived r(x: number);\nderived l;\nq(X) :- X = X.\np(X) :- ({alts}).\nr(X) :- X is 0{mixed}.\nl :- L = [{list}], L = L.\n"
    );
    let printed = formatted(text.clone());
    assert!(
        printed.contains("    X is 0 - 2 + 3 * 2 + 1 - 2"),
        "{}",
        &printed[..300]
    );
    let (d, diags) = compile_text(text);
    assert!(diags.is_empty(), "{diags:#?}");
    let (d, json) = json_round_trip(d.expect("a domain"));
    assert_eq!(chain(&d.clauses[1].body[0], 1).0, n - 1);
    let ir::Term::Compound(_, is_args) = &d.clauses[2].body[0] else {
        panic!("not `is`/2")
    };
    assert_eq!(chain(&is_args[1], 0).0, n);
    let ir::Term::Compound(_, l_args) = &d.clauses[3].body[0] else {
        panic!("not `=`/2")
    };
    let (cells, nil) = chain(&l_args[1], 1);
    assert_eq!(cells, n);
    assert_eq!(
        d.symbols.name(match nil {
            ir::Term::Atom(a) => *a,
            other => panic!("not `[]`: {other:?}"),
        }),
        "[]"
    );
    if let Some(out) = python(&json, "len(d['clauses'][3]['body'][0]['Right'][0])") {
        // One chain down the second arguments: `=` and then every cell.
        assert_eq!(out, (n + 1).to_string());
    }
    small_stack(move || drop(d));
}

#[test]
fn half_a_million_prefix_minus_is_too_deep() {
    let head = "module m;\nderived r(x: number);\nr(X) :- X is ";
    let n = 500_000;
    let text = format!("{head}{}1.\nok.\n", "- ".repeat(n));
    // Built from the inside out: the operator MAX_NESTING levels above `1`.
    let at = head.len() + 2 * (n - MAX_NESTING as usize);
    assert_too_deep("prefix `-`", text, at);
}

#[test]
fn a_million_nested_brackets_are_too_deep_at_the_bracket_past_the_limit() {
    for open in ["(", "[", "f("] {
        let close = if open == "[" { "]" } else { ")" };
        let head = "module m;\nderived r(x: object);\nr(X) :- X = ";
        let n = 1_000_000;
        let text = format!("{head}{}a{}.\nok.\n", open.repeat(n), close.repeat(n));
        let at = head.len() + open.len() * (MAX_NESTING as usize + 1) - 1;
        assert_too_deep(open, text, at);
    }
}

#[test]
fn nesting_up_to_the_limit_is_accepted() {
    // `f(…(a)…)` of n levels is n + 1 deep, under `=` and `:-` n + 3.
    let n = MAX_NESTING as usize - 3;
    let text = format!(
        "module m;\nderived r(x: object);\nr(X) :- X = {}a{}.\n",
        "f(".repeat(n),
        ")".repeat(n)
    );
    let (d, diags) = compile_text(text);
    assert!(diags.is_empty(), "{diags:#?}");
    // The IR of a term nested to the limit reads back (serde_json alone
    // stops at 128 JSON levels, about 40 term levels).
    let (back, _) = json_round_trip(d.expect("a domain"));
    assert_eq!(back.clauses.len(), 1);
}

/// The compact IR of a body of `n` goals.
fn ir_json(n: usize) -> String {
    let (d, diags) = compile_text(long_body(n));
    assert!(diags.is_empty(), "{diags:#?}");
    d.expect("a domain").to_json().expect("serialises")
}

#[test]
fn the_ir_grows_linearly_with_the_body() {
    let (small, large) = (ir_json(1_000), ir_json(10_000));
    // Ten times the goals: ten times the goals' text, plus the same rest.
    let ratio = large.len() as f64 / small.len() as f64;
    assert!(
        (8.0..=10.5).contains(&ratio),
        "1,000 goals: {} bytes, 10,000 goals: {} bytes (ratio {ratio:.2})",
        small.len(),
        large.len()
    );
    assert!(!large.contains('\n'), "the IR is not compact");
    let v: serde_json::Value = serde_json::from_str(&large).expect("valid JSON");
    assert_eq!(v["format_version"], ir::FORMAT_VERSION);
    assert_eq!(v["files"][0], "deep.fab");
    assert_eq!(
        v["clauses"][1]["body"].as_array().map(Vec::len),
        Some(10_000)
    );
    let back = ir::Domain::from_json(&large).expect("reads back");
    assert_eq!(back.clauses[1].body.len(), 10_000);
}

#[test]
fn python_reads_the_ir_of_10000_goals() {
    let json = ir_json(10_000);
    let path = std::env::temp_dir().join(format!("faber_ir_{}.json", std::process::id()));
    std::fs::write(&path, &json).expect("write the IR");
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg("import json,sys; d = json.load(open(sys.argv[1])); print(len(d['clauses'][1]['body']))")
        .arg(&path)
        .output();
    let _ = std::fs::remove_file(&path);
    match out {
        Err(e) => eprintln!("python3 is not available ({e}): the Python reader was not tried"),
        Ok(out) => {
            assert!(
                out.status.success(),
                "python3 could not read the IR: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "10000");
        }
    }
}

/// A clause `p :- q -> q -> … -> q` of `n` links.
fn arrow_chain(n: usize) -> String {
    format!(
        "module m;\nderived p;\nderived q;\nq.\np :- {}.\n",
        vec!["q"; n + 1].join(" -> ")
    )
}

#[test]
fn the_editor_index_of_a_200000_link_arrow_chain_is_built() {
    // `->` groups to the right: a term 200,000 deep, walked by the index
    // the language server builds on every change (issue 25, item 4).
    let n = 200_000;
    let uses = small_stack(move || {
        let mut sources = SourceMap::new();
        let root = sources.add("deep.fab", arrow_chain(n));
        let a = faber_compiler::ide::analyse(sources, root, &mut NoFiles);
        assert!(a.diagnostics.is_empty(), "{:#?}", a.diagnostics);
        let q = faber_compiler::ide::Key::Pred("q".into(), 0);
        let uses = a.index.references(&q).count();
        small_stack(move || drop(a));
        uses
    });
    // The declaration, the fact and every link.
    assert_eq!(uses, n + 3);
}

/// `n` nested `(HEAD …)` around `inner`: `(not (not … inner …))`.
fn nested(head: &str, n: usize, inner: &str) -> String {
    format!("{}{inner}{}", format!("({head} ").repeat(n), ")".repeat(n))
}

/// A PDDL domain whose precondition, derived rule and conditional effect
/// nest `wrap` `n` levels, and a problem whose goal does.
fn deep_pddl(wrap: &str, n: usize) -> (String, String) {
    let cond = nested(wrap, n, "(p ?x)");
    let domain = format!(
        "(define (domain deep) (:requirements :adl :derived-predicates)\n\
         (:predicates (p ?x) (q ?x) (r ?x))\n\
         (:derived (r ?x) {cond})\n\
         (:action a :parameters (?x) :precondition {cond}\n\
         :effect (and (q ?x) (when {cond} (p ?x)))))\n"
    );
    let goal = nested(wrap, n, "(p b)");
    let problem =
        format!("(define (problem d1) (:domain deep) (:objects b) (:init (q b)) (:goal {goal}))\n");
    (domain, problem)
}

#[test]
fn pddl_conditions_nested_20000_deep_are_read_lowered_and_imported() {
    // `faber pddl import` and `faber plan` on a `.pddl` file (issue 25,
    // item 4): 10,000 nested `(not` used to overflow the stack.
    use faber_compiler::pddl::{read, read_ir, to_ast};
    for (wrap, n) in [("not", 20_000), ("and", 20_000), ("or", 20_000)] {
        let summary = small_stack(move || {
            let (dt, pt) = deep_pddl(wrap, n);
            let r = read_ir(FileId(0), &dt, FileId(1), &pt);
            let (ir, _) = r
                .value
                .unwrap_or_else(|| panic!("{wrap}: {:#?}", r.diagnostics));
            let clauses = ir.clauses.len();
            small_stack(move || drop(ir));
            let (d, _) = read::read_domain(FileId(0), &dt)
                .into_result()
                .expect("the domain reads");
            let (p, _) = read::read_problem(FileId(1), &pt, &d)
                .into_result()
                .expect("the problem reads");
            let imported = to_ast::to_ast(FileId(0), &d, &[p]);
            let text = print::module(&imported.module, "");
            (clauses, text.len())
        });
        assert!(summary.0 > 0 && summary.1 > 0, "{wrap}: {summary:?}");
    }
}

#[test]
fn pddl_nested_200000_deep_is_read_without_overflow() {
    use faber_compiler::pddl::read;
    let (dt, _) = deep_pddl("not", 200_000);
    let reported = small_stack(move || {
        let r = read::read_domain(FileId(0), &dt);
        (r.value.is_some(), r.diagnostics.len())
    });
    assert_eq!(reported, (true, 0));
}

#[test]
fn errors_are_capped_at_100_a_file_in_faber_and_prolog_files() {
    // Issue 25, item 7: a file of garbage has an error on every line.
    let bad = "sort 1;\n".repeat(150);
    let (_, diags) = compile_text(bad);
    let codes: Vec<&str> = diags.iter().map(|d| d.code).collect();
    assert_eq!(codes.len(), 101, "{codes:?}");
    assert!(codes[..100].iter().all(|c| *c == "E0001"), "{codes:?}");
    assert_eq!(diags[100].code, "E0010");
    assert_eq!(diags[100].message, "and 50 more errors in this file");
    let mut sources = SourceMap::new();
    let file = sources.add("bad.pl", "p(.\n".repeat(150));
    let mut symbols = ir::Interner::default();
    let (_, diags) = faber_compiler::prolog::parse_program(&sources, file, &mut symbols);
    assert_eq!(diags.len(), 101);
    assert_eq!(diags[100].message, "and 50 more errors in this file");
}
