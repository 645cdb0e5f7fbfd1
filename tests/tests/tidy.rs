//! Tidy checks over the whole source tree: every Rust file opens with `//!`
//! docs, and no placeholder (`todo!`, `unimplemented!`) or disabled
//! test (the `ignore` and `should_panic` attributes) is checked in.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if p.is_dir() {
            if name != "target" && !name.starts_with('.') {
                rust_files(&p, out);
            }
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

fn workspace_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = vec![];
    for dir in ["src", "compiler", "runtime", "tests", "fuzz"] {
        rust_files(&root.join(dir), &mut files);
    }
    assert!(
        files.len() > 20,
        "found only {} Rust files under {}",
        files.len(),
        root.display()
    );
    files
}

#[test]
fn every_rust_file_has_module_docs() {
    let missing: Vec<String> = workspace_files()
        .into_iter()
        .filter(|p| {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            !text.trim_start().starts_with("//!")
        })
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        missing.is_empty(),
        "files without `//!` module docs:\n{}",
        missing.join("\n")
    );
}

#[test]
fn no_placeholders_or_disabled_tests() {
    // Spelled in pieces so that this file does not match itself.
    let banned = [
        concat!("todo", "!("),
        concat!("unimplemented", "!("),
        concat!("#[", "ignore", "]"),
        concat!("#[", "should_panic"),
    ];
    let mut found = vec![];
    for p in workspace_files() {
        let text = std::fs::read_to_string(&p).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            if let Some(b) = banned.iter().find(|b| line.contains(**b)) {
                found.push(format!("{}:{}: {b}", p.display(), i + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "placeholders or disabled tests:\n{}",
        found.join("\n")
    );
}
