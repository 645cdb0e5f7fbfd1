//! `faber pddl import|export`: PDDL interop.
//!
//! * `import DOMAIN.pddl [PROBLEM.pddl …] [-o OUT.fab]` reads a PDDL domain
//!   and any of its problems and prints one faber module (canonical layout,
//!   renames listed in a comment). Errors point into the PDDL files. A
//!   conditional or universal effect (`when`, `forall` in an effect) is
//!   refused (`E0812` at the effect): faber's actions add and delete
//!   atoms of their parameters, unconditionally.
//! * `export FILE.fab [--problem NAME] -o DIR` writes `DIR/domain.pddl` and
//!   one `DIR/<problem>.pddl` per problem (or the one named).
//!
//! Exit codes: 0 done, 1 errors in the input (nothing is written; a file
//! that is not UTF-8 is `E0006`), 2 an unreadable input, an unwritable
//! output or a problem that is not there.

use super::Exit;
use super::write_output;
use faber_compiler::diag::Diagnostic;
use faber_compiler::pddl::{model, read, to_ast, write};
use faber_compiler::{SourceMap, print};
use faber_driver::{FsLoader, write_atomic};
use std::path::{Path, PathBuf};

/// Arguments of `faber pddl`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber pddl import bench/data/pddl/gripper/domain.pddl bench/data/pddl/gripper/prob02.pddl -o gripper.fab\n  faber pddl export domains/blocks/blocks.fab -o blocks_pddl/"
)]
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
#[command(
    after_help = "Examples:\n  faber pddl import bench/data/pddl/gripper/domain.pddl bench/data/pddl/gripper/prob02.pddl -o gripper.fab\n  faber pddl import bench/data/pddl/blocks/domain.pddl --json"
)]
pub struct ImportArgs {
    /// The PDDL domain file.
    pub domain: PathBuf,
    /// PDDL problem files of that domain.
    pub problems: Vec<PathBuf>,
    /// Where to write the faber module; standard output when absent.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print one JSON document: the diagnostics, and the module under
    /// `text` when it goes to standard output.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `faber pddl export`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber pddl export domains/blocks/blocks.fab -o out/\n  faber pddl export domains/blocks/blocks.fab --problem sussman -o sussman/ --json"
)]
pub struct ExportArgs {
    /// The faber file.
    pub file: PathBuf,
    /// Export only this problem.
    #[arg(long)]
    pub problem: Option<String>,
    /// The folder to write `domain.pddl` and `<problem>.pddl` into.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Print one JSON document: the diagnostics and the files written.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber pddl`.
pub fn run(args: &Args) -> Exit {
    match &args.command {
        Command::Import(a) => import(a),
        Command::Export(a) => export(a),
    }
}

/// `E0812` for each conditional or universal effect of the domain's
/// actions, at the effect: faber cannot write one.
fn inexpressible(domain: &model::Domain) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for a in &domain.actions {
        for e in &a.cond_effects {
            let what = match (e.vars.is_empty(), e.cond.is_empty()) {
                (true, _) => "a conditional effect (`when`)",
                (false, true) => "a universal effect (`forall`)",
                (false, false) => "a universal conditional effect (`forall` … `when`)",
            };
            out.push(
                Diagnostic::error(
                    "E0812",
                    e.span,
                    format!(
                        "action `{}` has {what}, which faber's actions cannot express",
                        a.name.original
                    ),
                )
                .with_primary_label("an effect that depends on the state or ranges over objects")
                .with_note(
                    "a faber action adds and deletes atoms of its parameters, whatever the state",
                )
                .with_help(
                    "plan on the PDDL files themselves (`faber plan DOMAIN.pddl PROBLEM.pddl`), which keeps conditional effects",
                ),
            );
        }
    }
    out
}

