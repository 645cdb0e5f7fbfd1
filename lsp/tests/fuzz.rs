//! Fuzz-style: 1,000 seeded random edit sequences on the shipped domain
//! files through the server binary. The server must never crash or answer
//! a request with an error, and the diagnostics it publishes after each
//! sequence must equal what `faber check` reports on the same text
//! (`faber_driver::compile_file`, the function `faber check` runs, on the
//! text written to the same path): the same codes at the same ranges.

use crate::common::{Client, temp_dir, uri};
use faber_compiler::ide::LineIndex;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// splitmix64: the same seed, the same sequences.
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
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Fragments an edit may insert: tokens of the language, and text that
/// is not ASCII.
const TOKENS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    ",",
    ";",
    ".",
    ":",
    "<:",
    ":-",
    "|",
    "=",
    "X",
    "_",
    "cube",
    "tube",
    "object",
    "sort",
    "part",
    "tool",
    "not ",
    "match s {",
    "=>",
    " ",
    "\n",
    "% c\n",
    "/*",
    "*/",
    "\"",
    "'",
    "é",
    "𝄞",
    "0.5",
    "-",
    "use \"tube_pull.fab\";\n",
    "use std::geometry;\n",
    "in_tube(",
    "tool_pose(h, b)",
    "hook_w1",
    "on_table(",
    "[a|T]",
];

fn floor(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// One random edit of a text.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let n = text.len();
    let a = floor(text, rng.below(n + 1));
    let b = floor(text, (a + rng.below(40)).min(n));
    let mut out = text.to_string();
    match rng.below(5) {
        0 => out.replace_range(a..b, ""),
        1 | 2 => out.insert_str(a, TOKENS[rng.below(TOKENS.len())]),
        3 => {
            let piece = text[a..b].to_string();
            let at = floor(text, rng.below(n + 1));
            out.insert_str(at, &piece);
        }
        _ => {
            let t = TOKENS[rng.below(TOKENS.len())];
            out.replace_range(a..b, t);
        }
    }
    out
}

/// What `faber check` reports on `path`: (code, range) of each diagnostic
/// in the file itself, deduplicated and sorted.
fn check(path: &Path) -> Vec<(String, [u32; 4])> {
    let mut sources = faber_compiler::SourceMap::new();
    let reported =
        faber_driver::compile_file(&mut sources, &mut faber_driver::FsLoader::new(), path)
            .expect("readable");
    let root = sources.find(&path.display().to_string()).expect("the root");
    let text = &sources.get(root).text;
    let index = LineIndex::new(text);
    let mut out: Vec<(String, [u32; 4])> = reported
        .diagnostics
        .iter()
        .filter(|d| d.primary.file == root)
        .map(|d| {
            let s = index.position(text, d.primary.start as usize);
            let e = index.position(text, d.primary.end as usize);
            (d.code.to_string(), [s.line, s.col, e.line, e.col])
        })
        .collect();
    out.sort();
    out.dedup();
    out
}

fn published(diags: &[Value]) -> Vec<(String, [u32; 4])> {
    let n = |v: &Value| v.as_u64().expect("a number") as u32;
    let mut out: Vec<(String, [u32; 4])> = diags
        .iter()
        .map(|d| {
            let r = &d["range"];
            (
                d["code"].as_str().expect("a code").to_string(),
                [
                    n(&r["start"]["line"]),
                    n(&r["start"]["character"]),
                    n(&r["end"]["line"]),
                    n(&r["end"]["character"]),
                ],
            )
        })
        .collect();
    out.sort();
    out.dedup();
    out
}

#[test]
fn a_thousand_random_edit_sequences_match_faber_check_and_never_crash() {
    let root = temp_dir("fuzz");
    let repo = crate::common::repo();
    let shipped = [
        "domains/tube_pull/tube_pull.fab",
        "domains/tube_pull/variants/near.fab",
        "domains/tube_pull/expected/initial.fab",
        "domains/tube_pull/expected/final.fab",
        "domains/blocks/blocks.fab",
        "domains/blocks/tower.fab",
    ];
    let mut files: Vec<(PathBuf, String)> = vec![];
    for rel in shipped {
        let from = repo.join(rel);
        let Ok(text) = std::fs::read_to_string(&from) else {
            continue;
        };
        let to = root.join(rel);
        std::fs::create_dir_all(to.parent().expect("dir")).expect("dir");
        std::fs::write(&to, &text).expect("copy");
        files.push((std::fs::canonicalize(&to).expect("there"), text));
    }
    assert!(files.len() >= 4, "the shipped files moved: {files:?}");
    let root = std::fs::canonicalize(&root).expect("there");
    let mut c = Client::start(&root);
    let mut rng = Rng(0x00fa_be12_0251_2026);
    let mut mismatches = vec![];
    let mut with_errors = 0;
    for seq in 0..1000 {
        let (path, original) = &files[rng.below(files.len())];
        let u = uri(path);
        c.open(&u, original);
        let mut text = original.clone();
        let steps = 1 + rng.below(4);
        for v in 1..=steps {
            text = mutate(&mut rng, &text);
            c.change(&u, v as i32, &text);
        }
        let got = published(&c.diagnostics(&u, Some(steps as i32)));
        // Requests on the mutated text never fail.
        let n = text.len();
        let at = floor(&text, rng.below(n + 1));
        let ix = LineIndex::new(&text);
        let p = ix.position(&text, at);
        let pos = json!({"line": p.line, "character": p.col});
        for method in [
            "textDocument/hover",
            "textDocument/definition",
            "textDocument/completion",
        ] {
            let r = c.request_raw(method, json!({"textDocument": {"uri": u}, "position": pos}));
            assert!(r.get("error").is_none(), "sequence {seq}: {method}: {r}");
        }
        if seq % 10 == 0 {
            let r = c.request_raw("textDocument/formatting", json!({"textDocument": {"uri": u}, "options": {"tabSize": 4, "insertSpaces": true}}));
            assert!(r.get("error").is_none(), "sequence {seq}: formatting: {r}");
            let r = c.request_raw(
                "textDocument/semanticTokens/full",
                json!({"textDocument": {"uri": u}}),
            );
            assert!(r.get("error").is_none(), "sequence {seq}: tokens: {r}");
        }
        // The same text on disk, checked as `faber check` checks it.
        std::fs::write(path, &text).expect("write");
        let want = check(path);
        std::fs::write(path, original).expect("restore");
        if !want.is_empty() {
            with_errors += 1;
        }
        if got != want {
            mismatches.push(format!(
                "sequence {seq} on {}:\n  server {got:?}\n  check  {want:?}",
                path.display()
            ));
        }
        c.notify("textDocument/didClose", json!({"textDocument": {"uri": u}}));
        // The close clears the document's diagnostics.
        assert_eq!(c.closed(&u), Vec::<Value>::new());
    }
    assert!(
        mismatches.is_empty(),
        "{} mismatches:\n{}",
        mismatches.len(),
        mismatches[..mismatches.len().min(5)].join("\n")
    );
    // The edits reach the checker: most sequences leave errors.
    assert!(with_errors > 500, "only {with_errors} sequences had errors");
    c.shutdown();
}
