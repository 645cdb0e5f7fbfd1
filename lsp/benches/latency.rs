//! Latency of diagnostics after a change: a generated 10,000-line domain
//! is opened in the server binary (over its stdio, as an editor runs it);
//! then, run after run, one line is changed (a sort error put in and
//! taken out again) and the time from sending `didChange` to receiving
//! the `publishDiagnostics` of that version is measured. Prints the
//! median and the 90th percentile; the target is 100 ms.
//!
//! `cargo bench -p faber-lsp --bench latency [-- RUNS]`

#[path = "../tests/common/mod.rs"]
mod common;

use std::fmt::Write as _;
use std::time::Instant;

/// A domain of about `lines` lines: 40 sorts, then blocks of two
/// objects, a derived predicate with a fact and a rule, a fluent and an
/// action.
pub fn domain(lines: usize) -> String {
    let mut s =
        String::from("module big;\n\nuse std::geometry;\nuse std::tools;\nuse std::gripper;\n\n");
    for k in 0..40 {
        let _ = writeln!(s, "sort s{k} <: object;");
    }
    s.push('\n');
    let mut i = 0;
    while s.lines().count() < lines {
        let k = i % 40;
        let _ = write!(
            s,
            "object o{i}a, o{i}b: s{k};\nderived p{i}(x: s{k}, y: s{k});\np{i}(o{i}a, o{i}b).\np{i}(X, Y) :- p{i}(Y, X), X \\= Y.\nfluent f{i}(x: s{k});\naction act{i}(x: s{k}, y: s{k}) {{\n    pre: p{i}(x, y), not f{i}(x);\n    add: f{i}(x);\n}}\n\n"
        );
        i += 1;
    }
    s
}

/// The median of a few in-process runs of each phase, in milliseconds.
fn phases(text: &str) -> String {
    use faber_compiler::{SourceMap, check, ide, resolve, syntax};
    let mut t = [vec![], vec![], vec![], vec![], vec![]];
    for _ in 0..5 {
        let s = Instant::now();
        let _ = syntax::parse(faber_compiler::FileId(0), text);
        t[0].push(s.elapsed());
        let mut sources = SourceMap::new();
        let root = sources.add("big.fab", text.to_string());
        let s = Instant::now();
        let mut diags = vec![];
        let program = resolve::resolve(&mut sources, root, &mut resolve::NoFiles, &mut diags);
        t[1].push(s.elapsed());
        let s = Instant::now();
        let checked = check::check_keeping(&program);
        t[2].push(s.elapsed());
        let s = Instant::now();
        let _ = ide::index::index(&program, &sources, &checked.domain);
        t[3].push(s.elapsed());
        let mut sources = SourceMap::new();
        let root = sources.add("big.fab", text.to_string());
        let s = Instant::now();
        let _ = ide::analyse(sources, root, &mut resolve::NoFiles);
        t[4].push(s.elapsed());
    }
    let med = |v: &mut Vec<std::time::Duration>| {
        v.sort();
        v[v.len() / 2].as_secs_f64() * 1000.0
    };
    format!(
        "in process: parse {:.1} ms, resolve (parse + stdlib) {:.1} ms, check {:.1} ms, index {:.1} ms, whole analysis {:.1} ms",
        med(&mut t[0]),
        med(&mut t[1]),
        med(&mut t[2]),
        med(&mut t[3]),
        med(&mut t[4])
    )
}

fn main() {
    let runs: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(40);
    let dir = common::temp_dir("latency");
    let dir = std::fs::canonicalize(&dir).expect("there");
    let file = dir.join("big.fab");
    let text = domain(10_000);
    std::fs::write(&file, &text).expect("write");
    let lines = text.lines().count();
    let u = common::uri(&file);
    let mut c = common::Client::start(&dir);
    c.open(&u, &text);
    let first = c.diagnostics(&u, Some(0));
    assert!(first.is_empty(), "the generated domain is clean: {first:?}");
    let good = "p500(o500a, o500b).";
    let bad_line = "p500(o500a, o501b).";
    assert!(text.contains(good));
    let bad = text.replacen(good, bad_line, 1);
    let mut times = vec![];
    for run in 0..runs {
        let version = run as i32 + 1;
        let (t, want_errors) = if run % 2 == 0 {
            (&bad, true)
        } else {
            (&text, false)
        };
        let start = Instant::now();
        c.change(&u, version, t);
        let d = c.diagnostics(&u, Some(version));
        let ms = start.elapsed().as_secs_f64() * 1000.0;
        assert_eq!(!d.is_empty(), want_errors, "run {run}: {d:?}");
        times.push(ms);
    }
    c.shutdown();
    println!("{}", phases(&text));
    times.sort_by(f64::total_cmp);
    let at = |q: f64| times[((times.len() as f64 - 1.0) * q).round() as usize];
    println!(
        "lsp latency: {lines}-line domain, {runs} changes: diagnostics after a change median {:.1} ms, p90 {:.1} ms, min {:.1} ms, max {:.1} ms (target < 100 ms)",
        at(0.5),
        at(0.9),
        times[0],
        times[times.len() - 1]
    );
}
