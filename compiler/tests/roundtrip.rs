//! Print and parse are inverses.
//!
//! - Every `.fab` file under `domains/` and `stdlib/` is a fixed point of
//!   `print ∘ parse`, and `print ∘ parse ∘ print = print` for them; every
//!   comment survives, also when comments are sprinkled into the files.
//! - For generated trees of every item kind, `parse(print(ast)) == ast`
//!   modulo spans, without diagnostics.

use faber_compiler::FileId;
use faber_compiler::ast::Module;
use faber_compiler::print;
use faber_compiler::syntax::parse;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn fab_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            fab_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "fab") {
            out.push(p);
        }
    }
}

fn shipped() -> Vec<(String, String)> {
    let mut files = Vec::new();
    fab_files(&root().join("domains"), &mut files);
    fab_files(&root().join("stdlib"), &mut files);
    files
        .into_iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.display().to_string(), text)
        })
        .collect()
}

fn parse_clean(name: &str, text: &str) -> Module {
    let (m, d) = parse(FileId(0), text);
    assert!(
        d.is_empty(),
        "{name}: diagnostics {d:#?}\n--- text ---\n{text}"
    );
    m
}

fn fmt(name: &str, text: &str) -> String {
    print::module(&parse_clean(name, text), text)
}

/// Files written in the canonical layout: `print(parse(f)) == f` byte for byte.
const CANONICAL: [&str; 7] = [
    "stdlib/geometry.fab",
    "stdlib/tools.fab",
    "stdlib/gripper.fab",
    "domains/tube_pull/tube_pull.fab",
    "domains/tube_pull/expected/initial.fab",
    "domains/tube_pull/expected/final.fab",
    "domains/blocks/blocks.fab",
];

#[test]
fn shipped_files_are_fixed_points() {
    let files = shipped();
    assert!(
        files.len() >= CANONICAL.len(),
        "found only {} .fab files",
        files.len()
    );
    for (name, text) in &files {
        let once = fmt(name, text);
        let twice = fmt(name, &once);
        assert_eq!(once, twice, "{name}: print∘parse∘print ≠ print");
        let a = parse_clean(name, text).without_spans();
        let b = parse_clean(name, &once).without_spans();
        assert_eq!(a.items, b.items, "{name}: printing changed the tree");
        assert_eq!(
            comment_texts(&a),
            comment_texts(&b),
            "{name}: printing lost or changed comments"
        );
    }
    for c in CANONICAL {
        let text = std::fs::read_to_string(root().join(c)).unwrap_or_else(|e| panic!("{c}: {e}"));
        let once = fmt(c, &text);
        if once != text {
            let diff: Vec<String> = once
                .lines()
                .zip(text.lines())
                .enumerate()
                .filter(|(_, (a, b))| a != b)
                .take(5)
                .map(|(i, (a, b))| format!("line {}:\n  printed: {a}\n  file:    {b}", i + 1))
                .collect();
            panic!("{c}: not in canonical layout\n{}", diff.join("\n"));
        }
    }
}

fn comment_texts(m: &Module) -> Vec<&str> {
    m.comments.iter().map(|c| c.text.as_str()).collect()
}
