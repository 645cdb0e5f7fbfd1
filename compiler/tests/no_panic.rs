//! No input makes the compiler panic.
//!
//! At least 10,000 inputs, random and mutated from the shipped `.fab` files
//! (deletions, insertions of delimiters, quotes, comment openers and
//! non-ASCII text, truncations, swapped and repeated lines, deep nesting),
//! go through the parser, the printer and the whole check. Every diagnostic
//! must point inside its file on character boundaries; the printer must keep
//! every comment; an input that parses cleanly must print to text that parses
//! back to the same tree. The generator is seeded: the same inputs every run.

use faber_compiler::resolve::Loader;
use faber_compiler::syntax::parse;
use faber_compiler::{Diagnostic, FileId, SourceMap, Span, print};
use std::path::{Path, PathBuf};

/// A small deterministic generator (splitmix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }

    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

const TOKENS: [&str; 40] = [
    "(",
    ")",
    ".",
    ":-",
    "{",
    "}",
    ";",
    "'",
    "\"",
    "%",
    "/*",
    "*/",
    "[",
    "]",
    "|",
    ",",
    ":",
    "=>",
    "<:",
    "::",
    "-",
    "- -1",
    "0'",
    "\\",
    "\\+",
    "not ",
    "solve ",
    "\n",
    " ",
    "é",
    "λ→",
    "🦀",
    "\u{feff}",
    "\r\n",
    "1.5e",
    "0x",
    "X",
    "_",
    "tool ",
    "9999999999999999999999",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn corpus() -> Vec<(String, String)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        let mut ps: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        ps.sort();
        for p in ps {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "fab") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&root().join("domains"), &mut files);
    walk(&root().join("stdlib"), &mut files);
    files
        .into_iter()
        .filter_map(|p| Some((p.display().to_string(), std::fs::read_to_string(&p).ok()?)))
        .collect()
}

/// The char boundary at or before `i`.
fn floor(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn mutate(rng: &mut Rng, src: &str) -> String {
    let mut s = src.to_string();
    for _ in 0..1 + rng.below(4) {
        let at = floor(&s, rng.below(s.len() + 1));
        match rng.below(9) {
            0 => {
                let end = floor(&s, at + 1 + rng.below(8));
                s.replace_range(at..end, "");
            }
            1 | 2 => s.insert_str(at, rng.pick(&TOKENS)),
            3 => s.truncate(at),
            4 => {
                let mut lines: Vec<&str> = s.lines().collect();
                if lines.len() > 1 {
                    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                    lines.swap(a, b);
                }
                s = lines.join("\n");
            }
            5 => {
                let lines: Vec<&str> = s.lines().collect();
                if !lines.is_empty() {
                    let l = lines[rng.below(lines.len())].to_string();
                    s.insert_str(at, &format!("{l}\n"));
                }
            }
            6 => {
                let end = floor(&s, at + 1);
                s.replace_range(at..end, rng.pick(&["é", "\u{0}", "\t", "Ω", "'", "%"]));
            }
            7 => {
                // A comment somewhere: the printer must keep it.
                let c = rng.pick(&["% note\n", "/* note */", "/* multi\nline */ ", "%\n"]);
                s.insert_str(at, c);
            }
            _ => {
                let depth = 1 + rng.below(60);
                let open = rng.pick(&["(", "[", "{", "f(", "- ", "\\+ "]);
                s.insert_str(at, &open.repeat(depth));
            }
        }
    }
    s
}

fn random(rng: &mut Rng) -> String {
    let n = rng.below(40);
    let mut s = String::new();
    for _ in 0..n {
        match rng.below(3) {
            0 => s.push_str(rng.pick(&TOKENS)),
            1 => s.push_str(rng.pick(&[
                "a",
                "foo",
                "sort",
                "spatial p(x: t) {",
                "match",
                "Y",
                "42",
                "0.5",
            ])),
            _ => s.push(char::from_u32(rng.below(0x3000) as u32).unwrap_or('?')),
        }
    }
    s
}

fn span_ok(sources: &SourceMap, sp: Span) -> Result<(), String> {
    let text = &sources.get(sp.file).text;
    let (a, b) = (sp.start as usize, sp.end as usize);
    if a > b || b > text.len() {
        return Err(format!(
            "span {a}..{b} outside a text of {} bytes",
            text.len()
        ));
    }
    if !text.is_char_boundary(a) || !text.is_char_boundary(b) {
        return Err(format!("span {a}..{b} not on char boundaries"));
    }
    Ok(())
}

fn check_spans(sources: &SourceMap, ds: &[Diagnostic], input: &str) {
    for d in ds {
        let mut spans = vec![d.primary];
        spans.extend(d.labels.iter().map(|l| l.span));
        for sp in spans {
            if let Err(e) = span_ok(sources, sp) {
                panic!("{e}: {d:#?}\n--- input ---\n{input}");
            }
        }
    }
}

/// Serves `use "…"` from the corpus by file name. An empty corpus finds
/// nothing (the mutants get "cannot load" errors: loading the real
/// `tube_pull.fab` for each would take most of the time budget).
struct Corpus<'a>(&'a [(String, String)]);

