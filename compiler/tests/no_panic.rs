//! No input makes the compiler panic.
//!
//! At least 10,000 inputs, random and mutated from the shipped `.fab` files
//! (deletions, insertions of delimiters, quotes, comment openers and
//! non-ASCII text, truncations, swapped and repeated lines, deep nesting),
//! go through the parser, the printer and the whole check, and must keep
//! the invariants of `faber_compiler::testing::check_invariants` (the fuzz
//! target checks the same function): every diagnostic points inside its
//! file on character boundaries; the printer keeps every comment; an input
//! that parses cleanly prints to text that parses back to the same tree and
//! is a fixed point. The generator is seeded: the same inputs every run.
//! The run's statistics must stay in stated ranges (the mutants must still
//! exercise both the error paths and the clean path), and every assertion
//! message shows them. Deep and long generated inputs (issue 12) go
//! through the same checks on a 2 MiB stack.

use faber_compiler::resolve::{Loader, NoFiles};
use faber_compiler::testing::{Outcome, check_invariants};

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

/// The shipped files (the one walker's list) with their texts.
fn corpus() -> Vec<(String, String)> {
    crate::walk::shipped_fab_files()
        .into_iter()
        .filter_map(|p| Some((crate::walk::display(&p), std::fs::read_to_string(&p).ok()?)))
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

/// Serves `use "…"` from the corpus by file name, for the shipped files.
/// The mutants get `NoFiles` ("cannot load" errors): loading the real
/// `tube_pull.fab` for each would take most of the time budget.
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

/// Inputs at ten times the sizes of issue 12's crashes, each with a good
/// item after it. Flat chains, which must parse cleanly, check and print
/// to a fixed point: a body of 200,000 goals, a `1 + 1 + …` of 500,000
/// terms, a spatial sum of 200,000 terms and a list of 200,000 elements.
/// Nesting, each one "nesting too deep" error: 500,000 prefix `-` and
/// 1,000,000 nested `(`, `[`, `{` and `f(`. `true` for the inputs that
/// must parse cleanly.
fn deep_inputs() -> Vec<(String, bool)> {
    let decl = "object a: object;\nderived p(x: object);\nderived r(x: number);\n";
    let nested = |open: &str, close: &str| {
        let n = 1_000_000;
        (
            format!(
                "{decl}p(X) :- X = {}a{}.\np(a).\n",
                open.repeat(n),
                close.repeat(n)
            ),
            false,
        )
    };
    vec![
        (
            format!(
                "{decl}p(X) :- {}.\np(a).\n",
                vec!["p(X)"; 200_000].join(", ")
            ),
            true,
        ),
        (
            format!("{decl}r(X) :- X is 1{}.\np(a).\n", " + 1".repeat(500_000)),
            true,
        ),
        (
            format!("{decl}r(X) :- X is {}1.\np(a).\n", "- ".repeat(500_000)),
            false,
        ),
        (
            format!(
                "{decl}spatial s(a: object, b: object) {{\n    a.xmin{} <= b.xmax;\n}}\np(a).\n",
                " + a.xmin".repeat(200_000)
            ),
            true,
        ),
        (
            format!(
                "{decl}derived l;\nl :- L = [{}], L = L.\np(a).\n",
                vec!["a"; 200_000].join(", ")
            ),
            true,
        ),
        nested("(", ")"),
        nested("[", "]"),
        nested("{", "}"),
        nested("f(", ")"),
    ]
}

#[test]
fn deep_and_long_inputs_do_not_panic() {
    for (i, (input, clean)) in deep_inputs().into_iter().enumerate() {
        // A 2 MiB stack (the harness's default, made explicit): the depth
        // bound on nesting, and walks along chains that iterate or grow
        // their stack on the heap, keep every stage within it.
        let outcome = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || check_invariants(&input, &mut NoFiles))
            .expect("spawn")
            .join()
            .unwrap_or_else(|_| panic!("deep input {i} panicked or overflowed"));
        let o = outcome.unwrap_or_else(|e| panic!("deep input {i}: {}", &e[..e.len().min(2000)]));
        assert_eq!(o.parsed_clean, clean, "deep input {i}: {o:?}");
        assert_eq!(o.parse_errors, !clean, "deep input {i}: {o:?}");
        assert_eq!(o.check_errors, !clean, "deep input {i}: {o:?}");
    }
}

/// Parse, print and check one input; a broken invariant fails the test.
fn run(input: &str, loader: &mut dyn Loader, stats: &mut Stats) {
    match check_invariants(input, loader) {
        Ok(outcome) => stats.add(outcome),
        Err(e) => panic!("{e}"),
    }
}

/// The share (percent) of the inputs that must parse cleanly: 14 on the
/// seeded run (1,427 of 10,000); a change of the generator or the parser
/// that moves it out of this range has stopped exercising the clean path
/// (the printer's fixed point) or the error path.
const CLEAN_PERCENT: std::ops::RangeInclusive<usize> = 5..=40;

/// The share (percent) of the inputs that must have parse errors: 85 on
/// the seeded run.
const PARSE_ERROR_PERCENT: std::ops::RangeInclusive<usize> = 50..=95;

/// Counts over the run, shown in every assertion message.
#[derive(Default, Debug)]
struct Stats {
    inputs: usize,
    parsed_clean: usize,
    parse_errors: usize,
    check_errors: usize,
}

impl Stats {
    fn add(&mut self, o: Outcome) {
        self.inputs += 1;
        self.parsed_clean += usize::from(o.parsed_clean);
        self.parse_errors += usize::from(o.parse_errors);
        self.check_errors += usize::from(o.check_errors);
    }

    /// The share of inputs, in percent.
    fn percent(&self, n: usize) -> usize {
        100 * n / self.inputs.max(1)
    }
}

#[test]
fn ten_thousand_bad_inputs_do_not_panic() {
    let corpus = corpus();
    assert!(
        corpus.len() >= 8,
        "found only {} shipped files",
        corpus.len()
    );
    let mut rng = Rng(0x00fa_be12_2024);
    let mut stats = Stats::default();
    let started = std::time::Instant::now();
    // The shipped files themselves, then mutants and noise.
    for (_, text) in &corpus {
        run(text, &mut Corpus(&corpus), &mut stats);
    }
    assert_eq!(
        stats.parsed_clean,
        corpus.len(),
        "a shipped file does not parse cleanly: {stats:?}"
    );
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
        run(&input, &mut NoFiles, &mut stats);
    }
    let summary = format!(
        "{stats:?}: {}% parsed cleanly, {}% had parse errors, {}% check errors, in {:?}",
        stats.percent(stats.parsed_clean),
        stats.percent(stats.parse_errors),
        stats.percent(stats.check_errors),
        started.elapsed()
    );
    // The mutations are gentle enough that some inputs still parse cleanly,
    // and rough enough that most do not: both paths are exercised.
    assert!(
        CLEAN_PERCENT.contains(&stats.percent(stats.parsed_clean)),
        "the share of clean parses left {CLEAN_PERCENT:?}: {summary}"
    );
    assert!(
        PARSE_ERROR_PERCENT.contains(&stats.percent(stats.parse_errors)),
        "the share of inputs with parse errors left {PARSE_ERROR_PERCENT:?}: {summary}"
    );
    assert!(
        stats.check_errors >= stats.parse_errors,
        "an input with parse errors compiled without errors: {summary}"
    );
}
