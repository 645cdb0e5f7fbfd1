//! The one walker of the workspace's files: the shipped `.fab` files (every
//! one under `domains/` and `stdlib/`) and the Rust sources, each list
//! sorted, so that no test keeps a hand-written list that a new file can
//! miss.
//!
//! This file is compiled twice: as `faber_tests::walk`, and into the
//! compiler's own tests (`compiler/tests/*.rs`, `compiler/src/syntax/tests.rs`)
//! through `#[path]`, because the compiler's tests cannot depend on
//! `faber-tests`, which depends on the compiler. So it uses `std` only, and
//! finds the workspace root as the parent of the including crate's folder
//! (`CARGO_MANIFEST_DIR`): every crate that includes it sits directly under
//! the root. An includer uses only part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The workspace root: the parent of the including crate's folder.
pub fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| here.to_path_buf())
}

/// Every file under `dir` whose name ends with `.{ext}`, sorted; build
/// output (`target/`), npm's `node_modules/` and hidden folders are
/// skipped. A missing folder has no files.
pub fn files_with_extension(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for p in rd.filter_map(|e| e.ok().map(|e| e.path())) {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            let name = name.unwrap_or_default();
            if p.is_dir() {
                if name != "target" && name != "node_modules" && !name.starts_with('.') {
                    stack.push(p);
                }
            } else if p.extension().is_some_and(|x| x == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Every `.fab` file the project ships: all of `domains/` and `stdlib/`.
pub fn shipped_fab_files() -> Vec<PathBuf> {
    let root = workspace_root();
    let mut out = files_with_extension(&root.join("domains"), "fab");
    out.extend(files_with_extension(&root.join("stdlib"), "fab"));
    out
}

/// Every Rust file of the workspace, the fuzz crate's included.
pub fn rust_files() -> Vec<PathBuf> {
    files_with_extension(&workspace_root(), "rs")
}

/// A path relative to the workspace root, with `/`, for messages.
pub fn display(path: &Path) -> String {
    let root = workspace_root();
    let rel = path.strip_prefix(&root).unwrap_or(path);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}
