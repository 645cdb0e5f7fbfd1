//! Files: the file-system [`Loader`], the `.fab` files under a user's
//! paths, and writing output (atomically to a file, or to standard output).

use crate::Error;
use faber_compiler::resolve::{Loader, normalise_path};
use std::path::{Component, Path, PathBuf};

/// Reads files from the file system: for `use "…"` (relative to the file
/// that names it, lexically normalised) and for the files a command names.
///
/// With no base folder ([`FsLoader::new`], the CLI), paths are taken as
/// given and shown as [`Path::display`] shows them. With a base
/// ([`FsLoader::relative_to`], the tests), paths are relative to it and
/// shown relative to it, joined with `/`, so that diagnostics name files
/// the same way on every machine.
#[derive(Debug, Clone, Default)]
pub struct FsLoader {
    base: Option<PathBuf>,
}

impl FsLoader {
    /// Paths as given (relative to the working folder).
    pub fn new() -> FsLoader {
        FsLoader { base: None }
    }

    /// Paths relative to `base`.
    pub fn relative_to(base: impl Into<PathBuf>) -> FsLoader {
        FsLoader {
            base: Some(base.into()),
        }
    }

    /// The name a file is shown by in diagnostics.
    pub fn display(&self, path: &Path) -> String {
        match self.base {
            None => path.display().to_string(),
            Some(_) => slash_joined(path),
        }
    }

    /// Reads a file: its display name and its text.
    pub fn read(&self, path: &Path) -> Result<(String, String), Error> {
        let full = match &self.base {
            Some(b) => b.join(path),
            None => path.to_path_buf(),
        };
        let text = std::fs::read_to_string(full).map_err(|error| Error::Io {
            path: path.to_path_buf(),
            error,
        })?;
        Ok((self.display(path), text))
    }
}

impl Loader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String> {
        let dir = if from.starts_with("std::") {
            PathBuf::new()
        } else {
            Path::new(from)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default()
        };
        self.read(&normalise_path(&dir.join(path)))
            .map_err(|e| e.to_string())
    }
}

/// A relative path's components joined with `/`, whatever the platform.
fn slash_joined(path: &Path) -> String {
    let mut out = String::new();
    for c in path.components() {
        if !(out.is_empty() || out.ends_with('/')) {
            out.push('/');
        }
        match c {
            Component::RootDir => out.push('/'),
            c => out.push_str(&c.as_os_str().to_string_lossy()),
        }
    }
    out
}

/// The `.fab` files named by `paths`: files as given, directories searched
/// recursively (sorted, for a stable order), each path normalised.
pub fn fab_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut out = vec![];
    for p in paths {
        if p.is_dir() {
            walk(p, &mut out).map_err(|error| Error::Io {
                path: p.clone(),
                error,
            })?;
        } else if p.exists() {
            out.push(normalise_path(p));
        } else {
            return Err(Error::Missing(p.clone()));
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
            out.push(normalise_path(&e));
        }
    }
    Ok(())
}

/// Writes a file atomically: a temporary file beside it, then a rename, so
/// that a failure never leaves a half-written file. The contents are text
/// or bytes (a PNG).
pub fn write_atomic(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), Error> {
    write_via_temporary(path, contents.as_ref()).map_err(|error| Error::Io {
        path: path.to_path_buf(),
        error,
    })
}

fn write_via_temporary(path: &Path, contents: &[u8]) -> std::io::Result<()> {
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
        f.write_all(contents)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_are_as_given_without_a_base_and_slash_joined_with_one() {
        let p = Path::new("lib").join("helper.fab");
        assert_eq!(FsLoader::new().display(&p), p.display().to_string());
        assert_eq!(FsLoader::relative_to("/x").display(&p), "lib/helper.fab");
    }

    #[test]
    fn used_files_are_found_relative_to_the_file_that_uses_them() {
        let base = std::env::temp_dir().join(format!("faber-driver-{}", std::process::id()));
        std::fs::create_dir_all(base.join("lib")).expect("temp folder");
        std::fs::write(base.join("lib").join("b.fab"), "module b;\n").expect("writes");
        let mut l = FsLoader::relative_to(&base);
        let got = l.load("lib/a.fab", "./sub/../b.fab");
        let missing = l.load("a.fab", "nope.fab");
        let _ = std::fs::remove_dir_all(&base);
        assert_eq!(got, Ok(("lib/b.fab".into(), "module b;\n".into())));
        assert!(
            missing.as_ref().is_err_and(|e| e.starts_with("nope.fab: ")),
            "{missing:?}"
        );
    }

    #[test]
    fn a_missing_path_is_named_and_an_atomic_write_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("faber-driver-w-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp folder");
        let out = dir.join("out.txt");
        let wrote = write_atomic(&out, "text");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .map(|r| r.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
            .unwrap_or_default();
        let text = std::fs::read_to_string(&out).ok();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(wrote.is_ok(), "{wrote:?}");
        assert_eq!(text.as_deref(), Some("text"));
        assert_eq!(left, vec![std::ffi::OsString::from("out.txt")]);
        let missing = fab_files(&[dir.join("gone")]);
        assert!(
            matches!(&missing, Err(e @ Error::Missing(_)) if e.to_string().ends_with("gone: no such file or directory")),
            "{missing:?}"
        );
    }
}
