//! Shared helpers of the integration tests: the file-system loader
//! ([`FsLoader`], the driver's), the cases of `tests/diagnostics/` with
//! their inline expectations, the one
//! scanner of the codes the sources emit ([`codes_in_source`]), and the one
//! walker of the workspace's files ([`walk`], shared with the compiler's
//! tests).
//!
//! A diagnostics case is a `.fab` (or `.pl`) file directly inside
//! `tests/diagnostics/`; subfolders hold helper files that cases `use`. Each
//! case states what it must report in comments of the form
//!
//! ```text
//! %~ error[E0204] 7:55 the variable `S` cannot be both
//! %~ warning[W0001] lib/helper.fab:3:9 appears only once
//! ```
//!
//! that is severity, code, an optional file (relative to the folder; the
//! case itself when absent), a 1-based line and column (in characters), and
//! text the message must contain.

use faber_compiler::diag::Severity;
use faber_compiler::ir::Interner;
use faber_compiler::{Diagnostic, SourceMap};
use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

pub mod walk;

pub use walk::workspace_root;

/// The folder of diagnostics cases.
pub fn diagnostics_dir() -> PathBuf {
    workspace_root().join("tests").join("diagnostics")
}

/// Removes `.` and resolvable `..` components without touching the file system.
pub use faber_compiler::resolve::normalise_path as normalise;

/// The CLI's loader, used with a base folder ([`FsLoader::relative_to`]):
/// display names are paths relative to it (normalised lexically, joined
/// with `/`), so that diagnostics name files the same way on every machine.
pub use faber_driver::FsLoader;

/// Compiles a shipped file (`rel` to the workspace root) through the
/// driver, as the CLI would; panics with the diagnostics when it has errors
/// (for tests and benches of crates that run on shipped domains).
pub fn compile_shipped(rel: &str) -> faber_compiler::ir::Domain {
    let mut sources = SourceMap::new();
    let mut loader = FsLoader::relative_to(workspace_root());
    let r = faber_driver::compile_file(&mut sources, &mut loader, Path::new(rel))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        r.diagnostics.iter().all(|d| !d.is_error()),
        "{rel}: {:#?}",
        r.diagnostics
    );
    r.value.unwrap_or_else(|| panic!("{rel} compiles"))
}

/// One diagnostic reduced to what a case states about it.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Found {
    /// `error` or `warning`.
    pub severity: &'static str,
    /// `E0204`.
    pub code: String,
    /// The file, relative to the folder; empty for the case itself.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column in characters.
    pub col: usize,
    /// The message (for expectations: text the message must contain).
    pub message: String,
}

impl Found {
    /// What is compared: everything but the message.
    pub fn key(&self) -> (&'static str, &str, &str, usize, usize) {
        (self.severity, &self.code, &self.file, self.line, self.col)
    }
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "%~ {}[{}] ", self.severity, self.code)?;
        if !self.file.is_empty() {
            write!(f, "{}:", self.file)?;
        }
        write!(f, "{}:{} {}", self.line, self.col, self.message)
    }
}

fn severity_word(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// Reads the `%~` expectations of a case; a malformed one is an error
/// naming its line.
pub fn expectations(text: &str) -> Result<Vec<Found>, String> {
    let mut out = vec![];
    for (i, line) in text.lines().enumerate() {
        let Some(rest) = line.trim_start().strip_prefix("%~") else {
            continue;
        };
        let bad = |why: &str| format!("line {}: malformed expectation ({why}): {line}", i + 1);
        let rest = rest.trim_start();
        let (severity, rest) = if let Some(r) = rest.strip_prefix("error[") {
            ("error", r)
        } else if let Some(r) = rest.strip_prefix("warning[") {
            ("warning", r)
        } else {
            return Err(bad("expected `error[` or `warning[`"));
        };
        let (code, rest) = rest.split_once(']').ok_or_else(|| bad("no `]`"))?;
        let rest = rest.trim_start();
        let (place, message) = rest.split_once(' ').unwrap_or((rest, ""));
        let mut parts: Vec<&str> = place.rsplitn(3, ':').collect();
        parts.reverse();
        let (file, line_no, col) = match parts.as_slice() {
            [l, c] => ("", *l, *c),
            [f, l, c] => (*f, *l, *c),
            _ => return Err(bad("expected `LINE:COL` or `FILE:LINE:COL`")),
        };
        let line_no = line_no.parse().map_err(|_| bad("bad line"))?;
        let col = col.parse().map_err(|_| bad("bad column"))?;
        out.push(Found {
            severity,
            code: code.to_string(),
            file: file.to_string(),
            line: line_no,
            col,
            message: message.trim().to_string(),
        });
    }
    Ok(out)
}

/// The cases of the folder: `.fab` and `.pl` files directly inside it, sorted.
pub fn cases() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(diagnostics_dir())
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    out.retain(|p| p.is_file() && p.extension().is_some_and(|x| x == "fab" || x == "pl"));
    out.sort();
    out
}

