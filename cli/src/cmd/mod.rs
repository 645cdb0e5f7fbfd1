//! The subcommands, one module each. Each has an `Args` type (clap) and a
//! `run` function returning an [`Exit`]: 0 success, 1 a finding (errors in
//! the input, an unformatted file, no plan, no answer), 2 a usage problem or
//! input that cannot be read. Files are read and written through
//! `faber_driver`; a driver [`Error`] becomes output and an exit code in
//! [`report`]. No command module uses another. With `--json` a command
//! begins its document (`crate::document`) and shows diagnostics with
//! [`emit`] and problems with [`usage`] and [`finding`], which the
//! document keeps: standard output is one JSON object whatever happens.

pub mod check;
pub mod compile;
pub mod demo;
pub mod diff;
pub mod draw;
pub mod eval;
pub mod explain;
pub mod fmt;
pub mod learn;
pub mod lsp;
pub mod pddl;
pub mod perceive;
pub mod plan;
pub mod query;
pub mod repl;
pub mod sim;
pub mod study;
pub mod test;
pub mod validate;

use crate::render;
use faber_compiler::{SourceMap, ir};
use faber_driver::{Error, FsLoader};
use faber_logic::Database;
use std::path::Path;

/// Compiles one root file with the CLI's loader (paths as given); returns
/// its IR (when clean) and diagnostics. A folder stands for the domain
/// file it holds (`faber_driver::domain_file`), as for every command.
pub fn compile_file(
    sources: &mut SourceMap,
    path: &Path,
) -> Result<faber_compiler::Reported<ir::Domain>, Error> {
    let file = faber_driver::domain_file(path)?;
    faber_driver::compile_file(sources, &mut FsLoader::new(), &file)
}

/// Compiles one root file for a command that runs its IR: its
/// diagnostics shown (as JSON with `json`); exit 2 when it cannot be read,
/// 1 when it has errors.
pub fn compile_domain(path: &Path, json: bool) -> Result<(ir::Domain, SourceMap), Exit> {
    let mut sources = SourceMap::new();
    // A folder stands for the domain file it holds, as for every command.
    let file = faber_driver::domain_file(path).map_err(usage)?;
    let reported = compile_file(&mut sources, &file).map_err(usage)?;
    emit(&sources, &reported.diagnostics, json);
    Ok((reported.value.ok_or(Exit::Finding)?, sources))
}

/// Compiles the domain of a command that builds a world (`faber sim`,
/// `faber perceive`): DOMAIN is a `.fab` file or a folder holding its
/// domain (`faber_driver::domain_file`); its diagnostics shown. Returns
/// the file compiled, its IR and the sources.
pub fn compile_world_domain(
    path: &Path,
    json: bool,
) -> Result<(std::path::PathBuf, ir::Domain, SourceMap), Exit> {
    let file = faber_driver::domain_file(path).map_err(usage)?;
    let (d, sources) = compile_domain(&file, json)?;
    Ok((file, d, sources))
}

/// A usage message for an unknown name: the names that exist.
pub fn unknown_name(what: &str, name: &str, names: &[&str]) -> String {
    if names.is_empty() {
        format!("no {what} named `{name}`: the domain has none")
    } else {
        let list: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        format!(
            "no {what} named `{name}`; the {what}s are {}",
            list.join(", ")
        )
    }
}

/// A compiled domain (of `path`) loaded into a database; each error of the
/// engine's is one line `faber: FILE: …`, exit 1.
pub fn database(path: &Path, d: &ir::Domain) -> Result<Database, Exit> {
    Database::from_domain(d).map_err(|errs| {
        for e in errs {
            finding(format!("{}: {e}", path.display()));
        }
        Exit::Finding
    })
}

/// A command's output: to `path` (`-o FILE`) atomically (its folder made
/// when missing), saying `wrote FILE` on standard error, or else (no `-o`, or `-o -`) to standard
/// output, ending in a newline.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<(), Error> {
    match path.filter(|p| *p != Path::new("-")) {
        Some(p) => {
            make_folder_of(p)?;
            faber_driver::write_atomic(p, text)?;
            eprintln!("wrote {}", p.display());
        }
        None if text.ends_with('\n') => print!("{text}"),
        None => println!("{text}"),
    }
    Ok(())
}

/// Makes the folder `path` is to be written into when it is missing (every
/// command that writes a file: `write_output`, `learn`, `demo`).
pub fn make_folder_of(path: &Path) -> Result<(), Error> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) if !dir.exists() => std::fs::create_dir_all(dir).map_err(|error| Error::Io {
            path: dir.to_path_buf(),
            error,
        }),
        _ => Ok(()),
    }
}

/// The state named `name` (`--state-name`), or the file's first state.
pub fn named_state<'a>(d: &'a ir::Domain, name: Option<&str>) -> Result<&'a ir::State, String> {
    let state = match name {
        Some(n) => d.states.iter().find(|s| d.name(s.name) == n),
        None => d.states.first(),
    };
    state.ok_or_else(|| {
        name.map_or_else(
            || "no `state` item".to_string(),
            |n| format!("no state named `{n}`"),
        )
    })
}

/// How a command ends: the one exit-code convention of every subcommand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// 0: done, nothing to report.
    Ok,
    /// 1: a finding: errors (or, where asked, warnings) in the input, an
    /// unformatted file, no plan, a plan that fails, no answer.
    Finding,
    /// 2: a usage problem, or input that cannot be read at all.
    Usage,
}

impl Exit {
    /// The exit code: 0, 1 or 2.
    pub fn code(self) -> u8 {
        match self {
            Exit::Ok => 0,
            Exit::Finding => 1,
            Exit::Usage => 2,
        }
    }
}

impl From<Exit> for std::process::ExitCode {
    fn from(e: Exit) -> std::process::ExitCode {
        match e {
            Exit::Ok => std::process::ExitCode::SUCCESS,
            Exit::Finding => std::process::ExitCode::from(1),
            Exit::Usage => std::process::ExitCode::from(2),
        }
    }
}

/// Prints a usage or IO problem as `faber: …` (kept for the JSON
/// document too, with `--json`): exit 2.
pub fn usage(msg: impl std::fmt::Display) -> Exit {
    let msg = msg.to_string();
    eprintln!("faber: {msg}");
    crate::document::error(&msg);
    Exit::Usage
}

/// Prints a finding that is not a diagnostic as `faber: …` (kept for the
/// JSON document too, with `--json`): exit 1.
pub fn finding(msg: impl std::fmt::Display) -> Exit {
    let msg = msg.to_string();
    eprintln!("faber: {msg}");
    crate::document::error(&msg);
    Exit::Finding
}

/// Shows diagnostics: rendered on standard error, or with `--json` kept
/// for the command's JSON document (`crate::document`).
pub fn emit(sources: &SourceMap, diags: &[faber_compiler::Diagnostic], json: bool) {
    if json && crate::document::active() {
        crate::document::diagnostics(render::to_json(sources, diags));
    } else {
        render::emit(sources, diags, false);
    }
}

/// Shows a driver error and says how the command ends: errors in the
/// input are rendered (exit 1); a usage problem, after the warnings found
/// on the way, and an unreadable or missing file are one line (exit 2).
pub fn report(sources: &SourceMap, e: Error, json: bool) -> Exit {
    match e {
        Error::Invalid(diags) => {
            emit(sources, &diags, json);
            Exit::Finding
        }
        Error::Usage {
            message,
            diagnostics,
        } => {
            emit(sources, &diagnostics, json);
            usage(message)
        }
        other => usage(other),
    }
}
