//! `faber pddl import|export`: PDDL interop.
//!
//! * `import DOMAIN.pddl [PROBLEM.pddl …] [-o OUT.fab]` reads a PDDL domain
//!   and any of its problems and prints one faber module (canonical layout,
//!   renames listed in a comment). Errors point into the PDDL files.
//! * `export FILE.fab [--problem NAME] -o DIR` writes `DIR/domain.pddl` and
//!   one `DIR/<problem>.pddl` per problem (or the one named).

use super::plan::emit;
use crate::loader::write_atomic;
use faber_compiler::diag::Diagnostic;
use faber_compiler::pddl::{read, to_ast, write};
use faber_compiler::{SourceMap, print};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `faber pddl`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The `faber pddl` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Read a PDDL domain (and problems) into faber source.
    Import(ImportArgs),
    /// Write a faber domain and its problems as PDDL.
    Export(ExportArgs),
}

/// Arguments of `faber pddl import`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  faber pddl import domain.pddl p01.pddl -o logistics.fab")]
pub struct ImportArgs {
    /// The PDDL domain file.
    pub domain: PathBuf,
    /// PDDL problem files of that domain.
    pub problems: Vec<PathBuf>,
    /// Where to write the faber module; standard output when absent.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print diagnostics as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `faber pddl export`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  faber pddl export domains/blocks/blocks.fab -o out/")]
pub struct ExportArgs {
    /// The faber file.
    pub file: PathBuf,
    /// Export only this problem.
    #[arg(long)]
    pub problem: Option<String>,
    /// The folder to write `domain.pddl` and `<problem>.pddl` into.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Print diagnostics as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber pddl`.
pub fn run(args: &Args) -> ExitCode {
    match &args.command {
        Command::Import(a) => import(a),
        Command::Export(a) => export(a),
    }
}

fn import(args: &ImportArgs) -> ExitCode {
    let mut sources = SourceMap::new();
    let read_file =
        |p: &PathBuf| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let dt = match read_file(&args.domain) {
        Ok(t) => t,
        Err(e) => return super::fail(e),
    };
    let df = sources.add(args.domain.display().to_string(), dt.clone());
    let mut warnings: Vec<Diagnostic> = Vec::new();
    let domain = match read::read_domain(df, &dt) {
        Ok((d, w)) => {
            warnings.extend(w);
            d
        }
        Err(diags) => {
            emit(&sources, &diags, args.json);
            return ExitCode::from(1);
        }
    };
    let mut problems = Vec::new();
    let mut errors = Vec::new();
    for p in &args.problems {
        let pt = match read_file(p) {
            Ok(t) => t,
            Err(e) => return super::fail(e),
        };
        let pf = sources.add(p.display().to_string(), pt.clone());
        match read::read_problem(pf, &pt, &domain) {
            Ok((prob, w)) => {
                warnings.extend(w);
                problems.push(prob);
            }
            Err(diags) => errors.extend(diags),
        }
    }
    warnings.extend(errors.iter().cloned());
    emit(&sources, &warnings, args.json);
    if !errors.is_empty() {
        return ExitCode::from(1);
    }
    let imported = to_ast::to_ast(df, &domain, &problems);
    let text = format!(
        "{}\n{}",
        imported.header,
        print::module(&imported.module, "")
    );
    match &args.output {
        Some(out) => {
            if let Err(e) = write_atomic(out, &text) {
                return super::fail(format!("{}: {e}", out.display()));
            }
            eprintln!("wrote {}", out.display());
        }
        None => print!("{text}"),
    }
    ExitCode::SUCCESS
}

fn export(args: &ExportArgs) -> ExitCode {
    let mut sources = SourceMap::new();
    let (ir, diags) = match super::compile_file(&mut sources, &args.file) {
        Ok(r) => r,
        Err(e) => return super::fail(e),
    };
    emit(&sources, &diags, args.json);
    let Some(ir) = ir else {
        return ExitCode::from(1);
    };
    let problems: Vec<&faber_compiler::ir::Problem> = ir
        .problems
        .iter()
        .filter(|p| args.problem.as_deref().is_none_or(|n| ir.name(p.name) == n))
        .collect();
    if let (Some(n), true) = (&args.problem, problems.is_empty()) {
        return super::fail(format!("no problem named `{n}` in {}", args.file.display()));
    }
    let domain_text = match write::write_domain(&ir) {
        Ok(t) => t,
        Err(e) => return super::fail(format!("cannot export to PDDL: {}", e.message)),
    };
    if let Err(e) = std::fs::create_dir_all(&args.output) {
        return super::fail(format!("{}: {e}", args.output.display()));
    }
    let mut written = vec![args.output.join("domain.pddl")];
    if let Err(e) = write_atomic(&written[0], &domain_text) {
        return super::fail(format!("{}: {e}", written[0].display()));
    }
    for p in problems {
        let text = match write::write_problem(&ir, p) {
            Ok(t) => t,
            Err(e) => return super::fail(format!("cannot export to PDDL: {}", e.message)),
        };
        let path = args.output.join(format!("{}.pddl", ir.name(p.name)));
        if let Err(e) = write_atomic(&path, &text) {
            return super::fail(format!("{}: {e}", path.display()));
        }
        written.push(path);
    }
    for w in written {
        eprintln!("wrote {}", w.display());
    }
    ExitCode::SUCCESS
}