/// The name of a case: its file name without the extension.
pub fn case_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Compiles a case (`.fab` through [`faber_compiler::compile`], `.pl`
/// through [`faber_compiler::prolog::parse_program`]) and returns what it
/// reported, sorted.
pub fn run_case(path: &Path) -> Result<Vec<Found>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut sources = SourceMap::new();
    let root = sources.add(name.clone(), text);
    let diags: Vec<Diagnostic> = if path.extension().is_some_and(|x| x == "pl") {
        let mut symbols = Interner::default();
        faber_compiler::prolog::parse_program(&sources, root, &mut symbols).1
    } else {
        let mut loader = FsLoader::relative_to(path.parent().unwrap_or(Path::new("")));
        faber_compiler::compile(&mut sources, root, &mut loader).diagnostics
    };
    let mut out: Vec<Found> = diags
        .iter()
        .map(|d| {
            let file = sources.get(d.primary.file);
            let (line, col) = file.line_col(d.primary.start as usize);
            Found {
                severity: severity_word(d.severity),
                code: d.code.to_string(),
                file: if file.name == name {
                    String::new()
                } else {
                    file.name.clone()
                },
                line,
                col,
                message: d.message.clone(),
            }
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Compares what a case expects with what it got; `None` when they agree,
/// else a report of every difference.
pub fn compare(expected: &[Found], got: &[Found]) -> Option<String> {
    let want: BTreeSet<_> = expected.iter().map(Found::key).collect();
    let have: BTreeSet<_> = got.iter().map(Found::key).collect();
    let mut lines = vec![];
    for e in expected {
        if !have.contains(&e.key()) {
            lines.push(format!("  missing: {e}"));
        } else if !got
            .iter()
            .any(|g| g.key() == e.key() && g.message.contains(&e.message))
        {
            let msgs: Vec<&str> = got
                .iter()
                .filter(|g| g.key() == e.key())
                .map(|g| g.message.as_str())
                .collect();
            lines.push(format!("  message: {e}\n       got: {}", msgs.join(" | ")));
        }
    }
    for g in got {
        if !want.contains(&g.key()) {
            lines.push(format!("  extra:   {g}"));
        }
    }
    (!lines.is_empty()).then(|| lines.join("\n"))
}

/// Every diagnostic code that appears as a string literal (a code in
/// double quotes) in the Rust files under `dirs`: the codes those crates emit.
/// This is the one scanner of emitted codes. Not read, because they name
/// codes without emitting them: the code registries (files named
/// `codes.rs`), unit tests (a file from its first `#[cfg(test)]` on, and
/// `tests.rs` files) and integration tests (`tests/` folders).
pub fn codes_in_source(dirs: &[PathBuf]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for dir in dirs {
        for p in walk::files_with_extension(dir, "rs") {
            let rel = p.strip_prefix(dir).unwrap_or(&p);
            let skipped = rel.components().any(|c| c.as_os_str() == "tests")
                || p.file_name()
                    .is_some_and(|n| n == "tests.rs" || n == "codes.rs");
            if skipped {
                continue;
            }
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            let code = text.split("#[cfg(test)]").next().unwrap_or_default();
            out.extend(quoted_codes(code));
        }
    }
    out
}

/// The codes (`E` or `W` and four digits, in double quotes) in a text.
pub fn quoted_codes(text: &str) -> Vec<String> {
    text.as_bytes()
        .windows(7)
        .filter(|w| w[0] == b'"' && w[6] == b'"')
        .filter(|w| (w[1] == b'E' || w[1] == b'W') && w[2..6].iter().all(u8::is_ascii_digit))
        .map(|w| String::from_utf8_lossy(&w[1..6]).into_owned())
        .collect()
}

/// A code of the language's ranges (`E0000`–`E0799`, `W0000`–`W0799`):
/// the ones `tests/diagnostics/` covers.
pub fn is_language_code(code: &str) -> bool {
    code.len() == 5 && code[1..3] < *"08"
}

#[cfg(test)]
mod tests {
    //! The helpers' own checks.
    use super::*;

    #[test]
    fn expectations_are_read_with_and_without_a_file() {
        let text = "a.\n%~ error[E0204] 7:55 the variable `S` cannot be both\n  %~ warning[W0001] lib/x.fab:3:9 once\n";
        let got = expectations(text).expect("well formed");
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].key(), ("error", "E0204", "", 7, 55));
        assert_eq!(got[0].message, "the variable `S` cannot be both");
        assert_eq!(got[1].key(), ("warning", "W0001", "lib/x.fab", 3, 9));
    }

    #[test]
    fn malformed_expectations_are_errors() {
        assert!(expectations("%~ eror[E0001] 1:1 x").is_err());
        assert!(expectations("%~ error[E0001] 1 x").is_err());
    }

    #[test]
    fn codes_are_found_in_quotes_only_and_in_range() {
        let got = quoted_codes(r#"x("E0204") "W0001" E0101 "E0801" "E0799" "E08a1""#);
        assert_eq!(got, ["E0204", "W0001", "E0801", "E0799"]);
        let language: Vec<&String> = got.iter().filter(|c| is_language_code(c)).collect();
        assert_eq!(language, ["E0204", "W0001", "E0799"]);
    }

    #[test]
    fn comparison_reports_missing_extra_and_wrong_messages() {
        let f = |code: &str, line, msg: &str| Found {
            severity: "error",
            code: code.into(),
            file: String::new(),
            line,
            col: 1,
            message: msg.into(),
        };
        assert!(compare(&[f("E0001", 1, "exp")], &[f("E0001", 1, "expected x")]).is_none());
        let report = compare(
            &[f("E0001", 1, "zzz"), f("E0002", 2, "")],
            &[f("E0001", 1, "a"), f("E0003", 3, "b")],
        )
        .expect("differences");
        assert!(report.contains("missing: %~ error[E0002] 2:1"), "{report}");
        assert!(
            report.contains("extra:   %~ error[E0003] 3:1 b"),
            "{report}"
        );
        assert!(
            report.contains("message: %~ error[E0001] 1:1 zzz"),
            "{report}"
        );
    }

    #[test]
    fn paths_are_normalised_lexically() {
        assert_eq!(
            normalise(Path::new("a/./b/../c.fab")),
            PathBuf::from("a/c.fab")
        );
        assert_eq!(normalise(Path::new("../x.fab")), PathBuf::from("../x.fab"));
    }
}
