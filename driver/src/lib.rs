//! faber's driver: the library that does IO for the CLI, the learner and the
//! language server, so that none of them repeats it.
//!
//! - [`FsLoader`]: files from the file system, for `use "…"` and for the
//!   files a user names, with display names either as given or relative
//!   to a base folder (machine-independent names for tests); a source
//!   file that is not UTF-8 is the diagnostic `E0006` at its first bad
//!   byte ([`FsLoader::read_source`]; [`add_source`] for text from
//!   standard input).
//! - [`fab_files`] (the `.fab` files under the paths named) and
//!   [`write_atomic`] (a temporary file beside the target, then a rename),
//!   and [`write_atomic_set`] for files that must change together.
//! - [`compile_file`] and [`load_problem`]: a domain with the problem
//!   chosen, from faber (`.fab`) or PDDL (`.pddl`, with the PDDL spelling
//!   of renamed names, [`PddlNames`]).
//! - [`robot_urdf`]: a scene's robot file, read beside the file that names
//!   it and checked to be URDF (codes `E10xx`, [`codes::ROBOT`]); [`domain_file`],
//!   the domain a folder holds.
//!
//! Nothing here prints: failures are an [`Error`] and diagnostics are
//! values, which the caller shows (a tidy test keeps print macros in the
//! CLI).

pub mod codes;
mod files;
mod load;
pub mod robot;

pub use files::{
    FsLoader, add_source, fab_files, process_runs, remove_stale_temporaries, use_target,
    write_atomic, write_atomic_set,
};
pub use load::{Loaded, compile_file, is_pddl, load_problem};
pub use robot::{domain_file, robot_path, robot_urdf};

pub use faber_compiler::pddl::PddlNames;

use faber_compiler::Diagnostic;
use std::path::PathBuf;

/// Why the driver could not do what it was asked.
#[derive(Debug)]
pub enum Error {
    /// A file or folder that cannot be read or written.
    Io {
        /// The path, as the caller named it.
        path: PathBuf,
        /// What went wrong.
        error: std::io::Error,
    },
    /// A path named by the user that does not exist.
    Missing(PathBuf),
    /// The input has errors: every diagnostic (warnings too), with spans
    /// into the caller's `SourceMap`.
    Invalid(Vec<Diagnostic>),
    /// The arguments do not fit the input (a PDDL domain without a problem
    /// file, no problem of that name, …), with the diagnostics (warnings)
    /// the input had.
    Usage {
        /// What is wrong, in one line.
        message: String,
        /// Warnings found before.
        diagnostics: Vec<Diagnostic>,
    },
}

impl Error {
    /// A usage problem with no diagnostics.
    pub fn usage(message: impl Into<String>) -> Error {
        Error::Usage {
            message: message.into(),
            diagnostics: Vec::new(),
        }
    }
}

/// One line: `path: what went wrong`, the usage message, or how many
/// errors the input has.
impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Io { path, error } => f.write_str(&io_message(path, error)),
            Error::Missing(path) => write!(f, "{}: no such file or directory", path.display()),
            Error::Invalid(diags) => {
                let n = diags.iter().filter(|d| d.is_error()).count();
                write!(f, "{n} error{} in the input", if n == 1 { "" } else { "s" })
            }
            Error::Usage { message, .. } => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {}

/// The one wording of a file error, for every command: `PATH: what went
/// wrong`, in lower case and without the operating system's error number
/// (`domains/x.fab: no such file or directory`, never `No such file or
/// directory (os error 2)`).
pub fn io_message(path: &std::path::Path, error: &std::io::Error) -> String {
    format!("{}: {}", path.display(), io_words(error))
}

/// What an IO error says, in the words of [`io_message`].
pub fn io_words(error: &std::io::Error) -> String {
    let text = error.to_string();
    let text = match text.rfind(" (os error ") {
        Some(i) if text.ends_with(')') => &text[..i],
        _ => &text,
    };
    let mut chars = text.chars();
    match chars.next() {
        // Lower the first letter only where the second is lower too (not in
        // a name such as `UTF-8`).
        Some(c) if chars.next().is_none_or(char::is_lowercase) => c
            .to_lowercase()
            .chain(text[c.len_utf8()..].chars())
            .collect(),
        _ => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_errors_have_one_wording() {
        let missing = std::fs::read("/no/such/faber/file.fab").expect_err("the file is absent");
        assert_eq!(
            io_message(std::path::Path::new("x.fab"), &missing),
            "x.fab: no such file or directory"
        );
        let shown = Error::Io {
            path: "x.fab".into(),
            error: missing,
        }
        .to_string();
        assert_eq!(shown, Error::Missing("x.fab".into()).to_string());
        let utf8 = std::io::Error::new(std::io::ErrorKind::InvalidData, "UTF-8 broken at 3");
        assert_eq!(io_words(&utf8), "UTF-8 broken at 3");
    }
}
