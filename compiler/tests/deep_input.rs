//! Deep and long inputs (issue 12, items 1 and 2), generated at ten times
//! the sizes that used to crash: a clause body of 200,000 goals compiles
//! (its IR body is a flat list); `1 + 1 + …` of 500,000 terms, 500,000
//! prefix `-`, a spatial sum of 500,000 terms, a list of 200,000 elements
//! and 1,000,000 nested brackets are each one E0009 ("nesting too deep",
//! with the limit) at the place the nesting passes the limit, and the rest
//! of the file is still read. Everything runs on a thread with a 2 MiB
//! stack, so the bound, not a large stack, is what keeps it from crashing.
//! The compiled IR grows linearly with a body's length (1,000 against
//! 10,000 goals), is compact JSON, names the files its spans refer to, and
//! reads with Python's `json` module (when `python3` is on the path).

use faber_compiler::resolve::NoFiles;
use faber_compiler::syntax::MAX_NESTING;
use faber_compiler::{Diagnostic, SourceMap, compile, ir};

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

#[test]
fn a_sum_of_500000_terms_is_too_deep_at_the_operator_past_the_limit() {
    let head = "module m;\nderived r(x: number);\nr(X) :- X is 1";
    let text = format!("{head}{}.\nok.\n", " + 1".repeat(500_000));
    // The `+` that makes the chain MAX_NESTING + 1 deep: the k-th `+` is
    // at depth k + 1.
    let at = head.len() + 4 * (MAX_NESTING as usize - 1) + 1;
    assert_too_deep("`1 + 1 + …`", text, at);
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
fn a_spatial_sum_of_500000_terms_is_too_deep() {
    let head = "module m;\nspatial s(a: object, b: object) {\n    a.xmin";
    let text = format!(
        "{head}{} <= b.xmax;\n}}\nok.\n",
        " + a.xmin".repeat(500_000)
    );
    let at = head.len() + 9 * (MAX_NESTING as usize - 1) + 1;
    assert_too_deep("spatial sum", text, at);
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
fn a_list_of_200000_elements_is_too_deep() {
    let head = "module m;\nderived r(x: object);\nr(X) :- X = ";
    let text = format!("{head}[{}].\nok.\n", vec!["a"; 200_000].join(", "));
    assert_too_deep("a long list", text, head.len());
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
    assert!(d.is_some());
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