impl Loader for Corpus<'_> {
    fn load(&mut self, _from: &str, path: &str) -> Result<(String, String), String> {
        let name = path.rsplit('/').next().unwrap_or(path);
        self.0
            .iter()
            .find(|(p, _)| p.ends_with(&format!("/{name}")))
            .map(|(p, t)| (p.clone(), t.clone()))
            .ok_or_else(|| format!("no file `{path}`"))
    }
}

/// Parse, print and check one input.
fn run(input: &str, corpus: &[(String, String)], stats: &mut Stats) {
    let t0 = std::time::Instant::now();
    let mut sources = SourceMap::new();
    let id = sources.add("input.fab", input);
    let (m, ds) = parse(id, input);
    stats.parse += t0.elapsed();
    check_spans(&sources, &ds, input);

    let printed = print::module(&m, input);
    for c in &m.comments {
        assert!(
            printed.contains(&c.text),
            "comment {:?} lost\n--- input ---\n{input}\n--- printed ---\n{printed}",
            c.text
        );
    }
    if ds.is_empty() {
        stats.clean += 1;
        let (back, ds2) = parse(FileId(0), &printed);
        assert!(
            ds2.is_empty(),
            "printed text does not parse: {ds2:#?}\n--- input ---\n{input}\n--- printed ---\n{printed}"
        );
        assert_eq!(
            back.without_spans().items,
            m.without_spans().items,
            "printing changed the tree\n--- input ---\n{input}\n--- printed ---\n{printed}"
        );
        assert_eq!(
            print::module(&back, &printed),
            printed,
            "print is not a fixed point\n--- input ---\n{input}"
        );
    }

    let t1 = std::time::Instant::now();
    let (_, ds) = faber_compiler::compile(&mut sources, id, &mut Corpus(corpus));
    stats.check += t1.elapsed();
    check_spans(&sources, &ds, input);
    stats.checked += 1;
}

#[derive(Default)]
struct Stats {
    inputs: usize,
    clean: usize,
    checked: usize,
    parse: std::time::Duration,
    check: std::time::Duration,
}

#[test]
fn ten_thousand_bad_inputs_do_not_panic() {
    let corpus = corpus();
    assert!(!corpus.is_empty());
    let mut rng = Rng(0x00fa_be12_2024);
    let mut stats = Stats::default();
    // The shipped files themselves, then mutants and noise.
    for (_, text) in &corpus {
        run(text, &corpus, &mut stats);
        stats.inputs += 1;
    }
    while stats.inputs < 10_000 {
        let input = if rng.below(10) == 0 {
            random(&mut rng)
        } else {
            let (_, src) = &corpus[rng.below(corpus.len())];
            // Whole files sometimes, a window of lines mostly (keeps it fast).
            let base = if rng.below(400) == 0 {
                src.clone()
            } else {
                let lines: Vec<&str> = src.lines().collect();
                let a = rng.below(lines.len());
                let b = (a + 1 + rng.below(8)).min(lines.len());
                lines[a..b].join("\n")
            };
            mutate(&mut rng, &base)
        };
        run(&input, &[], &mut stats);
        stats.inputs += 1;
    }
    assert!(stats.inputs >= 10_000);
    // The mutations are gentle enough that some inputs still parse cleanly.
    assert!(
        stats.clean > 100,
        "only {} inputs parsed cleanly",
        stats.clean
    );
    eprintln!(
        "{} inputs, {} parsed cleanly, {} checked; parse {:?}, check {:?}",
        stats.inputs, stats.clean, stats.checked, stats.parse, stats.check
    );
}
