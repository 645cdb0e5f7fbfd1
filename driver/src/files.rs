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
/// that a failure never leaves a half-written file, nor the temporary
/// file. The contents are text or bytes (a PNG).
///
/// A symbolic link is written through: its target (followed link by link,
/// and made if missing) is replaced and the link is kept. A target that
/// exists and is not a regular file (a folder, a FIFO, a device, a socket)
/// is refused, and left as it is: renaming over it would replace it.
pub fn write_atomic(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), Error> {
    write_via_temporary(path, contents.as_ref(), |_| Ok(())).map_err(|error| Error::Io {
        path: path.to_path_buf(),
        error,
    })
}

/// How many symbolic links [`link_target`] follows (Linux's own limit).
const MAX_LINKS: usize = 40;

/// The file a write to `path` must replace: `path` itself, or the end of
/// the chain of symbolic links it starts (a relative link is relative to
/// its own folder). The file need not exist.
fn link_target(path: &Path) -> std::io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&at)?;
                at = match at.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links in a row: is there a cycle?"
    )))
}

/// What a file that is not a regular one is, for the refusal.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// A temporary file that is removed when dropped unless it was renamed
/// into place: no error path (nor a panic) leaves it behind.
struct Temporary {
    path: PathBuf,
    kept: bool,
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if !self.kept {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// A file written in full beside its target, ready to be renamed over it
/// ([`Prepared::commit`]); dropped uncommitted, it is removed.
struct Prepared {
    tmp: Temporary,
    target: PathBuf,
    dir: PathBuf,
}

impl Prepared {
    /// Renames the temporary file over the target.
    fn commit(mut self) -> std::io::Result<()> {
        std::fs::rename(&self.tmp.path, &self.target)?;
        self.tmp.kept = true;
        // The rename is durable once the folder is; not every platform can
        // sync a folder, so this is best effort.
        if let Ok(d) = std::fs::File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

/// Writes `contents` to a temporary file beside `path`'s target (through
/// symbolic links), synced, with the permissions of the file it will
/// replace; refuses a target that is not a regular file.
fn prepare(path: &Path, contents: &[u8]) -> std::io::Result<Prepared> {
    use std::io::Write;
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let target = link_target(path)?;
    let existing = match std::fs::metadata(&target) {
        Ok(m) if !m.file_type().is_file() => {
            let what = kind_of(m.file_type());
            let through = if target == path {
                String::new()
            } else {
                format!(" (the link's target, {})", target.display())
            };
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("is {what}{through}, not a regular file: faber writes only regular files"),
            ));
        }
        Ok(m) => Some(m),
        Err(_) => None,
    };
    let dir = target
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = Temporary {
        path: dir.join(format!(".{name}.faber-tmp-{}-{n}", std::process::id())),
        kept: false,
    };
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp.path)?;
    f.write_all(contents)?;
    f.sync_all()?;
    drop(f);
    if let Some(meta) = existing {
        std::fs::set_permissions(&tmp.path, meta.permissions())?;
    }
    Ok(Prepared { tmp, target, dir })
}

/// [`write_atomic`]'s work, with `before_rename` run on the temporary file
/// once written (the tests make it fail).
fn write_via_temporary(
    path: &Path,
    contents: &[u8],
    before_rename: impl FnOnce(&Path) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let prepared = prepare(path, contents)?;
    before_rename(&prepared.tmp.path)?;
    prepared.commit()
}

/// Whether process `pid` runs, by `/proc` (a zombie, killed but not yet
/// reaped, does not); false where there is no `/proc`.
pub fn process_runs(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // `pid (comm) S …`: the state follows the last `)`.
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.trim_start().chars().next())
            .is_some_and(|state| state != 'Z' && state != 'X'),
        Err(_) => false,
    }
}

