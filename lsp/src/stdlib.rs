//! The embedded stdlib (and the codes' explanations) as read-only files,
//! so that a definition in `std::geometry` is an ordinary `file://` URI
//! every editor can open.
//!
//! The folder is `--stdlib-dir` / `$FABER_STDLIB_DIR` when given, else
//! `$XDG_CACHE_HOME/faber/stdlib/VERSION-HASH` (else under
//! `$HOME/.cache`, else the temporary folder), where `HASH` is a digest of
//! the embedded sources, so two builds never share a folder. Each module
//! is `NAME.fab` (mode 0444); each code's explanation is
//! `explain/CODE.md`, what a diagnostic's `codeDescription` points to.

use faber_compiler::CodeInfo;
use std::path::{Path, PathBuf};

/// Every code registry a diagnostic the server publishes may come from.
pub fn registries() -> impl Iterator<Item = &'static CodeInfo> {
    [
        faber_compiler::codes::LANGUAGE,
        faber_compiler::codes::PDDL,
        faber_driver::codes::ROBOT,
    ]
    .into_iter()
    .flatten()
}

/// A code's entry, if it has one.
pub fn explain(code: &str) -> Option<&'static CodeInfo> {
    registries().find(|c| c.code == code)
}

/// The folder holding the stdlib's files.
#[derive(Debug, Clone)]
pub struct Stdlib {
    /// Where the files are.
    pub dir: PathBuf,
}

fn digest() -> u64 {
    // FNV-1a over every module's name and text.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (n, s) in faber_stdlib::MODULES {
        for b in n.bytes().chain(s.bytes()).chain(std::iter::once(0)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The default folder (see the module docs).
pub fn default_dir() -> PathBuf {
    let leaf = format!("{}-{:016x}", env!("CARGO_PKG_VERSION"), digest());
    if let Some(d) = std::env::var_os("FABER_STDLIB_DIR") {
        return PathBuf::from(d);
    }
    if let Some(d) = std::env::var_os("XDG_CACHE_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(d).join("faber/stdlib").join(leaf);
    }
    if let Some(h) = std::env::var_os("HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(h).join(".cache/faber/stdlib").join(leaf);
    }
    std::env::temp_dir().join(format!("faber-stdlib-{leaf}"))
}

impl Stdlib {
    /// Writes the files into `dir` (or the default folder) unless they
    /// are there with the right text already.
    pub fn materialise(dir: Option<PathBuf>) -> Result<Stdlib, String> {
        let dir = dir.unwrap_or_else(default_dir);
        let dir = std::path::absolute(&dir).unwrap_or(dir);
        std::fs::create_dir_all(dir.join("explain"))
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        for (name, text) in faber_stdlib::MODULES {
            write_read_only(&dir.join(format!("{name}.fab")), text)?;
        }
        for c in registries() {
            let text = format!(
                "# {}: {}\n\n{}\n",
                c.code,
                c.title,
                c.explanation.trim_end()
            );
            write_read_only(&dir.join("explain").join(format!("{}.md", c.code)), &text)?;
        }
        Ok(Stdlib { dir })
    }

    /// The file of a stdlib display name (`std::geometry`).
    pub fn path_of(&self, display: &str) -> Option<PathBuf> {
        let name = display.strip_prefix("std::")?;
        faber_stdlib::MODULES
            .iter()
            .any(|(n, _)| *n == name)
            .then(|| self.dir.join(format!("{name}.fab")))
    }

    /// The display name (`std::geometry`) of a path in the folder.
    pub fn display_of(&self, path: &Path) -> Option<String> {
        let rest = path.strip_prefix(&self.dir).ok()?;
        let stem = rest.to_str()?.strip_suffix(".fab")?;
        faber_stdlib::MODULES
            .iter()
            .any(|(n, _)| *n == stem)
            .then(|| format!("std::{stem}"))
    }

    /// The file of a code's explanation, if the code has one.
    pub fn explanation_path(&self, code: &str) -> Option<PathBuf> {
        explain(code).map(|c| self.dir.join("explain").join(format!("{}.md", c.code)))
    }
}

fn write_read_only(path: &Path, text: &str) -> Result<(), String> {
    if std::fs::read_to_string(path).is_ok_and(|t| t == text) {
        return Ok(());
    }
    // A stale read-only copy: make it writable, then replace it.
    if let Ok(meta) = std::fs::metadata(path) {
        let mut p = meta.permissions();
        #[allow(clippy::permissions_set_readonly_false)]
        p.set_readonly(false);
        let _ = std::fs::set_permissions(path, p);
    }
    faber_driver::write_atomic(path, text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut p = meta.permissions();
    p.set_readonly(true);
    std::fs::set_permissions(path, p).map_err(|e| format!("{}: {e}", path.display()))
}
