//! Files: the file-system [`Loader`], the `.fab` files under a user's
//! paths, and writing output (atomically to a file, or to standard output).

use crate::Error;
use faber_compiler::resolve::{Loader, normalise_path};
use faber_compiler::{Diagnostic, FileId, SourceMap, Span};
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

    /// Reads a file: its display name and its text. A file that is not
    /// valid UTF-8 is an [`Error::Io`] naming the first bad byte's offset
    /// and line.
    pub fn read(&self, path: &Path) -> Result<(String, String), Error> {
        let name = self.display(path);
        match utf8(self.read_bytes(path)?) {
            Ok(text) => Ok((name, text)),
            Err(bad) => Err(Error::Io {
                path: path.to_path_buf(),
                error: std::io::Error::new(std::io::ErrorKind::InvalidData, bad.describe(None)),
            }),
        }
    }

    /// Reads a file into `sources`: its id, and the diagnostic `E0006` when
    /// it is not valid UTF-8 (at the first bad byte, with its offset and
    /// line; the file then holds its text with each bad sequence replaced
    /// by U+FFFD, so that the diagnostic can show it). `Err` only when the
    /// file cannot be read.
    pub fn read_source(
        &self,
        sources: &mut SourceMap,
        path: &Path,
    ) -> Result<(FileId, Option<Diagnostic>), Error> {
        let name = self.display(path);
        Ok(add_source(sources, name, self.read_bytes(path)?))
    }

    /// A file's bytes.
    fn read_bytes(&self, path: &Path) -> Result<Vec<u8>, Error> {
        let full = match &self.base {
            Some(b) => b.join(path),
            None => path.to_path_buf(),
        };
        std::fs::read(full).map_err(|error| Error::Io {
            path: path.to_path_buf(),
            error,
        })
    }
}

/// Adds source text read from elsewhere (standard input) to `sources`
/// under `name`, as [`FsLoader::read_source`] adds a file: its id, and
/// `E0006` at the first bad byte when the bytes are not UTF-8.
pub fn add_source(
    sources: &mut SourceMap,
    name: String,
    bytes: Vec<u8>,
) -> (FileId, Option<Diagnostic>) {
    match utf8(bytes) {
        Ok(text) => (sources.add(name, text), None),
        Err(bad) => {
            let message = bad.describe(Some(&name));
            let text = String::from_utf8_lossy(&bad.bytes).into_owned();
            let file = sources.add(name, text);
            let at = bad.offset;
            let d = Diagnostic::error(
                "E0006",
                Span::new(file, at, at + '\u{fffd}'.len_utf8()),
                message,
            )
            .with_primary_label(format!(
                "the byte 0x{:02X} is not UTF-8 here",
                bad.bytes[at]
            ))
            .with_help("save the file as UTF-8: faber reads no other encoding");
            (file, Some(d))
        }
    }
}

/// Bytes as text, or where they are not UTF-8.
fn utf8(bytes: Vec<u8>) -> Result<String, NotUtf8> {
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.into_bytes();
        let line = bytes[..offset].iter().filter(|b| **b == b'\n').count() + 1;
        NotUtf8 {
            bytes,
            offset,
            line,
        }
    })
}

/// A file's bytes that are not valid UTF-8, and where the first bad byte is.
struct NotUtf8 {
    bytes: Vec<u8>,
    /// The first bad byte's offset.
    offset: usize,
    /// Its 1-based line.
    line: usize,
}

impl NotUtf8 {
    /// "`NAME` is not valid UTF-8: byte 0xE9 at offset 4 (line 1)"; without
    /// a name (an IO error names its path) "not valid UTF-8: …".
    fn describe(&self, name: Option<&str>) -> String {
        let what = name.map_or_else(String::new, |n| format!("`{n}` is "));
        format!(
            "{what}not valid UTF-8: byte 0x{:02X} at offset {} (line {})",
            self.bytes[self.offset], self.offset, self.line
        )
    }
}

/// The file that `use "path";` in the file named `from` names: relative to
/// `from`'s folder (to the working folder from a stdlib module), normalised.
pub fn use_target(from: &str, path: &str) -> PathBuf {
    let dir = if from.starts_with("std::") {
        PathBuf::new()
    } else {
        Path::new(from)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    };
    normalise_path(&dir.join(path))
}

impl Loader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String> {
        self.read(&use_target(from, path))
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

    /// The E0006 example of the language registry, its `\xE9` written as
    /// the byte: the erroneous one is reported at that byte, with its offset
    /// and line; the corrected one reads and compiles cleanly.
    #[test]
    fn a_file_that_is_not_utf8_is_e0006_at_its_first_bad_byte() {
        let info = faber_compiler::codes::LANGUAGE
            .iter()
            .find(|c| c.code == "E0006")
            .expect("E0006 is registered");
        let blocks = faber_compiler::codes::examples(info.explanation);
        let [bad, good, ..] = blocks.as_slice() else {
            panic!("E0006 has two examples");
        };
        let bytes = |text: &str| -> Vec<u8> {
            let (before, after) = text.split_once("\\xE9").unwrap_or((text, ""));
            [before.as_bytes(), &[0xE9], after.as_bytes()].concat()
        };
        let dir = std::env::temp_dir().join(format!("faber-driver-u-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp folder");
        std::fs::write(dir.join("bad.fab"), bytes(&format!("\n{bad}"))).expect("writes");
        std::fs::write(dir.join("good.fab"), good).expect("writes");
        let loader = FsLoader::relative_to(&dir);
        let mut sources = SourceMap::new();
        let bad_read = loader.read_source(&mut sources, Path::new("bad.fab"));
        let io = loader.read(Path::new("bad.fab"));
        let mut good_loader = loader.clone();
        let good_compiled =
            crate::compile_file(&mut sources, &mut good_loader, Path::new("good.fab"));
        let _ = std::fs::remove_dir_all(&dir);
        let (file, d) = bad_read.expect("bad.fab reads");
        let d = d.expect("bad.fab is not UTF-8");
        assert_eq!(d.code, "E0006");
        assert_eq!(
            d.message,
            "`bad.fab` is not valid UTF-8: byte 0xE9 at offset 6 (line 2)"
        );
        assert_eq!(sources.get(file).line_col(d.primary.start as usize), (2, 6));
        assert!(
            io.as_ref().is_err_and(|e| e
                .to_string()
                .ends_with("bad.fab: not valid UTF-8: byte 0xE9 at offset 6 (line 2)")),
            "{io:?}"
        );
        let good = good_compiled.expect("good.fab reads");
        assert!(good.diagnostics.is_empty(), "{:?}", good.diagnostics);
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