/// Removes the temporary files a killed writer left beside `path` (its
/// link target): `.NAME.faber-tmp-PID-N` whose process `PID` no longer
/// runs. A write that is killed (SIGKILL, a power cut) between creating its
/// temporary and renaming it cannot remove it itself; the next writer of
/// the same file calls this. Returns how many were removed. Where the
/// processes cannot be looked up (no `/proc`), nothing is removed.
pub fn remove_stale_temporaries(path: &Path) -> usize {
    let Ok(target) = link_target(path) else {
        return 0;
    };
    let dir = target
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return 0;
    };
    if !Path::new("/proc/self").exists() {
        return 0;
    }
    let prefix = format!(".{name}.faber-tmp-");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.split('-').next())
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if !(pid == std::process::id() || process_runs(pid))
            && std::fs::remove_file(e.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

/// Writes several files as one set: every file is first written in full
/// beside its target (as [`write_atomic`] does), and only when all of them
/// are written are they renamed into place, in the order given. A failure
/// while writing any of them (a folder in the way, a full disk, a
/// read-only file's folder) replaces none: the old set stays whole and no
/// temporary file is left. What is left open is a crash between two of
/// the renames (microseconds apart), after which the files renamed are
/// new and the rest old; put the file that says the set is complete last.
pub fn write_atomic_set(files: &[(&Path, &[u8])]) -> Result<(), Error> {
    let mut prepared = Vec::with_capacity(files.len());
    for (path, contents) in files {
        prepared.push(prepare(path, contents).map_err(|error| Error::Io {
            path: path.to_path_buf(),
            error,
        })?);
    }
    for ((path, _), p) in files.iter().zip(prepared) {
        p.commit().map_err(|error| Error::Io {
            path: path.to_path_buf(),
            error,
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_is_written_whole_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("faber-set-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("c")).expect("temp folder");
        let (a, b, c) = (dir.join("a"), dir.join("b"), dir.join("c"));
        std::fs::write(&a, "old a").expect("writes");
        std::fs::write(&b, "old b").expect("writes");
        // The third target is a folder: nothing may change.
        let failed = write_atomic_set(&[(&a, b"new a"), (&b, b"new b"), (&c, b"new c")]);
        let after: Vec<String> = [&a, &b]
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap_or_default())
            .collect();
        let names: Vec<String> = std::fs::read_dir(&dir)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        let written = write_atomic_set(&[(&a, b"new a"), (&b, b"new b")]);
        let now: Vec<String> = [&a, &b]
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap_or_default())
            .collect();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(failed.is_err_and(|e| e.to_string().contains("a folder")));
        assert_eq!(after, ["old a", "old b"]);
        assert_eq!(names.len(), 3, "temporaries left: {names:?}");
        assert!(written.is_ok());
        assert_eq!(now, ["new a", "new b"]);
    }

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

    /// The names in a folder, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    /// A fresh folder for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("faber-driver-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp folder");
        dir
    }

    #[cfg(unix)]
    #[test]
    fn a_write_to_a_symbolic_link_replaces_its_target_and_keeps_the_link() {
        use std::os::unix::fs::symlink;
        let dir = scratch("link");
        std::fs::create_dir_all(dir.join("a")).expect("folder");
        std::fs::create_dir_all(dir.join("b")).expect("folder");
        std::fs::write(dir.join("b/real.fab"), "old").expect("writes");
        // A relative link to a relative link in another folder.
        symlink("../b/real.fab", dir.join("a/mid.fab")).expect("link");
        symlink("mid.fab", dir.join("a/link.fab")).expect("link");
        let wrote = write_atomic(&dir.join("a/link.fab"), "new");
        // A dangling link: its target is made.
        symlink("made.fab", dir.join("a/dangling.fab")).expect("link");
        let made = write_atomic(&dir.join("a/dangling.fab"), "made");
        // A cycle of links is an error, not a hang.
        symlink("loop2", dir.join("loop1")).expect("link");
        symlink("loop1", dir.join("loop2")).expect("link");
        let cycle = write_atomic(&dir.join("loop1"), "x");
        let is_link = |p: &str| {
            std::fs::symlink_metadata(dir.join(p)).is_ok_and(|m| m.file_type().is_symlink())
        };
        let (a, b) = (names(&dir.join("a")), names(&dir.join("b")));
        let real = std::fs::read_to_string(dir.join("b/real.fab")).ok();
        let made_text = std::fs::read_to_string(dir.join("a/made.fab")).ok();
        let links = (
            is_link("a/link.fab"),
            is_link("a/mid.fab"),
            is_link("a/dangling.fab"),
        );
        let _ = std::fs::remove_dir_all(&dir);
        assert!(wrote.is_ok() && made.is_ok(), "{wrote:?} {made:?}");
        assert_eq!(real.as_deref(), Some("new"));
        assert_eq!(made_text.as_deref(), Some("made"));
        assert_eq!(links, (true, true, true));
        assert_eq!(a, ["dangling.fab", "link.fab", "made.fab", "mid.fab"]);
        assert_eq!(b, ["real.fab"]);
        assert!(
            cycle
                .as_ref()
                .is_err_and(|e| e.to_string().contains("symbolic links in a row")),
            "{cycle:?}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_or_a_folder_is_refused_and_left_as_it_is() {
        use std::os::unix::fs::{FileTypeExt, symlink};
        let dir = scratch("special");
        std::fs::create_dir_all(dir.join("sub")).expect("folder");
        let folder = write_atomic(&dir.join("sub"), "x");
        assert!(
            folder.as_ref().is_err_and(|e| e.to_string().ends_with(
                "sub: is a folder, not a regular file: faber writes only regular files"
            )),
            "{folder:?}"
        );
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            symlink("pipe", dir.join("to_pipe")).expect("link");
            let direct = write_atomic(&fifo, "x");
            let through = write_atomic(&dir.join("to_pipe"), "x");
            let still = std::fs::symlink_metadata(&fifo).is_ok_and(|m| m.file_type().is_fifo());
            assert!(still, "the FIFO was replaced");
            assert!(
                direct.as_ref().is_err_and(|e| e
                    .to_string()
                    .contains("pipe: is a FIFO, not a regular file")),
                "{direct:?}"
            );
            assert!(
                through.as_ref().is_err_and(|e| e
                    .to_string()
                    .contains("to_pipe: is a FIFO (the link's target, ")),
                "{through:?}"
            );
        } else {
            eprintln!("mkfifo is not available: the FIFO case was not tried");
        }
        let left = names(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert!(
            left.iter().all(|n| !n.contains("faber-tmp")),
            "temporary files left: {left:?}"
        );
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = scratch("fail");
        let out = dir.join("out.txt");
        std::fs::write(&out, "old").expect("writes");
        let failed = write_via_temporary(&out, b"new", |tmp| {
            assert!(tmp.exists(), "the temporary is written before the rename");
            Err(std::io::Error::other("disk on fire"))
        });
        let left = names(&dir);
        let text = std::fs::read_to_string(&out).ok();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(failed.is_err_and(|e| e.to_string() == "disk on fire"));
        assert_eq!(text.as_deref(), Some("old"));
        assert_eq!(left, ["out.txt"]);
    }
}