fn import(args: &ImportArgs) -> Exit {
    if args.json {
        crate::document::begin("pddl import");
    }
    let mut sources = SourceMap::new();
    let loader = FsLoader::new();
    let df = match loader.read_source(&mut sources, &args.domain) {
        Ok((df, None)) => df,
        Ok((_, Some(not_utf8))) => {
            super::emit(&sources, &[not_utf8], args.json);
            return Exit::Finding;
        }
        Err(e) => return super::usage(e),
    };
    let dt = sources.get(df).text.clone();
    let mut warnings: Vec<Diagnostic> = Vec::new();
    let domain = match read::read_domain(df, &dt).into_result() {
        Ok((d, w)) => {
            warnings.extend(w);
            d
        }
        Err(diags) => {
            super::emit(&sources, &diags, args.json);
            return Exit::Finding;
        }
    };
    let mut problems = Vec::new();
    let mut errors = inexpressible(&domain);
    for p in &args.problems {
        let pf = match loader.read_source(&mut sources, p) {
            Ok((pf, None)) => pf,
            Ok((_, Some(not_utf8))) => {
                errors.push(not_utf8);
                continue;
            }
            Err(e) => return super::usage(e),
        };
        let pt = sources.get(pf).text.clone();
        match read::read_problem(pf, &pt, &domain).into_result() {
            Ok((prob, w)) => {
                warnings.extend(w);
                problems.push(prob);
            }
            Err(diags) => errors.extend(diags),
        }
    }
    warnings.extend(errors.iter().cloned());
    super::emit(&sources, &warnings, args.json);
    if !errors.is_empty() {
        return Exit::Finding;
    }
    let imported = to_ast::to_ast(df, &domain, &problems);
    let text = format!(
        "{}\n{}",
        imported.header,
        print::module(&imported.module, "")
    );
    let to_stdout = args.output.as_deref().is_none_or(|p| p == Path::new("-"));
    if args.json && to_stdout {
        // The module inside the document: standard output holds one value.
        crate::document::finish(serde_json::json!({ "output": null, "text": text }));
        return Exit::Ok;
    }
    match write_output(args.output.as_deref(), &text) {
        Ok(()) => {
            if args.json {
                let output = args.output.as_ref().map(|p| p.display().to_string());
                crate::document::finish(serde_json::json!({ "output": output }));
            }
            Exit::Ok
        }
        Err(e) => super::usage(e),
    }
}

fn export(args: &ExportArgs) -> Exit {
    if args.json {
        crate::document::begin("pddl export");
    }
    let mut sources = SourceMap::new();
    let faber_compiler::Reported {
        value: ir,
        diagnostics: diags,
    } = match super::compile_file(&mut sources, &args.file) {
        Ok(r) => r,
        Err(e) => return super::usage(e),
    };
    super::emit(&sources, &diags, args.json);
    let Some(ir) = ir else {
        return Exit::Finding;
    };
    let problems: Vec<&faber_compiler::ir::Problem> = ir
        .problems
        .iter()
        .filter(|p| args.problem.as_deref().is_none_or(|n| ir.name(p.name) == n))
        .collect();
    if let (Some(n), true) = (&args.problem, problems.is_empty()) {
        return super::usage(format!("no problem named `{n}` in {}", args.file.display()));
    }
    let domain_text = match write::write_domain(&ir) {
        Ok(t) => t,
        Err(e) => return super::usage(format!("cannot export to PDDL: {}", e.message)),
    };
    if let Err(e) = std::fs::create_dir_all(&args.output) {
        return super::usage(faber_driver::io_message(&args.output, &e));
    }
    let mut written = vec![args.output.join("domain.pddl")];
    if let Err(e) = write_atomic(&written[0], &domain_text) {
        return super::usage(e);
    }
    for p in problems {
        let text = match write::write_problem(&ir, p) {
            Ok(t) => t,
            Err(e) => return super::usage(format!("cannot export to PDDL: {}", e.message)),
        };
        let path = args.output.join(format!("{}.pddl", ir.name(p.name)));
        if let Err(e) = write_atomic(&path, &text) {
            return super::usage(e);
        }
        written.push(path);
    }
    for w in &written {
        eprintln!("wrote {}", w.display());
    }
    if args.json {
        let written: Vec<String> = written.iter().map(|w| w.display().to_string()).collect();
        crate::document::finish(serde_json::json!({
            "output": args.output.display().to_string(),
            "written": written,
        }));
    }
    Exit::Ok
}
