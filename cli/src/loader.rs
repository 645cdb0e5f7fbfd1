//! The file system side of module loading: the CLI's [`Loader`], and the
//! collection of `.fab` files from the paths a user names.

use faber_compiler::resolve::Loader;
use std::path::{Path, PathBuf};

/// Loads `use "…"` files relative to the file that names them.
pub struct FsLoader;

impl Loader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String> {
        let base = if from.starts_with("std::") {
            PathBuf::new()
        } else {
            Path::new(from)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default()
        };
        let full = normalise(&base.join(path));
        let text =
            std::fs::read_to_string(&full).map_err(|e| format!("{}: {e}", full.display()))?;
        Ok((full.display().to_string(), text))
    }
}

/// Removes `.` and resolvable `..` components without touching the file system.
pub use faber_compiler::resolve::normalise_path as normalise;

/// The `.fab` files named by `paths`: files as given, directories searched
/// recursively (sorted, for a stable order).
pub fn fab_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = vec![];
    for p in paths {
        if p.is_dir() {
            walk(p, &mut out).map_err(|e| format!("{}: {e}", p.display()))?;
        } else if p.exists() {
            out.push(normalise(p));
        } else {
            return Err(format!("{}: no such file or directory", p.display()));
        }
    }
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for e in entries {
        if e.is_dir() {
            walk(&e, out)?;
        } else if e.extension().is_some_and(|x| x == "fab") {
            out.push(normalise(&e));
        }
    }
    Ok(())
}

/// Writes a file atomically: a temporary file beside it, then a rename, so
/// that a failure never leaves a half-written file.
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.faber-tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        if let Ok(meta) = std::fs::metadata(path) {
            std::fs::set_permissions(&tmp, meta.permissions())?;
        }
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
