//! The subcommands, one module each. Each has an `Args` type (clap) and a
//! `run` function returning an [`Exit`]: 0 success, 1 a finding (errors in
//! the input, an unformatted file, no plan, no answer), 2 a usage problem or
//! input that cannot be read.

pub mod check;
pub mod compile;
pub mod explain;
pub mod fmt;
pub mod pddl;
pub mod plan;
pub mod query;
pub mod validate;

use crate::loader::FsLoader;
use faber_compiler::diag::Diagnostic;
use faber_compiler::{SourceMap, ir};
use std::path::Path;

/// Compiles one root file; returns its IR (when clean) and diagnostics.
pub fn compile_file(
    sources: &mut SourceMap,
    path: &Path,
) -> Result<(Option<ir::Domain>, Vec<Diagnostic>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let root = sources.add(path.display().to_string(), text);
    Ok(faber_compiler::compile(sources, root, &mut FsLoader))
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

impl From<Exit> for std::process::ExitCode {
    fn from(e: Exit) -> std::process::ExitCode {
        match e {
            Exit::Ok => std::process::ExitCode::SUCCESS,
            Exit::Finding => std::process::ExitCode::from(1),
            Exit::Usage => std::process::ExitCode::from(2),
        }
    }
}

/// Prints a usage or IO problem and returns exit code 2.
pub fn fail(msg: impl std::fmt::Display) -> std::process::ExitCode {
    eprintln!("faber: {msg}");
    std::process::ExitCode::from(2)
}
