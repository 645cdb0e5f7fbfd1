//! Parser tests: the shipped files parse cleanly, operators bind as in
//! standard Prolog, and errors say what was expected in words.

use super::*;
use crate::ast::{Item, TermKind};
use crate::diag::Diagnostic;

fn parse_ok(text: &str) -> Module {
    let (m, d) = parse(FileId(0), text);
    assert!(d.is_empty(), "unexpected diagnostics: {d:#?}");
    m
}

/// The one walker of shipped files, shared with the integration tests.
#[path = "../../../tests/src/walk.rs"]
mod walk;

fn read(path: &str) -> String {
    let p = walk::workspace_root().join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn shipped_files_parse() {
    let files = walk::shipped_fab_files();
    assert!(files.len() >= 8, "found only {files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let m = parse_ok(&text);
        assert!(m.items.len() > 1, "{}", f.display());
    }
}

fn term(text: &str) -> Term {
    match parse_term(FileId(0), text).into_result() {
        Ok((t, _)) => t,
        Err(d) => panic!("{text}: {d:#?}"),
    }
}

fn shape(t: &Term) -> String {
    match &t.kind {
        TermKind::Compound { functor, args } => format!(
            "{functor}({})",
            args.iter().map(shape).collect::<Vec<_>>().join(",")
        ),
        TermKind::Atom(a) => a.clone(),
        TermKind::Var(v) => v.clone(),
        TermKind::Anon => "_".into(),
        TermKind::Int(i) => i.to_string(),
        TermKind::Float(f) => format!("{f:?}"),
        TermKind::Str(s) => format!("{s:?}"),
        TermKind::List { items, tail } => format!(
            "[{}{}]",
            items.iter().map(shape).collect::<Vec<_>>().join(","),
            tail.as_ref()
                .map(|t| format!("|{}", shape(t)))
                .unwrap_or_default()
        ),
    }
}

#[test]
fn operators_bind_as_in_prolog() {
    let cases = [
        ("a :- b, c ; d", ":-(a,;(,(b,c),d))"),
        ("X is 1 + 2 * 3", "is(X,+(1,*(2,3)))"),
        ("X is 1 - 2 - 3", "is(X,-(-(1,2),3))"),
        ("X = -1", "=(X,-1)"),
        ("X is 3 - -2", "is(X,-(3,-2))"),
        ("X is 3 -1", "is(X,-(3,1))"),
        ("\\+ a = b", "\\+(=(a,b))"),
        ("(a -> b ; c)", ";(->(a,b),c)"),
        ("X = [1, 2 | T]", "=(X,[1,2|T])"),
        ("X = []", "=(X,[])"),
        ("X = 'hello world'", "=(X,hello world)"),
        ("a ^ b ^ c", "^(a,^(b,c))"),
        ("X = f(- a)", "=(X,f(-(a)))"),
        ("X = 0'a", "=(X,97)"),
        ("X == Y, X \\== Z", ",(==(X,Y),\\==(X,Z))"),
        ("X =.. [f, 1]", "=..(X,[f,1])"),
        ("X is 7 mod 3", "is(X,mod(7,3))"),
        ("X = 1.5e3", "=(X,1500.0)"),
        ("!", "!"),
        ("X = f(-)", "=(X,f(-))"),
        ("X = [-, +]", "=(X,[-,+])"),
        ("X = - (-)", "=(X,-(-))"),
        ("X is 1 rdiv 3", "is(X,rdiv(1,3))"),
        ("foo(A, _, \"s\")", "foo(A,_,\"s\")"),
    ];
    for (src, want) in cases {
        assert_eq!(shape(&term(src)), want, "{src}");
    }
}

#[test]
fn items_of_every_kind_parse() {
    let m = parse_ok(&read("domains/tube_pull/tube_pull.fab"));
    let kinds: Vec<&str> = m
        .items
        .iter()
        .map(|i| match i {
            Item::Module(_) => "module",
            Item::Use(_) => "use",
            Item::Sort(_) => "sort",
            Item::Object(_) => "object",
            Item::Pred(_) => "pred",
            Item::Clause(_) => "clause",
            Item::Tool(_) => "tool",
            Item::ToolInstance(_) => "instance",
            Item::Behaviour(_) => "behaviour",
            Item::Action(_) => "action",
            Item::Scene(_) => "scene",
            Item::State(_) => "state",
            Item::Demo(_) => "demo",
            Item::Learn(_) => "learn",
            Item::Hypothesis(_) => "hypothesis",
            Item::Examples(_) => "examples",
            Item::Problem(_) => "problem",
        })
        .collect();
    for k in [
        "module",
        "use",
        "sort",
        "object",
        "pred",
        "tool",
        "instance",
        "behaviour",
        "action",
        "scene",
        "state",
        "demo",
        "learn",
        "problem",
    ] {
        assert!(kinds.contains(&k), "no {k} item in {kinds:?}");
    }
    assert!(!m.comments.is_empty());
}

#[test]
fn errors_are_in_words_and_recovery_finds_more() {
    let src = "sort side = left | ;\nfoo(X) :- bar(X\nbaz(1).\nsort ok;\nobject a b: c;\n";
    let (m, d) = parse(FileId(0), src);
    assert_eq!(d.len(), 3, "{d:#?}");
    assert!(d[0].message.contains("expected a name"), "{}", d[0].message);
    assert!(!d.iter().any(|x| x.message.contains("ident")), "{d:#?}");
    // `sort ok;` still parsed.
    assert!(
        m.items
            .iter()
            .any(|i| matches!(i, Item::Sort(s) if s.name.name == "ok"))
    );
}

/// The one error of `src`.
fn one_error(src: &str) -> Diagnostic {
    let (_, d) = parse(FileId(0), src);
    assert_eq!(d.len(), 1, "{src}: {d:#?}");
    d.into_iter().next().expect("one diagnostic")
}

#[test]
fn a_mistyped_keyword_is_an_unknown_item_at_the_word() {
    let d = one_error("sort a;\nsotr box <: object;\n");
    assert_eq!(d.message, "unknown item `sotr`; did you mean `sort`?");
    assert_eq!(d.primary.range(), 8..12);
    let d = one_error("acton grab(x: box) { pre: p(x); }\n");
    assert_eq!(d.message, "unknown item `acton`; did you mean `action`?");
    assert_eq!(d.primary.range(), 0..5);
    let d = one_error("frobnicate box;\n");
    assert_eq!(d.message, "unknown item `frobnicate`");
    // A keyword followed by a bad word is still the plain syntax error.
    let d = one_error("sort Box;\n");
    assert!(d.message.starts_with("expected"), "{}", d.message);
}

#[test]
fn a_directive_that_does_not_parse_is_a_directive_error() {
    let src = "derived p;\n:- dynamic foo/1.\np.\n";
    let d = one_error(src);
    assert_eq!(d.code, "E0307");
    assert_eq!(&src[d.primary.range()], ":- dynamic foo/1.");
}

#[test]
fn unclosed_comments_and_quotes_point_where_they_open() {
    let src = "derived p;\np.\n/* open\np.\n";
    let d = one_error(src);
    assert_eq!(d.message, "unclosed comment");
    assert_eq!(d.primary.range(), 14..16);
    let src = "derived p;\np :- X = \"abc.\np.\n";
    let d = one_error(src);
    assert_eq!(d.message, "unclosed string");
    assert_eq!(d.primary.range(), 20..21);
    let src = "derived p;\np :- X = 'abc.\np.\n";
    assert_eq!(one_error(src).message, "unclosed quoted atom");
}

#[test]
fn a_nested_comment_is_said_not_to_nest() {
    let src = "derived p;\n/* a /* b */ c */\np.\n";
    let d = one_error(src);
    assert!(d.message.contains("comments do not nest"), "{}", d.message);
    assert_eq!(&src[d.primary.range()], "*/");
    assert_eq!(d.primary.start, 26);
    assert_eq!(d.labels.len(), 2, "{d:#?}");
    assert_eq!(d.labels[0].span.start, 16);
}

#[test]
fn a_mistyped_keyword_inside_an_item_gets_a_suggestion() {
    let src = "sort box <: object;\nderived p(x: box);\naction grab(x: box) { pr: p(x); }\n";
    let d = one_error(src);
    assert!(
        d.message.ends_with("found `pr`; did you mean `pre`?"),
        "{}",
        d.message
    );
    // No operator is suggested for a word in a clause.
    let d = one_error("derived p;\np :- foo bar.\n");
    assert!(!d.message.contains("did you mean"), "{}", d.message);
}

#[test]
fn prolog_files_get_no_faber_item_or_directive_errors() {
    let (_, d) = parse_prolog(FileId(0), ":- dynamic foo/1.\nsotr box.\n");
    assert_eq!(d.len(), 2, "{d:#?}");
    assert!(d.iter().all(|d| d.code == "E0001"), "{d:#?}");
    assert!(
        !d.iter().any(|d| d.message.contains("unknown item")),
        "{d:#?}"
    );
    // Unclosed comments are said so in Prolog too.
    let (_, d) = parse_prolog(FileId(0), "p.\n/* open\n");
    assert_eq!(d[0].message, "unclosed comment");
}

/// Text like `base64 -w100 /dev/urandom | head -c LEN`, from a fixed seed.
fn garbage(len: usize, seed: u64) -> String {
    const B64: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut x = seed;
    let mut out = String::with_capacity(len);
    while out.len() < len {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        if out.len() % 101 == 100 {
            out.push('\n');
        } else {
            out.push(B64[(x >> 58) as usize] as char);
        }
    }
    out
}

/// `text` with a few characters deleted, doubled or inserted, from a seed.
fn mutated(text: &str, seed: u64) -> String {
    let mut x = seed;
    let mut next = |n: usize| {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((x >> 33) as usize) % n.max(1)
    };
    let mut t: Vec<char> = text.chars().collect();
    for _ in 0..1 + next(3) {
        let i = next(t.len());
        match next(3) {
            0 => {
                t.remove(i);
            }
            1 => t.insert(i, t[i]),
            _ => t.insert(
                i,
                ".;,()[]{}:-+*/ \n'\"%|"[next(20)..]
                    .chars()
                    .next()
                    .unwrap_or(' '),
            ),
        }
    }
    t.into_iter().collect()
}

#[test]
fn windowed_parsing_reports_what_parsing_all_the_rest_does() {
    // Issue 25, item 7: the parser recovers from an error on a window of
    // the text, not all of it; the items and diagnostics must be the same.
    let mut texts: Vec<String> = vec![garbage(30_000, 1), garbage(5_000, 2)];
    let mut files = walk::shipped_fab_files();
    files.extend(walk::files_with_extension(
        &walk::workspace_root().join("tests/diagnostics"),
        "fab",
    ));
    for (k, f) in files.iter().enumerate() {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        texts.push(text.clone());
        for seed in 0..6 {
            texts.push(mutated(&text, (k * 100 + seed) as u64));
        }
    }
    assert!(texts.len() > 100, "{} texts", texts.len());
    let mut with_errors = 0;
    for (i, t) in texts.iter().enumerate() {
        for faber in [true, false] {
            let windowed = parse_windowed(FileId(0), t, faber, true);
            let whole = parse_windowed(FileId(0), t, faber, false);
            if !whole.1.is_empty() {
                with_errors += 1;
            }
            assert!(
                windowed == whole,
                "text {i} (faber {faber}) parses differently in windows:\n{t}\n\nwindowed: {:#?}\n\nwhole: {:#?}",
                windowed.1,
                whole.1
            );
        }
    }
    assert!(with_errors > 100, "only {with_errors} texts had errors");
}

#[test]
fn errors_in_garbage_cost_linear_time() {
    // Each error's construction scanned the rest of the file (pest finds
    // an error's line from the end of its input): 1 MB took 2.3 s, 40 KB
    // 20 ms. Twenty-five times the text must take about twenty-five times
    // as long, not 625 times.
    let time = |len: usize| {
        let text = garbage(len, 7);
        (0..2)
            .map(|_| {
                let t = std::time::Instant::now();
                let (_, diags) = parse(FileId(0), &text);
                assert!(diags.len() > len / 2_000, "{} errors", diags.len());
                t.elapsed()
            })
            .min()
            .unwrap_or_default()
    };
    let (small, large) = (time(40_000), time(1_000_000));
    let ratio = large.as_secs_f64() / small.as_secs_f64().max(1e-6);
    assert!(
        ratio < 60.0,
        "40 KB: {small:?}, 1 MB: {large:?} (ratio {ratio:.1}): not linear"
    );
}

#[test]
fn a_token_a_description_repeats_is_said_once() {
    let words = |ws: &[&str]| ws.iter().map(|w| w.to_string()).collect::<Vec<_>>();
    assert_eq!(
        drop_described(words(&["`.`", "a term", "`.` ending the clause", "`..`"])),
        words(&["a term", "`.` ending the clause", "`..`"])
    );
    assert_eq!(join_or(&words(&["`;`", "`=`"])), "`;` or `=`");
}
